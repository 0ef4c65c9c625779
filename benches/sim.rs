//! Simulation benchmark: 10 s of simulated time at dt = 0.5 ms (20,000 RK4 steps, 80,000 force
//! evaluations) of seed8 (8 cables, 150 kg, 6 mm Dyneema) holding a tilted pose from a start
//! 2 mm off it, with each controller; one thread. The target: ≤ 20 ms (≥ 500× real time).
//!
//! The MuJoCo anchor (`benches/mujoco_sim.py`, same body, cables as spatial tendons with a
//! `springlength` dead band) runs when `CDPR_MUJOCO_PYTHON` names a Python with `mujoco`
//! installed; the bench then prints both medians and their ratio from the same run.

use std::process::Command;
use std::time::{Duration, Instant};

use cdpr::core::model_file::builtin_robot;
use cdpr::core::sim::{
    simulate, BodyState, Controller, Gains, Hold, Plan, RunOptions, SimModel, SimOptions,
};
use cdpr::core::tension::TensionMethod;
use cdpr::core::{Pose, Wrench};
use criterion::Criterion;
use nalgebra::Vector3;

fn run_once(controller: Controller, control_dt: f64) -> f64 {
    let robot = builtin_robot("seed8").expect("seed8");
    let model = SimModel::new(&robot, SimOptions::default()).expect("model");
    let pose = Pose::from_rpy_deg([0.5, -0.3, 1.4], [5.0, -3.0, 10.0]).expect("pose");
    let hold = Hold {
        pose,
        duration: 10.0,
    };
    let mut plan = Plan::new(&hold, &robot, Wrench::zero(), TensionMethod::ExactQp);
    let start =
        BodyState::at_rest(&pose.perturbed(&Vector3::new(0.002, 0.0, 0.0), &Vector3::zeros()));
    let r = simulate(
        &model,
        &mut plan,
        &controller,
        &RunOptions {
            duration: 10.0,
            sample_dt: 0.01,
            control_dt,
            initial: Some(start),
        },
    )
    .expect("simulate");
    r.final_position_error
}

fn median_ms(f: impl Fn() -> f64, runs: usize) -> f64 {
    let mut t: Vec<f64> = (0..runs)
        .map(|_| {
            let start = Instant::now();
            std::hint::black_box(f());
            start.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[runs / 2]
}

fn main() {
    let mut c = Criterion::default()
        .configure_from_args()
        .sample_size(20)
        .measurement_time(Duration::from_secs(8));
    let mut g = c.benchmark_group("simulate seed8 10 s, dt 0.5 ms, rk4");
    g.bench_function("lengths (hold)", |b| {
        b.iter(|| run_once(Controller::Lengths, 0.5e-3))
    });
    g.bench_function("tensions (hold)", |b| {
        b.iter(|| run_once(Controller::Tensions, 0.5e-3))
    });
    g.bench_function("computed-torque, control 1 ms", |b| {
        b.iter(|| run_once(Controller::ComputedTorque(Gains::default()), 1e-3))
    });
    g.finish();
    c.final_summary();

    let Ok(python) = std::env::var("CDPR_MUJOCO_PYTHON") else {
        return;
    };
    let ours = median_ms(|| run_once(Controller::Lengths, 0.5e-3), 21);
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/benches/mujoco_sim.py");
    let out = Command::new(&python)
        .arg(script)
        .arg(env!("CARGO_BIN_EXE_cdpr"))
        .output();
    match out {
        Ok(out) if out.status.success() => {
            let text = String::from_utf8_lossy(&out.stdout);
            print!("{text}");
            let mujoco = text
                .lines()
                .find_map(|l| l.strip_prefix("mujoco_rollout_ms "))
                .and_then(|v| v.trim().parse::<f64>().ok());
            println!("cdpr lengths (hold), same run: median {ours:.2} ms");
            if let Some(m) = mujoco {
                println!("ratio MuJoCo rollout / cdpr: {:.1}x", m / ours);
            }
        }
        Ok(out) => eprintln!(
            "the MuJoCo anchor failed: {}",
            String::from_utf8_lossy(&out.stderr)
        ),
        Err(e) => eprintln!("cannot run {python}: {e}"),
    }
}
