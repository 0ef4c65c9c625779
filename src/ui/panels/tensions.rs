//! The *Tensions* section: the tension method and the cable model, the limits (every cable's,
//! and a cable's own), the tension bar chart against the limits, and the results table (length,
//! speed for a twist, tension and margin per cable; cond(J_inv)) with the twist it uses.

use egui::{Color32, RichText, Ui};
use egui_plot::{Bar, BarChart, HLine, Line, Plot, PlotPoints};

use super::drag3;
use crate::core::limits::{MAX_ANGULAR_SPEED, MAX_FORCE, MAX_SPEED};
use crate::core::tension::TensionMethod;
use crate::numbers::{fixed, signed};
use crate::ui::fields::{drag_field, fmt_value, note_ui, Field, Notes};
use crate::ui::plot_axes::readable_y;
use crate::ui::state::ViewerState;
use crate::ui::style::BAD;

/// The cable model of the statics and, for catenary cables, how much their sag is drawn enlarged.
fn cable_model_ui(ui: &mut Ui, s: &mut ViewerState) {
    use crate::core::cable::CableModel;
    ui.horizontal(|ui| {
        egui::ComboBox::from_label("cable model")
            .selected_text(s.inputs.cable_model.name())
            .show_ui(ui, |ui| {
                for (m, what) in [
                    (CableModel::Ideal, "massless straight lines"),
                    (
                        CableModel::Elastic,
                        "straight cables that stretch: unstretched lengths",
                    ),
                    (
                        CableModel::Catenary,
                        "cables that sag under their weight (Irvine)",
                    ),
                ] {
                    ui.selectable_value(&mut s.inputs.cable_model, m, m.name())
                        .on_hover_text(what);
                }
            });
    });
    if s.inputs.cable_model == CableModel::Catenary {
        ui.add(
            egui::Slider::new(
                &mut s.view.sag_exaggeration,
                crate::ui::scene_file::SAG_EXAGGERATION,
            )
            .logarithmic(true)
            .text("sag drawn ×"),
        )
        .on_hover_text("draws the sag below each chord this many times larger; the numbers stay");
    }
}

/// Tension method and limits.
pub fn method_ui(ui: &mut Ui, s: &mut ViewerState) {
    ui.horizontal(|ui| {
        egui::ComboBox::from_label("method")
            .selected_text(s.inputs.method.name())
            .show_ui(ui, |ui| {
                for m in TensionMethod::ALL {
                    ui.selectable_value(&mut s.inputs.method, *m, m.name())
                        .on_hover_text(m.description());
                }
            });
    });
    cable_model_ui(ui, s);
    // Cables given their own limits (clicked in the 3D view) say so here, where limits are set.
    if !s.inputs.cable_limits.is_empty() {
        let list: Vec<String> = s
            .inputs
            .cable_limits
            .iter()
            .map(|c| c.cable.to_string())
            .collect();
        ui.label(
            RichText::new(format!(
                "own limits: cable {} (click a cable to edit)",
                list.join(", ")
            ))
            .weak(),
        );
    }
    let notes = &mut s.view.notes;
    let l = &mut s.inputs.limits;
    ui.checkbox(&mut l.override_model, "same limits for every cable");
    if !l.override_model || s.motion.showing() {
        // What is in effect, whose it is (no greyed numbers that are not).
        ui.label(RichText::new(crate::ui::shown::limits_line(s)).weak());
        return;
    }
    let top = s.assessment.solution.as_ref().map_or(0.0, |sol| {
        sol.tensions
            .iter()
            .copied()
            .filter(|t| t.is_finite())
            .fold(0.0, f64::max)
    });
    {
        limits_fields_ui(
            ui,
            notes,
            (&mut l.min, &mut l.max),
            ["t_min (N)", "t_max (N)"],
            top,
        );
        if l.min >= l.max {
            ui.label(
                RichText::new(format!(
                    "min {} N must be below max {} N",
                    fmt_value(l.min),
                    fmt_value(l.max)
                ))
                .small()
                .color(BAD),
            );
        }
    }
}

/// The min and max fields of a pair of limits (N) in a row, named `names` (min, max), the max
/// shown only while *bounded* (ticking it starts the max at [`bounded_max_start`] of `tension`),
/// and their messages under the row.
pub fn limits_fields_ui(
    ui: &mut Ui,
    notes: &mut Notes,
    (min, max): (&mut f64, &mut f64),
    names: [&str; 2],
    tension: f64,
) {
    ui.horizontal(|ui| {
        ui.label("min");
        drag_field(
            ui,
            notes,
            min,
            &Field::new(names[0], "N", 0.0..=MAX_FORCE),
            "",
            1.0,
        );
        ui.label("max");
        let mut bounded = max.is_finite();
        if bounded {
            let field = Field::new(names[1], "N", 0.0..=MAX_FORCE);
            drag_field(ui, notes, max, &field, "", 5.0);
        } else {
            ui.label("∞");
        }
        if ui
            .checkbox(&mut bounded, "bounded")
            .on_hover_text("untick for no maximum (∞)")
            .changed()
        {
            *max = if bounded {
                bounded_max_start(tension, *min)
            } else {
                f64::INFINITY
            };
        }
    });
    note_ui(ui, notes, names[0]);
    note_ui(ui, notes, names[1]);
}

/// Where a maximum starts when *bounded* is ticked, N: a start the user then edits, twice the
/// larger of `tension` and `min`, rounded up to 100 N.
pub fn bounded_max_start(tension: f64, min: f64) -> f64 {
    ((2.0 * tension.max(min)) / 100.0).ceil().max(1.0) * 100.0
}

/// The bar chart of tensions against their limits, in the 3D view's colours.
pub fn tension_plot_ui(ui: &mut Ui, s: &ViewerState) {
    // The tensions the verdict judges (under catenary cables, the sagging statics' end forces).
    let Some(tensions) = s.assessment.tensions() else {
        return;
    };
    let robot = &s.assessment.robot;
    let limits: Vec<(f64, f64)> = robot
        .cables
        .iter()
        .map(|c| (c.limits.min, c.limits.max))
        .collect();
    let map = crate::ui::shown::bar_colors(s, &limits, tensions);
    let bars: Vec<Bar> = tensions
        .iter()
        .enumerate()
        .map(|(i, t)| {
            let t = if t.is_finite() { *t } else { 0.0 };
            let outside = robot
                .cables
                .get(i)
                .is_none_or(|c| !c.limits.contains(t, 1e-7));
            let c = map.color(t as f32);
            let fill = if outside {
                Color32::from_rgb(255, 0, 200)
            } else {
                Color32::from_rgb(c[0], c[1], c[2])
            };
            Bar::new((i + 1) as f64, t)
                .width(0.7)
                .fill(fill)
                .name(format!("cable {}", i + 1))
        })
        .collect();
    let tmin = robot
        .cables
        .iter()
        .map(|c| c.limits.min)
        .fold(f64::INFINITY, f64::min);
    let tmax = robot
        .cables
        .iter()
        .map(|c| c.limits.max)
        .fold(f64::NEG_INFINITY, f64::max);
    let top = tensions
        .iter()
        .copied()
        .filter(|t| t.is_finite())
        .fold(0.0, f64::max);
    let mut plot = readable_y(Plot::new("tension_plot"))
        .height(130.0)
        .allow_drag(false)
        .allow_zoom(false)
        .allow_scroll(false)
        .allow_boxed_zoom(false)
        .show_x(false)
        .include_y(0.0)
        .include_y(top * 1.1);
    if tmax.is_finite() {
        plot = plot.include_y(tmax);
    }
    // One pair of limits for every cable: two lines across; cables with limits of their own:
    // each cable's limits as short marks over its bar.
    let shared = limits.windows(2).all(|w| w[0] == w[1]);
    let blue = Color32::from_rgb(120, 170, 255);
    plot.show(ui, |p| {
        p.bar_chart(BarChart::new("tension (N)", bars));
        if shared {
            p.hline(HLine::new("t_min", tmin).color(blue));
            if tmax.is_finite() {
                p.hline(HLine::new("t_max", tmax).color(BAD));
            }
            return;
        }
        for (i, (lo, hi)) in limits.iter().enumerate() {
            let x = (i + 1) as f64;
            let mark = |y: f64| PlotPoints::from(vec![[x - 0.45, y], [x + 0.45, y]]);
            p.line(Line::new(format!("t_min {}", i + 1), mark(*lo)).color(blue));
            if hi.is_finite() {
                p.line(Line::new(format!("t_max {}", i + 1), mark(*hi)).color(BAD));
            }
        }
    });
}

/// The results table: length, speed, tension and margin per cable; and the twist for the speeds.
pub fn results_ui(ui: &mut Ui, s: &mut ViewerState) {
    let a = &s.assessment;
    let (Some(cables), Some(sol), Some(tensions)) = (&a.cables, &a.solution, a.tensions()) else {
        ui.label(RichText::new("no results at this pose").color(BAD));
        return;
    };
    let mut clicked = None;
    egui::Grid::new("results")
        .striped(true)
        .num_columns(5)
        .spacing([10.0, 2.0])
        .show(ui, |ui| {
            for h in ["cable", "length m", "speed m/s", "tension N", "margin N"] {
                ui.label(RichText::new(h).strong());
            }
            ui.end_row();
            for i in 0..cables.lengths.len() {
                let t = tensions.get(i).copied().unwrap_or(f64::NAN);
                let Some(limits) = a.robot.cables.get(i).map(|c| c.limits) else {
                    continue;
                };
                let margin = limits.margin(t);
                let col = if margin < -1e-7 || !t.is_finite() {
                    BAD
                } else {
                    ui.visuals().text_color()
                };
                // The number opens the cable's limits editor (as clicking it in 3D does); a
                // cable with limits of its own is starred.
                let own = s.inputs.own_limits(i + 1);
                let name = if own.is_some() {
                    format!("{}*", i + 1)
                } else {
                    format!("{}", i + 1)
                };
                let hint = match own {
                    Some(o) => format!(
                        "its own limits {} to {} N; click to edit",
                        fmt_value(o.min),
                        if o.max.is_finite() {
                            fmt_value(o.max)
                        } else {
                            "∞".to_owned()
                        }
                    ),
                    None => "click to give this cable its own limits".to_owned(),
                };
                if ui
                    .add(egui::Label::new(name).sense(egui::Sense::click()))
                    .on_hover_text(hint)
                    .clicked()
                {
                    clicked = Some(i + 1);
                }
                ui.label(RichText::new(format!("{:.4}", cables.lengths[i])).monospace());
                // Speeds only for a twist the user set (none by default).
                let speed = a
                    .speeds
                    .get(i)
                    .map_or_else(|| "–".to_owned(), |v| signed(*v, 4));
                ui.label(RichText::new(speed).monospace());
                ui.label(RichText::new(fixed(t, 1)).monospace().color(col));
                ui.label(RichText::new(fixed(margin, 1)).monospace().color(col));
                ui.end_row();
            }
        });
    // Whose tensions the table shows: the sagging statics' (their residual) or the straight cables'.
    let sagging = a
        .cable_statics
        .as_ref()
        .and_then(|m| m.sagging.as_ref())
        .filter(|g| std::ptr::eq(g.tensions.as_slice(), tensions));
    let line = match sagging {
        Some(g) => format!(
            "sagging cables: the larger end force of each; residual |J_sag^T t - w| = {:.2e}   solve {:.2} ms",
            g.residual, s.solve_ms
        ),
        None => format!(
            "residual |J_inv^T t - w| = {:.2e}   solve {:.2} ms",
            sol.residual, s.solve_ms
        ),
    };
    ui.label(RichText::new(line).weak());
    if clicked.is_some() {
        s.view.cable_editor = clicked;
        s.view.cable_editor_at = None;
    }
    egui::CollapsingHeader::new("twist for the speeds")
        .default_open(false)
        .show(ui, |ui| {
            if !s.inputs.twist.is_set() {
                ui.label(RichText::new("no twist: set v or ω to see the cable speeds").weak());
            }
            let notes = &mut s.view.notes;
            let t = &mut s.inputs.twist;
            drag3(ui, notes, "v", &mut t.linear, 0.01, "m/s", MAX_SPEED);
            drag3(
                ui,
                notes,
                "ω",
                &mut t.angular,
                0.01,
                "rad/s",
                MAX_ANGULAR_SPEED,
            );
        });
}
