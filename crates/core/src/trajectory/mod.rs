//! Trajectories: a path of poses, rest to rest, timed by one scaling `s(t)` per segment.
//!
//! A [`Path`] visits two or more poses in order; between two poses the position moves on the
//! straight line and the orientation by slerp, both driven by one path parameter `s ∈ [0, 1]`
//! (`path.rs`). A [`Profile`] times every segment (`scaling.rs`): `quintic` (a given duration),
//! `trapezoid` and `s-curve` (linear and angular speed, acceleration and jerk limits of the
//! platform) or `time-optimal` (the fastest timing that the cable tensions, and optionally the
//! winches, allow: TOPP-RA, `time_optimal.rs`). [`plan`] returns a [`Trajectory`], which implements
//! [`PlannedMotion`] (what the simulation follows), or, for `time-optimal`, where no timing exists.
//! [`sample::sample`] evaluates a trajectory every `dt`: pose, twist, acceleration, cable lengths,
//! speeds and accelerations, the dynamic wrench, the tensions and their status.

// `!(x > 0.0)` is used on purpose (as in the fast tension solver): unlike `x <= 0.0` it also
// rejects NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod path;
pub mod sample;
pub mod scaling;
pub mod task;
pub mod time_optimal;

use std::fmt;
use std::str::FromStr;

use crate::dynamics::{MotionState, PlannedMotion};
use crate::error::{Error, Result};
use crate::pose::Pose;
use crate::robot::Robot;

pub use path::{Pass, Path, Segment};
pub use sample::{
    check_unstretched, index_at, sample, SampleOptions, SampleStatus, Sampler, Samples, Summary,
};
pub use scaling::{Phase, ScalingState, TimeScaling};
pub use task::{move_via, Task, TaskRun, Via};
pub use time_optimal::{TimeOptimalOptions, TimeOptimalReport};

/// The four ways of timing a segment.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ProfileKind {
    /// Fifth-order polynomial over a given duration.
    Quintic,
    /// Trapezoidal speed within speed and acceleration limits.
    Trapezoid,
    /// Jerk-limited double-S.
    SCurve,
    /// The fastest timing the tension (and winch) limits allow.
    TimeOptimal,
}

impl ProfileKind {
    /// All profiles.
    pub const ALL: [ProfileKind; 4] = [
        ProfileKind::Quintic,
        ProfileKind::Trapezoid,
        ProfileKind::SCurve,
        ProfileKind::TimeOptimal,
    ];

    /// The name on the command line and in task files.
    pub fn name(self) -> &'static str {
        match self {
            ProfileKind::Quintic => "quintic",
            ProfileKind::Trapezoid => "trapezoid",
            ProfileKind::SCurve => "s-curve",
            ProfileKind::TimeOptimal => "time-optimal",
        }
    }
}

impl fmt::Display for ProfileKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for ProfileKind {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        ProfileKind::ALL
            .into_iter()
            .find(|p| p.name() == s)
            .ok_or_else(|| {
                Error::Invalid(format!(
                    "unknown profile '{s}'; choose quintic, trapezoid, s-curve or time-optimal"
                ))
            })
    }
}

/// Limits of the platform's motion (SI: m/s, m/s², m/s³, rad/s, rad/s², rad/s³); `None` = none.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct MotionLimits {
    /// Speed of the platform origin.
    pub speed: Option<f64>,
    /// Acceleration of the platform origin.
    pub accel: Option<f64>,
    /// Jerk of the platform origin (s-curve).
    pub jerk: Option<f64>,
    /// Angular speed.
    pub angular_speed: Option<f64>,
    /// Angular acceleration.
    pub angular_accel: Option<f64>,
    /// Angular jerk (s-curve).
    pub angular_jerk: Option<f64>,
}

impl MotionLimits {
    /// Errors unless every given limit is a positive finite number.
    pub fn validate(&self) -> Result<()> {
        for (name, v) in [
            ("speed limit", self.speed),
            ("acceleration limit", self.accel),
            ("jerk limit", self.jerk),
            ("angular speed limit", self.angular_speed),
            ("angular acceleration limit", self.angular_accel),
            ("angular jerk limit", self.angular_jerk),
        ] {
            positive(name, v)?;
        }
        Ok(())
    }
}

/// Limits of the winches: `|l̇_i| ≤ cable_speed_max`, `|l̈_i| ≤ cable_accel_max` (m/s, m/s²).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct WinchLimits {
    /// Largest cable speed, m/s.
    pub cable_speed_max: Option<f64>,
    /// Largest cable acceleration, m/s².
    pub cable_accel_max: Option<f64>,
}

impl WinchLimits {
    /// Errors unless every given limit is a positive finite number.
    pub fn validate(&self) -> Result<()> {
        positive("cable speed limit", self.cable_speed_max)?;
        positive("cable acceleration limit", self.cable_accel_max)
    }
}

fn positive(name: &str, v: Option<f64>) -> Result<()> {
    match v {
        Some(x) if !(x.is_finite() && x > 0.0) => Err(Error::Invalid(format!(
            "the {name} must be a positive finite number, got {x}"
        ))),
        _ => Ok(()),
    }
}

/// How to time the segments of a path.
#[derive(Debug, Clone, PartialEq)]
pub enum Profile {
    /// Quintic scaling; one duration per segment, or one for all.
    Quintic {
        /// Segment durations, s.
        durations: Vec<f64>,
    },
    /// Trapezoidal speed within the limits (speed and acceleration, linear and angular).
    Trapezoid(MotionLimits),
    /// Jerk-limited double-S within the limits (speed, acceleration and jerk).
    SCurve(MotionLimits),
    /// The fastest timing within the tension limits of the robot (and the options' limits).
    TimeOptimal(TimeOptimalOptions),
}

impl Profile {
    /// Which profile this is.
    pub fn kind(&self) -> ProfileKind {
        match self {
            Profile::Quintic { .. } => ProfileKind::Quintic,
            Profile::Trapezoid(_) => ProfileKind::Trapezoid,
            Profile::SCurve(_) => ProfileKind::SCurve,
            Profile::TimeOptimal(_) => ProfileKind::TimeOptimal,
        }
    }
}

/// A timed path: one [`TimeScaling`] per segment, one after the other.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    path: Path,
    scalings: Vec<TimeScaling>,
    starts: Vec<f64>,
    duration: f64,
}

impl Trajectory {
    /// The path timed by `scalings` (one per segment, positive durations).
    pub fn new(path: Path, scalings: Vec<TimeScaling>) -> Result<Self> {
        if scalings.len() != path.segments().len() {
            return Err(Error::WrongCount {
                what: "segment time scalings".into(),
                expected: path.segments().len(),
                got: scalings.len(),
            });
        }
        let mut starts = Vec::with_capacity(scalings.len());
        let mut t = 0.0;
        for (k, sc) in scalings.iter().enumerate() {
            let d = sc.duration();
            if !(d.is_finite() && d > 0.0) {
                return Err(Error::Invalid(format!(
                    "segment {} must take a positive finite time, got {d} s",
                    k + 1
                )));
            }
            starts.push(t);
            t += d;
        }
        Ok(Self {
            path,
            scalings,
            starts,
            duration: t,
        })
    }

    /// The path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The segments' scalings.
    pub fn scalings(&self) -> &[TimeScaling] {
        &self.scalings
    }

    /// When each segment starts, s.
    pub fn segment_starts(&self) -> &[f64] {
        &self.starts
    }

    /// Each segment's duration, s.
    pub fn segment_durations(&self) -> Vec<f64> {
        self.scalings.iter().map(TimeScaling::duration).collect()
    }

    /// The segment (0-based) running at time `t` and the time within it.
    pub fn segment_at(&self, t: f64) -> (usize, f64) {
        let k = self
            .starts
            .partition_point(|&s| s <= t)
            .saturating_sub(1)
            .min(self.scalings.len() - 1);
        (k, t - self.starts[k])
    }

    /// Every segment's scaling filtered by moving averages of `widths` (s, each > 0: see
    /// `scaling.rs`); `None` when a segment is quintic (already smooth) or smoothed already.
    pub fn smoothed(&self, widths: [f64; 2]) -> Option<Result<Self>> {
        let scalings: Option<Vec<TimeScaling>> =
            self.scalings.iter().map(|s| s.smoothed(widths)).collect();
        scalings.map(|sc| Self::new(self.path.clone(), sc))
    }

    /// The state at `t` with the segment index.
    pub fn state_and_segment(&self, t: f64) -> (MotionState, usize) {
        let t = t.clamp(0.0, self.duration);
        let (k, local) = self.segment_at(t);
        let seg = &self.path.segments()[k];
        let sc = self.scalings[k].at(local);
        let (pose, d1, d2) = seg.derivatives(sc.s);
        let (v, a) = (d1 * sc.ds, d1 * sc.dds + d2 * (sc.ds * sc.ds));
        let state = MotionState {
            pose,
            velocity: v.fixed_rows::<3>(0).into(),
            angular_velocity: v.fixed_rows::<3>(3).into(),
            acceleration: a.fixed_rows::<3>(0).into(),
            angular_acceleration: a.fixed_rows::<3>(3).into(),
        };
        (state, k)
    }
}

impl PlannedMotion for Trajectory {
    fn duration(&self) -> f64 {
        self.duration
    }

    fn state_at(&self, t: f64) -> MotionState {
        self.state_and_segment(t).0
    }

    /// The segment boundaries and, within a segment, the starts of its scaling's phases (where
    /// `s̈` may jump: every grid interval of a time-optimal scaling).
    fn breakpoints(&self) -> Vec<f64> {
        let mut out = Vec::new();
        for (start, sc) in self.starts.iter().zip(&self.scalings) {
            out.push(*start);
            if let TimeScaling::Phases { phases, .. } = sc {
                out.extend(phases.iter().map(|p| start + p.t0));
            }
        }
        out.push(self.duration);
        out.sort_by(f64::total_cmp);
        out.dedup();
        out
    }
}

/// Where a time-optimal plan found no timing.
#[derive(Debug, Clone, PartialEq)]
pub struct Infeasibility {
    /// Segment (0-based).
    pub segment: usize,
    /// Path parameter within it.
    pub s: f64,
    /// The pose there.
    pub pose: Pose,
    /// Why, in words (names the pose).
    pub reason: String,
}

/// What [`plan`] gives.
#[derive(Debug, Clone, PartialEq)]
pub enum Plan {
    /// A timed trajectory (with the time-optimal planner's report, for that profile).
    Timed(Trajectory, Option<TimeOptimalReport>),
    /// No timing exists (time-optimal only: a pose cannot be held, or the limits admit no motion).
    Infeasible(Infeasibility),
}

/// Times `path` with `profile` for `robot` (its tension limits, body and gravity).
///
/// Errors are for bad input: a wrong number of durations, a non-positive duration or limit, a
/// segment that moves (or turns) without a speed limit for it. A path the time-optimal planner
/// cannot time is [`Plan::Infeasible`], not an error.
pub fn plan(robot: &Robot, path: &Path, profile: &Profile) -> Result<Plan> {
    let segs = path.segments();
    let scalings = match profile {
        Profile::Quintic { durations } => {
            let lines = path.poses().len() - 1;
            let ds: Vec<f64> = match durations.len() {
                1 => vec![durations[0]; segs.len()],
                n if n == segs.len() => durations.clone(),
                // One per via: a segment through pass-through vias takes the sum of its lines'.
                n if n == lines => path
                    .stop_indices()
                    .windows(2)
                    .map(|w| durations[w[0]..w[1]].iter().sum())
                    .collect(),
                n => {
                    return Err(Error::WrongCount {
                        what: "segment durations".into(),
                        expected: segs.len(),
                        got: n,
                    })
                }
            };
            if let Some(d) = ds.iter().find(|d| !(d.is_finite() && **d > 0.0)) {
                return Err(Error::Invalid(format!(
                    "a segment duration must be a positive finite number of seconds, got {d}"
                )));
            }
            ds.into_iter().map(TimeScaling::quintic).collect()
        }
        Profile::Trapezoid(limits) | Profile::SCurve(limits) => {
            limits.validate()?;
            let jerk = matches!(profile, Profile::SCurve(_));
            let mut out = Vec::with_capacity(segs.len());
            for (k, seg) in segs.iter().enumerate() {
                if !seg.is_straight() {
                    return Err(Error::Invalid(format!(
                        "segment {} passes through a via (stop = false): the {} profile's limits hold on straight lines only; use time-optimal or quintic, or stop at every via",
                        k + 1,
                        profile.kind()
                    )));
                }
                let v = s_limit(k, seg, limits.speed, limits.angular_speed, "speed")?;
                let a = s_limit(k, seg, limits.accel, limits.angular_accel, "acceleration")?;
                out.push(if jerk {
                    let j = s_limit(k, seg, limits.jerk, limits.angular_jerk, "jerk")?;
                    TimeScaling::s_curve(v, a, j)
                } else {
                    TimeScaling::trapezoid(v, a)
                });
            }
            out
        }
        Profile::TimeOptimal(opts) => {
            return time_optimal::plan_path(robot, path, opts);
        }
    };
    Ok(Plan::Timed(Trajectory::new(path.clone(), scalings)?, None))
}

/// The limit in s-units of a segment: the tighter of `linear / length` and `angular / angle`,
/// over those that apply (a segment that moves needs the linear limit, one that turns the angular).
fn s_limit(
    k: usize,
    seg: &Segment,
    linear: Option<f64>,
    angular: Option<f64>,
    what: &str,
) -> Result<f64> {
    let (len, ang) = (seg.length(), seg.angle());
    let mut best = f64::INFINITY;
    if len > path::MIN_SEGMENT {
        match linear {
            Some(v) => best = best.min(v / len),
            None => {
                return Err(Error::Invalid(format!(
                "segment {} moves {len:.3} m but no {what} limit is given; set the {what} limit",
                k + 1
            )))
            }
        }
    }
    if ang > path::MIN_SEGMENT {
        match angular {
            Some(w) => best = best.min(w / ang),
            None if len > path::MIN_SEGMENT => {}
            None => {
                return Err(Error::Invalid(format!(
                    "segment {} only turns ({:.3}°) but no angular {what} limit is given; set the angular {what} limit",
                    k + 1,
                    ang.to_degrees()
                )))
            }
        }
    }
    Ok(best)
}
