//! Trajectories: rest reduces to statics, the quintic's boundary conditions and analytic peak
//! speed, sampled rates against finite differences, trapezoid and s-curve limits, and the
//! time-optimal scaling: grid convergence, agreement with an independent phase-plane
//! integration, feasibility at every 1 ms sample and the winch limits.

use approx::assert_relative_eq;
use cdpr::core::dynamics::{MotionState, PlannedMotion, RigidBody};
use cdpr::core::tension::fast::FastTensionSolver;
use cdpr::core::trajectory::{
    plan, sample, MotionLimits, Path, Plan, Profile, SampleOptions, Samples, TimeOptimalOptions,
    TimeScaling, Trajectory, WinchLimits,
};
use cdpr::core::{ik, Pose, Robot};
use nalgebra::{Vector3, Vector6};

use super::{seed8, SEED_TENSIONS};

/// seed8 with 10 … 3000 N cables (the benchmark limits).
fn robot() -> Robot {
    let mut r = seed8();
    r.set_all_limits(Some(10.0), Some(3000.0)).unwrap();
    r
}

fn pose(p: [f64; 3], rpy: [f64; 3]) -> Pose {
    Pose::from_rpy_deg(p, rpy).unwrap()
}

/// The pick-and-place of assets/tasks/pick_place.toml: pick, lift, traverse (turning 30° in
/// yaw), lower to place.
fn pick_place() -> Path {
    Path::new(vec![
        pose([-1.5, -1.0, 0.7], [0.0, 0.0, 0.0]),
        pose([-1.5, -1.0, 1.6], [0.0, 0.0, 0.0]),
        pose([1.5, 1.0, 1.6], [0.0, 0.0, 30.0]),
        pose([1.5, 1.0, 0.7], [0.0, 0.0, 30.0]),
    ])
    .unwrap()
}

fn timed(robot: &Robot, path: &Path, profile: &Profile) -> Trajectory {
    match plan(robot, path, profile).unwrap() {
        Plan::Timed(t, _) => t,
        Plan::Infeasible(i) => panic!("expected a timing: {}", i.reason),
    }
}

fn time_optimal(grid: usize, winch: WinchLimits) -> Profile {
    Profile::TimeOptimal(TimeOptimalOptions {
        grid,
        winch,
        ..TimeOptimalOptions::default()
    })
}

fn sampled(robot: &Robot, traj: &Trajectory, dt: f64) -> Samples {
    sample(
        robot,
        traj,
        &SampleOptions {
            dt,
            ..SampleOptions::default()
        },
    )
    .unwrap()
}

#[test]
fn at_rest_the_samples_are_the_seed_statics() {
    let robot = seed8();
    let home = pose([0.0, 0.0, 1.0], [0.0; 3]);
    let path = Path::new(vec![home, pose([0.5, 0.0, 1.5], [0.0, 0.0, 10.0])]).unwrap();
    let traj = timed(
        &robot,
        &path,
        &Profile::Quintic {
            durations: vec![2.0],
        },
    );
    let s = sampled(&robot, &traj, 0.01);
    // t = 0: at home, at rest: the seed's 419.143 / 399.342 N.
    assert_eq!(s.states[0].twist(), Vector6::zeros());
    for (t, want) in s.tensions_at(0).iter().zip(SEED_TENSIONS) {
        assert!((t - want).abs() < 1e-3, "{t} vs {want}");
    }
    // At the end, at rest again: the static solution there.
    let last = s.len() - 1;
    let end = path.poses()[1];
    let w = RigidBody::of_robot(&robot).weight(&end, &robot.gravity);
    let cables = ik(&robot, &end).unwrap();
    let stat = cdpr::core::tension::solve_tensions(
        &robot,
        &cables,
        &w,
        cdpr::core::TensionMethod::ExactQp,
    )
    .unwrap();
    for (a, b) in s.tensions_at(last).iter().zip(&stat.tensions) {
        assert_relative_eq!(*a, *b, epsilon = 1e-9);
    }
    assert!(s.summary(&robot, &WinchLimits::default()).feasible);
}

#[test]
fn quintic_meets_its_boundary_conditions_and_peaks_at_15_8_l_over_t() {
    let robot = seed8();
    let a = pose([-1.0, 0.5, 1.0], [0.0; 3]);
    let b = pose([1.0, -0.5, 2.0], [5.0, -5.0, 20.0]);
    let path = Path::new(vec![a, b]).unwrap();
    let t_seg = 2.5;
    let traj = timed(
        &robot,
        &path,
        &Profile::Quintic {
            durations: vec![t_seg],
        },
    );
    assert_relative_eq!(traj.duration(), t_seg);
    for t in [0.0, t_seg] {
        let st = traj.state_at(t);
        assert_eq!(st.velocity, Vector3::zeros());
        assert_eq!(st.acceleration, Vector3::zeros());
        assert_eq!(st.angular_acceleration, Vector3::zeros());
    }
    assert_relative_eq!(traj.state_at(0.0).pose.position, a.position);
    assert_relative_eq!(
        traj.state_at(t_seg).pose.position,
        b.position,
        epsilon = 1e-12
    );
    assert!(traj.state_at(t_seg).pose.rotation.angle_to(&b.rotation) < 1e-12);
    // Peak speed 15/8 · L / T at the middle; peak acceleration 10/√3 · L / T² at τ = ½ ∓ √3/6.
    let l = (b.position - a.position).norm();
    let mid = traj.state_at(t_seg / 2.0);
    assert_relative_eq!(
        mid.velocity.norm(),
        15.0 / 8.0 * l / t_seg,
        max_relative = 1e-12
    );
    let s = sampled(&robot, &traj, 1e-3);
    let peak = s
        .states
        .iter()
        .map(|st| st.velocity.norm())
        .fold(0.0, f64::max);
    assert_relative_eq!(peak, 15.0 / 8.0 * l / t_seg, max_relative = 1e-9);
    let peak_a = s
        .states
        .iter()
        .map(|st| st.acceleration.norm())
        .fold(0.0, f64::max);
    assert_relative_eq!(
        peak_a,
        10.0 / 3f64.sqrt() * l / (t_seg * t_seg),
        max_relative = 1e-5
    );
    // The rotation turns about one axis: ω ∥ φ and its peak is 15/8 · angle / T.
    let ang = a.rotation.angle_to(&b.rotation);
    assert_relative_eq!(
        mid.angular_velocity.norm(),
        15.0 / 8.0 * ang / t_seg,
        max_relative = 1e-12
    );
}

#[test]
fn sampled_rates_match_finite_differences_of_the_sampled_positions() {
    let robot = seed8();
    let path = Path::new(vec![
        pose([-1.0, 0.5, 1.0], [0.0; 3]),
        pose([1.0, -0.5, 2.0], [10.0, -5.0, 30.0]),
        pose([0.5, 1.0, 1.2], [-5.0, 5.0, 0.0]),
    ])
    .unwrap();
    let dt = 1e-4;
    for profile in [
        Profile::Quintic {
            durations: vec![2.0, 1.5],
        },
        Profile::SCurve(MotionLimits {
            speed: Some(1.0),
            accel: Some(2.0),
            jerk: Some(10.0),
            angular_speed: Some(0.8),
            angular_accel: Some(2.0),
            angular_jerk: Some(10.0),
        }),
    ] {
        let traj = timed(&robot, &path, &profile);
        let s = sampled(&robot, &traj, dt);
        let mut checked = 0;
        for k in (1..s.len() - 1).step_by(97) {
            let (p0, p1, p2) = (&s.states[k - 1], &s.states[k], &s.states[k + 1]);
            let v_fd = (p2.pose.position - p0.pose.position) / (2.0 * dt);
            let a_fd = (p2.velocity - p0.velocity) / (2.0 * dt);
            let w_fd = (p2.pose.rotation * p0.pose.rotation.inverse()).scaled_axis() / (2.0 * dt);
            let al_fd = (p2.angular_velocity - p0.angular_velocity) / (2.0 * dt);
            // Central differences are O(dt²) except where the s-curve's jerk switches.
            let tol = if matches!(profile, Profile::Quintic { .. }) {
                1e-6
            } else {
                2e-3
            };
            assert!((v_fd - p1.velocity).norm() < tol, "v at {}", s.times[k]);
            assert!(
                (w_fd - p1.angular_velocity).norm() < tol,
                "ω at {}",
                s.times[k]
            );
            assert!(
                (a_fd - p1.acceleration).norm() < tol * 10.0,
                "a at {}",
                s.times[k]
            );
            assert!((al_fd - p1.angular_acceleration).norm() < tol * 10.0);
            for i in 0..robot.n_cables() {
                let qd = (s.lengths_at(k + 1)[i] - s.lengths_at(k - 1)[i]) / (2.0 * dt);
                let qdd = (s.cable_speeds_at(k + 1)[i] - s.cable_speeds_at(k - 1)[i]) / (2.0 * dt);
                assert!(
                    (qd - s.cable_speeds_at(k)[i]).abs() < tol,
                    "q̇ {i} at {}",
                    s.times[k]
                );
                assert!(
                    (qdd - s.cable_accels_at(k)[i]).abs() < tol * 10.0,
                    "q̈ {i} at {}: {qdd} vs {}",
                    s.times[k],
                    s.cable_accels_at(k)[i]
                );
            }
            checked += 1;
        }
        assert!(checked > 20);
    }
}

#[test]
fn trapezoid_and_s_curve_respect_their_limits() {
    let robot = seed8();
    let path = pick_place();
    let limits = MotionLimits {
        speed: Some(0.8),
        accel: Some(1.5),
        jerk: Some(6.0),
        angular_speed: Some(20f64.to_radians()),
        angular_accel: Some(40f64.to_radians()),
        angular_jerk: Some(200f64.to_radians()),
    };
    let dt = 1e-3;
    for (profile, jerk) in [
        (Profile::Trapezoid(limits), false),
        (Profile::SCurve(limits), true),
    ] {
        let traj = timed(&robot, &path, &profile);
        let s = sampled(&robot, &traj, dt);
        let tol = 1.0 + 1e-9;
        let mut peak_v: f64 = 0.0;
        for (k, st) in s.states.iter().enumerate() {
            assert!(st.velocity.norm() <= 0.8 * tol);
            assert!(st.acceleration.norm() <= 1.5 * tol);
            assert!(st.angular_velocity.norm() <= 20f64.to_radians() * tol);
            assert!(st.angular_acceleration.norm() <= 40f64.to_radians() * tol);
            if jerk && k > 0 {
                let j = (st.acceleration - s.states[k - 1].acceleration).norm() / dt;
                // Differences across a segment boundary stay within the jerk limit too.
                assert!(j <= 6.0 * (1.0 + 1e-6), "jerk {j} at {}", s.times[k]);
            }
            peak_v = peak_v.max(st.velocity.norm());
        }
        // The long traverse (3.6 m) reaches the top speed.
        assert_relative_eq!(peak_v, 0.8, max_relative = 1e-6);
        // Trapezoid lift of 0.9 m: reaches 0.8 m/s (0.8²/1.5 < 0.9), so T = L/V + V/A.
        if !jerk {
            assert_relative_eq!(
                traj.segment_durations()[0],
                0.9 / 0.8 + 0.8 / 1.5,
                max_relative = 1e-12
            );
        }
        assert!(s.summary(&robot, &WinchLimits::default()).feasible);
    }
}

#[test]
fn s_curve_closed_form_cases() {
    // Long move: cruise reached, T = 1/V + A/J + V/A (s-units, distance 1).
    let (v, a, j) = (0.5, 1.0, 4.0);
    let sc = TimeScaling::s_curve(v, a, j);
    assert_relative_eq!(sc.duration(), 1.0 / v + a / j + v / a, max_relative = 1e-12);
    assert_relative_eq!(sc.at(sc.duration() * 0.999_999).s, 1.0, epsilon = 1e-5);
    assert_relative_eq!(sc.peak_speed(), v, max_relative = 1e-12);
    // Short move with only jerk phases: 1 = 2 J Tj³, T = 4 Tj.
    let sc = TimeScaling::s_curve(100.0, 100.0, 2.0);
    assert_relative_eq!(sc.duration(), 4.0 * (0.25f64).cbrt(), max_relative = 1e-12);
    let end = sc.at(sc.duration() - 1e-9);
    assert!((end.s - 1.0).abs() < 1e-8 && end.ds.abs() < 1e-6);
}

/// The independent reference: for a pure translation (no rotation, so no velocity terms) the
/// feasible s̈ at each s is an interval [u_min(s), u_max(s)] independent of ṡ; found here by
/// bisection on the exact feasibility test, the optimum is x*(s) = min(2∫₀ˢ u_max, 2∫ₛ¹ −u_min)
/// and T = ∫ ds / √x*.
fn phase_plane_duration(robot: &Robot, a: Pose, b: Pose, n: usize) -> f64 {
    let body = RigidBody::of_robot(robot);
    let dp = b.position - a.position;
    let mut fast = FastTensionSolver::new(robot.n_cables());
    let (lo, hi) = (robot.tension_min(), robot.tension_max());
    let mut umax = vec![0.0; n + 1];
    let mut umin = vec![0.0; n + 1];
    for i in 0..=n {
        let s = i as f64 / n as f64;
        let p = Pose::from_position(a.position + dp * s);
        let cables = ik(robot, &p).unwrap();
        let w0 = body.weight(&p, &robot.gravity).to_vector();
        let m = body.mass_matrix(&p) * Vector6::new(dp.x, dp.y, dp.z, 0.0, 0.0, 0.0);
        let mut feasible = |u: f64| fast.is_feasible(&cables.jacobian, &(w0 - m * u), &lo, &hi);
        assert!(feasible(0.0));
        for (sign, out) in [(1.0, &mut umax[i]), (-1.0, &mut umin[i])] {
            let (mut ok, mut bad) = (0.0, 1.0);
            while feasible(sign * bad) {
                ok = bad;
                bad *= 2.0;
            }
            for _ in 0..60 {
                let mid = 0.5 * (ok + bad);
                if feasible(sign * mid) {
                    ok = mid;
                } else {
                    bad = mid;
                }
            }
            *out = sign * ok;
        }
    }
    let h = 1.0 / n as f64;
    let mut fwd = vec![0.0; n + 1];
    let mut bwd = vec![0.0; n + 1];
    for i in 0..n {
        fwd[i + 1] = fwd[i] + h * (umax[i] + umax[i + 1]);
        bwd[n - i - 1] = bwd[n - i] - h * (umin[n - i] + umin[n - i - 1]);
    }
    // ∫ ds/√x with x linear in s on each interval: 2h/(√x_i + √x_{i+1}).
    (0..n)
        .map(|i| {
            let x0 = fwd[i].min(bwd[i]);
            let x1 = fwd[i + 1].min(bwd[i + 1]);
            2.0 * h / (x0.sqrt() + x1.sqrt())
        })
        .sum()
}

#[test]
fn time_optimal_agrees_with_an_independent_phase_plane_integration() {
    let robot = robot();
    for (a, b) in [
        // Lift, traverse and lower of the pick-and-place, each alone.
        ([-1.5, -1.0, 0.7], [-1.5, -1.0, 1.6]),
        ([-1.5, -1.0, 1.6], [1.5, 1.0, 1.6]),
        ([1.5, 1.0, 1.6], [1.5, 1.0, 0.7]),
    ] {
        let (pa, pb) = (pose(a, [0.0; 3]), pose(b, [0.0; 3]));
        let reference = phase_plane_duration(&robot, pa, pb, 4000);
        let path = Path::new(vec![pa, pb]).unwrap();
        let traj = timed(&robot, &path, &time_optimal(1000, WinchLimits::default()));
        let t = traj.duration();
        eprintln!("{a:?} → {b:?}: TOPP-RA {t:.6} s, phase plane {reference:.6} s");
        assert!(
            (t - reference).abs() < 0.01 * reference,
            "{t} vs {reference}"
        );
    }
}

#[test]
fn time_optimal_converges_as_the_grid_is_refined_and_every_sample_is_feasible() {
    let robot = robot();
    let path = pick_place();
    let durations: Vec<f64> = [125, 250, 500, 1000, 2000, 4000]
        .iter()
        .map(|&n| timed(&robot, &path, &time_optimal(n, WinchLimits::default())).duration())
        .collect();
    eprintln!("durations by grid: {durations:?}");
    let finest = durations[durations.len() - 1];
    // Successive differences shrink (first order in Δ): each at most ~0.6 of the previous.
    let diffs: Vec<f64> = durations.windows(2).map(|w| (w[1] - w[0]).abs()).collect();
    for w in diffs.windows(2) {
        assert!(w[1] <= 0.75 * w[0] + 1e-6, "{diffs:?}");
    }
    // Richardson extrapolation of the first-order error: T* ≈ 2 T(4000) − T(2000).
    let limit = 2.0 * finest - durations[durations.len() - 2];
    let at_1000 = durations[3];
    assert!(
        (at_1000 - limit).abs() < 0.01 * limit,
        "{at_1000} vs {limit}"
    );
    // Every 1 ms sample of the 1000-interval answer is feasible with the true limits, re-checked
    // by the exact feasibility test (not only the method's status).
    let traj = timed(&robot, &path, &time_optimal(1000, WinchLimits::default()));
    let s = sampled(&robot, &traj, 1e-3);
    let mut fast = FastTensionSolver::new(robot.n_cables());
    for k in 0..s.len() {
        assert!(
            s.status[k].is_feasible(),
            "t {}: {:?}",
            s.times[k],
            s.status[k]
        );
        let cables = ik(&robot, &s.states[k].pose).unwrap();
        assert!(fast.is_feasible(
            &cables.jacobian,
            &s.wrenches[k].to_vector(),
            &robot.tension_min(),
            &robot.tension_max()
        ));
    }
    // It is the fastest: tensions reach a limit somewhere (the bang-bang switch).
    let summary = s.summary(&robot, &WinchLimits::default());
    assert!(
        summary.min_margin < 0.01 * 2990.0,
        "margin {}",
        summary.min_margin
    );
}

#[test]
fn time_optimal_respects_the_winch_limits() {
    let robot = robot();
    let path = pick_place();
    let winch = WinchLimits {
        cable_speed_max: Some(0.6),
        cable_accel_max: Some(1.2),
    };
    let free = timed(&robot, &path, &time_optimal(1000, WinchLimits::default())).duration();
    let traj = match plan(&robot, &path, &time_optimal(1000, winch)).unwrap() {
        Plan::Timed(t, report) => {
            let report = report.unwrap();
            assert!(report.verified, "{report:?}");
            // The winch acceleration holds at both ends of every interval (the end point's rows
            // are in the start's LP), so the first round passes the check between grid points.
            assert_eq!(report.rounds, 1, "{report:?}");
            t
        }
        Plan::Infeasible(i) => panic!("{}", i.reason),
    };
    assert!(traj.duration() > free);
    let s = sample(
        &robot,
        &traj,
        &SampleOptions {
            winch,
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
    eprintln!(
        "winch-limited: {:.4} s (free {free:.4} s), peak |l̇| {vmax:.5}, |l̈| {amax:.5}",
        traj.duration()
    );
    assert!(vmax <= 0.6 && vmax > 0.59, "{vmax}");
    assert!(amax <= 1.2 && amax > 1.18, "{amax}");
}

#[test]
fn time_optimal_names_the_first_pose_that_cannot_be_held() {
    let mut robot = robot();
    // 600 N per cable hold 150 kg at home (419 N) but not high up in a corner.
    robot.set_all_limits(Some(0.0), Some(600.0)).unwrap();
    let path = Path::new(vec![
        pose([0.0, 0.0, 1.0], [0.0; 3]),
        pose([-2.5, -2.5, 1.5], [0.0; 3]),
        pose([0.0, 0.0, 1.0], [0.0; 3]),
    ])
    .unwrap();
    match plan(&robot, &path, &time_optimal(200, WinchLimits::default())).unwrap() {
        Plan::Infeasible(inf) => {
            assert!(inf.reason.contains("pose 2"), "{}", inf.reason);
            assert!(
                inf.reason.contains("cannot be held at rest"),
                "{}",
                inf.reason
            );
            assert_eq!(inf.segment, 0);
            assert_relative_eq!(inf.s, 1.0);
        }
        Plan::Timed(..) => panic!("expected no timing"),
    }
}

#[test]
fn a_quintic_too_fast_for_the_cables_reports_where_it_fails() {
    let robot = robot();
    let path = pick_place();
    // 0.3 s for a 0.9 m lift: 150 kg accelerated at 10/√3 · 0.9/0.09 ≈ 58 m/s².
    let traj = timed(
        &robot,
        &path,
        &Profile::Quintic {
            durations: vec![0.3, 3.0, 3.0],
        },
    );
    let s = sampled(&robot, &traj, 1e-3);
    let sum = s.summary(&robot, &WinchLimits::default());
    assert!(!sum.feasible);
    let (t, why) = sum.first_infeasible.unwrap();
    assert!(t > 0.0 && t < 0.3, "{t}");
    assert!(
        why.contains("segment 1") && why.contains("no tensions"),
        "{why}"
    );
    // The state at that time really is infeasible, and the sample before it is not.
    let k = s.times.iter().position(|&x| x == t).unwrap();
    assert!(!s.status[k].is_feasible() && s.status[k - 1].is_feasible());
    let _: &MotionState = &s.states[k];
}

/// Platform limits bound the time-optimal motion: with 0.5 m/s and 1 m/s² on the pick-and-place
/// (its tension-bound optimum is faster) every sample keeps to them, both are reached, and the
/// plan takes longer. Fails when the planner ignores `platform`.
#[test]
fn time_optimal_keeps_to_platform_limits() {
    let robot = robot();
    let path = pick_place();
    let free = timed(&robot, &path, &time_optimal(1000, WinchLimits::default()));
    let limited = Profile::TimeOptimal(TimeOptimalOptions {
        platform: MotionLimits {
            speed: Some(0.5),
            accel: Some(1.0),
            ..MotionLimits::default()
        },
        ..TimeOptimalOptions::default()
    });
    let traj = timed(&robot, &path, &limited);
    assert!(
        traj.duration() > free.duration() + 1.0,
        "{}",
        traj.duration()
    );
    let s = sampled(&robot, &traj, 1e-3);
    let (mut v, mut a) = (0.0f64, 0.0f64);
    for k in 0..s.len() {
        assert!(s.status[k].is_feasible(), "t {}", s.times[k]);
        v = v.max(s.states[k].velocity.norm());
        a = a.max(s.states[k].acceleration.norm());
    }
    eprintln!(
        "platform-limited: {:.4} s (free {:.4} s), peak speed {v:.5} m/s, accel {a:.5} m/s²",
        traj.duration(),
        free.duration()
    );
    // Collocation holds the limits at the grid points; between them the samples keep to them
    // within 1e-5 (measured 1.8e-6 for the acceleration).
    assert!(v <= 0.5 * (1.0 + 1e-5) && v > 0.49, "{v}");
    assert!(a <= 1.0 * (1.0 + 1e-5) && a > 0.98, "{a}");
}

/// An applied wrench is part of the time-optimal problem: 800 N pressing down on the platform
/// (a tool pushing on it) changes the lift's timing (measured 0.401 s against 0.474 s: the lift is
/// bound by how fast it may decelerate with cables near 10 N, and the push helps), and the plan
/// sampled with that wrench is feasible at every sample, while the plan made without it is not.
/// Fails when the planner drops `applied`.
#[test]
fn time_optimal_plans_for_the_applied_wrench() {
    use cdpr::core::Wrench;
    let robot = robot();
    let path = Path::new(vec![
        pose([-1.5, -1.0, 0.7], [0.0; 3]),
        pose([-1.5, -1.0, 1.6], [0.0; 3]),
    ])
    .unwrap();
    let push = Wrench::from_array([0.0, 0.0, -800.0, 0.0, 0.0, 0.0]).unwrap();
    let with = |applied: Wrench| {
        Profile::TimeOptimal(TimeOptimalOptions {
            applied,
            ..TimeOptimalOptions::default()
        })
    };
    let free = timed(&robot, &path, &with(Wrench::zero()));
    let pushed = timed(&robot, &path, &with(push));
    assert!(
        (pushed.duration() - free.duration()).abs() > 0.05 * free.duration(),
        "{} vs {}",
        pushed.duration(),
        free.duration()
    );
    let check = |traj: &Trajectory| {
        let s = sample(
            &robot,
            traj,
            &SampleOptions {
                applied: push,
                ..SampleOptions::default()
            },
        )
        .unwrap();
        (0..s.len()).all(|k| s.status[k].is_feasible())
    };
    assert!(check(&pushed), "the plan for the push holds it");
    assert!(!check(&free), "the plan without the push does not");
}

/// `check_unstretched` judges the winch limits on `L0 = l / (1 + τ/EA)`: on the s-curve
/// pick-and-place (continuous tensions) its speed and acceleration are those of an independent
/// estimate (central differences of `L0` every 1 ms, at the largest), so limits just above them
/// pass every sample and limits just below fail the first sample beyond them.
#[test]
fn unstretched_winch_limits_are_judged_on_l0() {
    use cdpr::core::trajectory::check_unstretched;
    let robot = robot();
    let path = pick_place();
    let profile = Profile::SCurve(MotionLimits {
        speed: Some(1.8),
        accel: Some(3.0),
        jerk: Some(20.0),
        angular_speed: Some(60f64.to_radians()),
        angular_accel: Some(120f64.to_radians()),
        angular_jerk: Some(1000f64.to_radians()),
    });
    let traj = timed(&robot, &path, &profile);
    let s = sampled(&robot, &traj, 1e-3);
    let ea = robot.cables[0].properties.axial_stiffness;
    let n = robot.n_cables();
    let l0 = |k: usize, i: usize| s.lengths_at(k)[i] / (1.0 + s.tensions_at(k)[i] / ea);
    let (mut v, mut a) = (0.0f64, 0.0f64);
    for k in 1..s.len() - 2 {
        let h = s.times[k + 1] - s.times[k];
        for i in 0..n {
            v = v.max(((l0(k + 1, i) - l0(k - 1, i)) / (2.0 * h)).abs());
            a = a.max(((l0(k + 1, i) - 2.0 * l0(k, i) + l0(k - 1, i)) / (h * h)).abs());
        }
    }
    eprintln!("s-curve: |L̇0| ≤ {v:.4} m/s, |L̈0| ≤ {a:.4} m/s²");
    let judged = |speed: f64, accel: f64| {
        let mut t = s.clone();
        check_unstretched(
            &mut t,
            &robot,
            &WinchLimits {
                cable_speed_max: Some(speed),
                cable_accel_max: Some(accel),
            },
        );
        t.status
    };
    assert!(judged(1.01 * v, 1.01 * a).iter().all(|st| st.is_feasible()));
    let slow = judged(0.99 * v, 1e3);
    assert!(slow.iter().any(|st| st.kind() == "winch-speed"));
    let stiff = judged(1e3, 0.99 * a);
    assert!(stiff.iter().any(|st| st.kind() == "winch-accel"));
}

/// A grid too coarse for the problem: the pick-and-place with 10 … 680 N (near what the traverse
/// needs) on 6 intervals a segment fails the check between grid points in every one of the
/// planner's 6 rounds, and the report says so (`verified: false`; the command line prints "NOT
/// verified between grid points"); on 1000 intervals the same problem is verified. Fails when the
/// check is skipped or always passes.
#[test]
fn a_coarse_time_optimal_grid_is_reported_not_verified() {
    let mut robot = seed8();
    robot.set_all_limits(Some(10.0), Some(680.0)).unwrap();
    let winch = WinchLimits {
        cable_speed_max: Some(2.0),
        cable_accel_max: Some(5.0),
    };
    let report =
        |grid: usize| match plan(&robot, &pick_place(), &time_optimal(grid, winch)).unwrap() {
            Plan::Timed(_, r) => r.unwrap(),
            Plan::Infeasible(i) => panic!("{grid}: {}", i.reason),
        };
    let coarse = report(6);
    assert!(!coarse.verified && coarse.rounds == 6, "{coarse:?}");
    let fine = report(1000);
    assert!(fine.verified, "{fine:?}");
}
