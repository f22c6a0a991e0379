//! The default step is accurate without thinking about dt: over the design box ξ ∈ [0.005, 0.1],
//! θ_E ∈ [0.1, 1.2] rad, L ∈ [5, 15] m, d ∈ [1.5, 5] m (Table 1 otherwise), the default run puts
//! max_pitch_rate within 0.1 % of its dt → 0 limit (taken at dt = 5e-6) — at every corner and
//! edge midpoint of the box and at 150 points drawn from it.

use rayon::prelude::*;
use tipoff::model::{Options, Params};

/// A point of the box: L, d, ξ, θ_E.
type Point = (f64, f64, f64, f64);

/// Points of the box: a 4 × 3 × 3 × 3 lattice over its corners and edges, then 150 random points
/// from a fixed-seed generator.
fn points() -> Vec<Point> {
    let mut out = Vec::new();
    for l in [5.0, 6.5, 10.0, 15.0] {
        for d in [1.5, 3.2, 5.0] {
            for xi in [0.005, 0.01, 0.1] {
                for theta in [0.1, 0.8, 1.2] {
                    out.push((l, d, xi, theta));
                }
            }
        }
    }
    let mut seed: u64 = 12345;
    let mut uniform = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    for _ in 0..150 {
        out.push((
            5.0 + 10.0 * uniform(),
            1.5 + 3.5 * uniform(),
            0.005 + 0.095 * uniform(),
            0.1 + 1.1 * uniform(),
        ));
    }
    out
}

/// Each valid point of the box with the relative error of max_pitch_rate at each of `steps`
/// against dt = 5e-6, at N modes (None: the default) under `options`. Points the model refuses
/// (the front shoe off the rail at t = 0) are not designs and are left out.
fn box_errors(options: &Options, n: Option<usize>, steps: &[f64]) -> Vec<(Vec<f64>, Point)> {
    points()
        .into_par_iter()
        .filter_map(|pt @ (l, d, xi, theta_e)| {
            let p = Params {
                l,
                d,
                xi,
                theta_e,
                n: n.unwrap_or(Params::default().n),
                d1: Params::default().d1.min(d),
                ..Params::default()
            };
            let run = |dt: f64| {
                tipoff::simulate(&Params { dt, ..p }, options.clone())
                    .ok()
                    .map(|s| s.max_pitch_rate)
            };
            let converged = run(5e-6)?;
            let e = steps
                .iter()
                .map(|&dt| Some((run(dt)? / converged - 1.0).abs()))
                .collect::<Option<Vec<f64>>>()?;
            Some((e, pt))
        })
        .collect()
}

#[test]
fn the_default_step_is_within_a_thousandth_of_converged_over_the_design_box() {
    let errors: Vec<(f64, Point)> = box_errors(&Options::default(), None, &[Params::default().dt])
        .into_iter()
        .map(|(e, pt)| (e[0], pt))
        .collect();
    assert!(errors.len() > 240, "{} valid points", errors.len());
    let (worst, at) = errors
        .iter()
        .copied()
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .unwrap();
    eprintln!(
        "worst error of the default over {} points: {worst:.2e} at L, d, xi, theta_E = {at:?}",
        errors.len()
    );
    assert!(worst < 1e-3, "{worst:e} at {at:?}");
}

/// The box's errors at other steps, for choosing the default: `TIPOFF_SCAN="paper 10 1e-4,2e-4"`
/// (convention, N, steps) prints the worst and median error of max_pitch_rate against dt = 5e-6
/// at each step. `cargo test --release --test accuracy scan -- --ignored --nocapture`.
#[test]
#[ignore = "a measurement, not a check: prints the box's errors at the steps asked for"]
fn scan() {
    let spec = std::env::var("TIPOFF_SCAN").unwrap_or_else(|_| "consistent 24 1e-4".into());
    let words: Vec<&str> = spec.split_whitespace().collect();
    let conventions = match words[0] {
        "paper" => tipoff::model::Conventions::Paper,
        _ => tipoff::model::Conventions::Consistent,
    };
    let n: usize = words[1].parse().unwrap();
    let steps: Vec<f64> = words[2].split(',').map(|s| s.parse().unwrap()).collect();
    let options = Options {
        conventions,
        ..Options::default()
    };
    let rows = box_errors(&options, Some(n), &steps);
    for (k, dt) in steps.iter().enumerate() {
        let mut e: Vec<(f64, Point)> = rows.iter().map(|(e, pt)| (e[k], *pt)).collect();
        e.sort_by(|a, b| a.0.total_cmp(&b.0));
        let (worst, at) = e[e.len() - 1];
        eprintln!(
            "{} N = {n} dt = {dt:e}: worst {worst:.2e} at L, d, xi, theta_E = {at:?}; median {:.2e}; 99th {:.2e}",
            words[0],
            e[e.len() / 2].0,
            e[e.len() * 99 / 100].0,
        );
    }
}
