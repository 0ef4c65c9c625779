//! Solver benchmarks on one seeded set of 1000 poses of seed8 (t_min = 10 N, t_max = 3000 N, the
//! 1470 N load): IK + J_inv, pinv, every fast exact method, clarabel's QP (persistent solver with
//! updated data, and a fresh solver per problem), the public `TensionSolver` path, forward
//! kinematics and the SOCP grasp. Before the criterion groups it prints per-call p50/p99 of IK,
//! pinv, the fast methods and clarabel (one `Instant` per call, so ~20 ns of timer overhead are
//! included).

use std::hint::black_box;
use std::time::Instant;

use cdpr::core::kinematics::{ik, ik_into, CableState, FkOptions, PackedCables};
use cdpr::core::model_file::builtin_robot;
use cdpr::core::tension::fast::{FastMethod, FastTensionSolver};
use cdpr::core::tension::{pinv_tensions, ClarabelTensionSolver, TensionMethod, TensionSolver};
use cdpr::core::{fk, Pose, Robot, Wrench};
use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::{DMatrix, Vector6};

const T_MIN: f64 = 10.0;
const T_MAX: f64 = 3000.0;

/// A small deterministic generator (xorshift), so every run uses the same poses.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

fn robot() -> Robot {
    let mut r = builtin_robot("seed8").expect("seed8");
    r.set_all_limits(Some(T_MIN), Some(T_MAX)).expect("limits");
    r
}

fn poses() -> Vec<Pose> {
    let mut rng = Rng(0x5EED_0008);
    (0..1000)
        .map(|_| {
            Pose::from_rpy_deg(
                [
                    rng.range(-2.0, 2.0),
                    rng.range(-2.0, 2.0),
                    rng.range(0.6, 2.5),
                ],
                [
                    rng.range(-15.0, 15.0),
                    rng.range(-15.0, 15.0),
                    rng.range(-30.0, 30.0),
                ],
            )
            .expect("finite")
        })
        .collect()
}

/// The next index into a set of `n` problems (a compare, not a `%`: an integer division would
/// cost more than some of the solves measured).
#[inline(always)]
fn next(k: usize, n: usize) -> usize {
    if k + 1 == n {
        0
    } else {
        k + 1
    }
}

fn weight() -> Vector6<f64> {
    Vector6::new(0.0, 0.0, -1470.0, 0.0, 0.0, 0.0)
}

const FAST: [(&str, FastMethod); 5] = [
    ("exact-qp", FastMethod::ExactQp),
    ("exact-lp", FastMethod::ExactLp),
    ("barycentric", FastMethod::Barycentric),
    ("closed-form", FastMethod::ClosedForm),
    ("improved-closed-form", FastMethod::ImprovedClosedForm),
];

/// Per-call p50 and p99 of `f` over `rounds` passes of problems `0..n` (one `Instant` per call).
fn percentiles(name: &str, n: usize, rounds: usize, mut f: impl FnMut(usize)) {
    let mut t = Vec::with_capacity(rounds * n);
    for _ in 0..rounds {
        for k in 0..n {
            let t0 = Instant::now();
            f(k);
            t.push(t0.elapsed().as_nanos());
        }
    }
    t.sort_unstable();
    let q = |p: f64| t[((t.len() - 1) as f64 * p) as usize];
    eprintln!(
        "{name:>30}: p50 {} ns, p99 {} ns (per call)",
        q(0.5),
        q(0.99)
    );
}

/// The per-call distribution of every operation the criterion group measures.
fn tails(robot: &Robot, poses: &[Pose], jacobians: &[DMatrix<f64>], structures: &[DMatrix<f64>]) {
    let w = weight();
    let (lo, hi) = ([T_MIN; 8], [T_MAX; 8]);
    let packed = PackedCables::new(robot);
    let mut state = CableState::with_capacity(8);
    let n = poses.len();
    // What the two `Instant` reads cost by themselves.
    percentiles("(timer alone)", n, 20, |k| {
        black_box(k);
    });
    percentiles("ik+jinv", n, 20, |k| {
        packed.ik_into(&poses[k], &mut state).expect("ik");
        black_box(state.jacobian[(0, 0)]);
    });
    percentiles("pinv", n, 5, |k| {
        black_box(pinv_tensions(&structures[k], &w, &lo, &hi));
    });
    let mut solver = FastTensionSolver::new(8);
    let mut out = [0.0; 8];
    for (name, method) in FAST {
        percentiles(name, n, 20, |k| {
            black_box(solver.solve_into(&jacobians[k], &w, &lo, &hi, method, &mut out));
        });
    }
    let mut persistent = ClarabelTensionSolver::new();
    percentiles("clarabel-qp-persistent", n, 2, |k| {
        black_box(persistent.solve(&structures[k], &w, &lo, &hi, false));
    });
    percentiles("clarabel-qp-fresh", n, 2, |k| {
        black_box(ClarabelTensionSolver::new().solve(&structures[k], &w, &lo, &hi, false));
    });
}

fn bench(c: &mut Criterion) {
    let robot = robot();
    let poses = poses();
    let states: Vec<CableState> = poses.iter().map(|p| ik(&robot, p).expect("ik")).collect();
    // The fast solvers read J_inv (N×6); pinv and clarabel the structure matrix A = J_invᵀ.
    let jacobians: Vec<DMatrix<f64>> = states.iter().map(|s| s.jacobian.clone()).collect();
    let structures: Vec<DMatrix<f64>> = states.iter().map(CableState::structure_matrix).collect();
    tails(&robot, &poses, &jacobians, &structures);
    let w = weight();
    let wrench = Wrench::from_array([0.0, 0.0, -1470.0, 0.0, 0.0, 0.0]).expect("finite");
    let (lo, hi) = (robot.tension_min(), robot.tension_max());

    let mut g = c.benchmark_group("seed8");
    let mut k = 0;
    let mut state = CableState::with_capacity(8);
    let packed = PackedCables::new(&robot);
    g.bench_function("ik+jinv", |b| {
        b.iter(|| {
            k = next(k, poses.len());
            packed
                .ik_into(black_box(&poses[k]), &mut state)
                .expect("ik");
            black_box(state.jacobian[(0, 0)])
        })
    });
    g.bench_function("ik+jinv (packing included)", |b| {
        b.iter(|| {
            k = next(k, poses.len());
            ik_into(&robot, black_box(&poses[k]), &mut state).expect("ik");
            black_box(state.jacobian[(0, 0)])
        })
    });
    g.bench_function("pinv", |b| {
        b.iter(|| {
            k = next(k, poses.len());
            black_box(pinv_tensions(black_box(&structures[k]), &w, &lo, &hi))
        })
    });
    for (name, method) in FAST {
        let mut solver = FastTensionSolver::new(8);
        let mut out = [0.0; 8];
        g.bench_function(name, |b| {
            b.iter(|| {
                k = next(k, poses.len());
                black_box(solver.solve_into(
                    black_box(&jacobians[k]),
                    &w,
                    &lo,
                    &hi,
                    method,
                    &mut out,
                ))
            })
        });
    }
    let mut persistent = ClarabelTensionSolver::new();
    g.bench_function("clarabel-qp-persistent", |b| {
        b.iter(|| {
            k = next(k, poses.len());
            black_box(persistent.solve(black_box(&structures[k]), &w, &lo, &hi, false))
        })
    });
    g.bench_function("clarabel-qp-fresh", |b| {
        b.iter(|| {
            k = next(k, poses.len());
            black_box(ClarabelTensionSolver::new().solve(
                black_box(&structures[k]),
                &w,
                &lo,
                &hi,
                false,
            ))
        })
    });
    let mut api = TensionSolver::new();
    g.bench_function("TensionSolver::solve exact-qp", |b| {
        b.iter(|| {
            k = next(k, poses.len());
            black_box(api.solve(
                &robot,
                black_box(&states[k]),
                &wrench,
                TensionMethod::ExactQp,
            ))
        })
    });
    // What `cdpr solve --json` and Python's `robot.solve` compute in Rust for one pose: the
    // assessment, the statics of the cable model and the JSON document (the Python call adds its
    // argument parsing and the conversion to dicts; README compares the two).
    g.bench_function("solve --json document (assess, statics, JSON)", |b| {
        b.iter(|| {
            k = next(k, poses.len());
            let a = cdpr::core::assess(&cdpr::core::Scenario::new(robot.clone(), poses[k]));
            let (Some(cables), Some(solution)) = (&a.cables, &a.solution) else {
                return black_box(serde_json::Value::Null);
            };
            let statics = cdpr::core::cable::model_statics(
                &a.robot,
                cables,
                &a.pose,
                &a.wrench,
                a.method,
                solution,
                cdpr::core::cable::CableModel::Ideal,
            );
            black_box(
                cdpr::core::report::SolveReport::new(&a, &statics)
                    .and_then(|r| serde_json::to_value(r).ok())
                    .unwrap_or(serde_json::Value::Null),
            )
        })
    });
    g.sample_size(20);
    g.bench_function("fk from home", |b| {
        b.iter(|| {
            k = next(k, poses.len());
            let home = Pose::from_position(robot.home_position);
            black_box(fk(&robot, &states[k].lengths, &home, &FkOptions::default()))
        })
    });
    g.finish();
    limits_bind(c, &robot, &poses, &jacobians, &structures);
}

/// The set where limits bind: each pose with a sideways load and moment chosen so that the
/// pseudo-inverse leaves the limits (10 … 3000 N) but tensions within them exist, so `exact-qp`
/// must work on the polygon and clarabel meets active constraints. 1000 problems.
fn limits_bind(
    c: &mut Criterion,
    robot: &Robot,
    poses: &[Pose],
    jacobians: &[DMatrix<f64>],
    structures: &[DMatrix<f64>],
) {
    let (lo, hi) = (robot.tension_min(), robot.tension_max());
    let mut rng = Rng(0xB17D_0008);
    let mut solver = FastTensionSolver::new(8);
    let mut out = [0.0; 8];
    let mut set: Vec<(usize, Vector6<f64>)> = Vec::new();
    let mut tried = 0usize;
    while set.len() < 1000 && tried < 1_000_000 {
        let k = tried % poses.len();
        tried += 1;
        let w = Vector6::new(
            rng.range(-900.0, 900.0),
            rng.range(-900.0, 900.0),
            -1470.0 + rng.range(-500.0, 500.0),
            rng.range(-150.0, 150.0),
            rng.range(-150.0, 150.0),
            rng.range(-150.0, 150.0),
        );
        let pinv = pinv_tensions(&structures[k], &w, &lo, &hi);
        if pinv.status.is_feasible() {
            continue;
        }
        let (status, _) =
            solver.solve_into(&jacobians[k], &w, &lo, &hi, FastMethod::ExactQp, &mut out);
        if status == cdpr::core::tension::fast::FastStatus::Feasible {
            set.push((k, w));
        }
    }
    println!(
        "limits-bind set: {} problems from {tried} candidates",
        set.len()
    );
    let mut g = c.benchmark_group("seed8 limits bind");
    let mut i = 0;
    g.bench_function("exact-qp", |b| {
        b.iter(|| {
            i = next(i, set.len());
            let (k, w) = &set[i];
            black_box(solver.solve_into(
                black_box(&jacobians[*k]),
                w,
                &lo,
                &hi,
                FastMethod::ExactQp,
                &mut out,
            ))
        })
    });
    let mut persistent = ClarabelTensionSolver::new();
    g.bench_function("clarabel-qp-persistent", |b| {
        b.iter(|| {
            i = next(i, set.len());
            let (k, w) = &set[i];
            black_box(persistent.solve(black_box(&structures[*k]), w, &lo, &hi, false))
        })
    });
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().warm_up_time(std::time::Duration::from_millis(500)).measurement_time(std::time::Duration::from_secs(2));
    targets = bench
}
criterion_main!(benches);
