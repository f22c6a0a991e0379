//! Writing results.csv. The file is append-only and always a prefix of the finished file (rows
//! go out in plan order), so a killed sweep leaves at worst a torn last line. A resume keeps
//! every complete row and cuts only that torn tail; a file that does not match the spec — another
//! header, a row out of place, a stranger's file — is refused and left byte for byte as it was.
//! Nothing here ever truncates a file that holds rows, except for that torn tail, or when told
//! to start over.

use super::meta::{Tally, ensure_same_spec};
use super::schema::Schema;
use super::{RESULTS_CSV, SWEEP_JSON, StoreError};
use crate::evaluate::Status;
use crate::response::OBJECTIVE;
use crate::study::plan::Plan;
use crate::study::run::{Row, Sink};
use std::fs::{File, OpenOptions};
use std::io::{BufRead, BufReader, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

use super::io;

/// What an existing results file holds, read without changing it.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Scan {
    /// Byte length of the header and the complete rows.
    pub end: u64,
    /// Complete rows, the first at the range's start.
    pub rows: u64,
    /// Their counts.
    pub tally: Tally,
    /// Whether an incomplete last line (a kill mid-write) follows them.
    pub torn: bool,
    /// Whether the file is empty or holds only part of the header (nothing to keep).
    pub blank: bool,
}

/// Reads the results file at `path` for the points `range` of `plan`, refusing anything that is
/// not a prefix of what this spec writes there. Only reads.
pub fn scan(path: &Path, plan: &Plan, range: std::ops::Range<u64>) -> Result<Scan, StoreError> {
    let file = File::open(path).map_err(io(path))?;
    scan_lines(BufReader::new(file), path, &Schema::of(plan), range)
}

/// [`scan`] of what `text` reads, a line at a time (a resumed sweep of millions of rows holds
/// one of them, not the file).
fn scan_lines(
    mut text: impl BufRead,
    path: &Path,
    schema: &Schema,
    range: std::ops::Range<u64>,
) -> Result<Scan, StoreError> {
    let head = schema.header_line();
    let corrupt = |message: String| StoreError::Corrupt {
        path: path.display().to_string(),
        message,
    };
    let mut line = Vec::new();
    let head_len = text.read_until(b'\n', &mut line).map_err(io(path))?;
    if line.last() != Some(&b'\n') {
        // No complete header line: empty, or killed while writing the header.
        if head.as_bytes().starts_with(&line) {
            return Ok(Scan {
                blank: true,
                ..Scan::default()
            });
        }
        return Err(StoreError::Header {
            path: path.display().to_string(),
            difference: "its first line is not a results header".into(),
        });
    }
    let found: Vec<String> = csv::ReaderBuilder::new()
        .has_headers(false)
        .from_reader(line.as_slice())
        .records()
        .next()
        .and_then(Result::ok)
        .map(|r| r.iter().map(String::from).collect())
        .unwrap_or_default();
    if let Some(difference) = schema.header_difference(&found) {
        return Err(StoreError::Header {
            path: path.display().to_string(),
            difference,
        });
    }
    let status_col = schema.names().position(|n| n == "status");
    let objective = schema.names().position(|n| n == OBJECTIVE.name);
    let mut scan = Scan {
        end: head_len as u64,
        ..Scan::default()
    };
    // One CSV reader over the rows (building one per line cost more than reading the line).
    let mut rows = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .from_reader(Tail::new(text));
    let mut rec = csv::ByteRecord::new();
    let mut line_no = 1;
    loop {
        let read = rows.read_byte_record(&mut rec);
        // A last record that does not end its line is a kill mid-write, whatever it holds.
        let tail = rows.get_ref();
        if tail.eof && rows.position().byte() == tail.read && tail.last != Some(b'\n') {
            scan.torn = read.as_ref().is_ok_and(|more| *more) || tail.read > 0;
            break;
        }
        line_no += 1;
        let expected = range.start + scan.rows;
        let bad = |what: &str| {
            corrupt(format!(
                "line {line_no} {what}; the file is kept as it is: choose another directory with \
                 --out, or repair or remove the file yourself"
            ))
        };
        if !read.map_err(|_| bad("is not a CSV record"))? {
            break;
        }
        if expected >= range.end {
            return Err(bad(&format!(
                "is past the last of the {} points this part holds",
                range.end - range.start
            )));
        }
        if rec.len() != schema.len() {
            return Err(bad(&format!(
                "has {} fields where the header has {}",
                rec.len(),
                schema.len()
            )));
        }
        let field = |k: usize| std::str::from_utf8(&rec[k]).ok();
        if field(0).and_then(|s| s.parse::<u64>().ok()) != Some(expected) {
            return Err(bad(&format!(
                "is not point {expected} (rows are written in order)"
            )));
        }
        let status = status_col
            .and_then(|k| field(k).and_then(Status::parse))
            .ok_or_else(|| bad("has no status ok, invalid or failed"))?;
        let value = objective.and_then(|k| field(k)?.parse().ok());
        scan.tally.add(expected, status, value);
        scan.rows += 1;
        scan.end = head_len as u64 + rows.position().byte();
    }
    Ok(scan)
}

/// What a reader has handed on: how many bytes, the last of them, and whether it has reached
/// the end, which is what tells a torn last line from a complete one.
struct Tail<R> {
    inner: R,
    read: u64,
    last: Option<u8>,
    eof: bool,
}

impl<R> Tail<R> {
    fn new(inner: R) -> Self {
        Tail {
            inner,
            read: 0,
            last: None,
            eof: false,
        }
    }
}

impl<R: std::io::Read> std::io::Read for Tail<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let n = self.inner.read(buf)?;
        match n {
            0 => self.eof = true,
            n => {
                self.read += n as u64;
                self.last = Some(buf[n - 1]);
            }
        }
        Ok(n)
    }
}

/// What a run does with rows of its own spec already in the directory.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Existing {
    /// Refuse to run, naming how many there are (the default: nothing is recomputed silently).
    #[default]
    Refuse,
    /// Keep them and run only the missing points.
    Resume,
    /// Discard them and start over.
    StartOver,
}

/// An open results file being appended to.
pub struct ResultsWriter {
    path: PathBuf,
    out: csv::Writer<File>,
    schema: Schema,
    /// What has been written so far, including rows kept from before a resume.
    pub tally: Tally,
}

impl ResultsWriter {
    /// Opens DIR/results.csv for the points `range` of `plan`. Refuses a directory recorded as
    /// another spec's, and a file that is not this spec's prefix. Rows of this spec already
    /// there are kept (`Resume`: a torn last line cut off, their count returned), discarded
    /// (`StartOver`), or the run refused (`Refuse`) with their count.
    pub fn open(
        dir: &Path,
        plan: &Plan,
        range: std::ops::Range<u64>,
        existing: Existing,
    ) -> Result<(Self, u64), StoreError> {
        std::fs::create_dir_all(dir).map_err(io(dir))?;
        let meta = ensure_same_spec(dir, plan)?;
        let path = dir.join(RESULTS_CSV);
        let schema = Schema::of(plan);
        let exists = path.exists();
        if exists && meta.is_none() {
            return Err(StoreError::Corrupt {
                path: path.display().to_string(),
                message: format!(
                    "exists, but {} records no sweep that wrote it; it is kept: choose another \
                     directory with --out, or remove the file yourself",
                    dir.join(SWEEP_JSON).display()
                ),
            });
        }
        let found = if exists {
            Some(scan(&path, plan, range.clone())?)
        } else {
            None
        };
        if let Some(scan) = &found
            && scan.rows > 0
            && existing == Existing::Refuse
        {
            let total = range.end - range.start;
            let missing = total - scan.rows;
            return Err(StoreError::Existing {
                dir: dir.display().to_string(),
                rows: scan.rows,
                total,
                state: if missing == 0 {
                    ", finished"
                } else {
                    ", unfinished"
                },
                resume: if missing == 0 {
                    "keep them and only redraw what follows from them".into()
                } else {
                    format!("continue (only the {missing} missing rows are computed)")
                },
            });
        }
        let (file, kept, tally) = match found {
            Some(scan) if existing == Existing::Resume => {
                let mut f = OpenOptions::new()
                    .write(true)
                    .open(&path)
                    .map_err(io(&path))?;
                if scan.blank {
                    f.set_len(0).map_err(io(&path))?;
                    f.write_all(schema.header_line().as_bytes())
                        .map_err(io(&path))?;
                } else if scan.torn {
                    // The one cut a resume makes: the incomplete line a kill left.
                    f.set_len(scan.end).map_err(io(&path))?;
                }
                f.seek(SeekFrom::End(0)).map_err(io(&path))?;
                (f, scan.rows, scan.tally)
            }
            _ => {
                let mut f = File::create(&path).map_err(io(&path))?;
                f.write_all(schema.header_line().as_bytes())
                    .map_err(io(&path))?;
                (f, 0, Tally::default())
            }
        };
        Ok((
            ResultsWriter {
                path,
                out: super::csv_writer(file),
                schema,
                tally,
            },
            kept,
        ))
    }

    /// The file being written.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

impl Sink for ResultsWriter {
    fn write(&mut self, rows: &[Row]) -> std::io::Result<()> {
        for row in rows {
            self.out.write_record(self.schema.fields(row))?;
            let objective = row.measured.as_ref().and_then(|m| (OBJECTIVE.get)(m));
            self.tally.add(row.index, row.status, objective);
        }
        // Hand the chunk to the OS now: a killed process then loses nothing already written.
        self.out.flush()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plan() -> Plan {
        Plan::from_str(
            r#"{"name": "s", "axes": {"d": {"values": [3, 3.5, 4]}}}"#,
            "s.json",
            100,
        )
        .unwrap()
    }

    fn scan_text(text: &str, range: std::ops::Range<u64>) -> Result<Scan, StoreError> {
        let p = plan();
        scan_lines(text.as_bytes(), Path::new("r.csv"), &Schema::of(&p), range)
    }

    #[test]
    fn a_scan_keeps_complete_rows_and_notes_a_torn_tail() {
        let p = plan();
        let head = Schema::of(&p).header_line();
        let cols = Schema::of(&p).len();
        let row = |i: u64| {
            let mut f = vec![String::new(); cols];
            f[0] = i.to_string();
            f[2] = "invalid".into();
            f.join(",") + "\n"
        };
        let text = format!("{head}{}{}", row(0), row(1));
        let s = scan_text(&text, 0..3).unwrap();
        assert_eq!((s.rows, s.torn, s.end), (2, false, text.len() as u64));
        let s = scan_text(&format!("{text}2,3.5,o"), 0..3).unwrap();
        assert_eq!((s.rows, s.torn, s.end), (2, true, text.len() as u64));
        assert!(scan_text(&head[..5], 0..3).unwrap().blank);
        // A row out of place, or one too many, is refused rather than cut.
        let e = scan_text(&format!("{head}{}", row(1)), 0..3).unwrap_err();
        assert!(e.to_string().contains("line 2 is not point 0"), "{e}");
        let e = scan_text(&text, 0..1).unwrap_err();
        assert!(e.to_string().contains("line 3 is past the last"), "{e}");
        let e = scan_text(&text.replace("index", "idx"), 0..3).unwrap_err();
        assert!(
            e.to_string()
                .contains("column 1 is `idx` where this spec writes `index`"),
            "{e}"
        );
    }
}
