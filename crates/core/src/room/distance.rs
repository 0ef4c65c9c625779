//! Exact distances between segments and boxes, the primitives of the collision checks.
//!
//! [`segment_box`]: the signed distance between a segment and a box (in the box's frame). Outside,
//! the squared distance along the segment is a convex piecewise quadratic in the segment's
//! parameter, whose pieces change where a coordinate crosses a face plane: the minimum is found
//! piece by piece in closed form (at most seven pieces). Inside, the box's signed distance
//! `max_k(|x_k| − h_k)` is convex and piecewise linear along the segment: its minimum lies at an
//! end, where a coordinate crosses zero, or where two of the terms meet, and those candidates are
//! evaluated. [`box_box`]: two boxes are apart by the least distance from an edge of one to the
//! other (closest points of convex polyhedra lie on an edge of one of them); overlapping, the
//! penetration depth
//! along the separating-axis theorem's fifteen axes, negative. Segment to segment is `workspace::interference`'s.

use nalgebra::{UnitQuaternion, Vector3};

pub use crate::workspace::interference::segment_distance as segment_segment;

/// Signed distance from the point `p` to the box `|x_k| ≤ h_k` (negative inside).
pub fn point_box(p: &Vector3<f64>, h: &Vector3<f64>) -> f64 {
    let q = p.abs() - h;
    let outside = q.map(|v| v.max(0.0)).norm();
    outside + q.max().min(0.0)
}

/// Whether the segment `p0p1` meets the box `|x_k| ≤ h_k` (both in the box's frame): the
/// parameter interval `[0, 1]` clipped by each pair of face planes (Liang–Barsky).
pub fn slab_hit(p0: &Vector3<f64>, p1: &Vector3<f64>, h: &Vector3<f64>) -> bool {
    let d = p1 - p0;
    let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
    for k in 0..3 {
        if d[k] == 0.0 {
            if p0[k].abs() > h[k] {
                return false;
            }
            continue;
        }
        let (ta, tb) = ((-h[k] - p0[k]) / d[k], (h[k] - p0[k]) / d[k]);
        t0 = t0.max(ta.min(tb));
        t1 = t1.min(ta.max(tb));
        if t0 > t1 {
            return false;
        }
    }
    true
}

/// Signed distance between the segment `p0p1` and the box `|x_k| ≤ h_k`, both in the box's frame:
/// the least distance when apart, minus the greatest depth of a segment point when it enters.
pub fn segment_box(p0: &Vector3<f64>, p1: &Vector3<f64>, h: &Vector3<f64>) -> f64 {
    let d = p1 - p0;
    // Where each coordinate crosses a face plane: the pieces of the outside distance.
    let mut ts = [0.0; 8];
    let mut n = 0;
    for k in 0..3 {
        if d[k] != 0.0 {
            for plane in [-h[k], h[k]] {
                let t = (plane - p0[k]) / d[k];
                if t > 0.0 && t < 1.0 {
                    ts[n] = t;
                    n += 1;
                }
            }
        }
    }
    ts[n] = 0.0;
    ts[n + 1] = 1.0;
    let ts = &mut ts[..n + 2];
    ts.sort_unstable_by(f64::total_cmp);
    let mut best = f64::INFINITY;
    for w in ts.windows(2) {
        let (a, b) = (w[0], w[1]);
        let m = 0.5 * (a + b);
        // On this piece, coordinate k contributes (c + d_k t)² with c = p0_k ∓ h_k, or nothing.
        let (mut qa, mut qb, mut qc) = (0.0, 0.0, 0.0);
        for k in 0..3 {
            let x = p0[k] + d[k] * m;
            let c = if x > h[k] {
                p0[k] - h[k]
            } else if x < -h[k] {
                p0[k] + h[k]
            } else {
                continue;
            };
            qa += d[k] * d[k];
            qb += 2.0 * d[k] * c;
            qc += c * c;
        }
        let t = if qa > 0.0 {
            (-qb / (2.0 * qa)).clamp(a, b)
        } else {
            a
        };
        best = best.min((qa * t + qb) * t + qc);
    }
    let outside = best.max(0.0).sqrt();
    if outside > 0.0 {
        return outside;
    }
    // The segment enters the box: the least of the (convex, piecewise linear) signed distance.
    let at = |t: f64| point_box(&(p0 + d * t), h);
    let mut depth = at(0.0).min(at(1.0));
    for k in 0..3 {
        if d[k] != 0.0 {
            let t = -p0[k] / d[k];
            if (0.0..=1.0).contains(&t) {
                depth = depth.min(at(t));
            }
        }
        for j in (k + 1)..3 {
            // |p_k(t)| − h_k = |p_j(t)| − h_j for each choice of signs.
            for (sk, sj) in [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)] {
                let slope = sk * d[k] - sj * d[j];
                if slope != 0.0 {
                    let t = (h[k] - h[j] - sk * p0[k] + sj * p0[j]) / slope;
                    if (0.0..=1.0).contains(&t) {
                        depth = depth.min(at(t));
                    }
                }
            }
        }
    }
    depth.min(0.0)
}

/// A box in the world: centre, half edge lengths, orientation (`world_from_box`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cuboid {
    /// Centre, m.
    pub center: Vector3<f64>,
    /// Half edge lengths, m.
    pub half: Vector3<f64>,
    /// Orientation.
    pub rotation: UnitQuaternion<f64>,
}

impl Cuboid {
    /// A world point in the box's frame.
    pub fn to_local(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.rotation.inverse_transform_vector(&(p - self.center))
    }

    /// Signed distance from the world segment `p0p1` to this box.
    pub fn segment_distance(&self, p0: &Vector3<f64>, p1: &Vector3<f64>) -> f64 {
        segment_box(&self.to_local(p0), &self.to_local(p1), &self.half)
    }

    /// Whether the world segment `p0p1` misses this box grown by `margin` on every side (a slab
    /// test): the grown box holds every point within `margin`, so a miss is farther than that.
    pub fn misses_grown(&self, p0: &Vector3<f64>, p1: &Vector3<f64>, margin: f64) -> bool {
        let h = self.half + Vector3::repeat(margin);
        !slab_hit(&self.to_local(p0), &self.to_local(p1), &h)
    }

    /// The distance of the world segment `p0p1` to this box where it is below `margin`: the
    /// slab test ([`Self::misses_grown`]) first, the exact distance only where it hits.
    pub fn segment_distance_below(
        &self,
        p0: &Vector3<f64>,
        p1: &Vector3<f64>,
        margin: f64,
    ) -> Option<f64> {
        let (a, b) = (self.to_local(p0), self.to_local(p1));
        if !slab_hit(&a, &b, &(self.half + Vector3::repeat(margin))) {
            return None;
        }
        let d = segment_box(&a, &b, &self.half);
        (d < margin).then_some(d)
    }

    /// The eight corners, world (corner `k` has the signs of bits 0, 1, 2 of `k`).
    pub fn corners(&self) -> [Vector3<f64>; 8] {
        std::array::from_fn(|k| {
            let s = Vector3::new(
                if k & 1 == 0 { -1.0 } else { 1.0 },
                if k & 2 == 0 { -1.0 } else { 1.0 },
                if k & 4 == 0 { -1.0 } else { 1.0 },
            );
            self.center + self.rotation * self.half.component_mul(&s)
        })
    }

    /// The twelve edges, world.
    pub fn edges(&self) -> [(Vector3<f64>, Vector3<f64>); 12] {
        let corners = self.corners();
        let corner = |k: usize| corners[k];
        let mut out = [(Vector3::zeros(), Vector3::zeros()); 12];
        let mut n = 0;
        for k in 0..8 {
            for bit in [1, 2, 4] {
                if k & bit == 0 {
                    out[n] = (corner(k), corner(k | bit));
                    n += 1;
                }
            }
        }
        out
    }

    /// Whether a face axis of either box separates the two by more than `margin` (then their
    /// distance is more than `margin`: the gap between the projections on a unit axis bounds
    /// it); a quick test before [`box_box`], not an exact one (an edge-pair axis may separate
    /// boxes that no face axis does).
    pub fn apart_beyond(&self, other: &Cuboid, margin: f64) -> bool {
        let (ra, rb) = (
            self.rotation.to_rotation_matrix(),
            other.rotation.to_rotation_matrix(),
        );
        let (ma, mb) = (ra.matrix(), rb.matrix());
        let c = other.center - self.center;
        // On an axis n: the half-widths Σ h_k |n · e_k| of each box, and the centres' gap.
        let radius = |m: &nalgebra::Matrix3<f64>, h: &Vector3<f64>, n: &Vector3<f64>| {
            (0..3)
                .map(|k| h[k] * n.dot(&m.column(k)).abs())
                .sum::<f64>()
        };
        (0..3).any(|k| {
            let n: Vector3<f64> = ma.column(k).into();
            c.dot(&n).abs() > self.half[k] + radius(mb, &other.half, &n) + margin
        }) || (0..3).any(|k| {
            let n: Vector3<f64> = mb.column(k).into();
            c.dot(&n).abs() > other.half[k] + radius(ma, &self.half, &n) + margin
        })
    }

    /// Radius of the sphere about the centre that holds the box.
    pub fn radius(&self) -> f64 {
        self.half.norm()
    }
}

/// Signed distance between two boxes: the least distance when apart (closest points of convex
/// polyhedra lie on an edge of one of them, so the edges decide); overlapping, minus the
/// penetration depth, the least overlap over the separating-axis theorem's fifteen axes (the
/// shortest move that pulls them apart).
pub fn box_box(a: &Cuboid, b: &Cuboid) -> f64 {
    let mut best = f64::INFINITY;
    for (x, y) in [(a, b), (b, a)] {
        for (p0, p1) in x.edges() {
            best = best.min(y.segment_distance(&p0, &p1));
        }
    }
    if best > 0.0 {
        return best;
    }
    let (ra, rb) = (
        a.rotation.to_rotation_matrix(),
        b.rotation.to_rotation_matrix(),
    );
    let axes_a: [Vector3<f64>; 3] = [ra * Vector3::x(), ra * Vector3::y(), ra * Vector3::z()];
    let axes_b: [Vector3<f64>; 3] = [rb * Vector3::x(), rb * Vector3::y(), rb * Vector3::z()];
    let t = b.center - a.center;
    let mut depth = f64::INFINITY;
    let mut try_axis = |l: Vector3<f64>| {
        let n = l.norm();
        if n < 1e-9 {
            return;
        }
        let l = l / n;
        let r = |axes: &[Vector3<f64>; 3], h: &Vector3<f64>| {
            (0..3).map(|k| h[k] * axes[k].dot(&l).abs()).sum::<f64>()
        };
        depth = depth.min(r(&axes_a, &a.half) + r(&axes_b, &b.half) - t.dot(&l).abs());
    };
    for k in 0..3 {
        try_axis(axes_a[k]);
        try_axis(axes_b[k]);
        for b_axis in &axes_b {
            try_axis(axes_a[k].cross(b_axis));
        }
    }
    -depth.max(0.0)
}
