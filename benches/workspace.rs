//! Workspace benchmark: seed8's wrench-feasible workspace on a 64³ grid over its frame at one
//! orientation (feasibility only, the 150 kg load), on ONE thread, with the exact method and with
//! clarabel; and the full per-point analysis (margin, closure, interference) on the same grid (the
//! issue's target: ≤ 0.6 s, ≤ 2 µs per point).

use std::time::Duration;

use cdpr::core::model_file::builtin_robot;
use cdpr::core::workspace::{explore, FeasibilityMethod, WorkspaceGrid, WorkspaceOptions};
use criterion::{criterion_group, criterion_main, Criterion};

fn bench(c: &mut Criterion) {
    let robot = builtin_robot("seed8").expect("seed8");
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("pool");
    let run = |grid: &WorkspaceGrid, options: &WorkspaceOptions| {
        pool.install(|| explore(&robot, grid, options, 16_384, &|_| {}, |_| Ok::<(), ()>(())))
            .expect("explore")
    };
    let g64 = WorkspaceGrid::with_resolution(&robot, 64).expect("grid");
    let feasibility = WorkspaceOptions {
        margin: false,
        closure: false,
        interference: false,
        ..Default::default()
    };
    let clarabel = WorkspaceOptions {
        method: FeasibilityMethod::Clarabel,
        ..feasibility.clone()
    };
    let full = WorkspaceOptions::default();

    let mut g = c.benchmark_group("workspace seed8, 1 thread");
    g.sample_size(10).measurement_time(Duration::from_secs(5));
    g.bench_function("64^3 feasibility, exact", |b| {
        b.iter(|| run(&g64, &feasibility))
    });
    g.bench_function("64^3 margin+closure+interference, exact", |b| {
        b.iter(|| run(&g64, &full))
    });
    g.measurement_time(Duration::from_secs(30));
    g.bench_function("64^3 feasibility, clarabel", |b| {
        b.iter(|| run(&g64, &clarabel))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
