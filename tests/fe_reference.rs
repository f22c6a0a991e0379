//! An independent reference for the launch: a finite-element guideway (Hermite cubic beam
//! elements, consistent mass, modal damping ξ in the FE model's own modes), the vehicle's shoes as
//! moving constraints on the deflected rail with total-derivative kinematics (ÿ = N q̈ + 2ẋ N′ q̇ +
//! ẋ² N″ q + ẍ N′ q), Newton–Euler for the rigid vehicle, and the tip-off phase pivoting on the
//! rear shoe — integrated with a fine classical Runge–Kutta step. None of the paper's modal
//! matrices (eqs. 12–24) or the engine's operators, integrator or vehicle formulas is used; only
//! the prescribed motion ζ(t) and its exit times, which do not depend on the guideway, are taken
//! from the engine. It is the test that would catch a missing physical term, which a dense
//! reference of the same equations cannot.

mod common;

use common::{Motion, NewtonEuler, rk4};
use nalgebra::{DMatrix, DVector};
use tipoff::model::{Conventions, Excitation, Launch, Options, Params, ThrustDirection};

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

/// What the reference reports: max |θ̄̇| over the launch, θ̄̇ at t_R, least rear and front force.
#[derive(Debug, Clone, Copy)]
struct Reference {
    max_pitch_rate: f64,
    pitch_rate_at_tipoff: f64,
    min_rear_force: f64,
    min_front_force: f64,
}

/// Runs the launch of `p` (consistent convention: its motion and exit times) on `ne` elements.
fn run(p: &Params, ne: usize) -> Reference {
    let launch = Launch::new(
        p,
        Options {
            conventions: Conventions::Consistent,
            ..Options::default()
        },
    )
    .unwrap();
    let beam = Beam::new(p, ne);
    let veh = NewtonEuler::new(p);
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
        let b: Vec<f64> = shapes
            .iter()
            .map(|sh| {
                sh.iter()
                    .map(|&(i, _, n1, n2)| {
                        2.0 * st.zd * n1 * v[i] + (st.zd * st.zd * n2 + st.zdd * n1) * q[i]
                    })
                    .sum()
            })
            .collect();
        let ns = xs.len();
        // A misaligned thrust: normal force P sin δ and moment P e. Along the body, the normal
        // part is P sin(δ + θ̄) (exact, no small-angle form here), with θ̄ from the shoes in the
        // two-shoe phase and the integrated pitch after t_F.
        let pitch = match (body, two) {
            (false, _) => 0.0,
            (true, true) => {
                let u = |sh: &[(usize, f64, f64, f64)]| -> f64 {
                    sh.iter().map(|&(i, nv, _, _)| nv * q[i]).sum()
                };
                (u(&shapes[1]) - u(&shapes[0])) / p.d
            }
            (true, false) => pitch,
        };
        let thrust = launch.thrust(t);
        let ex = Excitation {
            force: thrust * (p.thrust_angle + pitch).sin(),
            moment: thrust * p.thrust_arm,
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
        // The shoes' rates ẏ_c = N q̇ + ẋ N′ q, for the pitch rate.
        let rates: Vec<f64> = shapes
            .iter()
            .map(|sh| {
                sh.iter()
                    .map(|&(i, nv, n1, _)| nv * v[i] + st.zd * n1 * q[i])
                    .sum()
            })
            .collect();
        (acc, forces, pitch_acc, rates)
    };
    // The static deflection under the vehicle's weight at t = 0: K q = Σ N_cᵀ λ_c at rest.
    let q = {
        let mut f = DVector::zeros(n);
        let x0 = launch.kinematics.at(0.0).z;
        let rest = veh.two_shoe([0.0, 0.0], &none);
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
    };
    // RK4 is stable for ω h < 2.8: stay well inside it for the FE model's stiffest mode.
    let h_max = (1e-5f64).min(1.0 / beam.omega_max);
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
            rate
        };
        if !two {
            // The pitch at t_F from the shoes, where tip-off integrates on from.
            let st = launch.kinematics.at(t0);
            let u = |x: f64| -> f64 {
                beam.shape(x)
                    .iter()
                    .map(|&(i, nv, _, _)| nv * state.q[i])
                    .sum()
            };
            state.pitch = (u(st.z + p.d) - u(st.z)) / p.d;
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
    tipoff::simulate(
        &Params {
            n: 40,
            dt: 2e-5,
            ..*p
        },
        Options {
            conventions: Conventions::Consistent,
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
