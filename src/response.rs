//! What a run reports: the summary metrics a sweep keeps per point, and the full time history
//! that only a single simulation asks for. Both are [`Observer`]s, so a sweep never pays for
//! a history it does not keep.

use crate::model::{Drive, MotorReport, Options, Params, Phase, Sample};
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
    /// The longest time step actually taken, s.
    pub dt_used: f64,
    /// Guideway modes the run used (0 on the rigid guideway).
    pub modes_used: usize,
}

/// What evaluating one design measured: the engine's summary (elastic, or rigid when only the
/// rigid guideway runs) and, when both guideways run, the rigid guideway's summary beside it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measured {
    /// The run the metrics describe.
    pub summary: Summary,
    /// The rigid-guideway run, with `guideway: both`.
    pub rigid: Option<Summary>,
}

impl Measured {
    /// A metric by its name in [`METRICS`]; None for an unknown name or a metric this
    /// evaluation has no value for (a rigid comparison without a rigid run).
    pub fn value(&self, name: &str) -> Option<f64> {
        metric(name).and_then(|m| (m.get)(self))
    }
}

/// Whether a lower or a higher value of a metric is the better design.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Sense {
    /// Lower is better (rates, displacements).
    Lower,
    /// Higher is better (contact-force margins).
    Higher,
    /// Neither: a quantity reported for context (times, speeds, steps).
    Neutral,
}

/// One metric: everything results, charts, the optimum and docs need to know of it.
#[derive(Debug, Clone, Copy)]
pub struct MetricDef {
    /// The name used in results.csv, `--json`, `--metric` and `--where`.
    pub name: &'static str,
    /// SI unit ("1" for a dimensionless number).
    pub unit: &'static str,
    /// A readable title, e.g. "Maximum pitch rate".
    pub title: &'static str,
    /// What it is and how a run is reduced to it.
    pub description: &'static str,
    /// Which way is better, for docs and the optimum's default direction.
    pub sense: Sense,
    /// Needs the rigid-guideway run beside the elastic one (`guideway: both`).
    pub needs_rigid: bool,
    /// Its value for an evaluation.
    pub get: fn(&Measured) -> Option<f64>,
}

impl MetricDef {
    /// `Title (unit)`, e.g. "Maximum pitch rate (rad/s)", for chart axes and colour bars.
    pub fn axis_title(&self) -> String {
        match self.unit {
            "1" => self.title.to_string(),
            u => format!("{} ({u})", self.title),
        }
    }
}

/// Every metric, in results.csv order. The objective a sweep ranks by default is the first.
pub const METRICS: &[MetricDef] = &[
    MetricDef {
        name: "max_pitch_rate",
        unit: "rad/s",
        title: "Maximum pitch rate",
        description: "largest absolute pitch rate over the whole launch, 0 <= t <= t_R",
        sense: Sense::Lower,
        needs_rigid: false,
        get: |m| Some(m.summary.max_pitch_rate),
    },
    MetricDef {
        name: "pitch_rate_at_tipoff",
        unit: "rad/s",
        title: "Pitch rate at tip-off",
        description: "pitch rate when the rear shoe leaves the rail (t = t_R)",
        sense: Sense::Lower,
        needs_rigid: false,
        get: |m| Some(m.summary.pitch_rate_at_tipoff),
    },
    MetricDef {
        name: "pitch_at_tipoff",
        unit: "rad",
        title: "Pitch at tip-off",
        description: "pitch angle (nose down positive) at t = t_R",
        sense: Sense::Lower,
        needs_rigid: false,
        get: |m| Some(m.summary.pitch_at_tipoff),
    },
    MetricDef {
        name: "t_front_off",
        unit: "s",
        title: "Front shoe off",
        description: "time the front shoe leaves the rail, t_F",
        sense: Sense::Neutral,
        needs_rigid: false,
        get: |m| Some(m.summary.t_front_off),
    },
    MetricDef {
        name: "t_rear_off",
        unit: "s",
        title: "Rear shoe off",
        description: "time the rear shoe leaves the rail (tip-off), t_R",
        sense: Sense::Neutral,
        needs_rigid: false,
        get: |m| Some(m.summary.t_rear_off),
    },
    MetricDef {
        name: "max_cg_displacement",
        unit: "m",
        title: "Maximum CG displacement",
        description: "largest absolute transverse CG displacement over 0 <= t <= t_R",
        sense: Sense::Lower,
        needs_rigid: false,
        get: |m| Some(m.summary.max_cg_displacement),
    },
    MetricDef {
        name: "exit_speed",
        unit: "m/s",
        title: "Exit speed",
        description: "speed along the rail at t = t_R",
        sense: Sense::Neutral,
        needs_rigid: false,
        get: |m| Some(m.summary.exit_speed),
    },
    MetricDef {
        name: "min_rear_force",
        unit: "N",
        title: "Least rear contact force",
        description: "least rear contact force (R, then R* after t_F); below 0 the shoe would pull on the rail",
        sense: Sense::Higher,
        needs_rigid: false,
        get: |m| Some(m.summary.min_rear_force),
    },
    MetricDef {
        name: "min_front_force",
        unit: "N",
        title: "Least front contact force",
        description: "least front contact force over the two-shoe phase; below 0 the shoe would pull on the rail",
        sense: Sense::Higher,
        needs_rigid: false,
        get: |m| Some(m.summary.min_front_force),
    },
    MetricDef {
        name: "steps",
        unit: "1",
        title: "Time steps",
        description: "time steps the integrator took",
        sense: Sense::Neutral,
        needs_rigid: false,
        get: |m| Some(m.summary.steps as f64),
    },
    MetricDef {
        name: "dt_used",
        unit: "s",
        title: "Time step used",
        description: "the longest time step the integrator actually took (dt, or less where a phase is shorter)",
        sense: Sense::Neutral,
        needs_rigid: false,
        get: |m| Some(m.summary.dt_used),
    },
    MetricDef {
        name: "modes_used",
        unit: "1",
        title: "Modes used",
        description: "guideway modes the run used (0 on the rigid guideway)",
        sense: Sense::Neutral,
        needs_rigid: false,
        get: |m| Some(m.summary.modes_used as f64),
    },
    MetricDef {
        name: "rigid_max_pitch_rate",
        unit: "rad/s",
        title: "Rigid-guideway maximum pitch rate",
        description: "max_pitch_rate of the same design on a rigid guideway (guideway: both)",
        sense: Sense::Lower,
        needs_rigid: true,
        get: |m| m.rigid.map(|r| r.max_pitch_rate),
    },
    MetricDef {
        name: "elastic_rigid_ratio",
        unit: "1",
        title: "Elastic / rigid maximum pitch rate",
        description: "max_pitch_rate on the elastic guideway over that on the rigid one (guideway: both)",
        sense: Sense::Lower,
        needs_rigid: true,
        get: |m| m.rigid.map(|r| m.summary.max_pitch_rate / r.max_pitch_rate),
    },
];

/// What `tipoff simulate` reports of one run: the summary and, for a run driven by a motor, the
/// motor's figures. `--json` prints it as one object (every summary field, then `motor`); the
/// Python package returns the same object.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Report {
    /// The run's metrics.
    #[serde(flatten)]
    pub summary: Summary,
    /// The motor's figures, when a motor drove the run.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub motor: Option<MotorReport>,
}

impl Report {
    /// The report of a run of `params` under `options` that gave `summary`.
    pub fn new(summary: Summary, params: &Params, options: &Options) -> Report {
        let motor = match &options.drive {
            Drive::Motor(curve) => Some(curve.report(params.thrust_scale, summary.t_rear_off)),
            _ => None,
        };
        Report { summary, motor }
    }
}

/// The metric a sweep ranks by unless told otherwise.
pub const OBJECTIVE: &MetricDef = &METRICS[0];

/// The metric called `name`, if there is one.
pub fn metric(name: &str) -> Option<&'static MetricDef> {
    METRICS.iter().find(|m| m.name == name)
}

/// Every metric name, in table order.
pub fn metric_names() -> impl Iterator<Item = &'static str> {
    METRICS.iter().map(|m| m.name)
}

impl Summary {
    /// A metric of this run alone by its name in [`METRICS`] (None for the rigid comparisons).
    pub fn metric(&self, name: &str) -> Option<f64> {
        Measured {
            summary: *self,
            rigid: None,
        }
        .value(name)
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
    /// The summary of a finished run that took `steps` steps of at most `dt_used` on
    /// `modes_used` modes.
    pub fn finish(
        &self,
        t_front_off: f64,
        steps: usize,
        dt_used: f64,
        modes_used: usize,
    ) -> Summary {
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
            dt_used,
            modes_used,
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The report is the summary's fields, then `motor` only for a run a motor drove.
    #[test]
    fn a_report_is_the_summary_then_the_motor() {
        let params = crate::model::Params {
            n: 2,
            ..Default::default()
        };
        let s = crate::simulate(&params, Default::default()).unwrap();
        let plain = serde_json::to_value(Report::new(s, &params, &Default::default())).unwrap();
        assert_eq!(plain, serde_json::to_value(s).unwrap());
        let curve =
            crate::model::ThrustCurve::new("T", vec![(0.0, 5e4), (2.0, 5e4), (2.1, 0.0)]).unwrap();
        let options = Options {
            drive: Drive::Motor(std::sync::Arc::new(curve)),
            ..Default::default()
        };
        let text = serde_json::to_string(&Report::new(s, &params, &options)).unwrap();
        let summary = serde_json::to_string(&s).unwrap();
        let head = summary.strip_suffix('}').unwrap();
        assert!(
            text.starts_with(head) && text[head.len()..].starts_with(",\"motor\":{\"name\":\"T\"")
        );
    }

    /// Every metric is complete, named once, and every field of [`Summary`] is a metric.
    #[test]
    fn every_metric_has_one_complete_entry() {
        let names: Vec<&str> = metric_names().collect();
        let mut unique = names.clone();
        unique.sort();
        unique.dedup();
        assert_eq!(unique.len(), names.len(), "names are unique");
        let s = crate::simulate(
            &crate::model::Params {
                n: 2,
                ..Default::default()
            },
            Default::default(),
        )
        .unwrap();
        let json = serde_json::to_value(s).unwrap();
        for field in json.as_object().unwrap().keys() {
            assert!(
                metric(field).is_some(),
                "Summary field {field} has no metric entry"
            );
        }
        let both = Measured {
            summary: s,
            rigid: Some(s),
        };
        for m in METRICS {
            assert!(
                !m.unit.is_empty() && !m.title.is_empty() && !m.description.is_empty(),
                "{}",
                m.name
            );
            let v = (m.get)(&both).unwrap_or_else(|| panic!("{} has a value", m.name));
            if let Some(field) = json.get(m.name) {
                assert_eq!(Some(v), field.as_f64(), "{} reads its own field", m.name);
            }
            assert_eq!(
                m.needs_rigid,
                (m.get)(&Measured {
                    rigid: None,
                    ..both
                })
                .is_none(),
                "{}",
                m.name
            );
        }
        assert_eq!(both.value("elastic_rigid_ratio"), Some(1.0));
    }
}
