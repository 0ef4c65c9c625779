//! One cable's own tension limits: the small editor that clicking a cable opens.
//!
//! Clicking a cable in the 3D view (the cable [`super::cable_hover::cable_under`] picks) or its
//! number in the results table sets [`super::state::ViewState::cable_editor`]; [`cable_editor_ui`]
//! then shows a window with that cable's tension now and its min / max fields. The fields start
//! at the limits in effect for it (its own, else the panel's *same limits for every cable*, else
//! the robot file's); a change gives the cable its own limits
//! ([`super::inputs::Inputs::set_own_limits`]), which the core applies to that cable alone
//! ([`crate::core::Scenario::cable_limits`]), so the solve, the verdict, the table, the bar chart,
//! the tooltip and the workspace all use them. *Use the shared limits* drops them. The state
//! records an undo step per settled edit like any input. A value that is not a number, negative or
//! out of range is refused or cut with a note at the field; min above max is named under the
//! fields, and the verdict says the limits cannot be used until it is fixed.

use egui::{Context, RichText};

use crate::core::TensionLimits;

use super::fields::fmt_value;
use super::inputs::CableLimitsInput;
use super::panels::limits_fields_ui;
use super::state::ViewerState;
use super::style::BAD;

/// The min field's label (also its accessibility name).
pub const MIN_FIELD: &str = "cable t_min (N)";
/// The max field's label.
pub const MAX_FIELD: &str = "cable t_max (N)";
/// The button that drops the cable's own limits.
pub const SHARED_BUTTON: &str = "Use the shared limits";

/// The limits cable `number` (1..N) has without its own: the panel's *same limits for every
/// cable* when ticked, else the robot file's; `None` for a number that is not a cable.
pub fn shared_limits(s: &ViewerState, number: usize) -> Option<TensionLimits> {
    let file = s.robot_file.cables.get(number.checked_sub(1)?)?.limits;
    let l = &s.inputs.limits;
    Some(if l.override_model {
        TensionLimits {
            min: l.min,
            max: l.max,
        }
    } else {
        file
    })
}

/// The editor window of the cable in [`super::state::ViewState::cable_editor`], if any.
pub fn cable_editor_ui(ctx: &Context, s: &mut ViewerState) {
    let Some(number) = s.view.cable_editor else {
        return;
    };
    let Some(shared) = shared_limits(s, number) else {
        // The robot changed under the editor and has no such cable.
        s.view.cable_editor = None;
        return;
    };
    let mut open = true;
    let mut window = egui::Window::new(format!("cable {number}"))
        .id(egui::Id::unique("cdpr_cable_editor"))
        .collapsible(false)
        .resizable(false)
        .open(&mut open);
    // Placed beside the click once, when it opens; the user may move it after.
    if let Some(p) = s.view.cable_editor_at.take() {
        window = window.current_pos(p + egui::vec2(12.0, 12.0));
    }
    window.show(ctx, |ui| editor_ui(ui, s, number, shared));
    if !open {
        s.view.cable_editor = None;
    }
}

fn editor_ui(ui: &mut egui::Ui, s: &mut ViewerState, number: usize, shared: TensionLimits) {
    let tension = s
        .assessment
        .tensions()
        .and_then(|t| t.get(number - 1))
        .copied();
    ui.label(match tension {
        Some(t) if t.is_finite() => format!("tension now {t:.1} N"),
        _ => "no tension at this pose".to_owned(),
    });
    let own = s.inputs.own_limits(number);
    let before = own.unwrap_or(CableLimitsInput {
        cable: number,
        min: shared.min,
        max: shared.max,
    });
    let mut v = before;
    limits_fields_ui(
        ui,
        &mut s.view.notes,
        (&mut v.min, &mut v.max),
        [MIN_FIELD, MAX_FIELD],
        tension.unwrap_or(0.0),
    );
    if v.min > v.max {
        ui.label(
            RichText::new(format!(
                "min {} N must not be above max {} N",
                fmt_value(v.min),
                fmt_value(v.max)
            ))
            .small()
            .color(BAD),
        );
    }
    if v != before {
        s.inputs.set_own_limits(v);
    }
    if own.is_some() {
        ui.horizontal(|ui| {
            ui.label(RichText::new("its own limits").weak());
            if ui
                .button(SHARED_BUTTON)
                .on_hover_text("back to the panel's or the robot file's limits")
                .clicked()
            {
                s.inputs.clear_own_limits(number);
            }
        });
    } else {
        ui.label(RichText::new("the shared limits; edit to give this cable its own").weak());
    }
}
