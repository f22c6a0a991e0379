//! Motor files: RASP `.eng` thrust curves and CSV thrust tables, read into the model's
//! [`ThrustCurve`]. This module owns both formats; every refusal names the file, the line and
//! what would be valid, because a motor file is usually written by hand or by another tool.
//!
//! RASP (`.eng`): `;` comments and blank lines, then a header of seven fields — name,
//! diameter (mm), length (mm), delays, propellant mass (kg), total mass (kg), manufacturer —
//! then `time thrust` lines (s, N) ending with zero thrust at the burn time; (0, 0) is implied.
//! One file may hold several motors one after another. Text after a `;` on any line is a comment;
//! Windows line endings, trailing blanks and ISO-8859-1 comments are read as real files have them.
//!
//! CSV: a header naming columns `t` (s) and `thrust` (N), in any order among others, then one
//! row per point, the last at zero thrust.

use crate::input::LineError;
use crate::model::ThrustCurve;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// The parameters of the paper's thrust ramp, which a motor's curve replaces.
pub const RAMP_ONLY: [&str; 2] = ["P_max", "t_b"];

/// Why `name`, one of [`RAMP_ONLY`], is refused beside a motor; `with` names the motor as the
/// caller took it (`--motor FILE`, `a motor`).
pub fn ramp_only_refusal(name: &str, with: &str) -> String {
    format!(
        "{name} describes the paper's thrust ramp and does not apply with {with}; drop it \
         (thrust_scale scales a motor's curve)"
    )
}

/// A motor file that cannot be used.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{}{}: {message}", file.display(), line.map(|l| format!(":{l}")).unwrap_or_default())]
pub struct MotorError {
    /// The file.
    pub file: PathBuf,
    /// The 1-based line, when one is at fault.
    pub line: Option<usize>,
    /// What is wrong and what would be valid.
    pub message: String,
}

/// Reads `spec`: `FILE` or `FILE#NAME` (a motor in a file of several). `.csv` files are thrust
/// tables; anything else is read as RASP.
pub fn load(spec: &str) -> Result<ThrustCurve, MotorError> {
    let (file, name) = match spec.rsplit_once('#') {
        Some((f, n)) if !n.is_empty() => (f, Some(n)),
        _ => (spec, None),
    };
    let path = PathBuf::from(file);
    let err = |line: Option<usize>, message: String| MotorError {
        file: path.clone(),
        line,
        message,
    };
    let bytes = std::fs::read(&path).map_err(|e| err(None, format!("cannot read: {e}")))?;
    // UTF-8 where it is; otherwise ISO-8859-1, where every byte is its own character.
    let text = String::from_utf8(bytes)
        .unwrap_or_else(|e| e.into_bytes().iter().map(|&b| b as char).collect());
    let is_csv = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("csv"));
    if is_csv {
        if let Some(n) = name {
            return Err(err(
                None,
                format!("`#{n}`: a CSV thrust table holds one motor; drop the `#NAME`"),
            ));
        }
        let stem = path
            .file_stem()
            .map_or("motor".into(), |s| s.to_string_lossy().into_owned());
        return parse_csv(&text, &stem).map_err(|e| err(e.line, e.message));
    }
    let motors = parse_eng(&text).map_err(|e| err(e.line, e.message))?;
    let names = || {
        motors
            .iter()
            .map(|m| m.name())
            .collect::<Vec<_>>()
            .join(", ")
    };
    match name {
        Some(n) => motors
            .iter()
            .find(|m| m.name() == n)
            .cloned()
            .ok_or_else(|| {
                err(
                    None,
                    format!("no motor `{n}` in the file; it has: {}", names()),
                )
            }),
        None if motors.len() == 1 => Ok(motors.into_iter().next().expect("one motor")),
        None => Err(err(
            None,
            format!(
                "the file holds {} motors ({}); pick one with FILE#NAME",
                motors.len(),
                names()
            ),
        )),
    }
}

/// Resolves a motor path written in a spec: relative paths are relative to the spec's directory.
pub fn beside(spec_file: &Path, motor: &str) -> String {
    let (file, name) = match motor.rsplit_once('#') {
        Some((f, n)) => (f, Some(n)),
        None => (motor, None),
    };
    let full = crate::input::relative_to(spec_file, file);
    match name {
        Some(n) => format!("{}#{n}", full.display()),
        None => full.display().to_string(),
    }
}

fn number(field: &str, what: &str) -> Result<f64, String> {
    field
        .parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
        .ok_or_else(|| format!("{what} `{field}` is not a finite number"))
}

/// Every motor of a RASP file, or the first line at fault and why.
pub fn parse_eng(text: &str) -> Result<Vec<ThrustCurve>, LineError> {
    struct Open {
        name: String,
        propellant: f64,
        total: f64,
        header_line: usize,
        points: Vec<(f64, f64)>,
    }
    let mut motors = Vec::new();
    let mut open: Option<Open> = None;
    let close = |m: Open, line: usize| -> Result<ThrustCurve, LineError> {
        if m.points.is_empty() {
            return Err(LineError::at(
                m.header_line,
                format!("motor {}: no thrust data after its header", m.name),
            ));
        }
        ThrustCurve::new(&m.name, m.points)
            .and_then(|c| c.with_masses(Some(m.propellant), Some(m.total)))
            .map_err(|e| LineError::at(line, e))
    };
    let mut last_line = 0;
    for (k, raw) in text.lines().enumerate() {
        let n = k + 1;
        let line = raw.split(';').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let fields: Vec<&str> = line.split_whitespace().collect();
        // A header is expected first and after a motor's zero-thrust burnout point.
        let expecting_header = open
            .as_ref()
            .is_none_or(|m| m.points.last().is_some_and(|p| p.1 == 0.0));
        let is_data = fields.len() == 2 && fields.iter().all(|f| f.parse::<f64>().is_ok());
        if expecting_header && !(open.is_some() && is_data) {
            if let Some(m) = open.take() {
                motors.push(close(m, last_line)?);
            }
            if fields.len() != 7 {
                return Err(LineError::at(
                    n,
                    format!(
                        "header has {} fields, expected 7: name diameter_mm length_mm delays \
                         propellant_kg total_kg manufacturer (comment lines start with ';')",
                        fields.len()
                    ),
                ));
            }
            let (propellant, total) = (
                number(fields[4], "propellant mass").map_err(|e| LineError::at(n, e))?,
                number(fields[5], "total mass").map_err(|e| LineError::at(n, e))?,
            );
            for (v, what) in [
                (number(fields[1], "diameter"), "diameter"),
                (number(fields[2], "length"), "length"),
            ] {
                v.map_err(|e| LineError::at(n, format!("{e} ({what} in mm)")))?;
            }
            if propellant < 0.0 || total <= 0.0 {
                return Err(LineError::at(
                    n,
                    format!(
                        "propellant mass {propellant} kg and total mass {total} kg must be >= 0 and > 0"
                    ),
                ));
            }
            if propellant > total {
                return Err(LineError::at(
                    n,
                    format!("propellant mass {propellant} kg is above the total mass {total} kg"),
                ));
            }
            open = Some(Open {
                name: fields[0].to_string(),
                propellant,
                total,
                header_line: n,
                points: Vec::new(),
            });
            continue;
        }
        let m = open.as_mut().expect("a header came first");
        if fields.len() != 2 {
            return Err(LineError::at(
                n,
                format!(
                    "expected `time thrust` (s, N), found {} fields",
                    fields.len()
                ),
            ));
        }
        let t = number(fields[0], "time").map_err(|e| LineError::at(n, e))?;
        let p = number(fields[1], "thrust").map_err(|e| LineError::at(n, e))?;
        if p < 0.0 {
            return Err(LineError::at(n, format!("thrust {p} N is negative")));
        }
        let before = m.points.last().map_or(0.0, |q| q.0);
        if t < 0.0 || (t <= before && !(m.points.is_empty() && t == 0.0)) {
            return Err(LineError::at(
                n,
                format!("time {t} s does not increase (the point before is at {before} s)"),
            ));
        }
        m.points.push((t, p));
        last_line = n;
    }
    match open {
        Some(m) => {
            if m.points.last().is_some_and(|p| p.1 != 0.0) {
                return Err(LineError::at(
                    last_line,
                    format!(
                        "motor {}: the last point must be zero thrust at the burn time",
                        m.name
                    ),
                ));
            }
            motors.push(close(m, last_line)?);
        }
        None if motors.is_empty() => {
            return Err(LineError::at(
                text.lines().count().max(1),
                "no motor: the file has no header and no data",
            ));
        }
        None => {}
    }
    Ok(motors)
}

/// A CSV thrust table (columns `t` and `thrust`), or the line at fault and why.
pub fn parse_csv(text: &str, name: &str) -> Result<ThrustCurve, LineError> {
    let rows = crate::input::numeric_columns(text, ["t", "thrust"], "`t` (s) and `thrust` (N)")?;
    let mut points: Vec<(f64, f64)> = Vec::new();
    for (n, [t, p]) in rows {
        if p < 0.0 {
            return Err(LineError::at(Some(n), format!("thrust {p} N is negative")));
        }
        let before = points.last().map_or(0.0, |q| q.0);
        if t < 0.0 || (t <= before && !(points.is_empty() && t == 0.0)) {
            return Err(LineError::at(
                Some(n),
                format!("time {t} s does not increase (the point before is at {before} s)"),
            ));
        }
        points.push((t, p));
    }
    if points.is_empty() {
        return Err(LineError::at(None, "no data rows after the header"));
    }
    let last = points.len() + 1;
    ThrustCurve::new(name, points).map_err(|e| LineError::at(Some(last), e))
}

#[cfg(test)]
mod tests {
    use super::*;

    const TWO: &str = "; a comment, then two motors\r\n;\r\n\r\nA100 54 400 0 0.9 1.6 Synth   \r\n0.02 2000\r\n0.5 1800\r\n0.6 0\r\n; the second\r\nB200 54 400 P 1.0 1.7 Synth\r\n0.1 3000\r\n0.4 0\r\n";

    #[test]
    fn several_motors_windows_endings_and_trailing_blanks() {
        let m = parse_eng(TWO).unwrap();
        assert_eq!(m.len(), 2);
        assert_eq!(m[0].name(), "A100");
        assert_eq!(
            m[0].points(),
            vec![(0.0, 0.0), (0.02, 2000.0), (0.5, 1800.0), (0.6, 0.0)]
        );
        assert_eq!(m[0].propellant(), Some(0.9));
        assert_eq!(m[1].points().len(), 3);
    }

    #[test]
    fn each_fault_is_refused_with_its_line() {
        let cases = [
            (
                "A 1 2 0 0.9 1.6 S\n0.1 10\n0.1 5\n0.2 0\n",
                3,
                "does not increase",
            ),
            ("A 1 2 0 0.9 1.6 S\n0.1 -10\n0.2 0\n", 2, "negative"),
            ("A 1 2 0 0.9 S\n0.1 10\n0.2 0\n", 1, "header has 6 fields"),
            (
                "A 1 2 0 1.9 1.6 S\n0.1 10\n0.2 0\n",
                1,
                "above the total mass",
            ),
            ("A 1 2 0 0.9 1.6 S\n", 1, "no thrust data"),
            ("A 1 2 0 0.9 1.6 S\n0.1 10\n0.2 5\n", 3, "zero thrust"),
            ("", 1, "no motor"),
            // A comment written without its ';' is taken for the header.
            (
                "Made by hand\nA 1 2 0 0.9 1.6 S\n0.1 10\n0.2 0\n",
                1,
                "comment lines start with ';'",
            ),
        ];
        for (text, line, what) in cases {
            let LineError {
                line: l,
                message: m,
            } = parse_eng(text).unwrap_err();
            assert_eq!(l, Some(line), "{text:?}: {m}");
            assert!(m.contains(what), "{text:?}: {m}");
        }
    }

    #[test]
    fn latin_1_comments_and_a_named_pick() {
        let dir = tempfile::tempdir().unwrap();
        let f = dir.path().join("two.eng");
        let mut bytes = b"; Schub \xfcber Zeit (ISO-8859-1)\n".to_vec();
        bytes.extend_from_slice(TWO.as_bytes());
        std::fs::write(&f, bytes).unwrap();
        let file = f.display().to_string();
        let e = load(&file).unwrap_err().to_string();
        assert!(e.contains("2 motors (A100, B200)"), "{e}");
        assert_eq!(load(&format!("{file}#B200")).unwrap().name(), "B200");
        let e = load(&format!("{file}#C")).unwrap_err().to_string();
        assert!(e.contains("no motor `C`"), "{e}");
    }

    #[test]
    fn a_csv_table_reads_by_column_name() {
        let c = parse_csv("thrust, t\n1000, 0.05\n0, 0.3\n", "m").unwrap();
        assert_eq!(c.points(), [(0.0, 0.0), (0.05, 1000.0), (0.3, 0.0)]);
        let LineError {
            line: l,
            message: m,
        } = parse_csv("time,thrust\n0.1,5\n", "m").unwrap_err();
        assert_eq!(l, Some(1));
        assert!(m.contains("no `t` column"), "{m}");
        let LineError {
            line: l,
            message: m,
        } = parse_csv("t,thrust\n0.1,5\n0.2,x\n", "m").unwrap_err();
        assert_eq!(l, Some(3));
        assert!(m.contains("not a finite number"), "{m}");
        let LineError { line: l, .. } = parse_csv("t,thrust\n0.1,5\n0.2,3\n", "m").unwrap_err();
        assert_eq!(l, Some(3));
    }
}
