//! Whole sweeps of Table-1-sized runs through the real runner and results writer: the 41 × 41
//! L–d grid of Figure 14 on 1 and on 2 threads (the time, and how it scales with cores).

use criterion::{Criterion, criterion_group, criterion_main};
use tipoff::evaluate::Engine;
use tipoff::study::Plan;
use tipoff::study::run::{RunConfig, execute};
use tipoff::study::store::Existing;

fn plan(n: u64) -> Plan {
    let spec = format!(
        r#"{{"name": "bench", "axes": {{"L": {{"from": 6, "to": 12, "count": {n}}}, "d": {{"from": 2.6, "to": 4.6, "count": {n}}}}}}}"#
    );
    Plan::from_str(&spec, "bench.json", 1_000_000).unwrap()
}

fn bench(c: &mut Criterion) {
    let tmp = tempfile::tempdir().unwrap();
    for (n, threads) in [(41, 1), (41, 2)] {
        let plan = plan(n);
        let cfg = RunConfig {
            dir: tmp.path().join(format!("{n}-{threads}")),
            threads,
            // Each iteration recomputes the same sweep into the same directory.
            existing: Existing::StartOver,
            progress: false,
            shard: None,
        };
        c.bench_function(&format!("sweep/{n}x{n}/threads={threads}"), |b| {
            b.iter(|| execute(&plan, &cfg, &Engine).unwrap())
        });
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().without_plots().sample_size(10).measurement_time(std::time::Duration::from_secs(5));
    targets = bench
}
criterion_main!(benches);
