//! Deterministic cases: the seed-robot fixture and the hard cases (non-unique LP optimum,
//! boundary wrench, t_min = t_max, rank deficiency, N = 6, N > 8, invalid input).

use crate::common::*;
use cdpr::core::tension::fast::{FastMethod, FastStatus, FastTensionSolver};
use nalgebra::{DMatrix, Matrix3, Vector3, Vector6};

const ALL: [FastMethod; 6] = [
    FastMethod::ExactQp,
    FastMethod::ExactLp,
    FastMethod::SmoothQp,
    FastMethod::Barycentric,
    FastMethod::ClosedForm,
    FastMethod::ImprovedClosedForm,
];

fn seed_a(o: Vector3<f64>) -> DMatrix<f64> {
    let (u, s) = seed_robot();
    structure(&u, &s, &o, &Matrix3::identity())
}

fn weight() -> Vector6<f64> {
    Vector6::new(0.0, 0.0, -1470.0, 0.0, 0.0, 0.0)
}

#[test]
fn seed_fixture_qp_and_lp() {
    let a = seed_a(Vector3::new(0.0, 0.0, 1.0));
    let lo = [0.0; 8];
    let hi = [f64::INFINITY; 8];
    let mut s = FastTensionSolver::new(8);
    let qp = s.solve(&a.transpose(), &weight(), &lo, &hi, FastMethod::ExactQp);
    assert_eq!(qp.status, FastStatus::Feasible);
    let want = [
        419.143, 399.342, 399.342, 419.143, 419.143, 399.342, 399.342, 419.143,
    ];
    for (t, w) in qp.tensions.iter().zip(want) {
        assert!((t - w).abs() < 1e-3, "{}", qp.tensions);
    }
    check_tau(&a, &weight(), &lo, &hi, qp.tensions.as_slice(), 1e-12).unwrap();
    let lp = s.solve(&a.transpose(), &weight(), &lo, &hi, FastMethod::ExactLp);
    assert_eq!(lp.status, FastStatus::Feasible);
    assert!((lp.objective - 3273.94).abs() < 1e-2, "{}", lp.objective);
    check_tau(&a, &weight(), &lo, &hi, lp.tensions.as_slice(), 1e-12).unwrap();
    // Non-unique LP optimum at this symmetric pose: compare objective with clarabel only.
    let r = clarabel_ref(&a, &weight(), &lo, &hi, RefKind::Lp);
    assert!(
        rel_diff(r.obj, lp.objective) < 1e-8,
        "{} vs {}",
        r.obj,
        lp.objective
    );
    let r = clarabel_ref(&a, &weight(), &lo, &hi, RefKind::Qp);
    assert!(rel_diff(r.obj, qp.objective) < 1e-8);
    // Suspended robot: every cable pulls upwards, so the polygon is bounded even with
    // t_max = ∞ and the centroid exists.
    let b = s.solve(&a.transpose(), &weight(), &lo, &hi, FastMethod::Barycentric);
    assert_eq!(b.status, FastStatus::Feasible);
    check_tau(&a, &weight(), &lo, &hi, b.tensions.as_slice(), 1e-12).unwrap();
    assert!(s.is_feasible(&a.transpose(), &weight(), &lo, &hi));
    for m in [FastMethod::ClosedForm, FastMethod::ImprovedClosedForm] {
        let o = s.solve(&a.transpose(), &weight(), &lo, &hi, m);
        assert_eq!(o.status, FastStatus::Feasible, "{m:?}");
        check_tau(&a, &weight(), &lo, &hi, o.tensions.as_slice(), 1e-12).unwrap();
    }
}

/// Fully constrained variant (four exit points moved to the floor): a positive null vector
/// exists, the polygon is unbounded for t_max = ∞.
fn crossed_a(o: Vector3<f64>) -> DMatrix<f64> {
    let (mut u, s) = seed_robot();
    for k in [1, 3, 4, 6] {
        u[k].z = -3.5;
    }
    structure(&u, &s, &o, &Matrix3::identity())
}

#[test]
fn unbounded_polygon_barycentric_and_bounded_lp() {
    let a = crossed_a(Vector3::new(0.1, -0.2, 0.3));
    let lo = [10.0; 8];
    let hi = [f64::INFINITY; 8];
    let mut s = FastTensionSolver::new(8);
    let b = s.solve(&a.transpose(), &weight(), &lo, &hi, FastMethod::Barycentric);
    assert_eq!(b.status, FastStatus::Unbounded);
    assert!(b.objective.is_infinite());
    check_tau(&a, &weight(), &lo, &hi, b.tensions.as_slice(), 1e-12).unwrap();
    // LP is bounded (t_min finite, cost 1 > 0) even on the unbounded polygon.
    let lp = s.solve(&a.transpose(), &weight(), &lo, &hi, FastMethod::ExactLp);
    assert_eq!(lp.status, FastStatus::Feasible);
    let r = clarabel_ref(&a, &weight(), &lo, &hi, RefKind::Lp);
    assert!(
        rel_diff(r.obj, lp.objective) < 1e-8,
        "{} {}",
        r.obj,
        lp.objective
    );
    let qp = s.solve(&a.transpose(), &weight(), &lo, &hi, FastMethod::ExactQp);
    let r = clarabel_ref(&a, &weight(), &lo, &hi, RefKind::Qp);
    assert!(
        rel_diff(r.obj, qp.objective) < 1e-8,
        "{} {}",
        r.obj,
        qp.objective
    );
    // With finite t_max the centroid is defined and strictly inside.
    let hi = [3000.0; 8];
    let b = s.solve(&a.transpose(), &weight(), &lo, &hi, FastMethod::Barycentric);
    assert_eq!(b.status, FastStatus::Feasible);
    for t in b.tensions.iter() {
        assert!(*t > 10.0 && *t < 3000.0);
    }
}

/// Symmetric poses have non-unique LP optima: compare objectives only, at several poses and
/// limits.
#[test]
fn symmetric_poses_non_unique_lp() {
    let mut s = FastTensionSolver::new(8);
    for (z, tmin, tmax) in [
        (1.0, 0.0, f64::INFINITY),
        (0.0, 10.0, 3000.0),
        (2.0, 50.0, 2000.0),
        (-0.5, 0.0, 1500.0),
    ] {
        for a in [
            seed_a(Vector3::new(0.0, 0.0, z)),
            crossed_a(Vector3::new(0.0, 0.0, z)),
        ] {
            let lo = [tmin; 8];
            let hi = [tmax; 8];
            let lp = s.solve(&a.transpose(), &weight(), &lo, &hi, FastMethod::ExactLp);
            let r = clarabel_ref(&a, &weight(), &lo, &hi, RefKind::Lp);
            assert_eq!(lp.status, FastStatus::Feasible);
            assert!(
                rel_diff(r.obj, lp.objective) < 1e-8,
                "{} {}",
                r.obj,
                lp.objective
            );
            check_tau(&a, &weight(), &lo, &hi, lp.tensions.as_slice(), 1e-12).unwrap();
        }
    }
}

/// Wrenches exactly on the feasibility boundary. For the suspended seed robot no null vector
/// is ≥ 0, so for w_b = A·(c·1) with every limit t_min = c the feasible set is the single point
/// τ = c·1 (and likewise with t_max = c). Nudging the wrench by 1e-7 relative inwards keeps it
/// feasible, outwards makes it infeasible.
#[test]
fn wrench_exactly_on_feasibility_boundary() {
    let mut s = FastTensionSolver::new(8);
    for (o, c, at_min) in [
        (Vector3::new(0.3, -0.2, 1.2), 10.0, true),
        (Vector3::new(-1.0, 0.5, 0.0), 150.0, true),
        (Vector3::new(0.2, 0.4, 1.5), 2000.0, false),
    ] {
        let a = seed_a(o);
        let tb = nalgebra::DVector::from_element(8, c);
        let wb: Vector6<f64> = Vector6::from_column_slice((&a * &tb).as_slice());
        let (lo, hi) = if at_min {
            ([c; 8], [f64::INFINITY; 8])
        } else {
            ([0.0; 8], [c; 8])
        };
        assert!(s.is_feasible(&a.transpose(), &wb, &lo, &hi));
        for m in ALL {
            let out = s.solve(&a.transpose(), &wb, &lo, &hi, m);
            if matches!(m, FastMethod::ClosedForm | FastMethod::ImprovedClosedForm)
                && out.status == FastStatus::MethodFailed
            {
                // Conservative methods may miss a one-point feasible set, never call it empty.
                continue;
            }
            assert_eq!(out.status, FastStatus::Feasible, "{m:?}");
            check_tau(&a, &wb, &lo, &hi, out.tensions.as_slice(), 1e-9).unwrap();
            for t in out.tensions.iter() {
                assert!((t - c).abs() <= 1e-7 * c, "{m:?}: {}", out.tensions);
            }
        }
        let (inward, outward) = if at_min {
            (1.0 + 1e-7, 1.0 - 1e-7)
        } else {
            (1.0 - 1e-7, 1.0 + 1e-7)
        };
        assert!(s.is_feasible(&a.transpose(), &(wb * inward), &lo, &hi));
        assert!(!s.is_feasible(&a.transpose(), &(wb * outward), &lo, &hi));
        for m in [
            FastMethod::ExactQp,
            FastMethod::ExactLp,
            FastMethod::Barycentric,
        ] {
            let out = s.solve(&a.transpose(), &(wb * outward), &lo, &hi, m);
            assert_eq!(out.status, FastStatus::Infeasible, "{m:?}");
            assert!(out.tensions.iter().all(|t| t.is_finite()));
            assert_eq!(out.objective, f64::INFINITY);
        }
    }
}

/// The largest common lower limit s* for which the weight can be carried is found by bisection
/// on `is_feasible` and agrees with clarabel's max-margin LP.
#[test]
fn feasibility_boundary_matches_clarabel_margin() {
    let mut s = FastTensionSolver::new(8);
    let a = seed_a(Vector3::new(0.5, 0.3, 0.8));
    let w = weight();
    let hi = [f64::INFINITY; 8];
    let (mut lo_s, mut hi_s) = (0.0, 5000.0);
    for _ in 0..100 {
        let mid = 0.5 * (lo_s + hi_s);
        if s.is_feasible(&a.transpose(), &w, &[mid; 8], &hi) {
            lo_s = mid;
        } else {
            hi_s = mid;
        }
    }
    // Margin LP in units of 10 kN so that its cap ρ ≤ 1 does not bind.
    let r = clarabel_ref_scaled(&a, &w, &[0.0; 8], &hi, RefKind::Margin, 1e-4);
    assert!(rel_diff(lo_s, r.obj) < 1e-7, "{lo_s} vs {}", r.obj);
}

/// One cable with t_min = t_max: the tension is pinned, the others adapt.
#[test]
fn equal_limits_on_one_cable() {
    let mut s = FastTensionSolver::new(8);
    for o in [Vector3::new(0.0, 0.0, 1.0), Vector3::new(0.4, -0.3, 0.5)] {
        let a = seed_a(o);
        let w = weight();
        let mut lo = [10.0; 8];
        let mut hi = [3000.0; 8];
        let free = s.solve(&a.transpose(), &w, &lo, &hi, FastMethod::ExactQp);
        let pin = free.tensions[2] + 40.0;
        lo[2] = pin;
        hi[2] = pin;
        for m in ALL {
            let out = s.solve(&a.transpose(), &w, &lo, &hi, m);
            if matches!(m, FastMethod::ClosedForm | FastMethod::ImprovedClosedForm)
                && out.status == FastStatus::MethodFailed
            {
                continue;
            }
            assert_eq!(out.status, FastStatus::Feasible, "{m:?}");
            assert_eq!(out.tensions[2], pin, "{m:?}");
            check_tau(&a, &w, &lo, &hi, out.tensions.as_slice(), 1e-9).unwrap();
        }
        // Reference: clarabel handles the pinned cable less accurately (no interior), 1e-6.
        let qp = s.solve(&a.transpose(), &w, &lo, &hi, FastMethod::ExactQp);
        let r = clarabel_ref(&a, &w, &lo, &hi, RefKind::Qp);
        assert!(
            rel_diff(qp.objective, r.obj) < 1e-6,
            "{} {}",
            qp.objective,
            r.obj
        );
        let lp = s.solve(&a.transpose(), &w, &lo, &hi, FastMethod::ExactLp);
        let r = clarabel_ref(&a, &w, &lo, &hi, RefKind::Lp);
        assert!(
            rel_diff(lp.objective, r.obj) < 1e-6,
            "{} {}",
            lp.objective,
            r.obj
        );
        // The QP with the cable pinned costs at least as much as without.
        assert!(qp.objective >= free.objective * (1.0 - 1e-12));
    }
}

/// Rank-deficient structure matrices are reported as `Singular`, with finite tensions.
#[test]
fn rank_deficient_structure_is_singular() {
    let (u, _) = seed_robot();
    // All cables attached at the platform centre: no moment rows, rank 3.
    let s0 = vec![Vector3::zeros(); 8];
    let a3 = structure(&u, &s0, &Vector3::new(0.0, 0.0, 1.0), &Matrix3::identity());
    // Rank 5: one moment row zeroed.
    let mut a5 = seed_a(Vector3::new(0.0, 0.0, 1.0));
    for j in 0..8 {
        a5[(5, j)] = 0.0;
    }
    // Exactly duplicated pairs: 4 distinct columns, rank 4.
    let mut a4 = seed_a(Vector3::new(0.2, 0.1, 1.0));
    for j in 0..4 {
        let c = a4.column(j).into_owned();
        a4.set_column(j + 4, &c);
    }
    let mut sv = FastTensionSolver::new(8);
    for a in [a3, a4, a5, DMatrix::zeros(6, 8)] {
        for m in ALL {
            let out = sv.solve(&a.transpose(), &weight(), &[0.0; 8], &[3000.0; 8], m);
            assert_eq!(out.status, FastStatus::Singular, "{m:?}");
            assert!(out.tensions.iter().all(|t| t.is_finite()));
            assert_eq!(out.tensions.len(), 8);
        }
        assert!(!sv.is_feasible(&a.transpose(), &weight(), &[0.0; 8], &[3000.0; 8]));
    }
}

/// N = 6: no redundancy, τ = A⁻¹w must simply be checked against the limits.
#[test]
fn six_cables_unique_solution() {
    let (u, s) = seed_robot();
    let a = structure(
        &u[..6],
        &s[..6],
        &Vector3::new(0.2, -0.1, 0.8),
        &Matrix3::identity(),
    );
    let tk = nalgebra::DVector::from_column_slice(&[300.0, 250.0, 400.0, 120.0, 510.0, 80.0]);
    let w = Vector6::from_column_slice((&a * &tk).as_slice());
    let mut sv = FastTensionSolver::new(6);
    for m in ALL {
        let out = sv.solve(&a.transpose(), &w, &[10.0; 6], &[3000.0; 6], m);
        assert_eq!(out.status, FastStatus::Feasible, "{m:?}");
        assert!((&out.tensions - &tk).amax() < 1e-9 * 510.0, "{m:?}");
        // Limits excluding the unique solution.
        let out = sv.solve(&a.transpose(), &w, &[100.0; 6], &[3000.0; 6], m);
        assert_eq!(out.status, FastStatus::Infeasible, "{m:?}");
    }
    let qp = sv.solve(
        &a.transpose(),
        &w,
        &[10.0; 6],
        &[3000.0; 6],
        FastMethod::ExactQp,
    );
    assert!(rel_diff(qp.objective, tk.norm_squared()) < 1e-12);
}

/// N = 10 and 12 against clarabel on fixed poses, reusing one solver across sizes.
#[test]
fn ten_and_twelve_cables() {
    let mut rng = Rng(77);
    let mut sv = FastTensionSolver::new(8);
    for n in [10, 12, 10, 12] {
        let (u, s) = random_geometry(&mut rng, n, 0.3);
        let (o, r) = random_pose(&mut rng);
        let a = structure(&u, &s, &o, &r);
        let lo = vec![20.0; n];
        let hi = vec![2500.0; n];
        let w = weight();
        let qp = sv.solve(&a.transpose(), &w, &lo, &hi, FastMethod::ExactQp);
        let rq = clarabel_ref(&a, &w, &lo, &hi, RefKind::Qp);
        if qp.status == FastStatus::Feasible {
            assert!(rel_diff(qp.objective, rq.obj) < 1e-8);
            let lp = sv.solve(&a.transpose(), &w, &lo, &hi, FastMethod::ExactLp);
            let rl = clarabel_ref(&a, &w, &lo, &hi, RefKind::Lp);
            assert!(rel_diff(lp.objective, rl.obj) < 1e-8);
            let b = sv.solve(&a.transpose(), &w, &lo, &hi, FastMethod::Barycentric);
            assert_eq!(b.status, FastStatus::Feasible);
            check_tau(&a, &w, &lo, &hi, b.tensions.as_slice(), 1e-9).unwrap();
        } else {
            assert_eq!(qp.status, FastStatus::Infeasible);
            assert_eq!(rq.status, clarabel::solver::SolverStatus::PrimalInfeasible);
        }
    }
}

/// Invalid input never panics and never yields NaN tensions.
#[test]
fn invalid_input_is_reported() {
    let a = seed_a(Vector3::new(0.0, 0.0, 1.0));
    let mut sv = FastTensionSolver::new(8);
    let lo = [0.0; 8];
    let hi = [3000.0; 8];
    let mut bad_w = weight();
    bad_w[0] = f64::NAN;
    let mut bad_lo = lo;
    bad_lo[3] = 4000.0;
    let mut nan_a = a.clone();
    nan_a[(2, 2)] = f64::NAN;
    type Case = (DMatrix<f64>, Vector6<f64>, Vec<f64>, Vec<f64>, FastStatus);
    let cases: Vec<Case> = vec![
        (
            a.clone(),
            bad_w,
            lo.to_vec(),
            hi.to_vec(),
            FastStatus::Infeasible,
        ),
        (
            a.clone(),
            weight(),
            bad_lo.to_vec(),
            hi.to_vec(),
            FastStatus::Infeasible,
        ),
        (
            a.clone(),
            weight(),
            lo[..7].to_vec(),
            hi.to_vec(),
            FastStatus::Infeasible,
        ),
        (
            a.clone(),
            weight(),
            vec![f64::NEG_INFINITY; 8],
            hi.to_vec(),
            FastStatus::Infeasible,
        ),
        (
            nan_a,
            weight(),
            lo.to_vec(),
            hi.to_vec(),
            FastStatus::Singular,
        ),
        (
            a.columns(0, 5).into_owned(),
            weight(),
            vec![0.0; 5],
            vec![1.0; 5],
            FastStatus::Singular,
        ),
        (
            DMatrix::zeros(5, 8),
            weight(),
            lo.to_vec(),
            hi.to_vec(),
            FastStatus::Infeasible,
        ),
    ];
    for (a, w, lo, hi, want) in cases {
        for m in ALL {
            let out = sv.solve(&a.transpose(), &w, &lo, &hi, m);
            assert_eq!(out.status, want, "{m:?}");
            assert!(out.tensions.iter().all(|t| t.is_finite()));
        }
        assert!(!sv.is_feasible(&a.transpose(), &w, &lo, &hi));
    }
}
