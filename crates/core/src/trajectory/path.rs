//! The geometric path: poses visited in order, a straight line and a slerp between each pair.
//!
//! Segment `k` goes from pose `k` to pose `k + 1` with one path parameter `s ∈ [0, 1]`:
//! position `p(s) = p₀ + s Δp` and rotation `R(s) = exp(s φ) R₀`, where `φ` is the rotation
//! vector (world frame, angle ≤ π, the shorter way) of `R₁ R₀ᵀ`. Both move together, so the
//! rotation turns about one fixed world axis: with a time scaling `s(t)` the twist is
//! `[v; ω] = ṡ [Δp; φ]` and the acceleration `[a; α] = s̈ [Δp; φ]` (no velocity term: straight
//! lines and a fixed axis have no curvature).

use nalgebra::{UnitQuaternion, Vector3};

use crate::error::{Error, Result};
use crate::pose::Pose;

/// Two consecutive poses closer than this (m, and rad of rotation) are the same pose: one rule
/// for every profile (a micrometre is below any winch's resolution; at 1e-9 m the profiles gave
/// three different answers).
pub const MIN_SEGMENT: f64 = 1e-6;

/// One straight-line-and-slerp piece between two poses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    /// Start pose (`s = 0`).
    pub from: Pose,
    /// End pose (`s = 1`).
    pub to: Pose,
    /// `Δp = p₁ − p₀`, m.
    pub displacement: Vector3<f64>,
    /// `φ`: rotation vector of `R₁ R₀ᵀ`, world frame, rad.
    pub rotation: Vector3<f64>,
}

impl Segment {
    /// The segment from `from` to `to`.
    pub fn new(from: Pose, to: Pose) -> Self {
        let rotation = (to.rotation * from.rotation.inverse()).scaled_axis();
        Self {
            from,
            to,
            displacement: to.position - from.position,
            rotation,
        }
    }

    /// Distance travelled by the platform origin, m.
    pub fn length(&self) -> f64 {
        self.displacement.norm()
    }

    /// Angle turned, rad.
    pub fn angle(&self) -> f64 {
        self.rotation.norm()
    }

    /// The pose at path parameter `s` (clamped to `[0, 1]`).
    pub fn pose_at(&self, s: f64) -> Pose {
        let s = s.clamp(0.0, 1.0);
        if s >= 1.0 {
            return self.to;
        }
        Pose {
            position: self.from.position + self.displacement * s,
            rotation: UnitQuaternion::from_scaled_axis(self.rotation * s) * self.from.rotation,
        }
    }
}

/// Poses visited in order, rest to rest at each one.
#[derive(Debug, Clone, PartialEq)]
pub struct Path {
    poses: Vec<Pose>,
    segments: Vec<Segment>,
}

impl Path {
    /// A path through `poses` (at least two, finite, consecutive ones distinct).
    pub fn new(poses: Vec<Pose>) -> Result<Self> {
        if poses.len() < 2 {
            return Err(Error::Invalid(format!(
                "a path needs at least two poses, got {}",
                poses.len()
            )));
        }
        if let Some(k) = poses.iter().position(|p| !p.is_finite()) {
            return Err(Error::Invalid(format!(
                "pose {} of the path is not finite",
                k + 1
            )));
        }
        let segments: Vec<Segment> = poses.windows(2).map(|w| Segment::new(w[0], w[1])).collect();
        if let Some(k) = segments
            .iter()
            .position(|s| s.length() < MIN_SEGMENT && s.angle() < MIN_SEGMENT)
        {
            return Err(Error::Invalid(format!(
                "poses {} and {} of the path are the same; remove one (the path rests at every pose anyway)",
                k + 1,
                k + 2
            )));
        }
        Ok(Self { poses, segments })
    }

    /// The poses, in order.
    pub fn poses(&self) -> &[Pose] {
        &self.poses
    }

    /// The segments, `poses().len() − 1` of them.
    pub fn segments(&self) -> &[Segment] {
        &self.segments
    }
}
