//! Fast fixed-point text for the large outputs (workspace CSV and PLY: a 64³ grid is 262,144
//! lines): the same characters as `format!("{v:.N$}")`, without the formatting machinery.
//!
//! How it works: `x = |v| · 10^N` is rounded to an integer and printed with `itoa`, the point
//! inserted N digits from the right. The rounding is std's, exactly: the fraction `f = x − ⌊x⌋`
//! is exact for `x < 2^52`, and near one half the error of the product (`fma(|v|, 10^N, −x)`, exact)
//! decides the side; an exact tie (frequent: grid coordinates such as 0.0390625 m are binary
//! fractions) goes to the even neighbour. Values with `x ≥ 2^52` and non-finite ones take std's
//! path. The sign is the sign bit, as std prints it (`-0.000000` for −1e-9).

// `!(x < limit)` on purpose: unlike `x >= limit` it is also true for NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use std::io::Write as _;

const POW10: [u64; 10] = [
    1,
    10,
    100,
    1_000,
    10_000,
    100_000,
    1_000_000,
    10_000_000,
    100_000_000,
    1_000_000_000,
];

/// Appends `v` with `decimals` (≤ 9) digits after the point, exactly as `{v:.decimals$}`.
pub fn push_fixed(out: &mut Vec<u8>, v: f64, decimals: usize) {
    let decimals = decimals.min(9);
    let scale = POW10[decimals];
    let x = v.abs() * scale as f64;
    if !(x < 4.5e15) {
        // Writing to a Vec cannot fail.
        let _ = write!(out, "{v:.decimals$}");
        return;
    }
    let floor = x.floor();
    let half = (x - floor) - 0.5;
    let up = if half.abs() > 1e-3 {
        half > 0.0
    } else {
        // The exact value is x + err; its side of ⌊x⌋ + ½ is the sign of half + err.
        let side = half + v.abs().mul_add(scale as f64, -x);
        side > 0.0 || (side == 0.0 && floor % 2.0 == 1.0)
    };
    let k = floor as u64 + u64::from(up);
    if v.is_sign_negative() {
        out.push(b'-');
    }
    let mut ints = itoa::Buffer::new();
    out.extend_from_slice(ints.format(k / scale).as_bytes());
    if decimals > 0 {
        out.push(b'.');
        let mut fr = itoa::Buffer::new();
        let digits = fr.format(k % scale).as_bytes();
        out.extend(std::iter::repeat_n(b'0', decimals - digits.len()));
        out.extend_from_slice(digits);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn text(v: f64, d: usize) -> String {
        let mut b = Vec::new();
        push_fixed(&mut b, v, d);
        String::from_utf8(b).expect("ascii")
    }

    #[test]
    fn special_values_read_as_std_prints_them() {
        for v in [
            0.0,
            -0.0,
            -1e-9,
            1e-9,
            0.5,
            2.5,
            0.0000005,
            0.0000015,
            -2.4375,
            1234.56789,
            1e11,
            1e13,
            -1e300,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            f64::MIN_POSITIVE,
        ] {
            for d in [0, 4, 6, 9] {
                assert_eq!(text(v, d), format!("{v:.d$}"), "{v:e} with {d} decimals");
            }
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig {
            cases: 20_000,
            rng_seed: proptest::test_runner::RngSeed::Fixed(0xF1_4ED),
            ..ProptestConfig::default()
        })]

        #[test]
        fn equals_std_formatting(v in -1.0e7..1.0e7f64, small in -3.0..3.0f64, d in 0usize..10) {
            prop_assert_eq!(text(v, d), format!("{v:.d$}"));
            prop_assert_eq!(text(small, d), format!("{small:.d$}"));
        }

        #[test]
        fn equals_std_on_grid_coordinates(i in 0u32..512, n in 1u32..512, lo in -5.0..0.0f64) {
            // Cell centres as the workspace grid computes them.
            let hi = -lo;
            let v = lo + (hi - lo) * (f64::from(i) + 0.5) / f64::from(n);
            prop_assert_eq!(text(v, 6), format!("{v:.6}"));
        }
    }
}
