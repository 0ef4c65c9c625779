//! `cdpr fk`: forward kinematics from cable lengths.

use clap::Args;
use serde_json::json;

use crate::core::kinematics::{fk, FkOptions};
use crate::core::Pose;

use super::args::{parse_array, parse_list, RobotArg};
use super::output::{fixed_list, num, nums, print_json};
use super::{CliError, CliResult};

/// Arguments of `cdpr fk`.
#[derive(Debug, Args)]
pub struct FkArgs {
    #[command(flatten)]
    robot: RobotArg,
    /// Cable lengths L1,...,LN in m (one per cable, in order).
    #[arg(
        long,
        value_name = "L1,...,LN",
        required = true,
        allow_hyphen_values = true
    )]
    lengths: String,
    /// Initial guess X,Y,Z,ROLL,PITCH,YAW (m, degrees); default: the robot's home pose.
    #[arg(long, value_name = "X,Y,Z,R,P,Y", allow_hyphen_values = true)]
    initial: Option<String>,
    /// Print JSON instead of text.
    #[arg(long)]
    json: bool,
}

/// Runs `cdpr fk`.
pub fn run(a: &FkArgs) -> CliResult {
    let robot = a.robot.load()?;
    let lengths = parse_list("--lengths", &a.lengths, Some(robot.n_cables()))?;
    let initial = match &a.initial {
        Some(t) => {
            let v = parse_array::<6>("--initial", t)?;
            Pose::from_rpy_deg([v[0], v[1], v[2]], [v[3], v[4], v[5]])?
        }
        None => Pose::from_position(robot.home_position),
    };
    let sol = fk(&robot, &lengths, &initial, &FkOptions::default())?;
    if a.json {
        print_json(&json!({
            "robot": robot.name,
            "position": nums(sol.pose.position.as_slice()),
            "rpy_deg": nums(&sol.pose.rpy_deg()),
            "quaternion": nums(&sol.pose.quaternion_wxyz()),
            "residual": num(sol.residual),
            "iterations": sol.iterations,
            "converged": sol.converged,
        }));
    } else {
        crate::outln!(
            "position   {} m",
            fixed_list(sol.pose.position.as_slice(), 9)
        );
        crate::outln!("rpy        {} deg", fixed_list(&sol.pose.rpy_deg(), 9));
        crate::outln!(
            "quaternion {} (w, x, y, z)",
            fixed_list(&sol.pose.quaternion_wxyz(), 9)
        );
        crate::outln!(
            "residual   {:.3e} m after {} iterations",
            sol.residual,
            sol.iterations
        );
    }
    if sol.converged {
        Ok(())
    } else {
        Err(CliError::input(format!(
            "forward kinematics did not converge (residual {:.3e} m): the lengths may not belong to any pose, or try another --initial guess",
            sol.residual
        )))
    }
}
