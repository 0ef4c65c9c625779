//! Tests of the solver core: the seed's numbers, analytic results, finite differences, agreement
//! between methods, and property tests over random poses and wrenches.

// Test code may unwrap: a failure is a test failure.
#![allow(clippy::unwrap_used)]

use approx::assert_relative_eq;
use cdpr::core::grasp::{
    contact_map, contacts, contacts_outside_cones, object_wrench, solve_grasp, GraspMethod,
    GraspRequest, GraspStatus,
};
use cdpr::core::kinematics::{check_inside_frame, fk, ik, FkOptions};
use cdpr::core::model_file::{builtin_robot, robot_from_toml, robot_to_toml, BUILTIN_ROBOTS};
use cdpr::core::tension::{TensionMethod, TensionSolver, TensionStatus};
use cdpr::core::{gravity_wrench, Error, Pose, Robot, Wrench};
use nalgebra::{UnitQuaternion, Vector3, Vector6};
use proptest::prelude::*;
use proptest::test_runner::RngSeed;

const SEED_LENGTHS: [f64; 8] = [
    5.70263, 5.43323, 5.43323, 5.70263, 5.70263, 5.43323, 5.43323, 5.70263,
];
const SEED_TENSIONS: [f64; 8] = [
    419.143, 399.342, 399.342, 419.143, 419.143, 399.342, 399.342, 419.143,
];

fn seed8() -> Robot {
    builtin_robot("seed8").expect("seed8 is built in")
}

fn seed_load() -> Wrench {
    Wrench::from_array([0.0, 0.0, -1470.0, 0.0, 0.0, 0.0]).expect("finite")
}

fn home() -> Pose {
    Pose::from_position(Vector3::new(0.0, 0.0, 1.0))
}

mod seed {
    use super::*;

    #[test]
    fn lengths_match_the_seed_matlab_example() {
        let state = ik(&seed8(), &home()).expect("ik");
        for (q, expected) in state.lengths.iter().zip(SEED_LENGTHS) {
            assert!((q - expected).abs() < 1e-5, "{q} vs {expected}");
        }
    }

    #[test]
    fn pinv_tensions_match_the_seed() {
        let robot = seed8();
        let state = ik(&robot, &home()).expect("ik");
        let sol = TensionSolver::new()
            .solve(&robot, &state, &seed_load(), TensionMethod::Pinv)
            .expect("solve");
        assert_eq!(sol.status, TensionStatus::Feasible);
        for (t, expected) in sol.tensions.iter().zip(SEED_TENSIONS) {
            assert!((t - expected).abs() < 1e-3, "{t} vs {expected}");
        }
        assert!(sol.residual < 1e-9);
    }

    #[test]
    fn qp_equals_pinv_at_home_and_lp_objective_is_the_seeds() {
        let robot = seed8();
        let state = ik(&robot, &home()).expect("ik");
        let mut solver = TensionSolver::new();
        let qp = solver
            .solve(&robot, &state, &seed_load(), TensionMethod::Qp)
            .expect("qp");
        assert_eq!(qp.status, TensionStatus::Feasible);
        for (t, expected) in qp.tensions.iter().zip(SEED_TENSIONS) {
            assert!((t - expected).abs() < 1e-3, "{t} vs {expected}");
        }
        let lp = solver
            .solve(&robot, &state, &seed_load(), TensionMethod::Lp)
            .expect("lp");
        assert_eq!(lp.status, TensionStatus::Feasible);
        assert!(
            (lp.objective - 3273.94).abs() < 1e-2,
            "lp objective {}",
            lp.objective
        );
        assert!(lp.tensions.iter().all(|&t| t >= 0.0));
    }

    #[test]
    fn gravity_flag_reproduces_the_seed_load() {
        let robot = seed8();
        let w = gravity_wrench(&robot, &home());
        assert_relative_eq!(w.to_vector(), seed_load().to_vector(), epsilon = 1e-9);
    }

    #[test]
    fn cable_speeds_are_jinv_times_twist() {
        let state = ik(&seed8(), &home()).expect("ik");
        // Moving straight up, every cable (all leave the frame at its top) gets shorter.
        let speeds = state.cable_speeds(&Vector6::new(0.0, 0.0, 0.1, 0.0, 0.0, 0.0));
        for (i, s) in speeds.iter().enumerate() {
            let expected = 0.1 * state.unit_vector(i).z;
            assert_relative_eq!(*s, expected, epsilon = 1e-12);
            assert!(*s < 0.0);
        }
    }
}

mod pose {
    use super::*;

    #[test]
    fn rpy_is_fixed_axis_xyz() {
        // yaw 90° turns x into y; pitch 90° turns z into x; roll 90° turns y into z.
        let y = Pose::from_rpy_deg([0.0; 3], [0.0, 0.0, 90.0]).expect("pose");
        assert_relative_eq!(y.rotation * Vector3::x(), Vector3::y(), epsilon = 1e-12);
        let p = Pose::from_rpy_deg([0.0; 3], [0.0, 90.0, 0.0]).expect("pose");
        assert_relative_eq!(p.rotation * Vector3::z(), Vector3::x(), epsilon = 1e-12);
        let r = Pose::from_rpy_deg([0.0; 3], [90.0, 0.0, 0.0]).expect("pose");
        assert_relative_eq!(r.rotation * Vector3::y(), Vector3::z(), epsilon = 1e-12);
        // Order: R = Rz(yaw) Ry(pitch) Rx(roll).
        let (ro, pi, ya) = (0.3_f64, -0.4_f64, 1.1_f64);
        let combined = Pose::from_rpy(Vector3::zeros(), ro, pi, ya).rotation;
        let composed = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), ya)
            * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), pi)
            * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), ro);
        assert!(combined.angle_to(&composed) < 1e-12);
        // And over a grid of angles (past ±180°, gimbal lock at pitch ±90° included), against the
        // product of the three elementary matrices.
        let angles = [
            -250.0, -180.0, -90.0, -37.5, 0.0, 12.0, 90.0, 179.0, 333.0_f64,
        ];
        for &r in &angles {
            for &p in &angles {
                for &y in &angles {
                    let (r, p, y) = (r.to_radians(), p.to_radians(), y.to_radians());
                    let matrix = nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), y)
                        * nalgebra::Rotation3::from_axis_angle(&Vector3::y_axis(), p)
                        * nalgebra::Rotation3::from_axis_angle(&Vector3::x_axis(), r);
                    let got = Pose::from_rpy(Vector3::zeros(), r, p, y).rotation_matrix();
                    assert_relative_eq!(got, *matrix.matrix(), epsilon = 1e-14);
                }
            }
        }
        let back = Pose::from_rpy(Vector3::zeros(), ro, pi, ya).rpy();
        assert_relative_eq!(back[0], ro, epsilon = 1e-12);
        assert_relative_eq!(back[1], pi, epsilon = 1e-12);
        assert_relative_eq!(back[2], ya, epsilon = 1e-12);
    }

    #[test]
    fn quaternion_input_is_normalised_and_zero_is_an_error() {
        let p = Pose::from_quaternion([0.0; 3], [2.0, 0.0, 0.0, 2.0]).expect("pose");
        assert_relative_eq!(p.rpy_deg()[2], 90.0, epsilon = 1e-9);
        assert!(matches!(
            Pose::from_quaternion([0.0; 3], [0.0; 4]),
            Err(Error::ZeroQuaternion(_))
        ));
        assert!(Pose::from_rpy_deg([f64::NAN, 0.0, 0.0], [0.0; 3]).is_err());
    }
}

mod degenerate {
    use super::*;

    #[test]
    fn zero_length_cable_is_an_error_not_nan() {
        let robot = seed8();
        // Put platform point i exactly on exit point i, for every cable (both SIMD groups of
        // the packed IK, every lane).
        for (i, cable) in robot.cables.iter().enumerate() {
            let pose = Pose::from_position(cable.frame_point - cable.platform_point);
            match ik(&robot, &pose) {
                Err(Error::Pose(m)) => {
                    assert!(
                        m.contains(&format!("cable {} has zero length", i + 1)),
                        "{m}"
                    )
                }
                other => panic!("expected a pose error, got {other:?}"),
            }
        }
    }

    #[test]
    fn pose_outside_the_frame_is_reported() {
        let robot = seed8();
        let err = check_inside_frame(&robot, &Pose::from_position(Vector3::new(4.0, 0.0, 1.0)));
        assert!(matches!(err, Err(Error::Pose(ref m)) if m.contains("outside the frame")));
        assert!(check_inside_frame(&robot, &home()).is_ok());
    }

    #[test]
    fn point_platform_is_singular() {
        let mut robot = seed8();
        // All attachment points on the x axis: nothing resists a rotation about x.
        for (i, c) in robot.cables.iter_mut().enumerate() {
            c.platform_point = Vector3::new(0.1 * i as f64 - 0.35, 0.0, 0.0);
        }
        let robot = robot.validated().expect("still a valid model");
        let state = ik(&robot, &home()).expect("ik");
        let cond = state.conditioning();
        assert_eq!(cond.rank, 5);
        assert!(cond.condition_number.is_infinite());
        let w = Wrench::from_array([0.0, 0.0, -100.0, 5.0, 0.0, 0.0]).expect("finite");
        for &m in TensionMethod::ALL {
            let sol = TensionSolver::new()
                .solve(&robot, &state, &w, m)
                .expect("solve");
            assert!(
                matches!(sol.status, TensionStatus::Singular { rank: 5 }),
                "{m}: {:?}",
                sol.status
            );
            assert!(sol.tensions.iter().all(|t| t.is_finite()));
        }
    }

    #[test]
    fn infeasible_wrench_is_a_status() {
        let robot = seed8();
        let state = ik(&robot, &home()).expect("ik");
        // Upward force: suspended cables cannot push.
        let w = Wrench::from_array([0.0, 0.0, 500.0, 0.0, 0.0, 0.0]).expect("finite");
        for m in [TensionMethod::Qp, TensionMethod::Lp] {
            let sol = TensionSolver::new()
                .solve(&robot, &state, &w, m)
                .expect("solve");
            assert!(
                matches!(sol.status, TensionStatus::Infeasible { .. }),
                "{:?}",
                sol.status
            );
            assert!(sol.tensions.iter().all(|t| t.is_finite()));
        }
        let pinv = TensionSolver::new()
            .solve(&robot, &state, &w, TensionMethod::Pinv)
            .expect("pinv");
        assert!(
            matches!(pinv.status, TensionStatus::OutsideLimits { ref cables } if cables.len() == 8)
        );
    }
}

mod model {
    use super::*;

    #[test]
    fn builtins_load_and_round_trip_through_toml() {
        for (name, _) in BUILTIN_ROBOTS {
            let robot = builtin_robot(name).expect("valid built-in");
            assert!(robot.n_cables() >= 6);
            let text = robot_to_toml(&robot);
            let back = robot_from_toml(&text, "round trip").expect("reads back");
            assert_eq!(back, robot, "{name}");
        }
        assert_eq!(builtin_robot("seed6").expect("seed6").n_cables(), 6);
    }

    #[test]
    fn builtins_round_trip_through_the_json_document() {
        use cdpr::core::model_json::{robot_from_json, robot_to_json};
        for (name, _) in BUILTIN_ROBOTS {
            let robot = builtin_robot(name).expect("valid built-in");
            let text = robot_to_json(&robot).to_string();
            let back = robot_from_json(&serde_json::from_str(&text).unwrap()).expect("reads back");
            assert_eq!(back, robot, "{name}");
        }
        let mut doc = robot_to_json(&seed8());
        doc["cables"][1]["tension_min"] = serde_json::json!(5.0);
        doc["cables"][1]["tension_max"] = serde_json::json!(1.0);
        let e = robot_from_json(&doc).unwrap_err().to_string();
        assert!(e.contains("robot dict") && e.contains("cable 2"), "{e}");
        doc["colour"] = serde_json::json!("red");
        let e = robot_from_json(&doc).unwrap_err().to_string();
        assert!(e.contains("unknown field"), "{e}");
    }

    fn base_text() -> String {
        let mut s = String::from("name = \"t\"\n");
        for i in 0..6 {
            let a = f64::from(i) * 60f64.to_radians();
            s += &format!(
                "[[cable]]\nframe_point = [{:.3}, {:.3}, 3.0]\nplatform_point = [{:.3}, {:.3}, 0.0]\n",
                3.0 * a.cos(),
                3.0 * a.sin(),
                0.2 * (a + 0.5).cos(),
                0.2 * (a + 0.5).sin()
            );
        }
        s
    }

    fn message(text: &str) -> String {
        match robot_from_toml(text, "robot.toml") {
            Err(e) => e.to_string(),
            Ok(_) => panic!("expected an error for:\n{text}"),
        }
    }

    #[test]
    fn errors_name_file_line_column_and_cable() {
        assert!(robot_from_toml(&base_text(), "robot.toml").is_ok());
        let m = message(&base_text().replace("3.0]\nplatform", "3.0.0]\nplatform"));
        assert!(m.contains("robot.toml, line 3, column"), "{m}");
        let m = message(&(base_text() + "colour = \"red\"\n"));
        assert!(m.contains("unknown field") && m.contains("colour"), "{m}");
        let m = message(&base_text().replacen(
            "[[cable]]\nframe_point = [3.000, 0.000, 3.0]\nplatform_point = [0.176, 0.096, 0.0]\n",
            "",
            1,
        ));
        assert!(m.contains("5 cables") && m.contains("at least 6"), "{m}");
        let m = message(&(base_text() + "tension_min = 10.0\ntension_max = 5.0\n"));
        assert!(m.contains("cable 6") && m.contains("greater than"), "{m}");
        let m = message(&base_text().replacen(
            "frame_point = [3.000, 0.000, 3.0]",
            "frame_point = [nan, 0.000, 3.0]",
            1,
        ));
        assert!(m.contains("cable 1") && m.contains("non-finite"), "{m}");
        let m = message(
            &("[platform]\nmass = -1.0\n".to_string() + &base_text()).replace(
                "[platform]\nmass = -1.0\nname = \"t\"",
                "name = \"t\"\n[platform]\nmass = -1.0",
            ),
        );
        assert!(m.contains("mass"), "{m}");
        // A seventh cable identical to the first.
        let dup = base_text() + "[[cable]]\nframe_point = [3.000, 0.000, 3.0]\nplatform_point = [0.176, 0.096, 0.0]\n";
        let m = message(&dup);
        assert!(m.contains("cables 1 and 7 coincide"), "{m}");
    }

    #[test]
    fn cable_properties_default_per_file_and_per_cable() {
        let robot = robot_from_toml(&base_text(), "robot.toml").unwrap();
        assert_eq!(
            robot.cables[0].properties,
            cdpr::core::CableProperties::DYNEEMA_6MM
        );
        // A file default, one cable overriding it with Young's modulus: EA = E π d² / 4.
        let text = base_text().replacen(
            "[[cable]]",
            "[cable_properties]\ndiameter = 0.004\nlinear_density = 0.064\naxial_stiffness = 8.2e5\n[[cable]]\nyoungs_modulus = 1.0e11",
            1,
        );
        let robot = robot_from_toml(&text, "robot.toml").unwrap();
        let ea = 1.0e11 * std::f64::consts::PI * 0.004f64.powi(2) / 4.0;
        assert_relative_eq!(robot.cables[0].properties.axial_stiffness, ea);
        assert_eq!(robot.cables[0].properties.linear_density, 0.064);
        assert_eq!(robot.cables[1].properties.axial_stiffness, 8.2e5);
        let back = robot_from_toml(&robot_to_toml(&robot), "round trip").unwrap();
        assert_eq!(back, robot);
        let m = message(&base_text().replacen("[[cable]]", "[[cable]]\naxial_stiffness = -5.0", 1));
        assert!(
            m.contains("cable 1") && m.contains("axial_stiffness"),
            "{m}"
        );
        let m = message(&base_text().replacen(
            "[[cable]]",
            "[[cable]]\naxial_stiffness = 5.0\nyoungs_modulus = 1e9",
            1,
        ));
        assert!(m.contains("not both"), "{m}");
    }

    #[test]
    fn an_impossible_inertia_is_refused() {
        let text = |d: &str| {
            format!(
                "{}[platform]\nmass = 1.0\ninertia_diagonal = {d}\n",
                base_text()
            )
        };
        assert!(robot_from_toml(&text("[1.0, 1.0, 1.0]"), "r").is_ok());
        let m = message(&text("[1.0, 1.0, -1.0]"));
        assert!(m.contains("positive semi-definite"), "{m}");
        let m = message(&text("[1.0, 1.0, 5.0]"));
        assert!(m.contains("triangle"), "{m}");
    }
}

mod grasp {
    use super::*;

    fn request(mass: f64, mu: f64, method: GraspMethod, squeeze: Option<f64>) -> GraspRequest {
        GraspRequest {
            object_mass: mass,
            com_offset: Vector3::zeros(),
            mu,
            gamma: 1.0,
            squeeze,
            method,
        }
    }

    #[test]
    fn least_squeeze_is_mg_over_two_mu() {
        let robot = seed8();
        let g = robot.gravity.norm();
        for mu in [1.0, 0.5, 0.25] {
            let sol = solve_grasp(&robot, &home(), &request(1.0, mu, GraspMethod::Socp, None))
                .expect("grasp");
            let min = sol.min_squeeze.expect("friction can hold it");
            assert_relative_eq!(min, g / (2.0 * mu), max_relative = 1e-6);
        }
    }

    #[test]
    fn seed_experiment_six_newtons_hold_and_too_little_slips() {
        let robot = seed8();
        let at = |s| {
            solve_grasp(
                &robot,
                &home(),
                &request(1.0, 1.0, GraspMethod::Socp, Some(s)),
            )
            .expect("grasp")
        };
        let six = at(6.0);
        assert!(six.holds);
        assert_relative_eq!(six.finger_normal_forces[0], 6.0, max_relative = 1e-6);
        assert_relative_eq!(six.finger_normal_forces[1], 6.0, max_relative = 1e-6);
        assert!(contacts_outside_cones(&six.contact_forces, 1.0, 1.0, 1e-7).is_empty());
        // The model needs 4.9 N per finger: 5 N holds by the model, 4.5 N slips.
        assert!(at(5.0).holds);
        let weak = at(4.5);
        assert!(!weak.holds);
        assert!(matches!(weak.status, GraspStatus::Infeasible { .. }));
    }

    #[test]
    fn every_method_balances_the_object_and_socp_stays_in_the_cones() {
        let robot = seed8();
        let pose = Pose::from_rpy_deg([0.5, -0.3, 1.2], [12.0, -8.0, 30.0]).expect("pose");
        for method in GraspMethod::ALL.iter().copied() {
            let mut req = request(2.0, 0.8, method, None);
            req.com_offset = Vector3::new(0.05, 0.0, -0.05);
            let sol = solve_grasp(&robot, &pose, &req).expect("grasp");
            assert!(sol.residual < 1e-7, "{method}: residual {}", sol.residual);
            if method == GraspMethod::Socp {
                assert_eq!(sol.status, GraspStatus::InCones);
                assert!(contacts_outside_cones(&sol.contact_forces, 0.8, 1.0, 1e-7).is_empty());
            }
            if method == GraspMethod::Qp {
                assert!(sol.contact_forces.iter().all(|f| f[2] >= -1e-8));
            }
        }
        // pinv squeezes nothing: its normal forces cannot carry a hanging object by friction.
        let pinv = solve_grasp(&robot, &home(), &request(1.0, 1.0, GraspMethod::Pinv, None))
            .expect("grasp");
        assert!(matches!(pinv.status, GraspStatus::OutsideCones { .. }));
    }

    #[test]
    fn object_wrench_is_weight_in_the_tool_frame() {
        let robot = seed8();
        let pose = Pose::from_rpy_deg([0.0, 0.0, 1.0], [90.0, 0.0, 0.0]).expect("pose");
        // Rolled 90° about x: world −z is tool +y... R^T (0,0,−g) = (0, −g·sin, −g·cos) → (0, −9.8, 0).
        let fo = object_wrench(&robot, &pose, 1.0, &Vector3::zeros());
        assert_relative_eq!(
            fo,
            Vector6::new(0.0, -9.8, 0.0, 0.0, 0.0, 0.0),
            epsilon = 1e-12
        );
        let fo = object_wrench(&robot, &home(), 1.0, &Vector3::new(0.1, 0.0, 0.0));
        assert_relative_eq!(fo[4], 0.98, epsilon = 1e-12); // (0.1,0,0) × (0,0,−9.8) = (0, 0.98, 0)
    }

    #[test]
    fn contact_map_maps_normal_forces_and_moments() {
        let gripper = seed8().gripper.expect("gripper");
        let cs = contacts(&gripper);
        assert_eq!(cs.len(), 8);
        let g = contact_map(&cs);
        assert_eq!(g.shape(), (6, 32));
        // Unit normal force at contact 1 (finger 1 at +y, corner +x +z) pushes along −y.
        let col = g.column(2);
        assert_relative_eq!(col[1], -1.0, epsilon = 1e-12);
        let p = cs[0].position;
        let m = p.cross(&Vector3::new(0.0, -1.0, 0.0));
        assert_relative_eq!(Vector3::new(col[3], col[4], col[5]), m, epsilon = 1e-12);
        // f4 is a moment about the normal.
        assert_relative_eq!(g[(4, 3)], -1.0, epsilon = 1e-12);
    }
}

fn random_pose() -> impl Strategy<Value = Pose> {
    (
        -2.0..2.0f64,
        -2.0..2.0f64,
        0.6..2.5f64,
        -25.0..25.0f64,
        -25.0..25.0f64,
        -40.0..40.0f64,
    )
        .prop_map(|(x, y, z, r, p, yaw)| {
            Pose::from_rpy_deg([x, y, z], [r, p, yaw]).expect("finite")
        })
}

fn random_wrench() -> impl Strategy<Value = Wrench> {
    (
        -300.0..300.0f64,
        -300.0..300.0f64,
        -2500.0..-500.0f64,
        -80.0..80.0f64,
        -80.0..80.0f64,
        -80.0..80.0f64,
    )
        .prop_map(|(a, b, c, d, e, f)| Wrench::from_array([a, b, c, d, e, f]).expect("finite"))
}

/// A pose where Levenberg–Marquardt from home stops in a local minimum (rpy 15.2°, −11.6°,
/// 30.5° with 1.8 mm of residual; found by the property test below): the restarts of `fk` reach
/// the true pose.
#[test]
fn fk_escapes_the_local_minimum_near_a_corner() {
    let robot = seed8();
    let pose = Pose {
        position: Vector3::new(-1.8686264093695402, -1.9846453633169323, 0.6),
        rotation: UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
            0.9298182160952492,
            0.17945512386324144,
            -0.10486076676123403,
            0.30370736430143314,
        )),
    };
    let lengths = ik(&robot, &pose).expect("ik").lengths;
    let home = Pose::from_position(robot.home_position);
    let sol = fk(&robot, &lengths, &home, &FkOptions::default()).expect("fk");
    assert!(sol.converged, "residual {}", sol.residual);
    assert!((sol.pose.position - pose.position).norm() < 1e-9);
    assert!(sol.pose.rotation.angle_to(&pose.rotation) < 1e-9);
}

/// FK from home over 20,000 seeded poses of the property test's range (the whole frame, tilts up
/// to 25°, yaw up to 40°): every one is recovered. Without the restarts one of them was not.
#[test]
fn fk_recovers_twenty_thousand_seeded_poses() {
    let robot = seed8();
    let home = Pose::from_position(robot.home_position);
    let mut rng = common::Rng(42);
    for _ in 0..20_000 {
        let pose = Pose::from_rpy_deg(
            [
                rng.range(-2.0, 2.0),
                rng.range(-2.0, 2.0),
                rng.range(0.6, 2.5),
            ],
            [
                rng.range(-25.0, 25.0),
                rng.range(-25.0, 25.0),
                rng.range(-40.0, 40.0),
            ],
        )
        .expect("finite");
        let lengths = ik(&robot, &pose).expect("ik").lengths;
        let sol = fk(&robot, &lengths, &home, &FkOptions::default()).expect("fk");
        assert!(
            sol.converged
                && (sol.pose.position - pose.position).norm() < 1e-9
                && sol.pose.rotation.angle_to(&pose.rotation) < 1e-9,
            "{:?} rpy {:?}: residual {}, orientation off by {} rad",
            pose.position,
            pose.rpy_deg(),
            sol.residual,
            sol.pose.rotation.angle_to(&pose.rotation)
        );
    }
}

/// The packed (4 cables per SIMD group) inverse kinematics against the per-cable textbook
/// formula of `common::structure`, for cable counts that fill groups exactly, partly and more
/// than twice (6 = 4 + 2, 8, 9, 13): lengths, J_inv, platform points.
#[test]
fn packed_ik_matches_the_per_cable_formula_for_any_cable_count() {
    use cdpr::core::kinematics::PackedCables;
    use cdpr::core::robot::Cable;
    let mut rng = common::Rng(0x1C_0DE);
    for n in [6, 8, 9, 13] {
        let (u, s) = common::random_geometry(&mut rng, n, 0.3);
        let mut robot = seed8();
        let limits = robot.cables[0].limits;
        robot.cables = u
            .iter()
            .zip(&s)
            .map(|(u, s)| Cable {
                frame_point: *u,
                platform_point: *s,
                limits,
                properties: Default::default(),
            })
            .collect();
        let packed = PackedCables::new(&robot);
        let mut state = ik(&robot, &home()).expect("ik");
        for _ in 0..50 {
            let (o, r) = common::random_pose(&mut rng);
            let pose = Pose {
                position: o,
                rotation: UnitQuaternion::from_matrix(&r),
            };
            packed.ik_into(&pose, &mut state).expect("ik");
            let r = pose.rotation.to_rotation_matrix().into_inner();
            let a = common::structure(&u, &s, &o, &r);
            for i in 0..n {
                let l = r * s[i] + o - u[i];
                assert!(
                    (state.lengths[i] - l.norm()).abs() < 1e-12,
                    "n {n}, cable {}",
                    i + 1
                );
                let p = r * s[i] + o;
                assert!((state.platform_points_world[i] - p).norm() < 1e-12);
                for k in 0..6 {
                    let (got, want) = (state.jacobian[(i, k)], a[(k, i)]);
                    assert!(
                        (got - want).abs() < 1e-12,
                        "n {n}, J_inv[{i}][{k}]: {got} vs {want}"
                    );
                }
            }
        }
    }
}

proptest! {
    // A fixed seed: CI sees the same cases on every run (a failure is a bug to fix, not luck).
    #![proptest_config(ProptestConfig {
        cases: 200,
        rng_seed: RngSeed::Fixed(0x5EED_0200),
        ..ProptestConfig::default()
    })]

    #[test]
    fn jinv_matches_finite_differences(pose in random_pose(), k in 0usize..6) {
        let robot = seed8();
        let state = ik(&robot, &pose).expect("ik");
        let h = 1e-6;
        let mut xi = [0.0; 6];
        xi[k] = 1.0;
        let dx = Vector3::new(xi[0], xi[1], xi[2]) * h;
        let dth = Vector3::new(xi[3], xi[4], xi[5]) * h;
        let plus = ik(&robot, &pose.perturbed(&dx, &dth)).expect("ik");
        let minus = ik(&robot, &pose.perturbed(&-dx, &-dth)).expect("ik");
        let speeds = state.cable_speeds(&Vector6::from_column_slice(&xi));
        for (i, speed) in speeds.iter().enumerate() {
            let fd = (plus.lengths[i] - minus.lengths[i]) / (2.0 * h);
            prop_assert!((fd - speed).abs() < 1e-6, "cable {}: fd {} vs J {}", i + 1, fd, speed);
        }
    }

    #[test]
    fn fk_recovers_the_pose(pose in random_pose()) {
        let robot = seed8();
        let lengths = ik(&robot, &pose).expect("ik").lengths;
        let sol = fk(&robot, &lengths, &Pose::from_position(robot.home_position), &FkOptions::default()).expect("fk");
        prop_assert!(sol.converged, "residual {}", sol.residual);
        prop_assert!((sol.pose.position - pose.position).norm() < 1e-9, "{:?} vs {:?}", sol.pose.position, pose.position);
        prop_assert!(sol.pose.rotation.angle_to(&pose.rotation) < 1e-9);
    }

    #[test]
    fn tension_methods_balance_the_wrench_within_limits(
        pose in random_pose(),
        wrench in random_wrench(),
        t_max in prop_oneof![Just(f64::INFINITY), 800.0..3000.0f64],
        t_min in 0.0..50.0f64,
    ) {
        let mut robot = seed8();
        robot.set_all_limits(Some(t_min), Some(t_max)).expect("limits");
        let state = ik(&robot, &pose).expect("ik");
        let w = wrench.to_vector().norm();
        let mut solver = TensionSolver::new();
        let pinv = solver.solve(&robot, &state, &wrench, TensionMethod::Pinv).expect("pinv");
        prop_assert!(pinv.residual < 1e-8 * w);
        let qp = solver.solve(&robot, &state, &wrench, TensionMethod::Qp).expect("qp");
        let lp = solver.solve(&robot, &state, &wrench, TensionMethod::Lp).expect("lp");
        if pinv.status.is_feasible() {
            prop_assert!(qp.status.is_feasible(), "qp {:?} although pinv is feasible", qp.status);
            prop_assert!(qp.objective <= pinv.objective * (1.0 + 1e-9));
        }
        for sol in [&qp, &lp] {
            if sol.status.is_feasible() {
                prop_assert!(sol.residual < 1e-8 * w, "{}: residual {}", sol.method, sol.residual);
                for (t, c) in sol.tensions.iter().zip(&robot.cables) {
                    prop_assert!(*t >= c.limits.min - 1e-9 && *t <= c.limits.max + 1e-9);
                }
            }
        }
        prop_assert_eq!(qp.status.is_feasible(), lp.status.is_feasible());
        if lp.status.is_feasible() {
            let qp_sum: f64 = qp.tensions.iter().sum();
            prop_assert!(lp.objective <= qp_sum * (1.0 + 1e-7) + 1e-6);
        }
    }
}

mod cable;
mod common;
mod dynamics;
mod executable;
mod fast;
mod import;
mod margin;
#[path = "../common/mutate.rs"]
mod mutate;
mod mutation;
mod mutation_inputs;
mod pass_through;
mod report;
mod room;
mod sim;
mod trajectory;
mod workspace;
