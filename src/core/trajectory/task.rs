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
//! [[via]]                  # two or more, visited in order, rest to rest
//! name = "pick"            # optional label
//! position = [-1.5, -1.0, 0.7]   # m, world
//! rpy = [0.0, 0.0, 0.0]          # deg, roll, pitch, yaw (fixed-axis XYZ); default 0
//! duration = 2.5                 # s, optional: quintic time from the previous via to this one
//! ```
//!
//! Every key but `via` is optional. Settings that do not apply to the chosen profile are ignored
//! (`duration` by all but quintic, `max_jerk` by all but s-curve), so one file serves every
//! profile; `max_speed`, `max_accel` and the angular pair are extra bounds for time-optimal.

use serde::{Deserialize, Serialize};

use super::{MotionLimits, Profile, ProfileKind, TimeOptimalOptions, WinchLimits};
use crate::core::error::{Error, Result};
use crate::core::pose::Pose;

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
    pub position: [f64; 3],
    /// Roll, pitch, yaw, degrees.
    #[serde(default)]
    pub rpy: [f64; 3],
    /// Quintic duration of the segment that ends here, s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub duration: Option<f64>,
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
    /// The poses, in order.
    #[serde(default, rename = "via")]
    pub vias: Vec<Via>,
}

impl Task {
    /// Reads a task from TOML text; `name` (the file) goes into error messages.
    pub fn from_toml(text: &str, name: &str) -> Result<Self> {
        let task: Task = toml::from_str(text).map_err(|e| {
            let what = e.message().to_string();
            let location = e
                .span()
                .map(|s| {
                    let line = text[..s.start.min(text.len())].matches('\n').count() + 1;
                    format!(", line {line}")
                })
                .unwrap_or_default();
            Error::Invalid(format!("task file {name}{location}: {what}"))
        })?;
        Ok(task)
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
