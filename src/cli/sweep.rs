//! `cdpr sweep`: every cable's tension along a line through a pose, and where feasibility is lost.

use clap::Args;
use serde_json::json;

use crate::core::cable::CableModel;
use crate::core::workspace::sweep_with_cable_model;

use super::args::{check_count, parse_array, CableModelArg, LoadArg, PoseArg, RobotArg};
use super::output::{fixed, num, nums, print_json, print_table};
use super::{CliError, CliResult};

/// Arguments of `cdpr sweep`.
#[derive(Debug, Args)]
pub struct SweepArgs {
    #[command(flatten)]
    robot: RobotArg,
    #[command(flatten)]
    pose: PoseArg,
    /// The axis to sweep: x, y or z.
    #[arg(long, value_name = "x|y|z")]
    axis: String,
    /// Range FROM,TO along the axis, m (default: the frame's extent).
    #[arg(long, value_name = "FROM,TO", allow_hyphen_values = true)]
    range: Option<String>,
    /// Number of samples, 2 to 100000.
    #[arg(long, default_value_t = 41, allow_hyphen_values = true)]
    samples: usize,
    #[command(flatten)]
    load: LoadArg,
    #[command(flatten)]
    cable_model: CableModelArg,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

/// Runs `cdpr sweep`.
pub fn run(a: &SweepArgs) -> CliResult {
    let robot = a.robot.load()?;
    let pose = a.pose.pose(&robot)?;
    let axis = match a.axis.as_str() {
        "x" => 0,
        "y" => 1,
        "z" => 2,
        other => {
            return Err(CliError::input(format!(
                "--axis must be x, y or z, got '{other}'"
            )))
        }
    };
    let (lo, hi) = robot.frame_bounds();
    let [from, to] = match &a.range {
        Some(t) => parse_array::<2>("--range", t)?,
        None => [lo[axis], hi[axis]],
    };
    let wrench = a.load.load()?;
    // Each sample keeps its N tensions and becomes a table row or JSON object.
    let bytes_each = 32 * (robot.n_cables() as u128 + 4);
    check_count(
        "--samples",
        a.samples,
        2,
        crate::core::limits::MAX_SWEEP_SAMPLES,
        bytes_each,
    )?;
    let model = a.cable_model.model()?;
    let samples =
        sweep_with_cable_model(&robot, &pose, axis, [from, to], a.samples, wrench, model)?;
    // Where the verdict changes between neighbouring samples.
    let changes: Vec<f64> = samples
        .windows(2)
        .filter(|w| w[0].feasible != w[1].feasible)
        .map(|w| 0.5 * (w[0].coordinate + w[1].coordinate))
        .collect();
    let name = ["x", "y", "z"][axis];
    if a.json {
        print_json(&json!({
            "robot": robot.name,
            "axis": name,
            "cable_model": model.name(),
            "samples": samples.iter().map(|s| json!({
                "coordinate": num(s.coordinate),
                "tensions": nums(&s.tensions),
                "feasible": s.feasible,
            })).collect::<Vec<_>>(),
            "feasibility_changes": nums(&changes),
        }));
        return Ok(());
    }
    let mut header = vec![format!("{name} m")];
    header.extend((1..=robot.n_cables()).map(|i| format!("t{i} N")));
    header.push("feasible".into());
    let rows: Vec<Vec<String>> = samples
        .iter()
        .map(|s| {
            let mut row = vec![fixed(s.coordinate, 3)];
            if s.tensions.is_empty() {
                row.extend((0..robot.n_cables()).map(|_| "-".to_string()));
            } else {
                row.extend(s.tensions.iter().map(|t| fixed(*t, 1)));
            }
            row.push(if s.feasible { "yes" } else { "no" }.into());
            row
        })
        .collect();
    let header_refs: Vec<&str> = header.iter().map(String::as_str).collect();
    print_table(&header_refs, &rows);
    if model != CableModel::Ideal {
        crate::outln!("cable model {model} (tensions: the larger end force of each cable)");
    }
    if changes.is_empty() {
        crate::outln!("feasibility does not change along {name}");
    } else {
        crate::outln!(
            "feasibility changes at {name} ≈ {} m (to within half a step)",
            changes
                .iter()
                .map(|c| fixed(*c, 3))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    Ok(())
}
