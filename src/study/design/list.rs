//! A list study's design: exactly the points of a CSV file (Dakota's list parameter study), one
//! row per point, columns named by parameter. It is how a designer runs a hand-picked set of
//! designs, or samples drawn by another tool. The file is read once, into the plan, so a results
//! directory does not depend on it staying where it was. This module owns the file's format.

use super::Design;
use crate::input::LineError;
use crate::model::{Kind, ParamDef, param, param_names, suggest};
use serde::{Deserialize, Serialize};

/// Most points a list may hold.
pub const MAX_LIST_POINTS: usize = 10_000_000;

/// The points of a list study: parameter names and one row of values per point. Built only by
/// [`PointList::new`] (a file's, or a sweep.json's copy), so a list that exists is valid.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "ListRecord", into = "ListRecord")]
pub struct PointList {
    file: String,
    names: Vec<String>,
    rows: Vec<Vec<f64>>,
}

/// A list as stored in sweep.json.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ListRecord {
    file: String,
    names: Vec<String>,
    rows: Vec<Vec<f64>>,
}

impl TryFrom<ListRecord> for PointList {
    type Error = String;
    fn try_from(r: ListRecord) -> Result<Self, String> {
        PointList::new(r.file, r.names, r.rows).map_err(|e| match e.line {
            Some(k) => format!("points row {k}: {}", e.message),
            None => e.message,
        })
    }
}

impl From<PointList> for ListRecord {
    fn from(l: PointList) -> Self {
        ListRecord {
            file: l.file,
            names: l.names,
            rows: l.rows,
        }
    }
}

impl PointList {
    /// A list of `rows` over parameters `names`, or why not (the 1-based row at fault, if one
    /// is): parameters of the table, each once; at least one row, every row a value per name,
    /// finite, whole where the parameter takes whole numbers. A value out of its parameter's
    /// range is kept: that point is invalid, with its reason, like any other.
    pub fn new(file: String, names: Vec<String>, rows: Vec<Vec<f64>>) -> Result<Self, LineError> {
        let defs = defs(&names).map_err(|m| LineError::at(None, m))?;
        if rows.is_empty() {
            return Err(LineError::at(
                None,
                "no points: give one row per point under the header",
            ));
        }
        if rows.len() > MAX_LIST_POINTS {
            return Err(LineError::at(
                None,
                format!("more than {MAX_LIST_POINTS} points; split the list"),
            ));
        }
        for (k, row) in rows.iter().enumerate() {
            check_row(row, &defs).map_err(|m| LineError::at(Some(k + 1), m))?;
        }
        Ok(PointList { file, names, rows })
    }

    /// The file the points came from, as the spec named it.
    pub fn file(&self) -> &str {
        &self.file
    }

    /// The parameters, in the file's column order.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// The values, one row per point (stored units: radians for angles).
    pub fn rows(&self) -> &[Vec<f64>] {
        &self.rows
    }
}

/// The table entries of a header's names: each a parameter, none twice.
fn defs(names: &[String]) -> Result<Vec<&'static ParamDef>, String> {
    let mut defs = Vec::new();
    for (k, name) in names.iter().enumerate() {
        let def = param(name).ok_or_else(|| {
            let names: Vec<&str> = param_names().collect();
            let hint =
                suggest(name, &names).map_or(String::new(), |s| format!(", did you mean `{s}`?"));
            format!(
                "column {}: `{name}` is not a parameter{hint}; the header names parameters: {}",
                k + 1,
                names.join(", ")
            )
        })?;
        if names[..k].contains(name) {
            return Err(format!("column {}: `{name}` appears twice", k + 1));
        }
        defs.push(def);
    }
    if defs.is_empty() {
        return Err("the header names no parameter".into());
    }
    Ok(defs)
}

/// Why a row of values cannot be a point over `defs`.
fn check_row(row: &[f64], defs: &[&ParamDef]) -> Result<(), String> {
    if row.len() != defs.len() {
        return Err(format!(
            "{} values where the header names {}",
            row.len(),
            defs.len()
        ));
    }
    for (&v, def) in row.iter().zip(defs) {
        if !v.is_finite() {
            return Err(format!("{}: {v} is not finite", def.name));
        }
        if def.kind == Kind::Integer && v.fract() != 0.0 {
            return Err(format!(
                "{}: {v}: {} takes whole numbers",
                def.name, def.name
            ));
        }
    }
    Ok(())
}

impl Design for PointList {
    fn len(&self) -> u64 {
        self.rows.len() as u64
    }

    fn factors(&self) -> Vec<&str> {
        self.names.iter().map(String::as_str).collect()
    }

    fn coordinates(&self, index: u64) -> Vec<f64> {
        self.rows[index as usize].clone()
    }
}

/// Reads a points file: a header of parameter names, then rows of values. A value is a number
/// in the parameter's unit, or what `--set` takes (`30 deg`, `body`). A value out of its
/// parameter's range is kept: that point is invalid, with its reason, like any other. Errors
/// carry the 1-based line and what would be valid.
pub fn parse(text: &str, file: &str) -> Result<PointList, LineError> {
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .flexible(true)
        .comment(Some(b'#'))
        .from_reader(text.as_bytes());
    let header = reader
        .headers()
        .map_err(|e| LineError::at(Some(1), format!("cannot read the header: {e}")))?
        .clone();
    let names: Vec<String> = header.iter().map(String::from).collect();
    let defs = defs(&names).map_err(|m| LineError::at(Some(1), m))?;
    let mut rows = Vec::new();
    for (k, rec) in reader.records().enumerate() {
        let rec =
            rec.map_err(|e| LineError::at(e.position().map(|p| p.line() as usize), e.to_string()))?;
        let line = rec.position().map_or(k + 2, |p| p.line() as usize);
        if rec.len() != defs.len() {
            return Err(LineError::at(
                Some(line),
                format!("{} values where the header names {}", rec.len(), defs.len()),
            ));
        }
        let mut row = Vec::with_capacity(defs.len());
        for (field, def) in rec.iter().zip(&defs) {
            let v = def
                .parse_value(field)
                .map_err(|m| LineError::at(Some(line), format!("{}: {m}", def.name)))?;
            row.push(v);
        }
        check_row(&row, &defs).map_err(|m| LineError::at(Some(line), m))?;
        rows.push(row);
        if rows.len() > MAX_LIST_POINTS {
            return Err(LineError::at(
                Some(line),
                format!("more than {MAX_LIST_POINTS} points; split the list"),
            ));
        }
    }
    PointList::new(file.to_string(), names, rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_list_reads_names_units_and_comments() {
        let l = parse(
            "L,d,theta_E\n# a comment\n8,3.7,30 deg\n10, 3.2 ,0.5\n",
            "p.csv",
        )
        .unwrap();
        assert_eq!(l.names(), ["L", "d", "theta_E"]);
        assert_eq!(l.rows()[0], [8.0, 3.7, 30f64.to_radians()]);
        assert_eq!(l.coordinates(1), [10.0, 3.2, 0.5]);
        assert_eq!(l.len(), 2);
    }

    #[test]
    fn bad_lists_are_refused_with_the_line() {
        for (text, line, needle) in [
            ("Lx,d\n8,3\n", Some(1), "did you mean `L`?"),
            ("L,L\n8,3\n", Some(1), "`L` appears twice"),
            ("L,d\n8\n", Some(2), "1 values where the header names 2"),
            ("L,d\n8,3\n9,x\n", Some(3), "d: `x` is not a number"),
            ("L,N\n8,2.5\n", Some(2), "N takes whole numbers"),
            ("L,d\n8,inf\n", Some(2), "d: inf is not finite"),
            ("L,d\n", None, "no points"),
        ] {
            let LineError { line: at, message } = parse(text, "p.csv").unwrap_err();
            assert_eq!(at, line, "{text}: {message}");
            assert!(message.contains(needle), "{text}: {message}");
        }
    }
}
