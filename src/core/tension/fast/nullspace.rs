//! Null-space decomposition of the 6×N structure matrix without heap allocation in the hot
//! path: Gaussian elimination with complete pivoting, `P A Q = L [U | C]` (U 6×6 upper
//! triangular). Back substitution gives a particular solution x₀ = Q [U⁻¹ L⁻¹ P w; 0] and one
//! null vector Q [−U⁻¹C e_f; e_f] per free column; the r = N − 6 null vectors are orthonormalised
//! by modified Gram–Schmidt (two passes) into N, and the minimum-norm solution is
//! τ_p = x₀ − N Nᵀ x₀ (two passes), so τ_p ⟂ ker A. The rank is declared deficient when a pivot
//! falls below `RANK_TOL` times the first (largest) one. About 5× fewer flops than a Householder
//! QR of Aᵀ with an explicit Q. The same routine factors any subset of the cables (used by the
//! improved closed form).

/// Relative pivot threshold of the rank test.
pub(crate) const RANK_TOL: f64 = 1e-9;

/// Reusable buffers of the pivoted QR and its products.
#[derive(Clone, Debug)]
pub(crate) struct NullSpace {
    /// Number of cables of the last factorisation.
    pub n: usize,
    /// Degree of redundancy n − 6 of the last factorisation.
    pub r: usize,
    m: Vec<f64>,
    cperm: Vec<usize>,
    /// Minimum-norm particular solution τ_p (length n).
    pub tp: Vec<f64>,
    /// Orthonormal null-space basis, n×r column-major.
    pub basis: Vec<f64>,
}

impl NullSpace {
    pub(crate) fn new(n: usize) -> Self {
        let mut s = Self {
            n: 0,
            r: 0,
            m: Vec::new(),
            cperm: Vec::new(),
            tp: Vec::new(),
            basis: Vec::new(),
        };
        s.reserve(n);
        s
    }

    fn reserve(&mut self, n: usize) {
        let r = n.saturating_sub(6);
        if self.m.len() < 6 * n {
            self.m.resize(6 * n, 0.0);
        }
        if self.cperm.len() < n {
            self.cperm.resize(n, 0);
        }
        if self.tp.len() < n {
            self.tp.resize(n, 0.0);
        }
        if self.basis.len() < n * r {
            self.basis.resize(n * r, 0.0);
        }
    }

    /// Factors the 6×n matrix whose entry (row j, column i) is `at(i, j)`, with right-hand
    /// side `w`. Returns `false` when the rank is below 6 (or n < 6, or non-finite data).
    pub(crate) fn factor<F: Fn(usize, usize) -> f64>(
        &mut self,
        n: usize,
        at: F,
        w: &[f64; 6],
    ) -> bool {
        self.reserve(n);
        self.n = n;
        self.r = n.saturating_sub(6);
        if n < 6 {
            return false;
        }
        if self.cperm.len() < n {
            self.cperm.resize(n, 0);
        }
        let r = self.r;
        // Row-major copy W (6×n) and Gaussian elimination with complete pivoting.
        let m = &mut self.m[..6 * n];
        for i in 0..n {
            for j in 0..6 {
                m[j * n + i] = at(i, j);
            }
        }
        let cperm = &mut self.cperm[..n];
        for (i, c) in cperm.iter_mut().enumerate() {
            *c = i;
        }
        let mut rhs = *w;
        let mut rmax = 0.0;
        for k in 0..6 {
            let (mut pr, mut pc, mut best) = (k, k, -1.0);
            for row in k..6 {
                for (c, &x) in m[row * n + k..row * n + n].iter().enumerate() {
                    if x.abs() > best {
                        best = x.abs();
                        pr = row;
                        pc = k + c;
                    }
                }
            }
            if k == 0 {
                rmax = best;
            }
            // `!(a > b)` also rejects NaN.
            if !(best > RANK_TOL * rmax) || !best.is_finite() {
                return false;
            }
            if pr != k {
                for c in 0..n {
                    m.swap(k * n + c, pr * n + c);
                }
                rhs.swap(k, pr);
            }
            if pc != k {
                for row in 0..6 {
                    m.swap(row * n + k, row * n + pc);
                }
                cperm.swap(k, pc);
            }
            let (top, bot) = m.split_at_mut((k + 1) * n);
            let prow = &top[k * n + k..k * n + n];
            let piv = prow[0];
            for i in 0..5 - k {
                let row = &mut bot[i * n + k..i * n + n];
                let f = row[0] / piv;
                if f != 0.0 {
                    for (x, p) in row.iter_mut().zip(prow) {
                        *x -= f * p;
                    }
                    rhs[k + 1 + i] -= f * rhs[k];
                }
            }
        }
        // Back substitution: particular solution and one null vector per free column, in
        // permuted order, written straight to their cable positions.
        let tp = &mut self.tp[..n];
        tp.fill(0.0);
        let mut y = [0.0; 6];
        back_sub(m, n, &rhs, &mut y);
        for k in 0..6 {
            tp[cperm[k]] = y[k];
        }
        let basis = &mut self.basis[..n * r];
        for f in 0..r {
            let mut col = [0.0; 6];
            for (k, c) in col.iter_mut().enumerate() {
                *c = -m[k * n + 6 + f];
            }
            back_sub(m, n, &col, &mut y);
            let b = &mut basis[f * n..(f + 1) * n];
            b.fill(0.0);
            for k in 0..6 {
                b[cperm[k]] = y[k];
            }
            b[cperm[6 + f]] = 1.0;
        }
        // Orthonormalise (modified Gram–Schmidt, twice) and project τ_p onto range(Aᵀ).
        for f in 0..r {
            let (done, rest) = basis.split_at_mut(f * n);
            let b = &mut rest[..n];
            for _ in 0..2 {
                for q in done.chunks_exact(n) {
                    let d: f64 = q.iter().zip(b.iter()).map(|(x, y)| x * y).sum();
                    for (x, qq) in b.iter_mut().zip(q) {
                        *x -= d * qq;
                    }
                }
            }
            let nrm = b.iter().map(|x| x * x).sum::<f64>().sqrt();
            for x in b.iter_mut() {
                *x /= nrm;
            }
        }
        for _ in 0..2 {
            for q in basis.chunks_exact(n) {
                let d: f64 = q.iter().zip(tp.iter()).map(|(x, y)| x * y).sum();
                for (x, qq) in tp.iter_mut().zip(q) {
                    *x -= d * qq;
                }
            }
        }
        true
    }

    /// Row i of the null-space basis, entry j.
    #[inline]
    pub(crate) fn nb(&self, i: usize, j: usize) -> f64 {
        self.basis[j * self.n + i]
    }
}

/// Solves U y = b for the upper-triangular leading 6×6 block of the row-major 6×n `m`.
#[inline]
fn back_sub(m: &[f64], n: usize, b: &[f64; 6], y: &mut [f64; 6]) {
    for k in (0..6).rev() {
        let mut s = b[k];
        for c in k + 1..6 {
            s -= m[k * n + c] * y[c];
        }
        y[k] = s / m[k * n + k];
    }
}
