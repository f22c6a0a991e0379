//! The dispersion summary of a sampling study: for each design point and each metric, how many
//! samples were ok, invalid or failed, their mean, spread, extremes and percentiles (linear
//! interpolation between order statistics, numpy's default), a 95 % bootstrap interval on p95
//! and p99 (a fixed bootstrap seed, so the file is reproducible; [`Bootstrap`] says which stream
//! each metric draws from), and how often a shoe's normal
//! force reverses (the `pull_off` metric). It is computed from results.csv after the samples
//! have run, one design point at a time (rows are sorted by index, a design's samples
//! consecutive).

use crate::evaluate::Status;
use crate::response::{Bootstrap, METRICS, OBJECTIVE, metric};
use crate::study::store::meta::{DesignSummary, StudySummary};
use crate::study::store::summary::{PERCENTILES, SummaryRow, SummaryWriter};
use crate::study::store::{ResultRow, ResultsTable, SUMMARY_CSV, SweepMeta, TableError};
use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::{RngCore, SeedableRng};
use rayon::prelude::*;
use std::path::{Path, PathBuf};

/// Resamples of the bootstrap intervals, and their fixed seed.
pub const BOOTSTRAP: usize = 200;
const BOOTSTRAP_SEED: u64 = 0x7469_706f_6666;

/// The q-th percentile (0–100) of sorted values, interpolating linearly between order
/// statistics at rank (n − 1) q/100 (numpy's default).
pub fn percentile(sorted: &[f64], q: f64) -> f64 {
    match sorted.len() {
        0 => f64::NAN,
        1 => sorted[0],
        n => {
            let h = (n - 1) as f64 * q / 100.0;
            let lo = (h.floor() as usize).min(n - 2);
            sorted[lo] + (h - lo as f64) * (sorted[lo + 1] - sorted[lo])
        }
    }
}

/// 95 % percentile-bootstrap intervals on the `qs` percentiles of `sorted` (ascending), from
/// the same [`BOOTSTRAP`] resamples. A resample is drawn as how many times each order statistic
/// is picked, so its percentiles are read off the cumulative counts without sorting, in one walk
/// down from the top (the ranks a p95 or p99 needs are near it).
pub fn bootstrap_intervals(sorted: &[f64], qs: &[f64], rng: &mut ChaCha8Rng) -> Vec<(f64, f64)> {
    let n = sorted.len();
    if n < 2 {
        return vec![(f64::NAN, f64::NAN); qs.len()];
    }
    // Each percentile interpolates between ranks lo and lo + 1; `wanted` holds them all,
    // highest first, and `at[r]` is the resample's value of the r-th of them.
    let spans: Vec<(usize, f64)> = qs
        .iter()
        .map(|q| {
            let h = (n - 1) as f64 * q / 100.0;
            let lo = (h.floor() as usize).min(n - 2);
            (lo, h - lo as f64)
        })
        .collect();
    let mut wanted: Vec<usize> = spans.iter().flat_map(|&(lo, _)| [lo, lo + 1]).collect();
    wanted.sort_unstable_by(|a, b| b.cmp(a));
    wanted.dedup();
    let slot = |r: usize| wanted.iter().position(|&w| w == r).unwrap_or(0);
    let slots: Vec<(usize, usize, f64)> = spans
        .iter()
        .map(|&(lo, frac)| (slot(lo), slot(lo + 1), frac))
        .collect();
    let mut at = vec![0.0; wanted.len()];
    let mut stats = vec![Vec::with_capacity(BOOTSTRAP); qs.len()];
    let mut counts = vec![0u32; n];
    for _ in 0..BOOTSTRAP {
        counts.fill(0);
        for _ in 0..n {
            counts[(rng.next_u64() % n as u64) as usize] += 1;
        }
        // Rank r's value is that of the last order statistic k (walking down) with fewer
        // than r + 1 picks below it.
        let (mut below, mut w) = (n, 0);
        for (k, &c) in counts.iter().enumerate().rev() {
            below -= c as usize;
            while w < wanted.len() && below <= wanted[w] {
                at[w] = sorted[k];
                w += 1;
            }
            if w == wanted.len() {
                break;
            }
        }
        for (&(a, b, frac), out) in slots.iter().zip(&mut stats) {
            let (a, b) = (at[a], at[b]);
            out.push(a + frac * (b - a));
        }
    }
    stats
        .into_iter()
        .map(|mut v| {
            v.sort_by(f64::total_cmp);
            (percentile(&v, 2.5), percentile(&v, 97.5))
        })
        .collect()
}

/// Whether a run's shoe pulled off the rail: its normal force reversed (the metric table's
/// definition, read from the row's columns).
fn pulled_off(table: &ResultsTable, r: &ResultRow) -> bool {
    crate::response::pulled_off(|m| table.value(r, m)) == Some(true)
}

/// Writes DIR/summary.csv for a sampling study's results, and the objective's dispersion into
/// its sweep.json; returns the summary's path.
pub fn write_summary(dir: &Path) -> Result<PathBuf, TableError> {
    // The header first; then the rows, one design point's at a time.
    let (plan, columns) = ResultsTable::header(dir)?;
    let plan = &plan;
    let per = plan.runs_per_design();
    let metrics: Vec<&str> = METRICS
        .iter()
        .map(|m| m.name)
        .filter(|m| columns.iter().any(|c| c == m))
        .collect();
    let axes = plan.design_factors();
    let mut w = SummaryWriter::create(dir, &axes)?;
    // One stream shared by the metrics that shipped before any had its own, and one per
    // metric that has (see Bootstrap); each metric's resamples start where the stream's
    // previous draws ended, so the metrics of a design can be resampled side by side.
    let streams: Vec<u64> = metrics
        .iter()
        .map(|m| match metric(m).map(|d| d.bootstrap) {
            Some(Bootstrap::Own(k)) => k,
            _ => 0,
        })
        .collect();
    let mut words: Vec<u128> = vec![0; metrics.len()];
    let mut objective = Vec::new();
    ResultsTable::for_each_design(dir, per, &mut |table| {
        let rows = &table.rows;
        let design = rows[0].index / per;
        let count = |s: Status| rows.iter().filter(|r| r.status == s).count() as u64;
        let counts = [
            count(Status::Ok),
            count(Status::Invalid),
            count(Status::Failed),
        ];
        let ok: Vec<_> = rows.iter().filter(|r| r.status == Status::Ok).collect();
        let pull_off =
            ok.iter().filter(|r| pulled_off(table, r)).count() as f64 / ok.len().max(1) as f64;
        let fields = plan.design_fields(design);
        let sorted: Vec<Vec<f64>> = metrics
            .iter()
            .map(|m| {
                let mut v: Vec<f64> = ok.iter().filter_map(|r| table.value(r, m)).collect();
                v.sort_by(f64::total_cmp);
                v
            })
            .collect();
        // Where each metric's draws start: a draw is two words of its stream, and a
        // resample draws one per value.
        let starts: Vec<u128> = sorted
            .iter()
            .zip(&streams)
            .map(|(v, &stream)| {
                let owner = streams.iter().position(|&s| s == stream).unwrap_or(0);
                let at = words[owner];
                if v.len() >= 2 {
                    words[owner] += 2 * (BOOTSTRAP * v.len()) as u128;
                }
                at
            })
            .collect();
        let intervals: Vec<Vec<(f64, f64)>> = (sorted.par_iter().zip(&starts).zip(&streams))
            .map(|((v, &at), &stream)| {
                let mut rng = ChaCha8Rng::seed_from_u64(BOOTSTRAP_SEED);
                rng.set_stream(stream);
                rng.set_word_pos(at);
                bootstrap_intervals(v, &[95.0, 99.0], &mut rng)
            })
            .collect();
        for (k, m) in metrics.iter().enumerate() {
            let v = &sorted[k];
            let n = v.len() as f64;
            let mean = v.iter().sum::<f64>() / n;
            let sd = (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
            let (p95, p99) = (intervals[k][0], intervals[k][1]);
            let pct: Vec<f64> = PERCENTILES.iter().map(|p| percentile(v, p.1)).collect();
            let mut values = vec![mean, sd, v.first().copied().unwrap_or(f64::NAN)];
            values.extend(&pct);
            values.extend([
                v.last().copied().unwrap_or(f64::NAN),
                p95.0,
                p95.1,
                p99.0,
                p99.1,
                pull_off,
            ]);
            w.write(&SummaryRow {
                design,
                fields: fields.clone(),
                metric: m.to_string(),
                counts,
                values,
            })?;
            if *m == OBJECTIVE.name {
                let some = |x: f64| x.is_finite().then_some(x);
                let at = |name: &str| {
                    PERCENTILES
                        .iter()
                        .position(|p| p.0 == name)
                        .map_or(f64::NAN, |k| pct[k])
                };
                objective.push(DesignSummary {
                    design,
                    coordinates: axes
                        .iter()
                        .map(|a| a.to_string())
                        .zip(plan.design_coordinates(design))
                        .collect(),
                    ok: counts[0],
                    invalid: counts[1],
                    failed: counts[2],
                    mean: some(mean),
                    sd: some(sd),
                    p50: some(at("p50")),
                    p95: some(at("p95")),
                    p99: some(at("p99")),
                    p99_interval: [some(p99.0), some(p99.1)],
                    pull_off_fraction: some(pull_off),
                });
            }
        }
        Ok(())
    })?;
    let path = w.finish()?;
    // sweep.json carries the objective's dispersion too.
    let store = |e: crate::study::store::StoreError| TableError::Read {
        path: dir.join(crate::study::store::SWEEP_JSON),
        message: e.to_string(),
    };
    if let Some(mut meta) = SweepMeta::read(dir).map_err(store)? {
        meta.summary = Some(StudySummary {
            file: SUMMARY_CSV.into(),
            metric: OBJECTIVE.name.into(),
            designs: objective,
        });
        meta.write(dir).map_err(store)?;
    }
    Ok(path)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// numpy.percentile(x, q) for x = [3, 1, 4, 1, 5, 9, 2, 6] (sorted 1 1 2 3 4 5 6 9).
    #[test]
    fn percentiles_interpolate_as_numpy_does() {
        let x = [1.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 9.0];
        for (q, want) in [
            (0.0, 1.0),
            (50.0, 3.5),
            (95.0, 7.95),
            (99.0, 8.79),
            (100.0, 9.0),
            (1.0, 1.0),
            (25.0, 1.75),
        ] {
            assert!(
                (percentile(&x, q) - want).abs() < 1e-12,
                "q = {q}: {}",
                percentile(&x, q)
            );
        }
        assert_eq!(percentile(&[2.0], 99.0), 2.0);
    }

    /// The bootstrap interval brackets the sample's percentile and is reproducible.
    #[test]
    fn the_bootstrap_interval_brackets_the_percentile() {
        let v: Vec<f64> = (0..500).map(|i| (i as f64 * 0.37).sin()).collect();
        let mut s = v.clone();
        s.sort_by(f64::total_cmp);
        let ci = bootstrap_intervals(&s, &[95.0, 99.0], &mut ChaCha8Rng::seed_from_u64(1));
        for (&(lo, hi), q) in ci.iter().zip([95.0, 99.0]) {
            let p = percentile(&s, q);
            assert!(lo <= p && p <= hi && lo < hi, "{lo} {p} {hi}");
        }
        assert_eq!(
            ci,
            bootstrap_intervals(&s, &[95.0, 99.0], &mut ChaCha8Rng::seed_from_u64(1))
        );
    }

    /// The first implementation, which walked up from the bottom once per rank: the one
    /// walk down must give the same bits (summary.csv files on disk depend on them).
    fn walk_up_per_rank(sorted: &[f64], qs: &[f64], rng: &mut ChaCha8Rng) -> Vec<(f64, f64)> {
        let n = sorted.len();
        let mut stats = vec![Vec::new(); qs.len()];
        let mut counts = vec![0u32; n];
        for _ in 0..BOOTSTRAP {
            counts.iter_mut().for_each(|c| *c = 0);
            for _ in 0..n {
                counts[(rng.next_u64() % n as u64) as usize] += 1;
            }
            let at = |r: usize| {
                let mut seen = 0usize;
                for (k, &c) in counts.iter().enumerate() {
                    seen += c as usize;
                    if seen > r {
                        return sorted[k];
                    }
                }
                sorted[n - 1]
            };
            for (q, out) in qs.iter().zip(&mut stats) {
                let h = (n - 1) as f64 * q / 100.0;
                let lo = (h.floor() as usize).min(n - 2);
                let (a, b) = (at(lo), at(lo + 1));
                out.push(a + (h - lo as f64) * (b - a));
            }
        }
        stats
            .into_iter()
            .map(|mut v| {
                v.sort_by(f64::total_cmp);
                (percentile(&v, 2.5), percentile(&v, 97.5))
            })
            .collect()
    }

    #[test]
    fn the_walk_down_gives_the_bits_of_the_walk_up() {
        for n in [2usize, 3, 7, 20, 101, 1000] {
            let mut s: Vec<f64> = (0..n).map(|i| ((i * 7919) % 113) as f64 * 0.5).collect();
            s.sort_by(f64::total_cmp);
            for qs in [&[95.0, 99.0][..], &[0.0, 50.0, 100.0], &[99.0, 95.0, 99.9]] {
                let got = bootstrap_intervals(&s, qs, &mut ChaCha8Rng::seed_from_u64(n as u64));
                let want = walk_up_per_rank(&s, qs, &mut ChaCha8Rng::seed_from_u64(n as u64));
                let bits = |v: &[(f64, f64)]| -> Vec<(u64, u64)> {
                    v.iter().map(|p| (p.0.to_bits(), p.1.to_bits())).collect()
                };
                assert_eq!(bits(&got), bits(&want), "n = {n}, qs = {qs:?}");
            }
        }
    }
}
