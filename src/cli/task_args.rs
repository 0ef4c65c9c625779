//! The trajectory flags that `cdpr trajectory` and `cdpr simulate` share, read into the core's
//! [`PlanSettings`] ([`PlanArgs::settings`]): the numbers parsed and checked here, with the
//! command line's messages; laying them over a task file and planning is the core's
//! ([`crate::core::request::plan`]), the same for the Python package.

use std::path::PathBuf;

use clap::Args;

use crate::core::request::plan::{via_from, PlanSettings};

use super::args::parse_list;
use super::CliError;

/// The path and its timing: vias or a task file, the profile and its limits.
#[derive(Debug, Clone, Default, Args)]
pub struct PlanArgs {
    /// A pose X,Y,Z\[,ROLL,PITCH,YAW\] (m, degrees); repeat, in order (two or more).
    #[arg(
        long = "via",
        value_name = "X,Y,Z[,R,P,Y]",
        allow_hyphen_values = true,
        conflicts_with = "task"
    )]
    pub vias: Vec<String>,
    /// A task file (TOML: vias and settings; see docs/computation.md).
    #[arg(long, value_name = "FILE.toml")]
    pub task: Option<PathBuf>,
    /// quintic (default), trapezoid, s-curve or time-optimal.
    #[arg(long, value_name = "PROFILE")]
    pub profile: Option<String>,
    /// Trapezoid, s-curve: platform speed limit, m/s (a bound for time-optimal).
    #[arg(long, value_name = "M/S", allow_hyphen_values = true)]
    pub max_speed: Option<String>,
    /// Trapezoid, s-curve: acceleration limit, m/s² (a bound for time-optimal).
    #[arg(long, value_name = "M/S2", allow_hyphen_values = true)]
    pub max_accel: Option<String>,
    /// S-curve: jerk limit, m/s³.
    #[arg(long, value_name = "M/S3", allow_hyphen_values = true)]
    pub max_jerk: Option<String>,
    /// Angular speed limit, deg/s (as --max-speed).
    #[arg(long, value_name = "DEG/S", allow_hyphen_values = true)]
    pub max_angular_speed: Option<String>,
    /// Angular acceleration limit, deg/s² (as --max-accel).
    #[arg(long, value_name = "DEG/S2", allow_hyphen_values = true)]
    pub max_angular_accel: Option<String>,
    /// S-curve: angular jerk limit, deg/s³.
    #[arg(long, value_name = "DEG/S3", allow_hyphen_values = true)]
    pub max_angular_jerk: Option<String>,
    /// Winch speed limit |dl/dt| ≤ this, m/s (time-optimal keeps to it; the others are checked).
    #[arg(long, value_name = "M/S", allow_hyphen_values = true)]
    pub cable_speed_max: Option<String>,
    /// Winch acceleration limit, m/s² (as --cable-speed-max).
    #[arg(long, value_name = "M/S2", allow_hyphen_values = true)]
    pub cable_accel_max: Option<String>,
    /// Time-optimal: grid intervals per segment (default 1000).
    #[arg(long, value_name = "N")]
    pub grid: Option<usize>,
    /// Pass through every interior via without stopping, on a blended corner (as `stop = false`
    /// on each via of a task; time-optimal or quintic).
    #[arg(long)]
    pub pass_through: bool,
    /// Simulate the plan on the robot's elastic cables with the lengths controller and the winch
    /// limits; accept it only without slack, within the tension limits, the winch limits and
    /// --max-tracking-error, else re-plan tighter (time-optimal: smoothed; docs/computation.md).
    #[arg(long)]
    pub verify_simulation: bool,
    /// --verify-simulation: greatest distance of the platform from the plan, m (default 0.001).
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub max_tracking_error: Option<String>,
    /// --verify-simulation: winch jerk limit |d³L0/dt³|, m/s³ (default: none).
    #[arg(long, value_name = "M/S3", allow_hyphen_values = true)]
    pub cable_jerk_max: Option<String>,
    /// --verify-simulation: limit on the planned tensions' rate of change, N/s (default: none).
    #[arg(long, value_name = "N/S", allow_hyphen_values = true)]
    pub tension_rate_max: Option<String>,
}

impl PlanArgs {
    /// The flags as the core's settings: each number parsed (finite), each `--via` 3 or 6
    /// numbers.
    pub fn settings(&self) -> Result<PlanSettings, CliError> {
        Ok(PlanSettings {
            vias: self
                .vias
                .iter()
                .enumerate()
                .map(|(k, t)| via(k, t))
                .collect::<Result<_, _>>()?,
            task: self.task.clone(),
            profile: self.profile.clone(),
            max_speed: one("--max-speed", &self.max_speed)?,
            max_accel: one("--max-accel", &self.max_accel)?,
            max_jerk: one("--max-jerk", &self.max_jerk)?,
            max_angular_speed: one("--max-angular-speed", &self.max_angular_speed)?,
            max_angular_accel: one("--max-angular-accel", &self.max_angular_accel)?,
            max_angular_jerk: one("--max-angular-jerk", &self.max_angular_jerk)?,
            cable_speed_max: one("--cable-speed-max", &self.cable_speed_max)?,
            cable_accel_max: one("--cable-accel-max", &self.cable_accel_max)?,
            grid: self.grid,
            pass_through: self.pass_through,
            verify_simulation: self.verify_simulation,
            max_tracking_error: one("--max-tracking-error", &self.max_tracking_error)?,
            cable_jerk_max: one("--cable-jerk-max", &self.cable_jerk_max)?,
            tension_rate_max: one("--tension-rate-max", &self.tension_rate_max)?,
        })
    }
}

/// The one finite number of a flag, if given.
pub fn one(what: &str, text: &Option<String>) -> Result<Option<f64>, CliError> {
    text.as_deref()
        .map(|t| parse_list(what, t, Some(1)).map(|v| v[0]))
        .transpose()
}

/// A tension limit flag (`--tension-max` may be `inf`), if given.
pub fn limit(what: &str, text: &Option<String>, allow_inf: bool) -> Result<Option<f64>, CliError> {
    text.as_deref()
        .map(|t| super::args::parse_limit(what, t, allow_inf))
        .transpose()
}

/// One `--via` flag: X,Y,Z or X,Y,Z,ROLL,PITCH,YAW.
fn via(k: usize, text: &str) -> Result<crate::core::trajectory::Via, CliError> {
    let what = format!("--via {}", k + 1);
    let v = parse_list(&what, text, None)?;
    via_from(&what, &v).map_err(|e| CliError::input(format!("{e} ('{text}')")))
}
