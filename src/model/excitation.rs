//! The prescribed, time-varying loads of a launch: what the thrust and the running surface do at
//! an instant, none of which depends on the guideway's state. The step reads them from its
//! prescribed motion ([`crate::solver::StepMotion`]), the vehicle's response from the sample's,
//! and the dense reference from here, so a new load (a thrust curve, a rail irregularity) is a
//! change to [`Launch::excitation`] and its physics alone. A launch without any ([`Launch::steady`])
//! skips them: its steps cost and compute what they did before the record existed.
//!
//! Signs (docs/model.md): transverse forces and offsets are positive towards the rail (the direction
//! of gravity's normal component), moments positive nose-down.

use super::ThrustDirection;
use super::{Derived, Drive, LANES, Lanes, Launch, Phase, Vector, lane0};

/// The running surface under one shoe: offset r from straight, and its total rate and
/// acceleration along the moving shoe (ṙ = ζ̇ r′, r̈ = ζ̈ r′ + ζ̇² r″).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RailOffset {
    /// r, m.
    pub r: f64,
    /// ṙ, m/s.
    pub rd: f64,
    /// r̈, m/s².
    pub rdd: f64,
}

/// The excitation at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Excitation {
    /// Transverse force on the vehicle besides gravity, f_T = P sin δ, N.
    pub force: f64,
    /// Moment on the vehicle about its CG, M_T = P e, N·m.
    pub moment: f64,
    /// With the thrust along the body, the normal thrust per radian of pitch, P cos δ, N/rad
    /// (f_T = force + thrust_normal θ̄); 0 with the thrust along the rail.
    pub thrust_normal: f64,
    /// The running surface under the rear (0) and front (1) shoe.
    pub rail: [RailOffset; 2],
}

impl Excitation {
    /// No excitation: the paper's aligned thrust on a straight rail. Steady runs read this one
    /// constant rather than building zeros every step (a zero built on the stack each step and
    /// read back in pieces stalls the step loop on store forwarding).
    pub const NONE: Excitation = Excitation {
        force: 0.0,
        moment: 0.0,
        thrust_normal: 0.0,
        rail: [RailOffset {
            r: 0.0,
            rd: 0.0,
            rdd: 0.0,
        }; 2],
    };
}

impl Launch {
    /// Whether the launch has no excitation in this plane beyond the paper's (no transverse
    /// thrust, no arm, the thrust along the rail, a straight rail, no crosswind): then every
    /// [`Excitation`] is zero.
    #[inline(always)]
    pub fn quiet(&self) -> bool {
        let dv = &self.derived;
        dv.thrust_sin == 0.0
            && dv.arm == 0.0
            && self.params.thrust_direction == ThrustDirection::Rail
            && self.surface.is_flat()
            && self.plane.wind == 0.0
    }

    /// Whether the launch is [`Launch::quiet`] and its vehicle keeps its mass: then the loads
    /// are the per-phase constants.
    #[inline(always)]
    pub fn steady(&self) -> bool {
        self.quiet() && self.burn.is_none()
    }

    /// Whether the thrust acts along the vehicle's axis, so that its normal component follows
    /// the pitch (docs/model.md, "Thrust along the body").
    #[inline(always)]
    pub fn body_thrust(&self) -> bool {
        self.params.thrust_direction == ThrustDirection::Body
    }

    /// The running surface at x: r, r′, r″ (every irregularity of the launch summed).
    #[inline(always)]
    pub fn rail(&self, x: f64) -> (f64, f64, f64) {
        self.surface.at(x)
    }

    /// The thrust P(t), N: the paper's ramp to P_max over t_b or a motor's curve, times
    /// thrust_scale (0 at constant speed).
    pub fn thrust(&self, t: f64) -> f64 {
        let p = &self.params;
        p.thrust_scale
            * match &self.options.drive {
                Drive::Speed(_) => 0.0,
                Drive::Motor(curve) => curve.at(t),
                Drive::Thrust if p.t_b > 0.0 && t < p.t_b => p.p_max * t.max(0.0) / p.t_b,
                Drive::Thrust => p.p_max,
            }
    }

    /// The excitation at time t in `phase`: zero for a quiet launch, checked inline so that
    /// the paper's model pays nothing for it.
    #[inline(always)]
    pub fn excitation(&self, phase: Phase, t: f64) -> Excitation {
        if self.quiet() {
            Excitation::default()
        } else {
            self.excitation_at(phase, t)
        }
    }

    /// The excitation at time t of a launch that has one (kept out of line: it is big, and the
    /// step loop it is called from must stay small).
    #[inline(never)]
    fn excitation_at(&self, phase: Phase, t: f64) -> Excitation {
        self.excitation_in(phase, t, &self.kinematics.at(t))
    }

    /// The excitation at time t of a launch that has one, the vehicle's state `st` there given:
    /// [`Launch::excitation_lanes`] in every lane, so an instant has the bits a batch gives it.
    #[inline(never)]
    pub fn excitation_in(&self, phase: Phase, t: f64, st: &super::State) -> Excitation {
        let l = Lanes::splat;
        self.excitation_lanes::<Lanes>(phase, [t; LANES], [l(st.z), l(st.zd), l(st.zdd)])
            .store()
            .get(0)
    }

    /// The pitch θ̄ = (y_F − y_R)/d at time t of shoes on rail motion `s`, riding the running
    /// surface (y = u + r): what the thrust along the body sees at the two-shoe phase's start.
    pub fn pitch_of(&self, s: &super::ShoeMotion, t: f64) -> f64 {
        let x = self.excitation(Phase::TwoShoe, t);
        let (ur, uf) = (s.u[0] + x.rail[0].r, s.u[1] + x.rail[1].r);
        (uf - ur) / self.params.d
    }

    /// What a pitch θ̄ adds to the load weights of `phase` under excitation `x` per radian, when
    /// the thrust is along the body: the normal thrust P cos δ θ̄ enters as a transverse force.
    /// The vehicle's constants are `dv` (see [`Launch::derived_at`]).
    pub fn pitch_loads(&self, phase: Phase, x: &Excitation, dv: &Derived) -> [f64; 2] {
        lane0(self.pitch_loads_lanes::<Lanes>(phase, &ExcitationLanes::splat(x), &dv.splat()))
    }

    /// [`Launch::pitch_loads`] of [`LANES`] instants at once.
    #[inline(always)]
    pub fn pitch_loads_lanes<V: Vector>(
        &self,
        phase: Phase,
        x: &ExcitationLanes<V>,
        dv: &Derived<V>,
    ) -> [V; 2] {
        let s = V::splat;
        let f = x.thrust_normal / dv.m;
        match phase {
            Phase::TwoShoe => [(dv.rho_m * dv.r2) * f, (dv.rho_m * dv.r1) * f],
            Phase::TipOff => [dv.rho_m_star * f, s(0.0)],
        }
    }

    /// The excitation at [`LANES`] instants t of `phase` at once, the vehicle's state there
    /// (ζ, ζ̇, ζ̈) given, on vectors `V`: f_T = P sin δ (and P cos δ per radian of pitch along
    /// the body), M_T = P e, the crosswind's F_j and F_j x_cp, and the running surface under the shoes on the rail with its exact
    /// total derivatives along them (ṙ = ζ̇ r′, r̈ = ζ̈ r′ + ζ̇² r″). In the tip-off phase the
    /// front shoe has left the rail: nothing reads a surface under it, and it has none.
    #[inline(always)]
    pub fn excitation_lanes<V: Vector>(
        &self,
        phase: Phase,
        t: [f64; LANES],
        [z, zd, zdd]: [V; 3],
    ) -> ExcitationLanes<V> {
        let (p, s) = (&self.params, V::splat);
        // A plain loop: array::map with this closure was left out of line.
        let mut thrust = [0.0; LANES];
        for (p, &t) in thrust.iter_mut().zip(&t) {
            *p = self.thrust(t);
        }
        let thrust = V::from_array(thrust);
        let mut x = ExcitationLanes {
            force: thrust * s(self.derived.thrust_sin),
            moment: thrust * s(self.derived.arm),
            thrust_normal: if self.body_thrust() {
                thrust * s(self.derived.thrust_cos)
            } else {
                V::zero()
            },
            ..ExcitationLanes::zero()
        };
        if self.plane.wind != 0.0 {
            // The crosswind's normal force at the centre of pressure: a force and a moment
            // that follow the airspeed, hence ζ̇.
            let wind = s(self.plane.wind) * self.wind.airspeed_lanes(zd);
            x.force += wind;
            x.moment += wind * s(self.wind.cp);
        }
        if !self.surface.is_flat() {
            let on = match phase {
                Phase::TwoShoe => 2,
                Phase::TipOff => 1,
            };
            for (shoe, offset) in [0.0, p.d].into_iter().enumerate().take(on) {
                let [r, r1, r2] = self
                    .surface
                    .at_lanes::<V>(*(z + s(offset)).store().as_array());
                x.r[shoe] = r;
                x.rd[shoe] = zd * r1;
                x.rdd[shoe] = zdd * r1 + zd * zd * r2;
            }
        }
        x
    }

    /// The beam's generalized load weights of `phase` under excitation `x`, the vehicle's
    /// constants `dv` given (see [`Launch::derived_at`]): Q = w₀ s_R + w₁ s_F. They are the
    /// weight's per-phase constants plus what the excitation adds (docs/model.md, "Launch
    /// imperfections"), in that order, so a zero excitation leaves their bits alone.
    pub fn loads(&self, phase: Phase, x: &Excitation, dv: &Derived) -> [f64; 2] {
        lane0(self.loads_lanes::<Lanes>(phase, &ExcitationLanes::splat(x), &dv.splat()))
    }

    /// [`Launch::loads`] of [`LANES`] instants at once.
    #[inline(always)]
    pub fn loads_lanes<V: Vector>(
        &self,
        phase: Phase,
        x: &ExcitationLanes<V>,
        dv: &Derived<V>,
    ) -> [V; 2] {
        let s = V::splat;
        let (b, base) = dv.coupling(phase, s(0.0));
        let d = self.params.d;
        let f = x.force / dv.m;
        let [rr, rf] = x.rdd;
        match phase {
            Phase::TwoShoe => {
                let mt = x.moment / (dv.m * s(d));
                [
                    base[0] + dv.rho_m * (dv.r2 * f - mt) - (b[0][0] * rr + b[0][1] * rf),
                    base[1] + dv.rho_m * (dv.r1 * f + mt) - (b[1][0] * rr + b[1][1] * rf),
                ]
            }
            Phase::TipOff => {
                let k = s(2.0 / (self.params.rho_a * self.params.l)) * dv.r1;
                let mt = k * x.moment / (dv.j2 * s(d));
                [base[0] + dv.rho_m_star * f - mt - b[0][0] * rr, s(0.0)]
            }
        }
    }
}

/// The excitation at [`LANES`] instants, each field a group of them: how a batch of steps
/// computes and keeps it.
#[derive(Debug, Clone, Copy, Default)]
pub struct ExcitationLanes<V = Lanes> {
    /// f_T, N.
    pub force: V,
    /// M_T, N·m.
    pub moment: V,
    /// P cos δ along the body, N/rad (else 0).
    pub thrust_normal: V,
    /// r, ṙ and r̈ under the rear (0) and front (1) shoe.
    pub r: [V; 2],
    pub rd: [V; 2],
    pub rdd: [V; 2],
}

impl<V: Vector> ExcitationLanes<V> {
    /// Every field zero.
    #[inline(always)]
    pub fn zero() -> Self {
        let z = V::zero();
        ExcitationLanes {
            force: z,
            moment: z,
            thrust_normal: z,
            r: [z; 2],
            rd: [z; 2],
            rdd: [z; 2],
        }
    }

    /// The groups as stored.
    #[inline(always)]
    pub fn store(self) -> ExcitationLanes<Lanes> {
        let mut out = ExcitationLanes::default();
        self.put(&mut out);
        out
    }

    /// Stores the groups in `dst` (directly, field by field: see [`Vector::put`]).
    #[inline(always)]
    pub fn put(self, dst: &mut ExcitationLanes<Lanes>) {
        self.force.put(&mut dst.force);
        self.moment.put(&mut dst.moment);
        self.thrust_normal.put(&mut dst.thrust_normal);
        for k in 0..2 {
            self.r[k].put(&mut dst.r[k]);
            self.rd[k].put(&mut dst.rd[k]);
            self.rdd[k].put(&mut dst.rdd[k]);
        }
    }
}

impl ExcitationLanes<Lanes> {
    /// `x` in every lane.
    pub fn splat(x: &Excitation) -> Self {
        let (l, [rr, rf]) = (Lanes::splat, x.rail);
        ExcitationLanes {
            force: l(x.force),
            moment: l(x.moment),
            thrust_normal: l(x.thrust_normal),
            r: [l(rr.r), l(rf.r)],
            rd: [l(rr.rd), l(rf.rd)],
            rdd: [l(rr.rdd), l(rf.rdd)],
        }
    }

    /// The excitation in lane `l`.
    #[inline(always)]
    pub fn get(&self, l: usize) -> Excitation {
        let at = |v: &Lanes| v.as_array()[l];
        let rail = |k: usize| RailOffset {
            r: at(&self.r[k]),
            rd: at(&self.rd[k]),
            rdd: at(&self.rdd[k]),
        };
        Excitation {
            force: at(&self.force),
            moment: at(&self.moment),
            thrust_normal: at(&self.thrust_normal),
            rail: [rail(0), rail(1)],
        }
    }
}
