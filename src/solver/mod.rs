//! Time stepping: generalized-α (Chung & Hulbert 1993) on the structured moving-load system,
//! one step at a time from t = 0 to t_F, a restart, then t_F to t_R. It knows the operators'
//! shape (diagonal plus rank two) but none of the launch physics behind them.
//!
//! Why generalized-α: a stiff guideway (EI = 1.2e15) has ω₁·dt ≈ 40, so the scheme must be
//! unconditionally stable *and* damp the modes it cannot resolve; ρ∞ = 0.8 does both while
//! staying second-order accurate on the resolved ones (docs/model.md).

mod batch;
#[cfg(test)]
mod dense;
mod stepper;

pub use batch::StepMotion;
pub use stepper::Stepper;

#[cfg(target_arch = "x86_64")]
use crate::model::{Avx, avx2_fma};
use crate::model::{
    Excitation, Guideway, Lanes, Launch, Phase, Sample, ShoeMotion, Tracker, Vector,
};
use batch::{BATCH, Batch};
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
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunEnd {
    /// Why it ended.
    pub reason: Termination,
    /// Time steps taken.
    pub steps: usize,
    /// The longest step taken, s (each phase is cut into equal steps of at most dt).
    pub max_step: f64,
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
#[target_feature(enable = "avx2,fma")]
fn run_avx2<O: Observer>(launch: &Launch, obs: &mut O) -> Result<RunEnd, SolveError> {
    run::<Avx, O>(launch, obs)
}

/// Turns the rail's motion at t into the vehicle's response and hands it to `obs`; a response
/// that is not finite ends the run, naming the first mode that went wrong.
#[inline(always)]
fn emit<O: Observer>(
    (tracker, obs): (&mut Tracker, &mut O),
    st: &Stepper,
    phase: Phase,
    t: f64,
    motion: &ShoeMotion,
    excitation: &Excitation,
) -> Result<(), SolveError> {
    let sample = tracker.sample(phase, t, motion, excitation);
    // Any non-finite coordinate reaches these sums; find which only when one does.
    if !(sample.cg.is_finite() && sample.pitch_rate.is_finite() && sample.rear_force.is_finite()) {
        let mode = st.non_finite_mode().unwrap_or(0);
        return Err(SolveError::NonFinite { t, mode });
    }
    obs.observe(&sample);
    Ok(())
}

#[inline(always)]
fn run<V: Vector, O: Observer>(launch: &Launch, obs: &mut O) -> Result<RunEnd, SolveError> {
    let p = &launch.params;
    let elastic = launch.options.guideway == Guideway::Elastic;
    let steady = launch.steady();
    let mut tracker = Tracker::new(p, launch.options.conventions, launch.t_front_off);
    let mut st = Stepper::new(launch, Alpha::new(RHO_INF));
    let shoes = |st: &Stepper, t: f64| {
        if elastic {
            launch.rail_motion(&st.state, t)
        } else {
            launch.rigid_shoe_motion(t)
        }
    };
    let body = launch.body_thrust();
    if elastic {
        st.start(launch);
    }
    if body {
        // The pitch the first step's loads see: the static one at t = 0.
        tracker.seed(0.0, launch.pitch_of(&shoes(&st, 0.0), 0.0));
    }
    let (mut steps, mut max_step) = (0, 0.0f64);
    let phases = [
        (Phase::TwoShoe, 0.0, launch.t_front_off),
        (Phase::TipOff, launch.t_front_off, launch.t_rear_off),
    ];
    let mut batch = Batch::default();
    for (phase, t0, t1) in phases {
        let n = steps_for(t1 - t0, p.dt);
        let h = (t1 - t0) / n as f64;
        // Step i runs from time(i) to time(i + 1); the last lands exactly on t1.
        let time = |i: usize| if i == n { t1 } else { t0 + i as f64 * h };
        if elastic {
            if phase == Phase::TipOff {
                st.restart(launch, phase, t0, tracker.predict(t0));
            }
            st.set_step(launch, phase, h);
        }
        // A step returns the rail's motion at its start (see Stepper::step): the sample at
        // time(i) comes from step i, and the phase's last is taken after its last step.
        for first in (0..n).step_by(BATCH) {
            let last = (first + BATCH).min(n);
            if elastic {
                batch.plan::<V>(launch, phase, (first, last), st.lead(), time);
            }
            for i in first..last {
                if elastic {
                    let mut step = batch.motion(i);
                    if body {
                        // The thrust's normal part at the pitch extrapolated to the step's
                        // intermediate time (the vehicle's pitch is not a beam coordinate).
                        let pitch = tracker.predict(time(i) + st.lead());
                        let w = batch.pitch_load(i);
                        step.load = [step.load[0] + w[0] * pitch, step.load[1] + w[1] * pitch];
                    }
                    let motion = st.step_with::<V>(launch, &step);
                    let live;
                    let x = if steady {
                        &Excitation::NONE
                    } else {
                        live = batch.excitation(i);
                        &live
                    };
                    emit((&mut tracker, obs), &st, phase, time(i), &motion, x)?;
                } else {
                    let t = time(i);
                    let live;
                    let x = if steady {
                        &Excitation::NONE
                    } else {
                        live = launch.excitation(phase, t);
                        &live
                    };
                    emit(
                        (&mut tracker, obs),
                        &st,
                        phase,
                        t,
                        &launch.rigid_shoe_motion(t),
                        x,
                    )?;
                }
            }
        }
        let x = launch.excitation(phase, t1);
        emit((&mut tracker, obs), &st, phase, t1, &shoes(&st, t1), &x)?;
        steps += n;
        max_step = max_step.max(h);
    }
    Ok(RunEnd {
        reason: Termination::RearShoeOff,
        steps,
        max_step,
    })
}
