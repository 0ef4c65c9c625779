//! The renderer's instances of one frame: every scene element as an [`Instance`] of a unit mesh
//! (cube, cylinder, cone, sphere, or the workspace surface), grouped by pipeline and mesh into
//! the draw list, in the order the pass draws them (opaque, outlines, translucent, on top).
//! Spheres a few pixels across get the coarse sphere; in an unfiltered picture (a drag's), groups
//! of cylinders a few pixels thick get the coarse cylinder.

use bytemuck::{Pod, Zeroable};
use glam::{Mat3, Mat4, Quat, Vec3};

use super::{MeshKind, Pipe, Renderer, COARSE_CYLINDER_MAX_PX, COARSE_SPHERE_MAX_PX, MAX_DRAWS};
use crate::render::colormap::{linear_rgba, Rgba8};
use crate::render::scene::{palette, Scene, SceneArrow};
use crate::render::Camera;

/// One mesh instance, matches `InstanceIn` in mesh.wgsl: 13 vec4 = 208 bytes.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct Instance {
    /// `world_from_model`, column-major.
    pub model: [[f32; 4]; 4],
    /// Normal matrix columns (inverse transpose of the model's 3×3), w unused.
    pub normal: [[f32; 4]; 3],
    /// Linear rgba.
    pub color: [f32; 4],
    /// x: lighting amount 0..1, y: dashes along local z (0 = solid), zw unused.
    pub params: [f32; 4],
}

impl Instance {
    /// An instance `world_from_model = T(translation) R(rotation) S(scale)`.
    pub fn new(
        translation: Vec3,
        rotation: Quat,
        scale: Vec3,
        color: Rgba8,
        lighting: f32,
        dashes: f32,
    ) -> Self {
        let model = Mat4::from_scale_rotation_translation(scale, rotation, translation);
        let safe = scale.abs().max(Vec3::splat(1e-9));
        let normal = Mat3::from_quat(rotation) * Mat3::from_diagonal(safe.recip());
        let col = |v: Vec3| [v.x, v.y, v.z, 0.0];
        Self {
            model: model.to_cols_array_2d(),
            normal: [col(normal.x_axis), col(normal.y_axis), col(normal.z_axis)],
            color: linear_rgba(color),
            params: [lighting, dashes, 0.0, 0.0],
        }
    }

    /// A unit-cylinder (or cone) instance from `a` to `b` of radius `r`.
    pub fn segment(a: Vec3, b: Vec3, r: f32, color: Rgba8, lighting: f32, dashes: f32) -> Self {
        let d = b - a;
        let len = d.length().max(1e-9);
        let rot = Quat::from_rotation_arc(Vec3::Z, d / len);
        Self::new(a, rot, Vec3::new(r, r, len), color, lighting, dashes)
    }
}

impl Renderer {
    /// Fills `scratch` with this frame's instances, grouped into `draws`, for a picture of
    /// `size` pixels from `camera` (which sphere mesh a sphere gets depends on its size there,
    /// and with `coarse_cylinders` which cylinder mesh a group of cylinders gets).
    pub(super) fn collect(
        &mut self,
        scene: &Scene,
        camera: &Camera,
        size: [u32; 2],
        coarse_cylinders: bool,
    ) {
        let out = &mut self.scratch;
        out.clear();
        let height = size[1] as f32;
        let mut draws = [(Pipe::Lit, MeshKind::Cube, 0u32, 0u32); MAX_DRAWS];
        let mut n = 0;
        let mut group = |out: &Vec<Instance>, start: usize, pipe: Pipe, mesh: MeshKind| {
            if out.len() > start && n < MAX_DRAWS {
                draws[n] = (pipe, mesh, start as u32, out.len() as u32);
                n += 1;
            }
        };
        let start = out.len();
        for bx in &scene.boxes {
            out.push(Instance::new(
                bx.center,
                bx.rotation,
                bx.size,
                bx.color,
                1.0,
                0.0,
            ));
        }
        group(out, start, Pipe::Lit, MeshKind::Cube);
        let r = scene.cable_radius;
        let start = out.len();
        for c in scene.cables.iter().filter(|c| c.is_straight()) {
            let len = c.start.distance(c.end);
            let dashes = if c.outside_limits {
                (len / (10.0 * r)).max(1.0).round() + 0.45
            } else {
                0.0
            };
            out.push(Instance::segment(c.start, c.end, r, c.color, 0.55, dashes));
        }
        let axes: [(Vec3, Rgba8); 3] = [
            (Vec3::X, [220, 50, 47, 255]),
            (Vec3::Y, [40, 170, 70, 255]),
            (Vec3::Z, [38, 110, 230, 255]),
        ];
        let (l, ra) = (scene.axes_length, 1.5 * r);
        if l > 0.0 {
            for (axis, color) in axes {
                out.push(Instance::segment(
                    Vec3::ZERO,
                    0.78 * l * axis,
                    ra,
                    color,
                    0.6,
                    0.0,
                ));
            }
        }
        for a in scene.arrows.iter().filter(|a| !a.on_top) {
            out.push(arrow_shaft(a));
        }
        let mesh = cylinder_mesh(&out[start..], camera, height, coarse_cylinders);
        group(out, start, Pipe::Lit, mesh);
        let start = out.len();
        if l > 0.0 {
            for (axis, color) in axes {
                out.push(Instance::segment(
                    0.76 * l * axis,
                    l * axis,
                    2.6 * ra,
                    color,
                    0.6,
                    0.0,
                ));
            }
        }
        for a in scene.arrows.iter().filter(|a| !a.on_top && a.head) {
            out.push(arrow_head(a));
        }
        group(out, start, Pipe::Lit, MeshKind::Cone);
        // Spheres (the origin's among them), the coarse mesh for those a few pixels across.
        let origin = (l > 0.0).then_some((Vec3::ZERO, 1.6 * ra, [235, 235, 235, 255], 0.8));
        let spheres = || {
            scene
                .spheres
                .iter()
                .chain(&scene.points)
                .map(|s| (s.center, s.radius, s.color, 1.0))
                .chain(origin)
        };
        for mesh in [MeshKind::CoarseSphere, MeshKind::Sphere] {
            let start = out.len();
            for (c, radius, color, shine) in spheres() {
                if sphere_mesh(c, radius, camera, height) != mesh {
                    continue;
                }
                out.push(Instance::new(
                    c,
                    Quat::IDENTITY,
                    Vec3::splat(radius),
                    color,
                    shine,
                    0.0,
                ));
            }
            group(out, start, Pipe::Lit, mesh);
        }
        let start = out.len();
        for c in scene.cables.iter().filter(|c| c.is_straight()) {
            // Every cable has a dark rim so light colours read on the light background; a cable
            // outside its limits gets a fat magenta one instead, one that hits something a fat
            // red one.
            let (rim, rim_color) = if c.colliding {
                (2.6 * r, palette::COLLISION)
            } else if c.outside_limits {
                (2.3 * r, palette::OUTSIDE_LIMITS)
            } else {
                (1.45 * r, palette::CABLE_RIM)
            };
            out.push(Instance::segment(c.start, c.end, rim, rim_color, 0.0, 0.0));
        }
        let mesh = cylinder_mesh(&out[start..], camera, height, coarse_cylinders);
        group(out, start, Pipe::Outline, mesh);
        let start = out.len();
        for bx in &scene.ghosts {
            out.push(Instance::new(
                bx.center,
                bx.rotation,
                bx.size,
                bx.color,
                1.0,
                0.0,
            ));
        }
        group(out, start, Pipe::Ghost, MeshKind::Cube);
        let start = out.len();
        if let Some(surface) = &scene.surface {
            let (at, size) = (Vec3::ZERO, Vec3::ONE);
            out.push(Instance::new(
                at,
                Quat::IDENTITY,
                size,
                surface.color,
                1.0,
                0.0,
            ));
        }
        group(out, start, Pipe::Ghost, MeshKind::Surface);
        let start = out.len();
        for a in scene.arrows.iter().filter(|a| a.on_top) {
            out.push(arrow_shaft(a));
        }
        let mesh = cylinder_mesh(&out[start..], camera, height, coarse_cylinders);
        group(out, start, Pipe::OnTop, mesh);
        let start = out.len();
        for a in scene.arrows.iter().filter(|a| a.on_top && a.head) {
            out.push(arrow_head(a));
        }
        group(out, start, Pipe::OnTop, MeshKind::Cone);
        // The mesh obstacles' instances last (drawn one by one with their own meshes).
        self.room_first = out.len() as u32;
        for m in &scene.meshes {
            out.push(Instance::new(
                Vec3::ZERO,
                Quat::IDENTITY,
                Vec3::ONE,
                m.color,
                1.0,
                0.0,
            ));
        }
        self.draws = draws;
        self.n_draws = n;
    }
}

/// The mesh for a sphere at `center` of `radius` in a picture `height` pixels tall from `camera`:
/// the coarse one when its radius there is at most [`COARSE_SPHERE_MAX_PX`] pixels.
fn sphere_mesh(center: Vec3, radius: f32, camera: &Camera, height: f32) -> MeshKind {
    if radius <= COARSE_SPHERE_MAX_PX * camera.metres_per_pixel(center, height) {
        MeshKind::CoarseSphere
    } else {
        MeshKind::Sphere
    }
}

/// The mesh for the cylinders `instances` (unit cylinders placed) in a picture `height` pixels
/// tall from `camera`: with `coarse`, the coarse one when none is more than [`COARSE_CYLINDER_MAX_PX`] in radius
/// there. A cylinder is nearest the eye, so thickest on screen, at one of its ends (depth along
/// the view is linear along it).
fn cylinder_mesh(instances: &[Instance], camera: &Camera, height: f32, coarse: bool) -> MeshKind {
    let thin = coarse
        && instances.iter().all(|i| {
            let m = Mat4::from_cols_array_2d(&i.model);
            let (a, axis) = (m.w_axis.truncate(), m.z_axis.truncate());
            let radius = m.x_axis.truncate().length();
            let px = camera
                .metres_per_pixel(a, height)
                .min(camera.metres_per_pixel(a + axis, height));
            radius <= COARSE_CYLINDER_MAX_PX * px
        });
    if thin {
        MeshKind::CoarseCylinder
    } else {
        MeshKind::Cylinder
    }
}

/// Share of an arrow's length taken by its head.
const HEAD: f32 = 0.28;

/// The share of `a`'s length its head takes.
fn head_share(a: &SceneArrow) -> f32 {
    let len = a.start.distance(a.end);
    match a.head_length {
        Some(h) if len > 0.0 => (h / len).clamp(0.0, 1.0),
        _ => HEAD,
    }
}

fn arrow_shaft(a: &SceneArrow) -> Instance {
    let end = if a.head {
        a.start.lerp(a.end, 1.0 - head_share(a) * 0.9)
    } else {
        a.end
    };
    Instance::segment(a.start, end, a.radius, a.color, 0.6, 0.0)
}

fn arrow_head(a: &SceneArrow) -> Instance {
    Instance::segment(
        a.start.lerp(a.end, 1.0 - head_share(a)),
        a.end,
        2.6 * a.radius,
        a.color,
        0.6,
        0.0,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A sphere a few pixels across gets the coarse mesh, a larger one the fine: at the threshold
    /// radius on screen, and the same sphere nearer the camera.
    #[test]
    fn small_spheres_on_screen_get_the_coarse_mesh() {
        let camera = Camera::default();
        let p = camera.target;
        let px = camera.metres_per_pixel(p, 800.0);
        let at = |r_px: f32| sphere_mesh(p, r_px * px, &camera, 800.0);
        assert!(at(COARSE_SPHERE_MAX_PX * 0.999) == MeshKind::CoarseSphere);
        assert!(at(COARSE_SPHERE_MAX_PX * 1.001) == MeshKind::Sphere);
        assert!(at(2.0) == MeshKind::CoarseSphere);
        // The same 6-pixel sphere in a picture four times as tall: 24 pixels, the fine mesh.
        assert!(sphere_mesh(p, 6.0 * px, &camera, 3200.0) == MeshKind::Sphere);
        // Half-way to the eye it is twice as large on screen.
        let near = p.lerp(camera.eye(), 0.5);
        assert!(sphere_mesh(near, 6.0 * px, &camera, 800.0) == MeshKind::Sphere);
    }

    /// A group of cylinders gets the coarse mesh when every one is at most the threshold thick
    /// on screen, measured at its end nearer the eye; one thicker cylinder keeps the fine mesh
    /// for the group; a filtered picture keeps the round one.
    #[test]
    fn groups_of_thin_cylinders_get_the_coarse_mesh() {
        let camera = Camera::default();
        let p = camera.target;
        let px = camera.metres_per_pixel(p, 800.0);
        // Across the view: both ends at the same depth.
        let side = 0.3 * camera.back().cross(Vec3::Z).normalize();
        let cable = |r_px: f32, from: Vec3| {
            Instance::segment(from, p + side, r_px * px, [200, 200, 200, 255], 0.5, 0.0)
        };
        let group = [
            cable(2.0, p - side),
            cable(COARSE_CYLINDER_MAX_PX * 0.99, p),
        ];
        assert!(cylinder_mesh(&group, &camera, 800.0, true) == MeshKind::CoarseCylinder);
        let thick = [
            cable(2.0, p - side),
            cable(COARSE_CYLINDER_MAX_PX * 1.01, p),
        ];
        assert!(cylinder_mesh(&thick, &camera, 800.0, true) == MeshKind::Cylinder);
        // From half-way to the eye, the same radius is twice as thick there.
        let near = p.lerp(camera.eye(), 0.5);
        let towards = [cable(COARSE_CYLINDER_MAX_PX * 0.6, near)];
        assert!(cylinder_mesh(&towards, &camera, 800.0, true) == MeshKind::Cylinder);
        assert!(cylinder_mesh(&[], &camera, 800.0, true) == MeshKind::CoarseCylinder);
        // Not asked for (a filtered picture): round.
        assert!(cylinder_mesh(&group, &camera, 800.0, false) == MeshKind::Cylinder);
    }
}
