//! The trajectory flags that `cdpr trajectory` and `cdpr simulate` share, and the one way both turn
//! them into a planned path.
//!
//! [`PlanArgs`] holds the vias (or a task file), the profile and its limits. [`settings`] reads the
//! task file, if any, and lays the flags over it (a flag always wins) into one [`Task`], refusing a
//! flag that does nothing for the chosen profile; the few settings whose flag differs between the
//! two commands (the quintic segment duration, the payload, the tension method, the sampling step)
//! come in through [`Overrides`]. [`task_robot`] loads the robot the task names (a robot file
//! relative to the task file's folder) with the tension limits applied; [`planned_path`] checks the
//! vias (two or more, inside the frame) and gives the path and its profile, ready for
//! [`crate::core::trajectory::plan`].

use std::path::{Path as FsPath, PathBuf};

use clap::Args;

use crate::core::kinematics::check_inside_frame;
use crate::core::model_file::{BUILTIN_ROBOTS, DEFAULT_ROBOT};
use crate::core::trajectory::{Path, Profile, ProfileKind, Task, Via};
use crate::core::{load_robot, Robot};

use super::args::{apply_limits, parse_list};
use super::CliError;

/// The path and its timing: vias or a task file, the profile and its limits.
#[derive(Debug, Clone, Default, Args)]
pub struct PlanArgs {
    /// A pose X,Y,Z[,ROLL,PITCH,YAW] (m, degrees); repeat, in order (two or more).
    #[arg(
        long = "via",
        value_name = "X,Y,Z[,R,P,Y]",
        allow_hyphen_values = true,
        conflicts_with = "task"
    )]
    pub vias: Vec<String>,
    /// A task file (TOML: vias and settings; see README).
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
    /// Simulate the plan on the robot's elastic cables with the lengths controller and the winch
    /// limits; accept it only without slack, within the tension limits, the winch limits and
    /// --max-tracking-error, else re-plan tighter (time-optimal: smoothed; README).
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
    /// Whether a path is given (vias or a task file).
    pub fn has_path(&self) -> bool {
        !self.vias.is_empty() || self.task.is_some()
    }

    /// The first flag given that only makes sense with a path, if any (for `simulate --hold`).
    pub fn first_path_flag(&self) -> Option<&'static str> {
        [
            ("--via", !self.vias.is_empty()),
            ("--task", self.task.is_some()),
            ("--profile", self.profile.is_some()),
            ("--max-speed", self.max_speed.is_some()),
            ("--max-accel", self.max_accel.is_some()),
            ("--max-jerk", self.max_jerk.is_some()),
            ("--max-angular-speed", self.max_angular_speed.is_some()),
            ("--max-angular-accel", self.max_angular_accel.is_some()),
            ("--max-angular-jerk", self.max_angular_jerk.is_some()),
            ("--cable-speed-max", self.cable_speed_max.is_some()),
            ("--cable-accel-max", self.cable_accel_max.is_some()),
            ("--grid", self.grid.is_some()),
            ("--verify-simulation", self.verify_simulation),
            ("--max-tracking-error", self.max_tracking_error.is_some()),
            ("--cable-jerk-max", self.cable_jerk_max.is_some()),
            ("--tension-rate-max", self.tension_rate_max.is_some()),
        ]
        .into_iter()
        .find_map(|(flag, given)| given.then_some(flag))
    }
}

/// Settings whose flags belong to the command rather than to [`PlanArgs`]; each `Some` overrides
/// the task file.
#[derive(Debug, Clone, Copy, Default)]
pub struct Overrides<'a> {
    /// `--robot`.
    pub robot: Option<&'a str>,
    /// The quintic segment duration: the flag's name and its text.
    pub segment_duration: Option<(&'static str, &'a str)>,
    /// `--payload`, kg.
    pub payload: Option<&'a str>,
    /// `--method`.
    pub method: Option<&'a str>,
    /// The sampling step, s (`trajectory --dt`).
    pub dt: Option<&'a str>,
}

fn positive(what: &str, text: &str) -> Result<f64, CliError> {
    let v = parse_list(what, text, Some(1))?[0];
    if v > 0.0 {
        Ok(v)
    } else {
        Err(CliError::input(format!(
            "{what} must be positive, got {text}"
        )))
    }
}

/// One `--via` flag: X,Y,Z or X,Y,Z,ROLL,PITCH,YAW.
fn via(k: usize, text: &str) -> Result<Via, CliError> {
    let what = format!("--via {}", k + 1);
    let v = parse_list(&what, text, None)?;
    match v.len() {
        3 | 6 => Ok(Via {
            name: None,
            position: [v[0], v[1], v[2]],
            rpy: if v.len() == 6 {
                [v[3], v[4], v[5]]
            } else {
                [0.0; 3]
            },
            duration: None,
        }),
        n => Err(CliError::input(format!(
            "{what} needs X,Y,Z or X,Y,Z,ROLL,PITCH,YAW (3 or 6 numbers), got {n} ('{text}')"
        ))),
    }
}

/// The task with the flags laid over it, and the folder that relative robot paths are resolved
/// from (the task file's, unless `--robot` names the robot).
pub fn settings(a: &PlanArgs, o: &Overrides) -> Result<(Task, Option<PathBuf>), CliError> {
    let (mut task, dir) = match &a.task {
        Some(path) => {
            let text = std::fs::read_to_string(path).map_err(|e| {
                CliError::input(format!("cannot read task file '{}': {e}", path.display()))
            })?;
            let task = Task::from_toml(&text, &path.display().to_string())?;
            (task, path.parent().map(FsPath::to_path_buf))
        }
        None => (Task::default(), None),
    };
    if !a.vias.is_empty() {
        task.vias = a
            .vias
            .iter()
            .enumerate()
            .map(|(k, t)| via(k, t))
            .collect::<Result<_, _>>()?;
    }
    if let Some(p) = &a.profile {
        task.profile = Some(p.clone());
    }
    let kind = task.profile_kind()?;
    use ProfileKind::{Quintic, SCurve, TimeOptimal, Trapezoid};
    const LIMITED: &[ProfileKind] = &[Trapezoid, SCurve, TimeOptimal];
    let duration_flag = o.segment_duration.map_or("--duration", |(flag, _)| flag);
    // (flag, text, the task's field, the profiles it applies to): a flag that does nothing for
    // the chosen profile is a mistake worth saying; one given overrides the task file.
    let limits: [Limit; 9] = [
        (
            duration_flag,
            o.segment_duration.map(|(_, t)| t),
            &mut task.duration,
            &[Quintic],
        ),
        (
            "--max-speed",
            a.max_speed.as_deref(),
            &mut task.max_speed,
            LIMITED,
        ),
        (
            "--max-accel",
            a.max_accel.as_deref(),
            &mut task.max_accel,
            LIMITED,
        ),
        (
            "--max-jerk",
            a.max_jerk.as_deref(),
            &mut task.max_jerk,
            &[SCurve],
        ),
        (
            "--max-angular-speed",
            a.max_angular_speed.as_deref(),
            &mut task.max_angular_speed,
            LIMITED,
        ),
        (
            "--max-angular-accel",
            a.max_angular_accel.as_deref(),
            &mut task.max_angular_accel,
            LIMITED,
        ),
        (
            "--max-angular-jerk",
            a.max_angular_jerk.as_deref(),
            &mut task.max_angular_jerk,
            &[SCurve],
        ),
        (
            "--cable-speed-max",
            a.cable_speed_max.as_deref(),
            &mut task.cable_speed_max,
            ProfileKind::ALL.as_slice(),
        ),
        (
            "--cable-accel-max",
            a.cable_accel_max.as_deref(),
            &mut task.cable_accel_max,
            ProfileKind::ALL.as_slice(),
        ),
    ];
    for (flag, text, field, applies) in limits {
        let Some(text) = text else { continue };
        if !applies.contains(&kind) {
            return Err(not_for(flag, applies, kind));
        }
        *field = Some(positive(flag, text)?);
    }
    if o.segment_duration.is_some() {
        for v in &mut task.vias {
            v.duration = None;
        }
    }
    if let Some(g) = a.grid {
        if kind != TimeOptimal {
            return Err(not_for("--grid", &[TimeOptimal], kind));
        }
        task.grid = Some(g);
    }
    if a.verify_simulation {
        task.verify_simulation = Some(true);
    }
    for (flag, text, field) in [
        (
            "--max-tracking-error",
            a.max_tracking_error.as_deref(),
            &mut task.max_tracking_error,
        ),
        (
            "--cable-jerk-max",
            a.cable_jerk_max.as_deref(),
            &mut task.cable_jerk_max,
        ),
        (
            "--tension-rate-max",
            a.tension_rate_max.as_deref(),
            &mut task.tension_rate_max,
        ),
    ] {
        if let Some(text) = text {
            *field = Some(positive(flag, text)?);
        }
    }
    let verifies = task.verify_simulation == Some(true);
    if !verifies {
        for (flag, given) in [
            ("--max-tracking-error", task.max_tracking_error.is_some()),
            ("--cable-jerk-max", task.cable_jerk_max.is_some()),
            ("--tension-rate-max", task.tension_rate_max.is_some()),
        ] {
            if given {
                return Err(CliError::input(format!(
                    "{flag} is a criterion of --verify-simulation; add --verify-simulation (or verify_simulation = true in the task)"
                )));
            }
        }
    }
    if let Some(t) = o.dt {
        task.dt = Some(positive("--dt", t)?);
    }
    if let Some(p) = o.payload {
        task.payload = Some(parse_list("--payload", p, Some(1))?[0]);
    }
    if let Some(m) = o.method {
        task.method = Some(m.to_string());
    }
    if let Some(r) = o.robot {
        task.robot = Some(r.to_string());
        return Ok((task, None));
    }
    Ok((task, dir))
}

/// A limit flag: its name, its text, the task's field it sets and the profiles it applies to.
type Limit<'a> = (
    &'a str,
    Option<&'a str>,
    &'a mut Option<f64>,
    &'a [ProfileKind],
);

fn not_for(flag: &str, applies: &[ProfileKind], kind: ProfileKind) -> CliError {
    let names: Vec<&str> = applies.iter().map(|k| k.name()).collect();
    CliError::input(format!(
        "{flag} applies to the {} profile{}, not to {kind}",
        names.join(", "),
        if applies.len() > 1 { "s" } else { "" }
    ))
}

/// The robot of the task with the tension limits applied (the flags' `min`/`max` over the task's),
/// but not its payload (see [`planned_robot`]): `given` when the caller has one (the Python
/// package), else the built-in the task names or a robot file relative to the task's folder `dir`.
pub fn task_robot(
    task: &Task,
    dir: Option<&FsPath>,
    given: Option<Robot>,
    min: Option<&str>,
    max: Option<&str>,
) -> Result<Robot, CliError> {
    let mut robot = match given {
        Some(r) => r,
        None => {
            let name = task.robot.as_deref().unwrap_or(DEFAULT_ROBOT);
            let builtin = BUILTIN_ROBOTS.iter().any(|(n, _)| *n == name);
            match dir {
                Some(d) if !builtin && FsPath::new(name).is_relative() => {
                    load_robot(&d.join(name).display().to_string())?
                }
                _ => load_robot(name)?,
            }
        }
    };
    let num_text = |v: Option<f64>| v.map(|x| x.to_string());
    let min = min.map(str::to_string).or(num_text(task.tension_min));
    let max = max.map(str::to_string).or(num_text(task.tension_max));
    apply_limits(&mut robot, min.as_deref(), max.as_deref())?;
    Ok(robot)
}

/// `robot` carrying the task's payload (its own without one).
pub fn planned_robot(robot: &Robot, task: &Task) -> Result<Robot, CliError> {
    match task.payload {
        Some(m) => Ok(robot.with_payload_mass(m)?),
        None => Ok(robot.clone()),
    }
}

/// The path through the task's vias (two or more, each inside `robot`'s frame) and its profile.
pub fn planned_path(task: &Task, robot: &Robot) -> Result<(Path, Profile), CliError> {
    if task.vias.len() < 2 {
        return Err(CliError::input(format!(
            "a trajectory needs two or more poses (--via X,Y,Z[,R,P,Y] repeated, or --task FILE), got {}",
            task.vias.len()
        )));
    }
    let poses = task.poses()?;
    for (k, p) in poses.iter().enumerate() {
        check_inside_frame(robot, p).map_err(|e| CliError::input(format!("via {}: {e}", k + 1)))?;
    }
    Ok((Path::new(poses)?, task.to_profile()?))
}
