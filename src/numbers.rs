//! Numbers as the viewer and the pictures show them: a fixed number of decimals, and never
//! "-0.00".
//!
//! Rust's `format!("{:.2}", -0.001)` writes `-0.00`: a value that rounds to zero keeps its sign.
//! [`fixed`] writes such a value as `0.00` (and leaves every other number as `format!` writes
//! it); [`signed`] does the same with an explicit `+` on positive numbers (cable speeds), and
//! [`without_negative_zero`] mends text written elsewhere (egui's own drag values and sliders).
//! Every panel, the status box of the 3D view and the plots' axes go through them.

/// `v` with `decimals` decimals; a value that rounds to zero is written without a minus sign.
pub fn fixed(v: f64, decimals: usize) -> String {
    without_negative_zero(format!("{v:.decimals$}"))
}

/// `v` with `decimals` decimals and its sign (`+` for positive numbers); a value that rounds to
/// zero is written `0.00…` without a sign.
pub fn signed(v: f64, decimals: usize) -> String {
    let text = fixed(v, decimals);
    if text.starts_with('-') || is_zero(&text) || v.is_nan() {
        text
    } else {
        format!("+{text}")
    }
}

/// `text` without its minus sign when every digit in it is 0 (`-0`, `-0.00`, `-0.0e0`).
pub fn without_negative_zero(text: String) -> String {
    match text.strip_prefix('-') {
        Some(rest) if is_zero(rest) => rest.to_owned(),
        _ => text,
    }
}

/// True for a number written with zeros only (`0`, `0.000`, `0e0`).
fn is_zero(text: &str) -> bool {
    let mantissa = text.split(['e', 'E']).next().unwrap_or(text);
    mantissa.chars().any(|c| c.is_ascii_digit()) && mantissa.chars().all(|c| c == '0' || c == '.')
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn negative_zero_prints_as_zero() {
        assert_eq!(fixed(-0.0, 2), "0.00");
        assert_eq!(fixed(-0.001, 2), "0.00");
        assert_eq!(fixed(-0.004_999, 2), "0.00");
        assert_eq!(fixed(-1e-17, 4), "0.0000");
        assert_eq!(fixed(-0.4, 0), "0");
        // Numbers that do not round to zero keep their sign and digits.
        assert_eq!(fixed(-0.005_001, 2), "-0.01");
        assert_eq!(fixed(-3.25, 1), "-3.2");
        assert_eq!(fixed(419.143, 1), "419.1");
        assert_eq!(fixed(0.0, 3), "0.000");
        assert_eq!(fixed(f64::NAN, 2), "NaN");
        assert_eq!(fixed(f64::NEG_INFINITY, 2), "-inf");
        assert_eq!(signed(0.066_64, 4), "+0.0666");
        assert_eq!(signed(-0.066_64, 4), "-0.0666");
        assert_eq!(signed(-0.000_01, 4), "0.0000");
        assert_eq!(signed(0.000_01, 4), "0.0000");
        assert_eq!(without_negative_zero("-0".into()), "0");
        assert_eq!(without_negative_zero("-0.0e0".into()), "0.0e0");
        assert_eq!(without_negative_zero("-0.01".into()), "-0.01");
        assert_eq!(without_negative_zero("-".into()), "-");
        assert_eq!(without_negative_zero("-inf".into()), "-inf");
    }
}
