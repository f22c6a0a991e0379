//! The time history of one run, which only a single simulation asks for: every sample of plane
//! n, and plane t's beside them when it ran, as the rows `tipoff simulate --out` writes.

use super::total_rate;
use crate::model::Sample;
use crate::solver::Observer;

/// Keeps every sample: the time history of one run.
#[derive(Debug, Clone, Default)]
pub struct History {
    /// The rows, in time order (t_F appears twice: end of two-shoe, start of tip-off).
    pub samples: Vec<Sample>,
    /// Plane t's rows beside them, one for one, when plane t runs (else empty).
    pub yaw: Vec<Sample>,
}

impl Observer for History {
    fn observe(&mut self, s: &Sample) {
        self.samples.push(*s);
    }

    fn observe_planes(&mut self, pitch: &Sample, yaw: &Sample) {
        self.samples.push(*pitch);
        self.yaw.push(*yaw);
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

/// The columns a history adds when plane t runs, after [`HISTORY_COLUMNS`]: plane t's CG
/// displacement and velocity, yaw, yaw rate, yaw acceleration in tip-off and lateral shoe
/// forces, and the total angular rate. A planar history has none of them (its file keeps the
/// bytes it had before the two planes).
pub const LATERAL_COLUMNS: [&str; 8] = [
    "lateral_cg",
    "lateral_cg_rate",
    "yaw",
    "yaw_rate",
    "yaw_acc",
    "lateral_rear_force",
    "lateral_front_force",
    "angular_rate",
];

/// A value, or empty where a quantity does not exist in that phase.
fn cell(v: Option<f64>) -> String {
    v.map(|v| v.to_string()).unwrap_or_default()
}

impl History {
    /// One row as strings (empty where a quantity does not exist in that phase).
    pub fn row(s: &Sample) -> [String; 12] {
        [
            s.t.to_string(),
            s.phase.name().to_string(),
            s.zeta.to_string(),
            s.zeta_rate.to_string(),
            s.cg.to_string(),
            s.cg_rate.to_string(),
            s.pitch.to_string(),
            s.pitch_rate.to_string(),
            cell(s.pitch_acc),
            s.rear_force.to_string(),
            cell(s.front_force),
            if s.front_force.is_some() { "R,F" } else { "R*" }.to_string(),
        ]
    }

    /// The history's columns: [`HISTORY_COLUMNS`], and [`LATERAL_COLUMNS`] when plane t ran.
    pub fn columns(&self) -> Vec<&'static str> {
        let mut c = HISTORY_COLUMNS.to_vec();
        if !self.yaw.is_empty() {
            c.extend(LATERAL_COLUMNS);
        }
        c
    }

    /// Row i in [`History::columns`] order.
    pub fn record(&self, i: usize) -> Vec<String> {
        let s = &self.samples[i];
        let mut row = History::row(s).to_vec();
        if let Some(y) = self.yaw.get(i) {
            row.extend([
                y.cg.to_string(),
                y.cg_rate.to_string(),
                y.pitch.to_string(),
                y.pitch_rate.to_string(),
                cell(y.pitch_acc),
                y.rear_force.to_string(),
                cell(y.front_force),
                total_rate(s.pitch_rate, y.pitch_rate).to_string(),
            ]);
        }
        row
    }
}
