//! Sharded workspace runs: the line that marks a shard's CSV, and `cdpr workspace-merge`, which
//! joins shards into the CSV one unsharded run writes, byte for byte.
//!
//! `cdpr workspace --shard K/N --out part-K.csv` evaluates the flat grid indices of
//! [`shard_range`] (contiguous, in grid order) and writes its CSV with one extra first line:
//!
//! ```text
//! # cdpr workspace shard K/N points START..STOP of TOTAL settings {...}
//! ```
//!
//! The settings are everything that decides the rows: the robot (its name and a fingerprint of
//! its whole model, the FNV-1a hash of the `robot show --json` document), the grid, orientation,
//! tilt, load, method, cable model, `--feasibility-only` and `--cable-diameter` (not `--threads`:
//! the rows do not depend on it). The merge reads every part's first line, checks that all parts
//! were made with the same settings and the same N, that each shard 1..N is there exactly once
//! with the range of [`shard_range`], and that each has exactly its number of rows with the CSV
//! header; then it writes the header once and the rows in shard order (whatever the order of the
//! files on the command line), atomically.

use std::fs::File;
use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};

use clap::Args;
use serde_json::Value;

use crate::atomic_file::{check_output, same_file, AtomicFile};
use crate::core::model_json::robot_to_json;
use crate::core::workspace::shard_range;
use crate::core::Robot;

use super::{CliError, CliResult};

/// The header of the workspace CSV (sharded or not).
pub const CSV_HEADER: &str =
    "x,y,z,inside_frame,feasible,margin_n,wrench_closure,min_cable_distance_m,interference,collision";

const SHARD_PREFIX: &str = "# cdpr workspace shard ";

/// `--shard K/N` as `(K, N)`.
pub fn parse_shard(text: &str) -> Result<(usize, usize), CliError> {
    let bad = || {
        CliError::input(format!(
            "--shard '{text}': write K/N, shard K of N (1 ≤ K ≤ N), e.g. --shard 2/8"
        ))
    };
    // Digits only: no sign, no spaces (`usize::from_str` takes a leading '+').
    let digits = |t: &str| !t.is_empty() && t.bytes().all(|b| b.is_ascii_digit());
    let (k, n) = text.split_once('/').ok_or_else(bad)?;
    if !(digits(k) && digits(n)) {
        return Err(bad());
    }
    let k: usize = k.parse().map_err(|_| bad())?;
    let n: usize = n.parse().map_err(|_| bad())?;
    if k == 0 || n == 0 || k > n {
        return Err(bad());
    }
    Ok((k, n))
}

/// A fingerprint of the whole robot model: FNV-1a (64 bit) of its `robot show --json` text.
pub fn robot_fingerprint(robot: &Robot) -> String {
    let text = robot_to_json(robot).to_string();
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in text.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("{h:016x}")
}

/// The first line of shard `k`/`n`'s CSV (without the newline).
pub fn shard_line(
    k: usize,
    n: usize,
    range: &std::ops::Range<usize>,
    total: usize,
    settings: &Value,
) -> String {
    format!(
        "{SHARD_PREFIX}{k}/{n} points {}..{} of {total} settings {settings}",
        range.start, range.end
    )
}

/// What a shard's first line says.
struct ShardInfo {
    k: usize,
    n: usize,
    start: usize,
    stop: usize,
    total: usize,
    settings: Value,
}

fn parse_line(line: &str) -> Option<ShardInfo> {
    let rest = line.strip_prefix(SHARD_PREFIX)?;
    let (kn, rest) = rest.split_once(" points ")?;
    let (k, n) = kn.split_once('/')?;
    let (range, rest) = rest.split_once(" of ")?;
    let (start, stop) = range.split_once("..")?;
    let (total, settings) = rest.split_once(" settings ")?;
    Some(ShardInfo {
        k: k.parse().ok()?,
        n: n.parse().ok()?,
        start: start.parse().ok()?,
        stop: stop.parse().ok()?,
        total: total.parse().ok()?,
        settings: serde_json::from_str(settings).ok()?,
    })
}

/// The first setting in which `a` and `b` differ, as "KEY (A vs B)".
fn difference(a: &Value, b: &Value) -> String {
    if let (Value::Object(x), Value::Object(y)) = (a, b) {
        for (k, v) in x {
            if y.get(k) != Some(v) {
                let w = y.get(k).map_or("absent".to_string(), Value::to_string);
                return format!("{k} ({v} vs {w})");
            }
        }
        if let Some(k) = y.keys().find(|k| !x.contains_key(*k)) {
            return format!("{k} (absent vs {})", y[k]);
        }
    }
    format!("{a} vs {b}")
}

/// Arguments of `cdpr workspace-merge`.
#[derive(Debug, Args)]
pub struct WorkspaceMergeArgs {
    /// The shards' CSV files (`cdpr workspace --shard K/N --out ...`), all N of them, in any order.
    #[arg(value_name = "PART.csv", required = true)]
    parts: Vec<PathBuf>,
    /// The merged CSV: the same bytes as one unsharded `cdpr workspace --out FILE.csv`.
    #[arg(long, value_name = "FILE.csv")]
    out: PathBuf,
}

/// One part, its first two lines read.
struct Part {
    path: PathBuf,
    info: ShardInfo,
    reader: BufReader<File>,
}

fn open_part(path: &Path) -> Result<Part, CliError> {
    let shown = path.display();
    // A part may be large (its grid's rows), but it must be a file: a device such as /dev/zero
    // would be read for ever.
    let regular = std::fs::metadata(path).map(|m| m.is_file());
    if matches!(regular, Ok(false)) {
        return Err(CliError::input(format!(
            "'{shown}' is not a regular file (a folder, a device or a pipe); give the shard CSV files"
        )));
    }
    let file =
        File::open(path).map_err(|e| CliError::input(format!("cannot read '{shown}': {e}")))?;
    let mut reader = BufReader::new(file);
    let mut line = String::new();
    let read = |r: &mut BufReader<File>, l: &mut String| {
        l.clear();
        r.read_line(l)
            .map_err(|e| CliError::input(format!("cannot read '{shown}': {e}")))
    };
    read(&mut reader, &mut line)?;
    let info = parse_line(line.trim_end_matches(['\n', '\r'])).ok_or_else(|| {
        CliError::input(format!(
            "'{shown}' is not a workspace shard: its first line is not the '{SHARD_PREFIX}K/N ...' line that `cdpr workspace --shard K/N` writes"
        ))
    })?;
    read(&mut reader, &mut line)?;
    if line.trim_end_matches(['\n', '\r']) != CSV_HEADER {
        return Err(CliError::input(format!(
            "'{shown}': the second line is not the workspace CSV header"
        )));
    }
    Ok(Part {
        path: path.to_path_buf(),
        info,
        reader,
    })
}

/// Checks that `parts` are shards 1..N of one run, each once with its own range; returns them in
/// shard order.
fn check_parts(mut parts: Vec<Part>) -> Result<Vec<Part>, CliError> {
    let first = &parts[0];
    let (n, total, name) = (
        first.info.n,
        first.info.total,
        first.path.display().to_string(),
    );
    for p in &parts[1..] {
        let shown = p.path.display();
        if p.info.n != n || p.info.total != total {
            return Err(CliError::input(format!(
                "'{shown}' is shard {}/{} of {} points, '{name}' is one of {n} shards of {total} points: the parts come from different runs",
                p.info.k, p.info.n, p.info.total
            )));
        }
        if p.info.settings != first.info.settings {
            return Err(CliError::input(format!(
                "'{shown}' was made with other settings than '{name}': {}; merge shards of one run only",
                difference(&first.info.settings, &p.info.settings)
            )));
        }
    }
    parts.sort_by_key(|p| p.info.k);
    for w in parts.windows(2) {
        if w[0].info.k == w[1].info.k {
            return Err(CliError::input(format!(
                "shard {}/{n} is given twice: '{}' and '{}'",
                w[0].info.k,
                w[0].path.display(),
                w[1].path.display()
            )));
        }
    }
    let missing: Vec<String> = (1..=n)
        .filter(|k| parts.binary_search_by_key(k, |p| p.info.k).is_err())
        .map(|k| k.to_string())
        .collect();
    if !missing.is_empty() {
        return Err(CliError::input(format!(
            "shard{} {} of {n} {} missing: run `cdpr workspace --shard K/{n}` for {} and merge all {n}",
            if missing.len() > 1 { "s" } else { "" },
            missing.join(", "),
            if missing.len() > 1 { "are" } else { "is" },
            if missing.len() > 1 { "them" } else { "it" },
        )));
    }
    for p in &parts {
        let want = shard_range(total, p.info.k, n)?;
        if (p.info.start, p.info.stop) != (want.start, want.end) {
            return Err(CliError::input(format!(
                "'{}' says shard {}/{n} covers points {}..{}, but that shard is {}..{}: the file was edited or comes from another version",
                p.path.display(),
                p.info.k,
                p.info.start,
                p.info.stop,
                want.start,
                want.end
            )));
        }
    }
    Ok(parts)
}

/// The grid of a run, from its settings line: where each flat index's point lies.
struct RowGrid {
    lo: [f64; 3],
    step: [f64; 3],
    counts: [usize; 3],
}

impl RowGrid {
    fn from_settings(settings: &Value) -> Option<Self> {
        let g = settings.get("grid")?;
        let three = |key: &str| -> Option<[f64; 3]> {
            let v = g.get(key)?.as_array()?;
            Some([
                v.first()?.as_f64()?,
                v.get(1)?.as_f64()?,
                v.get(2)?.as_f64()?,
            ])
        };
        let (lo, hi) = (three("lo")?, three("hi")?);
        let c = g.get("counts")?.as_array()?;
        let counts = [
            c.first()?.as_u64()? as usize,
            c.get(1)?.as_u64()? as usize,
            c.get(2)?.as_u64()? as usize,
        ];
        if counts.contains(&0) {
            return None;
        }
        let step = [0, 1, 2].map(|k| (hi[k] - lo[k]) / counts[k] as f64);
        Some(Self { lo, step, counts })
    }

    /// The point of flat index `i` (x fastest), as `core::workspace::WorkspaceGrid::point`.
    fn point(&self, i: usize) -> [f64; 3] {
        let [nx, ny, _] = self.counts;
        let idx = [i % nx, (i / nx) % ny, i / (nx * ny)];
        [0, 1, 2].map(|k| self.lo[k] + (idx[k] as f64 + 0.5) * self.step[k])
    }
}

/// What is wrong with a row of a part.
#[derive(Debug, thiserror::Error)]
enum RowProblem {
    #[error("{name} has {len} characters")]
    TooLong { name: &'static str, len: usize },
    #[error("{name} '{text}' is not a finite number")]
    NotFinite { name: &'static str, text: String },
    #[error("{0} is empty")]
    Empty(&'static str),
    #[error("{axis} = {value} is not grid point {index}'s {axis} = {want:.6} (rows out of order, or edited)")]
    OffGrid {
        axis: &'static str,
        value: f64,
        index: usize,
        want: f64,
    },
    #[error("{name} '{text}' is not 0 or 1")]
    NotAFlag { name: &'static str, text: String },
}

/// Checks one row: its position is grid point `index` (to the 6 decimals written), the flags are
/// 0 or 1, the margin and the cable distance empty or finite numbers of sane length.
fn check_row(fields: &[&str], grid: &RowGrid, index: usize) -> Result<(), RowProblem> {
    let number = |k: usize, name: &'static str| -> Result<Option<f64>, RowProblem> {
        let t = fields[k];
        if t.is_empty() {
            return Ok(None);
        }
        if t.len() > 32 {
            return Err(RowProblem::TooLong { name, len: t.len() });
        }
        match t.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(Some(v)),
            _ => Err(RowProblem::NotFinite {
                name,
                text: t.to_string(),
            }),
        }
    };
    let want = grid.point(index);
    for (k, axis) in ["x", "y", "z"].into_iter().enumerate() {
        let v = number(k, axis)?.ok_or(RowProblem::Empty(axis))?;
        if (v - want[k]).abs() > 1e-6 * (1.0 + want[k].abs()) {
            return Err(RowProblem::OffGrid {
                axis,
                value: v,
                index,
                want: want[k],
            });
        }
    }
    for (k, name) in [
        (3, "inside_frame"),
        (4, "feasible"),
        (6, "wrench_closure"),
        (8, "interference"),
        (9, "collision"),
    ] {
        if fields[k] != "0" && fields[k] != "1" {
            return Err(RowProblem::NotAFlag {
                name,
                text: fields[k].to_string(),
            });
        }
    }
    number(5, "margin_n")?;
    number(7, "min_cable_distance_m")?;
    Ok(())
}

/// Runs `cdpr workspace-merge`.
pub fn run(a: &WorkspaceMergeArgs) -> CliResult {
    let out = check_output("--out", &a.out, &["csv"]).map_err(CliError::input)?;
    if let Some(p) = a.parts.iter().find(|p| same_file(p, &out)) {
        return Err(CliError::input(format!(
            "--out '{}' is also one of the parts; write the merged file elsewhere",
            p.display()
        )));
    }
    let parts = check_parts(
        a.parts
            .iter()
            .map(|p| open_part(p))
            .collect::<Result<_, _>>()?,
    )?;
    let (atomic, mut w) = AtomicFile::create(&out).map_err(CliError::input)?;
    let io =
        |e: std::io::Error| CliError::internal(format!("cannot write '{}': {e}", out.display()));
    writeln!(w, "{CSV_HEADER}").map_err(io)?;
    let grid = RowGrid::from_settings(&parts[0].info.settings).ok_or_else(|| {
        CliError::input(format!(
            "'{}': the settings line has no grid (lo, hi, counts); it is not a part `cdpr workspace --shard` wrote",
            parts[0].path.display()
        ))
    })?;
    let (mut rows_total, mut feasible) = (0usize, 0usize);
    let mut line = String::new();
    for mut p in parts {
        let shown = p.path.display().to_string();
        let want = p.info.stop - p.info.start;
        let mut rows = 0usize;
        loop {
            line.clear();
            let got = p
                .reader
                .read_line(&mut line)
                .map_err(|e| CliError::input(format!("cannot read '{shown}': {e}")))?;
            if got == 0 {
                break;
            }
            let fields: Vec<&str> = line.trim_end_matches('\n').split(',').collect();
            if !line.ends_with('\n') || fields.len() != CSV_HEADER.split(',').count() {
                return Err(CliError::input(format!(
                    "'{shown}', row {}: not a complete workspace CSV row (a truncated or edited file?)",
                    rows + 1
                )));
            }
            check_row(&fields, &grid, p.info.start + rows).map_err(|why| {
                CliError::input(format!(
                    "'{shown}', row {}: {why} (an edited file?)",
                    rows + 1
                ))
            })?;
            feasible += usize::from(fields[4] == "1");
            rows += 1;
            w.write_all(line.as_bytes()).map_err(io)?;
        }
        if rows != want {
            return Err(CliError::input(format!(
                "'{shown}' has {rows} rows, shard {}/{} has {want} points: the part is incomplete; run it again",
                p.info.k, p.info.n
            )));
        }
        rows_total += rows;
    }
    atomic.commit(w).map_err(CliError::internal)?;
    crate::outln!(
        "merged {} shards: {rows_total} points, {feasible} feasible ({:.1} %); wrote {}",
        a.parts.len(),
        100.0 * feasible as f64 / rows_total.max(1) as f64,
        a.out.display()
    );
    Ok(())
}
