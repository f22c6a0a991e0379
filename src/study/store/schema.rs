//! The columns of results.csv, by name: written by [`super::writer`], read back by
//! [`super::reader`] and verified by [`super::merge`]. A new column — a metric, a sample index,
//! a sampled value — is a change to [`Schema::of`] alone.

use super::csv_line;
use crate::evaluate::Row;
use crate::model::{ParamDef, param};
use crate::response::{METRICS, MetricDef};
use crate::study::plan::Plan;

/// What a column of results.csv holds.
#[derive(Debug, Clone, Copy)]
pub enum Column {
    /// The point's index in the plan.
    Index,
    /// The value of the plan's factor k (an axis of the grid).
    Factor(usize),
    /// ok, invalid or failed.
    Status,
    /// Why a point is not ok.
    Reason,
    /// A metric from the metric table (empty unless ok).
    Metric(&'static MetricDef),
    /// A parameter in force at the point (from the parameter table).
    Param(&'static ParamDef),
}

/// The columns of a plan's results.csv, in file order, with their names.
#[derive(Debug, Clone)]
pub struct Schema {
    columns: Vec<(String, Column)>,
    /// The grid's axes (the first factors), which write their own fields (a motor's name).
    axes: Vec<crate::study::design::Axis>,
}

/// Parameters written beside the metrics: d1 follows d when the spec sets `cg_fraction`.
const PARAM_COLUMNS: [&str; 1] = ["d1"];

impl Schema {
    /// The schema of `plan`'s results: index, the factors, status, reason, the metrics the
    /// plan's setup measures, the parameter columns, then the rigid comparisons.
    pub fn of(plan: &Plan) -> Schema {
        let mut columns = vec![("index".to_string(), Column::Index)];
        for (k, name) in plan.factors().into_iter().enumerate() {
            columns.push((name.to_string(), Column::Factor(k)));
        }
        columns.push(("status".into(), Column::Status));
        columns.push(("reason".into(), Column::Reason));
        let both = plan.guideway() == crate::evaluate::GuidewayChoice::Both;
        let metric = |m: &'static MetricDef| (m.name.to_string(), Column::Metric(m));
        columns.extend(METRICS.iter().filter(|m| !m.needs_rigid).map(metric));
        // A parameter column already written as a factor (a d1 axis, an uncertain d1) is not
        // written twice.
        for name in PARAM_COLUMNS.iter().filter(|n| !plan.factors().contains(n)) {
            let def = param(name).expect("a parameter of the table");
            columns.push((name.to_string(), Column::Param(def)));
        }
        if both {
            columns.extend(METRICS.iter().filter(|m| m.needs_rigid).map(metric));
        }
        Schema {
            columns,
            axes: plan.axes().to_vec(),
        }
    }

    /// The column names, in file order.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.columns.iter().map(|(n, _)| n.as_str())
    }

    /// Number of columns.
    pub fn len(&self) -> usize {
        self.columns.len()
    }

    /// Whether there are no columns (never, for a plan's schema).
    pub fn is_empty(&self) -> bool {
        self.columns.is_empty()
    }

    /// The header line, with its newline.
    pub fn header_line(&self) -> String {
        csv_line(self.names())
    }

    /// One row as a line of results.csv, with its newline.
    pub fn line(&self, row: &Row) -> String {
        csv_line(self.fields(row))
    }

    /// One row's fields, in column order.
    pub fn fields(&self, row: &Row) -> Vec<String> {
        self.columns
            .iter()
            .map(|(_, c)| match c {
                Column::Index => row.index.to_string(),
                Column::Factor(k) => match self.axes.get(*k) {
                    Some(a) => a.field(row.coords[*k]),
                    None => row.coords[*k].to_string(),
                },
                Column::Status => row.status.name().to_string(),
                Column::Reason => row.reason.replace(['\n', '\r'], " "),
                Column::Metric(m) => row
                    .measured
                    .as_ref()
                    .and_then(|x| (m.get)(x))
                    .map(|v| v.to_string())
                    .unwrap_or_default(),
                Column::Param(p) => (p.get)(&row.params).to_string(),
            })
            .collect()
    }

    /// Compares a header found on disk with this schema: None if equal, else what differs.
    pub fn header_difference(&self, found: &[String]) -> Option<String> {
        let want: Vec<&str> = self.names().collect();
        if let Some(k) = (0..want.len().min(found.len())).find(|&k| want[k] != found[k]) {
            return Some(format!(
                "column {} is `{}` where this spec writes `{}`",
                k + 1,
                found[k],
                want[k]
            ));
        }
        (want.len() != found.len()).then(|| {
            format!(
                "it has {} columns where this spec writes {} ({})",
                found.len(),
                want.len(),
                want.join(",")
            )
        })
    }
}
