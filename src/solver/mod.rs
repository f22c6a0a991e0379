//! Time stepping: generalized-α (Chung & Hulbert 1993) on the structured moving-load system,
//! one step at a time from t = 0 to t_F, a restart, then t_F to t_R. It knows the operators'
//! shape (diagonal plus rank two) but none of the launch physics behind them.
//!
//! Why generalized-α: a stiff guideway (EI = 1.2e15) has ω₁·dt ≈ 40, so the scheme must be
//! unconditionally stable *and* damp the modes it cannot resolve; ρ∞ = 0.8 does both while
//! staying second-order accurate on the resolved ones (MODEL.md).

#[cfg(test)]
mod dense;

#[cfg(target_arch = "x86_64")]
use crate::model::Avx;
use crate::model::{
    Conventions, Guideway, LANES, Lanes, Launch, ModalState, Operators, Phase, RailSums,
    RailWeights, Sample, ShoeMotion, State, Tracker, Vector, Walk, finish_rail, lane_sum, near,
    project_group, turn,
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

/// Per-group constants and scratch of the step, kept beside each other so that every loop
/// walks three arrays (state, mode constants, these).
#[derive(Debug, Clone, Copy, Default)]
struct Work {
    /// Per phase: D⁻¹ (zero for padding modes, which keeps them at rest), and the damping and
    /// inertia coefficients of r folded with the predictors (r = Q − ω² Y − e_v Ẏ − e_a Ÿ).
    dinv: Lanes,
    e_v: Lanes,
    e_a: Lanes,
    /// ω_i².
    stiff: Lanes,
    /// 2ξω_i.
    damp: Lanes,
    /// Scratch of the current step: D⁻¹ r₀ and D⁻¹ s_c under each shoe.
    dr: Lanes,
    ds: [Lanes; 2],
}

/// What a step needs of the vehicle's motion, none of which depends on the guideway's state:
/// the vehicle's state at the intermediate and end times and (sin, cos) of πζ/L there. A run
/// computes it ahead of the steps in batches, which keeps its latency (kinematics, rotations)
/// off the chain from one step's state to the next.
#[derive(Debug, Clone, Copy)]
pub struct StepMotion {
    h: f64,
    mid: State,
    end: State,
    sc_mid: (f64, f64),
    sc_end: (f64, f64),
}

impl StepMotion {
    /// The motion of a step from t to `t_end` (= t + h), its angles computed afresh.
    pub fn new(launch: &Launch, t: f64, h: f64, t_end: f64) -> Self {
        let mut m = Self::states(launch, t, h, t_end);
        m.sc_mid = launch.modes.sin_cos(m.mid.z);
        m.sc_end = launch.modes.sin_cos(m.end.z);
        m
    }

    /// The states of a step, without its angles.
    #[inline(always)]
    fn states(launch: &Launch, t: f64, h: f64, t_end: f64) -> Self {
        let af = Alpha::new(RHO_INF).af;
        StepMotion {
            h,
            mid: launch.kinematics.at(t + (1.0 - af) * h),
            end: launch.kinematics.at(t_end),
            sc_mid: (0.0, 1.0),
            sc_end: (0.0, 1.0),
        }
    }
}

/// Fills `out` with the motion of the steps from `time(first)` to `time(last)`: their angles
/// turned from one exact sin/cos at the batch's start, [`LANES`] steps at a time on vectors.
#[inline(always)]
fn plan_batch<V: Vector>(
    launch: &Launch,
    (first, last): (usize, usize),
    h: f64,
    time: impl Fn(usize) -> f64,
    out: &mut Vec<StepMotion>,
) {
    let modes = &launch.modes;
    let x0 = launch.kinematics.at(time(first)).z;
    let (s0, c0) = modes.sin_cos(x0);
    out.clear();
    out.extend((first..last).map(|i| StepMotion::states(launch, time(i), h, time(i + 1))));
    for chunk in out.chunks_mut(LANES) {
        for end in [false, true] {
            let z = |l: usize| {
                chunk
                    .get(l)
                    .map_or(x0, |m| if end { m.end.z } else { m.mid.z })
            };
            let delta: [f64; LANES] = std::array::from_fn(|l| modes.angle(z(l) - x0));
            let sc: [(f64, f64); LANES] = if delta.iter().all(|d| near(*d)) {
                let (s, c) = turn(V::from_array(delta), (V::splat(s0), V::splat(c0)), V::splat);
                let (s, c) = (s.store(), c.store());
                std::array::from_fn(|l| (s.as_array()[l], c.as_array()[l]))
            } else {
                std::array::from_fn(|l| modes.sin_cos_near(z(l), x0, (s0, c0)))
            };
            for (m, sc) in chunk.iter_mut().zip(sc) {
                *(if end { &mut m.sc_end } else { &mut m.sc_mid }) = sc;
            }
        }
    }
}

/// Steps whose [`StepMotion`] is computed in one batch: few enough that the rotations from the
/// batch's anchor stay small (32 steps turn Table 1's shapes by at most 0.03 rad).
const BATCH: usize = 32;

/// Step-length coefficients of the generalized-α update, as lanes.
#[derive(Debug, Clone, Copy)]
struct Coefficients {
    /// y_α = Y + hv Ẏ + ha Ÿ, v_α = Ẏ + hb Ÿ.
    hv: Lanes,
    ha: Lanes,
    hb: Lanes,
    /// Newmark: Y += h Ẏ + hh Ÿ + hhb Ÿ', Ẏ += hg1 Ÿ + hg Ÿ'.
    h: Lanes,
    hh: Lanes,
    hhb: Lanes,
    hg1: Lanes,
    hg: Lanes,
    /// α_m and 1 − α_m.
    am: Lanes,
    one_am: Lanes,
}

impl Coefficients {
    fn new(
        Alpha {
            am,
            af,
            gamma,
            beta,
        }: Alpha,
        h: f64,
    ) -> Self {
        let l = Lanes::splat;
        Coefficients {
            hv: l((1.0 - af) * h),
            ha: l((1.0 - af) * h * h * (0.5 - beta)),
            hb: l((1.0 - af) * h * (1.0 - gamma)),
            h: l(h),
            hh: l(h * h * (0.5 - beta)),
            hhb: l(h * h * beta),
            hg1: l(h * (1.0 - gamma)),
            hg: l(h * gamma),
            am: l(am),
            one_am: l(1.0 - am),
        }
    }
}

/// The modal state and every buffer a run needs, allocated once.
#[derive(Debug, Clone)]
pub struct Stepper {
    alpha: Alpha,
    /// Y, Ẏ, Ÿ.
    pub state: ModalState,
    work: Vec<Work>,
    coef: Coefficients,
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
            .map(|om| Work {
                damp: Lanes::new(om.map(|w| 2.0 * xi * w)),
                stiff: Lanes::new(om.map(|w| w * w)),
                ..Work::default()
            })
            .collect();
        Stepper {
            alpha,
            state: ModalState::new(m.len()),
            work,
            coef: Coefficients::new(alpha, 0.0),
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
                .zip(&launch.modes.groups)
        };
        let mut p = [Lanes::ZERO; 2];
        for (((m, sh), _), g) in groups() {
            for (c, p) in p.iter_mut().enumerate() {
                *p += sh.kc[c] * (Lanes::splat(o.coriolis) * m.v + Lanes::splat(o.slope) * m.y)
                    - Lanes::splat(o.centripetal) * g.k2 * sh.s[c] * m.y;
            }
        }
        let bp = mat_vec(&o.b, p.map(lane_sum));
        // M = I + U B Uᵀ: the rank-two solve with D = I and W = U.
        let mut rhs = vec![Lanes::ZERO; self.work.len()];
        let (mut pm, mut qv) = ([[Lanes::ZERO; 2]; 2], [Lanes::ZERO; 2]);
        for ((((m, sh), w), _), r) in groups().zip(rhs.iter_mut()) {
            let l = Lanes::splat;
            *r = l(o.load[0]) * sh.s[0] + l(o.load[1]) * sh.s[1]
                - w.damp * m.v
                - w.stiff * m.y
                - (sh.s[0] * l(bp[0]) + sh.s[1] * l(bp[1]));
            for k in 0..2 {
                qv[k] += sh.s[k] * *r;
                pm[k][0] += sh.s[k] * sh.s[0];
                pm[k][1] += sh.s[k] * sh.s[1];
            }
        }
        let pm = pm.map(|row| row.map(lane_sum));
        let bz = mat_vec(&o.b, solve_capacitance(pm, o.b, qv.map(lane_sum)));
        for ((m, sh), r) in self.state.groups.iter_mut().zip(&o.shapes.groups).zip(&rhs) {
            m.a = *r - (sh.s[0] * Lanes::splat(bz[0]) + sh.s[1] * Lanes::splat(bz[1]));
        }
    }

    /// Prepares the per-phase coefficients for steps of length h: the diagonal of the effective
    /// matrix, and the predictors folded into the right-hand side.
    pub fn set_step(&mut self, launch: &Launch, h: f64) {
        let c = Coefficients::new(self.alpha, h);
        self.coef = c;
        let Alpha {
            am,
            af,
            gamma,
            beta,
        } = self.alpha;
        let last = self.work.len() - 1;
        for (i, w) in self.work.iter_mut().enumerate() {
            let (fd, fs) = (
                Lanes::splat((1.0 - af) * h * gamma),
                Lanes::splat((1.0 - af) * h * h * beta),
            );
            let d = Lanes::splat(1.0 - am) + fd * w.damp + fs * w.stiff;
            let mask = if i == last {
                launch.modes.tail_mask
            } else {
                Lanes::ONE
            };
            w.dinv = mask / d;
            // y_α = Y + hv Ẏ + ha Ÿ and v_α = Ẏ + hb Ÿ, so
            // −C_d v_α − K_d y_α − α_m Ÿ = −ω² Y − (c + ω² hv) Ẏ − (α_m + c hb + ω² ha) Ÿ.
            w.e_v = w.damp + w.stiff * c.hv;
            w.e_a = c.am + w.damp * c.hb + w.stiff * c.ha;
        }
    }

    /// One generalized-α step from t to t + h in `phase` (after [`Stepper::set_step`] with h),
    /// with the operators evaluated at the scheme's intermediate time t + (1 − α_f) h. Returns
    /// the rail's motion under the shoes at `t_end`, the caller's t + h (which lands the last
    /// step of a phase exactly on its end).
    pub fn step(
        &mut self,
        launch: &Launch,
        phase: Phase,
        t: f64,
        h: f64,
        t_end: f64,
    ) -> ShoeMotion {
        let motion = StepMotion::new(launch, t, h, t_end);
        self.step_with::<Lanes>(launch, phase, &motion)
    }

    /// [`Stepper::step`] with the motion computed ahead, on vectors `V`.
    #[inline(always)]
    fn step_with<V: Vector>(
        &mut self,
        launch: &Launch,
        phase: Phase,
        motion: &StepMotion,
    ) -> ShoeMotion {
        // The tip-off phase has no front shoe, the paper convention no ζ̈ terms: each gets a copy
        // of the kernel with those terms compiled out.
        let consistent = launch.options.conventions == Conventions::Consistent;
        match (phase, consistent) {
            (Phase::TwoShoe, false) => self.kernel::<V, true, false>(launch, motion),
            (Phase::TwoShoe, true) => self.kernel::<V, true, true>(launch, motion),
            (Phase::TipOff, false) => self.kernel::<V, false, false>(launch, motion),
            (Phase::TipOff, true) => self.kernel::<V, false, true>(launch, motion),
        }
    }

    /// Two passes over the modes, each computing the shapes it needs as it goes: the first
    /// forms D⁻¹r and the sums of the rank-two solve, the second updates the state and
    /// projects it onto the shapes at the end of the step. Every loop runs on groups of
    /// [`LANES`] modes with one accumulator per lane, in a fixed order.
    #[inline(always)]
    fn kernel<V: Vector, const FRONT: bool, const CONSISTENT: bool>(
        &mut self,
        launch: &Launch,
        motion: &StepMotion,
    ) -> ShoeMotion {
        let Alpha {
            af, gamma, beta, ..
        } = self.alpha;
        let (mid, h) = (motion.mid, motion.h);
        let (b, load) = launch.coupling(if FRONT { Phase::TwoShoe } else { Phase::TipOff });
        let c = &self.coef;
        let l = V::splat;
        let (hv, ha, hb, am, one_am) = (
            V::load(&c.hv),
            V::load(&c.ha),
            V::load(&c.hb),
            V::load(&c.am),
            V::load(&c.one_am),
        );
        // At the intermediate time: V_c = 2ζ̇ φ′_c, G_c = −ζ̇² k² φ_c (+ ζ̈ φ′_c), and
        // W_c = (1 − α_m) φ_c + (1 − α_f)(hγ V_c + h²β G_c) = wa φ_c + wb φ′_c.
        let slope = if CONSISTENT { mid.zdd } else { 0.0 };
        let (cor, cen, slo) = (l(2.0 * mid.zd), l(mid.zd * mid.zd), l(slope));
        let wb = l((1.0 - af) * (h * gamma * 2.0 * mid.zd + h * h * beta * slope));
        let wk = l((1.0 - af) * h * h * beta * mid.zd * mid.zd);
        let (l0, l1) = (l(load[0]), l(load[1]));
        // σ = p + q' with p = Uᵀ(α_m Ÿ) + Vᵀ v_α + Gᵀ y_α and q' = Wᵀ D⁻¹ r₀ (r₀: the right-hand
        // side before its coupled part), and P = Wᵀ D⁻¹ U.
        let (mut sig, mut pm) = ([V::zero(); 2], [V::zero(); 4]);
        let mut walk = Walk::<V>::new(motion.sc_mid);
        let groups = self.state.groups.iter().zip(&launch.modes.groups);
        for ((m, g), w) in groups.zip(&mut self.work) {
            let (y, v, a) = (V::load(&m.y), V::load(&m.v), V::load(&m.a));
            let (k, k2, dinv) = (V::load(&g.k), V::load(&g.k2), V::load(&w.dinv));
            let (s0, c0) = walk.advance();
            let ya = ha.mul_add(a, hv.mul_add(v, y));
            let va = hb.mul_add(a, v);
            let flat = (cen * k2).neg_mul_add(ya, am * a);
            let turn = if CONSISTENT {
                cor.mul_add(va, slo * ya)
            } else {
                cor * va
            };
            let (s1, c1) = if FRONT { g.ahead((s0, c0)) } else { (s0, c0) };
            let q = if FRONT {
                l0.mul_add(s0, l1 * s1)
            } else {
                l0 * s0
            };
            let (stiff, e_v, e_a) = (V::load(&w.stiff), V::load(&w.e_v), V::load(&w.e_a));
            let r0 = e_a.neg_mul_add(a, e_v.neg_mul_add(v, stiff.neg_mul_add(y, q)));
            let dr = dinv * r0;
            dr.put(&mut w.dr);
            let wa = wk.neg_mul_add(k2, one_am);
            let wbk = wb * k;
            // σ_c = Σ φ_c (flat + wa D⁻¹r₀) + cos_c (k turn + wb k D⁻¹r₀).
            let (fs, fc) = (wa.mul_add(dr, flat), k.mul_add(turn, wbk * dr));
            sig[0] = s0.mul_add(fs, c0.mul_add(fc, sig[0]));
            let w0 = wa.mul_add(s0, wbk * c0);
            let ds0 = dinv * s0;
            ds0.put(&mut w.ds[0]);
            pm[0] = w0.mul_add(ds0, pm[0]);
            if FRONT {
                sig[1] = s1.mul_add(fs, c1.mul_add(fc, sig[1]));
                let w1 = wa.mul_add(s1, wbk * c1);
                let ds1 = dinv * s1;
                ds1.put(&mut w.ds[1]);
                pm[1] = w0.mul_add(ds1, pm[1]);
                pm[2] = w1.mul_add(ds0, pm[2]);
                pm[3] = w1.mul_add(ds1, pm[3]);
            }
        }
        // Ÿ = D⁻¹ (r₀ − U c) with c = B (I + P B)⁻¹ σ: Sherman–Morrison–Woodbury, with the
        // predictor part folded into σ.
        let coupled = if FRONT {
            let [p00, p01, p10, p11] = V::sum4(pm);
            let [s0, s1, ..] = V::sum4([sig[0], sig[1], V::zero(), V::zero()]);
            mat_vec(&b, solve_capacitance([[p00, p01], [p10, p11]], b, [s0, s1]))
        } else {
            [b[0][0] * sig[0].sum() / (1.0 + pm[0].sum() * b[0][0]), 0.0]
        };
        let (k0, k1) = (l(coupled[0]), l(coupled[1]));
        let (hh, hhb, hg1, hg, hs) = (
            V::load(&c.hh),
            V::load(&c.hhb),
            V::load(&c.hg1),
            V::load(&c.hg),
            V::load(&c.h),
        );
        let weights = RailWeights::new(motion.end);
        let mut acc: RailSums<V> = [[V::zero(); 3]; 2];
        let mut walk = Walk::<V>::new(motion.sc_end);
        let groups = self.state.groups.iter_mut().zip(&launch.modes.groups);
        for ((m, g), w) in groups.zip(&self.work) {
            let (y, v, a) = (V::load(&m.y), V::load(&m.v), V::load(&m.a));
            let (dr, ds0) = (V::load(&w.dr), V::load(&w.ds[0]));
            let x = if FRONT {
                V::load(&w.ds[1]).neg_mul_add(k1, ds0.neg_mul_add(k0, dr))
            } else {
                ds0.neg_mul_add(k0, dr)
            };
            let y = hhb.mul_add(x, hh.mul_add(a, hs.mul_add(v, y)));
            let v = hg.mul_add(x, hg1.mul_add(a, v));
            y.put(&mut m.y);
            v.put(&mut m.v);
            x.put(&mut m.a);
            let rear = walk.advance();
            let front = if FRONT { g.ahead(rear) } else { rear };
            project_group::<V, FRONT, CONSISTENT>(&mut acc, [y, v, x], g, [rear, front], &weights);
        }
        finish_rail(&acc, &weights)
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
///
/// On x86-64 CPUs with AVX2 and FMA this runs a copy of the solver compiled for them (one
/// register per group of modes instead of two); it computes the same bits as the portable copy.
pub fn simulate<O: Observer>(launch: &Launch, obs: &mut O) -> Result<RunEnd, SolveError> {
    simulate_on(Isa::detect(), launch, obs)
}

/// Which compiled copy of the solver runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Isa {
    /// Baseline instructions of the target (SSE2 on x86-64).
    Portable,
    /// x86-64 with AVX2 and FMA (only ever chosen where the CPU has both).
    Avx2,
}

impl Isa {
    /// The fastest copy this CPU can run.
    pub fn detect() -> Isa {
        #[cfg(target_arch = "x86_64")]
        if avx2_fma() {
            return Isa::Avx2;
        }
        Isa::Portable
    }
}

/// [`simulate`] on a chosen copy of the solver; `Isa::Avx2` on a CPU without AVX2 falls back to
/// the portable copy.
pub fn simulate_on<O: Observer>(
    isa: Isa,
    launch: &Launch,
    obs: &mut O,
) -> Result<RunEnd, SolveError> {
    #[cfg(target_arch = "x86_64")]
    if isa == Isa::Avx2 && avx2_fma() {
        // SAFETY: the CPU has just been checked to support AVX2 and FMA.
        return unsafe { run_avx2(launch, obs) };
    }
    let _ = isa;
    run::<Lanes, O>(launch, obs)
}

#[cfg(target_arch = "x86_64")]
fn avx2_fma() -> bool {
    std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn run_avx2<O: Observer>(launch: &Launch, obs: &mut O) -> Result<RunEnd, SolveError> {
    run::<Avx, O>(launch, obs)
}

#[inline(always)]
fn run<V: Vector, O: Observer>(launch: &Launch, obs: &mut O) -> Result<RunEnd, SolveError> {
    let p = &launch.params;
    let elastic = launch.options.guideway == Guideway::Elastic;
    let mut tracker = Tracker::new(p, launch.options.conventions, launch.t_front_off);
    let mut st = Stepper::new(launch, Alpha::new(RHO_INF));
    let shoes = |st: &Stepper, t: f64| {
        if elastic {
            launch.rail_motion(&st.state, t)
        } else {
            launch.rigid_shoe_motion(t)
        }
    };
    if elastic {
        st.start(launch);
    }
    obs.observe(&tracker.sample(Phase::TwoShoe, 0.0, &shoes(&st, 0.0)));
    let mut steps = 0;
    let phases = [
        (Phase::TwoShoe, 0.0, launch.t_front_off),
        (Phase::TipOff, launch.t_front_off, launch.t_rear_off),
    ];
    let mut motions = Vec::with_capacity(BATCH);
    for (phase, t0, t1) in phases {
        let n = steps_for(t1 - t0, p.dt);
        let h = (t1 - t0) / n as f64;
        // The i-th step runs from time(i) to time(i + 1); the last lands exactly on t1.
        let time = |i: usize| if i == n { t1 } else { t0 + i as f64 * h };
        if phase == Phase::TipOff {
            if elastic {
                st.restart(launch, phase, t0);
            }
            obs.observe(&tracker.sample(phase, t0, &shoes(&st, t0)));
        }
        if elastic {
            st.set_step(launch, h);
        }
        for first in (0..n).step_by(BATCH) {
            let last = (first + BATCH).min(n);
            if elastic {
                plan_batch::<V>(launch, (first, last), h, time, &mut motions);
            }
            for i in first..last {
                let t_next = time(i + 1);
                let shoe_motion = if elastic {
                    st.step_with::<V>(launch, phase, &motions[i - first])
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
        }
        steps += n;
    }
    Ok(RunEnd {
        reason: Termination::RearShoeOff,
        steps,
    })
}
