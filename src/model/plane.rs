//! The two bending planes (docs/model.md, "Two planes"). To first order in the small transverse
//! motions the guideway bends independently in its two principal planes and the vehicle pitches
//! and yaws independently, so a launch is the paper's planar model solved once per plane on one
//! shared motion along the rail. This module holds what differs between the planes — gravity's
//! component, the bending stiffness, the inertia, the transverse thrust and the crosswind's share
//! — and the crosswind itself; everything else (ρA, ξ, L, the shoes, N, dt, the motion and its
//! event times) is shared, which is what lets the planes' samples line up one for one.
//!
//! Frame (axes down-range, left, up; θ_E the inclination, φ the rail's roll about its axis):
//! e1 = (cos θ_E, 0, sin θ_E) up the rail, e2 = (0, −1, 0) to the right, e3 = (sin θ_E, 0,
//! −cos θ_E) below the rail axis; plane n's transverse direction is n = cos φ e3 + sin φ e2
//! (towards the rail), plane t's t = cos φ e2 − sin φ e3.

use super::{Lanes, Params, Vector};
use std::f64::consts::FRAC_PI_2;

/// Which of the two bending planes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Axis {
    /// Plane n (e1, n): the paper's plane, the vehicle's pitch θ̄, the guideway's EI.
    Pitch,
    /// Plane t (e1, t): the vehicle's yaw ψ̄, the guideway's EI_lateral.
    Yaw,
}

/// sin and cos of an angle, exact (0 and ±1) at the multiples of 90°: a rail rolled by 90° or
/// 180°, or a wind from straight ahead, must put exactly nothing in the other plane (sin π is
/// 1.2e-16 in floating point, not 0), so that the plane is not run and the symmetry checks hold
/// to the bit. An angle within a few ulps of k·π/2 is read as it: 90 deg given in degrees
/// converts to within an ulp of π/2, and the difference from the exact sin/cos there is below
/// 1e-15 relative.
pub fn quarter_sin_cos(angle: f64) -> (f64, f64) {
    let q = angle / FRAC_PI_2;
    let k = q.round();
    if k.abs() < 1e15 && (q - k).abs() <= 4.0 * f64::EPSILON * k.abs().max(1.0) {
        match (k as i64).rem_euclid(4) {
            0 => (0.0, 1.0),
            1 => (1.0, 0.0),
            2 => (0.0, -1.0),
            _ => (-1.0, 0.0),
        }
    } else {
        angle.sin_cos()
    }
}

/// One plane's share of a launch's inputs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plane {
    /// Which plane.
    pub axis: Axis,
    /// Gravity's component normal to the rail in this plane, m/s²: g cos θ_E cos φ in plane n,
    /// −g cos θ_E sin φ in plane t.
    pub gbar: f64,
    /// The share of the rail's own weight that bends this plane: cos φ (n) or −sin φ (t).
    pub weight_share: f64,
    /// The guideway's flexural rigidity in this plane, N·m².
    pub ei: f64,
    /// The vehicle's moment of inertia about its CG in this plane (pitch or yaw), kg·m².
    pub inertia: f64,
    /// The transverse share of the thrust: sin δ cos δ_t (n) or sin δ_t (t).
    pub thrust_sin: f64,
    /// The thrust line's arm about the CG in this plane, m.
    pub arm: f64,
    /// The crosswind's normal force per m/s of airspeed, ½ ρ S C_Nα W_j, N·s/m (0 without one).
    pub wind: f64,
}

impl Plane {
    /// The plane `axis` of the parameters `p`.
    pub fn of(p: &Params, axis: Axis) -> Self {
        let (s_roll, c_roll) = quarter_sin_cos(p.rail_roll);
        // g cos θ_E, then the roll's share: the plane n of an unrolled rail has the bits the
        // planar model had (a product with 1.0 is exact).
        let g = p.g * p.theta_e.cos();
        let wind = Wind::of(p);
        match axis {
            Axis::Pitch => Plane {
                axis,
                gbar: g * c_roll,
                weight_share: c_roll,
                ei: p.ei,
                inertia: p.j,
                thrust_sin: p.thrust_angle.sin() * p.thrust_angle_lateral.cos(),
                arm: p.thrust_arm,
                wind: wind.coefficient * wind.normal[0],
            },
            Axis::Yaw => Plane {
                axis,
                gbar: g * -s_roll,
                weight_share: -s_roll,
                ei: p.ei_lateral.unwrap_or(p.ei),
                inertia: p.j_yaw.unwrap_or(p.j),
                thrust_sin: p.thrust_angle_lateral.sin(),
                arm: p.thrust_arm_lateral,
                wind: wind.coefficient * wind.normal[1],
            },
        }
    }
}

/// The crosswind: a steady horizontal wind of speed W from wind_from ψ_w, W_vec = W (−cos ψ_w,
/// sin ψ_w, 0), seen by the vehicle moving up the rail at ζ̇ as V_air = W_vec − ζ̇ e1. Its normal
/// force in plane j is F_j = ½ ρ S C_Nα |V_air| W_j at the centre of pressure. Neglected: the
/// vehicle's own transverse velocity and rotation in V_air, axial drag, gusts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wind {
    /// ½ ρ S C_Nα, N·s²/m² (0: no aerodynamic load).
    pub coefficient: f64,
    /// W_a = W_vec·e1, m/s.
    pub axial: f64,
    /// W_n = W_vec·n and W_t = W_vec·t, m/s.
    pub normal: [f64; 2],
    /// The centre of pressure's distance ahead of the CG, m.
    pub cp: f64,
}

impl Wind {
    /// The wind of `p`; without an aerodynamic load (S, C_Nα, ρ or W zero) every component is 0.
    pub fn of(p: &Params) -> Self {
        let coefficient = 0.5 * p.air_density * p.aero_area * p.aero_cn_alpha;
        if coefficient == 0.0 || p.wind_speed == 0.0 {
            return Wind {
                coefficient: 0.0,
                axial: 0.0,
                normal: [0.0; 2],
                cp: p.aero_cp,
            };
        }
        let w = p.wind_speed;
        let (s_from, c_from) = quarter_sin_cos(p.wind_from);
        let (s_roll, c_roll) = quarter_sin_cos(p.rail_roll);
        let (s_inc, c_inc) = p.theta_e.sin_cos();
        // W_vec·e2 and W_vec·e3.
        let (w2, w3) = (-w * s_from, -w * c_from * s_inc);
        Wind {
            coefficient,
            axial: -w * c_from * c_inc,
            normal: [c_roll * w3 + s_roll * w2, c_roll * w2 - s_roll * w3],
            cp: p.aero_cp,
        }
    }

    /// |V_air| = sqrt((W_a − ζ̇)² + W_n² + W_t²) at speed ζ̇ along the rail, m/s:
    /// [`Wind::airspeed_lanes`] in every lane.
    pub fn airspeed(&self, zd: f64) -> f64 {
        super::lane0([self.airspeed_lanes(Lanes::splat(zd))])[0]
    }

    /// |V_air| at [`super::LANES`] speeds at once.
    #[inline(always)]
    pub fn airspeed_lanes<V: Vector>(&self, zd: V) -> V {
        let a = V::splat(self.axial) - zd;
        let [n, t] = self.normal;
        (a * a + V::splat(n * n + t * t)).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quarter_turns_are_exact() {
        for (deg, want) in [
            (0.0, (0.0, 1.0)),
            (90.0, (1.0, 0.0)),
            (180.0, (0.0, -1.0)),
            (270.0, (-1.0, 0.0)),
            (-90.0, (-1.0, 0.0)),
            (360.0, (0.0, 1.0)),
            (450.0, (1.0, 0.0)),
        ] {
            let got = quarter_sin_cos(f64::to_radians(deg));
            assert_eq!(got, want, "{deg} deg");
            let parsed = deg * (std::f64::consts::PI / 180.0);
            assert_eq!(quarter_sin_cos(parsed), want, "{deg} deg parsed");
        }
        let x = 0.3;
        assert_eq!(quarter_sin_cos(x), x.sin_cos());
        let off = FRAC_PI_2 + 1e-9;
        assert_eq!(quarter_sin_cos(off), off.sin_cos());
    }

    /// The frame: a head wind blows down the rail (W_a < 0) and lifts the vehicle on top of an
    /// inclined rail off it (W_n < 0); a tail wind presses it on; a wind from the right blows
    /// to the left (W_t < 0, t being the right); |W_vec| = W in any roll.
    #[test]
    fn the_wind_components_follow_the_frame() {
        let base = Params {
            wind_speed: 10.0,
            aero_area: 0.2,
            ..Params::default()
        };
        let at = |from: f64, roll: f64| {
            Wind::of(&Params {
                wind_from: f64::to_radians(from),
                rail_roll: f64::to_radians(roll),
                ..base
            })
        };
        let (s, c) = base.theta_e.sin_cos();
        let head = at(0.0, 0.0);
        assert_eq!((head.axial, head.normal), (-10.0 * c, [-10.0 * s, 0.0]));
        let tail = at(180.0, 0.0);
        assert!(tail.normal[0] > 0.0 && tail.axial > 0.0);
        assert_eq!(at(90.0, 0.0).normal, [0.0, -10.0]);
        // The rail on the vehicle's right: its n is the right, so a wind from the right blows
        // away from the rail; slung, up is towards the rail.
        assert_eq!(at(90.0, 90.0).normal, [-10.0, 0.0]);
        assert_eq!(at(0.0, 180.0).normal[0], 10.0 * s);
        for (from, roll) in [(37.0, 0.0), (200.0, 55.0), (300.0, 170.0)] {
            let w = at(from, roll);
            let [n, t] = w.normal;
            let len = (w.axial * w.axial + n * n + t * t).sqrt();
            assert!((len - 10.0).abs() < 1e-12, "{from} {roll}: {len}");
        }
        let calm = Wind::of(&Params {
            aero_area: 0.0,
            ..base
        });
        assert_eq!((calm.coefficient, calm.normal), (0.0, [0.0; 2]));
    }

    /// Plane n of an unrolled rail is the planar model's: the same ḡ bits; plane t carries
    /// nothing of gravity; rolled by 90° the two trade places exactly.
    #[test]
    fn the_planes_share_gravity_by_the_roll() {
        let p = Params::default();
        let (n, t) = (Plane::of(&p, Axis::Pitch), Plane::of(&p, Axis::Yaw));
        assert_eq!(n.gbar, p.g * p.theta_e.cos());
        assert_eq!(t.gbar, 0.0);
        assert_eq!((t.ei, t.inertia), (p.ei, p.j));
        let side = Params {
            rail_roll: f64::to_radians(90.0),
            ei_lateral: Some(3e6),
            j_yaw: Some(5000.0),
            ..p
        };
        let (n, t) = (Plane::of(&side, Axis::Pitch), Plane::of(&side, Axis::Yaw));
        assert_eq!((n.gbar, t.gbar), (0.0, -(p.g * p.theta_e.cos())));
        assert_eq!((t.ei, t.inertia), (3e6, 5000.0));
    }
}
