//! Bad input of every kind: one line, exit status 2, nothing written; numbers written short; bounded files and counts.

use super::*;

#[test]
fn bad_input_gives_one_line_and_status_2() {
    bad_input(
        &["solve", "--position", "0,zero,1"],
        "'zero' (entry 2) is not a number",
    );
    bad_input(
        &["solve", "--position", "0,1"],
        "needs 3 comma-separated numbers",
    );
    bad_input(&["solve", "--position", "0,NaN,1"], "only finite numbers");
    bad_input(
        &["solve", "--robot", "nosuchrobot"],
        "no built-in robot and no file named",
    );
    bad_input(&["solve", "--method", "magic"], "unknown tension method");
    bad_input(&["solve", "--position", "9,0,1"], "outside the frame");
    bad_input(&["solve", "--wrench", "0,0,500,0,0,0"], "infeasible");
    bad_input(
        &["solve", "--tension-min", "10", "--tension-max", "5"],
        "tension limits",
    );
    bad_input(&["solve", "--quat", "0,0,0,0"], "zero norm");
    bad_input(
        &["fk", "--lengths", "1,2,3"],
        "needs 8 comma-separated numbers",
    );
    bad_input(
        &["grasp", "--robot", "ipanema2", "--object-mass", "1"],
        "has no gripper",
    );
    bad_input(
        &["grasp", "--object-mass", "-1"],
        "must be a number of kg from 0 to 1e6",
    );
    bad_input(
        &[
            "solve",
            "--robot",
            "ipanema2",
            "--gravity",
            "--tension-max",
            "inf",
            "--method",
            "barycentric",
        ],
        "unbounded",
    );
}

/// Parser errors are one line naming the flag, with --help for more; negative values work with
/// or without `=`.
#[test]
fn parser_errors_are_one_line_and_negatives_parse() {
    bad_input(&["solve", "--bogus"], "--bogus");
    bad_input(&["solve", "--bogus"], "cdpr solve --help for more");
    bad_input(&["solve", "--position"], "--position");
    bad_input(
        &["workspace", "--resolution", "x", "--out", "a.csv"],
        "--resolution",
    );
    bad_input(&["nosuchcommand"], "--help for more");
    // A missing required flag is named on the one line (clap lists it below its heading).
    bad_input(
        &["workspace", "--resolution", "8"],
        "required arguments were not provided: --out <FILE>",
    );
    bad_input(
        &["workspace", "--tilt", "-5", "--out", "a.csv"],
        "between 0 and 90",
    );
    bad_input(&["sweep", "--axis", "z", "--samples", "-3"], "--samples");
    for form in [&["--position=-1,0,1"][..], &["--position", "-1,0,1"][..]] {
        let v = solve_json(form);
        assert_eq!(floats(&v["position"]), vec![-1.0, 0.0, 1.0]);
    }
    let out = cdpr(&["solve", "--help"]);
    assert!(out.status.success());
    let help = String::from_utf8_lossy(&out.stdout);
    assert!(
        help.contains("--no-gravity") && help.contains("weight of platform and payload"),
        "{help}"
    );
}

/// Counts have documented maxima; a refusal says what the request would need.
#[test]
fn counts_are_bounded() {
    bad_input(
        &["sweep", "--axis", "z", "--samples", "4294967297"],
        "above the maximum 100000",
    );
    bad_input(
        &["sweep", "--axis", "z", "--samples", "4294967297"],
        "of memory",
    );
    bad_input(
        &[
            "workspace",
            "--tilt",
            "5",
            "--tilt-samples",
            "100000",
            "--out",
            "a.csv",
        ],
        "above the maximum 64",
    );
    bad_input(
        &["workspace", "--threads", "4294967297", "--out", "a.csv"],
        "above the maximum 256",
    );
    bad_input(
        &["workspace", "--threads", "0", "--out", "a.csv"],
        "at least 1",
    );
    for k in ["0", "1"] {
        bad_input(
            &[
                "workspace",
                "--tilt",
                "45",
                "--tilt-samples",
                k,
                "--out",
                "a.csv",
            ],
            "at least 2",
        );
    }
    bad_input(
        &["workspace", "--resolution", "2000", "--out", "a.csv"],
        "above the maximum 1024",
    );
    bad_input(
        &["workspace", "--step", "0.0001", "--out", "a.csv"],
        "at most 1024 per axis",
    );
}

/// Numbers whose products overflow are refused before use; a quaternion is scaled before it is
/// normalised; a 1e155 coordinate in a model is refused (it used to hang the SVD).
#[test]
fn overflowing_numbers_are_refused_or_scaled() {
    let big = solve_json(&["--quat", "1e308,1e308,1e308,1e308"]);
    let one = solve_json(&["--quat", "1,1,1,1"]);
    assert_eq!(big["quaternion"], one["quaternion"]);
    assert_eq!(big["tensions"], one["tensions"]);
    assert_eq!(big["rank"], 6);
    // A valid quaternion is normalised and printed with w >= 0.
    let q = solve_json(&["--quat", "-2,0,0,0"]);
    assert_eq!(floats(&q["quaternion"]), vec![1.0, 0.0, 0.0, 0.0]);
    let q = solve_json(&["--quat", "-0.9990482,0,0,-0.0436194"]);
    let qq = floats(&q["quaternion"]);
    assert!(qq[0] > 0.0 && (qq[3] - 0.0436194).abs() < 1e-6, "{qq:?}");
    assert!((floats(&q["rpy_deg"])[2] - 5.0).abs() < 1e-4);
    bad_input(
        &["solve", "--wrench=0,0,-1e200,0,0,0"],
        "outside the physical range",
    );
    bad_input(
        &["solve", "--twist", "1e300,0,0,0,0,0"],
        "outside the physical range",
    );
    bad_input(&["grasp", "--object-mass", "1e308"], "from 0 to 1e6");
    bad_input(
        &["grasp", "--object-mass", "1", "--object-com", "1e200,0,0"],
        "outside the physical range",
    );
    bad_input(
        &["solve", "--position", "1e155,0,1"],
        "outside the physical range",
    );
    bad_input(&["solve", "--tension-min=-1"], "cannot push");
    let dir = tempfile::tempdir().expect("dir");
    let seed = cdpr(&["robot", "show", "seed8", "--toml"]);
    let text = String::from_utf8_lossy(&seed.stdout).to_string();
    let huge = dir.path().join("huge.toml");
    std::fs::write(
        &huge,
        text.replacen("frame_point = [-3.5", "frame_point = [-1e155", 1),
    )
    .expect("write");
    bad_input(&["robot", "check", huge.to_str().expect("utf-8")], "±1e4 m");
    bad_input(
        &["solve", "--robot", huge.to_str().expect("utf-8")],
        "±1e4 m",
    );
    let long = dir.path().join("long.toml");
    std::fs::write(
        &long,
        text.replacen(
            "gravity = [0.0, 0.0, -9.8]",
            "gravity = [0.0, 0.0, -9.8, 5.0]",
            1,
        ),
    )
    .expect("write");
    bad_input(
        &["robot", "check", long.to_str().expect("utf-8")],
        "gravity: needs exactly 3 numbers, got 4",
    );
    bad_input(&["robot", "check", long.to_str().expect("utf-8")], "line ");
    let neg = dir.path().join("neg.toml");
    std::fs::write(
        &neg,
        text.replacen("tension_min = 0.0", "tension_min = -1.0", 1),
    )
    .expect("write");
    bad_input(
        &["robot", "check", neg.to_str().expect("utf-8")],
        "cannot push",
    );
}

/// stdout on a full device: exit status 1 and one line, never a panic or a silent 0.
#[test]
fn stdout_write_failures_exit_1() {
    if !std::path::Path::new("/dev/full").exists() {
        return;
    }
    for args in [
        &["solve", "--json"][..],
        &["solve"][..],
        &["robot", "show", "--toml"][..],
        &["robot", "list"][..],
    ] {
        let full = std::fs::File::create("/dev/full").expect("/dev/full");
        let out = Command::new(env!("CARGO_BIN_EXE_cdpr"))
            .args(args)
            .stdout(full)
            .output()
            .expect("runs");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        assert!(err.contains("cannot write to stdout"), "{err}");
    }
}

/// Every input file is read bounded (#23 items 1, 2): a device such as /dev/zero is refused at
/// once (it was read for ever), as is a folder; XML nested 20,000 levels deep is refused before
/// parsing (it overflowed the stack); a list flag takes a negative number after a space.
#[test]
fn input_files_are_regular_and_bounded_and_xml_nesting_is_limited() {
    for (args, says) in [
        (
            &["trajectory", "--task", "/dev/zero"][..],
            "task file '/dev/zero' is not a regular file",
        ),
        (
            &["solve", "--robot", "/dev/zero"][..],
            "robot file '/dev/zero' is not a regular file",
        ),
        (
            &["solve", "--obstacles", "/dev/zero"][..],
            "obstacles file '/dev/zero' is not a regular file",
        ),
        (
            &["solve", "--obstacles", "/tmp"][..],
            "is not a regular file",
        ),
        (
            &["workspace-merge", "/dev/zero", "--out", "/tmp/never.csv"][..],
            "'/dev/zero' is not a regular file",
        ),
    ] {
        bad_input(args, says);
    }
    let dir = tempfile::tempdir().expect("temp dir");
    let deep = dir.path().join("deep.wcrfx");
    let xml = format!(
        "<models>{}{}</models>",
        "<a>".repeat(20_000),
        "</a>".repeat(20_000)
    );
    std::fs::write(&deep, xml).expect("write");
    bad_input(
        &["robot", "check", deep.to_str().expect("utf-8")],
        "elements nest more than 256 levels deep",
    );
    // `--lengths -1,...` after a space is the flag's value, not an unknown argument.
    bad_input(
        &["fk", "--lengths", "-1,5,5,5,5,5,5,5"],
        "cable length 1 must be a positive number",
    );
    let out = cdpr(&["fk", "--lengths", "-1,5,5,5,5,5,5,5"]);
    assert!(!String::from_utf8_lossy(&out.stderr).contains("unexpected argument"));
}

/// Huge files of every format are refused before they are read (#23: "CASPR and WireX with
/// deep nesting and huge files", and every other input): sparse files one byte past 64 MiB.
#[test]
fn input_files_past_64_mib_are_refused_in_every_format() {
    let dir = tempfile::tempdir().expect("temp dir");
    let huge = |name: &str| {
        let path = dir.path().join(name);
        let f = std::fs::File::create(&path).expect("create");
        f.set_len((64 << 20) + 1).expect("a sparse file");
        path.to_str().expect("utf-8").to_string()
    };
    let mesh_room = dir.path().join("room.toml");
    std::fs::write(&mesh_room, "[[obstacle]]\nmesh = \"huge.stl\"\n").expect("write");
    let _ = huge("huge.stl");
    let says = "bytes, more than the 64 MiB an input file may have";
    for args in [
        vec!["solve".to_string(), "--robot".into(), huge("r.toml")],
        vec!["robot".into(), "check".into(), huge("r.wcrfx")],
        vec!["robot".into(), "check".into(), huge("r_cables.xml")],
        vec!["trajectory".into(), "--task".into(), huge("t.toml")],
        vec!["solve".into(), "--obstacles".into(), huge("o.toml")],
        vec![
            "solve".into(),
            "--obstacles".into(),
            mesh_room.to_str().expect("utf-8").into(),
        ],
        vec!["view".into(), "--scene".into(), huge("s.toml")],
    ] {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        bad_input(&args, says);
    }
}

/// Huge numbers in messages are short (#23 item 10): 1e300, not three hundred digits.
#[test]
fn huge_numbers_in_errors_are_written_short() {
    for (args, says) in [
        (
            &[
                "trajectory",
                "--via",
                "0,0,1",
                "--via",
                "1,0,1",
                "--duration",
                "1e300",
            ][..],
            "1e300 s at a step of 0.001 s",
        ),
        (
            &["simulate", "--hold", "--stiffness", "1e300"][..],
            "--stiffness: 1e300 is outside 1e0..1e12",
        ),
        (
            &["simulate", "--hold", "--duration", "1e300"][..],
            "--duration: 1e300 is outside",
        ),
        (
            &[
                "snapshot",
                "--task",
                PICK_PLACE,
                "--at",
                "1e300",
                "--out",
                "never.png",
            ][..],
            "--at 1e300: the trajectory runs from 0 to 3.525 s",
        ),
    ] {
        bad_input(args, says);
        let err = String::from_utf8_lossy(&cdpr(args).stderr).to_string();
        assert!(err.len() < 200, "{err}");
    }
}

/// `--at -0` is the start, written as 0 (#23 item 10); `view` checks its files before the
/// display, so a bad scene or task is the error reported on a machine without one.
#[test]
fn minus_zero_and_bad_files_before_the_display() {
    let dir = tempfile::tempdir().expect("temp dir");
    let png = dir.path().join("start.png");
    let out = cdpr(&[
        "snapshot",
        "--task",
        PICK_PLACE,
        "--at",
        "-0",
        "--size",
        "160x100",
        "--out",
        png.to_str().expect("utf-8"),
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{text}");
    assert!(text.contains("t = 0.000 s of 3.525 s"), "{text}");
    let bad = dir.path().join("bad.toml");
    std::fs::write(&bad, "garbage").expect("write");
    for flag in ["--scene", "--task"] {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_cdpr"))
            .args(["view", flag, bad.to_str().expect("utf-8")])
            .env_remove("DISPLAY")
            .env_remove("WAYLAND_DISPLAY")
            .output()
            .expect("runs");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(
            err.contains("bad.toml") && !err.contains("no display"),
            "{flag}: {err}"
        );
    }
}

/// Fixed-length lists are exactly that long in every file (#23 item 7): a task via with four
/// position entries, a string in one, five rpy entries; an obstacle centre with four; a robot's
/// pulley axis with four. One line, exit 2.
#[test]
fn every_file_refuses_lists_of_the_wrong_length() {
    let dir = tempfile::tempdir().expect("temp dir");
    let write = |name: &str, text: &str| {
        let f = dir.path().join(name);
        std::fs::write(&f, text).expect("write");
        f.to_str().expect("utf-8").to_string()
    };
    let two = "[[via]]\nposition = [1.0, 0.0, 1.0]\n";
    for (text, needle) in [
        (
            "[[via]]\nposition = [0, 0, 1, 99]\n",
            "needs exactly 3 numbers, got 4",
        ),
        (
            "[[via]]\nposition = [0, 0, \"junk\"]\n",
            "invalid type: string \"junk\"",
        ),
        (
            "[[via]]\nposition = [0, 0, 1]\nrpy = [0, 0, 0, 5, 6]\n",
            "needs exactly 3 numbers, got 5",
        ),
    ] {
        let task = write("t.toml", &format!("{text}{two}"));
        bad_input(&["trajectory", "--task", &task], needle);
    }
    let room = write(
        "o.toml",
        "[[obstacle]]\ncenter = [0, 0, 1, 5]\nsize = [1, 1, 1]\n",
    );
    bad_input(
        &["solve", "--obstacles", &room],
        "needs exactly 3 numbers, got 4",
    );
    let robot = std::fs::read_to_string("assets/robots/seed8.toml").unwrap_or_default();
    assert!(robot.contains("[[cable]]"));
    let edited = robot.replacen(
        "[[cable]]",
        "[[cable]]\npulley_radius = 0.05\npulley_axis = [0, 0, 1, 0]",
        1,
    );
    let f = write("r.toml", &edited);
    bad_input(&["robot", "check", &f], "needs exactly 3 numbers, got 4");
}

/// Values the robot file used to accept and then misuse (#23 item 7): a home position outside the
/// frame and a pulley radius of 1e300 m (which later read "the platform leaves the frame" at a
/// pose inside it). One line naming the value, exit 2.
#[test]
fn robot_files_refuse_a_home_outside_the_frame_and_an_absurd_pulley() {
    let dir = tempfile::tempdir().expect("temp dir");
    let robot = std::fs::read_to_string("assets/robots/seed8.toml").unwrap_or_default();
    assert!(robot.contains("home_position = ") && robot.contains("[[cable]]"));
    let home: String = robot
        .lines()
        .map(|l| {
            if l.starts_with("home_position = ") {
                "home_position = [0.0, 0.0, 9.0]".to_string()
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    let pulley = robot.replacen("[[cable]]", "[[cable]]\npulley_radius = 1e300", 1);
    for (name, text, needle) in [
        (
            "home.toml",
            home,
            "home position (0, 0, 9) m lies outside the frame's box",
        ),
        (
            "pulley.toml",
            pulley,
            "pulley_radius must be a positive number of m up to 10, got 1e300",
        ),
    ] {
        let f = dir.path().join(name);
        std::fs::write(&f, text).expect("write");
        bad_input(&["robot", "check", f.to_str().expect("utf-8")], needle);
    }
}
