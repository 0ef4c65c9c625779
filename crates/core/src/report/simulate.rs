//! The report of a simulation: what `cdpr simulate --json` prints (and `--out FILE.json`
//! writes) and Python's `Robot.simulate` returns. Built from a [`SimRun`].

use serde::Serialize;

use super::check::CheckReport;
use super::vec3;
use crate::request::simulate::SimRun;
use crate::sim::SimStatus;

/// A simulation (keys of `cdpr simulate --json`).
#[derive(Debug, Clone, Serialize)]
pub struct SimulateReport {
    /// The simulated robot's name.
    pub robot: String,
    /// lengths, tensions or computed-torque.
    pub controller: String,
    /// rk4 or semi-implicit.
    pub integrator: String,
    /// The plan's profile, `hold` for a held pose.
    pub profile: String,
    /// The plan's duration, s.
    pub plan_duration: f64,
    /// Integration step, s.
    pub dt: f64,
    /// Largest stable step (rk4) at the stiffest moment, s.
    pub stable_dt: f64,
    /// Highest natural frequency of the cables, rad/s.
    pub omega_max: f64,
    /// Simulated time asked for, s.
    pub duration: f64,
    /// The payload the plan assumes, kg.
    pub payload: f64,
    /// The payload the body carries, kg.
    pub actual_payload: f64,
    /// completed or diverged.
    pub status: String,
    /// Why it diverged.
    pub status_detail: Option<String>,
    /// When it diverged, s.
    pub diverged_at: Option<f64>,
    /// Simulated time reached, s.
    pub end_time: f64,
    /// Integration steps taken.
    pub steps: usize,
    /// Greatest distance from the plan, m.
    pub max_position_error: f64,
    /// Greatest orientation error, degrees.
    pub max_orientation_error: f64,
    /// Distance from the plan at the end, m.
    pub final_position_error: f64,
    /// Orientation error at the end, degrees.
    pub final_orientation_error: f64,
    /// From when the plan's tensions are infeasible, s.
    pub plan_infeasible_at: Option<f64>,
    /// Each time a cable went slack.
    pub slack_events: Vec<SlackReport>,
    /// Greatest tension of each cable, N.
    pub peak_tensions: Vec<f64>,
    /// Least tension of each cable, N.
    pub least_tensions: Vec<f64>,
    /// The winch limits applied (`null`: none).
    pub winch_limits: WinchLimitsReport,
    /// The greatest winch commands.
    pub winch_commands: WinchCommandsReport,
    /// What simulating the plan showed while planning it (verification only).
    pub simulation_check: Option<CheckReport>,
    /// The samples, every `sample_dt`.
    pub samples: Vec<SimulateSample>,
}

/// A cable going slack.
#[derive(Debug, Clone, Serialize)]
pub struct SlackReport {
    /// When, s.
    pub t: f64,
    /// Which cable, 1-based.
    pub cable: usize,
}

/// Winch limits (unstretched length).
#[derive(Debug, Clone, Serialize)]
pub struct WinchLimitsReport {
    /// m/s (`null`: none).
    pub max_speed: f64,
    /// m/s² (`null`: none).
    pub max_accel: f64,
}

/// The greatest winch commands of a run.
#[derive(Debug, Clone, Serialize)]
pub struct WinchCommandsReport {
    /// m/s.
    pub max_speed: f64,
    /// m/s².
    pub max_accel: f64,
    /// m/s³.
    pub max_jerk: f64,
}

/// One simulated sample.
#[derive(Debug, Clone, Serialize)]
pub struct SimulateSample {
    /// Time, s.
    pub t: f64,
    /// Platform position, m.
    pub position: [f64; 3],
    /// Platform orientation, w, x, y, z.
    pub quaternion: [f64; 4],
    /// Linear velocity, m/s.
    pub velocity: [f64; 3],
    /// Angular velocity, rad/s.
    pub angular_velocity: [f64; 3],
    /// The plan's position, m.
    pub planned_position: [f64; 3],
    /// The plan's orientation, w, x, y, z.
    pub planned_quaternion: [f64; 4],
    /// Cable lengths, m.
    pub lengths: Vec<f64>,
    /// Unstretched lengths (the winches' state), m.
    pub unstretched_lengths: Vec<f64>,
    /// Tensions, N.
    pub tensions: Vec<f64>,
    /// The plan's tensions, N.
    pub planned_tensions: Vec<f64>,
}

impl SimulateReport {
    /// The report of `run`, every sample in it.
    pub fn new(run: &SimRun) -> Self {
        let mut doc = Self::head(run);
        doc.samples = (0..run.result.samples.len())
            .filter_map(|k| Self::sample(run, k))
            .collect();
        doc
    }

    /// How many samples `run` has.
    pub fn sample_count(run: &SimRun) -> usize {
        run.result.samples.len()
    }

    /// Sample `k` of `run` as the document holds it (None past the end).
    pub fn sample(run: &SimRun, k: usize) -> Option<SimulateSample> {
        let s = run.result.samples.get(k)?;
        let pose = s.state.pose();
        Some(SimulateSample {
            t: s.t,
            position: vec3(&pose.position),
            quaternion: pose.quaternion_wxyz(),
            velocity: vec3(&s.state.velocity),
            angular_velocity: vec3(&s.state.angular_velocity),
            planned_position: vec3(&s.planned_position),
            planned_quaternion: s.planned_quaternion,
            lengths: s.lengths.clone(),
            unstretched_lengths: s.unstretched_lengths.clone(),
            tensions: s.tensions.clone(),
            planned_tensions: s.planned_tensions.clone(),
        })
    }

    /// The report of `run` without its samples (`samples` empty).
    pub fn head(run: &SimRun) -> Self {
        let (d, r) = (&run.settings, &run.result);
        let (status_detail, diverged_at) = match &r.status {
            SimStatus::Completed => (None, None),
            SimStatus::Diverged { t, reason } => (Some(reason.clone()), Some(*t)),
        };
        Self {
            robot: d.robot.clone(),
            controller: d.controller.to_string(),
            integrator: d.integrator.name().to_string(),
            profile: d.profile.to_string(),
            plan_duration: d.plan_duration,
            dt: d.dt,
            stable_dt: d.stable_dt,
            omega_max: d.omega_max,
            duration: d.duration,
            payload: d.planned_payload,
            actual_payload: d.actual_payload,
            status: r.status.kind().to_string(),
            status_detail,
            diverged_at,
            end_time: r.end_time,
            steps: r.steps,
            max_position_error: r.max_position_error,
            max_orientation_error: r.max_orientation_error.to_degrees(),
            final_position_error: r.final_position_error,
            final_orientation_error: r.final_orientation_error.to_degrees(),
            plan_infeasible_at: r.plan_infeasible_at,
            slack_events: r
                .slack_events
                .iter()
                .map(|e| SlackReport {
                    t: e.t,
                    cable: e.cable,
                })
                .collect(),
            peak_tensions: r.peak_tensions.clone(),
            least_tensions: r.least_tensions.clone(),
            winch_limits: WinchLimitsReport {
                max_speed: d.winch.max_speed,
                max_accel: d.winch.max_accel,
            },
            winch_commands: WinchCommandsReport {
                max_speed: r.commands.max_speed,
                max_accel: r.commands.max_accel,
                max_jerk: r.commands.max_jerk,
            },
            simulation_check: d.check.clone(),
            samples: Vec::new(),
        }
    }
}
