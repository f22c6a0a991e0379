//! Bad input never crashes tipoff: generated spec files and argument lists go through the
//! parsers and validators, and every rejection names the file, the JSON path and the fix. The
//! hand-kept seeds in tests/fuzz-seeds/ are the inputs these tests found worth keeping.

use clap::Parser;
use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};
use serde_json::{Map, Value, json};
use tipoff::model::{Params, param_names};
use tipoff::study::Plan;

const FILE: &str = "fuzz.json";
const MAX_POINTS: u64 = 1_000_000;

/// Keys a spec might have, right or nearly right.
fn key() -> impl Strategy<Value = String> {
    let known: Vec<&'static str> = [
        "name",
        "description",
        "base",
        "axes",
        "conventions",
        "guideway",
        "cg_fraction",
        "values",
        "from",
        "to",
        "count",
        "step",
    ]
    .into_iter()
    .chain(param_names())
    .collect();
    prop_oneof![
        8 => proptest::sample::select(known).prop_map(String::from),
        1 => "[a-zA-Z_]{1,8}",
        1 => "[ -~]{0,6}",
    ]
}

/// Numbers as a hostile user writes them.
fn number() -> impl Strategy<Value = Value> {
    prop_oneof![
        (-20i64..60).prop_map(Value::from),
        (-1e3f64..1e3).prop_map(Value::from),
        proptest::sample::select(vec![
            0.0, -0.0, 1e-300, -1e300, 1e300, 1.7e308, -1.7e308, 0.5, 1e7, 1e10, 1e15
        ])
        .prop_map(Value::from),
        proptest::sample::select(vec![u64::MAX, 1 << 40, 10_000_001, 3_000_000])
            .prop_map(Value::from),
    ]
}

fn leaf() -> impl Strategy<Value = Value> {
    prop_oneof![
        1 => Just(Value::Null),
        1 => any::<bool>().prop_map(Value::from),
        6 => number(),
        2 => proptest::sample::select(vec!["NaN", "inf", "-inf", "1e3", "paper", "consistent", "both", "elastic", "rigid", "..", "a/b", ""])
            .prop_map(Value::from),
        1 => "[ -~]{0,10}".prop_map(Value::from),
    ]
}

/// Arbitrary JSON, biased towards spec-like objects.
fn value() -> impl Strategy<Value = Value> {
    leaf().prop_recursive(6, 64, 6, |inner| {
        prop_oneof![
            2 => proptest::collection::vec(inner.clone(), 0..6).prop_map(Value::Array),
            5 => proptest::collection::vec((key(), inner), 0..6).prop_map(|kv| Value::Object(kv.into_iter().collect::<Map<_, _>>())),
        ]
    })
}

/// A spec that looks valid at a glance: real top-level keys, axes of real parameters.
fn spec_like() -> impl Strategy<Value = Value> {
    let axis = prop_oneof![
        proptest::collection::vec(number(), 0..5).prop_map(|v| json!({"values": v})),
        (number(), number(), number())
            .prop_map(|(a, b, c)| json!({"from": a, "to": b, "count": c})),
        (number(), number(), number()).prop_map(|(a, b, c)| json!({"from": a, "to": b, "step": c})),
        value(),
    ];
    let param = proptest::sample::select(param_names().collect::<Vec<_>>());
    (
        prop_oneof![Just(json!("ok")), leaf()],
        proptest::collection::vec((param.clone(), axis), 0..4),
        proptest::collection::vec((param, prop_oneof![number(), leaf()]), 0..4),
        proptest::option::of(leaf()),
        proptest::option::of(leaf()),
        proptest::option::of(number()),
    )
        .prop_map(|(name, axes, base, conv, guide, cg)| {
            let mut o = Map::new();
            o.insert("name".into(), name);
            o.insert(
                "axes".into(),
                Value::Object(axes.into_iter().map(|(k, v)| (k.to_string(), v)).collect()),
            );
            o.insert(
                "base".into(),
                Value::Object(base.into_iter().map(|(k, v)| (k.to_string(), v)).collect()),
            );
            for (k, v) in [
                ("conventions", conv),
                ("guideway", guide),
                ("cg_fraction", cg),
            ] {
                if let Some(v) = v {
                    o.insert(k.into(), v);
                }
            }
            Value::Object(o)
        })
}

/// Parses and validates one spec text; a rejection must be located and explained.
fn check_spec(text: &str) -> Result<(), TestCaseError> {
    match Plan::from_str(text, FILE, MAX_POINTS) {
        Ok(plan) => {
            prop_assert!(plan.points() >= 1 && plan.points() <= MAX_POINTS);
            for a in plan.axes() {
                prop_assert!(a.values.iter().all(|v| v.is_finite()));
            }
            // Every point either is a valid launch or says why not; none panics.
            for i in [0, plan.points() / 2, plan.points() - 1] {
                let _ = tipoff::model::Launch::new(&plan.params(i), Default::default())
                    .map_err(|e| e.to_string());
            }
        }
        Err(e) => {
            prop_assert_eq!(&e.file, FILE);
            prop_assert!(e.path.starts_with('$'), "path {}", e.path);
            prop_assert!(e.message.len() > 8, "message {:?}", e.message);
            prop_assert!(e.to_string().starts_with("fuzz.json: $"), "{}", e);
        }
    }
    Ok(())
}

#[test]
fn generated_specs_never_panic_and_rejections_are_located() {
    let mut runner = TestRunner::new(Config {
        cases: 70_000,
        failure_persistence: None,
        ..Config::default()
    });
    runner
        .run(&spec_like(), |v| check_spec(&v.to_string()))
        .unwrap();
    let mut runner = TestRunner::new(Config {
        cases: 30_000,
        failure_persistence: None,
        ..Config::default()
    });
    runner
        .run(&value(), |v| check_spec(&v.to_string()))
        .unwrap();
}

#[test]
fn truncated_and_garbled_text_is_malformed_json_with_a_position() {
    let good = r#"{"name": "g", "axes": {"L": {"from": 6, "to": 8, "count": 5}}}"#;
    for cut in 0..good.len() {
        check_spec(&good[..cut]).unwrap();
    }
    let mut runner = TestRunner::new(Config {
        cases: 5_000,
        failure_persistence: None,
        ..Config::default()
    });
    runner
        .run(&"[ -~]{0,40}", |s| {
            check_spec(&s)?;
            if let Err(e) = Plan::from_str(&s, FILE, MAX_POINTS)
                && e.message.starts_with("malformed JSON")
            {
                prop_assert!(e.message.contains("line") && e.message.contains("column"));
            }
            Ok(())
        })
        .unwrap();
}

#[test]
fn seeds_are_rejected_with_the_right_path() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fuzz-seeds");
    let expect: &[(&str, &str, &str)] = &[
        (
            "deep-nesting.json",
            "$.axes.L.values[0]",
            "invalid type: sequence, expected a number, or a string such as \"30 deg\"",
        ),
        (
            "nan-string.json",
            "$.base.EI",
            "invalid type: string \"NaN\"",
        ),
        (
            "inf-range.json",
            "$.axes.L",
            "keep from, to and step within",
        ),
        (
            "huge-count.json",
            "$.axes.L.count",
            "raise the limit with --max-points",
        ),
        (
            "grid-1e10.json",
            "$.axes.d.count",
            "raise the limit with --max-points",
        ),
        (
            "tiny-step.json",
            "$.axes.xi.step",
            "raise the limit with --max-points",
        ),
        (
            "negative-count.json",
            "$.axes.d.count",
            "invalid value: integer `-2`",
        ),
        (
            "million-modes.json",
            "$.base.N",
            "the limit tipoff::model::MAX_MODES",
        ),
        ("path-escape.json", "$.name", "not a valid sweep name"),
        ("slash-name.json", "$.name", "not a valid sweep name"),
        (
            "wrong-types.json",
            "$.name",
            "invalid type: integer `7`, expected a string",
        ),
        (
            "unknown-axis-key.json",
            "$.axes.d.stepp",
            "did you mean `step`?",
        ),
    ];
    let seeds = std::fs::read_dir(&dir).unwrap().count();
    assert_eq!(seeds, expect.len(), "every seed has an expectation");
    for (file, path, needle) in expect {
        let e = Plan::from_file(&dir.join(file), 10_000_000).unwrap_err();
        assert!(e.file.ends_with(file), "{file}: {}", e.file);
        assert_eq!(&e.path, path, "{file}: {e}");
        assert!(e.message.contains(needle), "{file}: {e}");
    }
}

/// Tokens an argument list is made of.
fn args() -> impl Strategy<Value = Vec<String>> {
    let token = prop_oneof![
        3 => proptest::sample::select(vec![
            "simulate", "sweep", "plan", "plot", "optimum", "merge", "slurm", "--set", "--spec", "--json", "--rigid",
            "--conventions", "--speed", "--out", "--plot", "--stride", "--threads", "--resume", "--quiet", "--max-points",
            "--shard", "--metric", "--where", "--top", "--refine", "--array", "--time", "--cpus-per-task", "--submit",
            "--partition", "--target-time", "--help", "-h", "--", "-",
        ]).prop_map(String::from),
        2 => proptest::sample::select(param_names().collect::<Vec<_>>()).prop_flat_map(|n| number().prop_map(move |v| format!("{n}={v}"))),
        1 => number().prop_map(|v| v.to_string()),
        1 => "[ -~]{0,12}",
        1 => proptest::sample::select(vec!["2/4", "4/4", "0/0", "L<=10", "d>>3", "01:00:00", "-1", "1e400", "NaN"]).prop_map(String::from),
    ];
    proptest::collection::vec(token, 0..8)
}

/// clap's own consistency checks on the whole command tree (names, conflicts, defaults), which
/// cover what random argument lists mostly exercised.
#[test]
fn the_command_line_definition_is_consistent() {
    use clap::CommandFactory;
    tipoff::cli::Cli::command().debug_assert();
}

#[test]
fn generated_argument_lists_never_panic() {
    let mut runner = TestRunner::new(Config {
        cases: 4_000,
        failure_persistence: None,
        ..Config::default()
    });
    runner
        .run(&args(), |list| {
            let argv = std::iter::once("tipoff".to_string()).chain(list.iter().cloned());
            // Parsing decides, and errors explain; nothing is run here.
            let _ = tipoff::cli::Cli::try_parse_from(argv).map_err(|e| e.to_string());
            for a in &list {
                if let Ok((name, v)) = tipoff::input::parse_assignment(a) {
                    let mut p = Params::default();
                    if p.set(&name, v).is_ok() {
                        let _ = p.validate().map_err(|e| e.to_string());
                        let _ = tipoff::model::Launch::new(&p, Default::default())
                            .map_err(|e| e.to_string());
                    }
                }
                let _ = tipoff::study::run::parse_shard(a);
                let _ = tipoff::study::run::slurm::parse_duration(a);
                let names: Vec<String> = param_names().map(String::from).collect();
                if let Err(e) = tipoff::optimum::Constraint::parse(a, &names) {
                    prop_assert!(e.to_string().starts_with("--where "));
                }
            }
            Ok(())
        })
        .unwrap();
}
