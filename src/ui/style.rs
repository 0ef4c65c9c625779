//! The viewer's colours and small shared widgets: the status colours, a verdict's colour, the
//! axis choice. A leaf module: every panel imports it, it imports no panel.

use egui::{Color32, Ui};

use crate::core::Verdict;

/// Green of a good status.
pub const OK: Color32 = Color32::from_rgb(96, 200, 120);
/// Red of a bad status.
pub const BAD: Color32 = Color32::from_rgb(255, 110, 90);
/// Amber of a warning.
pub const WARN: Color32 = Color32::from_rgb(240, 180, 60);

/// The colour of a verdict.
pub fn verdict_color(v: &Verdict) -> Color32 {
    match v {
        Verdict::Feasible => OK,
        Verdict::OutsideLimits { .. }
        | Verdict::SimulatedOutsideLimits { .. }
        | Verdict::OutsideFrame { .. }
        | Verdict::GraspSlips { .. } => WARN,
        _ => BAD,
    }
}

/// Axis names.
pub const AXES: [&str; 3] = ["x", "y", "z"];

/// Three selectable axis buttons, named `{label} x` etc. for accessibility.
pub fn axis_choice(ui: &mut Ui, label: &str, axis: &mut usize) {
    ui.horizontal(|ui| {
        ui.label(label);
        for (k, name) in AXES.iter().enumerate() {
            ui.selectable_value(axis, k, *name).widget_info(|| {
                egui::WidgetInfo::selected(
                    egui::Role::RadioButton,
                    true,
                    *axis == k,
                    format!("{label} {name}"),
                )
            });
        }
    });
}
