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
//!   ([`FastTensionSolver::capacity_margin`]), capped at half the narrowest limit range, or at
//!   `10 ‖w‖ + 1` N where a maximum is infinite; absent where the point is infeasible;
//! - **wrench closure**: the cables positively span the wrench space, i.e. `J_inv` has rank 6 and
//!   some strictly positive tensions lie in its null space (tested as: `A τ = 0, τ ≥ 1` is
//!   feasible). Suspended robots (all cables from above, like seed8) never have it;
//! - **interference**: the least distance between two cable segments (pairs that share an end
//!   point are skipped) and whether a cable passes through the platform box; the point interferes
//!   when that distance is below the cable diameter or a cable crosses the box.
//!
//! With a cable model ([`explore_with_cable_model`], [`sweep_with_cable_model`]) `catenary` decides
//! feasibility by the sagging statics ([`crate::core::cable::sagging`], started from the exact
//! ideal tensions; the limits apply to the larger end force) and computes the margin and closure
//! with the catenaries' directions; `elastic` has the ideal statics. A robot with pulleys gets
//! their geometry everywhere through the kinematics (exit points, directions, interference).
//!
//! Points are evaluated in parallel (rayon) in chunks that are handed, in order, to a sink, so a
//! grid of any size streams to its output with flat memory. Each worker keeps its own solver and
//! kinematics buffers: the exact method allocates nothing per point.

use std::time::Instant;

use nalgebra::{UnitQuaternion, Vector3, Vector6};
use rayon::prelude::*;

use super::cable::{CableModel, SaggingSolver};
use super::error::{Error, Result};
use super::kinematics::{CableState, PackedCables, FRAME_TOLERANCE};
use super::pose::{rotation_from_rpy, Pose};
use super::robot::Robot;
use super::tension::fast::{FastMethod, FastStatus, FastTensionSolver};
use super::tension::{ClarabelTensionSolver, TensionMethod};
use super::wrench::{gravity_wrench, Wrench};

/// A box of grid points (cell centres), world frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorkspaceGrid {
    /// Lower corner of the box, m.
    pub lo: Vector3<f64>,
    /// Upper corner of the box, m.
    pub hi: Vector3<f64>,
    /// Points along x, y, z.
    pub counts: [usize; 3],
}

/// Most points a grid may have (2³²: a 1625³ grid).
pub const MAX_GRID_POINTS: usize = 1 << 32;

impl WorkspaceGrid {
    /// `n` points along each axis of `robot`'s frame box.
    pub fn with_resolution(robot: &Robot, n: usize) -> Result<Self> {
        if n == 0 {
            return Err(Error::Invalid(
                "the grid resolution must be at least 1".into(),
            ));
        }
        let (lo, hi) = robot.frame_bounds();
        Self::new(lo, hi, [n; 3])
    }

    /// Points `step` m apart over `robot`'s frame box.
    pub fn with_step(robot: &Robot, step: f64) -> Result<Self> {
        if !(step.is_finite() && step > 0.0) {
            return Err(Error::Invalid(format!(
                "the grid step must be a positive length in m, got {step}"
            )));
        }
        let (lo, hi) = robot.frame_bounds();
        let counts = [0, 1, 2].map(|k| (((hi[k] - lo[k]) / step).round() as usize).max(1));
        Self::new(lo, hi, counts)
    }

    /// A grid over `[lo, hi]` with `counts` points per axis.
    pub fn new(lo: Vector3<f64>, hi: Vector3<f64>, counts: [usize; 3]) -> Result<Self> {
        if !(lo.iter().chain(hi.iter()).all(|x| x.is_finite())) || (0..3).any(|k| hi[k] < lo[k]) {
            return Err(Error::Invalid(
                "the grid box must be finite with lo ≤ hi".into(),
            ));
        }
        let total = counts.iter().try_fold(1usize, |acc, &c| acc.checked_mul(c));
        if !total.is_some_and(|t| t > 0 && t <= MAX_GRID_POINTS) {
            return Err(Error::Invalid(format!(
                "a grid of {counts:?} points is empty or too large (at most {MAX_GRID_POINTS})"
            )));
        }
        Ok(Self { lo, hi, counts })
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.counts.iter().product()
    }

    /// True when the grid has no points (never, once built).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Cell edge lengths, m.
    pub fn spacing(&self) -> Vector3<f64> {
        Vector3::from_fn(|k, _| (self.hi[k] - self.lo[k]) / self.counts[k] as f64)
    }

    /// Volume of one cell, m³.
    pub fn cell_volume(&self) -> f64 {
        self.spacing().product()
    }

    /// The point with flat index `i` (x fastest, then y, then z).
    pub fn point(&self, i: usize) -> Vector3<f64> {
        let [nx, ny, _] = self.counts;
        let idx = [i % nx, (i / nx) % ny, i / (nx * ny)];
        let d = self.spacing();
        Vector3::from_fn(|k, _| self.lo[k] + (idx[k] as f64 + 0.5) * d[k])
    }
}

/// Orientations that must all be feasible: the base `rpy` (radians) and, with `tilt > 0`, every
/// combination of roll and pitch offsets in `{−tilt, …, +tilt}` (`samples` values each, ≥ 2).
pub fn tilt_orientations(rpy: [f64; 3], tilt: f64, samples: usize) -> Vec<UnitQuaternion<f64>> {
    if tilt <= 0.0 || samples < 2 {
        return vec![rotation_from_rpy(rpy[0], rpy[1], rpy[2])];
    }
    let offsets: Vec<f64> = (0..samples)
        .map(|k| -tilt + 2.0 * tilt * k as f64 / (samples - 1) as f64)
        .collect();
    let mut out = Vec::with_capacity(samples * samples);
    for &a in &offsets {
        for &b in &offsets {
            out.push(rotation_from_rpy(rpy[0] + a, rpy[1] + b, rpy[2]));
        }
    }
    out
}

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

/// Every platform point of `robot` at `pose` lies in the box `[lo, hi]`.
fn inside_box(robot: &Robot, pose: &Pose, lo: &Vector3<f64>, hi: &Vector3<f64>) -> bool {
    robot.cables.iter().all(|c| {
        let p = pose.world_from_platform(&c.platform_point);
        (0..3).all(|k| p[k] >= lo[k] - FRAME_TOLERANCE && p[k] <= hi[k] + FRAME_TOLERANCE)
    })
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

/// Per-worker buffers, for the robot it was made for.
pub struct PointEvaluator {
    model: CableModel,
    sagging: SaggingSolver,
    packed: PackedCables,
    state: CableState,
    fast: FastTensionSolver,
    clarabel: ClarabelTensionSolver,
    tensions: Vec<f64>,
    t_min: Vec<f64>,
    t_max: Vec<f64>,
    closure_min: Vec<f64>,
    closure_max: Vec<f64>,
}

impl PointEvaluator {
    /// Buffers for `robot` (ideal cables).
    pub fn new(robot: &Robot) -> Self {
        Self::with_cable_model(robot, CableModel::Ideal)
    }

    /// Buffers for `robot` with a cable model: `catenary` judges feasibility by the sagging
    /// statics ([`crate::core::cable::sagging`]: the larger end force of each catenary within the
    /// limits) and computes the margin and closure with the catenaries' directions; `elastic` has
    /// the straight cables' statics, so it is `ideal` here.
    pub fn with_cable_model(robot: &Robot, model: CableModel) -> Self {
        let n = robot.n_cables();
        Self {
            model,
            sagging: SaggingSolver::new(),
            packed: PackedCables::new(robot),
            state: CableState::with_capacity(n),
            fast: FastTensionSolver::new(n),
            clarabel: ClarabelTensionSolver::new(),
            tensions: vec![0.0; n],
            t_min: robot.tension_min(),
            t_max: robot.tension_max(),
            closure_min: vec![1.0; n],
            closure_max: vec![f64::INFINITY; n],
        }
    }

    /// The capacity margin at the current structure matrix and wrench (see the module docs);
    /// 0 where the one LP finds the pose infeasible within its tolerance (the exact test passed).
    fn capacity_margin(&mut self, w: &Vector6<f64>) -> f64 {
        let cap = self.margin_cap(w);
        self.fast
            .capacity_margin(&self.state.jacobian, w, &self.t_min, &self.t_max, cap)
            .unwrap_or(0.0)
    }

    /// The margin's cap: half the narrowest limit range, or `10 ‖w‖ + 1` N where a maximum is
    /// infinite.
    fn margin_cap(&self, w: &Vector6<f64>) -> f64 {
        let finite_half = self
            .t_min
            .iter()
            .zip(&self.t_max)
            .map(|(lo, hi)| (hi - lo) / 2.0)
            .fold(f64::INFINITY, f64::min);
        if finite_half.is_finite() {
            finite_half
        } else {
            10.0 * w.norm() + 1.0
        }
    }

    /// The sagging statics from the ideal tensions in `self.tensions`; on success `J_inv` is
    /// replaced by the catenaries' `J_sag` for the margin and closure tests.
    fn sag(
        &mut self,
        robot: &Robot,
        pose: &Pose,
        w: &Vector6<f64>,
        method: FeasibilityMethod,
    ) -> bool {
        let method = match method {
            FeasibilityMethod::Exact => TensionMethod::ExactQp,
            FeasibilityMethod::Clarabel => TensionMethod::Qp,
        };
        let sag = self.sagging.solve(
            robot,
            &self.state,
            &pose.position,
            w,
            method,
            &self.tensions,
        );
        if sag.is_feasible() {
            self.state.jacobian.copy_from(&sag.jacobian);
            true
        } else {
            false
        }
    }

    /// Evaluates one position; `robot` must be the one the evaluator was made for.
    pub fn evaluate(
        &mut self,
        robot: &Robot,
        position: Vector3<f64>,
        options: &WorkspaceOptions,
    ) -> PointResult {
        let (lo, hi) = robot.frame_bounds();
        let mut result = PointResult {
            position,
            inside_frame: true,
            feasible: true,
            margin: Some(f64::INFINITY),
            wrench_closure: options.closure,
            min_cable_distance: options.interference.then_some(f64::INFINITY),
            interference: false,
        };
        for rotation in &options.orientations {
            let pose = Pose {
                position,
                rotation: *rotation,
            };
            let inside = robot.cables.iter().all(|c| {
                let p = pose.world_from_platform(&c.platform_point);
                (0..3).all(|k| p[k] >= lo[k] - FRAME_TOLERANCE && p[k] <= hi[k] + FRAME_TOLERANCE)
            });
            if !inside || self.packed.ik_into(&pose, &mut self.state).is_err() {
                result.inside_frame = inside;
                result.feasible = false;
                result.margin = None;
                result.wrench_closure = false;
                result.min_cable_distance = None;
                break;
            }
            let w = options.wrench.at(robot, &pose);
            if options.margin
                && options.method == FeasibilityMethod::Exact
                && self.model != CableModel::Catenary
            {
                // One factorisation for the verdict, the margin and the closure: the margin LP
                // is infeasible exactly where the tensions are.
                let cap = self.margin_cap(&w);
                let (margin, closure) = self.fast.capacity_margin_and_closure(
                    &self.state.jacobian,
                    &w,
                    &self.t_min,
                    &self.t_max,
                    cap,
                );
                match margin {
                    Some(m) => result.margin = result.margin.map(|old| old.min(m)),
                    None => {
                        result.feasible = false;
                        result.margin = None;
                    }
                }
                result.wrench_closure &= closure;
                note_interference(&mut result, robot, &pose, &self.state, options);
                continue;
            }
            let feasible = match options.method {
                FeasibilityMethod::Exact => {
                    let (status, _) = self.fast.solve_into(
                        &self.state.jacobian,
                        &w,
                        &self.t_min,
                        &self.t_max,
                        FastMethod::ExactQp,
                        &mut self.tensions,
                    );
                    status == FastStatus::Feasible || self.model == CableModel::Catenary
                }
                FeasibilityMethod::Clarabel => {
                    // clarabel reads the structure matrix A = J_invᵀ.
                    let sol = self.clarabel.solve(
                        &self.state.structure_matrix(),
                        &w,
                        &self.t_min,
                        &self.t_max,
                        false,
                    );
                    self.tensions.copy_from_slice(&sol.tensions);
                    sol.status.is_feasible() || self.model == CableModel::Catenary
                }
            };
            let feasible = feasible
                && (self.model != CableModel::Catenary
                    || self.sag(robot, &pose, &w, options.method));
            if feasible {
                if options.margin {
                    let m = self.capacity_margin(&w);
                    result.margin = result.margin.map(|old| old.min(m));
                }
            } else {
                result.feasible = false;
                result.margin = None;
            }
            if result.wrench_closure {
                let zero = Vector6::zeros();
                result.wrench_closure = self.fast.is_feasible(
                    &self.state.jacobian,
                    &zero,
                    &self.closure_min,
                    &self.closure_max,
                );
            }
            note_interference(&mut result, robot, &pose, &self.state, options);
        }
        if !options.margin || result.margin.is_some_and(|m| !m.is_finite()) {
            result.margin = None;
        }
        // No pair of cables without a shared end point: no distance to report.
        if result.min_cable_distance.is_some_and(|d| !d.is_finite()) {
            result.min_cable_distance = None;
        }
        result
    }
}

/// Folds the interference at one orientation into `result` (when asked for).
fn note_interference(
    result: &mut PointResult,
    robot: &Robot,
    pose: &Pose,
    state: &CableState,
    options: &WorkspaceOptions,
) {
    if options.interference {
        let (d, through) = interference(robot, pose, state);
        result.min_cable_distance = result.min_cable_distance.map(|old| old.min(d));
        result.interference |= through || d < options.cable_diameter;
    }
}

/// Least distance between two cable segments that share no end point, and whether a cable
/// passes through the platform box, at `pose`.
pub fn interference(robot: &Robot, pose: &Pose, state: &CableState) -> (f64, bool) {
    let n = robot.n_cables();
    let mut best = f64::INFINITY;
    for i in 0..n {
        let (a0, a1) = (state.exit_point(robot, i), state.platform_points_world[i]);
        for j in (i + 1)..n {
            let (b0, b1) = (state.exit_point(robot, j), state.platform_points_world[j]);
            // Cables from one frame point (two pulleys at one corner) or to one platform point
            // share an end: skipped.
            let shared = (robot.cables[i].frame_point - robot.cables[j].frame_point).norm() < 1e-9;
            if shared || (a1 - b1).norm() < 1e-9 {
                continue;
            }
            best = best.min(segment_distance(&a0, &a1, &b0, &b1));
        }
    }
    // Cable through the box: test the segment in platform coordinates against the box, leaving
    // out the last millimetre at the attachment point (which lies on the box).
    let inv = pose.rotation.inverse();
    let half = robot.platform.size / 2.0;
    let c = robot.platform.box_center;
    let through = (0..n).any(|i| {
        let p0 = inv * (state.exit_point(robot, i) - pose.position) - c;
        let p1 = inv * (state.platform_points_world[i] - pose.position) - c;
        let len = (p1 - p0).norm();
        if len < 2e-3 {
            return false;
        }
        let p1 = p1 - (p1 - p0) * (1e-3 / len);
        segment_hits_box(&p0, &p1, &(half * (1.0 - 1e-6)))
    });
    (best, through)
}

/// Distance between segments `p0p1` and `q0q1` (closest points, Ericson §5.1.9).
pub fn segment_distance(
    p0: &Vector3<f64>,
    p1: &Vector3<f64>,
    q0: &Vector3<f64>,
    q1: &Vector3<f64>,
) -> f64 {
    let d1 = p1 - p0;
    let d2 = q1 - q0;
    let r = p0 - q0;
    let a = d1.dot(&d1);
    let e = d2.dot(&d2);
    let f = d2.dot(&r);
    let (s, t);
    if a <= 1e-18 && e <= 1e-18 {
        return r.norm();
    }
    if a <= 1e-18 {
        s = 0.0;
        t = (f / e).clamp(0.0, 1.0);
    } else {
        let c = d1.dot(&r);
        if e <= 1e-18 {
            t = 0.0;
            s = (-c / a).clamp(0.0, 1.0);
        } else {
            let b = d1.dot(&d2);
            let denom = a * e - b * b;
            let mut s0 = if denom > 1e-18 {
                ((b * f - c * e) / denom).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let mut t0 = (b * s0 + f) / e;
            if t0 < 0.0 {
                t0 = 0.0;
                s0 = (-c / a).clamp(0.0, 1.0);
            } else if t0 > 1.0 {
                t0 = 1.0;
                s0 = ((b - c) / a).clamp(0.0, 1.0);
            }
            s = s0;
            t = t0;
        }
    }
    ((p0 + d1 * s) - (q0 + d2 * t)).norm()
}

/// Whether segment `p0p1` meets the open box `|x| < half` (slab test).
pub fn segment_hits_box(p0: &Vector3<f64>, p1: &Vector3<f64>, half: &Vector3<f64>) -> bool {
    let d = p1 - p0;
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for k in 0..3 {
        if d[k].abs() < 1e-15 {
            if p0[k].abs() >= half[k] {
                return false;
            }
        } else {
            let a = (-half[k] - p0[k]) / d[k];
            let b = (half[k] - p0[k]) / d[k];
            let (lo, hi) = if a < b { (a, b) } else { (b, a) };
            t0 = t0.max(lo);
            t1 = t1.min(hi);
            if t0 >= t1 {
                return false;
            }
        }
    }
    true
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
    mut sink: impl FnMut(&[PointResult]) -> std::result::Result<(), E>,
) -> std::result::Result<WorkspaceSummary, E> {
    let start = Instant::now();
    let total = grid.len();
    let chunk = chunk.max(1);
    let mut summary = WorkspaceSummary {
        points: 0,
        feasible: 0,
        closure: 0,
        feasible_clear: 0,
        volume: 0.0,
        seconds: 0.0,
    };
    let mut buffer: Vec<PointResult> = Vec::with_capacity(chunk);
    let mut begin = 0;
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
        }
        sink(&buffer)?;
        begin = end;
        progress(begin);
    }
    summary.volume = summary.feasible as f64 * grid.cell_volume();
    summary.seconds = start.elapsed().as_secs_f64();
    Ok(summary)
}

/// One sample of a sweep along a line.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepSample {
    /// The coordinate along the swept axis, m.
    pub coordinate: f64,
    /// Tensions (`exact-qp`), N; the minimum-norm solution where infeasible, empty where the pose
    /// cannot be served at all (outside the frame, zero-length cable).
    pub tensions: Vec<f64>,
    /// Wrench feasible there.
    pub feasible: bool,
}

/// Tensions along a line through `pose`: the position's `axis` coordinate (0 = x, 1 = y, 2 = z)
/// runs over `[from, to]` in `samples` steps, orientation fixed, wrench from `wrench`.
pub fn sweep(
    robot: &Robot,
    pose: &Pose,
    axis: usize,
    from: f64,
    to: f64,
    samples: usize,
    wrench: WorkspaceWrench,
) -> Result<Vec<SweepSample>> {
    sweep_with_cable_model(
        robot,
        pose,
        axis,
        [from, to],
        samples,
        wrench,
        CableModel::Ideal,
    )
}

/// [`sweep`] with a cable model: for `catenary` the tensions are the sagging statics' larger end
/// forces and feasibility is theirs (`elastic` has the ideal tensions).
pub fn sweep_with_cable_model(
    robot: &Robot,
    pose: &Pose,
    axis: usize,
    [from, to]: [f64; 2],
    samples: usize,
    wrench: WorkspaceWrench,
    model: CableModel,
) -> Result<Vec<SweepSample>> {
    if axis > 2 {
        return Err(Error::Invalid(format!(
            "sweep axis must be 0, 1 or 2 (x, y, z), got {axis}"
        )));
    }
    if !(from.is_finite() && to.is_finite()) || samples < 2 {
        return Err(Error::Invalid(
            "a sweep needs a finite range and at least 2 samples".into(),
        ));
    }
    let (lo, hi) = robot.frame_bounds();
    let mut ev = PointEvaluator::new(robot);
    let mut out = Vec::with_capacity(samples);
    for k in 0..samples {
        let c = from + (to - from) * k as f64 / (samples - 1) as f64;
        let mut p = *pose;
        p.position[axis] = c;
        if !inside_box(robot, &p, &lo, &hi) || ev.packed.ik_into(&p, &mut ev.state).is_err() {
            out.push(SweepSample {
                coordinate: c,
                tensions: Vec::new(),
                feasible: false,
            });
            continue;
        }
        let w = wrench.at(robot, &p);
        let (status, _) = ev.fast.solve_into(
            &ev.state.jacobian,
            &w,
            &ev.t_min,
            &ev.t_max,
            FastMethod::ExactQp,
            &mut ev.tensions,
        );
        if model == CableModel::Catenary {
            let sag = ev.sagging.solve(
                robot,
                &ev.state,
                &p.position,
                &w,
                TensionMethod::ExactQp,
                &ev.tensions,
            );
            let feasible = sag.is_feasible();
            out.push(SweepSample {
                coordinate: c,
                tensions: if sag.tensions.len() == robot.n_cables() {
                    sag.tensions
                } else {
                    Vec::new()
                },
                feasible,
            });
            continue;
        }
        out.push(SweepSample {
            coordinate: c,
            tensions: ev.tensions.clone(),
            feasible: status == FastStatus::Feasible,
        });
    }
    Ok(out)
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
