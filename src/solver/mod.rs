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
mod plan;
mod stepper;

pub use batch::StepMotion;
pub use stepper::Stepper;

#[cfg(target_arch = "x86_64")]
use crate::model::{Avx, avx2_fma};
use crate::model::{
    Conventions, Excitation, Guideway, Lanes, Launch, Phase, Sample, ShoeMotion, Tracker, Vector,
};
use batch::{BATCH, Batch};
use plan::{Rough, Segment, StepPlan};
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
    /// Called at t = 0, after every step, and once more at t_F for the start of tip-off, with
    /// plane n's (pitch) response, when plane t does not run.
    fn observe(&mut self, sample: &Sample);
    /// The same instants when plane t runs: plane n's response and plane t's beside it (plane
    /// t's pitch fields are its yaw ψ̄, ψ̄̇, ψ̈*, its forces the lateral shoe forces).
    fn observe_planes(&mut self, pitch: &Sample, yaw: &Sample);
}

impl<A: Observer, B: Observer> Observer for (A, B) {
    fn observe(&mut self, s: &Sample) {
        self.0.observe(s);
        self.1.observe(s);
    }

    fn observe_planes(&mut self, pitch: &Sample, yaw: &Sample) {
        self.0.observe_planes(pitch, yaw);
        self.1.observe_planes(pitch, yaw);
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
    // The planar run and the two-plane one are separate functions, each with its whole step
    // inlined: one function holding both would share (and spill) one register allocation.
    let lateral = launch.lateral.as_deref();
    #[cfg(target_arch = "x86_64")]
    if isa == Isa::Avx2 && avx2_fma() {
        // SAFETY: the CPU has just been checked to support AVX2 and FMA.
        return unsafe {
            match lateral {
                None => run_avx2::<O, false>(launch, None, obs),
                Some(_) => run_avx2::<O, true>(launch, lateral, obs),
            }
        };
    }
    let _ = isa;
    match lateral {
        None => run::<O, false>(launch, None, obs),
        Some(_) => run::<O, true>(launch, lateral, obs),
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn run_avx2<O: Observer, const LATERAL: bool>(
    launch: &Launch,
    lateral: Option<&Launch>,
    obs: &mut O,
) -> Result<RunEnd, SolveError> {
    run_planes::<Avx, O, LATERAL>(launch, lateral, obs)
}

#[inline(never)]
fn run<O: Observer, const LATERAL: bool>(
    launch: &Launch,
    lateral: Option<&Launch>,
    obs: &mut O,
) -> Result<RunEnd, SolveError> {
    run_planes::<Lanes, O, LATERAL>(launch, lateral, obs)
}

/// One plane of a run: its launch, vehicle tracker, modal state and planned motion.
struct PlaneRun<'a> {
    launch: &'a Launch,
    tracker: Tracker,
    st: Stepper,
    batch: Batch,
    elastic: bool,
    quiet: bool,
    body: bool,
    /// The vehicle burns its propellant: its constants change every sample.
    burning: bool,
}

impl<'a> PlaneRun<'a> {
    fn new(launch: &'a Launch) -> Self {
        let p = &launch.params;
        let conventions = launch.options.conventions;
        let mut run = PlaneRun {
            launch,
            tracker: Tracker::in_plane(p, launch.derived, conventions, launch.t_front_off),
            st: Stepper::new(launch, Alpha::new(RHO_INF)),
            batch: Batch::default(),
            elastic: launch.options.guideway == Guideway::Elastic,
            quiet: launch.quiet(),
            body: launch.body_thrust(),
            burning: launch.burn.is_some(),
        };
        if run.elastic {
            run.st.start(launch);
        }
        if run.body {
            // The pitch the first step's loads see: the static one at t = 0.
            let pitch = launch.pitch_of(&run.shoes(0.0), 0.0);
            run.tracker.seed(0.0, pitch);
        }
        run
    }

    /// The rail's motion under the shoes at t from the current state.
    fn shoes(&self, t: f64) -> ShoeMotion {
        if self.elastic {
            self.st.motion_at(self.launch, t)
        } else {
            self.launch.rigid_shoe_motion(t)
        }
    }

    /// Starts `phase` at t0 (the tip-off phase re-solves the accelerations there).
    fn begin(&mut self, phase: Phase, t0: f64) {
        if self.elastic && phase == Phase::TipOff {
            self.st
                .restart(self.launch, phase, t0, self.tracker.predict(t0));
        }
    }

    /// Prepares steps of length h in `phase`.
    fn set_step(&mut self, phase: Phase, h: f64) {
        if self.elastic {
            self.st.set_step(self.launch, phase, h);
        }
    }

    /// Plans the steps `first..last` of `phase` (see [`Batch::plan`]).
    #[inline(always)]
    fn plan<V: Vector>(
        &mut self,
        phase: Phase,
        range: (usize, usize),
        time: impl Fn(usize) -> f64,
    ) {
        if self.elastic {
            let lead = self.st.lead();
            self.batch.plan::<V>(self.launch, phase, range, lead, time);
        }
    }

    /// Step i of `phase` from time(i): the vehicle's response at its start.
    #[inline(always)]
    fn step<V: Vector>(
        &mut self,
        phase: Phase,
        i: usize,
        time: impl Fn(usize) -> f64,
    ) -> Result<Sample, SolveError> {
        let launch = self.launch;
        if self.elastic {
            let mut step = self.batch.motion(i);
            if self.body {
                // The thrust's normal part at the pitch extrapolated to the step's
                // intermediate time (the vehicle's pitch is not a beam coordinate).
                let pitch = self.tracker.predict(time(i) + self.st.lead());
                let w = self.batch.pitch_load(i);
                step.load = [step.load[0] + w[0] * pitch, step.load[1] + w[1] * pitch];
            }
            let motion = self.st.step_with::<V>(launch, &step);
            if self.burning {
                self.tracker.set_vehicle(self.batch.vehicle(i));
            }
            let live;
            let x = if self.quiet {
                &Excitation::NONE
            } else {
                live = self.batch.excitation(i);
                &live
            };
            self.sample(phase, time(i), &motion, x)
        } else {
            let t = time(i);
            if self.burning {
                self.tracker.set_vehicle(launch.vehicle_at(t));
            }
            let live;
            let x = if self.quiet {
                &Excitation::NONE
            } else {
                live = launch.excitation(phase, t);
                &live
            };
            self.sample(phase, t, &launch.rigid_shoe_motion(t), x)
        }
    }

    /// [`PlaneRun::step`] with the response handed to `obs` where it is made (a sample
    /// returned by value and read back costs a short step a few percent).
    #[inline(always)]
    fn step_into<V: Vector, O: Observer>(
        &mut self,
        phase: Phase,
        i: usize,
        time: impl Fn(usize) -> f64,
        obs: &mut O,
    ) -> Result<(), SolveError> {
        let sample = self.step::<V>(phase, i, time)?;
        obs.observe(&sample);
        Ok(())
    }

    /// The vehicle's response at the end t1 of `phase`, after its last step.
    fn end(&mut self, phase: Phase, t1: f64) -> Result<Sample, SolveError> {
        if self.burning {
            self.tracker.set_vehicle(self.launch.vehicle_at(t1));
        }
        let x = self.launch.excitation(phase, t1);
        let motion = self.shoes(t1);
        self.sample(phase, t1, &motion, &x)
    }

    /// Turns the rail's motion at t into the vehicle's response; a response that is not finite
    /// ends the run, naming the first mode that went wrong.
    #[inline(always)]
    fn sample(
        &mut self,
        phase: Phase,
        t: f64,
        motion: &ShoeMotion,
        excitation: &Excitation,
    ) -> Result<Sample, SolveError> {
        let sample = self.tracker.sample(phase, t, motion, excitation);
        // Any non-finite coordinate reaches these sums; find which only when one does.
        if !(sample.cg.is_finite()
            && sample.pitch_rate.is_finite()
            && sample.rear_force.is_finite())
        {
            let mode = self.st.non_finite_mode().unwrap_or(0);
            return Err(SolveError::NonFinite { t, mode });
        }
        Ok(sample)
    }
}

/// Steps plane n and, with `LATERAL`, plane t beside it, through the same steps: the planes
/// share the motion and every step time, so each instant's two samples go to the observer
/// together. Without plane t this is the planar model's run, unchanged.
#[inline(always)]
fn run_planes<V: Vector, O: Observer, const LATERAL: bool>(
    launch: &Launch,
    lateral: Option<&Launch>,
    obs: &mut O,
) -> Result<RunEnd, SolveError> {
    let p = &launch.params;
    let mut pitch = PlaneRun::new(launch);
    let mut yaw = lateral.filter(|_| LATERAL).map(PlaneRun::new);
    let (mut steps, mut max_step) = (0, 0.0f64);
    // The planes that run: plane n's launch, and plane t's beside it.
    let launches = [Some(launch), lateral.filter(|_| LATERAL)];
    // The shortest wavelength either plane's shoes meet, when either surface is rough.
    let wavelength = launches
        .into_iter()
        .flatten()
        .filter_map(|l| l.surface.shortest_wavelength())
        .reduce(f64::min);
    let rough = wavelength.map(|wavelength| Rough {
        wavelength,
        speed: |t: f64| launch.kinematics.at(t).zd,
    });
    let phases = [
        (Phase::TwoShoe, 0.0, launch.t_front_off),
        (Phase::TipOff, launch.t_front_off, launch.t_rear_off),
    ];
    for (phase, t0, t1) in phases {
        pitch.begin(phase, t0);
        if let Some(y) = yaw.as_mut().filter(|_| LATERAL) {
            y.begin(phase, t0);
        }
        // The paper's tip-off rate reads the rail's ringing at t_R: its steps keep the phase
        // of every mode of either plane that still rings then (plan::ringing_step).
        let cap = if phase == Phase::TipOff && launch.options.conventions == Conventions::Paper {
            launches
                .into_iter()
                .flatten()
                .filter(|l| l.options.guideway == Guideway::Elastic)
                .filter_map(|l| plan::ringing_step(&l.modes.omega, l.params.xi, t1 - t0))
                .reduce(f64::min)
        } else {
            None
        };
        for Segment { t0, t1, n, h } in
            StepPlan::new(phase, (t0, t1), p.dt, cap, rough.as_ref()).segments()
        {
            // Step i runs from time(i) to time(i + 1); the last lands exactly on t1.
            let time = |i: usize| if i == n { t1 } else { t0 + i as f64 * h };
            pitch.set_step(phase, h);
            if let Some(y) = yaw.as_mut().filter(|_| LATERAL) {
                y.set_step(phase, h);
            }
            // A step returns the rail's motion at its start (see Stepper::step): the sample at
            // time(i) comes from step i, and the phase's last is taken after its last step.
            for first in (0..n).step_by(BATCH) {
                let last = (first + BATCH).min(n);
                pitch.plan::<V>(phase, (first, last), time);
                if let Some(y) = yaw.as_mut().filter(|_| LATERAL) {
                    y.plan::<V>(phase, (first, last), time);
                }
                // No closures here: a closure's body does not inherit the AVX2 copy's target
                // features, and its vector operations would run out of line.
                for i in first..last {
                    match yaw.as_mut() {
                        Some(y) if LATERAL => {
                            let s = pitch.step::<V>(phase, i, time)?;
                            obs.observe_planes(&s, &y.step::<V>(phase, i, time)?);
                        }
                        _ => pitch.step_into::<V, O>(phase, i, time, obs)?,
                    }
                }
            }
            steps += n;
            max_step = max_step.max(h);
        }
        let s = pitch.end(phase, t1)?;
        match yaw.as_mut() {
            Some(y) if LATERAL => obs.observe_planes(&s, &y.end(phase, t1)?),
            _ => obs.observe(&s),
        }
    }
    Ok(RunEnd {
        reason: Termination::RearShoeOff,
        steps,
        max_step,
    })
}
