//! The inputs of one simulation, named as in docs/model.md's symbol table so that the CLI, spec files and
//! results all speak the same names. `Default` is the paper's Table 1; [`PARAMS`] is the one
//! table every reader of a parameter goes through (names, units, ranges, accessors), so that
//! adding a parameter is one entry there plus its physics.

use serde::{Deserialize, Serialize};
use thiserror::Error;

/// The parameters of one launch: guideway, vehicle, thrust and solver. A parameter missing when
/// read back (a sweep.json written before it existed) takes its default, which is always the
/// value that reproduces what older versions computed.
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
    /// Time step, s (> 0; default 1e-4; a phase shorter than it is taken in one shorter step).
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
    /// `Sag` (1) adds the rail's static sag under its own weight to the running surface (default
    /// `Weightless` (0), the paper's rail).
    pub rail_self_weight: SelfWeight,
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
            dt: 1e-4,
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
        }
    }
}

/// Most knots of a random rail's table (L · 32/λ_min).
pub const MAX_RAIL_KNOTS: f64 = 2e5;
/// Most knots × components of a random rail's table.
pub const MAX_RAIL_WORK: f64 = 2e7;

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
    /// Reads it from a parameter set.
    pub get: fn(&Params) -> f64,
    /// Writes an already checked value into a parameter set.
    pub set: fn(&mut Params, f64),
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
        get: |p| p.g,
        set: |p, v| p.g = v,
    },
    ParamDef {
        name: "dt",
        unit: "s",
        kind: Kind::Real,
        title: "Time step",
        description: "time step of the integrator (a phase shorter than dt is taken in one shorter step)",
        min: POS,
        max: FREE,
        relation: "",
        note: "",
        choices: &[],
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
        get: |p| p.rail_seed as f64,
        set: |p, v| p.rail_seed = v as u64,
    },
    ParamDef {
        name: "rail_self_weight",
        unit: "1",
        kind: Kind::Integer,
        title: "Rail self-weight sag",
        description: "1 adds the rail's static sag under its own weight, w x (L^3 - 2 L x^2 + x^3)/(24 EI) with w = rho_A g cos(theta_E), to the running surface; 0 (the paper) leaves the rail weightless",
        min: Bound::Closed(0.0),
        max: Bound::Closed(1.0),
        relation: "",
        note: "",
        choices: &[],
        get: |p| f64::from(u8::from(p.rail_self_weight)),
        set: |p, v| p.rail_self_weight = SelfWeight::from_checked(v),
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

    /// Distance from the front shoe to the upper end at t = 0, m: always L − zeta_R − d.
    pub fn zeta_f(&self) -> f64 {
        self.l - self.zeta_r - self.d
    }

    /// Checks every parameter's range and the relations between them that do not depend on
    /// the motion (see [`crate::model::Launch::new`] for the thrust and phase-length checks).
    pub fn validate(&self) -> Result<(), ParamError> {
        for def in PARAMS {
            let value = (def.get)(self);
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
        for name in param_names() {
            let v = p.get(name).unwrap();
            let mut q = p;
            q.set(name, v).unwrap();
            assert_eq!(p, q, "{name}");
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
            let moved = (def.get)(&base) + 1.0;
            (def.set)(&mut p, moved);
            assert_eq!(
                (def.get)(&p),
                moved,
                "{}: get reads what set wrote",
                def.name
            );
            let changed: Vec<&str> = PARAMS
                .iter()
                .filter(|o| (o.get)(&p) != (o.get)(&base))
                .map(|o| o.name)
                .collect();
            assert_eq!(
                changed,
                [def.name],
                "{}: set touches only its field",
                def.name
            );
        }
    }

    #[test]
    fn unknown_name_suggests_nearest() {
        let err = Params::default().set("theta_e", 1.0).unwrap_err();
        let msg = err.to_string();
        assert!(msg.contains("did you mean `theta_E`"), "{msg}");
        assert!(msg.contains("valid names: EI, rho_A"), "{msg}");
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
