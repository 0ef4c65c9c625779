//! `cdpr simulate` and `--verify-simulation`: the hold, plans, winch limits, outputs, divergence and bad input.

use super::*;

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
        "1e-9",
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
    assert!(rigid["max_position_error"].as_f64().expect("a value") > 0.01);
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
/// slack cable as planned; the trapezoid's acceleration jumps, so its length commands ask the
/// winches for 314 m/s² (the winches, limited to 5 m/s², lag: 0.85 mm off), until
/// `--verify-simulation` smooths it (2.2 m/s², 45 nm off, its duration a few per cent over the
/// closed form's `L/V + V/A`).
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
    let accel = |v: &serde_json::Value| v["winch_commands"]["max_accel"].as_f64().expect("accel");
    assert!(accel(&trapezoid) > 100.0, "{trapezoid}");
    assert!(trapezoid["max_position_error"].as_f64().expect("error") > 2e-4);
    let verified = run("trapezoid", &["--verify-simulation"]);
    assert_eq!(verified["simulation_check"]["passed"], true);
    let d = verified["plan_duration"].as_f64().expect("duration");
    assert!(d > closed_form && d < 1.1 * closed_form, "{d}");
    assert!(verified["slack_events"]
        .as_array()
        .expect("events")
        .is_empty());
    assert!(verified["max_position_error"].as_f64().expect("error") < 1e-6);
    assert!(accel(&verified) <= 5.0, "{verified}");
}
