//! The 3D view: pointer input (camera navigation and the pose gizmo), then the picture with its
//! legend, the gizmo, the status banner (the assessment's verdict and its advice) and the debug
//! overlay.
//!
//! The view does not render 3D itself: it records its rectangle in [`ViewState::viewport`] and
//! paints [`ViewState::texture`], which the host ([`super::host::ViewHost`], in the window, the
//! tests and the benches) fills with the scene at that size from the same camera after this pass
//! and before egui paints. Input is handled before anything is laid out ([`view_input`]) and the
//! state updated right after, so the panels, the legend, the gizmo and the texture all show this
//! frame's pose. Picking uses the core's platform
//! geometry at the input pose, never the built scene; a cable under the cursor (no handle being
//! there) shows its tension, limits and length in a tooltip ([`super::cable_hover`]), and a click
//! on it opens its limits editor ([`super::cable_editor`]). The view cube in the bottom-right
//! corner picks an orthographic view ([`super::view_cube`]); all the overlays sit in the
//! rectangles of one layout ([`OverlayLayout`]). Everything drawn in 3D (the grasp's
//! contact-force arrows included) is in the scene, so snapshots show it too.
//!
//! [`ViewState::viewport`]: super::state::ViewState::viewport
//! [`ViewState::texture`]: super::state::ViewState::texture

use egui::{Align2, Color32, FontId, Pos2, Rect, Sense, Stroke, Ui};
use glam::{Vec2, Vec3};

use crate::render::layout::OverlayLayout;
use crate::render::lean_shapes::{bordered, circle, segments_for};
use crate::render::overlay::overlay_ui;
use crate::render::Camera;

use super::cable_hover::{cable_text, cable_under, obstacle_text};
use super::gizmo::{self, Drag, Gizmo, Handle, Ray, WORLD_AXES};
use super::inputs::PoseInput;
use super::state::ViewerState;
use super::style::verdict_color;
use super::view_cube::view_cube_ui;

/// Background where there is no picture yet.
const EMPTY: Color32 = Color32::from_rgb(38, 42, 50);
/// Axis colours x, y, z.
pub const AXIS_COLORS: [Color32; 3] = [
    Color32::from_rgb(235, 70, 70),
    Color32::from_rgb(80, 200, 90),
    Color32::from_rgb(80, 130, 255),
];
/// Colour of the handle under the cursor or being dragged.
const ACTIVE: Color32 = Color32::from_rgb(255, 220, 60);

fn gv(p: Pos2, rect: Rect) -> Vec2 {
    Vec2::new(p.x - rect.min.x, p.y - rect.min.y)
}

/// The 3D view's widget id: its input is read by [`view_input`] before anything is laid out.
fn view_id() -> egui::Id {
    egui::Id::unique("cdpr_view3d")
}

/// The 3D view's pointer input of this pass (camera navigation and the gizmo's drag), handled
/// before the panels are laid out, so that the panels, the 3D view and the picture all show the
/// pose this pass's drag gives (and no second frame is needed to bring the panel up to date).
/// egui decides interaction at the start of a pass from the widgets' rectangles of the last pass
/// (`Context::read_response`), and the view's rectangle is the one it had then
/// ([`ViewState::viewport`](super::state::ViewState::viewport)); nothing happens before the
/// view's first pass.
pub fn view_input(ui: &Ui, s: &mut ViewerState) {
    let Some(response) = ui.ctx().read_response(view_id()) else {
        return;
    };
    let rect = response.rect;
    let size = Vec2::new(rect.width().max(1.0), rect.height().max(1.0));
    handle_input(ui, s, &response, rect, size);
}

/// The 3D view filling `ui` (its input already handled by [`view_input`] this pass).
pub fn view3d_ui(ui: &mut Ui, s: &mut ViewerState) {
    let rect = ui.max_rect();
    s.view.viewport = Some(rect);
    let size = Vec2::new(rect.width().max(1.0), rect.height().max(1.0));
    if s.view.fit_pending {
        s.fit_camera(size.x / size.y);
        s.view.fit_pending = false;
    }
    ui.advance_cursor_after_rect(rect);
    let response = ui.interact(rect, view_id(), Sense::click_and_drag());
    // A drag in the view, or the motion timeline playing: the picture changes every frame, and
    // the host may draw it the cheap way until that stops (`ViewHost`).
    s.view.interacting = (response.dragged() && !response.drag_stopped()) || s.motion.playing;
    // The panels' edits of this pass, so that the gizmo and the legend show them; the panels
    // themselves show them next pass.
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
    paint_gizmo(&painter, s, rect, size);
    // Every overlay in its own rectangle of the one layout: none covers another.
    let layout = OverlayLayout::for_viewport(rect);
    let mut occupied: Vec<Rect> = Vec::new();
    occupied.extend(banner(&painter, s, &layout));
    if let (true, Some(room)) = (s.view.show_debug, layout.stats) {
        occupied.push(debug_overlay(&painter.with_clip_rect(room), s, rect, room));
    }
    if let Some(room) = layout.view_cube {
        occupied.push(view_cube_ui(ui, s, room));
    }
    // A stale picture's legend (colour bar, status box) belongs to the earlier state: not shown,
    // so that the only verdict on screen is this state's (the banner says it).
    if let Some(scene) = s.scene.as_ref().filter(|_| !s.scene_stale) {
        overlay_ui(ui.ctx(), scene, &s.camera, &layout, &occupied);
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
        // Nothing of the robot under the cursor: an obstacle, by name.
        (None, None, None) => response
            .hover_pos()
            .filter(|_| !s.assessment.room.is_empty())
            .and_then(|p| obstacle_text(&s.assessment, &s.camera, size, gv(p, rect))),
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
    let g = Gizmo::scaled(
        gp.position,
        gp.rotation,
        &s.camera,
        size,
        s.view.gizmo_scale,
    );
    Some((g, gp))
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
    // A click on a cable (no handle under the cursor) opens its limits editor beside it.
    if r.clicked_by(egui::PointerButton::Primary) && s.view.hovered.is_none() {
        if let Some(c) = s.view.hovered_cable {
            s.view.cable_editor = Some(c);
            s.view.cable_editor_at = r.interact_pointer_pos().or(pointer);
        }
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
    // Rings first (behind the arrows), with as few points as keep each chord within a quarter
    // of a pixel of the circle (38 at the default size: the window repaints the gizmo every drag
    // frame, and a CPU rasteriser pays per triangle).
    let ppp = painter.pixels_per_point();
    let segments = segments_for(g.ring_px() * ppp, 0.25);
    for (k, axis) in g.platform_axes.iter().enumerate() {
        let col = if active == Some(Handle::Ring(k)) {
            ACTIVE
        } else {
            AXIS_COLORS[k].gamma_multiply(0.85)
        };
        let pts: Vec<Pos2> = gizmo::ring_points(g.center, *axis, g.ring_radius, segments)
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
    // Fill and border in one mesh (egui's circle: ~230 triangles).
    let r = g.disc_px();
    painter.add(egui::Shape::mesh(bordered(
        &circle(c, r, segments_for(r * ppp, 0.1)),
        disc.gamma_multiply(0.8),
        Stroke::new(1.5, Color32::from_black_alpha(160)),
        1.0 / ppp,
    )));
}

/// Text wrapped to `width` and cut (with an ellipsis) to the rows that fit `height`.
fn fitted(
    painter: &egui::Painter,
    text: String,
    font: FontId,
    color: Color32,
    width: f32,
    height: f32,
) -> std::sync::Arc<egui::Galley> {
    let row = painter.fonts_mut(|f| f.row_height(&font)).max(1.0);
    let mut job = egui::text::LayoutJob::simple(text, font, color, width.max(1.0));
    job.wrap.max_rows = ((height / row).floor() as usize).max(1);
    painter.layout_job(job)
}

/// The verdict banner in the layout's banner rectangle, when the verdict is not feasible (with a
/// coloured border around the whole view); returns where it is.
fn banner(painter: &egui::Painter, s: &ViewerState, layout: &OverlayLayout) -> Option<Rect> {
    let v = &s.assessment.verdict;
    if v.is_ok() {
        return None;
    }
    let col = verdict_color(v);
    painter.rect_stroke(
        layout.viewport.shrink(1.5),
        0.0,
        Stroke::new(3.0, col),
        egui::StrokeKind::Inside,
    );
    let mut text = v.text();
    if s.scene_stale {
        text.push_str("  (showing the last pose that could be drawn)");
    }
    let advice = s.assessment.advice();
    if !advice.is_empty() {
        text.push('\n');
        text.push_str(advice);
    }
    let room = layout.banner;
    let painter = painter.with_clip_rect(room);
    let galley = fitted(
        &painter,
        text,
        FontId::proportional(14.0),
        Color32::WHITE,
        room.width() - 20.0,
        room.height() - 10.0,
    );
    let box_rect =
        Rect::from_min_size(room.min, galley.size() + egui::vec2(20.0, 10.0)).intersect(room);
    painter.rect_filled(box_rect, 6.0, col.gamma_multiply(0.85));
    painter.galley(box_rect.min + egui::vec2(10.0, 5.0), galley, Color32::WHITE);
    Some(box_rect)
}

/// The F3 frame-time text in `room` (short lines, wrapped and cut to the room); returns where it
/// is drawn.
fn debug_overlay(painter: &egui::Painter, s: &ViewerState, view: Rect, room: Rect) -> Rect {
    let st = &s.view.stats;
    let f = &st.last;
    // Frames a second from the smoothed interval, as the frame time beside it is smoothed.
    let fps = if st.interval_ms_avg > 0.0 {
        1e3 / st.interval_ms_avg
    } else {
        0.0
    };
    let text = format!(
        "frame {:.1} ms (avg {:.1})  avg {:.0} fps\nui {:.1}  3D {}  egui {:.1}\npresent {:.1}  solve {:.2} ms\nframes {} (3D drawn {})  {}x{} pt\n{}  {}{}\nF3 hides",
        f.frame_ms,
        st.frame_ms_avg,
        fps,
        f.ui_ms,
        if f.render_ms > 0.0 {
            format!("{:.1}", f.render_ms)
        } else {
            "reused".into()
        },
        f.egui_ms,
        f.present_ms,
        s.solve_ms,
        st.frames,
        st.frames_3d,
        view.width() as u32,
        view.height() as u32,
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
    let galley = fitted(
        painter,
        text,
        FontId::monospace(12.0),
        Color32::from_rgb(255, 240, 160),
        room.width() - 12.0,
        room.height() - 8.0,
    );
    let r = Rect::from_min_size(room.min, galley.size() + egui::vec2(12.0, 8.0)).intersect(room);
    painter.rect_filled(r, 4.0, Color32::from_black_alpha(190));
    painter.galley(r.min + egui::vec2(6.0, 4.0), galley, Color32::WHITE);
    r
}
