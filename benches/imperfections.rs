//! What each launch imperfection costs a Table 1 simulation, as a ratio to the plain run: the
//! speed target is at most 1.3× with imperfections on. Criterion (`benches/simulate.rs`) times
//! each run on its own, minutes apart on this shared machine, where a neighbour's load moves a
//! median by ±10 %; a ratio of two such medians can be off by more than the margin it is checked
//! against. This bench pairs them instead: every round runs each case in turn, a ratio is taken
//! within the round, and the median over rounds is reported (with the range), so drift during
//! the call cancels.
//!
//! A rough surface also takes more steps than the plain run (two-shoe steps of at most λ/(128 v)
//! over its shortest wavelength, where the plain run's are 8e-4 s): that is the accuracy the
//! surface asks for, not the cost of evaluating it. So the targets are per step: each case's
//! time per step against the plain run's, and the table prints the whole run's ratio beside it.
//!
//! `cargo bench --bench imperfections` (about 20 s). Exits non-zero when a case with
//! imperfections on costs more than 1.3× the plain run per step, or one with a lateral load (both
//! bending planes stepped) 2.2×.

use std::hint::black_box;
use std::time::Instant;
use tipoff::model::{Options, Params, SelfWeight, ThrustDirection};

mod common;

/// The cost target: a step with imperfections on costs at most this much the plain run's.
const TARGET: f64 = 1.3;
/// A step with a lateral load (both bending planes stepped) costs at most this much the plain
/// run's.
const LATERAL_TARGET: f64 = 2.2;
const ROUNDS: usize = 15;
const RUNS: usize = 40;

fn main() {
    let p = Params::default();
    let o = Options::default();
    // A profile measured every 2 cm (401 points) over Table 1's 8 m.
    let measured = common::measured_profile(&p);
    let tilt = Params {
        thrust_angle: 0.003,
        thrust_arm: 0.002,
        ..p
    };
    let every = Params {
        rail_psd: 1e-7,
        rail_self_weight: SelfWeight::Sag,
        ..tilt
    };
    let cases: Vec<(&str, Params, Options)> = vec![
        ("plain", p, o.clone()),
        ("misaligned thrust", tilt, o.clone()),
        (
            "thrust along the body",
            Params {
                thrust_direction: ThrustDirection::Body,
                ..p
            },
            o.clone(),
        ),
        (
            "rail: sinusoid",
            Params {
                rail_amplitude: 1e-3,
                ..p
            },
            o.clone(),
        ),
        (
            "rail: random profile",
            Params {
                rail_psd: 1e-7,
                ..p
            },
            o.clone(),
        ),
        ("rail: measured profile", p, measured),
        (
            "rail: own weight",
            Params {
                rail_self_weight: SelfWeight::Sag,
                ..p
            },
            o.clone(),
        ),
        ("misaligned + random + weight", every, o.clone()),
        (
            "the same + sinusoid",
            Params {
                rail_amplitude: 1e-3,
                ..every
            },
            o.clone(),
        ),
    ];
    // Loads in the yaw plane: plane t is run beside plane n (the vehicle of the studies:
    // S = 0.196 m², C_Nα = 10/rad, centre of pressure 1 m behind the CG).
    let aero = Params {
        aero_area: 0.196,
        aero_cn_alpha: 10.0,
        aero_cp: -1.0,
        ..p
    };
    let lateral: Vec<(&str, Params, Options)> = vec![
        (
            "lateral misalignment",
            Params {
                thrust_angle_lateral: 0.003,
                thrust_arm_lateral: 0.002,
                ..p
            },
            o.clone(),
        ),
        (
            "rail rolled 30 deg",
            Params {
                rail_roll: 30f64.to_radians(),
                ..p
            },
            o.clone(),
        ),
        (
            "crosswind 5 m/s from 45 deg",
            Params {
                wind_speed: 5.0,
                wind_from: 45f64.to_radians(),
                ..aero
            },
            o.clone(),
        ),
        (
            "lateral random rail",
            Params {
                rail_lateral_psd: 1e-7,
                ..p
            },
            o.clone(),
        ),
    ];
    let planar = cases.len();
    let cases: Vec<_> = cases.into_iter().chain(lateral).collect();
    let steps: Vec<f64> = cases
        .iter()
        .map(|(_, params, options)| tipoff::simulate(params, options.clone()).unwrap().steps as f64)
        .collect();
    let mut times = vec![Vec::with_capacity(ROUNDS); cases.len()];
    for _ in 0..ROUNDS {
        for (k, (_, params, options)) in cases.iter().enumerate() {
            let start = Instant::now();
            for _ in 0..RUNS {
                black_box(tipoff::simulate(black_box(params), options.clone()).unwrap());
            }
            times[k].push(start.elapsed().as_secs_f64() / RUNS as f64);
        }
    }
    let median = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        (v[v.len() / 2], v[0], v[v.len() - 1])
    };
    println!(
        "{:<30} {:>10} {:>7} {:>8} {:>15} {:>9}",
        "case", "median ms", "steps", "ratio", "range", "per step"
    );
    let mut over = Vec::new();
    for (k, (name, _, _)) in cases.iter().enumerate() {
        let (t, _, _) = median(times[k].clone());
        let ratios = (0..ROUNDS).map(|i| times[k][i] / times[0][i]).collect();
        let (ratio, lo, hi) = median(ratios);
        let per_step = ratio * steps[0] / steps[k];
        println!(
            "{name:<30} {:>10.3} {:>7} {ratio:>7.3}× {lo:>7.3}–{hi:.3} {per_step:>8.3}×",
            t * 1e3,
            steps[k]
        );
        if per_step > if k < planar { TARGET } else { LATERAL_TARGET } {
            over.push(*name);
        }
    }
    if over.is_empty() {
        println!(
            "every case within {TARGET}× the plain run per step, with a lateral load within {LATERAL_TARGET}×"
        );
    } else {
        println!(
            "over {TARGET}× (with a lateral load {LATERAL_TARGET}×) the plain run per step: {}",
            over.join(", ")
        );
        std::process::exit(1);
    }
}
