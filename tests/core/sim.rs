//! Simulation: the forward stages against the mass matrix, the stiffness matrix against finite
//! differences, holding and settling (against the statics and the static compliance `K⁻¹ Δw`),
//! energy conservation and dissipation, the stable step, slack and divergence, and planned motions
//! (a quintic move, the task file's pick-and-place) tracked with force and with length control.

use approx::assert_relative_eq;
use cdpr::core::dynamics::RigidBody;
use cdpr::core::kinematics::ik;
use cdpr::core::sim::forward::{Drive, DriveMode, SimData};
use cdpr::core::sim::integrator::Dynamics;
use cdpr::core::sim::winch::Winches;
use cdpr::core::sim::{
    energy, simulate, stable_step, BodyState, Controller, Damping, Gains, Hold, IntegratorKind,
    Plan, RunOptions, SimModel, SimOptions, SimResult, SimStatus, WinchLimits,
    DEFAULT_DAMPING_RATIO,
};
use cdpr::core::stiffness::{cable_stiffness, elastic_spring_rates, load_stiffness, stiffness_at};
use cdpr::core::tension::{solve_tensions, TensionMethod};
use cdpr::core::{dynamic_wrench, MotionState, Pose, Robot, Wrench};
use nalgebra::{Matrix6, UnitQuaternion, Vector3, Vector6};

use super::{common, home, seed8};

fn tilted() -> Pose {
    Pose::from_rpy_deg([0.5, -0.3, 1.4], [5.0, -3.0, 10.0]).unwrap()
}

fn options(dt: f64, zeta: f64) -> SimOptions {
    SimOptions {
        dt,
        damping: Damping::Ratio(zeta),
        ..SimOptions::default()
    }
}

fn run(
    model: &SimModel,
    planned: &Robot,
    pose: Pose,
    controller: Controller,
    duration: f64,
    initial: Option<BodyState>,
) -> SimResult {
    let hold = Hold { pose, duration };
    let mut plan = Plan::new(&hold, planned, Wrench::zero(), TensionMethod::ExactQp);
    simulate(
        model,
        &mut plan,
        &controller,
        &RunOptions {
            duration,
            sample_dt: 0.01,
            control_dt: model.options.dt,
            initial,
        },
    )
    .unwrap()
}

/// The acceleration stage (Newton–Euler about the centre of mass) solves `M [a; α] = w − b(ω)`
/// with the spatial mass matrix and bias of `dynamics`.
#[test]
fn forward_stage_solves_the_mass_matrix_equation() {
    let robot = seed8();
    let model = SimModel::new(&robot, SimOptions::default()).unwrap();
    let body = RigidBody::of_robot(&robot);
    let mut rng = common::Rng(7);
    for _ in 0..50 {
        let (o, r) = common::random_pose(&mut rng);
        let pose = Pose {
            position: o,
            rotation: UnitQuaternion::from_matrix(&r),
        };
        let v = Vector3::from_fn(|_, _| rng.range(-1.0, 1.0));
        let w = Vector3::from_fn(|_, _| rng.range(-2.0, 2.0));
        let tensions: Vec<f64> = (0..8).map(|_| rng.range(0.0, 800.0)).collect();
        let drive = Drive {
            mode: DriveMode::Tensions,
            t0: 0.0,
            values: tensions.clone(),
            rates: vec![0.0; 8],
            curvatures: vec![0.0; 8],
        };
        let mut data = SimData::new(&model, drive);
        let rate = data.rate(0.0, &BodyState::moving(&pose, &v, &w)).unwrap();
        let acc = Vector6::new(
            rate.acceleration.x,
            rate.acceleration.y,
            rate.acceleration.z,
            rate.angular_acceleration.x,
            rate.angular_acceleration.y,
            rate.angular_acceleration.z,
        );
        let cables = ik(&robot, &pose).unwrap();
        let t = nalgebra::DVector::from_column_slice(&tensions);
        let w_cables = -(cables.jacobian.transpose() * t);
        let weight = body.weight(&pose, &robot.gravity).to_vector();
        let expected = Vector6::from_fn(|k, _| w_cables[k]) + weight;
        assert_relative_eq!(data.wrench, expected, epsilon = 1e-9);
        let lhs = body.mass_matrix(&pose) * acc + body.bias_wrench(&pose, &w).to_vector();
        assert_relative_eq!(lhs, data.wrench, epsilon = 1e-8);
    }
}

/// Under winch drive the force evaluation runs the inverse kinematics, the cable speeds and the
/// tensions as one pass over groups of four cables; each cable's tension must still be the
/// scalar law `core::sim::cable::tension` of its own stretch and stretch rate, slack cables
/// included, and the cable wrench `−J_invᵀ T`. Seed8 (two full groups) and seed6 (a full group
/// and one of two), random poses, twists and winch lengths around the taut ones.
#[test]
fn winch_pass_is_the_scalar_cable_law() {
    use cdpr::core::builtin_robot;
    use cdpr::core::sim::cable::tension;
    let c = 350.0;
    let mut rng = common::Rng(21);
    for name in ["seed8", "seed6"] {
        let mut robot = builtin_robot(name).unwrap();
        // seed6's file gives the platform no inertia: one of a 10 kg, 0.5 m cube.
        if robot.platform.inertia == nalgebra::Matrix3::zeros() {
            robot.platform.inertia = nalgebra::Matrix3::identity() * (10.0 * 0.25 / 6.0);
        }
        let options = SimOptions {
            damping: Damping::Coefficient(c),
            ..SimOptions::default()
        };
        let model = SimModel::new(&robot, options).unwrap();
        let n = robot.n_cables();
        let ea: Vec<f64> = robot
            .cables
            .iter()
            .map(|c| c.properties.axial_stiffness)
            .collect();
        let mut slack = 0;
        for _ in 0..40 {
            let (o, r) = common::random_pose(&mut rng);
            let pose = Pose {
                position: o,
                rotation: UnitQuaternion::from_matrix(&r),
            };
            let cables = ik(&robot, &pose).unwrap();
            let v = Vector3::from_fn(|_, _| rng.range(-0.5, 0.5));
            let w = Vector3::from_fn(|_, _| rng.range(-0.5, 0.5));
            // Winch lengths from 1 % short (taut) to 0.5 % long (slack) of each cable.
            let values: Vec<f64> = cables
                .lengths
                .iter()
                .map(|l| l * (1.0 - rng.range(-0.005, 0.01)))
                .collect();
            let rates: Vec<f64> = (0..n).map(|_| rng.range(-0.2, 0.2)).collect();
            let (t0, t) = (0.25, 0.25 + rng.range(0.0, 5e-4));
            let drive = Drive {
                mode: DriveMode::Winches,
                t0,
                values: values.clone(),
                rates: rates.clone(),
                curvatures: vec![0.0; n],
            };
            let mut data = SimData::new(&model, drive);
            data.rate(t, &BodyState::moving(&pose, &v, &w)).unwrap();
            let twist = Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z);
            let speeds = &cables.jacobian * twist;
            for i in 0..n {
                let l0 = values[i] + rates[i] * (t - t0);
                let expected = tension(cables.lengths[i] - l0, speeds[i] - rates[i], ea[i] / l0, c);
                assert_relative_eq!(data.speeds[i], speeds[i], epsilon = 1e-12);
                assert_relative_eq!(data.unstretched[i], l0, epsilon = 1e-15);
                assert_relative_eq!(
                    data.tensions[i],
                    expected,
                    epsilon = 1e-9,
                    max_relative = 1e-12
                );
                slack += usize::from(expected == 0.0);
            }
            let t = nalgebra::DVector::from_column_slice(&data.tensions);
            let w_cables = -(cables.jacobian.transpose() * t);
            let weight = RigidBody::of_robot(&robot)
                .weight(&pose, &robot.gravity)
                .to_vector();
            let expected = Vector6::from_fn(|k, _| w_cables[k]) + weight;
            assert_relative_eq!(data.wrench, expected, epsilon = 1e-8, max_relative = 1e-12);
        }
        assert!(slack > 0, "{name}: no slack cable among the cases");
    }
}

/// K = −∂w_c/∂x of elastic cables with fixed unstretched lengths, against central differences of
/// the cable wrench −J_invᵀ T(x), T_i = EA/L0_i (q_i − L0_i), along the six directions of J_inv.
#[test]
fn stiffness_matrix_matches_finite_differences() {
    let robot = seed8();
    for pose in [home(), tilted()] {
        let cables = ik(&robot, &pose).unwrap();
        let w = cdpr::core::gravity_wrench(&robot, &pose);
        let tau = solve_tensions(&robot, &cables, &w, TensionMethod::ExactQp)
            .unwrap()
            .tensions;
        let ea = robot.cables[0].properties.axial_stiffness;
        let l0: Vec<f64> = cables
            .lengths
            .iter()
            .zip(&tau)
            .map(|(l, t)| l / (1.0 + t / ea))
            .collect();
        let wrench = |p: &Pose| -> Vector6<f64> {
            let c = ik(&robot, p).unwrap();
            let t: Vec<f64> = c
                .lengths
                .iter()
                .zip(&l0)
                .map(|(q, l0)| ea / l0 * (q - l0))
                .collect();
            -(c.jacobian.transpose() * nalgebra::DVector::from_column_slice(&t))
                .fixed_rows::<6>(0)
                .into_owned()
        };
        // At the pose, the stretch gives back the solved tensions.
        for (t, want) in ik(&robot, &pose)
            .unwrap()
            .lengths
            .iter()
            .zip(&l0)
            .map(|(q, l0)| ea / l0 * (q - l0))
            .zip(&tau)
        {
            assert_relative_eq!(t, *want, max_relative = 1e-9);
        }
        let k = stiffness_at(&robot, &pose, &cables, &tau);
        let rates = elastic_spring_rates(&robot, &cables, &tau);
        assert_eq!(k, cable_stiffness(&cables, &pose.position, &tau, &rates));
        let h = 1e-6;
        let mut fd = Matrix6::zeros();
        for j in 0..6 {
            let mut d = [0.0; 6];
            d[j] = h;
            let dx = Vector3::new(d[0], d[1], d[2]);
            let dth = Vector3::new(d[3], d[4], d[5]);
            let col = -(wrench(&pose.perturbed(&dx, &dth)) - wrench(&pose.perturbed(&-dx, &-dth)))
                / (2.0 * h);
            fd.set_column(j, &col);
        }
        let scale = k.abs().max();
        assert!(
            (k - fd).abs().max() < 1e-6 * scale,
            "K vs finite differences: {:.3e} of {scale:.3e}\n{k}\n{fd}",
            (k - fd).abs().max()
        );
        // The geometric term is resolved: without it the difference is 30 times larger.
        let elastic_only = cable_stiffness(&cables, &pose.position, &[0.0; 8], &rates);
        let (with, without) = ((k - fd).abs().max(), (elastic_only - fd).abs().max());
        assert!(without > 30.0 * with, "{with:.3e} vs {without:.3e}");
    }
}

/// The pendulum term of a constant force at a platform point, against finite differences of its
/// moment about the origin.
#[test]
fn load_stiffness_matches_finite_differences() {
    let f = Vector3::new(10.0, -20.0, -1470.0);
    let s = Vector3::new(0.1, -0.2, -0.4);
    let pose = tilted();
    let moment = |p: &Pose| (p.rotation * s).cross(&f);
    let k = load_stiffness(&f, &(pose.rotation * s));
    let h = 1e-6;
    for j in 0..3 {
        let mut d = Vector3::zeros();
        d[j] = h;
        let fd = -(moment(&pose.perturbed(&Vector3::zeros(), &d))
            - moment(&pose.perturbed(&Vector3::zeros(), &-d)))
            / (2.0 * h);
        for r in 0..3 {
            assert!((k[(3 + r, 3 + j)] - fd[r]).abs() < 1e-6, "{k}");
        }
    }
}

#[test]
fn hold_with_tension_control_stays_to_a_nanometre_over_two_seconds() {
    let robot = seed8();
    for pose in [home(), tilted()] {
        let model = SimModel::new(&robot, SimOptions::default()).unwrap();
        let r = run(&model, &robot, pose, Controller::Tensions, 2.0, None);
        assert_eq!(r.status, SimStatus::Completed);
        assert!(
            r.max_position_error < 1e-9,
            "drifted {:.3e} m",
            r.max_position_error
        );
        assert!(r.max_orientation_error < 1e-9);
        assert!(r.slack_events.is_empty());
    }
}

/// Length control from an offset start: the platform settles at the target to 1e-6 m, and its
/// steady tensions (from the stretch) solve the statics J_invᵀ τ = w to 1e-6 N.
#[test]
fn hold_with_length_control_settles_at_the_target_and_its_tensions_solve_the_statics() {
    let robot = seed8();
    let pose = tilted();
    let model = SimModel::new(&robot, options(0.5e-3, 0.3)).unwrap();
    let start = BodyState::at_rest(&pose.perturbed(
        &Vector3::new(0.002, -0.001, 0.003),
        &Vector3::new(0.003, 0.0, -0.002),
    ));
    let r = run(&model, &robot, pose, Controller::Lengths, 8.0, Some(start));
    assert_eq!(r.status, SimStatus::Completed);
    assert!(r.max_position_error > 1e-3, "it did start off target");
    assert!(
        r.final_position_error < 1e-6,
        "settled {:.3e} m off",
        r.final_position_error
    );
    assert!(r.final_orientation_error < 1e-6);
    let last = r.samples.last().unwrap();
    let cables = ik(&robot, &last.state.pose()).unwrap();
    let w = cdpr::core::gravity_wrench(&robot, &last.state.pose()).to_vector();
    let t = nalgebra::DVector::from_column_slice(&last.tensions);
    let residual = (cables.jacobian.transpose() * t
        - nalgebra::DVector::from_column_slice(w.as_slice()))
    .norm();
    assert!(residual < 1e-6, "J_inv^T tau - w = {residual:.3e} N");
    for (t, p) in last.tensions.iter().zip(&last.planned_tensions) {
        assert!((t - p).abs() < 1e-2, "{t} vs planned {p}");
    }
}

/// A load that differs from the planned one by Δw: the platform settles off the target by the
/// static compliance (K + K_load)⁻¹ Δw, to 1 %.
#[test]
fn a_load_off_by_delta_w_settles_off_target_by_the_static_compliance() {
    let robot = seed8();
    let pose = tilted();
    let dw = Wrench::from_array([25.0, -15.0, -40.0, 6.0, -4.0, 8.0]).unwrap();
    let model = SimModel::new(
        &robot,
        SimOptions {
            applied: dw,
            ..options(0.5e-3, 0.4)
        },
    )
    .unwrap();
    let r = run(&model, &robot, pose, Controller::Lengths, 6.0, None);
    assert_eq!(r.status, SimStatus::Completed);
    let end = r.final_state.pose();
    let moved = Vector6::from_iterator(
        (end.position - pose.position).iter().copied().chain(
            (end.rotation * pose.rotation.inverse())
                .scaled_axis()
                .iter()
                .copied(),
        ),
    );
    let cables = ik(&robot, &pose).unwrap();
    let body = RigidBody::of_robot(&robot);
    let tau = solve_tensions(
        &robot,
        &cables,
        &body.weight(&pose, &robot.gravity),
        TensionMethod::ExactQp,
    )
    .unwrap()
    .tensions;
    let k = stiffness_at(&robot, &pose, &cables, &tau)
        + load_stiffness(&(robot.gravity * body.mass), &body.com_offset(&pose));
    let expected = k.lu().solve(&dw.to_vector()).unwrap();
    let err = (moved - expected).norm() / expected.norm();
    assert!(
        err < 0.01,
        "settled at {moved:.4e}\nexpected {expected:.4e}\n({:.2} %)",
        100.0 * err
    );
    assert!(
        expected.fixed_rows::<3>(0).norm() > 1e-5,
        "a visible offset"
    );
}

fn energy_run(dt: f64, zeta: f64, duration: f64) -> (SimModel, SimResult) {
    let robot = seed8();
    let pose = tilted();
    let model = SimModel::new(&robot, options(dt, zeta)).unwrap();
    let start = BodyState::moving(
        &pose,
        &Vector3::new(0.02, -0.01, 0.03),
        &Vector3::new(0.01, 0.02, -0.01),
    );
    let hold = Hold { pose, duration };
    let mut plan = Plan::new(&hold, &robot, Wrench::zero(), TensionMethod::ExactQp);
    let r = simulate(
        &model,
        &mut plan,
        &Controller::Lengths,
        &RunOptions {
            duration,
            sample_dt: 0.005,
            control_dt: dt,
            initial: Some(start),
        },
    )
    .unwrap();
    (model, r)
}

#[test]
fn undamped_energy_is_conserved_over_ten_seconds() {
    let (model, r) = energy_run(1e-4, 0.0, 10.0);
    assert_eq!(r.status, SimStatus::Completed);
    assert!(r.slack_events.is_empty(), "the cables stay taut");
    let e = |s: &cdpr::core::sim::SimSample| {
        energy(&model, &s.state, &s.unstretched_lengths)
            .unwrap()
            .total()
    };
    let e0 = e(&r.samples[0]);
    let drift = r
        .samples
        .iter()
        .map(|s| (e(s) - e0).abs())
        .fold(0.0, f64::max);
    assert!(
        drift < 1e-6 * e0.abs(),
        "energy drift {drift:.3e} J of {e0:.3} J"
    );
    // Stricter: against the energy of the oscillation itself (the kinetic energy at the start).
    let ke0 = energy(
        &model,
        &r.samples[0].state,
        &r.samples[0].unstretched_lengths,
    )
    .unwrap()
    .kinetic;
    assert!(drift < 1e-6 * ke0, "drift {drift:.3e} J vs {ke0:.3e} J");
}

#[test]
fn damped_energy_decreases_monotonically() {
    let (model, r) = energy_run(0.5e-3, 0.1, 3.0);
    let e: Vec<f64> = r
        .samples
        .iter()
        .map(|s| {
            energy(&model, &s.state, &s.unstretched_lengths)
                .unwrap()
                .total()
        })
        .collect();
    for w in e.windows(2) {
        assert!(
            w[1] <= w[0] + 1e-10,
            "energy rose from {} to {}",
            w[0],
            w[1]
        );
    }
    assert!(e[0] - e[e.len() - 1] > 0.9 * (e[0] - e.iter().copied().fold(f64::INFINITY, f64::min)));
}

/// The stable-step estimate is the real limit: 20 % below it an undamped run stays near its
/// start; 20 % above it the stiffest mode grows until cables go slack (RK4 unstable).
#[test]
fn the_stable_step_estimate_separates_stable_from_unstable_steps() {
    let robot = seed8();
    let pose = tilted();
    let probe = SimModel::new(&robot, options(1e-4, 0.0)).unwrap();
    let hold = Hold {
        pose,
        duration: 1.0,
    };
    let mut plan = Plan::new(&hold, &robot, Wrench::zero(), TensionMethod::ExactQp);
    let s = stable_step(&probe, &mut plan, 1).unwrap();
    assert!(s.omega_max > 10.0 && s.dt_max > 0.5e-3, "{s:?}");
    let mut grew = Vec::new();
    for factor in [0.8, 1.2] {
        let dt = s.dt_max * factor;
        let model = SimModel::new(&robot, options(dt, 0.0)).unwrap();
        let start = BodyState::moving(&pose, &Vector3::new(0.0, 0.0, 1e-4), &Vector3::zeros());
        let mut plan = Plan::new(&hold, &robot, Wrench::zero(), TensionMethod::ExactQp);
        let r = simulate(
            &model,
            &mut plan,
            &Controller::Lengths,
            &RunOptions {
                duration: 2.0,
                sample_dt: dt,
                control_dt: dt,
                initial: Some(start),
            },
        )
        .unwrap();
        grew.push((r.max_position_error, r.slack_events.len()));
    }
    assert!(
        grew[0].0 < 1e-5 && grew[0].1 == 0,
        "stable at 0.8 dt_max: {grew:?}"
    );
    assert!(
        grew[1].0 > 1e-3 && grew[1].1 > 0,
        "unstable at 1.2 dt_max: {grew:?}"
    );
}

/// Semi-implicit and RK4 settle to the same pose (independent integrators), and semi-implicit
/// stays stable at five times RK4's largest step.
#[test]
fn semi_implicit_settles_where_rk4_does_and_beyond_rk4s_step() {
    let robot = seed8();
    let pose = tilted();
    let dw = Wrench::from_array([25.0, -15.0, -40.0, 6.0, -4.0, 8.0]).unwrap();
    let settle = |integrator, dt| {
        let model = SimModel::new(
            &robot,
            SimOptions {
                applied: dw,
                integrator,
                ..options(dt, 0.4)
            },
        )
        .unwrap();
        run(&model, &robot, pose, Controller::Lengths, 6.0, None)
    };
    let rk4 = settle(IntegratorKind::Rk4, 0.5e-3);
    let probe = SimModel::new(&robot, options(0.5e-3, 0.4)).unwrap();
    let hold = Hold {
        pose,
        duration: 0.0,
    };
    let mut plan = Plan::new(&hold, &robot, Wrench::zero(), TensionMethod::ExactQp);
    let dt_max = stable_step(&probe, &mut plan, 1).unwrap().dt_max;
    for dt in [0.5e-3, 5.0 * dt_max] {
        let semi = settle(IntegratorKind::SemiImplicit, dt);
        assert_eq!(semi.status, SimStatus::Completed);
        let d = (semi.final_state.position - rk4.final_state.position).norm();
        assert!(
            d < 1e-7,
            "dt {dt}: semi-implicit settles {d:.3e} m from RK4"
        );
    }
}

/// Started 5 cm above the pose, every cable is slack (reported at t = 0); the platform falls back,
/// the cables take the load again and it settles.
#[test]
fn slack_cables_are_reported_and_retension() {
    let robot = seed8();
    let pose = home();
    let model = SimModel::new(&robot, options(0.5e-3, 0.3)).unwrap();
    let start = BodyState::at_rest(&Pose::from_position(
        pose.position + Vector3::new(0.0, 0.0, 0.05),
    ));
    let r = run(&model, &robot, pose, Controller::Lengths, 5.0, Some(start));
    assert_eq!(r.status, SimStatus::Completed);
    let at_start: Vec<usize> = r
        .slack_events
        .iter()
        .filter(|e| e.t == 0.0)
        .map(|e| e.cable)
        .collect();
    assert_eq!(at_start, (1..=8).collect::<Vec<_>>());
    assert!(r.samples[0].tensions.iter().all(|&t| t == 0.0));
    let last = r.samples.last().unwrap();
    assert!(last.tensions.iter().all(|&t| t > 300.0));
    assert!(
        r.final_position_error < 1e-4,
        "{:.3e}",
        r.final_position_error
    );
}

/// Force control with a plan for 150 kg and a body of 400 kg: the platform falls out of the
/// frame. The run stops there, says when and why, and keeps finite samples up to it.
#[test]
fn a_diverging_run_stops_keeps_its_samples_and_says_why() {
    let robot = seed8();
    let heavy = robot.with_payload_mass(400.0).unwrap();
    let model = SimModel::new(&heavy, SimOptions::default()).unwrap();
    let r = run(&model, &robot, home(), Controller::Tensions, 5.0, None);
    match &r.status {
        SimStatus::Diverged { t, reason } => {
            assert!(*t > 0.1 && *t < 1.0, "t {t}");
            assert!(reason.contains("left the frame"), "{reason}");
            assert!((r.end_time - t).abs() < 1e-12);
        }
        other => panic!("expected a divergence, got {other:?}"),
    }
    // Falling 1 m (to the floor under the lowest platform point) under g (1 − 150/400).
    let g: f64 = 9.8 * (1.0 - 150.0 / 400.0);
    let fall = ((2.0 * 1.0) / g).sqrt();
    assert!((r.end_time - fall).abs() < 0.05, "{} vs {fall}", r.end_time);
    for s in &r.samples {
        assert!(s.state.is_finite() && s.tensions.iter().all(|t| t.is_finite()));
    }
    assert!(r.samples.last().unwrap().t <= r.end_time + 1e-12);
}

/// Steps a winch along the reference `r(t)` commanded every `every` steps of `dt` for `steps`
/// steps; returns `(t, L0, speed)` after every step. `moving`: the winch starts at the
/// reference's speed (else at rest).
fn follow(
    r: &dyn Fn(f64) -> f64,
    limits: &WinchLimits,
    dt: f64,
    every: usize,
    steps: usize,
    moving: bool,
) -> Vec<(f64, f64, f64)> {
    let mut winches = Winches::new(&[r(0.0)]);
    let mut l0 = [r(0.0)];
    let mut out = Vec::with_capacity(steps);
    for k in 0..steps {
        let t = k as f64 * dt;
        if k % every == 0 {
            let t_end = (k + every) as f64 * dt;
            winches.command(t, t_end, vec![r(t_end)]);
            if k == 0 && moving {
                winches.start_on_reference(t, dt, limits);
            }
        }
        let v = winches.step_speeds(&l0, t, dt, limits, true)[0];
        l0[0] += v * dt;
        out.push((t + dt, l0[0], v));
    }
    out
}

/// A reference within the limits is followed exactly: a constant-speed ramp (commanded every
/// step and every fourth step) and a constant-acceleration ramp (every step) stay on the
/// reference to 1e-9 m, with no speed or acceleration above the limits. (The law the winches had
/// before held a moving command to `√(2 a_max v dt)` ≈ 0.1 m/s and fell 0.4 m behind.)
#[test]
fn winches_follow_a_reference_within_their_limits_exactly() {
    let limits = WinchLimits {
        max_speed: 2.0,
        max_accel: 5.0,
    };
    let dt = 5e-4;
    let ramp = |t: f64| 4.0 + 1.8 * t;
    let accel = |t: f64| 4.0 - 0.3 * t - 0.5 * 4.8 * t * t;
    for (r, every, name) in [
        (&ramp as &dyn Fn(f64) -> f64, 1, "speed ramp"),
        (&ramp, 4, "speed ramp, control every 4 steps"),
        (&accel, 1, "acceleration ramp"),
    ] {
        let path = follow(r, &limits, dt, every, 700, true);
        let mut worst: f64 = 0.0;
        let mut previous = (r(dt) - r(0.0)) / dt;
        for &(t, l0, v) in &path {
            worst = worst.max((l0 - r(t)).abs());
            assert!(v.abs() <= 2.0 + 1e-12, "{name}: speed {v} at {t}");
            assert!(
                (v - previous).abs() <= 5.0 * dt * (1.0 + 1e-9),
                "{name} at {t}"
            );
            previous = v;
        }
        assert!(worst < 1e-9, "{name}: {worst:e} m off the reference");
    }
}

/// A command beyond the limits (a 0.9 m and a 0.1 m step; a reference that runs away at 3 m/s) is
/// reached as fast as the limits allow, with no overshoot: within two steps of the closed-form
/// bang-bang time (`d / v + v / a` when the top speed is reached, `2 √(d / a)` otherwise), and the
/// winch never passes the command.
#[test]
fn winches_reach_a_command_beyond_their_limits_bang_bang_without_overshoot() {
    let (v_max, a_max, dt) = (0.5, 2.0, 1e-3);
    let limits = WinchLimits {
        max_speed: v_max,
        max_accel: a_max,
    };
    for d in [0.9_f64, 0.1, -0.9] {
        let target = 5.0 + d;
        let command = |t: f64| if t > 0.0 { target } else { 5.0 };
        let path = follow(&command, &limits, dt, 1, 5000, false);
        let reached = path
            .iter()
            .find(|(_, l0, _)| (l0 - target).abs() < 1e-12)
            .map(|p| p.0)
            .unwrap_or_else(|| {
                panic!(
                    "the winch reaches its command: {:?}",
                    &path[path.len() - 3..]
                )
            });
        let d = d.abs();
        let bang_bang = if d >= v_max * v_max / a_max {
            d / v_max + v_max / a_max
        } else {
            2.0 * (d / a_max).sqrt()
        };
        assert!(
            (reached - bang_bang).abs() <= 2.0 * dt,
            "{d} m: reached at {reached} s, bang-bang {bang_bang} s"
        );
        for &(t, l0, v) in &path {
            assert!(
                (l0 - 5.0) * (target - l0) >= -1e-12,
                "overshoot at {t}: {l0}"
            );
            assert!(v.abs() <= v_max + 1e-15);
        }
        let settled = path.last().unwrap();
        assert!((settled.1 - target).abs() < 1e-12 && settled.2 == 0.0);
    }
    // A reference faster than the winch: it runs at its top speed, never beyond.
    let path = follow(&|t| 5.0 + 3.0 * t, &limits, dt, 1, 2000, false);
    let v_end = path.last().unwrap().2;
    assert_relative_eq!(v_end, v_max, max_relative = 1e-12);
    // No limits: the reference is met at every step.
    let free = follow(
        &|t| 5.0 + 30.0 * t * t,
        &WinchLimits::default(),
        dt,
        1,
        100,
        false,
    );
    for (t, l0, _) in free {
        assert_relative_eq!(l0, 5.0 + 30.0 * t * t, max_relative = 1e-13);
    }
}

/// The body really carries the payload it is given: with the planned 150 kg and the actual 150 kg,
/// the length command at t = 0 carries exactly the weight.
#[test]
fn length_commands_compensate_the_pretension_stretch() {
    let robot = seed8();
    let pose = home();
    let model = SimModel::new(&robot, SimOptions::default()).unwrap();
    let r = run(&model, &robot, pose, Controller::Lengths, 0.1, None);
    let s = &r.samples[0];
    for ((t, p), (l, l0)) in s
        .tensions
        .iter()
        .zip(&s.planned_tensions)
        .zip(s.lengths.iter().zip(&s.unstretched_lengths))
    {
        assert_relative_eq!(*t, *p, max_relative = 1e-9);
        assert_relative_eq!(*l0, l / (1.0 + p / 1.0e6), max_relative = 1e-12);
    }
    let body = RigidBody::of_robot(&robot);
    let w = dynamic_wrench(
        &body,
        &robot.gravity,
        &Wrench::zero(),
        &MotionState::at_rest(pose),
    );
    assert_relative_eq!(w.force.z, -1470.0, epsilon = 1e-9);
    assert!(r.max_position_error < 1e-9);
}

/// A rest-to-rest straight move with the quintic time scaling `s = 10τ³ − 15τ⁴ + 6τ⁵`: a planned
/// motion written out here, so the tracking tests need nothing but the `PlannedMotion` trait.
struct QuinticMove {
    from: Vector3<f64>,
    to: Vector3<f64>,
    duration: f64,
}

impl cdpr::core::PlannedMotion for QuinticMove {
    fn duration(&self) -> f64 {
        self.duration
    }
    fn state_at(&self, t: f64) -> MotionState {
        let big_t = self.duration;
        let tau = (t / big_t).clamp(0.0, 1.0);
        let s = tau.powi(3) * (10.0 - 15.0 * tau + 6.0 * tau * tau);
        let ds = 30.0 * tau * tau * (1.0 - tau).powi(2) / big_t;
        let dds = 60.0 * tau * (1.0 - tau) * (1.0 - 2.0 * tau) / (big_t * big_t);
        let d = self.to - self.from;
        let mut m = MotionState::at_rest(Pose::from_position(self.from + d * s));
        m.velocity = d * ds;
        m.acceleration = d * dds;
        m
    }
}

fn track(controller: Controller, ea: f64) -> SimResult {
    let mut robot = seed8();
    for c in &mut robot.cables {
        c.properties.axial_stiffness = ea;
    }
    let motion = QuinticMove {
        from: Vector3::new(-1.0, -0.5, 1.0),
        to: Vector3::new(1.0, 0.8, 2.0),
        duration: 3.0,
    };
    let model = SimModel::new(&robot, SimOptions::default()).unwrap();
    let mut plan = Plan::new(&motion, &robot, Wrench::zero(), TensionMethod::ExactQp);
    simulate(
        &model,
        &mut plan,
        &controller,
        &RunOptions {
            duration: 3.5,
            sample_dt: 0.01,
            control_dt: model.options.dt,
            initial: None,
        },
    )
    .unwrap()
}

/// Replayed with force control the planned move is tracked to well within 1 mm; with open-loop
/// length control too, at every stiffness: the reference compensates the cable damper (a stretch
/// lagged by `c/k`), which otherwise pulled `c ė` more than planned while the stretch changes
/// and left an error of about EA^(−3/2) (1.9e-4, 7.1e-6, 2.4e-7 m at EA = 1e5, 1e6, 1e7 N
/// with the static reference `l / (1 + τ/EA)`). Measured: tensions 2.2e-13 m; lengths 7.9e-7,
/// 3.6e-8, 3.5e-8 m, the simulated tensions within 0.17 N of the planned (EA 1e6).
#[test]
fn a_planned_move_is_tracked_with_tensions_and_with_lengths_at_every_stiffness() {
    let r = track(Controller::Tensions, 1.0e6);
    assert_eq!(r.status, SimStatus::Completed);
    assert!(
        r.max_position_error < 1e-3,
        "tensions: {:.3e} m",
        r.max_position_error
    );
    let runs: Vec<SimResult> = [1.0e5, 1.0e6, 1.0e7]
        .iter()
        .map(|&ea| track(Controller::Lengths, ea))
        .collect();
    let errors: Vec<f64> = runs.iter().map(|r| r.max_position_error).collect();
    let tension_error = runs[1]
        .samples
        .iter()
        .flat_map(|s| s.tensions.iter().zip(&s.planned_tensions))
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    eprintln!(
        "max tracking error: tensions {:.3e} m; lengths at EA 1e5, 1e6, 1e7 N: {:.3e}, {:.3e}, {:.3e} m; tensions off by {tension_error:.3e} N at EA 1e6",
        r.max_position_error, errors[0], errors[1], errors[2]
    );
    assert!(runs.iter().all(|r| r.status == SimStatus::Completed));
    assert!(errors.iter().all(|e| *e < 2e-6), "{errors:?}");
    assert!(tension_error < 2.0, "{tension_error}");
}

/// The task file of the pick-and-place, `edit`ed, planned as `cdpr trajectory --task` plans it.
fn plan_pick_place(
    edit: impl FnOnce(&mut cdpr::core::trajectory::Task),
) -> (Robot, cdpr::core::trajectory::Trajectory) {
    use cdpr::core::trajectory::{plan, Path, Plan as Timing, Task};

    let mut task = Task::from_toml(
        include_str!("../../assets/tasks/pick_place.toml"),
        "pick_place.toml",
    )
    .unwrap();
    edit(&mut task);
    let mut robot = seed8().with_payload_mass(task.payload.unwrap()).unwrap();
    robot
        .set_all_limits(task.tension_min, task.tension_max)
        .unwrap();
    let path = Path::new(task.poses().unwrap()).unwrap();
    match plan(&robot, &path, &task.to_profile().unwrap()).unwrap() {
        Timing::Timed(t, _) => (robot, t),
        Timing::Infeasible(i) => panic!("the pick-and-place has no timing: {}", i.reason),
    }
}

/// The pick-and-place of `assets/tasks/pick_place.toml` (150 kg, 10 … 3000 N, winches at 2 m/s and
/// 5 m/s²) timed by `profile`; quintic takes the task's own segment durations (1.5, 3, 1.5 s).
fn pick_place(profile: &str) -> (Robot, cdpr::core::trajectory::Trajectory) {
    plan_pick_place(|task| task.profile = Some(profile.into()))
}

/// The pick-and-place timed by an s-curve (1.8 m/s, 3 m/s², 20 m/s³; 60 °/s, 120 °/s²,
/// 1000 °/s³), whose winch commands `L0` stay within 2.5 m/s and 8 m/s² (the task file's robot,
/// EA 1e6 N).
fn pick_place_s_curve() -> (Robot, cdpr::core::trajectory::Trajectory) {
    plan_pick_place(|task| {
        task.profile = Some("s-curve".into());
        task.max_speed = Some(1.8);
        task.max_accel = Some(3.0);
        task.max_jerk = Some(20.0);
        task.max_angular_speed = Some(60.0);
        task.max_angular_accel = Some(120.0);
        task.max_angular_jerk = Some(1000.0);
    })
}

/// Issue #26's reproducer: the s-curve pick-and-place under length control with winches limited
/// to 2.5 m/s and 8 m/s² tracks within 1 mm and without a slack cable, as it does without limits
/// (it lost 183 mm and had 47 slack events with the winch law that aimed at each command as a
/// point to stop at). Measured: the same error with and without the limits to a few µm.
#[test]
fn length_control_with_winch_limits_tracks_the_s_curve_pick_and_place() {
    let (robot, traj) = pick_place_s_curve();
    let mut errors = Vec::new();
    for winch in [
        WinchLimits::default(),
        WinchLimits {
            max_speed: 2.5,
            max_accel: 8.0,
        },
    ] {
        let model = SimModel::new(
            &robot,
            SimOptions {
                winch,
                ..SimOptions::default()
            },
        )
        .unwrap();
        let mut plan = Plan::new(&traj, &robot, Wrench::zero(), TensionMethod::ExactQp);
        let r = simulate(
            &model,
            &mut plan,
            &Controller::Lengths,
            &RunOptions {
                duration: cdpr::core::PlannedMotion::duration(&traj),
                sample_dt: 0.01,
                control_dt: model.options.dt,
                initial: None,
            },
        )
        .unwrap();
        assert_eq!(r.status, SimStatus::Completed);
        eprintln!(
            "s-curve, winches {winch:?}: {:.4e} m, {} slack events, peak {:.1} N",
            r.max_position_error,
            r.slack_events.len(),
            r.peak_tensions.iter().fold(0.0_f64, |a, b| a.max(*b))
        );
        assert!(r.slack_events.is_empty(), "{winch:?}: {:?}", r.slack_events);
        assert!(
            r.max_position_error < 1e-3,
            "{winch:?}: {:e}",
            r.max_position_error
        );
        errors.push(r.max_position_error);
    }
    assert!((errors[1] - errors[0]).abs() < 1e-4, "{errors:?}");
}

/// Replays `traj` (planned for `robot`) with `controller` on cables of axial stiffness `ea`, from
/// the plan's first state, for the plan's duration; every cable's largest stretch `l τ / EA` along
/// the plan comes back too.
fn replay(
    robot: &Robot,
    traj: &cdpr::core::trajectory::Trajectory,
    controller: Controller,
    ea: f64,
) -> (SimResult, f64) {
    use cdpr::core::PlannedMotion;
    let mut robot = robot.clone();
    for c in &mut robot.cables {
        c.properties.axial_stiffness = ea;
    }
    let model = SimModel::new(&robot, SimOptions::default()).unwrap();
    let mut plan = Plan::new(traj, &robot, Wrench::zero(), TensionMethod::ExactQp);
    let mut stretch: f64 = 0.0;
    for k in 0..=200 {
        let p = plan.at(traj.duration() * k as f64 / 200.0).unwrap();
        assert!(p.feasible, "the plan is feasible at every instant");
        for (l, t) in p.lengths.iter().zip(&p.tensions) {
            stretch = stretch.max(l * t / ea);
        }
    }
    let r = simulate(
        &model,
        &mut plan,
        &controller,
        &RunOptions {
            duration: traj.duration(),
            sample_dt: 0.01,
            control_dt: model.options.dt,
            initial: None,
        },
    )
    .unwrap();
    assert_eq!(r.status, SimStatus::Completed);
    (r, stretch)
}

/// The pick-and-place of `cdpr trajectory` (time-optimal and quintic), replayed: with force
/// control (`tensions`) the platform follows the plan to well within 1 mm; with open-loop length
/// control the error shrinks strictly as EA grows (1e5, 1e6, 1e7 N), no cable goes slack, and at
/// EA = 1e7 N the error stays below `2 ζ` times the largest cable stretch `l τ / EA` of the plan
/// (ζ = 0.1, the default damping ratio): what an uncompensated damper would leave at most. The
/// lengths controller compensates the damper (its reference stretch lags by `c/k`), but not a
/// tension that jumps, as the time-optimal plan's do (bang-bang accelerations); a jump of the
/// stretch `Δe` faster than the cable's period is an impulse `c Δe` on a mode of stiffness `k`
/// and mass share `m`, `c = 2 ζ √(k m)`: it displaces the mode by at most
/// `c Δe / √(k m) = 2 ζ Δe`, and `Δe` is at most the largest stretch. Measured: 151, 36, 11 µm
/// (time-optimal), 3.4, 0.057, 0.050 µm (quintic); with the static reference 5.5, 0.62,
/// 0.065 mm and 0.74, 0.032, 0.0011 mm, with slack events.
/// Force control replays the plan's tensions exactly (at every RK4 time, the steps split where the
/// time-optimal acceleration jumps), so it tracks to the integrator's accuracy: measured 2.6e-12 m
/// (time-optimal) and 1.6e-10 m (quintic), although the platform is open-loop unstable in yaw under
/// fixed tensions (the geometric stiffness has negative eigenvalues, about −113 N·m/rad at the
/// traverse): any error there grows e-fold in about 0.2 s.
#[test]
fn the_planned_pick_and_place_is_tracked_with_tensions_and_with_lengths_as_ea_grows() {
    use cdpr::core::PlannedMotion;
    for profile in ["time-optimal", "quintic"] {
        let (robot, traj) = pick_place(profile);
        let (r, _) = replay(&robot, &traj, Controller::Tensions, 1.0e6);
        assert!(
            r.slack_events.is_empty(),
            "{profile}: the planned tensions are at least 10 N: {:?}",
            r.slack_events
        );
        let errors: Vec<(f64, f64)> = [1.0e5, 1.0e6, 1.0e7]
            .iter()
            .map(|&ea| {
                let (r, stretch) = replay(&robot, &traj, Controller::Lengths, ea);
                assert!(
                    r.slack_events.is_empty(),
                    "{profile}, lengths, EA {ea:e} N: {:?}",
                    r.slack_events
                );
                (r.max_position_error, stretch)
            })
            .collect();
        eprintln!(
            "{profile} pick-and-place ({:.3} s): tensions {:.3e} m; lengths at EA 1e5, 1e6, 1e7 N: {:.3e}, {:.3e}, {:.3e} m (largest stretch at 1e7: {:.3e} m)",
            traj.duration(),
            r.max_position_error,
            errors[0].0,
            errors[1].0,
            errors[2].0,
            errors[2].1
        );
        // Measured 2.5e-12 m (time-optimal) and 1.6e-10 m (quintic): within 100× of that.
        let replayed = if profile == "quintic" {
            1.6e-8
        } else {
            2.5e-10
        };
        assert!(
            r.max_position_error < replayed,
            "{profile}, tensions: {:.3e} m",
            r.max_position_error
        );
        assert!(
            errors[0].0 > errors[1].0 && errors[1].0 > errors[2].0,
            "{profile}: the error must shrink as EA grows: {errors:?}"
        );
        assert!(errors[0].0 < 1e-3, "{profile}: {errors:?}");
        let bound = 2.0 * DEFAULT_DAMPING_RATIO * errors[2].1;
        assert!(
            errors[2].0 < bound,
            "{profile}: {:.3e} m at EA 1e7 N, bound 2 ζ · stretch = {bound:.3e} m",
            errors[2].0
        );
    }
}

/// Computed torque against a payload it does not know: 160 kg carried on a plan for 150 kg,
/// held at a tilted pose. Open-loop length control sags by the static compliance `K⁻¹ Δw`;
/// computed torque's task-space PD leaves the steady error `Δw / (m K_p)` (m the planned mass),
/// smaller by far; without its derivative gain (`kd = 0`) the same loop rings and its largest
/// error grows. Each part fails when that gain is not applied.
#[test]
fn computed_torque_rejects_an_unknown_payload_by_its_gains() {
    let planned = seed8();
    let actual = planned.with_payload_mass(160.0).unwrap();
    let model = SimModel::new(&actual, SimOptions::default()).unwrap();
    let pose = tilted();
    let hold = |controller: Controller, duration: f64| {
        let h = Hold { pose, duration };
        let mut plan = Plan::new(&h, &planned, Wrench::zero(), TensionMethod::ExactQp);
        simulate(
            &model,
            &mut plan,
            &controller,
            &RunOptions {
                duration,
                sample_dt: 0.01,
                control_dt: 1e-3,
                initial: None,
            },
        )
        .unwrap()
    };
    let lengths = hold(Controller::Lengths, 3.0);
    let gains = Gains::default();
    let ct = hold(Controller::ComputedTorque(gains), 3.0);
    let m = RigidBody::of_robot(&planned).mass;
    let expected = 10.0 * 9.8 / (m * gains.kp[2]);
    eprintln!(
        "160 kg on a 150 kg plan: lengths {:.4e} m, computed torque {:.4e} m (Δw/(m K_p) = {expected:.4e} m)",
        lengths.final_position_error, ct.final_position_error
    );
    assert!(ct.final_position_error < 0.5 * lengths.final_position_error);
    assert!(
        (ct.final_position_error - expected).abs() < 0.01 * expected,
        "{} vs {expected}",
        ct.final_position_error
    );
    // Stiffer gains: less error, in proportion.
    let stiff = Gains {
        kp: gains.kp * 4.0,
        kd: gains.kd * 2.0,
    };
    let ct4 = hold(Controller::ComputedTorque(stiff), 3.0);
    let ratio = ct.final_position_error / ct4.final_position_error;
    eprintln!("K_p x4: error ratio {ratio:.5}");
    assert!((ratio - 4.0).abs() < 0.04, "{ratio}");
    // No derivative gain: the loop rings; its largest error is larger than the damped loop's.
    let undamped = hold(
        Controller::ComputedTorque(Gains {
            kp: gains.kp,
            kd: Vector6::zeros(),
        }),
        1.0,
    );
    eprintln!(
        "kd = 0: max {:.4e} m against {:.4e} m",
        undamped.max_position_error, ct.max_position_error
    );
    assert!(
        undamped.max_position_error > 1.3 * ct.max_position_error,
        "{} vs {}",
        undamped.max_position_error,
        ct.max_position_error
    );
}

/// The control period: force control replays the plan exactly when it is the step, and ramps
/// linearly between control instants when it is longer, which lets the open-loop unstable yaw
/// drift (README, *Controllers*): the pick-and-place's error grows by orders of magnitude. Fails
/// when `control_dt` is ignored.
#[test]
fn a_longer_control_period_ramps_force_control_between_instants() {
    let (robot, traj) = pick_place("time-optimal");
    let model = SimModel::new(&robot, SimOptions::default()).unwrap();
    let run = |control_dt: f64| {
        let mut plan = Plan::new(&traj, &robot, Wrench::zero(), TensionMethod::ExactQp);
        simulate(
            &model,
            &mut plan,
            &Controller::Tensions,
            &RunOptions {
                duration: cdpr::core::PlannedMotion::duration(&traj),
                sample_dt: 0.01,
                control_dt,
                initial: None,
            },
        )
        .unwrap()
        .max_position_error
    };
    let (exact, ramped) = (run(model.options.dt), run(5e-3));
    eprintln!("force control: every step {exact:.3e} m, every 5 ms {ramped:.3e} m");
    assert!(exact < 1e-9, "{exact}");
    assert!(ramped > 1e-5, "{ramped}");
}

/// The peaks of a run are over every step and say when: with a sample at every step, the sample at
/// each cable's peak time carries exactly its peak (the rigid time-optimal pick-and-place on length
/// control, whose one-step spikes a 5 ms sampling missed).
#[test]
fn peak_tensions_are_over_every_step_and_say_when() {
    let (robot, traj) = pick_place("time-optimal");
    let model = SimModel::new(&robot, SimOptions::default()).unwrap();
    let mut plan = Plan::new(&traj, &robot, Wrench::zero(), TensionMethod::ExactQp);
    let run = |sample_dt: f64, plan: &mut Plan| {
        simulate(
            &model,
            plan,
            &Controller::Lengths,
            &RunOptions {
                duration: cdpr::core::PlannedMotion::duration(&traj),
                sample_dt,
                control_dt: model.options.dt,
                initial: None,
            },
        )
        .unwrap()
    };
    let full = run(model.options.dt, &mut plan);
    let coarse = run(5e-3, &mut plan);
    assert_eq!(full.peak_tensions, coarse.peak_tensions);
    assert_eq!(full.peak_times, coarse.peak_times);
    for i in 0..robot.n_cables() {
        let s = full
            .samples
            .iter()
            .find(|s| (s.t - full.peak_times[i]).abs() < 1e-12)
            .expect("a sample at the peak");
        assert_eq!(s.tensions[i], full.peak_tensions[i], "cable {}", i + 1);
        assert!(full
            .samples
            .iter()
            .all(|q| q.tensions[i] <= full.peak_tensions[i]));
    }
    // The 5 ms samples miss the spikes the peaks record.
    let missed: Vec<f64> = (0..robot.n_cables())
        .map(|i| {
            let sampled = coarse
                .samples
                .iter()
                .map(|s| s.tensions[i])
                .fold(0.0_f64, f64::max);
            coarse.peak_tensions[i] - sampled
        })
        .collect();
    eprintln!("missed by the 5 ms samples: {missed:?} N");
    // Measured: 5.6, 5.4, 0, 0, 4.2, 3.9, 0, 0 N.
    assert!(missed.iter().all(|m| *m >= 0.0), "{missed:?}");
    assert!(
        missed.iter().fold(0.0_f64, |a, m| a.max(*m)) > 1.0,
        "{missed:?}"
    );
}
