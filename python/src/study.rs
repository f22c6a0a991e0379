//! Studies from Python: `simulate_many` is a list study run through the study layer's pool into
//! memory, `sweep` is `tipoff sweep` into its results directory. The GIL is released while they
//! run; after every chunk of rows they take it back for a moment to see a Ctrl-C (and, for a
//! sweep asked to, report progress).

use crate::convert::{Column, Given, Setup, fail};
use pyo3::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use tipoff::evaluate::{Engine, Row};
use tipoff::response::metric_names;
use tipoff::study::design::{Kind, PointList, Single, Space};
use tipoff::study::plan::{Parts, Plan};
use tipoff::study::run::{RunConfig, Sink};
use tipoff::study::store::schema::Schema;
use tipoff::study::store::{Existing, StoreError};
use tipoff::study::{DEFAULT_MAX_POINTS, SweepError};

/// Worker threads: `threads`, or one per core as the CLI's default.
fn threads(threads: Option<usize>) -> PyResult<usize> {
    match threads {
        Some(0) => Err(fail("threads=0: give at least 1 thread")),
        Some(n) => Ok(n),
        None => Ok(std::thread::available_parallelism().map_or(1, |n| n.get())),
    }
}

/// Takes the GIL back between chunks: a Ctrl-C (or an exception from `callback`) is kept and
/// stops the run with an `Interrupted` error, to be raised once the run has returned.
struct Watch {
    callback: Option<Py<PyAny>>,
    raised: Option<PyErr>,
}

impl Watch {
    fn new(callback: Option<Py<PyAny>>) -> Watch {
        Watch {
            callback,
            raised: None,
        }
    }

    fn tick(&mut self, done: u64, total: u64) -> std::io::Result<()> {
        let seen = Python::attach(|py| {
            py.check_signals()?;
            match &self.callback {
                Some(cb) => cb.call1(py, (done, total)).map(drop),
                None => Ok(()),
            }
        });
        seen.map_err(|e| {
            self.raised = Some(e);
            std::io::Error::new(std::io::ErrorKind::Interrupted, "interrupted from Python")
        })
    }
}

/// Collects the rows of a list study as results.csv writes them (its schema's fields), into
/// the columns `simulate_many` returns: the inputs, status, reason and every metric.
struct Collect {
    schema: Schema,
    /// For each returned column, its column in the schema (None: a metric this setup does not
    /// measure, left empty).
    at: Vec<(String, Option<usize>)>,
    fields: Vec<Vec<String>>,
    watch: Watch,
    rows: u64,
    total: u64,
}

impl Sink for Collect {
    fn write(&mut self, rows: &[Row]) -> std::io::Result<()> {
        for row in rows {
            let fields = self.schema.fields(row);
            for ((_, at), col) in self.at.iter().zip(&mut self.fields) {
                col.push(at.map(|k| fields[k].clone()).unwrap_or_default());
            }
        }
        self.rows += rows.len() as u64;
        self.watch.tick(self.rows, self.total)
    }
}

/// Evaluates the points (parameter columns `names`, one value per point in each of `columns`)
/// as a list study of their own, on `threads` threads with the GIL released. Returns the columns
/// in order, each a name and a list.
#[pyfunction]
#[pyo3(signature = (names, columns, conventions=None, guideway=None, motor=None, rail_profile=None, threads=None))]
#[allow(clippy::too_many_arguments)]
pub fn simulate_many<'py>(
    py: Python<'py>,
    names: Vec<String>,
    columns: Vec<Vec<Bound<'py, PyAny>>>,
    conventions: Option<&str>,
    guideway: Option<&str>,
    motor: Option<String>,
    rail_profile: Option<PathBuf>,
    threads: Option<usize>,
) -> PyResult<Vec<(String, Bound<'py, pyo3::types::PyList>)>> {
    let threads = self::threads(threads)?;
    let n = columns.first().map_or(0, Vec::len);
    let mut rows = vec![Vec::with_capacity(names.len()); n];
    for (name, column) in names.iter().zip(&columns) {
        if column.len() != n {
            return Err(fail(format!(
                "points: column {name} has {} values where {} has {n}",
                column.len(),
                names[0]
            )));
        }
        for (i, value) in column.iter().enumerate() {
            let x = Given::of(value)?
                .number(name)
                .map_err(|m| fail(format!("points[{i}]: {name}: {m}")))?;
            rows[i].push(x);
        }
    }
    let list = PointList::new("<points>".into(), names, rows).map_err(|e| match e.line {
        Some(k) => fail(format!("points[{}]: {}", k - 1, e.message)),
        None => fail(format!("points: {}", e.message)),
    })?;
    let setup = Setup::new(conventions, guideway, motor, rail_profile, &[])?;
    let plan = Plan::new(
        Parts {
            name: "simulate_many".into(),
            description: String::new(),
            base: Default::default(),
            space: Space::List(Arc::new(list)),
            kind: Kind::Single(Single),
            conventions: setup.conventions,
            guideway: setup.guideway,
            cg_fraction: None,
            motor: setup.motor,
            motors: Vec::new(),
            rail_profile: setup.rail_profile,
            degrees: Vec::new(),
            chart: Default::default(),
        },
        DEFAULT_MAX_POINTS,
    )
    .map_err(fail)?;
    let schema = Schema::of(&plan);
    let written: Vec<&str> = schema.names().collect();
    let mut returned = plan.factors();
    returned.extend(["status", "reason"]);
    returned.extend(metric_names().map(|m| -> &str { m }));
    let at: Vec<(String, Option<usize>)> = returned
        .into_iter()
        .map(|c| (c.to_string(), written.iter().position(|w| *w == c)))
        .collect();
    let mut sink = Collect {
        fields: vec![Vec::with_capacity(n); at.len()],
        at,
        schema,
        watch: Watch::new(None),
        rows: 0,
        total: plan.points(),
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(fail)?;
    let ran = py.detach(|| {
        tipoff::study::run::run(&plan, 0..plan.points(), &Engine, &pool, &mut sink, |_| ())
    });
    if let Some(e) = sink.watch.raised.take() {
        return Err(e);
    }
    ran.map_err(fail)?;
    let mut out = Vec::with_capacity(sink.at.len());
    for ((name, _), fields) in sink.at.into_iter().zip(sink.fields) {
        // status and reason are text even when every reason is empty.
        let col = match name.as_str() {
            "status" | "reason" => Column::Text(fields),
            _ => Column::of(fields),
        };
        out.push((name, col.to_py(py)?));
    }
    Ok(out)
}

/// Runs a spec as `tipoff sweep` does: the spec file `spec_file`, or the JSON `spec_text` named
/// `spec_file` in messages (its files found from the working directory). Returns results.csv's
/// path and the counts of ok, invalid and failed rows.
#[pyfunction]
#[pyo3(signature = (spec_file, spec_text=None, out=None, threads=None, resume=false, force=false, bar=true, progress=None, max_points=None))]
#[allow(clippy::too_many_arguments)]
pub fn sweep(
    py: Python<'_>,
    spec_file: String,
    spec_text: Option<String>,
    out: Option<PathBuf>,
    threads: Option<usize>,
    resume: bool,
    force: bool,
    bar: bool,
    progress: Option<Py<PyAny>>,
    max_points: Option<u64>,
) -> PyResult<(String, u64, u64, u64)> {
    let max = max_points.unwrap_or(DEFAULT_MAX_POINTS);
    let plan = match &spec_text {
        Some(text) => Plan::from_str(text, &spec_file, max),
        None => Plan::from_file(Path::new(&spec_file), max),
    }
    .map_err(fail)?;
    if resume && force {
        return Err(fail(
            "resume=True and force=True: give one (keep the rows and run the rest, or start over)",
        ));
    }
    let cfg = RunConfig {
        dir: tipoff::study::results_dir(&plan, out.as_deref()),
        threads: self::threads(threads)?,
        existing: match (resume, force) {
            (true, _) => Existing::Resume,
            (_, true) => Existing::StartOver,
            _ => Existing::Refuse,
        },
        progress: bar,
        shard: None,
    };
    let mut watch = Watch::new(progress);
    let ran = py.detach(|| {
        tipoff::study::sweep(&plan, &cfg, &Engine, |done, total| watch.tick(done, total))
    });
    if let Some(e) = watch.raised.take() {
        return Err(e);
    }
    let (outcome, _) = ran.map_err(|e| match e {
        SweepError::Store(e @ StoreError::Existing { .. }) => {
            fail(format!("{e} (from Python: resume=True or force=True)"))
        }
        e => fail(e),
    })?;
    // Its report page, as the CLI writes it; a page that cannot be written is a warning, and
    // the results it would show are kept.
    let pool = tipoff::study::run::pool(cfg.threads).map_err(fail)?;
    if let Err(e) = pool.install(|| tipoff::report::refresh(&cfg.dir)) {
        let warning = py.get_type::<pyo3::exceptions::PyUserWarning>();
        pyo3::PyErr::warn(
            py,
            &warning,
            &std::ffi::CString::new(format!("no report page: {e}")).unwrap_or_default(),
            1,
        )?;
    }
    let t = &outcome.tally;
    Ok((
        outcome.results.display().to_string(),
        t.ok,
        t.invalid,
        t.failed,
    ))
}
