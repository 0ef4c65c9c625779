//! Differential tests against clarabel on seeded random problems (random geometry near the cube
//! frame, random poses, wrenches and limits). Problems within 1e-5·S of the feasibility
//! boundary (by clarabel's max-margin LP) are skipped here; boundary cases are tested
//! deterministically in `cases.rs`. Needs `[profile.test] opt-level = 2` to stay well under a
//! minute.

use crate::common::*;
use cdpr::core::tension::fast::{FastMethod, FastStatus, FastTensionSolver};
use clarabel::solver::SolverStatus;
use nalgebra::{DMatrix, DVector, Vector2, Vector6};

/// The centroid of the feasible polygon of a problem with r = N − 6 = 2, computed independently of
/// the solver: a null-space basis from nalgebra's SVD, the polygon clipped from a large square by
/// every limit (Sutherland–Hodgman), its area centroid by the shoelace formula, mapped back to
/// tensions. `None` when the polygon is empty or degenerate.
fn independent_centroid(
    a: &DMatrix<f64>,
    w: &Vector6<f64>,
    lo: &[f64],
    hi: &[f64],
) -> Option<Vec<f64>> {
    let n = a.ncols();
    let svd = a.clone().svd(true, true);
    // The null space of A: the eigenvectors of the N×N matrix AᵀA with the two least eigenvalues.
    let ata = a.transpose() * a;
    let eig = ata.symmetric_eigen();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    let basis = [
        eig.eigenvectors.column(order[0]).into_owned(),
        eig.eigenvectors.column(order[1]).into_owned(),
    ];
    let tp = svd
        .solve(&DVector::from_column_slice(w.as_slice()), 1e-12)
        .ok()?;
    let big = 1e7;
    let mut poly: Vec<Vector2<f64>> = vec![
        Vector2::new(-big, -big),
        Vector2::new(big, -big),
        Vector2::new(big, big),
        Vector2::new(-big, big),
    ];
    for i in 0..n {
        let g = Vector2::new(basis[0][i], basis[1][i]);
        // lo_i ≤ tp_i + g·λ ≤ hi_i  as two half-planes  c·λ ≤ d.
        let mut planes = vec![(-g, tp[i] - lo[i])];
        if hi[i].is_finite() {
            planes.push((g, hi[i] - tp[i]));
        }
        for (c, d) in planes {
            let mut out = Vec::new();
            for k in 0..poly.len() {
                let p = poly[k];
                let q = poly[(k + 1) % poly.len()];
                let (fp, fq) = (c.dot(&p) - d, c.dot(&q) - d);
                if fp <= 0.0 {
                    out.push(p);
                }
                if (fp < 0.0) != (fq < 0.0) && fp != fq {
                    let t = fp / (fp - fq);
                    out.push(p + (q - p) * t);
                }
            }
            poly = out;
            if poly.len() < 3 {
                return None;
            }
        }
    }
    let (mut area, mut cx, mut cy) = (0.0, 0.0, 0.0);
    for k in 0..poly.len() {
        let p = poly[k];
        let q = poly[(k + 1) % poly.len()];
        let cross = p.x * q.y - q.x * p.y;
        area += cross;
        cx += (p.x + q.x) * cross;
        cy += (p.y + q.y) * cross;
    }
    if area.abs() < 1e-9 {
        return None;
    }
    let (cx, cy) = (cx / (3.0 * area), cy / (3.0 * area));
    Some(
        (0..n)
            .map(|i| tp[i] + basis[0][i] * cx + basis[1][i] * cy)
            .collect(),
    )
}

#[derive(Default, Debug)]
struct Stats {
    feasible: usize,
    infeasible: usize,
    skipped: usize,
    ref_retries: usize,
    unbounded_bary: usize,
    bary_checked: usize,
    cf_ok: usize,
    icf_ok: usize,
    failures: Vec<String>,
}

fn solved(s: SolverStatus) -> bool {
    matches!(s, SolverStatus::Solved | SolverStatus::AlmostSolved)
}

fn run(n: usize, count: usize, seed: u64) -> Stats {
    let mut rng = Rng(seed);
    let mut st = Stats::default();
    let mut solver = FastTensionSolver::new(n);
    let mut done = 0;
    while done < count {
        let p_low = if rng.chance(0.3) { 0.4 } else { 0.0 };
        let (u, s) = random_geometry(&mut rng, n, p_low);
        let (o, r) = random_pose(&mut rng);
        let a = structure(&u, &s, &o, &r);
        // The fast solver reads J_inv = Aᵀ; the references (clarabel) read A.
        let jac = a.transpose();
        let w = Vector6::new(
            rng.range(-200.0, 200.0),
            rng.range(-200.0, 200.0),
            -1470.0 + rng.range(-300.0, 300.0),
            rng.range(-60.0, 60.0),
            rng.range(-60.0, 60.0),
            rng.range(-60.0, 60.0),
        );
        let zero_lo = rng.chance(0.4);
        let inf_hi = rng.chance(0.4);
        let lo: Vec<f64> = (0..n)
            .map(|_| if zero_lo { 0.0 } else { rng.range(1.0, 60.0) })
            .collect();
        let hi: Vec<f64> = (0..n)
            .map(|_| {
                if inf_hi {
                    f64::INFINITY
                } else {
                    rng.range(400.0, 4000.0)
                }
            })
            .collect();
        let scale = hi
            .iter()
            .filter(|h| h.is_finite())
            .fold(1470.0f64, |m, &h| m.max(h));
        let margin = clarabel_ref(&a, &w, &lo, &hi, RefKind::Margin);
        if !solved(margin.status) || margin.obj.abs() < 1e-5 * scale {
            st.skipped += 1;
            continue;
        }
        done += 1;
        let feasible = margin.obj > 0.0;
        let ctx = |what: &str| format!("seed {seed} case {done} n {n}: {what}");
        let qp = solver.solve(&jac, &w, &lo, &hi, FastMethod::ExactQp);
        let lp = solver.solve(&jac, &w, &lo, &hi, FastMethod::ExactLp);
        let bary = solver.solve(&jac, &w, &lo, &hi, FastMethod::Barycentric);
        let cf = solver.solve(&jac, &w, &lo, &hi, FastMethod::ClosedForm);
        let icf = solver.solve(&jac, &w, &lo, &hi, FastMethod::ImprovedClosedForm);
        let isf = solver.is_feasible(&jac, &w, &lo, &hi);
        for (m, out) in [
            ("qp", &qp),
            ("lp", &lp),
            ("bary", &bary),
            ("cf", &cf),
            ("icf", &icf),
        ] {
            if !out.tensions.iter().all(|t| t.is_finite()) {
                st.failures.push(ctx(&format!("{m}: non-finite tensions")));
            }
            if matches!(out.status, FastStatus::Feasible | FastStatus::Unbounded) {
                if let Err(e) = check_tau(&a, &w, &lo, &hi, out.tensions.as_slice(), 1e-9) {
                    st.failures.push(ctx(&format!("{m}: {e}")));
                }
            }
        }
        let mut rq = clarabel_ref(&a, &w, &lo, &hi, RefKind::Qp);
        if feasible {
            st.feasible += 1;
            if !solved(rq.status) {
                // Clarabel's QP occasionally declares a clearly feasible problem (its own LP and
                // margin LP solve it) infeasible; retry it in kilonewtons.
                st.ref_retries += 1;
                rq = clarabel_ref_scaled(&a, &w, &lo, &hi, RefKind::Qp, 1e-3);
            }
            let rl = clarabel_ref(&a, &w, &lo, &hi, RefKind::Lp);
            if !solved(rq.status) || !solved(rl.status) {
                st.failures.push(ctx(&format!(
                    "clarabel verdicts {:?}/{:?} on a clearly feasible problem",
                    rq.status, rl.status
                )));
                continue;
            }
            if !isf {
                st.failures.push(ctx(&format!(
                    "is_feasible false (margin {}, clarabel qp obj {}, x {:?}, a {}, w {}, lo {:?}, hi {:?})",
                    margin.obj, rq.obj, rq.x, a, w, lo, hi
                )));
            }
            if qp.status != FastStatus::Feasible {
                st.failures.push(ctx(&format!("qp status {:?}", qp.status)));
            } else if rel_diff(qp.objective, rq.obj) > 1e-8 {
                st.failures
                    .push(ctx(&format!("qp obj {} vs {}", qp.objective, rq.obj)));
            }
            if lp.status != FastStatus::Feasible {
                st.failures.push(ctx(&format!("lp status {:?}", lp.status)));
            } else if rel_diff(lp.objective, rl.obj) > 1e-8 {
                st.failures
                    .push(ctx(&format!("lp obj {} vs {}", lp.objective, rl.obj)));
            }
            match bary.status {
                FastStatus::Feasible => {
                    if n == 8 && st.bary_checked < 3000 {
                        if let Some(c) = independent_centroid(&a, &w, &lo, &hi) {
                            st.bary_checked += 1;
                            let scale = c.iter().fold(1.0f64, |m, t| m.max(t.abs()));
                            let diff = c
                                .iter()
                                .zip(bary.tensions.iter())
                                .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
                            if diff > 1e-6 * scale {
                                st.failures.push(ctx(&format!(
                                    "barycentre {:?} vs independent centroid {c:?}",
                                    bary.tensions.as_slice()
                                )));
                            }
                        }
                    }
                }
                FastStatus::Unbounded if inf_hi => st.unbounded_bary += 1,
                s => st.failures.push(ctx(&format!("bary status {s:?}"))),
            }
            for (m, out, cnt) in [("cf", &cf, &mut st.cf_ok), ("icf", &icf, &mut st.icf_ok)] {
                match out.status {
                    FastStatus::Feasible => *cnt += 1,
                    FastStatus::MethodFailed => {}
                    s => st.failures.push(ctx(&format!("{m} status {s:?}"))),
                }
            }
            if cf.status == FastStatus::Feasible && icf.status != FastStatus::Feasible {
                st.failures
                    .push(ctx("improved closed form worse than closed form"));
            }
        } else {
            st.infeasible += 1;
            if !matches!(
                rq.status,
                SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible
            ) {
                st.failures.push(ctx(&format!(
                    "clarabel QP {:?} on a clearly infeasible problem",
                    rq.status
                )));
            }
            if isf {
                st.failures.push(ctx("is_feasible true"));
            }
            for (m, out) in [
                ("qp", &qp),
                ("lp", &lp),
                ("bary", &bary),
                ("cf", &cf),
                ("icf", &icf),
            ] {
                if out.status != FastStatus::Infeasible {
                    st.failures
                        .push(ctx(&format!("{m} status {:?}", out.status)));
                }
            }
        }
    }
    st
}

/// `cf` and `icf`: the fractions of the feasible problems that the closed form and the improved
/// closed form solve (measured on these seeds; conservative methods, so below 1 but not by much
/// for the improved one).
fn run_parallel(n: usize, total: usize, seed: u64, cf: f64, icf: f64) {
    let half = total / 2;
    let (a, b) = std::thread::scope(|sc| {
        let h1 = sc.spawn(|| run(n, half, seed));
        let h2 = sc.spawn(|| run(n, total - half, seed ^ 0xA5A5_5A5A));
        (h1.join().expect("thread"), h2.join().expect("thread"))
    });
    let mut fails: Vec<String> = a.failures.iter().chain(&b.failures).cloned().collect();
    eprintln!(
        "n={n}: feasible {} infeasible {} skipped(near boundary) {} clarabel-QP retries {} bary-unbounded {} bary-checked {} cf ok {} icf ok {} failures {}",
        a.feasible + b.feasible,
        a.infeasible + b.infeasible,
        a.skipped + b.skipped,
        a.ref_retries + b.ref_retries,
        a.unbounded_bary + b.unbounded_bary,
        a.bary_checked + b.bary_checked,
        a.cf_ok + b.cf_ok,
        a.icf_ok + b.icf_ok,
        fails.len()
    );
    assert!(
        a.feasible + b.feasible > total / 10,
        "too few feasible cases"
    );
    assert!(
        a.infeasible + b.infeasible > total / 20,
        "too few infeasible cases"
    );
    let feasible = (a.feasible + b.feasible) as f64;
    let tol = if total >= 50_000 { 0.005 } else { 0.02 };
    let cf_frac = (a.cf_ok + b.cf_ok) as f64 / feasible;
    let icf_frac = (a.icf_ok + b.icf_ok) as f64 / feasible;
    assert!(
        (cf_frac - cf).abs() < tol,
        "closed form solves {cf_frac:.4} of the feasible problems, expected {cf}"
    );
    assert!(
        (icf_frac - icf).abs() < tol,
        "improved closed form solves {icf_frac:.4}, expected {icf}"
    );
    if n == 8 {
        assert!(
            a.bary_checked + b.bary_checked >= 2000,
            "{} barycentres checked",
            a.bary_checked + b.bary_checked
        );
    }
    fails.truncate(20);
    assert!(fails.is_empty(), "{}", fails.join("\n"));
}

#[test]
fn differential_8_cables_100k() {
    run_parallel(8, 100_000, 0x5EED_0008, 0.5971, 0.9925);
}

#[test]
fn differential_6_cables() {
    run_parallel(6, 4_000, 0x5EED_0006, 1.0, 1.0);
}

#[test]
fn differential_10_cables() {
    run_parallel(10, 4_000, 0x5EED_0010, 0.385, 0.9895);
}

#[test]
fn differential_12_cables() {
    run_parallel(12, 4_000, 0x5EED_0012, 0.3355, 0.9912);
}
