//! The vehicle's motion for the steps ahead, planned in batches. None of it depends on the
//! guideway's state, so computing it inside each step would only put its latency (kinematics,
//! the shoes' angles) on the chain from one step's state to the next; a batch computes
//! [`LANES`] steps at a time on vectors instead, and turns every angle from one exact sin/cos
//! at the batch's start by a small rotation.

use crate::model::{Excitation, LANES, Lanes, Launch, Phase, State, Vector, near, turn};

/// What a step needs that does not depend on the guideway's state: the vehicle's state at the
/// step's start and intermediate times, (sin, cos) of πζ/L there, the beam's load weights at the
/// intermediate time, and the excitation at the start (for the vehicle's response there).
#[derive(Debug, Clone, Copy)]
pub struct StepMotion {
    pub(super) start: State,
    pub(super) mid: State,
    pub(super) sc_start: (f64, f64),
    pub(super) sc_mid: (f64, f64),
    pub(super) load: [f64; 2],
}

impl StepMotion {
    /// The motion of a step of `phase` from t whose intermediate time is `lead` later (see
    /// [`super::Stepper::lead`]), its angles computed afresh.
    pub fn new(launch: &Launch, phase: Phase, t: f64, lead: f64) -> Self {
        let (start, mid) = (launch.kinematics.at(t), launch.kinematics.at(t + lead));
        StepMotion {
            start,
            mid,
            sc_start: launch.modes.sin_cos(start.z),
            sc_mid: launch.modes.sin_cos(mid.z),
            load: launch.loads(phase, &launch.excitation(t + lead)),
        }
    }
}

/// Groups of [`LANES`] steps in a batch.
const GROUPS: usize = BATCH / LANES;

/// The vehicle's state and (sin, cos) of πζ/L at one of the times of a batch's steps (the
/// start or the intermediate time), step j in lane j % LANES of group j / LANES.
#[derive(Debug, Clone, Copy, Default)]
struct Track {
    z: [Lanes; GROUPS],
    zd: [Lanes; GROUPS],
    zdd: [Lanes; GROUPS],
    s: [Lanes; GROUPS],
    c: [Lanes; GROUPS],
}

impl Track {
    #[inline(always)]
    fn get(&self, j: usize) -> (State, (f64, f64)) {
        let at = |v: &[Lanes; GROUPS]| v[j / LANES].as_array()[j % LANES];
        let state = State {
            z: at(&self.z),
            zd: at(&self.zd),
            zdd: at(&self.zdd),
        };
        (state, (at(&self.s), at(&self.c)))
    }
}

/// The motion of up to [`BATCH`] consecutive steps, computed together on vectors.
#[derive(Debug, Clone, Default)]
pub(super) struct Batch {
    first: usize,
    start: Track,
    mid: Track,
    /// The phase's constant load weights, when the launch is steady (no excitation).
    steady: Option<[f64; 2]>,
    /// Otherwise, per step: load weights at the intermediate time, excitation at the start.
    load: Vec<[f64; 2]>,
    excitation: Vec<Excitation>,
    /// With the thrust along the body, per step: the load weights per radian of pitch at the
    /// intermediate time (the pitch itself comes from the vehicle, step by step).
    pitch_load: Vec<[f64; 2]>,
}

impl Batch {
    /// The motion of step i (of the phase) from the batch.
    #[inline(always)]
    pub(super) fn motion(&self, i: usize) -> StepMotion {
        let j = i - self.first;
        let ((start, sc_start), (mid, sc_mid)) = (self.start.get(j), self.mid.get(j));
        let load = match self.steady {
            Some(load) => load,
            None => self.load[j],
        };
        StepMotion {
            start,
            mid,
            sc_start,
            sc_mid,
            load,
        }
    }

    /// The load weights per radian of pitch of step i (thrust along the body only).
    #[inline(always)]
    pub(super) fn pitch_load(&self, i: usize) -> [f64; 2] {
        self.pitch_load[i - self.first]
    }

    /// The excitation at the start of step i (of the phase), for the vehicle's response there.
    #[inline(always)]
    pub(super) fn excitation(&self, i: usize) -> &Excitation {
        match self.steady {
            Some(_) => &Excitation::NONE,
            None => &self.excitation[i - self.first],
        }
    }

    /// Plans the steps of `phase` from `time(first)` to `time(last)`, [`LANES`] at a time:
    /// kinematics at their start and intermediate (`lead` later) times, the angles there turned
    /// from one exact sin/cos at the batch's start, and the excitation unless the launch is
    /// steady.
    #[inline(always)]
    pub(super) fn plan<V: Vector>(
        &mut self,
        launch: &Launch,
        phase: Phase,
        (first, last): (usize, usize),
        lead: f64,
        time: impl Fn(usize) -> f64,
    ) {
        let (modes, l) = (&launch.modes, V::splat);
        let x0 = launch.kinematics.at(time(first)).z;
        let (s0, c0) = modes.sin_cos(x0);
        self.first = first;
        for g in 0..(last - first).div_ceil(LANES) {
            // Lanes past the batch's end repeat its last step.
            let i: [usize; LANES] = std::array::from_fn(|l| (first + g * LANES + l).min(last - 1));
            let t_start = i.map(&time);
            let t_mid = t_start.map(|t| t + lead);
            for (track, t) in [(&mut self.start, t_start), (&mut self.mid, t_mid)] {
                let [z, zd, zdd] = launch.kinematics.at_lanes::<V>(t);
                let delta = l(modes.k1()) * (z - l(x0));
                let (s, c) = if delta.store().as_array().iter().all(|d| near(*d)) {
                    turn(delta, (l(s0), l(c0)), V::splat)
                } else {
                    let z = z.store();
                    let sc = z.as_array().map(|z| modes.sin_cos_near(z, x0, (s0, c0)));
                    (
                        V::from_array(sc.map(|p| p.0)),
                        V::from_array(sc.map(|p| p.1)),
                    )
                };
                z.put(&mut track.z[g]);
                zd.put(&mut track.zd[g]);
                zdd.put(&mut track.zdd[g]);
                s.put(&mut track.s[g]);
                c.put(&mut track.c[g]);
            }
        }
        if launch.steady() {
            self.steady = Some(launch.coupling(phase).1);
        } else {
            // From the states just planned (the same bits as the kinematics at those times).
            self.steady = None;
            self.load.clear();
            self.excitation.clear();
            self.pitch_load.clear();
            for g in 0..(last - first).div_ceil(LANES) {
                // Lanes past the batch's end repeat its last step, and are not kept.
                let j: [usize; LANES] =
                    std::array::from_fn(|l| (g * LANES + l).min(last - first - 1));
                let t = j.map(|j| time(first + j));
                let start = launch.excitation_lanes::<V>(t, j.map(|j| self.start.get(j).0));
                let mid =
                    launch.excitation_lanes::<V>(t.map(|t| t + lead), j.map(|j| self.mid.get(j).0));
                for l in 0..LANES.min(last - first - g * LANES) {
                    self.load.push(launch.loads(phase, &mid[l]));
                    if launch.body_thrust() {
                        self.pitch_load.push(launch.pitch_loads(phase, &mid[l]));
                    }
                    self.excitation.push(start[l]);
                }
            }
        }
    }
}

/// Steps whose [`StepMotion`] is computed in one batch: few enough that the rotations from the
/// batch's anchor stay small (32 steps turn Table 1's shapes by at most 0.03 rad).
pub(super) const BATCH: usize = 32;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Options, Params};

    #[test]
    fn a_batch_plans_what_each_step_would_compute_alone() {
        let launch = Launch::new(&Params::default(), Options::default()).unwrap();
        let (t0, h, n) = (0.09, 1e-4, 70);
        let lead = (1.0 - crate::solver::Alpha::new(crate::solver::RHO_INF).af) * h;
        let time = |i: usize| t0 + i as f64 * h;
        let mut batch = Batch::default();
        // A whole batch across the end of the thrust ramp (t_b = 0.1 s), then a partial one.
        for (first, last) in [(0, BATCH), (64, n)] {
            batch.plan::<Lanes>(&launch, Phase::TwoShoe, (first, last), lead, time);
            for i in first..last {
                let (got, want) = (
                    batch.motion(i),
                    StepMotion::new(&launch, Phase::TwoShoe, time(i), lead),
                );
                assert_eq!(got.load, want.load, "{i}");
                assert_eq!(*batch.excitation(i), launch.excitation(time(i)), "{i}");
                assert_eq!((got.start, got.mid), (want.start, want.mid), "{i}");
                for (a, b) in [(got.sc_start, want.sc_start), (got.sc_mid, want.sc_mid)] {
                    assert!(
                        (a.0 - b.0).abs() < 1e-15 && (a.1 - b.1).abs() < 1e-15,
                        "{i}"
                    );
                }
            }
        }
    }
}
