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
    assert!(
        err.lines().count() <= 3,
        "{args:?}: more than one short message: {err}"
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
