//! Planning a path among obstacles: RRT-Connect over platform poses, every pose and every move
//! checked, then shortened.
//!
//! A pose is valid when it is inside the frame, nothing collides ([`super::is_free`]) and the
//! cables hold the robot's weight within their tension limits (the static load; the timing that
//! follows checks the dynamic one). A move between two poses (position along the straight line,
//! orientation by slerp) is valid when its sweep is certified clear ([`super::sweep::sweep`]) and
//! the poses every `resolution` along it are valid. RRT-Connect (Kuffner and LaValle 2000) grows
//! one tree from the start and one from the goal: each round samples a pose (positions uniform in
//! the frame's box, each orientation angle uniform between the start's and the goal's), extends
//! one tree a step towards it and tries to connect the other tree all the way to the new node;
//! the trees swap roles every round. The path found is then shortened: random pairs of waypoints
//! are joined directly where that move is valid, then random points on two segments (partial
//! shortcuts, which pull the path tight), each waypoint is skipped where its neighbours see
//! each other, and two waypoints within 5 cm become one. The random numbers come from a seeded XorShift generator, so a
//! given seed gives the same path (unless the time limit cuts the search short).

use std::time::Instant;

use nalgebra::Vector3;
use rand::{RngExt, SeedableRng};
use rand_xorshift::XorShiftRng;

use super::check::is_free;
use super::sweep::{interpolate, sweep, Sweep};
use super::Room;
use crate::kinematics::{check_inside_frame, ik_into, CableState};
use crate::pose::Pose;
use crate::robot::Robot;
use crate::tension::{TensionMethod, TensionSolver, TensionStatus};
use crate::wrench::gravity_wrench;
use crate::Result;

/// How to search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanOptions {
    /// Seed of the random samples.
    pub seed: u64,
    /// Give up after this much wall time, s.
    pub time_limit: f64,
    /// Longest step a tree grows at once, m (of the pose distance).
    pub step: f64,
    /// Spacing of the poses checked for tensions along a move, m.
    pub resolution: f64,
    /// Tension method of the validity check.
    pub method: TensionMethod,
    /// Rounds of random shortcuts after a path is found.
    pub shortcuts: usize,
    /// Searches from independent random streams (the first with `seed`), each shortened; the
    /// shortest path is kept (default 4). The seeds' paths often lie on different sides of an
    /// obstacle, so a few searches find a shorter one at a few times the cost
    /// (`docs/BENCHMARKS.md`).
    pub restarts: usize,
}

impl Default for PlanOptions {
    fn default() -> Self {
        Self {
            seed: 1,
            time_limit: 10.0,
            step: 0.3,
            resolution: 0.05,
            method: TensionMethod::ExactQp,
            shortcuts: 200,
            restarts: 4,
        }
    }
}

/// The length of a path's positions, m.
pub fn path_length(path: &[Pose]) -> f64 {
    path.windows(2)
        .map(|w| (w[1].position - w[0].position).norm())
        .sum()
}

/// What the search found.
#[derive(Debug, Clone, PartialEq)]
pub struct PathPlan {
    /// The waypoints, start first, goal last (empty when none was found).
    pub path: Vec<Pose>,
    /// Why there is none.
    pub reason: Option<String>,
    /// Total length of the path's positions, m.
    pub length: f64,
    /// Wall time of the search and shortening, s.
    pub planning_time: f64,
    /// Poses checked (each collision and tension check counts one).
    pub validity_checks: usize,
    /// The path before the partial shortcuts pulled it tight (empty when they changed nothing):
    /// longer, with roomier corners, so its motion may be the faster one.
    pub looser: Vec<Pose>,
}

impl PathPlan {
    /// Whether a path was found.
    pub fn found(&self) -> bool {
        !self.path.is_empty()
    }
}

/// The validity checks, with their buffers and a count.
pub struct Validity<'a> {
    robot: &'a Robot,
    room: &'a Room,
    method: TensionMethod,
    resolution: f64,
    solver: TensionSolver,
    state: CableState,
    /// Poses checked so far.
    pub checks: usize,
    reach: f64,
    /// The room a move is swept in: the clearance grown by [`SWEEP_MARGIN`].
    swept: Room,
}

/// A move is certified in the room with its clearance grown by this much (m), and the sweep's
/// resolution is the same: where the sweep accepts an interval it cannot prove (its robot points
/// move less than the resolution), the distance may dip by half of it, so a planned move never
/// comes closer than the true clearance, whatever samples the timed motion is checked at.
pub const SWEEP_MARGIN: f64 = 1e-3;

impl<'a> Validity<'a> {
    /// Checks for `robot` in `room`; tensions by `method`, a pose every `resolution` m of a move.
    pub fn new(robot: &'a Robot, room: &'a Room, method: TensionMethod, resolution: f64) -> Self {
        let reach = robot
            .cables
            .iter()
            .map(|c| c.platform_point.norm())
            .fold(0.0, f64::max)
            .max(0.1);
        Self {
            robot,
            room,
            method,
            resolution,
            solver: TensionSolver::new(),
            state: CableState::with_capacity(robot.n_cables()),
            checks: 0,
            reach,
            swept: Room {
                obstacles: room.obstacles.clone(),
                clearance: room.clearance + SWEEP_MARGIN,
            },
        }
    }

    /// The distance between two poses: position distance plus the rotation angle times the
    /// platform's reach (how far a platform point moves), m.
    pub fn distance(&self, a: &Pose, b: &Pose) -> f64 {
        (b.position - a.position).norm() + a.rotation.angle_to(&b.rotation) * self.reach
    }

    /// Whether `pose` is valid: inside the frame, free, and held by tensions within the limits.
    pub fn pose(&mut self, pose: &Pose) -> bool {
        self.checks += 1;
        if check_inside_frame(self.robot, pose).is_err()
            || ik_into(self.robot, pose, &mut self.state).is_err()
            || !is_free(self.robot, pose, &self.state, self.room)
        {
            return false;
        }
        let w = gravity_wrench(self.robot, pose);
        matches!(
            self.solver.solve(self.robot, &self.state, &w, self.method),
            Ok(s) if s.status == TensionStatus::Feasible
        )
    }

    /// Whether the move from `a` to `b` is valid (both ends are taken as checked): the sweep
    /// first (a few µs a metre), then the tensions every `resolution`.
    pub fn motion(&mut self, a: &Pose, b: &Pose) -> bool {
        self.checks += 1;
        if !matches!(
            sweep(self.robot, &self.swept, a, b, SWEEP_MARGIN),
            Ok(Sweep::Clear)
        ) {
            return false;
        }
        let d = self.distance(a, b);
        let n = (d / self.resolution).ceil().max(1.0) as usize;
        (1..n).all(|k| self.pose(&interpolate(a, b, k as f64 / n as f64)))
    }
}

struct Tree {
    poses: Vec<Pose>,
    parents: Vec<usize>,
}

impl Tree {
    fn new(root: Pose) -> Self {
        Self {
            poses: vec![root],
            parents: vec![usize::MAX],
        }
    }

    fn nearest(&self, v: &Validity, q: &Pose) -> usize {
        let mut best = (f64::INFINITY, 0);
        for (k, p) in self.poses.iter().enumerate() {
            let d = v.distance(p, q);
            if d < best.0 {
                best = (d, k);
            }
        }
        best.1
    }

    /// The poses from the root to node `k`.
    fn branch(&self, mut k: usize) -> Vec<Pose> {
        let mut out = Vec::new();
        while k != usize::MAX {
            out.push(self.poses[k]);
            k = self.parents[k];
        }
        out.reverse();
        out
    }
}

enum Extend {
    Trapped,
    Advanced(usize),
    Reached(usize),
}

fn extend(tree: &mut Tree, v: &mut Validity, q: &Pose, step: f64) -> Extend {
    let near = tree.nearest(v, q);
    let from = tree.poses[near];
    let d = v.distance(&from, q);
    let (to, reached) = if d <= step {
        (*q, true)
    } else {
        (interpolate(&from, q, step / d), false)
    };
    if !v.pose(&to) || !v.motion(&from, &to) {
        return Extend::Trapped;
    }
    tree.poses.push(to);
    tree.parents.push(near);
    let k = tree.poses.len() - 1;
    if reached {
        Extend::Reached(k)
    } else {
        Extend::Advanced(k)
    }
}

/// Plans a valid path from `start` to `goal` (both checked by the caller: see
/// [`crate::room`]'s planning entry in `request`). `Ok` with no path when the search ends
/// without one (the reason says why).
pub fn plan_path(
    robot: &Robot,
    room: &Room,
    start: &Pose,
    goal: &Pose,
    opts: &PlanOptions,
) -> Result<PathPlan> {
    let mut best = search(robot, room, start, goal, opts)?;
    let (mut time, mut checks) = (best.planning_time, best.validity_checks);
    for r in 1..opts.restarts.max(1) {
        let left = opts.time_limit - time;
        if left <= 0.0 {
            break;
        }
        // Streams far apart (the golden-ratio step); the first is the seed's own.
        let seed = opts
            .seed
            .wrapping_add((r as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15));
        let p = search(
            robot,
            room,
            start,
            goal,
            &PlanOptions {
                seed,
                time_limit: left,
                ..*opts
            },
        )?;
        time += p.planning_time;
        checks += p.validity_checks;
        if p.found() && (!best.found() || p.length < best.length) {
            best = p;
        }
    }
    best.planning_time = time;
    best.validity_checks = checks;
    Ok(best)
}

/// One search (see [`plan_path`]).
fn search(
    robot: &Robot,
    room: &Room,
    start: &Pose,
    goal: &Pose,
    opts: &PlanOptions,
) -> Result<PathPlan> {
    let clock = Instant::now();
    let mut v = Validity::new(robot, room, opts.method, opts.resolution);
    let mut rng = XorShiftRng::seed_from_u64(opts.seed);
    let (flo, fhi) = robot.frame_bounds();
    let (r0, r1) = (start.rpy(), goal.rpy());
    let sample = |rng: &mut XorShiftRng| -> Pose {
        let mut p = Vector3::zeros();
        for k in 0..3 {
            p[k] = rng.random_range(flo[k]..=fhi[k]);
        }
        let mut rpy = [0.0; 3];
        for k in 0..3 {
            let (lo, hi) = (r0[k].min(r1[k]), r0[k].max(r1[k]));
            rpy[k] = if hi > lo {
                rng.random_range(lo..=hi)
            } else {
                lo
            };
        }
        Pose {
            position: p,
            rotation: nalgebra::UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
        }
    };
    let done =
        |path: Vec<Pose>, looser: Vec<Pose>, reason: Option<String>, v: &Validity| PathPlan {
            length: path_length(&path),
            path,
            reason,
            planning_time: clock.elapsed().as_secs_f64(),
            validity_checks: v.checks,
            looser,
        };
    // The straight move first: often the room leaves it free.
    let mut path = if v.motion(start, goal) {
        Some(vec![*start, *goal])
    } else {
        None
    };
    let (mut a, mut b) = (Tree::new(*start), Tree::new(*goal));
    let mut a_is_start = true;
    let mut rounds = 0usize;
    while path.is_none() {
        if clock.elapsed().as_secs_f64() > opts.time_limit {
            return Ok(done(
                Vec::new(),
                Vec::new(),
                Some(format!(
                    "no path found within the time limit of {} s ({} nodes grown; a longer --time-limit, a smaller --clearance or another --seed may find one)",
                    opts.time_limit,
                    a.poses.len() + b.poses.len()
                )),
                &v,
            ));
        }
        rounds += 1;
        let q = if rounds.is_multiple_of(20) {
            b.poses[0]
        } else {
            sample(&mut rng)
        };
        let new = match extend(&mut a, &mut v, &q, opts.step) {
            Extend::Trapped => None,
            Extend::Advanced(k) | Extend::Reached(k) => Some(k),
        };
        if let Some(k) = new {
            let target = a.poses[k];
            loop {
                match extend(&mut b, &mut v, &target, opts.step) {
                    Extend::Advanced(_) => continue,
                    Extend::Trapped => break,
                    Extend::Reached(j) => {
                        let (mut from_a, mut from_b) = (a.branch(k), b.branch(j));
                        from_b.reverse();
                        from_a.extend(from_b.into_iter().skip(1));
                        if !a_is_start {
                            from_a.reverse();
                        }
                        path = Some(from_a);
                        break;
                    }
                }
            }
        }
        std::mem::swap(&mut a, &mut b);
        a_is_start = !a_is_start;
    }
    let mut path = path.unwrap_or_default();
    let mut looser = shorten(&mut path, &mut v, &mut rng, opts.shortcuts);
    if looser == path {
        looser.clear();
    }
    Ok(done(path, looser, None, &v))
}

/// Random shortcuts between waypoints; then partial shortcuts (Geraerts and Overmars 2007, as
/// OMPL's `shortcutPath`): two random points on two different segments joined directly where
/// that move is valid and shorter, which pulls the path tight round the obstacles; then every
/// waypoint whose neighbours see each other dropped. Returns the path as it was before the
/// partial shortcuts.
fn shorten(
    path: &mut Vec<Pose>,
    v: &mut Validity,
    rng: &mut XorShiftRng,
    rounds: usize,
) -> Vec<Pose> {
    for _ in 0..rounds {
        if path.len() < 3 {
            break;
        }
        let i = rng.random_range(0..path.len() - 2);
        let j = rng.random_range(i + 2..path.len());
        if v.motion(&path[i], &path[j]) {
            path.drain(i + 1..j);
        }
    }
    drop_waypoints(path, v);
    let looser = path.clone();
    let dist = |a: &Pose, b: &Pose| (a.position - b.position).norm();
    // Partial shortcuts need more tries than whole ones: most random pairs gain little.
    for _ in 0..2 * rounds {
        if path.len() < 3 {
            break;
        }
        // Points on segments i (from waypoint i) and j > i.
        let i = rng.random_range(0..path.len() - 1);
        let j = rng.random_range(0..path.len() - 1);
        let (i, j) = (i.min(j), i.max(j));
        if i == j {
            continue;
        }
        let (fa, fb): (f64, f64) = (rng.random_range(0.0..1.0), rng.random_range(0.0..1.0));
        let a = interpolate(&path[i], &path[i + 1], fa);
        let b = interpolate(&path[j], &path[j + 1], fb);
        let along = dist(&a, &path[i + 1])
            + (i + 1..j)
                .map(|k| dist(&path[k], &path[k + 1]))
                .sum::<f64>()
            + dist(&path[j], &b);
        // `motion` checks the poses between the ends: the new ends' tensions here.
        // New waypoints at least 10 cm from their neighbours: room for the blended corners
        // the timing passes through (a waypoint next to another one becomes a stop).
        let roomy = dist(&path[i], &a) >= 0.1 && dist(&b, &path[j + 1]) >= 0.1;
        if roomy && dist(&a, &b) < along - 1e-6 && v.pose(&a) && v.pose(&b) && v.motion(&a, &b) {
            path.splice(i + 1..=j, [a, b]);
        }
    }
    drop_waypoints(path, v);
    merge_close_waypoints(path, v);
    looser
}

/// Two consecutive interior waypoints closer than 5 cm (partial shortcuts leave such pairs at a
/// tight corner) become one, their midpoint, where the moves to it stay valid: a corner the
/// timing can blend instead of two it must stop at.
fn merge_close_waypoints(path: &mut Vec<Pose>, v: &mut Validity) {
    let mut k = 1;
    while k + 2 < path.len() {
        if (path[k].position - path[k + 1].position).norm() < 0.05 {
            let m = interpolate(&path[k], &path[k + 1], 0.5);
            if v.pose(&m) && v.motion(&path[k - 1], &m) && v.motion(&m, &path[k + 2]) {
                path.splice(k..=k + 1, [m]);
                continue;
            }
        }
        k += 1;
    }
}

/// Drops every waypoint whose neighbours see each other.
fn drop_waypoints(path: &mut Vec<Pose>, v: &mut Validity) {
    let mut k = 1;
    while k + 1 < path.len() {
        if v.motion(&path[k - 1], &path[k + 1]) {
            path.remove(k);
        } else {
            k += 1;
        }
    }
}
