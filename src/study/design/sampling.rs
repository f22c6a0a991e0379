//! Sampling studies: uncertain parameters with distributions, and samples drawn as a pure
//! function of (seed, sample index, spec). Sample i's values never depend on threads, shards,
//! resume or the machine: its uniforms come from its own ChaCha8 stream (`seed_from_u64(seed)`,
//! `set_stream(i)`), and Latin-hypercube strata from per-variable permutations drawn once from
//! streams of their own. Values are the distributions' inverse CDFs (statrs) at those uniforms,
//! so Monte Carlo and Latin-hypercube points map onto any distribution alike (and so does a
//! Sobol study's, [`super::sobol`]).

use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::{RngCore, SeedableRng};
use serde::{Deserialize, Serialize};
use statrs::distribution::{ContinuousCDF, LogNormal, Normal, Triangular, Uniform};
use std::sync::OnceLock;

use crate::model::ParamRef;

/// An uncertain parameter's distribution. Read back from a sweep.json through [`Distribution::check`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", deny_unknown_fields)]
#[serde(try_from = "Unchecked")]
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

/// A distribution as written, before its fields are checked.
#[derive(Deserialize)]
#[serde(rename_all = "kebab-case", deny_unknown_fields)]
enum Unchecked {
    Normal {
        mean: f64,
        sd: f64,
    },
    TruncatedNormal {
        mean: f64,
        sd: f64,
        low: f64,
        high: f64,
    },
    Uniform {
        low: f64,
        high: f64,
    },
    Triangular {
        low: f64,
        mode: f64,
        high: f64,
    },
    Lognormal {
        median: f64,
        sigma: f64,
    },
    PerSample,
}

impl TryFrom<Unchecked> for Distribution {
    type Error = String;
    fn try_from(u: Unchecked) -> Result<Self, String> {
        let d = match u {
            Unchecked::Normal { mean, sd } => Distribution::Normal { mean, sd },
            Unchecked::TruncatedNormal {
                mean,
                sd,
                low,
                high,
            } => Distribution::TruncatedNormal {
                mean,
                sd,
                low,
                high,
            },
            Unchecked::Uniform { low, high } => Distribution::Uniform { low, high },
            Unchecked::Triangular { low, mode, high } => {
                Distribution::Triangular { low, mode, high }
            }
            Unchecked::Lognormal { median, sigma } => Distribution::Lognormal { median, sigma },
            Unchecked::PerSample => Distribution::PerSample,
        };
        d.check().map(|()| d)
    }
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
}

impl Method {
    /// Its name in words, for titles.
    pub fn title(self) -> &'static str {
        match self {
            Method::MonteCarlo => "Monte Carlo",
            Method::LatinHypercube => "Latin hypercube",
        }
    }
}

/// Most samples per design point.
pub const MAX_SAMPLES: u64 = 1 << 31;

/// One uncertain parameter and its distribution.
pub type Uncertain = (ParamRef, Distribution);

/// Why a set of uncertain parameters cannot be sampled: none, one twice, or a distribution
/// whose fields are not valid, or a per-sample seed on a real parameter.
pub fn check_uncertain(uncertain: &[Uncertain]) -> Result<(), String> {
    if uncertain.is_empty() {
        return Err("a sampling study needs at least one uncertain parameter".into());
    }
    for (k, (p, d)) in uncertain.iter().enumerate() {
        if uncertain[..k].iter().any(|(q, _)| q == p) {
            return Err(format!("`{p}` is uncertain twice"));
        }
        d.check().map_err(|m| format!("{p}: {m}"))?;
        if *d == Distribution::PerSample && p.def().kind != crate::model::Kind::Integer {
            return Err(format!(
                "\"per-sample\" draws integer seeds; `{p}` is not an integer parameter"
            ));
        }
    }
    Ok(())
}

/// Monte Carlo or Latin-hypercube samples of the uncertain parameters, `count` at every design
/// point, from `seed`. Built by [`Sampling::new`] only, so its fields are valid.
#[derive(Debug, Clone)]
pub struct Sampling {
    method: Method,
    count: u64,
    seed: u64,
    uncertain: Vec<Uncertain>,
    /// Latin-hypercube strata: per variable, the stratum of each sample (drawn once).
    strata: OnceLock<Vec<Vec<u32>>>,
}

impl PartialEq for Sampling {
    fn eq(&self, o: &Self) -> bool {
        (self.method, self.count, self.seed, &self.uncertain)
            == (o.method, o.count, o.seed, &o.uncertain)
    }
}

impl Sampling {
    /// A plan of `count` samples (1 to [`MAX_SAMPLES`]), or why not.
    pub fn new(
        method: Method,
        count: u64,
        seed: u64,
        uncertain: Vec<Uncertain>,
    ) -> Result<Self, String> {
        if !(1..=MAX_SAMPLES).contains(&count) {
            return Err(format!("{count}: expected 1 to {MAX_SAMPLES} samples"));
        }
        check_uncertain(&uncertain)?;
        Ok(Sampling {
            method,
            count,
            seed,
            uncertain,
            strata: OnceLock::new(),
        })
    }

    /// Monte Carlo or Latin hypercube.
    pub fn method(&self) -> Method {
        self.method
    }

    /// Samples at every design point.
    pub fn count(&self) -> u64 {
        self.count
    }

    /// The study's seed.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// The uncertain parameters, in spec order.
    pub fn uncertain(&self) -> &[Uncertain] {
        &self.uncertain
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
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        rng.set_stream(i);
        (0..self.uncertain.len())
            .map(|v| {
                let raw = rng.next_u64();
                let u = match self.method {
                    Method::MonteCarlo => unit(raw),
                    Method::LatinHypercube => {
                        (self.strata()[v][i as usize] as f64 + unit(raw)) / self.count as f64
                    }
                };
                (u, raw)
            })
            .collect()
    }

    /// Sample `i`'s values, in the order of `uncertain`.
    pub fn values(&self, i: u64) -> Vec<f64> {
        quantiles(&self.uncertain, self.uniforms(i))
    }
}

/// The uniform in (0, 1) of a 64-bit draw: its top 53 bits, centred in their cell.
fn unit(raw: u64) -> f64 {
    ((raw >> 11) as f64 + 0.5) / (1u64 << 53) as f64
}

/// The values at uniforms (and raw draws) `u` of the uncertain parameters' distributions.
pub fn quantiles(uncertain: &[Uncertain], u: Vec<(f64, u64)>) -> Vec<f64> {
    u.into_iter()
        .zip(uncertain)
        .map(|((u, raw), (_, d))| d.quantile(u, raw))
        .collect()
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
            let names = ["L", "d", "m", "J", "xi"];
            let s = Sampling::new(
                method,
                n,
                7,
                dists
                    .iter()
                    .enumerate()
                    .map(|(k, d)| (ParamRef::new(names[k]).unwrap(), d.clone()))
                    .collect(),
            )
            .unwrap();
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
        let uncertain = ["L", "d", "m", "J"]
            .iter()
            .map(|&k| {
                (
                    ParamRef::new(k).unwrap(),
                    Distribution::Uniform {
                        low: 0.0,
                        high: 1.0,
                    },
                )
            })
            .collect();
        let s = Sampling::new(Method::LatinHypercube, n, 11, uncertain).unwrap();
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
        let u = vec![(
            ParamRef::new("L").unwrap(),
            Distribution::Normal { mean: 0.0, sd: 1.0 },
        )];
        let (a, b) = (
            Sampling::new(Method::MonteCarlo, 100, 3, u.clone()).unwrap(),
            Sampling::new(Method::MonteCarlo, 100, 3, u.clone()).unwrap(),
        );
        assert_eq!(a.values(57), b.values(57));
        assert_ne!(a.values(57), a.values(58));
        let c = Sampling::new(Method::MonteCarlo, 100, 4, u).unwrap();
        assert_ne!(a.values(57), c.values(57));
        // Per-sample seeds are whole numbers below 2^53, one per sample.
        let s = Sampling::new(
            Method::MonteCarlo,
            10,
            3,
            vec![(ParamRef::new("rail_seed").unwrap(), Distribution::PerSample)],
        )
        .unwrap();
        let seeds: Vec<f64> = (0..10).map(|i| s.values(i)[0]).collect();
        assert!(
            seeds
                .iter()
                .all(|x| x.fract() == 0.0 && *x < 9007199254740992.0)
        );
        assert_ne!(seeds[0], seeds[1]);
    }
}
