//! The typed reports and requests of `core::report` / `core::request`: the load rule, the solve
//! report's values and keys, the trajectory report of a timed and an untimed plan, and the
//! settings' checks (the same for the command line and Python).

use cdpr::core::cable::{model_statics, CableModel};
use cdpr::core::model_file::builtin_robot;
use cdpr::core::report::{SolveReport, TrajectoryReport};
use cdpr::core::request::plan::{settings, via_from, Overrides, PlanSettings};
use cdpr::core::request::trajectory::{compute, TrajectoryRequest};
use cdpr::core::workspace::WorkspaceWrench;
use cdpr::core::{assess, gravity_wrench, weight_included, Pose, Scenario, Wrench};

use super::{SEED_LENGTHS, SEED_TENSIONS};

#[test]
fn the_load_rule_no_load_is_the_weight_a_wrench_alone_is_that_wrench() {
    assert!(weight_included(false, None));
    assert!(!weight_included(true, None));
    assert!(weight_included(true, Some(true)));
    assert!(!weight_included(false, Some(false)));
    let w = Wrench::from_array([1.0, 2.0, 3.0, 0.0, 0.0, 0.0]).expect("finite");
    assert_eq!(
        WorkspaceWrench::from_rule(None, None),
        WorkspaceWrench::Weight
    );
    assert_eq!(
        WorkspaceWrench::from_rule(Some(w), None),
        WorkspaceWrench::Fixed(w)
    );
    assert_eq!(
        WorkspaceWrench::from_rule(Some(w), Some(true)),
        WorkspaceWrench::FixedPlusWeight(w)
    );
    assert_eq!(
        WorkspaceWrench::from_rule(None, Some(false)),
        WorkspaceWrench::Fixed(Wrench::zero())
    );
    // The workspace's loads are the wrenches they name.
    let robot = builtin_robot("seed8").expect("built-in");
    let pose = Pose::from_position(nalgebra::Vector3::new(0.2, 0.1, 1.3));
    let weight = gravity_wrench(&robot, &pose).to_vector();
    let plus = WorkspaceWrench::from_rule(Some(w), Some(true)).at(&robot, &pose);
    assert!((plus - weight - w.to_vector()).norm() < 1e-12);
}

fn solve_report(model: CableModel, method: cdpr::core::TensionMethod) -> SolveReport {
    let robot = builtin_robot("seed8").expect("built-in");
    let pose = Pose::from_position(nalgebra::Vector3::new(0.0, 0.0, 1.0));
    let a = assess(&Scenario {
        method,
        gravity: true,
        ..Scenario::new(robot, pose)
    });
    let (Some(cables), Some(solution)) = (&a.cables, &a.solution) else {
        panic!("the seed's home pose solves: {}", a.verdict);
    };
    let statics = model_statics(
        &a.robot, cables, &a.pose, &a.wrench, a.method, solution, model,
    );
    SolveReport::new(&a, &statics).expect("a solved assessment has a report")
}

#[test]
fn the_solve_report_holds_the_seed_numbers_under_the_documented_keys() {
    let r = solve_report(CableModel::Ideal, cdpr::core::TensionMethod::Pinv);
    for (l, want) in r.lengths.iter().zip(SEED_LENGTHS) {
        assert!((l - want).abs() < 1e-5, "{l} vs {want}");
    }
    for (t, want) in r.tensions.iter().zip(SEED_TENSIONS) {
        assert!((t - want).abs() < 1e-3, "{t} vs {want}");
    }
    assert_eq!(r.wrench, [0.0, 0.0, -1470.0, 0.0, 0.0, 0.0]);
    assert_eq!((r.rank, r.jacobian.len(), r.stiffness.len()), (6, 8, 6));
    // J_invᵀ τ = w, from the report's own numbers.
    for k in 0..6 {
        let sum: f64 = (0..8).map(|i| r.jacobian[i][k] * r.tensions[i]).sum();
        assert!((sum - r.wrench[k]).abs() < 1e-6, "row {k}: {sum}");
    }
    let v = serde_json::to_value(&r).expect("serialises");
    let mut keys: Vec<&str> = v
        .as_object()
        .expect("an object")
        .keys()
        .map(String::as_str)
        .collect();
    keys.sort_unstable();
    assert_eq!(
        keys,
        [
            "cable_model",
            "cables_outside_limits",
            "collisions",
            "condition_number",
            "jacobian",
            "lengths",
            "method",
            "objective",
            "position",
            "quaternion",
            "rank",
            "residual",
            "robot",
            "rpy_deg",
            "status",
            "status_detail",
            "stiffness",
            "tension_max",
            "tension_min",
            "tensions",
            "unit_vectors",
            "wrench",
        ]
    );
    // The numbers are the report's own (an unbounded limit would be null).
    for (i, t) in r.tension_max.iter().enumerate() {
        assert_eq!(v["tension_max"][i].as_f64(), t.is_finite().then_some(*t));
    }
}

#[test]
fn the_catenary_report_replaces_the_tensions_and_keeps_the_straight_ones() {
    let r = solve_report(CableModel::Catenary, cdpr::core::TensionMethod::ExactQp);
    let sag = r.sagging.as_ref().expect("the catenary part");
    assert_eq!(sag.sagging.status, "converged");
    assert_eq!(r.tensions.len(), 8);
    // The hanging cables pull harder than straight ones at the platform, never less.
    for (t, ideal) in r.tensions.iter().zip(&sag.ideal_tensions) {
        assert!(t + 1e-9 >= *ideal * 0.99, "{t} vs {ideal}");
    }
    for ((t, ideal), change) in r
        .tensions
        .iter()
        .zip(&sag.ideal_tensions)
        .zip(&sag.tension_change)
    {
        assert!((t - ideal - change).abs() < 1e-9);
    }
    let v = serde_json::to_value(&r).expect("serialises");
    for key in [
        "ideal_tensions",
        "max_sag",
        "sagging",
        "unstretched_lengths",
    ] {
        assert!(v.get(key).is_some(), "{key}");
    }
    assert!(v["sagging"]["iterations"].as_u64().is_some_and(|n| n >= 1));
}

#[test]
fn a_trajectory_report_of_a_timed_and_of_an_untimed_plan() {
    let via = |p: [f64; 3]| via_from("via", &p).expect("three numbers");
    let request = TrajectoryRequest {
        plan: PlanSettings {
            vias: vec![via([0.0, 0.0, 1.0]), via([0.5, 0.0, 1.2])],
            profile: Some("quintic".into()),
            ..PlanSettings::default()
        },
        duration: Some(1.0),
        dt: Some(0.01),
        ..TrajectoryRequest::default()
    };
    let run = compute(&request, None).expect("a valid request");
    let r = TrajectoryReport::new(&run);
    assert_eq!(r.duration, Some(1.0));
    assert_eq!(r.samples.len(), 101);
    assert!(r.feasible && r.infeasible_position.is_none());
    let last = r.samples.last().expect("samples");
    assert!((last.position[0] - 0.5).abs() < 1e-12 && (last.position[2] - 1.2).abs() < 1e-12);
    let v = serde_json::to_value(&r).expect("serialises");
    assert!(v.get("infeasible_position").is_none());
    assert!(v["samples"][0].get("unstretched_lengths").is_none());

    // Time-optimal with a limit no pose can hold: no timing, and where it failed.
    let untimed = TrajectoryRequest {
        plan: PlanSettings {
            vias: vec![via([0.0, 0.0, 1.0]), via([-2.5, -2.5, 1.5])],
            profile: Some("time-optimal".into()),
            ..PlanSettings::default()
        },
        tension_max: Some(600.0),
        ..TrajectoryRequest::default()
    };
    let r = TrajectoryReport::new(&compute(&untimed, None).expect("a valid request"));
    assert!(r.duration.is_none() && r.samples.is_empty() && !r.feasible);
    assert!(r.infeasible_position.is_some() && r.infeasible_reason.is_some());
}

#[test]
fn settings_refuse_what_does_nothing_and_bad_vias() {
    let quintic = PlanSettings {
        profile: Some("quintic".into()),
        max_jerk: Some(5.0),
        ..PlanSettings::default()
    };
    let e = settings(&quintic, &Overrides::default()).expect_err("max-jerk on quintic");
    assert_eq!(
        e.to_string(),
        "--max-jerk applies to the s-curve profile, not to quintic"
    );
    let negative = PlanSettings {
        profile: Some("trapezoid".into()),
        max_speed: Some(-1.0),
        ..PlanSettings::default()
    };
    let e = settings(&negative, &Overrides::default()).expect_err("a negative limit");
    assert_eq!(e.to_string(), "--max-speed must be positive, got -1");
    assert!(via_from("--via 1", &[0.0, 0.0, 1.0, 2.0]).is_err());
    assert!(via_from("--via 1", &[0.0, f64::NAN, 1.0]).is_err());
    let v = via_from("--via 1", &[0.1, 0.2, 1.0, 5.0, 0.0, 10.0]).expect("six numbers");
    assert_eq!((v.position, v.rpy), ([0.1, 0.2, 1.0], [5.0, 0.0, 10.0]));
}
