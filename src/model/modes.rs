//! The simply supported beam's modes, φ_i(x) = sin(k_i x) with k_i = iπ/L. Shapes at a point are
//! built from one sin/cos pair by the angle-addition recurrence, so evaluating N modes costs one
//! transcendental call instead of 2N.

use super::Params;

/// Wavenumbers and circular frequencies of the first N modes.
#[derive(Debug, Clone, PartialEq)]
pub struct Modes {
    /// k_i = iπ/L, 1/m.
    pub k: Vec<f64>,
    /// k_i², 1/m².
    pub k2: Vec<f64>,
    /// ω_i = k_i² sqrt(EI/ρA), rad/s.
    pub omega: Vec<f64>,
    base: f64,
}

impl Modes {
    /// The first `p.n` modes of the guideway `p`.
    pub fn new(p: &Params) -> Self {
        let base = std::f64::consts::PI / p.l;
        let k: Vec<f64> = (1..=p.n).map(|i| i as f64 * base).collect();
        let k2: Vec<f64> = k.iter().map(|k| k * k).collect();
        let c = (p.ei / p.rho_a).sqrt();
        let omega = k2.iter().map(|k2| k2 * c).collect();
        Modes { k, k2, omega, base }
    }

    /// Number of modes.
    pub fn len(&self) -> usize {
        self.k.len()
    }

    /// Always false: a guideway has at least one mode.
    pub fn is_empty(&self) -> bool {
        self.k.is_empty()
    }

    /// Fills `s[i] = sin(k_i x)` and `kc[i] = k_i cos(k_i x)` (the slope φ_i′(x)).
    #[inline]
    pub fn shapes(&self, x: f64, s: &mut [f64], kc: &mut [f64]) {
        let (s1, c1) = (self.base * x).sin_cos();
        let (mut si, mut ci) = (s1, c1);
        for i in 0..self.k.len() {
            s[i] = si;
            kc[i] = self.k[i] * ci;
            let next = si * c1 + ci * s1;
            ci = ci * c1 - si * s1;
            si = next;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recurrence_matches_direct_evaluation() {
        let p = Params {
            n: 200,
            ..Params::default()
        };
        let m = Modes::new(&p);
        let (mut s, mut kc) = (vec![0.0; 200], vec![0.0; 200]);
        for x in [0.0, 0.1, 3.7, 4.3, 7.9, 8.0, 11.6] {
            m.shapes(x, &mut s, &mut kc);
            for i in 0..200 {
                assert!((s[i] - (m.k[i] * x).sin()).abs() < 1e-12, "x={x} i={i}");
                assert!((kc[i] - m.k[i] * (m.k[i] * x).cos()).abs() < 1e-12 * m.k[i]);
            }
        }
    }

    #[test]
    fn first_frequency_of_table_1() {
        let m = Modes::new(&Params::default());
        let w1 = (std::f64::consts::PI / 8.0).powi(2) * (1.2e7f64 / 150.0).sqrt();
        assert!((m.omega[0] - w1).abs() < 1e-9);
        assert!((m.omega[9] - 100.0 * w1).abs() < 1e-7);
    }
}
