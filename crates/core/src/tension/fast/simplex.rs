//! Exact LP for the general-r routes: a dense-tableau, bounded-variable primal simplex for
//! `min cᵀx  s.t.  A x = b,  lo ≤ x ≤ up` (lo finite, up may be +∞). Phase 1 minimises the sum
//! of one artificial per row (rows are sign-flipped so that b ≥ 0); in phase 2 the artificials
//! are fixed at [0, 0]. Bland's smallest-index rule for entering and leaving variables rules out
//! cycling on the (frequent) degenerate vertices of symmetric poses. At the end the basic values
//! are recomputed from the original data by Gaussian elimination with partial pivoting on the
//! basis matrix, so the returned vertex is exact to rounding. Pivots below 1e-11 are ignored;
//! reduced costs within 1e-11 of zero count as optimal; phase 1 declares infeasibility when the
//! artificial sum exceeds `tol`.

/// Result of [`Simplex::solve`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum LpStatus {
    Optimal,
    Infeasible,
    Unbounded,
    /// Iteration cap hit.
    Failed,
}

const PIV_TOL: f64 = 1e-11;
const DJ_TOL: f64 = 1e-11;

/// Reusable LP buffers. `a` (row-major m×n), `b`, `c`, `lo`, `up` are filled by the caller.
#[derive(Clone, Debug, Default)]
pub(crate) struct Simplex {
    pub m: usize,
    pub n: usize,
    pub a: Vec<f64>,
    pub b: Vec<f64>,
    pub c: Vec<f64>,
    pub lo: Vec<f64>,
    pub up: Vec<f64>,
    /// Solution (length n).
    pub x: Vec<f64>,
    t: Vec<f64>,
    dj: Vec<f64>,
    beta: Vec<f64>,
    ub: Vec<f64>,
    basis: Vec<usize>,
    at_up: Vec<bool>,
    is_basic: Vec<bool>,
    lu: Vec<f64>,
    rhs: Vec<f64>,
}

impl Simplex {
    pub(crate) fn new() -> Self {
        Self::default()
    }

    /// Sets the dimensions and zeroes the data buffers.
    pub(crate) fn setup(&mut self, m: usize, n: usize) {
        self.m = m;
        self.n = n;
        self.a.clear();
        self.a.resize(m * n, 0.0);
        self.b.clear();
        self.b.resize(m, 0.0);
        self.c.clear();
        self.c.resize(n, 0.0);
        self.lo.clear();
        self.lo.resize(n, 0.0);
        self.up.clear();
        self.up.resize(n, f64::INFINITY);
    }

    pub(crate) fn solve(&mut self, tol: f64) -> LpStatus {
        let (m, n) = (self.m, self.n);
        let nt = n + m;
        self.t.clear();
        self.t.resize(m * nt, 0.0);
        self.beta.clear();
        self.beta.resize(m, 0.0);
        self.ub.clear();
        self.ub.resize(nt, 0.0);
        self.dj.clear();
        self.dj.resize(nt, 0.0);
        self.basis.clear();
        self.at_up.clear();
        self.at_up.resize(nt, false);
        self.is_basic.clear();
        self.is_basic.resize(nt, false);
        for j in 0..n {
            self.ub[j] = self.up[j] - self.lo[j];
        }
        for i in 0..m {
            let mut bi = self.b[i];
            for j in 0..n {
                bi -= self.a[i * n + j] * self.lo[j];
            }
            let sg = if bi < 0.0 { -1.0 } else { 1.0 };
            for j in 0..n {
                self.t[i * nt + j] = sg * self.a[i * n + j];
            }
            self.t[i * nt + n + i] = 1.0;
            self.beta[i] = sg * bi;
            self.basis.push(n + i);
            self.is_basic[n + i] = true;
            self.ub[n + i] = f64::INFINITY;
        }
        let max_iter = 50 * nt + 200;
        // Phase 1.
        for j in 0..nt {
            self.dj[j] = if j < n {
                -(0..m).map(|i| self.t[i * nt + j]).sum::<f64>()
            } else {
                0.0
            };
        }
        match self.iterate(max_iter) {
            LpStatus::Optimal => {}
            LpStatus::Unbounded | LpStatus::Infeasible => return LpStatus::Failed,
            LpStatus::Failed => return LpStatus::Failed,
        }
        let infeas: f64 = (0..m)
            .filter(|&i| self.basis[i] >= n)
            .map(|i| self.beta[i])
            .sum();
        if infeas > tol {
            return LpStatus::Infeasible;
        }
        // Phase 2: artificials fixed at 0.
        for j in n..nt {
            self.ub[j] = 0.0;
            self.at_up[j] = false;
        }
        for j in 0..nt {
            let cj = if j < n { self.c[j] } else { 0.0 };
            let mut s = cj;
            for i in 0..m {
                let bj = self.basis[i];
                let cb = if bj < n { self.c[bj] } else { 0.0 };
                s -= cb * self.t[i * nt + j];
            }
            self.dj[j] = if self.is_basic[j] { 0.0 } else { s };
        }
        let st = self.iterate(max_iter);
        if st != LpStatus::Optimal {
            return st;
        }
        self.extract();
        LpStatus::Optimal
    }

    fn iterate(&mut self, max_iter: usize) -> LpStatus {
        let (m, n) = (self.m, self.n);
        let nt = n + m;
        for _ in 0..max_iter {
            // Bland: smallest improving index.
            let mut enter = usize::MAX;
            for j in 0..nt {
                if self.is_basic[j] || self.ub[j] == 0.0 {
                    continue;
                }
                let d = self.dj[j];
                if (!self.at_up[j] && d < -DJ_TOL) || (self.at_up[j] && d > DJ_TOL) {
                    enter = j;
                    break;
                }
            }
            if enter == usize::MAX {
                return LpStatus::Optimal;
            }
            let j = enter;
            let dir = if self.at_up[j] { -1.0 } else { 1.0 };
            let mut theta = self.ub[j];
            let mut leave = usize::MAX;
            let mut leave_var = usize::MAX;
            for i in 0..m {
                let aij = dir * self.t[i * nt + j];
                let bi = self.basis[i];
                let lim = if aij > PIV_TOL {
                    self.beta[i].max(0.0) / aij
                } else if aij < -PIV_TOL && self.ub[bi] < f64::INFINITY {
                    (self.ub[bi] - self.beta[i]).max(0.0) / -aij
                } else {
                    continue;
                };
                if lim < theta || (lim == theta && leave != usize::MAX && bi < leave_var) {
                    theta = lim;
                    leave = i;
                    leave_var = bi;
                }
            }
            if theta == f64::INFINITY {
                return LpStatus::Unbounded;
            }
            for i in 0..m {
                self.beta[i] -= dir * theta * self.t[i * nt + j];
            }
            if leave == usize::MAX {
                // Bound flip.
                self.at_up[j] = !self.at_up[j];
                continue;
            }
            let r = leave;
            let lv = self.basis[r];
            let aij = dir * self.t[r * nt + j];
            // Leaving variable goes to the bound it reached.
            self.at_up[lv] = aij < 0.0;
            self.is_basic[lv] = false;
            self.beta[r] = if self.at_up[j] {
                self.ub[j] - theta
            } else {
                theta
            };
            self.at_up[j] = false;
            self.is_basic[j] = true;
            self.basis[r] = j;
            // Pivot.
            let p = self.t[r * nt + j];
            for k in 0..nt {
                self.t[r * nt + k] /= p;
            }
            for i in 0..m {
                if i == r {
                    continue;
                }
                let f = self.t[i * nt + j];
                if f != 0.0 {
                    for k in 0..nt {
                        self.t[i * nt + k] -= f * self.t[r * nt + k];
                    }
                    self.t[i * nt + j] = 0.0;
                }
            }
            let f = self.dj[j];
            for k in 0..nt {
                self.dj[k] -= f * self.t[r * nt + k];
            }
            self.dj[j] = 0.0;
        }
        LpStatus::Failed
    }

    /// x from the final basis, recomputed from the original data.
    fn extract(&mut self) {
        let (m, n) = (self.m, self.n);
        let nt = n + m;
        self.x.clear();
        self.x.resize(n, 0.0);
        // Tableau values first (fallback).
        for j in 0..n {
            if !self.is_basic[j] {
                self.x[j] = if self.at_up[j] { self.ub[j] } else { 0.0 };
            }
        }
        for i in 0..m {
            let bj = self.basis[i];
            if bj < n {
                self.x[bj] = self.beta[i];
            }
        }
        // Recompute: B y_B = b' − Σ_{nonbasic at upper} a_j ub_j (in the shifted variables).
        self.lu.clear();
        self.lu.resize(m * m, 0.0);
        self.rhs.clear();
        self.rhs.resize(m, 0.0);
        for i in 0..m {
            let mut bi = self.b[i];
            for j in 0..n {
                bi -= self.a[i * n + j] * self.lo[j];
                if !self.is_basic[j] && self.at_up[j] {
                    bi -= self.a[i * n + j] * self.ub[j];
                }
            }
            self.rhs[i] = bi;
            for (k, &bj) in self.basis.iter().enumerate() {
                self.lu[i * m + k] = if bj < n {
                    self.a[i * n + bj]
                } else {
                    // Artificial column (sign of the flipped row is irrelevant at value 0).
                    if bj - n == i {
                        1.0
                    } else {
                        0.0
                    }
                };
            }
        }
        if let Some(y) = gauss(&mut self.lu, &mut self.rhs, m) {
            let close = (0..m).all(|k| {
                let bj = self.basis[k];
                bj >= n || (y[k] - self.beta[k]).abs() <= 1e-6 * (1.0 + self.beta[k].abs())
            });
            if close {
                for (&bj, &yk) in self.basis.iter().zip(y.iter()) {
                    if bj < n {
                        self.x[bj] = yk;
                    }
                }
            }
        }
        for j in 0..n {
            self.x[j] += self.lo[j];
        }
        let _ = nt;
    }
}

/// Solves `M y = rhs` in place (partial pivoting); returns the solution slice.
fn gauss<'a>(a: &mut [f64], rhs: &'a mut [f64], m: usize) -> Option<&'a [f64]> {
    for k in 0..m {
        let mut p = k;
        for i in k + 1..m {
            if a[i * m + k].abs() > a[p * m + k].abs() {
                p = i;
            }
        }
        if !(a[p * m + k].abs() > 1e-14) {
            return None;
        }
        if p != k {
            for c in 0..m {
                a.swap(k * m + c, p * m + c);
            }
            rhs.swap(k, p);
        }
        for i in k + 1..m {
            let f = a[i * m + k] / a[k * m + k];
            if f != 0.0 {
                for c in k..m {
                    a[i * m + c] -= f * a[k * m + c];
                }
                rhs[i] -= f * rhs[k];
            }
        }
    }
    for k in (0..m).rev() {
        let mut s = rhs[k];
        for c in k + 1..m {
            s -= a[k * m + c] * rhs[c];
        }
        rhs[k] = s / a[k * m + k];
    }
    Some(rhs)
}
