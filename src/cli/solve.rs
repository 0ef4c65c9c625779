//! `cdpr solve`: inverse kinematics, `J_inv`, cable speeds and the tension distribution at a pose.

use clap::Args;
use serde_json::json;

use crate::core::tension::TensionStatus;

use super::args::{SolvedState, StateArg};
use super::output::{fixed_list, fmt_num, num, nums, print_json, print_table};
use super::{CliError, CliResult};

/// Arguments of `cdpr solve`.
#[derive(Debug, Args)]
pub struct SolveArgs {
    #[command(flatten)]
    state: StateArg,
    /// Platform twist VX,VY,VZ,WX,WY,WZ (m/s, rad/s, world frame) for cable speeds.
    #[arg(long, value_name = "VX,VY,VZ,WX,WY,WZ", allow_hyphen_values = true)]
    twist: Option<String>,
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
    let SolvedState {
        robot,
        pose,
        wrench,
        method,
        cables,
        solution,
    } = a.state.solve()?;
    let cond = cables.conditioning();
    let speeds = twist.map(|t| cables.cable_speeds(&t));
    let n = robot.n_cables();

    if a.json {
        let mut v = json!({
            "robot": robot.name,
            "position": nums(pose.position.as_slice()),
            "rpy_deg": nums(&pose.rpy_deg()),
            "quaternion": nums(&pose.quaternion_wxyz()),
            "wrench": nums(&wrench.to_array()),
            "method": method.name(),
            "lengths": nums(&cables.lengths),
            "unit_vectors": (0..n).map(|i| nums(cables.unit_vector(i).as_slice())).collect::<Vec<_>>(),
            "jacobian": (0..n).map(|i| nums(&cables.jacobian.row(i).iter().copied().collect::<Vec<_>>())).collect::<Vec<_>>(),
            "condition_number": num(cond.condition_number),
            "rank": cond.rank,
            "tensions": nums(&solution.tensions),
            "tension_min": nums(&robot.tension_min()),
            "tension_max": nums(&robot.tension_max()),
            "status": solution.status.kind(),
            "status_detail": solution.status.to_string(),
            "cables_outside_limits": solution.cables_outside_limits(&robot, 1e-7),
            "residual": num(solution.residual),
            "objective": num(solution.objective),
        });
        if let (Some(s), Some(obj)) = (&speeds, v.as_object_mut()) {
            obj.insert("cable_speeds".into(), nums(s));
        }
        print_json(&v);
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
    }
    match &solution.status {
        TensionStatus::Feasible => Ok(()),
        // The table or JSON above already shows what happened; the exit status tells scripts.
        status => Err(CliError::input(format!("tension distribution: {status}"))),
    }
}
