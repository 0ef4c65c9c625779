//! The robot's own boxes in a scene: the frame's members (pillars and beams round the exit
//! points) and the platform box with the gripper's fingers, in their colours or as a ghost.

use glam::{Quat, Vec2, Vec3};

use super::colormap::Rgba8;
use super::primitives::{palette, quat, v3, BoxKind, SceneBox};
use crate::core::Robot;

/// The platform box and the gripper fingers at `pose`, in their own colours, or all in `color`
/// and 3 % larger (a ghost: its faces then never fight with a solid box in the same place).
pub fn platform_boxes(
    robot: &Robot,
    pose: &crate::core::Pose,
    color: Option<Rgba8>,
    holds: Option<bool>,
    out: &mut Vec<SceneBox>,
) {
    let grow = if color.is_some() { 1.03 } else { 1.0 };
    let rotation = quat(&pose.rotation);
    let p = &robot.platform;
    out.push(SceneBox {
        kind: BoxKind::Platform,
        center: v3(&pose.world_from_platform(&p.box_center)),
        rotation,
        size: grow * v3(&p.size),
        color: color.unwrap_or(palette::PLATFORM),
    });
    if let Some(g) = &robot.gripper {
        let offset = g.grip_width / 2.0 + g.finger_size.y / 2.0;
        let finger = match holds {
            None => palette::FINGER,
            Some(true) => palette::FINGER_HOLDS,
            Some(false) => palette::FINGER_SLIPS,
        };
        for side in [1.0, -1.0] {
            let c = g.tool_offset + nalgebra::Vector3::new(0.0, side * offset, 0.0);
            out.push(SceneBox {
                kind: BoxKind::Finger,
                center: v3(&pose.world_from_platform(&c)),
                rotation,
                size: grow * v3(&g.finger_size),
                color: color.unwrap_or(finger),
            });
        }
        if holds.is_some() {
            // The handle between the contact planes, hanging below the fingers.
            let size =
                nalgebra::Vector3::new(0.5 * g.finger_size.x, g.grip_width, 1.6 * g.finger_size.z);
            let c = g.tool_offset - nalgebra::Vector3::new(0.0, 0.0, 0.3 * g.finger_size.z);
            out.push(SceneBox {
                kind: BoxKind::Object,
                center: v3(&pose.world_from_platform(&c)),
                rotation,
                size: v3(&size),
                color: palette::OBJECT,
            });
        }
    }
}

/// Pillars at the corners of the exit points' box, beams along its top edges, and a ring of beams at
/// every lower height where exit points sit.
pub fn frame_members(robot: &Robot, lo: Vec3, hi: Vec3, member: f32, out: &mut Vec<SceneBox>) {
    let mut push = |a: Vec3, b: Vec3| {
        let d = b - a;
        let len = d.length();
        if len < member {
            return;
        }
        let size = Vec3::new(member, member, len + member);
        out.push(SceneBox {
            kind: BoxKind::FrameMember,
            center: 0.5 * (a + b),
            rotation: Quat::from_rotation_arc(Vec3::Z, d / len),
            size,
            color: palette::FRAME,
        });
    };
    let corners = [
        Vec2::new(lo.x, lo.y),
        Vec2::new(hi.x, lo.y),
        Vec2::new(hi.x, hi.y),
        Vec2::new(lo.x, hi.y),
    ];
    let top = hi.z;
    for c in corners {
        push(c.extend(lo.z), c.extend(top));
    }
    let mut heights: Vec<f32> = vec![top];
    for c in &robot.cables {
        let z = c.frame_point.z as f32;
        if z > lo.z + member && heights.iter().all(|h| (h - z).abs() > member) {
            heights.push(z);
        }
    }
    for z in heights {
        for k in 0..4 {
            push(corners[k].extend(z), corners[(k + 1) % 4].extend(z));
        }
    }
}
