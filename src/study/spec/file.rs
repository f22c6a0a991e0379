//! Stage one of reading a sweep spec: the JSON as written, checked only for shape (types,
//! unknown fields, duplicate keys, the names of methods and distributions, a unit after an
//! angle's number). Stage two ([`super`]) checks meaning, one section at a time.

use serde::de::{Deserializer, MapAccess, Visitor};
use serde::{Deserialize, Serialize};
use std::fmt;

pub use crate::evaluate::GuidewayChoice;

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
    pub base: Entries<Written>,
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
    /// `"per-sample"` for an integer seed.
    #[serde(default)]
    pub uncertain: Entries<DistributionSpec>,
    /// How many samples of them, drawn how, from which seed.
    #[serde(default)]
    pub samples: Option<SamplesSpec>,
    /// How the charts show the results: contour levels.
    #[serde(default)]
    pub chart: Option<crate::study::plan::ChartSettings>,
}

/// How samples are drawn, as written.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MethodSpec {
    /// Independent uniforms per sample.
    MonteCarlo,
    /// One sample in each of `count` strata of every variable.
    LatinHypercube,
    /// Saltelli's rows for Sobol indices (`count` is the base sample count N).
    Sobol,
}

/// `"samples"` as written.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SamplesSpec {
    /// `monte-carlo`, `latin-hypercube` or `sobol`.
    pub method: MethodSpec,
    /// Samples at every design point (a Sobol study's base samples).
    pub count: u64,
    /// The study's seed.
    #[serde(default)]
    pub seed: u64,
    /// A Sobol study's second-order indices (N (2D + 2) runs instead of N (D + 2)).
    #[serde(default)]
    pub second_order: Option<bool>,
}

/// An uncertain parameter's distribution as written: its fields may carry an angle's unit
/// (`"sd": "0.1 deg"`); a lognormal's sigma is a plain number (it is in log space).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(rename_all = "kebab-case", deny_unknown_fields)]
pub enum DistributionSpec {
    /// `{"normal": {"mean": .., "sd": ..}}`.
    Normal { mean: Written, sd: Written },
    /// `{"truncated-normal": {"mean": .., "sd": .., "low": .., "high": ..}}`.
    TruncatedNormal {
        mean: Written,
        sd: Written,
        low: Written,
        high: Written,
    },
    /// `{"uniform": {"low": .., "high": ..}}`.
    Uniform { low: Written, high: Written },
    /// `{"triangular": {"low": .., "mode": .., "high": ..}}`.
    Triangular {
        low: Written,
        mode: Written,
        high: Written,
    },
    /// `{"lognormal": {"median": .., "sigma": ..}}`.
    Lognormal { median: Written, sigma: f64 },
    /// `"per-sample"`: an integer seed of its own for every sample.
    PerSample,
}

/// The unit an angle was written in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum AngleUnit {
    /// `deg` or `°`.
    Degrees,
    /// `rad`.
    Radians,
}

/// A parameter value as written: a number in the parameter's unit, an angle with its unit
/// (`"30 deg"`, `"0.5 rad"`), or a name (a motor file on a motor axis, a named value such as
/// `"body"`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub enum Written {
    /// A number in the parameter's stored unit.
    Number(f64),
    /// An angle: the number as written, and its unit.
    Angle(f64, AngleUnit),
    /// Any other text.
    Name(String),
}

impl Written {
    /// The text form read: a number followed by `deg`, `°` or `rad` is an angle, anything else
    /// a name.
    pub fn from_text(text: &str) -> Written {
        let t = text.trim();
        for (suffix, unit) in [
            ("deg", AngleUnit::Degrees),
            ("°", AngleUnit::Degrees),
            ("rad", AngleUnit::Radians),
        ] {
            if let Some(n) = t.strip_suffix(suffix)
                && let Ok(v) = n.trim().parse::<f64>()
            {
                return Written::Angle(v, unit);
            }
        }
        Written::Name(text.to_string())
    }

    /// The value in the parameter's stored unit (radians for an angle), or why it is not one of
    /// its values: a unit on a parameter that is not an angle, or a name it does not take.
    pub fn value(&self, def: &crate::model::ParamDef) -> Result<f64, String> {
        match self {
            Written::Number(v) => Ok(*v),
            Written::Angle(v, unit) if def.unit == "rad" => Ok(match unit {
                AngleUnit::Degrees => v.to_radians(),
                AngleUnit::Radians => *v,
            }),
            Written::Angle(..) => Err(format!(
                "only angles take a unit; give {} as a number in {}",
                def.name, def.unit
            )),
            Written::Name(t) if !def.choices.is_empty() => def.parse_value(t),
            // An angle with a unit that is none (`30 degs`): what --set says of it.
            Written::Name(t) if def.unit == "rad" && t.trim().parse::<f64>().is_err() => {
                def.parse_value(t)
            }
            Written::Name(t) if def.unit == "rad" => Err(format!(
                "invalid type: string {t:?}, expected a number, or an angle with its unit (\"30 deg\")"
            )),
            Written::Name(t) => Err(format!(
                "invalid type: string {t:?}, expected a number in {} (only angles take a unit)",
                def.unit
            )),
        }
    }

    /// Whether it was written in degrees.
    pub fn in_degrees(&self) -> bool {
        matches!(self, Written::Angle(_, AngleUnit::Degrees))
    }

    /// The number as written, in the unit it was written in (degrees stay degrees), for
    /// laying a grid out in that unit; None for a name.
    pub fn as_written(&self) -> Option<f64> {
        match self {
            Written::Number(v) | Written::Angle(v, _) => Some(*v),
            Written::Name(_) => None,
        }
    }
}

// By hand rather than untagged, so that anything else (an array, an object) is refused where
// it stands, with what was expected, instead of being buffered and searched.
impl<'de> Deserialize<'de> for Written {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl Visitor<'_> for V {
            type Value = Written;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a number, or a string such as \"30 deg\"")
            }
            fn visit_f64<E>(self, v: f64) -> Result<Written, E> {
                Ok(Written::Number(v))
            }
            fn visit_i64<E>(self, v: i64) -> Result<Written, E> {
                Ok(Written::Number(v as f64))
            }
            fn visit_u64<E>(self, v: u64) -> Result<Written, E> {
                Ok(Written::Number(v as f64))
            }
            fn visit_str<E>(self, v: &str) -> Result<Written, E> {
                Ok(Written::from_text(v))
            }
        }
        d.deserialize_any(V)
    }
}

/// One axis as written: exactly one of `values`, `from`/`to`/`count`, `from`/`to`/`step`. An
/// angle's fields may carry a unit (`"from": "10 deg"`); a `motor` axis lists motor files.
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxisSpec {
    /// Explicit values.
    #[serde(default)]
    pub values: Option<Vec<Written>>,
    /// First value of a range.
    #[serde(default)]
    pub from: Option<Written>,
    /// Last value of a range (inclusive).
    #[serde(default)]
    pub to: Option<Written>,
    /// Number of evenly spaced values from `from` to `to`.
    #[serde(default)]
    pub count: Option<u64>,
    /// Spacing of values from `from` to `to`.
    #[serde(default)]
    pub step: Option<Written>,
    /// `"log"` or `"linear"`: how charts lay the axis out (by default logarithmic where its
    /// values span more than a decade).
    #[serde(default)]
    pub scale: Option<crate::study::design::AxisScale>,
}

/// A JSON object kept in written order that refuses duplicate keys.
#[derive(Debug, Clone, PartialEq)]
pub struct Entries<T>(pub Vec<(String, T)>);

impl<T> Default for Entries<T> {
    fn default() -> Self {
        Entries(Vec::new())
    }
}

impl<T> Entries<T> {
    /// Whether `name` is a key.
    pub fn has(&self, name: &str) -> bool {
        self.0.iter().any(|(k, _)| k == name)
    }

    /// The keys, in written order.
    pub fn keys(&self) -> impl Iterator<Item = &str> {
        self.0.iter().map(|(k, _)| k.as_str())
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
