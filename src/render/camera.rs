//! The orbit camera: a target point, two angles, a distance and a vertical field of view.
//!
//! The world is z-up. The eye sits at `target + distance · (cos e cos a, cos e sin a, sin e)` for
//! azimuth `a` and elevation `e` (degrees at the interface) and looks at the target. Projection is
//! right-handed perspective with wgpu's `[0, 1]` depth. [`Camera::fit`] moves the eye back along the
//! current view direction until every corner of a box lies inside the view (with a margin), which is
//! how the default view frames the robot. [`Camera::world_to_screen`] and [`Camera::screen_ray`] map
//! between world points and pixels of a viewport (origin top-left, y down), for labels and picking.

use glam::{Mat4, Vec2, Vec3, Vec4Swizzles};

/// Named viewing directions.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ViewPreset {
    /// From the front-right and above (the default).
    Iso,
    /// From −y, looking along +y.
    Front,
    /// From above, looking down −z.
    Top,
    /// From +x, looking along −x.
    Side,
}

impl ViewPreset {
    /// All presets, in the order the UI lists them.
    pub const ALL: [ViewPreset; 4] = [Self::Iso, Self::Front, Self::Top, Self::Side];

    /// The name used on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Self::Iso => "iso",
            Self::Front => "front",
            Self::Top => "top",
            Self::Side => "side",
        }
    }

    /// Azimuth and elevation, degrees.
    pub fn angles_deg(self) -> (f32, f32) {
        match self {
            Self::Iso => (-62.0, 22.0),
            Self::Front => (-90.0, 0.0),
            // Not exactly 90°: the up vector (world z) must not be parallel to the view direction.
            Self::Top => (-90.0, 89.9),
            Self::Side => (0.0, 0.0),
        }
    }
}

impl std::str::FromStr for ViewPreset {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Self::ALL
            .iter()
            .copied()
            .find(|p| p.name() == s)
            .ok_or_else(|| format!("unknown view '{s}'; choose one of iso, front, top, side"))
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
    /// Vertical field of view, degrees.
    pub fov_y_deg: f32,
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
        }
    }
}

impl Camera {
    /// Largest |elevation| the camera accepts, degrees.
    pub const MAX_ELEVATION_DEG: f32 = 89.9;

    /// A camera looking from `preset` that frames the box `[lo, hi]` in a viewport of `aspect`
    /// (width / height).
    pub fn framing(preset: ViewPreset, lo: Vec3, hi: Vec3, aspect: f32) -> Self {
        let mut c = Self::default();
        c.set_preset(preset);
        c.fit(lo, hi, aspect);
        c
    }

    /// Turns the camera to a preset direction (keeps target and distance).
    pub fn set_preset(&mut self, preset: ViewPreset) {
        let (a, e) = preset.angles_deg();
        self.azimuth_deg = a;
        self.elevation_deg = e;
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

    /// Near and far clip distances, m, chosen around the target so the whole scene fits.
    pub fn clip_planes(&self) -> (f32, f32) {
        let d = self.distance.max(1e-6);
        ((d * 0.02).max(1e-3), d * 4.0 + 10.0)
    }

    /// `clip_from_view` for a viewport of `aspect` (width / height).
    pub fn projection(&self, aspect: f32) -> Mat4 {
        let (near, far) = self.clip_planes();
        Mat4::perspective_rh(
            self.fov_y_deg.clamp(1.0, 170.0).to_radians(),
            aspect.max(1e-6),
            near,
            far,
        )
    }

    /// `clip_from_world`.
    pub fn view_projection(&self, aspect: f32) -> Mat4 {
        self.projection(aspect) * self.view()
    }

    /// Centres the camera on the box `[lo, hi]` and sets the distance so that all eight corners are
    /// inside the view of a viewport of `aspect`, with about 14 % margin on the tighter side.
    pub fn fit(&mut self, lo: Vec3, hi: Vec3, aspect: f32) {
        let center = 0.5 * (lo + hi);
        self.target = center;
        let tan_y = (0.5 * self.fov_y_deg.clamp(1.0, 170.0).to_radians()).tan() * 0.86;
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
            // The corner at depth (distance − z) must satisfy |x| ≤ tan_x · depth, |y| ≤ tan_y · depth.
            distance = distance.max(z + x.abs() / tan_x).max(z + y.abs() / tan_y);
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
}
