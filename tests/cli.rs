//! Tests of the `cdpr` command line: text and JSON output, and one clear error line with exit
//! status 2 for each class of bad input.

use std::process::{Command, Output};

use serde_json::Value;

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

#[test]
fn solve_json_has_the_documented_keys_and_seed_values() {
    let mut args = vec![
        "solve",
        "--json",
        "--method",
        "pinv",
        "--twist",
        "0,0,0.1,0,0,0",
    ];
    args.extend_from_slice(SEED);
    let v = json(&args);
    for key in [
        "lengths",
        "unit_vectors",
        "jacobian",
        "condition_number",
        "tensions",
        "status",
        "residual",
        "method",
        "cable_speeds",
        "tension_min",
        "tension_max",
        "rank",
    ] {
        assert!(v.get(key).is_some(), "missing key {key}");
    }
    let lengths = floats(&v["lengths"]);
    assert!((lengths[0] - 5.70263).abs() < 1e-3 && (lengths[1] - 5.43323).abs() < 1e-3);
    let t = floats(&v["tensions"]);
    assert!((t[0] - 419.143).abs() < 1e-3 && (t[1] - 399.342).abs() < 1e-3);
    assert_eq!(v["status"], "feasible");
    assert_eq!(v["method"], "pinv");
    assert_eq!(v["jacobian"].as_array().map(Vec::len), Some(8));
    assert_eq!(v["jacobian"][0].as_array().map(Vec::len), Some(6));
    assert!(
        v["tension_max"][0].is_null(),
        "infinite limits are null in JSON"
    );
    let speeds = floats(&v["cable_speeds"]);
    let u0z = v["unit_vectors"][0][2].as_f64().expect("number");
    assert!((speeds[0] - 0.1 * u0z).abs() < 1e-12);
}

#[test]
fn solve_default_method_is_exact_qp_and_agrees_with_qp() {
    let mut a = vec![
        "solve",
        "--json",
        "--rpy",
        "5,-3,10",
        "--tension-min",
        "10",
        "--tension-max",
        "3000",
    ];
    a.extend_from_slice(SEED);
    let exact = json(&a);
    assert_eq!(exact["method"], "exact-qp");
    a.extend_from_slice(&["--method", "qp"]);
    let qp = json(&a);
    for (x, y) in floats(&exact["tensions"])
        .iter()
        .zip(floats(&qp["tensions"]))
    {
        assert!((x - y).abs() < 1e-5 * y.abs().max(1.0), "{x} vs {y}");
    }
}

#[test]
fn solve_text_table_lists_every_cable() {
    let mut args = vec!["solve", "--method", "pinv"];
    args.extend_from_slice(SEED);
    let out = cdpr(&args);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("419.143") && text.contains("399.342"),
        "{text}"
    );
    assert!(text.contains("status feasible"), "{text}");
    assert_eq!(
        text.lines()
            .filter(|l| l.trim_start().starts_with(char::is_numeric))
            .count(),
        8
    );
}

#[test]
fn fk_inverts_solve() {
    let v = json(&[
        "solve",
        "--json",
        "--position",
        "0.4,-0.3,1.6",
        "--rpy",
        "8,-4,15",
    ]);
    let lengths: Vec<String> = floats(&v["lengths"])
        .iter()
        .map(|l| format!("{l:.15}"))
        .collect();
    let joined = lengths.join(",");
    let f = json(&["fk", "--json", "--lengths", &joined]);
    let p = floats(&f["position"]);
    let rpy = floats(&f["rpy_deg"]);
    for (a, b) in p.iter().zip([0.4, -0.3, 1.6]) {
        assert!((a - b).abs() < 1e-9, "{p:?}");
    }
    for (a, b) in rpy.iter().zip([8.0, -4.0, 15.0]) {
        assert!((a - b).abs() < 1e-7, "{rpy:?}");
    }
    assert!(f["iterations"].as_u64().is_some_and(|i| i > 0));
    assert_eq!(floats(&f["quaternion"]).len(), 4);
}

#[test]
fn grasp_json_reports_least_squeeze_and_hold() {
    let v = json(&["grasp", "--json", "--object-mass", "1", "--squeeze", "6"]);
    assert_eq!(v["contact_forces"].as_array().map(Vec::len), Some(8));
    assert_eq!(v["contact_forces"][0].as_array().map(Vec::len), Some(4));
    let min = v["min_squeeze"].as_f64().expect("number");
    assert!((min - 4.9).abs() < 1e-5, "{min}");
    assert_eq!(v["holds"], true);
    let slip = json(&["grasp", "--json", "--object-mass", "1", "--squeeze", "4"]);
    assert_eq!(slip["holds"], false);
}

#[test]
fn robot_commands_list_show_and_check() {
    let out = cdpr(&["robot", "list"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("seed8") && text.contains("seed6") && text.contains("ipanema2"));
    let v = json(&["robot", "show", "ipanema2", "--json"]);
    assert_eq!(v["cables"].as_array().map(Vec::len), Some(8));
    assert_eq!(v["cables"][0]["tension_max"], 200.0);
    let dir = tempfile::tempdir().expect("temp dir");
    let good = dir.path().join("robot.toml");
    let toml = cdpr(&["robot", "show", "seed6", "--toml"]);
    std::fs::write(&good, &toml.stdout).expect("write");
    let good = good.to_string_lossy().to_string();
    assert!(cdpr(&["robot", "check", &good]).status.success());
    let bad = dir.path().join("bad.toml");
    std::fs::write(&bad, "name = \"x\"\n[[cable]]\nframe_point = [1, 2]\n").expect("write");
    bad_input(
        &["robot", "check", &bad.to_string_lossy()],
        "line 3, column",
    );
}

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

#[test]
fn workspace_streams_csv_ply_and_json() {
    let dir = tempfile::tempdir().expect("temp dir");
    let csv = dir.path().join("ws.csv");
    let out = cdpr(&[
        "workspace",
        "--resolution",
        "6",
        "--out",
        &csv.to_string_lossy(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&csv).expect("csv");
    assert_eq!(text.lines().count(), 1 + 216);
    assert!(text.starts_with("x,y,z,inside_frame,feasible,margin_n"));
    let feasible = text
        .lines()
        .skip(1)
        .filter(|l| l.split(',').nth(4) == Some("1"))
        .count();
    let ply = dir.path().join("ws.ply");
    assert!(cdpr(&[
        "workspace",
        "--resolution",
        "6",
        "--out",
        &ply.to_string_lossy()
    ])
    .status
    .success());
    let ply_text = std::fs::read_to_string(&ply).expect("ply");
    assert!(
        ply_text.contains(&format!("element vertex {feasible}\n")),
        "{}",
        &ply_text[..300]
    );
    assert_eq!(
        ply_text.lines().skip_while(|l| *l != "end_header").count() - 1,
        feasible
    );
    let json_path = dir.path().join("ws.json");
    let summary = json(&[
        "workspace",
        "--resolution",
        "6",
        "--json",
        "--out",
        &json_path.to_string_lossy(),
    ]);
    assert_eq!(summary["points"], 216);
    // The known count: the bottom and top layers (z = 0.29 and 3.21 m) put the 0.6 m platform
    // outside the frame; every other point holds the weight.
    assert_eq!(feasible, 144);
    assert_eq!(summary["feasible"].as_u64(), Some(feasible as u64));
    let full: Value =
        serde_json::from_str(&std::fs::read_to_string(&json_path).expect("json")).expect("valid");
    assert_eq!(full["points"].as_array().map(Vec::len), Some(216));
    // No temporary files are left behind.
    assert_eq!(std::fs::read_dir(dir.path()).expect("dir").count(), 3);
    bad_input(
        &["workspace", "--out", "ws.txt"],
        "must end in .csv, .ply or .json",
    );
    bad_input(
        &["workspace", "--resolution", "0", "--out", "x.csv"],
        "at least 1",
    );
}

fn solve_json(extra: &[&str]) -> Value {
    let mut args = vec!["solve", "--json"];
    args.extend_from_slice(extra);
    json(&args)
}

/// One load convention: no flag = the weight; --wrench W = W; --wrench W --gravity = W + weight;
/// --no-gravity = no load. The same in solve and sweep.
#[test]
fn one_load_convention_everywhere() {
    let v = solve_json(&[]);
    assert_eq!(floats(&v["wrench"]), vec![0.0, 0.0, -1470.0, 0.0, 0.0, 0.0]);
    let t = floats(&v["tensions"]);
    for (i, expected) in [419.143, 399.342, 399.342, 419.143].iter().enumerate() {
        assert!((t[i] - expected).abs() < 1e-3, "cable {}: {}", i + 1, t[i]);
    }
    let none = solve_json(&["--no-gravity"]);
    assert_eq!(floats(&none["wrench"]), vec![0.0; 6]);
    assert!(floats(&none["tensions"]).iter().all(|t| t.abs() < 1e-9));
    let w = solve_json(&["--wrench", "10,0,-100,0,0,0"]);
    assert_eq!(floats(&w["wrench"]), vec![10.0, 0.0, -100.0, 0.0, 0.0, 0.0]);
    let wg = solve_json(&["--wrench", "10,0,-100,0,0,0", "--gravity"]);
    assert_eq!(
        floats(&wg["wrench"]),
        vec![10.0, 0.0, -1570.0, 0.0, 0.0, 0.0]
    );
    // The text table says the same with no flags.
    let out = cdpr(&["solve"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("419.143") && text.contains("399.342"),
        "{text}"
    );
    // sweep: two samples along z ending at the home pose.
    let s = json(&[
        "sweep",
        "--axis",
        "z",
        "--range",
        "0.5,1",
        "--samples",
        "2",
        "--json",
    ]);
    let samples = s["samples"].as_array().expect("samples");
    assert_eq!(samples.len(), 2);
    assert_eq!(samples[1]["coordinate"].as_f64(), Some(1.0));
    let t = floats(&samples[1]["tensions"]);
    assert!(
        (t[0] - 419.143).abs() < 1e-3 && (t[1] - 399.342).abs() < 1e-3,
        "{t:?}"
    );
    let s = json(&[
        "sweep",
        "--axis",
        "z",
        "--range",
        "0.5,1",
        "--samples",
        "2",
        "--no-gravity",
        "--json",
    ]);
    assert!(floats(&s["samples"][1]["tensions"])
        .iter()
        .all(|t| t.abs() < 1e-9));
}

/// sweep: the samples, the verdicts and where feasibility changes (seed8 under its weight over
/// the frame's height: infeasible on the floor, feasible above it).
#[test]
fn sweep_reports_samples_and_feasibility_changes() {
    let s = json(&["sweep", "--axis", "z", "--samples", "12", "--json"]);
    let samples = s["samples"].as_array().expect("samples");
    assert_eq!(samples.len(), 12);
    let z: Vec<f64> = samples
        .iter()
        .map(|x| x["coordinate"].as_f64().expect("z"))
        .collect();
    assert!(
        (z[0] - 0.0).abs() < 1e-12 && (z[11] - 3.5).abs() < 1e-12,
        "{z:?}"
    );
    assert_eq!(samples[0]["feasible"], false);
    assert_eq!(samples[1]["feasible"], true);
    let changes = floats(&s["feasibility_changes"]);
    assert!(
        !changes.is_empty() && (changes[0] - 0.159).abs() < 1e-3,
        "{changes:?}"
    );
    for x in samples.iter().filter(|x| x["feasible"] == true) {
        assert!(floats(&x["tensions"]).iter().all(|t| *t >= -1e-9));
    }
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

/// A result whose residual exceeds the tolerance is never feasible, for every method; the rank
/// in the status is the one JSON prints.
#[test]
fn unbalanced_results_are_never_feasible_and_ranks_agree() {
    for method in [
        "pinv",
        "qp",
        "lp",
        "exact-qp",
        "exact-lp",
        "barycentric",
        "closed-form",
        "improved-closed-form",
    ] {
        let out = cdpr(&[
            "solve",
            "--json",
            "--rpy",
            "180,0,0",
            "--wrench",
            "0,0,0,0,0,100",
            "--gravity",
            "--tension-max",
            "5000",
            "--method",
            method,
        ]);
        assert_eq!(out.status.code(), Some(2), "{method}");
        let v: Value = serde_json::from_slice(&out.stdout).expect("json");
        assert_ne!(v["status"], "feasible", "{method}: {v}");
        assert_eq!(v["rank"], 5, "{method}");
        assert!(
            v["status_detail"]
                .as_str()
                .unwrap_or("")
                .contains("rank 5 < 6"),
            "{method}: {v}"
        );
    }
    for rpy in ["179.999,0,0", "179.9999999,0,0"] {
        let out = cdpr(&["solve", "--json", "--rpy", rpy]);
        let v: Value = serde_json::from_slice(&out.stdout).expect("json");
        let detail = v["status_detail"].as_str().unwrap_or("");
        let rank = v["rank"].as_u64().unwrap_or(99);
        assert!(!detail.contains("rank 6 < 6"), "{rpy}: {detail}");
        if v["status"] == "singular" {
            assert!(
                rank < 6 && detail.contains(&format!("rank {rank} < 6")),
                "{rpy}: {v}"
            );
        }
    }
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

/// Output files are checked before any work, never the same for two outputs, written through
/// links, and no temporary is left.
#[test]
fn workspace_output_files_are_checked_first() {
    let dir = tempfile::tempdir().expect("dir");
    let keep = dir.path().join("keep.csv");
    std::fs::write(&keep, "precious").expect("write");
    let k = keep.to_str().expect("utf-8");
    bad_input(
        &[
            "workspace",
            "--resolution",
            "4",
            "--out",
            k,
            "--png",
            "/nonexistent/x.png",
        ],
        "does not exist",
    );
    assert_eq!(std::fs::read_to_string(&keep).expect("read"), "precious");
    bad_input(
        &["workspace", "--resolution", "4", "--out", k, "--png", k],
        "must end in .png",
    );
    bad_input(
        &[
            "workspace",
            "--resolution",
            "4",
            "--out",
            "/nonexistent/dir/x.csv",
        ],
        "does not exist",
    );
    assert_eq!(std::fs::read_to_string(&keep).expect("read"), "precious");
    #[cfg(unix)]
    {
        let target = dir.path().join("target.csv");
        let link = dir.path().join("link.csv");
        std::os::unix::fs::symlink(&target, &link).expect("symlink");
        let out = cdpr(&[
            "workspace",
            "--resolution",
            "4",
            "--feasibility-only",
            "--out",
            link.to_str().expect("utf-8"),
        ]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(std::fs::symlink_metadata(&link)
            .expect("link")
            .file_type()
            .is_symlink());
        let csv = std::fs::read_to_string(&target).expect("through the link");
        assert_eq!(csv.lines().count(), 1 + 64);
        // --out and --png naming one file (through a link) are refused.
        let png = dir.path().join("pic.png");
        let alias = dir.path().join("alias.csv");
        std::os::unix::fs::symlink(&png, &alias).expect("symlink");
        bad_input(
            &[
                "workspace",
                "--resolution",
                "4",
                "--out",
                alias.to_str().expect("utf-8"),
                "--png",
                png.to_str().expect("utf-8"),
            ],
            "name the same file",
        );
        assert!(!png.exists());
    }
    let names: Vec<String> = std::fs::read_dir(dir.path())
        .expect("dir")
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().to_string())
        .collect();
    assert!(
        names.iter().all(|n| !n.starts_with('.')),
        "temporaries left: {names:?}"
    );
}

/// SIGTERM or SIGINT during a workspace run removes the temporary output and exits 128 + signal.
#[cfg(unix)]
#[test]
fn a_signal_during_workspace_leaves_no_temporary() {
    for (signal, code) in [("TERM", 143), ("INT", 130)] {
        let dir = tempfile::tempdir().expect("dir");
        let out = dir.path().join("big.csv");
        let mut child = Command::new(env!("CARGO_BIN_EXE_cdpr"))
            .args([
                "workspace",
                "--resolution",
                "400",
                "--threads",
                "1",
                "--out",
                out.to_str().expect("utf-8"),
            ])
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .spawn()
            .expect("spawn");
        // Wait until the temporary exists (the run takes minutes in all).
        let mut seen = false;
        for _ in 0..400 {
            let n = std::fs::read_dir(dir.path()).expect("dir").count();
            if n > 0 {
                seen = true;
                break;
            }
            std::thread::sleep(std::time::Duration::from_millis(25));
        }
        assert!(seen, "no temporary appeared");
        std::thread::sleep(std::time::Duration::from_millis(200));
        let killed = Command::new("kill")
            .args([&format!("-{signal}"), &child.id().to_string()])
            .status()
            .expect("kill");
        assert!(killed.success());
        let status = child.wait().expect("wait");
        assert_eq!(status.code(), Some(code), "SIG{signal}");
        let left: Vec<_> = std::fs::read_dir(dir.path())
            .expect("dir")
            .filter_map(|e| e.ok())
            .map(|e| e.file_name())
            .collect();
        assert!(left.is_empty(), "SIG{signal} left {left:?}");
    }
}

fn workspace_summary(extra: &[&str]) -> Value {
    let dir = tempfile::tempdir().expect("dir");
    let out = dir.path().join("w.csv");
    let mut args = vec!["workspace", "--json", "--out", out.to_str().expect("utf-8")];
    args.extend_from_slice(extra);
    json(&args)
}

/// The workspace options that had no test: --method clarabel, --tilt, --step, --cable-diameter.
#[test]
fn workspace_options_change_the_counts_as_they_should() {
    let base = workspace_summary(&["--resolution", "6"]);
    assert_eq!(
        (
            base["feasible"].as_u64(),
            base["feasible_without_interference"].as_u64()
        ),
        (Some(144), Some(144))
    );
    let clarabel = workspace_summary(&["--resolution", "6", "--method", "clarabel"]);
    assert_eq!(clarabel["feasible"], base["feasible"]);
    // Every roll and pitch of ±10° must hold too: fewer points.
    let tilt = workspace_summary(&["--resolution", "6", "--tilt", "10", "--tilt-samples", "2"]);
    assert_eq!(tilt["feasible"].as_u64(), Some(120));
    let step = workspace_summary(&["--step", "1.0"]);
    assert_eq!(step["counts"], serde_json::json!([7, 7, 4]));
    assert_eq!(step["points"], 196);
    // 0.5 m thick cables touch each other everywhere.
    let thick = workspace_summary(&["--resolution", "6", "--cable-diameter", "0.5"]);
    assert_eq!(thick["feasible"].as_u64(), Some(144));
    assert_eq!(thick["feasible_without_interference"].as_u64(), Some(0));
    bad_input(
        &["workspace", "--cable-diameter", "-1", "--out", "a.csv"],
        "must not be negative",
    );
}

/// grasp with pinv and qp and an off-centre object: the fingers must apply F_g = −F_o with the
/// moment of the offset, c × m g = (0.1, 0, 0) × (0, 0, −19.6) → m_g = (0, −1.96, 0).
#[test]
fn grasp_pinv_and_qp_with_an_object_com() {
    for method in ["pinv", "qp", "socp"] {
        let out = cdpr(&[
            "grasp",
            "--json",
            "--object-mass",
            "2",
            "--object-com",
            "0.1,0,0",
            "--method",
            method,
        ]);
        let v: Value = serde_json::from_slice(&out.stdout).expect("json");
        let fg = floats(&v["required_wrench"]);
        let want = [0.0, 0.0, 19.6, 0.0, -1.96, 0.0];
        for (a, b) in fg.iter().zip(want) {
            assert!((a - b).abs() < 1e-9, "{method}: {fg:?}");
        }
        assert!(
            v["residual"].as_f64().expect("residual") < 1e-6,
            "{method}: {v}"
        );
        assert_eq!(v["method"], method);
    }
}

/// fk --initial: from a guess near the answer it converges to the same pose as from home.
#[test]
fn fk_from_an_initial_guess() {
    let s = json(&[
        "solve",
        "--json",
        "--position",
        "0.5,-0.3,1.4",
        "--rpy",
        "5,-3,10",
    ]);
    let lengths: Vec<String> = floats(&s["lengths"])
        .iter()
        .map(|l| format!("{l:.12}"))
        .collect();
    let lengths = lengths.join(",");
    for initial in [None, Some("0.4,-0.2,1.3,0,0,0")] {
        let mut args = vec!["fk", "--json", "--lengths", &lengths];
        if let Some(i) = initial {
            args.extend_from_slice(&["--initial", i]);
        }
        let v = json(&args);
        assert_eq!(v["converged"], true);
        let p = floats(&v["position"]);
        let r = floats(&v["rpy_deg"]);
        for (a, b) in p.iter().zip([0.5, -0.3, 1.4]) {
            assert!((a - b).abs() < 1e-8, "{initial:?}: {p:?}");
        }
        for (a, b) in r.iter().zip([5.0, -3.0, 10.0]) {
            assert!((a - b).abs() < 1e-6, "{initial:?}: {r:?}");
        }
    }
    bad_input(
        &["fk", "--lengths", &lengths, "--initial", "0,0,1e155,0,0,0"],
        "outside the physical range",
    );
}

/// `cdpr simulate --hold` at home with length control: the documented keys, the seed's tensions
/// carried by the stretched cables, unstretched lengths `l / (1 + τ/EA)`, and no motion.
#[test]
fn simulate_hold_json_has_the_documented_keys_and_holds_the_seed_tensions() {
    let v = json(&["simulate", "--hold", "--duration", "0.5", "--json"]);
    for key in [
        "robot",
        "controller",
        "integrator",
        "dt",
        "stable_dt",
        "duration",
        "status",
        "end_time",
        "max_position_error",
        "max_orientation_error",
        "final_position_error",
        "slack_events",
        "peak_tensions",
        "samples",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert_eq!(v["robot"], "seed8");
    assert_eq!(v["controller"], "lengths");
    assert_eq!(v["status"], "completed");
    assert_eq!(v["dt"].as_f64(), Some(0.0005));
    assert!(v["max_position_error"].as_f64().expect("number") < 1e-9);
    let samples = v["samples"].as_array().expect("samples");
    assert_eq!(samples.len(), 51);
    let last = &samples[50];
    for key in [
        "t",
        "position",
        "quaternion",
        "velocity",
        "angular_velocity",
        "planned_position",
        "planned_quaternion",
        "lengths",
        "unstretched_lengths",
        "tensions",
        "planned_tensions",
    ] {
        assert!(last.get(key).is_some(), "sample misses {key}");
    }
    assert!((last["t"].as_f64().expect("t") - 0.5).abs() < 1e-12);
    let t = floats(&last["tensions"]);
    let l = floats(&last["lengths"]);
    let l0 = floats(&last["unstretched_lengths"]);
    let want = [
        419.143, 399.342, 399.342, 419.143, 419.143, 399.342, 399.342, 419.143,
    ];
    for i in 0..8 {
        assert!((t[i] - want[i]).abs() < 1e-3, "cable {}: {}", i + 1, t[i]);
        assert!((l0[i] - l[i] / (1.0 + t[i] / 1.0e6)).abs() < 1e-12);
    }
    assert!(v["slack_events"].as_array().expect("list").is_empty());
}

/// A heavier payload than planned sags the platform by the static compliance that `cdpr solve`
/// reports: δz = (K⁻¹ Δw)_z with Δw = −Δm g (vertical, through the origin at home).
#[test]
fn simulate_a_heavier_payload_sags_by_the_stiffness_solve_reports() {
    let sim = json(&[
        "simulate",
        "--hold",
        "--actual-payload",
        "160",
        "--damping-ratio",
        "0.4",
        "--duration",
        "4",
        "--sample-dt",
        "0.1",
        "--json",
    ]);
    let samples = sim["samples"].as_array().expect("samples");
    let z = floats(&samples[samples.len() - 1]["position"])[2];
    let solve = json(&["solve", "--gravity", "--json"]);
    let rows: Vec<Vec<f64>> = solve["stiffness"]
        .as_array()
        .expect("stiffness")
        .iter()
        .map(floats)
        .collect();
    assert_eq!(rows.len(), 6);
    let k = nalgebra::Matrix6::from_fn(|r, c| rows[r][c]);
    let dw = nalgebra::Vector6::new(0.0, 0.0, -10.0 * 9.8, 0.0, 0.0, 0.0);
    let dx = k.lu().solve(&dw).expect("K is regular");
    let sag = z - 1.0;
    assert!(sag < -1e-4, "it sags: {sag}");
    assert!(
        (sag - dx[2]).abs() < 0.01 * dx[2].abs(),
        "sag {sag:.4e} m vs K^-1 dw {:.4e} m",
        dx[2]
    );
}

#[test]
fn simulate_writes_csv_and_json_atomically() {
    let dir = tempfile::tempdir().expect("temp dir");
    let csv = dir.path().join("sim.csv");
    let out = cdpr(&[
        "simulate",
        "--hold",
        "--controller",
        "tensions",
        "--duration",
        "0.2",
        "--out",
        &csv.to_string_lossy(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("controller tensions") && text.contains("status completed"),
        "{text}"
    );
    let body = std::fs::read_to_string(&csv).expect("csv");
    let mut lines = body.lines();
    let header = lines.next().expect("header");
    assert!(header.starts_with("t,x,y,z,qw,qx,qy,qz,"));
    assert_eq!(header.split(',').count(), 21 + 4 * 8);
    assert_eq!(lines.count(), 21);
    let js = dir.path().join("sim.json");
    let v = json(&[
        "simulate",
        "--hold",
        "--duration",
        "0.2",
        "--json",
        "--out",
        &js.to_string_lossy(),
    ]);
    let file: Value =
        serde_json::from_str(&std::fs::read_to_string(&js).expect("json")).expect("valid");
    assert_eq!(file, v);
    assert_eq!(std::fs::read_dir(dir.path()).expect("dir").count(), 2);
}

/// Force control with a body far heavier than planned falls out of the frame: the run stops,
/// the JSON still comes (status diverged, its time), then one error line and exit status 2.
#[test]
fn simulate_divergence_is_reported_with_its_time() {
    let out = cdpr(&[
        "simulate",
        "--hold",
        "--controller",
        "tensions",
        "--actual-payload",
        "400",
        "--duration",
        "3",
        "--json",
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("diverged at t =") && err.contains("left the frame"),
        "{err}"
    );
    let v: Value = serde_json::from_slice(&out.stdout).expect("valid JSON");
    assert_eq!(v["status"], "diverged");
    let t = v["diverged_at"].as_f64().expect("time");
    assert!(t > 0.3 && t < 1.0, "{t}");
    let samples = v["samples"].as_array().expect("samples");
    assert!(samples.len() > 30);
    assert!(floats(&samples[samples.len() - 1]["position"])
        .iter()
        .all(|x| x.is_finite()));
}

#[test]
fn simulate_bad_input_gives_one_line_and_status_2() {
    bad_input(&["simulate"], "--hold");
    bad_input(
        &["simulate", "--hold", "--controller", "pid"],
        "unknown controller",
    );
    bad_input(&["simulate", "--hold", "--kp", "100"], "computed-torque");
    bad_input(&["simulate", "--hold", "--dt", "nan"], "--dt");
    bad_input(&["simulate", "--hold", "--dt", "0"], "--dt");
    bad_input(
        &["simulate", "--hold", "--damping-ratio", "-1"],
        "--damping-ratio",
    );
    bad_input(&["simulate", "--hold", "--stiffness", "0"], "--stiffness");
    bad_input(
        &["simulate", "--hold", "--integrator", "euler"],
        "unknown integrator",
    );
    bad_input(
        &["simulate", "--hold", "--position", "9,0,1"],
        "outside the frame",
    );
    bad_input(
        &["simulate", "--hold", "--out", "sim.txt"],
        "must end in .csv or .json",
    );
    bad_input(
        &[
            "simulate",
            "--hold",
            "--controller",
            "computed-torque",
            "--kp",
            "1,2",
        ],
        "1 or 6",
    );
    // A step far beyond the stiffest cable's: refused, naming the largest stable step.
    bad_input(
        &["simulate", "--hold", "--stiffness", "1e10", "--dt", "0.005"],
        "rk4 is stable up to dt =",
    );
}

#[test]
fn trajectory_json_has_the_documented_keys_and_rests_at_the_seed_statics() {
    let v = json(&[
        "trajectory",
        "--via",
        "0,0,1",
        "--via",
        "1,0.5,1.5,0,0,20",
        "--profile",
        "quintic",
        "--duration",
        "1.5",
        "--dt",
        "0.01",
        "--json",
    ]);
    for key in [
        "robot",
        "profile",
        "duration",
        "segments",
        "feasible",
        "first_infeasible_time",
        "peak_tensions",
        "min_margin",
        "max_cable_speeds",
        "samples",
    ] {
        assert!(v.get(key).is_some(), "missing key {key}");
    }
    assert_eq!(v["robot"], "seed8");
    assert_eq!(v["profile"], "quintic");
    assert_eq!(v["duration"].as_f64(), Some(1.5));
    assert_eq!(v["feasible"], true);
    assert!(v["first_infeasible_time"].is_null());
    assert_eq!(v["segments"][0]["duration"].as_f64(), Some(1.5));
    let samples = v["samples"].as_array().expect("present");
    assert_eq!(samples.len(), 151);
    let first = &samples[0];
    for key in [
        "t",
        "position",
        "quaternion",
        "velocity",
        "angular_velocity",
        "acceleration",
        "angular_acceleration",
        "lengths",
        "cable_speeds",
        "cable_accelerations",
        "wrench",
        "tensions",
        "status",
    ] {
        assert!(first.get(key).is_some(), "missing sample key {key}");
    }
    // At rest at home: the seed's tensions and the 1470 N load.
    let t = floats(&first["tensions"]);
    assert!(
        (t[0] - 419.143).abs() < 1e-3 && (t[1] - 399.342).abs() < 1e-3,
        "{t:?}"
    );
    assert!((floats(&first["wrench"])[2] + 1470.0).abs() < 1e-9);
    // Halfway the quintic runs at 15/8 · L / T.
    let mid = &samples[75];
    let speed = floats(&mid["velocity"])
        .iter()
        .map(|x| x * x)
        .sum::<f64>()
        .sqrt();
    let l = (1.0f64 + 0.25 + 0.25).sqrt();
    assert!((speed - 15.0 / 8.0 * l / 1.5).abs() < 1e-9, "{speed}");
    assert_eq!(samples[150]["t"].as_f64(), Some(1.5));
}

#[test]
fn trajectory_task_file_time_optimal_is_feasible_and_writes_csv_atomically() {
    let dir = tempfile::tempdir().expect("present");
    let csv = dir.path().join("pick.csv");
    let v = json(&[
        "trajectory",
        "--task",
        "assets/tasks/pick_place.toml",
        "--grid",
        "300",
        "--out",
        csv.to_str().expect("present"),
        "--json",
    ]);
    assert_eq!(v["profile"], "time-optimal");
    assert_eq!(v["feasible"], true);
    assert_eq!(v["segments"].as_array().expect("present").len(), 3);
    let duration = v["duration"].as_f64().expect("present");
    assert!(duration > 1.0 && duration < 10.0, "{duration}");
    // Winch limits of the task (2 m/s) hold at every sample.
    for s in v["samples"].as_array().expect("present") {
        assert!(floats(&s["cable_speeds"])
            .iter()
            .all(|x| x.abs() <= 2.0 + 1e-9));
        assert_eq!(s["status"], "feasible");
    }
    let text = std::fs::read_to_string(&csv).expect("present");
    let mut lines = text.lines();
    let header = lines.next().expect("present");
    assert!(header.starts_with("t,x,y,z,qw,qx,qy,qz,"));
    assert!(header.contains("tension_8") && header.ends_with(",status"));
    assert_eq!(
        lines.count(),
        v["samples"].as_array().expect("present").len()
    );
    // Nothing but the output is left in the folder (the temporary file was renamed).
    assert_eq!(std::fs::read_dir(dir.path()).expect("present").count(), 1);
}

#[test]
fn trajectory_reports_an_infeasible_path_without_failing() {
    // Too fast for the cables: quintic, 0.2 s for 0.9 m up.
    let v = json(&[
        "trajectory",
        "--via",
        "0,0,1",
        "--via",
        "0,0,1.9",
        "--duration",
        "0.2",
        "--tension-min",
        "10",
        "--tension-max",
        "3000",
        "--json",
    ]);
    assert_eq!(v["feasible"], false);
    let t = v["first_infeasible_time"].as_f64().expect("present");
    assert!(t > 0.0 && t < 0.2, "{t}");
    assert!(v["infeasible_reason"]
        .as_str()
        .expect("present")
        .contains("no tensions"));
    // Time-optimal on a path whose second pose cannot be held at rest names it.
    let v = json(&[
        "trajectory",
        "--via",
        "0,0,1",
        "--via",
        "-2.5,-2.5,1.5",
        "--profile",
        "time-optimal",
        "--tension-max",
        "600",
        "--json",
    ]);
    assert_eq!(v["feasible"], false);
    assert!(v["duration"].is_null());
    let why = v["infeasible_reason"].as_str().expect("present");
    assert!(
        why.contains("pose 2") && why.contains("cannot be held"),
        "{why}"
    );
    assert_eq!(floats(&v["infeasible_position"]), vec![-2.5, -2.5, 1.5]);
}

#[test]
fn trajectory_bad_input_is_one_line_and_exit_2() {
    bad_input(&["trajectory", "--via", "0,0,1"], "two or more poses");
    bad_input(&["trajectory"], "two or more poses");
    bad_input(&["trajectory", "--via", "0,0,1", "--via", "5,0,1"], "via 2");
    bad_input(
        &[
            "trajectory",
            "--via",
            "0,0,1",
            "--via",
            "1,0,1",
            "--duration",
            "0",
        ],
        "--duration",
    );
    bad_input(
        &[
            "trajectory",
            "--via",
            "0,0,1",
            "--via",
            "1,0,1",
            "--duration",
            "-1",
        ],
        "--duration",
    );
    bad_input(
        &["trajectory", "--via", "0,0,1", "--via", "nan,0,1"],
        "finite",
    );
    bad_input(
        &["trajectory", "--via", "0,0,1", "--via", "1,0"],
        "3 or 6 numbers",
    );
    bad_input(
        &["trajectory", "--via", "0,0,1", "--via", "0,0,1"],
        "the same",
    );
    bad_input(
        &[
            "trajectory",
            "--via",
            "0,0,1",
            "--via",
            "1,0,1",
            "--profile",
            "trapezoid",
        ],
        "speed limit",
    );
    bad_input(
        &[
            "trajectory",
            "--via",
            "0,0,1",
            "--via",
            "1,0,1",
            "--profile",
            "fast",
        ],
        "unknown profile",
    );
    bad_input(
        &[
            "trajectory",
            "--via",
            "0,0,1",
            "--via",
            "1,0,1",
            "--max-jerk",
            "5",
        ],
        "s-curve",
    );
    bad_input(
        &[
            "trajectory",
            "--via",
            "0,0,1",
            "--via",
            "1,0,1",
            "--cable-speed-max",
            "0",
        ],
        "--cable-speed-max",
    );
    bad_input(
        &[
            "trajectory",
            "--via",
            "0,0,1",
            "--via",
            "1,0,1",
            "--dt",
            "nan",
        ],
        "--dt",
    );
    bad_input(
        &[
            "trajectory",
            "--via",
            "0,0,1",
            "--via",
            "1,0,1",
            "--out",
            "x.txt",
        ],
        ".csv or .json",
    );
    bad_input(
        &["trajectory", "--task", "/nonexistent/task.toml"],
        "cannot read task file",
    );
    bad_input(
        &[
            "trajectory",
            "--via",
            "0,0,1",
            "--via",
            "1,0,1",
            "--payload",
            "-5",
        ],
        "payload",
    );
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

#[test]
fn cable_json_matches_the_closed_form_catenary() {
    let v = json(&[
        "cable",
        "--from",
        "0,0,10",
        "--to",
        "10,0,10",
        "--unstretched-length",
        "10.5",
        "--linear-density",
        "1",
        "--axial-stiffness",
        "inf",
        "--gravity",
        "9.81",
        "--points",
        "11",
        "--json",
    ]);
    let h = closed_form_horizontal_force(9.81, 10.0, 10.5);
    let got = v["horizontal_force"].as_f64().expect("present");
    assert!((got - h).abs() < 1e-9 * h, "{got} vs {h}");
    // Each end carries half the weight, 10.5 m × 9.81 N/m / 2.
    for key in ["vertical_force_from", "vertical_force_to"] {
        assert!(
            (v[key].as_f64().expect("present") - 51.5025).abs() < 1e-9,
            "{key}"
        );
    }
    let sag = v["max_sag"].as_f64().expect("present");
    assert!((sag - h / 9.81 * ((9.81 * 10.0 / (2.0 * h)).cosh() - 1.0)).abs() < 1e-9);
    assert_eq!(v["stretched_length"].as_f64(), Some(10.5));
    let profile = v["profile"].as_array().expect("present");
    assert_eq!(profile.len(), 11);
    let mid = floats(&profile[5]);
    assert!((mid[0] - 5.0).abs() < 1e-9 && (mid[2] - (10.0 - sag)).abs() < 1e-9);
    // The same cable from its end tension gives back its unstretched length.
    let t = v["tension_to"].as_f64().expect("present").to_string();
    let w = json(&[
        "cable",
        "--from",
        "0,0,10",
        "--to",
        "10,0,10",
        "--tension-at-end",
        &t,
        "--linear-density",
        "1",
        "--axial-stiffness",
        "inf",
        "--json",
    ]);
    assert!((w["unstretched_length"].as_f64().expect("present") - 10.5).abs() < 1e-9);
}

#[test]
fn solve_with_cable_models() {
    let ideal = json(&["solve", "--json", "--gravity"]);
    assert_eq!(ideal["cable_model"], "ideal");
    assert!((floats(&ideal["tensions"])[0] - 419.143).abs() < 1e-3);
    let elastic = json(&["solve", "--json", "--gravity", "--cable-model", "elastic"]);
    let (l, t, l0) = (
        floats(&elastic["lengths"]),
        floats(&elastic["tensions"]),
        floats(&elastic["unstretched_lengths"]),
    );
    for i in 0..8 {
        assert!((l0[i] - l[i] / (1.0 + t[i] / 1e6)).abs() < 1e-12);
    }
    let cat = json(&["solve", "--json", "--gravity", "--cable-model", "catenary"]);
    assert_eq!(cat["cable_model"], "catenary");
    assert_eq!(cat["sagging"]["status"], "converged");
    assert_eq!(cat["status"], "feasible");
    let change = floats(&cat["tension_change"]);
    let sag = floats(&cat["max_sag"]);
    for i in 0..8 {
        assert!(change[i] > 0.1 && change[i] < 3.0, "{change:?}");
        assert!(sag[i] > 1e-4 && sag[i] < 1e-2, "{sag:?}");
    }
    let out = cdpr(&["solve", "--gravity", "--cable-model", "catenary"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success() && text.contains("cable model catenary  status converged"));
}

#[test]
fn sweep_and_workspace_say_which_cable_model() {
    let v = json(&[
        "sweep",
        "--axis",
        "z",
        "--samples",
        "5",
        "--cable-model",
        "catenary",
        "--json",
    ]);
    assert_eq!(v["cable_model"], "catenary");
    assert!(v["samples"]
        .as_array()
        .expect("present")
        .iter()
        .any(|s| s["feasible"] == true));
    let dir = tempfile::tempdir().expect("present");
    let out = dir.path().join("ws.csv");
    let args = |model: &'static str| {
        vec![
            "workspace".to_string(),
            "--resolution".into(),
            "6".into(),
            "--feasibility-only".into(),
            "--cable-model".into(),
            model.into(),
            "--out".into(),
            out.display().to_string(),
            "--json".into(),
        ]
    };
    let run = |model| {
        let a = args(model);
        json(&a.iter().map(String::as_str).collect::<Vec<_>>())
    };
    let (ideal, cat) = (run("ideal"), run("catenary"));
    assert_eq!(cat["cable_model"], "catenary");
    let (fi, fc) = (
        ideal["feasible"].as_u64().expect("present"),
        cat["feasible"].as_u64().expect("present"),
    );
    // Sagging changes the verdict only near the boundary of the feasible set.
    assert!(fc > 0 && fc.abs_diff(fi) <= fi / 5, "{fi} vs {fc}");
}

#[test]
fn cable_bad_input_gives_one_line_and_status_2() {
    let base = ["cable", "--from", "0,0,10", "--to", "10,0,10"];
    let with = |extra: &[&'static str]| {
        let mut v: Vec<&str> = base.to_vec();
        v.extend_from_slice(extra);
        v
    };
    bad_input(
        &with(&[
            "--unstretched-length",
            "11",
            "--linear-density",
            "0",
            "--axial-stiffness",
            "1e6",
        ]),
        "linear density",
    );
    bad_input(
        &with(&[
            "--unstretched-length",
            "11",
            "--linear-density",
            "1",
            "--axial-stiffness",
            "-5",
        ]),
        "axial stiffness",
    );
    bad_input(
        &with(&[
            "--unstretched-length",
            "9",
            "--linear-density",
            "1",
            "--axial-stiffness",
            "inf",
        ]),
        "cannot reach",
    );
    bad_input(
        &with(&[
            "--unstretched-length",
            "nan",
            "--linear-density",
            "1",
            "--axial-stiffness",
            "inf",
        ]),
        "unstretched-length",
    );
    bad_input(&["solve", "--cable-model", "rubber"], "unknown cable model");
    let dir = tempfile::tempdir().expect("present");
    for (bad, needle) in [
        ("pulley_radius = 0.0", "pulley_radius"),
        (
            "pulley_radius = 0.05\npulley_axis = [0.0, 0.0, 0.0]",
            "axis",
        ),
    ] {
        let robot = cdpr(&["robot", "show", "seed8", "--toml"]);
        let text = String::from_utf8_lossy(&robot.stdout).replacen(
            "[platform]",
            &format!("[cable_properties]\n{bad}\n\n[platform]"),
            1,
        );
        let path = dir.path().join("bad.toml");
        std::fs::write(&path, text).expect("present");
        bad_input(
            &["solve", "--robot", path.to_str().expect("present")],
            needle,
        );
    }
}

const PICK_PLACE: &str = "assets/tasks/pick_place.toml";

/// `cdpr simulate --task` plans the pick-and-place exactly as `cdpr trajectory --task` does (same
/// duration, and at every sample the planned pose and tensions are the trajectory's at that time),
/// runs for the plan's duration by default, and with force control tracks it to within 1 mm.
#[test]
fn simulate_task_follows_the_trajectory_of_cdpr_trajectory() {
    let traj = json(&["trajectory", "--task", PICK_PLACE, "--json"]);
    let sim = json(&[
        "simulate",
        "--task",
        PICK_PLACE,
        "--controller",
        "tensions",
        "--sample-dt",
        "0.1",
        "--json",
    ]);
    for key in [
        "robot",
        "controller",
        "profile",
        "plan_duration",
        "dt",
        "duration",
        "payload",
        "actual_payload",
        "status",
        "max_position_error",
        "max_orientation_error",
        "final_position_error",
        "slack_events",
        "peak_tensions",
        "samples",
    ] {
        assert!(sim.get(key).is_some(), "simulate --json lacks {key}");
    }
    let duration = traj["duration"].as_f64().expect("timed");
    assert_eq!(sim["profile"], "time-optimal");
    assert_eq!(sim["plan_duration"].as_f64(), Some(duration));
    assert!((sim["duration"].as_f64().expect("duration") - duration).abs() < 1e-12);
    assert_eq!(sim["payload"].as_f64(), Some(150.0));
    assert_eq!(sim["status"], "completed");
    let err = sim["max_position_error"].as_f64().expect("error");
    // Measured 2.5e-12 m: the plan's tensions replayed exactly (within 100× of that).
    assert!(
        err < 2.5e-10,
        "tensions track the plan exactly, got {err:.3e} m"
    );
    let planned = traj["samples"].as_array().expect("samples");
    let samples = sim["samples"].as_array().expect("samples");
    assert!(samples.len() > 30);
    for s in samples {
        let t = s["t"].as_f64().expect("t");
        // The trajectory is sampled every 1 ms: the sample at t.
        let k = (t / 1e-3).round() as usize;
        let p = &planned[k.min(planned.len() - 1)];
        if (p["t"].as_f64().expect("t") - t).abs() > 1e-9 {
            continue;
        }
        for (a, b) in floats(&s["planned_position"])
            .iter()
            .zip(floats(&p["position"]))
        {
            assert!((a - b).abs() < 1e-9, "t = {t}: planned position {a} vs {b}");
        }
        for (a, b) in floats(&s["planned_tensions"])
            .iter()
            .zip(floats(&p["tensions"]))
        {
            assert!(
                (a - b).abs() < 1e-6 * (1.0 + b.abs()),
                "t = {t}: planned tension {a} vs the trajectory's {b}"
            );
        }
    }
    // The last sample is at the plan's end, at rest on the place pose.
    let last = samples.last().expect("a sample");
    assert!((last["t"].as_f64().expect("t") - duration).abs() < 1e-3);
    assert_eq!(floats(&last["planned_position"]), vec![1.5, 1.0, 0.7]);
}

/// `--via` with quintic segments and length control: the tracking error is reported and shrinks
/// strictly as the cables get stiffer.
#[test]
fn simulate_via_with_lengths_tracks_better_with_stiffer_cables() {
    let errors: Vec<f64> = ["1e5", "1e6", "1e7"]
        .iter()
        .map(|ea| {
            let v = json(&[
                "simulate",
                "--via",
                "-1.5,-1,0.7",
                "--via",
                "-1.5,-1,1.6",
                "--via",
                "1.5,1,1.6,0,0,30",
                "--profile",
                "quintic",
                "--segment-duration",
                "2",
                "--tension-min",
                "10",
                "--stiffness",
                ea,
                "--sample-dt",
                "0.5",
                "--json",
            ]);
            assert_eq!(v["controller"], "lengths");
            assert_eq!(v["duration"].as_f64(), Some(4.0));
            v["max_position_error"].as_f64().expect("error")
        })
        .collect();
    assert!(
        errors[0] > errors[1] && errors[1] > errors[2] && errors[2] > 0.0,
        "{errors:?}"
    );
    let out = cdpr(&[
        "simulate",
        "--via",
        "0,0,1",
        "--via",
        "0.5,0,1.2",
        "--profile",
        "quintic",
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        text.contains("plan: quintic trajectory of 2.0000 s")
            && text.contains("position error max"),
        "{text}"
    );
}

#[test]
fn simulate_plan_bad_input_and_infeasible_plans_are_one_line_and_exit_2() {
    bad_input(&["simulate"], "--task");
    bad_input(&["simulate", "--via", "0,0,1"], "two or more poses");
    bad_input(
        &["simulate", "--hold", "--via", "0,0,1", "--via", "1,0,1"],
        "--hold holds one pose: --via",
    );
    bad_input(
        &["simulate", "--hold", "--segment-duration", "2"],
        "--segment-duration",
    );
    bad_input(
        &["simulate", "--task", PICK_PLACE, "--position", "0,0,1"],
        "--position is the pose of --hold",
    );
    bad_input(
        &["simulate", "--task", PICK_PLACE, "--segment-duration", "2"],
        "--segment-duration applies to the quintic profile",
    );
    bad_input(&["simulate", "--via", "0,0,1", "--via", "5,0,1"], "via 2");
    bad_input(
        &["simulate", "--task", PICK_PLACE, "--duration", "0"],
        "--duration",
    );
    // Plans that cannot be followed are reported, not simulated.
    bad_input(
        &[
            "simulate",
            "--task",
            PICK_PLACE,
            "--profile",
            "quintic",
            "--segment-duration",
            "0.5",
        ],
        "not simulated: not feasible: first at t = 0.0190 s",
    );
    bad_input(
        &[
            "simulate",
            "--via",
            "0,0,1",
            "--via",
            "-2.5,-2.5,1.5",
            "--profile",
            "time-optimal",
            "--tension-max",
            "600",
        ],
        "not simulated: no feasible timing: pose 2",
    );
}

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

/// Shards 1..3 of an uneven grid (1000 points with four orientations: 334 + 333 + 333), merged in
/// any order, are byte for byte the unsharded CSV; every way of getting the parts wrong is one
/// line and exit 2.
#[test]
fn workspace_shards_merge_into_the_unsharded_csv() {
    let dir = tempfile::tempdir().expect("dir");
    let d = dir.path();
    let grid = ["--resolution", "10", "--tilt", "5", "--tilt-samples", "2"];
    let whole = workspace_csv(d, "all.csv", &grid);
    let part = |k: &str| {
        d.join(format!("part-{k}.csv"))
            .to_string_lossy()
            .to_string()
    };
    for k in ["1", "2", "3"] {
        let shard = format!("{k}/3");
        let mut args = grid.to_vec();
        args.extend(["--shard", shard.as_str(), "--threads", k]);
        let bytes = workspace_csv(d, &format!("part-{k}.csv"), &args);
        let text = String::from_utf8_lossy(&bytes);
        let first = text.lines().next().expect("a line");
        let want = ["0..334", "334..667", "667..1000"][k.parse::<usize>().expect("k") - 1];
        assert!(
            first.starts_with(&format!(
                "# cdpr workspace shard {k}/3 points {want} of 1000 settings {{"
            )),
            "{first}"
        );
    }
    let merged = d.join("merged.csv").to_string_lossy().to_string();
    let out = cdpr(&[
        "workspace-merge",
        &part("3"),
        &part("1"),
        &part("2"),
        "--out",
        &merged,
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stdout).contains("merged 3 shards: 1000 points"));
    assert!(
        std::fs::read(&merged).expect("merged") == whole,
        "merged CSV differs from the unsharded one"
    );

    // The summary of a shard counts its own points and says which they are.
    let v = json(&[
        "workspace",
        "--resolution",
        "10",
        "--tilt",
        "5",
        "--tilt-samples",
        "2",
        "--shard",
        "2/3",
        "--json",
        "--out",
        &part("2"),
    ]);
    assert_eq!(v["shard"], "2/3");
    assert_eq!(v["range"], serde_json::json!([334, 667]));
    assert_eq!(v["points"], 333);
    let feasible_rows = String::from_utf8_lossy(&std::fs::read(part("2")).expect("part"))
        .lines()
        .skip(2)
        .filter(|l| l.split(',').nth(4) == Some("1"))
        .count();
    assert_eq!(v["feasible"].as_u64(), Some(feasible_rows as u64));

    // Bad shards on the command line.
    let bad_out = d.join("x.csv").to_string_lossy().to_string();
    for (shard, needle) in [
        ("0/3", "1 ≤ K ≤ N"),
        ("4/3", "1 ≤ K ≤ N"),
        ("two", "write K/N"),
        ("1/0", "write K/N"),
        ("1 /4", "write K/N"),
        ("+1/4", "write K/N"),
        ("1/ 4", "write K/N"),
    ] {
        bad_input(
            &[
                "workspace",
                "--resolution",
                "4",
                "--shard",
                shard,
                "--out",
                &bad_out,
            ],
            needle,
        );
    }
    bad_input(
        &[
            "workspace",
            "--resolution",
            "1",
            "--shard",
            "1/2",
            "--out",
            &bad_out,
        ],
        "at most 1 shards",
    );
    let ply = d.join("x.ply").to_string_lossy().to_string();
    bad_input(
        &[
            "workspace",
            "--resolution",
            "4",
            "--shard",
            "1/2",
            "--out",
            &ply,
        ],
        "--shard writes CSV parts",
    );
    // Bad parts for the merge.
    let merge = |parts: &[&str], needle: &str| {
        let mut args = vec!["workspace-merge"];
        args.extend_from_slice(parts);
        args.extend(["--out", bad_out.as_str()]);
        bad_input(&args, needle);
    };
    merge(&[&part("1"), &part("3")], "shard 2 of 3 is missing");
    merge(&[&part("1")], "shards 2, 3 of 3 are missing");
    merge(
        &[&part("1"), &part("1"), &part("2"), &part("3")],
        "shard 1/3 is given twice",
    );
    let all = d.join("all.csv").to_string_lossy().to_string();
    merge(&[&all], "is not a workspace shard");
    let mut other = grid.to_vec();
    other[3] = "10";
    other.extend(["--shard", "2/3"]);
    workspace_csv(d, "other-2.csv", &other);
    let other = d.join("other-2.csv").to_string_lossy().to_string();
    merge(&[&part("1"), &other, &part("3")], "other settings than");
    merge(&[&part("1"), &other, &part("3")], "tilt_deg (5.0 vs 10.0)");
    let four = d.join("four.csv").to_string_lossy().to_string();
    let mut args = grid.to_vec();
    args.extend(["--shard", "2/4"]);
    workspace_csv(d, "four.csv", &args);
    merge(&[&part("1"), &four, &part("3")], "different runs");
    // A part cut short (a job killed while writing would leave no file; an edited one might).
    let text = std::fs::read_to_string(part("2")).expect("part");
    let cut: Vec<&str> = text.lines().collect();
    let short = d.join("short-2.csv");
    std::fs::write(&short, cut[..cut.len() - 1].join("\n") + "\n").expect("write");
    let short = short.to_string_lossy().to_string();
    merge(
        &[&part("1"), &short, &part("3")],
        "has 332 rows, shard 2/3 has 333 points",
    );
    bad_input(
        &[
            "workspace-merge",
            &part("1"),
            &part("2"),
            &part("3"),
            "--out",
            &part("2"),
        ],
        "is also one of the parts",
    );
    assert!(!d.join("x.csv").exists(), "no output from a failed merge");
}

#[test]
fn trajectory_with_the_elastic_cable_model_reports_unstretched_lengths() {
    let dir = tempfile::tempdir().expect("present");
    let csv = dir.path().join("elastic.csv");
    fn args<'a>(model: &'a str, out: Option<&'a str>) -> Vec<&'a str> {
        let mut a = vec![
            "trajectory",
            "--via",
            "0,0,1",
            "--via",
            "0.5,0.2,1.3",
            "--profile",
            "quintic",
            "--duration",
            "1",
            "--dt",
            "0.05",
            "--json",
            "--cable-model",
            model,
        ];
        if let Some(o) = out {
            a.extend(["--out", o]);
        }
        a
    }
    let ideal = json(&args("ideal", None));
    assert_eq!(ideal["cable_model"], "ideal");
    assert!(ideal["samples"][0].get("unstretched_lengths").is_none());
    let v = json(&args("elastic", Some(csv.to_str().expect("utf-8"))));
    assert_eq!(v["cable_model"], "elastic");
    let samples = v["samples"].as_array().expect("present");
    assert_eq!(samples.len(), 21);
    // The samples are the ideal ones; only the unstretched lengths are added.
    assert_eq!(samples[10]["tensions"], ideal["samples"][10]["tensions"]);
    // seed8's cables: EA = 1e6 N. l / L0 − 1 = τ / EA for every taut cable.
    for s in samples {
        let (l, t, l0) = (
            floats(&s["lengths"]),
            floats(&s["tensions"]),
            floats(&s["unstretched_lengths"]),
        );
        for i in 0..8 {
            assert!(t[i] > 0.0 && l0[i] < l[i], "{t:?} {l:?} {l0:?}");
            let stretch = l[i] / l0[i] - 1.0;
            assert!(
                (stretch - t[i] / 1e6).abs() <= 1e-9 * (t[i] / 1e6),
                "cable {}: {stretch} vs {}",
                i + 1,
                t[i] / 1e6
            );
        }
    }
    // The CSV carries the same numbers in unstretched_length_1..8.
    let text = std::fs::read_to_string(&csv).expect("present");
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().expect("present").split(',').collect();
    let col = header
        .iter()
        .position(|h| *h == "unstretched_length_1")
        .expect("unstretched_length_1 column");
    assert_eq!(header[col + 7], "unstretched_length_8");
    assert_eq!(header.last(), Some(&"status"));
    let last: Vec<&str> = lines.last().expect("present").split(',').collect();
    let l0 = floats(&samples[20]["unstretched_lengths"]);
    let from_csv: f64 = last[col].parse().expect("number");
    assert!((from_csv - l0[0]).abs() < 1e-8, "{from_csv} {}", l0[0]);
}

#[test]
fn trajectory_refuses_the_catenary_model_with_the_reason() {
    for (model, why) in [
        ("catenary", "not for cables accelerating along a motion"),
        ("rubber", "unknown cable model"),
    ] {
        bad_input(
            &[
                "trajectory",
                "--via",
                "0,0,1",
                "--via",
                "0.5,0,1",
                "--cable-model",
                model,
            ],
            why,
        );
    }
}

/// `cdpr trajectory --verify-simulation`: the plan simulated on the robot's elastic cables with
/// its winch limits; `simulation_check` with the documented keys, passed within 1.15× the rigid
/// optimum; the text names it; softer cables (`--stiffness`) take longer; an unreachable tolerance
/// is a failed check (exit 2, the output still written).
#[test]
fn trajectory_verify_simulation_reports_the_check() {
    let v = json(&[
        "trajectory",
        "--task",
        PICK_PLACE,
        "--verify-simulation",
        "--json",
    ]);
    let c = &v["simulation_check"];
    for key in [
        "passed",
        "rounds",
        "slack_events",
        "min_tension",
        "max_tension",
        "max_position_error",
        "max_winch_speed",
        "max_winch_accel",
        "stiffness",
        "damping_ratio",
    ] {
        assert!(c.get(key).is_some(), "simulation_check lacks {key}: {c}");
    }
    assert_eq!(c["passed"], true);
    assert_eq!(c["slack_events"], 0);
    assert_eq!(c["stiffness"].as_f64(), Some(1.0e6));
    assert_eq!(c["damping_ratio"].as_f64(), Some(0.1));
    let rigid = c["rigid_duration"].as_f64().expect("a value");
    let duration = v["duration"].as_f64().expect("a value");
    assert!((rigid - 3.5255).abs() < 1e-3, "{rigid}");
    assert!(duration > rigid && duration <= 1.15 * rigid, "{duration}");
    assert!(c["max_position_error"].as_f64().expect("a value") <= 1e-3);
    assert!(c["min_tension"].as_f64().expect("a value") >= 10.0);
    assert!(c["max_winch_accel"].as_f64().expect("a value") <= 5.0);
    assert_eq!(v["feasible"], true);
    // Without the flag there is no check.
    let plain = json(&["trajectory", "--task", PICK_PLACE, "--dt", "0.01", "--json"]);
    assert!(plain["simulation_check"].is_null());
    let soft = json(&[
        "trajectory",
        "--task",
        PICK_PLACE,
        "--verify-simulation",
        "--stiffness",
        "3e5",
        "--dt",
        "0.01",
        "--json",
    ]);
    assert_eq!(soft["simulation_check"]["passed"], true);
    assert_eq!(soft["simulation_check"]["stiffness"].as_f64(), Some(3.0e5));
    assert!(soft["duration"].as_f64().expect("a value") > duration);
    let out = cdpr(&[
        "trajectory",
        "--task",
        PICK_PLACE,
        "--verify-simulation",
        "--dt",
        "0.01",
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success());
    assert!(
        text.contains("simulation check (EA 1.000e6 N, damping ratio 0.1, lengths control): passed in 1 round"),
        "{text}"
    );
    let out = cdpr(&[
        "trajectory",
        "--task",
        PICK_PLACE,
        "--verify-simulation",
        "--max-tracking-error",
        "1e-7",
        "--dt",
        "0.01",
    ]);
    let (text, err) = (
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr),
    );
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(text.contains("NOT passed after 10 rounds"), "{text}");
    assert!(err.contains("did not pass its simulation check"), "{err}");
}

/// `cdpr simulate --task` applies the task's winch limits by default (flags override them), and
/// with `--verify-simulation` simulates the accepted plan: no slack and within 1 mm, where the
/// rigid optimum on the same winches loses the path.
#[test]
fn simulate_applies_the_task_winch_limits_and_verifies_the_plan() {
    let rigid = json(&[
        "simulate",
        "--task",
        PICK_PLACE,
        "--sample-dt",
        "1",
        "--json",
    ]);
    assert_eq!(rigid["winch_limits"]["max_speed"].as_f64(), Some(2.0));
    assert_eq!(rigid["winch_limits"]["max_accel"].as_f64(), Some(5.0));
    assert!(rigid["simulation_check"].is_null());
    assert!(rigid["max_position_error"].as_f64().expect("a value") > 0.1);
    assert!(!rigid["slack_events"]
        .as_array()
        .expect("a value")
        .is_empty());
    assert!(
        rigid["winch_commands"]["max_accel"]
            .as_f64()
            .expect("a value")
            > 100.0
    );
    let wide = json(&[
        "simulate",
        "--task",
        PICK_PLACE,
        "--winch-speed-max",
        "50",
        "--winch-accel-max",
        "1e6",
        "--sample-dt",
        "1",
        "--json",
    ]);
    assert_eq!(wide["winch_limits"]["max_speed"].as_f64(), Some(50.0));
    assert!(wide["max_position_error"].as_f64().expect("a value") < 1e-3);
    let ok = json(&[
        "simulate",
        "--task",
        PICK_PLACE,
        "--verify-simulation",
        "--sample-dt",
        "1",
        "--json",
    ]);
    assert_eq!(ok["simulation_check"]["passed"], true);
    assert!(ok["slack_events"].as_array().expect("a value").is_empty());
    let err = ok["max_position_error"].as_f64().expect("a value");
    assert!(err < 1e-3, "{err}");
    assert!(
        (err - ok["simulation_check"]["max_position_error"]
            .as_f64()
            .expect("a value"))
        .abs()
            < 1e-9,
        "the simulation is the check's"
    );
    let least = floats(&ok["least_tensions"]);
    assert!(least.iter().all(|t| *t >= 10.0), "{least:?}");
}

#[test]
fn verify_simulation_bad_input_is_one_line_and_exit_2() {
    let t = ["trajectory", "--task", PICK_PLACE, "--verify-simulation"];
    let with = |extra: &[&'static str]| -> Vec<&'static str> {
        t.iter().copied().chain(extra.iter().copied()).collect()
    };
    bad_input(&with(&["--cable-jerk-max", "nan"]), "--cable-jerk-max");
    bad_input(&with(&["--tension-rate-max", "0"]), "--tension-rate-max");
    bad_input(
        &with(&["--max-tracking-error", "-1"]),
        "--max-tracking-error",
    );
    bad_input(&with(&["--cable-jerk-max", "inf"]), "only finite numbers");
    bad_input(&with(&["--stiffness", "0"]), "--stiffness");
    bad_input(&with(&["--damping-ratio", "nan"]), "--damping-ratio");
    bad_input(
        &[
            "trajectory",
            "--task",
            PICK_PLACE,
            "--max-tracking-error",
            "0.001",
        ],
        "criterion of --verify-simulation",
    );
    bad_input(
        &["trajectory", "--task", PICK_PLACE, "--stiffness", "3e5"],
        "add --verify-simulation",
    );
    bad_input(
        &[
            "simulate",
            "--task",
            PICK_PLACE,
            "--verify-simulation",
            "--controller",
            "tensions",
        ],
        "would verify nothing",
    );
}

/// `--cable-model elastic`: the task's winch limits bound what the winches drive, the unstretched
/// lengths `L0 = l / (1 + τ/EA)`. The rigid time-optimal plan fails that check (its tensions jump,
/// so `L0` does: status `winch-speed` / `winch-accel`), the plan verified by simulation passes it,
/// and with the ideal model the limits bound `l` as before (the rigid plan feasible).
#[test]
fn elastic_cables_bound_the_winch_on_the_unstretched_length() {
    let ideal = json(&["trajectory", "--task", PICK_PLACE, "--dt", "0.01", "--json"]);
    assert_eq!(ideal["feasible"], true);
    let rigid = json(&[
        "trajectory",
        "--task",
        PICK_PLACE,
        "--cable-model",
        "elastic",
        "--json",
    ]);
    assert_eq!(rigid["feasible"], false);
    let reason = rigid["infeasible_reason"].as_str().expect("a reason");
    assert!(reason.contains("unstretched length"), "{reason}");
    let statuses: Vec<&str> = rigid["samples"]
        .as_array()
        .expect("samples")
        .iter()
        .map(|s| s["status"].as_str().expect("status"))
        .collect();
    assert!(statuses.contains(&"winch-accel"), "{statuses:?}");
    assert!(statuses
        .iter()
        .all(|s| s.starts_with("winch") || *s == "feasible"));
    let verified = json(&[
        "trajectory",
        "--task",
        PICK_PLACE,
        "--cable-model",
        "elastic",
        "--verify-simulation",
        "--json",
    ]);
    assert_eq!(
        verified["feasible"], true,
        "{}",
        verified["infeasible_reason"]
    );
}

/// The time-optimal report's failed check between grid points is said in the text.
#[test]
fn a_plan_not_verified_between_grid_points_says_so() {
    let out = cdpr(&[
        "trajectory",
        "--task",
        PICK_PLACE,
        "--tension-max",
        "680",
        "--grid",
        "6",
        "--dt",
        "0.01",
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success());
    assert!(
        text.contains("6 rounds") || text.contains("NOT verified between grid points"),
        "{text}"
    );
    assert!(text.contains("NOT verified between grid points"), "{text}");
}

/// The trapezoid and s-curve profiles simulated (their success paths) on the robot's cables with
/// the task's winch limits: the s-curve (continuous acceleration) tracks within 1 mm with no
/// slack cable as planned; the trapezoid's acceleration jumps, so the winches cannot follow its
/// length commands (slack, 0.17 m off), until `--verify-simulation` smooths it (within 1 mm, its
/// duration a few per cent over the closed form's `L/V + V/A`).
#[test]
fn simulate_trapezoid_and_s_curve_plans() {
    let run = |profile: &str, extra: &[&str]| {
        let mut args = vec![
            "simulate",
            "--via",
            "0,0,1",
            "--via",
            "0.9,0,1",
            "--profile",
            profile,
            "--max-speed",
            "0.6",
            "--max-accel",
            "1.5",
            "--tension-min",
            "10",
            "--cable-speed-max",
            "2",
            "--cable-accel-max",
            "5",
            "--sample-dt",
            "0.5",
            "--json",
        ];
        args.extend(extra);
        let v = json(&args);
        assert_eq!(v["profile"], profile);
        assert_eq!(v["status"], "completed");
        assert_eq!(v["winch_limits"]["max_accel"].as_f64(), Some(5.0));
        v
    };
    let closed_form = 0.9 / 0.6 + 0.6 / 1.5;
    let s_curve = run("s-curve", &["--max-jerk", "10"]);
    assert!(s_curve["plan_duration"].as_f64().expect("duration") > closed_form);
    assert!(s_curve["slack_events"]
        .as_array()
        .expect("events")
        .is_empty());
    assert!(s_curve["max_position_error"].as_f64().expect("error") < 1e-3);
    let trapezoid = run("trapezoid", &[]);
    let d = trapezoid["plan_duration"].as_f64().expect("duration");
    assert!((d - closed_form).abs() < 1e-9, "{d}");
    assert!(!trapezoid["slack_events"]
        .as_array()
        .expect("events")
        .is_empty());
    assert!(trapezoid["max_position_error"].as_f64().expect("error") > 0.05);
    let verified = run("trapezoid", &["--verify-simulation"]);
    assert_eq!(verified["simulation_check"]["passed"], true);
    let d = verified["plan_duration"].as_f64().expect("duration");
    assert!(d > closed_form && d < 1.1 * closed_form, "{d}");
    assert!(verified["slack_events"]
        .as_array()
        .expect("events")
        .is_empty());
    assert!(verified["max_position_error"].as_f64().expect("error") < 1e-3);
}

/// `cdpr cable` checks its ranges like every other command (a room-sized cable, real loads) and
/// never prints a result the solver did not reach: each of these was once a NaN, a curve ending
/// at the wrong point, or "did not converge" for an input out of range, with exit 0.
#[test]
fn cable_ranges_are_checked_and_a_result_ends_where_asked() {
    let base = [
        "cable",
        "--from",
        "0,0,3",
        "--to",
        "2,0,0",
        "--linear-density",
        "0.1",
        "--axial-stiffness",
        "1e6",
    ];
    let with = |extra: &[&'static str]| {
        let mut v: Vec<&str> = base.to_vec();
        v.extend_from_slice(extra);
        v
    };
    bad_input(
        &with(&["--tension-at-end", "1e300"]),
        "--tension-at-end: 1e300 is above 1e9",
    );
    bad_input(
        &with(&["--unstretched-length", "1e12"]),
        "--unstretched-length: 1e12 is above 1e5",
    );
    bad_input(
        &with(&["--tension-at-end", "100", "--gravity", "1e4"]),
        "--gravity: 1e4 is above 1e3",
    );
    bad_input(
        &[
            "cable",
            "--from",
            "1.5e4,0,0",
            "--to",
            "0,0,0",
            "--linear-density",
            "0.1",
            "--axial-stiffness",
            "1e6",
            "--tension-at-end",
            "100",
        ],
        "--from: (1.5e4,0,0) m is outside ±1e4 m",
    );
    // The longest cable accepted converges to a curve that ends at --to.
    let v = json(&with(&["--unstretched-length", "1e5", "--json"]));
    let profile = v["profile"].as_array().expect("profile");
    let last = floats(profile.last().expect("a point"));
    assert!(
        (last[0] - 2.0).abs() < 1e-6 && last[2].abs() < 1e-6,
        "{last:?}"
    );
    assert!(v["horizontal_force"].as_f64().expect("H").is_finite());
}

/// `solve --obstacles`: the collisions in the JSON and the text, exit status 2, the least
/// clearance when free; bad obstacles files are one line each.
#[test]
fn solve_with_obstacles_names_what_collides() {
    let dir = tempfile::tempdir().expect("temp dir");
    let rack = dir.path().join("rack.toml");
    std::fs::write(
        &rack,
        "clearance = 0.05\n[[obstacle]]\nname = \"rack A\"\ncenter = [-1.6, -1.9, 2.1]\nsize = [0.3, 0.3, 0.3]\n",
    )
    .expect("write");
    let rack = rack.to_str().expect("utf-8");
    let out = cdpr(&["solve", "--obstacles", rack, "--json"]);
    assert_eq!(out.status.code(), Some(2));
    let v: Value = serde_json::from_slice(&out.stdout).expect("the document is printed");
    let c = &v["collisions"];
    assert_eq!(c.as_array().map(Vec::len), Some(1), "{c}");
    assert_eq!(
        (c[0]["cable"].as_u64(), c[0]["obstacle"].as_str()),
        (Some(1), Some("rack A"))
    );
    assert!(c[0]["distance"].as_f64().is_some_and(|d| d < -0.1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("collision: cable 1 hits 'rack A'"));
    // Over the warehouse bay's machine: free, the fingers' underside (2.0 - 0.5 m) 0.3 m above
    // its top (1.2 m).
    let over = [
        "solve",
        "--position",
        "0,0,2",
        "--obstacles",
        "assets/rooms/warehouse.toml",
    ];
    let v = json(&[&over[..], &["--json"]].concat());
    assert_eq!(v["collisions"].as_array().map(Vec::len), Some(0));
    let least = v["min_clearance"].as_f64().expect("a number");
    assert!((least - 0.3).abs() < 1e-9, "{least}");
    // Without obstacles the key is there, empty, and the clearance is not.
    let v = json(&["solve", "--json"]);
    assert_eq!(v["collisions"], Value::Array(Vec::new()));
    assert!(v.get("min_clearance").is_none());
    let text = cdpr(&over);
    let text = String::from_utf8_lossy(&text.stdout);
    assert!(
        text.contains("no collision; least clearance to an obstacle 0.300 m"),
        "{text}"
    );
    let bad = dir.path().join("bad.toml");
    std::fs::write(
        &bad,
        "[[obstacle]]\ncenter = [0, 0, 0]\nsize = [1, -1, 1]\n",
    )
    .expect("write");
    bad_input(
        &["solve", "--obstacles", bad.to_str().expect("utf-8")],
        "size y must be a positive length",
    );
    bad_input(
        &["solve", "--obstacles", "no/such.toml"],
        "cannot read obstacles file",
    );
    bad_input(&["solve", "--clearance", "0.1"], "give --obstacles");
}

/// `cdpr plan` times two candidate paths in the warehouse bay (the shortest, and the looser one
/// from before the partial shortcuts); `--prefer fastest` (the default) keeps the one whose
/// motion is shorter in time, `--prefer shortest` the shortest path; anything else is refused.
#[test]
fn plan_keeps_the_preferred_candidate_path() {
    let args = [
        "plan",
        "--task",
        "assets/tasks/warehouse.toml",
        "--dt",
        "0.01",
        "--json",
    ];
    let fastest = json(&args);
    let shortest = json(&[&args[..], &["--prefer", "shortest"]].concat());
    let candidates = fastest["candidates"].as_array().expect("candidates");
    assert_eq!(candidates.len(), 2, "{candidates:?}");
    assert_eq!(shortest["candidates"], fastest["candidates"]);
    let length = |k: usize| candidates[k]["path_length"].as_f64().unwrap_or(f64::NAN);
    let duration = |k: usize| candidates[k]["duration"].as_f64().unwrap_or(f64::NAN);
    assert!(length(0) < length(1), "{candidates:?}");
    let chosen = fastest["chosen"].as_u64().expect("chosen") as usize;
    assert!(duration(chosen) <= duration(1 - chosen), "{candidates:?}");
    assert_eq!(
        fastest["trajectory"]["duration"].as_f64(),
        Some(duration(chosen))
    );
    assert_eq!(fastest["path_length"].as_f64(), Some(length(chosen)));
    assert_eq!(shortest["chosen"].as_u64(), Some(0));
    assert_eq!(shortest["path_length"].as_f64(), Some(length(0)));
    assert_eq!(
        shortest["trajectory"]["duration"].as_f64(),
        Some(duration(0))
    );
    bad_input(
        &[
            "plan",
            "--task",
            "assets/tasks/warehouse.toml",
            "--prefer",
            "cheapest",
        ],
        "--prefer: 'cheapest' is neither fastest nor shortest",
    );
}

/// `cdpr plan --verify-simulation` verifies the timed path on the robot's elastic cables with
/// its winch limits (it used to be accepted and ignored): the document carries the passed
/// check, the simulated winch commands stay within the task's 2 m/s and 5 m/s², and the task it
/// writes asks for the same verification when replayed.
#[test]
fn plan_verifies_its_motion_by_simulation() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("verified.toml");
    let out = out.to_str().expect("utf-8");
    let v = json(&[
        "plan",
        "--task",
        "assets/tasks/warehouse.toml",
        "--verify-simulation",
        "--dt",
        "0.01",
        "--json",
        "--out",
        out,
    ]);
    let t = &v["trajectory"];
    let c = &t["simulation_check"];
    assert_eq!(c["passed"], Value::Bool(true), "{c}");
    assert_eq!(c["slack_events"].as_u64(), Some(0));
    assert!(
        c["max_winch_speed"].as_f64().is_some_and(|x| x <= 2.0),
        "{c}"
    );
    assert!(
        c["max_winch_accel"].as_f64().is_some_and(|x| x <= 5.0),
        "{c}"
    );
    assert!(
        c["max_position_error"].as_f64().is_some_and(|x| x <= 1e-3),
        "{c}"
    );
    let (verified, rigid) = (t["duration"].as_f64(), c["rigid_duration"].as_f64());
    assert!(
        verified.zip(rigid).is_some_and(|(a, b)| a > b),
        "{verified:?} {rigid:?}"
    );
    let text = std::fs::read_to_string(out).expect("the task");
    assert!(text.contains("verify_simulation = true"), "{text}");
    let out = cdpr(&[
        "plan",
        "--task",
        "assets/tasks/warehouse.toml",
        "--verify-simulation",
        "--dt",
        "0.01",
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{text}");
    assert!(
        text.contains(
            "simulation check (EA 1.000e6 N, damping ratio 0.1, lengths control): passed"
        ),
        "{text}"
    );
}

/// `cdpr plan`: the warehouse task around its machine (found, every key of the document, the
/// timed motion clear of the obstacles), the same path for the same seed, the task it writes
/// replays with `cdpr trajectory`, and the one-line errors.
#[test]
fn plan_finds_a_timed_path_around_the_machine() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("planned.toml");
    let out = out.to_str().expect("utf-8");
    let args = [
        "plan",
        "--task",
        "assets/tasks/warehouse.toml",
        "--seed",
        "3",
        "--dt",
        "0.01",
        "--json",
    ];
    let v = json(&[&args[..], &["--out", out]].concat());
    for key in [
        "robot",
        "found",
        "reason",
        "path",
        "path_length",
        "min_clearance",
        "clearance",
        "obstacles",
        "planning_time_s",
        "validity_checks",
        "trajectory",
    ] {
        assert!(v.get(key).is_some(), "{key} missing");
    }
    assert_eq!(v["found"], Value::Bool(true));
    assert_eq!(v["obstacles"].as_u64(), Some(3));
    let path = v["path"].as_array().expect("waypoints");
    assert!(
        path.len() >= 3,
        "the straight move hits the machine: {path:?}"
    );
    assert_eq!(floats(&path[0]["position"]), [-1.5, -1.0, 0.7]);
    assert_eq!(floats(&path[path.len() - 1]["position"]), [1.5, 1.0, 0.7]);
    let least = v["min_clearance"].as_f64().expect("a number");
    assert!(
        least >= 0.05 - 1e-9,
        "the timed motion keeps the clearance: {least}"
    );
    let t = &v["trajectory"];
    assert_eq!(t["profile"].as_str(), Some("time-optimal"));
    assert_eq!(t["feasible"], Value::Bool(true));
    assert!(v["path_length"].as_f64().is_some_and(|l| l > 3.6));
    let again = json(&args);
    assert_eq!(again["path"], v["path"]);
    // The written task replays: the same vias, the same duration.
    let replay = json(&["trajectory", "--task", out, "--dt", "0.01", "--json"]);
    let (d0, d1) = (t["duration"].as_f64(), replay["duration"].as_f64());
    assert!(
        d0.zip(d1).is_some_and(|(a, b)| (a - b).abs() < 1e-9),
        "{d0:?} {d1:?}"
    );
    let text = std::fs::read_to_string(out).expect("the task");
    assert!(text.contains("[[obstacle]]") && text.contains("name = \"machine\""));
    // The motion rests at the ends and passes through the planner's waypoints on blended
    // corners, except where a blend narrowed below 1 cm (a stop): the segments run from stop to
    // stop and name the vias they pass through; the written task says so per via.
    let inner = &path[1..path.len() - 1];
    let through: Vec<u64> = (2..path.len() as u64)
        .filter(|&k| path[k as usize - 1]["stop"] == Value::Bool(false))
        .collect();
    assert!(2 * through.len() >= inner.len(), "{path:?}");
    for w in inner {
        match w["stop"].as_bool() {
            Some(false) => assert!(w["blend"].as_f64().is_some_and(|b| b >= 0.01), "{w}"),
            _ => assert_eq!(w["blend"], Value::Null),
        }
    }
    assert_eq!(path[0]["stop"], Value::Bool(true));
    assert_eq!(path[0]["blend"], Value::Null);
    let segments = t["segments"].as_array().expect("segments");
    assert_eq!(segments.len(), 1 + inner.len() - through.len());
    let named: Vec<u64> = segments
        .iter()
        .flat_map(|s| s["through_vias"].as_array().cloned().unwrap_or_default())
        .filter_map(|v| v.as_u64())
        .collect();
    assert_eq!(named, through);
    assert_eq!(text.matches("stop = false").count(), through.len());
    let resting = dir.path().join("resting.toml");
    let stops: String = text
        .lines()
        .filter(|l| !l.starts_with("stop = ") && !l.starts_with("blend = "))
        .map(|l| format!("{l}\n"))
        .collect();
    std::fs::write(&resting, stops).expect("write");
    let rest = json(&[
        "trajectory",
        "--task",
        resting.to_str().expect("utf-8"),
        "--dt",
        "0.01",
        "--json",
    ]);
    assert_eq!(rest["feasible"], Value::Bool(true));
    assert_eq!(rest["first_collision"], Value::Null);
    let (through_s, rest_s) = (d0.unwrap_or(0.0), rest["duration"].as_f64().unwrap_or(0.0));
    assert!(through_s < rest_s, "{through_s} vs {rest_s}");
    assert_eq!(replay["first_collision"], Value::Null);
    // A start in collision, a missing goal, a profile.
    bad_input(
        &[
            "plan",
            "--task",
            "assets/tasks/warehouse.toml",
            "--from",
            "0,0,1.4",
            "--to",
            "1,1,1",
        ],
        "not both",
    );
    bad_input(
        &[
            "plan",
            "--from",
            "0,0,1.5",
            "--to",
            "1.5,1,0.7",
            "--obstacles",
            "assets/rooms/warehouse.toml",
        ],
        "finger 1 hits 'machine' (-0.200 m)",
    );
    bad_input(&["plan", "--from", "0,0,1.5"], "--to");
    bad_input(
        &[
            "plan",
            "--task",
            "assets/tasks/warehouse.toml",
            "--profile",
            "quintic",
        ],
        "time-optimal",
    );
}

/// `workspace --obstacles`: the colliding points are counted and marked (CSV column, JSON key),
/// and each marked point is one where `solve --obstacles` reports a collision (and an unmarked
/// feasible one is free).
#[test]
fn workspace_marks_the_points_where_something_collides() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("ws.json");
    let room = "assets/rooms/warehouse.toml";
    let v = json(&[
        "workspace",
        "--resolution",
        "8",
        "--feasibility-only",
        "--obstacles",
        room,
        "--json",
        "--out",
        out.to_str().expect("utf-8"),
    ]);
    let colliding = v["colliding"].as_u64().expect("a count");
    assert!(colliding > 0, "{v}");
    let doc: Value =
        serde_json::from_str(&std::fs::read_to_string(&out).expect("written")).expect("json");
    let points = doc["points"].as_array().expect("points");
    let marked: Vec<&Value> = points
        .iter()
        .filter(|p| p["collision"] == Value::Bool(true))
        .collect();
    assert_eq!(marked.len() as u64, colliding);
    let free: Vec<&Value> = points
        .iter()
        .filter(|p| p["feasible"] == Value::Bool(true) && p["collision"] == Value::Bool(false))
        .collect();
    let at = |p: &Value| {
        let x = floats(&p["position"]);
        format!("{},{},{}", x[0], x[1], x[2])
    };
    for p in marked.iter().take(3) {
        let o = cdpr(&["solve", "--position", &at(p), "--obstacles", room]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            err.contains("collision") || err.contains("outside"),
            "{}: {err}",
            at(p)
        );
    }
    for p in free.iter().take(3) {
        let o = cdpr(&["solve", "--position", &at(p), "--obstacles", room]);
        assert!(
            o.status.success(),
            "{}: {}",
            at(p),
            String::from_utf8_lossy(&o.stderr)
        );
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

/// `workspace-merge` parses every field of every row (#23 item 5): a changed coordinate, swapped
/// rows, a NaN margin, a 5000-digit number or a flag that is not 0/1 is one line and exit 2, and
/// nothing is written; the untouched parts still merge into the unsharded CSV.
#[test]
fn workspace_merge_refuses_edited_rows() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = |name: &str| dir.path().join(name).display().to_string();
    for k in 1..=2 {
        let shard = format!("{k}/2");
        let out = path(&format!("part-{k}.csv"));
        let o = cdpr(&[
            "workspace",
            "--resolution",
            "6",
            "--shard",
            &shard,
            "--out",
            &out,
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let original = std::fs::read_to_string(path("part-1.csv")).expect("part 1");
    let lines: Vec<&str> = original.lines().collect();
    // Lines 0 and 1 are the shard line and the header; rows from line 2 on.
    let edit = |f: &dyn Fn(&mut Vec<String>)| {
        let mut l: Vec<String> = lines.iter().map(|s| s.to_string()).collect();
        f(&mut l);
        std::fs::write(path("part-1.csv"), l.join("\n") + "\n").expect("write");
    };
    let field = |l: &mut Vec<String>, row: usize, k: usize, v: &str| {
        let mut f: Vec<String> = l[row + 2].split(',').map(String::from).collect();
        f[k] = v.to_string();
        l[row + 2] = f.join(",");
    };
    let merged = path("all.csv");
    let merge = [&path("part-1.csv"), &path("part-2.csv"), "--out", &merged];
    let run = |says: &str| {
        let mut args = vec!["workspace-merge"];
        args.extend_from_slice(&merge);
        bad_input(&args, says);
        assert!(!std::path::Path::new(&merged).exists(), "nothing written");
    };
    edit(&|l| field(l, 0, 0, "-2.915000"));
    run("row 1: x = -2.915 is not grid point 0's x");
    edit(&|l| l.swap(2, 3));
    run("row 1: x = ");
    edit(&|l| field(l, 4, 5, "nan"));
    run("row 5: margin_n 'nan' is not a finite number");
    edit(&|l| field(l, 4, 7, &"9".repeat(5000)));
    run("row 5: min_cable_distance_m has 5000 characters");
    edit(&|l| field(l, 3, 4, "2"));
    run("row 4: feasible '2' is not 0 or 1");
    std::fs::write(path("part-1.csv"), &original).expect("restore");
    let mut args = vec!["workspace-merge"];
    args.extend_from_slice(&merge);
    let o = cdpr(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

/// Degenerate motions get one answer (#23 item 8): two vias a nanometre apart are the same pose
/// for every profile, and a simulated duration shorter than one step is refused (it ran a whole
/// step past what was asked).
#[test]
fn degenerate_motions_get_one_answer() {
    for profile in ["quintic", "trapezoid", "s-curve", "time-optimal"] {
        let mut args = vec![
            "trajectory",
            "--via",
            "0,0,1",
            "--via",
            "0,0,1.000000001",
            "--profile",
            profile,
        ];
        if profile != "quintic" && profile != "time-optimal" {
            args.extend_from_slice(&["--max-speed", "1", "--max-accel", "2"]);
        }
        if profile == "s-curve" {
            args.extend_from_slice(&["--max-jerk", "10"]);
        }
        bad_input(&args, "poses 1 and 2 of the path are the same");
    }
    bad_input(
        &["simulate", "--hold", "--duration", "0.0001"],
        "--duration 0.0001 s is shorter than one integration step (--dt 0.0005 s)",
    );
}

/// `cdpr plan`'s own flags are checked at the boundary, one line each.
#[test]
fn plan_flags_are_checked() {
    let task = "assets/tasks/warehouse.toml";
    bad_input(
        &["plan", "--task", task, "--time-limit", "nan"],
        "--time-limit: entry 1 is nan",
    );
    bad_input(
        &["plan", "--task", task, "--time-limit", "0"],
        "--time-limit: 0 is outside",
    );
    bad_input(
        &["plan", "--task", task, "--clearance", "20"],
        "--clearance: 20 is outside",
    );
    bad_input(
        &["plan", "--from", "0,0,nan", "--to", "1,1,1"],
        "--from: entry 3 is nan",
    );
    bad_input(
        &["plan", "--from", "0,0", "--to", "1,1,1"],
        "--from needs X,Y,Z",
    );
    bad_input(&["plan", "--task", task, "--seed", "-1"], "--seed");
}

/// `--pass-through`: every interior via is passed through (one segment naming them), faster than
/// resting at each, feasible at every sample; a trapezoid refuses it, and a task's via flags are
/// checked (one line, exit 2).
#[test]
fn trajectory_pass_through_vias() {
    let task = [
        "trajectory",
        "--task",
        "assets/tasks/pick_place.toml",
        "--dt",
        "0.01",
    ];
    let rest = json(&[&task[..], &["--json"]].concat());
    let through = json(&[&task[..], &["--json", "--pass-through"]].concat());
    assert_eq!(through["feasible"], Value::Bool(true));
    let segs = through["segments"].as_array().expect("segments");
    assert_eq!(segs.len(), 1);
    assert_eq!(segs[0]["through_vias"], serde_json::json!([2, 3]));
    assert_eq!(rest["segments"].as_array().map(Vec::len), Some(3));
    assert_eq!(rest["segments"][1]["through_vias"], serde_json::json!([]));
    let (a, b) = (
        through["duration"].as_f64().unwrap_or(f64::NAN),
        rest["duration"].as_f64().unwrap_or(f64::NAN),
    );
    assert!(a < 0.97 * b && a > 0.8 * b, "{a} vs {b}");
    // Text: the table names the vias passed through.
    let out = cdpr(&[&task[..], &["--pass-through"]].concat());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("passes through") && text.contains("vias 2, 3"),
        "{text}"
    );
    bad_input(
        &[
            "trajectory",
            "--via",
            "0,0,1",
            "--via",
            "1,0,1",
            "--via",
            "1,1,1",
            "--profile",
            "trapezoid",
            "--max-speed",
            "1",
            "--max-accel",
            "1",
            "--pass-through",
        ],
        "segment 1 passes through a via (stop = false)",
    );
    let dir = tempfile::tempdir().expect("temp dir");
    for (vias, needle) in [
        ("[[via]]\nposition = [0.0, 0.0, 1.0]\nstop = false\n[[via]]\nposition = [1.0, 0.0, 1.0]\n",
         "via 1: the first and last via always stop"),
        ("[[via]]\nposition = [0.0, 0.0, 1.0]\n[[via]]\nposition = [1.0, 0.0, 1.0]\nblend = 0.2\n[[via]]\nposition = [1.0, 1.0, 1.0]\n",
         "via 2: blend applies to a via passed through"),
        ("[[via]]\nposition = [0.0, 0.0, 1.0]\n[[via]]\nposition = [1.0, 0.0, 1.0]\nstop = false\nblend = -1.0\n[[via]]\nposition = [1.0, 1.0, 1.0]\n",
         "via 2: the blend distance must be a positive number of metres"),
    ] {
        let f = dir.path().join("t.toml");
        std::fs::write(&f, format!("profile = \"time-optimal\"\n{vias}")).expect("write");
        bad_input(&["trajectory", "--task", f.to_str().expect("utf-8")], needle);
    }
}

/// Mesh obstacles from the command line: the tank (an OBJ relative to its obstacles file) is hit
/// by the platform and fingers below its top and clears them by 0.1 m above it (JSON `min_clearance`); a bad
/// mesh is one line and exit 2, nothing written.
#[test]
fn mesh_obstacles_are_judged_and_bad_meshes_refused() {
    let tank = "assets/rooms/tank.toml";
    let free = json(&[
        "solve",
        "--position",
        "1.5,-1.5,1.8",
        "--obstacles",
        tank,
        "--json",
    ]);
    let least = free["min_clearance"].as_f64().unwrap_or(f64::NAN);
    assert!((least - 0.1).abs() < 1e-9, "{least}");
    assert_eq!(free["collisions"], serde_json::json!([]));
    let out = cdpr(&[
        "solve",
        "--position",
        "1.5,-1.5,1.0",
        "--obstacles",
        tank,
        "--json",
    ]);
    assert_eq!(out.status.code(), Some(2));
    let hit: Value = serde_json::from_slice(&out.stdout).unwrap_or(Value::Null);
    let bodies: Vec<&str> = hit["collisions"]
        .as_array()
        .map(|a| a.iter().filter_map(|c| c["body"].as_str()).collect())
        .unwrap_or_default();
    // The platform (z 0.7 … 1.3 m) and the fingers below it all reach into the 1.2 m tank.
    assert_eq!(bodies, ["platform", "finger 1", "finger 2"]);
    let dir = tempfile::tempdir().expect("temp dir");
    for (spec, needle) in [
        (
            "mesh = \"nowhere.stl\"",
            "obstacle 'm': cannot read mesh file",
        ),
        ("mesh = \"m.stl\"", "neither a binary STL"),
        ("mesh = \"m.stl\"\nsize = [1, 1, 1]", "not both"),
    ] {
        std::fs::write(dir.path().join("m.stl"), b"garbage, not a mesh").expect("write");
        let f = dir.path().join("room.toml");
        std::fs::write(&f, format!("[[obstacle]]\nname = \"m\"\n{spec}\n")).expect("write");
        let out = dir.path().join("shot.png");
        bad_input(
            &[
                "snapshot",
                "--obstacles",
                f.to_str().expect("utf-8"),
                "--out",
                out.to_str().expect("utf-8"),
            ],
            needle,
        );
        assert!(!out.exists());
    }
}

/// The verdict of a timed motion does not depend on `--dt` (#23 item 6): a 3 m quintic in 0.5 s
/// sampled every 0.5 s (two samples, both at rest) is infeasible at the time the default 1 ms
/// sampling finds, said to be between the samples; a 1 m move in 0.5 ms is infeasible; a slow
/// move sampled coarsely is feasible and says it was checked between the samples.
#[test]
fn the_trajectory_verdict_does_not_depend_on_the_sampling() {
    let fast = [
        "trajectory",
        "--via",
        "0,0,1",
        "--via",
        "3,0,1",
        "--duration",
        "0.5",
        "--json",
    ];
    let fine = json(&fast);
    let coarse = json(&[&fast[..], &["--dt", "0.5"]].concat());
    assert_eq!(fine["feasible"], Value::Bool(false));
    assert_eq!(fine["checked_every"], Value::Null);
    assert_eq!(coarse["feasible"], Value::Bool(false));
    assert_eq!(coarse["checked_every"].as_f64(), Some(1e-3));
    assert_eq!(coarse["samples"].as_array().map(Vec::len), Some(2));
    let (t_fine, t_coarse) = (
        fine["first_infeasible_time"].as_f64().unwrap_or(f64::NAN),
        coarse["first_infeasible_time"].as_f64().unwrap_or(f64::NAN),
    );
    assert!((t_fine - t_coarse).abs() < 1e-9, "{t_fine} vs {t_coarse}");
    assert!(coarse["infeasible_reason"]
        .as_str()
        .is_some_and(|r| r.contains("between the samples")));
    let blink = json(&[
        "trajectory",
        "--via",
        "0,0,1",
        "--via",
        "1,0,1",
        "--duration",
        "0.0005",
        "--json",
    ]);
    assert_eq!(blink["feasible"], Value::Bool(false));
    assert_eq!(blink["checked_every"].as_f64(), Some(5e-6));
    let slow = json(&[
        "trajectory",
        "--via",
        "0,0,1",
        "--via",
        "1,0,1",
        "--duration",
        "3",
        "--dt",
        "0.5",
        "--json",
    ]);
    assert_eq!(slow["feasible"], Value::Bool(true));
    assert_eq!(slow["checked_every"].as_f64(), Some(1e-3));
    let out = cdpr(&[
        "trajectory",
        "--via",
        "0,0,1",
        "--via",
        "1,0,1",
        "--duration",
        "3",
        "--dt",
        "0.5",
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("feasible at every sample and between them (checked every 1.000e-3 s"),
        "{text}"
    );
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

/// Bounded memory (#23 item 3): the JSON documents are streamed sample by sample (the text is
/// the whole document's: stdout and `--out FILE.json` agree), and a run whose samples would not
/// fit is refused before it starts, under an address-space limit (`ulimit -v`), with one line
/// saying what it would need; no temporary is left. Before, `--json` took ~6.4 KB a sample as a
/// JSON tree and aborted under a limit ("memory allocation ... failed", exit 134).
#[test]
fn long_motions_stream_their_json_and_refuse_what_would_not_fit() {
    let dir = tempfile::tempdir().expect("temp dir");
    let file = dir.path().join("t.json");
    let args = [
        "trajectory",
        "--task",
        "assets/tasks/pick_place.toml",
        "--dt",
        "0.01",
    ];
    let out = cdpr(&[&args[..], &["--json"]].concat());
    assert!(out.status.success());
    let written = cdpr(&[&args[..], &["--out", file.to_str().expect("utf-8")]].concat());
    assert!(written.status.success());
    let text = std::fs::read(&file).expect("the file");
    assert_eq!(
        out.stdout, text,
        "stdout and the file are the same document"
    );
    let doc: Value = serde_json::from_slice(&text).expect("valid JSON");
    assert_eq!(doc["samples"].as_array().map(Vec::len), Some(354));
    let bin = env!("CARGO_BIN_EXE_cdpr");
    let limited = |cmd: &str| {
        Command::new("bash")
            .arg("-c")
            .arg(format!("ulimit -v 1500000; exec {bin} {cmd}"))
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()
            .expect("bash runs")
    };
    let big = dir.path().join("big.json");
    for (cmd, needle) in [
        (
            format!(
                "simulate --hold --position 0,0,1 --duration 3600 --sample-dt 5e-4 --out {}",
                big.display()
            ),
            "7200002 simulation samples would need about",
        ),
        (
            "trajectory --via 0,0,1 --via 1,0,1 --duration 4000 --dt 1e-3 --json".to_string(),
            "4000002 samples would need about",
        ),
    ] {
        let o = limited(&cmd);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{cmd}: {err}");
        assert!(
            err.contains(needle) && err.lines().count() == 1,
            "{cmd}: {err}"
        );
        assert!(o.stdout.is_empty());
    }
    let left: Vec<_> = std::fs::read_dir(dir.path())
        .expect("dir")
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().to_string())
        .filter(|n| n.contains("big"))
        .collect();
    assert!(left.is_empty(), "{left:?}");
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
