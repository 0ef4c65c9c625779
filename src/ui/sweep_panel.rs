//! The "tensions along a line" section of the side panel: the axis, then the plot of every
//! cable's tension along it through the pose, with the limits, the current coordinate, and red
//! bands where feasibility is lost; and its legend.
//!
//! It draws what [`super::sweep::SweepView`] holds: the state sweeps in its update step while this
//! section is open (the panel tells it so), never while drawing.

use egui::{Color32, RichText, Ui};
use egui_plot::{HLine, Line, LineStyle, Plot, PlotPoints, Span, VLine};

use super::plot_axes::readable;
use super::state::ViewerState;
use super::style::{axis_choice, AXES, BAD, WARN};

/// A distinct colour for cable `i` of `n`.
pub fn cable_color(i: usize, n: usize) -> Color32 {
    let h = i as f32 / n.max(1) as f32;
    egui::ecolor::Hsva::new(h, 0.75, 0.95, 1.0).into()
}

/// The lowest minimum and the highest maximum of `robot`'s tension limits, N.
pub fn limit_range(robot: &crate::core::Robot) -> (f64, f64) {
    robot
        .cables
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), c| {
            (lo.min(c.limits.min), hi.max(c.limits.max))
        })
}

/// Dashed lines at the tension limits `(t_min, t_max)` (those that are finite): blue and red.
pub fn limit_lines(p: &mut egui_plot::PlotUi<'_>, (tmin, tmax): (f64, f64)) {
    if tmin.is_finite() {
        p.hline(
            HLine::new("t_min", tmin)
                .color(Color32::from_rgb(120, 170, 255))
                .style(LineStyle::dashed_dense()),
        );
    }
    if tmax.is_finite() {
        p.hline(
            HLine::new("t_max", tmax)
                .color(BAD)
                .style(LineStyle::dashed_dense()),
        );
    }
}

/// Every cable's tension along a line through the pose, with limits and lost feasibility.
pub fn sweep_ui(ui: &mut Ui, s: &mut ViewerState) {
    axis_choice(ui, "sweep axis", &mut s.sweep.axis);
    let v = &s.sweep;
    if let Some(e) = &v.error {
        ui.label(RichText::new(format!("sweep: {e}")).color(BAD));
        return;
    }
    let axis = v.axis.min(2);
    let robot = &s.assessment.robot;
    let n = robot.n_cables();
    let step = if v.samples.len() > 1 {
        (v.range.1 - v.range.0) / (v.samples.len() - 1) as f64
    } else {
        0.0
    };
    let limits = limit_range(robot);
    let here = s.inputs.pose.position[axis];
    let feasible = v.samples.iter().filter(|x| x.feasible).count();
    ui.label(
        RichText::new(format!(
            "tensions by {} (the method under Tensions)",
            v.method.unwrap_or(s.inputs.method).name()
        ))
        .weak(),
    );
    ui.label(
        RichText::new(if v.changes.is_empty() {
            format!(
                "feasible at {feasible} of {} samples; no change along {}",
                v.samples.len(),
                AXES[axis]
            )
        } else {
            format!(
                "feasibility changes at {} ≈ {} m",
                AXES[axis],
                v.changes
                    .iter()
                    .map(|c| crate::numbers::fixed(*c, 2))
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        })
        .weak(),
    );
    readable(Plot::new("sweep_plot"))
        .height(190.0)
        .x_axis_label(format!("{} (m)", AXES[axis]))
        .y_axis_label("tension (N)")
        .include_y(0.0)
        .allow_drag(false)
        .allow_zoom(false)
        .allow_scroll(false)
        .allow_boxed_zoom(false)
        .show(ui, |p| {
            // Bands where feasibility is lost (half a step either side of each infeasible sample).
            for run in v.samples.chunk_by(|a, b| a.feasible == b.feasible) {
                if let (false, Some(first), Some(last)) = (run[0].feasible, run.first(), run.last())
                {
                    p.span(
                        Span::new(
                            "",
                            (first.coordinate - 0.5 * step)..=(last.coordinate + 0.5 * step),
                        )
                        .fill(Color32::from_rgba_unmultiplied(255, 80, 60, 55))
                        .border_width(0.0),
                    );
                }
            }
            for i in 0..n {
                let color = cable_color(i, n);
                // One line per run of samples that have tensions (none outside the frame).
                for run in v
                    .samples
                    .chunk_by(|a, b| a.tensions.is_empty() == b.tensions.is_empty())
                {
                    let pts: Vec<[f64; 2]> = run
                        .iter()
                        .filter_map(|x| {
                            let t = *x.tensions.get(i)?;
                            t.is_finite().then_some([x.coordinate, t])
                        })
                        .collect();
                    if pts.is_empty() {
                        continue;
                    }
                    p.line(
                        Line::new(format!("cable {}", i + 1), PlotPoints::from(pts))
                            .color(color)
                            .width(1.5),
                    );
                }
            }
            limit_lines(p, limits);
            for c in &v.changes {
                p.vline(
                    VLine::new("", *c)
                        .color(WARN)
                        .style(LineStyle::dashed_loose()),
                );
            }
            if here.is_finite() {
                p.vline(VLine::new("", here).color(ui_text_color()).width(1.5));
            }
        });
    sweep_legend(ui, n, AXES[axis]);
}

fn ui_text_color() -> Color32 {
    Color32::from_gray(220)
}

/// The legend of the sweep plot: one coloured entry per cable, then what the other marks mean.
fn sweep_legend(ui: &mut Ui, n: usize, axis: &str) {
    egui::Grid::new("sweep_legend")
        .num_columns(4)
        .spacing([12.0, 2.0])
        .show(ui, |ui| {
            for i in 0..n {
                let color = cable_color(i, n);
                ui.horizontal(|ui| {
                    ui.spacing_mut().item_spacing.x = 3.0;
                    let (rect, _) =
                        ui.allocate_exact_size(egui::vec2(14.0, 3.0), egui::Sense::hover());
                    ui.painter().rect_filled(rect, 0.0, color);
                    ui.label(RichText::new(format!("cable {}", i + 1)).color(color));
                });
                if i % 4 == 3 {
                    ui.end_row();
                }
            }
        });
    ui.label(
        RichText::new(format!(
            "dashed: t_min (blue), t_max (red); orange: feasibility changes, red bands: \
             infeasible; white: the current {axis}"
        ))
        .weak()
        .small(),
    );
}
