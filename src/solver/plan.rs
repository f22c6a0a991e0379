//! Where the steps fall in a run. The two phases ask different things of the step. The two-shoe
//! phase is long and smooth except at its end, where the front shoe rides over the support and
//! the rail's slope and the modes' velocities change fastest (the sharpest pitch peaks of a
//! long rail with close shoes sit there): it is stepped at dt up to its last stretch, and that
//! stretch finer. The tip-off phase is short and all transient: the front shoe's load has just
//! let go of the rail, which rings under the rear shoe while the pitch rate builds, so it is
//! stepped finer throughout. Every step and stretch is a fixed multiple of dt, so the whole
//! plan shrinks with dt and the scheme's order carries over to it.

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
/// rough surface both phases keep the plan they had before the phases were stepped apart:
/// steps of at most [`ROUGH`], the last 16 of each phase cut in four.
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

/// The longest step on a rough running surface, s: the contact forces there follow the
/// irregularities' short wavelengths (a random rail's least front force was 9e-2 off its
/// converged value at two-shoe steps of 8e-4 s, 1.1e-2 at 2e-4), so such a run is stepped as
/// it was before the phases were stepped apart.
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
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepPlan {
    body: Option<Segment>,
    tail: Segment,
}

impl StepPlan {
    /// The plan of `phase` from t0 to t1 with the step dt: steps of at most its fraction of
    /// dt (and at most [`ROUGH`] on a `rough` surface), then finer ones over its last stretch
    /// (a phase no longer than that is all fine).
    pub fn new(phase: Phase, t0: f64, t1: f64, dt: f64, rough: bool) -> Self {
        let Stepping { step, tail, refine } = stepping(phase, rough);
        let dt = if rough {
            (dt * step).min(ROUGH)
        } else {
            dt * step
        };
        let split = t1 - tail * dt;
        let fine = dt / refine;
        if split <= t0 {
            return StepPlan {
                body: None,
                tail: Segment::new(t0, t1, fine),
            };
        }
        StepPlan {
            body: Some(Segment::new(t0, split, dt)),
            tail: Segment::new(split, t1, fine),
        }
    }

    /// Its segments in time order.
    pub fn segments(&self) -> impl Iterator<Item = Segment> + use<> {
        self.body.into_iter().chain([self.tail])
    }
}
