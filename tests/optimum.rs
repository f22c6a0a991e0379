//! `tipoff optimum` end to end: the best designs of a sweep checked against its results.csv
//! itself, refinement that is never worse than the grid and stays in bounds, and clear errors.

mod common;

use common::cli::{check_chart, quick_sweep as run_sweep, tipoff};
use std::path::Path;

fn optimum_json(dir: &Path, extra: &[&str]) -> serde_json::Value {
    let out = tipoff()
        .args(["optimum", dir.to_str().unwrap(), "--json"])
        .args(extra)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn optimum_is_the_true_minimum_of_results_under_constraints() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = run_sweep(
        tmp.path(),
        "opt",
        r#"{"L": {"from": 6, "to": 10, "count": 9}, "d": {"from": 2.6, "to": 4.2, "count": 9}}"#,
    );
    let mut r = csv::Reader::from_path(dir.join("results.csv")).unwrap();
    let h = r.headers().unwrap().clone();
    let col = |n: &str| h.iter().position(|c| c == n).unwrap();
    let rows: Vec<(f64, f64, f64)> = r
        .records()
        .map(|r| r.unwrap())
        .filter(|r| &r[col("status")] == "ok")
        .map(|r| {
            (
                r[1].parse().unwrap(),
                r[2].parse().unwrap(),
                r[col("max_pitch_rate")].parse().unwrap(),
            )
        })
        .collect();
    for (constraints, keep) in [
        (
            vec![],
            Box::new(|_: f64, _: f64| true) as Box<dyn Fn(f64, f64) -> bool>,
        ),
        (
            vec!["--where", "L>=8", "--where", "d<3.5"],
            Box::new(|l, d| l >= 8.0 && d < 3.5),
        ),
    ] {
        let v = optimum_json(&dir, &constraints);
        let want = rows
            .iter()
            .filter(|r| keep(r.0, r.1))
            .map(|r| r.2)
            .fold(f64::INFINITY, f64::min);
        assert_eq!(v["best"]["value"].as_f64().unwrap(), want);
        assert_eq!(v["best"]["metric"], "max_pitch_rate");
        assert!(keep(
            v["best"]["L"].as_f64().unwrap(),
            v["best"]["d"].as_f64().unwrap()
        ));
        let top: Vec<f64> = v["top"]
            .as_array()
            .unwrap()
            .iter()
            .map(|d| d["value"].as_f64().unwrap())
            .collect();
        assert!(
            top.windows(2).all(|w| w[0] <= w[1]),
            "top is sorted: {top:?}"
        );
        // The best d for each L is the minimum over d at that L.
        for t in v["best_d_per_l"].as_array().unwrap() {
            let l = t["L"].as_f64().unwrap();
            let m = rows
                .iter()
                .filter(|r| r.0 == l && keep(r.0, r.1))
                .map(|r| r.2)
                .fold(f64::INFINITY, f64::min);
            assert_eq!(t["value"].as_f64().unwrap(), m);
        }
    }
    // Each query keeps its own answer: the constrained one never rewrote the plain one.
    let read = |name: &str| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(dir.join(name)).unwrap()).unwrap()
    };
    let (plain, constrained) = (
        read("optimum.json"),
        read("optimum-max_pitch_rate-where-L-ge-8-where-d-lt-3.5.json"),
    );
    assert_eq!(plain["query"]["constraints"], serde_json::json!([]));
    assert_eq!(
        constrained["query"]["constraints"],
        serde_json::json!(["L>=8", "d<3.5"])
    );
    assert!(
        constrained["query"]["command"]
            .as_str()
            .unwrap()
            .contains("--where 'L>=8' --where 'd<3.5'")
    );
    check_chart(&dir.join("max_pitch_rate-best-d-per-L"));
    check_chart(&dir.join("optimum-max_pitch_rate-where-L-ge-8-where-d-lt-3.5-best-d-per-L"));
}

#[test]
fn refinement_is_never_worse_and_stays_in_bounds() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = run_sweep(
        tmp.path(),
        "ref",
        r#"{"L": {"from": 6, "to": 9, "count": 7}, "d": {"from": 2.6, "to": 3.8, "count": 7}}"#,
    );
    for extra in [
        &["--refine"][..],
        &["--refine", "--where", "L<=7.2", "--where", "d>=3.0"][..],
    ] {
        let v = optimum_json(&dir, extra);
        let (best, refined) = (&v["best"], &v["refined"]);
        assert!(refined["value"].as_f64().unwrap() <= best["value"].as_f64().unwrap());
        let (l, d) = (
            refined["L"].as_f64().unwrap(),
            refined["d"].as_f64().unwrap(),
        );
        assert!(
            (6.0..=9.0).contains(&l) && (2.6..=3.8).contains(&d),
            "inside the axes: L={l} d={d}"
        );
        if extra.len() > 1 {
            assert!(l <= 7.2 && d >= 3.0, "inside the constraints: L={l} d={d}");
        }
        // The refined value is what the engine gives at that design.
        let sim = tipoff()
            .args(["simulate", "--json", "--set", "N=4", "--set", "dt=5e-4"])
            .args(["--set", &format!("L={l}"), "--set", &format!("d={d}")])
            .output()
            .unwrap();
        let s: serde_json::Value = serde_json::from_slice(&sim.stdout).unwrap();
        assert_eq!(s["max_pitch_rate"].as_f64(), refined["value"].as_f64());
    }
}

#[test]
fn a_bad_where_is_a_clear_error() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = run_sweep(tmp.path(), "w", r#"{"d": {"values": [2.6, 3.0]}}"#);
    for (expr, needle) in [
        ("d<<3", "`<3` is not a finite number"),
        ("speed<3", "unknown name `speed`; valid: EI"),
        ("d 3", "expected NAME OP NUMBER"),
        ("d>=x", "`x` is not a finite number"),
    ] {
        let out = tipoff()
            .args(["optimum", dir.to_str().unwrap(), "--where", expr])
            .output()
            .unwrap();
        assert!(!out.status.success(), "{expr}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(needle), "{expr}: {err}");
    }
    let out = tipoff()
        .args(["optimum", dir.to_str().unwrap(), "--where", "d>9"])
        .output()
        .unwrap();
    assert!(String::from_utf8_lossy(&out.stderr).contains("no ok point satisfies the constraints"));
}

/// A design on the end of an axis is flagged as an edge to extend only where the designs beyond
/// it would be valid: at d = d1 = 2.5 m the grid's lowest d is also the valid region's, and a
/// shorter d is not worth suggesting; one grid step in from it (d = 2.8 m, with 2.5 m beyond),
/// it is.
#[test]
fn an_edge_made_by_invalid_designs_is_not_one_to_extend() {
    let tmp = tempfile::tempdir().unwrap();
    let edges = |axes: &str, name: &str| {
        let dir = run_sweep(tmp.path(), name, axes);
        let v = optimum_json(&dir, &[]);
        let on_edge: Vec<String> = v["best"]["on_edge"]
            .as_array()
            .map(|a| {
                a.iter()
                    .map(|e| {
                        format!(
                            "{} {}",
                            e["parameter"].as_str().unwrap(),
                            e["end"].as_str().unwrap()
                        )
                    })
                    .collect()
            })
            .unwrap_or_default();
        (v["best"]["d"].as_f64().unwrap(), on_edge)
    };
    let (d, on_edge) = edges(
        r#"{"L": {"values": [7, 8]}, "d": {"values": [2.5, 2.8, 3.1]}}"#,
        "at-d1",
    );
    assert_eq!(d, 2.5);
    assert!(!on_edge.iter().any(|e| e.starts_with("d ")), "{on_edge:?}");
    let (d, on_edge) = edges(
        r#"{"L": {"values": [7, 8]}, "d": {"values": [2.8, 3.1, 3.4]}}"#,
        "above-d1",
    );
    assert_eq!(d, 2.8);
    assert!(on_edge.contains(&"d lowest".to_string()), "{on_edge:?}");
}

/// The same question asked again writes the same answer file whatever `--top` prints: it keeps
/// the best ten, and `--json` shows `--top`'s.
#[test]
fn asking_the_same_question_again_writes_the_same_file() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = run_sweep(
        tmp.path(),
        "again",
        r#"{"L": {"from": 6, "to": 10, "count": 5}, "d": {"from": 2.6, "to": 4.2, "count": 5}}"#,
    );
    let mut files = Vec::new();
    for top in ["3", "10", "25"] {
        let shown = optimum_json(&dir, &["--where", "L>=7", "--top", top]);
        let listed = shown["top"].as_array().unwrap().len();
        assert_eq!(listed, top.parse::<usize>().unwrap().min(20), "--top {top}");
        files.push(std::fs::read(dir.join("optimum-max_pitch_rate-where-L-ge-7.json")).unwrap());
    }
    assert!(files.windows(2).all(|w| w[0] == w[1]));
    let kept: serde_json::Value = serde_json::from_slice(&files[0]).unwrap();
    assert_eq!(kept["top"].as_array().unwrap().len(), 10);
}
