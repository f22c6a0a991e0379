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
