//! Physics checks against the paper's printed numbers and against closed forms.

use tipoff::model::{
    Conventions, Derived, Drive, Guideway, Launch, Modes, Options, Params, Phase, SelfWeight,
    ThrustDirection,
};
use tipoff::solver::{Alpha, RHO_INF, Stepper};
use tipoff::{simulate, simulate_with_history};

fn rigid() -> Options {
    Options {
        guideway: Guideway::Rigid,
        ..Options::default()
    }
}

fn paper() -> Options {
    Options {
        conventions: Conventions::Paper,
        ..Options::default()
    }
}

#[test]
fn table_1_exit_times_match_the_paper() {
    let s = simulate(&Params::default(), paper()).unwrap();
    assert!(
        (s.t_front_off - 0.5136).abs() <= 1e-4,
        "t_F = {}",
        s.t_front_off
    );
    assert!(
        (s.t_rear_off - 0.6876).abs() <= 1e-4,
        "t_R = {}",
        s.t_rear_off
    );
    // The two-shoe phase's 0.51 s in 610 steps of 8e-4 and its last 25.6 ms in 256 of 1e-4;
    // the tip-off phase's 0.174 s in 2 043 steps of 8.5e-5 (the ringing's phase budget spent
    // on mode 4, 698 rad/s, which decays 3.6 e-folds by t_R) and 16 finer ones.
    assert!(s.steps > 2890 && s.steps < 2960, "{}", s.steps);
}

#[test]
fn rigid_guideway_pivots_at_constant_pitch_acceleration() {
    for conventions in [Conventions::Paper, Conventions::Consistent] {
        let p = Params::default();
        let (s, h) = simulate_with_history(
            &p,
            Options {
                conventions,
                ..rigid()
            },
        )
        .unwrap();
        let gbar = p.g * p.theta_e.cos();
        let closed = p.m * gbar * p.d1 / (p.j + p.m * p.d1 * p.d1);
        for row in &h.samples {
            match row.phase {
                Phase::TwoShoe => assert_eq!((row.pitch, row.pitch_rate), (0.0, 0.0)),
                Phase::TipOff => {
                    let acc = row.pitch_acc.unwrap();
                    assert!((acc - closed).abs() <= 1e-9 * closed, "{acc} vs {closed}");
                }
            }
        }
        let want = closed * (s.t_rear_off - s.t_front_off);
        assert!(
            (s.pitch_rate_at_tipoff - want).abs() <= 1e-9 * want,
            "{conventions:?}"
        );
        assert!((s.max_pitch_rate - want).abs() <= 1e-9 * want);
        let tau = s.t_rear_off - s.t_front_off;
        assert!((s.pitch_at_tipoff - 0.5 * closed * tau * tau).abs() <= 1e-9 * s.pitch_at_tipoff);
        assert!((Derived::new(&p).rigid_pitch_acceleration(p.d) - closed).abs() < 1e-12);
    }
}

#[test]
fn pseudo_rigid_guideway_converges_to_the_rigid_one() {
    for conventions in [Conventions::Paper, Conventions::Consistent] {
        let p = Params {
            ei: 1.2e15,
            ..Params::default()
        };
        let elastic = simulate(
            &p,
            Options {
                conventions,
                ..Options::default()
            },
        )
        .unwrap();
        let rigid = simulate(
            &p,
            Options {
                conventions,
                ..rigid()
            },
        )
        .unwrap();
        let rel = (elastic.max_pitch_rate / rigid.max_pitch_rate - 1.0).abs();
        assert!(
            rel < 2e-3,
            "{conventions:?}: {} vs {}",
            elastic.max_pitch_rate,
            rigid.max_pitch_rate
        );
    }
}

/// Deflection of a simply supported beam of span l under a point load w at a, at x.
fn point_load_deflection(ei: f64, l: f64, w: f64, a: f64, x: f64) -> f64 {
    let (x, a) = if x <= a { (x, a) } else { (l - x, l - a) };
    let b = l - a;
    w * b * x * (l * l - b * b - x * x) / (6.0 * ei * l)
}

#[test]
fn static_state_matches_closed_form_beam_deflection() {
    let p = Params {
        n: 50,
        ..Params::default()
    };
    let launch = Launch::new(&p, Options::default()).unwrap();
    let mut st = Stepper::new(&launch, Alpha::new(RHO_INF));
    st.start(&launch);
    let d = Derived::new(&p);
    let (rear, front) = (p.m * d.gbar * d.r2, p.m * d.gbar * d.r1);
    let modes = Modes::new(&p);
    let (mut s, mut kc) = (vec![0.0; p.n], vec![0.0; p.n]);
    for x in [0.1, 1.0, 2.6, 3.8, 4.0, 6.0, 7.5] {
        modes.shapes(x, &mut s, &mut kc);
        let series: f64 = s
            .iter()
            .enumerate()
            .map(|(i, s)| s * st.state.get(i).0)
            .sum();
        let closed = point_load_deflection(p.ei, p.l, rear, p.zeta_r, x)
            + point_load_deflection(p.ei, p.l, front, p.zeta_r + p.d, x);
        assert!(
            (series / closed - 1.0).abs() < 1e-3,
            "x = {x}: {series} vs {closed}"
        );
    }
    // The static state is an equilibrium: no acceleration at t = 0.
    assert!((0..p.n).all(|i| st.state.get(i).2.abs() < 1e-9));
}

/// q'' + 2ξω q' + ω² q = f sin(Ωt + φ), q(0) = q0, q'(0) = 0: the damped modal response.
fn modal_response(omega: f64, xi: f64, f: f64, big_omega: f64, phi: f64, q0: f64, t: f64) -> f64 {
    let den =
        (omega * omega - big_omega * big_omega).powi(2) + (2.0 * xi * omega * big_omega).powi(2);
    let (a1, b1) = (
        (omega * omega - big_omega * big_omega) * f / den,
        -2.0 * xi * omega * big_omega * f / den,
    );
    let qp = |t: f64| a1 * (big_omega * t + phi).sin() + b1 * (big_omega * t + phi).cos();
    let qpd0 = big_omega * (a1 * phi.cos() - b1 * phi.sin());
    let wd = omega * (1.0 - xi * xi).sqrt();
    let a = q0 - qp(0.0);
    let b = (-qpd0 + xi * omega * a) / wd;
    qp(t) + (-xi * omega * t).exp() * (a * (wd * t).cos() + b * (wd * t).sin())
}

#[test]
fn negligible_mass_at_constant_speed_is_frybas_moving_force() {
    // Paper validation case 1: a horizontal guideway and a vehicle too light to matter, so the
    // shoes are two constant forces moving at speed v (Frýba's moving-force problem).
    let p = Params {
        theta_e: 0.0,
        m: 1e-3,
        j: 1e-4,
        d: 0.5,
        d1: 0.2,
        zeta_r: 0.0,
        n: 20,
        ..Params::default()
    };
    let v = 20.0;
    let opts = Options {
        drive: Drive::Speed(v),
        ..Options::default()
    };
    let (_, h) = simulate_with_history(&p, opts).unwrap();
    let d = Derived::new(&p);
    let modes = Modes::new(&p);
    let forces = [(p.m * d.gbar * d.r2, 0.0), (p.m * d.gbar * d.r1, p.d)];
    let closed = |x: f64, t: f64| -> f64 {
        (0..p.n)
            .map(|i| {
                let k = modes.k[i];
                let q: f64 = forces
                    .iter()
                    .map(|&(w, x0)| {
                        let f = 2.0 * w / (p.rho_a * p.l);
                        let q0 = f * (k * x0).sin() / modes.omega[i].powi(2);
                        modal_response(modes.omega[i], p.xi, f, k * v, k * x0, q0, t)
                    })
                    .sum();
                q * (k * x).sin()
            })
            .sum()
    };
    let (mut worst, mut scale) = (0.0f64, 0.0f64);
    for row in h.samples.iter().filter(|r| r.phase == Phase::TwoShoe) {
        let u_rear = row.cg - d.r1 * p.d * row.pitch;
        let u_front = u_rear + p.d * row.pitch;
        for (u, x) in [(u_rear, row.zeta), (u_front, row.zeta + p.d)] {
            let want = closed(x, row.t);
            worst = worst.max((u - want).abs());
            scale = scale.max(want.abs());
        }
    }
    assert!(scale > 0.0);
    eprintln!("fryba rel err {:.3e}", worst / scale);
    assert!(
        worst / scale < 5e-3,
        "max error {:.3e} of max deflection {scale:.3e}",
        worst
    );
}

#[test]
fn converges_in_modes_and_at_second_order_in_time() {
    let run = |p: Params| simulate(&p, paper()).unwrap().max_pitch_rate;
    // The paper's ten modes against twenty, as its section 5 compares them.
    let base = Params {
        n: 10,
        ..Params::default()
    };
    let (n10, n20) = (run(base), run(Params { n: 20, ..base }));
    assert!(
        (n10 / n20 - 1.0).abs() < 1e-3,
        "N = 10: {n10}, N = 20: {n20}"
    );
    let [a, b, c] = [2e-4, 1e-4, 5e-5].map(|dt| run(Params { dt, ..base }));
    let order = ((a - b) / (b - c)).abs().log2();
    eprintln!("order {order} n10 {n10} n20 {n20}");
    assert!(
        (1.6..2.6).contains(&order),
        "observed order {order} from {a}, {b}, {c}"
    );
    assert!(
        ((b - c) / c).abs() < 2e-4,
        "dt = 1e-4 is within 2e-4 of dt/2"
    );
    // The consistent convention, the design default: as close at dt = 1e-4 (its observed order
    // is lower, about 1, but at the 1e-6 level).
    let run = |p: Params| simulate(&p, Options::default()).unwrap().max_pitch_rate;
    let (b, c) = (run(base), run(Params { dt: 5e-5, ..base }));
    assert!(((b - c) / c).abs() < 2e-5, "consistent: {b} vs {c}");
}

/// The AVX2 copy of the solver (where this CPU has it) and the portable copy compute the same
/// bits: every sample of the history, for both conventions and phases, several mode counts
/// (whole and partial groups) and the stiff guideway.
#[test]
fn every_compiled_copy_of_the_solver_computes_the_same_bits() {
    use tipoff::response::History;
    use tipoff::solver::{Isa, simulate_on};
    let runs = |isa: Isa| {
        let mut out = Vec::new();
        for conventions in [Conventions::Paper, Conventions::Consistent] {
            for (n, ei) in [
                (10, 1.2e7),
                (1, 1.2e7),
                (7, 1.2e7),
                (25, 1.2e7),
                (10, 1.2e15),
            ] {
                let p = Params {
                    n,
                    ei,
                    ..Params::default()
                };
                let options = Options {
                    conventions,
                    ..Options::default()
                };
                let launch = Launch::new(&p, options).unwrap();
                let mut h = History::default();
                simulate_on(isa, &launch, &mut h).unwrap();
                out.push(format!("{:?}", h.samples));
            }
        }
        out
    };
    if Isa::detect() == Isa::Portable {
        eprintln!(
            "every_compiled_copy_of_the_solver_computes_the_same_bits: skipped: this CPU runs \
             the portable copy only (no AVX2 and FMA), so there is no second copy to compare"
        );
        return;
    }
    let (portable, detected) = (runs(Isa::Portable), runs(Isa::detect()));
    for (i, (a, b)) in portable.iter().zip(&detected).enumerate() {
        assert!(
            a == b,
            "run {i} differs between the portable copy and {:?}",
            Isa::detect()
        );
    }
}

/// Misalignment on the rigid guideway after the ramp: θ̈* = r1/(J2 d)(ḡ + P sin δ/m) +
/// P e/(m J2 d²) is constant, so θ̄̇(t_R) = θ̈* (t_R − t_F); the contact forces of the two-shoe
/// phase follow eqs. (6)–(7) with f_T and M_T; and the axial force P cos δ sets the exit times.
#[test]
fn misaligned_thrust_on_the_rigid_guideway_has_its_closed_form() {
    for conventions in [Conventions::Paper, Conventions::Consistent] {
        for (delta, e) in [(0.0035, 0.0), (0.0, 0.004), (-0.002, 0.003)] {
            let p = Params {
                thrust_angle: delta,
                thrust_arm: e,
                ..Params::default()
            };
            let o = Options {
                conventions,
                ..rigid()
            };
            let (s, h) = simulate_with_history(&p, o.clone()).unwrap();
            let dv = Derived::new(&p);
            let (f, mt) = (p.p_max * delta.sin(), p.p_max * e);
            let closed =
                dv.r1 / (dv.j2 * p.d) * (dv.gbar + f / p.m) + mt / (p.m * dv.j2 * p.d * p.d);
            for row in &h.samples {
                match row.phase {
                    Phase::TipOff => {
                        let acc = row.pitch_acc.unwrap();
                        assert!((acc - closed).abs() <= 1e-9 * closed, "{acc} vs {closed}");
                    }
                    Phase::TwoShoe if row.t > p.t_b => {
                        // Eqs. (6)–(7) on a rigid rail (a = 0): the weight, f_T and M_T alone.
                        let g = dv.gbar + f / p.m;
                        let rear = p.m * (g * dv.r2 - mt / (p.m * p.d));
                        let front = p.m * (g * dv.r1 + mt / (p.m * p.d));
                        assert!((row.rear_force - rear).abs() < 1e-9 * rear);
                        assert!((row.front_force.unwrap() - front).abs() < 1e-9 * front);
                        assert_eq!((row.pitch, row.pitch_rate), (0.0, 0.0));
                    }
                    Phase::TwoShoe => {}
                }
            }
            let want = closed * (s.t_rear_off - s.t_front_off);
            assert!(
                (s.pitch_rate_at_tipoff - want).abs() <= 1e-9 * want,
                "{conventions:?} δ={delta} e={e}: {} vs {want}",
                s.pitch_rate_at_tipoff
            );
            // The exit times are those of the axial thrust P cos δ alone.
            let axial = Params {
                p_max: p.p_max * delta.cos(),
                ..Params::default()
            };
            let plain = simulate(&axial, o.clone()).unwrap();
            assert_eq!(
                (s.t_front_off, s.t_rear_off),
                (plain.t_front_off, plain.t_rear_off)
            );
        }
    }
}

/// Thrust along the body on the rigid guideway after the ramp: the normal thrust P (sin δ +
/// cos δ θ̄*) makes θ̈* = α + β θ̄*, β = d1 P cos δ/(J + m d1²), a linear ODE. From rest at t_F
/// (a straight rigid rail holds the vehicle level), θ̄̇* = (α/√β) sinh(√β τ) and θ̄* = (α/β)
/// (cosh(√β τ) − 1) in the consistent convention (to the step's second order); the paper's
/// eqs. (36)–(37) with the instantaneous θ̈* give θ̄* = ½ θ̈* τ², so θ̄* = ½ α τ²/(1 − ½ β τ²)
/// exactly. Table 1: 0.42836 rad/s at t_R.
#[test]
fn thrust_along_the_body_on_the_rigid_guideway_has_its_closed_form() {
    for (delta, e) in [(0.0, 0.0), (0.0035, 0.004)] {
        let p = Params {
            thrust_direction: ThrustDirection::Body,
            thrust_angle: delta,
            thrust_arm: e,
            ..Params::default()
        };
        let dv = Derived::new(&p);
        let pivot = dv.r1 / (dv.j2 * p.d);
        let alpha = pivot * (dv.gbar + p.p_max * delta.sin() / p.m)
            + p.p_max * e / (p.m * dv.j2 * p.d * p.d);
        let beta = p.d1 * p.p_max * delta.cos() / (p.j + p.m * p.d1 * p.d1);
        assert!((beta - pivot * p.p_max * delta.cos() / p.m).abs() < 1e-12 * beta);
        for conventions in [Conventions::Paper, Conventions::Consistent] {
            let o = Options {
                conventions,
                ..rigid()
            };
            let (s, h) = simulate_with_history(&p, o).unwrap();
            for row in h.samples.iter().filter(|r| r.phase == Phase::TipOff) {
                let tau = row.t - s.t_front_off;
                let (pitch, rate) = match conventions {
                    Conventions::Consistent => (
                        alpha / beta * ((beta.sqrt() * tau).cosh() - 1.0),
                        alpha / beta.sqrt() * (beta.sqrt() * tau).sinh(),
                    ),
                    Conventions::Paper => {
                        let pitch = 0.5 * alpha * tau * tau / (1.0 - 0.5 * beta * tau * tau);
                        (pitch, (alpha + beta * pitch) * tau)
                    }
                };
                let tol = match conventions {
                    Conventions::Consistent => 1e-7,
                    Conventions::Paper => 1e-12,
                };
                assert!(
                    (row.pitch - pitch).abs() <= tol * pitch.abs().max(1e-6),
                    "{conventions:?} t={}: pitch {} vs {pitch}",
                    row.t,
                    row.pitch
                );
                assert!(
                    (row.pitch_rate - rate).abs() <= tol * rate.abs().max(1e-6),
                    "{conventions:?} t={}: rate {} vs {rate}",
                    row.t,
                    row.pitch_rate
                );
                let acc = row.pitch_acc.unwrap();
                assert!((acc - (alpha + beta * row.pitch)).abs() <= 1e-12 * acc.abs());
            }
            if (delta, e, conventions) == (0.0, 0.0, Conventions::Consistent) {
                assert!((s.pitch_rate_at_tipoff - 0.42836).abs() < 5e-6, "{s:?}");
            }
        }
    }
}

/// The thrust along the rail (the default) is the paper's model bit for bit; along the body it
/// changes the response on both guideways.
#[test]
fn thrust_along_the_rail_changes_no_bit() {
    for guideway in [Guideway::Elastic, Guideway::Rigid] {
        let o = Options {
            guideway,
            ..Options::default()
        };
        let base = simulate_with_history(&Params::default(), o.clone()).unwrap();
        let rail = Params {
            thrust_direction: ThrustDirection::Rail,
            ..Params::default()
        };
        assert_eq!(
            simulate_with_history(&rail, o.clone()).unwrap().1.samples,
            base.1.samples
        );
        let body = Params {
            thrust_direction: ThrustDirection::Body,
            ..Params::default()
        };
        let b = simulate(&body, o).unwrap();
        assert!(
            b.max_pitch_rate > 1.04 * base.0.max_pitch_rate,
            "{guideway:?}"
        );
    }
}

/// An aligned thrust (δ = e = 0) is the paper's model bit for bit, on both guideways.
#[test]
fn zero_misalignment_changes_no_bit() {
    for guideway in [Guideway::Elastic, Guideway::Rigid] {
        for conventions in [Conventions::Paper, Conventions::Consistent] {
            let o = Options {
                conventions,
                guideway,
                ..Options::default()
            };
            let base = simulate_with_history(&Params::default(), o.clone()).unwrap();
            let zero = Params {
                thrust_angle: 0.0,
                thrust_arm: -0.0,
                ..Params::default()
            };
            assert_eq!(
                simulate_with_history(&zero, o.clone()).unwrap().1.samples,
                base.1.samples
            );
            // And a misaligned one changes the response (the terms are live).
            let tilted = Params {
                thrust_angle: 1e-3,
                ..Params::default()
            };
            let t = simulate(&tilted, o.clone()).unwrap();
            assert_ne!(
                t.max_pitch_rate, base.0.max_pitch_rate,
                "{guideway:?} {conventions:?}"
            );
        }
    }
}

/// A sinusoidal rail on the rigid guideway: in the two-shoe phase the vehicle follows the running
/// surface exactly, θ̄ = (r(ζ + d) − r(ζ))/d and θ̄̇ = ζ̇ (r′(ζ + d) − r′(ζ))/d, in both
/// conventions; and a zero amplitude changes no bit.
#[test]
fn a_sinusoidal_rail_on_the_rigid_guideway_has_its_closed_form() {
    for conventions in [Conventions::Paper, Conventions::Consistent] {
        let p = Params {
            rail_amplitude: 0.002,
            rail_wavelength: 2.3,
            rail_phase: 0.4,
            ..Params::default()
        };
        let o = Options {
            conventions,
            ..rigid()
        };
        let (_, h) = simulate_with_history(&p, o.clone()).unwrap();
        let k = 2.0 * std::f64::consts::PI / p.rail_wavelength;
        let r = |x: f64| p.rail_amplitude * (k * x + p.rail_phase).sin();
        let r1 = |x: f64| p.rail_amplitude * k * (k * x + p.rail_phase).cos();
        let mut checked = 0;
        for s in h.samples.iter().filter(|s| s.phase == Phase::TwoShoe) {
            let pitch = (r(s.zeta + p.d) - r(s.zeta)) / p.d;
            let rate = s.zeta_rate * (r1(s.zeta + p.d) - r1(s.zeta)) / p.d;
            assert!((s.pitch - pitch).abs() < 1e-15, "{conventions:?} t={}", s.t);
            assert!(
                (s.pitch_rate - rate).abs() < 1e-13,
                "{conventions:?} t={}",
                s.t
            );
            checked += 1;
        }
        assert!(checked > 500, "{checked} samples");
        let flat = Params {
            rail_wavelength: 2.3,
            rail_phase: 0.4,
            ..Params::default()
        };
        let plain = simulate_with_history(&Params::default(), o.clone())
            .unwrap()
            .1;
        assert_eq!(
            simulate_with_history(&flat, o.clone()).unwrap().1.samples,
            plain.samples
        );
    }
}

/// A motor file that repeats the paper's ramp (0 to P_max over t_b, then P_max until long after
/// tip-off) gives the ramp's results to 1e-12 in both conventions: the piecewise-cubic motion
/// and its per-piece exit roots are the closed forms' equals.
#[test]
fn a_thrust_table_repeating_the_ramp_reproduces_the_ramp() {
    use std::sync::Arc;
    use tipoff::model::ThrustCurve;
    let p = Params::default();
    let table = ThrustCurve::new(
        "ramp",
        vec![(p.t_b, p.p_max), (50.0, p.p_max), (50.001, 0.0)],
    )
    .unwrap();
    for conventions in [Conventions::Paper, Conventions::Consistent] {
        let run = |drive: Drive| {
            simulate(
                &p,
                Options {
                    conventions,
                    drive,
                    ..Options::default()
                },
            )
            .unwrap()
        };
        let (ramp, motor) = (
            run(Drive::Thrust),
            run(Drive::Motor(Arc::new(table.clone()))),
        );
        for (name, a, b) in [
            ("t_F", ramp.t_front_off, motor.t_front_off),
            ("t_R", ramp.t_rear_off, motor.t_rear_off),
            ("max_pitch_rate", ramp.max_pitch_rate, motor.max_pitch_rate),
            (
                "pitch_rate_at_tipoff",
                ramp.pitch_rate_at_tipoff,
                motor.pitch_rate_at_tipoff,
            ),
            ("exit_speed", ramp.exit_speed, motor.exit_speed),
            ("min_rear_force", ramp.min_rear_force, motor.min_rear_force),
            (
                "min_front_force",
                ramp.min_front_force,
                motor.min_front_force,
            ),
        ] {
            assert!(
                (a - b).abs() <= 1e-12 * a.abs(),
                "{conventions:?} {name}: ramp {a} vs table {b}"
            );
        }
        // thrust_scale scales either alike.
        let half = Params {
            thrust_scale: 0.8,
            ..p
        };
        let scaled = |drive: Drive| {
            simulate(
                &half,
                Options {
                    conventions,
                    drive,
                    ..Options::default()
                },
            )
            .unwrap()
            .t_rear_off
        };
        let (a, b) = (
            scaled(Drive::Thrust),
            scaled(Drive::Motor(Arc::new(table.clone()))),
        );
        assert!((a - b).abs() <= 1e-12 * a, "{a} vs {b}");
        assert!(a > ramp.t_rear_off);
    }
}

/// A motor that burns out before the vehicle leaves the rail, or never out-pushes the weight,
/// makes the point invalid with that reason.
#[test]
fn a_motor_that_cannot_launch_gives_an_invalid_point_with_its_reason() {
    use std::sync::Arc;
    use tipoff::model::ThrustCurve;
    let p = Params::default();
    let run = |points: Vec<(f64, f64)>| {
        let curve = ThrustCurve::new("short", points).unwrap();
        simulate(
            &p,
            Options {
                drive: Drive::Motor(Arc::new(curve)),
                ..Options::default()
            },
        )
        .unwrap_err()
        .to_string()
    };
    let stalls = run(vec![(0.01, 70000.0), (0.1, 70000.0), (0.11, 0.0)]);
    assert!(stalls.contains("the vehicle stops at t ="), "{stalls}");
    let weak = run(vec![(0.01, 5000.0), (1.0, 5000.0), (1.01, 0.0)]);
    assert!(
        weak.contains("does not exceed the weight component"),
        "{weak}"
    );
}

/// A random rail's sample spectrum, measured by projecting long records onto each cosine and
/// averaged over seeds, is S(Ω) = S0 Ω^(−w); its variance over the rail, averaged over seeds, is
/// Σ S ΔΩ, which converges to ∫ S dΩ as the bands narrow.
#[test]
fn a_random_rail_has_the_spectrum_and_rms_of_its_psd() {
    use tipoff::model::Components;
    let base = Params {
        rail_psd: 2e-7,
        rail_psd_exponent: 2.0,
        rail_components: 16,
        ..Params::default()
    };
    let s = |w: f64| base.rail_psd * w.powf(-base.rail_psd_exponent);
    let (len, dx) = (500.0, 0.05);
    let n = (len / dx) as usize;
    let seeds = 10;
    let mut estimate = vec![0.0; base.rail_components];
    let mut variance = 0.0;
    for seed in 0..seeds {
        let c = Components::new(&Params {
            rail_seed: seed,
            ..base
        });
        let r: Vec<f64> = (0..n).map(|i| c.at(i as f64 * dx).0).collect();
        variance += r.iter().map(|v| v * v).sum::<f64>() / n as f64 / seeds as f64;
        for (k, &w) in c.omega.iter().enumerate() {
            let (mut a, mut b) = (0.0, 0.0);
            for (i, v) in r.iter().enumerate() {
                let (sn, cs) = (w * i as f64 * dx).sin_cos();
                a += v * cs;
                b += v * sn;
            }
            let amp2 = (2.0 * a / n as f64).powi(2) + (2.0 * b / n as f64).powi(2);
            // One-sided PSD from a band's power: a²/2 = S ΔΩ.
            estimate[k] += 0.5 * amp2 / c.band / seeds as f64;
        }
    }
    let c = Components::new(&base);
    for (k, &w) in c.omega.iter().enumerate() {
        let rel = estimate[k] / s(w) - 1.0;
        assert!(
            rel.abs() < 0.03,
            "band {k} (Ω = {w:.3}): {} vs {}",
            estimate[k],
            s(w)
        );
    }
    assert!(
        (variance / c.variance() - 1.0).abs() < 0.03,
        "{variance} vs {}",
        c.variance()
    );
    // The bands' sum tends to the integral ∫ S0 Ω^-2 dΩ over [2π/λ_max, 2π/λ_min].
    let (lo, hi) = (
        std::f64::consts::TAU / base.rail_lambda_max,
        std::f64::consts::TAU / base.rail_lambda_min,
    );
    let integral = base.rail_psd * (1.0 / lo - 1.0 / hi);
    let fine = Components::new(&Params {
        rail_components: 4096,
        ..base
    });
    assert!(
        (fine.variance() / integral - 1.0).abs() < 1e-3,
        "{} vs {integral}",
        fine.variance()
    );
}

/// The running surface enters as the sinusoid does: a random rail and the self-weight sag
/// change the launch, zero levels change no bit, and the rigid guideway with only the sag
/// pitches by (r(ζ + d) − r(ζ))/d in the two-shoe phase.
#[test]
fn random_and_self_weight_rails_enter_the_launch() {
    let plain = simulate_with_history(&Params::default(), Options::default()).unwrap();
    let off = simulate_with_history(
        &Params {
            rail_psd: 0.0,
            rail_seed: 7,
            rail_self_weight: SelfWeight::Weightless,
            ..Params::default()
        },
        Options::default(),
    )
    .unwrap();
    assert_eq!(plain.1.samples, off.1.samples);
    let rough = simulate(
        &Params {
            rail_psd: 1e-7,
            ..Params::default()
        },
        Options::default(),
    )
    .unwrap();
    assert!((rough.max_pitch_rate / plain.0.max_pitch_rate - 1.0).abs() > 1e-4);
    let sag = Params {
        rail_self_weight: SelfWeight::Sag,
        ..Params::default()
    };
    let rigid = Options {
        guideway: Guideway::Rigid,
        ..Options::default()
    };
    let launch = Launch::new(&sag, rigid.clone()).unwrap();
    let (_, h) = simulate_with_history(&sag, rigid).unwrap();
    for row in h.samples.iter().filter(|r| r.phase == Phase::TwoShoe) {
        let want = (launch.rail(row.zeta + sag.d).0 - launch.rail(row.zeta).0) / sag.d;
        assert!((row.pitch - want).abs() < 1e-15, "{} vs {want}", row.pitch);
    }
}

/// A rail sagging under its own weight gives a rate that is smooth in the shoe spacing, also
/// where the front shoe's exit position rounds an ulp past L (L = 13.75 m, d = 3.00 m and
/// 3.06 m): the shoe leaving reads the rail's end, slope and all. It once read the zero past the
/// rail there, which took the rate from 0.174 to 0.271 rad/s and put islands in the design
/// chart (results/design-L-d-self-weight).
#[test]
fn a_sagging_rail_is_read_to_its_end_whatever_the_exit_rounds_to() {
    let rate = |d: f64| {
        let p = Params {
            xi: 0.03,
            theta_e: 0.5,
            rail_self_weight: SelfWeight::Sag,
            l: 13.75,
            d,
            ..Params::default()
        };
        let launch = Launch::new(&p, Options::default()).unwrap();
        let exit = launch.kinematics.at(launch.t_front_off).z + d;
        (
            simulate(&p, Options::default()).unwrap().max_pitch_rate,
            exit > p.l,
        )
    };
    for (d, h) in [(3.0, 0.01), (3.06, 0.01)] {
        let (r, past) = rate(d);
        // This spacing's exit rounds past the rail's end (the case this checks).
        assert!(past, "d = {d}");
        let mean = 0.5 * (rate(d - h).0 + rate(d + h).0);
        assert!((r / mean - 1.0).abs() < 1e-4, "d = {d}: {r} against {mean}");
    }
}

/// A measured profile that ends where the rail does covers the shoes' whole path, also where
/// (L − d) + d rounds an ulp past L (L = 7.3 m, d = 2.515 m and 2.525 m were refused as short).
#[test]
fn a_measured_profile_ending_at_the_rails_end_covers_every_exit() {
    let l = 7.3;
    let x: Vec<f64> = (0..=365).map(|i| l * i as f64 / 365.0).collect();
    let r = x.iter().map(|x| 1e-4 * (3.0 * x).sin()).collect();
    let profile = std::sync::Arc::new(tipoff::model::MeasuredRail::new("p", x, r).unwrap());
    let options = Options {
        rail_profile: Some(profile),
        ..Options::default()
    };
    for d in [2.51, 2.515, 2.52, 2.525] {
        assert!(
            ((l - d) + d > l) == [2.515, 2.525].contains(&d),
            "d = {d}: the exit's rounding"
        );
        let p = Params {
            l,
            d,
            ..Params::default()
        };
        Launch::new(&p, options.clone()).unwrap_or_else(|e| panic!("d = {d}: {e}"));
    }
    // A profile short of the exit by more than rounding is still refused.
    let p = Params {
        l: 7.3 + 1e-6,
        d: 2.515,
        ..Params::default()
    };
    assert!(Launch::new(&p, options).is_err());
}
