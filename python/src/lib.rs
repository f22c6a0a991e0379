//! `tipoff._engine`: the compiled half of the Python package, a thin layer over the tipoff
//! crate. Every parameter, metric, file format, check and message is the library's: this crate
//! only turns Python values into the library's inputs (through the parsers the CLI uses) and its
//! outputs into Python values. The pure-Python package `tipoff` wraps it in the public API and
//! builds the DataFrames.

mod convert;
mod study;

use convert::{Setup, fail, json_to_py, set_param};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;
use tipoff::evaluate::GuidewayChoice;
use tipoff::model::{Guideway, Params};
use tipoff::response::{HISTORY_COLUMNS, History, Report};

pyo3::create_exception!(
    tipoff,
    TipoffError,
    pyo3::exceptions::PyValueError,
    "A refusal of tipoff's: a bad parameter, motor file, rail profile, points table or spec, or \
     a results directory that is not this call's to write; the message is the CLI's."
);

/// The parameter and metric tables, as `tipoff params --json` prints them.
#[pyfunction]
fn reference(py: Python<'_>) -> PyResult<Bound<'_, PyAny>> {
    json_to_py(py, &tipoff::reference::json())
}

/// Table 1 with `params` (names and Python values) set as `--set` sets them.
fn params_of(params: &[(String, Bound<'_, PyAny>)]) -> PyResult<Params> {
    let mut p = Params::default();
    for (name, value) in params {
        set_param(&mut p, name, value)?;
    }
    Ok(p)
}

/// The one guideway a single simulation runs on.
fn one_guideway(setup: &Setup) -> PyResult<Guideway> {
    match setup.guideway {
        GuidewayChoice::Elastic => Ok(Guideway::Elastic),
        GuidewayChoice::Rigid => Ok(Guideway::Rigid),
        GuidewayChoice::Both => Err(fail(
            "guideway='both': simulate runs one guideway, elastic or rigid (simulate_many and \
             sweeps take both)",
        )),
    }
}

/// One simulation, as `tipoff simulate --json` reports it: a dict of the report (every metric,
/// and `motor` for a run a motor drove), with `history` (a dict of the CLI's time-history
/// columns) when asked.
#[pyfunction]
#[pyo3(signature = (params, conventions=None, guideway=None, motor=None, rail_profile=None, history=false))]
fn simulate<'py>(
    py: Python<'py>,
    params: Vec<(String, Bound<'py, PyAny>)>,
    conventions: Option<&str>,
    guideway: Option<&str>,
    motor: Option<String>,
    rail_profile: Option<PathBuf>,
    history: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let p = params_of(&params)?;
    // Where each parameter was given, for the refusal of the ramp's beside a motor.
    let given: Vec<(&str, String)> = match motor {
        Some(_) => params
            .iter()
            .map(|(n, v)| (n.as_str(), convert::located(n, v)))
            .collect(),
        None => Vec::new(),
    };
    let setup = Setup::new(conventions, guideway, motor, rail_profile, &given)?;
    let options = setup.setup().options(one_guideway(&setup)?);
    let run = py.detach(|| {
        if history {
            tipoff::simulate_with_history(&p, options.clone()).map(|(s, h)| (s, Some(h)))
        } else {
            tipoff::simulate(&p, options.clone()).map(|s| (s, None))
        }
    });
    let (summary, samples) = run.map_err(fail)?;
    let report = serde_json::to_value(Report::new(summary, &p, &options)).map_err(fail)?;
    let out = json_to_py(py, &report)?.cast_into::<PyDict>()?;
    if let Some(h) = samples {
        let rows = h.samples.iter().map(History::row);
        out.set_item("history", convert::columns(py, &HISTORY_COLUMNS, rows)?)?;
    }
    Ok(out)
}

/// The library's own time for `repeat` runs of `params` on `guideway` (no Python in the loop),
/// in seconds: what `python/bench/overhead.py` sets a `simulate()` call against.
#[pyfunction]
#[pyo3(signature = (params, repeat, guideway=None))]
fn _time_library<'py>(
    py: Python<'py>,
    params: Vec<(String, Bound<'py, PyAny>)>,
    repeat: u32,
    guideway: Option<&str>,
) -> PyResult<f64> {
    let p = params_of(&params)?;
    let setup = Setup::new(None, guideway, None, None, &[])?;
    let options = setup.setup().options(one_guideway(&setup)?);
    py.detach(|| {
        let start = std::time::Instant::now();
        for _ in 0..repeat {
            std::hint::black_box(tipoff::simulate(&p, options.clone()).map_err(|e| e.to_string()))
                .map_err(fail)?;
        }
        Ok(start.elapsed().as_secs_f64())
    })
}

#[pymodule]
fn _engine(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("TipoffError", m.py().get_type::<TipoffError>())?;
    m.add_function(wrap_pyfunction!(reference, m)?)?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(_time_library, m)?)?;
    m.add_function(wrap_pyfunction!(study::simulate_many, m)?)?;
    m.add_function(wrap_pyfunction!(study::sweep, m)?)?;
    Ok(())
}
