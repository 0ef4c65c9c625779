//! A tiny dense LP: `max cᵀz  s.t.  G z ≤ h,  lo ≤ z ≤ hi` with a handful of variables and a few
//! dozen rows, solved by the dual simplex method from a corner of the box. It serves the stages
//! of the time-optimal scaling (variables `s̈, ṡ², λ`: 2 + N − 6) and the capacity margin of the
//! workspace (variables `λ, s`: N − 6 + 1).
//!
//! How it works: the box makes every LP bounded, and its corner that maximises `cᵀz` is a
//! dual-feasible vertex (the active set is one bound per variable, the multipliers are `|c_k|`).
//! Each iteration takes the most violated row `j` of `G z ≤ h` (rows are scaled to unit norm, so
//! violations compare in one unit), writes it in the active rows, `a_j = Σ α_k a_k`, and lets it
//! replace the active row whose multiplier reaches zero first (`min y_k / α_k` over `α_k > 0`);
//! when no `α_k` is positive the violated row cannot be met while the others hold: the LP is
//! infeasible. The vertex is recomputed from the active rows by Gaussian elimination with partial
//! pivoting every iteration (the basis is at most a few variables wide), so no error accumulates.
//! After `BLAND_AFTER` iterations the entering row is the lowest-indexed violated one and ties in
//! the ratio test go to the lowest index (Bland's rule), which rules out cycling on degenerate
//! vertices; an iteration cap remains as a last guard and reports [`LpStatus::Failed`].

// `!(x > tol)` on purpose: unlike `x <= tol` it is also true for NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

/// Outcome of [`DenseLp::maximize`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LpStatus {
    /// `z` is optimal.
    Optimal,
    /// No `z` satisfies the rows and the box.
    Infeasible,
    /// The iteration cap was hit (never seen in practice; treated as infeasible by callers).
    Failed,
}

/// Largest number of variables.
pub const MAX_VARS: usize = 16;
const VIOLATION_TOL: f64 = 1e-9;
const PIVOT_TOL: f64 = 1e-12;
const BLAND_AFTER: usize = 40;

/// One active constraint: a row of `G` or a bound of variable `k`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Active {
    Row(usize),
    Upper(usize),
    Lower(usize),
}

/// Rows and box of one LP, reusable between solves (no allocation once sized).
#[derive(Debug, Clone, Default)]
pub struct DenseLp {
    d: usize,
    /// Row-major `m × d`, each row scaled to unit norm.
    g: Vec<f64>,
    h: Vec<f64>,
    /// Box.
    pub lo: Vec<f64>,
    /// Box.
    pub hi: Vec<f64>,
    /// The solution of the last [`DenseLp::maximize`].
    pub z: Vec<f64>,
    /// `d × (d + 1)` row-major scratch for the basis systems (every entry written before use).
    scratch: Vec<f64>,
}

impl DenseLp {
    /// An empty LP in `d` variables (box `[0, 0]` until set).
    pub fn new(d: usize) -> Self {
        assert!(d <= MAX_VARS, "at most {MAX_VARS} variables");
        Self {
            d,
            g: Vec::new(),
            h: Vec::new(),
            lo: vec![0.0; d],
            hi: vec![0.0; d],
            z: vec![0.0; d],
            scratch: vec![0.0; d * (d + 1)],
        }
    }

    /// Number of variables.
    pub fn dim(&self) -> usize {
        self.d
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.h.len()
    }

    /// Removes every row (keeps the box).
    pub fn clear_rows(&mut self) {
        self.g.clear();
        self.h.clear();
    }

    /// Keeps the first `m` rows.
    pub fn truncate_rows(&mut self, m: usize) {
        self.g.truncate(m * self.d);
        self.h.truncate(m);
    }

    /// Adds the row `a · z ≤ b` (scaled to unit norm; a zero row is kept only as a check of `b`).
    pub fn push_row(&mut self, a: &[f64], b: f64) {
        debug_assert_eq!(a.len(), self.d);
        let n = a.iter().map(|x| x * x).sum::<f64>().sqrt();
        if !(n > 1e-300) {
            // 0 ≤ b: either always true (dropped) or never (kept as an impossible row).
            if b < -VIOLATION_TOL {
                self.g.extend(std::iter::repeat_n(0.0, self.d));
                self.h.push(-1.0);
            }
            return;
        }
        self.g.extend(a.iter().map(|x| x / n));
        self.h.push(b / n);
    }

    /// Appends rows already scaled to unit norm (as [`unit_row`] leaves them): `g` row-major.
    pub fn extend_unit_rows(&mut self, g: &[f64], h: &[f64]) {
        debug_assert_eq!(g.len(), h.len() * self.d);
        self.g.extend_from_slice(g);
        self.h.extend_from_slice(h);
    }

    /// Solves `max cᵀz` over the rows and the box; the solution is in [`DenseLp::z`].
    pub fn maximize(&mut self, c: &[f64]) -> LpStatus {
        let d = self.d;
        let m = self.h.len();
        let mut active = [Active::Upper(0); MAX_VARS];
        let mut y = [0.0; MAX_VARS];
        for k in 0..d {
            if c[k] >= 0.0 {
                active[k] = Active::Upper(k);
                y[k] = c[k];
            } else {
                active[k] = Active::Lower(k);
                y[k] = -c[k];
            }
        }
        if self.lo.iter().zip(&self.hi).any(|(l, h)| !(l <= h)) {
            return LpStatus::Infeasible;
        }
        if self.scratch.len() < d * (d + 1) {
            self.scratch.resize(d * (d + 1), 0.0);
        }
        // The start: the corner of the box that maximises cᵀz.
        for (k, (z, &ck)) in self.z.iter_mut().zip(c).enumerate().take(d) {
            *z = if ck >= 0.0 { self.hi[k] } else { self.lo[k] };
        }
        let cap = 50 * (m + d) + 100;
        for iter in 0..cap {
            // Entering constraint: the most violated row or bound (or, late, the first violated).
            let bland = iter >= BLAND_AFTER;
            let mut enter = None;
            let mut worst = VIOLATION_TOL * (1.0 + self.scale());
            for j in 0..m {
                let row = &self.g[j * d..j * d + d];
                let v: f64 = row.iter().zip(&self.z).map(|(a, z)| a * z).sum::<f64>() - self.h[j];
                if v > worst {
                    enter = Some(Active::Row(j));
                    if bland {
                        break;
                    }
                    worst = v;
                }
            }
            if enter.is_none() || !bland {
                for k in 0..d {
                    let (up, down) = (self.z[k] - self.hi[k], self.lo[k] - self.z[k]);
                    if up > worst {
                        enter = Some(Active::Upper(k));
                        worst = up;
                    } else if down > worst {
                        enter = Some(Active::Lower(k));
                        worst = down;
                    }
                }
            }
            let Some(enter) = enter else {
                return LpStatus::Optimal;
            };
            // α: a_enter = Σ α_k a_active(k), i.e. Bᵀ α = a_enter.
            let w = d + 1;
            for i in 0..d {
                for (k, act) in active.iter().take(d).enumerate() {
                    self.scratch[i * w + k] = row_entry(&self.g, d, *act, i);
                }
                self.scratch[i * w + d] = row_entry(&self.g, d, enter, i);
            }
            let mut alpha = [0.0; MAX_VARS];
            if !solve(&mut self.scratch, d, &mut alpha) {
                return LpStatus::Failed;
            }
            let mut leave = usize::MAX;
            let mut best = f64::INFINITY;
            for k in 0..d {
                if alpha[k] > PIVOT_TOL {
                    let t = y[k].max(0.0) / alpha[k];
                    if t < best {
                        best = t;
                        leave = k;
                    }
                }
            }
            if leave == usize::MAX {
                return LpStatus::Infeasible;
            }
            for k in 0..d {
                y[k] -= best * alpha[k];
            }
            y[leave] = best;
            active[leave] = enter;
            if !self.vertex(&active) {
                return LpStatus::Failed;
            }
        }
        LpStatus::Failed
    }

    fn scale(&self) -> f64 {
        self.z.iter().fold(0.0f64, |a, z| a.max(z.abs()))
    }

    /// `z` from the active rows held as equalities; false when they are singular.
    fn vertex(&mut self, active: &[Active; MAX_VARS]) -> bool {
        let d = self.d;
        let w = d + 1;
        for (k, act) in active.iter().take(d).enumerate() {
            for i in 0..d {
                self.scratch[k * w + i] = row_entry(&self.g, d, *act, i);
            }
            self.scratch[k * w + d] = match *act {
                Active::Row(j) => self.h[j],
                Active::Upper(i) => self.hi[i],
                Active::Lower(i) => -self.lo[i],
            };
        }
        let mut z = [0.0; MAX_VARS];
        if !solve(&mut self.scratch, d, &mut z) {
            return false;
        }
        self.z[..d].copy_from_slice(&z[..d]);
        true
    }
}

/// Entry `i` of an active constraint's row: a row of `G` (row-major, `d` wide) or `±e_k`.
#[inline(always)]
fn row_entry(g: &[f64], d: usize, a: Active, i: usize) -> f64 {
    match a {
        Active::Row(j) => g[j * d + i],
        Active::Upper(k) => f64::from(u8::from(k == i)),
        Active::Lower(k) => -f64::from(u8::from(k == i)),
    }
}

/// Scales the row `a · z ≤ b` to unit norm in place; false for a zero row (nothing to add when
/// `b ≥ 0`).
pub fn unit_row(a: &mut [f64], b: &mut f64) -> bool {
    let n = a.iter().map(|x| x * x).sum::<f64>().sqrt();
    if !(n > 1e-300) {
        return false;
    }
    for x in a.iter_mut() {
        *x /= n;
    }
    *b /= n;
    true
}

/// Solves the `d × d` system in the row-major augmented matrix `a` (`d × (d + 1)`, the last
/// column the right-hand side) by Gaussian elimination with partial pivoting into `x`; false when
/// singular or not finite.
fn solve(a: &mut [f64], d: usize, x: &mut [f64; MAX_VARS]) -> bool {
    let w = d + 1;
    for col in 0..d {
        let mut p = col;
        for r in col + 1..d {
            if a[r * w + col].abs() > a[p * w + col].abs() {
                p = r;
            }
        }
        if !(a[p * w + col].abs() > 1e-14) {
            return false;
        }
        if p != col {
            for j in col..w {
                a.swap(col * w + j, p * w + j);
            }
        }
        let inv = 1.0 / a[col * w + col];
        for row in col + 1..d {
            let f = a[row * w + col] * inv;
            if f != 0.0 {
                for j in col..w {
                    a[row * w + j] -= f * a[col * w + j];
                }
            }
        }
    }
    for r in (0..d).rev() {
        let mut s = a[r * w + d];
        for k in r + 1..d {
            s -= a[r * w + k] * x[k];
        }
        x[r] = s / a[r * w + r];
    }
    x[..d].iter().all(|v| v.is_finite())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_triangle_and_an_infeasible_pair() {
        // max x + y  s.t.  x + 2y ≤ 4, 3x + y ≤ 6, box [0, 10]²: optimum at (1.6, 1.2).
        let mut lp = DenseLp::new(2);
        lp.lo.copy_from_slice(&[0.0, 0.0]);
        lp.hi.copy_from_slice(&[10.0, 10.0]);
        lp.push_row(&[1.0, 2.0], 4.0);
        lp.push_row(&[3.0, 1.0], 6.0);
        assert_eq!(lp.maximize(&[1.0, 1.0]), LpStatus::Optimal);
        assert!((lp.z[0] - 1.6).abs() < 1e-12 && (lp.z[1] - 1.2).abs() < 1e-12);
        // min x (max −x) with x ≥ 1 added: x = 1; then x ≤ 0.5 makes it infeasible.
        lp.push_row(&[-1.0, 0.0], -1.0);
        assert_eq!(lp.maximize(&[-1.0, 0.0]), LpStatus::Optimal);
        assert!((lp.z[0] - 1.0).abs() < 1e-12);
        lp.push_row(&[1.0, 0.0], 0.5);
        assert_eq!(lp.maximize(&[1.0, 0.0]), LpStatus::Infeasible);
    }
}
