//! The answer of a comparison (how far one sweep lies from the other, and where) and of a
//! time-history directory (both guideways' summaries, the parameters in force).

use super::{answer_box, precise};
use crate::report::html::{Cell, table};
use crate::study::store::comparison::Comparison;
use crate::study::store::history::HistorySummary;

pub fn comparison(c: &Comparison, headline: &str) -> String {
    let mut rows = vec![
        (false, vec![Cell::text("Metric"), Cell::text(&c.metric)]),
        (false, vec![Cell::text("Base"), Cell::text(&c.base)]),
        (false, vec![Cell::text("Other"), Cell::text(&c.other)]),
        (
            false,
            vec![
                Cell::text("Points ok in both"),
                Cell::num(&c.points.to_string()),
            ],
        ),
        (
            false,
            vec![
                Cell::text("Median |other / base − 1|"),
                Cell::num(&format!("{:.2} %", 100.0 * c.median_abs_relative)),
            ],
        ),
    ];
    if let Some(g) = c.largest {
        rows.push((
            true,
            vec![
                Cell::text("Largest difference"),
                Cell::num(&format!(
                    "{:+.2} % ({:.6} against {:.6}){}",
                    100.0 * g.relative,
                    g.other,
                    g.base,
                    c.largest_at
                        .as_ref()
                        .map_or(String::new(), |a| format!(" at {a}"))
                )),
            ],
        ));
    }
    for (what, best, at) in [
        ("Least in base", c.base_best, &c.base_best_at),
        ("Least in other", c.other_best, &c.other_best_at),
    ] {
        if let Some((_, v)) = best {
            let at = at.as_ref().map_or(String::new(), |a| format!(" at {a}"));
            rows.push((
                false,
                vec![Cell::text(what), Cell::num(&format!("{v:.6}{at}"))],
            ));
        }
    }
    format!(
        "<h2 id=\"answer\">Answer</h2>\n{}{}",
        answer_box(headline, ""),
        table(&[Cell::text("Comparison"), Cell::text("")], &rows)
    )
}

pub fn history(h: &HistorySummary, headline: &str) -> String {
    let guideways = ["elastic", "rigid"];
    let mut head = vec![Cell::text("Metric")];
    head.extend(guideways.iter().map(|g| Cell::num(g)));
    let rows: Vec<_> = crate::response::METRICS
        .iter()
        .filter(|m| {
            guideways
                .iter()
                .any(|g| h.summary.get(*g).is_some_and(|s| s.contains_key(m.name)))
        })
        .map(|m| {
            let mut row = vec![Cell::text(&m.axis_title())];
            for g in guideways {
                let v = h
                    .summary
                    .get(g)
                    .and_then(|s| s.get(m.name))
                    .copied()
                    .flatten();
                row.push(v.map_or(Cell::num("–"), precise));
            }
            (m.name == crate::response::OBJECTIVE.name, row)
        })
        .collect();
    let mut s = format!(
        "<h2 id=\"answer\">Answer</h2>\n{}{}",
        answer_box(headline, ""),
        table(&head, &rows)
    );
    s += "<h2 id=\"spec\">Parameters in force</h2>\n";
    s += &super::spec::params_tables(&h.params, super::spec::short_value);
    s
}
