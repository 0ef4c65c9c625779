//! The packed inverse kinematics of cables over swivelling pulleys: four cables per SIMD
//! operation, the geometry of [`crate::cable::pulley`] (its module docs derive it) written without
//! angles but one `atan2` per cable, which `wrap_angle` evaluates with one division.
//! [`super::PackedCables`] delegates to [`PackedPulleyCables`] when the robot has pulleys.

use nalgebra::Vector3;

use super::simd::{pack_points, store_group, store_points, GroupLanes, VisitGroup};
use super::{CableState, MIN_CABLE_LENGTH};
use crate::cable::pulley::{Pulley, PulleySide, NO_PULLEY_RADIUS};
use crate::error::{Error, Result};
use crate::lanes::{self, f64x4, Select, Simd, SimdBase, SimdFloat, SimdMask};
use crate::Robot;

/// Cables per SIMD group.
const LANES: usize = 4;

/// Up to four cables with pulleys, `[axis][lane]` per coordinate. Unused lanes repeat lane 0.
#[derive(Debug, Clone, Copy, PartialEq)]
struct PulleyGroup {
    len: usize,
    platform_points: [[f64; LANES]; 3],
    frame_points: [[f64; LANES]; 3],
    axes: [[f64; LANES]; 3],
    references: [[f64; LANES]; 3],
    radii: [f64; LANES],
}

/// A robot's cables and pulleys packed for fast inverse kinematics (four cables per SIMD
/// operation, like [`crate::kinematics::PackedCables`], which delegates to it when the robot
/// has pulleys). A cable without a pulley gets a wheel of radius 1e-12 m: the point model to
/// within rounding.
#[derive(Debug, Clone, PartialEq)]
pub struct PackedPulleyCables {
    n: usize,
    groups: Vec<PulleyGroup>,
}

impl PackedPulleyCables {
    /// Packs the cables of `robot`, with the pulleys of their properties.
    pub fn new(robot: &Robot) -> Self {
        let default = Pulley {
            radius: NO_PULLEY_RADIUS,
            axis: Vector3::z(),
            side: PulleySide::Over,
        };
        let groups = robot
            .cables
            .chunks(LANES)
            .map(|chunk| {
                let pulleys: Vec<Pulley> = chunk
                    .iter()
                    .map(|c| c.properties.pulley.unwrap_or(default))
                    .collect();
                let points = |f: &dyn Fn(usize) -> Vector3<f64>| {
                    pack_points(&(0..chunk.len()).map(f).collect::<Vec<_>>())
                };
                let mut radii = [pulleys[0].radius; LANES];
                for (r, p) in radii.iter_mut().zip(&pulleys) {
                    *r = p.radius;
                }
                PulleyGroup {
                    len: chunk.len(),
                    platform_points: points(&|j| chunk[j].platform_point),
                    frame_points: points(&|j| chunk[j].frame_point),
                    axes: points(&|j| pulleys[j].entry_axis()),
                    references: points(&|j| pulleys[j].reference_direction()),
                    radii,
                }
            })
            .collect();
        Self {
            n: robot.n_cables(),
            groups,
        }
    }

    /// Number of cables.
    pub fn n_cables(&self) -> usize {
        self.n
    }

    /// Inverse kinematics with pulleys into `state` at the SIMD level `simd` (lengths `r β + l_f`,
    /// `J_inv` with the free segments' directions, the tangent points in `state.exit_points`).
    /// The pose must be finite and `state` sized for this robot (the caller,
    /// `PackedCables::ik_simd`, sees to both). Errors when a platform point touches a wheel.
    #[inline(always)]
    pub(crate) fn ik_simd<S: Simd>(
        &self,
        simd: S,
        rotation: &nalgebra::Matrix3<f64>,
        origin: &Vector3<f64>,
        state: &mut CableState,
        visit: &mut impl VisitGroup<S>,
    ) -> Result<()> {
        let splat = |x: f64| f64x4::splat(simd, x);
        let rr = |a: usize, b: usize| splat(rotation[(a, b)]);
        let (r00, r01, r02) = (rr(0, 0), rr(0, 1), rr(0, 2));
        let (r10, r11, r12) = (rr(1, 0), rr(1, 1), rr(1, 2));
        let (r20, r21, r22) = (rr(2, 0), rr(2, 1), rr(2, 2));
        let (ox, oy, oz) = (splat(origin.x), splat(origin.y), splat(origin.z));
        if state.exit_points.len() != self.n {
            state.exit_points = vec![Vector3::zeros(); self.n];
        }
        let tiny = splat(1e-12);
        let min_lf2 = MIN_CABLE_LENGTH * MIN_CABLE_LENGTH;
        let load = |v: &[f64; LANES]| f64x4::from_slice(simd, v);
        let load3 = |v: &[[f64; LANES]; 3]| [load(&v[0]), load(&v[1]), load(&v[2])];
        let mut first = 0;
        for g in &self.groups {
            let [sx, sy, sz] = load3(&g.platform_points);
            let [fx, fy, fz] = load3(&g.frame_points);
            let [ax, ay, az] = load3(&g.axes);
            let r = load(&g.radii);
            let rsx = r00 * sx + r01 * sy + r02 * sz;
            let rsy = r10 * sx + r11 * sy + r12 * sz;
            let rsz = r20 * sx + r21 * sy + r22 * sz;
            let (px, py, pz) = (rsx + ox, rsy + oy, rsz + oz);
            // b = B − u split along the axis (ζ) and across it (ρ e).
            let (bx, by, bz) = (px - fx, py - fy, pz - fz);
            let zeta = bx * ax + by * ay + bz * az;
            let (qx, qy, qz) = (bx - zeta * ax, by - zeta * ay, bz - zeta * az);
            let rho = (qx * qx + qy * qy + qz * qz).sqrt();
            let on_axis = rho.simd_lt(tiny);
            // Tangent point in the wheel plane (module docs).
            let dr = rho - r;
            let d2 = dr * dr + zeta * zeta;
            let lf2 = d2 - r * r;
            let k = g.len;
            // `!(lf2 ≥ min)` also catches NaN.
            if !lf2.simd_ge(min_lf2).all_true() {
                let l = lanes::to_array(lf2);
                let j = (0..k)
                    .find(|&j| l[j] < min_lf2 || l[j].is_nan())
                    .unwrap_or(0);
                return Err(inside_wheel(first + j));
            }
            let lf = lf2.sqrt();
            // 1/ρ and 1/D² from one division: 1/(ρ D²). On the axis (ρ < 1e-12, e = e0) ρ is
            // replaced by 1e-12 so that 1/D² stays finite.
            let rho_safe = rho.max(tiny);
            let inv = splat(1.0) / (rho_safe * d2);
            let (inv_rho, inv_d2) = (d2 * inv, rho_safe * inv);
            let [e0x, e0y, e0z] = load3(&g.references);
            let ex = on_axis.select(e0x, qx * inv_rho);
            let ey = on_axis.select(e0y, qy * inv_rho);
            let ez = on_axis.select(e0z, qz * inv_rho);
            let n_rho = (r * dr - lf * zeta) * inv_d2;
            let n_zeta = (r * zeta + lf * dr) * inv_d2;
            let beta = wrap_angle(n_rho, n_zeta);
            let length = r * beta + lf;
            let (ux, uy, uz) = (
                n_zeta * ex - n_rho * ax,
                n_zeta * ey - n_rho * ay,
                n_zeta * ez - n_rho * az,
            );
            let one_n = splat(1.0) + n_rho;
            let (cx, cy, cz) = (
                fx + r * (one_n * ex + n_zeta * ax),
                fy + r * (one_n * ey + n_zeta * ay),
                fz + r * (one_n * ez + n_zeta * az),
            );
            let mx = rsy * uz - rsz * uy;
            let my = rsz * ux - rsx * uz;
            let mz = rsx * uy - rsy * ux;
            let columns = [ux, uy, uz, mx, my, mz];
            store_group(state, first, k, length, columns, [px, py, pz]);
            store_points(&mut state.exit_points[first..first + k], [cx, cy, cz]);
            visit.visit(&GroupLanes {
                first,
                len: k,
                lengths: length,
                columns,
            });
            first += k;
        }
        Ok(())
    }
}

/// The wrap angle `β = atan2(n_ζ, −n_ρ)` in `[0, 2π)` of four unit vectors `n` (module docs),
/// with one division where a vector `atan2` (as `wide`'s) takes three.
///
/// The same reduction as Cephes' `atan` (S. L. Moshier; the rational approximation and its
/// constants as in `wide` and Agner Fog's vector class library): with `x = −n_ρ`, `y = n_ζ`, the
/// angle of `(|x|, |y|)` folded into the first octant is `atan(t)`, `t = min/max ∈ [0, 1]`;
/// for `t ≥ 0.66` it is `π/4 + atan(z)`, `z = (t − 1)/(t + 1)`; and
/// `atan(z) = z + z³ P(z²)/Q(z²)` (`P` of degree 4, `Q` monic of degree 5) for `|z| ≤ 0.66`.
/// Written with `z = N/M` (`N = min`, `M = max`, or `N = min − max`, `M = min + max`) and
/// multiplied through by `M¹⁰`, `P` and `Q` become homogeneous polynomials `P_h(N², M²)`,
/// `Q_h(N², M²)` and `atan(z) = N (Q_h + N² P_h) / (M Q_h)`: the ratio `t`, the reduced `z` and
/// `P/Q` (a division each) become one division. `|n| = 1` keeps the powers far from overflow
/// and underflow (`M ≥ 1/√2`). The octant is then unfolded as `atan2` does. Agrees with
/// `f64::atan2` to 1e-15 rad (the unit test sweeps the circle).
// Cephes' coefficients as published (more digits than an f64 holds).
#[allow(clippy::excessive_precision)]
#[inline(always)]
fn wrap_angle<S: Simd>(n_rho: f64x4<S>, n_zeta: f64x4<S>) -> f64x4<S> {
    use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI, TAU};
    let c = |x: f64| f64x4::splat(n_rho.simd, x);
    let (x, y) = (-n_rho, n_zeta);
    let (xa, ya) = (x.abs(), y.abs());
    let (big, small) = (xa.max(ya), xa.min(ya));
    // t ≥ 0.66 without forming t.
    let medium = small.simd_ge(c(0.66) * big);
    let num = medium.select(small - big, small);
    let den = medium.select(small + big, big);
    let (a, b) = (num * num, den * den);
    let b2 = b * b;
    let (b3, b4) = (b2 * b, b2 * b2);
    // P(z²) b⁴ and Q(z²) b⁵ (Cephes' atan.c coefficients).
    let p = (((c(-8.750608600031904122785e-1) * a + c(-1.615753718733365076637e1) * b) * a
        + c(-7.500855792314704667340e1) * b2)
        * a
        + c(-1.228866684490136173410e2) * b3)
        * a
        + c(-6.485021904942025371773e1) * b4;
    let q = ((((a + c(2.485846490142306297962e1) * b) * a + c(1.650270098316988542046e2) * b2)
        * a
        + c(4.328810604912902668951e2) * b3)
        * a
        + c(4.853903996359136964868e2) * b4)
        * a
        + c(1.945506571482613964425e2) * (b4 * b);
    let atan = num * (q + a * p) / (den * q);
    // π/4 in two parts (the second, 6.12e-17 / 2, is what f64 π/4 lacks).
    let octant = medium.select(c(FRAC_PI_4 + 3.061616997868383e-17), c(0.0));
    let folded = atan + octant;
    let folded = ya.simd_gt(xa).select(c(FRAC_PI_2) - folded, folded);
    // Back to the half plane y ≥ 0 (β ∈ [0, π]), then y < 0 is the other half turn.
    let half = x.simd_lt(0.0).select(c(PI) - folded, folded);
    y.simd_lt(0.0).select(c(TAU) - half, half)
}

#[cold]
fn inside_wheel(i: usize) -> Error {
    Error::Pose(format!(
        "cable {}: the platform point touches its exit pulley's wheel (no tangent point); move the platform away from the pulley",
        i + 1
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lanes::{dispatch, levels};

    /// `wrap_angle` of four lanes at every SIMD level this processor runs (and the scalar
    /// fallback), checked to agree bit for bit.
    fn wrap_at_every_level(n_rho: [f64; 4], n_zeta: [f64; 4]) -> [f64; 4] {
        #[inline(always)]
        fn run<S: Simd>(simd: S, n_rho: [f64; 4], n_zeta: [f64; 4]) -> [f64; 4] {
            let v = |x: [f64; 4]| f64x4::from_slice(simd, &x);
            lanes::to_array(wrap_angle(v(n_rho), v(n_zeta)))
        }
        let all: Vec<[f64; 4]> = levels()
            .into_iter()
            .map(|level| dispatch!(level, simd => run(simd, n_rho, n_zeta)))
            .collect();
        for other in &all[1..] {
            assert_eq!(other.map(f64::to_bits), all[0].map(f64::to_bits));
        }
        all[0]
    }

    /// `wrap_angle` against `f64::atan2` mapped to `[0, 2π)`, all round the circle: a dense sweep,
    /// the axes and diagonals exactly, and both sides of the reduction's switch at t = 0.66 in
    /// every octant.
    #[test]
    fn wrap_angle_is_atan2_in_zero_to_two_pi() {
        let reference = |n_rho: f64, n_zeta: f64| {
            let b = n_zeta.atan2(-n_rho);
            if b < 0.0 {
                b + std::f64::consts::TAU
            } else {
                b
            }
        };
        let mut angles: Vec<f64> = (0..100_000).map(|k| k as f64 * 6.283e-5).collect();
        let switch = 0.66_f64.atan();
        for octant in 0..8 {
            let base = octant as f64 * std::f64::consts::FRAC_PI_4;
            angles.extend([base, base + switch, base - switch, base + 1e-9, base - 1e-9]);
            for d in [-1e-15, 1e-15, -1e-12, 1e-12] {
                angles.extend([base + switch + d, base - switch + d]);
            }
        }
        for chunk in angles.chunks(4) {
            let mut n_rho = [1.0; 4];
            let mut n_zeta = [0.0; 4];
            for (j, phi) in chunk.iter().enumerate() {
                // β = atan2(n_ζ, −n_ρ) = φ for n = (−cos φ, sin φ).
                n_rho[j] = -phi.cos();
                n_zeta[j] = phi.sin();
            }
            let beta = wrap_at_every_level(n_rho, n_zeta);
            for j in 0..chunk.len() {
                let want = reference(n_rho[j], n_zeta[j]);
                let err = (beta[j] - want).abs();
                // Just below 2π the two may round to either side of the seam.
                let err = err.min((err - std::f64::consts::TAU).abs());
                assert!(
                    err < 1e-15,
                    "n = ({}, {}): {} vs atan2 {want}",
                    n_rho[j],
                    n_zeta[j],
                    beta[j]
                );
                assert!((0.0..=std::f64::consts::TAU).contains(&beta[j]));
            }
        }
    }

    /// Exactly on the axes and the seam: β = 0 entering, π/2 over the top, π straight down,
    /// 3π/2 under.
    #[test]
    fn wrap_angle_on_the_axes() {
        let beta = wrap_at_every_level([-1.0, 0.0, 1.0, 0.0], [0.0, 1.0, 0.0, -1.0]);
        let pi = std::f64::consts::PI;
        assert_eq!(beta, [0.0, pi / 2.0, pi, 1.5 * pi]);
    }
}
