//! Null-space decomposition of the 6×N structure matrix A = J_invᵀ without heap allocation in the
//! hot path. The input is J_inv (N×6) column-major, whose memory is A row by row, the order the
//! elimination works in: Gaussian elimination with complete pivoting, `P A Q = L [U | C]` (U 6×6
//! upper triangular). Back substitution gives a particular solution x₀ = Q [U⁻¹ L⁻¹ P w; 0] and one
//! null vector Q [−U⁻¹C e_f; e_f] per free column; the r = N − 6 null vectors are orthonormalised
//! by modified Gram–Schmidt (two passes) into N, and the minimum-norm solution is τ_p = x₀ − N Nᵀ
//! x₀ (two passes), so τ_p ⟂ ker A. Several right-hand sides share one factorisation
//! ([`NullSpace::factor_jacobian_each`]: the row operations and the substitutions applied to each). The rank is declared deficient when a pivot falls below
//! `RANK_TOL` times the first (largest) one. About 5× fewer flops than a Householder QR of Aᵀ with
//! an explicit Q. N = 8 runs a fixed-size copy on stack arrays (no bounds checks, branch-free pivot
//! maximum, reciprocal pivots); other N the general loop. The same routine factors any subset of
//! the cables (used by the improved closed form). `min_norm` computes τ_p alone as Aᵀ(AAᵀ)⁻¹w by an
//! LDLᵀ of the 6×6 Gram matrix plus one refinement step; it declines (leaving the rank decision to
//! the pivoted path) when a pivot is below 1e-6 × the largest diagonal entry.

/// Relative pivot threshold of the rank test.
pub(crate) const RANK_TOL: f64 = 1e-9;
/// Relative LDLᵀ pivot threshold of the normal-equation path: every pivot of A Aᵀ must exceed
/// `LDL_TOL` times its largest diagonal entry (residual row norms ≥ 1e-3 × the largest), far
/// above the rank test, so a matrix it accepts is one the pivoted path accepts too.
const LDL_TOL: f64 = 1e-6;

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
    /// The minimum-norm solutions of the further right-hand sides of the last factorisation
    /// ([`NullSpace::factor_jacobian_each`]), n each, in order.
    pub more: Vec<f64>,
    /// Orthonormal null-space basis, n×r column-major; valid only when `full`.
    pub basis: Vec<f64>,
    /// Whether the last call was a full factorisation (basis valid) rather than
    /// [`NullSpace::min_norm`] (τ_p only).
    pub full: bool,
}

impl NullSpace {
    pub(crate) fn new(n: usize) -> Self {
        let mut s = Self {
            n: 0,
            r: 0,
            m: Vec::new(),
            cperm: Vec::new(),
            tp: Vec::new(),
            more: Vec::new(),
            basis: Vec::new(),
            full: false,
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

    fn reserve_more(&mut self, n: usize, k: usize) {
        if self.more.len() < n * k.saturating_sub(1) {
            self.more.resize(n * (k - 1), 0.0);
        }
    }

    /// Factors the 6×n matrix whose entry (row j, column i) is `at(i, j)`, with right-hand
    /// sides `ws` (`tp` the solution of the first, `more` those of the others). Returns `false`
    /// when the rank is below 6 (or n < 6, or non-finite data).
    pub(crate) fn factor<F: Fn(usize, usize) -> f64, const K: usize>(
        &mut self,
        n: usize,
        at: F,
        ws: &[[f64; 6]; K],
    ) -> bool {
        self.reserve(n);
        self.reserve_more(n, K);
        self.n = n;
        self.r = n.saturating_sub(6);
        self.full = true;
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
        let mut rhs = *ws;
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
                for b in rhs.iter_mut() {
                    b.swap(k, pr);
                }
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
                    for b in rhs.iter_mut() {
                        b[k + 1 + i] -= f * b[k];
                    }
                }
            }
        }
        // Back substitution: particular solutions and one null vector per free column, in
        // permuted order, written straight to their cable positions.
        let mut y = [0.0; 6];
        for (q, b) in rhs.iter().enumerate() {
            let tp = if q == 0 {
                &mut self.tp[..n]
            } else {
                &mut self.more[(q - 1) * n..q * n]
            };
            tp.fill(0.0);
            back_sub(m, n, b, &mut y);
            for k in 0..6 {
                tp[cperm[k]] = y[k];
            }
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
        let tps =
            std::iter::once(&mut self.tp[..n]).chain(self.more[..(K - 1) * n].chunks_exact_mut(n));
        for tp in tps {
            for _ in 0..2 {
                for q in basis.chunks_exact(n) {
                    let d: f64 = q.iter().zip(tp.iter()).map(|(x, y)| x * y).sum();
                    for (x, qq) in tp.iter_mut().zip(q) {
                        *x -= d * qq;
                    }
                }
            }
        }
        true
    }

    /// τ_p = Aᵀ(AAᵀ)⁻¹w only (no null-space basis; `full` becomes false) for A = J_invᵀ, with
    /// J_inv (n×6) stored column-major in `jac`, by an LDLᵀ factorisation of the 6×6 Gram matrix
    /// A Aᵀ = J_invᵀ J_inv and one step of iterative refinement. Returns `false` (nothing usable)
    /// when a pivot falls below `LDL_TOL` × the largest diagonal entry or the data are not
    /// finite: the caller then runs the pivoted factorisation, which also makes the rank decision.
    pub(crate) fn min_norm(&mut self, jac: &[f64], w: &[f64; 6]) -> bool {
        let n = jac.len() / 6;
        if n < 6 || jac.len() != 6 * n {
            return false;
        }
        self.reserve(n);
        self.n = n;
        self.r = n - 6;
        self.full = false;
        // G[r][c] = column r of J_inv · column c (each column contiguous).
        let mut g = [[0.0f64; 6]; 6];
        for r in 0..6 {
            let cr = &jac[r * n..r * n + n];
            for c in 0..=r {
                let cc = &jac[c * n..c * n + n];
                let d: f64 = cr.iter().zip(cc).map(|(x, y)| x * y).sum();
                g[r][c] = d;
                g[c][r] = d;
            }
        }
        let gmax = (0..6).fold(0.0f64, |acc, j| acc.max(g[j][j]));
        // `!(x > tol)` also rejects NaN (non-finite A).
        if !(gmax > 0.0) || !gmax.is_finite() {
            return false;
        }
        // G = L D Lᵀ, L unit lower triangular (row-major), dinv = D⁻¹.
        let mut l = [[0.0f64; 6]; 6];
        let mut d = [0.0f64; 6];
        let mut dinv = [0.0f64; 6];
        for j in 0..6 {
            let mut dj = g[j][j];
            for k in 0..j {
                dj -= l[j][k] * l[j][k] * d[k];
            }
            if !(dj > LDL_TOL * gmax) {
                return false;
            }
            d[j] = dj;
            dinv[j] = 1.0 / dj;
            l[j][j] = 1.0;
            for i in j + 1..6 {
                let mut s = g[i][j];
                for k in 0..j {
                    s -= l[i][k] * l[j][k] * d[k];
                }
                l[i][j] = s * dinv[j];
            }
        }
        let tp = &mut self.tp[..n];
        let mut y = ldl_solve(&l, &dinv, w);
        mul_jac(jac, &y, tp);
        // One refinement step: y += G⁻¹(w − A τ_p), τ_p = Aᵀ y = J_inv y.
        let mut res = *w;
        for (r, col) in res.iter_mut().zip(jac.chunks_exact(n)) {
            *r -= col.iter().zip(tp.iter()).map(|(x, t)| x * t).sum::<f64>();
        }
        let dy = ldl_solve(&l, &dinv, &res);
        for (yy, e) in y.iter_mut().zip(dy) {
            *yy += e;
        }
        mul_jac(jac, &y, tp);
        tp.iter().all(|t| t.is_finite())
    }

    /// Factors A = J_invᵀ for J_inv (n×6) stored column-major in `jac` (length 6n, entry (row j of
    /// A, cable i) at `jac[j n + i]`: row j of A is contiguous). Same result as
    /// [`NullSpace::factor`], and `false` for non-finite entries; n = 8 takes a fixed-size path.
    pub(crate) fn factor_jacobian(&mut self, jac: &[f64], w: &[f64; 6]) -> bool {
        self.factor_jacobian_each(jac, &[*w])
    }

    /// [`NullSpace::factor_jacobian`] for several right-hand sides at once, one factorisation:
    /// the minimum-norm solution of `ws[0]` in `tp`, those of the others in `more` (n each).
    pub(crate) fn factor_jacobian_each<const K: usize>(
        &mut self,
        jac: &[f64],
        ws: &[[f64; 6]; K],
    ) -> bool {
        let n = jac.len() / 6;
        if n == 8 && jac.len() == 48 {
            return self.factor_fixed::<8, 2, K>(jac, ws);
        }
        if !jac.iter().fold(true, |acc, x| acc & x.is_finite()) {
            return false;
        }
        self.factor(n, |i, j| jac[j * n + i], ws)
    }

    /// [`NullSpace::factor`] for a compile-time cable count `N` (redundancy `R = N − 6`) on
    /// stack arrays: fully unrolled, no bounds checks in the inner loops, branch-free pivot
    /// search, reciprocal pivots. The pivots are those of the general path.
    fn factor_fixed<const N: usize, const R: usize, const K: usize>(
        &mut self,
        jac: &[f64],
        ws: &[[f64; 6]; K],
    ) -> bool {
        debug_assert!(N == R + 6);
        self.reserve(N);
        self.reserve_more(N, K);
        self.n = N;
        self.r = R;
        self.full = true;
        // Row j of A = J_invᵀ is column j of J_inv: a straight copy.
        let mut m = [[0.0f64; N]; 6];
        for (row, col) in m.iter_mut().zip(jac.chunks_exact(N)) {
            row.copy_from_slice(col);
        }
        let mut cperm = [0usize; N];
        for (i, c) in cperm.iter_mut().enumerate() {
            *c = i;
        }
        let mut rhs = *ws;
        let mut rmax = 0.0;
        // Reciprocal pivots: one division per step, multiplications elsewhere.
        let mut inv = [0.0f64; 6];
        for k in 0..6 {
            // Largest |entry| of the trailing block; ties go to the first in row-major order,
            // as in the general path. Non-negative floats order like their bit patterns (a
            // NaN above +∞).
            let mut best = 0u64;
            for row in m.iter().skip(k) {
                for &x in &row[k..] {
                    best = best.max(x.abs().to_bits());
                }
            }
            let (mut pr, mut pc) = (k, k);
            'find: for (ri, row) in m.iter().enumerate().skip(k) {
                for (c, &x) in row.iter().enumerate().skip(k) {
                    if x.abs().to_bits() == best {
                        pr = ri;
                        pc = c;
                        break 'find;
                    }
                }
            }
            let best = f64::from_bits(best);
            if k == 0 {
                rmax = best;
            }
            // `!(a > b)` also rejects NaN (a NaN's bits exceed those of +∞).
            if !(best > RANK_TOL * rmax) || !best.is_finite() {
                return false;
            }
            m.swap(k, pr);
            for b in rhs.iter_mut() {
                b.swap(k, pr);
            }
            for row in m.iter_mut() {
                row.swap(k, pc);
            }
            cperm.swap(k, pc);
            let (top, bot) = m.split_at_mut(k + 1);
            let prow = &top[k];
            inv[k] = 1.0 / prow[k];
            for (i, row) in bot.iter_mut().enumerate() {
                let f = row[k] * inv[k];
                for (x, p) in row[k..].iter_mut().zip(&prow[k..]) {
                    *x -= f * p;
                }
                for b in rhs.iter_mut() {
                    b[k + 1 + i] -= f * b[k];
                }
            }
        }
        // Back substitution for the K particular solutions and the R null vectors at once:
        // y[q] = U⁻¹ rhs[q] (q < K); y[K + f] = U⁻¹ (−C e_f). N columns hold them (K ≤ 6).
        assert!(K + R <= N, "at most {} right-hand sides", N - R);
        let mut y = [[0.0f64; 6]; N];
        let mut b = [[0.0f64; 6]; N];
        b[..K].copy_from_slice(&rhs);
        for f in 0..R {
            for k in 0..6 {
                b[K + f][k] = -m[k][6 + f];
            }
        }
        for k in (0..6).rev() {
            for (yy, bb) in y.iter_mut().zip(&b).take(K + R) {
                let mut s = bb[k];
                for c in k + 1..6 {
                    s -= m[k][c] * yy[c];
                }
                yy[k] = s * inv[k];
            }
        }
        let mut tps = [[0.0f64; N]; K];
        for (tp, yq) in tps.iter_mut().zip(&y) {
            for k in 0..6 {
                tp[cperm[k]] = yq[k];
            }
        }
        let mut basis = [[0.0f64; N]; R];
        for (f, bf) in basis.iter_mut().enumerate() {
            for k in 0..6 {
                bf[cperm[k]] = y[K + f][k];
            }
            bf[cperm[6 + f]] = 1.0;
        }
        // Orthonormalise (modified Gram–Schmidt, twice) and project τ_p onto range(Aᵀ).
        for f in 0..R {
            let (done, rest) = basis.split_at_mut(f);
            let bf = &mut rest[0];
            for _ in 0..2 {
                for q in done.iter() {
                    let d: f64 = q.iter().zip(bf.iter()).map(|(x, y)| x * y).sum();
                    for (x, qq) in bf.iter_mut().zip(q) {
                        *x -= d * qq;
                    }
                }
            }
            let rn = 1.0 / bf.iter().map(|x| x * x).sum::<f64>().sqrt();
            for x in bf.iter_mut() {
                *x *= rn;
            }
        }
        for tp in tps.iter_mut() {
            for _ in 0..2 {
                for q in basis.iter() {
                    let d: f64 = q.iter().zip(tp.iter()).map(|(x, y)| x * y).sum();
                    for (x, qq) in tp.iter_mut().zip(q) {
                        *x -= d * qq;
                    }
                }
            }
        }
        self.tp[..N].copy_from_slice(&tps[0]);
        for (dst, src) in self.more[..(K - 1) * N].chunks_exact_mut(N).zip(&tps[1..]) {
            dst.copy_from_slice(src);
        }
        for (dst, src) in self.basis[..N * R].chunks_exact_mut(N).zip(&basis) {
            dst.copy_from_slice(src);
        }
        true
    }

    /// Row i of the null-space basis, entry j.
    #[inline]
    pub(crate) fn nb(&self, i: usize, j: usize) -> f64 {
        self.basis[j * self.n + i]
    }
}

/// Solves L D Lᵀ y = b (L unit lower triangular, `dinv` = D⁻¹).
#[inline]
fn ldl_solve(l: &[[f64; 6]; 6], dinv: &[f64; 6], b: &[f64; 6]) -> [f64; 6] {
    let mut z = *b;
    for i in 1..6 {
        for k in 0..i {
            z[i] -= l[i][k] * z[k];
        }
    }
    for (zi, di) in z.iter_mut().zip(dinv) {
        *zi *= di;
    }
    for i in (0..5).rev() {
        for k in i + 1..6 {
            z[i] -= l[k][i] * z[k];
        }
    }
    z
}

/// t = Aᵀ y = J_inv y for J_inv (n×6, t.len() = n) stored column-major in `jac`.
#[inline]
fn mul_jac(jac: &[f64], y: &[f64; 6], t: &mut [f64]) {
    let n = t.len();
    t.fill(0.0);
    for (col, &yy) in jac.chunks_exact(n).zip(y) {
        for (ti, &x) in t.iter_mut().zip(col) {
            *ti += x * yy;
        }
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

#[cfg(test)]
mod tests {
    use super::*;

    /// One factorisation for three right-hand sides gives, for each, the bits of its own
    /// factorisation (the same operations in the same order), and those solve `A τ = w` with
    /// `τ ⟂ ker A`: 8 cables (the fixed-size path) and 6, 7, 9, 12 (the general one).
    #[test]
    fn several_right_hand_sides_share_one_factorisation() {
        let mut seed = 0x5EED_u64;
        let mut next = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        for n in [6, 7, 8, 9, 12] {
            for _ in 0..50 {
                let jac: Vec<f64> = (0..6 * n).map(|_| next()).collect();
                let ws: [[f64; 6]; 3] = std::array::from_fn(|_| std::array::from_fn(|_| next()));
                let mut each = NullSpace::new(n);
                assert!(each.factor_jacobian_each(&jac, &ws));
                for (q, w) in ws.iter().enumerate() {
                    let mut one = NullSpace::new(n);
                    assert!(one.factor_jacobian(&jac, w));
                    let got = if q == 0 {
                        &each.tp[..n]
                    } else {
                        &each.more[(q - 1) * n..q * n]
                    };
                    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                    assert_eq!(bits(got), bits(&one.tp[..n]), "n = {n}, rhs {q}");
                    assert_eq!(
                        bits(&each.basis[..n * (n - 6)]),
                        bits(&one.basis[..n * (n - 6)])
                    );
                    for (j, wj) in w.iter().enumerate() {
                        let row: f64 = (0..n).map(|i| jac[j * n + i] * got[i]).sum();
                        assert!((row - wj).abs() < 1e-9, "n = {n}: A τ − w = {}", row - wj);
                    }
                    for f in 0..n - 6 {
                        let d: f64 = (0..n).map(|i| each.nb(i, f) * got[i]).sum();
                        assert!(d.abs() < 1e-9, "τ not ⟂ ker A: {d}");
                    }
                }
            }
        }
    }
}
