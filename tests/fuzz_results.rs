//! Damaged results never crash tipoff: real results directories — a grid sweep on a measured
//! rail profile, a sampling
//! study over a grid (summary.csv, nominal.csv), a Sobol study around one design
//! (sensitivity.json) and a sweep in shards — have their sweep.json and CSV files mutated
//! (a JSON value replaced, a CSV field replaced, a line dropped, repeated or cut) and are then
//! read by `plot`, `optimum`, `compare`, `merge` and `sweep --resume`, in this process. Every
//! command may refuse — with a message — but none may panic.

mod common;

use common::cli::{files, sweep_ok, write_spec};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
use serde_json::Value;
use std::path::{Path, PathBuf};

/// The studies mutated: (name, spec, shards).
const STUDIES: [(&str, &str, u64); 4] = [
    (
        "grid",
        r#"{"name": "grid", "base": {"N": 2, "dt": 1e-3}, "guideway": "both", "rail_profile": "rail.csv",
            "axes": {"L": {"values": [7, 8, 9]}, "d": {"values": [3, 3.5]}}}"#,
        1,
    ),
    (
        "sampled",
        r#"{"name": "sampled", "base": {"N": 2, "dt": 1e-3},
            "axes": {"L": {"values": [7, 8]}, "d": {"values": [3, 3.5]}},
            "uncertain": {"m": {"normal": {"mean": 1600, "sd": 20}}, "thrust_angle": {"normal": {"mean": 0, "sd": "0.1 deg"}}},
            "samples": {"method": "latin-hypercube", "count": 6, "seed": 1}}"#,
        1,
    ),
    (
        "sobol",
        r#"{"name": "sobol", "base": {"N": 2, "dt": 1e-3},
            "uncertain": {"m": {"uniform": {"low": 1500, "high": 1700}}, "J": {"uniform": {"low": 4500, "high": 4900}}},
            "samples": {"method": "sobol", "count": 4, "seed": 2}}"#,
        1,
    ),
    (
        "sharded",
        r#"{"name": "sharded", "base": {"N": 2, "dt": 1e-3},
            "axes": {"L": {"values": [7, 8, 9]}, "d": {"values": [3, 3.5, 4]}}}"#,
        2,
    ),
];

/// Runs `args` through the CLI in this process; a panic is the one outcome refused.
fn survives(args: &[String], tally: &Tally) -> Result<(), TestCaseError> {
    let argv = std::iter::once("tipoff".to_string()).chain(args.iter().cloned());
    let argv: Vec<String> = argv.collect();
    match std::panic::catch_unwind(|| tipoff::cli::run_from(argv.clone())) {
        Ok(r) => {
            let k = usize::from(!matches!(r, Ok(0)));
            tally[k].fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            Ok(())
        }
        Err(p) => {
            let what = p
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| p.downcast_ref::<String>().cloned())
                .unwrap_or_default();
            Err(TestCaseError::fail(format!("{argv:?} panicked: {what}")))
        }
    }
}

/// Commands that ran to exit code 0, and those that refused or failed.
type Tally = [std::sync::atomic::AtomicUsize; 2];

/// How a file is damaged.
#[derive(Debug, Clone)]
enum Damage {
    /// The k-th value of the JSON (in document order, modulo their count) replaced.
    Json(usize, Value),
    /// Field `f` of line `l` (modulo) replaced.
    Field(usize, usize, String),
    /// Line `l` (modulo) dropped.
    Drop(usize),
    /// Line `l` (modulo) written twice.
    Repeat(usize),
    /// The file cut after this fraction of its bytes.
    Cut(f64),
}

fn hostile() -> impl Strategy<Value = String> {
    prop_oneof![
        3 => proptest::sample::select(vec![
            "", "nan", "NaN", "inf", "-inf", "-1", "0", "1e308", "-1e308", "18446744073709551615",
            "99999999", "x", "ok", "invalid", "failed", "max_pitch_rate", "p99", "L", "1.5", "3",
        ])
        .prop_map(String::from),
        1 => "[ -~]{0,6}",
    ]
}

fn json_value() -> impl Strategy<Value = Value> {
    prop_oneof![
        Just(Value::Null),
        any::<bool>().prop_map(Value::from),
        (-5i64..20).prop_map(Value::from),
        proptest::sample::select(vec![-1.0, 0.0, 0.5, 1e308, -1e308, 1e-300, 3.7, 12.0])
            .prop_map(Value::from),
        proptest::sample::select(vec![u64::MAX, 1 << 40]).prop_map(Value::from),
        hostile().prop_map(Value::from),
        Just(Value::Array(vec![])),
        Just(Value::Object(Default::default())),
    ]
}

fn damage() -> impl Strategy<Value = Damage> {
    prop_oneof![
        4 => (any::<usize>(), json_value()).prop_map(|(k, v)| Damage::Json(k, v)),
        4 => (any::<usize>(), any::<usize>(), hostile()).prop_map(|(l, f, v)| Damage::Field(l, f, v)),
        1 => any::<usize>().prop_map(Damage::Drop),
        1 => any::<usize>().prop_map(Damage::Repeat),
        1 => (0.0f64..1.0).prop_map(Damage::Cut),
    ]
}

/// Replaces the k-th value (document order, modulo the count) of `v`.
fn replace_nth(v: &mut Value, k: usize, with: Value) {
    fn count(v: &Value) -> usize {
        1 + match v {
            Value::Array(a) => a.iter().map(count).sum(),
            Value::Object(o) => o.values().map(count).sum(),
            _ => 0,
        }
    }
    fn walk(v: &mut Value, k: &mut usize, with: &Value) -> bool {
        if *k == 0 {
            *v = with.clone();
            return true;
        }
        *k -= 1;
        match v {
            Value::Array(a) => a.iter_mut().any(|x| walk(x, k, with)),
            Value::Object(o) => o.values_mut().any(|x| walk(x, k, with)),
            _ => false,
        }
    }
    let mut k = k % count(v);
    walk(v, &mut k, &with);
}

/// Applies `d` to the text of a file (`json` for sweep.json and sensitivity.json).
fn apply(text: &str, json: bool, d: &Damage) -> String {
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    let pick = |l: usize, n: usize| l % n.max(1);
    match d {
        Damage::Json(k, with) if json => match serde_json::from_str::<Value>(text) {
            Ok(mut v) => {
                replace_nth(&mut v, *k, with.clone());
                return serde_json::to_string_pretty(&v).unwrap();
            }
            Err(_) => return text.to_string(),
        },
        Damage::Json(..) => {}
        Damage::Field(l, f, with) => {
            if !lines.is_empty() {
                let l = pick(*l, lines.len());
                let mut fields: Vec<String> = lines[l].split(',').map(String::from).collect();
                let f = pick(*f, fields.len());
                fields[f] = with.clone();
                lines[l] = fields.join(",");
            }
        }
        Damage::Drop(l) => {
            if !lines.is_empty() {
                lines.remove(pick(*l, lines.len()));
            }
        }
        Damage::Repeat(l) => {
            if !lines.is_empty() {
                let l = pick(*l, lines.len());
                lines.insert(l, lines[l].clone());
            }
        }
        Damage::Cut(x) => {
            let cut = (text.len() as f64 * x) as usize;
            let cut = (0..=cut)
                .rev()
                .find(|&c| text.is_char_boundary(c))
                .unwrap_or(0);
            return text[..cut].to_string();
        }
    }
    lines.join("\n") + "\n"
}

fn copy_tree(from: &Path, to: &Path) {
    for f in files(from) {
        let target = to.join(&f);
        std::fs::create_dir_all(target.parent().unwrap()).unwrap();
        std::fs::copy(from.join(&f), target).unwrap();
    }
}

#[test]
fn damaged_results_directories_never_panic() {
    let tmp = tempfile::tempdir().unwrap();
    let mut rail = String::from("x,r\n");
    for i in 0..=120 {
        rail += &format!("{},{}\n", i as f64 * 0.1, 1e-4 * (i as f64 * 0.4).sin());
    }
    std::fs::write(tmp.path().join("rail.csv"), rail).unwrap();
    // The real directories, and the files of each worth damaging.
    let mut studies = Vec::new();
    for (name, text, shards) in STUDIES {
        let spec = write_spec(tmp.path(), &format!("{name}.json"), text);
        let dir = tmp.path().join(name);
        if shards == 1 {
            sweep_ok(&spec, &dir);
        } else {
            for k in 0..shards {
                let o = common::cli::sweep(&spec, &dir, &["--shard", &format!("{k}/{shards}")]);
                assert!(o.status.success(), "{}", common::cli::stderr(&o));
            }
        }
        let targets: Vec<PathBuf> = files(&dir)
            .into_iter()
            .filter(|f| {
                let e = f.extension().and_then(|e| e.to_str());
                matches!(e, Some("csv") | Some("json")) && !f.to_string_lossy().contains("optimum")
            })
            .collect();
        assert!(!targets.is_empty());
        studies.push((name, spec, dir, targets, shards));
    }
    let case = std::sync::atomic::AtomicUsize::new(0);
    let tally: Tally = Default::default();
    // A fixed seed: the same damage every run, so the suite stays deterministic.
    let mut runner = TestRunner::new_with_rng(
        Config {
            cases: 160,
            failure_persistence: None,
            ..Config::default()
        },
        TestRng::deterministic_rng(RngAlgorithm::ChaCha),
    );
    runner
        .run(
            &(0..STUDIES.len(), any::<usize>(), damage(), damage()),
            |(s, which, first, second)| {
                let (name, spec, dir, targets, shards) = &studies[s];
                let n = case.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                let work = tmp.path().join(format!("case-{n}"));
                let copy = work.join(name);
                copy_tree(dir, &copy);
                // One file damaged twice (or two kinds of damage on it).
                let file = copy.join(&targets[which % targets.len()]);
                let json = file.extension().is_some_and(|e| e == "json");
                let text = std::fs::read_to_string(&file).unwrap();
                let text = apply(&apply(&text, json, &first), json, &second);
                std::fs::write(&file, text).unwrap();
                let d = copy.to_str().unwrap().to_string();
                let charts = work.join("charts").to_str().unwrap().to_string();
                let spec = spec.to_str().unwrap().to_string();
                let mut commands: Vec<Vec<String>> = vec![
                    vec!["plot".into(), d.clone(), "--out".into(), charts],
                    vec!["optimum".into(), d.clone(), "--json".into()],
                    vec![
                        "optimum".into(),
                        d.clone(),
                        "--metric".into(),
                        "max_pitch_rate:p99".into(),
                    ],
                    vec!["compare".into(), d.clone(), dir.to_str().unwrap().into()],
                ];
                if *shards > 1 {
                    commands.push(vec!["merge".into(), d.clone()]);
                }
                commands.push(vec![
                    "sweep".into(),
                    spec,
                    "--out".into(),
                    d,
                    "--resume".into(),
                    "--quiet".into(),
                ]);
                for c in &commands {
                    survives(c, &tally)?;
                }
                let _ = std::fs::remove_dir_all(&work);
                Ok(())
            },
        )
        .unwrap();
    let [ran, refused] = tally.map(|t| t.into_inner());
    eprintln!("{ran} commands ran on damaged results, {refused} refused them; none panicked");
}
