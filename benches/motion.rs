//! Motion benchmarks on the pick-and-place of assets/tasks/pick_place.toml (seed8, 150 kg,
//! 10 … 3000 N, winch limits 2 m/s and 5 m/s²): one sample (trajectory state, IK, cable rates,
//! inverse dynamics and `exact-qp`), the whole 3-segment task sampled at 1 kHz, and the
//! time-optimal planner with 1000 grid intervals per segment (with and without the winch limits,
//! and verified by simulation on the elastic cables).

use std::hint::black_box;

use cdpr::core::model_file::builtin_robot;
use cdpr::core::trajectory::{
    plan, sample, Path, Plan, Profile, SampleOptions, Sampler, Task, Trajectory,
};
use cdpr::core::{PlannedMotion, Robot};
use criterion::{criterion_group, criterion_main, Criterion};

fn task() -> Task {
    Task::from_toml(
        include_str!("../assets/tasks/pick_place.toml"),
        "pick_place.toml",
    )
    .expect("the task file reads")
}

fn setup() -> (Robot, Path, Task) {
    let task = task();
    let mut robot = builtin_robot("seed8").expect("seed8");
    robot
        .set_all_limits(task.tension_min, task.tension_max)
        .expect("limits");
    let path = Path::new(task.poses().expect("poses")).expect("path");
    (robot, path, task)
}

fn timed(robot: &Robot, path: &Path, profile: &Profile) -> Trajectory {
    match plan(robot, path, profile).expect("plan") {
        Plan::Timed(t, _) => t,
        Plan::Infeasible(i) => panic!("{}", i.reason),
    }
}

fn motion(c: &mut Criterion) {
    let (robot, path, task) = setup();
    let profile = task.to_profile().expect("profile");
    let traj = timed(&robot, &path, &profile);
    let opts = SampleOptions {
        winch: task.winch_limits(),
        ..SampleOptions::default()
    };
    eprintln!(
        "time-optimal pick-and-place: {:.4} s ({:?} s per segment)",
        traj.duration(),
        traj.segment_durations()
    );
    let n = robot.n_cables();
    let mut sampler = Sampler::new(&robot, &opts);
    let (mut l, mut v, mut a, mut t) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let times: Vec<f64> = (0..1000)
        .map(|k| traj.duration() * k as f64 / 1000.0)
        .collect();
    let states: Vec<_> = times.iter().map(|&t| traj.state_at(t)).collect();
    let mut k = 0;
    c.bench_function(
        "sample: IK + cable rates + inverse dynamics + exact-qp",
        |b| {
            b.iter(|| {
                k = (k + 1) % states.len();
                black_box(sampler.evaluate(&states[k], &mut l, &mut v, &mut a, &mut t))
            })
        },
    );
    let mut k = 0;
    c.bench_function("sample incl. the trajectory state", |b| {
        b.iter(|| {
            k = (k + 1) % times.len();
            let st = traj.state_at(times[k]);
            black_box(sampler.evaluate(&st, &mut l, &mut v, &mut a, &mut t))
        })
    });
    let quintic = timed(
        &robot,
        &path,
        &Profile::Quintic {
            durations: vec![1.5, 3.0, 1.5],
        },
    );
    c.bench_function(
        "pick-and-place sampled at 1 kHz (time-optimal, ~3 s)",
        |b| b.iter(|| black_box(sample(&robot, &traj, &opts).expect("sample"))),
    );
    c.bench_function("pick-and-place sampled at 1 kHz (quintic, 6 s)", |b| {
        b.iter(|| black_box(sample(&robot, &quintic, &opts).expect("sample")))
    });
    let mut group = c.benchmark_group("time-optimal");
    group.sample_size(20);
    group.bench_function("3 segments x 1000 intervals, winch limits", |b| {
        b.iter(|| black_box(plan(&robot, &path, &profile).expect("plan")))
    });
    // The same, verified by simulation on the robot's elastic cables (core::executable): the
    // plan, the smoothing and one simulation of 3.86 s (one round for this task), beside the
    // rigid plan above in the same run.
    let winch = cdpr::core::executable::winch_limits_of(&profile);
    let verify = cdpr::core::executable::VerifyOptions::default();
    group.bench_function(
        "3 segments x 1000 intervals, winch limits, verified by simulation",
        |b| {
            b.iter(|| {
                black_box(
                    cdpr::core::executable::plan_verified(&robot, &path, &profile, winch, &verify)
                        .expect("plan"),
                )
            })
        },
    );
    let mut free = task.clone();
    free.cable_speed_max = None;
    free.cable_accel_max = None;
    let free = free.to_profile().expect("profile");
    group.bench_function("3 segments x 1000 intervals, tensions only", |b| {
        b.iter(|| black_box(plan(&robot, &path, &free).expect("plan")))
    });
    // The problem of benches/anchors/toppra_seed6.py (the toppra anchor): seed6, translations only.
    let mut seed6 = builtin_robot("seed6").expect("seed6");
    seed6
        .set_all_limits(Some(10.0), Some(3000.0))
        .expect("limits");
    let p6 = Path::new(
        [
            [-0.6, -0.8, 0.7],
            [-0.6, -0.8, 1.6],
            [0.6, 0.4, 1.6],
            [0.6, 0.4, 0.7],
        ]
        .iter()
        .map(|p| cdpr::core::Pose::from_rpy_deg(*p, [0.0; 3]).expect("pose"))
        .collect(),
    )
    .expect("path");
    let to6 = Profile::TimeOptimal(Default::default());
    eprintln!(
        "seed6 anchor problem: {:.4} s",
        timed(&seed6, &p6, &to6).duration()
    );
    group.bench_function("seed6 anchor problem (3 x 1000 intervals)", |b| {
        b.iter(|| black_box(plan(&seed6, &p6, &to6).expect("plan")))
    });
    group.finish();
}

criterion_group!(benches, motion);
criterion_main!(benches);
