//! Executable motion (`core::executable`): plans verified by simulating them on the robot's own
//! elastic cables with the lengths controller and the winch limits.

use cdpr::core::executable::{plan_verified, SimulationCheck, Verified, VerifyOptions};
use cdpr::core::sim::{
    simulate, Controller, Plan as SimPlan, RunOptions, SimModel, SimOptions, WinchLimits,
};
use cdpr::core::tension::TensionMethod;
use cdpr::core::trajectory::{Path, Profile, Task, Trajectory};
use cdpr::core::{PlannedMotion, Pose, Robot, Wrench};

use super::seed8;

/// The documented pick-and-place task on seed8 with cables of axial stiffness `ea`.
fn task_robot(ea: f64, payload: f64) -> (Task, Robot) {
    let task = Task::from_toml(
        include_str!("../../assets/tasks/pick_place.toml"),
        "pick_place.toml",
    )
    .unwrap();
    let mut robot = seed8().with_payload_mass(payload).unwrap();
    robot
        .set_all_limits(task.tension_min, task.tension_max)
        .unwrap();
    for c in &mut robot.cables {
        c.properties.axial_stiffness = ea;
    }
    (task, robot)
}

/// The task's winch limits (2 m/s, 5 m/s²) as the simulation's.
fn task_winch() -> WinchLimits {
    WinchLimits {
        max_speed: 2.0,
        max_accel: 5.0,
    }
}

fn verified(
    robot: &Robot,
    path: &Path,
    profile: &Profile,
    opts: &VerifyOptions,
) -> (Trajectory, Trajectory, SimulationCheck) {
    match plan_verified(robot, path, profile, task_winch(), opts).unwrap() {
        Verified::Timed {
            trajectory,
            rigid,
            check,
            ..
        } => (trajectory, rigid, check),
        Verified::Infeasible(i) => panic!("no timing: {}", i.reason),
    }
}

/// Every criterion of the check, against the robot's limits.
fn assert_executable(what: &str, robot: &Robot, c: &SimulationCheck) {
    assert!(c.passed, "{what}: {:?}", c.failure);
    assert_eq!(c.slack_events, 0, "{what}");
    let (lo, hi) = (robot.cables[0].limits.min, robot.cables[0].limits.max);
    assert!(c.min_tension >= lo && c.max_tension <= hi, "{what}: {c:?}");
    assert!(c.max_position_error <= 1e-3, "{what}: {c:?}");
    assert!(
        c.max_winch_speed <= 2.0 && c.max_winch_accel <= 5.0,
        "{what}: {c:?}"
    );
}

/// Simulates `traj` on `robot` with the lengths controller and the task's winch limits.
fn replay(robot: &Robot, traj: &Trajectory) -> cdpr::core::sim::SimResult {
    replay_with(robot, traj, &Controller::Lengths, None)
}

/// Simulates `traj` on `robot` with `controller` (every `control_dt`, default every step) and the
/// task's winch limits.
fn replay_with(
    robot: &Robot,
    traj: &Trajectory,
    controller: &Controller,
    control_dt: Option<f64>,
) -> cdpr::core::sim::SimResult {
    let model = SimModel::new(
        robot,
        SimOptions {
            winch: task_winch(),
            ..SimOptions::default()
        },
    )
    .unwrap();
    let mut plan = SimPlan::new(traj, robot, Wrench::zero(), TensionMethod::SmoothQp);
    simulate(
        &model,
        &mut plan,
        controller,
        &RunOptions {
            duration: traj.duration(),
            sample_dt: 0.01,
            control_dt: control_dt.unwrap_or(model.options.dt),
            initial: None,
        },
    )
    .unwrap()
}

/// Issue #21's target: the documented task on the robot's own cables (EA 1e6 N) with its winch
/// limits. The rigid optimum (3.5255 s) loses the load on them (78 slack events, 39 mm off the
/// path); the verified plan has no slack, every simulated tension within 10 … 3000 N,
/// tracking within 1 mm, winch commands within 2 m/s and 5 m/s², and lasts at most 1.15× the
/// rigid optimum. Measured: one round, 3.8555 s (1.094×), 0.47 µm, commands 1.95 m/s and
/// 4.79 m/s².
#[test]
fn the_pick_and_place_is_executable_on_its_elastic_cables_within_115_percent_of_the_rigid_optimum()
{
    let (task, robot) = task_robot(1.0e6, 150.0);
    let path = Path::new(task.poses().unwrap()).unwrap();
    let profile = task.to_profile().unwrap();
    let (traj, rigid, c) = verified(&robot, &path, &profile, &VerifyOptions::default());
    assert!(
        (rigid.duration() - 3.5255).abs() < 1e-3,
        "{}",
        rigid.duration()
    );
    let lost = replay(&robot, &rigid);
    assert!(
        lost.slack_events.len() > 10 && lost.max_position_error > 0.01,
        "the rigid optimum on elastic cables: {} slack events, {:.3} m",
        lost.slack_events.len(),
        lost.max_position_error
    );
    assert_executable("EA 1e6", &robot, &c);
    assert!(c.duration <= 1.15 * rigid.duration(), "{c:?}");
    assert!((c.duration - traj.duration()).abs() < 1e-12);
    assert_eq!(c.rounds, 1, "{c:?}");
    assert!(c.max_position_error < 5e-6, "{c:?}");
    // The check is what an independent replay of the accepted plan gives.
    let again = replay(&robot, &traj);
    assert!(again.slack_events.is_empty());
    assert!((again.max_position_error - c.max_position_error).abs() < 1e-12);
}

/// Softer cables (EA 3e5 N) need wider smoothing (the stretch changes 3.3× as much), and the
/// target holds for them too: within 1.15× of the rigid optimum. Measured: one round, 4.0527 s
/// (1.1496×; 4.4714 s, 1.268×, in three rounds before the lengths controller compensated the
/// damper: the damper's `c ė` left 0.9 mm of tracking error), 2.9 µm, 4.85 m/s².
#[test]
fn softer_cables_are_executable_within_115_percent_too() {
    let (task, robot) = task_robot(3.0e5, 150.0);
    let path = Path::new(task.poses().unwrap()).unwrap();
    let profile = task.to_profile().unwrap();
    let (_, rigid, c) = verified(&robot, &path, &profile, &VerifyOptions::default());
    assert_executable("EA 3e5", &robot, &c);
    assert!(c.duration <= 1.15 * rigid.duration(), "{c:?}");
    assert!(c.smoothing > 1.5 * 0.0398, "wider than at EA 1e6: {c:?}");
    assert!(c.max_position_error < 3e-5, "{c:?}");
}

/// Computed torque follows the verified plan on the soft cables too, and compensates the cables'
/// damper as the lengths controller does (its length commands are made the same way at the
/// predicted lengths): at its 1 ms control period (as `cdpr simulate` runs it) 39 µm and 7e-4°
/// at most, where the static reference `l / (1 + τ/EA)` left 121 µm and 7.7e-3°.
#[test]
fn computed_torque_follows_the_verified_plan_with_the_damper_compensated() {
    let (task, robot) = task_robot(3.0e5, 150.0);
    let path = Path::new(task.poses().unwrap()).unwrap();
    let profile = task.to_profile().unwrap();
    let (traj, _, _) = verified(&robot, &path, &profile, &VerifyOptions::default());
    let ct = Controller::ComputedTorque(Default::default());
    let r = replay_with(&robot, &traj, &ct, Some(1e-3));
    assert!(r.slack_events.is_empty());
    assert!(
        r.max_position_error < 6e-5 && r.max_orientation_error < 2e-3_f64.to_radians(),
        "{} m, {} deg",
        r.max_position_error,
        r.max_orientation_error.to_degrees()
    );
}

/// Another task with rotations about every axis and a lighter payload (80 kg) on the same winches.
#[test]
fn a_rotating_task_with_another_payload_is_executable() {
    let (task, robot) = task_robot(1.0e6, 80.0);
    let poses = vec![
        Pose::from_rpy_deg([0.0, 0.0, 1.0], [0.0, 0.0, 0.0]).unwrap(),
        Pose::from_rpy_deg([0.8, -0.5, 1.4], [6.0, -5.0, 20.0]).unwrap(),
        Pose::from_rpy_deg([-0.7, 0.6, 0.9], [-4.0, 5.0, -15.0]).unwrap(),
    ];
    let path = Path::new(poses).unwrap();
    let profile = task.to_profile().unwrap();
    let (_, rigid, c) = verified(&robot, &path, &profile, &VerifyOptions::default());
    eprintln!("rotating task: {c:?}");
    assert_executable("rotating, 80 kg", &robot, &c);
    assert!(c.duration <= 1.3 * rigid.duration(), "{c:?}");
}

/// A criterion that cannot be met leaves the last round's plan marked as not passed, with the
/// reason, after the bounded number of rounds; the optional jerk and tension-rate limits are
/// enforced by re-planning (a plan that passes keeps to them).
#[test]
fn a_plan_that_cannot_pass_says_so_and_the_optional_limits_are_kept() {
    let (task, robot) = task_robot(1.0e6, 150.0);
    let path = Path::new(task.poses().unwrap()).unwrap();
    let profile = task.to_profile().unwrap();
    let strict = VerifyOptions {
        max_tracking_error: 1e-9,
        rounds: 2,
        ..VerifyOptions::default()
    };
    let (_, _, c) = verified(&robot, &path, &profile, &strict);
    assert!(!c.passed && c.rounds == 2, "{c:?}");
    let why = c.failure.clone().unwrap();
    assert!(why.contains("leaves the plan by"), "{why}");
    // The default plan's tension rate (measured 23,942 N/s) and winch jerk (1,792 m/s³) are above
    // these limits: the accepted plans keep to them.
    for (rate, jerk) in [(Some(12_000.0), None), (None, Some(900.0))] {
        let opts = VerifyOptions {
            tension_rate_max: rate,
            cable_jerk_max: jerk,
            ..VerifyOptions::default()
        };
        let (_, _, c) = verified(&robot, &path, &profile, &opts);
        assert!(c.passed && c.rounds > 1, "{c:?}");
        assert!(c.max_tension_rate <= rate.unwrap_or(f64::INFINITY), "{c:?}");
        assert!(c.max_winch_jerk <= jerk.unwrap_or(f64::INFINITY), "{c:?}");
    }
}

/// Bad options and a rigid model are errors that say what is wrong.
#[test]
fn bad_verification_options_and_rigid_cables_are_errors() {
    let (task, robot) = task_robot(1.0e6, 150.0);
    let path = Path::new(task.poses().unwrap()).unwrap();
    let profile = task.to_profile().unwrap();
    for (opts, needle) in [
        (
            VerifyOptions {
                cable_jerk_max: Some(f64::NAN),
                ..VerifyOptions::default()
            },
            "winch jerk limit",
        ),
        (
            VerifyOptions {
                tension_rate_max: Some(0.0),
                ..VerifyOptions::default()
            },
            "tension rate limit",
        ),
        (
            VerifyOptions {
                max_tracking_error: -1.0,
                ..VerifyOptions::default()
            },
            "tracking tolerance",
        ),
        (
            VerifyOptions {
                rounds: 0,
                ..VerifyOptions::default()
            },
            "rounds",
        ),
    ] {
        let e = plan_verified(&robot, &path, &profile, task_winch(), &opts).unwrap_err();
        assert!(e.to_string().contains(needle), "{e}");
    }
    let mut rigid = robot.clone();
    for c in &mut rigid.cables {
        c.properties.axial_stiffness = f64::INFINITY;
    }
    let e = plan_verified(
        &rigid,
        &path,
        &profile,
        task_winch(),
        &VerifyOptions::default(),
    )
    .unwrap_err();
    assert!(e.to_string().contains("elastic cables"), "{e}");
}
