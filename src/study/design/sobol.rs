//! A Sobol sensitivity study's runs: Saltelli's scheme on an Owen-scrambled Sobol sequence
//! (`sobol_burley`). Base sample j gives the rows A_j, AB_j^(1..D) (A with column i from B),
//! BA_j^(1..D) when second-order indices are asked for, and B_j, with A_j the sequence's
//! dimensions 0..D at index j and B_j its dimensions D..2D. Each uniform sits at the centre of
//! its 2⁻²⁴ cell and goes through the parameter's inverse CDF, as a sampling study's do.

use super::sampling::{Uncertain, check_uncertain, quantiles};

/// Most base samples of a Sobol study (the sequence's length in `sobol_burley`).
pub const MAX_SOBOL_BASE: u64 = 1 << 16;
/// Most uncertain parameters of a Sobol study (A and B take two of the sequence's 256
/// dimensions each).
pub const MAX_SOBOL_PARAMETERS: usize = 128;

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

/// The rows of a Sobol study at every design point. Built by [`Sobol::new`] only.
#[derive(Debug, Clone, PartialEq)]
pub struct Sobol {
    base: u64,
    seed: u64,
    uncertain: Vec<Uncertain>,
    second_order: bool,
}

impl Sobol {
    /// A study of `base` (N) base samples: N (D + 2) rows per design, N (2D + 2) with
    /// second-order indices; or why not (N a power of two from 2 to [`MAX_SOBOL_BASE`], with
    /// the nearest valid counts; at most [`MAX_SOBOL_PARAMETERS`] parameters).
    pub fn new(
        base: u64,
        seed: u64,
        uncertain: Vec<Uncertain>,
        second_order: bool,
    ) -> Result<Self, String> {
        if !(base.is_power_of_two() && (2..=MAX_SOBOL_BASE).contains(&base)) {
            let lo = if base < 2 {
                2
            } else {
                (base.next_power_of_two() / 2).max(2)
            };
            let hi = base.max(2).next_power_of_two().min(MAX_SOBOL_BASE);
            let nearest = if lo == hi || base > MAX_SOBOL_BASE {
                format!("{}", lo.min(MAX_SOBOL_BASE))
            } else {
                format!("{lo} or {hi}")
            };
            return Err(format!(
                "{base}: a Sobol study's base sample count must be a power of two from 2 to \
                 {MAX_SOBOL_BASE} (the scrambled sequence's balance needs it); nearest: {nearest}"
            ));
        }
        if uncertain.len() > MAX_SOBOL_PARAMETERS {
            return Err(format!(
                "a Sobol study takes at most {MAX_SOBOL_PARAMETERS} uncertain parameters"
            ));
        }
        check_uncertain(&uncertain)?;
        Ok(Sobol {
            base,
            seed,
            uncertain,
            second_order,
        })
    }

    /// Base samples N.
    pub fn base(&self) -> u64 {
        self.base
    }

    /// The study's seed.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// The uncertain parameters, in spec order.
    pub fn uncertain(&self) -> &[Uncertain] {
        &self.uncertain
    }

    /// Whether the BA rows (second-order indices) are run.
    pub fn second_order(&self) -> bool {
        self.second_order
    }

    /// Rows per base sample: D + 2, or 2D + 2 with second order.
    pub fn block_len(&self) -> u64 {
        let d = self.uncertain.len() as u64;
        if self.second_order { 2 * d + 2 } else { d + 2 }
    }

    /// Rows at every design point: N block_len.
    pub fn count(&self) -> u64 {
        self.base * self.block_len()
    }

    /// Row i: its base sample and its block (A, AB_i, BA_i or B).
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
    fn unit(&self, j: u64, dim: usize) -> (f64, u64) {
        // sobol_burley scrambles with a 32-bit seed: the study's seed folded to 32 bits.
        let seed = (self.seed ^ (self.seed >> 32)) as u32;
        let x = sobol_burley::sample(j as u32, dim as u32, seed) as f64;
        let cell = (x * (1u64 << 24) as f64).floor();
        ((cell + 0.5) / (1u64 << 24) as f64, (cell as u64) << 11)
    }

    /// The uniforms of row `i` and the raw draws they came from.
    pub fn uniforms(&self, i: u64) -> Vec<(f64, u64)> {
        let (j, block) = self.block(i);
        let d = self.uncertain.len();
        let from_b = |v: usize| match block {
            Block::A => false,
            Block::B => true,
            Block::AB(c) => v == c,
            Block::BA(c) => v != c,
        };
        (0..d)
            .map(|v| self.unit(j, if from_b(v) { d + v } else { v }))
            .collect()
    }

    /// Row `i`'s values, in the order of `uncertain`.
    pub fn values(&self, i: u64) -> Vec<f64> {
        quantiles(&self.uncertain, self.uniforms(i))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::ParamRef;
    use crate::study::design::sampling::Distribution;

    /// The rows follow Saltelli's layout: AB_i takes column i from B and the rest from A.
    #[test]
    fn rows_mix_a_and_b_as_saltelli_lays_them_out() {
        let u = ["L", "d", "m"]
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
        let s = Sobol::new(8, 1, u, false).unwrap();
        assert_eq!((s.block_len(), s.count()), (5, 40));
        let row = |i| s.values(i);
        let (a, b) = (row(10), row(14));
        assert_eq!(s.block(10), (2, Block::A));
        assert_eq!(s.block(14), (2, Block::B));
        let ab1 = row(12);
        assert_eq!(s.block(12), (2, Block::AB(1)));
        assert_eq!((ab1[0], ab1[1], ab1[2]), (a[0], b[1], a[2]));
        assert!(a.iter().zip(&b).all(|(x, y)| x != y));
    }

    #[test]
    fn a_base_count_off_a_power_of_two_names_the_nearest() {
        let u = vec![(ParamRef::new("L").unwrap(), Distribution::PerSample)];
        let e = Sobol::new(1000, 1, u.clone(), false).unwrap_err();
        assert!(e.contains("nearest: 512 or 1024"), "{e}");
        assert!(
            Sobol::new(1, 1, u, false)
                .unwrap_err()
                .contains("nearest: 2")
        );
    }
}
