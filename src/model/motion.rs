//! How the vehicle moves along the rail. The motion is prescribed (the rail's deflection does not
//! feed back into it), so position, speed and acceleration are closed forms — cubics at constant
//! mass, the rocket equation's series for a vehicle that burns its propellant
//! ([`super::rocket`]) — and the shoe exit times are found once, exactly, before any time
//! stepping: the integrator then lands a step on each of them.

use super::Conventions;
use super::lanes::{LANES, Vector};
use super::rocket::{Burning, Rocket, ThrustPiece};
use std::ops::{Add, Mul, Sub};

/// What drives the vehicle along the guideway.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum Drive {
    /// The paper's thrust curve: a linear ramp to P_max over t_b, then constant.
    #[default]
    Thrust,
    /// A motor's thrust curve (P_max and t_b do not apply).
    Motor(std::sync::Arc<super::ThrustCurve>),
    /// No thrust: the vehicle runs at this constant speed (m/s) from t = 0, for the classical
    /// moving-mass and moving-force checks.
    Speed(f64),
}

/// The closed-form motion ζ(t) of the rear shoe (absolute coordinate from the lower end).
#[derive(Debug, Clone, PartialEq)]
pub struct Kinematics {
    zeta0: f64,
    law: Law,
}

/// One piece of a motor's motion: its thrust is linear in time, so from t0 the motion is the
/// cubic ζ = z0 + v0 τ + a0 τ²/2 + j τ³/6, τ = t − t0.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Segment {
    t0: f64,
    z0: f64,
    v0: f64,
    a0: f64,
    j: f64,
}

impl Segment {
    #[inline]
    fn state(&self, t: f64) -> [f64; 3] {
        let tau = t - self.t0;
        [
            self.z0 + tau * (self.v0 + tau * (0.5 * self.a0 + tau * self.j / 6.0)),
            self.v0 + tau * (self.a0 + 0.5 * tau * self.j),
            self.a0 + tau * self.j,
        ]
    }

    /// The zeros of v(τ) = v0 + a0 τ + j τ²/2 in (0, len), in order.
    fn speed_zeros(&self, len: f64) -> Vec<f64> {
        let (a, b, c) = (0.5 * self.j, self.a0, self.v0);
        let mut out: Vec<f64> = if a == 0.0 {
            if b == 0.0 { vec![] } else { vec![-c / b] }
        } else {
            let disc = b * b - 4.0 * a * c;
            if disc < 0.0 {
                vec![]
            } else {
                // The stable pair of roots.
                let q = -0.5 * (b + b.signum() * disc.sqrt());
                let mut r = vec![q / a];
                if q != 0.0 {
                    r.push(c / q);
                }
                r
            }
        };
        out.retain(|&t| t > 0.0 && t < len);
        out.sort_by(f64::total_cmp);
        out
    }
}

#[derive(Debug, Clone, PartialEq)]
enum Law {
    Thrust {
        /// Motion starts here (0 in the paper convention, the end of hold-down otherwise), s.
        t_start: f64,
        /// Thrust ramp slope over mass, m/s³ (unused when t_b = 0).
        c: f64,
        /// g sin(theta_E), m/s².
        w: f64,
        /// End of the ramp, s (never before t_start).
        t_b: f64,
        /// Acceleration after the ramp, m/s².
        a1: f64,
        /// Position and speed at t_b.
        z_b: f64,
        v_b: f64,
        /// The ramp in τ = t − t_start: ζ = ζ0 + τ²(r2 + r3 τ), ζ̇ = τ(2 r2 + 3 r3 τ).
        r2: f64,
        r3: f64,
    },
    Speed(f64),
    /// A motor's curve: at rest until the first segment starts, then one cubic per piece of the
    /// curve, the last a coast without thrust; the vehicle stops at `t_stop` (∞ if never).
    Curve {
        segments: Vec<Segment>,
        t_stop: f64,
    },
    /// The ramp or a motor's curve with the mass burnt away (the rocket equation).
    Rocket(Rocket),
}

/// The pieces of a motion: at rest (hold-down), on the thrust ramp, after it (or at constant
/// speed).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Piece {
    Rest,
    Ramp,
    Cruise,
}

/// Position (m), speed (m/s) and acceleration (m/s²) of the rear shoe.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State {
    /// ζ, m.
    pub z: f64,
    /// ζ̇, m/s.
    pub zd: f64,
    /// ζ̈, m/s².
    pub zdd: f64,
}

impl Kinematics {
    /// Thrust-driven motion; `hold_down` keeps the vehicle at rest until the thrust exceeds the
    /// weight component (the consistent convention). The caller has checked P_max > m g sin θ.
    pub fn thrust(
        zeta0: f64,
        m: f64,
        p_max: f64,
        t_b: f64,
        g: f64,
        theta_e: f64,
        hold_down: bool,
    ) -> Self {
        let w = g * theta_e.sin();
        let t_start = if hold_down { t_b * m * w / p_max } else { 0.0 };
        let c = if t_b > 0.0 { p_max / (m * t_b) } else { 0.0 };
        let a1 = p_max / m - w;
        let mut k = Kinematics {
            zeta0,
            law: Law::Thrust {
                t_start,
                c,
                w,
                t_b: t_b.max(t_start),
                a1,
                z_b: zeta0,
                v_b: 0.0,
                r2: 0.5 * (c * t_start - w),
                r3: c / 6.0,
            },
        };
        let (z_b, v_b) = k.ramp(t_b.max(t_start));
        if let Law::Thrust {
            z_b: zb, v_b: vb, ..
        } = &mut k.law
        {
            *zb = z_b;
            *vb = v_b;
        }
        k
    }

    /// Motion under a motor's axial thrust `axial(t)` = its curve × thrust_scale × cos δ, with
    /// the curve's breakpoints `times`; `hold_down` keeps the vehicle at rest until the thrust
    /// first exceeds the weight component. The caller has checked that it does.
    pub fn curve(
        zeta0: f64,
        m: f64,
        times: &[f64],
        axial: impl Fn(f64) -> f64,
        g: f64,
        theta_e: f64,
        hold_down: bool,
    ) -> Self {
        let w = g * theta_e.sin();
        let weight = m * w;
        // Hold-down ends where the (linear) thrust crosses the weight in its piece.
        let t_start = if hold_down && weight > 0.0 {
            times
                .windows(2)
                .find_map(|p| {
                    let (f0, f1) = (axial(p[0]), axial(p[1]));
                    (f0 <= weight && f1 > weight)
                        .then(|| p[0] + (weight - f0) * (p[1] - p[0]) / (f1 - f0))
                })
                .unwrap_or(0.0)
        } else {
            0.0
        };
        let mut segments = Vec::with_capacity(times.len());
        let (mut z, mut v) = (zeta0, 0.0);
        let burn = times.last().copied().unwrap_or(0.0);
        for p in times.windows(2).filter(|p| p[1] > t_start) {
            let (t0, t1) = (p[0].max(t_start), p[1]);
            let (f0, f1) = (axial(t0), axial(t1));
            let seg = Segment {
                t0,
                z0: z,
                v0: v,
                a0: f0 / m - w,
                j: (f1 - f0) / (m * (t1 - t0)),
            };
            [z, v, _] = seg.state(t1);
            segments.push(seg);
        }
        segments.push(Segment {
            t0: burn.max(t_start),
            z0: z,
            v0: v,
            a0: -w,
            j: 0.0,
        });
        // The vehicle stops where its speed, once positive, returns to zero (the paper
        // convention's vehicle may first creep back while the thrust builds).
        let mut t_stop = f64::INFINITY;
        let mut forward = false;
        'pieces: for (k, seg) in segments.iter().enumerate() {
            let len = segments.get(k + 1).map_or(f64::INFINITY, |n| n.t0 - seg.t0);
            let mut last = 0.0;
            for root in seg.speed_zeros(len).into_iter().chain([len]) {
                let mid = if root.is_finite() {
                    0.5 * (last + root)
                } else {
                    last + 1.0
                };
                let moving = seg.state(seg.t0 + mid)[1] > 0.0;
                if forward && !moving {
                    t_stop = seg.t0 + last;
                    break 'pieces;
                }
                // Each interval between zeros of v has one sign: a stop is caught at the start
                // of the first backward interval after a forward one.
                forward |= moving;
                last = root;
            }
        }
        Kinematics {
            zeta0,
            law: Law::Curve { segments, t_stop },
        }
    }

    /// When a motor's vehicle stops on the rail (∞ for other drives or if it never does).
    pub fn stop_time(&self) -> f64 {
        match &self.law {
            Law::Curve { t_stop, .. } => *t_stop,
            Law::Rocket(r) => r.stop_time(),
            _ => f64::INFINITY,
        }
    }

    /// When the propellant burnt would reach the vehicle's mass before the motion passes the
    /// horizon it was built to, if it would (a burning vehicle only).
    pub fn spent(&self) -> Option<f64> {
        match &self.law {
            Law::Rocket(r) => r.spent(),
            _ => None,
        }
    }

    /// The propellant burnt by time t, kg: I(t)/c_e for a vehicle that burns it, else 0.
    #[inline(always)]
    pub fn burnt(&self, t: f64) -> f64 {
        match &self.law {
            Law::Rocket(r) => r.burnt(t),
            _ => 0.0,
        }
    }

    /// [`Kinematics::at_lanes`] with [`Kinematics::burnt`] beside it, at [`LANES`] times at
    /// once, with the same bits (one look-up of the rocket's stretch for both).
    #[inline(always)]
    pub fn burning_lanes<V: Vector>(&self, t: [f64; LANES]) -> [V; 4] {
        match &self.law {
            Law::Rocket(r) => r.at_lanes(t),
            _ => {
                let [z, zd, zdd] = self.at_lanes(t);
                [z, zd, zdd, V::zero()]
            }
        }
    }

    /// The motion of a vehicle that burns its propellant at exhaust velocity `exhaust_velocity`
    /// (m/s) as the drive's thrust (times thrust_scale) delivers its impulse, built until the
    /// rear shoe passes `reach` (m): the rocket equation ζ̈ = P cos δ cos δ_t/m(t) − g sin θ_E,
    /// with the consistent convention's hold-down while P cos δ cos δ_t ≤ m(t) g sin θ_E. At
    /// constant speed nothing burns and the motion is [`Kinematics::speed`].
    pub fn burning(
        p: &super::Params,
        drive: &Drive,
        conventions: Conventions,
        exhaust_velocity: f64,
        reach: f64,
    ) -> Self {
        let s = p.thrust_scale;
        let pieces: Vec<ThrustPiece> = match drive {
            Drive::Speed(v) => return Self::speed(p.zeta_r, *v),
            Drive::Thrust if p.t_b > 0.0 => vec![
                ThrustPiece {
                    t0: 0.0,
                    t1: p.t_b,
                    p0: 0.0,
                    slope: s * p.p_max / p.t_b,
                },
                ThrustPiece {
                    t0: p.t_b,
                    t1: f64::INFINITY,
                    p0: s * p.p_max,
                    slope: 0.0,
                },
            ],
            Drive::Thrust => vec![ThrustPiece {
                t0: 0.0,
                t1: f64::INFINITY,
                p0: s * p.p_max,
                slope: 0.0,
            }],
            Drive::Motor(curve) => {
                let pts = curve.points();
                let mut pieces: Vec<ThrustPiece> = pts
                    .windows(2)
                    .map(|w| ThrustPiece {
                        t0: w[0].0,
                        t1: w[1].0,
                        p0: s * w[0].1,
                        slope: s * (w[1].1 - w[0].1) / (w[1].0 - w[0].0),
                    })
                    .collect();
                pieces.push(ThrustPiece {
                    t0: curve.burn_time(),
                    t1: f64::INFINITY,
                    p0: 0.0,
                    slope: 0.0,
                });
                pieces
            }
        };
        Kinematics {
            zeta0: p.zeta_r,
            law: Law::Rocket(Rocket::new(&Burning {
                zeta0: p.zeta_r,
                m: p.m,
                pieces: &pieces,
                axial: p.axial_share(),
                exhaust_velocity,
                w: p.g * p.theta_e.sin(),
                hold_down: conventions == Conventions::Consistent,
                reach,
            })),
        }
    }

    /// Constant speed from t = 0.
    pub fn speed(zeta0: f64, v: f64) -> Self {
        Kinematics {
            zeta0,
            law: Law::Speed(v),
        }
    }

    /// The motion for a drive and a convention.
    pub fn new(p: &super::Params, drive: &Drive, conventions: Conventions) -> Self {
        let hold_down = conventions == Conventions::Consistent;
        // The axial part of a misaligned thrust drives the motion.
        let axial = p.thrust_scale * p.axial_share();
        match drive {
            Drive::Thrust => Self::thrust(
                p.zeta_r,
                p.m,
                p.p_max * axial,
                p.t_b,
                p.g,
                p.theta_e,
                hold_down,
            ),
            Drive::Motor(curve) => {
                let times: Vec<f64> = curve.points().iter().map(|q| q.0).collect();
                Self::curve(
                    p.zeta_r,
                    p.m,
                    &times,
                    |t| axial * curve.at(t),
                    p.g,
                    p.theta_e,
                    hold_down,
                )
            }
            Drive::Speed(v) => Self::speed(p.zeta_r, *v),
        }
    }

    /// Position and speed during the ramp (valid for t_start ≤ t ≤ t_b).
    #[inline]
    fn ramp(&self, t: f64) -> (f64, f64) {
        let [z, zd, _] = self.state_in(Piece::Ramp, t, |c| c);
        (z, zd)
    }

    /// The piece of the motion time t falls in.
    #[inline(always)]
    fn piece(&self, t: f64) -> Piece {
        match self.law {
            Law::Speed(_) | Law::Curve { .. } | Law::Rocket(_) => Piece::Cruise,
            Law::Thrust { t_start, t_b, .. } => {
                if t <= t_start {
                    Piece::Rest
                } else if t < t_b {
                    Piece::Ramp
                } else {
                    Piece::Cruise
                }
            }
        }
    }

    /// (ζ, ζ̇, ζ̈) at t in `piece`, for one time or a group of lanes (`k` makes a constant): one
    /// formula for both, so they round alike. On the ramp, the thrust c (t − t_start) +
    /// c t_start less the weight, integrated twice from rest; after it, constant acceleration.
    #[inline(always)]
    fn state_in<T>(&self, piece: Piece, t: T, k: impl Fn(f64) -> T) -> [T; 3]
    where
        T: Copy + Add<Output = T> + Sub<Output = T> + Mul<Output = T>,
    {
        match self.law {
            Law::Speed(v) => [k(self.zeta0) + k(v) * t, k(v), k(0.0)],
            // Evaluated one time at a time (see `at`), or by the rocket's own lanes.
            Law::Curve { .. } | Law::Rocket(_) => {
                unreachable!("a motor's motion is evaluated by Kinematics::at")
            }
            Law::Thrust {
                t_start,
                c,
                w,
                t_b,
                a1,
                z_b,
                v_b,
                r2,
                r3,
            } => match piece {
                Piece::Rest => [k(self.zeta0), k(0.0), k(0.0)],
                Piece::Ramp => {
                    let tau = t - k(t_start);
                    [
                        k(self.zeta0) + tau * tau * (k(r2) + k(r3) * tau),
                        tau * (k(2.0 * r2) + k(3.0 * r3) * tau),
                        k(c) * t - k(w),
                    ]
                }
                Piece::Cruise => {
                    let tau = t - k(t_b);
                    [
                        k(z_b) + k(v_b) * tau + k(0.5 * a1) * tau * tau,
                        k(v_b) + k(a1) * tau,
                        k(a1),
                    ]
                }
            },
        }
    }

    /// The state at time t (s). Inlined where it is called: the rigid guideway reads it every
    /// step, and a state returned from a call and read back whole stalls on store forwarding.
    #[inline(always)]
    pub fn at(&self, t: f64) -> State {
        let [z, zd, zdd] = match &self.law {
            Law::Curve { segments, .. } => {
                let k = segments.partition_point(|s| s.t0 <= t);
                match k {
                    0 => [self.zeta0, 0.0, 0.0],
                    _ => segments[k - 1].state(t),
                }
            }
            Law::Rocket(r) => r.at(t),
            _ => self.state_in(self.piece(t), t, |c| c),
        };
        State { z, zd, zdd }
    }

    /// [`Kinematics::at`] at [`LANES`] times at once, as vectors (ζ, ζ̇, ζ̈), with the same bits.
    /// Times in different pieces of the motion (at most twice a run) are evaluated one by one.
    #[inline(always)]
    pub fn at_lanes<V: Vector>(&self, t: [f64; LANES]) -> [V; 3] {
        if let Law::Rocket(r) = &self.law {
            let [z, zd, zdd, _] = r.at_lanes(t);
            return [z, zd, zdd];
        }
        let first = self.piece(t[0]);
        if matches!(self.law, Law::Curve { .. }) || t.iter().any(|&t| self.piece(t) != first) {
            let st = t.map(|t| self.at(t));
            return [
                V::from_array(st.map(|s| s.z)),
                V::from_array(st.map(|s| s.zd)),
                V::from_array(st.map(|s| s.zdd)),
            ];
        }
        self.state_in(first, V::from_array(t), V::splat)
    }

    /// The first time the rear shoe reaches `target` (m) moving forward; `target` must lie
    /// ahead of the start position. None when a motor's vehicle stops short of it.
    pub fn time_to_reach(&self, target: f64) -> Option<f64> {
        match &self.law {
            Law::Curve { segments, t_stop } => {
                // The first piece that ends past the target holds the one crossing (before
                // moving forward the vehicle is behind its start; after, ζ only grows).
                for (k, seg) in segments.iter().enumerate() {
                    let end = segments.get(k + 1).map_or(*t_stop, |n| n.t0.min(*t_stop));
                    let end = if end.is_finite() {
                        end
                    } else {
                        // A coast that never stops (a level rail): far enough to pass the target.
                        seg.t0 + (target - seg.z0).max(0.0) / seg.v0.max(1e-300) + 1.0
                    };
                    if seg.state(end)[0] < target {
                        if end >= *t_stop {
                            return None;
                        }
                        continue;
                    }
                    let (mut lo, mut hi) = (seg.t0, end);
                    for _ in 0..200 {
                        let mid = 0.5 * (lo + hi);
                        if mid <= lo || mid >= hi {
                            break;
                        }
                        if seg.state(mid)[0] < target {
                            lo = mid
                        } else {
                            hi = mid
                        }
                    }
                    return Some(hi);
                }
                None
            }
            Law::Rocket(r) => r.time_to_reach(target),
            _ => Some(self.time_to_reach_closed(target)),
        }
    }

    fn time_to_reach_closed(&self, target: f64) -> f64 {
        match self.law {
            Law::Curve { .. } | Law::Rocket(_) => unreachable!("handled by time_to_reach"),
            Law::Speed(v) => (target - self.zeta0) / v,
            Law::Thrust {
                t_start,
                c,
                w,
                t_b,
                a1,
                z_b,
                v_b,
                ..
            } => {
                if t_b > t_start && z_b >= target {
                    // Reached during the ramp: ζ rises monotonically after its minimum.
                    let t_min = if c > 0.0 {
                        (2.0 * w / c - t_start).clamp(t_start, t_b)
                    } else {
                        t_start
                    };
                    let (mut lo, mut hi) = (t_min, t_b);
                    for _ in 0..200 {
                        let mid = 0.5 * (lo + hi);
                        if mid <= lo || mid >= hi {
                            break;
                        }
                        if self.ramp(mid).0 < target {
                            lo = mid
                        } else {
                            hi = mid
                        }
                    }
                    hi
                } else {
                    let gap = target - z_b;
                    let root = (v_b * v_b + 2.0 * a1 * gap).sqrt();
                    let tau = if v_b > 0.0 {
                        2.0 * gap / (v_b + root)
                    } else {
                        (root - v_b) / a1
                    };
                    t_b + tau
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Params;

    #[test]
    fn paper_times_reproduce_table_1() {
        let p = Params::default();
        let k = Kinematics::new(&p, &Drive::Thrust, Conventions::Paper);
        let t_f = k.time_to_reach(p.zeta_f()).unwrap();
        let t_r = k.time_to_reach(p.zeta_f() + p.d).unwrap();
        assert!((t_f - 0.5136).abs() < 5e-5, "{t_f}");
        assert!((t_r - 0.6876).abs() < 5e-5, "{t_r}");
        assert!((k.at(t_f).z - p.zeta_f()).abs() < 1e-12);
        // The paper's eq. (1) with the state at t_b.
        let s = k.at(p.t_b);
        let a = p.p_max - p.m * p.g * p.theta_e.sin();
        let eq1 =
            p.t_b + p.m / a * ((s.zd.powi(2) + 2.0 / p.m * (p.zeta_f() - s.z) * a).sqrt() - s.zd);
        assert!((eq1 - t_f).abs() < 1e-12);
    }

    #[test]
    fn motion_is_continuous_and_differentiates() {
        let p = Params::default();
        for conv in [Conventions::Paper, Conventions::Consistent] {
            let k = Kinematics::new(&p, &Drive::Thrust, conv);
            let h = 1e-6;
            for i in 1..300 {
                let t = i as f64 * 2.3e-3;
                let (a, b, c) = (k.at(t - h), k.at(t), k.at(t + h));
                assert!(
                    ((c.z - a.z) / (2.0 * h) - b.zd).abs() < 1e-6,
                    "{conv:?} t={t}"
                );
                assert!(
                    ((c.zd - a.zd) / (2.0 * h) - b.zdd).abs() < 1e-3 + 1e-9,
                    "{conv:?} t={t}"
                );
            }
        }
    }

    #[test]
    fn hold_down_starts_when_thrust_exceeds_weight() {
        let p = Params::default();
        let k = Kinematics::new(&p, &Drive::Thrust, Conventions::Consistent);
        let t0 = p.t_b * p.m * p.g * p.theta_e.sin() / p.p_max;
        assert_eq!(k.at(0.5 * t0).z, p.zeta_r);
        assert!(k.at(t0 + 1e-3).z > p.zeta_r);
        let paper = Kinematics::new(&p, &Drive::Thrust, Conventions::Paper);
        assert!(
            paper.at(0.5 * t0).z < p.zeta_r,
            "the paper's vehicle creeps back first"
        );
    }

    #[test]
    fn lanes_give_the_same_bits_as_one_by_one() {
        use crate::model::Lanes;
        for conv in [Conventions::Paper, Conventions::Consistent] {
            let k = Kinematics::new(&Params::default(), &Drive::Thrust, conv);
            // Rest, ramp, after the ramp, and groups straddling the pieces.
            for t0 in [0.0, 0.001, 0.03, 0.0995, 0.1, 0.4] {
                let t = std::array::from_fn(|l| t0 + l as f64 * 3e-4);
                let [z, zd, zdd] = k.at_lanes::<Lanes>(t);
                for (l, t) in t.iter().enumerate() {
                    let s = k.at(*t);
                    let got = [z, zd, zdd].map(|v| v.as_array()[l]);
                    assert_eq!(got, [s.z, s.zd, s.zdd], "{conv:?} t = {t}");
                }
            }
        }
    }

    #[test]
    fn target_within_the_ramp_is_found() {
        let p = Params {
            t_b: 1.0,
            ..Params::default()
        };
        let k = Kinematics::new(&p, &Drive::Thrust, Conventions::Paper);
        let target = k.at(0.6).z;
        assert!((k.time_to_reach(target).unwrap() - 0.6).abs() < 1e-12);
        let s = Kinematics::speed(0.0, 20.0);
        assert_eq!(s.time_to_reach(8.0).unwrap(), 0.4);
    }
}
