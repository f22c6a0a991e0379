//! What the rigid vehicle does, given how the rail moves under its shoes: eqs. (6)–(8) and
//! (29)–(39). The tip-off pitch is stateful (it starts from the pitch at t_F), which is why a
//! [`Tracker`] follows a run rather than a pure function per instant.

use super::ThrustDirection;
use super::{Axis, Conventions, Excitation, Params, Phase, Plane, State};

/// Constants of eq. (8) and the load factors of eqs. (11) and (20).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Derived {
    /// d1/d.
    pub r1: f64,
    /// 1 − d1/d.
    pub r2: f64,
    /// g cos(theta_E), m/s².
    pub gbar: f64,
    /// J/(m d²).
    pub j: f64,
    /// j − r1 r2.
    pub j1: f64,
    /// j + r1².
    pub j2: f64,
    /// j + r2².
    pub j3: f64,
    /// [[J3, −J1], [−J1, J2]], the shoe coupling of eq. (13).
    pub a: [[f64; 2]; 2],
    /// 2m/(ρA L).
    pub rho_m: f64,
    /// ρ_M ḡ.
    pub rho_f: f64,
    /// ρ_M j/J2.
    pub rho_m_star: f64,
    /// ρ_M* ḡ.
    pub rho_f_star: f64,
    /// The transverse share of the thrust in this plane: sin δ cos δ_t (pitch) or sin δ_t (yaw).
    pub thrust_sin: f64,
    /// cos δ cos δ_t, the axial share: the normal thrust per unit of pitch (or yaw) when the
    /// thrust is along the body.
    pub thrust_cos: f64,
    /// The thrust line's arm about the CG in this plane, m: M_T = P arm.
    pub arm: f64,
}

impl Derived {
    /// The constants of a parameter set in its pitch plane (plane n; with an unrolled rail,
    /// the paper's).
    pub fn new(p: &Params) -> Self {
        Derived::in_plane(p, &Plane::of(p, Axis::Pitch))
    }

    /// The constants of one plane of a parameter set: that plane's ḡ, inertia and thrust.
    pub fn in_plane(p: &Params, plane: &Plane) -> Self {
        let r1 = p.d1 / p.d;
        let r2 = 1.0 - r1;
        let gbar = plane.gbar;
        let j = plane.inertia / (p.m * p.d * p.d);
        let (j1, j2, j3) = (j - r1 * r2, j + r1 * r1, j + r2 * r2);
        let rho_m = 2.0 * p.m / (p.rho_a * p.l);
        let rho_m_star = rho_m * j / j2;
        Derived {
            r1,
            r2,
            gbar,
            j,
            j1,
            j2,
            j3,
            a: [[j3, -j1], [-j1, j2]],
            rho_m,
            rho_f: rho_m * gbar,
            rho_m_star,
            rho_f_star: rho_m_star * gbar,
            thrust_sin: plane.thrust_sin,
            thrust_cos: p.axial_share(),
            arm: plane.arm,
        }
    }

    /// The rigid guideway's constant tip-off pitch acceleration, r1 ḡ/(J2 d) = m ḡ d1/(J + m d1²).
    pub fn rigid_pitch_acceleration(&self, d: f64) -> f64 {
        self.r1 * self.gbar / (self.j2 * d)
    }
}

/// The rail's motion under the shoes (index 0 rear, 1 front) at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ShoeMotion {
    /// The vehicle's state along the rail.
    pub state: State,
    /// Deflection u under each shoe, m.
    pub u: [f64; 2],
    /// Its rate (∂u/∂t in the paper convention, the total derivative in the consistent one), m/s.
    pub du: [f64; 2],
    /// Transverse acceleration ü + 2ζ̇ u̇′ + ζ̇² u″ (+ ζ̈ u′) of the retained modes, m/s².
    pub acc: [f64; 2],
    /// What the truncated modes add to those accelerations per newton of shoe load, for the
    /// pairs (rear, rear), (rear, front), (front, front): the shoe at a feels Σ_b flex_ab F_b
    /// more, m/s² per N (mode acceleration; zero in the paper convention and on a rigid rail).
    pub flex: [f64; 3],
}

impl Default for State {
    fn default() -> Self {
        State {
            z: 0.0,
            zd: 0.0,
            zdd: 0.0,
        }
    }
}

/// The vehicle's response at one instant: a row of the time history.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Time, s.
    pub t: f64,
    /// Phase the row belongs to.
    pub phase: Phase,
    /// Rear-shoe position ζ, m.
    pub zeta: f64,
    /// Speed ζ̇, m/s.
    pub zeta_rate: f64,
    /// CG displacement ȳ, m (positive in the load direction, as u).
    pub cg: f64,
    /// CG velocity ȳ̇, m/s.
    pub cg_rate: f64,
    /// Pitch angle θ̄, rad.
    pub pitch: f64,
    /// Pitch rate θ̄̇, rad/s.
    pub pitch_rate: f64,
    /// Pitch acceleration θ̈* (tip-off phase only), rad/s².
    pub pitch_acc: Option<f64>,
    /// Rear contact force R (R* after t_F), N; negative means the shoe would pull on the rail.
    pub rear_force: f64,
    /// Front contact force F (two-shoe phase only), N.
    pub front_force: Option<f64>,
}

/// Follows the vehicle through a run, turning rail motion into vehicle response.
#[derive(Debug, Clone)]
pub struct Tracker {
    dv: Derived,
    m: f64,
    /// 1/d.
    inv_d: f64,
    /// r1/(J2 d), the tip-off pitch acceleration per unit of ḡ − a_R.
    pivot: f64,
    /// m j/J2, the tip-off rear force per unit of ḡ − a_R.
    rear_star: f64,
    /// 1/m, 1/(m d): the excitation's force and moment per unit of acceleration and of shoe load.
    inv_m: f64,
    inv_md: f64,
    /// 1/(m J2 d²) and r1/(J2 d): the tip-off pitch acceleration and rear force per unit moment.
    moment_pivot: f64,
    moment_rear: f64,
    d1: f64,
    conventions: Conventions,
    t_f: f64,
    /// Pitch and pitch rate at t_F (start of tip-off).
    start: (f64, f64),
    /// Last tip-off sample: t, pitch, pitch rate, pitch acceleration.
    last: (f64, f64, f64, f64),
    /// Whether the thrust is along the body (its normal part follows the pitch).
    body: bool,
    /// With it, the last sample of either phase: t, pitch, pitch rate, pitch acceleration (what
    /// the guideway's step extrapolates the pitch from).
    recent: (f64, f64, f64, f64),
}

impl Tracker {
    /// A tracker for one launch in its pitch plane.
    pub fn new(p: &Params, conventions: Conventions, t_front_off: f64) -> Self {
        Tracker::in_plane(p, Derived::new(p), conventions, t_front_off)
    }

    /// A tracker for one plane of a launch, with that plane's constants `dv`.
    pub fn in_plane(p: &Params, dv: Derived, conventions: Conventions, t_front_off: f64) -> Self {
        Tracker {
            dv,
            m: p.m,
            inv_d: 1.0 / p.d,
            pivot: dv.r1 / (dv.j2 * p.d),
            rear_star: p.m * dv.j / dv.j2,
            inv_m: 1.0 / p.m,
            inv_md: 1.0 / (p.m * p.d),
            moment_pivot: 1.0 / (p.m * dv.j2 * p.d * p.d),
            moment_rear: dv.r1 / (dv.j2 * p.d),
            d1: p.d1,
            conventions,
            t_f: t_front_off,
            start: (0.0, 0.0),
            last: (0.0, 0.0, 0.0, 0.0),
            body: p.thrust_direction == ThrustDirection::Body,
            recent: (0.0, 0.0, 0.0, 0.0),
        }
    }

    /// Sets the pitch the first step extrapolates from (the static pitch at t = 0).
    pub fn seed(&mut self, t: f64, pitch: f64) {
        self.recent = (t, pitch, 0.0, 0.0);
    }

    /// The pitch at time t extrapolated from the last sample, θ̄ + τ θ̄̇ + τ² θ̄̈ / 2: the pitch
    /// a step's loads see when the thrust is along the body (its error is O(τ³) in the loads).
    #[inline]
    pub fn predict(&self, t: f64) -> f64 {
        let (t0, p, w, a) = self.recent;
        let tau = t - t0;
        p + tau * (w + 0.5 * tau * a)
    }

    /// The shoe loads (R, F) with the truncated modes' quasi-static share of the shoe
    /// accelerations: (R, F) = m (b − A (acc + H (R, F))) solved for (R, F), given the loads
    /// `(rear, front)` = m (b − A acc) without it. A zero H returns them unchanged, bit for bit.
    #[inline(always)]
    fn recover(&self, rear: f64, front: f64, [hrr, hrf, hff]: [f64; 3]) -> (f64, f64) {
        if hrr == 0.0 && hrf == 0.0 && hff == 0.0 {
            return (rear, front);
        }
        // I + m A H with A = [[j3, −j1], [−j1, j2]].
        let [[a00, a01], [a10, a11]] = self.dv.a;
        let m = self.m;
        let m00 = 1.0 + m * (a00 * hrr + a01 * hrf);
        let m01 = m * (a00 * hrf + a01 * hff);
        let m10 = m * (a10 * hrr + a11 * hrf);
        let m11 = 1.0 + m * (a10 * hrf + a11 * hff);
        let det = m00 * m11 - m01 * m10;
        (
            (m11 * rear - m01 * front) / det,
            (m00 * front - m10 * rear) / det,
        )
    }

    /// The vehicle's response at time t in `phase` given the rail motion under its shoes and
    /// the excitation `x` at t. Tip-off samples must come in time order, starting at t_F.
    ///
    /// The shoes ride on the running surface, y = u + r, so the excitation's offsets add to the
    /// rail's deflection, rates and accelerations; its force adds to ḡ and its moment enters
    /// eqs. (6)–(7) and (35) as docs/model.md derives. A zero excitation adds zeros: the same bits.
    #[inline(always)]
    pub fn sample(&mut self, phase: Phase, t: f64, s: &ShoeMotion, x: &Excitation) -> Sample {
        let dv = &self.dv;
        let [rr, rf] = x.rail;
        let (ur, uf) = (s.u[0] + rr.r, s.u[1] + rf.r);
        let (dur, duf) = (s.du[0] + rr.rd, s.du[1] + rf.rd);
        let (ar, af) = (s.acc[0] + rr.rdd, s.acc[1] + rf.rdd);
        let g = dv.gbar + x.force * self.inv_m;
        match phase {
            Phase::TwoShoe => {
                let pitch = (uf - ur) * self.inv_d;
                let pitch_rate = (duf - dur) * self.inv_d;
                // Along the body, the thrust's normal part P cos δ θ̄ follows the pitch.
                let g = if self.body {
                    self.recent = (t, pitch, pitch_rate, (af - ar) * self.inv_d);
                    g + x.thrust_normal * pitch * self.inv_m
                } else {
                    g
                };
                let mt = x.moment * self.inv_md;
                self.start = (pitch, pitch_rate);
                let rear = self.m * (g * dv.r2 - mt - dv.j3 * ar + dv.j1 * af);
                let front = self.m * (g * dv.r1 + mt + dv.j1 * ar - dv.j2 * af);
                let (rear_force, front_force) = self.recover(rear, front, s.flex);
                Sample {
                    t,
                    phase,
                    zeta: s.state.z,
                    zeta_rate: s.state.zd,
                    cg: dv.r1 * uf + dv.r2 * ur,
                    cg_rate: dv.r1 * duf + dv.r2 * dur,
                    pitch,
                    pitch_rate,
                    pitch_acc: None,
                    rear_force,
                    front_force: Some(front_force),
                }
            }
            Phase::TipOff => {
                // With the truncated modes, a_R = ar + flex R*, and R* = rear_star (ḡ − a_R) − …
                // is solved for R*; θ̈* = R* d1/J follows from the same a_R.
                let pitch_acc = |g: f64| {
                    let ar = if s.flex[0] == 0.0 {
                        ar
                    } else {
                        let lift = 1.0 / (1.0 + self.rear_star * s.flex[0]);
                        let rear = self.rear_star * (g - ar) - x.moment * self.moment_rear;
                        ar + s.flex[0] * rear * lift
                    };
                    (self.pivot * (g - ar) + x.moment * self.moment_pivot, ar)
                };
                let tau = t - self.t_f;
                let g = if self.body {
                    // Along the body, θ̈* depends on θ̄*(t), which depends on θ̈* through the
                    // integrals below: both are affine, so solve θ̄* = b + s θ̈*, θ̈* = c + e θ̄*.
                    let (b, s) = match self.conventions {
                        Conventions::Paper => (self.start.0 + tau * self.start.1, 0.5 * tau * tau),
                        Conventions::Consistent if tau <= 0.0 => (self.start.0, 0.0),
                        Conventions::Consistent => {
                            let (t0, p0, w0, a0) = self.last;
                            let h = t - t0;
                            (p0 + h * w0 + h * h * a0 / 3.0, h * h / 6.0)
                        }
                    };
                    let k = x.thrust_normal * self.inv_m;
                    let c = pitch_acc(g).0;
                    let e = pitch_acc(g + k).0 - c;
                    g + k * (b + s * c) / (1.0 - s * e)
                } else {
                    g
                };
                let (acc, ar) = pitch_acc(g);
                let (pitch, pitch_rate) = match self.conventions {
                    // Eqs. (36)–(37), with the instantaneous θ̈*(t).
                    Conventions::Paper => (
                        self.start.0 + tau * self.start.1 + 0.5 * acc * tau * tau,
                        self.start.1 + acc * tau,
                    ),
                    // Time integrals of θ̈*, exact for θ̈* linear over each step.
                    Conventions::Consistent => {
                        if tau <= 0.0 {
                            self.start
                        } else {
                            let (t0, p0, w0, a0) = self.last;
                            let h = t - t0;
                            (
                                p0 + h * w0 + h * h * (2.0 * a0 + acc) / 6.0,
                                w0 + 0.5 * h * (a0 + acc),
                            )
                        }
                    }
                };
                self.last = (t, pitch, pitch_rate, acc);
                if self.body {
                    self.recent = self.last;
                }
                Sample {
                    t,
                    phase,
                    zeta: s.state.z,
                    zeta_rate: s.state.zd,
                    cg: ur + self.d1 * pitch,
                    cg_rate: dur + self.d1 * pitch_rate,
                    pitch,
                    pitch_rate,
                    pitch_acc: Some(acc),
                    rear_force: self.rear_star * (g - ar) - x.moment * self.moment_rear,
                    front_force: None,
                }
            }
        }
    }
}
