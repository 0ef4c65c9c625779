//! Plan and sample a trajectory from user settings: what `cdpr trajectory` and Python's
//! `Robot.trajectory` compute, in one place.
//!
//! [`compute`] lays the [`TrajectoryRequest`] over its task file ([`super::plan::settings`]),
//! loads the robot, plans the path (verified by simulation when asked: [`crate::executable`]) and
//! samples it. A path the limits cannot serve is not an error: the run says where it fails
//! ([`TrajectoryRun::infeasible`]); [`crate::report::TrajectoryReport`] is its document.
//!
//! `elastic` cables add each sample's unstretched lengths `L0 = l / (1 + τ/EA)`; `catenary` is
//! refused: the sagging statics is the equilibrium of cables hanging still under their own
//! weight, and along a motion each cable's own mass accelerates with it, so a catenary profile
//! under the dynamic wrench is not a model of anything.

use crate::cable::CableModel;
use crate::executable::{
    plan_verified, sim_winch_limits, task_verify_options, SimulationCheck, Verified, VerifyOptions,
};
use crate::kinematics::{ik_into, CableState};
use crate::room::sweep::{sweep_segment, Sweep};
use crate::room::{check, least_clearance, Collision, Room};
use crate::sim::DEFAULT_DAMPING_RATIO;
use crate::trajectory::{
    check_unstretched, plan, sample, Path, Plan, ProfileKind, SampleOptions, Samples, Summary,
    Task, TimeOptimalReport, Trajectory,
};
use crate::{Error, Result, Robot, TensionMethod};

use super::plan::{
    in_range, planned_path, planned_robot, settings, task_robot, Overrides, PlanSettings,
};

/// What to plan: the path settings and the command's own.
#[derive(Debug, Clone, Default)]
pub struct TrajectoryRequest {
    /// A built-in robot or a robot file (default: the task's, else seed8).
    pub robot: Option<String>,
    /// The path and its timing.
    pub plan: PlanSettings,
    /// Quintic: duration of every segment, s.
    pub duration: Option<f64>,
    /// Payload mass, kg (overrides the robot's).
    pub payload: Option<f64>,
    /// Tension method of the samples (default exact-qp).
    pub method: Option<String>,
    /// Least tension for every cable, N.
    pub tension_min: Option<f64>,
    /// Greatest tension for every cable, N (may be infinite).
    pub tension_max: Option<f64>,
    /// Sampling step, s (default 0.001).
    pub dt: Option<f64>,
    /// ideal (default) or elastic.
    pub cable_model: Option<String>,
    /// Verification: axial stiffness EA of every cable, N.
    pub stiffness: Option<f64>,
    /// Verification: cable damping ratio ζ (default 0.1).
    pub damping_ratio: Option<f64>,
    /// Obstacles files, added to the task's obstacles.
    pub obstacles: Vec<std::path::PathBuf>,
    /// Least distance kept from the obstacles, m (overrides the files' and the task's).
    pub clearance: Option<f64>,
}

/// The cable model of `a` (default ideal); `catenary` is refused with the reason.
fn trajectory_cable_model(a: &TrajectoryRequest) -> Result<CableModel> {
    let model: CableModel = a.cable_model.as_deref().unwrap_or("ideal").parse()?;
    if model == CableModel::Catenary {
        return Err(Error::Invalid(
            "--cable-model catenary: the sagging statics holds for cables hanging still, not for \
             cables accelerating along a motion; use elastic (or picture one pose with \
             `cdpr solve`/`cdpr snapshot --cable-model catenary`)"
                .into(),
        ));
    }
    Ok(model)
}

/// The sampling options of a task: its step (default 1 ms), tension method and winch limits.
pub fn sample_options(task: &Task) -> Result<SampleOptions> {
    let method: TensionMethod = task.method.as_deref().unwrap_or("exact-qp").parse()?;
    Ok(SampleOptions {
        dt: task.dt.unwrap_or(1e-3),
        method,
        winch: task.winch_limits(),
        ..SampleOptions::default()
    })
}

/// A planned and sampled trajectory.
pub struct TrajectoryRun {
    /// The robot of the plan (its payload and limits).
    pub robot: Robot,
    /// The same robot with its own payload (the limits applied): what a different payload is made
    /// from, keeping the payload's shape.
    pub base: Robot,
    /// The path.
    pub path: Path,
    /// Its profile.
    pub kind: ProfileKind,
    /// How it was sampled.
    pub opts: SampleOptions,
    /// The cable model (ideal or elastic).
    pub cable_model: CableModel,
    /// What simulating the plan showed (verification).
    pub check: Option<SimulationCheck>,
    /// The timing and samples, or why there is no timing.
    pub outcome: Outcome,
    /// The room the motion was checked in.
    pub room: Room,
    /// The first collision along the motion: when (s) and what (`None`: free, or no room).
    pub first_collision: Option<(f64, Collision)>,
    /// The least distance to an obstacle over the samples, m (`None` without obstacles).
    pub min_clearance: Option<f64>,
    /// The step of the check between the samples, s, when the samples were farther apart
    /// (`trajectory::sample::check_between`).
    pub checked_every: Option<f64>,
}

/// A plan's timing and samples, or why it has none.
// One value per run: the size of the timed variant does not matter.
#[allow(clippy::large_enum_variant)]
pub enum Outcome {
    /// Timed and sampled.
    Timed {
        /// The timed trajectory.
        traj: Trajectory,
        /// The time-optimal planner's report (time-optimal only).
        report: Option<TimeOptimalReport>,
        /// The samples.
        samples: Samples,
        /// Their summary (peaks, the first infeasible sample).
        summary: Summary,
    },
    /// No timing exists (time-optimal: a pose cannot be held).
    Untimed {
        /// Why, in words.
        reason: String,
        /// Where, m.
        position: [f64; 3],
    },
}

impl TrajectoryRun {
    /// The timed trajectory, unless time-optimal found no timing.
    pub fn trajectory(&self) -> Option<&Trajectory> {
        match &self.outcome {
            Outcome::Timed { traj, .. } => Some(traj),
            Outcome::Untimed { .. } => None,
        }
    }

    /// Why the plan cannot be followed as it is, if it cannot: no timing exists, or a sample is not
    /// feasible (tensions outside the limits, a winch limit exceeded); in words.
    pub fn infeasible(&self) -> Option<String> {
        match &self.outcome {
            Outcome::Untimed { reason, .. } => Some(format!("no feasible timing: {reason}")),
            Outcome::Timed { summary, .. } => summary
                .first_infeasible
                .as_ref()
                .map(|(_, why)| format!("not feasible: first {why}")),
        }
    }

    /// The unstretched lengths of sample `k` under the run's cable model (`None` for ideal).
    pub fn unstretched_at(&self, s: &Samples, k: usize) -> Option<Vec<f64>> {
        (self.cable_model == CableModel::Elastic).then(|| {
            crate::cable::elastic::unstretched_lengths(
                &self.robot,
                s.lengths_at(k),
                s.tensions_at(k),
            )
        })
    }
}

/// Plans and samples the trajectory of `a` (for `robot` when given, else the robot the settings
/// or the task name). Bad input is an error; a path the limits cannot serve is not (see
/// [`TrajectoryRun::infeasible`]).
pub fn compute(a: &TrajectoryRequest, robot: Option<Robot>) -> Result<TrajectoryRun> {
    compute_named(a, robot, "--duration")
}

/// [`compute`], with `duration_flag` the name of the setting that `a.duration` came from.
pub fn compute_named(
    a: &TrajectoryRequest,
    robot: Option<Robot>,
    duration_flag: &'static str,
) -> Result<TrajectoryRun> {
    let cable_model = trajectory_cable_model(a)?;
    let (task, dir) = settings(
        &a.plan,
        &Overrides {
            robot: a.robot.as_deref(),
            segment_duration: a.duration.map(|t| (duration_flag, t)),
            payload: a.payload,
            method: a.method.as_deref(),
            dt: a.dt,
        },
    )?;
    let mut base = task_robot(&task, dir.as_deref(), robot, a.tension_min, a.tension_max)?;
    let stiffness = a
        .stiffness
        .map(|t| in_range("--stiffness", t, 1.0, 1e12))
        .transpose()?;
    if let Some(ea) = stiffness {
        for c in &mut base.cables {
            c.properties.axial_stiffness = ea;
        }
    }
    let verify = task.verify_simulation == Some(true);
    if !verify {
        for (flag, given) in [
            ("--stiffness", a.stiffness.is_some()),
            ("--damping-ratio", a.damping_ratio.is_some()),
        ] {
            if given {
                return Err(Error::Invalid(format!(
                    "{flag} sets the cables of --verify-simulation; add --verify-simulation"
                )));
            }
        }
    }
    let robot = planned_robot(&base, &task)?;
    let (path, profile) = planned_path(&task, &robot)?;
    // Mesh files are relative to the task file's folder.
    let mut room = task.room_in(a.plan.task.as_deref().and_then(std::path::Path::parent))?;
    for file in &a.obstacles {
        room.merge(Room::read(file)?);
    }
    if let Some(c) = a.clearance {
        room.clearance = in_range("--clearance", c, 0.0, 10.0)?;
    }
    let opts = sample_options(&task)?;
    let mut check = None;
    let (mut first_collision, mut min_clearance, mut checked_every) = (None, None, None);
    let planned = if verify {
        let vopts = VerifyOptions {
            damping_ratio: a
                .damping_ratio
                .map(|t| in_range("--damping-ratio", t, 0.0, 10.0))
                .transpose()?
                .unwrap_or(DEFAULT_DAMPING_RATIO),
            ..task_verify_options(&task)?
        };
        let winch = sim_winch_limits(&task.winch_limits());
        match plan_verified(&robot, &path, &profile, winch, &vopts)? {
            Verified::Timed {
                trajectory,
                report,
                check: c,
                ..
            } => {
                check = Some(c);
                Plan::Timed(trajectory, report)
            }
            Verified::Infeasible(i) => Plan::Infeasible(i),
        }
    } else {
        plan(&robot, &path, &profile)?
    };
    let outcome = match planned {
        Plan::Timed(traj, report) => {
            let mut samples = sample(&robot, &traj, &opts)?;
            if cable_model == CableModel::Elastic {
                // Elastic cables: the winch limits bound what the winch drives, L0.
                check_unstretched(&mut samples, &robot, &opts.winch);
            }
            let mut summary = samples.summary(&robot, &opts.winch);
            checked_every = crate::trajectory::sample::check_between(
                &robot,
                &traj,
                &opts,
                cable_model == CableModel::Elastic,
                &mut summary,
            )?;
            if !room.is_empty() {
                let (first, least) = collisions_along(&robot, &room, &traj, &samples)?;
                min_clearance = Some(least);
                if let Some((t, c)) = &first {
                    let earlier = summary
                        .first_infeasible
                        .as_ref()
                        .is_none_or(|(t0, _)| t < t0);
                    if earlier {
                        summary.first_infeasible =
                            Some((*t, format!("collision at t = {t:.3} s: {}", c.describe())));
                    }
                    summary.feasible = false;
                }
                first_collision = first;
            }
            Outcome::Timed {
                traj,
                report,
                samples,
                summary,
            }
        }
        Plan::Infeasible(inf) => Outcome::Untimed {
            reason: inf.reason,
            position: inf.pose.position.into(),
        },
    };
    Ok(TrajectoryRun {
        robot,
        base,
        path,
        kind: profile.kind(),
        opts,
        cable_model,
        check,
        outcome,
        room,
        first_collision,
        min_clearance,
        checked_every,
    })
}

/// The first collision along a sampled motion and the least clearance over its samples: every
/// sample checked, and every segment of the path (straight or curved) swept whole (certified
/// between the samples; a hit there is dated at the first sample at or past it along the path).
fn collisions_along(
    robot: &Robot,
    room: &Room,
    traj: &Trajectory,
    samples: &Samples,
) -> Result<(Option<(f64, Collision)>, f64)> {
    let mut least = f64::INFINITY;
    let mut first: Option<(f64, Collision)> = None;
    let mut state = CableState::with_capacity(robot.n_cables());
    for (k, st) in samples.states.iter().enumerate() {
        ik_into(robot, &st.pose, &mut state)?;
        let (lower, report) = least_clearance(robot, &st.pose, &state, room, least);
        least = lower;
        if first.is_none() {
            if let Some(c) = report.and_then(|r| r.collisions.into_iter().next()) {
                first = Some((samples.times[k], c));
            }
        }
    }
    if first.is_none() {
        let path = traj.path();
        for (j, seg) in path.segments().iter().enumerate() {
            if let Sweep::Hits(f) = sweep_segment(robot, room, seg, 1e-4)? {
                let pose = seg.pose_at(f);
                ik_into(robot, &pose, &mut state)?;
                let report = check(robot, &pose, &state, room);
                // The first sample of the segment whose path parameter is at or past the hit.
                let start = traj.segment_starts()[j];
                let sc = &traj.scalings()[j];
                let t = (0..samples.len())
                    .find(|&k| samples.segments[k] == j && sc.at(samples.times[k] - start).s >= f)
                    .map_or(samples.times.last().copied().unwrap_or(0.0), |k| {
                        samples.times[k]
                    });
                if let Some(c) = report.collisions.into_iter().next() {
                    first = Some((t, c));
                }
                break;
            }
        }
    }
    Ok((first, least))
}
