//! Shared fixtures for the tension-solver tests: a seeded RNG, the seed robot, random
//! geometry/poses, a clarabel reference solver and constraint checks.
#![allow(dead_code)]

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus,
    SupportedConeT, ZeroConeT,
};
use nalgebra::{DMatrix, Matrix3, Rotation3, Vector3, Vector6};

/// SplitMix64: tiny, seeded, reproducible.
pub struct Rng(pub u64);

impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.unit()
    }
    pub fn chance(&mut self, p: f64) -> bool {
        self.unit() < p
    }
}

/// Frame exit points u_i and platform points s_i of the 8-cable seed robot.
pub fn seed_robot() -> (Vec<Vector3<f64>>, Vec<Vector3<f64>>) {
    let ux = [-3.5, -3.5, 3.5, 3.5, -3.5, -3.5, 3.5, 3.5];
    let uy = [-3.5, -3.5, -3.5, -3.5, 3.5, 3.5, 3.5, 3.5];
    let sx = [0.3, -0.3, -0.3, 0.3, -0.3, 0.3, 0.3, -0.3];
    let sy = [-0.3, 0.3, -0.3, 0.3, -0.3, 0.3, -0.3, 0.3];
    let sz = [-0.3, 0.3, 0.3, -0.3, -0.3, 0.3, 0.3, -0.3];
    let u = (0..8).map(|i| Vector3::new(ux[i], uy[i], 3.5)).collect();
    let s = (0..8).map(|i| Vector3::new(sx[i], sy[i], sz[i])).collect();
    (u, s)
}

/// Structure matrix A = J⁻ᵀ (6×N) at platform position `o` and orientation `r`.
pub fn structure(
    u: &[Vector3<f64>],
    s: &[Vector3<f64>],
    o: &Vector3<f64>,
    r: &Matrix3<f64>,
) -> DMatrix<f64> {
    let n = u.len();
    let mut a = DMatrix::zeros(6, n);
    for i in 0..n {
        let rs = r * s[i];
        let l = rs + o - u[i];
        let lh = l / l.norm();
        let m = rs.cross(&lh);
        for k in 0..3 {
            a[(k, i)] = lh[k];
            a[(3 + k, i)] = m[k];
        }
    }
    a
}

pub fn rotation(rx: f64, ry: f64, rz: f64) -> Matrix3<f64> {
    *Rotation3::from_euler_angles(rx, ry, rz).matrix()
}

/// Random geometry near the cube frame: N cables, exit points jittered around the cube's
/// corners (the seed's 8 for the first 8 cables, random corners for extra ones; with
/// probability `p_low` a cable leaves from the bottom of the frame instead).
pub fn random_geometry(
    rng: &mut Rng,
    n: usize,
    p_low: f64,
) -> (Vec<Vector3<f64>>, Vec<Vector3<f64>>) {
    let (u0, s0) = seed_robot();
    let mut u = Vec::with_capacity(n);
    let mut s = Vec::with_capacity(n);
    for i in 0..n {
        let (mut ui, mut si) = if i < 8 {
            (u0[i], s0[i])
        } else {
            let sg = |rng: &mut Rng| if rng.chance(0.5) { 3.5 } else { -3.5 };
            let sp = |rng: &mut Rng| if rng.chance(0.5) { 0.3 } else { -0.3 };
            (
                Vector3::new(sg(rng), sg(rng), 3.5),
                Vector3::new(sp(rng), sp(rng), sp(rng)),
            )
        };
        if rng.chance(p_low) {
            ui.z = -3.5;
        }
        for k in 0..3 {
            ui[k] += rng.range(-0.3, 0.3);
            si[k] += rng.range(-0.05, 0.05);
        }
        u.push(ui);
        s.push(si);
    }
    (u, s)
}

/// Random pose inside the workspace.
pub fn random_pose(rng: &mut Rng) -> (Vector3<f64>, Matrix3<f64>) {
    let o = Vector3::new(
        rng.range(-1.5, 1.5),
        rng.range(-1.5, 1.5),
        rng.range(-1.0, 2.0),
    );
    let r = rotation(
        rng.range(-0.25, 0.25),
        rng.range(-0.25, 0.25),
        rng.range(-0.25, 0.25),
    );
    (o, r)
}

/// Which reference problem to hand to clarabel.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RefKind {
    /// min ‖τ‖².
    Qp,
    /// min Σ τ.
    Lp,
    /// max ρ s.t. t_min + ρ ≤ τ ≤ t_max − ρ, ρ ≤ 1: the signed distance to infeasibility.
    Margin,
}

/// Clarabel reference result.
pub struct RefSol {
    pub status: SolverStatus,
    pub x: Vec<f64>,
    pub obj: f64,
}

fn dense_to_csc(rows: &[Vec<f64>], ncols: usize) -> CscMatrix<f64> {
    let mut colptr = vec![0usize];
    let mut rowval = Vec::new();
    let mut nzval = Vec::new();
    for j in 0..ncols {
        for (i, row) in rows.iter().enumerate() {
            if row[j] != 0.0 {
                rowval.push(i);
                nzval.push(row[j]);
            }
        }
        colptr.push(rowval.len());
    }
    CscMatrix::new(rows.len(), ncols, colptr, rowval, nzval)
}

/// Solves the reference problem with tight clarabel tolerances (the margin capped at 1 N: its
/// sign is the feasibility).
pub fn clarabel_ref(
    a: &DMatrix<f64>,
    w: &Vector6<f64>,
    lo: &[f64],
    hi: &[f64],
    kind: RefKind,
) -> RefSol {
    clarabel_ref_capped(a, w, lo, hi, kind, 1.0)
}

/// [`clarabel_ref`] with the margin `ρ ≤ cap` (`kind` = [`RefKind::Margin`]: max ρ such that
/// `t_min + ρ ≤ τ ≤ t_max − ρ`, `Aτ = w`).
pub fn clarabel_ref_capped(
    a: &DMatrix<f64>,
    w: &Vector6<f64>,
    lo: &[f64],
    hi: &[f64],
    kind: RefKind,
    cap: f64,
) -> RefSol {
    let n = a.ncols();
    let nv = if kind == RefKind::Margin { n + 1 } else { n };
    let mut rows: Vec<Vec<f64>> = Vec::new();
    let mut b = Vec::new();
    for i in 0..6 {
        let mut row = vec![0.0; nv];
        for j in 0..n {
            row[j] = a[(i, j)];
        }
        rows.push(row);
        b.push(w[i]);
    }
    for j in 0..n {
        // −τ_j (+ρ) ≤ −t_min
        let mut row = vec![0.0; nv];
        row[j] = -1.0;
        if kind == RefKind::Margin {
            row[n] = 1.0;
        }
        rows.push(row);
        b.push(-lo[j]);
        if hi[j].is_finite() {
            let mut row = vec![0.0; nv];
            row[j] = 1.0;
            if kind == RefKind::Margin {
                row[n] = 1.0;
            }
            rows.push(row);
            b.push(hi[j]);
        }
    }
    if kind == RefKind::Margin {
        let mut row = vec![0.0; nv];
        row[n] = 1.0;
        rows.push(row);
        b.push(cap);
    }
    let nineq = rows.len() - 6;
    let acsc = dense_to_csc(&rows, nv);
    let (p, q) = match kind {
        RefKind::Qp => {
            let mut pr = vec![vec![0.0; nv]; nv];
            for (j, r) in pr.iter_mut().enumerate() {
                r[j] = 2.0;
            }
            (dense_to_csc(&pr, nv), vec![0.0; nv])
        }
        RefKind::Lp => (CscMatrix::zeros((nv, nv)), vec![1.0; nv]),
        RefKind::Margin => {
            let mut q = vec![0.0; nv];
            q[n] = -1.0;
            (CscMatrix::zeros((nv, nv)), q)
        }
    };
    let cones: [SupportedConeT<f64>; 2] = [ZeroConeT(6), NonnegativeConeT(nineq)];
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .tol_gap_abs(1e-10)
        .tol_gap_rel(1e-10)
        .tol_feas(1e-10)
        .max_iter(400)
        .build()
        .expect("settings");
    let mut solver = DefaultSolver::new(&p, &q, &acsc, &b, &cones, settings).expect("clarabel");
    solver.solve();
    let x = solver.solution.x.clone();
    let obj = match kind {
        RefKind::Qp => x.iter().map(|t| t * t).sum(),
        RefKind::Lp => x.iter().sum(),
        RefKind::Margin => x[n],
    };
    RefSol {
        status: solver.solution.status,
        x,
        obj,
    }
}

/// [`clarabel_ref`] on the problem with tensions in units of 1/`k` (wrench and limits times
/// `k`), objective converted back.
pub fn clarabel_ref_scaled(
    a: &DMatrix<f64>,
    w: &Vector6<f64>,
    lo: &[f64],
    hi: &[f64],
    kind: RefKind,
    k: f64,
) -> RefSol {
    let lo2: Vec<f64> = lo.iter().map(|x| x * k).collect();
    let hi2: Vec<f64> = hi.iter().map(|x| x * k).collect();
    let mut r = clarabel_ref(a, &(w * k), &lo2, &hi2, kind);
    for x in r.x.iter_mut() {
        *x /= k;
    }
    r.obj = match kind {
        RefKind::Qp => r.obj / (k * k),
        _ => r.obj / k,
    };
    r
}

/// Bounds met to `tol·max(1,|limit|)` and ‖Aτ − w‖∞ ≤ `tol·max(1, ‖w‖∞, scale)`.
pub fn check_tau(
    a: &DMatrix<f64>,
    w: &Vector6<f64>,
    lo: &[f64],
    hi: &[f64],
    tau: &[f64],
    tol: f64,
) -> Result<(), String> {
    if !tau.iter().all(|t| t.is_finite()) {
        return Err("non-finite tension".into());
    }
    for i in 0..tau.len() {
        if tau[i] < lo[i] - tol * lo[i].abs().max(1.0) {
            return Err(format!("tau[{i}] = {} < t_min {}", tau[i], lo[i]));
        }
        if tau[i] > hi[i] + tol * hi[i].abs().max(1.0) {
            return Err(format!("tau[{i}] = {} > t_max {}", tau[i], hi[i]));
        }
    }
    let t = nalgebra::DVector::from_column_slice(tau);
    let res = a * t - nalgebra::DVector::from_column_slice(w.as_slice());
    let scale = w
        .amax()
        .max(1.0)
        .max(tau.iter().fold(0.0f64, |m, x| m.max(x.abs())));
    if res.amax() > tol * scale {
        return Err(format!("equality residual {} (scale {scale})", res.amax()));
    }
    Ok(())
}

pub fn rel_diff(a: f64, b: f64) -> f64 {
    (a - b).abs() / a.abs().max(b.abs()).max(1.0)
}

/// The six faces of a box as quads of its corners, outward: corner k has the signs of bits 0, 1
/// and 2 of k along x, y and z (as `Cuboid::corners` numbers them).
pub const BOX_FACES: [[usize; 4]; 6] = [
    [0, 2, 3, 1],
    [4, 5, 7, 6],
    [0, 1, 5, 4],
    [2, 6, 7, 3],
    [0, 4, 6, 2],
    [1, 3, 7, 5],
];
