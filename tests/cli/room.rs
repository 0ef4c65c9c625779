//! Obstacles and `cdpr plan`: collisions named, meshes, planned paths, candidates, verification, flags.

use super::*;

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

/// `cdpr plan`'s own flags are checked at the boundary, one line each.
#[test]
fn plan_flags_are_checked() {
    let task = "assets/tasks/warehouse.toml";
    for (args, says) in [
        (
            &["--task", task, "--time-limit", "nan"][..],
            "--time-limit: entry 1 is nan",
        ),
        (
            &["--task", task, "--time-limit", "0"],
            "--time-limit: 0 is outside",
        ),
        (
            &["--task", task, "--clearance", "20"],
            "--clearance: 20 is outside",
        ),
        (
            &["--from", "0,0,nan", "--to", "1,1,1"],
            "--from: entry 3 is nan",
        ),
        (&["--from", "0,0", "--to", "1,1,1"], "--from needs X,Y,Z"),
        (&["--task", task, "--seed", "-1"], "--seed"),
        (
            &["--task", task, "--restarts", "0"],
            "--restarts must be 1 to 64 searches, got 0",
        ),
        (
            &["--task", task, "--restarts", "2.5"],
            "--restarts must be a whole number of searches",
        ),
    ] {
        bad_input(&[&["plan"][..], args].concat(), says);
    }
}

/// `--restarts N` runs N searches and keeps the shortest path: from pick to place in the bay
/// with seed 4, the first search goes the long way (5.016 m) and three find 4.642 m; the checks
/// of all the searches count.
#[test]
fn plan_restarts_keep_the_shortest_of_several_searches() {
    let run = |restarts: &str| {
        json(&[
            "plan",
            "--from",
            "-1.5,-1,0.7",
            "--to",
            "1.5,1,0.7",
            "--obstacles",
            "assets/rooms/warehouse.toml",
            "--seed",
            "4",
            "--restarts",
            restarts,
            "--dt",
            "0.01",
            "--prefer",
            "shortest",
            "--json",
        ])
    };
    let (one, three) = (run("1"), run("3"));
    let length = |v: &serde_json::Value| v["path_length"].as_f64().expect("a length");
    let checks = |v: &serde_json::Value| v["validity_checks"].as_u64().expect("a count");
    assert!(one["found"] == true && three["found"] == true);
    assert!(
        length(&three) < 0.97 * length(&one),
        "{} vs {}",
        length(&three),
        length(&one)
    );
    assert!(checks(&three) > 2 * checks(&one));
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
