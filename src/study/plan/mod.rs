//! A [`Plan`] is a validated, self-contained description of a study: its design points (a grid or
//! a list), its kind (what runs at each), the base parameters in force and the run setup, from
//! which any point can be rebuilt by its index alone. It is built by [`Plan::new`] and nothing
//! else — from a spec ([`crate::study::spec`]) or from a sweep.json ([`record`]) — so a plan that
//! exists is one a spec could have made. The store, the runner, shards, resume and merge see a
//! plan only through its points; what kind of study it is, only the design and analysis modules
//! ask.

pub mod record;
mod show;

use super::design::{Analysis, Axis, Design, Grid, Kind, MOTOR_AXIS, Space};
use crate::evaluate::{Evaluation, Evaluator, GuidewayChoice, Row, Setup};
use crate::model::{Conventions, MeasuredRail, ParamRef, Params, ThrustCurve};
use std::sync::Arc;
use thiserror::Error;

/// Default cap on the number of points (raise with `--max-points`).
pub const DEFAULT_MAX_POINTS: u64 = 10_000_000;

/// What `cg_fraction` sets: d1 = cg_fraction · d.
pub const CG_FRACTION_SETS: [&str; 1] = ["d1"];

/// Why parts do not make a plan: where (a path inside the plan, e.g. `axes.L`) and why.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{path}: {message}")]
pub struct PlanError {
    /// Where in the plan, as a spec's JSON path would name it (`axes.L`, `uncertain.m`).
    pub path: String,
    /// What is wrong and what would be valid.
    pub message: String,
}

fn error(path: impl Into<String>, message: impl Into<String>) -> PlanError {
    PlanError {
        path: path.into(),
        message: message.into(),
    }
}

/// The parts of a plan before they are checked together ([`Plan::new`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Parts {
    /// Study name (safe as a directory name).
    pub name: String,
    /// What it is for.
    pub description: String,
    /// Every parameter value in force before the design's and the kind's are applied.
    pub base: Params,
    /// The design points.
    pub space: Space,
    /// What runs at each.
    pub kind: Kind,
    /// Paper or consistent.
    pub conventions: Conventions,
    /// Which guideway model(s).
    pub guideway: GuidewayChoice,
    /// d1 = cg_fraction · d when given.
    pub cg_fraction: Option<f64>,
    /// The motor every point runs with, if any.
    pub motor: Option<Arc<ThrustCurve>>,
    /// The motors of a motor axis, in its order.
    pub motors: Vec<Arc<ThrustCurve>>,
    /// The measured rail profile, if any.
    pub rail_profile: Option<Arc<MeasuredRail>>,
    /// The angles the spec wrote in degrees: stored in radians, shown in degrees.
    pub degrees: Vec<ParamRef>,
    /// How the charts show the results.
    pub chart: ChartSettings,
}

/// How a study's charts show its results: contour levels given outright, or a range the levels
/// are chosen over (so that twin studies share one colour scale); by default chosen from the
/// data, denser towards the best value.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChartSettings {
    /// Exactly these contour levels (increasing).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub levels: Vec<f64>,
    /// Levels chosen over this range, [low, high], whatever the data's own.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub range: Option<[f64; 2]>,
    /// With a range: the values the levels are dense near besides its best end (the optima of
    /// twin studies drawn on one scale, each resolved on its own chart).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub dense_near: Vec<f64>,
}

impl ChartSettings {
    /// Whether nothing is set (the charts choose from the data).
    pub fn is_default(&self) -> bool {
        *self == ChartSettings::default()
    }

    /// Why the settings cannot be drawn, if they cannot: levels finite and increasing, a range
    /// with low < high, not both.
    pub fn check(&self) -> Result<(), PlanError> {
        if !self.levels.is_empty() && self.range.is_some() {
            return Err(error("chart", "give `levels` or `range`, not both"));
        }
        if let Some(k) = (0..self.levels.len()).find(|&k| {
            !self.levels[k].is_finite() || (k > 0 && self.levels[k] <= self.levels[k - 1])
        }) {
            return Err(error(
                format!("chart.levels[{k}]"),
                "levels are finite numbers, each greater than the one before",
            ));
        }
        if let Some([lo, hi]) = self.range
            && !(lo.is_finite() && hi.is_finite() && lo < hi)
        {
            return Err(error(
                "chart.range",
                format!("[{lo}, {hi}]: expected [low, high] with low < high"),
            ));
        }
        if !self.dense_near.is_empty() {
            let Some([lo, hi]) = self.range else {
                return Err(error("chart.dense_near", "goes with a `range`"));
            };
            if let Some(v) = self.dense_near.iter().find(|v| !(lo..=hi).contains(*v)) {
                return Err(error(
                    "chart.dense_near",
                    format!("{v} is outside the range [{lo}, {hi}]"),
                ));
            }
        }
        Ok(())
    }
}

/// A validated study.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    parts: Parts,
    points: u64,
}

impl Plan {
    /// Checks the parts together and makes the plan; `max_points` caps its runs.
    pub fn new(parts: Parts, max_points: u64) -> Result<Plan, PlanError> {
        check_name(&parts.name).map_err(|m| error("name", m))?;
        parts.chart.check()?;
        for def in crate::model::PARAMS {
            let v = (def.get)(&parts.base);
            if !def.admits(v) {
                return Err(error(
                    format!("base.{}", def.name),
                    format!(
                        "{} = {v}: expected {}; every point would be invalid",
                        def.name,
                        def.range_text()
                    ),
                ));
            }
        }
        // Every factor once, wherever it is given.
        let axes = parts.space.axes();
        for (k, a) in axes.iter().enumerate() {
            let here = format!("axes.{}", a.name);
            a.check().map_err(|m| error(&here, m))?;
            if axes[..k].iter().any(|b| b.name == a.name) {
                return Err(error(here, "swept twice"));
            }
        }
        let design_factors = parts.space.factors();
        for (p, _) in parts.kind.get().uncertain() {
            if design_factors.contains(&p.name()) {
                return Err(error(
                    format!("uncertain.{p}"),
                    format!("`{p}` is uncertain and also a design factor; give it in one place"),
                ));
            }
        }
        let factors: Vec<&str> = design_factors
            .iter()
            .copied()
            .chain(parts.kind.get().uncertain().iter().map(|(p, _)| p.name()))
            .collect();
        if let Some(f) = parts.cg_fraction {
            if !(f.is_finite() && (0.0..=1.0).contains(&f)) {
                return Err(error(
                    "cg_fraction",
                    format!("{f}: expected 0 <= cg_fraction <= 1 (d1 = cg_fraction * d)"),
                ));
            }
            if let Some(n) = factors.iter().find(|n| CG_FRACTION_SETS.contains(n)) {
                return Err(error(
                    "cg_fraction",
                    format!("`{n}` is set by cg_fraction and cannot also be a factor; drop one"),
                ));
            }
        }
        let motor_axis = axes.iter().find(|a| a.name == MOTOR_AXIS);
        match (motor_axis, &parts.motor) {
            (Some(_), Some(_)) => {
                return Err(error(
                    "motor",
                    "the plan has both a motor and a motor axis; give the motors on the axis only",
                ));
            }
            (Some(a), None) if a.labels.len() != parts.motors.len() => {
                return Err(error(
                    "motors",
                    format!(
                        "{} motors for the {} values of the motor axis",
                        parts.motors.len(),
                        a.values.len()
                    ),
                ));
            }
            (None, _) if !parts.motors.is_empty() => {
                return Err(error("motors", "motors without a motor axis"));
            }
            _ => {}
        }
        if parts.motor.is_some() || motor_axis.is_some() {
            let ramp = crate::motor::RAMP_ONLY;
            if let Some(n) = factors.iter().find(|n| ramp.contains(n)) {
                return Err(error(
                    n.to_string(),
                    crate::motor::ramp_only_refusal(n, "a motor"),
                ));
            }
        }
        for p in &parts.degrees {
            if p.def().unit != "rad" {
                return Err(error(
                    "degrees",
                    format!("`{p}` is not an angle: only angles are shown in degrees"),
                ));
            }
        }
        let designs = parts.space.len();
        let points = designs.checked_mul(parts.kind.len()).filter(|&p| p >= 1);
        let points = match points {
            Some(p) if p <= max_points => p,
            _ => {
                let total = designs as f64 * parts.kind.len() as f64;
                return Err(error(
                    if parts.kind.is_sampled() {
                        "samples.count"
                    } else {
                        "axes"
                    },
                    format!(
                        "{designs} design points × {} runs = {total:.3e} points, more than the \
                         limit of {max_points} points; use fewer or raise the limit with \
                         --max-points",
                        parts.kind.len()
                    ),
                ));
            }
        };
        Ok(Plan { parts, points })
    }

    /// Study name (safe as a directory name).
    pub fn name(&self) -> &str {
        &self.parts.name
    }

    /// What it is for.
    pub fn description(&self) -> &str {
        &self.parts.description
    }

    /// Every parameter value in force before the factors are applied.
    pub fn base(&self) -> &Params {
        &self.parts.base
    }

    /// The design points.
    pub fn space(&self) -> &Space {
        &self.parts.space
    }

    /// The grid's axes (none for a list study).
    pub fn axes(&self) -> &[Axis] {
        self.parts.space.axes()
    }

    /// The grid, when the design points form one.
    pub fn grid(&self) -> Option<&Grid> {
        self.parts.space.grid()
    }

    /// The axis called `name`, with its position.
    pub fn axis(&self, name: &str) -> Option<(usize, &Axis)> {
        self.axes().iter().enumerate().find(|(_, a)| a.name == name)
    }

    /// What runs at each design point.
    pub fn kind(&self) -> &Kind {
        &self.parts.kind
    }

    /// Paper or consistent.
    pub fn conventions(&self) -> Conventions {
        self.parts.conventions
    }

    /// Which guideway model(s).
    pub fn guideway(&self) -> GuidewayChoice {
        self.parts.guideway
    }

    /// d1 = cg_fraction · d when given.
    pub fn cg_fraction(&self) -> Option<f64> {
        self.parts.cg_fraction
    }

    /// The parts the plan was made of.
    pub fn parts(&self) -> &Parts {
        &self.parts
    }

    /// How the charts show the results.
    pub fn chart(&self) -> &ChartSettings {
        &self.parts.chart
    }

    /// Whether the spec wrote parameter `name` in degrees (it is shown in degrees).
    pub fn in_degrees(&self, name: &str) -> bool {
        self.parts.degrees.iter().any(|p| p.name() == name)
    }

    /// Number of runs (design points × runs per design).
    pub fn points(&self) -> u64 {
        self.points
    }

    /// Number of design points (grid points, or a list's rows).
    pub fn designs(&self) -> u64 {
        self.parts.space.len()
    }

    /// Runs per design point (1 for a plain sweep).
    pub fn runs_per_design(&self) -> u64 {
        self.parts.kind.len()
    }

    /// Whether its rows get `analysis`.
    pub fn has(&self, analysis: Analysis) -> bool {
        self.parts.kind.has(analysis)
    }

    /// The names of the factors each point sets, in column order: the design's, then the
    /// kind's (a sampling study's `sample` and uncertain parameters).
    pub fn factors(&self) -> Vec<&str> {
        let mut f = self.design_factors();
        f.extend(self.parts.kind.factors());
        f
    }

    /// The design's factors: the grid's axes, or a list study's columns.
    pub fn design_factors(&self) -> Vec<&str> {
        self.parts.space.factors()
    }

    /// The design factors' values at design point `design`.
    pub fn design_coordinates(&self, design: u64) -> Vec<f64> {
        self.parts.space.coordinates(design)
    }

    /// The design factors' values at design point `design` as results fields (a motor by name).
    pub fn design_fields(&self, design: u64) -> Vec<String> {
        self.parts.space.fields(design)
    }

    /// The factors' values at point `index` (point = design point × runs + run).
    pub fn coordinates(&self, index: u64) -> Vec<f64> {
        let runs = self.runs_per_design();
        let mut c = self.design_coordinates(index / runs);
        c.extend(self.parts.kind.coordinates(index % runs));
        c
    }

    /// The parameters of point `index` (not yet validated: an invalid point is a result).
    pub fn params(&self, index: u64) -> Params {
        self.point(index).1
    }

    /// The factors' values and the parameters of point `index`, the coordinates computed once.
    pub fn point(&self, index: u64) -> (Vec<f64>, Params) {
        let coords = self.coordinates(index);
        let params = self.params_or_invalid(&coords);
        (coords, params)
    }

    /// The parameters at factor values `coords`; where a value cannot be set (a whole-number
    /// parameter out of its range, from a list), a set that validation refuses (N = 0).
    pub fn params_or_invalid(&self, coords: &[f64]) -> Params {
        self.params_at(coords).unwrap_or(Params {
            n: 0,
            ..self.parts.base
        })
    }

    /// The parameters at factor values `coords` (the design's, then the kind's: a prefix is
    /// enough, the rest keep their base values), on or between grid points; None if a value
    /// cannot be set (a fractional N).
    pub fn params_at(&self, coords: &[f64]) -> Option<Params> {
        let mut p = self.parts.base;
        for (name, &x) in self.factors().iter().zip(coords) {
            // A categorical axis picks the setup (a motor), and a sample's number only names it.
            if *name == MOTOR_AXIS || *name == super::design::SAMPLE {
                continue;
            }
            // A value the parameter cannot take (out of range) is caught by validation and
            // makes the point invalid with its reason.
            p.set(name, x).ok()?;
        }
        if let Some(f) = self.parts.cg_fraction {
            p.d1 = f * p.d;
        }
        Some(p)
    }

    /// How the point at factor values `coords` runs besides its parameters (its motor, on a
    /// motor axis).
    pub fn setup_at(&self, coords: &[f64]) -> Setup {
        let motor = match self.axis(MOTOR_AXIS) {
            Some((k, _)) => coords
                .get(k)
                .and_then(|&i| self.parts.motors.get(i as usize))
                .or(self.parts.motor.as_ref()),
            None => self.parts.motor.as_ref(),
        };
        Setup {
            conventions: self.parts.conventions,
            guideway: self.parts.guideway,
            drive: motor.map_or(crate::model::Drive::Thrust, |c| {
                crate::model::Drive::Motor(c.clone())
            }),
            rail_profile: self.parts.rail_profile.clone(),
        }
    }

    /// How the first point runs (every point, without a motor axis).
    pub fn setup(&self) -> Setup {
        self.setup_at(&self.coordinates(0))
    }

    /// Evaluates point `index`: the one path from a plan's point to a results row.
    pub fn evaluate<E: Evaluator>(&self, index: u64, eval: &E) -> Row {
        let (coords, params) = self.point(index);
        let Evaluation {
            status,
            reason,
            measured,
        } = self.setup_at(&coords).evaluate(&params, eval);
        Row {
            index,
            coords,
            params,
            status,
            reason,
            measured,
        }
    }

    /// Evaluates the design at arbitrary factor values (between grid points, for refinement);
    /// None if a value cannot be set (a fractional N).
    pub fn evaluate_at<E: Evaluator>(
        &self,
        coords: &[f64],
        eval: &E,
    ) -> Option<(Params, Evaluation)> {
        let params = self.params_at(coords)?;
        Some((params, self.setup_at(coords).evaluate(&params, eval)))
    }

    /// The parameters that follow from others rather than from the spec's values (d1 with
    /// `cg_fraction`).
    pub fn derived(&self) -> &'static [&'static str] {
        if self.parts.cg_fraction.is_some() {
            &CG_FRACTION_SETS
        } else {
            &[]
        }
    }

    /// A hash of everything that determines the results (not timing, not how the charts are
    /// drawn, not the description): a resume or a merge refuses results written under another
    /// hash.
    pub fn fingerprint(&self) -> String {
        self.hashed(String::new())
    }

    /// The fingerprints a resume or a merge accepts: this one, and the one results written
    /// before the description left it carry (so they are not lost to a description edited
    /// since, nor to the change itself).
    pub fn fingerprints(&self) -> [String; 2] {
        [
            self.fingerprint(),
            self.hashed(self.parts.description.clone()),
        ]
    }

    /// The hash of the plan with `description` for its own and the chart settings left out.
    fn hashed(&self, description: String) -> String {
        let results = Plan {
            parts: Parts {
                chart: ChartSettings::default(),
                description,
                ..self.parts.clone()
            },
            points: self.points,
        };
        let mut text = serde_json::to_string(&results).expect("a plan serializes");
        text.push_str(env!("CARGO_PKG_VERSION"));
        hash(&text)
    }
}

/// A hash of `text`, as 16 hex digits: FNV-1a, 64 bit, stable across platforms and releases
/// (unlike std's hasher), for fingerprints recorded in results.
pub fn hash(text: &str) -> String {
    let mut h: u64 = 0xcbf29ce484222325;
    for b in text.bytes() {
        h ^= b as u64;
        h = h.wrapping_mul(0x100000001b3);
    }
    format!("{h:016x}")
}

/// Names that are safe as a single directory component under `results/`.
fn check_name(name: &str) -> Result<(), String> {
    let ok = !name.is_empty()
        && name.len() <= 100
        && name != "."
        && name != ".."
        && !name.starts_with('.')
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_.".contains(c));
    if ok {
        Ok(())
    } else {
        Err(format!(
            "`{name}` is not a valid sweep name: use 1-100 letters, digits, '-', '_' or '.', not starting with '.' \
             (it names the directory results/<name>/)"
        ))
    }
}
