//! The physics of Chou, Cheng & Huang (2013), with nothing about time stepping, files or
//! terminals in it: parameters, mode shapes, the moving-load operators of eqs. (11)–(24) in their
//! structured form (diagonal plus rank two), and what the shoes and the vehicle feel.
//!
//! Every operator of the paper is `diag + U B Wᵀ` with U, W of two columns (one shoe per
//! column); keeping it in that form, instead of assembling N×N matrices, is what lets a time
//! step cost O(N).

mod burn;
mod excitation;
mod lanes;
mod modes;
pub mod motion;
mod name;
mod params;
mod plane;
mod rail;
mod rocket;
mod table;
mod thrust;
mod trig;
mod vehicle;

pub use burn::{Burn, MassState, exhaust_velocity};
pub use excitation::{Excitation, ExcitationLanes, RailOffset};
pub use lanes::Arith;
use lanes::lane0;
#[cfg(target_arch = "x86_64")]
pub(crate) use lanes::{Avx, avx2_fma};
pub use modes::{
    LANES, Lanes, ModeGroup, Modes, Residual, ShapeGroup, ShoeShapes, Vector, Walk, near, turn,
};
pub use motion::{Drive, Kinematics, State};
pub use name::{ParamRef, unknown_parameter};
pub use params::{
    Bound, Depletion, Follows, Kind, MAX_MODES, MAX_STEPS, PARAMS, ParamDef, ParamError, Params,
    SelfWeight, ThrustDirection, param, param_list, param_names, suggest,
};
pub use plane::{Axis, Plane, Wind, quarter_sin_cos};
pub use rail::{Components, MeasuredRail, Surface};
pub use thrust::{MotorReport, ThrustCurve};
pub use vehicle::{Derived, Sample, ShoeMotion, Tracker, Vehicle};

use serde::{Deserialize, Serialize};

/// Which reading of the paper a run follows (docs/model.md, "two conventions"). Design work
/// defaults to `Consistent`, the one an independent finite-element model agrees with
/// (tests/fe_reference.rs); `Paper` reproduces the paper's printed numbers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Conventions {
    /// The paper's eqs. (1)–(39) as printed: no hold-down, shoes leave at x = L − zeta_R,
    /// partial-derivative rates, tip-off pitch from eqs. (36)–(37). Reproduces t_F, t_R.
    Paper,
    /// The physically consistent variant: hold-down until thrust exceeds weight, shoes leave at
    /// x = L, the ζ̈·u′ term in the shoe accelerations, total-derivative rates, and the tip-off
    /// pitch integrated from θ̈*.
    #[default]
    Consistent,
}

impl std::str::FromStr for Conventions {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "paper" => Ok(Conventions::Paper),
            "consistent" => Ok(Conventions::Consistent),
            _ => Err(format!(
                "unknown conventions `{s}`; valid: paper, consistent"
            )),
        }
    }
}

impl std::fmt::Display for Conventions {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Conventions::Paper => "paper",
            Conventions::Consistent => "consistent",
        })
    }
}

/// The guideway model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Guideway {
    /// Modal Euler–Bernoulli beam with N modes.
    #[default]
    Elastic,
    /// Y ≡ 0: the rigid-guideway comparison model of Yao & Zhang.
    Rigid,
}

/// The two phases of a launch.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Phase {
    /// Both shoes on the rail, 0 ≤ t ≤ t_F.
    TwoShoe,
    /// Front shoe off, rear shoe on, t_F < t ≤ t_R.
    TipOff,
}

impl Phase {
    /// The name used in time-history files.
    pub fn name(self) -> &'static str {
        match self {
            Phase::TwoShoe => "two_shoe",
            Phase::TipOff => "tip_off",
        }
    }
}

/// How a run is set up besides its parameters.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Options {
    /// Paper or consistent reading.
    pub conventions: Conventions,
    /// Thrust or constant speed.
    pub drive: Drive,
    /// Elastic or rigid guideway.
    pub guideway: Guideway,
    /// A measured running surface, added to the parameters' irregularities.
    pub rail_profile: Option<std::sync::Arc<MeasuredRail>>,
}

/// One fully resolved launch in one bending plane: parameters, motion, exit times (shared by
/// both planes), and this plane's modes, derived constants, loads and running surface.
///
/// Each plane is the paper's planar model (docs/model.md, "Two planes"), so a plane is a
/// `Launch`: the one [`Launch::new`] returns is plane n (pitch), and carries plane t (yaw) in
/// [`Launch::lateral`] when anything acts in it. Plane t is built from the same motion and event
/// times, so the two planes' steps and samples line up one for one.
#[derive(Debug, Clone)]
pub struct Launch {
    /// The parameters it was built from.
    pub params: Params,
    /// The run options.
    pub options: Options,
    /// Rear-shoe motion along the rail.
    pub kinematics: Kinematics,
    /// Guideway modes (with this plane's stiffness).
    pub modes: Modes,
    /// Constants of eq. (8) and the phases' load factors (with this plane's gravity, inertia and
    /// thrust).
    pub derived: Derived,
    /// Time the front shoe leaves the rail, s.
    pub t_front_off: f64,
    /// Time the rear shoe leaves the rail (tip-off time), s.
    pub t_rear_off: f64,
    /// The rail's running surface in this plane.
    pub surface: Surface,
    /// This plane's share of the inputs.
    pub plane: Plane,
    /// The crosswind (shared; its share in this plane is [`Plane::wind`]).
    pub wind: Wind,
    /// How the propellant burnt changes the vehicle in this plane, when it does (docs/model.md,
    /// "The burning vehicle"); None holds the mass constant, as the paper does.
    pub burn: Option<Burn>,
    /// Plane t, when anything acts in it (gravity with the rail rolled, a lateral misalignment,
    /// a lateral running surface, a crosswind's lateral component); `None` on plane t itself,
    /// and when plane t would stay at rest exactly: then it is not run at all.
    pub lateral: Option<Box<Launch>>,
}

impl Launch {
    /// Validates the parameters against the options and resolves the motion.
    pub fn new(params: &Params, options: Options) -> Result<Self, ParamError> {
        params.validate()?;
        let p = params;
        let weight = p.m * p.g * p.theta_e.sin();
        let axial = p.thrust_scale * p.axial_share();
        match &options.drive {
            Drive::Thrust => {
                if p.p_max * axial <= weight {
                    return Err(ParamError::NoClimb {
                        p_max: p.p_max * p.thrust_scale,
                        weight,
                    });
                }
            }
            Drive::Motor(curve) => {
                if curve.peak() * axial <= weight {
                    return Err(ParamError::MotorTooWeak {
                        motor: curve.name().to_string(),
                        peak: curve.peak() * axial,
                        weight,
                    });
                }
            }
            &Drive::Speed(v) => {
                if !(v.is_finite() && v > 0.0) {
                    return Err(ParamError::OutOfRange {
                        name: "speed",
                        value: v,
                        expected: "a finite speed > 0 m/s".into(),
                    });
                }
            }
        }
        let (front_exit, rear_exit) = match options.conventions {
            Conventions::Paper => (p.zeta_f(), p.zeta_f() + p.d),
            Conventions::Consistent => (p.l - p.d, p.l),
        };
        if front_exit <= p.zeta_r {
            return Err(ParamError::OutOfRange {
                name: "d",
                value: p.d,
                expected: format!(
                    "d < L - 2 zeta_R = {}: in the paper convention the front shoe leaves at \
                     x = L - zeta_R, which it would already have passed at t = 0",
                    p.l - 2.0 * p.zeta_r
                ),
            });
        }
        let exhaust = exhaust_velocity(p, &options.drive);
        let kinematics = match exhaust {
            None => Kinematics::new(p, &options.drive, options.conventions),
            Some(c_e) => {
                burn::check_motor(p, &options.drive, c_e)?;
                Kinematics::burning(p, &options.drive, options.conventions, c_e, rear_exit)
            }
        };
        let spent = |t: Option<f64>| {
            t.map(|t| ParamError::MassSpent {
                t,
                exhaust_velocity: exhaust.unwrap_or(0.0),
                m: p.m,
            })
        };
        let stalls = |target: f64| {
            let t = kinematics.stop_time();
            ParamError::Stalls {
                motor: match &options.drive {
                    Drive::Motor(c) => c.name().to_string(),
                    _ => String::new(),
                },
                t,
                z: kinematics.at(t).z,
                target,
            }
        };
        let t_front_off = kinematics
            .time_to_reach(front_exit)
            .ok_or_else(|| spent(kinematics.spent()).unwrap_or_else(|| stalls(front_exit)))?;
        let t_rear_off = kinematics
            .time_to_reach(rear_exit)
            .ok_or_else(|| spent(kinematics.spent()).unwrap_or_else(|| stalls(rear_exit)))?;
        let steps = t_rear_off / p.dt;
        if steps.is_nan() || steps > MAX_STEPS {
            return Err(ParamError::TooManySteps {
                dt: p.dt,
                steps,
                limit: MAX_STEPS,
            });
        }
        // A phase shorter than dt is taken in one shorter step (the solver lands every phase's
        // last step on its end), so a tiny shoe spacing at speed runs at the default dt.
        if let Some(m) = &options.rail_profile {
            // Every x a shoe visits: from the rear shoe's lowest point (the paper's vehicle may
            // creep back first) to where the front and rear shoes leave.
            let lowest = (0..=400)
                .map(|i| kinematics.at(t_front_off * i as f64 / 400.0).z)
                .fold(p.zeta_r, f64::min);
            let need = (lowest, rear_exit.max(front_exit + p.d));
            let (from, to) = m.span();
            // A profile that ends at L covers the exits, wherever (L − d) + d rounds to.
            let end = rail::ON_THE_ENDS * p.l;
            if from > need.0 + end || to < need.1 - end {
                return Err(ParamError::ProfileShort {
                    name: m.name().to_string(),
                    from,
                    to,
                    need_from: need.0,
                    need_to: need.1,
                });
            }
        }
        let pitch = Plane::of(p, Axis::Pitch);
        let mut launch = Launch {
            params: *p,
            kinematics,
            modes: Modes::new(p),
            derived: Derived::in_plane(p, &pitch),
            t_front_off,
            t_rear_off,
            surface: Surface::in_plane(p, &pitch, options.rail_profile.clone()),
            burn: exhaust.map(|c_e| Burn::new(p, c_e, pitch.inertia)),
            plane: pitch,
            wind: Wind::of(p),
            options,
            lateral: None,
        };
        launch.check_burn()?;
        let yaw = Plane::of(p, Axis::Yaw);
        let surface = Surface::in_plane(p, &yaw, launch.options.rail_profile.clone());
        let quiet = yaw.gbar == 0.0
            && yaw.thrust_sin == 0.0
            && yaw.arm == 0.0
            && yaw.wind == 0.0
            && surface.is_flat();
        if !quiet {
            launch.lateral = Some(Box::new(Launch {
                params: *p,
                options: launch.options.clone(),
                kinematics: launch.kinematics.clone(),
                modes: Modes::with_rigidity(p, yaw.ei),
                derived: Derived::in_plane(p, &yaw),
                t_front_off,
                t_rear_off,
                surface,
                burn: exhaust.map(|c_e| Burn::new(p, c_e, yaw.inertia)),
                plane: yaw,
                wind: launch.wind,
                lateral: None,
            }));
        }
        if let Some(yaw) = &launch.lateral {
            yaw.check_burn()?;
        }
        Ok(launch)
    }

    /// Plane n and, when it runs, plane t.
    pub fn planes(&self) -> impl Iterator<Item = &Launch> {
        std::iter::once(self).chain(self.lateral.as_deref())
    }

    /// The crosswind's normal force on the vehicle in this plane at speed ζ̇ along the rail,
    /// F_j = ½ ρ S C_Nα |V_air| W_j, N (it acts at the centre of pressure).
    pub fn wind_force(&self, zd: f64) -> f64 {
        self.plane.wind * self.wind.airspeed(zd)
    }

    /// The excitation of the static state at t = 0: the wind's load at rest and no thrust
    /// (docs/model.md, "Crosswind"); zero without a wind.
    fn at_rest(&self) -> Excitation {
        let force = self.wind_force(0.0);
        Excitation {
            force,
            moment: force * self.wind.cp,
            ..Excitation::NONE
        }
    }

    /// The load weights of the static state at t = 0 (eq. 16): the vehicle's weight, and the
    /// crosswind's load at rest when there is one; without a wind, eq. (16)'s exactly, whatever
    /// the thrust does at t = 0.
    pub fn static_loads(&self) -> [f64; 2] {
        if self.plane.wind == 0.0 {
            self.coupling(Phase::TwoShoe).1
        } else {
            self.loads(Phase::TwoShoe, &self.at_rest(), &self.derived)
        }
    }

    /// The shoes' contact forces (R0, F0) at rest in this plane, N: m (r2 (ḡ + F/m) − F x_cp/(m
    /// d)) and m (r1 (ḡ + F/m) + F x_cp/(m d)) with F the wind's load at rest. Their signs are
    /// what a force reversal (a pull-off) is measured against.
    pub fn static_forces(&self) -> [f64; 2] {
        let (dv, p) = (&self.derived, &self.params);
        let x = self.at_rest();
        let g = dv.gbar + x.force / p.m;
        let mt = x.moment / (p.m * p.d);
        [p.m * (dv.r2 * g - mt), p.m * (dv.r1 * g + mt)]
    }

    /// 1 when the shoe accelerations carry the ζ̈·u′ term (consistent), else 0.
    fn kappa(&self) -> f64 {
        match self.options.conventions {
            Conventions::Paper => 0.0,
            Conventions::Consistent => 1.0,
        }
    }

    /// The shoe coupling B and the load weights of `phase` at t = 0 (see [`Operators`]; a
    /// vehicle that burns has them at every instant from [`Launch::derived_at`]).
    #[inline(always)]
    pub fn coupling(&self, phase: Phase) -> ([[f64; 2]; 2], [f64; 2]) {
        self.derived.coupling(phase, 0.0)
    }
}

/// The moving-load operators at one instant, in structured form. With s_c, kc_c the shapes
/// and slopes under shoe c (0 rear, 1 front):
///
/// - M = I + U B Uᵀ with U = [s_0 s_1];
/// - C = diag(2ξω) + U B Vᵀ with V_c = `coriolis` · kc_c (the 2ζ̇φ′ of eq. 14);
/// - K = diag(ω²) + U B Gᵀ with G_c = −`centripetal` · k² ⊙ s_c + `slope` · kc_c (eq. 15; the
///   slope term is the consistent convention's ζ̈φ′);
/// - Q = `load`₀ s_0 + `load`₁ s_1 (eqs. 12, 21).
#[derive(Debug, Clone)]
pub struct Operators {
    /// Shapes and slopes under the shoes.
    pub shapes: ShoeShapes,
    /// 2ζ̇, m/s.
    pub coriolis: f64,
    /// ζ̇², m²/s².
    pub centripetal: f64,
    /// κ ζ̈ (κ = 1 consistent, 0 paper), m/s².
    pub slope: f64,
    /// ρ_M A (two-shoe) or ρ_M* diag(1, 0) (tip-off).
    pub b: [[f64; 2]; 2],
    /// Load weights per shoe: ρ_F (r2, r1), or (ρ_F*, 0) in tip-off.
    pub load: [f64; 2],
}

impl Operators {
    /// Workspace for N modes.
    pub fn new(n: usize) -> Self {
        Operators {
            shapes: ShoeShapes::new(n),
            coriolis: 0.0,
            centripetal: 0.0,
            slope: 0.0,
            b: [[0.0; 2]; 2],
            load: [0.0; 2],
        }
    }

    /// Evaluates the operators of `phase` with the vehicle in state `st`, its constants `dv`
    /// (see [`Launch::derived_at`]) and the beam's load weights `load` (see [`Launch::loads`]).
    pub fn fill(&mut self, launch: &Launch, dv: &Derived, phase: Phase, st: State, load: [f64; 2]) {
        launch.modes.shapes_pair(st.z, &mut self.shapes);
        self.coriolis = 2.0 * st.zd;
        self.centripetal = st.zd * st.zd;
        self.slope = launch.kappa() * st.zdd;
        self.b = dv.coupling(phase, 0.0).0;
        self.load = load;
    }

    /// The generalized load Q of mode i.
    pub fn q(&self, i: usize) -> f64 {
        self.load[0] * self.shapes.s(0, i) + self.load[1] * self.shapes.s(1, i)
    }
}

/// Modal coordinates, velocities and accelerations of one group of [`LANES`] modes.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ModalGroup {
    /// Y.
    pub y: Lanes,
    /// Ẏ.
    pub v: Lanes,
    /// Ÿ.
    pub a: Lanes,
}

/// The guideway's modal state (Y, Ẏ, Ÿ), mode i in group i / LANES, lane i % LANES; padding
/// modes stay zero.
#[derive(Debug, Clone, PartialEq)]
pub struct ModalState {
    /// The groups.
    pub groups: Vec<ModalGroup>,
}

impl ModalState {
    /// A state at rest for N modes.
    pub fn new(n: usize) -> Self {
        ModalState {
            groups: vec![ModalGroup::default(); n.div_ceil(LANES)],
        }
    }

    /// (Y_i, Ẏ_i, Ÿ_i) of 0-based mode i.
    pub fn get(&self, i: usize) -> (f64, f64, f64) {
        let (g, l) = (&self.groups[i / LANES], i % LANES);
        (g.y.as_array()[l], g.v.as_array()[l], g.a.as_array()[l])
    }

    /// Sets (Y_i, Ẏ_i, Ÿ_i) of mode i.
    pub fn set(&mut self, i: usize, (y, v, a): (f64, f64, f64)) {
        let (g, l) = (&mut self.groups[i / LANES], i % LANES);
        g.y.as_mut_array()[l] = y;
        g.v.as_mut_array()[l] = v;
        g.a.as_mut_array()[l] = a;
    }
}

/// What the projections of the modal state onto the shapes under the shoes are weighted with
/// to give the rail's motion there (the vehicle's state at that instant, as lanes).
#[derive(Debug, Clone, Copy)]
pub struct RailWeights<V> {
    state: State,
    /// 2ζ̇.
    coriolis: V,
    /// ζ̇².
    centripetal: V,
    /// ζ̈ (used by the consistent convention only).
    slope: V,
    /// ζ̇ (for the total derivative of the consistent convention).
    speed: V,
}

impl<V: Vector> RailWeights<V> {
    /// The weights with the vehicle in state `st`.
    #[inline(always)]
    pub fn new(st: State) -> Self {
        RailWeights {
            state: st,
            coriolis: V::splat(2.0 * st.zd),
            centripetal: V::splat(st.zd * st.zd),
            slope: V::splat(st.zdd),
            speed: V::splat(st.zd),
        }
    }
}

/// Lane by lane sums of a projection onto the shoes.
#[derive(Debug, Clone, Copy)]
pub struct RailSums<V> {
    /// Per shoe (0 rear, 1 front): deflection φ·Y, its rate φ·Ẏ (+ ζ̇ φ′·Y), and the transverse
    /// acceleration φ·Ÿ + 2ζ̇ φ′·Ẏ + ζ̇² φ″·Y (+ ζ̈ φ′·Y).
    pub shoe: [[V; 3]; 2],
    /// Σ φ_i(x_a) φ_i(x_b)/k_i² for the pairs (rear, rear), (rear, front), (front, front), which
    /// give [`Residual`] its retained sums; formed in the consistent convention only.
    pub residual: [V; 3],
}

impl<V: Vector> RailSums<V> {
    /// All sums zero.
    #[inline(always)]
    pub fn zero() -> Self {
        RailSums {
            shoe: [[V::zero(); 3]; 2],
            residual: [V::zero(); 3],
        }
    }
}

/// Adds one group of modes (Y, Ẏ, Ÿ as `y`, `v`, `a`) to [`RailSums`], given sin and cos of
/// k_i x under each shoe. `FRONT`: the front shoe is on the rail (else only the rear shoe's
/// sums are formed); `CONSISTENT`: total-derivative rates and the ζ̈ φ′ term.
#[inline(always)]
pub fn project_group<V: Vector, const FRONT: bool, const CONSISTENT: bool>(
    acc: &mut RailSums<V>,
    [y, v, a]: [V; 3],
    g: &ModeGroup,
    shoes: [(V, V); 2],
    w: &RailWeights<V>,
) {
    // φ″ = −k² φ and φ′ = k cos: the k's go into the per-group factors.
    let (k, k2) = (V::load(&g.k), V::load(&g.k2));
    let flat = a - w.centripetal * k2 * y;
    let turn = if CONSISTENT {
        k * (w.coriolis * v + w.slope * y)
    } else {
        k * (w.coriolis * v)
    };
    let carried = w.speed * k * y;
    if CONSISTENT {
        // cos(k(x_a + x_b)) = cos(k(x_b − x_a)) − 2 s_a s_b, and x_b − x_a is 0 or d: only
        // Σ s_a s_b/k² varies (see Residual::flex).
        let [(sr, _), (sf, _)] = shoes;
        let r = &mut acc.residual;
        let wr = V::load(&g.ik2) * sr;
        r[0] = wr.mul_add(sr, r[0]);
        if FRONT {
            r[1] = wr.mul_add(sf, r[1]);
            r[2] = (V::load(&g.ik2) * sf).mul_add(sf, r[2]);
        }
    }
    for (acc, (s, c)) in acc
        .shoe
        .iter_mut()
        .zip(shoes)
        .take(if FRONT { 2 } else { 1 })
    {
        acc[0] += s * y;
        acc[1] += if CONSISTENT {
            s * v + c * carried
        } else {
            s * v
        };
        acc[2] += s * flat + c * turn;
    }
}

/// The rail's motion under the shoes from finished [`RailSums`]; in the consistent convention,
/// with the truncated modes' quasi-static share of the accelerations (see [`Residual`]).
#[inline(always)]
pub fn finish_rail<V: Vector, const FRONT: bool, const CONSISTENT: bool>(
    acc: &RailSums<V>,
    w: &RailWeights<V>,
    residual: &Residual,
) -> ShoeMotion {
    let [[u0, du0, a0], [u1, du1, a1]] = acc.shoe;
    let [u0, du0, a0, u1] = V::sum4([u0, du0, a0, u1]);
    let [r0, r1, r2] = acc.residual;
    let [du1, a1, r0, r1] = V::sum4([du1, a1, r0, r1]);
    let flex = if !CONSISTENT {
        [0.0; 3]
    } else if FRONT {
        residual.flex(w.state.z, w.state.zd, [r0, r1, r2.sum()])
    } else {
        [residual.flex_rear(w.state.z, w.state.zd, r0), 0.0, 0.0]
    };
    ShoeMotion {
        state: w.state,
        u: [u0, u1],
        du: [du0, du1],
        acc: [a0, a1],
        flex,
    }
}

impl Launch {
    /// The rail's motion under both shoes at time t with the guideway in modal state `state`.
    pub fn rail_motion(&self, state: &ModalState, t: f64) -> ShoeMotion {
        match self.options.conventions {
            Conventions::Paper => self.rail_motion_in::<false>(state, t),
            Conventions::Consistent => self.rail_motion_in::<true>(state, t),
        }
    }

    fn rail_motion_in<const CONSISTENT: bool>(&self, state: &ModalState, t: f64) -> ShoeMotion {
        let st = self.kinematics.at(t);
        let w = RailWeights::new(st);
        let mut walk = Walk::<Lanes>::new(self.modes.sin_cos(st.z));
        let mut acc = RailSums::zero();
        for (m, g) in state.groups.iter().zip(&self.modes.groups) {
            let rear = walk.advance();
            let shoes = [rear, g.ahead(rear)];
            project_group::<_, true, CONSISTENT>(&mut acc, [m.y, m.v, m.a], g, shoes, &w);
        }
        finish_rail::<_, true, CONSISTENT>(&acc, &w, &self.modes.residual)
    }

    /// The rail under the shoes of a rigid guideway: it never moves.
    #[inline(always)]
    pub fn rigid_shoe_motion(&self, t: f64) -> ShoeMotion {
        ShoeMotion {
            state: self.kinematics.at(t),
            ..ShoeMotion::default()
        }
    }
}
