//! Whole sweeps of Table-1-sized runs through the real runner and results writer: the 41 × 41
//! L–d grid of Figure 14 on 1 and on 2 threads (the time, and how it scales with cores); and the
//! runner's batches alone, without the writer, at 1, 4 and 64 designs per batch on one thread
//! (what one simulation costs a sweep, and whether a batch's size changes it).

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use tipoff::evaluate::Engine;
use tipoff::study::Plan;
use tipoff::study::run::{Row, RunConfig, Sink, execute, pool, run};
use tipoff::study::store::Existing;

fn plan(axes: &str) -> Plan {
    let spec = format!(r#"{{"name": "bench", "axes": {axes}}}"#);
    Plan::from_str(&spec, "bench.json", 1_000_000).unwrap()
}

fn grid(n: u64) -> Plan {
    plan(&format!(
        r#"{{"L": {{"from": 6, "to": 12, "count": {n}}}, "d": {{"from": 2.6, "to": 4.6, "count": {n}}}}}"#
    ))
}

/// Keeps the rows' count and nothing else: the batch is timed, not the writer.
struct Count(usize);

impl Sink for Count {
    fn write(&mut self, rows: &[Row]) -> std::io::Result<()> {
        self.0 += rows.len();
        Ok(())
    }
}

fn bench(c: &mut Criterion) {
    let tmp = tempfile::tempdir().unwrap();
    for (n, threads) in [(41, 1), (41, 2)] {
        let plan = grid(n);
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
    // k designs across Figure 14's range of d at Table 1's L = 8, run as one batch, as a sweep's
    // chunk is; the throughput criterion prints is simulations per second.
    let one = pool(1).unwrap();
    let mut group = c.benchmark_group("batch");
    for k in [1u64, 4, 64] {
        let plan = if k == 1 {
            plan(r#"{"d": {"values": [3.2]}}"#)
        } else {
            plan(&format!(
                r#"{{"d": {{"from": 2.6, "to": 4.6, "count": {k}}}}}"#
            ))
        };
        let range = 0..k;
        group.throughput(Throughput::Elements(k));
        group.bench_function(format!("designs={k}"), |b| {
            b.iter(|| {
                let mut sink = Count(0);
                run(&plan, range.clone(), &Engine, &one, &mut sink, |_| ()).unwrap();
                assert_eq!(sink.0 as u64, k);
            })
        });
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().without_plots().sample_size(10).measurement_time(std::time::Duration::from_secs(5));
    targets = bench
}
criterion_main!(benches);
