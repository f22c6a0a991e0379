//! A sweep on a real Slurm cluster: a 4-task job array through the generated script, the merge
//! job after it, and a task killed with scancel and resubmitted. It needs a cluster, so it is
//! ignored by a plain `cargo test` (which says so); `.ci/run` starts a single-node cluster
//! (`.ci/slurm-up`) and then runs it explicitly with `--ignored`.

use assert_cmd::cargo::cargo_bin;
use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

fn tipoff(args: &[&str]) -> std::process::Output {
    Command::new(cargo_bin!("tipoff"))
        .args(args)
        .output()
        .unwrap()
}

fn sh(cmd: &str, args: &[&str]) -> String {
    let out = Command::new(cmd)
        .args(args)
        .output()
        .unwrap_or_else(|e| panic!("{cmd}: {e}"));
    assert!(
        out.status.success(),
        "{cmd} {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).trim().to_string()
}

fn wait_until(what: &str, limit: Duration, mut done: impl FnMut() -> bool) {
    let start = Instant::now();
    while !done() {
        assert!(start.elapsed() < limit, "timed out waiting for {what}");
        std::thread::sleep(Duration::from_millis(20));
    }
}

fn rows(path: &Path) -> usize {
    std::fs::read(path)
        .map(|t| t.iter().filter(|&&b| b == b'\n').count().saturating_sub(1))
        .unwrap_or(0)
}

fn queued(job: &str) -> bool {
    !sh("squeue", &["-h", "-j", job, "-o", "%i"]).is_empty()
}

#[test]
#[ignore = "needs a Slurm cluster: see .ci/run (bash .ci/slurm-up, then cargo test --release --test slurm -- --ignored)"]
fn array_sweep_merges_to_the_local_bytes_and_a_cancelled_task_resumes() {
    let up = Command::new("sinfo").args(["-h", "-o", "%T"]).output();
    assert!(
        up.as_ref()
            .is_ok_and(|o| o.status.success() && !o.stdout.is_empty()),
        "no Slurm cluster answers sinfo; .ci/run starts one with .ci/slurm-up"
    );
    let tmp = tempfile::tempdir().unwrap();
    let spec = tmp.path().join("cluster.json");
    std::fs::write(
        &spec,
        r#"{"name": "cluster", "axes": {"L": {"from": 6, "to": 12, "count": 80}, "d": {"from": 2.6, "to": 4.6, "count": 100}}}"#,
    )
    .unwrap();
    let spec_s = spec.to_str().unwrap();
    let local = tmp.path().join("local");
    assert!(
        tipoff(&["sweep", spec_s, "--out", local.to_str().unwrap(), "--quiet"])
            .status
            .success()
    );
    let want = std::fs::read(local.join("results.csv")).unwrap();

    // 1. Straight through: four tasks, then the merge job that depends on them.
    let d1 = tmp.path().join("array");
    let out = tipoff(&[
        "slurm",
        spec_s,
        "--array",
        "4",
        "--out",
        d1.to_str().unwrap(),
        "--submit",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout).to_string();
    let id = |label: &str| {
        text.lines()
            .find_map(|l| l.strip_prefix(label))
            .unwrap()
            .trim()
            .to_string()
    };
    let merge_job = id("merge job ");
    wait_until("the merge job", Duration::from_secs(300), || {
        !queued(&merge_job)
    });
    let meta = std::fs::read_to_string(d1.join("sweep.json")).unwrap();
    assert!(meta.contains("\"complete\""), "{meta}");
    assert_eq!(
        std::fs::read(d1.join("results.csv")).unwrap(),
        want,
        "merged results equal a local run byte for byte"
    );
    assert!(
        d1.join("max_pitch_rate-contour.png").exists(),
        "the merge job draws the charts"
    );

    // 2. Cancel task 1 mid-run, resubmit just that task, merge.
    let d2 = tmp.path().join("cancel");
    let out = tipoff(&[
        "slurm",
        spec_s,
        "--array",
        "4",
        "--out",
        d2.to_str().unwrap(),
        "--submit",
    ]);
    let text = String::from_utf8_lossy(&out.stdout).to_string();
    let id = |label: &str| {
        text.lines()
            .find_map(|l| l.strip_prefix(label))
            .unwrap()
            .trim()
            .to_string()
    };
    let (array_job, merge_job) = (id("array job "), id("merge job "));
    let shard1 = d2.join("shard-1-of-4/results.csv");
    wait_until("task 1 to write rows", Duration::from_secs(300), || {
        rows(&shard1) >= 100
    });
    sh("scancel", &[&format!("{array_job}_1")]);
    wait_until("the array to end", Duration::from_secs(300), || {
        sh("squeue", &["-h", "-j", &array_job, "-o", "%i"])
            .lines()
            .all(|l| l.trim() == merge_job)
    });
    // The merge job can no longer run (afterok failed): cancel it.
    if queued(&merge_job) {
        sh("scancel", &[&merge_job]);
    }
    let kept = rows(&shard1);
    assert!(
        (100..2000).contains(&kept),
        "task 1 was cut short at {kept} of 2000 rows"
    );
    let refused = tipoff(&["merge", d2.to_str().unwrap()]);
    assert!(!refused.status.success());
    assert!(String::from_utf8_lossy(&refused.stderr).contains("shard 1/4 is incomplete"));
    let script = tmp.path().join("cancel.array.sbatch");
    let again = sh(
        "sbatch",
        &["--parsable", "--array=1", script.to_str().unwrap()],
    );
    let again = again.split(';').next().unwrap().to_string();
    wait_until("the resubmitted task", Duration::from_secs(300), || {
        !queued(&again)
    });
    let log = std::fs::read_to_string(d2.join("shard-1-of-4/runs.log")).unwrap();
    let last: serde_json::Value = serde_json::from_str(log.lines().last().unwrap()).unwrap();
    let (k, c) = (
        last["kept"].as_u64().unwrap(),
        last["computed"].as_u64().unwrap(),
    );
    assert!(
        k as usize >= kept.min(2000) - 64 && k + c == 2000,
        "the resubmitted task kept {k} rows and computed {c}"
    );
    assert!(tipoff(&["merge", d2.to_str().unwrap()]).status.success());
    assert_eq!(std::fs::read(d2.join("results.csv")).unwrap(), want);
}
