//! Time stepping: generalized-α (Chung & Hulbert 1993) on the structured moving-load system,
//! one step at a time from t = 0 to t_F, a restart, then t_F to t_R. It knows the operators'
//! shape (diagonal plus rank two) but none of the launch physics behind them.
//!
//! Why generalized-α: a stiff guideway (EI = 1.2e15) has ω₁·dt ≈ 40, so the scheme must be
//! unconditionally stable *and* damp the modes it cannot resolve; ρ∞ = 0.8 does both while
//! staying second-order accurate on the resolved ones (MODEL.md).

#[cfg(test)]
mod dense;

use crate::model::{Guideway, Launch, Operators, Phase, Sample, ShoeScratch, Tracker};
use thiserror::Error;

/// Spectral radius at infinite frequency of the generalized-α scheme.
pub const RHO_INF: f64 = 0.8;

/// The generalized-α coefficients for a spectral radius ρ∞.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Alpha {
    /// α_m.
    pub am: f64,
    /// α_f.
    pub af: f64,
    /// Newmark γ.
    pub gamma: f64,
    /// Newmark β.
    pub beta: f64,
}

impl Alpha {
    /// Chung & Hulbert's optimal parameters for ρ∞.
    pub fn new(rho_inf: f64) -> Self {
        let am = (2.0 * rho_inf - 1.0) / (rho_inf + 1.0);
        let af = rho_inf / (rho_inf + 1.0);
        let gamma = 0.5 - am + af;
        let beta = 0.25 * (1.0 - am + af).powi(2);
        Alpha {
            am,
            af,
            gamma,
            beta,
        }
    }
}

/// Why a run stopped early.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum SolveError {
    /// The modal state stopped being finite.
    #[error("the solution became non-finite at t = {t} s in mode {mode}")]
    NonFinite {
        /// Time of the step, s.
        t: f64,
        /// 1-based mode number of the first non-finite coordinate.
        mode: usize,
    },
}

/// Receives each row of a run's response as it is computed.
pub trait Observer {
    /// Called at t = 0, after every step, and once more at t_F for the start of tip-off.
    fn observe(&mut self, sample: &Sample);
}

impl<A: Observer, B: Observer> Observer for (A, B) {
    fn observe(&mut self, s: &Sample) {
        self.0.observe(s);
        self.1.observe(s);
    }
}

/// How a completed run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Termination {
    /// The rear shoe reached its exit: the run is complete.
    RearShoeOff,
}

/// The end of a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RunEnd {
    /// Why it ended.
    pub reason: Termination,
    /// Time steps taken.
    pub steps: usize,
}

/// The modal state and every buffer a run needs, allocated once.
#[derive(Debug, Clone)]
pub struct Stepper {
    alpha: Alpha,
    /// Y, Ẏ, Ÿ.
    pub y: Vec<f64>,
    /// Ẏ.
    pub v: Vec<f64>,
    /// Ÿ.
    pub a: Vec<f64>,
    yt: Vec<f64>,
    vt: Vec<f64>,
    rd: Vec<f64>,
    dinv: Vec<f64>,
    ops: Operators,
}

impl Stepper {
    /// Buffers for N modes.
    pub fn new(n: usize, alpha: Alpha) -> Self {
        let z = || vec![0.0; n];
        Stepper {
            alpha,
            y: z(),
            v: z(),
            a: z(),
            yt: z(),
            vt: z(),
            rd: z(),
            dinv: z(),
            ops: Operators::new(n),
        }
    }

    /// Sets Y to the static deflection of eq. (16), Ẏ = 0, and Ÿ from the equation of motion.
    pub fn start(&mut self, launch: &Launch) {
        self.ops
            .fill(launch, Phase::TwoShoe, launch.kinematics.at(0.0));
        for i in 0..self.y.len() {
            self.y[i] = self.ops.q[i] / launch.modes.omega[i].powi(2);
            self.v[i] = 0.0;
        }
        self.restart(launch, Phase::TwoShoe, 0.0);
    }

    /// Solves M Ÿ = Q − C Ẏ − K Y for Ÿ at time t in `phase` (a phase's first acceleration).
    pub fn restart(&mut self, launch: &Launch, phase: Phase, t: f64) {
        self.ops.fill(launch, phase, launch.kinematics.at(t));
        let (om, xi) = (&launch.modes.omega, launch.params.xi);
        let o = &self.ops;
        let n = self.y.len();
        let mut p = [0.0; 2];
        for i in 0..n {
            for (c, pc) in p.iter_mut().enumerate() {
                *pc += o.v[c][i] * self.v[i] + o.g[c][i] * self.y[i];
            }
        }
        let bp = mat_vec(&o.b, p);
        for i in 0..n {
            self.rd[i] = o.q[i]
                - 2.0 * xi * om[i] * self.v[i]
                - om[i] * om[i] * self.y[i]
                - (o.u[0][i] * bp[0] + o.u[1][i] * bp[1]);
            self.dinv[i] = 1.0;
        }
        // M = I + U B Uᵀ: the rank-two solve with W = U.
        let (mut pm, mut qv) = ([[0.0; 2]; 2], [0.0; 2]);
        for i in 0..n {
            for k in 0..2 {
                qv[k] += o.u[k][i] * self.rd[i];
                for l in 0..2 {
                    pm[k][l] += o.u[k][i] * o.u[l][i];
                }
            }
        }
        let bz = mat_vec(&o.b, solve_capacitance(pm, o.b, qv));
        for i in 0..n {
            self.a[i] = self.rd[i] - (o.u[0][i] * bz[0] + o.u[1][i] * bz[1]);
        }
    }

    /// Prepares the diagonal of the effective matrix for steps of length h.
    pub fn set_step(&mut self, launch: &Launch, h: f64) {
        let Alpha {
            am,
            af,
            gamma,
            beta,
        } = self.alpha;
        let (om, xi) = (&launch.modes.omega, launch.params.xi);
        for i in 0..self.dinv.len() {
            let d = (1.0 - am)
                + (1.0 - af) * (h * gamma * 2.0 * xi * om[i] + h * h * beta * om[i] * om[i]);
            self.dinv[i] = 1.0 / d;
        }
    }

    /// One generalized-α step from t to t + h in `phase` (after [`Stepper::set_step`] with h).
    /// The operators are evaluated at the scheme's intermediate time t + (1 − α_f) h.
    pub fn step(&mut self, launch: &Launch, phase: Phase, t: f64, h: f64) {
        let Alpha {
            am,
            af,
            gamma,
            beta,
        } = self.alpha;
        self.ops
            .fill(launch, phase, launch.kinematics.at(t + (1.0 - af) * h));
        let (om, xi) = (&launch.modes.omega, launch.params.xi);
        let o = &self.ops;
        let n = self.y.len();
        let (hg, hhb) = (h * gamma, h * h * beta);
        // Predictors, and the coupled part of the right-hand side.
        let mut p = [0.0; 2];
        for i in 0..n {
            let (y, v, a) = (self.y[i], self.v[i], self.a[i]);
            self.yt[i] = y + h * v + h * h * (0.5 - beta) * a;
            self.vt[i] = v + h * (1.0 - gamma) * a;
            let ya = (1.0 - af) * self.yt[i] + af * y;
            let va = (1.0 - af) * self.vt[i] + af * v;
            for (c, pc) in p.iter_mut().enumerate() {
                *pc += o.u[c][i] * am * a + o.v[c][i] * va + o.g[c][i] * ya;
            }
            // Keep the interpolated state in the buffers it replaces below.
            self.rd[i] = o.q[i] - am * a - 2.0 * xi * om[i] * va - om[i] * om[i] * ya;
        }
        let bp = mat_vec(&o.b, p);
        // D⁻¹ r and the 2×2 capacitance system of the rank-two update.
        let (mut pm, mut qv) = ([[0.0; 2]; 2], [0.0; 2]);
        for i in 0..n {
            let rd = (self.rd[i] - (o.u[0][i] * bp[0] + o.u[1][i] * bp[1])) * self.dinv[i];
            self.rd[i] = rd;
            for k in 0..2 {
                let w = (1.0 - am) * o.u[k][i] + (1.0 - af) * (hg * o.v[k][i] + hhb * o.g[k][i]);
                qv[k] += w * rd;
                pm[k][0] += w * self.dinv[i] * o.u[0][i];
                pm[k][1] += w * self.dinv[i] * o.u[1][i];
            }
        }
        let bz = mat_vec(&o.b, solve_capacitance(pm, o.b, qv));
        for i in 0..n {
            let x = self.rd[i] - self.dinv[i] * (o.u[0][i] * bz[0] + o.u[1][i] * bz[1]);
            self.a[i] = x;
            self.y[i] = self.yt[i] + hhb * x;
            self.v[i] = self.vt[i] + hg * x;
        }
    }

    /// The 1-based number of the first mode whose state is not finite, if any.
    pub fn non_finite_mode(&self) -> Option<usize> {
        (0..self.y.len())
            .find(|&i| !(self.y[i].is_finite() && self.v[i].is_finite() && self.a[i].is_finite()))
            .map(|i| i + 1)
    }
}

fn mat_vec(b: &[[f64; 2]; 2], p: [f64; 2]) -> [f64; 2] {
    [
        b[0][0] * p[0] + b[0][1] * p[1],
        b[1][0] * p[0] + b[1][1] * p[1],
    ]
}

/// Solves (I + P B) z = q for the 2-vector z.
fn solve_capacitance(p: [[f64; 2]; 2], b: [[f64; 2]; 2], q: [f64; 2]) -> [f64; 2] {
    let m00 = 1.0 + p[0][0] * b[0][0] + p[0][1] * b[1][0];
    let m01 = p[0][0] * b[0][1] + p[0][1] * b[1][1];
    let m10 = p[1][0] * b[0][0] + p[1][1] * b[1][0];
    let m11 = 1.0 + p[1][0] * b[0][1] + p[1][1] * b[1][1];
    let det = m00 * m11 - m01 * m10;
    [
        (m11 * q[0] - m01 * q[1]) / det,
        (m00 * q[1] - m10 * q[0]) / det,
    ]
}

/// Number of equal steps of at most `dt` that cover `length`, landing exactly on its end.
pub fn steps_for(length: f64, dt: f64) -> usize {
    ((length / dt) * (1.0 - 1e-12)).ceil().max(1.0) as usize
}

/// Runs a launch from t = 0 to the tip-off time t_R, passing every response row to `obs`.
pub fn simulate<O: Observer>(launch: &Launch, obs: &mut O) -> Result<RunEnd, SolveError> {
    let p = &launch.params;
    let elastic = launch.options.guideway == Guideway::Elastic;
    let mut tracker = Tracker::new(p, launch.options.conventions, launch.t_front_off);
    let mut st = Stepper::new(if elastic { p.n } else { 0 }, Alpha::new(RHO_INF));
    let mut scratch = ShoeScratch::new(if elastic { p.n } else { 0 });
    let shoes = |st: &Stepper, scratch: &mut ShoeScratch, t: f64| {
        if elastic {
            launch.shoe_motion(t, &st.y, &st.v, &st.a, scratch)
        } else {
            launch.rigid_shoe_motion(t)
        }
    };
    if elastic {
        st.start(launch);
    }
    obs.observe(&tracker.sample(Phase::TwoShoe, 0.0, &shoes(&st, &mut scratch, 0.0)));
    let mut steps = 0;
    let phases = [
        (Phase::TwoShoe, 0.0, launch.t_front_off),
        (Phase::TipOff, launch.t_front_off, launch.t_rear_off),
    ];
    for (phase, t0, t1) in phases {
        let n = steps_for(t1 - t0, p.dt);
        let h = (t1 - t0) / n as f64;
        if phase == Phase::TipOff {
            if elastic {
                st.restart(launch, phase, t0);
            }
            obs.observe(&tracker.sample(phase, t0, &shoes(&st, &mut scratch, t0)));
        }
        if elastic {
            st.set_step(launch, h);
        }
        for i in 0..n {
            let t = t0 + i as f64 * h;
            let t_next = if i + 1 == n {
                t1
            } else {
                t0 + (i + 1) as f64 * h
            };
            if elastic {
                st.step(launch, phase, t, h);
            }
            let sample = tracker.sample(phase, t_next, &shoes(&st, &mut scratch, t_next));
            // Any non-finite coordinate reaches these sums; find which only when one does.
            if !(sample.cg.is_finite()
                && sample.pitch_rate.is_finite()
                && sample.rear_force.is_finite())
            {
                let mode = st.non_finite_mode().unwrap_or(0);
                return Err(SolveError::NonFinite { t: t_next, mode });
            }
            obs.observe(&sample);
        }
        steps += n;
    }
    Ok(RunEnd {
        reason: Termination::RearShoeOff,
        steps,
    })
}
