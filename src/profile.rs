//! Measured rail profiles: a CSV of the running surface's offset from straight, columns `x` and
//! `r` (m, r positive towards the rail) and optionally `r_lateral` (m, the lateral offset),
//! read into the model's [`MeasuredRail`] (natural cubic splines, C²). This module owns the
//! format; refusals name the file and line.

use crate::input::LineError;
use crate::model::MeasuredRail;
use std::path::Path;
use thiserror::Error;

/// A profile file that cannot be used.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{file}{}: {message}", line.map(|l| format!(":{l}")).unwrap_or_default())]
pub struct ProfileError {
    /// The file.
    pub file: String,
    /// The 1-based line at fault, if one is.
    pub line: Option<usize>,
    /// What is wrong and what would be valid.
    pub message: String,
}

/// Reads a profile file.
pub fn load(path: &Path) -> Result<MeasuredRail, ProfileError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| ProfileError {
        file: file.clone(),
        line: None,
        message: format!("cannot read: {e}"),
    })?;
    let name = path
        .file_name()
        .map_or(file.clone(), |n| n.to_string_lossy().into_owned());
    parse(&text, &name).map_err(|e| ProfileError {
        file,
        line: e.line,
        message: e.message,
    })
}

/// A profile from CSV text, or the line at fault and why. An `r_lateral` column (m, positive
/// towards the yaw plane's +t), when the header names one, is the lateral running surface at
/// the same x.
pub fn parse(text: &str, name: &str) -> Result<MeasuredRail, LineError> {
    let lateral = text
        .lines()
        .next()
        .is_some_and(|h| h.split(',').any(|c| c.trim() == "r_lateral"));
    let rows: Vec<(usize, [f64; 3])> = if lateral {
        crate::input::numeric_columns(
            text,
            ["x", "r", "r_lateral"],
            "`x` (m), `r` (m) and `r_lateral` (m)",
        )?
    } else {
        crate::input::numeric_columns(text, ["x", "r"], "`x` (m) and `r` (m)")?
            .into_iter()
            .map(|(n, [x, r])| (n, [x, r, 0.0]))
            .collect()
    };
    let (mut xs, mut rs, mut ts): (Vec<f64>, Vec<f64>, Vec<f64>) = Default::default();
    for (n, [x, r, t]) in rows {
        if let Some(&before) = xs.last()
            && x <= before
        {
            return Err(LineError::at(
                Some(n),
                format!("x = {x} m does not increase (the point before is at {before} m)"),
            ));
        }
        xs.push(x);
        rs.push(r);
        ts.push(t);
    }
    // The model's own checks (the count of points): the same a sweep.json's copy passes.
    let rail = MeasuredRail::new(name, xs, rs).map_err(|m| LineError::at(None, m))?;
    if lateral {
        rail.with_lateral(ts).map_err(|m| LineError::at(None, m))
    } else {
        Ok(rail)
    }
}

#[cfg(test)]
mod tests {
    use super::{LineError, parse};

    #[test]
    fn a_profile_reads_by_column_and_refuses_what_is_wrong() {
        let p = parse("r,x\n0,0\n0.001,1\n0,2\n-0.001,3\n", "p").unwrap();
        assert_eq!(p.x(), [0.0, 1.0, 2.0, 3.0]);
        let LineError {
            line: l,
            message: m,
        } = parse("x,r\n0,0\n1,0\n1,0\n2,0\n", "p").unwrap_err();
        assert_eq!(l, Some(4));
        assert!(m.contains("does not increase"), "{m}");
        let LineError { line: l, .. } = parse("x,y\n0,0\n", "p").unwrap_err();
        assert_eq!(l, Some(1));
        let LineError { message: m, .. } = parse("x,r\n0,0\n1,0\n", "p").unwrap_err();
        assert!(m.contains("at least 4"), "{m}");
        assert!(p.lateral().is_none());
    }

    /// An `r_lateral` column is the lateral surface at the same x; a bad cell in it is refused
    /// with its line.
    #[test]
    fn a_lateral_column_is_read_beside_r() {
        let p = parse(
            "x,r,r_lateral\n0,0,0\n1,0.001,-0.002\n2,0,0\n3,-0.001,0.002\n",
            "p",
        )
        .unwrap();
        let lateral = p.lateral().unwrap();
        assert_eq!(
            (lateral.x(), lateral.r()),
            (p.x(), &[0.0, -0.002, 0.0, 0.002][..])
        );
        assert_eq!(lateral.at(1.0).0, -0.002);
        let LineError {
            line: l,
            message: m,
        } = parse("x,r,r_lateral\n0,0,0\n1,0,x\n", "p").unwrap_err();
        assert_eq!(l, Some(3));
        assert!(m.contains("r_lateral `x`"), "{m}");
    }
}
