//! Variance-based sensitivity of a Sobol study: from Saltelli's rows (A, AB_i, BA_i, B per base
//! sample, see [`crate::study::design::sobol`]) the first-order index S1 (Saltelli 2010), the
//! total index ST (Jansen 1999) and, when asked, the second-order S2 (Saltelli 2002), each with
//! a 95 % bootstrap interval over the base samples; per design point and metric, from
//! results.csv alone, into sensitivity.json ([`crate::study::store::sensitivity`]).

use crate::evaluate::Status;
use crate::response::METRICS;
use crate::study::design::{Block, Kind, Sobol};
use crate::study::store::sensitivity::{DesignIndices, Index, Indices, Pair, Sensitivity};
use crate::study::store::{ResultRow, ResultsTable, TableError};
use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::{RngCore, SeedableRng};
use std::path::{Path, PathBuf};

/// Bootstrap resamples of the intervals, and their fixed seed.
pub const RESAMPLES: usize = 200;
const SEED: u64 = 0x0073_6f62_6f6c;
/// z of a two-sided 95 % interval.
const Z95: f64 = 1.959_963_984_540_054;

/// The outputs of base sample j: f(A_j), f(AB_j^i), f(BA_j^i) (second order; else empty), f(B_j).
#[derive(Debug, Clone, PartialEq)]
pub struct Base {
    pub a: f64,
    pub ab: Vec<f64>,
    pub ba: Vec<f64>,
    pub b: f64,
}

/// Point estimates (S1, ST, S2 by pair) over the base samples picked by `pick`.
fn point(bases: &[Base], pick: &[usize], d: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let n = pick.len() as f64;
    let mean = pick.iter().map(|&j| bases[j].a + bases[j].b).sum::<f64>() / (2.0 * n);
    let var = pick
        .iter()
        .map(|&j| (bases[j].a - mean).powi(2) + (bases[j].b - mean).powi(2))
        .sum::<f64>()
        / (2.0 * n);
    let avg = |f: &dyn Fn(&Base) -> f64| pick.iter().map(|&j| f(&bases[j])).sum::<f64>() / n;
    // The products are taken of outputs less their mean: the estimators' expectations do not
    // change, but a metric whose mean dwarfs its spread (a tip-off rate of 0.40 ± 0.005) no
    // longer drowns the index in the mean's noise.
    let s1: Vec<f64> = (0..d)
        .map(|i| avg(&|x| (x.b - mean) * (x.ab[i] - x.a)) / var)
        .collect();
    let st: Vec<f64> = (0..d)
        .map(|i| 0.5 * avg(&|x| (x.a - x.ab[i]).powi(2)) / var)
        .collect();
    let mut s2 = Vec::new();
    if bases.first().is_some_and(|x| !x.ba.is_empty()) {
        for i in 0..d {
            for k in i + 1..d {
                let v = avg(&|x| (x.ba[i] - mean) * (x.ab[k] - mean) - (x.a - mean) * (x.b - mean))
                    / var;
                s2.push(v - s1[i] - s1[k]);
            }
        }
    }
    (s1, st, s2)
}

/// The indices of `names` from the base samples' outputs, with 95 % bootstrap intervals
/// (resampling base samples; a fixed seed). A metric that does not vary gives None.
pub fn indices(bases: &[Base], names: &[String]) -> Indices {
    let d = names.len();
    let all: Vec<usize> = (0..bases.len()).collect();
    let (s1, st, s2) = point(bases, &all, d);
    let mut rng = ChaCha8Rng::seed_from_u64(SEED);
    let mut boot = vec![Vec::with_capacity(RESAMPLES); 2 * d + s2.len()];
    let mut pick = vec![0usize; bases.len()];
    for _ in 0..RESAMPLES {
        for p in pick.iter_mut() {
            *p = (rng.next_u64() % bases.len() as u64) as usize;
        }
        let (a, b, c) = point(bases, &pick, d);
        for (k, v) in a.into_iter().chain(b).chain(c).enumerate() {
            boot[k].push(v);
        }
    }
    let conf = |k: usize| {
        let v = &boot[k];
        let n = v.len() as f64;
        let m = v.iter().sum::<f64>() / n;
        Z95 * (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0)).sqrt()
    };
    let finite = |x: f64| x.is_finite().then_some(x);
    let parameters = names
        .iter()
        .enumerate()
        .map(|(i, name)| Index {
            name: name.clone(),
            s1: finite(s1[i]),
            s1_conf: finite(conf(i)),
            st: finite(st[i]),
            st_conf: finite(conf(d + i)),
        })
        .collect();
    let mut pairs = Vec::new();
    let mut k = 0;
    for i in 0..d {
        for j in i + 1..d {
            if k < s2.len() {
                pairs.push(Pair {
                    a: names[i].clone(),
                    b: names[j].clone(),
                    s2: finite(s2[k]),
                    s2_conf: finite(conf(2 * d + k)),
                });
            }
            k += 1;
        }
    }
    Indices {
        parameters,
        s2: pairs,
    }
}

/// Computes the indices of the Sobol study in DIR from its results.csv and writes
/// DIR/sensitivity.json; returns its path, or None for a study of another kind.
pub fn write_sensitivity(dir: &Path) -> Result<Option<PathBuf>, TableError> {
    // The header first (a study of another kind reads no rows); then one design at a time.
    let (plan, columns) = ResultsTable::header(dir)?;
    let Kind::Sobol(s) = plan.kind() else {
        return Ok(None);
    };
    let s: &Sobol = s;
    let names: Vec<String> = s.uncertain().iter().map(|(p, _)| p.to_string()).collect();
    let d = names.len();
    let metrics: Vec<&str> = METRICS
        .iter()
        .map(|m| m.name)
        .filter(|m| columns.iter().any(|c| c == m))
        .collect();
    let (per, len) = (s.count(), s.block_len() as usize);
    let mut designs = Vec::new();
    ResultsTable::for_each_design(dir, per, &mut |table| {
        let rows = &table.rows;
        let design = rows[0].index / per;
        // Base samples with every row present and ok.
        let complete: Vec<&[ResultRow]> = rows
            .chunks(len)
            .filter(|c| c.len() == len && c.iter().all(|r| r.status == Status::Ok))
            .collect();
        let dropped = s.base() - complete.len() as u64;
        let mut by_metric = std::collections::BTreeMap::new();
        for m in &metrics {
            let bases: Option<Vec<Base>> = complete
                .iter()
                .map(|c| {
                    let mut base = Base {
                        a: f64::NAN,
                        ab: vec![f64::NAN; d],
                        ba: if s.second_order() {
                            vec![f64::NAN; d]
                        } else {
                            Vec::new()
                        },
                        b: f64::NAN,
                    };
                    for r in c.iter() {
                        let v = table.value(r, m)?;
                        match s.block(r.index % per).1 {
                            Block::A => base.a = v,
                            Block::B => base.b = v,
                            Block::AB(i) => base.ab[i] = v,
                            Block::BA(i) => base.ba[i] = v,
                        }
                    }
                    Some(base)
                })
                .collect();
            if let Some(bases) = bases.filter(|b| b.len() >= 2) {
                by_metric.insert(m.to_string(), indices(&bases, &names));
            }
        }
        designs.push(DesignIndices {
            design,
            coordinates: plan
                .design_factors()
                .into_iter()
                .map(String::from)
                .zip(plan.design_coordinates(design))
                .collect(),
            used: complete.len() as u64,
            dropped,
            metrics: by_metric,
        });
        Ok(())
    })?;
    let out = Sensitivity {
        base_samples: s.base(),
        rows_per_base: s.block_len(),
        seed: s.seed(),
        second_order: s.second_order(),
        confidence: 0.95,
        resamples: RESAMPLES,
        estimators: "S1: Saltelli et al. 2010; ST: Jansen 1999; S2: Saltelli 2002; intervals: \
                     1.96 sd of the bootstrap over base samples"
            .into(),
        designs,
    };
    crate::study::store::sensitivity::write(dir, &out).map(Some)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::ParamRef;
    use crate::study::design::Distribution;

    /// Runs `f` over the Saltelli rows of a Sobol study of uniform inputs on [lo, hi].
    fn study(n: u64, lo: f64, hi: f64, d: usize, f: impl Fn(&[f64]) -> f64) -> Indices {
        // Any d parameters of the table carry the inputs: only their distributions matter.
        let params: Vec<ParamRef> = crate::model::PARAMS[..d]
            .iter()
            .map(|p| ParamRef::new(p.name).unwrap())
            .collect();
        let names: Vec<String> = params.iter().map(|p| p.to_string()).collect();
        let uncertain = params
            .iter()
            .map(|&p| (p, Distribution::Uniform { low: lo, high: hi }))
            .collect();
        let s = Sobol::new(n, 5, uncertain, true).unwrap();
        let len = s.block_len();
        let bases: Vec<Base> = (0..n)
            .map(|j| {
                let mut b = Base {
                    a: 0.0,
                    ab: vec![0.0; d],
                    ba: vec![0.0; d],
                    b: 0.0,
                };
                for k in 0..len {
                    let i = j * len + k;
                    let v = f(&s.values(i));
                    match s.block(i).1 {
                        Block::A => b.a = v,
                        Block::B => b.b = v,
                        Block::AB(c) => b.ab[c] = v,
                        Block::BA(c) => b.ba[c] = v,
                    }
                }
                b
            })
            .collect();
        indices(&bases, &names)
    }

    fn within(got: Option<f64>, conf: Option<f64>, want: f64, what: &str) {
        let (g, c) = (got.unwrap(), conf.unwrap());
        assert!((g - want).abs() <= c, "{what}: {g} ± {c}, want {want}");
    }

    /// Ishigami (a = 7, b = 0.1), inputs uniform on [−π, π]: the known indices, each within its
    /// interval at N = 4096.
    #[test]
    fn ishigami_indices_are_within_their_intervals() {
        let (a, b) = (7.0, 0.1);
        let r = study(4096, -std::f64::consts::PI, std::f64::consts::PI, 3, |x| {
            x[0].sin() + a * x[1].sin().powi(2) + b * x[2].powi(4) * x[0].sin()
        });
        for p in &r.parameters {
            eprintln!(
                "{}: S1 {:?} ± {:?}, ST {:?} ± {:?}",
                p.name, p.s1, p.s1_conf, p.st, p.st_conf
            );
        }
        let s1 = [0.3139, 0.4424, 0.0];
        let st = [0.5576, 0.4424, 0.2437];
        for (i, p) in r.parameters.iter().enumerate() {
            within(p.s1, p.s1_conf, s1[i], &format!("S1 {}", p.name));
            within(p.st, p.st_conf, st[i], &format!("ST {}", p.name));
        }
        // S2: only x1–x3 interact (0.2437); the others are 0.
        let s2 = [0.0, 0.2437, 0.0];
        for (p, want) in r.s2.iter().zip(s2) {
            within(p.s2, p.s2_conf, want, &format!("S2 {}-{}", p.a, p.b));
        }
    }

    /// A linear model y = Σ c_i x_i of independent inputs: S1 = ST = c_i² / Σ c_j².
    #[test]
    fn a_linear_model_has_its_indices() {
        let c = [1.0, 2.0, 0.5, 0.0];
        let r = study(4096, 0.0, 1.0, 4, |x| {
            x.iter().zip(c).map(|(x, c)| x * c).sum()
        });
        let total: f64 = c.iter().map(|c| c * c).sum();
        for (p, c) in r.parameters.iter().zip(c) {
            within(p.s1, p.s1_conf, c * c / total, &format!("S1 {}", p.name));
            within(p.st, p.st_conf, c * c / total, &format!("ST {}", p.name));
        }
        // No effect at all: f(A) = f(AB) exactly, so ST is 0 to the last bit.
        assert_eq!(r.parameters[3].st, Some(0.0));
    }
}
