//! Differential tests against clarabel on seeded random problems (random geometry near the cube
//! frame, random poses, wrenches and limits). Problems within 1e-5·S of the feasibility
//! boundary (by clarabel's max-margin LP) are skipped here; boundary cases are tested
//! deterministically in `cases.rs`. Needs `[profile.test] opt-level = 2` to stay well under a
//! minute.

use crate::common::*;
use cdpr::core::tension::fast::{FastMethod, FastStatus, FastTensionSolver};
use clarabel::solver::SolverStatus;
use nalgebra::Vector6;

#[derive(Default, Debug)]
struct Stats {
    feasible: usize,
    infeasible: usize,
    skipped: usize,
    ref_retries: usize,
    unbounded_bary: usize,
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
                FastStatus::Feasible => {}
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

fn run_parallel(n: usize, total: usize, seed: u64) {
    let half = total / 2;
    let (a, b) = std::thread::scope(|sc| {
        let h1 = sc.spawn(|| run(n, half, seed));
        let h2 = sc.spawn(|| run(n, total - half, seed ^ 0xA5A5_5A5A));
        (h1.join().expect("thread"), h2.join().expect("thread"))
    });
    let mut fails: Vec<String> = a.failures.iter().chain(&b.failures).cloned().collect();
    eprintln!(
        "n={n}: feasible {} infeasible {} skipped(near boundary) {} clarabel-QP retries {} bary-unbounded {} cf ok {} icf ok {} failures {}",
        a.feasible + b.feasible,
        a.infeasible + b.infeasible,
        a.skipped + b.skipped,
        a.ref_retries + b.ref_retries,
        a.unbounded_bary + b.unbounded_bary,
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
    fails.truncate(20);
    assert!(fails.is_empty(), "{}", fails.join("\n"));
}

#[test]
fn differential_8_cables_100k() {
    run_parallel(8, 100_000, 0x5EED_0008);
}

#[test]
fn differential_6_cables() {
    run_parallel(6, 4_000, 0x5EED_0006);
}

#[test]
fn differential_10_cables() {
    run_parallel(10, 4_000, 0x5EED_0010);
}

#[test]
fn differential_12_cables() {
    run_parallel(12, 4_000, 0x5EED_0012);
}
