//! General-r exact QP: the least-distance problem `min ‖λ‖²  s.t.  g_k·λ ≥ b_k` in null-space
//! coordinates (‖τ‖² = ‖τ_p‖² + ‖λ‖² because N is orthonormal and τ_p ⟂ ker A), solved by the
//! Goldfarb–Idnani dual active-set method with Hessian I (so the factor J is an orthogonal
//! matrix updated by Givens rotations, together with the upper-triangular R of the active
//! normals: Jᵀ N_A = [R; 0]). It starts from the unconstrained optimum λ = 0, adds the most
//! violated constraint (violation measured in distance units, constraints are normalised) and
//! drops constraints whose multiplier would turn negative; infeasibility is detected when no
//! primal or dual step exists. The method is finite and exact; the final λ is recomputed from
//! the active set (λ = J₁ R⁻ᵀ b_A) and kept when it stays feasible. Tolerance `tol` is in
//! distance (≥ newton) units; steps with ‖z‖ ≤ 1e-10 count as purely dual.

use super::Cons;

/// Result of [`Ldp::solve`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum LdpStatus {
    Optimal,
    Infeasible,
    /// Iteration cap hit (should not happen; reported as a method failure).
    Failed,
}

/// Reusable buffers.
#[derive(Clone, Debug, Default)]
pub(crate) struct Ldp {
    /// Solution λ (length r).
    pub x: Vec<f64>,
    j: Vec<f64>,
    rm: Vec<f64>,
    d: Vec<f64>,
    z: Vec<f64>,
    rr: Vec<f64>,
    u: Vec<f64>,
    act: Vec<usize>,
    cp: Vec<f64>,
    y: Vec<f64>,
    inact: Vec<bool>,
}

impl Ldp {
    pub(crate) fn new() -> Self {
        Self::default()
    }

    fn resize(&mut self, r: usize, m: usize) {
        self.x.resize(r, 0.0);
        self.j.resize(r * r, 0.0);
        self.rm.resize(r * r, 0.0);
        self.d.resize(r, 0.0);
        self.z.resize(r, 0.0);
        self.rr.resize(r, 0.0);
        self.u.resize(r, 0.0);
        self.act.resize(r, 0);
        self.cp.resize(r, 0.0);
        self.y.resize(r, 0.0);
        self.inact.resize(m, false);
    }

    /// Solves the LDP for the constraints `cons`; the solution is left in `self.x`.
    pub(crate) fn solve(&mut self, cons: &Cons, tol: f64) -> LdpStatus {
        let r = cons.r;
        let m = cons.m;
        self.resize(r, m);
        self.x.fill(0.0);
        self.inact[..m].fill(false);
        self.j.fill(0.0);
        for i in 0..r {
            self.j[i * r + i] = 1.0;
        }
        let mut q = 0usize;
        let max_iter = 20 * (m + r) + 100;
        let mut iter = 0;
        let slack = |x: &[f64], k: usize| -> f64 {
            let g = &cons.g[k * r..(k + 1) * r];
            let mut s = -cons.b[k];
            for (gi, xi) in g.iter().zip(x) {
                s += gi * xi;
            }
            s / cons.nrm[k]
        };
        loop {
            let mut p = usize::MAX;
            let mut smin = -tol;
            for k in 0..m {
                if self.inact[k] {
                    continue;
                }
                let s = slack(&self.x, k);
                if s < smin {
                    smin = s;
                    p = k;
                }
            }
            if p == usize::MAX {
                break;
            }
            let mut uplus = 0.0;
            for l in 0..r {
                self.cp[l] = cons.g[p * r + l] / cons.nrm[p];
            }
            loop {
                iter += 1;
                if iter > max_iter {
                    return LdpStatus::Failed;
                }
                // d = Jᵀ c_p, z = J₂ d₂, rr = R⁻¹ d₁.
                for i in 0..r {
                    let col = &self.j[i * r..(i + 1) * r];
                    self.d[i] = col.iter().zip(&self.cp).map(|(a, b)| a * b).sum();
                }
                self.z.fill(0.0);
                for i in q..r {
                    let di = self.d[i];
                    for l in 0..r {
                        self.z[l] += self.j[i * r + l] * di;
                    }
                }
                for i in (0..q).rev() {
                    let mut s = self.d[i];
                    for k in i + 1..q {
                        s -= self.rm[k * r + i] * self.rr[k];
                    }
                    self.rr[i] = s / self.rm[i * r + i];
                }
                let mut t1 = f64::INFINITY;
                let mut lblock = usize::MAX;
                for i in 0..q {
                    if self.rr[i] > 1e-14 {
                        let t = self.u[i] / self.rr[i];
                        if t < t1 {
                            t1 = t;
                            lblock = i;
                        }
                    }
                }
                let zz: f64 = self.z.iter().zip(&self.cp).map(|(a, b)| a * b).sum();
                let sp = slack(&self.x, p);
                let t2 = if zz > 1e-20 {
                    (-sp / zz).max(0.0)
                } else {
                    f64::INFINITY
                };
                let t = t1.min(t2);
                if t == f64::INFINITY {
                    return LdpStatus::Infeasible;
                }
                for i in 0..q {
                    self.u[i] -= t * self.rr[i];
                }
                uplus += t;
                if t2 == f64::INFINITY {
                    self.drop_active(lblock, &mut q, r);
                    continue;
                }
                for l in 0..r {
                    self.x[l] += t * self.z[l];
                }
                if t2 <= t1 {
                    self.add_active(p, uplus, &mut q, r);
                    break;
                }
                self.drop_active(lblock, &mut q, r);
            }
        }
        // Refine from the active set: λ = J₁ R⁻ᵀ b_A.
        if q > 0 {
            for i in 0..q {
                let k = self.act[i];
                let mut s = cons.b[k] / cons.nrm[k];
                for l in 0..i {
                    s -= self.rm[i * r + l] * self.y[l];
                }
                self.y[i] = s / self.rm[i * r + i];
            }
            let mut xr = std::mem::take(&mut self.d);
            xr.fill(0.0);
            for i in 0..q {
                let col = &self.j[i * r..(i + 1) * r];
                for (x, jl) in xr.iter_mut().zip(col) {
                    *x += jl * self.y[i];
                }
            }
            if (0..m).all(|k| slack(&xr, k) >= -tol) {
                self.x.copy_from_slice(&xr);
            }
            self.d = xr;
        }
        LdpStatus::Optimal
    }

    fn add_active(&mut self, p: usize, uplus: f64, q: &mut usize, r: usize) {
        // Rotate d so that entries q+1..r vanish, updating J's columns.
        for i in (*q + 1..r).rev() {
            let a = self.d[i - 1];
            let b = self.d[i];
            if b == 0.0 {
                continue;
            }
            let h = a.hypot(b);
            let (c, s) = (a / h, b / h);
            self.d[i - 1] = h;
            self.d[i] = 0.0;
            for l in 0..r {
                let x = self.j[(i - 1) * r + l];
                let y = self.j[i * r + l];
                self.j[(i - 1) * r + l] = c * x + s * y;
                self.j[i * r + l] = -s * x + c * y;
            }
        }
        for i in 0..r {
            self.rm[*q * r + i] = if i <= *q { self.d[i] } else { 0.0 };
        }
        self.u[*q] = uplus;
        self.act[*q] = p;
        self.inact[p] = true;
        *q += 1;
    }

    fn drop_active(&mut self, l: usize, q: &mut usize, r: usize) {
        self.inact[self.act[l]] = false;
        for i in l..*q - 1 {
            self.act[i] = self.act[i + 1];
            self.u[i] = self.u[i + 1];
            for k in 0..r {
                self.rm[i * r + k] = self.rm[(i + 1) * r + k];
            }
        }
        *q -= 1;
        for i in l..*q {
            let a = self.rm[i * r + i];
            let b = self.rm[i * r + i + 1];
            if b == 0.0 {
                continue;
            }
            let h = a.hypot(b);
            let (c, s) = (a / h, b / h);
            for col in i..*q {
                let x = self.rm[col * r + i];
                let y = self.rm[col * r + i + 1];
                self.rm[col * r + i] = c * x + s * y;
                self.rm[col * r + i + 1] = -s * x + c * y;
            }
            self.rm[i * r + i + 1] = 0.0;
            for k in 0..r {
                let x = self.j[i * r + k];
                let y = self.j[(i + 1) * r + k];
                self.j[i * r + k] = c * x + s * y;
                self.j[(i + 1) * r + k] = -s * x + c * y;
            }
        }
        for k in 0..r {
            self.rm[*q * r + k] = 0.0;
        }
    }
}
