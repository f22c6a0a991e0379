//! The designs of a study: where its design points come from (a [`Space`]: a grid or a list),
//! and what runs at each of them (a [`Kind`]: one run, samples of uncertain parameters, or a
//! Sobol study's rows). Both are [`Design`]s — points that are a pure function of their index —
//! so that a plan's run `i` is design `i / runs` and run `i % runs` of it, whatever the kind.
//!
//! A study kind is one [`StudyKind`] implementation and one variant of [`Kind`]: what it adds to
//! every point, and which analyses and ranking follow from its rows. Nothing outside this module
//! and the analyses it names branches on which kind a study is.

pub mod grid;
pub mod list;
pub mod sampling;
pub mod sobol;

pub use grid::{Axis, AxisScale, Grid, MOTOR_AXIS};
pub use list::PointList;
pub use sampling::{Distribution, Method, Sampling, Uncertain};
pub use sobol::{Block, Sobol};

use std::sync::Arc;

/// Points, each a pure function of its index, over named factors.
pub trait Design {
    /// Number of points.
    fn len(&self) -> u64;
    /// Whether it has no points (a valid plan never has none).
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// The names of the factors each point gives a value to, in column order.
    fn factors(&self) -> Vec<&str>;
    /// The factors' values at point `index`.
    fn coordinates(&self, index: u64) -> Vec<f64>;
}

/// Where a study's design points come from.
#[derive(Debug, Clone, PartialEq)]
pub enum Space {
    /// A full factorial grid over axes (no axes: the base point alone).
    Grid(Grid),
    /// The points of a list file.
    List(Arc<PointList>),
}

impl Space {
    /// The grid's axes; none for a list.
    pub fn axes(&self) -> &[Axis] {
        match self {
            Space::Grid(g) => &g.axes,
            Space::List(_) => &[],
        }
    }

    /// The grid, if the design points form one.
    pub fn grid(&self) -> Option<&Grid> {
        match self {
            Space::Grid(g) => Some(g),
            Space::List(_) => None,
        }
    }

    /// The design factors' values at design point `design` as results fields (a motor by name).
    pub fn fields(&self, design: u64) -> Vec<String> {
        let c = self.coordinates(design);
        match self {
            Space::List(_) => c.iter().map(|v| v.to_string()).collect(),
            Space::Grid(g) => g.axes.iter().zip(&c).map(|(a, &v)| a.field(v)).collect(),
        }
    }
}

impl Design for Space {
    fn len(&self) -> u64 {
        match self {
            Space::Grid(g) => g.len(),
            Space::List(l) => l.len(),
        }
    }

    fn factors(&self) -> Vec<&str> {
        match self {
            Space::Grid(g) => g.factors(),
            Space::List(l) => l.factors(),
        }
    }

    fn coordinates(&self, index: u64) -> Vec<f64> {
        match self {
            Space::Grid(g) => g.coordinates(index),
            Space::List(l) => l.coordinates(index),
        }
    }
}

/// The factor naming a run's sample in a study of several runs per design.
pub const SAMPLE: &str = "sample";

/// What follows from a study's rows once they have all run (see `crate::study::analysis`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Analysis {
    /// Every metric's dispersion over each design's runs (summary.csv).
    Summary,
    /// Sobol indices per design and metric (sensitivity.json).
    Sensitivity,
    /// Every design run once at the base values, beside the dispersed ones (nominal.csv).
    Nominal,
}

/// How `optimum` ranks a study's designs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Ranking {
    /// By a metric of each design's one row.
    Rows,
    /// By a statistic of a metric over each design's runs, from the summary.
    Statistics,
}

/// A kind of study: what runs at every design point and what follows from the rows.
pub trait StudyKind: Design {
    /// Its name in words, for listings and titles ("Monte Carlo samples").
    fn title(&self) -> String;
    /// The uncertain parameters it sets (none for a single run).
    fn uncertain(&self) -> &[Uncertain];
    /// The analyses its rows get.
    fn analyses(&self) -> &'static [Analysis];
    /// How its designs are ranked.
    fn ranking(&self) -> Ranking;
}

/// One run per design point: a plain sweep.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Single;

impl Design for Single {
    fn len(&self) -> u64 {
        1
    }
    fn factors(&self) -> Vec<&str> {
        Vec::new()
    }
    fn coordinates(&self, _: u64) -> Vec<f64> {
        Vec::new()
    }
}

impl StudyKind for Single {
    fn title(&self) -> String {
        "one run per design".into()
    }
    fn uncertain(&self) -> &[Uncertain] {
        &[]
    }
    fn analyses(&self) -> &'static [Analysis] {
        &[]
    }
    fn ranking(&self) -> Ranking {
        Ranking::Rows
    }
}

/// The factors of a sampled run: its sample number, then the uncertain parameters.
fn sampled_factors(uncertain: &[Uncertain]) -> Vec<&str> {
    std::iter::once(SAMPLE)
        .chain(uncertain.iter().map(|(p, _)| p.name()))
        .collect()
}

/// A kind that runs samples of its uncertain parameters: run `r` is sample `r`, its factors
/// `sample` and the parameters' values.
macro_rules! sampled_design {
    ($kind:ty) => {
        impl Design for $kind {
            fn len(&self) -> u64 {
                self.count()
            }
            fn factors(&self) -> Vec<&str> {
                sampled_factors(self.uncertain())
            }
            fn coordinates(&self, run: u64) -> Vec<f64> {
                std::iter::once(run as f64)
                    .chain(self.values(run))
                    .collect()
            }
        }
    };
}
sampled_design!(Sampling);
sampled_design!(Sobol);

impl StudyKind for Sampling {
    fn title(&self) -> String {
        format!("{} samples", self.method().title())
    }
    fn uncertain(&self) -> &[Uncertain] {
        Sampling::uncertain(self)
    }
    fn analyses(&self) -> &'static [Analysis] {
        &[Analysis::Summary, Analysis::Nominal]
    }
    fn ranking(&self) -> Ranking {
        Ranking::Statistics
    }
}

impl StudyKind for Sobol {
    fn title(&self) -> String {
        "Sobol (Saltelli rows) samples".into()
    }
    fn uncertain(&self) -> &[Uncertain] {
        Sobol::uncertain(self)
    }
    fn analyses(&self) -> &'static [Analysis] {
        &[Analysis::Summary, Analysis::Sensitivity, Analysis::Nominal]
    }
    fn ranking(&self) -> Ranking {
        Ranking::Statistics
    }
}

/// Every kind of study. Adding one: its [`StudyKind`] in a file of this module, a variant here,
/// and an arm in [`Kind::get`].
#[derive(Debug, Clone, PartialEq)]
pub enum Kind {
    /// One run per design point.
    Single(Single),
    /// Monte Carlo or Latin-hypercube samples at every design point.
    Sampling(Arc<Sampling>),
    /// A Sobol study's rows at every design point.
    Sobol(Arc<Sobol>),
}

impl Kind {
    /// The kind as its trait.
    pub fn get(&self) -> &dyn StudyKind {
        match self {
            Kind::Single(k) => k,
            Kind::Sampling(k) => k.as_ref(),
            Kind::Sobol(k) => k.as_ref(),
        }
    }

    /// Whether each design point runs more than once, over uncertain parameters.
    pub fn is_sampled(&self) -> bool {
        !self.get().uncertain().is_empty()
    }

    /// Whether its rows get `analysis`.
    pub fn has(&self, analysis: Analysis) -> bool {
        self.get().analyses().contains(&analysis)
    }
}

impl Design for Kind {
    fn len(&self) -> u64 {
        self.get().len()
    }
    fn factors(&self) -> Vec<&str> {
        self.get().factors()
    }
    fn coordinates(&self, run: u64) -> Vec<f64> {
        self.get().coordinates(run)
    }
}
