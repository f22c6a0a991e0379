//! Design sweeps: a spec file expands into a grid ([`plan`]), the grid runs in parallel
//! ([`runner`]), and rows land in a results directory as they finish ([`store`]). The sweep
//! knows nothing of the physics beyond calling the engine through
//! [`crate::evaluate::Evaluator`]; [`results`] alone knows the layout of a results directory.

pub mod compare;
pub mod estimate;
pub mod exec;
pub mod list;
pub mod merge;
pub mod nominal;
pub mod plan;
pub mod results;
pub mod runner;
pub mod samples;
pub mod sensitivity;
pub mod slurm;
pub mod spec;
pub mod store;
pub mod summary;
pub mod table;

pub use plan::{Axis, DEFAULT_MAX_POINTS, Design, Grid, Plan, SpecError};
pub use runner::{Engine, Evaluator, Row, Status};
pub use store::{ResultsWriter, StoreError, Tally};
