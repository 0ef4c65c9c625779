//! The view cube: a small cube in the corner of the 3D view, turned as the camera is, whose faces
//! pick the orthographic view from that side.
//!
//! [`faces`] is pure: the faces of a cube of half-side 1 that face the camera, projected along the
//! camera's own right and up axes (always parallel, whatever the camera's projection), in units of
//! the half-side with y down. [`face_at`] finds the face under a point. [`view_cube_ui`] draws them
//! in the rectangle the overlay layout reserved ([`crate::render::layout::OverlayLayout`]), lights
//! the face under the pointer, and on a click turns the camera to that face's view
//! ([`ViewerState::set_preset`]: orthographic, fitted). A button under the cube shows the
//! projection and switches it (the key 5 does the same). A drag that starts on the cube orbits, as
//! anywhere else in the view (the cube only takes clicks).

use egui::{Color32, FontId, Pos2, Rect, Sense, Stroke, Ui, Vec2};
use glam::Vec3;

use crate::render::camera::Projection;
use crate::render::{Camera, ViewPreset};

use super::state::ViewerState;

/// The six faces: the view each picks, its outward normal (world) and its label.
pub const FACES: [(ViewPreset, Vec3, &str); 6] = [
    (ViewPreset::Front, Vec3::NEG_Y, "front"),
    (ViewPreset::Back, Vec3::Y, "back"),
    (ViewPreset::Side, Vec3::X, "right"),
    (ViewPreset::Left, Vec3::NEG_X, "left"),
    (ViewPreset::Top, Vec3::Z, "top"),
    (ViewPreset::Bottom, Vec3::NEG_Z, "bottom"),
];

/// Height of the projection button under the cube, points.
pub const BUTTON_H: f32 = 20.0;

/// A face of the cube as seen by the camera.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Face {
    /// The view it picks.
    pub preset: ViewPreset,
    /// Its label.
    pub label: &'static str,
    /// Its corners, in half-sides from the cube's centre, y down.
    pub corners: [Vec2; 4],
    /// Its centre, likewise.
    pub center: Vec2,
    /// How squarely it faces the camera, 0 … 1.
    pub facing: f32,
}

/// The camera's right and up axes (world).
fn screen_axes(camera: &Camera) -> (Vec3, Vec3) {
    let back = camera.back();
    let right = Vec3::Z.cross(back).normalize_or(Vec3::X);
    (right, back.cross(right))
}

/// The faces of the cube that face `camera`.
pub fn faces(camera: &Camera) -> Vec<Face> {
    let (right, up) = screen_axes(camera);
    let back = camera.back();
    let to_screen = |p: Vec3| glam::Vec2::new(p.dot(right), -p.dot(up));
    FACES
        .iter()
        .filter_map(|&(preset, n, label)| {
            let facing = n.dot(back);
            if facing <= 0.02 {
                return None;
            }
            let a = if n.z.abs() > 0.5 { Vec3::X } else { Vec3::Z };
            let t1 = a.cross(n).normalize();
            let t2 = n.cross(t1);
            let c = [n + t1 + t2, n - t1 + t2, n - t1 - t2, n + t1 - t2].map(|p| {
                let s = to_screen(p);
                Vec2::new(s.x, s.y)
            });
            let m = to_screen(n);
            Some(Face {
                preset,
                label,
                corners: c,
                center: Vec2::new(m.x, m.y),
                facing,
            })
        })
        .collect()
}

/// True when `p` is inside the convex quadrilateral `q` (either winding).
fn inside(q: &[Vec2; 4], p: Vec2) -> bool {
    let mut sign = 0.0f32;
    for k in 0..4 {
        let (a, b) = (q[k], q[(k + 1) % 4]);
        let cross = (b - a).x * (p - a).y - (b - a).y * (p - a).x;
        if cross.abs() < 1e-9 {
            continue;
        }
        if sign == 0.0 {
            sign = cross.signum();
        } else if cross.signum() != sign {
            return false;
        }
    }
    true
}

/// The view picked at `p` (half-sides from the cube's centre, y down), if a face is there.
pub fn face_at(faces: &[Face], p: Vec2) -> Option<ViewPreset> {
    faces
        .iter()
        .filter(|f| inside(&f.corners, p))
        .max_by(|a, b| a.facing.total_cmp(&b.facing))
        .map(|f| f.preset)
}

/// Where the cube sits in `room`: its centre and its half-side, points.
pub fn cube_geometry(room: Rect) -> (Pos2, f32) {
    let side = room.width().min(room.height() - BUTTON_H - 6.0).max(8.0);
    // A cube of half-side 1 spans at most √3 from its centre.
    (
        Pos2::new(room.center().x, room.top() + 0.5 * side),
        0.5 * side / 1.8,
    )
}

/// The view cube and its projection button in `room`; returns the rectangle they cover.
pub fn view_cube_ui(ui: &mut Ui, s: &mut ViewerState, room: Rect) -> Rect {
    let (center, half) = cube_geometry(room);
    let cube_rect = Rect::from_center_size(center, Vec2::splat(2.0 * 1.8 * half));
    let response = ui
        .interact(
            cube_rect,
            egui::Id::unique("cdpr_view_cube"),
            Sense::click(),
        )
        .on_hover_text("click a face for that orthographic view");
    response.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Button, true, "view cube"));
    let fs = faces(&s.camera);
    let to_cube = |p: Pos2| (p - center) / half;
    let hovered = response.hover_pos().and_then(|p| face_at(&fs, to_cube(p)));
    let painter = ui.painter_at(room);
    for f in &fs {
        let pts: Vec<Pos2> = f.corners.iter().map(|c| center + *c * half).collect();
        let shade = 0.55 + 0.45 * f.facing;
        let fill = if hovered == Some(f.preset) {
            Color32::from_rgb(255, 220, 60)
        } else {
            Color32::from_rgb(120, 135, 160).gamma_multiply(shade)
        };
        painter.add(egui::Shape::convex_polygon(
            pts,
            fill.gamma_multiply(0.92),
            Stroke::new(1.0, Color32::from_rgb(30, 34, 40)),
        ));
        // The label where it fits inside the face's bounding box (a face seen edge-on has none).
        let ink = Color32::from_rgb(20, 22, 28);
        let galley = painter.layout_no_wrap(f.label.to_owned(), FontId::proportional(11.0), ink);
        let (lo, hi) = f.corners.iter().fold(
            (Vec2::splat(f32::MAX), Vec2::splat(f32::MIN)),
            |(lo, hi), c| (lo.min(*c), hi.max(*c)),
        );
        let span = (hi - lo) * half;
        if galley.size().x <= 0.8 * span.x && galley.size().y <= 0.8 * span.y {
            let at = center + f.center * half - 0.5 * galley.size();
            painter.galley(at, galley, ink);
        }
    }
    if response.clicked() {
        if let Some(preset) = response
            .interact_pointer_pos()
            .and_then(|p| face_at(&fs, to_cube(p)))
        {
            let aspect = super::aspect(s);
            s.set_preset(preset, aspect);
        }
    }
    let button_rect = Rect::from_center_size(
        Pos2::new(room.center().x, room.bottom() - 0.5 * BUTTON_H),
        Vec2::new(room.width(), BUTTON_H),
    );
    let word = match s.camera.projection {
        Projection::Perspective => "perspective",
        Projection::Orthographic => "orthographic",
    };
    let b = ui
        .put(
            button_rect,
            egui::Button::new(egui::RichText::new(word).small()),
        )
        .on_hover_text("switch between perspective and orthographic (5)");
    if b.clicked() {
        s.toggle_projection();
    }
    cube_rect.union(button_rect)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_axis_view_shows_its_own_face_in_the_middle() {
        for (preset, _, _) in FACES {
            let mut cam = Camera::default();
            cam.set_view(preset);
            let fs = faces(&cam);
            assert_eq!(face_at(&fs, Vec2::ZERO), Some(preset), "{preset:?}");
            // Seen square on: one face, filling ±1.
            assert_eq!(fs.len(), 1, "{preset:?}: {fs:?}");
            assert!(face_at(&fs, Vec2::new(0.95, -0.95)).is_some());
            assert!(face_at(&fs, Vec2::new(1.1, 0.0)).is_none());
        }
    }

    #[test]
    fn the_iso_view_shows_front_right_and_top() {
        let mut cam = Camera::default();
        cam.set_view(ViewPreset::Iso);
        let fs = faces(&cam);
        let mut seen: Vec<ViewPreset> = fs.iter().map(|f| f.preset).collect();
        seen.sort_by_key(|p| p.name());
        assert_eq!(seen, [ViewPreset::Front, ViewPreset::Side, ViewPreset::Top]);
        // Each face is picked at its own centre, and the top face is above the others.
        for f in &fs {
            assert_eq!(face_at(&fs, f.center), Some(f.preset));
        }
        let top = fs
            .iter()
            .find(|f| f.preset == ViewPreset::Top)
            .expect("top");
        assert!(fs.iter().all(|f| f.center.y >= top.center.y));
        // Beyond the cube's silhouette: nothing.
        assert_eq!(face_at(&fs, Vec2::new(1.8, 1.8)), None);
    }
}
