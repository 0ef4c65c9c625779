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
    let cases: Vec<Box<dyn Fn(&mut ViewerState)>> = vec![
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
