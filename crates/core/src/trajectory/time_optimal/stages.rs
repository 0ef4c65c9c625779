//! The LP data of the time-optimal planner's grid points: per point the rows over
//! `z = (u, x, λ)` (tension limits narrowed by the round's margin, winch speed and acceleration
//! limits, the end-point winch rows of each interval, the platform's acceleration limits where
//! the path curves) and the box on `u`, `x` and `λ`; loading one point into the LP with the
//! reachability rows of the passes. The model and the passes are the parent module's.

use super::{Planner, CAP_ACCEL, CAP_ANGULAR_ACCEL, CAP_ANGULAR_SPEED, CAP_SPEED};
use crate::lp::unit_row;
use crate::trajectory::path::MIN_SEGMENT;

/// The per-grid-point LP data of one segment: rows over `z = (u, x, λ)` and the box.
#[derive(Default)]
pub(super) struct Stages {
    pub(super) d: usize,
    /// `s` of every grid point.
    pub(super) grid: Vec<f64>,
    pub(super) g: Vec<f64>,
    pub(super) h: Vec<f64>,
    pub(super) start: Vec<usize>,
    /// Winch acceleration rows of each interval's end point in `(u, x)` of its start.
    pub(super) g_end: Vec<f64>,
    pub(super) h_end: Vec<f64>,
    pub(super) start_end: Vec<usize>,
    pub(super) u_max: Vec<f64>,
    pub(super) x_max: Vec<f64>,
    /// The numerical caps where they (not a limit) bound `u` and `x` at a point.
    pub(super) u_num: Vec<Option<f64>>,
    pub(super) x_num: Vec<Option<f64>>,
    pub(super) lambda_max: Vec<f64>,
    /// Per grid point, from [`Planner::factor_points`]: `tg, tm, tb` (n each), the null-space
    /// basis (n·r), `dl, el` (n each) and the path derivatives `q', q''` (6 each), so that a new
    /// round only re-emits the rows.
    pub(super) coef: Vec<f64>,
}

impl Planner<'_> {
    /// Speed and acceleration bounds in s-units at a point whose path rates are `len = |p'|`
    /// and `ang = |ω_s|`, `(x_max, |u|_max)`: the platform limits where given, else the
    /// numerical caps; the flags say whether a cap (not a limit) is the binding one. With
    /// curvature (`q'' ≠ 0`) the acceleration limits are rows instead ([`Planner::build`]) and
    /// `u` keeps only its cap.
    fn s_caps(&self, len: f64, ang: f64, curved: bool) -> (f64, f64, bool, bool) {
        let p = &self.opts.platform;
        let accel = |a: Option<f64>| if curved { None } else { a };
        let (mut x_max, mut u_max) = (f64::INFINITY, f64::INFINITY);
        let (mut x_num, mut u_num) = (f64::INFINITY, f64::INFINITY);
        let mut bound =
            |x_lim: Option<f64>, x_cap: f64, u_lim: Option<f64>, u_cap: f64, size: f64| {
                x_max = x_max.min((x_lim.unwrap_or(x_cap).min(x_cap) / size).powi(2));
                x_num = x_num.min((x_cap / size).powi(2));
                u_max = u_max.min(u_lim.unwrap_or(u_cap).min(u_cap) / size);
                u_num = u_num.min(u_cap / size);
            };
        if len > MIN_SEGMENT {
            bound(p.speed, CAP_SPEED, accel(p.accel), CAP_ACCEL, len);
        }
        if ang > MIN_SEGMENT {
            bound(
                p.angular_speed,
                CAP_ANGULAR_SPEED,
                accel(p.angular_accel),
                CAP_ANGULAR_ACCEL,
                ang,
            );
        }
        (x_max, u_max, x_max >= x_num, u_max >= u_num)
    }

    /// Builds the LP rows of every grid point (factored by [`Planner::factor_points`]) with
    /// tension margin `margin` (N) and winch limits scaled by `shrink`.
    pub(super) fn build(&mut self, margin: f64, shrink: f64) {
        let n = self.n();
        let r = n - 6;
        let d = 2 + r;
        let mut st = std::mem::take(&mut self.stages);
        st.d = d;
        st.g.clear();
        st.h.clear();
        st.start.clear();
        st.g_end.clear();
        st.h_end.clear();
        st.start_end.clear();
        st.u_max.clear();
        st.x_max.clear();
        st.u_num.clear();
        st.x_num.clear();
        st.lambda_max.clear();
        let lo: Vec<f64> = self
            .t_min
            .iter()
            .zip(&self.t_max)
            .map(|(l, h)| {
                let m = if h.is_finite() {
                    margin.min(0.25 * (h - l))
                } else {
                    margin
                };
                l + m
            })
            .collect();
        let hi: Vec<f64> = self
            .t_min
            .iter()
            .zip(&self.t_max)
            .map(|(l, h)| h - margin.min(0.25 * (h - l)))
            .collect();
        let vmax = self.opts.winch.cable_speed_max.map(|v| v * shrink);
        let amax = self.opts.winch.cable_accel_max.map(|a| a * shrink);
        for i in 0..st.grid.len() {
            self.restore_point(&st.coef, i);
            if let (Some(a), true) = (amax, i > 0) {
                // Interval i − 1 ends here: with u constant on it, x = x_{i−1} + 2Δu, so
                // l̈ = u l' + x l'' is linear in (u, x_{i−1}) and holds exactly at both ends.
                let two_delta = 2.0 * (st.grid[i] - st.grid[i - 1]);
                for c in 0..n {
                    for sign in [1.0, -1.0] {
                        self.row.fill(0.0);
                        self.row[0] = sign * (self.dl[c] + two_delta * self.el[c]);
                        self.row[1] = sign * self.el[c];
                        let mut b = a;
                        push_into(&mut st.g_end, &mut st.h_end, &mut self.row, &mut b);
                    }
                }
            }
            // Interval i's end rows start here (none before the first point).
            st.start_end.push(st.h_end.len());
            st.start.push(st.h.len());
            let (lin, ang) = (
                self.q1.fixed_rows::<3>(0).norm(),
                self.q1.fixed_rows::<3>(3).norm(),
            );
            let curved = self.q2.norm() > 0.0;
            let (x_cap, u_cap, x_isnum, u_isnum) = self.s_caps(lin, ang, curved);
            if curved {
                self.curvature_rows(&mut st);
            }
            let mut scale = 1.0f64;
            let mut x_max = x_cap;
            for c in 0..n {
                scale = scale.max(self.tg[c].abs()).max(self.t_min[c].abs());
                if self.t_max[c].is_finite() {
                    scale = scale.max(self.t_max[c].abs());
                }
                // Lower limit: −τ ≤ −lo.
                self.row[0] = self.tm[c];
                self.row[1] = self.tb[c];
                for j in 0..r {
                    self.row[2 + j] = -self.basis[j * n + c];
                }
                let mut b = self.tg[c] - lo[c];
                push(&mut st, &mut self.row, &mut b);
                if hi[c].is_finite() {
                    self.row[0] = -self.tm[c];
                    self.row[1] = -self.tb[c];
                    for j in 0..r {
                        self.row[2 + j] = self.basis[j * n + c];
                    }
                    let mut b = hi[c] - self.tg[c];
                    push(&mut st, &mut self.row, &mut b);
                }
                if let Some(v) = vmax {
                    let d2 = self.dl[c] * self.dl[c];
                    if d2 > 0.0 {
                        x_max = x_max.min(v * v / d2);
                    }
                }
                if let Some(a) = amax {
                    for sign in [1.0, -1.0] {
                        self.row.fill(0.0);
                        self.row[0] = sign * self.dl[c];
                        self.row[1] = sign * self.el[c];
                        let mut b = a;
                        push(&mut st, &mut self.row, &mut b);
                    }
                }
            }
            st.u_max.push(u_cap);
            st.x_max.push(x_max);
            st.u_num.push(u_isnum.then_some(u_cap));
            st.x_num.push((x_isnum && x_max >= x_cap).then_some(x_cap));
            st.lambda_max.push(1e4 * scale);
        }
        st.start.push(st.h.len());
        self.stages = st;
    }

    /// The platform's acceleration limits where the path curves: `a = u p' + x p''` splits
    /// into the tangential `a_t = u |p'| + x (p''·t̂)` and the normal `a_n = x |p''_⊥| ≥ 0`;
    /// `|a| ≤ a_max` is kept by the 16-gon inscribed in that disc (facets at
    /// `a_max cos(π/16)`, within 2 % of the disc), linear in `(u, x)`. The same for `α`.
    fn curvature_rows(&mut self, st: &mut Stages) {
        let p = self.opts.platform;
        let cos16 = (std::f64::consts::PI / 16.0).cos();
        for (lim, off) in [(p.accel, 0), (p.angular_accel, 3)] {
            let Some(a) = lim else { continue };
            let d1 = self.q1.fixed_rows::<3>(off).into_owned();
            let d2 = self.q2.fixed_rows::<3>(off).into_owned();
            let len = d1.norm();
            let (ct, cn) = if len > 0.0 {
                let t = d1 / len;
                let ct = d2.dot(&t);
                (ct, (d2 - t * ct).norm())
            } else {
                (0.0, d2.norm())
            };
            // The upper half of the 16-gon (a_n ≥ 0 always): normals at jπ/8, j = 0..8.
            for j in 0..=8 {
                let th = j as f64 * std::f64::consts::PI / 8.0;
                let (sn, cs) = th.sin_cos();
                // cs a_t + sn a_n ≤ a cos(π/16).
                self.row.fill(0.0);
                self.row[0] = cs * len;
                self.row[1] = cs * ct + sn * cn;
                let mut b = a * cos16;
                push(st, &mut self.row, &mut b);
            }
        }
    }

    /// Loads grid point `i` into the LP with the box `u ∈ ±u_max`, `x ∈ [x_lo, x_hi]`.
    pub(super) fn load(&mut self, i: usize, x_lo: f64, x_hi: f64) {
        let st = &self.stages;
        let d = st.d;
        let (a, b) = (st.start[i], st.start[i + 1]);
        self.lp.clear_rows();
        self.lp.extend_unit_rows(&st.g[a * d..b * d], &st.h[a..b]);
        if i + 1 < st.start_end.len() {
            let (a, b) = (st.start_end[i], st.start_end[i + 1]);
            self.lp
                .extend_unit_rows(&st.g_end[a * d..b * d], &st.h_end[a..b]);
        }
        self.lp.lo[0] = -st.u_max[i];
        self.lp.hi[0] = st.u_max[i];
        self.lp.lo[1] = x_lo;
        self.lp.hi[1] = x_hi.min(st.x_max[i]);
        for j in 2..d {
            self.lp.lo[j] = -st.lambda_max[i];
            self.lp.hi[j] = st.lambda_max[i];
        }
    }

    /// Adds `k_lo ≤ x + 2Δu ≤ k_hi` to the loaded LP.
    pub(super) fn push_reach(&mut self, delta: f64, k_lo: f64, k_hi: f64) {
        let d = self.lp.dim();
        self.row.fill(0.0);
        self.row[0] = 2.0 * delta;
        self.row[1] = 1.0;
        self.lp.push_row(&self.row[..d], k_hi);
        self.row[0] = -2.0 * delta;
        self.row[1] = -1.0;
        self.lp.push_row(&self.row[..d], -k_lo);
    }
}

/// Scales a row to unit norm and appends it to a stage's rows.
fn push(st: &mut Stages, row: &mut [f64], b: &mut f64) {
    push_into(&mut st.g, &mut st.h, row, b);
}

/// Scales a row to unit norm and appends it to `g`, `h`.
fn push_into(g: &mut Vec<f64>, h: &mut Vec<f64>, row: &mut [f64], b: &mut f64) {
    if unit_row(row, b) {
        g.extend_from_slice(row);
        h.push(*b);
    } else if *b < 0.0 {
        // 0 ≤ b < 0: never satisfiable; a row that no z meets.
        let d = row.len();
        g.extend(std::iter::repeat_n(0.0, d));
        h.push(-1.0);
    }
}
