//! Shared printing: JSON numbers (infinity as `null`) and aligned text tables.

use serde_json::Value;

/// `println!` that never panics: a closed pipe (`cdpr solve | head`) ends the output quietly, any
/// other failed write (a full disk, `> /dev/full`) is recorded and turns the exit status into 1
/// with one line on stderr ([`stdout_error`], checked by [`super::main`]).
#[macro_export]
#[doc(hidden)]
macro_rules! outln {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let r = writeln!(std::io::stdout().lock(), $($arg)*);
        $crate::cli::output::note_write(r);
    }};
}

static STDOUT_ERROR: std::sync::Mutex<Option<String>> = std::sync::Mutex::new(None);

/// Records the first failed write to stdout that is not a closed pipe.
#[doc(hidden)]
pub fn note_write(result: std::io::Result<()>) {
    if let Err(e) = result {
        if e.kind() != std::io::ErrorKind::BrokenPipe {
            if let Ok(mut slot) = STDOUT_ERROR.lock() {
                slot.get_or_insert_with(|| e.to_string());
            }
        }
    }
}

/// Flushes stdout and returns the first write error, if any (a closed pipe is not one).
pub fn stdout_error() -> Option<String> {
    use std::io::Write as _;
    note_write(std::io::stdout().lock().flush());
    STDOUT_ERROR.lock().ok().and_then(|s| s.clone())
}

/// A number for JSON: finite values as numbers, infinities and NaN as `null`.
pub fn num(x: f64) -> Value {
    serde_json::Number::from_f64(x).map_or(Value::Null, Value::Number)
}

/// A list of numbers for JSON.
pub fn nums(xs: &[f64]) -> Value {
    nums_of(xs.iter().copied())
}

/// A list of numbers for JSON, from any iterator of them (a matrix row, say).
pub fn nums_of(xs: impl IntoIterator<Item = f64>) -> Value {
    Value::Array(xs.into_iter().map(num).collect())
}

/// A typed report as a JSON value: its keys in sorted order (`serde_json`'s map), every number
/// that is not finite as `null`.
pub fn to_json(report: &impl serde::Serialize) -> Value {
    serde_json::to_value(report).unwrap_or_else(|e| serde_json::json!({ "error": e.to_string() }))
}

/// Prints a JSON value, pretty.
pub fn print_json(v: &Value) {
    crate::outln!(
        "{}",
        serde_json::to_string_pretty(v).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
    );
}

/// Formats a number for a table, with `inf` spelled out.
pub fn fmt_num(x: f64, decimals: usize) -> String {
    if x.is_infinite() {
        if x > 0.0 {
            "inf".into()
        } else {
            "-inf".into()
        }
    } else {
        format!("{x:.decimals$}")
    }
}

/// `x` with `decimals` decimals, without a minus sign on a value that rounds to zero.
pub fn fixed(x: f64, decimals: usize) -> String {
    let half_ulp = 0.5 * 10f64.powi(-(decimals as i32));
    let x = if x.abs() < half_ulp { 0.0 } else { x };
    format!("{x:.decimals$}")
}

/// `fixed` for each entry, joined by ", ".
pub fn fixed_list(xs: &[f64], decimals: usize) -> String {
    xs.iter()
        .map(|&x| fixed(x, decimals))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Prints rows as a table with right-aligned columns under `header`.
pub fn print_table(header: &[&str], rows: &[Vec<String>]) {
    print_table_aligned(header, rows, &[]);
}

/// Like [`print_table`], with the columns whose index is in `left` aligned to the left.
pub fn print_table_aligned(header: &[&str], rows: &[Vec<String>], left: &[usize]) {
    let mut widths: Vec<usize> = header.iter().map(|h| h.chars().count()).collect();
    for row in rows {
        for (w, cell) in widths.iter_mut().zip(row) {
            *w = (*w).max(cell.chars().count());
        }
    }
    let line = |cells: Vec<String>| {
        cells
            .iter()
            .zip(&widths)
            .enumerate()
            .map(|(k, (c, w))| {
                if left.contains(&k) {
                    format!("{c:<w$}")
                } else {
                    format!("{c:>w$}")
                }
            })
            .collect::<Vec<_>>()
            .join("  ")
            .trim_end()
            .to_string()
    };
    crate::outln!("{}", line(header.iter().map(|h| h.to_string()).collect()));
    for row in rows {
        crate::outln!("{}", line(row.clone()));
    }
}
