//! The motion along the rail of a vehicle that loses the propellant it burns: the rocket
//! equation ζ̈ = a P(t)/m(t) − g sin θ_E with m(t) = m − B(t), the burnt mass B(t) = I(t)/c_e
//! (docs/model.md, "The burning vehicle").
//!
//! Why a chain of polynomials: the thrust P is piecewise linear, so B is piecewise quadratic and
//! ζ̈ is, on each piece of the thrust curve, a linear polynomial over a quadratic one. ζ is no
//! longer the cubic of constant mass, and the solver reads it at every step's start and
//! intermediate time, so it must be cheap to evaluate as well as exact. Each [`Stretch`] holds
//! the Taylor series of the exact solution about its start, from the recurrence of a power
//! series' quotient, to degree [`DEGREE`] in ζ̈; a stretch ends before 1/64 of the distance to
//! the nearest zero of m (in the complex plane), so the first term left out is below 64⁻⁸ ≈
//! 3.5e-15 of the leading one. Reading ζ is then one Horner sum with fused multiply-adds, on
//! vectors for a batch of steps (a degree and a reach chosen for the cost of that sum: the solver
//! reads ζ, ζ̇ and ζ̈ twice a step).
//!
//! Stretches also end where ζ̈ changes sign (the roots of a P − w m, a quadratic on each piece),
//! so ζ̇ is monotone in each: a stop (the speed returning to zero after the vehicle has moved
//! forward) is found by bisection on the one stretch where ζ̇ changes sign, and ζ crosses a
//! target once between stops.

use super::lanes::{LANES, Vector};

/// Degree of ζ̈'s series in a stretch (ζ's is two more).
pub const DEGREE: usize = 7;

/// A stretch ends before this fraction of the distance to m's nearest zero.
const REACH: f64 = 1.0 / 64.0;

/// Most stretches a motion may have (a burn approaching the vehicle's whole mass shortens them
/// geometrically); past it the motion ends as if the mass were spent.
const MAX_STRETCHES: usize = 20_000;

/// One linear piece of the thrust: P(t) = `p0` + `slope` (t − `t0`) on [t0, t1), N (t1 may be ∞).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThrustPiece {
    /// Start, s.
    pub t0: f64,
    /// End, s (∞ for a last piece that never ends).
    pub t1: f64,
    /// Thrust at t0, N.
    pub p0: f64,
    /// dP/dt, N/s.
    pub slope: f64,
}

/// The motion from `t0` to `t1`, in powers of τ = t − t0.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Stretch {
    t0: f64,
    /// Its end, s (∞ for a coast that never ends).
    t1: f64,
    /// ζ, ζ̇ and ζ̈: coefficients of τ⁰, τ¹, …
    z: [f64; DEGREE + 3],
    v: [f64; DEGREE + 2],
    a: [f64; DEGREE + 1],
    /// The burnt mass b₀ + b₁ τ + b₂ τ², kg.
    b: [f64; 3],
}

/// p(τ) by Horner's rule with fused multiply-adds, for a group of lanes.
#[inline(always)]
fn horner<V: Vector, const N: usize>(c: &[f64; N], tau: V) -> V {
    let mut acc = V::splat(c[N - 1]);
    for k in (0..N - 1).rev() {
        acc = acc.mul_add(tau, V::splat(c[k]));
    }
    acc
}

/// The same as [`horner`] on one f64 (each multiply-add rounded once, as every lane's).
#[inline(always)]
fn horner1<const N: usize>(c: &[f64; N], tau: f64) -> f64 {
    let mut acc = c[N - 1];
    for k in (0..N - 1).rev() {
        acc = acc.mul_add(tau, c[k]);
    }
    acc
}

impl Stretch {
    #[inline(always)]
    fn state(&self, t: f64) -> [f64; 3] {
        let tau = t - self.t0;
        [
            horner1(&self.z, tau),
            horner1(&self.v, tau),
            horner1(&self.a, tau),
        ]
    }

    #[inline(always)]
    fn burnt(&self, t: f64) -> f64 {
        let tau = t - self.t0;
        self.b[0] + tau * (self.b[1] + tau * self.b[2])
    }
}

/// The roots of c0 + c1 x + c2 x² (real ones only), in increasing order.
fn quadratic_roots(c0: f64, c1: f64, c2: f64) -> Vec<f64> {
    let mut r = if c2 == 0.0 {
        if c1 == 0.0 { vec![] } else { vec![-c0 / c1] }
    } else {
        let disc = c1 * c1 - 4.0 * c2 * c0;
        if disc < 0.0 {
            vec![]
        } else {
            let q = -0.5 * (c1 + c1.signum() * disc.sqrt());
            if q == 0.0 {
                vec![0.0]
            } else {
                vec![q / c2, c0 / q]
            }
        }
    };
    r.sort_by(f64::total_cmp);
    r
}

/// The modulus of the zero of c0 + c1 x + c2 x² nearest to 0 (∞ when it has none).
fn nearest_zero(c0: f64, c1: f64, c2: f64) -> f64 {
    if c2 == 0.0 {
        return if c1 == 0.0 {
            f64::INFINITY
        } else {
            (c0 / c1).abs()
        };
    }
    let disc = c1 * c1 - 4.0 * c2 * c0;
    if disc < 0.0 {
        // Complex pair: |x|² = c0/c2.
        (c0 / c2).abs().sqrt()
    } else {
        quadratic_roots(c0, c1, c2)
            .iter()
            .map(|x| x.abs())
            .fold(f64::INFINITY, f64::min)
    }
}

/// The rear shoe's motion under a thrust that burns the vehicle's mass away.
#[derive(Debug, Clone, PartialEq)]
pub struct Rocket {
    zeta0: f64,
    stretches: Vec<Stretch>,
    /// Where the vehicle, once moving forward, stops (∞ if it does not before the horizon).
    t_stop: f64,
    /// When the burnt mass would reach the vehicle's (the motion's end), if it does first.
    t_spent: Option<f64>,
}

/// What drives a [`Rocket`].
#[derive(Debug, Clone, Copy)]
pub struct Burning<'a> {
    /// ζ(0), m.
    pub zeta0: f64,
    /// The vehicle's mass at t = 0, kg.
    pub m: f64,
    /// The thrust, piece by piece from t = 0.
    pub pieces: &'a [ThrustPiece],
    /// The axial share of the thrust (cos δ cos δ_t).
    pub axial: f64,
    /// c_e, m/s.
    pub exhaust_velocity: f64,
    /// g sin θ_E, m/s².
    pub w: f64,
    /// Held at rest until a P(t) exceeds m(t) w (the consistent convention).
    pub hold_down: bool,
    /// The motion is built until ζ passes this, m (the rear shoe's exit).
    pub reach: f64,
}

impl Rocket {
    /// The motion of `b`.
    pub fn new(b: &Burning) -> Self {
        let (ce, w, a, m) = (b.exhaust_velocity, b.w, b.axial, b.m);
        let t_start = if b.hold_down { hold_down_end(b) } else { 0.0 };
        let mut out = Rocket {
            zeta0: b.zeta0,
            stretches: Vec::new(),
            t_stop: f64::INFINITY,
            t_spent: None,
        };
        let (mut z, mut v) = (b.zeta0, 0.0);
        let mut forward = false;
        let mut burnt0 = 0.0;
        'pieces: for piece in b.pieces {
            let mut s = piece.t0;
            while s < piece.t1 {
                if out.stretches.len() >= MAX_STRETCHES {
                    out.t_spent = Some(s);
                    break 'pieces;
                }
                let tau = s - piece.t0;
                let bs = burnt0 + tau * (piece.p0 + 0.5 * piece.slope * tau) / ce;
                let ps = piece.p0 + piece.slope * tau;
                // m(σ) = M0 + M1 σ + M2 σ² from s.
                let (m0, m1, m2) = (m - bs, -ps / ce, -0.5 * piece.slope / ce);
                let burnt = [bs, ps / ce, 0.5 * piece.slope / ce];
                if m0 <= m * 1e-9 {
                    out.t_spent = Some(s);
                    break 'pieces;
                }
                if s < t_start {
                    let end = piece.t1.min(t_start);
                    let mut zc = [0.0; DEGREE + 3];
                    zc[0] = z;
                    out.stretches.push(Stretch {
                        t0: s,
                        t1: end,
                        z: zc,
                        v: [0.0; DEGREE + 2],
                        a: [0.0; DEGREE + 1],
                        b: burnt,
                    });
                    s = end;
                    continue;
                }
                // ζ̈ changes sign where a P = w m: end the stretch there, and well inside m's
                // radius of convergence.
                let critical = quadratic_roots(a * ps - w * m0, a * piece.slope - w * m1, -w * m2)
                    .into_iter()
                    .find(|&x| x > 1e-12);
                let mut end = piece.t1;
                for cut in [
                    s + REACH * nearest_zero(m0, m1, m2),
                    critical.map_or(end, |x| s + x),
                ] {
                    end = end.min(cut);
                }
                let stretch = series(
                    (s, end),
                    (z, v),
                    [a * ps, a * piece.slope],
                    [m0, m1, m2],
                    w,
                    burnt,
                );
                let len = end - s;
                out.stretches.push(stretch);
                if len.is_infinite() {
                    // A coast without thrust (ζ̈ = −w) or a level rail: it stops, if ever, where
                    // v + ζ̈ τ = 0.
                    let acc = stretch.a[0];
                    if acc < 0.0 {
                        out.t_stop = if forward || v > 0.0 { s - v / acc } else { s };
                    }
                    break 'pieces;
                }
                let [ze, ve, _] = stretch.state(end);
                if forward && ve <= 0.0 {
                    // ζ̇ is monotone here and positive at the start: one zero.
                    let (mut lo, mut hi) = (s, end);
                    for _ in 0..200 {
                        let mid = 0.5 * (lo + hi);
                        if mid <= lo || mid >= hi {
                            break;
                        }
                        if stretch.state(mid)[1] > 0.0 {
                            lo = mid
                        } else {
                            hi = mid
                        }
                    }
                    out.t_stop = hi;
                    break 'pieces;
                }
                forward |= ve > 0.0;
                (z, v) = (ze, ve);
                s = end;
                if forward && z >= b.reach {
                    break 'pieces;
                }
            }
            if piece.t1.is_finite() {
                let len = piece.t1 - piece.t0;
                burnt0 += len * (piece.p0 + 0.5 * piece.slope * len) / ce;
            }
        }
        out
    }

    /// When the vehicle stops on the rail (∞ if it does not).
    pub fn stop_time(&self) -> f64 {
        self.t_stop
    }

    /// When the propellant burnt would reach the vehicle's mass before the motion reaches its
    /// horizon, if it would.
    pub fn spent(&self) -> Option<f64> {
        self.t_spent
    }

    /// The stretch holding t, if t ≥ 0.
    #[inline(always)]
    fn find(&self, t: f64) -> Option<&Stretch> {
        let k = self.stretches.partition_point(|s| s.t0 <= t);
        k.checked_sub(1).map(|k| &self.stretches[k])
    }

    /// (ζ, ζ̇, ζ̈) at t.
    #[inline(always)]
    pub fn at(&self, t: f64) -> [f64; 3] {
        match self.find(t) {
            Some(s) => s.state(t),
            None => [self.zeta0, 0.0, 0.0],
        }
    }

    /// The propellant burnt by t, kg (0 before t = 0).
    #[inline(always)]
    pub fn burnt(&self, t: f64) -> f64 {
        self.find(t).map_or(0.0, |s| s.burnt(t))
    }

    /// [`Rocket::at`] and [`Rocket::burnt`] at [`LANES`] times at once (with the same bits):
    /// ζ, ζ̇, ζ̈ and the burnt mass, from one look-up of the stretch.
    #[inline(always)]
    pub fn at_lanes<V: Vector>(&self, t: [f64; LANES]) -> [V; 4] {
        match self.common(t) {
            Some(s) => {
                let tau = V::from_array(t) - V::splat(s.t0);
                let l = V::splat;
                [
                    horner(&s.z, tau),
                    horner(&s.v, tau),
                    horner(&s.a, tau),
                    l(s.b[0]) + tau * (l(s.b[1]) + tau * l(s.b[2])),
                ]
            }
            None => {
                let st = t.map(|t| {
                    let [z, zd, zdd] = self.at(t);
                    [z, zd, zdd, self.burnt(t)]
                });
                [0, 1, 2, 3].map(|k| V::from_array(st.map(|s| s[k])))
            }
        }
    }

    /// The stretch holding every one of the times, when one does.
    #[inline(always)]
    fn common(&self, t: [f64; LANES]) -> Option<&Stretch> {
        let k = self.stretches.partition_point(|s| s.t0 <= t[0]);
        let ok = k > 0
            && t.iter().all(|&x| {
                x >= self.stretches[k - 1].t0 && self.stretches.get(k).is_none_or(|n| x < n.t0)
            });
        ok.then(|| &self.stretches[k - 1])
    }

    /// The first time ζ reaches `target` (ahead of the start) moving forward; None when the
    /// vehicle stops, or its mass is spent, short of it.
    pub fn time_to_reach(&self, target: f64) -> Option<f64> {
        for (k, s) in self.stretches.iter().enumerate() {
            let end = s.t1.min(self.t_stop);
            let end = if end.is_finite() {
                end
            } else {
                // A coast that never stops (a level rail): far enough to pass the target.
                s.t0 + (target - s.z[0]).max(0.0) / s.z[1].max(1e-300) + 1.0
            };
            if s.state(end)[0] < target {
                if end >= self.t_stop || k + 1 == self.stretches.len() {
                    return None;
                }
                continue;
            }
            let (mut lo, mut hi) = (s.t0, end);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if mid <= lo || mid >= hi {
                    break;
                }
                if s.state(mid)[0] < target {
                    lo = mid
                } else {
                    hi = mid
                }
            }
            return Some(hi);
        }
        None
    }
}

/// The end of the hold-down: the first time a P(t) exceeds w m(t) (0 if it never does; the
/// caller has checked that the thrust exceeds the initial weight, so it does).
fn hold_down_end(b: &Burning) -> f64 {
    let (ce, w, a, m) = (b.exhaust_velocity, b.w, b.axial, b.m);
    let mut burnt0 = 0.0;
    for piece in b.pieces {
        // a P − w m on the piece, in powers of τ.
        let c0 = a * piece.p0 - w * (m - burnt0);
        let c1 = a * piece.slope + w * piece.p0 / ce;
        let c2 = 0.5 * w * piece.slope / ce;
        if c0 > 0.0 {
            return piece.t0;
        }
        let len = piece.t1 - piece.t0;
        if let Some(r) = quadratic_roots(c0, c1, c2)
            .into_iter()
            .find(|&r| r >= 0.0 && r < len && c1 + 2.0 * c2 * r > 0.0)
        {
            return piece.t0 + r;
        }
        if len.is_finite() {
            burnt0 += len * (piece.p0 + 0.5 * piece.slope * len) / ce;
        }
    }
    0.0
}

/// The stretch from s to `end` with state (z, v): ζ̈ = (A0 + A1 σ)/(M0 + M1 σ + M2 σ²) − w in powers of
/// σ = t − s, integrated twice.
fn series(
    (s, end): (f64, f64),
    (z, v): (f64, f64),
    [a0, a1]: [f64; 2],
    [m0, m1, m2]: [f64; 3],
    w: f64,
    b: [f64; 3],
) -> Stretch {
    let mut q = [0.0; DEGREE + 1];
    q[0] = a0 / m0;
    for n in 1..=DEGREE {
        let mut num = if n == 1 { a1 } else { 0.0 };
        num -= m1 * q[n - 1];
        if n >= 2 {
            num -= m2 * q[n - 2];
        }
        q[n] = num / m0;
    }
    let mut acc = q;
    acc[0] -= w;
    let mut vel = [0.0; DEGREE + 2];
    let mut pos = [0.0; DEGREE + 3];
    vel[0] = v;
    pos[0] = z;
    pos[1] = v;
    for (n, &f) in acc.iter().enumerate() {
        let k = (n + 1) as f64;
        vel[n + 1] = f / k;
        pos[n + 2] = f / (k * (k + 1.0));
    }
    Stretch {
        t0: s,
        t1: end,
        z: pos,
        v: vel,
        a: acc,
        b,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Lanes;

    /// Table 1's ramp with c_e = 800 m/s.
    fn table1(hold_down: bool) -> (Vec<ThrustPiece>, Rocket) {
        let pieces = vec![
            ThrustPiece {
                t0: 0.0,
                t1: 0.1,
                p0: 0.0,
                slope: 7e5,
            },
            ThrustPiece {
                t0: 0.1,
                t1: f64::INFINITY,
                p0: 7e4,
                slope: 0.0,
            },
        ];
        let r = Rocket::new(&Burning {
            zeta0: 0.1,
            m: 1600.0,
            pieces: &pieces,
            axial: 1.0,
            exhaust_velocity: 800.0,
            w: 9.81 * 0.5f64.sin(),
            hold_down,
            reach: 8.0,
        });
        (pieces, r)
    }

    /// ζ̇ is Tsiolkovsky's a c_e ln(m(t_s)/m(t)) − w (t − t_s) from the end of the hold-down,
    /// ζ̈ the rocket equation, and the burnt mass the impulse over c_e, at every time.
    #[test]
    fn the_stretches_solve_the_rocket_equation() {
        for hold_down in [false, true] {
            let (_, r) = table1(hold_down);
            let w = 9.81 * 0.5f64.sin();
            let impulse = |t: f64| {
                if t < 0.1 {
                    3.5e5 * t * t
                } else {
                    3.5e3 + 7e4 * (t - 0.1)
                }
            };
            let mass = |t: f64| 1600.0 - impulse(t) / 800.0;
            let thrust = |t: f64| if t < 0.1 { 7e5 * t } else { 7e4 };
            // The hold-down ends where 7e5 t = w m(t), a root of a quadratic.
            let (qa, qb, qc) = (w * 3.5e5 / 800.0, 7e5, -1600.0 * w);
            let ts = if hold_down {
                (-qb + (qb * qb - 4.0 * qa * qc).sqrt()) / (2.0 * qa)
            } else {
                0.0
            };
            for i in 0..=140 {
                let t = i as f64 * 0.005;
                let [_, zd, zdd] = r.at(t);
                assert!((r.burnt(t) - impulse(t) / 800.0).abs() < 1e-12, "{t}");
                if t <= ts {
                    continue;
                }
                let want = 800.0 * (mass(ts) / mass(t)).ln() - w * (t - ts);
                assert!((zd - want).abs() < 1e-11, "{hold_down} {t}: {zd} vs {want}");
                let acc = thrust(t) / mass(t) - w;
                assert!((zdd - acc).abs() < 1e-10, "{hold_down} {t}: {zdd} vs {acc}");
            }
            assert!(r.stop_time().is_infinite() && r.spent().is_none());
        }
    }

    /// The hold-down ends where the thrust first exceeds the weight of what is left, a root of
    /// a P = w m(t) on the ramp.
    #[test]
    fn the_hold_down_ends_where_the_thrust_meets_the_lightened_weight() {
        let (pieces, r) = table1(true);
        let w = 9.81 * 0.5f64.sin();
        let t = hold_down_end(&Burning {
            zeta0: 0.1,
            m: 1600.0,
            pieces: &pieces,
            axial: 1.0,
            exhaust_velocity: 800.0,
            w,
            hold_down: true,
            reach: 8.0,
        });
        let m = 1600.0 - 3.5e5 * t * t / 800.0;
        assert!((7e5 * t - w * m).abs() < 1e-9, "{t}");
        assert!(t < w * 1600.0 / 7e5);
        assert_eq!(r.at(0.5 * t), [0.1, 0.0, 0.0]);
        assert!(r.at(t + 1e-3)[0] > 0.1);
    }

    #[test]
    fn lanes_give_the_same_bits_as_one_by_one() {
        let (_, r) = table1(true);
        for t0 in [0.0, 0.001, 0.05, 0.0995, 0.1, 0.4] {
            let t = std::array::from_fn(|l| t0 + l as f64 * 3e-4);
            let [z, zd, zdd, b] = r.at_lanes::<Lanes>(t);
            for (l, &t) in t.iter().enumerate() {
                let got = [z, zd, zdd, b].map(|v| v.as_array()[l]);
                let s = r.at(t);
                assert_eq!(got, [s[0], s[1], s[2], r.burnt(t)], "t = {t}");
            }
        }
    }

    /// A motor that burns out on the rail coasts; on a slope it stops, at the zero of its speed.
    #[test]
    fn a_burnt_out_vehicle_coasts_and_stops() {
        let pieces = [
            ThrustPiece {
                t0: 0.0,
                t1: 0.2,
                p0: 3e4,
                slope: 0.0,
            },
            ThrustPiece {
                t0: 0.2,
                t1: f64::INFINITY,
                p0: 0.0,
                slope: 0.0,
            },
        ];
        let w = 9.81 * 0.5f64.sin();
        let r = Rocket::new(&Burning {
            zeta0: 0.0,
            m: 1000.0,
            pieces: &pieces,
            axial: 1.0,
            exhaust_velocity: 500.0,
            w,
            hold_down: false,
            reach: 1e3,
        });
        let v = 500.0 * (1000.0f64 / 988.0).ln() - w * 0.2;
        assert!((r.at(0.2)[1] - v).abs() < 1e-12);
        let stop = 0.2 + v / w;
        assert!((r.stop_time() - stop).abs() < 1e-12, "{}", r.stop_time());
        assert!(r.time_to_reach(r.at(stop)[0] + 1e-3).is_none());
        let half = r.at(0.3)[0];
        assert!((r.time_to_reach(half).unwrap() - 0.3).abs() < 1e-12);
    }

    /// A ramp that would burn the whole vehicle before it gets far ends where the mass is spent.
    #[test]
    fn a_burn_that_spends_the_vehicle_ends_the_motion() {
        let pieces = [ThrustPiece {
            t0: 0.0,
            t1: f64::INFINITY,
            p0: 2e4,
            slope: 0.0,
        }];
        let r = Rocket::new(&Burning {
            zeta0: 0.0,
            m: 100.0,
            pieces: &pieces,
            axial: 1.0,
            exhaust_velocity: 100.0,
            w: 9.0,
            hold_down: false,
            reach: 1e9,
        });
        let t = r.spent().expect("the mass runs out first");
        assert!(t <= 0.5 && t > 0.49, "{t}");
        assert!(r.time_to_reach(1e8).is_none());
    }
}
