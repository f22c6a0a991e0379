//! What the burning vehicle costs (issue 21's target: a depleting run at most 1.15× the same
//! motor run at constant mass), paired as `benches/imperfections.rs` pairs its cases: every round
//! runs each case in turn, the ratio of a depleting run to its constant-mass twin is taken within
//! the round, and the median over rounds is reported with its range, so the shared machine's
//! drift cancels.
//!
//! The cases held to the target: the boost-sustain motor of sweeps/motors at Table 1 (its
//! propellant 1 m behind the CG, k_p = 0.3 m), in the pitch plane alone and in both planes (the
//! rail rolled 30°). Reported beside them: the paper's ramp burning at c_e = 800 m/s against
//! Table 1's constant-mass run, which is the one launch whose loads are the same every step (no
//! motor's run has that: its thrust is not the ramp's, and a burning vehicle's constants change
//! every step); and the motor on the rigid guideway, whose run is a sixth of an elastic one, so
//! that the vehicle computed at every sample weighs more.
//!
//! `cargo bench --bench burn` (about 15 s). Exits non-zero when a motor run exceeds 1.15×.

use std::hint::black_box;
use std::sync::Arc;
use std::time::Instant;
use tipoff::model::{Depletion, Drive, Guideway, Options, Params};

/// The cost target: a depleting run costs at most this much its constant-mass twin.
const TARGET: f64 = 1.15;
const ROUNDS: usize = 15;
const RUNS: usize = 30;

fn main() {
    let file = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/sweeps/motors/boost-sustain.eng"
    );
    let motor = Options {
        drive: Drive::Motor(Arc::new(tipoff::motor::load(file).unwrap())),
        ..Options::default()
    };
    let rigid = Options {
        guideway: Guideway::Rigid,
        ..motor.clone()
    };
    let burning = Params {
        propellant_offset: -1.0,
        propellant_gyration: 0.3,
        ..Params::default()
    };
    let rolled = Params {
        rail_roll: 30f64.to_radians(),
        ..burning
    };
    let constant = |p: Params| Params {
        mass_depletion: Depletion::Constant,
        ..p
    };
    let ramp = Params {
        exhaust_velocity: 800.0,
        ..Params::default()
    };
    // (name, the depleting run, its constant-mass twin, options, held to the target)
    let cases: Vec<(&str, Params, Params, Options, bool)> = vec![
        ("motor", burning, constant(burning), motor.clone(), true),
        (
            "motor, rail rolled 30 deg",
            rolled,
            constant(rolled),
            motor,
            true,
        ),
        (
            "ramp, c_e = 800 m/s",
            ramp,
            Params::default(),
            Options::default(),
            false,
        ),
        (
            "motor, rigid guideway",
            burning,
            constant(burning),
            rigid,
            false,
        ),
    ];
    let time = |p: &Params, o: &Options| {
        let start = Instant::now();
        for _ in 0..RUNS {
            black_box(tipoff::simulate(black_box(p), o.clone()).unwrap());
        }
        start.elapsed().as_secs_f64() / RUNS as f64
    };
    // Per case and round: (depleting, constant) seconds.
    let mut times = vec![Vec::with_capacity(ROUNDS); cases.len()];
    for _ in 0..ROUNDS {
        for (k, (_, burn, still, o, _)) in cases.iter().enumerate() {
            times[k].push((time(burn, o), time(still, o)));
        }
    }
    let median = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        (v[v.len() / 2], v[0], v[v.len() - 1])
    };
    println!(
        "{:<28} {:>12} {:>12} {:>8} {:>15}",
        "case", "burning ms", "constant ms", "ratio", "range"
    );
    let mut over = Vec::new();
    for (k, (name, _, _, _, held)) in cases.iter().enumerate() {
        let (burn, _, _) = median(times[k].iter().map(|t| t.0).collect());
        let (still, _, _) = median(times[k].iter().map(|t| t.1).collect());
        let (ratio, lo, hi) = median(times[k].iter().map(|t| t.0 / t.1).collect());
        println!(
            "{name:<28} {:>12.3} {:>12.3} {ratio:>7.3}× {lo:>7.3}–{hi:.3}",
            burn * 1e3,
            still * 1e3
        );
        if *held && ratio > TARGET {
            over.push(*name);
        }
    }
    if over.is_empty() {
        println!("every motor run within {TARGET}× its constant-mass twin");
    } else {
        println!("over {TARGET}× the constant-mass run: {}", over.join(", "));
        std::process::exit(1);
    }
}
