//! Hovering a cable in the 3D view: which cable is under the cursor, and what to say about it.
//!
//! [`cable_under`] projects each drawn cable's straight segment, exit point to platform point
//! (a slack cable's chord), with the view's camera and takes the cable whose segment passes
//! nearest the cursor in screen space, within [`PICK_RADIUS_PX`] points; a cable with an end
//! behind the camera is not picked. [`cable_text`] is the tooltip: the cable's tension (the one the verdict judges:
//! [`Assessment::tensions`]), its limits
//! (the robot file's or the panel's override, as the solver used them) and its length, from the
//! assessment, never from the f32 scene. Pure functions of plain data; the view calls them.

use glam::Vec2;

use crate::core::Assessment;
use crate::numbers::fixed;
use crate::render::{Camera, Scene};

use super::gizmo::{distance_to_segment, ray_box, Ray};

/// Farthest the cursor may be from a cable's projected segment to pick it, points.
pub const PICK_RADIUS_PX: f32 = 6.0;

/// The number (1..N) of the cable whose projected segment passes nearest `cursor` (pixels from
/// the view's top left in a view of `size`), if one passes within [`PICK_RADIUS_PX`].
pub fn cable_under(scene: &Scene, camera: &Camera, size: Vec2, cursor: Vec2) -> Option<usize> {
    scene
        .cables
        .iter()
        .filter_map(|c| {
            let (a, _) = camera.world_to_screen(c.start, size)?;
            let (b, _) = camera.world_to_screen(c.end, size)?;
            let d = distance_to_segment(cursor, a, b);
            (d <= PICK_RADIUS_PX).then_some((c.number, d))
        })
        .min_by(|x, y| x.1.total_cmp(&y.1))
        .map(|(n, _)| n)
}

/// "cable 3: 512.3 N (limits 0 to ∞ N), length 2.3451 m", with "outside its limits" when it is;
/// `None` for a number that is not a cable or without kinematics and tensions.
pub fn cable_text(a: &Assessment, number: usize) -> Option<String> {
    let i = number.checked_sub(1)?;
    let limits = a.robot.cables.get(i)?.limits;
    let length = *a.cables.as_ref()?.lengths.get(i)?;
    let tension = *a.tensions()?.get(i)?;
    let max = if limits.max.is_finite() {
        fixed(limits.max, 1)
    } else {
        "∞".to_owned()
    };
    let outside = if limits.contains(tension, 1e-6) {
        ""
    } else {
        ", outside its limits"
    };
    Some(format!(
        "cable {number}: {} N (limits {} to {max} N{outside}), length {length:.4} m",
        fixed(tension, 1),
        fixed(limits.min, 1)
    ))
}

/// The obstacle of `a`'s room nearest the camera under `cursor` (a ray through the pixel against
/// each box), and what to say about it: its name, and what hits it if anything does ("machine:
/// finger 1 hits it (-0.100 m)"), else its distance to the robot.
pub fn obstacle_text(a: &Assessment, camera: &Camera, size: Vec2, cursor: Vec2) -> Option<String> {
    let (origin, dir) = camera.screen_ray(cursor, size);
    let ray = Ray { origin, dir };
    let v = |p: &nalgebra::Vector3<f64>| glam::Vec3::new(p.x as f32, p.y as f32, p.z as f32);
    let o = a
        .room
        .obstacles
        .iter()
        .filter_map(|o| {
            let c = &o.cuboid;
            let q = c.rotation;
            let rotation = glam::Quat::from_xyzw(q.i as f32, q.j as f32, q.k as f32, q.w as f32);
            ray_box(&ray, v(&c.center), rotation, v(&c.half)).map(|t| (o, t))
        })
        .min_by(|x, y| x.1.total_cmp(&y.1))?
        .0;
    let hits: Vec<String> = a
        .collisions
        .iter()
        .flat_map(|r| r.collisions.iter())
        .filter(|c| c.obstacle == o.name)
        .map(|c| c.describe())
        .collect();
    Some(if hits.is_empty() {
        format!("obstacle '{}'", o.name)
    } else {
        format!("obstacle '{}': {}", o.name, hits.join("; "))
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::{assess, load_robot, Pose, Scenario};
    use crate::render::scene::Layers;
    use crate::render::{SceneStyle, ViewPreset};

    fn assessment() -> Assessment {
        let robot = load_robot("seed8").expect("robot");
        let pose = Pose::from_rpy_deg([0.4, -0.3, 1.2], [0.0, 0.0, 15.0]).expect("pose");
        assess(&Scenario {
            gravity: true,
            ..Scenario::new(robot, pose)
        })
    }

    #[test]
    fn the_cable_through_the_cursor_is_picked_and_described() {
        let a = assessment();
        let scene = Scene::build(&a, &Layers::default(), &SceneStyle::default()).expect("scene");
        let size = Vec2::new(800.0, 600.0);
        let mut camera = Camera::default();
        camera.set_preset(ViewPreset::Iso);
        camera.fit(scene.bounds.0, scene.bounds.1, size.x / size.y);
        // A point a quarter along each cable's projection picks that cable (the nearest one,
        // where two cross), and one far from every cable picks none.
        let mut picked = 0;
        for c in &scene.cables {
            let (p, _) = camera.world_to_screen(c.start, size).expect("in view");
            let (q, _) = camera.world_to_screen(c.end, size).expect("in view");
            let at = p.lerp(q, 0.25);
            let got = cable_under(&scene, &camera, size, at).expect("a cable");
            let other = &scene.cables[got - 1];
            let (op, _) = camera.world_to_screen(other.start, size).expect("in view");
            let (oq, _) = camera.world_to_screen(other.end, size).expect("in view");
            assert!(distance_to_segment(at, op, oq) < 1e-3, "cable {}", c.number);
            picked += usize::from(got == c.number);
        }
        assert!(picked >= 6, "{picked} of 8 picked by themselves");
        assert_eq!(
            cable_under(&scene, &camera, size, Vec2::new(1.0, 1.0)),
            None
        );
        // The text: tension, limits and length as the solver has them.
        let t = a.solution.as_ref().expect("solution").tensions[2];
        let l = a.cables.as_ref().expect("cables").lengths[2];
        let text = cable_text(&a, 3).expect("text");
        assert_eq!(
            text,
            format!("cable 3: {t:.1} N (limits 0.0 to ∞ N), length {l:.4} m")
        );
        assert!(cable_text(&a, 0).is_none() && cable_text(&a, 9).is_none());
    }
}
