//! `cdpr trajectory`: documented keys, task files, profiles, pass-through vias, checks between samples, streaming.

use super::*;

/// `cdpr trajectory` over the 1 m move from (0, 0, 1) to (1, 0, 1) m, then `extra`.
fn one_metre<'a>(extra: &[&'a str]) -> Vec<&'a str> {
    let mut args = vec!["trajectory", "--via", "0,0,1", "--via", "1,0,1"];
    args.extend_from_slice(extra);
    args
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
    bad_input(&one_metre(&["--duration", "0"]), "--duration");
    bad_input(&one_metre(&["--duration", "-1"]), "--duration");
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
    bad_input(&one_metre(&["--profile", "trapezoid"]), "speed limit");
    bad_input(&one_metre(&["--profile", "fast"]), "unknown profile");
    bad_input(&one_metre(&["--max-jerk", "5"]), "s-curve");
    bad_input(&one_metre(&["--cable-speed-max", "0"]), "--cable-speed-max");
    bad_input(&one_metre(&["--dt", "nan"]), "--dt");
    bad_input(&one_metre(&["--out", "x.txt"]), ".csv or .json");
    bad_input(
        &["trajectory", "--task", "/nonexistent/task.toml"],
        "cannot read task file",
    );
    bad_input(&one_metre(&["--payload", "-5"]), "payload");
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
        &one_metre(&[
            "--via",
            "1,1,1",
            "--profile",
            "trapezoid",
            "--max-speed",
            "1",
            "--max-accel",
            "1",
            "--pass-through",
        ]),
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
    let blink = json(&one_metre(&["--duration", "0.0005", "--json"]));
    assert_eq!(blink["feasible"], Value::Bool(false));
    assert_eq!(blink["checked_every"].as_f64(), Some(5e-6));
    let slow = json(&one_metre(&["--duration", "3", "--dt", "0.5", "--json"]));
    assert_eq!(slow["feasible"], Value::Bool(true));
    assert_eq!(slow["checked_every"].as_f64(), Some(1e-3));
    let out = cdpr(&one_metre(&["--duration", "3", "--dt", "0.5"]));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("feasible at every sample and between them (checked every 1.000e-3 s"),
        "{text}"
    );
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
