//! One generalized-α step on the structured system: the per-phase coefficients, the two
//! passes over the modes, and the phase starts (static state, restart at t_F).

use super::{Alpha, StepMotion};
use crate::model::{
    Conventions, LANES, Lanes, Launch, ModalState, Operators, Phase, RailSums, RailWeights,
    ShoeMotion, Vector, Walk, finish_rail, project_group,
};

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
    /// Ÿ of the step before (Ÿ itself after a restart): what the rail's acceleration at a step's
    /// start is corrected with (see [`Coefficients::lag`]).
    prev: Lanes,
}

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
    /// α_f − α_m. The scheme's Ÿ_n is a second-order value of ÿ at t_n + (α_m − α_f) h, not at
    /// t_n; Ÿ_n + (α_f − α_m)(Ÿ_n − Ÿ_{n−1}) is one at t_n, which makes the shoe accelerations,
    /// and θ̈* and the forces that read them, second order (docs/model.md, "The time step").
    lag: Lanes,
    /// (1 − α_f) h: from a step's start to its intermediate time.
    lead: f64,
    /// 1 − α_f, 2hγ, h²β and (1 − α_f) h²β, for W's coefficients.
    one_af: f64,
    hg2: f64,
    hhb_s: f64,
    fhhb: f64,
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
            lag: l(af - am),
            lead: (1.0 - af) * h,
            one_af: 1.0 - af,
            hg2: h * gamma * 2.0,
            hhb_s: h * h * beta,
            fhhb: (1.0 - af) * h * h * beta,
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
    /// The phase being stepped (its shoe coupling B comes with each step's motion).
    phase: Phase,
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
            phase: Phase::TwoShoe,
            ops: Operators::new(m.len()),
        }
    }

    /// Sets Y to the static deflection of eq. (16), Ẏ = 0, and Ÿ from the equation of motion.
    pub fn start(&mut self, launch: &Launch) {
        // The static deflection under the vehicle's weight (and a crosswind's load at rest),
        // whatever the rest of the excitation.
        let weight = launch.static_loads();
        let at_rest = launch.kinematics.at(0.0);
        self.ops
            .fill(launch, &launch.derived, Phase::TwoShoe, at_rest, weight);
        for i in 0..launch.modes.len() {
            let w = launch.modes.omega[i];
            self.state.set(i, (self.ops.q(i) / (w * w), 0.0, 0.0));
        }
        // With the thrust along the body its normal part needs the pitch; P(0) is 0 on the
        // paper's ramp, and a motor's first thrust sees the static pitch.
        let pitch = if launch.body_thrust() {
            launch.pitch_of(&launch.rail_motion(&self.state, 0.0), 0.0)
        } else {
            0.0
        };
        self.restart(launch, Phase::TwoShoe, 0.0, pitch);
    }

    /// Solves M Ÿ = Q − C Ẏ − K Y for Ÿ at time t in `phase` (a phase's first acceleration),
    /// the vehicle pitched by `pitch` (which matters only with the thrust along the body).
    pub fn restart(&mut self, launch: &Launch, phase: Phase, t: f64, pitch: f64) {
        let (x, dv) = (launch.excitation(phase, t), launch.derived_at(t));
        let mut load = launch.loads(phase, &x, &dv);
        if launch.body_thrust() {
            let w = launch.pitch_loads(phase, &x, &dv);
            load = [load[0] + w[0] * pitch, load[1] + w[1] * pitch];
        }
        self.ops
            .fill(launch, &dv, phase, launch.kinematics.at(t), load);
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
        let bp = mat_vec(&o.b, p.map(Vector::sum));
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
        let pm = pm.map(|row| row.map(Vector::sum));
        let bz = mat_vec(&o.b, solve_capacitance(pm, o.b, qv.map(Vector::sum)));
        let state = self.state.groups.iter_mut().zip(&mut self.work);
        for (((m, w), sh), r) in state.zip(&o.shapes.groups).zip(&rhs) {
            m.a = *r - (sh.s[0] * Lanes::splat(bz[0]) + sh.s[1] * Lanes::splat(bz[1]));
            // The phase starts from the exact Ÿ: nothing to correct.
            w.prev = m.a;
        }
    }

    /// The rail's motion under the shoes at t from the state as it stands (after a phase's
    /// last step, or before the first), with the accelerations corrected as a step's are.
    pub fn motion_at(&self, launch: &Launch, t: f64) -> ShoeMotion {
        let mut at = self.state.clone();
        for (m, w) in at.groups.iter_mut().zip(&self.work) {
            m.a = self.coef.lag.mul_add(m.a - w.prev, m.a);
        }
        launch.rail_motion(&at, t)
    }

    /// Prepares the per-phase coefficients for steps of length h in `phase`: the diagonal of the
    /// effective matrix and the predictors folded into the right-hand side.
    pub fn set_step(&mut self, launch: &Launch, phase: Phase, h: f64) {
        let c = Coefficients::new(self.alpha, h);
        self.coef = c;
        self.phase = phase;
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

    /// One generalized-α step from t to t + h, in the phase and with the h given to
    /// [`Stepper::set_step`], with the operators evaluated at the scheme's intermediate time
    /// t + (1 − α_f) h. Returns the rail's motion under the shoes at t, from the state before
    /// the step (projected in the same pass as the step's first sums).
    pub fn step(&mut self, launch: &Launch, t: f64) -> ShoeMotion {
        let motion = StepMotion::new(launch, self.phase, t, self.lead());
        self.step_with::<Lanes>(launch, &motion)
    }

    /// (1 − α_f) h, from a step's start to its intermediate time.
    pub fn lead(&self) -> f64 {
        self.coef.lead
    }

    /// [`Stepper::step`] with the motion computed ahead, on vectors `V`.
    #[inline(always)]
    pub(super) fn step_with<V: Vector>(
        &mut self,
        launch: &Launch,
        motion: &StepMotion,
    ) -> ShoeMotion {
        // The tip-off phase has no front shoe, the paper convention no ζ̈ terms: each gets a copy
        // of the kernel with those terms compiled out.
        let consistent = launch.options.conventions == Conventions::Consistent;
        match (self.phase, consistent) {
            (Phase::TwoShoe, false) => self.kernel::<V, true, false>(launch, motion),
            (Phase::TwoShoe, true) => self.kernel::<V, true, true>(launch, motion),
            (Phase::TipOff, false) => self.kernel::<V, false, false>(launch, motion),
            (Phase::TipOff, true) => self.kernel::<V, false, true>(launch, motion),
        }
    }

    /// Two passes over the modes, each computing the shapes it needs as it goes: the first
    /// forms D⁻¹r and the sums of the rank-two solve at the intermediate time, the second
    /// projects the state onto the shapes at the step's start and updates it. Every loop runs
    /// on groups of [`LANES`] modes with one accumulator per lane, in a fixed order.
    #[inline(always)]
    fn kernel<V: Vector, const FRONT: bool, const CONSISTENT: bool>(
        &mut self,
        launch: &Launch,
        motion: &StepMotion,
    ) -> ShoeMotion {
        let mid = motion.mid;
        let (b, load) = (motion.b, motion.load);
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
        let wb = l(c.one_af * (c.hg2 * mid.zd + c.hhb_s * slope));
        let wk = l(c.fhhb * mid.zd * mid.zd);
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
        let lag = V::load(&c.lag);
        let (hh, hhb, hg1, hg, hs) = (
            V::load(&c.hh),
            V::load(&c.hhb),
            V::load(&c.hg1),
            V::load(&c.hg),
            V::load(&c.h),
        );
        // The rail's motion at the step's start, projected from the state before its update: it
        // does not wait for the solve, so its chain runs beside the update's.
        let weights = RailWeights::new(motion.start);
        let mut rail = RailSums::<V>::zero();
        let mut walk = Walk::<V>::new(motion.sc_start);
        let groups = self.state.groups.iter_mut().zip(&launch.modes.groups);
        for ((m, g), w) in groups.zip(&mut self.work) {
            let (y, v, a) = (V::load(&m.y), V::load(&m.v), V::load(&m.a));
            let rear = walk.advance();
            let front = if FRONT { g.ahead(rear) } else { rear };
            let at = lag.mul_add(a - V::load(&w.prev), a);
            a.put(&mut w.prev);
            project_group::<V, FRONT, CONSISTENT>(
                &mut rail,
                [y, v, at],
                g,
                [rear, front],
                &weights,
            );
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
        }
        finish_rail::<V, FRONT, CONSISTENT>(&rail, &weights, &launch.modes.residual)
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
