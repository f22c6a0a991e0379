//! The physics of Chou, Cheng & Huang (2013), with nothing about time stepping, files or
//! terminals in it: parameters, mode shapes, the moving-load operators of eqs. (11)–(24) in their
//! structured form (diagonal plus rank two), and what the shoes and the vehicle feel.
//!
//! Every operator of the paper is `diag + U B Wᵀ` with U, W of two columns (one shoe per
//! column); keeping it in that form, instead of assembling N×N matrices, is what lets a time
//! step cost O(N).

mod modes;
pub mod motion;
mod params;
mod vehicle;

pub use modes::Modes;
pub use motion::{Drive, Kinematics, State};
pub use params::{MAX_MODES, MAX_STEPS, PARAM_NAMES, ParamError, Params, suggest};
pub use vehicle::{Derived, Sample, ShoeMotion, Tracker};

use serde::{Deserialize, Serialize};

/// Which reading of the paper a run follows (MODEL.md, "two conventions").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Conventions {
    /// The paper's eqs. (1)–(39) as printed: no hold-down, shoes leave at x = L − zeta_R,
    /// partial-derivative rates, tip-off pitch from eqs. (36)–(37). Reproduces t_F, t_R.
    #[default]
    Paper,
    /// The physically consistent variant: hold-down until thrust exceeds weight, shoes leave at
    /// x = L, the ζ̈·u′ term in the shoe accelerations, total-derivative rates, and the tip-off
    /// pitch integrated from θ̈*.
    Consistent,
}

impl std::str::FromStr for Conventions {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "paper" => Ok(Conventions::Paper),
            "consistent" => Ok(Conventions::Consistent),
            _ => Err(format!(
                "unknown conventions `{s}`; valid: paper, consistent"
            )),
        }
    }
}

impl std::fmt::Display for Conventions {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Conventions::Paper => "paper",
            Conventions::Consistent => "consistent",
        })
    }
}

/// The guideway model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Guideway {
    /// Modal Euler–Bernoulli beam with N modes.
    #[default]
    Elastic,
    /// Y ≡ 0: the rigid-guideway comparison model of Yao & Zhang.
    Rigid,
}

/// The two phases of a launch.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Phase {
    /// Both shoes on the rail, 0 ≤ t ≤ t_F.
    TwoShoe,
    /// Front shoe off, rear shoe on, t_F < t ≤ t_R.
    TipOff,
}

impl Phase {
    /// The name used in time-history files.
    pub fn name(self) -> &'static str {
        match self {
            Phase::TwoShoe => "two_shoe",
            Phase::TipOff => "tip_off",
        }
    }
}

/// How a run is set up besides its parameters.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Options {
    /// Paper or consistent reading.
    pub conventions: Conventions,
    /// Thrust or constant speed.
    pub drive: Drive,
    /// Elastic or rigid guideway.
    pub guideway: Guideway,
}

/// One fully resolved launch: parameters, motion, exit times, modes and derived constants.
#[derive(Debug, Clone)]
pub struct Launch {
    /// The parameters it was built from.
    pub params: Params,
    /// The run options.
    pub options: Options,
    /// Rear-shoe motion along the rail.
    pub kinematics: Kinematics,
    /// Guideway modes.
    pub modes: Modes,
    /// Constants of eq. (8) and the phases' load factors.
    pub derived: Derived,
    /// Time the front shoe leaves the rail, s.
    pub t_front_off: f64,
    /// Time the rear shoe leaves the rail (tip-off time), s.
    pub t_rear_off: f64,
}

impl Launch {
    /// Validates the parameters against the options and resolves the motion.
    pub fn new(params: &Params, options: Options) -> Result<Self, ParamError> {
        params.validate()?;
        let p = params;
        match options.drive {
            Drive::Thrust => {
                let weight = p.m * p.g * p.theta_e.sin();
                if p.p_max <= weight {
                    return Err(ParamError::NoClimb {
                        p_max: p.p_max,
                        weight,
                    });
                }
            }
            Drive::Speed(v) => {
                if !(v.is_finite() && v > 0.0) {
                    return Err(ParamError::OutOfRange {
                        name: "speed",
                        value: v,
                        expected: "a finite speed > 0 m/s".into(),
                    });
                }
            }
        }
        let (front_exit, rear_exit) = match options.conventions {
            Conventions::Paper => (p.zeta_f(), p.zeta_f() + p.d),
            Conventions::Consistent => (p.l - p.d, p.l),
        };
        if front_exit <= p.zeta_r {
            return Err(ParamError::OutOfRange {
                name: "d",
                value: p.d,
                expected: format!(
                    "d < L - 2 zeta_R = {}: in the paper convention the front shoe leaves at \
                     x = L - zeta_R, which it would already have passed at t = 0",
                    p.l - 2.0 * p.zeta_r
                ),
            });
        }
        let kinematics = Kinematics::new(p, options.drive, options.conventions);
        let t_front_off = kinematics.time_to_reach(front_exit);
        let t_rear_off = kinematics.time_to_reach(rear_exit);
        let steps = t_rear_off / p.dt;
        if steps.is_nan() || steps > MAX_STEPS {
            return Err(ParamError::TooManySteps {
                dt: p.dt,
                steps,
                limit: MAX_STEPS,
            });
        }
        for (phase, length) in [
            ("two-shoe phase", t_front_off),
            ("tip-off phase", t_rear_off - t_front_off),
        ] {
            if p.dt > length {
                return Err(ParamError::StepTooLong {
                    dt: p.dt,
                    phase,
                    length,
                });
            }
        }
        Ok(Launch {
            params: *p,
            options,
            kinematics,
            modes: Modes::new(p),
            derived: Derived::new(p),
            t_front_off,
            t_rear_off,
        })
    }

    /// 1 when the shoe accelerations carry the ζ̈·u′ term (consistent), else 0.
    fn kappa(&self) -> f64 {
        match self.options.conventions {
            Conventions::Paper => 0.0,
            Conventions::Consistent => 1.0,
        }
    }
}

/// The moving-load operators at one instant, in structured form:
/// M = I + U B Uᵀ, C = diag(2ξω) + U B Vᵀ, K = diag(ω²) + U B Gᵀ, load Q.
/// Column 0 is the rear shoe, column 1 the front shoe.
#[derive(Debug, Clone)]
pub struct Operators {
    /// φ at the shoes.
    pub u: [Vec<f64>; 2],
    /// 2 ζ̇ φ′ at the shoes (Coriolis).
    pub v: [Vec<f64>; 2],
    /// ζ̇² φ″ (+ ζ̈ φ′ in the consistent convention) at the shoes (centripetal).
    pub g: [Vec<f64>; 2],
    /// ρ_M A (two-shoe) or ρ_M* diag(1, 0) (tip-off).
    pub b: [[f64; 2]; 2],
    /// Generalized load Q (eq. 12) or Q* (eq. 21).
    pub q: Vec<f64>,
    /// Cosine scratch, k ⊙ cos(kx) per shoe.
    kc: [Vec<f64>; 2],
}

impl Operators {
    /// Workspace for N modes.
    pub fn new(n: usize) -> Self {
        let z = || vec![0.0; n];
        Operators {
            u: [z(), z()],
            v: [z(), z()],
            g: [z(), z()],
            b: [[0.0; 2]; 2],
            q: z(),
            kc: [z(), z()],
        }
    }

    /// Evaluates the operators of `phase` with the vehicle in state `st`.
    pub fn fill(&mut self, launch: &Launch, phase: Phase, st: State) {
        let m = &launch.modes;
        let dv = &launch.derived;
        let kappa = launch.kappa();
        for (col, x) in [st.z, st.z + launch.params.d].into_iter().enumerate() {
            m.shapes(x, &mut self.u[col], &mut self.kc[col]);
            let (u, v, g, kc) = (
                &self.u[col],
                &mut self.v[col],
                &mut self.g[col],
                &self.kc[col],
            );
            for i in 0..m.len() {
                v[i] = 2.0 * st.zd * kc[i];
                g[i] = -st.zd * st.zd * m.k2[i] * u[i] + kappa * st.zdd * kc[i];
            }
        }
        match phase {
            Phase::TwoShoe => {
                let (rm, a) = (dv.rho_m, dv.a);
                self.b = [[rm * a[0][0], rm * a[0][1]], [rm * a[1][0], rm * a[1][1]]];
                let (fr, ff) = (dv.rho_f * dv.r2, dv.rho_f * dv.r1);
                for i in 0..m.len() {
                    self.q[i] = fr * self.u[0][i] + ff * self.u[1][i];
                }
            }
            Phase::TipOff => {
                self.b = [[dv.rho_m_star, 0.0], [0.0, 0.0]];
                for i in 0..m.len() {
                    self.q[i] = dv.rho_f_star * self.u[0][i];
                }
            }
        }
    }
}

/// Scratch for evaluating what the shoes feel.
#[derive(Debug, Clone)]
pub struct ShoeScratch {
    s: [Vec<f64>; 2],
    kc: [Vec<f64>; 2],
}

impl ShoeScratch {
    /// Workspace for N modes.
    pub fn new(n: usize) -> Self {
        ShoeScratch {
            s: [vec![0.0; n], vec![0.0; n]],
            kc: [vec![0.0; n], vec![0.0; n]],
        }
    }
}

impl Launch {
    /// Deflection, deflection rate and transverse acceleration of the rail under each shoe,
    /// from the modal state (Y, Ẏ, Ÿ) at time t.
    pub fn shoe_motion(
        &self,
        t: f64,
        y: &[f64],
        v: &[f64],
        a: &[f64],
        ws: &mut ShoeScratch,
    ) -> ShoeMotion {
        let st = self.kinematics.at(t);
        let total = self.options.conventions == Conventions::Consistent;
        let kappa = self.kappa();
        let mut out = ShoeMotion {
            state: st,
            ..ShoeMotion::default()
        };
        for (col, x) in [st.z, st.z + self.params.d].into_iter().enumerate() {
            let (s, kc) = (&mut ws.s[col], &mut ws.kc[col]);
            self.modes.shapes(x, s, kc);
            let (mut sy, mut sv, mut sa, mut cy, mut cv, mut k2sy) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
            for i in 0..self.modes.len() {
                sy += s[i] * y[i];
                sv += s[i] * v[i];
                sa += s[i] * a[i];
                cy += kc[i] * y[i];
                cv += kc[i] * v[i];
                k2sy += self.modes.k2[i] * s[i] * y[i];
            }
            out.u[col] = sy;
            out.du[col] = if total { sv + st.zd * cy } else { sv };
            out.acc[col] = sa + 2.0 * st.zd * cv - st.zd * st.zd * k2sy + kappa * st.zdd * cy;
        }
        out
    }

    /// The rail under the shoes of a rigid guideway: it never moves.
    pub fn rigid_shoe_motion(&self, t: f64) -> ShoeMotion {
        ShoeMotion {
            state: self.kinematics.at(t),
            ..ShoeMotion::default()
        }
    }
}
