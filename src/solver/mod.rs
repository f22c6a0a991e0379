//! Time stepping: generalized-α (Chung & Hulbert 1993) on the structured moving-load system,
//! one step at a time from t = 0 to t_F, a restart, then t_F to t_R. It knows the operators'
//! shape (diagonal plus rank two) but none of the launch physics behind them.
//!
//! Why generalized-α: a stiff guideway (EI = 1.2e15) has ω₁·dt ≈ 40, so the scheme must be
//! unconditionally stable *and* damp the modes it cannot resolve; ρ∞ = 0.8 does both while
//! staying second-order accurate on the resolved ones (MODEL.md).

#[cfg(test)]
mod dense;

use crate::model::{
    Guideway, LANES, Launch, ModalState, Operators, Phase, Projections, Sample, ShoeShapes,
    Tracker, finish_projections, lane_sum, project_group,
};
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

/// Per-group scratch and constants of the step, kept beside each other so that every loop
/// walks a handful of arrays.
#[derive(Debug, Clone, Copy, Default)]
struct Work {
    yt: [f64; LANES],
    vt: [f64; LANES],
    rd: [f64; LANES],
    dinv: [f64; LANES],
    /// 2ξω_i.
    damp: [f64; LANES],
    /// ω_i².
    stiff: [f64; LANES],
    /// k_i².
    k2: [f64; LANES],
}

/// The modal state and every buffer a run needs, allocated once.
#[derive(Debug, Clone)]
pub struct Stepper {
    alpha: Alpha,
    /// Y, Ẏ, Ÿ.
    pub state: ModalState,
    work: Vec<Work>,
    ops: Operators,
}

impl Stepper {
    /// Buffers for the modes of `launch`.
    pub fn new(launch: &Launch, alpha: Alpha) -> Self {
        let m = &launch.modes;
        let (om, k2) = (m.omega.as_chunks::<LANES>().0, m.k2.as_chunks::<LANES>().0);
        let xi = launch.params.xi;
        let work = om
            .iter()
            .zip(k2)
            .map(|(om, k2)| Work {
                damp: om.map(|w| 2.0 * xi * w),
                stiff: om.map(|w| w * w),
                k2: *k2,
                ..Work::default()
            })
            .collect();
        Stepper {
            alpha,
            state: ModalState::new(m.len()),
            work,
            ops: Operators::new(m.len()),
        }
    }

    /// Sets Y to the static deflection of eq. (16), Ẏ = 0, and Ÿ from the equation of motion.
    pub fn start(&mut self, launch: &Launch) {
        self.ops
            .fill(launch, Phase::TwoShoe, launch.kinematics.at(0.0));
        for i in 0..launch.modes.len() {
            let w = launch.modes.omega[i];
            self.state.set(i, (self.ops.q(i) / (w * w), 0.0, 0.0));
        }
        self.restart(launch, Phase::TwoShoe, 0.0);
    }

    /// Solves M Ÿ = Q − C Ẏ − K Y for Ÿ at time t in `phase` (a phase's first acceleration).
    pub fn restart(&mut self, launch: &Launch, phase: Phase, t: f64) {
        self.ops.fill(launch, phase, launch.kinematics.at(t));
        let o = &self.ops;
        let groups = || {
            self.state
                .groups
                .iter()
                .zip(&o.shapes.groups)
                .zip(&self.work)
        };
        let mut p = [[0.0; LANES]; 2];
        for ((m, sh), w) in groups() {
            for c in 0..2 {
                for l in 0..LANES {
                    p[c][l] += sh.kc[c][l] * (o.coriolis * m.v[l] + o.slope * m.y[l])
                        - o.centripetal * w.k2[l] * sh.s[c][l] * m.y[l];
                }
            }
        }
        let bp = mat_vec(&o.b, p.map(lane_sum));
        // M = I + U B Uᵀ: the rank-two solve with D = I and W = U.
        let mut rhs = vec![[0.0; LANES]; self.work.len()];
        let (mut pm, mut qv) = ([[[0.0; LANES]; 2]; 2], [[0.0; LANES]; 2]);
        for (((m, sh), w), r) in groups().zip(rhs.iter_mut()) {
            for l in 0..LANES {
                r[l] = o.load[0] * sh.s[0][l] + o.load[1] * sh.s[1][l]
                    - w.damp[l] * m.v[l]
                    - w.stiff[l] * m.y[l]
                    - (sh.s[0][l] * bp[0] + sh.s[1][l] * bp[1]);
                for k in 0..2 {
                    qv[k][l] += sh.s[k][l] * r[l];
                    pm[k][0][l] += sh.s[k][l] * sh.s[0][l];
                    pm[k][1][l] += sh.s[k][l] * sh.s[1][l];
                }
            }
        }
        let pm = pm.map(|row| row.map(lane_sum));
        let bz = mat_vec(&o.b, solve_capacitance(pm, o.b, qv.map(lane_sum)));
        for ((m, sh), r) in self.state.groups.iter_mut().zip(&o.shapes.groups).zip(&rhs) {
            for l in 0..LANES {
                m.a[l] = r[l] - (sh.s[0][l] * bz[0] + sh.s[1][l] * bz[1]);
            }
        }
    }

    /// Prepares the diagonal of the effective matrix for steps of length h.
    pub fn set_step(&mut self, h: f64) {
        let Alpha {
            am,
            af,
            gamma,
            beta,
        } = self.alpha;
        for w in &mut self.work {
            for l in 0..LANES {
                let d =
                    (1.0 - am) + (1.0 - af) * (h * gamma * w.damp[l] + h * h * beta * w.stiff[l]);
                w.dinv[l] = 1.0 / d;
            }
        }
    }

    /// One generalized-α step from t to t + h in `phase` (after [`Stepper::set_step`] with h).
    /// The operators are evaluated at the scheme's intermediate time t + (1 − α_f) h. Returns
    /// the new state's projections onto `probe`, the shapes under the shoes at t + h, computed
    /// in the same pass as the update.
    ///
    /// Every loop runs over groups of [`LANES`] modes with one accumulator per lane, so it
    /// vectorizes; the summation order is fixed, so results do not depend on the CPU.
    #[inline]
    pub fn step(
        &mut self,
        launch: &Launch,
        phase: Phase,
        t: f64,
        h: f64,
        probe: &ShoeShapes,
    ) -> Projections {
        let Alpha {
            am,
            af,
            gamma,
            beta,
        } = self.alpha;
        self.ops
            .fill(launch, phase, launch.kinematics.at(t + (1.0 - af) * h));
        let o = &self.ops;
        let (hg, hhb) = (h * gamma, h * h * beta);
        let (cor, cen, slo) = (o.coriolis, o.centripetal, o.slope);
        let (l0, l1) = (o.load[0], o.load[1]);
        // Predictors, and the coupled part of the right-hand side: p = Uᵀ(α_m a) + Vᵀ v_α + Gᵀ y_α.
        let mut p = [[0.0; LANES]; 2];
        for ((m, sh), w) in self
            .state
            .groups
            .iter()
            .zip(&o.shapes.groups)
            .zip(&mut self.work)
        {
            for l in 0..LANES {
                let yt = m.y[l] + h * m.v[l] + h * h * (0.5 - beta) * m.a[l];
                let vt = m.v[l] + h * (1.0 - gamma) * m.a[l];
                w.yt[l] = yt;
                w.vt[l] = vt;
                let ya = (1.0 - af) * yt + af * m.y[l];
                let va = (1.0 - af) * vt + af * m.v[l];
                let ama = am * m.a[l];
                let slope_part = cor * va + slo * ya;
                let flat = ama - cen * w.k2[l] * ya;
                p[0][l] += sh.s[0][l] * flat + sh.kc[0][l] * slope_part;
                p[1][l] += sh.s[1][l] * flat + sh.kc[1][l] * slope_part;
                w.rd[l] =
                    l0 * sh.s[0][l] + l1 * sh.s[1][l] - ama - w.damp[l] * va - w.stiff[l] * ya;
            }
        }
        let bp = mat_vec(&o.b, p.map(lane_sum));
        // D⁻¹ r, and the 2×2 capacitance system Wᵀ D⁻¹ U of the rank-two update, with
        // W_c = (1 − α_m) s_c + (1 − α_f)(hγ V_c + h²β G_c) = wa_i s_c + wb kc_c.
        let wb = (1.0 - af) * (hg * cor + hhb * slo);
        let wk = (1.0 - af) * hhb * cen;
        let mut acc = [[0.0; LANES]; 6];
        for (sh, w) in o.shapes.groups.iter().zip(&mut self.work) {
            for l in 0..LANES {
                let r = (w.rd[l] - (sh.s[0][l] * bp[0] + sh.s[1][l] * bp[1])) * w.dinv[l];
                w.rd[l] = r;
                let wa = (1.0 - am) - wk * w.k2[l];
                let w0 = wa * sh.s[0][l] + wb * sh.kc[0][l];
                let w1 = wa * sh.s[1][l] + wb * sh.kc[1][l];
                let (ds0, ds1) = (w.dinv[l] * sh.s[0][l], w.dinv[l] * sh.s[1][l]);
                acc[0][l] += w0 * r;
                acc[1][l] += w1 * r;
                acc[2][l] += w0 * ds0;
                acc[3][l] += w0 * ds1;
                acc[4][l] += w1 * ds0;
                acc[5][l] += w1 * ds1;
            }
        }
        let [q0, q1, p00, p01, p10, p11] = acc.map(lane_sum);
        let bz = mat_vec(
            &o.b,
            solve_capacitance([[p00, p01], [p10, p11]], o.b, [q0, q1]),
        );
        let mut proj = [[[0.0; LANES]; 6]; 2];
        let groups = self
            .state
            .groups
            .iter_mut()
            .zip(&o.shapes.groups)
            .zip(&self.work);
        for (((m, sh), w), pr) in groups.zip(&probe.groups) {
            for l in 0..LANES {
                let x = w.rd[l] - w.dinv[l] * (sh.s[0][l] * bz[0] + sh.s[1][l] * bz[1]);
                m.a[l] = x;
                m.y[l] = w.yt[l] + hhb * x;
                m.v[l] = w.vt[l] + hg * x;
            }
            project_group(&mut proj, m, pr, &w.k2);
        }
        finish_projections(proj)
    }

    /// The 1-based number of the first mode whose state is not finite, if any.
    pub fn non_finite_mode(&self) -> Option<usize> {
        (0..self.state.groups.len() * LANES)
            .find(|&i| {
                let (y, v, a) = self.state.get(i);
                !(y.is_finite() && v.is_finite() && a.is_finite())
            })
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
    let mut st = Stepper::new(launch, Alpha::new(RHO_INF));
    let mut probe = ShoeShapes::new(p.n);
    let shoes = |st: &Stepper, probe: &mut ShoeShapes, t: f64| {
        if elastic {
            launch.probe(t, probe);
            launch.shoe_motion(t, &launch.project(&st.state, probe))
        } else {
            launch.rigid_shoe_motion(t)
        }
    };
    if elastic {
        st.start(launch);
    }
    obs.observe(&tracker.sample(Phase::TwoShoe, 0.0, &shoes(&st, &mut probe, 0.0)));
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
            obs.observe(&tracker.sample(phase, t0, &shoes(&st, &mut probe, t0)));
        }
        if elastic {
            st.set_step(h);
        }
        for i in 0..n {
            let t = t0 + i as f64 * h;
            let t_next = if i + 1 == n {
                t1
            } else {
                t0 + (i + 1) as f64 * h
            };
            let shoe_motion = if elastic {
                launch.probe(t_next, &mut probe);
                launch.shoe_motion(t_next, &st.step(launch, phase, t, h, &probe))
            } else {
                launch.rigid_shoe_motion(t_next)
            };
            let sample = tracker.sample(phase, t_next, &shoe_motion);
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
