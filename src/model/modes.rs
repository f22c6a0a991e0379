//! The simply supported beam's modes, φ_i(x) = sin(k_i x) with k_i = iπ/L. Shapes at a point are
//! built from one sin/cos pair by the angle-addition recurrence, so evaluating N modes costs one
//! transcendental call instead of 2N.

use super::Params;
pub use super::lanes::{LANES, Lanes, Vector};

/// Constants of one group of [`LANES`] modes.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ModeGroup {
    /// k_i, 1/m (0 for padding).
    pub k: Lanes,
    /// k_i², 1/m².
    pub k2: Lanes,
    /// cos(k_i d) and sin(k_i d): they turn the shapes under the rear shoe into those under
    /// the front shoe, a fixed distance d ahead.
    pub cd: Lanes,
    /// sin(k_i d).
    pub sd: Lanes,
    /// 1/k_i², m² (0 for padding): the truncated modes' share of a point load's curvature.
    pub ik2: Lanes,
}

impl ModeGroup {
    /// (sin, cos) of k_i (x + d) from (sin, cos) of k_i x.
    #[inline(always)]
    pub fn ahead<V: Vector>(&self, (s, c): (V, V)) -> (V, V) {
        let (cd, sd) = (V::load(&self.cd), V::load(&self.sd));
        (s.mul_add(cd, c * sd), s.neg_mul_add(sd, c * cd))
    }
}

/// The quasi-static response of the modes above N to the shoe loads, which is what makes a
/// point load's curvature converge like 1/N in a sine series: a mode i > N is far stiffer than
/// the load's passage excites (ω_i ≫ k_i ζ̇), so it follows the loads statically, q_i =
/// 2 F φ_i(x_b)/(EI L k_i⁴), and the shoe at x_a, riding over it at ζ̇, feels
/// 4 ζ̇² F cos(k_i σ)/(EI L k_i²) with σ = x_a + x_b (docs/model.md, "Contact forces").
/// Summed over every i it has a closed form; the residual is that minus the retained sum.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Residual {
    /// 4/(EI L), 1/(N m²).
    pub scale: f64,
    /// Span L and shoe spacing d, m.
    pub l: f64,
    pub d: f64,
    /// Σ_{i ≤ N} 1/k_i² and Σ_{i ≤ N} cos(k_i d)/k_i², m².
    pub kept_same: f64,
    pub kept_apart: f64,
}

impl Residual {
    /// Σ_{i ≥ 1} cos(k_i σ)/k_i² = L²/6 − L σ/2 + σ²/4 for 0 ≤ σ ≤ 2L (k_i = iπ/L), m².
    #[inline(always)]
    pub fn full_sum(&self, sigma: f64) -> f64 {
        let l = self.l;
        l * l / 6.0 + sigma * (0.25 * sigma - 0.5 * l)
    }

    /// [`Residual::flex`] for the rear pair alone (the tip-off phase's one shoe).
    #[inline(always)]
    pub fn flex_rear(&self, x: f64, zd: f64, product: f64) -> f64 {
        self.scale * zd * zd * (self.full_sum(2.0 * x) - self.kept_same + 2.0 * product)
    }

    /// The extra shoe acceleration per newton of shoe load, m/s² per N, for the pairs
    /// (rear, rear), (rear, front), (front, front), with the rear shoe at x and speed ζ̇, given
    /// Σ_{i ≤ N} φ_i(x_a) φ_i(x_b)/k_i² for those pairs: the retained Σ cos(k_i σ)/k_i² is
    /// Σ cos(k_i (x_b − x_a))/k_i² − 2 Σ φ_i(x_a) φ_i(x_b)/k_i².
    #[inline(always)]
    pub fn flex(&self, x: f64, zd: f64, products: [f64; 3]) -> [f64; 3] {
        let f = self.scale * zd * zd;
        let sig = [2.0 * x, 2.0 * x + self.d, 2.0 * (x + self.d)];
        let apart = [self.kept_same, self.kept_apart, self.kept_same];
        std::array::from_fn(|j| f * (self.full_sum(sig[j]) - apart[j] + 2.0 * products[j]))
    }
}

/// Wavenumbers and circular frequencies of the first N modes (padded to a multiple of
/// [`LANES`] with k = ω = 0).
#[derive(Debug, Clone, PartialEq)]
pub struct Modes {
    /// k_i = iπ/L, 1/m.
    pub k: Vec<f64>,
    /// ω_i = k_i² sqrt(EI/ρA), rad/s.
    pub omega: Vec<f64>,
    /// Per-group constants.
    pub groups: Vec<ModeGroup>,
    /// 1 for the real modes of the last group, 0 for its padding.
    pub tail_mask: Lanes,
    /// What the modes left out would add to the shoes' accelerations (mode acceleration).
    pub residual: Residual,
    base: f64,
    n: usize,
}

impl Modes {
    /// The first `p.n` modes of the guideway `p`, with the shoes `p.d` apart.
    pub fn new(p: &Params) -> Self {
        Modes::with_rigidity(p, p.ei)
    }

    /// [`Modes::new`] in a plane of flexural rigidity `ei` (the shapes are the same in both
    /// planes; the frequencies and the truncated modes' flexibility follow the stiffness).
    pub fn with_rigidity(p: &Params, ei: f64) -> Self {
        let base = std::f64::consts::PI / p.l;
        let padded = p.n.div_ceil(LANES) * LANES;
        let k: Vec<f64> = (1..=padded)
            .map(|i| if i <= p.n { i as f64 * base } else { 0.0 })
            .collect();
        let k2: Vec<f64> = k.iter().map(|k| k * k).collect();
        let c = (ei / p.rho_a).sqrt();
        let omega = k2.iter().map(|k2| k2 * c).collect();
        let (sd, cd): (Vec<f64>, Vec<f64>) = k.iter().map(|k| (k * p.d).sin_cos()).unzip();
        let ik2: Vec<f64> = k2
            .iter()
            .map(|&k2| if k2 > 0.0 { 1.0 / k2 } else { 0.0 })
            .collect();
        let lanes = |v: &[f64], g: usize| Lanes::new(std::array::from_fn(|l| v[g * LANES + l]));
        let groups = (0..padded / LANES)
            .map(|g| ModeGroup {
                k: lanes(&k, g),
                k2: lanes(&k2, g),
                cd: lanes(&cd, g),
                sd: lanes(&sd, g),
                ik2: lanes(&ik2, g),
            })
            .collect();
        let tail = padded - p.n;
        let tail_mask = Lanes::new(std::array::from_fn(|l| {
            if l < LANES - tail { 1.0 } else { 0.0 }
        }));
        Modes {
            groups,
            tail_mask,
            residual: Residual {
                scale: 4.0 / (ei * p.l),
                l: p.l,
                d: p.d,
                kept_same: ik2.iter().sum(),
                kept_apart: ik2.iter().zip(&cd).map(|(w, c)| w * c).sum(),
            },
            k,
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

    /// k₁ = π/L, 1/m.
    #[inline(always)]
    pub fn k1(&self) -> f64 {
        self.base
    }

    /// The angle πx/L of the first mode at x.
    #[inline(always)]
    pub fn angle(&self, x: f64) -> f64 {
        self.base * x
    }

    /// (sin, cos) of πx/L.
    #[inline]
    pub fn sin_cos(&self, x: f64) -> (f64, f64) {
        self.angle(x).sin_cos()
    }

    /// (sin, cos) of πx/L given them at a nearby x0: a rotation through the small angle
    /// between the two by [`turn`], which saves a transcendental call; farther away (0.05 rad
    /// or more), computed directly.
    #[inline(always)]
    pub fn sin_cos_near(&self, x: f64, x0: f64, sc0: (f64, f64)) -> (f64, f64) {
        let delta = self.angle(x - x0);
        if !near(delta) {
            return self.sin_cos(x);
        }
        turn(delta, sc0, |c| c)
    }

    /// The shapes and slopes under both shoes with the rear shoe at x.
    #[inline]
    pub fn shapes_pair(&self, x: f64, out: &mut ShoeShapes) {
        out.x = x;
        let mut walk = Walk::<Lanes>::new(self.sin_cos(x));
        for (g, m) in out.groups.iter_mut().zip(&self.groups) {
            let rear = walk.advance();
            let front = m.ahead(rear);
            g.s = [rear.0, front.0];
            g.kc = [m.k * rear.1, m.k * front.1];
        }
        // Padding modes carry no shape (their k, hence their slope, is already zero).
        if let Some(last) = out.groups.last_mut() {
            for col in 0..2 {
                last.s[col] = last.s[col] * self.tail_mask;
            }
        }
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

/// Whether an angle is small enough for [`turn`]: below 0.05 rad, where its Taylor series are
/// exact to round-off.
#[inline(always)]
pub fn near(delta: f64) -> bool {
    delta.abs() < 0.05
}

/// (s0, c0) = (sin a, cos a) turned through a small angle δ: (sin(a + δ), cos(a + δ)), with
/// sin δ and cos δ from their Taylor series in Horner form (reciprocals as constants, no
/// divisions). One formula for scalars and for lanes (`k` makes a constant), so both round
/// alike.
#[inline(always)]
pub fn turn<T>(delta: T, (s0, c0): (T, T), k: impl Fn(f64) -> T) -> (T, T)
where
    T: Copy + std::ops::Add<Output = T> + std::ops::Sub<Output = T> + std::ops::Mul<Output = T>,
{
    const S: [f64; 4] = [1.0 / 6.0, 1.0 / 20.0, 1.0 / 42.0, 1.0 / 72.0];
    const C: [f64; 5] = [1.0 / 2.0, 1.0 / 12.0, 1.0 / 30.0, 1.0 / 56.0, 1.0 / 90.0];
    let one = k(1.0);
    let d2 = delta * delta;
    let term = |c: f64, rest: T| one - d2 * k(c) * rest;
    let sd = delta * term(S[0], term(S[1], term(S[2], term(S[3], one))));
    let cd = term(C[0], term(C[1], term(C[2], term(C[3], term(C[4], one)))));
    (s0 * cd + c0 * sd, c0 * cd - s0 * sd)
}

/// sin(k_i x) and cos(k_i x) of one group of modes after another, from one sin/cos pair by
/// the angle-addition formula: modes 1..=LANES by single-angle steps, then whole groups by
/// steps of LANES·πx/L, so each lane runs its own recurrence.
#[derive(Debug, Clone, Copy)]
pub struct Walk<V> {
    s: V,
    c: V,
    step_s: V,
    step_c: V,
}

impl<V: Vector> Walk<V> {
    /// Starts at the first group, given (sin, cos) of πx/L.
    #[inline(always)]
    pub fn new((s1, c1): (f64, f64)) -> Self {
        const { assert!(LANES == 4) };
        // Double angles for modes 2 and 4, one rotation for mode 3: a short chain.
        let (s2, c2) = (2.0 * s1 * c1, c1 * c1 - s1 * s1);
        let (s3, c3) = (s2 * c1 + c2 * s1, c2 * c1 - s2 * s1);
        let (s4, c4) = (2.0 * s2 * c2, c2 * c2 - s2 * s2);
        Walk {
            s: V::from_array([s1, s2, s3, s4]),
            c: V::from_array([c1, c2, c3, c4]),
            step_s: V::splat(s4),
            step_c: V::splat(c4),
        }
    }

    /// (sin, cos) for the current group, moving on to the next.
    #[inline(always)]
    pub fn advance(&mut self) -> (V, V) {
        let out = (self.s, self.c);
        (self.s, self.c) = (
            self.s.mul_add(self.step_c, self.c * self.step_s),
            self.s.neg_mul_add(self.step_s, self.c * self.step_c),
        );
        out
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
}

impl ShoeShapes {
    /// Storage for N modes (padded).
    pub fn new(n: usize) -> Self {
        ShoeShapes {
            groups: vec![ShapeGroup::default(); n.div_ceil(LANES)],
            x: f64::NAN,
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
                d: 3.7,
                ..Params::default()
            };
            let m = Modes::new(&p);
            let mut pair = ShoeShapes::new(n);
            let (mut s, mut kc) = (vec![0.0; n], vec![0.0; n]);
            m.shapes_pair(2.2, &mut pair);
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
        let m = Modes::new(&Params::default());
        for (x0, x) in [
            (2.0, 2.003),
            (5.0, 4.9),
            (0.1, 0.1),
            (7.0, 7.0 + 0.9 * 0.05 * 8.0 / std::f64::consts::PI),
            (1.0, 6.0),
        ] {
            let (s, c) = m.sin_cos_near(x, x0, m.sin_cos(x0));
            let (ws, wc) = m.sin_cos(x);
            assert!(
                (s - ws).abs() < 1e-15 && (c - wc).abs() < 1e-15,
                "x0={x0} x={x}"
            );
        }
    }

    #[test]
    fn the_residual_closed_form_is_the_fourier_series_summed() {
        let p = Params::default();
        let r = Modes::new(&p).residual;
        for sigma in [0.0, 0.3, 2.0, p.l, 1.7 * p.l, 2.0 * p.l] {
            // Σ cos(k σ)/k² summed directly to M terms: the rest is at most L²/(π² M).
            let direct: f64 = (1..=200_000)
                .map(|i| {
                    let k = i as f64 * std::f64::consts::PI / p.l;
                    (k * sigma).cos() / (k * k)
                })
                .sum();
            let full = r.full_sum(sigma);
            let tail = p.l * p.l / (std::f64::consts::PI.powi(2) * 200_000.0);
            assert!(
                (full - direct).abs() <= tail,
                "σ = {sigma}: {full} vs {direct}"
            );
        }
        // At rest nothing is felt; moving, the residual is the full sum less the N kept terms.
        assert_eq!(r.flex(1.0, 0.0, [0.0; 3]), [0.0; 3]);
        let (x, m) = (1.3, Modes::new(&p));
        let kept = |sigma: f64| -> f64 {
            m.k.iter()
                .filter(|&&k| k > 0.0)
                .map(|k| (k * sigma).cos() / (k * k))
                .sum()
        };
        let prod = |a: f64, b: f64| -> f64 {
            m.k.iter()
                .filter(|&&k| k > 0.0)
                .map(|k| (k * a).sin() * (k * b).sin() / (k * k))
                .sum()
        };
        let f = r.flex(
            x,
            10.0,
            [prod(x, x), prod(x, x + p.d), prod(x + p.d, x + p.d)],
        );
        for (j, sigma) in [2.0 * x, 2.0 * x + p.d, 2.0 * (x + p.d)]
            .into_iter()
            .enumerate()
        {
            let want = r.scale * 100.0 * (r.full_sum(sigma) - kept(sigma));
            let size = r.scale * 100.0 * p.l * p.l;
            assert!(
                (f[j] - want).abs() < 1e-13 * size,
                "{j}: {} vs {want}",
                f[j]
            );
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
