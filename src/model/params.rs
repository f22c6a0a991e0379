//! The inputs of one simulation, named as in MODEL.md's table so that the CLI, spec files and
//! results all speak the same names. `Default` is the paper's Table 1; `validate` is the one
//! place that decides whether a parameter set describes a launch the model can handle.

use serde::{Deserialize, Serialize};
use thiserror::Error;

/// The parameters of one launch: guideway, vehicle, thrust and solver.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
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
    /// Time step, s (> 0, at most one phase long; default 1e-4).
    pub dt: f64,
    /// Number of guideway modes (1 ≤ N ≤ 2000; default 10).
    #[serde(rename = "N")]
    pub n: usize,
}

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
            n: 10,
        }
    }
}

/// The ASCII names of every parameter, in Table 1 order.
pub const PARAM_NAMES: [&str; 15] = [
    "EI", "rho_A", "xi", "L", "theta_E", "m", "J", "d", "d1", "zeta_R", "t_b", "P_max", "g", "dt",
    "N",
];

/// Most modes a run may use; more is refused up front rather than run for hours.
pub const MAX_MODES: usize = 2000;
/// Why the mode limit is where it is, and how to move it.
const MODES_LIMIT: &str = "(the limit tipoff::model::MAX_MODES: Table 1 converges by N = 20; raise the constant and rebuild for more)";

/// Most time steps a run may take.
pub const MAX_STEPS: f64 = 1e8;

/// Why a parameter set was refused.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ParamError {
    /// A name that is not one of [`PARAM_NAMES`].
    #[error("unknown parameter `{name}`{hint}; valid names: {}", PARAM_NAMES.join(", "))]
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
    /// The time step is longer than a phase.
    #[error("dt = {dt} s is longer than the {phase} ({length} s); use dt < {length}")]
    StepTooLong {
        /// dt.
        dt: f64,
        /// Which phase.
        phase: &'static str,
        /// Its length, s.
        length: f64,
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

impl Params {
    /// Sets one parameter by its ASCII name (as in [`PARAM_NAMES`]).
    pub fn set(&mut self, name: &str, value: f64) -> Result<(), ParamError> {
        match name {
            "EI" => self.ei = value,
            "rho_A" => self.rho_a = value,
            "xi" => self.xi = value,
            "L" => self.l = value,
            "theta_E" => self.theta_e = value,
            "m" => self.m = value,
            "J" => self.j = value,
            "d" => self.d = value,
            "d1" => self.d1 = value,
            "zeta_R" => self.zeta_r = value,
            "t_b" => self.t_b = value,
            "P_max" => self.p_max = value,
            "g" => self.g = value,
            "dt" => self.dt = value,
            "N" => {
                if !(value.is_finite()
                    && value >= 1.0
                    && value.fract() == 0.0
                    && value <= MAX_MODES as f64)
                {
                    return Err(ParamError::OutOfRange {
                        name: "N",
                        value,
                        expected: format!(
                            "a whole number of modes from 1 to {MAX_MODES} {MODES_LIMIT}"
                        ),
                    });
                }
                self.n = value as usize;
            }
            _ => {
                return Err(ParamError::UnknownName {
                    name: name.to_string(),
                    hint: suggest(name, &PARAM_NAMES)
                        .map(|s| format!(", did you mean `{s}`?"))
                        .unwrap_or_default(),
                });
            }
        }
        Ok(())
    }

    /// Reads one parameter by its ASCII name.
    pub fn get(&self, name: &str) -> Option<f64> {
        Some(match name {
            "EI" => self.ei,
            "rho_A" => self.rho_a,
            "xi" => self.xi,
            "L" => self.l,
            "theta_E" => self.theta_e,
            "m" => self.m,
            "J" => self.j,
            "d" => self.d,
            "d1" => self.d1,
            "zeta_R" => self.zeta_r,
            "t_b" => self.t_b,
            "P_max" => self.p_max,
            "g" => self.g,
            "dt" => self.dt,
            "N" => self.n as f64,
            _ => return None,
        })
    }

    /// Distance from the front shoe to the upper end at t = 0, m: always L − zeta_R − d.
    pub fn zeta_f(&self) -> f64 {
        self.l - self.zeta_r - self.d
    }

    /// Checks every range that does not depend on the motion (see
    /// [`crate::model::Launch::new`] for the thrust and phase-length checks).
    pub fn validate(&self) -> Result<(), ParamError> {
        let pos = "a finite number > 0";
        check("EI", self.ei, self.ei > 0.0, pos)?;
        check("rho_A", self.rho_a, self.rho_a > 0.0, pos)?;
        check("xi", self.xi, (0.0..1.0).contains(&self.xi), "0 <= xi < 1")?;
        check("L", self.l, self.l > 0.0, pos)?;
        check(
            "theta_E",
            self.theta_e,
            (0.0..std::f64::consts::FRAC_PI_2).contains(&self.theta_e),
            "0 <= theta_E < pi/2 rad",
        )?;
        check("m", self.m, self.m > 0.0, pos)?;
        check("J", self.j, self.j >= 0.0, "a finite number >= 0 (kg m^2)")?;
        check("d", self.d, self.d > 0.0, pos)?;
        check(
            "d1",
            self.d1,
            self.d1 >= 0.0 && self.d1 <= self.d,
            &format!("0 <= d1 <= d = {} (the CG between the shoes)", self.d),
        )?;
        check(
            "zeta_R",
            self.zeta_r,
            self.zeta_r >= 0.0,
            "a finite number >= 0",
        )?;
        check("t_b", self.t_b, self.t_b >= 0.0, "a finite number >= 0")?;
        check("P_max", self.p_max, self.p_max > 0.0, pos)?;
        check("g", self.g, self.g > 0.0, pos)?;
        check("dt", self.dt, self.dt > 0.0, pos)?;
        if self.n < 1 || self.n > MAX_MODES {
            return Err(ParamError::OutOfRange {
                name: "N",
                value: self.n as f64,
                expected: format!("a whole number of modes from 1 to {MAX_MODES} {MODES_LIMIT}"),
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

fn check(name: &'static str, value: f64, ok: bool, expected: &str) -> Result<(), ParamError> {
    if value.is_finite() && ok {
        Ok(())
    } else {
        Err(ParamError::OutOfRange {
            name,
            value,
            expected: expected.to_string(),
        })
    }
}

/// The candidate closest to `name` by edit distance, if it is plausibly a typo.
pub fn suggest<'a>(name: &str, candidates: &[&'a str]) -> Option<&'a str> {
    let lower = name.to_ascii_lowercase();
    candidates
        .iter()
        .map(|c| (levenshtein(&lower, &c.to_ascii_lowercase()), *c))
        .filter(|(dist, c)| *dist <= 2.max(c.len() / 3))
        .min_by_key(|(dist, _)| *dist)
        .map(|(_, c)| c)
}

fn levenshtein(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut prev = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let cur = row[j + 1];
            row[j + 1] = (prev + usize::from(ca != *cb)).min(row[j] + 1).min(cur + 1);
            prev = cur;
        }
    }
    row[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_is_table_1_and_valid() {
        let p = Params::default();
        p.validate().unwrap();
        assert!((p.zeta_f() - 4.2).abs() < 1e-12);
        for name in PARAM_NAMES {
            let v = p.get(name).unwrap();
            let mut q = p;
            q.set(name, v).unwrap();
            assert_eq!(p, q, "{name}");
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
        let cases: [(&str, f64, &str); 8] = [
            ("EI", -1.0, "EI = -1"),
            ("rho_A", 0.0, "rho_A = 0"),
            ("m", f64::NAN, "m = NaN"),
            ("L", 0.0, "L = 0"),
            ("d", -3.0, "d = -3"),
            ("dt", 0.0, "dt = 0"),
            ("xi", 1.0, "0 <= xi < 1"),
            ("zeta_R", -0.1, "zeta_R = -0.1"),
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
        assert!(p.clone().set("N", 0.0).is_err());
        assert!(p.clone().set("N", 2.5).is_err());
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
