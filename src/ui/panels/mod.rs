//! The side panel: one `*_ui` function per section, each editing [`ViewerState::inputs`] (or the
//! robot and scene files) and showing what [`ViewerState::assessment`] holds.
//!
//! Sections: status (the verdict, in green or red), robot (built-ins, a TOML path), scene file
//! (save / load), pose (sliders for x, y, z, roll, pitch, yaw; home, undo, redo), load (payload,
//! gravity, force, moment), tensions (method, limits), results (table of length, speed, tension
//! and margin per cable, condition number, a bar chart against the limits), grasp (mass, μ, γ,
//! squeeze; contact forces, least squeeze, holds or slips), and the sections in their own
//! files: tensions (`tensions.rs`), workspace ([`super::workspace_panel`]), tensions along a line
//! ([`super::sweep_panel`]) and motion ([`super::motion_panel`]). Panels read what the state holds (the assessment) and edit only the
//! inputs; none of them solves or sweeps. Widgets carry their labels as accessibility names, which
//! is how the kittest tests find them.

use egui::{RichText, Ui};

use crate::core::grasp::GraspMethod;
use crate::core::limits::{MAX_ANGLE_DEG, MAX_FORCE, MAX_LENGTH, MAX_MASS, MAX_MOMENT};
use crate::core::model_file::BUILTIN_ROBOTS;
use crate::core::{Stage, Verdict};
use crate::numbers::fixed;

mod tensions;
pub use tensions::{bounded_max_start, limits_fields_ui, method_ui, results_ui, tension_plot_ui};

use super::command::Command;
use super::fields::{drag_field, note_ui, slider_field, Field, Notes};
use super::file_actions::open_dialog;
use super::file_actions::{load_action, save_action};
use super::file_dialog::Purpose;
use super::inputs::PoseInput;
use super::motion_panel::motion_ui;
use super::session::Action;
use super::state::ViewerState;
pub use super::style::{verdict_color, BAD, OK, WARN};
use super::sweep_panel::sweep_ui;
use super::workspace_panel::workspace_ui;

/// The whole side panel, in a scroll area.
pub fn side_panel_ui(ui: &mut Ui, s: &mut ViewerState) {
    status_ui(ui, s);
    ui.separator();
    egui::ScrollArea::vertical()
        .auto_shrink([false, false])
        .show(ui, |ui| {
            egui::CollapsingHeader::new("Robot")
                .default_open(true)
                .show(ui, |ui| robot_ui(ui, s));
            egui::CollapsingHeader::new("Pose")
                .default_open(true)
                .show(ui, |ui| pose_ui(ui, s));
            egui::CollapsingHeader::new("Load")
                .default_open(true)
                .show(ui, |ui| wrench_ui(ui, s));
            egui::CollapsingHeader::new("Tensions")
                .default_open(true)
                .show(ui, |ui| {
                    if let Some(series) = super::shown::series_line(s) {
                        ui.label(RichText::new(format!("showing the {series}")).color(WARN));
                    }
                    method_ui(ui, s);
                    tension_plot_ui(ui, s);
                    results_ui(ui, s);
                });
            egui::CollapsingHeader::new("Workspace")
                .default_open(false)
                .show(ui, |ui| workspace_ui(ui, s));
            // The state sweeps only while this section is open.
            s.sweep.open = egui::CollapsingHeader::new("Tensions along a line")
                .default_open(false)
                .show(ui, |ui| sweep_ui(ui, s))
                .body_returned
                .is_some();
            let open = std::mem::take(&mut s.motion.open_section);
            let motion = egui::CollapsingHeader::new("Motion")
                .default_open(false)
                .open(open.then_some(true))
                .show(ui, |ui| motion_ui(ui, s));
            if open {
                motion.header_response.scroll_to_me(Some(egui::Align::Min));
            }
            egui::CollapsingHeader::new("Grasp")
                .default_open(false)
                .show(ui, |ui| grasp_ui(ui, s));
            egui::CollapsingHeader::new("Scene file")
                .default_open(false)
                .show(ui, |ui| scene_file_ui(ui, s));
        });
}

/// Lines of the status area: verdict and cond(J_inv), what is the matter, what to do, the
/// last message.
pub const STATUS_LINES: usize = 4;

/// One line of the status area: cut to the width, the whole text in its tooltip.
fn status_line(ui: &mut Ui, text: RichText, full: &str) {
    let r = ui.add(egui::Label::new(text).truncate());
    if !full.is_empty() {
        r.on_hover_text(full);
    }
}

/// The status area, always [`STATUS_LINES`] lines high so that nothing below it moves when the
/// verdict changes: the verdict and cond(J_inv); what is the matter; what to do about it (or that
/// the 3D view is stale); the last message. A line too long for the panel is cut, and its whole
/// text is in its tooltip.
pub fn status_ui(ui: &mut Ui, s: &ViewerState) {
    let v = &s.assessment.verdict;
    let line = ui.text_style_height(&egui::TextStyle::Body) + ui.spacing().item_spacing.y;
    let size = egui::vec2(ui.available_width(), line * STATUS_LINES as f32);
    let (rect, _) = ui.allocate_exact_size(size, egui::Sense::hover());
    let mut ui = ui.new_child(
        egui::UiBuilder::new()
            .max_rect(rect)
            .layout(egui::Layout::top_down(egui::Align::Min)),
    );
    ui.set_clip_rect(rect.intersect(ui.clip_rect()));
    let ui = &mut ui;
    ui.horizontal(|ui| {
        ui.label(
            RichText::new(if v.is_ok() {
                "FEASIBLE"
            } else {
                "NOT FEASIBLE"
            })
            .strong()
            .color(verdict_color(v)),
        );
        if let Some(c) = s.assessment.condition_number() {
            let text = if c.is_finite() {
                format!("cond(J_inv) {c:.1}")
            } else {
                "cond(J_inv) inf".into()
            };
            ui.label(RichText::new(text).monospace());
        }
    });
    let text = v.text();
    status_line(ui, RichText::new(&text).color(verdict_color(v)), &text);
    let said = s.assessment.advice();
    let weak = ui.visuals().weak_text_color();
    let (advice, col) = if s.scene_stale {
        let shown = "the 3D view shows the last pose that could be drawn";
        (
            format!("{shown}{}{said}", if said.is_empty() { "" } else { "; " }),
            BAD,
        )
    } else if v.is_ok() {
        (String::new(), weak)
    } else {
        (said.to_owned(), weak)
    };
    status_line(ui, RichText::new(&advice).color(col), &advice);
    match &s.view.message {
        Some(m) => status_line(
            ui,
            RichText::new(&m.text).color(if m.is_error {
                BAD
            } else {
                ui.visuals().weak_text_color()
            }),
            &m.text,
        ),
        None => status_line(ui, RichText::new(""), ""),
    }
}

/// Robot choice: built-ins and a TOML path.
pub fn robot_ui(ui: &mut Ui, s: &mut ViewerState) {
    let mut chosen: Option<String> = None;
    ui.horizontal(|ui| {
        egui::ComboBox::from_label("robot")
            .selected_text(s.robot_file.name.clone())
            .show_ui(ui, |ui| {
                for (name, _) in BUILTIN_ROBOTS {
                    if ui
                        .selectable_label(s.robot_file.name == *name, *name)
                        .clicked()
                    {
                        chosen = Some((*name).to_owned());
                    }
                }
            });
    });
    ui.horizontal(|ui| {
        let field = ui.add(
            egui::TextEdit::singleline(&mut s.view.robot_path)
                .hint_text("robot.toml")
                .desired_width(170.0),
        );
        let enter = field.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
        if ui.button("Open").clicked() || enter {
            chosen = Some(s.view.robot_path.clone());
        }
        if ui
            .button("Browse…")
            .on_hover_text("choose a robot TOML file")
            .clicked()
        {
            open_dialog(s, Purpose::OpenRobot);
        }
    });
    if let Some(src) = chosen {
        s.request(Action::OpenRobot(src));
    }
    let r = &s.robot_file;
    ui.label(
        RichText::new(format!(
            "{} cables, platform {:.1} kg{}",
            r.n_cables(),
            r.platform.mass,
            if r.gripper.is_some() { ", gripper" } else { "" }
        ))
        .weak(),
    );
}

/// Scene file: path, save, save as, load, open with a dialog, and the recent files.
pub fn scene_file_ui(ui: &mut Ui, s: &mut ViewerState) {
    let r = ui.add(egui::TextEdit::singleline(&mut s.view.scene_path).desired_width(230.0));
    r.widget_info(|| egui::WidgetInfo::labeled(egui::Role::TextInput, true, "scene file"));
    ui.horizontal(|ui| {
        if Command::SaveScene
            .tooltip(ui.button("Save scene"))
            .clicked()
        {
            save_action(s);
        }
        if Command::SaveSceneAs
            .tooltip(ui.button("Save as…"))
            .clicked()
        {
            open_dialog(s, Purpose::SaveSceneAs);
        }
        if Command::LoadScene
            .tooltip(ui.button("Load scene"))
            .clicked()
        {
            load_action(s);
        }
        if ui
            .button("Open…")
            .on_hover_text("choose a scene file")
            .clicked()
        {
            open_dialog(s, Purpose::OpenScene);
        }
    });
    if !s.session.recent.is_empty() {
        ui.label(RichText::new("recent").weak());
        let mut chosen = None;
        for p in &s.session.recent {
            let name = p.file_name().map_or_else(
                || p.display().to_string(),
                |n| n.to_string_lossy().into_owned(),
            );
            if ui
                .add(egui::Button::new(name).small())
                .on_hover_text(p.display().to_string())
                .clicked()
            {
                chosen = Some(p.clone());
            }
        }
        if let Some(p) = chosen {
            s.request(Action::LoadScene(p));
        }
    }
}

/// Pose sliders and the home / undo / redo buttons.
pub fn pose_ui(ui: &mut Ui, s: &mut ViewerState) {
    if s.motion.showing() {
        ui.label(RichText::new("the pose you edit; the view shows the motion").weak());
    }
    let (lo, hi) = s.robot_file.frame_bounds();
    let (blo, bhi) = s.position_bounds();
    let notes = &mut s.view.notes;
    let p = &mut s.inputs.pose;
    for (k, name) in ["x (m)", "y (m)", "z (m)"].iter().enumerate() {
        // Typed values may leave the slider's range (the frame) up to the box around it.
        let valid = f64::from(blo[k])..=f64::from(bhi[k]);
        let field = Field::new(name, "m", valid);
        slider_field(ui, notes, &mut p.position[k], &field, lo[k]..=hi[k], 3);
    }
    for (k, name) in ["roll (°)", "pitch (°)", "yaw (°)"].iter().enumerate() {
        let field = Field::new(name, "°", -MAX_ANGLE_DEG..=MAX_ANGLE_DEG);
        slider_field(ui, notes, &mut p.rpy_deg[k], &field, -90.0..=90.0, 2);
    }
    // The fields keep the pose finite and in the box around the frame; this is the safety net
    // for a pose set any other way.
    let home = PoseInput::home(&s.robot_file);
    let (lo, hi) = s.position_bounds();
    let (clamped, replaced) = s.inputs.pose.clamped(&home, lo, hi);
    s.inputs.pose = clamped;
    if replaced {
        s.say("a pose value was not a finite number; it was reset", true);
    }
    ui.horizontal(|ui| {
        if Command::Home.tooltip(ui.button("Home")).clicked() {
            s.reset_home();
        }
        let undo = s.history.undo_len() > 0;
        if Command::Undo
            .tooltip(ui.add_enabled(undo, egui::Button::new("Undo")))
            .clicked()
        {
            s.undo();
        }
        if Command::Redo
            .tooltip(ui.add_enabled(s.history.redo_len() > 0, egui::Button::new("Redo")))
            .clicked()
        {
            s.redo();
        }
    });
}

/// Three drag values `{label} x ({unit})` etc. in a row, valid within ±`max`, and their messages.
fn drag3(
    ui: &mut Ui,
    notes: &mut Notes,
    label: &str,
    v: &mut [f64; 3],
    speed: f64,
    unit: &str,
    max: f64,
) {
    let names = ["x", "y", "z"].map(|axis| format!("{label} {axis} ({unit})"));
    ui.horizontal(|ui| {
        ui.label(label);
        for (k, axis) in ["x", "y", "z"].iter().enumerate() {
            let field = Field::new(&names[k], unit, -max..=max);
            drag_field(ui, notes, &mut v[k], &field, &format!("{axis} "), speed);
        }
    });
    for n in &names {
        note_ui(ui, notes, n);
    }
}

/// Payload, gravity, extra force and moment.
pub fn wrench_ui(ui: &mut Ui, s: &mut ViewerState) {
    let notes = &mut s.view.notes;
    let w = &mut s.inputs.wrench;
    let field = Field::new("payload (kg)", "kg", 0.0..=MAX_MASS);
    slider_field(ui, notes, &mut w.payload_mass, &field, 0.0..=500.0, 2);
    ui.checkbox(&mut w.gravity, "gravity");
    drag3(ui, notes, "force", &mut w.force, 5.0, "N", MAX_FORCE);
    drag3(ui, notes, "moment", &mut w.moment, 0.5, "N·m", MAX_MOMENT);
    ui.checkbox(&mut s.view.show_load, "show load arrows")
        .on_hover_text(
            "force (yellow) and weight (violet) arrows, moment as a curved arrow (blue)",
        );
    let f = s.assessment.wrench;
    let n = |v: f64| fixed(v, 0);
    let text = match &s.assessment.verdict {
        Verdict::Failed {
            stage: Stage::Payload | Stage::Limits,
            ..
        } => "total F: not computed (see the status above)".to_owned(),
        _ => format!(
            "total F = ({}, {}, {}) N",
            n(f.force.x),
            n(f.force.y),
            n(f.force.z)
        ),
    };
    ui.label(RichText::new(text).weak());
}

/// Grasp inputs and results.
pub fn grasp_ui(ui: &mut Ui, s: &mut ViewerState) {
    if s.robot_file.gripper.is_none() {
        ui.label(RichText::new("this robot has no gripper").weak());
        return;
    }
    let notes = &mut s.view.notes;
    let g = &mut s.inputs.grasp;
    ui.checkbox(&mut g.enabled, "solve the grasp");
    // The sliders span the usual values; any typed value in the physical range is taken (the
    // robot file's γ of 1.0 included).
    let f = Field::new("object (kg)", "kg", 0.0..=MAX_MASS);
    slider_field(ui, notes, &mut g.object_mass, &f, 0.0..=20.0, 3);
    let f = Field::new("μ", "", 0.0..=1e3);
    slider_field(ui, notes, &mut g.mu, &f, 0.0..=1.5, 3);
    let f = Field::new("γ (m)", "m", 0.0..=MAX_LENGTH);
    slider_field(ui, notes, &mut g.gamma, &f, 0.0..=2.0, 3);
    let f = Field::new("squeeze (N)", "N", 0.0..=MAX_FORCE);
    slider_field(ui, notes, &mut g.squeeze, &f, 0.0..=500.0, 1);
    ui.horizontal(|ui| {
        egui::ComboBox::from_label("grasp method")
            .selected_text(g.method.name())
            .show_ui(ui, |ui| {
                for m in GraspMethod::ALL {
                    ui.selectable_value(&mut g.method, *m, m.name());
                }
            });
    });
    match &s.assessment.grasp {
        None => {}
        Some(Err(e)) => {
            ui.label(RichText::new(e.to_string()).color(BAD));
        }
        Some(Ok(sol)) => {
            let (word, col) = if sol.holds {
                ("HOLDS", OK)
            } else {
                ("SLIPS", BAD)
            };
            ui.label(RichText::new(word).strong().color(col));
            ui.label(match sol.min_squeeze {
                Some(m) => format!("least squeeze {m:.1} N per finger"),
                None => "no squeeze holds the object (friction too low)".into(),
            });
            ui.label(RichText::new(sol.status.to_string()).weak());
            egui::Grid::new("contacts").striped(true).show(ui, |ui| {
                for h in ["contact", "f1", "f2", "f3 (normal)", "f4 N·m"] {
                    ui.label(RichText::new(h).strong());
                }
                ui.end_row();
                for (i, f) in sol.contact_forces.iter().enumerate() {
                    ui.label(format!("{}", i + 1));
                    for v in f {
                        ui.label(RichText::new(fixed(*v, 2)).monospace());
                    }
                    ui.end_row();
                }
            });
        }
    }
}
