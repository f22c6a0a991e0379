//! What a run reports: the summary metrics a sweep keeps per point, and the full time history
//! that only a single simulation asks for. Both are [`Observer`]s, so a sweep never pays for
//! a history it does not keep.

use crate::model::{Drive, MotorReport, Options, Params, Phase, Sample};
use crate::solver::Observer;
use serde::{Deserialize, Serialize};

mod history;
mod peak;
pub use history::{HISTORY_COLUMNS, History, LATERAL_COLUMNS};
use peak::Peak;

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
    /// max |ψ̄̇| over [0, t_R], rad/s (0 when plane t does not run).
    pub max_yaw_rate: f64,
    /// ψ̄̇ at t_R, rad/s.
    pub yaw_rate_at_tipoff: f64,
    /// ψ̄ at t_R, rad.
    pub yaw_at_tipoff: f64,
    /// max of the total angular rate ω = sqrt(θ̄̇² + ψ̄̇²) over [0, t_R], rad/s.
    pub max_angular_rate: f64,
    /// ω at t_R, rad/s.
    pub angular_rate_at_tipoff: f64,
    /// Largest |lateral rear contact force| (plane t's R, then R*), N.
    pub max_lateral_rear_force: f64,
    /// Largest |lateral front contact force| over the two-shoe phase, N.
    pub max_lateral_front_force: f64,
    /// 1 when a shoe's normal force reverses (takes the sign opposite to its static one), else
    /// 0: see [`reverses`].
    pub pull_off: f64,
    /// The vehicle's mass when the rear shoe leaves the rail, kg (m unless it burns propellant).
    pub mass_at_tipoff: f64,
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
    /// Which stream a study's summary draws this metric's bootstrap resamples from.
    pub bootstrap: Bootstrap,
    /// Its value for an evaluation.
    pub get: fn(&Measured) -> Option<f64>,
}

/// Where a study's summary draws a metric's bootstrap resamples (see
/// [`crate::study::analysis::summary`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Bootstrap {
    /// The one stream that every metric shipped before `Own` existed draws from, metric after
    /// metric in table order and design after design, so that their intervals keep their bits.
    Shared,
    /// Stream k of the bootstrap seed, this metric's alone: adding it moved no other interval
    /// (a metric drawing from the shared stream would shift every draw after its own, in every
    /// later design). Every metric added from now on takes the next k.
    Own(u64),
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

/// Every metric, in results.csv order. The objective a sweep ranks by default is the first. A new
/// metric goes after the last of its kind, with a bootstrap stream of its own (the next
/// [`Bootstrap::Own`]), so that adding it moves no other metric's intervals.
pub const METRICS: &[MetricDef] = &[
    MetricDef {
        name: "max_pitch_rate",
        unit: "rad/s",
        title: "Maximum pitch rate",
        description: "largest absolute pitch rate over the whole launch, 0 <= t <= t_R",
        sense: Sense::Lower,
        needs_rigid: false,
        bootstrap: Bootstrap::Shared,
        get: |m| Some(m.summary.max_pitch_rate),
    },
    MetricDef {
        name: "pitch_rate_at_tipoff",
        unit: "rad/s",
        title: "Pitch rate at tip-off",
        description: "pitch rate when the rear shoe leaves the rail (t = t_R)",
        sense: Sense::Lower,
        needs_rigid: false,
        bootstrap: Bootstrap::Shared,
        get: |m| Some(m.summary.pitch_rate_at_tipoff),
    },
    MetricDef {
        name: "pitch_at_tipoff",
        unit: "rad",
        title: "Pitch at tip-off",
        description: "pitch angle (nose down positive) at t = t_R",
        sense: Sense::Lower,
        needs_rigid: false,
        bootstrap: Bootstrap::Shared,
        get: |m| Some(m.summary.pitch_at_tipoff),
    },
    MetricDef {
        name: "t_front_off",
        unit: "s",
        title: "Front shoe off",
        description: "time the front shoe leaves the rail, t_F",
        sense: Sense::Neutral,
        needs_rigid: false,
        bootstrap: Bootstrap::Shared,
        get: |m| Some(m.summary.t_front_off),
    },
    MetricDef {
        name: "t_rear_off",
        unit: "s",
        title: "Rear shoe off",
        description: "time the rear shoe leaves the rail (tip-off), t_R",
        sense: Sense::Neutral,
        needs_rigid: false,
        bootstrap: Bootstrap::Shared,
        get: |m| Some(m.summary.t_rear_off),
    },
    MetricDef {
        name: "max_cg_displacement",
        unit: "m",
        title: "Maximum CG displacement",
        description: "largest absolute transverse CG displacement over 0 <= t <= t_R",
        sense: Sense::Lower,
        needs_rigid: false,
        bootstrap: Bootstrap::Shared,
        get: |m| Some(m.summary.max_cg_displacement),
    },
    MetricDef {
        name: "exit_speed",
        unit: "m/s",
        title: "Exit speed",
        description: "speed along the rail at t = t_R",
        sense: Sense::Neutral,
        needs_rigid: false,
        bootstrap: Bootstrap::Shared,
        get: |m| Some(m.summary.exit_speed),
    },
    MetricDef {
        name: "min_rear_force",
        unit: "N",
        title: "Least rear contact force",
        description: "least rear contact force (R, then R* after t_F); below 0 the shoe would pull on the rail",
        sense: Sense::Higher,
        needs_rigid: false,
        bootstrap: Bootstrap::Shared,
        get: |m| Some(m.summary.min_rear_force),
    },
    MetricDef {
        name: "min_front_force",
        unit: "N",
        title: "Least front contact force",
        description: "least front contact force over the two-shoe phase; below 0 the shoe would pull on the rail",
        sense: Sense::Higher,
        needs_rigid: false,
        bootstrap: Bootstrap::Shared,
        get: |m| Some(m.summary.min_front_force),
    },
    MetricDef {
        name: "steps",
        unit: "1",
        title: "Time steps",
        description: "time steps the integrator took",
        sense: Sense::Neutral,
        needs_rigid: false,
        bootstrap: Bootstrap::Shared,
        get: |m| Some(m.summary.steps as f64),
    },
    MetricDef {
        name: "dt_used",
        unit: "s",
        title: "Time step used",
        description: "the longest time step the integrator actually took (dt, or less where a phase is shorter)",
        sense: Sense::Neutral,
        needs_rigid: false,
        bootstrap: Bootstrap::Shared,
        get: |m| Some(m.summary.dt_used),
    },
    MetricDef {
        name: "modes_used",
        unit: "1",
        title: "Modes used",
        description: "guideway modes the run used (0 on the rigid guideway)",
        sense: Sense::Neutral,
        needs_rigid: false,
        bootstrap: Bootstrap::Shared,
        get: |m| Some(m.summary.modes_used as f64),
    },
    MetricDef {
        name: "max_yaw_rate",
        unit: "rad/s",
        title: "Maximum yaw rate",
        description: "largest absolute yaw rate (the lateral plane's rate, nose towards +t positive) over the whole launch, 0 <= t <= t_R",
        sense: Sense::Lower,
        needs_rigid: false,
        bootstrap: Bootstrap::Shared,
        get: |m| Some(m.summary.max_yaw_rate),
    },
    MetricDef {
        name: "yaw_rate_at_tipoff",
        unit: "rad/s",
        title: "Yaw rate at tip-off",
        description: "yaw rate when the rear shoe leaves the rail (t = t_R)",
        sense: Sense::Lower,
        needs_rigid: false,
        bootstrap: Bootstrap::Shared,
        get: |m| Some(m.summary.yaw_rate_at_tipoff),
    },
    MetricDef {
        name: "yaw_at_tipoff",
        unit: "rad",
        title: "Yaw at tip-off",
        description: "yaw angle (nose towards +t positive: the right with the rail on top) at t = t_R",
        sense: Sense::Lower,
        needs_rigid: false,
        bootstrap: Bootstrap::Shared,
        get: |m| Some(m.summary.yaw_at_tipoff),
    },
    MetricDef {
        name: "max_angular_rate",
        unit: "rad/s",
        title: "Maximum angular rate",
        description: "largest total angular rate sqrt(pitch rate^2 + yaw rate^2) over 0 <= t <= t_R (max_pitch_rate when nothing acts laterally)",
        sense: Sense::Lower,
        needs_rigid: false,
        bootstrap: Bootstrap::Shared,
        get: |m| Some(m.summary.max_angular_rate),
    },
    MetricDef {
        name: "angular_rate_at_tipoff",
        unit: "rad/s",
        title: "Angular rate at tip-off",
        description: "total angular rate sqrt(pitch rate^2 + yaw rate^2) at t = t_R",
        sense: Sense::Lower,
        needs_rigid: false,
        bootstrap: Bootstrap::Shared,
        get: |m| Some(m.summary.angular_rate_at_tipoff),
    },
    MetricDef {
        name: "max_lateral_rear_force",
        unit: "N",
        title: "Peak lateral rear force",
        description: "largest absolute lateral contact force on the rear shoe (the yaw plane's R, then R*)",
        sense: Sense::Lower,
        needs_rigid: false,
        bootstrap: Bootstrap::Shared,
        get: |m| Some(m.summary.max_lateral_rear_force),
    },
    MetricDef {
        name: "max_lateral_front_force",
        unit: "N",
        title: "Peak lateral front force",
        description: "largest absolute lateral contact force on the front shoe over the two-shoe phase",
        sense: Sense::Lower,
        needs_rigid: false,
        bootstrap: Bootstrap::Shared,
        get: |m| Some(m.summary.max_lateral_front_force),
    },
    MetricDef {
        name: PULL_OFF,
        unit: "1",
        title: "Pull-off",
        description: "1 when a shoe's normal force reverses, taking the sign opposite to its static one (on top of the rail: it would have to pull on the rail; slung under it: push), else 0; a shoe with no normal force at rest (the rail at the side) cannot reverse",
        sense: Sense::Lower,
        needs_rigid: false,
        bootstrap: Bootstrap::Shared,
        get: |m| Some(m.summary.pull_off),
    },
    MetricDef {
        name: "mass_at_tipoff",
        unit: "kg",
        title: "Mass at tip-off",
        description: "the vehicle's mass when the rear shoe leaves the rail, m - I(t_R)/exhaust_velocity with mass_depletion = 1 and a known exhaust velocity, else m",
        sense: Sense::Neutral,
        needs_rigid: false,
        bootstrap: Bootstrap::Own(1),
        get: |m| Some(m.summary.mass_at_tipoff),
    },
    MetricDef {
        name: "rigid_max_pitch_rate",
        unit: "rad/s",
        title: "Rigid-guideway maximum pitch rate",
        description: "max_pitch_rate of the same design on a rigid guideway (guideway: both)",
        sense: Sense::Lower,
        needs_rigid: true,
        bootstrap: Bootstrap::Shared,
        get: |m| m.rigid.map(|r| r.max_pitch_rate),
    },
    MetricDef {
        name: "elastic_rigid_ratio",
        unit: "1",
        title: "Elastic / rigid maximum pitch rate",
        description: "max_pitch_rate on the elastic guideway over that on the rigid one (guideway: both)",
        sense: Sense::Lower,
        needs_rigid: true,
        bootstrap: Bootstrap::Shared,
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
    /// What the user should know of the inputs (a wind that loads nothing), when anything.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub notes: Vec<String>,
}

impl Report {
    /// The report of a run of `params` under `options` that gave `summary`.
    pub fn new(summary: Summary, params: &Params, options: &Options) -> Report {
        let motor = match &options.drive {
            Drive::Motor(curve) => Some(
                curve.report(
                    params.thrust_scale,
                    summary.t_rear_off,
                    crate::model::exhaust_velocity(params, &options.drive)
                        .map(|c_e| (c_e, params.m - summary.mass_at_tipoff)),
                ),
            ),
            _ => None,
        };
        Report {
            summary,
            motor,
            notes: params.notes(),
        }
    }
}

/// The metric a sweep ranks by unless told otherwise.
pub const OBJECTIVE: &MetricDef = &METRICS[0];

/// The name of the pull-off metric (see [`reverses`]): what a study's pull-off fraction and an
/// optimum's `--where 'pull_off=0'` read.
pub const PULL_OFF: &str = "pull_off";

/// Whether a run's metrics (by name, as `value` reads them) record a pull-off: the one test
/// every reader of results applies (a study's `pull_off_fraction`). None when the metric is
/// missing.
pub fn pulled_off(value: impl Fn(&str) -> Option<f64>) -> Option<bool> {
    value(PULL_OFF).map(|v| v != 0.0)
}

/// Whether a shoe whose normal force at rest is `at_rest` and ranged over `[least, most]` during
/// the launch reversed it: the force took the sign opposite to the static one. On top of the
/// rail (at rest > 0, the paper's) that is a force below 0, the shoe pulling on the rail, as
/// before the two planes existed; slung under it (at rest < 0, the shoe hanging) a force above
/// 0. A shoe with no normal force at rest (the rail at the vehicle's side, no normal load) has
/// no side to leave: whatever loads it in n, either way, its captive fit takes, and nothing
/// counts as a reversal (its lateral load is reported as max_lateral_*_force).
pub fn reverses(at_rest: f64, least: f64, most: f64) -> bool {
    (at_rest > 0.0 && least < 0.0) || (at_rest < 0.0 && most > 0.0)
}

/// The metrics whose charts a sweep draws: the objective, and the total and yaw rates when
/// plane t ran at some point (`lateral`).
pub fn charted(lateral: bool) -> Vec<&'static str> {
    let mut m = vec![OBJECTIVE.name];
    if lateral {
        m.extend(["max_angular_rate", "max_yaw_rate"]);
    }
    m
}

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

/// The total angular rate ω = sqrt(θ̄̇² + ψ̄̇²) of a pitch rate and a yaw rate, rad/s (a plain
/// square root, not `hypot`: it is taken every step of a two-plane run, and rates are far from
/// overflow).
#[inline(always)]
pub fn total_rate(pitch_rate: f64, yaw_rate: f64) -> f64 {
    (pitch_rate * pitch_rate + yaw_rate * yaw_rate).sqrt()
}

/// Accumulates a [`Summary`] from samples.
#[derive(Debug, Clone, Copy)]
pub struct SummaryObserver {
    max_pitch_rate: Peak,
    max_cg: f64,
    min_rear: f64,
    min_front: f64,
    max_rear: f64,
    max_front: f64,
    /// Whether the largest forces are needed: only a shoe hanging at rest (negative static
    /// force) reverses by a force above zero; on top of the rail the least forces tell it.
    track_max: bool,
    last: Option<Sample>,
    /// Plane t's, when it runs: max |ψ̄̇|, max ω, max |lateral R|, max |lateral F|, last sample.
    max_yaw_rate: Peak,
    max_angular_rate: Peak,
    max_lateral: [f64; 2],
    /// ψ̄ and ψ̄̇ of plane t's last sample.
    last_yaw: Option<(f64, f64)>,
}

impl Default for SummaryObserver {
    fn default() -> Self {
        SummaryObserver {
            max_pitch_rate: Peak::default(),
            max_cg: 0.0,
            min_rear: f64::INFINITY,
            min_front: f64::INFINITY,
            max_rear: f64::NEG_INFINITY,
            max_front: f64::NEG_INFINITY,
            track_max: true,
            last: None,
            max_yaw_rate: Peak::default(),
            max_angular_rate: Peak::default(),
            max_lateral: [0.0; 2],
            last_yaw: None,
        }
    }
}

impl Observer for SummaryObserver {
    #[inline(always)]
    fn observe(&mut self, s: &Sample) {
        self.max_pitch_rate.push(s.phase, s.t, s.pitch_rate.abs());
        self.max_cg = self.max_cg.max(s.cg.abs());
        self.min_rear = self.min_rear.min(s.rear_force);
        if self.track_max {
            self.max_rear = self.max_rear.max(s.rear_force);
        }
        if let Some(f) = s.front_force {
            self.min_front = self.min_front.min(f);
            if self.track_max {
                self.max_front = self.max_front.max(f);
            }
        }
        self.last = Some(*s);
    }

    #[inline(always)]
    fn observe_planes(&mut self, pitch: &Sample, yaw: &Sample) {
        self.observe(pitch);
        self.max_yaw_rate
            .push(yaw.phase, yaw.t, yaw.pitch_rate.abs());
        self.max_angular_rate.push(
            pitch.phase,
            pitch.t,
            total_rate(pitch.pitch_rate, yaw.pitch_rate),
        );
        self.max_lateral[0] = self.max_lateral[0].max(yaw.rear_force.abs());
        if let Some(f) = yaw.front_force {
            self.max_lateral[1] = self.max_lateral[1].max(f.abs());
        }
        self.last_yaw = Some((yaw.pitch, yaw.pitch_rate));
    }
}

impl SummaryObserver {
    /// An observer for `launch`: it follows only what the launch's pull-off verdict needs (the
    /// default observer follows everything; both give the same summary).
    pub fn for_launch(launch: &crate::model::Launch) -> Self {
        SummaryObserver {
            track_max: launch.static_forces().iter().any(|&f| f < 0.0),
            ..SummaryObserver::default()
        }
    }

    /// The summary of a finished run of `launch` that ended as `end`.
    pub fn finish(&self, launch: &crate::model::Launch, end: crate::solver::RunEnd) -> Summary {
        let last = self.last.expect("a run observes at least its first sample");
        debug_assert_eq!(last.phase, Phase::TipOff);
        let modes_used = match launch.options.guideway {
            crate::model::Guideway::Elastic => launch.params.n,
            crate::model::Guideway::Rigid => 0,
        };
        // Without plane t, ω is |θ̄̇| exactly.
        let (yaw_rate, yaw, max_angular, angular) = match self.last_yaw {
            Some((yaw, rate)) => (
                rate,
                yaw,
                self.max_angular_rate.max(),
                total_rate(last.pitch_rate, rate),
            ),
            None => (0.0, 0.0, self.max_pitch_rate.max(), last.pitch_rate.abs()),
        };
        let [rear, front] = launch.static_forces();
        let pull_off = reverses(rear, self.min_rear, self.max_rear)
            || reverses(front, self.min_front, self.max_front);
        Summary {
            t_front_off: launch.t_front_off,
            t_rear_off: last.t,
            max_pitch_rate: self.max_pitch_rate.max(),
            pitch_rate_at_tipoff: last.pitch_rate,
            pitch_at_tipoff: last.pitch,
            max_cg_displacement: self.max_cg,
            exit_speed: last.zeta_rate,
            min_rear_force: self.min_rear,
            min_front_force: self.min_front,
            max_yaw_rate: self.max_yaw_rate.max(),
            yaw_rate_at_tipoff: yaw_rate,
            yaw_at_tipoff: yaw,
            max_angular_rate: max_angular,
            angular_rate_at_tipoff: angular,
            max_lateral_rear_force: self.max_lateral[0],
            max_lateral_front_force: self.max_lateral[1],
            pull_off: f64::from(u8::from(pull_off)),
            mass_at_tipoff: launch.mass_at(launch.t_rear_off).m,
            steps: end.steps,
            dt_used: end.max_step,
            modes_used,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A reversal is a force of the sign opposite to the static one: below zero for a shoe
    /// pressing on the rail at rest, above zero for one hanging from it, never for one with no
    /// normal force at rest; the pull-off metric reads it back.
    #[test]
    fn a_force_reversal_is_measured_against_the_static_sign() {
        assert!(reverses(100.0, -1.0, 200.0));
        assert!(!reverses(100.0, 0.0, 200.0));
        assert!(reverses(-100.0, -300.0, 1.0));
        assert!(!reverses(-100.0, -300.0, 0.0));
        assert!(!reverses(0.0, -50.0, 50.0));
        assert_eq!(pulled_off(|n| (n == PULL_OFF).then_some(1.0)), Some(true));
        assert_eq!(pulled_off(|n| (n == PULL_OFF).then_some(0.0)), Some(false));
        assert_eq!(pulled_off(|_| None), None);
        assert_eq!(charted(false), [OBJECTIVE.name]);
        for m in charted(true) {
            assert!(metric(m).is_some(), "{m}");
        }
    }

    /// The observer made for a launch and the default one give the same summary.
    #[test]
    fn the_observer_for_a_launch_follows_what_the_default_does() {
        for roll in [0.0, 180.0] {
            let p = crate::model::Params {
                n: 4,
                rail_roll: f64::to_radians(roll),
                ..Default::default()
            };
            let launch = crate::model::Launch::new(&p, Default::default()).unwrap();
            let mut both = (
                SummaryObserver::for_launch(&launch),
                SummaryObserver::default(),
            );
            let end = crate::solver::simulate(&launch, &mut both).unwrap();
            let (a, b) = both;
            assert_eq!(a.finish(&launch, end), b.finish(&launch, end), "{roll}");
        }
    }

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
        // Each metric with a bootstrap stream of its own has a different one.
        let mut own: Vec<u64> = METRICS
            .iter()
            .filter_map(|m| match m.bootstrap {
                Bootstrap::Own(k) => Some(k),
                Bootstrap::Shared => None,
            })
            .collect();
        let n = own.len();
        own.sort();
        own.dedup();
        assert!(n >= 1 && own.len() == n && !own.contains(&0), "{own:?}");
    }
}
