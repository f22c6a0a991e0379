//! Charts and the optimum, end to end: files drawn for each sweep shape, isolines where an
//! analytic field puts them, and the optimum checked against results.csv itself.

mod common;

use common::cli::{check_chart, quick_sweep as run_sweep, tipoff};
use tipoff::chart::{Cell, Grid};
use tipoff::study::store::schema::Schema;
use tipoff::study::store::{RunState, SweepMeta};

#[test]
fn every_sweep_shape_gets_its_charts() {
    let tmp = tempfile::tempdir().unwrap();
    let one = run_sweep(
        tmp.path(),
        "one",
        r#"{"d": {"from": 2.6, "to": 4.0, "count": 8}}"#,
    );
    check_chart(&one.join("max_pitch_rate-vs-d"));
    let two = run_sweep(
        tmp.path(),
        "two",
        r#"{"L": {"from": 6, "to": 9, "count": 7}, "d": {"values": [2.6, 3.2, 3.8]}}"#,
    );
    check_chart(&two.join("max_pitch_rate-contour"));
    check_chart(&two.join("max_pitch_rate-lines"));
    let four = run_sweep(
        tmp.path(),
        "four",
        r#"{"xi": {"values": [0.02, 0.04]}, "theta_E": {"values": [0.4, 0.6]}, "L": {"from": 6, "to": 8, "count": 4}, "d": {"values": [2.6, 3.0, 3.4]}}"#,
    );
    check_chart(&four.join("max_pitch_rate-panels"));
    // An axis with a single value is a fixed parameter: two varying axes make a contour chart.
    let pinned = run_sweep(
        tmp.path(),
        "pinned",
        r#"{"xi": {"values": [0.02, 0.04]}, "L": {"from": 6, "to": 8, "count": 4}, "d": {"values": [3.0]}}"#,
    );
    check_chart(&pinned.join("max_pitch_rate-contour"));
    assert!(!pinned.join("max_pitch_rate-panels.png").exists());
    assert!(
        std::fs::read_to_string(pinned.join("max_pitch_rate-contour.svg"))
            .unwrap()
            .contains("d=3")
    );
    // `plot` redraws from the results, for any metric column, but never over a chart the sweep
    // drew unless told to (--force), and anywhere with --out.
    let svg = two.join("max_pitch_rate-contour.svg");
    std::fs::write(&svg, "kept").unwrap();
    let refused = tipoff()
        .args(["plot", two.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(!refused.status.success());
    assert!(String::from_utf8_lossy(&refused.stderr).contains("give --force to redraw them"));
    assert_eq!(std::fs::read(&svg).unwrap(), b"kept");
    let elsewhere = tmp.path().join("elsewhere");
    tipoff()
        .args([
            "plot",
            two.to_str().unwrap(),
            "--out",
            elsewhere.to_str().unwrap(),
        ])
        .assert()
        .success();
    check_chart(&elsewhere.join("max_pitch_rate-contour"));
    assert_eq!(std::fs::read(&svg).unwrap(), b"kept");
    tipoff()
        .args(["plot", two.to_str().unwrap(), "--force"])
        .assert()
        .success();
    check_chart(&two.join("max_pitch_rate-contour"));
    tipoff()
        .args(["plot", two.to_str().unwrap(), "--metric", "pitch_at_tipoff"])
        .assert()
        .success();
    check_chart(&two.join("pitch_at_tipoff-contour"));
    let bad = tipoff()
        .args(["plot", two.to_str().unwrap(), "--metric", "speed"])
        .output()
        .unwrap();
    assert!(!bad.status.success());
    assert!(
        String::from_utf8_lossy(&bad.stderr).contains("no metric `speed`; valid: max_pitch_rate")
    );
}

#[test]
fn plot_reads_results_and_runs_no_simulation() {
    // A results directory written by hand: values no simulation produced, including an invalid
    // and a failed point.
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let spec = r#"{"name": "hand", "base": {"N": 4}, "axes": {"L": {"values": [6, 7, 8]}, "d": {"values": [2.6, 3.0, 3.4]}}}"#;
    let plan = tipoff::study::Plan::from_str(spec, "hand.json", 100).unwrap();
    let meta = SweepMeta::new(&plan, "all".into(), RunState::Complete, &Default::default());
    meta.write(dir).unwrap();
    // Every column found by name from the schema: the metric charted gets its made-up value,
    // every other numeric column 1.
    let schema = Schema::of(&plan);
    let names: Vec<&str> = schema.names().collect();
    let mut csv = schema.header_line();
    for i in 0..9u64 {
        let c = plan.coordinates(i);
        let (status, value) = match i {
            4 => ("invalid", None),
            5 => ("failed", None),
            _ => ("ok", Some(c[0] * 0.1 + c[1])),
        };
        let fields: Vec<String> = names
            .iter()
            .map(|&n| match n {
                "index" => i.to_string(),
                "L" => c[0].to_string(),
                "d" => c[1].to_string(),
                "status" => status.to_string(),
                "reason" => String::new(),
                "max_pitch_rate" => value.map(|v| v.to_string()).unwrap_or_default(),
                _ => value.map(|_| "1".to_string()).unwrap_or_default(),
            })
            .collect();
        csv += &(fields.join(",") + "\n");
    }
    std::fs::write(dir.join("results.csv"), csv).unwrap();
    tipoff()
        .args(["plot", dir.to_str().unwrap()])
        .assert()
        .success();
    check_chart(&dir.join("max_pitch_rate-contour"));
}

#[test]
fn isolines_of_an_analytic_field_lie_where_the_field_says() {
    // f = 2x + y is linear, so interpolated isolines are exact; uneven x spacing on purpose.
    let xs = vec![0.0, 0.5, 1.5, 2.0, 3.5, 4.0];
    let ys: Vec<f64> = (0..9).map(|j| j as f64 * 0.5).collect();
    let f = |x: f64, y: f64| 2.0 * x + y;
    let cells = xs
        .iter()
        .flat_map(|&x| ys.iter().map(move |&y| Cell::Value(f(x, y))))
        .collect();
    let grid = Grid {
        x: ("x".into(), xs.clone()),
        y: ("y".into(), ys.clone()),
        titles: ["x".into(), "y".into()],
        cells,
        log: [false; 2],
    };
    let levels = [1.0, 3.0, 5.5, 8.0];
    let lines = grid.isolines(&levels).unwrap();
    assert_eq!(lines.len(), levels.len());
    for (level, pieces) in &lines {
        let pts: Vec<&(f64, f64)> = pieces.iter().flatten().collect();
        assert!(pts.len() >= 2, "level {level} has a line");
        for &&(x, y) in &pts {
            assert!(
                (f(x, y) - level).abs() < 1e-9,
                "level {level}: f({x}, {y}) = {}",
                f(x, y)
            );
            assert!(
                (0.0..=4.0).contains(&x) && (0.0..=4.0).contains(&y),
                "inside the grid"
            );
        }
    }
    // A curved field: isolines of x² + y² are circles, to within the interpolation error.
    let xs: Vec<f64> = (0..41).map(|i| i as f64 * 0.1).collect();
    let cells = xs
        .iter()
        .flat_map(|&x| xs.iter().map(move |&y| Cell::Value(x * x + y * y)))
        .collect();
    let grid = Grid {
        x: ("x".into(), xs.clone()),
        y: ("y".into(), xs.clone()),
        titles: ["x".into(), "y".into()],
        cells,
        log: [false; 2],
    };
    for (level, pieces) in grid.isolines(&[4.0, 9.0]).unwrap() {
        for &(x, y) in pieces.iter().flatten() {
            assert!(
                ((x * x + y * y).sqrt() - level.sqrt()).abs() < 0.01,
                "r({x}, {y}) vs {}",
                level.sqrt()
            );
        }
    }
}

#[test]
fn simulate_plot_draws_time_histories() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("th");
    tipoff()
        .args(["simulate", "--plot", dir.to_str().unwrap(), "--set", "N=4"])
        .assert()
        .success();
    check_chart(&dir.join("time-history"));
    for f in ["history-elastic.csv", "history-rigid.csv", "summary.json"] {
        assert!(dir.join(f).exists(), "{f}");
    }
}

/// Every text of `fig` inside its canvas, or the ones that are not.
fn off_canvas(fig: &impl tipoff::chart::Figure) -> Vec<tipoff::chart::TextBox> {
    let size = fig.size();
    tipoff::chart::text_boxes(fig)
        .into_iter()
        .filter(|b| !b.inside(size))
        .collect()
}

/// Each chart kind, drawn with a long name, a long subtitle (many parameters off Table 1) and
/// its minimum on the right, top or bottom edge, draws no text outside its canvas — measured
/// on the glyphs' ink through a recording backend — and the audit does catch text that is.
#[test]
fn no_chart_draws_text_outside_its_canvas() {
    use tipoff::chart::figures::{comparison_figure, sweep_figures};
    use tipoff::study::store::ResultsTable;
    let tmp = tempfile::tempdir().unwrap();
    let long = "a-long-design-review-name-for-the-launcher-programme-2026-rev-b";
    let base = r#""N": 4, "dt": 5e-4, "m": 1650, "J": 4800, "zeta_R": 0.15, "t_b": 0.12,
        "P_max": 72000, "g": 9.80665, "EI": 1.3e7, "rho_A": 155, "thrust_angle": 0.001"#;
    let specs = [
        // The rate falls with L: minimum at the right edge of a 1-axis chart.
        (
            "lines-right",
            r#"{"L": {"from": 6, "to": 12, "count": 5}}"#,
            "elastic",
        ),
        // Elastic and rigid lines (Figure 13's kind), minimum on the left.
        (
            "fig13-like",
            r#"{"d": {"from": 2.6, "to": 4.6, "count": 5}}"#,
            "both",
        ),
        // L–d: minimum on the right and bottom edges; d–L: on the left and top.
        (
            "l-d",
            r#"{"L": {"from": 6, "to": 12, "count": 4}, "d": {"from": 2.6, "to": 4.6, "count": 4}}"#,
            "elastic",
        ),
        (
            "d-l",
            r#"{"d": {"from": 2.6, "to": 4.6, "count": 4}, "L": {"from": 6, "to": 12, "count": 4}}"#,
            "elastic",
        ),
        (
            "panels",
            r#"{"xi": {"values": [0.01, 0.05]}, "L": {"from": 6, "to": 12, "count": 3}, "d": {"from": 2.6, "to": 4.6, "count": 3}}"#,
            "elastic",
        ),
    ];
    let mut drawn = 0;
    let mut tables = Vec::new();
    for (name, axes, guideway) in specs {
        let spec = tmp.path().join(format!("{name}.json"));
        std::fs::write(
            &spec,
            format!(
                r#"{{"name": "{long}-{name}", "base": {{{base}}}, "axes": {axes}, "guideway": "{guideway}"}}"#
            ),
        )
        .unwrap();
        let out = tmp.path().join(name);
        common::cli::sweep_ok(&spec, &out);
        let table = ResultsTable::read(&out).unwrap();
        let data = tipoff::study::analysis::chart_data(&table, "max_pitch_rate").unwrap();
        for (stem, fig) in sweep_figures(&data).unwrap() {
            let bad = off_canvas(&fig);
            assert!(bad.is_empty(), "{name}/{stem}: {bad:?}");
            drawn += 1;
        }
        tables.push(table);
    }
    // The difference chart of two sweeps over one grid.
    let cmp = tipoff::study::analysis::compare::compare(&tables[2], &tables[2], "max_pitch_rate")
        .unwrap();
    let fig = comparison_figure(&tables[2], &tables[2], &cmp).unwrap();
    assert!(off_canvas(&fig).is_empty(), "{:?}", off_canvas(&fig));
    // Time histories (t_R ends the time axis of the right column).
    let p = tipoff::model::Params::default();
    let run = |guideway| {
        let o = tipoff::model::Options {
            guideway,
            ..Default::default()
        };
        tipoff::simulate_with_history(&p, o).unwrap()
    };
    let ((e, he), (_, hr)) = (
        run(tipoff::model::Guideway::Elastic),
        run(tipoff::model::Guideway::Rigid),
    );
    let fig = tipoff::chart::HistoryFigure {
        title: format!("Time histories of {long}"),
        elastic: he.samples.clone(),
        rigid: hr.samples.clone(),
        t_front_off: e.t_front_off,
        t_rear_off: e.t_rear_off,
        yaw: [Vec::new(), Vec::new()],
    };
    assert!(off_canvas(&fig).is_empty(), "{:?}", off_canvas(&fig));
    // With the yaw plane's panels (any samples beside the pitch ones will do for the layout).
    let fig = tipoff::chart::HistoryFigure {
        yaw: [he.samples, hr.samples],
        ..fig
    };
    assert!(off_canvas(&fig).is_empty(), "{:?}", off_canvas(&fig));
    // A best-d-per-L chart whose least value is its last point, with a long subtitle.
    let line = tipoff::chart::LineFigure {
        title: format!("{long}: best d for each L"),
        subtitle: format!("best d; fixed: {}", tables[0].plan.fixed_description()).repeat(3),
        x: "L".into(),
        x_title: "Guideway length L (m)".into(),
        x_labels: Vec::new(),
        y: "max_pitch_rate".into(),
        series: vec![tipoff::chart::Series {
            label: "best d".into(),
            points: (0..8)
                .map(|i| (6.0 + i as f64, Some(1.0 - 0.1 * i as f64)))
                .collect(),
            notes: (0..8)
                .map(|i| format!("d={}", 2.5 + 0.1 * i as f64))
                .collect(),
        }],
        mark: tipoff::chart::Mark::Least,
        x_log: false,
    };
    assert!(off_canvas(&line).is_empty(), "{:?}", off_canvas(&line));
    // A categorical x (a motor axis) whose least value is its last, long-named category.
    let motors = tipoff::chart::LineFigure {
        x: "motor".into(),
        x_title: "Motor".into(),
        x_labels: vec![
            "BS70".into(),
            "RG75".into(),
            "A-very-long-motor-name-PG65".into(),
        ],
        series: vec![tipoff::chart::Series {
            label: "max_pitch_rate".into(),
            points: vec![(0.0, Some(0.3)), (1.0, Some(0.25)), (2.0, Some(0.2))],
            notes: Vec::new(),
        }],
        ..line.clone()
    };
    assert!(off_canvas(&motors).is_empty(), "{:?}", off_canvas(&motors));
    // A logarithmic x over four decades.
    let log = tipoff::chart::LineFigure {
        x_log: true,
        series: vec![tipoff::chart::Series {
            label: "max_pitch_rate".into(),
            points: (0..30)
                .map(|i| (0.01 * 1.4f64.powi(i), Some(0.3 + 0.01 * (i as f64).sin())))
                .collect(),
            notes: Vec::new(),
        }],
        ..line.clone()
    };
    assert!(off_canvas(&log).is_empty(), "{:?}", off_canvas(&log));
    assert!(off_canvas(&motors).is_empty(), "{:?}", off_canvas(&motors));
    // A sampling study's histogram (a percentile at each end) and its Sobol indices with long
    // parameter names.
    let histogram = tipoff::chart::HistogramFigure {
        title: format!("{long}: maximum pitch rate over the samples"),
        subtitle: format!("500 samples; fixed: {}", tables[0].plan.fixed_description()),
        x_title: "Maximum pitch rate (rad/s)".into(),
        sorted: (0..500).map(|i| 0.38 + 1e-4 * (i as f64).sqrt()).collect(),
        marks: vec![
            ("p1".into(), 0.3801),
            ("p50".into(), 0.382),
            ("p99".into(), 0.3822),
        ],
    };
    assert!(
        off_canvas(&histogram).is_empty(),
        "{:?}",
        off_canvas(&histogram)
    );
    let indices = tipoff::chart::IndexFigure {
        title: format!("{long}: what drives the maximum pitch rate"),
        subtitle: "Sobol indices".into(),
        bars: [
            "thrust_scale",
            "rail_lambda_min",
            "rail_psd_exponent",
            "thrust_direction",
        ]
        .iter()
        .map(|n| (n.to_string(), (0.3, 0.05), (0.35, 0.04)))
        .collect(),
    };
    assert!(
        off_canvas(&indices).is_empty(),
        "{:?}",
        off_canvas(&indices)
    );
    assert!(drawn >= 7, "{drawn} sweep charts");
    // The audit is not blind: a one-word title too wide even at the smallest size, with nowhere
    // to break it, is reported.
    let word = "W".repeat(400);
    let wide = tipoff::chart::LineFigure {
        title: word.clone(),
        ..line
    };
    let bad = off_canvas(&wide);
    assert!(bad.len() == 1 && bad[0].text == word, "{bad:?}");
}

/// A comparison over a categorical axis beside two numeric ones (the motors' design grid,
/// burning against constant mass) draws one difference panel per motor, each cell the other's
/// metric relative to the base's at that motor and design, read here from results.csv; and
/// refuses three numeric axes.
#[test]
fn a_comparison_over_motors_draws_a_panel_per_motor() {
    use tipoff::chart::figures::comparison_figure;
    use tipoff::study::store::ResultsTable;
    let tmp = tempfile::tempdir().unwrap();
    let motors = ["boost-sustain", "progressive"].map(|m| {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/sweeps/motors/").to_string();
        format!("\"{path}{m}.eng\"")
    });
    let axes = format!(
        r#"{{"motor": {{"values": [{}]}}, "L": {{"values": [6, 9, 12]}}, "d": {{"values": [2.8, 3.4]}}}}"#,
        motors.join(", ")
    );
    let sweep = |name: &str, base: &str| {
        let spec = common::cli::write_spec(
            tmp.path(),
            &format!("{name}.json"),
            &format!(
                r#"{{"name": "{name}", "base": {{"N": 4, "dt": 5e-4{base}}}, "axes": {axes}}}"#
            ),
        );
        let out = tmp.path().join(name);
        common::cli::sweep_ok(&spec, &out);
        ResultsTable::read(&out).unwrap()
    };
    let (constant, burning) = (
        sweep("constant", r#", "mass_depletion": 0"#),
        sweep("burning", ""),
    );
    let cmp =
        tipoff::study::analysis::compare::compare(&constant, &burning, "max_pitch_rate").unwrap();
    let fig = comparison_figure(&constant, &burning, &cmp).unwrap();
    let titles: Vec<&str> = fig.panels.iter().map(|p| p.title.as_str()).collect();
    assert_eq!(titles, ["motor = BS70", "motor = PG65"]);
    assert!(
        fig.title
            .contains("with mass depletion relative to without"),
        "{}",
        fig.title
    );
    assert!(off_canvas(&fig).is_empty(), "{:?}", off_canvas(&fig));
    // Each panel's cell (L, d) from the two results files, row by row.
    let rows = |name: &str| common::cli::rows(&tmp.path().join(name));
    let (base, other) = (rows("constant"), rows("burning"));
    let head = csv::Reader::from_path(tmp.path().join("constant/results.csv"))
        .unwrap()
        .headers()
        .unwrap()
        .clone();
    let col = |n: &str| head.iter().position(|h| h == n).unwrap();
    let (motor, l, d, rate) = (col("motor"), col("L"), col("d"), col("max_pitch_rate"));
    let mut checked = 0;
    for (b, o) in base.iter().zip(&other) {
        assert_eq!((&b[motor], &b[l], &b[d]), (&o[motor], &o[l], &o[d]));
        let want =
            100.0 * (o[rate].parse::<f64>().unwrap() / b[rate].parse::<f64>().unwrap() - 1.0);
        let panel = titles.iter().position(|t| t.ends_with(&b[motor])).unwrap();
        let grid = &fig.panels[panel].grid;
        let ix = grid
            .x
            .1
            .iter()
            .position(|&x| x.to_string() == b[l])
            .unwrap();
        let iy = grid
            .y
            .1
            .iter()
            .position(|&y| y.to_string() == b[d])
            .unwrap();
        match grid.cells[ix * grid.y.1.len() + iy] {
            Cell::Value(v) => assert!((v - want).abs() < 1e-12, "{v} vs {want}"),
            c => panic!("{c:?}"),
        }
        checked += 1;
    }
    assert_eq!(checked, 12);
    // Three numeric axes have no one difference contour.
    let xi = r#"{"name": "xi", "base": {"N": 4, "dt": 5e-4},
        "axes": {"xi": {"values": [0.01, 0.05]}, "L": {"values": [6, 9]}, "d": {"values": [2.8, 3.4]}}}"#;
    let spec = common::cli::write_spec(tmp.path(), "xi.json", xi);
    common::cli::sweep_ok(&spec, &tmp.path().join("xi"));
    let t = ResultsTable::read(&tmp.path().join("xi")).unwrap();
    let cmp = tipoff::study::analysis::compare::compare(&t, &t, "max_pitch_rate").unwrap();
    assert!(comparison_figure(&t, &t, &cmp).is_err());
}

/// The texts of an SVG (its labels), trimmed.
fn svg_texts(path: &std::path::Path) -> Vec<String> {
    let svg = std::fs::read_to_string(path).unwrap();
    svg.split("<text")
        .skip(1)
        .filter_map(|t| t.split_once('>').map(|(_, rest)| rest))
        .filter_map(|t| {
            t.split_once("</text>")
                .map(|(inner, _)| inner.trim().to_string())
        })
        .collect()
}

/// Levels a spec gives (`"chart": {"levels": [...]}`) are the contour's, exactly; `plot
/// --levels` draws others without touching the spec's charts; and bad levels are refused by the
/// field or the flag, with what would be valid.
#[test]
fn contour_levels_come_from_the_spec_or_the_command() {
    let tmp = tempfile::tempdir().unwrap();
    let axes =
        r#"{"L": {"from": 6, "to": 12, "count": 4}, "d": {"from": 2.6, "to": 4.6, "count": 3}}"#;
    let spec = common::cli::write_spec(
        tmp.path(),
        "levels.json",
        &format!(
            r#"{{"name": "levels", "base": {{"N": 4, "dt": 5e-4}}, "axes": {axes},
                "chart": {{"levels": [0.2125, 0.2375, 0.2625]}}}}"#
        ),
    );
    let out = tmp.path().join("levels");
    common::cli::sweep_ok(&spec, &out);
    let contour = out.join("max_pitch_rate-contour.svg");
    let texts = svg_texts(&contour);
    for level in ["0.2125", "0.2375", "0.2625"] {
        assert!(
            texts.iter().any(|t| t == level),
            "{level} not on the colour bar: {texts:?}"
        );
    }
    // Levels from the command, drawn elsewhere: the spec's chart is as it was.
    let before = std::fs::read(&contour).unwrap();
    let other = tmp.path().join("other");
    let o = common::cli::run(&[
        "plot",
        out.to_str().unwrap(),
        "--levels",
        "0.2111,0.2333",
        "--out",
        other.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", common::cli::stderr(&o));
    let texts = svg_texts(&other.join("max_pitch_rate-contour.svg"));
    assert!(texts.iter().any(|t| t == "0.2333") && !texts.iter().any(|t| t == "0.2375"));
    assert_eq!(std::fs::read(&contour).unwrap(), before);
    // Bad levels: a flag that is not numbers, a spec field of the wrong shape.
    let o = common::cli::run(&[
        "plot",
        out.to_str().unwrap(),
        "--levels",
        "0.2,low",
        "--out",
        other.to_str().unwrap(),
    ]);
    assert!(!o.status.success());
    assert!(
        common::cli::stderr(&o).contains("`low` is not a number"),
        "{}",
        common::cli::stderr(&o)
    );
    let bad = common::cli::write_spec(
        tmp.path(),
        "bad.json",
        &format!(r#"{{"name": "bad", "axes": {axes}, "chart": {{"levels": "many"}}}}"#),
    );
    let o = common::cli::sweep(&bad, &tmp.path().join("bad"), &[]);
    assert!(!o.status.success());
    let e = common::cli::stderr(&o);
    assert!(e.contains("bad.json") && e.contains("chart.levels"), "{e}");
}

#[test]
fn a_plane_that_carries_nothing_gets_no_chart() {
    // On its side the rail carries gravity in plane t only: the pitch rate is rounding noise
    // (cos 90°), so the yaw and total rates are charted and the pitch rate is not.
    let tmp = tempfile::tempdir().unwrap();
    let axes = r#"{"L": {"from": 6, "to": 9, "count": 4}, "d": {"values": [2.6, 3.2, 3.8]}}"#;
    let spec = common::cli::write_spec(
        tmp.path(),
        "side.json",
        &format!(
            r#"{{"name": "side", "base": {{"N": 4, "dt": 5e-4, "rail_roll": "90 deg"}}, "axes": {axes}}}"#
        ),
    );
    let side = tmp.path().join("side");
    common::cli::sweep_ok(&spec, &side);
    check_chart(&side.join("max_yaw_rate-contour"));
    check_chart(&side.join("max_angular_rate-contour"));
    assert!(!side.join("max_pitch_rate-contour.png").exists());
    // Turned a little off its side, both planes carry load and both are charted.
    let tilted = common::cli::write_spec(
        tmp.path(),
        "tilted.json",
        &format!(
            r#"{{"name": "tilted", "base": {{"N": 4, "dt": 5e-4, "rail_roll": "60 deg"}}, "axes": {axes}}}"#
        ),
    );
    let both = tmp.path().join("tilted");
    common::cli::sweep_ok(&tilted, &both);
    check_chart(&both.join("max_pitch_rate-contour"));
    check_chart(&both.join("max_yaw_rate-contour"));
}

#[test]
fn no_shipped_chart_writes_a_tick_as_9800_0() {
    // Numbers on a chart are written short ("9800", "0.5"), never with a trailing ".0".
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("results");
    let mut seen = 0;
    for f in common::cli::files(&root) {
        if f.extension().is_none_or(|e| e != "svg") {
            continue;
        }
        let svg = std::fs::read_to_string(root.join(&f)).unwrap();
        for piece in svg.split("<text").skip(1) {
            let Some(text) = piece
                .split_once('>')
                .and_then(|(_, t)| t.split_once("</text>"))
            else {
                continue;
            };
            let t = text.0.trim();
            seen += 1;
            let padded = t.strip_suffix(".0").is_some_and(|n| {
                !n.is_empty()
                    && n.trim_start_matches('-')
                        .chars()
                        .all(|c| c.is_ascii_digit())
            });
            assert!(!padded, "{}: a label written \"{t}\"", f.display());
        }
    }
    assert!(seen > 1000, "only {seen} labels read");
}

/// A chart marks a metric's best value: the least of a rate, the greatest of a contact force
/// (it marked the most negative force, the worst design, as "min").
#[test]
fn a_force_chart_marks_its_greatest_value_and_a_rate_chart_its_least() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = run_sweep(
        tmp.path(),
        "marks",
        r#"{"L": {"from": 6, "to": 12, "count": 4}, "d": {"from": 2.6, "to": 4.2, "count": 3}}"#,
    );
    let mut r = csv::Reader::from_path(dir.join("results.csv")).unwrap();
    let h = r.headers().unwrap().clone();
    let rows: Vec<csv::StringRecord> = r.records().map(|r| r.unwrap()).collect();
    let values = |name: &str| -> Vec<f64> {
        let k = h.iter().position(|c| c == name).unwrap();
        rows.iter().map(|r| r[k].parse().unwrap()).collect()
    };
    let out = tmp.path().join("charts");
    for (metric, mark, best) in [
        (
            "min_rear_force",
            "max",
            values("min_rear_force")
                .into_iter()
                .fold(f64::MIN, f64::max),
        ),
        (
            "max_pitch_rate",
            "min",
            values("max_pitch_rate")
                .into_iter()
                .fold(f64::MAX, f64::min),
        ),
    ] {
        let o = tipoff()
            .args(["plot", dir.to_str().unwrap(), "--metric", metric, "--out"])
            .arg(&out)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let svg = std::fs::read_to_string(out.join(format!("{metric}-contour.svg"))).unwrap();
        let label = format!("{mark} {} at L=", tipoff::text::short(best));
        assert!(svg.contains(&label), "{metric}: no `{label}`");
    }
}
