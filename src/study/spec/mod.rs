//! Reading a spec file into a [`Plan`]: stage one ([`file`]) is the JSON's shape, stage two one
//! validator per section — [`base`], [`axes`], [`samples`] (uncertain parameters and how they are
//! drawn), [`inputs`] (the motor, rail profile and points files) — each refusing what is wrong at
//! its JSON path with what would be valid, and then [`Plan::new`], which checks the sections
//! together exactly as it checks a plan read back from a sweep.json.

pub mod axes;
pub mod base;
pub mod file;
pub mod inputs;
pub mod samples;

pub use file::{AxisSpec, Entries, SpecFile, Written};

use super::design::{Grid, Space};
use super::plan::{Parts, Plan};
use crate::model::suggest;
pub use crate::text::{json_path, without_location};
use std::path::Path;
use thiserror::Error;

/// A spec that cannot be run, located in its file.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{file}: {path}: {message}")]
pub struct SpecError {
    /// The spec file.
    pub file: String,
    /// JSON path of the bad value, e.g. `$.axes.L.count`.
    pub path: String,
    /// What is wrong and what would be valid.
    pub message: String,
}

/// A section validator's refusal: the JSON path below the spec's root (`axes.L.count`) and why.
#[derive(Debug, Clone, PartialEq)]
pub struct Refusal {
    /// Path below `$`, without the leading `$.`.
    pub path: String,
    /// What is wrong and what would be valid.
    pub message: String,
}

impl Refusal {
    /// A refusal at `path` (below `$`).
    pub fn at(path: impl Into<String>, message: impl Into<String>) -> Refusal {
        Refusal {
            path: path.into(),
            message: message.into(),
        }
    }

    /// The refusal of a field below `parent` (its path, `.count`, appended to the parent's).
    pub fn below(self, parent: &str) -> Refusal {
        Refusal {
            path: format!("{parent}{}", self.path),
            message: self.message,
        }
    }
}

impl Plan {
    /// Reads and validates a spec file.
    pub fn from_file(path: &Path, max_points: u64) -> Result<Plan, SpecError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| SpecError {
            file: file.clone(),
            path: "$".into(),
            message: format!("cannot read the spec: {e}"),
        })?;
        Plan::from_str(&text, &file, max_points)
    }

    /// Parses and validates spec text; `file` names it in errors (and spec-relative files are
    /// found beside it).
    pub fn from_str(text: &str, file: &str, max_points: u64) -> Result<Plan, SpecError> {
        let de = &mut serde_json::Deserializer::from_str(text);
        let spec: SpecFile = serde_path_to_error::deserialize(de).map_err(|e| {
            let path = e.path().to_string();
            let inner = e.into_inner();
            let (path, message) = if inner.is_syntax() || inner.is_eof() {
                // Where the text stops being JSON is a line and column, not a path (the path
                // of a half-read value would end in `?`).
                ("$".to_string(), malformed(&inner))
            } else {
                (json_path(&path), hint_fields(&without_location(&inner)))
            };
            SpecError {
                file: file.to_string(),
                path,
                message,
            }
        })?;
        Plan::from_spec(spec, file, max_points)
    }

    /// Validates a parsed spec, section by section, then as a whole.
    pub fn from_spec(spec: SpecFile, file: &str, max_points: u64) -> Result<Plan, SpecError> {
        let located = |r: Refusal| SpecError {
            file: file.to_string(),
            path: json_path(&r.path),
            message: r.message,
        };
        let spec_file = Path::new(file);
        let (base, mut degrees) = base::base(&spec).map_err(located)?;
        let axes = axes::axes(&spec, spec_file, max_points).map_err(located)?;
        degrees.extend(axes.degrees);
        let inputs = inputs::inputs(&spec, spec_file).map_err(located)?;
        let kind = samples::kind(&spec, &axes.axes).map_err(located)?;
        let space = match inputs.list {
            Some(l) => Space::List(l),
            None => Space::Grid(Grid { axes: axes.axes }),
        };
        Plan::new(
            Parts {
                name: spec.name,
                description: spec.description,
                base,
                space,
                kind,
                conventions: spec.conventions,
                guideway: spec.guideway,
                cg_fraction: spec.cg_fraction,
                motor: inputs.motor,
                motors: axes.motors,
                rail_profile: inputs.rail_profile,
                degrees,
                chart: spec.chart.unwrap_or_default(),
            },
            max_points,
        )
        .map_err(|e| located(Refusal::at(e.path, e.message)))
    }
}

/// "malformed JSON at line 2, column 27: trailing comma" (serde_json's message without its own
/// copy of the location).
fn malformed(e: &serde_json::Error) -> String {
    format!(
        "malformed JSON at line {}, column {}: {}",
        e.line(),
        e.column(),
        without_location(e)
    )
}

/// serde's "unknown field" and "unknown variant" messages, with the nearest valid name.
fn hint_fields(msg: &str) -> String {
    for kind in ["unknown field `", "unknown variant `"] {
        if let Some(rest) = msg.strip_prefix(kind)
            && let Some((name, tail)) = rest.split_once('`')
        {
            let expected: Vec<&str> = tail.split('`').skip(1).step_by(2).collect();
            if let Some(s) = suggest(name, &expected) {
                return format!("{msg}; did you mean `{s}`?");
            }
        }
    }
    msg.to_string()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::design::Design;

    #[test]
    fn first_axis_varies_slowest() {
        let p = Plan::from_str(
            r#"{"name": "g", "axes": {"L": {"values": [6, 7]}, "d": {"values": [3, 3.5, 4]}}}"#,
            "g",
            100,
        )
        .unwrap();
        assert_eq!(p.points(), 6);
        assert_eq!(p.coordinates(0), vec![6.0, 3.0]);
        assert_eq!(p.coordinates(2), vec![6.0, 4.0]);
        assert_eq!(p.coordinates(3), vec![7.0, 3.0]);
        assert_eq!(p.params(4).l, 7.0);
        assert_eq!(p.params(4).d, 3.5);
        assert_eq!(p.params(4).d1, 2.5, "d1 stays fixed without cg_fraction");
    }

    #[test]
    fn count_ranges_end_exactly_on_to() {
        let p = Plan::from_str(
            r#"{"name": "g", "axes": {"L": {"from": 6, "to": 12, "count": 41}}}"#,
            "g",
            100,
        )
        .unwrap();
        let v = &p.axes()[0].values;
        assert_eq!((v[0], v[40], v.len()), (6.0, 12.0, 41));
        assert_eq!(v[20], 9.0);
        let p = Plan::from_str(
            r#"{"name": "g", "axes": {"d": {"from": 2.6, "to": 5.6, "step": 0.1}}}"#,
            "g",
            100,
        )
        .unwrap();
        assert_eq!(
            p.axes()[0].values[2],
            2.8,
            "not 2.6 + 2 * 0.1 = 2.8000000000000003"
        );
        assert_eq!(p.axes()[0].values.len(), 31);
        assert_eq!(p.grid().unwrap().len(), 31);
    }

    #[test]
    fn fingerprint_follows_the_resolved_spec() {
        let a = Plan::from_str(r#"{"name": "g", "base": {"L": 8}}"#, "g", 10).unwrap();
        let b = Plan::from_str(r#"{"name": "g"}"#, "g", 10).unwrap();
        let c = Plan::from_str(r#"{"name": "g", "base": {"L": 9}}"#, "g", 10).unwrap();
        assert_eq!(a.fingerprint(), b.fingerprint(), "L = 8 is Table 1's value");
        assert_ne!(a.fingerprint(), c.fingerprint());
    }

    /// A plan read back from its sweep.json form is the plan written, and a damaged copy is
    /// refused by the checks a spec passes, with where and why.
    #[test]
    fn a_plan_reads_back_through_the_spec_checks() {
        let p = Plan::from_str(
            r#"{"name": "g", "axes": {"L": {"values": [6, 7]}, "theta_E": {"values": ["10 deg", "20 deg"]}},
                "uncertain": {"m": {"normal": {"mean": 1600, "sd": 10}}},
                "samples": {"method": "latin-hypercube", "count": 4, "seed": 3}}"#,
            "g",
            100,
        )
        .unwrap();
        let text = serde_json::to_string(&p).unwrap();
        let back: Plan = serde_json::from_str(&text).unwrap();
        assert_eq!(back, p);
        assert_eq!(back.coordinates(5), p.coordinates(5));
        for (from, to, want) in [
            ("\"points\":16", "\"points\":17", "points 17 does not match"),
            (
                "\"values\":[6.0,7.0]",
                "\"values\":[6.0,6.0]",
                "repeated value",
            ),
            ("\"name\":\"L\"", "\"name\":\"Lx\"", "did you mean `L`?"),
            ("\"count\":4", "\"count\":0", "expected 1 to"),
            ("\"sd\":10.0", "\"sd\":-1.0", "sd > 0"),
            (
                "\"degrees\":[\"theta_E\"]",
                "\"degrees\":[\"L\"]",
                "not an angle",
            ),
            (
                "\"name\":\"g\"",
                "\"name\":\"../g\"",
                "not a valid sweep name",
            ),
            ("\"L\":8.0", "\"L\":-8.0", "every point would be invalid"),
        ] {
            assert!(text.contains(from), "{from} in {text}");
            let bad = text.replacen(from, to, 1);
            let e = serde_json::from_str::<Plan>(&bad).unwrap_err().to_string();
            assert!(e.contains(want), "{to}: {e}");
        }
    }
}
