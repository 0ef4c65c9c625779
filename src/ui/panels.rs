//! The side panel: one `*_ui` function per section, each editing [`ViewerState::inputs`] (or the
//! robot and scene files) and showing what [`ViewerState::solved`] holds.
//!
//! Sections: status (the verdict, in green or red), robot (built-ins, a TOML path), scene file
//! (save / load), pose (sliders for x, y, z, roll, pitch, yaw; home, undo, redo), load (payload,
//! gravity, force, moment), tensions (method, limits), results (table of length, speed, tension
//! and margin per cable, condition number, a bar chart against the limits), grasp (mass, μ, γ,
//! squeeze; contact forces, least squeeze, holds or slips), and the sections in their own
//! files: workspace ([`super::workspace_panel`]), tensions along a line
//! ([`super::sweep_panel`]) and motion ([`super::motion_panel`]). Panels read what the state holds (the assessment) and edit only the
//! inputs; none of them solves or sweeps. Widgets carry their labels as accessibility names, which
//! is how the kittest tests find them.

use egui::{Color32, RichText, Ui};
use egui_plot::{Bar, BarChart, HLine, Line, Plot, PlotPoints};

use crate::core::grasp::GraspMethod;
use crate::core::limits::{
    MAX_ANGLE_DEG, MAX_ANGULAR_SPEED, MAX_FORCE, MAX_LENGTH, MAX_MASS, MAX_MOMENT, MAX_SPEED,
};
use crate::core::model_file::BUILTIN_ROBOTS;
use crate::core::tension::TensionMethod;
use crate::core::{Stage, Verdict};
use crate::numbers::{fixed, signed};

use super::command::Command;
use super::fields::{drag_field, fmt_value, note_ui, slider_field, Field, Notes};
use super::file_actions::open_dialog;
use super::file_actions::{load_action, save_action};
use super::file_dialog::Purpose;
use super::inputs::PoseInput;
use super::motion_panel::motion_ui;
use super::plot_axes::readable_y;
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
        if ui
            .button("Save scene")
            .on_hover_text(Command::SaveScene.key_text())
            .clicked()
        {
            save_action(s);
        }
        if ui
            .button("Save as…")
            .on_hover_text(Command::SaveSceneAs.key_text())
            .clicked()
        {
            open_dialog(s, Purpose::SaveSceneAs);
        }
        if ui
            .button("Load scene")
            .on_hover_text(Command::LoadScene.key_text())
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
        if ui
            .button("Home")
            .on_hover_text(Command::Home.key_text())
            .clicked()
        {
            s.reset_home();
        }
        let undo = s.history.undo_len() > 0;
        if ui
            .add_enabled(undo, egui::Button::new("Undo"))
            .on_hover_text(Command::Undo.key_text())
            .clicked()
        {
            s.undo();
        }
        if ui
            .add_enabled(s.history.redo_len() > 0, egui::Button::new("Redo"))
            .on_hover_text(Command::Redo.key_text())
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
                super::scene_file::SAG_EXAGGERATION,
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
        ui.label(RichText::new(super::shown::limits_line(s)).weak());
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
    let map = super::shown::bar_colors(s, &limits, tensions);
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
