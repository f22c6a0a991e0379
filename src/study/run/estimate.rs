//! What a plan will cost and what it holds before it runs: every point validated without
//! simulating, and a run-time estimate from timing enough points, spread over the plan, for a
//! stable figure (a handful of points gave estimates that ranged over a factor of seven).

use crate::evaluate::Evaluator;
use crate::model::Launch;
use crate::study::plan::Plan;
use std::collections::BTreeMap;
use std::time::{Duration, Instant};

/// The plan's invalid points, by reason.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Invalid {
    /// How many.
    pub count: u64,
    /// Each distinct reason, with how many points give it and the first of them.
    pub reasons: BTreeMap<String, (u64, u64)>,
}

impl Plan {
    /// Validates every point as the sweep would (parameters and motion), simulating none.
    pub fn invalid_points(&self) -> Invalid {
        let mut out = Invalid::default();
        let options = self.setup().options(crate::model::Guideway::Elastic);
        for i in 0..self.points() {
            let (_, p) = self.point(i);
            if let Err(e) = Launch::new(&p, options.clone()) {
                out.count += 1;
                // The reason without the point's own numbers, so that like points group together.
                let key = e.to_string();
                let entry = out.reasons.entry(key).or_insert((0, i));
                entry.0 += 1;
            }
        }
        // Reasons naming values differ point by point: keep the five most common.
        if out.reasons.len() > 5 {
            let mut all: Vec<(String, (u64, u64))> = out.reasons.into_iter().collect();
            all.sort_by(|a, b| b.1.0.cmp(&a.1.0).then(a.1.1.cmp(&b.1.1)));
            all.truncate(5);
            out.reasons = all.into_iter().collect();
        }
        out
    }
}

/// Seconds per point: median, least and most over the points timed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PerPoint {
    /// Median, s.
    pub median: f64,
    /// Least, s.
    pub min: f64,
    /// Most, s.
    pub max: f64,
    /// Points timed.
    pub timed: usize,
}

/// Times points spread evenly over the plan, one at a time, until at least 0.25 s has been
/// spent and 9 points timed (or 200, or every point).
pub fn time_points<E: Evaluator>(plan: &Plan, eval: &E) -> PerPoint {
    let most = plan.points().min(200);
    let budget = Duration::from_millis(250);
    let start = Instant::now();
    let mut times = Vec::new();
    for j in spread(most) {
        let i = j * plan.points() / most;
        let t = Instant::now();
        plan.evaluate(i, eval);
        times.push(t.elapsed().as_secs_f64());
        if times.len() >= 9 && start.elapsed() > budget {
            break;
        }
    }
    times.sort_by(f64::total_cmp);
    PerPoint {
        median: times[times.len() / 2],
        min: times[0],
        max: times[times.len() - 1],
        timed: times.len(),
    }
}

/// Every index of 0..n once, in bit-reversed order, so that any prefix is spread over the
/// range.
fn spread(n: u64) -> Vec<u64> {
    let bits = 64 - (n.max(2) - 1).leading_zeros();
    (0..1u64 << bits)
        .map(|x| x.reverse_bits() >> (64 - bits))
        .filter(|&r| r < n)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_bit_reversed_visit_covers_every_index_once() {
        for n in [1, 2, 7, 64, 200] {
            let mut v = spread(n);
            assert_eq!(v[0], 0);
            if n > 2 {
                assert!(v[1] >= n / 2 - 1, "the second visit is far from the first");
            }
            v.sort();
            assert_eq!(v, (0..n).collect::<Vec<_>>());
        }
    }

    #[test]
    fn invalid_points_are_counted_by_reason_without_running() {
        let plan = Plan::from_str(
            r#"{"name": "v", "axes": {"L": {"values": [3, 8]}, "d": {"values": [3.5, 3.7]}}}"#,
            "v.json",
            100,
        )
        .unwrap();
        let inv = plan.invalid_points();
        assert_eq!(inv.count, 2);
        assert!(
            inv.reasons
                .keys()
                .all(|r| r.contains("front shoe would start off"))
        );
    }
}
