//! The 3D view: pointer input (camera navigation and the pose gizmo), then the picture with its
//! legend, the gizmo, the status banner (the assessment's verdict and its advice) and the debug
//! overlay.
//!
//! The view does not render 3D itself: it records its rectangle in [`ViewState::viewport`] and
//! paints [`ViewState::texture`], which the host ([`super::host::ViewHost`], in the window, the
//! tests and the benches) fills with the scene at that size from the same camera after this pass
//! and before egui paints. Input is handled first and the state updated right after, so the
//! legend, the gizmo and the texture all show this frame's pose. Picking uses the core's platform
//! geometry at the input pose, never the built scene; a cable under the cursor (no handle being
//! there) shows its tension, limits and length in a tooltip ([`super::cable_hover`]). Everything drawn in 3D (the grasp's
//! contact-force arrows included) is in the scene, so snapshots show it too.
//!
//! [`ViewState::viewport`]: super::state::ViewState::viewport
//! [`ViewState::texture`]: super::state::ViewState::texture

use egui::{Align2, Color32, FontId, Pos2, Rect, Sense, Stroke, Ui};
use glam::{Vec2, Vec3};

use crate::render::overlay::overlay_ui;
use crate::render::Camera;

use super::cable_hover::{cable_text, cable_under};
use super::gizmo::{self, Drag, Gizmo, Handle, Ray, WORLD_AXES};
use super::inputs::PoseInput;
use super::panels::verdict_color;
use super::state::ViewerState;

/// Background where there is no picture yet.
const EMPTY: Color32 = Color32::from_rgb(38, 42, 50);
/// Axis colours x, y, z.
pub const AXIS_COLORS: [Color32; 3] = [
    Color32::from_rgb(235, 70, 70),
    Color32::from_rgb(80, 200, 90),
    Color32::from_rgb(80, 130, 255),
];
/// Room kept free right of the verdict banner for the colour bar, points.
const BANNER_RIGHT_GAP: f32 = 130.0;
/// Colour of the handle under the cursor or being dragged.
const ACTIVE: Color32 = Color32::from_rgb(255, 220, 60);

fn gv(p: Pos2, rect: Rect) -> Vec2 {
    Vec2::new(p.x - rect.min.x, p.y - rect.min.y)
}

/// The 3D view filling `ui`.
pub fn view3d_ui(ui: &mut Ui, s: &mut ViewerState) {
    let rect = ui.max_rect();
    s.view.viewport = Some(rect);
    let size = Vec2::new(rect.width().max(1.0), rect.height().max(1.0));
    if s.view.fit_pending {
        s.fit_camera(size.x / size.y);
        s.view.fit_pending = false;
    }
    let response = ui.allocate_rect(rect, Sense::click_and_drag());
    handle_input(ui, s, &response, rect, size);
    s.view.interacting = response.dragged() && !response.drag_stopped();
    if s.update() {
        ui.ctx().request_repaint();
    }

    let painter = ui.painter_at(rect);
    match s.view.texture {
        Some(tex) => {
            painter.image(
                tex,
                rect,
                Rect::from_min_max(Pos2::ZERO, Pos2::new(1.0, 1.0)),
                Color32::WHITE,
            );
        }
        None => {
            painter.rect_filled(rect, 0.0, EMPTY);
        }
    }
    // A stale picture's legend (colour bar, status box) belongs to the earlier state: not shown,
    // so that the only verdict on screen is this state's (the banner says it).
    if let Some(scene) = s.scene.as_ref().filter(|_| !s.scene_stale) {
        overlay_ui(ui.ctx(), scene, &s.camera, rect);
    }
    paint_gizmo(&painter, s, rect, size);
    // The frame-time overlay goes below the banner, never over it.
    let top = banner(&painter, s, rect).map_or(rect.top(), |b| b.bottom());
    if s.view.show_debug {
        debug_overlay(&painter, s, rect, top);
    }
    // A cable under the cursor (when no handle is): its tension, limits and length.
    s.view.hovered_cable = match (s.view.drag, s.view.hovered, response.hover_pos(), &s.scene) {
        (None, None, Some(p), Some(scene)) if !s.scene_stale => {
            cable_under(scene, &s.camera, size, gv(p, rect))
        }
        _ => None,
    };
    let hint = match (s.view.drag, s.view.hovered, s.view.hovered_cable) {
        (Some(d), _, _) => Some(d.handle.describe().to_owned()),
        (None, Some(h), _) => Some(h.describe().to_owned()),
        (None, None, Some(c)) => cable_text(&s.assessment, c),
        _ => None,
    };
    if let Some(h) = hint {
        response.on_hover_text_at_pointer(h);
    }
}

/// The platform box at the input pose: centre, rotation and half extents (world, m).
fn platform_box(s: &ViewerState) -> Option<(Vec3, glam::Quat, Vec3)> {
    let gp = s.inputs.pose.to_gizmo()?;
    let p = &s.robot_file.platform;
    let v = |v: &nalgebra::Vector3<f64>| Vec3::new(v.x as f32, v.y as f32, v.z as f32);
    let center = gp.position + gp.rotation * v(&p.box_center);
    let half = 0.5 * v(&p.size);
    (center.is_finite() && half.is_finite()).then_some((center, gp.rotation, half))
}

fn current_gizmo(s: &ViewerState, size: Vec2) -> Option<(Gizmo, gizmo::GizmoPose)> {
    // While the motion timeline is shown the platform is not the panel's pose: no gizmo; nor
    // when the user hid it (G).
    if s.motion.showing() || !s.view.show_gizmo {
        return None;
    }
    let gp = s.inputs.pose.to_gizmo()?;
    Some((Gizmo::new(gp.position, gp.rotation, &s.camera, size), gp))
}

fn handle_input(ui: &Ui, s: &mut ViewerState, r: &egui::Response, rect: Rect, size: Vec2) {
    let pointer = ui.input(|i| i.pointer.latest_pos());
    let gizmo = current_gizmo(s, size);
    // Hover.
    s.view.hovered = match (s.view.drag, r.hover_pos(), gizmo) {
        (None, Some(p), Some((g, _))) => g.pick(&s.camera, size, gv(p, rect)),
        _ => None,
    };
    if r.drag_started_by(egui::PointerButton::Primary) {
        let origin = ui.input(|i| i.pointer.press_origin()).or(pointer);
        s.view.drag = None;
        if let (Some(p), Some((g, gp))) = (origin, gizmo) {
            let cursor = gv(p, rect);
            let ray = Ray::from_camera(&s.camera, cursor, size);
            let picked = g
                .pick(&s.camera, size, cursor)
                .map(|h| (h, gp.position))
                .or_else(|| {
                    let (c, q, half) = platform_box(s)?;
                    gizmo::ray_box(&ray, c, q, half).map(|t| (Handle::Plane, ray.at(t)))
                });
            if let Some((handle, anchor)) = picked {
                s.view.drag = Some(Drag::begin(
                    handle,
                    &g,
                    gp,
                    ray,
                    anchor,
                    s.camera.back(),
                    s.position_bounds(),
                ));
            }
        }
    }
    if r.dragged_by(egui::PointerButton::Primary) {
        match (s.view.drag, pointer) {
            (Some(d), Some(p)) => {
                let ray = Ray::from_camera(&s.camera, gv(p, rect), size);
                let snap = ui.input(|i| i.modifiers.ctrl);
                let pose = d.pose_for(&ray).map(|g| {
                    if snap {
                        d.snapped(g, gizmo::SNAP_M, gizmo::SNAP_DEG)
                    } else {
                        g
                    }
                });
                if let Some(new) = pose.and_then(|g| PoseInput::from_gizmo(&g)) {
                    s.inputs.pose = new;
                }
            }
            _ => {
                let d = r.drag_delta();
                gizmo::orbit(&mut s.camera, Vec2::new(d.x, d.y));
            }
        }
    }
    if r.dragged_by(egui::PointerButton::Secondary) || r.dragged_by(egui::PointerButton::Middle) {
        let d = r.drag_delta();
        gizmo::pan(&mut s.camera, Vec2::new(d.x, d.y), size);
    }
    if r.drag_stopped() || !ui.input(|i| i.pointer.primary_down()) {
        s.view.drag = None;
    }
    if r.hovered() {
        let scroll = ui.input(|i| i.smooth_scroll_delta.y);
        if scroll != 0.0 {
            if let Some(p) = r.hover_pos() {
                let extent = scene_extent(s);
                gizmo::zoom(
                    &mut s.camera,
                    scroll / 50.0,
                    gv(p, rect),
                    size,
                    0.02 * extent,
                    20.0 * extent,
                );
            }
        }
    }
}

fn scene_extent(s: &ViewerState) -> f32 {
    let (lo, hi) = s.robot_file.frame_bounds();
    ((hi - lo).norm() as f32).max(0.1)
}

fn project(camera: &Camera, p: Vec3, rect: Rect, size: Vec2) -> Option<Pos2> {
    camera
        .world_to_screen(p, size)
        .map(|(q, _)| Pos2::new(rect.min.x + q.x, rect.min.y + q.y))
}

fn paint_gizmo(painter: &egui::Painter, s: &ViewerState, rect: Rect, size: Vec2) {
    let Some((g, _)) = current_gizmo(s, size) else {
        return;
    };
    let active = s.view.drag.map(|d| d.handle).or(s.view.hovered);
    let cam = &s.camera;
    let Some(c) = project(cam, g.center, rect, size) else {
        return;
    };
    // Rings first (behind the arrows).
    for (k, axis) in g.platform_axes.iter().enumerate() {
        let col = if active == Some(Handle::Ring(k)) {
            ACTIVE
        } else {
            AXIS_COLORS[k].gamma_multiply(0.85)
        };
        let pts: Vec<Pos2> = gizmo::ring_points(g.center, *axis, g.ring_radius, 64)
            .into_iter()
            .filter_map(|p| project(cam, p, rect, size))
            .collect();
        let w = if active == Some(Handle::Ring(k)) {
            3.5
        } else {
            2.0
        };
        painter.add(egui::Shape::line(pts, Stroke::new(w, col)));
    }
    for (k, axis) in WORLD_AXES.iter().enumerate() {
        let Some(tip) = project(cam, g.center + g.arrow_length * *axis, rect, size) else {
            continue;
        };
        let col = if active == Some(Handle::Axis(k)) {
            ACTIVE
        } else {
            AXIS_COLORS[k]
        };
        let w = if active == Some(Handle::Axis(k)) {
            4.0
        } else {
            2.5
        };
        painter.line_segment(
            [c, tip],
            Stroke::new(w + 1.5, Color32::from_black_alpha(120)),
        );
        painter.arrow(c, tip - c, Stroke::new(w, col));
        painter.text(
            tip + (tip - c).normalized() * 9.0,
            Align2::CENTER_CENTER,
            ["x", "y", "z"][k],
            FontId::proportional(12.0),
            col,
        );
    }
    let disc = if active == Some(Handle::Plane) {
        ACTIVE
    } else {
        Color32::from_rgb(240, 240, 240)
    };
    painter.circle(
        c,
        gizmo::DISC_PX,
        disc.gamma_multiply(0.8),
        Stroke::new(1.5, Color32::from_black_alpha(160)),
    );
}

/// The verdict banner at the top left of the view, when the verdict is not feasible; returns
/// where it is.
fn banner(painter: &egui::Painter, s: &ViewerState, rect: Rect) -> Option<Rect> {
    let v = &s.assessment.verdict;
    if v.is_ok() {
        return None;
    }
    let col = verdict_color(v);
    painter.rect_stroke(
        rect.shrink(1.5),
        0.0,
        Stroke::new(3.0, col),
        egui::StrokeKind::Inside,
    );
    let mut text = v.text();
    if s.scene_stale {
        text.push_str("  (showing the last pose that could be drawn)");
    }
    text.push('\n');
    text.push_str(v.advice());
    // Left of the colour bar (at the top right, about 110 points wide), so they never overlap.
    let room = (rect.width() - BANNER_RIGHT_GAP - 16.0).max(120.0);
    let galley = painter.layout(
        text,
        FontId::proportional(14.0),
        Color32::WHITE,
        room - 20.0,
    );
    let box_rect = Rect::from_min_size(
        Pos2::new(rect.left() + 12.0, rect.top() + 12.0),
        galley.size() + egui::vec2(20.0, 10.0),
    );
    painter.rect_filled(box_rect, 6.0, col.gamma_multiply(0.85));
    painter.galley(box_rect.min + egui::vec2(10.0, 5.0), galley, Color32::WHITE);
    Some(box_rect)
}

fn debug_overlay(painter: &egui::Painter, s: &ViewerState, rect: Rect, top: f32) {
    let st = &s.view.stats;
    let f = &st.last;
    let fps = if st.interval_ms > 0.0 {
        1e3 / st.interval_ms
    } else {
        0.0
    };
    let text = format!(
        "frame {:.1} ms (avg {:.1})  ui {:.1}  3D {}  egui {:.1}  present {:.1}  solve {:.2} ms\n{:.0} fps  frames {} (3D drawn {})  {}x{} pt  {}  {}{}   F3 hides",
        f.frame_ms,
        st.frame_ms_avg,
        f.ui_ms,
        if f.render_ms > 0.0 {
            format!("{:.1}", f.render_ms)
        } else {
            "reused".into()
        },
        f.egui_ms,
        f.present_ms,
        s.solve_ms,
        fps,
        st.frames,
        st.frames_3d,
        rect.width() as u32,
        rect.height() as u32,
        if st.adapter.is_empty() {
            "adapter: ?"
        } else {
            &st.adapter
        },
        st.antialiasing,
        if st.drag_scale > 0.0 && st.drag_scale < 1.0 {
            format!(", drag ×{}", st.drag_scale)
        } else {
            String::new()
        },
    );
    let galley = painter.layout_no_wrap(
        text,
        FontId::monospace(12.0),
        Color32::from_rgb(255, 240, 160),
    );
    let r = Rect::from_min_size(
        egui::pos2(rect.left() + 10.0, top + 10.0),
        galley.size() + egui::vec2(12.0, 8.0),
    );
    painter.rect_filled(r, 4.0, Color32::from_black_alpha(190));
    painter.galley(r.min + egui::vec2(6.0, 4.0), galley, Color32::WHITE);
}
