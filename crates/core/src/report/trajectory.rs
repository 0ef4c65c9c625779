//! The report of a planned and sampled trajectory: what `cdpr trajectory --json` prints (and
//! `--out FILE.json` writes) and Python's `Robot.trajectory` returns.
//!
//! Built from a [`TrajectoryRun`]; a run without a timing (time-optimal could not hold a pose)
//! has no duration, no samples and says where it failed (`infeasible_position`).

use serde::Serialize;

use super::check::CheckReport;
use super::vec3;
use crate::request::trajectory::{Outcome, TrajectoryRun};
use crate::room::Collision;
use crate::PlannedMotion;

/// A trajectory (keys of `cdpr trajectory --json`).
#[derive(Debug, Clone, Serialize)]
pub struct TrajectoryReport {
    /// The robot's name.
    pub robot: String,
    /// quintic, trapezoid, s-curve or time-optimal.
    pub profile: String,
    /// The tension method of the samples.
    pub method: String,
    /// The payload the plan carries, kg.
    pub payload_mass: f64,
    /// The sampling step, s.
    pub dt: f64,
    /// ideal or elastic.
    pub cable_model: String,
    /// The whole duration, s (`null` without a timing).
    pub duration: Option<f64>,
    /// The segments between vias, in order.
    pub segments: Vec<SegmentReport>,
    /// Whether every sample is within the tension and winch limits (and the motion between them,
    /// see `checked_every`).
    pub feasible: bool,
    /// The step of the check between the samples, s, when they were farther apart than it (1 ms
    /// or a hundredth of the shortest segment); `null` when the samples themselves were dense
    /// enough.
    pub checked_every: Option<f64>,
    /// Time of the first infeasible sample, s.
    pub first_infeasible_time: Option<f64>,
    /// Why it is infeasible, in words.
    pub infeasible_reason: Option<String>,
    /// Where a time-optimal plan found a pose that cannot be held, m (only then).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub infeasible_position: Option<[f64; 3]>,
    /// Greatest tension of each cable over the samples, N.
    pub peak_tensions: Vec<f64>,
    /// Least margin to a tension limit over the samples, N.
    pub min_margin: Option<f64>,
    /// Greatest |dl/dt| of each cable, m/s.
    pub max_cable_speeds: Vec<f64>,
    /// What simulating the plan showed (verification only).
    pub simulation_check: Option<CheckReport>,
    /// The time-optimal planner's report (time-optimal only).
    pub time_optimal: Option<TimeOptimalSummary>,
    /// The first collision with the room's obstacles along the motion (only with obstacles;
    /// `null` when free): when, and what hits what.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub first_collision: Option<Option<CollisionAt>>,
    /// The least distance to an obstacle over the samples, m (only with obstacles).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub min_clearance: Option<f64>,
    /// Every sample, every `dt`.
    pub samples: Vec<TrajectorySample>,
}

/// A collision at a time of a motion.
#[derive(Debug, Clone, Serialize)]
pub struct CollisionAt {
    /// When, s.
    pub t: f64,
    /// What hits what.
    #[serde(flatten)]
    pub collision: Collision,
}

/// One segment of the path.
#[derive(Debug, Clone, Serialize)]
pub struct SegmentReport {
    /// Start position, m.
    pub from: [f64; 3],
    /// End position, m.
    pub to: [f64; 3],
    /// Start orientation, roll, pitch, yaw, degrees.
    pub from_rpy_deg: [f64; 3],
    /// End orientation, degrees.
    pub to_rpy_deg: [f64; 3],
    /// When it starts, s.
    pub start: Option<f64>,
    /// How long it takes, s.
    pub duration: Option<f64>,
    /// The vias (1-based) it passes through on blended corners without stopping (`stop = false`);
    /// empty for a straight segment.
    pub through_vias: Vec<usize>,
}

/// How the time-optimal planner ended.
#[derive(Debug, Clone, Serialize)]
pub struct TimeOptimalSummary {
    /// Grid intervals per segment.
    pub grid: usize,
    /// The tension margin it kept, N.
    pub margin: f64,
    /// Rounds of tightening taken.
    pub rounds: usize,
    /// Whether the motion was checked feasible between grid points.
    pub verified: bool,
    /// Whether a numerical cap bounded the motion (no tension or winch limit did).
    pub capped: bool,
}

/// One sample of a trajectory.
#[derive(Debug, Clone, Serialize)]
pub struct TrajectorySample {
    /// Time, s.
    pub t: f64,
    /// Platform position, m.
    pub position: [f64; 3],
    /// Platform orientation, w, x, y, z.
    pub quaternion: [f64; 4],
    /// Linear velocity, m/s, world.
    pub velocity: [f64; 3],
    /// Angular velocity, rad/s, world.
    pub angular_velocity: [f64; 3],
    /// Linear acceleration, m/s².
    pub acceleration: [f64; 3],
    /// Angular acceleration, rad/s².
    pub angular_acceleration: [f64; 3],
    /// Cable lengths, m.
    pub lengths: Vec<f64>,
    /// Cable speeds dl/dt, m/s.
    pub cable_speeds: Vec<f64>,
    /// Cable accelerations, m/s².
    pub cable_accelerations: Vec<f64>,
    /// The wrench the cables hold (weight and inertia), N, N·m.
    pub wrench: [f64; 6],
    /// Tensions, N.
    pub tensions: Vec<f64>,
    /// feasible, or why not.
    pub status: String,
    /// Unstretched lengths, m (elastic cables only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub unstretched_lengths: Option<Vec<f64>>,
}

impl TrajectoryReport {
    /// The report of `r`, every sample in it.
    pub fn new(r: &TrajectoryRun) -> Self {
        let mut doc = Self::head(r);
        doc.samples = (0..Self::sample_count(r))
            .filter_map(|k| Self::sample(r, k))
            .collect();
        doc
    }

    /// How many samples `r` has.
    pub fn sample_count(r: &TrajectoryRun) -> usize {
        match &r.outcome {
            Outcome::Timed { samples, .. } => samples.len(),
            Outcome::Untimed { .. } => 0,
        }
    }

    /// Sample `k` of `r` as the document holds it (None past the end): what a writer streams
    /// without holding the whole document.
    pub fn sample(r: &TrajectoryRun, k: usize) -> Option<TrajectorySample> {
        let Outcome::Timed { samples, .. } = &r.outcome else {
            return None;
        };
        if k >= samples.len() {
            return None;
        }
        let st = &samples.states[k];
        Some(TrajectorySample {
            t: samples.times[k],
            position: vec3(&st.pose.position),
            quaternion: st.pose.quaternion_wxyz(),
            velocity: vec3(&st.velocity),
            angular_velocity: vec3(&st.angular_velocity),
            acceleration: vec3(&st.acceleration),
            angular_acceleration: vec3(&st.angular_acceleration),
            lengths: samples.lengths_at(k).to_vec(),
            cable_speeds: samples.cable_speeds_at(k).to_vec(),
            cable_accelerations: samples.cable_accels_at(k).to_vec(),
            wrench: samples.wrenches[k].to_array(),
            tensions: samples.tensions_at(k).to_vec(),
            status: samples.status[k].kind().to_string(),
            unstretched_lengths: r.unstretched_at(samples, k),
        })
    }

    /// The report of `r` without its samples (`samples` empty).
    pub fn head(r: &TrajectoryRun) -> Self {
        let segment = |k: usize, start: Option<f64>, duration: Option<f64>| {
            let s = &r.path.segments()[k];
            let stops = r.path.stop_indices();
            SegmentReport {
                through_vias: (stops[k] + 2..stops[k + 1] + 1).collect(),
                from: vec3(&s.from.position),
                to: vec3(&s.to.position),
                from_rpy_deg: s.from.rpy_deg(),
                to_rpy_deg: s.to.rpy_deg(),
                start,
                duration,
            }
        };
        let mut doc = Self {
            robot: r.robot.name.clone(),
            profile: r.kind.name().to_string(),
            method: r.opts.method.name().to_string(),
            payload_mass: r.robot.payload_mass,
            dt: r.opts.dt,
            cable_model: r.cable_model.name().to_string(),
            duration: None,
            segments: Vec::new(),
            feasible: false,
            checked_every: r.checked_every,
            first_infeasible_time: None,
            infeasible_reason: None,
            infeasible_position: None,
            peak_tensions: Vec::new(),
            min_margin: None,
            max_cable_speeds: Vec::new(),
            simulation_check: None,
            time_optimal: None,
            first_collision: (!r.room.is_empty()).then(|| {
                r.first_collision.as_ref().map(|(t, c)| CollisionAt {
                    t: *t,
                    collision: c.clone(),
                })
            }),
            min_clearance: r.min_clearance,
            samples: Vec::new(),
        };
        match &r.outcome {
            Outcome::Timed {
                traj,
                report,
                samples: _,
                summary,
            } => {
                let starts = traj.segment_starts();
                let durs = traj.segment_durations();
                doc.duration = Some(traj.duration());
                doc.segments = (0..durs.len())
                    .map(|k| segment(k, Some(starts[k]), Some(durs[k])))
                    .collect();
                doc.feasible = summary.feasible;
                doc.first_infeasible_time = summary.first_infeasible.as_ref().map(|(t, _)| *t);
                doc.infeasible_reason = summary.first_infeasible.as_ref().map(|(_, w)| w.clone());
                doc.peak_tensions = summary.peak_tensions.clone();
                doc.min_margin = Some(summary.min_margin);
                doc.max_cable_speeds = summary.max_cable_speeds.clone();
                doc.simulation_check = r.check.clone();
                doc.time_optimal = report.map(|t| TimeOptimalSummary {
                    grid: t.grid,
                    margin: t.margin,
                    rounds: t.rounds,
                    verified: t.verified,
                    capped: t.capped,
                });
            }
            Outcome::Untimed { reason, position } => {
                doc.segments = (0..r.path.segments().len())
                    .map(|k| segment(k, None, None))
                    .collect();
                doc.infeasible_reason = Some(reason.clone());
                doc.infeasible_position = Some(*position);
            }
        }
        doc
    }
}
