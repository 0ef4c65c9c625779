//! Triangle-mesh obstacles: a machine or a rack as its CAD export (STL, binary or ASCII, or OBJ),
//! placed in the world, with a bounding-volume tree for the distance queries of the checks.
//!
//! **Loading.** The file is read bounded (`input_file`: a regular file, at most 64 MiB) and its
//! triangle count checked before it is parsed (a binary STL must be exactly `84 + 50 n` bytes),
//! at most [`MAX_TRIANGLES`]; `stl_io` and `tobj` parse it. Each vertex `v` goes to the world as
//! `position + R (scale v)` (R from roll, pitch, yaw); degenerate triangles (zero area) are left
//! out and a mesh without any, or with a coordinate that is not finite, is refused.
//!
//! **The tree.** A binary tree of axis-aligned boxes over the triangles, split at the median of
//! the triangles' centroids along the longest axis, at most four triangles a leaf. A query
//! ([`TriMesh::nearest`]) walks it with a bound: a node whose box is farther from the query's box
//! than the best distance so far (or than the caller's bound) is skipped, so a far obstacle costs
//! one box test and a near one a few leaves.
//!
//! **Distances.** A segment to a triangle: zero when it crosses it, else the least of its ends to
//! the triangle and of it to the triangle's three edges. A box to a triangle: when they overlap
//! by the separating-axis test (the box's three axes, the triangle's normal and the nine cross
//! products), minus the least overlap; apart, the least of the box's twelve edges to the
//! triangle and the triangle's three edges to the box (closest points of convex polytopes lie on
//! an edge of one of them). **Inside** is known only for a closed mesh (every edge shared by two
//! triangles): a point is inside when a ray from it crosses the surface an odd number of times. A
//! cable that crosses the surface is at least 1 µm inside, one with an end inside that end's
//! depth; a body part wholly inside a closed mesh is minus its distance to the surface.

use std::path::{Path, PathBuf};

use nalgebra::{UnitQuaternion, Vector3};

use super::distance::{segment_box, segment_segment, Cuboid};
use crate::error::{Error, Result};

/// The most triangles a mesh obstacle may have (decimate a larger CAD export first).
pub const MAX_TRIANGLES: usize = 500_000;

/// Triangles per leaf of the tree.
const LEAF: usize = 4;

type Tri = [Vector3<f64>; 3];

/// One node of the tree: its box, and either two children (`count == 0`: `first` and
/// `first + 1`) or the triangles `first .. first + count`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Node {
    lo: Vector3<f64>,
    hi: Vector3<f64>,
    first: u32,
    count: u32,
}

/// Where a mesh obstacle came from: the file and its placement (written back to task files).
#[derive(Debug, Clone, PartialEq)]
pub struct MeshSource {
    /// The file, as resolved.
    pub path: PathBuf,
    /// Where the mesh's origin goes, m, world.
    pub position: [f64; 3],
    /// Roll, pitch, yaw, degrees.
    pub rpy: [f64; 3],
    /// Scale from the file's units to metres.
    pub scale: f64,
}

/// A triangle mesh in the world with its tree.
#[derive(Debug, Clone, PartialEq)]
pub struct TriMesh {
    tris: Vec<Tri>,
    nodes: Vec<Node>,
    closed: bool,
    /// Where it came from.
    pub source: MeshSource,
}

/// Euclidean distance between two axis-aligned boxes (0 when they meet).
fn box_gap(
    a_lo: &Vector3<f64>,
    a_hi: &Vector3<f64>,
    b_lo: &Vector3<f64>,
    b_hi: &Vector3<f64>,
) -> f64 {
    let mut s = 0.0;
    for k in 0..3 {
        let g = (a_lo[k] - b_hi[k]).max(b_lo[k] - a_hi[k]).max(0.0);
        s += g * g;
    }
    s.sqrt()
}

fn bounds_of(tris: &[Tri]) -> (Vector3<f64>, Vector3<f64>) {
    let mut lo = Vector3::repeat(f64::INFINITY);
    let mut hi = Vector3::repeat(f64::NEG_INFINITY);
    for t in tris {
        for v in t {
            lo = lo.inf(v);
            hi = hi.sup(v);
        }
    }
    (lo, hi)
}

/// Builds node `at` of the tree over `tris[start..end]` (reordering them) and its subtree.
fn build(tris: &mut [Tri], nodes: &mut Vec<Node>, start: usize, end: usize, at: usize) {
    let (lo, hi) = bounds_of(&tris[start..end]);
    if end - start <= LEAF {
        nodes[at] = Node {
            lo,
            hi,
            first: start as u32,
            count: (end - start) as u32,
        };
        return;
    }
    let centroid = |t: &Tri| (t[0] + t[1] + t[2]) / 3.0;
    let (mut clo, mut chi) = (
        Vector3::repeat(f64::INFINITY),
        Vector3::repeat(f64::NEG_INFINITY),
    );
    for t in &tris[start..end] {
        let c = centroid(t);
        clo = clo.inf(&c);
        chi = chi.sup(&c);
    }
    let axis = (chi - clo).imax();
    let mid = (start + end) / 2;
    tris[start..end].select_nth_unstable_by(mid - start, |a, b| {
        centroid(a)[axis].total_cmp(&centroid(b)[axis])
    });
    let first = nodes.len();
    nodes.push(Node {
        lo,
        hi,
        first: 0,
        count: 0,
    });
    nodes.push(Node {
        lo,
        hi,
        first: 0,
        count: 0,
    });
    nodes[at] = Node {
        lo,
        hi,
        first: first as u32,
        count: 0,
    };
    build(tris, nodes, start, mid, first);
    build(tris, nodes, mid, end, first + 1);
}

/// The closest point of triangle `abc` to `p` (Ericson, Real-Time Collision Detection §5.1.5).
fn closest_on_triangle(p: &Vector3<f64>, t: &Tri) -> Vector3<f64> {
    let [a, b, c] = t;
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(&ap), ac.dot(&ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return *a;
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(&bp), ac.dot(&bp));
    if d3 >= 0.0 && d4 <= d3 {
        return *b;
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return a + ab * (d1 / (d1 - d3));
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(&cp), ac.dot(&cp));
    if d6 >= 0.0 && d5 <= d6 {
        return *c;
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return a + ac * (d2 / (d2 - d6));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    }
    let denom = 1.0 / (va + vb + vc);
    a + ab * (vb * denom) + ac * (vc * denom)
}

/// The parameter `t` where the line `p + t d` crosses triangle `abc` (Möller and Trumbore 1997),
/// if it does.
fn crossing(p: &Vector3<f64>, d: &Vector3<f64>, t: &Tri) -> Option<f64> {
    let [a, b, c] = t;
    let (e1, e2) = (b - a, c - a);
    let h = d.cross(&e2);
    let det = e1.dot(&h);
    if det.abs() < 1e-300 {
        return None;
    }
    let f = 1.0 / det;
    let s = p - a;
    let u = f * s.dot(&h);
    if !(0.0..=1.0).contains(&u) {
        return None;
    }
    let q = s.cross(&e1);
    let v = f * d.dot(&q);
    if v < 0.0 || u + v > 1.0 {
        return None;
    }
    Some(f * e2.dot(&q))
}

/// Distance between the segment `pq` and triangle `t` (0 when the segment crosses it).
pub fn segment_triangle(p: &Vector3<f64>, q: &Vector3<f64>, t: &Tri) -> f64 {
    if crossing(p, &(q - p), t).is_some_and(|s| (0.0..=1.0).contains(&s)) {
        return 0.0;
    }
    let mut best = (p - closest_on_triangle(p, t))
        .norm()
        .min((q - closest_on_triangle(q, t)).norm());
    for k in 0..3 {
        best = best.min(segment_segment(p, q, &t[k], &t[(k + 1) % 3]));
    }
    best
}

/// Distance between box `b` and triangle `t`: 0 when they meet (no separating axis among the
/// box's three, the triangle's normal and their nine cross products), else the least distance.
pub fn box_triangle(b: &Cuboid, t: &Tri) -> f64 {
    let r = b.rotation.to_rotation_matrix();
    let axes = [r * Vector3::x(), r * Vector3::y(), r * Vector3::z()];
    let edges = [t[1] - t[0], t[2] - t[1], t[0] - t[2]];
    let mut depth = f64::INFINITY;
    let mut test = |l: Vector3<f64>| {
        let n = l.norm();
        if n < 1e-12 {
            return;
        }
        let l = l / n;
        let c = b.center.dot(&l);
        let rb: f64 = (0..3).map(|k| b.half[k] * axes[k].dot(&l).abs()).sum();
        let (mut tmin, mut tmax) = (f64::INFINITY, f64::NEG_INFINITY);
        for v in t {
            let x = v.dot(&l);
            tmin = tmin.min(x);
            tmax = tmax.max(x);
        }
        depth = depth.min((c + rb).min(tmax) - (c - rb).max(tmin));
    };
    for a in &axes {
        test(*a);
    }
    test(edges[0].cross(&edges[1]));
    for a in &axes {
        for e in &edges {
            test(a.cross(e));
        }
    }
    if depth >= 0.0 {
        return 0.0;
    }
    let mut best = f64::INFINITY;
    for (p0, p1) in b.edges() {
        best = best.min(segment_triangle(&p0, &p1, t));
    }
    for k in 0..3 {
        best = best.min(b.segment_distance(&t[k], &t[(k + 1) % 3]));
    }
    best.max(0.0)
}

impl TriMesh {
    /// A mesh from world triangles (degenerate ones left out); `source` says where it came from.
    pub fn new(triangles: Vec<Tri>, source: MeshSource) -> Result<Self> {
        let name = source.path.display().to_string();
        if triangles.len() > MAX_TRIANGLES {
            return Err(Error::Invalid(format!(
                "mesh '{name}' has {} triangles, more than the {MAX_TRIANGLES} an obstacle may have; decimate it (or use boxes)",
                triangles.len()
            )));
        }
        if triangles
            .iter()
            .flatten()
            .any(|v| !v.iter().all(|x| x.is_finite()))
        {
            return Err(Error::Invalid(format!(
                "mesh '{name}' has a vertex coordinate that is not a finite number"
            )));
        }
        let mut tris: Vec<Tri> = triangles
            .into_iter()
            .filter(|t| (t[1] - t[0]).cross(&(t[2] - t[0])).norm() > 1e-18)
            .collect();
        if tris.is_empty() {
            return Err(Error::Invalid(format!(
                "mesh '{name}' has no triangle (or only degenerate ones)"
            )));
        }
        let closed = is_closed(&tris);
        let mut nodes = vec![Node {
            lo: Vector3::zeros(),
            hi: Vector3::zeros(),
            first: 0,
            count: 0,
        }];
        let n = tris.len();
        build(&mut tris, &mut nodes, 0, n, 0);
        Ok(Self {
            tris,
            nodes,
            closed,
            source,
        })
    }

    /// Reads an STL (binary or ASCII) or OBJ file and places it: vertex `v` goes to
    /// `position + R(rpy) (scale v)`.
    pub fn read(path: &Path, position: [f64; 3], rpy_deg: [f64; 3], scale: f64) -> Result<Self> {
        let name = path.display().to_string();
        let bytes = crate::input_file::read_bytes(path, "mesh file")?;
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        let local = match ext.as_deref() {
            Some("stl") => read_stl(&bytes, &name)?,
            Some("obj") => read_obj(&bytes, &name)?,
            _ => {
                return Err(Error::Invalid(format!(
                    "mesh '{name}': give an .stl or .obj file"
                )))
            }
        };
        let [r, p, y] = rpy_deg.map(f64::to_radians);
        let rot = UnitQuaternion::from_euler_angles(r, p, y);
        let at = Vector3::from(position);
        let world = local
            .into_iter()
            .map(|t| t.map(|v| at + rot * (v * scale)))
            .collect();
        Self::new(
            world,
            MeshSource {
                path: path.to_path_buf(),
                position,
                rpy: rpy_deg,
                scale,
            },
        )
    }

    /// The triangles, world.
    pub fn triangles(&self) -> &[Tri] {
        &self.tris
    }

    /// Whether every edge is shared by exactly two triangles (inside is then defined).
    pub fn is_closed(&self) -> bool {
        self.closed
    }

    /// The world axis-aligned bounds.
    pub fn bounds(&self) -> (Vector3<f64>, Vector3<f64>) {
        (self.nodes[0].lo, self.nodes[0].hi)
    }

    /// The least `exact(triangle, best)` over the triangles, or `bound` when none is closer;
    /// `lower` of a node's box `(lo, hi)` must not exceed `exact` of any triangle in it (the
    /// query's distance to the box, or the gap between the query's box and it); `exact` may
    /// answer any value ≥ `best` (the least so far) for a triangle it can tell is no nearer.
    pub fn nearest(
        &self,
        lower: impl Fn(&Vector3<f64>, &Vector3<f64>) -> f64,
        bound: f64,
        exact: impl Fn(&Tri, f64) -> f64,
    ) -> f64 {
        let mut best = bound;
        let mut stack = [0u32; 64];
        let mut top = 1;
        while top > 0 {
            top -= 1;
            let node = &self.nodes[stack[top] as usize];
            if lower(&node.lo, &node.hi) >= best {
                continue;
            }
            if node.count > 0 {
                let (a, b) = (node.first as usize, (node.first + node.count) as usize);
                for t in &self.tris[a..b] {
                    best = best.min(exact(t, best));
                }
            } else if top + 2 <= stack.len() {
                // The nearer child on top, so that it is searched first and tightens the bound.
                let (l, r) = (node.first, node.first + 1);
                let gap = |i: u32| {
                    let n = &self.nodes[i as usize];
                    lower(&n.lo, &n.hi)
                };
                let (near, far) = if gap(l) <= gap(r) { (l, r) } else { (r, l) };
                stack[top] = far;
                stack[top + 1] = near;
                top += 2;
            }
        }
        best
    }

    /// Whether `p` is inside (a closed mesh only; an open one has no inside): a ray from `p`
    /// crosses the surface an odd number of times.
    pub fn contains(&self, p: &Vector3<f64>) -> bool {
        let (lo, hi) = self.bounds();
        if !self.closed || (0..3).any(|k| p[k] < lo[k] || p[k] > hi[k]) {
            return false;
        }
        // A direction unlikely to graze an edge of a CAD mesh's axis-aligned faces.
        let d = Vector3::new(0.577_350_1, 0.577_350_4, 0.577_349_9);
        let inv = d.map(|x| 1.0 / x);
        let mut hits = 0usize;
        let mut stack = [0u32; 64];
        let mut top = 1;
        while top > 0 {
            top -= 1;
            let node = &self.nodes[stack[top] as usize];
            // Slab test of the ray p + t d, t ≥ 0.
            let (mut t0, mut t1) = (0.0f64, f64::INFINITY);
            for k in 0..3 {
                let (a, b) = ((node.lo[k] - p[k]) * inv[k], (node.hi[k] - p[k]) * inv[k]);
                t0 = t0.max(a.min(b));
                t1 = t1.min(a.max(b));
            }
            if t0 > t1 {
                continue;
            }
            if node.count > 0 {
                let (a, b) = (node.first as usize, (node.first + node.count) as usize);
                hits += self.tris[a..b]
                    .iter()
                    .filter(|t| crossing(p, &d, t).is_some_and(|s| s > 0.0))
                    .count();
            } else if top + 2 <= stack.len() {
                stack[top] = node.first;
                stack[top + 1] = node.first + 1;
                top += 2;
            }
        }
        hits % 2 == 1
    }

    /// Signed distance from the segment `pq` to the surface, looking no farther than `bound`
    /// (returns `bound` when nothing is closer): negative when it crosses the surface (at least
    /// 1 µm) or has an end inside (that end's depth).
    pub fn segment_distance(&self, p: &Vector3<f64>, q: &Vector3<f64>, bound: f64) -> f64 {
        // The segment's exact distance to a node's box bounds it below (far tighter than the
        // gap between boxes for a long cable).
        let to_box = |lo: &Vector3<f64>, hi: &Vector3<f64>| {
            let c = (lo + hi) / 2.0;
            segment_box(&(p - c), &(q - c), &((hi - lo) / 2.0)).max(0.0)
        };
        let d = self.nearest(to_box, bound.max(0.0), |t, _| segment_triangle(p, q, t));
        if d > 0.0 && !self.closed {
            return d;
        }
        let depth = |x: &Vector3<f64>| self.depth(x);
        let inside: Vec<&Vector3<f64>> = [p, q].into_iter().filter(|x| self.contains(x)).collect();
        if d > 0.0 && inside.is_empty() {
            return d;
        }
        if d > 0.0 {
            // Wholly inside: the nearer end's depth.
            return -inside
                .iter()
                .map(|x| depth(x))
                .fold(f64::INFINITY, f64::min);
        }
        -inside.iter().map(|x| depth(x)).fold(1e-6, f64::max)
    }

    /// Signed distance from box `b` to the surface, looking no farther than `bound`: negative
    /// when it crosses the surface (minus the depth of its deepest corner inside, at least 1 µm)
    /// or lies wholly inside (minus its distance to the surface).
    pub fn box_distance(&self, b: &Cuboid, bound: f64) -> f64 {
        let r = b.rotation.to_rotation_matrix().matrix().abs() * b.half;
        let (lo, hi) = (b.center - r, b.center + r);
        let gap = |a: &Vector3<f64>, z: &Vector3<f64>| box_gap(a, z, &lo, &hi);
        // A triangle farther from the box's centre than its radius plus the best so far is no
        // nearer: one point-triangle distance instead of fifteen segment ones.
        let radius = b.half.norm();
        let exact = |t: &Tri, best: f64| {
            let far = (b.center - closest_on_triangle(&b.center, t)).norm() - radius;
            if far >= best {
                far
            } else {
                box_triangle(b, t)
            }
        };
        let d = self.nearest(gap, bound.max(0.0), exact);
        if d > 0.0 {
            return if self.contains(&b.center) { -d } else { d };
        }
        let mut deepest: f64 = 1e-6;
        for c in b.corners() {
            if self.contains(&c) {
                deepest = deepest.max(self.depth(&c));
            }
        }
        -deepest
    }

    /// Distance from the point `x` to the surface.
    fn depth(&self, x: &Vector3<f64>) -> f64 {
        let gap = |lo: &Vector3<f64>, hi: &Vector3<f64>| box_gap(lo, hi, x, x);
        self.nearest(gap, f64::INFINITY, |t, _| {
            (x - closest_on_triangle(x, t)).norm()
        })
    }

    /// A number that changes when the triangles do (shards of different meshes must not merge).
    pub fn fingerprint(&self) -> f64 {
        self.tris
            .iter()
            .enumerate()
            .map(|(k, t)| (k as f64 + 1.0) * (t[0].sum() + 2.0 * t[1].sum() + 3.0 * t[2].sum()))
            .sum()
    }
}

/// Whether every edge of `tris` is shared by exactly two of them (vertices matched exactly, as
/// CAD exports write them).
fn is_closed(tris: &[Tri]) -> bool {
    use std::collections::HashMap;
    let key = |v: &Vector3<f64>| [v.x.to_bits(), v.y.to_bits(), v.z.to_bits()];
    let mut edges: HashMap<([u64; 3], [u64; 3]), u32> = HashMap::with_capacity(3 * tris.len());
    for t in tris {
        for k in 0..3 {
            let (a, b) = (key(&t[k]), key(&t[(k + 1) % 3]));
            let e = if a < b { (a, b) } else { (b, a) };
            *edges.entry(e).or_insert(0) += 1;
        }
    }
    edges.values().all(|&n| n == 2)
}

/// The triangles of an STL file (binary or ASCII), file units; the count checked before parsing.
fn read_stl(bytes: &[u8], name: &str) -> Result<Vec<Tri>> {
    let binary_count = (bytes.len() >= 84)
        .then(|| u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize);
    let binary = binary_count.is_some_and(|n| 84 + 50 * n == bytes.len());
    let count = if binary {
        binary_count.unwrap_or(0)
    } else {
        if !bytes.trim_ascii_start().starts_with(b"solid") {
            return Err(Error::Invalid(format!(
                "mesh '{name}' is neither a binary STL (84 + 50 bytes a triangle) nor an ASCII one (starting with 'solid')"
            )));
        }
        bytes.windows(5).filter(|w| w == b"facet").count() / 2
    };
    if count > MAX_TRIANGLES {
        return Err(Error::Invalid(format!(
            "mesh '{name}' has {count} triangles, more than the {MAX_TRIANGLES} an obstacle may have; decimate it (or use boxes)"
        )));
    }
    let mut cursor = std::io::Cursor::new(bytes);
    let mesh = stl_io::read_stl(&mut cursor)
        .map_err(|e| Error::Invalid(format!("mesh '{name}' is not a valid STL file: {e}")))?;
    let vertex = |i: usize| -> Result<Vector3<f64>> {
        let v = mesh.vertices.get(i).ok_or_else(|| {
            Error::Invalid(format!(
                "mesh '{name}': a face names vertex {i}, which is missing"
            ))
        })?;
        Ok(Vector3::new(
            f64::from(v[0]),
            f64::from(v[1]),
            f64::from(v[2]),
        ))
    };
    mesh.faces
        .iter()
        .map(|f| {
            Ok([
                vertex(f.vertices[0])?,
                vertex(f.vertices[1])?,
                vertex(f.vertices[2])?,
            ])
        })
        .collect()
}

/// The triangles of an OBJ file (faces triangulated), file units.
fn read_obj(bytes: &[u8], name: &str) -> Result<Vec<Tri>> {
    let faces = bytes
        .split(|&b| b == b'\n')
        .filter(|l| l.trim_ascii_start().starts_with(b"f "))
        .count();
    if faces > MAX_TRIANGLES {
        return Err(Error::Invalid(format!(
            "mesh '{name}' has {faces} faces, more than the {MAX_TRIANGLES} an obstacle may have; decimate it (or use boxes)"
        )));
    }
    let mut reader = std::io::BufReader::new(bytes);
    let opts = tobj::LoadOptions {
        triangulate: true,
        single_index: true,
        ..tobj::LoadOptions::default()
    };
    // Materials are not needed: every `mtllib` is answered with none.
    let (models, _) =
        tobj::load_obj_buf(&mut reader, &opts, |_| Ok((Vec::new(), Default::default())))
            .map_err(|e| Error::Invalid(format!("mesh '{name}' is not a valid OBJ file: {e}")))?;
    let mut out = Vec::new();
    for m in &models {
        let p = &m.mesh.positions;
        let vertex = |i: u32| -> Result<Vector3<f64>> {
            let i = i as usize * 3;
            match p.get(i..i + 3) {
                // tobj's `use_f64`: positions are read as f64.
                Some(v) => Ok(Vector3::new(v[0], v[1], v[2])),
                None => Err(Error::Invalid(format!(
                    "mesh '{name}': a face names a vertex that is missing"
                ))),
            }
        };
        for f in m.mesh.indices.chunks(3) {
            if let [a, b, c] = f {
                out.push([vertex(*a)?, vertex(*b)?, vertex(*c)?]);
            }
        }
    }
    if out.len() > MAX_TRIANGLES {
        return Err(Error::Invalid(format!(
            "mesh '{name}' has {} triangles, more than the {MAX_TRIANGLES} an obstacle may have; decimate it (or use boxes)",
            out.len()
        )));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The unit cube `[0, 1]³` as twelve triangles, outward faces.
    pub(crate) fn cube() -> Vec<Tri> {
        let v = |x: f64, y: f64, z: f64| Vector3::new(x, y, z);
        let q = |a, b, c, d| [[a, b, c], [a, c, d]];
        let (p000, p100, p110, p010) = (v(0., 0., 0.), v(1., 0., 0.), v(1., 1., 0.), v(0., 1., 0.));
        let (p001, p101, p111, p011) = (v(0., 0., 1.), v(1., 0., 1.), v(1., 1., 1.), v(0., 1., 1.));
        [
            q(p000, p010, p110, p100),
            q(p001, p101, p111, p011),
            q(p000, p100, p101, p001),
            q(p010, p011, p111, p110),
            q(p000, p001, p011, p010),
            q(p100, p110, p111, p101),
        ]
        .into_iter()
        .flatten()
        .collect()
    }

    fn source() -> MeshSource {
        MeshSource {
            path: "cube".into(),
            position: [0.0; 3],
            rpy: [0.0; 3],
            scale: 1.0,
        }
    }

    /// The mesh cube gives the box's distances: segments, points inside, boxes apart and
    /// overlapping, against `distance.rs` on the same cube.
    #[test]
    fn a_mesh_cube_measures_like_the_box() {
        let m = TriMesh::new(cube(), source()).expect("a cube");
        assert!(m.is_closed());
        let b = Cuboid {
            center: Vector3::repeat(0.5),
            half: Vector3::repeat(0.5),
            rotation: UnitQuaternion::identity(),
        };
        let v = Vector3::new;
        // Apart: the same distance.
        for (p, q) in [
            (v(2.0, 0.5, 0.5), v(2.0, 0.5, 3.0)),
            (v(-1.0, -1.0, 2.0), v(3.0, 2.0, 2.5)),
            (v(1.5, 1.5, 1.5), v(2.0, 3.0, 1.2)),
        ] {
            let want = b.segment_distance(&p, &q);
            let got = m.segment_distance(&p, &q, f64::INFINITY);
            assert!((got - want).abs() < 1e-12, "{got} vs {want}");
        }
        // Crossing: at least 1 µm in; an end inside: its depth.
        assert!(m.segment_distance(&v(-1.0, 0.5, 0.5), &v(2.0, 0.5, 0.5), 1.0) <= -1e-6);
        let d = m.segment_distance(&v(0.5, 0.5, 0.7), &v(0.5, 0.5, 3.0), 1.0);
        assert!((d + 0.3).abs() < 1e-12, "{d}");
        // Wholly inside: the nearer end's depth.
        let d = m.segment_distance(&v(0.5, 0.5, 0.6), &v(0.5, 0.5, 0.9), 1.0);
        assert!((d + 0.1).abs() < 1e-12, "{d}");
        // A bound: nothing nearer than it is reported as the bound.
        assert_eq!(
            m.segment_distance(&v(5.0, 5.0, 5.0), &v(6.0, 5.0, 5.0), 0.5),
            0.5
        );
        // Boxes: apart, overlapping (the SAT overlap), inside.
        let boxed = |c: Vector3<f64>, h: f64, yaw: f64| Cuboid {
            center: c,
            half: Vector3::repeat(h),
            rotation: UnitQuaternion::from_euler_angles(0.0, 0.0, yaw),
        };
        for part in [
            boxed(v(2.0, 0.5, 0.5), 0.25, 0.3),
            boxed(v(1.6, 1.7, 1.8), 0.1, 0.0),
        ] {
            let want = super::super::distance::box_box(&part, &b);
            let got = m.box_distance(&part, f64::INFINITY);
            assert!((got - want).abs() < 1e-9, "{got} vs {want}");
        }
        let d = m.box_distance(&boxed(v(1.1, 0.5, 0.5), 0.2, 0.0), 1.0);
        assert!((d + 0.1).abs() < 1e-9, "{d}");
        let d = m.box_distance(&boxed(v(0.5, 0.5, 0.5), 0.1, 0.0), 1.0);
        assert!((d + 0.4).abs() < 1e-9, "{d}");
        assert!(m.contains(&v(0.5, 0.5, 0.5)) && !m.contains(&v(1.5, 0.5, 0.5)));
    }

    /// The tree's answer is the brute-force minimum over every triangle, for a mesh large enough
    /// to have many levels (a sphere of 2,000 triangles) and random segments.
    #[test]
    fn the_tree_finds_the_brute_force_nearest() {
        let mut tris = Vec::new();
        let (nu, nv) = (40, 25);
        let at = |i: usize, j: usize| {
            let (u, w) = (
                i as f64 / nu as f64 * std::f64::consts::TAU,
                j as f64 / nv as f64 * std::f64::consts::PI,
            );
            Vector3::new(w.sin() * u.cos(), w.sin() * u.sin(), w.cos())
        };
        for i in 0..nu {
            for j in 0..nv {
                let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
                tris.push([a, b, c]);
                tris.push([a, c, d]);
            }
        }
        let m = TriMesh::new(tris.clone(), source()).expect("a sphere");
        let mut x = 0x9e37_79b9_7f4a_7c15u64;
        let mut r = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 11) as f64 / (1u64 << 53) as f64 * 6.0 - 3.0
        };
        for _ in 0..200 {
            let (p, q) = (Vector3::new(r(), r(), r()), Vector3::new(r(), r(), r()));
            let brute = tris
                .iter()
                .filter(|t| (t[1] - t[0]).cross(&(t[2] - t[0])).norm() > 1e-18)
                .map(|t| segment_triangle(&p, &q, t))
                .fold(f64::INFINITY, f64::min);
            let (lo, hi) = (p.inf(&q), p.sup(&q));
            let gap = |a: &Vector3<f64>, b: &Vector3<f64>| box_gap(a, b, &lo, &hi);
            let tree = m.nearest(gap, f64::INFINITY, |t, _| segment_triangle(&p, &q, t));
            assert!((tree - brute).abs() < 1e-12, "{tree} vs {brute}");
            // The same through the segment's distance to the boxes (the bound the checks use);
            // inside the sphere a segment's distance is negative.
            let checked = m.segment_distance(&p, &q, f64::INFINITY);
            if checked > 0.0 {
                assert!((checked - brute).abs() < 1e-12, "{checked} vs {brute}");
            } else {
                assert!(m.contains(&p) || m.contains(&q) || brute == 0.0);
            }
        }
    }

    /// Files: binary and ASCII STL and OBJ of the same cube read alike; a truncated binary, a
    /// count past the limit, an unknown extension and an empty mesh are one-line errors.
    #[test]
    fn stl_and_obj_files_read_and_bad_ones_are_refused() {
        let dir = tempfile_dir();
        let tris = cube();
        // Binary STL.
        let mut bin = vec![0u8; 80];
        bin.extend_from_slice(&(tris.len() as u32).to_le_bytes());
        for t in &tris {
            bin.extend_from_slice(&[0u8; 12]);
            for v in t {
                for c in v.iter() {
                    bin.extend_from_slice(&(*c as f32).to_le_bytes());
                }
            }
            bin.extend_from_slice(&[0u8; 2]);
        }
        std::fs::write(dir.join("cube.stl"), &bin).expect("write");
        // ASCII STL.
        let mut text = String::from("solid cube\n");
        for t in &tris {
            text.push_str("facet normal 0 0 0\nouter loop\n");
            for v in t {
                text.push_str(&format!("vertex {} {} {}\n", v.x, v.y, v.z));
            }
            text.push_str("endloop\nendfacet\n");
        }
        text.push_str("endsolid cube\n");
        std::fs::write(dir.join("cube_ascii.stl"), &text).expect("write");
        // OBJ (quads, triangulated on reading).
        let obj = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n\
                   f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 4 8 7 3\nf 1 5 8 4\nf 2 3 7 6\n";
        std::fs::write(dir.join("cube.obj"), obj).expect("write");
        for f in ["cube.stl", "cube_ascii.stl", "cube.obj"] {
            let m = TriMesh::read(&dir.join(f), [1.0, 2.0, 3.0], [0.0, 0.0, 90.0], 2.0)
                .unwrap_or_else(|e| panic!("{f}: {e}"));
            assert_eq!(m.triangles().len(), 12, "{f}");
            assert!(m.is_closed(), "{f}");
            let (lo, hi) = m.bounds();
            // Scaled ×2, turned 90° about z (x → y, y → −x), moved to (1, 2, 3).
            assert!(
                (lo - Vector3::new(-1.0, 2.0, 3.0)).norm() < 1e-6,
                "{f}: {lo}"
            );
            assert!(
                (hi - Vector3::new(1.0, 4.0, 5.0)).norm() < 1e-6,
                "{f}: {hi}"
            );
        }
        let mut cut = bin.clone();
        cut.truncate(bin.len() - 7);
        std::fs::write(dir.join("cut.stl"), &cut).expect("write");
        let mut huge = bin[..84].to_vec();
        huge[80..84].copy_from_slice(&600_000u32.to_le_bytes());
        huge.resize(84 + 50 * 600_000, 0);
        std::fs::write(dir.join("huge.stl"), &huge).expect("write");
        std::fs::write(dir.join("cube.ply"), "ply\n").expect("write");
        std::fs::write(dir.join("empty.obj"), "v 0 0 0\n").expect("write");
        for (f, needle) in [
            ("cut.stl", "neither a binary STL"),
            ("huge.stl", "600000 triangles, more than the 500000"),
            ("cube.ply", "give an .stl or .obj file"),
            ("empty.obj", "has no triangle"),
            ("missing.stl", "cannot read mesh file"),
        ] {
            let e = TriMesh::read(&dir.join(f), [0.0; 3], [0.0; 3], 1.0)
                .expect_err(f)
                .to_string();
            assert!(e.contains(needle), "{f}: {e}");
            assert!(!e.contains('\n'), "{f}: {e}");
        }
        let _ = std::fs::remove_dir_all(&dir);
    }

    fn tempfile_dir() -> PathBuf {
        let d = std::env::temp_dir().join(format!("cdpr-mesh-test-{}", std::process::id()));
        std::fs::create_dir_all(&d).expect("temp dir");
        d
    }
}
