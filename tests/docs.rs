//! Every command example in README.md and docs/*.md is run, and its output compared.
//!
//! An example is a fenced ```console block: `$ command` lines (a trailing `\` continues one),
//! each followed by its expected output. The command runs in bash, in a scratch folder where
//! `assets/` is the repository's and `cdpr` on the PATH is the binary under test, with stderr
//! merged into stdout (an error line is part of the output). In the expected output a line `...`
//! stands for any number of lines and `[..]` for any text within a line; trailing spaces are
//! ignored. A `$ cdpr` line outside a console block is an error: no example goes unrun.
//!
//! (trycmd, the ecosystem's tool for this, runs commands without a shell; the examples use pipes
//! such as `| tail -1` to show the line that matters, so this small runner keeps bash.)

use std::path::{Path, PathBuf};
use std::process::Command;

use regex::Regex;

/// One example: where it is, the command and the output it must give.
struct Example {
    at: String,
    command: String,
    expected: Vec<String>,
}

fn examples(path: &Path) -> Vec<Example> {
    let text = std::fs::read_to_string(path).expect("the doc reads");
    let name = path.display().to_string();
    let mut out = Vec::new();
    let mut in_console = false;
    let mut fence = false;
    let mut current: Option<Example> = None;
    let mut continued = false;
    for (k, line) in text.lines().enumerate() {
        let at = format!("{name}:{}", k + 1);
        if line.starts_with("```") {
            if fence {
                out.extend(current.take());
                fence = false;
                in_console = false;
            } else {
                fence = true;
                in_console = line.trim() == "```console";
            }
            continue;
        }
        if !in_console {
            assert!(
                !(line.starts_with("$ cdpr") || line.starts_with("$ for ")),
                "{at}: a command example outside a ```console block is never run: {line}"
            );
            continue;
        }
        if continued {
            let ex = current.as_mut().expect("a command");
            ex.command.push('\n');
            ex.command.push_str(line);
            continued = line.ends_with('\\');
            continue;
        }
        if let Some(cmd) = line.strip_prefix("$ ") {
            out.extend(current.take());
            current = Some(Example {
                at,
                command: cmd.to_string(),
                expected: Vec::new(),
            });
            continued = cmd.ends_with('\\');
        } else if let Some(ex) = current.as_mut() {
            ex.expected.push(line.trim_end().to_string());
        }
    }
    out
}

/// Whether `actual` matches `expected` (`...` lines, `[..]` within lines).
fn matches(expected: &[Regex], wild: &[bool], actual: &[String]) -> bool {
    match (expected.first(), actual.first()) {
        (None, _) => actual.is_empty(),
        (Some(_), _) if wild[0] => {
            (0..=actual.len()).any(|skip| matches(&expected[1..], &wild[1..], &actual[skip..]))
        }
        (Some(_), None) => false,
        (Some(re), Some(line)) => {
            re.is_match(line) && matches(&expected[1..], &wild[1..], &actual[1..])
        }
    }
}

fn pattern(line: &str) -> Regex {
    let parts: Vec<String> = line.split("[..]").map(regex::escape).collect();
    Regex::new(&format!("^{}$", parts.join(".*"))).expect("a pattern")
}

fn run_docs(files: &[PathBuf]) {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR"));
    let bin = Path::new(env!("CARGO_BIN_EXE_cdpr"))
        .parent()
        .expect("the binary's folder")
        .to_path_buf();
    let path = format!(
        "{}:{}",
        bin.display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let mut failures = Vec::new();
    let mut count = 0;
    for file in files {
        let scratch = tempfile::tempdir().expect("a scratch folder");
        std::os::unix::fs::symlink(repo.join("assets"), scratch.path().join("assets"))
            .expect("link assets");
        for ex in examples(file) {
            count += 1;
            let out = Command::new("bash")
                .arg("-c")
                .arg(format!("{{ {}\n}} 2>&1", ex.command))
                .current_dir(scratch.path())
                .env("PATH", &path)
                .output()
                .expect("bash runs");
            let actual: Vec<String> = String::from_utf8_lossy(&out.stdout)
                .lines()
                .map(|l| l.trim_end().to_string())
                .collect();
            // A blank line before the block's end is layout, not output.
            let mut expected = ex.expected.clone();
            while expected.last().is_some_and(|l| l.is_empty()) {
                expected.pop();
            }
            let ex = Example { expected, ..ex };
            let wild: Vec<bool> = ex.expected.iter().map(|l| l.trim() == "...").collect();
            let res: Vec<Regex> = ex.expected.iter().map(|l| pattern(l)).collect();
            if !matches(&res, &wild, &actual) {
                failures.push(format!(
                    "{}: $ {}\n--- expected\n{}\n--- got\n{}",
                    ex.at,
                    ex.command,
                    ex.expected.join("\n"),
                    actual.join("\n")
                ));
            }
        }
    }
    assert!(count > 0, "no examples found in {files:?}");
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

#[test]
fn the_readme_examples_run_as_shown() {
    run_docs(&[Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md")]);
}

#[test]
fn the_docs_examples_run_as_shown() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("docs/")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "md"))
        .collect();
    files.sort();
    run_docs(&files);
}

#[test]
fn the_matcher_takes_wildcards_and_refuses_a_difference() {
    let lines = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    let check = |expected: &[&str], actual: &[&str]| {
        let res: Vec<Regex> = expected.iter().map(|l| pattern(l)).collect();
        let wild: Vec<bool> = expected.iter().map(|l| *l == "...").collect();
        matches(&res, &wild, &lines(actual))
    };
    assert!(check(&["a", "...", "z"], &["a", "b", "c", "z"]));
    assert!(check(&["a", "...", "z"], &["a", "z"]));
    assert!(check(&["x [..] y"], &["x 1.5 y"]));
    assert!(!check(&["x [..] y"], &["x 1.5 z"]));
    assert!(!check(&["a", "b"], &["a", "b", "c"]));
    assert!(!check(&["3.14 (2.1)"], &["3.14 (2x1)"]));
}

/// The guide's Rust example is the core crate's documented example (which `cargo test` compiles
/// and runs as a doctest): every statement of the guide's ```rust block is one of the doctest's.
#[test]
fn the_guide_rust_example_is_the_tested_doctest() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let guide = std::fs::read_to_string(root.join("docs/guide.md")).expect("guide");
    let lib = std::fs::read_to_string(root.join("crates/core/src/lib.rs")).expect("lib.rs");
    let doctest: Vec<String> = lib
        .lines()
        .filter_map(|l| l.strip_prefix("//! "))
        .map(|l| l.split("//").next().unwrap_or("").trim().to_string())
        .collect();
    let block = guide
        .split("```rust\n")
        .nth(1)
        .and_then(|b| b.split("```").next())
        .expect("a ```rust block in the guide");
    let mut checked = 0;
    for line in block.lines() {
        let code = line.split("//").next().unwrap_or("").trim();
        if code.is_empty() {
            continue;
        }
        assert!(
            doctest.iter().any(|d| d == code),
            "the guide's `{code}` is not in the core crate's doctest"
        );
        checked += 1;
    }
    assert!(checked >= 5, "{checked} statements");
}
