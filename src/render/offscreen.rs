//! Offscreen pictures: draw a scene (and its egui overlay) into a texture and read it back.
//!
//! [`Offscreen`] owns a headless [`Gpu`], a [`Renderer`] and an egui-wgpu renderer
//! (`RendererOptions::PREDICTABLE`: no MSAA, no dithering), all for an `Rgba8UnormSrgb` target. A
//! frame is the renderer's pass (4× MSAA resolved into the target) then, optionally, the overlay pass
//! drawn by a fresh egui context each time (so a picture never depends on earlier ones; a test
//! renders another picture in between and checks the pixels are the same). The target
//! is copied into a buffer with rows padded to 256 bytes, mapped, and unpadded into an
//! `image::RgbaImage`. [`write_png_atomic`] writes a PNG to a temporary file beside the destination
//! and renames it, so a failed write never leaves half a picture.

use std::path::Path;

use image::RgbaImage;

use super::camera::{Camera, ViewPreset};
use super::gpu::{texture_2d, Gpu, Readback};
use super::layout::OverlayLayout;
use super::overlay::{overlay_ui, paint_egui};
use super::renderer::Antialiasing;
use super::renderer::Renderer;
use super::scene::{Layers, Scene, SceneStyle};
use super::RenderError;
use crate::core::Assessment;

/// The offscreen colour format (sRGB bytes, as PNG wants them).
pub const FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;

/// Largest width or height of a snapshot, pixels (less where the adapter allows less).
pub const MAX_SNAPSHOT_SIDE: u32 = 8192;
/// Largest snapshot, pixels: 8192 × 4096.
pub const MAX_SNAPSHOT_PIXELS: u64 = 8192 * 4096;
/// Memory one pixel takes while a snapshot is made: 4× MSAA colour and depth (32 B), the resolved
/// target, the readback buffer, the image and the PNG (about 16 B).
pub const BYTES_PER_PIXEL: u64 = 48;

/// Where the camera looks from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SnapshotView {
    /// A preset direction, distance fitted to the scene.
    Preset(ViewPreset),
    /// Azimuth and elevation (degrees) and distance (m) around the scene's centre.
    Orbit {
        /// Degrees about z from +x.
        azimuth_deg: f32,
        /// Degrees above the floor plane.
        elevation_deg: f32,
        /// Metres from the centre.
        distance: f32,
    },
}

impl SnapshotView {
    /// The camera for `scene` in a viewport of `aspect`.
    pub fn camera(&self, scene: &Scene, aspect: f32) -> Camera {
        let (lo, hi) = scene.bounds;
        match *self {
            SnapshotView::Preset(p) => Camera::framing(p, lo, hi, aspect),
            SnapshotView::Orbit {
                azimuth_deg,
                elevation_deg,
                distance,
            } => Camera {
                target: 0.5 * (lo + hi),
                azimuth_deg,
                elevation_deg: elevation_deg
                    .clamp(-Camera::MAX_ELEVATION_DEG, Camera::MAX_ELEVATION_DEG),
                distance,
                ..Camera::default()
            },
        }
    }
}

/// Everything one snapshot needs: the core's state and how to picture it.
#[derive(Debug, Clone, Copy)]
pub struct SnapshotRequest<'a> {
    /// What the core made of the state ([`crate::core::assess()`]).
    pub assessment: &'a Assessment,
    /// The optional layers (workspace points, grasp arrows, sweep marks).
    pub layers: Layers<'a>,
    /// Colour range and what to hide.
    pub style: SceneStyle,
    /// The camera.
    pub view: SnapshotView,
    /// Width and height, pixels.
    pub size: [u32; 2],
    /// Draw the egui legend on top.
    pub overlay: bool,
}

/// A headless device with the 3D and the egui renderers, for pictures without a window.
pub struct Offscreen {
    gpu: Gpu,
    renderer: Renderer,
    egui: egui_wgpu::Renderer,
}

impl Offscreen {
    /// Finds an adapter and sets up the renderers.
    pub fn new() -> Result<Self, RenderError> {
        Ok(Self::with_gpu(Gpu::headless()?))
    }

    /// Sets up the renderers on `gpu` (4× MSAA, the snapshots' quality).
    pub fn with_gpu(gpu: Gpu) -> Self {
        Self::with_antialiasing(gpu, Antialiasing::Msaa4)
    }

    /// Sets up the renderers on `gpu`, the 3D picture smoothed with `antialiasing` (tests compare
    /// the window's FXAA path with the snapshots' MSAA this way).
    pub fn with_antialiasing(gpu: Gpu, antialiasing: Antialiasing) -> Self {
        let renderer = Renderer::new(&gpu.device, FORMAT, antialiasing);
        let egui =
            egui_wgpu::Renderer::new(&gpu.device, FORMAT, egui_wgpu::RendererOptions::PREDICTABLE);
        Self {
            gpu,
            renderer,
            egui,
        }
    }

    /// The GPU context.
    pub fn gpu(&self) -> &Gpu {
        &self.gpu
    }

    /// An error unless `size` is drawable on this device.
    pub fn check_size(&self, size: [u32; 2]) -> Result<(), RenderError> {
        let [w, h] = size;
        if w == 0 || h == 0 {
            return Err(RenderError::ZeroSize(w, h));
        }
        let max = self.gpu.max_texture_size().min(MAX_SNAPSHOT_SIDE);
        if w > max || h > max {
            return Err(RenderError::TooLarge { w, h, max });
        }
        let pixels = u64::from(w) * u64::from(h);
        let readback = u64::from(w * 4).next_multiple_of(256) * u64::from(h);
        if pixels > MAX_SNAPSHOT_PIXELS || readback > self.gpu.device.limits().max_buffer_size {
            return Err(RenderError::Scene(format!(
                "the picture size {w}x{h} ({:.1} Mpx) needs about {} of memory; at most {:.1} Mpx (e.g. 8192x4096) on this device",
                pixels as f64 / 1e6,
                crate::core::limits::human_bytes(u128::from(pixels) * u128::from(BYTES_PER_PIXEL)),
                (MAX_SNAPSHOT_PIXELS.min(self.gpu.device.limits().max_buffer_size / 4)) as f64 / 1e6
            )));
        }
        Ok(())
    }

    /// Builds the scene of `request`, renders it and reads it back.
    pub fn snapshot(&mut self, request: &SnapshotRequest<'_>) -> Result<RgbaImage, RenderError> {
        self.check_size(request.size)?;
        let scene = Scene::build(request.assessment, &request.layers, &request.style)?;
        let camera = request
            .view
            .camera(&scene, request.size[0] as f32 / request.size[1] as f32);
        self.render(&scene, &camera, request.size, request.overlay)
    }

    /// Renders `scene` from `camera` at `size` pixels, with the egui legend when `overlay`.
    pub fn render(
        &mut self,
        scene: &Scene,
        camera: &Camera,
        size: [u32; 2],
        overlay: bool,
    ) -> Result<RgbaImage, RenderError> {
        self.check_size(size)?;
        let [w, h] = size;
        let device = &self.gpu.device;
        let queue = &self.gpu.queue;
        // Device errors (out of memory above all) become an error, not wgpu's panic. Scopes pop
        // in reverse order, also when an early return drops them.
        let out_of_memory = device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let validation = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let internal = device.push_error_scope(wgpu::ErrorFilter::Internal);
        let texture = texture_2d(
            device,
            "cdpr offscreen",
            [w, h],
            FORMAT,
            wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            &[],
        );
        let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("cdpr offscreen"),
        });
        self.renderer
            .draw(device, queue, &mut encoder, &view, size, scene, camera);
        let mut extra = Vec::new();
        if overlay {
            // A fresh context per picture: a reused one grows its font atlas between pictures, which
            // shifts glyph sampling by a hair (the determinism test caught it).
            let ctx = egui::Context::default();
            let rect = egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(w as f32, h as f32));
            let raw = egui::RawInput {
                screen_rect: Some(rect),
                ..Default::default()
            };
            let layout = OverlayLayout::for_viewport(rect);
            let output = ctx.run_pass(raw, |ctx| overlay_ui(ctx, scene, camera, &layout, &[]));
            let mut delta = output.textures_delta;
            let jobs = ctx.tessellate(output.shapes, output.pixels_per_point);
            for (id, deltas) in delta.set.drain() {
                for d in &deltas {
                    self.egui.update_texture(device, queue, id, d);
                }
            }
            let screen = egui_wgpu::ScreenDescriptor {
                size_in_pixels: [w, h],
                pixels_per_point: output.pixels_per_point,
            };
            extra = paint_egui(
                &mut self.egui,
                device,
                queue,
                &mut encoder,
                &view,
                wgpu::LoadOp::Load,
                &jobs,
                &screen,
            );
            for id in delta.free.drain() {
                self.egui.free_texture(&id);
            }
        }
        let readback = Readback::record(device, &mut encoder, &texture);
        extra.push(encoder.finish());
        queue.submit(extra);
        let errors = [
            pollster::block_on(internal.pop()),
            pollster::block_on(validation.pop()),
            pollster::block_on(out_of_memory.pop()),
        ];
        if let Some(e) = errors.into_iter().flatten().next() {
            let first = e.to_string();
            let first = first.lines().next().unwrap_or("device error").to_string();
            return Err(RenderError::Device(format!(
                "rendering {w}x{h} failed: {first}"
            )));
        }
        let pixels = readback.read(device)?;
        RgbaImage::from_raw(w, h, pixels)
            .ok_or_else(|| RenderError::Readback("wrong pixel count".into()))
    }
}

/// The image as PNG bytes.
pub fn encode_png(image: &RgbaImage) -> Result<Vec<u8>, RenderError> {
    let mut out = Vec::new();
    image
        .write_to(&mut std::io::Cursor::new(&mut out), image::ImageFormat::Png)
        .map_err(RenderError::Encode)?;
    Ok(out)
}

/// Writes `image` as a PNG to `path`: first to a temporary file in the same directory, then renamed
/// over `path`, so readers never see a partial file.
pub fn write_png_atomic(path: &Path, image: &RgbaImage) -> Result<(), RenderError> {
    let bytes = encode_png(image)?;
    // A symbolic link is written through; the temporary is removed on any failure or signal.
    Ok(crate::atomic_file::write_atomic(path, &bytes)?)
}
