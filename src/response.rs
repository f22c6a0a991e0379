//! What a run reports: the summary metrics a sweep keeps per point, and the full time history
//! that only a single simulation asks for. Both are [`Observer`]s, so a sweep never pays for
//! a history it does not keep.

use crate::model::{Phase, Sample};
use crate::solver::Observer;
use serde::{Deserialize, Serialize};

/// The summary of one run. Field names are the public metric names (CLI `--json`, results.csv).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Time the front shoe leaves the rail, s.
    pub t_front_off: f64,
    /// Time the rear shoe leaves the rail (tip-off), s.
    pub t_rear_off: f64,
    /// max |θ̄̇| over [0, t_R], rad/s.
    pub max_pitch_rate: f64,
    /// θ̄̇ at t_R, rad/s.
    pub pitch_rate_at_tipoff: f64,
    /// θ̄ at t_R, rad.
    pub pitch_at_tipoff: f64,
    /// max |ȳ| over [0, t_R], m.
    pub max_cg_displacement: f64,
    /// ζ̇ at t_R, m/s.
    pub exit_speed: f64,
    /// Least rear contact force (R, then R*), N; negative means the shoe would pull on the rail.
    pub min_rear_force: f64,
    /// Least front contact force over the two-shoe phase, N.
    pub min_front_force: f64,
    /// Time steps taken.
    pub steps: usize,
}

/// The names of the floating-point summary metrics, in [`Summary`] order.
pub const METRICS: [&str; 9] = [
    "max_pitch_rate",
    "pitch_rate_at_tipoff",
    "pitch_at_tipoff",
    "t_front_off",
    "t_rear_off",
    "max_cg_displacement",
    "exit_speed",
    "min_rear_force",
    "min_front_force",
];

impl Summary {
    /// A metric by its name in [`METRICS`] (or `steps`).
    pub fn metric(&self, name: &str) -> Option<f64> {
        Some(match name {
            "max_pitch_rate" => self.max_pitch_rate,
            "pitch_rate_at_tipoff" => self.pitch_rate_at_tipoff,
            "pitch_at_tipoff" => self.pitch_at_tipoff,
            "t_front_off" => self.t_front_off,
            "t_rear_off" => self.t_rear_off,
            "max_cg_displacement" => self.max_cg_displacement,
            "exit_speed" => self.exit_speed,
            "min_rear_force" => self.min_rear_force,
            "min_front_force" => self.min_front_force,
            "steps" => self.steps as f64,
            _ => return None,
        })
    }
}

/// Accumulates a [`Summary`] from samples.
#[derive(Debug, Clone, Copy)]
pub struct SummaryObserver {
    max_pitch_rate: f64,
    max_cg: f64,
    min_rear: f64,
    min_front: f64,
    last: Option<Sample>,
}

impl Default for SummaryObserver {
    fn default() -> Self {
        SummaryObserver {
            max_pitch_rate: 0.0,
            max_cg: 0.0,
            min_rear: f64::INFINITY,
            min_front: f64::INFINITY,
            last: None,
        }
    }
}

impl Observer for SummaryObserver {
    #[inline]
    fn observe(&mut self, s: &Sample) {
        self.max_pitch_rate = self.max_pitch_rate.max(s.pitch_rate.abs());
        self.max_cg = self.max_cg.max(s.cg.abs());
        self.min_rear = self.min_rear.min(s.rear_force);
        if let Some(f) = s.front_force {
            self.min_front = self.min_front.min(f);
        }
        self.last = Some(*s);
    }
}

impl SummaryObserver {
    /// The summary of a finished run.
    pub fn finish(&self, t_front_off: f64, steps: usize) -> Summary {
        let last = self.last.expect("a run observes at least its first sample");
        debug_assert_eq!(last.phase, Phase::TipOff);
        Summary {
            t_front_off,
            t_rear_off: last.t,
            max_pitch_rate: self.max_pitch_rate,
            pitch_rate_at_tipoff: last.pitch_rate,
            pitch_at_tipoff: last.pitch,
            max_cg_displacement: self.max_cg,
            exit_speed: last.zeta_rate,
            min_rear_force: self.min_rear,
            min_front_force: self.min_front,
            steps,
        }
    }
}

/// Keeps every sample: the time history of one run.
#[derive(Debug, Clone, Default)]
pub struct History {
    /// The rows, in time order (t_F appears twice: end of two-shoe, start of tip-off).
    pub samples: Vec<Sample>,
}

impl Observer for History {
    fn observe(&mut self, s: &Sample) {
        self.samples.push(*s);
    }
}

/// Column names of a time history, in [`History::row`] order.
pub const HISTORY_COLUMNS: [&str; 12] = [
    "t",
    "phase",
    "zeta",
    "zeta_rate",
    "cg",
    "cg_rate",
    "pitch",
    "pitch_rate",
    "pitch_acc",
    "rear_force",
    "front_force",
    "contact",
];

impl History {
    /// One row as strings (empty where a quantity does not exist in that phase).
    pub fn row(s: &Sample) -> [String; 12] {
        let opt = |v: Option<f64>| v.map(|v| v.to_string()).unwrap_or_default();
        [
            s.t.to_string(),
            s.phase.name().to_string(),
            s.zeta.to_string(),
            s.zeta_rate.to_string(),
            s.cg.to_string(),
            s.cg_rate.to_string(),
            s.pitch.to_string(),
            s.pitch_rate.to_string(),
            opt(s.pitch_acc),
            s.rear_force.to_string(),
            opt(s.front_force),
            if s.front_force.is_some() { "R,F" } else { "R*" }.to_string(),
        ]
    }
}
