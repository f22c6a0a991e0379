//! The prescribed, time-varying loads of a launch: what the thrust and the running surface do at
//! an instant, none of which depends on the guideway's state. The step reads them from its
//! prescribed motion ([`crate::solver::StepMotion`]), the vehicle's response from the sample's,
//! and the dense reference from here, so a new load (a thrust curve, a rail irregularity) is a
//! change to [`Launch::excitation`] and its physics alone. A launch without any ([`Launch::steady`])
//! skips them: its steps cost and compute what they did before the record existed.
//!
//! Signs (docs/model.md): transverse forces and offsets are positive towards the rail (the direction
//! of gravity's normal component), moments positive nose-down.

use super::{Drive, Launch, Phase};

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
    /// Whether the launch has no excitation beyond the paper's (aligned thrust, straight rail):
    /// then every [`Excitation`] is zero and the loads are the per-phase constants.
    #[inline(always)]
    pub fn steady(&self) -> bool {
        let p = &self.params;
        p.thrust_angle == 0.0
            && p.thrust_arm == 0.0
            && p.thrust_direction == 0
            && self.surface.is_flat()
    }

    /// Whether the thrust acts along the vehicle's axis, so that its normal component follows
    /// the pitch (docs/model.md, "Thrust along the body").
    #[inline(always)]
    pub fn body_thrust(&self) -> bool {
        self.params.thrust_direction == 1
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

    /// The excitation at time t: zero for a steady launch, checked inline so that the paper's
    /// model pays nothing for it.
    #[inline(always)]
    pub fn excitation(&self, t: f64) -> Excitation {
        if self.steady() {
            Excitation::default()
        } else {
            self.excitation_at(t)
        }
    }

    /// The excitation at time t of a launch that has one (kept out of line: it is big, and the
    /// step loop it is called from must stay small).
    #[inline(never)]
    fn excitation_at(&self, t: f64) -> Excitation {
        self.excitation_in(t, &self.kinematics.at(t))
    }

    /// The excitation at time t of a launch that has one, the vehicle's state `st` there given
    /// (a batch of steps has it already).
    #[inline(never)]
    pub fn excitation_in(&self, t: f64, st: &super::State) -> Excitation {
        let p = &self.params;
        let thrust = self.thrust(t);
        // The shoes ride the running surface: its exact total derivatives along them.
        let under = |x: f64| {
            let (r, r1, r2) = self.rail(x);
            RailOffset {
                r,
                rd: st.zd * r1,
                rdd: st.zdd * r1 + st.zd * st.zd * r2,
            }
        };
        let rail = if self.surface.is_flat() {
            [RailOffset::default(); 2]
        } else {
            [under(st.z), under(st.z + p.d)]
        };
        self.record(thrust, rail)
    }

    /// The record of a thrust P and the running surface under the shoes: f_T = P sin δ (and
    /// P cos δ per radian of pitch along the body), M_T = P e.
    #[inline(always)]
    fn record(&self, thrust: f64, rail: [RailOffset; 2]) -> Excitation {
        Excitation {
            force: thrust * self.derived.thrust_sin,
            moment: thrust * self.params.thrust_arm,
            thrust_normal: if self.body_thrust() {
                thrust * self.derived.thrust_cos
            } else {
                0.0
            },
            rail,
        }
    }

    /// The pitch θ̄ = (y_F − y_R)/d at time t of shoes on rail motion `s`, riding the running
    /// surface (y = u + r): what the thrust along the body sees at a phase's start.
    pub fn pitch_of(&self, s: &super::ShoeMotion, t: f64) -> f64 {
        let x = self.excitation(t);
        let (ur, uf) = (s.u[0] + x.rail[0].r, s.u[1] + x.rail[1].r);
        (uf - ur) / self.params.d
    }

    /// What a pitch θ̄ adds to the load weights of `phase` under excitation `x` per radian, when
    /// the thrust is along the body: the normal thrust P cos δ θ̄ enters as a transverse force.
    #[inline]
    pub fn pitch_loads(&self, phase: Phase, x: &Excitation) -> [f64; 2] {
        let dv = &self.derived;
        let f = x.thrust_normal / self.params.m;
        match phase {
            Phase::TwoShoe => [dv.rho_m * dv.r2 * f, dv.rho_m * dv.r1 * f],
            Phase::TipOff => [dv.rho_m_star * f, 0.0],
        }
    }

    /// [`Launch::excitation_in`] at [`super::LANES`] times at once, the running surface on
    /// vectors `V`, with the same bits.
    #[inline(always)]
    pub fn excitation_lanes<V: super::Vector>(
        &self,
        t: [f64; super::LANES],
        st: [super::State; super::LANES],
    ) -> [Excitation; super::LANES] {
        let p = &self.params;
        // Plain loops over the lanes: closures through array::from_fn were left out of line.
        let mut rail = [[RailOffset::default(); 2]; super::LANES];
        if !self.surface.is_flat() {
            for (shoe, offset) in [0.0, p.d].into_iter().enumerate() {
                let mut x = [0.0; super::LANES];
                for (x, s) in x.iter_mut().zip(&st) {
                    *x = s.z + offset;
                }
                let [r, r1, r2] = self.surface.at_lanes::<V>(x);
                for l in 0..super::LANES {
                    rail[l][shoe] = RailOffset {
                        r: r[l],
                        rd: st[l].zd * r1[l],
                        rdd: st[l].zdd * r1[l] + st[l].zd * st[l].zd * r2[l],
                    };
                }
            }
        }
        let mut out = [Excitation::NONE; super::LANES];
        for l in 0..super::LANES {
            out[l] = self.record(self.thrust(t[l]), rail[l]);
        }
        out
    }

    /// The beam's generalized load weights of `phase` under excitation `x`: Q = w₀ s_R + w₁ s_F.
    /// They are the weight's per-phase constants plus what the excitation adds (docs/model.md,
    /// "Launch imperfections"), in that order, so a zero excitation leaves their bits alone.
    #[inline]
    pub fn loads(&self, phase: Phase, x: &Excitation) -> [f64; 2] {
        let (b, base) = self.coupling(phase);
        let dv = &self.derived;
        let (m, d) = (self.params.m, self.params.d);
        let f = x.force / m;
        let [rr, rf] = [x.rail[0].rdd, x.rail[1].rdd];
        match phase {
            Phase::TwoShoe => {
                let mt = x.moment / (m * d);
                [
                    base[0] + dv.rho_m * (dv.r2 * f - mt) - (b[0][0] * rr + b[0][1] * rf),
                    base[1] + dv.rho_m * (dv.r1 * f + mt) - (b[1][0] * rr + b[1][1] * rf),
                ]
            }
            Phase::TipOff => {
                let mt = 2.0 / (self.params.rho_a * self.params.l) * dv.r1 * x.moment / (dv.j2 * d);
                [base[0] + dv.rho_m_star * f - mt - b[0][0] * rr, 0.0]
            }
        }
    }
}
