//! `cdpr robot list|show|check`: the built-in robots and robot files.

use clap::Subcommand;
use serde_json::json;

use crate::core::kinematics::ik;
use crate::core::model_file::{load_robot, robot_to_toml, BUILTIN_ROBOTS};
use crate::core::Pose;

use super::output::{fmt_num, num, nums, print_json, print_table, print_table_aligned};
use super::CliResult;

/// The `robot` subcommands.
#[derive(Debug, Subcommand)]
pub enum RobotCommand {
    /// List the built-in robots.
    List,
    /// Print a robot model (built-in name or TOML file).
    Show {
        /// Built-in name or file (default seed8).
        #[arg(default_value = "seed8", value_name = "NAME|FILE")]
        robot: String,
        /// Print JSON.
        #[arg(long, conflicts_with = "toml")]
        json: bool,
        /// Print the model as TOML (a file `robot check` accepts).
        #[arg(long)]
        toml: bool,
    },
    /// Validate a robot file; prints what is wrong, with line and column.
    Check {
        /// The TOML file (or a built-in name).
        #[arg(value_name = "FILE")]
        file: String,
    },
}

/// Runs a `robot` subcommand.
pub fn run(c: &RobotCommand) -> CliResult {
    match c {
        RobotCommand::List => {
            let rows: Vec<Vec<String>> = BUILTIN_ROBOTS
                .iter()
                .filter_map(|(name, _)| load_robot(name).ok())
                .map(|r| {
                    vec![
                        r.name.clone(),
                        r.n_cables().to_string(),
                        r.description.clone(),
                    ]
                })
                .collect();
            print_table_aligned(&["name", "cables", "description"], &rows, &[0, 2]);
            Ok(())
        }
        RobotCommand::Show { robot, json, toml } => {
            let r = load_robot(robot)?;
            if *toml {
                crate::outln!("{}", robot_to_toml(&r).trim_end());
            } else if *json {
                print_json(&json!({
                    "name": r.name,
                    "description": r.description,
                    "source": r.source,
                    "gravity": nums(r.gravity.as_slice()),
                    "home_position": nums(r.home_position.as_slice()),
                    "payload_mass": num(r.payload_mass),
                    "payload_inertia": matrix3(&r.payload_inertia),
                    "platform": {
                        "mass": num(r.platform.mass),
                        "center_of_mass": nums(r.platform.center_of_mass.as_slice()),
                        "inertia": matrix3(&r.platform.inertia),
                        "size": nums(r.platform.size.as_slice()),
                    },
                    "cables": r.cables.iter().map(|c| json!({
                        "frame_point": nums(c.frame_point.as_slice()),
                        "platform_point": nums(c.platform_point.as_slice()),
                        "tension_min": num(c.limits.min),
                        "tension_max": num(c.limits.max),
                        "diameter": num(c.properties.diameter),
                        "linear_density": num(c.properties.linear_density),
                        "axial_stiffness": num(c.properties.axial_stiffness),
                        "pulley": c.properties.pulley.map(|p| json!({
                            "radius": num(p.radius),
                            "axis": nums(p.axis.as_slice()),
                            "side": p.side.name(),
                        })),
                    })).collect::<Vec<_>>(),
                    "gripper": r.gripper.map(|g| json!({
                        "finger_size": nums(g.finger_size.as_slice()),
                        "grip_width": num(g.grip_width),
                        "contact_size": nums(&g.contact_size),
                        "tool_offset": nums(g.tool_offset.as_slice()),
                        "mu": num(g.mu),
                        "gamma": num(g.gamma),
                    })),
                }));
            } else {
                crate::outln!("{}: {}", r.name, r.description);
                crate::outln!("source: {}", r.source);
                crate::outln!(
                    "{} cables (redundancy {}), platform {} kg, payload {} kg, gravity ({}, {}, {}) m/s²",
                    r.n_cables(),
                    r.redundancy(),
                    r.platform.mass,
                    r.payload_mass,
                    r.gravity.x,
                    r.gravity.y,
                    r.gravity.z
                );
                let home = Pose::from_position(r.home_position);
                let lengths = ik(&r, &home).map(|s| s.lengths).unwrap_or_default();
                let rows: Vec<Vec<String>> = r
                    .cables
                    .iter()
                    .enumerate()
                    .map(|(i, c)| {
                        let u = c.frame_point;
                        let s = c.platform_point;
                        vec![
                            (i + 1).to_string(),
                            format!("{:.3}, {:.3}, {:.3}", u.x, u.y, u.z),
                            format!("{:.3}, {:.3}, {:.3}", s.x, s.y, s.z),
                            fmt_num(c.limits.min, 1),
                            fmt_num(c.limits.max, 1),
                            lengths.get(i).map_or("-".into(), |l| format!("{l:.5}")),
                        ]
                    })
                    .collect();
                print_table(
                    &[
                        "cable",
                        "frame point u (m)",
                        "platform point s (m)",
                        "min N",
                        "max N",
                        "home length m",
                    ],
                    &rows,
                );
                if let Some(g) = r.gripper {
                    crate::outln!(
                        "gripper: fingers {} x {} x {} m, grip width {} m, contacts {} x {} m, mu {}, gamma {}",
                        g.finger_size.x, g.finger_size.y, g.finger_size.z, g.grip_width,
                        g.contact_size[0], g.contact_size[1], g.mu, g.gamma
                    );
                }
            }
            Ok(())
        }
        RobotCommand::Check { file } => {
            let r = load_robot(file)?;
            crate::outln!("{file}: ok ({}, {} cables)", r.name, r.n_cables());
            Ok(())
        }
    }
}

/// A 3×3 matrix as rows, for JSON.
fn matrix3(m: &nalgebra::Matrix3<f64>) -> serde_json::Value {
    serde_json::Value::Array(
        (0..3)
            .map(|i| nums(&[m[(i, 0)], m[(i, 1)], m[(i, 2)]]))
            .collect(),
    )
}
