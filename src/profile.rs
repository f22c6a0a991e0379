//! Measured rail profiles: a CSV of the running surface's offset from straight, columns `x` and
//! `r` (m, r positive towards the rail), read into the model's [`MeasuredRail`] (a natural
//! cubic spline, C²). This module owns the format; refusals name the file and line.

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

/// A profile from CSV text, or the line at fault and why.
pub fn parse(text: &str, name: &str) -> Result<MeasuredRail, LineError> {
    let rows = crate::input::numeric_columns(text, ["x", "r"], "`x` (m) and `r` (m)")?;
    let (mut xs, mut rs): (Vec<f64>, Vec<f64>) = (Vec::new(), Vec::new());
    for (n, [x, r]) in rows {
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
    }
    // The model's own checks (the count of points): the same a sweep.json's copy passes.
    MeasuredRail::new(name, xs, rs).map_err(|m| LineError::at(None, m))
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
    }
}
