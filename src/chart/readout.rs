//! The value under the pointer. A contour chart's SVG carries, over its drawing, one invisible
//! rectangle per grid cell whose `<title>` says the design and its value: a browser shows it as a
//! tooltip on the bare file, and a report page's script shows it in a readout line. The cells
//! are measured while the chart is drawn, so they sit exactly where the plotted cells do.

use crate::text::{push_escaped, short};

/// One grid cell as drawn: its box in canvas pixels and what it holds, in words.
#[derive(Debug, Clone, PartialEq)]
pub struct ReadoutCell {
    /// Top-left and bottom-right corners (pixels, inclusive of neither edge's neighbour).
    pub min: (i32, i32),
    pub max: (i32, i32),
    /// "L = 13.5 m, d = 3.2 m: Maximum pitch rate 0.1534 rad/s".
    pub text: String,
}

/// The unit in a title's closing parentheses ("Guideway length L (m)" → "m"), if it has one.
pub fn unit_of(title: &str) -> Option<&str> {
    let t = title.trim_end();
    let open = t.rfind(" (")?;
    t.ends_with(')').then(|| &t[open + 2..t.len() - 1])
}

/// A title without its unit ("Maximum pitch rate (rad/s)" → "Maximum pitch rate").
pub fn without_unit(title: &str) -> &str {
    match unit_of(title) {
        Some(_) => title[..title.rfind(" (").unwrap_or(title.len())].trim_end(),
        None => title,
    }
}

/// "x = 13.5 m" for an axis called `name` titled `title`.
pub fn coordinate(name: &str, title: &str, value: f64) -> String {
    match unit_of(title) {
        Some(u) if u != "1" => format!("{name} = {} {u}", short(value)),
        _ => format!("{name} = {}", short(value)),
    }
}

/// "Maximum pitch rate 0.1534 rad/s" for a value of the quantity titled `title`.
pub fn quantity(title: &str, value: f64) -> String {
    Quantity::titled(title).say(value)
}

/// A quantity's words and unit, taken from its title once for the many values a chart's cells
/// say of it.
pub struct Quantity<'a> {
    label: &'a str,
    unit: Option<&'a str>,
}

impl<'a> Quantity<'a> {
    /// The quantity titled `title` ("Maximum pitch rate (rad/s)").
    pub fn titled(title: &'a str) -> Self {
        Quantity {
            label: without_unit(title),
            unit: unit_of(title).filter(|u| *u != "1"),
        }
    }

    /// "Maximum pitch rate 0.1534 rad/s".
    pub fn say(&self, value: f64) -> String {
        match self.unit {
            Some(u) => format!("{} {} {u}", self.label, short(value)),
            None => format!("{} {}", self.label, short(value)),
        }
    }
}

/// `svg` with `cells` laid over its drawing, just before its closing tag: transparent (so the
/// picture is unchanged) but catching the pointer, each titled with its text.
pub fn annotate(svg: &str, cells: &[ReadoutCell]) -> String {
    if cells.is_empty() {
        return svg.to_string();
    }
    use std::fmt::Write;
    let at = svg.rfind("</svg>").unwrap_or(svg.len());
    let per_cell = cells.first().map_or(0, |c| c.text.len() + 90);
    let mut out = String::with_capacity(svg.len() + 64 + per_cell * cells.len());
    out.push_str(&svg[..at]);
    out.push_str("<g class=\"readout\" fill=\"#000\" fill-opacity=\"0\">\n");
    for c in cells {
        let (w, h) = (c.max.0 - c.min.0, c.max.1 - c.min.1);
        if w <= 0 || h <= 0 {
            continue;
        }
        // Writing into a String cannot fail.
        let _ = write!(
            out,
            "<rect class=\"cell\" x=\"{}\" y=\"{}\" width=\"{w}\" height=\"{h}\"><title>",
            c.min.0, c.min.1
        );
        push_escaped(&mut out, &c.text);
        out.push_str("</title></rect>\n");
    }
    out.push_str("</g>\n");
    out.push_str(&svg[at..]);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn units_come_from_titles() {
        assert_eq!(unit_of("Guideway length L (m)"), Some("m"));
        assert_eq!(unit_of("Motor"), None);
        assert_eq!(
            without_unit("Maximum pitch rate (rad/s)"),
            "Maximum pitch rate"
        );
        assert_eq!(coordinate("L", "Guideway length L (m)", 13.5), "L = 13.5 m");
        assert_eq!(
            quantity("Maximum pitch rate (rad/s)", 0.153444),
            "Maximum pitch rate 0.1534 rad/s"
        );
        assert_eq!(
            quantity("Damping ratio xi (1)", 0.03),
            "Damping ratio xi 0.03"
        );
    }

    #[test]
    fn cells_go_over_the_drawing_with_escaped_titles() {
        let svg = "<svg width=\"10\" height=\"10\">\n<rect/>\n</svg>\n";
        let cells = [
            ReadoutCell {
                min: (1, 2),
                max: (4, 6),
                text: "a < b & \"c\"".into(),
            },
            // Empty boxes are left out.
            ReadoutCell {
                min: (1, 2),
                max: (1, 6),
                text: "none".into(),
            },
        ];
        let out = annotate(svg, &cells);
        assert!(out.ends_with("</g>\n</svg>\n"), "{out}");
        assert!(out.contains(
            "<rect class=\"cell\" x=\"1\" y=\"2\" width=\"3\" height=\"4\"><title>a &lt; b &amp; &quot;c&quot;</title></rect>"
        ));
        assert!(!out.contains("none"));
        assert_eq!(annotate(svg, &[]), svg);
    }
}
