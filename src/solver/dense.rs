//! A dense reference for the structured step: M, C, K and Q assembled element by element from
//! the paper's eqs. (12)–(15) and (21)–(24), with direct sin/cos, and the generalized-α step
//! solved by nalgebra's LU. The fast path must agree with it to round-off.

use super::{Alpha, RHO_INF, Stepper};
use crate::model::{Conventions, Launch, ModalState, Options, Params, Phase};
use nalgebra::{DMatrix, DVector};

/// (M, C, K, Q) at time t in `phase`, straight from the paper's element formulas.
fn assemble(
    launch: &Launch,
    phase: Phase,
    t: f64,
) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>, DVector<f64>) {
    let p = &launch.params;
    let dv = &launch.derived;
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
        q[i] = match phase {
            Phase::TwoShoe => dv.rho_f * (dv.r2 * sr(i) + dv.r1 * sf(i)),
            Phase::TipOff => dv.rho_f_star * sr(i),
        };
    }
    (m, c, kk, q)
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
    let (m, c, k, q) = assemble(launch, phase, t + (1.0 - af) * h);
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
        for (ei, n) in [(1.2e7, 10), (1.2e7, 25), (1.2e15, 10), (1.2e7, 1)] {
            let p = Params {
                ei,
                n,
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
fn initial_acceleration_solves_the_dense_system() {
    let p = Params::default();
    for conventions in [Conventions::Paper, Conventions::Consistent] {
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
            st.restart(&launch, phase, t);
            let (m, c, k, q) = assemble(&launch, phase, t);
            let (y, v, a) = unzip(&st.state, p.n);
            let rhs = q - &c * DVector::from_vec(v) - &k * DVector::from_vec(y);
            let want = m.lu().solve(&rhs).unwrap();
            assert!(rel_err(&a, &want) < 1e-10, "{phase:?}");
        }
    }
}
