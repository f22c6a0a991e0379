//! Python values into the library's inputs, through the parsers the CLI uses, and the library's
//! outputs into Python values.

use crate::TipoffError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyList, PyString};
use serde_json::Value;
use std::path::PathBuf;
use std::sync::Arc;
use tipoff::evaluate::GuidewayChoice;
use tipoff::model::{Conventions, Drive, MeasuredRail, Params, ThrustCurve, param};

/// A [`TipoffError`] carrying the library's message.
pub fn fail(message: impl std::fmt::Display) -> PyErr {
    TipoffError::new_err(message.to_string())
}

/// A parameter's value as Python gave it: a number, or text the CLI's `--set` reads (`30 deg`,
/// `body`).
pub enum Given {
    Number(f64),
    Text(String),
}

impl Given {
    pub fn of(value: &Bound<'_, PyAny>) -> PyResult<Given> {
        if value.is_instance_of::<PyString>() {
            return Ok(Given::Text(value.extract()?));
        }
        value.extract::<f64>().map(Given::Number).map_err(|_| {
            let kind = value
                .get_type()
                .name()
                .map_or_else(|_| "?".to_string(), |n| n.to_string());
            pyo3::exceptions::PyTypeError::new_err(format!(
                "a parameter value is a number or a string such as '30 deg', not {kind}"
            ))
        })
    }

    /// The number parameter `name` takes for it (text read by the parameter table's parser, as
    /// `--set` reads it); a name that is no parameter is left for [`Params::set`] to refuse.
    pub fn number(&self, name: &str) -> Result<f64, String> {
        match (self, param(name)) {
            (Given::Number(x), _) => Ok(*x),
            (Given::Text(t), Some(def)) => def.parse_value(t),
            (Given::Text(_), None) => Ok(f64::NAN),
        }
    }
}

/// Sets parameter `name` of `params` to the Python `value`, as `--set NAME=VALUE` would; the
/// refusal is located as `name=value`.
pub fn set_param(params: &mut Params, name: &str, value: &Bound<'_, PyAny>) -> PyResult<()> {
    let x = Given::of(value)?
        .number(name)
        .map_err(|m| fail(format!("{}: {m}", located(name, value))))?;
    params
        .set(name, x)
        .map_err(|e| fail(format!("{}: {e}", located(name, value))))
}

/// `name=value`, the value as Python writes it: where a keyword argument was given.
pub fn located(name: &str, value: &Bound<'_, PyAny>) -> String {
    let repr = value.repr().map_or_else(|_| "?".into(), |r| r.to_string());
    format!("{name}={repr}")
}

/// How the runs go besides their parameters, read from the keyword arguments.
pub struct Setup {
    pub conventions: Conventions,
    pub guideway: GuidewayChoice,
    pub motor: Option<Arc<ThrustCurve>>,
    pub rail_profile: Option<Arc<MeasuredRail>>,
}

impl Setup {
    /// Reads the conventions and guideway by name, and the motor (`FILE` or `FILE#NAME`) and rail
    /// profile files; with a motor, a parameter of the paper's ramp among `given` (each its
    /// name and where it was given) is refused.
    pub fn new(
        conventions: Option<&str>,
        guideway: Option<&str>,
        motor: Option<String>,
        rail_profile: Option<PathBuf>,
        given: &[(&str, String)],
    ) -> PyResult<Setup> {
        let conventions = match conventions {
            None => Conventions::default(),
            Some(c) => c
                .parse()
                .map_err(|m| fail(format!("conventions={c:?}: {m}")))?,
        };
        let guideway = match guideway {
            None => GuidewayChoice::default(),
            Some(g) => serde_json::from_value(Value::String(g.into()))
                .map_err(|e| fail(format!("guideway={g:?}: {e}")))?,
        };
        let motor = match motor {
            None => None,
            Some(m) => {
                let ramp = given
                    .iter()
                    .find(|(n, _)| tipoff::motor::RAMP_ONLY.contains(n));
                if let Some((name, at)) = ramp {
                    let why = tipoff::motor::ramp_only_refusal(name, &format!("motor='{m}'"));
                    return Err(fail(format!("{at}: {why}")));
                }
                Some(Arc::new(tipoff::motor::load(&m).map_err(fail)?))
            }
        };
        let rail_profile = match rail_profile {
            None => None,
            Some(p) => Some(Arc::new(tipoff::profile::load(&p).map_err(fail)?)),
        };
        Ok(Setup {
            conventions,
            guideway,
            motor,
            rail_profile,
        })
    }

    /// The library's setup of a run (what Python does not choose at the library's defaults).
    // The update is for fields the library gains (new run options): they take their defaults
    // here rather than break this crate's build, which the root's `cargo test` does not make.
    #[allow(clippy::needless_update)]
    pub fn setup(&self) -> tipoff::evaluate::Setup {
        tipoff::evaluate::Setup {
            conventions: self.conventions,
            guideway: self.guideway,
            drive: self.motor.clone().map_or(Drive::Thrust, Drive::Motor),
            rail_profile: self.rail_profile.clone(),
            ..Default::default()
        }
    }
}

/// A JSON value as the Python value `json.loads` would make of its text.
pub fn json_to_py<'py>(py: Python<'py>, v: &Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => PyBool::new(py, *b).to_owned().into_any(),
        Value::Number(n) => match (n.as_i64(), n.as_u64()) {
            (Some(i), _) => i.into_pyobject(py)?.into_any(),
            (None, Some(u)) => u.into_pyobject(py)?.into_any(),
            _ => n.as_f64().unwrap_or(f64::NAN).into_pyobject(py)?.into_any(),
        },
        Value::String(s) => PyString::new(py, s).into_any(),
        Value::Array(items) => {
            let items = items
                .iter()
                .map(|x| json_to_py(py, x))
                .collect::<PyResult<Vec<_>>>()?;
            PyList::new(py, items)?.into_any()
        }
        Value::Object(map) => {
            let d = PyDict::new(py);
            for (k, x) in map {
                d.set_item(k, json_to_py(py, x)?)?;
            }
            d.into_any()
        }
    })
}

/// A column of values written as CSV fields: numbers (an empty field is NaN) or text.
pub enum Column {
    Numbers(Vec<f64>),
    Text(Vec<String>),
}

impl Column {
    /// The fields as numbers if every non-empty one reads as one, else as text.
    pub fn of(fields: Vec<String>) -> Column {
        let numbers: Option<Vec<f64>> = fields
            .iter()
            .map(|f| {
                if f.is_empty() {
                    Some(f64::NAN)
                } else {
                    f.parse().ok()
                }
            })
            .collect();
        match numbers {
            Some(n) => Column::Numbers(n),
            None => Column::Text(fields),
        }
    }

    pub fn to_py<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        match self {
            Column::Numbers(v) => PyList::new(py, v),
            Column::Text(v) => PyList::new(py, v),
        }
    }
}

/// Rows of CSV fields under `names` as a dict of columns, each of numbers or of text.
pub fn columns<'py, const K: usize>(
    py: Python<'py>,
    names: &[&str; K],
    rows: impl Iterator<Item = [String; K]>,
) -> PyResult<Bound<'py, PyDict>> {
    let mut fields: [Vec<String>; K] = std::array::from_fn(|_| Vec::new());
    for row in rows {
        for (col, f) in fields.iter_mut().zip(row) {
            col.push(f);
        }
    }
    let out = PyDict::new(py);
    for (name, col) in names.iter().zip(fields) {
        out.set_item(name, Column::of(col).to_py(py)?)?;
    }
    Ok(out)
}
