//! A plan as sweep.json stores it (its `spec`): the resolved spec, every value in force. It is
//! written from a [`Plan`] and read back into one through [`Plan::new`], the same checks a spec
//! passes, so a hand-edited or damaged sweep.json is an error that names what is wrong, never a
//! plan that panics later.

use super::{ChartSettings, Parts, Plan};
use crate::evaluate::GuidewayChoice;
use crate::model::{Conventions, MeasuredRail, ParamRef, Params, ThrustCurve};
use crate::study::design::{
    Axis, Grid, Kind, Method, PointList, Sampling, Single, Sobol, Space, Uncertain,
};
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// A plan's fields as stored.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct PlanRecord {
    name: String,
    description: String,
    base: Params,
    axes: Vec<Axis>,
    conventions: Conventions,
    guideway: GuidewayChoice,
    cg_fraction: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    motor: Option<Arc<ThrustCurve>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    rail_profile: Option<Arc<MeasuredRail>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    list: Option<Arc<PointList>>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    motors: Vec<Arc<ThrustCurve>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    sampling: Option<SamplingRecord>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    degrees: Vec<ParamRef>,
    #[serde(default, skip_serializing_if = "ChartSettings::is_default")]
    chart: ChartSettings,
    points: u64,
}

/// How the runs at each design point are drawn, as stored.
#[derive(Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
enum MethodRecord {
    MonteCarlo,
    LatinHypercube,
    Sobol,
}

/// A sampling or Sobol study's runs, as stored.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct SamplingRecord {
    method: MethodRecord,
    count: u64,
    seed: u64,
    uncertain: Vec<Uncertain>,
    /// A Sobol study's base samples N.
    #[serde(default, skip_serializing_if = "is_zero")]
    base: u64,
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    second_order: bool,
}

fn is_zero(x: &u64) -> bool {
    *x == 0
}

impl Serialize for Plan {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let p = &self.parts;
        let sampling = match &p.kind {
            Kind::Single(_) => None,
            Kind::Sampling(k) => Some(SamplingRecord {
                method: match k.method() {
                    Method::MonteCarlo => MethodRecord::MonteCarlo,
                    Method::LatinHypercube => MethodRecord::LatinHypercube,
                },
                count: k.count(),
                seed: k.seed(),
                uncertain: k.uncertain().to_vec(),
                base: 0,
                second_order: false,
            }),
            Kind::Sobol(k) => Some(SamplingRecord {
                method: MethodRecord::Sobol,
                count: k.count(),
                seed: k.seed(),
                uncertain: k.uncertain().to_vec(),
                base: k.base(),
                second_order: k.second_order(),
            }),
        };
        let (axes, list) = match &p.space {
            Space::Grid(g) => (g.axes.clone(), None),
            Space::List(l) => (Vec::new(), Some(l.clone())),
        };
        PlanRecord {
            name: p.name.clone(),
            description: p.description.clone(),
            base: p.base,
            axes,
            conventions: p.conventions,
            guideway: p.guideway,
            cg_fraction: p.cg_fraction,
            motor: p.motor.clone(),
            rail_profile: p.rail_profile.clone(),
            list,
            motors: p.motors.clone(),
            sampling,
            degrees: p.degrees.clone(),
            chart: p.chart.clone(),
            points: self.points,
        }
        .serialize(s)
    }
}

impl<'de> Deserialize<'de> for Plan {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let r = PlanRecord::deserialize(d)?;
        Plan::try_from(r).map_err(serde::de::Error::custom)
    }
}

impl TryFrom<PlanRecord> for Plan {
    type Error = String;
    fn try_from(r: PlanRecord) -> Result<Plan, String> {
        let space = match r.list {
            Some(l) if r.axes.is_empty() => Space::List(l),
            Some(_) => return Err("a list study has no axes".into()),
            None => Space::Grid(Grid { axes: r.axes }),
        };
        let kind = match r.sampling {
            None => Kind::Single(Single),
            Some(s) => {
                let kind = match s.method {
                    MethodRecord::Sobol => Kind::Sobol(Arc::new(Sobol::new(
                        s.base,
                        s.seed,
                        s.uncertain,
                        s.second_order,
                    )?)),
                    m => {
                        if s.base != 0 || s.second_order {
                            return Err("base and second_order belong to a Sobol study".into());
                        }
                        let method = match m {
                            MethodRecord::MonteCarlo => Method::MonteCarlo,
                            _ => Method::LatinHypercube,
                        };
                        Kind::Sampling(Arc::new(Sampling::new(
                            method,
                            s.count,
                            s.seed,
                            s.uncertain,
                        )?))
                    }
                };
                if crate::study::design::Design::len(&kind) != s.count {
                    return Err(format!(
                        "sampling.count {} does not match the study's {} runs per design",
                        s.count,
                        crate::study::design::Design::len(&kind)
                    ));
                }
                kind
            }
        };
        let plan = Plan::new(
            Parts {
                name: r.name,
                description: r.description,
                base: r.base,
                space,
                kind,
                conventions: r.conventions,
                guideway: r.guideway,
                cg_fraction: r.cg_fraction,
                motor: r.motor,
                motors: r.motors,
                rail_profile: r.rail_profile,
                degrees: r.degrees,
                chart: r.chart,
            },
            u64::MAX,
        )
        .map_err(|e| e.to_string())?;
        if plan.points != r.points {
            return Err(format!(
                "points {} does not match the plan's {} (design points × runs)",
                r.points, plan.points
            ));
        }
        Ok(plan)
    }
}
