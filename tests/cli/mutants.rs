//! Mutated input files through the command line (#23): a sample of the mutants the core's
//! mutation tests read in-process, here through the binary as a user runs it. For every file
//! format: exit 0, or exit 2 with one line on stderr (never a panic, an abort or a backtrace), and
//! nothing left in the folder but the inputs and the finished output (no temporary).

use std::path::Path;

use super::{Command, Output};
use crate::mutate::{mutate, Rng, Syntax};

/// Mutants a format through the binary (the core's tests read 1,000 or more in-process).
const RUNS: usize = 100;

fn run_in(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_cdpr"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("the cdpr binary runs")
}

/// Exit 0, or 2 with one line; only `keep` (and `out`, when it succeeded) in `dir` afterwards.
fn judge(what: &str, k: usize, o: &Output, dir: &Path, keep: &[&str], text: &str) {
    let err = String::from_utf8_lossy(&o.stderr);
    match o.status.code() {
        Some(0) => {}
        Some(2) => assert!(
            err.trim_end().lines().count() == 1 && err.starts_with("error: "),
            "{what} mutant {k}: not one error line: {err}\n{text}"
        ),
        other => panic!("{what} mutant {k}: exit {other:?}: {err}\n{text}"),
    }
    assert!(!err.contains("panicked"), "{what} mutant {k}: {err}");
    for e in std::fs::read_dir(dir).expect("dir").flatten() {
        let name = e.file_name().to_string_lossy().to_string();
        assert!(
            keep.contains(&name.as_str()) || (o.status.success() && name.starts_with("out.")),
            "{what} mutant {k} left {name}"
        );
    }
    let _ = std::fs::remove_file(dir.join("out.csv"));
    let _ = std::fs::remove_file(dir.join("out.json"));
}

/// Writes `count` mutants of `base` as `file` in a fresh folder and runs `args` on each.
fn through_the_binary(
    what: &str,
    seed: u64,
    base: &str,
    file: &str,
    syntax: Syntax,
    args: &[&str],
) {
    let dir = tempfile::tempdir().expect("tempdir");
    let mut rng = Rng(seed);
    for k in 0..RUNS {
        let text = mutate(base, &mut rng, syntax);
        std::fs::write(dir.path().join(file), &text).expect("written");
        let o = run_in(dir.path(), args);
        judge(what, k, &o, dir.path(), &[file], &text);
    }
}

#[test]
fn mutated_robot_files_exit_0_or_2_with_one_line() {
    through_the_binary(
        "robot",
        31,
        include_str!("../../assets/robots/cogiro.toml"),
        "m.toml",
        Syntax::Plain { sep: ", " },
        &["solve", "--robot", "m.toml", "--cable-model", "catenary"],
    );
}

#[test]
fn mutated_task_files_exit_0_or_2_with_one_line() {
    let base = include_str!("../../assets/tasks/pick_place.toml")
        .replace("grid = 1000", "grid = 60")
        .replace("dt = 0.001", "dt = 0.05");
    through_the_binary(
        "task",
        32,
        &base,
        "m.toml",
        Syntax::Plain { sep: ", " },
        &["trajectory", "--task", "m.toml", "--out", "out.csv"],
    );
}

#[test]
fn mutated_obstacle_files_exit_0_or_2_with_one_line() {
    through_the_binary(
        "obstacles",
        33,
        include_str!("../../assets/rooms/warehouse.toml"),
        "m.toml",
        Syntax::Plain { sep: ", " },
        &[
            "solve",
            "--position",
            "0,0,1.6",
            "--obstacles",
            "m.toml",
            "--json",
        ],
    );
}

#[test]
fn mutated_meshes_exit_0_or_2_with_one_line() {
    let dir = tempfile::tempdir().expect("tempdir");
    std::fs::write(
        dir.path().join("room.toml"),
        "[[obstacle]]\nmesh = \"m.obj\"\nposition = [1.5, -1.5, 0.0]\n",
    )
    .expect("written");
    let base = include_str!("../../assets/rooms/tank.obj");
    let mut rng = Rng(34);
    for k in 0..RUNS {
        let text = mutate(base, &mut rng, Syntax::Plain { sep: " " });
        std::fs::write(dir.path().join("m.obj"), &text).expect("written");
        let o = run_in(
            dir.path(),
            &[
                "solve",
                "--position",
                "1.5,-1.5,1.0",
                "--obstacles",
                "room.toml",
            ],
        );
        judge("mesh", k, &o, dir.path(), &["room.toml", "m.obj"], &text);
    }
}

#[test]
fn mutated_caspr_files_exit_0_or_2_with_one_line() {
    // The cables file mutated beside its bodies file, and the bodies beside its cables file.
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("python/examples/data");
    let read = |f: &str| std::fs::read_to_string(data.join(f)).expect("the CASPR example");
    let (cables, bodies) = (read("IPAnema_2_cables.xml"), read("IPAnema_2_bodies.xml"));
    for (seed, mutated, other, other_text) in [
        (35, "IPAnema_2_cables.xml", "IPAnema_2_bodies.xml", &bodies),
        (36, "IPAnema_2_bodies.xml", "IPAnema_2_cables.xml", &cables),
    ] {
        let dir = tempfile::tempdir().expect("tempdir");
        std::fs::write(dir.path().join(other), other_text).expect("written");
        let base = if seed == 35 { &cables } else { &bodies };
        let mut rng = Rng(seed);
        for k in 0..RUNS / 2 {
            let text = mutate(base, &mut rng, Syntax::Xml);
            std::fs::write(dir.path().join(mutated), &text).expect("written");
            let o = run_in(
                dir.path(),
                &["solve", "--robot", "IPAnema_2_cables.xml", "--json"],
            );
            judge("caspr", k, &o, dir.path(), &[mutated, other], &text);
        }
    }
}
