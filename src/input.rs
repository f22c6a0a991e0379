//! Parameter values given by users, as `NAME=VALUE` or a JSON object of names to numbers.
//! Errors name where the value came from, its JSON path, and what would be valid.

use crate::model::{Params, param_list};
use std::path::PathBuf;
use thiserror::Error;

/// Where parameter values came from, for error messages.
#[derive(Debug, Clone, PartialEq)]
pub enum ParamSource {
    /// A file on disk.
    File(PathBuf),
    /// Inline text (tests, stdin).
    Inline,
}

impl std::fmt::Display for ParamSource {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ParamSource::File(p) => write!(f, "{}", p.display()),
            ParamSource::Inline => f.write_str("<input>"),
        }
    }
}

/// A bad parameter value, located.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum InputError {
    /// The text is not JSON.
    #[error("{source_name}: invalid JSON at line {line}, column {column}: {message}")]
    Json {
        /// File.
        source_name: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// serde_json's message.
        message: String,
    },
    /// A value of the wrong type or range, or an unknown name.
    #[error("{source_name}: {path}: {message}")]
    Field {
        /// File.
        source_name: String,
        /// JSON path, e.g. `$.base.L`.
        path: String,
        /// What is wrong and what would be valid.
        message: String,
    },
    /// `--set` text that is not NAME=VALUE.
    #[error(
        "--set {text}: expected NAME=VALUE with a number (an angle may take deg: theta_E=30deg), e.g. --set L=10; names: {}",
        param_list()
    )]
    Assignment {
        /// The text given.
        text: String,
    },
    /// `--set NAME=VALUE` whose value its parameter cannot read.
    #[error("--set {text}: {message}")]
    Value {
        /// The text given.
        text: String,
        /// What is wrong and what would be valid.
        message: String,
    },
}

/// Parses `NAME=VALUE`.
pub fn parse_assignment(text: &str) -> Result<(String, f64), InputError> {
    let bad = || InputError::Assignment {
        text: text.to_string(),
    };
    let (name, value) = text.split_once('=').ok_or_else(bad)?;
    let name = name.trim();
    // Angles may carry a unit (theta_E=30deg); an unknown name is the setter's to report.
    let value = match crate::model::param(name) {
        Some(def) => def
            .parse_value(value)
            .map_err(|message| InputError::Value {
                text: text.to_string(),
                message,
            })?,
        None => value.trim().parse().map_err(|_| bad())?,
    };
    Ok((name.to_string(), value))
}

/// Applies a JSON object of parameter values (`{"L": 10, ...}`) to `params`.
pub fn apply_json(params: &mut Params, text: &str, source: &ParamSource) -> Result<(), InputError> {
    let value: serde_json::Value = serde_json::from_str(text).map_err(|e| InputError::Json {
        source_name: source.to_string(),
        line: e.line(),
        column: e.column(),
        message: e.to_string(),
    })?;
    apply_value(params, &value, "$", source)
}

/// Applies an already parsed JSON object found at `path` in `source`.
pub fn apply_value(
    params: &mut Params,
    value: &serde_json::Value,
    path: &str,
    source: &ParamSource,
) -> Result<(), InputError> {
    let field = |path: String, message: String| InputError::Field {
        source_name: source.to_string(),
        path,
        message,
    };
    let obj = value.as_object().ok_or_else(|| {
        field(
            path.to_string(),
            format!(
                "expected an object of parameter values, found {}",
                kind(value)
            ),
        )
    })?;
    // A sweep's spec given where parameter values are asked for: say what it is.
    if path == "$" && (obj.contains_key("axes") || obj.contains_key("base")) {
        return Err(field(
            path.to_string(),
            "this is a sweep's spec (it has `axes` or `base`), not an object of parameter \
             values: run it with `tipoff sweep FILE`, or give {\"L\": 10, ...}"
                .into(),
        ));
    }
    for (name, v) in obj {
        let here = format!("{path}.{name}");
        // An angle may be written with its unit ("30 deg").
        let text_angle = match (v.as_str(), crate::model::param(name)) {
            (Some(t), Some(def)) if def.takes_text() => {
                Some(def.parse_value(t).map_err(|m| field(here.clone(), m))?)
            }
            _ => None,
        };
        let x = v.as_f64().or(text_angle).ok_or_else(|| {
            field(
                here.clone(),
                format!("expected a number, found {}", kind(v)),
            )
        })?;
        params
            .set(name, x)
            .map_err(|e| field(here, e.to_string()))?;
    }
    Ok(())
}

/// A short description of a JSON value's type.
pub fn kind(v: &serde_json::Value) -> &'static str {
    match v {
        serde_json::Value::Null => "null",
        serde_json::Value::Bool(_) => "a boolean",
        serde_json::Value::Number(_) => "a number",
        serde_json::Value::String(_) => "a string",
        serde_json::Value::Array(_) => "an array",
        serde_json::Value::Object(_) => "an object",
    }
}

/// A file named in a spec: relative paths are relative to the spec's directory.
pub fn relative_to(spec_file: &std::path::Path, file: &str) -> PathBuf {
    let p = std::path::Path::new(file);
    if p.is_absolute() {
        p.to_path_buf()
    } else {
        spec_file
            .parent()
            .unwrap_or(std::path::Path::new(""))
            .join(p)
    }
}

/// A line-located refusal of a data file: the 1-based line at fault (if one is) and why.
#[derive(Debug, Clone, PartialEq)]
pub struct LineError {
    /// The 1-based line at fault, if one is.
    pub line: Option<usize>,
    /// What is wrong and what would be valid.
    pub message: String,
}

impl LineError {
    /// A refusal at `line` (or of the whole file, with None).
    pub fn at(line: impl Into<Option<usize>>, message: impl Into<String>) -> LineError {
        LineError {
            line: line.into(),
            message: message.into(),
        }
    }
}

/// The columns `wanted` of a CSV text with a header row, found by name and read as finite
/// numbers: each row with its 1-based line number. `described` names the columns for the error
/// when one is missing ("`t` (s) and `thrust` (N)"). Errors carry the line at fault.
pub fn numeric_columns<const K: usize>(
    text: &str,
    wanted: [&str; K],
    described: &str,
) -> Result<Vec<(usize, [f64; K])>, LineError> {
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let header = reader
        .headers()
        .map_err(|e| LineError::at(1, format!("cannot read the header: {e}")))?
        .clone();
    let mut cols = [0usize; K];
    for (c, want) in cols.iter_mut().zip(wanted) {
        *c = header.iter().position(|h| h == want).ok_or_else(|| {
            LineError::at(
                1,
                format!(
                    "no `{want}` column; the header must name {described}, found: {}",
                    header.iter().collect::<Vec<_>>().join(", ")
                ),
            )
        })?;
    }
    let mut rows = Vec::new();
    for (k, row) in reader.records().enumerate() {
        let n = k + 2;
        let row = row.map_err(|e| LineError::at(n, e.to_string()))?;
        let mut v = [0.0; K];
        for ((x, &c), name) in v.iter_mut().zip(&cols).zip(wanted) {
            let f = row.get(c).unwrap_or("");
            *x = f
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| LineError::at(n, format!("{name} `{f}` is not a finite number")))?;
        }
        rows.push((n, v));
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn json_errors_are_located() {
        let mut p = Params::default();
        let e = apply_json(&mut p, "{\"L\": \"ten\"}", &ParamSource::Inline).unwrap_err();
        assert_eq!(
            e.to_string(),
            "<input>: $.L: expected a number, found a string"
        );
        let e = apply_json(&mut p, "{\"Lx\": 1}", &ParamSource::Inline).unwrap_err();
        assert!(
            e.to_string()
                .contains("$.Lx: unknown parameter `Lx`, did you mean `L`?"),
            "{e}"
        );
        let e = apply_json(&mut p, "{\"L\": 1,\n}", &ParamSource::Inline).unwrap_err();
        assert!(e.to_string().contains("line 2"), "{e}");
        apply_json(&mut p, "{\"L\": 10, \"N\": 20}", &ParamSource::Inline).unwrap();
        assert_eq!((p.l, p.n), (10.0, 20));
    }

    #[test]
    fn assignments() {
        assert_eq!(parse_assignment("L=10").unwrap(), ("L".into(), 10.0));
        assert!(parse_assignment("L").is_err());
        assert!(parse_assignment("L=x").is_err());
    }
}
