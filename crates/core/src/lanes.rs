//! SIMD lanes for the packed cable kernels, at the best instruction set the processor has.
//!
//! The kernels (the packed inverse kinematics of `kinematics` and `cable::pulley`, the
//! simulation's cable pass) are written once, generic over [`fearless_simd::Simd`], on groups of
//! four cables in an `f64x4<S>`. [`level`] detects once per process what the processor offers, and
//! `fearless_simd::dispatch!` runs a kernel compiled for that level: AVX2 (one 256-bit operation
//! per group), SSE4.2 (two 128-bit halves) or a scalar fallback. The kernels use no fused
//! multiply-add, so every level computes the same bits (IEEE operations, in the same order; the
//! unit tests of the kernels compare the levels).

use std::sync::OnceLock;

pub(crate) use fearless_simd::{
    dispatch, f64x4, mask64x4, Level, Select, Simd, SimdBase, SimdFloat, SimdMask,
};

/// The SIMD level of this processor, detected on first use.
pub(crate) fn level() -> Level {
    static LEVEL: OnceLock<Level> = OnceLock::new();
    *LEVEL.get_or_init(Level::new)
}

/// Every level this processor can run, best first, then the scalar fallback (for tests that
/// compare them).
#[cfg(test)]
pub(crate) fn levels() -> Vec<Level> {
    let best = level();
    let mut all = vec![best];
    #[cfg(all(
        any(target_arch = "x86", target_arch = "x86_64"),
        not(target_feature = "avx2")
    ))]
    if let (Some(_), Some(sse)) = (best.as_avx2(), best.as_sse4_2()) {
        all.push(Level::Sse4_2(sse));
    }
    if !best.is_fallback() {
        all.push(Level::fallback());
    }
    all
}

/// The four lanes as an array, by a store. (An `f64x4<S>` also reads as its `[f64; 4]` through
/// `Deref`, but taking that reference keeps the vector in memory: in the pulley IK it cost 35
/// instructions a call and 126 → 141 ns.)
#[inline(always)]
pub(crate) fn to_array<S: Simd>(v: f64x4<S>) -> [f64; 4] {
    let mut out = [0.0; 4];
    v.store_slice(&mut out);
    out
}

/// Lanes `0..out.len()` (1 to 4) of `v` into `out`.
#[inline(always)]
pub(crate) fn store_lanes<S: Simd>(out: &mut [f64], v: f64x4<S>) {
    if let Ok(out) = <&mut [f64; 4]>::try_from(&mut *out) {
        v.store_slice(out);
    } else {
        let v = to_array(v);
        out.copy_from_slice(&v[..out.len()]);
    }
}

/// The sum of the four lanes, `(v₀ + v₁) + (v₂ + v₃)`.
#[inline(always)]
pub(crate) fn sum_lanes(v: [f64; 4]) -> f64 {
    (v[0] + v[1]) + (v[2] + v[3])
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The levels compute the same bits for the operations the kernels use.
    #[test]
    fn every_level_computes_the_same_bits() {
        #[inline(always)]
        fn kernel<S: Simd>(simd: S, x: [f64; 4], y: [f64; 4]) -> [f64; 4] {
            let (x, y) = (f64x4::from_slice(simd, &x), f64x4::from_slice(simd, &y));
            let m = x.simd_lt(y) | x.simd_gt(f64x4::splat(simd, 3.0));
            let s = (x * x + y).abs().sqrt() / (y - 0.5) - x;
            to_array(m.select(s.max(y), s.min(x)))
        }
        let x = [1.5, -2.0, 7.25, 4.0];
        let y = [0.25, 9.0, -3.0, 1e300];
        let results: Vec<[u64; 4]> = levels()
            .into_iter()
            .map(|level| dispatch!(level, simd => kernel(simd, x, y)).map(f64::to_bits))
            .collect();
        let want = {
            let mut w = [0.0; 4];
            for j in 0..4 {
                let s = (x[j] * x[j] + y[j]).abs().sqrt() / (y[j] - 0.5) - x[j];
                w[j] = if x[j] < y[j] || x[j] > 3.0 {
                    s.max(y[j])
                } else {
                    s.min(x[j])
                };
            }
            w.map(f64::to_bits)
        };
        assert!(results.len() >= 2);
        for r in results {
            assert_eq!(r, want);
        }
    }
}
