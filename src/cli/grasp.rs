//! `cdpr grasp`: contact forces of the parallel gripper, least squeeze force, hold or slip.

use clap::Args;
use nalgebra::Vector3;
use serde_json::json;

use crate::core::grasp::{contacts, solve_grasp, GraspMethod, GraspRequest};

use super::args::{parse_array, PoseArg, RobotArg};
use super::output::{fixed, fixed_list, num, nums, print_json, print_table};
use super::{CliError, CliResult};

/// Arguments of `cdpr grasp`.
#[derive(Debug, Args)]
pub struct GraspArgs {
    #[command(flatten)]
    robot: RobotArg,
    #[command(flatten)]
    pose: PoseArg,
    /// Mass of the grasped object, kg.
    #[arg(long, value_name = "KG", allow_hyphen_values = true)]
    object_mass: String,
    /// Object centre of mass X,Y,Z in the tool frame, m (default: the tool origin).
    #[arg(long, value_name = "X,Y,Z", allow_hyphen_values = true)]
    object_com: Option<String>,
    /// Friction coefficient μ (default: the gripper's).
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    mu: Option<String>,
    /// Torsional friction coefficient γ (default: the gripper's).
    #[arg(long, value_name = "G", allow_hyphen_values = true)]
    gamma: Option<String>,
    /// Squeeze force per finger, N: does the grasp hold at it?
    #[arg(long, value_name = "N", allow_hyphen_values = true)]
    squeeze: Option<String>,
    /// Contact force method.
    #[arg(long, default_value = "socp", value_name = "pinv|qp|socp")]
    method: String,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

fn number(what: &str, text: &str) -> Result<f64, CliError> {
    let v: f64 = text
        .trim()
        .parse()
        .map_err(|_| CliError::input(format!("{what}: '{text}' is not a number")))?;
    if !v.is_finite() {
        return Err(CliError::input(format!(
            "{what} must be finite, got {text}"
        )));
    }
    Ok(v)
}

/// Runs `cdpr grasp`.
pub fn run(a: &GraspArgs) -> CliResult {
    let robot = a.robot.load()?;
    let gripper = robot.gripper.ok_or_else(|| {
        CliError::input(format!(
            "robot '{}' has no gripper; use seed8 or add a [gripper] table to the model",
            robot.name
        ))
    })?;
    let pose = a.pose.pose(&robot)?;
    let method: GraspMethod = a.method.parse()?;
    let com = match &a.object_com {
        Some(t) => {
            let v = parse_array::<3>("--object-com", t)?;
            Vector3::new(v[0], v[1], v[2])
        }
        None => Vector3::zeros(),
    };
    let request = GraspRequest {
        object_mass: number("--object-mass", &a.object_mass)?,
        com_offset: com,
        mu: a
            .mu
            .as_deref()
            .map(|t| number("--mu", t))
            .transpose()?
            .unwrap_or(gripper.mu),
        gamma: a
            .gamma
            .as_deref()
            .map(|t| number("--gamma", t))
            .transpose()?
            .unwrap_or(gripper.gamma),
        squeeze: a
            .squeeze
            .as_deref()
            .map(|t| number("--squeeze", t))
            .transpose()?,
        method,
    };
    let sol = solve_grasp(&robot, &pose, &request)?;
    if a.json {
        print_json(&json!({
            "robot": robot.name,
            "method": method.name(),
            "object_mass": num(request.object_mass),
            "mu": num(request.mu),
            "gamma": num(request.gamma),
            "squeeze": request.squeeze.map(num),
            "required_wrench": nums(sol.required_wrench.as_slice()),
            "contact_positions": contacts(&gripper).iter().map(|c| nums(c.position.as_slice())).collect::<Vec<_>>(),
            "contact_forces": sol.contact_forces.iter().map(|f| nums(f)).collect::<Vec<_>>(),
            "finger_normal_forces": nums(&sol.finger_normal_forces),
            "status": sol.status.to_string(),
            "residual": num(sol.residual),
            "min_squeeze": sol.min_squeeze.map(num),
            "holds": sol.holds,
        }));
    } else {
        let fg = sol.required_wrench;
        crate::outln!(
            "object {} kg, mu {}, gamma {}; fingers must apply F_g = ({}) N, ({}) N·m (tool frame)",
            request.object_mass,
            request.mu,
            request.gamma,
            fixed_list(&fg.as_slice()[..3], 3),
            fixed_list(&fg.as_slice()[3..], 3)
        );
        let rows: Vec<Vec<String>> = sol
            .contact_forces
            .iter()
            .enumerate()
            .map(|(i, f)| {
                vec![
                    (i + 1).to_string(),
                    if i < 4 { "1" } else { "2" }.to_string(),
                    fixed(f[0], 4),
                    fixed(f[1], 4),
                    fixed(f[2], 4),
                    fixed(f[3], 4),
                ]
            })
            .collect();
        print_table(
            &[
                "contact",
                "finger",
                "f1 N",
                "f2 N",
                "f3 (normal) N",
                "f4 N·m",
            ],
            &rows,
        );
        crate::outln!(
            "method {method}  status {}  residual {:.3e}",
            sol.status,
            sol.residual
        );
        crate::outln!(
            "finger normal forces {:.4} N, {:.4} N; least squeeze force per finger {}",
            sol.finger_normal_forces[0],
            sol.finger_normal_forces[1],
            sol.min_squeeze
                .map_or("none (friction cannot hold it)".into(), |m| format!(
                    "{m:.4} N"
                ))
        );
        match request.squeeze {
            Some(s) => crate::outln!(
                "at a squeeze of {s} N per finger the object {}",
                if sol.holds { "is held" } else { "slips" }
            ),
            None => crate::outln!("holds: {}", sol.holds),
        }
    }
    Ok(())
}
