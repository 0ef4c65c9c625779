//! Readable pictures and CAD views (a module of `tests/ui.rs`, so it shares its harnesses and
//! link): numbers never show as "-0.00"; the orthographic views from the keys and the view cube,
//! and the gizmo dragged in them.

use cdpr::render::camera::Projection;
use cdpr::render::layout::OverlayLayout;
use cdpr::render::ViewPreset;
use cdpr::ui::gizmo::Handle;
use cdpr::ui::view_cube::{cube_geometry, faces};
use cdpr::ui::ViewerState;
use egui::Key;
use egui_kittest::kittest::{NodeT, Queryable};
use egui_kittest::Harness;

use super::{
    drag, drag_the_z_arrow_up, gizmo, harness, on_screen, platform_on_screen, tall_harness,
};

/// Where the view cube shows the face of `preset` on the screen, points.
fn cube_face(h: &Harness<'static, ViewerState>, preset: ViewPreset) -> egui::Pos2 {
    let s = h.state();
    let rect = s.view.viewport.expect("laid out");
    let room = OverlayLayout::for_viewport(rect)
        .view_cube
        .expect("room for the view cube");
    let (center, half) = cube_geometry(room);
    let face = faces(&s.camera)
        .into_iter()
        .find(|f| f.preset == preset)
        .expect("the face is in view");
    center + face.center * half
}

/// The keys 2, 3, 4 give orthographic front, top and side views, 1 the perspective iso view,
/// 5 switches the projection; a click on a face of the view cube gives that face's view, and
/// the button under the cube switches the projection too.
#[test]
fn keys_and_the_view_cube_switch_to_orthographic_views_and_back() {
    let mut h = harness(ViewerState::seed());
    h.run();
    assert_eq!(h.state().camera.projection, Projection::Perspective);
    for (key, preset) in [
        (Key::Num2, ViewPreset::Front),
        (Key::Num3, ViewPreset::Top),
        (Key::Num4, ViewPreset::Side),
    ] {
        h.key_press(key);
        h.run();
        let c = h.state().camera;
        assert_eq!(c.projection, Projection::Orthographic, "{preset:?}");
        assert_eq!((c.azimuth_deg, c.elevation_deg), preset.angles_deg());
    }
    h.key_press(Key::Num1);
    h.run();
    assert_eq!(h.state().camera.projection, Projection::Perspective);
    // The iso view's cube shows the top face: a click on it gives the orthographic top view.
    let at = cube_face(&h, ViewPreset::Top);
    h.get_by_label("view cube");
    h.event(egui::Event::PointerMoved(at));
    h.run();
    h.event(super::primary(at, true));
    h.event(super::primary(at, false));
    h.run();
    let c = h.state().camera;
    assert_eq!(c.projection, Projection::Orthographic);
    assert_eq!(
        (c.azimuth_deg, c.elevation_deg),
        ViewPreset::Top.angles_deg()
    );
    // The whole frame is in view (fitted).
    let (lo, hi) = h.state().scene.as_ref().expect("scene").bounds;
    let rect = h.state().view.viewport.expect("laid out");
    for corner in [lo, hi, glam::Vec3::new(lo.x, hi.y, lo.z)] {
        assert!(rect.contains(on_screen(h.state(), corner)), "{corner}");
    }
    // 5 and the button under the cube switch the projection, nothing else.
    h.key_press(Key::Num5);
    h.run();
    assert_eq!(h.state().camera.projection, Projection::Perspective);
    assert_eq!(h.state().camera.elevation_deg, c.elevation_deg);
    h.get_by_label("perspective").click();
    h.run();
    assert_eq!(h.state().camera, c);
}

/// In the orthographic front view the z arrow still drags the platform up: the grabbed point
/// stays under the cursor, so the platform rises by the drag's length in pixels times the view's
/// metres per pixel, and the camera does not move.
#[test]
fn the_gizmo_drags_the_platform_in_an_orthographic_view() {
    let mut h = harness(ViewerState::seed());
    h.run();
    h.key_press(Key::Num2);
    h.run();
    let s = h.state();
    assert_eq!(s.camera.projection, Projection::Orthographic);
    let rect = s.view.viewport.expect("laid out");
    let m_per_px = s.camera.metres_per_pixel(s.camera.target, rect.height());
    let (before, after, moved) = drag_the_z_arrow_up(&mut h, 60.0);
    let rise = after.position[2] - before.position[2];
    let expected = f64::from(60.0 * m_per_px);
    assert!(
        (rise - expected).abs() < 0.03 * expected,
        "rose {rise} m, expected {expected} m"
    );
    assert!(
        moved.x.abs() < 1.0 && (moved.y + 60.0).abs() < 2.0,
        "{moved:?}"
    );
    // The centre disc in the orthographic top view: a move in the floor plane, by the pixels.
    h.key_press(Key::Num3);
    h.run();
    let s = h.state();
    let (g, size) = gizmo(s);
    let grab = platform_on_screen(s);
    let cursor = glam::Vec2::new(grab.x - rect.min.x, grab.y - rect.min.y);
    assert_eq!(g.pick(&s.camera, size, cursor), Some(Handle::Plane));
    let before = s.inputs.pose;
    drag(&mut h, grab, egui::vec2(45.0, 25.0), 10);
    let s = h.state();
    let moved = platform_on_screen(s) - grab;
    assert!(
        (moved.x - 45.0).abs() < 2.0 && (moved.y - 25.0).abs() < 2.0,
        "{moved:?}"
    );
    let dz = s.inputs.pose.position[2] - before.position[2];
    assert!(
        dz.abs() < 1e-3,
        "the top view's plane is the floor's: dz = {dz}"
    );
}

/// The grasp's contact forces include values a hair below zero (the friction components of a
/// straight hang); the panel writes them as 0.00, never "-0.00", like every other number.
#[test]
fn no_number_in_the_panel_reads_minus_zero() {
    let mut s = ViewerState::seed();
    s.inputs.grasp.enabled = true;
    s.inputs.grasp.object_mass = 1.0;
    s.inputs.grasp.squeeze = 6.0;
    let mut h = tall_harness(s);
    h.run();
    h.get_by_label("Grasp").click();
    h.run();
    let forces: Vec<f64> = match &h.state().assessment.grasp {
        Some(Ok(g)) => g.contact_forces.iter().flatten().copied().collect(),
        other => panic!("a grasp: {other:?}"),
    };
    // `format!("{:.2}")` would have written one of these as -0.00.
    assert!(forces.iter().any(|f| *f < 0.0 && *f > -0.005), "{forces:?}");
    assert!(h.query_all_by_label("0.00").count() > 0);
    for bad in ["-0.0", "-0 "] {
        let found: Vec<String> = h
            .query_all_by_label_contains(bad)
            .filter_map(|n| {
                // A label's text is its accesskit value; other widgets have a label.
                let node = n.accesskit_node();
                node.value().or_else(|| node.label())
            })
            .collect();
        assert!(found.is_empty(), "{bad}: {found:?}");
    }
}
