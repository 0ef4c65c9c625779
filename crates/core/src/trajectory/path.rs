//! The geometric path: poses visited in order, straight lines and slerps between them, with
//! blended corners where the motion passes through a via instead of stopping there.
//!
//! **Straight segments.** Between two stops with nothing in between, the segment has one path
//! parameter `s ∈ [0, 1]`: position `p(s) = p₀ + s Δp` and rotation `R(s) = exp(s φ) R₀`, where
//! `φ` is the rotation vector (world frame, angle ≤ π, the shorter way) of `R₁ R₀ᵀ`. Both move
//! together, so the rotation turns about one fixed world axis: with a time scaling `s(t)` the
//! twist is `[v; ω] = ṡ [Δp; φ]` and the acceleration `[a; α] = s̈ [Δp; φ]`.
//!
//! **Pass-through vias.** A via marked [`Pass::Through`] is not a stop: the segment runs from the
//! previous stop to the next one through it, and its corner is cut by a curve that leaves the
//! incoming line at a fraction `f_in` before the via and joins the outgoing line at `f_out` after
//! it (the `blend` distance). In the coordinates `q = (p, ψ)`, with `R = exp(ψ) R_c` around the
//! via's rotation `R_c`, both lines are straight lines through the via (each rotates about a
//! fixed axis), so the curve is a Bézier curve in `q` around the via: degree 7, with control
//! points `q_c + (a, 2a/3, a/3, 0, 0, b/3, 2b/3, b)` (`a = −f_in d_in`, `b = f_out d_out`). It
//! is tangent to both lines and, its first four and last four control points being evenly
//! spaced on them, has `q'' = q''' = 0` where it joins them, as the lines do: the path is C³. So
//! a smooth timing gives continuous accelerations and jerks, and the tensions' second derivative
//! stays bounded, which elastic cables need: the winch drives `L0 = l / (1 + T/EA)`, so a step in
//! the curvature (a quadratic blend's) steps every tension and the winch with it, and a step in
//! `q'''` (a quintic's) is an impulse in the winch's acceleration. Its angular rate is
//! `ω = J_l(ψ) ψ̇` (the left Jacobian of SO(3), in closed form with its derivative). The pieces
//! of a segment (lines and curves) share one parameter `s`, scaled per piece so that `dq/ds` is
//! continuous at every joint; so the twist is continuous through the via and the acceleration
//! gains the curvature term: `[v; ω] = ṡ q'(s)`, `[a; α] = s̈ q'(s) + ṡ² q''(s)`
//! ([`Segment::derivatives`]). The curve passes within `19 |a + b| / 192` of the via; a corner that
//! turns back by more than 150° always stops (a cusp has no smooth way through).

use nalgebra::{UnitQuaternion, Vector3, Vector6};

use crate::error::{Error, Result};
use crate::pose::Pose;

/// Two consecutive poses closer than this (m, and rad of rotation) are the same pose: one rule
/// for every profile (a micrometre is below any winch's resolution; at 1e-9 m the profiles gave
/// three different answers).
pub const MIN_SEGMENT: f64 = 1e-6;

/// A corner turning back by more than this (the angle between the lines' directions, rad) is
/// always a stop.
const MAX_TURN: f64 = 150.0 * std::f64::consts::PI / 180.0;

/// What the motion does at a via.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Pass {
    /// Rest there (the default; always at the first and last pose).
    #[default]
    Stop,
    /// Pass through without stopping, the corner cut by a curve leaving the lines `blend` m
    /// before and after the via (None: half of the shorter adjacent line, the smoothest).
    Through {
        /// Distance from the via along each line where the curve starts, m.
        blend: Option<f64>,
    },
}

/// One piece of a segment, over its own parameter `t ∈ [0, 1]`.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Piece {
    /// `p = p₀ + t Δp`, `R = exp(t φ) R₀`.
    Line {
        from: Pose,
        displacement: Vector3<f64>,
        rotation: Vector3<f64>,
    },
    /// `p = c + B(t; a_p, b_p)`, `R = exp(B(t; a_ψ, b_ψ)) R_c`, `B` the degree-7 Bézier curve
    /// with control points `(a, 2a/3, a/3, 0, 0, b/3, 2b/3, b)`.
    Curve {
        corner: Pose,
        a_p: Vector3<f64>,
        b_p: Vector3<f64>,
        a_psi: Vector3<f64>,
        b_psi: Vector3<f64>,
    },
}

fn six(p: Vector3<f64>, w: Vector3<f64>) -> Vector6<f64> {
    Vector6::new(p.x, p.y, p.z, w.x, w.y, w.z)
}

impl Piece {
    /// Pose, `dq/dt` and `d²q/dt²` (each `[linear; angular]`) at `t`.
    fn eval(&self, t: f64) -> (Pose, Vector6<f64>, Vector6<f64>) {
        match *self {
            Piece::Line {
                from,
                displacement,
                rotation,
            } => (
                Pose {
                    position: from.position + displacement * t,
                    rotation: UnitQuaternion::from_scaled_axis(rotation * t) * from.rotation,
                },
                six(displacement, rotation),
                Vector6::zeros(),
            ),
            Piece::Curve {
                corner,
                a_p,
                b_p,
                a_psi,
                b_psi,
            } => {
                let (p, dp, ddp) = blend_curve(&a_p, &b_p, t);
                let position = corner.position + p;
                let (psi, dpsi, ddpsi) = blend_curve(&a_psi, &b_psi, t);
                let (w, dw) = angular_rates(&psi, &dpsi, &ddpsi);
                (
                    Pose {
                        position,
                        rotation: UnitQuaternion::from_scaled_axis(psi) * corner.rotation,
                    },
                    six(dp, w),
                    six(ddp, dw),
                )
            }
        }
    }

    /// Bounds on `|dp/dt|` and `|dψ/dt|` over the piece (a Bézier curve's derivative is a convex
    /// combination of `7 ΔQ_k`, here at most `7/3 max(|a|, |b|)`; `|ω| ≤ |ψ̇|` since `J_l` has
    /// singular values ≤ 1).
    fn rate_bounds(&self) -> (f64, f64) {
        match *self {
            Piece::Line {
                displacement,
                rotation,
                ..
            } => (displacement.norm(), rotation.norm()),
            Piece::Curve {
                a_p,
                b_p,
                a_psi,
                b_psi,
                ..
            } => (
                7.0 / 3.0 * a_p.norm().max(b_p.norm()),
                7.0 / 3.0 * a_psi.norm().max(b_psi.norm()),
            ),
        }
    }
}

/// The degree-7 Bézier curve with control points `(a, 2a/3, a/3, 0, 0, b/3, 2b/3, b)` and its
/// first two derivatives at `t`, in Bernstein form.
fn blend_curve(
    a: &Vector3<f64>,
    b: &Vector3<f64>,
    t: f64,
) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
    const N: usize = 7;
    let z = Vector3::zeros();
    let q = [
        *a,
        *a * (2.0 / 3.0),
        *a / 3.0,
        z,
        z,
        *b / 3.0,
        *b * (2.0 / 3.0),
        *b,
    ];
    let bern = |n: usize, k: usize| -> f64 {
        let binom = (0..k).fold(1.0, |c, j| c * (n - j) as f64 / (j + 1) as f64);
        binom * t.powi(k as i32) * (1.0 - t).powi((n - k) as i32)
    };
    let mut v = z;
    let mut d1 = z;
    let mut d2 = z;
    for (k, qk) in q.iter().enumerate() {
        v += qk * bern(N, k);
    }
    for k in 0..N {
        d1 += (q[k + 1] - q[k]) * (N as f64 * bern(N - 1, k));
    }
    for k in 0..N - 1 {
        d2 += (q[k + 2] - q[k + 1] * 2.0 + q[k]) * ((N * (N - 1)) as f64 * bern(N - 2, k));
    }
    (v, d1, d2)
}

/// `ω_s = J_l(ψ) ψ'` and its derivative along the path for `R(s) = exp(ψ(s)) R_c`, with
/// `J_l v = v + α ψ × v + β ψ × (ψ × v)`, `α = (1 − cos θ)/θ²`, `β = (θ − sin θ)/θ³`.
fn angular_rates(
    psi: &Vector3<f64>,
    dpsi: &Vector3<f64>,
    ddpsi: &Vector3<f64>,
) -> (Vector3<f64>, Vector3<f64>) {
    let th2 = psi.norm_squared();
    let th = th2.sqrt();
    let (a, b, da, db) = if th < 1e-3 {
        // Series to the order that keeps the terms exact to rounding at θ < 1e-3.
        (
            0.5 - th2 / 24.0,
            1.0 / 6.0 - th2 / 120.0,
            -th / 12.0,
            -th / 60.0,
        )
    } else {
        let (s, c) = th.sin_cos();
        (
            (1.0 - c) / th2,
            (th - s) / (th2 * th),
            (th * s - 2.0 * (1.0 - c)) / (th2 * th),
            (th * (1.0 - c) - 3.0 * (th - s)) / (th2 * th2),
        )
    };
    let c1 = psi.cross(dpsi);
    let c2 = psi.cross(&c1);
    let w = dpsi + c1 * a + c2 * b;
    let dth = if th > 0.0 { psi.dot(dpsi) / th } else { 0.0 };
    let dw = ddpsi
        + c1 * (da * dth)
        + psi.cross(ddpsi) * a
        + c2 * (db * dth)
        + (dpsi.cross(&c1) + psi.cross(&psi.cross(ddpsi))) * b;
    (w, dw)
}

/// The way from one stop to the next: one straight line and slerp, or lines and blended corners
/// through pass-through vias.
#[derive(Debug, Clone, PartialEq)]
pub struct Segment {
    /// Start pose (`s = 0`).
    pub from: Pose,
    /// End pose (`s = 1`).
    pub to: Pose,
    /// `Δp = p₁ − p₀`, m (the chord; the motion itself for a straight segment).
    pub displacement: Vector3<f64>,
    /// `φ`: rotation vector of `R₁ R₀ᵀ`, world frame, rad (the same).
    pub rotation: Vector3<f64>,
    /// The pieces, in order, and where each starts in `s` (`knots[k]`, with 1 at the end).
    pieces: Vec<Piece>,
    knots: Vec<f64>,
    /// Each piece's share of the time-optimal grid (fractions of the lines it covers).
    weights: Vec<f64>,
}

impl Segment {
    /// The straight segment from `from` to `to`.
    pub fn new(from: Pose, to: Pose) -> Self {
        let rotation = (to.rotation * from.rotation.inverse()).scaled_axis();
        let displacement = to.position - from.position;
        Self {
            from,
            to,
            displacement,
            rotation,
            pieces: vec![Piece::Line {
                from,
                displacement,
                rotation,
            }],
            knots: vec![0.0, 1.0],
            weights: vec![1.0],
        }
    }

    /// Whether the segment is one straight line (no pass-through via).
    pub fn is_straight(&self) -> bool {
        self.pieces.len() == 1 && matches!(self.pieces[0], Piece::Line { .. })
    }

    /// Distance between the end positions, m (the length of a straight segment).
    pub fn length(&self) -> f64 {
        self.displacement.norm()
    }

    /// Angle between the end rotations, rad.
    pub fn angle(&self) -> f64 {
        self.rotation.norm()
    }

    /// The length travelled by the platform origin along the segment, m (Gauss–Legendre on the
    /// curves, exact on the lines).
    pub fn path_length(&self) -> f64 {
        const X: [f64; 5] = [
            -0.906_179_845_938_664,
            -0.538_469_310_105_683,
            0.0,
            0.538_469_310_105_683,
            0.906_179_845_938_664,
        ];
        const W: [f64; 5] = [
            0.236_926_885_056_189,
            0.478_628_670_499_366,
            0.568_888_888_888_889,
            0.478_628_670_499_366,
            0.236_926_885_056_189,
        ];
        self.pieces
            .iter()
            .map(|p| match p {
                Piece::Line { displacement, .. } => displacement.norm(),
                Piece::Curve { .. } => (0..8)
                    .map(|j| {
                        X.iter()
                            .zip(W)
                            .map(|(x, w)| {
                                let t = (j as f64 + 0.5 + 0.5 * x) / 8.0;
                                let d = p.eval(t).1;
                                w * 0.5 / 8.0 * d.fixed_rows::<3>(0).norm()
                            })
                            .sum::<f64>()
                    })
                    .sum(),
            })
            .sum()
    }

    /// The piece at `s` and its parameter there.
    fn locate(&self, s: f64) -> (usize, f64) {
        let s = s.clamp(0.0, 1.0);
        let k = self
            .knots
            .partition_point(|&k| k <= s)
            .saturating_sub(1)
            .min(self.pieces.len() - 1);
        let span = self.knots[k + 1] - self.knots[k];
        (k, ((s - self.knots[k]) / span).clamp(0.0, 1.0))
    }

    /// The pose at path parameter `s` (clamped to `[0, 1]`).
    pub fn pose_at(&self, s: f64) -> Pose {
        if s >= 1.0 {
            return self.to;
        }
        let (k, t) = self.locate(s);
        self.pieces[k].eval(t).0
    }

    /// The pose at `s` and the path derivatives `q'(s)`, `q''(s)` (`[linear; angular]`, world):
    /// the twist is `ṡ q'`, the acceleration `s̈ q' + ṡ² q''`.
    pub fn derivatives(&self, s: f64) -> (Pose, Vector6<f64>, Vector6<f64>) {
        let (k, t) = self.locate(s);
        let span = self.knots[k + 1] - self.knots[k];
        let (mut pose, d1, d2) = self.pieces[k].eval(t);
        if s >= 1.0 {
            pose = self.to;
        }
        (pose, d1 / span, d2 / (span * span))
    }

    /// The grid of a time-optimal scaling with about `n` intervals per line between vias: the
    /// `s` of every grid point, 0 first and 1 last (uniform on a straight segment).
    pub fn grid(&self, n: usize) -> Vec<f64> {
        let mut out = vec![0.0];
        for (k, w) in self.weights.iter().enumerate() {
            let m = ((n as f64 * w).ceil() as usize).max(if self.is_straight() { n } else { 4 });
            let (a, b) = (self.knots[k], self.knots[k + 1]);
            out.extend((1..=m).map(|i| a + (b - a) * i as f64 / m as f64));
        }
        if let Some(last) = out.last_mut() {
            *last = 1.0;
        }
        out
    }

    /// The pieces as `(s0, s1, linear rate bound, angular rate bound)`: no robot point moves
    /// faster along `s` than `linear + ρ angular` (ρ its distance from the platform origin), for
    /// certified sweeps.
    pub fn rate_bounds(&self) -> Vec<(f64, f64, f64, f64)> {
        self.pieces
            .iter()
            .enumerate()
            .map(|(k, p)| {
                let span = self.knots[k + 1] - self.knots[k];
                let (l, a) = p.rate_bounds();
                (self.knots[k], self.knots[k + 1], l / span, a / span)
            })
            .collect()
    }

    /// Lines and corners through `poses` (the first and last are stops, the rest pass through
    /// with the given fractions `(f_in, f_out)` of their adjacent lines).
    fn blended(poses: &[Pose], fractions: &[(f64, f64)]) -> Self {
        let lines: Vec<Segment> = poses.windows(2).map(|w| Self::new(w[0], w[1])).collect();
        let mut pieces = Vec::new();
        let mut weights = Vec::new();
        for (j, line) in lines.iter().enumerate() {
            // This line runs from its start's f_out to its end's f_in.
            let a = if j == 0 { 0.0 } else { fractions[j - 1].1 };
            let b = if j + 1 == lines.len() {
                1.0
            } else {
                1.0 - fractions[j].0
            };
            if b - a > 1e-9 {
                pieces.push(Piece::Line {
                    from: line.pose_at(a),
                    displacement: line.displacement * (b - a),
                    rotation: line.rotation * (b - a),
                });
                weights.push(b - a);
            }
            if j + 1 < lines.len() {
                let (f_in, f_out) = fractions[j];
                let next = &lines[j + 1];
                pieces.push(Piece::Curve {
                    corner: poses[j + 1],
                    a_p: -line.displacement * f_in,
                    b_p: next.displacement * f_out,
                    a_psi: -line.rotation * f_in,
                    b_psi: next.rotation * f_out,
                });
                weights.push(f_in + f_out);
            }
        }
        // Scale each piece's share of s so that dq/ds is continuous at every joint: at a joint
        // the end tangent of one piece and the start tangent of the next are parallel.
        let mut spans = vec![1.0f64; pieces.len()];
        for k in 1..pieces.len() {
            let end = pieces[k - 1].eval(1.0).1.norm();
            let start = pieces[k].eval(0.0).1.norm();
            spans[k] = spans[k - 1] * start / end;
        }
        let total: f64 = spans.iter().sum();
        let mut knots = vec![0.0];
        let mut acc = 0.0;
        for sp in &spans {
            acc += sp / total;
            knots.push(acc);
        }
        if let Some(last) = knots.last_mut() {
            *last = 1.0;
        }
        let (from, to) = (poses[0], poses[poses.len() - 1]);
        Self {
            from,
            to,
            displacement: to.position - from.position,
            rotation: (to.rotation * from.rotation.inverse()).scaled_axis(),
            pieces,
            knots,
            weights,
        }
    }
}

/// Poses visited in order: the segments run from stop to stop.
#[derive(Debug, Clone, PartialEq)]
pub struct Path {
    poses: Vec<Pose>,
    passes: Vec<Pass>,
    segments: Vec<Segment>,
    /// The index in `poses` where each segment starts, and the last pose's.
    ends: Vec<usize>,
}

impl Path {
    /// A path through `poses` (at least two, finite, consecutive ones distinct), rest to rest at
    /// every one.
    pub fn new(poses: Vec<Pose>) -> Result<Self> {
        let passes = vec![Pass::Stop; poses.len()];
        Self::with_passes(poses, passes)
    }

    /// A path through `poses` that stops or passes through each as `passes` says (the first and
    /// last always stop; a corner turning back by more than 150° stops).
    pub fn with_passes(poses: Vec<Pose>, passes: Vec<Pass>) -> Result<Self> {
        if poses.len() < 2 {
            return Err(Error::Invalid(format!(
                "a path needs at least two poses, got {}",
                poses.len()
            )));
        }
        if passes.len() != poses.len() {
            return Err(Error::WrongCount {
                what: "stop/pass-through flags".into(),
                expected: poses.len(),
                got: passes.len(),
            });
        }
        if let Some(k) = poses.iter().position(|p| !p.is_finite()) {
            return Err(Error::Invalid(format!(
                "pose {} of the path is not finite",
                k + 1
            )));
        }
        let lines: Vec<Segment> = poses.windows(2).map(|w| Segment::new(w[0], w[1])).collect();
        if let Some(k) = lines
            .iter()
            .position(|s| s.length() < MIN_SEGMENT && s.angle() < MIN_SEGMENT)
        {
            return Err(Error::Invalid(format!(
                "poses {} and {} of the path are the same; remove one",
                k + 1,
                k + 2
            )));
        }
        // The fraction of each adjacent line a pass-through corner takes (None: a stop).
        let n = poses.len();
        let mut cut: Vec<Option<(f64, f64)>> = vec![None; n];
        for k in 1..n - 1 {
            let Pass::Through { blend } = passes[k] else {
                continue;
            };
            if let Some(b) = blend {
                if !(b.is_finite() && b > 0.0) {
                    return Err(Error::Invalid(format!(
                        "via {}: the blend distance must be a positive number of metres, got {b}",
                        k + 1
                    )));
                }
            }
            let (din, dout) = (&lines[k - 1], &lines[k]);
            let (u, v) = (
                six(din.displacement, din.rotation),
                six(dout.displacement, dout.rotation),
            );
            let cos = u.dot(&v) / (u.norm() * v.norm());
            if cos < MAX_TURN.cos() {
                continue;
            }
            // Half of each line at most (so corners never overlap); a line that only turns
            // gives up half of itself.
            let frac = |line: &Segment| match blend {
                Some(b) if line.length() > MIN_SEGMENT => (b / line.length()).min(0.5),
                _ => 0.5,
            };
            let (mut f_in, mut f_out) = (frac(din), frac(dout));
            if blend.is_none() {
                // The smoothest: as far as the shorter line allows, the same distance both ways.
                let d = din.length().min(dout.length()) * 0.5;
                if din.length() > MIN_SEGMENT && dout.length() > MIN_SEGMENT {
                    f_in = d / din.length();
                    f_out = d / dout.length();
                }
            }
            cut[k] = Some((f_in, f_out));
        }
        let mut segments = Vec::new();
        let mut ends = vec![0];
        let mut start = 0;
        for k in 1..n {
            if k + 1 == n || cut[k].is_none() {
                let seg = if k == start + 1 {
                    lines[start].clone()
                } else {
                    let fr: Vec<(f64, f64)> = cut[start + 1..k].iter().flatten().copied().collect();
                    Segment::blended(&poses[start..=k], &fr)
                };
                segments.push(seg);
                ends.push(k);
                start = k;
            }
        }
        Ok(Self {
            poses,
            passes,
            segments,
            ends,
        })
    }

    /// The poses, in order.
    pub fn poses(&self) -> &[Pose] {
        &self.poses
    }

    /// What the motion does at each pose (as given).
    pub fn passes(&self) -> &[Pass] {
        &self.passes
    }

    /// The segments, stop to stop.
    pub fn segments(&self) -> &[Segment] {
        &self.segments
    }

    /// The index of the pose each segment starts at (`stop_indices()[k]`) and ends at
    /// (`stop_indices()[k + 1]`).
    pub fn stop_indices(&self) -> &[usize] {
        &self.ends
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pose(p: [f64; 3], rpy: [f64; 3]) -> Pose {
        Pose::from_rpy_deg(p, rpy).expect("valid test input")
    }

    /// `q'` and `q''` against central differences of the poses (rotation by the rotation
    /// vector of the relative rotation), on every piece of a blended path with turns.
    #[test]
    fn derivatives_match_finite_differences() {
        let poses = vec![
            pose([0.0, 0.0, 1.0], [0.0, 0.0, 0.0]),
            pose([1.0, 0.2, 1.2], [10.0, -5.0, 30.0]),
            pose([1.5, 1.0, 1.0], [-5.0, 10.0, 60.0]),
            pose([0.5, 1.5, 1.4], [0.0, 0.0, 20.0]),
        ];
        let passes = vec![
            Pass::Stop,
            Pass::Through { blend: Some(0.3) },
            Pass::Through { blend: None },
            Pass::Stop,
        ];
        let path = Path::with_passes(poses, passes).expect("valid test input");
        assert_eq!(path.segments().len(), 1);
        let seg = &path.segments()[0];
        assert!(!seg.is_straight());
        let h = 1e-5;
        for i in 1..200 {
            let s = i as f64 / 200.0;
            let (p, d1, d2) = seg.derivatives(s);
            let (pm, pp) = (seg.pose_at(s - h), seg.pose_at(s + h));
            let v = (pp.position - pm.position) / (2.0 * h);
            let w = (pp.rotation * pm.rotation.inverse()).scaled_axis() / (2.0 * h);
            assert!(
                (v - d1.fixed_rows::<3>(0)).norm() < 1e-5 * (1.0 + v.norm()),
                "{s}"
            );
            assert!(
                (w - d1.fixed_rows::<3>(3)).norm() < 1e-5 * (1.0 + w.norm()),
                "{s}"
            );
            assert!((p.position - seg.pose_at(s).position).norm() < 1e-12);
            let (_, dm, _) = seg.derivatives(s - h);
            let (_, dp, _) = seg.derivatives(s + h);
            let a = (dp - dm) / (2.0 * h);
            // Central differences straddle a joint within h of it: skip those.
            let near_knot = seg.knots.iter().any(|k| (k - s).abs() < 2.0 * h);
            if !near_knot {
                assert!(
                    (a - d2).norm() < 1e-4 * (1.0 + a.norm()),
                    "{s}: {a} vs {d2}"
                );
            }
        }
        // C² at the joints: q' and q'' from both sides agree (q'' = 0 where a curve meets a
        // line), so a smooth timing has continuous accelerations.
        for &k in &seg.knots[1..seg.knots.len() - 1] {
            let (_, l, l2) = seg.derivatives(k - 1e-12);
            let (_, r, r2) = seg.derivatives(k + 1e-12);
            assert!((l - r).norm() < 1e-6 * l.norm(), "joint at {k}: {l} vs {r}");
            assert!(
                (l2 - r2).norm() < 1e-6 * (1.0 + l2.norm()),
                "joint at {k}: {l2} vs {r2}"
            );
        }
        // The curves do curve between the joints.
        let (_, _, mid) = seg.derivatives(0.5 * (seg.knots[1] + seg.knots[2]));
        assert!(mid.norm() > 0.1, "{mid}");
        // C³: q''' = 0 at the joints too, so q'' grows like δ² away from them (a quintic
        // blend's q'' would grow like δ: 1e-4 of its size here, not 1e-8).
        let peak = (1..1000)
            .map(|i| seg.derivatives(i as f64 / 1000.0).2.norm())
            .fold(0.0f64, f64::max);
        for w in seg.knots.windows(2) {
            let d = 1e-4 * (w[1] - w[0]);
            for at in [w[0] + d, w[1] - d] {
                let q2 = seg.derivatives(at).2.norm();
                assert!(q2 < 1e-6 * peak, "q'' {q2} at {at} (peak {peak})");
            }
        }
        assert_eq!(seg.pose_at(0.0), path.poses()[0]);
        assert_eq!(seg.pose_at(1.0), path.poses()[3]);
    }

    /// The angular rate and its derivative against finite differences of `exp(ψ(s))`, at
    /// angles on both sides of the series' switch and at zero.
    #[test]
    fn angular_rates_match_finite_differences_at_every_angle() {
        let d = Vector3::new(0.1, -0.2, 0.3);
        let dd = Vector3::new(-0.05, 0.02, 0.1);
        let axis = Vector3::new(1.0, 2.0, -1.0).normalize();
        for th in [0.0, 1e-7, 1e-4, 0.999e-3, 1.001e-3, 1e-2, 0.5, 2.0] {
            let psi = |s: f64| axis * th + d * s + dd * (0.5 * s * s);
            let rot = |s: f64| UnitQuaternion::from_scaled_axis(psi(s));
            let h = 1e-5;
            let w_fd = (rot(h) * rot(-h).inverse()).scaled_axis() / (2.0 * h);
            let (w, dw) = angular_rates(&psi(0.0), &d, &dd);
            assert!((w - w_fd).norm() < 1e-9, "{th}: {w} vs {w_fd}");
            let wp = angular_rates(&psi(h), &(d + dd * h), &dd).0;
            let wm = angular_rates(&psi(-h), &(d - dd * h), &dd).0;
            let dw_fd = (wp - wm) / (2.0 * h);
            assert!((dw - dw_fd).norm() < 1e-8, "{th}: {dw} vs {dw_fd}");
        }
    }

    /// A corner on a straight line is a straight line: same positions as the two stops' line.
    #[test]
    fn a_collinear_corner_stays_on_the_line() {
        let a = pose([0.0, 0.0, 1.0], [0.0; 3]);
        let b = pose([1.0, 0.0, 1.0], [0.0; 3]);
        let c = pose([3.0, 0.0, 1.0], [0.0; 3]);
        let path = Path::with_passes(
            vec![a, b, c],
            vec![Pass::Stop, Pass::Through { blend: None }, Pass::Stop],
        )
        .expect("valid test input");
        let seg = &path.segments()[0];
        for i in 0..=50 {
            let p = seg.pose_at(i as f64 / 50.0).position;
            assert!(p.y.abs() < 1e-12 && (p.z - 1.0).abs() < 1e-12);
        }
        assert!((seg.path_length() - 3.0).abs() < 1e-9);
        // Half of the shorter line either side: the curve runs from x = 0.5 to 1.5 and the
        // speed along s is continuous: |p'| is the same just before and after each joint.
        assert_eq!(seg.pieces.len(), 3);
    }

    /// A corner that turns back stops; stops split segments; the blend is refused when bad.
    #[test]
    fn stops_and_reversals_split_segments() {
        let a = pose([0.0, 0.0, 1.0], [0.0; 3]);
        let b = pose([1.0, 0.0, 1.0], [0.0; 3]);
        let c = pose([0.1, 0.05, 1.0], [0.0; 3]);
        let t = Pass::Through { blend: None };
        let path = Path::with_passes(vec![a, b, c], vec![Pass::Stop, t, Pass::Stop])
            .expect("valid test input");
        assert_eq!(path.segments().len(), 2);
        assert!(path.segments().iter().all(Segment::is_straight));
        assert_eq!(path.stop_indices(), &[0, 1, 2]);
        let d = pose([1.0, 1.0, 1.0], [0.0; 3]);
        let path = Path::with_passes(
            vec![a, b, d, a],
            vec![Pass::Stop, t, Pass::Stop, Pass::Stop],
        )
        .expect("valid test input");
        assert_eq!(path.segments().len(), 2);
        assert_eq!(path.stop_indices(), &[0, 2, 3]);
        let bad = Pass::Through { blend: Some(-1.0) };
        let e = Path::with_passes(vec![a, b, d], vec![Pass::Stop, bad, Pass::Stop])
            .expect_err("refused");
        assert!(e.to_string().contains("via 2: the blend distance"), "{e}");
    }

    /// The curve's rate bounds hold: no sampled |p'| or |ω| exceeds them.
    #[test]
    fn rate_bounds_bound_the_rates() {
        let poses = vec![
            pose([0.0, 0.0, 1.0], [0.0; 3]),
            pose([1.0, 0.5, 1.0], [0.0, 0.0, 40.0]),
            pose([1.2, 1.5, 1.3], [20.0, 0.0, 0.0]),
        ];
        let t = Pass::Through { blend: None };
        let path =
            Path::with_passes(poses, vec![Pass::Stop, t, Pass::Stop]).expect("valid test input");
        let seg = &path.segments()[0];
        for (s0, s1, lin, ang) in seg.rate_bounds() {
            for i in 0..=40 {
                let s = s0 + (s1 - s0) * i as f64 / 40.0;
                let (_, d1, _) = seg.derivatives(s.min(1.0 - 1e-12));
                assert!(d1.fixed_rows::<3>(0).norm() <= lin * (1.0 + 1e-9));
                assert!(d1.fixed_rows::<3>(3).norm() <= ang * (1.0 + 1e-9));
            }
        }
    }
}
