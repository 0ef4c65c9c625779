//! Plan a motion among obstacles from user settings: what `cdpr plan` and Python's `Robot.plan`
//! compute.
//!
//! [`compute`] loads the robot (its limits and payload), gathers the room (the task's obstacles
//! and the obstacles files), checks the start and the goal (each must be inside the frame, free
//! and held within the tension limits: else an error naming what collides with what), plans each
//! leg between consecutive vias with [`crate::room::plan::plan_path`], joins the legs and times
//! the whole path with the time-optimal planner ([`super::trajectory::compute`]; its vias are the
//! waypoints), then measures the least clearance over the timed samples. The motion stops at
//! the legs' ends and passes through the planner's interior waypoints on blended corners
//! ([`pass_through`]: each blend as wide as the room allows, certified by the sweep); where the
//! blended path cannot be timed within the limits, every waypoint stops instead.

use std::path::PathBuf;

use super::plan::{settings, task_robot, Overrides, PlanSettings};
use super::trajectory::{compute as time_path, TrajectoryRequest, TrajectoryRun};
use crate::dynamics::PlannedMotion;
use crate::kinematics::{check_inside_frame, ik};
use crate::room::plan::{path_length, plan_path, PathPlan, PlanOptions};
use crate::room::sweep::{sweep_segment, Sweep};
use crate::room::{least_clearance, Room};
use crate::trajectory::{Pass, Path, Task, Via};
use crate::{assess, Error, Pose, Result, Robot, Scenario, TensionMethod, Verdict};

/// What to plan.
#[derive(Debug, Clone, Default)]
pub struct PlanningRequest {
    /// A built-in robot or a robot file (default: the task's, else seed8).
    pub robot: Option<String>,
    /// The start pose (with `to`; or a task's vias).
    pub from: Option<Via>,
    /// The goal pose.
    pub to: Option<Via>,
    /// The task file (its vias are the legs' ends; its settings and obstacles apply) and the
    /// time-optimal limits over it.
    pub plan: PlanSettings,
    /// Obstacles files, all added to the task's.
    pub obstacles: Vec<PathBuf>,
    /// Least distance kept from the obstacles, m (overrides the files').
    pub clearance: Option<f64>,
    /// Payload mass, kg.
    pub payload: Option<f64>,
    /// Least tension for every cable, N.
    pub tension_min: Option<f64>,
    /// Greatest tension for every cable, N.
    pub tension_max: Option<f64>,
    /// Seed of the search.
    pub seed: Option<u64>,
    /// Search time limit, s (default 10), for all the searches together.
    pub time_limit: Option<f64>,
    /// Independent searches, the shortest path kept (default 4).
    pub restarts: Option<usize>,
    /// Sampling step of the timed trajectory, s.
    pub dt: Option<f64>,
    /// Which candidate path to keep.
    pub prefer: Prefer,
}

/// A planned motion: the path (or why there is none) and its timing.
pub struct PlanningRun {
    /// The robot planned for (limits, payload).
    pub robot: Robot,
    /// The room planned in.
    pub room: Room,
    /// The task the timing used: the waypoints as vias, the obstacles, the limits (what
    /// `--out FILE.toml` writes).
    pub task: Task,
    /// The joined path of every leg.
    pub plan: PathPlan,
    /// The timed path (when one was found).
    pub trajectory: Option<TrajectoryRun>,
    /// The least distance to an obstacle over the timed samples, m.
    pub min_clearance: Option<f64>,
    /// The candidate paths timed (the shortest first), and how their timing went.
    pub candidates: Vec<Candidate>,
    /// The one kept (`--prefer`).
    pub chosen: usize,
}

/// Checks that `pose` can start or end a motion: inside the frame, free, held.
fn check_end(robot: &Robot, room: &Room, pose: &Pose, what: &str) -> Result<()> {
    check_inside_frame(robot, pose).map_err(|e| Error::Invalid(format!("{what}: {e}")))?;
    let a = assess(&Scenario {
        gravity: true,
        room: room.clone(),
        ..Scenario::new(robot.clone(), *pose)
    });
    match &a.verdict {
        Verdict::Feasible => Ok(()),
        Verdict::Collision { .. } => {
            let all: Vec<String> = a
                .collisions
                .iter()
                .flat_map(|c| c.collisions.iter().map(|x| x.describe()))
                .collect();
            Err(Error::Invalid(format!("{what}: {}", all.join("; "))))
        }
        v => Err(Error::Invalid(format!("{what} cannot be held: {v}"))),
    }
}

/// Plans the motion of `a` (for `robot` when given).
pub fn compute(a: &PlanningRequest, robot: Option<Robot>) -> Result<PlanningRun> {
    let ends =
        match (
            &a.from,
            &a.to,
            a.plan.task.is_some() || !a.plan.vias.is_empty(),
        ) {
            (Some(f), Some(t), false) => vec![f.clone(), t.clone()],
            (None, None, true) => Vec::new(),
            (Some(_), None, _) | (None, Some(_), _) => {
                return Err(Error::Invalid(
                    "give both --from and --to, or a --task".into(),
                ))
            }
            (Some(_), Some(_), true) => {
                return Err(Error::Invalid(
                    "give --from and --to, or a --task, not both".into(),
                ))
            }
            (None, None, false) => return Err(Error::Invalid(
                "say what to plan: --from X,Y,Z[,R,P,Y] --to X,Y,Z[,R,P,Y], or --task FILE.toml"
                    .into(),
            )),
        };
    let settings_in = PlanSettings {
        profile: Some("time-optimal".into()),
        ..a.plan.clone()
    };
    let (mut task, dir) = settings(
        &settings_in,
        &Overrides {
            robot: a.robot.as_deref(),
            payload: a.payload,
            dt: a.dt,
            ..Overrides::default()
        },
    )?;
    if !ends.is_empty() {
        task.vias = ends;
    }
    if task.vias.len() < 2 {
        return Err(Error::Invalid(format!(
            "a plan needs a start and a goal (the task has {} vias)",
            task.vias.len()
        )));
    }
    let base = task_robot(&task, dir.as_deref(), robot, a.tension_min, a.tension_max)?;
    let robot = super::plan::planned_robot(&base, &task)?;
    // Mesh files are relative to the task file's folder.
    let mut room = task.room_in(a.plan.task.as_deref().and_then(std::path::Path::parent))?;
    for path in &a.obstacles {
        room.merge(Room::read(path)?);
    }
    if let Some(c) = a.clearance {
        room.clearance = super::plan::in_range("--clearance", c, 0.0, 10.0)?;
    }
    let poses = task.poses()?;
    for (k, p) in poses.iter().enumerate() {
        let what = match k {
            0 => "start pose".to_string(),
            k if k + 1 == poses.len() => "goal pose".to_string(),
            k => format!("via {}", k + 1),
        };
        check_end(&robot, &room, p, &what)?;
    }
    let method: TensionMethod = task.method.as_deref().unwrap_or("exact-qp").parse()?;
    let opts = PlanOptions {
        seed: a.seed.unwrap_or(1),
        time_limit: super::plan::number_or("--time-limit", a.time_limit, 10.0, 0.01, 3600.0)?,
        method,
        restarts: match a.restarts {
            None => PlanOptions::default().restarts,
            Some(n) if (1..=64).contains(&n) => n,
            Some(n) => {
                return Err(Error::Invalid(format!(
                    "--restarts must be 1 to 64 searches, got {n}"
                )))
            }
        },
        ..PlanOptions::default()
    };
    // Each leg in turn; the legs' ends are shared.
    let mut joined = PathPlan {
        path: vec![poses[0]],
        reason: None,
        length: 0.0,
        planning_time: 0.0,
        validity_checks: 0,
        looser: vec![poses[0]],
    };
    for (k, leg) in poses.windows(2).enumerate() {
        let left = PlanOptions {
            time_limit: (opts.time_limit - joined.planning_time).max(0.0),
            seed: opts.seed.wrapping_add(k as u64),
            ..opts
        };
        let p = plan_path(&robot, &room, &leg[0], &leg[1], &left)?;
        joined.planning_time += p.planning_time;
        joined.validity_checks += p.validity_checks;
        if !p.found() {
            joined.path.clear();
            joined.looser.clear();
            joined.length = 0.0;
            joined.reason = Some(match poses.len() {
                2 => p.reason.unwrap_or_default(),
                _ => format!(
                    "leg {} (via {} to {}): {}",
                    k + 1,
                    k + 1,
                    k + 2,
                    p.reason.unwrap_or_default()
                ),
            });
            break;
        }
        joined.length += p.length;
        let looser = if p.looser.is_empty() {
            &p.path
        } else {
            &p.looser
        };
        joined.looser.extend(looser.iter().skip(1).copied());
        joined.path.extend(p.path.into_iter().skip(1));
    }
    let names: Vec<Option<String>> = task.vias.iter().map(|v| v.name.clone()).collect();
    task.profile = Some("time-optimal".into());
    task.duration = None;
    task.obstacles = room.obstacles.iter().map(|o| o.spec()).collect();
    task.clearance = (room.clearance > 0.0).then_some(room.clearance);
    if !joined.found() {
        return Ok(PlanningRun {
            robot,
            room,
            task,
            plan: joined,
            trajectory: None,
            min_clearance: None,
            candidates: Vec::new(),
            chosen: 0,
        });
    }
    // Each candidate path timed (the shortest, and the looser one from before the partial
    // shortcuts where they differ); the preferred one kept.
    let mut paths = vec![joined.path.clone()];
    if !joined.looser.is_empty() && joined.looser != joined.path {
        paths.push(joined.looser.clone());
    }
    let mut timed = Vec::with_capacity(paths.len());
    for path in &paths {
        timed.push(time_waypoints(&robot, &room, &task, path, &poses, &names)?);
    }
    let candidates: Vec<Candidate> = paths
        .iter()
        .zip(&timed)
        .map(|(path, (_, run))| Candidate {
            path_length: path_length(path),
            waypoints: path.len(),
            duration: run.trajectory().map(|t| t.duration()),
            executable: run.check.as_ref().map(|c| c.passed),
        })
        .collect();
    let chosen = a.prefer.choose(&candidates);
    let (vias, run) = timed.swap_remove(chosen);
    task.vias = vias;
    joined.path = paths.swap_remove(chosen);
    joined.length = path_length(&joined.path);
    let min_clearance = run.trajectory().map(|_| {
        let mut least = f64::INFINITY;
        if let crate::request::trajectory::Outcome::Timed { samples, .. } = &run.outcome {
            for st in &samples.states {
                if let Ok(state) = ik(&robot, &st.pose) {
                    least = least_clearance(&robot, &st.pose, &state, &room, least).0;
                }
            }
        }
        least
    });
    Ok(PlanningRun {
        robot,
        room,
        task,
        plan: joined,
        trajectory: Some(run),
        min_clearance,
        candidates,
        chosen,
    })
}

/// Times `path` (its waypoints as the vias of a time-optimal plan with `task`'s limits; the legs'
/// `ends` rest and keep their `names`, the planner's waypoints pass through on blended corners):
/// the vias and the timing. Where the blended path fails (no timing within the limits, or,
/// verified, none the robot can follow), every waypoint rests instead, kept where it does better.
fn time_waypoints(
    robot: &Robot,
    room: &Room,
    task: &Task,
    path: &[Pose],
    ends: &[Pose],
    names: &[Option<String>],
) -> Result<(Vec<Via>, TrajectoryRun)> {
    let end_of = |p: &Pose| {
        ends.iter()
            .position(|e| (e.position - p.position).norm() < 1e-12)
    };
    let stops: Vec<Via> = path
        .iter()
        .map(|p| Via {
            name: end_of(p).and_then(|k| names[k].clone()),
            position: p.position.into(),
            rpy: p.rpy_deg(),
            duration: None,
            stop: None,
            blend: None,
        })
        .collect();
    let is_end: Vec<bool> = path.iter().map(|p| end_of(p).is_some()).collect();
    let mut vias = stops.clone();
    pass_through(robot, room, &mut vias, &is_end)?;
    let mut request = TrajectoryRequest {
        plan: PlanSettings {
            vias: vias.clone(),
            profile: Some("time-optimal".into()),
            max_speed: task.max_speed,
            max_accel: task.max_accel,
            max_angular_speed: task.max_angular_speed,
            max_angular_accel: task.max_angular_accel,
            cable_speed_max: task.cable_speed_max,
            cable_accel_max: task.cable_accel_max,
            grid: task.grid,
            verify_simulation: task.verify_simulation == Some(true),
            max_tracking_error: task.max_tracking_error,
            cable_jerk_max: task.cable_jerk_max,
            tension_rate_max: task.tension_rate_max,
            ..PlanSettings::default()
        },
        method: task.method.clone(),
        dt: task.dt,
        ..TrajectoryRequest::default()
    };
    let run = time_path(&request, Some(robot.clone()))?;
    if !fails(&run) || vias == stops {
        return Ok((vias, run));
    }
    // The blended corners ask more than the limits (or the elastic cables) give somewhere.
    request.plan.vias = stops.clone();
    let resting = time_path(&request, Some(robot.clone()))?;
    Ok(if !fails(&resting) || run.trajectory().is_none() {
        (stops, resting)
    } else {
        (vias, run)
    })
}

/// Whether a timing fails: none within the limits, or (verified) none the robot can follow.
fn fails(r: &TrajectoryRun) -> bool {
    r.trajectory().is_none() || r.check.as_ref().is_some_and(|c| !c.passed)
}

/// One candidate path and how its timing went.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Candidate {
    /// Length of its positions, m.
    pub path_length: f64,
    /// Its waypoints, the ends included.
    pub waypoints: usize,
    /// Its timed duration, s (`None`: no timing within the limits).
    pub duration: Option<f64>,
    /// Whether its timing passed the simulation check (`None`: not verified).
    pub executable: Option<bool>,
}

/// Which candidate path a plan keeps.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Prefer {
    /// The one whose timing (verified, when asked) is the shortest (default).
    #[default]
    Fastest,
    /// The shortest path, however long its motion takes.
    Shortest,
}

impl std::str::FromStr for Prefer {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "fastest" => Ok(Prefer::Fastest),
            "shortest" => Ok(Prefer::Shortest),
            _ => Err(Error::Invalid(format!(
                "--prefer: '{s}' is neither fastest nor shortest"
            ))),
        }
    }
}

impl Prefer {
    /// The index of the candidate kept: the first (shortest) one unless another has a timing
    /// that succeeds and is faster (fastest), or a timing where the first has none.
    pub fn choose(self, candidates: &[Candidate]) -> usize {
        let ok = |c: &Candidate| c.duration.is_some() && c.executable != Some(false);
        let mut best = 0;
        for (k, c) in candidates.iter().enumerate().skip(1) {
            let b = &candidates[best];
            let better = match self {
                Prefer::Shortest => !ok(b) && ok(c),
                Prefer::Fastest => {
                    ok(c)
                        && (!ok(b)
                            || c.duration.unwrap_or(f64::INFINITY)
                                < b.duration.unwrap_or(f64::INFINITY))
                }
            };
            if better {
                best = k;
            }
        }
        best
    }
}

/// Marks the interior waypoints of a planned path (those not `ends`) as passed through and fits
/// each corner's blend so that the curved path stays free in `room`: each starts at half of the
/// shorter adjacent line, and while a segment's certified sweep hits, the blend of the corner
/// nearest the hit is halved; below 1 cm that waypoint stops. The straight lines between the
/// waypoints are the planner's (certified free), so only the curves can hit.
pub fn pass_through(robot: &Robot, room: &Room, vias: &mut [Via], ends: &[bool]) -> Result<()> {
    let poses: Vec<Pose> = vias
        .iter()
        .map(|v| Pose::from_rpy_deg(v.position, v.rpy))
        .collect::<Result<_>>()?;
    let n = poses.len();
    // The curves are swept as the planner sweeps its moves: with the clearance grown by the
    // sweep's resolution, so that no sample of the timed motion comes closer than the clearance.
    let margin = crate::room::plan::SWEEP_MARGIN;
    let swept = Room {
        obstacles: room.obstacles.clone(),
        clearance: room.clearance + margin,
    };
    let dist = |a: usize, b: usize| (poses[a].position - poses[b].position).norm();
    let mut blend: Vec<Option<f64>> = (0..n)
        .map(|k| {
            (k > 0 && k + 1 < n && !ends.get(k).copied().unwrap_or(true))
                .then(|| 0.5 * dist(k - 1, k).min(dist(k, k + 1)))
                .filter(|d| *d >= 0.01)
        })
        .collect();
    let mut clear = false;
    for _ in 0..(8 * n).max(16) {
        let passes: Vec<Pass> = blend
            .iter()
            .map(|b| match b {
                Some(d) => Pass::Through { blend: Some(*d) },
                None => Pass::Stop,
            })
            .collect();
        let path = Path::with_passes(poses.clone(), passes)?;
        let mut hit = None;
        for (j, seg) in path.segments().iter().enumerate() {
            if seg.is_straight() {
                continue;
            }
            if let Sweep::Hits(f) = sweep_segment(robot, &swept, seg, margin)? {
                hit = Some((j, seg.pose_at(f)));
                break;
            }
        }
        let Some((j, at)) = hit else {
            clear = true;
            break;
        };
        let (a, b) = (path.stop_indices()[j], path.stop_indices()[j + 1]);
        let nearest = (a + 1..b).filter(|&k| blend[k].is_some()).min_by(|&x, &y| {
            let d = |k: usize| (poses[k].position - at.position).norm();
            d(x).total_cmp(&d(y))
        });
        let Some(k) = nearest else { break };
        blend[k] = blend[k].map(|d| 0.5 * d).filter(|d| *d >= 0.01);
    }
    if !clear {
        blend.fill(None);
    }
    for (v, b) in vias.iter_mut().zip(&blend) {
        (v.stop, v.blend) = match b {
            Some(d) => (Some(false), Some(*d)),
            None => (None, None),
        };
    }
    Ok(())
}

/// A collision-free route through `vias` in `room` (each leg planned with the default
/// [`PlanOptions`], seed 1, 10 s): the vias with the planner's waypoints between them, passed
/// through on blended corners when `blend` ([`pass_through`]), else stops. The viewer's *Plan
/// around obstacles*. Err: a via that cannot be read, or a leg without a path (its reason).
pub fn route(robot: &Robot, room: &Room, vias: &[Via], blend: bool) -> Result<Vec<Via>> {
    let poses: Vec<Pose> = vias
        .iter()
        .map(|v| Pose::from_rpy_deg(v.position, v.rpy))
        .collect::<Result<_>>()?;
    let (Some(first), true) = (vias.first(), vias.len() >= 2) else {
        return Err(Error::Invalid("add two or more waypoints first".into()));
    };
    let mut out = vec![first.clone()];
    let mut ends = vec![true];
    for (k, leg) in poses.windows(2).enumerate() {
        let p = plan_path(robot, room, &leg[0], &leg[1], &PlanOptions::default())?;
        if !p.found() {
            return Err(Error::Invalid(format!(
                "waypoint {} to {}: {}",
                k + 1,
                k + 2,
                p.reason.unwrap_or_default()
            )));
        }
        let inner = p.path.len().saturating_sub(2);
        for q in p.path.iter().skip(1).take(inner) {
            out.push(Via::at(q));
            ends.push(false);
        }
        out.push(vias[k + 1].clone());
        ends.push(true);
    }
    if blend {
        pass_through(robot, room, &mut out, &ends)?;
    }
    Ok(out)
}
