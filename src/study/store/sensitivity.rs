//! sensitivity.json: a Sobol study's indices per design point and metric — S1, ST (and S2 by
//! pair) with the half-widths of their 95 % intervals — and how they were estimated. Read back
//! through [`Sensitivity::check`]: names of the study's parameters and of the table's metrics,
//! finite indices, intervals that are not negative.

use super::{SENSITIVITY_JSON, TableError};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// One parameter's indices; None where the metric does not vary (0/0).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Index {
    /// The uncertain parameter.
    pub name: String,
    /// First-order index and the half-width of its 95 % interval.
    #[serde(rename = "S1")]
    pub s1: Option<f64>,
    #[serde(rename = "S1_conf")]
    pub s1_conf: Option<f64>,
    /// Total index and its half-width.
    #[serde(rename = "ST")]
    pub st: Option<f64>,
    #[serde(rename = "ST_conf")]
    pub st_conf: Option<f64>,
}

/// A pair's second-order index.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Pair {
    /// The two parameters.
    pub a: String,
    pub b: String,
    /// S2 and its half-width.
    #[serde(rename = "S2")]
    pub s2: Option<f64>,
    #[serde(rename = "S2_conf")]
    pub s2_conf: Option<f64>,
}

/// The indices of one metric.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Indices {
    /// Per uncertain parameter, in the spec's order.
    pub parameters: Vec<Index>,
    /// Per pair (second-order studies only).
    #[serde(rename = "S2", default, skip_serializing_if = "Vec::is_empty")]
    pub s2: Vec<Pair>,
}

/// One design point's indices, per metric.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DesignIndices {
    /// The design point's index in the grid.
    pub design: u64,
    /// Its swept values, by factor (empty without axes).
    pub coordinates: std::collections::BTreeMap<String, f64>,
    /// Base samples whose rows were all ok and used; and those left out (a row invalid or
    /// failed), which the estimators cannot use.
    pub used: u64,
    pub dropped: u64,
    /// Per metric.
    pub metrics: std::collections::BTreeMap<String, Indices>,
}

/// sensitivity.json.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "Unchecked")]
pub struct Sensitivity {
    /// Base samples N, rows per base sample, the seed and the bootstrap.
    pub base_samples: u64,
    pub rows_per_base: u64,
    pub seed: u64,
    pub second_order: bool,
    pub confidence: f64,
    pub resamples: usize,
    pub estimators: String,
    /// Per design point.
    pub designs: Vec<DesignIndices>,
}

/// sensitivity.json as read, before [`Sensitivity::check`].
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Unchecked {
    base_samples: u64,
    rows_per_base: u64,
    seed: u64,
    second_order: bool,
    confidence: f64,
    resamples: usize,
    estimators: String,
    designs: Vec<DesignIndices>,
}

impl TryFrom<Unchecked> for Sensitivity {
    type Error = String;
    fn try_from(u: Unchecked) -> Result<Self, String> {
        let s = Sensitivity {
            base_samples: u.base_samples,
            rows_per_base: u.rows_per_base,
            seed: u.seed,
            second_order: u.second_order,
            confidence: u.confidence,
            resamples: u.resamples,
            estimators: u.estimators,
            designs: u.designs,
        };
        s.check().map(|()| s)
    }
}

impl Sensitivity {
    /// Why the indices are not ones a Sobol study writes, if they are not.
    pub fn check(&self) -> Result<(), String> {
        let finite = |what: &str, v: Option<f64>, nonneg: bool| match v {
            Some(x) if !x.is_finite() || (nonneg && x < 0.0) => Err(format!(
                "{what} = {x}: expected a finite number{}",
                if nonneg { " >= 0" } else { "" }
            )),
            _ => Ok(()),
        };
        for (k, d) in self.designs.iter().enumerate() {
            if self.designs[..k].iter().any(|e| e.design == d.design) {
                return Err(format!("design {} appears twice", d.design));
            }
            for (m, ix) in &d.metrics {
                let at = format!("design {}, {m}", d.design);
                if crate::response::metric(m).is_none() {
                    return Err(format!("{at}: `{m}` is not a metric"));
                }
                for p in &ix.parameters {
                    crate::model::ParamRef::new(&p.name).map_err(|e| format!("{at}: {e}"))?;
                    finite(&format!("{at}: S1 of {}", p.name), p.s1, false)?;
                    finite(&format!("{at}: ST of {}", p.name), p.st, false)?;
                    finite(&format!("{at}: S1_conf of {}", p.name), p.s1_conf, true)?;
                    finite(&format!("{at}: ST_conf of {}", p.name), p.st_conf, true)?;
                }
                for q in &ix.s2 {
                    finite(&format!("{at}: S2 of {}-{}", q.a, q.b), q.s2, false)?;
                    finite(
                        &format!("{at}: S2_conf of {}-{}", q.a, q.b),
                        q.s2_conf,
                        true,
                    )?;
                }
            }
        }
        Ok(())
    }
}

/// Writes DIR/sensitivity.json; returns its path.
pub fn write(dir: &Path, s: &Sensitivity) -> Result<PathBuf, TableError> {
    let path = dir.join(SENSITIVITY_JSON);
    let text = serde_json::to_string_pretty(s).expect("indices serialize") + "\n";
    std::fs::write(&path, text).map_err(|e| TableError::Read {
        path: path.clone(),
        message: format!("cannot write: {e}"),
    })?;
    Ok(path)
}

/// Reads DIR/sensitivity.json.
pub fn read(dir: &Path) -> Result<Sensitivity, TableError> {
    let path = dir.join(SENSITIVITY_JSON);
    let err = |message: String| TableError::Read {
        path: path.clone(),
        message,
    };
    let text = std::fs::read_to_string(&path).map_err(|e| err(format!("cannot read: {e}")))?;
    let de = &mut serde_json::Deserializer::from_str(&text);
    serde_path_to_error::deserialize(de).map_err(|e| {
        err(format!(
            "{}: {}: not a sensitivity file tipoff wrote",
            crate::text::json_path(&e.path().to_string()),
            crate::text::without_location(e.inner())
        ))
    })
}
