//! The Motion section's *Simulate* part: the controller, the cable stiffness EA, the damping
//! ratio and the payload really carried, *Simulate* / *Cancel* with the job's status, and the
//! simulation's summary (tracking error, slack, the winch commands) once it has run.

use egui::{RichText, Ui};

use super::{number, optional, sim_limit, status_line};
use crate::ui::motion::ControllerChoice;
use crate::ui::state::ViewerState;
use crate::ui::style::{BAD, OK, WARN};

pub(super) fn simulate_ui(ui: &mut Ui, s: &mut ViewerState) {
    let default_ea = s
        .robot_file
        .cables
        .first()
        .map_or(1e6, |c| c.properties.axial_stiffness);
    let planned_payload = s
        .motion
        .plan
        .as_ref()
        .map_or(s.inputs.wrench.payload_mass, |p| p.key.robot.payload_mass);
    // The limits the plan was made for (the task's), per cable.
    let s_limits: Vec<f64> = s.motion.plan.as_ref().map_or_else(Vec::new, |p| {
        p.key.robot.cables.iter().map(|c| c.limits.max).collect()
    });
    let s_limits = s_limits.as_slice();
    let m = &mut s.motion;
    ui.label(RichText::new("Simulate (elastic cables, winches)").strong());
    ui.horizontal(|ui| {
        egui::ComboBox::from_label("controller")
            .selected_text(m.sim.controller.name())
            .show_ui(ui, |ui| {
                for c in ControllerChoice::ALL {
                    ui.selectable_value(&mut m.sim.controller, c, c.name());
                }
            });
    });
    optional(
        ui,
        "cable EA (N)",
        &mut m.sim.stiffness,
        default_ea,
        1e3..=1e10,
        default_ea * 1e-3,
    );
    number(
        ui,
        "damping ratio",
        &mut m.sim.damping_ratio,
        0.0..=10.0,
        0.01,
    );
    optional(
        ui,
        "payload carried (kg)",
        &mut m.sim.actual_payload,
        planned_payload,
        0.0..=1e6,
        1.0,
    );
    let timed = m.samples().is_some();
    let running = m.sim_running();
    ui.horizontal(|ui| {
        if ui
            .add_enabled(timed && !running, egui::Button::new("Simulate"))
            .on_hover_text("simulate the computed trajectory in the background")
            .clicked()
        {
            m.start_simulation();
        }
        if ui
            .add_enabled(running, egui::Button::new("Cancel simulation"))
            .clicked()
        {
            m.cancel_simulation();
        }
    });
    status_line(ui, "simulating", &m.sim_status);
    let stale = m.simulation_is_stale();
    if let Some(sim) = &m.simulation {
        let r = &sim.result;
        ui.label(format!(
            "{} on {:.3} s at dt {:.3} ms: {}",
            sim.settings.controller.name(),
            r.end_time,
            sim.dt * 1e3,
            r.status.kind()
        ));
        if let crate::core::sim::SimStatus::Diverged { t, reason } = &r.status {
            ui.label(RichText::new(format!("diverged at {t:.3} s: {reason}")).color(BAD));
        }
        ui.label(format!(
            "tracking error max {:.3} mm, {:.3}°; final {:.3} mm",
            r.max_position_error * 1e3,
            r.max_orientation_error.to_degrees(),
            r.final_position_error * 1e3
        ));
        let slack = if r.slack_events.is_empty() {
            "no cable went slack".to_owned()
        } else {
            let first = r.slack_events[0];
            format!(
                "{} slack events (first: cable {} at {:.3} s)",
                r.slack_events.len(),
                first.cable,
                first.t
            )
        };
        ui.label(RichText::new(slack).color(if r.slack_events.is_empty() { OK } else { WARN }));
        // The true peak over every step, and where (the plots draw each column's extremes).
        if let Some((i, peak)) = r
            .peak_tensions
            .iter()
            .copied()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(&b.1))
        {
            let limit = sim_limit(s_limits, i);
            let over = peak > limit;
            ui.label(
                RichText::new(format!(
                    "peak tension {peak:.1} N: cable {} at t = {:.4} s{}",
                    i + 1,
                    r.peak_times.get(i).copied().unwrap_or(0.0),
                    if over {
                        format!(", above its {limit:.0} N limit")
                    } else {
                        String::new()
                    }
                ))
                .color(if over { BAD } else { OK }),
            );
        }
        if stale {
            ui.label(RichText::new("stale: the settings changed since; Simulate").color(WARN));
        }
    }
}
