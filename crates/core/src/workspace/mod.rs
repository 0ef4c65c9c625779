//! Workspace analysis: which positions of a grid the robot can serve, and how well.
//!
//! For every grid point (cell centres of a box, by default the frame's box) and every orientation
//! of a set (one orientation, or the total-orientation set of tilts), the point is **wrench
//! feasible** when tensions within the limits balance the wrench (default: the weight of platform
//! and payload at that orientation) at every orientation. Per point we also report:
//! - the **capacity margin** (N): the largest `s` such that tensions within the shrunken limits
//!   `[t_min + s, t_max − s]` still balance the wrench, minimised over the orientations. It is the
//!   distance to the nearer limit of the tensions that stay farthest from the limits: how far every
//!   cable can stray from its tension before a limit is hit. One exact LP in the null space
//!   ([`crate::tension::fast::FastTensionSolver::capacity_margin`]), capped at half the narrowest limit range, or at
//!   `10 ‖w‖ + 1` N where a maximum is infinite; absent where the point is infeasible;
//! - **wrench closure**: the cables positively span the wrench space, i.e. `J_inv` has rank 6 and
//!   some strictly positive tensions lie in its null space (tested as: `A τ = 0, τ ≥ 1` is
//!   feasible). Suspended robots (all cables from above, like seed8) never have it;
//! - **interference**: the least distance between two cable segments (pairs that share an end
//!   point are skipped) and whether a cable passes through the platform box; the point interferes
//!   when that distance is below the cable diameter or a cable crosses the box.
//!
//! With a cable model ([`explore_with_cable_model`], [`sweep_with_cable_model`]) `catenary` decides
//! feasibility by the sagging statics ([`crate::cable::sagging`], started from the exact
//! ideal tensions; the limits apply to the larger end force) and computes the margin and closure
//! with the catenaries' directions; `elastic` has the ideal statics. A robot with pulleys gets
//! their geometry everywhere through the kinematics (exit points, directions, interference).
//!
//! Points are evaluated in parallel (rayon) in chunks that are handed, in order, to a sink, so a
//! grid of any size streams to its output with flat memory. Each worker keeps its own solver and
//! kinematics buffers: the exact method allocates nothing per point.
//!
//! The parts: [`grid`] (the box of points and the tilted orientations), [`point`] (one point's
//! verdict, margin and closure: [`PointEvaluator`]), [`mod@interference`] (cable–cable distances and
//! the platform box), [`mod@sweep`] (tensions along a line); this module holds the options, the results
//! and the parallel, streaming [`explore`] over a grid or a shard of it.

pub mod grid;
pub mod interference;
pub mod point;
pub mod surface;
pub mod sweep;

pub use grid::{tilt_orientations, WorkspaceGrid, MAX_GRID_POINTS};
pub use interference::{interference, segment_distance, segment_hits_box};
pub use point::PointEvaluator;
pub use surface::{feasible_surface, grid_mask, isosurface, SurfaceMesh};
pub use sweep::{sweep, sweep_with_cable_model, SweepSample};

use std::time::Instant;

use nalgebra::{UnitQuaternion, Vector3, Vector6};
use rayon::prelude::*;

use super::cable::CableModel;
use super::error::{Error, Result};
use super::pose::Pose;
use super::robot::Robot;
use super::wrench::{gravity_wrench, Wrench};

/// Which wrench each point must resist.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WorkspaceWrench {
    /// The weight of platform and payload (with the moments of their offsets) at each orientation.
    Weight,
    /// A fixed wrench (world frame, about the platform origin).
    Fixed(Wrench),
    /// A fixed wrench plus the weight.
    FixedPlusWeight(Wrench),
}

impl WorkspaceWrench {
    /// The load of an external `wrench` (if any) under the load rule
    /// ([`crate::wrench::weight_included`]).
    pub fn from_rule(wrench: Option<Wrench>, gravity: Option<bool>) -> Self {
        let weight = crate::wrench::weight_included(wrench.is_some(), gravity);
        match (wrench, weight) {
            (None, true) => WorkspaceWrench::Weight,
            (None, false) => WorkspaceWrench::Fixed(Wrench::zero()),
            (Some(w), true) => WorkspaceWrench::FixedPlusWeight(w),
            (Some(w), false) => WorkspaceWrench::Fixed(w),
        }
    }

    /// The wrench (world frame, about the platform origin) at `pose`.
    pub fn at(&self, robot: &Robot, pose: &Pose) -> Vector6<f64> {
        match *self {
            WorkspaceWrench::Weight => gravity_wrench(robot, pose),
            WorkspaceWrench::Fixed(w) => w,
            WorkspaceWrench::FixedPlusWeight(w) => w + gravity_wrench(robot, pose),
        }
        .to_vector()
    }
}

/// How feasibility is decided.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FeasibilityMethod {
    /// The fast exact solver (`exact-qp`).
    Exact,
    /// clarabel's interior-point QP (persistent solver per worker), for comparison.
    Clarabel,
}

/// What to compute at each point.
#[derive(Debug, Clone, PartialEq)]
pub struct WorkspaceOptions {
    /// Orientations that must all be feasible (at least one).
    pub orientations: Vec<UnitQuaternion<f64>>,
    /// The wrench.
    pub wrench: WorkspaceWrench,
    /// The feasibility method.
    pub method: FeasibilityMethod,
    /// Compute the capacity margin.
    pub margin: bool,
    /// Compute wrench closure.
    pub closure: bool,
    /// Compute cable interference.
    pub interference: bool,
    /// Cable diameter for the interference test, m.
    pub cable_diameter: f64,
    /// The room's obstacles: a point where anything collides at any orientation is marked
    /// (empty: nothing to check).
    pub room: crate::room::Room,
}

impl Default for WorkspaceOptions {
    fn default() -> Self {
        Self {
            orientations: vec![UnitQuaternion::identity()],
            wrench: WorkspaceWrench::Weight,
            method: FeasibilityMethod::Exact,
            margin: true,
            closure: true,
            interference: true,
            cable_diameter: 0.01,
            room: crate::room::Room::default(),
        }
    }
}

/// The verdict at one grid point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointResult {
    /// The position, m.
    pub position: Vector3<f64>,
    /// Every platform point lies inside the frame at every orientation.
    pub inside_frame: bool,
    /// Wrench feasible at every orientation.
    pub feasible: bool,
    /// Capacity margin (N), see the module docs; `None` where infeasible.
    pub margin: Option<f64>,
    /// Wrench closure at every orientation (`false` when not computed).
    pub wrench_closure: bool,
    /// Least distance between two cables over the orientations, m (`None` when not computed).
    pub min_cable_distance: Option<f64>,
    /// A cable runs through the platform box, or two cables come closer than the diameter.
    pub interference: bool,
    /// Something collides at some orientation, as `solve --obstacles` judges it: a cable or the
    /// body with an obstacle, two cables, a cable through the platform (`false` without
    /// obstacles).
    pub collision: bool,
}

/// Totals of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorkspaceSummary {
    /// Points evaluated.
    pub points: usize,
    /// Feasible points.
    pub feasible: usize,
    /// Points with wrench closure.
    pub closure: usize,
    /// Feasible points without interference.
    pub feasible_clear: usize,
    /// Points where something collides with the room's obstacles.
    pub colliding: usize,
    /// Feasible volume, m³ (feasible points × cell volume).
    pub volume: f64,
    /// Wall time, s.
    pub seconds: f64,
}

impl WorkspaceSummary {
    /// Feasible fraction of the points.
    pub fn feasible_fraction(&self) -> f64 {
        if self.points == 0 {
            0.0
        } else {
            self.feasible as f64 / self.points as f64
        }
    }
}

/// Evaluates every point of `grid`, in chunks of `chunk` points handed to `sink` in grid order;
/// `progress` is called with the number of points done so far. Runs on the current rayon pool.
pub fn explore<E>(
    robot: &Robot,
    grid: &WorkspaceGrid,
    options: &WorkspaceOptions,
    chunk: usize,
    progress: &(dyn Fn(usize) + Sync),
    sink: impl FnMut(&[PointResult]) -> std::result::Result<(), E>,
) -> std::result::Result<WorkspaceSummary, E> {
    explore_with_cable_model(
        robot,
        grid,
        options,
        CableModel::Ideal,
        chunk,
        progress,
        sink,
    )
}

/// [`explore`] with a cable model (see [`PointEvaluator::with_cable_model`]).
pub fn explore_with_cable_model<E>(
    robot: &Robot,
    grid: &WorkspaceGrid,
    options: &WorkspaceOptions,
    model: CableModel,
    chunk: usize,
    progress: &(dyn Fn(usize) + Sync),
    sink: impl FnMut(&[PointResult]) -> std::result::Result<(), E>,
) -> std::result::Result<WorkspaceSummary, E> {
    explore_range(
        robot,
        grid,
        0..grid.len(),
        options,
        model,
        chunk,
        progress,
        sink,
    )
}

/// [`explore_with_cable_model`] over the points with flat indices in `range` only (a shard,
/// [`shard_range`]): the same results for those points, in the same order, as the whole grid
/// gives; the summary counts them alone. `progress` gets the points done within the range.
#[allow(clippy::too_many_arguments)]
pub fn explore_range<E>(
    robot: &Robot,
    grid: &WorkspaceGrid,
    range: std::ops::Range<usize>,
    options: &WorkspaceOptions,
    model: CableModel,
    chunk: usize,
    progress: &(dyn Fn(usize) + Sync),
    mut sink: impl FnMut(&[PointResult]) -> std::result::Result<(), E>,
) -> std::result::Result<WorkspaceSummary, E> {
    let start = Instant::now();
    let total = range.end.min(grid.len());
    let chunk = chunk.max(1);
    let mut summary = WorkspaceSummary {
        points: 0,
        feasible: 0,
        closure: 0,
        feasible_clear: 0,
        colliding: 0,
        volume: 0.0,
        seconds: 0.0,
    };
    let mut buffer: Vec<PointResult> = Vec::with_capacity(chunk);
    let mut begin = range.start;
    while begin < total {
        let end = (begin + chunk).min(total);
        buffer.clear();
        (begin..end)
            .into_par_iter()
            .with_min_len(256)
            .map_init(
                || PointEvaluator::with_cable_model(robot, model),
                |ev, i| ev.evaluate(robot, grid.point(i), options),
            )
            .collect_into_vec(&mut buffer);
        for r in &buffer {
            summary.points += 1;
            summary.feasible += usize::from(r.feasible);
            summary.closure += usize::from(r.wrench_closure);
            summary.feasible_clear += usize::from(r.feasible && !r.interference);
            summary.colliding += usize::from(r.collision);
        }
        sink(&buffer)?;
        begin = end;
        progress(begin - range.start);
    }
    summary.volume = summary.feasible as f64 * grid.cell_volume();
    summary.seconds = start.elapsed().as_secs_f64();
    Ok(summary)
}

/// The flat grid indices of shard `k` (1-based) of `n` over `total` points: contiguous, in grid
/// order, the first `total mod n` shards one point longer than the others, so shards `1..=n`
/// cover `0..total` once each. `cdpr workspace --shard K/N` evaluates it, and the Python package's
/// `cdpr.distributed.chunk_ranges` is made of these ranges.
pub fn shard_range(total: usize, k: usize, n: usize) -> Result<std::ops::Range<usize>> {
    if n == 0 || k == 0 || k > n {
        return Err(Error::Invalid(format!(
            "shard {k}/{n}: K must be between 1 and N (shards are numbered 1..N)"
        )));
    }
    if n > total {
        return Err(Error::Invalid(format!(
            "shard {k}/{n}: {n} shards for a grid of {total} points; use at most {total} shards"
        )));
    }
    let (base, extra) = (total / n, total % n);
    let i = k - 1;
    let start = i * base + i.min(extra);
    Ok(start..start + base + usize::from(i < extra))
}

/// The capacity margin that colour scales draw brightest for `robot`, N: half the widest finite
/// tension range of its cables, or half the weight of platform and payload where a limit is
/// unbounded.
pub fn margin_scale(robot: &Robot) -> f64 {
    robot
        .cables
        .iter()
        .map(|c| {
            if c.limits.max.is_finite() {
                (c.limits.max - c.limits.min) / 2.0
            } else {
                robot.total_mass() * robot.gravity.norm() / 2.0
            }
        })
        .fold(0.0, f64::max)
}
