//! Pott's closed-form methods. The plain closed form is `τ = τ_m + A⁺(w − A τ_m)` with
//! `τ_m = (t_min + t_max)/2`, computed as `τ_p + N Nᵀ τ_m` (the projection of τ_m onto the
//! solution set). The improved closed form repeats it: while some free tension violates a
//! limit (by more than `tol`), the worst violator is fixed at that limit, its column moves to
//! the right-hand side, and the closed form is recomputed on the remaining cables (a fresh
//! pivoted QR of the reduced 6×|F| matrix); it fails when fewer than 6 free cables remain or the
//! reduced matrix loses rank. For a cable with t_max = +∞ the midpoint is replaced by
//! `t_min + t_ref` with `t_ref = max(‖A⁺w‖∞, 1)` (the min-norm solution sets the scale).

use super::nullspace::NullSpace;
use nalgebra::DMatrix;

/// Midpoint tensions (with the documented fallback for infinite t_max).
pub(crate) fn midpoints(lo: &[f64], hi: &[f64], tp: &[f64], tau_m: &mut [f64]) {
    let tref = tp.iter().fold(1.0f64, |a, &t| a.max(t.abs()));
    for i in 0..lo.len() {
        tau_m[i] = if hi[i].is_finite() {
            0.5 * (lo[i] + hi[i])
        } else {
            lo[i] + tref
        };
    }
}

/// τ = τ_p + N Nᵀ τ_m for the factorisation `ns` (full or subset), written to `out`.
pub(crate) fn project(ns: &NullSpace, tau_m: &[f64], out: &mut [f64]) {
    let n = ns.n;
    out[..n].copy_from_slice(&ns.tp[..n]);
    for j in 0..ns.r {
        let col = &ns.basis[j * n..(j + 1) * n];
        let c: f64 = col.iter().zip(tau_m).map(|(a, b)| a * b).sum();
        for (o, v) in out.iter_mut().zip(col) {
            *o += c * v;
        }
    }
}

/// Index and limit of the worst violation among `free` cables, if any exceeds `tol`.
fn worst(tau: &[f64], lo: &[f64], hi: &[f64], free: &[bool], tol: f64) -> Option<(usize, f64)> {
    let mut best: Option<(usize, f64)> = None;
    let mut bv = tol;
    for i in 0..tau.len() {
        if !free[i] {
            continue;
        }
        let (v, lim) = if tau[i] < lo[i] {
            (lo[i] - tau[i], lo[i])
        } else if tau[i] > hi[i] {
            (tau[i] - hi[i], hi[i])
        } else {
            continue;
        };
        if v > bv {
            bv = v;
            best = Some((i, lim));
        }
    }
    best
}

/// Buffers of the improved closed form.
#[derive(Clone, Debug)]
pub(crate) struct ImprovedWs {
    sub: NullSpace,
    free: Vec<bool>,
    idx: Vec<usize>,
    tm_sub: Vec<f64>,
    t_sub: Vec<f64>,
}

impl ImprovedWs {
    pub(crate) fn new(n: usize) -> Self {
        Self {
            sub: NullSpace::new(n),
            free: vec![true; n],
            idx: Vec::with_capacity(n),
            tm_sub: vec![0.0; n],
            t_sub: vec![0.0; n],
        }
    }

    /// Runs the improved closed form; `out` must hold the plain closed-form result on entry.
    /// Returns `true` on success (then `out` is within the limits up to `tol`).
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn run(
        &mut self,
        jac: &DMatrix<f64>,
        w: &[f64; 6],
        lo: &[f64],
        hi: &[f64],
        tau_m: &[f64],
        out: &mut [f64],
        tol: f64,
    ) -> bool {
        let n = lo.len();
        self.free.clear();
        self.free.resize(n, true);
        self.tm_sub.resize(n, 0.0);
        self.t_sub.resize(n, 0.0);
        let mut nfree = n;
        loop {
            let Some((i, lim)) = worst(out, lo, hi, &self.free, tol) else {
                return true;
            };
            self.free[i] = false;
            out[i] = lim;
            nfree -= 1;
            if nfree < 6 {
                return false;
            }
            self.idx.clear();
            let mut wr = *w;
            for k in 0..n {
                if self.free[k] {
                    self.idx.push(k);
                } else {
                    for (row, wv) in wr.iter_mut().enumerate() {
                        *wv -= jac[(k, row)] * out[k];
                    }
                }
            }
            let idx = &self.idx;
            if !self.sub.factor(nfree, |ii, j| jac[(idx[ii], j)], &[wr]) {
                return false;
            }
            for (ii, &k) in idx.iter().enumerate() {
                self.tm_sub[ii] = tau_m[k];
            }
            project(&self.sub, &self.tm_sub[..nfree], &mut self.t_sub[..nfree]);
            for (ii, &k) in idx.iter().enumerate() {
                out[k] = self.t_sub[ii];
            }
        }
    }
}
