//! How the vehicle moves along the rail. The motion is prescribed (the rail's deflection does not
//! feed back into it), so position, speed and acceleration are closed forms, and the shoe exit
//! times are found once, exactly, before any time stepping: the integrator then lands a step on
//! each of them.

use super::Conventions;
use super::lanes::{LANES, Vector};
use std::ops::{Add, Mul, Sub};

/// What drives the vehicle along the guideway.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Drive {
    /// The paper's thrust curve: a linear ramp to P_max over t_b, then constant.
    #[default]
    Thrust,
    /// No thrust: the vehicle runs at this constant speed (m/s) from t = 0, for the classical
    /// moving-mass and moving-force checks.
    Speed(f64),
}

/// The closed-form motion ζ(t) of the rear shoe (absolute coordinate from the lower end).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kinematics {
    zeta0: f64,
    law: Law,
}

#[derive(Debug, Clone, Copy, PartialEq)]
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

    /// Constant speed from t = 0.
    pub fn speed(zeta0: f64, v: f64) -> Self {
        Kinematics {
            zeta0,
            law: Law::Speed(v),
        }
    }

    /// The motion for a drive and a convention.
    pub fn new(p: &super::Params, drive: Drive, conventions: Conventions) -> Self {
        match drive {
            // The axial part of a misaligned thrust drives the motion.
            Drive::Thrust => Self::thrust(
                p.zeta_r,
                p.m,
                p.p_max * p.thrust_angle.cos(),
                p.t_b,
                p.g,
                p.theta_e,
                conventions == Conventions::Consistent,
            ),
            Drive::Speed(v) => Self::speed(p.zeta_r, v),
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
            Law::Speed(_) => Piece::Cruise,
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

    /// The state at time t (s).
    #[inline]
    pub fn at(&self, t: f64) -> State {
        let [z, zd, zdd] = self.state_in(self.piece(t), t, |c| c);
        State { z, zd, zdd }
    }

    /// [`Kinematics::at`] at [`LANES`] times at once, as vectors (ζ, ζ̇, ζ̈), with the same bits.
    /// Times in different pieces of the motion (at most twice a run) are evaluated one by one.
    #[inline(always)]
    pub fn at_lanes<V: Vector>(&self, t: [f64; LANES]) -> [V; 3] {
        let first = self.piece(t[0]);
        if t.iter().any(|&t| self.piece(t) != first) {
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
    /// ahead of the start position.
    pub fn time_to_reach(&self, target: f64) -> f64 {
        match self.law {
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
        let k = Kinematics::new(&p, Drive::Thrust, Conventions::Paper);
        let t_f = k.time_to_reach(p.zeta_f());
        let t_r = k.time_to_reach(p.zeta_f() + p.d);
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
            let k = Kinematics::new(&p, Drive::Thrust, conv);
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
        let k = Kinematics::new(&p, Drive::Thrust, Conventions::Consistent);
        let t0 = p.t_b * p.m * p.g * p.theta_e.sin() / p.p_max;
        assert_eq!(k.at(0.5 * t0).z, p.zeta_r);
        assert!(k.at(t0 + 1e-3).z > p.zeta_r);
        let paper = Kinematics::new(&p, Drive::Thrust, Conventions::Paper);
        assert!(
            paper.at(0.5 * t0).z < p.zeta_r,
            "the paper's vehicle creeps back first"
        );
    }

    #[test]
    fn lanes_give_the_same_bits_as_one_by_one() {
        use crate::model::Lanes;
        for conv in [Conventions::Paper, Conventions::Consistent] {
            let k = Kinematics::new(&Params::default(), Drive::Thrust, conv);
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
        let k = Kinematics::new(&p, Drive::Thrust, Conventions::Paper);
        let target = k.at(0.6).z;
        assert!((k.time_to_reach(target) - 0.6).abs() < 1e-12);
        let s = Kinematics::speed(0.0, 20.0);
        assert_eq!(s.time_to_reach(8.0), 0.4);
    }
}
