//! `cdpr cable` and the cable models in `solve`, `sweep` and `workspace`: the catenary against its closed form, ranges.

use super::*;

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
