//! Task files: a path and how to time it, in TOML (what `cdpr trajectory --task` reads).
//!
//! ```toml
//! robot = "seed8"          # a built-in name or a robot file (relative to the task file)
//! payload = 150.0          # kg, overrides the robot's payload mass (same shape: inertia scales)
//! profile = "time-optimal" # quintic | trapezoid | s-curve | time-optimal
//! tension_min = 10.0       # N, every cable (overrides the robot file)
//! tension_max = 3000.0     # N, or inf
//! method = "exact-qp"      # tension method of the samples
//! dt = 0.001               # s, sampling step
//! duration = 2.0           # s per segment (quintic); a via's own `duration` overrides it
//! max_speed = 1.0          # m/s      (trapezoid, s-curve; a bound for time-optimal)
//! max_accel = 2.0          # m/s²     (trapezoid, s-curve; a bound for time-optimal)
//! max_jerk = 10.0          # m/s³     (s-curve)
//! max_angular_speed = 45.0 # deg/s, and max_angular_accel (deg/s²), max_angular_jerk (deg/s³)
//! cable_speed_max = 2.0    # m/s  winch limits: bounds for time-optimal, checks for the others
//! cable_accel_max = 5.0    # m/s²
//! grid = 1000              # time-optimal grid intervals per segment
//!
//! clearance = 0.05         # m kept from the obstacles (default 0)
//!
//! [[via]]                  # two or more, visited in order, rest to rest
//! name = "pick"            # optional label
//! position = [-1.5, -1.0, 0.7]   # m, world
//! rpy = [0.0, 0.0, 0.0]          # deg, roll, pitch, yaw (fixed-axis XYZ); default 0
//! duration = 2.5                 # s, optional: quintic time from the previous via to this one
//!
//! [[obstacle]]             # optional: boxes of the room (crate::room), as in an obstacles file
//! name = "machine"
//! center = [0.0, 0.0, 0.6]
//! size = [1.0, 1.0, 1.2]
//! ```
//!
//! Every key but `via` is optional. Settings that do not apply to the chosen profile are ignored
//! (`duration` by all but quintic, `max_jerk` by all but s-curve), so one file serves every
//! profile; `max_speed`, `max_accel` and the angular pair are extra bounds for time-optimal.

use serde::{Deserialize, Serialize};

use super::{
    plan, sample, MotionLimits, Pass, Path, Plan, Profile, ProfileKind, SampleOptions, Samples,
    Summary, TimeOptimalOptions, TimeOptimalReport, Trajectory, WinchLimits,
};
use crate::error::{Error, Result};
use crate::kinematics::check_inside_frame;
use crate::model_file::{load_robot, BUILTIN_ROBOTS, DEFAULT_ROBOT};
use crate::pose::Pose;
use crate::robot::Robot;
use crate::tension::TensionMethod;

/// Default quintic segment duration, s.
pub const DEFAULT_DURATION: f64 = 2.0;

/// One via pose of a task file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Via {
    /// Optional label.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Position, m, world.
    #[serde(deserialize_with = "crate::input_file::exact")]
    pub position: [f64; 3],
    /// Roll, pitch, yaw, degrees.
    #[serde(default, deserialize_with = "crate::input_file::exact")]
    pub rpy: [f64; 3],
    /// Quintic duration of the segment that ends here, s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub duration: Option<f64>,
    /// `false`: pass through without stopping, the corner blended (default `true`: rest here).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stop: Option<bool>,
    /// With `stop = false`: where the blend leaves the straight lines, m before and after the
    /// via (default: half of the shorter adjacent line).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub blend: Option<f64>,
}

impl Via {
    /// A via at `pose` (stops there).
    pub fn at(pose: &Pose) -> Self {
        Self {
            name: None,
            position: pose.position.into(),
            rpy: pose.rpy_deg(),
            duration: None,
            stop: None,
            blend: None,
        }
    }
}

/// A task file: the path and the settings of its timing (all optional but the vias).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Task {
    /// Robot name or file.
    pub robot: Option<String>,
    /// Payload mass, kg.
    pub payload: Option<f64>,
    /// Profile name.
    pub profile: Option<String>,
    /// Least tension, N.
    pub tension_min: Option<f64>,
    /// Greatest tension, N.
    pub tension_max: Option<f64>,
    /// Tension method name.
    pub method: Option<String>,
    /// Sampling step, s.
    pub dt: Option<f64>,
    /// Quintic segment duration, s.
    pub duration: Option<f64>,
    /// m/s.
    pub max_speed: Option<f64>,
    /// m/s².
    pub max_accel: Option<f64>,
    /// m/s³.
    pub max_jerk: Option<f64>,
    /// deg/s.
    pub max_angular_speed: Option<f64>,
    /// deg/s².
    pub max_angular_accel: Option<f64>,
    /// deg/s³.
    pub max_angular_jerk: Option<f64>,
    /// m/s.
    pub cable_speed_max: Option<f64>,
    /// m/s².
    pub cable_accel_max: Option<f64>,
    /// Time-optimal grid intervals per segment.
    pub grid: Option<usize>,
    /// Verify the plan by simulating it on the robot's elastic cables (`core::executable`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub verify_simulation: Option<bool>,
    /// The verification's tracking tolerance, m (default 1 mm).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_tracking_error: Option<f64>,
    /// The verification's winch jerk limit, m/s³ (default: none).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cable_jerk_max: Option<f64>,
    /// The verification's limit on the planned tensions' rate of change, N/s (default: none).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tension_rate_max: Option<f64>,
    /// Least distance kept from the obstacles, m (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub clearance: Option<f64>,
    /// The poses, in order.
    #[serde(default, rename = "via")]
    pub vias: Vec<Via>,
    /// The obstacles of the room (`[[obstacle]]` boxes, as in an obstacles file).
    #[serde(default, rename = "obstacle", skip_serializing_if = "Vec::is_empty")]
    pub obstacles: Vec<crate::room::ObstacleSpec>,
}

impl Task {
    /// Reads a task from TOML text; `name` (the file) goes into error messages.
    pub fn from_toml(text: &str, name: &str) -> Result<Self> {
        crate::input_file::parse_toml(text, &format!("task file {name}"))
    }

    /// The task's room: its obstacles and clearance (mesh files relative to the working folder).
    pub fn room(&self) -> Result<crate::room::Room> {
        self.room_in(None)
    }

    /// The task's room, mesh files relative to `dir` (the task file's folder).
    pub fn room_in(&self, dir: Option<&std::path::Path>) -> Result<crate::room::Room> {
        crate::room::Room::from_specs(&self.obstacles, self.clearance, 0, dir)
            .map_err(|e| Error::Invalid(format!("task file: {e}")))
    }

    /// The task as TOML text.
    pub fn to_toml(&self) -> String {
        toml::to_string(self).unwrap_or_default()
    }

    /// The via poses (positions in m, angles in degrees, checked finite).
    pub fn poses(&self) -> Result<Vec<Pose>> {
        self.vias
            .iter()
            .enumerate()
            .map(|(k, v)| {
                Pose::from_rpy_deg(v.position, v.rpy)
                    .map_err(|e| Error::Invalid(format!("via {}: {e}", k + 1)))
            })
            .collect()
    }

    /// What the motion does at each via: [`Pass::Stop`] unless `stop = false`.
    pub fn passes(&self) -> Result<Vec<Pass>> {
        let n = self.vias.len();
        self.vias
            .iter()
            .enumerate()
            .map(|(k, v)| match (v.stop, v.blend) {
                (Some(false), _) if k == 0 || k + 1 == n => Err(Error::Invalid(format!(
                    "via {}: the first and last via always stop; remove stop = false there",
                    k + 1
                ))),
                (Some(false), blend) => Ok(Pass::Through { blend }),
                (_, Some(_)) => Err(Error::Invalid(format!(
                    "via {}: blend applies to a via passed through; add stop = false or remove blend",
                    k + 1
                ))),
                _ => Ok(Pass::Stop),
            })
            .collect()
    }

    /// The profile kind (default `quintic`).
    pub fn profile_kind(&self) -> Result<ProfileKind> {
        self.profile
            .as_deref()
            .unwrap_or("quintic")
            .parse::<ProfileKind>()
    }

    /// The platform limits, SI (angles converted from degrees).
    pub fn motion_limits(&self) -> MotionLimits {
        MotionLimits {
            speed: self.max_speed,
            accel: self.max_accel,
            jerk: self.max_jerk,
            angular_speed: self.max_angular_speed.map(f64::to_radians),
            angular_accel: self.max_angular_accel.map(f64::to_radians),
            angular_jerk: self.max_angular_jerk.map(f64::to_radians),
        }
    }

    /// The winch limits.
    pub fn winch_limits(&self) -> WinchLimits {
        WinchLimits {
            cable_speed_max: self.cable_speed_max,
            cable_accel_max: self.cable_accel_max,
        }
    }

    /// The profile with its settings, for a path through the task's vias.
    pub fn to_profile(&self) -> Result<Profile> {
        let limits = self.motion_limits();
        limits.validate()?;
        self.winch_limits().validate()?;
        Ok(match self.profile_kind()? {
            ProfileKind::Quintic => {
                let all = self.duration.unwrap_or(DEFAULT_DURATION);
                let durations = self
                    .vias
                    .iter()
                    .skip(1)
                    .map(|v| v.duration.unwrap_or(all))
                    .collect();
                Profile::Quintic { durations }
            }
            ProfileKind::Trapezoid => Profile::Trapezoid(limits),
            ProfileKind::SCurve => Profile::SCurve(limits),
            ProfileKind::TimeOptimal => Profile::TimeOptimal(TimeOptimalOptions {
                grid: self.grid.unwrap_or(1000),
                platform: MotionLimits {
                    jerk: None,
                    angular_jerk: None,
                    ..limits
                },
                winch: self.winch_limits(),
                ..TimeOptimalOptions::default()
            }),
        })
    }
}

/// A task planned and sampled ([`Task::run`]).
// One value per run: the size of the timed variant does not matter.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq)]
pub enum TaskRun {
    /// A timed trajectory, its samples and their summary.
    Timed {
        /// The trajectory.
        trajectory: Trajectory,
        /// The time-optimal planner's report (that profile only).
        report: Option<TimeOptimalReport>,
        /// The samples every `dt`.
        samples: Samples,
        /// Peaks, margins and the first infeasible sample.
        summary: Summary,
    },
    /// No timing exists (time-optimal only): why, and where.
    Untimed(super::Infeasibility),
}

impl Task {
    /// Reads a task file.
    pub fn read(path: &std::path::Path) -> Result<Self> {
        let text = crate::input_file::read_text(path, "task file")?;
        Self::from_toml(&text, &path.display().to_string())
    }

    /// The robot the task names (default seed8): a built-in name as it is, a relative file name
    /// resolved against `dir` (the task file's folder).
    pub fn robot_source(&self, dir: Option<&std::path::Path>) -> String {
        let name = self.robot.as_deref().unwrap_or(DEFAULT_ROBOT);
        let builtin = BUILTIN_ROBOTS.iter().any(|(n, _)| *n == name);
        match dir {
            Some(d) if !builtin && std::path::Path::new(name).is_relative() => {
                d.join(name).display().to_string()
            }
            _ => name.to_owned(),
        }
    }

    /// The robot the task names, loaded ([`Task::robot_source`]) with the task's payload and
    /// tension limits applied ([`Task::apply_to`]).
    pub fn load_robot(&self, dir: Option<&std::path::Path>) -> Result<Robot> {
        self.apply_to(&load_robot(&self.robot_source(dir))?)
    }

    /// `robot` with the task's payload (same shape: the inertia scales) and tension limits.
    pub fn apply_to(&self, robot: &Robot) -> Result<Robot> {
        let mut robot = match self.payload {
            Some(m) => robot.with_payload_mass(m)?,
            None => robot.clone(),
        };
        robot.set_all_limits(self.tension_min, self.tension_max)?;
        Ok(robot)
    }

    /// How to sample: the step (default 1 ms), the tension method (default exact-qp) and the
    /// winch limits to check.
    pub fn sample_options(&self) -> Result<SampleOptions> {
        let dt = self.dt.unwrap_or(1e-3);
        if !(dt.is_finite() && dt > 0.0) {
            return Err(Error::Invalid(format!(
                "the sampling step dt must be a positive number of seconds, got {dt}"
            )));
        }
        Ok(SampleOptions {
            dt,
            method: self
                .method
                .as_deref()
                .unwrap_or(TensionMethod::DEFAULT.name())
                .parse()?,
            winch: self.winch_limits(),
            ..SampleOptions::default()
        })
    }

    /// The path through the vias for `robot`: two or more poses, each inside the frame.
    pub fn path_for(&self, robot: &Robot) -> Result<Path> {
        if self.vias.len() < 2 {
            return Err(Error::Invalid(format!(
                "a trajectory needs two or more poses, got {}",
                self.vias.len()
            )));
        }
        let poses = self.poses()?;
        for (k, p) in poses.iter().enumerate() {
            check_inside_frame(robot, p)
                .map_err(|e| Error::Invalid(format!("via {}: {e}", k + 1)))?;
        }
        Path::with_passes(poses, self.passes()?)
    }

    /// Plans the task on `robot` (its payload and limits already applied, see
    /// [`Task::apply_to`]) and samples the trajectory: what `cdpr trajectory --task` computes.
    /// Errors are for bad input; a path that cannot be timed is [`TaskRun::Untimed`].
    pub fn run(&self, robot: &Robot) -> Result<TaskRun> {
        let path = self.path_for(robot)?;
        let profile = self.to_profile()?;
        let opts = self.sample_options()?;
        Ok(match plan(robot, &path, &profile)? {
            Plan::Timed(trajectory, report) => {
                let samples = sample(robot, &trajectory, &opts)?;
                let mut summary = samples.summary(robot, &opts.winch);
                // Samples farther apart than the check step: the motion between them too.
                super::sample::check_between(robot, &trajectory, &opts, false, &mut summary)?;
                TaskRun::Timed {
                    trajectory,
                    report,
                    samples,
                    summary,
                }
            }
            Plan::Infeasible(inf) => TaskRun::Untimed(inf),
        })
    }
}

/// Moves the via at `from` to `to` (both clamped to the list); returns where it is now.
pub fn move_via(vias: &mut Vec<Via>, from: usize, to: usize) -> usize {
    if vias.is_empty() {
        return 0;
    }
    let from = from.min(vias.len() - 1);
    let to = to.min(vias.len() - 1);
    let v = vias.remove(from);
    vias.insert(to, v);
    to
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pick_place() -> Task {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../assets/tasks/pick_place.toml");
        Task::read(&path).expect("the example task reads")
    }

    #[test]
    fn the_example_task_round_trips_through_toml() {
        let task = pick_place();
        assert_eq!(task.vias.len(), 4);
        let again = Task::from_toml(&task.to_toml(), "again").expect("its own TOML reads back");
        assert_eq!(again, task);
        // An unbounded maximum survives too.
        let open = Task {
            tension_max: Some(f64::INFINITY),
            ..task
        };
        let back = Task::from_toml(&open.to_toml(), "open").expect("reads back");
        assert_eq!(back.tension_max, Some(f64::INFINITY));
    }

    #[test]
    fn robots_limits_and_options_come_from_the_task() {
        let task = pick_place();
        let robot = task.load_robot(None).expect("seed8");
        assert_eq!(robot.payload_mass, 150.0);
        assert!(robot
            .cables
            .iter()
            .all(|c| c.limits.min == 10.0 && c.limits.max == 3000.0));
        let opts = task.sample_options().expect("options");
        assert_eq!(opts.dt, 0.001);
        assert_eq!(opts.winch.cable_speed_max, Some(2.0));
        // A relative robot file is found beside the task; a built-in name is not a file.
        let dir = std::path::Path::new("/tmp/tasks");
        let file = Task {
            robot: Some("my.toml".into()),
            ..Task::default()
        };
        assert_eq!(file.robot_source(Some(dir)), "/tmp/tasks/my.toml");
        assert_eq!(task.robot_source(Some(dir)), "seed8");
        // Bad settings are errors that say what is wrong.
        let bad = Task {
            dt: Some(0.0),
            ..Task::default()
        };
        assert!(bad.sample_options().is_err());
        let one = Task {
            vias: task.vias[..1].to_vec(),
            ..Task::default()
        };
        let e = one.path_for(&robot).expect_err("one via");
        assert!(e.to_string().contains("two or more"), "{e}");
        let mut outside = task.clone();
        outside.vias[1].position = [30.0, 0.0, 1.0];
        let e = outside.path_for(&robot).expect_err("outside");
        assert!(e.to_string().starts_with("via 2"), "{e}");
    }
}
