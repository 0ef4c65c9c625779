//! Viewer tests: egui_kittest drives the real panel and checks what the solver core says back, and
//! a snapshot of the whole window (panel and 3D view) at a fixed size.
//!
//! The harness hosts [`cdpr::ui::viewer_ui`] like the window does. For the snapshots the 3D view is
//! drawn by the same host as in the window ([`ViewHost`], here with 4× MSAA like every snapshot)
//! on the harness's own wgpu device, right after the UI pass, into the texture the view paints.
//! Widgets are found by their labels (accessibility names) and set through accesskit actions, as a
//! screen reader would; the 3D view is driven with pointer events on the projected gizmo.
//! `UPDATE_SNAPSHOTS=1 cargo test --test ui` rewrites `tests/snapshots/ui_*.png`.

use std::sync::Arc;

use cdpr::render::renderer::Antialiasing;
use cdpr::render::Gpu;
use cdpr::ui::gizmo::{Gizmo, Handle};
use cdpr::ui::{viewer_ui, Verdict, ViewHost, ViewerState};
use egui_kittest::kittest::{NodeT, Queryable};
use egui_kittest::{Harness, SnapshotOptions};

mod cad;
mod compose;
mod daily;
mod edit;
mod motion;
#[path = "../common/mutate.rs"]
mod mutate;
mod scene_mutants;
mod surface;
mod views;

fn tensions(s: &ViewerState) -> Vec<f64> {
    s.assessment
        .solution
        .as_ref()
        .expect("a solution")
        .tensions
        .clone()
}

fn slider<'h>(h: &'h Harness<'static, ViewerState>, label: &'h str) -> egui_kittest::Node<'h> {
    h.get_by_role_and_label(egui::accesskit::Role::Slider, label)
}

fn harness(state: ViewerState) -> Harness<'static, ViewerState> {
    Harness::builder()
        .with_size(egui::vec2(1280.0, 720.0))
        .build_ui_state(viewer_ui, state)
}

#[test]
fn raising_the_payload_raises_every_tension() {
    let mut h = harness(ViewerState::seed());
    h.run();
    assert_eq!(h.state().assessment.verdict, Verdict::Feasible);
    let before = tensions(h.state());
    slider(&h, "payload (kg)").set_value_accesskit(300.0);
    h.run();
    assert_eq!(h.state().inputs.wrench.payload_mass, 300.0);
    let after = tensions(h.state());
    for (i, (a, b)) in before.iter().zip(&after).enumerate() {
        assert!(b > a, "cable {}: {a} -> {b}", i + 1);
    }
    assert!(h.state().assessment.verdict.is_ok());
}

#[test]
fn a_huge_sideways_force_is_infeasible_and_marked() {
    let mut h = harness(ViewerState::seed());
    h.run();
    h.get_by_label("force x (N)").set_value_accesskit(50_000.0);
    h.run();
    let s = h.state();
    assert_eq!(s.inputs.wrench.force[0], 50_000.0);
    assert!(
        matches!(s.assessment.verdict, Verdict::Infeasible { .. }),
        "{:?}",
        s.assessment.verdict
    );
    // The status line in the panel says so.
    h.get_by_label("NOT FEASIBLE");
    // Back to zero: feasible again.
    h.get_by_label("force x (N)").set_value_accesskit(0.0);
    h.run();
    assert!(h.state().assessment.verdict.is_ok());
    h.get_by_label("FEASIBLE");
}

#[test]
fn pinv_flags_cables_outside_limits_and_the_method_menu_lists_every_method() {
    let mut h = harness(ViewerState::seed());
    h.run();
    h.get_by_label("force x (N)").set_value_accesskit(3000.0);
    h.run();
    h.get_by_role_and_label(egui::accesskit::Role::ComboBox, "method")
        .click();
    h.run();
    for m in cdpr::core::TensionMethod::ALL {
        assert!(h.query_by_label(m.name()).is_some(), "{} listed", m.name());
    }
    h.get_by_label("pinv").click();
    h.run();
    let s = h.state();
    assert_eq!(s.inputs.method, cdpr::core::TensionMethod::Pinv);
    assert!(
        matches!(s.assessment.verdict, Verdict::OutsideLimits { .. }),
        "{:?}",
        s.assessment.verdict
    );
}

#[test]
fn pose_slider_moves_the_platform_and_undo_redo_home_work() {
    let mut h = harness(ViewerState::seed());
    h.run();
    let l0 = h
        .state()
        .assessment
        .cables
        .as_ref()
        .expect("ik")
        .lengths
        .clone();
    slider(&h, "x (m)").set_value_accesskit(0.5);
    h.run();
    let s = h.state();
    assert_eq!(s.inputs.pose.position[0], 0.5);
    let l1 = &s.assessment.cables.as_ref().expect("ik").lengths;
    assert!(l0.iter().zip(l1).any(|(a, b)| (a - b).abs() > 1e-3));
    slider(&h, "z (m)").set_value_accesskit(1.4);
    h.run();
    assert_eq!(h.state().history.undo_len(), 2);
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run();
    assert_eq!(h.state().inputs.pose.position, [0.5, 0.0, 1.0]);
    h.get_by_label("Undo").click();
    h.run();
    assert_eq!(h.state().inputs.pose.position, [0.0, 0.0, 1.0]);
    h.get_by_label("Redo").click();
    h.run();
    assert_eq!(h.state().inputs.pose.position, [0.5, 0.0, 1.0]);
    h.key_press(egui::Key::H);
    h.run();
    assert_eq!(h.state().inputs.pose.position, [0.0, 0.0, 1.0]);
}

#[test]
fn a_pose_outside_the_frame_is_marked_and_the_ui_keeps_going() {
    let mut h = harness(ViewerState::seed());
    h.run();
    slider(&h, "x (m)").set_value_accesskit(3.4);
    h.run();
    let s = h.state();
    assert!(!s.assessment.verdict.is_ok(), "{:?}", s.assessment.verdict);
    h.get_by_label("NOT FEASIBLE");
    // Far beyond the frame: clamped, finite, still answering.
    slider(&h, "x (m)").set_value_accesskit(1e9);
    h.run();
    let s = h.state();
    assert!(s.inputs.pose.position[0].is_finite() && s.inputs.pose.position[0] < 100.0);
    assert!(s.scene.is_some());
}

#[test]
fn a_bad_robot_path_shows_the_error_and_keeps_the_robot() {
    let mut h = harness(ViewerState::seed());
    h.run();
    h.state_mut().view.robot_path = "/no/such/robot.toml".into();
    h.run();
    h.get_by_label("Open").click();
    h.run();
    let s = h.state();
    assert_eq!(s.robot_file.name, "seed8");
    let m = s.view.message.as_ref().expect("a message");
    assert!(
        m.is_error && m.text.contains("/no/such/robot.toml"),
        "{m:?}"
    );
    assert!(s.assessment.verdict.is_ok());
    // A built-in from the menu switches robot.
    h.get_by_role_and_label(egui::accesskit::Role::ComboBox, "robot")
        .click();
    h.run();
    h.get_by_label("seed6").click();
    h.run();
    assert_eq!(h.state().robot_file.name, "seed6");
    assert_eq!(tensions(h.state()).len(), 6);
}

/// The viewer with the 3D view hosted on the harness's wgpu device.
struct Hosted {
    state: ViewerState,
    host: ViewHost,
    render: egui_wgpu::RenderState,
}

fn hosted_ui(ui: &mut egui::Ui, s: &mut Hosted) {
    viewer_ui(ui, &mut s.state);
    let r = &s.render;
    let mut encoder = r
        .device
        .create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("test 3D view"),
        });
    let before = s.state.view.texture;
    let drew = s.host.draw(
        &r.device,
        &r.queue,
        &mut encoder,
        &mut r.renderer.write(),
        &mut s.state,
        ui.ctx().pixels_per_point(),
    );
    if drew {
        r.queue.submit([encoder.finish()]);
    }
    if s.state.view.texture != before {
        ui.ctx().request_repaint();
    }
}

/// A 1280×720 harness hosting `state`'s 3D view, and its render state.
fn hosted_harness(state: ViewerState) -> Harness<'static, Hosted> {
    hosted_harness_sized(state, egui::vec2(1280.0, 720.0))
}

/// A harness of `size` points hosting `state`'s 3D view.
fn hosted_harness_sized(state: ViewerState, size: egui::Vec2) -> Harness<'static, Hosted> {
    let gpu = Gpu::headless().expect("a graphics adapter (see README: mesa-vulkan-drivers)");
    let format = wgpu::TextureFormat::Rgba8Unorm;
    let renderer =
        egui_wgpu::Renderer::new(&gpu.device, format, egui_wgpu::RendererOptions::PREDICTABLE);
    let render = egui_wgpu::RenderState {
        adapter: gpu.adapter.clone(),
        available_adapters: vec![gpu.adapter.clone()],
        instance: gpu.instance.clone(),
        device: gpu.device.clone(),
        queue: gpu.queue.clone(),
        target_format: format,
        renderer: Arc::new(egui::mutex::RwLock::new(renderer)),
    };
    let hosted = Hosted {
        state,
        host: ViewHost::new(&gpu.device, Antialiasing::Msaa4),
        render: render.clone(),
    };
    Harness::builder()
        .with_size(size)
        .renderer(egui_kittest::wgpu::WgpuTestRenderer::from_render_state(
            render,
        ))
        .build_ui_state(hosted_ui, hosted)
}

#[test]
fn snapshot_of_the_whole_window() {
    let mut state = ViewerState::seed();
    state.inputs.pose.position = [0.4, -0.3, 1.2];
    state.inputs.pose.rpy_deg = [0.0, 0.0, 15.0];
    let mut h = hosted_harness(state);
    h.run_steps(4);
    h.run();
    assert!(h.state().host.texture().is_some(), "the 3D view was drawn");
    h.snapshot_options(
        "ui_window",
        &SnapshotOptions::new().threshold(2.0).max_failed_pixels(200),
    );
}

#[test]
fn a_drag_in_the_view_draws_it_at_the_interactive_scale_and_at_full_size_when_it_ends() {
    let mut h = hosted_harness(ViewerState::seed());
    h.run();
    let size = |h: &Harness<'static, Hosted>| {
        let t = h.state().host.texture().expect("the 3D view was drawn");
        [t.width(), t.height()]
    };
    let rect = h.state().state.view.viewport.expect("laid out");
    let full = [rect.width().round() as u32, rect.height().round() as u32];
    assert_eq!(
        size(&h),
        full,
        "one texel per pixel (1 pixel per point here)"
    );
    h.state_mut().host.set_interactive_scale(0.5);
    // Orbit from empty space at the top right of the view; look while the button is down.
    let from = egui::pos2(rect.max.x - 200.0, rect.min.y + 60.0);
    let button = |pressed| primary(from, pressed);
    h.event(egui::Event::PointerMoved(from));
    h.step();
    h.event(button(true));
    h.step();
    let azimuth = h.state().state.camera.azimuth_deg;
    for k in 1..=4 {
        h.event(egui::Event::PointerMoved(
            from + egui::vec2(-20.0 * k as f32, 0.0),
        ));
        h.step();
    }
    assert!(h.state().state.view.interacting, "a drag is in progress");
    assert_ne!(h.state().state.camera.azimuth_deg, azimuth, "it orbits");
    let half = [full[0].div_ceil(2), full[1].div_ceil(2)];
    let during = size(&h);
    assert!(
        during[0].abs_diff(half[0]) <= 1 && during[1].abs_diff(half[1]) <= 1,
        "during the drag {during:?}, half of {full:?}"
    );
    h.event(button(false));
    h.step();
    h.run();
    assert!(!h.state().state.view.interacting);
    assert_eq!(size(&h), full, "full resolution again once the drag ended");
}

/// Every overlay at once (the verdict banner of cables outside their limits, the F3 frame times,
/// the colour bar, the cable numbers, the status box and the view cube) in the smallest window the
/// viewer is made for and in a common one: each in its own rectangle of the one layout
/// (`render::layout`, unit-tested for overlaps), none over another.
fn snapshot_of_every_overlay(width: f32, height: f32) {
    let mut state = ViewerState::seed();
    state.inputs.method = cdpr::core::TensionMethod::Pinv;
    state.inputs.wrench.force = [1500.0, 600.0, 0.0];
    state.view.show_debug = true;
    let mut h = hosted_harness_sized(state, egui::vec2(width, height));
    h.run_steps(4);
    h.run();
    assert!(
        matches!(
            h.state().state.assessment.verdict,
            Verdict::OutsideLimits { .. }
        ),
        "{:?}",
        h.state().state.assessment.verdict
    );
    // The one number that is measured, fixed for the picture.
    h.state_mut().state.solve_ms = 0.25;
    h.run();
    h.snapshot_options(
        format!("ui_overlays_{width}x{height}"),
        &SnapshotOptions::new().threshold(2.0).max_failed_pixels(200),
    );
}

#[test]
fn snapshot_of_every_overlay_at_800x600() {
    snapshot_of_every_overlay(800.0, 600.0);
}

#[test]
fn snapshot_of_every_overlay_at_1280x800() {
    snapshot_of_every_overlay(1280.0, 800.0);
}

/// Runs harness steps until `done` holds, or panics after `seconds`.
fn run_until(
    h: &mut Harness<'static, ViewerState>,
    seconds: f64,
    done: impl Fn(&ViewerState) -> bool,
) {
    let start = std::time::Instant::now();
    while !done(h.state()) {
        assert!(
            start.elapsed().as_secs_f64() < seconds,
            "timed out after {seconds} s: {:?}",
            h.state().workspace.status
        );
        h.step();
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
}

/// A tall window, so the lower panel sections fit on screen once opened.
fn tall_harness(state: ViewerState) -> Harness<'static, ViewerState> {
    Harness::builder()
        .with_size(egui::vec2(1280.0, 2000.0))
        .build_ui_state(viewer_ui, state)
}

fn workspace_done(s: &ViewerState) -> bool {
    !s.workspace.is_running()
}

#[test]
fn the_workspace_job_matches_a_direct_explore() {
    use cdpr::core::workspace::{explore, FeasibilityMethod, WorkspaceGrid, WorkspaceOptions};
    use cdpr::ui::workspace::JobStatus;
    let mut state = ViewerState::seed();
    state.inputs.pose.rpy_deg = [0.0, 0.0, 10.0];
    state.inputs.wrench.force = [40.0, 0.0, 0.0];
    state.workspace.resolution = 12;
    let mut h = tall_harness(state);
    h.run();
    h.get_by_label("Workspace").click();
    h.run();
    h.get_by_label("Compute").click();
    h.step();
    run_until(&mut h, 60.0, workspace_done);
    h.run();
    let s = h.state();
    assert_eq!(s.workspace.status, JobStatus::Done);
    let r = s.workspace.result.as_ref().expect("a result");
    // The same grid and load, straight from the core.
    let pose = s.inputs.pose.to_pose().expect("pose");
    let grid = WorkspaceGrid::with_resolution(&s.assessment.robot, 12).expect("grid");
    let options = WorkspaceOptions {
        orientations: vec![pose.rotation],
        wrench: cdpr::core::workspace::WorkspaceWrench::FixedPlusWeight(cdpr::core::Wrench {
            force: nalgebra::Vector3::new(40.0, 0.0, 0.0),
            moment: nalgebra::Vector3::zeros(),
        }),
        method: FeasibilityMethod::Exact,
        margin: true,
        closure: false,
        interference: false,
        cable_diameter: 0.01,
        room: cdpr::core::room::Room::default(),
    };
    let mut feasible = 0;
    let summary = explore(&s.assessment.robot, &grid, &options, 1000, &|_| {}, |c| {
        feasible += c.iter().filter(|p| p.feasible).count();
        Ok::<(), ()>(())
    })
    .expect("explore");
    assert!(summary.feasible > 0 && summary.feasible < grid.len());
    assert_eq!(r.summary.feasible, summary.feasible);
    assert_eq!(r.points.len(), feasible);
    assert_eq!(r.grid, grid);
    // The points are the scene's point layer, coloured; the robot's own spheres stay.
    let scene = s.scene.as_ref().expect("scene");
    assert_eq!(scene.points.len(), r.points.len());
    assert_eq!(scene.spheres.len(), 12, "4 pulleys and 8 attachment points");
    h.get_by_label(&format!(
        "feasible {} of 1728 points (12×12×12), {:.3} m³",
        summary.feasible, summary.volume
    ));
    // Changing the load marks it stale; hiding removes the points.
    h.get_by_label("force x (N)").set_value_accesskit(0.0);
    h.run();
    assert!(h.state().workspace_is_stale());
    h.get_by_label("show workspace").click();
    h.run();
    let s = h.state();
    let scene = s.scene.as_ref().expect("scene");
    assert!(scene.points.is_empty());
    assert_eq!(scene.spheres.len(), 12);
}

#[test]
fn cancelling_a_big_workspace_run_stops_it_without_a_result() {
    use cdpr::ui::workspace::JobStatus;
    let mut state = ViewerState::seed();
    state.workspace.resolution = 64;
    let mut h = tall_harness(state);
    h.run();
    h.get_by_label("Workspace").click();
    h.run();
    h.get_by_label("Compute").click();
    h.step();
    assert!(h.state().workspace.is_running());
    h.get_by_label("Cancel").click();
    h.step();
    run_until(&mut h, 30.0, workspace_done);
    h.run();
    let s = h.state();
    assert_eq!(s.workspace.status, JobStatus::Cancelled);
    assert!(s.workspace.result.is_none());
    h.get_by_label("cancelled");
}

#[test]
fn the_slice_keeps_only_points_in_its_layer() {
    use cdpr::ui::workspace::{slice_points, Slice};
    let mut state = ViewerState::seed();
    state.workspace.resolution = 10;
    state.workspace.show = true;
    state.start_workspace();
    let mut h = tall_harness(state);
    run_until(&mut h, 60.0, workspace_done);
    h.run();
    h.get_by_label("Workspace").click();
    h.run();
    h.get_by_label("slice").click();
    h.run();
    slider(&h, "slice z (m)").set_value_accesskit(1.0);
    h.run();
    let s = h.state();
    let r = s.workspace.result.as_ref().expect("a result");
    assert!(s.workspace.slice.enabled);
    let dz = r.grid.spacing()[2];
    let kept = slice_points(r, &s.workspace.slice);
    assert!(!kept.is_empty() && kept.len() < r.points.len());
    for p in &kept {
        assert!((p.position[2] - 1.0).abs() <= 0.5 * dz + 1e-9, "{p:?}");
    }
    // Exactly the feasible points of that layer.
    let layer = r
        .points
        .iter()
        .filter(|p| (p.position[2] - 1.0).abs() <= 0.5 * dz + 1e-9)
        .count();
    assert_eq!(kept.len(), layer);
    let scene = s.scene.as_ref().expect("scene");
    let drawn = &scene.points;
    assert_eq!(drawn.len(), layer);
    assert!(drawn
        .iter()
        .all(|sp| (f64::from(sp.center.z) - 1.0).abs() <= 0.5 * dz + 1e-5));
    // Across x instead.
    let x = Slice {
        enabled: true,
        axis: 0,
        value: 0.3,
    };
    let dx = r.grid.spacing()[0];
    assert!(slice_points(r, &x)
        .iter()
        .all(|p| (p.position[0] - 0.3).abs() <= 0.5 * dx + 1e-9));
}

#[test]
fn the_sweep_plot_shows_the_core_sweep_and_only_when_open() {
    use cdpr::core::workspace::{sweep, WorkspaceWrench};
    let mut state = ViewerState::seed();
    state.inputs.pose.position = [0.3, -0.2, 1.1];
    state.inputs.wrench.payload_mass = 120.0;
    let mut h = tall_harness(state);
    h.run();
    assert_eq!(h.state().sweep.generation(), 0, "closed: no sweep");
    h.get_by_label("Tensions along a line").click();
    h.run();
    h.get_by_label("sweep axis y").click();
    h.run();
    let s = h.state();
    assert_eq!(s.sweep.axis, 1);
    let pose = s.inputs.pose.to_pose().expect("pose");
    let (lo, hi) = s.assessment.robot.frame_bounds();
    let expected = sweep(
        &s.assessment.robot,
        &pose,
        1,
        lo.y,
        hi.y,
        cdpr::ui::sweep::SWEEP_SAMPLES,
        WorkspaceWrench::FixedPlusWeight(cdpr::core::Wrench::zero()),
    )
    .expect("sweep");
    assert_eq!(s.sweep.samples, expected);
    assert!(s.sweep.samples.iter().any(|x| x.feasible));
    // The legend names every cable.
    for i in 1..=8 {
        h.get_by_label(&format!("cable {i}"));
    }
    // Steady inputs: no new sweep; a pose change: one.
    let n = s.sweep.generation();
    h.run();
    assert_eq!(h.state().sweep.generation(), n);
    slider(&h, "x (m)").set_value_accesskit(0.1);
    h.run();
    assert!(h.state().sweep.generation() > n);
    assert_eq!(h.state().sweep.samples.len(), expected.len());
    // The sweep is a layer of the scene: its line and a mark per feasibility change.
    let s = h.state();
    let arrows = &s.scene.as_ref().expect("scene").arrows;
    let rods = arrows.iter().filter(|a| !a.on_top).count();
    assert_eq!(rods, 1 + s.sweep.changes.len());
    // Closed again: no more sweeps, and the layer is gone.
    h.get_by_label("Tensions along a line").click();
    h.run();
    let n = h.state().sweep.generation();
    slider(&h, "x (m)").set_value_accesskit(0.2);
    h.run();
    let s = h.state();
    assert_eq!(s.sweep.generation(), n);
    let arrows = &s.scene.as_ref().expect("scene").arrows;
    assert_eq!(arrows.iter().filter(|a| !a.on_top).count(), 0);
}

/// The hosted window with the workspace shown and computed (waited for, a minute at most).
fn hosted_with_workspace(mut state: ViewerState) -> Harness<'static, Hosted> {
    state.workspace.show = true;
    state.start_workspace();
    let mut h = hosted_harness(state);
    let start = std::time::Instant::now();
    while h.state().state.workspace.is_running() {
        assert!(start.elapsed().as_secs() < 60, "workspace did not finish");
        h.step();
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    h.run();
    h
}

#[test]
fn snapshot_with_the_workspace_and_the_sweep_plot() {
    let mut state = ViewerState::seed();
    state.inputs.pose.position = [0.4, -0.3, 1.2];
    state.workspace.resolution = 16;
    let mut h = hosted_with_workspace(state);
    // Fold the upper sections, open the workspace and the sweep.
    for header in [
        "Robot",
        "Pose",
        "Load",
        "Tensions",
        "Workspace",
        "Tensions along a line",
    ] {
        h.get_by_label(header).click();
        h.run();
    }
    h.get_by_label("slice").click();
    h.run();
    h.run_steps(4);
    h.run();
    let s = &h.state().state;
    assert!(s.scene.as_ref().is_some_and(|sc| !sc.points.is_empty()));
    h.snapshot_options(
        "ui_workspace",
        &SnapshotOptions::new().threshold(2.0).max_failed_pixels(200),
    );
}

#[test]
fn the_drawn_points_are_capped_and_hidden_with_the_toggle() {
    use cdpr::ui::workspace::MAX_DRAWN_POINTS;
    let mut s = ViewerState::seed();
    s.workspace.resolution = 24;
    s.workspace.show = true;
    s.start_workspace();
    let start = std::time::Instant::now();
    while s.workspace.is_running() {
        assert!(start.elapsed().as_secs() < 60, "workspace did not finish");
        s.update();
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    s.update();
    let feasible = s.workspace.result.as_ref().expect("result").points.len();
    assert!(feasible > MAX_DRAWN_POINTS, "{feasible}");
    let (drawn, kept) = s.workspace.drawn_counts();
    assert_eq!(kept, feasible);
    assert!(
        drawn <= MAX_DRAWN_POINTS && drawn * 2 > MAX_DRAWN_POINTS,
        "{drawn}"
    );
    let scene = s.scene.as_ref().expect("scene");
    assert_eq!(scene.points.len(), drawn);
    assert!(scene
        .points
        .iter()
        .all(|p| p.center.is_finite() && p.radius.is_finite() && p.radius > 0.0));
    // A new pose builds a new scene, with the points again.
    let generation = s.scene_generation;
    s.inputs.pose.position[0] = 0.2;
    s.update();
    assert!(s.scene_generation > generation);
    let scene = s.scene.as_ref().expect("scene");
    assert_eq!(scene.points.len(), drawn);
    // Nothing changed: no new scene.
    let generation = s.scene_generation;
    assert!(!s.update());
    assert_eq!(s.scene_generation, generation);
    s.workspace.show = false;
    s.update();
    assert!(s.scene.as_ref().expect("scene").points.is_empty());
}

/// The 3D view's size in points and where a world point lands on the screen (points).
fn on_screen(s: &ViewerState, p: glam::Vec3) -> egui::Pos2 {
    let rect = s.view.viewport.expect("the 3D view was laid out");
    let size = glam::Vec2::new(rect.width(), rect.height());
    let (q, _) = s.camera.world_to_screen(p, size).expect("in view");
    rect.min + egui::vec2(q.x, q.y)
}

fn gizmo(s: &ViewerState) -> (Gizmo, glam::Vec2) {
    let rect = s.view.viewport.expect("the 3D view was laid out");
    let size = glam::Vec2::new(rect.width(), rect.height());
    let g = s.inputs.pose.to_gizmo().expect("a pose");
    (Gizmo::new(g.position, g.rotation, &s.camera, size), size)
}

/// Where the tests grab the gizmo's z arrow: three quarters along it, on screen (points).
fn z_arrow_grip(s: &ViewerState) -> egui::Pos2 {
    let (g, _) = gizmo(s);
    on_screen(s, g.center + 0.75 * g.arrow_length * glam::Vec3::Z)
}

fn platform_on_screen(s: &ViewerState) -> egui::Pos2 {
    let p = s.inputs.pose.position;
    on_screen(s, glam::Vec3::new(p[0] as f32, p[1] as f32, p[2] as f32))
}

/// Grabs the z arrow at three quarters of its length and drags it `px` points up the screen,
/// checking that it was the z arrow and that the camera, x, y and the orientation did not move.
/// Returns the pose before and after and how far the platform's picture moved, points.
fn drag_the_z_arrow_up(
    h: &mut Harness<'static, ViewerState>,
    px: f32,
) -> (cdpr::ui::PoseInput, cdpr::ui::PoseInput, egui::Vec2) {
    let s = h.state();
    let (g, size) = gizmo(s);
    let grab = z_arrow_grip(s);
    let rect = s.view.viewport.expect("laid out");
    let cursor = glam::Vec2::new(grab.x - rect.min.x, grab.y - rect.min.y);
    assert_eq!(
        g.pick(&s.camera, size, cursor),
        Some(Handle::Axis(2)),
        "the z arrow is at {grab:?}"
    );
    let (camera, before, centre) = (s.camera, s.inputs.pose, platform_on_screen(s));
    drag(h, grab, egui::vec2(0.0, -px), 12);
    let s = h.state();
    assert_eq!(s.camera, camera, "an arrow drag must not move the camera");
    let after = s.inputs.pose;
    assert_eq!(after.position[0], before.position[0]);
    assert_eq!(after.position[1], before.position[1]);
    assert_eq!(after.rpy_deg, before.rpy_deg);
    (before, after, platform_on_screen(s) - centre)
}

/// The left button pressed or released at `pos`.
fn primary(pos: egui::Pos2, pressed: bool) -> egui::Event {
    egui::Event::PointerButton {
        pos,
        button: egui::PointerButton::Primary,
        pressed,
        modifiers: egui::Modifiers::NONE,
    }
}

/// A left-button drag from `from` by `by` points, in `steps` moves, a frame each.
fn drag<S>(h: &mut Harness<'static, S>, from: egui::Pos2, by: egui::Vec2, steps: usize) {
    h.event(egui::Event::PointerMoved(from));
    h.step();
    h.event(primary(from, true));
    h.step();
    for k in 1..=steps {
        let p = from + by * (k as f32 / steps as f32);
        h.event(egui::Event::PointerMoved(p));
        h.step();
    }
    h.event(primary(from + by, false));
    h.step();
    h.run();
}

#[test]
fn dragging_the_z_arrow_raises_the_platform_and_leaves_the_camera() {
    let mut h = harness(ViewerState::seed());
    h.run();
    let (before, after, moved) = drag_the_z_arrow_up(&mut h, 60.0);
    assert!(
        after.position[2] > before.position[2] + 0.1,
        "z {} -> {}",
        before.position[2],
        after.position[2]
    );
    // The grabbed point stays under the cursor: the platform's picture moved up by the drag.
    assert!(
        moved.x.abs() < 2.0 && (moved.y + 60.0).abs() < 3.0,
        "{moved:?}"
    );
    let s = h.state();
    // The new pose was assessed (lengths of the upper pose) and is one undo step.
    assert_eq!(s.history.undo_len(), 1);
    let cables = s.assessment.cables.as_ref().expect("ik");
    let expected = cdpr::core::ik(&s.robot_file, &after.to_pose().expect("pose")).expect("ik");
    assert_eq!(cables.lengths, expected.lengths);
}

/// Issue #25 (one instant on screen): in every frame of a gizmo drag the panel's z slider shows
/// the pose the 3D view draws, as does the assessment behind the table and the bars. The 3D
/// view's input is handled before the panels are laid out; handled in the view's own pass, the
/// panel showed the pose of the frame before, one frame behind for as long as the drag went on.
#[test]
fn every_frame_of_a_drag_shows_the_dragged_pose_in_the_panel() {
    let mut h = harness(ViewerState::seed());
    h.run();
    let grab = z_arrow_grip(h.state());
    h.event(egui::Event::PointerMoved(grab));
    h.step();
    h.event(primary(grab, true));
    h.step();
    // Past egui's drag threshold: the drag has begun.
    h.event(egui::Event::PointerMoved(grab + egui::vec2(0.0, -10.0)));
    h.step();
    let mut last = h.state().inputs.pose.position[2];
    for k in 1..=8 {
        h.event(egui::Event::PointerMoved(
            grab + egui::vec2(0.0, -10.0 - 6.0 * k as f32),
        ));
        h.step();
        let s = h.state();
        let z = s.inputs.pose.position[2];
        assert!(
            z > last,
            "frame {k}: the drag moved the platform up ({last} -> {z})"
        );
        last = z;
        let shown = slider(&h, "z (m)")
            .accesskit_node()
            .numeric_value()
            .expect("the slider's value");
        assert_eq!(
            shown, z,
            "frame {k}: the panel shows z = {shown}, the view {z}"
        );
        let assessed = s.assessment.pose.position.z;
        assert!(
            (assessed - z).abs() < 1e-12,
            "frame {k}: assessed at z = {assessed}, not {z}"
        );
    }
    h.event(primary(grab + egui::vec2(0.0, -58.0), false));
    h.run();
}

#[test]
fn dragging_the_centre_disc_follows_the_cursor_in_the_view_plane() {
    let mut h = harness(ViewerState::seed());
    h.run();
    let s = h.state();
    let (g, size) = gizmo(s);
    let grab = platform_on_screen(s);
    let rect = s.view.viewport.expect("laid out");
    let cursor = glam::Vec2::new(grab.x - rect.min.x, grab.y - rect.min.y);
    assert_eq!(g.pick(&s.camera, size, cursor), Some(Handle::Plane));
    let (camera, before) = (s.camera, s.inputs.pose);
    drag(&mut h, grab, egui::vec2(45.0, 25.0), 10);
    let s = h.state();
    assert_eq!(s.camera, camera, "a gizmo drag must not move the camera");
    assert_ne!(s.inputs.pose.position, before.position);
    assert_eq!(s.inputs.pose.rpy_deg, before.rpy_deg);
    let moved = platform_on_screen(s) - grab;
    assert!(
        (moved.x - 45.0).abs() < 2.0 && (moved.y - 25.0).abs() < 2.0,
        "{moved:?}"
    );
    // In the plane facing the camera: the move is perpendicular to the viewing direction.
    let d = glam::Vec3::new(
        (s.inputs.pose.position[0] - before.position[0]) as f32,
        (s.inputs.pose.position[1] - before.position[1]) as f32,
        (s.inputs.pose.position[2] - before.position[2]) as f32,
    );
    assert!(d.normalize().dot(s.camera.back()).abs() < 1e-3, "{d}");
}

#[test]
fn dragging_empty_space_orbits_and_leaves_the_pose() {
    let mut h = harness(ViewerState::seed());
    h.run();
    let s = h.state();
    let rect = s.view.viewport.expect("laid out");
    // The top right of the view: sky, far from the robot and the gizmo.
    let from = rect.right_top() + egui::vec2(-60.0, 40.0);
    let (camera, before) = (s.camera, s.inputs.pose);
    drag(&mut h, from, egui::vec2(-120.0, 30.0), 10);
    let s = h.state();
    assert_eq!(s.inputs.pose, before, "an orbit must not move the platform");
    assert_eq!(s.history.undo_len(), 0);
    assert!(
        (s.camera.azimuth_deg - camera.azimuth_deg).abs() > 5.0,
        "azimuth {} -> {}",
        camera.azimuth_deg,
        s.camera.azimuth_deg
    );
    assert_ne!(s.camera.elevation_deg, camera.elevation_deg);
    assert_eq!(s.camera.distance, camera.distance);
}

/// The panel's cable model reaches the one verdict: at (3, 3, 1) m the seed's straight cables
/// hold the load, its sagging cables do not (the ideal distribution leaves a cable near 0 N, where
/// a real one hangs slack); the picture's status line names the model and the exaggeration, the
/// cables are curves, elastic adds the unstretched lengths, and ideal gives the straight-cable
/// picture again.
#[test]
fn the_cable_model_menu_switches_the_verdict_and_the_status_line() {
    let mut s = ViewerState::seed();
    s.inputs.pose.position = [3.0, 3.0, 1.0];
    let mut h = harness(s);
    h.run();
    assert_eq!(h.state().assessment.verdict, Verdict::Feasible);
    assert!(h.state().assessment.cable_statics.is_none());
    let scene = h.state().scene.as_ref().expect("a picture");
    assert_eq!(scene.status.cable_model, None);
    assert!(h.query_by_label("sag drawn ×").is_none());
    let choose = |h: &mut Harness<'static, ViewerState>, name: &str| {
        h.get_by_role_and_label(egui::accesskit::Role::ComboBox, "cable model")
            .click();
        h.run();
        h.get_by_label(name).click();
        h.run();
    };
    choose(&mut h, "catenary");
    let st = h.state();
    assert_eq!(
        st.inputs.cable_model,
        cdpr::core::cable::CableModel::Catenary
    );
    assert!(
        matches!(st.assessment.verdict, Verdict::SaggingInfeasible { .. }),
        "{:?}",
        st.assessment.verdict
    );
    assert!(st.assessment.verdict.text().contains("sagging cables"));
    let line = st
        .scene
        .as_ref()
        .and_then(|s| s.status.cable_model.clone())
        .expect("the model in the status line");
    assert!(line.starts_with("cable model catenary: "), "{line}");
    // Where the cable failed there is no catenary to draw: the picture has straight cables.
    // At home every catenary is solved, the sagging statics hold, and the cables are curves.
    h.state_mut().inputs.pose.position = [0.0, 0.0, 1.0];
    h.run();
    let st = h.state();
    assert_eq!(st.assessment.verdict, Verdict::Feasible);
    let picture = st.scene.as_ref().expect("picture");
    assert!(picture.cables.iter().all(|c| c.curved));
    // The exaggeration slider shows with catenary cables and reaches the status line.
    slider(&h, "sag drawn ×").set_value_accesskit(20.0);
    h.run();
    let line = h
        .state()
        .scene
        .as_ref()
        .and_then(|s| s.status.cable_model.clone());
    assert!(line.is_some_and(|l| l.ends_with("sag drawn ×20")));
    choose(&mut h, "elastic");
    let st = h.state();
    assert_eq!(st.assessment.verdict, Verdict::Feasible);
    let statics = st
        .assessment
        .cable_statics
        .as_ref()
        .expect("elastic statics");
    assert_eq!(statics.unstretched_lengths.len(), 8);
    choose(&mut h, "ideal");
    let st = h.state();
    assert_eq!(st.assessment.verdict, Verdict::Feasible);
    assert!(st.assessment.cable_statics.is_none());
    assert_eq!(st.scene.as_ref().expect("picture").status.cable_model, None);
}
