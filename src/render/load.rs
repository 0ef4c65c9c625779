//! The load layer of a scene: arrows for the applied wrench and for the weight.
//!
//! A [`LoadLayer`] is plain data: the external wrench besides gravity (world frame, about the
//! platform origin, as the panel and `--wrench` give it) and whether the weight is added.
//! [`load_arrows`] turns it into [`SceneArrow`]s drawn over everything: the applied force as an
//! arrow along the force ending at the platform origin, where it acts ([`palette::FORCE`]; ending
//! there, it stays clear of the pose gizmo's axis arrows); the weight of platform and payload as
//! an arrow starting at their combined centre of mass and pointing along gravity
//! ([`palette::WEIGHT`]); the applied moment as a thin rod from the platform origin along the
//! moment's axis and, at its end, a curved arrow three quarters of a turn around that axis,
//! turning by the right-hand rule ([`palette::MOMENT`]; lifted along the axis so that it does not
//! lie on the gizmo's ring). The two force arrows share one scale: the larger is
//! [`LONGEST`] × the frame's diagonal long, the other in proportion but never shorter than a tenth
//! of that (so a small force next to a large weight stays visible). The moment's arc has a fixed
//! size (its magnitude is in the panel, not in the picture). A force or moment below 1e-9 of
//! the largest (or below 1e-9 N, N·m) draws nothing. Nothing here knows the UI or a GPU.

use glam::Vec3;

use crate::core::{Assessment, Wrench};

use super::primitives::{v3, SceneArrow};

/// Length of the longer force arrow, as a share of the frame's diagonal.
pub const LONGEST: f32 = 0.18;
/// Radius of the moment's arc, as a share of the frame's diagonal.
pub const ARC_RADIUS: f32 = 0.06;
/// How far the moment's arc sits from the platform origin along the axis, share of the diagonal.
pub const ARC_LIFT: f32 = 0.08;
/// Length of the moment arc's head in shaft radii (the renderer draws heads 2.6 radii wide).
pub const HEAD_LENGTH: f32 = 10.0;

/// Colours of the load arrows, sRGB.
pub mod palette {
    use super::super::colormap::Rgba8;
    /// The applied force.
    pub const FORCE: Rgba8 = [255, 200, 40, 255];
    /// The applied moment.
    pub const MOMENT: Rgba8 = [80, 200, 255, 255];
    /// The weight at the centre of mass.
    pub const WEIGHT: Rgba8 = [200, 120, 255, 255];
}

/// The load to draw: the applied wrench and whether the weight is on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadLayer {
    /// External wrench besides gravity, world frame, about the platform origin (N, N·m).
    pub applied: Wrench,
    /// Draw the weight of platform and payload at their centre of mass.
    pub gravity: bool,
}

/// Where the weight of platform and payload acts, world, m, and the weight, N (`None` without
/// mass or gravity).
pub fn weight_at(a: &Assessment) -> Option<(Vec3, Vec3)> {
    let robot = &a.robot;
    let m = robot.total_mass();
    let weight = robot.gravity * m;
    if !(m > 0.0 && weight.norm() > 1e-9) {
        return None;
    }
    let com = (robot.platform.center_of_mass * robot.platform.mass
        + robot.payload_center() * robot.payload_mass)
        / m;
    Some((v3(&a.pose.world_from_platform(&com)), v3(&weight)))
}

/// The arrows of `layer` for the pose of `a`, in a frame `diag` m across.
pub fn load_arrows(a: &Assessment, layer: &LoadLayer, diag: f32, out: &mut Vec<SceneArrow>) {
    let radius = 0.0025 * diag;
    let origin = v3(&a.pose.position);
    let force = v3(&layer.applied.force);
    let weight = layer.gravity.then(|| weight_at(a)).flatten();
    let fmax = force.length().max(weight.map_or(0.0, |(_, w)| w.length()));
    let longest = LONGEST * diag;
    let mut arrow = |at: Vec3, f: Vec3, tip_at_point: bool, color| {
        let n = f.length();
        if !(n.is_finite() && n > 1e-9 && n > 1e-9 * fmax) {
            return;
        }
        let len = (longest * n / fmax).max(0.1 * longest);
        let (start, end) = if tip_at_point {
            (at - f / n * len, at)
        } else {
            (at, at + f / n * len)
        };
        out.push(SceneArrow {
            start,
            end,
            radius,
            color,
            head: true,
            head_length: None,
            on_top: true,
        });
    };
    arrow(origin, force, true, palette::FORCE);
    if let Some((at, w)) = weight {
        arrow(at, w, false, palette::WEIGHT);
    }
    moment_arc(origin, v3(&layer.applied.moment), diag, radius, out);
}

/// A rod from `origin` along `moment`, then three quarters of a turn around that axis at the rod's
/// end, turning by the right-hand rule: 24 rods and a last stretch with a head.
fn moment_arc(origin: Vec3, moment: Vec3, diag: f32, radius: f32, out: &mut Vec<SceneArrow>) {
    let n = moment.length();
    if !(n.is_finite() && n > 1e-9) {
        return;
    }
    let axis = moment / n;
    let u = axis.any_orthonormal_vector();
    let v = axis.cross(u);
    let r = ARC_RADIUS * diag;
    let center = origin + ARC_LIFT * diag * axis;
    out.push(SceneArrow {
        start: origin,
        end: center,
        radius: 0.5 * radius,
        color: palette::MOMENT,
        head: false,
        head_length: None,
        on_top: true,
    });
    let at = |deg: f32| {
        let t = deg.to_radians();
        center + r * (t.cos() * u + t.sin() * v)
    };
    const RODS: usize = 24;
    const BODY_DEG: f32 = 230.0;
    const END_DEG: f32 = 270.0;
    for k in 0..RODS {
        let (a, b) = (k as f32, (k + 1) as f32);
        out.push(SceneArrow {
            start: at(BODY_DEG * a / RODS as f32),
            end: at(BODY_DEG * b / RODS as f32),
            radius,
            color: palette::MOMENT,
            head: false,
            head_length: None,
            on_top: true,
        });
    }
    // The last 40° carry the head, twice as long as it is wide (at the renderer's share of
    // this short piece it was wider than long: a blob).
    out.push(SceneArrow {
        start: at(BODY_DEG),
        end: at(END_DEG),
        radius,
        color: palette::MOMENT,
        head: true,
        head_length: Some(HEAD_LENGTH * radius),
        on_top: true,
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::{assess, load_robot, Pose, Robot, Scenario};
    use nalgebra::Vector3;

    fn assessment(robot: Robot, pose: Pose) -> Assessment {
        let mut s = Scenario::new(robot, pose);
        s.gravity = true;
        assess(&s)
    }

    fn layer(force: [f64; 3], moment: [f64; 3], gravity: bool) -> LoadLayer {
        LoadLayer {
            applied: Wrench {
                force: Vector3::from(force),
                moment: Vector3::from(moment),
            },
            gravity,
        }
    }

    #[test]
    fn the_weight_acts_at_the_mass_weighted_centre_and_points_along_gravity() {
        let mut robot = load_robot("seed8").expect("robot");
        robot.platform.center_of_mass = Vector3::new(0.1, 0.0, 0.0);
        robot.platform.mass = 30.0;
        robot.payload_mass = 10.0;
        let pose = Pose::from_rpy_deg([0.5, -0.4, 1.2], [0.0, 0.0, 90.0]).expect("pose");
        let a = assessment(robot.clone(), pose);
        let (at, w) = weight_at(&a).expect("a weight");
        // Yaw 90°: the platform's +x is the world's +y; the centre is 3/4 of the way to the
        // platform's centre of mass (30 of 40 kg), the payload at the platform (or tool) origin.
        let payload = pose.rotation.transform_vector(&robot.payload_center());
        let expect = Vector3::new(0.5, -0.4, 1.2)
            + (Vector3::new(0.0, 0.1, 0.0) * 30.0 + payload * 10.0) / 40.0;
        assert!((at - v3(&expect)).length() < 1e-5, "{at} vs {expect}");
        assert!((w - v3(&(robot.gravity * 40.0))).length() < 1e-3);
        // The same weight as the solver used: the total wrench's force without an applied one.
        assert!((w - v3(&a.wrench.force)).length() < 1e-3);
        // No mass: no arrow.
        let mut light = robot;
        light.platform.mass = 0.0;
        light.payload_mass = 0.0;
        assert!(weight_at(&assessment(light, pose)).is_none());
    }

    #[test]
    fn force_arrows_share_one_scale_and_the_moment_turns_right_handed() {
        let pose = Pose::from_rpy_deg([0.5, -0.4, 1.2], [0.0; 3]).expect("pose");
        let a = assessment(load_robot("seed8").expect("robot"), pose);
        let weight = weight_at(&a).expect("weight").1.length();
        let diag = 10.0;
        // A sideways force half the weight: half as long, along +x, ending at the origin.
        let mut out = Vec::new();
        let l = layer([0.5 * f64::from(weight), 0.0, 0.0], [0.0; 3], true);
        load_arrows(&a, &l, diag, &mut out);
        assert_eq!(out.len(), 2);
        let (f, w) = (out[0], out[1]);
        assert_eq!(f.end, Vec3::new(0.5, -0.4, 1.2));
        let fdir = (f.end - f.start).normalize();
        assert!((fdir - Vec3::X).length() < 1e-6);
        assert!(((w.end - w.start).length() - LONGEST * diag).abs() < 1e-4);
        assert!(((f.end - f.start).length() - 0.5 * LONGEST * diag).abs() < 1e-4);
        assert!((w.end - w.start).normalize().dot(Vec3::NEG_Z) > 0.999_999);
        assert!(f.head && w.head && f.on_top && w.on_top);
        assert_ne!(f.color, w.color);
        // Without gravity the force alone, at full length.
        out.clear();
        load_arrows(&a, &layer([3.0, 0.0, 0.0], [0.0; 3], false), diag, &mut out);
        assert_eq!(out.len(), 1);
        assert!(((out[0].end - out[0].start).length() - LONGEST * diag).abs() < 1e-4);
        // A moment about +z: a rod up the axis, then an arc of 25 pieces at the arc radius around
        // its end, turning counter-clockwise seen from +z (each piece's cross product with the
        // radius points along +z).
        out.clear();
        load_arrows(
            &a,
            &layer([0.0; 3], [0.0, 0.0, 20.0], false),
            diag,
            &mut out,
        );
        assert_eq!(out.len(), 26);
        let o = Vec3::new(0.5, -0.4, 1.2);
        let c = o + ARC_LIFT * diag * Vec3::Z;
        assert_eq!(out[0].start, o);
        assert!((out[0].end - c).length() < 1e-5 && !out[0].head);
        let out = &out[1..];
        for p in out {
            assert!(((p.start - c).length() - ARC_RADIUS * diag).abs() < 1e-4);
            assert!(((p.end - c).length() - ARC_RADIUS * diag).abs() < 1e-4);
            assert!((p.start - c).cross(p.end - c).normalize().dot(Vec3::Z) > 0.999);
            assert_eq!(p.color, palette::MOMENT);
        }
        assert!(out[24].head && !out[0].head);
        // Its head is longer than wide (the cone is 2 × 2.6 shaft radii across).
        let head = out[24].head_length.expect("a head length");
        assert!(head > 2.0 * 2.6 * out[24].radius, "{head}");
        assert!(head < (out[24].end - out[24].start).length());
        // Nothing applied, no gravity: nothing.
        let mut out = Vec::new();
        load_arrows(&a, &layer([0.0; 3], [0.0; 3], false), diag, &mut out);
        assert!(out.is_empty());
    }
}
