//! The viewer as a daily tool: no lost work (the unsaved-changes prompt, the modified mark, robot
//! switches that keep the inputs and undo in one step, loads that undo), a status area that does
//! not move the panel, and panel fields that keep the robot file's values and say at the field
//! when a typed value is refused.

use cdpr::core::TensionMethod;
use cdpr::ui::session::Action;
use cdpr::ui::ViewerState;
use egui::{Key, Modifiers};
use egui_kittest::kittest::Queryable;

use super::{harness, slider, tall_harness};

#[test]
fn ctrl_q_quits_at_once_without_changes_and_asks_with_them() {
    let mut h = harness(ViewerState::seed());
    h.run();
    assert!(!h.state().is_modified());
    h.key_press_modifiers(Modifiers::COMMAND, Key::Q);
    h.run();
    assert!(h.state().session.quit, "nothing unsaved: Ctrl+Q quits");
    assert!(h.query_by_label("Unsaved changes").is_none());

    let mut h = harness(ViewerState::seed());
    h.run();
    slider(&h, "payload (kg)").set_value_accesskit(200.0);
    h.run();
    assert!(h.state().is_modified());
    h.key_press_modifiers(Modifiers::COMMAND, Key::Q);
    h.run();
    let s = h.state();
    assert!(!s.session.quit, "an unsaved edit: Ctrl+Q asks first");
    assert_eq!(s.session.prompt, Some(Action::Quit));
    h.get_by_label("Unsaved changes");
    h.get_by_label("Cancel").click();
    h.run();
    let s = h.state();
    assert!(!s.session.quit && s.session.prompt.is_none());
    assert_eq!(s.inputs.wrench.payload_mass, 200.0, "cancel keeps the work");
    // Asked again, then discarded: the viewer quits, and the autosave would keep the saved state.
    h.key_press_modifiers(Modifiers::COMMAND, Key::Q);
    h.run();
    h.get_by_label("Discard").click();
    h.run();
    assert!(h.state().session.quit && h.state().session.discarded);
}

#[test]
fn the_prompt_saves_before_loading_and_the_load_is_one_undo_step() {
    let dir = tempfile::tempdir().expect("tempdir");
    let other = dir.path().join("other.toml");
    let mine = dir.path().join("mine.toml");
    // A scene to load: seed6 with 40 kg.
    let mut o = ViewerState::load("seed6").expect("seed6");
    o.inputs.wrench.payload_mass = 40.0;
    cdpr::ui::save_scene(&o, &other).expect("save");

    let mut h = harness(ViewerState::seed());
    h.run();
    h.state_mut().view.scene_path = mine.display().to_string();
    slider(&h, "payload (kg)").set_value_accesskit(120.0);
    h.run();
    assert!(
        h.state().title().ends_with("— modified"),
        "{}",
        h.state().title()
    );
    let before = h.state().inputs.clone();
    h.state_mut().request(Action::LoadScene(other.clone()));
    h.run();
    assert_eq!(
        h.state().robot_file.name,
        "seed8",
        "not loaded before the answer"
    );
    h.get_by_label("Save").click();
    h.run();
    let s = h.state();
    // Saved first: the file holds the edit.
    let saved = std::fs::read_to_string(&mine).expect("saved");
    assert!(saved.contains("payload_mass = 120.0"), "{saved}");
    // Then loaded.
    assert_eq!(s.robot_file.name, "seed6");
    assert_eq!(s.inputs.wrench.payload_mass, 40.0);
    assert!(!s.is_modified(), "{}", s.title());
    assert!(!s.title().contains("modified"));
    assert_eq!(s.view.scene_path, other.display().to_string());
    // Ctrl+Z takes the whole load back.
    h.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    h.run();
    let s = h.state();
    assert_eq!(s.robot_file.name, "seed8");
    assert_eq!(s.inputs, before);
}

#[test]
fn a_robot_switch_keeps_load_method_and_limits_and_is_one_undo_step() {
    let mut h = harness(ViewerState::seed());
    h.run();
    {
        let s = h.state_mut();
        s.inputs.wrench.payload_mass = 80.0;
        s.inputs.wrench.force = [10.0, 0.0, 0.0];
        s.inputs.method = TensionMethod::ExactLp;
        s.inputs.limits.override_model = true;
        s.inputs.limits.min = 10.0;
        s.inputs.limits.max = 2500.0;
        s.inputs.pose.position = [0.5, 0.0, 1.2];
    }
    h.run();
    let before = h.state().inputs.clone();
    let undo_before = h.state().history.undo_len();
    h.get_by_role_and_label(egui::accesskit::Role::ComboBox, "robot")
        .click();
    h.run();
    h.get_by_label("seed6").click();
    h.run();
    // Unsaved changes: asked first; "Don't save" goes on (the changes are carried over).
    assert_eq!(
        h.state().session.prompt,
        Some(Action::OpenRobot("seed6".into()))
    );
    h.get_by_label("Don't save").click();
    h.run();
    let s = h.state();
    assert_eq!(s.robot_file.name, "seed6");
    assert_eq!(s.inputs.wrench, before.wrench);
    assert_eq!(s.inputs.method, TensionMethod::ExactLp);
    assert_eq!(s.inputs.limits, before.limits);
    assert_eq!(
        s.inputs.pose.position,
        [
            s.robot_file.home_position.x,
            s.robot_file.home_position.y,
            s.robot_file.home_position.z
        ]
    );
    assert_eq!(s.assessment.method, TensionMethod::ExactLp);
    assert_eq!(s.assessment.robot.cables[0].limits.max, 2500.0);
    assert_eq!(
        s.history.undo_len(),
        undo_before + 1,
        "the switch is one step"
    );
    h.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    h.run();
    let s = h.state();
    assert_eq!(s.robot_file.name, "seed8");
    assert_eq!(s.inputs, before);
    assert_eq!(s.assessment.robot.n_cables(), 8);
    h.key_press_modifiers(Modifiers::COMMAND | Modifiers::SHIFT, Key::Z);
    h.run();
    assert_eq!(h.state().robot_file.name, "seed6");
}

#[test]
fn a_payload_left_at_the_default_follows_the_new_robot() {
    let seed8 = cdpr::core::model_file::load_robot("seed8").expect("seed8");
    let seed6 = cdpr::core::model_file::load_robot("seed6").expect("seed6");
    let ipanema = cdpr::core::model_file::load_robot("ipanema2").expect("ipanema2");
    let defaults = cdpr::ui::Inputs::for_robot(&seed8);
    assert_eq!(
        defaults.carried_to(&seed8, &seed6),
        cdpr::ui::Inputs::for_robot(&seed6),
        "nothing changed: the new robot's defaults"
    );
    let mut mine = defaults.clone();
    mine.grasp.mu = 0.9;
    mine.grasp.object_mass = 3.0;
    let carried = mine.carried_to(&seed8, &ipanema);
    assert_eq!(carried.grasp.enabled, ipanema.gripper.is_some());
    assert_eq!(carried.grasp.mu, 0.9);
    assert_eq!(carried.grasp.object_mass, 3.0);
}

#[test]
fn the_status_area_keeps_its_height_whatever_the_verdict() {
    // Where the first section header sits, for states whose verdicts and messages differ.
    let top_of_robot = |setup: &dyn Fn(&mut ViewerState)| {
        let mut s = ViewerState::seed();
        setup(&mut s);
        let mut h = tall_harness(s);
        h.run();
        let node = h.get_by_label("Robot");
        (node.rect().min.y, h.state().assessment.verdict.kind())
    };
    type Setup = Box<dyn Fn(&mut ViewerState)>;
    let cases: Vec<Setup> = vec![
        Box::new(|_| {}),
        Box::new(|s| s.inputs.wrench.force[0] = 50_000.0),
        Box::new(|s| s.inputs.pose.position[0] = 3.4),
        Box::new(|s| s.inputs.method = TensionMethod::Pinv),
        Box::new(|s| {
            s.inputs.limits.override_model = true;
            s.inputs.limits.min = 5000.0;
            s.inputs.limits.max = 3000.0;
        }),
        Box::new(|s| {
            s.inputs.pose.position = [0.0, 0.0, 1.0];
            s.inputs.pose.rpy_deg = [0.0, 90.0, 0.0];
            s.say(
                "a very long message that would wrap over several lines in a narrow panel, \
                 which used to push every control below it further down the panel",
                true,
            );
        }),
    ];
    let tops: Vec<(f32, &str)> = cases.iter().map(|c| top_of_robot(c.as_ref())).collect();
    let kinds: std::collections::BTreeSet<&str> = tops.iter().map(|t| t.1).collect();
    assert!(kinds.len() >= 4, "several verdicts: {kinds:?}");
    for t in &tops {
        assert_eq!(t.0, tops[0].0, "the panel moved: {tops:?}");
    }
}

/// Opens every collapsed section of the side panel.
fn open_all_sections(h: &mut egui_kittest::Harness<'static, ViewerState>) {
    for section in ["Workspace", "Tensions along a line", "Grasp", "Scene file"] {
        h.get_by_label(section).click();
        h.run();
    }
    h.get_by_label("twist for the speeds").click();
    h.run();
}

#[test]
fn every_panel_field_keeps_the_robot_files_values() {
    for robot in ["seed8", "seed6", "ipanema2"] {
        let s = ViewerState::load(robot).expect("robot");
        let expected = cdpr::ui::Inputs::for_robot(&s.robot_file);
        let mut h = tall_harness(s);
        h.run();
        open_all_sections(&mut h);
        let s = h.state();
        assert_eq!(
            s.inputs, expected,
            "{robot}: a field changed a value it only showed"
        );
        assert!(s.view.notes.is_empty(), "{robot}: {:?}", s.view.notes);
        if let Some(g) = s.robot_file.gripper {
            assert_eq!(s.inputs.grasp.gamma, g.gamma, "{robot}: γ");
            assert_eq!(s.inputs.grasp.mu, g.mu, "{robot}: μ");
        }
    }
    // seed8's file has γ = 1.0 (the grasp command's value too): the panel keeps it, and so does
    // a scene saved from it.
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("g.toml");
    let mut h = tall_harness(ViewerState::seed());
    h.run();
    open_all_sections(&mut h);
    assert_eq!(h.state().inputs.grasp.gamma, 1.0);
    cdpr::ui::save_scene(h.state(), &path).expect("save");
    let text = std::fs::read_to_string(&path).expect("read");
    assert!(text.contains("gamma = 1.0"), "{text}");
}

#[test]
fn a_value_out_of_range_or_not_a_number_is_explained_at_the_field() {
    let mut h = tall_harness(ViewerState::seed());
    h.run();
    let (blo, bhi) = h.state().position_bounds();
    slider(&h, "x (m)").set_value_accesskit(10.0);
    h.run();
    let s = h.state();
    assert_eq!(s.inputs.pose.position[0], f64::from(bhi.x));
    let note = s.view.notes.get("x (m)").expect("a note at x").clone();
    assert!(
        note.contains("10 is outside")
            && note.contains(&format!(
                "set to {}",
                cdpr::ui::fields::fmt_value(f64::from(bhi.x))
            )),
        "{note}"
    );
    assert!(f64::from(blo.x) < -8.0, "the box around the frame");
    h.get_by_label(&note);
    // A value in range takes the message away.
    slider(&h, "x (m)").set_value_accesskit(1.0);
    h.run();
    assert!(!h.state().view.notes.contains_key("x (m)"));
    assert!(h.query_by_label(&note).is_none());

    // Typed text that is not a number: the value stays and the field says why.
    for (text, says) in [
        ("abc", "'abc' is not a number"),
        ("2,5", "write the decimals after a point (2.5)"),
    ] {
        let before = h.state().inputs.wrench.force[0];
        h.get_by_label("force x (N)").click();
        h.run();
        h.key_press_modifiers(Modifiers::COMMAND, Key::A);
        h.event(egui::Event::Text(text.into()));
        h.run();
        h.key_press(Key::Enter);
        h.run();
        let s = h.state();
        assert_eq!(s.inputs.wrench.force[0], before, "{text}");
        let note = s.view.notes.get("force x (N)").expect("a note").clone();
        assert!(note.contains(says), "{text}: {note}");
        h.get_by_label(&note);
    }
    // Typed out of range: cut to the physical range, and said so.
    h.get_by_label("force x (N)").click();
    h.run();
    h.key_press_modifiers(Modifiers::COMMAND, Key::A);
    h.event(egui::Event::Text("5e12".into()));
    h.run();
    h.key_press(Key::Enter);
    h.run();
    let s = h.state();
    assert_eq!(s.inputs.wrench.force[0], 1e9);
    let note = s.view.notes.get("force x (N)").expect("a note");
    assert!(
        note.contains("is outside") && note.contains("set to 1000000000"),
        "{note}"
    );
}

#[test]
fn the_sweep_uses_the_chosen_method_and_says_so() {
    let mut state = ViewerState::seed();
    state.inputs.method = TensionMethod::ExactLp;
    let mut h = tall_harness(state);
    h.run();
    h.get_by_label("Tensions along a line").click();
    h.run();
    h.get_by_label("tensions by exact-lp (the method under Tensions)");
    let s = h.state();
    assert_eq!(s.sweep.method, Some(TensionMethod::ExactLp));
    // seed8's frame is symmetric about x = 0: the middle sample is the current pose, and its
    // tensions are the table's (the LP's vertex, not exact-qp's least-norm tensions).
    let mid = &s.sweep.samples[cdpr::ui::sweep::SWEEP_SAMPLES / 2];
    assert!(mid.coordinate.abs() < 1e-12, "{}", mid.coordinate);
    let table = &s.assessment.solution.as_ref().expect("solution").tensions;
    for (a, b) in mid.tensions.iter().zip(table) {
        assert!((a - b).abs() < 1e-9, "{:?} vs {table:?}", mid.tensions);
    }
    let qp = cdpr::core::assess(&cdpr::core::Scenario {
        method: TensionMethod::ExactQp,
        ..s.inputs.scenario(&s.robot_file).expect("scenario")
    });
    let qp = qp.solution.expect("qp").tensions;
    assert!(
        qp.iter().zip(table).any(|(a, b)| (a - b).abs() > 1.0),
        "the two methods differ here, so the test can tell them apart: {qp:?} {table:?}"
    );
}

#[test]
fn a_slipping_grasp_is_the_verdict_in_the_header() {
    let mut state = ViewerState::seed();
    state.inputs.grasp.enabled = true;
    state.inputs.grasp.object_mass = 1.0;
    state.inputs.grasp.squeeze = 30.0;
    let mut h = tall_harness(state);
    h.run();
    assert!(h.state().assessment.verdict.is_ok());
    h.get_by_label("Grasp").click();
    h.run();
    slider(&h, "squeeze (N)").set_value_accesskit(2.0);
    h.run();
    let s = h.state();
    assert_eq!(s.assessment.verdict.kind(), "grasp-slips");
    h.get_by_label("NOT FEASIBLE");
    h.get_by_label(&s.assessment.verdict.text());
    // The 3D view's status box says the same.
    let scene = s.scene.as_ref().expect("scene");
    assert_eq!(scene.status.verdict, s.assessment.verdict);
    assert!(!scene.status.feasible);
}

#[test]
fn impossible_limits_are_one_verdict_everywhere() {
    let mut state = ViewerState::seed();
    state.inputs.limits.override_model = true;
    state.inputs.limits.min = 5000.0;
    state.inputs.limits.max = 3000.0;
    let mut h = tall_harness(state);
    h.run();
    let s = h.state();
    assert_eq!(s.assessment.verdict.kind(), "failed");
    h.get_by_label("NOT FEASIBLE");
    h.get_by_label("min 5000 N must be below max 3000 N");
    // No invented total force, and no legend of an earlier state.
    h.get_by_label("total F: not computed (see the status above)");
    assert!(h.query_by_label("total F = (0, 0, 0) N").is_none());
    assert!(s.scene.is_none() || s.scene_stale);
}

#[test]
fn a_finished_workspace_job_asks_for_a_frame_by_itself() {
    use std::sync::atomic::{AtomicUsize, Ordering};
    let ctx = egui::Context::default();
    let calls = std::sync::Arc::new(AtomicUsize::new(0));
    let c = calls.clone();
    ctx.set_request_repaint_callback(move |_| {
        c.fetch_add(1, Ordering::SeqCst);
    });
    let mut s = ViewerState::seed();
    s.workspace.repaint = Some(ctx);
    s.workspace.resolution = 6;
    s.start_workspace();
    assert!(s.workspace.is_running());
    // No frame runs here: only the job can ask for one, and it must once it has finished.
    let start = std::time::Instant::now();
    loop {
        s.workspace.poll();
        if !s.workspace.is_running() {
            break;
        }
        assert!(start.elapsed().as_secs() < 60, "the job did not finish");
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    assert!(s.workspace.result.is_some(), "{:?}", s.workspace.status);
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(5);
    while calls.load(Ordering::SeqCst) == 0 && std::time::Instant::now() < deadline {
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    assert!(
        calls.load(Ordering::SeqCst) > 0,
        "the finished job asked for no frame"
    );
}

#[test]
fn no_invented_twist_or_maximum_tension() {
    let mut h = tall_harness(ViewerState::seed());
    h.run();
    let s = h.state();
    // seed8's file has no maximum tension and there is no twist until the user sets one.
    assert!(s
        .robot_file
        .cables
        .iter()
        .all(|c| c.limits.max.is_infinite()));
    assert_eq!(s.inputs.limits.max, f64::INFINITY);
    assert!(s.assessment.speeds.is_empty(), "{:?}", s.assessment.speeds);
    h.get_by_label("the robot file's limits: min 0 N, max ∞");
    assert!(h.query_by_label("10000").is_none());
    // Same limits for every cable: still no maximum until asked for one.
    h.get_by_label("same limits for every cable").click();
    h.run();
    assert_eq!(
        h.state().assessment.robot.cables[0].limits.max,
        f64::INFINITY
    );
    h.get_by_label("bounded").click();
    h.run();
    let s = h.state();
    // Twice the largest tension (419.143 N at home), rounded up to 100 N: 900 N, in effect.
    assert_eq!(s.inputs.limits.max, 900.0);
    assert_eq!(s.assessment.robot.cables[0].limits.max, 900.0);
    // A twist the user sets gives the speeds (cable 1 at vx = 0.1 m/s: 0.06664 m/s, as solve).
    h.get_by_label("twist for the speeds").click();
    h.run();
    h.get_by_label("v x (m/s)").set_value_accesskit(0.1);
    h.run();
    let s = h.state();
    assert!(
        (s.assessment.speeds[0] - 0.06664).abs() < 1e-4,
        "{:?}",
        s.assessment.speeds
    );
}

#[test]
fn the_colour_range_holds_during_a_drag_and_follows_after_it() {
    use cdpr::render::ColorMap;
    let mut h = harness(ViewerState::seed());
    h.run();
    let s = h.state();
    let range = |s: &ViewerState| {
        let m = s.scene.as_ref().expect("scene").color_map;
        (m.min, m.max)
    };
    let before = range(s);
    // Grab the disc and drag the platform far to one side: the largest tension grows past the
    // range's top (0 … 500 N at home).
    let from = super::platform_on_screen(s);
    let button = super::primary;
    h.event(egui::Event::PointerMoved(from));
    h.step();
    h.event(button(from, true));
    h.step();
    let by = egui::vec2(-260.0, -40.0);
    for k in 1..=12 {
        h.event(egui::Event::PointerMoved(from + by * (k as f32 / 12.0)));
        h.step();
        let s = h.state();
        assert!(s.view.drag.is_some(), "still dragging at step {k}");
        assert_eq!(
            range(s),
            before,
            "the colour range moved mid-drag (step {k})"
        );
    }
    let s = h.state();
    let sol = s.assessment.solution.as_ref().expect("solution");
    let limits: Vec<(f64, f64)> = s
        .assessment
        .robot
        .cables
        .iter()
        .map(|c| (c.limits.min, c.limits.max))
        .collect();
    let after = ColorMap::default_range(&limits, &sol.tensions);
    assert_ne!(
        (after.min, after.max),
        before,
        "the drag must change the range to test it"
    );
    h.event(button(from + by, false));
    h.step();
    h.run();
    let s = h.state();
    assert!(s.view.drag.is_none());
    assert_eq!(
        range(s),
        (after.min, after.max),
        "the range follows once the drag ends"
    );
}

#[test]
fn the_prompt_never_saves_over_the_scene_being_loaded() {
    let dir = tempfile::tempdir().expect("tempdir");
    let other = dir.path().join("other.toml");
    let o = ViewerState::load("seed6").expect("seed6");
    cdpr::ui::save_scene(&o, &other).expect("save");
    let text = std::fs::read_to_string(&other).expect("read");
    let mut h = tall_harness(ViewerState::seed());
    h.run();
    slider(&h, "payload (kg)").set_value_accesskit(99.0);
    h.run();
    // The path typed in the panel is the file to load: "Save" must not write the edit into it.
    h.state_mut().view.scene_path = other.display().to_string();
    h.get_by_label("Scene file").click();
    h.run();
    h.get_by_label("Load scene").click();
    h.run();
    assert_eq!(
        h.state().session.prompt,
        Some(Action::LoadScene(other.clone()))
    );
    h.get_by_label("Save").click();
    h.run();
    let s = h.state();
    let e = s.session.prompt_error.clone().expect("the prompt says why");
    assert!(e.contains("would overwrite the scene being loaded"), "{e}");
    assert!(s.session.prompt.is_some(), "still asking");
    assert_eq!(
        std::fs::read_to_string(&other).expect("read"),
        text,
        "untouched"
    );
    h.get_by_label("Discard").click();
    h.run();
    assert_eq!(h.state().robot_file.name, "seed6");
    assert!(h
        .state()
        .title()
        .starts_with(&format!("cdpr viewer — {}", other.display())));
}

#[test]
fn save_as_in_the_egui_dialog_writes_the_file_and_names_the_window() {
    let dir = tempfile::tempdir().expect("tempdir");
    let mut state = ViewerState::seed();
    // The viewer's own dialog (as where no desktop portal answers).
    state.session.dialog.native_failed = true;
    state.view.scene_path = dir.path().join("start.toml").display().to_string();
    let mut h = tall_harness(state);
    h.run();
    slider(&h, "payload (kg)").set_value_accesskit(42.0);
    h.run();
    h.key_press_modifiers(Modifiers::COMMAND | Modifiers::SHIFT, Key::S);
    h.run();
    h.get_by_label("Save scene as");
    let d = h
        .state()
        .session
        .dialog
        .egui
        .clone()
        .expect("the egui dialog");
    assert_eq!(d.dir, dir.path());
    assert_eq!(d.name, "start.toml");
    h.get_by_label("file name").focus();
    h.run();
    h.key_press_modifiers(Modifiers::COMMAND, Key::A);
    h.event(egui::Event::Text("mine.toml".into()));
    h.run();
    h.get_by_label("Save").click();
    h.run();
    let s = h.state();
    let path = dir.path().join("mine.toml");
    assert!(s.session.dialog.egui.is_none(), "closed");
    let text = std::fs::read_to_string(&path).expect("written");
    assert!(text.contains("payload_mass = 42.0"), "{text}");
    assert!(!s.is_modified());
    assert_eq!(s.session.document.as_deref(), Some(path.as_path()));
    assert_eq!(
        s.title(),
        format!("cdpr viewer — {} [seed8]", path.display())
    );
    // Open… lists it; Esc closes the dialog without doing anything.
    h.get_by_label("Scene file").click();
    h.run();
    // (The recent files list it already.)
    let listed = h.query_all_by_label("mine.toml").count();
    h.get_by_label("Open…").click();
    h.run();
    h.get_by_label("Open scene");
    assert_eq!(h.query_all_by_label("mine.toml").count(), listed + 1);
    h.key_press(Key::Escape);
    h.run();
    assert!(!h.state().session.dialog.is_open());
}

/// The help window lists every keyboard command from the one table that runs them
/// (`ui::command`): its keys as the tooltips write them and its line; `?` opens it as F1 does,
/// Esc closes it. Ctrl+Shift+S is "save as" (a dialog), never "save" as well.
#[test]
fn the_help_lists_every_command_and_the_keys_do_what_it_says() {
    use cdpr::ui::command::Command;
    let mut state = ViewerState::seed();
    // The egui dialog (a native one would wait for the desktop).
    state.session.dialog.native_failed = true;
    let mut h = tall_harness(state);
    h.run();
    h.key_press_modifiers(Modifiers::SHIFT, Key::Questionmark);
    h.run();
    assert!(h.state().view.show_help);
    for c in Command::ALL {
        let keys = c.key_text();
        assert!(h.query_all_by_label(&keys).next().is_some(), "{keys}");
        h.get_by_label(c.help());
    }
    h.get_by_label("Ctrl+Shift+S");
    h.get_by_label("save the scene as…");
    h.key_press(Key::Escape);
    h.run();
    assert!(!h.state().view.show_help);
    // Save as opens the dialog and saves nothing yet.
    h.key_press_modifiers(Modifiers::COMMAND | Modifiers::SHIFT, Key::S);
    h.run();
    assert!(h.state().session.dialog.is_open());
    assert!(h.state().session.document.is_none(), "saved as well");
    assert!(
        h.state().view.message.is_none(),
        "{:?}",
        h.state().view.message
    );
}
