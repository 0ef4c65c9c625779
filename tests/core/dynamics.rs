//! Rigid-body dynamics: statics at rest, the (g + a)/g scaling, and the Newton–Euler wrench
//! against finite differences of the body's momentum along a smooth motion.

use approx::assert_relative_eq;
use cdpr::core::dynamics::{dynamic_wrench, MotionState, RigidBody};
use cdpr::core::tension::{solve_tensions, TensionMethod};
use cdpr::core::{gravity_wrench, ik, Pose, Robot, Wrench};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

use super::{home, seed8, SEED_TENSIONS};

fn solve(robot: &Robot, pose: &Pose, w: &Wrench) -> Vec<f64> {
    let state = ik(robot, pose).unwrap();
    let sol = solve_tensions(robot, &state, w, TensionMethod::ExactQp).unwrap();
    assert!(sol.status.is_feasible());
    sol.tensions
}

#[test]
fn seed8_body_is_the_150_kg_cube_at_the_tool_origin() {
    let robot = seed8();
    let body = RigidBody::of_robot(&robot);
    assert_eq!(body.mass, 150.0);
    assert_relative_eq!(body.center_of_mass, Vector3::new(0.0, 0.0, -0.4));
    // m a² / 6 for a uniform 0.6 m cube: 9 kg·m² about each axis, as the file says.
    assert_relative_eq!(body.inertia, Matrix3::identity() * 9.0, epsilon = 1e-12);
}

#[test]
fn at_rest_the_dynamic_wrench_is_the_static_load_and_gives_the_seed_tensions() {
    let robot = seed8();
    let body = RigidBody::of_robot(&robot);
    let pose = home();
    let w = dynamic_wrench(
        &body,
        &robot.gravity,
        &Wrench::zero(),
        &MotionState::at_rest(pose),
    );
    assert_relative_eq!(
        w.to_vector(),
        gravity_wrench(&robot, &pose).to_vector(),
        epsilon = 1e-12
    );
    let tau = solve(&robot, &pose, &w);
    for (t, want) in tau.iter().zip(SEED_TENSIONS) {
        assert!((t - want).abs() < 1e-3, "{t} vs {want}");
    }
}

#[test]
fn an_upward_acceleration_scales_the_home_tensions_by_g_plus_a_over_g() {
    // Payload at the platform origin (no gripper): then the inertial wrench is a pure force.
    let mut robot = seed8();
    robot.gripper = None;
    let body = RigidBody::of_robot(&robot);
    let pose = home();
    let g = 9.8;
    let rest = solve(
        &robot,
        &pose,
        &dynamic_wrench(
            &body,
            &robot.gravity,
            &Wrench::zero(),
            &MotionState::at_rest(pose),
        ),
    );
    for a in [0.5, 2.0, -3.0] {
        let mut state = MotionState::at_rest(pose);
        state.acceleration = Vector3::new(0.0, 0.0, a);
        let w = dynamic_wrench(&body, &robot.gravity, &Wrench::zero(), &state);
        assert_relative_eq!(w.force.z, -150.0 * (g + a), epsilon = 1e-9);
        let tau = solve(&robot, &pose, &w);
        for (t, t0) in tau.iter().zip(&rest) {
            assert_relative_eq!(*t, t0 * (g + a) / g, max_relative = 1e-9);
        }
    }
}

/// A smooth motion: position and roll-pitch-yaw as sums of sines, with the body's twist and
/// acceleration from the exact derivative of the rotation (central differences of R, h small).
fn smooth_pose(t: f64) -> Pose {
    let p = Vector3::new(
        0.8 * (1.3 * t).sin(),
        -0.5 * (0.7 * t + 0.4).sin(),
        1.5 + 0.3 * (2.1 * t).cos(),
    );
    Pose::from_rpy(
        p,
        0.4 * (1.1 * t).sin(),
        -0.3 * (0.9 * t + 1.0).sin(),
        0.6 * (0.5 * t).cos(),
    )
}

fn angular_velocity(t: f64, h: f64) -> Vector3<f64> {
    // ω from R(t+h) R(t−h)ᵀ = exp([ω]× 2h) to O(h²).
    let r1 = smooth_pose(t + h).rotation;
    let r0 = smooth_pose(t - h).rotation;
    (r1 * r0.inverse()).scaled_axis() / (2.0 * h)
}

fn state_at(t: f64) -> MotionState {
    let h = 1e-4;
    let pos = |t: f64| smooth_pose(t).position;
    MotionState {
        pose: smooth_pose(t),
        velocity: (pos(t + h) - pos(t - h)) / (2.0 * h),
        angular_velocity: angular_velocity(t, h),
        acceleration: (pos(t + h) - pos(t) * 2.0 + pos(t - h)) / (h * h),
        angular_acceleration: (angular_velocity(t + h, h) - angular_velocity(t - h, h)) / (2.0 * h),
    }
}

#[test]
fn the_inertial_wrench_is_the_rate_of_change_of_momentum() {
    // A body with an offset centre of mass and a full inertia matrix, so every term matters.
    let body = RigidBody {
        mass: 37.0,
        center_of_mass: Vector3::new(0.11, -0.07, -0.23),
        inertia: Matrix3::new(2.1, 0.2, -0.1, 0.2, 1.7, 0.05, -0.1, 0.05, 1.2),
    };
    let h = 1e-3;
    for &t in &[0.0, 0.37, 1.9, 4.2] {
        let momentum = |t: f64| {
            let s = state_at(t);
            body.momentum(&s.pose, &s.velocity, &s.angular_velocity)
        };
        let (p1, l1) = momentum(t + h);
        let (p0, l0) = momentum(t - h);
        let dp = (p1 - p0) / (2.0 * h);
        let dl = (l1 - l0) / (2.0 * h);
        let s = state_at(t);
        let w = body.inertial_wrench(&s);
        // dL/dt about the world origin = moment about o + o × force.
        let moment_about_o = dl - s.pose.position.cross(&dp);
        assert_relative_eq!(w.force, dp, epsilon = 2e-4, max_relative = 1e-5);
        assert_relative_eq!(
            w.moment,
            moment_about_o,
            epsilon = 2e-4,
            max_relative = 1e-5
        );
        // The matrix form gives the same wrench.
        let mw = body.mass_matrix(&s.pose) * s.acceleration6()
            + body.bias_wrench(&s.pose, &s.angular_velocity).to_vector();
        assert_relative_eq!(mw, w.to_vector(), epsilon = 1e-9, max_relative = 1e-12);
    }
}

#[test]
fn the_mass_matrix_is_symmetric_positive_definite_and_gives_the_kinetic_energy() {
    let body = RigidBody::of_robot(&seed8());
    let pose = Pose::from_rpy(Vector3::new(0.3, -0.2, 1.4), 0.3, -0.2, 0.9);
    let m = body.mass_matrix(&pose);
    assert_relative_eq!(m, m.transpose(), epsilon = 1e-12);
    assert!(m.symmetric_eigenvalues().iter().all(|&e| e > 0.0));
    let v = Vector3::new(0.4, -0.1, 0.3);
    let w = Vector3::new(0.2, 0.5, -0.3);
    let xi = nalgebra::Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z);
    assert_relative_eq!(
        0.5 * xi.dot(&(m * xi)),
        body.kinetic_energy(&pose, &v, &w),
        max_relative = 1e-12
    );
}

#[test]
fn combining_parts_uses_the_parallel_axis_theorem() {
    // Two 1 kg points 1 m apart along x: about their middle, I = diag(0, 0.5, 0.5).
    let body = RigidBody::combine(&[
        (1.0, Vector3::new(0.5, 0.0, 0.0), Matrix3::zeros()),
        (1.0, Vector3::new(-0.5, 0.0, 0.0), Matrix3::zeros()),
    ]);
    assert_relative_eq!(body.center_of_mass, Vector3::zeros());
    assert_relative_eq!(
        body.inertia,
        Matrix3::from_diagonal(&Vector3::new(0.0, 0.5, 0.5))
    );
    // A rotation about the body's own centre of mass does not move it: the inertial force is zero.
    let mut state = MotionState::at_rest(Pose {
        position: Vector3::new(0.0, 0.0, 1.0),
        rotation: UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3),
    });
    state.angular_velocity = Vector3::new(0.0, 0.0, 2.0);
    state.angular_acceleration = Vector3::new(0.0, 1.0, 0.0);
    let w = body.inertial_wrench(&state);
    assert_relative_eq!(w.force, Vector3::zeros(), epsilon = 1e-12);
}

#[test]
fn a_payload_of_another_mass_keeps_its_shape() {
    let robot = seed8();
    let heavier = robot.with_payload_mass(300.0).unwrap();
    assert_relative_eq!(heavier.payload_inertia, Matrix3::identity() * 18.0);
    assert!(robot.with_payload_mass(f64::NAN).is_err());
    assert!(robot.with_payload_mass(-1.0).is_err());
}
