//! The vehicle's mass as its motor burns (docs/model.md, "The burning vehicle"): the burnt mass
//! B(t) = I(t)/c_e, and what it leaves of the vehicle — m(t), the CG d1(t) and each plane's
//! inertia J(t) about the current CG — which every equation of the launch reads at its own
//! instant. The motion along the rail that B drives is [`super::rocket`]'s.
//!
//! Why here and not in the parameters: whether a launch burns at all depends on its drive (the
//! paper's ramp has no propellant mass, a motor file does), so it is resolved with the launch;
//! with no depletion none of this runs and every constant-mass result keeps its bits.

use super::lanes::{Arith, Vector};
use super::{Depletion, Derived, Drive, Launch, ParamError, Params, Vehicle};

/// The vehicle's mass properties at one instant in one plane: its mass (kg), its CG's distance
/// from the rear shoe (m), and that plane's moment of inertia about the current CG (kg·m²).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassState<T = f64> {
    /// m(t), kg.
    pub m: T,
    /// d1(t), m.
    pub d1: T,
    /// J(t) (or J_yaw(t) in plane t), kg·m².
    pub inertia: T,
}

/// How the propellant burnt changes the vehicle, in one plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Burn {
    /// c_e, m/s.
    pub exhaust_velocity: f64,
    /// m, d1 and this plane's inertia at t = 0.
    m: f64,
    d1: f64,
    inertia: f64,
    /// The propellant's offset ahead of the CG e (m), and e² m (kg·m²).
    offset: f64,
    offset2_m: f64,
    /// k_p², m².
    gyration2: f64,
}

/// The exhaust velocity a launch burns with, when it depletes: `exhaust_velocity` when given,
/// else a motor file's total impulse over its propellant mass; None with `mass_depletion` = 0,
/// at constant speed, or with nothing to take c_e from (the paper's ramp, a thrust table).
pub fn exhaust_velocity(p: &Params, drive: &Drive) -> Option<f64> {
    if p.mass_depletion == Depletion::Constant {
        return None;
    }
    let given = (p.exhaust_velocity > 0.0).then_some(p.exhaust_velocity);
    match drive {
        Drive::Speed(_) => None,
        Drive::Thrust => given,
        Drive::Motor(curve) => given.or_else(|| {
            let (impulse, propellant) = (curve.total_impulse(), curve.propellant()?);
            (impulse > 0.0).then(|| impulse / propellant)
        }),
    }
}

impl Burn {
    /// The burn of `p` at exhaust velocity `c_e` in a plane whose inertia is `inertia`.
    pub fn new(p: &Params, exhaust_velocity: f64, inertia: f64) -> Self {
        let e = p.propellant_offset;
        Burn {
            exhaust_velocity,
            m: p.m,
            d1: p.d1,
            inertia,
            offset: e,
            offset2_m: e * e * p.m,
            gyration2: p.propellant_gyration * p.propellant_gyration,
        }
    }

    /// What is left of the vehicle once `burnt` kg have burnt: m − B, d1 − B e/m(t) and
    /// J − B (k_p² + e² m/m(t)), the parallel-axis theorem written so that B = 0 gives m, d1 and
    /// J exactly (docs/model.md derives it).
    #[inline(always)]
    pub fn state<T: Arith>(&self, burnt: T, k: impl Fn(f64) -> T) -> MassState<T> {
        let m = k(self.m) - burnt;
        let inv_m = k(1.0) / m;
        MassState {
            m,
            d1: k(self.d1) - burnt * k(self.offset) * inv_m,
            inertia: k(self.inertia) - burnt * (k(self.gyration2) + k(self.offset2_m) * inv_m),
        }
    }
}

impl Launch {
    /// The vehicle's mass properties in this plane at time t (those of the parameters without
    /// depletion).
    pub fn mass_at(&self, t: f64) -> MassState {
        match &self.burn {
            None => MassState {
                m: self.params.m,
                d1: self.params.d1,
                inertia: self.plane.inertia,
            },
            Some(b) => b.state(self.kinematics.burnt(t), |x| x),
        }
    }

    /// The propellant burnt by time t, kg (0 without depletion).
    pub fn burnt_at(&self, t: f64) -> f64 {
        match &self.burn {
            None => 0.0,
            Some(_) => self.kinematics.burnt(t),
        }
    }

    /// The constants of eq. (8) at time t: [`Launch::derived`] without depletion, else those of
    /// the vehicle the propellant burnt by t leaves.
    #[inline]
    pub fn derived_at(&self, t: f64) -> Derived {
        match &self.burn {
            None => self.derived,
            Some(b) => {
                let mass = b.state(self.kinematics.burnt(t), |x| x);
                self.derived.with_mass(&self.params, mass, |x| x)
            }
        }
    }

    /// The vehicle the response reads at time t (see [`Vehicle`]).
    #[inline]
    pub fn vehicle_at(&self, t: f64) -> Vehicle {
        Vehicle::of(&self.derived_at(t), self.params.d, |x| x)
    }

    /// [`Launch::derived_at`] and [`Launch::vehicle_at`] of a launch that burns, for [`LANES`](super::LANES)
    /// instants at once by the propellant burnt at each
    /// ([`Kinematics::burning_lanes`](super::Kinematics::burning_lanes)), with the same bits.
    #[inline(always)]
    pub fn burning_lanes<V: Vector>(&self, burn: &Burn, burnt: V) -> (Derived<V>, Vehicle<V>) {
        let dv = self
            .derived
            .with_mass(&self.params, burn.state(burnt, V::splat), V::splat);
        (dv, Vehicle::of(&dv, self.params.d, V::splat))
    }

    /// Refuses a burn the vehicle cannot carry on the rail: its mass, CG or this plane's inertia
    /// out of range by tip-off (m(t) > 0, 0 ≤ d1(t) ≤ d, J(t) > 0, or J(t) = 0 kept by a
    /// vehicle given J = 0 that the burn does not change). Each moves monotonically with the
    /// burnt mass, so the state at t_R tells, and when the first of them leaves its range is
    /// found by bisection.
    pub(super) fn check_burn(&self) -> Result<(), ParamError> {
        let Some(burn) = &self.burn else {
            return Ok(());
        };
        let (p, t_r) = (&self.params, self.t_rear_off);
        let at = |t: f64| burn.state(self.kinematics.burnt(t), |x| x);
        // Which quantity is out of its range, if one is: 0 mass, 1 CG, 2 inertia.
        let fault = |s: &MassState| {
            [
                s.m > 0.0,
                s.d1 >= 0.0 && s.d1 <= p.d,
                s.inertia > 0.0 || (s.inertia == 0.0 && self.plane.inertia == 0.0),
            ]
            .iter()
            .position(|ok| !ok)
        };
        if fault(&at(t_r)).is_none() {
            return Ok(());
        }
        let (mut lo, mut hi) = (0.0, t_r);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            if fault(&at(mid)).is_none() {
                lo = mid
            } else {
                hi = mid
            }
        }
        let (first, end) = (fault(&at(hi)).unwrap_or(0), at(t_r));
        let inertia = match self.plane.axis {
            super::Axis::Pitch => "J(t), the pitch inertia about the current CG,",
            super::Axis::Yaw => "J_yaw(t), the yaw inertia about the current CG,",
        };
        let (what, value, unit, expected) = match first {
            0 => (
                "the vehicle's mass m(t)",
                end.m,
                "kg",
                "above 0 kg: the propellant burnt cannot outweigh the vehicle".to_string(),
            ),
            1 => (
                "the CG's distance from the rear shoe d1(t)",
                end.d1,
                "m",
                format!(
                    "from 0 to d = {} m, the CG between the shoes (propellant_offset = {} m \
                     moves it by -B propellant_offset/m(t) as B kg burn)",
                    p.d, p.propellant_offset
                ),
            ),
            _ => (
                inertia,
                end.inertia,
                "kg·m²",
                format!(
                    "above 0 kg·m² (the burn removes B (propellant_gyration² + \
                     propellant_offset² m/m(t)) from it, with propellant_gyration = {} m and \
                     propellant_offset = {} m)",
                    p.propellant_gyration, p.propellant_offset
                ),
            ),
        };
        Err(ParamError::BurnOutOfRange {
            what,
            t: hi,
            burnt: self.kinematics.burnt(hi),
            value,
            unit,
            t_rear_off: t_r,
            expected,
        })
    }
}

/// Refuses a motor whose propellant, burnt whole, would outweigh the vehicle that carries it.
pub fn check_motor(p: &Params, drive: &Drive, exhaust_velocity: f64) -> Result<(), ParamError> {
    if let Drive::Motor(curve) = drive {
        let burnt = p.thrust_scale * curve.total_impulse() / exhaust_velocity;
        if burnt >= p.m {
            return Err(ParamError::BurnsVehicle {
                motor: curve.name().to_string(),
                burnt,
                impulse: p.thrust_scale * curve.total_impulse(),
                exhaust_velocity,
                m: p.m,
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::ThrustCurve;
    use std::sync::Arc;

    /// c_e comes from the parameter, else the motor file; nothing burns at constant mass, at
    /// constant speed, or on the ramp without a given c_e.
    #[test]
    fn the_exhaust_velocity_is_given_or_read_from_the_motor() {
        let curve = ThrustCurve::new("M", vec![(0.1, 1e4), (1.0, 1e4), (1.1, 0.0)])
            .and_then(|c| c.with_masses(Some(5.0), Some(9.0)))
            .unwrap();
        let motor = Drive::Motor(Arc::new(curve.clone()));
        let p = Params::default();
        assert_eq!(
            exhaust_velocity(&p, &motor),
            Some(curve.total_impulse() / 5.0)
        );
        assert_eq!(exhaust_velocity(&p, &Drive::Thrust), None);
        assert_eq!(exhaust_velocity(&p, &Drive::Speed(3.0)), None);
        let given = Params {
            exhaust_velocity: 900.0,
            ..p
        };
        assert_eq!(exhaust_velocity(&given, &motor), Some(900.0));
        assert_eq!(exhaust_velocity(&given, &Drive::Thrust), Some(900.0));
        let constant = Params {
            mass_depletion: Depletion::Constant,
            ..given
        };
        assert_eq!(exhaust_velocity(&constant, &motor), None);
        let table = ThrustCurve::new("T", vec![(0.1, 1e4), (1.1, 0.0)]).unwrap();
        assert_eq!(exhaust_velocity(&p, &Drive::Motor(Arc::new(table))), None);
    }

    /// The vehicle the burn leaves is the parallel-axis theorem's: its inertia about the new
    /// CG, from J + m d1² − B (d_p² + k_p²) − m(t) d1(t)² about the rear shoe; nothing burnt
    /// gives the parameters' values exactly.
    #[test]
    fn what_is_left_is_the_parallel_axis_theorems_vehicle() {
        let p = Params {
            propellant_offset: -1.5,
            propellant_gyration: 0.3,
            ..Params::default()
        };
        let b = Burn::new(&p, 800.0, p.j);
        assert_eq!(
            b.state(0.0, |x| x),
            MassState {
                m: p.m,
                d1: p.d1,
                inertia: p.j
            }
        );
        let burnt = 56.0;
        let s = b.state(burnt, |x| x);
        let dp = p.d1 + p.propellant_offset;
        let m = p.m - burnt;
        let d1 = (p.m * p.d1 - burnt * dp) / m;
        let j = p.j + p.m * p.d1 * p.d1 - burnt * (dp * dp + 0.09) - m * d1 * d1;
        assert!((s.m - m).abs() < 1e-12);
        assert!((s.d1 - d1).abs() < 1e-12, "{} vs {d1}", s.d1);
        assert!((s.inertia - j).abs() < 1e-9, "{} vs {j}", s.inertia);
    }
}
