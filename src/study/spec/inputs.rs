//! `$.motor`, `$.rail_profile` and `$.points`: the files a spec names, relative to the spec's
//! directory, each read once into the plan (so a results directory does not depend on them
//! staying where they were) by the module that owns its format.

use super::{Refusal, SpecFile};
use crate::model::{MeasuredRail, ThrustCurve};
use crate::study::design::PointList;
use crate::study::plan::CG_FRACTION_SETS;
use std::path::Path;
use std::sync::Arc;

/// What a spec's files hold.
pub struct Inputs {
    /// The motor every point runs with.
    pub motor: Option<Arc<ThrustCurve>>,
    /// The measured running surface.
    pub rail_profile: Option<Arc<MeasuredRail>>,
    /// A list study's points.
    pub list: Option<Arc<PointList>>,
}

/// Reads the files `spec` (the file `file`) names.
pub fn inputs(spec: &SpecFile, file: &Path) -> Result<Inputs, Refusal> {
    let motor = match &spec.motor {
        None => None,
        Some(m) => {
            refuse_ramp(spec, &format!("\"motor\": {m:?}"))?;
            let path = crate::motor::beside(file, m);
            let curve =
                crate::motor::load(&path).map_err(|e| Refusal::at("motor", e.to_string()))?;
            Some(Arc::new(curve))
        }
    };
    let rail_profile = match &spec.rail_profile {
        None => None,
        Some(f) => {
            let path = crate::input::relative_to(file, f);
            let profile = crate::profile::load(&path)
                .map_err(|e| Refusal::at("rail_profile", e.to_string()))?;
            Some(Arc::new(profile))
        }
    };
    let list = match &spec.points {
        None => None,
        Some(f) => Some(Arc::new(points(spec, file, f)?)),
    };
    Ok(Inputs {
        motor,
        rail_profile,
        list,
    })
}

/// A list study's points file `f`.
fn points(spec: &SpecFile, file: &Path, f: &str) -> Result<PointList, Refusal> {
    if let Some(name) = spec.axes.keys().next() {
        return Err(Refusal::at(
            format!("axes.{name}"),
            "a list study runs the points of its file; give \"points\" or \"axes\", not both",
        ));
    }
    let path = crate::input::relative_to(file, f);
    let text = std::fs::read_to_string(&path)
        .map_err(|e| Refusal::at("points", format!("{}: cannot read: {e}", path.display())))?;
    let list = crate::study::design::list::parse(&text, f).map_err(|e| {
        let at = e.line.map_or(String::new(), |l| format!(":{l}"));
        Refusal::at("points", format!("{}{at}: {}", path.display(), e.message))
    })?;
    for name in list.names() {
        let clash = spec.base.has(name)
            || spec.uncertain.has(name)
            || (spec.cg_fraction.is_some() && CG_FRACTION_SETS.contains(&name.as_str()))
            || (spec.motor.is_some() && crate::motor::RAMP_ONLY.contains(&name.as_str()));
        if clash {
            return Err(Refusal::at(
                "points",
                format!(
                    "{}: column `{name}` is also set by `base`, `uncertain`, `cg_fraction` or the \
                     motor; give it in one place",
                    path.display()
                ),
            ));
        }
    }
    Ok(list)
}

/// The paper's ramp does not apply with a motor (`with`, as the spec gave it): refuses what
/// would be ignored, located.
pub fn refuse_ramp(spec: &SpecFile, with: &str) -> Result<(), Refusal> {
    let ramp = crate::motor::RAMP_ONLY;
    for (part, names) in [
        ("base", spec.base.keys().collect::<Vec<_>>()),
        ("axes", spec.axes.keys().collect()),
    ] {
        if let Some(n) = names.iter().find(|n| ramp.contains(n)) {
            return Err(Refusal::at(
                format!("{part}.{n}"),
                format!(
                    "{n} describes the paper's thrust ramp and does not apply with {with}; drop it \
                     (thrust_scale scales a motor's curve)"
                ),
            ));
        }
    }
    Ok(())
}
