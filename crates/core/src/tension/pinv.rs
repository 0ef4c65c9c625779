//! The Moore–Penrose solution `τ = A⁺ w` (seed §4.4, "Method 1").
//!
//! Computed from the SVD of the structure matrix `A` (6×N) with singular values below
//! `1e-10 σ_max` dropped, so a rank-deficient `A` still gives finite numbers (and the least-squares
//! wrench, which the caller reports as singular).

use nalgebra::{DMatrix, Vector6};

use super::{equality_residual, TensionMethod, TensionSolution, TensionStatus, LIMIT_TOLERANCE};

/// `τ = A⁺ w`, with the cables outside `[t_min, t_max]` flagged in the status.
pub fn pinv_tensions(
    structure: &DMatrix<f64>,
    wrench: &Vector6<f64>,
    t_min: &[f64],
    t_max: &[f64],
) -> TensionSolution {
    let tensions = pinv_solve(structure, wrench);
    let outside: Vec<usize> = tensions
        .iter()
        .enumerate()
        .filter(|(i, t)| **t < t_min[*i] - LIMIT_TOLERANCE || **t > t_max[*i] + LIMIT_TOLERANCE)
        .map(|(i, _)| i + 1)
        .collect();
    let residual = equality_residual(structure, &tensions, wrench);
    let status = if outside.is_empty() {
        TensionStatus::Feasible
    } else {
        TensionStatus::OutsideLimits { cables: outside }
    };
    let objective = tensions.iter().map(|t| t * t).sum();
    TensionSolution {
        tensions,
        status,
        residual,
        method: TensionMethod::Pinv,
        objective,
    }
}

/// `A⁺ w` by SVD; finite for any finite `A` and `w`.
pub fn pinv_solve(structure: &DMatrix<f64>, wrench: &Vector6<f64>) -> Vec<f64> {
    // The SVD's iteration does not end on NaN: never feed it one.
    if !(structure.iter().all(|x| x.is_finite()) && wrench.iter().all(|x| x.is_finite())) {
        return vec![0.0; structure.ncols()];
    }
    let svd = structure.clone().svd(true, true);
    let smax = svd.singular_values.max();
    let eps = (1e-10 * smax).max(f64::MIN_POSITIVE);
    let w = nalgebra::DVector::from_column_slice(wrench.as_slice());
    match svd.solve(&w, eps) {
        Ok(t) if t.iter().all(|x| x.is_finite()) => t.iter().copied().collect(),
        _ => vec![0.0; structure.ncols()],
    }
}
