//! `cdpr solve`: inverse kinematics, `J_inv`, cable speeds and the tension distribution at a pose.

use clap::Args;
use serde_json::Value;

use crate::core::tension::TensionStatus;

use crate::core::cable::{model_statics, ModelStatics};
use crate::core::kinematics::Conditioning;
use crate::core::{Assessment, CableState, TensionSolution, Verdict};

use super::args::{CableModelArg, StateArg};
use super::cable_model;
use super::output::{fixed_list, fmt_num, num, nums, nums_of, object, print_json, print_table};
use super::{CliError, CliResult};

/// Arguments of `cdpr solve`.
#[derive(Debug, Args)]
pub struct SolveArgs {
    #[command(flatten)]
    state: StateArg,
    /// Platform twist VX,VY,VZ,WX,WY,WZ (m/s, rad/s, world frame) for cable speeds.
    #[arg(long, value_name = "VX,VY,VZ,WX,WY,WZ", allow_hyphen_values = true)]
    twist: Option<String>,
    #[command(flatten)]
    cable_model: CableModelArg,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

/// The 6×6 cable stiffness matrix of elastic cables carrying `tensions` (rows; N/m, N/rad,
/// N·m/m, N·m/rad): `core::stiffness::stiffness_at`.
fn stiffness_rows(
    robot: &crate::core::Robot,
    pose: &crate::core::Pose,
    cables: &crate::core::CableState,
    tensions: &[f64],
) -> serde_json::Value {
    let k = crate::core::stiffness::stiffness_at(robot, pose, cables, tensions);
    serde_json::Value::Array((0..6).map(|r| nums_of(k.row(r).iter().copied())).collect())
}

/// The parts of an assessment that a solve document needs; `None` where a stage did not run.
fn solved(a: &Assessment) -> Option<(&CableState, &Conditioning, &TensionSolution)> {
    Some((
        a.cables.as_ref()?,
        a.conditioning.as_ref()?,
        a.solution.as_ref()?,
    ))
}

/// The `solve --json` document of an assessment whose kinematics and tensions ran (keys in README;
/// `cable_speeds` when the scenario had a twist; the cable model's keys from `statics`). The Python
/// package's `Robot.solve` returns this document as a dict. `Value::Null` when no solution exists.
pub fn solve_json(assessment: &Assessment, statics: &ModelStatics) -> Value {
    let Some((cables, cond, solution)) = solved(assessment) else {
        return Value::Null;
    };
    let Assessment {
        robot,
        pose,
        wrench,
        method,
        ..
    } = assessment;
    let n = robot.n_cables();
    let mut v = object([
        ("robot", robot.name.as_str().into()),
        ("position", nums(pose.position.as_slice())),
        ("rpy_deg", nums(&pose.rpy_deg())),
        ("quaternion", nums(&pose.quaternion_wxyz())),
        ("wrench", nums(&wrench.to_array())),
        ("method", method.name().into()),
        ("lengths", nums(&cables.lengths)),
        (
            "unit_vectors",
            Value::Array(
                (0..n)
                    .map(|i| nums(cables.unit_vector(i).as_slice()))
                    .collect(),
            ),
        ),
        (
            "jacobian",
            Value::Array(
                (0..n)
                    .map(|i| nums_of(cables.jacobian.row(i).iter().copied()))
                    .collect(),
            ),
        ),
        ("condition_number", num(cond.condition_number)),
        ("rank", cond.rank.into()),
        ("tensions", nums(&solution.tensions)),
        ("tension_min", nums(&robot.tension_min())),
        ("tension_max", nums(&robot.tension_max())),
        ("status", solution.status.kind().into()),
        ("status_detail", solution.status.to_string().into()),
        (
            "cables_outside_limits",
            solution.cables_outside_limits(robot, 1e-7).into(),
        ),
        ("residual", num(solution.residual)),
        ("objective", num(solution.objective)),
        (
            "stiffness",
            stiffness_rows(robot, pose, cables, &solution.tensions),
        ),
    ]);
    if let (false, Some(obj)) = (assessment.speeds.is_empty(), v.as_object_mut()) {
        obj.insert("cable_speeds".into(), nums(&assessment.speeds));
    }
    cable_model::extend_json(&mut v, cables, statics);
    v
}

/// Runs `cdpr solve`.
pub fn run(a: &SolveArgs) -> CliResult {
    let twist = a
        .twist
        .as_deref()
        .map(super::args::parse_twist)
        .transpose()?;
    let model = a.cable_model.model()?;
    let assessment = a.state.assess(twist)?;
    let Assessment {
        robot,
        pose,
        wrench,
        method,
        cables: Some(cables),
        conditioning: Some(cond),
        solution: Some(solution),
        ..
    } = &assessment
    else {
        // `StateArg::assess` returns the stages that could not run as errors.
        return Err(CliError::internal(format!(
            "no solution: {}",
            assessment.verdict
        )));
    };
    let speeds = twist.map(|_| &assessment.speeds);
    let n = robot.n_cables();
    let statics = model_statics(robot, cables, pose, wrench, *method, solution, model);

    if a.json {
        print_json(&solve_json(&assessment, &statics));
    } else {
        crate::outln!(
            "robot {}  position ({}) m  rpy ({}) deg",
            robot.name,
            fixed_list(pose.position.as_slice(), 4),
            fixed_list(&pose.rpy_deg(), 3)
        );
        let w = wrench.to_array();
        crate::outln!(
            "wrench f ({}) N  m ({}) N·m",
            fixed_list(&w[..3], 3),
            fixed_list(&w[3..], 3)
        );
        let mut header = vec![
            "cable",
            "length m",
            "tension N",
            "min N",
            "max N",
            "margin N",
        ];
        if speeds.is_some() {
            header.push("speed m/s");
        }
        let rows: Vec<Vec<String>> = (0..n)
            .map(|i| {
                let lim = robot.cables[i].limits;
                let t = solution.tensions[i];
                let mut row = vec![
                    (i + 1).to_string(),
                    format!("{:.5}", cables.lengths[i]),
                    format!("{t:.3}"),
                    fmt_num(lim.min, 1),
                    fmt_num(lim.max, 1),
                    fmt_num(lim.margin(t), 3),
                ];
                if let Some(s) = &speeds {
                    row.push(format!("{:.5}", s[i]));
                }
                row
            })
            .collect();
        print_table(&header, &rows);
        crate::outln!(
            "method {}  status {}  residual {:.3e}  condition number {}",
            method,
            solution.status,
            solution.residual,
            fmt_num(cond.condition_number, 3)
        );
        cable_model::print_text(robot, &statics);
    }
    // With sagging cables the catenary statics decide the exit status.
    if let Some(verdict) = cable_model::verdict(&statics) {
        return verdict;
    }
    // The table or JSON above already shows what happened; the exit status tells scripts.
    match (&assessment.verdict, &solution.status) {
        (Verdict::Feasible, _) => Ok(()),
        (verdict, TensionStatus::Feasible) => {
            Err(CliError::input(format!("tension distribution: {verdict}")))
        }
        (_, status) => Err(CliError::input(format!("tension distribution: {status}"))),
    }
}
