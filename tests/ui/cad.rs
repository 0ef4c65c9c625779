//! What CASPR and CAD users expect in the 3D view: arrows for the load (a module of `tests/ui.rs`,
//! so it shares its harnesses and link).

use super::harness;
use cdpr::render::load::{palette, weight_at, LONGEST};
use cdpr::render::scene::SceneArrow;
use cdpr::ui::ViewerState;
use egui_kittest::kittest::Queryable;
use glam::Vec3;

fn arrows(s: &ViewerState, color: [u8; 4]) -> Vec<SceneArrow> {
    let scene = s.scene.as_ref().expect("a scene");
    scene
        .arrows
        .iter()
        .filter(|a| a.color == color)
        .copied()
        .collect()
}

#[test]
fn the_load_is_drawn_as_arrows_that_follow_the_panel() {
    let mut h = harness(ViewerState::seed());
    h.run();
    // Gravity on, nothing applied: one weight arrow at the centre of mass, pointing down.
    let (com, weight) = weight_at(&h.state().assessment).expect("the seed has a weight");
    let w = arrows(h.state(), palette::WEIGHT);
    assert_eq!(w.len(), 1);
    assert!((w[0].start - com).length() < 1e-6);
    assert!((w[0].end - w[0].start).normalize().dot(Vec3::NEG_Z) > 0.999_999);
    assert!(arrows(h.state(), palette::FORCE).is_empty());
    assert!(arrows(h.state(), palette::MOMENT).is_empty());
    // A sideways force of twice the weight: a force arrow along +x ending at the platform origin,
    // twice as long as the weight's (now the longest).
    let fx = 2.0 * f64::from(weight.length());
    h.get_by_label("force x (N)").set_value_accesskit(fx);
    h.run();
    let s = h.state();
    let origin = s.assessment.pose.position.map(|v| v as f32);
    let f = arrows(s, palette::FORCE);
    assert_eq!(f.len(), 1);
    assert!((f[0].end - Vec3::from(<[f32; 3]>::from(origin))).length() < 1e-6);
    let flen = (f[0].end - f[0].start).length();
    let wlen = {
        let w = arrows(s, palette::WEIGHT);
        (w[0].end - w[0].start).length()
    };
    assert!((flen / wlen - 2.0).abs() < 1e-4, "{flen} vs {wlen}");
    let (lo, hi) = s.scene.as_ref().expect("scene").bounds;
    assert!(flen < LONGEST * (hi - lo).length());
    assert!((f[0].end - f[0].start).normalize().dot(Vec3::X) > 0.999_999);
    // A moment about z: the curved arrow appears.
    h.get_by_label("moment z (N·m)").set_value_accesskit(40.0);
    h.run();
    assert_eq!(arrows(h.state(), palette::MOMENT).len(), 26);
    // Gravity off: the weight arrow goes.
    h.get_by_label("gravity").click();
    h.run();
    assert!(arrows(h.state(), palette::WEIGHT).is_empty());
    assert_eq!(arrows(h.state(), palette::FORCE).len(), 1);
    // The checkbox hides all of them, and brings them back.
    h.get_by_label("show load arrows").click();
    h.run();
    assert!(!h.state().view.show_load);
    assert!(arrows(h.state(), palette::FORCE).is_empty());
    assert!(arrows(h.state(), palette::MOMENT).is_empty());
    h.get_by_label("show load arrows").click();
    h.run();
    assert_eq!(arrows(h.state(), palette::FORCE).len(), 1);
}

#[test]
fn hovering_a_cable_tells_its_tension_limits_and_length() {
    let mut h = harness(ViewerState::seed());
    h.run();
    // Cable 2 at its projected midpoint (where its number is written).
    let mid = {
        let scene = h.state().scene.as_ref().expect("scene");
        super::on_screen(h.state(), scene.cables[1].midpoint())
    };
    h.event(egui::Event::PointerMoved(mid));
    h.run();
    let s = h.state();
    assert_eq!(s.view.hovered, None);
    assert_eq!(s.view.hovered_cable, Some(2));
    let t = s.assessment.solution.as_ref().expect("solution").tensions[1];
    let l = s.assessment.cables.as_ref().expect("cables").lengths[1];
    let text = format!("cable 2: {t:.1} N (limits 0.0 to ∞ N), length {l:.4} m");
    // The tooltip is on screen (egui gives it a node and its label one).
    assert!(h.query_all_by_label(&text).next().is_some(), "{text}");
    // Away from every cable and handle (the floor's far corner): no cable, no tooltip.
    let rect = h.state().view.viewport.expect("laid out");
    h.event(egui::Event::PointerMoved(
        rect.right_bottom() - egui::vec2(8.0, 8.0),
    ));
    h.run();
    assert_eq!(h.state().view.hovered_cable, None);
    assert!(h.query_all_by_label(&text).next().is_none());
}

#[test]
fn arrow_keys_nudge_the_platform_and_each_press_is_one_undo_step() {
    use egui::{Key, Modifiers};
    let mut h = harness(ViewerState::seed());
    h.run();
    let start = h.state().inputs.pose.position;
    let near = |a: [f64; 3], b: [f64; 3]| a.iter().zip(&b).all(|(x, y)| (x - y).abs() < 1e-9);
    h.key_press(Key::ArrowRight);
    h.run();
    h.key_press_modifiers(Modifiers::SHIFT, Key::ArrowUp);
    h.run();
    h.key_press(Key::PageDown);
    h.run();
    h.key_press(Key::ArrowLeft);
    h.run();
    let (dx, big) = (cdpr::ui::NUDGE_M, cdpr::ui::NUDGE_LARGE_M);
    let want = [start[0], start[1] + big, start[2] - dx];
    assert!(
        near(h.state().inputs.pose.position, want),
        "{:?}",
        h.state().inputs.pose.position
    );
    // The solver followed: the assessment is at the nudged pose.
    let p = h.state().assessment.pose.position;
    assert!(near([p.x, p.y, p.z], want));
    // One Ctrl+Z undoes one press (the last ←).
    h.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    h.run();
    assert!(near(
        h.state().inputs.pose.position,
        [start[0] + dx, want[1], want[2]]
    ));
    // Two presses that come in one frame (a slow frame on a CPU rasteriser) are two nudges.
    let left = egui::Event::Key {
        key: Key::ArrowLeft,
        physical_key: None,
        pressed: true,
        repeat: false,
        modifiers: Modifiers::NONE,
    };
    h.event(left.clone());
    h.event(left);
    h.run();
    assert!(near(
        h.state().inputs.pose.position,
        [start[0] - dx, want[1], want[2]]
    ));
}

#[test]
fn a_ctrl_drag_of_the_z_arrow_moves_in_whole_grid_steps() {
    let run = |ctrl: bool| {
        let mut h = harness(ViewerState::seed());
        h.run();
        let s = h.state();
        let grab = super::z_arrow_grip(s);
        let before = s.inputs.pose.position;
        if ctrl {
            h.event(egui::Event::ModifiersChanged(egui::Modifiers::CTRL));
        }
        super::drag(&mut h, grab, egui::vec2(0.0, -53.0), 10);
        h.event(egui::Event::ModifiersChanged(egui::Modifiers::NONE));
        h.run();
        let after = h.state().inputs.pose.position;
        assert_eq!((after[0], after[1]), (before[0], before[1]));
        after[2] - before[2]
    };
    let step = f64::from(cdpr::ui::gizmo::SNAP_M);
    let free = run(false);
    let snapped = run(true);
    // The free drag ends between grid steps (53 points is not a whole number of them here); the
    // Ctrl drag ends on the nearest whole step to it.
    assert!(free > step, "{free}");
    assert!(
        ((free / step).round() * step - snapped).abs() < 1e-5,
        "{free} vs {snapped}"
    );
    assert!(
        ((snapped / step).round() - snapped / step).abs() < 1e-4,
        "{snapped}"
    );
    assert!(
        (free - snapped).abs() > 1e-4,
        "{free} is already on the grid: pick another drag"
    );
}

#[test]
fn g_hides_the_gizmo_and_a_drag_there_then_orbits() {
    let mut h = harness(ViewerState::seed());
    h.run();
    let s = h.state();
    let grab = super::z_arrow_grip(s);
    let (pose, camera) = (s.inputs.pose, s.camera);
    h.key_press(egui::Key::G);
    h.run();
    assert!(!h.state().view.show_gizmo);
    super::drag(&mut h, grab, egui::vec2(0.0, -40.0), 8);
    let s = h.state();
    assert_eq!(s.inputs.pose, pose, "no handle to drag");
    assert_ne!(s.camera, camera, "the drag orbited");
    assert_eq!(s.view.hovered, None);
    h.key_press(egui::Key::G);
    h.run();
    assert!(h.state().view.show_gizmo);
    let camera = h.state().camera;
    let s = h.state();
    let grab = super::z_arrow_grip(s);
    super::drag(&mut h, grab, egui::vec2(0.0, -40.0), 8);
    assert_eq!(h.state().camera, camera);
    assert!(h.state().inputs.pose.position[2] > pose.position[2]);
}

/// `]` grows the gizmo by 1.25 a press and `[` shrinks it, within 0.5 … 3; the help window's
/// slider sets it too. A grab at 1.5 times the default arrow's length picks and drags the grown z
/// arrow, where the default one ends short of it.
#[test]
fn the_gizmo_can_be_resized_and_its_grown_arrow_dragged() {
    use cdpr::ui::gizmo::{Gizmo, Handle, GIZMO_SCALE};
    let mut h = harness(ViewerState::seed());
    h.run();
    let (g1, size) = super::gizmo(h.state());
    h.key_press(egui::Key::CloseBracket);
    h.key_press(egui::Key::CloseBracket);
    h.run();
    let scale = h.state().view.gizmo_scale;
    assert!((scale - 1.5625).abs() < 1e-6, "{scale}");
    let s = h.state();
    let gp = s.inputs.pose.to_gizmo().expect("pose");
    let g = Gizmo::scaled(gp.position, gp.rotation, &s.camera, size, scale);
    assert!((g.arrow_length / g1.arrow_length - scale).abs() < 1e-5);
    assert!((g.ring_radius / g1.ring_radius - scale).abs() < 1e-5);
    assert!((g.disc_px() - scale * cdpr::ui::gizmo::DISC_PX).abs() < 1e-5);
    let grab = super::on_screen(s, g.center + 1.5 * g1.arrow_length * Vec3::Z);
    let rect = s.view.viewport.expect("laid out");
    let cursor = glam::Vec2::new(grab.x - rect.min.x, grab.y - rect.min.y);
    assert_eq!(g.pick(&s.camera, size, cursor), Some(Handle::Axis(2)));
    assert_eq!(
        g1.pick(&s.camera, size, cursor),
        None,
        "past the default tip"
    );
    let (z, camera) = (s.inputs.pose.position[2], s.camera);
    super::drag(&mut h, grab, egui::vec2(0.0, -40.0), 8);
    assert_eq!(h.state().camera, camera);
    assert!(h.state().inputs.pose.position[2] > z + 0.05);
    // Within its range however often pressed.
    for _ in 0..20 {
        h.key_press(egui::Key::OpenBracket);
    }
    h.run();
    assert_eq!(h.state().view.gizmo_scale, *GIZMO_SCALE.start());
    // The slider in the help window (F1).
    h.key_press(egui::Key::F1);
    h.run();
    super::slider(&h, "gizmo size ×").set_value_accesskit(2.0);
    h.run();
    assert_eq!(h.state().view.gizmo_scale, 2.0);
}

/// Hovering an obstacle names it and says what hits it: the platform inside the warehouse bay's
/// machine (the home pose), the machine's centre on screen, below the platform.
#[test]
fn hovering_an_obstacle_names_it_and_what_hits_it() {
    let mut state = ViewerState::seed();
    state.inputs.room = cdpr::core::room::Room::read(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/assets/rooms/warehouse.toml"
    )))
    .expect("the warehouse room");
    state.inputs.pose.position = [1.5, 1.0, 1.6];
    state.update();
    let mut h = harness(state);
    h.run();
    // The pick shelf, on the floor, far from every cable and handle.
    let at = super::on_screen(h.state(), glam::Vec3::new(-1.5, -1.3, 0.1));
    h.event(egui::Event::PointerMoved(at));
    h.run();
    assert_eq!(h.state().view.hovered_cable, None);
    assert!(h
        .query_all_by_label("obstacle 'pick shelf'")
        .next()
        .is_some());
    // Lowered into the machine: hovering it says what hits it.
    h.state_mut().inputs.pose.position = [0.0, 0.0, 1.6];
    h.state_mut().update();
    h.run();
    let at = super::on_screen(h.state(), glam::Vec3::new(0.3, -0.3, 0.4));
    h.event(egui::Event::PointerMoved(at));
    h.run();
    let label = "obstacle 'machine': finger 1 hits 'machine' (-0.100 m)";
    assert!(
        h.query_all_by_label_contains(label).next().is_some(),
        "{label}"
    );
}

/// Issue #25 item 8: during a gizmo drag the 3D view holds its colour map still; the Tensions
/// bar chart uses the same map, not one recomputed from the moving tensions (they differed, so a
/// bar and its cable had two colours).
#[test]
fn the_bar_chart_keeps_the_3d_views_colours_during_a_drag() {
    let mut h = harness(ViewerState::seed());
    h.run();
    let s = h.state();
    let grab = super::z_arrow_grip(s);
    let button = super::primary;
    h.event(egui::Event::PointerMoved(grab));
    h.step();
    h.event(button(grab, true));
    h.step();
    for k in 1..=12 {
        h.event(egui::Event::PointerMoved(
            grab + egui::vec2(0.0, -8.0 * k as f32),
        ));
        h.step();
    }
    let s = h.state();
    assert!(s.view.drag.is_some(), "still dragging");
    let scene = s.scene.as_ref().expect("a scene");
    let tensions = s.assessment.tensions().expect("tensions");
    let limits: Vec<(f64, f64)> = s
        .assessment
        .robot
        .cables
        .iter()
        .map(|c| (c.limits.min, c.limits.max))
        .collect();
    let fresh = cdpr::render::ColorMap::default_range(&limits, tensions);
    assert_ne!(fresh, scene.color_map, "the drag moved the tensions' range");
    assert_eq!(
        cdpr::ui::shown::bar_colors(s, &limits, tensions),
        scene.color_map
    );
    h.event(button(grab + egui::vec2(0.0, -96.0), false));
    h.run();
}
