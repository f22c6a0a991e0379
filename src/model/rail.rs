//! The rail's running surface r(x): the sum of whatever irregularities a launch has — a sinusoid,
//! a random profile drawn from a PSD, a measured profile, the rail's sag under its own weight.
//! The shoes ride on u + r, so only r and its first two derivatives along x matter.
//!
//! A random profile is a sum of K cosines; summing them at every step would cost more than the
//! step itself, so they are summed once, exactly, at knots h = λ_min/32 apart (by rotating each
//! cosine's phasor from knot to knot), and read back by quintic Hermite interpolation of r, r′
//! and r″ — C², and within about 1e-6 of the sum on r″ (tested).

use super::{LANES, Params, Vector};
use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::{RngCore, SeedableRng};
use std::f64::consts::TAU;
use std::sync::Arc;

/// A measured running surface: a C² interpolant of (x, r) points (natural cubic spline),
/// built by the input side from a profile file.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MeasuredRail {
    /// Where it came from (a file name).
    pub name: String,
    /// Knots x (m, increasing) and r (m).
    pub x: Vec<f64>,
    pub r: Vec<f64>,
    /// Second derivatives at the knots (the spline's moments), 1/m.
    pub m: Vec<f64>,
}

impl MeasuredRail {
    /// The natural cubic spline through (x, r); x must increase (checked by the caller).
    pub fn new(name: &str, x: Vec<f64>, r: Vec<f64>) -> Self {
        let n = x.len();
        let mut m = vec![0.0; n];
        if n >= 3 {
            // Tridiagonal system for the interior moments (Thomas algorithm).
            let (mut c, mut d) = (vec![0.0; n], vec![0.0; n]);
            for i in 1..n - 1 {
                let (h0, h1) = (x[i] - x[i - 1], x[i + 1] - x[i]);
                let rhs = 6.0 * ((r[i + 1] - r[i]) / h1 - (r[i] - r[i - 1]) / h0);
                let (a, b) = (h0, 2.0 * (h0 + h1));
                let denom = b - a * c[i - 1];
                c[i] = h1 / denom;
                d[i] = (rhs - a * d[i - 1]) / denom;
            }
            for i in (1..n - 1).rev() {
                m[i] = d[i] - c[i] * m[i + 1];
            }
        }
        MeasuredRail {
            name: name.to_string(),
            x,
            r,
            m,
        }
    }

    /// The range of x it covers, m.
    pub fn span(&self) -> (f64, f64) {
        (self.x[0], self.x[self.x.len() - 1])
    }

    /// r, r′, r″ at x (the end pieces continue beyond the ends).
    pub fn at(&self, x: f64) -> (f64, f64, f64) {
        let k = self
            .x
            .partition_point(|&q| q <= x)
            .clamp(1, self.x.len() - 1);
        let (x0, x1) = (self.x[k - 1], self.x[k]);
        let (r0, r1, m0, m1) = (self.r[k - 1], self.r[k], self.m[k - 1], self.m[k]);
        let h = x1 - x0;
        let (a, b) = ((x1 - x) / h, (x - x0) / h);
        let r = a * r0 + b * r1 + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * h * h / 6.0;
        let r1d = (r1 - r0) / h + ((1.0 - 3.0 * a * a) * m0 + (3.0 * b * b - 1.0) * m1) * h / 6.0;
        let r2d = a * m0 + b * m1;
        (r, r1d, r2d)
    }
}

/// The cosines of a random profile: r(x) = Σ a_k cos(Ω_k x + φ_k).
#[derive(Debug, Clone, PartialEq)]
pub struct Components {
    /// Amplitudes a_k = √(2 S(Ω_k) ΔΩ), m.
    pub amplitude: Vec<f64>,
    /// Wavenumbers Ω_k, the midpoints of K equal bands of [2π/λ_max, 2π/λ_min], rad/m.
    pub omega: Vec<f64>,
    /// Phases φ_k, rad.
    pub phase: Vec<f64>,
    /// The band width ΔΩ, rad/m.
    pub band: f64,
}

impl Components {
    /// The random profile of `p`, reproducible from `rail_seed` on any machine: phase k is
    /// 2π · (the k-th `next_u64` of ChaCha8Rng::seed_from_u64(rail_seed), top 53 bits) / 2⁵³.
    pub fn new(p: &Params) -> Self {
        let k = p.rail_components.max(1);
        let (lo, hi) = (TAU / p.rail_lambda_max, TAU / p.rail_lambda_min);
        let band = (hi - lo) / k as f64;
        let mut rng = ChaCha8Rng::seed_from_u64(p.rail_seed);
        let omega: Vec<f64> = (0..k).map(|i| lo + (i as f64 + 0.5) * band).collect();
        let amplitude = omega
            .iter()
            .map(|&w| (2.0 * p.rail_psd * w.powf(-p.rail_psd_exponent) * band).sqrt())
            .collect();
        let phase = (0..k)
            .map(|_| TAU * (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64)
            .collect();
        Components {
            amplitude,
            omega,
            phase,
            band,
        }
    }

    /// r, r′, r″ at x, summed directly.
    pub fn at(&self, x: f64) -> (f64, f64, f64) {
        let mut out = (0.0, 0.0, 0.0);
        for ((a, w), f) in self.amplitude.iter().zip(&self.omega).zip(&self.phase) {
            let (s, c) = (w * x + f).sin_cos();
            out.0 += a * c;
            out.1 -= a * w * s;
            out.2 -= a * w * w * c;
        }
        out
    }

    /// The profile's variance, Σ a_k²/2 = Σ S(Ω_k) ΔΩ, m².
    pub fn variance(&self) -> f64 {
        self.amplitude.iter().map(|a| 0.5 * a * a).sum()
    }
}

/// r, r′, r″ tabulated at equal knots over the rail, read back by quintic Hermite
/// interpolation (each interval's quintic kept as its six coefficients); zero off the table
/// (off the rail).
#[derive(Debug, Clone, PartialEq)]
struct Table {
    x0: f64,
    h: f64,
    inv_h: f64,
    /// Per interval, r(t) = Σ c_i t^i for t = (x − x_j)/h in [0, 1].
    coef: Vec<[f64; 6]>,
}

impl Table {
    fn new(c: Components, x0: f64, x1: f64, h: f64) -> Self {
        let n = ((x1 - x0) / h).ceil() as usize + 1;
        let mut knots = vec![[0.0; 3]; n];
        // Each cosine's phasor a e^{i(Ωx + φ)} turned knot to knot by e^{iΩh}, restarted
        // exactly every 64 knots so rounding cannot drift. Knot by knot, the cosines' turns are
        // independent of one another (so they overlap) and each knot sums them in component
        // order.
        let turn: Vec<(f64, f64)> = c.omega.iter().map(|w| (w * h).sin_cos()).collect();
        let mut phasor = vec![(0.0, 0.0); c.omega.len()];
        for (j, k) in knots.iter_mut().enumerate() {
            if j % 64 == 0 {
                for (((p, a), w), f) in phasor
                    .iter_mut()
                    .zip(&c.amplitude)
                    .zip(&c.omega)
                    .zip(&c.phase)
                {
                    let (s, cs) = (w * (x0 + j as f64 * h) + f).sin_cos();
                    *p = (a * cs, a * s);
                }
            }
            for ((p, w), &(ts, tc)) in phasor.iter_mut().zip(&c.omega).zip(&turn) {
                let (re, im) = *p;
                k[0] += re;
                k[1] -= w * im;
                k[2] -= w * w * re;
                *p = (re * tc - im * ts, re * ts + im * tc);
            }
        }
        // The quintic matching value, slope and curvature at both ends of each interval.
        let coef = knots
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
        Table {
            x0,
            h,
            inv_h: 1.0 / h,
            coef,
        }
    }

    #[inline(always)]
    fn at(&self, x: f64) -> (f64, f64, f64) {
        let u = (x - self.x0) * self.inv_h;
        // Off the rail (the front shoe after it has left): no surface. (A cast, not floor():
        // u ≥ 0 here, and floor is a library call on baseline x86-64.)
        if !(u >= 0.0 && u < self.coef.len() as f64) {
            return (0.0, 0.0, 0.0);
        }
        let j = u as usize;
        let (c, t) = (&self.coef[j], u - j as f64);
        let r = c[0] + t * (c[1] + t * (c[2] + t * (c[3] + t * (c[4] + t * c[5]))));
        let r1 = c[1] + t * (2.0 * c[2] + t * (3.0 * c[3] + t * (4.0 * c[4] + t * 5.0 * c[5])));
        let r2 = 2.0 * c[2] + t * (6.0 * c[3] + t * (12.0 * c[4] + t * 20.0 * c[5]));
        (r, r1 * self.inv_h, r2 * self.inv_h * self.inv_h)
    }
}

impl Table {
    /// [`Table::at`] at [`LANES`] points at once, with the same bits: the coefficients gathered
    /// lane by lane, the quintics evaluated on vectors.
    #[inline(always)]
    fn at_lanes<V: Vector>(&self, x: [f64; LANES]) -> [V; 3] {
        let mut c = [[0.0; LANES]; 6];
        let mut t = [0.0; LANES];
        for (l, &x) in x.iter().enumerate() {
            let u = (x - self.x0) * self.inv_h;
            // Off the table: zero coefficients give the scalar path's zeros.
            if u >= 0.0 && u < self.coef.len() as f64 {
                let j = u as usize;
                t[l] = u - j as f64;
                for (k, ck) in c.iter_mut().enumerate() {
                    ck[l] = self.coef[j][k];
                }
            }
        }
        let c = c.map(V::from_array);
        let t = V::from_array(t);
        let s = V::splat;
        let r = c[0] + t * (c[1] + t * (c[2] + t * (c[3] + t * (c[4] + t * c[5]))));
        let r1 = c[1]
            + t * (s(2.0) * c[2] + t * (s(3.0) * c[3] + t * (s(4.0) * c[4] + t * s(5.0) * c[5])));
        let r2 = s(2.0) * c[2] + t * (s(6.0) * c[3] + t * (s(12.0) * c[4] + t * s(20.0) * c[5]));
        [r, r1 * s(self.inv_h), r2 * s(self.inv_h) * s(self.inv_h)]
    }
}

/// The running surface of a launch.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Surface {
    /// A r(x) = A sin(k x + φ): (A, k, φ).
    sine: Option<(f64, f64, f64)>,
    random: Option<Table>,
    measured: Option<Arc<MeasuredRail>>,
    /// The sag under the rail's own weight: w/(24 EI) and L.
    sag: Option<(f64, f64)>,
}

impl Surface {
    /// The surface of `p`, with a measured profile when one is given.
    pub fn new(p: &Params, measured: Option<Arc<MeasuredRail>>) -> Self {
        let sine = (p.rail_amplitude != 0.0)
            .then(|| (p.rail_amplitude, TAU / p.rail_wavelength, p.rail_phase));
        let random = (p.rail_psd > 0.0).then(|| {
            let h = p.rail_lambda_min / 32.0;
            Table::new(Components::new(p), -2.0 * h, p.l + 2.0 * h, h)
        });
        let sag = (p.rail_self_weight == 1)
            .then(|| (p.rho_a * p.g * p.theta_e.cos() / (24.0 * p.ei), p.l));
        Surface {
            sine,
            random,
            measured,
            sag,
        }
    }

    /// Whether the rail is straight (no irregularity at all).
    pub fn is_flat(&self) -> bool {
        self.sine.is_none()
            && self.random.is_none()
            && self.measured.is_none()
            && self.sag.is_none()
    }

    /// [`Surface::at`] at [`LANES`] points at once with the same bits, on vectors when the
    /// surface is a random profile and the sag (the dispersion studies' rails); otherwise lane
    /// by lane.
    #[inline(always)]
    pub fn at_lanes<V: Vector>(&self, x: [f64; LANES]) -> [[f64; LANES]; 3] {
        if self.sine.is_some() || self.measured.is_some() {
            let p = x.map(|x| self.at(x));
            return [p.map(|p| p.0), p.map(|p| p.1), p.map(|p| p.2)];
        }
        let z = V::zero();
        // Added to zeros, as the scalar path adds each part to zero.
        let mut out = match &self.random {
            Some(t) => t.at_lanes::<V>(x).map(|r| z + r),
            None => [z, z, z],
        };
        if let Some((c, l)) = self.sag {
            // As the scalar path: terms added only where 0 <= x <= L.
            let inside = x.map(|x| (0.0..=l).contains(&x));
            let v = V::from_array(x);
            let (cv, lv) = (V::splat(c), V::splat(l));
            let x2 = v * v;
            let terms = [
                cv * v * (lv * lv * lv - V::splat(2.0) * lv * x2 + x2 * v),
                cv * (lv * lv * lv - V::splat(6.0) * lv * x2 + V::splat(4.0) * x2 * v),
                cv * V::splat(12.0) * v * (v - lv),
            ];
            if inside.iter().all(|&i| i) {
                for (o, t) in out.iter_mut().zip(terms) {
                    *o += t;
                }
            } else {
                let mut o = out.map(|o| *o.store().as_array());
                for (ok, tk) in o.iter_mut().zip(terms) {
                    let tk = *tk.store().as_array();
                    for l in 0..LANES {
                        if inside[l] {
                            ok[l] += tk[l];
                        }
                    }
                }
                return o;
            }
        }
        out.map(|o| *o.store().as_array())
    }

    /// r, r′, r″ at x: every irregularity summed (inlined into the excitation, which is out of
    /// the step loop's line).
    #[inline(always)]
    pub fn at(&self, x: f64) -> (f64, f64, f64) {
        let mut out = (0.0, 0.0, 0.0);
        let mut add = |(a, b, c): (f64, f64, f64)| {
            out.0 += a;
            out.1 += b;
            out.2 += c;
        };
        if let Some((a, k, f)) = self.sine {
            let (s, c) = (k * x + f).sin_cos();
            add((a * s, a * k * c, -a * k * k * s));
        }
        if let Some(t) = &self.random {
            add(t.at(x));
        }
        if let Some(m) = &self.measured {
            add(m.at(x));
        }
        if let Some((c, l)) = self.sag
            && (0.0..=l).contains(&x)
        {
            let x2 = x * x;
            add((
                c * x * (l * l * l - 2.0 * l * x2 + x2 * x),
                c * (l * l * l - 6.0 * l * x2 + 4.0 * x2 * x),
                c * 12.0 * x * (x - l),
            ));
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn random() -> Params {
        Params {
            rail_psd: 1e-7,
            rail_seed: 42,
            ..Params::default()
        }
    }

    /// The table reads back the direct sum: r to 1e-9 of its scale, r″ to 1e-6.
    #[test]
    fn the_table_reads_back_the_sum_of_cosines() {
        let p = random();
        let c = Components::new(&p);
        let s = Surface::new(&p, None);
        let (mut scale, mut worst) = ([0.0f64; 3], [0.0f64; 3]);
        for i in 0..4000 {
            let x = 0.1 + i as f64 * (p.l - 0.1) / 4000.0 + 1e-4 * (i % 7) as f64;
            let (a, b) = (c.at(x), s.at(x));
            for (j, (e, g)) in [(a.0, b.0), (a.1, b.1), (a.2, b.2)].into_iter().enumerate() {
                scale[j] = scale[j].max(e.abs());
                worst[j] = worst[j].max((e - g).abs());
            }
        }
        assert!(worst[0] < 1e-9 * scale[0], "{worst:?} of {scale:?}");
        assert!(worst[1] < 1e-7 * scale[1], "{worst:?} of {scale:?}");
        assert!(worst[2] < 1e-6 * scale[2], "{worst:?} of {scale:?}");
    }

    /// One seed, one profile; another seed, another; the phases come from ChaCha8 as
    /// documented.
    #[test]
    fn a_seed_fixes_the_profile() {
        let (a, b) = (Components::new(&random()), Components::new(&random()));
        assert_eq!(a, b);
        let c = Components::new(&Params {
            rail_seed: 43,
            ..random()
        });
        assert_ne!(a.phase, c.phase);
        assert_eq!(a.amplitude, c.amplitude);
        let mut rng = ChaCha8Rng::seed_from_u64(42);
        let first = TAU * (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        assert_eq!(a.phase[0], first);
    }

    /// The sag is the textbook deflection: 5 w L⁴/(384 EI) at mid-span, zero at the supports,
    /// and its curvature is w x (x − L)/(2 EI).
    #[test]
    fn the_self_weight_sag_is_the_beam_formula() {
        let p = Params {
            rail_self_weight: 1,
            ..Params::default()
        };
        let s = Surface::new(&p, None);
        let w = p.rho_a * p.g * p.theta_e.cos();
        let mid = s.at(0.5 * p.l);
        assert!((mid.0 - 5.0 * w * p.l.powi(4) / (384.0 * p.ei)).abs() < 1e-15);
        assert!(mid.1.abs() < 1e-15);
        assert!((mid.2 + w * p.l * p.l / (8.0 * p.ei)).abs() < 1e-15);
        assert_eq!(s.at(0.0).0, 0.0);
        assert!(s.at(p.l).0.abs() < 1e-15);
    }

    /// A natural cubic spline through a smooth profile follows it, C² at the knots.
    #[test]
    fn a_measured_profile_is_a_c2_spline() {
        let x: Vec<f64> = (0..=80).map(|i| i as f64 * 0.1).collect();
        let r: Vec<f64> = x.iter().map(|x| 1e-3 * (0.7 * x).sin()).collect();
        let m = MeasuredRail::new("t", x, r);
        let (r, r1, r2) = m.at(3.05);
        assert!((r - 1e-3 * (0.7f64 * 3.05).sin()).abs() < 1e-8);
        assert!((r1 - 0.7e-3 * (0.7f64 * 3.05).cos()).abs() < 1e-6);
        assert!((r2 + 0.49e-3 * (0.7f64 * 3.05).sin()).abs() < 1e-5);
        // Continuous second derivative across a knot.
        let (a, b) = (m.at(3.0 - 1e-12).2, m.at(3.0 + 1e-12).2);
        assert!((a - b).abs() < 1e-9);
    }
}
