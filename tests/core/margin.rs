//! The capacity margin by one LP (`FastTensionSolver::capacity_margin`) against two independent
//! methods: clarabel's max-margin LP in the tensions (`common::clarabel_ref_capped`) on seeded
//! random problems with 6 … 12 cables, and a bisection on the exact feasibility test at the
//! workspace's points.

use crate::common::*;
use cdpr::core::kinematics::ik;
use cdpr::core::model_file::builtin_robot;
use cdpr::core::tension::fast::FastTensionSolver;
use cdpr::core::workspace::{PointEvaluator, WorkspaceOptions};
use cdpr::core::Pose;
use clarabel::solver::SolverStatus;
use nalgebra::{Vector3, Vector6};

/// Random problems as in the differential tests; returns how many margins were compared and how
/// many problems had wrench closure.
fn against_clarabel(n: usize, count: usize, seed: u64) -> (usize, usize) {
    let mut rng = Rng(seed);
    let mut solver = FastTensionSolver::new(n);
    let (mut compared, mut infeasible, mut closures) = (0, 0, 0);
    for case in 0..count {
        let p_low = if rng.chance(0.3) { 0.4 } else { 0.0 };
        let (u, s) = random_geometry(&mut rng, n, p_low);
        let (o, r) = random_pose(&mut rng);
        let a = structure(&u, &s, &o, &r);
        let jac = a.transpose();
        let w = Vector6::new(
            rng.range(-200.0, 200.0),
            rng.range(-200.0, 200.0),
            -1470.0 + rng.range(-300.0, 300.0),
            rng.range(-60.0, 60.0),
            rng.range(-60.0, 60.0),
            rng.range(-60.0, 60.0),
        );
        let inf_hi = rng.chance(0.3);
        let lo: Vec<f64> = (0..n).map(|_| rng.range(0.0, 60.0)).collect();
        let hi: Vec<f64> = (0..n)
            .map(|_| {
                if inf_hi {
                    f64::INFINITY
                } else {
                    rng.range(400.0, 4000.0)
                }
            })
            .collect();
        let cap = if inf_hi {
            10.0 * w.norm() + 1.0
        } else {
            lo.iter()
                .zip(&hi)
                .map(|(l, h)| (h - l) / 2.0)
                .fold(f64::INFINITY, f64::min)
        };
        // The reference allows a negative margin: its optimum below 0 means infeasible.
        let reference = clarabel_ref_capped(&a, &w, &lo, &hi, RefKind::Margin, cap);
        if !matches!(
            reference.status,
            SolverStatus::Solved | SolverStatus::AlmostSolved
        ) {
            continue;
        }
        let ours = solver.capacity_margin(&jac, &w, &lo, &hi, cap);
        // The closure from the same factorisation against the feasibility test of `A τ = 0,
        // τ ≥ 1`.
        let (both, closure) = solver.capacity_margin_and_closure(&jac, &w, &lo, &hi, cap);
        assert_eq!(both, ours, "n {n} case {case}");
        let expected = FastTensionSolver::new(n).is_feasible(
            &jac,
            &Vector6::zeros(),
            &vec![1.0; n],
            &vec![f64::INFINITY; n],
        );
        assert_eq!(closure, expected, "n {n} case {case}: closure");
        closures += usize::from(closure);
        let scale = 1.0 + w.norm();
        if reference.obj < -1e-6 * scale {
            assert_eq!(ours, None, "n {n} case {case}: reference {}", reference.obj);
            infeasible += 1;
            continue;
        }
        if reference.obj < 1e-6 * scale {
            continue; // on the boundary: either answer is right
        }
        let m =
            ours.unwrap_or_else(|| panic!("n {n} case {case}: none, reference {}", reference.obj));
        assert!(
            (m - reference.obj).abs() <= 1e-6 * scale,
            "n {n} case {case}: margin {m} vs clarabel {}",
            reference.obj
        );
        compared += 1;
    }
    assert!(
        infeasible > 0 || n == 6,
        "n {n}: no infeasible case was drawn"
    );
    (compared, closures)
}

#[test]
fn the_margin_lp_agrees_with_clarabel_and_the_closure_with_the_feasibility_test() {
    let mut closures = 0;
    for (n, seed) in [(6, 11), (7, 12), (8, 13), (9, 14), (12, 15)] {
        let (compared, c) = against_clarabel(n, 300, seed);
        assert!(
            compared >= 60,
            "n {n}: only {compared} feasible cases compared"
        );
        closures += c;
    }
    assert!(closures > 0, "no problem with wrench closure was drawn");
}

/// At every point of a coarse seed8 grid, over tilted orientations, the LP margin `m` is the
/// largest shrink: the limits shrunk by `m − 1e-6` N are feasible, by `m + 1e-6` N not (or `m`
/// is the cap).
#[test]
fn the_margin_is_the_largest_shrink_on_the_seed_robot() {
    let mut robot = builtin_robot("seed8").expect("seed8");
    robot
        .set_all_limits(Some(10.0), Some(2000.0))
        .expect("limits");
    let n = robot.n_cables();
    let mut solver = FastTensionSolver::new(n);
    let (t_min, t_max) = (robot.tension_min(), robot.tension_max());
    let cap = 995.0;
    let shrink = |jac: &nalgebra::DMatrix<f64>, w: &Vector6<f64>, s: f64| {
        let lo: Vec<f64> = t_min.iter().map(|l| l + s).collect();
        let hi: Vec<f64> = t_max.iter().map(|h| h - s).collect();
        FastTensionSolver::new(n).is_feasible(jac, w, &lo, &hi)
    };
    let mut rng = Rng(7);
    let mut checked = 0;
    for _ in 0..400 {
        let pose = Pose::from_rpy_deg(
            [
                rng.range(-2.4, 2.4),
                rng.range(-2.4, 2.4),
                rng.range(0.4, 2.6),
            ],
            [
                rng.range(-20.0, 20.0),
                rng.range(-20.0, 20.0),
                rng.range(-45.0, 45.0),
            ],
        )
        .expect("finite");
        let Ok(state) = ik(&robot, &pose) else {
            continue;
        };
        let w = cdpr::core::gravity_wrench(&robot, &pose).to_vector();
        let Some(m) = solver.capacity_margin(&state.jacobian, &w, &t_min, &t_max, cap) else {
            assert!(
                !shrink(&state.jacobian, &w, 0.0),
                "{pose:?}: feasible but no margin"
            );
            continue;
        };
        assert!(
            shrink(&state.jacobian, &w, (m - 1e-6).max(0.0)),
            "{pose:?}: {m}"
        );
        if m < cap {
            assert!(
                !shrink(&state.jacobian, &w, m + 1e-6),
                "{pose:?}: {m} is not the largest"
            );
        }
        checked += 1;
    }
    assert!(checked > 150, "only {checked} feasible poses");
}

/// The workspace reports the LP's margin, minimised over the orientations.
#[test]
fn the_workspace_margin_is_the_lp_margin() {
    let robot = builtin_robot("seed8").expect("seed8");
    let options = WorkspaceOptions::default();
    let mut ev = PointEvaluator::new(&robot);
    let mut solver = FastTensionSolver::new(robot.n_cables());
    let p = Vector3::new(0.7, -0.4, 1.3);
    let m = ev.evaluate(&robot, p, &options).margin.expect("feasible");
    let pose = Pose::from_position(p);
    let state = ik(&robot, &pose).expect("ik");
    let w = cdpr::core::gravity_wrench(&robot, &pose).to_vector();
    let (t_min, t_max) = (robot.tension_min(), robot.tension_max());
    let half = t_min
        .iter()
        .zip(&t_max)
        .map(|(l, h)| (h - l) / 2.0)
        .fold(f64::INFINITY, f64::min);
    let cap = if half.is_finite() {
        half
    } else {
        10.0 * w.norm() + 1.0
    };
    let direct = solver
        .capacity_margin(&state.jacobian, &w, &t_min, &t_max, cap)
        .expect("feasible");
    assert!((m - direct).abs() < 1e-9, "{m} vs {direct}");
}
