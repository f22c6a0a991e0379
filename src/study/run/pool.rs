//! Runs a plan's points in parallel and hands finished rows, in grid order, to a sink. Points are
//! taken in chunks: each chunk runs on the rayon pool while the one before it is written (a
//! write between chunks would leave every core but one idle for it), so memory holds two chunks
//! and a kill loses at most those two.

use crate::evaluate::Evaluator;
pub use crate::evaluate::Row;
use crate::study::plan::Plan;
use rayon::prelude::*;

/// Receives rows in grid order, a chunk at a time.
pub trait Sink {
    /// Takes a chunk of consecutive rows; an error stops the sweep.
    fn write(&mut self, rows: &[Row]) -> std::io::Result<()>;
}

/// Points per chunk for a pool of `threads`: 512 each. A chunk ends when its slowest point does,
/// and at 64 each those ends left a core idle often enough that a 40 000-point sweep computed
/// 1.90 times as fast on 2 threads as on one; at 512, 1.92–1.95. A kill loses at most two
/// chunks, about a third of a second of simulations per thread.
pub fn chunk_size(threads: usize) -> u64 {
    (threads as u64 * 512).max(512)
}

/// Runs the grid points in `range` on `pool`, writing each finished chunk to `sink`;
/// `progress` is told how many points each chunk completed.
pub fn run<E: Evaluator, S: Sink>(
    plan: &Plan,
    range: std::ops::Range<u64>,
    eval: &E,
    pool: &rayon::ThreadPool,
    sink: &mut S,
    mut progress: impl FnMut(u64),
) -> std::io::Result<()> {
    let chunk = chunk_size(pool.current_num_threads());
    let mut start = range.start;
    // The chunk computed and not yet written.
    let mut done: Option<Vec<Row>> = None;
    loop {
        let part = (start < range.end).then(|| {
            let part = start..(start + chunk).min(range.end);
            start = part.end;
            part
        });
        if part.is_none() && done.is_none() {
            return Ok(());
        }
        // The next chunk runs on the pool while this thread writes the one before it.
        let mut rows: Option<Vec<Row>> = None;
        let written = pool.in_place_scope(|scope| {
            if let Some(part) = part {
                let rows = &mut rows;
                scope.spawn(move |_| {
                    *rows = Some(
                        part.into_par_iter()
                            .map(|i| plan.evaluate(i, eval))
                            .collect(),
                    );
                });
            }
            done.take()
                .map(|done| sink.write(&done).map(|()| done.len()))
        });
        if let Some(written) = written {
            progress(written? as u64);
        }
        done = rows;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::SimError;
    use crate::model::{Options, ParamError, Params};
    use crate::response::Summary;

    /// Answers instantly: fails on L > 9, panics on L = 7, else a summary whose metric is L·d.
    struct Mock;

    impl Evaluator for Mock {
        fn evaluate(&self, p: &Params, _: Options) -> Result<Summary, SimError> {
            if p.l > 9.0 {
                return Err(SimError::Invalid(ParamError::FrontShoeOff {
                    sum: 0.0,
                    l: p.l,
                }));
            }
            assert!(p.l != 7.0, "mock panic");
            let mut s = crate::evaluate::tiny_summary();
            s.max_pitch_rate = p.l * p.d;
            Ok(s)
        }
    }

    struct Collect(Vec<Row>);

    impl Sink for Collect {
        fn write(&mut self, rows: &[Row]) -> std::io::Result<()> {
            self.0.extend_from_slice(rows);
            Ok(())
        }
    }

    #[test]
    fn rows_come_in_grid_order_with_statuses() {
        let spec = r#"{"name": "m", "axes": {"L": {"from": 6, "to": 10, "count": 5}, "d": {"values": [3, 4]}}}"#;
        let plan = Plan::from_str(spec, "m.json", 100).unwrap();
        for threads in [1, 2] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            let mut sink = Collect(Vec::new());
            run(&plan, 0..plan.points(), &Mock, &pool, &mut sink, |_| ()).unwrap();
            let idx: Vec<u64> = sink.0.iter().map(|r| r.index).collect();
            assert_eq!(idx, (0..10).collect::<Vec<_>>());
            let status: Vec<&str> = sink.0.iter().map(|r| r.status.name()).collect();
            assert_eq!(
                status,
                [
                    "ok", "ok", "failed", "failed", "ok", "ok", "ok", "ok", "invalid", "invalid"
                ]
            );
            assert!(
                sink.0[2].reason.contains("mock panic"),
                "{}",
                sink.0[2].reason
            );
            assert_eq!(
                sink.0[5].measured.unwrap().summary.max_pitch_rate,
                8.0 * 4.0
            );
            assert_eq!(sink.0[5].coords, vec![8.0, 4.0]);
        }
    }

    #[test]
    fn chunks_bound_the_rows_in_memory() {
        let chunk = chunk_size(1);
        let n = chunk + 36;
        let spec =
            format!(r#"{{"name": "m", "axes": {{"d": {{"from": 3, "to": 4, "count": {n}}}}}}}"#);
        let plan = Plan::from_str(&spec, "m", 10_000).unwrap();
        struct Sizes(Vec<usize>);
        impl Sink for Sizes {
            fn write(&mut self, rows: &[Row]) -> std::io::Result<()> {
                self.0.push(rows.len());
                Ok(())
            }
        }
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap();
        let mut sizes = Sizes(Vec::new());
        run(&plan, 0..n, &Mock, &pool, &mut sizes, |_| ()).unwrap();
        assert_eq!(sizes.0, vec![chunk as usize, 36]);
    }
}
