//! Interference of the cables: the least distance between two cable segments that share no end
//! point (closest points of two segments, Ericson §5.1.9) and whether a cable passes through the
//! platform's box (a slab test).

use nalgebra::Vector3;

use crate::kinematics::CableState;
use crate::pose::Pose;
use crate::robot::Robot;

/// Least distance between two cable segments that share no end point, and whether a cable
/// passes through the platform box, at `pose`.
pub fn interference(robot: &Robot, pose: &Pose, state: &CableState) -> (f64, bool) {
    let n = robot.n_cables();
    let mut best = f64::INFINITY;
    for i in 0..n {
        let (a0, a1) = (state.exit_point(robot, i), state.platform_points_world[i]);
        for j in (i + 1)..n {
            let (b0, b1) = (state.exit_point(robot, j), state.platform_points_world[j]);
            // Cables from one frame point (two pulleys at one corner) or to one platform point
            // share an end: skipped.
            let shared = (robot.cables[i].frame_point - robot.cables[j].frame_point).norm() < 1e-9;
            if shared || (a1 - b1).norm() < 1e-9 {
                continue;
            }
            best = best.min(segment_distance(&a0, &a1, &b0, &b1));
        }
    }
    // Cable through the box: test the segment in platform coordinates against the box, leaving
    // out the last millimetre at the attachment point (which lies on the box).
    let inv = pose.rotation.inverse();
    let half = robot.platform.size / 2.0;
    let c = robot.platform.box_center;
    let through = (0..n).any(|i| {
        let p0 = inv * (state.exit_point(robot, i) - pose.position) - c;
        let p1 = inv * (state.platform_points_world[i] - pose.position) - c;
        let len = (p1 - p0).norm();
        if len < 2e-3 {
            return false;
        }
        let p1 = p1 - (p1 - p0) * (1e-3 / len);
        segment_hits_box(&p0, &p1, &(half * (1.0 - 1e-6)))
    });
    (best, through)
}

/// Distance between segments `p0p1` and `q0q1` (closest points, Ericson §5.1.9).
pub fn segment_distance(
    p0: &Vector3<f64>,
    p1: &Vector3<f64>,
    q0: &Vector3<f64>,
    q1: &Vector3<f64>,
) -> f64 {
    let d1 = p1 - p0;
    let d2 = q1 - q0;
    let r = p0 - q0;
    let a = d1.dot(&d1);
    let e = d2.dot(&d2);
    let f = d2.dot(&r);
    let (s, t);
    if a <= 1e-18 && e <= 1e-18 {
        return r.norm();
    }
    if a <= 1e-18 {
        s = 0.0;
        t = (f / e).clamp(0.0, 1.0);
    } else {
        let c = d1.dot(&r);
        if e <= 1e-18 {
            t = 0.0;
            s = (-c / a).clamp(0.0, 1.0);
        } else {
            let b = d1.dot(&d2);
            let denom = a * e - b * b;
            let mut s0 = if denom > 1e-18 {
                ((b * f - c * e) / denom).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let mut t0 = (b * s0 + f) / e;
            if t0 < 0.0 {
                t0 = 0.0;
                s0 = (-c / a).clamp(0.0, 1.0);
            } else if t0 > 1.0 {
                t0 = 1.0;
                s0 = ((b - c) / a).clamp(0.0, 1.0);
            }
            s = s0;
            t = t0;
        }
    }
    ((p0 + d1 * s) - (q0 + d2 * t)).norm()
}

/// Whether segment `p0p1` meets the open box `|x| < half` (slab test).
pub fn segment_hits_box(p0: &Vector3<f64>, p1: &Vector3<f64>, half: &Vector3<f64>) -> bool {
    let d = p1 - p0;
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for k in 0..3 {
        if d[k].abs() < 1e-15 {
            if p0[k].abs() >= half[k] {
                return false;
            }
        } else {
            let a = (-half[k] - p0[k]) / d[k];
            let b = (half[k] - p0[k]) / d[k];
            let (lo, hi) = if a < b { (a, b) } else { (b, a) };
            t0 = t0.max(lo);
            t1 = t1.min(hi);
            if t0 >= t1 {
                return false;
            }
        }
    }
    true
}
