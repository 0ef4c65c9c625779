//! Unit meshes that every instance of the scene scales and places: cube, cylinder, cone, sphere.
//!
//! Each mesh is an indexed triangle list of [`Vertex`] (position and outward normal, counter-
//! clockwise front faces). The cube spans `[-0.5, 0.5]³`; the cylinder and the cone have radius 1
//! and run along +z from `z = 0` to `z = 1`; the sphere has radius 1. Instances carry the transform.

use std::f32::consts::TAU;

use bytemuck::{Pod, Zeroable};

/// A mesh vertex: position and unit normal, model space. 24 bytes, matches `VertexIn` in mesh.wgsl.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct Vertex {
    /// Position.
    pub position: [f32; 3],
    /// Unit normal.
    pub normal: [f32; 3],
}

/// An indexed triangle list.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Mesh {
    /// Vertices.
    pub vertices: Vec<Vertex>,
    /// Triangles, three indices each, counter-clockwise seen from outside.
    pub indices: Vec<u32>,
}

impl Mesh {
    /// A flat-shaded mesh of world triangles in f64 (three vertices each, with the face normal);
    /// degenerate triangles are left out.
    pub fn from_triangles<'a>(
        triangles: impl IntoIterator<Item = &'a [nalgebra::Vector3<f64>; 3]>,
    ) -> Self {
        let mut m = Self::default();
        for t in triangles {
            let n = (t[1] - t[0]).cross(&(t[2] - t[0]));
            let len = n.norm();
            if !(len > 0.0 && len.is_finite()) {
                continue;
            }
            let n = n / len;
            let normal = [n.x as f32, n.y as f32, n.z as f32];
            for v in t {
                m.push([v.x as f32, v.y as f32, v.z as f32], normal);
                let k = m.vertices.len() as u32 - 1;
                m.indices.push(k);
            }
        }
        m
    }

    fn push(&mut self, position: [f32; 3], normal: [f32; 3]) -> u32 {
        self.vertices.push(Vertex { position, normal });
        (self.vertices.len() - 1) as u32
    }

    /// The cube `[-0.5, 0.5]³`, four vertices per face so faces shade flat.
    pub fn cube() -> Self {
        let mut m = Self::default();
        for axis in 0..3 {
            for sign in [1.0f32, -1.0] {
                let mut n = [0.0; 3];
                n[axis] = sign;
                // Two tangents u, v with u × v = n.
                let (u_axis, v_axis) = ((axis + 1) % 3, (axis + 2) % 3);
                let base = m.vertices.len() as u32;
                for (su, sv) in [(-1.0f32, -1.0f32), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                    let mut p = [0.0; 3];
                    p[axis] = 0.5 * sign;
                    p[u_axis] = 0.5 * su * sign;
                    p[v_axis] = 0.5 * sv;
                    m.push(p, n);
                }
                m.indices
                    .extend([base, base + 1, base + 2, base, base + 2, base + 3]);
            }
        }
        m
    }

    /// A cylinder of radius 1 from `z = 0` to `z = 1` with `segments` sides and flat caps.
    pub fn cylinder(segments: u32) -> Self {
        let mut m = Self::default();
        let seg = segments.max(3);
        for i in 0..=seg {
            let a = TAU * i as f32 / seg as f32;
            let (s, c) = a.sin_cos();
            m.push([c, s, 0.0], [c, s, 0.0]);
            m.push([c, s, 1.0], [c, s, 0.0]);
        }
        for i in 0..seg {
            let k = 2 * i;
            m.indices.extend([k, k + 2, k + 3, k, k + 3, k + 1]);
        }
        for (z, nz) in [(0.0f32, -1.0f32), (1.0, 1.0)] {
            let center = m.push([0.0, 0.0, z], [0.0, 0.0, nz]);
            let first = m.vertices.len() as u32;
            for i in 0..seg {
                let (s, c) = (TAU * i as f32 / seg as f32).sin_cos();
                m.push([c, s, z], [0.0, 0.0, nz]);
            }
            for i in 0..seg {
                let (a, b) = (first + i, first + (i + 1) % seg);
                if nz > 0.0 {
                    m.indices.extend([center, a, b]);
                } else {
                    m.indices.extend([center, b, a]);
                }
            }
        }
        m
    }

    /// A cone with base radius 1 at `z = 0` and its tip at `z = 1`.
    pub fn cone(segments: u32) -> Self {
        let mut m = Self::default();
        let seg = segments.max(3);
        let k = std::f32::consts::FRAC_1_SQRT_2;
        for i in 0..seg {
            let (s0, c0) = (TAU * i as f32 / seg as f32).sin_cos();
            let (s1, c1) = (TAU * (i + 1) as f32 / seg as f32).sin_cos();
            let (sm, cm) = (TAU * (i as f32 + 0.5) / seg as f32).sin_cos();
            let a = m.push([c0, s0, 0.0], [k * c0, k * s0, k]);
            let b = m.push([c1, s1, 0.0], [k * c1, k * s1, k]);
            let t = m.push([0.0, 0.0, 1.0], [k * cm, k * sm, k]);
            m.indices.extend([a, b, t]);
        }
        let center = m.push([0.0, 0.0, 0.0], [0.0, 0.0, -1.0]);
        let first = m.vertices.len() as u32;
        for i in 0..seg {
            let (s, c) = (TAU * i as f32 / seg as f32).sin_cos();
            m.push([c, s, 0.0], [0.0, 0.0, -1.0]);
        }
        for i in 0..seg {
            m.indices.extend([center, first + (i + 1) % seg, first + i]);
        }
        m
    }

    /// A UV sphere of radius 1.
    pub fn sphere(rings: u32, segments: u32) -> Self {
        let mut m = Self::default();
        let (rings, seg) = (rings.max(2), segments.max(3));
        for r in 0..=rings {
            let theta = std::f32::consts::PI * r as f32 / rings as f32;
            let (st, ct) = theta.sin_cos();
            for s in 0..=seg {
                let (sp, cp) = (TAU * s as f32 / seg as f32).sin_cos();
                let p = [st * cp, st * sp, ct];
                m.push(p, p);
            }
        }
        let row = seg + 1;
        for r in 0..rings {
            for s in 0..seg {
                let (a, b) = (r * row + s, (r + 1) * row + s);
                // The triangles that would collapse onto a pole are left out.
                if r + 1 < rings {
                    m.indices.extend([a, b, b + 1]);
                }
                if r > 0 {
                    m.indices.extend([a, b + 1, a + 1]);
                }
            }
        }
        m
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every triangle faces outwards: its geometric normal agrees with the vertex normals.
    fn check_outward(m: &Mesh) {
        for t in m.indices.chunks(3) {
            let p = |i: u32| glam::Vec3::from(m.vertices[i as usize].position);
            let n = (p(t[1]) - p(t[0])).cross(p(t[2]) - p(t[0]));
            if n.length() < 1e-9 {
                continue;
            }
            let vn: glam::Vec3 = t
                .iter()
                .map(|&i| glam::Vec3::from(m.vertices[i as usize].normal))
                .sum();
            assert!(n.dot(vn) > 0.0, "triangle {t:?} faces inwards");
        }
    }

    #[test]
    fn meshes_face_outwards() {
        check_outward(&Mesh::cube());
        check_outward(&Mesh::cylinder(12));
        check_outward(&Mesh::cone(12));
        check_outward(&Mesh::sphere(8, 12));
        assert_eq!(Mesh::cube().indices.len(), 36);
    }
}
