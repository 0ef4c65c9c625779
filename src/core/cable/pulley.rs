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
use wide::{f64x4, CmpLt};

use crate::core::error::{Error, Result};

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

impl Pulley {
    /// A pulley, checked: a positive finite radius and a finite axis of non-zero length (normalised).
    pub fn new(radius: f64, axis: Vector3<f64>, side: PulleySide) -> Result<Self> {
        if !(radius.is_finite() && radius > 0.0) {
            return Err(Error::Invalid(format!(
                "pulley_radius must be a positive number of m, got {radius}"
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
    if lf2.is_nan() || lf2 <= super::super::kinematics::MIN_CABLE_LENGTH.powi(2) {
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

/// Cables per SIMD group.
const LANES: usize = 4;

/// Up to four cables with pulleys, one coordinate per 4-lane vector. Unused lanes repeat lane 0.
#[derive(Debug, Clone, Copy, PartialEq)]
struct PulleyGroup {
    len: usize,
    platform_points: [f64x4; 3],
    frame_points: [f64x4; 3],
    axes: [f64x4; 3],
    references: [f64x4; 3],
    radii: f64x4,
}

/// A robot's cables and pulleys packed for fast inverse kinematics (four cables per SIMD
/// operation, like [`crate::core::kinematics::PackedCables`], which delegates to it when the robot
/// has pulleys). A cable without a pulley gets a wheel of radius 1e-12 m: the point model to
/// within rounding.
#[derive(Debug, Clone, PartialEq)]
pub struct PackedPulleyCables {
    n: usize,
    groups: Vec<PulleyGroup>,
}

/// Radius standing in for "no pulley" on a cable of a robot where other cables have one, m.
pub const NO_PULLEY_RADIUS: f64 = 1e-12;

impl PackedPulleyCables {
    /// Packs the cables of `robot`, with the pulleys of their properties.
    pub fn new(robot: &crate::core::Robot) -> Self {
        let default = Pulley {
            radius: NO_PULLEY_RADIUS,
            axis: Vector3::z(),
            side: PulleySide::Over,
        };
        let mut groups = Vec::with_capacity(robot.n_cables().div_ceil(LANES));
        for chunk in robot.cables.chunks(LANES) {
            let mut s = [[0.0; LANES]; 3];
            let mut f = [[0.0; LANES]; 3];
            let mut ax = [[0.0; LANES]; 3];
            let mut rf = [[0.0; LANES]; 3];
            let mut r = [0.0; LANES];
            for j in 0..LANES {
                let cable = &chunk[if j < chunk.len() { j } else { 0 }];
                let pulley = cable.properties.pulley.unwrap_or(default);
                let (a, e0) = (pulley.entry_axis(), pulley.reference_direction());
                for k in 0..3 {
                    s[k][j] = cable.platform_point[k];
                    f[k][j] = cable.frame_point[k];
                    ax[k][j] = a[k];
                    rf[k][j] = e0[k];
                }
                r[j] = pulley.radius;
            }
            groups.push(PulleyGroup {
                len: chunk.len(),
                platform_points: s.map(f64x4::new),
                frame_points: f.map(f64x4::new),
                axes: ax.map(f64x4::new),
                references: rf.map(f64x4::new),
                radii: f64x4::new(r),
            });
        }
        Self {
            n: robot.n_cables(),
            groups,
        }
    }

    /// Number of cables.
    pub fn n_cables(&self) -> usize {
        self.n
    }

    /// Inverse kinematics with pulleys into `state` (lengths `r β + l_f`, `J_inv` with the free
    /// segments' directions, the tangent points in `state.exit_points`). The pose must be finite
    /// and `state` sized for this robot (the caller, `PackedCables::ik_into`, sees to both).
    /// Errors when a platform point touches a wheel.
    pub fn ik_into(
        &self,
        rotation: &nalgebra::Matrix3<f64>,
        origin: &Vector3<f64>,
        state: &mut crate::core::CableState,
    ) -> Result<()> {
        let rr = |a: usize, b: usize| f64x4::splat(rotation[(a, b)]);
        let (r00, r01, r02) = (rr(0, 0), rr(0, 1), rr(0, 2));
        let (r10, r11, r12) = (rr(1, 0), rr(1, 1), rr(1, 2));
        let (r20, r21, r22) = (rr(2, 0), rr(2, 1), rr(2, 2));
        let (ox, oy, oz) = (
            f64x4::splat(origin.x),
            f64x4::splat(origin.y),
            f64x4::splat(origin.z),
        );
        if state.exit_points.len() != self.n {
            state.exit_points = vec![Vector3::zeros(); self.n];
        }
        let n = self.n;
        let tiny = f64x4::splat(1e-12);
        let min_lf2 = f64x4::splat(super::super::kinematics::MIN_CABLE_LENGTH.powi(2));
        let mut first = 0;
        for g in &self.groups {
            let [sx, sy, sz] = g.platform_points;
            let [fx, fy, fz] = g.frame_points;
            let [ax, ay, az] = g.axes;
            let r = g.radii;
            let rsx = r00 * sx + r01 * sy + r02 * sz;
            let rsy = r10 * sx + r11 * sy + r12 * sz;
            let rsz = r20 * sx + r21 * sy + r22 * sz;
            let (px, py, pz) = (rsx + ox, rsy + oy, rsz + oz);
            // b = B − u split along the axis (ζ) and across it (ρ e).
            let (bx, by, bz) = (px - fx, py - fy, pz - fz);
            let zeta = bx * ax + by * ay + bz * az;
            let (qx, qy, qz) = (bx - zeta * ax, by - zeta * ay, bz - zeta * az);
            let rho = (qx * qx + qy * qy + qz * qz).sqrt();
            let on_axis = rho.cmp_lt(tiny);
            let inv_rho = f64x4::ONE / rho;
            let [e0x, e0y, e0z] = g.references;
            let ex = on_axis.blend(e0x, qx * inv_rho);
            let ey = on_axis.blend(e0y, qy * inv_rho);
            let ez = on_axis.blend(e0z, qz * inv_rho);
            // Tangent point in the wheel plane (module docs).
            let dr = rho - r;
            let d2 = dr * dr + zeta * zeta;
            let lf2 = d2 - r * r;
            let k = g.len;
            if (lf2.cmp_lt(min_lf2) | lf2.is_nan()).any() {
                let l = lf2.to_array();
                let j = (0..k)
                    .find(|&j| {
                        l[j] < super::super::kinematics::MIN_CABLE_LENGTH.powi(2) || l[j].is_nan()
                    })
                    .unwrap_or(0);
                return Err(inside_wheel(first + j));
            }
            let lf = lf2.sqrt();
            let inv_d2 = f64x4::ONE / d2;
            let n_rho = (r * dr - lf * zeta) * inv_d2;
            let n_zeta = (r * zeta + lf * dr) * inv_d2;
            let beta = n_zeta.atan2(-n_rho);
            let beta = beta
                .cmp_lt(f64x4::ZERO)
                .blend(beta + f64x4::splat(std::f64::consts::TAU), beta);
            let length = r * beta + lf;
            let (ux, uy, uz) = (
                n_zeta * ex - n_rho * ax,
                n_zeta * ey - n_rho * ay,
                n_zeta * ez - n_rho * az,
            );
            let one_n = f64x4::ONE + n_rho;
            let (cx, cy, cz) = (
                fx + r * (one_n * ex + n_zeta * ax),
                fy + r * (one_n * ey + n_zeta * ay),
                fz + r * (one_n * ez + n_zeta * az),
            );
            let mx = rsy * uz - rsz * uy;
            let my = rsz * ux - rsx * uz;
            let mz = rsx * uy - rsy * ux;
            let jac = state.jacobian.as_mut_slice();
            for (c, v) in [ux, uy, uz, mx, my, mz].iter().enumerate() {
                let v = v.to_array();
                jac[c * n + first..c * n + first + k].copy_from_slice(&v[..k]);
            }
            state.lengths[first..first + k].copy_from_slice(&length.to_array()[..k]);
            let (px, py, pz) = (px.to_array(), py.to_array(), pz.to_array());
            let (cx, cy, cz) = (cx.to_array(), cy.to_array(), cz.to_array());
            for j in 0..k {
                state.platform_points_world[first + j] = Vector3::new(px[j], py[j], pz[j]);
                state.exit_points[first + j] = Vector3::new(cx[j], cy[j], cz[j]);
            }
            first += k;
        }
        Ok(())
    }
}

#[cold]
fn inside_wheel(i: usize) -> Error {
    Error::Pose(format!(
        "cable {}: the platform point touches its exit pulley's wheel (no tangent point); move the platform away from the pulley",
        i + 1
    ))
}
