//! The motion between two poses, checked whole: certified, not sampled.
//!
//! Along a straight move from pose `a` to pose `b` (position linear, orientation by slerp), every
//! point of a cable between its exit point `u` and its platform point `s(t)` is
//! `u + λ (s(t) − u)`, λ ∈ [0, 1]; it moves at most as far as `s(t)` does, and `s(t)` at most
//! `|Δp| + |Δθ| ρ` over the move (`ρ` the platform point's distance from the platform origin,
//! `Δθ` the rotation angle); the body's points the same with their own `ρ`. So if at both ends
//! of an interval every distance exceeds the clearance by more than half that bound, no point in
//! between can come closer than the clearance: the interval is clear. Otherwise it is halved,
//! down to a resolution where a pose that collides is found (or the bound is met). Cable against
//! cable and a cable through the platform are checked at every pose the subdivision visits.
//! A curved segment (blended corners, `trajectory::path`) is swept piece by piece the same way,
//! with the bound `(|p'|max + ρ |ψ'|max) Δs` of each piece ([`sweep_segment`]).

use super::check::{body_boxes, slack_up_to};
use super::Room;
use crate::kinematics::{ik_into, CableState};
use crate::pose::Pose;
use crate::robot::Robot;
use crate::Result;

/// How a straight move fared.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Sweep {
    /// Every pose of the move is free.
    Clear,
    /// The pose at this fraction of the move collides.
    Hits(f64),
}

/// The pose at fraction `t` of the straight move from `a` to `b`.
pub fn interpolate(a: &Pose, b: &Pose, t: f64) -> Pose {
    Pose {
        position: a.position + (b.position - a.position) * t,
        rotation: a.rotation.slerp(&b.rotation, t),
    }
}

/// The farthest any robot point (cable or body) is from the platform origin, m.
fn reach(robot: &Robot) -> f64 {
    let mut r: f64 = 0.0;
    for c in &robot.cables {
        r = r.max(c.platform_point.norm());
    }
    for (_, part) in body_boxes(robot, &Pose::identity()) {
        r = r.max(part.center.norm() + part.radius());
    }
    r
}

/// Whether the straight move from `a` to `b` stays free in `room` (positions inside the frame are
/// the caller's to check): the certified subdivision above, to the resolution `tol` (m of robot
/// point motion) where a pose is taken as the verdict.
pub fn sweep(robot: &Robot, room: &Room, a: &Pose, b: &Pose, tol: f64) -> Result<Sweep> {
    let angle = a.rotation.angle_to(&b.rotation);
    let pose_at = |t: f64| interpolate(a, b, t);
    sweep_piece(
        robot,
        room,
        &pose_at,
        (0.0, 1.0),
        (b.position - a.position).norm(),
        angle,
        tol,
    )
}

/// Whether a segment of a path (straight, or with blended corners) stays free in `room`: each
/// piece swept with its own rate bound; `Hits(s)` gives the path parameter of a pose that
/// collides.
pub fn sweep_segment(
    robot: &Robot,
    room: &Room,
    seg: &crate::trajectory::Segment,
    tol: f64,
) -> Result<Sweep> {
    let pose_at = |s: f64| seg.pose_at(s);
    for (s0, s1, lin, ang) in seg.rate_bounds() {
        let hit = sweep_piece(robot, room, &pose_at, (s0, s1), lin, ang, tol)?;
        if hit != Sweep::Clear {
            return Ok(hit);
        }
    }
    Ok(Sweep::Clear)
}

/// The certified subdivision over `t ∈ [t0, t1]` of `pose_at`, no robot point moving faster
/// along `t` than `lin + ρ ang`.
fn sweep_piece(
    robot: &Robot,
    room: &Room,
    pose_at: &dyn Fn(f64) -> Pose,
    (t0, t1): (f64, f64),
    lin: f64,
    ang: f64,
    tol: f64,
) -> Result<Sweep> {
    let rho = reach(robot);
    let motion = lin + ang * rho;
    let mut state = CableState::with_capacity(robot.n_cables());
    // An end's slack decides only the intervals it bounds: no more than half the motion of the
    // largest of them is ever asked of it (the piece's for its ends; for a midpoint, its
    // children's, half the parent's), so the slack beyond that is not computed (`slack_up_to`), which leaves every
    // decision below as it would be.
    let free_at = |t: f64, needed: f64, state: &mut CableState| -> Result<(bool, f64)> {
        let p = pose_at(t);
        ik_into(robot, &p, state)?;
        let cap = needed * (1.0 + 1e-9) + 1e-12;
        Ok(match slack_up_to(robot, &p, state, room, cap) {
            Some(s) => (true, s),
            None => (false, 0.0),
        })
    };
    // Intervals [t0, t1] still to prove, with the slack of their ends (distance beyond the
    // clearance; every other constraint is checked at the ends, cable–cable included).
    let whole = 0.5 * motion * (t1 - t0);
    let (free0, s0) = free_at(t0, whole, &mut state)?;
    if !free0 {
        return Ok(Sweep::Hits(t0));
    }
    let (free1, s1) = free_at(t1, whole, &mut state)?;
    if !free1 {
        return Ok(Sweep::Hits(t1));
    }
    let mut stack = vec![(t0, t1, s0, s1)];
    let mut steps = 0usize;
    while let Some((t0, t1, s0, s1)) = stack.pop() {
        let moved = motion * (t1 - t0);
        if s0.min(s1) > 0.5 * moved || moved <= tol {
            continue;
        }
        steps += 1;
        if steps > 100_000 {
            // Only reached for a move grazing an obstacle along its whole length: take it as
            // touching rather than loop.
            return Ok(Sweep::Hits(0.5 * (t0 + t1)));
        }
        let tm = 0.5 * (t0 + t1);
        let (free, sm) = free_at(tm, 0.25 * moved, &mut state)?;
        if !free {
            return Ok(Sweep::Hits(tm));
        }
        stack.push((tm, t1, sm, s1));
        stack.push((t0, tm, s0, sm));
    }
    // Cable against cable and through the platform are checked at every pose visited (between
    // them to the subdivision's resolution); the obstacles' clearance is certified.
    Ok(Sweep::Clear)
}
