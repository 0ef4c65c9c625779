//! The picture of `cdpr workspace --png`: the robot at its home pose with the feasible grid points
//! drawn as small spheres coloured by capacity margin (viridis, 0 N dark to the largest margin
//! bright), rendered offscreen by the project's renderer.

use std::path::Path;

use glam::Vec3;
use nalgebra::Vector3;

use crate::core::kinematics::ik;
use crate::core::tension::{TensionMethod, TensionSolver};
use crate::core::workspace::WorkspaceOptions;
use crate::core::{gravity_wrench, Pose, Robot};
use crate::palette::margin_color;
use crate::render::offscreen::SnapshotView;
use crate::render::scene::SceneSphere;
use crate::render::{write_png_atomic, Offscreen, Scene, SceneStyle, ViewPreset};

use super::snapshot::render_error;
use super::CliError;

/// Picture size, pixels.
const SIZE: [u32; 2] = [1280, 720];

/// Renders `points` (feasible positions with their margins, N) and writes the PNG atomically.
pub fn write(
    robot: &Robot,
    options: &WorkspaceOptions,
    points: &[(Vector3<f64>, f64)],
    margin_scale: f64,
    path: &Path,
) -> Result<(), CliError> {
    let pose = Pose {
        position: robot.home_position,
        rotation: options.orientations.first().copied().unwrap_or_default(),
    };
    let cables = ik(robot, &pose)?;
    let solution = TensionSolver::new().solve(
        robot,
        &cables,
        &gravity_wrench(robot, &pose),
        TensionMethod::ExactQp,
    )?;
    let mut scene = Scene::build(robot, &pose, &cables, &solution, &SceneStyle::default())
        .map_err(render_error)?;
    let (lo, hi) = robot.frame_bounds();
    let extent = (hi - lo).max();
    let radius = (extent / 160.0) as f32;
    for (p, margin) in points {
        scene.spheres.push(SceneSphere {
            center: Vec3::new(p.x as f32, p.y as f32, p.z as f32),
            radius,
            color: margin_color(*margin, margin_scale),
        });
    }
    let mut offscreen = Offscreen::new().map_err(render_error)?;
    let camera =
        SnapshotView::Preset(ViewPreset::Iso).camera(&scene, SIZE[0] as f32 / SIZE[1] as f32);
    let image = offscreen
        .render(&scene, &camera, SIZE, false)
        .map_err(render_error)?;
    write_png_atomic(path, &image).map_err(render_error)
}
