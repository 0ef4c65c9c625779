//! Tests of the `cdpr` command line: text and JSON output, and one clear error line with exit
//! status 2 for each class of bad input. One module a subcommand (or a concern across them);
//! the helpers are here.

mod cable;
mod input;
mod mutants;
#[path = "../common/mutate.rs"]
mod mutate;
mod room;
mod simulate;
mod solve;
mod trajectory;
mod workspace;

pub(crate) use std::process::{Command, Output};

pub(crate) use serde_json::Value;

fn cdpr(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_cdpr"))
        .args(args)
        .output()
        .expect("the cdpr binary runs")
}

fn json(args: &[&str]) -> Value {
    let out = cdpr(args);
    assert!(
        out.status.success(),
        "{args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("valid JSON")
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("array")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect()
}

/// Runs a command that must fail with exit status 2 and one line on stderr mentioning `needle`.
fn bad_input(args: &[&str], needle: &str) {
    let out = cdpr(args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    assert!(!err.contains("panicked"), "{args:?} panicked: {err}");
    assert!(!err.contains("RUST_BACKTRACE"), "{args:?}: {err}");
    assert!(
        err.contains(needle),
        "{args:?}: expected '{needle}' in: {err}"
    );
    assert_eq!(
        err.trim_end().lines().count(),
        1,
        "{args:?}: more than one line: {err}"
    );
}

const SEED: &[&str] = &["--position", "0,0,1", "--wrench", "0,0,-1470,0,0,0"];

fn solve_json(extra: &[&str]) -> Value {
    let mut args = vec!["solve", "--json"];
    args.extend_from_slice(extra);
    json(&args)
}

fn workspace_summary(extra: &[&str]) -> Value {
    let dir = tempfile::tempdir().expect("dir");
    let out = dir.path().join("w.csv");
    let mut args = vec!["workspace", "--json", "--out", out.to_str().expect("utf-8")];
    args.extend_from_slice(extra);
    json(&args)
}

/// The closed-form inextensible catenary between equal heights: 2 (H/w) sinh(w h / 2H) = L.
fn closed_form_horizontal_force(w: f64, span: f64, l0: f64) -> f64 {
    let (mut lo, mut hi) = (1e-6_f64, 1e9_f64);
    for _ in 0..300 {
        let mid = (lo * hi).sqrt();
        if 2.0 * mid / w * (w * span / (2.0 * mid)).sinh() > l0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    (lo * hi).sqrt()
}

const PICK_PLACE: &str = "assets/tasks/pick_place.toml";

/// Writes a workspace CSV with `args` to `dir/name` and returns its bytes.
fn workspace_csv(dir: &std::path::Path, name: &str, args: &[&str]) -> Vec<u8> {
    let path = dir.join(name);
    let p = path.to_string_lossy().to_string();
    let mut all = vec!["workspace", "--out", p.as_str()];
    all.extend_from_slice(args);
    let out = cdpr(&all);
    assert!(
        out.status.success(),
        "{all:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    std::fs::read(&path).expect("written")
}
