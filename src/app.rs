//! The desktop window: winit 0.30 event loop, a wgpu surface, and the egui-winit / egui-wgpu glue
//! around [`crate::ui::viewer_ui`].
//!
//! [`run_viewer`] checks for a display, opens a window and runs the event loop with
//! `ControlFlow::Wait`: nothing is drawn until winit delivers input, a resize, or egui asks for a
//! repaint (after an interaction, or while something animates, via `repaint_delay`). A frame is:
//! egui input → `viewer_ui` (which edits the state and solves it) → the 3D scene rendered by
//! [`Renderer`] (4× MSAA, resolved) into an sRGB texture the size of the 3D view, which egui shows
//! as a native texture → egui painted over the cleared surface → present. The 3D texture and
//! egui's image of it are made in the same encoder, so the picture never lags the panel. Frame
//! times go into [`crate::ui::state::FrameStats`] for the F3 overlay.

use std::sync::Arc;
use std::time::{Duration, Instant};

use winit::application::ApplicationHandler;
use winit::event::{StartCause, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::window::{Window, WindowId};

use crate::render::offscreen::FORMAT;
use crate::render::{Gpu, Renderer};
use crate::ui::{viewer_ui, ViewerState};

/// Why the viewer could not run.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ViewerError {
    /// No X11 or Wayland display to open a window on.
    #[error("no display to open a window on (DISPLAY and WAYLAND_DISPLAY are unset); use `cdpr snapshot --out FILE.png` for a picture without a window")]
    NoDisplay,
    /// winit could not start.
    #[error("cannot open a window: {0}; use `cdpr snapshot --out FILE.png` for a picture without a window")]
    Window(String),
    /// No adapter, device or surface.
    #[error("graphics: {0}")]
    Graphics(String),
}

/// True when a window can probably be opened (an X11 or Wayland display is named).
pub fn display_available() -> bool {
    if cfg!(any(target_os = "windows", target_os = "macos")) {
        return true;
    }
    ["DISPLAY", "WAYLAND_DISPLAY"]
        .iter()
        .any(|k| std::env::var_os(k).is_some_and(|v| !v.is_empty()))
}

/// Opens the viewer window on `state` and runs until it is closed.
pub fn run_viewer(state: ViewerState) -> Result<(), ViewerError> {
    if !display_available() {
        return Err(ViewerError::NoDisplay);
    }
    let event_loop = EventLoop::new().map_err(|e| ViewerError::Window(e.to_string()))?;
    event_loop.set_control_flow(ControlFlow::Wait);
    let mut app = App {
        state,
        gfx: None,
        error: None,
        last_frame: None,
    };
    event_loop
        .run_app(&mut app)
        .map_err(|e| ViewerError::Window(e.to_string()))?;
    match app.error {
        Some(e) => Err(e),
        None => Ok(()),
    }
}

/// Everything that needs the window.
struct Gfx {
    window: Arc<Window>,
    gpu: Gpu,
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    renderer: Renderer,
    egui_renderer: egui_wgpu::Renderer,
    egui_state: egui_winit::State,
    /// The 3D view's texture, its size in pixels and egui's id for it.
    view_texture: Option<(wgpu::Texture, [u32; 2], egui::TextureId)>,
}

struct App {
    state: ViewerState,
    gfx: Option<Gfx>,
    error: Option<ViewerError>,
    last_frame: Option<Instant>,
}

impl Gfx {
    fn new(event_loop: &ActiveEventLoop) -> Result<Self, ViewerError> {
        let attrs = Window::default_attributes()
            .with_title("cdpr viewer")
            .with_inner_size(winit::dpi::LogicalSize::new(1280.0, 800.0))
            .with_min_inner_size(winit::dpi::LogicalSize::new(480.0, 320.0));
        let window = Arc::new(
            event_loop
                .create_window(attrs)
                .map_err(|e| ViewerError::Window(e.to_string()))?,
        );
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
        let config = wgpu::SurfaceConfiguration {
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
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
        surface.configure(&gpu.device, &config);
        let renderer = Renderer::new(&gpu.device, FORMAT, 4);
        let egui_renderer =
            egui_wgpu::Renderer::new(&gpu.device, format, egui_wgpu::RendererOptions::default());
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
            surface,
            config,
            renderer,
            egui_renderer,
            egui_state,
            view_texture: None,
        })
    }

    fn resize(&mut self, w: u32, h: u32) {
        if w == 0 || h == 0 {
            return;
        }
        self.config.width = w;
        self.config.height = h;
        self.surface.configure(&self.gpu.device, &self.config);
    }

    /// The texture for a 3D view of `size` pixels, made or remade as needed.
    fn view_texture(&mut self, size: [u32; 2]) -> (wgpu::TextureView, egui::TextureId) {
        let max = self.gpu.max_texture_size();
        let size = [size[0].clamp(1, max), size[1].clamp(1, max)];
        if let Some((tex, s, id)) = &self.view_texture {
            if *s == size {
                return (
                    tex.create_view(&wgpu::TextureViewDescriptor::default()),
                    *id,
                );
            }
        }
        let tex = self.gpu.device.create_texture(&wgpu::TextureDescriptor {
            label: Some("cdpr 3D view"),
            size: wgpu::Extent3d {
                width: size[0],
                height: size[1],
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[FORMAT.remove_srgb_suffix()],
        });
        let view = tex.create_view(&wgpu::TextureViewDescriptor::default());
        // The renderer writes sRGB-encoded bytes through the sRGB view; egui blends in gamma space
        // and must read those bytes as they are, so it samples the same texture through a plain
        // (non-sRGB) view. Sampling the sRGB view would decode to linear and darken the picture.
        let egui_view = tex.create_view(&wgpu::TextureViewDescriptor {
            format: Some(FORMAT.remove_srgb_suffix()),
            ..wgpu::TextureViewDescriptor::default()
        });
        let id = match self.view_texture.take() {
            Some((_, _, id)) => {
                self.egui_renderer.update_egui_texture_from_wgpu_texture(
                    &self.gpu.device,
                    &egui_view,
                    wgpu::FilterMode::Linear,
                    id,
                );
                id
            }
            None => self.egui_renderer.register_native_texture(
                &self.gpu.device,
                &egui_view,
                wgpu::FilterMode::Linear,
            ),
        };
        self.view_texture = Some((tex, size, id));
        (view, id)
    }
}

impl App {
    fn frame(&mut self, event_loop: &ActiveEventLoop) {
        let Some(gfx) = self.gfx.as_mut() else {
            return;
        };
        let t0 = Instant::now();
        let state = &mut self.state;
        let raw = gfx.egui_state.take_egui_input(&gfx.window);
        let ctx = gfx.egui_state.egui_ctx().clone();
        let output = ctx.run_ui(raw, |ui| viewer_ui(ui, state));
        gfx.egui_state.handle_platform_output_with_event_loop(
            &gfx.window,
            event_loop,
            output.platform_output,
        );
        let ppp = output.pixels_per_point;
        let t_ui = Instant::now();

        let device = gfx.gpu.device.clone();
        let queue = gfx.gpu.queue.clone();
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("cdpr frame"),
        });
        // The 3D view at this frame's state, into its texture.
        if let (Some(rect), Some(scene)) = (state.view.viewport, state.solved.scene.as_ref()) {
            let px = [
                (rect.width() * ppp).round().max(1.0) as u32,
                (rect.height() * ppp).round().max(1.0) as u32,
            ];
            let (view, id) = gfx.view_texture(px);
            // The camera's aspect comes from the size in points, the same as the UI's picking.
            gfx.renderer.draw(
                &device,
                &queue,
                &mut encoder,
                &view,
                px,
                scene,
                &state.camera,
            );
            if state.view.texture != Some(id) {
                state.view.texture = Some(id);
                ctx.request_repaint();
            }
        }
        let mut delta = output.textures_delta;
        for (id, d) in delta.set.drain() {
            for img in &d {
                gfx.egui_renderer.update_texture(&device, &queue, id, img);
            }
        }
        let jobs = ctx.tessellate(output.shapes, ppp);
        let screen = egui_wgpu::ScreenDescriptor {
            size_in_pixels: [gfx.config.width, gfx.config.height],
            pixels_per_point: ppp,
        };
        let frame = match gfx.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(f)
            | wgpu::CurrentSurfaceTexture::Suboptimal(f) => f,
            wgpu::CurrentSurfaceTexture::Outdated | wgpu::CurrentSurfaceTexture::Lost => {
                gfx.surface.configure(&device, &gfx.config);
                gfx.window.request_redraw();
                for id in delta.free.drain() {
                    gfx.egui_renderer.free_texture(&id);
                }
                return;
            }
            _ => {
                for id in delta.free.drain() {
                    gfx.egui_renderer.free_texture(&id);
                }
                return;
            }
        };
        let target = frame
            .texture
            .create_view(&wgpu::TextureViewDescriptor::default());
        let mut buffers = crate::render::overlay::paint_egui(
            &mut gfx.egui_renderer,
            &device,
            &queue,
            &mut encoder,
            &target,
            wgpu::LoadOp::Clear(wgpu::Color {
                r: 0.1,
                g: 0.1,
                b: 0.12,
                a: 1.0,
            }),
            &jobs,
            &screen,
        );
        buffers.push(encoder.finish());
        queue.submit(buffers);
        gfx.window.pre_present_notify();
        queue.present(frame);
        for id in delta.free.drain() {
            gfx.egui_renderer.free_texture(&id);
        }

        let now = Instant::now();
        let st = &mut state.view.stats;
        st.frame_ms = (now - t0).as_secs_f64() * 1e3;
        st.ui_ms = (t_ui - t0).as_secs_f64() * 1e3;
        st.render_ms = (now - t_ui).as_secs_f64() * 1e3;
        st.frame_ms_avg = if st.frames == 0 {
            st.frame_ms
        } else {
            0.9 * st.frame_ms_avg + 0.1 * st.frame_ms
        };
        st.interval_ms = self
            .last_frame
            .map_or(0.0, |t| (now - t).as_secs_f64() * 1e3);
        st.frames += 1;
        self.last_frame = Some(now);
        if st.adapter.is_empty() {
            st.adapter = gfx.gpu.adapter_name();
        }

        let delay = output
            .viewport_output
            .get(&egui::ViewportId::ROOT)
            .map_or(Duration::MAX, |v| v.repaint_delay);
        if delay.is_zero() {
            gfx.window.request_redraw();
        } else if let Some(at) = Instant::now().checked_add(delay) {
            event_loop.set_control_flow(ControlFlow::WaitUntil(at));
        } else {
            event_loop.set_control_flow(ControlFlow::Wait);
        }
    }
}

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.gfx.is_some() {
            return;
        }
        match Gfx::new(event_loop) {
            Ok(g) => {
                g.window.request_redraw();
                self.gfx = Some(g);
            }
            Err(e) => {
                self.error = Some(e);
                event_loop.exit();
            }
        }
    }

    fn new_events(&mut self, event_loop: &ActiveEventLoop, cause: StartCause) {
        if let StartCause::ResumeTimeReached { .. } = cause {
            event_loop.set_control_flow(ControlFlow::Wait);
            if let Some(g) = &self.gfx {
                g.window.request_redraw();
            }
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        let Some(gfx) = self.gfx.as_mut() else {
            return;
        };
        let response = gfx.egui_state.on_window_event(&gfx.window, &event);
        match event {
            WindowEvent::CloseRequested | WindowEvent::Destroyed => event_loop.exit(),
            WindowEvent::Resized(size) => {
                gfx.resize(size.width, size.height);
                gfx.window.request_redraw();
            }
            WindowEvent::RedrawRequested => self.frame(event_loop),
            _ => {
                if response.repaint {
                    gfx.window.request_redraw();
                }
            }
        }
    }
}
