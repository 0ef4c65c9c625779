//! The Motion section driven through the panel: waypoints, Compute, the timeline, Simulate, and
//! the task file (a module of `tests/ui.rs`, so it shares its harnesses and link).

use super::{run_until, slider, tall_harness};
use cdpr::core::trajectory::{index_at, Via};
use cdpr::ui::motion::{JobStatus, Source};
use cdpr::ui::ViewerState;
use egui_kittest::kittest::Queryable;

fn via(position: [f64; 3], yaw: f64) -> Via {
    Via {
        name: None,
        position,
        rpy: [0.0, 0.0, yaw],
        duration: None,
        stop: None,
        blend: None,
    }
}

fn open_motion(h: &mut egui_kittest::Harness<'static, ViewerState>) {
    h.run();
    h.get_by_label("Motion").click();
    h.run();
}

fn plan_done(s: &ViewerState) -> bool {
    !s.motion.plan_running()
}

#[test]
fn waypoints_compute_and_a_scrub_show_the_trajectory_sample_at_that_time() {
    let mut h = tall_harness(ViewerState::seed());
    open_motion(&mut h);
    // Three waypoints from the panel's pose: home, then two poses set with the sliders.
    h.get_by_label("Add current pose").click();
    h.run();
    slider(&h, "x (m)").set_value_accesskit(1.0);
    slider(&h, "z (m)").set_value_accesskit(1.5);
    h.run();
    h.get_by_label("Add current pose").click();
    h.run();
    slider(&h, "yaw (°)").set_value_accesskit(20.0);
    slider(&h, "y (m)").set_value_accesskit(-0.5);
    h.run();
    h.get_by_label("Add current pose").click();
    h.run();
    let vias: Vec<([f64; 3], [f64; 3])> = h
        .state()
        .motion
        .task
        .vias
        .iter()
        .map(|v| (v.position, v.rpy))
        .collect();
    assert_eq!(
        vias,
        [
            ([0.0, 0.0, 1.0], [0.0; 3]),
            ([1.0, 0.0, 1.5], [0.0; 3]),
            ([1.0, -0.5, 1.5], [0.0, 0.0, 20.0]),
        ]
    );
    // Reorder: the selected (last) one up, then back down.
    h.get_by_label("Up").click();
    h.run();
    assert_eq!(h.state().motion.task.vias[1].position, [1.0, -0.5, 1.5]);
    h.get_by_label("Down").click();
    h.run();
    assert_eq!(h.state().motion.task.vias[2].position, [1.0, -0.5, 1.5]);
    // Quintic, 2 s per segment (the defaults): Compute in the background.
    h.get_by_label("Compute").click();
    h.step();
    run_until(&mut h, 60.0, plan_done);
    h.run();
    let s = h.state();
    assert_eq!(s.motion.plan_status, JobStatus::Done);
    assert_eq!(s.motion.duration(), 4.0);
    assert!(s.motion.showing(), "the new trajectory is shown");
    // Scrub the timeline: the 3D view and the results show the sample at that time.
    slider(&h, "time (s)").set_value_accesskit(1.234);
    h.run();
    let s = h.state();
    assert_eq!(s.motion.time, 1.234);
    let samples = s.motion.samples().expect("samples");
    let k = index_at(&samples.times, 1.234);
    assert_eq!(k, 1234);
    assert_eq!(s.assessment.pose, samples.states[k].pose);
    let shown = &s.assessment.solution.as_ref().expect("a solution").tensions;
    for (i, (a, b)) in shown.iter().zip(samples.tensions_at(k)).enumerate() {
        assert!(
            (a - b).abs() < 1e-6 * (1.0 + b.abs()),
            "cable {}: {a} vs {b}",
            i + 1
        );
    }
    // The cable speeds shown are the sample's.
    for (a, b) in s.assessment.speeds.iter().zip(samples.cable_speeds_at(k)) {
        assert!((a - b).abs() < 1e-9, "{a} vs {b}");
    }
    // The platform box is drawn there, the path is a layer, and the panel's pose is unchanged.
    let scene = s.scene.as_ref().expect("scene");
    let p = samples.states[k].pose.position;
    let platform = scene
        .boxes
        .iter()
        .find(|b| b.kind == cdpr::render::scene::BoxKind::Platform)
        .expect("platform");
    let c = platform.center;
    assert!(
        ((f64::from(c.x) - p.x).abs() + (f64::from(c.y) - p.y).abs()).abs() < 1e-5,
        "{c} vs {p}"
    );
    assert!(scene.arrows.len() > 100, "the path's rods");
    assert_eq!(s.inputs.pose.position, [1.0, -0.5, 1.5]);
    // Editing the pose shows the pose again.
    slider(&h, "x (m)").set_value_accesskit(0.5);
    h.run();
    h.run();
    let s = h.state();
    assert!(!s.motion.showing());
    assert_eq!(s.assessment.pose.position.x, 0.5);
}

#[test]
fn a_simulation_finishes_in_the_background_and_plays_the_simulated_pose() {
    let mut state = ViewerState::seed();
    state.motion.task.vias = vec![via([0.0, 0.0, 1.0], 0.0), via([0.6, 0.4, 1.4], 15.0)];
    state.motion.task.duration = Some(1.5);
    let robot = state.assessment.robot.clone();
    state.motion.start_plan(&robot);
    let mut h = tall_harness(state);
    run_until(&mut h, 60.0, plan_done);
    open_motion(&mut h);
    h.get_by_label("Simulate").click();
    h.step();
    assert!(h.state().motion.sim_running());
    run_until(&mut h, 120.0, |s| !s.motion.sim_running());
    h.run();
    let s = h.state();
    assert_eq!(s.motion.sim_status, JobStatus::Done);
    assert_eq!(s.motion.source, Source::Simulation);
    let sim = s.motion.simulation.as_ref().expect("a simulation");
    assert_eq!(sim.result.status.kind(), "completed");
    // Length control tracks a 1.5 s move to well under a millimetre (EA 1 MN).
    assert!(
        sim.result.max_position_error < 1e-3,
        "{}",
        sim.result.max_position_error
    );
    slider(&h, "time (s)").set_value_accesskit(0.8);
    h.run();
    let s = h.state();
    let sim = s.motion.simulation.as_ref().expect("a simulation");
    let j = index_at(&sim.times, 0.8);
    let played = &sim.result.samples[j];
    assert!((played.t - 0.8).abs() < 1e-9, "{}", played.t);
    // The simulated pose, with the tensions of the stretched cables.
    assert_eq!(s.assessment.pose, played.state.pose());
    assert_eq!(
        s.assessment.solution.as_ref().expect("solution").tensions,
        played.tensions
    );
    let scene = s.scene.as_ref().expect("scene");
    for (c, t) in scene.cables.iter().zip(&played.tensions) {
        assert!((f64::from(c.tension) - t).abs() < 1e-3 * t.max(1.0));
    }
    // The planned platform is the ghost: three translucent boxes at the planned pose.
    assert_eq!(scene.ghosts.len(), 3);
    let g = scene.ghosts[0].center;
    let p = played.planned_position;
    assert!((f64::from(g.x) - p.x).abs() < 1e-5 && (f64::from(g.y) - p.y).abs() < 1e-5);
    // Back to the plan: the planned sample, no ghost.
    h.get_by_label("plan").click();
    h.run();
    let s = h.state();
    let samples = s.motion.samples().expect("samples");
    assert_eq!(
        s.assessment.pose,
        samples.states[samples.index_at(0.8)].pose
    );
    assert!(s.scene.as_ref().expect("scene").ghosts.is_empty());
    // Playing counts as interacting (the host may draw the moving picture the cheap way, as
    // during a drag); paused, the view is still again. (A harness frame advances the timeline by
    // its longest step, 0.25 s: play from the start of the 1.5 s move.)
    assert!(!h.state().view.interacting);
    h.get_by_label("Start").click();
    h.run();
    // A time the slider's three decimals do not show exactly (the slider once rounded it and
    // reported that as the user's scrub, which paused playback a frame after it started).
    h.state_mut().motion.time = 0.123_456_7;
    h.get_by_label("Play").click();
    h.step();
    h.step();
    h.step();
    assert!(h.state().motion.playing, "still playing");
    let t = h.state().motion.time;
    assert!(t > 0.5 && t < 1.0, "{t}");
    assert!(
        (t * 1e3 - (t * 1e3).round()).abs() > 1e-6,
        "not rounded: {t}"
    );
    assert!(h.state().view.interacting, "the timeline plays");
    h.get_by_label("Pause").click();
    h.step();
    h.step();
    assert!(!h.state().motion.playing);
    assert!(!h.state().view.interacting, "paused");
}

#[test]
fn the_pick_and_place_task_loads_and_saves_from_the_panel() {
    let mut h = tall_harness(ViewerState::seed());
    open_motion(&mut h);
    let example = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/tasks/pick_place.toml");
    h.state_mut().motion.task_path = example.into();
    h.get_by_label("Load task").click();
    h.run();
    let task = h.state().motion.task.clone();
    assert_eq!(task.vias.len(), 4);
    assert_eq!(task.profile.as_deref(), Some("time-optimal"));
    assert_eq!(task.vias[2].rpy, [0.0, 0.0, 30.0]);
    h.get_by_label("1 pick  (-1.50, -1.00, 0.70) m, yaw 0°");
    // Saved elsewhere and read back: the same waypoints and settings.
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("copy.toml");
    h.state_mut().motion.task_path = out.display().to_string();
    h.get_by_label("Save task").click();
    h.run();
    let back = cdpr::ui::motion::load_task(&out).expect("saved task");
    assert_eq!(back, task);
    // A missing file is reported and changes nothing.
    h.state_mut().motion.task_path = dir.path().join("none.toml").display().to_string();
    h.get_by_label("Load task").click();
    h.run();
    assert_eq!(h.state().motion.task, task);
    let m = h.state().view.message.clone().expect("a message");
    assert!(m.is_error && m.text.contains("none.toml"), "{}", m.text);
}

/// Waits, updating `s` (no UI), until no motion job runs.
/// The seed robot with the documented pick-and-place task loaded (not yet computed).
fn pick_place() -> ViewerState {
    let mut state = ViewerState::seed();
    let task = std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/assets/tasks/pick_place.toml"
    ));
    cdpr::ui::motion_panel::load_task_into(&mut state, task).expect("the example task");
    state
}

fn wait_for_jobs(s: &mut ViewerState) {
    let start = std::time::Instant::now();
    while s.motion.plan_running() || s.motion.sim_running() {
        assert!(
            start.elapsed().as_secs() < 120,
            "the motion jobs did not finish"
        );
        s.update();
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    s.update();
}

#[test]
fn snapshot_of_a_simulated_pick_and_place_with_a_slack_cable() {
    let mut state = pick_place();
    // The plan the robot can execute on its cables and winches (verified by simulation).
    state.motion.task.verify_simulation = Some(true);
    cdpr::ui::motion_panel::compute_action(&mut state);
    wait_for_jobs(&mut state);
    // The winches pay out cable for the planned 150 kg, the platform carries 100 kg: lighter, it
    // rides up, and the cables the plan loads least go slack.
    state.motion.sim.actual_payload = Some(100.0);
    state.motion.start_simulation();
    wait_for_jobs(&mut state);
    let sim = state.motion.simulation.as_ref().expect("a simulation");
    let j = sim
        .result
        .samples
        .iter()
        .position(|s| s.tensions.iter().any(|t| *t <= 0.0))
        .expect("a sample with a slack cable");
    let t = sim.times[j];
    let slack_now: Vec<usize> = (0..8)
        .filter(|i| sim.result.samples[j].tensions[*i] <= 0.0)
        .map(|i| i + 1)
        .collect();
    // Slack cables, and taut ones below the task's 10 N, are outside their limits.
    let below: Vec<usize> = (0..8)
        .filter(|i| sim.result.samples[j].tensions[*i] < 10.0 - 1e-6)
        .map(|i| i + 1)
        .collect();
    assert!(!slack_now.is_empty(), "at {t} s");
    state.motion.time = t;
    let pose = state.inputs.pose;
    state.motion.engage(&pose);
    state.camera.azimuth_deg = -60.0;
    state.camera.elevation_deg = 30.0;
    let mut h = super::hosted_harness(state);
    h.run_steps(4);
    h.run();
    let s = &h.state().state;
    assert_eq!(s.motion.source, Source::Simulation);
    let scene = s.scene.as_ref().expect("scene");
    let drawn: Vec<usize> = scene
        .cables
        .iter()
        .filter(|c| c.slack)
        .map(|c| c.number)
        .collect();
    assert_eq!(drawn, slack_now, "the slack cables hang");
    assert_eq!(scene.ghosts.len(), 3);
    // The verdict and the status line say so.
    assert!(slack_now.iter().all(|c| below.contains(c)));
    assert_eq!(
        s.assessment.verdict,
        cdpr::ui::Verdict::SimulatedOutsideLimits {
            cables: below,
            momentary: false
        }
    );
    assert!(scene.status.is_warning());
    h.snapshot_options(
        "ui_motion",
        &egui_kittest::SnapshotOptions::new()
            .threshold(2.0)
            .max_failed_pixels(200),
    );
}

/// "verify by simulation" in the Motion section plans what the robot can execute: the panel
/// shows the rigid optimum and the executable plan side by side and the check's verdict; a plan
/// that fails its check is marked so, and the header never calls it feasible.
#[test]
fn a_plan_verified_by_simulation_shows_the_rigid_and_the_executable_durations_and_its_verdict() {
    let state = pick_place();
    let mut h = tall_harness(state);
    open_motion(&mut h);
    h.get_by_label("verify by simulation").click();
    h.run();
    assert_eq!(h.state().motion.task.verify_simulation, Some(true));
    h.get_by_label("Compute").click();
    h.step();
    run_until(&mut h, 120.0, plan_done);
    h.run();
    h.get_by_label_contains("rigid optimum 3.525 s · executable 3.855 s (1.094×");
    h.get_by_label_contains("simulation check passed in 1 round");
    assert_eq!(
        h.state().assessment.verdict.kind(),
        "feasible",
        "{}",
        h.state().assessment.verdict.text()
    );
    // A winch jerk limit no plan meets (the default plan's 1,792 m/s³, 5 m/s³ after ten rounds):
    // NOT passed, and the plan shown is not feasible.
    h.state_mut().motion.task.cable_jerk_max = Some(0.01);
    h.get_by_label("Recompute").click();
    h.step();
    run_until(&mut h, 120.0, plan_done);
    h.run();
    h.get_by_label_contains("simulation check NOT passed after 10 rounds");
    h.get_by_label_contains("NOT executable");
    let pose = h.state().inputs.pose;
    h.state_mut().motion.engage(&pose);
    h.run();
    let v = &h.state().assessment.verdict;
    assert_eq!(v.kind(), "plan-not-executable", "{}", v.text());
    assert!(
        v.text().contains("the winch commands reach"),
        "{}",
        v.text()
    );
}

/// The end of the timeline is reachable by scrubbing: the slider shows three decimals, so the
/// time-optimal plan's 3.525469 s end reads 3.525, which once showed the sample before the last
/// (t = 3.525 s); an edit within half a step of the end is the end, and the line under the
/// timeline names the sample shown and its own time.
#[test]
fn scrubbing_to_the_end_shows_the_last_sample_and_says_which() {
    let mut state = pick_place();
    cdpr::ui::motion_panel::compute_action(&mut state);
    wait_for_jobs(&mut state);
    let mut h = tall_harness(state);
    open_motion(&mut h);
    slider(&h, "time (s)").set_value_accesskit(3.5254);
    h.run();
    let s = h.state();
    let samples = s.motion.samples().expect("samples");
    let last = samples.len() - 1;
    assert_eq!(s.motion.plan_index(), Some(last));
    assert_eq!(s.assessment.pose, samples.states[last].pose);
    h.get_by_label_contains(&format!(
        "planned: sample {} of {} at t = 3.5255 s of 3.5255 s",
        last + 1,
        last + 1
    ));
    // A time inside the plan shows the sample at or before it, by its own time.
    slider(&h, "time (s)").set_value_accesskit(1.2345);
    h.run();
    h.get_by_label_contains("planned: sample 1235 of 3527 at t = 1.2340 s of 3.5255 s");
}

/// Issue #25 item 5: the panel says which series and instant its numbers are and whose limits
/// their margins use: the robot file's for the pose being edited, the task's (10 … 3000 N) for a
/// planned sample, with the sample named; the table's margins are measured from those limits.
#[test]
fn the_panel_says_which_sample_and_whose_limits_it_shows() {
    let mut state = pick_place();
    cdpr::ui::motion_panel::compute_action(&mut state);
    wait_for_jobs(&mut state);
    let mut h = tall_harness(state);
    // The pose being edited (a computed plan shows itself first).
    h.state_mut().motion.disengage();
    h.state_mut().update();
    h.run();
    assert!(!h.state().motion.showing());
    h.get_by_label_contains("the robot file's limits: min 0 N, max ∞");
    assert!(h
        .query_by_label_contains("showing the planned sample")
        .is_none());
    open_motion(&mut h);
    slider(&h, "time (s)").set_value_accesskit(1.2345);
    h.run();
    assert!(h.state().motion.showing());
    h.get_by_label_contains("showing the planned sample 1235 of 3527 at t = 1.2340 s");
    h.get_by_label_contains("the task's limits (Motion): min 10 N, max 3000 N");
    h.get_by_label_contains("the pose you edit; the view shows the motion");
    let a = &h.state().assessment;
    let t = a.tensions().expect("tensions")[0];
    assert_eq!(a.robot.cables[0].limits.min, 10.0);
    assert!((a.robot.cables[0].limits.margin(t) - (t - 10.0).min(3000.0 - t)).abs() < 1e-9);
}

/// A simulation run again with the timeline at the same instant is assessed again: the verdict,
/// the table's tensions and the 3D view are the new run's at once (they once stayed the old
/// run's, or the plan's, until the slider moved).
#[test]
fn a_simulation_run_again_at_the_same_instant_is_shown_at_once() {
    let mut state = ViewerState::seed();
    state.motion.task.vias = vec![via([0.0, 0.0, 1.0], 0.0), via([0.6, 0.4, 1.4], 15.0)];
    state.motion.task.duration = Some(1.5);
    cdpr::ui::motion_panel::compute_action(&mut state);
    wait_for_jobs(&mut state);
    state.motion.start_simulation();
    wait_for_jobs(&mut state);
    let end = state.motion.duration();
    state.motion.time = end;
    let pose = state.inputs.pose;
    state.motion.engage(&pose);
    state.update();
    let first = state
        .assessment
        .solution
        .clone()
        .expect("solution")
        .tensions;
    // Again, carrying 100 kg instead of the planned 150 kg: other tensions at the same instant.
    state.motion.sim.actual_payload = Some(100.0);
    state.motion.start_simulation();
    wait_for_jobs(&mut state);
    assert_eq!(state.motion.time, end);
    let sim = state
        .motion
        .simulation
        .as_ref()
        .expect("the new simulation");
    let last = sim
        .result
        .samples
        .last()
        .expect("a sample")
        .tensions
        .clone();
    let shown = state
        .assessment
        .solution
        .clone()
        .expect("solution")
        .tensions;
    assert_eq!(shown, last, "the new run's tensions");
    assert_ne!(shown, first);
    let scene = state.scene.as_ref().expect("scene");
    for (c, t) in scene.cables.iter().zip(&last) {
        assert!((f64::from(c.tension) - t).abs() < 1e-3 * t.max(1.0));
    }
}

/// *Plan around obstacles*: the warehouse task's two waypoints go round the machine (the straight
/// move hits it), the route replaces the waypoints and its trajectory is computed; the room is
/// drawn and every pose of the timed motion is free of it.
#[test]
fn plan_around_obstacles_replaces_the_waypoints_with_a_free_route_and_computes_it() {
    let mut state = ViewerState::seed();
    let task = std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/assets/tasks/warehouse.toml"
    ));
    cdpr::ui::motion_panel::load_task_into(&mut state, task).expect("the warehouse task");
    assert_eq!(state.inputs.room.obstacles.len(), 3);
    assert_eq!(state.motion.task.vias.len(), 2);
    let mut h = tall_harness(state);
    open_motion(&mut h);
    h.get_by_label_contains("3 obstacles, clearance 0.05 m");
    h.get_by_label("Plan around obstacles").click();
    h.step();
    run_until(&mut h, 120.0, |s| !s.motion.route_running());
    // The route's arrival starts its trajectory at the next frame: step (the UI repaints while
    // that job runs) until the trajectory is done, then let the UI settle.
    h.step();
    run_until(&mut h, 120.0, |s| s.motion.plan_status == JobStatus::Done);
    h.run();
    let s = h.state();
    assert_eq!(s.motion.route_status, JobStatus::Done);
    let vias = &s.motion.task.vias;
    assert!(
        vias.len() >= 3,
        "the straight move hits the machine: {vias:?}"
    );
    assert_eq!(vias[0].name.as_deref(), Some("pick"));
    assert_eq!(vias[vias.len() - 1].name.as_deref(), Some("place"));
    // Time-optimal: the route passes through the planner's waypoints on blended corners.
    assert!(
        vias[1..vias.len() - 1]
            .iter()
            .all(|v| v.stop == Some(false) && v.blend.is_some_and(|b| b >= 0.01)),
        "{vias:?}"
    );
    assert_eq!(vias[0].stop, None);
    assert_eq!(s.motion.plan_status, JobStatus::Done);
    // The room is in the scene (three translucent obstacles) and the timed motion is free.
    let scene = s.scene.as_ref().expect("a scene");
    let obstacles = scene
        .ghosts
        .iter()
        .filter(|b| b.kind == cdpr::render::scene::BoxKind::Obstacle)
        .count();
    assert_eq!(obstacles, 3);
    let Some(cdpr::ui::motion::PlanResult {
        outcome: cdpr::ui::motion::PlanOutcome::Timed { samples, .. },
        key,
        ..
    }) = &s.motion.plan
    else {
        panic!("a timed plan");
    };
    for st in samples.states.iter().step_by(20) {
        let cables = cdpr::core::kinematics::ik(&key.robot, &st.pose).expect("ik");
        let r = cdpr::core::room::check(&key.robot, &st.pose, &cables, &s.inputs.room);
        assert!(r.is_free(), "{:?}", r.collisions);
    }
}

/// *Pass through without stopping* on a selected interior waypoint: the via is `stop = false`,
/// the list says "through", and the computed trajectory is one segment through it (quintic: the
/// two segments' 2 s each, 4 s in all) that does not stop there.
#[test]
fn a_waypoint_passed_through_makes_one_segment_that_keeps_moving() {
    let mut state = ViewerState::seed();
    state.motion.task.vias = vec![
        via([0.0, 0.0, 1.0], 0.0),
        via([1.0, 0.0, 1.5], 0.0),
        via([1.0, -0.8, 1.5], 10.0),
    ];
    state.motion.selected = Some(1);
    let mut h = tall_harness(state);
    open_motion(&mut h);
    h.get_by_label("pass through without stopping").click();
    h.run();
    assert_eq!(h.state().motion.task.vias[1].stop, Some(false));
    h.get_by_label_contains(", through");
    h.get_by_label("Compute").click();
    h.step();
    run_until(&mut h, 60.0, plan_done);
    h.run();
    let s = h.state();
    assert_eq!(s.motion.plan_status, JobStatus::Done);
    assert!((s.motion.duration() - 4.0).abs() < 1e-12);
    let samples = s.motion.samples().expect("samples");
    assert!(samples.segments.iter().all(|&k| k == 0), "one segment");
    // At the middle of the motion (near the via) the platform is moving.
    let k = index_at(&samples.times, 2.0);
    assert!(
        samples.states[k].velocity.norm() > 0.1,
        "{}",
        samples.states[k].velocity
    );
    // Unticked again: a stop, two segments.
    let mut h = h;
    h.get_by_label("pass through without stopping").click();
    h.run();
    assert_eq!(h.state().motion.task.vias[1].stop, None);
}

/// Issue #25 item 7: loading a scene keeps the computed trajectory when the scene's robot is the
/// one loaded (the scene's pose shown, the plan still there), and for another robot drops it and
/// says so in the message.
#[test]
fn loading_a_scene_keeps_results_for_the_same_robot_and_says_what_it_drops() {
    use cdpr::ui::file_actions::save_scene;
    use cdpr::ui::session::Action;
    let dir = tempfile::tempdir().expect("temp dir");
    let same = dir.path().join("same.toml");
    let other = dir.path().join("other.toml");
    let mut state = ViewerState::seed();
    state.inputs.pose.position[2] = 1.4;
    save_scene(&state, &same).expect("save");
    let mut six = ViewerState::load("seed6").expect("seed6");
    six.update();
    save_scene(&six, &other).expect("save");
    let task = std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/assets/tasks/pick_place.toml"
    ));
    cdpr::ui::motion_panel::load_task_into(&mut state, task).expect("the example task");
    cdpr::ui::motion_panel::compute_action(&mut state);
    wait_for_jobs(&mut state);
    assert!(state.motion.samples().is_some());
    state.perform(Action::LoadScene(same.clone()));
    assert!(
        state.motion.samples().is_some(),
        "the plan stays for the same robot"
    );
    assert!(!state.motion.showing(), "the scene's pose is shown");
    assert_eq!(state.assessment.pose.position.z, 1.4);
    let said = state
        .view
        .message
        .as_ref()
        .map(|m| m.text.clone())
        .unwrap_or_default();
    assert!(!said.contains("dropped"), "{said}");
    state.perform(Action::LoadScene(other.clone()));
    assert!(state.motion.samples().is_none());
    let said = state
        .view
        .message
        .as_ref()
        .map(|m| m.text.clone())
        .unwrap_or_default();
    assert!(
        said.contains("dropped the trajectory (computed for another robot)"),
        "{said}"
    );
}

/// Issue #25 item 6: in a small window (900×650 points) the timeline's controls, its legend and
/// every plot (four, with a simulation) stay inside the window: the controls wrap onto a second
/// row and the plots share the width. Snapshot `ui_timeline_900x650.png`.
#[test]
fn the_timeline_fits_a_small_window() {
    let mut state = pick_place();
    state.motion.task.verify_simulation = Some(true);
    cdpr::ui::motion_panel::compute_action(&mut state);
    wait_for_jobs(&mut state);
    state.motion.start_simulation();
    wait_for_jobs(&mut state);
    state.motion.source = Source::Simulation;
    state.motion.time = 1.0;
    let pose = state.inputs.pose;
    state.motion.engage(&pose);
    let size = egui::vec2(900.0, 650.0);
    let mut h = super::hosted_harness_sized(state, size);
    h.run_steps(4);
    h.run();
    let window = egui::Rect::from_min_size(egui::Pos2::ZERO, size);
    for label in ["Show the pose", "simulation", "lengths", "speeds"] {
        let r = h.get_by_label(label).rect();
        assert!(
            window.contains_rect(r),
            "{label} at {r:?} leaves the window"
        );
    }
    let legend = h.get_by_label_contains("dashed: t_min (blue)").rect();
    assert!(window.contains_rect(legend), "the legend at {legend:?}");
    h.snapshot_options(
        "ui_timeline_900x650",
        &egui_kittest::SnapshotOptions::new()
            .threshold(2.0)
            .max_failed_pixels(200),
    );
}
