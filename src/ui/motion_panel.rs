//! The Motion section of the side panel and the timeline under the 3D view.
//!
//! [`motion_ui`] (side panel): the waypoints (add the current pose, select one to edit its name,
//! pose and quintic duration, move it up or down, delete it, put the platform there), the task
//! file (load / save), the profile and its limits, *Compute* with the result's summary, and
//! *Simulate* (controller, EA, damping ratio, payload carried). [`timeline_ui`] (a bottom panel,
//! once a trajectory exists): play / pause, the time slider, the speed factor, what is played
//! (plan or simulation), then the plots against time: every cable's tension with the limits and
//! red bands where samples are infeasible, cable lengths or speeds, and after a simulation the
//! tracking error and one cable's simulated against planned tension; a white cursor follows the
//! time. Both edit only [`super::motion::MotionView`] (and the pose, for *Go to*); the state
//! assesses and builds the scene. The task file's part is in `task_file.rs`, *Simulate* in
//! `simulate.rs`, the timeline in `timeline.rs`.

use egui::{Color32, RichText, Ui};
use egui_plot::{HLine, Line, LineStyle, Plot, PlotPoints, Span, VLine};

use crate::core::tension::TensionMethod;
use crate::core::trajectory::{ProfileKind, Samples, Task};

use super::inputs::PoseInput;
use super::motion::{JobStatus, PlanOutcome, PlanResult, Source, SPEEDS};
use super::state::ViewerState;
use super::style::{BAD, OK, WARN};
use super::sweep_panel::{cable_color, limit_lines, limit_range};
use super::workspace_panel::margin_bar;

mod simulate;
mod task_file;
mod timeline;
use simulate::simulate_ui;
use task_file::task_file_ui;
pub use task_file::{load_task_action, load_task_into, TaskFileError};
use timeline::sim_limit;
pub use timeline::{min_max_thinned, thinned, timeline_ui};

/// The viewer's robot with the panel's payload and limits (what a trajectory is planned for,
/// before the task's own payload and limits).
fn panel_robot(s: &ViewerState) -> crate::core::Result<crate::core::Robot> {
    s.inputs
        .scenario(&s.robot_file)
        .and_then(|sc| sc.robot_with_overrides())
}

/// Most points per plotted line (samples are thinned evenly).
const PLOT_POINTS: usize = 600;

/// Height of each plot, points.
const PLOT_HEIGHT: f32 = 150.0;

/// Colour of the time cursor.
const CURSOR: Color32 = Color32::from_gray(235);

/// A number with a label as its accessibility name.
fn number(
    ui: &mut Ui,
    label: &str,
    value: &mut f64,
    range: std::ops::RangeInclusive<f64>,
    speed: f64,
) -> egui::Response {
    ui.horizontal(|ui| {
        let r = ui.add(
            egui::DragValue::new(value)
                .range(range)
                .speed(speed)
                .max_decimals(4)
                .custom_formatter(super::fields::shown_value),
        );
        let v = *value;
        r.widget_info(|| egui::WidgetInfo {
            label: Some(label.to_owned()),
            ..egui::WidgetInfo::drag_value(true, v)
        });
        ui.label(label);
        r
    })
    .inner
}

/// The platform's linear speed and acceleration bounds (trapezoid, s-curve, time-optimal).
fn speed_and_accel(ui: &mut Ui, t: &mut Task) {
    optional(
        ui,
        "max speed (m/s)",
        &mut t.max_speed,
        1.0,
        1e-3..=100.0,
        0.01,
    );
    optional(
        ui,
        "max accel (m/s²)",
        &mut t.max_accel,
        2.0,
        1e-3..=1e3,
        0.05,
    );
}

/// An optional setting: a checkbox, and the number when it is on (`default` when turned on).
fn optional(
    ui: &mut Ui,
    label: &str,
    value: &mut Option<f64>,
    default: f64,
    range: std::ops::RangeInclusive<f64>,
    speed: f64,
) {
    ui.horizontal(|ui| {
        let mut on = value.is_some();
        let r = ui.checkbox(&mut on, "");
        r.widget_info(|| {
            egui::WidgetInfo::selected(egui::Role::CheckBox, true, on, format!("set {label}"))
        });
        if r.changed() {
            *value = on.then_some(default);
        }
        match value {
            Some(v) => {
                number(ui, label, v, range, speed);
            }
            None => {
                ui.label(RichText::new(format!("{label}: none")).weak());
            }
        }
    });
}

/// The Motion section: waypoints, task file, profile and limits, Compute, Simulate.
pub fn motion_ui(ui: &mut Ui, s: &mut ViewerState) {
    waypoints_ui(ui, s);
    ui.separator();
    task_file_ui(ui, s);
    ui.separator();
    settings_ui(ui, s);
    ui.separator();
    compute_ui(ui, s);
    ui.separator();
    simulate_ui(ui, s);
}

fn via_text(k: usize, v: &crate::core::trajectory::Via) -> String {
    let [x, y, z] = v.position.map(|c| crate::numbers::fixed(c, 2));
    format!(
        "{} {}  ({x}, {y}, {z}) m, yaw {}°{}",
        k + 1,
        v.name.as_deref().unwrap_or(""),
        crate::numbers::fixed(v.rpy[2], 0),
        if v.stop == Some(false) {
            ", through"
        } else {
            ""
        }
    )
}

fn waypoints_ui(ui: &mut Ui, s: &mut ViewerState) {
    let m = &mut s.motion;
    if m.task.vias.is_empty() {
        ui.label(RichText::new("no waypoints: add the current pose, or load a task").weak());
    }
    for k in 0..m.task.vias.len() {
        let selected = m.selected == Some(k);
        if ui
            .selectable_label(selected, via_text(k, &m.task.vias[k]))
            .clicked()
        {
            m.selected = if selected { None } else { Some(k) };
        }
    }
    ui.horizontal_wrapped(|ui| {
        if ui
            .button("Add current pose")
            .on_hover_text("a waypoint at the panel's pose, after the selected one")
            .clicked()
        {
            let pose = s.inputs.pose;
            s.motion.add_via(&pose);
        }
        let m = &mut s.motion;
        let some = m.selected.is_some();
        if ui.add_enabled(some, egui::Button::new("Up")).clicked() {
            m.move_selected(-1);
        }
        if ui.add_enabled(some, egui::Button::new("Down")).clicked() {
            m.move_selected(1);
        }
        if ui.add_enabled(some, egui::Button::new("Delete")).clicked() {
            m.delete_selected();
        }
    });
    let Some(k) = s.motion.selected.filter(|k| *k < s.motion.task.vias.len()) else {
        return;
    };
    let pose = s.inputs.pose;
    let mut go_to = None;
    let quintic = s.motion.task.profile_kind().ok() == Some(ProfileKind::Quintic);
    let interior = k > 0 && k + 1 < s.motion.task.vias.len();
    let v = &mut s.motion.task.vias[k];
    ui.group(|ui| {
        ui.horizontal(|ui| {
            let label = ui.label(format!("waypoint {} name", k + 1));
            let mut name = v.name.clone().unwrap_or_default();
            if ui
                .add(egui::TextEdit::singleline(&mut name).desired_width(120.0))
                .labelled_by(label.id)
                .changed()
            {
                v.name = (!name.is_empty()).then_some(name);
            }
        });
        for (i, axis) in ["x", "y", "z"].iter().enumerate() {
            number(
                ui,
                &format!("waypoint {axis} (m)"),
                &mut v.position[i],
                -1e4..=1e4,
                0.01,
            );
        }
        for (i, axis) in ["roll", "pitch", "yaw"].iter().enumerate() {
            number(
                ui,
                &format!("waypoint {axis} (°)"),
                &mut v.rpy[i],
                -180.0..=180.0,
                0.5,
            );
        }
        if quintic && k > 0 {
            optional(
                ui,
                "segment duration (s)",
                &mut v.duration,
                2.0,
                0.01..=3600.0,
                0.05,
            );
        }
        if interior {
            let mut through = v.stop == Some(false);
            if ui
                .checkbox(&mut through, "pass through without stopping")
                .on_hover_text(
                    "stop = false: the corner is cut by a smooth curve (time-optimal or quintic)",
                )
                .changed()
            {
                v.stop = through.then_some(false);
                v.blend = None;
            }
            if through {
                optional(
                    ui,
                    "blend (m; off: widest)",
                    &mut v.blend,
                    0.2,
                    0.01..=100.0,
                    0.01,
                );
            }
        }
        ui.horizontal(|ui| {
            if ui
                .button("Set to current pose")
                .on_hover_text("this waypoint takes the panel's pose")
                .clicked()
            {
                v.position = pose.position;
                v.rpy = pose.rpy_deg;
            }
            if ui
                .button("Go to")
                .on_hover_text("the panel's pose takes this waypoint")
                .clicked()
            {
                go_to = Some(PoseInput {
                    position: v.position,
                    rpy_deg: v.rpy,
                });
            }
        });
    });
    if let Some(p) = go_to {
        s.inputs.pose = p;
    }
}

/// Starts computing the trajectory for the viewer's robot with the panel's limits and payload.
pub fn compute_action(s: &mut ViewerState) {
    match panel_robot(s) {
        Ok(robot) => s.motion.start_plan(&robot),
        Err(e) => s.motion.plan_status = JobStatus::Failed(e.into()),
    }
}

fn settings_ui(ui: &mut Ui, s: &mut ViewerState) {
    let payload = s.inputs.wrench.payload_mass;
    let t = &mut s.motion.task;
    let kind = t.profile_kind().unwrap_or(ProfileKind::Quintic);
    ui.horizontal(|ui| {
        egui::ComboBox::from_label("profile")
            .selected_text(kind.name())
            .show_ui(ui, |ui| {
                for p in ProfileKind::ALL {
                    if ui.selectable_label(p == kind, p.name()).clicked() {
                        t.profile = Some(p.name().to_owned());
                    }
                }
            });
    });
    let kind = t.profile_kind().unwrap_or(ProfileKind::Quintic);
    match kind {
        ProfileKind::Quintic => {
            let mut d = t.duration.unwrap_or(2.0);
            number(ui, "duration per segment (s)", &mut d, 0.01..=3600.0, 0.05);
            t.duration = Some(d);
        }
        ProfileKind::Trapezoid | ProfileKind::SCurve => {
            let jerk = kind == ProfileKind::SCurve;
            speed_and_accel(ui, t);
            if jerk {
                optional(
                    ui,
                    "max jerk (m/s³)",
                    &mut t.max_jerk,
                    10.0,
                    1e-3..=1e5,
                    0.5,
                );
            }
            optional(
                ui,
                "max angular speed (°/s)",
                &mut t.max_angular_speed,
                30.0,
                1e-3..=1e4,
                0.5,
            );
            optional(
                ui,
                "max angular accel (°/s²)",
                &mut t.max_angular_accel,
                60.0,
                1e-3..=1e5,
                1.0,
            );
            if jerk {
                optional(
                    ui,
                    "max angular jerk (°/s³)",
                    &mut t.max_angular_jerk,
                    300.0,
                    1e-3..=1e6,
                    5.0,
                );
            }
        }
        ProfileKind::TimeOptimal => {
            let mut grid = t.grid.unwrap_or(1000) as f64;
            number(
                ui,
                "grid intervals per segment",
                &mut grid,
                10.0..=20000.0,
                10.0,
            );
            t.grid = Some(grid.round() as usize);
            speed_and_accel(ui, t);
        }
    }
    optional(
        ui,
        "winch speed max (m/s)",
        &mut t.cable_speed_max,
        2.0,
        1e-3..=100.0,
        0.01,
    );
    optional(
        ui,
        "winch accel max (m/s²)",
        &mut t.cable_accel_max,
        5.0,
        1e-3..=1e3,
        0.05,
    );
    optional(
        ui,
        "task payload (kg)",
        &mut t.payload,
        payload,
        0.0..=1e6,
        1.0,
    );
    optional(
        ui,
        "task t_min (N)",
        &mut t.tension_min,
        10.0,
        0.0..=1e9,
        1.0,
    );
    optional(
        ui,
        "task t_max (N)",
        &mut t.tension_max,
        3000.0,
        0.0..=1e9,
        10.0,
    );
    let method: TensionMethod = t
        .method
        .as_deref()
        .and_then(|m| m.parse().ok())
        .unwrap_or(TensionMethod::DEFAULT);
    ui.horizontal(|ui| {
        egui::ComboBox::from_label("sample method")
            .selected_text(method.name())
            .show_ui(ui, |ui| {
                for m in TensionMethod::ALL {
                    if ui.selectable_label(*m == method, m.name()).clicked() {
                        t.method = Some(m.name().to_owned());
                    }
                }
            });
    });
    let mut dt = t.dt.unwrap_or(1e-3);
    number(ui, "sample step (s)", &mut dt, 1e-4..=1.0, 1e-4);
    t.dt = Some(dt);
    let mut verify = t.verify_simulation == Some(true);
    ui.checkbox(&mut verify, "verify by simulation")
        .on_hover_text(
            "simulate the plan on the robot's elastic cables (lengths control, the winch limits) \
             and re-plan tighter until no cable goes slack and it tracks within the tolerance \
             (`cdpr trajectory --verify-simulation`)",
        );
    t.verify_simulation = verify.then_some(true);
    if verify {
        let mut mm = t.max_tracking_error.unwrap_or(1e-3) * 1e3;
        number(ui, "max tracking error (mm)", &mut mm, 1e-3..=1e3, 0.01);
        t.max_tracking_error = Some(mm * 1e-3);
    } else {
        t.max_tracking_error = None;
        t.cable_jerk_max = None;
        t.tension_rate_max = None;
    }
}

fn status_line(ui: &mut Ui, what: &str, status: &JobStatus) {
    match status {
        JobStatus::Running { .. } => {
            ui.horizontal(|ui| {
                ui.spinner();
                ui.label(format!("{what}…"));
            });
        }
        JobStatus::Cancelled => {
            ui.label(RichText::new(format!("{what}: cancelled")).color(WARN));
        }
        JobStatus::Failed(e) => {
            ui.label(RichText::new(format!("{what}: {e}")).color(BAD));
        }
        JobStatus::Idle | JobStatus::Done => {}
    }
}

fn compute_ui(ui: &mut Ui, s: &mut ViewerState) {
    let running = s.motion.plan_running();
    ui.horizontal(|ui| {
        let label = if s.motion.plan.is_some() {
            "Recompute"
        } else {
            "Compute"
        };
        if ui
            .add_enabled(!running, egui::Button::new(label))
            .on_hover_text("plan and sample the trajectory in the background")
            .clicked()
        {
            compute_action(s);
        }
        if ui
            .add_enabled(running, egui::Button::new("Cancel"))
            .clicked()
        {
            s.motion.cancel_plan();
        }
        ui.checkbox(&mut s.motion.show_path, "show path");
    });
    let room = !s.inputs.room.is_empty();
    ui.horizontal(|ui| {
        let busy = s.motion.route_running();
        if ui
            .add_enabled(
                room && !busy && s.motion.task.vias.len() >= 2,
                egui::Button::new("Plan around obstacles"),
            )
            .on_hover_text(if room {
                "find a collision-free route through the waypoints (the room's obstacles, the tension limits), then compute its trajectory"
            } else {
                "no obstacles: open the viewer with --obstacles FILE.toml or a task with [[obstacle]]"
            })
            .clicked()
        {
            match panel_robot(s) {
                Ok(robot) => s.motion.start_route(&robot, &s.inputs.room),
                Err(e) => s.motion.route_status = JobStatus::Failed(e.into()),
            }
        }
        if room {
            ui.label(
                RichText::new(format!(
                    "{} obstacles, clearance {} m",
                    s.inputs.room.obstacles.len(),
                    s.inputs.room.clearance
                ))
                .weak(),
            );
        }
    });
    status_line(ui, "planning around the obstacles", &s.motion.route_status);
    if std::mem::take(&mut s.motion.route_ready) {
        compute_action(s);
    }
    status_line(ui, "computing the trajectory", &s.motion.plan_status);
    let stale = panel_robot(s).map_or(true, |r| s.motion.plan_is_stale(&r));
    let Some(PlanResult { outcome, .. }) = &s.motion.plan else {
        ui.label(RichText::new("no trajectory yet").weak());
        return;
    };
    match outcome {
        PlanOutcome::Untimed(reason) => {
            ui.label(RichText::new(format!("no feasible timing: {reason}")).color(BAD));
        }
        PlanOutcome::Timed {
            trajectory,
            report,
            summary,
            samples,
            margin_scale,
            check,
            ..
        } => {
            use crate::core::PlannedMotion;
            ui.label(format!(
                "{:.3} s, {} segments, {} samples",
                trajectory.duration(),
                trajectory.segment_durations().len(),
                samples.len()
            ));
            match (&summary.first_infeasible, check) {
                (Some((_, why)), _) => {
                    ui.label(RichText::new(format!("NOT feasible {why}")).color(BAD))
                }
                (None, Some(c)) if !c.passed => ui.label(
                    RichText::new("feasible at every sample, but NOT executable (below)")
                        .color(BAD),
                ),
                (None, _) => ui.label(RichText::new("feasible at every sample").color(OK)),
            };
            if let Some(c) = check {
                check_ui(ui, c);
            }
            let peak = summary
                .peak_tensions
                .iter()
                .copied()
                .fold(f64::NEG_INFINITY, f64::max);
            ui.label(format!(
                "peak tension {peak:.1} N, least margin {:.1} N",
                summary.min_margin
            ));
            if let Some(r) = report {
                ui.label(
                    RichText::new(format!(
                        "time-optimal: grid {}, margin {:.2e}, {} rounds{}{}",
                        r.grid,
                        r.margin,
                        r.rounds,
                        if r.verified {
                            ", verified"
                        } else {
                            ", NOT verified"
                        },
                        if r.capped {
                            ", a numerical cap decided"
                        } else {
                            ""
                        }
                    ))
                    .weak(),
                );
            }
            ui.label(RichText::new("path colour: least margin").weak());
            margin_bar(ui, *margin_scale);
            ui.label(
                RichText::new("red, thick: infeasible samples")
                    .color(BAD)
                    .small(),
            );
        }
    }
    if stale {
        ui.label(
            RichText::new("stale: the robot, waypoints or settings changed since; Recompute")
                .color(WARN),
        );
    }
}

/// The simulation check of a verified plan: the rigid optimum and the executable plan side by
/// side, and the verdict with its figures.
fn check_ui(ui: &mut Ui, c: &crate::core::executable::SimulationCheck) {
    ui.label(format!(
        "rigid optimum {:.3} s · executable {:.3} s ({:.3}×, smoothing {:.0} ms)",
        c.rigid_duration,
        c.duration,
        c.duration / c.rigid_duration,
        c.smoothing * 1e3
    ));
    if c.passed {
        ui.label(
            RichText::new(format!(
                "simulation check passed in {} round{}: tracking {}, tensions {:.0} … {:.0} N, no slack",
                c.rounds,
                if c.rounds == 1 { "" } else { "s" },
                crate::core::report::small_distance(c.max_position_error),
                c.min_tension,
                c.max_tension
            ))
            .color(OK),
        );
    } else {
        ui.label(
            RichText::new(format!(
                "simulation check NOT passed after {} rounds: {}",
                c.rounds,
                c.failure.as_deref().unwrap_or("")
            ))
            .color(BAD),
        );
    }
    ui.label(
        RichText::new(format!(
            "EA {:.2e} N, damping {}, winch commands ≤ {:.2} m/s, {:.2} m/s²",
            c.stiffness, c.damping_ratio, c.max_winch_speed, c.max_winch_accel
        ))
        .weak(),
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A one-sample spike in a long series is drawn at its height (each run of the series by its
    /// least and greatest points), the first and last points are kept, and the points stay few.
    #[test]
    fn thinning_keeps_every_runs_extremes() {
        let n = 7051;
        let y = |k: usize| match k {
            4321 => 3964.0,
            4322 => -50.0,
            _ => 500.0 + (k as f64 * 0.01).sin(),
        };
        let pts = min_max_thinned(n, |k| (k as f64 * 5e-4, y(k)));
        assert!(pts.len() <= 2 * PLOT_POINTS + 2, "{}", pts.len());
        assert!(pts.contains(&[4321.0 * 5e-4, 3964.0]));
        assert!(pts.contains(&[4322.0 * 5e-4, -50.0]));
        assert_eq!(pts[0], [0.0, y(0)]);
        assert_eq!(
            *pts.last().expect("points"),
            [(n - 1) as f64 * 5e-4, y(n - 1)]
        );
        assert!(pts.windows(2).all(|w| w[0][0] <= w[1][0]), "in time order");
        // Short series are drawn whole; non-finite points are left out.
        let short = min_max_thinned(5, |k| (k as f64, if k == 2 { f64::NAN } else { 1.0 }));
        assert_eq!(short.len(), 4);
    }
}
