//! Fast, exact tension distribution for cable-driven parallel robots.
//!
//! The solver takes `J_inv` (N×6, N ≥ 6; what inverse kinematics gives, see
//! [`crate::kinematics::CableState`]) and works with the structure matrix A = J_invᵀ (6×N),
//! whose rows are J_inv's columns, contiguous in memory. A is factored by Gaussian elimination with
//! complete pivoting (`nullspace.rs`), which yields the minimum-norm solution τ_p = A⁺w, an
//! orthonormal null-space basis N (N×r, r = N − 6, τ_p ⟂ N) and the rank test (a pivot below 1e-9 ×
//! the largest ⇒ [`FastStatus::Singular`]). For [`FastMethod::ExactQp`], τ_p alone is first
//! computed from the normal equations (LDLᵀ of A Aᵀ with one refinement step, accepted only when
//! well conditioned); when it lies within the limits it is the optimum and no null-space basis is
//! built, otherwise the pivoted factorisation runs as for every other method. Every solution of
//! Aτ = w is τ = τ_p + Nλ, and the limits become half-spaces in λ. For r = 2 (8 cables) the feasible
//! set is a convex polygon built exactly by half-plane clipping (see `polygon.rs`): the QP optimum
//! is the polygon point closest to the origin (‖τ‖² = ‖τ_p‖² + ‖λ‖²), the LP optimum the vertex
//! minimising (Nᵀ1)·λ and the barycentric solution the area centroid. For other r the QP is a
//! least-distance problem solved by the Goldfarb–Idnani dual active-set method (`ldp.rs`), the LP
//! by a bounded-variable simplex in τ (`simplex.rs`), and the barycentric generalisation is the
//! Chebyshev centre of the feasible polytope in λ (the centre of the largest inscribed ball, one
//! LP; for r = 1 the midpoint of the segment, for r = 0 the unique solution A⁻¹w). Closed-form
//! methods are in `closed_form.rs`; the smooth (log-barrier) minimum norm in `smooth.rs`.
//!
//! Tolerances: a limit counts as met when violated by at most `FEAS_TOL · S` newtons, with
//! `S = max(1, ‖τ_p‖∞, max |finite limit|)`; feasible results are then clamped into the limits
//! exactly, so the limits hold exactly and ‖Aτ − w‖ stays at rounding level. With an infinite
//! t_max the polygon is clipped from the square |λ|∞ ≤ 1e4·S, and again from |λ|∞ ≤ 1e9·S when
//! that one is empty or the answer lies on its border: a feasible set entirely beyond 1e9·S is
//! reported infeasible, and a polygon reaching the larger square is treated as unbounded. t_min must be finite (cables cannot push): an infinite or
//! NaN t_min, t_min > t_max, NaN in w or mismatched lengths are reported as
//! [`FastStatus::Infeasible`]; a non-finite A as [`FastStatus::Singular`]. Nothing panics and
//! returned tensions are always finite.

// `!(x > tol)` is used on purpose throughout: unlike `x <= tol` it also rejects NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod closed_form;
mod ldp;
mod margin;
mod nullspace;
mod polygon;
mod simplex;
mod smooth;
pub use smooth::SMOOTH_SHARE;

use closed_form::{midpoints, project, ImprovedWs};
use ldp::{Ldp, LdpStatus};
use nalgebra::{DMatrix, DVector, Vector6};
pub(crate) use nullspace::NullSpace;
use polygon::{PolyLp, Polygon};
use simplex::{LpStatus, Simplex};

/// Relative feasibility tolerance (multiplied by the problem scale S, see the module docs).
pub const FEAS_TOL: f64 = 1e-10;
/// Null-space rows shorter than this mark cables whose tension is fixed by the equality.
const FIXED_TOL: f64 = 1e-12;
/// Half-width of the clipping square, in units of S, when some t_max is infinite.
const BIG: f64 = 1e4;
/// Second, larger square tried when the first one is empty or too small.
const BIG2: f64 = 1e9;

/// Tension-distribution objective.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum FastMethod {
    /// Exact minimiser of ‖τ‖².
    ExactQp,
    /// Exact minimiser of Σ τ_i (any optimal vertex when the optimum is not unique).
    ExactLp,
    /// Area centroid of the feasible polygon for r = 2; Chebyshev centre (largest inscribed ball
    /// in null-space coordinates) of the feasible polytope for r ≥ 3; segment midpoint for r = 1.
    Barycentric,
    /// Pott's closed form τ = τ_m + A⁺(w − Aτ_m), τ_m = (t_min + t_max)/2 (t_max = ∞: τ_m =
    /// t_min + max(‖A⁺w‖∞, 1)); conservative.
    ClosedForm,
    /// Pott's improved closed form (fix the worst violator at its limit and repeat).
    ImprovedClosedForm,
    /// Minimum norm with a logarithmic barrier at the limits (`smooth.rs`): analytic in the
    /// pose and the wrench, no active-set kinks.
    SmoothQp,
}

/// Verdict of a solve.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum FastStatus {
    /// Limits and equality met.
    Feasible,
    /// No τ within the limits balances the wrench (the feasible set is empty).
    Infeasible,
    /// A closed-form method failed although the problem is feasible (it is conservative).
    /// Closed-form failures on infeasible problems are reported as [`FastStatus::Infeasible`].
    MethodFailed,
    /// The structure matrix has rank < 6: the wrench cannot be balanced in general.
    Singular,
    /// The objective is unbounded / the centroid undefined (unbounded feasible polygon or
    /// polytope for [`FastMethod::Barycentric`] with t_max = ∞). `tensions` then holds the
    /// feasible minimum-norm solution.
    Unbounded,
}

/// Result of [`FastTensionSolver::solve`].
#[derive(Clone, Debug, PartialEq)]
pub struct FastOutcome {
    /// Cable tensions (length N). Always finite: when not feasible, the minimum-norm solution
    /// A⁺w (or zeros for [`FastStatus::Singular`] and invalid input).
    pub tensions: DVector<f64>,
    /// Verdict.
    pub status: FastStatus,
    /// Σ τ_i for [`FastMethod::ExactLp`], ‖τ‖² for every other method; `+∞` unless
    /// `status` is [`FastStatus::Feasible`].
    pub objective: f64,
}

/// Constraints `g_k·λ ≥ b_k` in null-space coordinates (row-major g, k < m).
#[derive(Clone, Debug, Default)]
pub(crate) struct Cons {
    pub r: usize,
    pub m: usize,
    pub g: Vec<f64>,
    pub b: Vec<f64>,
    pub nrm: Vec<f64>,
    /// Cable of constraint k and whether it is the upper limit.
    pub cable: Vec<(usize, bool)>,
}

impl Cons {
    /// Largest violation `b_k − g_k·x` in newtons (−∞ without constraints).
    pub(crate) fn max_violation(&self, x: &[f64]) -> f64 {
        let r = self.r;
        let mut v = f64::NEG_INFINITY;
        for k in 0..self.m {
            let s: f64 = self.g[k * r..(k + 1) * r]
                .iter()
                .zip(x)
                .map(|(a, b)| a * b)
                .sum();
            v = v.max(self.b[k] - s);
        }
        v
    }
}

/// Reusable tension solver. Buffers are sized for `n_cables` at construction; a problem with a
/// different cable count resizes them (the only allocation outside [`FastTensionSolver::solve`]'s
/// output vector; [`FastTensionSolver::solve_into`] does not allocate for a fixed N with r = 2).
#[derive(Clone, Debug)]
pub struct FastTensionSolver {
    ns: NullSpace,
    cons: Cons,
    poly: Polygon,
    ldp: Ldp,
    lp: Simplex,
    imp: ImprovedWs,
    tau_m: Vec<f64>,
    lam: Vec<f64>,
    w: [f64; 6],
    tol: f64,
    fixed_ok: bool,
    /// The capacity margin's LP (`margin.rs`), made on first use.
    margin_lp: Option<crate::lp::DenseLp>,
    /// Its unboundedness test (`margin.rs`), made on first use.
    closure_lp: Option<crate::lp::DenseLp>,
}

impl FastTensionSolver {
    /// Creates a solver with buffers for `n_cables` cables.
    pub fn new(n_cables: usize) -> Self {
        let r = n_cables.saturating_sub(6);
        let mc = 2 * n_cables;
        Self {
            ns: NullSpace::new(n_cables),
            cons: Cons {
                r,
                m: 0,
                g: Vec::with_capacity(mc * r),
                b: Vec::with_capacity(mc),
                nrm: Vec::with_capacity(mc),
                cable: Vec::with_capacity(mc),
            },
            poly: Polygon::new(n_cables),
            ldp: Ldp::new(),
            lp: Simplex::new(),
            imp: ImprovedWs::new(n_cables),
            tau_m: vec![0.0; n_cables],
            lam: vec![0.0; r.max(2)],
            w: [0.0; 6],
            tol: 0.0,
            fixed_ok: true,
            margin_lp: None,
            closure_lp: None,
        }
    }

    /// Solves the tension distribution `J_invᵀ τ = wrench`, `t_min ≤ τ ≤ t_max` for `method`.
    /// `jacobian` is J_inv, N×6 (row i = [l̂_iᵀ, ((R s_i) × l̂_i)ᵀ]); `t_max` entries may be
    /// `+∞`, `t_min` must be finite.
    pub fn solve(
        &mut self,
        jacobian: &DMatrix<f64>,
        wrench: &Vector6<f64>,
        t_min: &[f64],
        t_max: &[f64],
        method: FastMethod,
    ) -> FastOutcome {
        let mut tensions = DVector::zeros(jacobian.nrows());
        let (status, objective) = self.solve_into(
            jacobian,
            wrench,
            t_min,
            t_max,
            method,
            tensions.as_mut_slice(),
        );
        FastOutcome {
            tensions,
            status,
            objective,
        }
    }

    /// Allocation-free form of [`FastTensionSolver::solve`]: writes the tensions to `out`
    /// (length N) and returns the status and objective.
    pub fn solve_into(
        &mut self,
        jacobian: &DMatrix<f64>,
        wrench: &Vector6<f64>,
        t_min: &[f64],
        t_max: &[f64],
        method: FastMethod,
        out: &mut [f64],
    ) -> (FastStatus, f64) {
        out.fill(0.0);
        if out.len() != jacobian.nrows() {
            return (FastStatus::Infeasible, f64::INFINITY);
        }
        // The QP needs no null-space basis when τ_p is within the limits (then it is the
        // optimum): try the cheap τ_p-only path first.
        let quick = method == FastMethod::ExactQp;
        if let Err(st) = self.prepare(jacobian, wrench, t_min, t_max, quick) {
            return (st, f64::INFINITY);
        }
        let n = out.len();
        let (lo, hi) = (t_min, t_max);
        if quick && self.within(&self.ns.tp[..n], lo, hi) {
            out.copy_from_slice(&self.ns.tp[..n]);
            return self.finish(method, FastStatus::Feasible, lo, hi, out);
        }
        if !self.ns.full {
            if let Err(st) = self.prepare(jacobian, wrench, t_min, t_max, false) {
                return (st, f64::INFINITY);
            }
        }
        let status = match method {
            FastMethod::ExactQp => self.exact_qp(lo, hi, out),
            FastMethod::ExactLp => self.exact_lp(jacobian, lo, hi, out),
            FastMethod::Barycentric => self.barycentric(jacobian, lo, hi, out),
            FastMethod::SmoothQp => self.smooth_qp(jacobian, lo, hi, out),
            FastMethod::ClosedForm | FastMethod::ImprovedClosedForm => {
                midpoints(lo, hi, &self.ns.tp[..n], &mut self.tau_m[..n]);
                project(&self.ns, &self.tau_m[..n], out);
                if self.within(out, lo, hi)
                    || (method == FastMethod::ImprovedClosedForm
                        && self
                            .imp
                            .run(jacobian, &self.w, lo, hi, &self.tau_m[..n], out, self.tol))
                {
                    FastStatus::Feasible
                } else if self.feasible_exact(lo, hi) {
                    FastStatus::MethodFailed
                } else {
                    FastStatus::Infeasible
                }
            }
        };
        self.finish(method, status, lo, hi, out)
    }

    /// Clamps a feasible result into the limits and computes the objective, or writes the
    /// fallback tensions of a failure.
    fn finish(
        &self,
        method: FastMethod,
        status: FastStatus,
        lo: &[f64],
        hi: &[f64],
        out: &mut [f64],
    ) -> (FastStatus, f64) {
        let n = out.len();
        if status == FastStatus::Feasible || status == FastStatus::Unbounded {
            for i in 0..n {
                out[i] = out[i].clamp(lo[i], hi[i]);
            }
            let obj = if method == FastMethod::ExactLp {
                out.iter().sum()
            } else {
                out.iter().map(|t| t * t).sum()
            };
            if status == FastStatus::Unbounded {
                return (status, f64::INFINITY);
            }
            (status, obj)
        } else {
            if status != FastStatus::MethodFailed {
                out.copy_from_slice(&self.ns.tp[..n]);
            }
            if !out.iter().all(|t| t.is_finite()) {
                out.fill(0.0);
            }
            (status, f64::INFINITY)
        }
    }

    /// Whether some τ with `t_min ≤ τ ≤ t_max` satisfies `J_invᵀ τ = wrench` (within the
    /// tolerance of the module docs), `jacobian` = J_inv (N×6). Rank-deficient or invalid input
    /// gives `false`.
    pub fn is_feasible(
        &mut self,
        jacobian: &DMatrix<f64>,
        wrench: &Vector6<f64>,
        t_min: &[f64],
        t_max: &[f64],
    ) -> bool {
        if self.prepare(jacobian, wrench, t_min, t_max, false).is_err() {
            return false;
        }
        self.feasible_exact(t_min, t_max)
    }

    fn prepare(
        &mut self,
        jac: &DMatrix<f64>,
        w: &Vector6<f64>,
        lo: &[f64],
        hi: &[f64],
        tp_only: bool,
    ) -> Result<(), FastStatus> {
        let n = jac.nrows();
        if jac.ncols() != 6 || lo.len() != n || hi.len() != n {
            return Err(FastStatus::Infeasible);
        }
        if n < 6 {
            return Err(FastStatus::Singular);
        }
        // Non-short-circuiting checks (`&`, `|` on bools): no data-dependent branches.
        let bad_lim = lo.iter().zip(hi).fold(false, |acc, (l, h)| {
            acc | !l.is_finite() | h.is_nan() | !(l <= h)
        });
        let bad_w = w.iter().fold(false, |acc, x| acc | !x.is_finite());
        if bad_lim | bad_w {
            return Err(FastStatus::Infeasible);
        }
        self.w = [w[0], w[1], w[2], w[3], w[4], w[5]];
        // With `tp_only`, τ_p alone from the normal equations when they are well conditioned
        // (the basis is then computed later if needed); otherwise (and when that path
        // declines) the pivoted factorisation, which also rejects a non-finite A.
        let ok = (tp_only && self.ns.min_norm(jac.as_slice(), &self.w))
            || self.ns.factor_jacobian(jac.as_slice(), &self.w);
        if !ok {
            return Err(FastStatus::Singular);
        }
        if self.tau_m.len() < n {
            self.tau_m.resize(n, 0.0);
        }
        // S = max(1, ‖τ_p‖∞, max |finite limit|); every value here is finite except possibly
        // t_max = +∞ (skipped), and non-negative floats order like their bit patterns.
        const INF: u64 = 0x7ff0_0000_0000_0000;
        let mut sc = 1.0f64.to_bits();
        for ((t, l), h) in self.ns.tp[..n].iter().zip(lo).zip(hi) {
            let hb = h.abs().to_bits();
            let hb = if hb < INF { hb } else { 0 };
            sc = sc.max(t.abs().to_bits()).max(l.abs().to_bits()).max(hb);
        }
        self.tol = FEAS_TOL * f64::from_bits(sc);
        Ok(())
    }

    fn within(&self, t: &[f64], lo: &[f64], hi: &[f64]) -> bool {
        let tol = self.tol;
        t.iter()
            .zip(lo.iter().zip(hi))
            .all(|(&x, (&l, &h))| x >= l - tol && x <= h + tol)
    }

    fn build_cons(&mut self, lo: &[f64], hi: &[f64]) {
        let ns = &self.ns;
        let (n, r) = (ns.n, ns.r);
        let c = &mut self.cons;
        c.r = r;
        c.m = 0;
        c.g.clear();
        c.b.clear();
        c.nrm.clear();
        c.cable.clear();
        self.fixed_ok = true;
        for i in 0..n {
            let mut nr2 = 0.0;
            for j in 0..r {
                nr2 += ns.nb(i, j) * ns.nb(i, j);
            }
            let nr = nr2.sqrt();
            let tp = ns.tp[i];
            if !(nr > FIXED_TOL) {
                if tp < lo[i] - self.tol || tp > hi[i] + self.tol {
                    self.fixed_ok = false;
                }
                continue;
            }
            for j in 0..r {
                c.g.push(ns.nb(i, j));
            }
            c.b.push(lo[i] - tp);
            c.nrm.push(nr);
            c.cable.push((i, false));
            if hi[i].is_finite() {
                for j in 0..r {
                    c.g.push(-ns.nb(i, j));
                }
                c.b.push(tp - hi[i]);
                c.nrm.push(nr);
                c.cable.push((i, true));
            }
        }
        c.m = c.b.len();
    }

    /// Half-width of the clipping square at `level` (0 or 1), and whether the square provably
    /// contains the whole polygon (every t_max finite).
    fn box_size(&self, lo: &[f64], hi: &[f64], level: usize) -> (f64, bool) {
        if hi.iter().all(|h| h.is_finite()) {
            let s: f64 = lo.iter().zip(hi).map(|(l, h)| (l * l).max(h * h)).sum();
            (1.01 * s.sqrt() + 1.0, true)
        } else {
            let big = if level == 0 { BIG } else { BIG2 };
            (big * self.tol / FEAS_TOL, false)
        }
    }

    /// τ = τ_p + Nλ into `out`.
    fn lift(&self, lam: &[f64], out: &mut [f64]) {
        let n = self.ns.n;
        out[..n].copy_from_slice(&self.ns.tp[..n]);
        for (j, &l) in lam.iter().enumerate().take(self.ns.r) {
            for (i, o) in out.iter_mut().enumerate().take(n) {
                *o += self.ns.nb(i, j) * l;
            }
        }
    }

    /// Builds the r = 2 polygon in the level-0 square, or in the level-1 square when the
    /// level-0 one is empty and could be too small. Returns `None` when empty, else whether
    /// the square used is the last one (exact or level 1).
    fn polygon(&mut self, lo: &[f64], hi: &[f64]) -> Option<bool> {
        let (m, exact) = self.box_size(lo, hi, 0);
        if self.poly.build(&self.cons, m, self.tol) {
            return Some(exact);
        }
        if exact {
            return None;
        }
        self.polygon_level1(lo, hi).then_some(true)
    }

    fn polygon_level1(&mut self, lo: &[f64], hi: &[f64]) -> bool {
        let (m, _) = self.box_size(lo, hi, 1);
        self.poly.build(&self.cons, m, self.tol)
    }

    /// Closest polygon point to the origin (polygon already built); `None` if the polygon
    /// turned out empty in the larger square.
    fn poly_qp(&mut self, lo: &[f64], hi: &[f64], last: bool) -> Option<[f64; 2]> {
        let (l, on_box) = self.poly.closest_to_origin(&self.cons, self.tol);
        if on_box && !last {
            if !self.polygon_level1(lo, hi) {
                return None;
            }
            return Some(self.poly.closest_to_origin(&self.cons, self.tol).0);
        }
        Some(l)
    }

    fn feasible_exact(&mut self, lo: &[f64], hi: &[f64]) -> bool {
        let n = self.ns.n;
        if self.within(&self.ns.tp[..n], lo, hi) {
            return true;
        }
        self.build_cons(lo, hi);
        if !self.fixed_ok || self.ns.r == 0 {
            return false;
        }
        if self.ns.r == 2 {
            return self.polygon(lo, hi).is_some();
        }
        self.ldp.solve(&self.cons, self.tol) == LdpStatus::Optimal
    }

    fn exact_qp(&mut self, lo: &[f64], hi: &[f64], out: &mut [f64]) -> FastStatus {
        let n = self.ns.n;
        if self.within(&self.ns.tp[..n], lo, hi) {
            out.copy_from_slice(&self.ns.tp[..n]);
            return FastStatus::Feasible;
        }
        self.build_cons(lo, hi);
        if !self.fixed_ok || self.ns.r == 0 {
            return FastStatus::Infeasible;
        }
        self.qp_nonfast(lo, hi, out)
    }

    /// QP once τ_p is known to be infeasible and constraints are built.
    fn qp_nonfast(&mut self, lo: &[f64], hi: &[f64], out: &mut [f64]) -> FastStatus {
        if self.ns.r == 2 {
            let Some(last) = self.polygon(lo, hi) else {
                return FastStatus::Infeasible;
            };
            let Some(l) = self.poly_qp(lo, hi, last) else {
                return FastStatus::Infeasible;
            };
            self.lift(&l, out);
            return FastStatus::Feasible;
        }
        match self.ldp.solve(&self.cons, self.tol) {
            LdpStatus::Optimal => {
                let lam = std::mem::take(&mut self.ldp.x);
                self.lift(&lam, out);
                self.ldp.x = lam;
                FastStatus::Feasible
            }
            LdpStatus::Infeasible => FastStatus::Infeasible,
            LdpStatus::Failed => FastStatus::MethodFailed,
        }
    }

    fn exact_lp(
        &mut self,
        jac: &DMatrix<f64>,
        lo: &[f64],
        hi: &[f64],
        out: &mut [f64],
    ) -> FastStatus {
        let n = self.ns.n;
        self.build_cons(lo, hi);
        if !self.fixed_ok {
            return FastStatus::Infeasible;
        }
        match self.ns.r {
            0 => {
                out.copy_from_slice(&self.ns.tp[..n]);
                if self.within(out, lo, hi) {
                    FastStatus::Feasible
                } else {
                    FastStatus::Infeasible
                }
            }
            2 => {
                let Some(mut last) = self.polygon(lo, hi) else {
                    return FastStatus::Infeasible;
                };
                let mut c = [0.0; 2];
                for (j, cj) in c.iter_mut().enumerate() {
                    *cj = (0..n).map(|i| self.ns.nb(i, j)).sum();
                }
                loop {
                    match self.poly.lp(&self.cons, c, self.tol) {
                        PolyLp::Optimal(l) => {
                            self.lift(&l, out);
                            return FastStatus::Feasible;
                        }
                        PolyLp::Unbounded if !last => {
                            if !self.polygon_level1(lo, hi) {
                                return FastStatus::Infeasible;
                            }
                            last = true;
                        }
                        PolyLp::Unbounded => {
                            let l = self.poly.closest_to_origin(&self.cons, self.tol).0;
                            self.lift(&l, out);
                            return FastStatus::Unbounded;
                        }
                    }
                }
            }
            _ => {
                self.lp.setup(6, n);
                for i in 0..6 {
                    for j in 0..n {
                        self.lp.a[i * n + j] = jac[(j, i)];
                    }
                    self.lp.b[i] = self.w[i];
                }
                self.lp.c.fill(1.0);
                self.lp.lo.copy_from_slice(lo);
                self.lp.up.copy_from_slice(hi);
                self.run_lp(n, lo, hi, out)
            }
        }
    }

    /// Runs the prepared LP; the first n variables are the tensions.
    fn run_lp(&mut self, n: usize, lo: &[f64], hi: &[f64], out: &mut [f64]) -> FastStatus {
        match self.lp.solve(self.tol) {
            LpStatus::Optimal => {
                out.copy_from_slice(&self.lp.x[..n]);
                FastStatus::Feasible
            }
            LpStatus::Infeasible => FastStatus::Infeasible,
            LpStatus::Unbounded => {
                if self.qp_nonfast_or_fast(lo, hi, out) == FastStatus::Feasible {
                    FastStatus::Unbounded
                } else {
                    FastStatus::MethodFailed
                }
            }
            LpStatus::Failed => FastStatus::MethodFailed,
        }
    }

    fn qp_nonfast_or_fast(&mut self, lo: &[f64], hi: &[f64], out: &mut [f64]) -> FastStatus {
        let n = self.ns.n;
        if self.within(&self.ns.tp[..n], lo, hi) {
            out.copy_from_slice(&self.ns.tp[..n]);
            return FastStatus::Feasible;
        }
        self.build_cons(lo, hi);
        self.qp_nonfast(lo, hi, out)
    }

    fn barycentric(
        &mut self,
        jac: &DMatrix<f64>,
        lo: &[f64],
        hi: &[f64],
        out: &mut [f64],
    ) -> FastStatus {
        let n = self.ns.n;
        self.build_cons(lo, hi);
        if !self.fixed_ok {
            return FastStatus::Infeasible;
        }
        match self.ns.r {
            0 => {
                out.copy_from_slice(&self.ns.tp[..n]);
                if self.within(out, lo, hi) {
                    FastStatus::Feasible
                } else {
                    FastStatus::Infeasible
                }
            }
            2 => {
                let Some(last) = self.polygon(lo, hi) else {
                    return FastStatus::Infeasible;
                };
                if self.poly.touches_box()
                    && (last || !self.polygon_level1(lo, hi) || self.poly.touches_box())
                {
                    // Unbounded (or bounded beyond the level-1 square): no centroid; return
                    // the minimum-norm feasible point.
                    return match self.qp_nonfast_or_fast(lo, hi, out) {
                        FastStatus::Feasible => FastStatus::Unbounded,
                        s => s,
                    };
                }
                let l = self.poly.centroid();
                self.lam[0] = l[0];
                self.lam[1] = l[1];
                self.lift(&l, out);
                FastStatus::Feasible
            }
            _ => {
                // Chebyshev centre: variables [τ (n), ρ, s (one per constraint)].
                let mc = self.cons.m;
                let nv = n + 1 + mc;
                self.lp.setup(6 + mc, nv);
                for i in 0..6 {
                    for j in 0..n {
                        self.lp.a[i * nv + j] = jac[(j, i)];
                    }
                    self.lp.b[i] = self.w[i];
                }
                for k in 0..mc {
                    let (i, upper) = self.cons.cable[k];
                    let row = (6 + k) * nv;
                    let sg = if upper { 1.0 } else { -1.0 };
                    self.lp.a[row + i] = 1.0;
                    self.lp.a[row + n] = sg * self.cons.nrm[k];
                    self.lp.a[row + n + 1 + k] = sg;
                    self.lp.b[6 + k] = if upper { hi[i] } else { lo[i] };
                }
                self.lp.lo[..n].copy_from_slice(lo);
                self.lp.up[..n].copy_from_slice(hi);
                self.lp.c[n] = -1.0;
                self.run_lp(n, lo, hi, out)
            }
        }
    }
}
