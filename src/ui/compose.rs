//! The window's picture on a CPU rasteriser: egui and the 3D view composed in a canvas kept
//! between frames, painted only where something changed.
//!
//! A CPU rasteriser pays for every pixel it shades, so [`Compositor`] shades as few as it can.
//! [`Compositor::prepare`] compares this frame's egui shapes with the last frame's
//! ([`Damage`]) and adds the 3D view's rectangle when its picture was drawn again;
//! [`Compositor::paint`] then copies the host's picture into those rectangles of the canvas (a
//! copy, not a shaded pixel: [`ViewHost::copy_into`]), paints egui in them with the window's
//! lean painter (each rectangle reset to the background first, but not where the picture or an
//! opaque rectangle such as a panel's fill will cover it; the picture's own mesh skipped,
//! what lies under it kept out of it: [`ViewPicture::InTarget`]), and copies the whole canvas into
//! the target (a window surface, whose textures come back with older contents). Outside the
//! damage the canvas already holds what painting would give. When the picture cannot be copied
//! (drawn at a reduced drag scale, which egui must stretch) egui paints it as an image in the
//! same rectangles. The window ([`crate::app`]), the `ui` bench and the tests use this one path.

use egui::epaint::{ClippedPrimitive, ClippedShape};

use crate::render::egui_damage::{self, Damage};
use crate::render::egui_paint::{EguiPainter, Repaint, ViewPicture};
use crate::render::pixel_rects::{self, intersect};
use crate::render::renderer::PictureChange;

use super::host::ViewHost;

/// Where nothing is painted (before the first picture, a gap between panels).
pub const BACKGROUND: egui::Color32 = egui::Color32::from_rgb(26, 26, 31);

/// Opaque rectangles smaller than this (pixels) are not worth cutting out of the damage's reset.
const COVERED_MIN_PX: u64 = 4096;
/// At most this many opaque rectangles, the largest, are cut out of the reset (each cut splits
/// a rectangle in up to four).
const COVERED_MAX: usize = 6;

/// The canvas, the last frame's shapes and the painter.
pub struct Compositor {
    painter: EguiPainter,
    format: wgpu::TextureFormat,
    canvas: Option<(wgpu::Texture, wgpu::TextureView)>,
    damage: Damage,
    /// This frame's rectangles to paint, pixels (from [`Compositor::prepare`]).
    rects: Vec<[u32; 4]>,
    /// The 3D view's first pixel this frame.
    view_origin: Option<[u32; 2]>,
    /// The pixels egui's image of the view covers this frame (x, y, width, height).
    view_rect: Option<[u32; 4]>,
    /// Pixels this frame's opaque rectangles cover whole (the panels' fills): not reset.
    covered: Vec<[u32; 4]>,
}

/// Whether `delta` changes texels that shapes already painted may show: a whole texture set or
/// freed. New glyphs added to egui's font atlas (a partial set of the font texture, in space no
/// glyph used) change nothing painted: the shapes that use them are new shapes, which the
/// comparison of shapes finds.
pub fn changes_texels(delta: &egui::TexturesDelta) -> bool {
    !delta.free.is_empty()
        || delta
            .set
            .iter()
            .any(|(id, d)| *id != egui::TextureId::default() || d.iter().any(|u| u.pos.is_none()))
}

/// What changed in the 3D view's picture this frame, for [`Compositor::prepare`]: everything when
/// egui shows another texture for it (`new_texture`), nothing when `host` did not draw it again
/// (`drew`), else where `host`'s new picture differs from its last ([`ViewHost::change`]).
pub fn picture_change(host: &ViewHost, drew: bool, new_texture: bool) -> PictureChange<'_> {
    match (new_texture, drew) {
        (true, _) => PictureChange::Everything,
        (false, true) => host.change(),
        (false, false) => PictureChange::NOTHING,
    }
}

/// The first pixel whose centre is at or after `v` points: where egui's image of the view starts.
fn first_pixel(v: f32, pixels_per_point: f32) -> u32 {
    (v * pixels_per_point - 0.5).ceil().max(0.0) as u32
}

impl Compositor {
    /// A compositor for targets of `format` (non-sRGB, as egui prefers).
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat) -> Self {
        Self {
            painter: EguiPainter::new(device, format),
            format,
            canvas: None,
            damage: Damage::default(),
            rects: Vec::new(),
            view_origin: None,
            view_rect: None,
            covered: Vec::new(),
        }
    }

    /// Works out what this frame must paint in a `size` target at `pixels_per_point`: where
    /// `shapes` differ from the last frame's (everything when `new_texels`: egui's textures
    /// changed what painted shapes show, [`changes_texels`]), and where the 3D view's `picture`
    /// changed ([`ViewHost::change`], its pixels placed at the first pixel of the view's
    /// rectangle `viewport`, points; everything when its texture is another). Call before egui
    /// tessellates the shapes.
    #[allow(clippy::too_many_arguments)]
    pub fn prepare(
        &mut self,
        device: &wgpu::Device,
        shapes: &[ClippedShape],
        pixels_per_point: f32,
        size: [u32; 2],
        new_texels: bool,
        viewport: Option<egui::Rect>,
        picture: PictureChange<'_>,
    ) {
        let fits = |(t, _): &(wgpu::Texture, wgpu::TextureView)| {
            t.width() == size[0] && t.height() == size[1]
        };
        if !self.canvas.as_ref().is_some_and(fits) {
            let texture = crate::render::gpu::texture_2d(
                device,
                "cdpr window canvas",
                [size[0].max(1), size[1].max(1)],
                self.format,
                wgpu::TextureUsages::RENDER_ATTACHMENT
                    | wgpu::TextureUsages::COPY_SRC
                    | wgpu::TextureUsages::COPY_DST,
                &[],
            );
            let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
            self.canvas = Some((texture, view));
            self.damage.reset();
        }
        self.rects = self
            .damage
            .update(shapes, pixels_per_point, size, new_texels);
        let px = |v| first_pixel(v, pixels_per_point);
        self.view_origin = viewport.map(|r| [px(r.min.x), px(r.min.y)]);
        self.view_rect = viewport.and_then(|r| {
            let (x0, y0) = (px(r.min.x), px(r.min.y));
            let (x1, y1) = (px(r.max.x).min(size[0]), px(r.max.y).min(size[1]));
            (x1 > x0 && y1 > y0).then_some([x0, y0, x1 - x0, y1 - y0])
        });
        if let (Some(view), Some(o)) = (self.view_rect, self.view_origin) {
            match picture {
                PictureChange::Everything => pixel_rects::add(&mut self.rects, view),
                // The picture's pixels, placed where its first pixel is.
                PictureChange::Within(changed) => {
                    for &[x, y, w, h] in changed {
                        if let Some(r) = intersect([x + o[0], y + o[1], w, h], view) {
                            pixel_rects::add_apart(&mut self.rects, r);
                        }
                    }
                }
            }
        }
        self.covered.clear();
        // Only a frame that paints needs them (most frames during a drag's pauses paint nothing).
        if !self.rects.is_empty() {
            self.covered.extend(
                egui_damage::opaque_interiors(shapes, pixels_per_point, size, COVERED_MIN_PX)
                    .into_iter()
                    .take(COVERED_MAX)
                    .map(|(_, r)| r),
            );
        }
    }

    /// Keeps of `shapes` those that can touch a pixel this frame paints
    /// ([`egui_damage::retain_touching`]), so that egui tessellates only those: call after
    /// [`Compositor::prepare`].
    pub fn retain_painted(&self, shapes: &mut Vec<ClippedShape>, pixels_per_point: f32) {
        let size = self
            .canvas
            .as_ref()
            .map_or([0, 0], |(t, _)| [t.width(), t.height()]);
        egui_damage::retain_touching(shapes, &self.rects, pixels_per_point, size);
    }

    /// Forgets what the canvas holds (the frame prepared was not painted): the next frame paints
    /// everything.
    pub fn forget(&mut self) {
        self.damage.reset();
    }

    /// The rectangles this frame paints (pixels: x, y, width, height), from
    /// [`Compositor::prepare`].
    pub fn damage(&self) -> &[[u32; 4]] {
        &self.rects
    }

    /// Records this frame into the canvas: the picture of `host` (shown as `picture`, egui's id
    /// for it) and egui's `jobs`, painted with `textures` (egui-wgpu's renderer, this frame's
    /// texture deltas applied) where [`Compositor::prepare`] found changes; then the whole
    /// canvas copied into `target` when there is one (a texture of this compositor's format with
    /// `COPY_DST`, the size given to [`Compositor::prepare`]: a window surface's). Without a
    /// target the caller shows the canvas's damage itself ([`Compositor::canvas`]).
    #[allow(clippy::too_many_arguments)]
    pub fn paint(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        textures: &egui_wgpu::Renderer,
        host: &ViewHost,
        picture: Option<egui::TextureId>,
        jobs: &[ClippedPrimitive],
        pixels_per_point: f32,
        target: Option<&wgpu::Texture>,
    ) {
        let Some((canvas, view)) = &self.canvas else {
            return;
        };
        // The picture where egui's image of it would be (a picture a pixel larger than that,
        // from rounding, is cut to it).
        let placed = match (self.view_origin, self.view_rect) {
            (Some(o), Some(view)) => host.placement(canvas, o).and_then(|p| {
                for r in self.rects.iter().filter_map(|&r| intersect(r, view)) {
                    host.copy_into(encoder, canvas, o, r);
                }
                intersect(p, view)
            }),
            _ => None,
        };
        let picture = picture
            .map(|id| placed.map_or(ViewPicture::Painted(id), |px| ViewPicture::InTarget(id, px)));
        let size = [canvas.width(), canvas.height()];
        self.painter.paint(
            device,
            queue,
            encoder,
            textures,
            view,
            wgpu::LoadOp::Load,
            jobs,
            size,
            pixels_per_point,
            picture,
            Some(Repaint {
                rects: &self.rects,
                background: BACKGROUND,
                covered: &self.covered,
            }),
        );
        if let Some(target) = target {
            encoder.copy_texture_to_texture(
                canvas.as_image_copy(),
                target.as_image_copy(),
                wgpu::Extent3d {
                    width: size[0].min(target.width()),
                    height: size[1].min(target.height()),
                    depth_or_array_layers: 1,
                },
            );
        }
    }

    /// The canvas: the whole window as painted so far (after [`Compositor::prepare`] made it).
    pub fn canvas(&self) -> Option<&wgpu::Texture> {
        self.canvas.as_ref().map(|(t, _)| t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_view_starts_at_the_first_pixel_whose_centre_is_inside_it() {
        assert_eq!(first_pixel(370.0, 1.0), 370);
        // 370.5 .. : pixel 370's centre (370.5) is inside.
        assert_eq!(first_pixel(370.5, 1.0), 370);
        assert_eq!(first_pixel(370.6, 1.0), 371);
        assert_eq!(first_pixel(100.0, 1.5), 150);
        assert_eq!(first_pixel(0.0, 2.0), 0);
    }
}
