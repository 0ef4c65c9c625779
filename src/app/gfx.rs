//! Everything that needs the window: the window, the GPU, how frames reach the window
//! ([`Present`]), the 3D view's host, egui's textures and painter, and on a CPU rasteriser the
//! compositor.
//!
//! [`Gfx::new`] opens the window, picks an adapter that can draw into it, chooses the 3D view's
//! anti-aliasing (4× MSAA on a GPU, the FXAA pass on a CPU rasteriser; `CDPR_VIEW_AA=msaa|fxaa`)
//! and, on a CPU rasteriser, composes the window in a canvas painted where it changed
//! ([`Compositor`]) whose changed rectangles reach the window through the display server's
//! shared memory ([`SharedPresenter`]; wgpu's surface when that cannot start or with
//! `CDPR_VIEW_PRESENT=surface`). On a GPU egui is painted over the surface every frame.

use std::sync::Arc;

use winit::event_loop::ActiveEventLoop;
use winit::window::Window;

use super::present::SharedPresenter;
use super::{window_error, ViewerError};
use crate::render::egui_paint::EguiPainter;
use crate::render::renderer::Antialiasing;
use crate::render::Gpu;
use crate::ui::compose::Compositor;
use crate::ui::ViewHost;

/// The 3D view's scale during a drag in it: full resolution (on a CPU rasteriser the drag skips
/// the edge filter instead, [`ViewHost::set_interactive_unfiltered`], which costs less than a
/// reduced picture filtered and stretched); `CDPR_VIEW_DRAG_SCALE` (0.25 … 1) sets a reduced one.
/// Whether `CDPR_VIEW_PRESENT` (its value, when set) asks for wgpu's surface on a CPU rasteriser:
/// `surface`; `shared` (the default) for the changed rectangles through shared memory. Anything
/// else is said on stderr and the default kept.
fn surface_chosen(value: Option<&str>) -> bool {
    match value.map(str::trim) {
        None | Some("shared") => false,
        Some("surface") => true,
        Some(other) => {
            eprintln!("warning: CDPR_VIEW_PRESENT={other:?} is neither `shared` nor `surface`; using shared");
            false
        }
    }
}

fn drag_scale() -> f32 {
    let default = 1.0;
    let Ok(text) = std::env::var("CDPR_VIEW_DRAG_SCALE") else {
        return default;
    };
    match text.trim().parse::<f32>() {
        Ok(v) if (0.25..=1.0).contains(&v) => v,
        _ => {
            eprintln!(
                "warning: CDPR_VIEW_DRAG_SCALE={text:?} is not a number from 0.25 to 1; using {default}"
            );
            default
        }
    }
}

/// Everything that needs the window.
pub(super) struct Gfx {
    pub(super) window: Arc<Window>,
    pub(super) gpu: Gpu,
    pub(super) present: Present,
    pub(super) host: ViewHost,
    /// egui's textures (the font atlas, the 3D view's texture).
    pub(super) egui_renderer: egui_wgpu::Renderer,
    /// Paints egui's meshes with those textures.
    pub(super) painter: EguiPainter,
    /// On a CPU rasteriser (the surface takes copies): egui and the 3D picture composed in a
    /// canvas, painted where they changed.
    pub(super) compositor: Option<Compositor>,
    pub(super) egui_state: egui_winit::State,
}

/// How frames reach the window.
pub(super) enum Present {
    /// wgpu's surface (on a CPU rasteriser with the compositor's canvas copied into it).
    Surface {
        surface: wgpu::Surface<'static>,
        config: wgpu::SurfaceConfiguration,
    },
    /// On a CPU rasteriser: the rectangles of the compositor's canvas that changed, through the
    /// display server's shared memory ([`super::present`]).
    Shared(SharedPresenter),
}

impl Present {
    /// The window's size, pixels.
    pub(super) fn size(&self) -> [u32; 2] {
        match self {
            Present::Surface { config, .. } => [config.width, config.height],
            Present::Shared(p) => p.size(),
        }
    }

    /// In words, for the frame statistics.
    pub(super) fn name(&self) -> &'static str {
        match self {
            Present::Surface { .. } => "surface",
            Present::Shared(_) => "shared memory, changed rectangles only",
        }
    }
}

impl Gfx {
    pub(super) fn new(event_loop: &ActiveEventLoop, size: [u32; 2]) -> Result<Self, ViewerError> {
        let attrs = Window::default_attributes()
            .with_title("cdpr viewer")
            .with_inner_size(winit::dpi::LogicalSize::new(
                f64::from(size[0]),
                f64::from(size[1]),
            ))
            .with_min_inner_size(winit::dpi::LogicalSize::new(480.0, 320.0));
        let window = Arc::new(event_loop.create_window(attrs).map_err(window_error)?);
        let instance = wgpu::Instance::new(
            wgpu::InstanceDescriptor::new_with_display_handle(Box::new(
                event_loop.owned_display_handle(),
            ))
            .with_env(),
        );
        let surface = instance
            .create_surface(window.clone())
            .map_err(|e| ViewerError::Graphics(format!("cannot create a surface: {e}")))?;
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            compatible_surface: Some(&surface),
            ..Default::default()
        }))
        .map_err(|e| {
            ViewerError::Graphics(format!(
                "no adapter for the window ({e}); {}",
                crate::render::gpu::INSTALL_HINT
            ))
        })?;
        let gpu = Gpu::from_adapter(instance, adapter)
            .map_err(|e| ViewerError::Graphics(e.to_string()))?;
        let size = window.inner_size();
        let caps = surface.get_capabilities(&gpu.adapter);
        // egui blends in gamma space and prefers a non-sRGB framebuffer.
        let format = caps
            .formats
            .iter()
            .copied()
            .find(|f| !f.is_srgb())
            .or_else(|| caps.formats.first().copied())
            .ok_or_else(|| ViewerError::Graphics("the surface offers no format".into()))?;
        let antialiasing = match std::env::var("CDPR_VIEW_AA").as_deref() {
            Ok("msaa") => Antialiasing::Msaa4,
            Ok("fxaa") => Antialiasing::Fxaa,
            _ => Antialiasing::for_adapter(&gpu.adapter.get_info()),
        };
        // The one-sample path (CPU rasterisers) copies the 3D picture into the surface rather than
        // have egui paint it: the surface must take copies.
        let copy_picture = antialiasing == Antialiasing::Fxaa
            && caps.usages.contains(wgpu::TextureUsages::COPY_DST);
        // There, the changed rectangles only, through the display server's shared memory, unless
        // that cannot start or CDPR_VIEW_PRESENT=surface.
        let size_px = [size.width.max(1), size.height.max(1)];
        let shared = if copy_picture
            && !surface_chosen(std::env::var("CDPR_VIEW_PRESENT").ok().as_deref())
        {
            SharedPresenter::new(&window, size_px)
                .inspect_err(|e| {
                    eprintln!("cdpr view: {e}; frames go through the graphics surface")
                })
                .ok()
        } else {
            None
        };
        // The shared image's pixels are BGRA8 in memory.
        let format = if shared.is_some() {
            wgpu::TextureFormat::Bgra8Unorm
        } else {
            format
        };
        let config = wgpu::SurfaceConfiguration {
            usage: if copy_picture {
                wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_DST
            } else {
                wgpu::TextureUsages::RENDER_ATTACHMENT
            },
            format,
            width: size.width.max(1),
            height: size.height.max(1),
            present_mode: wgpu::PresentMode::AutoVsync,
            desired_maximum_frame_latency: 2,
            alpha_mode: caps
                .alpha_modes
                .first()
                .copied()
                .unwrap_or(wgpu::CompositeAlphaMode::Auto),
            view_formats: vec![],
            color_space: wgpu::SurfaceColorSpace::Auto,
        };
        let present = match shared {
            Some(p) => Present::Shared(p),
            None => {
                surface.configure(&gpu.device, &config);
                Present::Surface { surface, config }
            }
        };
        let mut host = if copy_picture {
            ViewHost::for_target(&gpu.device, antialiasing, format)
        } else {
            ViewHost::new(&gpu.device, antialiasing)
        };
        // A reduced drag picture keeps the edge filter (stretched, its steps would show); at full
        // size the drag skips it.
        let scale = drag_scale();
        host.set_interactive_scale(scale);
        host.set_interactive_unfiltered(scale >= 1.0);
        let egui_renderer =
            egui_wgpu::Renderer::new(&gpu.device, format, egui_wgpu::RendererOptions::default());
        let painter = EguiPainter::new(&gpu.device, format);
        let compositor = copy_picture.then(|| Compositor::new(&gpu.device, format));
        let ctx = egui::Context::default();
        ctx.set_visuals(egui::Visuals::dark());
        let egui_state = egui_winit::State::new(
            ctx,
            egui::ViewportId::ROOT,
            &window,
            Some(window.scale_factor() as f32),
            None,
            Some(gpu.max_texture_size() as usize),
        );
        Ok(Self {
            window,
            gpu,
            present,
            host,
            egui_renderer,
            painter,
            compositor,
            egui_state,
        })
    }

    pub(super) fn resize(&mut self, w: u32, h: u32) {
        if w == 0 || h == 0 {
            return;
        }
        match &mut self.present {
            Present::Surface { surface, config } => {
                config.width = w;
                config.height = h;
                surface.configure(&self.gpu.device, config);
            }
            Present::Shared(p) => {
                if let Err(e) = p.resize([w, h]) {
                    eprintln!("warning: {e}");
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::surface_chosen;

    #[test]
    fn the_present_variable_takes_two_words_and_keeps_the_default_otherwise() {
        assert!(!surface_chosen(None));
        assert!(!surface_chosen(Some("shared")));
        assert!(surface_chosen(Some("surface")));
        assert!(surface_chosen(Some(" surface\n")));
        for bad in ["", "Surface", "gpu", "1", "surface,shared"] {
            assert!(!surface_chosen(Some(bad)), "{bad:?}");
        }
    }
}
