//! Colours shared by every output of the crate that draws capacity margins: the PLY points of
//! `cdpr workspace`, its `--png` picture and the viewer's workspace points. Plain colorous, no GPU,
//! so the core-only build (`--no-default-features`) writes the same colours.

/// The colour of a capacity margin (N) on the scale `scale` (N, see
/// [`crate::core::workspace::margin_scale`]) as sRGB bytes plus alpha: viridis from 0 N (dark) to
/// `scale` and above (bright); the dark end for a non-positive or non-finite scale or margin.
pub fn margin_color(margin: f64, scale: f64) -> [u8; 4] {
    let t = if scale > 0.0 && scale.is_finite() && margin.is_finite() {
        (margin / scale).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let c = colorous::VIRIDIS.eval_continuous(t);
    [c.r, c.g, c.b, 255]
}

#[cfg(test)]
mod tests {
    use super::margin_color;

    #[test]
    fn margin_colours_run_dark_to_bright_and_clamp() {
        assert_eq!(margin_color(-1.0, 100.0), margin_color(0.0, 100.0));
        assert_eq!(margin_color(500.0, 100.0), margin_color(100.0, 100.0));
        assert_ne!(margin_color(0.0, 100.0), margin_color(100.0, 100.0));
        assert_eq!(margin_color(f64::NAN, 100.0), margin_color(0.0, 100.0));
        assert_eq!(margin_color(50.0, 0.0), margin_color(0.0, 100.0));
        // Brighter with more margin (viridis runs dark purple to yellow).
        let lum = |c: [u8; 4]| u32::from(c[0]) + u32::from(c[1]) + u32::from(c[2]);
        assert!(lum(margin_color(90.0, 100.0)) > lum(margin_color(10.0, 100.0)));
    }
}
