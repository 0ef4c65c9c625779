//! A small front end to clarabel for the dense problems of this crate.
//!
//! Rows are added one cone block at a time as dense rows; [`ConicProblem::solve`] turns them into
//! clarabel's CSC form (`A x + s = b, s ∈ K`) and runs the interior-point method with tight
//! tolerances. Used where set-up cost does not matter (grasping, one-off checks); the hot tension
//! path keeps persistent solvers instead (see `tension::ClarabelTensionSolver`).

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use nalgebra::DMatrix;

/// The outcome of a conic solve.
#[derive(Debug, Clone, PartialEq)]
pub enum ConicOutcome {
    /// Optimal `x`.
    Solved(Vec<f64>),
    /// The constraints cannot all hold.
    Infeasible,
    /// The objective is unbounded below.
    Unbounded,
    /// The solver stopped for another reason.
    Failed(String),
}

enum Block {
    Zero(usize),
    Nonneg(usize),
    Soc(usize),
}

/// `min ½ xᵀ P x + qᵀ x` subject to blocks of rows `a x + s = b`, `s` in a cone.
pub struct ConicProblem {
    n: usize,
    p_diag: Vec<f64>,
    q: Vec<f64>,
    rows: Vec<Vec<f64>>,
    b: Vec<f64>,
    blocks: Vec<Block>,
}

impl ConicProblem {
    /// A problem in `n` variables with objective `½ Σ p_diag_i x_i² + qᵀx`.
    pub fn new(p_diag: Vec<f64>, q: Vec<f64>) -> Self {
        Self {
            n: q.len(),
            p_diag,
            q,
            rows: Vec::new(),
            b: Vec::new(),
            blocks: Vec::new(),
        }
    }

    fn push(&mut self, a: &DMatrix<f64>, b: &[f64]) {
        for r in 0..a.nrows() {
            self.rows.push(a.row(r).iter().copied().collect());
        }
        self.b.extend_from_slice(b);
    }

    /// `a x = b`.
    pub fn equal(&mut self, a: &DMatrix<f64>, b: &[f64]) {
        self.push(a, b);
        self.blocks.push(Block::Zero(a.nrows()));
    }

    /// `a x ≤ b` (row-wise).
    pub fn less_equal(&mut self, a: &DMatrix<f64>, b: &[f64]) {
        self.push(a, b);
        self.blocks.push(Block::Nonneg(a.nrows()));
    }

    /// `b − a x` in the second-order cone `{(t, u): ‖u‖ ≤ t}` (first row is `t`).
    pub fn second_order(&mut self, a: &DMatrix<f64>, b: &[f64]) {
        self.push(a, b);
        self.blocks.push(Block::Soc(a.nrows()));
    }

    /// Number of variables.
    pub fn n_variables(&self) -> usize {
        self.n
    }

    /// Runs clarabel.
    pub fn solve(&self) -> ConicOutcome {
        let n = self.n;
        let m = self.rows.len();
        let mut colptr = vec![0];
        let mut rowval = Vec::new();
        let mut nzval = Vec::new();
        for j in 0..n {
            for (i, row) in self.rows.iter().enumerate() {
                if row[j] != 0.0 {
                    rowval.push(i);
                    nzval.push(row[j]);
                }
            }
            colptr.push(rowval.len());
        }
        let a = CscMatrix::new(m, n, colptr, rowval, nzval);
        let mut pc = vec![0];
        let mut pr = Vec::new();
        let mut pv = Vec::new();
        for (j, &d) in self.p_diag.iter().enumerate() {
            if d != 0.0 {
                pr.push(j);
                pv.push(d);
            }
            pc.push(pr.len());
        }
        let p = CscMatrix::new(n, n, pc, pr, pv);
        let cones: Vec<SupportedConeT<f64>> = self
            .blocks
            .iter()
            .map(|b| match *b {
                Block::Zero(k) => SupportedConeT::ZeroConeT(k),
                Block::Nonneg(k) => SupportedConeT::NonnegativeConeT(k),
                Block::Soc(k) => SupportedConeT::SecondOrderConeT(k),
            })
            .collect();
        let mut settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .max_iter(300)
            .build()
            .unwrap_or_default();
        settings.tol_gap_abs = 1e-10;
        settings.tol_gap_rel = 1e-10;
        settings.tol_feas = 1e-10;
        let mut solver = match DefaultSolver::new(&p, &self.q, &a, &self.b, &cones, settings) {
            Ok(s) => s,
            Err(e) => return ConicOutcome::Failed(e.to_string()),
        };
        solver.solve();
        match solver.solution.status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => {
                ConicOutcome::Solved(solver.solution.x.clone())
            }
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
                ConicOutcome::Infeasible
            }
            SolverStatus::DualInfeasible | SolverStatus::AlmostDualInfeasible => {
                ConicOutcome::Unbounded
            }
            other => ConicOutcome::Failed(format!("{other:?}")),
        }
    }
}
