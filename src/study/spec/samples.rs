//! `$.uncertain` and `$.samples`: the study's kind. Without them a point runs once; with them
//! every design point runs `count` Monte Carlo or Latin-hypercube samples, or a Sobol study's
//! rows, of the uncertain parameters.

use super::file::{DistributionSpec, MethodSpec};
use super::{Refusal, SpecFile, Written};
use crate::model::{Kind as ValueKind, ParamDef, ParamRef};
use crate::study::design::{Axis, Distribution, Kind, MOTOR_AXIS, Method, Sampling, Single, Sobol};
use crate::study::plan::CG_FRACTION_SETS;
use std::sync::Arc;

/// Stage two of `uncertain` and `samples`.
pub fn kind(spec: &SpecFile, axes: &[Axis]) -> Result<Kind, Refusal> {
    let Some(samples) = &spec.samples else {
        return match spec.uncertain.0.first() {
            Some((name, _)) => Err(Refusal::at(
                format!("uncertain.{name}"),
                "uncertain parameters need \"samples\": {\"method\": \"monte-carlo\", \"count\": N, \"seed\": S}",
            )),
            None => Ok(Kind::Single(Single)),
        };
    };
    if samples.method != MethodSpec::Sobol && samples.second_order.is_some() {
        return Err(Refusal::at(
            "samples.second_order",
            "second-order indices belong to a Sobol study (\"method\": \"sobol\")",
        ));
    }
    let mut uncertain = Vec::new();
    for (name, written) in &spec.uncertain.0 {
        let here = format!("uncertain.{name}");
        let p = ParamRef::new(name).map_err(|m| Refusal::at(&here, m))?;
        if axes.iter().any(|a| a.name == *name) || spec.base.has(name) {
            return Err(Refusal::at(
                here,
                format!("`{name}` is uncertain and also in `base` or `axes`; give it in one place"),
            ));
        }
        if spec.cg_fraction.is_some() && CG_FRACTION_SETS.contains(&name.as_str()) {
            return Err(Refusal::at(here, "`d1` is set by `cg_fraction`; drop one"));
        }
        let motor_axis = axes.iter().any(|a| a.name == MOTOR_AXIS);
        if (spec.motor.is_some() || motor_axis) && crate::motor::RAMP_ONLY.contains(&name.as_str())
        {
            return Err(Refusal::at(
                here,
                format!("{name} does not apply with a motor"),
            ));
        }
        let dist = distribution(written, p.def()).map_err(|r| r.below(&here))?;
        uncertain.push((p, dist));
    }
    if uncertain.is_empty() {
        return Err(Refusal::at(
            "uncertain",
            "a sampling study needs at least one uncertain parameter",
        ));
    }
    let count = |m: String| Refusal::at("samples.count", m);
    Ok(match samples.method {
        MethodSpec::Sobol => Kind::Sobol(Arc::new(
            Sobol::new(
                samples.count,
                samples.seed,
                uncertain,
                samples.second_order.unwrap_or(false),
            )
            .map_err(count)?,
        )),
        m => {
            let method = match m {
                MethodSpec::MonteCarlo => Method::MonteCarlo,
                _ => Method::LatinHypercube,
            };
            Kind::Sampling(Arc::new(
                Sampling::new(method, samples.count, samples.seed, uncertain).map_err(count)?,
            ))
        }
    })
}

/// A distribution as written, for parameter `def`: its fields in the parameter's stored unit
/// (an angle's spread may be written in degrees), checked.
fn distribution(spec: &DistributionSpec, def: &ParamDef) -> Result<Distribution, Refusal> {
    let (kind, fields): (&str, Vec<(&str, &Written)>) = match spec {
        DistributionSpec::PerSample => {
            if def.kind != ValueKind::Integer {
                return Err(Refusal::at(
                    "",
                    format!(
                        "\"per-sample\" draws integer seeds; `{}` is not an integer parameter",
                        def.name
                    ),
                ));
            }
            return Ok(Distribution::PerSample);
        }
        DistributionSpec::Normal { mean, sd } => ("normal", vec![("mean", mean), ("sd", sd)]),
        DistributionSpec::TruncatedNormal {
            mean,
            sd,
            low,
            high,
        } => (
            "truncated-normal",
            vec![("mean", mean), ("sd", sd), ("low", low), ("high", high)],
        ),
        DistributionSpec::Uniform { low, high } => ("uniform", vec![("low", low), ("high", high)]),
        DistributionSpec::Triangular { low, mode, high } => (
            "triangular",
            vec![("low", low), ("mode", mode), ("high", high)],
        ),
        DistributionSpec::Lognormal { median, .. } => ("lognormal", vec![("median", median)]),
    };
    let mut v = Vec::new();
    for (field, w) in fields {
        let x = match w {
            // Named values (rail, body) are not a distribution's numbers.
            Written::Name(t) => {
                return Err(Refusal::at(
                    format!(".{kind}.{field}"),
                    format!("expected a number, got {t:?}"),
                ));
            }
            w => w
                .value(def)
                .map_err(|m| Refusal::at(format!(".{kind}.{field}"), m))?,
        };
        v.push(x);
    }
    let d = match spec {
        DistributionSpec::Normal { .. } => Distribution::Normal {
            mean: v[0],
            sd: v[1],
        },
        DistributionSpec::TruncatedNormal { .. } => Distribution::TruncatedNormal {
            mean: v[0],
            sd: v[1],
            low: v[2],
            high: v[3],
        },
        DistributionSpec::Uniform { .. } => Distribution::Uniform {
            low: v[0],
            high: v[1],
        },
        DistributionSpec::Triangular { .. } => Distribution::Triangular {
            low: v[0],
            mode: v[1],
            high: v[2],
        },
        DistributionSpec::Lognormal { sigma, .. } => Distribution::Lognormal {
            median: v[0],
            sigma: *sigma,
        },
        DistributionSpec::PerSample => Distribution::PerSample,
    };
    d.check().map_err(|m| Refusal::at(format!(".{kind}"), m))?;
    Ok(d)
}
