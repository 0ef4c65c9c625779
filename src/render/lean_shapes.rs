//! Small filled shapes with a border (the cable tags, the gizmo's centre disc) as egui meshes of
//! few triangles.
//!
//! egui tessellates a rounded rectangle's fill and its stroke apart, each with its own
//! anti-aliasing feather: a 16-point tag is ~320 triangles, and the viewer repaints the eight tags
//! and the gizmo with the 3D picture on every drag frame, where a CPU rasteriser pays for each
//! triangle (~0.5 µs). [`bordered`] builds the same picture from concentric copies of one convex
//! outline: a ring half a pixel outside the edge (transparent), half a pixel inside (the border's
//! colour), the border's inner edge, half a pixel further in (the fill's colour), and a fan over
//! the innermost ring; colours are interpolated across each band, which is the feather egui draws
//! (one pixel wide). A tag with 4 points a corner is 78 triangles. The outlines are
//! [`rounded_rect`] and [`circle`]; [`segments_for`] says how many points keep a circle's chords
//! within a tolerance of it.

use egui::epaint::{Mesh, Vertex, WHITE_UV};
use egui::{Color32, Pos2, Rect, Stroke, Vec2};

/// A convex outline moved inwards by an inset (points; negative: outwards), in order around it.
pub trait Outline {
    /// The outline's points at `inset`.
    fn at(&self, inset: f32) -> Vec<Pos2>;
}

/// A rectangle with rounded corners, `per_corner` points a corner (at least 2).
#[derive(Clone, Copy, Debug)]
pub struct RoundedRect {
    pub rect: Rect,
    pub radius: f32,
    pub per_corner: usize,
}

/// A rounded rectangle outline ([`RoundedRect`]).
pub fn rounded_rect(rect: Rect, radius: f32, per_corner: usize) -> RoundedRect {
    RoundedRect {
        rect,
        radius: radius.clamp(0.0, 0.5 * rect.width().min(rect.height())),
        per_corner: per_corner.max(2),
    }
}

impl Outline for RoundedRect {
    fn at(&self, inset: f32) -> Vec<Pos2> {
        let half = 0.5 * self.rect.size();
        // Never inverted: at most down to the centre line.
        let inset = inset.min(half.x.min(half.y));
        // The corners' centres stay where they are; their radius follows the inset, and once it
        // is gone the corner is the straight edges' corner, moved in by the inset.
        let r = self.radius - inset;
        let c = self.rect.center();
        let k = half - Vec2::splat(self.radius);
        let mut out = Vec::with_capacity(4 * self.per_corner);
        // Corners south-east, south-west, north-west, north-east (screen y down), each from one
        // edge's direction to the next's.
        for (sx, sy, q) in [
            (1.0, 1.0, 0.0),
            (-1.0, 1.0, 1.0),
            (-1.0, -1.0, 2.0),
            (1.0, -1.0, 3.0),
        ] {
            for j in 0..self.per_corner {
                let a = (q + j as f32 / (self.per_corner - 1) as f32) * std::f32::consts::FRAC_PI_2;
                out.push(if r > 0.0 {
                    c + Vec2::new(sx * k.x, sy * k.y) + r * Vec2::new(a.cos(), a.sin())
                } else {
                    c + Vec2::new(sx * (half.x - inset), sy * (half.y - inset))
                });
            }
        }
        out
    }
}

/// A circle with `n` points (at least 3).
#[derive(Clone, Copy, Debug)]
pub struct Circle {
    pub center: Pos2,
    pub radius: f32,
    pub n: usize,
}

/// A circle outline ([`Circle`]).
pub fn circle(center: Pos2, radius: f32, n: usize) -> Circle {
    Circle {
        center,
        radius: radius.max(0.0),
        n: n.max(3),
    }
}

impl Outline for Circle {
    fn at(&self, inset: f32) -> Vec<Pos2> {
        let r = (self.radius - inset).max(0.0);
        (0..self.n)
            .map(|k| {
                let a = std::f32::consts::TAU * k as f32 / self.n as f32;
                self.center + r * Vec2::new(a.cos(), a.sin())
            })
            .collect()
    }
}

/// The fewest points (from 3 to 256) for a polygon whose chords stay within `tolerance` of a
/// circle of `radius` (the same unit: pixels, say).
pub fn segments_for(radius: f32, tolerance: f32) -> usize {
    if !(radius > tolerance && tolerance > 0.0) {
        return 3;
    }
    // A chord over the angle 2π/n lies r (1 − cos(π/n)) inside the circle at its middle.
    let n = std::f32::consts::PI / (1.0 - tolerance / radius).acos();
    (n.ceil() as usize).clamp(3, 256)
}

/// `outline` filled with `fill`, with `border` inside its edge, anti-aliased over `pixel` points
/// (one physical pixel: `1 / pixels_per_point`). Colours are egui's (premultiplied).
pub fn bordered(outline: &impl Outline, fill: Color32, border: Stroke, pixel: f32) -> Mesh {
    let p = pixel.max(1e-3);
    let w = border.width.max(0.0);
    let mut rings: Vec<(f32, Color32)> = vec![(-0.5 * p, Color32::TRANSPARENT)];
    if w > 0.0 && border.color != Color32::TRANSPARENT {
        // A border thinner than a pixel covers part of it.
        let edge = border.color.gamma_multiply((w / p).min(1.0));
        rings.push((0.5 * p, edge));
        if w - 0.5 * p > 0.5 * p + 1e-4 {
            rings.push((w - 0.5 * p, edge));
        }
        rings.push((w.max(p) + 0.5 * p, fill));
    } else {
        rings.push((0.5 * p, fill));
    }
    let mut mesh = Mesh::default();
    let mut n = 0;
    for (k, (inset, color)) in rings.iter().enumerate() {
        let pts = outline.at(*inset);
        n = pts.len() as u32;
        mesh.vertices.extend(pts.into_iter().map(|pos| Vertex {
            pos,
            uv: WHITE_UV,
            color: *color,
        }));
        if k > 0 {
            let (a, b) = ((k as u32 - 1) * n, k as u32 * n);
            for i in 0..n {
                let j = (i + 1) % n;
                mesh.add_triangle(a + i, a + j, b + j);
                mesh.add_triangle(a + i, b + j, b + i);
            }
        }
    }
    // The innermost ring, filled.
    let last = (rings.len() as u32 - 1) * n;
    for i in 1..n.saturating_sub(1) {
        mesh.add_triangle(last, last + i, last + i + 1);
    }
    mesh
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The integral of coverage (alpha / 255) over the mesh: each triangle's area times its
    /// vertices' mean alpha (exact for colours interpolated linearly).
    fn covered_area(m: &Mesh) -> f32 {
        m.indices
            .chunks_exact(3)
            .map(|t| {
                let v = |k: usize| m.vertices[t[k] as usize];
                let (a, b, c) = (v(0), v(1), v(2));
                let area = 0.5
                    * (b.pos - a.pos)
                        .x
                        .mul_add((c.pos - a.pos).y, -(b.pos - a.pos).y * (c.pos - a.pos).x)
                        .abs();
                let alpha =
                    (a.color.a() as f32 + b.color.a() as f32 + c.color.a() as f32) / (3.0 * 255.0);
                area * alpha
            })
            .sum()
    }

    fn bounds(m: &Mesh) -> Rect {
        let mut r = Rect::NOTHING;
        for v in &m.vertices {
            r.extend_with(v.pos);
        }
        r
    }

    /// The area inside a polygon (shoelace).
    fn polygon_area(pts: &[Pos2]) -> f32 {
        let n = pts.len();
        0.5 * (0..n)
            .map(|i| {
                let (a, b) = (pts[i], pts[(i + 1) % n]);
                a.x * b.y - b.x * a.y
            })
            .sum::<f32>()
            .abs()
    }

    #[test]
    fn a_tag_is_78_triangles_covering_its_rounded_rectangle() {
        let rect = Rect::from_min_size(Pos2::new(100.0, 50.0), Vec2::new(16.0, 16.0));
        let border = Stroke::new(1.0, Color32::BLACK);
        let outline = rounded_rect(rect, 5.0, 4);
        let m = bordered(&outline, Color32::WHITE, border, 1.0);
        // Three rings of 16 points: two bands of 32 triangles and a fan of 14.
        assert_eq!(m.indices.len() / 3, 78);
        assert!(m.indices.iter().all(|&i| (i as usize) < m.vertices.len()));
        // The feather reaches half a pixel outside the edge.
        let b = bounds(&m);
        assert!(
            (b.min - (rect.min - Vec2::splat(0.5))).length() < 1e-4,
            "{b:?}"
        );
        assert!(
            (b.max - (rect.max + Vec2::splat(0.5))).length() < 1e-4,
            "{b:?}"
        );
        // Coverage integrates to the outline's area, and that is the rounded rectangle's,
        // w h − (4 − π) r², but for the 16-gon's corners (30° chords, 0.17 px inside the arc).
        let a = covered_area(&m);
        let polygon = polygon_area(&outline.at(0.0));
        assert!(
            (a - polygon).abs() < 0.005 * polygon,
            "covered {a}, outline {polygon}"
        );
        let exact = 16.0 * 16.0 - (4.0 - std::f32::consts::PI) * 25.0;
        assert!(
            (a - exact).abs() < 0.02 * exact,
            "covered {a}, rounded rect {exact}"
        );
        // Rings outside in: transparent, the border, the fill.
        assert!(m.vertices[..16]
            .iter()
            .all(|v| v.color == Color32::TRANSPARENT));
        assert!(m.vertices[16..32].iter().all(|v| v.color == Color32::BLACK));
        assert!(m.vertices[32..].iter().all(|v| v.color == Color32::WHITE));
    }

    #[test]
    fn a_disc_covers_its_circle_at_any_pixel_size() {
        for pixel in [1.0, 0.5] {
            let c = circle(Pos2::new(3.0, 4.0), 9.0, segments_for(9.0, 0.05));
            let m = bordered(&c, Color32::WHITE, Stroke::new(1.5, Color32::BLACK), pixel);
            let exact = std::f32::consts::PI * 81.0;
            let a = covered_area(&m);
            assert!(
                (a - exact).abs() < 0.01 * exact,
                "pixel {pixel}: {a} vs {exact}"
            );
            let b = bounds(&m);
            assert!((b.max.x - (12.0 + 0.5 * pixel)).abs() < 1e-3, "{b:?}");
        }
    }

    #[test]
    fn without_a_border_the_fill_meets_the_feather() {
        let rect = Rect::from_min_size(Pos2::ZERO, Vec2::new(40.0, 10.0));
        let m = bordered(&rounded_rect(rect, 0.0, 2), Color32::RED, Stroke::NONE, 1.0);
        // Two rings of 8 points: one band (16 triangles) and a fan (6).
        assert_eq!(m.vertices.len(), 16);
        assert_eq!(m.indices.len() / 3, 22);
        let a = covered_area(&m);
        assert!((a - 400.0).abs() < 0.002 * 400.0, "{a}");
    }

    #[test]
    fn insets_beyond_the_shape_never_turn_it_inside_out() {
        let rect = Rect::from_min_size(Pos2::ZERO, Vec2::new(4.0, 2.0));
        let o = rounded_rect(rect, 1.0, 3);
        for inset in [0.0, 0.5, 1.0, 1.5, 5.0] {
            for p in o.at(inset) {
                assert!(rect.expand(1e-4).contains(p), "inset {inset}: {p:?}");
            }
        }
        assert!(circle(Pos2::ZERO, 1.0, 8)
            .at(3.0)
            .iter()
            .all(|p| *p == Pos2::ZERO));
    }

    #[test]
    fn segments_keep_chords_within_the_tolerance_and_are_the_fewest() {
        for r in [5.0f32, 9.0, 70.0, 210.0] {
            let n = segments_for(r, 0.25);
            let sag = |n: usize| r * (1.0 - (std::f32::consts::PI / n as f32).cos());
            assert!(sag(n) <= 0.25 + 1e-5, "r {r}: {n} points sag {}", sag(n));
            assert!(
                n == 3 || sag(n - 1) > 0.25,
                "r {r}: {} points would do",
                n - 1
            );
        }
        assert_eq!(segments_for(0.1, 0.25), 3);
        assert_eq!(segments_for(f32::NAN, 0.25), 3);
        assert_eq!(segments_for(1e9, 1e-6), 256);
    }
}
