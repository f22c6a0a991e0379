//! The inputs of one simulation, named as in docs/model.md's symbol table so that the CLI, spec files and
//! results all speak the same names. `Default` is the paper's Table 1; [`PARAMS`] is the one
//! table every reader of a parameter goes through (names, units, ranges, accessors), so that
//! adding a parameter is one entry there plus its physics.

use serde::{Deserialize, Serialize};
use thiserror::Error;

mod defs;
pub use defs::*;

/// The parameters of one launch: guideway, vehicle, thrust and solver. A parameter missing when
/// read back (a sweep.json written before it existed) takes the value that reproduces what older
/// versions computed: its default, except `mass_depletion`, whose default depletes a motor's
/// mass and which reads back as 0 (constant mass, all that older versions knew).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Params {
    /// Flexural rigidity of the guideway, N·m² (> 0; default 1.2e7).
    #[serde(rename = "EI")]
    pub ei: f64,
    /// Mass per unit length of the guideway, kg/m (> 0; default 150).
    #[serde(rename = "rho_A")]
    pub rho_a: f64,
    /// Modal damping ratio, the same for every mode (0 ≤ xi < 1; default 0.03).
    pub xi: f64,
    /// Guideway length, the simply supported span, m (> 0; default 8.0).
    #[serde(rename = "L")]
    pub l: f64,
    /// Inclination of the guideway, rad (0 ≤ theta_E < π/2; default 0.5).
    #[serde(rename = "theta_E")]
    pub theta_e: f64,
    /// Vehicle mass, kg (> 0; default 1600).
    pub m: f64,
    /// Vehicle pitch moment of inertia about its CG, kg·m² (≥ 0; default 4700).
    #[serde(rename = "J")]
    pub j: f64,
    /// Distance between the rear and the front shoe, m (> 0; default 3.7).
    pub d: f64,
    /// Distance from the rear shoe to the CG, m (0 ≤ d1 ≤ d; default 2.5).
    pub d1: f64,
    /// Rear-shoe position at t = 0, from the lower end, m (≥ 0; default 0.1).
    #[serde(rename = "zeta_R")]
    pub zeta_r: f64,
    /// Thrust build-up time, s (≥ 0; default 0.1).
    pub t_b: f64,
    /// Thrust after build-up, N (must exceed m g sin theta_E; default 7.0e4).
    #[serde(rename = "P_max")]
    pub p_max: f64,
    /// Gravitational acceleration, m/s² (> 0; default 9.81).
    pub g: f64,
    /// Time step, s (> 0; default 8e-4, not Table 1's 1e-4: with the scheme's second-order
    /// corrections and the plan below it keeps max_pitch_rate within 0.1 % of its dt → 0 limit
    /// over the design box). The two-shoe phase takes steps of at most dt, its last 32 dt
    /// steps of dt/8; the tip-off phase steps of dt/6, its last 4 of them cut in four. On a
    /// rough running surface (sine, random or measured profile) both phases take steps of at
    /// most min(dt, 2e-4), their last 16 cut in four, except where the shoes are slow in the
    /// two-shoe phase: there a step grows up to dt while they take 128 steps or more over the
    /// shortest wavelength (docs/model.md, "The time step").
    pub dt: f64,
    /// Number of guideway modes (1 ≤ N ≤ 2000; default 24, chosen for the contact forces: the
    /// paper's 10 converges the pitch rate but leaves the least forces up to 4 % off).
    #[serde(rename = "N")]
    pub n: usize,
    /// Thrust misalignment: angle between the thrust line and the vehicle axis, rad, positive
    /// turning the thrust towards the rail (|δ| < π/2; default 0, the paper's aligned thrust).
    pub thrust_angle: f64,
    /// Thrust misalignment: perpendicular distance of the thrust line from the CG, m, positive
    /// when the thrust's moment about the CG is nose-down (default 0).
    pub thrust_arm: f64,
    /// Multiplies any thrust, the ramp or a motor's curve (> 0; default 1): a motor's impulse
    /// spread, or a throttled test.
    pub thrust_scale: f64,
    /// `rail` (0, the paper's): the thrust acts along the rail; `body` (1): along the vehicle's
    /// axis, so its normal component follows the vehicle's pitch (default `rail`).
    pub thrust_direction: ThrustDirection,
    /// Rail irregularity: amplitude of a sinusoidal running surface r(x) = A sin(2πx/λ + φ), m,
    /// positive towards the rail (default 0, a straight rail).
    pub rail_amplitude: f64,
    /// Rail irregularity: its wavelength λ, m (> 0; default 1).
    pub rail_wavelength: f64,
    /// Rail irregularity: its phase φ at x = 0, rad (default 0).
    pub rail_phase: f64,
    /// Random rail: level S0 of the one-sided PSD S(Ω) = S0 (Ω / 1 rad/m)^(−w), m³/rad
    /// (≥ 0; default 0, no random profile).
    pub rail_psd: f64,
    /// Random rail: the PSD's exponent w (default 2).
    pub rail_psd_exponent: f64,
    /// Random rail: shortest and longest wavelength in the profile, m (defaults 0.5 and 20).
    pub rail_lambda_min: f64,
    pub rail_lambda_max: f64,
    /// Random rail: number K of cosines in the profile (default 64).
    pub rail_components: usize,
    /// Random rail: seed of the cosines' phases (default 0).
    pub rail_seed: u64,
    /// `Sag` (1) adds the rail's static sag under its own weight to the running surface, in
    /// both bending planes (default `Weightless` (0), the paper's rail).
    pub rail_self_weight: SelfWeight,
    /// The rail's roll φ about its axis, rad: 0 puts the vehicle on top of the rail (the
    /// paper's), π/2 the rail on the vehicle's right, π slings the vehicle under it (any finite
    /// angle; default 0). Gravity's normal component is g cos θ_E cos φ in plane n (pitch) and
    /// −g cos θ_E sin φ in plane t (yaw).
    pub rail_roll: f64,
    /// The guideway's lateral flexural rigidity (plane t), N·m² (> 0 when given; `None`, the
    /// default, is "as EI": the parameter table reads it as EI's value).
    #[serde(rename = "EI_lateral")]
    pub ei_lateral: Option<f64>,
    /// The vehicle's yaw moment of inertia about its CG, kg·m² (> 0 when given; `None`, the
    /// default, is "as J").
    #[serde(rename = "J_yaw")]
    pub j_yaw: Option<f64>,
    /// Lateral thrust misalignment δ_t, rad, positive turning the thrust towards +t (the right
    /// with the rail on top); |δ_t| < π/2, default 0. The axial force is P cos δ cos δ_t.
    pub thrust_angle_lateral: f64,
    /// Lateral thrust misalignment: arm e_t, m, positive for a nose-towards-+t (yaw) moment
    /// P e_t about the CG (default 0).
    pub thrust_arm_lateral: f64,
    /// Lateral running surface: amplitude of r_t(x) = A sin(2πx/λ + φ), m, positive towards +t
    /// (default 0).
    pub rail_lateral_amplitude: f64,
    /// Lateral running surface: its wavelength λ, m (> 0; default 1).
    pub rail_lateral_wavelength: f64,
    /// Lateral running surface: its phase at x = 0, rad (default 0).
    pub rail_lateral_phase: f64,
    /// Random lateral rail: the PSD level S0, m³/rad (≥ 0; default 0, none). It takes the
    /// vertical profile's exponent, wavelengths and count; its phases come from its own stream
    /// of rail_seed, so the two profiles are independent.
    pub rail_lateral_psd: f64,
    /// Crosswind: speed of the (horizontal) wind, m/s (≥ 0; default 0).
    pub wind_speed: f64,
    /// Crosswind: the direction the wind comes from, rad, measured from the launch azimuth
    /// towards the right (0: a head wind, π/2: from the right; default 0).
    pub wind_from: f64,
    /// Crosswind: density of the air, kg/m³ (≥ 0; default 1.225, sea level).
    pub air_density: f64,
    /// The vehicle's aerodynamic reference area S, m² (≥ 0; default 0: no aerodynamic load).
    pub aero_area: f64,
    /// The vehicle's normal-force slope C_Nα per radian of angle of attack, 1/rad (≥ 0;
    /// default 2, slender-body theory's value for any nose; fins add to it).
    pub aero_cn_alpha: f64,
    /// The centre of pressure's distance ahead of the CG, m (negative behind it; default 0).
    pub aero_cp: f64,
    /// `Burn` (1, the default): the vehicle's mass, CG and inertia follow the propellant burnt
    /// when the exhaust velocity is known; `Constant` (0): the mass is held constant, as the
    /// paper does. Missing from a sweep.json written before it existed, it reads as 0.
    #[serde(default = "Depletion::legacy")]
    pub mass_depletion: Depletion,
    /// The effective exhaust velocity c_e, m/s: the burnt mass is the impulse delivered over
    /// it (≥ 0; 0, the default, takes a motor file's total impulse over its propellant mass,
    /// and means no depletion for the paper's ramp or a thrust table without masses).
    pub exhaust_velocity: f64,
    /// How far the propellant's CG sits ahead of the vehicle's CG at t = 0, m (default 0: the
    /// CG does not move as it burns).
    pub propellant_offset: f64,
    /// The propellant's radius of gyration about its own CG, m (≥ 0; default 0, a point mass).
    pub propellant_gyration: f64,
}

/// Which way the thrust acts (the parameter `thrust_direction`; written 0/1 in sweep.json, named
/// `rail`/`body` on the command line and in specs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(into = "u8", try_from = "u8")]
pub enum ThrustDirection {
    /// Along the rail (the paper's).
    #[default]
    Rail,
    /// Along the vehicle's axis: its normal component follows the pitch.
    Body,
}

/// Whether the running surface carries the rail's sag under its own weight (the parameter
/// `rail_self_weight`, 0 or 1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(into = "u8", try_from = "u8")]
pub enum SelfWeight {
    /// The paper's weightless rail.
    #[default]
    Weightless,
    /// The static sag under the rail's own weight is added to the running surface.
    Sag,
}

/// A two-valued switch stored as 0 or 1, in the parameter table and in sweep.json.
macro_rules! switch_u8 {
    ($t:ty, $off:path, $on:path, $name:literal) => {
        impl From<$t> for u8 {
            fn from(v: $t) -> u8 {
                match v {
                    $off => 0,
                    $on => 1,
                }
            }
        }
        impl TryFrom<u8> for $t {
            type Error = String;
            fn try_from(v: u8) -> Result<Self, String> {
                match v {
                    0 => Ok($off),
                    1 => Ok($on),
                    _ => Err(format!("{}: {v} is not 0 or 1", $name)),
                }
            }
        }
        impl $t {
            /// From a value the parameter table has already checked (0 or 1).
            fn from_checked(v: f64) -> Self {
                if v == 0.0 { $off } else { $on }
            }
        }
    };
}
switch_u8!(
    ThrustDirection,
    ThrustDirection::Rail,
    ThrustDirection::Body,
    "thrust_direction"
);
/// Whether the vehicle's mass follows the propellant burnt (the parameter `mass_depletion`, 0
/// or 1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(into = "u8", try_from = "u8")]
pub enum Depletion {
    /// The paper's constant mass.
    Constant,
    /// m(t), d1(t) and J(t) follow the propellant burnt, when the exhaust velocity is known.
    #[default]
    Burn,
}

impl Depletion {
    /// What a sweep.json written before the parameter existed meant: constant mass.
    fn legacy() -> Self {
        Depletion::Constant
    }
}

switch_u8!(
    Depletion,
    Depletion::Constant,
    Depletion::Burn,
    "mass_depletion"
);
switch_u8!(
    SelfWeight,
    SelfWeight::Weightless,
    SelfWeight::Sag,
    "rail_self_weight"
);

impl Default for Params {
    fn default() -> Self {
        Params {
            ei: 1.2e7,
            rho_a: 150.0,
            xi: 0.03,
            l: 8.0,
            theta_e: 0.5,
            m: 1600.0,
            j: 4700.0,
            d: 3.7,
            d1: 2.5,
            zeta_r: 0.1,
            t_b: 0.1,
            p_max: 7.0e4,
            g: 9.81,
            dt: 8e-4,
            n: 24,
            thrust_angle: 0.0,
            thrust_arm: 0.0,
            thrust_scale: 1.0,
            thrust_direction: ThrustDirection::Rail,
            rail_amplitude: 0.0,
            rail_wavelength: 1.0,
            rail_phase: 0.0,
            rail_psd: 0.0,
            rail_psd_exponent: 2.0,
            rail_lambda_min: 0.5,
            rail_lambda_max: 20.0,
            rail_components: 64,
            rail_seed: 0,
            rail_self_weight: SelfWeight::Weightless,
            rail_roll: 0.0,
            ei_lateral: None,
            j_yaw: None,
            thrust_angle_lateral: 0.0,
            thrust_arm_lateral: 0.0,
            rail_lateral_amplitude: 0.0,
            rail_lateral_wavelength: 1.0,
            rail_lateral_phase: 0.0,
            rail_lateral_psd: 0.0,
            wind_speed: 0.0,
            wind_from: 0.0,
            air_density: 1.225,
            aero_area: 0.0,
            aero_cn_alpha: 2.0,
            aero_cp: 0.0,
            mass_depletion: Depletion::Burn,
            exhaust_velocity: 0.0,
            propellant_offset: 0.0,
            propellant_gyration: 0.0,
        }
    }
}

/// Most knots of a random rail's table (L · 32/λ_min).
pub const MAX_RAIL_KNOTS: f64 = 2e5;
/// Most knots × components of a random rail's table.
pub const MAX_RAIL_WORK: f64 = 2e7;

/// Why a parameter set was refused.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ParamError {
    /// A name that is not in [`PARAMS`].
    #[error("unknown parameter `{name}`{hint}; valid names: {}", param_list())]
    UnknownName {
        /// The name given.
        name: String,
        /// ", did you mean `X`?" or empty.
        hint: String,
    },
    /// A value outside the valid range of its parameter.
    #[error("{name} = {value}: {expected}")]
    OutOfRange {
        /// Parameter name.
        name: &'static str,
        /// The value given.
        value: f64,
        /// What would be valid.
        expected: String,
    },
    /// The front shoe does not start on the guideway.
    #[error(
        "zeta_R + d = {sum} m is not less than L = {l} m: the front shoe would start off the guideway; \
         shorten d or zeta_R, or lengthen L"
    )]
    FrontShoeOff {
        /// zeta_R + d.
        sum: f64,
        /// L.
        l: f64,
    },
    /// The thrust cannot push the vehicle up the slope.
    #[error(
        "P_max = {p_max} N does not exceed the weight component m g sin(theta_E) = {weight} N: \
         the vehicle cannot move up the guideway; raise P_max or lower m or theta_E"
    )]
    NoClimb {
        /// P_max.
        p_max: f64,
        /// m g sin(theta_E).
        weight: f64,
    },
    /// A motor's thrust never exceeds the weight component.
    #[error(
        "motor {motor}: its peak thrust {peak} N (times thrust_scale and cos(thrust_angle)) does \
         not exceed the weight component m g sin(theta_E) = {weight} N: the vehicle cannot move \
         up the guideway"
    )]
    MotorTooWeak {
        /// The motor's name.
        motor: String,
        /// Its peak axial thrust, N.
        peak: f64,
        /// m g sin(theta_E), N.
        weight: f64,
    },
    /// The vehicle stops on the rail before the shoe leaves it.
    #[error(
        "motor {motor}: the vehicle stops at t = {t:.4} s, {z:.4} m along the guideway, before \
         the shoe leaves it at {target} m (the thrust is spent)"
    )]
    Stalls {
        /// The motor's name.
        motor: String,
        /// When it stops, s.
        t: f64,
        /// Where it stops, m.
        z: f64,
        /// Where the shoe would leave, m.
        target: f64,
    },
    /// A motor whose propellant, burnt whole, would outweigh the vehicle carrying it.
    #[error(
        "motor {motor}: it burns {burnt:.4} kg of propellant (its total impulse {impulse:.1} N·s, \
         times thrust_scale, over exhaust_velocity c_e = {exhaust_velocity:.2} m/s), not less \
         than the vehicle's mass m = {m} kg, which includes it: raise m or exhaust_velocity, \
         lower thrust_scale, or give mass_depletion = 0 to hold the mass constant"
    )]
    BurnsVehicle {
        /// The motor's name.
        motor: String,
        /// Propellant burnt over the whole curve, kg.
        burnt: f64,
        /// Total impulse times thrust_scale, N·s.
        impulse: f64,
        /// c_e, m/s.
        exhaust_velocity: f64,
        /// The vehicle's mass, kg.
        m: f64,
    },
    /// The propellant burnt would reach the vehicle's whole mass before it leaves the rail.
    #[error(
        "exhaust_velocity = {exhaust_velocity} m/s: the propellant burnt reaches the vehicle's \
         mass m = {m} kg at t = {t:.6} s, before the rear shoe leaves the rail: raise m or \
         exhaust_velocity, or give mass_depletion = 0"
    )]
    MassSpent {
        /// When it would, s.
        t: f64,
        /// c_e, m/s.
        exhaust_velocity: f64,
        /// The vehicle's mass, kg.
        m: f64,
    },
    /// The vehicle's mass, CG or inertia leaves its valid range as the propellant burns.
    #[error(
        "{what} leaves its valid range at t = {t:.6} s, with {burnt:.4} kg of propellant burnt, \
         and is {value:.6} {unit} at tip-off (t_R = {t_rear_off:.6} s); it must stay {expected}"
    )]
    BurnOutOfRange {
        /// The quantity.
        what: &'static str,
        /// When it first leaves its range, s.
        t: f64,
        /// Propellant burnt by then, kg.
        burnt: f64,
        /// Its value at t_R.
        value: f64,
        /// Its unit.
        unit: &'static str,
        /// t_R, s.
        t_rear_off: f64,
        /// What would be valid.
        expected: String,
    },
    /// A measured rail profile does not reach every x a shoe visits.
    #[error(
        "rail profile {name} covers x = {from} to {to} m, but the shoes run over x = \
         {need_from:.4} to {need_to:.4} m: measure (or extend) the profile over the whole path"
    )]
    ProfileShort {
        /// The profile's name.
        name: String,
        /// What it covers, m.
        from: f64,
        to: f64,
        /// What the shoes visit, m.
        need_from: f64,
        need_to: f64,
    },
    /// The run would take absurdly many steps.
    #[error(
        "dt = {dt} s would take about {steps:.3e} steps, more than the limit of {limit:.0e} \
         (tipoff::model::MAX_STEPS; raise it and rebuild); use a larger dt"
    )]
    TooManySteps {
        /// dt.
        dt: f64,
        /// Estimated steps.
        steps: f64,
        /// The limit.
        limit: f64,
    },
}

impl ParamDef {
    /// The error for `value` outside this parameter's range.
    fn out_of_range(&self, value: f64) -> ParamError {
        let note = match self.note {
            "" => String::new(),
            n => format!(" {n}"),
        };
        ParamError::OutOfRange {
            name: self.name,
            value,
            expected: format!("{}{note}", self.range_text()),
        }
    }
}

impl Params {
    /// Sets one parameter by its name in [`PARAMS`]. Integer parameters refuse fractions and
    /// values out of range here (they cannot be stored otherwise); real ones are range-checked
    /// by [`Params::validate`].
    pub fn set(&mut self, name: &str, value: f64) -> Result<(), ParamError> {
        let def = param(name).ok_or_else(|| ParamError::UnknownName {
            name: name.to_string(),
            hint: suggest(name, &param_names().collect::<Vec<_>>())
                .map(|s| format!(", did you mean `{s}`?"))
                .unwrap_or_default(),
        })?;
        if def.kind == Kind::Integer && !def.admits(value) {
            return Err(def.out_of_range(value));
        }
        (def.set)(self, value);
        Ok(())
    }

    /// Reads one parameter by its name in [`PARAMS`].
    pub fn get(&self, name: &str) -> Option<f64> {
        param(name).map(|d| (d.get)(self))
    }

    /// The axial share of a misaligned thrust, cos δ cos δ_t: the thrust along the rail is
    /// P cos δ cos δ_t (it drives the motion and holds the vehicle down).
    pub fn axial_share(&self) -> f64 {
        self.thrust_angle.cos() * self.thrust_angle_lateral.cos()
    }

    /// What a valid parameter set asks for that has no effect, for a summary to say: a wind
    /// given without an aerodynamic load.
    pub fn notes(&self) -> Vec<String> {
        let mut out = Vec::new();
        if self.wind_speed > 0.0 {
            let zero: Vec<&str> = [
                ("aero_area", self.aero_area),
                ("aero_cn_alpha", self.aero_cn_alpha),
                ("air_density", self.air_density),
            ]
            .iter()
            .filter(|(_, v)| *v == 0.0)
            .map(|(n, _)| *n)
            .collect();
            if !zero.is_empty() {
                out.push(format!(
                    "wind_speed = {} m/s, but {} = 0: no aerodynamic load acts (give aero_area, \
                     the vehicle's reference area, for the wind to load it)",
                    self.wind_speed,
                    zero.join(" = ")
                ));
            }
        }
        out
    }

    /// Distance from the front shoe to the upper end at t = 0, m: always L − zeta_R − d.
    pub fn zeta_f(&self) -> f64 {
        self.l - self.zeta_r - self.d
    }

    /// Checks every parameter's range and the relations between them that do not depend on
    /// the motion (see [`crate::model::Launch::new`] for the thrust and phase-length checks).
    pub fn validate(&self) -> Result<(), ParamError> {
        for def in PARAMS {
            // A follower's range is its own value's, when it has one (the one it follows is
            // checked on its own).
            let value = match def.follows {
                Some(f) => match (f.given)(self) {
                    Some(v) => v,
                    None => continue,
                },
                None => (def.get)(self),
            };
            if !def.admits(value) {
                return Err(def.out_of_range(value));
            }
        }
        if self.rail_lambda_min >= self.rail_lambda_max {
            return Err(ParamError::OutOfRange {
                name: "rail_lambda_min",
                value: self.rail_lambda_min,
                expected: format!(
                    "rail_lambda_min < rail_lambda_max = {} m",
                    self.rail_lambda_max
                ),
            });
        }
        // A random rail is tabulated at λ_min/32 over the rail, K cosines at every knot: refuse
        // a table too large to build before building it.
        if self.rail_psd > 0.0 {
            let knots = self.l * 32.0 / self.rail_lambda_min + 5.0;
            let work = knots * self.rail_components as f64;
            if knots > MAX_RAIL_KNOTS || work > MAX_RAIL_WORK {
                return Err(ParamError::OutOfRange {
                    name: "rail_lambda_min",
                    value: self.rail_lambda_min,
                    expected: format!(
                        "a random rail of L = {} m with rail_lambda_min = {} m and {} components \
                         needs {knots:.3e} table knots × components = {work:.3e}; at most \
                         {MAX_RAIL_KNOTS:.0e} knots and {MAX_RAIL_WORK:.0e} in all: raise \
                         rail_lambda_min or lower rail_components",
                        self.l, self.rail_lambda_min, self.rail_components
                    ),
                });
            }
        }
        if self.d1 > self.d {
            return Err(ParamError::OutOfRange {
                name: "d1",
                value: self.d1,
                expected: format!("0 <= d1 <= d = {} (the CG between the shoes)", self.d),
            });
        }
        if self.zeta_r + self.d >= self.l {
            return Err(ParamError::FrontShoeOff {
                sum: self.zeta_r + self.d,
                l: self.l,
            });
        }
        Ok(())
    }
}

/// The candidate closest to `name` by edit distance, if it is plausibly a typo.
pub fn suggest<'a>(name: &str, candidates: &[&'a str]) -> Option<&'a str> {
    let lower = name.to_ascii_lowercase();
    // A name cut short (`max_pitch`, `rail_amp`) is the one candidate it begins.
    let begun: Vec<&&str> = candidates
        .iter()
        .filter(|c| lower.len() >= 3 && c.to_ascii_lowercase().starts_with(&lower))
        .collect();
    if let [one] = begun[..] {
        return Some(one);
    }
    candidates
        .iter()
        .map(|c| (strsim::levenshtein(&lower, &c.to_ascii_lowercase()), *c))
        .filter(|(dist, c)| *dist <= 2.max(c.len() / 3))
        .min_by_key(|(dist, _)| *dist)
        .map(|(_, c)| c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_is_table_1_and_valid() {
        let p = Params::default();
        p.validate().unwrap();
        assert!((p.zeta_f() - 4.2).abs() < 1e-12);
        for def in PARAMS {
            let v = (def.get)(&p);
            let mut q = p;
            q.set(def.name, v).unwrap();
            // A follower given the value it was following reads the same, now as its own.
            match def.follows {
                None => assert_eq!(p, q, "{}", def.name),
                Some(f) => {
                    assert_eq!((f.given)(&q), Some(v), "{}", def.name);
                    assert!(PARAMS.iter().all(|o| (o.get)(&p) == (o.get)(&q)));
                }
            }
        }
    }

    /// EI_lateral and J_yaw are "as EI" and "as J" until given: they follow what they follow,
    /// and once given keep their own value; a given value is range-checked, an inherited one is
    /// the followed parameter's (J = 0 is a point-mass vehicle, J_yaw = 0 given is refused).
    #[test]
    fn followers_take_the_value_they_follow_until_given() {
        let mut p = Params::default();
        p.set("EI", 3e7).unwrap();
        p.set("J", 0.0).unwrap();
        assert_eq!(
            (p.get("EI_lateral"), p.get("J_yaw")),
            (Some(3e7), Some(0.0))
        );
        p.validate().unwrap();
        p.set("EI_lateral", 5e6).unwrap();
        p.set("EI", 1e7).unwrap();
        assert_eq!(p.get("EI_lateral"), Some(5e6));
        for (name, value, want) in [
            (
                "EI_lateral",
                0.0,
                "EI_lateral = 0: a finite number > 0 N·m²",
            ),
            (
                "EI_lateral",
                -1.0,
                "EI_lateral = -1: a finite number > 0 N·m²",
            ),
            ("J_yaw", 0.0, "J_yaw = 0: a finite number > 0 kg·m²"),
        ] {
            let mut q = Params::default();
            q.set(name, value).unwrap();
            let msg = q.validate().unwrap_err().to_string();
            assert_eq!(msg, want);
        }
        let names: Vec<_> = PARAMS
            .iter()
            .filter_map(|d| d.follows.map(|f| (d.name, f.name)))
            .collect();
        assert_eq!(names, [("EI_lateral", "EI"), ("J_yaw", "J")]);
    }

    /// The crosswind's inputs refuse negative values, naming the field and the valid range.
    #[test]
    fn negative_wind_and_aerodynamic_inputs_are_refused() {
        for (name, unit) in [
            ("wind_speed", " m/s"),
            ("aero_area", " m²"),
            ("aero_cn_alpha", " 1/rad"),
            ("air_density", " kg/m³"),
        ] {
            let mut q = Params::default();
            q.set(name, -0.5).unwrap();
            let msg = q.validate().unwrap_err().to_string();
            assert_eq!(msg, format!("{name} = -0.5: a finite number >= 0{unit}"));
        }
    }

    /// The table is complete: one entry per field of [`Params`], in field order, each with a
    /// unit, a title, a description and accessors that reach its own field and no other.
    #[test]
    fn every_field_has_one_complete_entry() {
        let json = serde_json::to_value(Params::default()).unwrap();
        let fields: Vec<&str> = json
            .as_object()
            .unwrap()
            .keys()
            .map(|k| k.as_str())
            .collect();
        assert_eq!(fields, param_names().collect::<Vec<_>>());
        let base = Params::default();
        for def in PARAMS {
            assert!(!def.unit.is_empty(), "{}: unit", def.name);
            assert!(!def.title.is_empty(), "{}: title", def.name);
            assert!(!def.description.is_empty(), "{}: description", def.name);
            assert!(
                def.admits((def.get)(&base)),
                "{}: default in range",
                def.name
            );
            let mut p = base;
            // A switch moves within its two values (mass_depletion is on by default).
            let v = (def.get)(&base);
            let moved = if def.kind == Kind::Integer && !def.admits(v + 1.0) {
                v - 1.0
            } else {
                v + 1.0
            };
            (def.set)(&mut p, moved);
            assert_eq!(
                (def.get)(&p),
                moved,
                "{}: get reads what set wrote",
                def.name
            );
            // Its own field, and the value in force of whatever follows it unless given.
            let changed: Vec<&str> = PARAMS
                .iter()
                .filter(|o| (o.get)(&p) != (o.get)(&base))
                .map(|o| o.name)
                .collect();
            let want: Vec<&str> = PARAMS
                .iter()
                .filter(|o| {
                    o.name == def.name
                        || o.follows
                            .is_some_and(|f| f.name == def.name && (f.given)(&base).is_none())
                })
                .map(|o| o.name)
                .collect();
            assert_eq!(changed, want, "{}: set touches only its field", def.name);
        }
    }

    #[test]
    fn unknown_name_suggests_nearest() {
        let err = Params::default().set("theta_e", 1.0).unwrap_err();
        let msg = err.to_string();
        assert!(msg.contains("did you mean `theta_E`"), "{msg}");
        assert!(msg.contains("valid names: EI, rho_A"), "{msg}");
        // A name cut short is the one it begins.
        let names: Vec<&str> = param_names().collect();
        assert_eq!(suggest("rail_amp", &names), Some("rail_amplitude"));
        assert_eq!(
            suggest(
                "max_pitch",
                &["max_pitch_rate", "pitch_at_tipoff", "max_yaw_rate"]
            ),
            Some("max_pitch_rate")
        );
    }

    #[test]
    fn invalid_values_are_named() {
        let cases: [(&str, f64, &str); 9] = [
            ("EI", -1.0, "EI = -1: a finite number > 0"),
            ("rho_A", 0.0, "rho_A = 0"),
            ("m", f64::NAN, "m = NaN"),
            ("L", 0.0, "L = 0"),
            ("d", -3.0, "d = -3"),
            ("dt", 0.0, "dt = 0"),
            ("xi", 1.0, "0 <= xi < 1"),
            ("zeta_R", -0.1, "zeta_R = -0.1"),
            ("theta_E", 2.0, "0 <= theta_E < pi/2 rad"),
        ];
        for (name, value, want) in cases {
            let mut p = Params::default();
            p.set(name, value).unwrap();
            let msg = p.validate().unwrap_err().to_string();
            assert!(msg.contains(want), "{name}: {msg}");
        }
        let mut p = Params::default();
        p.set("J", -1.0).unwrap();
        assert!(p.validate().is_err());
        let msg = p.clone().set("N", 0.0).unwrap_err().to_string();
        assert!(
            msg.contains("a whole number of modes from 1 to 2000"),
            "{msg}"
        );
        assert!(msg.contains("MAX_MODES"), "{msg}");
        assert!(p.clone().set("N", 2.5).is_err());
        let p = Params {
            d1: 4.0,
            ..Params::default()
        };
        assert!(
            p.validate()
                .unwrap_err()
                .to_string()
                .contains("d1 <= d = 3.7")
        );
    }

    #[test]
    fn front_shoe_must_start_on_the_guideway() {
        let p = Params {
            l: 3.8,
            ..Params::default()
        };
        assert!(matches!(p.validate(), Err(ParamError::FrontShoeOff { .. })));
    }
}
