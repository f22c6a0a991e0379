//! One Table 1 simulation (default N = 24, dt = 2e-4, about 3 550 steps), in the default
//! (consistent) convention unless named: elastic on the copy of the solver this CPU runs (AVX2
//! where it has it) and on the portable copy, with the paper's ten modes, the paper convention
//! (at its ten modes), rigid, and with imperfections: a misaligned thrust, every imperfection at
//! once (with and without a sinusoid besides), each form of running surface alone, and both
//! bending planes (a lateral misalignment; a crosswind on a rolled rail).

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use tipoff::model::{Guideway, Launch, Options, Params, SelfWeight};

mod common;
use tipoff::response::SummaryObserver;
use tipoff::solver::{Isa, simulate_on};

fn bench(c: &mut Criterion) {
    let p = Params::default();
    c.bench_function("simulate/table1-elastic", |b| {
        b.iter(|| tipoff::simulate(black_box(&p), Options::default()).unwrap())
    });
    c.bench_function("simulate/table1-elastic-portable", |b| {
        b.iter(|| {
            let launch = Launch::new(black_box(&p), Options::default()).unwrap();
            let mut summary = SummaryObserver::default();
            let end = simulate_on(Isa::Portable, &launch, &mut summary).unwrap();
            summary.finish(&launch, end)
        })
    });
    let paper = Options {
        conventions: tipoff::model::Conventions::Paper,
        ..Options::default()
    };
    let p10 = Params { n: 10, ..p };
    c.bench_function("simulate/table1-elastic-paper", |b| {
        b.iter(|| tipoff::simulate(black_box(&p10), paper.clone()).unwrap())
    });
    let rigid = Options {
        guideway: Guideway::Rigid,
        ..Options::default()
    };
    c.bench_function("simulate/table1-rigid", |b| {
        b.iter(|| tipoff::simulate(black_box(&p), rigid.clone()).unwrap())
    });
    // The excitation record live: a misaligned thrust (force and moment every step).
    let tilted = Params {
        thrust_angle: 0.003,
        thrust_arm: 0.002,
        ..p
    };
    c.bench_function("simulate/table1-misaligned", |b| {
        b.iter(|| tipoff::simulate(black_box(&tilted), Options::default()).unwrap())
    });
    // Imperfections: misalignment, a random profile and the sag; then a sinusoid besides.
    let rough = Params {
        thrust_angle: 0.003,
        thrust_arm: 0.002,
        rail_psd: 1e-7,
        rail_self_weight: SelfWeight::Sag,
        ..p
    };
    c.bench_function("simulate/table1-imperfect", |b| {
        b.iter(|| tipoff::simulate(black_box(&rough), Options::default()).unwrap())
    });
    let wavy = Params {
        rail_amplitude: 0.001,
        ..rough
    };
    c.bench_function("simulate/table1-imperfect-sine", |b| {
        b.iter(|| tipoff::simulate(black_box(&wavy), Options::default()).unwrap())
    });
    // Each form of running surface alone: a sinusoid, a random profile, a measured profile.
    let sine = Params {
        rail_amplitude: 0.001,
        ..p
    };
    c.bench_function("simulate/table1-rail-sine", |b| {
        b.iter(|| tipoff::simulate(black_box(&sine), Options::default()).unwrap())
    });
    let random = Params {
        rail_psd: 1e-7,
        ..p
    };
    c.bench_function("simulate/table1-rail-random", |b| {
        b.iter(|| tipoff::simulate(black_box(&random), Options::default()).unwrap())
    });
    // A profile measured every 2 cm (401 points) over Table 1's 8 m.
    let measured = common::measured_profile(&p);
    c.bench_function("simulate/table1-rail-measured", |b| {
        b.iter(|| tipoff::simulate(black_box(&p), measured.clone()).unwrap())
    });
    // Both bending planes: a lateral misalignment, and a crosswind with the rail rolled.
    let lateral = Params {
        thrust_angle_lateral: 0.003,
        thrust_arm_lateral: 0.002,
        ..p
    };
    c.bench_function("simulate/table1-lateral", |b| {
        b.iter(|| tipoff::simulate(black_box(&lateral), Options::default()).unwrap())
    });
    let blown = Params {
        rail_roll: 0.5,
        wind_speed: 5.0,
        wind_from: 1.0,
        aero_area: 0.196,
        aero_cn_alpha: 10.0,
        aero_cp: -1.0,
        ..p
    };
    c.bench_function("simulate/table1-crosswind-rolled", |b| {
        b.iter(|| tipoff::simulate(black_box(&blown), Options::default()).unwrap())
    });
    c.bench_function("simulate/table1-N10", |b| {
        b.iter(|| tipoff::simulate(black_box(&p10), Options::default()).unwrap())
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().without_plots().sample_size(30).measurement_time(std::time::Duration::from_secs(3));
    targets = bench
}
criterion_main!(benches);
