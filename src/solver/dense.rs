//! A dense reference for the structured step: M, C, K and Q assembled element by element from
//! the paper's eqs. (12)–(15) and (21)–(24), with direct sin/cos, and the generalized-α step
//! solved by nalgebra's LU. The fast path must agree with it to round-off.

use super::{Alpha, RHO_INF, Stepper};
use crate::model::{
    Conventions, Derived, Excitation, Launch, ModalState, Options, Params, Phase, RailOffset,
};
use crate::model::{SelfWeight, ThrustDirection};
use nalgebra::{DMatrix, DVector};

/// (M, C, K, Q) at time t in `phase`, the vehicle pitched by `pitch` (it matters with the thrust
/// along the body), straight from the paper's element formulas.
fn assemble(
    launch: &Launch,
    phase: Phase,
    t: f64,
    pitch: f64,
) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>, DVector<f64>) {
    let p = &launch.params;
    // The vehicle as the propellant burnt by t leaves it (the parameters' without depletion).
    let dv = &launch.derived_at(t);
    let n = p.n;
    let st = launch.kinematics.at(t);
    let (z, zd, zdd) = (st.z, st.zd, st.zdd);
    let kappa = if launch.options.conventions == Conventions::Consistent {
        1.0
    } else {
        0.0
    };
    let k = |i: usize| (i + 1) as f64 * std::f64::consts::PI / p.l;
    let (sr, sf) = (|i| (k(i) * z).sin(), |i| (k(i) * (z + p.d)).sin());
    let (cr, cf) = (|i| (k(i) * z).cos(), |i| (k(i) * (z + p.d)).cos());
    let (j1, j2, j3) = (dv.j1, dv.j2, dv.j3);
    let mut m = DMatrix::identity(n, n);
    let mut c = DMatrix::zeros(n, n);
    let mut kk = DMatrix::zeros(n, n);
    let mut q = DVector::zeros(n);
    for i in 0..n {
        let w = launch.modes.omega[i];
        c[(i, i)] += 2.0 * p.xi * w;
        kk[(i, i)] += w * w;
        for j in 0..n {
            let (pm, pc, pk) = match phase {
                Phase::TwoShoe => {
                    let pm = (j3 * sr(j) - j1 * sf(j)) * sr(i) - (j1 * sr(j) - j2 * sf(j)) * sf(i);
                    let pc = 2.0
                        * k(j)
                        * zd
                        * ((j3 * cr(j) - j1 * cf(j)) * sr(i) - (j1 * cr(j) - j2 * cf(j)) * sf(i));
                    let pk = (k(j) * zd).powi(2)
                        * ((-j3 * sr(j) + j1 * sf(j)) * sr(i) + (j1 * sr(j) - j2 * sf(j)) * sf(i))
                        + kappa
                            * zdd
                            * k(j)
                            * ((j3 * cr(j) - j1 * cf(j)) * sr(i)
                                - (j1 * cr(j) - j2 * cf(j)) * sf(i));
                    (dv.rho_m * pm, dv.rho_m * pc, dv.rho_m * pk)
                }
                Phase::TipOff => {
                    let pm = sr(j) * sr(i);
                    let pc = 2.0 * k(j) * zd * cr(j) * sr(i);
                    let pk =
                        -(k(j) * zd).powi(2) * sr(j) * sr(i) + kappa * zdd * k(j) * cr(j) * sr(i);
                    (dv.rho_m_star * pm, dv.rho_m_star * pc, dv.rho_m_star * pk)
                }
            };
            m[(i, j)] += pm;
            c[(i, j)] += pc;
            kk[(i, j)] += pk;
        }
        q[i] = dense_load(
            launch,
            dv,
            phase,
            &launch.excitation(phase, t),
            pitch,
            sr(i),
            sf(i),
        );
    }
    (m, c, kk, q)
}

/// Q_i for mode shapes (s_R, s_F) = (`sr`, `sf`) under excitation `x`, straight from docs/model.md's
/// formulas (eqs. 13 and 23 with the misalignment force and moment, and the rail's r̈ moved to
/// the right-hand side), not from [`Launch::loads`]; the vehicle's constants are `dv`.
fn dense_load(
    launch: &Launch,
    dv: &Derived,
    phase: Phase,
    x: &Excitation,
    pitch: f64,
    sr: f64,
    sf: f64,
) -> f64 {
    let p = &launch.params;
    // The transverse thrust: P sin δ, plus P cos δ θ̄ when it is along the body.
    let g = dv.gbar + (x.force + x.thrust_normal * pitch) / dv.m;
    let mt = x.moment / (dv.m * p.d);
    let (rr, rf) = (x.rail[0].rdd, x.rail[1].rdd);
    match phase {
        Phase::TwoShoe => {
            let a = dv.a;
            dv.rho_m * ((dv.r2 * g - mt) * sr + (dv.r1 * g + mt) * sf)
                - dv.rho_m
                    * (sr * (a[0][0] * rr + a[0][1] * rf) + sf * (a[1][0] * rr + a[1][1] * rf))
        }
        Phase::TipOff => {
            dv.rho_m_star * g * sr
                - 2.0 / (p.rho_a * p.l) * (dv.r1 * x.moment / (dv.j2 * p.d)) * sr
                - dv.rho_m_star * rr * sr
        }
    }
}

/// One dense generalized-α step from (y, v, a) at t with step h.
fn dense_step(
    launch: &Launch,
    phase: Phase,
    t: f64,
    h: f64,
    y: &[f64],
    v: &[f64],
    a: &[f64],
) -> DVector<f64> {
    let Alpha {
        am,
        af,
        gamma,
        beta,
    } = Alpha::new(RHO_INF);
    let (y, v, a) = (
        DVector::from_column_slice(y),
        DVector::from_column_slice(v),
        DVector::from_column_slice(a),
    );
    let (m, c, k, q) = assemble(launch, phase, t + (1.0 - af) * h, 0.0);
    let yt = &y + &v * h + &a * (h * h * (0.5 - beta));
    let vt = &v + &a * (h * (1.0 - gamma));
    let ya = &yt * (1.0 - af) + &y * af;
    let va = &vt * (1.0 - af) + &v * af;
    let s = &m * (1.0 - am) + (&c * (h * gamma) + &k * (h * h * beta)) * (1.0 - af);
    let r = q - &m * (&a * am) - &c * va - &k * ya;
    s.lu().solve(&r).expect("the effective matrix is regular")
}

/// The first n modes' (Y, Ẏ, Ÿ) as plain vectors.
fn unzip(state: &ModalState, n: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let rows: Vec<_> = (0..n).map(|i| state.get(i)).collect();
    (
        rows.iter().map(|r| r.0).collect(),
        rows.iter().map(|r| r.1).collect(),
        rows.iter().map(|r| r.2).collect(),
    )
}

fn rel_err(fast: &[f64], dense: &DVector<f64>) -> f64 {
    let scale = dense.amax().max(1e-300);
    fast.iter()
        .zip(dense.iter())
        .map(|(f, d)| (f - d).abs())
        .fold(0.0, f64::max)
        / scale
}

#[test]
fn structured_step_matches_dense_lu() {
    for conventions in [Conventions::Paper, Conventions::Consistent] {
        // The last two carry a misaligned thrust: the excitation reaches the fast path's loads.
        // The last three carry a misaligned thrust and rail irregularities (the last all of
        // them at once): the excitation reaches the fast path's loads.
        // The last two burn their propellant (c_e = 300 m/s, the CG moving): the coupling
        // and the loads at the step's intermediate time are the burnt vehicle's.
        for (ei, n, delta, e, rail, c_e) in [
            (1.2e7, 10, 0.0, 0.0, 0.0, 0.0),
            (1.2e7, 25, 0.0, 0.0, 0.0, 0.0),
            (1.2e15, 10, 0.0, 0.0, 0.0, 0.0),
            (1.2e7, 1, 0.0, 0.0, 0.0, 0.0),
            (1.2e7, 10, 0.02, 0.0, 0.0, 0.0),
            (1.2e7, 25, -0.01, 0.03, 0.0, 0.0),
            (1.2e7, 10, 0.01, 0.02, 0.003, 0.0),
            (1.2e7, 10, 0.0, 0.0, 0.0, 300.0),
            (1.2e7, 10, 0.01, 0.02, 0.003, 300.0),
        ] {
            let p = Params {
                exhaust_velocity: c_e,
                propellant_offset: -0.8,
                propellant_gyration: 0.4,
                ei,
                n,
                thrust_angle: delta,
                thrust_arm: e,
                rail_amplitude: rail,
                rail_wavelength: 1.7,
                // With the sinusoid, every other irregularity too: a random profile and the sag.
                rail_psd: if rail != 0.0 { 1e-7 } else { 0.0 },
                rail_self_weight: if rail != 0.0 {
                    SelfWeight::Sag
                } else {
                    SelfWeight::Weightless
                },
                ..Params::default()
            };
            let launch = Launch::new(
                &p,
                Options {
                    conventions,
                    ..Options::default()
                },
            )
            .unwrap();
            for (phase, t) in [
                (Phase::TwoShoe, 0.3),
                (Phase::TwoShoe, 0.5),
                (Phase::TipOff, 0.6),
            ] {
                let mut st = Stepper::new(&launch, Alpha::new(RHO_INF));
                // A non-trivial state: the static deflection plus a smooth velocity/acceleration.
                st.start(&launch);
                for i in 0..n {
                    let y = st.state.get(i).0;
                    let v = 1e-3 * (i as f64 + 1.0).recip() * (0.7 * i as f64).cos();
                    st.state.set(i, (y, v, 0.1 * (1.3 * i as f64).sin()));
                }
                let (y, v, a) = unzip(&st.state, n);
                let h = 1e-4;
                st.set_step(&launch, phase, h);
                st.step(&launch, t);
                let want = dense_step(&launch, phase, t, h, &y, &v, &a);
                let err = rel_err(&unzip(&st.state, n).2, &want);
                assert!(
                    err < 1e-10,
                    "{conventions:?} EI={ei} N={n} {phase:?}: {err:e}"
                );
            }
        }
    }
}

#[test]
fn load_weights_match_the_dense_load_for_every_excitation_term() {
    let launch = Launch::new(&Params::default(), Options::default()).unwrap();
    let rail = |r: f64| RailOffset {
        r,
        rd: 2.0 * r,
        rdd: 3.0 * r,
    };
    let terms = [
        Excitation::default(),
        Excitation {
            force: 700.0,
            ..Excitation::default()
        },
        Excitation {
            moment: 350.0,
            ..Excitation::default()
        },
        Excitation {
            rail: [rail(0.4), rail(-0.7)],
            ..Excitation::default()
        },
        Excitation {
            force: -300.0,
            moment: 90.0,
            thrust_normal: 0.0,
            rail: [rail(0.2), rail(0.5)],
        },
        Excitation {
            force: -300.0,
            moment: 90.0,
            thrust_normal: 6.5e4,
            rail: [rail(0.2), rail(0.5)],
        },
    ];
    for x in terms {
        for phase in [Phase::TwoShoe, Phase::TipOff] {
            let pitch = 0.03;
            let dv = &launch.derived;
            let (w, dw) = (
                launch.loads(phase, &x, dv),
                launch.pitch_loads(phase, &x, dv),
            );
            for (sr, sf) in [(0.3, -0.8), (1.0, 0.0), (-0.45, 0.9)] {
                let fast = (w[0] + dw[0] * pitch) * sr + (w[1] + dw[1] * pitch) * sf;
                let dense = dense_load(&launch, dv, phase, &x, pitch, sr, sf);
                assert!(
                    (fast - dense).abs() <= 1e-12 * dense.abs().max(1.0),
                    "{phase:?} {x:?}: {fast} vs {dense}"
                );
            }
        }
    }
}

#[test]
fn initial_acceleration_solves_the_dense_system() {
    let aligned = Params {
        thrust_angle: 0.01,
        thrust_arm: 0.02,
        thrust_direction: ThrustDirection::Body,
        ..Params::default()
    };
    // And a vehicle that burns its propellant: the phase starts with the burnt vehicle's loads.
    let burning = Params {
        exhaust_velocity: 300.0,
        propellant_offset: 0.7,
        ..aligned
    };
    for (p, conventions) in [aligned, burning]
        .into_iter()
        .flat_map(|p| [(p, Conventions::Paper), (p, Conventions::Consistent)])
    {
        let launch = Launch::new(
            &p,
            Options {
                conventions,
                ..Options::default()
            },
        )
        .unwrap();
        let mut st = Stepper::new(&launch, Alpha::new(RHO_INF));
        st.start(&launch);
        for i in 0..p.n {
            let (y, _, a) = st.state.get(i);
            st.state.set(i, (y, 1e-2 * (0.3 * i as f64).sin(), a));
        }
        for (phase, t) in [(Phase::TwoShoe, 0.2), (Phase::TipOff, 0.55)] {
            st.restart(&launch, phase, t, 0.02);
            let (m, c, k, q) = assemble(&launch, phase, t, 0.02);
            let (y, v, a) = unzip(&st.state, p.n);
            let rhs = q - &c * DVector::from_vec(v) - &k * DVector::from_vec(y);
            let want = m.lu().solve(&rhs).unwrap();
            assert!(rel_err(&a, &want) < 1e-10, "{phase:?}");
        }
    }
}
