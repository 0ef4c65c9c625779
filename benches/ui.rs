//! Viewer frame benchmarks on the headless adapter (prints which), hosted like the window hosts
//! the viewer: [`ViewHost`] draws the 3D view, egui paints over it.
//!
//! - `solve_only`: a pose change → `ViewerState::update` (IK, exact-qp tensions, conditioning,
//!   speeds, grasp SOCP, scene build).
//! - `solve_no_grasp`: the same with the grasp off.
//! - `drag_frame/{cpu_window,fxaa_half,fxaa,msaa}`: one frame of a drag along a path of 240
//!   poses (a loop through the frame, moving and turning): the pose set as the gizmo would set it,
//!   the egui pass of the whole viewer (panel, plot, table, 3D view overlay and gizmo; it
//!   assesses), the 3D view drawn by the host, egui tessellated and painted into a 1280×800 (the default window)
//!   target, submitted, and waited for (`device.poll`), so the GPU (here: the CPU rasteriser) time
//!   is included. `cpu_window` is what the window does on a CPU adapter: the drag drawn at full
//!   size without the edge filter, copied into a canvas where egui is painted only where it
//!   changed ([`Compositor`]), the canvas's damage read back into an image of the window (what
//!   the window then hands to the display server, [`DamageReadback`]; the display server's own
//!   work is not counted: no window); the others paint all of egui with the window's lean painter ([`EguiPainter`]) over the
//!   picture painted as an image: FXAA at half the view's pixels per side (the window's drag on a
//!   CPU adapter before), FXAA at full size, 4× MSAA at full size (a GPU's).
//! - `idle_frame/{cpu_window,fxaa}`: a frame where nothing changed: the 3D pass is skipped (and
//!   with the compositor nothing is tessellated, painted or read back, as in the window).
//!
//! Before criterion's runs it drags the path once per anti-aliasing mode and prints the same
//! figures as `cdpr view --frame-stats`: frames, p50, p95, max frame time, and the medians of the
//! 3D pass, the egui pass, egui's painting, the readback and the assessment. `cargo bench --bench
//! ui`.

use std::hint::black_box;
use std::time::Instant;

use cdpr::render::egui_paint::{EguiPainter, ViewPicture};
use cdpr::render::gpu::texture_2d;
use cdpr::render::readback::DamageReadback;
use cdpr::render::renderer::Antialiasing;
use cdpr::render::Gpu;
use cdpr::ui::compose::{changes_texels, picture_change, Compositor};
use cdpr::ui::stats::{FrameSample, FrameStats};
use cdpr::ui::{viewer_ui, ViewHost, ViewerState};
use criterion::{criterion_group, criterion_main, Criterion};

/// The target's format: a window surface's usual one (non-sRGB, as the window picks).
const FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Bgra8Unorm;
const W: u32 = 1280;
const H: u32 = 800;
/// Poses along the drag path.
const PATH: usize = 240;

/// Pose `k` of the drag path: a loop around home, up and down, with a little roll and yaw.
fn path_pose(s: &mut ViewerState, k: usize) {
    let t = (k % PATH) as f64 / PATH as f64 * std::f64::consts::TAU;
    s.inputs.pose.position = [
        1.2 * t.cos() - 1.2,
        0.9 * t.sin(),
        1.0 + 0.4 * (2.0 * t).sin(),
    ];
    s.inputs.pose.rpy_deg = [4.0 * t.sin(), 0.0, 10.0 * t.cos() - 10.0];
}

/// One window-like frame: egui pass, 3D view through the host, egui painted, waited for.
struct Frame {
    gpu: Gpu,
    host: ViewHost,
    /// egui's textures.
    egui: egui_wgpu::Renderer,
    painter: EguiPainter,
    /// The window's path on a CPU rasteriser: the picture copied, egui painted where it changed.
    compositor: Option<Compositor>,
    /// With the compositor: its damage read back into the window's image, as the window shows it.
    readback: DamageReadback,
    image: Vec<u8>,
    /// The frames are drag frames (the host may draw at its interactive scale).
    dragging: bool,
    ctx: egui::Context,
    target: wgpu::TextureView,
    time: f64,
}

impl Frame {
    fn new(antialiasing: Antialiasing, drag_scale: f32, window: bool) -> Self {
        let gpu = match Gpu::headless() {
            Ok(g) => g,
            Err(e) => panic!("the ui bench needs a graphics adapter: {e}"),
        };
        let mut host = if window {
            ViewHost::for_target(&gpu.device, antialiasing, FORMAT)
        } else {
            ViewHost::new(&gpu.device, antialiasing)
        };
        host.set_interactive_scale(drag_scale);
        host.set_interactive_unfiltered(window);
        let compositor = window.then(|| Compositor::new(&gpu.device, FORMAT));
        let egui =
            egui_wgpu::Renderer::new(&gpu.device, FORMAT, egui_wgpu::RendererOptions::default());
        let painter = EguiPainter::new(&gpu.device, FORMAT);
        let target_texture = texture_2d(
            &gpu.device,
            "bench target",
            [W, H],
            FORMAT,
            wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_DST,
            &[],
        );
        let target = target_texture.create_view(&wgpu::TextureViewDescriptor::default());
        let ctx = egui::Context::default();
        ctx.set_visuals(egui::Visuals::dark());
        Self {
            gpu,
            host,
            egui,
            painter,
            compositor,
            readback: DamageReadback::default(),
            image: vec![0; (4 * W * H) as usize],
            dragging: true,
            ctx,
            target,
            time: 0.0,
        }
    }

    fn run(&mut self, s: &mut ViewerState) -> FrameSample {
        let t0 = Instant::now();
        let assessed = s.assessment_generation;
        let (device, queue) = (&self.gpu.device, &self.gpu.queue);
        self.time += 1.0 / 60.0;
        let raw = egui::RawInput {
            screen_rect: Some(egui::Rect::from_min_size(
                egui::Pos2::ZERO,
                egui::vec2(W as f32, H as f32),
            )),
            time: Some(self.time),
            ..Default::default()
        };
        let output = self.ctx.run_ui(raw, |ui| viewer_ui(ui, s));
        // No pointer here: the drag is scripted, so say it is one as the 3D view would.
        s.view.interacting = self.dragging;
        let t_ui = Instant::now();
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("bench 3D"),
        });
        let drew = self.host.draw(
            device,
            queue,
            &mut encoder,
            &mut self.egui,
            s,
            output.pixels_per_point,
        );
        if drew {
            queue.submit([encoder.finish()]);
            device
                .poll(wgpu::PollType::wait_indefinitely())
                .expect("device poll");
        }
        let t_3d = Instant::now();
        let mut delta = output.textures_delta;
        let new_texels = changes_texels(&delta);
        for (id, d) in delta.set.drain() {
            for img in &d {
                self.egui.update_texture(device, queue, id, img);
            }
        }
        let ppp = output.pixels_per_point;
        if let Some(c) = &mut self.compositor {
            let viewport = s.view.viewport;
            c.prepare(
                device,
                &output.shapes,
                ppp,
                [W, H],
                new_texels,
                viewport,
                picture_change(&self.host, drew, false),
            );
        }
        // As the window: with the compositor, a frame that changes nothing on screen is not
        // tessellated, painted or read back.
        let painted = self
            .compositor
            .as_ref()
            .is_none_or(|c| !c.damage().is_empty());
        let jobs = if painted {
            let mut shapes = output.shapes;
            if let Some(c) = &self.compositor {
                c.retain_painted(&mut shapes, ppp);
            }
            self.ctx.tessellate(shapes, ppp)
        } else {
            Vec::new()
        };
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("bench egui"),
        });
        match &mut self.compositor {
            Some(_) if !painted => {}
            Some(c) => {
                c.paint(
                    device,
                    queue,
                    &mut encoder,
                    &self.egui,
                    &self.host,
                    s.view.texture,
                    &jobs,
                    ppp,
                    None,
                );
                if let Some(canvas) = c.canvas() {
                    self.readback
                        .record(device, &mut encoder, canvas, c.damage());
                }
            }
            None => self.painter.paint(
                device,
                queue,
                &mut encoder,
                &self.egui,
                &self.target,
                wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                &jobs,
                [W, H],
                ppp,
                s.view.texture.map(ViewPicture::Painted),
                None,
            ),
        }
        if painted {
            queue.submit([encoder.finish()]);
            device
                .poll(wgpu::PollType::wait_indefinitely())
                .expect("device poll");
        }
        for id in delta.free.drain() {
            self.egui.free_texture(&id);
        }
        let t_egui = Instant::now();
        if self.compositor.is_some() && painted {
            // The window's image holds the last frame (softbuffer's age 1).
            self.readback
                .read(device, 1, &mut self.image, [W, H])
                .expect("read back");
        }
        let now = Instant::now();
        let ms = |a: Instant, b: Instant| (b - a).as_secs_f64() * 1e3;
        FrameSample {
            frame_ms: ms(t0, now),
            ui_ms: ms(t0, t_ui),
            render_ms: if drew { ms(t_ui, t_3d) } else { 0.0 },
            egui_ms: ms(t_3d, t_egui),
            present_ms: ms(t_egui, now),
            solve_ms: (s.assessment_generation != assessed).then_some(s.solve_ms),
            painted,
        }
    }
}

fn report(name: &str, frame: &mut Frame) {
    let mut s = ViewerState::seed();
    // Warm up: fonts, pipelines, the first layout.
    for k in 0..5 {
        path_pose(&mut s, k);
        frame.run(&mut s);
    }
    let mut stats = FrameStats::default();
    for k in 0..PATH {
        path_pose(&mut s, k);
        stats.record(frame.run(&mut s), 0.0);
    }
    let x = stats.summary();
    println!(
        "drag {name} at {W}x{H}: {} frames ({} with the 3D pass), p50 {:.1} ms, p95 {:.1} ms, max {:.1} ms; \
         3D pass {:.1} ms, egui pass {:.1} ms, egui paint {:.1} ms, readback {:.2} ms, assessment {:.2} ms (medians)",
        x.frames, x.frames_3d, x.p50_ms, x.p95_ms, x.max_ms, x.render_ms, x.ui_ms, x.egui_ms, x.present_ms, x.solve_ms
    );
}

fn bench_ui(c: &mut Criterion) {
    let mut group = c.benchmark_group("viewer_1280x800");
    group.sample_size(20);

    let mut s = ViewerState::seed();
    let mut k = 0;
    group.bench_function("solve_only", |b| {
        b.iter(|| {
            k += 1;
            path_pose(&mut s, k);
            black_box(s.update())
        });
    });
    s.inputs.grasp.enabled = false;
    group.bench_function("solve_no_grasp", |b| {
        b.iter(|| {
            k += 1;
            path_pose(&mut s, k);
            black_box(s.update())
        });
    });
    s.inputs.grasp.enabled = true;

    for (name, aa, scale, window) in [
        ("cpu_window", Antialiasing::Fxaa, 1.0, true),
        ("fxaa_half", Antialiasing::Fxaa, 0.5, false),
        ("fxaa", Antialiasing::Fxaa, 1.0, false),
        ("msaa", Antialiasing::Msaa4, 1.0, false),
    ] {
        let mut frame = Frame::new(aa, scale, window);
        println!("adapter: {}", frame.gpu.adapter_name());
        report(name, &mut frame);
        group.bench_function(format!("drag_frame/{name}"), |b| {
            b.iter(|| {
                k += 1;
                path_pose(&mut s, k);
                frame.run(&mut s)
            });
        });
        if name == "cpu_window" || name == "fxaa" {
            frame.dragging = false;
            group.bench_function(format!("idle_frame/{name}"), |b| {
                b.iter(|| frame.run(&mut s));
            });
        }
    }
    group.finish();
}

criterion_group!(benches, bench_ui);
criterion_main!(benches);
