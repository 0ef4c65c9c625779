//! The desktop window: winit 0.30 event loop, a wgpu surface, and the egui-winit / egui-wgpu glue
//! around [`crate::ui::viewer_ui`].
//!
//! [`run_viewer`] checks for a display, opens a window and runs the event loop with
//! `ControlFlow::Wait`: nothing is drawn until winit delivers input, a resize, or egui asks for a
//! repaint (after an interaction, or while something animates, via `repaint_delay`), so an idle
//! viewer draws no frames at all. A frame is: egui input → `viewer_ui` (which edits the state and
//! updates it) → the 3D view drawn by the one [`crate::ui::ViewHost`] into its texture, only when
//! the scene, camera or size changed (submitted and waited for, so its time is measured apart) →
//! egui painted by [`crate::render::egui_paint::EguiPainter`] (egui-wgpu keeps the textures; its
//! own shader costs ten times as much per pixel on a CPU rasteriser): on a GPU over the cleared
//! surface, on a CPU rasteriser where it changed in the compositor's canvas → present: the
//! surface, or on a CPU rasteriser only the canvas's changed rectangles through the display
//! server's shared memory (`src/app/present.rs`). The window's parts are made in `src/app/gfx.rs`: the 3D view is
//! anti-aliased with 4× MSAA on a GPU and with the renderer's FXAA pass on a CPU rasteriser such
//! as lavapipe (where 4× MSAA costs ~100 ms a frame); `CDPR_VIEW_AA=msaa|fxaa` overrides the
//! choice; `CDPR_VIEW_DRAG_SCALE` draws a drag in the view at a reduced scale. Frame times go into
//! [`crate::ui::stats::FrameStats`] for the F3 overlay and, with [`ViewerOptions::frame_stats`],
//! into a JSON file written when the viewer exits: window closed, Ctrl+Q, SIGINT or SIGTERM (a
//! signal thread wakes the event loop). Closing the window (the window manager's close button,
//! `WM_DELETE_WINDOW`) asks the state to quit, which opens the unsaved-changes prompt when there
//! is unsaved work (its opening and its answer are logged on stderr, one line each, for scripts);
//! the window closes once [`crate::ui::session::Session::quit`] is set. The title carries the
//! scene file and a "modified" mark. The autosave is written when the viewer leaves, however it
//! leaves (a signal included), besides the viewer's own writes while it runs.

use std::path::PathBuf;
use std::time::{Duration, Instant};

use winit::application::ApplicationHandler;
use winit::event::{StartCause, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop, EventLoopProxy};
use winit::window::WindowId;

mod gfx;
mod present;

use gfx::{Gfx, Present};

use crate::render::egui_paint::ViewPicture;
use crate::ui::compose::BACKGROUND;
use crate::ui::session::Action;
use crate::ui::stats::FrameSample;
use crate::ui::{viewer_ui, ViewerState};

/// Frames at the start not counted in the statistics.
pub const WARM_UP_FRAMES: u64 = 3;

/// The default inner size of the window, logical pixels.
pub const DEFAULT_SIZE: [u32; 2] = [1280, 800];

/// How the window is opened and what it reports.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ViewerOptions {
    /// Inner size of the window, logical pixels (default [`DEFAULT_SIZE`]).
    pub size: Option<[u32; 2]>,
    /// Write the frame statistics ([`crate::ui::stats::FrameSummary`], plus the final pose and
    /// camera) to this JSON file on exit.
    pub frame_stats: Option<PathBuf>,
}

/// Events sent to the event loop from other threads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum UserEvent {
    /// SIGINT or SIGTERM arrived: write the statistics and leave.
    Quit,
    /// egui was asked for a frame from another thread (a background job) after this delay.
    Repaint(Duration),
}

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
    /// The frame statistics could not be written.
    #[error("{0}")]
    Io(String),
}

/// A winit error as a [`ViewerError::Window`], without the source location of its OS errors.
fn window_error(e: impl std::fmt::Display) -> ViewerError {
    ViewerError::Window(without_source_location(&e.to_string()))
}

/// `text` without a leading `os error at FILE:LINE: `.
pub fn without_source_location(text: &str) -> String {
    text.strip_prefix("os error at ")
        .and_then(|rest| {
            rest.split_once(": ")
                .map(|(_, message)| message.to_string())
        })
        .unwrap_or_else(|| text.to_string())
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

/// Forwards SIGINT and SIGTERM to the event loop as [`UserEvent::Quit`].
fn forward_signals(proxy: EventLoopProxy<UserEvent>) -> Result<(), ViewerError> {
    use signal_hook::consts::{SIGINT, SIGTERM};
    let mut signals = signal_hook::iterator::Signals::new([SIGINT, SIGTERM])
        .map_err(|e| ViewerError::Window(format!("cannot watch for signals: {e}")))?;
    std::thread::Builder::new()
        .name("cdpr-signals".into())
        .spawn(move || {
            if signals.forever().next().is_some() {
                // The loop may already be gone: nothing more to do then.
                let _ = proxy.send_event(UserEvent::Quit);
            }
        })
        .map_err(|e| ViewerError::Window(format!("cannot start the signal thread: {e}")))?;
    Ok(())
}

/// Opens the viewer window on `state` and runs until it is closed.
pub fn run_viewer(state: ViewerState, options: ViewerOptions) -> Result<(), ViewerError> {
    if !display_available() {
        return Err(ViewerError::NoDisplay);
    }
    let event_loop = EventLoop::<UserEvent>::with_user_event()
        .build()
        .map_err(window_error)?;
    event_loop.set_control_flow(ControlFlow::Wait);
    forward_signals(event_loop.create_proxy())?;
    let proxy = event_loop.create_proxy();
    let mut app = App {
        proxy,
        state,
        options,
        gfx: None,
        error: None,
        last_frame: None,
        last_stats_write: None,
        title: String::new(),
        prompting: false,
    };
    let run = event_loop.run_app(&mut app);
    // Only a session that had a window has work to keep (a failed start writes nothing).
    if app.title.is_empty() {
        app.state.session.store = None;
    }
    app.state.autosave(true);
    let written = app.write_frame_stats();
    run.map_err(window_error)?;
    written?;
    match app.error {
        Some(e) => Err(e),
        None => Ok(()),
    }
}

struct App {
    /// Wakes the event loop when egui is asked for a frame off the UI thread.
    proxy: EventLoopProxy<UserEvent>,
    state: ViewerState,
    options: ViewerOptions,
    gfx: Option<Gfx>,
    error: Option<ViewerError>,
    last_frame: Option<Instant>,
    last_stats_write: Option<Instant>,
    /// The window title set last.
    title: String,
    /// The unsaved-changes prompt was open at the last frame.
    prompting: bool,
}

/// Where the gizmo is drawn, window points: the platform origin and the tips of its x, y, z arrows
/// (for scripts that drag it).
fn gizmo_on_screen(s: &ViewerState) -> Option<serde_json::Value> {
    let rect = s.view.viewport?;
    let size = glam::Vec2::new(rect.width(), rect.height());
    let g = s.inputs.pose.to_gizmo()?;
    let gizmo = crate::ui::gizmo::Gizmo::scaled(
        g.position,
        g.rotation,
        &s.camera,
        size,
        s.view.gizmo_scale,
    );
    let at = |p: glam::Vec3| {
        s.camera
            .world_to_screen(p, size)
            .map(|(q, _)| [rect.min.x + q.x, rect.min.y + q.y])
    };
    let tip = |axis: glam::Vec3| at(gizmo.center + gizmo.arrow_length * axis);
    Some(serde_json::json!({
        "center": at(gizmo.center)?,
        "x_tip": tip(glam::Vec3::X)?,
        "y_tip": tip(glam::Vec3::Y)?,
        "z_tip": tip(glam::Vec3::Z)?,
        "view": [rect.min.x, rect.min.y, rect.max.x, rect.max.y],
    }))
}

impl App {
    /// Writes the frame statistics, the pose, the camera and where the gizmo is to the
    /// `--frame-stats` file (atomically: a temporary file renamed over it).
    fn write_frame_stats(&self) -> Result<(), ViewerError> {
        let Some(path) = &self.options.frame_stats else {
            return Ok(());
        };
        let s = &self.state;
        let summary = s.view.stats.summary();
        let mut v = serde_json::to_value(&summary)
            .map_err(|e| ViewerError::Io(format!("frame statistics: {e}")))?;
        if let Some(obj) = v.as_object_mut() {
            obj.insert("position".into(), serde_json::json!(s.inputs.pose.position));
            obj.insert("rpy_deg".into(), serde_json::json!(s.inputs.pose.rpy_deg));
            obj.insert(
                "camera".into(),
                serde_json::json!({
                    "azimuth_deg": s.camera.azimuth_deg,
                    "elevation_deg": s.camera.elevation_deg,
                    "distance": s.camera.distance,
                    "target": s.camera.target.to_array(),
                }),
            );
            obj.insert("verdict".into(), s.assessment.verdict.kind().into());
            obj.insert("motion_time".into(), s.motion.time.into());
            obj.insert("playing".into(), s.motion.playing.into());
            if let Some(g) = gizmo_on_screen(s) {
                obj.insert("gizmo".into(), g);
            }
        }
        let text = serde_json::to_string_pretty(&v)
            .map_err(|e| ViewerError::Io(format!("frame statistics: {e}")))?;
        let tmp = path.with_extension("json.tmp");
        std::fs::write(&tmp, text + "\n")
            .and_then(|()| std::fs::rename(&tmp, path))
            .map_err(|e| ViewerError::Io(format!("cannot write {}: {e}", path.display())))
    }

    /// Writes the statistics while running too: during the first frames (so a script can read
    /// where the gizmo is) and then at most once a second while frames are drawn.
    fn refresh_frame_stats(&mut self) {
        let due = self
            .last_stats_write
            .is_none_or(|t| t.elapsed() >= Duration::from_secs(1));
        if self.options.frame_stats.is_some() && (self.state.view.stats.frames <= 5 || due) {
            if let Err(e) = self.write_frame_stats() {
                eprintln!("warning: {e}");
            }
            self.last_stats_write = Some(Instant::now());
        }
    }

    fn frame(&mut self, event_loop: &ActiveEventLoop) {
        let Some(gfx) = self.gfx.as_mut() else {
            return;
        };
        let t0 = Instant::now();
        let state = &mut self.state;
        let assessed = state.assessment_generation;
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
        // The 3D view at this frame's state, into its texture, when anything it shows changed;
        // submitted and waited for on its own so that its time is known.
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("cdpr 3D view"),
        });
        let previous_texture = state.view.texture;
        let drew = gfx.host.draw(
            &device,
            &queue,
            &mut encoder,
            &mut gfx.egui_renderer,
            state,
            ppp,
        );
        if drew {
            queue.submit([encoder.finish()]);
            // A failed wait only spoils the timing; the frame goes on.
            let _ = device.poll(wgpu::PollType::wait_indefinitely());
        }
        if state.view.texture != previous_texture {
            ctx.request_repaint();
        }
        let t_3d = Instant::now();

        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("cdpr egui"),
        });
        let mut delta = output.textures_delta;
        let new_texels = crate::ui::compose::changes_texels(&delta);
        for (id, d) in delta.set.drain() {
            for img in &d {
                gfx.egui_renderer.update_texture(&device, &queue, id, img);
            }
        }
        let size_px = gfx.present.size();
        if let Some(c) = &mut gfx.compositor {
            let picture = crate::ui::compose::picture_change(
                &gfx.host,
                drew,
                state.view.texture != previous_texture,
            );
            c.prepare(
                &device,
                &output.shapes,
                ppp,
                size_px,
                new_texels,
                state.view.viewport,
                picture,
            );
        }
        // Nothing on screen changes (egui's two settle frames after each input event, a repaint
        // that moved nothing): with the compositor, nothing is tessellated, painted or shown.
        let unchanged = gfx
            .compositor
            .as_ref()
            .is_some_and(|c| c.damage().is_empty());
        let jobs = if unchanged {
            Vec::new()
        } else {
            let mut shapes = output.shapes;
            if let Some(c) = &gfx.compositor {
                c.retain_painted(&mut shapes, ppp);
            }
            ctx.tessellate(shapes, ppp)
        };
        let t_tess = Instant::now();
        let frame = match &gfx.present {
            _ if unchanged => None,
            Present::Shared(_) => None,
            Present::Surface { surface, config } => match surface.get_current_texture() {
                wgpu::CurrentSurfaceTexture::Success(f)
                | wgpu::CurrentSurfaceTexture::Suboptimal(f) => Some(f),
                wgpu::CurrentSurfaceTexture::Outdated | wgpu::CurrentSurfaceTexture::Lost => {
                    surface.configure(&device, config);
                    gfx.window.request_redraw();
                    if let Some(c) = &mut gfx.compositor {
                        c.forget();
                    }
                    for id in delta.free.drain() {
                        gfx.egui_renderer.free_texture(&id);
                    }
                    return;
                }
                _ => {
                    // Timeout or occluded: try again shortly, or the frame (a finished job's
                    // result, say) would wait for the next input.
                    if let Some(c) = &mut gfx.compositor {
                        c.forget();
                    }
                    for id in delta.free.drain() {
                        gfx.egui_renderer.free_texture(&id);
                    }
                    if let Some(at) = Instant::now().checked_add(Duration::from_millis(50)) {
                        event_loop.set_control_flow(ControlFlow::WaitUntil(at));
                    }
                    return;
                }
            },
        };
        let t_acquire = Instant::now();
        match (&mut gfx.compositor, &frame) {
            (Some(_), _) if unchanged => {}
            (Some(c), _) => {
                c.paint(
                    &device,
                    &queue,
                    &mut encoder,
                    &gfx.egui_renderer,
                    &gfx.host,
                    state.view.texture,
                    &jobs,
                    ppp,
                    frame.as_ref().map(|f| &f.texture),
                );
                if let (Present::Shared(p), Some(canvas)) = (&mut gfx.present, c.canvas()) {
                    p.record(&device, &mut encoder, canvas, c.damage());
                }
            }
            (None, Some(frame)) => {
                let target = frame
                    .texture
                    .create_view(&wgpu::TextureViewDescriptor::default());
                let [r, g, b, _] = BACKGROUND.to_array().map(|c| f64::from(c) / 255.0);
                gfx.painter.paint(
                    &device,
                    &queue,
                    &mut encoder,
                    &gfx.egui_renderer,
                    &target,
                    wgpu::LoadOp::Clear(wgpu::Color { r, g, b, a: 1.0 }),
                    &jobs,
                    size_px,
                    ppp,
                    state.view.texture.map(ViewPicture::Painted),
                    None,
                );
            }
            // The shared image is only used with the compositor.
            (None, None) => {}
        }
        if !unchanged {
            queue.submit([encoder.finish()]);
            // Waited for, so that painting and presenting are timed apart (present waits anyway).
            let _ = device.poll(wgpu::PollType::wait_indefinitely());
            gfx.window.pre_present_notify();
        }
        let t_egui = Instant::now();
        match (frame, &mut gfx.present) {
            (Some(frame), _) => queue.present(frame),
            (None, Present::Shared(_)) if unchanged => {}
            (None, Present::Shared(p)) => {
                if let Err(e) = p.present(&device) {
                    // Shown whole next time.
                    eprintln!("warning: {e}");
                    if let Some(c) = &mut gfx.compositor {
                        c.forget();
                    }
                }
            }
            (None, Present::Surface { .. }) => {}
        }
        for id in delta.free.drain() {
            gfx.egui_renderer.free_texture(&id);
        }

        let now = Instant::now();
        let ms = |a: Instant, b: Instant| (b - a).as_secs_f64() * 1e3;
        let sample = FrameSample {
            frame_ms: ms(t0, now),
            ui_ms: ms(t0, t_ui),
            render_ms: if drew { ms(t_ui, t_3d) } else { 0.0 },
            egui_ms: ms(t_3d, t_tess) + ms(t_acquire, t_egui),
            present_ms: ms(t_tess, t_acquire) + ms(t_egui, now),
            solve_ms: (state.assessment_generation != assessed).then_some(state.solve_ms),
            painted: !unchanged,
        };
        let interval = self.last_frame.map_or(0.0, |t| ms(t, now));
        let st = &mut state.view.stats;
        st.record(sample, interval);
        if st.frames <= WARM_UP_FRAMES {
            // Pipelines, fonts, the first layout: not what a user waits for while working.
            st.clear_samples();
        }
        self.last_frame = Some(now);
        if st.adapter.is_empty() {
            st.adapter = gfx.gpu.adapter_name();
            st.antialiasing = gfx.host.antialiasing().name().to_owned();
            if gfx.host.interactive_unfiltered() {
                st.antialiasing.push_str(", none while dragging");
            }
            st.drag_scale = gfx.host.interactive_scale();
            st.present = gfx.present.name().to_owned();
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
        self.refresh_frame_stats();
        self.after_frame(event_loop);
    }

    /// The title, the prompt's log lines, and closing the window when the state quits.
    fn after_frame(&mut self, event_loop: &ActiveEventLoop) {
        let s = &self.state;
        let prompting = s.session.prompt.is_some();
        if prompting && !self.prompting {
            eprintln!("cdpr view: unsaved changes: asking to save, discard or cancel");
        } else if !prompting && self.prompting {
            eprintln!(
                "cdpr view: unsaved-changes prompt answered: {}",
                s.session.answer.unwrap_or("none")
            );
        }
        self.prompting = prompting;
        if let Some(g) = &self.gfx {
            let title = s.title();
            if title != self.title {
                g.window.set_title(&title);
                self.title = title;
            }
        }
        if s.session.quit {
            event_loop.exit();
        }
    }
}

impl ApplicationHandler<UserEvent> for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.gfx.is_some() {
            return;
        }
        match Gfx::new(event_loop, self.options.size.unwrap_or(DEFAULT_SIZE)) {
            Ok(g) => {
                // A background job (the workspace) asks egui for a frame from its thread: turn
                // that into an event, or the loop would sleep until the next input.
                let proxy = self.proxy.clone();
                g.egui_state
                    .egui_ctx()
                    .set_request_repaint_callback(move |info| {
                        // The loop may already be gone: nothing to wake then.
                        let _ = proxy.send_event(UserEvent::Repaint(info.delay));
                    });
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

    fn user_event(&mut self, event_loop: &ActiveEventLoop, event: UserEvent) {
        match event {
            UserEvent::Quit => event_loop.exit(),
            UserEvent::Repaint(delay) => {
                if let Some(g) = &self.gfx {
                    if delay.is_zero() {
                        g.window.request_redraw();
                    } else if let Some(at) = Instant::now().checked_add(delay) {
                        event_loop.set_control_flow(ControlFlow::WaitUntil(at));
                    }
                }
            }
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        let Some(gfx) = self.gfx.as_mut() else {
            return;
        };
        let response = gfx.egui_state.on_window_event(&gfx.window, &event);
        match event {
            WindowEvent::CloseRequested => {
                self.state.request(Action::Quit);
                if self.state.session.quit {
                    event_loop.exit();
                } else {
                    gfx.window.request_redraw();
                }
            }
            WindowEvent::Destroyed => event_loop.exit(),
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

#[cfg(test)]
mod tests {
    use super::without_source_location;

    /// winit's OS errors name a file of its source; the message a user reads does not.
    #[test]
    fn winit_source_locations_are_dropped() {
        assert_eq!(
            without_source_location(
                "os error at /root/.cargo/registry/src/x/winit-0.30.13/src/platform_impl/linux/mod.rs:788: Failed to open connection to X server"
            ),
            "Failed to open connection to X server"
        );
        assert_eq!(without_source_location("no adapter"), "no adapter");
    }
}
