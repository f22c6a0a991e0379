//! The index of a directory of studies: one row per results directory, with its first chart,
//! what it is for and its answer in one line, grouped by what the directories hold. A study's
//! row is read back from the meta tags of its own page when it has one of ours, so the index
//! costs nothing to rewrite after every sweep; a study without a page is read from its files.

use super::facts::{self, Facts};
use super::html::{
    self, Cell, META_HEADLINE, META_THUMB, META_WHAT, esc, head, link, table_of, tail,
};
use super::{PAGE, ReportError, studies};
use crate::study::store::{COMPARISON_JSON, SWEEP_JSON};
use std::path::Path;

/// One study's row.
#[derive(Debug, Clone, PartialEq)]
pub struct Entry {
    /// Its directory's name.
    pub name: String,
    /// sweep.json, comparison.json or summary.json: what it holds.
    pub holds: &'static str,
    /// What kind of study it is, over what.
    pub what: String,
    /// What it is for.
    pub description: String,
    /// Its answer in one line.
    pub headline: String,
    /// Its first chart's PNG, relative to the study's directory.
    pub thumb: Option<String>,
}

/// The rows of every results directory in ROOT, by name.
pub fn entries(root: &Path) -> Result<Vec<Entry>, ReportError> {
    let mut out = Vec::new();
    for dir in studies(root) {
        let name = dir
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let holds = facts::kind_of(&dir).unwrap_or(SWEEP_JSON);
        let page = std::fs::read_to_string(dir.join(PAGE)).unwrap_or_default();
        let meta = |key: &str| html::read_meta(&page, key);
        let entry = match (meta("description"), meta(META_HEADLINE), meta(META_WHAT)) {
            (Some(description), Some(headline), Some(what)) => Entry {
                name,
                holds,
                what,
                description,
                headline,
                thumb: meta(META_THUMB).filter(|t| !t.is_empty()),
            },
            _ => {
                let Some(f) = facts::read(&dir)? else {
                    continue;
                };
                Entry {
                    name,
                    holds,
                    thumb: thumbnail(&dir, &f),
                    what: f.what,
                    description: f.description,
                    headline: f.headline,
                }
            }
        };
        out.push(entry);
    }
    Ok(out)
}

/// The PNG of a study's first chart, if it has one.
pub fn thumbnail(dir: &Path, f: &Facts) -> Option<String> {
    f.charts
        .first()
        .map(|svg| svg.trim_end_matches(".svg").to_string() + ".png")
        .filter(|png| dir.join(png).is_file())
}

/// The index page of `entries`.
pub fn render(entries: &[Entry]) -> String {
    let mut p = head(
        "tipoff results",
        "Every study in this directory: what it is for and its answer",
        &[],
    );
    p += "<h1>tipoff results</h1>\n";
    p += &format!(
        "<p class=\"lede\">{} in this directory. Each page shows the study's answer, every \
         chart (point at a contour chart to read a design's value), the spec in force and its \
         files.</p>\n",
        crate::text::count(entries.len() as u64, "study", "studies")
    );
    let groups = [
        (SWEEP_JSON, "Sweeps and sampling studies"),
        (COMPARISON_JSON, "Comparisons"),
        ("summary.json", "Time histories"),
    ];
    for (holds, title) in groups {
        let rows: Vec<_> = entries
            .iter()
            .filter(|e| e.holds == holds)
            .map(|e| {
                let href = format!("{}/{PAGE}", e.name);
                let thumb = e.thumb.as_ref().map_or(String::new(), |t| {
                    format!(
                        "<a href=\"{}\"><img src=\"{}/{}\" alt=\"\" loading=\"lazy\"></a>",
                        esc(&href),
                        esc(&e.name),
                        esc(t)
                    )
                });
                let study = format!(
                    "<strong>{}</strong><br><span class=\"what\">{}</span>",
                    link(&href, &e.name),
                    esc(&e.what)
                );
                (
                    false,
                    vec![
                        Cell::html(thumb).class("thumb"),
                        Cell::html(study),
                        Cell::text(&e.description),
                        Cell::text(&e.headline),
                    ],
                )
            })
            .collect();
        if rows.is_empty() {
            continue;
        }
        p += &format!("<h2>{}</h2>\n", esc(title));
        p += &table_of(
            "studies",
            &[
                Cell::text("").class("thumb"),
                Cell::text("Study"),
                Cell::text("What it is for"),
                Cell::text("Answer"),
            ],
            &rows,
        );
    }
    p += &tail(&format!(
        "Written by tipoff {}; <code>tipoff report DIR</code> writes every page and this index \
         again.",
        env!("CARGO_PKG_VERSION")
    ));
    p
}
