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

/// The paper convention at its reproduction settings (N = 10, dt = 1e-4, as the Table 1 and
/// Figure 13–14 specs set them) is within 0.1 % of its dt → 0 limit over the box too: its tip-off
/// steps hold the phase of the ringing its eq. (37) reads at t_R (6.4e-3 off at L = 5, d = 1.5,
/// ξ = 0.005, θ_E = 1.2 with the tip-off phase at dt/6 throughout).
#[test]
fn the_paper_convention_at_its_reproduction_settings_is_within_a_thousandth_over_the_box() {
    let options = Options {
        conventions: tipoff::model::Conventions::Paper,
        ..Options::default()
    };
    let errors = box_errors(&options, Some(10), &[1e-4]);
    assert!(errors.len() > 240, "{} valid points", errors.len());
    let (worst, at) = errors
        .iter()
        .map(|(e, pt)| (e[0], *pt))
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .unwrap();
    eprintln!(
        "worst error of the paper convention at N = 10, dt = 1e-4 over {} points: {worst:.2e} at L, d, xi, theta_E = {at:?}",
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

/// A random rail's errors at the default step and at steps of 2e-4 s throughout (the plan such
/// a rail had before its two-shoe steps grew with the irregularities' passing time), against
/// dt = 1e-5: the worst relative error of max_pitch_rate, and the worst and mean errors of the
/// least front and rear forces per 10 kN (a force that crosses zero has no relative error); and
/// the steps each took in all.
fn random_rail_errors() -> ([[f64; 5]; 2], [f64; 2]) {
    let cases: Vec<(f64, f64, u64)> = [6.0, 9.0, 12.0, 15.0]
        .into_iter()
        .flat_map(|l| [2.6, 3.5, 4.6].map(|d| (l, d)))
        .flat_map(|(l, d)| [1, 2, 3, 4].map(|seed| (l, d, seed)))
        .collect();
    let runs: Vec<[[f64; 4]; 2]> = cases
        .par_iter()
        .map(|&(l, d, rail_seed)| {
            let p = Params {
                l,
                d,
                xi: 0.03,
                theta_e: 0.5,
                rail_psd: 2e-8,
                rail_seed,
                ..Params::default()
            };
            let run = |dt: f64| {
                let s = tipoff::simulate(&Params { dt, ..p }, Options::default()).unwrap();
                [
                    s.max_pitch_rate,
                    s.min_front_force,
                    s.min_rear_force,
                    s.steps as f64,
                ]
            };
            let converged = run(1e-5);
            [run(p.dt), run(2e-4)].map(|r| {
                [
                    (r[0] / converged[0] - 1.0).abs(),
                    (r[1] - converged[1]).abs() / 1e4,
                    (r[2] - converged[2]).abs() / 1e4,
                    r[3],
                ]
            })
        })
        .collect();
    let sum = |k: usize, i: usize| runs.iter().map(|r| r[k][i]).sum::<f64>();
    let errors = [0, 1].map(|k| {
        let worst = |i: usize| runs.iter().map(|r| r[k][i]).fold(0.0, f64::max);
        let mean = |i: usize| sum(k, i) / runs.len() as f64;
        [worst(0), worst(1), mean(1), worst(2), mean(2)]
    });
    (errors, [sum(0, 3), sum(1, 3)])
}

/// On a random rail the default two-shoe steps grow while the shoes are slow, by how long they
/// take to run over the shortest wavelength: the pitch rate stays within 0.1 % of converged and
/// the least forces as close as with steps of 2e-4 throughout (the worst within 10 %, the mean
/// within 20 %), in under 0.7 times the steps. With 96 steps per wavelength instead of 128 the
/// mean front error is 1.23 times 2e-4's and this fails; with 64, 1.8 times.
#[test]
fn a_random_rail_is_stepped_as_finely_as_its_irregularities_ask() {
    let ([default, fine], steps) = random_rail_errors();
    eprintln!("pitch worst, front worst, front mean, rear worst, rear mean (per 10 kN); steps");
    let show = |e: &[f64; 5]| e.map(|e| format!("{e:.2e}")).join("  ");
    eprintln!("default: {}  {}", show(&default), steps[0]);
    eprintln!("2e-4:    {}  {}", show(&fine), steps[1]);
    assert!(steps[0] < 0.7 * steps[1], "steps {steps:?}");
    assert!(default[0] < 1e-3, "pitch rate {:.2e} off", default[0]);
    for i in [1, 3] {
        assert!(
            default[i] <= 1.1 * fine[i],
            "worst {i}: {default:?} vs {fine:?}"
        );
    }
    for i in [2, 4] {
        assert!(
            default[i] <= 1.2 * fine[i],
            "mean {i}: {default:?} vs {fine:?}"
        );
    }
}

/// A sine running surface, vertical or lateral, of 1.5 mm at wavelengths from a random rail's
/// shortest (0.5 m) to 1.9 m, over guideways of 6 to 15 m: the default plan's rate (the pitch
/// rate, or laterally the yaw rate) is as close to its dt = 1e-5 limit as with steps of 2e-4
/// throughout, the plan such a surface had before its steps grew with the shoes' passing time:
/// within 1e-3 wherever that is, and nowhere more than 5e-4 further off. (Neither is within 1e-3
/// everywhere: at 0.5 m over 15 m the exit is fast enough that the tip-off phase's steps of 2e-4
/// leave the yaw rate 8e-3 off; docs/model.md, "Rough running surfaces".)
#[test]
fn a_sine_rail_is_stepped_as_finely_as_before() {
    let cases: Vec<(f64, f64, bool)> = [6.0, 9.0, 12.0, 15.0]
        .into_iter()
        .flat_map(|l| [0.5, 0.7, 1.9].map(|lambda| (l, lambda)))
        .flat_map(|(l, lambda)| [false, true].map(|lateral| (l, lambda, lateral)))
        .collect();
    let errors: Vec<[f64; 2]> = cases
        .par_iter()
        .map(|&(l, lambda, lateral)| {
            let smooth = Params {
                l,
                xi: 0.03,
                theta_e: 0.5,
                ..Params::default()
            };
            let p = if lateral {
                Params {
                    rail_lateral_amplitude: 1.5e-3,
                    rail_lateral_wavelength: lambda,
                    rail_lateral_phase: 0.7,
                    ..smooth
                }
            } else {
                Params {
                    rail_amplitude: 1.5e-3,
                    rail_wavelength: lambda,
                    rail_phase: 0.7,
                    ..smooth
                }
            };
            let rate = |dt: f64| {
                let s = tipoff::simulate(&Params { dt, ..p }, Options::default()).unwrap();
                if lateral {
                    s.max_yaw_rate
                } else {
                    s.max_pitch_rate
                }
            };
            let converged = rate(1e-5);
            [p.dt, 2e-4].map(|dt| (rate(dt) / converged - 1.0).abs())
        })
        .collect();
    let mut within = 0;
    for (&[default, fine], case) in errors.iter().zip(&cases) {
        eprintln!("(L, wavelength, lateral) = {case:?}: default {default:.2e}, 2e-4 {fine:.2e}");
        assert!(
            default < fine + 5e-4,
            "{case:?}: {default:.2e} vs {fine:.2e}"
        );
        if fine < 1e-3 {
            assert!(default < 1e-3, "{case:?}: {default:.2e} vs {fine:.2e}");
            within += 1;
        }
    }
    assert!(
        within >= 16,
        "{within} of {} cases within 1e-3",
        cases.len()
    );
}
