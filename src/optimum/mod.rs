//! Picking designs from a finished study: constraints on parameters and metrics
//! ([`constraint`]), the grid's designs ranked under them with the best shoe spacing for each
//! guideway length ([`rank`]), a bounded local refinement between grid points that re-simulates
//! — the one place after a sweep that runs the engine — ([`refine`]), and a sampling study's
//! designs ranked by a statistic of a metric over their samples ([`robust`]).

pub mod constraint;
pub mod file;
pub mod rank;
pub mod refine;
pub mod robust;

pub use constraint::{Constraint, Goal, Op, constraint_names};
pub use rank::{
    Design, Edge, End, Optimum, TRADE_OFF, TradeOff, edge_warning, edges, rank, value_at,
};
pub use refine::{Objective, PlanObjective, refine};

use thiserror::Error;

/// A bad request to the optimum.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum OptimumError {
    /// A `--where` that does not parse.
    #[error("--where {text}: {message}")]
    Constraint {
        /// The text given.
        text: String,
        /// What is wrong and what would be valid.
        message: String,
    },
    /// An unknown metric.
    #[error("no metric `{metric}` in the results{hint}; valid: {valid}")]
    Metric {
        /// The name given.
        metric: String,
        /// ", did you mean `X`?" or empty.
        hint: String,
        /// The valid names.
        valid: String,
    },
    /// Nothing satisfies the constraints.
    #[error("no ok point satisfies the constraints")]
    Empty,
}

/// ", did you mean `X`?" for a name close to one of `names`, else empty.
pub(crate) fn hint(name: &str, names: &[String]) -> String {
    // One- and two-letter names are near every other short name: no guess is better than a wrong one.
    if name.chars().count() < 3 {
        return String::new();
    }
    let refs: Vec<&str> = names.iter().map(String::as_str).collect();
    crate::model::suggest(name, &refs)
        .map(|s| format!(", did you mean `{s}`?"))
        .unwrap_or_default()
}
