//! `$.axes`: the grid's axes, each exactly one of `values`, `from`/`to`/`count` or
//! `from`/`to`/`step`, in the parameter's unit or — for an angle — in degrees or radians (laid
//! out in the unit written, so "from 10 deg in steps of 5 deg" is 10, 15, 20 degrees exactly);
//! and the motor axis, whose values are motor files.

use super::{AxisSpec, Refusal, SpecFile, Written};
use crate::model::{ParamDef, ParamRef, ThrustCurve};
use crate::study::design::grid::check_values;
use crate::study::design::{Axis, MOTOR_AXIS};
use crate::study::plan::CG_FRACTION_SETS;
use std::path::Path;
use std::sync::Arc;

/// Most values one axis may have.
const MAX_AXIS_VALUES: u64 = 10_000_000;

/// The axes of a spec, the motors of its motor axis and the angles written in degrees.
pub struct Axes {
    /// In written order, the first varying slowest.
    pub axes: Vec<Axis>,
    /// The motor axis's motors, in its order (empty without one).
    pub motors: Vec<Arc<ThrustCurve>>,
    /// The axes laid out in degrees.
    pub degrees: Vec<ParamRef>,
}

/// Stage two of `$.axes`; `file` is the spec (motor files are beside it), `max_points` caps
/// the grid before anything is allocated.
pub fn axes(spec: &SpecFile, file: &Path, max_points: u64) -> Result<Axes, Refusal> {
    let mut out = Axes {
        axes: Vec::new(),
        motors: Vec::new(),
        degrees: Vec::new(),
    };
    for (name, a) in &spec.axes.0 {
        let here = format!("axes.{name}");
        if name == MOTOR_AXIS {
            if spec.motor.is_some() {
                return Err(Refusal::at(
                    "motor",
                    "the spec has both \"motor\" and a motor axis; give the motors on the axis only",
                ));
            }
            super::inputs::refuse_ramp(spec, "a motor axis")?;
            let (axis, curves) = motor_axis(a, file).map_err(|r| r.below(&here))?;
            out.axes.push(axis);
            out.motors = curves;
            continue;
        }
        let p = ParamRef::new(name).map_err(|m| Refusal::at(&here, m))?;
        if spec.base.has(name) {
            return Err(Refusal::at(
                here,
                format!("`{name}` is both in `base` and in `axes`; remove it from one"),
            ));
        }
        if spec.cg_fraction.is_some() && CG_FRACTION_SETS.contains(&name.as_str()) {
            return Err(Refusal::at(
                here,
                "`d1` cannot be swept when `cg_fraction` sets it; drop one",
            ));
        }
        // The most values this axis may have before the grid passes the cap: refused before
        // anything is allocated.
        let so_far: u64 = out.axes.iter().map(|a| a.values.len() as u64).product();
        let limit = (max_points / so_far.max(1)).min(MAX_AXIS_VALUES);
        let (values, deg) =
            axis_values(a, p.def(), limit, max_points).map_err(|r| r.below(&here))?;
        if deg {
            out.degrees.push(p);
        }
        out.axes.push(Axis {
            name: name.clone(),
            values,
            labels: Vec::new(),
            scale: a.scale,
        });
    }
    let total = out
        .axes
        .iter()
        .try_fold(1u64, |acc, a| acc.checked_mul(a.values.len() as u64));
    if total.is_none_or(|t| t > max_points) {
        let total: f64 = out.axes.iter().map(|a| a.values.len() as f64).product();
        return Err(Refusal::at(
            "axes",
            format!(
                "the grid has {total:.3e} points, larger than the limit of {max_points} points; use fewer values or raise the limit with --max-points"
            ),
        ));
    }
    Ok(out)
}

/// A motor axis (refusals located below the axis, `.values[2]`): its values are motor files (`FILE` or `FILE#NAME`, relative to the spec),
/// read here; the axis holds their indices and their names as labels.
fn motor_axis(a: &AxisSpec, file: &Path) -> Result<(Axis, Vec<Arc<ThrustCurve>>), Refusal> {
    let files = match a {
        AxisSpec {
            values: Some(v),
            from: None,
            to: None,
            count: None,
            step: None,
            scale: None,
        } if !v.is_empty() => v,
        _ => {
            return Err(Refusal::at(
                String::new(),
                "a motor axis takes {\"values\": [\"a.eng\", \"b.eng\", ...]}: motor files, relative to the spec",
            ));
        }
    };
    let mut curves = Vec::new();
    let mut labels: Vec<String> = Vec::new();
    for (i, w) in files.iter().enumerate() {
        let at = format!(".values[{i}]");
        let m = match w {
            Written::Name(m) => m,
            _ => {
                return Err(Refusal::at(
                    at,
                    "expected a motor file (a string such as \"motors/a.eng\")",
                ));
            }
        };
        if files[..i].contains(w) {
            return Err(Refusal::at(
                at,
                format!("{m:?} is listed twice; each motor may appear once"),
            ));
        }
        let curve = crate::motor::load(&crate::motor::beside(file, m))
            .map_err(|e| Refusal::at(at, e.to_string()))?;
        // Two files may hold motors of one name: the later is labelled by its file too.
        let label = if labels.iter().any(|l| l == curve.name()) {
            format!("{} ({m})", curve.name())
        } else {
            curve.name().to_string()
        };
        labels.push(label);
        curves.push(Arc::new(curve));
    }
    let axis = Axis {
        name: MOTOR_AXIS.to_string(),
        values: (0..curves.len()).map(|i| i as f64).collect(),
        labels,
        scale: None,
    };
    Ok((axis, curves))
}

/// An axis's fields as numbers in the unit they were written in.
struct Numbers {
    values: Option<Vec<f64>>,
    from: Option<f64>,
    to: Option<f64>,
    count: Option<u64>,
    step: Option<f64>,
}

/// The values of an axis, in the parameter's stored unit, and whether they were written in
/// degrees (then the grid is laid out in degrees and each value converted).
fn axis_values(
    a: &AxisSpec,
    def: &ParamDef,
    limit: u64,
    max_points: u64,
) -> Result<(Vec<f64>, bool), Refusal> {
    // Each field as written: checked against the parameter (a unit only on an angle, a name
    // only where the parameter has named values), then kept in the unit it was written in.
    let mut units: Vec<(String, bool)> = Vec::new();
    let mut one = |field: String, w: &Written| -> Result<f64, Refusal> {
        let stored = w
            .value(def)
            .map_err(|m| Refusal::at(format!(".{field}"), m))?;
        units.push((field, w.in_degrees()));
        Ok(match w {
            Written::Name(_) => stored,
            _ => w.as_written().unwrap_or(stored),
        })
    };
    let values = match &a.values {
        None => None,
        Some(v) => Some(
            v.iter()
                .enumerate()
                .map(|(i, w)| one(format!("values[{i}]"), w))
                .collect::<Result<Vec<f64>, _>>()?,
        ),
    };
    let mut field =
        |name: &str, w: &Option<Written>| w.as_ref().map(|w| one(name.to_string(), w)).transpose();
    let n = Numbers {
        values,
        from: field("from", &a.from)?,
        to: field("to", &a.to)?,
        count: a.count,
        step: field("step", &a.step)?,
    };
    let deg = units.first().is_some_and(|u| u.1);
    if let Some((field, _)) = units.iter().find(|u| u.1 != deg) {
        return Err(Refusal::at(
            format!(".{field}"),
            format!(
                "mixes units: write every value of the `{}` axis in degrees (\"10 deg\") or every one in radians",
                def.name
            ),
        ));
    }
    let values = grid_values(&n, def, limit, max_points)?;
    let values: Vec<f64> = if deg {
        values.iter().map(|v| v.to_radians()).collect()
    } else {
        values
    };
    check_values(&values, def).map_err(|m| {
        let field = if m.starts_with("repeated") || m.starts_with("empty") {
            ".values"
        } else {
            ""
        };
        Refusal::at(field, m)
    })?;
    Ok((values, deg))
}

fn grid_values(
    a: &Numbers,
    def: &ParamDef,
    limit: u64,
    max_points: u64,
) -> Result<Vec<f64>, Refusal> {
    let too_many = |field: &str, n: f64| {
        Refusal::at(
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
            Err(Refusal::at(
                format!(".{field}"),
                format!("{v} is not a finite number"),
            ))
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
                return Err(Refusal::at(".values", "empty: give at least one value"));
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
                return Err(Refusal::at(
                    ".count",
                    format!("{count}: expected a count >= 1"),
                ));
            }
            if *count > limit {
                return Err(too_many("count", *count as f64));
            }
            if *count == 1 {
                if from != to {
                    return Err(Refusal::at(
                        ".count",
                        "count 1 needs from = to; use count >= 2 for a range",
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
                return Err(Refusal::at(".step", format!("{step}: expected a step > 0")));
            }
            if to < from {
                return Err(Refusal::at(
                    ".to",
                    format!("{to} is below from = {from}: a step range goes upwards"),
                ));
            }
            let spans = (to - from) / step;
            if spans.is_nan() || spans + 1.0 > limit as f64 {
                return Err(too_many("step", spans + 1.0));
            }
            let n = spans.round();
            if (spans - n).abs() > 1e-9 * spans.max(1.0) {
                return Err(Refusal::at(
                    ".step",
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
            return Err(Refusal::at(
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
        return Err(Refusal::at(
            String::new(),
            format!("the range produces {bad}: keep from, to and step within ±1e300"),
        ));
    }
    Ok(values)
}

/// A grid value rounded to 12 significant digits, so that 2.6 + 2 × 0.1 is written 2.8, not
/// 2.8000000000000003 (far below any grid spacing; repeated values are refused after this).
fn snap(x: f64) -> f64 {
    format!("{x:.11e}").parse().unwrap_or(x)
}
