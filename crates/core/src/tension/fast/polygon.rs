//! The r = 2 route: in null-space coordinates λ ∈ ℝ² (τ = τ_p + Nλ) the feasible set is the
//! convex polygon cut by the half-planes `g_k·λ ≥ b_k` (one per finite tension limit). It is
//! computed exactly by Sutherland–Hodgman clipping of a square |λ|∞ ≤ M, where M provably
//! contains the polygon when every limit is finite and is `BIG · scale` otherwise (a polygon
//! that reaches the square is then unbounded). Every edge carries the label of the line it lies
//! on, so the final answer is re-computed from its defining lines (the projection of the
//! origin on one line, or the intersection of two) instead of from accumulated clipping
//! arithmetic; the refined point is kept only when it still satisfies every constraint.
//! A vertex counts as inside a half-plane when `g·v − b ≥ −tol` (tol in newtons).

use super::Cons;

/// Label of the square's sides: `BOX + side`.
pub(crate) const BOX: u32 = 1 << 31;
/// Relative rounding allowance of the inside test (64 ulp).
const ROUND: f64 = 64.0 * f64::EPSILON;

/// Reusable vertex/label buffers (double-buffered for clipping).
#[derive(Clone, Debug, Default)]
pub(crate) struct Polygon {
    pub v: Vec<[f64; 2]>,
    pub lab: Vec<u32>,
    v2: Vec<[f64; 2]>,
    lab2: Vec<u32>,
    m: f64,
}

/// Outcome of the 2-D LP over the polygon.
pub(crate) enum PolyLp {
    Optimal([f64; 2]),
    Unbounded,
}

impl Polygon {
    pub(crate) fn new(n: usize) -> Self {
        let cap = 2 * n + 8;
        Self {
            v: Vec::with_capacity(cap),
            lab: Vec::with_capacity(cap),
            v2: Vec::with_capacity(cap),
            lab2: Vec::with_capacity(cap),
            m: 0.0,
        }
    }

    /// Builds the polygon; returns `false` when it is empty.
    pub(crate) fn build(&mut self, cons: &Cons, m: f64, tol: f64) -> bool {
        self.m = m;
        self.v.clear();
        self.lab.clear();
        // Counter-clockwise square; edge k starts at vertex k.
        self.v
            .extend_from_slice(&[[-m, -m], [m, -m], [m, m], [-m, m]]);
        // Edge 0 lies on λy = −m (side 2), edge 1 on λx = m (side 1), edge 2 on λy = m
        // (side 3), edge 3 on λx = −m (side 0).
        self.lab
            .extend_from_slice(&[BOX + 2, BOX + 1, BOX + 3, BOX]);
        for k in 0..cons.m {
            let g = [cons.g[2 * k], cons.g[2 * k + 1]];
            if !self.clip(cons, g, cons.b[k], tol, k as u32) {
                return false;
            }
        }
        true
    }

    fn clip(&mut self, cons: &Cons, g: [f64; 2], b: f64, tol: f64, label: u32) -> bool {
        let nv = self.v.len();
        self.v2.clear();
        self.lab2.clear();
        // Inside test with an absolute tolerance plus one proportional to the rounding error of
        // g·v − b, so that far-away vertices (large |λ|) are judged consistently.
        let slack = |p: &[f64; 2]| -> (f64, bool) {
            let a0 = g[0] * p[0];
            let a1 = g[1] * p[1];
            let d = a0 + a1 - b;
            (d, d >= -(tol + ROUND * (a0.abs() + a1.abs() + b.abs())))
        };
        if self.v.iter().all(|p| slack(p).1) {
            return true;
        }
        let mut cur = self.v[nv - 1];
        let (mut dc, mut cin) = slack(&cur);
        let mut lc = self.lab[nv - 1];
        for k in 0..nv {
            let nxt = self.v[k];
            let (dn, nin) = slack(&nxt);
            if cin {
                self.v2.push(cur);
                self.lab2.push(lc);
                if !nin {
                    let p = self.cut(cons, cur, nxt, dc, dn, lc, label);
                    self.v2.push(p);
                    self.lab2.push(label);
                }
            } else if nin {
                let p = self.cut(cons, cur, nxt, dc, dn, lc, label);
                self.v2.push(p);
                self.lab2.push(lc);
            }
            cur = nxt;
            dc = dn;
            cin = nin;
            lc = self.lab[k];
        }
        // The loop pushed the points of the edges (v[nv-1]→v[0]), (v[0]→v[1]), … in order,
        // each with the label of the edge that starts at it, so the cyclic order is right.
        std::mem::swap(&mut self.v, &mut self.v2);
        std::mem::swap(&mut self.lab, &mut self.lab2);
        !self.v.is_empty()
    }

    /// Crossing of edge (a→b, on line `le`) with clip line `lc`: the exact intersection of the
    /// two lines when well conditioned and on the segment, otherwise linear interpolation.
    #[allow(clippy::too_many_arguments)]
    fn cut(
        &self,
        cons: &Cons,
        a: [f64; 2],
        b: [f64; 2],
        da: f64,
        db: f64,
        le: u32,
        lc: u32,
    ) -> [f64; 2] {
        let p = lerp(a, b, da, db);
        if let Some(q) = self.intersect(cons, le, lc) {
            let len = (b[0] - a[0]).abs() + (b[1] - a[1]).abs();
            if (q[0] - p[0]).abs() + (q[1] - p[1]).abs() <= 1e-6 * len {
                return q;
            }
        }
        p
    }

    fn line(&self, cons: &Cons, l: u32) -> ([f64; 2], f64) {
        if l >= BOX {
            let m = self.m;
            match l - BOX {
                0 => ([1.0, 0.0], -m),
                1 => ([-1.0, 0.0], -m),
                2 => ([0.0, 1.0], -m),
                _ => ([0.0, -1.0], -m),
            }
        } else {
            let k = l as usize;
            ([cons.g[2 * k], cons.g[2 * k + 1]], cons.b[k])
        }
    }

    fn intersect(&self, cons: &Cons, l1: u32, l2: u32) -> Option<[f64; 2]> {
        let (g1, b1) = self.line(cons, l1);
        let (g2, b2) = self.line(cons, l2);
        let det = g1[0] * g2[1] - g1[1] * g2[0];
        // |det| > 1e-12 |g1| |g2|, squared (no square roots; the rows are at most unit length,
        // far from overflow). `!(a > b)` also rejects NaN.
        let scale2 = (g1[0] * g1[0] + g1[1] * g1[1]) * (g2[0] * g2[0] + g2[1] * g2[1]);
        if !(det * det > 1e-24 * scale2) {
            return None;
        }
        Some([
            (b1 * g2[1] - b2 * g1[1]) / det,
            (g1[0] * b2 - g2[0] * b1) / det,
        ])
    }

    fn refine_vertex(&self, cons: &Cons, k: usize, tol: f64) -> [f64; 2] {
        let nv = self.v.len();
        let prev = self.lab[(k + nv - 1) % nv];
        let here = self.lab[k];
        if prev != here {
            if let Some(p) = self.intersect(cons, prev, here) {
                if cons.max_violation(&p) <= tol {
                    return p;
                }
            }
        }
        self.v[k]
    }

    /// True when an edge of the polygon lies on the bounding square.
    pub(crate) fn touches_box(&self) -> bool {
        self.lab.iter().any(|&l| l >= BOX)
    }

    /// Point of the (non-empty) polygon closest to the origin, and whether it lies on the
    /// bounding square (then the square was too small).
    pub(crate) fn closest_to_origin(&self, cons: &Cons, tol: f64) -> ([f64; 2], bool) {
        let nv = self.v.len();
        let mut best = f64::INFINITY;
        let mut arg = (0usize, 0.0f64);
        for k in 0..nv {
            let a = self.v[k];
            let b = self.v[(k + 1) % nv];
            let e = [b[0] - a[0], b[1] - a[1]];
            let ee = e[0] * e[0] + e[1] * e[1];
            let t = if ee > 0.0 {
                (-(a[0] * e[0] + a[1] * e[1]) / ee).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let p = [a[0] + t * e[0], a[1] + t * e[1]];
            let d = p[0] * p[0] + p[1] * p[1];
            if d < best {
                best = d;
                arg = (k, t);
            }
        }
        let (k, t) = arg;
        let a = self.v[k];
        let b = self.v[(k + 1) % nv];
        let raw = [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])];
        let l = self.lab[k];
        let on_box = if t <= 0.0 {
            l >= BOX || self.lab[(k + nv - 1) % nv] >= BOX
        } else if t >= 1.0 {
            l >= BOX || self.lab[(k + 1) % nv] >= BOX
        } else {
            l >= BOX
        };
        let cand = if t <= 0.0 {
            self.refine_vertex(cons, k, tol)
        } else if t >= 1.0 {
            self.refine_vertex(cons, (k + 1) % nv, tol)
        } else if l < BOX {
            let (g, bb) = self.line(cons, l);
            let gg = g[0] * g[0] + g[1] * g[1];
            let p = [bb * g[0] / gg, bb * g[1] / gg];
            if cons.max_violation(&p) <= tol {
                p
            } else {
                raw
            }
        } else {
            raw
        };
        let nc = cand[0] * cand[0] + cand[1] * cand[1];
        if nc <= best * (1.0 + 1e-12) + 1e-300 {
            (cand, on_box)
        } else {
            (raw, on_box)
        }
    }

    /// Vertex minimising c·λ; `Unbounded` when it lies on the bounding square (the square
    /// was too small, or the LP is unbounded).
    pub(crate) fn lp(&self, cons: &Cons, c: [f64; 2], tol: f64) -> PolyLp {
        let nv = self.v.len();
        let mut best = f64::INFINITY;
        let mut kb = 0;
        for (k, p) in self.v.iter().enumerate() {
            let f = c[0] * p[0] + c[1] * p[1];
            if f < best {
                best = f;
                kb = k;
            }
        }
        let prev = self.lab[(kb + nv - 1) % nv];
        if self.lab[kb] >= BOX || prev >= BOX {
            return PolyLp::Unbounded;
        }
        let p = self.refine_vertex(cons, kb, tol);
        // Keep the refinement only when it is at least as good (up to rounding).
        let f = c[0] * p[0] + c[1] * p[1];
        let scale = 1.0 + self.m * (c[0].abs() + c[1].abs());
        if f <= best + 1e-13 * scale {
            PolyLp::Optimal(p)
        } else {
            PolyLp::Optimal(self.v[kb])
        }
    }

    /// Area centroid; the midpoint of the two farthest vertices when the area vanishes.
    pub(crate) fn centroid(&self) -> [f64; 2] {
        let nv = self.v.len();
        let o = self.v[0];
        let mut a2 = 0.0;
        let mut cx = 0.0;
        let mut cy = 0.0;
        let mut diam2: f64 = 0.0;
        for k in 0..nv {
            let p = [self.v[k][0] - o[0], self.v[k][1] - o[1]];
            let q = [
                self.v[(k + 1) % nv][0] - o[0],
                self.v[(k + 1) % nv][1] - o[1],
            ];
            let cr = p[0] * q[1] - q[0] * p[1];
            a2 += cr;
            cx += (p[0] + q[0]) * cr;
            cy += (p[1] + q[1]) * cr;
            diam2 = diam2.max(p[0] * p[0] + p[1] * p[1]);
        }
        if a2.abs() > 1e-12 * diam2 && a2 != 0.0 {
            return [o[0] + cx / (3.0 * a2), o[1] + cy / (3.0 * a2)];
        }
        let mut best = -1.0;
        let mut pair = (0, 0);
        for i in 0..nv {
            for j in i + 1..nv {
                let d =
                    (self.v[i][0] - self.v[j][0]).powi(2) + (self.v[i][1] - self.v[j][1]).powi(2);
                if d > best {
                    best = d;
                    pair = (i, j);
                }
            }
        }
        let (i, j) = pair;
        [
            0.5 * (self.v[i][0] + self.v[j][0]),
            0.5 * (self.v[i][1] + self.v[j][1]),
        ]
    }
}

#[inline]
fn lerp(a: [f64; 2], b: [f64; 2], da: f64, db: f64) -> [f64; 2] {
    let den = da - db;
    let t = if den != 0.0 {
        (da / den).clamp(0.0, 1.0)
    } else {
        0.0
    };
    [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])]
}
