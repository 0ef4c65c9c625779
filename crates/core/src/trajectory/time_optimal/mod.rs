//! The time-optimal scaling of each segment by reachability analysis (TOPP-RA, Pham & Pham,
//! IEEE T-RO 2018).
//!
//! **Model.** On a segment the platform moves with `[v; ω] = ṡ q'(s)` and
//! `[a; α] = s̈ q'(s) + ṡ² q''(s)` (`path.rs`: on a straight segment `q' = d = [Δp; φ]` and
//! `q'' = 0`; through pass-through vias the blended corners curve). With `u = s̈` and `x = ṡ²`
//! the wrench the cables must balance is affine in `(u, x)` at every `s`:
//!
//! ```text
//! w(s) = w_gravity(s) + w_applied − u M(s) q' − x (M(s) q'' + b(s, ω_s))   (b: the bias wrench at ω = ω_s)
//! ```
//!
//! and the tensions are `τ = A⁺w + N λ` (A = J_invᵀ, N an orthonormal basis of its null space,
//! `λ ∈ R^{N−6}`): the limits `t_min ≤ τ ≤ t_max` are linear in `z = (u, x, λ)`. The winch limits
//! are linear too: `l̇_i = ṡ l_i'(s)` gives `x l_i'² ≤ v_max²`, and `l̈_i = u l_i' + x l_i''` gives
//! `|u l_i' + x l_i''| ≤ a_max` (`l'`, `l''`: derivatives of the cable length along the path, in
//! closed form). Optional platform limits bound `x` and `|u|` (where the path curves, the
//! acceleration's normal part joins its tangential part in the rows of an inscribed 16-gon:
//! `stages.rs`). So the exact set of feasible `(u, x)` at a grid point is the projection of a polytope in `z`, and every question TOPP-RA
//! asks is a small LP in `z` (`core::lp`): no sampling of the tension problem.
//!
//! **Grid and passes.** `s_i = i/n`, `i = 0..n` (`n` = [`TimeOptimalOptions::grid`] intervals;
//! through pass-through vias about `n` per line, `Segment::grid`, with `Δ_i` per interval),
//! `u` constant on each interval, so `x_{i+1} = x_i + 2Δ u_i`. Backward: the controllable sets
//! `K_n = {0}` (rest at the end), `K_i = {x : ∃u feasible at s_i, x + 2Δu ∈ K_{i+1}}` (two LPs:
//! min and max x). Forward from `x_0 = 0`: `u_i` = the largest feasible `u` at `(s_i, x_i)` with
//! `x_i + 2Δu ∈ K_{i+1}` (one LP). The greedy forward pass is time-optimal for the discretised
//! problem; each interval takes `2Δ/(√x_i + √x_{i+1})`. Each LP starts from the optimal active
//! set of the same LP at the neighbouring grid point ([`DenseLp::maximize_warm`]), which is
//! almost always still optimal or one pivot away.
//!
//! **Convergence and feasibility between grid points.** Constraints hold exactly at the grid
//! points (collocation); the duration converges as the grid is refined, with an error of order
//! `Δ` (tests: the duration at 1000 intervals is within a fraction of a per cent of the limit of
//! refinement and of an independent phase-plane integration). Between grid points `(u_i, x(s))`
//! differs from what was checked by O(Δ), except for the winch accelerations: with `u` constant on
//! an interval, `x_{i+1} = x_i + 2Δu` is linear in `(u, x_i)`, so the end point's rows
//! `|u (l'_{i+1} + 2Δ l''_{i+1}) + x_i l''_{i+1}| ≤ a_max` join the LP at `s_i` (first-order
//! interpolation, as TOPP-RA's paper offers besides collocation) and `l̈` holds at both ends of
//! every interval. For the rest the plan keeps a small margin: the tension limits
//! are narrowed by `δ` (start: 1e-4 of the tension scale) and the winch limits by the same
//! fraction; after planning, every interval is checked with the exact feasibility test and the
//! true limits at its midpoint and its end, and on a failure `δ` grows ×4 and the plan is redone
//! (up to 6 rounds; the report says how it went).
//!
//! **Numerical caps.** Every LP is bounded by a box: `|λ|∞ ≤ 1e4·S` (S the tension scale), and
//! the platform is held below 100 m/s, 1000 m/s², 100 rad/s, 1000 rad/s². With an infinite
//! `t_max` and no winch limits a suspended robot can accelerate upwards without bound; the cap then
//! decides and the report's `capped` says so.

use nalgebra::{Vector3, Vector6};

mod stages;

use super::path::{Path, Segment};
use super::scaling::{Phase, TimeScaling};
use super::{Infeasibility, MotionLimits, Plan, Trajectory, WinchLimits};
use crate::dynamics::RigidBody;
use crate::error::Result;
use crate::kinematics::{CableState, PackedCables, FRAME_TOLERANCE};
use crate::lp::{Basis, DenseLp, LpStatus};
use crate::robot::Robot;
use crate::tension::fast::{FastTensionSolver, NullSpace};
use crate::wrench::Wrench;
use stages::Stages;

/// Numerical caps on the platform's motion (see the module docs).
const CAP_SPEED: f64 = 100.0;
const CAP_ACCEL: f64 = 1000.0;
const CAP_ANGULAR_SPEED: f64 = 100.0;
const CAP_ANGULAR_ACCEL: f64 = 1000.0;
/// First tension margin, as a fraction of the tension scale.
const MARGIN0: f64 = 1e-4;
const ROUNDS: usize = 6;

/// Options of the time-optimal planner.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeOptimalOptions {
    /// Grid intervals per segment.
    pub grid: usize,
    /// Optional platform limits (speed and acceleration, linear and angular; jerk is not used).
    pub platform: MotionLimits,
    /// Optional winch limits.
    pub winch: WinchLimits,
    /// An external wrench on the platform besides gravity (world frame, about the origin).
    pub applied: Wrench,
}

impl Default for TimeOptimalOptions {
    fn default() -> Self {
        Self {
            grid: 1000,
            platform: MotionLimits::default(),
            winch: WinchLimits::default(),
            applied: Wrench::zero(),
        }
    }
}

/// How the time-optimal planner got its answer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeOptimalReport {
    /// Grid intervals per segment.
    pub grid: usize,
    /// The tension margin of the last round, N.
    pub margin: f64,
    /// Planning rounds (1 unless a check between grid points failed).
    pub rounds: usize,
    /// Every interval passed the exact check at its midpoint and end.
    pub verified: bool,
    /// A numerical cap (not a limit of the robot) bounded the motion somewhere.
    pub capped: bool,
}

/// Why a grid point cannot be used at all.
enum PointError {
    Frame,
    Kinematics(String),
    Singular,
}

/// Plans every segment of `path`.
pub(crate) fn plan_path(robot: &Robot, path: &Path, opts: &TimeOptimalOptions) -> Result<Plan> {
    opts.platform.validate()?;
    opts.winch.validate()?;
    if !(2..=1_000_000).contains(&opts.grid) {
        return Err(crate::Error::Invalid(format!(
            "the time-optimal grid needs 2 to 1000000 intervals per segment, got {}",
            opts.grid
        )));
    }
    let mut planner = Planner::new(robot, opts);
    // Rest at every stop of the path first: the first pose that cannot be held is named.
    let stops = path.stop_indices();
    for (j, &k) in stops.iter().enumerate() {
        let pose = &path.poses()[k];
        let (seg, s) = if j == 0 { (0, 0.0) } else { (j - 1, 1.0) };
        if let Some(why) = planner.rest_failure(&path.segments()[seg], s) {
            return Ok(Plan::Infeasible(Infeasibility {
                segment: seg,
                s,
                pose: *pose,
                reason: format!(
                    "pose {} of the path, position ({:.3}, {:.3}, {:.3}) m, cannot be held at rest: {why}",
                    k + 1,
                    pose.position.x,
                    pose.position.y,
                    pose.position.z
                ),
            }));
        }
    }
    let mut report = TimeOptimalReport {
        grid: opts.grid,
        margin: 0.0,
        rounds: 0,
        verified: true,
        capped: false,
    };
    let mut scalings = Vec::with_capacity(path.segments().len());
    for (k, seg) in path.segments().iter().enumerate() {
        match planner.segment(seg) {
            Ok((sc, rep)) => {
                report.margin = report.margin.max(rep.margin);
                report.rounds = report.rounds.max(rep.rounds);
                report.verified &= rep.verified;
                report.capped |= rep.capped;
                scalings.push(sc);
            }
            Err((s, why)) => {
                let pose = seg.pose_at(s);
                return Ok(Plan::Infeasible(Infeasibility {
                    segment: k,
                    s,
                    pose,
                    reason: format!(
                        "segment {} has no feasible timing: {why} at s = {s:.4}, position ({:.3}, {:.3}, {:.3}) m",
                        k + 1,
                        pose.position.x,
                        pose.position.y,
                        pose.position.z
                    ),
                }));
            }
        }
    }
    Ok(Plan::Timed(
        Trajectory::new(path.clone(), scalings)?,
        Some(report),
    ))
}

struct Planner<'a> {
    robot: &'a Robot,
    opts: &'a TimeOptimalOptions,
    body: RigidBody,
    packed: PackedCables,
    cables: CableState,
    ns: NullSpace,
    fast: FastTensionSolver,
    t_min: Vec<f64>,
    t_max: Vec<f64>,
    lo: Vector3<f64>,
    hi: Vector3<f64>,
    /// Coefficients at the current point: τ = tg − u tm − x tb + N λ; l̇ = ṡ dl; l̈ = u dl + x el.
    tg: Vec<f64>,
    tm: Vec<f64>,
    tb: Vec<f64>,
    basis: Vec<f64>,
    dl: Vec<f64>,
    el: Vec<f64>,
    /// Path derivatives at the current point: twist `ṡ q1`, acceleration `u q1 + x q2`.
    q1: Vector6<f64>,
    q2: Vector6<f64>,
    w0: Vector6<f64>,
    wm: Vector6<f64>,
    wb: Vector6<f64>,
    lp: DenseLp,
    stages: Stages,
    row: Vec<f64>,
}

impl<'a> Planner<'a> {
    fn new(robot: &'a Robot, opts: &'a TimeOptimalOptions) -> Self {
        let n = robot.n_cables();
        let r = n.saturating_sub(6);
        let (lo, hi) = robot.frame_bounds();
        Self {
            robot,
            opts,
            body: RigidBody::of_robot(robot),
            packed: PackedCables::new(robot),
            cables: CableState::with_capacity(n),
            ns: NullSpace::new(n),
            fast: FastTensionSolver::new(n),
            t_min: robot.tension_min(),
            t_max: robot.tension_max(),
            lo,
            hi,
            tg: vec![0.0; n],
            tm: vec![0.0; n],
            tb: vec![0.0; n],
            basis: vec![0.0; n * r],
            dl: vec![0.0; n],
            el: vec![0.0; n],
            q1: Vector6::zeros(),
            q2: Vector6::zeros(),
            w0: Vector6::zeros(),
            wm: Vector6::zeros(),
            wb: Vector6::zeros(),
            lp: DenseLp::new(2 + r),
            stages: Stages::default(),
            row: vec![0.0; 2 + r],
        }
    }

    fn n(&self) -> usize {
        self.t_min.len()
    }

    /// Kinematics and the wrench coefficients at `s` (no null space yet).
    fn kinematics(&mut self, seg: &Segment, s: f64) -> std::result::Result<(), PointError> {
        let (pose, q1, q2) = seg.derivatives(s);
        self.q1 = q1;
        self.q2 = q2;
        self.packed
            .ik_into(&pose, &mut self.cables)
            .map_err(|e| PointError::Kinematics(e.to_string()))?;
        let tol = FRAME_TOLERANCE;
        if self
            .cables
            .platform_points_world
            .iter()
            .any(|p| (0..3).any(|k| p[k] < self.lo[k] - tol || p[k] > self.hi[k] + tol))
        {
            return Err(PointError::Frame);
        }
        let (dp, w) = (
            q1.fixed_rows::<3>(0).into_owned(),
            q1.fixed_rows::<3>(3).into_owned(),
        );
        let (ddp, dw) = (
            q2.fixed_rows::<3>(0).into_owned(),
            q2.fixed_rows::<3>(3).into_owned(),
        );
        self.w0 = (self.body.weight(&pose, &self.robot.gravity) + self.opts.applied).to_vector();
        let mass = self.body.mass_matrix(&pose);
        self.wm = mass * q1;
        self.wb = mass * q2 + self.body.bias_wrench(&pose, &w).to_vector();
        // Cable length derivatives along s: L = R s_i + o − u_i, L' = ω_s × r_i + p',
        // L'' = ω_s' × r_i + ω_s × (ω_s × r_i) + p''; l' = L̂·L', l'' = (|L'|² − l'²)/l + L̂·L''
        // (on a straight segment p' = Δp, ω_s = φ, p'' = ω_s' = 0).
        let n = self.n();
        let jac = self.cables.jacobian.as_slice();
        for i in 0..n {
            let uvec = Vector3::new(jac[i], jac[n + i], jac[2 * n + i]);
            let ri = self.cables.platform_points_world[i] - pose.position;
            let d1 = w.cross(&ri) + dp;
            let d2 = dw.cross(&ri) + w.cross(&w.cross(&ri)) + ddp;
            let l1 = uvec.dot(&d1);
            self.dl[i] = l1;
            self.el[i] = (d1.norm_squared() - l1 * l1) / self.cables.lengths[i] + uvec.dot(&d2);
        }
        Ok(())
    }

    /// Why the platform cannot rest at `s` of `seg` (None: it can).
    fn rest_failure(&mut self, seg: &Segment, s: f64) -> Option<String> {
        match self.kinematics(seg, s) {
            Err(PointError::Frame) => return Some("the platform leaves the frame there".into()),
            Err(PointError::Kinematics(m)) => return Some(m),
            Err(PointError::Singular) => return Some("J_inv is singular there".into()),
            Ok(()) => {}
        }
        let w = self.w0;
        if self
            .fast
            .is_feasible(&self.cables.jacobian, &w, &self.t_min, &self.t_max)
        {
            None
        } else {
            Some("no tensions within the limits balance the weight".into())
        }
    }

    /// Null-space coefficients at the current point: one factorisation of `J_inv` for the
    /// three wrenches (gravity and applied, inertia, bias).
    fn factor(&mut self) -> std::result::Result<(), PointError> {
        let n = self.n();
        let jac = self.cables.jacobian.as_slice();
        let arr = |w: &Vector6<f64>| [w[0], w[1], w[2], w[3], w[4], w[5]];
        let ws = [arr(&self.w0), arr(&self.wm), arr(&self.wb)];
        if !self.ns.factor_jacobian_each(jac, &ws) {
            return Err(PointError::Singular);
        }
        self.tg.copy_from_slice(&self.ns.tp[..n]);
        self.tm.copy_from_slice(&self.ns.more[..n]);
        self.tb.copy_from_slice(&self.ns.more[n..2 * n]);
        let r = n - 6;
        for j in 0..r {
            for i in 0..n {
                self.basis[j * n + i] = self.ns.nb(i, j);
            }
        }
        Ok(())
    }

    /// Kinematics and null-space coefficients of every grid point of `seg`, kept in
    /// `stages.coef` for the rounds. Err: the first grid point that cannot be used, and why.
    fn factor_points(&mut self, seg: &Segment) -> std::result::Result<(), (f64, String)> {
        let mut coef = std::mem::take(&mut self.stages.coef);
        coef.clear();
        for i in 0..self.stages.grid.len() {
            let s = self.stages.grid[i];
            let res = self.kinematics(seg, s).and_then(|()| self.factor());
            if let Err(e) = res {
                self.stages.coef = coef;
                return Err((
                    s,
                    match e {
                        PointError::Frame => "the platform leaves the frame".into(),
                        PointError::Kinematics(m) => m,
                        PointError::Singular => "J_inv is singular".into(),
                    },
                ));
            }
            for v in [
                &self.tg,
                &self.tm,
                &self.tb,
                &self.basis,
                &self.dl,
                &self.el,
            ] {
                coef.extend_from_slice(v);
            }
            coef.extend_from_slice(self.q1.as_slice());
            coef.extend_from_slice(self.q2.as_slice());
        }
        self.stages.coef = coef;
        Ok(())
    }

    /// Loads grid point `i`'s coefficients from `coef` into the planner's working vectors.
    fn restore_point(&mut self, coef: &[f64], i: usize) {
        let n = self.n();
        let stride = 5 * n + n * (n - 6) + 12;
        let mut at = i * stride;
        for v in [
            &mut self.tg,
            &mut self.tm,
            &mut self.tb,
            &mut self.basis,
            &mut self.dl,
            &mut self.el,
        ] {
            let len = v.len();
            v.copy_from_slice(&coef[at..at + len]);
            at += len;
        }
        self.q1.as_mut_slice().copy_from_slice(&coef[at..at + 6]);
        self.q2
            .as_mut_slice()
            .copy_from_slice(&coef[at + 6..at + 12]);
    }

    /// One segment: the scaling, or where and why no timing exists.
    fn segment(
        &mut self,
        seg: &Segment,
    ) -> std::result::Result<(TimeScaling, TimeOptimalReport), (f64, String)> {
        let n_grid = self.opts.grid;
        let scale = self
            .t_min
            .iter()
            .chain(self.t_max.iter().filter(|t| t.is_finite()))
            .fold(self.body.mass * self.robot.gravity.norm(), |a, t| {
                a.max(t.abs())
            })
            .max(1.0);
        let mut margin = MARGIN0 * scale;
        let mut shrink_frac = MARGIN0;
        let mut last = None;
        self.stages.grid = seg.grid(n_grid);
        self.factor_points(seg)?;
        for round in 1..=ROUNDS {
            self.build(margin, 1.0 - shrink_frac);
            let (xs, us) = self.passes()?;
            let scaling = phases(&self.stages.grid, &xs, &us).ok_or((
                0.0,
                "the limits only allow the platform to stand still".to_string(),
            ))?;
            let st = &self.stages;
            let capped = xs
                .iter()
                .zip(&st.x_num)
                .any(|(&x, cap)| cap.is_some_and(|c| x >= 0.999 * c))
                || us
                    .iter()
                    .zip(&st.u_num)
                    .any(|(&u, cap)| cap.is_some_and(|c| u.abs() >= 0.999 * c));
            let check = self.verify(seg, &xs, &us);
            let verified = check == Check::Passed;
            let rep = TimeOptimalReport {
                grid: n_grid,
                margin,
                rounds: round,
                verified,
                capped,
            };
            last = Some((scaling, rep));
            if verified {
                break;
            }
            if check == Check::Tension {
                margin *= 4.0;
            } else {
                shrink_frac = (shrink_frac * 4.0).min(0.05);
            }
        }
        last.ok_or((0.0, "no planning round ran".to_string()))
    }

    /// Backward (controllable sets) and forward (greedy) passes over the built stages.
    #[allow(clippy::type_complexity)]
    fn passes(&mut self) -> std::result::Result<(Vec<f64>, Vec<f64>), (f64, String)> {
        let grid = std::mem::take(&mut self.stages.grid);
        let res = self.passes_on(&grid);
        self.stages.grid = grid;
        res
    }

    #[allow(clippy::type_complexity)]
    fn passes_on(
        &mut self,
        grid: &[f64],
    ) -> std::result::Result<(Vec<f64>, Vec<f64>), (f64, String)> {
        let n_grid = grid.len() - 1;
        let d = self.lp.dim();
        let mut c = vec![0.0; d];
        let mut k_lo = vec![0.0; n_grid + 1];
        let mut k_hi = vec![0.0; n_grid + 1];
        // Neighbouring grid points share their binding constraints: each LP starts from the
        // optimal active set of the previous point's LP of the same kind.
        let (mut basis_hi, mut basis_lo, mut basis_fw) =
            (Basis::default(), Basis::default(), Basis::default());
        for i in (0..n_grid).rev() {
            let delta = grid[i + 1] - grid[i];
            self.load(i, 0.0, f64::INFINITY);
            let tol = 1e-9 * (1.0 + k_hi[i + 1]);
            self.push_reach(delta, k_lo[i + 1] - tol, k_hi[i + 1] + tol);
            c.fill(0.0);
            c[1] = 1.0;
            if self.lp.maximize_warm(&c, &mut basis_hi) != LpStatus::Optimal {
                return Err((
                    grid[i],
                    "no motion within the limits can reach the end at rest from here".into(),
                ));
            }
            k_hi[i] = self.lp.z[1].max(0.0);
            c[1] = -1.0;
            if self.lp.maximize_warm(&c, &mut basis_lo) != LpStatus::Optimal {
                return Err((grid[i], "the reachability LP failed".into()));
            }
            k_lo[i] = self.lp.z[1].max(0.0);
        }
        if k_lo[0] > 1e-9 * (1.0 + k_hi[0]) {
            return Err((0.0, "the motion cannot start from rest".into()));
        }
        let mut xs = vec![0.0; n_grid + 1];
        let mut us = vec![0.0; n_grid];
        c.fill(0.0);
        c[0] = 1.0;
        for i in 0..n_grid {
            let delta = grid[i + 1] - grid[i];
            let x = xs[i];
            let mut ok = false;
            for relax in [1e-9, 1e-6, 1e-3] {
                self.load(i, x, x);
                self.lp.lo[1] = x;
                self.lp.hi[1] = x;
                let tol = relax * (1.0 + k_hi[i + 1]);
                self.push_reach(delta, k_lo[i + 1] - tol, k_hi[i + 1] + tol);
                if self.lp.maximize_warm(&c, &mut basis_fw) == LpStatus::Optimal {
                    ok = true;
                    break;
                }
            }
            if !ok {
                return Err((grid[i], "the forward pass left the controllable set".into()));
            }
            let u = self.lp.z[0];
            xs[i + 1] = if i + 1 == n_grid {
                0.0
            } else {
                (x + 2.0 * delta * u).clamp(k_lo[i + 1].min(k_hi[i + 1]), k_hi[i + 1])
            };
            us[i] = (xs[i + 1] - x) / (2.0 * delta);
        }
        Ok((xs, us))
    }

    /// Checks every interval at its midpoint and end with the true limits: which kind of limit
    /// failed first, if any.
    fn verify(&mut self, seg: &Segment, xs: &[f64], us: &[f64]) -> Check {
        let n_grid = us.len();
        let grid = std::mem::take(&mut self.stages.grid);
        let check = self.verify_on(seg, &grid, xs, us, n_grid);
        self.stages.grid = grid;
        check
    }

    fn verify_on(
        &mut self,
        seg: &Segment,
        grid: &[f64],
        xs: &[f64],
        us: &[f64],
        n_grid: usize,
    ) -> Check {
        let vmax = self.opts.winch.cable_speed_max;
        let amax = self.opts.winch.cable_accel_max;
        let mut result = Check::Passed;
        for i in 0..n_grid {
            let u = us[i];
            let delta = grid[i + 1] - grid[i];
            for frac in [0.5, 1.0] {
                let s = grid[i] + frac * delta;
                let x = (xs[i] + 2.0 * u * frac * delta).max(0.0);
                if self.kinematics(seg, s).is_err() {
                    return Check::Tension;
                }
                let w = self.w0 - self.wm * u - self.wb * x;
                if !self
                    .fast
                    .is_feasible(&self.cables.jacobian, &w, &self.t_min, &self.t_max)
                {
                    return Check::Tension;
                }
                let sd = x.sqrt();
                for c in 0..self.n() {
                    let fast_cable =
                        vmax.is_some_and(|v| (sd * self.dl[c]).abs() > v * (1.0 + 1e-9));
                    let hard_cable = amax.is_some_and(|a| {
                        (u * self.dl[c] + x * self.el[c]).abs() > a * (1.0 + 1e-9)
                    });
                    if fast_cable || hard_cable {
                        result = Check::Winch;
                    }
                }
            }
        }
        result
    }
}

/// What the check between grid points found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Check {
    Passed,
    Tension,
    Winch,
}

/// The phases of constant `s̈` from the grid values `x_i = ṡ²` and `u_i`; None when an interval
/// would take forever (the platform must stop inside the segment).
fn phases(grid: &[f64], xs: &[f64], us: &[f64]) -> Option<TimeScaling> {
    let n = us.len();
    let mut phases = Vec::with_capacity(n);
    let mut t = 0.0;
    for i in 0..n {
        let delta = grid[i + 1] - grid[i];
        let (v0, v1) = (xs[i].max(0.0).sqrt(), xs[i + 1].max(0.0).sqrt());
        let dt = 2.0 * delta / (v0 + v1);
        if !(dt.is_finite() && dt > 0.0) {
            return None;
        }
        phases.push(Phase {
            t0: t,
            s0: grid[i],
            v0,
            a0: (v1 - v0) / dt,
            jerk: 0.0,
        });
        t += dt;
    }
    Some(TimeScaling::Phases {
        phases,
        duration: t,
    })
}
