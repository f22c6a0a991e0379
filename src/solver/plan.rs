//! Where the steps fall in a run. The two phases ask different things of the step. The two-shoe
//! phase is long and smooth except at its end, where the front shoe rides over the support and
//! the rail's slope and the modes' velocities change fastest (the sharpest pitch peaks of a
//! long rail with close shoes sit there): it is stepped at dt up to its last stretch, and that
//! stretch finer. The tip-off phase is short and all transient: the front shoe's load has just
//! let go of the rail, which rings under the rear shoe while the pitch rate builds, so it is
//! stepped finer throughout. Every step and stretch is a fixed multiple of dt, so the whole
//! plan shrinks with dt and the scheme's order carries over to it. A rough surface asks for
//! steps by how fast the shoes run over its irregularities, not by the phase: its two-shoe
//! steps follow the shoes' speed while that allows steps longer than [`ROUGH`].

use crate::model::Phase;

/// How one phase is stepped, in multiples of dt.
#[derive(Debug, Clone, Copy)]
struct Stepping {
    /// The phase's step, as a fraction of dt.
    step: f64,
    /// The last stretch stepped finer, in the phase's steps.
    tail: f64,
    /// How many times finer the last stretch's steps are.
    refine: f64,
}

/// The plan of each phase (chosen over the design box, docs/model.md "The time step"). On a
/// rough surface both phases end as they did before the phases were stepped apart: the last 16
/// steps of [`ROUGH`] cut in four.
const fn stepping(phase: Phase, rough: bool) -> Stepping {
    match phase {
        _ if rough => Stepping {
            step: 1.0,
            tail: 16.0,
            refine: 4.0,
        },
        Phase::TwoShoe => Stepping {
            step: 1.0,
            tail: 32.0,
            refine: 8.0,
        },
        Phase::TipOff => Stepping {
            step: 1.0 / 6.0,
            tail: 4.0,
            refine: 4.0,
        },
    }
}

/// The longest step on a rough running surface, s, but where the shoes are slow: the contact
/// forces there follow the irregularities' short wavelengths (a random rail's least front force
/// was 9e-2 off its converged value at two-shoe steps of 8e-4 s throughout, 1.1e-2 at 2e-4).
pub const ROUGH: f64 = 2e-4;

/// One stretch of equal steps: from t0 to t1 in n steps of h.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    /// Start, s.
    pub t0: f64,
    /// End, s (the last step lands on it exactly).
    pub t1: f64,
    /// Number of steps.
    pub n: usize,
    /// Their length, s.
    pub h: f64,
}

impl Segment {
    fn new(t0: f64, t1: f64, dt: f64) -> Self {
        let n = super::steps_for(t1 - t0, dt);
        Segment {
            t0,
            t1,
            n,
            h: (t1 - t0) / n as f64,
        }
    }
}

/// The steps of one phase from t0 to t1 with the step dt.
#[derive(Debug, Clone, PartialEq)]
pub struct StepPlan {
    segments: Vec<Segment>,
}

/// A rough surface's irregularities, as the two-shoe phase's steps see them: the shortest
/// `wavelength` and the shoes' `speed(t)` over it.
pub struct Rough<F> {
    /// The surface's shortest wavelength, m.
    pub wavelength: f64,
    /// The shoes' speed along the rail at t, m/s.
    pub speed: F,
}

/// Steps per shortest wavelength, at the least, where a rough surface's two-shoe steps grow past
/// [`ROUGH`]. On a random rail (λ_min = 0.5 m) 128 keeps the least forces and the pitch rate as
/// close to converged as steps of [`ROUGH`] throughout (the mean front error 1.07 times theirs;
/// 1.23 times at 96, 1.8 at 64), and a sine's rates too (tests/accuracy.rs).
const PER_WAVE: f64 = 128.0;

/// Steps per stretch of equal steps where the speed sets the step.
const STRETCH: f64 = 64.0;

/// How much of a mode's ringing phase a tip-off phase may get wrong by t_R, weighed by what is
/// left of the ringing then: e^(−ξωT) (ω h)² ω T, the ringing's weight at t_R times (twelve
/// times) the phase a second-order step loses over the phase's ω T radians. The paper's eq. (37)
/// reads the instantaneous θ̈* at t_R, which carries the ringing the front shoe's release set off
/// in the rail, so its rate reads that ringing's phase. The budget is what ω h = 0.04 spends at
/// the design box's worst corner (mode 10 at 11 000 rad/s over 0.09 s, ξ = 0.005: 990 radians,
/// e^−4.95 left at t_R): with mode 10 alone setting the step that put the rate 5.1e-4 off its
/// dt → 0 value, with the budget spent on every mode it is 3.2e-4 off.
const PHASE_BUDGET: f64 = 0.0112;

/// The shortest step a cap may ask for, as a fraction of dt: a rail with next to no damping
/// rings on at every mode, and the budget would ask for steps without end (ξ = 0 at N = 100
/// took 2e8 steps). At dt = 1e-4 this is below what the design box asks for (2.9e-6 s at its
/// worst corner); a lighter-damped rail wants a shorter dt, and the plan shrinks with it.
const CAPPED_FINEST: f64 = 1.0 / 48.0;

/// The longest tip-off step that keeps every mode within [`PHASE_BUDGET`], for a phase of
/// `duration` s, damping ratio `xi` and the modes' circular frequencies `omega` (rad/s; zeros,
/// a vector's padding, are no modes): a mode that rings on to t_R needs ω h of a few
/// hundredths, one that has rung out by then needs nothing. None where no mode asks for any.
pub fn ringing_step(omega: &[f64], xi: f64, duration: f64) -> Option<f64> {
    omega
        .iter()
        .copied()
        .filter(|&w| w > 0.0)
        .map(|w| (PHASE_BUDGET * (xi * w * duration).exp() / (w * w * w * duration)).sqrt())
        .reduce(f64::min)
        .filter(|h| h.is_finite())
}

impl StepPlan {
    /// The plan of `phase` from t0 to t1 with the step dt: steps of at most its fraction of
    /// dt (and of at most `cap`, where one is given, but no shorter than [`CAPPED_FINEST`] of
    /// dt), then finer ones over its last stretch (a
    /// phase no longer than that is all fine). On a `rough` surface the steps are at most
    /// [`ROUGH`], except in the two-shoe phase while the shoes are slow: there a step may grow
    /// up to dt as long as the shoes take at least [`PER_WAVE`] steps over the shortest
    /// wavelength, until the stretch that the smooth plan steps finer.
    pub fn new<F: Fn(f64) -> f64>(
        phase: Phase,
        (t0, t1): (f64, f64),
        dt: f64,
        cap: Option<f64>,
        rough: Option<&Rough<F>>,
    ) -> Self {
        let Stepping { step, tail, refine } = stepping(phase, rough.is_some());
        let longest = cap.map_or(dt * step, |c| c.max(dt * CAPPED_FINEST).min(dt * step));
        let dt = if rough.is_some() {
            longest.min(ROUGH)
        } else {
            longest
        };
        let split = t1 - tail * dt;
        let fine = dt / refine;
        if split <= t0 {
            return StepPlan {
                segments: vec![Segment::new(t0, t1, fine)],
            };
        }
        let mut segments = Vec::new();
        let mut t = t0;
        if let Some(r) = rough.filter(|_| phase == Phase::TwoShoe && longest > ROUGH) {
            // The smooth plan's fine stretch and what follows are stepped as before.
            let until = (t1 - stepping(phase, false).tail * longest).min(split);
            let step_at = |v: f64| (r.wavelength / (PER_WAVE * v.abs())).clamp(ROUGH, longest);
            // Stretches of equal steps, each as long as the faster of its ends allows (the
            // speed changes little over a stretch).
            while t < until {
                let v = (r.speed)(t).abs();
                let guess = (t + STRETCH * step_at(v)).min(until);
                let h = step_at(v.max((r.speed)(guess).abs()));
                let end = (t + STRETCH * h).min(until);
                // A stretch that would leave less than a step before `until` takes it in.
                let end = if until - end < h { until } else { end };
                segments.push(Segment::new(t, end, h));
                t = end;
            }
        }
        if t < split {
            segments.push(Segment::new(t, split, dt));
        }
        segments.push(Segment::new(split, t1, fine));
        StepPlan { segments }
    }

    /// Its segments in time order.
    pub fn segments(&self) -> impl Iterator<Item = Segment> + use<'_> {
        self.segments.iter().copied()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A shoe speed that grows from rest at 100 m/s², as a thrust would push it.
    fn accelerating() -> Rough<impl Fn(f64) -> f64> {
        Rough {
            wavelength: 0.5,
            speed: |t: f64| 100.0 * t,
        }
    }

    fn steps(plan: &StepPlan) -> Vec<(f64, f64)> {
        plan.segments()
            .flat_map(|s| (0..s.n).map(move |i| (s.t0 + i as f64 * s.h, s.h)))
            .collect()
    }

    /// Segments follow each other without gap and end on the phase's end.
    fn contiguous(plan: &StepPlan, t0: f64, t1: f64) {
        let mut t = t0;
        for s in plan.segments() {
            assert_eq!(s.t0, t);
            assert!(s.n > 0 && s.h > 0.0);
            assert!((s.t0 + s.n as f64 * s.h - s.t1).abs() < 1e-12);
            t = s.t1;
        }
        assert_eq!(t, t1);
    }

    #[test]
    fn a_rough_two_shoe_phase_steps_by_the_shoes_speed() {
        let (t0, t1, dt) = (0.0, 0.5, 8e-4);
        let plan = StepPlan::new(Phase::TwoShoe, (t0, t1), dt, None, Some(&accelerating()));
        contiguous(&plan, t0, t1);
        let until = t1 - 32.0 * dt;
        let mut last = f64::INFINITY;
        for (t, h) in steps(&plan) {
            assert!(h <= dt * (1.0 + 1e-12), "{h} at {t}");
            if t < until {
                // At least PER_WAVE steps per wavelength at the faster end of its stretch,
                // never below ROUGH (but for the last stretch, which takes in what is left
                // before `until` when that is under a step), and no longer as the shoes speed up.
                let v = 100.0 * (t + h);
                let shortest = ROUGH * STRETCH / (STRETCH + 1.0);
                assert!(h >= shortest * (1.0 - 1e-9), "{h} at {t}");
                assert!(
                    h <= (0.5 / (PER_WAVE * v)).max(ROUGH) * (1.0 + 1e-9),
                    "{h} at {t}"
                );
                assert!(h <= last * (1.0 + 1e-9), "{h} after {last} at {t}");
                last = h;
            } else {
                assert!(h <= ROUGH * (1.0 + 1e-9), "{h} at {t}");
            }
        }
        // Slow at first: the first steps are long. Up to 19.5 m/s (0.195 s), where the rule
        // asks for ROUGH, the rule's 128 v/λ steps a second come to 487, ROUGH's to 975; the
        // plan takes a fifth more than the rule (each stretch is set by its faster end).
        assert!(steps(&plan)[0].1 > 3.0 * ROUGH);
        let slow = steps(&plan).iter().filter(|s| s.0 < 0.195).count();
        assert!((487..600).contains(&slow), "{slow}");
    }

    #[test]
    fn at_steps_of_rough_or_less_a_rough_plan_is_the_one_it_had() {
        for dt in [ROUGH, 1e-4] {
            for phase in [Phase::TwoShoe, Phase::TipOff] {
                let (t0, t1) = (0.1, 0.43);
                let plan = StepPlan::new(phase, (t0, t1), dt, None, Some(&accelerating()));
                contiguous(&plan, t0, t1);
                let split = t1 - 16.0 * dt;
                let expected = vec![
                    Segment::new(t0, split, dt),
                    Segment::new(split, t1, dt / 4.0),
                ];
                assert_eq!(
                    plan.segments().collect::<Vec<_>>(),
                    expected,
                    "{dt} {phase:?}"
                );
            }
        }
    }

    #[test]
    fn the_ringing_step_spends_the_phase_budget_on_the_mode_that_asks_most() {
        let step =
            |w: f64, xi: f64, t: f64| (PHASE_BUDGET * (xi * w * t).exp() / (w * w * w * t)).sqrt();
        // The box's corner: mode 10 at 11 000 rad/s over 0.09 s at ξ = 0.005 is held at
        // ω h = 0.04.
        let h = ringing_step(&[11_000.0], 0.005, 0.09).unwrap();
        assert!((11_000.0 * h - 0.04).abs() < 1e-3, "{}", 11_000.0 * h);
        // Modes at 100, 400 and 900 rad/s and a vector's padding, ξ = 0.01. Over 0.2 s all
        // ring on (ξ ω T ≤ 1.8) and the fastest asks most; over 0.5 s it has decayed 4.5
        // e-folds and the next asks more; over 2 s only the slowest is left ringing.
        let omega = [100.0, 400.0, 900.0, 0.0];
        assert_eq!(
            ringing_step(&omega, 0.01, 0.2),
            Some(step(900.0, 0.01, 0.2))
        );
        assert_eq!(
            ringing_step(&omega, 0.01, 0.5),
            Some(step(400.0, 0.01, 0.5))
        );
        assert_eq!(
            ringing_step(&omega, 0.01, 2.0),
            Some(step(100.0, 0.01, 2.0))
        );
        // No modes, or all rung out past what a float holds: no cap.
        assert_eq!(ringing_step(&[0.0; 4], 0.01, 1.0), None);
        assert_eq!(ringing_step(&[1e6], 0.5, 1.0), None);
        // A cap shorter than the phase's step sets it, its last steps cut as before.
        type Smooth = Rough<fn(f64) -> f64>;
        let none: Option<&Smooth> = None;
        let (t0, t1, dt) = (0.5, 0.6, 8e-4);
        let h = 2e-5;
        let plan = StepPlan::new(Phase::TipOff, (t0, t1), dt, Some(h), none);
        contiguous(&plan, t0, t1);
        let expected = vec![
            Segment::new(t0, t1 - 4.0 * h, h),
            Segment::new(t1 - 4.0 * h, t1, h / 4.0),
        ];
        assert_eq!(plan.segments().collect::<Vec<_>>(), expected);
        // A cap never takes the steps below dt/48.
        let floor = StepPlan::new(Phase::TipOff, (t0, t1), dt, Some(1e-9), none);
        let at_floor = StepPlan::new(Phase::TipOff, (t0, t1), dt, Some(dt / 48.0), none);
        assert_eq!(floor, at_floor);
        // A cap longer than it changes nothing.
        let loose = StepPlan::new(Phase::TipOff, (t0, t1), dt, Some(1.0), none);
        let plain = StepPlan::new(Phase::TipOff, (t0, t1), dt, None, none);
        assert_eq!(loose, plain);
    }

    #[test]
    fn a_smooth_plan_is_in_fixed_multiples_of_dt() {
        type Smooth = Rough<fn(f64) -> f64>;
        let none: Option<&Smooth> = None;
        let (t0, t1, dt) = (0.0, 0.5, 8e-4);
        let two = StepPlan::new(Phase::TwoShoe, (t0, t1), dt, None, none);
        contiguous(&two, t0, t1);
        let split = t1 - 32.0 * dt;
        let expected = vec![
            Segment::new(t0, split, dt),
            Segment::new(split, t1, dt / 8.0),
        ];
        assert_eq!(two.segments().collect::<Vec<_>>(), expected);
        // A tip-off phase shorter than its fine stretch is all fine.
        let short = StepPlan::new(Phase::TipOff, (0.5, 0.5 + dt / 3.0), dt, None, none);
        contiguous(&short, 0.5, 0.5 + dt / 3.0);
        assert_eq!(short.segments().count(), 1);
    }
}
