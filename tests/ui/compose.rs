//! The window's compositor on a CPU rasteriser (`cdpr::ui::compose`): painting only what changed
//! gives, pixel for pixel, what painting everything gives.

use cdpr::render::gpu::{texture_2d, Readback};
use cdpr::render::renderer::{Antialiasing, PictureChange};
use cdpr::render::Gpu;
use cdpr::ui::compose::{picture_change, Compositor};
use cdpr::ui::{viewer_ui, ViewHost, ViewerState};

const FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Bgra8Unorm;
const W: u32 = 1280;
const H: u32 = 720;

/// A `size` texture of the tests' format that can be read back, with `usage` besides.
fn texture(gpu: &Gpu, size: [u32; 2], usage: wgpu::TextureUsages) -> wgpu::Texture {
    texture_2d(
        &gpu.device,
        "test texture",
        size,
        FORMAT,
        usage | wgpu::TextureUsages::COPY_SRC,
        &[],
    )
}

/// One egui pass of the viewer `s` in a `W`×`H` window at `time` (seconds).
fn run_viewer(ctx: &egui::Context, s: &mut ViewerState, time: Option<f64>) -> egui::FullOutput {
    let raw = egui::RawInput {
        screen_rect: Some(egui::Rect::from_min_size(
            egui::Pos2::ZERO,
            egui::vec2(W as f32, H as f32),
        )),
        time,
        ..Default::default()
    };
    ctx.run_ui(raw, |ui| viewer_ui(ui, s))
}

/// The seed viewer laid out once in a `W`×`H` window, so that its 3D view has a rectangle (only
/// the layout is wanted: egui's textures are not painted).
fn laid_out_seed() -> ViewerState {
    let mut s = ViewerState::seed();
    run_viewer(&egui::Context::default(), &mut s, None)
        .textures_delta
        .clear();
    s
}

/// A headless GPU, a host that draws drags without the edge filter (as the window on a CPU
/// rasteriser) and egui-wgpu's renderer for the textures.
fn gpu_and_host() -> (Gpu, ViewHost, egui_wgpu::Renderer) {
    let gpu = Gpu::headless().expect("a graphics adapter (see README: mesa-vulkan-drivers)");
    let mut host = ViewHost::for_target(&gpu.device, Antialiasing::Fxaa, FORMAT);
    host.set_interactive_unfiltered(true);
    let textures =
        egui_wgpu::Renderer::new(&gpu.device, FORMAT, egui_wgpu::RendererOptions::default());
    (gpu, host, textures)
}

fn target(gpu: &Gpu) -> wgpu::Texture {
    texture(gpu, [W, H], wgpu::TextureUsages::COPY_DST)
}

fn read(gpu: &Gpu, texture: &wgpu::Texture) -> Vec<u8> {
    let mut encoder = gpu.device.create_command_encoder(&Default::default());
    let readback = Readback::record(&gpu.device, &mut encoder, texture);
    gpu.queue.submit([encoder.finish()]);
    readback.read(&gpu.device).expect("readback")
}

/// The host with unfiltered drags: a drag frame draws the picture again without the edge
/// filter (hard edges: close to the filtered picture, not the same), a drag frame with nothing
/// new draws nothing, and the frame the drag ends draws the filtered picture again, byte for
/// byte the one before the drag.
#[test]
fn a_drag_skips_the_edge_filter_and_its_end_restores_it() {
    let (gpu, mut host, mut textures) = gpu_and_host();
    let (device, queue) = (&gpu.device, &gpu.queue);
    assert!(host.interactive_unfiltered());
    let mut s = laid_out_seed();
    let mut draw = |s: &mut ViewerState, interacting: bool| {
        s.view.interacting = interacting;
        let mut encoder = device.create_command_encoder(&Default::default());
        let drew = host.draw(device, queue, &mut encoder, &mut textures, s, 1.0);
        queue.submit([encoder.finish()]);
        let texture = host.texture().expect("drawn");
        (drew, read(&gpu, texture))
    };
    let (drew, filtered) = draw(&mut s, false);
    assert!(drew);
    let (drew, dragged) = draw(&mut s, true);
    assert!(drew, "the drag's first frame draws the unfiltered picture");
    assert_eq!(
        filtered.len(),
        dragged.len(),
        "the same size: full resolution"
    );
    let mean = filtered
        .iter()
        .zip(&dragged)
        .map(|(a, b)| f64::from(a.abs_diff(*b)))
        .sum::<f64>()
        / filtered.len() as f64;
    assert!(
        filtered != dragged && mean < 1.5,
        "unfiltered: other edges, the same picture (mean difference {mean:.2} per channel)"
    );
    assert!(
        !draw(&mut s, true).0,
        "nothing new in the drag: nothing drawn"
    );
    let (drew, after) = draw(&mut s, false);
    assert!(drew, "the frame the drag ends draws the filtered picture");
    assert!(after == filtered, "the filtered picture again");
}

/// The host's picture changes only inside the rectangles its change names: over steps of the
/// platform (moves and turns, tensions and so colours changing with them), drawn with the edge
/// filter (as the timeline plays) and without (as during a drag), every pixel that differs from
/// the picture before lies in one of them; they leave four fifths of the view out, and a new camera or
/// the filter switched on or off changes everything, as does every frame at a reduced drag scale.
#[test]
fn the_picture_changes_only_where_its_change_says() {
    let (gpu, mut host, mut textures) = gpu_and_host();
    let (device, queue) = (&gpu.device, &gpu.queue);
    let ctx = egui::Context::default();
    let mut s = ViewerState::seed();
    let mut last: Option<Vec<u8>> = None;
    let (mut bounded, mut everything) = (0, 0);
    for k in 0..14u32 {
        let t = f64::from(k);
        // Frames 0..6 filtered, 7..13 a drag (7: the filter switched off); frame 10 orbits.
        s.inputs.pose.position = [
            0.3 * (0.7 * t).sin(),
            0.25 * (1.1 * t).cos(),
            1.2 + 0.04 * t,
        ];
        s.inputs.pose.rpy_deg = [3.0 * (0.9 * t).sin(), 2.0 * (1.3 * t).cos(), 5.0 * t];
        if k == 10 {
            s.camera.azimuth_deg += 4.0;
        }
        run_viewer(&ctx, &mut s, None).textures_delta.clear();
        s.view.interacting = k >= 7;
        let mut encoder = device.create_command_encoder(&Default::default());
        assert!(host.draw(device, queue, &mut encoder, &mut textures, &mut s, 1.0));
        queue.submit([encoder.finish()]);
        let texture = host.texture().expect("drawn");
        let width = texture.width();
        let picture = read(&gpu, texture);
        match (host.change(), &last) {
            (PictureChange::Within(rects), Some(before)) => {
                bounded += 1;
                let inside = |x: u32, y: u32| {
                    rects
                        .iter()
                        .any(|r| x >= r[0] && x < r[0] + r[2] && y >= r[1] && y < r[1] + r[3])
                };
                let mut outside = 0;
                for (i, (p, q)) in picture.chunks(4).zip(before.chunks(4)).enumerate() {
                    let (x, y) = (i as u32 % width, i as u32 / width);
                    if p != q && !inside(x, y) {
                        outside += 1;
                    }
                }
                assert_eq!(outside, 0, "frame {k}: pixels changed outside {rects:?}");
                let area: u32 = rects.iter().map(|r| r[2] * r[3]).sum();
                let all = picture.len() as u32 / 4;
                assert!(
                    area < all / 5 && !rects.is_empty(),
                    "frame {k}: {area} of {all} pixels named"
                );
            }
            (PictureChange::Within(_), None) => panic!("the first picture changes everything"),
            (PictureChange::Everything, _) => {
                everything += 1;
                assert!(
                    [0, 7, 10].contains(&k),
                    "frame {k}: everything changed (the same camera and filter)"
                );
            }
        }
        last = Some(picture);
    }
    assert_eq!((bounded, everything), (11, 3));
    // At a reduced drag scale egui stretches the picture over the view: its pixels are not the
    // window's, so every drag frame changes everything.
    let mut scaled = ViewHost::for_target(device, Antialiasing::Fxaa, FORMAT);
    scaled.set_interactive_scale(0.5);
    for k in 0..3 {
        s.inputs.pose.position[2] = 1.0 + 0.05 * f64::from(k);
        run_viewer(&ctx, &mut s, None).textures_delta.clear();
        s.view.interacting = true;
        let mut encoder = device.create_command_encoder(&Default::default());
        assert!(scaled.draw(device, queue, &mut encoder, &mut textures, &mut s, 1.0));
        queue.submit([encoder.finish()]);
        assert_eq!(scaled.change(), PictureChange::Everything, "frame {k}");
    }
}

/// Frames of a scripted drag (the platform moved, the 3D view drawn unfiltered as the window does
/// during a drag, then a frame after it ends and one where nothing changes), each painted by a
/// compositor that keeps its canvas and by a new one that paints everything: the same pixels.
#[test]
fn painting_only_the_damage_gives_the_picture_painting_everything_gives() {
    let (gpu, mut host, mut textures) = gpu_and_host();
    let (device, queue) = (&gpu.device, &gpu.queue);
    let mut kept = Compositor::new(device, FORMAT);
    let mut whole;
    let (a, b) = (target(&gpu), target(&gpu));
    let ctx = egui::Context::default();
    ctx.set_visuals(egui::Visuals::dark());
    let mut s = ViewerState::seed();
    let frames = 9;
    let mut damaged = Vec::new();
    let mut picture_px = Vec::new();
    let mut shapes = Vec::new();
    for k in 0..frames {
        // Moved in frames 2..6 (the drag), then released, then a frame with no change.
        if (2..7).contains(&k) {
            s.inputs.pose.position[2] = 1.0 + 0.05 * f64::from(k);
            s.inputs.pose.rpy_deg[2] = 3.0 * f64::from(k);
        }
        let output = run_viewer(&ctx, &mut s, Some(f64::from(k) / 60.0));
        shapes.push(output.shapes.len());
        s.view.interacting = (2..7).contains(&k);
        let ppp = output.pixels_per_point;
        let before = s.view.texture;
        let mut encoder = device.create_command_encoder(&Default::default());
        let drew = host.draw(device, queue, &mut encoder, &mut textures, &mut s, ppp);
        queue.submit([encoder.finish()]);
        let mut delta = output.textures_delta;
        let new_texels = cdpr::ui::compose::changes_texels(&delta);
        for (id, d) in delta.set.drain() {
            for img in &d {
                textures.update_texture(device, queue, id, img);
            }
        }
        let change = picture_change(&host, drew, s.view.texture != before);
        if let PictureChange::Within(rects) = change {
            picture_px.push(rects.iter().map(|r| r[2] * r[3]).sum::<u32>());
        } else {
            picture_px.push(u32::MAX);
        }
        // A new canvas every frame (zeroed): nothing it shows comes from an earlier frame, so a
        // pixel the kept canvas leaves alone, or one neither resets (under an opaque panel),
        // must come out the same from painting alone.
        whole = Compositor::new(device, FORMAT);
        for (c, change) in [(&mut kept, change), (&mut whole, PictureChange::Everything)] {
            c.prepare(
                device,
                &output.shapes,
                ppp,
                [W, H],
                new_texels,
                s.view.viewport,
                change,
            );
        }
        let area: u32 = kept.damage().iter().map(|r| r[2] * r[3]).sum();
        damaged.push(area);
        assert_eq!(whole.damage(), &[[0, 0, W, H]]);
        // The kept canvas tessellates only the shapes its damage shows.
        let mut painted = output.shapes.clone();
        kept.retain_painted(&mut painted, ppp);
        assert!(area == 0 || !painted.is_empty());
        let jobs_kept = ctx.tessellate(painted, ppp);
        let jobs = ctx.tessellate(output.shapes, ppp);
        let mut encoder = device.create_command_encoder(&Default::default());
        for (c, t, jobs) in [(&mut kept, &a, &jobs_kept), (&mut whole, &b, &jobs)] {
            c.paint(
                device,
                queue,
                &mut encoder,
                &textures,
                &host,
                s.view.texture,
                jobs,
                ppp,
                Some(t),
            );
        }
        queue.submit([encoder.finish()]);
        for id in delta.free.drain() {
            textures.free_texture(&id);
        }
        let (pa, pb) = (read(&gpu, &a), read(&gpu, &b));
        let differ = pa
            .chunks(4)
            .zip(pb.chunks(4))
            .filter(|(p, q)| p != q)
            .count();
        assert_eq!(
            differ, 0,
            "frame {k}: {differ} pixels differ (damage {area} pixels)"
        );
    }
    // The drag's first frame repaints the whole 3D view (drawn unfiltered now) and a few rows of
    // the panel, not the whole window, where shapes were added or removed (it shows other
    // overlays: every later shape at another index). In the later drag frames the picture changes
    // only along the platform's cables (a fifth of the view at most: the colour bar, the status
    // box, the frame's posts and the floor stay); the cable numbers and the panel's rows that
    // changed with them are repainted too, under half the window in all. The frame with no change
    // repaints nothing.
    assert_ne!(
        shapes[1], shapes[2],
        "the first drag frame has another number of shapes"
    );
    let window = W * H;
    let view = s.view.viewport.expect("a 3D view");
    let view_px = (view.width() * view.height()) as u32;
    assert!(
        damaged[2] < window * 9 / 10 && damaged[2] > view_px,
        "frame 2 damaged {} of {window} pixels",
        damaged[2]
    );
    assert_eq!(
        picture_px[2],
        u32::MAX,
        "the first unfiltered picture changes everywhere"
    );
    for k in 3..7 {
        assert!(
            picture_px[k] < view_px / 5 && picture_px[k] > view_px / 50,
            "frame {k}: the picture changed in {} of {view_px} pixels",
            picture_px[k]
        );
        assert!(
            damaged[k] < window / 2,
            "frame {k} damaged {} of {window} pixels",
            damaged[k]
        );
    }
    assert_eq!(
        picture_px[7],
        u32::MAX,
        "the filtered picture after the drag"
    );
    assert_eq!(picture_px[8], 0, "the same picture");
    assert_eq!(
        damaged[frames as usize - 1],
        0,
        "nothing changed in the last frame"
    );
}

/// The window's path to the screen on a CPU rasteriser (`src/app/present.rs`): a canvas's damage
/// read back into an image that keeps earlier frames. An image one frame old gets this frame's
/// rectangles, two frames old the last two frames', of unknown age all of it; each way it ends
/// equal to the canvas. A width that is not a multiple of 64 pixels pads the staging rows.
#[test]
fn the_damage_read_back_brings_an_image_up_to_date() {
    use cdpr::render::readback::DamageReadback;
    let gpu = Gpu::headless().expect("a graphics adapter (see README: mesa-vulkan-drivers)");
    let (device, queue) = (&gpu.device, &gpu.queue);
    let (w, h) = (70u32, 9u32);
    let canvas = texture(&gpu, [w, h], wgpu::TextureUsages::COPY_DST);
    // Fills `rect` of the canvas with a pattern of `seed`.
    let fill = |rect: [u32; 4], seed: u8| {
        let [x, y, rw, rh] = rect;
        let data: Vec<u8> = (0..4 * rw * rh)
            .map(|i| (i as u8).wrapping_mul(7).wrapping_add(seed))
            .collect();
        queue.write_texture(
            wgpu::TexelCopyTextureInfo {
                texture: &canvas,
                mip_level: 0,
                origin: wgpu::Origin3d { x, y, z: 0 },
                aspect: wgpu::TextureAspect::All,
            },
            &data,
            wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(4 * rw),
                rows_per_image: None,
            },
            wgpu::Extent3d {
                width: rw,
                height: rh,
                depth_or_array_layers: 1,
            },
        );
    };
    let mut readback = DamageReadback::default();
    // One frame: `damage` painted with `seed`, read back into `image` of `age`.
    let mut frame = |damage: &[[u32; 4]], seed: u8, age: u8, image: &mut Vec<u8>| {
        for &r in damage {
            fill(r, seed);
        }
        let mut encoder = device.create_command_encoder(&Default::default());
        readback.record(device, &mut encoder, &canvas, damage);
        queue.submit([encoder.finish()]);
        readback
            .read(device, age, image, [w, h])
            .expect("read back")
    };
    let whole = [0, 0, w, h];
    let mut first = vec![0u8; (4 * w * h) as usize];
    // The first frame: all of it, whatever the damage said.
    assert_eq!(frame(&[whole], 1, 1, &mut first), vec![whole]);
    assert_eq!(first, read(&gpu, &canvas));
    // Age 1: this frame's rectangle alone, and the image is the canvas again.
    let mut second = first.clone();
    let a = [3, 2, 5, 4];
    assert_eq!(frame(&[a], 2, 1, &mut second), vec![a]);
    assert_eq!(second, read(&gpu, &canvas));
    assert_ne!(second, first);
    // Age 2 (an image that missed the last frame: `first`): both frames' rectangles.
    let b = [60, 5, 10, 4];
    let mut old = first.clone();
    let written = frame(&[b], 3, 2, &mut old);
    assert_eq!(written.len(), 2, "{written:?}");
    assert_eq!(old, read(&gpu, &canvas));
    // Age 0 (unknown contents): everything.
    let mut blank = vec![0u8; (4 * w * h) as usize];
    assert_eq!(frame(&[], 4, 0, &mut blank), vec![whole]);
    assert_eq!(blank, read(&gpu, &canvas));
}

/// Opaque rectangles — square and rounded corners, at fractional positions, at 1, 1.5 and 2
/// pixels a point, under translucent ones and beside a translucent rectangle that must not count
/// — painted over two different leftovers with the reset skipped under what
/// `opaque_interiors` finds, and over a reset everywhere: the same pixels, so no pixel it
/// calls covered shows what was there before.
#[test]
fn what_opaque_interiors_cover_needs_no_reset() {
    use cdpr::render::egui_damage::opaque_interiors;
    use cdpr::render::egui_paint::{EguiPainter, Repaint};
    use egui::epaint::ClippedShape;
    use egui::{pos2, Color32, Rect, Shape};
    let gpu = Gpu::headless().expect("a graphics adapter (see README: mesa-vulkan-drivers)");
    let (device, queue) = (&gpu.device, &gpu.queue);
    let (w, h) = (160u32, 120u32);
    let target = texture(&gpu, [w, h], wgpu::TextureUsages::RENDER_ATTACHMENT);
    let view = target.create_view(&Default::default());
    let mut textures =
        egui_wgpu::Renderer::new(device, FORMAT, egui_wgpu::RendererOptions::default());
    let mut painter = EguiPainter::new(device, FORMAT);
    for ppp in [1.0f32, 1.5, 2.0] {
        let ctx = egui::Context::default();
        ctx.set_pixels_per_point(ppp);
        let points = egui::vec2(w as f32 / ppp, h as f32 / ppp);
        let raw = egui::RawInput {
            screen_rect: Some(Rect::from_min_size(pos2(0.0, 0.0), points)),
            ..Default::default()
        };
        let mut output = ctx.run_ui(raw, |_| {});
        for (id, d) in output.textures_delta.set.drain() {
            for img in &d {
                textures.update_texture(device, queue, id, img);
            }
        }
        let clip = Rect::from_min_size(pos2(0.0, 0.0), points);
        let shape = |s: Shape| ClippedShape {
            clip_rect: clip,
            shape: s,
            transform_after_tessellation: egui::emath::TSTransform::IDENTITY,
        };
        let rect = |x: f32, y: f32, rw: f32, rh: f32| {
            Rect::from_min_size(pos2(x / ppp, y / ppp), egui::vec2(rw / ppp, rh / ppp))
        };
        let shapes = vec![
            shape(Shape::rect_filled(
                rect(3.3, 4.6, 70.2, 50.5),
                0.0,
                Color32::from_gray(27),
            )),
            shape(Shape::rect_filled(
                rect(80.5, 6.25, 71.0, 60.0),
                9.0,
                Color32::from_rgb(40, 90, 160),
            )),
            shape(Shape::rect_filled(
                rect(20.0, 30.0, 90.0, 20.0),
                4.0,
                Color32::from_rgba_premultiplied(60, 0, 0, 120),
            )),
            shape(Shape::rect_filled(
                rect(10.7, 70.1, 120.0, 40.0),
                3.0,
                Color32::from_rgba_premultiplied(0, 60, 0, 200),
            )),
        ];
        let covered: Vec<[u32; 4]> = opaque_interiors(&shapes, ppp, [w, h], 0)
            .into_iter()
            .map(|(_, r)| r)
            .collect();
        let jobs = ctx.tessellate(shapes, ppp);
        let whole = [[0, 0, w, h]];
        let mut paint = |leftover: wgpu::Color, covered: &[[u32; 4]]| {
            let mut encoder = device.create_command_encoder(&Default::default());
            painter.paint(
                device,
                queue,
                &mut encoder,
                &textures,
                &view,
                wgpu::LoadOp::Clear(leftover),
                &jobs,
                [w, h],
                ppp,
                None,
                Some(Repaint {
                    rects: &whole,
                    background: Color32::from_rgb(26, 26, 31),
                    covered,
                }),
            );
            queue.submit([encoder.finish()]);
            read(&gpu, &target)
        };
        let magenta = wgpu::Color {
            r: 1.0,
            g: 0.0,
            b: 1.0,
            a: 1.0,
        };
        let reset = paint(magenta, &[]);
        let over_magenta = paint(magenta, &covered);
        let over_green = paint(wgpu::Color::GREEN, &covered);
        let differ =
            |a: &[u8], b: &[u8]| a.chunks(4).zip(b.chunks(4)).filter(|(p, q)| p != q).count();
        assert_eq!(differ(&reset, &over_magenta), 0, "at {ppp}");
        assert_eq!(differ(&reset, &over_green), 0, "at {ppp}");
        // And the leftovers do reach what is not covered.
        assert!(differ(&paint(magenta, &whole), &reset) > 1000, "at {ppp}");
        // The two opaque rectangles, the rounded one as two.
        assert_eq!(covered.len(), 3, "at {ppp}: {covered:?}");
    }
}

/// The 3D view drawn frame after frame by one host, as the window does (a drag with the camera
/// still: the background and the floor come from the backdrop, the floor before the meshes; an
/// orbit frame; a frame with the edge filter), and each frame by a new host that draws
/// everything in the usual order: the same pixels, and the backdrop used where it should be.
#[test]
fn the_backdrop_gives_the_pixels_drawing_everything_gives() {
    let gpu = Gpu::headless().expect("a graphics adapter (see README: mesa-vulkan-drivers)");
    let (device, queue) = (&gpu.device, &gpu.queue);
    let new_host = || {
        let mut host = ViewHost::for_target(device, Antialiasing::Fxaa, FORMAT);
        host.set_interactive_unfiltered(true);
        host
    };
    let mut kept = new_host();
    let mut textures =
        egui_wgpu::Renderer::new(device, FORMAT, egui_wgpu::RendererOptions::default());
    let mut s = laid_out_seed();
    // (pose z, camera azimuth, dragging, the backdrop used by the kept host)
    let frames = [
        (1.0, -62.0, true, false),
        (1.1, -62.0, true, true),
        (1.2, -62.0, true, true),
        (1.3, -50.0, true, false),
        (1.25, -50.0, true, true),
        // The drag's end: the filtered picture draws the world axes, which lie on the floor,
        // round again (the drag drew them with the coarse cylinder), so not from the backdrop.
        (1.25, -50.0, false, false),
        (0.9, -50.0, false, true),
    ];
    for (k, &(z, azimuth, dragging, backdrop)) in frames.iter().enumerate() {
        s.inputs.pose.position[2] = z;
        s.camera.azimuth_deg = azimuth;
        s.update();
        s.view.interacting = dragging;
        let mut draw = |host: &mut ViewHost, s: &mut ViewerState| {
            let mut encoder = device.create_command_encoder(&Default::default());
            assert!(host.draw(device, queue, &mut encoder, &mut textures, s, 1.0));
            queue.submit([encoder.finish()]);
            read(&gpu, host.texture().expect("drawn"))
        };
        let a = draw(&mut kept, &mut s);
        assert_eq!(kept.used_backdrop(), backdrop, "frame {k}");
        let mut fresh = new_host();
        let b = draw(&mut fresh, &mut s);
        assert!(!fresh.used_backdrop());
        let differ = a.chunks(4).zip(b.chunks(4)).filter(|(p, q)| p != q).count();
        assert_eq!(differ, 0, "frame {k}: {differ} pixels differ");
    }
}
