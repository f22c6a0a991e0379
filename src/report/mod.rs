//! Report pages. A results directory's numbers are spread over a dozen files; its page puts the
//! answer a designer came for first (the optimum with its warnings, a sampling study's p99, the
//! Sobol indices), then every chart with a readout under the pointer, then the spec in force,
//! and the index above lists every study with its answer in one line. Pages are made from the
//! directory's files alone, as charts are (nothing is simulated), so `tipoff report DIR` can
//! rewrite one at any time; they carry no time and no absolute path, so the same results give
//! the same bytes; and they fetch nothing (style, script and SVG inline, links relative), so
//! they work offline, from a copied directory, and in print.
//!
//! A page or index someone else wrote (an index.html without our generator tag) is never
//! replaced unless asked.

mod facts;
mod html;
mod index;
mod page;

pub use facts::{Facts, FactsError, kind_of, read as read_facts};

use crate::study::store::StoreError;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// A page's file name, in a study's directory and in the directory of studies.
pub const PAGE: &str = "index.html";

/// Why a page could not be written.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum ReportError {
    /// The directory holds no results tipoff wrote.
    #[error(
        "{path}: not a results directory (no sweep.json, comparison.json or time-history \
         summary.json) nor a directory of them; give a directory that `tipoff sweep`, `tipoff \
         compare --out` or `tipoff simulate --plot` wrote, or one that holds such directories"
    )]
    NotResults { path: String },
    /// An index.html that is not ours is in the way.
    #[error(
        "{path} exists and was not written by tipoff; it is kept: move it away, or give --force \
         to replace it"
    )]
    Foreign { path: String },
    /// A file of the directory could not be read.
    #[error(transparent)]
    Facts(#[from] FactsError),
    /// The page could not be written.
    #[error(transparent)]
    Store(#[from] StoreError),
    /// A chart could not be read into the page.
    #[error("cannot read {path}: {source}")]
    Io {
        path: String,
        #[source]
        source: std::io::Error,
    },
}

/// Refuses to replace `path` when it holds a page that is not ours (unless `force`).
fn check_ours(path: &Path, force: bool) -> Result<(), ReportError> {
    match std::fs::read_to_string(path) {
        Ok(text) if !force && !html::is_ours(&text) => Err(ReportError::Foreign {
            path: path.display().to_string(),
        }),
        _ => Ok(()),
    }
}

/// Writes DIR's page, linking up to the index above it when `up`; returns its path.
pub fn write_page(dir: &Path, up: bool, force: bool) -> Result<PathBuf, ReportError> {
    let facts = facts::read(dir)?.ok_or_else(|| ReportError::NotResults {
        path: dir.display().to_string(),
    })?;
    let path = dir.join(PAGE);
    check_ours(&path, force)?;
    let text = page::render(dir, &facts, up).map_err(|source| ReportError::Io {
        path: dir.display().to_string(),
        source,
    })?;
    crate::study::store::replace(&path, text.as_bytes())?;
    Ok(path)
}

/// Writes the index of ROOT: every results directory in it, with what it is for and its answer;
/// returns its path.
pub fn write_index(root: &Path, force: bool) -> Result<PathBuf, ReportError> {
    let path = root.join(PAGE);
    check_ours(&path, force)?;
    let entries = index::entries(root)?;
    let text = index::render(&entries);
    crate::study::store::replace(&path, text.as_bytes())?;
    Ok(path)
}

/// The results directories in ROOT, by name.
pub fn studies(root: &Path) -> Vec<PathBuf> {
    let mut dirs: Vec<PathBuf> = std::fs::read_dir(root)
        .into_iter()
        .flatten()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_dir() && kind_of(p).is_some())
        .collect();
    dirs.sort();
    dirs
}

/// Whether the directory above a study keeps an index of its studies: one of ours is there, or
/// it is the default results directory and holds no index.html of anyone else's.
fn keeps_index(parent: &Path) -> bool {
    let page = parent.join(PAGE);
    match std::fs::read_to_string(&page) {
        Ok(text) => html::is_ours(&text),
        Err(_) => {
            let default = Path::new("results");
            parent.canonicalize().ok() == default.canonicalize().ok() && default.is_dir()
        }
    }
}

fn parent(dir: &Path) -> PathBuf {
    match dir.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// After a command wrote into the results directory DIR: its page, and the index above it when
/// that directory keeps one ([`keeps_index`]). Returns the files written.
pub fn refresh(dir: &Path) -> Result<Vec<PathBuf>, ReportError> {
    let above = parent(dir);
    let up = keeps_index(&above);
    let mut out = vec![write_page(dir, up, false)?];
    if up {
        out.push(write_index(&above, false)?);
    }
    Ok(out)
}

/// `tipoff report DIR`: a results directory's page (and the index above it, when kept), or, for
/// a directory of results directories, every page and its index.
pub fn report(dir: &Path, force: bool) -> Result<Vec<PathBuf>, ReportError> {
    if kind_of(dir).is_some() {
        let above = parent(dir);
        let up = keeps_index(&above);
        let mut out = vec![write_page(dir, up, force)?];
        if up {
            out.push(write_index(&above, false)?);
        }
        return Ok(out);
    }
    let studies = studies(dir);
    if studies.is_empty() {
        return Err(ReportError::NotResults {
            path: dir.display().to_string(),
        });
    }
    let mut out = Vec::new();
    for s in &studies {
        out.push(write_page(s, true, force)?);
    }
    out.push(write_index(dir, force)?);
    Ok(out)
}
