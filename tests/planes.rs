//! Pitch and yaw (docs/model.md, "Two planes"): the checks that need no oracle — the rail's roll
//! by 90° and 180° against the planar model, the rigid guideway's closed forms for a lateral
//! misalignment and a crosswind, the sign of every lateral input alone, the force reversal, and
//! the planar model's bits when nothing acts laterally.

use assert_cmd::cargo::cargo_bin;
use std::f64::consts::PI;
use std::process::Command;
use tipoff::model::{
    Conventions, Drive, Guideway, Launch, MeasuredRail, Options, Params, Phase, SelfWeight,
    ThrustDirection,
};
use tipoff::response::History;
use tipoff::{simulate, simulate_with_history};

fn deg(x: f64) -> f64 {
    x * PI / 180.0
}

fn options(conventions: Conventions, guideway: Guideway) -> Options {
    Options {
        conventions,
        guideway,
        ..Options::default()
    }
}

/// Every combination of convention and guideway.
fn every_setup() -> Vec<Options> {
    let mut out = Vec::new();
    for c in [Conventions::Paper, Conventions::Consistent] {
        for g in [Guideway::Elastic, Guideway::Rigid] {
            out.push(options(c, g));
        }
    }
    out
}

fn history(p: &Params, o: &Options) -> History {
    simulate_with_history(p, o.clone()).unwrap().1
}

/// `o` with a measured profile that is flat (zero everywhere): it adds nothing to either plane
/// but makes the surface rough, with `wavelength` its shortest (its closest knots half that
/// apart, exactly), which steps a run as any rough surface's with that wavelength is. The planar
/// model stepped like that is what a run over a lateral irregularity keeps in its pitch plane.
fn stepped_as_rough(o: &Options, wavelength: f64) -> Options {
    let x = vec![-2.0, 0.0, wavelength / 2.0, 40.0];
    let zero = vec![0.0; x.len()];
    Options {
        rail_profile: Some(std::sync::Arc::new(
            MeasuredRail::new("flat", x, zero).unwrap(),
        )),
        ..o.clone()
    }
}

/// The Table 1 vehicle's aerodynamic area and normal-force slope used in the studies (README,
/// "Pitch and yaw"); the centre of pressure is the caller's.
fn aero(p: Params) -> Params {
    Params {
        aero_area: 0.196,
        aero_cn_alpha: 10.0,
        ..p
    }
}

/// F_j = ½ ρ S C_Nα |V_air| W_j, from the frame written out afresh: the wind W_vec = W (−cos ψ,
/// sin ψ, 0) in (down-range, left, up), the rail's axis e1, and the roll's n and t.
fn wind_forces(p: &Params, zd: f64) -> [f64; 2] {
    let (w, psi, th, phi) = (p.wind_speed, p.wind_from, p.theta_e, p.rail_roll);
    let wv = [-w * psi.cos(), w * psi.sin(), 0.0];
    let e1 = [th.cos(), 0.0, th.sin()];
    let e2 = [0.0, -1.0, 0.0];
    let e3 = [th.sin(), 0.0, -th.cos()];
    let comb =
        |a: f64, u: [f64; 3], b: f64, v: [f64; 3]| std::array::from_fn(|i| a * u[i] + b * v[i]);
    let n: [f64; 3] = comb(phi.cos(), e3, phi.sin(), e2);
    let t: [f64; 3] = comb(phi.cos(), e2, -phi.sin(), e3);
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let air: [f64; 3] = std::array::from_fn(|i| wv[i] - zd * e1[i]);
    let speed = dot(air, air).sqrt();
    let q = 0.5 * p.air_density * p.aero_area * p.aero_cn_alpha * speed;
    [q * dot(wv, n), q * dot(wv, t)]
}

/// φ = 90° with EI_lateral = EI and J_yaw = J puts the planar problem into plane t: the yaw rate
/// is the planar pitch rate, sign reversed (gravity now points to −t), at every sample, and
/// plane n carries exactly nothing; in both conventions, on both guideways, with the two given
/// explicitly and left "as EI", "as J".
#[test]
fn a_rail_at_the_side_puts_the_planar_problem_into_the_yaw_plane() {
    let planar = Params::default();
    let given = Params {
        ei_lateral: Some(planar.ei),
        j_yaw: Some(planar.j),
        ..planar
    };
    for o in every_setup() {
        let flat = history(&planar, &o);
        assert!(flat.yaw.is_empty(), "nothing lateral: plane t is not run");
        for p in [planar, given] {
            let side = Params {
                rail_roll: deg(90.0),
                ..p
            };
            let h = history(&side, &o);
            assert_eq!(h.samples.len(), flat.samples.len());
            assert_eq!(h.yaw.len(), flat.samples.len());
            for ((n, t), f) in h.samples.iter().zip(&h.yaw).zip(&flat.samples) {
                assert_eq!((n.t, n.zeta, t.t), (f.t, f.zeta, f.t));
                assert!(
                    (t.pitch_rate.abs() - f.pitch_rate.abs()).abs() <= 1e-12,
                    "{o:?} t = {}: {} vs {}",
                    f.t,
                    t.pitch_rate,
                    f.pitch_rate
                );
                assert!((t.pitch + f.pitch).abs() <= 1e-12);
                assert!((t.rear_force + f.rear_force).abs() <= 1e-9);
                let nothing = [n.cg, n.cg_rate, n.pitch, n.pitch_rate, n.rear_force];
                assert!(nothing.iter().all(|&v| v == 0.0), "{o:?} t = {}", n.t);
                assert!(n.front_force.unwrap_or(0.0) == 0.0 && n.pitch_acc.unwrap_or(0.0) == 0.0);
            }
            let (s, f) = (
                simulate(&side, o.clone()).unwrap(),
                simulate(&planar, o.clone()).unwrap(),
            );
            assert_eq!(s.max_pitch_rate, 0.0);
            assert!((s.max_yaw_rate - f.max_pitch_rate).abs() <= 1e-12);
            assert!((s.max_angular_rate - f.max_pitch_rate).abs() <= 1e-12);
            assert_eq!(
                s.pull_off, 0.0,
                "no normal force at rest: nothing to reverse"
            );
        }
    }
}

/// φ = 180° (slung under the rail) is the planar model with ḡ → −ḡ. The model is linear in
/// ḡ, the thrust's transverse force and moment and the running surface together, so with a
/// misaligned thrust, a wavy rail and the thrust along the body it is exactly minus the planar
/// run with all of those reversed; plane t carries nothing (not run). The slung shoes hang with
/// negative forces at rest, which is no pull-off.
#[test]
fn a_slung_vehicle_is_the_planar_model_with_gravity_reversed() {
    let imperfect = Params {
        thrust_angle: 0.003,
        thrust_arm: 0.002,
        rail_amplitude: 0.001,
        rail_wavelength: 2.1,
        thrust_direction: ThrustDirection::Body,
        ..Params::default()
    };
    for o in every_setup() {
        for p in [Params::default(), imperfect] {
            let slung = Params {
                rail_roll: deg(180.0),
                ..p
            };
            let mirror = Params {
                thrust_angle: -p.thrust_angle,
                thrust_arm: -p.thrust_arm,
                rail_amplitude: -p.rail_amplitude,
                ..p
            };
            let (h, m) = (history(&slung, &o), history(&mirror, &o));
            assert!(h.yaw.is_empty());
            for (a, b) in h.samples.iter().zip(&m.samples) {
                assert_eq!(a.t, b.t);
                for (x, y, scale) in [
                    (a.pitch, b.pitch, 1.0),
                    (a.pitch_rate, b.pitch_rate, 1.0),
                    (a.cg, b.cg, 1.0),
                    (a.rear_force, b.rear_force, 1e4),
                    (
                        a.front_force.unwrap_or(0.0),
                        b.front_force.unwrap_or(0.0),
                        1e4,
                    ),
                ] {
                    assert!(
                        (x + y).abs() <= 1e-12 * scale,
                        "{o:?} t = {}: {x} vs {y}",
                        a.t
                    );
                }
            }
        }
        let s = simulate(
            &Params {
                rail_roll: deg(180.0),
                ..Params::default()
            },
            o.clone(),
        )
        .unwrap();
        assert!(s.min_rear_force < 0.0 && s.min_front_force < 0.0);
        assert_eq!(s.pull_off, 0.0, "{o:?}");
    }
}

/// A pull-off is a force reversal: on top of the rail a least force below 0, as before the
/// planes (the design the FE model sees pulling off, L = 12, d = 3, θ_E = 1.2); the same design
/// slung reverses the other way (its front force turns positive); by the rail's side the shoes
/// carry no normal force at rest, and none is a reversal.
#[test]
fn a_pull_off_is_a_force_reversal_in_any_roll() {
    let p = Params {
        l: 12.0,
        d: 3.0,
        theta_e: 1.2,
        ..Params::default()
    };
    let top = simulate(&p, Options::default()).unwrap();
    assert!(top.min_front_force < 0.0);
    assert_eq!(top.pull_off, 1.0);
    let slung = simulate(
        &Params {
            rail_roll: deg(180.0),
            ..p
        },
        Options::default(),
    )
    .unwrap();
    assert!(slung.min_front_force < 0.0 && slung.min_rear_force < 0.0);
    assert_eq!(slung.pull_off, 1.0);
    let side = simulate(
        &Params {
            rail_roll: deg(90.0),
            ..p
        },
        Options::default(),
    )
    .unwrap();
    assert_eq!(side.pull_off, 0.0);
    assert!(side.max_lateral_front_force > 0.0);
    // Table 1 holds on, in every roll.
    for roll in [0.0, 45.0, 90.0, 135.0, 180.0] {
        let r = Params {
            rail_roll: deg(roll),
            ..Params::default()
        };
        assert_eq!(
            simulate(&r, Options::default()).unwrap().pull_off,
            0.0,
            "{roll}"
        );
    }
}

/// A lateral misalignment on the rigid guideway after the ramp: ψ̈* = (m ḡ_t d1 + P sin δ_t d1 +
/// P e_t)/(J_yaw + m d1²) is constant (ḡ_t = 0 on an unrolled rail), so ψ̄̇(t_R) = ψ̈*(t_R − t_F)
/// and ψ̄(t_R) = ψ̈*(t_R − t_F)²/2; the yaw plane uses J_yaw; and the axial force P cos δ cos δ_t
/// sets the exit times.
#[test]
fn a_lateral_misalignment_on_the_rigid_guideway_has_its_closed_form() {
    for conventions in [Conventions::Paper, Conventions::Consistent] {
        let o = options(conventions, Guideway::Rigid);
        for (delta, e, roll) in [(0.004, 0.0, 0.0), (0.0, 0.003, 0.0), (-0.002, 0.004, 30.0)] {
            let p = Params {
                thrust_angle_lateral: delta,
                thrust_arm_lateral: e,
                j_yaw: Some(6100.0),
                rail_roll: deg(roll),
                ..Params::default()
            };
            let (s, h) = simulate_with_history(&p, o.clone()).unwrap();
            let gt = -p.g * p.theta_e.cos() * p.rail_roll.sin();
            let closed = (p.m * gt * p.d1 + p.p_max * delta.sin() * p.d1 + p.p_max * e)
                / (6100.0 + p.m * p.d1 * p.d1);
            for y in h.yaw.iter().filter(|y| y.phase == Phase::TipOff) {
                let acc = y.pitch_acc.unwrap();
                assert!(
                    (acc - closed).abs() <= 1e-9 * closed.abs(),
                    "{acc} vs {closed}"
                );
            }
            let tau = s.t_rear_off - s.t_front_off;
            assert!(
                (s.yaw_rate_at_tipoff - closed * tau).abs() <= 1e-9 * (closed * tau).abs(),
                "{conventions:?} δ_t = {delta}, e_t = {e}: {} vs {}",
                s.yaw_rate_at_tipoff,
                closed * tau
            );
            assert!(
                (s.yaw_at_tipoff - 0.5 * closed * tau * tau).abs() <= 1e-9 * s.yaw_at_tipoff.abs()
            );
            let axial = simulate(
                &Params {
                    thrust_scale: delta.cos(),
                    rail_roll: p.rail_roll,
                    ..Params::default()
                },
                o.clone(),
            )
            .unwrap();
            assert_eq!(
                (s.t_front_off, s.t_rear_off),
                (axial.t_front_off, axial.t_rear_off)
            );
            let both = s.pitch_rate_at_tipoff.hypot(s.yaw_rate_at_tipoff);
            assert!((s.angular_rate_at_tipoff - both).abs() <= 1e-15);
        }
    }
}

/// A crosswind at constant speed V on the rigid guideway: the airspeed is constant, so is the
/// aerodynamic force F_j at the centre of pressure, and in tip-off ψ̈* = (m ḡ_t d1 + F_t (d1 +
/// x_cp))/(J_yaw + m d1²), θ̈* = (m ḡ d1 + F_n (d1 + x_cp))/(J + m d1²); the rates at t_R are those
/// times t_R − t_F. The force comes from the frame written out in the test.
#[test]
fn a_crosswind_at_constant_speed_on_the_rigid_guideway_has_its_closed_form() {
    let v = 25.0;
    for conventions in [Conventions::Paper, Conventions::Consistent] {
        let o = Options {
            drive: Drive::Speed(v),
            ..options(conventions, Guideway::Rigid)
        };
        for (from, roll, cp) in [(90.0, 0.0, -1.0), (60.0, 0.0, 0.5), (200.0, 40.0, -3.0)] {
            let p = aero(Params {
                wind_speed: 12.0,
                wind_from: deg(from),
                rail_roll: deg(roll),
                aero_cp: cp,
                j_yaw: Some(5300.0),
                ..Params::default()
            });
            let s = simulate(&p, o.clone()).unwrap();
            let [f_n, f_t] = wind_forces(&p, v);
            let g = p.g * p.theta_e.cos();
            let (gn, gt) = (g * p.rail_roll.cos(), -g * p.rail_roll.sin());
            let arm = p.d1 + cp;
            let yaw = (p.m * gt * p.d1 + f_t * arm) / (5300.0 + p.m * p.d1 * p.d1);
            let pitch = (p.m * gn * p.d1 + f_n * arm) / (p.j + p.m * p.d1 * p.d1);
            let tau = s.t_rear_off - s.t_front_off;
            for (got, want) in [
                (s.yaw_rate_at_tipoff, yaw * tau),
                (s.pitch_rate_at_tipoff, pitch * tau),
            ] {
                assert!(
                    (got - want).abs() <= 1e-9 * want.abs().max(1e-3),
                    "{conventions:?} from {from}, roll {roll}: {got} vs {want}"
                );
            }
        }
    }
    // The same through `simulate --rigid --speed`, to the bit.
    let p = aero(Params {
        wind_speed: 12.0,
        wind_from: deg(90.0),
        aero_cp: -1.0,
        ..Params::default()
    });
    let o = Options {
        drive: Drive::Speed(v),
        ..options(Conventions::Consistent, Guideway::Rigid)
    };
    let want = simulate(&p, o).unwrap().yaw_rate_at_tipoff;
    let out = Command::new(cargo_bin!("tipoff"))
        .args(["simulate", "--json", "--rigid", "--speed", "25"])
        .args([
            "--set",
            "aero_area=0.196",
            "--set",
            "aero_cn_alpha=10",
            "--set",
            "aero_cp=-1",
        ])
        .args(["--set", "wind_speed=12", "--set", "wind_from=90deg"])
        .output()
        .unwrap();
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(json["yaw_rate_at_tipoff"].as_f64(), Some(want));
    assert!(want < 0.0);
}

/// Each lateral input alone moves the response the way the frame's signs say.
#[test]
fn every_lateral_input_alone_moves_the_yaw_the_way_its_sign_says() {
    let o = Options::default();
    let yaw = |p: Params| simulate(&p, o.clone()).unwrap().yaw_rate_at_tipoff;
    // A wind from the right blows to the left (−t); with the centre of pressure ahead of the
    // rear shoe (the pivot in tip-off) the nose yaws downwind, to the left; behind the rear
    // shoe (x_cp < −d1), into the wind. On the elastic guideway as on the rigid one.
    let right = |cp: f64| {
        aero(Params {
            wind_speed: 10.0,
            wind_from: deg(90.0),
            aero_cp: cp,
            ..Params::default()
        })
    };
    for g in [Guideway::Elastic, Guideway::Rigid] {
        let o = options(Conventions::Consistent, g);
        let at = |p: Params| simulate(&p, o.clone()).unwrap();
        assert!(at(right(-1.0)).yaw_rate_at_tipoff < 0.0, "{g:?}");
        assert!(at(right(1.0)).yaw_rate_at_tipoff < 0.0, "{g:?}");
        assert!(at(right(-3.5)).yaw_rate_at_tipoff > 0.0, "{g:?}");
        let left = Params {
            wind_from: deg(-90.0),
            ..right(-1.0)
        };
        assert!(at(left).yaw_rate_at_tipoff > 0.0, "{g:?}");
    }
    // A tail wind presses the vehicle towards the rail (W_n > 0): both shoes carry more, at
    // rest and on the way; a head wind lifts it.
    let calm = Launch::new(&aero(Params::default()), o.clone()).unwrap();
    let blown = |from: f64| {
        aero(Params {
            wind_speed: 10.0,
            wind_from: deg(from),
            ..Params::default()
        })
    };
    let rest = calm.static_forces();
    let tail = Launch::new(&blown(180.0), o.clone())
        .unwrap()
        .static_forces();
    let head = Launch::new(&blown(0.0), o.clone()).unwrap().static_forces();
    assert!(tail[0] > rest[0] && tail[1] > rest[1], "{tail:?} {rest:?}");
    assert!(head[0] < rest[0] && head[1] < rest[1], "{head:?} {rest:?}");
    let (t, h, c) = (
        simulate(&blown(180.0), o.clone()).unwrap(),
        simulate(&blown(0.0), o.clone()).unwrap(),
        simulate(&aero(Params::default()), o.clone()).unwrap(),
    );
    assert!(t.min_front_force > c.min_front_force && h.min_front_force < c.min_front_force);
    // Neither a head nor a tail wind has a lateral component on an unrolled rail.
    assert!(
        Launch::new(&blown(180.0), o.clone())
            .unwrap()
            .lateral
            .is_none()
    );
    assert_eq!((t.max_yaw_rate, h.max_yaw_rate), (0.0, 0.0));
    // The thrust turned towards +t, or its line offset to give a nose-to-+t moment: +t yaw.
    assert!(
        yaw(Params {
            thrust_angle_lateral: 0.003,
            ..Params::default()
        }) > 0.0
    );
    assert!(
        yaw(Params {
            thrust_angle_lateral: -0.003,
            ..Params::default()
        }) < 0.0
    );
    assert!(
        yaw(Params {
            thrust_arm_lateral: 0.003,
            ..Params::default()
        }) > 0.0
    );
    // The rail at the vehicle's right: gravity pulls towards −t (down), the nose falls that way.
    assert!(
        yaw(Params {
            rail_roll: deg(90.0),
            ..Params::default()
        }) < 0.0
    );
    assert!(
        yaw(Params {
            rail_roll: deg(-90.0),
            ..Params::default()
        }) > 0.0
    );
}

/// A lateral sinusoid on the rigid guideway: the vehicle follows it in the two-shoe phase,
/// ψ̄ = (r_t(ζ + d) − r_t(ζ))/d and ψ̄̇ = ζ̇ (r_t′(ζ + d) − r_t′(ζ))/d, and the pitch plane is the
/// planar model's, bit for bit; a measured profile's r_lateral column of the same sinusoid gives
/// the same yaw to the spline's accuracy.
#[test]
fn a_lateral_rail_on_the_rigid_guideway_has_its_closed_form() {
    let (a, lambda, phase) = (0.0015, 1.9, 0.7);
    let p = Params {
        rail_lateral_amplitude: a,
        rail_lateral_wavelength: lambda,
        rail_lateral_phase: phase,
        ..Params::default()
    };
    let k = 2.0 * PI / lambda;
    let r = |x: f64| a * (k * x + phase).sin();
    let r1 = |x: f64| a * k * (k * x + phase).cos();
    for conventions in [Conventions::Paper, Conventions::Consistent] {
        let o = options(conventions, Guideway::Rigid);
        let h = history(&p, &o);
        let planar = history(&Params::default(), &stepped_as_rough(&o, lambda));
        assert_eq!(h.samples, planar.samples);
        let mut checked = 0;
        for s in h.yaw.iter().filter(|s| s.phase == Phase::TwoShoe) {
            let yaw = (r(s.zeta + p.d) - r(s.zeta)) / p.d;
            let rate = s.zeta_rate * (r1(s.zeta + p.d) - r1(s.zeta)) / p.d;
            assert!((s.pitch - yaw).abs() < 1e-15, "{conventions:?} t = {}", s.t);
            assert!(
                (s.pitch_rate - rate).abs() < 1e-13,
                "{conventions:?} t = {}",
                s.t
            );
            checked += 1;
        }
        assert!(checked > 500, "{checked} samples");
    }
    // The same surface measured every 2 cm, on the elastic guideway, both at steps of 2e-4
    // (the measured profile's 4 cm shortest wavelength asks for them; the sine's would not).
    let x: Vec<f64> = (0..=410).map(|i| -0.1 + i as f64 * 0.02).collect();
    let zero = vec![0.0; x.len()];
    let lateral: Vec<f64> = x.iter().map(|&x| r(x)).collect();
    let measured = MeasuredRail::new("m", x, zero)
        .and_then(|m| m.with_lateral(lateral))
        .unwrap();
    let o = Options {
        rail_profile: Some(std::sync::Arc::new(measured)),
        ..Options::default()
    };
    let fine = |p: Params| Params { dt: 2e-4, ..p };
    let (m, s) = (
        simulate(&fine(Params::default()), o).unwrap(),
        simulate(&fine(p), Options::default()).unwrap(),
    );
    assert!(
        (m.max_yaw_rate / s.max_yaw_rate - 1.0).abs() < 1e-4,
        "{} vs {}",
        m.max_yaw_rate,
        s.max_yaw_rate
    );
    assert!((m.max_pitch_rate / s.max_pitch_rate - 1.0).abs() < 1e-9);
}

/// The lateral random rail takes its own stream of rail_seed: given alone it yaws the vehicle
/// and leaves the pitch plane the planar model's; given beside the vertical one of the same level
/// it is another profile (the two planes' responses differ), and one seed fixes both.
#[test]
fn the_lateral_random_rail_is_its_own_profile() {
    let o = Options::default();
    let lateral = Params {
        rail_lateral_psd: 1e-7,
        rail_seed: 5,
        ..Params::default()
    };
    let (s, h) = simulate_with_history(&lateral, o.clone()).unwrap();
    assert!(s.max_yaw_rate > 0.0);
    assert_eq!(
        h.samples,
        history(
            &Params::default(),
            &stepped_as_rough(&o, lateral.rail_lambda_min)
        )
        .samples
    );
    // The vertical profile of the same level and seed: the model is linear, so its share of
    // the pitch (the run less the smooth rail's) would be the yaw if the profiles were one.
    let vertical = Params {
        rail_psd: 1e-7,
        rail_seed: 5,
        ..Params::default()
    };
    let (v, flat) = (history(&vertical, &o), history(&Params::default(), &o));
    let (mut apart, mut scale) = (0.0f64, 0.0f64);
    for ((a, f), y) in v.samples.iter().zip(&flat.samples).zip(&h.yaw) {
        let share = a.pitch_rate - f.pitch_rate;
        apart = apart.max((share - y.pitch_rate).abs());
        scale = scale.max(share.abs()).max(y.pitch_rate.abs());
    }
    assert!(apart > 0.3 * scale, "{apart} of {scale}");
    // And one seed gives one pair of profiles.
    let again = history(&lateral, &o);
    assert_eq!(again.yaw, h.yaw);
}

/// The rail's own weight bends both planes: by its side the lateral sag alone (plane n gets
/// none), with EI_lateral's stiffness.
#[test]
fn the_rail_sags_in_the_plane_its_weight_bends() {
    let o = Options::default();
    let side = Params {
        rail_roll: deg(90.0),
        ..Params::default()
    };
    let sag = Params {
        rail_self_weight: SelfWeight::Sag,
        ..side
    };
    let (plain, sagged) = (history(&side, &o), history(&sag, &o));
    assert_eq!(plain.samples, sagged.samples, "no sag in plane n");
    assert_ne!(plain.yaw, sagged.yaw);
    let soft = Params {
        ei_lateral: Some(3e6),
        ..sag
    };
    let stiff = simulate(&sag, o.clone()).unwrap().max_yaw_rate;
    assert_ne!(simulate(&soft, o.clone()).unwrap().max_yaw_rate, stiff);
}

/// With nothing lateral plane t is not run, and every new parameter at a value that acts on
/// nothing leaves the planar model's summary and history bit for bit: the roll a whole turn,
/// EI_lateral and J_yaw given as anything, a wind without an aerodynamic area or an area
/// without a wind, a lateral wavelength without an amplitude, a head wind's zero lateral share.
#[test]
fn nothing_lateral_changes_no_bit() {
    for o in every_setup() {
        let (base, h) = simulate_with_history(&Params::default(), o.clone()).unwrap();
        assert!(h.yaw.is_empty());
        let quiet = [
            Params {
                rail_roll: deg(360.0),
                ei_lateral: Some(1e5),
                j_yaw: Some(1.0),
                ..Params::default()
            },
            Params {
                wind_speed: 15.0,
                wind_from: deg(70.0),
                air_density: 1.1,
                ..Params::default()
            },
            Params {
                aero_area: 0.5,
                aero_cn_alpha: 12.0,
                aero_cp: -1.0,
                wind_from: deg(45.0),
                ..Params::default()
            },
            Params {
                rail_lateral_wavelength: 0.7,
                rail_lateral_phase: 1.0,
                thrust_angle_lateral: 0.0,
                ..Params::default()
            },
        ];
        for p in quiet {
            assert!(
                Launch::new(&p, o.clone()).unwrap().lateral.is_none(),
                "{p:?}"
            );
            let (s, g) = simulate_with_history(&p, o.clone()).unwrap();
            assert_eq!(s, base, "{o:?}");
            assert_eq!((g.samples, g.yaw.len()), (h.samples.clone(), 0));
        }
        let s = base;
        assert_eq!(
            (s.max_yaw_rate, s.yaw_rate_at_tipoff, s.yaw_at_tipoff),
            (0.0, 0.0, 0.0)
        );
        assert_eq!(s.max_angular_rate, s.max_pitch_rate);
        assert_eq!(s.angular_rate_at_tipoff, s.pitch_rate_at_tipoff.abs());
        assert_eq!(
            (s.max_lateral_rear_force, s.max_lateral_front_force),
            (0.0, 0.0)
        );
    }
}

/// The total rate is formed sample by sample: its maximum lies between the larger of the two
/// planes' maxima and their root sum square, and is the maximum of the history's own column.
#[test]
fn the_total_rate_is_formed_sample_by_sample() {
    let p = aero(Params {
        rail_roll: deg(30.0),
        thrust_angle_lateral: 0.002,
        wind_speed: 8.0,
        wind_from: deg(120.0),
        aero_cp: -1.0,
        ..Params::default()
    });
    let (s, h) = simulate_with_history(&p, Options::default()).unwrap();
    assert!(s.max_angular_rate >= s.max_pitch_rate.max(s.max_yaw_rate));
    assert!(s.max_angular_rate <= s.max_pitch_rate.hypot(s.max_yaw_rate) * (1.0 + 1e-15));
    let column = h
        .columns()
        .iter()
        .position(|c| *c == "angular_rate")
        .unwrap();
    let most = (0..h.samples.len())
        .map(|i| h.record(i)[column].parse::<f64>().unwrap())
        .fold(0.0, f64::max);
    assert_eq!(most, s.max_angular_rate);
}

/// `tipoff simulate --json --set NAME=VALUE` takes every new name (angles in degrees), refuses
/// bad values naming the field and range, and says when a wind cannot load the vehicle.
#[test]
fn the_command_line_takes_the_new_parameters() {
    let run = |args: &[&str]| {
        let out = Command::new(cargo_bin!("tipoff"))
            .args(["simulate", "--json"])
            .args(args.iter().flat_map(|a| ["--set", a]))
            .output()
            .unwrap();
        (
            out.status.success(),
            out.stdout,
            String::from_utf8_lossy(&out.stderr).to_string(),
        )
    };
    let json = |stdout: &[u8]| -> serde_json::Value { serde_json::from_slice(stdout).unwrap() };
    let (ok, planar, _) = run(&[]);
    assert!(ok);
    let (ok, side, _) = run(&["rail_roll=90deg", "EI_lateral=1.2e7", "J_yaw=4700"]);
    assert!(ok);
    let (planar, side) = (json(&planar), json(&side));
    assert_eq!(side["max_yaw_rate"], planar["max_pitch_rate"]);
    assert_eq!(side["max_pitch_rate"], 0.0);
    let (ok, out, _) = run(&[
        "wind_speed=5",
        "wind_from=90deg",
        "air_density=1.2",
        "aero_cn_alpha=8",
        "aero_cp=-0.5",
        "thrust_angle_lateral=0.1deg",
        "thrust_arm_lateral=0.001",
        "rail_lateral_amplitude=0.001",
        "rail_lateral_wavelength=2",
        "rail_lateral_phase=30deg",
        "rail_lateral_psd=1e-8",
    ]);
    assert!(ok);
    let v = json(&out);
    assert!(
        v["notes"][0]
            .as_str()
            .unwrap()
            .contains("no aerodynamic load acts"),
        "{v}"
    );
    for name in [
        "max_yaw_rate",
        "yaw_rate_at_tipoff",
        "yaw_at_tipoff",
        "max_angular_rate",
        "angular_rate_at_tipoff",
        "max_lateral_rear_force",
        "max_lateral_front_force",
    ] {
        assert!(v[name].as_f64().is_some_and(|x| x != 0.0), "{name}: {v}");
    }
    for (bad, want) in [
        ("wind_speed=-1", "wind_speed = -1: a finite number >= 0 m/s"),
        (
            "aero_area=-0.1",
            "aero_area = -0.1: a finite number >= 0 m²",
        ),
        (
            "aero_cn_alpha=-2",
            "aero_cn_alpha = -2: a finite number >= 0 1/rad",
        ),
        (
            "air_density=-1",
            "air_density = -1: a finite number >= 0 kg/m³",
        ),
        ("EI_lateral=0", "EI_lateral = 0: a finite number > 0 N·m²"),
        ("J_yaw=-5", "J_yaw = -5: a finite number > 0 kg·m²"),
    ] {
        let (ok, _, err) = run(&[bad]);
        assert!(!ok && err.contains(want), "{bad}: {err}");
    }
    let (ok, _, _) = run(&["rail_roll=1e300"]);
    assert!(ok, "any finite roll");
}

/// With a rail as stiff sideways as up and down and a vehicle as stiff in yaw as in pitch, the
/// roll only shares gravity between two copies of the planar model (θ̄̇ = cos φ Θ, ψ̄̇ = −sin φ Θ):
/// the total rate is the planar one at every roll, while the pitch and yaw trade places.
#[test]
fn an_isotropic_rail_gives_the_same_total_rate_in_any_roll() {
    let planar = simulate(&Params::default(), Options::default()).unwrap();
    for roll in [15.0, 30.0, 45.0, 75.0, 120.0, 200.0, 310.0] {
        let s = simulate(
            &Params {
                rail_roll: deg(roll),
                ..Params::default()
            },
            Options::default(),
        )
        .unwrap();
        let rel = (s.max_angular_rate / planar.max_pitch_rate - 1.0).abs();
        assert!(
            rel < 1e-12,
            "{roll}: {} vs {}",
            s.max_angular_rate,
            planar.max_pitch_rate
        );
        let (c, sn) = (deg(roll).cos(), deg(roll).sin());
        assert!((s.max_pitch_rate - c.abs() * planar.max_pitch_rate).abs() < 1e-12);
        assert!((s.max_yaw_rate - sn.abs() * planar.max_pitch_rate).abs() < 1e-12);
    }
}
