//! Axes beyond plain numbers, end to end: a categorical motor axis (rows labelled by motor name,
//! each reproduced by `simulate --motor`, panels and optimum by name, resume), and angles written
//! in degrees (laid out in degrees, stored in radians, shown in degrees).

mod common;

use common::cli::{rows, run, stderr, sweep_ok};

fn motor(name: &str) -> String {
    format!("{}/sweeps/motors/{name}", env!("CARGO_MANIFEST_DIR"))
}

fn simulate_json(args: &[&str]) -> serde_json::Value {
    let mut all = vec!["simulate", "--json"];
    all.extend_from_slice(args);
    let o = run(&all);
    assert!(o.status.success(), "{}", stderr(&o));
    serde_json::from_slice(&o.stdout).unwrap()
}

/// Three motors × two lengths × two spacings: every row names its motor and is reproduced bit for
/// bit by `simulate --motor`; the charts are one panel per motor; the optimum names the motor;
/// a killed run's partial file resumes to the same bytes.
#[test]
fn a_motor_axis_runs_each_motor_and_labels_it_by_name() {
    let tmp = tempfile::tempdir().unwrap();
    std::fs::create_dir(tmp.path().join("m")).unwrap();
    for f in ["boost-sustain.eng", "regressive.eng", "progressive.eng"] {
        std::fs::copy(motor(f), tmp.path().join("m").join(f)).unwrap();
    }
    let spec = tmp.path().join("s.json");
    std::fs::write(
        &spec,
        r#"{"name": "motors", "base": {"N": 6, "dt": 4e-4},
            "axes": {"motor": {"values": ["m/boost-sustain.eng", "m/regressive.eng", "m/progressive.eng"]},
                     "L": {"values": [8, 12]}, "d": {"values": [3, 3.7]}}}"#,
    )
    .unwrap();
    let out = tmp.path().join("out");
    sweep_ok(&spec, &out);
    let rows = rows(&out);
    assert_eq!(rows.len(), 12);
    let names: Vec<&str> = rows.iter().map(|r| &r[1]).collect();
    assert_eq!(&names[..5], ["BS70", "BS70", "BS70", "BS70", "RG75"]);
    assert_eq!(names[11], "PG65");
    let files = ["boost-sustain.eng", "regressive.eng", "progressive.eng"];
    for r in [&rows[0], &rows[7], &rows[10]] {
        let k = ["BS70", "RG75", "PG65"]
            .iter()
            .position(|n| *n == &r[1])
            .unwrap();
        let path = tmp.path().join("m").join(files[k]);
        let v = simulate_json(&[
            "--motor",
            path.to_str().unwrap(),
            "--set",
            &format!("L={}", &r[2]),
            "--set",
            &format!("d={}", &r[3]),
            "--set",
            "N=6",
            "--set",
            "dt=4e-4",
        ]);
        assert_eq!(
            v["max_pitch_rate"].as_f64().unwrap().to_string(),
            &r[6],
            "row {}",
            &r[0]
        );
    }
    let rates: Vec<f64> = rows.iter().map(|r| r[6].parse().unwrap()).collect();
    assert!(rates[0] != rates[4] && rates[4] != rates[8], "{rates:?}");
    assert!(out.join("max_pitch_rate-panels.png").exists());
    let meta: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("sweep.json")).unwrap()).unwrap();
    assert_eq!(meta["spec"]["axes"][0]["labels"][2], "PG65", "{meta}");
    assert_eq!(meta["spec"]["motors"][1]["name"], "RG75");
    // The optimum ranks over motors like any axis and names the motor.
    let o = run(&["optimum", out.to_str().unwrap(), "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let best: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let least = rates.iter().cloned().fold(f64::INFINITY, f64::min);
    let k = rates.iter().position(|&r| r == least).unwrap();
    assert_eq!(best["best"]["labels"]["motor"], &rows[k][1], "{best}");
    let text = run(&["optimum", out.to_str().unwrap()]);
    assert!(String::from_utf8_lossy(&text.stdout).contains(&rows[k][1]));
    // The best d for each L is the best over the motors too, and says which motor it is.
    for t in best["best_d_per_l"].as_array().unwrap() {
        let at_l: Vec<&csv::StringRecord> = rows
            .iter()
            .filter(|r| r[2].parse::<f64>().unwrap() == t["L"].as_f64().unwrap())
            .collect();
        let row = at_l
            .iter()
            .min_by(|a, b| {
                a[6].parse::<f64>()
                    .unwrap()
                    .total_cmp(&b[6].parse().unwrap())
            })
            .unwrap();
        assert_eq!(t["labels"]["motor"], row[1], "{t}");
        assert_eq!(t["value"].as_f64().unwrap().to_string(), row[6], "{t}");
        let line = format!("(motor = {})", &row[1]);
        assert!(
            String::from_utf8_lossy(&text.stdout).contains(&line),
            "{line}"
        );
    }
    // A partial file (the first five rows) resumes to the same bytes.
    let full = std::fs::read(out.join("results.csv")).unwrap();
    let cut: usize = full
        .iter()
        .enumerate()
        .filter(|(_, b)| **b == b'\n')
        .nth(5)
        .unwrap()
        .0
        + 1;
    std::fs::write(out.join("results.csv"), &full[..cut]).unwrap();
    let o = run(&[
        "sweep",
        spec.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
        "--resume",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(std::fs::read(out.join("results.csv")).unwrap(), full);
}

#[test]
fn bad_motor_axes_are_refused_with_their_path() {
    let tmp = tempfile::tempdir().unwrap();
    let bs = motor("boost-sustain.eng");
    let cases = [
        (
            r#""axes": {"motor": {"values": [1, 2]}}"#.to_string(),
            "$.axes.motor.values[0]: expected a motor file",
        ),
        (
            r#""axes": {"motor": {"from": 1, "to": 2, "count": 2}}"#.into(),
            "$.axes.motor: a motor axis takes {\"values\"",
        ),
        (
            format!(r#""axes": {{"motor": {{"values": ["{bs}", "{bs}"]}}}}"#),
            "$.axes.motor.values[1]: ",
        ),
        (
            format!(r#""axes": {{"motor": {{"values": ["{bs}"]}}}}, "base": {{"P_max": 6e4}}"#),
            "$.base.P_max: P_max describes the paper's thrust ramp and does not apply with a motor axis",
        ),
        (
            format!(r#""motor": "{bs}", "axes": {{"motor": {{"values": ["{bs}"]}}}}"#),
            "$.motor: the spec has both \"motor\" and a motor axis",
        ),
        (
            r#""axes": {"motor": {"values": ["nowhere.eng"]}}"#.into(),
            "$.axes.motor.values[0]: ",
        ),
    ];
    for (body, want) in cases {
        let spec = tmp.path().join("bad.json");
        std::fs::write(&spec, format!(r#"{{"name": "bad", {body}}}"#)).unwrap();
        let o = run(&["plan", spec.to_str().unwrap()]);
        assert!(!o.status.success(), "{body}");
        let e = stderr(&o);
        assert!(e.contains(want), "{body}: {e}");
    }
}

/// An angle axis written in degrees is laid out in degrees (10, 15, … exactly), stored in
/// radians as `--set theta_E=15deg` stores it, and shown in degrees by charts and listings.
#[test]
fn angles_written_in_degrees_are_stored_in_radians_and_shown_in_degrees() {
    let tmp = tempfile::tempdir().unwrap();
    let spec = tmp.path().join("s.json");
    std::fs::write(
        &spec,
        r#"{"name": "deg", "base": {"N": 4, "dt": 4e-4, "thrust_angle": "0.1 deg"},
            "axes": {"theta_E": {"from": "10 deg", "to": "30 deg", "step": "5 deg"}}}"#,
    )
    .unwrap();
    let out = tmp.path().join("out");
    sweep_ok(&spec, &out);
    let rows = rows(&out);
    assert_eq!(rows.len(), 5);
    for (k, r) in rows.iter().enumerate() {
        let deg = 10.0 + 5.0 * k as f64;
        assert_eq!(r[1].parse::<f64>().unwrap(), deg.to_radians(), "row {k}");
    }
    let v = simulate_json(&[
        "--set",
        "theta_E=15deg",
        "--set",
        "thrust_angle=0.1deg",
        "--set",
        "N=4",
        "--set",
        "dt=4e-4",
    ]);
    assert_eq!(
        v["max_pitch_rate"].as_f64().unwrap().to_string(),
        &rows[1][4]
    );
    let table = tipoff::study::store::ResultsTable::read(&out).unwrap();
    let data = tipoff::study::analysis::chart_data(&table, "max_pitch_rate").unwrap();
    let figs = tipoff::chart::figures::sweep_figures(&data).unwrap();
    let tipoff::chart::figures::SweepFigure::Line(line) = &figs[0].1 else {
        panic!("a one-axis sweep draws a line chart")
    };
    assert_eq!(line.x_title, "Inclination theta_E (deg)");
    assert_eq!(line.series[0].points[2].0.round(), 20.0);
    assert!(
        line.subtitle.contains("thrust_angle=0.1deg"),
        "{}",
        line.subtitle
    );
    // One unit per axis.
    std::fs::write(
        &spec,
        r#"{"name": "deg", "axes": {"theta_E": {"from": "10 deg", "to": 0.5, "count": 3}}}"#,
    )
    .unwrap();
    let o = run(&["plan", spec.to_str().unwrap()]);
    assert!(
        stderr(&o).contains("$.axes.theta_E.to: mixes units"),
        "{}",
        stderr(&o)
    );
    std::fs::write(
        &spec,
        r#"{"name": "deg", "axes": {"L": {"values": ["8 deg"]}}}"#,
    )
    .unwrap();
    let o = run(&["plan", spec.to_str().unwrap()]);
    assert!(
        stderr(&o).contains("$.axes.L.values[0]: only angles take a unit"),
        "{}",
        stderr(&o)
    );
}

/// A parameter with named values (thrust_direction: rail or body) takes its names wherever it
/// takes numbers — `--set`, a spec's base, an axis — and charts show the names.
#[test]
fn named_values_are_accepted_and_shown_by_name() {
    let body = simulate_json(&["--set", "thrust_direction=body", "--set", "N=4"]);
    let one = simulate_json(&["--set", "thrust_direction=1", "--set", "N=4"]);
    assert_eq!(body["max_pitch_rate"], one["max_pitch_rate"]);
    let o = run(&["simulate", "--set", "thrust_direction=sideways"]);
    assert!(stderr(&o).contains("give rail or body"), "{}", stderr(&o));
    let tmp = tempfile::tempdir().unwrap();
    let spec = tmp.path().join("s.json");
    std::fs::write(
        &spec,
        r#"{"name": "dir", "base": {"N": 4, "dt": 4e-4},
            "axes": {"thrust_direction": {"values": ["rail", "body"]}, "L": {"values": [8, 10]}}}"#,
    )
    .unwrap();
    let out = tmp.path().join("out");
    sweep_ok(&spec, &out);
    let rows = rows(&out);
    assert_eq!((&rows[0][1], &rows[2][1]), ("0", "1"));
    let table = tipoff::study::store::ResultsTable::read(&out).unwrap();
    let data = tipoff::study::analysis::chart_data(&table, "max_pitch_rate").unwrap();
    let figs = tipoff::chart::figures::sweep_figures(&data).unwrap();
    let labels: Vec<String> = figs
        .iter()
        .filter_map(|(_, f)| match f {
            tipoff::chart::figures::SweepFigure::Line(l) => {
                Some(l.series.iter().map(|s| s.label.clone()))
            }
            _ => None,
        })
        .flatten()
        .collect();
    assert!(
        labels.contains(&"thrust_direction = body".to_string()),
        "{labels:?}"
    );
    std::fs::write(
        &spec,
        r#"{"name": "dir", "base": {"thrust_direction": "up"}}"#,
    )
    .unwrap();
    let o = run(&["plan", spec.to_str().unwrap()]);
    assert!(
        stderr(&o).contains(
            "$.base.thrust_direction: `up` is not a value of thrust_direction: give rail or body"
        ),
        "{}",
        stderr(&o)
    );
}
