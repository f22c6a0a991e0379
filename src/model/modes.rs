//! The simply supported beam's modes, φ_i(x) = sin(k_i x) with k_i = iπ/L. Shapes at a point are
//! built from one sin/cos pair by the angle-addition recurrence, so evaluating N modes costs one
//! transcendental call instead of 2N.

use super::Params;

/// Modes are stored in groups of this many, padded with inert zero modes, so that every
/// per-mode loop runs over whole groups and compiles to SIMD.
pub const LANES: usize = 2;

/// One group of [`LANES`] modes' values, as a SIMD vector. Only lane-wise +, −, × are used (never
/// fused multiply-add), so results are bit-identical on every x86-64 and ARM CPU.
pub type Lanes = wide::f64x2;

/// Wavenumbers and circular frequencies of the first N modes (padded to a multiple of
/// [`LANES`] with k = ω = 0).
#[derive(Debug, Clone, PartialEq)]
pub struct Modes {
    /// k_i = iπ/L, 1/m.
    pub k: Vec<f64>,
    /// k_i², 1/m².
    pub k2: Vec<f64>,
    /// ω_i = k_i² sqrt(EI/ρA), rad/s.
    pub omega: Vec<f64>,
    /// k in groups of [`LANES`].
    pub k_groups: Vec<Lanes>,
    /// k² in groups of [`LANES`].
    pub k2_groups: Vec<Lanes>,
    /// 1 for the real modes of the last group, 0 for its padding.
    tail_mask: Lanes,
    base: f64,
    n: usize,
}

impl Modes {
    /// The first `p.n` modes of the guideway `p`.
    pub fn new(p: &Params) -> Self {
        let base = std::f64::consts::PI / p.l;
        let padded = p.n.div_ceil(LANES) * LANES;
        let k: Vec<f64> = (1..=padded)
            .map(|i| if i <= p.n { i as f64 * base } else { 0.0 })
            .collect();
        let k2: Vec<f64> = k.iter().map(|k| k * k).collect();
        let c = (p.ei / p.rho_a).sqrt();
        let omega = k2.iter().map(|k2| k2 * c).collect();
        let groups = |v: &[f64]| {
            v.as_chunks::<LANES>()
                .0
                .iter()
                .map(|g| Lanes::new(*g))
                .collect()
        };
        let tail = p.n.div_ceil(LANES) * LANES - p.n;
        let tail_mask = Lanes::new(std::array::from_fn(|l| {
            if l < LANES - tail { 1.0 } else { 0.0 }
        }));
        Modes {
            k_groups: groups(&k),
            k2_groups: groups(&k2),
            tail_mask,
            k,
            k2,
            omega,
            base,
            n: p.n,
        }
    }

    /// Number of modes N.
    pub fn len(&self) -> usize {
        self.n
    }

    /// Always false: a guideway has at least one mode.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// Length of the per-mode arrays: N rounded up to a multiple of [`LANES`].
    pub fn padded(&self) -> usize {
        self.k.len()
    }

    /// The shapes at the two shoes at once, x and x + d, where `offset` is (sin, cos) of π d/L:
    /// one sin/cos call for both. Modes advance four at a time by the angle-addition formula for
    /// 4πx/L, so the recurrence runs in four independent lanes; padding modes get zero shapes.
    #[inline]
    pub fn shapes_pair(&self, x: f64, offset: (f64, f64), out: &mut ShoeShapes) {
        let (sa, ca) = (self.base * x).sin_cos();
        self.shapes_pair_at(x, (sa, ca), offset, out);
    }

    /// [`Modes::shapes_pair`] for a position x close to that of `near` (shapes already
    /// evaluated): sin/cos of πx/L come from `near`'s by a rotation through the small angle
    /// between them (its sine and cosine by their Taylor series, exact to round-off below 0.05
    /// rad), which saves the one transcendental call.
    #[inline]
    pub fn shapes_pair_near(
        &self,
        x: f64,
        offset: (f64, f64),
        near: &ShoeShapes,
        out: &mut ShoeShapes,
    ) {
        let delta = self.base * (x - near.x);
        if delta.is_nan() || delta.abs() >= 0.05 {
            return self.shapes_pair(x, offset, out);
        }
        // Horner forms of the Taylor series, with the reciprocals as constants (no divisions).
        const S: [f64; 4] = [1.0 / 6.0, 1.0 / 20.0, 1.0 / 42.0, 1.0 / 72.0];
        const C: [f64; 5] = [1.0 / 2.0, 1.0 / 12.0, 1.0 / 30.0, 1.0 / 56.0, 1.0 / 90.0];
        let d2 = delta * delta;
        let sd =
            delta * (1.0 - d2 * S[0] * (1.0 - d2 * S[1] * (1.0 - d2 * S[2] * (1.0 - d2 * S[3]))));
        let cd = 1.0
            - d2 * C[0]
                * (1.0 - d2 * C[1] * (1.0 - d2 * C[2] * (1.0 - d2 * C[3] * (1.0 - d2 * C[4]))));
        let (s0, c0) = near.sc;
        self.shapes_pair_at(x, (s0 * cd + c0 * sd, c0 * cd - s0 * sd), offset, out);
    }

    #[inline]
    fn shapes_pair_at(
        &self,
        x: f64,
        (sa, ca): (f64, f64),
        offset: (f64, f64),
        out: &mut ShoeShapes,
    ) {
        out.x = x;
        out.sc = (sa, ca);
        let (so, co) = offset;
        let start = [(sa, ca), (sa * co + ca * so, ca * co - sa * so)];
        // Modes 1..=LANES of each shoe by single-angle steps, then whole groups by LANES·θ
        // steps, both shoes in one loop (two independent recurrences).
        let first = start.map(|(s1, c1)| {
            let (mut sl, mut cl) = ([s1; LANES], [c1; LANES]);
            for l in 1..LANES {
                sl[l] = sl[l - 1] * c1 + cl[l - 1] * s1;
                cl[l] = cl[l - 1] * c1 - sl[l - 1] * s1;
            }
            (sl, cl)
        });
        let step = first.map(|(sl, cl)| (Lanes::splat(sl[LANES - 1]), Lanes::splat(cl[LANES - 1])));
        let [(mut s0, mut c0), (mut s1, mut c1)] =
            first.map(|(sl, cl)| (Lanes::new(sl), Lanes::new(cl)));
        let [(sg0, cg0), (sg1, cg1)] = step;
        for (g, k) in out.groups.iter_mut().zip(&self.k_groups) {
            g.s = [s0, s1];
            g.kc = [*k * c0, *k * c1];
            (s0, c0) = (s0 * cg0 + c0 * sg0, c0 * cg0 - s0 * sg0);
            (s1, c1) = (s1 * cg1 + c1 * sg1, c1 * cg1 - s1 * sg1);
        }
        // Padding modes carry no shape (their k, hence their slope, is already zero).
        if let Some(last) = out.groups.last_mut() {
            for col in 0..2 {
                last.s[col] *= self.tail_mask;
            }
        }
    }

    /// (sin, cos) of π d/L, the phase between the shoes' shapes.
    pub fn offset(&self, d: f64) -> (f64, f64) {
        (self.base * d).sin_cos()
    }

    /// Fills `s[i] = sin(k_i x)` and `kc[i] = k_i cos(k_i x)` (the slope φ_i′(x)).
    #[inline]
    pub fn shapes(&self, x: f64, s: &mut [f64], kc: &mut [f64]) {
        let (s1, c1) = (self.base * x).sin_cos();
        let (mut si, mut ci) = (s1, c1);
        for i in 0..self.n {
            s[i] = si;
            kc[i] = self.k[i] * ci;
            let next = si * c1 + ci * s1;
            ci = ci * c1 - si * s1;
            si = next;
        }
    }
}

/// Mode shapes φ and slopes φ′ of one group of [`LANES`] modes under both shoes.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ShapeGroup {
    /// sin(k_i x) under shoe 0 (rear) and 1 (front).
    pub s: [Lanes; 2],
    /// k_i cos(k_i x) under each shoe.
    pub kc: [Lanes; 2],
}

/// Mode shapes and slopes under the two shoes, in groups of [`LANES`] modes.
#[derive(Debug, Clone)]
pub struct ShoeShapes {
    /// The groups, mode i in `groups[i / LANES]`, lane `i % LANES`.
    pub groups: Vec<ShapeGroup>,
    /// Rear-shoe position the shapes were evaluated at, m (NaN before the first evaluation).
    pub x: f64,
    /// (sin, cos) of πx/L.
    pub sc: (f64, f64),
}

impl ShoeShapes {
    /// Storage for N modes (padded).
    pub fn new(n: usize) -> Self {
        ShoeShapes {
            groups: vec![ShapeGroup::default(); n.div_ceil(LANES)],
            x: f64::NAN,
            sc: (0.0, 1.0),
        }
    }

    /// φ_i under shoe `col` (0-based mode i).
    pub fn s(&self, col: usize, i: usize) -> f64 {
        self.groups[i / LANES].s[col].as_array()[i % LANES]
    }

    /// φ_i′ under shoe `col`.
    pub fn kc(&self, col: usize, i: usize) -> f64 {
        self.groups[i / LANES].kc[col].as_array()[i % LANES]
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
    fn pair_matches_single() {
        for n in [1, 7, 60, 61] {
            let p = Params {
                n,
                ..Params::default()
            };
            let m = Modes::new(&p);
            let mut pair = ShoeShapes::new(n);
            let (mut s, mut kc) = (vec![0.0; n], vec![0.0; n]);
            m.shapes_pair(2.2, m.offset(3.7), &mut pair);
            for (col, x) in [2.2, 5.9].into_iter().enumerate() {
                m.shapes(x, &mut s, &mut kc);
                for i in 0..n {
                    assert!((pair.s(col, i) - s[i]).abs() < 1e-12);
                    assert!((pair.kc(col, i) - kc[i]).abs() < 1e-12 * m.k[i]);
                }
                for i in n..m.padded() {
                    assert_eq!((pair.s(col, i), pair.kc(col, i)), (0.0, 0.0));
                }
            }
        }
    }

    #[test]
    fn rotation_from_a_near_position_matches_direct_evaluation() {
        let p = Params {
            n: 30,
            ..Params::default()
        };
        let m = Modes::new(&p);
        let (mut near, mut a, mut b) = (
            ShoeShapes::new(30),
            ShoeShapes::new(30),
            ShoeShapes::new(30),
        );
        for (x0, x) in [
            (2.0, 2.003),
            (5.0, 4.9),
            (0.1, 0.1),
            (7.0, 7.0 + 0.9 * 0.05 * 8.0 / std::f64::consts::PI),
        ] {
            m.shapes_pair(x0, m.offset(3.7), &mut near);
            m.shapes_pair_near(x, m.offset(3.7), &near, &mut a);
            m.shapes_pair(x, m.offset(3.7), &mut b);
            for i in 0..30 {
                for col in 0..2 {
                    assert!(
                        (a.s(col, i) - b.s(col, i)).abs() < 1e-13,
                        "x0={x0} x={x} i={i}"
                    );
                    assert!((a.kc(col, i) - b.kc(col, i)).abs() < 1e-13 * m.k[i]);
                }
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
