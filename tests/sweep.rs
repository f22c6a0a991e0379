//! `tipoff sweep` and `tipoff plan` end to end: specs in a temp dir, results read back.

mod common;

use common::cli::{rows, sweep, tipoff, write_spec};
use std::path::{Path, PathBuf};

const GRID: &str = r#"{
  "name": "grid",
  "base": {"N": 4, "dt": 2e-4},
  "axes": {"L": {"from": 6.0, "to": 7.0, "count": 3}, "d": {"values": [3.0, 2.6]}}
}"#;

#[test]
fn grid_count_order_and_exact_values() {
    let tmp = tempfile::tempdir().unwrap();
    let spec = write_spec(tmp.path(), "grid.json", GRID);
    let out = tmp.path().join("out");
    assert!(sweep(&spec, &out, &[]).status.success());
    let header = csv::Reader::from_path(out.join("results.csv"))
        .unwrap()
        .headers()
        .unwrap()
        .clone();
    let names: Vec<&str> = header.iter().collect();
    assert_eq!(&names[..5], ["index", "L", "d", "status", "reason"]);
    let metrics = tipoff::response::METRICS.iter().filter(|m| !m.needs_rigid);
    for m in metrics.map(|m| m.name).chain(["d1"]) {
        assert!(names.contains(&m), "{m}");
    }
    let rows = rows(&out);
    let got: Vec<(String, String, String)> = rows
        .iter()
        .map(|r| (r[0].into(), r[1].into(), r[2].into()))
        .collect();
    let want: Vec<(String, String, String)> = [
        ("6", "3"),
        ("6", "2.6"),
        ("6.5", "3"),
        ("6.5", "2.6"),
        ("7", "3"),
        ("7", "2.6"),
    ]
    .iter()
    .enumerate()
    .map(|(i, (l, d))| (i.to_string(), l.to_string(), d.to_string()))
    .collect();
    assert_eq!(got, want);
    assert!(rows.iter().all(|r| &r[3] == "ok"));
    // The results match a single simulation of the same point, to the last bit.
    let single = tipoff()
        .args([
            "simulate", "--json", "--set", "N=4", "--set", "dt=2e-4", "--set", "L=6.5", "--set",
            "d=2.6",
        ])
        .output()
        .unwrap();
    let v: serde_json::Value = serde_json::from_slice(&single.stdout).unwrap();
    let col = names.iter().position(|n| *n == "max_pitch_rate").unwrap();
    assert_eq!(
        rows[3][col].parse::<f64>().unwrap(),
        v["max_pitch_rate"].as_f64().unwrap()
    );
    let meta: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("sweep.json")).unwrap()).unwrap();
    assert_eq!(meta["status"], "complete");
    assert_eq!(meta["counts"]["ok"], 6);
    assert_eq!(meta["spec"]["base"]["N"], 4);
    assert_eq!(meta["spec"]["base"]["EI"], 1.2e7);
    // Timings go to the untracked runs.log, never into sweep.json (the same bytes on any machine).
    assert!(meta.get("wall_time_s").is_none() && meta.get("points_per_second").is_none());
    let log = std::fs::read_to_string(out.join("runs.log")).unwrap();
    let run: serde_json::Value = serde_json::from_str(log.lines().last().unwrap()).unwrap();
    assert!(run["points_per_second"].as_f64().unwrap() > 0.0, "{log}");
}

#[test]
fn step_ranges_are_computed_by_index() {
    let tmp = tempfile::tempdir().unwrap();
    let spec = write_spec(
        tmp.path(),
        "s.json",
        r#"{"name": "s", "base": {"N": 2, "dt": 5e-4}, "axes": {"xi": {"from": 0.0, "to": 0.3, "step": 0.1}}}"#,
    );
    let out = tmp.path().join("out");
    assert!(sweep(&spec, &out, &[]).status.success());
    let xs: Vec<f64> = rows(&out).iter().map(|r| r[1].parse().unwrap()).collect();
    // Index arithmetic, not repeated addition (0.1 + 0.1 + 0.1 would give 0.30000000000000004).
    assert_eq!(xs, vec![0.0, 0.1, 0.2, 0.3]);
}

#[test]
fn invalid_and_failed_points_are_rows_with_reasons() {
    let tmp = tempfile::tempdir().unwrap();
    let spec = write_spec(
        tmp.path(),
        "bad.json",
        r#"{"name": "bad", "base": {"N": 4, "dt": 2e-4},
            "axes": {"L": {"values": [3.0, 8.0]}, "rho_A": {"values": [150.0, 1e-300]}}}"#,
    );
    let out = tmp.path().join("out");
    let result = sweep(&spec, &out, &[]);
    let rows = rows(&out);
    assert_eq!(rows.len(), 4);
    assert_eq!(&rows[0][3], "invalid");
    assert!(
        rows[0][4].contains("front shoe would start off the guideway"),
        "{}",
        &rows[0][4]
    );
    assert_eq!(&rows[2][3], "ok");
    assert_eq!(&rows[3][3], "failed");
    assert!(rows[3][4].contains("non-finite"), "{}", &rows[3][4]);
    assert_eq!(
        result.status.code(),
        Some(1),
        "a failed point makes the exit code non-zero"
    );
    // Invalid points alone are by design: exit 0.
    let spec = write_spec(
        tmp.path(),
        "inv.json",
        r#"{"name": "inv", "base": {"N": 4, "dt": 2e-4}, "axes": {"L": {"values": [3.0, 8.0]}}}"#,
    );
    assert_eq!(
        sweep(&spec, &tmp.path().join("inv"), &[]).status.code(),
        Some(0)
    );
}

#[test]
fn guideway_both_and_cg_fraction_add_columns() {
    let tmp = tempfile::tempdir().unwrap();
    let spec = write_spec(
        tmp.path(),
        "b.json",
        r#"{"name": "b", "base": {"N": 4, "dt": 2e-4}, "guideway": "both", "cg_fraction": 0.5,
            "axes": {"d": {"values": [3.0, 4.0]}}}"#,
    );
    let out = tmp.path().join("out");
    assert!(sweep(&spec, &out, &[]).status.success());
    let mut r = csv::Reader::from_path(out.join("results.csv")).unwrap();
    let h = r.headers().unwrap().clone();
    let col = |n: &str| h.iter().position(|c| c == n).unwrap();
    let rows: Vec<_> = r.records().map(|r| r.unwrap()).collect();
    assert_eq!(&rows[1][col("d1")], "2");
    let (e, rg, ratio): (f64, f64, f64) = (
        rows[0][col("max_pitch_rate")].parse().unwrap(),
        rows[0][col("rigid_max_pitch_rate")].parse().unwrap(),
        rows[0][col("elastic_rigid_ratio")].parse().unwrap(),
    );
    assert_eq!(ratio, e / rg);
}

#[test]
fn results_are_identical_for_one_and_two_threads() {
    let tmp = tempfile::tempdir().unwrap();
    let spec = write_spec(
        tmp.path(),
        "t.json",
        r#"{"name": "t", "base": {"N": 6, "dt": 2e-4},
            "axes": {"L": {"from": 6, "to": 9, "count": 9}, "d": {"from": 2.6, "to": 4.6, "count": 11}}}"#,
    );
    let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
    assert!(sweep(&spec, &a, &["--threads", "1"]).status.success());
    assert!(sweep(&spec, &b, &["--threads", "2"]).status.success());
    let (ra, rb) = (
        std::fs::read(a.join("results.csv")).unwrap(),
        std::fs::read(b.join("results.csv")).unwrap(),
    );
    assert_eq!(ra, rb);
    assert_eq!(rows(&a).len(), 99);
}

/// A design's row is the same bits whichever designs share its chunk (the batch a thread runs)
/// and thread: L = 8, d = 3.2 run in a 5 × 4 grid on two threads, in a 2 × 3 grid on one, as the
/// last of 750 points on one thread (the second chunk, after 512 others), and alone by `tipoff
/// simulate --json`, at the default N and dt.
#[test]
fn a_designs_row_does_not_depend_on_its_neighbours() {
    let tmp = tempfile::tempdir().unwrap();
    let specs = [
        (
            r#"{"L": {"values": [6, 7, 8, 9, 10]}, "d": {"values": [2.6, 3.2, 3.8, 4.4]}}"#,
            "2",
        ),
        (
            r#"{"L": {"values": [8, 8.5]}, "d": {"values": [3.0, 3.2, 3.4]}}"#,
            "1",
        ),
        (
            r#"{"L": {"from": 6, "to": 8, "count": 30}, "d": {"from": 2.6, "to": 3.2, "count": 25}}"#,
            "1",
        ),
    ];
    let mut seen = Vec::new();
    for (k, (axes, threads)) in specs.iter().enumerate() {
        let name = format!("n{k}");
        let spec = write_spec(
            tmp.path(),
            &format!("{name}.json"),
            &format!(r#"{{"name": "{name}", "axes": {axes}}}"#),
        );
        let out = tmp.path().join(&name);
        let o = sweep(&spec, &out, &["--threads", threads]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let mut r = csv::Reader::from_path(out.join("results.csv")).unwrap();
        let h = r.headers().unwrap().clone();
        let col = |n: &str| h.iter().position(|c| c == n).unwrap();
        let (l, d, rate, force) = (
            col("L"),
            col("d"),
            col("max_pitch_rate"),
            col("min_rear_force"),
        );
        let row = r
            .records()
            .map(|r| r.unwrap())
            .find(|r| r[l].parse::<f64>().unwrap() == 8.0 && r[d].parse::<f64>().unwrap() == 3.2)
            .unwrap();
        if k == 2 {
            // Past the first chunk of a one-thread run: its chunk-mates are other designs.
            let index: u64 = row[col("index")].parse().unwrap();
            assert!(index >= tipoff::study::run::chunk_size(1), "{index}");
        }
        seen.push((row[rate].to_string(), row[force].to_string()));
    }
    let o = tipoff()
        .args(["simulate", "--json", "--set", "L=8", "--set", "d=3.2"])
        .output()
        .unwrap();
    let alone: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let num = |s: &str| s.parse::<f64>().unwrap();
    for (rate, force) in &seen {
        assert_eq!(num(rate), alone["max_pitch_rate"].as_f64().unwrap());
        assert_eq!(num(force), alone["min_rear_force"].as_f64().unwrap());
    }
    assert!(seen.windows(2).all(|w| w[0] == w[1]), "{seen:?}");
}

#[test]
fn a_sweep_killed_with_sigkill_resumes_to_the_same_bytes() {
    let tmp = tempfile::tempdir().unwrap();
    let spec = write_spec(
        tmp.path(),
        "k.json",
        r#"{"name": "k", "axes": {"L": {"from": 6, "to": 12, "count": 40}, "d": {"from": 2.6, "to": 4.6, "count": 50}}}"#,
    );
    let (whole, killed) = (tmp.path().join("whole"), tmp.path().join("killed"));
    assert!(sweep(&spec, &whole, &["--threads", "2"]).status.success());
    let mut child = std::process::Command::new(common::cli::bin())
        .args([
            "sweep",
            spec.to_str().unwrap(),
            "--out",
            killed.to_str().unwrap(),
            "--quiet",
            // Pinned, so the kill lands mid-run on any machine.
            "--threads",
            "1",
        ])
        .spawn()
        .unwrap();
    let results = killed.join("results.csv");
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(60);
    loop {
        let lines = std::fs::read(&results)
            .map(|t| t.iter().filter(|&&b| b == b'\n').count())
            .unwrap_or(0);
        if lines > 200 {
            break;
        }
        assert!(
            std::time::Instant::now() < deadline,
            "the sweep wrote nothing"
        );
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    // Complete rows only: the kill may land mid-line, and a torn last line has no newline.
    let partial = std::fs::read_to_string(&results)
        .unwrap()
        .matches('\n')
        .count()
        - 1;
    assert!(
        partial > 0 && partial < 2000,
        "killed mid-run ({partial} rows)"
    );
    let meta = std::fs::read_to_string(killed.join("sweep.json")).unwrap();
    assert!(
        meta.contains("\"running\""),
        "sweep.json says the run did not finish"
    );
    // Rerun without --resume: refused, with the count of finished rows and both ways on, and
    // nothing touched (it used to start over and discard them without a word).
    let before = std::fs::read(&results).unwrap();
    let again = sweep(&spec, &killed, &["--threads", "2"]);
    assert_eq!(again.status.code(), Some(2));
    let err = String::from_utf8_lossy(&again.stderr);
    assert!(
        err.contains(&format!(
            "already holds {partial} of the 2000 rows of this sweep"
        )),
        "{err}"
    );
    assert!(err.contains("--resume") && err.contains("--force"), "{err}");
    assert_eq!(std::fs::read(&results).unwrap(), before);
    assert!(
        sweep(&spec, &killed, &["--resume", "--threads", "2"])
            .status
            .success()
    );
    assert_eq!(
        std::fs::read(&results).unwrap(),
        std::fs::read(whole.join("results.csv")).unwrap()
    );
}

#[test]
fn a_directory_of_another_spec_is_never_overwritten() {
    let tmp = tempfile::tempdir().unwrap();
    let spec = write_spec(tmp.path(), "grid.json", GRID);
    let other = write_spec(
        tmp.path(),
        "other.json",
        &GRID.replace("\"count\": 3", "\"count\": 4"),
    );
    let out = tmp.path().join("out");
    assert!(sweep(&spec, &out, &[]).status.success());
    let before = std::fs::read(out.join("results.csv")).unwrap();
    for extra in [&[][..], &["--resume"][..], &["--force"][..]] {
        let res = sweep(&other, &out, extra);
        assert!(!res.status.success());
        let err = String::from_utf8_lossy(&res.stderr);
        assert!(err.contains("holds results of a different spec"), "{err}");
    }
    assert_eq!(std::fs::read(out.join("results.csv")).unwrap(), before);
    // A description says what the study is for, not what its rows are: edited, the directory
    // resumes with every row kept (and its sweep.json takes the new words).
    let described = write_spec(
        tmp.path(),
        "described.json",
        &GRID.replace(
            "\"name\": \"grid\",",
            "\"name\": \"grid\", \"description\": \"new words\",",
        ),
    );
    let res = sweep(&described, &out, &["--resume"]);
    assert!(
        res.status.success(),
        "{}",
        String::from_utf8_lossy(&res.stderr)
    );
    assert_eq!(std::fs::read(out.join("results.csv")).unwrap(), before);
    assert_eq!(meta(&out)["spec"]["description"], "new words");
}

/// A finished sweep run again is refused unless told what to do: --resume keeps every row and
/// computes none, --force recomputes them all (runs.log says which).
#[test]
fn a_finished_sweep_is_kept_unless_resumed_or_forced() {
    let tmp = tempfile::tempdir().unwrap();
    let spec = write_spec(tmp.path(), "grid.json", GRID);
    let out = tmp.path().join("out");
    assert!(sweep(&spec, &out, &[]).status.success());
    let before = std::fs::read(out.join("results.csv")).unwrap();
    let again = sweep(&spec, &out, &[]);
    assert_eq!(again.status.code(), Some(2));
    let err = String::from_utf8_lossy(&again.stderr);
    assert!(
        err.contains("already holds 6 of the 6 rows of this sweep, finished"),
        "{err}"
    );
    let both = sweep(&spec, &out, &["--resume", "--force"]);
    assert!(!both.status.success(), "--resume and --force conflict");
    let log = || std::fs::read_to_string(out.join("runs.log")).unwrap();
    assert!(sweep(&spec, &out, &["--resume"]).status.success());
    assert!(
        log()
            .lines()
            .last()
            .unwrap()
            .contains("\"kept\":6,\"computed\":0"),
        "{}",
        log()
    );
    assert!(sweep(&spec, &out, &["--force"]).status.success());
    assert_eq!(
        log().lines().count(),
        1,
        "a fresh start begins a new history"
    );
    assert!(log().contains("\"kept\":0,\"computed\":6"), "{}", log());
    assert_eq!(std::fs::read(out.join("results.csv")).unwrap(), before);
}

#[test]
fn spec_errors_name_file_path_and_fix() {
    let tmp = tempfile::tempdir().unwrap();
    let cases: &[(&str, &str)] = &[
        (
            "{\"name\": \"x\",\n \"axes\": {\"L\": {\"count\": 3,}}}",
            "malformed JSON at line 2",
        ),
        (
            r#"{"name": "x", "axez": {}}"#,
            "$.axez: unknown field `axez`",
        ),
        (r#"{"name": "x", "axez": {}}"#, "did you mean `axes`?"),
        (
            r#"{"name": "x", "axes": {"Lx": {"values": [1]}}}"#,
            "$.axes.Lx: unknown parameter `Lx`, did you mean `L`?",
        ),
        (
            r#"{"name": "x", "base": {"thetaE": 1}}"#,
            "$.base.thetaE: unknown parameter `thetaE`, did you mean `theta_E`?",
        ),
        (
            r#"{"name": "x", "axes": {"L": {"values": []}}}"#,
            "$.axes.L.values: empty",
        ),
        (
            r#"{"name": "x", "axes": {"L": {"from": 6, "to": 8, "count": 0}}}"#,
            "$.axes.L.count: 0: expected a count >= 1",
        ),
        (
            r#"{"name": "x", "axes": {"L": {"from": 6, "to": 8, "step": 0}}}"#,
            "$.axes.L.step: 0: expected a step > 0",
        ),
        (
            r#"{"name": "x", "axes": {"L": {"from": 6, "to": 8, "step": 0.3}}}"#,
            "does not reach to = 8",
        ),
        (
            r#"{"name": "x", "axes": {"L": {"values": [6]}, "L": {"values": [7]}}}"#,
            "duplicate key `L`",
        ),
        (
            r#"{"name": "x", "base": {"L": 7}, "axes": {"L": {"values": [6]}}}"#,
            "$.axes.L: `L` is both in `base` and in `axes`",
        ),
        (
            r#"{"name": "x", "axes": {"L": {"from": 6, "to": 8}}}"#,
            "needs exactly one of",
        ),
        (
            r#"{"name": "x", "axes": {"L": {"values": ["NaN"]}}}"#,
            "$.axes.L.values[0]: invalid type: string",
        ),
        (r#"{"name": "x", "base": {"N": 2.5}}"#, "$.base.N: N = 2.5"),
        (
            r#"{"name": "../escape"}"#,
            "$.name: `../escape` is not a valid sweep name",
        ),
        (
            r#"{"name": "x", "guideway": "soft"}"#,
            "$.guideway: unknown variant `soft`",
        ),
        (
            r#"{"name": "x", "cg_fraction": 2}"#,
            "$.cg_fraction: 2: expected 0 <= cg_fraction <= 1",
        ),
        (
            r#"{"name": "x", "axes": {"L": {"from": 6, "to": 9, "count": 3000}, "d": {"from": 2.6, "to": 4.6, "count": 4000}}}"#,
            "larger than the limit of 10000000 points (at most 3333 here); use fewer values or raise the limit with --max-points",
        ),
    ];
    for (i, (text, needle)) in cases.iter().enumerate() {
        let spec = write_spec(tmp.path(), &format!("case{i}.json"), text);
        let res = sweep(&spec, &tmp.path().join(format!("o{i}")), &[]);
        assert!(!res.status.success(), "case {i} should fail");
        let err = String::from_utf8_lossy(&res.stderr);
        assert!(
            err.contains(&format!("case{i}.json")),
            "case {i}: no file name in {err}"
        );
        assert!(err.contains(needle), "case {i}: `{needle}` not in {err}");
        assert!(
            !tmp.path().join(format!("o{i}")).exists(),
            "case {i}: nothing is written for a bad spec"
        );
    }
    let spec = write_spec(tmp.path(), "cap.json", GRID);
    let res = sweep(&spec, &tmp.path().join("cap"), &["--max-points", "5"]);
    assert!(String::from_utf8_lossy(&res.stderr).contains("larger than the limit of 5 points"));
}

#[test]
fn plan_prints_axes_points_and_estimate_and_runs_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let spec = write_spec(tmp.path(), "grid.json", GRID);
    let out = tipoff()
        .current_dir(tmp.path())
        .args(["plan", "grid.json"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("6 points"), "{text}");
    assert!(
        text.contains("L") && text.contains("3 values from 6 to 7"),
        "{text}"
    );
    assert!(text.contains("estimated run time"), "{text}");
    assert!(!tmp.path().join("results").exists());
    drop(spec);
}

#[test]
fn default_directory_is_results_slash_name() {
    let tmp = tempfile::tempdir().unwrap();
    write_spec(tmp.path(), "grid.json", GRID);
    tipoff()
        .current_dir(tmp.path())
        .args(["sweep", "grid.json", "--quiet"])
        .assert()
        .success();
    assert!(tmp.path().join("results/grid/results.csv").exists());
    assert!(tmp.path().join("results/grid/sweep.json").exists());
}

/// sweep.json, parsed.
fn meta(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("sweep.json")).unwrap()).unwrap()
}

#[test]
fn shards_merge_into_the_bytes_of_an_unsharded_run() {
    let tmp = tempfile::tempdir().unwrap();
    let spec = write_spec(
        tmp.path(),
        "sh.json",
        r#"{"name": "sh", "base": {"N": 4, "dt": 5e-4}, "axes": {"L": {"values": [3.0, 6, 7, 8]}, "d": {"from": 2.6, "to": 4.6, "count": 5}}}"#,
    );
    let (whole, parts) = (tmp.path().join("whole"), tmp.path().join("parts"));
    assert!(sweep(&spec, &whole, &[]).status.success());
    for k in 0..3 {
        assert!(
            sweep(&spec, &parts, &["--shard", &format!("{k}/3")])
                .status
                .success()
        );
        assert!(
            !parts.join("results.csv").exists(),
            "a shard writes only its own part"
        );
        if k == 1 {
            let out = tipoff()
                .args(["merge", parts.to_str().unwrap()])
                .output()
                .unwrap();
            assert!(!out.status.success());
            assert!(
                String::from_utf8_lossy(&out.stderr).contains("missing shards 2/3"),
                "{}",
                String::from_utf8_lossy(&out.stderr)
            );
        }
    }
    tipoff()
        .args(["merge", parts.to_str().unwrap()])
        .assert()
        .success();
    assert_eq!(
        std::fs::read(parts.join("results.csv")).unwrap(),
        std::fs::read(whole.join("results.csv")).unwrap()
    );
    assert_eq!(
        std::fs::read(parts.join("sweep.json")).unwrap(),
        std::fs::read(whole.join("sweep.json")).unwrap(),
        "the merged sweep.json is the unsharded one, byte for byte"
    );
    assert!(parts.join("max_pitch_rate-contour.png").exists());
    // A shard of another spec is named and refused.
    let other = write_spec(
        tmp.path(),
        "other.json",
        &std::fs::read_to_string(&spec)
            .unwrap()
            .replace("\"count\": 5", "\"count\": 6"),
    );
    let mixed = tmp.path().join("mixed");
    for (k, s) in [(0, &spec), (1, &other)] {
        assert!(
            sweep(s, &mixed, &["--shard", &format!("{k}/2")])
                .status
                .success()
        );
    }
    let out = tipoff()
        .args(["merge", mixed.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("shard 1/2 was written by a different spec")
    );
}

/// Every file under `dir`, with its bytes.
fn snapshot(dir: &Path) -> std::collections::BTreeMap<PathBuf, Vec<u8>> {
    common::cli::files(dir)
        .into_iter()
        .map(|f| {
            let bytes = std::fs::read(dir.join(&f)).unwrap();
            (dir.join(f), bytes)
        })
        .collect()
}

fn stderr(out: &std::process::Output) -> String {
    String::from_utf8_lossy(&out.stderr).to_string()
}

#[test]
fn a_resume_over_a_changed_header_is_refused_and_touches_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let spec = write_spec(tmp.path(), "grid.json", GRID);
    let out = tmp.path().join("out");
    assert!(sweep(&spec, &out, &[]).status.success());
    let path = out.join("results.csv");
    let text = std::fs::read_to_string(&path).unwrap();
    std::fs::write(&path, text.replacen("max_pitch_rate", "max_rate", 1)).unwrap();
    let before = snapshot(&out);
    let res = sweep(&spec, &out, &["--resume"]);
    assert!(!res.status.success());
    let err = stderr(&res);
    assert!(
        err.contains("results.csv: its header does not match this spec")
            && err.contains("is `max_rate` where this spec writes `max_pitch_rate`")
            && err.contains("--out"),
        "{err}"
    );
    assert_eq!(snapshot(&out), before, "every byte as it was");
}

#[test]
fn a_resume_over_another_fingerprint_is_refused_and_touches_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let spec = write_spec(tmp.path(), "grid.json", GRID);
    let out = tmp.path().join("out");
    assert!(sweep(&spec, &out, &[]).status.success());
    let meta = out.join("sweep.json");
    let text = std::fs::read_to_string(&meta).unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let fp = v["fingerprint"].as_str().unwrap();
    std::fs::write(&meta, text.replace(fp, "0123456789abcdef")).unwrap();
    let before = snapshot(&out);
    for extra in [&["--resume"][..], &[][..]] {
        let res = sweep(&spec, &out, extra);
        assert!(!res.status.success());
        let err = stderr(&res);
        assert!(err.contains("fingerprint 0123456789abcdef"), "{err}");
        assert_eq!(snapshot(&out), before, "every byte as it was ({extra:?})");
    }
}

#[test]
fn a_torn_line_is_the_only_thing_a_resume_cuts() {
    let tmp = tempfile::tempdir().unwrap();
    let spec = write_spec(tmp.path(), "grid.json", GRID);
    let out = tmp.path().join("out");
    assert!(sweep(&spec, &out, &[]).status.success());
    let path = out.join("results.csv");
    let full = std::fs::read(&path).unwrap();
    let text = String::from_utf8(full.clone()).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let prefix: usize = lines[..3].iter().map(|l| l.len() + 1).sum();
    // Two whole rows then half a row: recovered, the whole rows kept byte for byte.
    std::fs::write(&path, &full[..prefix + 10]).unwrap();
    assert!(sweep(&spec, &out, &["--resume"]).status.success());
    assert_eq!(std::fs::read(&path).unwrap(), full);
    // A whole row out of place is not a torn line: refused, nothing cut.
    let swapped = format!("{}\n{}\n{}\n{}\n", lines[0], lines[1], lines[3], lines[2]);
    std::fs::write(&path, &swapped).unwrap();
    let before = snapshot(&out);
    let res = sweep(&spec, &out, &["--resume"]);
    assert!(!res.status.success());
    assert!(
        stderr(&res).contains("line 3 is not point 1"),
        "{}",
        stderr(&res)
    );
    assert_eq!(snapshot(&out), before);
    // A stranger's results.csv (no sweep.json records it) is not replaced by a fresh run.
    let stranger = tmp.path().join("stranger");
    std::fs::create_dir_all(&stranger).unwrap();
    std::fs::write(stranger.join("results.csv"), "a,b\n1,2\n").unwrap();
    let res = sweep(&spec, &stranger, &[]);
    assert!(!res.status.success());
    assert!(
        stderr(&res).contains("records no sweep that wrote it"),
        "{}",
        stderr(&res)
    );
    assert_eq!(
        std::fs::read(stranger.join("results.csv")).unwrap(),
        b"a,b\n1,2\n"
    );
}

#[test]
fn a_failed_merge_leaves_every_shard_as_it_was() {
    let tmp = tempfile::tempdir().unwrap();
    let spec = write_spec(tmp.path(), "grid.json", GRID);
    let parts = tmp.path().join("parts");
    for k in 0..2 {
        assert!(
            sweep(&spec, &parts, &["--shard", &format!("{k}/2")])
                .status
                .success()
        );
    }
    let merge = || {
        tipoff()
            .args(["merge", parts.to_str().unwrap()])
            .output()
            .unwrap()
    };
    // Shard 1 with a renamed column; then shard 1 with a torn last row.
    let shard1 = parts.join("shard-1-of-2/results.csv");
    let good = std::fs::read_to_string(&shard1).unwrap();
    let torn = good[..good.len() - 5].to_string();
    for (text, needle) in [
        (
            good.replacen("reason", "why", 1),
            "its header does not match",
        ),
        (torn, "shard 1/2 is incomplete (2 of 3 rows)"),
    ] {
        std::fs::write(&shard1, &text).unwrap();
        let before = snapshot(&parts);
        let res = merge();
        assert!(!res.status.success());
        assert!(stderr(&res).contains(needle), "{}", stderr(&res));
        assert_eq!(snapshot(&parts), before, "merge only reads shards");
    }
    std::fs::write(&shard1, &good).unwrap();
    assert!(merge().status.success());
}

#[test]
fn a_base_invalid_for_every_point_is_refused_before_anything_runs() {
    let tmp = tempfile::tempdir().unwrap();
    let spec = write_spec(
        tmp.path(),
        "bad.json",
        r#"{"name": "bad", "base": {"EI": -1}, "axes": {"d": {"values": [3, 3.5]}}}"#,
    );
    let out = tmp.path().join("out");
    let res = sweep(&spec, &out, &[]);
    assert_eq!(res.status.code(), Some(2));
    let err = String::from_utf8_lossy(&res.stderr);
    assert!(
        err.contains("bad.json: $.base.EI: EI = -1: expected a finite number > 0"),
        "{err}"
    );
    assert!(!out.exists(), "nothing was created");
}

#[test]
fn a_sweep_with_no_valid_point_fails_and_plan_says_why() {
    let tmp = tempfile::tempdir().unwrap();
    let text = r#"{"name": "none", "axes": {"L": {"values": [3, 3.5]}}}"#;
    let spec = write_spec(tmp.path(), "none.json", text);
    let res = sweep(&spec, &tmp.path().join("out"), &[]);
    assert_eq!(res.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&res.stderr).contains("no point of the grid is valid"));
    let plan = tipoff()
        .args(["plan", spec.to_str().unwrap()])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&plan.stdout);
    assert!(text.contains("2 of 2 points are invalid"), "{text}");
    assert!(
        text.contains("the front shoe would start off the guideway"),
        "{text}"
    );
    assert!(text.contains("base in force: EI=12000000"), "{text}");
    assert!(text.contains("assuming an idle machine"), "{text}");
}

/// Design work defaults to the consistent convention, and sweep.json records the one in force.
#[test]
fn a_spec_without_conventions_runs_and_records_the_consistent_one() {
    let tmp = tempfile::tempdir().unwrap();
    let spec = write_spec(tmp.path(), "grid.json", GRID);
    let out = tmp.path().join("out");
    assert!(sweep(&spec, &out, &[]).status.success());
    assert_eq!(meta(&out)["spec"]["conventions"], "consistent");
    let paper = write_spec(
        tmp.path(),
        "paper.json",
        &GRID.replace(
            "\"name\": \"grid\"",
            "\"name\": \"grid\", \"conventions\": \"paper\"",
        ),
    );
    let out = tmp.path().join("paper");
    assert!(sweep(&paper, &out, &[]).status.success());
    assert_eq!(meta(&out)["spec"]["conventions"], "paper");
}

const SAMPLED: &str = r#"{
  "name": "dispersion",
  "base": {"N": 4, "dt": 5e-4},
  "axes": {"L": {"values": [7.0, 9.0]}},
  "uncertain": {
    "thrust_scale": {"normal": {"mean": 1.0, "sd": 0.02}},
    "d1": {"uniform": {"low": 2.45, "high": 2.55}},
    "thrust_angle": {"normal": {"mean": 0.0, "sd": "0.1 deg"}},
    "rail_seed": "per-sample",
    "rail_psd": {"triangular": {"low": 0, "mode": 1e-8, "high": 3e-8}}
  },
  "samples": {"method": "latin-hypercube", "count": 40, "seed": 7}
}"#;

/// A sampling study whose distribution reaches past a parameter's range runs, and says that
/// its statistics rest on the ok samples only (with how many were not), even with --quiet.
#[test]
fn a_sampling_study_with_invalid_samples_says_so() {
    let tmp = tempfile::tempdir().unwrap();
    let spec = write_spec(
        tmp.path(),
        "u.json",
        r#"{"name": "u", "base": {"N": 4, "dt": 5e-4}, "uncertain": {"xi": {"uniform": {"low": -0.5, "high": 0.1}}}, "samples": {"method": "monte-carlo", "count": 10, "seed": 1}}"#,
    );
    let o = sweep(&spec, &tmp.path().join("u"), &[]);
    assert!(o.status.success());
    let e = String::from_utf8_lossy(&o.stderr);
    let invalid = String::from_utf8(std::fs::read(tmp.path().join("u/results.csv")).unwrap())
        .unwrap()
        .lines()
        .filter(|l| l.contains(",invalid,"))
        .count();
    assert!(invalid > 0 && invalid < 10, "{invalid}");
    assert!(
        e.contains(&format!(
            "warning: {invalid} of 10 samples are invalid or failed"
        )),
        "{e}"
    );
    assert!(!e.contains("page:"), "--quiet names no page: {e}");
}

/// A sampling study runs every sample at every design point with the same values (common
/// random numbers), the same bits on one thread and two and after a resume, and its summary
/// holds what a direct computation from results.csv gives.
#[test]
fn a_sampling_study_is_reproducible_and_summarised() {
    let tmp = tempfile::tempdir().unwrap();
    let spec = write_spec(tmp.path(), "s.json", SAMPLED);
    let (one, two) = (tmp.path().join("one"), tmp.path().join("two"));
    assert!(sweep(&spec, &one, &["--threads", "1"]).status.success());
    assert!(sweep(&spec, &two, &["--threads", "2"]).status.success());
    for f in ["results.csv", "summary.csv"] {
        assert_eq!(
            std::fs::read(one.join(f)).unwrap(),
            std::fs::read(two.join(f)).unwrap(),
            "{f}"
        );
    }
    let r = rows(&one);
    assert_eq!(r.len(), 80);
    let header = csv::Reader::from_path(one.join("results.csv"))
        .unwrap()
        .headers()
        .unwrap()
        .clone();
    let col = |n: &str| header.iter().position(|h| h == n).unwrap();
    // The same sample values at both designs.
    for i in 0..40 {
        for name in [
            "sample",
            "thrust_scale",
            "d1",
            "thrust_angle",
            "rail_seed",
            "rail_psd",
        ] {
            assert_eq!(
                r[i][col(name)],
                r[40 + i][col(name)],
                "{name} of sample {i}"
            );
        }
    }
    assert_eq!(header.iter().filter(|h| *h == "d1").count(), 1);
    // A resume over a cut file finishes with the same bytes.
    let text = std::fs::read_to_string(one.join("results.csv")).unwrap();
    let cut: String = text.lines().take(30).map(|l| format!("{l}\n")).collect();
    std::fs::write(two.join("results.csv"), cut).unwrap();
    assert!(sweep(&spec, &two, &["--resume"]).status.success());
    assert_eq!(
        std::fs::read_to_string(two.join("results.csv")).unwrap(),
        text
    );
    // p50 and p99 of max_pitch_rate at design 1, recomputed from the rows.
    let mut v: Vec<f64> = r[40..]
        .iter()
        .filter(|row| &row[col("status")] == "ok")
        .map(|row| row[col("max_pitch_rate")].parse().unwrap())
        .collect();
    v.sort_by(f64::total_cmp);
    let numpy = |q: f64| {
        let h = (v.len() - 1) as f64 * q / 100.0;
        let lo = h.floor() as usize;
        v[lo] + (h - lo as f64) * (v[(lo + 1).min(v.len() - 1)] - v[lo])
    };
    let mut s = csv::Reader::from_path(one.join("summary.csv")).unwrap();
    let sh = s.headers().unwrap().clone();
    let row = s
        .records()
        .map(|r| r.unwrap())
        .find(|r| {
            &r[0] == "1" && &r[sh.iter().position(|h| h == "metric").unwrap()] == "max_pitch_rate"
        })
        .unwrap();
    let get = |n: &str| -> f64 {
        row[sh.iter().position(|h| h == n).unwrap()]
            .parse()
            .unwrap()
    };
    assert!((get("p50") - numpy(50.0)).abs() < 1e-15);
    assert!((get("p99") - numpy(99.0)).abs() < 1e-15);
    assert_eq!(get("ok") as usize, v.len());
    assert!(get("p99_lo") <= get("p99") && get("p99") <= get("p99_hi"));
    // optimum ranks the designs by a statistic from the summary.
    let out = tipoff()
        .args([
            "optimum",
            one.to_str().unwrap(),
            "--metric",
            "max_pitch_rate:p99",
            "--json",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let best: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let p99: Vec<f64> = csv::Reader::from_path(one.join("summary.csv"))
        .unwrap()
        .records()
        .map(|r| r.unwrap())
        .filter(|r| &r[sh.iter().position(|h| h == "metric").unwrap()] == "max_pitch_rate")
        .map(|r| {
            r[sh.iter().position(|h| h == "p99").unwrap()]
                .parse()
                .unwrap()
        })
        .collect();
    let least = p99.iter().copied().fold(f64::INFINITY, f64::min);
    assert_eq!(best["top"][0]["max_pitch_rate:p99"].as_f64(), Some(least));
    // sweep.json carries the objective's dispersion per design, as summary.csv has it.
    let meta: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(one.join("sweep.json")).unwrap()).unwrap();
    let designs = meta["summary"]["designs"].as_array().unwrap();
    assert_eq!(designs.len(), 2);
    assert_eq!(meta["summary"]["metric"], "max_pitch_rate");
    for (d, want) in designs.iter().zip(&p99) {
        assert_eq!(d["p99"].as_f64(), Some(*want), "{d}");
    }
    assert_eq!(designs[1]["coordinates"]["L"].as_f64(), Some(9.0));
    // nominal.csv: each design at the base values, as simulate gives it.
    let mut n = csv::Reader::from_path(one.join("nominal.csv")).unwrap();
    let nh = n.headers().unwrap().clone();
    let nominal: Vec<csv::StringRecord> = n.records().map(|r| r.unwrap()).collect();
    assert_eq!(nominal.len(), 2);
    let plain = tipoff()
        .args([
            "simulate", "--json", "--set", "N=4", "--set", "dt=5e-4", "--set", "L=9",
        ])
        .output()
        .unwrap();
    let v: serde_json::Value = serde_json::from_slice(&plain.stdout).unwrap();
    let k = nh.iter().position(|h| h == "max_pitch_rate").unwrap();
    assert_eq!(
        nominal[1][k],
        v["max_pitch_rate"].as_f64().unwrap().to_string()
    );
    // Sample i's row is reproduced bit for bit by simulate --set with its values.
    let mut args: Vec<String> = vec!["simulate".into(), "--json".into()];
    for (name, value) in [("N", "4"), ("dt", "5e-4"), ("L", &r[0][col("L")])]
        .into_iter()
        .chain(
            [
                "thrust_scale",
                "d1",
                "thrust_angle",
                "rail_seed",
                "rail_psd",
            ]
            .map(|n| (n, &r[0][col(n)])),
        )
    {
        args.push("--set".into());
        args.push(format!("{name}={value}"));
    }
    let out = tipoff().args(&args).output().unwrap();
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(
        v["max_pitch_rate"].as_f64().unwrap().to_string(),
        r[0][col("max_pitch_rate")]
    );
}

/// Bad sampling specs are refused with the path and what would be valid.
#[test]
fn bad_sampling_specs_are_refused_with_their_path() {
    let tmp = tempfile::tempdir().unwrap();
    for (text, needle) in [
        (
            r#"{"name": "x", "uncertain": {"m": {"normal": {"mean": 1600, "sd": 10}}}}"#,
            "$.uncertain.m: uncertain parameters need \"samples\"",
        ),
        (
            r#"{"name": "x", "uncertain": {"m": {"normal": {"mean": 1600}}}, "samples": {"method": "monte-carlo", "count": 10}}"#,
            "$.uncertain.m.normal: missing field `sd`",
        ),
        (
            r#"{"name": "x", "uncertain": {"m": {"normal": {"mean": 1600, "sd": -1}}}, "samples": {"method": "monte-carlo", "count": 10}}"#,
            "sd > 0",
        ),
        (
            r#"{"name": "x", "uncertain": {"mm": {"uniform": {"low": 1, "high": 2}}}, "samples": {"method": "monte-carlo", "count": 10}}"#,
            "did you mean `m`",
        ),
        (
            r#"{"name": "x", "uncertain": {"m": "per-sample"}, "samples": {"method": "monte-carlo", "count": 10}}"#,
            "not an integer parameter",
        ),
        (
            r#"{"name": "x", "uncertain": {"m": {"beta": {"a": 1}}}, "samples": {"method": "monte-carlo", "count": 10}}"#,
            "$.uncertain.m: unknown variant `beta`, expected one of `normal`",
        ),
        (
            r#"{"name": "x", "uncertain": {"m": {"uniform": {"low": 1, "high": 2}}}, "samples": {"method": "quasi", "count": 10}}"#,
            "$.samples.method: unknown variant `quasi`, expected one of `monte-carlo`",
        ),
        (
            r#"{"name": "x", "base": {"m": 1500}, "uncertain": {"m": {"uniform": {"low": 1, "high": 2}}}, "samples": {"method": "monte-carlo", "count": 10}}"#,
            "also in `base` or `axes`",
        ),
        (
            r#"{"name": "x", "uncertain": {"m": {"uniform": {"low": 1500, "high": 1700}}}, "samples": {"method": "sobol", "count": 1000}}"#,
            "$.samples.count: 1000: a Sobol study's base sample count must be a power of two from 2 to 65536 (the scrambled sequence's balance needs it); nearest: 512 or 1024",
        ),
        (
            r#"{"name": "x", "uncertain": {"m": {"uniform": {"low": 1500, "high": 1700}}}, "samples": {"method": "sobol", "count": 100000}}"#,
            "nearest: 65536",
        ),
        (
            r#"{"name": "x", "uncertain": {"m": {"uniform": {"low": 1500, "high": 1700}}}, "samples": {"method": "monte-carlo", "count": 8, "second_order": true}}"#,
            "$.samples.second_order: second-order indices belong to a Sobol study",
        ),
    ] {
        let spec = write_spec(tmp.path(), "bad.json", text);
        let out = tipoff()
            .args(["plan", spec.to_str().unwrap()])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            !out.status.success() && err.contains(needle),
            "{text}: {err}"
        );
    }
}

/// A Sobol study on the tip-off model: N (D + 2) rows, sensitivity.json with every parameter's
/// indices, a parameter without effect (a rail phase on a straight rail) at exactly zero total
/// index and a first-order index within its interval of zero, the thrust's spread dominant;
/// the histogram and the index chart drawn; and the same bytes on one thread and on two.
#[test]
fn a_sobol_study_finds_what_drives_the_rate_and_what_does_not() {
    let tmp = tempfile::tempdir().unwrap();
    let spec = write_spec(
        tmp.path(),
        "sobol.json",
        r#"{"name": "sobol", "base": {"N": 4, "dt": 4e-4},
            "uncertain": {"thrust_scale": {"uniform": {"low": 0.9, "high": 1.1}},
                          "rail_phase": {"uniform": {"low": 0, "high": 3}},
                          "d1": {"normal": {"mean": 2.5, "sd": 0.01}}},
            "samples": {"method": "sobol", "count": 64, "seed": 9, "second_order": true}}"#,
    );
    let (one, two) = (tmp.path().join("one"), tmp.path().join("two"));
    for (out, threads) in [(&one, "1"), (&two, "2")] {
        let o = sweep(&spec, out, &["--threads", threads]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    assert_eq!(rows(&one).len(), 64 * (2 * 3 + 2));
    for f in ["results.csv", "summary.csv", "sensitivity.json"] {
        assert_eq!(
            std::fs::read(one.join(f)).unwrap(),
            std::fs::read(two.join(f)).unwrap(),
            "{f}"
        );
    }
    for f in ["max_pitch_rate-histogram.png", "max_pitch_rate-sobol.svg"] {
        assert!(one.join(f).exists(), "{f}");
    }
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(one.join("sensitivity.json")).unwrap())
            .unwrap();
    let d = &s["designs"][0];
    assert_eq!(
        (d["used"].as_u64(), d["dropped"].as_u64()),
        (Some(64), Some(0))
    );
    let ix = &d["metrics"]["max_pitch_rate"]["parameters"];
    let get = |k: usize, f: &str| ix[k][f].as_f64().unwrap();
    assert_eq!(ix[1]["name"], "rail_phase");
    assert_eq!(get(1, "ST"), 0.0, "{ix}");
    assert!(get(1, "S1").abs() <= get(1, "S1_conf"), "{ix}");
    assert!(get(0, "ST") > 0.5 && get(0, "S1") > 0.5, "{ix}");
    assert_eq!(
        d["metrics"]["max_pitch_rate"]["S2"]
            .as_array()
            .unwrap()
            .len(),
        3
    );
    // Two shards merge into the unsharded study, indices included.
    let parts = tmp.path().join("parts");
    for k in ["0/2", "1/2"] {
        assert!(sweep(&spec, &parts, &["--shard", k]).status.success());
    }
    let m = tipoff()
        .args(["merge", parts.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(m.status.success(), "{}", String::from_utf8_lossy(&m.stderr));
    assert_eq!(
        std::fs::read(one.join("sensitivity.json")).unwrap(),
        std::fs::read(parts.join("sensitivity.json")).unwrap()
    );
}

/// A sampling study over a two-axis grid: its p99 contour marks the robust optimum (least p99)
/// and, from nominal.csv, the deterministic one (least at the base values), with its p99; it
/// hatches the designs whose shoes pull off in more than 1 % of launches (summary.csv's
/// pull_off_fraction) and marks the least p99 among the others when that is elsewhere.
#[test]
fn the_p99_contour_marks_the_deterministic_and_the_robust_optimum() {
    let tmp = tempfile::tempdir().unwrap();
    let spec = write_spec(
        tmp.path(),
        "grid.json",
        r#"{"name": "robust", "base": {"N": 4, "dt": 5e-4},
            "axes": {"L": {"values": [8, 10, 12]}, "d": {"values": [3.0, 3.5]}},
            "uncertain": {"thrust_scale": {"normal": {"mean": 1.0, "sd": 0.05}}},
            "samples": {"method": "latin-hypercube", "count": 8, "seed": 3}}"#,
    );
    let out = tmp.path().join("out");
    assert!(sweep(&spec, &out, &[]).status.success());
    let mut n = csv::Reader::from_path(out.join("nominal.csv")).unwrap();
    let nh = n.headers().unwrap().clone();
    let k = nh.iter().position(|h| h == "max_pitch_rate").unwrap();
    let rates: Vec<f64> = n
        .records()
        .map(|r| r.unwrap()[k].parse().unwrap())
        .collect();
    assert_eq!(rates.len(), 6);
    let best = (0..6)
        .min_by(|&a, &b| rates[a].total_cmp(&rates[b]))
        .unwrap();
    let (l, d) = ([8.0, 10.0, 12.0][best / 2], [3.0, 3.5][best % 2]);
    let table = tipoff::study::store::ResultsTable::read(&out).unwrap();
    let data = tipoff::study::analysis::chart_data(&table, "max_pitch_rate").unwrap();
    let figs = tipoff::chart::figures::sweep_figures(&data).unwrap();
    let contour = |stem: &str| match figs.iter().find(|(s, _)| s == stem) {
        Some((_, tipoff::chart::figures::SweepFigure::Contour(c))) => c.clone(),
        _ => panic!("no contour {stem}"),
    };
    let p99 = contour("max_pitch_rate-p99-contour");
    // Each design's p99 and pull-off fraction, from summary.csv.
    let mut r = csv::Reader::from_path(out.join("summary.csv")).unwrap();
    let h = r.headers().unwrap().clone();
    let col = |n: &str| h.iter().position(|x| x == n).unwrap();
    let designs: Vec<(f64, f64)> = r
        .records()
        .map(|r| r.unwrap())
        .filter(|r| &r[col("metric")] == "max_pitch_rate")
        .map(|r| {
            (
                r[col("p99")].parse().unwrap(),
                r[col("pull_off_fraction")].parse().unwrap(),
            )
        })
        .collect();
    let hatched: Vec<bool> = designs.iter().map(|d| d.1 > 0.01).collect();
    assert_eq!(p99.panels[0].hatched, hatched);
    let least = |keep: &dyn Fn(usize) -> bool| {
        (0..6)
            .filter(|&k| keep(k))
            .min_by(|&a, &b| designs[a].0.total_cmp(&designs[b].0))
    };
    let (all, on_rail) = (least(&|_| true), least(&|k| !hatched[k]));
    let marks = &p99.panels[0].marks;
    if all == on_rail {
        assert_eq!(
            p99.minimum_name,
            "robust optimum (least p99, shoes on the rail in 99 % of launches)"
        );
        assert_eq!(marks.len(), 1);
    } else {
        assert_eq!(p99.minimum_name, "robust optimum (least p99)");
        assert_eq!(marks.len(), 1 + usize::from(on_rail.is_some()));
    }
    assert_eq!(marks[0].0, (l, d));
    assert!(
        marks[0].1.starts_with("deterministic optimum at L="),
        "{}",
        marks[0].1
    );
    assert!(marks[0].1.contains(" p99 "), "{}", marks[0].1);
    assert!(
        contour("max_pitch_rate-p50-contour").panels[0]
            .marks
            .is_empty()
    );
}

/// A list study runs exactly the points of its file (relative to the spec), each row reproduced
/// by `simulate --set`, an out-of-range row invalid with its reason; samples run at every
/// listed point; two shards merge into the unsharded bytes; bad files are refused with the line.
#[test]
fn a_list_study_runs_exactly_its_points() {
    let tmp = tempfile::tempdir().unwrap();
    std::fs::create_dir(tmp.path().join("p")).unwrap();
    std::fs::write(
        tmp.path().join("p/points.csv"),
        "L,d,theta_E\n8,3.7,30 deg\n# a designer's note\n12,3.5,0.5\n8,9,0.5\n",
    )
    .unwrap();
    let spec = write_spec(
        tmp.path(),
        "list.json",
        r#"{"name": "list", "base": {"N": 4, "dt": 4e-4}, "points": "p/points.csv"}"#,
    );
    let out = tmp.path().join("out");
    let o = sweep(&spec, &out, &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let r = rows(&out);
    assert_eq!(r.len(), 3);
    assert_eq!(
        (&r[0][1], &r[0][3]),
        ("8", &*30f64.to_radians().to_string())
    );
    assert_eq!(
        (&r[2][4], r[2][5].contains("zeta_R + d")),
        ("invalid", true)
    );
    let sim = tipoff()
        .args(["simulate", "--json", "--set", "N=4", "--set", "dt=4e-4"])
        .args(["--set", "L=12", "--set", "d=3.5", "--set", "theta_E=0.5"])
        .output()
        .unwrap();
    let v: serde_json::Value = serde_json::from_slice(&sim.stdout).unwrap();
    assert_eq!(v["max_pitch_rate"].as_f64().unwrap().to_string(), &r[1][6]);
    // Samples at every listed point, sharded and merged like any study.
    let spec = write_spec(
        tmp.path(),
        "list-samples.json",
        r#"{"name": "ls", "base": {"N": 4, "dt": 4e-4}, "points": "p/points.csv",
            "uncertain": {"thrust_scale": {"normal": {"mean": 1, "sd": 0.02}}},
            "samples": {"method": "monte-carlo", "count": 6, "seed": 1}}"#,
    );
    let (whole, parts) = (tmp.path().join("whole"), tmp.path().join("parts"));
    assert!(sweep(&spec, &whole, &[]).status.success());
    for k in ["0/2", "1/2"] {
        let o = sweep(&spec, &parts, &["--shard", k]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let m = tipoff()
        .args(["merge", parts.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(m.status.success(), "{}", String::from_utf8_lossy(&m.stderr));
    for f in ["results.csv", "summary.csv"] {
        assert_eq!(
            std::fs::read(whole.join(f)).unwrap(),
            std::fs::read(parts.join(f)).unwrap(),
            "{f}"
        );
    }
    assert_eq!(rows(&whole).len(), 18);
    let summary = std::fs::read_to_string(whole.join("summary.csv")).unwrap();
    assert!(
        summary.starts_with("design,L,d,theta_E,metric,"),
        "{summary}"
    );
    // Bad files and specs, located.
    for (csv, text, needle) in [
        (
            "L,dd\n8,3\n",
            r#""points": "bad.csv""#,
            "bad.csv:1: column 2: `dd` is not a parameter, did you mean `d`?",
        ),
        (
            "L,d\n8,3\n9,x\n",
            r#""points": "bad.csv""#,
            "bad.csv:3: d: `x` is not a number",
        ),
        (
            "L,d\n8,3\n",
            r#""points": "bad.csv", "axes": {"xi": {"values": [0.01]}}"#,
            "$.axes.xi: a list study runs the points of its file",
        ),
        (
            "L,d\n8,3\n",
            r#""points": "bad.csv", "base": {"L": 9}"#,
            "column `L` is also set by `base`",
        ),
        (
            "L,d\n8,3\n",
            r#""points": "none.csv""#,
            "none.csv: cannot read",
        ),
    ] {
        std::fs::write(tmp.path().join("bad.csv"), csv).unwrap();
        let spec = write_spec(
            tmp.path(),
            "bad.json",
            &format!(r#"{{"name": "bad", {text}}}"#),
        );
        let o = tipoff()
            .args(["plan", spec.to_str().unwrap()])
            .output()
            .unwrap();
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success() && e.contains(needle), "{text}: {e}");
        assert!(e.contains("$."), "{e}");
    }
}

/// What `sweep` and `plan` print reads as a person writes it: "1 point", no empty "()", the
/// guideway by its name, and a sampling study's best design by its objective (the least p99),
/// not its luckiest sample; a malformed spec's location said once.
#[test]
fn what_a_sweep_prints_reads_as_written() {
    let tmp = tempfile::tempdir().unwrap();
    let one = write_spec(
        tmp.path(),
        "one.json",
        r#"{"name": "one", "base": {"N": 2, "dt": 1e-3}}"#,
    );
    let o = tipoff()
        .args(["sweep", one.to_str().unwrap(), "--out"])
        .arg(tmp.path().join("one"))
        .output()
        .unwrap();
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains(": 1 point (1 ok"), "{e}");
    assert!(
        e.contains("best: max_pitch_rate = ") && e.contains(" at point 0\n"),
        "{e}"
    );
    assert!(!e.contains("()"), "{e}");
    let plan = tipoff()
        .args(["plan", one.to_str().unwrap()])
        .output()
        .unwrap();
    let p = String::from_utf8_lossy(&plan.stdout);
    assert!(
        p.contains("guideway elastic") && p.contains("\n1 point\n"),
        "{p}"
    );
    let sampled = write_spec(
        tmp.path(),
        "s.json",
        r#"{"name": "s", "base": {"N": 2, "dt": 1e-3}, "axes": {"d": {"values": [3, 3.5]}},
            "uncertain": {"m": {"normal": {"mean": 1600, "sd": 50}}},
            "samples": {"method": "monte-carlo", "count": 20, "seed": 4}}"#,
    );
    let out = tmp.path().join("s");
    let o = tipoff()
        .args(["sweep", sampled.to_str().unwrap(), "--out"])
        .arg(&out)
        .output()
        .unwrap();
    let e = String::from_utf8_lossy(&o.stderr);
    let line = e
        .lines()
        .find(|l| l.starts_with("best design by max_pitch_rate:p99: "))
        .unwrap_or_else(|| panic!("{e}"));
    // The least p99 of the summary, at its design.
    let mut r = csv::Reader::from_path(out.join("summary.csv")).unwrap();
    let h = r.headers().unwrap().clone();
    let col = |n: &str| h.iter().position(|x| x == n).unwrap();
    let (d, p99) = r
        .records()
        .map(|r| r.unwrap())
        .filter(|r| &r[col("metric")] == "max_pitch_rate")
        .map(|r| {
            (
                r[col("design")].to_string(),
                r[col("p99")].parse::<f64>().unwrap(),
            )
        })
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap();
    assert!(
        line.contains(&format!("{p99:.6} rad/s at design {d} (d = ")),
        "{line}"
    );
    let bad = write_spec(
        tmp.path(),
        "bad.json",
        "{\"name\": \"x\",\n \"axes\": {\"L\": {\"count\": 3,}}}",
    );
    let o = tipoff()
        .args(["plan", bad.to_str().unwrap()])
        .output()
        .unwrap();
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains(": $: malformed JSON at line 2, column"), "{e}");
    assert_eq!(e.matches("line 2").count(), 1, "{e}");
    assert!(!e.contains('?'), "{e}");
}
