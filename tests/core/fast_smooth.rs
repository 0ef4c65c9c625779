//! The smooth (log-barrier) minimum-norm tensions, `FastMethod::SmoothQp`: the optimality
//! conditions of the barrier problem checked with an independent null space (nalgebra's SVD),
//! the analytic bound on how far it lies from the exact QP, its smoothness along a motion where
//! the exact QP's active set switches, and the fallback where the feasible set has no interior.

use crate::common::*;
use cdpr::core::tension::fast::{FastMethod, FastStatus, FastTensionSolver, SMOOTH_SHARE};
use nalgebra::{DMatrix, DVector, Matrix3, Vector3, Vector6};
use proptest::prelude::*;
use proptest::test_runner::RngSeed;

/// The barrier's gradient `μ (1/(τ − lo) − 1/(hi − τ))` at `tau`.
fn barrier_gradient(tau: &[f64], lo: &[f64], hi: &[f64], mu: f64) -> DVector<f64> {
    DVector::from_iterator(
        tau.len(),
        tau.iter().zip(lo.iter().zip(hi)).map(|(t, (l, h))| {
            let upper = if h.is_finite() { 1.0 / (h - t) } else { 0.0 };
            mu * (1.0 / (t - l) - upper)
        }),
    )
}

/// An orthonormal basis of the null space of `a` (6×N) from its SVD: independent of the
/// solver's pivoted elimination.
fn null_space(a: &DMatrix<f64>) -> DMatrix<f64> {
    let n = a.ncols();
    let svd = a.transpose().svd(true, false);
    let u = svd.u.expect("U was asked for");
    // Aᵀ = U Σ Vᵀ (N×6): the columns of a full U beyond the rank span null(A). nalgebra's thin
    // SVD gives 6 columns, so complete them by projecting the unit vectors out of range(Aᵀ).
    let mut basis: Vec<DVector<f64>> = Vec::new();
    for k in 0..n {
        let mut e = DVector::zeros(n);
        e[k] = 1.0;
        for j in 0..6 {
            let c = u.column(j).dot(&e);
            e -= u.column(j) * c;
        }
        for b in &basis {
            let c = b.dot(&e);
            e -= b * c;
        }
        if e.norm() > 1e-6 {
            basis.push(e.normalize());
        }
    }
    DMatrix::from_columns(&basis)
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 256,
        rng_seed: RngSeed::Fixed(0x5300_7411),
        ..ProptestConfig::default()
    })]
    /// Wherever the limits leave room, the smooth tensions balance the wrench, lie strictly
    /// within the limits and meet the barrier problem's stationarity condition: the gradient
    /// `τ − ∇B(τ)` has no component in the null space of A.
    #[test]
    fn smooth_tensions_meet_the_barrier_optimality_conditions(
        seed in any::<u64>(),
        n in prop::sample::select(vec![7usize, 8, 8, 9, 10]),
        fz in -2000.0f64..-500.0,
        fx in -300.0f64..300.0,
        tmin in 0.0f64..80.0,
        tmax in prop::sample::select(vec![1000.0, 3000.0]),
    ) {
        let mut rng = Rng(seed);
        let (u, s) = random_geometry(&mut rng, n, 0.25);
        let (o, r) = random_pose(&mut rng);
        let a = structure(&u, &s, &o, &r);
        let jac = a.transpose();
        let w = Vector6::new(fx, 0.0, fz, 0.0, 0.0, 0.0);
        let (lo, hi) = (vec![tmin; n], vec![tmax; n]);
        let mut sv = FastTensionSolver::new(n);
        let qp = sv.solve(&jac, &w, &lo, &hi, FastMethod::ExactQp);
        let sm = sv.solve(&jac, &w, &lo, &hi, FastMethod::SmoothQp);
        prop_assert_eq!(sm.status == FastStatus::Feasible, qp.status == FastStatus::Feasible);
        if qp.status != FastStatus::Feasible {
            return Ok(());
        }
        let t = sm.tensions.as_slice();
        prop_assert!(check_tau(&a, &w, &lo, &hi, t, 1e-9).is_ok());
        // Strictly inside (else it is the exact fallback, which needs no interior check).
        let interior = t.iter().all(|&x| x > tmin && x < tmax);
        if interior {
            let mu = (SMOOTH_SHARE * (tmax - tmin)).powi(2);
            let g = DVector::from_column_slice(t) - barrier_gradient(t, &lo, &hi, mu);
            let ns = null_space(&a);
            let off = (ns.transpose() * &g).amax();
            prop_assert!(off <= 1e-6 * tmax, "null-space gradient {off} N");
            // Never better than the exact optimum, never far: ‖τ_s‖ ≤ ‖τ_qp‖ + ‖∇B(τ_s)‖.
            let (ns_norm, qp_norm) = (sm.objective.sqrt(), qp.objective.sqrt());
            prop_assert!(ns_norm >= qp_norm * (1.0 - 1e-12));
            let bound = barrier_gradient(t, &lo, &hi, mu).norm();
            prop_assert!(ns_norm <= qp_norm + bound + 1e-9, "{ns_norm} > {qp_norm} + {bound}");
        } else {
            prop_assert!((sm.objective - qp.objective).abs() <= 1e-9 * qp.objective);
        }
    }
}

/// At the seed pose, where the minimum-norm tensions lie within the limits, the smooth tensions
/// differ from them by the projected barrier gradient alone: `‖τ_s − τ_p‖ ≤ ‖∇B(τ_s)‖`, a few
/// newtons here, and keep the robot's symmetry.
#[test]
fn smooth_tensions_stay_near_the_interior_optimum() {
    let (u, s) = seed_robot();
    let a = structure(&u, &s, &Vector3::new(0.0, 0.0, 1.0), &Matrix3::identity());
    let w = Vector6::new(0.0, 0.0, -1470.0, 0.0, 0.0, 0.0);
    let (lo, hi) = ([10.0; 8], [3000.0; 8]);
    let mut sv = FastTensionSolver::new(8);
    let qp = sv.solve(&a.transpose(), &w, &lo, &hi, FastMethod::ExactQp);
    let sm = sv.solve(&a.transpose(), &w, &lo, &hi, FastMethod::SmoothQp);
    assert_eq!(sm.status, FastStatus::Feasible);
    let mu = (SMOOTH_SHARE * 2990.0_f64).powi(2);
    let d = (&sm.tensions - &qp.tensions).norm();
    let bound = barrier_gradient(sm.tensions.as_slice(), &lo, &hi, mu).norm();
    assert!(d > 0.0 && d <= bound, "{d} vs {bound}");
    assert!(d < 30.0, "{d}");
    // The seed robot's symmetry: cables 1, 4, 5, 8 and 2, 3, 6, 7 carry the same.
    let t = &sm.tensions;
    for (i, j) in [(0, 3), (0, 4), (0, 7), (1, 2), (1, 5), (1, 6)] {
        assert!((t[i] - t[j]).abs() < 1e-6, "{t}");
    }
}

/// Tensions along a straight move of the seed robot over which a cable reaches t_min: the
/// exact QP's tension turns abruptly there (its second difference at a 0.1 mm step is a spike
/// hundreds of times its typical size), the smooth one bends over centimetres.
#[test]
fn smooth_tensions_have_no_active_set_kink() {
    let (u, s) = seed_robot();
    let w = Vector6::new(0.0, 0.0, -1470.0, 0.0, 0.0, 0.0);
    let (lo, hi) = ([300.0; 8], [3000.0; 8]);
    let mut sv = FastTensionSolver::new(8);
    let steps = 4000;
    let h = 1.0 / steps as f64;
    let mut series = |m: FastMethod| -> Vec<Vec<f64>> {
        (0..=steps)
            .map(|k| {
                let x = 1.2 * k as f64 * h;
                let a = structure(&u, &s, &Vector3::new(x, 0.4 * x, 1.0), &Matrix3::identity());
                let out = sv.solve(&a.transpose(), &w, &lo, &hi, m);
                assert_eq!(out.status, FastStatus::Feasible, "{m:?} at x = {x}");
                out.tensions.iter().copied().collect()
            })
            .collect()
    };
    let worst_second_difference = |t: &[Vec<f64>]| -> f64 {
        (1..t.len() - 1)
            .flat_map(|k| (0..8).map(move |i| (t[k + 1][i] - 2.0 * t[k][i] + t[k - 1][i]).abs()))
            .fold(0.0, f64::max)
            / (1.2 * h).powi(2)
    };
    let exact = series(FastMethod::ExactQp);
    let smooth = series(FastMethod::SmoothQp);
    // The exact QP reaches t_min on the way (the active set switches).
    let at_min = |t: &[Vec<f64>]| {
        t.iter()
            .filter(|v| v.iter().any(|x| *x < 300.0 + 1e-9))
            .count()
    };
    assert!(
        at_min(&exact) > 0 && at_min(&exact) < steps,
        "no switch on this move"
    );
    assert_eq!(at_min(&smooth), 0);
    let (e, sm) = (
        worst_second_difference(&exact),
        worst_second_difference(&smooth),
    );
    assert!(e > 100.0 * sm, "exact {e} N/m², smooth {sm} N/m²");
}

/// Where the limits pin the tensions (t_min = t_max leaves no interior), the smooth method
/// gives the exact answer; where nothing balances the wrench it says so.
#[test]
fn without_an_interior_the_exact_answer_stands() {
    let (u, s) = seed_robot();
    let a = structure(&u, &s, &Vector3::new(0.0, 0.0, 1.0), &Matrix3::identity());
    let mut sv = FastTensionSolver::new(8);
    let w = Vector6::new(0.0, 0.0, -1470.0, 0.0, 0.0, 0.0);
    let qp = sv.solve(
        &a.transpose(),
        &w,
        &[0.0; 8],
        &[f64::INFINITY; 8],
        FastMethod::ExactQp,
    );
    // Limits at exactly the exact answer: a single point.
    let t: Vec<f64> = qp.tensions.iter().copied().collect();
    let sm = sv.solve(&a.transpose(), &w, &t, &t, FastMethod::SmoothQp);
    assert_eq!(sm.status, FastStatus::Feasible);
    for (x, y) in sm.tensions.iter().zip(&t) {
        assert!((x - y).abs() < 1e-6, "{} vs {t:?}", sm.tensions);
    }
    let heavy = Vector6::new(0.0, 0.0, -1e6, 0.0, 0.0, 0.0);
    let out = sv.solve(
        &a.transpose(),
        &heavy,
        &[0.0; 8],
        &[1000.0; 8],
        FastMethod::SmoothQp,
    );
    assert_eq!(out.status, FastStatus::Infeasible);
    assert!(out.tensions.iter().all(|t| t.is_finite()));
}
