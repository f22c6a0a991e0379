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
    /// D⁻¹ r of the current step.
    dr: Lanes,
    /// Per phase: D⁻¹, and the damping and inertia coefficients of r folded with the
    /// predictors (r = Q − ω² Y − e_v Ẏ − e_a Ÿ).
    dinv: Lanes,
    e_v: Lanes,
    e_a: Lanes,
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

    /// Prepares the per-phase coefficients for steps of length h: the diagonal of the effective
    /// matrix, and the predictors folded into the right-hand side.
    pub fn set_step(&mut self, h: f64) {
        let Alpha {
            am,
            af,
            gamma,
            beta,
        } = self.alpha;
        let (hv, ha, hb) = (
            (1.0 - af) * h,
            (1.0 - af) * h * h * (0.5 - beta),
            (1.0 - af) * h * (1.0 - gamma),
        );
        for w in &mut self.work {
            let d = (1.0 - am) + (1.0 - af) * (h * gamma * w.damp + h * h * beta * w.stiff);
            w.dinv = Lanes::ONE / d;
            // y_α = Y + hv Ẏ + ha Ÿ and v_α = Ẏ + hb Ÿ, so
            // −C_d v_α − K_d y_α − α_m Ÿ = −ω² Y − (c + ω² hv) Ẏ − (α_m + c hb + ω² ha) Ÿ.
            w.e_v = w.damp + w.stiff * hv;
            w.e_a = am + w.damp * hb + w.stiff * ha;
        }
    }

    /// One generalized-α step from t to t + h in `phase` (after [`Stepper::set_step`] with h).
    /// The operators are evaluated at the scheme's intermediate time t + (1 − α_f) h. Returns
    /// the new state's projections onto `probe`, the shapes under the shoes at t + h, computed
    /// in the same pass as the update.
    ///
    /// Two passes over the modes: the first forms D⁻¹r and every sum the rank-two solve needs
    /// (the capacitance matrix Wᵀ D⁻¹ U does not depend on the state, so it is summed at once),
    /// the second updates the state. Each pass runs on groups of [`LANES`] modes as SIMD vectors
    /// with one accumulator per lane; the summation order is fixed, so results do not depend on
    /// the CPU.
    #[inline]
    pub fn step(
        &mut self,
        launch: &Launch,
        phase: Phase,
        t: f64,
        h: f64,
        probe: &ShoeShapes,
    ) -> Projections {
        // The tip-off phase has no front shoe, the paper convention no ζ̈ term: each gets a copy
        // of the kernel with those terms compiled out (they are exact zeros, so the results are
        // the same to the bit).
        let slope = launch.options.conventions == crate::model::Conventions::Consistent;
        match (phase, slope) {
            (Phase::TwoShoe, false) => self.kernel::<true, false>(launch, phase, t, h, probe),
            (Phase::TwoShoe, true) => self.kernel::<true, true>(launch, phase, t, h, probe),
            (Phase::TipOff, false) => self.kernel::<false, false>(launch, phase, t, h, probe),
            (Phase::TipOff, true) => self.kernel::<false, true>(launch, phase, t, h, probe),
        }
    }

    #[inline(always)]
    fn kernel<const FRONT: bool, const SLOPE: bool>(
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
        let splat = Lanes::splat;
        let (cor, cen, slo) = (splat(o.coriolis), splat(o.centripetal), splat(o.slope));
        let (l0, l1) = (splat(o.load[0]), splat(o.load[1]));
        let (hv, ha, hb) = (
            splat((1.0 - af) * h),
            splat((1.0 - af) * h * h * (0.5 - beta)),
            splat((1.0 - af) * h * (1.0 - gamma)),
        );
        let am_ = splat(am);
        // W_c = (1 − α_m) s_c + (1 − α_f)(hγ V_c + h²β G_c) = wa_i s_c + wb kc_c.
        let wb = splat(
            (1.0 - af)
                * if SLOPE {
                    hg * o.coriolis + hhb * o.slope
                } else {
                    hg * o.coriolis
                },
        );
        let wk = splat((1.0 - af) * hhb * o.centripetal);
        let one_am = splat(1.0 - am);
        // p = Uᵀ(α_m Ÿ) + Vᵀ v_α + Gᵀ y_α, q' = Wᵀ D⁻¹ r₀ and P = Wᵀ D⁻¹ U, where r₀ is the
        // right-hand side before its coupled part −U B p.
        let mut acc = [Lanes::ZERO; 8];
        for ((m, sh), w) in self
            .state
            .groups
            .iter()
            .zip(&o.shapes.groups)
            .zip(&mut self.work)
        {
            let ya = m.y + hv * m.v + ha * m.a;
            let va = m.v + hb * m.a;
            let slope_part = if SLOPE { cor * va + slo * ya } else { cor * va };
            let flat = am_ * m.a - cen * w.k2 * ya;
            acc[0] += sh.s[0] * flat + sh.kc[0] * slope_part;
            let load = if FRONT {
                l0 * sh.s[0] + l1 * sh.s[1]
            } else {
                l0 * sh.s[0]
            };
            let r0 = load - w.stiff * m.y - w.e_v * m.v - w.e_a * m.a;
            let dr = w.dinv * r0;
            w.dr = dr;
            let wa = one_am - wk * w.k2;
            let w0 = wa * sh.s[0] + wb * sh.kc[0];
            let ds0 = w.dinv * sh.s[0];
            acc[2] += w0 * dr;
            acc[4] += w0 * ds0;
            if FRONT {
                acc[1] += sh.s[1] * flat + sh.kc[1] * slope_part;
                let w1 = wa * sh.s[1] + wb * sh.kc[1];
                let ds1 = w.dinv * sh.s[1];
                acc[3] += w1 * dr;
                acc[5] += w0 * ds1;
                acc[6] += w1 * ds0;
                acc[7] += w1 * ds1;
            }
        }
        let [p0, p1, q0, q1, p00, p01, p10, p11] = acc.map(lane_sum);
        let pm = [[p00, p01], [p10, p11]];
        let bp = mat_vec(&o.b, [p0, p1]);
        // q = Wᵀ D⁻¹ (r₀ − U B p) = q' − P (B p).
        let q = [
            q0 - (p00 * bp[0] + p01 * bp[1]),
            q1 - (p10 * bp[0] + p11 * bp[1]),
        ];
        let bz = mat_vec(&o.b, solve_capacitance(pm, o.b, q));
        // Ÿ = D⁻¹ (r₀ − U (B p + B z)).
        let (c0, c1) = (splat(bp[0] + bz[0]), splat(bp[1] + bz[1]));
        let (h_, a_, b_, hg, hhb) = (
            splat(h),
            splat(h * h * (0.5 - beta)),
            splat(h * (1.0 - gamma)),
            splat(hg),
            splat(hhb),
        );
        let mut proj = ProjectionSums::default();
        let groups = self
            .state
            .groups
            .iter_mut()
            .zip(&o.shapes.groups)
            .zip(&self.work);
        for (((m, sh), w), pr) in groups.zip(&probe.groups) {
            let x = if FRONT {
                w.dr - w.dinv * (sh.s[0] * c0 + sh.s[1] * c1)
            } else {
                w.dr - w.dinv * (sh.s[0] * c0)
            };
            m.y = m.y + h_ * m.v + a_ * m.a + hhb * x;
            m.v = m.v + b_ * m.a + hg * x;
            m.a = x;
            project_group::<FRONT>(&mut proj, m, pr, w.k2);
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
