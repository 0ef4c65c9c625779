//! Viewer frame benchmarks at 1280×720, on the headless adapter (prints which).
//!
//! - `solve_only`: a pose change → `ViewerState::solve` (IK, exact-qp tensions, conditioning,
//!   speeds, grasp SOCP, scene build).
//! - `solve_no_grasp`: the same with the grasp off.
//! - `full_frame`: what the window does per frame, minus the present: a pose change, the egui pass
//!   of the whole viewer (panel, plot, table, 3D view overlay and gizmo; it solves), the 3D scene
//!   drawn with 4× MSAA into a 1280×720 texture, egui tessellated and painted over it, submitted,
//!   and waited for (`device.poll`), so the GPU (here: the CPU rasteriser) time is included.
//!
//! `cargo bench --bench ui`.

use std::hint::black_box;

use cdpr::render::offscreen::FORMAT;
use cdpr::render::overlay::paint_egui;
use cdpr::render::{Gpu, Renderer};
use cdpr::ui::{viewer_ui, ViewerState};
use criterion::{criterion_group, criterion_main, Criterion};

const W: u32 = 1280;
const H: u32 = 720;

fn wiggle(s: &mut ViewerState, k: &mut u64) {
    *k += 1;
    s.inputs.pose.position[0] = if (*k).is_multiple_of(2) { 0.1 } else { -0.1 };
}

fn bench_ui(c: &mut Criterion) {
    let mut group = c.benchmark_group("viewer_1280x720");
    group.sample_size(20);

    let mut s = ViewerState::seed();
    let mut k = 0;
    group.bench_function("solve_only", |b| {
        b.iter(|| {
            wiggle(&mut s, &mut k);
            black_box(s.solve())
        });
    });
    s.inputs.grasp.enabled = false;
    group.bench_function("solve_no_grasp", |b| {
        b.iter(|| {
            wiggle(&mut s, &mut k);
            black_box(s.solve())
        });
    });
    s.inputs.grasp.enabled = true;

    let gpu = match Gpu::headless() {
        Ok(g) => g,
        Err(e) => panic!("the ui bench needs a graphics adapter: {e}"),
    };
    println!("adapter: {}", gpu.adapter_name());
    let device = &gpu.device;
    let queue = &gpu.queue;
    let mut renderer = Renderer::new(device, FORMAT, 4);
    let mut egui_renderer =
        egui_wgpu::Renderer::new(device, FORMAT, egui_wgpu::RendererOptions::default());
    let target = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("bench target"),
        size: wgpu::Extent3d {
            width: W,
            height: H,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: FORMAT,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
        view_formats: &[],
    });
    let view = target.create_view(&wgpu::TextureViewDescriptor::default());
    let ctx = egui::Context::default();
    ctx.set_visuals(egui::Visuals::dark());
    let mut time = 0.0;
    let mut frame = |s: &mut ViewerState, k: &mut u64| {
        wiggle(s, k);
        time += 1.0 / 60.0;
        let raw = egui::RawInput {
            screen_rect: Some(egui::Rect::from_min_size(
                egui::Pos2::ZERO,
                egui::vec2(W as f32, H as f32),
            )),
            time: Some(time),
            ..Default::default()
        };
        let output = ctx.run_ui(raw, |ui| viewer_ui(ui, s));
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("bench frame"),
        });
        if let Some(scene) = &s.solved.scene {
            renderer.draw(device, queue, &mut encoder, &view, [W, H], scene, &s.camera);
        }
        let mut delta = output.textures_delta;
        for (id, d) in delta.set.drain() {
            for img in &d {
                egui_renderer.update_texture(device, queue, id, img);
            }
        }
        let jobs = ctx.tessellate(output.shapes, output.pixels_per_point);
        let screen = egui_wgpu::ScreenDescriptor {
            size_in_pixels: [W, H],
            pixels_per_point: output.pixels_per_point,
        };
        let mut cmds = paint_egui(
            &mut egui_renderer,
            device,
            queue,
            &mut encoder,
            &view,
            wgpu::LoadOp::Load,
            &jobs,
            &screen,
        );
        cmds.push(encoder.finish());
        queue.submit(cmds);
        for id in delta.free.drain() {
            egui_renderer.free_texture(&id);
        }
        device
            .poll(wgpu::PollType::wait_indefinitely())
            .expect("device poll");
    };
    // Warm up: fonts, pipelines, the first layout.
    for _ in 0..3 {
        frame(&mut s, &mut k);
    }
    group.bench_function("full_frame", |b| b.iter(|| frame(&mut s, &mut k)));

    // The parts: the egui pass alone (UI + solve + tessellation), and the 3D draw alone.
    let ctx2 = egui::Context::default();
    let mut t2 = 0.0;
    group.bench_function("egui_pass_only", |b| {
        b.iter(|| {
            wiggle(&mut s, &mut k);
            t2 += 1.0 / 60.0;
            let raw = egui::RawInput {
                screen_rect: Some(egui::Rect::from_min_size(
                    egui::Pos2::ZERO,
                    egui::vec2(W as f32, H as f32),
                )),
                time: Some(t2),
                ..Default::default()
            };
            let out = ctx2.run_ui(raw, |ui| viewer_ui(ui, &mut s));
            black_box(ctx2.tessellate(out.shapes, out.pixels_per_point));
            out.textures_delta
        });
    });
    group.bench_function("draw_3d_only", |b| {
        b.iter(|| {
            wiggle(&mut s, &mut k);
            s.solve();
            let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("bench 3d"),
            });
            if let Some(scene) = &s.solved.scene {
                renderer.draw(device, queue, &mut encoder, &view, [W, H], scene, &s.camera);
            }
            queue.submit([encoder.finish()]);
            device
                .poll(wgpu::PollType::wait_indefinitely())
                .expect("device poll");
        });
    });
    group.finish();
}

criterion_group!(benches, bench_ui);
criterion_main!(benches);
