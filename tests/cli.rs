//! `tipoff simulate` from the outside: flags, JSON output, errors and exit codes.

mod common;

use common::cli::{sweep_ok, tipoff};

fn json(args: &[&str]) -> serde_json::Value {
    let out = tipoff()
        .args(["simulate", "--json"])
        .args(args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    assert_eq!(
        text.trim().lines().count(),
        1,
        "exactly one JSON object: {text}"
    );
    serde_json::from_str(&text).unwrap()
}

fn fails_with(args: &[&str], needle: &str) {
    let out = tipoff().args(args).output().unwrap();
    assert!(!out.status.success(), "{args:?} should fail");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains(needle),
        "{args:?}: stderr lacks `{needle}`:\n{err}"
    );
}

#[test]
fn json_summary_has_every_field_in_si_units() {
    let v = json(&["--conventions", "paper"]);
    // Every metric of a single run (not the rigid comparisons of a sweep).
    for field in tipoff::response::METRICS
        .iter()
        .filter(|m| !m.needs_rigid)
        .map(|m| m.name)
    {
        assert!(v[field].is_number(), "{field} missing from {v}");
    }
    assert!((v["t_front_off"].as_f64().unwrap() - 0.5136).abs() < 1e-4);
    assert!((v["t_rear_off"].as_f64().unwrap() - 0.6876).abs() < 1e-4);
}

#[test]
fn set_overrides_spec_file_and_defaults() {
    let dir = tempfile::tempdir().unwrap();
    let spec = dir.path().join("p.json");
    std::fs::write(&spec, r#"{"L": 10.0, "N": 12}"#).unwrap();
    let spec = spec.to_str().unwrap();
    let from_spec = json(&["--spec", spec]);
    let overridden = json(&["--spec", spec, "--set", "L=9"]);
    let direct = json(&["--set", "L=9", "--set", "N=12"]);
    assert_ne!(from_spec["t_rear_off"], overridden["t_rear_off"]);
    assert_eq!(overridden, direct);
    // The rear shoe leaves at x = L - zeta_R in the paper convention: a longer rail, a later exit.
    assert!(from_spec["t_rear_off"].as_f64() > overridden["t_rear_off"].as_f64());
}

#[test]
fn rigid_consistent_and_speed_flags_change_the_run() {
    let rigid = json(&["--rigid", "--conventions", "paper"]);
    let expected =
        1600.0 * 9.81 * 0.5f64.cos() * 2.5 / (4700.0 + 1600.0 * 6.25) * (0.6876 - 0.5136);
    assert!((rigid["max_pitch_rate"].as_f64().unwrap() / expected - 1.0).abs() < 2e-3);
    let paper = json(&["--conventions", "paper"]);
    assert!(json(&[])["t_rear_off"].as_f64() > paper["t_rear_off"].as_f64());
    assert_eq!(
        json(&[])["t_rear_off"],
        json(&["--conventions", "consistent"])["t_rear_off"],
        "consistent is the default"
    );
    let speed = json(&["--speed", "20"]);
    assert!((speed["exit_speed"].as_f64().unwrap() - 20.0).abs() < 1e-12);
}

#[test]
fn time_history_csv_has_a_header_and_both_phases() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("h.csv");
    tipoff()
        .args(["simulate", "--out", out.to_str().unwrap()])
        .assert()
        .success();
    let text = std::fs::read_to_string(&out).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "t,phase,zeta,zeta_rate,cg,cg_rate,pitch,pitch_rate,pitch_acc,rear_force,front_force,contact"
    );
    assert!(text.contains(",two_shoe,") && text.contains(",tip_off,"));
    // About 2 180 steps at the default dt (the tip-off phase's at dt/6).
    assert!(text.lines().count() > 2100);
}

#[test]
fn readable_summary_without_json() {
    let out = tipoff().arg("simulate").output().unwrap();
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("Maximum pitch rate")
            && text.contains("rad/s")
            && text.contains("max_pitch_rate"),
        "{text}"
    );
}

#[test]
fn bad_input_is_a_clear_error_with_nonzero_exit() {
    fails_with(
        &["simulate", "--set", "theta_e=0.4"],
        "did you mean `theta_E`",
    );
    fails_with(
        &["simulate", "--set", "Q=1"],
        "valid names: EI, rho_A, xi, L, theta_E",
    );
    fails_with(
        &["simulate", "--set", "EI=-5"],
        "EI = -5: a finite number > 0",
    );
    // A value out of range names where it was given.
    fails_with(
        &["simulate", "--set", "xi=1.5"],
        "--set xi=1.5: xi = 1.5: 0 <= xi < 1",
    );
    fails_with(
        &["simulate", "--set", "theta_E=100deg"],
        "--set theta_E=100deg: theta_E = 1.745",
    );
    fails_with(&["simulate", "--set", "N=0"], "a whole number of modes");
    fails_with(
        &["simulate", "--set", "L=3"],
        "the front shoe would start off the guideway",
    );
    fails_with(
        &["simulate", "--set", "P_max=1000"],
        "cannot move up the guideway",
    );
    fails_with(
        &["simulate", "--set", "dt=0"],
        "dt = 0: a finite number > 0",
    );
    fails_with(&["simulate", "--set", "dt=1e-12"], "use a larger dt");
    fails_with(&["simulate", "--set", "L"], "expected NAME=VALUE");
    fails_with(
        &["simulate", "--conventions", "odd"],
        "valid: paper, consistent",
    );
    // A directory that is not there is named once, as the user gave it.
    let gone = std::env::temp_dir().join("tipoff-no-such-dir");
    let gone = gone.to_str().unwrap();
    fails_with(
        &["plot", gone],
        &format!("error: {gone}: no such directory"),
    );
    fails_with(
        &["merge", gone],
        &format!("error: {gone}: No such file or directory (os error 2)\n"),
    );
    fails_with(&["simulate", "--speed=-1"], "a finite speed > 0");
    fails_with(&["simulate", "--speed", "0"], "a finite speed > 0");
    let dir = tempfile::tempdir().unwrap();
    let spec = dir.path().join("bad.json");
    std::fs::write(&spec, r#"{"L": "long"}"#).unwrap();
    fails_with(
        &["simulate", "--spec", spec.to_str().unwrap()],
        "bad.json: $.L: expected a number, found a string",
    );
    // A sweep's spec given to simulate says what it is.
    fails_with(
        &["simulate", "--spec", "sweeps/table1.json"],
        "sweeps/table1.json: $: this is a sweep's spec",
    );
    std::fs::write(&spec, r#"{"xi": 1.5}"#).unwrap();
    fails_with(
        &["simulate", "--spec", spec.to_str().unwrap()],
        "bad.json: $.xi: xi = 1.5: 0 <= xi < 1",
    );
    // A later --set is where the value came from.
    fails_with(
        &[
            "simulate",
            "--spec",
            spec.to_str().unwrap(),
            "--set",
            "xi=2",
        ],
        "--set xi=2: xi = 2",
    );
}

#[test]
fn params_lists_every_parameter_and_metric() {
    let out = tipoff().args(["params", "--json"]).output().unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let names = |k: &str| -> Vec<String> {
        v[k].as_array()
            .unwrap()
            .iter()
            .map(|e| e["name"].as_str().unwrap().to_string())
            .collect()
    };
    let params: Vec<String> = tipoff::model::param_names().map(String::from).collect();
    assert_eq!(names("parameters"), params);
    assert_eq!(
        names("metrics"),
        tipoff::response::metric_names()
            .map(String::from)
            .collect::<Vec<_>>()
    );
    let l = &v["parameters"][3];
    assert_eq!(
        (
            l["name"].as_str(),
            l["unit"].as_str(),
            l["default"].as_f64()
        ),
        (Some("L"), Some("m"), Some(8.0))
    );
    let text = tipoff().arg("params").output().unwrap();
    let text = String::from_utf8_lossy(&text.stdout);
    assert!(
        text.contains("theta_E") && text.contains("0 <= theta_E < pi/2 rad"),
        "{text}"
    );
}

/// A phase shorter than one step is taken in one shorter step: a near-massless vehicle with a
/// millimetre between its shoes at 20 m/s (Frýba's moving force) runs at the default dt, and the
/// output records the step and the modes actually used.
#[test]
fn a_phase_shorter_than_dt_runs_and_the_step_used_is_recorded() {
    let v = json(&[
        "--speed",
        "20",
        "--set",
        "d=0.001",
        "--set",
        "d1=0.0005",
        "--set",
        "zeta_R=0",
        "--set",
        "m=1",
        "--set",
        "J=1e-4",
        "--set",
        "theta_E=0",
    ]);
    let tip_off = v["t_rear_off"].as_f64().unwrap() - v["t_front_off"].as_f64().unwrap();
    assert!(
        tip_off < 1e-4,
        "the tip-off phase ({tip_off} s) is shorter than dt"
    );
    let used = v["dt_used"].as_f64().unwrap();
    // The two-shoe phase's steps of dt (the default) are the longest.
    let dt = tipoff::model::Params::default().dt;
    assert!(used <= dt && used > 0.99 * dt, "{used}");
    assert_eq!(
        v["modes_used"].as_f64(),
        Some(tipoff::model::Params::default().n as f64)
    );
    let rigid = json(&["--rigid"]);
    assert_eq!(rigid["modes_used"].as_f64(), Some(0.0));
    let fine = json(&["--set", "dt=3e-5"]);
    assert!(fine["dt_used"].as_f64().unwrap() <= 3e-5);
}

/// Angles take degrees: `--set theta_E=30deg` is `--set theta_E=0.5235987755982988` to the bit,
/// in specs too ("30 deg"); other parameters refuse a unit.
#[test]
fn angles_may_be_given_in_degrees() {
    let rad = json(&["--set", "theta_E=0.5235987755982988"]);
    assert_eq!(json(&["--set", "theta_E=30deg"]), rad);
    assert_eq!(json(&["--set", "theta_E=30 deg"]), rad);
    assert_eq!(
        json(&["--set", "thrust_angle=0.1°"]),
        json(&["--set", "thrust_angle=0.0017453292519943296"])
    );
    fails_with(
        &["simulate", "--set", "L=8m"],
        "--set L=8m: `8m` is not a number (L is in m)",
    );
    let dir = tempfile::tempdir().unwrap();
    let spec = dir.path().join("deg.json");
    std::fs::write(
        &spec,
        r#"{"name": "deg", "base": {"theta_E": "30 deg"}, "axes": {"d": {"values": [3]}}}"#,
    )
    .unwrap();
    let out = tipoff()
        .args(["plan", spec.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(String::from_utf8_lossy(&out.stdout).contains("theta_E=0.5235987755982988"));
    std::fs::write(&spec, r#"{"name": "deg", "base": {"L": "8 m"}}"#).unwrap();
    let out = tipoff()
        .args(["plan", spec.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains(
        "$.base.L: invalid type: string \"8 m\", expected a number in m (only angles take a unit)"
    ));
    // An angle with a unit that is none says which are.
    std::fs::write(&spec, r#"{"name": "deg", "base": {"theta_E": "30 degs"}}"#).unwrap();
    let out = tipoff()
        .args(["plan", spec.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(
        String::from_utf8_lossy(&out.stderr).contains(
            "$.base.theta_E: `30 degs` is not an angle: give a number in radians, or with deg"
        ),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// A shipped motor drives `simulate`, its figures come with the summary, the ramp's parameters
/// are refused beside it, and a spec names its motor relative to itself.
#[test]
fn a_motor_file_drives_simulate_and_sweeps() {
    let motor = concat!(env!("CARGO_MANIFEST_DIR"), "/sweeps/motors/regressive.eng");
    let v = json(&["--motor", motor]);
    let m = &v["motor"];
    assert_eq!(m["name"], "RG75");
    assert!((m["total_impulse"].as_f64().unwrap() - 161645.0).abs() < 1e-6);
    assert_eq!(m["burn_time"].as_f64(), Some(2.75));
    let burnt = m["propellant_burnt_at_tipoff"].as_f64().unwrap();
    assert!(burnt > 0.0 && burnt < 80.0, "{burnt}");
    assert!(v["t_rear_off"].as_f64().unwrap() > 0.5);
    // thrust_scale is a parameter like any other: a weaker motor leaves later.
    let slow = json(&["--motor", motor, "--set", "thrust_scale=0.9"]);
    assert!(slow["t_rear_off"].as_f64() > v["t_rear_off"].as_f64());
    fails_with(
        &["simulate", "--motor", motor, "--set", "P_max=60000"],
        "P_max describes the paper's thrust ramp and does not apply with --motor",
    );
    fails_with(
        &["simulate", "--motor", "/nonexistent.eng"],
        "/nonexistent.eng: cannot read",
    );
    let tmp = tempfile::tempdir().unwrap();
    std::fs::create_dir(tmp.path().join("m")).unwrap();
    std::fs::copy(motor, tmp.path().join("m/r.eng")).unwrap();
    let spec = tmp.path().join("s.json");
    std::fs::write(
        &spec,
        r#"{"name": "s", "motor": "m/r.eng", "base": {"N": 4, "dt": 5e-4}, "axes": {"L": {"values": [8, 10]}}}"#,
    )
    .unwrap();
    let out = tmp.path().join("out");
    sweep_ok(&spec, &out);
    let meta: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("sweep.json")).unwrap()).unwrap();
    assert_eq!(meta["spec"]["motor"]["name"], "RG75", "{meta}");
    std::fs::write(
        &spec,
        r#"{"name": "s", "motor": "m/r.eng", "base": {"t_b": 0.2}}"#,
    )
    .unwrap();
    fails_with(
        &["plan", spec.to_str().unwrap()],
        "$.base.t_b: t_b describes the paper's thrust ramp",
    );
}

/// A measured profile runs when it covers the shoes' path, is refused with the range it lacks
/// otherwise, and `--plot` draws the running surface.
#[test]
fn a_measured_rail_profile_must_cover_the_path() {
    let tmp = tempfile::tempdir().unwrap();
    let write = |name: &str, to: f64| {
        let path = tmp.path().join(name);
        let mut text = String::from("x,r\n");
        let n = 200;
        for i in 0..=n {
            let x = to * i as f64 / n as f64;
            text.push_str(&format!("{x},{}\n", 0.001 * (1.3 * x).sin()));
        }
        std::fs::write(&path, text).unwrap();
        path.display().to_string()
    };
    let (whole, short) = (write("whole.csv", 8.0), write("short.csv", 7.0));
    let v = json(&["--rail-profile", &whole]);
    let plain = json(&[]);
    assert_ne!(v["max_pitch_rate"], plain["max_pitch_rate"]);
    fails_with(
        &["simulate", "--rail-profile", &short],
        "covers x = 0 to 7 m, but the shoes run over x = 0.1000 to 8.0000 m",
    );
    let plot = tmp.path().join("plot");
    tipoff()
        .args([
            "simulate",
            "--rail-profile",
            &whole,
            "--stride",
            "50",
            "--plot",
        ])
        .arg(&plot)
        .assert()
        .success();
    assert!(plot.join("rail.png").exists() && plot.join("rail.svg").exists());
}

/// A reader that stops early (`tipoff optimum DIR | head -1`) ends the command by SIGPIPE, as any
/// Unix tool, not by a panic about a broken pipe.
#[cfg(unix)]
#[test]
fn output_into_a_closed_pipe_ends_quietly() {
    use std::io::{BufRead, BufReader};
    use std::os::unix::process::ExitStatusExt;
    use std::process::Stdio;
    // Every Figure 14 design ranked: far more than a pipe holds, so the writes outlast the
    // reader. (On a copy of the shipped sweep: optimum writes its optimum.json.)
    let tmp = tempfile::tempdir().unwrap();
    for f in ["results.csv", "sweep.json"] {
        std::fs::copy(format!("results/fig14-L-d/{f}"), tmp.path().join(f)).unwrap();
    }
    let dir = tmp.path().to_str().unwrap();
    let mut child = std::process::Command::new(common::cli::bin())
        .args(["optimum", dir, "--top", "5000"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut first)
        .unwrap();
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(
        out.status.signal() == Some(libc::SIGPIPE),
        "{:?}",
        out.status
    );
}

/// `simulate --out` and `--plot` write only what is theirs: never into a sweep's results
/// directory, never over another file or another run's histories, unless given --force, and
/// never over a sweep's own records even then; the same run redraws its own histories. Each
/// refusal names the file and how to proceed, and leaves everything as it was.
#[test]
fn simulate_never_writes_over_what_is_not_its_own() {
    let tmp = tempfile::tempdir().unwrap();
    let sweep = common::cli::quick_sweep(tmp.path(), "s", r#"{"d": {"values": [3, 3.5]}}"#);
    let results = sweep.join("results.csv");
    let before = std::fs::read(&results).unwrap();
    let sim = |extra: &[&str]| {
        let mut args = vec!["simulate", "--set", "N=4", "--set", "dt=5e-4"];
        args.extend_from_slice(extra);
        tipoff().args(&args).output().unwrap()
    };
    let refused = |o: std::process::Output, needle: &str| {
        assert_eq!(
            o.status.code(),
            Some(2),
            "{}",
            String::from_utf8_lossy(&o.stdout)
        );
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(
            e.contains(needle) && e.contains("it is kept"),
            "{needle}: {e}"
        );
    };
    // A sweep's results file, with --force too; another file in its directory; the directory.
    for force in [&[][..], &["--force"]] {
        let mut args = vec!["--out", results.to_str().unwrap()];
        args.extend_from_slice(force);
        refused(sim(&args), "is the sweep's own results.csv");
    }
    let beside = sweep.join("h.csv");
    refused(
        sim(&["--out", beside.to_str().unwrap()]),
        "is in a sweep's results directory",
    );
    assert!(
        sim(&["--out", beside.to_str().unwrap(), "--force"])
            .status
            .success()
    );
    refused(
        sim(&["--plot", sweep.to_str().unwrap()]),
        "is a sweep's results directory",
    );
    assert_eq!(std::fs::read(&results).unwrap(), before);
    assert!(!sweep.join("history-elastic.csv").exists());
    // Another file.
    let h = tmp.path().join("h.csv");
    assert!(sim(&["--out", h.to_str().unwrap()]).status.success());
    let first = std::fs::read(&h).unwrap();
    refused(
        sim(&["--out", h.to_str().unwrap(), "--set", "L=9"]),
        "exists",
    );
    assert_eq!(std::fs::read(&h).unwrap(), first);
    assert!(
        sim(&["--out", h.to_str().unwrap(), "--set", "L=9", "--force"])
            .status
            .success()
    );
    assert_ne!(std::fs::read(&h).unwrap(), first);
    // Histories: the same run redraws its own; another run's are kept.
    let p = tmp.path().join("p");
    assert!(sim(&["--plot", p.to_str().unwrap()]).status.success());
    let summary = std::fs::read(p.join("summary.json")).unwrap();
    assert!(sim(&["--plot", p.to_str().unwrap()]).status.success());
    refused(
        sim(&["--plot", p.to_str().unwrap(), "--set", "L=9"]),
        "holds the time history of another run",
    );
    assert_eq!(std::fs::read(p.join("summary.json")).unwrap(), summary);
    assert!(
        sim(&["--plot", p.to_str().unwrap(), "--set", "L=9", "--force"])
            .status
            .success()
    );
    assert_ne!(std::fs::read(p.join("summary.json")).unwrap(), summary);
}

/// A hand-edited or damaged sweep.json is an error that names the file and the field, for every
/// command that reads it back — never a panic (an empty rail profile used to be one).
#[test]
fn a_damaged_sweep_json_is_an_error_not_a_panic() {
    let tmp = tempfile::tempdir().unwrap();
    let profile = tmp.path().join("rail.csv");
    let mut text = String::from("x,r\n");
    for i in 0..=90 {
        text += &format!("{},{}\n", i as f64 * 0.1, 1e-4 * (i as f64 * 0.3).sin());
    }
    std::fs::write(&profile, text).unwrap();
    let spec = common::cli::write_spec(
        tmp.path(),
        "r.json",
        r#"{"name": "r", "rail_profile": "rail.csv", "base": {"N": 4, "dt": 5e-4}, "axes": {"d": {"values": [3, 3.5]}}}"#,
    );
    let dir = tmp.path().join("r");
    sweep_ok(&spec, &dir);
    let meta_path = dir.join("sweep.json");
    let good = std::fs::read_to_string(&meta_path).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&good).unwrap();
    for k in ["x", "r", "m"] {
        v["spec"]["rail_profile"][k] = serde_json::json!([]);
    }
    std::fs::write(&meta_path, serde_json::to_string_pretty(&v).unwrap()).unwrap();
    let out = tmp.path().join("charts");
    for args in [
        vec![
            "plot",
            dir.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
        vec!["optimum", dir.to_str().unwrap()],
        vec![
            "sweep",
            spec.to_str().unwrap(),
            "--out",
            dir.to_str().unwrap(),
            "--resume",
        ],
        vec!["compare", dir.to_str().unwrap(), dir.to_str().unwrap()],
    ] {
        let o = tipoff().args(&args).output().unwrap();
        let e = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
        assert!(
            e.contains("sweep.json") && e.contains("$.spec.rail_profile") && e.contains("0 points"),
            "{args:?}: {e}"
        );
    }
}

/// `compare --out` writes only its own comparison: not into a sweep's directory, not over
/// another comparison, unless given --force; the same comparison is written again.
#[test]
fn compare_never_writes_over_another_comparison() {
    let tmp = tempfile::tempdir().unwrap();
    let a = common::cli::quick_sweep(tmp.path(), "a", r#"{"d": {"values": [3, 3.5]}}"#);
    let b = common::cli::quick_sweep(tmp.path(), "b", r#"{"d": {"values": [3, 3.5]}}"#);
    let out = tmp.path().join("cmp");
    let cmp = |x: &std::path::Path, y: &std::path::Path, o: &std::path::Path, extra: &[&str]| {
        tipoff()
            .args(["compare", x.to_str().unwrap(), y.to_str().unwrap(), "--out"])
            .arg(o)
            .args(extra)
            .output()
            .unwrap()
    };
    assert!(cmp(&a, &b, &out, &[]).status.success());
    assert!(
        cmp(&a, &b, &out, &[]).status.success(),
        "the same comparison again"
    );
    let o = cmp(&b, &a, &out, &[]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("holds another comparison"));
    let o = cmp(&a, &b, &a, &[]);
    assert!(String::from_utf8_lossy(&o.stderr).contains("is a sweep's results directory"));
    assert!(cmp(&b, &a, &out, &["--force"]).status.success());
}

/// A results.csv damaged in the middle is refused by what reads it back, naming the file and
/// the line (its rows after the damage were silently left out of every chart and answer); a
/// torn last line, as a killed sweep leaves, is not a row and is read past.
#[test]
fn a_damaged_results_csv_is_refused_with_its_line() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = common::cli::quick_sweep(
        tmp.path(),
        "dmg",
        r#"{"d": {"values": [3, 3.2, 3.4, 3.6]}}"#,
    );
    let csv = dir.join("results.csv");
    let text = std::fs::read_to_string(&csv).unwrap();
    let run = |args: &[&str]| tipoff().args(args).output().unwrap();
    let d = dir.to_str().unwrap();
    // Line 3 (the second row) with a status that is none.
    let damaged = text
        .replacen(",ok,", ",okk,", 2)
        .replacen(",okk,", ",ok,", 1);
    std::fs::write(&csv, &damaged).unwrap();
    for args in [&["optimum", d][..], &["plot", d, "--force"]] {
        let o = run(args);
        assert!(!o.status.success(), "{args:?}");
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(
            e.contains("results.csv") && e.contains("line 3 is not a row of this sweep"),
            "{args:?}: {e}"
        );
    }
    // The last line cut short, as a kill leaves it: three rows are read.
    let cut = &text[..text.trim_end().rfind(',').unwrap()];
    std::fs::write(&csv, cut).unwrap();
    let o = run(&["optimum", d, "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["top"].as_array().unwrap().len(), 3);
}
