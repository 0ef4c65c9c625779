//! Real cables: pulley kinematics, the elastic catenary and the sagging statics.

use std::f64::consts::PI;

use approx::assert_relative_eq;
use cdpr::core::cable::elastic::unstretched_length;
use cdpr::core::cable::pulley::NO_PULLEY_RADIUS;
use cdpr::core::cable::sagging::{SaggingSolver, SaggingStatus, SpanPlane};
use cdpr::core::cable::{
    cable_curves, model_statics, pulley_path, CableMaterial, CableModel, Pulley, PulleySide,
};
use cdpr::core::kinematics::{fk, ik, FkOptions};
use cdpr::core::model_file::{builtin_robot, robot_from_toml, robot_to_toml};
use cdpr::core::tension::{TensionMethod, TensionSolver};
use cdpr::core::{Pose, Robot, Wrench};
use nalgebra::{Vector3, Vector6};
use proptest::prelude::*;
use proptest::test_runner::RngSeed;

use super::common::Rng;

fn with_pulleys(radius: f64, axis: Vector3<f64>, side: PulleySide) -> Robot {
    let mut robot = builtin_robot("seed8").unwrap();
    for c in &mut robot.cables {
        c.properties.pulley = Some(Pulley::new(radius, axis, side).unwrap());
    }
    robot.validated().unwrap()
}

fn random_pose(rng: &mut Rng) -> Pose {
    Pose::from_rpy(
        Vector3::new(
            rng.range(-1.5, 1.5),
            rng.range(-1.5, 1.5),
            rng.range(0.5, 2.5),
        ),
        rng.range(-0.3, 0.3),
        rng.range(-0.3, 0.3),
        rng.range(-0.5, 0.5),
    )
}

/// Closed-form inextensible catenary between equal heights: 2 (H/w) sinh(w h / 2H) = L.
fn closed_form_h(w: f64, span: f64, l0: f64, rise: f64) -> f64 {
    // For unequal heights: √(L² − v²) = 2 (H/w) sinh(w h / 2H); the left side decreases in H.
    let target = (l0 * l0 - rise * rise).sqrt();
    let (mut lo, mut hi) = (1e-6_f64, 1e9_f64);
    for _ in 0..300 {
        let mid = (lo * hi).sqrt();
        let len = 2.0 * mid / w * (w * span / (2.0 * mid)).sinh();
        if len > target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    (lo * hi).sqrt()
}

#[test]
fn pulley_lengths_derivative_is_j_inv() {
    let mut rng = Rng(11);
    for (axis, side) in [
        (Vector3::z(), PulleySide::Over),
        (Vector3::z(), PulleySide::Under),
        (Vector3::new(0.3, -0.2, 1.0), PulleySide::Over),
    ] {
        let robot = with_pulleys(0.08, axis, side);
        for _ in 0..20 {
            let pose = random_pose(&mut rng);
            let state = ik(&robot, &pose).unwrap();
            let h = 1e-6;
            for k in 0..6 {
                let mut d = Vector6::zeros();
                d[k] = h;
                let dx = Vector3::new(d[0], d[1], d[2]);
                let dt = Vector3::new(d[3], d[4], d[5]);
                let plus = ik(&robot, &pose.perturbed(&dx, &dt)).unwrap();
                let minus = ik(&robot, &pose.perturbed(&-dx, &-dt)).unwrap();
                for i in 0..8 {
                    let fd = (plus.lengths[i] - minus.lengths[i]) / (2.0 * h);
                    assert!(
                        (fd - state.jacobian[(i, k)]).abs() < 1e-7,
                        "cable {i}, column {k}: finite difference {fd} vs J_inv {}",
                        state.jacobian[(i, k)]
                    );
                }
            }
        }
    }
}

#[test]
fn pulley_straight_below_the_rim_wraps_half_a_turn() {
    let u = Vector3::new(1.0, 2.0, 3.0);
    let r = 0.1;
    let p = Pulley::new(r, Vector3::z(), PulleySide::Over).unwrap();
    // The platform point right below the far rim of the wheel (which swivels towards +x).
    let b = u + Vector3::new(2.0 * r, 0.0, -5.0);
    let path = pulley_path(&u, &p, &b).unwrap();
    assert_relative_eq!(path.wrap_angle, PI, epsilon = 1e-12);
    assert_relative_eq!(path.length, PI * r + 5.0, epsilon = 1e-12);
    assert_relative_eq!(
        path.exit_point,
        u + Vector3::new(2.0 * r, 0.0, 0.0),
        epsilon = 1e-12
    );
    assert_relative_eq!(path.direction, -Vector3::z(), epsilon = 1e-12);
    // Under: the cable comes down the axis and leaves under the wheel: a quarter turn.
    let q = Pulley::new(r, Vector3::z(), PulleySide::Under).unwrap();
    let b = u + Vector3::new(3.0, 0.0, -r);
    let path = pulley_path(&u, &q, &b).unwrap();
    assert_relative_eq!(path.wrap_angle, PI / 2.0, epsilon = 1e-12);
    assert_relative_eq!(path.length, PI * r / 2.0 + 3.0 - r, epsilon = 1e-12);
}

#[test]
fn pulley_tangent_point_is_on_the_wheel_and_the_cable_leaves_tangentially() {
    let mut rng = Rng(5);
    for _ in 0..200 {
        let axis = Vector3::new(rng.range(-0.5, 0.5), rng.range(-0.5, 0.5), 1.0);
        let side = if rng.chance(0.5) {
            PulleySide::Over
        } else {
            PulleySide::Under
        };
        let p = Pulley::new(rng.range(0.01, 0.3), axis, side).unwrap();
        let u = Vector3::new(rng.range(-3.0, 3.0), rng.range(-3.0, 3.0), 3.5);
        let b = Vector3::new(
            rng.range(-3.0, 3.0),
            rng.range(-3.0, 3.0),
            rng.range(0.0, 3.0),
        );
        let path = pulley_path(&u, &p, &b).unwrap();
        let radius = path.exit_point - path.wheel_center;
        assert_relative_eq!(radius.norm(), p.radius, epsilon = 1e-12);
        assert!(radius.dot(&path.direction).abs() < 1e-12);
        assert!(
            path.direction
                .dot(&p.axis.cross(&path.swivel_direction))
                .abs()
                < 1e-12
        );
        assert_relative_eq!(
            path.exit_point + path.direction * path.free_length,
            b,
            epsilon = 1e-11
        );
        assert!((0.0..2.0 * PI).contains(&path.wrap_angle));
    }
}

#[test]
fn packed_pulley_ik_matches_the_per_cable_formula() {
    let mut rng = Rng(3);
    let robot = with_pulleys(0.05, Vector3::new(0.1, 0.0, 1.0), PulleySide::Under);
    for _ in 0..50 {
        let pose = random_pose(&mut rng);
        let state = ik(&robot, &pose).unwrap();
        for (i, c) in robot.cables.iter().enumerate() {
            let b = pose.world_from_platform(&c.platform_point);
            let path = pulley_path(&c.frame_point, &c.properties.pulley.unwrap(), &b).unwrap();
            assert_relative_eq!(state.lengths[i], path.length, epsilon = 1e-12);
            assert_relative_eq!(state.exit_points[i], path.exit_point, epsilon = 1e-12);
            assert_relative_eq!(state.unit_vector(i), path.direction, epsilon = 1e-12);
        }
    }
}

proptest! {
    // A fixed seed: CI sees the same cases on every run.
    #![proptest_config(ProptestConfig {
        cases: 256,
        rng_seed: RngSeed::Fixed(0x5EED_0010),
        ..ProptestConfig::default()
    })]
    /// The packed SIMD pulley IK against the scalar `pulley_path`, cable by cable, to 1e-12, over
    /// random robots (6 to 13 cables, so partial groups too; random exits, platform points,
    /// radii, axes in every direction, both sides, some cables without a pulley, some platform
    /// points exactly on their swivel axis, a few inside their wheel) and random poses. Where the SIMD path refuses a pose,
    /// the first cable it names is the first one the scalar path finds inside its wheel.
    #[test]
    fn packed_pulley_ik_is_the_scalar_path(seed in any::<u64>(), n in 6usize..14) {
        let mut rng = Rng(seed);
        let mut robot = builtin_robot("seed8").unwrap();
        let template = robot.cables[0];
        robot.cables = vec![template; n];
        let pose = Pose::from_rpy(
            Vector3::new(rng.range(-2.0, 2.0), rng.range(-2.0, 2.0), rng.range(0.0, 3.0)),
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
            rng.range(-PI, PI),
        );
        let with_pulley = rng.chance(0.9);
        for c in &mut robot.cables {
            let axis = Vector3::new(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0), rng.range(-1.0, 1.0));
            let side = if rng.chance(0.5) { PulleySide::Over } else { PulleySide::Under };
            c.platform_point = Vector3::new(rng.range(-0.5, 0.5), rng.range(-0.5, 0.5), rng.range(-0.5, 0.5));
            c.properties.pulley = (with_pulley || rng.chance(0.5))
                .then(|| Pulley::new(rng.range(0.005, 0.3), axis, side).unwrap());
            c.frame_point = match c.properties.pulley {
                // Straight below the wheel's entry along the axis: ρ = 0, the wheel turns to its
                // reference direction.
                Some(p) if rng.chance(0.1) => {
                    pose.world_from_platform(&c.platform_point) + p.entry_axis() * rng.range(0.5, 4.0)
                }
                // The platform point inside the wheel, half a radius from the swivel axis.
                Some(p) if rng.chance(0.02) => {
                    pose.world_from_platform(&c.platform_point) - p.reference_direction() * (0.5 * p.radius)
                }
                _ => Vector3::new(rng.range(-4.0, 4.0), rng.range(-4.0, 4.0), rng.range(-1.0, 4.0)),
            };
        }
        let scalar: Vec<_> = robot
            .cables
            .iter()
            .map(|c| {
                let p = c.properties.pulley.unwrap_or(Pulley {
                    radius: NO_PULLEY_RADIUS,
                    axis: Vector3::z(),
                    side: PulleySide::Over,
                });
                let b = pose.world_from_platform(&c.platform_point);
                (b, pulley_path(&c.frame_point, &p, &b))
            })
            .collect();
        if !robot.has_pulleys() {
            return Ok(());
        }
        match ik(&robot, &pose) {
            Err(e) => {
                let first = scalar.iter().position(|(_, path)| path.is_none());
                prop_assert!(first.is_some(), "SIMD refused a pose the scalar path takes: {e}");
                let needle = format!("cable {}:", first.unwrap() + 1);
                prop_assert!(e.to_string().contains(&needle), "{e}");
            }
            Ok(state) => {
                for (i, (b, path)) in scalar.iter().enumerate() {
                    let path = path.unwrap();
                    let t = path.direction;
                    let moment = (b - pose.position).cross(&t);
                    prop_assert!((state.lengths[i] - path.length).abs() < 1e-12, "cable {i}: {} vs {}", state.lengths[i], path.length);
                    prop_assert!((state.exit_points[i] - path.exit_point).amax() < 1e-12, "cable {i}");
                    prop_assert!((state.platform_points_world[i] - b).amax() < 1e-12, "cable {i}");
                    for k in 0..3 {
                        prop_assert!((state.jacobian[(i, k)] - t[k]).abs() < 1e-12, "cable {i}, column {k}");
                        prop_assert!((state.jacobian[(i, k + 3)] - moment[k]).abs() < 1e-12, "cable {i}, column {}", k + 3);
                    }
                }
            }
        }
    }
}

#[test]
fn pulley_radius_to_zero_is_the_point_model() {
    let point = builtin_robot("seed8").unwrap();
    let tiny = with_pulleys(1e-9, Vector3::z(), PulleySide::Over);
    let mut rng = Rng(9);
    for _ in 0..20 {
        let pose = random_pose(&mut rng);
        let (a, b) = (ik(&point, &pose).unwrap(), ik(&tiny, &pose).unwrap());
        for i in 0..8 {
            // The arc r β ≤ 2π r and the tangent point moves by ≤ 2r.
            assert!((a.lengths[i] - b.lengths[i]).abs() < 1e-8);
        }
        assert!((&a.jacobian - &b.jacobian).amax() < 1e-8);
        assert!(a.exit_points.is_empty() && b.exit_points.len() == 8);
    }
}

#[test]
fn pulleys_lengthen_the_seed_cables_and_fk_inverts_them() {
    let robot = with_pulleys(0.05, Vector3::z(), PulleySide::Over);
    let home = Pose::from_position(Vector3::new(0.0, 0.0, 1.0));
    let state = ik(&robot, &home).unwrap();
    let point = ik(&builtin_robot("seed8").unwrap(), &home).unwrap();
    for i in 0..8 {
        // Wrapping over the top adds about r (π/2 + the cable's angle below the horizontal).
        let extra = state.lengths[i] - point.lengths[i];
        assert!(extra > 0.05 && extra < 0.05 * PI, "cable {i}: {extra}");
    }
    let pose = Pose::from_rpy(Vector3::new(0.4, -0.7, 1.8), 0.1, -0.05, 0.2);
    let lengths = ik(&robot, &pose).unwrap().lengths;
    let sol = fk(&robot, &lengths, &home, &FkOptions::default()).unwrap();
    assert!(sol.converged);
    assert!((sol.pose.position - pose.position).norm() < 1e-9);
}

#[test]
fn catenary_inextensible_limit_is_the_closed_form() {
    let w = 0.064 * 9.81;
    for (span, rise, l0) in [(10.0, 0.0, 10.5), (12.0, -4.0, 13.0), (6.0, 3.0, 7.5)] {
        let m = CableMaterial::new(0.064, f64::INFINITY, 9.81).unwrap();
        let c = m.solve_length(span, rise, l0).unwrap();
        let h = closed_form_h(w, span, l0, rise);
        assert_relative_eq!(c.horizontal_force, h, max_relative = 1e-9);
        // Both vertical end forces carry the weight; the stretched length is L0.
        assert_relative_eq!(
            c.vertical_force_at_from() + c.vertical_force_at_to,
            w * l0,
            max_relative = 1e-12
        );
        assert_eq!(c.stretched_length(), l0);
        // The tension grows with height by w per metre (inextensible).
        assert_relative_eq!(c.tension_to() - c.tension_from(), w * rise, epsilon = 1e-9);
        // A very stiff elastic cable tends to the same.
        let e = CableMaterial::new(0.064, 1e14, 9.81).unwrap();
        let ce = e.solve_length(span, rise, l0).unwrap();
        assert_relative_eq!(ce.horizontal_force, h, max_relative = 1e-7);
    }
    // The symmetric sag of the closed form: (H/w)(cosh(w h / 2H) − 1).
    let m = CableMaterial::new(0.064, f64::INFINITY, 9.81).unwrap();
    let c = m.solve_length(10.0, 0.0, 10.5).unwrap();
    let h = c.horizontal_force;
    assert_relative_eq!(
        c.max_sag(),
        h / w * ((w * 10.0 / (2.0 * h)).cosh() - 1.0),
        max_relative = 1e-10
    );
}

#[test]
fn catenary_weightless_limit_is_the_straight_elastic_cable() {
    let (span, rise, ea, t) = (4.0, -3.0, 1e5, 500.0);
    let chord = 5.0;
    let l0 = unstretched_length(chord, t, ea);
    for rho in [0.0, 1e-9] {
        let m = CableMaterial::new(1.0, ea, 0.0)
            .map(|mut m| {
                if rho > 0.0 {
                    m.linear_density = rho;
                    m.gravity = 1.0;
                }
                m
            })
            .unwrap();
        let c = m.solve_length(span, rise, l0).unwrap();
        assert_relative_eq!(c.tension_to(), t, max_relative = 1e-6);
        assert_relative_eq!(c.horizontal_force, t * span / chord, max_relative = 1e-6);
        assert_relative_eq!(c.stretched_length(), chord, max_relative = 1e-9);
        assert!(c.max_sag() < 1e-9);
        let e = m.solve_end_tension(span, rise, t, None).unwrap();
        assert_relative_eq!(e.unstretched_length, l0, max_relative = 1e-9);
    }
}

#[test]
fn every_profile_segment_is_in_equilibrium() {
    // A stretchy, heavy cable so that stretch and sag are both measurable.
    let m = CableMaterial::new(0.5, 2e4, 9.81).unwrap();
    let c = m.solve_length(8.0, -2.0, 8.6).unwrap();
    let n = 4001;
    let pts = c.profile(n);
    let ds = c.unstretched_length / (n - 1) as f64;
    let w = 0.5 * 9.81;
    let mut previous_v = None;
    for k in 0..n - 1 {
        let (dx, dz) = (pts[k + 1].0 - pts[k].0, pts[k + 1].1 - pts[k].1);
        let len = dx.hypot(dz);
        // Hooke: the segment's stretch gives its tension; the tension is along the segment.
        let t = (len / ds - 1.0) * 2e4;
        let (fx, fz) = (t * dx / len, t * dz / len);
        assert_relative_eq!(fx, c.horizontal_force, max_relative = 1e-5);
        if let Some(v) = previous_v {
            // The vertical force grows by the segment's weight from one segment to the next.
            assert_relative_eq!(fz - v, w * ds, max_relative = 1e-3);
        }
        previous_v = Some(fz);
    }
    let end = pts[n - 1];
    assert_relative_eq!(end.0, 8.0, epsilon = 1e-11);
    assert_relative_eq!(end.1, -2.0, epsilon = 1e-11);
}

#[test]
fn symmetric_span_has_symmetric_forces_and_profile() {
    let m = CableMaterial::new(0.024, 1e6, 9.8).unwrap();
    let c = m.solve_length(7.0, 0.0, 7.05).unwrap();
    assert_relative_eq!(
        c.vertical_force_at_to,
        c.weight() / 2.0,
        max_relative = 1e-12
    );
    assert_relative_eq!(
        c.vertical_force_at_from(),
        c.weight() / 2.0,
        max_relative = 1e-12
    );
    assert_relative_eq!(c.tension_from(), c.tension_to(), max_relative = 1e-12);
    let pts = c.profile(101);
    for k in 0..101 {
        let (a, b) = (pts[k], pts[100 - k]);
        assert_relative_eq!(a.0, 7.0 - b.0, epsilon = 1e-12);
        assert_relative_eq!(a.1, b.1, epsilon = 1e-12);
    }
    // The lowest point is mid-span, at the sag.
    assert_relative_eq!(-pts[50].1, c.max_sag(), max_relative = 1e-12);
}

#[test]
fn steep_cable_keeps_its_accuracy() {
    let m = CableMaterial::new(0.064, 8.2e5, 9.81).unwrap();
    let vertical = m.solve_end_tension(0.0, -10.0, 300.0, None).unwrap();
    for span in [1e-3, 1e-6, 1e-9] {
        let c = m.solve_end_tension(span, -10.0, 300.0, None).unwrap();
        // Tends to the vertical closed form.
        assert_relative_eq!(
            c.unstretched_length,
            vertical.unstretched_length,
            max_relative = 1e-6
        );
        assert_relative_eq!(c.tension_from(), 300.0 + c.weight(), max_relative = 1e-6);
        // Round trip through the length form reproduces the forces.
        let back = m.solve_length(span, -10.0, c.unstretched_length).unwrap();
        assert_relative_eq!(back.tension_to(), 300.0, max_relative = 1e-9);
        assert_relative_eq!(
            back.horizontal_force,
            c.horizontal_force,
            max_relative = 1e-6
        );
        let (x, z) = back.point(back.unstretched_length);
        assert!((x - span).abs() < 1e-12 && (z + 10.0).abs() < 1e-11);
    }
}

#[test]
fn taut_cable_sag_tends_to_the_parabola() {
    let m = CableMaterial::new(0.024, 1e6, 9.81).unwrap();
    let w = 0.024 * 9.81;
    for t in [1e3, 1e4, 1e5] {
        let c = m.solve_end_tension(6.0, 0.0, t, None).unwrap();
        let h = c.horizontal_force;
        // The parabola w h² / 8H, with the weight per stretched length w / (1 + T/EA).
        let stretched_w = w / (1.0 + t / 1e6);
        assert_relative_eq!(
            c.max_sag(),
            stretched_w * 36.0 / (8.0 * h),
            max_relative = 1e-3
        );
        let back = m.solve_length(6.0, 0.0, c.unstretched_length).unwrap();
        assert_relative_eq!(back.horizontal_force, h, max_relative = 1e-9);
        assert_relative_eq!(back.max_sag(), c.max_sag(), max_relative = 1e-8);
    }
}

#[test]
fn catenary_bad_input_is_an_error() {
    assert!(CableMaterial::new(0.0, 1e6, 9.81).is_err());
    assert!(CableMaterial::new(-1.0, 1e6, 9.81).is_err());
    assert!(CableMaterial::new(0.1, 0.0, 9.81).is_err());
    assert!(CableMaterial::new(0.1, f64::NAN, 9.81).is_err());
    let m = CableMaterial::new(0.1, f64::INFINITY, 9.81).unwrap();
    let e = m.solve_length(10.0, 0.0, 9.0).unwrap_err().to_string();
    assert!(e.contains("cannot reach"), "{e}");
    assert!(m.solve_length(0.0, 0.0, 1.0).is_err());
    assert!(m.solve_end_tension(5.0, -1.0, -3.0, None).is_err());
    assert!(Pulley::new(0.0, Vector3::z(), PulleySide::Over).is_err());
    assert!(Pulley::new(-0.1, Vector3::z(), PulleySide::Over).is_err());
    assert!(Pulley::new(0.1, Vector3::zeros(), PulleySide::Over).is_err());
}

#[test]
fn sagging_statics_at_seed_home_converge_near_the_ideal_tensions() {
    let robot = builtin_robot("seed8").unwrap();
    let pose = Pose::from_position(Vector3::new(0.0, 0.0, 1.0));
    let wrench = Wrench::from_array([0.0, 0.0, -1470.0, 0.0, 0.0, 0.0]).unwrap();
    let state = ik(&robot, &pose).unwrap();
    let ideal = TensionSolver::new()
        .solve(&robot, &state, &wrench, TensionMethod::ExactQp)
        .unwrap();
    let sag = SaggingSolver::new().solve(
        &robot,
        &state,
        &pose.position,
        &wrench.to_vector(),
        TensionMethod::ExactQp,
        &ideal.tensions,
    );
    assert_eq!(sag.status, SaggingStatus::Converged);
    assert!(sag.is_feasible());
    assert!(sag.residual < 1e-6 && sag.iterations < 10, "{sag:?}");
    // The platform's equilibrium with the catenaries' end forces, recomputed from the curves.
    let mut f = Vector3::zeros();
    let mut mo = Vector3::zeros();
    for (i, c) in sag.cables.iter().enumerate() {
        let force = -c.tangent_at_platform() * sag.tensions_at_platform[i];
        f += force;
        mo += (state.platform_points_world[i] - pose.position).cross(&force);
        // Each cable's end meets its platform point.
        let end = *c.curve(2).last().unwrap();
        assert!((end - state.platform_points_world[i]).norm() < 1e-9);
    }
    assert!((f - Vector3::new(0.0, 0.0, 1470.0)).norm() < 1e-6, "{f}");
    assert!(mo.norm() < 1e-6);
    // 6 mm Dyneema weighs 0.24 N/m: the upper end carries a little more than the ideal cable.
    for (i, d) in sag.change_from_ideal().iter().enumerate() {
        assert!(*d > 0.1 && *d < 3.0, "cable {i}: change {d} N");
        assert!(
            sag.max_sag[i] > 1e-4 && sag.max_sag[i] < 0.01,
            "{}",
            sag.max_sag[i]
        );
        assert!(sag.unstretched_lengths[i] < state.lengths[i]);
        assert!(sag.stretched_lengths[i] > state.lengths[i]);
    }
}

#[test]
fn sagging_statics_of_a_nearly_weightless_cable_are_the_ideal_ones() {
    let mut robot = builtin_robot("seed8").unwrap();
    for c in &mut robot.cables {
        c.properties.linear_density = 1e-9;
    }
    let pose = Pose::from_rpy(Vector3::new(0.5, -0.3, 1.4), 0.05, 0.0, 0.1);
    let wrench = Wrench::from_array([0.0, 0.0, -1470.0, 0.0, 0.0, 0.0]).unwrap();
    let state = ik(&robot, &pose).unwrap();
    let ideal = TensionSolver::new()
        .solve(&robot, &state, &wrench, TensionMethod::ExactQp)
        .unwrap();
    let m = model_statics(
        &robot,
        &state,
        &pose,
        &wrench,
        TensionMethod::ExactQp,
        &ideal,
        CableModel::Catenary,
    );
    let sag = m.sagging.unwrap();
    assert_eq!(sag.status, SaggingStatus::Converged);
    for i in 0..8 {
        assert_relative_eq!(sag.tensions[i], ideal.tensions[i], max_relative = 1e-6);
        let l0 = unstretched_length(state.lengths[i], ideal.tensions[i], 1e6);
        assert_relative_eq!(sag.unstretched_lengths[i], l0, max_relative = 1e-9);
    }
    let curves = cable_curves(&robot, &state, None, 10);
    assert_eq!(curves[0].len(), 2);
}

#[test]
fn elastic_model_gives_the_unstretched_lengths() {
    let robot = builtin_robot("seed8").unwrap();
    let pose = Pose::from_position(Vector3::new(0.0, 0.0, 1.0));
    let wrench = Wrench::from_array([0.0, 0.0, -1470.0, 0.0, 0.0, 0.0]).unwrap();
    let state = ik(&robot, &pose).unwrap();
    let ideal = TensionSolver::new()
        .solve(&robot, &state, &wrench, TensionMethod::ExactQp)
        .unwrap();
    let m = model_statics(
        &robot,
        &state,
        &pose,
        &wrench,
        TensionMethod::ExactQp,
        &ideal,
        CableModel::Elastic,
    );
    // 419.143 N on 5.70263 m of EA = 1 MN: 2.39 mm of stretch.
    assert_relative_eq!(
        m.unstretched_lengths[0],
        5.70263 / (1.0 + 419.143e-6),
        epsilon = 1e-5
    );
    assert!((state.lengths[0] - m.unstretched_lengths[0] - 2.39e-3).abs() < 1e-5);
    assert!(m.sagging.is_none());
}

#[test]
fn robot_files_carry_pulleys_and_reject_bad_ones() {
    let mut text = robot_to_toml(&builtin_robot("seed8").unwrap());
    text = text.replacen(
        "[platform]",
        "[cable_properties]\npulley_radius = 0.04\npulley_side = \"under\"\n\n[platform]",
        1,
    );
    let robot = robot_from_toml(&text, "test").unwrap();
    let p = robot.cables[3].properties.pulley.unwrap();
    assert_eq!(
        (p.radius, p.side, p.axis),
        (0.04, PulleySide::Under, Vector3::z())
    );
    let again = robot_from_toml(&robot_to_toml(&robot), "again").unwrap();
    assert_eq!(again, robot);
    for (bad, needle) in [
        ("pulley_radius = 0.0", "pulley_radius"),
        ("pulley_radius = -0.1", "pulley_radius"),
        ("pulley_radius = 0.1\npulley_axis = [0.0, 0.0, 0.0]", "axis"),
        ("pulley_side = \"over\"", "pulley_radius"),
        (
            "pulley_radius = 0.1\npulley_side = \"sideways\"",
            "over or under",
        ),
    ] {
        let t = text.replace("pulley_radius = 0.04\npulley_side = \"under\"", bad);
        let e = robot_from_toml(&t, "bad").unwrap_err().to_string();
        assert!(e.contains(needle), "{bad}: {e}");
    }
}

#[test]
fn span_plane_splits_a_cable_into_span_and_rise() {
    let p = SpanPlane::new(
        &Vector3::new(1.0, 1.0, 5.0),
        &Vector3::new(4.0, 5.0, 2.0),
        &Vector3::new(0.0, 0.0, -9.81),
    );
    assert_relative_eq!(p.span, 5.0, epsilon = 1e-12);
    assert_relative_eq!(p.rise, -3.0, epsilon = 1e-12);
    assert_relative_eq!(
        p.world((5.0, -3.0)),
        Vector3::new(4.0, 5.0, 2.0),
        epsilon = 1e-12
    );
}

#[test]
fn wirex_import_carries_pulleys_and_the_cable_material() {
    use cdpr::core::model_import::robot_from_wirex;
    let mut chains = String::new();
    for (i, (x, y, z)) in [
        (-2.0, -2.0, 3.0),
        (2.0, -2.0, 3.0),
        (2.0, 2.0, 3.0),
        (-2.0, 2.0, 3.0),
        (-2.0, -2.0, 0.0),
        (2.0, -2.0, 0.0),
        (2.0, 2.0, 0.0),
        (-2.0, 2.0, 0.0),
    ]
    .iter()
    .enumerate()
    {
        let (px, py, pz) = (-x * 0.1, -y * 0.1, if i % 2 == 0 { 0.2 } else { -0.2 });
        chains += &format!(
            "<chain id=\"{}\"><base x=\"{x}\" y=\"{y}\" z=\"{z}\" a11=\"1\" a21=\"0\" a31=\"0\" a12=\"0\" a22=\"1\" a32=\"0\" a13=\"0\" a23=\"0\" a33=\"1\" radius=\"0.05\"/><platform x=\"{px}\" y=\"{py}\" z=\"{pz}\"/></chain>",
            i + 1
        );
    }
    let text = format!(
        "<models><robot name=\"t\"><geometry>{chains}</geometry><platform mass=\"5\"/></robot><cable name=\"c\" elasticity=\"1.0e11\" radius=\"0.002\" weight=\"0.02\"/></models>"
    );
    let robot = robot_from_wirex("t", &text, "fixture.wcrfx").unwrap();
    let c = robot.cables[2].properties;
    assert_eq!(c.pulley.unwrap().radius, 0.05);
    assert_eq!(c.pulley.unwrap().axis, Vector3::z());
    assert_eq!(c.linear_density, 0.02);
    assert_relative_eq!(c.diameter, 0.004);
    assert_relative_eq!(
        c.axial_stiffness,
        1.0e11 * PI * 0.002 * 0.002,
        max_relative = 1e-12
    );
    assert!(robot.has_pulleys());
}

#[test]
fn pulley_arc_runs_on_the_wheel_from_the_entry_to_the_tangent_point() {
    let u = Vector3::new(0.0, 0.0, 3.0);
    let p = Pulley::new(0.1, Vector3::z(), PulleySide::Over).unwrap();
    let path = pulley_path(&u, &p, &Vector3::new(2.0, 1.0, 0.5)).unwrap();
    let arc = path.arc_points(&p.entry_axis(), 50);
    assert_relative_eq!(arc[0], u, epsilon = 1e-12);
    assert_relative_eq!(arc[49], path.exit_point, epsilon = 1e-12);
    let length: f64 = arc.windows(2).map(|w| (w[1] - w[0]).norm()).sum();
    assert_relative_eq!(length, 0.1 * path.wrap_angle, max_relative = 1e-3);
    for q in &arc {
        assert_relative_eq!((q - path.wheel_center).norm(), 0.1, epsilon = 1e-12);
    }
}
