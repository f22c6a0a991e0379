//! Stage one of reading a sweep spec: the JSON as written, checked only for shape (types,
//! unknown fields, duplicate keys). Stage two, [`super::plan`], checks meaning.

use serde::de::{Deserializer, MapAccess, Visitor};
use serde::{Deserialize, Serialize};
use std::fmt;

/// A sweep spec file exactly as written.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpecFile {
    /// Name of the sweep; results go to `results/<name>/` by default.
    pub name: String,
    /// What the sweep is for.
    #[serde(default)]
    pub description: String,
    /// Parameter values overriding Table 1 (same names as `tipoff simulate --set`).
    #[serde(default)]
    pub base: Entries<Quantity>,
    /// Swept parameters, the first written varying slowest.
    #[serde(default)]
    pub axes: Entries<AxisSpec>,
    /// `consistent` (default) or `paper`.
    #[serde(default)]
    pub conventions: crate::model::Conventions,
    /// `elastic` (default), `rigid` or `both`.
    #[serde(default)]
    pub guideway: GuidewayChoice,
    /// When given, d1 = cg_fraction · d at every point.
    #[serde(default)]
    pub cg_fraction: Option<f64>,
    /// A motor file (RASP .eng, `FILE#NAME` for one of several, or a CSV thrust table),
    /// relative to the spec's directory; it replaces the paper's ramp (P_max, t_b).
    #[serde(default)]
    pub motor: Option<String>,
    /// A list study: a CSV of points (a header of parameter names, one row per point), relative
    /// to the spec's directory; instead of `axes`.
    #[serde(default)]
    pub points: Option<String>,
    /// A measured rail profile (CSV of x and r, m), relative to the spec's directory.
    #[serde(default)]
    pub rail_profile: Option<String>,
    /// Uncertain parameters: `{"normal": {"mean": 1, "sd": 0.02}}` and the like, or
    /// `"per-sample"` for an integer seed (checked in stage two).
    #[serde(default)]
    pub uncertain: Entries<serde_json::Value>,
    /// How many samples of them, drawn how, from which seed.
    #[serde(default)]
    pub samples: Option<SamplesSpec>,
}

/// `"samples"` as written.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SamplesSpec {
    /// `monte-carlo`, `latin-hypercube` or `sobol`.
    pub method: String,
    /// Samples at every design point.
    pub count: u64,
    /// The study's seed.
    #[serde(default)]
    pub seed: u64,
    /// A Sobol study's second-order indices (N (2D + 2) runs instead of N (D + 2)).
    #[serde(default)]
    pub second_order: Option<bool>,
}

/// A parameter value as written: a number, or a string with a unit for an angle ("30 deg"),
/// or a motor file on a motor axis.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Quantity {
    /// A number in the parameter's unit.
    Number(f64),
    /// A number with its unit, e.g. "30 deg".
    Text(String),
}

// By hand rather than untagged, so that anything else (an array, an object) is refused where
// it stands, with what was expected, instead of being buffered and searched.
impl<'de> Deserialize<'de> for Quantity {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl Visitor<'_> for V {
            type Value = Quantity;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a number, or a string such as \"30 deg\"")
            }
            fn visit_f64<E>(self, v: f64) -> Result<Quantity, E> {
                Ok(Quantity::Number(v))
            }
            fn visit_i64<E>(self, v: i64) -> Result<Quantity, E> {
                Ok(Quantity::Number(v as f64))
            }
            fn visit_u64<E>(self, v: u64) -> Result<Quantity, E> {
                Ok(Quantity::Number(v as f64))
            }
            fn visit_str<E>(self, v: &str) -> Result<Quantity, E> {
                Ok(Quantity::Text(v.to_string()))
            }
        }
        d.deserialize_any(V)
    }
}

/// One axis as written: exactly one of `values`, `from`/`to`/`count`, `from`/`to`/`step`. An
/// angle's fields may carry a unit (`"from": "10 deg"`); a `motor` axis lists motor files.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxisSpec {
    /// Explicit values.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub values: Option<Vec<Quantity>>,
    /// First value of a range.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub from: Option<Quantity>,
    /// Last value of a range (inclusive).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub to: Option<Quantity>,
    /// Number of evenly spaced values from `from` to `to`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub count: Option<u64>,
    /// Spacing of values from `from` to `to`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub step: Option<Quantity>,
}

pub use crate::evaluate::GuidewayChoice;

/// A JSON object kept in written order that refuses duplicate keys.
#[derive(Debug, Clone, PartialEq)]
pub struct Entries<T>(pub Vec<(String, T)>);

impl<T> Default for Entries<T> {
    fn default() -> Self {
        Entries(Vec::new())
    }
}

impl<'de, T: Deserialize<'de>> Deserialize<'de> for Entries<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V<T>(std::marker::PhantomData<T>);
        impl<'de, T: Deserialize<'de>> Visitor<'de> for V<T> {
            type Value = Entries<T>;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("an object")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Self::Value, A::Error> {
                let mut out: Vec<(String, T)> = Vec::new();
                while let Some(key) = map.next_key::<String>()? {
                    if out.iter().any(|(k, _)| *k == key) {
                        return Err(serde::de::Error::custom(format!(
                            "duplicate key `{key}`: each parameter may appear once"
                        )));
                    }
                    let value = map.next_value::<T>()?;
                    out.push((key, value));
                }
                Ok(Entries(out))
            }
        }
        d.deserialize_map(V(std::marker::PhantomData))
    }
}
