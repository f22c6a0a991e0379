//! The burning vehicle (docs/model.md, "The burning vehicle") end to end: the rocket equation's
//! exit times against a high-order reference written here from the thrust data alone, the rigid
//! guideway's closed form by quadrature (pitch and yaw), the elastic reference figures, the bits
//! of every constant-mass motor run from before depletion existed, the refusals, and a sampling
//! study that disperses the burn.

mod common;

use common::burn::{Thrust, vehicle_at};
use common::cli::{rows, run, stderr, sweep_ok, write_spec};
use std::f64::consts::PI;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use tipoff::model::{Conventions, Depletion, Drive, Guideway, Launch, Options, Params};

/// The exit times [t_F, t_R] of the rocket equation ζ̈ = P cos δ cos δ_t / m(t) − g sin θ_E,
/// m(t) = m − I(t)/c_e: the hold-down's end (consistent) by bisection, then classical
/// Runge–Kutta in steps of at most 1e-5 s that never straddle a corner of the thrust, and each
/// exit found by bisection on the length of the step that crosses it.
fn reference_exits(p: &Params, thrust: &Thrust, c_e: f64, conventions: Conventions) -> [f64; 2] {
    let axial = p.thrust_angle.cos() * p.thrust_angle_lateral.cos();
    let w = p.g * p.theta_e.sin();
    let mass = |t: f64| p.m - thrust.impulse(t) / c_e;
    let f = |t: f64| axial * thrust.at(t) / mass(t) - w;
    let targets = match conventions {
        Conventions::Paper => [p.l - p.zeta_r - p.d, p.l - p.zeta_r],
        Conventions::Consistent => [p.l - p.d, p.l],
    };
    let mut t = 0.0;
    if conventions == Conventions::Consistent {
        // The first instant the thrust exceeds the weight component of what is left.
        let lifts = |t: f64| axial * thrust.at(t) > w * mass(t);
        while !lifts(t + 1e-4) {
            t += 1e-4;
        }
        let (mut lo, mut hi) = (t, t + 1e-4);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if lifts(mid) { hi = mid } else { lo = mid }
        }
        t = lo;
    }
    let breaks = thrust.breaks();
    let (mut z, mut v) = (p.zeta_r, 0.0);
    // One step of length h from (t, z, v): for ζ̈ = f(t), RK4 is Simpson's rule on v.
    let step = |t: f64, z: f64, v: f64, h: f64| {
        let (f0, fm, f1) = (f(t), f(t + 0.5 * h), f(t + h));
        (
            z + h * v + h * h / 6.0 * (f0 + 2.0 * fm),
            v + h / 6.0 * (f0 + 4.0 * fm + f1),
        )
    };
    let mut out = [f64::NAN; 2];
    let mut k = 0;
    while k < 2 {
        let next = breaks
            .iter()
            .copied()
            .find(|&b| b > t + 1e-15)
            .unwrap_or(f64::INFINITY);
        let h = 1e-5f64.min(next - t);
        let (z1, v1) = step(t, z, v, h);
        while k < 2 && z1 >= targets[k] {
            let (mut lo, mut hi) = (0.0, h);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if step(t, z, v, mid).0 < targets[k] {
                    lo = mid
                } else {
                    hi = mid
                }
            }
            out[k] = t + hi;
            k += 1;
        }
        (t, z, v) = (t + h, z1, v1);
        assert!(t < 20.0, "the reference never leaves the rail");
    }
    out
}

fn motor(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("sweeps/motors/{name}.eng"))
}

fn options(drive: &Drive, conventions: Conventions, guideway: Guideway) -> Options {
    Options {
        drive: drive.clone(),
        conventions,
        guideway,
        ..Options::default()
    }
}

/// The drive, the thrust the test reads and the exhaust velocity of a case: the ramp with a
/// given c_e, or a motor file with c_e given or taken as its impulse over its propellant.
fn case(p: &Params, motor_file: Option<&str>) -> (Drive, Thrust, f64) {
    match motor_file {
        None => (Drive::Thrust, Thrust::ramp(p), p.exhaust_velocity),
        Some(name) => {
            let path = motor(name);
            let (thrust, propellant) = Thrust::eng(&path, p.thrust_scale);
            let curve = tipoff::motor::load(path.to_str().unwrap()).unwrap();
            let c_e = if p.exhaust_velocity > 0.0 {
                p.exhaust_velocity
            } else {
                thrust.total() / p.thrust_scale / propellant
            };
            (Drive::Motor(Arc::new(curve)), thrust, c_e)
        }
    }
}

/// t_F and t_R of the rocket equation within 1e-9 s of the reference: the ramp and each motor,
/// both conventions, with the exhaust velocity given and read from the file, a scaled and a
/// misaligned thrust.
#[test]
fn the_exit_times_are_the_rocket_equations() {
    let table1 = Params::default();
    let cases = [
        (
            Params {
                exhaust_velocity: 800.0,
                ..table1
            },
            None,
        ),
        (
            Params {
                exhaust_velocity: 300.0,
                thrust_scale: 1.3,
                thrust_angle: 0.1,
                thrust_angle_lateral: -0.05,
                ..table1
            },
            None,
        ),
        (table1, Some("boost-sustain")),
        (table1, Some("regressive")),
        (
            Params {
                l: 14.0,
                d: 2.8,
                ..table1
            },
            Some("progressive"),
        ),
        (
            Params {
                exhaust_velocity: 1200.0,
                thrust_scale: 0.9,
                ..table1
            },
            Some("boost-sustain"),
        ),
    ];
    for (p, file) in cases {
        let (drive, thrust, c_e) = case(&p, file);
        for conventions in [Conventions::Paper, Conventions::Consistent] {
            let launch = Launch::new(&p, options(&drive, conventions, Guideway::Elastic)).unwrap();
            let want = reference_exits(&p, &thrust, c_e, conventions);
            let got = [launch.t_front_off, launch.t_rear_off];
            eprintln!("{file:?} {conventions:?}: {got:?} vs reference {want:?}");
            for (g, w) in got.iter().zip(want) {
                assert!((g - w).abs() < 1e-9, "{file:?} {conventions:?}: {g} vs {w}");
            }
            // And the burnt mass at t_R is the impulse over c_e.
            let lost = p.m - launch.mass_at(launch.t_rear_off).m;
            let want = thrust.impulse(launch.t_rear_off) / c_e;
            assert!((lost - want).abs() < 1e-9 * p.m, "{lost} vs {want}");
            // At constant mass the times are the cubic's, and they differ.
            let constant = Params {
                mass_depletion: Depletion::Constant,
                ..p
            };
            let still =
                Launch::new(&constant, options(&drive, conventions, Guideway::Elastic)).unwrap();
            assert!(still.t_rear_off - launch.t_rear_off > 1e-6);
        }
    }
}

/// ∫ θ̈* dt from t_F to t_R with θ̈*(t) = m(t) ḡ d1(t)/(J(t) + m(t) d1(t)²), by composite
/// Simpson over 4000 panels, J(t) built from `inertia`.
fn rigid_quadrature(p: &Params, thrust: &Thrust, c_e: f64, inertia: f64, gbar: f64) -> f64 {
    let [t_f, t_r] = reference_exits(p, thrust, c_e, Conventions::Consistent);
    let acc = |t: f64| {
        let (m, d1, j) = vehicle_at(p, thrust, c_e, inertia, t);
        m * gbar * d1 / (j + m * d1 * d1)
    };
    let n = 4000;
    let h = (t_r - t_f) / n as f64;
    let sum: f64 = (0..=n)
        .map(|i| {
            let w = if i == 0 || i == n {
                1.0
            } else if i % 2 == 1 {
                4.0
            } else {
                2.0
            };
            w * acc(t_f + i as f64 * h)
        })
        .sum();
    sum * h / 3.0
}

/// The rigid guideway's closed form: the pitch rate at t_R is ∫ θ̈* over tip-off, the vehicle
/// lightening and its CG moving forward as it goes; docs/model.md's figure 0.396073 rad/s
/// (ramp, c_e = 800 m/s, propellant 1.5 m behind the CG, k_p = 0.3 m). The rail at the side
/// puts it into the yaw plane, where J_yaw(t) is built from J_yaw the same way.
#[test]
fn the_rigid_pivot_of_a_burning_vehicle_is_the_quadrature_of_its_closed_form() {
    let p = Params {
        exhaust_velocity: 800.0,
        propellant_offset: -1.5,
        propellant_gyration: 0.3,
        ..Params::default()
    };
    let (drive, thrust, c_e) = case(&p, None);
    let gbar = p.g * p.theta_e.cos();
    let closed = rigid_quadrature(&p, &thrust, c_e, p.j, gbar);
    let rigid = options(&drive, Conventions::Consistent, Guideway::Rigid);
    let s = tipoff::simulate(&p, rigid.clone()).unwrap();
    eprintln!(
        "rigid, burning: engine {:.9} quadrature {closed:.9}",
        s.pitch_rate_at_tipoff
    );
    assert!(
        (s.pitch_rate_at_tipoff - closed).abs() < 1e-8,
        "{}",
        s.pitch_rate_at_tipoff
    );
    assert!((closed - 0.396073).abs() < 5e-7, "{closed}");
    // Constant mass pivots at m ḡ d1/(J + m d1²) for longer: a different answer.
    let still = tipoff::simulate(
        &Params {
            mass_depletion: Depletion::Constant,
            ..p
        },
        rigid.clone(),
    );
    assert!((still.unwrap().pitch_rate_at_tipoff - closed).abs() > 1e-3);
    // Plane t: the rail on the vehicle's right, gravity's −g cos θ_E along t, its own J_yaw.
    let side = Params {
        rail_roll: PI / 2.0,
        j_yaw: Some(5200.0),
        ..p
    };
    let yaw = tipoff::simulate(&side, rigid).unwrap();
    let closed = rigid_quadrature(&p, &thrust, c_e, 5200.0, -gbar);
    eprintln!(
        "rigid, burning, yaw: engine {:.9} quadrature {closed:.9}",
        yaw.yaw_rate_at_tipoff
    );
    assert!((yaw.yaw_rate_at_tipoff - closed).abs() < 1e-8);
    assert!(yaw.max_pitch_rate.abs() < 1e-12);
}

/// The elastic reference of docs/model.md: Table 1 with the ramp and c_e = 800 m/s gives
/// 0.38764 rad/s against 0.39572 at constant mass (−2.0 %), t_R = 0.68673 s, 56 kg burnt.
#[test]
fn the_elastic_reference_figures() {
    let p = Params {
        exhaust_velocity: 800.0,
        ..Params::default()
    };
    let burning = tipoff::simulate(&p, Options::default()).unwrap();
    let constant = tipoff::simulate(&Params::default(), Options::default()).unwrap();
    let change = burning.max_pitch_rate / constant.max_pitch_rate - 1.0;
    eprintln!(
        "elastic: {:.6} rad/s burning, {:.6} constant ({:+.2} %), t_R {:.6} s, {:.2} kg burnt",
        burning.max_pitch_rate,
        constant.max_pitch_rate,
        100.0 * change,
        burning.t_rear_off,
        p.m - burning.mass_at_tipoff
    );
    assert!((burning.max_pitch_rate - 0.38764).abs() < 5e-6);
    // docs/model.md prints 0.39572 (0.395725 truncated).
    assert!((constant.max_pitch_rate - 0.39572).abs() < 1e-5);
    assert!((burning.t_rear_off - 0.68673).abs() < 5e-6);
    assert!((100.0 * change + 2.0).abs() < 0.05, "{change}");
    assert!((p.m - burning.mass_at_tipoff - 56.0).abs() < 0.5);
    // The ramp without a given c_e has nothing to burn: the paper's vehicle.
    assert_eq!(constant.mass_at_tipoff, p.m);
}

/// Motor runs at constant mass as the engine printed them when the two phases were stepped
/// apart (default dt 8e-4, the tip-off phase at dt/6; the paper convention's rows since its
/// tip-off steps keep the phase of the rail's ringing at t_R; before that the step plan of commit
/// 14959cf, and before that the bits of the engine before the mass could deplete, commit
/// 06c6e2a, which the test showed depletion's arrival had not moved): `tipoff simulate --json --motor FILE --set
/// mass_depletion=0 --set L=.. --set d=..` with `--conventions paper` or `--rigid` as named.
/// (motor, convention, guideway, L, d, [max_pitch_rate, t_rear_off, min_rear_force, exit_speed])
type Before = (&'static str, Conventions, Guideway, f64, f64, [f64; 4]);

#[rustfmt::skip]
const BEFORE_DEPLETION: &[Before] = &[
    ("boost-sustain", Conventions::Consistent, Guideway::Elastic, 8.0, 3.7,
        [0.3936210060515947, 0.6468201246953668, 2974.694004959719, 24.89240850726368]),
    ("boost-sustain", Conventions::Consistent, Guideway::Elastic, 14.0, 2.8,
        [0.16826702918704461, 0.8548858109103687, -10554.124068556603, 32.482139975543575]),
    ("regressive", Conventions::Consistent, Guideway::Elastic, 8.0, 3.7,
        [0.3790417609039809, 0.6117331740739018, 2901.1504439084815, 25.792189700440364]),
    ("regressive", Conventions::Consistent, Guideway::Elastic, 14.0, 2.8,
        [0.1674505601374374, 0.8132278072010556, -12587.876657773511, 33.699308761453544]),
    ("progressive", Conventions::Consistent, Guideway::Elastic, 8.0, 3.7,
        [0.43830481501888774, 0.7526062226671222, 3269.33589285698, 22.58699451090872]),
    ("progressive", Conventions::Consistent, Guideway::Elastic, 14.0, 2.8,
        [0.161691792927795, 0.9783836563443685, -5043.293776283654, 30.647651874601536]),
    ("boost-sustain", Conventions::Paper, Guideway::Elastic, 8.0, 3.7,
        [0.386472524044658, 0.6429433629935041, 3023.410822017067, 24.737161722645286]),
    ("regressive", Conventions::Paper, Guideway::Elastic, 8.0, 3.7,
        [0.3880870765058801, 0.6079490419829667, 2980.9225665359922, 25.63562632635708]),
    ("progressive", Conventions::Paper, Guideway::Elastic, 8.0, 3.7,
        [0.39441564118218064, 0.7485564473096642, 3155.558256612143, 22.435266841661473]),
    ("boost-sustain", Conventions::Consistent, Guideway::Rigid, 8.0, 3.7,
        [0.40185912938193197, 0.6468201246953668, 4404.103312226332, 24.89240850726368]),
];

/// mass_depletion = 0 gives every motor run its recorded constant-mass bits, whatever the
/// burn's other parameters say; the default depletes and moves every one of them.
#[test]
fn constant_mass_keeps_the_bits_of_before() {
    for &(name, conventions, guideway, l, d, want) in BEFORE_DEPLETION {
        let (drive, _, _) = case(&Params::default(), Some(name));
        let o = options(&drive, conventions, guideway);
        let p = Params {
            l,
            d,
            ..Params::default()
        };
        let constant = Params {
            mass_depletion: Depletion::Constant,
            exhaust_velocity: 900.0,
            propellant_offset: -1.0,
            propellant_gyration: 0.4,
            ..p
        };
        let s = tipoff::simulate(&constant, o.clone()).unwrap();
        let got = [
            s.max_pitch_rate,
            s.t_rear_off,
            s.min_rear_force,
            s.exit_speed,
        ];
        assert_eq!(
            got.map(f64::to_bits),
            want.map(f64::to_bits),
            "{name} {conventions:?} {guideway:?} L = {l}, d = {d}"
        );
        assert_eq!(s.mass_at_tipoff, p.m);
        let burning = tipoff::simulate(&p, o).unwrap();
        let moved = [
            burning.max_pitch_rate,
            burning.t_rear_off,
            burning.min_rear_force,
            burning.exit_speed,
        ];
        assert!(
            moved.iter().zip(&want).all(|(a, b)| a != b),
            "{name}: {moved:?}"
        );
        assert!(burning.mass_at_tipoff < p.m);
    }
}

/// What cannot burn is refused with its numbers: a motor whose propellant outweighs the
/// vehicle; a ramp that would burn the whole vehicle before it leaves the rail; a CG that the
/// burn carries past the front shoe, and an inertia it takes below zero.
#[test]
fn what_cannot_burn_is_refused_with_its_numbers() {
    let bs70 = motor("boost-sustain");
    let refused = |args: &[&str]| {
        let o = run(args);
        assert!(!o.status.success(), "{args:?}");
        stderr(&o)
    };
    let e = refused(&[
        "simulate",
        "--motor",
        bs70.to_str().unwrap(),
        "--set",
        "m=80",
    ]);
    // 86 kg of propellant at its own c_e; the vehicle 80 kg.
    assert!(
        e.contains("86.0000 kg") && e.contains("m = 80 kg") && e.contains("BS70"),
        "{e}"
    );
    let e = refused(&[
        "simulate",
        "--motor",
        bs70.to_str().unwrap(),
        "--set",
        "m=80",
        "--set",
        "exhaust_velocity=1000",
    ]);
    assert!(
        e.contains("c_e = 1000.00 m/s") && e.contains("m = 80 kg"),
        "{e}"
    );
    // At c_e = 5 m/s the ramp burns 700 kg by t_b = 0.1 s, then 14 t/s: the rest is gone at
    // 0.1 + 900/14000 s, long before the vehicle reaches the end of the rail.
    let e = refused(&["simulate", "--set", "exhaust_velocity=5"]);
    let spent = format!("at t = {:.6} s", 0.1 + 900.0 / 14000.0);
    assert!(
        e.contains("exhaust_velocity = 5 m/s") && e.contains("m = 1600 kg") && e.contains(&spent),
        "{e}"
    );
    // The CG 0.1 m behind the front shoe, the propellant 2 m behind it: d1(t) reaches d when
    // B 2/(m − B) = 0.1, at B = 160/2.1 kg.
    let e = refused(&[
        "simulate",
        "--set",
        "exhaust_velocity=300",
        "--set",
        "propellant_offset=-2",
        "--set",
        "d1=3.6",
        "--set",
        "J=1e5",
    ]);
    let burnt = format!("with {:.4} kg of propellant burnt", 160.0 / 2.1);
    assert!(
        e.contains("d1(t)") && e.contains("d = 3.7 m") && e.contains(&burnt),
        "{e}"
    );
    // J(t) = J − B k_p² (the CG still): below zero once B > 100/81 kg.
    let e = refused(&[
        "simulate",
        "--set",
        "exhaust_velocity=300",
        "--set",
        "propellant_gyration=9",
        "--set",
        "J=100",
    ]);
    let burnt = format!("with {:.4} kg of propellant burnt", 100.0 / 81.0);
    assert!(
        e.contains("J(t)") && e.contains("propellant_gyration = 9 m") && e.contains(&burnt),
        "{e}"
    );
    // The same design at constant mass runs.
    let o = run(&[
        "simulate",
        "--motor",
        bs70.to_str().unwrap(),
        "--set",
        "m=80",
        "--set",
        "mass_depletion=0",
        "--set",
        "J=200",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
}

/// A sampling study disperses the exhaust velocity and the propellant's offset like any other
/// parameter: every sample burns what its own c_e says, and mass_at_tipoff is summarised.
#[test]
fn a_study_disperses_the_burn() {
    let tmp = tempfile::tempdir().unwrap();
    let spec = write_spec(
        tmp.path(),
        "burn.json",
        &format!(
            r#"{{"name": "burn", "motor": "{}", "base": {{"N": 6, "dt": 5e-4}},
               "uncertain": {{"exhaust_velocity": {{"normal": {{"mean": 1700, "sd": 150}}}},
                              "propellant_offset": {{"uniform": {{"low": -1.5, "high": 0.5}}}}}},
               "samples": {{"method": "monte-carlo", "count": 12, "seed": 7}}}}"#,
            motor("boost-sustain").display()
        ),
    );
    let out = tmp.path().join("burn");
    sweep_ok(&spec, &out);
    let head: Vec<String> = csv::Reader::from_path(out.join("results.csv"))
        .unwrap()
        .headers()
        .unwrap()
        .iter()
        .map(str::to_string)
        .collect();
    let col = |name: &str| head.iter().position(|h| h == name).unwrap();
    let (status, c_e, mass, rate) = (
        col("status"),
        col("exhaust_velocity"),
        col("mass_at_tipoff"),
        col("max_pitch_rate"),
    );
    let rows = rows(&out);
    assert_eq!(rows.len(), 12);
    let mut masses = Vec::new();
    for r in &rows {
        assert_eq!(&r[status], "ok");
        let p = Params {
            exhaust_velocity: r[c_e].parse().unwrap(),
            propellant_offset: r[col("propellant_offset")].parse().unwrap(),
            n: 6,
            dt: 5e-4,
            ..Params::default()
        };
        let (drive, _, _) = case(&p, Some("boost-sustain"));
        let s = tipoff::simulate(
            &p,
            options(&drive, Conventions::Consistent, Guideway::Elastic),
        )
        .unwrap();
        assert_eq!(r[mass].parse::<f64>().unwrap(), s.mass_at_tipoff);
        assert_eq!(r[rate].parse::<f64>().unwrap(), s.max_pitch_rate);
        masses.push(s.mass_at_tipoff);
    }
    masses.sort_by(f64::total_cmp);
    assert!(masses[11] - masses[0] > 1.0, "{masses:?}");
    let summary = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    assert!(
        summary
            .lines()
            .any(|l| l.starts_with("0,mass_at_tipoff,12,")),
        "{summary}"
    );
}

/// The motor report's propellant line is the mass the vehicle actually lost by t_R when it
/// burns (m − mass_at_tipoff, the impulse delivered over c_e), and with the mass held constant
/// the file's charge in proportion to the impulse delivered, as before; the JSON names c_e.
#[test]
fn the_motor_report_says_what_was_lost() {
    let file = motor("regressive");
    let (thrust, propellant) = Thrust::eng(&file, 1.0);
    let json = |extra: &[&str]| {
        let mut args = vec!["simulate", "--json", "--motor", file.to_str().unwrap()];
        args.extend(extra);
        let o = run(&args);
        assert!(o.status.success(), "{}", stderr(&o));
        serde_json::from_slice::<serde_json::Value>(&o.stdout).unwrap()
    };
    let (burning, constant) = (json(&[]), json(&["--set", "mass_depletion=0"]));
    let f = |v: &serde_json::Value, k: &str| v[k].as_f64().unwrap();
    let lost = f(&burning["motor"], "propellant_burnt_at_tipoff");
    let c_e = f(&burning["motor"], "exhaust_velocity");
    assert!(
        (c_e - thrust.total() / propellant).abs() < 1e-9 * c_e,
        "{c_e}"
    );
    assert_eq!(lost, 1600.0 - f(&burning, "mass_at_tipoff"));
    let t_r = f(&burning, "t_rear_off");
    assert!((lost - thrust.impulse(t_r) / c_e).abs() < 1e-9, "{lost}");
    let held = f(&constant["motor"], "propellant_burnt_at_tipoff");
    let t_r = f(&constant, "t_rear_off");
    assert!((held - propellant * thrust.impulse(t_r) / thrust.total()).abs() < 1e-9);
    assert_eq!(f(&constant, "mass_at_tipoff"), 1600.0);
    assert!(constant["motor"]["exhaust_velocity"].is_null());
    assert!(
        constant["motor"]["note"]
            .as_str()
            .unwrap()
            .contains("held constant")
    );
}
