//! The one host of the 3D view: draws the state's scene into a texture that egui shows.
//!
//! The window ([`crate::app`]), the kittest tests and the benches all use [`ViewHost`]: after the
//! egui pass of [`super::viewer_ui`] (which recorded the view's rectangle and brought the scene up
//! to date), [`ViewHost::draw`] renders [`ViewerState::scene`] from [`ViewerState::camera`] with
//! its [`Renderer`] into a texture the size of the view in pixels, registered with the
//! host's `egui_wgpu::Renderer` as a native texture that [`super::view3d`] paints. egui blends in
//! gamma space and must read sRGB-encoded bytes as they are, so it samples the texture through a
//! plain (non-sRGB) view, with nearest filtering: the texture has the view's size in pixels, so
//! each pixel is one texel (and a CPU rasteriser does not filter 0.6 million texels a frame for
//! nothing). With 4× MSAA the texture is sRGB and the renderer writes through an sRGB view (the
//! resolve averages linear colours); with FXAA it is a plain texture that the post pass fills
//! with encoded bytes directly (an sRGB target would make it decode and the store encode again,
//! per pixel, for nothing).
//!
//! The texture is made once per size, and the 3D pass runs only when its inputs changed: the
//! scene ([`ViewerState::scene_generation`]), the camera or the size. Otherwise the last picture
//! is shown again at no cost, which is what keeps a software rasteriser responsive while the
//! user only works in the panel.
//!
//! With an interactive scale below 1 ([`ViewHost::set_interactive_scale`]; the window sets one on
//! a CPU rasteriser) the picture is drawn at that fraction of the view's pixels along each side
//! while a pointer drag in the view is in progress or the timeline plays
//! ([`super::state::ViewState::interacting`]), and
//! egui stretches it over the view with linear filtering: a softer picture during the drag at a
//! quarter of the 3D pass's pixel work, and the full-resolution picture again in the frame the
//! drag ends (the size is part of what the texture shows, so it is drawn again then).

use crate::render::offscreen::FORMAT;
use crate::render::renderer::{Antialiasing, PictureChange};
use crate::render::{Camera, Renderer};

use super::state::ViewerState;

/// What the texture shows: the scene generation, the camera, the size it was drawn at and
/// whether the edge filter ran.
type Drawn = (u64, Camera, [u32; 2], bool);

struct ViewTexture {
    texture: wgpu::Texture,
    view: wgpu::TextureView,
    size: [u32; 2],
    filter: wgpu::FilterMode,
    id: egui::TextureId,
}

/// The picture's format in the family of `format`: sRGB with MSAA, its plain twin with FXAA (see
/// the module's notes).
fn texture_format(antialiasing: Antialiasing, format: wgpu::TextureFormat) -> wgpu::TextureFormat {
    match antialiasing {
        Antialiasing::Msaa4 => format.add_srgb_suffix(),
        Antialiasing::Fxaa => format.remove_srgb_suffix(),
    }
}

/// The 3D view's renderer and texture.
pub struct ViewHost {
    renderer: Renderer,
    texture: Option<ViewTexture>,
    drawn: Option<Drawn>,
    /// Fraction of the view's pixels (per side) drawn during a drag in the view.
    interactive_scale: f32,
    /// During a drag in the view the one-sample path's edge filter is skipped.
    interactive_unfiltered: bool,
    /// The texture was made since the last picture (it holds none).
    fresh: bool,
    /// The last picture changed every pixel the window shows of it: drawn into a new texture, or
    /// at a reduced scale (egui stretches it, so its pixels are not the window's).
    changed_whole: bool,
}

impl ViewHost {
    /// A host drawing with `antialiasing` on `device`, into RGBA textures (what egui-wgpu and
    /// the snapshots use).
    pub fn new(device: &wgpu::Device, antialiasing: Antialiasing) -> Self {
        Self::for_target(device, antialiasing, FORMAT)
    }

    /// A host whose picture is in the family of `format` (its sRGB or plain twin), so that it can
    /// be copied into a target of that format ([`ViewHost::copy_into`]): the window passes its
    /// surface's format.
    pub fn for_target(
        device: &wgpu::Device,
        antialiasing: Antialiasing,
        format: wgpu::TextureFormat,
    ) -> Self {
        Self {
            renderer: Renderer::new(device, texture_format(antialiasing, format), antialiasing),
            texture: None,
            drawn: None,
            interactive_scale: 1.0,
            interactive_unfiltered: false,
            fresh: true,
            changed_whole: true,
        }
    }

    /// Skips the one-sample path's edge filter (FXAA) while a pointer drag in the view is in
    /// progress: the scene pass writes the picture directly, with hard edges, in well under half
    /// the time at full size on a CPU rasteriser. The frame the drag ends draws it filtered again.
    /// No effect with MSAA.
    pub fn set_interactive_unfiltered(&mut self, unfiltered: bool) {
        self.interactive_unfiltered = unfiltered;
    }

    /// Whether drags are drawn without the edge filter.
    pub fn interactive_unfiltered(&self) -> bool {
        self.interactive_unfiltered && self.renderer.antialiasing() == Antialiasing::Fxaa
    }

    /// Draws the picture at `scale` (clamped to 0.25 … 1) of the view's pixels along each side
    /// while a pointer drag in the view is in progress; 1 (the default) keeps full resolution.
    pub fn set_interactive_scale(&mut self, scale: f32) {
        self.interactive_scale = if scale.is_finite() {
            scale.clamp(0.25, 1.0)
        } else {
            1.0
        };
    }

    /// The interactive scale set.
    pub fn interactive_scale(&self) -> f32 {
        self.interactive_scale
    }

    /// How the 3D view is anti-aliased.
    pub fn antialiasing(&self) -> Antialiasing {
        self.renderer.antialiasing()
    }

    /// Whether the last picture drawn took its background and floor from the renderer's backdrop
    /// (a CPU rasteriser's frames while the camera holds still).
    pub fn used_backdrop(&self) -> bool {
        self.renderer.used_backdrop()
    }

    /// The texture itself, once made: for tests that read it back (the `testing` feature, which
    /// `cargo test` turns on).
    #[cfg(feature = "testing")]
    pub fn texture(&self) -> Option<&wgpu::Texture> {
        self.texture.as_ref().map(|t| &t.texture)
    }

    /// Records the 3D pass for `state` at `pixels_per_point` into `encoder`, if the scene, the
    /// camera or the view's size changed since the last one, and points `state.view.texture` at
    /// the picture. Returns true when it recorded a pass (submit `encoder` then); false when the
    /// last picture still holds (or there is no view or scene yet).
    pub fn draw(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        egui_renderer: &mut egui_wgpu::Renderer,
        state: &mut ViewerState,
        pixels_per_point: f32,
    ) -> bool {
        let (Some(rect), Some(scene)) = (state.view.viewport, state.scene.as_ref()) else {
            return false;
        };
        let max = device.limits().max_texture_dimension_2d;
        let scale = if state.view.interacting {
            pixels_per_point * self.interactive_scale
        } else {
            pixels_per_point
        };
        let px = [
            ((rect.width() * scale).round() as u32).clamp(1, max),
            ((rect.height() * scale).round() as u32).clamp(1, max),
        ];
        // One texel per pixel at full resolution; a reduced picture is filtered when stretched.
        let filter = if scale < pixels_per_point {
            wgpu::FilterMode::Linear
        } else {
            wgpu::FilterMode::Nearest
        };
        let smooth = !(state.view.interacting && self.interactive_unfiltered());
        let key = (state.scene_generation, state.camera, px, smooth);
        let id = self.ensure_texture(device, egui_renderer, px, filter);
        state.view.texture = Some(id);
        if self.drawn == Some(key) {
            return false;
        }
        let Some(t) = &self.texture else {
            return false;
        };
        // The camera's aspect comes from the size, the same as the UI's picking.
        self.renderer.draw_filtered(
            device,
            queue,
            encoder,
            &t.view,
            px,
            scene,
            &state.camera,
            smooth,
        );
        self.drawn = Some(key);
        self.changed_whole = self.fresh || scale < pixels_per_point;
        self.fresh = false;
        true
    }

    /// Where the picture the last [`ViewHost::draw`] drew may differ from the one the texture
    /// held before (pixels of the picture, which are the window's when the picture is copied into
    /// it: [`ViewHost::placement`]); everything after a new texture or at a reduced drag scale.
    /// The window repaints only those pixels of the view ([`super::compose::Compositor::prepare`]).
    pub fn change(&self) -> PictureChange<'_> {
        if self.changed_whole {
            PictureChange::Everything
        } else {
            self.renderer.change()
        }
    }

    /// Where the picture goes in `target` with its top-left corner at pixel `origin` (x, y,
    /// width, height: cut at the target's edges), when it can be copied there: it has the view's
    /// full size (one texel per pixel; a picture drawn at a reduced drag scale must be stretched
    /// by egui instead), and `target` is of this host's format family (see
    /// [`ViewHost::for_target`]) and was made with `COPY_DST`. `None` otherwise. The window copies
    /// the picture into its canvas this way ([`ViewHost::copy_into`]) instead of painting it as an
    /// egui image, which a CPU rasteriser would shade pixel by pixel.
    pub fn placement(&self, target: &wgpu::Texture, origin: [u32; 2]) -> Option<[u32; 4]> {
        let t = self.texture.as_ref()?;
        let compatible = target.format().remove_srgb_suffix()
            == t.texture.format().remove_srgb_suffix()
            && target.usage().contains(wgpu::TextureUsages::COPY_DST);
        if !compatible || t.filter != wgpu::FilterMode::Nearest {
            return None;
        }
        let w = t.size[0].min(target.width().saturating_sub(origin[0]));
        let h = t.size[1].min(target.height().saturating_sub(origin[1]));
        (w > 0 && h > 0).then_some([origin[0], origin[1], w, h])
    }

    /// Records a copy of the part of the picture that falls in `region` (target pixels: x, y,
    /// width, height) into `target`, placed as [`ViewHost::placement`] says. Returns whether it
    /// recorded one (not when the picture cannot be copied there or misses `region`).
    pub fn copy_into(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        target: &wgpu::Texture,
        origin: [u32; 2],
        region: [u32; 4],
    ) -> bool {
        let (Some(t), Some(at)) = (&self.texture, self.placement(target, origin)) else {
            return false;
        };
        let x0 = at[0].max(region[0]);
        let y0 = at[1].max(region[1]);
        let x1 = (at[0] + at[2]).min(region[0] + region[2]);
        let y1 = (at[1] + at[3]).min(region[1] + region[3]);
        if x1 <= x0 || y1 <= y0 {
            return false;
        }
        let corner = |x: u32, y: u32| wgpu::Origin3d { x, y, z: 0 };
        encoder.copy_texture_to_texture(
            wgpu::TexelCopyTextureInfo {
                texture: &t.texture,
                mip_level: 0,
                origin: corner(x0 - at[0], y0 - at[1]),
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyTextureInfo {
                texture: target,
                mip_level: 0,
                origin: corner(x0, y0),
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::Extent3d {
                width: x1 - x0,
                height: y1 - y0,
                depth_or_array_layers: 1,
            },
        );
        true
    }

    /// The texture for a picture of `size` pixels shown through `filter`, made or remade as
    /// needed; egui's id for it.
    fn ensure_texture(
        &mut self,
        device: &wgpu::Device,
        egui_renderer: &mut egui_wgpu::Renderer,
        size: [u32; 2],
        filter: wgpu::FilterMode,
    ) -> egui::TextureId {
        if let Some(t) = &self.texture {
            if t.size == size && t.filter == filter {
                return t.id;
            }
        }
        let plain = self.renderer.format().remove_srgb_suffix();
        let texture = crate::render::gpu::texture_2d(
            device,
            "cdpr 3D view",
            size,
            self.renderer.format(),
            wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::TEXTURE_BINDING
                | wgpu::TextureUsages::COPY_SRC
                | wgpu::TextureUsages::COPY_DST,
            &[plain],
        );
        let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
        let egui_view = texture.create_view(&wgpu::TextureViewDescriptor {
            format: Some(plain),
            ..wgpu::TextureViewDescriptor::default()
        });
        let id = match self.texture.take() {
            Some(old) => {
                egui_renderer
                    .update_egui_texture_from_wgpu_texture(device, &egui_view, filter, old.id);
                old.id
            }
            None => egui_renderer.register_native_texture(device, &egui_view, filter),
        };
        self.texture = Some(ViewTexture {
            texture,
            view,
            size,
            filter,
            id,
        });
        self.drawn = None;
        self.fresh = true;
        id
    }
}
