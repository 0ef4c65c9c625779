//! Real cables in the scene: sagging cables as their curves and exit pulleys as wheels.
//!
//! The geometry comes from the core: the curves are [`crate::core::cable::cable_curves`] (the
//! catenary of each sagging cable, from its exit to the platform), the wheels
//! [`crate::core::cable::pulley_path`] (the wheel turned about its swivel axis into the cable's
//! plane, its centre and the wrapped arc). This file only turns them into rods
//! ([`super::path::polyline_rods`], the same rods as the motion path): a curve's sag below its
//! chord can be drawn `exaggeration` times larger (the viewer's slider; 1 is true to scale), a
//! wheel is a ring of rods in the cable plane with the wrapped arc in the cable's colour.

use glam::Vec3;

use super::colormap::Rgba8;
use super::path::polyline_rods;
use super::primitives::{palette, SceneArrow};
use crate::core::cable::{pulley_path, CableModel, ModelStatics, SaggingStatus};
use crate::core::Robot;

/// Points per drawn catenary (the snapshot and the viewer).
pub const CURVE_POINTS: usize = 48;

/// The status line's row for a cable model: its name and outcome (`cable model catenary:
/// converged in 6 iterations, residual …, tensions feasible`), and the exaggeration when it is
/// not 1.
pub fn model_words(statics: &ModelStatics, exaggeration: f32) -> String {
    let mut words = match (&statics.sagging, statics.model) {
        (Some(sag), model) if sag.status == SaggingStatus::Converged => format!(
            "cable model {model}: converged in {} iterations, residual {:.1e} N, tensions {}",
            sag.iterations, sag.residual, sag.tension_status
        ),
        (Some(sag), model) => format!(
            "cable model {model}: {} (iteration {})",
            sag.status, sag.iterations
        ),
        (None, CableModel::Elastic) => {
            "cable model elastic: straight cables that stretch (L0 = l / (1 + t/EA))".to_owned()
        }
        (None, model) => format!("cable model {model}"),
    };
    if exaggeration != 1.0 && statics.sagging.is_some() {
        // Two decimals at most (a dragged slider gives any float).
        let f = format!("{exaggeration:.2}");
        let f = f.trim_end_matches('0').trim_end_matches('.');
        words.push_str(&format!("; sag drawn ×{f}"));
    }
    words
}

/// Rods of the ring drawn for a wheel.
const WHEEL_SEGMENTS: usize = 24;

fn v3(v: &nalgebra::Vector3<f64>) -> Vec3 {
    Vec3::new(v.x as f32, v.y as f32, v.z as f32)
}

/// `points` (from the exit to the platform) with their distance below the chord scaled by
/// `exaggeration`: each point moves away from its projection on the chord, so the end points stay
/// where they are. An exaggeration that is not finite or not positive leaves the points as they are.
pub fn exaggerate_sag(points: &[Vec3], exaggeration: f32) -> Vec<Vec3> {
    let (Some(&a), Some(&b)) = (points.first(), points.last()) else {
        return Vec::new();
    };
    let d = b - a;
    let d2 = d.length_squared();
    if !(exaggeration.is_finite() && exaggeration > 0.0) || d2 < 1e-12 {
        return points.to_vec();
    }
    points
        .iter()
        .map(|&p| {
            let on_chord = a + d * ((p - a).dot(d) / d2);
            on_chord + (p - on_chord) * exaggeration
        })
        .collect()
}

/// The rods of a curved cable (`curve` from [`crate::core::cable::cable_curves`], more than two
/// points), its sag scaled by `exaggeration`.
pub fn curve_rods(
    curve: &[nalgebra::Vector3<f64>],
    exaggeration: f32,
    radius: f32,
    color: Rgba8,
    out: &mut Vec<SceneArrow>,
) {
    let points: Vec<Vec3> = curve.iter().map(v3).collect();
    polyline_rods(&exaggerate_sag(&points, exaggeration), radius, color, out);
}

/// The wheels of `robot`'s pulleys at the platform points `platform` (world, m): per cable with a
/// pulley, a ring of the pulley's radius in the cable's plane (rim `rim` thick, at most a fifth
/// of the radius) and the wrapped arc in the
/// cable's colour `colors[i]`. A platform point inside its wheel (no tangent) draws no wheel.
pub fn pulley_wheels(
    robot: &Robot,
    platform: &[nalgebra::Vector3<f64>],
    colors: &[Rgba8],
    rim: f32,
    cable_radius: f32,
    out: &mut Vec<SceneArrow>,
) {
    for (i, c) in robot.cables.iter().enumerate() {
        let (Some(pulley), Some(b)) = (&c.properties.pulley, platform.get(i)) else {
            continue;
        };
        let Some(path) = pulley_path(&c.frame_point, pulley, b) else {
            continue;
        };
        let axis = pulley.entry_axis();
        let (center, e, r) = (path.wheel_center, path.swivel_direction, pulley.radius);
        let ring: Vec<Vec3> = (0..=WHEEL_SEGMENTS)
            .map(|k| {
                let phi = std::f64::consts::TAU * k as f64 / WHEEL_SEGMENTS as f64;
                v3(&(center + (e * phi.cos() + axis * phi.sin()) * r))
            })
            .collect();
        // A rim at most a fifth of the wheel's radius, so a small wheel still reads as a ring.
        polyline_rods(&ring, rim.min(0.2 * r as f32), palette::PULLEY, out);
        let arc: Vec<Vec3> = path.arc_points(&axis, 12).iter().map(v3).collect();
        let color = colors.get(i).copied().unwrap_or(palette::PULLEY);
        polyline_rods(&arc, cable_radius, color, out);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::cable::{cable_curves, model_statics};
    use crate::core::model_file::load_robot;
    use crate::core::{assess, Assessment, Pose, Scenario};
    use crate::render::scene::{CableLayer, Layers, Scene, SceneStyle};

    /// CoGiRo (4 mm steel) with the 0.1 m swivelling pulleys of its WireX file, at
    /// (0.5, -0.3, 2) m under its weight, with the sagging statics.
    fn cogiro_catenary() -> (Assessment, ModelStatics) {
        let mut robot = load_robot("cogiro").expect("built in");
        for c in &mut robot.cables {
            c.properties.pulley = Some(
                crate::core::cable::Pulley::new(
                    0.1,
                    nalgebra::Vector3::z(),
                    crate::core::cable::PulleySide::Over,
                )
                .expect("pulley"),
            );
        }
        let pose = Pose::from_rpy_deg([0.5, -0.3, 2.0], [0.0; 3]).expect("pose");
        let a = assess(&Scenario {
            gravity: true,
            ..Scenario::new(robot, pose)
        });
        let (Some(cables), Some(solution)) = (&a.cables, &a.solution) else {
            panic!("no solution: {}", a.verdict);
        };
        let statics = model_statics(
            &a.robot,
            cables,
            &a.pose,
            &a.wrench,
            a.method,
            solution,
            CableModel::Catenary,
        );
        (a, statics)
    }

    /// The largest vertical distance of `points` below the chord from the first to the last, m.
    fn sag_below_chord(points: &[Vec3]) -> f32 {
        let (a, b) = (points[0], points[points.len() - 1]);
        let span = (b - a).truncate().length();
        points
            .iter()
            .map(|p| {
                let t = (*p - a).truncate().length() / span;
                a.z + t * (b.z - a.z) - p.z
            })
            .fold(f32::MIN, f32::max)
    }

    #[test]
    fn drawn_catenaries_run_from_exit_to_attachment_and_sag_as_the_core_says() {
        let (a, statics) = cogiro_catenary();
        let cables = a.cables.as_ref().expect("state");
        let sag = statics.sagging.as_ref().expect("catenary");
        assert!(sag.is_feasible(), "{}", sag.status);
        let curves = cable_curves(&a.robot, cables, Some(&statics), 64);
        for (i, curve) in curves.iter().enumerate() {
            let mut rods = Vec::new();
            curve_rods(curve, 1.0, 0.01, [1, 2, 3, 255], &mut rods);
            assert_eq!(rods.len(), 63);
            let exit = v3(&cables.exit_point(&a.robot, i));
            let b = v3(&cables.platform_points_world[i]);
            // The exit is the pulley's tangent point, not the frame point.
            assert!(exit.distance(v3(&a.robot.cables[i].frame_point)) > 0.01);
            assert!(rods[0].start.distance(exit) < 1e-5, "cable {}", i + 1);
            assert!(rods[62].end.distance(b) < 1e-5, "cable {}", i + 1);
            let mut points: Vec<Vec3> = rods.iter().map(|r| r.start).collect();
            points.push(rods[62].end);
            // The lowest drawn point below the chord is the core's sag (to the polyline's
            // sampling: 64 points of a smooth curve, 0.5 %).
            let drawn = sag_below_chord(&points);
            let core = sag.max_sag[i] as f32;
            assert!(core > 0.01 && core < 0.03, "cable {}: {core}", i + 1);
            assert!(
                (drawn - core).abs() < 5e-3 * core,
                "cable {}: drawn {drawn} core {core}",
                i + 1
            );
            // Exaggerated ten times, it sags ten times as much, between the same ends.
            let mut big = Vec::new();
            curve_rods(curve, 10.0, 0.01, [1, 2, 3, 255], &mut big);
            let mut bp: Vec<Vec3> = big.iter().map(|r| r.start).collect();
            bp.push(big[62].end);
            assert!(bp[0].distance(exit) < 1e-5 && bp[63].distance(b) < 1e-5);
            let drawn10 = sag_below_chord(&bp);
            assert!((drawn10 / drawn - 10.0).abs() < 1e-2, "{drawn10} {drawn}");
        }
    }

    #[test]
    fn pulley_wheels_lie_in_the_cable_plane_through_the_tangent_point() {
        let (a, _) = cogiro_catenary();
        let cables = a.cables.as_ref().expect("state");
        let colors = [[200, 10, 10, 255]; 8];
        let mut rods = Vec::new();
        pulley_wheels(
            &a.robot,
            &cables.platform_points_world,
            &colors,
            1.0,
            0.01,
            &mut rods,
        );
        assert_eq!(rods.len(), 8 * (WHEEL_SEGMENTS + 11));
        for (i, wheel) in rods.chunks(WHEEL_SEGMENTS + 11).enumerate() {
            let c = &a.robot.cables[i];
            let pulley = c.properties.pulley.expect("cogiro has pulleys");
            let path = pulley_path(&c.frame_point, &pulley, &cables.platform_points_world[i])
                .expect("tangent");
            let (center, r) = (v3(&path.wheel_center), pulley.radius as f32);
            let normal = v3(&path.swivel_direction.cross(&pulley.entry_axis()));
            let b = v3(&cables.platform_points_world[i]);
            // The platform point is in the wheel's plane.
            assert!((b - center).dot(normal).abs() < 1e-4, "cable {}", i + 1);
            let (ring, arc) = wheel.split_at(WHEEL_SEGMENTS);
            for rod in ring {
                assert!((rod.start.distance(center) - r).abs() < 1e-5);
                assert!((rod.start - center).dot(normal).abs() < 1e-5);
                assert_eq!(rod.color, palette::PULLEY);
                // The rim is at most a fifth of the radius.
                assert!((rod.radius - 0.2 * r).abs() < 1e-7);
            }
            // The wrapped arc, in the cable's colour, from the entry point u to the exit point.
            assert!(arc[0].start.distance(v3(&c.frame_point)) < 1e-5);
            assert!(arc[10].end.distance(v3(&cables.exit_point(&a.robot, i))) < 1e-5);
            assert!(arc.iter().all(|r| r.color == colors[i] && r.radius == 0.01));
        }
    }

    #[test]
    fn a_cable_layer_curves_the_cables_and_names_the_model() {
        let (a, statics) = cogiro_catenary();
        let cables = a.cables.as_ref().expect("state");
        let curves = cable_curves(&a.robot, cables, Some(&statics), 16);
        let style = SceneStyle::default();
        let plain = Scene::build(&a, &Layers::default(), &style).expect("scene");
        let layered = Scene::build(
            &a,
            &Layers {
                cables: Some(CableLayer {
                    curves: &curves,
                    sag_exaggeration: 1.0,
                    status: "cable model catenary",
                }),
                ..Layers::default()
            },
            &style,
        )
        .expect("scene");
        assert!(plain.cables.iter().all(|c| c.is_straight()));
        assert!(layered.cables.iter().all(|c| c.curved && !c.is_straight()));
        assert_eq!(plain.status.cable_model, None);
        assert_eq!(
            layered.status.cable_model.as_deref(),
            Some("cable model catenary")
        );
        // 15 rods per curve on top of the same wheels.
        assert_eq!(layered.arrows.len(), plain.arrows.len() + 8 * 15);
        // Both start the cables at the pulleys' tangent points.
        for (p, l) in plain.cables.iter().zip(&layered.cables) {
            assert_eq!(p.start, l.start);
        }
    }

    #[test]
    fn exaggeration_scales_the_distance_to_the_chord_and_keeps_the_ends() {
        let points = [
            Vec3::new(0.0, 0.0, 2.0),
            Vec3::new(1.0, 0.0, 0.9),
            Vec3::new(2.0, 0.0, 0.0),
        ];
        let e = exaggerate_sag(&points, 10.0);
        assert_eq!(e[0], points[0]);
        assert_eq!(e[2], points[2]);
        // The middle point is 0.1 below the chord's (1, 0, 1) along z; its offset from the chord
        // (perpendicular part) grows ten times.
        let chord = (points[2] - points[0]).normalize();
        let off = |p: Vec3| {
            let q = p - points[0];
            q - chord * q.dot(chord)
        };
        assert!((off(e[1]) - 10.0 * off(points[1])).length() < 1e-5);
        assert!((exaggerate_sag(&points, 1.0)[1] - points[1]).length() < 1e-6);
        assert_eq!(exaggerate_sag(&points, f32::NAN), points.to_vec());
    }
}
