//! The viewer's workspace toggle and its "tensions along a line" plot.
//!
//! **Workspace.** [`WorkspaceView::start`] computes the wrench-feasible workspace of the current
//! robot at the current orientation under the current load (payload weight when gravity is on,
//! plus the panel's force and moment) on a grid of the chosen resolution over the frame's box. The
//! core's [`explore`] runs on rayon inside a `std::thread`; it reports the points done through an
//! `Arc<AtomicUsize>` and stops when the `Arc<AtomicBool>` cancel flag is set (the sink returns an
//! error). The UI polls the thread's channel once a frame ([`WorkspaceView::poll`]) and never
//! waits. The feasible points are drawn into the 3D scene as small spheres coloured by capacity
//! margin ([`margin_color`], the colours of `cdpr workspace --png`), optionally only those in one
//! grid layer (the slice), and at most [`MAX_DRAWN_POINTS`] of them (evenly subsampled) so a CPU
//! rasteriser stays interactive. The result remembers what it was computed for
//! ([`WorkspaceKey`]) and is marked stale when the robot, orientation or load change.
//!
//! **Sweep.** [`SweepView`] holds every cable's tension along a line through the current pose
//! (core [`sweep`] over the frame's extent along x, y or z), recomputed only while its panel
//! section is open and only when the pose, load, robot or axis changed.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc::{self, Receiver, TryRecvError};
use std::sync::Arc;

use glam::Vec3;
use nalgebra::Vector3;

use crate::core::workspace::margin_scale;
use crate::core::workspace::{
    explore, sweep, FeasibilityMethod, SweepSample, WorkspaceGrid, WorkspaceOptions,
    WorkspaceSummary, WorkspaceWrench,
};
use crate::core::{Robot, Wrench};
use crate::palette::margin_color;
use crate::render::scene::SceneSphere;

use super::state::{Inputs, ViewerState};

/// Most workspace points drawn at once (more are subsampled evenly). Each sphere costs about
/// 60 µs of a lavapipe frame (900×700: 40 ms bare, 260 ms with 4000, 740 ms with 11 700), so the
/// cap keeps a CPU-rendered view near 5 frames/s; a slice (at most 64² points) is rarely capped.
pub const MAX_DRAWN_POINTS: usize = 3_000;
/// Grid resolutions the panel offers, points per axis.
pub const RESOLUTION_RANGE: std::ops::RangeInclusive<usize> = 4..=64;
/// The default resolution.
pub const DEFAULT_RESOLUTION: usize = 24;
/// Points per chunk handed to the sink (how often the cancel flag is looked at).
const CHUNK: usize = 2048;
/// Samples of a sweep.
pub const SWEEP_SAMPLES: usize = 41;

/// What a workspace result depends on: the robot (as loaded, and its generation), the limits and
/// payload applied to it, the load, the orientation and the resolution. The position does not
/// matter.
#[derive(Debug, Clone, PartialEq)]
pub struct WorkspaceKey {
    /// [`ViewerState::robot_generation`] at the time.
    pub robot_generation: u64,
    /// The limits override.
    pub limits: super::state::LimitsInput,
    /// The load.
    pub wrench: super::state::WrenchInput,
    /// Roll, pitch, yaw, degrees.
    pub rpy_deg: [f64; 3],
    /// Points per axis.
    pub resolution: usize,
}

impl WorkspaceKey {
    /// The key of `s`'s current inputs at `resolution`.
    pub fn of(s: &ViewerState, resolution: usize) -> Self {
        Self {
            robot_generation: s.robot_generation,
            limits: s.inputs.limits,
            wrench: s.inputs.wrench,
            rpy_deg: s.inputs.pose.rpy_deg,
            resolution,
        }
    }
}

/// The wrench of the panel's load as the workspace sees it: the extra force and moment, plus the
/// weight of platform and payload (at each pose) when gravity is on.
pub fn workspace_wrench(inputs: &Inputs) -> WorkspaceWrench {
    let w = &inputs.wrench;
    let extra = Wrench {
        force: Vector3::from(w.force),
        moment: Vector3::from(w.moment),
    };
    if w.gravity {
        WorkspaceWrench::FixedPlusWeight(extra)
    } else {
        WorkspaceWrench::Fixed(extra)
    }
}

/// The robot (limits and payload applied), grid and options of a workspace run for `s` at
/// `resolution`; feasibility and margin only, the exact solver.
pub fn workspace_request(
    s: &ViewerState,
    resolution: usize,
) -> Result<(Robot, WorkspaceGrid, WorkspaceOptions), String> {
    let pose = s.inputs.pose.to_pose().map_err(|e| e.to_string())?;
    let robot = s.robot.clone();
    let grid = WorkspaceGrid::with_resolution(&robot, resolution).map_err(|e| e.to_string())?;
    let options = WorkspaceOptions {
        orientations: vec![pose.rotation],
        wrench: workspace_wrench(&s.inputs),
        method: FeasibilityMethod::Exact,
        margin: true,
        closure: false,
        interference: false,
        cable_diameter: 0.01,
    };
    Ok((robot, grid, options))
}

/// One feasible grid point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FeasiblePoint {
    /// Position, world, m.
    pub position: [f64; 3],
    /// Capacity margin, N (finite).
    pub margin: f64,
}

/// A finished workspace run.
#[derive(Debug, Clone)]
pub struct WorkspaceResult {
    /// What it was computed for.
    pub key: WorkspaceKey,
    /// The grid.
    pub grid: WorkspaceGrid,
    /// The core's totals.
    pub summary: WorkspaceSummary,
    /// The feasible points, in grid order.
    pub points: Vec<FeasiblePoint>,
    /// Least and greatest margin of the feasible points, N (`None` when there are none).
    pub margin_range: Option<(f64, f64)>,
    /// The margin drawn brightest, N.
    pub margin_scale: f64,
}

/// Where the workspace computation stands.
#[derive(Debug, Clone, PartialEq)]
pub enum JobStatus {
    /// Nothing asked yet.
    Idle,
    /// Running: points done of the total.
    Running {
        /// Points done.
        done: usize,
        /// Points in the grid.
        total: usize,
        /// Cancel was pressed; waiting for the thread to stop.
        cancelling: bool,
    },
    /// The last run was cancelled (no result from it).
    Cancelled,
    /// The last run finished.
    Done,
    /// The last run could not start or failed; why.
    Failed(String),
}

enum JobMessage {
    Done(Box<WorkspaceResult>),
    Cancelled,
}

struct Job {
    key: WorkspaceKey,
    total: usize,
    progress: Arc<AtomicUsize>,
    cancel: Arc<AtomicBool>,
    rx: Receiver<JobMessage>,
}

/// Which points to draw: all, or one grid layer across an axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Slice {
    /// Draw only one layer.
    pub enabled: bool,
    /// Across which axis: 0 = x, 1 = y, 2 = z.
    pub axis: usize,
    /// The coordinate along that axis, m.
    pub value: f64,
}

/// The workspace toggle's state.
pub struct WorkspaceView {
    /// Show the points in the 3D view.
    pub show: bool,
    /// Points per axis of the next run.
    pub resolution: usize,
    /// The slice.
    pub slice: Slice,
    /// Where the computation stands.
    pub status: JobStatus,
    /// The last finished result (kept while a new one runs).
    pub result: Option<WorkspaceResult>,
    job: Option<Job>,
    /// The spheres to draw (slice and cap applied); rebuilt when `drawn_for` changes.
    drawn: Vec<SceneSphere>,
    /// How many points the slice keeps (before the cap).
    kept: usize,
    drawn_for: Option<(u64, bool, Slice)>,
    /// Bumped whenever `result` changes.
    result_generation: u64,
    /// Bumped whenever `drawn` changes (what the scene holds is compared against it).
    pub drawn_generation: u64,
}

impl Default for WorkspaceView {
    fn default() -> Self {
        Self {
            show: false,
            resolution: DEFAULT_RESOLUTION,
            slice: Slice {
                enabled: false,
                axis: 2,
                value: f64::NAN,
            },
            status: JobStatus::Idle,
            result: None,
            job: None,
            drawn: Vec::new(),
            kept: 0,
            drawn_for: None,
            result_generation: 0,
            drawn_generation: 1,
        }
    }
}

impl WorkspaceView {
    /// True while a run is in progress.
    pub fn is_running(&self) -> bool {
        self.job.is_some()
    }

    /// Starts a run for `s`'s current inputs at `self.resolution` (cancelling one in progress).
    pub fn start(s: &mut ViewerState) {
        s.workspace.cancel();
        s.workspace.job = None;
        let resolution = s
            .workspace
            .resolution
            .clamp(*RESOLUTION_RANGE.start(), *RESOLUTION_RANGE.end());
        s.workspace.resolution = resolution;
        let key = WorkspaceKey::of(s, resolution);
        let (robot, grid, options) = match workspace_request(s, resolution) {
            Ok(r) => r,
            Err(e) => {
                s.workspace.status = JobStatus::Failed(e);
                return;
            }
        };
        let total = grid.len();
        let progress = Arc::new(AtomicUsize::new(0));
        let cancel = Arc::new(AtomicBool::new(false));
        let (tx, rx) = mpsc::channel();
        let job_key = key.clone();
        let (p, c) = (progress.clone(), cancel.clone());
        let spawned = std::thread::Builder::new()
            .name("cdpr-workspace".into())
            .spawn(move || {
                let message = run_job(&robot, &grid, &options, job_key, &p, &c);
                // The viewer may have gone or started another run: nobody to tell.
                let _ = tx.send(message);
            });
        match spawned {
            Ok(_) => {
                s.workspace.job = Some(Job {
                    key,
                    total,
                    progress,
                    cancel,
                    rx,
                });
                s.workspace.status = JobStatus::Running {
                    done: 0,
                    total,
                    cancelling: false,
                };
            }
            Err(e) => {
                s.workspace.status = JobStatus::Failed(format!("cannot start a thread: {e}"));
            }
        }
    }

    /// Asks the run in progress to stop (it reports back through [`WorkspaceView::poll`]).
    pub fn cancel(&mut self) {
        if let Some(job) = &self.job {
            job.cancel.store(true, Ordering::Relaxed);
            if let JobStatus::Running { cancelling, .. } = &mut self.status {
                *cancelling = true;
            }
        }
    }

    /// Takes the run's answer if it has come, else updates the progress. Never blocks.
    pub fn poll(&mut self) {
        let Some(job) = &self.job else {
            return;
        };
        match job.rx.try_recv() {
            Ok(JobMessage::Done(result)) => {
                self.result = Some(*result);
                self.result_generation += 1;
                self.status = JobStatus::Done;
                self.job = None;
            }
            Ok(JobMessage::Cancelled) => {
                self.status = JobStatus::Cancelled;
                self.job = None;
            }
            Err(TryRecvError::Empty) => {
                let cancelling = job.cancel.load(Ordering::Relaxed);
                self.status = JobStatus::Running {
                    done: job.progress.load(Ordering::Relaxed).min(job.total),
                    total: job.total,
                    cancelling,
                };
            }
            Err(TryRecvError::Disconnected) => {
                self.status = JobStatus::Failed("the workspace thread stopped unexpectedly".into());
                self.job = None;
            }
        }
    }

    /// The key of the run in progress, if any.
    pub fn running_key(&self) -> Option<&WorkspaceKey> {
        self.job.as_ref().map(|j| &j.key)
    }

    /// True when the result was computed for other inputs than `s`'s current ones.
    pub fn is_stale(s: &ViewerState) -> bool {
        s.workspace.result.as_ref().is_some_and(|r| {
            let now = WorkspaceKey::of(s, r.key.resolution);
            now != r.key
        })
    }

    /// The spheres to draw now (empty when hidden or without a result).
    pub fn spheres(&mut self) -> &[SceneSphere] {
        let want = (self.result_generation, self.show, self.slice);
        if self.drawn_for != Some(want) {
            (self.drawn, self.kept) = match (&self.result, self.show) {
                (Some(r), true) => build_spheres(r, &self.slice),
                _ => (Vec::new(), 0),
            };
            self.drawn_for = Some(want);
            self.drawn_generation += 1;
        }
        &self.drawn
    }

    /// Points drawn and points the slice keeps (more than drawn when capped).
    pub fn drawn_counts(&mut self) -> (usize, usize) {
        let drawn = self.spheres().len();
        (drawn, self.kept)
    }

    /// Lets go of everything (a new robot): cancels a run and forgets the result.
    pub fn reset(&mut self) {
        self.cancel();
        self.job = None;
        self.result = None;
        self.result_generation += 1;
        self.status = JobStatus::Idle;
        self.slice.value = f64::NAN;
    }
}

impl Drop for WorkspaceView {
    fn drop(&mut self) {
        self.cancel();
    }
}

fn run_job(
    robot: &Robot,
    grid: &WorkspaceGrid,
    options: &WorkspaceOptions,
    key: WorkspaceKey,
    progress: &AtomicUsize,
    cancel: &AtomicBool,
) -> JobMessage {
    struct Stop;
    let mut points = Vec::new();
    let report = |n: usize| progress.store(n, Ordering::Relaxed);
    let sink = |chunk: &[crate::core::workspace::PointResult]| {
        if cancel.load(Ordering::Relaxed) {
            return Err(Stop);
        }
        for r in chunk.iter().filter(|r| r.feasible) {
            let p = r.position;
            let margin = r.margin.filter(|m| m.is_finite()).unwrap_or(0.0);
            if p.iter().all(|x| x.is_finite()) {
                points.push(FeasiblePoint {
                    position: [p.x, p.y, p.z],
                    margin,
                });
            }
        }
        Ok(())
    };
    match explore(robot, grid, options, CHUNK, &report, sink) {
        Ok(summary) => {
            let margin_range = points.iter().fold(None, |acc: Option<(f64, f64)>, p| {
                Some(acc.map_or((p.margin, p.margin), |(lo, hi)| {
                    (lo.min(p.margin), hi.max(p.margin))
                }))
            });
            JobMessage::Done(Box::new(WorkspaceResult {
                key,
                grid: *grid,
                summary,
                points,
                margin_range,
                margin_scale: margin_scale(robot),
            }))
        }
        Err(Stop) => JobMessage::Cancelled,
    }
}

/// The points of `result` that `slice` keeps: all when it is off, else those whose grid cell
/// contains the slice coordinate (`|p − value| ≤ half a cell` along the slice axis).
pub fn slice_points<'r>(result: &'r WorkspaceResult, slice: &Slice) -> Vec<&'r FeasiblePoint> {
    let axis = slice.axis.min(2);
    let half = 0.5 * result.grid.spacing()[axis];
    result
        .points
        .iter()
        .filter(|p| {
            !slice.enabled
                || !slice.value.is_finite()
                || (p.position[axis] - slice.value).abs() <= half * (1.0 + 1e-9)
        })
        .collect()
}

/// Sphere radius for a grid: a fifth of the smallest cell edge, kept within sight of the frame.
fn point_radius(grid: &WorkspaceGrid) -> f32 {
    let d = grid.spacing();
    let extent = (grid.hi - grid.lo).max().max(1e-3);
    let r = (0.2 * d.min()).clamp(extent / 400.0, extent / 80.0);
    if r.is_finite() && r > 0.0 {
        r as f32
    } else {
        0.01
    }
}

/// The spheres of the points `slice` keeps, at most [`MAX_DRAWN_POINTS`], and how many it kept.
fn build_spheres(result: &WorkspaceResult, slice: &Slice) -> (Vec<SceneSphere>, usize) {
    let kept = slice_points(result, slice);
    let stride = kept.len().div_ceil(MAX_DRAWN_POINTS).max(1);
    let radius = point_radius(&result.grid);
    let spheres = kept
        .iter()
        .step_by(stride)
        .filter_map(|p| {
            let center = Vec3::new(
                p.position[0] as f32,
                p.position[1] as f32,
                p.position[2] as f32,
            );
            center.is_finite().then(|| SceneSphere {
                center,
                radius,
                color: margin_color(p.margin, result.margin_scale),
            })
        })
        .collect();
    (spheres, kept.len())
}

/// Puts the workspace spheres into the current scene (replacing earlier ones) when they or the
/// scene changed. Called once a frame after the solve.
pub fn sync_scene(s: &mut ViewerState) {
    s.workspace.poll();
    let _ = s.workspace.spheres();
    let generation = s.workspace.drawn_generation;
    if s.solved.workspace_drawn == Some(generation) {
        return;
    }
    let base = s.solved.scene_base_spheres;
    if let Some(scene) = &mut s.solved.scene {
        scene.spheres.truncate(base);
        scene.spheres.extend_from_slice(&s.workspace.drawn);
    }
    s.solved.workspace_drawn = Some(generation);
}

/// The tensions-along-a-line plot's state.
#[derive(Debug, Clone, Default)]
pub struct SweepView {
    /// The swept axis: 0 = x, 1 = y, 2 = z.
    pub axis: usize,
    /// The samples (empty before the first sweep or after a failure).
    pub samples: Vec<SweepSample>,
    /// Coordinates where feasibility changes (midway between neighbouring samples).
    pub changes: Vec<f64>,
    /// Why the last sweep failed, if it did.
    pub error: Option<String>,
    /// The swept range, m.
    pub range: (f64, f64),
    computed_for: Option<(u64, Inputs, usize)>,
    /// Sweeps done so far (for tests: recomputed only when needed).
    pub sweeps: u64,
}

impl SweepView {
    /// Sweeps again if the robot, pose, load or axis changed since the last sweep.
    pub fn update(s: &mut ViewerState) {
        let axis = s.sweep.axis.min(2);
        let key = (s.robot_generation, s.inputs.clone(), axis);
        if s.sweep.computed_for.as_ref() == Some(&key) {
            return;
        }
        let (lo, hi) = s.robot.frame_bounds();
        let wrench = workspace_wrench(&s.inputs);
        let result = s.inputs.pose.to_pose().and_then(|pose| {
            sweep(
                &s.robot,
                &pose,
                axis,
                lo[axis],
                hi[axis],
                SWEEP_SAMPLES,
                wrench,
            )
        });
        let v = &mut s.sweep;
        v.axis = axis;
        v.range = (lo[axis], hi[axis]);
        v.sweeps += 1;
        match result {
            Ok(samples) => {
                v.changes = samples
                    .windows(2)
                    .filter(|w| w[0].feasible != w[1].feasible)
                    .map(|w| 0.5 * (w[0].coordinate + w[1].coordinate))
                    .collect();
                v.samples = samples;
                v.error = None;
            }
            Err(e) => {
                v.samples.clear();
                v.changes.clear();
                v.error = Some(e.to_string());
            }
        }
        v.computed_for = Some(key);
    }
}
