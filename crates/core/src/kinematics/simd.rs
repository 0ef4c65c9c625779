//! The SIMD packing that inverse kinematics shares between the point model ([`super::PackedCables`])
//! and the pulley path ([`super::pulley::PackedPulleyCables`]): four cables' coordinates per
//! vector (structure of arrays), a group's results as lanes, and the stores back into a
//! [`super::CableState`].

use nalgebra::Vector3;

use super::CableState;
use crate::lanes::{self, f64x4, Simd};

/// Cables per group: the lanes of one `f64x4`.
pub(crate) const LANES: usize = 4;

/// Coordinates `[axis][lane]` of up to four points, unused lanes repeating lane 0.
pub(crate) fn pack_points(points: &[Vector3<f64>]) -> [[f64; LANES]; 3] {
    let mut out = [[0.0; LANES]; 3];
    for j in 0..LANES {
        let p = &points[if j < points.len() { j } else { 0 }];
        for a in 0..3 {
            out[a][j] = p[a];
        }
    }
    out
}

/// What goes on with each group's lanes in [`PackedCables::ik_simd`]; an implementation marks
/// `visit` `#[inline(always)]`, so that the lanes stay in registers.
pub(crate) trait VisitGroup<S: Simd> {
    /// Called once per group, right after its results are stored.
    fn visit(&mut self, group: &GroupLanes<S>);
}

/// Nothing goes on.
impl<S: Simd> VisitGroup<S> for () {
    #[inline(always)]
    fn visit(&mut self, _: &GroupLanes<S>) {}
}

/// One group's inverse kinematics as lanes (see [`PackedCables::ik_simd`]): cables
/// `first..first + len`, lane `j` cable `first + j`; lanes from `len` on repeat lane 0.
#[derive(Debug, Clone, Copy)]
pub(crate) struct GroupLanes<S: Simd> {
    /// The group's first cable (0-based).
    pub first: usize,
    /// Cables in the group, 1 ..= 4.
    pub len: usize,
    /// Lengths (the wound lengths with pulleys), m.
    pub lengths: f64x4<S>,
    /// The group's rows of `J_inv`, column by column: `l̂` x, y, z, then `R s × l̂` x, y, z.
    pub columns: [f64x4<S>; 6],
}

/// Writes one group's results for cables `first..first + k` into `state`: the lengths, the six
/// columns of `J_inv` (column `c` holds component `c` of every cable, so each is one 4-wide
/// store) and the platform points. A full group leaves as constant-length copies (plain vector
/// stores): a copy of run-time length `k` calls `memcpy`, which costs more than the arithmetic.
#[inline(always)]
pub(crate) fn store_group<S: Simd>(
    state: &mut CableState,
    first: usize,
    k: usize,
    lengths: f64x4<S>,
    columns: [f64x4<S>; 6],
    platform_points: [f64x4<S>; 3],
) {
    let n = state.lengths.len();
    let jac = state.jacobian.as_mut_slice();
    for (c, v) in columns.iter().enumerate() {
        lanes::store_lanes(&mut jac[c * n + first..c * n + first + k], *v);
    }
    lanes::store_lanes(&mut state.lengths[first..first + k], lengths);
    store_points(
        &mut state.platform_points_world[first..first + k],
        platform_points,
    );
}

/// Writes lanes `0..points.len()` (at most 4) of the coordinates `xyz` into `points`.
#[inline(always)]
pub(crate) fn store_points<S: Simd>(points: &mut [Vector3<f64>], xyz: [f64x4<S>; 3]) {
    let [x, y, z] = xyz;
    let (x, y, z) = (lanes::to_array(x), lanes::to_array(y), lanes::to_array(z));
    for (j, point) in points.iter_mut().enumerate() {
        *point = Vector3::new(x[j], y[j], z[j]);
    }
}
