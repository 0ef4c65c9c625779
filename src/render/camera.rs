//! The orbit camera: a target point, two angles, a distance, a vertical field of view and a
//! projection.
//!
//! The world is z-up. The eye sits at `target + distance · (cos e cos a, cos e sin a, sin e)` for
//! azimuth `a` and elevation `e` (degrees at the interface) and looks at the target. The projection
//! is right-handed with wgpu's `[0, 1]` depth: [`Projection::Perspective`], or
//! [`Projection::Orthographic`] (the CAD front / top / side views), whose view is as tall as the
//! perspective one at the target's depth (`2 · distance · tan(fov / 2)`), so switching between them
//! keeps what is at the target the same size and zooming (the distance) works the same in both.
//! An orthographic camera sees what lies behind its eye too (the near plane is behind it), and maps
//! every point on a line along the view direction to the same pixel. [`Camera::fit`] sets the
//! distance until every corner of a box lies inside the view (with a margin), which is how the
//! default view frames the robot. [`Camera::world_to_screen`], [`Camera::screen_ray`] and
//! [`Camera::metres_per_pixel`] map between world points and pixels of a viewport (origin top-left,
//! y down) for both projections: the renderer, the labels, the gizmo and picking all go through
//! them.

use glam::{Mat4, Vec2, Vec3, Vec4Swizzles};

/// How the camera projects the world onto the screen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Projection {
    /// Things further away look smaller (the default).
    #[default]
    Perspective,
    /// Parallel projection: sizes do not change with depth (CAD front / top / side views).
    Orthographic,
}

impl Projection {
    /// The other one.
    pub fn toggled(self) -> Self {
        match self {
            Self::Perspective => Self::Orthographic,
            Self::Orthographic => Self::Perspective,
        }
    }

    /// A short name for the UI.
    pub fn name(self) -> &'static str {
        match self {
            Self::Perspective => "perspective",
            Self::Orthographic => "orthographic",
        }
    }
}

/// Named viewing directions.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ViewPreset {
    /// From the front-right and above (the default).
    Iso,
    /// From −y, looking along +y.
    Front,
    /// From above, looking down −z.
    Top,
    /// From +x, looking along −x (the right side).
    Side,
    /// From +y, looking along −y.
    Back,
    /// From −x, looking along +x.
    Left,
    /// From below, looking up +z.
    Bottom,
}

impl ViewPreset {
    /// All presets, in the order the UI lists them.
    pub const ALL: [ViewPreset; 7] = [
        Self::Iso,
        Self::Front,
        Self::Top,
        Self::Side,
        Self::Back,
        Self::Left,
        Self::Bottom,
    ];

    /// The name used on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Self::Iso => "iso",
            Self::Front => "front",
            Self::Top => "top",
            Self::Side => "side",
            Self::Back => "back",
            Self::Left => "left",
            Self::Bottom => "bottom",
        }
    }

    /// Azimuth and elevation, degrees.
    pub fn angles_deg(self) -> (f32, f32) {
        match self {
            Self::Iso => (-62.0, 22.0),
            Self::Front => (-90.0, 0.0),
            // Not exactly ±90°: the up vector (world z) must not be parallel to the view direction.
            Self::Top => (-90.0, Camera::MAX_ELEVATION_DEG),
            Self::Side => (0.0, 0.0),
            Self::Back => (90.0, 0.0),
            Self::Left => (180.0, 0.0),
            Self::Bottom => (-90.0, -Camera::MAX_ELEVATION_DEG),
        }
    }

    /// The projection of the view: perspective for iso, orthographic for the six axis views.
    pub fn projection(self) -> Projection {
        match self {
            Self::Iso => Projection::Perspective,
            _ => Projection::Orthographic,
        }
    }
}

/// A view name that is none of [`ViewPreset::ALL`]'s.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown view '{0}'; choose one of iso, front, top, side (or right), back, left, bottom")]
pub struct UnknownView(pub String);

impl From<UnknownView> for String {
    fn from(e: UnknownView) -> String {
        e.to_string()
    }
}

impl std::str::FromStr for ViewPreset {
    type Err = UnknownView;
    fn from_str(s: &str) -> Result<Self, UnknownView> {
        if s == "right" {
            return Ok(Self::Side);
        }
        Self::ALL
            .iter()
            .copied()
            .find(|p| p.name() == s)
            .ok_or_else(|| UnknownView(s.to_string()))
    }
}

/// An orbit camera around a target point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// The point looked at, world frame, m.
    pub target: Vec3,
    /// Angle of the eye about the z axis, from +x towards +y, degrees.
    pub azimuth_deg: f32,
    /// Angle of the eye above the xy plane, degrees, within (−90, 90).
    pub elevation_deg: f32,
    /// Distance from the target to the eye, m (> 0).
    pub distance: f32,
    /// Vertical field of view, degrees (in orthographic views: the view is as tall as a
    /// perspective one at the target).
    pub fov_y_deg: f32,
    /// Perspective or orthographic.
    pub projection: Projection,
}

impl Default for Camera {
    fn default() -> Self {
        let (azimuth_deg, elevation_deg) = ViewPreset::Iso.angles_deg();
        Self {
            target: Vec3::ZERO,
            azimuth_deg,
            elevation_deg,
            distance: 10.0,
            fov_y_deg: 35.0,
            projection: Projection::Perspective,
        }
    }
}

impl Camera {
    /// Largest |elevation| the camera accepts, degrees.
    pub const MAX_ELEVATION_DEG: f32 = 89.9;

    /// A camera looking from `preset`, with its projection, that frames the box `[lo, hi]` in a
    /// viewport of `aspect` (width / height).
    pub fn framing(preset: ViewPreset, lo: Vec3, hi: Vec3, aspect: f32) -> Self {
        let mut c = Self::default();
        c.set_view(preset);
        c.fit(lo, hi, aspect);
        c
    }

    /// Turns the camera to a preset direction (keeps target, distance and projection).
    pub fn set_preset(&mut self, preset: ViewPreset) {
        let (a, e) = preset.angles_deg();
        self.azimuth_deg = a;
        self.elevation_deg = e;
    }

    /// Turns the camera to a preset direction and takes its projection (orthographic for the axis
    /// views, perspective for iso); keeps target and distance.
    pub fn set_view(&mut self, preset: ViewPreset) {
        self.set_preset(preset);
        self.projection = preset.projection();
    }

    /// `tan(fov_y / 2)`.
    fn tan_half_fov(&self) -> f32 {
        (0.5 * self.fov_y_deg.clamp(1.0, 170.0).to_radians()).tan()
    }

    /// Half the height of an orthographic view, m.
    fn half_height(&self) -> f32 {
        self.distance.max(1e-6) * self.tan_half_fov()
    }

    /// Metres per pixel at world point `p` in a viewport `height` pixels tall: at `p`'s depth for
    /// a perspective camera, everywhere the same for an orthographic one.
    pub fn metres_per_pixel(&self, p: Vec3, height: f32) -> f32 {
        let depth = match self.projection {
            Projection::Perspective => (p - self.eye()).dot(-self.back()).max(1e-3),
            Projection::Orthographic => self.distance.max(1e-6),
        };
        2.0 * depth * self.tan_half_fov() / height.max(1.0)
    }

    /// Unit vector from the target to the eye.
    pub fn back(&self) -> Vec3 {
        let a = self.azimuth_deg.to_radians();
        let e = self
            .elevation_deg
            .clamp(-Self::MAX_ELEVATION_DEG, Self::MAX_ELEVATION_DEG)
            .to_radians();
        Vec3::new(e.cos() * a.cos(), e.cos() * a.sin(), e.sin())
    }

    /// The eye position, world frame, m.
    pub fn eye(&self) -> Vec3 {
        self.target + self.distance.max(1e-6) * self.back()
    }

    /// `view_from_world`.
    pub fn view(&self) -> Mat4 {
        Mat4::look_at_rh(self.eye(), self.target, Vec3::Z)
    }

    /// Near and far clip distances, m, chosen around the target so the whole scene fits (for an
    /// orthographic camera the near plane is as far behind the eye as the far one is ahead).
    pub fn clip_planes(&self) -> (f32, f32) {
        let d = self.distance.max(1e-6);
        let far = d * 4.0 + 10.0;
        match self.projection {
            Projection::Perspective => ((d * 0.02).max(1e-3), far),
            Projection::Orthographic => (-far, far),
        }
    }

    /// `clip_from_view` for a viewport of `aspect` (width / height).
    pub fn projection_matrix(&self, aspect: f32) -> Mat4 {
        let (near, far) = self.clip_planes();
        let aspect = aspect.max(1e-6);
        match self.projection {
            Projection::Perspective => Mat4::perspective_rh(
                self.fov_y_deg.clamp(1.0, 170.0).to_radians(),
                aspect,
                near,
                far,
            ),
            Projection::Orthographic => {
                let h = self.half_height();
                Mat4::orthographic_rh(-h * aspect, h * aspect, -h, h, near, far)
            }
        }
    }

    /// `clip_from_world`.
    pub fn view_projection(&self, aspect: f32) -> Mat4 {
        self.projection_matrix(aspect) * self.view()
    }

    /// Centres the camera on the box `[lo, hi]` and sets the distance so that all eight corners are
    /// inside the view of a viewport of `aspect`, with about 14 % margin on the tighter side.
    pub fn fit(&mut self, lo: Vec3, hi: Vec3, aspect: f32) {
        let center = 0.5 * (lo + hi);
        self.target = center;
        // A margin round the box: the orthographic views (front, top, side) fill the view edge
        // to edge, so their corners would sit under the colour bar (top right) and the status
        // box (bottom left); they keep 68 % of the half-extent, the perspective 86 %.
        let share = match self.projection {
            Projection::Perspective => 0.86,
            Projection::Orthographic => 0.68,
        };
        let tan_y = self.tan_half_fov() * share;
        let tan_x = tan_y * aspect.max(1e-6);
        // Camera axes for the current direction.
        let back = self.back();
        let right = Vec3::Z.cross(back).normalize_or(Vec3::X);
        let up = back.cross(right);
        let mut distance: f32 = 1e-3;
        for i in 0..8 {
            let corner = Vec3::new(
                if i & 1 == 0 { lo.x } else { hi.x },
                if i & 2 == 0 { lo.y } else { hi.y },
                if i & 4 == 0 { lo.z } else { hi.z },
            ) - center;
            let (x, y, z) = (corner.dot(right), corner.dot(up), corner.dot(back));
            distance = match self.projection {
                // The corner at depth (distance − z) must satisfy |x| ≤ tan_x · depth,
                // |y| ≤ tan_y · depth.
                Projection::Perspective => {
                    distance.max(z + x.abs() / tan_x).max(z + y.abs() / tan_y)
                }
                // The view is 2 · distance · tan_y tall at every depth; the eye stays outside the
                // box (the shading looks from there).
                Projection::Orthographic => distance
                    .max(x.abs() / tan_x)
                    .max(y.abs() / tan_y)
                    .max(1.05 * z),
            };
        }
        self.distance = distance;
    }

    /// Pixel position (origin top-left, y down) of a world point in a viewport of `size` pixels
    /// (or points), with its depth in `[0, 1]`; `None` behind the eye or outside the clip depth.
    pub fn world_to_screen(&self, p: Vec3, size: Vec2) -> Option<(Vec2, f32)> {
        let clip = self.view_projection(size.x / size.y.max(1e-6)) * p.extend(1.0);
        if clip.w <= 1e-6 {
            return None;
        }
        let ndc = clip.xyz() / clip.w;
        if !(0.0..=1.0).contains(&ndc.z) {
            return None;
        }
        Some((
            Vec2::new((ndc.x + 1.0) * 0.5 * size.x, (1.0 - ndc.y) * 0.5 * size.y),
            ndc.z,
        ))
    }

    /// The ray through a pixel of a viewport of `size`: `(origin, unit direction)`, world frame.
    pub fn screen_ray(&self, pixel: Vec2, size: Vec2) -> (Vec3, Vec3) {
        let inv = self.view_projection(size.x / size.y.max(1e-6)).inverse();
        let ndc = Vec2::new(2.0 * pixel.x / size.x - 1.0, 1.0 - 2.0 * pixel.y / size.y);
        let near = inv.project_point3(ndc.extend(0.0));
        let far = inv.project_point3(ndc.extend(1.0));
        (near, (far - near).normalize_or(-self.back()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fit_contains_every_corner_and_rays_round_trip() {
        let (lo, hi) = (Vec3::new(-3.5, -3.5, 0.0), Vec3::new(3.5, 3.5, 3.5));
        let size = Vec2::new(1280.0, 720.0);
        for preset in ViewPreset::ALL {
            let cam = Camera::framing(preset, lo, hi, size.x / size.y);
            for i in 0..8 {
                let p = Vec3::new(
                    if i & 1 == 0 { lo.x } else { hi.x },
                    if i & 2 == 0 { lo.y } else { hi.y },
                    if i & 4 == 0 { lo.z } else { hi.z },
                );
                let (s, _) = cam.world_to_screen(p, size).expect("in front");
                assert!(
                    s.x >= 0.0 && s.x <= size.x && s.y >= 0.0 && s.y <= size.y,
                    "{preset:?} {p} -> {s}"
                );
                let (o, d) = cam.screen_ray(s, size);
                let dist = (p - o).cross(d).length();
                assert!(dist < 1e-3 * cam.distance, "ray misses {p} by {dist}");
            }
        }
    }

    /// Issue #25 item 8: in the orthographic views every corner of the frame's box keeps clear
    /// of the view's edges, where the colour bar (top right) and the status box (bottom left)
    /// sit: within the middle 70 % both ways, at the snapshot's and the window's aspects.
    #[test]
    fn orthographic_views_keep_the_corners_off_the_overlays() {
        let (lo, hi) = (Vec3::new(-3.5, -3.5, 0.0), Vec3::new(3.5, 3.5, 3.5));
        for size in [Vec2::new(640.0, 400.0), Vec2::new(1280.0, 720.0)] {
            for preset in [ViewPreset::Front, ViewPreset::Top, ViewPreset::Side] {
                let cam = Camera::framing(preset, lo, hi, size.x / size.y);
                for i in 0..8 {
                    let p = Vec3::new(
                        if i & 1 == 0 { lo.x } else { hi.x },
                        if i & 2 == 0 { lo.y } else { hi.y },
                        if i & 4 == 0 { lo.z } else { hi.z },
                    );
                    let (s, _) = cam.world_to_screen(p, size).expect("in front");
                    let (u, v) = (s.x / size.x, s.y / size.y);
                    assert!(
                        (0.15..=0.85).contains(&u) && (0.15..=0.85).contains(&v),
                        "{preset:?} at {size}: corner {p} at ({u:.3}, {v:.3}) of the view"
                    );
                }
            }
        }
    }

    fn ortho_front() -> Camera {
        let (lo, hi) = (Vec3::new(-3.5, -3.5, 0.0), Vec3::new(3.5, 3.5, 3.5));
        Camera::framing(ViewPreset::Front, lo, hi, 16.0 / 9.0)
    }

    #[test]
    fn an_orthographic_camera_maps_a_line_along_the_view_axis_to_one_pixel() {
        let size = Vec2::new(1280.0, 720.0);
        for preset in ViewPreset::ALL {
            let mut cam = ortho_front();
            cam.set_view(preset);
            let p = Vec3::new(0.7, -1.2, 1.9);
            if preset == ViewPreset::Iso {
                // Perspective: nearer is further from the centre.
                let (a, _) = cam.world_to_screen(p, size).expect("in view");
                let (b, _) = cam
                    .world_to_screen(p + 2.0 * cam.back(), size)
                    .expect("in view");
                assert!(a.distance(b) > 1.0, "{a} {b}");
                continue;
            }
            assert_eq!(cam.projection, Projection::Orthographic);
            let (s0, d0) = cam.world_to_screen(p, size).expect("in view");
            // In front of the eye, at the target, behind the target and behind the eye.
            for t in [-20.0, -3.0, 0.0, 4.0, 1.5 * cam.distance] {
                let (s, d) = cam
                    .world_to_screen(p + t * cam.back(), size)
                    .expect("an orthographic camera sees every depth in its clip range");
                assert!(s.distance(s0) < 1e-3, "{preset:?} t = {t}: {s} vs {s0}");
                assert!(
                    (t > 0.0) == (d < d0) || t == 0.0,
                    "depth orders along the axis"
                );
            }
            // Every ray is parallel to the view direction, through its pixel.
            for px in [Vec2::new(10.0, 700.0), Vec2::new(640.0, 360.0), s0] {
                let (o, dir) = cam.screen_ray(px, size);
                assert!(dir.dot(-cam.back()) > 0.999_999, "{preset:?} {dir}");
                let (back, _) = cam.world_to_screen(o + 5.0 * dir, size).expect("in view");
                assert!(back.distance(px) < 1e-2, "{px} -> {back}");
            }
        }
    }

    #[test]
    fn orthographic_and_perspective_agree_at_the_target() {
        let size = Vec2::new(1000.0, 700.0);
        let ortho = ortho_front();
        let persp = Camera {
            projection: Projection::Perspective,
            ..ortho
        };
        let right = Vec3::Z.cross(ortho.back()).normalize();
        let step = 0.5;
        for cam in [ortho, persp] {
            let (a, _) = cam.world_to_screen(cam.target, size).expect("in view");
            let (b, _) = cam
                .world_to_screen(cam.target + step * right, size)
                .expect("in view");
            assert!((a - Vec2::new(500.0, 350.0)).length() < 1e-3);
            let px = b.x - a.x;
            let expected = step / cam.metres_per_pixel(cam.target, size.y);
            assert!(
                (px - expected).abs() < 1e-2,
                "{:?}: {px} vs {expected}",
                cam.projection
            );
        }
        // Away from the target only perspective changes scale.
        let near = ortho.target + 2.0 * ortho.back();
        assert_eq!(
            ortho.metres_per_pixel(near, size.y),
            ortho.metres_per_pixel(ortho.target, size.y)
        );
        assert!(
            persp.metres_per_pixel(near, size.y) < persp.metres_per_pixel(persp.target, size.y)
        );
        assert_eq!(Projection::Orthographic.toggled(), Projection::Perspective);
        assert_eq!("right".parse::<ViewPreset>(), Ok(ViewPreset::Side));
        assert!("up".parse::<ViewPreset>().is_err());
    }
}
