//! The parameter table: one entry per field of [`Params`], with its name, unit, range and
//! accessors, which every reader of a parameter (CLI, specs, results, charts, docs) goes through.

use super::{Depletion, Params, SelfWeight, ThrustDirection};
use serde::Serialize;

/// Whether a parameter takes any real value or whole numbers only.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Kind {
    /// Any finite real number in range.
    Real,
    /// Whole numbers only (a grid over it stays on whole numbers; refinement leaves it alone).
    Integer,
}

/// One end of a parameter's valid range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Bound {
    /// No bound on this side (beyond being finite).
    Free,
    /// The value itself is allowed.
    Closed(f64),
    /// Only values strictly beyond it are allowed.
    Open(f64),
}

/// One parameter: everything the CLI, specs, results, charts and docs need to know of it.
#[derive(Debug, Clone, Copy)]
pub struct ParamDef {
    /// The ASCII name used everywhere (`--set NAME=…`, spec keys, CSV columns).
    pub name: &'static str,
    /// SI unit ("1" for a dimensionless number).
    pub unit: &'static str,
    /// Real or integer.
    pub kind: Kind,
    /// A readable title for charts and tables, e.g. "Guideway length".
    pub title: &'static str,
    /// What it is, in a sentence.
    pub description: &'static str,
    /// Lower end of the valid range.
    pub min: Bound,
    /// Upper end of the valid range.
    pub max: Bound,
    /// A constraint relating it to other parameters, checked by [`Params::validate`], for docs.
    pub relation: &'static str,
    /// Appended to a range error: why the range ends where it does.
    pub note: &'static str,
    /// Names of a whole-number parameter's values, by value (`rail` = 0, `body` = 1); a name is
    /// accepted wherever the number is. Empty for a plain number.
    pub choices: &'static [&'static str],
    /// For a parameter whose default is another's value ("as EI"): that one, and the value
    /// given for this one, if any. `get` reads the value in force (the other's when none is
    /// given); the range is checked on a given value only.
    pub follows: Option<Follows>,
    /// Reads its value in force from a parameter set.
    pub get: fn(&Params) -> f64,
    /// Writes an already checked value into a parameter set.
    pub set: fn(&mut Params, f64),
}

/// A parameter that takes another's value unless given its own: EI_lateral is "as EI" (a rail
/// of the same section both ways) and J_yaw "as J" (an axisymmetric vehicle). Stored as an
/// `Option` in [`Params`] rather than a sentinel number, so that every number is a real value
/// (EI_lateral ≤ 0 is refused, not read as "as EI") and a set/get round trip reads back what
/// was written.
#[derive(Debug, Clone, Copy)]
pub struct Follows {
    /// The parameter whose value it takes by default.
    pub name: &'static str,
    /// The value given for this parameter, if one is.
    pub given: fn(&Params) -> Option<f64>,
}

/// Most modes a run may use; more is refused up front rather than run for hours.
pub const MAX_MODES: usize = 2000;
/// Why the mode limit is where it is, and how to move it.
const MODES_LIMIT: &str = "(the limit tipoff::model::MAX_MODES: Table 1 converges by N = 20; raise the constant and rebuild for more)";

/// Most time steps a run may take.
pub const MAX_STEPS: f64 = 1e8;

const POS: Bound = Bound::Open(0.0);
const NONNEG: Bound = Bound::Closed(0.0);
const FREE: Bound = Bound::Free;

/// Every parameter, in Table 1 order (the order of [`Params`]'s fields and of every listing).
pub const PARAMS: &[ParamDef] = &[
    ParamDef {
        name: "EI",
        unit: "N·m²",
        kind: Kind::Real,
        title: "Flexural rigidity",
        description: "flexural rigidity of the guideway",
        min: POS,
        max: FREE,
        relation: "",
        note: "",
        choices: &[],
        follows: None,
        get: |p| p.ei,
        set: |p, v| p.ei = v,
    },
    ParamDef {
        name: "rho_A",
        unit: "kg/m",
        kind: Kind::Real,
        title: "Guideway mass per length",
        description: "mass per unit length of the guideway",
        min: POS,
        max: FREE,
        relation: "",
        note: "",
        choices: &[],
        follows: None,
        get: |p| p.rho_a,
        set: |p, v| p.rho_a = v,
    },
    ParamDef {
        name: "xi",
        unit: "1",
        kind: Kind::Real,
        title: "Damping ratio",
        description: "modal damping ratio of the guideway, the same for every mode",
        min: NONNEG,
        max: Bound::Open(1.0),
        relation: "",
        note: "",
        choices: &[],
        follows: None,
        get: |p| p.xi,
        set: |p, v| p.xi = v,
    },
    ParamDef {
        name: "L",
        unit: "m",
        kind: Kind::Real,
        title: "Guideway length",
        description: "guideway length, the simply supported span",
        min: POS,
        max: FREE,
        relation: "zeta_R + d < L",
        note: "",
        choices: &[],
        follows: None,
        get: |p| p.l,
        set: |p, v| p.l = v,
    },
    ParamDef {
        name: "theta_E",
        unit: "rad",
        kind: Kind::Real,
        title: "Inclination",
        description: "inclination of the guideway above the horizontal",
        min: NONNEG,
        max: Bound::Open(std::f64::consts::FRAC_PI_2),
        relation: "",
        note: "",
        choices: &[],
        follows: None,
        get: |p| p.theta_e,
        set: |p, v| p.theta_e = v,
    },
    ParamDef {
        name: "m",
        unit: "kg",
        kind: Kind::Real,
        title: "Vehicle mass",
        description: "vehicle mass",
        min: POS,
        max: FREE,
        relation: "",
        note: "",
        choices: &[],
        follows: None,
        get: |p| p.m,
        set: |p, v| p.m = v,
    },
    ParamDef {
        name: "J",
        unit: "kg·m²",
        kind: Kind::Real,
        title: "Pitch inertia",
        description: "vehicle pitch moment of inertia about its CG",
        min: NONNEG,
        max: FREE,
        relation: "",
        note: "",
        choices: &[],
        follows: None,
        get: |p| p.j,
        set: |p, v| p.j = v,
    },
    ParamDef {
        name: "d",
        unit: "m",
        kind: Kind::Real,
        title: "Shoe spacing",
        description: "distance between the rear and the front shoe",
        min: POS,
        max: FREE,
        relation: "zeta_R + d < L",
        note: "",
        choices: &[],
        follows: None,
        get: |p| p.d,
        set: |p, v| p.d = v,
    },
    ParamDef {
        name: "d1",
        unit: "m",
        kind: Kind::Real,
        title: "Rear shoe to CG",
        description: "distance from the rear shoe to the vehicle's CG",
        min: NONNEG,
        max: FREE,
        relation: "d1 <= d",
        note: "",
        choices: &[],
        follows: None,
        get: |p| p.d1,
        set: |p, v| p.d1 = v,
    },
    ParamDef {
        name: "zeta_R",
        unit: "m",
        kind: Kind::Real,
        title: "Rear shoe start",
        description: "rear-shoe position at t = 0, from the lower end of the guideway",
        min: NONNEG,
        max: FREE,
        relation: "zeta_R + d < L",
        note: "",
        choices: &[],
        follows: None,
        get: |p| p.zeta_r,
        set: |p, v| p.zeta_r = v,
    },
    ParamDef {
        name: "t_b",
        unit: "s",
        kind: Kind::Real,
        title: "Thrust build-up time",
        description: "time over which the thrust ramps linearly from 0 to P_max",
        min: NONNEG,
        max: FREE,
        relation: "",
        note: "",
        choices: &[],
        follows: None,
        get: |p| p.t_b,
        set: |p, v| p.t_b = v,
    },
    ParamDef {
        name: "P_max",
        unit: "N",
        kind: Kind::Real,
        title: "Thrust",
        description: "thrust after build-up",
        min: POS,
        max: FREE,
        relation: "P_max > m g sin(theta_E)",
        note: "",
        choices: &[],
        follows: None,
        get: |p| p.p_max,
        set: |p, v| p.p_max = v,
    },
    ParamDef {
        name: "g",
        unit: "m/s²",
        kind: Kind::Real,
        title: "Gravity",
        description: "gravitational acceleration",
        min: POS,
        max: FREE,
        relation: "",
        note: "",
        choices: &[],
        follows: None,
        get: |p| p.g,
        set: |p, v| p.g = v,
    },
    ParamDef {
        name: "dt",
        unit: "s",
        kind: Kind::Real,
        title: "Time step",
        description: "longest time step of the integrator: the two-shoe phase is stepped at dt, its last 32 dt at dt/8, the tip-off phase at dt/6 (in the paper convention shorter where a mode still ringing at t_R asks for it), its last 4 of those cut in four; on a rough running surface (a sine, random or measured profile) both phases at min(dt, 2e-4), their last 16 steps cut in four, but for two-shoe steps up to dt while the shoes take 128 or more over the shortest wavelength (not Table 1's 1e-4, which the paper-convention reproductions keep: 8e-4 keeps max_pitch_rate within 0.1 % of converged over the design box)",
        min: POS,
        max: FREE,
        relation: "",
        note: "",
        choices: &[],
        follows: None,
        get: |p| p.dt,
        set: |p, v| p.dt = v,
    },
    ParamDef {
        name: "N",
        unit: "1",
        kind: Kind::Integer,
        title: "Modes",
        description: "number of guideway modes in the modal superposition (not in Table 1: the \
                      paper used 10, which converges the pitch rate; 24 converges the forces)",
        min: Bound::Closed(1.0),
        max: Bound::Closed(MAX_MODES as f64),
        relation: "",
        note: MODES_LIMIT,
        choices: &[],
        follows: None,
        get: |p| p.n as f64,
        set: |p, v| p.n = v as usize,
    },
    ParamDef {
        name: "thrust_angle",
        unit: "rad",
        kind: Kind::Real,
        title: "Thrust misalignment angle",
        description: "angle between thrust line and vehicle axis (positive: thrust turned towards the rail); gives f_T = P sin(thrust_angle), the axial force is P cos(thrust_angle)",
        min: Bound::Open(-std::f64::consts::FRAC_PI_2),
        max: Bound::Open(std::f64::consts::FRAC_PI_2),
        relation: "",
        note: "",
        choices: &[],
        follows: None,
        get: |p| p.thrust_angle,
        set: |p, v| p.thrust_angle = v,
    },
    ParamDef {
        name: "thrust_arm",
        unit: "m",
        kind: Kind::Real,
        title: "Thrust misalignment arm",
        description: "perpendicular distance of the thrust line from the CG (positive: nose-down moment); gives M_T = P thrust_arm",
        min: FREE,
        max: FREE,
        relation: "",
        note: "",
        choices: &[],
        follows: None,
        get: |p| p.thrust_arm,
        set: |p, v| p.thrust_arm = v,
    },
    ParamDef {
        name: "thrust_scale",
        unit: "1",
        kind: Kind::Real,
        title: "Thrust scale",
        description: "multiplies any thrust, the ramp or a motor's curve (a motor's impulse spread)",
        min: Bound::Open(0.0),
        max: Bound::Open(f64::INFINITY),
        relation: "",
        note: "",
        choices: &[],
        follows: None,
        get: |p| p.thrust_scale,
        set: |p, v| p.thrust_scale = v,
    },
    ParamDef {
        name: "thrust_direction",
        unit: "1",
        kind: Kind::Integer,
        title: "Thrust direction",
        description: "rail (0, the paper's): the thrust acts along the rail; body (1): along the vehicle's axis, so its normal component is P sin(thrust_angle + pitch) and follows the vehicle's pitch",
        min: Bound::Closed(0.0),
        max: Bound::Closed(1.0),
        relation: "",
        note: "",
        choices: &["rail", "body"],
        follows: None,
        get: |p| f64::from(u8::from(p.thrust_direction)),
        set: |p, v| p.thrust_direction = ThrustDirection::from_checked(v),
    },
    ParamDef {
        name: "rail_amplitude",
        unit: "m",
        kind: Kind::Real,
        title: "Rail irregularity amplitude",
        description: "amplitude A of a sinusoidal running surface r(x) = A sin(2 pi x / rail_wavelength + rail_phase), positive towards the rail",
        min: FREE,
        max: FREE,
        relation: "",
        note: "",
        choices: &[],
        follows: None,
        get: |p| p.rail_amplitude,
        set: |p, v| p.rail_amplitude = v,
    },
    ParamDef {
        name: "rail_wavelength",
        unit: "m",
        kind: Kind::Real,
        title: "Rail irregularity wavelength",
        description: "wavelength of the sinusoidal running surface",
        min: POS,
        max: FREE,
        relation: "",
        note: "",
        choices: &[],
        follows: None,
        get: |p| p.rail_wavelength,
        set: |p, v| p.rail_wavelength = v,
    },
    ParamDef {
        name: "rail_phase",
        unit: "rad",
        kind: Kind::Real,
        title: "Rail irregularity phase",
        description: "phase of the sinusoidal running surface at x = 0",
        min: FREE,
        max: FREE,
        relation: "",
        note: "",
        choices: &[],
        follows: None,
        get: |p| p.rail_phase,
        set: |p, v| p.rail_phase = v,
    },
    ParamDef {
        name: "rail_psd",
        unit: "m^3/rad",
        kind: Kind::Real,
        title: "Random rail PSD level",
        description: "level S0 of the random running surface's one-sided PSD S(Omega) = S0 (Omega / 1 rad/m)^(-rail_psd_exponent) between rail_lambda_max and rail_lambda_min (0: no random profile)",
        min: Bound::Closed(0.0),
        max: Bound::Open(f64::INFINITY),
        relation: "",
        note: "",
        choices: &[],
        follows: None,
        get: |p| p.rail_psd,
        set: |p, v| p.rail_psd = v,
    },
    ParamDef {
        name: "rail_psd_exponent",
        unit: "1",
        kind: Kind::Real,
        title: "Random rail PSD exponent",
        description: "exponent w of the random running surface's PSD",
        min: Bound::Closed(0.0),
        max: Bound::Closed(10.0),
        relation: "",
        note: "",
        choices: &[],
        follows: None,
        get: |p| p.rail_psd_exponent,
        set: |p, v| p.rail_psd_exponent = v,
    },
    ParamDef {
        name: "rail_lambda_min",
        unit: "m",
        kind: Kind::Real,
        title: "Random rail shortest wavelength",
        description: "shortest wavelength in the random running surface",
        min: Bound::Closed(0.01),
        max: Bound::Open(f64::INFINITY),
        relation: "rail_lambda_min < rail_lambda_max",
        note: "",
        choices: &[],
        follows: None,
        get: |p| p.rail_lambda_min,
        set: |p, v| p.rail_lambda_min = v,
    },
    ParamDef {
        name: "rail_lambda_max",
        unit: "m",
        kind: Kind::Real,
        title: "Random rail longest wavelength",
        description: "longest wavelength in the random running surface",
        min: POS,
        max: Bound::Open(f64::INFINITY),
        relation: "rail_lambda_min < rail_lambda_max",
        note: "",
        choices: &[],
        follows: None,
        get: |p| p.rail_lambda_max,
        set: |p, v| p.rail_lambda_max = v,
    },
    ParamDef {
        name: "rail_components",
        unit: "1",
        kind: Kind::Integer,
        title: "Random rail components",
        description: "number K of cosines (equal bands of Omega) in the random running surface",
        min: Bound::Closed(1.0),
        max: Bound::Closed(4096.0),
        relation: "",
        note: "",
        choices: &[],
        follows: None,
        get: |p| p.rail_components as f64,
        set: |p, v| p.rail_components = v as usize,
    },
    ParamDef {
        name: "rail_seed",
        unit: "1",
        kind: Kind::Integer,
        title: "Random rail seed",
        description: "seed of the random running surface's phases (ChaCha8, docs/model.md): one seed, one profile, on any machine",
        min: Bound::Closed(0.0),
        max: Bound::Closed(9007199254740992.0),
        relation: "",
        note: "",
        choices: &[],
        follows: None,
        get: |p| p.rail_seed as f64,
        set: |p, v| p.rail_seed = v as u64,
    },
    ParamDef {
        name: "rail_self_weight",
        unit: "1",
        kind: Kind::Integer,
        title: "Rail self-weight sag",
        description: "1 adds the rail's static sag under its own weight, w x (L^3 - 2 L x^2 + x^3)/(24 EI) with w = rho_A g cos(theta_E) cos(rail_roll), to the running surface, and the lateral sag (w = -rho_A g cos(theta_E) sin(rail_roll) over EI_lateral) to the lateral one; 0 (the paper) leaves the rail weightless",
        min: Bound::Closed(0.0),
        max: Bound::Closed(1.0),
        relation: "",
        note: "",
        choices: &[],
        follows: None,
        get: |p| f64::from(u8::from(p.rail_self_weight)),
        set: |p, v| p.rail_self_weight = SelfWeight::from_checked(v),
    },
    ParamDef {
        name: "rail_roll",
        unit: "rad",
        kind: Kind::Real,
        title: "Rail roll",
        description: "roll phi of the rail about its axis: 0 puts the vehicle on top of the rail (the paper's), 90 deg the rail on the vehicle's right, 180 deg slings the vehicle under it; gravity's normal component is g cos(theta_E) cos(phi) in the pitch plane and -g cos(theta_E) sin(phi) in the yaw plane",
        min: FREE,
        max: FREE,
        relation: "",
        note: "",
        choices: &[],
        follows: None,
        get: |p| p.rail_roll,
        set: |p, v| p.rail_roll = v,
    },
    ParamDef {
        name: "EI_lateral",
        unit: "N·m²",
        kind: Kind::Real,
        title: "Lateral flexural rigidity",
        description: "flexural rigidity of the guideway in its lateral (yaw) plane; as EI unless given",
        min: POS,
        max: FREE,
        relation: "",
        note: "",
        choices: &[],
        follows: Some(Follows {
            name: "EI",
            given: |p| p.ei_lateral,
        }),
        get: |p| p.ei_lateral.unwrap_or(p.ei),
        set: |p, v| p.ei_lateral = Some(v),
    },
    ParamDef {
        name: "J_yaw",
        unit: "kg·m²",
        kind: Kind::Real,
        title: "Yaw inertia",
        description: "vehicle yaw moment of inertia about its CG; as J unless given",
        min: POS,
        max: FREE,
        relation: "",
        note: "",
        choices: &[],
        follows: Some(Follows {
            name: "J",
            given: |p| p.j_yaw,
        }),
        get: |p| p.j_yaw.unwrap_or(p.j),
        set: |p, v| p.j_yaw = Some(v),
    },
    ParamDef {
        name: "thrust_angle_lateral",
        unit: "rad",
        kind: Kind::Real,
        title: "Lateral thrust misalignment angle",
        description: "lateral angle delta_t between thrust line and vehicle axis (positive: thrust turned towards the yaw plane's +t, the right with the rail on top); gives f_t = P sin(delta_t), and the pitch plane's transverse force becomes P sin(thrust_angle) cos(delta_t); the axial force is P cos(thrust_angle) cos(delta_t)",
        min: Bound::Open(-std::f64::consts::FRAC_PI_2),
        max: Bound::Open(std::f64::consts::FRAC_PI_2),
        relation: "",
        note: "",
        choices: &[],
        follows: None,
        get: |p| p.thrust_angle_lateral,
        set: |p, v| p.thrust_angle_lateral = v,
    },
    ParamDef {
        name: "thrust_arm_lateral",
        unit: "m",
        kind: Kind::Real,
        title: "Lateral thrust misalignment arm",
        description: "lateral offset of the thrust line from the CG (positive: a yaw moment turning the nose towards +t); gives M_t = P thrust_arm_lateral",
        min: FREE,
        max: FREE,
        relation: "",
        note: "",
        choices: &[],
        follows: None,
        get: |p| p.thrust_arm_lateral,
        set: |p, v| p.thrust_arm_lateral = v,
    },
    ParamDef {
        name: "rail_lateral_amplitude",
        unit: "m",
        kind: Kind::Real,
        title: "Lateral rail irregularity amplitude",
        description: "amplitude A of a sinusoidal lateral running surface r_t(x) = A sin(2 pi x / rail_lateral_wavelength + rail_lateral_phase), positive towards +t",
        min: FREE,
        max: FREE,
        relation: "",
        note: "",
        choices: &[],
        follows: None,
        get: |p| p.rail_lateral_amplitude,
        set: |p, v| p.rail_lateral_amplitude = v,
    },
    ParamDef {
        name: "rail_lateral_wavelength",
        unit: "m",
        kind: Kind::Real,
        title: "Lateral rail irregularity wavelength",
        description: "wavelength of the sinusoidal lateral running surface",
        min: POS,
        max: FREE,
        relation: "",
        note: "",
        choices: &[],
        follows: None,
        get: |p| p.rail_lateral_wavelength,
        set: |p, v| p.rail_lateral_wavelength = v,
    },
    ParamDef {
        name: "rail_lateral_phase",
        unit: "rad",
        kind: Kind::Real,
        title: "Lateral rail irregularity phase",
        description: "phase of the sinusoidal lateral running surface at x = 0",
        min: FREE,
        max: FREE,
        relation: "",
        note: "",
        choices: &[],
        follows: None,
        get: |p| p.rail_lateral_phase,
        set: |p, v| p.rail_lateral_phase = v,
    },
    ParamDef {
        name: "rail_lateral_psd",
        unit: "m^3/rad",
        kind: Kind::Real,
        title: "Random lateral rail PSD level",
        description: "level S0 of a random lateral running surface's one-sided PSD, with the vertical one's rail_psd_exponent, rail_lambda_min, rail_lambda_max and rail_components; its phases come from its own stream of rail_seed, independent of the vertical profile's (0: none)",
        min: Bound::Closed(0.0),
        max: Bound::Open(f64::INFINITY),
        relation: "",
        note: "",
        choices: &[],
        follows: None,
        get: |p| p.rail_lateral_psd,
        set: |p, v| p.rail_lateral_psd = v,
    },
    ParamDef {
        name: "wind_speed",
        unit: "m/s",
        kind: Kind::Real,
        title: "Wind speed",
        description: "speed W of a steady horizontal wind; it loads the vehicle by F = 1/2 air_density aero_area aero_cn_alpha |V_air| W_j in each plane (docs/model.md, Crosswind)",
        min: NONNEG,
        max: FREE,
        relation: "",
        note: "",
        choices: &[],
        follows: None,
        get: |p| p.wind_speed,
        set: |p, v| p.wind_speed = v,
    },
    ParamDef {
        name: "wind_from",
        unit: "rad",
        kind: Kind::Real,
        title: "Wind direction",
        description: "direction the wind comes from, measured from the launch azimuth towards the right: 0 is a head wind, 90 deg a wind from the right, 180 deg a tail wind",
        min: FREE,
        max: FREE,
        relation: "",
        note: "",
        choices: &[],
        follows: None,
        get: |p| p.wind_from,
        set: |p, v| p.wind_from = v,
    },
    ParamDef {
        name: "air_density",
        unit: "kg/m³",
        kind: Kind::Real,
        title: "Air density",
        description: "density of the air the wind blows",
        min: NONNEG,
        max: FREE,
        relation: "",
        note: "",
        choices: &[],
        follows: None,
        get: |p| p.air_density,
        set: |p, v| p.air_density = v,
    },
    ParamDef {
        name: "aero_area",
        unit: "m²",
        kind: Kind::Real,
        title: "Aerodynamic reference area",
        description: "the vehicle's aerodynamic reference area S (0: no aerodynamic load)",
        min: NONNEG,
        max: FREE,
        relation: "",
        note: "",
        choices: &[],
        follows: None,
        get: |p| p.aero_area,
        set: |p, v| p.aero_area = v,
    },
    ParamDef {
        name: "aero_cn_alpha",
        unit: "1/rad",
        kind: Kind::Real,
        title: "Normal-force slope",
        description: "the vehicle's normal-force coefficient slope C_N_alpha (2 is slender-body theory's for any nose; fins add to it)",
        min: NONNEG,
        max: FREE,
        relation: "",
        note: "",
        choices: &[],
        follows: None,
        get: |p| p.aero_cn_alpha,
        set: |p, v| p.aero_cn_alpha = v,
    },
    ParamDef {
        name: "aero_cp",
        unit: "m",
        kind: Kind::Real,
        title: "Centre of pressure",
        description: "distance of the centre of pressure ahead of the CG (negative: behind it, a statically stable vehicle)",
        min: FREE,
        max: FREE,
        relation: "",
        note: "",
        choices: &[],
        follows: None,
        get: |p| p.aero_cp,
        set: |p, v| p.aero_cp = v,
    },
    ParamDef {
        name: "mass_depletion",
        unit: "1",
        kind: Kind::Integer,
        title: "Mass depletion",
        description: "1 lets the vehicle's mass, CG and inertia follow the propellant burnt, m(t) = m - I(t)/exhaust_velocity with I(t) the impulse delivered (in every equation, and the rocket equation along the rail), when the exhaust velocity is known; 0 holds the mass constant, as the paper does",
        min: Bound::Closed(0.0),
        max: Bound::Closed(1.0),
        relation: "",
        note: "",
        choices: &[],
        follows: None,
        get: |p| f64::from(u8::from(p.mass_depletion)),
        set: |p, v| p.mass_depletion = Depletion::from_checked(v),
    },
    ParamDef {
        name: "exhaust_velocity",
        unit: "m/s",
        kind: Kind::Real,
        title: "Exhaust velocity",
        description: "effective exhaust velocity c_e: the propellant burnt by time t is I(t)/c_e; 0 takes a motor file's total impulse over its propellant mass (thrust_scale scales the impulse, and so the propellant burnt), and gives no depletion for the paper's ramp or a thrust table without masses",
        min: NONNEG,
        max: FREE,
        relation: "",
        note: "",
        choices: &[],
        follows: None,
        get: |p| p.exhaust_velocity,
        set: |p, v| p.exhaust_velocity = v,
    },
    ParamDef {
        name: "propellant_offset",
        unit: "m",
        kind: Kind::Real,
        title: "Propellant CG offset",
        description: "distance of the propellant's CG ahead of the vehicle's CG at t = 0 (negative: behind it, so the CG moves forward as it burns); d1(t) = d1 - m_b propellant_offset / m(t)",
        min: FREE,
        max: FREE,
        relation: "",
        note: "",
        choices: &[],
        follows: None,
        get: |p| p.propellant_offset,
        set: |p, v| p.propellant_offset = v,
    },
    ParamDef {
        name: "propellant_gyration",
        unit: "m",
        kind: Kind::Real,
        title: "Propellant radius of gyration",
        description: "radius of gyration k_p of the propellant about its own CG (0: a point mass); the inertia about the current CG is J(t) = J - m_b (k_p^2 + propellant_offset^2 m / m(t)), and J_yaw(t) likewise",
        min: NONNEG,
        max: FREE,
        relation: "",
        note: "",
        choices: &[],
        follows: None,
        get: |p| p.propellant_gyration,
        set: |p, v| p.propellant_gyration = v,
    },
];

/// The parameter called `name`, if there is one.
pub fn param(name: &str) -> Option<&'static ParamDef> {
    PARAMS.iter().find(|d| d.name == name)
}

/// Every parameter name, in table order.
pub fn param_names() -> impl Iterator<Item = &'static str> {
    PARAMS.iter().map(|d| d.name)
}

/// Every parameter name, comma separated, for messages.
pub fn param_list() -> String {
    param_names().collect::<Vec<_>>().join(", ")
}

fn bound_text(x: f64) -> String {
    if x == std::f64::consts::FRAC_PI_2 {
        "pi/2".into()
    } else if x == -std::f64::consts::FRAC_PI_2 {
        "-pi/2".into()
    } else {
        x.to_string()
    }
}

impl ParamDef {
    /// Whether `value` lies in this parameter's range (finite, whole for integers).
    pub fn admits(&self, value: f64) -> bool {
        let lo = match self.min {
            Bound::Free => true,
            Bound::Closed(a) => value >= a,
            Bound::Open(a) => value > a,
        };
        let hi = match self.max {
            Bound::Free => true,
            Bound::Closed(b) => value <= b,
            Bound::Open(b) => value < b,
        };
        value.is_finite() && lo && hi && (self.kind == Kind::Real || value.fract() == 0.0)
    }

    /// The valid range in words, e.g. `0 <= xi < 1` or `a finite number > 0`.
    pub fn range_text(&self) -> String {
        if !self.choices.is_empty() {
            let named: Vec<String> = self
                .choices
                .iter()
                .enumerate()
                .map(|(i, c)| format!("{c} ({i})"))
                .collect();
            return named.join(" or ");
        }
        let unit = match self.unit {
            "1" => String::new(),
            u => format!(" {u}"),
        };
        let lo = match self.min {
            Bound::Closed(a) => Some(format!("{} <=", bound_text(a))),
            Bound::Open(a) => Some(format!("{} <", bound_text(a))),
            Bound::Free => None,
        };
        let hi = match self.max {
            Bound::Closed(b) => Some(format!("<= {}", bound_text(b))),
            Bound::Open(b) => Some(format!("< {}", bound_text(b))),
            Bound::Free => None,
        };
        match (self.kind, lo, hi) {
            (Kind::Integer, _, _) => format!(
                "a whole number of {} from {} to {}",
                self.title.to_lowercase(),
                bound_text(match self.min {
                    Bound::Closed(a) | Bound::Open(a) => a,
                    Bound::Free => f64::NEG_INFINITY,
                }),
                bound_text(match self.max {
                    Bound::Closed(b) | Bound::Open(b) => b,
                    Bound::Free => f64::INFINITY,
                })
            ),
            (_, Some(lo), Some(hi)) => format!("{lo} {} {hi}{unit}", self.name),
            (_, Some(lo), None) => {
                let (num, op) = lo.rsplit_once(' ').expect("a bound and its operator");
                let op = if op == "<" { ">" } else { ">=" };
                format!("a finite number {op} {num}{unit}")
            }
            (_, None, Some(hi)) => format!("a finite number {hi}{unit}"),
            (_, None, None) => "a finite number".into(),
        }
    }

    /// Reads a value written for this parameter: a number in its unit, or — for an angle —
    /// a number with `deg`, `°` or `rad` after it (`30deg`, `"30 deg"`, `0.5 rad`), stored in
    /// radians.
    pub fn parse_value(&self, text: &str) -> Result<f64, String> {
        let text = text.trim();
        if let Ok(v) = text.parse::<f64>() {
            return Ok(v);
        }
        if let Some(i) = self.choices.iter().position(|c| *c == text) {
            return Ok(i as f64);
        }
        if !self.choices.is_empty() {
            return Err(format!(
                "`{text}` is not a value of {}: give {}",
                self.name,
                self.choices.join(" or ")
            ));
        }
        let units: &[(&str, f64)] = &[
            ("deg", std::f64::consts::PI / 180.0),
            ("°", std::f64::consts::PI / 180.0),
            ("rad", 1.0),
        ];
        for (unit, scale) in units {
            if let Some(number) = text.strip_suffix(unit)
                && let Ok(v) = number.trim().parse::<f64>()
            {
                if self.unit != "rad" {
                    return Err(format!(
                        "`{text}`: only angles take a unit; give {} as a number in {}",
                        self.name, self.unit
                    ));
                }
                return Ok(v * scale);
            }
        }
        Err(if self.unit == "rad" {
            format!("`{text}` is not an angle: give a number in radians, or with deg (e.g. 30deg)")
        } else {
            format!(
                "`{text}` is not a number ({} is in {})",
                self.name, self.unit
            )
        })
    }

    /// Whether a value may be written as text: an angle with its unit, or a named value.
    pub fn takes_text(&self) -> bool {
        self.unit == "rad" || !self.choices.is_empty()
    }

    /// `title (unit)`, e.g. "Guideway length L (m)", for chart axes.
    pub fn axis_title(&self) -> String {
        match self.unit {
            "1" => format!("{} {}", self.title, self.name),
            u => format!("{} {} ({u})", self.title, self.name),
        }
    }
}
