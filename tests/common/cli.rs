//! Driving the `tipoff` binary from end-to-end tests: one way to run it, to write a spec, to run
//! a sweep into a directory and to read its rows back.

use assert_cmd::Command;
use assert_cmd::cargo::cargo_bin;
use std::path::{Path, PathBuf};

/// The binary under test.
pub fn tipoff() -> Command {
    Command::new(bin())
}

/// The binary's path (for a process a test spawns and kills itself).
pub fn bin() -> PathBuf {
    cargo_bin!("tipoff").to_path_buf()
}

/// Runs `tipoff ARGS` and returns its output, whatever it is.
pub fn run(args: &[&str]) -> std::process::Output {
    tipoff().args(args).output().unwrap()
}

/// What a run printed on stderr.
pub fn stderr(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Writes a spec file `name` into `dir`.
pub fn write_spec(dir: &Path, name: &str, text: &str) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

/// `tipoff sweep SPEC --out OUT --quiet EXTRA`, whatever it returns.
pub fn sweep(spec: &Path, out: &Path, extra: &[&str]) -> std::process::Output {
    tipoff()
        .args([
            "sweep",
            spec.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--quiet",
        ])
        .args(extra)
        .output()
        .unwrap()
}

/// `tipoff sweep SPEC --out OUT --quiet`, which must succeed.
pub fn sweep_ok(spec: &Path, out: &Path) {
    let o = sweep(spec, out, &[]);
    assert!(o.status.success(), "{}", stderr(&o));
}

/// A small, fast sweep over `axes` (N = 4, dt = 5e-4) written as `dir/name.json` and run into
/// `dir/name`; returns the results directory.
pub fn quick_sweep(dir: &Path, name: &str, axes: &str) -> PathBuf {
    let spec = write_spec(
        dir,
        &format!("{name}.json"),
        &format!(r#"{{"name": "{name}", "base": {{"N": 4, "dt": 5e-4}}, "axes": {axes}}}"#),
    );
    let out = dir.join(name);
    sweep_ok(&spec, &out);
    out
}

/// The rows of OUT/results.csv.
pub fn rows(out: &Path) -> Vec<csv::StringRecord> {
    let mut r = csv::Reader::from_path(out.join("results.csv")).unwrap();
    r.records().map(|r| r.unwrap()).collect()
}

/// A PNG of a useful size with more than a handful of colours, and an SVG with drawing in it.
pub fn check_chart(stem: &Path) {
    let png = stem.with_extension("png");
    let img = image::open(&png)
        .unwrap_or_else(|e| panic!("{}: {e}", png.display()))
        .to_rgb8();
    assert!(
        img.width() >= 800 && img.height() >= 600,
        "{}: {}x{}",
        png.display(),
        img.width(),
        img.height()
    );
    let mut colours: Vec<[u8; 3]> = img.pixels().map(|p| p.0).collect();
    colours.sort();
    colours.dedup();
    assert!(
        colours.len() > 20,
        "{} looks blank ({} colours)",
        png.display(),
        colours.len()
    );
    let svg = std::fs::read_to_string(stem.with_extension("svg")).unwrap();
    assert!(
        svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"),
        "{}",
        stem.display()
    );
    assert!(
        svg.matches("<polygon").count()
            + svg.matches("<polyline").count()
            + svg.matches("<path").count()
            > 10
    );
    assert!(svg.contains("<text"), "axis labels are text");
}

/// Every file below `dir`, relative to it, sorted.
pub fn files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut todo = vec![dir.to_path_buf()];
    while let Some(d) = todo.pop() {
        for e in std::fs::read_dir(&d).unwrap().flatten() {
            let p = e.path();
            if p.is_dir() {
                todo.push(p);
            } else {
                out.push(p.strip_prefix(dir).unwrap().to_path_buf());
            }
        }
    }
    out.sort();
    out
}
