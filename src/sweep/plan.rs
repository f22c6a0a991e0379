//! Stage two of reading a spec: every value checked and the design resolved. A [`Plan`] is a
//! validated, self-contained description of the study: its design (today a full grid), the base
//! parameters in force and the run setup, from which any point can be rebuilt by its index
//! alone. The store, the runner, shards, resume and merge see a plan only through
//! [`Plan::points`], [`Plan::factors`] and [`Plan::evaluate`], so a design of another kind (a
//! list of points, samples drawn as a pure function of (seed, index)) slots in beside the grid
//! without touching them.

use super::runner::Row;
use super::spec::{AxisSpec, GuidewayChoice, SpecFile};
use crate::evaluate::{Evaluation, Evaluator, Setup};
use crate::model::{Conventions, Kind, Params, param, param_list, param_names, suggest};
use serde::{Deserialize, Serialize};
use std::path::Path;
use thiserror::Error;

/// Default cap on the number of grid points (raise with `--max-points`).
pub const DEFAULT_MAX_POINTS: u64 = 10_000_000;

/// A spec that cannot be run, located in its file.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{file}: {path}: {message}")]
pub struct SpecError {
    /// The spec file.
    pub file: String,
    /// JSON path of the bad value, e.g. `$.axes.L.count`.
    pub path: String,
    /// What is wrong and what would be valid.
    pub message: String,
}

/// One swept parameter and its values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Axis {
    /// Parameter name.
    pub name: String,
    /// Grid values, computed by index (a categorical axis: 0, 1, 2, … into `labels`).
    pub values: Vec<f64>,
    /// A categorical axis's category names (the motors of a motor axis); empty for a numeric one.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub labels: Vec<String>,
}

impl Axis {
    /// Whether the axis names categories (motors) rather than values of a parameter.
    pub fn is_categorical(&self) -> bool {
        !self.labels.is_empty()
    }

    /// A value of the axis as a results field: its label on a categorical axis (a motor's
    /// name), else the number at round-trip precision.
    pub fn field(&self, v: f64) -> String {
        match self.labels.get(v as usize) {
            Some(l) if self.is_categorical() => l.clone(),
            _ => v.to_string(),
        }
    }

    /// Reads back a results field written by [`Axis::field`].
    pub fn parse_field(&self, text: &str) -> Option<f64> {
        match self.labels.iter().position(|l| l == text) {
            Some(i) => Some(i as f64),
            None => text.parse().ok(),
        }
    }
}

/// The categorical axis over motor files: `"axes": {"motor": {"values": ["a.eng", "b.eng"]}}`.
pub const MOTOR_AXIS: &str = "motor";

/// A design: a set of points, each a pure function of its index, over named factors.
pub trait Design {
    /// Number of points.
    fn len(&self) -> u64;
    /// Whether it has no points (a valid plan never has none).
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// The names of the factors each point gives a value to, in column order.
    fn factors(&self) -> impl Iterator<Item = &str>;
    /// The factors' values at point `index`.
    fn coordinates(&self, index: u64) -> Vec<f64>;
}

/// A full factorial grid over its axes, the first varying slowest.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(transparent)]
pub struct Grid {
    /// The axes, first varying slowest.
    pub axes: Vec<Axis>,
}

impl Grid {
    /// The axis indices of grid point `index` (first axis slowest).
    pub fn indices(&self, mut index: u64) -> Vec<usize> {
        let mut out = vec![0; self.axes.len()];
        for (k, a) in self.axes.iter().enumerate().rev() {
            let n = a.values.len() as u64;
            out[k] = (index % n) as usize;
            index /= n;
        }
        out
    }

    /// The axis called `name`, with its position.
    pub fn axis(&self, name: &str) -> Option<(usize, &Axis)> {
        self.axes.iter().enumerate().find(|(_, a)| a.name == name)
    }
}

impl Design for Grid {
    fn len(&self) -> u64 {
        self.axes.iter().map(|a| a.values.len() as u64).product()
    }

    fn factors(&self) -> impl Iterator<Item = &str> {
        self.axes.iter().map(|a| a.name.as_str())
    }

    fn coordinates(&self, index: u64) -> Vec<f64> {
        self.indices(index)
            .iter()
            .zip(&self.axes)
            .map(|(&i, a)| a.values[i])
            .collect()
    }
}

/// A validated sweep (it round-trips through sweep.json, which is how a merge rebuilds it).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Plan {
    /// Sweep name (safe as a directory name).
    pub name: String,
    /// Description from the spec.
    pub description: String,
    /// Every parameter value in force before the axes are applied.
    pub base: Params,
    /// The design: a grid over the swept parameters (written as `axes`).
    #[serde(rename = "axes")]
    pub grid: Grid,
    /// Paper or consistent.
    pub conventions: Conventions,
    /// Which guideway model(s).
    pub guideway: GuidewayChoice,
    /// d1 = cg_fraction · d when given.
    pub cg_fraction: Option<f64>,
    /// The motor's thrust curve when the spec names one (kept whole, so a results directory
    /// does not depend on the motor file staying where it was).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub motor: Option<std::sync::Arc<crate::model::ThrustCurve>>,
    /// The measured rail profile when the spec names one (kept whole, like the motor).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rail_profile: Option<std::sync::Arc<crate::model::MeasuredRail>>,
    /// A list study's points, when the spec names a points file (kept whole, like `motor`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub list: Option<std::sync::Arc<super::list::PointList>>,
    /// The motors of a motor axis, in its order (kept whole, like `motor`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub motors: Vec<std::sync::Arc<crate::model::ThrustCurve>>,
    /// Samples of uncertain parameters at every design point, when the spec asks for them.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sampling: Option<super::samples::Sampling>,
    /// The angles the spec wrote in degrees: stored in radians, shown in degrees.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub degrees: Vec<String>,
    /// Number of points (grid points × samples).
    pub points: u64,
}

impl Plan {
    /// Reads and validates a spec file.
    pub fn from_file(path: &Path, max_points: u64) -> Result<Plan, SpecError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| SpecError {
            file: file.clone(),
            path: "$".into(),
            message: format!("cannot read the spec: {e}"),
        })?;
        Plan::from_str(&text, &file, max_points)
    }

    /// Parses and validates spec text; `file` names it in errors.
    pub fn from_str(text: &str, file: &str, max_points: u64) -> Result<Plan, SpecError> {
        let err = |path: String, message: String| SpecError {
            file: file.to_string(),
            path,
            message,
        };
        let de = &mut serde_json::Deserializer::from_str(text);
        let spec: SpecFile = serde_path_to_error::deserialize(de).map_err(|e| {
            let path = json_path(&e.path().to_string());
            let inner = e.into_inner();
            let message = if inner.is_syntax() || inner.is_eof() {
                format!(
                    "malformed JSON at line {}, column {}: {inner}",
                    inner.line(),
                    inner.column()
                )
            } else {
                hint_fields(&inner.to_string())
            };
            err(path, message)
        })?;
        Plan::from_spec(spec, file, max_points)
    }

    /// Validates a parsed spec.
    pub fn from_spec(spec: SpecFile, file: &str, max_points: u64) -> Result<Plan, SpecError> {
        let err = |path: String, message: String| SpecError {
            file: file.to_string(),
            path,
            message,
        };
        check_name(&spec.name).map_err(|m| err("$.name".into(), m))?;
        let mut base = Params::default();
        for (name, quantity) in &spec.base.0 {
            let value = match quantity {
                super::spec::Quantity::Number(v) => *v,
                // Only angles take a unit ("30 deg"); any other string is not a value.
                super::spec::Quantity::Text(t) => match param(name) {
                    Some(def) if def.takes_text() => def
                        .parse_value(t)
                        .map_err(|m| err(format!("$.base.{name}"), m))?,
                    Some(_) => {
                        return Err(err(
                            format!("$.base.{name}"),
                            format!(
                                "invalid type: string {t:?}, expected a number (only angles take a unit, e.g. \"30 deg\")"
                            ),
                        ));
                    }
                    None => f64::NAN,
                },
            };
            base.set(name, value)
                .map_err(|e| err(format!("$.base.{name}"), e.to_string()))?;
            // A base value out of its parameter's range makes every point invalid: refuse it now.
            if let Some(def) = param(name)
                && !def.admits(value)
            {
                return Err(err(
                    format!("$.base.{name}"),
                    format!(
                        "{name} = {value}: expected {}; every point would be invalid",
                        def.range_text()
                    ),
                ));
            }
        }
        let mut axes = Vec::new();
        let mut motors = Vec::new();
        let mut degrees: Vec<String> = spec
            .base
            .0
            .iter()
            .filter(|(_, q)| matches!(q, super::spec::Quantity::Text(t) if in_degrees(t)))
            .map(|(n, _)| n.clone())
            .collect();
        for (name, a) in &spec.axes.0 {
            let here = format!("$.axes.{name}");
            if name == MOTOR_AXIS {
                let (axis, curves) =
                    motor_axis(&spec, a, file).map_err(|(f, m)| err(format!("{here}{f}"), m))?;
                axes.push(axis);
                motors = curves;
                continue;
            }
            let Some(def) = param(name) else {
                return Err(err(here, unknown_parameter(name)));
            };
            if spec.base.0.iter().any(|(b, _)| b == name) {
                return Err(err(
                    here,
                    format!("`{name}` is both in `base` and in `axes`; remove it from one"),
                ));
            }
            if spec.cg_fraction.is_some() && CG_FRACTION_SETS.contains(&name.as_str()) {
                return Err(err(
                    here,
                    "`d1` cannot be swept when `cg_fraction` sets it; drop one".into(),
                ));
            }
            // The most values this axis may have before the grid passes the cap: refused before
            // anything is allocated.
            let so_far: u64 = axes.iter().map(|a: &Axis| a.values.len() as u64).product();
            let limit = (max_points / so_far.max(1)).min(MAX_AXIS_VALUES);
            let (values, deg) = axis_values(a, def, limit, max_points)
                .map_err(|(field, m)| err(format!("{here}{field}"), m))?;
            if deg {
                degrees.push(name.clone());
            }
            axes.push(Axis {
                name: name.clone(),
                values,
                labels: Vec::new(),
            });
        }
        if let Some(f) = spec.cg_fraction {
            if !(f.is_finite() && (0.0..=1.0).contains(&f)) {
                return Err(err(
                    "$.cg_fraction".into(),
                    format!("{f}: expected 0 <= cg_fraction <= 1 (d1 = cg_fraction * d)"),
                ));
            }
            if spec
                .base
                .0
                .iter()
                .any(|(b, _)| CG_FRACTION_SETS.contains(&b.as_str()))
            {
                return Err(err(
                    "$.base.d1".into(),
                    "`d1` is set by `cg_fraction`; give one of them".into(),
                ));
            }
        }
        let points = axes
            .iter()
            .try_fold(1u64, |acc, a| acc.checked_mul(a.values.len() as u64));
        match points {
            Some(p) if p <= max_points => {}
            _ => {
                let total: f64 = axes.iter().map(|a| a.values.len() as f64).product();
                return Err(err(
                    "$.axes".into(),
                    format!(
                        "the grid has {total:.3e} points, larger than the limit of {max_points} points; use fewer values or raise the limit with --max-points"
                    ),
                ));
            }
        }
        let motor = match &spec.motor {
            None => None,
            Some(m) => {
                if !motors.is_empty() {
                    return Err(err(
                        "$.motor".into(),
                        "the spec has both \"motor\" and a motor axis; give the motors on the axis only".into(),
                    ));
                }
                refuse_ramp(&spec, &format!("\"motor\": {m:?}")).map_err(|(at, m)| err(at, m))?;
                let path = crate::motor::beside(Path::new(file), m);
                let curve =
                    crate::motor::load(&path).map_err(|e| err("$.motor".into(), e.to_string()))?;
                Some(std::sync::Arc::new(curve))
            }
        };
        let rail_profile = match &spec.rail_profile {
            None => None,
            Some(f) => {
                let path = crate::input::relative_to(Path::new(file), f);
                let profile = crate::profile::load(&path)
                    .map_err(|e| err("$.rail_profile".into(), e.to_string()))?;
                Some(std::sync::Arc::new(profile))
            }
        };
        let list = match &spec.points {
            None => None,
            Some(f) => {
                if let Some((name, _)) = spec.axes.0.first() {
                    return Err(err(
                        format!("$.axes.{name}"),
                        "a list study runs the points of its file; give \"points\" or \"axes\", not both".into(),
                    ));
                }
                let path = crate::input::relative_to(Path::new(file), f);
                let text = std::fs::read_to_string(&path).map_err(|e| {
                    err(
                        "$.points".into(),
                        format!("{}: cannot read: {e}", path.display()),
                    )
                })?;
                let list = super::list::parse(&text, f).map_err(|(line, m)| {
                    let at = line.map_or(String::new(), |l| format!(":{l}"));
                    err("$.points".into(), format!("{}{at}: {m}", path.display()))
                })?;
                for name in &list.names {
                    let clash = spec.base.0.iter().any(|(b, _)| b == name)
                        || spec.uncertain.0.iter().any(|(u, _)| u == name)
                        || (spec.cg_fraction.is_some()
                            && CG_FRACTION_SETS.contains(&name.as_str()))
                        || ((spec.motor.is_some())
                            && crate::motor::RAMP_ONLY.contains(&name.as_str()));
                    if clash {
                        return Err(err(
                            "$.points".into(),
                            format!(
                                "{}: column `{name}` is also set by `base`, `uncertain`, \
                                 `cg_fraction` or the motor; give it in one place",
                                path.display()
                            ),
                        ));
                    }
                }
                Some(std::sync::Arc::new(list))
            }
        };
        let sampling = sampling(&spec, &axes, &err)?;
        let points = match &list {
            Some(l) => Some(l.rows.len() as u64),
            None => points,
        };
        let points = points.unwrap_or(1);
        let points = match &sampling {
            None => points,
            Some(s) => match points.checked_mul(s.count) {
                Some(p) if p <= max_points => p,
                _ => {
                    return Err(err(
                        "$.samples.count".into(),
                        format!(
                            "{points} design points × {} samples is more than the limit of \
                             {max_points} points; use fewer or raise the limit with --max-points",
                            s.count
                        ),
                    ));
                }
            },
        };
        Ok(Plan {
            name: spec.name,
            description: spec.description,
            base,
            grid: Grid { axes },
            conventions: spec.conventions,
            guideway: spec.guideway,
            cg_fraction: spec.cg_fraction,
            motor,
            list,
            motors,
            rail_profile,
            sampling,
            degrees,
            points,
        })
    }

    /// The names of the factors each point sets, in column order: the grid's axes, then for a
    /// sampling study `sample` and the uncertain parameters.
    pub fn factors(&self) -> impl Iterator<Item = &str> {
        let sampled = self.sampling.iter().flat_map(|s| {
            std::iter::once(SAMPLE).chain(s.uncertain.iter().map(|(n, _)| n.as_str()))
        });
        self.design_factors().chain(sampled)
    }

    /// The design's factors: the grid's axes, or a list study's columns.
    pub fn design_factors(&self) -> impl Iterator<Item = &str> {
        let list = self.list.iter().flat_map(|l| l.factors());
        self.grid.factors().chain(list)
    }

    /// Number of design points (grid points, or a list's rows).
    pub fn designs(&self) -> u64 {
        self.list.as_ref().map_or(self.grid.len(), |l| l.len())
    }

    /// The design factors' values at design point `design`.
    pub fn design_coordinates(&self, design: u64) -> Vec<f64> {
        match &self.list {
            Some(l) => l.coordinates(design),
            None => self.grid.coordinates(design),
        }
    }

    /// The design factors' values at design point `design` as results fields (a motor by name).
    pub fn design_fields(&self, design: u64) -> Vec<String> {
        let c = self.design_coordinates(design);
        match &self.list {
            Some(_) => c.iter().map(|v| v.to_string()).collect(),
            None => self
                .grid
                .axes
                .iter()
                .zip(&c)
                .map(|(a, &v)| a.field(v))
                .collect(),
        }
    }

    /// The factors' values at point `index` (point = design point × samples + sample).
    pub fn coordinates(&self, index: u64) -> Vec<f64> {
        match &self.sampling {
            None => self.design_coordinates(index),
            Some(s) => {
                let (design, sample) = (index / s.count, index % s.count);
                let mut c = self.design_coordinates(design);
                c.push(sample as f64);
                c.extend(s.values(sample));
                c
            }
        }
    }

    /// Samples per design point (1 without sampling).
    pub fn samples_per_design(&self) -> u64 {
        self.sampling.as_ref().map_or(1, |s| s.count)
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
        self.params_at(coords)
            .unwrap_or(Params { n: 0, ..self.base })
    }

    /// How the point at factor values `coords` runs besides its parameters (its motor, on a
    /// motor axis).
    pub fn setup_at(&self, coords: &[f64]) -> Setup {
        let motor = match self.grid.axis(MOTOR_AXIS) {
            Some((k, _)) => coords
                .get(k)
                .and_then(|&i| self.motors.get(i as usize))
                .or(self.motor.as_ref()),
            None => self.motor.as_ref(),
        };
        Setup {
            conventions: self.conventions,
            guideway: self.guideway,
            drive: motor.map_or(crate::model::Drive::Thrust, |c| {
                crate::model::Drive::Motor(c.clone())
            }),
            rail_profile: self.rail_profile.clone(),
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
        if self.cg_fraction.is_some() {
            &CG_FRACTION_SETS
        } else {
            &[]
        }
    }

    /// The parameters at arbitrary swept values (axis order), on or between grid points; None
    /// if a value cannot be set (a fractional N).
    pub fn params_at(&self, coords: &[f64]) -> Option<Params> {
        let mut p = self.base;
        for (a, &x) in self.grid.axes.iter().zip(coords) {
            // A categorical axis picks the setup (a motor), not a parameter.
            if !a.is_categorical() {
                p.set(&a.name, x).ok()?;
            }
        }
        if let Some(l) = &self.list {
            for (name, &x) in l.names.iter().zip(coords) {
                p.set(name, x).ok()?;
            }
        }
        if let Some(s) = &self.sampling {
            let design = self.design_factors().count();
            let values = coords.get(design + 1..).unwrap_or(&[]);
            for ((name, _), &x) in s.uncertain.iter().zip(values) {
                // A value the parameter cannot take (out of range) is caught by validation
                // and makes the sample invalid with its reason.
                p.set(name, x).ok()?;
            }
        }
        if let Some(f) = self.cg_fraction {
            p.d1 = f * p.d;
        }
        Some(p)
    }

    /// A hash of everything that determines the results (not timing): a resume or a merge
    /// refuses results written under another hash.
    pub fn fingerprint(&self) -> String {
        let mut text = serde_json::to_string(self).expect("a plan serializes");
        text.push_str(env!("CARGO_PKG_VERSION"));
        // FNV-1a, 64 bit: stable across platforms and releases, unlike std's hasher.
        let mut h: u64 = 0xcbf29ce484222325;
        for b in text.bytes() {
            h ^= b as u64;
            h = h.wrapping_mul(0x100000001b3);
        }
        format!("{h:016x}")
    }
}

/// What is said of a name no parameter has, with the closest one when it looks like a typo.
fn unknown_parameter(name: &str) -> String {
    let hint = suggest(name, &param_names().collect::<Vec<_>>())
        .map(|s| format!(", did you mean `{s}`?"))
        .unwrap_or_default();
    format!("unknown parameter `{name}`{hint}; valid: {}", param_list())
}

/// The factor naming a point's sample in a sampling study.
pub const SAMPLE: &str = "sample";

/// Stage two of `uncertain` and `samples`.
fn sampling(
    spec: &SpecFile,
    axes: &[Axis],
    err: &impl Fn(String, String) -> SpecError,
) -> Result<Option<super::samples::Sampling>, SpecError> {
    use super::samples::{
        Distribution, MAX_SAMPLES, MAX_SOBOL_BASE, MAX_SOBOL_PARAMETERS, Method, Sampling,
    };
    let Some(samples) = &spec.samples else {
        return match spec.uncertain.0.first() {
            Some((name, _)) => Err(err(
                format!("$.uncertain.{name}"),
                "uncertain parameters need \"samples\": {\"method\": \"monte-carlo\", \"count\": N, \"seed\": S}".into(),
            )),
            None => Ok(None),
        };
    };
    let method = match samples.method.as_str() {
        "monte-carlo" => Method::MonteCarlo,
        "latin-hypercube" => Method::LatinHypercube,
        "sobol" => Method::Sobol,
        other => {
            return Err(err(
                "$.samples.method".into(),
                format!("unknown method `{other}`; valid: monte-carlo, latin-hypercube, sobol"),
            ));
        }
    };
    if method == Method::Sobol {
        let n = samples.count;
        if !(n.is_power_of_two() && (2..=MAX_SOBOL_BASE).contains(&n)) {
            let lo = if n < 2 {
                2
            } else {
                (n.next_power_of_two() / 2).max(2)
            };
            let hi = n.max(2).next_power_of_two().min(MAX_SOBOL_BASE);
            let nearest = if lo == hi || n > MAX_SOBOL_BASE {
                format!("{}", lo.min(MAX_SOBOL_BASE))
            } else {
                format!("{lo} or {hi}")
            };
            return Err(err(
                "$.samples.count".into(),
                format!(
                    "{n}: a Sobol study's base sample count must be a power of two from 2 to \
                     {MAX_SOBOL_BASE} (the scrambled sequence's balance needs it); nearest: {nearest}"
                ),
            ));
        }
        if spec.uncertain.0.len() > MAX_SOBOL_PARAMETERS {
            return Err(err(
                "$.uncertain".into(),
                format!("a Sobol study takes at most {MAX_SOBOL_PARAMETERS} uncertain parameters"),
            ));
        }
    } else if samples.second_order.is_some() {
        return Err(err(
            "$.samples.second_order".into(),
            "second-order indices belong to a Sobol study (\"method\": \"sobol\")".into(),
        ));
    }
    if !(1..=MAX_SAMPLES).contains(&samples.count) {
        return Err(err(
            "$.samples.count".into(),
            format!("{}: expected 1 to {MAX_SAMPLES} samples", samples.count),
        ));
    }
    if spec.uncertain.0.is_empty() {
        return Err(err(
            "$.uncertain".into(),
            "a sampling study needs at least one uncertain parameter".into(),
        ));
    }
    let mut uncertain = Vec::new();
    for (name, value) in &spec.uncertain.0 {
        let here = format!("$.uncertain.{name}");
        let Some(def) = param(name) else {
            return Err(err(here, unknown_parameter(name)));
        };
        if axes.iter().any(|a| a.name == *name) || spec.base.0.iter().any(|(b, _)| b == name) {
            return Err(err(
                here,
                format!("`{name}` is uncertain and also in `base` or `axes`; give it in one place"),
            ));
        }
        if spec.cg_fraction.is_some() && CG_FRACTION_SETS.contains(&name.as_str()) {
            return Err(err(here, "`d1` is set by `cg_fraction`; drop one".into()));
        }
        let motor_axis = axes.iter().any(|a| a.name == MOTOR_AXIS);
        if (spec.motor.is_some() || motor_axis) && crate::motor::RAMP_ONLY.contains(&name.as_str())
        {
            return Err(err(here, format!("{name} does not apply with a motor")));
        }
        let dist = match value {
            serde_json::Value::String(s) if s == "per-sample" => {
                if def.kind != Kind::Integer {
                    return Err(err(
                        here,
                        format!(
                            "\"per-sample\" draws integer seeds; `{name}` is not an integer parameter"
                        ),
                    ));
                }
                Distribution::PerSample
            }
            serde_json::Value::Object(map) if map.len() == 1 => {
                let (kind, fields) = map.iter().next().expect("one entry");
                let wanted: &[&str] = match kind.as_str() {
                    "normal" => &["mean", "sd"],
                    "truncated-normal" => &["mean", "sd", "low", "high"],
                    "uniform" => &["low", "high"],
                    "triangular" => &["low", "mode", "high"],
                    "lognormal" => &["median", "sigma"],
                    other => {
                        return Err(err(
                            here,
                            format!(
                                "unknown distribution `{other}`; valid: normal, truncated-normal, uniform, triangular, lognormal, or \"per-sample\""
                            ),
                        ));
                    }
                };
                let serde_json::Value::Object(fields) = fields else {
                    return Err(err(
                        format!("{here}.{kind}"),
                        format!("expected an object with {}", wanted.join(", ")),
                    ));
                };
                if let Some(extra) = fields.keys().find(|k| !wanted.contains(&k.as_str())) {
                    return Err(err(
                        format!("{here}.{kind}.{extra}"),
                        format!("unknown field; {kind} takes {}", wanted.join(", ")),
                    ));
                }
                let mut v = Vec::new();
                for f in wanted {
                    let at = format!("{here}.{kind}.{f}");
                    let x = match fields.get(*f) {
                        Some(serde_json::Value::Number(n)) => n.as_f64().unwrap_or(f64::NAN),
                        // An angle's spread may carry its unit ("0.1 deg"); sigma is unitless.
                        Some(serde_json::Value::String(t))
                            if def.unit == "rad" && *f != "sigma" =>
                        {
                            def.parse_value(t).map_err(|m| err(at.clone(), m))?
                        }
                        Some(other) => {
                            return Err(err(at, format!("expected a number, got {other}")));
                        }
                        None => {
                            return Err(err(
                                at,
                                format!("missing; {kind} takes {}", wanted.join(", ")),
                            ));
                        }
                    };
                    v.push(x);
                }
                let d = match kind.as_str() {
                    "normal" => Distribution::Normal {
                        mean: v[0],
                        sd: v[1],
                    },
                    "truncated-normal" => Distribution::TruncatedNormal {
                        mean: v[0],
                        sd: v[1],
                        low: v[2],
                        high: v[3],
                    },
                    "uniform" => Distribution::Uniform {
                        low: v[0],
                        high: v[1],
                    },
                    "triangular" => Distribution::Triangular {
                        low: v[0],
                        mode: v[1],
                        high: v[2],
                    },
                    _ => Distribution::Lognormal {
                        median: v[0],
                        sigma: v[1],
                    },
                };
                d.check().map_err(|m| err(format!("{here}.{kind}"), m))?;
                d
            }
            _ => {
                return Err(err(here, "expected {\"normal\": {\"mean\": .., \"sd\": ..}} (or truncated-normal, uniform, triangular, lognormal) or \"per-sample\"".into()));
            }
        };
        uncertain.push((name.clone(), dist));
    }
    if method == Method::Sobol {
        return Ok(Some(Sampling::sobol(
            samples.count,
            samples.seed,
            uncertain,
            samples.second_order.unwrap_or(false),
        )));
    }
    Ok(Some(Sampling::new(
        method,
        samples.count,
        samples.seed,
        uncertain,
    )))
}

/// The paper's ramp does not apply with a motor (`with`, as the spec gave it): refuses what
/// would be ignored, located.
fn refuse_ramp(spec: &SpecFile, with: &str) -> Result<(), (String, String)> {
    let ramp = crate::motor::RAMP_ONLY;
    let parts = [
        ("base", spec.base.0.iter().map(|e| &e.0).collect::<Vec<_>>()),
        ("axes", spec.axes.0.iter().map(|e| &e.0).collect()),
    ];
    for (part, names) in parts {
        if let Some(n) = names.iter().find(|n| ramp.contains(&n.as_str())) {
            return Err((
                format!("$.{part}.{n}"),
                format!(
                    "{n} describes the paper's thrust ramp and does not apply with {with}; drop it \
                     (thrust_scale scales a motor's curve)"
                ),
            ));
        }
    }
    Ok(())
}

/// The thrust curves of a motor axis, in its order.
type Motors = Vec<std::sync::Arc<crate::model::ThrustCurve>>;

/// A motor axis: its values are motor files (`FILE` or `FILE#NAME`, relative to the spec),
/// read here; the axis holds their indices and their names as labels.
fn motor_axis(
    spec: &SpecFile,
    a: &AxisSpec,
    file: &str,
) -> Result<(Axis, Motors), (String, String)> {
    use super::spec::Quantity;
    let files = match a {
        AxisSpec {
            values: Some(v),
            from: None,
            to: None,
            count: None,
            step: None,
        } if !v.is_empty() => v,
        _ => {
            return Err((
                String::new(),
                "a motor axis takes {\"values\": [\"a.eng\", \"b.eng\", ...]}: motor files, relative to the spec".into(),
            ));
        }
    };
    refuse_ramp(spec, "a motor axis")?;
    let mut curves = Vec::new();
    let mut labels: Vec<String> = Vec::new();
    for (i, q) in files.iter().enumerate() {
        let at = format!(".values[{i}]");
        let Quantity::Text(m) = q else {
            return Err((
                at,
                "expected a motor file (a string such as \"motors/a.eng\")".into(),
            ));
        };
        if files[..i].contains(q) {
            return Err((
                at,
                format!("{m:?} is listed twice; each motor may appear once"),
            ));
        }
        let curve = crate::motor::load(&crate::motor::beside(Path::new(file), m))
            .map_err(|e| (at, e.to_string()))?;
        // Two files may hold motors of one name: the later is labelled by its file too.
        let label = if labels.iter().any(|l| l == curve.name()) {
            format!("{} ({m})", curve.name())
        } else {
            curve.name().to_string()
        };
        labels.push(label);
        curves.push(std::sync::Arc::new(curve));
    }
    let axis = Axis {
        name: MOTOR_AXIS.to_string(),
        values: (0..curves.len()).map(|i| i as f64).collect(),
        labels,
    };
    Ok((axis, curves))
}

/// Whether a value as written is in degrees ("30 deg", "30°").
fn in_degrees(text: &str) -> bool {
    let t = text.trim();
    t.ends_with("deg") || t.ends_with('°')
}

/// A value of an axis as written: the number in its written unit and whether that is degrees.
fn written(q: &super::spec::Quantity, def: &crate::model::ParamDef) -> Result<(f64, bool), String> {
    match q {
        super::spec::Quantity::Number(v) => Ok((*v, false)),
        super::spec::Quantity::Text(t) if !def.takes_text() => Err(format!(
            "invalid type: string {t:?}, expected a number (only angles take a unit, e.g. \"30 deg\")"
        )),
        super::spec::Quantity::Text(t) => {
            let rad = def.parse_value(t)?;
            let number = t
                .trim()
                .trim_end_matches("deg")
                .trim_end_matches('°')
                .trim();
            Ok(match number.parse::<f64>() {
                Ok(deg) if in_degrees(t) => (deg, true),
                _ => (rad, false),
            })
        }
    }
}

/// What `cg_fraction` sets: d1 = cg_fraction · d.
const CG_FRACTION_SETS: [&str; 1] = ["d1"];

/// Most values one axis may have.
const MAX_AXIS_VALUES: u64 = 10_000_000;

/// An axis's fields as numbers in the unit they were written in.
struct Numbers {
    values: Option<Vec<f64>>,
    from: Option<f64>,
    to: Option<f64>,
    count: Option<u64>,
    step: Option<f64>,
}

/// The values of an axis, in the parameter's stored unit, and whether they were written in
/// degrees (then the grid is laid out in degrees, so that "from 10 deg in steps of 5 deg" is
/// 10, 15, 20 degrees exactly, and each value converted).
fn axis_values(
    a: &AxisSpec,
    def: &crate::model::ParamDef,
    limit: u64,
    max_points: u64,
) -> Result<(Vec<f64>, bool), (String, String)> {
    let mut units = Vec::new();
    let mut one = |field: String, q: &Option<super::spec::Quantity>| {
        q.as_ref()
            .map(|q| {
                let (v, deg) = written(q, def).map_err(|m| (format!(".{field}"), m))?;
                units.push((field, deg));
                Ok::<f64, (String, String)>(v)
            })
            .transpose()
    };
    let values = match &a.values {
        None => None,
        Some(v) => Some(
            v.iter()
                .enumerate()
                .map(|(i, q)| {
                    one(format!("values[{i}]"), &Some(q.clone())).map(|x| x.unwrap_or(f64::NAN))
                })
                .collect::<Result<Vec<f64>, _>>()?,
        ),
    };
    let n = Numbers {
        values,
        from: one("from".into(), &a.from)?,
        to: one("to".into(), &a.to)?,
        count: a.count,
        step: one("step".into(), &a.step)?,
    };
    let deg = units.first().is_some_and(|u| u.1);
    if let Some((field, _)) = units.iter().find(|u| u.1 != deg) {
        return Err((
            format!(".{field}"),
            format!(
                "mixes units: write every value of the `{}` axis in degrees (\"10 deg\") or every one in radians",
                def.name
            ),
        ));
    }
    let values = grid_values(&n, def, limit, max_points)?;
    let values = if deg {
        values.iter().map(|v| v.to_radians()).collect()
    } else {
        values
    };
    check_values(&values, def)?;
    Ok((values, deg))
}

fn grid_values(
    a: &Numbers,
    def: &crate::model::ParamDef,
    limit: u64,
    max_points: u64,
) -> Result<Vec<f64>, (String, String)> {
    let too_many = |field: &str, n: f64| {
        (
            format!(".{field}"),
            format!(
                "{n:.3e} values make the grid larger than the limit of {max_points} points \
                 (at most {limit} here); use fewer values or raise the limit with --max-points"
            ),
        )
    };
    let finite = |field: &str, v: f64| {
        if v.is_finite() {
            Ok(v)
        } else {
            Err((format!(".{field}"), format!("{v} is not a finite number")))
        }
    };
    let values = match (a, &a.values) {
        (
            Numbers {
                from: None,
                to: None,
                count: None,
                step: None,
                ..
            },
            Some(values),
        ) => {
            if values.len() as u64 > limit {
                return Err(too_many("values", values.len() as f64));
            }
            if values.is_empty() {
                return Err((".values".into(), "empty: give at least one value".into()));
            }
            for (i, v) in values.iter().enumerate() {
                finite(&format!("values[{i}]"), *v)?;
            }
            values.clone()
        }
        (
            Numbers {
                from: Some(from),
                to: Some(to),
                count: Some(count),
                step: None,
                ..
            },
            None,
        ) => {
            let (from, to) = (finite("from", *from)?, finite("to", *to)?);
            if *count < 1 {
                return Err((".count".into(), format!("{count}: expected a count >= 1")));
            }
            if *count > limit {
                return Err(too_many("count", *count as f64));
            }
            if *count == 1 {
                if from != to {
                    return Err((
                        ".count".into(),
                        "count 1 needs from = to; use count >= 2 for a range".into(),
                    ));
                }
                vec![from]
            } else {
                let step = (to - from) / (*count - 1) as f64;
                (0..*count)
                    .map(|i| {
                        if i == *count - 1 {
                            to
                        } else {
                            snap(from + i as f64 * step)
                        }
                    })
                    .collect()
            }
        }
        (
            Numbers {
                from: Some(from),
                to: Some(to),
                count: None,
                step: Some(step),
                ..
            },
            None,
        ) => {
            let (from, to, step) = (
                finite("from", *from)?,
                finite("to", *to)?,
                finite("step", *step)?,
            );
            if step <= 0.0 {
                return Err((".step".into(), format!("{step}: expected a step > 0")));
            }
            if to < from {
                return Err((
                    ".to".into(),
                    format!("{to} is below from = {from}: a step range goes upwards"),
                ));
            }
            let spans = (to - from) / step;
            if spans.is_nan() || spans + 1.0 > limit as f64 {
                return Err(too_many("step", spans + 1.0));
            }
            let n = spans.round();
            if (spans - n).abs() > 1e-9 * spans.max(1.0) {
                return Err((
                    ".step".into(),
                    format!(
                        "from {from} in steps of {step} does not reach to = {to} (it passes {} and {}); \
                         adjust `to` or `step`, or use `count`",
                        from + n.floor() * step,
                        from + (n.floor() + 1.0) * step
                    ),
                ));
            }
            let n = n as u64;
            (0..=n)
                .map(|i| {
                    if i == n {
                        to
                    } else {
                        snap(from + i as f64 * step)
                    }
                })
                .collect()
        }
        _ => {
            return Err((
                String::new(),
                format!(
                    "axis `{}` needs exactly one of {{\"values\": [...]}}, {{\"from\", \"to\", \"count\"}} \
                     or {{\"from\", \"to\", \"step\"}}",
                    def.name
                ),
            ));
        }
    };
    if let Some(bad) = values.iter().find(|v| !v.is_finite()) {
        return Err((
            String::new(),
            format!("the range produces {bad}: keep from, to and step within ±1e300"),
        ));
    }
    Ok(values)
}

/// Checks an axis's final values: whole numbers where the parameter takes them, none repeated.
fn check_values(values: &[f64], def: &crate::model::ParamDef) -> Result<(), (String, String)> {
    if def.kind == Kind::Integer && values.iter().any(|v| !def.admits(*v)) {
        return Err((
            String::new(),
            format!("{} takes {}", def.name, def.range_text()),
        ));
    }
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    if sorted.windows(2).any(|w| w[0] == w[1]) {
        return Err((
            ".values".into(),
            "repeated value: each grid value may appear once".into(),
        ));
    }
    Ok(())
}

/// A grid value rounded to 12 significant digits, so that 2.6 + 2 × 0.1 is written 2.8, not
/// 2.8000000000000003 (far below any grid spacing; repeated values are refused after this).
fn snap(x: f64) -> f64 {
    format!("{x:.11e}").parse().unwrap_or(x)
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

/// serde_path_to_error paths (`axes.L.count`) as JSON paths (`$.axes.L.count`).
fn json_path(p: &str) -> String {
    if p == "." || p.is_empty() {
        "$".into()
    } else {
        format!("$.{p}")
    }
}

/// serde's "unknown field" messages, with the nearest valid name.
fn hint_fields(msg: &str) -> String {
    if let Some(rest) = msg.strip_prefix("unknown field `")
        && let Some((name, tail)) = rest.split_once('`')
    {
        let expected: Vec<&str> = tail.split('`').skip(1).step_by(2).collect();
        if let Some(s) = suggest(name, &expected) {
            return format!("{msg}; did you mean `{s}`?");
        }
    }
    msg.to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn first_axis_varies_slowest() {
        let p = Plan::from_str(
            r#"{"name": "g", "axes": {"L": {"values": [6, 7]}, "d": {"values": [3, 3.5, 4]}}}"#,
            "g",
            100,
        )
        .unwrap();
        assert_eq!(p.points, 6);
        assert_eq!(p.coordinates(0), vec![6.0, 3.0]);
        assert_eq!(p.coordinates(2), vec![6.0, 4.0]);
        assert_eq!(p.coordinates(3), vec![7.0, 3.0]);
        assert_eq!(p.params(4).l, 7.0);
        assert_eq!(p.params(4).d, 3.5);
        assert_eq!(p.params(4).d1, 2.5, "d1 stays fixed without cg_fraction");
    }

    #[test]
    fn count_ranges_end_exactly_on_to() {
        let p = Plan::from_str(
            r#"{"name": "g", "axes": {"L": {"from": 6, "to": 12, "count": 41}}}"#,
            "g",
            100,
        )
        .unwrap();
        let v = &p.grid.axes[0].values;
        assert_eq!((v[0], v[40], v.len()), (6.0, 12.0, 41));
        assert_eq!(v[20], 9.0);
        let p = Plan::from_str(
            r#"{"name": "g", "axes": {"d": {"from": 2.6, "to": 5.6, "step": 0.1}}}"#,
            "g",
            100,
        )
        .unwrap();
        assert_eq!(
            p.grid.axes[0].values[2], 2.8,
            "not 2.6 + 2 * 0.1 = 2.8000000000000003"
        );
        assert_eq!(p.grid.axes[0].values.len(), 31);
    }

    #[test]
    fn fingerprint_follows_the_resolved_spec() {
        let a = Plan::from_str(r#"{"name": "g", "base": {"L": 8}}"#, "g", 10).unwrap();
        let b = Plan::from_str(r#"{"name": "g"}"#, "g", 10).unwrap();
        let c = Plan::from_str(r#"{"name": "g", "base": {"L": 9}}"#, "g", 10).unwrap();
        assert_eq!(a.fingerprint(), b.fingerprint(), "L = 8 is Table 1's value");
        assert_ne!(a.fingerprint(), c.fingerprint());
    }
}
