//! The vehicle side checked independently of the engine's own formulas: the shoes' motion
//! against finite differences of the deflection under a moving shoe, the contact forces and the
//! tip-off pivot against Newton–Euler for the rigid vehicle solved from scratch, the weight
//! carried at rest, and a moving mass against a dense Newton–Euler solution of beam and vehicle
//! together. A byte comparison with shipped results says "changed"; these say "wrong". The last
//! test shows that each of three sign flips a review once made would fail them.

#![allow(clippy::needless_range_loop)] // per-shoe, per-quantity tables read best indexed

mod common;

use common::{Motion, NewtonEuler, rk4};
use nalgebra::{DMatrix, DVector};
use tipoff::model::{
    Conventions, Derived, Drive, Excitation, Launch, ModalState, Options, Params, Phase, Sample,
    ShoeMotion, State, Tracker,
};
use tipoff::solver::steps_for;

/// A modal trajectory with closed-form rates: Y_i(t) = A_i sin(Ω_i t + φ_i).
fn trajectory(n: usize, t: f64) -> Vec<(f64, f64, f64)> {
    (0..n)
        .map(|i| {
            let (a, w, ph) = (
                2e-3 / (i as f64 + 1.0).powi(2),
                40.0 + 90.0 * i as f64,
                0.3 * i as f64,
            );
            let x = w * t + ph;
            (a * x.sin(), a * w * x.cos(), -a * w * w * x.sin())
        })
        .collect()
}

/// The deflection u(x, t) = Σ Y_i(t) sin(k_i x) of the trajectory.
fn deflection(launch: &Launch, t: f64, x: f64) -> f64 {
    trajectory(launch.params.n, t)
        .iter()
        .zip(&launch.modes.k)
        .map(|((y, _, _), k)| y * (k * x).sin())
        .sum()
}

/// u′(x, t).
fn slope(launch: &Launch, t: f64, x: f64) -> f64 {
    trajectory(launch.params.n, t)
        .iter()
        .zip(&launch.modes.k)
        .map(|((y, _, _), k)| y * k * (k * x).cos())
        .sum()
}

fn launch(p: &Params, conventions: Conventions) -> Launch {
    Launch::new(
        p,
        Options {
            conventions,
            ..Options::default()
        },
    )
    .unwrap()
}

/// The rail's motion under the shoes as the engine computes it, for the trajectory at t.
fn engine_motion(launch: &Launch, t: f64) -> ShoeMotion {
    let mut state = ModalState::new(launch.params.n);
    for (i, y) in trajectory(launch.params.n, t).into_iter().enumerate() {
        state.set(i, y);
    }
    launch.rail_motion(&state, t)
}

/// The shoes' deflection, rate and acceleration by central differences of u(ζ(t) + offset, t)
/// along the moving shoe: the total derivatives, with no formula of the engine's in them. The
/// paper convention drops the terms in ζ̇ u′ (rate) and ζ̈ u′ (acceleration), so they are taken
/// off for it, computed from u′ alone.
fn differenced_motion(launch: &Launch, t: f64) -> [[f64; 3]; 2] {
    let shoe = |c: usize, t: f64| {
        let z = launch.kinematics.at(t).z + c as f64 * launch.params.d;
        deflection(launch, t, z)
    };
    let st = launch.kinematics.at(t);
    // Central differences at h and h/2, combined by Richardson extrapolation (error O(h⁴)).
    let diffs = |c: usize, h: f64| {
        let (m, z0, p) = (shoe(c, t - h), shoe(c, t), shoe(c, t + h));
        ((p - m) / (2.0 * h), (p - 2.0 * z0 + m) / (h * h))
    };
    std::array::from_fn(|c| {
        let (h, z0) = (1e-4, shoe(c, t));
        let ((r1, a1), (r2, a2)) = (diffs(c, h), diffs(c, h / 2.0));
        let (mut rate, mut acc) = ((4.0 * r2 - r1) / 3.0, (4.0 * a2 - a1) / 3.0);
        if launch.options.conventions == Conventions::Paper {
            let u1 = slope(launch, t, st.z + c as f64 * launch.params.d);
            rate -= st.zd * u1;
            acc -= st.zdd * u1;
        }
        [z0, rate, acc]
    })
}

fn shoe_motion_error(engine: &ShoeMotion, reference: &[[f64; 3]; 2]) -> f64 {
    let mut worst: f64 = 0.0;
    for c in 0..2 {
        let got = [engine.u[c], engine.du[c], engine.acc[c]];
        for k in 0..3 {
            let scale = reference[c][k].abs().max(1e-3);
            worst = worst.max((got[k] - reference[c][k]).abs() / scale);
        }
    }
    worst
}

const MOTION_TOLERANCE: f64 = 1e-5;

#[test]
fn shoe_motion_is_the_total_derivative_of_the_deflection_under_the_shoe() {
    for conventions in [Conventions::Paper, Conventions::Consistent] {
        let launch = launch(&Params::default(), conventions);
        // On the ramp and after it (kept clear of t_b, where ζ⃛ jumps).
        for t in [0.05, 0.2, 0.35, 0.5] {
            let err =
                shoe_motion_error(&engine_motion(&launch, t), &differenced_motion(&launch, t));
            assert!(err < MOTION_TOLERANCE, "{conventions:?} t={t}: {err:e}");
        }
    }
}

/// The largest relative gap between a sample's forces (and tip-off pitch acceleration) and
/// Newton–Euler, for the rail motion `s`.
fn newton_euler_error(
    p: &Params,
    phase: Phase,
    s: &ShoeMotion,
    x: &Excitation,
    got: &Sample,
) -> f64 {
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs().max(1.0);
    let ne = NewtonEuler::new(p);
    // The truncated modes' share: the shoes accelerate by flex·(R, F) more, with the forces
    // the tracker returned (a fixed point of Newton–Euler).
    let [hrr, hrf, hff] = s.flex;
    match phase {
        Phase::TwoShoe => {
            let (gr, gf) = (got.rear_force, got.front_force.unwrap());
            let acc = [
                s.acc[0] + hrr * gr + hrf * gf,
                s.acc[1] + hrf * gr + hff * gf,
            ];
            let [r, f] = ne.two_shoe(acc, x);
            rel(got.rear_force, r).max(rel(got.front_force.unwrap(), f))
        }
        Phase::TipOff => {
            let (acc, r) = ne.pivot(s.acc[0] + hrr * got.rear_force, x);
            rel(got.rear_force, r).max(rel(got.pitch_acc.unwrap(), acc))
        }
    }
}

const FORCE_TOLERANCE: f64 = 1e-10;

/// Rail motions with sizeable accelerations under both shoes, with and without the truncated
/// modes' share, and excitations with and without a misaligned thrust.
fn cases() -> Vec<(ShoeMotion, Excitation)> {
    let st = State {
        z: 1.0,
        zd: 12.0,
        zdd: 30.0,
    };
    let motions = [[0.8, -1.7], [-2.5, 0.4], [3.0, 3.0]]
        .into_iter()
        .flat_map(|acc| {
            [[0.0; 3], [2e-5, -7e-6, 3e-5]].map(|flex| ShoeMotion {
                state: st,
                u: [0.004, -0.002],
                du: [0.03, 0.05],
                acc,
                flex,
            })
        })
        .collect::<Vec<_>>();
    let excitations = [
        Excitation::default(),
        Excitation {
            force: 250.0,
            moment: -140.0,
            ..Excitation::default()
        },
    ];
    motions
        .iter()
        .flat_map(|m| excitations.iter().map(move |x| (*m, *x)))
        .collect()
}

#[test]
fn contact_forces_and_the_pivot_satisfy_newton_euler() {
    let p = Params::default();
    for (s, x) in cases() {
        let mut tracker = Tracker::new(&p, Conventions::Consistent, 0.5);
        let two = tracker.sample(Phase::TwoShoe, 0.4, &s, &x);
        let err = newton_euler_error(&p, Phase::TwoShoe, &s, &x, &two);
        assert!(err < FORCE_TOLERANCE, "two-shoe {s:?} {x:?}: {err:e}");
        let tip = tracker.sample(Phase::TipOff, 0.5, &s, &x);
        let err = newton_euler_error(&p, Phase::TipOff, &s, &x, &tip);
        assert!(err < FORCE_TOLERANCE, "tip-off {s:?} {x:?}: {err:e}");
    }
}

#[test]
fn at_rest_the_shoes_carry_the_weight_component() {
    for conventions in [Conventions::Paper, Conventions::Consistent] {
        let p = Params::default();
        let (_, h) = tipoff::simulate_with_history(
            &p,
            Options {
                conventions,
                ..Options::default()
            },
        )
        .unwrap();
        let s = &h.samples[0];
        let weight = p.m * p.g * p.theta_e.cos();
        let carried = s.rear_force + s.front_force.unwrap();
        assert!(
            (carried - weight).abs() < 1e-9 * weight,
            "{conventions:?}: R + F = {carried} vs m g cos θ = {weight}"
        );
        // Statics of the rigid vehicle: the CG's share, R d1 = F (d − d1).
        let (r, f) = (s.rear_force, s.front_force.unwrap());
        assert!((r * p.d1 - f * (p.d - p.d1)).abs() < 1e-9 * weight * p.d);
    }
}

/// A dense, independent solution of the moving-mass problem: the modal beam loaded by the
/// contact forces, the forces from Newton–Euler for the vehicle, all N accelerations solved
/// together at every stage of a fine classical Runge–Kutta step. Nothing of the engine's
/// structured operators, its integrator or its vehicle formulas is used. Returns the
/// maximum |θ̄̇|, the pitch rate at t_R and the least rear and front forces, on the consistent
/// convention's total-derivative rates.
fn dense_moving_mass(p: &Params, v: f64, t_f: f64, t_r: f64) -> [f64; 4] {
    let n = p.n;
    let k: Vec<f64> = (1..=n)
        .map(|i| i as f64 * std::f64::consts::PI / p.l)
        .collect();
    let omega: Vec<f64> = k.iter().map(|k| k * k * (p.ei / p.rho_a).sqrt()).collect();
    let c = 2.0 / (p.rho_a * p.l);
    let ne = NewtonEuler::new(p);
    // The accelerations Ÿ at state (Y, V) with the rear shoe at z, the contact forces (R and F,
    // or R* pivoting) and the pivot's θ̈*.
    let solve = |z: f64, y: &DVector<f64>, vel: &DVector<f64>, front: bool| {
        let shoes: Vec<f64> = if front { vec![z, z + p.d] } else { vec![z] };
        // a_c = s_c·Ÿ + b_c: inertia, Coriolis and centripetal parts of d²u/dt² along the shoe.
        let s: Vec<DVector<f64>> = shoes
            .iter()
            .map(|x| DVector::from_iterator(n, k.iter().map(|k| (k * x).sin())))
            .collect();
        let b: Vec<f64> = shoes
            .iter()
            .map(|x| {
                (0..n)
                    .map(|i| {
                        2.0 * v * vel[i] * k[i] * (k[i] * x).cos()
                            - v * v * k[i] * k[i] * y[i] * (k[i] * x).sin()
                    })
                    .sum()
            })
            .collect();
        // Contact forces as affine functions of a: forces = f0 + F a.
        let (f0, fa) = ne.affine(shoes.len());
        // (I − c Σ_c s_c Σ_d F_cd s_dᵀ) Ÿ = −2ξωV − ω²Y + c Σ_c s_c (f0_c + Σ_d F_cd b_d).
        let mut m = DMatrix::<f64>::identity(n, n);
        let mut rhs = DVector::from_iterator(
            n,
            (0..n).map(|i| -2.0 * p.xi * omega[i] * vel[i] - omega[i] * omega[i] * y[i]),
        );
        for ci in 0..shoes.len() {
            let mut force0 = f0[ci];
            for di in 0..shoes.len() {
                m -= &s[ci] * s[di].transpose() * (c * fa[(ci, di)]);
                force0 += fa[(ci, di)] * b[di];
            }
            rhs += &s[ci] * (c * force0);
        }
        let acc = m.lu().solve(&rhs).unwrap();
        let mut a: Vec<f64> = (0..shoes.len()).map(|ci| s[ci].dot(&acc) + b[ci]).collect();
        let forces = DVector::from_iterator(
            shoes.len(),
            (0..shoes.len())
                .map(|ci| f0[ci] + (0..shoes.len()).map(|di| fa[(ci, di)] * a[di]).sum::<f64>()),
        );
        // The modes above N follow the loads statically; riding over them at v, the shoe at
        // x_c feels H_cd F_d more, H_cd = 4 v² Σ_{i > N} cos(k_i (x_c + x_d))/(EI L k_i²), from
        // the Fourier series Σ_{i ≥ 1} cos(iπ s/L)/(iπ/L)² = L²/6 − L s/2 + s²/4 (0 ≤ s ≤ 2L).
        // The forces solve F = f0 + F_a (a + H F); the beam keeps the N-mode forces.
        let h = DMatrix::from_fn(shoes.len(), shoes.len(), |ci, di| {
            let sum = shoes[ci] + shoes[di];
            let full = p.l * p.l / 6.0 - p.l * sum / 2.0 + sum * sum / 4.0;
            let kept: f64 = k.iter().map(|k| (k * sum).cos() / (k * k)).sum();
            4.0 * v * v * (full - kept) / (p.ei * p.l)
        });
        let lhs = DMatrix::<f64>::identity(shoes.len(), shoes.len()) - &fa * &h;
        let forces = lhs.lu().solve(&forces).unwrap();
        let extra = &h * &forces;
        for (a, e) in a.iter_mut().zip(extra.iter()) {
            *a += e;
        }
        let forces: Vec<f64> = forces.iter().copied().collect();
        let pitch_acc = if front {
            0.0
        } else {
            ne.pivot(a[0], &Excitation::default()).0
        };
        (acc, forces, pitch_acc)
    };
    // The deflection's total rate along a shoe at x: Σ (V sin + Y k v cos).
    let rate_at = |x: f64, y: &DVector<f64>, vel: &DVector<f64>| -> f64 {
        (0..n)
            .map(|i| vel[i] * (k[i] * x).sin() + y[i] * k[i] * v * (k[i] * x).cos())
            .sum()
    };
    // Static start under the weight alone.
    let f0 = ne.affine(2).0;
    let mut state = Motion {
        q: DVector::from_iterator(
            n,
            (0..n).map(|i| {
                c * (f0[0] * (k[i] * p.zeta_r).sin() + f0[1] * (k[i] * (p.zeta_r + p.d)).sin())
                    / (omega[i] * omega[i])
            }),
        ),
        v: DVector::zeros(n),
        pitch: 0.0,
        pitch_rate: 0.0,
    };
    let (mut max_rate, mut min_rear, mut min_front) = (0.0f64, f64::INFINITY, f64::INFINITY);
    let mut observe = |z: f64, s: &Motion, front: bool| {
        let (_, f, _) = solve(z, &s.q, &s.v, front);
        min_rear = min_rear.min(f[0]);
        let rate = if front {
            min_front = min_front.min(f[1]);
            (rate_at(z + p.d, &s.q, &s.v) - rate_at(z, &s.q, &s.v)) / p.d
        } else {
            s.pitch_rate
        };
        max_rate = max_rate.max(rate.abs());
        rate
    };
    // Two-shoe phase, then tip-off, where the pitch rate is integrated from θ̈*.
    for (front, t0, t1) in [(true, 0.0, t_f), (false, t_f, t_r)] {
        let steps = steps_for(t1 - t0, 2.5e-6);
        let h = (t1 - t0) / steps as f64;
        state.pitch_rate = observe(p.zeta_r + v * t0, &state, front);
        for i in 0..steps {
            let t = t0 + i as f64 * h;
            state = rk4(t, h, &state, |t, y, vel, _| {
                let (acc, _, pa) = solve(p.zeta_r + v * t, y, vel, front);
                (acc, pa)
            });
            state.pitch_rate = observe(p.zeta_r + v * (t + h), &state, front);
        }
    }
    [max_rate, state.pitch_rate, min_rear, min_front]
}

#[test]
fn a_moving_mass_matches_a_dense_newton_euler_solution() {
    // Table 1's vehicle (real mass and inertia) at a constant 20 m/s on an 8 m guideway.
    let p = Params {
        n: 6,
        dt: 2.5e-5,
        ..Params::default()
    };
    let v = 20.0;
    let o = Options {
        conventions: Conventions::Consistent,
        drive: Drive::Speed(v),
        ..Options::default()
    };
    let s = tipoff::simulate(&p, o).unwrap();
    let dense = dense_moving_mass(&p, v, s.t_front_off, s.t_rear_off);
    let engine = [
        s.max_pitch_rate,
        s.pitch_rate_at_tipoff,
        s.min_rear_force,
        s.min_front_force,
    ];
    for (name, (e, d)) in [
        "max_pitch_rate",
        "pitch_rate_at_tipoff",
        "min_rear_force",
        "min_front_force",
    ]
    .iter()
    .zip(engine.iter().zip(dense))
    {
        assert!(
            (e - d).abs() <= 2e-4 * d.abs(),
            "{name}: engine {e} vs dense {d} ({:.2e})",
            (e - d) / d
        );
    }
}

/// Each of three sign flips a review once made, applied to the engine's own output, would fail
/// the checks above; so the checks guard those terms (they are not satisfied whatever the sign).
#[test]
fn each_known_sign_flip_fails_these_checks() {
    let p = Params::default();
    let dv = Derived::new(&p);
    // 1. The rail acceleration in the tip-off pitch acceleration: r1/(J2 d)(ḡ + a_R).
    for (s, x) in cases() {
        let mut tracker = Tracker::new(&p, Conventions::Consistent, 0.0);
        let mut flipped = tracker.sample(Phase::TipOff, 0.0, &s, &x);
        flipped.pitch_acc = Some(
            dv.r1 / (dv.j2 * p.d) * (dv.gbar + x.force / p.m + s.acc[0])
                + x.moment / (p.m * dv.j2 * p.d * p.d),
        );
        let err = newton_euler_error(&p, Phase::TipOff, &s, &x, &flipped);
        assert!(err > 1e3 * FORCE_TOLERANCE, "flip 1 unseen: {err:e}");
    }
    // 2. The ζ̇²φ″ term of the shoe accelerations: + ζ̇² k² Y·s instead of − ζ̇² k² Y·s.
    let launch = launch(&p, Conventions::Consistent);
    let t = 0.35;
    let mut flipped = engine_motion(&launch, t);
    let zd = launch.kinematics.at(t).zd;
    for (c, x) in [flipped.state.z, flipped.state.z + p.d]
        .into_iter()
        .enumerate()
    {
        let centripetal: f64 = trajectory(p.n, t)
            .iter()
            .zip(&launch.modes.k)
            .map(|((y, _, _), k)| -zd * zd * k * k * y * (k * x).sin())
            .sum();
        flipped.acc[c] -= 2.0 * centripetal;
    }
    let err = shoe_motion_error(&flipped, &differenced_motion(&launch, t));
    assert!(err > 1e3 * MOTION_TOLERANCE, "flip 2 unseen: {err:e}");
    // 3. The J2 term of the front contact force: + J2 a_F instead of − J2 a_F.
    for (s, x) in cases() {
        let mut tracker = Tracker::new(&p, Conventions::Consistent, 0.5);
        let mut flipped = tracker.sample(Phase::TwoShoe, 0.4, &s, &x);
        let f = flipped.front_force.unwrap();
        flipped.front_force = Some(f + 2.0 * p.m * dv.j2 * s.acc[1]);
        let err = newton_euler_error(&p, Phase::TwoShoe, &s, &x, &flipped);
        assert!(err > 1e3 * FORCE_TOLERANCE, "flip 3 unseen: {err:e}");
    }
}
