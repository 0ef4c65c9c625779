//! Cable-model benchmarks on seed8: pulley IK + `J_inv` (8 cables, 5 cm swivelling pulleys, the
//! packed SIMD path) beside the point-model IK, one elastic catenary solve (from the unstretched
//! length and from the end tension, cold start), and the sagging statics of 8 cables (1000 seeded
//! poses, the 1470 N load, t_min = 10 N, t_max = 3000 N, `exact-qp`).

use std::hint::black_box;

use cdpr::core::cable::{CableMaterial, Pulley, PulleySide, SaggingSolver};
use cdpr::core::kinematics::{CableState, PackedCables};
use cdpr::core::model_file::builtin_robot;
use cdpr::core::tension::{TensionMethod, TensionSolver};
use cdpr::core::{Pose, Robot, Wrench};
use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::Vector3;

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

fn robot(pulleys: bool) -> Robot {
    let mut r = builtin_robot("seed8").expect("seed8");
    r.set_all_limits(Some(10.0), Some(3000.0)).expect("limits");
    if pulleys {
        for c in &mut r.cables {
            c.properties.pulley =
                Some(Pulley::new(0.05, Vector3::z(), PulleySide::Over).expect("pulley"));
        }
    }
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

fn bench(c: &mut Criterion) {
    let poses = poses();
    for (name, pulleys) in [("point model", false), ("pulleys", true)] {
        let r = robot(pulleys);
        let packed = PackedCables::new(&r);
        let mut state = CableState::with_capacity(8);
        let mut k = 0;
        c.bench_function(&format!("IK + J_inv, 8 cables, {name}"), |b| {
            b.iter(|| {
                k = (k + 1) % poses.len();
                packed
                    .ik_into(black_box(&poses[k]), &mut state)
                    .expect("ik");
                black_box(state.lengths[0])
            })
        });
    }
    let steel = CableMaterial::new(0.064, 8.2e5, 9.81).expect("material");
    c.bench_function("catenary, given L0 (cold start)", |b| {
        b.iter(|| steel.solve_length(black_box(12.0), black_box(-4.0), black_box(12.7)))
    });
    c.bench_function("catenary, given end tension (cold start)", |b| {
        b.iter(|| steel.solve_end_tension(black_box(12.0), black_box(-4.0), black_box(800.0), None))
    });
    let r = robot(false);
    let packed = PackedCables::new(&r);
    let w = Wrench::from_array([0.0, 0.0, -1470.0, 0.0, 0.0, 0.0]).expect("finite");
    let mut ts = TensionSolver::new();
    let cases: Vec<(Pose, CableState, Vec<f64>)> = poses
        .iter()
        .filter_map(|p| {
            let mut s = CableState::with_capacity(8);
            packed.ik_into(p, &mut s).ok()?;
            let sol = ts.solve(&r, &s, &w, TensionMethod::ExactQp).ok()?;
            sol.status.is_feasible().then_some((*p, s, sol.tensions))
        })
        .collect();
    let mut sag = SaggingSolver::new();
    let wv = w.to_vector();
    let mut k = 0;
    c.bench_function("sagging statics, 8 cables (exact-qp)", |b| {
        b.iter(|| {
            k = (k + 1) % cases.len();
            let (p, s, t) = &cases[k];
            black_box(
                sag.solve(&r, s, &p.position, &wv, TensionMethod::ExactQp, t)
                    .residual,
            )
        })
    });
    let mut its = 0;
    for (p, s, t) in &cases {
        its += sag
            .solve(&r, s, &p.position, &wv, TensionMethod::ExactQp, t)
            .iterations;
    }
    println!(
        "sagging statics: {} feasible poses, {:.2} fixed-point iterations on average",
        cases.len(),
        its as f64 / cases.len() as f64
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);
