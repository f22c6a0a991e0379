//! The spec in force, as a designer checks it: how the study runs, its axes, its uncertain
//! parameters and their laws, the parameters off Table 1 (and every one, folded away), and the
//! plan itself as sweep.json stores it.

use crate::model::{PARAMS, Params, param};
use crate::report::html::{Cell, esc, table};
use crate::study::design::{Distribution, MOTOR_AXIS};
use crate::study::plan::Plan;
use crate::text::short;

pub fn short_value(name: &str, v: f64) -> String {
    match param(name).and_then(|d| d.choices.get(v as usize)) {
        Some(c) if v.fract() == 0.0 && v >= 0.0 => c.to_string(),
        _ => short(v),
    }
}

/// The parameters that differ from Table 1, and every parameter folded away.
pub fn params_tables(base: &Params, text: impl Fn(&str, f64) -> String) -> String {
    let table1 = Params::default();
    let shown = |p: &Params, d: &crate::model::ParamDef| match d.follows {
        Some(f) if (f.given)(p).is_none() => format!("as {}", f.name),
        _ => text(d.name, (d.get)(p)),
    };
    let row = |d: &crate::model::ParamDef| {
        vec![
            Cell::text(d.name),
            Cell::text(d.title),
            Cell::num(&shown(base, d)),
            Cell::text(d.unit),
            Cell::num(&shown(&table1, d)),
        ]
    };
    let head = [
        Cell::text("Name"),
        Cell::text("Meaning"),
        Cell::num("Value"),
        Cell::text("Unit"),
        Cell::num("Table 1"),
    ];
    let differing: Vec<_> = PARAMS
        .iter()
        .filter(|d| shown(base, d) != shown(&table1, d))
        .map(|d| (false, row(d)))
        .collect();
    let mut s = match differing.is_empty() {
        true => "<p>Every parameter is Table 1's.</p>\n".to_string(),
        false => format!("<p>Off Table 1:</p>\n{}", table(&head, &differing)),
    };
    let all: Vec<_> = PARAMS.iter().map(|d| (false, row(d))).collect();
    s += &format!(
        "<details><summary>Every parameter</summary>\n{}</details>\n",
        table(&head, &all)
    );
    s
}

/// The spec in force: how it runs, its axes, its uncertain parameters, its base values, and the
/// stored plan itself.
pub fn spec(plan: &Plan) -> String {
    let parts = plan.parts();
    let mut s = String::from("<h2 id=\"spec\">The spec in force</h2>\n");
    let mut how = vec![
        (
            false,
            vec![Cell::text("Study"), Cell::text(&plan.kind().get().title())],
        ),
        (
            false,
            vec![
                Cell::text("Conventions"),
                Cell::text(&plan.conventions().to_string()),
            ],
        ),
        (
            false,
            vec![
                Cell::text("Guideway"),
                Cell::text(&format!("{:?}", plan.guideway()).to_lowercase()),
            ],
        ),
    ];
    let motor = match (&parts.motor, parts.motors.is_empty()) {
        (Some(m), _) => m.name().to_string(),
        (None, false) => format!(
            "one per value of the {MOTOR_AXIS} axis: {}",
            parts
                .motors
                .iter()
                .map(|m| m.name())
                .collect::<Vec<_>>()
                .join(", ")
        ),
        (None, true) => "the paper's thrust ramp (P_max, t_b)".into(),
    };
    how.push((false, vec![Cell::text("Thrust"), Cell::text(&motor)]));
    if let Some(r) = &parts.rail_profile {
        how.push((
            false,
            vec![Cell::text("Rail profile"), Cell::text(r.name())],
        ));
    }
    if let Some(f) = plan.cg_fraction() {
        how.push((
            false,
            vec![Cell::text("d1"), Cell::text(&format!("{f} · d"))],
        ));
    }
    s += &table(&[Cell::text("Run"), Cell::text("")], &how);
    let axes: Vec<_> = plan
        .axes()
        .iter()
        .map(|a| {
            let shown = plan.shown_axis(a);
            let values: Vec<String> = (0..a.values.len())
                .map(|i| plan.axis_value_text(&shown, i))
                .collect();
            let values = match values.len() {
                n if n > 8 => format!(
                    "{}, {}, … {} ({n} values)",
                    values[0],
                    values[1],
                    values[n - 1]
                ),
                _ => values.join(", "),
            };
            let scale = match crate::chart::figures::log_axis(a) {
                true => "log",
                false => "linear",
            };
            (
                false,
                vec![
                    Cell::text(&a.name),
                    Cell::text(&plan.factor_title(&a.name)),
                    Cell::num(&values),
                    Cell::text(if a.is_categorical() { "" } else { scale }),
                ],
            )
        })
        .collect();
    if !axes.is_empty() {
        s += "<h3>Axes</h3>\n";
        s += &table(
            &[
                Cell::text("Axis"),
                Cell::text("Meaning"),
                Cell::num("Values"),
                Cell::text("Chart scale"),
            ],
            &axes,
        );
    }
    let uncertain = plan.kind().get().uncertain();
    if !uncertain.is_empty() {
        s += &format!(
            "<h3>Uncertain parameters ({} at each design)</h3>\n",
            crate::text::count(plan.runs_per_design(), "run", "runs")
        );
        let rows: Vec<_> = uncertain
            .iter()
            .map(|(p, d)| {
                let name = p.name();
                // An angle the spec wrote in degrees is stored in radians: both are shown.
                let angle = param(name).is_some_and(|d| d.unit == "rad") && !plan.in_degrees(name);
                let v = |x: f64| match plan.value_text(name, x) {
                    t if angle && x != 0.0 => format!("{t} rad ({}°)", short(x.to_degrees())),
                    t => t,
                };
                let law = match *d {
                    Distribution::Normal { mean, sd } => {
                        format!("normal, mean {}, sd {}", v(mean), v(sd))
                    }
                    Distribution::TruncatedNormal {
                        mean,
                        sd,
                        low,
                        high,
                    } => format!(
                        "normal, mean {}, sd {}, within [{}, {}]",
                        v(mean),
                        v(sd),
                        v(low),
                        v(high)
                    ),
                    Distribution::Uniform { low, high } => {
                        format!("uniform on [{}, {}]", v(low), v(high))
                    }
                    Distribution::Triangular { low, mode, high } => {
                        format!("triangular on [{}, {}], mode {}", v(low), v(high), v(mode))
                    }
                    Distribution::Lognormal { median, sigma } => {
                        format!("lognormal, median {}, log sd {}", v(median), short(sigma))
                    }
                    Distribution::PerSample => "a seed of its own per run".into(),
                };
                let meaning = param(name).map_or("", |d| d.title);
                (
                    false,
                    vec![Cell::text(name), Cell::text(meaning), Cell::text(&law)],
                )
            })
            .collect();
        s += &table(
            &[
                Cell::text("Name"),
                Cell::text("Meaning"),
                Cell::text("Distribution"),
            ],
            &rows,
        );
    }
    s += "<h3>Base values</h3>\n";
    s += &params_tables(plan.base(), |name, v| plan.value_text(name, v));
    let stored = serde_json::to_string_pretty(plan).unwrap_or_default();
    s += &format!(
        "<details><summary>The plan as stored in sweep.json</summary>\n<pre>{}</pre></details>\n",
        esc(&stored)
    );
    s
}
