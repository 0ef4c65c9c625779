//! Viewer tests: egui_kittest drives the real panel and checks what the solver core says back, and
//! a snapshot of the whole window (panel and 3D view) at a fixed size.
//!
//! The harness hosts [`cdpr::ui::viewer_ui`] like the window does. For the snapshot the 3D view is
//! rendered offscreen ([`Offscreen`], the same renderer the window uses) at the size the view had in
//! the previous step, and given to the UI as an egui texture. Widgets are found by their labels
//! (accessibility names) and set through accesskit actions, as a screen reader would.
//! `UPDATE_SNAPSHOTS=1 cargo test --test ui` rewrites `tests/snapshots/ui_*.png`.

use cdpr::render::Offscreen;
use cdpr::ui::{viewer_ui, Verdict, ViewerState};
use egui_kittest::kittest::Queryable;
use egui_kittest::{Harness, SnapshotOptions};

fn tensions(s: &ViewerState) -> Vec<f64> {
    s.solved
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
    assert_eq!(h.state().solved.verdict, Verdict::Feasible);
    let before = tensions(h.state());
    slider(&h, "payload (kg)").set_value_accesskit(300.0);
    h.run();
    assert_eq!(h.state().inputs.wrench.payload_mass, 300.0);
    let after = tensions(h.state());
    for (i, (a, b)) in before.iter().zip(&after).enumerate() {
        assert!(b > a, "cable {}: {a} -> {b}", i + 1);
    }
    assert!(h.state().solved.verdict.is_ok());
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
        matches!(s.solved.verdict, Verdict::Infeasible(_)),
        "{:?}",
        s.solved.verdict
    );
    // The status line in the panel says so.
    h.get_by_label("NOT FEASIBLE");
    // Back to zero: feasible again.
    h.get_by_label("force x (N)").set_value_accesskit(0.0);
    h.run();
    assert!(h.state().solved.verdict.is_ok());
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
        matches!(s.solved.verdict, Verdict::OutsideLimits(_)),
        "{:?}",
        s.solved.verdict
    );
}

#[test]
fn pose_slider_moves_the_platform_and_undo_redo_home_work() {
    let mut h = harness(ViewerState::seed());
    h.run();
    let l0 = h
        .state()
        .solved
        .cables
        .as_ref()
        .expect("ik")
        .lengths
        .clone();
    slider(&h, "x (m)").set_value_accesskit(0.5);
    h.run();
    let s = h.state();
    assert_eq!(s.inputs.pose.position[0], 0.5);
    let l1 = &s.solved.cables.as_ref().expect("ik").lengths;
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
    assert!(!s.solved.verdict.is_ok(), "{:?}", s.solved.verdict);
    h.get_by_label("NOT FEASIBLE");
    // Far beyond the frame: clamped, finite, still answering.
    slider(&h, "x (m)").set_value_accesskit(1e9);
    h.run();
    let s = h.state();
    assert!(s.inputs.pose.position[0].is_finite() && s.inputs.pose.position[0] < 100.0);
    assert!(s.solved.scene.is_some());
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
    assert!(s.solved.verdict.is_ok());
    // A built-in from the menu switches robot.
    h.get_by_role_and_label(egui::accesskit::Role::ComboBox, "robot")
        .click();
    h.run();
    h.get_by_label("seed6").click();
    h.run();
    assert_eq!(h.state().robot_file.name, "seed6");
    assert_eq!(tensions(h.state()).len(), 6);
}

/// Renders the 3D view offscreen at the size the UI gave it and hands it over as a texture.
struct Snap {
    state: ViewerState,
    offscreen: Offscreen,
    texture: Option<egui::TextureHandle>,
}

fn snap_ui(ui: &mut egui::Ui, s: &mut Snap) {
    if let (Some(rect), Some(scene)) = (s.state.view.viewport, &s.state.solved.scene) {
        let size = [rect.width() as u32, rect.height() as u32];
        let image = s
            .offscreen
            .render(scene, &s.state.camera, size, false)
            .expect("offscreen render");
        let color = egui::ColorImage::from_rgba_unmultiplied(
            [size[0] as usize, size[1] as usize],
            image.as_raw(),
        );
        match &mut s.texture {
            Some(t) => t.set(color, egui::TextureOptions::LINEAR),
            None => {
                s.texture = Some(ui.ctx().load_texture(
                    "view3d",
                    color,
                    egui::TextureOptions::LINEAR,
                ))
            }
        }
        s.state.view.texture = s.texture.as_ref().map(egui::TextureHandle::id);
    }
    viewer_ui(ui, &mut s.state);
}

#[test]
fn snapshot_of_the_whole_window() {
    let mut state = ViewerState::seed();
    state.inputs.pose.position = [0.4, -0.3, 1.2];
    state.inputs.pose.rpy_deg = [0.0, 0.0, 15.0];
    let snap = Snap {
        state,
        offscreen: Offscreen::new().expect("a graphics adapter (see README: mesa-vulkan-drivers)"),
        texture: None,
    };
    let mut h = Harness::builder()
        .with_size(egui::vec2(1280.0, 720.0))
        .wgpu()
        .build_ui_state(snap_ui, snap);
    h.run_steps(4);
    h.run();
    h.snapshot_options(
        "ui_window",
        &SnapshotOptions::new().threshold(2.0).max_failed_pixels(200),
    );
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
    let grid = WorkspaceGrid::with_resolution(&s.robot, 12).expect("grid");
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
    };
    let mut feasible = 0;
    let summary = explore(&s.robot, &grid, &options, 1000, &|_| {}, |c| {
        feasible += c.iter().filter(|p| p.feasible).count();
        Ok::<(), ()>(())
    })
    .expect("explore");
    assert!(summary.feasible > 0 && summary.feasible < grid.len());
    assert_eq!(r.summary.feasible, summary.feasible);
    assert_eq!(r.points.len(), feasible);
    assert_eq!(r.grid, grid);
    // The points are in the scene, coloured, after the robot's own spheres.
    let scene = s.solved.scene.as_ref().expect("scene");
    assert_eq!(
        scene.spheres.len(),
        s.solved.scene_base_spheres + r.points.len()
    );
    h.get_by_label(&format!(
        "feasible {} of 1728 points (12×12×12), {:.3} m³",
        summary.feasible, summary.volume
    ));
    // Changing the load marks it stale; hiding removes the points.
    h.get_by_label("force x (N)").set_value_accesskit(0.0);
    h.run();
    assert!(cdpr::ui::workspace::WorkspaceView::is_stale(h.state()));
    h.get_by_label("show workspace").click();
    h.run();
    let s = h.state();
    let scene = s.solved.scene.as_ref().expect("scene");
    assert_eq!(scene.spheres.len(), s.solved.scene_base_spheres);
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
    cdpr::ui::workspace::WorkspaceView::start(&mut state);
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
    let scene = s.solved.scene.as_ref().expect("scene");
    let drawn = &scene.spheres[s.solved.scene_base_spheres..];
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
    assert_eq!(h.state().sweep.sweeps, 0, "closed: no sweep");
    h.get_by_label("Tensions along a line").click();
    h.run();
    h.get_by_label("sweep axis y").click();
    h.run();
    let s = h.state();
    assert_eq!(s.sweep.axis, 1);
    let pose = s.inputs.pose.to_pose().expect("pose");
    let (lo, hi) = s.robot.frame_bounds();
    let expected = sweep(
        &s.robot,
        &pose,
        1,
        lo.y,
        hi.y,
        cdpr::ui::workspace::SWEEP_SAMPLES,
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
    let n = s.sweep.sweeps;
    h.run();
    assert_eq!(h.state().sweep.sweeps, n);
    slider(&h, "x (m)").set_value_accesskit(0.1);
    h.run();
    assert!(h.state().sweep.sweeps > n);
    assert_eq!(h.state().sweep.samples.len(), expected.len());
}

#[test]
fn snapshot_with_the_workspace_and_the_sweep_plot() {
    let mut state = ViewerState::seed();
    state.inputs.pose.position = [0.4, -0.3, 1.2];
    state.workspace.resolution = 16;
    state.workspace.show = true;
    cdpr::ui::workspace::WorkspaceView::start(&mut state);
    let snap = Snap {
        state,
        offscreen: Offscreen::new().expect("a graphics adapter (see README: mesa-vulkan-drivers)"),
        texture: None,
    };
    let mut h = Harness::builder()
        .with_size(egui::vec2(1280.0, 720.0))
        .wgpu()
        .build_ui_state(snap_ui, snap);
    let start = std::time::Instant::now();
    while h.state().state.workspace.is_running() {
        assert!(start.elapsed().as_secs() < 60, "workspace did not finish");
        h.step();
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    h.run();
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
    assert!(s
        .solved
        .scene
        .as_ref()
        .is_some_and(|sc| sc.spheres.len() > s.solved.scene_base_spheres));
    h.snapshot_options(
        "ui_workspace",
        &SnapshotOptions::new().threshold(2.0).max_failed_pixels(200),
    );
}

#[test]
fn the_drawn_points_are_capped_and_hidden_with_the_toggle() {
    use cdpr::ui::workspace::{sync_scene, WorkspaceView, MAX_DRAWN_POINTS};
    let mut s = ViewerState::seed();
    s.workspace.resolution = 24;
    s.workspace.show = true;
    WorkspaceView::start(&mut s);
    let start = std::time::Instant::now();
    while s.workspace.is_running() {
        assert!(start.elapsed().as_secs() < 60, "workspace did not finish");
        s.workspace.poll();
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    sync_scene(&mut s);
    let feasible = s.workspace.result.as_ref().expect("result").points.len();
    assert!(feasible > MAX_DRAWN_POINTS, "{feasible}");
    let (drawn, kept) = s.workspace.drawn_counts();
    assert_eq!(kept, feasible);
    assert!(
        drawn <= MAX_DRAWN_POINTS && drawn * 2 > MAX_DRAWN_POINTS,
        "{drawn}"
    );
    let scene = s.solved.scene.as_ref().expect("scene");
    let points = &scene.spheres[s.solved.scene_base_spheres..];
    assert_eq!(points.len(), drawn);
    assert!(points
        .iter()
        .all(|p| p.center.is_finite() && p.radius.is_finite() && p.radius > 0.0));
    // A new pose rebuilds the scene; the points come back after the robot's spheres.
    s.inputs.pose.position[0] = 0.2;
    s.solve();
    sync_scene(&mut s);
    let scene = s.solved.scene.as_ref().expect("scene");
    assert_eq!(scene.spheres.len(), s.solved.scene_base_spheres + drawn);
    s.workspace.show = false;
    sync_scene(&mut s);
    let scene = s.solved.scene.as_ref().expect("scene");
    assert_eq!(scene.spheres.len(), s.solved.scene_base_spheres);
}
