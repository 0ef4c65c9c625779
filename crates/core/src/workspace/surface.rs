//! The feasible region as a closed surface: an isosurface of a field on the workspace grid.
//!
//! [`isosurface`] takes one value per grid point (in the grid's order, x fastest), negative
//! inside, and extracts the zero level with Naive Surface Nets (the `fast-surface-nets` crate:
//! one vertex per grid cell the surface crosses, at the average of the edge crossings,
//! interpolated linearly; one quad per crossed grid edge). The field is padded with layers of
//! "outside" all round (two after the grid: Surface Nets makes no quad on its upper faces), so a
//! region touching the grid's box is closed too. Vertices come back in
//! world coordinates (grid point `k` lies at `lo + (k + ½) d`), normals point outwards (towards
//! larger values), and every triangle is wound counter-clockwise seen from outside.
//! [`feasible_surface`] is the surface of the feasibility field itself: −1 at feasible grid points,
//! +1 elsewhere, so the surface runs halfway between a feasible point and an infeasible one (the
//! best guess from the grid alone, within half a cell of the true boundary).

use fast_surface_nets::ndshape::{RuntimeShape, Shape};
use fast_surface_nets::{surface_nets, SurfaceNetsBuffer};
use nalgebra::Vector3;

use super::WorkspaceGrid;
use crate::error::{Error, Result};

/// A triangle mesh in the world frame.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SurfaceMesh {
    /// Vertex positions, world, m.
    pub positions: Vec<Vector3<f64>>,
    /// Unit outward normals, one a vertex.
    pub normals: Vec<Vector3<f64>>,
    /// Triangles: indices into `positions`, counter-clockwise seen from outside.
    pub triangles: Vec<[u32; 3]>,
}

impl SurfaceMesh {
    /// True when there is no triangle (nothing feasible, or everything).
    pub fn is_empty(&self) -> bool {
        self.triangles.is_empty()
    }
}

/// The zero level of `values` (one per point of `grid`, negative inside) as a closed mesh.
pub fn isosurface(grid: &WorkspaceGrid, values: &[f64]) -> Result<SurfaceMesh> {
    let [nx, ny, nz] = grid.counts;
    if values.len() != grid.len() {
        return Err(Error::Invalid(format!(
            "the field has {} values for a grid of {} points",
            values.len(),
            grid.len()
        )));
    }
    if let Some(v) = values.iter().find(|v| v.is_nan()) {
        return Err(Error::NonFinite {
            what: "a workspace field value".into(),
            value: *v,
        });
    }
    // One layer before the grid, two after (Surface Nets makes no quad on the chunk's upper
    // faces).
    let dims = [nx + 3, ny + 3, nz + 3];
    let too_big = || Error::Invalid(format!("a grid of {nx} × {ny} × {nz} is too large"));
    let d32 = |n: usize| u32::try_from(n).map_err(|_| too_big());
    let shape = RuntimeShape::<u32, 3>::new([d32(dims[0])?, d32(dims[1])?, d32(dims[2])?]);
    // The padding is "outside" (1); the values clamped to ±1 so the far-away
    // parts of a distance field do not dominate the interpolation.
    let mut padded = vec![1.0f32; dims.iter().product()];
    for (i, v) in values.iter().enumerate() {
        let (x, y, z) = (i % nx, (i / nx) % ny, i / (nx * ny));
        let at = shape.linearize([d32(x + 1)?, d32(y + 1)?, d32(z + 1)?]) as usize;
        padded[at] = v.clamp(-1.0, 1.0) as f32;
    }
    let mut buffer = SurfaceNetsBuffer::default();
    let max = [d32(dims[0] - 1)?, d32(dims[1] - 1)?, d32(dims[2] - 1)?];
    surface_nets(&padded, &shape, [0; 3], max, &mut buffer);
    let d = grid.spacing();
    let positions = buffer
        .positions
        .iter()
        .map(|p| Vector3::from_fn(|k, _| grid.lo[k] + (f64::from(p[k]) - 1.0 + 0.5) * d[k]))
        .collect();
    // The field's gradient per grid step, turned into per metre, points outwards.
    let normals = buffer
        .normals
        .iter()
        .map(|n| {
            let g = Vector3::from_fn(|k, _| f64::from(n[k]) / d[k]);
            g.try_normalize(1e-12).unwrap_or_else(Vector3::z)
        })
        .collect::<Vec<_>>();
    let mut triangles: Vec<[u32; 3]> = buffer
        .indices
        .chunks_exact(3)
        .map(|t| [t[0], t[1], t[2]])
        .collect();
    // Wind every triangle counter-clockwise seen from outside: its face normal along the
    // outward normals of its corners.
    let out: &[Vector3<f64>] = &normals;
    let pos: &Vec<Vector3<f64>> = &positions;
    for t in &mut triangles {
        let [a, b, c] = t.map(|i| i as usize);
        let face = (pos[b] - pos[a]).cross(&(pos[c] - pos[a]));
        if face.dot(&(out[a] + out[b] + out[c])) < 0.0 {
            t.swap(1, 2);
        }
    }
    Ok(SurfaceMesh {
        positions,
        normals,
        triangles,
    })
}

/// The surface of the feasibility field of `grid`: −1 where `feasible(i)` holds for grid point
/// `i`, +1 elsewhere.
pub fn feasible_surface(grid: &WorkspaceGrid, feasible: &[bool]) -> Result<SurfaceMesh> {
    let values: Vec<f64> = feasible
        .iter()
        .map(|f| if *f { -1.0 } else { 1.0 })
        .collect();
    isosurface(grid, &values)
}

/// Which grid points of `grid` the `positions` (world, m) fall on: the cell each lies in.
/// Positions outside the grid's box or not finite are left out.
pub fn grid_mask(grid: &WorkspaceGrid, positions: impl IntoIterator<Item = [f64; 3]>) -> Vec<bool> {
    let mut mask = vec![false; grid.len()];
    let d = grid.spacing();
    let [nx, ny, _] = grid.counts;
    for p in positions {
        let mut idx = [0usize; 3];
        let mut inside = true;
        for k in 0..3 {
            let f = ((p[k] - grid.lo[k]) / d[k]).floor();
            if f.is_finite() && f >= 0.0 && (f as usize) < grid.counts[k] {
                idx[k] = f as usize;
            } else {
                inside = false;
            }
        }
        if inside {
            mask[idx[0] + nx * (idx[1] + ny * idx[2])] = true;
        }
    }
    mask
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashMap;

    fn cube_grid(n: usize) -> WorkspaceGrid {
        WorkspaceGrid {
            lo: Vector3::repeat(-1.0),
            hi: Vector3::repeat(1.0),
            counts: [n; 3],
        }
    }

    /// Every undirected edge is shared by exactly two triangles, in opposite directions (a
    /// closed, consistently wound surface).
    fn assert_closed(m: &SurfaceMesh) {
        let mut edges: HashMap<(u32, u32), i32> = HashMap::new();
        for t in &m.triangles {
            for k in 0..3 {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                *edges.entry((a.min(b), a.max(b))).or_default() += if a < b { 1 } else { -1 };
            }
        }
        assert!(edges.values().all(|v| *v == 0), "an open or mis-wound edge");
    }

    /// A sphere of radius 0.6 m as a distance field on a 24³ grid over ±1 m: every vertex lies on
    /// the sphere within a tenth of a cell, the normals are radial, the triangles face outwards,
    /// and the surface is closed. Its feasibility field (−1 / +1) gives vertices within a cell.
    #[test]
    fn the_surface_of_a_sphere_field_lies_on_the_sphere() {
        let grid = cube_grid(24);
        let cell = grid.spacing().x;
        let r = 0.6;
        let values: Vec<f64> = (0..grid.len()).map(|i| grid.point(i).norm() - r).collect();
        let m = isosurface(&grid, &values).expect("mesh");
        assert!(m.triangles.len() > 500, "{}", m.triangles.len());
        for (p, n) in m.positions.iter().zip(&m.normals) {
            assert!((p.norm() - r).abs() < 0.1 * cell, "{}", p.norm());
            assert!(n.dot(&p.normalize()) > 0.98, "{n} at {p}");
        }
        for t in &m.triangles {
            let [a, b, c] = t.map(|i| m.positions[i as usize]);
            let centre = (a + b + c) / 3.0;
            assert!((b - a).cross(&(c - a)).dot(&centre) > 0.0, "faces outwards");
        }
        assert_closed(&m);
        let feasible: Vec<bool> = values.iter().map(|v| *v < 0.0).collect();
        let f = feasible_surface(&grid, &feasible).expect("mesh");
        assert!(!f.is_empty());
        for p in &f.positions {
            assert!((p.norm() - r).abs() < cell, "{}", p.norm());
        }
        assert_closed(&f);
    }

    /// A region that fills the whole grid is closed by the padding: its surface runs half a cell
    /// outside the outermost points, on the grid's box (Surface Nets rounds its edges and
    /// corners off within half a cell); nothing feasible gives no surface.
    #[test]
    fn a_full_grid_is_closed_at_its_box_and_an_empty_one_has_no_surface() {
        let grid = cube_grid(6);
        let m = feasible_surface(&grid, &[true; 216]).expect("mesh");
        assert_closed(&m);
        // On the box's faces; its edges and corners rounded off within half a cell.
        let half = 0.5 * grid.spacing().x;
        let on_faces = m.positions.iter().filter(|p| (p.amax() - 1.0).abs() < 1e-6);
        assert!(on_faces.count() > m.positions.len() / 2);
        for p in &m.positions {
            assert!(p.amax() <= 1.0 + 1e-6 && p.amax() > 1.0 - half, "{p}");
        }
        assert!(feasible_surface(&grid, &[false; 216])
            .expect("mesh")
            .is_empty());
        assert!(isosurface(&grid, &[0.0; 5]).is_err());
        let mut nan = vec![1.0; 216];
        nan[7] = f64::NAN;
        assert!(isosurface(&grid, &nan).is_err());
    }

    #[test]
    fn positions_fall_on_their_grid_cells() {
        let grid = cube_grid(4);
        let mask = grid_mask(
            &grid,
            (0..grid.len()).step_by(5).map(|i| grid.point(i).into()),
        );
        let expected: Vec<bool> = (0..grid.len()).map(|i| i % 5 == 0).collect();
        assert_eq!(mask, expected);
        assert!(grid_mask(&grid, [[5.0, 0.0, 0.0], [f64::NAN, 0.0, 0.0]])
            .iter()
            .all(|m| !m));
    }
}
