//! Tension distribution (seed §4.4): cable tensions `τ` with `J_invᵀ τ = w` within the limits.
//!
//! Every method returns a [`TensionSolution`]: the tensions, a [`TensionStatus`] (feasible,
//! infeasible with the reason, singular, solver failure), the equality residual `‖J_invᵀ τ − w‖`
//! and the objective value. Infeasibility is a status, never an error. A [`TensionSolver`] keeps the
//! set-up of the iterative solvers between calls (persistent clarabel solvers whose data are
//! updated in place), so the viewer and the workspace tools can call it thousands of times.
//!
//! Methods:
//! - `pinv`: the Moore–Penrose solution `τ = A⁺ w` (minimum norm, limits ignored; cables outside
//!   their limits are flagged).
//! - `qp`: `min ‖τ‖²` subject to `A τ = w`, `t_min ≤ τ ≤ t_max` (clarabel).
//! - `lp`: `min Σ τ_i`, same constraints (clarabel). Its optimum is often not unique: at the seed's
//!   home pose a whole edge of the feasible polygon is optimal, so compare objectives, not tensions.
//! - `exact-qp`, `exact-lp` (the default is `exact-qp`): the same optima computed exactly and
//!   without a general solver (module [`fast`]: the feasible polygon in null-space coordinates for
//!   r = N − 6 = 2, a dual active-set QP and a bounded simplex for other r), about 100× faster
//!   than clarabel.
//! - `barycentric`: the centroid of the feasible polygon (r = 2), the tensions farthest from the
//!   limits; undefined (status `unbounded`) when some `t_max` is infinite.
//! - `closed-form`, `improved-closed-form`: Pott's closed-form methods; fast but conservative:
//!   status `method-failed` where they find nothing although the exact methods do.

mod clarabel_qp;
pub mod fast;
mod pinv;

use std::fmt;
use std::str::FromStr;

use nalgebra::{DMatrix, Vector6};
use serde::{Deserialize, Serialize};

use super::error::{Error, Result};
use super::kinematics::{conditioning, CableState};
use super::robot::Robot;
use super::wrench::Wrench;

pub use clarabel_qp::ClarabelTensionSolver;
pub use pinv::pinv_tensions;

/// Tolerance on the limits when judging a solution feasible, N.
pub const LIMIT_TOLERANCE: f64 = 1e-7;

/// How to pick the tensions among all that balance the wrench.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TensionMethod {
    /// Moore–Penrose pseudo-inverse (limits only checked).
    Pinv,
    /// Minimum-norm tensions within the limits (clarabel interior point).
    Qp,
    /// Minimum-sum tensions within the limits (clarabel interior point).
    Lp,
    /// Exact minimum-norm tensions within the limits (fast null-space / active-set solver).
    ExactQp,
    /// Exact minimum-sum tensions within the limits (fast null-space / simplex solver).
    ExactLp,
    /// Minimum-norm tensions with a log barrier at the limits: smooth along a motion (no
    /// active-set kinks), what a winch can follow.
    SmoothQp,
    /// Centroid of the feasible set in null-space coordinates (farthest from the limits).
    Barycentric,
    /// Pott's closed form around the middle of the limits (conservative).
    ClosedForm,
    /// Pott's improved closed form (fixes violating cables at their limits; conservative).
    ImprovedClosedForm,
}

impl TensionMethod {
    /// All methods, in the order the UI lists them.
    pub const ALL: &'static [TensionMethod] = &[
        TensionMethod::ExactQp,
        TensionMethod::ExactLp,
        TensionMethod::SmoothQp,
        TensionMethod::Barycentric,
        TensionMethod::ClosedForm,
        TensionMethod::ImprovedClosedForm,
        TensionMethod::Pinv,
        TensionMethod::Qp,
        TensionMethod::Lp,
    ];

    /// The default method: `exact-qp`.
    pub const DEFAULT: TensionMethod = TensionMethod::ExactQp;

    /// The name used on the command line and in files.
    pub fn name(self) -> &'static str {
        match self {
            TensionMethod::Pinv => "pinv",
            TensionMethod::Qp => "qp",
            TensionMethod::Lp => "lp",
            TensionMethod::ExactQp => "exact-qp",
            TensionMethod::ExactLp => "exact-lp",
            TensionMethod::SmoothQp => "smooth-qp",
            TensionMethod::Barycentric => "barycentric",
            TensionMethod::ClosedForm => "closed-form",
            TensionMethod::ImprovedClosedForm => "improved-closed-form",
        }
    }

    /// One line on what the method does.
    pub fn description(self) -> &'static str {
        match self {
            TensionMethod::Pinv => "Moore-Penrose pseudo-inverse, limits only checked",
            TensionMethod::Qp => "min |tau|^2 within the limits (clarabel)",
            TensionMethod::Lp => "min sum(tau) within the limits (clarabel)",
            TensionMethod::ExactQp => "min |tau|^2 within the limits, exact and fast",
            TensionMethod::ExactLp => "min sum(tau) within the limits, exact and fast",
            TensionMethod::SmoothQp => {
                "min |tau|^2 with a log barrier at the limits: smooth along a motion"
            }
            TensionMethod::Barycentric => "centroid of the feasible set, farthest from the limits",
            TensionMethod::ClosedForm => "Pott's closed form (conservative)",
            TensionMethod::ImprovedClosedForm => "Pott's improved closed form (conservative)",
        }
    }
}

impl fmt::Display for TensionMethod {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for TensionMethod {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        TensionMethod::ALL
            .iter()
            .copied()
            .find(|m| m.name() == s)
            .ok_or_else(|| {
                let names: Vec<&str> = TensionMethod::ALL.iter().map(|m| m.name()).collect();
                Error::Invalid(format!(
                    "unknown tension method '{s}'; choose one of {}",
                    names.join(", ")
                ))
            })
    }
}

/// What became of a tension distribution.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum TensionStatus {
    /// The tensions balance the wrench and respect every limit.
    Feasible,
    /// The pseudo-inverse balances the wrench but these cables (1-based) are outside their limits.
    OutsideLimits {
        /// Cables whose tension is below its minimum or above its maximum.
        cables: Vec<usize>,
    },
    /// No tensions within the limits balance the wrench.
    Infeasible {
        /// Why, in words.
        reason: String,
    },
    /// `J_inv` has rank < 6 at this pose: the cables cannot balance a general wrench.
    Singular {
        /// The rank of `J_inv`.
        rank: usize,
    },
    /// A conservative (closed-form) method found nothing within the limits, although tensions
    /// within the limits exist: use an exact method.
    MethodFailed {
        /// Why, in words.
        reason: String,
    },
    /// The feasible set is unbounded, so the method's choice is undefined (barycentric with an
    /// infinite `t_max`); the tensions are the minimum-norm feasible ones.
    Unbounded {
        /// Why, in words.
        reason: String,
    },
    /// The solver stopped without an answer (iteration limit, numerical trouble).
    SolverFailed {
        /// What the solver said.
        reason: String,
    },
}

impl TensionStatus {
    /// True for [`TensionStatus::Feasible`].
    pub fn is_feasible(&self) -> bool {
        matches!(self, TensionStatus::Feasible)
    }

    /// A short word: `feasible`, `outside-limits`, `infeasible`, `singular`, `solver-failed`.
    pub fn kind(&self) -> &'static str {
        match self {
            TensionStatus::Feasible => "feasible",
            TensionStatus::OutsideLimits { .. } => "outside-limits",
            TensionStatus::Infeasible { .. } => "infeasible",
            TensionStatus::Singular { .. } => "singular",
            TensionStatus::SolverFailed { .. } => "solver-failed",
            TensionStatus::MethodFailed { .. } => "method-failed",
            TensionStatus::Unbounded { .. } => "unbounded",
        }
    }
}

impl fmt::Display for TensionStatus {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TensionStatus::Feasible => write!(f, "feasible"),
            TensionStatus::OutsideLimits { cables } => write!(
                f,
                "outside limits: cable{} {}",
                if cables.len() > 1 { "s" } else { "" },
                cables
                    .iter()
                    .map(ToString::to_string)
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            TensionStatus::Infeasible { reason } => write!(f, "infeasible: {reason}"),
            TensionStatus::Singular { rank } => {
                write!(f, "singular: J_inv has rank {rank} < 6 at this pose")
            }
            TensionStatus::SolverFailed { reason } => write!(f, "solver failed: {reason}"),
            TensionStatus::MethodFailed { reason } => write!(f, "method failed: {reason}"),
            TensionStatus::Unbounded { reason } => write!(f, "unbounded: {reason}"),
        }
    }
}

/// The answer of a tension distribution method.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TensionSolution {
    /// Cable tensions, N, cables 1..N (finite even when infeasible: then the best the method had).
    pub tensions: Vec<f64>,
    /// Feasible or why not.
    pub status: TensionStatus,
    /// `‖J_invᵀ τ − w‖`, in N and N·m together.
    pub residual: f64,
    /// The method that produced it.
    pub method: TensionMethod,
    /// The method's objective: `‖τ‖²` for pinv and qp, `Σ τ` for lp (N², N).
    pub objective: f64,
}

impl TensionSolution {
    /// Cables (1-based) whose tension lies outside `robot`'s limits by more than `tol`.
    pub fn cables_outside_limits(&self, robot: &Robot, tol: f64) -> Vec<usize> {
        outside_limits(&self.tensions, robot, tol)
    }
}

/// Cables (1-based) whose tension in `tensions` is outside `robot`'s limits by more than `tol`.
pub fn outside_limits(tensions: &[f64], robot: &Robot, tol: f64) -> Vec<usize> {
    tensions
        .iter()
        .zip(&robot.cables)
        .enumerate()
        .filter(|(_, (t, c))| !c.limits.contains(**t, tol))
        .map(|(i, _)| i + 1)
        .collect()
}

/// `‖A τ − w‖`.
pub fn equality_residual(structure: &DMatrix<f64>, tensions: &[f64], wrench: &Vector6<f64>) -> f64 {
    let mut r = -*wrench;
    for (j, t) in tensions.iter().enumerate() {
        for k in 0..6 {
            r[k] += structure[(k, j)] * t;
        }
    }
    r.norm()
}

/// `‖J_invᵀ τ − w‖` from `J_inv` itself (N×6, column-major: each wrench component is one
/// contiguous column's dot product with `τ`), without forming the transpose.
fn equality_residual_columns(jacobian: &DMatrix<f64>, tensions: &[f64], w: &Vector6<f64>) -> f64 {
    let n = tensions.len();
    let data = jacobian.as_slice();
    (0..6)
        .map(|k| {
            let column = &data[k * n..(k + 1) * n];
            let aw: f64 = column.iter().zip(tensions).map(|(a, t)| a * t).sum();
            (aw - w[k]).powi(2)
        })
        .sum::<f64>()
        .sqrt()
}

/// The fast solver of `method`, if it has one.
pub(crate) fn fast_method(method: TensionMethod) -> Option<fast::FastMethod> {
    match method {
        TensionMethod::ExactQp => Some(fast::FastMethod::ExactQp),
        TensionMethod::ExactLp => Some(fast::FastMethod::ExactLp),
        TensionMethod::SmoothQp => Some(fast::FastMethod::SmoothQp),
        TensionMethod::Barycentric => Some(fast::FastMethod::Barycentric),
        TensionMethod::ClosedForm => Some(fast::FastMethod::ClosedForm),
        TensionMethod::ImprovedClosedForm => Some(fast::FastMethod::ImprovedClosedForm),
        TensionMethod::Pinv | TensionMethod::Qp | TensionMethod::Lp => None,
    }
}

/// The largest equality residual `‖J_invᵀ τ − w‖` a feasible result may have: `1e-6` relative to
/// the size of the wrench and of the tensions (and at least 1e-6 N).
pub fn residual_tolerance(wrench: &Vector6<f64>, tensions: &[f64]) -> f64 {
    let t = tensions.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    1e-6 * (1.0 + wrench.norm().max(t))
}

/// A tension solver that keeps its set-up between calls.
#[derive(Default)]
pub struct TensionSolver {
    clarabel: ClarabelTensionSolver,
    fast: Option<fast::FastTensionSolver>,
}

impl TensionSolver {
    /// A solver with nothing set up yet.
    pub fn new() -> Self {
        Self::default()
    }

    /// Solves for the tensions that balance `wrench` at the pose `cables` describes, with the
    /// limits of `robot`'s cables.
    pub fn solve(
        &mut self,
        robot: &Robot,
        cables: &CableState,
        wrench: &Wrench,
        method: TensionMethod,
    ) -> Result<TensionSolution> {
        let n = robot.n_cables();
        if cables.n_cables() != n {
            return Err(Error::WrongCount {
                what: "cable state".into(),
                expected: n,
                got: cables.n_cables(),
            });
        }
        let w = wrench.to_vector();
        if !w.iter().all(|x| x.is_finite()) {
            return Err(Error::Invalid(
                "the wrench has a non-finite component".into(),
            ));
        }
        let t_min = robot.tension_min();
        let t_max = robot.tension_max();
        Ok(self.solve_with_limits(&cables.jacobian, &w, &t_min, &t_max, method))
    }

    /// The same solve for a given `J_inv` (N×6) and limits (the sagging-cable statics call it
    /// with the catenaries' end directions and limits shifted by the cables' weight). The wrench
    /// and limits must be finite (`t_max` may be infinite) and sized to `jacobian`.
    pub fn solve_with_limits(
        &mut self,
        jacobian: &DMatrix<f64>,
        w: &Vector6<f64>,
        t_min: &[f64],
        t_max: &[f64],
        method: TensionMethod,
    ) -> TensionSolution {
        let mut solution = match method {
            TensionMethod::Pinv => pinv_tensions(&jacobian.transpose(), w, t_min, t_max),
            TensionMethod::Qp | TensionMethod::Lp => self.clarabel.solve(
                &jacobian.transpose(),
                w,
                t_min,
                t_max,
                method == TensionMethod::Lp,
            ),
            TensionMethod::ExactQp
            | TensionMethod::ExactLp
            | TensionMethod::SmoothQp
            | TensionMethod::Barycentric
            | TensionMethod::ClosedForm
            | TensionMethod::ImprovedClosedForm => {
                self.solve_fast(jacobian, w, t_min, t_max, method)
            }
        };
        solution.method = method;
        // A result that does not balance the wrench is never feasible, whatever the method said
        // (the pseudo-inverse at a singular pose returns the least-squares tensions).
        let tolerance = residual_tolerance(w, &solution.tensions);
        // NaN counts as unbalanced.
        let unbalanced = solution.residual.is_nan() || solution.residual > tolerance;
        if unbalanced
            && matches!(
                solution.status,
                TensionStatus::Feasible | TensionStatus::OutsideLimits { .. }
            )
        {
            solution.status = TensionStatus::Infeasible {
                reason: format!(
                    "the tensions leave a residual of {:.3e} (tolerance {tolerance:.1e}): no tensions balance the wrench here",
                    solution.residual
                ),
            };
        }
        // Only a failed solve needs the (SVD-priced) rank test: report a singular J_inv as such.
        // The rank is always the one of `kinematics::conditioning` (one rank, one threshold, as
        // `solve --json` prints it).
        if !solution.status.is_feasible() {
            let cond = conditioning(jacobian);
            if cond.is_singular() {
                solution.status = TensionStatus::Singular { rank: cond.rank };
            } else if matches!(solution.status, TensionStatus::Singular { .. }) {
                // The fast elimination declined a matrix the SVD finds of full rank (nearly
                // singular): answer with the interior-point solver instead of a wrong rank.
                let lp = method == TensionMethod::ExactLp || method == TensionMethod::Lp;
                let mut fallback = self
                    .clarabel
                    .solve(&jacobian.transpose(), w, t_min, t_max, lp);
                fallback.method = method;
                if fallback.status.is_feasible()
                    && (fallback.residual.is_nan()
                        || fallback.residual > residual_tolerance(w, &fallback.tensions))
                {
                    fallback.status = TensionStatus::Infeasible {
                        reason: format!(
                            "the tensions leave a residual of {:.3e}: no tensions balance the wrench here",
                            fallback.residual
                        ),
                    };
                }
                solution = fallback;
            }
        }
        solution
    }
}

impl TensionSolver {
    /// [`TensionSolver::solve_with_limits`] with the tensions written to `tensions` (length N):
    /// the same tensions and status, and no allocation when a fast method (exact-qp, exact-lp,
    /// the closed forms) finds a balanced feasible answer, a batch's common case. Anything else
    /// (infeasible, singular, an unbalanced result, pinv, clarabel) takes the full path.
    pub fn solve_with_limits_into(
        &mut self,
        jacobian: &DMatrix<f64>,
        w: &Vector6<f64>,
        t_min: &[f64],
        t_max: &[f64],
        method: TensionMethod,
        tensions: &mut [f64],
    ) -> TensionStatus {
        if let Some(fast_method) = fast_method(method) {
            let n = jacobian.nrows();
            let solver = self
                .fast
                .get_or_insert_with(|| fast::FastTensionSolver::new(n));
            let (status, _) = solver.solve_into(jacobian, w, t_min, t_max, fast_method, tensions);
            if status == fast::FastStatus::Feasible {
                let residual = equality_residual_columns(jacobian, tensions, w);
                // The test of `solve_with_limits` (NaN counts as unbalanced).
                if residual <= residual_tolerance(w, tensions) {
                    return TensionStatus::Feasible;
                }
            }
        }
        let solution = self.solve_with_limits(jacobian, w, t_min, t_max, method);
        tensions.copy_from_slice(&solution.tensions);
        solution.status
    }

    fn solve_fast(
        &mut self,
        jacobian: &DMatrix<f64>,
        w: &Vector6<f64>,
        t_min: &[f64],
        t_max: &[f64],
        method: TensionMethod,
    ) -> TensionSolution {
        let n = jacobian.nrows();
        let fast_method = fast_method(method).unwrap_or(fast::FastMethod::ExactQp);
        let solver = self
            .fast
            .get_or_insert_with(|| fast::FastTensionSolver::new(n));
        let out = solver.solve(jacobian, w, t_min, t_max, fast_method);
        let tensions: Vec<f64> = out.tensions.iter().copied().collect();
        let status = match out.status {
            fast::FastStatus::Feasible => TensionStatus::Feasible,
            fast::FastStatus::Infeasible => TensionStatus::Infeasible {
                reason: format!(
                    "no tensions within the limits balance the wrench ({n} cables); lower the load or widen the limits"
                ),
            },
            fast::FastStatus::MethodFailed => TensionStatus::MethodFailed {
                reason: format!(
                    "{} found no tensions within the limits, but they exist; use exact-qp",
                    method.name()
                ),
            },
            fast::FastStatus::Singular => TensionStatus::Singular {
                rank: conditioning(jacobian).rank,
            },
            fast::FastStatus::Unbounded => TensionStatus::Unbounded {
                reason: "the feasible set is unbounded (a tension maximum is infinite), so it has no centroid; set --tension-max".into(),
            },
        };
        let objective = if method == TensionMethod::ExactLp {
            tensions.iter().sum()
        } else {
            tensions.iter().map(|t| t * t).sum()
        };
        TensionSolution {
            residual: equality_residual_columns(jacobian, &tensions, w),
            tensions,
            status,
            method,
            objective,
        }
    }
}

/// One-off solve with a fresh [`TensionSolver`].
pub fn solve_tensions(
    robot: &Robot,
    cables: &CableState,
    wrench: &Wrench,
    method: TensionMethod,
) -> Result<TensionSolution> {
    TensionSolver::new().solve(robot, cables, wrench, method)
}
