//! Offscreen rendering benchmarks at 1280×720: one frame (draw + readback, with and without the
//! egui legend) and the whole snapshot (build the scene, render, read back, encode the PNG).
//! Prints the adapter it ran on. `cargo bench --bench render`.

use criterion::{criterion_group, criterion_main, Criterion};

use cdpr::core::model_file::load_robot;
use cdpr::core::tension::TensionMethod;
use cdpr::core::{assess, Pose, Scenario};
use cdpr::render::offscreen::SnapshotView;
use cdpr::render::scene::Layers;
use cdpr::render::{encode_png, Offscreen, Scene, SceneStyle, SnapshotRequest, ViewPreset};

fn bench_render(c: &mut Criterion) {
    let robot = load_robot("seed8").expect("seed8");
    let pose = Pose::from_rpy_deg([0.0, 0.0, 1.0], [0.0; 3]).expect("pose");
    let assessment = assess(&Scenario {
        gravity: true,
        method: TensionMethod::Qp,
        ..Scenario::new(robot, pose)
    });
    let mut off = match Offscreen::new() {
        Ok(o) => o,
        Err(e) => panic!("the render bench needs a graphics adapter: {e}"),
    };
    println!("adapter: {}", off.gpu().adapter_name());
    let size = [1280, 720];
    let scene =
        Scene::build(&assessment, &Layers::default(), &SceneStyle::default()).expect("scene");
    let camera = SnapshotView::Preset(ViewPreset::Iso).camera(&scene, 1280.0 / 720.0);

    let mut group = c.benchmark_group("render_1280x720");
    group.sample_size(20);
    group.bench_function("frame_draw_readback", |b| {
        b.iter(|| off.render(&scene, &camera, size, false).expect("render"));
    });
    group.bench_function("frame_draw_overlay_readback", |b| {
        b.iter(|| off.render(&scene, &camera, size, true).expect("render"));
    });
    group.bench_function("snapshot_end_to_end", |b| {
        b.iter(|| {
            let image = off
                .snapshot(&SnapshotRequest {
                    assessment: &assessment,
                    layers: Layers::default(),
                    style: SceneStyle::default(),
                    view: SnapshotView::Preset(ViewPreset::Iso),
                    size,
                    overlay: true,
                })
                .expect("snapshot");
            encode_png(&image).expect("png")
        });
    });
    group.finish();
}

criterion_group!(benches, bench_render);
criterion_main!(benches);
