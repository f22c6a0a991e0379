//! What the rigid vehicle does, given how the rail moves under its shoes: eqs. (6)–(8) and
//! (29)–(39). The tip-off pitch is stateful (it starts from the pitch at t_F), which is why a
//! [`Tracker`] follows a run rather than a pure function per instant.

use super::burn::MassState;
use super::lanes::Arith;
use super::{
    Axis, Conventions, Excitation, Lanes, Params, Phase, Plane, State, ThrustDirection, Vector,
};

/// Constants of eq. (8) and the load factors of eqs. (11) and (20), for one number (`T` = f64)
/// or, for a vehicle that burns its propellant, for a group of instants at once (each lane that
/// instant's). The vehicle's mass, CG and inertia enter every one of them (docs/model.md, "The
/// burning vehicle"); gravity's share and the thrust's do not vary.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Derived<T = f64> {
    /// The vehicle's mass, kg.
    pub m: T,
    /// Distance from the rear shoe to the CG, m.
    pub d1: T,
    /// d1/d.
    pub r1: T,
    /// 1 − d1/d.
    pub r2: T,
    /// g cos(theta_E), m/s².
    pub gbar: f64,
    /// J/(m d²).
    pub j: T,
    /// j − r1 r2.
    pub j1: T,
    /// j + r1².
    pub j2: T,
    /// j + r2².
    pub j3: T,
    /// [[J3, −J1], [−J1, J2]], the shoe coupling of eq. (13).
    pub a: [[T; 2]; 2],
    /// 2m/(ρA L).
    pub rho_m: T,
    /// ρ_M ḡ.
    pub rho_f: T,
    /// ρ_M j/J2.
    pub rho_m_star: T,
    /// ρ_M* ḡ.
    pub rho_f_star: T,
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
        let shares = Derived {
            gbar: plane.gbar,
            thrust_sin: plane.thrust_sin,
            thrust_cos: p.axial_share(),
            arm: plane.arm,
            ..Derived::default()
        };
        let mass = MassState {
            m: p.m,
            d1: p.d1,
            inertia: plane.inertia,
        };
        shares.with_mass(p, mass, |x| x)
    }

    /// The rigid guideway's constant tip-off pitch acceleration, r1 ḡ/(J2 d) = m ḡ d1/(J + m d1²).
    pub fn rigid_pitch_acceleration(&self, d: f64) -> f64 {
        self.r1 * self.gbar / (self.j2 * d)
    }

    /// The constants of this plane for a vehicle of mass properties `mass` (`k` makes a
    /// constant of a number): one formula for an instant and for a group of them, so they
    /// round alike. Gravity's and the thrust's shares are this one's (they do not vary).
    #[inline(always)]
    pub fn with_mass<T: Arith>(
        &self,
        p: &Params,
        mass: MassState<T>,
        k: impl Fn(f64) -> T,
    ) -> Derived<T> {
        let d = k(p.d);
        let r1 = mass.d1 / d;
        let r2 = k(1.0) - r1;
        let gbar = self.gbar;
        let j = mass.inertia / (mass.m * d * d);
        let (j1, j2, j3) = (j - r1 * r2, j + r1 * r1, j + r2 * r2);
        let rho_m = k(2.0) * mass.m / (k(p.rho_a) * k(p.l));
        let rho_m_star = rho_m * j / j2;
        // −J1 as a product, which negates exactly (a zero included).
        let neg_j1 = j1 * k(-1.0);
        Derived {
            m: mass.m,
            d1: mass.d1,
            r1,
            r2,
            gbar,
            j,
            j1,
            j2,
            j3,
            a: [[j3, neg_j1], [neg_j1, j2]],
            rho_m,
            rho_f: rho_m * k(gbar),
            rho_m_star,
            rho_f_star: rho_m_star * k(gbar),
            thrust_sin: self.thrust_sin,
            thrust_cos: self.thrust_cos,
            arm: self.arm,
        }
    }

    /// These constants in every lane of a group.
    #[inline(always)]
    pub fn splat<V: Vector>(&self) -> Derived<V> {
        self.map(V::splat)
    }
}

impl<T: Copy> Derived<T> {
    /// Each constant that follows the vehicle's mass through `f` (gravity's and the thrust's
    /// shares as they are).
    #[inline(always)]
    pub fn map<U>(&self, f: impl Fn(T) -> U) -> Derived<U> {
        Derived {
            m: f(self.m),
            d1: f(self.d1),
            r1: f(self.r1),
            r2: f(self.r2),
            gbar: self.gbar,
            j: f(self.j),
            j1: f(self.j1),
            j2: f(self.j2),
            j3: f(self.j3),
            a: self.a.map(|row| row.map(&f)),
            rho_m: f(self.rho_m),
            rho_f: f(self.rho_f),
            rho_m_star: f(self.rho_m_star),
            rho_f_star: f(self.rho_f_star),
            thrust_sin: self.thrust_sin,
            thrust_cos: self.thrust_cos,
            arm: self.arm,
        }
    }
}

impl<T: Arith> Derived<T> {
    /// The shoe coupling B and the load weights of `phase` (see [`super::Operators`]): ρ_M A and
    /// ρ_F (r2, r1) with both shoes on the rail, ρ_M* diag(1, 0) and (ρ_F*, 0) in tip-off.
    #[inline(always)]
    pub fn coupling(&self, phase: Phase, zero: T) -> ([[T; 2]; 2], [T; 2]) {
        match phase {
            Phase::TwoShoe => {
                let (rm, a) = (self.rho_m, self.a);
                (
                    [[rm * a[0][0], rm * a[0][1]], [rm * a[1][0], rm * a[1][1]]],
                    [self.rho_f * self.r2, self.rho_f * self.r1],
                )
            }
            Phase::TipOff => (
                [[self.rho_m_star, zero], [zero, zero]],
                [self.rho_f_star, zero],
            ),
        }
    }
}

/// What the vehicle's response reads of the vehicle at an instant: its mass and CG, the
/// constants of eq. (8) and the ratios its formulas divide by, for one instant or a group of
/// them. They are those of the parameters for a whole run unless the vehicle burns its
/// propellant; then a batch of steps computes them [`LANES`](super::LANES) instants at a time,
/// so that no sample divides.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Vehicle<T = f64> {
    /// m, kg.
    pub m: T,
    /// d1, m.
    pub d1: T,
    /// r1 = d1/d and r2 = 1 − r1.
    pub r1: T,
    pub r2: T,
    /// J1, J2, J3 of eq. (8).
    pub j1: T,
    pub j2: T,
    pub j3: T,
    /// r1/(J2 d), the tip-off pitch acceleration per unit of ḡ − a_R.
    pub pivot: T,
    /// m j/J2, the tip-off rear force per unit of ḡ − a_R.
    pub rear_star: T,
    /// 1/m, 1/(m d): the excitation's force and moment per unit of acceleration and of shoe
    /// load.
    pub inv_m: T,
    pub inv_md: T,
    /// 1/(m J2 d²) and r1/(J2 d): the tip-off pitch acceleration and rear force per unit moment.
    pub moment_pivot: T,
    pub moment_rear: T,
}

impl<T: Arith> Vehicle<T> {
    /// The vehicle of constants `dv` with shoes `d` apart (`k` makes a constant of a number).
    #[inline(always)]
    pub fn of(dv: &Derived<T>, d: f64, k: impl Fn(f64) -> T) -> Self {
        let d = k(d);
        Vehicle {
            m: dv.m,
            d1: dv.d1,
            r1: dv.r1,
            r2: dv.r2,
            j1: dv.j1,
            j2: dv.j2,
            j3: dv.j3,
            pivot: dv.r1 / (dv.j2 * d),
            rear_star: dv.m * dv.j / dv.j2,
            inv_m: k(1.0) / dv.m,
            inv_md: k(1.0) / (dv.m * d),
            moment_pivot: k(1.0) / (dv.m * dv.j2 * d * d),
            moment_rear: dv.r1 / (dv.j2 * d),
        }
    }
}

impl<T: Copy> Vehicle<T> {
    /// Every number through `f`.
    #[inline(always)]
    pub fn map<U>(&self, f: impl Fn(T) -> U) -> Vehicle<U> {
        Vehicle {
            m: f(self.m),
            d1: f(self.d1),
            r1: f(self.r1),
            r2: f(self.r2),
            j1: f(self.j1),
            j2: f(self.j2),
            j3: f(self.j3),
            pivot: f(self.pivot),
            rear_star: f(self.rear_star),
            inv_m: f(self.inv_m),
            inv_md: f(self.inv_md),
            moment_pivot: f(self.moment_pivot),
            moment_rear: f(self.moment_rear),
        }
    }
}

impl<V: Vector> Vehicle<V> {
    /// The groups as stored.
    #[inline(always)]
    pub fn store(&self) -> Vehicle<Lanes> {
        self.map(|v| v.store())
    }
}

impl Vehicle<Lanes> {
    /// The vehicle of lane `l`.
    #[inline(always)]
    pub fn lane(&self, l: usize) -> Vehicle {
        self.map(|v| v.as_array()[l])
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
    /// The vehicle now (see [`Tracker::set_vehicle`]).
    v: Vehicle,
    /// ḡ of this plane, m/s².
    gbar: f64,
    /// 1/d.
    inv_d: f64,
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
            v: Vehicle::of(&dv, p.d, |x| x),
            gbar: dv.gbar,
            inv_d: 1.0 / p.d,
            conventions,
            t_f: t_front_off,
            start: (0.0, 0.0),
            last: (0.0, 0.0, 0.0, 0.0),
            body: p.thrust_direction == ThrustDirection::Body,
            recent: (0.0, 0.0, 0.0, 0.0),
        }
    }

    /// The vehicle from now on (its mass, CG and inertia change every sample of a vehicle that
    /// burns its propellant).
    #[inline(always)]
    pub fn set_vehicle(&mut self, v: Vehicle) {
        self.v = v;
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
        let v = &self.v;
        // A = [[J3, −J1], [−J1, J2]].
        let [[a00, a01], [a10, a11]] = [[v.j3, -v.j1], [-v.j1, v.j2]];
        let m = v.m;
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
        let dv = &self.v;
        let [rr, rf] = x.rail;
        let (ur, uf) = (s.u[0] + rr.r, s.u[1] + rf.r);
        let (dur, duf) = (s.du[0] + rr.rd, s.du[1] + rf.rd);
        let (ar, af) = (s.acc[0] + rr.rdd, s.acc[1] + rf.rdd);
        let g = self.gbar + x.force * self.v.inv_m;
        match phase {
            Phase::TwoShoe => {
                let pitch = (uf - ur) * self.inv_d;
                let pitch_rate = (duf - dur) * self.inv_d;
                // Along the body, the thrust's normal part P cos δ θ̄ follows the pitch.
                let g = if self.body {
                    self.recent = (t, pitch, pitch_rate, (af - ar) * self.inv_d);
                    g + x.thrust_normal * pitch * self.v.inv_m
                } else {
                    g
                };
                let mt = x.moment * self.v.inv_md;
                self.start = (pitch, pitch_rate);
                let rear = dv.m * (g * dv.r2 - mt - dv.j3 * ar + dv.j1 * af);
                let front = dv.m * (g * dv.r1 + mt + dv.j1 * ar - dv.j2 * af);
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
                        let lift = 1.0 / (1.0 + self.v.rear_star * s.flex[0]);
                        let rear = self.v.rear_star * (g - ar) - x.moment * self.v.moment_rear;
                        ar + s.flex[0] * rear * lift
                    };
                    (self.v.pivot * (g - ar) + x.moment * self.v.moment_pivot, ar)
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
                    let k = x.thrust_normal * self.v.inv_m;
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
                    cg: ur + dv.d1 * pitch,
                    cg_rate: dur + dv.d1 * pitch_rate,
                    pitch,
                    pitch_rate,
                    pitch_acc: Some(acc),
                    rear_force: self.v.rear_star * (g - ar) - x.moment * self.v.moment_rear,
                    front_force: None,
                }
            }
        }
    }
}
