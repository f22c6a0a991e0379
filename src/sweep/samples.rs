//! Sampling studies: uncertain parameters with distributions, and samples drawn as a pure
//! function of (seed, sample index, spec). Sample i's values never depend on threads, shards,
//! resume or the machine: its uniforms come from its own ChaCha8 stream (`seed_from_u64(seed)`,
//! `set_stream(i)`), and Latin-hypercube strata from per-variable permutations drawn once from
//! streams of their own. Values are the distributions' inverse CDFs (statrs) at those uniforms,
//! so Monte Carlo and Latin-hypercube points map onto any distribution alike. A Sobol
//! sensitivity study lays out Saltelli's scheme on an Owen-scrambled Sobol sequence
//! (`sobol_burley`): base sample j gives the rows A_j, AB_j^(1..D) (A with column i from B),
//! BA_j^(1..D) when second-order indices are asked for, and B_j, with A_j the sequence's
//! dimensions 0..D at index j and B_j its dimensions D..2D.

use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::{RngCore, SeedableRng};
use serde::{Deserialize, Serialize};
use statrs::distribution::{ContinuousCDF, LogNormal, Normal, Triangular, Uniform};
use std::sync::OnceLock;

/// An uncertain parameter's distribution, validated.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", deny_unknown_fields)]
pub enum Distribution {
    /// Normal, mean and standard deviation.
    Normal { mean: f64, sd: f64 },
    /// Normal restricted to [low, high].
    TruncatedNormal {
        mean: f64,
        sd: f64,
        low: f64,
        high: f64,
    },
    /// Uniform on [low, high].
    Uniform { low: f64, high: f64 },
    /// Triangular on [low, high] peaking at mode.
    Triangular { low: f64, mode: f64, high: f64 },
    /// Lognormal with the given median and log-space standard deviation.
    Lognormal { median: f64, sigma: f64 },
    /// An integer seed of its own for every sample (e.g. `rail_seed`).
    PerSample,
}

impl Distribution {
    /// Why the distribution's own fields are not valid, if they are not.
    pub fn check(&self) -> Result<(), String> {
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        match *self {
            Distribution::Normal { mean, sd } if !(finite(&[mean, sd]) && sd > 0.0) => Err(
                format!("normal: expected a finite mean and sd > 0, got mean {mean}, sd {sd}"),
            ),
            Distribution::TruncatedNormal {
                mean,
                sd,
                low,
                high,
            } if !(finite(&[mean, sd, low, high]) && sd > 0.0 && low < high) => Err(format!(
                "truncated-normal: expected sd > 0 and low < high, got sd {sd}, low {low}, high {high}"
            )),
            Distribution::Uniform { low, high } if !(finite(&[low, high]) && low < high) => {
                Err(format!("uniform: expected low < high, got {low}, {high}"))
            }
            Distribution::Triangular { low, mode, high }
                if !(finite(&[low, mode, high]) && low < high && low <= mode && mode <= high) =>
            {
                Err(format!(
                    "triangular: expected low <= mode <= high and low < high, got {low}, {mode}, {high}"
                ))
            }
            Distribution::Lognormal { median, sigma }
                if !(finite(&[median, sigma]) && median > 0.0 && sigma > 0.0) =>
            {
                Err(format!(
                    "lognormal: expected median > 0 and sigma > 0, got {median}, {sigma}"
                ))
            }
            _ => Ok(()),
        }
    }

    /// The value at probability u in (0, 1) (the inverse CDF). `PerSample` takes the raw draw.
    pub fn quantile(&self, u: f64, raw: u64) -> f64 {
        // The fields were checked: the constructors cannot fail.
        match *self {
            Distribution::Normal { mean, sd } => {
                Normal::new(mean, sd).expect("checked").inverse_cdf(u)
            }
            Distribution::TruncatedNormal {
                mean,
                sd,
                low,
                high,
            } => {
                let n = Normal::new(mean, sd).expect("checked");
                let (a, b) = (n.cdf(low), n.cdf(high));
                n.inverse_cdf(a + u * (b - a)).clamp(low, high)
            }
            Distribution::Uniform { low, high } => {
                Uniform::new(low, high).expect("checked").inverse_cdf(u)
            }
            Distribution::Triangular { low, mode, high } => Triangular::new(low, high, mode)
                .expect("checked")
                .inverse_cdf(u),
            Distribution::Lognormal { median, sigma } => LogNormal::new(median.ln(), sigma)
                .expect("checked")
                .inverse_cdf(u),
            Distribution::PerSample => (raw >> 11) as f64,
        }
    }

    /// The CDF (for tests and checks); `PerSample` has none.
    pub fn cdf(&self, x: f64) -> Option<f64> {
        Some(match *self {
            Distribution::Normal { mean, sd } => Normal::new(mean, sd).ok()?.cdf(x),
            Distribution::TruncatedNormal {
                mean,
                sd,
                low,
                high,
            } => {
                let n = Normal::new(mean, sd).ok()?;
                let (a, b) = (n.cdf(low), n.cdf(high));
                ((n.cdf(x) - a) / (b - a)).clamp(0.0, 1.0)
            }
            Distribution::Uniform { low, high } => Uniform::new(low, high).ok()?.cdf(x),
            Distribution::Triangular { low, mode, high } => {
                Triangular::new(low, high, mode).ok()?.cdf(x)
            }
            Distribution::Lognormal { median, sigma } => {
                LogNormal::new(median.ln(), sigma).ok()?.cdf(x)
            }
            Distribution::PerSample => return None,
        })
    }
}

/// How samples are drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// Independent uniforms per sample.
    MonteCarlo,
    /// Each of `count` equal-probability strata of every variable holds exactly one sample.
    LatinHypercube,
    /// Saltelli's scheme on a scrambled Sobol sequence, for variance-based sensitivity.
    Sobol,
}

/// Most base samples of a Sobol study (the sequence's length in `sobol_burley`).
pub const MAX_SOBOL_BASE: u64 = 1 << 16;
/// Most uncertain parameters of a Sobol study (A and B take two of the sequence's 256
/// dimensions each).
pub const MAX_SOBOL_PARAMETERS: usize = 128;

/// A sampling plan: the uncertain parameters and how many samples of them, from which seed.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Sampling {
    /// Monte Carlo or Latin hypercube.
    pub method: Method,
    /// Samples at every design point.
    pub count: u64,
    /// The study's seed.
    pub seed: u64,
    /// The uncertain parameters, in spec order.
    pub uncertain: Vec<(String, Distribution)>,
    /// A Sobol study's base samples N (its rows per design are N (D + 2), or N (2D + 2)).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub base: u64,
    /// A Sobol study's second-order indices: the BA rows are run too.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub second_order: bool,
    /// Latin-hypercube strata: per variable, the stratum of each sample (drawn once).
    #[serde(skip)]
    strata: OnceLock<Vec<Vec<u32>>>,
}

fn is_zero(x: &u64) -> bool {
    *x == 0
}

impl PartialEq for Sampling {
    fn eq(&self, o: &Self) -> bool {
        (
            self.method,
            self.count,
            self.seed,
            &self.uncertain,
            self.base,
            self.second_order,
        ) == (
            o.method,
            o.count,
            o.seed,
            &o.uncertain,
            o.base,
            o.second_order,
        )
    }
}

/// Which of Saltelli's matrices a row of a Sobol study comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Block {
    /// A.
    A,
    /// A with column i from B.
    AB(usize),
    /// B with column i from A (second order only).
    BA(usize),
    /// B.
    B,
}

/// Most samples per design point.
pub const MAX_SAMPLES: u64 = 1 << 31;

impl Sampling {
    /// A plan of `count` samples.
    pub fn new(
        method: Method,
        count: u64,
        seed: u64,
        uncertain: Vec<(String, Distribution)>,
    ) -> Self {
        Sampling {
            method,
            count,
            seed,
            uncertain,
            base: 0,
            second_order: false,
            strata: OnceLock::new(),
        }
    }

    /// A Sobol study of `base` (N) base samples: N (D + 2) rows per design, N (2D + 2) with
    /// second-order indices.
    pub fn sobol(
        base: u64,
        seed: u64,
        uncertain: Vec<(String, Distribution)>,
        second_order: bool,
    ) -> Self {
        let d = uncertain.len() as u64;
        let rows = if second_order { 2 * d + 2 } else { d + 2 };
        Sampling {
            base,
            second_order,
            ..Sampling::new(Method::Sobol, base * rows, seed, uncertain)
        }
    }

    /// Rows per base sample of a Sobol study: D + 2, or 2D + 2 with second order.
    pub fn block_len(&self) -> u64 {
        let d = self.uncertain.len() as u64;
        if self.second_order { 2 * d + 2 } else { d + 2 }
    }

    /// A Sobol study's row i: its base sample and its block (A, AB_i, BA_i or B).
    pub fn block(&self, i: u64) -> (u64, Block) {
        let (d, len) = (self.uncertain.len(), self.block_len());
        let (j, k) = (i / len, (i % len) as usize);
        let block = match k {
            0 => Block::A,
            k if k == len as usize - 1 => Block::B,
            k if k <= d => Block::AB(k - 1),
            k => Block::BA(k - 1 - d),
        };
        (j, block)
    }

    /// The uniform of dimension `dim` of the scrambled Sobol sequence at index j, centred in
    /// its 2⁻²⁴ cell (so never 0 or 1), with the cell as the raw draw.
    fn sobol_unit(&self, j: u64, dim: usize) -> (f64, u64) {
        // sobol_burley scrambles with a 32-bit seed: the study's seed folded to 32 bits.
        let seed = (self.seed ^ (self.seed >> 32)) as u32;
        let x = sobol_burley::sample(j as u32, dim as u32, seed) as f64;
        let cell = (x * (1u64 << 24) as f64).floor();
        ((cell + 0.5) / (1u64 << 24) as f64, (cell as u64) << 11)
    }

    /// The uniform in (0, 1) of a 64-bit draw: its top 53 bits, centred in their cell.
    fn unit(raw: u64) -> f64 {
        ((raw >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    /// The strata of every variable: a permutation of 0..count each, Fisher–Yates on a stream
    /// of its own (stream 2⁶³ + variable, apart from every sample's).
    fn strata(&self) -> &Vec<Vec<u32>> {
        self.strata.get_or_init(|| {
            (0..self.uncertain.len())
                .map(|v| {
                    let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
                    rng.set_stream((1u64 << 63) + v as u64);
                    let mut p: Vec<u32> = (0..self.count as u32).collect();
                    for i in (1..p.len()).rev() {
                        let j = (rng.next_u64() % (i as u64 + 1)) as usize;
                        p.swap(i, j);
                    }
                    p
                })
                .collect()
        })
    }

    /// The uniforms of sample `i` (one per uncertain parameter) and the raw draws they came
    /// from (what a per-sample seed takes).
    pub fn uniforms(&self, i: u64) -> Vec<(f64, u64)> {
        if self.method == Method::Sobol {
            let (j, block) = self.block(i);
            let d = self.uncertain.len();
            let from_b = |v: usize| match block {
                Block::A => false,
                Block::B => true,
                Block::AB(c) => v == c,
                Block::BA(c) => v != c,
            };
            return (0..d)
                .map(|v| self.sobol_unit(j, if from_b(v) { d + v } else { v }))
                .collect();
        }
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        rng.set_stream(i);
        (0..self.uncertain.len())
            .map(|v| {
                let raw = rng.next_u64();
                let u = match self.method {
                    Method::MonteCarlo => Self::unit(raw),
                    Method::LatinHypercube => {
                        (self.strata()[v][i as usize] as f64 + Self::unit(raw)) / self.count as f64
                    }
                    Method::Sobol => unreachable!("drawn above"),
                };
                (u, raw)
            })
            .collect()
    }

    /// Sample `i`'s values, in the order of `uncertain`.
    pub fn values(&self, i: u64) -> Vec<f64> {
        self.uniforms(i)
            .into_iter()
            .zip(&self.uncertain)
            .map(|((u, raw), (_, d))| d.quantile(u, raw))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ks(mut xs: Vec<f64>, cdf: impl Fn(f64) -> f64) -> f64 {
        xs.sort_by(f64::total_cmp);
        let n = xs.len() as f64;
        xs.iter()
            .enumerate()
            .map(|(i, &x)| {
                let f = cdf(x);
                (f - i as f64 / n).abs().max(((i + 1) as f64 / n - f).abs())
            })
            .fold(0.0, f64::max)
    }

    /// Every distribution's samples pass a Kolmogorov–Smirnov test against its own CDF (at
    /// the 1 % level: D < 1.63/√n), by Monte Carlo and by Latin hypercube.
    #[test]
    fn samples_follow_their_distributions() {
        let dists = [
            Distribution::Normal {
                mean: 1.0,
                sd: 0.02,
            },
            Distribution::TruncatedNormal {
                mean: 0.0,
                sd: 1.0,
                low: -0.5,
                high: 2.0,
            },
            Distribution::Uniform {
                low: 2.45,
                high: 2.55,
            },
            Distribution::Triangular {
                low: 0.0,
                mode: 0.001,
                high: 0.003,
            },
            Distribution::Lognormal {
                median: 2.0,
                sigma: 0.3,
            },
        ];
        let n = 2000;
        for method in [Method::MonteCarlo, Method::LatinHypercube] {
            let s = Sampling::new(
                method,
                n,
                7,
                dists
                    .iter()
                    .enumerate()
                    .map(|(k, d)| (format!("v{k}"), d.clone()))
                    .collect(),
            );
            let all: Vec<Vec<f64>> = (0..n).map(|i| s.values(i)).collect();
            for (k, d) in dists.iter().enumerate() {
                let xs: Vec<f64> = all.iter().map(|v| v[k]).collect();
                let dmax = ks(xs, |x| d.cdf(x).unwrap());
                assert!(
                    dmax < 1.63 / (n as f64).sqrt(),
                    "{method:?} {d:?}: D = {dmax}"
                );
            }
        }
    }

    /// Latin hypercube: each of the count strata of every variable holds exactly one sample.
    #[test]
    fn latin_hypercube_strata_hold_one_sample_each() {
        let n = 500;
        let uncertain = (0..4)
            .map(|k| {
                (
                    format!("v{k}"),
                    Distribution::Uniform {
                        low: 0.0,
                        high: 1.0,
                    },
                )
            })
            .collect();
        let s = Sampling::new(Method::LatinHypercube, n, 11, uncertain);
        for v in 0..4 {
            let mut seen = vec![false; n as usize];
            for i in 0..n {
                let cell = (s.uniforms(i)[v].0 * n as f64) as usize;
                assert!(!seen[cell], "variable {v}: stratum {cell} twice");
                seen[cell] = true;
            }
        }
    }

    /// A sample's values are a function of (seed, index) alone.
    #[test]
    fn a_sample_depends_on_its_seed_and_index_only() {
        let u = vec![("a".to_string(), Distribution::Normal { mean: 0.0, sd: 1.0 })];
        let (a, b) = (
            Sampling::new(Method::MonteCarlo, 100, 3, u.clone()),
            Sampling::new(Method::MonteCarlo, 100, 3, u.clone()),
        );
        assert_eq!(a.values(57), b.values(57));
        assert_ne!(a.values(57), a.values(58));
        let c = Sampling::new(Method::MonteCarlo, 100, 4, u);
        assert_ne!(a.values(57), c.values(57));
        // Per-sample seeds are whole numbers below 2^53, one per sample.
        let s = Sampling::new(
            Method::MonteCarlo,
            10,
            3,
            vec![("rail_seed".into(), Distribution::PerSample)],
        );
        let seeds: Vec<f64> = (0..10).map(|i| s.values(i)[0]).collect();
        assert!(
            seeds
                .iter()
                .all(|x| x.fract() == 0.0 && *x < 9007199254740992.0)
        );
        assert_ne!(seeds[0], seeds[1]);
    }
}
