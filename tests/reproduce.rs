//! The main job end to end: `tipoff reproduce` into a fresh directory writes exactly the files
//! `results/` ships, byte for byte, and no others (runs.log, which holds timings, aside and
//! untracked), so a clean checkout stays clean after the main job.

mod common;

use common::cli::{check_chart, files, tipoff};
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// Every file below `dir`, relative to it, but the run logs (`.gitignore`: timings are the
/// machine's, not the results').
fn shipped(dir: &Path) -> BTreeSet<PathBuf> {
    files(dir)
        .into_iter()
        .filter(|p| p.file_name().is_some_and(|n| n != "runs.log"))
        .collect()
}

#[test]
fn reproduce_regenerates_exactly_the_shipped_results() {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR"));
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("results");
    tipoff()
        .args([
            "reproduce",
            "--sweeps",
            repo.join("sweeps").to_str().unwrap(),
            "--results",
            out.to_str().unwrap(),
        ])
        .assert()
        .success();
    let (fresh, shipped) = (shipped(&out), shipped(&repo.join("results")));
    let missing: Vec<_> = shipped.difference(&fresh).collect();
    let extra: Vec<_> = fresh.difference(&shipped).collect();
    assert!(
        missing.is_empty() && extra.is_empty(),
        "results/ ships {missing:?} that reproduce does not write, and reproduce writes {extra:?} \
         that results/ does not ship"
    );
    let differ: Vec<&PathBuf> = fresh
        .iter()
        .filter(|f| {
            std::fs::read(out.join(f)).unwrap()
                != std::fs::read(repo.join("results").join(f)).unwrap()
        })
        .collect();
    assert!(
        differ.is_empty(),
        "these files of results/ differ from a fresh `tipoff reproduce`: {differ:?}"
    );
    for chart in [
        "fig14-L-d/max_pitch_rate-contour",
        "fig13-d/max_pitch_rate-vs-d",
        "fig14-L-d-consistent/max_pitch_rate-contour",
        "design-L-d/max_pitch_rate-contour",
        "fig14-conventions/max_pitch_rate-difference",
        "design-body-thrust/max_pitch_rate-difference",
        "table1-history/time-history",
        "motors-L-d/max_pitch_rate-panels",
        "motors-depletion/max_pitch_rate-difference",
        "imperfection-rail-wavelength/max_pitch_rate-lines",
        "robust-L-d/max_pitch_rate-p99-contour",
        "dispersion-table1/max_pitch_rate-histogram",
        "sobol-table1/max_pitch_rate-sobol",
        "dispersion-3d/max_angular_rate-histogram",
        "dispersion-3d/max_yaw_rate-histogram",
        "roll-design/max_angular_rate-lines",
        "design-L-d-side/max_angular_rate-contour",
        "design-side-rail/max_angular_rate-difference",
        "crosswind-table1/max_yaw_rate-contour",
    ] {
        check_chart(&out.join(chart));
    }
}
