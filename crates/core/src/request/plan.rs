//! The path settings that `trajectory` and `simulate` share (command line and Python alike), and
//! the one way both turn them into a planned path.
//!
//! [`PlanSettings`] holds the vias (or a task file), the profile and its limits, as numbers. [`settings`]
//! reads the task file, if any, and lays the settings over it (a given setting always wins) into
//! one [`Task`], refusing a setting that does nothing for the chosen profile; the few settings
//! that differ between the two commands (the quintic segment duration, the payload, the tension
//! method, the sampling step) come in through [`Overrides`]. [`task_robot`] loads the robot the
//! task names (a robot file relative to the task file's folder) with the tension limits applied;
//! [`planned_path`] checks the vias (two or more, inside the frame) and gives the path and its
//! profile, ready for [`crate::trajectory::plan`]. Settings are named in messages as the command
//! line spells them (`--max-speed`); Python's keywords are the same names (`max_speed`).

use std::path::{Path as FsPath, PathBuf};

use crate::error::Short;
use crate::kinematics::check_inside_frame;
use crate::model_file::{BUILTIN_ROBOTS, DEFAULT_ROBOT};
use crate::trajectory::{Path, Profile, ProfileKind, Task, Via};
use crate::{load_robot, Error, Result, Robot, TensionLimits};

/// The path and its timing: vias or a task file, the profile and its limits (each `Some`
/// overrides the task file's value).
#[derive(Debug, Clone, Default)]
pub struct PlanSettings {
    /// The poses in order (two or more), replacing the task's.
    pub vias: Vec<Via>,
    /// A task file (TOML: vias and settings).
    pub task: Option<PathBuf>,
    /// quintic, trapezoid, s-curve or time-optimal.
    pub profile: Option<String>,
    /// Platform speed limit, m/s.
    pub max_speed: Option<f64>,
    /// Platform acceleration limit, m/s².
    pub max_accel: Option<f64>,
    /// Platform jerk limit, m/s³ (s-curve).
    pub max_jerk: Option<f64>,
    /// Angular speed limit, deg/s.
    pub max_angular_speed: Option<f64>,
    /// Angular acceleration limit, deg/s².
    pub max_angular_accel: Option<f64>,
    /// Angular jerk limit, deg/s³ (s-curve).
    pub max_angular_jerk: Option<f64>,
    /// Winch speed limit |dl/dt|, m/s.
    pub cable_speed_max: Option<f64>,
    /// Winch acceleration limit, m/s².
    pub cable_accel_max: Option<f64>,
    /// Time-optimal: grid intervals per segment.
    pub grid: Option<usize>,
    /// Pass through every interior via on a blended corner (as `stop = false` on each; a via
    /// with its own `stop` keeps it).
    pub pass_through: bool,
    /// Verify the plan by simulating it on the elastic cables (`crate::executable`).
    pub verify_simulation: bool,
    /// Verification: greatest distance of the platform from the plan, m.
    pub max_tracking_error: Option<f64>,
    /// Verification: winch jerk limit, m/s³.
    pub cable_jerk_max: Option<f64>,
    /// Verification: limit on the planned tensions' rate of change, N/s.
    pub tension_rate_max: Option<f64>,
}

impl PlanSettings {
    /// Whether a path is given (vias or a task file).
    pub fn has_path(&self) -> bool {
        !self.vias.is_empty() || self.task.is_some()
    }

    /// The first setting given that only makes sense with a path, if any (for `simulate --hold`).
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
            ("--pass-through", self.pass_through),
            ("--verify-simulation", self.verify_simulation),
            ("--max-tracking-error", self.max_tracking_error.is_some()),
            ("--cable-jerk-max", self.cable_jerk_max.is_some()),
            ("--tension-rate-max", self.tension_rate_max.is_some()),
        ]
        .into_iter()
        .find_map(|(flag, given)| given.then_some(flag))
    }
}

/// Settings that belong to the command rather than to [`PlanSettings`]; each `Some` overrides the
/// task file.
#[derive(Debug, Clone, Copy, Default)]
pub struct Overrides<'a> {
    /// The robot: a built-in name or a robot file.
    pub robot: Option<&'a str>,
    /// The quintic segment duration: the setting's name and its value, s.
    pub segment_duration: Option<(&'static str, f64)>,
    /// The payload, kg.
    pub payload: Option<f64>,
    /// The tension method.
    pub method: Option<&'a str>,
    /// The sampling step, s.
    pub dt: Option<f64>,
}

/// `value` if it lies in `lo..=hi`, else an error naming `what`.
pub fn in_range(what: &str, value: f64, lo: f64, hi: f64) -> Result<f64> {
    if (lo..=hi).contains(&value) {
        Ok(value)
    } else {
        Err(Error::Invalid(format!(
            "{what}: {} is outside {lo:e}..{hi:e}",
            Short(value)
        )))
    }
}

/// `value` or `default` when absent, in `lo..=hi`.
pub fn number_or(what: &str, value: Option<f64>, default: f64, lo: f64, hi: f64) -> Result<f64> {
    value.map_or(Ok(default), |v| in_range(what, v, lo, hi))
}

fn positive(what: &str, v: f64) -> Result<f64> {
    if v > 0.0 && v.is_finite() {
        Ok(v)
    } else {
        Err(Error::Invalid(format!(
            "{what} must be positive, got {}",
            Short(v)
        )))
    }
}

/// A via from 3 numbers (X, Y, Z, m) or 6 (and roll, pitch, yaw, degrees); `what` names it in
/// the error.
pub fn via_from(what: &str, v: &[f64]) -> Result<Via> {
    if let Some(x) = v.iter().find(|x| !x.is_finite()) {
        return Err(Error::Invalid(format!(
            "{what}: {x} is not allowed; only finite numbers"
        )));
    }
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
            stop: None,
            blend: None,
        }),
        n => Err(Error::Invalid(format!(
            "{what} needs X,Y,Z or X,Y,Z,ROLL,PITCH,YAW (3 or 6 numbers), got {n}"
        ))),
    }
}

/// The task with the settings laid over it, and the folder that relative robot paths are
/// resolved from (the task file's, unless `o.robot` names the robot).
pub fn settings(a: &PlanSettings, o: &Overrides) -> Result<(Task, Option<PathBuf>)> {
    let (mut task, dir) = match &a.task {
        Some(path) => {
            let text = crate::input_file::read_text(path, "task file")?;
            let task = Task::from_toml(&text, &path.display().to_string())?;
            (task, path.parent().map(FsPath::to_path_buf))
        }
        None => (Task::default(), None),
    };
    if !a.vias.is_empty() {
        task.vias = a.vias.clone();
    }
    if a.pass_through {
        let n = task.vias.len();
        for v in task.vias.iter_mut().take(n.saturating_sub(1)).skip(1) {
            v.stop = v.stop.or(Some(false));
        }
    }
    if let Some(p) = &a.profile {
        task.profile = Some(p.clone());
    }
    let kind = task.profile_kind()?;
    use ProfileKind::{Quintic, SCurve, TimeOptimal, Trapezoid};
    const LIMITED: &[ProfileKind] = &[Trapezoid, SCurve, TimeOptimal];
    let duration_flag = o.segment_duration.map_or("--duration", |(flag, _)| flag);
    // (setting, value, the task's field, the profiles it applies to): a setting that does nothing
    // for the chosen profile is a mistake worth saying; one given overrides the task file.
    let limits: [Limit; 9] = [
        (
            duration_flag,
            o.segment_duration.map(|(_, t)| t),
            &mut task.duration,
            &[Quintic],
        ),
        ("--max-speed", a.max_speed, &mut task.max_speed, LIMITED),
        ("--max-accel", a.max_accel, &mut task.max_accel, LIMITED),
        ("--max-jerk", a.max_jerk, &mut task.max_jerk, &[SCurve]),
        (
            "--max-angular-speed",
            a.max_angular_speed,
            &mut task.max_angular_speed,
            LIMITED,
        ),
        (
            "--max-angular-accel",
            a.max_angular_accel,
            &mut task.max_angular_accel,
            LIMITED,
        ),
        (
            "--max-angular-jerk",
            a.max_angular_jerk,
            &mut task.max_angular_jerk,
            &[SCurve],
        ),
        (
            "--cable-speed-max",
            a.cable_speed_max,
            &mut task.cable_speed_max,
            ProfileKind::ALL.as_slice(),
        ),
        (
            "--cable-accel-max",
            a.cable_accel_max,
            &mut task.cable_accel_max,
            ProfileKind::ALL.as_slice(),
        ),
    ];
    for (flag, value, field, applies) in limits {
        let Some(value) = value else { continue };
        if !applies.contains(&kind) {
            return Err(not_for(flag, applies, kind));
        }
        *field = Some(positive(flag, value)?);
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
    for (flag, value, field) in [
        (
            "--max-tracking-error",
            a.max_tracking_error,
            &mut task.max_tracking_error,
        ),
        (
            "--cable-jerk-max",
            a.cable_jerk_max,
            &mut task.cable_jerk_max,
        ),
        (
            "--tension-rate-max",
            a.tension_rate_max,
            &mut task.tension_rate_max,
        ),
    ] {
        if let Some(v) = value {
            *field = Some(positive(flag, v)?);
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
                return Err(Error::Invalid(format!(
                    "{flag} is a criterion of --verify-simulation; add --verify-simulation (or verify_simulation = true in the task)"
                )));
            }
        }
    }
    if let Some(t) = o.dt {
        task.dt = Some(positive("--dt", t)?);
    }
    if let Some(p) = o.payload {
        task.payload = Some(crate::error::finite("--payload", p)?);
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

/// A limit setting: its name, its value, the task's field it sets and the profiles it applies to.
type Limit<'a> = (&'a str, Option<f64>, &'a mut Option<f64>, &'a [ProfileKind]);

fn not_for(flag: &str, applies: &[ProfileKind], kind: ProfileKind) -> Error {
    let names: Vec<&str> = applies.iter().map(|k| k.name()).collect();
    Error::Invalid(format!(
        "{flag} applies to the {} profile{}, not to {kind}",
        names.join(", "),
        if applies.len() > 1 { "s" } else { "" }
    ))
}

/// Applies the tension limits `min` / `max` (N; `max` may be infinite) to every cable.
pub fn apply_limits(robot: &mut Robot, min: Option<f64>, max: Option<f64>) -> Result<()> {
    let bad = |what: &str, v: f64| Error::Invalid(format!("{what}: '{v}' is not allowed here"));
    if let Some(v) = min.filter(|v| !v.is_finite()) {
        return Err(bad("--tension-min", v));
    }
    if let Some(v) = max.filter(|v| v.is_nan() || *v == f64::NEG_INFINITY) {
        return Err(bad("--tension-max", v));
    }
    if let (Some(lo), Some(hi)) = (min, max) {
        TensionLimits::new(lo, hi).map_err(|e| Error::Invalid(format!("tension limits: {e}")))?;
    }
    robot
        .set_all_limits(min, max)
        .map_err(|e| Error::Invalid(format!("tension limits: {e}")))
}

/// The robot of the task with the tension limits applied (`min`/`max` over the task's), but not
/// its payload (see [`planned_robot`]): `given` when the caller has one (the Python package),
/// else the built-in the task names or a robot file relative to the task's folder `dir`.
pub fn task_robot(
    task: &Task,
    dir: Option<&FsPath>,
    given: Option<Robot>,
    min: Option<f64>,
    max: Option<f64>,
) -> Result<Robot> {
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
    apply_limits(
        &mut robot,
        min.or(task.tension_min),
        max.or(task.tension_max),
    )?;
    Ok(robot)
}

/// `robot` carrying the task's payload (its own without one).
pub fn planned_robot(robot: &Robot, task: &Task) -> Result<Robot> {
    match task.payload {
        Some(m) => robot.with_payload_mass(m),
        None => Ok(robot.clone()),
    }
}

/// The path through the task's vias (two or more, each inside `robot`'s frame) and its profile.
pub fn planned_path(task: &Task, robot: &Robot) -> Result<(Path, Profile)> {
    if task.vias.len() < 2 {
        return Err(Error::Invalid(format!(
            "a trajectory needs two or more poses (--via X,Y,Z[,R,P,Y] repeated, or --task FILE), got {}",
            task.vias.len()
        )));
    }
    let poses = task.poses()?;
    for (k, p) in poses.iter().enumerate() {
        check_inside_frame(robot, p).map_err(|e| Error::Invalid(format!("via {}: {e}", k + 1)))?;
    }
    Ok((
        Path::with_passes(poses, task.passes()?)?,
        task.to_profile()?,
    ))
}
