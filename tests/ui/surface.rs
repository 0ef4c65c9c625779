//! The workspace drawn as a surface, and its export (a module of `tests/ui.rs`, so it shares its
//! harnesses and link).

use super::{hosted_with_workspace, run_until, tall_harness, workspace_done};
use cdpr::render::scene::palette;
use cdpr::ui::ViewerState;
use egui_kittest::kittest::Queryable;
use egui_kittest::SnapshotOptions;

/// Computed at 10³, *surface* replaces the points by the closed surface of the feasible grid
/// points: every vertex lies within a cell of a feasible point, the platform's position is
/// marked by three rods drawn on top, and *points* brings the points back. *Export* writes
/// every feasible point, as the command line's PLY has them, or as a CSV with the same numbers; a
/// name that is neither `.ply` nor `.csv` is refused.
#[test]
fn the_workspace_surface_wraps_the_feasible_points_and_exports() {
    let mut state = ViewerState::seed();
    state.workspace.resolution = 10;
    let mut h = tall_harness(state);
    h.run();
    h.get_by_label("Workspace").click();
    h.run();
    h.get_by_label("show workspace").click();
    h.step();
    run_until(&mut h, 60.0, workspace_done);
    h.run();
    assert!(!h.state().scene.as_ref().expect("scene").points.is_empty());
    h.get_by_label("surface").click();
    h.run();
    let s = h.state();
    let r = s.workspace.result.as_ref().expect("a result");
    let scene = s.scene.as_ref().expect("scene");
    assert!(scene.points.is_empty(), "the surface replaces the points");
    let surface = scene.surface.as_ref().expect("a surface");
    assert!(surface.mesh.indices.len() > 100);
    let cell = r.grid.spacing().max();
    for v in &surface.mesh.vertices {
        let near = r.points.iter().any(|p| {
            (0..3).all(|k| (f64::from(v.position[k]) - p.position[k]).abs() <= cell * (1.0 + 1e-6))
        });
        assert!(
            near,
            "{:?} is more than a cell from every feasible point",
            v.position
        );
    }
    let marks: Vec<_> = scene
        .arrows
        .iter()
        .filter(|a| a.color == palette::POSE_MARK)
        .collect();
    assert_eq!(marks.len(), 3);
    assert!(marks.iter().all(|a| a.on_top));
    let o = s.assessment.pose.position;
    let mid = 0.5 * (marks[0].start + marks[0].end);
    assert!((f64::from(mid.z) - o.z).abs() < 1e-5);
    // Export.
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("ws.ply");
    h.state_mut().workspace.export_path = path.display().to_string();
    h.get_by_label("Export").click();
    h.run();
    let text = std::fs::read_to_string(&path).expect("the file");
    let (header, body) = text.split_once("end_header\n").expect("PLY");
    let feasible = h
        .state()
        .workspace
        .result
        .as_ref()
        .expect("result")
        .points
        .len();
    assert!(
        header.contains(&format!("element vertex {feasible}\n")),
        "{header}"
    );
    assert_eq!(body.lines().count(), feasible);
    let first = &h.state().workspace.result.as_ref().expect("result").points[0];
    let xyz: Vec<f64> = body
        .lines()
        .next()
        .expect("a line")
        .split(' ')
        .take(3)
        .map(|t| t.parse().expect("a number"))
        .collect();
    // Written with 6 decimals.
    for (written, p) in xyz.iter().zip(first.position) {
        assert!((written - p).abs() <= 5e-7, "{xyz:?} {:?}", first.position);
    }
    let message = h.state().view.message.clone().expect("a message");
    assert!(
        !message.is_error
            && message
                .text
                .contains(&format!("{feasible} feasible points"))
    );
    // The same points as CSV, with the PLY's numbers.
    let csv_path = dir.path().join("ws.csv");
    h.state_mut().workspace.export_path = csv_path.display().to_string();
    h.get_by_label("Export").click();
    h.run();
    let csv = std::fs::read_to_string(&csv_path).expect("the CSV");
    let mut rows = csv.lines();
    assert_eq!(rows.next(), Some("x,y,z,margin"));
    assert_eq!(rows.clone().count(), feasible);
    for (row, vertex) in rows.zip(body.lines()) {
        let a: Vec<&str> = row.split(',').collect();
        let b: Vec<&str> = vertex.split(' ').take(4).collect();
        assert_eq!(a, b);
    }
    h.state_mut().workspace.export_path = dir.path().join("ws.txt").display().to_string();
    h.get_by_label("Export").click();
    h.run();
    let message = h.state().view.message.clone().expect("a message");
    assert!(
        message.is_error && message.text.contains(".ply or .csv"),
        "{}",
        message.text
    );
    assert!(!dir.path().join("ws.txt").exists());
    h.get_by_label("points").click();
    h.run();
    let scene = h.state().scene.as_ref().expect("scene");
    assert!(scene.surface.is_none() && !scene.points.is_empty());
}

#[test]
fn snapshot_of_the_workspace_surface() {
    let mut state = ViewerState::seed();
    state.inputs.pose.position = [0.4, -0.3, 1.2];
    state.workspace.resolution = 16;
    state.workspace.draw_surface = true;
    let mut h = hosted_with_workspace(state);
    h.run_steps(4);
    h.run();
    let s = &h.state().state;
    assert!(s.scene.as_ref().is_some_and(|sc| sc.surface.is_some()));
    h.snapshot_options(
        "ui_workspace_surface",
        &SnapshotOptions::new().threshold(2.0).max_failed_pixels(200),
    );
}
