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
//!
//! Warm start ([`DenseLp::maximize_warm`]): a sweep of similar LPs (the grid points of a path)
//! keeps its binding constraints from one LP to the next, so the previous optimal active set is
//! tried first: when its rows exist, it is nonsingular and its multipliers for the new objective
//! are nonnegative, it is a dual-feasible start and the dual simplex goes on from there (usually
//! zero or one pivot); otherwise the solve starts from the box corner as usual. Either start
//! gives the same optimum.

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

/// The active set of an optimal solve, to start the next similar LP from
/// ([`DenseLp::maximize_warm`]); the default is empty (a cold start).
#[derive(Debug, Clone, Copy)]
pub struct Basis {
    active: [Active; MAX_VARS],
    valid: bool,
}

impl Default for Basis {
    fn default() -> Self {
        Self {
            active: [Active::Upper(0); MAX_VARS],
            valid: false,
        }
    }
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
    /// Pivots (basis changes) of the last solve.
    pub pivots: usize,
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
            pivots: 0,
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
        let mut cold = Basis::default();
        self.maximize_warm(c, &mut cold)
    }

    /// [`DenseLp::maximize`] started from `basis`, the optimal active set of a similar LP (same
    /// rows in the same order, slightly different numbers: the next grid point of a sweep), when
    /// that set is still dual feasible for `c`; otherwise from the box corner. On an optimal
    /// answer `basis` holds the new active set, else it is cleared.
    pub fn maximize_warm(&mut self, c: &[f64], basis: &mut Basis) -> LpStatus {
        let d = self.d;
        if self.lo.iter().zip(&self.hi).any(|(l, h)| !(l <= h)) {
            basis.valid = false;
            return LpStatus::Infeasible;
        }
        if self.scratch.len() < d * (d + 1) {
            self.scratch.resize(d * (d + 1), 0.0);
        }
        let mut active = [Active::Upper(0); MAX_VARS];
        let mut y = [0.0; MAX_VARS];
        if !(basis.valid && self.warm_start(c, &basis.active, &mut y)) {
            // The start: the corner of the box that maximises cᵀz.
            for k in 0..d {
                if c[k] >= 0.0 {
                    active[k] = Active::Upper(k);
                    y[k] = c[k];
                    self.z[k] = self.hi[k];
                } else {
                    active[k] = Active::Lower(k);
                    y[k] = -c[k];
                    self.z[k] = self.lo[k];
                }
            }
        } else {
            active = basis.active;
        }
        let status = self.dual_simplex(&mut active, &mut y);
        basis.valid = status == LpStatus::Optimal;
        basis.active = active;
        status
    }

    /// Takes `active` as the start when it names rows that exist, is nonsingular and its
    /// multipliers for `c` are nonnegative (`y`), leaving its vertex in `z`.
    fn warm_start(
        &mut self,
        c: &[f64],
        active: &[Active; MAX_VARS],
        y: &mut [f64; MAX_VARS],
    ) -> bool {
        let d = self.d;
        let m = self.h.len();
        if active[..d]
            .iter()
            .any(|a| matches!(*a, Active::Row(j) if j >= m))
        {
            return false;
        }
        // Multipliers: Bᵀ y = c.
        let w = d + 1;
        for (i, &ci) in c.iter().enumerate().take(d) {
            for (k, act) in active.iter().take(d).enumerate() {
                self.scratch[i * w + k] = row_entry(&self.g, d, *act, i);
            }
            self.scratch[i * w + d] = ci;
        }
        if !solve(&mut self.scratch, d, y) {
            return false;
        }
        let tol = PIVOT_TOL * (1.0 + c[..d].iter().fold(0.0f64, |a, x| a.max(x.abs())));
        if y[..d].iter().any(|&v| !(v >= -tol)) {
            return false;
        }
        for v in &mut y[..d] {
            *v = v.max(0.0);
        }
        self.vertex(active)
    }

    /// The dual simplex iterations from a dual-feasible `active` set with multipliers `y` and
    /// its vertex in `z`.
    fn dual_simplex(
        &mut self,
        active: &mut [Active; MAX_VARS],
        y: &mut [f64; MAX_VARS],
    ) -> LpStatus {
        let d = self.d;
        let m = self.h.len();
        let cap = 50 * (m + d) + 100;
        self.pivots = 0;
        for iter in 0..cap {
            self.pivots = iter;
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
            if !self.vertex(active) {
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

    /// A random bounded LP: `m` rows through a box of half-width 10 around a feasible point.
    fn random_lp(rng: &mut u64, d: usize, m: usize) -> DenseLp {
        let mut next = || {
            *rng ^= *rng << 13;
            *rng ^= *rng >> 7;
            *rng ^= *rng << 17;
            (*rng >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        let mut lp = DenseLp::new(d);
        lp.lo.fill(-10.0);
        lp.hi.fill(10.0);
        let z0: Vec<f64> = (0..d).map(|_| 3.0 * next()).collect();
        for _ in 0..m {
            let a: Vec<f64> = (0..d).map(|_| next()).collect();
            let slack = 0.5 * (next() + 1.0);
            let b = a.iter().zip(&z0).map(|(x, z)| x * z).sum::<f64>() + slack;
            lp.push_row(&a, b);
        }
        lp
    }

    #[test]
    fn warm_starts_give_the_cold_optimum_along_a_sweep_of_similar_lps() {
        // A sweep as the time-optimal planner makes one: the same rows with slowly moving
        // right-hand sides (only loosened, so every LP stays feasible), each LP started from the
        // previous optimum's active set.
        let mut rng = 0x9e37_79b9_7f4a_7c15u64;
        let (mut warm_starts, mut cold_pivots, mut warm_pivots) = (0, 0, 0);
        for d in 2..=6 {
            let base = random_lp(&mut rng, d, 30);
            let c: Vec<f64> = (0..d)
                .map(|k| if k % 2 == 0 { 1.0 } else { -0.5 })
                .collect();
            let mut basis = Basis::default();
            for step in 0..200 {
                let mut lp = base.clone();
                for (j, h) in lp.h.iter_mut().enumerate() {
                    *h += 0.3 * (1.0 + (0.05 * step as f64 + j as f64).sin());
                }
                let mut cold = lp.clone();
                let cold_status = cold.maximize(&c);
                warm_starts += usize::from(basis.valid);
                let warm_status = lp.maximize_warm(&c, &mut basis);
                assert_eq!(warm_status, LpStatus::Optimal, "d {d} step {step}");
                assert_eq!(cold_status, LpStatus::Optimal, "d {d} step {step}");
                (cold_pivots, warm_pivots) = (cold_pivots + cold.pivots, warm_pivots + lp.pivots);
                let obj = |z: &[f64]| z.iter().zip(&c).map(|(a, b)| a * b).sum::<f64>();
                assert!(
                    (obj(&lp.z) - obj(&cold.z)).abs() < 1e-9 * (1.0 + obj(&cold.z).abs()),
                    "d {d} step {step}: warm {} cold {}",
                    obj(&lp.z),
                    obj(&cold.z)
                );
                assert!(basis.valid);
            }
        }
        // Every LP after the first of each sweep had a basis to start from.
        assert_eq!(warm_starts, 5 * 199);
        // ... and needed far fewer pivots than from the box corner.
        assert!(
            3 * warm_pivots < cold_pivots,
            "warm {warm_pivots} cold {cold_pivots} pivots"
        );
    }

    #[test]
    fn a_stale_basis_falls_back_to_the_cold_start() {
        // A basis from a larger LP names rows this one does not have; one from the opposite
        // objective is not dual feasible. Both still give the optimum.
        let mut rng = 7u64;
        let mut big = random_lp(&mut rng, 3, 20);
        let mut basis = Basis::default();
        assert_eq!(
            big.maximize_warm(&[1.0, 1.0, 1.0], &mut basis),
            LpStatus::Optimal
        );
        let mut small = big.clone();
        small.truncate_rows(2);
        let mut cold = small.clone();
        assert_eq!(cold.maximize(&[1.0, 1.0, 1.0]), LpStatus::Optimal);
        assert_eq!(
            small.maximize_warm(&[1.0, 1.0, 1.0], &mut basis),
            LpStatus::Optimal
        );
        assert_eq!(small.z, cold.z);
        let mut flipped = Basis::default();
        assert_eq!(
            big.maximize_warm(&[1.0, 1.0, 1.0], &mut flipped),
            LpStatus::Optimal
        );
        let mut cold = big.clone();
        assert_eq!(cold.maximize(&[-1.0, -1.0, -1.0]), LpStatus::Optimal);
        assert_eq!(
            big.maximize_warm(&[-1.0, -1.0, -1.0], &mut flipped),
            LpStatus::Optimal
        );
        for (a, b) in big.z.iter().zip(&cold.z) {
            assert!((a - b).abs() < 1e-9, "{:?} {:?}", big.z, cold.z);
        }
    }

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
