//! Collision checks and planning among obstacles (`core::room`): seed8 in a scene of 20 boxes
//! (racks along the walls, pallets, pillars), the fast verdict `is_free` (the planner's validity
//! check) and the full report `check` (every distance) per pose at random poses, also with a
//! mesh obstacle (assets/rooms/tank.toml: its tree) beside the boxes; one certified
//! sweep of a 1 m move; and `cdpr plan`'s whole computation on assets/tasks/warehouse.toml.

use std::hint::black_box;

use cdpr::core::kinematics::ik;
use cdpr::core::model_file::builtin_robot;
use cdpr::core::request::plan::PlanSettings;
use cdpr::core::request::planning::{compute, PlanningRequest};
use cdpr::core::room::sweep::sweep;
use cdpr::core::room::{check, is_free, Obstacle, Room};
use cdpr::core::{CableState, Pose};
use criterion::{criterion_group, criterion_main, Criterion};

/// Twenty boxes round the seed8 cell: eight racks along the walls, eight pallets on the floor,
/// four pillars.
fn warehouse() -> Room {
    let mut obstacles = Vec::new();
    for k in 0..8 {
        let t = -2.6 + 0.75 * k as f64;
        let (c, s) = if k % 2 == 0 {
            ([t, -3.2, 0.8], [0.6, 0.5, 1.6])
        } else {
            ([3.2, t, 0.8], [0.5, 0.6, 1.6])
        };
        obstacles.push(Obstacle::new(&format!("rack {k}"), c, s, [0.0; 3]).expect("box"));
    }
    for k in 0..8 {
        let (x, y) = (-2.0 + 1.3 * (k % 4) as f64, if k < 4 { 1.8 } else { -1.8 });
        obstacles.push(
            Obstacle::new(
                &format!("pallet {k}"),
                [x, y, 0.1],
                [0.8, 1.0, 0.2],
                [0.0, 0.0, 10.0 * k as f64],
            )
            .expect("box"),
        );
    }
    for (k, (x, y)) in [(-2.8, 2.8), (2.8, 2.8), (-2.8, -2.8), (2.8, -2.8)]
        .into_iter()
        .enumerate()
    {
        obstacles.push(
            Obstacle::new(
                &format!("pillar {k}"),
                [x, y, 1.5],
                [0.2, 0.2, 3.0],
                [0.0; 3],
            )
            .expect("box"),
        );
    }
    Room {
        obstacles,
        clearance: 0.05,
    }
}

fn bench(c: &mut Criterion) {
    let robot = builtin_robot("seed8").expect("seed8");
    let room = warehouse();
    let poses: Vec<Pose> = (0..64)
        .map(|k| {
            let f = k as f64 / 64.0;
            Pose::from_rpy_deg(
                [2.0 * (6.0 * f).sin(), 2.0 * (5.0 * f).cos(), 0.9 + 1.5 * f],
                [0.0, 0.0, 20.0 * (3.0 * f).sin()],
            )
            .expect("pose")
        })
        .collect();
    let states: Vec<CableState> = poses.iter().map(|p| ik(&robot, p).expect("ik")).collect();
    let mut g = c.benchmark_group("room");
    let mut k = 0;
    g.bench_function("is_free, seed8 among 20 boxes", |b| {
        b.iter(|| {
            k = (k + 1) % poses.len();
            black_box(is_free(&robot, &poses[k], &states[k], &room))
        })
    });
    g.bench_function("check (every distance), seed8 among 20 boxes", |b| {
        b.iter(|| {
            k = (k + 1) % poses.len();
            black_box(check(&robot, &poses[k], &states[k], &room).min_clearance)
        })
    });
    // The same 20 boxes and the tank of assets/rooms/tank.toml (a 192-triangle mesh) beside
    // them, next to the platform's path.
    let mut with_mesh = room.clone();
    with_mesh.merge(
        Room::read(
            &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/rooms/tank.toml"),
        )
        .expect("the tank"),
    );
    g.bench_function(
        "is_free, seed8 among 20 boxes and a 192-triangle mesh",
        |b| {
            b.iter(|| {
                k = (k + 1) % poses.len();
                black_box(is_free(&robot, &poses[k], &states[k], &with_mesh))
            })
        },
    );
    g.bench_function(
        "check (every distance), 20 boxes and a 192-triangle mesh",
        |b| {
            b.iter(|| {
                k = (k + 1) % poses.len();
                black_box(check(&robot, &poses[k], &states[k], &with_mesh).min_clearance)
            })
        },
    );
    let (a, bpose) = (
        Pose::from_position(nalgebra::Vector3::new(-0.5, 0.0, 1.5)),
        Pose::from_position(nalgebra::Vector3::new(0.5, 0.0, 1.5)),
    );
    g.bench_function("certified sweep of a 1 m move", |b| {
        b.iter(|| black_box(sweep(&robot, &room, &a, &bpose, 1e-4).expect("sweep")))
    });
    g.sample_size(10);
    let task = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/tasks/warehouse.toml");
    g.bench_function(
        "cdpr plan, assets/tasks/warehouse.toml (search, shortcuts, timing)",
        |b| {
            b.iter(|| {
                let request = PlanningRequest {
                    plan: PlanSettings {
                        task: Some(task.clone()),
                        ..PlanSettings::default()
                    },
                    seed: Some(3),
                    dt: Some(0.01),
                    ..PlanningRequest::default()
                };
                black_box(compute(&request, None).expect("plans").plan.length)
            })
        },
    );
    // The same with every candidate's timing verified by simulation on the elastic cables.
    g.bench_function(
        "cdpr plan --verify-simulation, assets/tasks/warehouse.toml",
        |b| {
            b.iter(|| {
                let request = PlanningRequest {
                    plan: PlanSettings {
                        task: Some(task.clone()),
                        verify_simulation: true,
                        ..PlanSettings::default()
                    },
                    seed: Some(3),
                    dt: Some(0.01),
                    ..PlanningRequest::default()
                };
                black_box(compute(&request, None).expect("plans").plan.length)
            })
        },
    );
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
