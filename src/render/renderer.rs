//! The 3D renderer: wgpu pipelines and buffers that draw a [`Scene`] seen by a [`Camera`] into any
//! texture view — a window's surface or an offscreen texture — with one code path.
//!
//! The scene pass draws the opaque instanced meshes (unit cube, cylinder, cone and sphere scaled
//! and placed per instance: frame members, platform, fingers, cables, pulleys, axes, workspace
//! points, layer rods and arrows), the outline hulls of the cables (a fatter cylinder with front
//! faces culled, so only a rim around the cable shows: thin and dark for every cable, fat and
//! magenta around the dashed cables outside their limits), the alpha-blended floor grid, then the
//! translucent ghost boxes and the workspace surface (a mesh of its own, uploaded when the scene
//! brings a new one; alpha-blended, depth-tested but not written, so the opaque scene and the
//! floor show through them), and last the arrows that must stay visible (grasp forces: no depth
//! test). A slack cable is not drawn straight: the scene gives its hanging curve as rods. How edges are smoothed is an
//! [`Antialiasing`] choice made once:
//! - [`Antialiasing::Msaa4`] (offscreen snapshots, real GPUs): a gradient background (full-screen
//!   triangle) first, then the meshes into a 4× multisampled colour and depth buffer, resolved
//!   into the target view.
//! - [`Antialiasing::Fxaa`] (CPU rasterisers such as lavapipe, where 4× MSAA costs ~100 ms a
//!   frame at 1280×720): the gradient (from 32 bands shaded per vertex) and the same meshes with
//!   one sample per pixel into a picture
//!   holding sRGB-encoded bytes in the target's non-sRGB twin format (so reading it decodes
//!   nothing), then a post pass (`shaders/post.wgsl`) that smooths its edges with a small
//!   FXAA-style filter of seven texture reads per pixel. A CPU rasteriser runs both sides of a
//!   shader's branches, so the filter has none: what it reads is what it costs.
//!
//! Instances are collected into one reused vector and uploaded only when they differ from what the
//! GPU already holds: the static frame is uploaded once, a camera move uploads nothing, and a drawn
//! frame allocates nothing. Targets are made once per size. Shaders compute in linear colour; on a
//! non-sRGB target they encode sRGB themselves. The renderer knows nothing of egui: an overlay is
//! drawn afterwards, in a second pass on the same target. The pipelines are made in
//! `renderer/pipelines.rs`, the post pass is `renderer/post.rs`, the instances are collected in
//! `renderer/instances.rs`; on the one-sample path, while the camera holds still, the background
//! and the floor are copied in from a backdrop drawn once (`renderer/backdrop.rs`).

use std::sync::Arc;

use bytemuck::{Pod, Zeroable};
use glam::Vec3;
use wgpu::util::DeviceExt;

use super::camera::Camera;
use super::colormap::{linear_rgba, Rgba8};
use super::mesh::Mesh;
use super::scene::Scene;

mod backdrop;
mod change;
mod instances;
mod pipelines;
mod post;

use backdrop::{Backdrop, Draw, Plan};
pub use change::PictureChange;
use change::Shown;
pub use instances::Instance;
use pipelines::ScenePipelines;
use post::PostPass;

/// Bands of the one-sample path's background (`BANDS` in shaders/background.wgsl).
const BACKGROUND_BANDS: u32 = 32;

/// Depth buffer format.
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// Per-frame uniforms, matches `Globals` in the shaders (16-byte aligned vec4 rows).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct Globals {
    /// `clip_from_world`, column-major.
    pub clip_from_world: [[f32; 4]; 4],
    /// Eye position (w unused).
    pub eye: [f32; 4],
    /// Direction towards the key light, w: its strength.
    pub light_dir: [f32; 4],
    /// Direction towards the fill light, w: its strength.
    pub fill_dir: [f32; 4],
    /// Ambient light from above, linear rgb.
    pub sky: [f32; 4],
    /// Ambient light from below, linear rgb.
    pub ground: [f32; 4],
    /// Background colour at the top, linear rgb.
    pub bg_top: [f32; 4],
    /// Background colour at the bottom, linear rgb.
    pub bg_bottom: [f32; 4],
    /// Floor corner x, y, its height z, grid spacing w.
    pub floor_min: [f32; 4],
    /// Floor corner x, y; z = 1 when the floor is drawn.
    pub floor_max: [f32; 4],
    /// x = 1 when the shader must encode sRGB (non-sRGB target).
    pub params: [f32; 4],
}

const INSTANCE_ATTRIBUTES: [wgpu::VertexAttribute; 9] = wgpu::vertex_attr_array![
    2 => Float32x4, 3 => Float32x4, 4 => Float32x4, 5 => Float32x4,
    6 => Float32x4, 7 => Float32x4, 8 => Float32x4, 9 => Float32x4, 10 => Float32x4
];
const VERTEX_ATTRIBUTES: [wgpu::VertexAttribute; 2] =
    wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3];

struct GpuMesh {
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    count: u32,
}

impl GpuMesh {
    fn new(device: &wgpu::Device, mesh: &Mesh, label: &str) -> Self {
        Self {
            vertices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents: bytemuck::cast_slice(&mesh.vertices),
                usage: wgpu::BufferUsages::VERTEX,
            }),
            indices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents: bytemuck::cast_slice(&mesh.indices),
                usage: wgpu::BufferUsages::INDEX,
            }),
            count: mesh.indices.len() as u32,
        }
    }
}

/// How the renderer smooths edges.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Antialiasing {
    /// 4× multisampling, resolved into the target (the snapshots' quality).
    Msaa4,
    /// One sample per pixel and a post-process edge filter (cheap on a CPU rasteriser).
    Fxaa,
}

impl Antialiasing {
    /// The choice for an adapter: [`Antialiasing::Fxaa`] on a CPU rasteriser, else 4× MSAA.
    pub fn for_adapter(info: &wgpu::AdapterInfo) -> Self {
        if info.device_type == wgpu::DeviceType::Cpu {
            Antialiasing::Fxaa
        } else {
            Antialiasing::Msaa4
        }
    }

    /// Samples per pixel of the scene pass.
    pub fn sample_count(self) -> u32 {
        match self {
            Antialiasing::Msaa4 => 4,
            Antialiasing::Fxaa => 1,
        }
    }

    /// A name for the frame-time overlay and the frame statistics.
    pub fn name(self) -> &'static str {
        match self {
            Antialiasing::Msaa4 => "4x MSAA",
            Antialiasing::Fxaa => "FXAA",
        }
    }
}

struct Targets {
    size: [u32; 2],
    /// The multisampled colour buffer (MSAA) or the one-sample scene picture (FXAA).
    color: wgpu::TextureView,
    depth: wgpu::TextureView,
    /// FXAA: the post pass's bindings (globals, the scene picture, the sampler).
    post: Option<wgpu::BindGroup>,
}

/// Which pipeline a range of instances uses.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Pipe {
    Lit,
    Outline,
    Ghost,
    OnTop,
}

/// Which mesh a range of instances uses.
#[derive(Clone, Copy, PartialEq, Eq)]
enum MeshKind {
    Cube = 0,
    Cylinder = 1,
    Cone = 2,
    Sphere = 3,
    /// The sphere with a sixth of the triangles, for spheres a few pixels across
    /// ([`COARSE_SPHERE_MAX_PX`]).
    CoarseSphere = 4,
    /// The cylinder with 8 sides instead of 20, for cylinders a few pixels thick
    /// ([`COARSE_CYLINDER_MAX_PX`]).
    CoarseCylinder = 5,
    /// The scene's workspace surface (one mesh of its own, uploaded when it is a new one).
    Surface = 6,
}

impl MeshKind {
    /// The model-space bounding box of the unit mesh: centre and half extents (cube
    /// `[-0.5, 0.5]³`, cylinder and cone radius 1 over `z ∈ [0, 1]`, sphere radius 1); `None` for
    /// the workspace surface, a mesh of its own.
    fn unit_box(self) -> Option<(Vec3, Vec3)> {
        match self {
            MeshKind::Cube => Some((Vec3::ZERO, Vec3::splat(0.5))),
            MeshKind::Cylinder | MeshKind::CoarseCylinder | MeshKind::Cone => {
                Some((Vec3::new(0.0, 0.0, 0.5), Vec3::new(1.0, 1.0, 0.5)))
            }
            MeshKind::Sphere | MeshKind::CoarseSphere => Some((Vec3::ZERO, Vec3::ONE)),
            MeshKind::Surface => None,
        }
    }
}

/// Spheres whose radius on screen is at most this many pixels are drawn with the coarse sphere
/// (10 segments round: its outline lies within 5 % of the radius, under half a pixel, of the
/// fine one's). A CPU rasteriser pays per triangle: the seed's 13 spheres were 5,720 of the
/// scene's ~8,000 triangles.
pub const COARSE_SPHERE_MAX_PX: f32 = 8.0;

/// In the pictures drawn without the edge filter (a drag's or a playback's frames on a CPU
/// rasteriser, [`Renderer::draw_filtered`]), groups of cylinders (the cables, their rims, the
/// arrows' shafts) none of which is more than this many pixels in radius on screen are drawn with
/// the coarse cylinder (8 sides: its outline lies within 1 − cos 22.5° ≈ 7.6 % of the radius,
/// under half a pixel, of the round one's). A CPU rasteriser pays per triangle, and a cable's long
/// thin triangles cross many of its tiles: the seed's cables and their rims were a third of a
/// drag frame's 3D pass. The still, filtered picture keeps the round cylinders.
pub const COARSE_CYLINDER_MAX_PX: f32 = 6.0;

/// Draw calls of one frame: pipeline, mesh and instance range, in order.
const MAX_DRAWS: usize = 12;

/// Lighting and background of the picture.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Look {
    /// Background at the top of the picture, sRGB.
    pub background_top: Rgba8,
    /// Background at the bottom, sRGB.
    pub background_bottom: Rgba8,
}

impl Default for Look {
    fn default() -> Self {
        Self {
            background_top: [150, 166, 186, 255],
            background_bottom: [228, 232, 238, 255],
        }
    }
}

/// Pipelines, meshes and buffers to draw scenes into textures of one format.
pub struct Renderer {
    format: wgpu::TextureFormat,
    antialiasing: Antialiasing,
    globals: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    pipelines: ScenePipelines,
    post: PostPass,
    meshes: [GpuMesh; 6],
    /// The workspace surface the GPU holds, and the scene mesh it was made from.
    surface: Option<(std::sync::Arc<Mesh>, GpuMesh)>,
    /// The mesh obstacles the GPU holds, each with the core mesh it was made from, and the first
    /// of their instances (one each, in the scene's order).
    room_meshes: Vec<(Arc<crate::core::room::TriMesh>, GpuMesh)>,
    room_first: u32,
    instances: wgpu::Buffer,
    instance_capacity: usize,
    /// This frame's instances (reused: no allocation per frame).
    scratch: Vec<Instance>,
    draws: [(Pipe, MeshKind, u32, u32); MAX_DRAWS],
    n_draws: usize,
    targets: Option<Targets>,
    /// The one-sample path's background and floor, kept while the camera holds still.
    backdrop: Backdrop,
    /// What the last picture showed, and this frame's (reused).
    shown: Shown,
    showing: Shown,
    /// Where the last picture may differ from the one before it (`None`: anywhere).
    change: Option<Vec<[u32; 4]>>,
    /// Background and light.
    pub look: Look,
}

impl Renderer {
    /// A renderer for targets of `format`, smoothing edges with `antialiasing`.
    pub fn new(
        device: &wgpu::Device,
        format: wgpu::TextureFormat,
        antialiasing: Antialiasing,
    ) -> Self {
        let globals = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("cdpr globals"),
            size: std::mem::size_of::<Globals>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("cdpr globals"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            }],
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("cdpr globals"),
            layout: &layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: globals.as_entire_binding(),
            }],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("cdpr"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let pipelines = ScenePipelines::new(device, &pipeline_layout, format, antialiasing);
        let post = PostPass::new(device, format);
        let meshes = [
            GpuMesh::new(device, &Mesh::cube(), "cube"),
            GpuMesh::new(device, &Mesh::cylinder(20), "cylinder"),
            GpuMesh::new(device, &Mesh::cone(20), "cone"),
            GpuMesh::new(device, &Mesh::sphere(12, 20), "sphere"),
            GpuMesh::new(device, &Mesh::sphere(6, 10), "coarse sphere"),
            GpuMesh::new(device, &Mesh::cylinder(8), "coarse cylinder"),
        ];
        let instance_capacity = 256;
        let instances = Self::instance_buffer(device, instance_capacity);
        Self {
            format,
            antialiasing,
            globals,
            bind_group,
            pipelines,
            post,
            meshes,
            instances,
            instance_capacity,
            scratch: Vec::with_capacity(instance_capacity),
            surface: None,
            room_meshes: Vec::new(),
            room_first: 0,
            draws: [(Pipe::Lit, MeshKind::Cube, 0, 0); MAX_DRAWS],
            n_draws: 0,
            targets: None,
            backdrop: Backdrop::default(),
            shown: Shown::default(),
            showing: Shown::default(),
            change: None,
            look: Look::default(),
        }
    }

    fn instance_buffer(device: &wgpu::Device, capacity: usize) -> wgpu::Buffer {
        device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("cdpr instances"),
            size: (capacity * std::mem::size_of::<Instance>()) as u64,
            usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        })
    }

    /// The format the scene pass draws into: the target's with MSAA (resolved into it), its
    /// non-sRGB twin with FXAA (the post pass's input).
    fn scene_format(&self) -> wgpu::TextureFormat {
        match self.antialiasing {
            Antialiasing::Msaa4 => self.format,
            Antialiasing::Fxaa => self.format.remove_srgb_suffix(),
        }
    }

    /// Whether the last frame drew its background and floor from the backdrop kept while the
    /// camera holds still (the one-sample path; see `renderer/backdrop.rs`).
    pub fn used_backdrop(&self) -> bool {
        self.backdrop.used()
    }

    /// Where the last picture may differ from the one this renderer drew before it (see
    /// `renderer/change.rs`): what a target that kept the last picture must show again.
    pub fn change(&self) -> PictureChange<'_> {
        match &self.change {
            Some(rects) => PictureChange::Within(rects),
            None => PictureChange::Everything,
        }
    }

    /// The colour format this renderer draws into.
    pub fn format(&self) -> wgpu::TextureFormat {
        self.format
    }

    /// MSAA samples of the scene pass (1 or 4).
    pub fn sample_count(&self) -> u32 {
        self.antialiasing.sample_count()
    }

    /// How this renderer smooths edges.
    pub fn antialiasing(&self) -> Antialiasing {
        self.antialiasing
    }

    fn ensure_targets(&mut self, device: &wgpu::Device, size: [u32; 2]) {
        if self.targets.as_ref().is_some_and(|t| t.size == size) {
            return;
        }
        let extent = wgpu::Extent3d {
            width: size[0],
            height: size[1],
            depth_or_array_layers: 1,
        };
        let samples = self.sample_count();
        let texture = |label: &str, format: wgpu::TextureFormat, usage: wgpu::TextureUsages| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size: extent,
                mip_level_count: 1,
                sample_count: samples,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats: &[],
            })
        };
        let depth = texture(
            "cdpr depth",
            DEPTH_FORMAT,
            wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_DST,
        )
        .create_view(&wgpu::TextureViewDescriptor::default());
        let (color, post) = match self.antialiasing {
            Antialiasing::Msaa4 => (
                texture(
                    "cdpr msaa colour",
                    self.format,
                    wgpu::TextureUsages::RENDER_ATTACHMENT,
                )
                .create_view(&wgpu::TextureViewDescriptor::default()),
                None,
            ),
            Antialiasing::Fxaa => {
                let color = texture(
                    "cdpr scene picture",
                    self.scene_format(),
                    wgpu::TextureUsages::RENDER_ATTACHMENT
                        | wgpu::TextureUsages::TEXTURE_BINDING
                        | wgpu::TextureUsages::COPY_DST,
                )
                .create_view(&wgpu::TextureViewDescriptor::default());
                let post = self.post.bind(device, &self.globals, &color);
                (color, Some(post))
            }
        };
        self.targets = Some(Targets {
            size,
            color,
            depth,
            post,
        });
    }

    fn globals(&self, scene: &Scene, camera: &Camera, size: [u32; 2]) -> Globals {
        let aspect = size[0] as f32 / size[1].max(1) as f32;
        let v4 = |v: Vec3, w: f32| [v.x, v.y, v.z, w];
        let lin = |c: Rgba8| linear_rgba(c);
        let (floor_min, floor_max) = match &scene.floor {
            Some(f) => (
                [f.min.x, f.min.y, f.z, f.spacing],
                [f.max.x, f.max.y, 1.0, 0.0],
            ),
            None => ([0.0; 4], [0.0; 4]),
        };
        Globals {
            clip_from_world: camera.view_projection(aspect).to_cols_array_2d(),
            eye: v4(camera.eye(), 1.0),
            light_dir: v4(Vec3::new(0.35, -0.6, 0.85).normalize(), 0.78),
            fill_dir: v4(Vec3::new(-0.6, 0.5, 0.25).normalize(), 0.22),
            sky: [0.30, 0.32, 0.36, 0.0],
            ground: [0.10, 0.10, 0.11, 0.0],
            bg_top: lin(self.look.background_top),
            bg_bottom: lin(self.look.background_bottom),
            floor_min,
            floor_max,
            params: [
                if self.scene_format().is_srgb() {
                    0.0
                } else {
                    1.0
                },
                1.0 / size[0] as f32,
                1.0 / size[1] as f32,
                0.0,
            ],
        }
    }

    /// Draws `scene` from `camera` into `target` (a view of a `size` texture of this renderer's
    /// format), recording into `encoder`. Clears the target; submit the encoder afterwards.
    #[allow(clippy::too_many_arguments)]
    pub fn draw(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        target: &wgpu::TextureView,
        size: [u32; 2],
        scene: &Scene,
        camera: &Camera,
    ) {
        self.draw_filtered(device, queue, encoder, target, size, scene, camera, true);
    }

    /// [`Renderer::draw`] with or without the one-sample path's edge filter: unfiltered, the
    /// scene pass writes the target itself and no post pass runs (hard edges, at less than half
    /// the cost at full size on a CPU rasteriser: what the window draws during a drag), and thin
    /// cylinders are drawn with 8 sides ([`COARSE_CYLINDER_MAX_PX`]). The
    /// filter is always applied with MSAA (nothing to skip) and with an sRGB target (the scene
    /// pass writes encoded bytes into a plain format).
    #[allow(clippy::too_many_arguments)]
    pub fn draw_filtered(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        target: &wgpu::TextureView,
        size: [u32; 2],
        scene: &Scene,
        camera: &Camera,
        filter: bool,
    ) {
        let filter = filter || self.format.is_srgb();
        let size = [size[0].max(1), size[1].max(1)];
        self.ensure_targets(device, size);
        let globals = self.globals(scene, camera, size);
        // The uniform and instance buffers hold what the last picture showed.
        if self.shown.globals != Some(globals) {
            queue.write_buffer(&self.globals, 0, bytemuck::bytes_of(&globals));
        }
        // Unfiltered (a drag's frames on a CPU rasteriser), thin cylinders get the coarse mesh.
        self.collect(
            scene,
            camera,
            size,
            !filter && self.antialiasing == Antialiasing::Fxaa,
        );
        match &scene.surface {
            Some(sf)
                if !self
                    .surface
                    .as_ref()
                    .is_some_and(|(m, _)| Arc::ptr_eq(m, &sf.mesh)) =>
            {
                let gpu = GpuMesh::new(device, &sf.mesh, "cdpr workspace surface");
                self.surface = Some((sf.mesh.clone(), gpu));
            }
            None => self.surface = None,
            _ => {}
        }
        // Mesh obstacles: keep the uploaded ones the scene still has, upload the new ones.
        let mut held = std::mem::take(&mut self.room_meshes);
        for m in &scene.meshes {
            match held.iter().position(|(h, _)| Arc::ptr_eq(h, &m.mesh)) {
                Some(k) => self.room_meshes.push(held.swap_remove(k)),
                None => {
                    let mesh = Mesh::from_triangles(m.mesh.triangles());
                    let gpu = GpuMesh::new(device, &mesh, "cdpr obstacle mesh");
                    self.room_meshes.push((m.mesh.clone(), gpu));
                }
            }
        }
        if self.scratch.len() > self.instance_capacity {
            self.instance_capacity = self.scratch.len().next_power_of_two();
            self.instances = Self::instance_buffer(device, self.instance_capacity);
            // The new buffer holds nothing (and the next picture changes everything anyway).
            self.shown.instances.clear();
        }
        if !self.scratch.is_empty() && self.scratch != self.shown.instances {
            queue.write_buffer(&self.instances, 0, bytemuck::cast_slice(&self.scratch));
        }

        self.record_shown(globals, filter, size);
        let Some(targets) = &self.targets else { return };
        let resolve = match self.antialiasing {
            Antialiasing::Msaa4 => Some(target),
            Antialiasing::Fxaa => None,
        };
        let view = match (&targets.post, filter) {
            (Some(_), false) => target,
            _ => &targets.color,
        };
        // Opaque draws, then (after the floor) the translucent and the on-top ones, in order.
        let n_solid = self.draws[..self.n_draws]
            .iter()
            .position(|d| matches!(d.0, Pipe::Ghost | Pipe::OnTop))
            .unwrap_or(self.n_draws);
        // The background covers every pixel; on the one-sample path it has a pass of its own,
        // or comes with the floor from the backdrop while the camera holds still.
        let separate_background = self.antialiasing == Antialiasing::Fxaa;
        let scene_format = self.scene_format();
        let plan = match &scene.floor {
            Some(floor) if separate_background => self.backdrop.plan(
                device,
                queue,
                globals,
                scene_format,
                DEPTH_FORMAT,
                camera,
                floor.z,
                &self.scratch,
                &self.draws[..n_solid],
                view.texture(),
                targets.depth.texture(),
            ),
            _ => {
                self.backdrop.skip();
                Plan::Without
            }
        };
        let floor_first = plan != Plan::Without && self.backdrop.parts().is_some();
        if separate_background {
            self.start_picture(encoder, plan, view, &targets.depth, size);
        }
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("cdpr scene"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view,
                    depth_slice: None,
                    resolve_target: resolve,
                    ops: wgpu::Operations {
                        load: if separate_background {
                            wgpu::LoadOp::Load
                        } else {
                            wgpu::LoadOp::Clear(wgpu::Color::BLACK)
                        },
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &targets.depth,
                    depth_ops: Some(wgpu::Operations {
                        load: if floor_first {
                            wgpu::LoadOp::Load
                        } else {
                            wgpu::LoadOp::Clear(1.0)
                        },
                        store: wgpu::StoreOp::Discard,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_bind_group(0, &self.bind_group, &[]);
            if !separate_background {
                pass.set_pipeline(&self.pipelines.background);
                pass.draw(0..self.pipelines.background_vertices, 0..1);
            }
            pass.set_vertex_buffer(1, self.instances.slice(..));
            let (solid, after_floor) = self.draws[..self.n_draws].split_at(n_solid);
            self.draw_meshes(&mut pass, solid);
            if scene.floor.is_some() && !floor_first {
                pass.set_pipeline(&self.pipelines.grid);
                pass.draw(0..6, 0..1);
            }
            // The mesh obstacles, translucent, one instance each.
            pass.set_pipeline(&self.pipelines.ghost);
            for (k, (_, mesh)) in self.room_meshes.iter().enumerate() {
                let at = self.room_first + k as u32;
                pass.set_vertex_buffer(0, mesh.vertices.slice(..));
                pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
                pass.draw_indexed(0..mesh.count, 0, at..at + 1);
            }
            self.draw_meshes(&mut pass, after_floor);
        }
        if let (Some(post), true) = (&targets.post, filter) {
            self.post.draw(encoder, target, post);
        }
    }
}
