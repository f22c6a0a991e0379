//! Report pages end to end: every kind of results directory gets a page that shows its answer,
//! its charts and its spec, fetching nothing; the index links every study; pages are the same
//! bytes when written again; a page someone else wrote is kept; and in a real browser (headless
//! Chromium, driven by tests/browser/render.mjs) a page loads without errors, is not blank, fits
//! a laptop's width and a printed page's, and the readout under the pointer says a grid cell's
//! design and value.

mod common;

use common::cli::{run, stderr, write_spec};
use std::path::{Path, PathBuf};

const BASE: &str = r#""N": 4, "dt": 5e-4"#;

/// A directory of studies of every kind: a grid sweep (with a constrained optimum asked of it),
/// a dispersion at one design, a Sobol study, a dispersion over a grid, a comparison and a time
/// history.
fn studies(root: &Path) -> PathBuf {
    let results = root.join("results");
    let specs = [
        (
            "grid",
            r#""axes": {"L": {"from": 6, "to": 12, "count": 4}, "d": {"from": 2.6, "to": 4.6, "count": 3}}"#,
        ),
        (
            "grid-paper",
            r#""conventions": "paper", "axes": {"L": {"from": 6, "to": 12, "count": 4}, "d": {"from": 2.6, "to": 4.6, "count": 3}}"#,
        ),
        (
            "dispersion",
            r#""uncertain": {"thrust_scale": {"normal": {"mean": 1.0, "sd": 0.02}}, "thrust_angle": {"normal": {"mean": 0, "sd": "0.1 deg"}}},
               "samples": {"method": "latin-hypercube", "count": 12, "seed": 3}"#,
        ),
        (
            "sobol",
            r#""uncertain": {"thrust_scale": {"normal": {"mean": 1.0, "sd": 0.02}}, "m": {"uniform": {"low": 1570, "high": 1630}}},
               "samples": {"method": "sobol", "count": 8, "seed": 2}"#,
        ),
        (
            "robust",
            r#""axes": {"L": {"from": 8, "to": 12, "count": 3}, "d": {"values": [2.6, 3.6]}},
               "uncertain": {"thrust_scale": {"normal": {"mean": 1.0, "sd": 0.02}}},
               "samples": {"method": "latin-hypercube", "count": 6, "seed": 4}"#,
        ),
    ];
    for (name, rest) in specs {
        let spec = write_spec(
            root,
            &format!("{name}.json"),
            &format!(
                r#"{{"name": "{name}", "description": "The {name} study", "base": {{{BASE}}}, {rest}}}"#
            ),
        );
        let out = results.join(name);
        let o = common::cli::sweep(&spec, &out, &[]);
        assert!(o.status.success(), "{name}: {}", stderr(&o));
    }
    let s = |p: PathBuf| p.to_str().unwrap().to_string();
    let grid = s(results.join("grid"));
    for args in [
        vec!["optimum", &grid, "--where", "min_front_force>=0"],
        vec![
            "compare",
            &s(results.join("grid-paper")),
            &grid,
            "--out",
            &s(results.join("conventions")),
        ],
        vec![
            "simulate",
            "--set",
            "N=4",
            "--plot",
            &s(results.join("history")),
            "--stride",
            "20",
        ],
        vec!["report", &s(results.clone())],
    ] {
        let o = run(&args);
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    }
    results
}

fn page(dir: &Path) -> String {
    std::fs::read_to_string(dir.join("index.html"))
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
}

/// The least value of `metric` over a sweep's ok rows, as results.csv has it.
fn least(dir: &Path, metric: &str) -> f64 {
    let mut r = csv::Reader::from_path(dir.join("results.csv")).unwrap();
    let h = r.headers().unwrap().clone();
    let (s, m) = (
        h.iter().position(|c| c == "status").unwrap(),
        h.iter().position(|c| c == metric).unwrap(),
    );
    r.records()
        .map(|r| r.unwrap())
        .filter(|r| &r[s] == "ok")
        .map(|r| r[m].parse::<f64>().unwrap())
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn every_results_directory_gets_a_page_with_its_answer() {
    let tmp = tempfile::tempdir().unwrap();
    let results = studies(tmp.path());
    // The grid: its least value (as the optimum command prints it), every chart inline, the
    // contour's cells to point at, the constrained optimum asked of it, the spec in force.
    let grid = page(&results.join("grid"));
    let best = least(&results.join("grid"), "max_pitch_rate");
    assert!(
        grid.contains(&format!("{best:.6}")),
        "least {best:.6} not on the page"
    );
    assert!(grid.contains("<svg"), "charts are inline");
    assert_eq!(
        grid.matches("<rect class=\"cell\"").count(),
        12,
        "one readout cell per grid point"
    );
    assert!(grid.contains("<output class=\"readout\">"));
    // The ranked designs' columns say their units.
    assert!(
        grid.contains("<th>L (m)</th>") && grid.contains("max_pitch_rate (rad/s)</th>"),
        "units in the answer's table"
    );
    assert!(
        grid.contains("where min_front_force&gt;=0"),
        "the asked optimum"
    );
    for part in ["The spec in force", "Axes", "Base values", "sweep.json"] {
        assert!(grid.contains(part), "{part}");
    }
    // A dispersion: its statistics; a Sobol study: its indices, sorted by total effect.
    let disp = page(&results.join("dispersion"));
    for part in [
        "Dispersion over 12 runs",
        "p99",
        "Uncertain parameters",
        "normal, mean 1",
    ] {
        assert!(disp.contains(part), "{part}");
    }
    let sobol = page(&results.join("sobol"));
    assert!(sobol.contains("Sensitivity (Sobol indices)"));
    assert!(sobol.contains("Total effect ST"));
    // A dispersion over a grid: the least p99, and each design's p99 and pull-off fraction.
    let robust = page(&results.join("robust"));
    assert!(robust.contains("Least p99 maximum pitch rate"), "{robust}");
    assert!(robust.contains("pull-off"));
    // A comparison and a time history.
    let cmp = page(&results.join("conventions"));
    assert!(cmp.contains("Median |other / base − 1|"));
    assert!(
        cmp.contains("<rect class=\"cell\""),
        "the difference map reads out too"
    );
    let hist = page(&results.join("history"));
    assert!(hist.contains("Parameters in force") && hist.contains("time-history.svg"));
    // The index links every study, with its answer.
    let index = page(&results);
    for name in [
        "grid",
        "grid-paper",
        "dispersion",
        "sobol",
        "robust",
        "conventions",
        "history",
    ] {
        assert!(
            index.contains(&format!("href=\"{name}/index.html\"")),
            "{name} is not linked"
        );
    }
    assert!(index.contains(&tipoff::text::short(best)));
    // Nothing is fetched: no address outside the directory, no script or style from elsewhere.
    for (name, text) in [("grid", &grid), ("index", &index), ("robust", &robust)] {
        let own = text.replace("xmlns=\"http://www.w3.org/2000/svg\"", "");
        for bad in ["http://", "https://", "src=\"/", "href=\"/", "=\"file:"] {
            assert!(!own.contains(bad), "{name} refers to {bad}");
        }
    }
}

#[test]
fn pages_are_the_same_bytes_when_written_again_and_others_pages_are_kept() {
    let tmp = tempfile::tempdir().unwrap();
    let results = tmp.path().join("r");
    let spec = write_spec(
        tmp.path(),
        "g.json",
        &format!(
            r#"{{"name": "g", "base": {{{BASE}}}, "axes": {{"L": {{"values": [6, 8, 10]}}}}}}"#
        ),
    );
    common::cli::sweep_ok(&spec, &results.join("g"));
    let dir = results.join("g");
    let report = |args: &[&str]| {
        let mut a = vec!["report"];
        a.extend_from_slice(args);
        run(&a)
    };
    let o = report(&[results.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let first = (page(&dir), page(&results));
    let o = report(&[results.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        (page(&dir), page(&results)),
        first,
        "rewritten pages differ"
    );
    // An index.html that is not ours is kept, with a message saying how to proceed.
    std::fs::write(results.join("index.html"), "<html>mine</html>").unwrap();
    let o = report(&[results.to_str().unwrap()]);
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(
        e.contains("was not written by tipoff") && e.contains("--force"),
        "{e}"
    );
    assert_eq!(page(&results), "<html>mine</html>");
    // A sweep into the directory leaves it alone too (its own page is still written).
    std::fs::remove_file(dir.join("index.html")).unwrap();
    let o = common::cli::sweep(&spec, &dir, &["--force"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(page(&results), "<html>mine</html>");
    assert!(page(&dir).contains("tipoff report"));
    let o = report(&[results.to_str().unwrap(), "--force"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(page(&results).contains("href=\"g/index.html\""));
    // A directory that holds no results is refused by name.
    let o = report(&[tmp.path().join("nothing").to_str().unwrap()]);
    assert!(!o.status.success());
    assert!(
        stderr(&o).contains("not a results directory"),
        "{}",
        stderr(&o)
    );
}

/// Chromium, Node.js and playwright-core, if all three are here.
fn browser() -> Result<(PathBuf, PathBuf), String> {
    let chromium = std::env::var_os("CHROMIUM")
        .map(PathBuf::from)
        .or_else(|| which("chromium"))
        .or_else(|| which("chromium-browser"))
        .ok_or("no chromium (Debian package `chromium`; or set CHROMIUM)")?;
    let node = which("node").ok_or("no node")?;
    let modules = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/browser/node_modules");
    if !modules.join("playwright-core").is_dir() {
        return Err("no playwright-core (npm ci --prefix tests/browser)".into());
    }
    Ok((chromium, node))
}

fn which(name: &str) -> Option<PathBuf> {
    std::env::var_os("PATH").and_then(|paths| {
        std::env::split_paths(&paths)
            .map(|d| d.join(name))
            .find(|p| p.is_file())
    })
}

#[test]
fn pages_render_in_a_real_browser_and_read_out_under_the_pointer() {
    let (chromium, node) = match browser() {
        Ok(found) => found,
        Err(why) => {
            eprintln!("skipped: the browser test needs {why}");
            return;
        }
    };
    let tmp = tempfile::tempdir().unwrap();
    let results = studies(tmp.path());
    let names = ["grid", "robust", "sobol", "conventions", "history"];
    let mut urls: Vec<String> = names
        .iter()
        .map(|n| format!("file://{}", results.join(n).join("index.html").display()))
        .collect();
    urls.push(format!("file://{}", results.join("index.html").display()));
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/browser/render.mjs");
    let out = std::process::Command::new(node)
        .arg(&script)
        .arg(&chromium)
        .arg("-")
        .args(&urls)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "render.mjs: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let seen: Vec<serde_json::Value> = String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(seen.len(), urls.len());
    let best = least(&results.join("grid"), "max_pitch_rate");
    for s in &seen {
        let url = s["url"].as_str().unwrap();
        assert_eq!(s["errors"], serde_json::json!([]), "{url}");
        let ink = s["ink"]["fraction"].as_f64().unwrap();
        assert!(ink > 0.01, "{url}: the screenshot is blank ({ink})");
        assert!(s["ink"]["colours"].as_u64().unwrap() > 20, "{url}");
        for media in ["laptop", "print"] {
            assert!(
                s[media].as_u64().unwrap() <= 1366,
                "{url}: wider than the {media} page"
            );
        }
    }
    let grid = &seen[0];
    let text = grid["text"].as_str().unwrap();
    assert!(
        text.contains(&format!("{best:.6}")),
        "the optimum's value is on the page"
    );
    // The readout: pointing at a cell shows that cell's design and value, and the value is the
    // one results.csv holds for that design.
    let r = &grid["readout"];
    assert_eq!(r["cells"], 12);
    let shown = r["shown"].as_str().unwrap();
    assert_ne!(
        shown,
        r["before"].as_str().unwrap(),
        "the readout did not change"
    );
    assert_eq!(shown, r["title"].as_str().unwrap());
    let (design, value) = shown.split_once(": Maximum pitch rate ").expect(shown);
    let value: f64 = value.trim_end_matches(" rad/s").parse().unwrap();
    let coords: Vec<f64> = design
        .split(", ")
        .map(|part| {
            part.split(" = ")
                .nth(1)
                .unwrap()
                .trim_end_matches(" m")
                .parse()
                .unwrap()
        })
        .collect();
    let mut rows = csv::Reader::from_path(results.join("grid/results.csv")).unwrap();
    let h = rows.headers().unwrap().clone();
    let col = |n: &str| h.iter().position(|c| c == n).unwrap();
    let (l, d, m) = (col("L"), col("d"), col("max_pitch_rate"));
    let row = rows
        .records()
        .map(|r| r.unwrap())
        .find(|r| {
            (r[l].parse::<f64>().unwrap() - coords[0]).abs() < 1e-9
                && (r[d].parse::<f64>().unwrap() - coords[1]).abs() < 1e-9
        })
        .expect("the design the readout names");
    let truth: f64 = row[m].parse().unwrap();
    assert_eq!(
        tipoff::text::short(truth),
        tipoff::text::short(value),
        "{shown}"
    );
    // The difference map reads out too.
    assert!(seen[3]["readout"]["shown"].as_str().unwrap().contains('%'));
}
