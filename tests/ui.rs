//! Viewer tests: egui_kittest drives the real panel and checks what the solver core says back, and
//! a snapshot of the whole window (panel and 3D view) at a fixed size.
//!
//! The harness hosts [`cdpr::ui::viewer_ui`] like the window does. For the snapshot the 3D view is
//! rendered offscreen ([`Offscreen`], the same renderer the window uses) at the size the view had in
//! the previous step, and given to the UI as an egui texture. Widgets are found by their labels
//! (accessibility names) and set through accesskit actions, as a screen reader would.
//! `UPDATE_SNAPSHOTS=1 cargo test --test ui` rewrites `tests/snapshots/ui_*.png`.

use cdpr::render::Offscreen;
use cdpr::ui::{viewer_ui, Verdict, ViewerState};
use egui_kittest::kittest::Queryable;
use egui_kittest::{Harness, SnapshotOptions};

fn tensions(s: &ViewerState) -> Vec<f64> {
    s.solved
        .solution
        .as_ref()
        .expect("a solution")
        .tensions
        .clone()
}

fn slider<'h>(h: &'h Harness<'static, ViewerState>, label: &'h str) -> egui_kittest::Node<'h> {
    h.get_by_role_and_label(egui::accesskit::Role::Slider, label)
}

fn harness(state: ViewerState) -> Harness<'static, ViewerState> {
    Harness::builder()
        .with_size(egui::vec2(1280.0, 720.0))
        .build_ui_state(viewer_ui, state)
}

#[test]
fn raising_the_payload_raises_every_tension() {
    let mut h = harness(ViewerState::seed());
    h.run();
    assert_eq!(h.state().solved.verdict, Verdict::Feasible);
    let before = tensions(h.state());
    slider(&h, "payload (kg)").set_value_accesskit(300.0);
    h.run();
    assert_eq!(h.state().inputs.wrench.payload_mass, 300.0);
    let after = tensions(h.state());
    for (i, (a, b)) in before.iter().zip(&after).enumerate() {
        assert!(b > a, "cable {}: {a} -> {b}", i + 1);
    }
    assert!(h.state().solved.verdict.is_ok());
}

#[test]
fn a_huge_sideways_force_is_infeasible_and_marked() {
    let mut h = harness(ViewerState::seed());
    h.run();
    h.get_by_label("force x (N)").set_value_accesskit(50_000.0);
    h.run();
    let s = h.state();
    assert_eq!(s.inputs.wrench.force[0], 50_000.0);
    assert!(
        matches!(s.solved.verdict, Verdict::Infeasible(_)),
        "{:?}",
        s.solved.verdict
    );
    // The status line in the panel says so.
    h.get_by_label("NOT FEASIBLE");
    // Back to zero: feasible again.
    h.get_by_label("force x (N)").set_value_accesskit(0.0);
    h.run();
    assert!(h.state().solved.verdict.is_ok());
    h.get_by_label("FEASIBLE");
}

#[test]
fn pinv_flags_cables_outside_limits_and_the_method_menu_lists_every_method() {
    let mut h = harness(ViewerState::seed());
    h.run();
    h.get_by_label("force x (N)").set_value_accesskit(3000.0);
    h.run();
    h.get_by_role_and_label(egui::accesskit::Role::ComboBox, "method")
        .click();
    h.run();
    for m in cdpr::core::TensionMethod::ALL {
        assert!(h.query_by_label(m.name()).is_some(), "{} listed", m.name());
    }
    h.get_by_label("pinv").click();
    h.run();
    let s = h.state();
    assert_eq!(s.inputs.method, cdpr::core::TensionMethod::Pinv);
    assert!(
        matches!(s.solved.verdict, Verdict::OutsideLimits(_)),
        "{:?}",
        s.solved.verdict
    );
}

#[test]
fn pose_slider_moves_the_platform_and_undo_redo_home_work() {
    let mut h = harness(ViewerState::seed());
    h.run();
    let l0 = h
        .state()
        .solved
        .cables
        .as_ref()
        .expect("ik")
        .lengths
        .clone();
    slider(&h, "x (m)").set_value_accesskit(0.5);
    h.run();
    let s = h.state();
    assert_eq!(s.inputs.pose.position[0], 0.5);
    let l1 = &s.solved.cables.as_ref().expect("ik").lengths;
    assert!(l0.iter().zip(l1).any(|(a, b)| (a - b).abs() > 1e-3));
    slider(&h, "z (m)").set_value_accesskit(1.4);
    h.run();
    assert_eq!(h.state().history.undo_len(), 2);
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run();
    assert_eq!(h.state().inputs.pose.position, [0.5, 0.0, 1.0]);
    h.get_by_label("Undo").click();
    h.run();
    assert_eq!(h.state().inputs.pose.position, [0.0, 0.0, 1.0]);
    h.get_by_label("Redo").click();
    h.run();
    assert_eq!(h.state().inputs.pose.position, [0.5, 0.0, 1.0]);
    h.key_press(egui::Key::H);
    h.run();
    assert_eq!(h.state().inputs.pose.position, [0.0, 0.0, 1.0]);
}

#[test]
fn a_pose_outside_the_frame_is_marked_and_the_ui_keeps_going() {
    let mut h = harness(ViewerState::seed());
    h.run();
    slider(&h, "x (m)").set_value_accesskit(3.4);
    h.run();
    let s = h.state();
    assert!(!s.solved.verdict.is_ok(), "{:?}", s.solved.verdict);
    h.get_by_label("NOT FEASIBLE");
    // Far beyond the frame: clamped, finite, still answering.
    slider(&h, "x (m)").set_value_accesskit(1e9);
    h.run();
    let s = h.state();
    assert!(s.inputs.pose.position[0].is_finite() && s.inputs.pose.position[0] < 100.0);
    assert!(s.solved.scene.is_some());
}

#[test]
fn a_bad_robot_path_shows_the_error_and_keeps_the_robot() {
    let mut h = harness(ViewerState::seed());
    h.run();
    h.state_mut().view.robot_path = "/no/such/robot.toml".into();
    h.run();
    h.get_by_label("Open").click();
    h.run();
    let s = h.state();
    assert_eq!(s.robot_file.name, "seed8");
    let m = s.view.message.as_ref().expect("a message");
    assert!(
        m.is_error && m.text.contains("/no/such/robot.toml"),
        "{m:?}"
    );
    assert!(s.solved.verdict.is_ok());
    // A built-in from the menu switches robot.
    h.get_by_role_and_label(egui::accesskit::Role::ComboBox, "robot")
        .click();
    h.run();
    h.get_by_label("seed6").click();
    h.run();
    assert_eq!(h.state().robot_file.name, "seed6");
    assert_eq!(tensions(h.state()).len(), 6);
}

/// Renders the 3D view offscreen at the size the UI gave it and hands it over as a texture.
struct Snap {
    state: ViewerState,
    offscreen: Offscreen,
    texture: Option<egui::TextureHandle>,
}

fn snap_ui(ui: &mut egui::Ui, s: &mut Snap) {
    if let (Some(rect), Some(scene)) = (s.state.view.viewport, &s.state.solved.scene) {
        let size = [rect.width() as u32, rect.height() as u32];
        let image = s
            .offscreen
            .render(scene, &s.state.camera, size, false)
            .expect("offscreen render");
        let color = egui::ColorImage::from_rgba_unmultiplied(
            [size[0] as usize, size[1] as usize],
            image.as_raw(),
        );
        match &mut s.texture {
            Some(t) => t.set(color, egui::TextureOptions::LINEAR),
            None => {
                s.texture = Some(ui.ctx().load_texture(
                    "view3d",
                    color,
                    egui::TextureOptions::LINEAR,
                ))
            }
        }
        s.state.view.texture = s.texture.as_ref().map(egui::TextureHandle::id);
    }
    viewer_ui(ui, &mut s.state);
}

#[test]
fn snapshot_of_the_whole_window() {
    let mut state = ViewerState::seed();
    state.inputs.pose.position = [0.4, -0.3, 1.2];
    state.inputs.pose.rpy_deg = [0.0, 0.0, 15.0];
    let snap = Snap {
        state,
        offscreen: Offscreen::new().expect("a graphics adapter (see README: mesa-vulkan-drivers)"),
        texture: None,
    };
    let mut h = Harness::builder()
        .with_size(egui::vec2(1280.0, 720.0))
        .wgpu()
        .build_ui_state(snap_ui, snap);
    h.run_steps(4);
    h.run();
    h.snapshot_options(
        "ui_window",
        &SnapshotOptions::new().threshold(2.0).max_failed_pixels(200),
    );
}
