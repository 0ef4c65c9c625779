//! The window's egui painter: egui's tessellated meshes drawn with a lean shader
//! (`shaders/egui_lean.wgsl`), cheap on a CPU rasteriser.
//!
//! egui-wgpu's own shader keeps a branch for its snapshot tests (manual bilinear filtering with
//! integer-modulo wrapping) behind a uniform flag. A GPU skips it; llvmpipe and lavapipe shade
//! vectors of pixels and run both sides of such a branch, so every pixel egui painted cost ~130 ns
//! (126 ms for a full 1280×720 window on two cores, measured here; one sample and a multiply cost a
//! tenth of that). [`EguiPainter`] draws the same vertices, with the same premultiplied-alpha
//! blending, scissor rectangles and textures, but one texture sample per pixel. Textures stay
//! egui-wgpu's: the caller applies egui's texture deltas to its `egui_wgpu::Renderer` (and
//! registers native textures there) as before, and the painter binds the bind group egui-wgpu made
//! for each texture (its layout is rebuilt here entry for entry; wgpu treats equal layouts as one).
//! Paint callbacks are not drawn (the viewer has none). The offscreen snapshots keep egui-wgpu's
//! own painting ([`super::overlay::paint_egui`]), so their references do not move.
//!
//! The 3D view's picture is one opaque textured mesh ([`ViewPicture`]). Painted, it replaces what
//! is under it instead of blending. Or the window has already copied it into the target
//! ([`ViewPicture::InTarget`]): then its mesh is skipped, and the meshes egui painted before it
//! (under it) are kept out of its pixels by drawing them with the parts of their scissor
//! rectangle outside the picture, so the target shows what painting it would have shown while no
//! pixel of the view is shaded by egui.
//!
//! Vertex and index data go into two buffers that grow by doubling and are otherwise reused: a
//! frame allocates no GPU buffer.

use std::num::NonZeroU64;

use egui::epaint::{ClippedPrimitive, Primitive, Vertex};

use super::pixel_rects::intersect;

/// Size of one egui vertex: position, uv (2 × f32 each), colour (u32).
const VERTEX_SIZE: u64 = std::mem::size_of::<Vertex>() as u64;

/// The 3D view's picture among the meshes to paint: its texture (every texel opaque, painted in
/// white).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ViewPicture {
    /// Painted like any mesh, without blending.
    Painted(egui::TextureId),
    /// Already in the target at these pixels (x, y, width, height): not painted again.
    InTarget(egui::TextureId, [u32; 4]),
}

impl ViewPicture {
    fn texture(self) -> egui::TextureId {
        match self {
            ViewPicture::Painted(id) | ViewPicture::InTarget(id, _) => id,
        }
    }
}

/// The parts of the rectangle `r` outside `hole` (x, y, width, height each): at most four
/// rectangles, none overlapping `hole` or another, together covering all of `r` that `hole`
/// does not (`r` itself when they do not meet).
fn outside(r: [u32; 4], hole: [u32; 4]) -> impl Iterator<Item = [u32; 4]> {
    let (x0, y0, x1, y1) = (r[0], r[1], r[0] + r[2], r[1] + r[3]);
    // The hole cut to `r` (empty when they do not meet: then `r` is the top part, whole).
    let hx0 = hole[0].clamp(x0, x1);
    let hx1 = (hole[0] + hole[2]).clamp(hx0, x1);
    let hy0 = hole[1].clamp(y0, y1);
    let hy1 = (hole[1] + hole[3]).clamp(hy0, y1);
    let (hy0, hy1) = if hx0 == hx1 { (y1, y1) } else { (hy0, hy1) };
    [
        [x0, y0, x1 - x0, hy0 - y0],
        [x0, hy1, x1 - x0, y1 - hy1],
        [x0, hy0, hx0 - x0, hy1 - hy0],
        [hx1, hy0, x1 - hx1, hy1 - hy0],
    ]
    .into_iter()
    .filter(|p| p[2] > 0 && p[3] > 0)
}

/// What a frame repaints when the target holds the last frame ([`EguiPainter::paint`]).
#[derive(Debug, Clone, Copy)]
pub struct Repaint<'a> {
    /// The pixel rectangles to paint (x, y, width, height); nothing outside them is touched.
    pub rects: &'a [[u32; 4]],
    /// What each rectangle is reset to before painting (where nothing covers it).
    pub background: egui::Color32,
    /// Pixels that opaque shapes among the meshes cover whole
    /// ([`super::egui_damage::opaque_interiors`]): not reset, since painting covers them anyway.
    pub covered: &'a [[u32; 4]],
}

/// The parts of `r` outside every one of `holes` (none overlapping another), appended to `out`;
/// `scratch` is working space (its contents are lost).
fn outside_all(
    r: [u32; 4],
    holes: impl Iterator<Item = [u32; 4]>,
    out: &mut Vec<[u32; 4]>,
    scratch: &mut Vec<[u32; 4]>,
) {
    scratch.clear();
    scratch.push(r);
    for h in holes {
        let n = scratch.len();
        for k in 0..n {
            scratch.extend(outside(scratch[k], h));
        }
        scratch.drain(..n);
    }
    out.append(scratch);
}

/// egui's meshes drawn into a target of one format.
pub struct EguiPainter {
    pipeline: wgpu::RenderPipeline,
    /// The same without blending, for an opaque texture drawn whole (the 3D view).
    opaque_pipeline: wgpu::RenderPipeline,
    locals: wgpu::Buffer,
    locals_bind_group: wgpu::BindGroup,
    /// The screen size the uniform buffer holds, points.
    locals_size: [f32; 2],
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    /// This frame's draw calls (reused).
    draws: Vec<Draw>,
    /// This frame's vertex and index bytes (reused).
    vertex_bytes: Vec<u8>,
    index_bytes: Vec<u8>,
    /// The reset's rectangles and working space for cutting them (reused: no allocation a frame).
    reset_parts: Vec<[u32; 4]>,
    reset_scratch: Vec<[u32; 4]>,
}

/// egui-wgpu's texture bind group layout, entry for entry.
fn texture_layout(device: &wgpu::Device) -> wgpu::BindGroupLayout {
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("egui_texture_bind_group_layout"),
        entries: &[
            wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Texture {
                    multisampled: false,
                    sample_type: wgpu::TextureSampleType::Float { filterable: true },
                    view_dimension: wgpu::TextureViewDimension::D2,
                },
                count: None,
            },
            wgpu::BindGroupLayoutEntry {
                binding: 1,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                count: None,
            },
            wgpu::BindGroupLayoutEntry {
                binding: 2,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    has_dynamic_offset: false,
                    min_binding_size: NonZeroU64::new(16),
                    ty: wgpu::BufferBindingType::Uniform,
                },
                count: None,
            },
        ],
    })
}

fn buffer(device: &wgpu::Device, usage: wgpu::BufferUsages, size: u64) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("cdpr egui meshes"),
        size,
        usage: usage | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    })
}

/// The scissor rectangle of `clip` (points) in a `size` target, pixels: x, y, width, height.
fn scissor(clip: egui::Rect, pixels_per_point: f32, size: [u32; 2]) -> [u32; 4] {
    let px = |v: f32, max: u32| ((v * pixels_per_point).round().max(0.0) as u32).min(max);
    let (x0, y0) = (px(clip.min.x, size[0]), px(clip.min.y, size[1]));
    let (x1, y1) = (
        px(clip.max.x, size[0]).max(x0),
        px(clip.max.y, size[1]).max(y0),
    );
    [x0, y0, x1 - x0, y1 - y0]
}

impl EguiPainter {
    /// A painter for targets of `format` (non-sRGB, as egui prefers: it blends in gamma space).
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat) -> Self {
        let module =
            device.create_shader_module(wgpu::include_wgsl!("../../shaders/egui_lean.wgsl"));
        let locals_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("cdpr egui locals"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: NonZeroU64::new(16),
                },
                count: None,
            }],
        });
        let locals = buffer(device, wgpu::BufferUsages::UNIFORM, 16);
        let locals_bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("cdpr egui locals"),
            layout: &locals_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: locals.as_entire_binding(),
            }],
        });
        let textures = texture_layout(device);
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("cdpr egui"),
            bind_group_layouts: &[Some(&locals_layout), Some(&textures)],
            immediate_size: 0,
        });
        let pipeline = |blend| {
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("cdpr egui"),
            layout: Some(&layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_main"),
                compilation_options: Default::default(),
                buffers: &[Some(wgpu::VertexBufferLayout {
                    array_stride: VERTEX_SIZE,
                    step_mode: wgpu::VertexStepMode::Vertex,
                    attributes: &wgpu::vertex_attr_array![0 => Float32x2, 1 => Float32x2, 2 => Uint32],
                })],
            },
            primitive: wgpu::PrimitiveState::default(),
            depth_stencil: None,
            multisample: wgpu::MultisampleState::default(),
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some("fs_main"),
                compilation_options: Default::default(),
                targets: &[Some(wgpu::ColorTargetState {
                    format,
                    blend,
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            multiview_mask: None,
            cache: None,
        })
        };
        // egui-wgpu's blending: premultiplied colour; alpha accumulates coverage.
        let blend = wgpu::BlendState {
            color: wgpu::BlendComponent {
                src_factor: wgpu::BlendFactor::One,
                dst_factor: wgpu::BlendFactor::OneMinusSrcAlpha,
                operation: wgpu::BlendOperation::Add,
            },
            alpha: wgpu::BlendComponent {
                src_factor: wgpu::BlendFactor::OneMinusDstAlpha,
                dst_factor: wgpu::BlendFactor::One,
                operation: wgpu::BlendOperation::Add,
            },
        };
        Self {
            pipeline: pipeline(Some(blend)),
            opaque_pipeline: pipeline(None),
            locals,
            locals_bind_group,
            locals_size: [0.0; 2],
            vertices: buffer(device, wgpu::BufferUsages::VERTEX, 1 << 16),
            indices: buffer(device, wgpu::BufferUsages::INDEX, 1 << 16),
            draws: Vec::new(),
            vertex_bytes: Vec::new(),
            index_bytes: Vec::new(),
            reset_parts: Vec::new(),
            reset_scratch: Vec::new(),
        }
    }

    /// Draws `jobs` into `view` (`size` pixels at `pixels_per_point`) in one render pass that
    /// starts with `load`, recorded into `encoder`. The textures are `textures`' (egui-wgpu's
    /// renderer, with this frame's texture deltas applied); a mesh whose texture it does not know
    /// is skipped. The `picture` (the 3D view) is painted without blending, which gives the same
    /// pixels without reading the target, or, when it is already in the target, not at all (see
    /// the module's notes). With `repaint` only its pixel rectangles are painted, each first
    /// reset to its background where neither the picture nor an opaque shape covers it (the
    /// target holds the last frame: see [`super::egui_damage`]); triangles that meet none of them
    /// are not drawn at all.
    #[allow(clippy::too_many_arguments)]
    pub fn paint(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        textures: &egui_wgpu::Renderer,
        view: &wgpu::TextureView,
        load: wgpu::LoadOp<wgpu::Color>,
        jobs: &[ClippedPrimitive],
        size: [u32; 2],
        pixels_per_point: f32,
        picture: Option<ViewPicture>,
        repaint: Option<Repaint<'_>>,
    ) {
        let points = [
            size[0] as f32 / pixels_per_point,
            size[1] as f32 / pixels_per_point,
        ];
        if points != self.locals_size {
            let data = [points[0], points[1], 0.0, 0.0];
            queue.write_buffer(&self.locals, 0, bytemuck::cast_slice(&data));
            self.locals_size = points;
        }
        self.vertex_bytes.clear();
        self.index_bytes.clear();
        self.draws.clear();
        let whole = [[0, 0, size[0], size[1]]];
        let (regions, reset) = match repaint {
            Some(r) => (r.rects, Some((r.background, r.covered))),
            None => (&whole[..], None),
        };
        let opaque = picture.map(ViewPicture::texture);
        // Until the picture's mesh, what is painted lies under it: kept out of its pixels when
        // the picture is already there.
        let mut hole = match picture {
            Some(ViewPicture::InTarget(_, rect)) => Some(rect),
            _ => None,
        };
        // The repainted rectangles reset first: the background colour where neither the picture
        // nor an opaque shape will cover them.
        if let Some((color, covered)) = reset {
            let v0 = self.vertex_bytes.len() as u64;
            let i0 = self.index_bytes.len() as u64;
            let mut quads = 0u32;
            let mut parts = std::mem::take(&mut self.reset_parts);
            parts.clear();
            let mut scratch = std::mem::take(&mut self.reset_scratch);
            for &r in regions {
                let holes = covered.iter().copied().chain(hole);
                outside_all(r, holes, &mut parts, &mut scratch);
            }
            for &[x, y, w, h] in &parts {
                let (x0, y0) = (x as f32 / pixels_per_point, y as f32 / pixels_per_point);
                let (x1, y1) = (
                    (x + w) as f32 / pixels_per_point,
                    (y + h) as f32 / pixels_per_point,
                );
                for (px, py) in [(x0, y0), (x1, y0), (x1, y1), (x0, y1)] {
                    let v = Vertex {
                        pos: egui::pos2(px, py),
                        uv: egui::epaint::WHITE_UV,
                        color,
                    };
                    self.vertex_bytes.extend_from_slice(bytemuck::bytes_of(&v));
                }
                let k = 4 * quads;
                self.index_bytes.extend_from_slice(bytemuck::cast_slice(&[
                    k,
                    k + 1,
                    k + 2,
                    k,
                    k + 2,
                    k + 3,
                ]));
                quads += 1;
            }
            self.reset_parts = parts;
            self.reset_scratch = scratch;
            if quads > 0 {
                self.draws.push(Draw {
                    texture: egui::TextureId::default(),
                    blend: false,
                    vertices: v0,
                    indices: i0,
                    count: 6 * quads,
                    scissor: [0, 0, size[0], size[1]],
                });
            }
        }
        for job in jobs {
            let Primitive::Mesh(mesh) = &job.primitive else {
                continue;
            };
            let is_picture = Some(mesh.texture_id) == opaque;
            if is_picture && hole.take().is_some() {
                continue;
            }
            let clip = scissor(job.clip_rect, pixels_per_point, size);
            if clip[2] == 0 || clip[3] == 0 || mesh.indices.is_empty() {
                continue;
            }
            if textures.texture(&mesh.texture_id).is_none() {
                continue;
            }
            let blend = !is_picture
                || mesh
                    .vertices
                    .iter()
                    .any(|v| v.color != egui::Color32::WHITE);
            let vertices = self.vertex_bytes.len() as u64;
            let mut uploaded = false;
            for &region in regions {
                let Some(area) = intersect(clip, region) else {
                    continue;
                };
                let indices = self.index_bytes.len() as u64;
                if reset.is_some() {
                    push_meeting(&mut self.index_bytes, mesh, area, pixels_per_point);
                } else {
                    self.index_bytes
                        .extend_from_slice(bytemuck::cast_slice(&mesh.indices));
                }
                let count = ((self.index_bytes.len() as u64 - indices) / 4) as u32;
                if count == 0 {
                    continue;
                }
                if !uploaded {
                    self.vertex_bytes
                        .extend_from_slice(bytemuck::cast_slice(&mesh.vertices));
                    uploaded = true;
                }
                // No hole: the whole area.
                for part in outside(area, hole.unwrap_or_default()) {
                    self.draws.push(Draw {
                        texture: mesh.texture_id,
                        blend,
                        vertices,
                        indices,
                        count,
                        scissor: part,
                    });
                }
            }
        }
        let grow = |buf: &mut wgpu::Buffer, need: usize, usage| {
            let need = (need as u64).next_multiple_of(wgpu::COPY_BUFFER_ALIGNMENT);
            if buf.size() < need {
                *buf = buffer(device, usage, need.next_power_of_two());
            }
        };
        grow(
            &mut self.vertices,
            self.vertex_bytes.len(),
            wgpu::BufferUsages::VERTEX,
        );
        grow(
            &mut self.indices,
            self.index_bytes.len(),
            wgpu::BufferUsages::INDEX,
        );
        // Vertices are 20 bytes and indices 4: both totals are multiples of 4, as wgpu asks.
        if !self.vertex_bytes.is_empty() {
            queue.write_buffer(&self.vertices, 0, &self.vertex_bytes);
            queue.write_buffer(&self.indices, 0, &self.index_bytes);
        }
        let mut pass = super::gpu::color_pass(encoder, "cdpr egui", view, load);
        pass.set_bind_group(0, &self.locals_bind_group, &[]);
        let mut blending = None;
        for d in &self.draws {
            let Some(texture) = textures.texture(&d.texture) else {
                continue;
            };
            if blending != Some(d.blend) {
                pass.set_pipeline(if d.blend {
                    &self.pipeline
                } else {
                    &self.opaque_pipeline
                });
                blending = Some(d.blend);
            }
            let [x, y, w, h] = d.scissor;
            pass.set_scissor_rect(x, y, w, h);
            pass.set_bind_group(1, &texture.bind_group, &[]);
            pass.set_vertex_buffer(0, self.vertices.slice(d.vertices..));
            let i1 = d.indices + 4 * u64::from(d.count);
            pass.set_index_buffer(self.indices.slice(d.indices..i1), wgpu::IndexFormat::Uint32);
            pass.draw_indexed(0..d.count, 0, 0..1);
        }
    }
}

/// One draw call: a mesh's vertices (byte offset), some of its indices, a scissor rectangle.
struct Draw {
    texture: egui::TextureId,
    blend: bool,
    vertices: u64,
    indices: u64,
    count: u32,
    scissor: [u32; 4],
}

/// Appends the indices of the triangles of `mesh` whose bounding box (points) comes within a
/// pixel of the pixel rectangle `area`.
fn push_meeting(out: &mut Vec<u8>, mesh: &egui::Mesh, area: [u32; 4], pixels_per_point: f32) {
    let to_points = |v: u32| v as f32 / pixels_per_point;
    let margin = 1.0 / pixels_per_point;
    let (x0, y0) = (to_points(area[0]) - margin, to_points(area[1]) - margin);
    let (x1, y1) = (
        to_points(area[0] + area[2]) + margin,
        to_points(area[1] + area[3]) + margin,
    );
    for t in mesh.indices.chunks_exact(3) {
        let p = |k: usize| mesh.vertices.get(t[k] as usize).map(|v| v.pos);
        let (Some(a), Some(b), Some(c)) = (p(0), p(1), p(2)) else {
            continue;
        };
        let meets = a.x.min(b.x).min(c.x) <= x1
            && a.x.max(b.x).max(c.x) >= x0
            && a.y.min(b.y).min(c.y) <= y1
            && a.y.max(b.y).max(c.y) >= y0;
        if meets {
            out.extend_from_slice(bytemuck::cast_slice(t));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn outside_a_hole_covers_the_rest_of_the_rectangle_once() {
        // Every pixel of a 12 x 10 area: in `r` and not in the hole exactly once among the parts,
        // else in none; for holes inside, across, beside, around and away from `r`.
        let r = [2, 1, 7, 6];
        let inside = |p: [u32; 4], x: u32, y: u32| {
            x >= p[0] && x < p[0] + p[2] && y >= p[1] && y < p[1] + p[3]
        };
        for hole in [
            [4, 3, 2, 2],
            [0, 2, 20, 2],
            [5, 0, 1, 20],
            [0, 0, 20, 20],
            [9, 1, 3, 3],
            [10, 8, 1, 1],
            [0, 0, 0, 0],
            [3, 2, 6, 5],
        ] {
            let parts: Vec<_> = outside(r, hole).collect();
            assert!(parts.len() <= 4, "{parts:?}");
            for x in 0..12 {
                for y in 0..10 {
                    let n = parts.iter().filter(|p| inside(**p, x, y)).count();
                    let want = usize::from(inside(r, x, y) && !inside(hole, x, y));
                    assert_eq!(n, want, "pixel ({x}, {y}), hole {hole:?}: {parts:?}");
                }
            }
        }
        assert_eq!(outside(r, [0, 0, 0, 0]).collect::<Vec<_>>(), vec![r]);
    }

    #[test]
    fn outside_several_holes_covers_the_rest_once() {
        // Pixels of `r` in no hole: in exactly one part; every other pixel in none. Holes that
        // overlap each other, nest, cut `r` in two, or miss it.
        let r = [1, 1, 10, 8];
        let inside = |p: [u32; 4], x: u32, y: u32| {
            x >= p[0] && x < p[0] + p[2] && y >= p[1] && y < p[1] + p[3]
        };
        let sets: [&[[u32; 4]]; 5] = [
            &[],
            &[[2, 2, 3, 3], [4, 4, 3, 3]],
            &[[0, 4, 20, 1], [5, 0, 1, 20]],
            &[[3, 3, 5, 4], [4, 4, 1, 1], [30, 30, 2, 2]],
            &[[0, 0, 6, 20], [6, 0, 20, 20]],
        ];
        for holes in sets {
            let mut parts = vec![[99, 99, 1, 1]];
            outside_all(
                r,
                holes.iter().copied(),
                &mut parts,
                &mut vec![[5, 5, 5, 5]],
            );
            // What was in `out` before stays.
            assert_eq!(parts[0], [99, 99, 1, 1]);
            let parts = &parts[1..];
            for x in 0..14 {
                for y in 0..12 {
                    let n = parts.iter().filter(|p| inside(**p, x, y)).count();
                    let want =
                        usize::from(inside(r, x, y) && !holes.iter().any(|h| inside(*h, x, y)));
                    assert_eq!(n, want, "pixel ({x}, {y}), holes {holes:?}: {parts:?}");
                }
            }
        }
    }

    #[test]
    fn scissor_rounds_to_pixels_and_stays_in_the_target() {
        let r = |x0, y0, x1, y1| egui::Rect::from_min_max(egui::pos2(x0, y0), egui::pos2(x1, y1));
        assert_eq!(
            scissor(r(10.2, 5.0, 20.6, 9.0), 2.0, [100, 100]),
            [20, 10, 21, 8]
        );
        // Beyond the target: cut at its edges; inverted or outside: empty.
        assert_eq!(
            scissor(r(-5.0, -5.0, 500.0, 60.0), 1.0, [100, 50]),
            [0, 0, 100, 50]
        );
        assert_eq!(
            scissor(r(30.0, 10.0, 20.0, 40.0), 1.0, [100, 50]),
            [30, 10, 0, 30]
        );
        assert_eq!(scissor(r(120.0, 10.0, 130.0, 20.0), 1.0, [100, 50])[2], 0);
    }
}
