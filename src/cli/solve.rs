//! `cdpr solve`: inverse kinematics, `J_inv`, cable speeds and the tension distribution at a pose.

use clap::Args;

use crate::core::tension::TensionStatus;

use crate::core::cable::model_statics;
use crate::core::report::SolveReport;
use crate::core::{Assessment, Verdict};

use super::args::{CableModelArg, StateArg};
use super::cable_model;
use super::output::{fixed_list, fmt_num, print_json, print_table, to_json};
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
        match SolveReport::new(&assessment, &statics) {
            Some(report) => print_json(&to_json(&report)),
            None => return Err(CliError::internal("a solved assessment without a report")),
        }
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
        if let Some(report) = &assessment.collisions {
            for c in &report.collisions {
                crate::outln!("collision: {}", c.describe());
            }
            if report.is_free() {
                crate::outln!(
                    "no collision; least clearance to an obstacle {} m",
                    fmt_num(report.min_clearance, 3)
                );
            }
        }
    }
    // With sagging cables the catenary statics decide the exit status.
    if let Some(verdict) = cable_model::verdict(&statics) {
        return verdict;
    }
    // The table or JSON above already shows what happened; the exit status tells scripts.
    match (&assessment.verdict, &solution.status) {
        (Verdict::Feasible, _) => Ok(()),
        (verdict @ Verdict::Collision { .. }, _) => Err(CliError::input(verdict.text())),
        (verdict, TensionStatus::Feasible) => {
            Err(CliError::input(format!("tension distribution: {verdict}")))
        }
        (_, status) => Err(CliError::input(format!("tension distribution: {status}"))),
    }
}
