//! Workspace analysis: grid geometry, agreement of the exact and clarabel verdicts, the capacity
//! margin's definition, wrench closure and the interference geometry.

use cdpr::core::model_file::builtin_robot;
use cdpr::core::workspace::{
    explore, segment_distance, segment_hits_box, tilt_orientations, FeasibilityMethod,
    PointEvaluator, WorkspaceGrid, WorkspaceOptions,
};
use nalgebra::Vector3;

#[test]
fn grid_points_are_cell_centres() {
    let g =
        WorkspaceGrid::new(Vector3::zeros(), Vector3::new(2.0, 4.0, 1.0), [2, 4, 1]).expect("grid");
    assert_eq!(g.len(), 8);
    assert_eq!(g.point(0), Vector3::new(0.5, 0.5, 0.5));
    assert_eq!(g.point(7), Vector3::new(1.5, 3.5, 0.5));
    assert!((g.cell_volume() - 1.0).abs() < 1e-15);
    assert!(WorkspaceGrid::new(Vector3::zeros(), Vector3::repeat(1.0), [0, 1, 1]).is_err());
    assert!(WorkspaceGrid::new(
        Vector3::zeros(),
        Vector3::repeat(1.0),
        [1 << 20, 1 << 20, 1]
    )
    .is_err());
}

#[test]
fn exact_and_clarabel_verdicts_agree_on_a_grid() {
    let robot = builtin_robot("seed8").expect("seed8");
    let grid = WorkspaceGrid::with_resolution(&robot, 10).expect("grid");
    let mut options = WorkspaceOptions {
        margin: false,
        closure: false,
        interference: false,
        ..Default::default()
    };
    let mut exact = Vec::new();
    let s1 = explore(&robot, &grid, &options, 100, &|_| {}, |c| {
        exact.extend(c.iter().map(|r| r.feasible));
        Ok::<(), ()>(())
    })
    .expect("explore");
    options.method = FeasibilityMethod::Clarabel;
    let mut clarabel = Vec::new();
    let s2 = explore(&robot, &grid, &options, 100, &|_| {}, |c| {
        clarabel.extend(c.iter().map(|r| r.feasible));
        Ok::<(), ()>(())
    })
    .expect("explore");
    assert_eq!(exact.len(), 1000);
    assert_eq!(exact, clarabel);
    assert_eq!(s1.feasible, s2.feasible);
    assert_eq!(s1.feasible, 800, "the known count");
    assert!((s1.volume - s1.feasible as f64 * grid.cell_volume()).abs() < 1e-9);
}

#[test]
fn capacity_margin_is_the_largest_shrink_of_the_limits() {
    let mut robot = builtin_robot("seed8").expect("seed8");
    robot
        .set_all_limits(Some(10.0), Some(2000.0))
        .expect("limits");
    let options = WorkspaceOptions::default();
    let mut ev = PointEvaluator::new(&robot);
    let p = Vector3::new(0.7, -0.4, 1.3);
    let m = ev
        .evaluate(&robot, p, &options)
        .margin
        .expect("feasible with a margin");
    assert!(m > 0.0 && m < 995.0, "{m}");
    // The margin is one exact LP: shrinking every limit by m less 1e-6 N stays feasible, by m
    // plus 1e-6 N it does not.
    let tol = 1e-6;
    let mut inner = robot.clone();
    inner
        .set_all_limits(Some(10.0 + m - tol), Some(2000.0 - m + tol))
        .expect("limits");
    assert!(ev_feasible(&inner, p));
    let mut outer = robot.clone();
    outer
        .set_all_limits(Some(10.0 + m + tol), Some(2000.0 - m - tol))
        .expect("limits");
    assert!(!ev_feasible(&outer, p));
}

fn ev_feasible(robot: &cdpr::core::Robot, p: Vector3<f64>) -> bool {
    let options = WorkspaceOptions {
        margin: false,
        closure: false,
        interference: false,
        ..Default::default()
    };
    PointEvaluator::new(robot)
        .evaluate(robot, p, &options)
        .feasible
}

#[test]
fn wrench_closure_needs_cables_from_below() {
    let options = WorkspaceOptions::default();
    let seed8 = builtin_robot("seed8").expect("seed8");
    let r = PointEvaluator::new(&seed8).evaluate(&seed8, Vector3::new(0.0, 0.0, 1.0), &options);
    assert!(
        r.feasible && !r.wrench_closure,
        "a suspended robot cannot push up"
    );
    let ipa = builtin_robot("ipanema2").expect("ipanema2");
    let r = PointEvaluator::new(&ipa).evaluate(&ipa, Vector3::new(0.0, 0.0, 2.5), &options);
    assert!(
        r.wrench_closure,
        "IPAnema 2 is fully constrained at its centre"
    );
}

#[test]
fn total_orientation_workspace_is_smaller() {
    let robot = builtin_robot("seed8").expect("seed8");
    let grid = WorkspaceGrid::with_resolution(&robot, 8).expect("grid");
    let count = |orientations| {
        let options = WorkspaceOptions {
            orientations,
            margin: false,
            closure: false,
            interference: false,
            ..Default::default()
        };
        explore(&robot, &grid, &options, 64, &|_| {}, |_| Ok::<(), ()>(()))
            .expect("explore")
            .feasible
    };
    let one = count(tilt_orientations([0.0; 3], 0.0, 3));
    let tilted = count(tilt_orientations([0.0; 3], 20f64.to_radians(), 3));
    assert_eq!(tilt_orientations([0.0; 3], 0.1, 3).len(), 9);
    assert!(tilted < one && tilted > 0, "{tilted} vs {one}");
}

#[test]
fn segment_distance_and_box_crossing() {
    let z = Vector3::zeros;
    // Skew lines one unit apart.
    let d = segment_distance(
        &Vector3::new(-1.0, 0.0, 0.0),
        &Vector3::new(1.0, 0.0, 0.0),
        &Vector3::new(0.0, -1.0, 1.0),
        &Vector3::new(0.0, 1.0, 1.0),
    );
    assert!((d - 1.0).abs() < 1e-12);
    // Parallel, offset, overlapping.
    let d = segment_distance(
        &z(),
        &Vector3::new(2.0, 0.0, 0.0),
        &Vector3::new(1.0, 0.5, 0.0),
        &Vector3::new(3.0, 0.5, 0.0),
    );
    assert!((d - 0.5).abs() < 1e-12);
    // Closest at end points.
    let d = segment_distance(
        &z(),
        &Vector3::new(1.0, 0.0, 0.0),
        &Vector3::new(2.0, 1.0, 0.0),
        &Vector3::new(3.0, 1.0, 0.0),
    );
    assert!((d - 2f64.sqrt()).abs() < 1e-12);
    let half = Vector3::repeat(0.5);
    assert!(segment_hits_box(
        &Vector3::new(-2.0, 0.0, 0.0),
        &Vector3::new(2.0, 0.1, 0.0),
        &half
    ));
    assert!(!segment_hits_box(
        &Vector3::new(-2.0, 0.6, 0.0),
        &Vector3::new(2.0, 0.6, 0.0),
        &half
    ));
    assert!(!segment_hits_box(
        &Vector3::new(1.0, 1.0, 1.0),
        &Vector3::new(0.5, 0.5, 0.5),
        &half
    ));
}

#[test]
fn sweep_matches_single_solves_and_marks_the_frame_edges() {
    use cdpr::core::kinematics::ik;
    use cdpr::core::tension::{TensionMethod, TensionSolver};
    use cdpr::core::workspace::{sweep, WorkspaceWrench};
    use cdpr::core::{gravity_wrench, Pose};
    let robot = builtin_robot("seed8").expect("seed8");
    let pose = Pose::from_rpy_deg([0.3, -0.2, 1.0], [5.0, 0.0, 10.0]).expect("pose");
    let samples = sweep(&robot, &pose, 2, 0.0, 3.5, 15, WorkspaceWrench::Weight).expect("sweep");
    assert_eq!(samples.len(), 15);
    assert!(
        !samples[0].feasible && samples[0].tensions.is_empty(),
        "the cube's bottom is below the floor at z = 0"
    );
    assert!(
        !samples[14].feasible,
        "the cube's top is above the frame at z = 3.5"
    );
    let mut solver = TensionSolver::new();
    for s in samples.iter().filter(|s| !s.tensions.is_empty()) {
        let mut p = pose;
        p.position.z = s.coordinate;
        let state = ik(&robot, &p).expect("ik");
        let sol = solver
            .solve(
                &robot,
                &state,
                &gravity_wrench(&robot, &p),
                TensionMethod::Qp,
            )
            .expect("qp");
        assert_eq!(sol.status.is_feasible(), s.feasible);
        let total_sq: f64 = s.tensions.iter().map(|t| t * t).sum();
        assert!((total_sq - sol.objective).abs() < 1e-6 * sol.objective.max(1.0));
    }
}

/// The interference distance of the workspace (`min_cable_distance`) against an independent
/// computation: for every pair of cables that share no end point, the closest points found from
/// the best of a 60 × 60 grid of segment parameters, refined by alternating exact projections.
#[test]
fn interference_distances_match_an_independent_search() {
    let robot = builtin_robot("seed8").expect("seed8");
    let options = WorkspaceOptions::default();
    let mut ev = PointEvaluator::new(&robot);
    for p in [
        Vector3::new(0.0, 0.0, 1.0),
        Vector3::new(1.2, -0.7, 2.1),
        Vector3::new(-2.0, 1.5, 0.8),
    ] {
        let r = ev.evaluate(&robot, p, &options);
        let got = r.min_cable_distance.expect("distance computed");
        let segs: Vec<(Vector3<f64>, Vector3<f64>)> = robot
            .cables
            .iter()
            .map(|c| (c.frame_point, p + c.platform_point))
            .collect();
        let mut best = f64::INFINITY;
        for i in 0..segs.len() {
            for j in (i + 1)..segs.len() {
                let (a0, a1) = segs[i];
                let (b0, b1) = segs[j];
                if (a0 - b0).norm() < 1e-9 || (a1 - b1).norm() < 1e-9 {
                    continue;
                }
                let at = |s: f64, t: f64| (a0 + (a1 - a0) * s - (b0 + (b1 - b0) * t)).norm();
                let (mut s, mut t, mut d) = (0.0, 0.0, f64::INFINITY);
                for k in 0..=60 {
                    for l in 0..=60 {
                        let (ss, tt) = (f64::from(k) / 60.0, f64::from(l) / 60.0);
                        if at(ss, tt) < d {
                            (s, t, d) = (ss, tt, at(ss, tt));
                        }
                    }
                }
                for _ in 0..2000 {
                    // The best s for this t, then the best t for that s (each exact, clamped).
                    let q = b0 + (b1 - b0) * t;
                    let u = a1 - a0;
                    s = ((q - a0).dot(&u) / u.dot(&u)).clamp(0.0, 1.0);
                    let pnt = a0 + u * s;
                    let v = b1 - b0;
                    t = ((pnt - b0).dot(&v) / v.dot(&v)).clamp(0.0, 1.0);
                }
                best = best.min(at(s, t));
            }
        }
        assert!((got - best).abs() < 1e-6, "at {p:?}: {got} vs {best}");
        assert!(best > 0.0 && best < 1.0, "{best}");
    }
}
