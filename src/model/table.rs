//! A random running surface read back from a table. Summing its K cosines at every step would
//! cost more than the step itself, so they are summed once, at knots h = λ_min/32 apart, and
//! read back by quintic Hermite interpolation of r, r′ and r″: C², and within about 1e-6 of the
//! sum on r″ (tested in [`super::rail`]).
//!
//! Building the table is itself a cost every run with its own random rail pays (a dispersion
//! study draws a rail per sample), so the knots are summed on vectors, [`LANES`] cosines at a
//! time, on the widest copy the CPU runs; every copy adds in one fixed order, so the table has
//! the same bits on every CPU.

use super::trig::sin_cos_lanes;
use super::{LANES, Lanes, Vector};

/// The cosines a table sums, Σ a_k cos(Ω_k x + φ_k): amplitudes (m), wavenumbers (rad/m) and
/// phases (rad), one entry per cosine (whoever draws them, the table only sums them).
#[derive(Debug, Clone, Copy)]
pub(super) struct Cosines<'a> {
    pub amplitude: &'a [f64],
    pub omega: &'a [f64],
    pub phase: &'a [f64],
}

/// r, r′, r″ tabulated at equal knots over the rail, each interval's quintic kept as its six
/// coefficients; zero off the table (off the rail).
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Table {
    x0: f64,
    inv_h: f64,
    /// Per interval, r(t) = Σ c_i t^i for t = (x − x_j)/h in [0, 1]; then a row of zeros, read
    /// off the table.
    coef: Vec<[f64; 6]>,
    /// The number of intervals (the end of the table in units of h).
    end: u32,
}

/// p(t), p′(t) and p″(t)/2 of the polynomial p = Σ c_i t^i (a table's quintic, a spline's
/// cubic), by Horner's rule on it and its first two derivatives at once: each step one fused
/// multiply-add.
#[inline(always)]
pub(super) fn horner<V: Vector, const N: usize>(c: &[V; N], t: V) -> [V; 3] {
    let (mut p, mut p1, mut p2) = (c[N - 1], V::zero(), V::zero());
    for (k, &ck) in c[..N - 1].iter().enumerate().rev() {
        if k + 3 <= N {
            p2 = if k + 3 == N { p1 } else { p2.mul_add(t, p1) };
        }
        if k + 2 <= N {
            p1 = if k + 2 == N { p } else { p1.mul_add(t, p) };
        }
        p = p.mul_add(t, ck);
    }
    [p, p1, p2]
}

/// Knots between exact restarts of the phasors (their rotations' rounding grows by about 1e-16
/// per knot, so it stays near 1e-14 of the amplitudes).
const RESTART: usize = 256;

impl Table {
    /// The table of the cosines `c` over [x0, x1] with knots `h` apart.
    pub(super) fn new(c: Cosines, x0: f64, x1: f64, h: f64) -> Self {
        let n = ((x1 - x0) / h).ceil() as usize + 1;
        let knots = knots(c, x0, h, n);
        // The quintic matching value, slope and curvature at both ends of each interval.
        let mut coef: Vec<[f64; 6]> = knots
            .windows(2)
            .map(|k| {
                let (p, q) = (k[0], k[1]);
                let (d, p1, q1, p2, q2) =
                    (q[0] - p[0], h * p[1], h * q[1], h * h * p[2], h * h * q[2]);
                [
                    p[0],
                    p1,
                    0.5 * p2,
                    10.0 * d - 6.0 * p1 - 4.0 * q1 - 1.5 * p2 + 0.5 * q2,
                    -15.0 * d + 8.0 * p1 + 7.0 * q1 + 1.5 * p2 - q2,
                    6.0 * d - 3.0 * p1 - 3.0 * q1 - 0.5 * p2 + 0.5 * q2,
                ]
            })
            .collect();
        let end = u32::try_from(coef.len()).expect("a table of fewer than 2³² intervals");
        coef.push([0.0; 6]);
        Table {
            x0,
            inv_h: 1.0 / h,
            end,
            coef,
        }
    }

    /// r, r′, r″ at [`LANES`] points at once: the intervals found and their coefficients
    /// gathered lane by lane (zeros off the table: off the rail, such as the front shoe's after
    /// it has left), the quintics evaluated on vectors.
    #[inline(always)]
    pub(super) fn at_lanes<V: Vector>(&self, x: [f64; LANES]) -> [V; 3] {
        let s = V::splat;
        let u = (V::from_array(x) - s(self.x0)) * s(self.inv_h);
        let (j, t) = u.floor_within(self.end);
        let rows = j.map(|j| &self.coef[j as usize]);
        let c = V::gather6(rows);
        let [r, r1, r2] = horner(&c, t);
        let ih = s(self.inv_h);
        [r, r1 * ih, s(2.0) * r2 * ih * ih]
    }
}

/// r, r′ and r″ of the cosines at the knots x0 + j h, j < n.
fn knots(c: Cosines, x0: f64, h: f64, n: usize) -> Vec<[f64; 3]> {
    #[cfg(target_arch = "x86_64")]
    if super::lanes::avx2_fma() {
        // SAFETY: the CPU has just been checked to support AVX2 and FMA.
        return unsafe { knots_avx2(c, x0, h, n) };
    }
    knots_on::<Lanes>(c, x0, h, n)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn knots_avx2(c: Cosines, x0: f64, h: f64, n: usize) -> Vec<[f64; 3]> {
    knots_on::<super::Avx>(c, x0, h, n)
}

/// [`LANES`] of a random profile's cosines: their phasors a e^{i(Ωx + φ)} at the current knot
/// (re, im), amplitudes a, phases φ, wavenumbers Ω and Ω², and turns e^{iΩh} from one knot to
/// the next.
#[derive(Debug, Clone, Copy, Default)]
struct Group {
    re: Lanes,
    im: Lanes,
    a: Lanes,
    phase: Lanes,
    w: Lanes,
    w2: Lanes,
    ts: Lanes,
    tc: Lanes,
}

/// [`knots`] on vectors `V`: each cosine's phasor turned from knot to knot (restarted exactly
/// every [`RESTART`] knots), [`LANES`] cosines per group and groups in pairs, padded with
/// cosines of zero amplitude. Each knot adds a pair's two groups into two partial sums (so
/// consecutive additions do not wait on one another), then the two, then the lanes.
#[inline(always)]
fn knots_on<V: Vector>(c: Cosines, x0: f64, h: f64, n: usize) -> Vec<[f64; 3]> {
    let k = c.omega.len();
    let mut groups = vec![Group::default(); k.div_ceil(2 * LANES) * 2];
    for (i, &w) in c.omega.iter().enumerate() {
        let (g, l) = (&mut groups[i / LANES], i % LANES);
        g.a.as_mut_array()[l] = c.amplitude[i];
        g.phase.as_mut_array()[l] = c.phase[i];
        g.w.as_mut_array()[l] = w;
        g.w2.as_mut_array()[l] = w * w;
    }
    for g in &mut groups {
        let (ts, tc) = sin_cos_lanes(V::load(&g.w) * V::splat(h));
        ts.put(&mut g.ts);
        tc.put(&mut g.tc);
    }
    let mut out = Vec::with_capacity(n);
    for j in 0..n {
        if j % RESTART == 0 {
            let x = V::splat(x0 + j as f64 * h);
            for g in &mut groups {
                let (a, (s, cs)) = (
                    V::load(&g.a),
                    sin_cos_lanes(V::load(&g.w).mul_add(x, V::load(&g.phase))),
                );
                (a * cs).put(&mut g.re);
                (a * s).put(&mut g.im);
            }
        }
        let mut sums = [[V::zero(); 3]; 2];
        for pair in groups.chunks_exact_mut(2) {
            for (g, sum) in pair.iter_mut().zip(&mut sums) {
                let (r, i) = (V::load(&g.re), V::load(&g.im));
                sum[0] += r;
                sum[1] = V::load(&g.w).mul_add(i, sum[1]);
                sum[2] = V::load(&g.w2).mul_add(r, sum[2]);
                let (s, cs) = (V::load(&g.ts), V::load(&g.tc));
                i.neg_mul_add(s, r * cs).put(&mut g.re);
                i.mul_add(cs, r * s).put(&mut g.im);
            }
        }
        let [a, b] = sums;
        out.push([
            (a[0] + b[0]).sum(),
            -(a[1] + b[1]).sum(),
            -(a[2] + b[2]).sum(),
        ]);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Params;
    use crate::model::rail::Components;

    /// Every copy of the knots' sums computes the same bits, and they are the cosines' sums.
    #[test]
    fn the_knots_are_the_cosines_sums_on_every_copy() {
        let p = Params {
            rail_psd: 1e-7,
            rail_components: 61,
            ..Params::default()
        };
        let c = Components::new(&p);
        let (x0, h, n) = (-0.03, 0.015625, 700);
        let portable = knots_on::<Lanes>(c.cosines(), x0, h, n);
        if crate::model::lanes::avx2_or_skip("the_knots_are_the_cosines_sums_on_every_copy") {
            assert_eq!(knots(c.cosines(), x0, h, n), portable);
        }
        let scale = c.at(0.0).0.abs().max(1e-6);
        for (j, k) in portable.iter().enumerate() {
            let e = c.at(x0 + j as f64 * h);
            assert!(
                (k[0] - e.0).abs() < 1e-12 * scale,
                "knot {j}: {k:?} vs {e:?}"
            );
            assert!(
                (k[1] - e.1).abs() < 1e-10 * scale.max(e.1.abs()),
                "knot {j}"
            );
            assert!((k[2] - e.2).abs() < 1e-9 * scale.max(e.2.abs()), "knot {j}");
        }
    }
}
