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

/// Writes the document `head` (a report whose `samples` array is empty) pretty, with the `n`
/// values `sample(k)` streamed into its `samples` key one at a time, and a final newline: the same
/// text as the whole document pretty-printed, without holding it (a long motion's document is
/// ~6 KB a sample as a JSON tree). Keys stay sorted: `head`'s are, and so are each sample's.
pub fn write_streamed<W: std::io::Write>(
    w: &mut W,
    head: &Value,
    n: usize,
    sample: impl Fn(usize) -> Option<Value>,
) -> std::io::Result<()> {
    let text = serde_json::to_string_pretty(head).map_err(std::io::Error::other)?;
    const KEY: &str = "\n  \"samples\": []";
    let Some(at) = text.find(KEY).filter(|_| n > 0) else {
        return writeln!(w, "{text}");
    };
    w.write_all(&text.as_bytes()[..at])?;
    w.write_all(b"\n  \"samples\": [")?;
    for k in 0..n {
        let Some(v) = sample(k) else { break };
        let one = serde_json::to_string_pretty(&v).map_err(std::io::Error::other)?;
        w.write_all(if k == 0 { b"\n" } else { b",\n" })?;
        for (j, line) in one.lines().enumerate() {
            if j > 0 {
                w.write_all(b"\n")?;
            }
            w.write_all(b"    ")?;
            w.write_all(line.as_bytes())?;
        }
    }
    w.write_all(b"\n  ]")?;
    w.write_all(&text.as_bytes()[at + KEY.len()..])?;
    writeln!(w)
}

/// [`write_streamed`] to stdout (a closed pipe ends it quietly, as [`outln!`] does).
pub fn print_streamed(head: &Value, n: usize, sample: impl Fn(usize) -> Option<Value>) {
    let mut out = std::io::BufWriter::new(std::io::stdout().lock());
    let r = write_streamed(&mut out, head, n, sample);
    note_write(r.and_then(|()| std::io::Write::flush(&mut out)));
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

#[cfg(test)]
mod streamed_tests {
    use super::*;

    /// The streamed document is, byte for byte, the whole one pretty-printed: samples in the
    /// middle of the keys, nested values, none at all, and one.
    #[test]
    fn a_streamed_document_is_the_whole_one() {
        let sample = |k: usize| {
            serde_json::json!({ "t": k as f64 * 0.5, "lengths": [1.0, 2.5], "status": "feasible",
                "nested": { "b": [], "a": null } })
        };
        for n in [0usize, 1, 3] {
            let whole = serde_json::json!({
                "duration": 1.5, "samples": (0..n).map(sample).collect::<Vec<_>>(),
                "segments": [{ "from": [0, 0, 1] }], "a_first": true,
            });
            let mut head = whole.clone();
            head["samples"] = serde_json::json!([]);
            let mut out = Vec::new();
            write_streamed(&mut out, &head, n, |k| (k < n).then(|| sample(k))).expect("writes");
            let want = serde_json::to_string_pretty(&whole).expect("json") + "\n";
            assert_eq!(String::from_utf8(out).expect("utf-8"), want, "n = {n}");
        }
    }
}
