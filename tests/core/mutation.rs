//! Seeded mutation tests of the three model formats (TOML with cable properties and pulleys,
//! CASPR XML, WireX XML): 1,200 mutated files each (byte flips, deleted, duplicated and swapped
//! lines, extreme and non-finite numbers, vectors one too long or too short, XML nested past its
//! bound: `tests/common/mutate.rs`). Each must give a valid robot that the solvers can use, or a
//! one-line error; never a panic or a hang (the whole run has a generous deadline, a hang guard).
//! The other input formats (tasks, obstacles, meshes, the JSON model) are in `mutation_inputs`.

use std::time::Duration;

use cdpr::core::cable::sagging::SaggingStatus;
use cdpr::core::cable::{model_statics, CableModel};
use cdpr::core::kinematics::{check_inside_frame, conditioning, fk, ik, FkOptions};
use cdpr::core::model_file::{builtin_robot, robot_from_toml, robot_to_toml};
use cdpr::core::model_import::{robot_from_caspr, robot_from_wirex};
use cdpr::core::tension::{TensionMethod, TensionSolver};
use cdpr::core::{gravity_wrench, Pose, Robot};

use super::import::{caspr_cables, wirex_text, BODIES};
use super::mutate::{mutate, run_mutants, with_deadline, Syntax};

const MUTANTS: usize = 1200;

/// Uses a robot the way the commands do; must not panic, and what it returns must be finite:
/// the IK, the Jacobian's conditioning, two tension methods, the FK, and where the cables have a
/// mass (a `[cable_properties]` table, pulleys or not) the sagging statics.
pub(super) fn exercise(robot: &Robot) {
    assert!(robot.validate().is_ok());
    let pose = Pose::from_position(robot.home_position);
    let Ok(state) = ik(robot, &pose) else { return };
    assert!(state.lengths.iter().all(|l| l.is_finite() && *l > 0.0));
    let cond = conditioning(&state.jacobian);
    assert!(cond.rank <= 6);
    let w = gravity_wrench(robot, &pose);
    assert!(w.to_array().iter().all(|x| x.is_finite()));
    let mut solver = TensionSolver::new();
    for method in [TensionMethod::ExactQp, TensionMethod::Pinv] {
        if let Ok(sol) = solver.solve(robot, &state, &w, method) {
            assert!(sol.tensions.iter().all(|t| t.is_finite()));
            if sol.status.is_feasible() {
                assert!(sol.residual <= 1e-6 * (1.0 + w.to_vector().norm()) + 1e-3);
                if robot
                    .cables
                    .iter()
                    .any(|c| c.properties.linear_density > 0.0)
                {
                    let m =
                        model_statics(robot, &state, &pose, &w, method, &sol, CableModel::Catenary);
                    let sag = m.sagging.expect("the catenary model's statics");
                    if sag.status == SaggingStatus::Converged {
                        assert!(sag.tensions.iter().all(|t| t.is_finite()));
                        assert!(sag.unstretched_lengths.iter().all(|l| l.is_finite()));
                    }
                }
            }
        }
    }
    if check_inside_frame(robot, &pose).is_ok() {
        let options = FkOptions {
            max_iterations: 30,
            ..FkOptions::default()
        };
        if let Ok(sol) = fk(robot, &state.lengths, &pose, &options) {
            assert!(sol.pose.is_finite());
        }
    }
}

/// CoGiRo's file with its steel cables (`[cable_properties]`), the WireX file's 0.1 m swivelling
/// pulleys on every cable and a per-cable pulley (axis and side) on the first.
fn cogiro_with_pulleys() -> String {
    let text = include_str!("../../assets/robots/cogiro.toml")
        .replacen(
            "[cable_properties]",
            "[cable_properties]\npulley_radius = 0.1",
            1,
        )
        .replacen(
            "platform_point = [0.5032, -0.4928, 0.0]",
            "platform_point = [0.5032, -0.4928, 0.0]\npulley_radius = 0.12\npulley_axis = [0.0, 0.0, 1.0]\npulley_side = \"under\"",
            1,
        );
    assert!(text.contains("pulley_side") && text.contains("pulley_radius = 0.1 "));
    text
}

#[test]
fn toml_mutants_give_a_robot_or_a_clear_error() {
    let tally = with_deadline(Duration::from_secs(180), || {
        let base = [
            robot_to_toml(&builtin_robot("seed8").unwrap()),
            include_str!("../../assets/robots/seed6.toml").to_string(),
            cogiro_with_pulleys(),
        ];
        run_mutants(
            "toml",
            12,
            MUTANTS,
            move |rng| mutate(&base[rng.below(3)], rng, Syntax::Plain { sep: ", " }),
            |text| robot_from_toml(text, "mutant.toml"),
            exercise,
        )
    });
    // The mix must exercise both outcomes.
    tally.assert_both("toml", 100, 300);
}

#[test]
fn the_pulley_and_cable_properties_base_is_a_valid_robot() {
    // What the TOML mutants start from, unmutated: pulleys on every cable, the first's own.
    let r = robot_from_toml(&cogiro_with_pulleys(), "cogiro_pulleys.toml").unwrap();
    let p0 = r.cables[0].properties.pulley.expect("a pulley");
    let p1 = r.cables[1].properties.pulley.expect("a pulley");
    assert_eq!((p0.radius, p1.radius), (0.12, 0.1));
    assert_eq!(r.cables[1].properties.linear_density, 0.064);
}

#[test]
fn caspr_mutants_give_a_robot_or_a_clear_error() {
    let tally = with_deadline(Duration::from_secs(120), || {
        let cables = caspr_cables();
        run_mutants(
            "caspr",
            13,
            MUTANTS,
            move |rng| {
                // Which file is mutated: the bodies (one in three) or the cables.
                if rng.below(3) == 0 {
                    (true, mutate(BODIES, rng, Syntax::Xml))
                } else {
                    (false, mutate(&cables, rng, Syntax::Xml))
                }
            },
            |(bodies, text)| {
                if *bodies {
                    robot_from_caspr("m", &caspr_cables(), Some(text), "m_cables.xml")
                } else {
                    robot_from_caspr("m", text, Some(BODIES), "m_cables.xml")
                }
            },
            exercise,
        )
    });
    tally.assert_both("caspr", 100, 200);
}

#[test]
fn wirex_mutants_give_a_robot_or_a_clear_error() {
    let tally = with_deadline(Duration::from_secs(120), || {
        let base = wirex_text();
        run_mutants(
            "wirex",
            14,
            MUTANTS,
            move |rng| mutate(&base, rng, Syntax::Xml),
            |text| robot_from_wirex("m", text, "m.wcrfx"),
            exercise,
        )
    });
    tally.assert_both("wirex", 100, 200);
}

#[test]
fn huge_coordinates_are_refused_in_every_format() {
    let seed = robot_to_toml(&builtin_robot("seed8").unwrap());
    let text = seed.replacen("frame_point = [-3.5", "frame_point = [-1e155", 1);
    let e = robot_from_toml(&text, "big.toml")
        .err()
        .map(|e| e.to_string())
        .unwrap_or_default();
    assert!(
        e.contains("cable 1: frame_point") && e.contains("±1e4 m"),
        "{e}"
    );
    let e = robot_from_caspr(
        "f",
        &caspr_cables().replacen("<location>-2 -2 0", "<location>-2e155 -2 0", 1),
        None,
        "f.xml",
    )
    .err()
    .map(|e| e.to_string())
    .unwrap_or_default();
    assert!(
        e.contains("cable 1: frame_point") && e.contains("±1e4 m"),
        "{e}"
    );
    let e = robot_from_wirex(
        "w",
        &wirex_text().replacen("x=\"-2\"", "x=\"-1e200\"", 1),
        "w.wcrfx",
    )
    .err()
    .map(|e| e.to_string())
    .unwrap_or_default();
    assert!(e.contains("±1e4 m"), "{e}");
}
