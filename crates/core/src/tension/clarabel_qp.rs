//! `qp` and `lp` with the clarabel interior-point solver, kept set up between calls.
//!
//! Both are conic programs in clarabel's form `min ½xᵀPx + qᵀx, A x + s = b, s ∈ K` with
//! `x = τ`: six equality rows `J_invᵀ τ = w` (zero cone), then `−τ ≤ −t_min` and, for the cables
//! with a finite maximum, `τ ≤ t_max` (non-negative cone). `qp` has `P = 2I, q = 0`; `lp` has
//! `P = 0, q = 1`. The sparsity pattern depends only on N and on which maxima are finite, so a
//! solver built once is reused: later calls only overwrite the values of `A` and `b`
//! (`update_A`, `update_b`; presolve is off so that updates are allowed).

use std::collections::HashMap;

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use nalgebra::{DMatrix, Vector6};

use super::pinv::pinv_solve;
use super::{equality_residual, TensionMethod, TensionSolution, TensionStatus};

#[derive(Clone, PartialEq, Eq, Hash)]
struct Key {
    lp: bool,
    finite_max: Vec<bool>,
}

/// Persistent clarabel solvers for `qp` and `lp`, one per problem shape.
#[derive(Default)]
pub struct ClarabelTensionSolver {
    solvers: HashMap<Key, DefaultSolver<f64>>,
}

fn settings() -> DefaultSettings<f64> {
    let mut s = DefaultSettingsBuilder::default()
        .verbose(false)
        .presolve_enable(false)
        .max_iter(200)
        .build()
        .unwrap_or_default();
    s.tol_gap_abs = 1e-10;
    s.tol_gap_rel = 1e-10;
    s.tol_feas = 1e-10;
    s.tol_ktratio = 1e-8;
    s
}

/// Values of the constraint matrix, column by column, in the order of its sparsity pattern.
fn a_values(structure: &DMatrix<f64>, finite_max: &[bool]) -> Vec<f64> {
    let n = structure.ncols();
    let mut nz = Vec::with_capacity(8 * n);
    for (j, &fm) in finite_max.iter().enumerate() {
        for k in 0..6 {
            nz.push(structure[(k, j)]);
        }
        nz.push(-1.0);
        if fm {
            nz.push(1.0);
        }
    }
    nz
}

fn a_matrix(structure: &DMatrix<f64>, finite_max: &[bool]) -> CscMatrix<f64> {
    let n = structure.ncols();
    let n_max = finite_max.iter().filter(|&&f| f).count();
    let m = 6 + n + n_max;
    let mut colptr = vec![0];
    let mut rowval = Vec::new();
    let mut max_row = 6 + n;
    for (j, &fm) in finite_max.iter().enumerate() {
        rowval.extend(0..6);
        rowval.push(6 + j);
        if fm {
            rowval.push(max_row);
            max_row += 1;
        }
        colptr.push(rowval.len());
    }
    CscMatrix::new(m, n, colptr, rowval, a_values(structure, finite_max))
}

fn b_vector(wrench: &Vector6<f64>, t_min: &[f64], t_max: &[f64]) -> Vec<f64> {
    let mut b: Vec<f64> = wrench.iter().copied().collect();
    b.extend(t_min.iter().map(|t| -t));
    b.extend(t_max.iter().copied().filter(|t| t.is_finite()));
    b
}

impl ClarabelTensionSolver {
    /// A solver cache with nothing built yet.
    pub fn new() -> Self {
        Self::default()
    }

    /// Solves `qp` (`lp = false`) or `lp` (`lp = true`) for structure matrix `A` (6×N).
    pub fn solve(
        &mut self,
        structure: &DMatrix<f64>,
        wrench: &Vector6<f64>,
        t_min: &[f64],
        t_max: &[f64],
        lp: bool,
    ) -> TensionSolution {
        let n = structure.ncols();
        let method = if lp {
            TensionMethod::Lp
        } else {
            TensionMethod::Qp
        };
        let finite_max: Vec<bool> = t_max.iter().map(|t| t.is_finite()).collect();
        let key = Key {
            lp,
            finite_max: finite_max.clone(),
        };
        let b = b_vector(wrench, t_min, t_max);
        let solver = match self.solvers.get_mut(&key) {
            Some(solver) => {
                let updated = solver
                    .update_A(&a_values(structure, &finite_max))
                    .and_then(|()| solver.update_b(&b));
                if updated.is_err() {
                    self.solvers.remove(&key);
                    return self.solve(structure, wrench, t_min, t_max, lp);
                }
                solver
            }
            None => match build(structure, &finite_max, &b, lp) {
                Ok(solver) => self.solvers.entry(key).or_insert(solver),
                Err(reason) => return failed(structure, wrench, method, reason.to_string()),
            },
        };
        solver.solve();
        let status = solver.solution.status;
        let x = solver.solution.x.clone();
        match status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => {
                // Interior-point iterates sit a hair inside or outside the bounds; clip to them
                // (the equality residual, reported, stays at the solver's tolerance).
                let tensions: Vec<f64> = x
                    .iter()
                    .enumerate()
                    .map(|(i, &t)| t.max(t_min[i]).min(t_max[i]))
                    .collect();
                let objective = if lp {
                    tensions.iter().sum()
                } else {
                    tensions.iter().map(|t| t * t).sum()
                };
                let residual = equality_residual(structure, &tensions, wrench);
                TensionSolution {
                    tensions,
                    status: TensionStatus::Feasible,
                    residual,
                    method,
                    objective,
                }
            }
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
                let tensions = pinv_solve(structure, wrench);
                let residual = equality_residual(structure, &tensions, wrench);
                TensionSolution {
                    objective: objective_of(&tensions, lp),
                    tensions,
                    status: TensionStatus::Infeasible {
                        reason: format!(
                            "no tensions within the limits balance the wrench ({n} cables); lower the load or widen the limits"
                        ),
                    },
                    residual,
                    method,
                }
            }
            other => failed(
                structure,
                wrench,
                method,
                format!("clarabel stopped: {other:?}"),
            ),
        }
    }
}

fn objective_of(tensions: &[f64], lp: bool) -> f64 {
    if lp {
        tensions.iter().sum()
    } else {
        tensions.iter().map(|t| t * t).sum()
    }
}

fn failed(
    structure: &DMatrix<f64>,
    wrench: &Vector6<f64>,
    method: TensionMethod,
    reason: String,
) -> TensionSolution {
    let tensions = pinv_solve(structure, wrench);
    let residual = equality_residual(structure, &tensions, wrench);
    TensionSolution {
        objective: objective_of(&tensions, method == TensionMethod::Lp),
        tensions,
        status: TensionStatus::SolverFailed { reason },
        residual,
        method,
    }
}

fn build(
    structure: &DMatrix<f64>,
    finite_max: &[bool],
    b: &[f64],
    lp: bool,
) -> Result<DefaultSolver<f64>, clarabel::solver::SolverError> {
    let n = structure.ncols();
    let n_max = finite_max.iter().filter(|&&f| f).count();
    let p = if lp {
        CscMatrix::zeros((n, n))
    } else {
        let mut p = CscMatrix::identity(n);
        p.nzval.iter_mut().for_each(|v| *v = 2.0);
        p
    };
    let q = if lp { vec![1.0; n] } else { vec![0.0; n] };
    let a = a_matrix(structure, finite_max);
    let cones = [
        SupportedConeT::ZeroConeT(6),
        SupportedConeT::NonnegativeConeT(n + n_max),
    ];
    DefaultSolver::new(&p, &q, &a, b, &cones, settings())
}
