//! The pose gizmo and the camera navigation, as pure functions of rays, points and pixels.
//!
//! The gizmo sits at the platform origin: three arrows along the world x, y, z axes (translation
//! along one axis), a disc at the centre and the platform box itself (translation in the plane
//! through the grab point facing the camera), and three rings about the platform's own axes
//! (rotation). Its size is fixed in pixels (times a user setting, [`Gizmo::scaled`]):
//! [`Gizmo::new`] turns pixels into metres at the platform's depth. Picking ([`Gizmo::pick`]) works in screen space: the handle whose projected
//! line or ring passes nearest the cursor, within a tolerance, wins; otherwise a ray–box test on
//! the platform ([`ray_box`]) gives a plane drag.
//!
//! A drag remembers the ray and the pose where it began ([`Drag`]); every frame the new pose is
//! the start pose moved by what the current ray says ([`Drag::pose_for`]): along an axis, the
//! closest point of the axis line to the ray; in a plane, the ray–plane hit; for a ring, the signed
//! angle between the start and current hits on the ring's plane. Computing from the start (not
//! frame by frame) means no drift. Near-degenerate cases (a ray parallel to the plane or the axis)
//! return `None` and the pose stays; moves are clamped to a box around the frame so nothing
//! non-finite or absurd comes out. With Ctrl held, [`Drag::snapped`] rounds the move from the
//! start to a grid: [`SNAP_M`] along each world axis, [`SNAP_DEG`] of turn on a ring.

use glam::{Quat, Vec2, Vec3};

use crate::render::Camera;

/// A ray: origin and unit direction, world frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ray {
    /// Start point, m.
    pub origin: Vec3,
    /// Unit direction.
    pub dir: Vec3,
}

impl Ray {
    /// The ray of `camera` through `pixel` of a viewport of `size`.
    pub fn from_camera(camera: &Camera, pixel: Vec2, size: Vec2) -> Self {
        let (origin, dir) = camera.screen_ray(pixel, size);
        Self { origin, dir }
    }

    /// The point at parameter `t`.
    pub fn at(&self, t: f32) -> Vec3 {
        self.origin + t * self.dir
    }
}

/// A part of the gizmo.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Handle {
    /// Translation along world axis 0, 1 or 2 (x, y, z).
    Axis(usize),
    /// Translation in the plane facing the camera.
    Plane,
    /// Rotation about platform axis 0, 1 or 2 (roll, pitch, yaw axes of the platform).
    Ring(usize),
}

impl Handle {
    /// Words for the status line.
    pub fn describe(self) -> &'static str {
        match self {
            Handle::Axis(0) => "move along x",
            Handle::Axis(1) => "move along y",
            Handle::Axis(_) => "move along z",
            Handle::Plane => "move in the view plane",
            Handle::Ring(0) => "rotate about the platform x axis",
            Handle::Ring(1) => "rotate about the platform y axis",
            Handle::Ring(_) => "rotate about the platform z axis",
        }
    }
}

/// Where the ray comes nearest to the line `p + s·d` (unit `d`): the parameter `s`, or `None` when
/// the ray is (nearly) parallel to the line.
pub fn closest_on_line(ray: &Ray, p: Vec3, d: Vec3) -> Option<f32> {
    // Minimise |p + s d − (o + t r)|² over s, t.
    let w = p - ray.origin;
    let b = d.dot(ray.dir);
    let denom = 1.0 - b * b;
    if denom < 1e-6 {
        return None;
    }
    let s = (b * w.dot(ray.dir) - w.dot(d)) / denom;
    s.is_finite().then_some(s)
}

/// Where the ray meets the plane through `p` with unit normal `n`, in front of the ray's origin;
/// `None` when the ray is (nearly) parallel to the plane or the plane is behind.
pub fn ray_plane(ray: &Ray, p: Vec3, n: Vec3) -> Option<Vec3> {
    let den = ray.dir.dot(n);
    if den.abs() < 1e-4 {
        return None;
    }
    let t = (p - ray.origin).dot(n) / den;
    (t > 0.0 && t.is_finite()).then(|| ray.at(t))
}

/// Distance along the ray to the box at `center` with `world_from_box` `rotation` and half edge
/// lengths `half`, or `None` when the ray misses it.
pub fn ray_box(ray: &Ray, center: Vec3, rotation: Quat, half: Vec3) -> Option<f32> {
    let inv = rotation.inverse();
    let o = inv * (ray.origin - center);
    let d = inv * ray.dir;
    let (mut t0, mut t1) = (f32::NEG_INFINITY, f32::INFINITY);
    for k in 0..3 {
        if d[k].abs() < 1e-9 {
            if o[k].abs() > half[k] {
                return None;
            }
            continue;
        }
        let a = (-half[k] - o[k]) / d[k];
        let b = (half[k] - o[k]) / d[k];
        t0 = t0.max(a.min(b));
        t1 = t1.min(a.max(b));
    }
    (t0 <= t1 && t1 > 0.0).then_some(t0.max(0.0))
}

/// Signed angle (rad) from `a` to `b` about the unit axis `n`, both projected on its plane.
pub fn signed_angle(a: Vec3, b: Vec3, n: Vec3) -> Option<f32> {
    let a = a - n * a.dot(n);
    let b = b - n * b.dot(n);
    if a.length_squared() < 1e-12 || b.length_squared() < 1e-12 {
        return None;
    }
    Some(n.dot(a.cross(b)).atan2(a.dot(b)))
}

/// Distance in pixels from `p` to the segment `a`–`b`.
pub fn distance_to_segment(p: Vec2, a: Vec2, b: Vec2) -> f32 {
    let ab = b - a;
    let t = if ab.length_squared() < 1e-9 {
        0.0
    } else {
        ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0)
    };
    p.distance(a + t * ab)
}

/// Points of a ring of `radius` about `axis` through `center`, world frame.
pub fn ring_points(center: Vec3, axis: Vec3, radius: f32, segments: usize) -> Vec<Vec3> {
    let u = axis.any_orthonormal_vector();
    let v = axis.cross(u);
    (0..=segments)
        .map(|k| {
            let a = k as f32 / segments as f32 * std::f32::consts::TAU;
            center + radius * (a.cos() * u + a.sin() * v)
        })
        .collect()
}

/// The gizmo in the world for one frame: where it is, how big, which way its rings face.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gizmo {
    /// The platform origin, world, m.
    pub center: Vec3,
    /// The platform's axes in the world (the ring axes).
    pub platform_axes: [Vec3; 3],
    /// Arrow length, m.
    pub arrow_length: f32,
    /// Ring radius, m.
    pub ring_radius: f32,
    /// Radius of the centre disc (plane drag), m.
    pub disc_radius: f32,
    /// How many times its default size it is drawn ([`GIZMO_SCALE`]); the pixel sizes below are
    /// for 1.
    pub scale: f32,
}

/// The gizmo sizes the viewer offers, times the default ([`ARROW_PX`], [`RING_PX`], [`DISC_PX`]).
pub const GIZMO_SCALE: std::ops::RangeInclusive<f32> = 0.5..=3.0;
/// One step of the `[` and `]` keys, a factor.
pub const GIZMO_SCALE_STEP: f32 = 1.25;

/// `scale` kept within [`GIZMO_SCALE`] (1 for anything non-finite).
pub fn clamp_gizmo_scale(scale: f32) -> f32 {
    if scale.is_finite() {
        scale.clamp(*GIZMO_SCALE.start(), *GIZMO_SCALE.end())
    } else {
        1.0
    }
}

/// Arrow length on screen, pixels.
pub const ARROW_PX: f32 = 95.0;
/// Ring radius on screen, pixels.
pub const RING_PX: f32 = 70.0;
/// Centre disc radius, pixels.
pub const DISC_PX: f32 = 9.0;
/// How near the cursor must come to a handle, pixels.
pub const PICK_PX: f32 = 8.0;

/// World axes, for the translation arrows.
pub const WORLD_AXES: [Vec3; 3] = [Vec3::X, Vec3::Y, Vec3::Z];

impl Gizmo {
    /// The gizmo at `center` with the platform's `rotation`, sized for `camera` and a viewport of
    /// `size` pixels, at its default size.
    pub fn new(center: Vec3, rotation: Quat, camera: &Camera, size: Vec2) -> Self {
        Self::scaled(center, rotation, camera, size, 1.0)
    }

    /// [`Gizmo::new`] drawn `scale` times as large (kept within [`GIZMO_SCALE`]): arrows, rings
    /// and disc, and so the distances at which they are picked.
    pub fn scaled(center: Vec3, rotation: Quat, camera: &Camera, size: Vec2, scale: f32) -> Self {
        let scale = clamp_gizmo_scale(scale);
        let m_per_px = camera.metres_per_pixel(center, size.y);
        Self {
            center,
            platform_axes: [rotation * Vec3::X, rotation * Vec3::Y, rotation * Vec3::Z],
            arrow_length: scale * ARROW_PX * m_per_px,
            ring_radius: scale * RING_PX * m_per_px,
            disc_radius: scale * DISC_PX * m_per_px,
            scale,
        }
    }

    /// The rings' radius on screen, pixels.
    pub fn ring_px(&self) -> f32 {
        self.scale * RING_PX
    }

    /// The centre disc's radius on screen, pixels.
    pub fn disc_px(&self) -> f32 {
        self.scale * DISC_PX
    }

    /// The handle under `cursor` (pixels in a viewport of `size`), if any: arrows first, then the
    /// centre disc, then rings.
    pub fn pick(&self, camera: &Camera, size: Vec2, cursor: Vec2) -> Option<Handle> {
        let project = |p: Vec3| camera.world_to_screen(p, size).map(|(s, _)| s);
        let c = project(self.center)?;
        if c.distance(cursor) <= self.disc_px() + 2.0 {
            return Some(Handle::Plane);
        }
        fn consider(best: &mut Option<(f32, Handle)>, d: f32, h: Handle) {
            if d <= PICK_PX && best.is_none_or(|(bd, _)| d < bd) {
                *best = Some((d, h));
            }
        }
        let mut best: Option<(f32, Handle)> = None;
        for (k, axis) in WORLD_AXES.iter().enumerate() {
            if let Some(tip) = project(self.center + self.arrow_length * *axis) {
                // Skip arrows seen end-on: they cannot be dragged sensibly.
                if tip.distance(c) > 12.0 {
                    consider(
                        &mut best,
                        distance_to_segment(cursor, c, tip),
                        Handle::Axis(k),
                    );
                }
            }
        }
        if let Some((_, h)) = best {
            return Some(h);
        }
        for (k, axis) in self.platform_axes.iter().enumerate() {
            let pts: Vec<Vec2> = ring_points(self.center, *axis, self.ring_radius, 48)
                .into_iter()
                .filter_map(project)
                .collect();
            for w in pts.windows(2) {
                consider(
                    &mut best,
                    distance_to_segment(cursor, w[0], w[1]),
                    Handle::Ring(k),
                );
            }
        }
        best.map(|(_, h)| h)
    }
}

/// The pose of the platform as the gizmo changes it: position (m) and rotation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GizmoPose {
    /// Position, world, m.
    pub position: Vec3,
    /// `world_from_platform` rotation.
    pub rotation: Quat,
}

/// A drag in progress.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Drag {
    /// What is dragged.
    pub handle: Handle,
    /// The pose when the drag began.
    pub start: GizmoPose,
    /// The ray when the drag began.
    pub start_ray: Ray,
    /// The point the drag holds on to (platform origin, or where the box was hit), world, m.
    pub anchor: Vec3,
    /// The axis (translation or rotation), or the plane normal for [`Handle::Plane`].
    pub axis: Vec3,
    /// Positions are clamped to this box, world, m.
    pub bounds: (Vec3, Vec3),
}

impl Drag {
    /// Starts dragging `handle` of `gizmo` with the ray `ray`; `anchor` is the grab point for a
    /// plane drag (the platform origin otherwise), `view_back` the camera's unit vector towards the
    /// eye.
    pub fn begin(
        handle: Handle,
        gizmo: &Gizmo,
        start: GizmoPose,
        ray: Ray,
        anchor: Vec3,
        view_back: Vec3,
        bounds: (Vec3, Vec3),
    ) -> Self {
        let axis = match handle {
            Handle::Axis(k) => WORLD_AXES[k.min(2)],
            Handle::Ring(k) => gizmo.platform_axes[k.min(2)],
            Handle::Plane => view_back,
        };
        Self {
            handle,
            start,
            start_ray: ray,
            anchor,
            axis,
            bounds,
        }
    }

    /// The pose for the current `ray`, or `None` where the ray says nothing usable (parallel to
    /// the axis or plane): then keep the last pose.
    pub fn pose_for(&self, ray: &Ray) -> Option<GizmoPose> {
        let out = match self.handle {
            Handle::Axis(_) => {
                let s0 = closest_on_line(&self.start_ray, self.anchor, self.axis)?;
                let s1 = closest_on_line(ray, self.anchor, self.axis)?;
                GizmoPose {
                    position: self.clamp(self.start.position + (s1 - s0) * self.axis),
                    rotation: self.start.rotation,
                }
            }
            Handle::Plane => {
                let p0 = ray_plane(&self.start_ray, self.anchor, self.axis)?;
                let p1 = ray_plane(ray, self.anchor, self.axis)?;
                GizmoPose {
                    position: self.clamp(self.start.position + (p1 - p0)),
                    rotation: self.start.rotation,
                }
            }
            Handle::Ring(_) => {
                let c = self.start.position;
                let a = ray_plane(&self.start_ray, c, self.axis)? - c;
                let b = ray_plane(ray, c, self.axis)? - c;
                let angle = signed_angle(a, b, self.axis)?;
                GizmoPose {
                    position: c,
                    rotation: (Quat::from_axis_angle(self.axis, angle) * self.start.rotation)
                        .normalize(),
                }
            }
        };
        (out.position.is_finite() && out.rotation.is_finite()).then_some(out)
    }

    fn clamp(&self, p: Vec3) -> Vec3 {
        p.clamp(self.bounds.0, self.bounds.1)
    }

    /// `pose` (from [`Self::pose_for`]) with its move from the start rounded to the grid: the
    /// translation to whole steps of `step_m` along each world axis, a ring's turn to whole steps
    /// of `step_deg` (the position kept within the bounds).
    pub fn snapped(&self, pose: GizmoPose, step_m: f32, step_deg: f32) -> GizmoPose {
        let round = |v: f32, step: f32| (v / step).round() * step;
        match self.handle {
            Handle::Axis(_) | Handle::Plane => {
                let d = pose.position - self.start.position;
                let d = Vec3::new(round(d.x, step_m), round(d.y, step_m), round(d.z, step_m));
                GizmoPose {
                    position: self.clamp(self.start.position + d),
                    rotation: pose.rotation,
                }
            }
            Handle::Ring(_) => {
                let turn = pose.rotation * self.start.rotation.inverse();
                let (axis, angle) = turn.to_axis_angle();
                // The turn is about ±`self.axis`: measure it about `self.axis` itself.
                let angle = if axis.dot(self.axis) < 0.0 {
                    -angle
                } else {
                    angle
                };
                let angle = round(angle.to_degrees(), step_deg).to_radians();
                GizmoPose {
                    position: pose.position,
                    rotation: (Quat::from_axis_angle(self.axis, angle) * self.start.rotation)
                        .normalize(),
                }
            }
        }
    }
}

/// Grid step of a Ctrl-drag along an axis or in the view plane, m.
pub const SNAP_M: f32 = 0.05;
/// Grid step of a Ctrl-drag on a ring, degrees.
pub const SNAP_DEG: f32 = 5.0;

/// Camera navigation: orbit by a pointer move of `delta` pixels.
pub fn orbit(camera: &mut Camera, delta: Vec2) {
    if !delta.is_finite() {
        return;
    }
    camera.azimuth_deg = (camera.azimuth_deg - 0.35 * delta.x).rem_euclid(360.0);
    if camera.azimuth_deg > 180.0 {
        camera.azimuth_deg -= 360.0;
    }
    camera.elevation_deg = (camera.elevation_deg + 0.35 * delta.y)
        .clamp(-Camera::MAX_ELEVATION_DEG, Camera::MAX_ELEVATION_DEG);
}

/// Metres per pixel at the camera's target depth in a viewport `height` pixels tall.
fn metres_per_pixel(camera: &Camera, height: f32) -> f32 {
    camera.metres_per_pixel(camera.target, height)
}

/// Camera navigation: pan so the point under the cursor follows a move of `delta` pixels.
pub fn pan(camera: &mut Camera, delta: Vec2, size: Vec2) {
    if !delta.is_finite() {
        return;
    }
    let back = camera.back();
    let right = Vec3::Z.cross(back).normalize_or(Vec3::X);
    let up = back.cross(right);
    let k = metres_per_pixel(camera, size.y);
    let t = camera.target - k * delta.x * right + k * delta.y * up;
    if t.is_finite() {
        camera.target = t;
    }
}

/// Camera navigation: zoom by `steps` wheel notches (positive: closer) towards the point under
/// `cursor` (pixels); the distance stays within `[min_distance, max_distance]`.
pub fn zoom(
    camera: &mut Camera,
    steps: f32,
    cursor: Vec2,
    size: Vec2,
    min_distance: f32,
    max_distance: f32,
) {
    if !steps.is_finite() || steps == 0.0 {
        return;
    }
    let factor = 0.88f32.powf(steps.clamp(-20.0, 20.0));
    let new_distance = (camera.distance * factor).clamp(min_distance, max_distance);
    let factor = new_distance / camera.distance.max(1e-6);
    let ray = Ray::from_camera(camera, cursor, size);
    // The point under the cursor in the plane through the target facing the camera stays put.
    if let Some(p) = ray_plane(&ray, camera.target, camera.back()) {
        let t = p + (camera.target - p) * factor;
        if t.is_finite() {
            camera.target = t;
        }
    }
    camera.distance = new_distance;
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::ViewPreset;

    const SIZE: Vec2 = Vec2::new(1000.0, 700.0);

    fn camera() -> Camera {
        Camera::framing(
            ViewPreset::Iso,
            Vec3::new(-2.0, -2.0, 0.0),
            Vec3::new(2.0, 2.0, 3.0),
            SIZE.x / SIZE.y,
        )
    }

    fn start() -> GizmoPose {
        GizmoPose {
            position: Vec3::new(0.2, -0.1, 1.0),
            rotation: Quat::IDENTITY,
        }
    }

    fn bounds() -> (Vec3, Vec3) {
        (Vec3::splat(-10.0), Vec3::splat(10.0))
    }

    #[test]
    fn a_ctrl_drag_moves_and_turns_in_whole_grid_steps() {
        let drag = |handle, axis| Drag {
            handle,
            start: start(),
            start_ray: Ray {
                origin: Vec3::ZERO,
                dir: Vec3::X,
            },
            anchor: start().position,
            axis,
            bounds: (Vec3::splat(-1.0), Vec3::splat(1.12)),
        };
        // A plane move of (0.237, 0.04, -0.126) m: (0.25, 0.05, -0.15) in 5 cm steps.
        let d = drag(Handle::Plane, Vec3::Y);
        let moved = GizmoPose {
            position: start().position + Vec3::new(0.237, 0.04, -0.126),
            rotation: Quat::IDENTITY,
        };
        let p = d.snapped(moved, 0.05, 5.0).position - start().position;
        assert!((p - Vec3::new(0.25, 0.05, -0.15)).length() < 1e-5, "{p}");
        // A snap past the bounds is clamped (z 1.0 + 0.15 > 1.12).
        let up = GizmoPose {
            position: start().position + Vec3::new(0.0, 0.0, 0.13),
            rotation: Quat::IDENTITY,
        };
        assert!((d.snapped(up, 0.05, 5.0).position.z - 1.12).abs() < 1e-6);
        // A ring turn of 23° about z: 25°; of −2.4°: none; and −12.6°: −15°.
        let r = drag(Handle::Ring(2), Vec3::Z);
        for (deg, want) in [(23.0f32, 25.0f32), (-2.4, 0.0), (-12.6, -15.0)] {
            let turned = GizmoPose {
                position: start().position,
                rotation: Quat::from_rotation_z(deg.to_radians()),
            };
            let got = r.snapped(turned, 0.05, 5.0).rotation;
            let expect = Quat::from_rotation_z(want.to_radians());
            assert!(got.angle_between(expect) < 1e-4, "{deg}° -> {got:?}");
        }
    }

    fn drag(handle: Handle, from: Vec2, to: Vec2) -> Option<GizmoPose> {
        let cam = camera();
        let g = Gizmo::new(start().position, start().rotation, &cam, SIZE);
        let r0 = Ray::from_camera(&cam, from, SIZE);
        let d = Drag::begin(
            handle,
            &g,
            start(),
            r0,
            start().position,
            cam.back(),
            bounds(),
        );
        d.pose_for(&Ray::from_camera(&cam, to, SIZE))
    }

    fn screen(p: Vec3) -> Vec2 {
        camera().world_to_screen(p, SIZE).expect("visible").0
    }

    #[test]
    fn line_and_plane_intersections() {
        let ray = Ray {
            origin: Vec3::new(0.0, -5.0, 1.0),
            dir: Vec3::Y,
        };
        // The x axis through (0, 0, 0): nearest at s = 0.
        assert!(closest_on_line(&ray, Vec3::new(-3.0, 0.0, 0.0), Vec3::X)
            .is_some_and(|s| (s - 3.0).abs() < 1e-5));
        assert_eq!(closest_on_line(&ray, Vec3::ZERO, Vec3::Y), None);
        let hit = ray_plane(&ray, Vec3::new(0.0, 2.0, 0.0), Vec3::Y).expect("hit");
        assert!((hit - Vec3::new(0.0, 2.0, 1.0)).length() < 1e-5);
        assert_eq!(ray_plane(&ray, Vec3::ZERO, Vec3::Z), None, "parallel");
        assert_eq!(
            ray_plane(&ray, Vec3::new(0.0, -9.0, 0.0), Vec3::Y),
            None,
            "behind"
        );
    }

    #[test]
    fn ray_box_hits_and_misses() {
        let ray = Ray {
            origin: Vec3::new(0.0, 0.0, 5.0),
            dir: -Vec3::Z,
        };
        let t = ray_box(&ray, Vec3::ZERO, Quat::IDENTITY, Vec3::splat(0.5)).expect("hit");
        assert!((t - 4.5).abs() < 1e-5);
        let rot = Quat::from_rotation_z(0.7);
        assert!(ray_box(&ray, Vec3::new(0.6, 0.0, 0.0), rot, Vec3::splat(0.5)).is_some());
        assert!(ray_box(&ray, Vec3::new(2.0, 0.0, 0.0), rot, Vec3::splat(0.5)).is_none());
    }

    #[test]
    fn axis_drag_moves_along_that_axis_only_and_follows_the_cursor() {
        let p = start().position;
        let from = screen(p);
        let to = screen(p + Vec3::new(0.5, 0.0, 0.0)) + Vec2::new(0.0, 30.0);
        let out = drag(Handle::Axis(0), from, to).expect("pose");
        let d = out.position - p;
        assert!(d.y.abs() < 1e-5 && d.z.abs() < 1e-5, "{d}");
        // The cursor moved off the axis by 30 px: the closest point is still near +0.5 m.
        assert!((d.x - 0.5).abs() < 0.1, "{d}");
        assert_eq!(out.rotation, Quat::IDENTITY);
    }

    #[test]
    fn plane_drag_puts_the_grab_point_under_the_cursor() {
        let p = start().position;
        let target = p + 0.3 * Vec3::Z;
        let out = drag(Handle::Plane, screen(p), screen(target)).expect("pose");
        let back = screen(out.position);
        assert!(back.distance(screen(target)) < 0.5, "{back}");
    }

    #[test]
    fn ring_drag_rotates_about_the_platform_axis_by_the_swept_angle() {
        let cam = camera();
        let p = start().position;
        let g = Gizmo::new(p, Quat::IDENTITY, &cam, SIZE);
        let r = g.ring_radius;
        // A quarter turn about z: from the +x point of the ring to its +y point.
        let out = drag(
            Handle::Ring(2),
            screen(p + r * Vec3::X),
            screen(p + r * Vec3::Y),
        )
        .expect("pose");
        let (axis, angle) = out.rotation.to_axis_angle();
        assert!(
            (angle - std::f32::consts::FRAC_PI_2).abs() < 1e-3,
            "{angle}"
        );
        assert!(axis.dot(Vec3::Z) > 0.999);
        assert_eq!(out.position, p);
    }

    #[test]
    fn picking_finds_each_handle_and_nothing_elsewhere() {
        let cam = camera();
        let p = start().position;
        let g = Gizmo::new(p, Quat::IDENTITY, &cam, SIZE);
        assert_eq!(g.pick(&cam, SIZE, screen(p)), Some(Handle::Plane));
        for (k, axis) in WORLD_AXES.iter().enumerate() {
            let tip = screen(p + 0.9 * g.arrow_length * *axis);
            assert_eq!(g.pick(&cam, SIZE, tip), Some(Handle::Axis(k)), "axis {k}");
        }
        // A point of the z ring away from the arrows.
        let ring = p + g.ring_radius * (Vec3::X - Vec3::Y).normalize();
        assert_eq!(g.pick(&cam, SIZE, screen(ring)), Some(Handle::Ring(2)));
        assert_eq!(
            g.pick(&cam, SIZE, screen(p) + Vec2::new(300.0, 200.0)),
            None
        );
    }

    #[test]
    fn degenerate_rays_keep_the_pose_and_moves_are_clamped() {
        let cam = camera();
        let g = Gizmo::new(start().position, Quat::IDENTITY, &cam, SIZE);
        let r0 = Ray::from_camera(&cam, screen(start().position), SIZE);
        let d = Drag::begin(
            Handle::Axis(0),
            &g,
            start(),
            r0,
            start().position,
            cam.back(),
            (Vec3::splat(-1.0), Vec3::splat(1.0)),
        );
        let parallel = Ray {
            origin: Vec3::ZERO,
            dir: Vec3::X,
        };
        assert_eq!(d.pose_for(&parallel), None);
        // Far along the axis: clamped to the box.
        let far = Ray::from_camera(&cam, screen(start().position + 3.0 * Vec3::X), SIZE);
        if let Some(out) = d.pose_for(&far) {
            assert!(out.position.x <= 1.0 && out.position.is_finite());
        }
    }

    #[test]
    fn navigation_orbits_pans_and_zooms_towards_the_cursor() {
        let mut cam = camera();
        let e0 = cam.elevation_deg;
        orbit(&mut cam, Vec2::new(0.0, 1000.0));
        assert!(cam.elevation_deg <= Camera::MAX_ELEVATION_DEG && cam.elevation_deg > e0);
        let mut cam = camera();
        let t0 = cam.target;
        pan(&mut cam, Vec2::new(100.0, 0.0), SIZE);
        assert!((cam.target - t0).length() > 0.0);
        // Zooming keeps the world point under the cursor under it.
        let mut cam = camera();
        let cursor = Vec2::new(700.0, 200.0);
        let p = ray_plane(
            &Ray::from_camera(&cam, cursor, SIZE),
            cam.target,
            cam.back(),
        )
        .expect("hit");
        zoom(&mut cam, 3.0, cursor, SIZE, 0.1, 100.0);
        let s = cam.world_to_screen(p, SIZE).expect("visible").0;
        assert!(s.distance(cursor) < 0.5, "{s}");
        zoom(&mut cam, f32::NAN, cursor, SIZE, 0.1, 100.0);
        assert!(cam.distance.is_finite() && cam.target.is_finite());
        zoom(&mut cam, -1000.0, cursor, SIZE, 0.1, 100.0);
        assert!(cam.distance <= 100.0);
    }
}
