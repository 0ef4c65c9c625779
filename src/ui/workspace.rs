//! The viewer's workspace job: the wrench-feasible workspace computed in the background.
//!
//! [`WorkspaceView::start`] computes the wrench-feasible workspace of the current
//! robot at the current orientation under the current load (payload weight when gravity is on,
//! plus the panel's force and moment) on a grid of the chosen resolution over the frame's box. The
//! core's [`explore`] runs on rayon inside a `std::thread`; it reports the points done through an
//! `Arc<AtomicUsize>` and stops when the `Arc<AtomicBool>` cancel flag is set (the sink returns an
//! error). The UI polls the thread's channel once a frame ([`WorkspaceView::poll`]) and never
//! waits; the thread asks the UI for a frame ([`WorkspaceView::repaint`]) as it progresses and
//! when it has finished, so the result shows even when nothing else happens on screen. The feasible points become a point layer of the 3D scene ([`WorkspaceView::layer`]:
//! small spheres coloured by capacity margin, [`margin_color`], the colours of
//! `cdpr workspace --png`), optionally only those in one grid layer (the slice), and at most
//! [`MAX_DRAWN_POINTS`] of them (evenly subsampled) so a CPU rasteriser stays interactive; or,
//! with [`WorkspaceView::draw_surface`], the closed surface of the feasible grid points
//! ([`result_surface`]: [`feasible_surface`] on the grid), made once per result. The
//! result remembers what it was computed for ([`WorkspaceKey`]) and is marked stale when the robot,
//! orientation or load change. The module knows the inputs, not the viewer's state: the state
//! hands it the robot and inputs it needs.

use std::sync::Arc;

use crate::core::workspace::{
    explore, FeasibilityMethod, WorkspaceGrid, WorkspaceOptions, WorkspaceSummary,
};
use crate::core::workspace::{feasible_surface, grid_mask, margin_scale};
use crate::core::Robot;
use crate::palette::margin_color;
use crate::render::mesh::Mesh;
use crate::render::scene::{surface_mesh, LayerPoint, PointLayer};

use super::inputs::{CableLimitsInput, Inputs, LimitsInput, WrenchInput};
use super::job::{Job, Progress};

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

/// What a workspace result depends on: the robot (as loaded, and its generation), the limits and
/// payload applied to it, the load, the orientation and the resolution. The position does not
/// matter.
#[derive(Debug, Clone, PartialEq)]
pub struct WorkspaceKey {
    /// The viewer's robot generation at the time (bumped whenever the robot is replaced).
    pub robot_generation: u64,
    /// The limits override.
    pub limits: LimitsInput,
    /// Cables' own limits.
    pub cable_limits: Vec<CableLimitsInput>,
    /// The load.
    pub wrench: WrenchInput,
    /// Roll, pitch, yaw, degrees.
    pub rpy_deg: [f64; 3],
    /// Points per axis.
    pub resolution: usize,
}

impl WorkspaceKey {
    /// The key of `inputs` for the robot of `robot_generation` at `resolution`.
    pub fn of(inputs: &Inputs, robot_generation: u64, resolution: usize) -> Self {
        Self {
            robot_generation,
            limits: inputs.limits,
            cable_limits: inputs.cable_limits.clone(),
            wrench: inputs.wrench,
            rpy_deg: inputs.pose.rpy_deg,
            resolution,
        }
    }
}

/// The grid and options of a workspace run for `robot` (limits and payload applied) at the
/// orientation and load of `inputs`, at `resolution`; feasibility and margin only, the exact
/// solver.
pub fn workspace_request(
    robot: &Robot,
    inputs: &Inputs,
    resolution: usize,
) -> crate::core::Result<(WorkspaceGrid, WorkspaceOptions)> {
    let pose = inputs.pose.to_pose()?;
    let grid = WorkspaceGrid::with_resolution(robot, resolution)?;
    let options = WorkspaceOptions {
        orientations: vec![pose.rotation],
        wrench: inputs.workspace_wrench(),
        method: FeasibilityMethod::Exact,
        margin: true,
        closure: false,
        interference: false,
        cable_diameter: 0.01,
        room: inputs.room.clone(),
    };
    Ok((grid, options))
}

/// Why the workspace points could not be exported.
#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    /// There is nothing to export yet.
    #[error("export: compute the workspace first")]
    NoResult,
    /// The file cannot be written (its name, its folder, the disk).
    #[error("export: {0}")]
    File(#[from] crate::atomic_file::FileError),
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

pub use super::job::JobStatus;

enum JobMessage {
    Done(Box<WorkspaceResult>),
    Cancelled,
}

/// A run in progress: what for, how many points, the job.
struct Run {
    key: WorkspaceKey,
    total: usize,
    job: Job<JobMessage>,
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
    /// Draw the feasible region as a surface instead of points.
    pub draw_surface: bool,
    /// The file *Export* writes (`.ply` or `.csv`).
    pub export_path: String,
    /// The slice (of the points).
    pub slice: Slice,
    /// Where the computation stands.
    pub status: JobStatus,
    /// The last finished result (kept while a new one runs).
    pub result: Option<WorkspaceResult>,
    job: Option<Run>,
    /// The points to draw (slice and cap applied); rebuilt when `drawn_for` changes.
    drawn: Vec<LayerPoint>,
    /// Their radius, m.
    drawn_radius: f64,
    /// The result's surface, drawn instead of the points with `draw_surface`; made when first
    /// drawn for a result (and for which result generation).
    surface: Option<(u64, Arc<Mesh>)>,
    /// How many points the slice keeps (before the cap).
    kept: usize,
    /// What `drawn` was made from: result generation, toggle, slice (its value as bits: the
    /// value is NaN until first set, and NaN never equals itself).
    drawn_for: Option<(u64, bool, bool, bool, usize, u64)>,
    /// Bumped whenever `result` changes.
    result_generation: u64,
    /// Bumped whenever `drawn` changes (the state rebuilds the scene when it does).
    pub drawn_generation: u64,
    /// The UI to wake when a run progresses or finishes (set by the viewer).
    pub repaint: Option<egui::Context>,
}

impl Default for WorkspaceView {
    fn default() -> Self {
        Self {
            show: false,
            resolution: DEFAULT_RESOLUTION,
            draw_surface: false,
            export_path: "workspace.ply".into(),
            slice: Slice {
                enabled: false,
                axis: 2,
                value: f64::NAN,
            },
            status: JobStatus::Idle,
            result: None,
            job: None,
            drawn: Vec::new(),
            drawn_radius: 0.01,
            surface: None,
            kept: 0,
            drawn_for: None,
            result_generation: 0,
            drawn_generation: 1,
            repaint: None,
        }
    }
}

impl WorkspaceView {
    /// True while a run is in progress.
    pub fn is_running(&self) -> bool {
        self.job.is_some()
    }

    /// Starts a run for `robot` (limits and payload applied; the viewer's robot of
    /// `robot_generation`) at the orientation and load of `inputs`, at `self.resolution`
    /// (cancelling one in progress).
    pub fn start(&mut self, robot: &Robot, inputs: &Inputs, robot_generation: u64) {
        self.cancel();
        self.job = None;
        let resolution = self
            .resolution
            .clamp(*RESOLUTION_RANGE.start(), *RESOLUTION_RANGE.end());
        self.resolution = resolution;
        let key = WorkspaceKey::of(inputs, robot_generation, resolution);
        let (grid, options) = match workspace_request(robot, inputs, resolution) {
            Ok(r) => r,
            Err(e) => {
                self.status = JobStatus::Failed(e.into());
                return;
            }
        };
        let robot = robot.clone();
        let total = grid.len();
        let job_key = key.clone();
        let repaint = self.repaint.clone();
        let work = move |progress: &Progress| {
            let message = run_job(&robot, &grid, &options, job_key, progress, repaint.as_ref());
            if let Some(ctx) = &repaint {
                ctx.request_repaint();
            }
            message
        };
        match Job::spawn("workspace", work) {
            Ok(job) => {
                self.job = Some(Run { key, total, job });
                self.status = JobStatus::Running {
                    done: 0,
                    total,
                    cancelling: false,
                };
            }
            Err(e) => self.status = JobStatus::Failed(e),
        }
    }

    /// Asks the run in progress to stop (it reports back through [`WorkspaceView::poll`]).
    pub fn cancel(&mut self) {
        if let Some(run) = &self.job {
            run.job.progress().cancel();
            if let JobStatus::Running { cancelling, .. } = &mut self.status {
                *cancelling = true;
            }
        }
    }

    /// Takes the run's answer if it has come, else updates the progress. Never blocks.
    pub fn poll(&mut self) {
        let Some(run) = &self.job else {
            return;
        };
        match run.job.poll() {
            Some(Ok(JobMessage::Done(result))) => {
                self.result = Some(*result);
                self.result_generation += 1;
                self.status = JobStatus::Done;
                self.job = None;
            }
            Some(Ok(JobMessage::Cancelled)) => {
                self.status = JobStatus::Cancelled;
                self.job = None;
            }
            None => {
                let progress = run.job.progress();
                self.status = JobStatus::Running {
                    done: progress.done().min(run.total),
                    total: run.total,
                    cancelling: progress.is_cancelled(),
                };
            }
            Some(Err(e)) => {
                self.status = JobStatus::Failed(e);
                self.job = None;
            }
        }
    }

    /// The key of the run in progress, if any.
    pub fn running_key(&self) -> Option<&WorkspaceKey> {
        self.job.as_ref().map(|r| &r.key)
    }

    /// True when the result was computed for other inputs (or another robot) than these.
    pub fn is_stale(&self, inputs: &Inputs, robot_generation: u64) -> bool {
        self.result.as_ref().is_some_and(|r| {
            let now = WorkspaceKey::of(inputs, robot_generation, r.key.resolution);
            now != r.key
        })
    }

    /// Rebuilds the points to draw if the result, the toggle or the slice changed.
    pub fn refresh(&mut self) {
        let sl = &self.slice;
        let want = (
            self.result_generation,
            self.show,
            self.draw_surface,
            sl.enabled,
            sl.axis,
            sl.value.to_bits(),
        );
        if self.drawn_for != Some(want) {
            let gen = self.result_generation;
            if self.draw_surface && self.surface.as_ref().is_none_or(|(g, _)| *g != gen) {
                self.surface = self
                    .result
                    .as_ref()
                    .map(|r| (gen, Arc::new(result_surface(r))));
            }
            (self.drawn, self.kept) = match (&self.result, self.show && !self.draw_surface) {
                (Some(r), true) => {
                    self.drawn_radius = point_radius(&r.grid);
                    build_points(r, &self.slice)
                }
                _ => (Vec::new(), 0),
            };
            self.drawn_for = Some(want);
            self.drawn_generation += 1;
        }
    }

    /// The point layer as last refreshed ([`WorkspaceView::refresh`]); `None` when nothing is
    /// drawn.
    pub fn layer(&self) -> Option<PointLayer<'_>> {
        (!self.drawn.is_empty()).then_some(PointLayer {
            points: &self.drawn,
            radius: self.drawn_radius,
        })
    }

    /// The surface layer: the feasible region's surface when it is shown as one and there is a
    /// result for the current robot (empty when nothing is feasible).
    pub fn surface_layer(&self) -> Option<&Arc<Mesh>> {
        let gen = self.result_generation;
        match &self.surface {
            Some((g, m)) if self.show && self.draw_surface && *g == gen => Some(m),
            _ => None,
        }
    }

    /// Writes the result's feasible points to `path` as PLY or CSV, by its extension (`robot`
    /// names it in the PLY header), atomically; returns how many. An error says why (no result,
    /// not a `.ply` or `.csv` name, the folder cannot be written).
    pub fn export(&self, robot: &str, path: &std::path::Path) -> Result<usize, ExportError> {
        let Some(r) = &self.result else {
            return Err(ExportError::NoResult);
        };
        crate::atomic_file::check_output("export file", path, &["ply", "csv"])?;
        let points: Vec<([f64; 3], f64)> =
            r.points.iter().map(|p| (p.position, p.margin)).collect();
        let csv = path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("csv"));
        let bytes = if csv {
            crate::workspace_export::feasible_csv_bytes(&points)
        } else {
            crate::workspace_export::ply_bytes(robot, &points, r.margin_scale)
        };
        crate::atomic_file::write_atomic(path, &bytes)?;
        Ok(points.len())
    }

    /// Points drawn and points the slice keeps (more than drawn when capped), as last refreshed.
    pub fn drawn_counts(&self) -> (usize, usize) {
        (self.drawn.len(), self.kept)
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
    progress: &Progress,
    repaint: Option<&egui::Context>,
) -> JobMessage {
    struct Stop;
    let mut points = Vec::new();
    let report = |n: usize| {
        progress.set(n);
        // A frame to show the progress (egui merges requests, so this is cheap).
        if let Some(ctx) = repaint {
            ctx.request_repaint_after(std::time::Duration::from_millis(50));
        }
    };
    let sink = |chunk: &[crate::core::workspace::PointResult]| {
        if progress.is_cancelled() {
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

/// The surface of `result`'s feasible points on its grid ([`feasible_surface`]), in f32.
pub fn result_surface(result: &WorkspaceResult) -> Mesh {
    let mask = grid_mask(&result.grid, result.points.iter().map(|p| p.position));
    // The mask has one value a grid point by construction: the surface cannot fail.
    feasible_surface(&result.grid, &mask)
        .map(|m| surface_mesh(&m))
        .unwrap_or_default()
}

/// Sphere radius for a grid: a fifth of the smallest cell edge, kept within sight of the frame.
fn point_radius(grid: &WorkspaceGrid) -> f64 {
    let d = grid.spacing();
    let extent = (grid.hi - grid.lo).max().max(1e-3);
    let r = (0.2 * d.min()).clamp(extent / 400.0, extent / 80.0);
    if r.is_finite() && r > 0.0 {
        r
    } else {
        0.01
    }
}

/// The points `slice` keeps, at most [`MAX_DRAWN_POINTS`] (evenly subsampled), coloured by
/// margin; and how many it kept.
fn build_points(result: &WorkspaceResult, slice: &Slice) -> (Vec<LayerPoint>, usize) {
    let kept = slice_points(result, slice);
    let stride = kept.len().div_ceil(MAX_DRAWN_POINTS).max(1);
    let points = kept
        .iter()
        .step_by(stride)
        .filter(|p| p.position.iter().all(|x| x.is_finite()))
        .map(|p| LayerPoint {
            position: p.position,
            color: margin_color(p.margin, result.margin_scale),
        })
        .collect();
    (points, kept.len())
}
