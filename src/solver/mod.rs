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
    Guideway, LANES, Lanes, Launch, ModalState, Operators, Phase, ProjectionSums, Projections,
    Sample, ShoeShapes, Tracker, finish_projections, lane_sum, project_group,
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
    yt: Lanes,
    vt: Lanes,
    rd: Lanes,
    dinv: Lanes,
    /// 2ξω_i.
    damp: Lanes,
    /// ω_i².
    stiff: Lanes,
    /// k_i².
    k2: Lanes,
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
        let xi = launch.params.xi;
        let work = m
            .omega
            .as_chunks::<LANES>()
            .0
            .iter()
            .zip(&m.k2_groups)
            .map(|(om, k2)| Work {
                damp: Lanes::new(om.map(|w| 2.0 * xi * w)),
                stiff: Lanes::new(om.map(|w| w * w)),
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
            .fill(launch, Phase::TwoShoe, launch.kinematics.at(0.0), None);
        for i in 0..launch.modes.len() {
            let w = launch.modes.omega[i];
            self.state.set(i, (self.ops.q(i) / (w * w), 0.0, 0.0));
        }
        self.restart(launch, Phase::TwoShoe, 0.0);
    }

    /// Solves M Ÿ = Q − C Ẏ − K Y for Ÿ at time t in `phase` (a phase's first acceleration).
    pub fn restart(&mut self, launch: &Launch, phase: Phase, t: f64) {
        self.ops.fill(launch, phase, launch.kinematics.at(t), None);
        let o = &self.ops;
        let groups = || {
            self.state
                .groups
                .iter()
                .zip(&o.shapes.groups)
                .zip(&self.work)
        };
        let mut p = [Lanes::ZERO; 2];
        for ((m, sh), w) in groups() {
            for (c, p) in p.iter_mut().enumerate() {
                *p += sh.kc[c] * (o.coriolis * m.v + o.slope * m.y)
                    - o.centripetal * w.k2 * sh.s[c] * m.y;
            }
        }
        let bp = mat_vec(&o.b, p.map(lane_sum));
        // M = I + U B Uᵀ: the rank-two solve with D = I and W = U.
        let mut rhs = vec![Lanes::ZERO; self.work.len()];
        let (mut pm, mut qv) = ([[Lanes::ZERO; 2]; 2], [Lanes::ZERO; 2]);
        for (((m, sh), w), r) in groups().zip(rhs.iter_mut()) {
            *r = o.load[0] * sh.s[0] + o.load[1] * sh.s[1]
                - w.damp * m.v
                - w.stiff * m.y
                - (sh.s[0] * bp[0] + sh.s[1] * bp[1]);
            for k in 0..2 {
                qv[k] += sh.s[k] * *r;
                pm[k][0] += sh.s[k] * sh.s[0];
                pm[k][1] += sh.s[k] * sh.s[1];
            }
        }
        let pm = pm.map(|row| row.map(lane_sum));
        let bz = mat_vec(&o.b, solve_capacitance(pm, o.b, qv.map(lane_sum)));
        for ((m, sh), r) in self.state.groups.iter_mut().zip(&o.shapes.groups).zip(&rhs) {
            m.a = *r - (sh.s[0] * bz[0] + sh.s[1] * bz[1]);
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
            let d = (1.0 - am) + (1.0 - af) * (h * gamma * w.damp + h * h * beta * w.stiff);
            w.dinv = Lanes::ONE / d;
        }
    }

    /// One generalized-α step from t to t + h in `phase` (after [`Stepper::set_step`] with h).
    /// The operators are evaluated at the scheme's intermediate time t + (1 − α_f) h. Returns
    /// the new state's projections onto `probe`, the shapes under the shoes at t + h, computed
    /// in the same pass as the update.
    ///
    /// Every loop runs over groups of [`LANES`] modes as SIMD vectors with one accumulator per
    /// lane; the summation order is fixed, so results do not depend on the CPU.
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
        self.ops.fill(
            launch,
            phase,
            launch.kinematics.at(t + (1.0 - af) * h),
            Some(probe),
        );
        let o = &self.ops;
        let (hg, hhb) = (h * gamma, h * h * beta);
        let (cor, cen, slo) = (
            Lanes::splat(o.coriolis),
            Lanes::splat(o.centripetal),
            Lanes::splat(o.slope),
        );
        let (l0, l1) = (Lanes::splat(o.load[0]), Lanes::splat(o.load[1]));
        let (cy, ca, cv) = (
            Lanes::splat(h),
            Lanes::splat(h * h * (0.5 - beta)),
            Lanes::splat(h * (1.0 - gamma)),
        );
        let (one_af, af_, am_) = (Lanes::splat(1.0 - af), Lanes::splat(af), Lanes::splat(am));
        // Predictors, and the coupled part of the right-hand side: p = Uᵀ(α_m a) + Vᵀ v_α + Gᵀ y_α.
        let mut p = [Lanes::ZERO; 2];
        for ((m, sh), w) in self
            .state
            .groups
            .iter()
            .zip(&o.shapes.groups)
            .zip(&mut self.work)
        {
            let yt = m.y + cy * m.v + ca * m.a;
            let vt = m.v + cv * m.a;
            w.yt = yt;
            w.vt = vt;
            let ya = one_af * yt + af_ * m.y;
            let va = one_af * vt + af_ * m.v;
            let ama = am_ * m.a;
            let slope_part = cor * va + slo * ya;
            let flat = ama - cen * w.k2 * ya;
            p[0] += sh.s[0] * flat + sh.kc[0] * slope_part;
            p[1] += sh.s[1] * flat + sh.kc[1] * slope_part;
            w.rd = l0 * sh.s[0] + l1 * sh.s[1] - ama - w.damp * va - w.stiff * ya;
        }
        let bp = mat_vec(&o.b, p.map(lane_sum));
        let (bp0, bp1) = (Lanes::splat(bp[0]), Lanes::splat(bp[1]));
        // D⁻¹ r, and the 2×2 capacitance system Wᵀ D⁻¹ U of the rank-two update, with
        // W_c = (1 − α_m) s_c + (1 − α_f)(hγ V_c + h²β G_c) = wa_i s_c + wb kc_c.
        let wb = Lanes::splat((1.0 - af) * (hg * o.coriolis + hhb * o.slope));
        let wk = Lanes::splat((1.0 - af) * hhb * o.centripetal);
        let one_am = Lanes::splat(1.0 - am);
        let mut acc = [Lanes::ZERO; 6];
        for (sh, w) in o.shapes.groups.iter().zip(&mut self.work) {
            let r = (w.rd - (sh.s[0] * bp0 + sh.s[1] * bp1)) * w.dinv;
            w.rd = r;
            let wa = one_am - wk * w.k2;
            let w0 = wa * sh.s[0] + wb * sh.kc[0];
            let w1 = wa * sh.s[1] + wb * sh.kc[1];
            let (ds0, ds1) = (w.dinv * sh.s[0], w.dinv * sh.s[1]);
            acc[0] += w0 * r;
            acc[1] += w1 * r;
            acc[2] += w0 * ds0;
            acc[3] += w0 * ds1;
            acc[4] += w1 * ds0;
            acc[5] += w1 * ds1;
        }
        let [q0, q1, p00, p01, p10, p11] = acc.map(lane_sum);
        let bz = mat_vec(
            &o.b,
            solve_capacitance([[p00, p01], [p10, p11]], o.b, [q0, q1]),
        );
        let (bz0, bz1, hg, hhb) = (
            Lanes::splat(bz[0]),
            Lanes::splat(bz[1]),
            Lanes::splat(hg),
            Lanes::splat(hhb),
        );
        let mut proj = ProjectionSums::default();
        let groups = self
            .state
            .groups
            .iter_mut()
            .zip(&o.shapes.groups)
            .zip(&self.work);
        for (((m, sh), w), pr) in groups.zip(&probe.groups) {
            let x = w.rd - w.dinv * (sh.s[0] * bz0 + sh.s[1] * bz1);
            m.a = x;
            m.y = w.yt + hhb * x;
            m.v = w.vt + hg * x;
            project_group(&mut proj, m, pr, w.k2);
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
            let at = launch.probe(t, probe);
            launch.shoe_motion(at, &launch.project(&st.state, probe))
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
                let at = launch.probe(t_next, &mut probe);
                launch.shoe_motion(at, &st.step(launch, phase, t, h, &probe))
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
