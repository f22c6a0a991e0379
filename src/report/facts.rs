//! What a results directory says, read from its files alone: which study it holds, its answer
//! in one line (the index lists it), and the parts its page shows. Nothing here simulates —
//! the plain optimum is ranked from results.csv, a sampling study's from summary.csv, as the
//! `optimum` command ranks them — so a page can be rewritten at any time from what is on disk.

use crate::evaluate::Status;
use crate::optimum::file::{Answer as Stored, read_all};
use crate::optimum::robust::{PULL_OFF_FRACTION, RobustRanking, rank_by_statistic};
use crate::optimum::{Goal, Optimum, rank};
use crate::response::{METRICS, MetricDef, OBJECTIVE, metric};
use crate::study::analysis::charted;
use crate::study::design::Ranking;
use crate::study::store::comparison::{self, Comparison};
use crate::study::store::history::{HISTORY_SUMMARY, HistorySummary, read_summary};
use crate::study::store::meta::SweepMeta;
use crate::study::store::sensitivity::{self, Sensitivity};
use crate::study::store::summary::read_statistic;
use crate::study::store::{
    COMPARISON_JSON, ResultsTable, SENSITIVITY_JSON, SWEEP_JSON, StoreError, TableError,
};
use crate::text::short;
use std::path::Path;

/// Everything a page shows of one results directory.
#[derive(Debug, Clone)]
pub struct Facts {
    /// The study's name.
    pub name: String,
    /// What it is for, in the spec's words.
    pub description: String,
    /// What kind of study it is, over what, in one line.
    pub what: String,
    /// Its answer in one line.
    pub headline: String,
    /// The parts particular to its kind.
    pub body: Body,
    /// Its charts (SVG file names), the headline metric's first.
    pub charts: Vec<String>,
    /// Its other files, by name.
    pub files: Vec<String>,
}

/// The parts of a page particular to what the directory holds.
#[derive(Debug, Clone)]
pub enum Body {
    /// A sweep's results.
    Sweep(Box<SweepFacts>),
    /// Two sweeps compared point by point.
    Comparison(Box<Comparison>),
    /// One run's time histories on both guideways.
    History(Box<HistorySummary>),
}

/// A sweep's answer and how it was made.
#[derive(Debug, Clone)]
pub struct SweepFacts {
    /// sweep.json: the plan in force, its state and counts.
    pub meta: SweepMeta,
    /// The metric the answer is in: the total rate where the yaw plane ran, else the objective.
    pub metric: &'static MetricDef,
    /// The answer.
    pub answer: Answer,
    /// Further optimum questions asked of it (`tipoff optimum`), and their answers.
    pub queries: Vec<Stored>,
    /// A Sobol study's indices.
    pub sensitivity: Option<Sensitivity>,
}

/// A sweep's answer, by the shape of its study.
#[derive(Debug, Clone)]
pub enum Answer {
    /// One design, run once: every metric there (None where it has none).
    Point(Vec<(&'static MetricDef, Option<f64>)>),
    /// A grid's (or list's) designs ranked by the metric: the plain optimum.
    Ranked(Optimum),
    /// A sampling study at one design: each charted metric's statistics, by name.
    Dispersion(Vec<(&'static MetricDef, Statistics)>),
    /// A sampling study over designs: the least p99, also among the designs whose shoes stay on
    /// the rail in 99 % of launches, and each design's p50, p99 (and its interval) and pull-off
    /// fraction.
    Robust {
        least: RobustRanking,
        kept_on: Option<RobustRanking>,
        nominal: Option<(u64, f64)>,
        stats: Vec<(&'static str, std::collections::BTreeMap<u64, Option<f64>>)>,
    },
    /// No ok point to answer with.
    Nothing(String),
}

/// Statistics by name (None where no run was ok).
pub type Statistics = Vec<(&'static str, Option<f64>)>;

/// The statistics a dispersion's table shows, in order.
pub const DISPERSION: [&str; 12] = [
    "mean",
    "sd",
    "min",
    "p1",
    "p5",
    "p50",
    "p95",
    "p99",
    "p99_lo",
    "p99_hi",
    "max",
    PULL_OFF_FRACTION,
];

/// The statistics a robust study's table shows per design.
pub const ROBUST: [&str; 5] = ["p50", "p99", "p99_lo", "p99_hi", PULL_OFF_FRACTION];

/// Why a directory cannot be reported.
#[derive(Debug, thiserror::Error)]
pub enum FactsError {
    /// A file of it could not be read.
    #[error(transparent)]
    Table(#[from] TableError),
    /// A file of it is damaged.
    #[error(transparent)]
    Store(#[from] StoreError),
}

/// What DIR holds, if it is a results directory tipoff wrote: a sweep's (sweep.json), a
/// comparison's (comparison.json) or a time history's (summary.json).
pub fn kind_of(dir: &Path) -> Option<&'static str> {
    [SWEEP_JSON, COMPARISON_JSON, HISTORY_SUMMARY]
        .into_iter()
        .find(|f| dir.join(f).is_file())
}

/// Reads the facts of DIR; None when it is not a results directory.
pub fn read(dir: &Path) -> Result<Option<Facts>, FactsError> {
    let facts = match kind_of(dir) {
        Some(SWEEP_JSON) => sweep(dir)?,
        Some(COMPARISON_JSON) => {
            let c = comparison::read(dir)?;
            let name = dir_name(dir);
            Facts {
                description: format!("{} against {}, point by point", c.other, c.base),
                what: format!(
                    "Comparison of {} over {} points ok in both",
                    c.metric, c.points
                ),
                headline: comparison_headline(&c),
                name,
                body: Body::Comparison(Box::new(c)),
                charts: Vec::new(),
                files: Vec::new(),
            }
        }
        Some(_) => {
            let h = read_summary(dir)?;
            Facts {
                name: dir_name(dir),
                description: format!(
                    "One launch's time histories on the elastic and the rigid guideway, {} \
                     convention",
                    h.conventions
                ),
                what: "Time histories of one run".into(),
                headline: history_headline(&h),
                body: Body::History(Box::new(h)),
                charts: Vec::new(),
                files: Vec::new(),
            }
        }
        None => return Ok(None),
    };
    let first = match &facts.body {
        Body::Sweep(s) => s.metric.name,
        _ => OBJECTIVE.name,
    };
    let (charts, files) = listing(dir, first);
    Ok(Some(Facts {
        charts,
        files,
        ..facts
    }))
}

fn dir_name(dir: &Path) -> String {
    dir.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| dir.display().to_string())
}

/// The directory's charts (SVG names: those of `first`, the metric the answer is in, then the
/// objective's; within each the maps before the lines, a sampling study's p99 first) and its
/// other files (not the page, not the PNG twins of the charts, not hidden ones).
fn listing(dir: &Path, first: &str) -> (Vec<String>, Vec<String>) {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .into_iter()
        .flatten()
        .filter_map(|e| e.ok())
        .filter(|e| e.path().is_file())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| !n.starts_with('.') && n != super::PAGE && n != crate::study::store::RUNS_LOG)
        .collect();
    names.sort();
    let rank = |n: &str| {
        let metric = [first, OBJECTIVE.name]
            .iter()
            .position(|m| n.starts_with(&format!("{m}-")))
            .unwrap_or(2);
        let kinds = [
            "-p99-contour",
            "-contour",
            "-panels",
            "-difference",
            "-histogram",
            "-sobol",
            "-best-d-per-L",
        ];
        let kind = kinds
            .iter()
            .position(|k| n.contains(k))
            .unwrap_or(kinds.len());
        (metric, kind)
    };
    let mut charts: Vec<String> = names
        .iter()
        .filter(|n| n.ends_with(".svg"))
        .cloned()
        .collect();
    charts.sort_by_key(|n| rank(n));
    let files = names
        .into_iter()
        .filter(|n| !n.ends_with(".svg") && !n.ends_with(".png"))
        .collect();
    (charts, files)
}

fn sweep(dir: &Path) -> Result<Facts, FactsError> {
    let meta = SweepMeta::read(dir)?.ok_or_else(|| TableError::Read {
        path: dir.join(SWEEP_JSON),
        message: "missing".into(),
    })?;
    let plan = &meta.spec;
    let sampled = plan.kind().is_sampled();
    let robust_designs = plan.kind().get().ranking() == Ranking::Statistics && plan.designs() > 1;
    let ranked = !robust_designs && !sampled && plan.points() > 1;
    // A plain grid's rows are read for its ranking while they are scanned for the yaw plane:
    // both rates it may be ranked by.
    const TOTAL: &str = "max_angular_rate";
    let (lateral, rows) = rayon::join(
        || charted(dir, OBJECTIVE.name).map(|c| c.len() > 1),
        || {
            ranked
                .then(|| ResultsTable::read_columns(dir, Some(&[OBJECTIVE.name, TOTAL])))
                .transpose()
        },
    );
    let name = if lateral? { TOTAL } else { OBJECTIVE.name };
    let m = metric(name).unwrap_or(&METRICS[0]);
    let answer = if robust_designs {
        robust(dir, plan, m)?
    } else if sampled {
        let mut per = Vec::new();
        for mm in charted(dir, OBJECTIVE.name)?.into_iter().filter_map(metric) {
            let mut stats = Vec::new();
            for s in DISPERSION {
                let v = read_statistic(dir, 1, mm.name, s)?
                    .get(&0)
                    .copied()
                    .flatten();
                stats.push((s, v));
            }
            per.push((mm, stats));
        }
        Answer::Dispersion(per)
    } else if let Some(table) = rows? {
        match rank(&table, m.name, Goal::Minimize, &[], 5) {
            Ok(o) => Answer::Ranked(o),
            Err(e) => Answer::Nothing(e.to_string()),
        }
    } else {
        let table = ResultsTable::read(dir)?;
        match table.rows.first() {
            Some(r) if r.status == Status::Ok => Answer::Point(
                METRICS
                    .iter()
                    .filter(|d| table.columns.iter().any(|c| c == d.name))
                    .map(|d| (d, table.value(r, d.name)))
                    .collect(),
            ),
            Some(r) => Answer::Nothing(format!("the point is {}: {}", r.status.name(), r.reason)),
            None => Answer::Nothing("the point has not run".into()),
        }
    };
    let queries = read_all(dir, plan)?
        .into_iter()
        .filter(|a| !(a.query.is_plain() && matches!(answer, Answer::Ranked(_))))
        .collect();
    let sensitivity = match dir.join(SENSITIVITY_JSON).is_file() {
        true => Some(sensitivity::read(dir)?),
        false => None,
    };
    let facts = SweepFacts {
        metric: m,
        answer,
        queries,
        sensitivity,
        meta: meta.clone(),
    };
    Ok(Facts {
        name: plan.name().to_string(),
        description: plan.description().to_string(),
        what: what(&facts),
        headline: sweep_headline(&facts),
        body: Body::Sweep(Box::new(facts)),
        charts: Vec::new(),
        files: Vec::new(),
    })
}

fn robust(
    dir: &Path,
    plan: &crate::study::plan::Plan,
    m: &'static MetricDef,
) -> Result<Answer, FactsError> {
    let ask = |constraints: &[String]| {
        rank_by_statistic(
            dir,
            plan,
            &format!("{}:p99", m.name),
            Goal::Minimize,
            constraints,
            5,
        )
        .map_err(|e| TableError::Read {
            path: dir.join(crate::study::store::SUMMARY_CSV),
            message: e.to_string(),
        })
    };
    let least = ask(&[])?;
    let limit = format!(
        "{PULL_OFF_FRACTION}<={}",
        crate::chart::figures::PULL_OFF_LIMIT
    );
    let kept_on = Some(ask(&[limit])?).filter(|r| r.top.first() != least.top.first());
    let nominal = crate::study::store::nominal::best(dir, plan.designs(), m.name)?;
    let mut stats = Vec::new();
    for s in ROBUST {
        stats.push((s, read_statistic(dir, plan.designs(), m.name, s)?));
    }
    Ok(Answer::Robust {
        least,
        kept_on,
        nominal,
        stats,
    })
}

/// A metric's value in words: "Maximum pitch rate 0.1534 rad/s".
pub fn quantity(m: &MetricDef, v: f64) -> String {
    crate::chart::readout::quantity(&m.axis_title(), v)
}

/// What kind of study it is, over what: "1 254 points over L and d (one run per design);
/// Table 1; consistent convention, elastic guideway".
fn what(f: &SweepFacts) -> String {
    let plan = &f.meta.spec;
    let kind = plan.kind().get();
    let axes: Vec<String> = plan
        .axes()
        .iter()
        .filter(|a| a.values.len() > 1)
        .map(|a| a.name.clone())
        .collect();
    let over = match (&plan.space(), axes.len()) {
        (crate::study::design::Space::List(l), _) => format!(" listed in {}", l.file()),
        (_, 0) => String::new(),
        _ => format!(" over {}", axes.join(" and ")),
    };
    let runs = match plan.kind().is_sampled() {
        true => format!(
            "{}: {} at each of {}{over}",
            kind.title(),
            crate::text::count(plan.runs_per_design(), "run", "runs"),
            crate::text::count(plan.designs(), "design", "designs"),
        ),
        false => format!(
            "{}{over}",
            crate::text::count(plan.points(), "point", "points")
        ),
    };
    format!("{runs}; {}", plan.fixed_description())
}

fn sweep_headline(f: &SweepFacts) -> String {
    let plan = &f.meta.spec;
    let m = f.metric;
    let at = |design: u64| match plan.design_text(design) {
        t if t.is_empty() => String::new(),
        t => format!(" at {t}"),
    };
    match &f.answer {
        Answer::Point(values) => values
            .iter()
            .find(|(d, _)| d.name == m.name)
            .and_then(|(d, v)| v.map(|v| quantity(d, v)))
            .unwrap_or_else(|| format!("no {}", m.name)),
        Answer::Ranked(o) => {
            let edge = match o.best.on_edge.is_empty() {
                true => "",
                false => " (on the grid's edge)",
            };
            let design = o.best.index.map(at).unwrap_or_default();
            format!("least {}{design}{edge}", lower(&quantity(m, o.best.value)))
        }
        Answer::Dispersion(per) => {
            let stat = |name: &str| {
                per.iter()
                    .find(|(d, _)| d.name == m.name)
                    .and_then(|(_, s)| s.iter().find(|(n, _)| *n == name))
                    .and_then(|(_, v)| *v)
            };
            let mut line = match stat("p99") {
                Some(v) => format!("p99 {}", lower(&quantity(m, v))),
                None => format!("no ok run of {}", m.name),
            };
            if let Some(v) = stat("mean") {
                line += &format!(" (mean {})", short(v));
            }
            if let Some(s) = &f.sensitivity
                && let Some(top) = most_influential(s, m.name)
            {
                line += &format!("; most influential: {top}");
            }
            line
        }
        Answer::Robust { least, kept_on, .. } => {
            let Some(best) = least.top.first() else {
                return format!("no design with an ok run of {}", m.name);
            };
            let mut line = format!(
                "least p99 {}{}",
                lower(&quantity(m, best.value)),
                at(best.design)
            );
            if let Some(k) = kept_on.as_ref().and_then(|k| k.top.first()) {
                line += &format!(
                    "; {} with the shoes on the rail in 99 % of launches{}",
                    short(k.value),
                    at(k.design)
                );
            }
            line
        }
        Answer::Nothing(why) => format!("no answer: {why}"),
    }
}

/// The parameters with the largest total-effect indices on `metric`: "thrust_scale (ST 0.30)".
pub fn most_influential(s: &Sensitivity, metric: &str) -> Option<String> {
    let indices = s.designs.first()?.metrics.get(metric)?;
    let mut p: Vec<_> = indices
        .parameters
        .iter()
        .filter(|p| p.st.is_some())
        .collect();
    p.sort_by(|a, b| b.st.unwrap_or(0.0).total_cmp(&a.st.unwrap_or(0.0)));
    let top = p.first()?;
    Some(format!("{} (ST {})", top.name, short(top.st?)))
}

fn comparison_headline(c: &Comparison) -> String {
    let mut line = format!("median |difference| {:.2} %", 100.0 * c.median_abs_relative);
    if let Some(g) = c.largest {
        line += &format!(", largest {:+.2} %", 100.0 * g.relative);
    }
    line
}

fn history_headline(h: &HistorySummary) -> String {
    let get = |g: &str, m: &str| h.summary.get(g).and_then(|s| s.get(m)).copied().flatten();
    let mut parts = Vec::new();
    for g in ["elastic", "rigid"] {
        if let Some(v) = get(g, OBJECTIVE.name) {
            parts.push(format!("{} {g}", short(v)));
        }
    }
    let mut line = format!("{} {} rad/s", lower(OBJECTIVE.title), parts.join(", "));
    if let Some(t) = get("elastic", "t_rear_off") {
        line += &format!("; tip-off at t_R = {} s", short(t));
    }
    line
}

/// `text` with its first letter in lower case ("Maximum pitch rate" → "maximum pitch rate").
pub fn lower(text: &str) -> String {
    let mut c = text.chars();
    match c.next() {
        Some(f) => f.to_lowercase().chain(c).collect(),
        None => String::new(),
    }
}
