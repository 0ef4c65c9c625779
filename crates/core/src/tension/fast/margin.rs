//! The capacity margin as one LP: the largest `s` such that some tensions within the shrunken
//! limits `t_min + s ≤ τ ≤ t_max − s` solve `J_invᵀ τ = w`.
//!
//! How it works: with the factorisation of the other methods every solution is `τ = τ_p + Nλ`
//! (`N` orthonormal, n×r), so the margin is `max s` over `(λ, s)` subject to one row per finite
//! limit, `N_i λ − s ≥ t_min,i − τ_p,i` and `−N_i λ − s ≥ τ_p,i − t_max,i`: a dense LP in r + 1
//! variables ([`crate::lp::DenseLp`], dual simplex) instead of a bisection on the feasibility
//! test. A cable whose null-space row vanishes has its tension fixed at `τ_p,i` and bounds `s` by
//! its distances to its limits directly. When every maximum is infinite and the box decided
//! (some `|λ_k|` on it) while some null-space direction raises every free tension (`max t` with
//! `N_i λ ≥ t`, `|λ|∞ ≤ 1`, is positive: a second LP of the same size), the margin is the cap. The box of the LP: `0 ≤ s ≤ cap` (slightly below 0, by
//! the solver's feasibility tolerance, so that a pose feasible within that tolerance has margin
//! 0 rather than none) and `|λ_k| ≤ L`, with `L` the bound on `‖τ‖` that every t_max finite gives
//! (`‖λ‖ ≤ ‖τ‖` because `τ_p ⟂ N`), so the box never decides; with an infinite t_max, `L` is the
//! solver's first clipping square `1e4·S`. Robots with more than 21 cables (more LP variables than
//! [`crate::lp::MAX_VARS`]) and the (never seen) iteration cap fall back to a bisection to
//! 1e-9 of the cap on the exact feasibility test.

// `!(x > tol)` on purpose: unlike `x <= tol` it is also true for NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use nalgebra::{DMatrix, Vector6};

use super::{FastTensionSolver, FIXED_TOL};
use crate::lp::{DenseLp, LpStatus, MAX_VARS};

/// Least `t` with `N_i λ ≥ t` for every free cable (`|λ|∞ ≤ 1`) that counts as a direction
/// raising every tension.
const CLOSURE_TOL: f64 = 1e-9;

impl FastTensionSolver {
    /// The capacity margin (N) at `jacobian` = J_inv (N×6) and `wrench`: the largest `s` in
    /// `[0, cap]` such that some τ with `t_min + s ≤ τ ≤ t_max − s` satisfies `J_invᵀ τ = wrench`.
    /// `None` when the tensions are infeasible even at `s = 0`, the structure matrix is
    /// rank-deficient, or the input is invalid (see [`FastTensionSolver::solve`]).
    pub fn capacity_margin(
        &mut self,
        jacobian: &DMatrix<f64>,
        wrench: &Vector6<f64>,
        t_min: &[f64],
        t_max: &[f64],
        cap: f64,
    ) -> Option<f64> {
        if !(cap >= 0.0) {
            return None;
        }
        self.prepare(jacobian, wrench, t_min, t_max, false).ok()?;
        self.margin_of_factor(jacobian, wrench, t_min, t_max, cap)
    }

    /// [`FastTensionSolver::capacity_margin`] and the wrench closure of `jacobian` (some τ ≥ 1
    /// with `J_invᵀ τ = 0`: the cables can resist any wrench with enough pretension) from one
    /// factorisation; the closure is false for a rank-deficient matrix or invalid input.
    pub fn capacity_margin_and_closure(
        &mut self,
        jacobian: &DMatrix<f64>,
        wrench: &Vector6<f64>,
        t_min: &[f64],
        t_max: &[f64],
        cap: f64,
    ) -> (Option<f64>, bool) {
        if !(cap >= 0.0) || self.prepare(jacobian, wrench, t_min, t_max, false).is_err() {
            return (None, false);
        }
        let margin = self.margin_of_factor(jacobian, wrench, t_min, t_max, cap);
        // A column of J_inv of one strict sign (all cables pulling up, say) makes `J_invᵀ τ = 0`
        // impossible for τ > 0: no LP needed.
        let n = jacobian.nrows();
        let one_signed = (0..6).any(|c| {
            let col = &jacobian.as_slice()[c * n..(c + 1) * n];
            col.iter().all(|&x| x > 0.0) || col.iter().all(|&x| x < 0.0)
        });
        (margin, !one_signed && self.positive_null_direction(false))
    }

    /// Whether some null-space direction raises every tension (`free_only`: every tension the
    /// equality does not fix) of the current factorisation: `max t` with `N_i λ ≥ t`,
    /// `|λ|∞ ≤ 1`, `|t| ≤ 1` is above [`CLOSURE_TOL`]. A fixed tension rules it out unless
    /// `free_only`.
    fn positive_null_direction(&mut self, free_only: bool) -> bool {
        let (n, r) = (self.ns.n, self.ns.r);
        if r == 0 || r + 1 > MAX_VARS {
            return false;
        }
        let d = r + 1;
        let closure = self.closure_lp.get_or_insert_with(|| DenseLp::new(d));
        if closure.dim() != d {
            *closure = DenseLp::new(d);
        }
        closure.clear_rows();
        closure.lo[..d].fill(-1.0);
        closure.hi[..d].fill(1.0);
        let mut row = [0.0; MAX_VARS];
        for i in 0..n {
            let mut nr2 = 0.0;
            for (j, x) in row.iter_mut().enumerate().take(r) {
                let v = self.ns.nb(i, j);
                nr2 += v * v;
                *x = -v;
            }
            if !(nr2.sqrt() > FIXED_TOL) {
                if free_only {
                    continue;
                }
                return false;
            }
            row[r] = 1.0;
            // N_i λ ≥ t  ⇔  (−N_i, 1)·(λ, t) ≤ 0.
            closure.push_row(&row[..d], 0.0);
        }
        let mut c = [0.0; MAX_VARS];
        c[r] = 1.0;
        closure.maximize(&c[..d]) == LpStatus::Optimal && closure.z[r] > CLOSURE_TOL
    }

    /// The margin LP on the factorisation `prepare` just made.
    fn margin_of_factor(
        &mut self,
        jacobian: &DMatrix<f64>,
        wrench: &Vector6<f64>,
        t_min: &[f64],
        t_max: &[f64],
        cap: f64,
    ) -> Option<f64> {
        let (n, r) = (self.ns.n, self.ns.r);
        if r + 1 > MAX_VARS {
            return self.margin_by_bisection(jacobian, wrench, t_min, t_max, cap);
        }
        self.build_cons(t_min, t_max);
        // Fixed tensions bound s directly.
        let mut s_max = cap;
        for i in 0..n {
            let nr2: f64 = (0..r).map(|j| self.ns.nb(i, j).powi(2)).sum();
            if !(nr2.sqrt() > FIXED_TOL) {
                let tp = self.ns.tp[i];
                s_max = s_max.min(tp - t_min[i]).min(t_max[i] - tp);
            }
        }
        let tol = self.tol;
        if s_max < -tol {
            return None;
        }
        let s_max = s_max.max(0.0);
        if r == 0 {
            return Some(s_max);
        }
        let half = self.box_size(t_min, t_max, 0).0;
        let d = r + 1;
        let lp = self.margin_lp.get_or_insert_with(|| DenseLp::new(d));
        if lp.dim() != d {
            *lp = DenseLp::new(d);
        }
        lp.clear_rows();
        lp.lo[..r].fill(-half);
        lp.hi[..r].fill(half);
        lp.lo[r] = -tol;
        lp.hi[r] = s_max;
        let mut row = [0.0; MAX_VARS];
        for k in 0..self.cons.m {
            // g_k·λ − s ≥ b_k  ⇔  (−g_k, 1)·(λ, s) ≤ −b_k.
            negated_row(&mut row, &self.cons.g[k * r..(k + 1) * r]);
            lp.push_row(&row[..d], -self.cons.b[k]);
        }
        let mut c = [0.0; MAX_VARS];
        c[r] = 1.0;
        match lp.maximize(&c[..d]) {
            LpStatus::Optimal => {}
            LpStatus::Infeasible => return None,
            LpStatus::Failed => {
                return self.margin_by_bisection(jacobian, wrench, t_min, t_max, cap);
            }
        }
        let margin = lp.z[r].clamp(0.0, s_max);
        let on_box = lp.z[..r].iter().any(|l| l.abs() >= 0.999 * half);
        if margin >= s_max || !on_box || t_max.iter().any(|h| h.is_finite()) {
            return Some(margin);
        }
        // Every maximum infinite and the box decided: when some null-space direction raises
        // every free tension the margin has no bound but the cap, however far along that
        // direction the optimum lies.
        Some(if self.positive_null_direction(true) {
            s_max
        } else {
            margin
        })
    }

    /// The margin by bisection on [`FastTensionSolver::is_feasible`] (the fallback of
    /// [`FastTensionSolver::capacity_margin`]).
    fn margin_by_bisection(
        &mut self,
        jacobian: &DMatrix<f64>,
        wrench: &Vector6<f64>,
        t_min: &[f64],
        t_max: &[f64],
        cap: f64,
    ) -> Option<f64> {
        let mut lo_s = t_min.to_vec();
        let mut hi_s = t_max.to_vec();
        let mut feasible = |solver: &mut Self, s: f64| {
            for i in 0..t_min.len() {
                lo_s[i] = t_min[i] + s;
                hi_s[i] = (t_max[i] - s).max(lo_s[i]);
            }
            solver.is_feasible(jacobian, wrench, &lo_s, &hi_s)
        };
        if !feasible(self, 0.0) {
            return None;
        }
        if feasible(self, cap) {
            return Some(cap);
        }
        let (mut lo, mut hi) = (0.0, cap);
        while hi - lo > 1e-9 * cap.max(1.0) {
            let mid = 0.5 * (lo + hi);
            if feasible(self, mid) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Some(lo)
    }
}

/// `row = (−g, 1)`: a constraint row `g·λ − s ≥ b` as `(−g, 1)·(λ, s) ≤ −b`.
fn negated_row(row: &mut [f64; MAX_VARS], g: &[f64]) {
    for (x, gj) in row.iter_mut().zip(g) {
        *x = -gj;
    }
    row[g.len()] = 1.0;
}
