//! The vehicle's motion for the steps ahead, planned in batches. None of it depends on the
//! guideway's state, so computing it inside each step would only put its latency (kinematics,
//! the shoes' angles) on the chain from one step's state to the next; a batch computes
//! [`LANES`] steps at a time on vectors instead, and turns every angle from one exact sin/cos
//! at the batch's start by a small rotation.

use crate::model::{
    Burn, Excitation, ExcitationLanes, LANES, Lanes, Launch, Phase, State, Vector, Vehicle, near,
    turn,
};

/// What a step needs that does not depend on the guideway's state: the vehicle's state at the
/// step's start and intermediate times, (sin, cos) of πζ/L there, the beam's shoe coupling and
/// load weights at the intermediate time (the coupling varies only as the vehicle burns its
/// propellant), and the excitation at the start (for the vehicle's response there).
#[derive(Debug, Clone, Copy)]
pub struct StepMotion {
    pub(super) start: State,
    pub(super) mid: State,
    pub(super) sc_start: (f64, f64),
    pub(super) sc_mid: (f64, f64),
    pub(super) b: [[f64; 2]; 2],
    pub(super) load: [f64; 2],
}

impl StepMotion {
    /// The motion of a step of `phase` from t whose intermediate time is `lead` later (see
    /// [`super::Stepper::lead`]), its angles computed afresh.
    pub fn new(launch: &Launch, phase: Phase, t: f64, lead: f64) -> Self {
        let (start, mid) = (launch.kinematics.at(t), launch.kinematics.at(t + lead));
        let dv = launch.derived_at(t + lead);
        StepMotion {
            start,
            mid,
            sc_start: launch.modes.sin_cos(start.z),
            sc_mid: launch.modes.sin_cos(mid.z),
            b: dv.coupling(phase, 0.0).0,
            load: launch.loads(phase, &launch.excitation(phase, t + lead), &dv),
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
    /// Otherwise, per step (laid out as the tracks): load weights at the intermediate time, and
    /// the excitation at the start.
    load: [[Lanes; 2]; GROUPS],
    excitation: [ExcitationLanes; GROUPS],
    /// With the thrust along the body, per step: the load weights per radian of pitch at the
    /// intermediate time (the pitch itself comes from the vehicle, step by step).
    pitch_load: [[Lanes; 2]; GROUPS],
    /// The phase's shoe coupling, constant unless the vehicle burns its propellant.
    coupling: [[f64; 2]; 2],
    /// How the vehicle burns, when it does; then per step the coupling (ρ_M A's J3, −J1, J2
    /// terms, or ρ_M* in tip-off) at the intermediate time, and the vehicle's constants at the
    /// start (for its response there).
    burn: Option<Burn>,
    burn_b: [[Lanes; 3]; GROUPS],
    vehicle: [Vehicle<Lanes>; GROUPS],
}

/// Step j of a batch's groups `v`.
#[inline(always)]
fn lane(v: &[[Lanes; 2]; GROUPS], j: usize) -> [f64; 2] {
    let [a, b] = &v[j / LANES];
    [a.as_array()[j % LANES], b.as_array()[j % LANES]]
}

impl Batch {
    /// The motion of step i (of the phase) from the batch.
    #[inline(always)]
    pub(super) fn motion(&self, i: usize) -> StepMotion {
        let j = i - self.first;
        let ((start, sc_start), (mid, sc_mid)) = (self.start.get(j), self.mid.get(j));
        let load = match self.steady {
            Some(load) => load,
            None => lane(&self.load, j),
        };
        let b = match self.burn {
            None => self.coupling,
            Some(_) => {
                let at = |v: &Lanes| v.as_array()[j % LANES];
                let [b00, b01, b11] = self.burn_b[j / LANES].each_ref().map(at);
                [[b00, b01], [b01, b11]]
            }
        };
        StepMotion {
            start,
            mid,
            sc_start,
            sc_mid,
            b,
            load,
        }
    }

    /// The vehicle at the start of step i, of a vehicle that burns its propellant.
    #[inline(always)]
    pub(super) fn vehicle(&self, i: usize) -> Vehicle {
        let j = i - self.first;
        self.vehicle[j / LANES].lane(j % LANES)
    }

    /// The load weights per radian of pitch of step i (thrust along the body only).
    #[inline(always)]
    pub(super) fn pitch_load(&self, i: usize) -> [f64; 2] {
        lane(&self.pitch_load, i - self.first)
    }

    /// The excitation at the start of step i (of the phase), for the vehicle's response there,
    /// of a launch that is not steady.
    #[inline(always)]
    pub(super) fn excitation(&self, i: usize) -> Excitation {
        let j = i - self.first;
        self.excitation[j / LANES].get(j % LANES)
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
        let x0 = launch.kinematics.at(time(first)).z;
        let anchor = (x0, launch.modes.sin_cos(x0));
        self.first = first;
        self.steady = launch.steady().then(|| launch.coupling(phase).1);
        self.coupling = launch.coupling(phase).0;
        self.burn = launch.burn;
        for g in 0..(last - first).div_ceil(LANES) {
            self.plan_group::<V>(launch, phase, (g, last), anchor, lead, &time);
        }
    }

    /// Plans group g of the steps up to `last` (see [`Batch::plan`]).
    #[inline(always)]
    fn plan_group<V: Vector>(
        &mut self,
        launch: &Launch,
        phase: Phase,
        (g, last): (usize, usize),
        (x0, (s0, c0)): (f64, (f64, f64)),
        lead: f64,
        time: impl Fn(usize) -> f64,
    ) {
        let (modes, l) = (&launch.modes, V::splat);
        let first = self.first;
        // Lanes past the batch's end repeat its last step. (Plain loops: array::map with the
        // time closure was left out of line.)
        let (mut t_start, mut t_mid) = ([0.0; LANES], [0.0; LANES]);
        for l in 0..LANES {
            t_start[l] = time((first + g * LANES + l).min(last - 1));
            t_mid[l] = t_start[l] + lead;
        }
        for (k, (track, t)) in [(&mut self.start, t_start), (&mut self.mid, t_mid)]
            .into_iter()
            .enumerate()
        {
            let ([z, zd, zdd], burnt) = match self.burn {
                Some(_) => {
                    let [z, zd, zdd, b] = launch.kinematics.burning_lanes::<V>(t);
                    ([z, zd, zdd], b)
                }
                None => (launch.kinematics.at_lanes::<V>(t), V::zero()),
            };
            if self.steady.is_none() {
                // The excitation at the start, and the loads at the intermediate time; the
                // vehicle's constants at both, as it burns.
                let quiet = launch.quiet();
                let x = if quiet {
                    ExcitationLanes::zero()
                } else {
                    launch.excitation_lanes::<V>(phase, t, [z, zd, zdd])
                };
                let (dv, vehicle) = match &self.burn {
                    Some(b) => {
                        let (dv, vehicle) = launch.burning_lanes::<V>(b, burnt);
                        (dv, Some(vehicle))
                    }
                    None => (launch.derived.splat(), None),
                };
                if k == 0 {
                    if !quiet {
                        x.put(&mut self.excitation[g]);
                    }
                    if let Some(v) = vehicle {
                        self.vehicle[g] = v.store();
                    }
                } else {
                    let put = |[a, b]: [V; 2], dst: &mut [Lanes; 2]| {
                        a.put(&mut dst[0]);
                        b.put(&mut dst[1]);
                    };
                    // Without excitation the loads are the weight's alone (what loads_lanes
                    // gives with every term zero, without its divisions).
                    let (b, weight) = dv.coupling(phase, V::zero());
                    let load = if quiet {
                        weight
                    } else {
                        launch.loads_lanes(phase, &x, &dv)
                    };
                    put(load, &mut self.load[g]);
                    if launch.body_thrust() {
                        put(
                            launch.pitch_loads_lanes(phase, &x, &dv),
                            &mut self.pitch_load[g],
                        );
                    }
                    if self.burn.is_some() {
                        let dst = &mut self.burn_b[g];
                        b[0][0].put(&mut dst[0]);
                        b[0][1].put(&mut dst[1]);
                        b[1][1].put(&mut dst[2]);
                    }
                }
            }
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
}

/// Steps whose [`StepMotion`] is computed in one batch: few enough that the rotations from the
/// batch's anchor stay small (32 steps turn Table 1's shapes by at most 0.03 rad).
pub(super) const BATCH: usize = 32;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Options, Params, SelfWeight, ThrustDirection};

    /// With and without every excitation (a misaligned thrust along the body, a sinusoid, a
    /// random profile, a measured one and the sag), in both phases.
    #[test]
    fn a_batch_plans_what_each_step_would_compute_alone() {
        let x: Vec<f64> = (0..=60).map(|i| -0.5 + i as f64 * 0.2).collect();
        let r = x.iter().map(|x| 1e-3 * (1.3 * x).sin()).collect();
        let measured = crate::model::MeasuredRail::new("m", x, r).unwrap();
        let imperfect = Params {
            thrust_angle: 0.01,
            thrust_arm: 0.003,
            thrust_direction: ThrustDirection::Body,
            rail_amplitude: 1e-3,
            rail_psd: 1e-7,
            rail_self_weight: SelfWeight::Sag,
            ..Params::default()
        };
        let options = Options {
            rail_profile: Some(std::sync::Arc::new(measured)),
            ..Options::default()
        };
        for (p, o) in [
            (Params::default(), Options::default()),
            (imperfect, options),
        ] {
            let launch = Launch::new(&p, o).unwrap();
            for phase in [Phase::TwoShoe, Phase::TipOff] {
                plans_alone(&launch, phase);
            }
        }
    }

    fn plans_alone(launch: &Launch, phase: Phase) {
        let (t0, h, n) = (0.09, 1e-4, 70);
        let lead = (1.0 - crate::solver::Alpha::new(crate::solver::RHO_INF).af) * h;
        let time = |i: usize| t0 + i as f64 * h;
        let mut batch = Batch::default();
        // A whole batch across the end of the thrust ramp (t_b = 0.1 s), then a partial one.
        for (first, last) in [(0, BATCH), (64, n)] {
            batch.plan::<Lanes>(launch, phase, (first, last), lead, time);
            for i in first..last {
                let (got, want) = (
                    batch.motion(i),
                    StepMotion::new(launch, phase, time(i), lead),
                );
                assert_eq!(got.load, want.load, "{i}");
                assert_eq!(got.b, want.b, "{i}");
                if !launch.quiet() {
                    assert_eq!(
                        batch.excitation(i),
                        launch.excitation(phase, time(i)),
                        "{i}"
                    );
                    let mid = launch.excitation(phase, time(i) + lead);
                    let dv = launch.derived_at(time(i) + lead);
                    assert_eq!(
                        batch.pitch_load(i),
                        launch.pitch_loads(phase, &mid, &dv),
                        "{i}"
                    );
                }
                if launch.burn.is_some() {
                    assert_eq!(batch.vehicle(i), launch.vehicle_at(time(i)), "{i}");
                }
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
