//! Swivelling pulleys at the frame exits: the cable's true exit point, direction and winch length.
//!
//! The seed's exit is "a pulley with a revolute joint rotating around the vertical axis" (§3). The
//! model is the one of Pott's WireX and of Bruckmann et al. (T. Bruckmann, L. Mikelsons, T. Brandt,
//! M. Hiller, D. Schramm, "Wire robots part I: kinematics, analysis & design", in *Parallel
//! Manipulators, New Developments*, I-Tech, 2008, §3; A. Pott, *Cable-Driven Parallel Robots:
//! Theory and Application*, Springer 2018, §2.7 "Pulley kinematics"):
//!
//! - The cable comes from the winch along the swivel axis `a` and touches the wheel at the frame
//!   point `u` (which lies on the axis). The wheel (radius `r`) swivels about `a` so that its plane
//!   contains the platform point `B`: with `b = B − u`, `ζ = b·a` and `p = b − ζ a`, the plane is
//!   spanned by `e = p/‖p‖` and `a`, and the wheel's centre is `M = u + r e`.
//! - In that plane (coordinates `ρ` along `e`, `ζ` along `a`) the cable wraps the wheel from the
//!   entry point and leaves it tangentially at `C` towards `B`. With `d = (ρ − r, ζ)` = `B − M`,
//!   `D = ‖d‖`, the free length is `l_f = √(D² − r²)` and the radius to the tangent point is
//!   `n = (r d + l_f d⊥)/D²`, `d⊥ = (−ζ, ρ − r)` (Pott's `cos β = r/D` construction written without
//!   angles, so that four cables run as one SIMD operation).
//! - The wrap angle is `β = atan2(n_ζ, −n_ρ)` in `[0, 2π)` (β = π for a cable that leaves the wheel
//!   straight down after wrapping over its top); the length the winch winds is `L = r β + l_f`.
//!   The packed path (`PackedPulleyCables`) evaluates this `atan2` with one division
//!   (`wrap_angle`: Cephes' rational `atan` over a common denominator) and takes `1/ρ` and `1/D²`
//!   from one more: divisions, not multiplications, are the slow part of IK.
//! - The free segment's unit vector is `t = n_ζ e − n_ρ a` (from `C` towards `B`). `∂L/∂B = t`
//!   (the wrap and the swivel are stationary), so `J_inv`'s rows are `[tᵀ, (R s × t)ᵀ]`, the same
//!   formula as the point model with `l̂` replaced by `t`, and `C` is the exit point for statics.
//!
//! `side` picks which way the cable arrives along the axis: [`PulleySide::Over`] (default): it
//! runs along `+a` into the wheel (from a winch below the exit, as on posts) and wraps over it;
//! [`PulleySide::Under`]: along `−a` (from a winch above), wrapping under it. As `r → 0` every
//! formula tends to the point model (`C → u`, `L → ‖B − u‖`, `t → l̂`).

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::limits::MIN_CABLE_LENGTH;

/// Which way the cable reaches the wheel along the swivel axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PulleySide {
    /// The cable runs along `+axis` into the wheel (winch below) and leaves over its top.
    #[default]
    Over,
    /// The cable runs along `−axis` into the wheel (winch above) and leaves under it.
    Under,
}

impl PulleySide {
    /// The name in robot files: `over` or `under`.
    pub fn name(self) -> &'static str {
        match self {
            PulleySide::Over => "over",
            PulleySide::Under => "under",
        }
    }
}

impl std::str::FromStr for PulleySide {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "over" => Ok(PulleySide::Over),
            "under" => Ok(PulleySide::Under),
            other => Err(Error::Invalid(format!(
                "pulley_side must be over or under, got '{other}'"
            ))),
        }
    }
}

/// A swivelling exit pulley (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Pulley {
    /// Wheel radius `r`, m (> 0).
    pub radius: f64,
    /// Swivel axis `a`, world frame, unit length (default vertical, `[0, 0, 1]`).
    pub axis: Vector3<f64>,
    /// Which way the cable reaches the wheel along the axis.
    pub side: PulleySide,
}

/// The largest pulley radius, m (a winch drum or exit pulley is centimetres to decimetres; a
/// radius as large as the frame makes its tangent geometry meaningless).
pub const MAX_PULLEY_RADIUS: f64 = 10.0;

impl Pulley {
    /// A pulley, checked: a positive finite radius and a finite axis of non-zero length (normalised).
    pub fn new(radius: f64, axis: Vector3<f64>, side: PulleySide) -> Result<Self> {
        if !(radius.is_finite() && radius > 0.0 && radius <= MAX_PULLEY_RADIUS) {
            return Err(Error::Invalid(format!(
                "pulley_radius must be a positive number of m up to {MAX_PULLEY_RADIUS}, got {}",
                crate::error::Short(radius)
            )));
        }
        let norm = axis.norm();
        if !(norm.is_finite() && norm > 1e-9) {
            return Err(Error::Invalid(format!(
                "the pulley axis must be a finite vector of non-zero length, got ({}, {}, {})",
                axis.x, axis.y, axis.z
            )));
        }
        Ok(Self {
            radius,
            axis: axis / norm,
            side,
        })
    }

    /// Checks the invariants of [`Pulley::new`] (for robots built in code).
    pub fn validate(&self) -> Result<()> {
        Pulley::new(self.radius, self.axis, self.side).and_then(|p| {
            if (p.axis - self.axis).norm() > 1e-9 {
                Err(Error::Invalid(
                    "the pulley axis must have unit length".into(),
                ))
            } else {
                Ok(())
            }
        })
    }

    /// The direction in which the cable runs into the wheel: `±axis`.
    pub fn entry_axis(&self) -> Vector3<f64> {
        match self.side {
            PulleySide::Over => self.axis,
            PulleySide::Under => -self.axis,
        }
    }

    /// A unit vector perpendicular to the axis: the wheel's direction when `B` lies on the axis.
    pub fn reference_direction(&self) -> Vector3<f64> {
        let a = self.entry_axis();
        let helper = if a.x.abs() < 0.9 {
            Vector3::x()
        } else {
            Vector3::y()
        };
        (helper - a * a.dot(&helper)).normalize()
    }
}

/// The cable path over one pulley to a platform point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PulleyPath {
    /// Length the winch winds: wrapped arc plus free segment, `r β + l_f`, m.
    pub length: f64,
    /// Wrap angle `β`, rad, in `[0, 2π)`.
    pub wrap_angle: f64,
    /// Free (straight) length from the tangent point to the platform point, m.
    pub free_length: f64,
    /// Tangent point `C` where the cable leaves the wheel, world, m.
    pub exit_point: Vector3<f64>,
    /// Unit vector of the free segment, from `C` towards the platform point.
    pub direction: Vector3<f64>,
    /// Centre of the wheel, world, m.
    pub wheel_center: Vector3<f64>,
    /// Unit vector from the swivel axis towards the wheel's centre (the wheel plane's `e`).
    pub swivel_direction: Vector3<f64>,
}

impl PulleyPath {
    /// `n ≥ 2` points of the wrapped arc, from the entry point `u` to the tangent point `C`,
    /// world, m (for drawing the cable on the wheel). `axis` is the pulley's entry axis
    /// ([`Pulley::entry_axis`]).
    pub fn arc_points(&self, axis: &Vector3<f64>, n: usize) -> Vec<Vector3<f64>> {
        let n = n.max(2);
        let r = (self.exit_point - self.wheel_center).norm();
        (0..n)
            .map(|k| {
                // φ runs from π (the entry point) down to π − β (the tangent point).
                let phi = std::f64::consts::PI - self.wrap_angle * k as f64 / (n - 1) as f64;
                self.wheel_center + (self.swivel_direction * phi.cos() + axis * phi.sin()) * r
            })
            .collect()
    }
}

/// The cable from `frame_point` over `pulley` to the platform point `b_world`; `None` when the
/// platform point touches or lies inside the wheel (no tangent exists).
pub fn pulley_path(
    frame_point: &Vector3<f64>,
    pulley: &Pulley,
    b_world: &Vector3<f64>,
) -> Option<PulleyPath> {
    let r = pulley.radius;
    let a = pulley.entry_axis();
    let b = b_world - frame_point;
    let zeta = b.dot(&a);
    let p = b - a * zeta;
    let rho = p.norm();
    let e = if rho > 1e-12 {
        p / rho
    } else {
        pulley.reference_direction()
    };
    let dr = rho - r;
    let d2 = dr * dr + zeta * zeta;
    let lf2 = d2 - r * r;
    if lf2.is_nan() || lf2 <= MIN_CABLE_LENGTH * MIN_CABLE_LENGTH {
        return None;
    }
    let lf = lf2.sqrt();
    let n_rho = (r * dr - lf * zeta) / d2;
    let n_zeta = (r * zeta + lf * dr) / d2;
    let mut beta = n_zeta.atan2(-n_rho);
    if beta < 0.0 {
        beta += std::f64::consts::TAU;
    }
    Some(PulleyPath {
        length: r * beta + lf,
        wrap_angle: beta,
        free_length: lf,
        exit_point: frame_point + (e * (1.0 + n_rho) + a * n_zeta) * r,
        direction: e * n_zeta - a * n_rho,
        wheel_center: frame_point + e * r,
        swivel_direction: e,
    })
}

/// Radius standing in for "no pulley" on a cable of a robot where other cables have one, m (the
/// packed pulley path of [`crate::kinematics`]).
pub const NO_PULLEY_RADIUS: f64 = 1e-12;
