//! tipoff: how a vehicle pitches as it leaves an elastic launch guideway, after Chou, Cheng &
//! Huang (2013), and design sweeps over its parameters.
//!
//! The pipeline: [`model::Params`] (Table 1 by default) and [`model::Options`] resolve into a
//! [`model::Launch`]; [`solver::simulate`] steps it through the two-shoe and tip-off phases,
//! handing each response row to an [`solver::Observer`] — a [`response::SummaryObserver`] for
//! the metrics a sweep keeps, a [`response::History`] when the whole time history is wanted.
//! [`simulate`] is the one-call form.

// Numerical loops over parallel per-mode arrays read best indexed.
#![allow(clippy::needless_range_loop)]

pub mod chart;
pub mod cli;
pub mod evaluate;
pub mod input;
pub mod model;
pub mod motor;
pub mod optimum;
pub mod profile;
pub mod reference;
pub mod report;
pub mod response;
pub mod solver;
pub mod study;
pub mod text;

use model::{Launch, Options, ParamError, Params};
use response::{History, Summary, SummaryObserver};
use solver::SolveError;
use thiserror::Error;

/// Why one simulation produced no result.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum SimError {
    /// The inputs do not describe a launch the model can run.
    #[error(transparent)]
    Invalid(#[from] ParamError),
    /// The solution went wrong while running.
    #[error(transparent)]
    Failed(#[from] SolveError),
}

/// Runs one launch and returns its summary.
pub fn simulate(params: &Params, options: Options) -> Result<Summary, SimError> {
    let launch = Launch::new(params, options)?;
    let mut obs = SummaryObserver::for_launch(&launch);
    let end = solver::simulate(&launch, &mut obs)?;
    Ok(obs.finish(&launch, end))
}

/// Runs one launch and returns its summary and its full time history.
pub fn simulate_with_history(
    params: &Params,
    options: Options,
) -> Result<(Summary, History), SimError> {
    let launch = Launch::new(params, options)?;
    let mut obs = (SummaryObserver::for_launch(&launch), History::default());
    let end = solver::simulate(&launch, &mut obs)?;
    Ok((obs.0.finish(&launch, end), obs.1))
}
