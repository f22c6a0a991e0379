//! The study layer: a spec ([`spec`]) becomes a validated [`Plan`] — its design points and what
//! runs at each ([`design`]) — which runs on a pool of threads ([`run`]) into a results
//! directory ([`store`]), from which its analyses and charts follow ([`analysis`]). It knows
//! nothing of the physics beyond calling the engine through [`crate::evaluate::Evaluator`].

pub mod analysis;
pub mod design;
pub mod plan;
pub mod run;
pub mod spec;
pub mod store;

pub use design::{Axis, Design, Grid};
pub use plan::{DEFAULT_MAX_POINTS, Plan};
pub use run::{Row, Sink};
pub use spec::SpecError;
pub use store::{ResultsWriter, StoreError, Tally};

use crate::evaluate::Evaluator;
use std::path::{Path, PathBuf};

/// The results directory of `plan`: `out`, or results/<name>/.
pub fn results_dir(plan: &Plan, out: Option<&Path>) -> PathBuf {
    out.map(Path::to_path_buf)
        .unwrap_or_else(|| Path::new("results").join(plan.name()))
}

/// Why a sweep stopped.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SweepError {
    /// Its rows could not be run into the directory.
    #[error(transparent)]
    Store(#[from] StoreError),
    /// Its analyses or charts could not be made.
    #[error(transparent)]
    Analysis(#[from] analysis::AnalysisError),
}

/// A sweep as `tipoff sweep` runs it: the plan's rows into the directory ([`run::execute_with`],
/// `watch` told of every chunk), then — unless it is a shard, whose analyses `tipoff merge`
/// makes — its analyses and the charts of the objective.
pub fn sweep<E: Evaluator>(
    plan: &Plan,
    cfg: &run::RunConfig,
    eval: &E,
    watch: impl FnMut(u64, u64) -> std::io::Result<()>,
) -> Result<(run::Outcome, analysis::Finished), SweepError> {
    let outcome = run::execute_with(plan, cfg, eval, watch)?;
    // On the threads asked for (`--threads 1` is one core throughout); the rows ran on the
    // caller's thread, which is where a Python caller's signals are seen.
    let finished = match cfg.shard {
        None => run::pool(cfg.threads)?
            .install(|| analysis::finish(&cfg.dir, crate::response::OBJECTIVE.name, eval))?,
        Some(_) => Default::default(),
    };
    Ok((outcome, finished))
}
