//! How numbers and names are written for people: charts, listings, subtitles and pages. A leaf
//! module (it reads the parameter and metric tables, nothing else), so every room can use it.

use crate::model::param;
use crate::response::metric;

/// A number in at most 4 significant digits, without trailing zeros ("9800", not "9800.0";
/// "1.2e7").
pub fn short(x: f64) -> String {
    // Zero either way is "0" (a level at -0.0 read "-0" on a force's colour bar).
    if x == 0.0 {
        return "0".into();
    }
    if x.abs() >= 1e5 || x.abs() < 1e-3 {
        let s = format!("{x:.3e}");
        // 1.200e7 -> 1.2e7
        let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
        let m = m.trim_end_matches('0').trim_end_matches('.');
        format!("{m}e{e}")
    } else {
        let decimals = (3 - x.abs().log10().floor() as i32).clamp(0, 6) as usize;
        let s = format!("{x:.decimals$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    }
}

/// The unit of a parameter or metric, from their tables ("" when dimensionless or unknown).
pub fn unit(name: &str) -> &'static str {
    let u = param(name)
        .map(|d| d.unit)
        .or_else(|| metric(name).map(|m| m.unit))
        .unwrap_or("");
    if u == "1" { "" } else { u }
}

/// A readable axis title from the tables: "Maximum pitch rate (rad/s)", "Guideway length L (m)";
/// the bare name for anything else.
pub fn titled(name: &str) -> String {
    param(name)
        .map(|d| d.axis_title())
        .or_else(|| metric(name).map(|m| m.axis_title()))
        .unwrap_or_else(|| name.to_string())
}

/// "1 point", "3 points".
pub fn count(n: u64, one: &str, many: &str) -> String {
    format!("{n} {}", if n == 1 { one } else { many })
}

/// Paths below the root (`axes.L.count`) as JSON paths (`$.axes.L.count`).
pub fn json_path(p: &str) -> String {
    if p == "." || p.is_empty() {
        "$".into()
    } else if p.starts_with('$') {
        p.to_string()
    } else {
        format!("$.{p}")
    }
}

/// serde_json's message without the " at line L column C" it appends (the JSON path says where).
pub fn without_location(e: &serde_json::Error) -> String {
    let text = e.to_string();
    let suffix = format!(" at line {} column {}", e.line(), e.column());
    text.strip_suffix(&suffix).unwrap_or(&text).to_string()
}

/// Escapes text for XML and HTML (element content and quoted attributes alike).
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    push_escaped(&mut out, text);
    out
}

/// [`escape`], onto the end of `out`.
pub fn push_escaped(out: &mut String, text: &str) {
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_short_and_plurals_agree() {
        assert_eq!(short(9800.0), "9800");
        assert_eq!(short(3.8000000000000003), "3.8");
        assert_eq!(short(1.2e7), "1.2e7");
        assert_eq!(short(0.0), "0");
        assert_eq!(short(-0.0), "0");
        assert_eq!(short(53.0171), "53.02");
        assert_eq!(short(-53.0171), "-53.02");
        assert_eq!(short(0.15417), "0.1542");
        assert_eq!(short(13.5), "13.5");
        assert_eq!(count(1, "point", "points"), "1 point");
        assert_eq!(count(2, "point", "points"), "2 points");
    }
}
