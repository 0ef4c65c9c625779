//! The workspace section of the side panel: show, resolution, compute / cancel with progress,
//! the result's totals and margin legend, and the slice.
//!
//! It edits the workspace toggle's settings and starts or cancels the job through the state
//! ([`ViewerState::start_workspace`]); the points reach the 3D view as a layer of the scene the
//! state builds.

use egui::{RichText, Ui};

use super::state::ViewerState;
use super::style::{axis_choice, AXES, BAD, WARN};
use super::workspace::{JobStatus, RESOLUTION_RANGE};

/// The workspace toggle: show, resolution, compute / cancel with progress, slice, legend.
pub fn workspace_ui(ui: &mut Ui, s: &mut ViewerState) {
    let was_shown = s.workspace.show;
    ui.checkbox(&mut s.workspace.show, "show workspace");
    if s.workspace.show && !was_shown && s.workspace.result.is_none() && !s.workspace.is_running() {
        s.start_workspace();
    }
    ui.add(
        egui::Slider::new(&mut s.workspace.resolution, RESOLUTION_RANGE)
            .text("resolution (points per axis)"),
    );
    let running = s.workspace.is_running();
    ui.horizontal(|ui| {
        let label = if s.workspace.result.is_some() {
            "Recompute"
        } else {
            "Compute"
        };
        if ui.add_enabled(!running, egui::Button::new(label)).clicked() {
            s.workspace.show = true;
            s.start_workspace();
        }
        if ui
            .add_enabled(running, egui::Button::new("Cancel"))
            .clicked()
        {
            s.workspace.cancel();
        }
    });
    match &s.workspace.status {
        JobStatus::Running {
            done,
            total,
            cancelling,
        } => {
            let f = if *total > 0 {
                *done as f32 / *total as f32
            } else {
                0.0
            };
            ui.add(
                egui::ProgressBar::new(f)
                    .show_percentage()
                    .text(if *cancelling {
                        "cancelling…".to_string()
                    } else {
                        format!("{done} of {total} points")
                    }),
            );
        }
        JobStatus::Cancelled => {
            ui.label(RichText::new("cancelled").color(WARN));
        }
        JobStatus::Failed(e) => {
            ui.label(RichText::new(format!("workspace: {e}")).color(BAD));
        }
        JobStatus::Idle | JobStatus::Done => {}
    }
    let stale = s.workspace_is_stale();
    let Some(r) = &s.workspace.result else {
        ui.label(RichText::new("not computed yet").weak());
        return;
    };
    let n = r.grid.counts;
    ui.label(format!(
        "feasible {} of {} points ({}×{}×{}), {:.3} m³",
        r.summary.feasible, r.summary.points, n[0], n[1], n[2], r.summary.volume
    ));
    match r.margin_range {
        Some((lo, hi)) => ui.label(format!(
            "margin {} to {} N",
            crate::numbers::fixed(lo, 0),
            crate::numbers::fixed(hi, 0)
        )),
        None => ui.label(RichText::new("no feasible point").color(BAD)),
    };
    margin_bar(ui, r.margin_scale);
    if stale {
        ui.label(
            RichText::new("stale: the robot, orientation or load changed since; Recompute")
                .color(WARN),
        );
    }
    ui.horizontal(|ui| {
        ui.label("draw as");
        ui.selectable_value(&mut s.workspace.draw_surface, false, "points");
        ui.selectable_value(&mut s.workspace.draw_surface, true, "surface")
            .on_hover_text("the closed surface around the feasible grid points, translucent, with the platform's position marked");
    });
    export_ui(ui, s);
    let Some(r) = &s.workspace.result else {
        return;
    };
    let (lo, hi) = (r.grid.lo, r.grid.hi);
    let slice = &mut s.workspace.slice;
    ui.checkbox(&mut slice.enabled, "slice");
    ui.add_enabled_ui(slice.enabled, |ui| {
        axis_choice(ui, "slice axis", &mut slice.axis);
        let k = slice.axis.min(2);
        if !slice.value.is_finite() || slice.value < lo[k] || slice.value > hi[k] {
            slice.value = s.inputs.pose.position[k].clamp(lo[k], hi[k]);
        }
        ui.add(
            egui::Slider::new(&mut slice.value, lo[k]..=hi[k])
                .text(format!("slice {} (m)", AXES[k]))
                .max_decimals(3),
        );
    });
    if s.workspace.draw_surface {
        let triangles = s
            .workspace
            .surface_layer()
            .map_or(0, |m| m.indices.len() / 3);
        ui.label(
            RichText::new(format!(
                "surface of {triangles} triangles (the slice applies to points)"
            ))
            .weak(),
        );
        return;
    }
    let (drawn, kept) = s.workspace.drawn_counts();
    ui.label(
        RichText::new(if drawn < kept {
            format!("{drawn} of {kept} points drawn (evenly subsampled)")
        } else {
            format!("{drawn} points drawn")
        })
        .weak(),
    );
}

/// The export row: a file name and *Export*, writing the result's feasible points with their
/// margins as `cdpr workspace --out FILE.ply` does (a `.ply` name, with colours) or as a CSV of
/// `x,y,z,margin` (a `.csv` name), atomically ([`crate::workspace_export`]).
fn export_ui(ui: &mut Ui, s: &mut ViewerState) {
    let mut export = false;
    ui.horizontal(|ui| {
        ui.add(
            egui::TextEdit::singleline(&mut s.workspace.export_path)
                .desired_width(170.0)
                .hint_text("workspace.ply"),
        )
        .widget_info(|| egui::WidgetInfo::labeled(egui::Role::TextInput, true, "export file"));
        export = ui
            .button("Export")
            .on_hover_text(
                "the feasible points with their margins: .ply with colours, as cdpr workspace --out FILE.ply, or .csv (x,y,z,margin)",
            )
            .clicked();
    });
    if export {
        let path = std::path::PathBuf::from(s.workspace.export_path.trim());
        match s.workspace.export(&s.robot_file.name, &path) {
            Ok(n) => s.say(
                format!("exported {n} feasible points to {}", path.display()),
                false,
            ),
            Err(e) => s.say(e.to_string(), true),
        }
    }
}

/// The viridis bar of the margin colours, 0 N to `scale` N (also the motion path's legend).
pub fn margin_bar(ui: &mut Ui, scale: f64) {
    ui.horizontal(|ui| {
        ui.label("0 N");
        let (rect, _) = ui.allocate_exact_size(egui::vec2(150.0, 10.0), egui::Sense::hover());
        let steps = 30;
        for i in 0..steps {
            let t = (i as f64 + 0.5) / steps as f64;
            let c = crate::palette::margin_color(t * scale, scale);
            let x0 = rect.min.x + rect.width() * i as f32 / steps as f32;
            let x1 = rect.min.x + rect.width() * (i + 1) as f32 / steps as f32;
            ui.painter().rect_filled(
                egui::Rect::from_min_max(egui::pos2(x0, rect.min.y), egui::pos2(x1, rect.max.y)),
                0.0,
                egui::Color32::from_rgb(c[0], c[1], c[2]),
            );
        }
        ui.label(format!("≥ {scale:.0} N margin"));
    });
}
