//! One results directory's page: its answer first (the optimum with its warnings and
//! constraints, a sampling study's statistics, the Sobol indices), then every chart inline with
//! a readout on the contours, then the spec in force and the files. The page is a pure function
//! of the directory's files: no time, no absolute path, so the same results give the same page.

mod answer;
mod other;
mod spec;

use super::facts::{Body, Facts};
use super::html::{Cell, META_HEADLINE, META_THUMB, META_WHAT, esc, head, link, tail};
use std::path::Path;

/// The page of the directory `dir` whose facts are `f`; `up` links to the index one level up.
pub fn render(dir: &Path, f: &Facts, up: bool) -> std::io::Result<String> {
    let thumb = super::index::thumbnail(dir, f).unwrap_or_default();
    let mut p = head(
        &format!("{} · tipoff", f.name),
        &f.description,
        &[
            (META_HEADLINE, &f.headline),
            (META_WHAT, &f.what),
            (META_THUMB, &thumb),
        ],
    );
    if up {
        p += &format!("<nav>{}</nav>\n", link("../index.html", "← All studies"));
    }
    p += &format!("<h1>{}</h1>\n", esc(&f.name));
    if !f.description.is_empty() {
        p += &format!("<p class=\"lede\">{}</p>\n", esc(&f.description));
    }
    p += &format!("<p class=\"what\">{}</p>\n", esc(&f.what));
    p += &match &f.body {
        Body::Sweep(s) => answer::sweep(s, &f.headline),
        Body::Comparison(c) => other::comparison(c, &f.headline),
        Body::History(h) => other::history(h, &f.headline),
    };
    if !f.charts.is_empty() {
        p += "<h2 id=\"charts\">Charts</h2>\n";
        for name in &f.charts {
            p += &figure(dir, name)?;
        }
    }
    if let Body::Sweep(s) = &f.body {
        p += &spec::spec(&s.meta.spec);
    }
    if !f.files.is_empty() {
        p += "<h2 id=\"files\">Files</h2>\n<ul class=\"files\">\n";
        for name in &f.files {
            p += &format!("<li>{}</li>\n", link(name, name));
        }
        p += "</ul>\n";
    }
    p += &tail(&format!(
        "Written by tipoff {} from this directory's files alone; <code>tipoff report DIR</code> \
         writes it again.",
        env!("CARGO_PKG_VERSION")
    ));
    Ok(p)
}

/// A chart inline, its PNG and SVG linked; a contour's with the readout line under it.
fn figure(dir: &Path, name: &str) -> std::io::Result<String> {
    let svg = std::fs::read_to_string(dir.join(name))?;
    let svg = &svg[svg.find("<svg").unwrap_or(0)..];
    let stem = name.trim_end_matches(".svg");
    let contour = svg.contains("class=\"readout\"");
    let mut h = format!(
        "<figure class=\"chart{}\" id=\"{}\">\n{svg}",
        if contour { " contour" } else { "" },
        esc(stem)
    );
    if contour {
        h += "<output class=\"readout\">Point at the chart to read a design's value.</output>\n";
    }
    h += &format!(
        "<figcaption>{} · {} · {}</figcaption>\n</figure>\n",
        esc(stem),
        link(&format!("{stem}.png"), "PNG"),
        link(name, "SVG")
    );
    Ok(h)
}

pub(super) fn answer_box(headline: &str, more: &str) -> String {
    format!(
        "<div class=\"answer\"><p class=\"headline\">{}</p>{more}</div>\n",
        esc(&upper(headline))
    )
}

fn upper(text: &str) -> String {
    let mut c = text.chars();
    match c.next() {
        Some(f) => f.to_uppercase().chain(c).collect(),
        None => String::new(),
    }
}

/// A value as the optimum command prints it (six decimals), full precision in its title.
/// Six decimals, the full value on hover; a count (steps, modes, a zero) is shown as one.
pub(super) fn precise(v: f64) -> Cell {
    if v.fract() == 0.0 && v.abs() < 1e15 {
        return Cell::html(format!("{v:.0}"));
    }
    Cell::html(format!("<span title=\"{v}\">{v:.6}</span>"))
}
