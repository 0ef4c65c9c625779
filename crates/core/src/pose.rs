//! The pose of the platform: where it is and how it is turned.
//!
//! A [`Pose`] is `world_from_platform`: a position `o` (m, world frame) and a rotation `R` held as a
//! unit quaternion. At the user interface orientations are roll, pitch, yaw in degrees, fixed-axis
//! XYZ: `R = Rz(yaw) · Ry(pitch) · Rx(roll)`; quaternions are written `w, x, y, z`. Inside, angles
//! are radians.

use nalgebra::{Matrix3, Point3, Quaternion, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use super::error::{Error, Result};
use super::limits::{within, within_named, MAX_ANGLE_DEG, MAX_LENGTH};

/// Position and orientation of the platform frame in the world frame (`world_from_platform`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    /// Origin of the platform frame, world frame, m.
    pub position: Vector3<f64>,
    /// Rotation from platform frame to world frame.
    pub rotation: UnitQuaternion<f64>,
}

impl Default for Pose {
    fn default() -> Self {
        Self::identity()
    }
}

impl Pose {
    /// The platform at the world origin, not rotated.
    pub fn identity() -> Self {
        Self {
            position: Vector3::zeros(),
            rotation: UnitQuaternion::identity(),
        }
    }

    /// A pose at `position` with no rotation.
    pub fn from_position(position: Vector3<f64>) -> Self {
        Self {
            position,
            rotation: UnitQuaternion::identity(),
        }
    }

    /// A pose from a position (m) and roll, pitch, yaw in radians (fixed-axis XYZ).
    pub fn from_rpy(position: Vector3<f64>, roll: f64, pitch: f64, yaw: f64) -> Self {
        Self {
            position,
            rotation: rotation_from_rpy(roll, pitch, yaw),
        }
    }

    /// A pose from a position (m) and roll, pitch, yaw in degrees; checks that all are finite
    /// and in range (position within ±1e4 m, angles within ±1e6°: see [`super::limits`]).
    pub fn from_rpy_deg(position: [f64; 3], rpy_deg: [f64; 3]) -> Result<Self> {
        let position = checked_vector("position", position)?;
        for (name, v) in ["roll", "pitch", "yaw"].iter().zip(rpy_deg) {
            within(name, v, MAX_ANGLE_DEG, "deg")?;
        }
        Ok(Self::from_rpy(
            position,
            rpy_deg[0].to_radians(),
            rpy_deg[1].to_radians(),
            rpy_deg[2].to_radians(),
        ))
    }

    /// A pose from a position (m) and a quaternion `w, x, y, z` (normalised here; zero is an error).
    ///
    /// The quaternion is first divided by its largest entry, so its norm cannot overflow or
    /// underflow: `1e308, 1e308, 1e308, 1e308` is the same rotation as `1, 1, 1, 1`.
    pub fn from_quaternion(position: [f64; 3], wxyz: [f64; 4]) -> Result<Self> {
        let position = checked_vector("position", position)?;
        for (name, v) in [
            "quaternion w",
            "quaternion x",
            "quaternion y",
            "quaternion z",
        ]
        .iter()
        .zip(wxyz)
        {
            within(name, v, f64::MAX, "")?;
        }
        let scale = wxyz.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if scale == 0.0 {
            return Err(Error::ZeroQuaternion(wxyz));
        }
        let s = wxyz.map(|v| v / scale);
        let q = Quaternion::new(s[0], s[1], s[2], s[3]);
        Ok(Self {
            position,
            rotation: UnitQuaternion::from_quaternion(q),
        })
    }

    /// The rotation matrix `R` (platform → world).
    pub fn rotation_matrix(&self) -> Matrix3<f64> {
        *self.rotation.to_rotation_matrix().matrix()
    }

    /// Roll, pitch, yaw in radians (fixed-axis XYZ), the inverse of [`Pose::from_rpy`].
    pub fn rpy(&self) -> [f64; 3] {
        let (r, p, y) = self.rotation.euler_angles();
        [r, p, y]
    }

    /// Roll, pitch, yaw in degrees.
    pub fn rpy_deg(&self) -> [f64; 3] {
        self.rpy().map(f64::to_degrees)
    }

    /// The quaternion as `[w, x, y, z]`, with `w ≥ 0`.
    pub fn quaternion_wxyz(&self) -> [f64; 4] {
        let q = self.rotation.quaternion();
        let s = if q.w < 0.0 { -1.0 } else { 1.0 };
        [s * q.w, s * q.i, s * q.j, s * q.k]
    }

    /// Maps a point given in the platform frame to the world frame: `R p + o`.
    pub fn world_from_platform(&self, platform_point: &Vector3<f64>) -> Vector3<f64> {
        self.rotation * platform_point + self.position
    }

    /// The same pose as a point (for APIs that want one).
    pub fn origin(&self) -> Point3<f64> {
        Point3::from(self.position)
    }

    /// True when position and rotation are all finite numbers.
    pub fn is_finite(&self) -> bool {
        self.position.iter().all(|v| v.is_finite())
            && self.rotation.coords.iter().all(|v| v.is_finite())
    }

    /// The pose moved by a small twist-like step `[dx; dθ]` (world frame): position `+dx`, rotation
    /// `exp(dθ) R`. Used by forward kinematics and finite-difference checks.
    pub fn perturbed(&self, dx: &Vector3<f64>, dtheta: &Vector3<f64>) -> Self {
        Self {
            position: self.position + dx,
            rotation: UnitQuaternion::from_scaled_axis(*dtheta) * self.rotation,
        }
    }
}

/// `R = Rz(yaw) · Ry(pitch) · Rx(roll)`, angles in radians.
pub fn rotation_from_rpy(roll: f64, pitch: f64, yaw: f64) -> UnitQuaternion<f64> {
    // nalgebra's from_euler_angles is exactly this fixed-axis XYZ convention (roll about x first,
    // then pitch about the fixed y, then yaw about the fixed z), built from the half angles
    // without a matrix (tests/core `rpy_is_fixed_axis_xyz` checks it against the matrix product).
    UnitQuaternion::from_euler_angles(roll, pitch, yaw)
}

/// The skew-symmetric matrix `S(v)` with `S(v) u = v × u` (seed §4.2).
pub fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

/// A vector of lengths from three numbers, each checked to be finite and within ±1e4 m.
pub fn checked_vector(what: &str, v: [f64; 3]) -> Result<Vector3<f64>> {
    for (axis, value) in ["x", "y", "z"].iter().zip(v) {
        within_named(value, MAX_LENGTH, "m", || format!("{what} {axis}"))?;
    }
    Ok(Vector3::new(v[0], v[1], v[2]))
}
