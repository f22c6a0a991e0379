//! Where the steps fall in a phase. A shoe nearing the rail's end rides over the support, where
//! the rail's slope and the modes' velocities change fastest: the sharpest pitch peaks of a long
//! rail with close shoes and the steepest tip-off accelerations sit in a phase's last few steps.
//! So a phase is stepped at dt up to its last stretch, and that stretch at a fraction of dt.
//! Both are fixed multiples of dt, so the whole plan shrinks with dt and the scheme's order
//! carries over to it.

/// Steps of dt in the last `TAIL` dt of a phase are cut `REFINE` times finer.
const TAIL: f64 = 16.0;
/// How many times finer the tail's steps are.
const REFINE: f64 = 4.0;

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
    /// The plan of a phase from t0 to t1: steps of at most dt, then steps of at most dt/REFINE
    /// over the last TAIL·dt (a phase no longer than that is all tail).
    pub fn new(t0: f64, t1: f64, dt: f64) -> Self {
        let split = t1 - TAIL * dt;
        let fine = dt / REFINE;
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
