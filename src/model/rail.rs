//! The rail's running surface r(x): the sum of whatever irregularities a launch has — a sinusoid,
//! a random profile drawn from a PSD, a measured profile, the rail's sag under its own weight.
//! The shoes ride on u + r, so only r and its first two derivatives along x matter.
//!
//! A random profile is a sum of K cosines; summing them at every step would cost more than the
//! step itself, so they are summed once at knots and read back from a table
//! ([`super::table`]).

use super::table::{Cosines, Table, horner};
use super::trig::sin_cos_lanes;
use super::{Axis, Plane, SelfWeight};
use super::{LANES, Lanes, Params, Vector, lane0};
use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::{RngCore, SeedableRng};
use std::f64::consts::TAU;
use std::sync::Arc;

/// A measured running surface: a C² interpolant of (x, r) points (natural cubic spline),
/// built by the input side from a profile file.
///
/// It can only be built through [`MeasuredRail::new`] (or read back from a sweep.json through
/// the same checks), so a rail that exists is a valid one: at least four finite knots with x
/// increasing, and moments that match them.
///
/// Read at every step and shoe, it keeps each interval's cubic as coefficients in the
/// interval's own coordinate and finds the interval in O(1) (cells no wider than the closest
/// knots, each knowing its first knot), not by a binary search.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(try_from = "Profile", into = "Profile")]
pub struct MeasuredRail {
    /// Where it came from (a file name).
    name: String,
    /// Knots x (m, increasing) and r (m).
    x: Vec<f64>,
    r: Vec<f64>,
    /// Second derivatives at the knots (the spline's moments), 1/m.
    m: Vec<f64>,
    /// Per interval k (from x_k to x_{k+1}): x_k, 1/h and r = Σ c_i t^i for t = (x − x_k)/h.
    pieces: Vec<[f64; 6]>,
    /// The knots' cells: the first knot at or after x_0 + i w, and 1/w.
    cells: Vec<u32>,
    inv_w: f64,
    /// The lateral running surface measured at the same x (a profile's optional `r_lateral`
    /// column), as its own spline: plane t's surface.
    lateral: Option<Arc<MeasuredRail>>,
}

/// A measured rail as stored (the pieces and cells follow from it).
#[derive(serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct Profile {
    name: String,
    x: Vec<f64>,
    r: Vec<f64>,
    m: Vec<f64>,
    /// The lateral column and its moments, when measured.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    r_lateral: Option<Vec<f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    m_lateral: Option<Vec<f64>>,
}

impl TryFrom<Profile> for MeasuredRail {
    type Error = String;
    fn try_from(p: Profile) -> Result<Self, String> {
        let moments = |what: &str, r: &[f64], m: &[f64]| {
            check_knots(&p.x, r)?;
            if m.len() != p.x.len() {
                return Err(format!(
                    "rail profile {}: {} {what}moments for {} knots",
                    p.name,
                    m.len(),
                    p.x.len()
                ));
            }
            if let Some(k) = m.iter().position(|v| !v.is_finite()) {
                return Err(format!(
                    "rail profile {}: {what}moment {} is {}, not a finite number",
                    p.name,
                    k + 1,
                    m[k]
                ));
            }
            Ok(())
        };
        moments("", &p.r, &p.m)?;
        let lateral = match (p.r_lateral, p.m_lateral) {
            (None, None) => None,
            (Some(r), Some(m)) => {
                moments("lateral ", &r, &m)?;
                Some(Arc::new(MeasuredRail::with_moments(
                    p.name.clone(),
                    p.x.clone(),
                    r,
                    m,
                )))
            }
            _ => {
                return Err(format!(
                    "rail profile {}: r_lateral and m_lateral go together",
                    p.name
                ));
            }
        };
        Ok(MeasuredRail {
            lateral,
            ..MeasuredRail::with_moments(p.name, p.x, p.r, p.m)
        })
    }
}

impl From<MeasuredRail> for Profile {
    fn from(m: MeasuredRail) -> Self {
        let lateral = m.lateral.as_deref();
        Profile {
            r_lateral: lateral.map(|l| l.r.clone()),
            m_lateral: lateral.map(|l| l.m.clone()),
            name: m.name,
            x: m.x,
            r: m.r,
            m: m.m,
        }
    }
}

/// Fewest knots a measured profile may have (a cubic spline's pieces need them).
pub const MIN_PROFILE_POINTS: usize = 4;

/// Why knots (x, r) cannot be a measured rail: too few, not finite, or x not increasing; the
/// message names the first knot at fault (1-based).
fn check_knots(x: &[f64], r: &[f64]) -> Result<(), String> {
    if x.len() != r.len() {
        return Err(format!("{} x values for {} r values", x.len(), r.len()));
    }
    if x.len() < MIN_PROFILE_POINTS {
        return Err(format!(
            "{} points: a profile needs at least {MIN_PROFILE_POINTS} for its spline",
            x.len()
        ));
    }
    for (k, (&xk, &rk)) in x.iter().zip(r).enumerate() {
        if !(xk.is_finite() && rk.is_finite()) {
            return Err(format!(
                "point {} (x = {xk}, r = {rk}): x and r must be finite numbers (m)",
                k + 1
            ));
        }
        if k > 0 && xk <= x[k - 1] {
            return Err(format!(
                "point {}: x = {xk} m does not increase (the point before is at {} m)",
                k + 1,
                x[k - 1]
            ));
        }
    }
    Ok(())
}

impl MeasuredRail {
    /// The natural cubic spline through (x, r), or why there is none: at least
    /// [`MIN_PROFILE_POINTS`] finite knots with x increasing.
    pub fn new(name: &str, x: Vec<f64>, r: Vec<f64>) -> Result<Self, String> {
        check_knots(&x, &r)?;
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
        Ok(MeasuredRail::with_moments(name.to_string(), x, r, m))
    }

    /// Twice the closest knots' spacing, m: the shortest wavelength the spline can follow.
    fn shortest_wavelength(&self) -> f64 {
        let h = self
            .x
            .windows(2)
            .map(|w| w[1] - w[0])
            .fold(f64::INFINITY, f64::min);
        2.0 * h
    }

    /// Where it came from (a file name).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The knots x, m (increasing).
    pub fn x(&self) -> &[f64] {
        &self.x
    }

    /// The offsets r at the knots, m.
    pub fn r(&self) -> &[f64] {
        &self.r
    }

    /// This profile with a lateral running surface r_lateral measured at the same x (its own
    /// natural cubic spline), or why not (the checks [`MeasuredRail::new`] makes).
    pub fn with_lateral(self, r_lateral: Vec<f64>) -> Result<Self, String> {
        let lateral = MeasuredRail::new(&self.name, self.x.clone(), r_lateral)?;
        Ok(MeasuredRail {
            lateral: Some(Arc::new(lateral)),
            ..self
        })
    }

    /// The lateral running surface measured at the same x, if the profile has one.
    pub fn lateral(&self) -> Option<&Arc<MeasuredRail>> {
        self.lateral.as_ref()
    }

    /// The spline of knots (x, r) with moments m: its pieces and cells.
    fn with_moments(name: String, x: Vec<f64>, r: Vec<f64>, m: Vec<f64>) -> Self {
        // r = (1 − t) r0 + t r1 + h²/6 ((a³ − a) m0 + (t³ − t) m1), a = 1 − t, in powers of t.
        let pieces = (1..x.len())
            .map(|k| {
                let (x0, h, (r0, r1), (m0, m1)) = (
                    x[k - 1],
                    x[k] - x[k - 1],
                    (r[k - 1], r[k]),
                    (m[k - 1], m[k]),
                );
                let h26 = h * h / 6.0;
                [
                    x0,
                    1.0 / h,
                    r0,
                    (r1 - r0) - h26 * (2.0 * m0 + m1),
                    3.0 * h26 * m0,
                    h26 * (m1 - m0),
                ]
            })
            .collect();
        // Cells no wider than the closest knots (so that each holds at most one), but no more
        // than 16 per knot (a profile with a few close knots among far ones scans instead).
        let (first, last, n) = (x[0], x[x.len() - 1], x.len());
        let gap = x
            .windows(2)
            .map(|k| k[1] - k[0])
            .fold(f64::INFINITY, f64::min);
        let count = ((last - first) / gap).ceil().clamp(1.0, 16.0 * n as f64) as usize;
        let inv_w = count as f64 / (last - first);
        // Past the last cell (beyond either end), the last knot; the check below sends a
        // point before the first knot to the search.
        let cells = (0..count)
            .map(|i| x.partition_point(|&q| q < first + i as f64 / inv_w) as u32)
            .chain([n as u32 - 1])
            .collect();
        MeasuredRail {
            name,
            x,
            r,
            m,
            pieces,
            cells,
            inv_w,
            lateral: None,
        }
    }

    /// The range of x it covers, m.
    pub fn span(&self) -> (f64, f64) {
        (self.x[0], self.x[self.x.len() - 1])
    }

    /// The interval x is read in, x lying in `cell`: the last that starts at or before x, the
    /// end pieces continuing beyond the ends.
    #[inline(always)]
    fn piece(&self, x: f64, cell: u32) -> &[f64; 6] {
        let n = self.x.len();
        // The cell's first knot, and the one after it if x has passed it: then k knots lie at
        // or before x, unless the cell held more than one, x is before the first knot, or
        // rounding put x in the next cell, which the check finds (and then a search).
        let mut k = self.cells[cell as usize] as usize;
        k += usize::from(k < n && self.x[k] <= x);
        if !((k == 0 || self.x[k - 1] <= x) && (k == n || self.x[k] > x)) {
            k = self.x.partition_point(|&q| q <= x);
        }
        &self.pieces[k.clamp(1, n - 1) - 1]
    }

    /// r, r′, r″ at x: [`MeasuredRail::at_lanes`] in every lane.
    pub fn at(&self, x: f64) -> (f64, f64, f64) {
        let [r, r1, r2] = lane0(self.at_lanes::<Lanes>([x; LANES]));
        (r, r1, r2)
    }

    /// r, r′, r″ at [`LANES`] points at once: the pieces found and gathered lane by lane, the
    /// cubics evaluated on vectors.
    #[inline(always)]
    pub fn at_lanes<V: Vector>(&self, x: [f64; LANES]) -> [V; 3] {
        let s = V::splat;
        let u = (V::from_array(x) - s(self.x[0])) * s(self.inv_w);
        let (cell, _) = u.floor_within(self.cells.len() as u32 - 1);
        // A plain loop: array::map with this closure was left out of line.
        let mut rows = [&self.pieces[0]; LANES];
        for l in 0..LANES {
            rows[l] = self.piece(x[l], cell[l]);
        }
        let [x0, ih, c0, c1, c2, c3] = V::gather6(rows);
        let t = (V::from_array(x) - x0) * ih;
        let [r, r1, r2] = horner(&[c0, c1, c2, c3], t);
        [r, r1 * ih, V::splat(2.0) * r2 * ih * ih]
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
    /// The cosines as the table sums them.
    pub(super) fn cosines(&self) -> Cosines<'_> {
        Cosines {
            amplitude: &self.amplitude,
            omega: &self.omega,
            phase: &self.phase,
        }
    }

    /// The random profile of `p`, reproducible from `rail_seed` on any machine: phase k is
    /// 2π · (the k-th `next_u64` of ChaCha8Rng::seed_from_u64(rail_seed), top 53 bits) / 2⁵³.
    pub fn new(p: &Params) -> Self {
        Components::in_plane(p, Axis::Pitch)
    }

    /// The random profile of one plane: plane n's of level rail_psd from stream 0 of rail_seed
    /// (the one [`Components::new`] gives), plane t's of level rail_lateral_psd, with the same
    /// exponent, wavelengths and count, from stream 1 (`set_stream(1)`): another sequence of
    /// the same seed, so the two profiles are independent and each seed fixes both.
    pub fn in_plane(p: &Params, axis: Axis) -> Self {
        let (level, stream) = match axis {
            Axis::Pitch => (p.rail_psd, 0),
            Axis::Yaw => (p.rail_lateral_psd, 1),
        };
        let k = p.rail_components.max(1);
        let (lo, hi) = (TAU / p.rail_lambda_max, TAU / p.rail_lambda_min);
        let band = (hi - lo) / k as f64;
        let mut rng = ChaCha8Rng::seed_from_u64(p.rail_seed);
        rng.set_stream(stream);
        let omega: Vec<f64> = (0..k).map(|i| lo + (i as f64 + 0.5) * band).collect();
        let amplitude = omega
            .iter()
            .map(|&w| (2.0 * level * w.powf(-p.rail_psd_exponent) * band).sqrt())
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

/// How far past either end of the rail, as a fraction of L, a shoe is still on it: far beyond
/// rounding (an ulp of L is 2e-16 L), far short of a step's travel. A shoe reads the sag that
/// far, and a measured profile need reach no nearer its ends.
pub(super) const ON_THE_ENDS: f64 = 1e-9;

/// The running surface of a launch.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Surface {
    /// A r(x) = A sin(k x + φ): (A, k, φ).
    sine: Option<(f64, f64, f64)>,
    random: Option<Table>,
    measured: Option<Arc<MeasuredRail>>,
    /// The sag under the rail's own weight: w/(24 EI) and L.
    sag: Option<(f64, f64)>,
    /// The shortest wavelength among the irregularities, m (see [`Surface::shortest_wavelength`]).
    shortest: Option<f64>,
}

impl Surface {
    /// The (plane n) surface of `p`, with a measured profile when one is given.
    pub fn new(p: &Params, measured: Option<Arc<MeasuredRail>>) -> Self {
        Surface::in_plane(p, &Plane::of(p, Axis::Pitch), measured)
    }

    /// The running surface of one plane of `p`: plane n's from the rail_* irregularities and a
    /// measured profile's r, plane t's from the rail_lateral_* ones and its r_lateral; the
    /// rail's sag under its own weight in either, bent by that plane's share of the weight over
    /// its own stiffness.
    pub fn in_plane(p: &Params, plane: &Plane, measured: Option<Arc<MeasuredRail>>) -> Self {
        let (amplitude, wavelength, phase, level) = match plane.axis {
            Axis::Pitch => (
                p.rail_amplitude,
                p.rail_wavelength,
                p.rail_phase,
                p.rail_psd,
            ),
            Axis::Yaw => (
                p.rail_lateral_amplitude,
                p.rail_lateral_wavelength,
                p.rail_lateral_phase,
                p.rail_lateral_psd,
            ),
        };
        let sine = (amplitude != 0.0).then(|| (amplitude, TAU / wavelength, phase));
        let random = (level > 0.0).then(|| {
            let h = p.rail_lambda_min / 32.0;
            Table::new(
                Components::in_plane(p, plane.axis).cosines(),
                -2.0 * h,
                p.l + 2.0 * h,
                h,
            )
        });
        // ρA g cos θ_E, then the plane's share (exact for plane n of an unrolled rail).
        let weight = p.rho_a * p.g * p.theta_e.cos() * plane.weight_share;
        let sag = (p.rail_self_weight == SelfWeight::Sag && weight != 0.0)
            .then(|| (weight / (24.0 * plane.ei), p.l));
        let measured = match plane.axis {
            Axis::Pitch => measured,
            Axis::Yaw => measured.and_then(|m| m.lateral.clone()),
        };
        let shortest = [
            sine.map(|_| wavelength),
            random.as_ref().map(|_| p.rail_lambda_min),
            measured.as_ref().map(|m| m.shortest_wavelength()),
        ]
        .into_iter()
        .flatten()
        .reduce(f64::min);
        Surface {
            sine,
            random,
            measured,
            sag,
            shortest,
        }
    }

    /// Whether the rail is straight (no irregularity at all).
    pub fn is_flat(&self) -> bool {
        self.sine.is_none()
            && self.random.is_none()
            && self.measured.is_none()
            && self.sag.is_none()
    }

    /// The shortest wavelength the shoes meet, m: a sine's own, a random profile's
    /// `rail_lambda_min`, twice a measured profile's closest knots (the shortest its spline can
    /// follow). None when the shoes ride over no irregularity (the sag under the rail's own
    /// weight is smooth and does not count).
    pub fn shortest_wavelength(&self) -> Option<f64> {
        self.shortest
    }

    /// r, r′, r″ at [`LANES`] points at once, on vectors: every irregularity summed.
    #[inline(always)]
    pub fn at_lanes<V: Vector>(&self, x: [f64; LANES]) -> [V; 3] {
        let z = V::zero();
        // Each part added to zeros, in a fixed order.
        let mut out = [z, z, z];
        let v = V::from_array(x);
        let add = |out: &mut [V; 3], part: [V; 3]| {
            for (o, p) in out.iter_mut().zip(part) {
                *o += p;
            }
        };
        if let Some((a, k, f)) = self.sine {
            let (s, c) = sin_cos_lanes(V::splat(k) * v + V::splat(f));
            let part = [
                V::splat(a) * s,
                V::splat(a * k) * c,
                V::splat(-a * k * k) * s,
            ];
            add(&mut out, part);
        }
        if let Some(t) = &self.random {
            add(&mut out, t.at_lanes::<V>(x));
        }
        if let Some(m) = &self.measured {
            add(&mut out, m.at_lanes::<V>(x));
        }
        if let Some((c, l)) = self.sag {
            // Only on the guideway, 0 <= x <= L, its ends included to rounding: a shoe leaves
            // at its exit, where the sag's slope is ±cL³, and the position it leaves at can round
            // to an ulp past L (the whole slope lost there changed that run's pitch rate by half).
            let end = ON_THE_ENDS * l;
            let inside = x.map(|x| (-end..=l + end).contains(&x));
            let (cv, lv) = (V::splat(c), V::splat(l));
            let x2 = v * v;
            let terms = [
                cv * v * (lv * lv * lv - V::splat(2.0) * lv * x2 + x2 * v),
                cv * (lv * lv * lv - V::splat(6.0) * lv * x2 + V::splat(4.0) * x2 * v),
                cv * V::splat(12.0) * v * (v - lv),
            ];
            if inside.iter().all(|&i| i) {
                add(&mut out, terms);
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
                return o.map(V::from_array);
            }
        }
        out
    }

    /// r, r′, r″ at x, every irregularity summed: [`Surface::at_lanes`] in every lane.
    pub fn at(&self, x: f64) -> (f64, f64, f64) {
        let [r, r1, r2] = lane0(self.at_lanes::<Lanes>([x; LANES]));
        (r, r1, r2)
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

    /// The lateral random profile has the vertical one's amplitudes and wavenumbers (same
    /// exponent, wavelengths, count) at its own level, and its phases from stream 1 of the same
    /// seed: another sequence, fixed by the seed.
    #[test]
    fn the_lateral_profile_takes_its_own_stream_of_the_seed() {
        let p = Params {
            rail_lateral_psd: 4e-7,
            ..random()
        };
        let (n, t) = (
            Components::in_plane(&p, Axis::Pitch),
            Components::in_plane(&p, Axis::Yaw),
        );
        assert_eq!(n, Components::new(&p));
        assert_eq!(n.omega, t.omega);
        for (a, b) in n.amplitude.iter().zip(&t.amplitude) {
            assert!((b / a - 2.0).abs() < 1e-12);
        }
        let mut rng = ChaCha8Rng::seed_from_u64(42);
        rng.set_stream(1);
        assert_eq!(
            t.phase[0],
            TAU * (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64
        );
        let same = n.phase.iter().zip(&t.phase).filter(|(a, b)| a == b).count();
        assert_eq!(same, 0);
        assert_eq!(t, Components::in_plane(&p, Axis::Yaw));
    }

    /// A measured profile with a lateral column keeps it through sweep.json (its splines are
    /// rebuilt from the stored knots and moments), and one without writes no lateral fields.
    #[test]
    fn a_measured_profile_keeps_its_lateral_column_when_stored() {
        let x: Vec<f64> = (0..=20).map(|i| i as f64 * 0.5).collect();
        let r: Vec<f64> = x.iter().map(|x| 1e-3 * (0.9 * x).sin()).collect();
        let t: Vec<f64> = x.iter().map(|x| 2e-3 * (0.4 * x).cos()).collect();
        let plain = MeasuredRail::new("m", x.clone(), r.clone()).unwrap();
        let text = serde_json::to_string(&plain).unwrap();
        assert!(!text.contains("lateral"), "{text}");
        let both = plain.with_lateral(t).unwrap();
        let back: MeasuredRail =
            serde_json::from_str(&serde_json::to_string(&both).unwrap()).unwrap();
        assert_eq!(back, both);
        assert_eq!(
            back.lateral.as_ref().unwrap().at(3.3),
            both.lateral.unwrap().at(3.3)
        );
    }

    /// The sag is the textbook deflection: 5 w L⁴/(384 EI) at mid-span, zero at the supports,
    /// and its curvature is w x (x − L)/(2 EI).
    #[test]
    fn the_self_weight_sag_is_the_beam_formula() {
        let p = Params {
            rail_self_weight: SelfWeight::Sag,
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
        // A shoe at its exit reads the rail's end, whichever way its position rounded: the
        // slope there is -w L³/(24 EI), not the zero past the rail.
        let slope = -w * p.l.powi(3) / (24.0 * p.ei);
        for x in [p.l, p.l.next_up(), p.l.next_up().next_up(), p.l.next_down()] {
            let (_, r1, _) = s.at(x);
            assert!(
                (r1 - slope).abs() < 1e-12 * slope.abs(),
                "{x}: {r1} vs {slope}"
            );
        }
        assert!((s.at(0.0f64.next_down()).1 + slope).abs() < 1e-12 * slope.abs());
        // Off the rail there is no sag.
        assert_eq!(s.at(p.l * 1.001), (0.0, 0.0, 0.0));
        assert_eq!(s.at(-0.001 * p.l), (0.0, 0.0, 0.0));
    }

    /// What is read back (a sweep.json's copy) passes the checks a file's points pass: an
    /// empty, short, unordered or non-finite profile, or moments that do not match, is refused
    /// with why, never built (an empty one used to panic on its first read).
    #[test]
    fn a_stored_profile_is_checked_as_it_is_read() {
        let good =
            MeasuredRail::new("p", vec![0.0, 1.0, 2.0, 3.0], vec![0.0, 1e-3, 0.0, -1e-3]).unwrap();
        let text = serde_json::to_string(&good).unwrap();
        let back: MeasuredRail = serde_json::from_str(&text).unwrap();
        assert_eq!(back, good);
        let bad = [
            (r#"{"name":"p","x":[],"r":[],"m":[]}"#, "0 points"),
            (
                r#"{"name":"p","x":[0,1,2],"r":[0,0,0],"m":[0,0,0]}"#,
                "at least 4",
            ),
            (
                r#"{"name":"p","x":[0,2,1,3],"r":[0,0,0,0],"m":[0,0,0,0]}"#,
                "does not increase",
            ),
            (
                r#"{"name":"p","x":[0,1,2,3],"r":[0,0,0],"m":[0,0,0,0]}"#,
                "3 r values",
            ),
            (
                r#"{"name":"p","x":[0,1,2,3],"r":[0,0,0,0],"m":[0,0]}"#,
                "2 moments for 4 knots",
            ),
            (
                r#"{"name":"p","x":[0,1,2,3],"r":[0,0,0,0],"m":[0,0,0,0],"k":1}"#,
                "unknown field",
            ),
        ];
        for (json, want) in bad {
            let e = serde_json::from_str::<MeasuredRail>(json)
                .unwrap_err()
                .to_string();
            assert!(e.contains(want), "{json}: {e}");
        }
    }

    /// A natural cubic spline through a smooth profile follows it, C² at the knots.
    #[test]
    fn a_measured_profile_is_a_c2_spline() {
        let x: Vec<f64> = (0..=80).map(|i| i as f64 * 0.1).collect();
        let r: Vec<f64> = x.iter().map(|x| 1e-3 * (0.7 * x).sin()).collect();
        let m = MeasuredRail::new("t", x, r).unwrap();
        let (r, r1, r2) = m.at(3.05);
        assert!((r - 1e-3 * (0.7f64 * 3.05).sin()).abs() < 1e-8);
        assert!((r1 - 0.7e-3 * (0.7f64 * 3.05).cos()).abs() < 1e-6);
        assert!((r2 + 0.49e-3 * (0.7f64 * 3.05).sin()).abs() < 1e-5);
        // Continuous second derivative across a knot.
        let (a, b) = (m.at(3.0 - 1e-12).2, m.at(3.0 + 1e-12).2);
        assert!((a - b).abs() < 1e-9);
    }

    /// The cells find the interval a binary search finds, for even knots and for knots so
    /// uneven that the cells hold several (ten close ones among far ones), at the knots, between
    /// them and beyond the ends.
    #[test]
    fn a_measured_profile_finds_its_intervals_as_a_search_does() {
        let even: Vec<f64> = (0..=50).map(|i| i as f64 * 0.2).collect();
        let mut uneven: Vec<f64> = (0..=20).map(|i| i as f64).collect();
        uneven.extend((1..=10).map(|i| 20.0 + i as f64 * 1e-4));
        uneven.extend((21..=40).map(|i| i as f64 + 0.5));
        for x in [even, uneven] {
            let r = x.iter().map(|x| (0.3 * x).sin()).collect();
            let m = MeasuredRail::new("t", x.clone(), r).unwrap();
            let (lo, hi) = m.span();
            let probes = (0..20_000).map(|i| lo - 1.0 + (hi - lo + 2.0) * i as f64 / 20_000.0);
            for p in probes.chain(x.iter().copied()) {
                let k = x.partition_point(|&q| q <= p).clamp(1, x.len() - 1) - 1;
                // The cell as `at_lanes` finds it.
                let u = Lanes::splat((p - m.x[0]) * m.inv_w);
                let (cell, _) = u.floor_within(m.cells.len() as u32 - 1);
                assert!(std::ptr::eq(m.piece(p, cell[0]), &m.pieces[k]), "at {p}");
            }
        }
    }
}
