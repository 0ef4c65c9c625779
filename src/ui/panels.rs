//! The side panel: one `*_ui` function per section, each editing [`ViewerState::inputs`] (or the
//! robot and scene files) and showing what [`ViewerState::solved`] holds.
//!
//! Sections: status (the verdict, in green or red), robot (built-ins, a TOML path), scene file
//! (save / load), pose (sliders for x, y, z, roll, pitch, yaw; home, undo, redo), load (payload,
//! gravity, force, moment), tensions (method, limits), results (table of length, speed, tension
//! and margin per cable, condition number, a bar chart against the limits), grasp (mass, μ, γ,
//! squeeze; contact forces, least squeeze, holds or slips), workspace (the background computation
//! of the wrench-feasible workspace: resolution, progress and cancel, slice, legend) and tensions
//! along a line (every cable's tension swept along x, y or z through the pose, with the limits
//! and where feasibility is lost). Widgets carry their labels as
//! accessibility names, which is how the kittest tests find them.

use egui::{Color32, RichText, Ui};
use egui_plot::{Bar, BarChart, HLine, Line, LineStyle, Plot, PlotPoints, Span, VLine};

use crate::core::grasp::GraspMethod;
use crate::core::model_file::BUILTIN_ROBOTS;
use crate::core::tension::TensionMethod;
use crate::render::ColorMap;

use super::scene_file::{load_scene, save_scene};
use super::state::{Verdict, ViewerState};
use super::workspace::{JobStatus, SweepView, WorkspaceView, RESOLUTION_RANGE};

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
        Verdict::OutsideLimits(_) | Verdict::OutsideFrame(_) => WARN,
        _ => BAD,
    }
}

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
                    method_ui(ui, s);
                    tension_plot_ui(ui, s);
                    results_ui(ui, s);
                });
            egui::CollapsingHeader::new("Workspace")
                .default_open(false)
                .show(ui, |ui| workspace_ui(ui, s));
            egui::CollapsingHeader::new("Tensions along a line")
                .default_open(false)
                .show(ui, |ui| sweep_ui(ui, s));
            egui::CollapsingHeader::new("Grasp")
                .default_open(false)
                .show(ui, |ui| grasp_ui(ui, s));
            egui::CollapsingHeader::new("Scene file")
                .default_open(false)
                .show(ui, |ui| scene_file_ui(ui, s));
        });
}

/// The status: verdict, condition number, message.
pub fn status_ui(ui: &mut Ui, s: &ViewerState) {
    let v = &s.solved.verdict;
    ui.horizontal_wrapped(|ui| {
        ui.label(
            RichText::new(if v.is_ok() {
                "FEASIBLE"
            } else {
                "NOT FEASIBLE"
            })
            .strong()
            .color(verdict_color(v)),
        );
        if let Some(c) = s.solved.condition_number {
            let text = if c.is_finite() {
                format!("cond(J_inv) {c:.1}")
            } else {
                "cond(J_inv) inf".into()
            };
            ui.label(RichText::new(text).monospace());
        }
    });
    ui.label(RichText::new(v.text()).color(verdict_color(v)));
    if s.solved.scene_stale {
        ui.label(RichText::new("the 3D view shows the last pose that could be drawn").color(BAD));
    }
    if let Some(m) = &s.view.message {
        ui.label(RichText::new(&m.text).color(if m.is_error {
            BAD
        } else {
            ui.visuals().weak_text_color()
        }));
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
    });
    if let Some(src) = chosen {
        let _ = s.open_robot(&src);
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

/// Scene file: path, save, load.
pub fn scene_file_ui(ui: &mut Ui, s: &mut ViewerState) {
    ui.add(egui::TextEdit::singleline(&mut s.view.scene_path).desired_width(230.0));
    ui.horizontal(|ui| {
        if ui.button("Save scene").on_hover_text("Ctrl+S").clicked() {
            save_action(s);
        }
        if ui.button("Load scene").on_hover_text("Ctrl+O").clicked() {
            load_action(s);
        }
    });
}

/// Saves the scene to the path in the field and says how it went.
pub fn save_action(s: &mut ViewerState) {
    let path = std::path::PathBuf::from(s.view.scene_path.trim());
    match save_scene(s, &path) {
        Ok(()) => s.say(format!("saved {}", path.display()), false),
        Err(e) => s.say(e, true),
    }
}

/// Loads the scene from the path in the field; on failure the scene stays and the error shows.
pub fn load_action(s: &mut ViewerState) {
    let path = std::path::PathBuf::from(s.view.scene_path.trim());
    match load_scene(s, &path) {
        Ok(()) => s.say(format!("loaded {}", path.display()), false),
        Err(e) => s.say(e, true),
    }
}

/// Pose sliders and the home / undo / redo buttons.
pub fn pose_ui(ui: &mut Ui, s: &mut ViewerState) {
    let (lo, hi) = s.robot_file.frame_bounds();
    let p = &mut s.inputs.pose;
    for (k, name) in ["x (m)", "y (m)", "z (m)"].iter().enumerate() {
        ui.add(
            egui::Slider::new(&mut p.position[k], lo[k]..=hi[k])
                .text(*name)
                .max_decimals(3)
                .clamping(egui::SliderClamping::Never),
        );
    }
    for (k, name) in ["roll (°)", "pitch (°)", "yaw (°)"].iter().enumerate() {
        ui.add(
            egui::Slider::new(&mut p.rpy_deg[k], -90.0..=90.0)
                .text(*name)
                .max_decimals(2)
                .clamping(egui::SliderClamping::Never),
        );
    }
    ui.horizontal(|ui| {
        if ui.button("Home").on_hover_text("H").clicked() {
            s.reset_home();
        }
        let undo = s.history.undo_len() > 0;
        if ui
            .add_enabled(undo, egui::Button::new("Undo"))
            .on_hover_text("Ctrl+Z")
            .clicked()
        {
            s.undo();
        }
        if ui
            .add_enabled(s.history.redo_len() > 0, egui::Button::new("Redo"))
            .on_hover_text("Ctrl+Y / Ctrl+Shift+Z")
            .clicked()
        {
            s.redo();
        }
    });
}

fn drag3(ui: &mut Ui, label: &str, v: &mut [f64; 3], speed: f64, unit: &str) {
    ui.horizontal(|ui| {
        ui.label(label);
        for (k, axis) in ["x", "y", "z"].iter().enumerate() {
            let r = ui.add(
                egui::DragValue::new(&mut v[k])
                    .speed(speed)
                    .max_decimals(3)
                    .prefix(format!("{axis} ")),
            );
            r.widget_info(|| egui::WidgetInfo {
                label: Some(format!("{label} {axis} ({unit})")),
                ..egui::WidgetInfo::drag_value(true, v[k])
            });
        }
    });
}

/// Payload, gravity, extra force and moment.
pub fn wrench_ui(ui: &mut Ui, s: &mut ViewerState) {
    let w = &mut s.inputs.wrench;
    ui.add(
        egui::Slider::new(&mut w.payload_mass, 0.0..=500.0)
            .text("payload (kg)")
            .clamping(egui::SliderClamping::Never)
            .max_decimals(2),
    );
    if w.payload_mass < 0.0 {
        w.payload_mass = 0.0;
    }
    ui.checkbox(&mut w.gravity, "gravity");
    drag3(ui, "force", &mut w.force, 5.0, "N");
    drag3(ui, "moment", &mut w.moment, 0.5, "N·m");
    let f = s.solved.wrench;
    ui.label(
        RichText::new(format!(
            "total F = ({:.0}, {:.0}, {:.0}) N",
            f.force.x, f.force.y, f.force.z
        ))
        .weak(),
    );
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
    let l = &mut s.inputs.limits;
    ui.checkbox(&mut l.override_model, "same limits for every cable");
    ui.add_enabled_ui(l.override_model, |ui| {
        ui.horizontal(|ui| {
            ui.label("min");
            let r = ui.add(
                egui::DragValue::new(&mut l.min)
                    .speed(1.0)
                    .range(0.0..=1e6)
                    .suffix(" N"),
            );
            r.widget_info(|| egui::WidgetInfo {
                label: Some("t_min (N)".into()),
                ..egui::WidgetInfo::drag_value(true, l.min)
            });
            ui.label("max");
            let r = ui.add(
                egui::DragValue::new(&mut l.max)
                    .speed(5.0)
                    .range(0.0..=1e7)
                    .suffix(" N"),
            );
            r.widget_info(|| egui::WidgetInfo {
                label: Some("t_max (N)".into()),
                ..egui::WidgetInfo::drag_value(true, l.max)
            });
        });
    });
}

/// The bar chart of tensions against their limits.
pub fn tension_plot_ui(ui: &mut Ui, s: &ViewerState) {
    let (Some(sol), Some(scene)) = (&s.solved.solution, &s.solved.scene) else {
        return;
    };
    if s.solved.scene_stale {
        return;
    }
    let map: ColorMap = scene.color_map;
    let robot = &s.robot;
    let bars: Vec<Bar> = sol
        .tensions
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
    let top = sol
        .tensions
        .iter()
        .copied()
        .filter(|t| t.is_finite())
        .fold(0.0, f64::max);
    let mut plot = Plot::new("tension_plot")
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
    plot.show(ui, |p| {
        p.bar_chart(BarChart::new("tension (N)", bars));
        p.hline(HLine::new("t_min", tmin).color(Color32::from_rgb(120, 170, 255)));
        if tmax.is_finite() {
            p.hline(HLine::new("t_max", tmax).color(BAD));
        }
    });
}

/// The results table: length, speed, tension and margin per cable; and the twist for the speeds.
pub fn results_ui(ui: &mut Ui, s: &mut ViewerState) {
    let (Some(cables), Some(sol)) = (&s.solved.cables, &s.solved.solution) else {
        ui.label(RichText::new("no results at this pose").color(BAD));
        return;
    };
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
                let t = sol.tensions.get(i).copied().unwrap_or(f64::NAN);
                let Some(limits) = s.robot.cables.get(i).map(|c| c.limits) else {
                    continue;
                };
                let margin = limits.margin(t);
                let col = if margin < -1e-7 || !t.is_finite() {
                    BAD
                } else {
                    ui.visuals().text_color()
                };
                ui.label(format!("{}", i + 1));
                ui.label(RichText::new(format!("{:.4}", cables.lengths[i])).monospace());
                ui.label(
                    RichText::new(format!(
                        "{:+.4}",
                        s.solved.speeds.get(i).copied().unwrap_or(0.0)
                    ))
                    .monospace(),
                );
                ui.label(RichText::new(format!("{t:.1}")).monospace().color(col));
                ui.label(RichText::new(format!("{margin:.1}")).monospace().color(col));
                ui.end_row();
            }
        });
    ui.label(
        RichText::new(format!(
            "residual |J_inv^T t - w| = {:.2e}   solve {:.2} ms",
            sol.residual, s.solved.solve_ms
        ))
        .weak(),
    );
    egui::CollapsingHeader::new("twist for the speeds")
        .default_open(false)
        .show(ui, |ui| {
            drag3(ui, "v", &mut s.inputs.twist.linear, 0.01, "m/s");
            drag3(ui, "ω", &mut s.inputs.twist.angular, 0.01, "rad/s");
        });
}

/// Grasp inputs and results.
pub fn grasp_ui(ui: &mut Ui, s: &mut ViewerState) {
    if s.robot_file.gripper.is_none() {
        ui.label(RichText::new("this robot has no gripper").weak());
        return;
    }
    let g = &mut s.inputs.grasp;
    ui.checkbox(&mut g.enabled, "solve the grasp");
    ui.add(egui::Slider::new(&mut g.object_mass, 0.0..=20.0).text("object (kg)"));
    ui.add(egui::Slider::new(&mut g.mu, 0.0..=1.5).text("μ"));
    ui.add(egui::Slider::new(&mut g.gamma, 0.0..=0.1).text("γ (m)"));
    ui.add(egui::Slider::new(&mut g.squeeze, 0.0..=500.0).text("squeeze (N)"));
    ui.horizontal(|ui| {
        egui::ComboBox::from_label("grasp method")
            .selected_text(g.method.name())
            .show_ui(ui, |ui| {
                for m in GraspMethod::ALL {
                    ui.selectable_value(&mut g.method, *m, m.name());
                }
            });
    });
    match &s.solved.grasp {
        None => {}
        Some(Err(e)) => {
            ui.label(RichText::new(e).color(BAD));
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
                        ui.label(RichText::new(format!("{v:.2}")).monospace());
                    }
                    ui.end_row();
                }
            });
        }
    }
}

/// The help window's text: shortcuts and mouse.
pub const HELP: &[(&str, &str)] = &[
    (
        "left-drag platform / arrows",
        "move the platform (view plane / one axis)",
    ),
    (
        "left-drag rings",
        "rotate about the platform's x, y, z axes",
    ),
    ("left-drag empty space", "orbit"),
    ("right- or middle-drag", "pan"),
    ("wheel", "zoom towards the cursor"),
    ("F", "fit the robot in view"),
    ("1 2 3 4", "iso, front, top, side view"),
    ("H", "platform to home"),
    ("Ctrl+Z", "undo a pose edit"),
    ("Ctrl+Y, Ctrl+Shift+Z", "redo"),
    ("Ctrl+S / Ctrl+O", "save / load the scene file"),
    ("F1 or ?", "this help"),
    ("F3", "frame-time overlay"),
];

/// The help window.
pub fn help_window(ctx: &egui::Context, open: &mut bool) {
    egui::Window::new("Help")
        .open(open)
        .order(egui::Order::Tooltip)
        .resizable(false)
        .collapsible(false)
        .default_pos([340.0, 60.0])
        .show(ctx, |ui| {
            egui::Grid::new("help").striped(true).show(ui, |ui| {
                for (k, v) in HELP {
                    ui.label(RichText::new(*k).monospace().strong());
                    ui.label(*v);
                    ui.end_row();
                }
            });
        });
}

const AXES: [&str; 3] = ["x", "y", "z"];

fn axis_choice(ui: &mut Ui, label: &str, axis: &mut usize) {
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

/// The workspace toggle: show, resolution, compute / cancel with progress, slice, legend.
pub fn workspace_ui(ui: &mut Ui, s: &mut ViewerState) {
    let was_shown = s.workspace.show;
    ui.checkbox(&mut s.workspace.show, "show workspace");
    if s.workspace.show && !was_shown && s.workspace.result.is_none() && !s.workspace.is_running() {
        WorkspaceView::start(s);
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
            WorkspaceView::start(s);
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
    let stale = WorkspaceView::is_stale(s);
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
        Some((lo, hi)) => ui.label(format!("margin {lo:.0} to {hi:.0} N")),
        None => ui.label(RichText::new("no feasible point").color(BAD)),
    };
    margin_bar(ui, r.margin_scale);
    if stale {
        ui.label(
            RichText::new("stale: the robot, orientation or load changed since; Recompute")
                .color(WARN),
        );
    }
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

/// The viridis bar of the margin colours, 0 N to `scale` N.
fn margin_bar(ui: &mut Ui, scale: f64) {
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
                Color32::from_rgb(c[0], c[1], c[2]),
            );
        }
        ui.label(format!("≥ {scale:.0} N margin"));
    });
}

/// A distinct colour for cable `i` of `n`.
pub fn cable_color(i: usize, n: usize) -> Color32 {
    let h = i as f32 / n.max(1) as f32;
    egui::ecolor::Hsva::new(h, 0.75, 0.95, 1.0).into()
}

/// Every cable's tension along a line through the pose, with limits and lost feasibility.
pub fn sweep_ui(ui: &mut Ui, s: &mut ViewerState) {
    axis_choice(ui, "sweep axis", &mut s.sweep.axis);
    SweepView::update(s);
    let v = &s.sweep;
    if let Some(e) = &v.error {
        ui.label(RichText::new(format!("sweep: {e}")).color(BAD));
        return;
    }
    let axis = v.axis.min(2);
    let n = s.robot.n_cables();
    let step = if v.samples.len() > 1 {
        (v.range.1 - v.range.0) / (v.samples.len() - 1) as f64
    } else {
        0.0
    };
    let tmin = s
        .robot
        .cables
        .iter()
        .map(|c| c.limits.min)
        .fold(f64::INFINITY, f64::min);
    let tmax = s
        .robot
        .cables
        .iter()
        .map(|c| c.limits.max)
        .fold(f64::NEG_INFINITY, f64::max);
    let here = s.inputs.pose.position[axis];
    let feasible = v.samples.iter().filter(|x| x.feasible).count();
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
                    .map(|c| format!("{c:.2}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        })
        .weak(),
    );
    Plot::new("sweep_plot")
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
            if tmin.is_finite() {
                p.hline(
                    HLine::new("", tmin)
                        .color(Color32::from_rgb(120, 170, 255))
                        .style(LineStyle::dashed_dense()),
                );
            }
            if tmax.is_finite() {
                p.hline(
                    HLine::new("", tmax)
                        .color(BAD)
                        .style(LineStyle::dashed_dense()),
                );
            }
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
