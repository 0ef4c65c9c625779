//! Property tests independent of clarabel: the QP answer has the smallest ‖τ‖² and the LP
//! answer the smallest Σ τ among all feasible answers of every method; every answer meets the
//! constraints; the verdicts of all exact methods and `is_feasible` agree.

use crate::common::*;
use cdpr::core::tension::fast::{FastMethod, FastStatus, FastTensionSolver};
use nalgebra::Vector6;
use proptest::prelude::*;
use proptest::test_runner::RngSeed;

proptest! {
    // A fixed seed: CI sees the same cases on every run.
    #![proptest_config(ProptestConfig {
        cases: 512,
        rng_seed: RngSeed::Fixed(0x5EED_0512),
        ..ProptestConfig::default()
    })]
    #[test]
    fn optimality_and_consistency(
        seed in any::<u64>(),
        n in prop::sample::select(vec![6usize, 7, 8, 8, 8, 9, 10, 12]),
        fz in -2000.0f64..-500.0,
        fx in -300.0f64..300.0,
        mz in -80.0f64..80.0,
        tmin in 0.0f64..80.0,
        tmax in prop::sample::select(vec![f64::INFINITY, 1000.0, 3000.0]),
    ) {
        let mut rng = Rng(seed);
        let (u, s) = random_geometry(&mut rng, n, 0.25);
        let (o, r) = random_pose(&mut rng);
        let a = structure(&u, &s, &o, &r);
        // The fast solver reads J_inv = Aᵀ; the references (clarabel) read A.
        let jac = a.transpose();
        let w = Vector6::new(fx, 0.0, fz, 0.0, 0.0, mz);
        let lo = vec![tmin; n];
        let hi = vec![tmax; n];
        let mut sv = FastTensionSolver::new(n);
        let qp = sv.solve(&jac, &w, &lo, &hi, FastMethod::ExactQp);
        let lp = sv.solve(&jac, &w, &lo, &hi, FastMethod::ExactLp);
        let feasible = sv.is_feasible(&jac, &w, &lo, &hi);
        prop_assert_eq!(qp.status == FastStatus::Feasible, feasible);
        prop_assert_eq!(lp.status == FastStatus::Feasible, feasible);
        for m in [FastMethod::SmoothQp, FastMethod::Barycentric, FastMethod::ClosedForm, FastMethod::ImprovedClosedForm] {
            let out = sv.solve(&jac, &w, &lo, &hi, m);
            prop_assert!(out.tensions.iter().all(|t| t.is_finite()));
            if !feasible {
                prop_assert_eq!(out.status, FastStatus::Infeasible);
                continue;
            }
            if matches!(out.status, FastStatus::Feasible | FastStatus::Unbounded) {
                let t = out.tensions.as_slice();
                prop_assert!(check_tau(&a, &w, &lo, &hi, t, 1e-9).is_ok());
                let q: f64 = t.iter().map(|x| x * x).sum();
                let l: f64 = t.iter().sum();
                prop_assert!(qp.objective <= q * (1.0 + 1e-10), "{:?}: {} > {}", m, qp.objective, q);
                prop_assert!(lp.objective <= l * (1.0 + 1e-10) + 1e-9, "{:?}: {} > {}", m, lp.objective, l);
            }
        }
        if feasible {
            prop_assert!(check_tau(&a, &w, &lo, &hi, qp.tensions.as_slice(), 1e-9).is_ok());
            prop_assert!(check_tau(&a, &w, &lo, &hi, lp.tensions.as_slice(), 1e-9).is_ok());
            let lq: f64 = qp.tensions.iter().sum();
            prop_assert!(lp.objective <= lq * (1.0 + 1e-10) + 1e-9);
            let ql: f64 = lp.tensions.iter().map(|x| x * x).sum();
            prop_assert!(qp.objective <= ql * (1.0 + 1e-10));
        }
    }
}
