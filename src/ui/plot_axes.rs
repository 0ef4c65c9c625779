//! Readable plot axes: round ticks far enough apart that every one is labelled at full strength.
//!
//! egui_plot's default grid divides by powers of ten and fades labels in between 20 and 30 points
//! (y) or 60 and 80 points (x) of spacing. In a short plot that leaves one label, or a few faint
//! ones: seed8's bar chart from 0 to ~900 N in 130 points had lines every 100 N (11 points apart,
//! unlabelled) and the next step, 1000 N, beyond the range, so only "0" showed. [`round_marks`]
//! picks instead the smallest round step (1, 2, 2.5 or 5 × 10^k, [`nice_ceil`]) whose marks are at
//! least the fully-opaque label spacing apart ([`Y_LABEL_PX`], with the y axis's fade moved to
//! 18–22 points; [`X_LABEL_PX`]) and returns only those marks, so every grid line has its label,
//! at full strength. [`readable`] puts it on both axes of a plot, with labels
//! written by [`crate::numbers::fixed`] (no "-0").

use egui_plot::{GridInput, GridMark, Plot};

use crate::numbers::fixed;
use crate::render::colormap::nice_ceil;

/// The plot's `grid_spacing` minimum, points: `GridInput::base_step_size` is this many points of
/// the axis, in plot units.
pub const GRID_MIN_PX: f32 = 8.0;
/// Least spacing of labelled y marks, points: the y axis of [`readable_y`] draws its labels at
/// full strength from there (a label is about 17 points high).
pub const Y_LABEL_PX: f64 = 22.0;
/// Least spacing of labelled x marks, points (egui_plot draws x labels at full strength from 80).
pub const X_LABEL_PX: f64 = 80.0;

/// Marks at the multiples of the smallest round step at least `min_px` points apart, within
/// `bounds`, for an axis of `px_per_unit` points per plot unit (none for a degenerate axis).
pub fn round_marks(bounds: (f64, f64), px_per_unit: f64, min_px: f64) -> Vec<GridMark> {
    let (lo, hi) = (bounds.0.min(bounds.1), bounds.0.max(bounds.1));
    let step = nice_ceil(min_px / px_per_unit);
    if !(step > 0.0 && step.is_finite() && lo.is_finite() && hi.is_finite()) {
        return Vec::new();
    }
    let first = (lo / step - 1e-9).ceil();
    (0..)
        .map(|k| (first + f64::from(k)) * step + 0.0)
        .take_while(|v| *v <= hi + 1e-9 * step)
        .take(1000)
        .map(|value| GridMark {
            value,
            step_size: step,
        })
        .collect()
}

/// Points per plot unit of an axis, from what egui_plot passes a grid spacer.
fn px_per_unit(input: &GridInput) -> f64 {
    f64::from(GRID_MIN_PX) / input.base_step_size
}

/// A mark's label: as many decimals as its step needs.
pub fn mark_label(mark: GridMark) -> String {
    let decimals = (-mark.step_size.log10().floor()).max(0.0) as usize;
    // 2.5 × 10^k needs one decimal more than its power of ten.
    let decimals = if (mark.step_size / 10f64.powi(-(decimals as i32)) - 2.5).abs() < 1e-9 {
        decimals + 1
    } else {
        decimals
    };
    fixed(mark.value, decimals.min(12))
}

/// `plot` with round, labelled marks on its y axis.
pub fn readable_y(plot: Plot<'_>) -> Plot<'_> {
    let y = egui_plot::AxisHints::new_y().label_spacing(egui::Rangef::new(18.0, Y_LABEL_PX as f32));
    plot.custom_y_axes(vec![y])
        .grid_spacing(egui::Rangef::new(GRID_MIN_PX, 300.0))
        .y_grid_spacer(|i| round_marks(i.bounds, px_per_unit(&i), Y_LABEL_PX))
        .y_axis_formatter(|m, _| mark_label(m))
}

/// `plot` with round, labelled marks on both axes.
pub fn readable(plot: Plot<'_>) -> Plot<'_> {
    readable_y(plot)
        .x_grid_spacer(|i| round_marks(i.bounds, px_per_unit(&i), X_LABEL_PX))
        .x_axis_formatter(|m, _| mark_label(m))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bar_chart_keeps_its_labels_for_largest_tensions_of_600_to_840_n() {
        // The bar chart spans 0 … 1.1 × the largest tension (plus egui_plot's 5 % margins) in
        // about 110 points of its 130: a label every 200 or 250 N, four or more.
        let mut top = 600.0;
        while top <= 840.0 {
            let (lo, hi) = (-0.05 * 1.1 * top, 1.05 * 1.1 * top);
            let px = 110.0 / (hi - lo);
            let marks = round_marks((lo, hi), px, Y_LABEL_PX);
            assert!(marks.len() >= 3, "{top} N: {marks:?}");
            let step = marks[0].step_size;
            assert!(step * px >= Y_LABEL_PX, "{top} N: {step} N apart");
            assert!([200.0, 250.0].contains(&step), "{top}: {step}");
            assert!(marks.len() >= 4, "{top} N: {marks:?}");
            assert!(marks.iter().any(|m| m.value == 0.0));
            assert!(marks
                .windows(2)
                .all(|w| (w[1].value - w[0].value - step).abs() < 1e-9));
            top += 20.0;
        }
    }

    #[test]
    fn marks_are_round_and_labelled_without_negative_zero() {
        // The sweep's x axis: −3.5 … 3.5 m in 280 points.
        let m = round_marks((-3.5, 3.5), 40.0, X_LABEL_PX);
        let labels: Vec<String> = m.iter().map(|m| mark_label(*m)).collect();
        assert_eq!(labels, ["-2", "0", "2"]);
        let m = round_marks((-0.3, 0.3), 300.0, Y_LABEL_PX);
        let labels: Vec<String> = m.iter().map(|m| mark_label(*m)).collect();
        assert_eq!(labels, ["-0.3", "-0.2", "-0.1", "0.0", "0.1", "0.2", "0.3"]);
        let m = round_marks((0.0, 1.0), 100.0, Y_LABEL_PX);
        assert_eq!(m[1].step_size, 0.25);
        assert_eq!(mark_label(m[1]), "0.25");
        assert!(round_marks((0.0, 1.0), 0.0, 30.0).is_empty());
        assert!(round_marks((f64::NAN, 1.0), 10.0, 30.0).is_empty());
        assert!(round_marks((0.0, 1e300), 1e-290, 30.0).len() <= 1000);
    }
}
