//! One way to evaluate a design point, shared by the sweep runner, the optimum's refinement and
//! `tipoff simulate`: the [`Setup`] (conventions, guideway, drive) turns a parameter set into
//! run options, an [`Evaluator`] runs them (the engine, or a mock in fast tests), and the outcome
//! is an [`Evaluation`] whose metrics come from the metric table. Keeping the problem (a point),
//! the evaluator and whoever drives them (runner, refinement) apart is what lets each be tested
//! alone.

use crate::model::{Conventions, Drive, Guideway, Options, Params};
use crate::response::{Measured, Summary};
use crate::{SimError, simulate};
use serde::{Deserialize, Serialize};

/// Runs one simulation; a mock stands in for the engine in fast tests.
pub trait Evaluator: Sync {
    /// The summary of one run, or why there is none.
    fn evaluate(&self, params: &Params, options: Options) -> Result<Summary, SimError>;
}

/// The real simulation engine.
#[derive(Debug, Clone, Copy, Default)]
pub struct Engine;

impl Evaluator for Engine {
    fn evaluate(&self, params: &Params, options: Options) -> Result<Summary, SimError> {
        simulate(params, options)
    }
}

/// Which guideway models each point runs on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum GuidewayChoice {
    /// The elastic guideway.
    #[default]
    Elastic,
    /// The rigid guideway.
    Rigid,
    /// Both, with the elastic/rigid ratio.
    Both,
}

impl std::fmt::Display for GuidewayChoice {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            GuidewayChoice::Elastic => "elastic",
            GuidewayChoice::Rigid => "rigid",
            GuidewayChoice::Both => "both (elastic and rigid)",
        })
    }
}

/// How every point of a study runs besides its parameters.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Setup {
    /// Paper or consistent reading.
    pub conventions: Conventions,
    /// Which guideway model(s).
    pub guideway: GuidewayChoice,
    /// Thrust or constant speed.
    pub drive: Drive,
    /// A measured running surface, if any.
    pub rail_profile: Option<std::sync::Arc<crate::model::MeasuredRail>>,
}

/// What became of a point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// Simulated.
    Ok,
    /// Its inputs do not describe a valid launch (by design of the grid, not an error).
    Invalid,
    /// The simulation failed.
    Failed,
}

impl Status {
    /// The name written in results.csv.
    pub fn name(self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::Invalid => "invalid",
            Status::Failed => "failed",
        }
    }

    /// Parses a name written by [`Status::name`].
    pub fn parse(s: &str) -> Option<Status> {
        match s {
            "ok" => Some(Status::Ok),
            "invalid" => Some(Status::Invalid),
            "failed" => Some(Status::Failed),
            _ => None,
        }
    }
}

/// The outcome of evaluating one point.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    /// Ok, invalid or failed.
    pub status: Status,
    /// Why it is invalid or failed (empty when ok).
    pub reason: String,
    /// What was measured (when ok).
    pub measured: Option<Measured>,
}

/// One point of a study evaluated: a row of results.csv (its index, its factors' values,
/// the parameters in force and what became of it).
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// The point's index in the plan.
    pub index: u64,
    /// The values of the plan's factors (the swept values, in axis order).
    pub coords: Vec<f64>,
    /// Every parameter in force at the point.
    pub params: Params,
    /// Outcome.
    pub status: Status,
    /// Why it is invalid or failed (empty when ok).
    pub reason: String,
    /// What was measured (when ok).
    pub measured: Option<Measured>,
}

impl Evaluation {
    /// A metric by name, when the point is ok and has that metric.
    pub fn value(&self, metric: &str) -> Option<f64> {
        self.measured.as_ref().and_then(|m| m.value(metric))
    }
}

impl Setup {
    /// The run options on one guideway.
    pub fn options(&self, guideway: Guideway) -> Options {
        Options {
            conventions: self.conventions,
            drive: self.drive.clone(),
            rail_profile: self.rail_profile.clone(),
            guideway,
        }
    }

    /// Runs `params` as this setup says. Never panics and never stops a study: an invalid input
    /// or a failed (even panicking) run is an evaluation with its reason.
    pub fn evaluate<E: Evaluator>(&self, params: &Params, eval: &E) -> Evaluation {
        let run = |g| eval.evaluate(params, self.options(g));
        let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            Ok(match self.guideway {
                GuidewayChoice::Elastic => Measured {
                    summary: run(Guideway::Elastic)?,
                    rigid: None,
                },
                GuidewayChoice::Rigid => Measured {
                    summary: run(Guideway::Rigid)?,
                    rigid: None,
                },
                GuidewayChoice::Both => Measured {
                    summary: run(Guideway::Elastic)?,
                    rigid: Some(run(Guideway::Rigid)?),
                },
            })
        }));
        let (status, reason, measured) = match result {
            Ok(Ok(m)) => (Status::Ok, String::new(), Some(m)),
            Ok(Err(SimError::Invalid(e))) => (Status::Invalid, e.to_string(), None),
            Ok(Err(e)) => (Status::Failed, e.to_string(), None),
            Err(panic) => {
                let what = panic
                    .downcast_ref::<&str>()
                    .map(|s| s.to_string())
                    .or_else(|| panic.downcast_ref::<String>().cloned())
                    .unwrap_or_default();
                (
                    Status::Failed,
                    format!("internal error (panic): {what}"),
                    None,
                )
            }
        };
        Evaluation {
            status,
            reason,
            measured,
        }
    }
}

/// A real summary of a tiny run (one mode, a coarse step) for mocks to dress up: fast tests of
/// what is built around the engine, not of the engine.
#[cfg(test)]
pub(crate) fn tiny_summary() -> Summary {
    simulate(
        &Params {
            n: 1,
            dt: 1e-3,
            ..Params::default()
        },
        Options::default(),
    )
    .expect("a one-mode Table 1 run")
}
