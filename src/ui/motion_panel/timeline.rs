//! The timeline under the 3D view ([`timeline_ui`], once a trajectory exists): play / pause,
//! the time slider, the speed factor, what is played (plan or simulation), then the plots
//! against time: every cable's tension with the limits and red bands where samples are
//! infeasible, cable lengths or speeds, and after a simulation the tracking error and one
//! cable's simulated against planned tension; a white cursor follows the time. Each plot draws
//! every pixel run's least and greatest sample ([`min_max_thinned`]), so no peak is lost.

use super::*;
/// Cable `i`'s greatest tension in `limits`, N (unbounded when unknown).
pub(super) fn sim_limit(limits: &[f64], i: usize) -> f64 {
    limits.get(i).copied().unwrap_or(f64::INFINITY)
}

/// Thins `n` points `(x(k), y(k))` to at most 2 × `PLOT_POINTS` (600): the series cut into
/// `PLOT_POINTS` runs, each drawn by its least and its greatest point in time order (so a
/// one-sample spike is drawn at its height, whatever the zoom), the first and the last point
/// kept; leaves out non-finite values.
pub fn thinned(n: usize, xy: impl Fn(usize) -> (f64, f64)) -> PlotPoints<'static> {
    PlotPoints::from(min_max_thinned(n, xy))
}

/// The points of [`thinned`].
pub fn min_max_thinned(n: usize, xy: impl Fn(usize) -> (f64, f64)) -> Vec<[f64; 2]> {
    let stride = n.div_ceil(PLOT_POINTS).max(1);
    let finite = |k: usize| {
        let (x, y) = xy(k);
        (x.is_finite() && y.is_finite()).then_some((k, [x, y]))
    };
    let mut pts: Vec<[f64; 2]> = Vec::with_capacity(2 * PLOT_POINTS + 2);
    if let Some((_, p)) = (0..n).find_map(finite) {
        pts.push(p);
    }
    for start in (0..n).step_by(stride) {
        let run = (start..(start + stride).min(n)).filter_map(finite);
        // The run's least and greatest points, each with its index.
        type Point = Option<(usize, [f64; 2])>;
        let (mut lo, mut hi): (Point, Point) = (None, None);
        for (k, p) in run {
            if lo.is_none_or(|(_, q)| p[1] < q[1]) {
                lo = Some((k, p));
            }
            if hi.is_none_or(|(_, q)| p[1] > q[1]) {
                hi = Some((k, p));
            }
        }
        let (Some(lo), Some(hi)) = (lo, hi) else {
            continue;
        };
        let (a, b) = if lo.0 <= hi.0 { (lo, hi) } else { (hi, lo) };
        pts.push(a.1);
        pts.push(b.1);
    }
    if let Some((_, p)) = (0..n).rev().find_map(finite) {
        pts.push(p);
    }
    pts.dedup();
    pts
}

fn plot(id: &str, y_label: &str, width: f32) -> Plot<'static> {
    crate::ui::plot_axes::readable(Plot::new(id.to_owned()))
        .height(PLOT_HEIGHT)
        .width(width)
        .x_axis_label("t (s)")
        .y_axis_label(y_label.to_owned())
        .allow_drag(false)
        .allow_zoom(false)
        .allow_scroll(false)
        .allow_boxed_zoom(false)
}

/// Red bands over runs of infeasible samples.
fn infeasible_bands(p: &mut egui_plot::PlotUi<'_>, samples: &Samples) {
    let mut k = 0;
    let n = samples.len();
    while k < n {
        if samples.status[k].is_feasible() {
            k += 1;
            continue;
        }
        let start = k;
        while k < n && !samples.status[k].is_feasible() {
            k += 1;
        }
        let (a, b) = (samples.times[start], samples.times[k - 1]);
        p.span(
            Span::new("", a..=b.max(a + 1e-6))
                .fill(Color32::from_rgba_unmultiplied(255, 80, 60, 60))
                .border_width(0.0),
        );
    }
}

/// The timeline under the 3D view: controls, then the plots. Drawn only with a trajectory.
pub fn timeline_ui(ui: &mut Ui, s: &mut ViewerState) {
    timeline_controls_ui(ui, s);
    let m = &s.motion;
    let Some(samples) = m.samples() else {
        return;
    };
    let robot = &m.plan.as_ref().map(|p| &p.key.robot);
    let Some(robot) = robot else { return };
    let n = robot.n_cables();
    let t_now = m.time;
    let with_sim = m.simulation.is_some();
    let columns = if with_sim { 4.0 } else { 2.0 };
    let spacing = ui.spacing().item_spacing.x;
    // The plots share the panel's width whatever it is (a small window narrows them; they
    // never run past its edge).
    let width = ((ui.available_width() - (columns - 1.0) * spacing) / columns).max(60.0);
    let limits = limit_range(robot);
    let mut plot_speeds = m.plot_speeds;
    let mut plot_cable = m.plot_cable.min(n.saturating_sub(1));
    cable_legend(ui, n);
    ui.horizontal_top(|ui| {
        ui.vertical(|ui| {
            ui.set_max_width(width);
            ui.label(RichText::new("planned tensions").small());
            plot("motion_tensions", "tension (N)", width)
                .include_y(0.0)
                .show(ui, |p| {
                    infeasible_bands(p, samples);
                    for i in 0..n {
                        p.line(
                            Line::new(
                                format!("cable {}", i + 1),
                                thinned(samples.len(), |k| {
                                    (samples.times[k], samples.tensions_at(k)[i])
                                }),
                            )
                            .color(cable_color(i, n))
                            .width(1.2),
                        );
                    }
                    limit_lines(p, limits);
                    p.vline(VLine::new("", t_now).color(CURSOR).width(1.5));
                });
        });
        ui.vertical(|ui| {
            ui.set_max_width(width);
            ui.horizontal(|ui| {
                ui.selectable_value(&mut plot_speeds, false, "lengths");
                ui.selectable_value(&mut plot_speeds, true, "speeds");
            });
            let winch = m.task.cable_speed_max;
            let (id, label) = if plot_speeds {
                ("motion_speeds", "cable speed (m/s)")
            } else {
                ("motion_lengths", "cable length (m)")
            };
            plot(id, label, width).show(ui, |p| {
                for i in 0..n {
                    let pts = thinned(samples.len(), |k| {
                        let v = if plot_speeds {
                            samples.cable_speeds_at(k)[i]
                        } else {
                            samples.lengths_at(k)[i]
                        };
                        (samples.times[k], v)
                    });
                    p.line(
                        Line::new(format!("cable {}", i + 1), pts)
                            .color(cable_color(i, n))
                            .width(1.2),
                    );
                }
                if let (true, Some(v)) = (plot_speeds, winch) {
                    for y in [v, -v] {
                        p.hline(
                            HLine::new("winch limit", y)
                                .color(BAD)
                                .style(LineStyle::dashed_dense()),
                        );
                    }
                }
                p.vline(VLine::new("", t_now).color(CURSOR).width(1.5));
            });
        });
        if let Some(sim) = &m.simulation {
            ui.vertical(|ui| {
                ui.set_max_width(width);
                ui.label(RichText::new("tracking error").small());
                // At least 0 … 0.01 mm: under force control the error is at rounding level,
                // and a nano-millimetre axis ("0.000000002") would squeeze the plot.
                plot("motion_tracking", "position error (mm)", width)
                    .include_y(0.0)
                    .include_y(0.01)
                    .show(ui, |p| {
                        p.line(
                            Line::new(
                                "position error (mm)",
                                thinned(sim.times.len(), |k| {
                                    (sim.times[k], sim.position_errors[k] * 1e3)
                                }),
                            )
                            .color(Color32::from_rgb(250, 200, 90))
                            .width(1.5),
                        );
                        p.vline(VLine::new("", t_now).color(CURSOR).width(1.5));
                    });
            });
            ui.vertical(|ui| {
                ui.set_max_width(width);
                // The header wraps within the column: the cable's menu, then what is drawn.
                ui.horizontal_wrapped(|ui| {
                    egui::ComboBox::from_id_salt("motion_sim_cable")
                        .selected_text(format!("cable {}", plot_cable + 1))
                        .width(64.0)
                        .show_ui(ui, |ui| {
                            for i in 0..n {
                                ui.selectable_value(&mut plot_cable, i, format!("cable {}", i + 1));
                            }
                        })
                        .response
                        .widget_info(|| {
                            egui::WidgetInfo::labeled(
                                egui::Role::ComboBox,
                                true,
                                "cable plotted, simulated and planned",
                            )
                        });
                    ui.label(RichText::new("sim solid, plan dashed").small());
                });
                let color = cable_color(plot_cable, n);
                let r = &sim.result.samples;
                plot("motion_sim_tension", "tension (N)", width)
                    .include_y(0.0)
                    .show(ui, |p| {
                        p.line(
                            Line::new(
                                "simulated",
                                thinned(r.len(), |k| (r[k].t, r[k].tensions[plot_cable])),
                            )
                            .color(color)
                            .width(1.5),
                        );
                        p.line(
                            Line::new(
                                "planned",
                                thinned(r.len(), |k| (r[k].t, r[k].planned_tensions[plot_cable])),
                            )
                            .color(Color32::from_gray(230))
                            .style(LineStyle::dashed_dense())
                            .width(1.2),
                        );
                        p.vline(VLine::new("", t_now).color(CURSOR).width(1.5));
                    });
            });
        }
    });
    s.motion.plot_speeds = plot_speeds;
    s.motion.plot_cable = plot_cable;
}

/// One row: each cable's line colour in the plots, then what the other marks mean.
fn cable_legend(ui: &mut Ui, n: usize) {
    ui.horizontal_wrapped(|ui| {
        ui.spacing_mut().item_spacing.x = 4.0;
        for i in 0..n {
            let color = cable_color(i, n);
            let (rect, _) = ui.allocate_exact_size(egui::vec2(12.0, 3.0), egui::Sense::hover());
            ui.painter().rect_filled(rect, 0.0, color);
            ui.label(
                RichText::new(format!("cable {}", i + 1))
                    .color(color)
                    .small(),
            );
            ui.add_space(6.0);
        }
        ui.label(
            RichText::new(
                "dashed: t_min (blue), t_max and winch limits (red); red bands: infeasible; \
                 white: the time",
            )
            .weak()
            .small(),
        );
    });
}

/// Below this width (points) the timeline's controls take two rows.
const NARROW: f32 = 820.0;

/// Play, Start and the time slider (as wide as the row leaves).
fn play_controls_ui(
    ui: &mut Ui,
    m: &mut crate::ui::motion::MotionView,
    pose: &crate::ui::inputs::PoseInput,
    duration: f64,
    narrow: bool,
) {
    let label = if m.playing { "Pause" } else { "Play" };
    if ui.button(label).on_hover_text("Space").clicked() {
        m.toggle_play(pose);
    }
    if ui.button("Start").clicked() {
        m.time = 0.0;
        m.engage(pose);
    }
    // What the rest of the row needs beside the slider: its value box and label, and on one
    // row the speed, the source and the show button.
    let rest = if narrow { 150.0 } else { 520.0 };
    ui.spacing_mut().slider_width = (ui.available_width() - rest).clamp(100.0, 900.0);
    let slider = ui.add(
        egui::Slider::new(&mut m.time, 0.0..=duration.max(1e-9))
            .text("time (s)")
            .max_decimals(3)
            // Only the user's edits are clamped and rounded to the shown decimals: with the
            // default (`Always`) the slider rounds the playing time every frame and reports
            // that as a change, which paused playback a frame after it started.
            .clamping(egui::SliderClamping::Edits),
    );
    if slider.changed() {
        // The slider shows three decimals: an edit within half of its last step of the end is
        // the end (the last sample, which the rounded value would miss).
        if duration - m.time < 0.5e-3 {
            m.time = duration;
        }
        m.playing = false;
        m.engage(pose);
    }
}

/// The playback speed, what is played (plan or simulation) and the show button.
fn source_controls_ui(
    ui: &mut Ui,
    m: &mut crate::ui::motion::MotionView,
    pose: &crate::ui::inputs::PoseInput,
) {
    egui::ComboBox::from_label("speed")
        .selected_text(format!("{}×", m.speed))
        .width(60.0)
        .show_ui(ui, |ui| {
            for v in SPEEDS {
                ui.selectable_value(&mut m.speed, v, format!("{v}×"));
            }
        });
    let has_sim = m.simulation.is_some();
    ui.add_enabled_ui(has_sim, |ui| {
        let before = m.source;
        ui.selectable_value(&mut m.source, Source::Plan, "plan");
        ui.selectable_value(&mut m.source, Source::Simulation, "simulation");
        if m.source != before {
            m.engage(pose);
        }
    });
    if m.showing() {
        if ui
            .button("Show the pose")
            .on_hover_text("the 3D view shows the panel's pose again")
            .clicked()
        {
            m.disengage();
        }
    } else if ui.button("Show the motion").clicked() {
        m.engage(pose);
    }
}

fn timeline_controls_ui(ui: &mut Ui, s: &mut ViewerState) {
    let pose = s.inputs.pose;
    let duration = s.motion.duration();
    let m = &mut s.motion;
    // In a narrow window the controls take two rows rather than running off the edge.
    let narrow = ui.available_width() < NARROW;
    ui.horizontal(|ui| {
        play_controls_ui(ui, m, &pose, duration, narrow);
        if !narrow {
            source_controls_ui(ui, m, &pose);
        }
    });
    if narrow {
        ui.horizontal(|ui| source_controls_ui(ui, m, &pose));
    }
    let m = &s.motion;
    // The instant shown is the sample's, not the slider's (the last sample at or before it).
    let what = match (m.showing(), m.played_simulation(), m.display_key()) {
        (true, Some(sim), Some((_, Source::Simulation, j))) => format!(
            "simulated (solid) and planned (ghost): sample {} of {} at t = {:.4} s of {:.4} s",
            j + 1,
            sim.times.len(),
            sim.times.get(j).copied().unwrap_or(0.0),
            sim.result.end_time
        ),
        (true, _, _) => {
            let k = m.plan_index().unwrap_or(0);
            let times = m.samples().map_or(&[][..], |s| &s.times[..]);
            format!(
                "planned: sample {} of {} at t = {:.4} s of {duration:.4} s",
                k + 1,
                times.len(),
                times.get(k).copied().unwrap_or(0.0)
            )
        }
        (false, _, _) => "the 3D view shows the panel's pose".to_owned(),
    };
    ui.horizontal_wrapped(|ui| {
        ui.label(RichText::new(what).weak());
        if let (true, Some(samples), Some(k), Some(plan)) =
            (m.showing(), m.samples(), m.plan_index(), &m.plan)
        {
            let status = samples.status[k];
            if status.is_feasible() {
                ui.label(RichText::new("planned sample feasible").color(OK));
            } else {
                let why = status.describe(&plan.key.task.winch_limits());
                ui.label(RichText::new(format!("planned sample NOT feasible: {why}")).color(BAD));
            }
        }
    });
}
