//! `cdpr solve`, `fk`, `grasp`, `robot` and `sweep`: text and JSON output, the seed's values, one load rule.

use super::*;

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
