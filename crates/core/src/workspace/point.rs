//! One grid point's verdict: [`PointEvaluator`] keeps, per worker, the packed kinematics, the
//! fast and clarabel tension solvers and the sagging statics, and evaluates a position at every
//! orientation of the options: inside the frame, wrench feasible, the capacity margin and the
//! wrench closure (for ideal and elastic cables with the exact method: one factorisation and one
//! LP, [`FastTensionSolver::capacity_margin_and_closure`]), and the interference.

use nalgebra::{Vector3, Vector6};

use super::interference::interference;
use super::{FeasibilityMethod, PointResult, WorkspaceOptions};
use crate::cable::{CableModel, SaggingSolver};
use crate::kinematics::{CableState, PackedCables, FRAME_TOLERANCE};
use crate::pose::Pose;
use crate::robot::Robot;
use crate::tension::fast::{FastMethod, FastStatus, FastTensionSolver};
use crate::tension::{ClarabelTensionSolver, TensionMethod};

/// Per-worker buffers, for the robot it was made for.
pub struct PointEvaluator {
    pub(super) model: CableModel,
    pub(super) sagging: SaggingSolver,
    pub(super) packed: PackedCables,
    pub(super) state: CableState,
    pub(super) fast: FastTensionSolver,
    clarabel: ClarabelTensionSolver,
    pub(super) tensions: Vec<f64>,
    pub(super) t_min: Vec<f64>,
    pub(super) t_max: Vec<f64>,
    closure_min: Vec<f64>,
    closure_max: Vec<f64>,
}

impl PointEvaluator {
    /// Buffers for `robot` (ideal cables).
    pub fn new(robot: &Robot) -> Self {
        Self::with_cable_model(robot, CableModel::Ideal)
    }

    /// Buffers for `robot` with a cable model: `catenary` judges feasibility by the sagging
    /// statics ([`crate::cable::sagging`]: the larger end force of each catenary within the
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
            collision: false,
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
                note_collision(&mut result, robot, &pose, &self.state, options);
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
            note_collision(&mut result, robot, &pose, &self.state, options);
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

/// Marks `result` when anything collides with the room's obstacles at this orientation.
fn note_collision(
    result: &mut PointResult,
    robot: &Robot,
    pose: &Pose,
    state: &CableState,
    options: &WorkspaceOptions,
) {
    if !options.room.is_empty() && !result.collision {
        result.collision = !crate::room::is_free(robot, pose, state, &options.room);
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
