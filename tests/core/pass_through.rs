//! Pass-through vias (`stop = false`): a corner blended by a curve, timed without stopping.
//! Checked against the straight line it must reduce to, the rest-to-rest plan it must beat,
//! finite differences of the timed motion (twist and acceleration on the curve), the tension,
//! winch and platform limits at every sample, the profiles that cannot time a curve, and a blend
//! narrowed until the room's certified sweep is clear.

use cdpr::core::dynamics::PlannedMotion;
use cdpr::core::kinematics::ik;
use cdpr::core::request::planning::pass_through;
use cdpr::core::room::{check, Room};
use cdpr::core::trajectory::{
    plan, sample, MotionLimits, Pass, Path, Plan, Profile, SampleOptions, Task, TimeOptimalOptions,
    Trajectory, Via, WinchLimits,
};
use cdpr::core::{Pose, Robot};

use super::seed8;

fn robot() -> Robot {
    let mut r = seed8();
    r.set_all_limits(Some(10.0), Some(3000.0)).unwrap();
    r.with_payload_mass(150.0).unwrap()
}

fn pose(p: [f64; 3], rpy: [f64; 3]) -> Pose {
    Pose::from_rpy_deg(p, rpy).unwrap()
}

const WINCH: WinchLimits = WinchLimits {
    cable_speed_max: Some(2.0),
    cable_accel_max: Some(5.0),
};

fn time_optimal(platform: MotionLimits, winch: WinchLimits) -> Profile {
    Profile::TimeOptimal(TimeOptimalOptions {
        grid: 1000,
        platform,
        winch,
        ..TimeOptimalOptions::default()
    })
}

fn timed(robot: &Robot, path: &Path, profile: &Profile) -> Trajectory {
    match plan(robot, path, profile).unwrap() {
        Plan::Timed(t, report) => {
            if let Some(r) = report {
                assert!(r.verified, "{r:?}");
            }
            t
        }
        Plan::Infeasible(i) => panic!("expected a timing: {}", i.reason),
    }
}

/// The pick-and-place corners: lift, traverse turning 30°, lower; `pass` at the two corners.
fn pick_place(pass: Pass) -> Path {
    Path::with_passes(
        vec![
            pose([-1.5, -1.0, 0.7], [0.0, 0.0, 0.0]),
            pose([-1.5, -1.0, 1.6], [0.0, 0.0, 0.0]),
            pose([1.5, 1.0, 1.6], [0.0, 0.0, 30.0]),
            pose([1.5, 1.0, 0.7], [0.0, 0.0, 30.0]),
        ],
        vec![Pass::Stop, pass, pass, Pass::Stop],
    )
    .unwrap()
}

const THROUGH: Pass = Pass::Through { blend: None };

/// A via on the straight line, passed through, times as the line without it (the same geometry
/// under another parameter: within the grid's O(Δ)), and faster than stopping there.
#[test]
fn a_pass_through_via_on_a_line_times_like_the_line_alone() {
    let robot = robot();
    let (a, b, c) = (
        pose([-1.5, -1.0, 1.2], [0.0; 3]),
        pose([0.0, 0.0, 1.2], [0.0; 3]),
        pose([1.5, 1.0, 1.2], [0.0; 3]),
    );
    let profile = time_optimal(MotionLimits::default(), WINCH);
    let line = timed(&robot, &Path::new(vec![a, c]).unwrap(), &profile).duration();
    let through = Path::with_passes(vec![a, b, c], vec![Pass::Stop, THROUGH, Pass::Stop]).unwrap();
    assert_eq!(through.segments().len(), 1);
    let t = timed(&robot, &through, &profile).duration();
    let stop = timed(&robot, &Path::new(vec![a, b, c]).unwrap(), &profile).duration();
    eprintln!("line {line:.5} s, through {t:.5} s, stopping {stop:.5} s");
    assert!((t - line).abs() < 2e-3 * line, "{t} vs {line}");
    assert!(stop > t + 0.2, "{stop} vs {t}");
}

/// Passing through the pick-and-place corners is faster than resting at them, feasible at every
/// 1 ms sample (tensions in 10..3000 N, winch within 2 m/s and 5 m/s²), and the platform keeps
/// moving through the corners.
#[test]
fn blended_corners_are_faster_and_feasible_at_every_sample() {
    let robot = robot();
    let profile = time_optimal(MotionLimits::default(), WINCH);
    let stop = timed(&robot, &pick_place(Pass::Stop), &profile);
    let path = pick_place(THROUGH);
    assert_eq!(path.segments().len(), 1);
    let traj = timed(&robot, &path, &profile);
    eprintln!(
        "pick-and-place: stopping {:.4} s, through {:.4} s",
        stop.duration(),
        traj.duration()
    );
    assert!(traj.duration() < 0.97 * stop.duration());
    let s = sample(
        &robot,
        &traj,
        &SampleOptions {
            winch: WINCH,
            ..SampleOptions::default()
        },
    )
    .unwrap();
    let (mut vmax, mut amax) = (0.0f64, 0.0f64);
    for k in 0..s.len() {
        assert!(
            s.status[k].is_feasible(),
            "t {}: {:?}",
            s.times[k],
            s.status[k]
        );
        for i in 0..robot.n_cables() {
            vmax = vmax.max(s.cable_speeds_at(k)[i].abs());
            amax = amax.max(s.cable_accels_at(k)[i].abs());
        }
    }
    // The winch limits bind (within the collocation's O(Δ) between grid points).
    assert!(vmax <= 2.0 * (1.0 + 1e-6) && vmax > 1.95, "{vmax}");
    assert!(amax <= 5.0 * (1.0 + 1e-3) && amax > 4.8, "{amax}");
    // Between 15 % and 85 % of the motion the platform never stops (resting at the corners
    // would bring it to 0 twice).
    let slowest = (0..s.len())
        .filter(|&k| s.times[k] > 0.15 * traj.duration() && s.times[k] < 0.85 * traj.duration())
        .map(|k| s.states[k].velocity.norm())
        .fold(f64::INFINITY, f64::min);
    assert!(slowest > 0.2, "{slowest}");
}

/// The twist and acceleration of the timed curve are the derivatives of its poses and twist:
/// central differences inside each phase of constant s̈ (every fifth phase).
#[test]
fn the_timed_curve_has_the_twist_and_acceleration_of_its_poses() {
    let robot = robot();
    let traj = timed(
        &robot,
        &pick_place(THROUGH),
        &time_optimal(MotionLimits::default(), WINCH),
    );
    let bp = traj.breakpoints();
    let h = 1e-6;
    let mut checked = 0;
    for w in bp.windows(2).step_by(5) {
        if w[1] - w[0] < 10.0 * h {
            continue;
        }
        let t = 0.5 * (w[0] + w[1]);
        let (m, c, p) = (traj.state_at(t - h), traj.state_at(t), traj.state_at(t + h));
        let v = (p.pose.position - m.pose.position) / (2.0 * h);
        let w_fd = (p.pose.rotation * m.pose.rotation.inverse()).scaled_axis() / (2.0 * h);
        let a = (p.velocity - m.velocity) / (2.0 * h);
        let al = (p.angular_velocity - m.angular_velocity) / (2.0 * h);
        assert!(
            (v - c.velocity).norm() < 1e-6 * (1.0 + v.norm()),
            "t {t}: v"
        );
        assert!(
            (w_fd - c.angular_velocity).norm() < 1e-6 * (1.0 + w_fd.norm()),
            "t {t}: ω"
        );
        assert!(
            (a - c.acceleration).norm() < 1e-4 * (1.0 + a.norm()),
            "t {t}: {a} vs {}",
            c.acceleration
        );
        assert!(
            (al - c.angular_acceleration).norm() < 1e-4 * (1.0 + al.norm()),
            "t {t}: α"
        );
        checked += 1;
    }
    assert!(checked > 100, "{checked}");
}

/// Platform speed and acceleration limits hold along the curves (the acceleration there has a
/// normal part: the inscribed 16-gon keeps |a| within the limit at the grid points) and bind.
#[test]
fn platform_limits_hold_on_blended_corners() {
    let robot = robot();
    let limits = MotionLimits {
        speed: Some(0.8),
        accel: Some(1.0),
        ..MotionLimits::default()
    };
    let traj = timed(
        &robot,
        &pick_place(THROUGH),
        &time_optimal(limits, WinchLimits::default()),
    );
    let s = sample(&robot, &traj, &SampleOptions::default()).unwrap();
    let (mut v, mut a) = (0.0f64, 0.0f64);
    for k in 0..s.len() {
        assert!(s.status[k].is_feasible(), "t {}", s.times[k]);
        v = v.max(s.states[k].velocity.norm());
        a = a.max(s.states[k].acceleration.norm());
    }
    eprintln!(
        "curved, platform-limited: {:.4} s, peak {v:.5} m/s, {a:.5} m/s²",
        traj.duration()
    );
    assert!(v <= 0.8 * (1.0 + 1e-5) && v > 0.79, "{v}");
    // Collocation: the limit holds at the grid points; between them, where the curvature
    // changes along the interval, within 0.5 % (measured 0.28 %).
    assert!(a <= 1.0 * (1.0 + 5e-3) && a > 0.97, "{a}");
}

/// Trapezoid and s-curve refuse a curve (their limits hold on lines only); quintic times it
/// with the sum of its vias' durations; the task file's flags are checked.
#[test]
fn profiles_and_task_flags_on_pass_through_vias() {
    let robot = robot();
    let path = pick_place(THROUGH);
    let limits = MotionLimits {
        speed: Some(1.0),
        accel: Some(1.0),
        jerk: Some(5.0),
        ..MotionLimits::default()
    };
    for profile in [Profile::Trapezoid(limits), Profile::SCurve(limits)] {
        let e = plan(&robot, &path, &profile).unwrap_err().to_string();
        assert!(e.contains("passes through a via (stop = false)"), "{e}");
    }
    let q = timed(
        &robot,
        &path,
        &Profile::Quintic {
            durations: vec![1.0, 3.0, 1.5],
        },
    );
    assert!((q.duration() - 5.5).abs() < 1e-12);
    let via = |x: f64, stop: Option<bool>, blend: Option<f64>| Via {
        stop,
        blend,
        ..Via::at(&pose([x, 0.0, 1.2], [0.0; 3]))
    };
    let task = |vias| Task {
        vias,
        ..Task::default()
    };
    let e = task(vec![via(0.0, Some(false), None), via(1.0, None, None)])
        .passes()
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("via 1: the first and last via always stop"),
        "{e}"
    );
    let e = task(vec![
        via(0.0, None, None),
        via(0.5, None, Some(0.1)),
        via(1.0, None, None),
    ])
    .passes()
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("via 2: blend applies to a via passed through"),
        "{e}"
    );
    let ok = task(vec![
        via(0.0, None, None),
        via(0.5, Some(false), Some(0.1)),
        via(1.0, None, None),
    ]);
    assert_eq!(ok.passes().unwrap()[1], Pass::Through { blend: Some(0.1) });
    let e = Path::with_passes(
        ok.poses().unwrap(),
        vec![
            Pass::Stop,
            Pass::Through {
                blend: Some(f64::NAN),
            },
            Pass::Stop,
        ],
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("blend distance must be a positive number"),
        "{e}"
    );
}

/// A post inside a corner, clear of both straight lines, is hit by the widest blend: the blend is
/// narrowed until the certified sweep is clear, and 2000 poses along the curve confirm it.
#[test]
fn a_blend_that_cuts_into_an_obstacle_is_narrowed_until_clear() {
    let robot = robot();
    let poses = [
        pose([-1.5, -1.0, 1.0], [0.0; 3]),
        pose([-1.5, 1.0, 1.0], [0.0; 3]),
        pose([1.5, 1.0, 1.0], [0.0; 3]),
    ];
    // The fingers hang below the 0.6 m platform to z = 0.5 m and span ±0.3 m along x and
    // ±0.15 m across: along the first line they stay at x ≤ −1.2, along the second at y ≥ 0.85,
    // and the cables rise from z = 0.7 m. A post inside the corner, 0.6 m tall, clears both
    // lines by 5 cm; the widest curve (1 m either side) passes 0.1 m from the corner and its
    // fingers hit the post (by 4.9 cm at its middle).
    let room = Room::from_toml(
        "[[obstacle]]\nname = \"post\"\ncenter = [-1.1, 0.75, 0.3]\nsize = [0.1, 0.1, 0.6]\n",
        "test",
    )
    .unwrap();
    let collides = |blend: f64| {
        let path = Path::with_passes(
            poses.to_vec(),
            vec![Pass::Stop, Pass::Through { blend: Some(blend) }, Pass::Stop],
        )
        .unwrap();
        (0..=2000).any(|i| {
            let p = path.segments()[0].pose_at(i as f64 / 2000.0);
            !check(&robot, &p, &ik(&robot, &p).unwrap(), &room).is_free()
        })
    };
    for (a, b) in [(0, 1), (1, 2)] {
        let line = Path::new(vec![poses[a], poses[b]]).unwrap();
        assert!((0..=200).all(|i| {
            let p = line.segments()[0].pose_at(i as f64 / 200.0);
            check(&robot, &p, &ik(&robot, &p).unwrap(), &room).is_free()
        }));
    }
    let widest = 1.0;
    assert!(collides(widest));
    let mut vias: Vec<Via> = poses.iter().map(Via::at).collect();
    pass_through(&robot, &room, &mut vias, &[true, false, true]).unwrap();
    assert_eq!(vias[1].stop, Some(false));
    let blend = vias[1].blend.unwrap();
    eprintln!("blend {blend:.4} m");
    assert!(blend < widest && blend >= 0.01, "{blend}");
    assert!(!collides(blend));
    // Without the room the widest blend is kept.
    let mut free: Vec<Via> = poses.iter().map(Via::at).collect();
    pass_through(&robot, &Room::default(), &mut free, &[true, false, true]).unwrap();
    assert_eq!(free[1].blend, Some(widest));
}
