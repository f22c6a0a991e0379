//! An independent reference for the launch: a finite-element guideway (Hermite cubic beam
//! elements, consistent mass, modal damping ξ in the FE model's own modes), the vehicle's shoes as
//! moving constraints on the deflected rail with total-derivative kinematics (ÿ = N q̈ + 2ẋ N′ q̇ +
//! ẋ² N″ q + ẍ N′ q), Newton–Euler for the rigid vehicle, and the tip-off phase pivoting on the
//! rear shoe — integrated with a fine classical Runge–Kutta step. Each bending plane (pitch, yaw)
//! is a beam of its own, with its own gravity, loads and running surface written out from the
//! frame of docs/model.md ("Two planes"), and the two rates are combined sample by sample. A
//! vehicle that burns its propellant is, at every instant the integrator asks for, the one that
//! the impulse delivered so far leaves (its mass, CG and inertia from the thrust data and
//! docs/model.md's formulas, in tests/common/burn.rs). None of the paper's modal matrices
//! (eqs. 12–24) or the engine's operators, integrator or vehicle formulas is used; only the
//! prescribed motion ζ(t) and its exit times, which do not depend on the guideway, are taken
//! from the engine (tests/burn.rs checks the rocket equation's against a reference of its own). It is the test that would catch a missing physical
//! term, which a dense reference of the same equations cannot.

mod common;

use common::burn::{Thrust, vehicle_at};
use common::{Motion, NewtonEuler, rk4};
use nalgebra::{DMatrix, DVector};
use std::sync::Arc;
use tipoff::model::{
    Conventions, Depletion, Drive, Excitation, Launch, Options, Params, ThrustDirection,
};

/// A simply supported beam of `ne` Hermite elements: mass, damping and stiffness over the free
/// DOFs (w and w′ at every node, w fixed at both ends).
struct Beam {
    ne: usize,
    he: f64,
    /// Global DOF 2j is w at node j, 2j + 1 is w′; `free[g]` is its index among the unknowns.
    free: Vec<Option<usize>>,
    m_inv: DMatrix<f64>,
    c: DMatrix<f64>,
    k: DMatrix<f64>,
    omega_max: f64,
}

impl Beam {
    fn new(p: &Params, ne: usize) -> Beam {
        let he = p.l / ne as f64;
        let nd = 2 * (ne + 1);
        let mut free = vec![None; nd];
        let mut n = 0;
        for (g, f) in free.iter_mut().enumerate() {
            if g != 0 && g != 2 * ne {
                *f = Some(n);
                n += 1;
            }
        }
        let h = he;
        let me = DMatrix::from_row_slice(
            4,
            4,
            &[
                156.0,
                22.0 * h,
                54.0,
                -13.0 * h, //
                22.0 * h,
                4.0 * h * h,
                13.0 * h,
                -3.0 * h * h, //
                54.0,
                13.0 * h,
                156.0,
                -22.0 * h, //
                -13.0 * h,
                -3.0 * h * h,
                -22.0 * h,
                4.0 * h * h,
            ],
        ) * (p.rho_a * h / 420.0);
        let ke = DMatrix::from_row_slice(
            4,
            4,
            &[
                12.0,
                6.0 * h,
                -12.0,
                6.0 * h, //
                6.0 * h,
                4.0 * h * h,
                -6.0 * h,
                2.0 * h * h, //
                -12.0,
                -6.0 * h,
                12.0,
                -6.0 * h, //
                6.0 * h,
                2.0 * h * h,
                -6.0 * h,
                4.0 * h * h,
            ],
        ) * (p.ei / (h * h * h));
        let (mut m, mut k) = (DMatrix::<f64>::zeros(n, n), DMatrix::<f64>::zeros(n, n));
        for e in 0..ne {
            for a in 0..4 {
                for b in 0..4 {
                    if let (Some(i), Some(j)) = (free[2 * e + a], free[2 * e + b]) {
                        m[(i, j)] += me[(a, b)];
                        k[(i, j)] += ke[(a, b)];
                    }
                }
            }
        }
        // The FE model's own modes: K φ = ω² M φ through M = L Lᵀ, mass-normalised Φ = L⁻ᵀ V.
        let chol = m
            .clone()
            .cholesky()
            .expect("the consistent mass is positive definite");
        let l_inv: DMatrix<f64> = chol.l().try_inverse().unwrap();
        let a: DMatrix<f64> = &l_inv * &k * l_inv.transpose();
        let eig = a.symmetric_eigen();
        let phi = l_inv.transpose() * &eig.eigenvectors;
        let omega: Vec<f64> = eig
            .eigenvalues
            .iter()
            .map(|w2| w2.max(0.0).sqrt())
            .collect();
        let damping = DMatrix::from_diagonal(&DVector::from_iterator(
            n,
            omega.iter().map(|w| 2.0 * p.xi * w),
        ));
        let mphi = &m * &phi;
        let c = &mphi * damping * mphi.transpose();
        Beam {
            ne,
            he,
            free,
            m_inv: chol.inverse(),
            c,
            k,
            omega_max: omega.iter().cloned().fold(0.0, f64::max),
        }
    }

    fn dofs(&self) -> usize {
        self.k.nrows()
    }

    /// The deflection's shape functions at x and their first and second x-derivatives, as
    /// (free DOF index, N, N′, N″) for the element holding x.
    fn shape(&self, x: f64) -> Vec<(usize, f64, f64, f64)> {
        let e = ((x / self.he).floor() as usize).min(self.ne - 1);
        let (h, s) = (self.he, (x - e as f64 * self.he) / self.he);
        let n = [
            1.0 - 3.0 * s * s + 2.0 * s.powi(3),
            h * (s - 2.0 * s * s + s.powi(3)),
            3.0 * s * s - 2.0 * s.powi(3),
            h * (-s * s + s.powi(3)),
        ];
        let d1 = [
            (-6.0 * s + 6.0 * s * s) / h,
            1.0 - 4.0 * s + 3.0 * s * s,
            (6.0 * s - 6.0 * s * s) / h,
            -2.0 * s + 3.0 * s * s,
        ];
        let d2 = [
            (-6.0 + 12.0 * s) / (h * h),
            (-4.0 + 6.0 * s) / h,
            (6.0 - 12.0 * s) / (h * h),
            (-2.0 + 6.0 * s) / h,
        ];
        (0..4)
            .filter_map(|a| self.free[2 * e + a].map(|i| (i, n[a], d1[a], d2[a])))
            .collect()
    }
}

/// What the reference reports: max |θ̄̇| over the launch, θ̄̇ at t_R, least rear and front force,
/// and the rate at every sample (for a second plane's to be combined with, sample by sample).
#[derive(Debug, Clone)]
struct Reference {
    max_pitch_rate: f64,
    pitch_rate_at_tipoff: f64,
    min_rear_force: f64,
    min_front_force: f64,
    rates: Vec<f64>,
}

/// One bending plane as the FE model sees it, written out here from the frame of docs/model.md
/// ("Two planes"), not taken from the engine: its stiffness, its inertia, gravity's component,
/// the thrust's transverse share, the thrust line's arm, the wind's component and the running
/// surface.
#[derive(Debug, Clone, Copy)]
struct PlaneInput {
    ei: f64,
    inertia: f64,
    gbar: f64,
    /// The exact transverse share of the thrust at a pitch (or yaw) θ of the vehicle: along the
    /// rail the direction u = cos δ cos δ_t e1 + sin δ cos δ_t n + sin δ_t t; along the body u
    /// turned by θ in this plane's (e1, j).
    lateral: bool,
    arm: f64,
    /// W_vec · j, m/s.
    wind: f64,
    /// A sinusoidal running surface (A, λ, phase).
    rail: (f64, f64, f64),
}

/// The wind seen from the frame: W_vec = W (−cos ψ_w, sin ψ_w, 0) in (down-range, left, up),
/// e1 = (cos θ_E, 0, sin θ_E), n = cos φ e3 + sin φ e2, t = cos φ e2 − sin φ e3.
fn frame(p: &Params) -> ([f64; 3], [f64; 3], [f64; 3], [f64; 3]) {
    let (th, phi, psi, w) = (p.theta_e, p.rail_roll, p.wind_from, p.wind_speed);
    let e1 = [th.cos(), 0.0, th.sin()];
    let e2 = [0.0, -1.0, 0.0];
    let e3 = [th.sin(), 0.0, -th.cos()];
    let n = std::array::from_fn(|i| phi.cos() * e3[i] + phi.sin() * e2[i]);
    let t = std::array::from_fn(|i| phi.cos() * e2[i] - phi.sin() * e3[i]);
    (e1, n, t, [-w * psi.cos(), w * psi.sin(), 0.0])
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

impl PlaneInput {
    /// Plane n (pitch) or plane t (yaw) of `p`.
    fn of(p: &Params, lateral: bool) -> Self {
        let (_, n, t, wv) = frame(p);
        // Gravity (0, 0, −g) on the plane's direction.
        let gbar = -p.g * if lateral { t[2] } else { n[2] };
        if lateral {
            PlaneInput {
                ei: p.ei_lateral.unwrap_or(p.ei),
                inertia: p.j_yaw.unwrap_or(p.j),
                gbar,
                lateral,
                arm: p.thrust_arm_lateral,
                wind: dot(wv, t),
                rail: (
                    p.rail_lateral_amplitude,
                    p.rail_lateral_wavelength,
                    p.rail_lateral_phase,
                ),
            }
        } else {
            PlaneInput {
                ei: p.ei,
                inertia: p.j,
                gbar,
                lateral,
                arm: p.thrust_arm,
                wind: dot(wv, n),
                rail: (p.rail_amplitude, p.rail_wavelength, p.rail_phase),
            }
        }
    }

    /// The thrust's transverse share in this plane with the vehicle turned by `pitch` in it.
    fn thrust_share(&self, p: &Params, pitch: f64) -> f64 {
        let (dn, dt) = (p.thrust_angle, p.thrust_angle_lateral);
        if self.lateral {
            // (e1, t) components (cos δ cos δ_t, sin δ_t), turned by the yaw.
            dt.sin() * pitch.cos() + dn.cos() * dt.cos() * pitch.sin()
        } else {
            (dn + pitch).sin() * dt.cos()
        }
    }

    /// r, r′, r″ of the plane's running surface at x.
    fn surface(&self, x: f64) -> (f64, f64, f64) {
        let (a, lambda, phase) = self.rail;
        let k = std::f64::consts::TAU / lambda;
        let (s, c) = (k * x + phase).sin_cos();
        (a * s, a * k * c, -a * k * k * s)
    }
}

/// The aerodynamic normal force in a plane whose wind component is `w_j`, at speed ζ̇ along
/// the rail: ½ ρ S C_Nα |W_vec − ζ̇ e1| w_j.
fn aero_force(p: &Params, w_j: f64, zd: f64) -> f64 {
    let (e1, _, _, wv) = frame(p);
    let air: [f64; 3] = std::array::from_fn(|i| wv[i] - zd * e1[i]);
    0.5 * p.air_density * p.aero_area * p.aero_cn_alpha * dot(air, air).sqrt() * w_j
}

/// Runs the launch of `p` (consistent convention: its motion and exit times) on `ne` elements,
/// in its pitch plane.
fn run(p: &Params, ne: usize) -> Reference {
    run_plane(p, &PlaneInput::of(p, false), ne, 0.0, &Drive::Thrust, None)
}

/// What a burning vehicle's reference reads: the thrust curve from its data and c_e.
struct Burning {
    thrust: Thrust,
    exhaust_velocity: f64,
}

/// [`run`] in one plane of `p` under `drive`, with steps short enough for a frequency of
/// `omega` too (so that two planes of different stiffness take the same steps); the vehicle
/// burns as `burn` says, when it does.
fn run_plane(
    p: &Params,
    plane: &PlaneInput,
    ne: usize,
    omega: f64,
    drive: &Drive,
    burn: Option<&Burning>,
) -> Reference {
    let launch = Launch::new(
        p,
        Options {
            conventions: Conventions::Consistent,
            drive: drive.clone(),
            ..Options::default()
        },
    )
    .unwrap();
    let beam = Beam::new(&Params { ei: plane.ei, ..*p }, ne);
    // The vehicle at t with this plane's inertia and gravity (NewtonEuler reads ḡ as
    // g cos θ_E): the parameters' own, or what the propellant burnt by t leaves of it.
    let vehicle = |t: f64| {
        let (m, d1, j) = match burn {
            None => (p.m, p.d1, plane.inertia),
            Some(b) => vehicle_at(p, &b.thrust, b.exhaust_velocity, plane.inertia, t),
        };
        NewtonEuler::new(&Params {
            m,
            d1,
            j,
            g: plane.gbar,
            theta_e: 0.0,
            ..*p
        })
    };
    let none = Excitation::default();
    let body = p.thrust_direction == ThrustDirection::Body;
    let n = beam.dofs();
    // The shoes' accelerations are a_c = N_c·q̈ + b_c; the contact forces are affine in them;
    // the beam is M q̈ + C q̇ + K q = Σ N_cᵀ λ_c. Solved for q̈ by the push-through identity
    // (M + Nᵀ F N)⁻¹ = M⁻¹ − M⁻¹Nᵀ (I + F N M⁻¹Nᵀ)⁻¹ F N M⁻¹ with F = −∂λ/∂a (rank two).
    let solve = |t: f64, q: &DVector<f64>, v: &DVector<f64>, pitch: f64, two: bool| {
        let st = launch.kinematics.at(t);
        let xs: Vec<f64> = if two {
            vec![st.z, st.z + p.d]
        } else {
            vec![st.z]
        };
        let shapes: Vec<Vec<(usize, f64, f64, f64)>> = xs.iter().map(|&x| beam.shape(x)).collect();
        let veh = vehicle(t);
        // The shoes ride on y = u + r: the surface's total acceleration ζ̈ r′ + ζ̇² r″ is known.
        let b: Vec<f64> = shapes
            .iter()
            .zip(&xs)
            .map(|(sh, &x)| {
                let (_, r1, r2) = plane.surface(x);
                sh.iter()
                    .map(|&(i, _, n1, n2)| {
                        2.0 * st.zd * n1 * v[i] + (st.zd * st.zd * n2 + st.zdd * n1) * q[i]
                    })
                    .sum::<f64>()
                    + st.zdd * r1
                    + st.zd * st.zd * r2
            })
            .collect();
        let ns = xs.len();
        // A misaligned thrust: normal force P sin δ and moment P e. Along the body, the normal
        // part is P sin(δ + θ̄) (exact, no small-angle form here), with θ̄ from the shoes in the
        // two-shoe phase and the integrated pitch after t_F.
        let pitch = match (body, two) {
            (false, _) => 0.0,
            (true, true) => {
                let y = |sh: &[(usize, f64, f64, f64)], x: f64| -> f64 {
                    sh.iter().map(|&(i, nv, _, _)| nv * q[i]).sum::<f64>() + plane.surface(x).0
                };
                (y(&shapes[1], xs[1]) - y(&shapes[0], xs[0])) / p.d
            }
            (true, false) => pitch,
        };
        let thrust = launch.thrust(t);
        let wind = aero_force(p, plane.wind, st.zd);
        let ex = Excitation {
            force: thrust * plane.thrust_share(p, pitch) + wind,
            moment: thrust * plane.arm + wind * p.aero_cp,
            ..none
        };
        let (f0, fa) = veh.affine_under(ns, &ex);
        // The load with the inertia's known part: λ_c = f0_c + Σ_d fa_cd (b_d + N_d q̈).
        let mut rhs = -(&beam.c * v) - &beam.k * q;
        for c in 0..ns {
            let known = f0[c] + (0..ns).map(|d| fa[(c, d)] * b[d]).sum::<f64>();
            for &(i, nv, _, _) in &shapes[c] {
                rhs[i] += nv * known;
            }
        }
        let x = &beam.m_inv * &rhs;
        // Y = M⁻¹ N_cᵀ, one column per shoe.
        let y: Vec<DVector<f64>> = shapes
            .iter()
            .map(|sh| {
                let mut col = DVector::zeros(n);
                for &(i, nv, _, _) in sh {
                    col += beam.m_inv.column(i) * nv;
                }
                col
            })
            .collect();
        let dot = |sh: &[(usize, f64, f64, f64)], w: &DVector<f64>| -> f64 {
            sh.iter().map(|&(i, nv, _, _)| nv * w[i]).sum()
        };
        // (I − fa N Y) z = fa N X; q̈ = X + Y z (fa = ∂λ/∂a, so F = −fa).
        let nx: Vec<f64> = shapes.iter().map(|sh| dot(sh, &x)).collect();
        let mut a = DMatrix::<f64>::identity(ns, ns);
        let mut r = DVector::zeros(ns);
        for c in 0..ns {
            for d in 0..ns {
                for e in 0..ns {
                    a[(c, e)] -= fa[(c, d)] * dot(&shapes[d], &y[e]);
                }
                r[c] += fa[(c, d)] * nx[d];
            }
        }
        let z = a.lu().solve(&r).unwrap();
        let mut acc = x;
        for (e, col) in y.iter().enumerate() {
            acc += col * z[e];
        }
        let shoe_acc: Vec<f64> = (0..ns).map(|c| dot(&shapes[c], &acc) + b[c]).collect();
        let forces: Vec<f64> = (0..ns)
            .map(|c| f0[c] + (0..ns).map(|d| fa[(c, d)] * shoe_acc[d]).sum::<f64>())
            .collect();
        let pitch_acc = if two {
            0.0
        } else {
            veh.pivot(shoe_acc[0], &ex).0
        };
        // The shoes' rates ẏ_c = N q̇ + ẋ N′ q + ẋ r′, for the pitch rate.
        let rates: Vec<f64> = shapes
            .iter()
            .zip(&xs)
            .map(|(sh, &x)| {
                sh.iter()
                    .map(|&(i, nv, n1, _)| nv * v[i] + st.zd * n1 * q[i])
                    .sum::<f64>()
                    + st.zd * plane.surface(x).1
            })
            .collect();
        (acc, forces, pitch_acc, rates)
    };
    // The static deflection under the vehicle's weight and the wind's load at rest at t = 0:
    // K q = Σ N_cᵀ λ_c at rest.
    let q = {
        let mut f = DVector::zeros(n);
        let x0 = launch.kinematics.at(0.0).z;
        let wind = aero_force(p, plane.wind, 0.0);
        let at_rest = Excitation {
            force: wind,
            moment: wind * p.aero_cp,
            ..none
        };
        let rest = vehicle(0.0).two_shoe([0.0, 0.0], &at_rest);
        for (x, load) in [(x0, rest[0]), (x0 + p.d, rest[1])] {
            for (i, nv, _, _) in beam.shape(x) {
                f[i] += nv * load;
            }
        }
        beam.k.clone().lu().solve(&f).unwrap()
    };
    let mut state = Motion {
        q,
        v: DVector::zeros(n),
        pitch: 0.0,
        pitch_rate: 0.0,
    };
    let mut out = Reference {
        max_pitch_rate: 0.0,
        pitch_rate_at_tipoff: 0.0,
        min_rear_force: f64::INFINITY,
        min_front_force: f64::INFINITY,
        rates: Vec::new(),
    };
    // RK4 is stable for ω h < 2.8: stay well inside it for the FE model's stiffest mode.
    let h_max = (1e-5f64).min(1.0 / beam.omega_max.max(omega));
    for (two, t0, t1) in [
        (true, 0.0, launch.t_front_off),
        (false, launch.t_front_off, launch.t_rear_off),
    ] {
        let steps = ((t1 - t0) / h_max).ceil() as usize;
        let h = (t1 - t0) / steps as f64;
        let mut observe = |t: f64, s: &Motion| {
            let (_, forces, _, rates) = solve(t, &s.q, &s.v, s.pitch, two);
            out.min_rear_force = out.min_rear_force.min(forces[0]);
            let rate = if two {
                out.min_front_force = out.min_front_force.min(forces[1]);
                (rates[1] - rates[0]) / p.d
            } else {
                s.pitch_rate
            };
            out.max_pitch_rate = out.max_pitch_rate.max(rate.abs());
            out.rates.push(rate);
            rate
        };
        if !two {
            // The pitch at t_F from the shoes, where tip-off integrates on from.
            let st = launch.kinematics.at(t0);
            let y = |x: f64| -> f64 {
                beam.shape(x)
                    .iter()
                    .map(|&(i, nv, _, _)| nv * state.q[i])
                    .sum::<f64>()
                    + plane.surface(x).0
            };
            state.pitch = (y(st.z + p.d) - y(st.z)) / p.d;
        }
        state.pitch_rate = observe(t0, &state);
        for i in 0..steps {
            let t = t0 + i as f64 * h;
            state = rk4(t, h, &state, |t, q, v, pitch| {
                let (a, _, pa, _) = solve(t, q, v, pitch, two);
                (a, pa)
            });
            state.pitch_rate = observe(t + h, &state);
        }
    }
    out.pitch_rate_at_tipoff = state.pitch_rate;
    out
}

/// The engine, consistent convention, converged in modes and step.
fn engine(p: &Params) -> tipoff::response::Summary {
    engine_under(p, &Drive::Thrust)
}

/// [`engine`] under `drive`.
fn engine_under(p: &Params, drive: &Drive) -> tipoff::response::Summary {
    tipoff::simulate(
        &Params {
            n: 40,
            dt: 2e-5,
            ..*p
        },
        Options {
            conventions: Conventions::Consistent,
            drive: drive.clone(),
            ..Options::default()
        },
    )
    .unwrap()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// The engine's consistent convention against the FE model at `p`, to 5e-4 on max_pitch_rate.
fn agrees(name: &str, p: &Params) {
    let fe = run(p, 24);
    let s = engine(p);
    eprintln!(
        "{name}: FE {:.6} engine {:.6} rad/s ({:.1e}); pitch rate at t_R FE {:.6} engine {:.6}",
        fe.max_pitch_rate,
        s.max_pitch_rate,
        rel(s.max_pitch_rate, fe.max_pitch_rate),
        fe.pitch_rate_at_tipoff,
        s.pitch_rate_at_tipoff
    );
    assert!(
        rel(s.max_pitch_rate, fe.max_pitch_rate) < 5e-4,
        "{name}: engine {} vs FE {}",
        s.max_pitch_rate,
        fe.max_pitch_rate
    );
    assert!(rel(s.pitch_rate_at_tipoff, fe.pitch_rate_at_tipoff) < 5e-4);
}

#[test]
fn agrees_with_the_fe_model_at_table_1() {
    agrees("Table 1", &Params::default());
}

#[test]
fn agrees_with_the_fe_model_on_a_lightly_damped_short_rail() {
    let p = Params {
        l: 6.5,
        d: 3.2,
        xi: 0.01,
        theta_e: 0.8,
        ..Params::default()
    };
    agrees("L = 6.5, d = 3.2, xi = 0.01, theta_E = 0.8", &p);
}

#[test]
fn agrees_with_the_fe_model_on_a_long_rail() {
    let p = Params {
        l: 12.0,
        d: 3.0,
        xi: 0.05,
        theta_e: 0.3,
        ..Params::default()
    };
    agrees("L = 12, d = 3, xi = 0.05, theta_E = 0.3", &p);
    // The reference tells physics apart: the paper's equations as printed miss it by far here.
    let paper = tipoff::simulate(
        &Params {
            n: 40,
            dt: 2e-5,
            ..p
        },
        Options {
            conventions: Conventions::Paper,
            ..Options::default()
        },
    )
    .unwrap();
    let fe = run(&p, 12).max_pitch_rate;
    eprintln!("paper convention {:.6} vs FE {fe:.6}", paper.max_pitch_rate);
    assert!(rel(paper.max_pitch_rate, fe) > 0.05);
}

/// Adding elements converges: each doubling of the mesh moves the answer less than the one
/// before, and the finest sits on the engine's converged answer.
#[test]
fn the_fe_model_converges_as_elements_are_added() {
    let p = Params::default();
    let rates: Vec<f64> = [2, 4, 8, 16]
        .iter()
        .map(|&ne| run(&p, ne).max_pitch_rate)
        .collect();
    let steps: Vec<f64> = rates.windows(2).map(|w| rel(w[1], w[0])).collect();
    eprintln!("FE max pitch rate at 2, 4, 8, 16 elements: {rates:?}; changes {steps:?}");
    assert!(
        steps.windows(2).all(|w| w[1] < w[0]),
        "each refinement changes less: {steps:?}"
    );
    assert!(rel(rates[3], engine(&p).max_pitch_rate) < 5e-5);
}

/// As EI grows the FE guideway stops deflecting and the vehicle pivots about its rear shoe at
/// the constant θ̈* = m ḡ d1/(J + m d1²): θ̄̇(t_R) = θ̈* (t_R − t_F).
/// The thrust along the body (its normal part following the pitch) against the FE model, which
/// carries it exactly (P sin(δ + θ̄), the pitch integrated in tip-off), alone and with a
/// misaligned thrust line; and its effect at Table 1, about +5.6 %.
#[test]
fn thrust_along_the_body_agrees_with_the_fe_model() {
    let body = Params {
        thrust_direction: ThrustDirection::Body,
        ..Params::default()
    };
    agrees("Table 1, thrust along the body", &body);
    let tilted = Params {
        thrust_angle: 0.2f64.to_radians(),
        thrust_arm: 0.01,
        l: 10.0,
        ..body
    };
    agrees(
        "L = 10, thrust along the body, 0.2 deg and 10 mm off",
        &tilted,
    );
    // Where the body's thrust lowers the rate most on the design chart (-19 %).
    let long = Params {
        l: 18.25,
        d: 4.6,
        ..body
    };
    agrees("L = 18.25, d = 4.6, thrust along the body", &long);
    let (plain, along) = (
        run(&Params::default(), 24).max_pitch_rate,
        run(&body, 24).max_pitch_rate,
    );
    let effect = along / plain - 1.0;
    eprintln!(
        "thrust along the body at Table 1: {:+.2} % (FE)",
        100.0 * effect
    );
    assert!((effect - 0.056).abs() < 0.002, "{effect}");
}

#[test]
fn a_stiffening_fe_guideway_tends_to_the_rigid_pivot() {
    let mut last = f64::INFINITY;
    for scale in [1e2, 1e4] {
        let p = Params {
            ei: 1.2e7 * scale,
            ..Params::default()
        };
        let launch = Launch::new(
            &p,
            Options {
                conventions: Conventions::Consistent,
                ..Options::default()
            },
        )
        .unwrap();
        let gbar = p.g * p.theta_e.cos();
        let pivot = p.m * gbar * p.d1 / (p.j + p.m * p.d1 * p.d1);
        let closed = pivot * (launch.t_rear_off - launch.t_front_off);
        let fe = run(&p, 4);
        let err = rel(fe.pitch_rate_at_tipoff, closed);
        eprintln!(
            "EI x {scale:e}: FE {:.7} rigid closed form {closed:.7} ({err:.1e})",
            fe.pitch_rate_at_tipoff
        );
        assert!(
            err < last / 10.0 && err < 1e-2,
            "EI x {scale}: {err:e} after {last:e}"
        );
        last = err;
    }
}

/// The contact forces: with the truncated modes' quasi-static share recovered (mode
/// acceleration), the default N puts both least forces within 0.5 % of a converged FE model
/// (36 elements; 48 move them by < 0.05 %), where the paper's N = 10 is up to 3.7 % off; and a
/// shoe the FE model sees pulling off the rail is not hidden by truncation.
#[test]
fn default_forces_are_within_half_a_percent_of_the_fe_model() {
    let default_n = Params::default().n;
    for p in [
        Params::default(),
        Params {
            l: 10.0,
            d: 3.0,
            xi: 0.05,
            theta_e: 0.3,
            ..Params::default()
        },
    ] {
        let fe = run(&p, 36);
        let err = |n: usize| {
            let s = tipoff::simulate(&Params { n, ..p }, Options::default()).unwrap();
            let e = [
                rel(s.min_rear_force, fe.min_rear_force),
                rel(s.min_front_force, fe.min_front_force),
            ];
            eprintln!(
                "L = {}, N = {n}: rear {:.1} vs FE {:.1}, front {:.1} vs FE {:.1} ({:.2} %, {:.2} %)",
                p.l,
                s.min_rear_force,
                fe.min_rear_force,
                s.min_front_force,
                fe.min_front_force,
                100.0 * e[0],
                100.0 * e[1]
            );
            e[0].max(e[1])
        };
        let (e10, default, e48) = (err(10), err(default_n), err(48));
        assert!(
            default < 5e-3,
            "L = {}: {default:e} at N = {default_n}",
            p.l
        );
        assert!(e48 < 5e-3 && e10 > e48, "L = {}: {e10:e}, {e48:e}", p.l);
    }
    // The front shoe pulls off the rail near the end (FE: F < 0); ten modes say it does not.
    let p = Params {
        l: 12.0,
        d: 3.0,
        theta_e: 1.2,
        ..Params::default()
    };
    let fe = run(&p, 36).min_front_force;
    let at = |n: usize| {
        tipoff::simulate(&Params { n, ..p }, Options::default())
            .unwrap()
            .min_front_force
    };
    let (n10, default) = (at(10), at(default_n));
    eprintln!("pull-off: FE {fe:.1} N, N = 10 {n10:.1} N, N = {default_n} {default:.1} N");
    assert!(fe < 0.0 && default < 0.0 && n10 > 0.0);
}

/// Both planes against the FE model, each plane run on its own FE beam (its own stiffness,
/// gravity, loads and running surface) and the total rate formed sample by sample: the rail
/// rolled by 30°, a laterally softer rail and a yaw inertia of its own, a crosswind from ahead
/// and to the right, a misaligned thrust in both planes and a lateral sinusoid. Pitch, yaw and
/// total rate within 5e-4.
#[test]
fn both_planes_agree_with_the_fe_model() {
    let p = Params {
        rail_roll: 30f64.to_radians(),
        ei_lateral: Some(0.6 * 1.2e7),
        j_yaw: Some(5200.0),
        wind_speed: 10.0,
        wind_from: 60f64.to_radians(),
        aero_area: 0.196,
        aero_cn_alpha: 10.0,
        aero_cp: -1.0,
        thrust_angle: 0.2f64.to_radians(),
        thrust_arm: 0.002,
        thrust_angle_lateral: 0.3f64.to_radians(),
        thrust_arm_lateral: 0.003,
        rail_lateral_amplitude: 0.001,
        rail_lateral_wavelength: 1.7,
        rail_lateral_phase: 0.4,
        ..Params::default()
    };
    // The stiffer plane's highest frequency sets both planes' steps.
    let omega = Beam::new(&p, 24).omega_max;
    let (pitch, yaw) = (
        run_plane(
            &p,
            &PlaneInput::of(&p, false),
            24,
            omega,
            &Drive::Thrust,
            None,
        ),
        run_plane(
            &p,
            &PlaneInput::of(&p, true),
            24,
            omega,
            &Drive::Thrust,
            None,
        ),
    );
    assert_eq!(pitch.rates.len(), yaw.rates.len());
    let total = pitch
        .rates
        .iter()
        .zip(&yaw.rates)
        .map(|(a, b)| a.hypot(*b))
        .fold(0.0, f64::max);
    let s = engine(&p);
    eprintln!(
        "both planes: pitch FE {:.6} engine {:.6} ({:.1e}); yaw FE {:.6} engine {:.6} ({:.1e}); \
         total FE {total:.6} engine {:.6} ({:.1e})",
        pitch.max_pitch_rate,
        s.max_pitch_rate,
        rel(s.max_pitch_rate, pitch.max_pitch_rate),
        yaw.max_pitch_rate,
        s.max_yaw_rate,
        rel(s.max_yaw_rate, yaw.max_pitch_rate),
        s.max_angular_rate,
        rel(s.max_angular_rate, total)
    );
    for (name, got, want) in [
        ("pitch", s.max_pitch_rate, pitch.max_pitch_rate),
        ("yaw", s.max_yaw_rate, yaw.max_pitch_rate),
        ("total", s.max_angular_rate, total),
        ("yaw at t_R", s.yaw_rate_at_tipoff, yaw.pitch_rate_at_tipoff),
    ] {
        assert!(rel(got, want) < 5e-4, "{name}: engine {got} vs FE {want}");
    }
    // Each input matters here: the yaw is not the pitch, and without the wind it moves.
    assert!(rel(s.max_yaw_rate, s.max_pitch_rate) > 0.1);
    let calm = engine(&Params {
        wind_speed: 0.0,
        ..p
    });
    assert!(rel(calm.max_yaw_rate, s.max_yaw_rate) > 1e-2);
}

/// A motor that burns its propellant on the rail against the FE model, whose vehicle at every
/// instant is the one the impulse delivered so far leaves: the boost-sustain motor (c_e its
/// total impulse over its 86 kg of propellant), the propellant 1 m behind the CG with a radius
/// of gyration of 0.4 m, on a 10 m rail, in both planes (the rail rolled 30°, J_yaw of its
/// own). Within 5e-4; and the burn matters here by a hundred times the disagreement.
#[test]
fn a_burning_motor_agrees_with_the_fe_model() {
    let file = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/sweeps/motors/boost-sustain.eng"
    );
    let (thrust, propellant) = Thrust::eng(std::path::Path::new(file), 1.0);
    let drive = Drive::Motor(Arc::new(tipoff::motor::load(file).unwrap()));
    let p = Params {
        l: 10.0,
        propellant_offset: -1.0,
        propellant_gyration: 0.4,
        rail_roll: 30f64.to_radians(),
        j_yaw: Some(5200.0),
        thrust_angle_lateral: 0.2f64.to_radians(),
        ..Params::default()
    };
    let burn = Burning {
        exhaust_velocity: thrust.total() / propellant,
        thrust,
    };
    let omega = Beam::new(&p, 24).omega_max;
    let fe = |lateral: bool| {
        run_plane(
            &p,
            &PlaneInput::of(&p, lateral),
            24,
            omega,
            &drive,
            Some(&burn),
        )
    };
    let (pitch, yaw) = (fe(false), fe(true));
    let s = engine_under(&p, &drive);
    eprintln!(
        "burning motor: pitch FE {:.6} engine {:.6} ({:.1e}); yaw FE {:.6} engine {:.6} ({:.1e})",
        pitch.max_pitch_rate,
        s.max_pitch_rate,
        rel(s.max_pitch_rate, pitch.max_pitch_rate),
        yaw.max_pitch_rate,
        s.max_yaw_rate,
        rel(s.max_yaw_rate, yaw.max_pitch_rate),
    );
    for (name, got, want) in [
        ("pitch", s.max_pitch_rate, pitch.max_pitch_rate),
        (
            "pitch at t_R",
            s.pitch_rate_at_tipoff,
            pitch.pitch_rate_at_tipoff,
        ),
        ("yaw", s.max_yaw_rate, yaw.max_pitch_rate),
        ("yaw at t_R", s.yaw_rate_at_tipoff, yaw.pitch_rate_at_tipoff),
    ] {
        assert!(rel(got, want) < 5e-4, "{name}: engine {got} vs FE {want}");
    }
    // The burn matters far more than the disagreement: the FE vehicle held at constant mass
    // along the same motion, and the engine's constant-mass run (its own motion besides).
    let err = rel(s.max_pitch_rate, pitch.max_pitch_rate);
    let still = run_plane(&p, &PlaneInput::of(&p, false), 24, omega, &drive, None);
    let constant = engine_under(
        &Params {
            mass_depletion: Depletion::Constant,
            ..p
        },
        &drive,
    );
    let (vehicle, whole) = (
        rel(still.max_pitch_rate, pitch.max_pitch_rate),
        rel(constant.max_pitch_rate, pitch.max_pitch_rate),
    );
    eprintln!(
        "the burn's effect on the pitch rate: {vehicle:.1e} through the vehicle (FE), {whole:.1e} \
         with the motion (engine)"
    );
    assert!(
        vehicle > 1e-3 && vehicle > 100.0 * err && whole > vehicle,
        "{vehicle} {whole}"
    );
}
