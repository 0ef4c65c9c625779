//! The one-sample path's backdrop: the background, the floor and what lies under the floor,
//! drawn once and copied in while the camera holds still.
//!
//! A pose drag or a motion's playback draws the 3D view again every frame from the same camera;
//! the background (every pixel) and the floor (a blended quad under the whole robot) come out the
//! same each time, and on a CPU rasteriser they cost more than the robot's meshes. [`Backdrop`]
//! keeps them in a colour and a depth texture of their own, with the opaque meshes that reach
//! below the floor's plane (the frame's posts, the world axes lying on it), drawn in the usual
//! order: background, those meshes, the floor over them. It is drawn on the second frame in a
//! row with the same [`Globals`] (camera, size, floor and colours: everything those shaders read)
//! and the same meshes under the floor, then copied into the target (a copy, not shaded pixels)
//! until either changes. The scene pass loads both pictures and draws every opaque mesh over
//! them: the ones under the floor again, which the loaded depth holds back (the same fragments at
//! the same depth fail the `Less` test), and the rest, which lie above the plane. Seen from above
//! the plane, a point above it is nearer along its ray than the floor and than anything under
//! the floor, so drawing it after them gives what drawing it before them gives: it covers them.
//! [`split_at_the_floor`] says when the camera is above the plane (an orthographic one looking
//! level or down); otherwise, or while the camera moves, the pass draws everything as before.

use glam::{Mat4, Vec4};

use super::{Globals, Instance, MeshKind, Pipe, Renderer};
use crate::render::camera::{Camera, Projection};

/// How far below the floor's plane (m) a mesh may reach and still count as above it: rounding.
const ON_THE_FLOOR_M: f32 = 1e-5;

/// A draw of the backdrop's own instances: pipeline, mesh, instance range.
pub(super) type Draw = (Pipe, MeshKind, u32, u32);

/// What a backdrop shows besides the background and the floor.
#[derive(Clone, PartialEq, Default)]
struct Content {
    globals: Option<Globals>,
    below: Vec<Instance>,
    draws: Vec<Draw>,
}

/// The backdrop's textures and what they hold.
#[derive(Default)]
pub(super) struct Backdrop {
    color: Option<(wgpu::Texture, wgpu::TextureView)>,
    depth: Option<(wgpu::Texture, wgpu::TextureView)>,
    /// The instances under the floor, for drawing them into the backdrop.
    instances: Option<wgpu::Buffer>,
    /// What the textures hold.
    drawn: Content,
    /// What the last frame drawn without them showed.
    last: Content,
    /// This frame's.
    now: Content,
    /// Whether the last frame drew from it.
    used: bool,
}

/// What [`Backdrop::plan`] decided for this frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Plan {
    /// Draw the frame as before (background pass, meshes, floor).
    Without,
    /// Copy the backdrop's colour and depth ([`Backdrop::parts`]) into the target's.
    Copy,
    /// Draw the backdrop first: the background into its colour, then its draws of its
    /// instances and the floor with its depth; then as [`Plan::Copy`].
    Draw,
}

/// The backdrop's colour and depth textures, its instance buffer and its draws.
pub(super) type Parts<'a> = (
    &'a (wgpu::Texture, wgpu::TextureView),
    &'a (wgpu::Texture, wgpu::TextureView),
    &'a wgpu::Buffer,
    &'a [Draw],
);

impl Backdrop {
    /// Decides how this frame uses the backdrop: `globals`, a `size` picture of `format` with
    /// its depth of `depth_format`, `camera`, the floor at `floor_z`, this frame's `instances`
    /// and opaque draws `solid` (pipeline, mesh, instance range). It needs targets it can copy
    /// into (`target`, `target_depth`: the same size and format family, `COPY_DST`), the camera
    /// above the floor, and the same globals and meshes under the floor as the last frame.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn plan(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        globals: Globals,
        format: wgpu::TextureFormat,
        depth_format: wgpu::TextureFormat,
        camera: &Camera,
        floor_z: f32,
        instances: &[Instance],
        solid: &[Draw],
        target: &wgpu::Texture,
        target_depth: &wgpu::Texture,
    ) -> Plan {
        self.used = false;
        let size = [target.width(), target.height()];
        let copyable = |t: &wgpu::Texture, f: wgpu::TextureFormat| {
            t.usage().contains(wgpu::TextureUsages::COPY_DST)
                && t.format().remove_srgb_suffix() == f.remove_srgb_suffix()
                && [t.width(), t.height()] == size
        };
        let now = &mut self.now;
        now.globals = Some(globals);
        let split = split_at_the_floor(
            camera,
            floor_z,
            instances,
            solid,
            &mut now.below,
            &mut now.draws,
        );
        if !split || !copyable(target, format) || !copyable(target_depth, depth_format) {
            std::mem::swap(&mut self.last, &mut self.now);
            return Plan::Without;
        }
        if self.drawn == self.now && self.parts().is_some() {
            self.used = true;
            return Plan::Copy;
        }
        if self.last != self.now {
            // The camera (the size, the floor, something under it) moved since the last frame:
            // it may move again.
            std::mem::swap(&mut self.last, &mut self.now);
            return Plan::Without;
        }
        let texture = |slot: &mut Option<(wgpu::Texture, wgpu::TextureView)>,
                       label: &str,
                       format: wgpu::TextureFormat| {
            let fits = |(t, _): &(wgpu::Texture, wgpu::TextureView)| {
                [t.width(), t.height()] == size && t.format() == format
            };
            if !slot.as_ref().is_some_and(fits) {
                let t = crate::render::gpu::texture_2d(
                    device,
                    label,
                    size,
                    format,
                    wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
                    &[],
                );
                let v = t.create_view(&wgpu::TextureViewDescriptor::default());
                *slot = Some((t, v));
            }
        };
        texture(&mut self.color, "cdpr 3D backdrop", format);
        texture(&mut self.depth, "cdpr 3D backdrop depth", depth_format);
        let bytes: &[u8] = bytemuck::cast_slice(&self.now.below);
        let need = (bytes.len() as u64).max(std::mem::size_of::<Instance>() as u64);
        if self.instances.as_ref().is_none_or(|b| b.size() < need) {
            self.instances = Some(device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("cdpr backdrop instances"),
                size: need.next_power_of_two(),
                usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            }));
        }
        if let Some(b) = &self.instances {
            if !bytes.is_empty() {
                queue.write_buffer(b, 0, bytes);
            }
        }
        self.drawn.clone_from(&self.now);
        self.used = true;
        Plan::Draw
    }

    /// Its textures, instances and draws, once made.
    pub(super) fn parts(&self) -> Option<Parts<'_>> {
        match (&self.color, &self.depth, &self.instances) {
            (Some(color), Some(depth), Some(instances)) => {
                Some((color, depth, instances, &self.drawn.draws))
            }
            _ => None,
        }
    }

    /// Whether the last frame planned drew from the backdrop.
    pub(super) fn used(&self) -> bool {
        self.used
    }

    /// A frame that draws no floor (or no separate background: the multisampled path): it does
    /// not use the backdrop.
    pub(super) fn skip(&mut self) {
        self.used = false;
    }
}

impl Renderer {
    /// Starts the one-sample path's picture in `view` and the scene's depth `scene_depth` (both `size`) as
    /// `plan` says: the background drawn, or the backdrop copied in, drawn first when new.
    pub(super) fn start_picture(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        plan: Plan,
        view: &wgpu::TextureView,
        scene_depth: &wgpu::TextureView,
        size: [u32; 2],
    ) {
        let background = |encoder: &mut wgpu::CommandEncoder, into: &wgpu::TextureView| {
            let mut pass = crate::render::gpu::color_pass(
                encoder,
                "cdpr background",
                into,
                wgpu::LoadOp::Clear(wgpu::Color::BLACK),
            );
            pass.set_bind_group(0, &self.bind_group, &[]);
            pass.set_pipeline(&self.pipelines.background);
            pass.draw(0..self.pipelines.background_vertices, 0..1);
        };
        let copy =
            |encoder: &mut wgpu::CommandEncoder, color: &wgpu::Texture, depth: &wgpu::Texture| {
                let extent = wgpu::Extent3d {
                    width: size[0],
                    height: size[1],
                    depth_or_array_layers: 1,
                };
                encoder.copy_texture_to_texture(
                    color.as_image_copy(),
                    view.texture().as_image_copy(),
                    extent,
                );
                encoder.copy_texture_to_texture(
                    depth.as_image_copy(),
                    scene_depth.texture().as_image_copy(),
                    extent,
                );
            };
        match (plan, self.backdrop.parts()) {
            (Plan::Draw, Some((color, depth, instances, draws))) => {
                // Background, what reaches under the floor, the floor: the usual order.
                background(encoder, &color.1);
                let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                    label: Some("cdpr backdrop"),
                    color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                        view: &color.1,
                        depth_slice: None,
                        resolve_target: None,
                        ops: wgpu::Operations {
                            load: wgpu::LoadOp::Load,
                            store: wgpu::StoreOp::Store,
                        },
                    })],
                    depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                        view: &depth.1,
                        depth_ops: Some(wgpu::Operations {
                            load: wgpu::LoadOp::Clear(1.0),
                            store: wgpu::StoreOp::Store,
                        }),
                        stencil_ops: None,
                    }),
                    timestamp_writes: None,
                    occlusion_query_set: None,
                    multiview_mask: None,
                });
                pass.set_bind_group(0, &self.bind_group, &[]);
                pass.set_vertex_buffer(1, instances.slice(..));
                self.draw_meshes(&mut pass, draws);
                pass.set_pipeline(&self.pipelines.grid);
                pass.draw(0..6, 0..1);
                drop(pass);
                copy(encoder, &color.0, &depth.0);
            }
            (Plan::Copy, Some((color, depth, ..))) => copy(encoder, &color.0, &depth.0),
            _ => background(encoder, view),
        }
    }

    /// Records `list` (pipeline, mesh, instance range into the bound instance buffer).
    pub(super) fn draw_meshes(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        list: &[(Pipe, MeshKind, u32, u32)],
    ) {
        for &(pipe, kind, start, end) in list {
            let mesh = match (kind, &self.surface) {
                (MeshKind::Surface, Some((_, m))) => m,
                (MeshKind::Surface, None) => continue,
                _ => &self.meshes[kind as usize],
            };
            pass.set_pipeline(match pipe {
                Pipe::Lit => &self.pipelines.lit,
                Pipe::Outline => &self.pipelines.outline,
                Pipe::Ghost => &self.pipelines.ghost,
                Pipe::OnTop => &self.pipelines.on_top,
            });
            pass.set_vertex_buffer(0, mesh.vertices.slice(..));
            pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
            pass.draw_indexed(0..mesh.count, 0, start..end);
        }
    }
}

/// The lowest world z of a unit mesh of `kind` placed by `model`: its model-space bounding box
/// ([`MeshKind::unit_box`]) moved.
fn lowest_z(kind: MeshKind, model: &[[f32; 4]; 4]) -> f32 {
    // Not an instanced unit mesh: the surface (translucent, drawn after the floor anyway).
    let Some((center, half)) = kind.unit_box() else {
        return f32::INFINITY;
    };
    let m = Mat4::from_cols_array_2d(model);
    let c = m * Vec4::new(center.x, center.y, center.z, 1.0);
    let reach = m.x_axis.z.abs() * half.x + m.y_axis.z.abs() * half.y + m.z_axis.z.abs() * half.z;
    c.z - reach
}

/// Whether `camera` sees the floor at height `floor_z` from above its plane; if so, puts the
/// opaque instances (`solid`: pipeline, mesh, instance range into `instances`) that reach below
/// the plane into `below`, with their draws (ranges into `below`, the same order) in `draws`.
pub(super) fn split_at_the_floor(
    camera: &Camera,
    floor_z: f32,
    instances: &[Instance],
    solid: &[Draw],
    below: &mut Vec<Instance>,
    draws: &mut Vec<Draw>,
) -> bool {
    below.clear();
    draws.clear();
    let above = match camera.projection {
        // Each ray runs from the eye: when both ends of the stretch to a point are above the
        // plane, so is the stretch, and the ray meets the floor, if at all, beyond the point.
        Projection::Perspective => camera.eye().z > floor_z,
        // Parallel rays looking level or down meet the floor beyond any point above it.
        Projection::Orthographic => camera.back().z >= 0.0,
    };
    if !above {
        return false;
    }
    for &(pipe, kind, start, end) in solid {
        let Some(range) = instances.get(start as usize..end as usize) else {
            return false;
        };
        let first = below.len();
        below.extend(
            range
                .iter()
                .filter(|i| lowest_z(kind, &i.model) < floor_z - ON_THE_FLOOR_M),
        );
        if below.len() > first {
            draws.push((pipe, kind, first as u32, below.len() as u32));
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{Quat, Vec3};

    #[test]
    fn the_lowest_point_of_each_unit_mesh_placed() {
        let c = [255, 255, 255, 255];
        // A cube 2 m tall centred at z = 3, turned 90° about x: 0.5 m of its depth now vertical.
        let cube = Instance::new(
            Vec3::new(1.0, 2.0, 3.0),
            Quat::from_rotation_x(std::f32::consts::FRAC_PI_2),
            Vec3::new(1.0, 1.0, 2.0),
            c,
            1.0,
            0.0,
        );
        assert!((lowest_z(MeshKind::Cube, &cube.model) - 2.5).abs() < 1e-5);
        // A cable from (0, 0, 3) down to (1, 0, 1), radius 0.01: its lowest point is the lower
        // end's rim, 1 − 0.01 · cos(its slant) at most below the axis end.
        let cable = Instance::segment(
            Vec3::new(0.0, 0.0, 3.0),
            Vec3::new(1.0, 0.0, 1.0),
            0.01,
            c,
            1.0,
            0.0,
        );
        let z = lowest_z(MeshKind::Cylinder, &cable.model);
        assert!(z < 1.0 && z > 1.0 - 0.011, "{z}");
        // Upwards from a low exit point: the same segment, the lowest point now its start.
        let up = Instance::segment(
            Vec3::new(1.0, 0.0, 1.0),
            Vec3::new(0.0, 0.0, 3.0),
            0.01,
            c,
            1.0,
            0.0,
        );
        assert!((lowest_z(MeshKind::Cylinder, &up.model) - z).abs() < 1e-5);
        let sphere = Instance::new(
            Vec3::new(0.0, 0.0, 0.5),
            Quat::IDENTITY,
            Vec3::splat(0.2),
            c,
            1.0,
            0.0,
        );
        assert!((lowest_z(MeshKind::Sphere, &sphere.model) - 0.3).abs() < 1e-6);
    }

    #[test]
    fn the_split_keeps_what_reaches_under_the_floor_and_needs_the_camera_above_it() {
        let c = [255, 255, 255, 255];
        let cube = |z: f32| {
            Instance::new(
                Vec3::new(0.0, 0.0, z),
                Quat::IDENTITY,
                Vec3::splat(2.0),
                c,
                1.0,
                0.0,
            )
        };
        // Boxes 2 m tall: standing on the floor, sunk half a metre into it, floating.
        let instances = [cube(1.0), cube(0.5), cube(3.0), cube(-0.2)];
        let solid = [
            (Pipe::Lit, MeshKind::Cube, 0, 3),
            (Pipe::Outline, MeshKind::Cube, 3, 4),
        ];
        let camera = Camera::default();
        assert!(camera.eye().z > 0.0);
        let (mut below, mut draws) = (Vec::new(), Vec::new());
        assert!(split_at_the_floor(
            &camera, 0.0, &instances, &solid, &mut below, &mut draws
        ));
        assert!(below == vec![instances[1], instances[3]]);
        assert!(
            draws
                == vec![
                    (Pipe::Lit, MeshKind::Cube, 0, 1),
                    (Pipe::Outline, MeshKind::Cube, 1, 2)
                ]
        );
        // From below the floor: no split.
        let under = Camera {
            elevation_deg: -30.0,
            ..camera
        };
        assert!(under.eye().z < 0.0);
        assert!(!split_at_the_floor(
            &under, 0.0, &instances, &solid, &mut below, &mut draws
        ));
        // Orthographic: level (a front view) is fine, looking up is not.
        let front = Camera {
            elevation_deg: 0.0,
            projection: Projection::Orthographic,
            ..camera
        };
        assert!(split_at_the_floor(
            &front, 0.0, &instances, &solid, &mut below, &mut draws
        ));
        let up = Camera {
            elevation_deg: -10.0,
            ..front
        };
        assert!(!split_at_the_floor(
            &up, 0.0, &instances, &solid, &mut below, &mut draws
        ));
        // A range the instances do not hold.
        assert!(!split_at_the_floor(
            &camera,
            0.0,
            &[],
            &solid,
            &mut below,
            &mut draws
        ));
    }
}
