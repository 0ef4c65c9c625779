//! Seeded mutation of input files, shared by the core's and the viewer's tests (each includes
//! this file as a module). [`mutate`] changes a file's text one way (a byte flipped, a line
//! deleted, duplicated or swapped, a number made extreme or non-finite, a vector one value too
//! long or too short; for XML also elements nested thousands deep); [`run_mutants`] reads
//! `count` mutants and checks the property every reader must have: a value that the solvers can
//! use (the caller's `exercise` uses it and asserts what it returns) or a one-line error, never a
//! panic; [`with_deadline`] guards the whole run against a hang.

// Each test binary that includes this file uses part of it.
#![allow(dead_code)]

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::mpsc;
use std::time::Duration;

/// SplitMix64: small, seeded, reproducible.
pub struct Rng(pub u64);

impl Rng {
    pub fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    pub fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

const EXTREMES: &[&str] = &[
    "1e155",
    "-1e155",
    "1e308",
    "-1.7976931348623157e308",
    "1e-320",
    "0",
    "-0.0",
    "nan",
    "inf",
    "-inf",
    "NaN",
    "1e10",
    "-1e4",
    "99999999999999999999",
    "-1",
    "3.5e",
    "0x10",
    "",
];

/// Byte offsets of the numbers in `text` (a digit run with its sign, dot and exponent).
fn numbers(text: &str) -> Vec<(usize, usize)> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let starts =
            b[i].is_ascii_digit() || (b[i] == b'-' && i + 1 < b.len() && b[i + 1].is_ascii_digit());
        if starts && (i == 0 || !(b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_')) {
            let s = i;
            i += 1;
            while i < b.len() && (b[i].is_ascii_digit() || b".eE-+".contains(&b[i])) {
                i += 1;
            }
            out.push((s, i));
        } else {
            i += 1;
        }
    }
    out
}

/// The file's syntax, for the mutations that only make sense in one.
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum Syntax {
    /// TOML (lists `[1, 2]`), JSON, OBJ and STL text: lists separated by `sep`.
    Plain { sep: &'static str },
    /// XML: lists separated by spaces, and one mutation in ten nests elements deep.
    Xml,
}

/// One mutation of `text`, chosen by `rng`.
pub fn mutate(text: &str, rng: &mut Rng, syntax: Syntax) -> String {
    let sep = match syntax {
        Syntax::Plain { sep } => sep,
        Syntax::Xml => " ",
    };
    let lines: Vec<&str> = text.lines().collect();
    if syntax == Syntax::Xml && rng.below(10) == 0 {
        // Elements nested around a line: a few levels (valid), just past the bound, or far
        // past it (a recursive parser's stack overflow, #23 item 1).
        let depth = [3, 255, 257, 5_000, 40_000][rng.below(5)];
        let k = rng.below(lines.len());
        let mut v: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
        v.insert(k, "<n>".repeat(depth));
        if rng.below(2) == 0 {
            v.insert(k + 1, "</n>".repeat(depth));
        }
        return v.join("\n");
    }
    match rng.below(8) {
        0 => {
            // A byte flipped to a character that matters to the parsers, or any byte.
            let mut bytes = text.as_bytes().to_vec();
            let k = rng.below(bytes.len());
            const SPECIAL: &[u8] = b"0123456789-+.eE,[]{}<>=\"'/ \n#!&;x";
            bytes[k] = if rng.below(4) == 0 {
                rng.next() as u8
            } else {
                SPECIAL[rng.below(SPECIAL.len())]
            };
            String::from_utf8_lossy(&bytes).into_owned()
        }
        1 => {
            let k = rng.below(lines.len());
            let mut v = lines.clone();
            v.remove(k);
            v.join("\n")
        }
        2 => {
            let k = rng.below(lines.len());
            let mut v = lines.clone();
            v.insert(k, lines[k]);
            v.join("\n")
        }
        3 => {
            let (a, b) = (rng.below(lines.len()), rng.below(lines.len()));
            let mut v = lines.clone();
            v.swap(a, b);
            v.join("\n")
        }
        4 | 5 => {
            // A number replaced by an extreme or non-finite one.
            let nums = numbers(text);
            if nums.is_empty() {
                return text.to_string();
            }
            let (s, e) = nums[rng.below(nums.len())];
            format!(
                "{}{}{}",
                &text[..s],
                EXTREMES[rng.below(EXTREMES.len())],
                &text[e..]
            )
        }
        6 => {
            // A vector one value too long: a number repeated after itself.
            let nums = numbers(text);
            if nums.is_empty() {
                return text.to_string();
            }
            let (s, e) = nums[rng.below(nums.len())];
            format!("{}{sep}{}", &text[..e], &text[s..])
        }
        _ => {
            // A vector one value too short: a number and its separator removed.
            let nums = numbers(text);
            if nums.is_empty() {
                return text.to_string();
            }
            let (s, e) = nums[rng.below(nums.len())];
            let rest = &text[e..];
            let rest = rest
                .strip_prefix(sep)
                .or_else(|| rest.strip_prefix(&format!("{sep} ")))
                .unwrap_or(rest);
            format!("{}{}", &text[..s], rest)
        }
    }
}

/// What the mutants did: values that were also used, and errors.
#[derive(Default, Debug)]
pub struct Tally {
    pub valid: usize,
    pub errors: usize,
}

impl Tally {
    /// Asserts that the mix exercised both outcomes, at least `valid` and `errors` of each.
    pub fn assert_both(&self, name: &str, valid: usize, errors: usize) {
        assert!(
            self.valid >= valid && self.errors >= errors,
            "{name}: {} valid, {} errors (wanted at least {valid} and {errors})",
            self.valid,
            self.errors
        );
    }
}

/// Reads `count` mutants: `make` builds one (its text, or whatever the reader takes), `read`
/// reads it, `exercise` uses each value read (and asserts on what the solvers return). An error
/// must be one non-empty line; a panic anywhere fails with the mutant's number, seed and text.
pub fn run_mutants<I: std::fmt::Debug, T, E: std::fmt::Display>(
    name: &str,
    seed: u64,
    count: usize,
    make: impl Fn(&mut Rng) -> I,
    read: impl Fn(&I) -> Result<T, E>,
    exercise: impl Fn(&T),
) -> Tally {
    let mut rng = Rng(seed);
    let mut tally = Tally::default();
    for k in 0..count {
        let input = make(&mut rng);
        let outcome = catch_unwind(AssertUnwindSafe(|| match read(&input) {
            Ok(value) => {
                exercise(&value);
                None
            }
            Err(e) => Some(e.to_string()),
        }));
        let shown = || {
            let t = format!("{input:?}");
            t.chars().take(4000).collect::<String>()
        };
        match outcome {
            Ok(None) => tally.valid += 1,
            Ok(Some(message)) => {
                assert!(
                    !message.trim().is_empty() && !message.contains('\n'),
                    "{name} mutant {k}: the error is not one line: {message:?}\n{}",
                    shown()
                );
                tally.errors += 1;
            }
            Err(_) => panic!("{name} mutant {k} (seed {seed}) panicked on\n{}", shown()),
        }
    }
    tally
}

/// Runs `f` on another thread and fails if it takes longer than `limit` (a hang guard).
pub fn with_deadline<T: Send + 'static>(
    limit: Duration,
    f: impl FnOnce() -> T + Send + 'static,
) -> T {
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(catch_unwind(AssertUnwindSafe(f)));
    });
    match rx.recv_timeout(limit) {
        Ok(Ok(v)) => v,
        Ok(Err(p)) => std::panic::resume_unwind(p),
        Err(_) => panic!("mutation run did not finish within {limit:?}: a hang"),
    }
}
