//! The smooth tension distribution: the minimum-norm tensions with a logarithmic barrier at the
//! limits, `min ½‖τ‖² − μ Σ_i [ln(τ_i − t_min,i) + ln(t_max,i − τ_i)]` subject to `Aτ = w`.
//!
//! The exact QP's optimum is continuous in the pose and the wrench but not smooth: where a cable
//! reaches a limit its active set changes and the tension's rate turns abruptly. A winch that
//! follows such tensions (its reference is `l / (1 + τ/EA)`) would need an infinite acceleration
//! at the kink. The barrier's minimiser is analytic wherever the feasible set has an interior, and
//! lies within about `δ = √μ` newtons of the exact optimum's shape: the kink becomes a bend some
//! `δ` wide. `δ` is [`SMOOTH_SHARE`] of the widest finite tension range (of `max(1 N, ‖A⁺w‖∞)`
//! when no cable has a finite t_max), so it does not change with the pose.
//!
//! In null-space coordinates (`τ = τ_p + Nλ`, N orthonormal, `τ_p ⟂ N`) the objective is
//! `½‖λ‖² − μ Σ_k ln(g_k·λ − b_k)` (one term per finite limit, its slack in newtons): strictly
//! convex, solved by Newton's method with a step that keeps every slack positive, from a strictly
//! interior start (the polygon's centroid for r = 2, the Chebyshev centre for other r). A feasible
//! set without an interior (a limit the wrench pins exactly) has no smooth solution: the exact
//! QP's answer is returned there.

use super::{FastStatus, FastTensionSolver};

/// The barrier's width `δ = √μ` as a share of the tension range.
pub const SMOOTH_SHARE: f64 = 0.02;
/// Newton iterations at most.
const MAX_NEWTON: usize = 100;

impl FastTensionSolver {
    /// The smooth tensions into `out` (constraints not yet built).
    pub(super) fn smooth_qp(
        &mut self,
        jac: &nalgebra::DMatrix<f64>,
        lo: &[f64],
        hi: &[f64],
        out: &mut [f64],
    ) -> FastStatus {
        let n = self.ns.n;
        let r = self.ns.r;
        // An interior start: the centroid of the feasible set (exact for r = 2, the Chebyshev
        // centre otherwise); an unbounded set (t_max = ∞) still has a centroid of its clipped
        // part, which is interior.
        let status = self.barycentric(jac, lo, hi, out);
        match status {
            FastStatus::Feasible | FastStatus::Unbounded => {}
            s => return s,
        }
        if r == 0 {
            return FastStatus::Feasible;
        }
        let mut lam = vec![0.0; r];
        if status == FastStatus::Unbounded && r == 2 {
            let c = self.poly.centroid();
            lam.copy_from_slice(&c);
        } else {
            for (j, l) in lam.iter_mut().enumerate() {
                *l = (0..n)
                    .map(|i| self.ns.nb(i, j) * (out[i] - self.ns.tp[i]))
                    .sum();
            }
        }
        let scale = self.smooth_scale(lo, hi);
        let mu = (SMOOTH_SHARE * scale).powi(2);
        if !self.slacks_positive(&lam, scale) || !self.newton(&mut lam, mu, scale) {
            // No interior (or a failed descent): the exact optimum.
            return self.qp_nonfast_or_fast(lo, hi, out);
        }
        self.lift(&lam, out);
        FastStatus::Feasible
    }

    /// The tension scale of the barrier: the widest finite range, else `max(1, ‖τ_p‖∞)`.
    fn smooth_scale(&self, lo: &[f64], hi: &[f64]) -> f64 {
        let range = lo
            .iter()
            .zip(hi)
            .filter(|(_, h)| h.is_finite())
            .map(|(l, h)| h - l)
            .fold(0.0f64, f64::max);
        if range > 0.0 {
            range
        } else {
            self.ns.tp[..self.ns.n]
                .iter()
                .fold(1.0f64, |m, t| m.max(t.abs()))
        }
    }

    /// Whether every constraint's slack at `lam` exceeds a relative 1e-9 of `scale`.
    fn slacks_positive(&self, lam: &[f64], scale: f64) -> bool {
        let c = &self.cons;
        (0..c.m).all(|k| slack(c, k, lam) > 1e-9 * scale)
    }

    /// Damped Newton on the barrier objective from the interior point `lam`; `false` if it did
    /// not converge. `F/μ` is self-concordant, so the damped step `1/(1 + λ̃)` (`λ̃²` the Newton
    /// decrement of `F/μ`) stays interior and descends without a line search, and the full step
    /// converges quadratically once `λ̃ < ¼` (Nesterov and Nemirovskii 1994): no function values
    /// are compared, so rounding cannot stall it.
    fn newton(&self, lam: &mut [f64], mu: f64, scale: f64) -> bool {
        let c = &self.cons;
        let r = c.r;
        let mut grad = vec![0.0; r];
        let mut hess = nalgebra::DMatrix::<f64>::zeros(r, r);
        for _ in 0..MAX_NEWTON {
            grad.copy_from_slice(lam);
            hess.fill_with_identity();
            for k in 0..c.m {
                let g = &c.g[k * r..(k + 1) * r];
                let s = slack(c, k, lam);
                if !(s > 0.0) {
                    return false;
                }
                for a in 0..r {
                    grad[a] -= mu * g[a] / s;
                    for b in 0..r {
                        hess[(a, b)] += mu * g[a] * g[b] / (s * s);
                    }
                }
            }
            let Some(chol) = hess.clone().cholesky() else {
                return false;
            };
            let step = chol.solve(&nalgebra::DVector::from_column_slice(&grad));
            // The Newton decrement² gᵀH⁻¹g (of F); ‖step‖² ≤ it since H ⪰ I.
            let dec: f64 = step.iter().zip(&grad).map(|(a, b)| a * b).sum();
            if !dec.is_finite() {
                return false;
            }
            if dec <= 1e-22 * scale * scale {
                return true;
            }
            let tilde = (dec / mu).sqrt();
            let alpha = if tilde < 0.25 {
                1.0
            } else {
                1.0 / (1.0 + tilde)
            };
            for a in 0..r {
                lam[a] -= alpha * step[a];
            }
        }
        false
    }
}

/// The slack `g_k·λ − b_k` of constraint `k` at `lam`, N.
fn slack(c: &super::Cons, k: usize, lam: &[f64]) -> f64 {
    let r = c.r;
    c.g[k * r..(k + 1) * r]
        .iter()
        .zip(lam)
        .map(|(a, b)| a * b)
        .sum::<f64>()
        - c.b[k]
}
