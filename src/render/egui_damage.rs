//! Which pixels of the window a frame must paint again: egui's shapes compared with the last
//! frame's.
//!
//! The window on a CPU rasteriser paints egui into a canvas kept between frames and copies that
//! into the surface, so a frame need only paint where something changed. [`Damage::update`]
//! matches this frame's shapes with the last frame's by the shortest edit script (Myers' diff,
//! the `similar` crate; two shapes match when shape, clip rectangle and transform are equal): a
//! shape the script removes or adds damages the pixels of its bounding rectangle, cut to its
//! clip rectangle and widened by [`MARGIN_PX`] for egui's feathering; a shape that changed is a
//! removal and an addition, so both its old and its new rectangle are damaged. A row of the
//! panel that appears, or a bar that gains a marker, so damages only itself and what changed
//! with it, not every shape after it. Everything is damaged on the first frame, when the size
//! or scale changed, and when the caller says so (new texture data: a glyph added to the font
//! atlas changes pixels no shape comparison sees). The caller adds what changed outside egui
//! (the 3D picture's rectangle when it was drawn again). The rectangles are merged where they
//! overlap or nearly touch, and beyond [`super::pixel_rects::MAX_RECTS`] into their bounding rectangle, so the
//! painter issues few draws.
//!
//! The matched shapes keep their order (an edit script never crosses its matches), so a pixel
//! outside the damage is covered by the same shapes, in the same order, as in the last frame,
//! and painting it again would give the same value: keeping it is exact. A diff that runs past
//! [`DIFF_DEADLINE`] (thousands of shapes all changed) reports what it has not matched as
//! removed and added: more damage, never a wrong pixel.

use std::time::{Duration, Instant};

use std::sync::Arc;

use egui::epaint::{ClippedShape, TextShape};
use egui::{Rect, Shape};
use similar::algorithms::myers::diff_deadline_raw;
use similar::algorithms::DiffHook;

use super::pixel_rects::{add, area, near};

/// Pixels added round each damaged rectangle (feathering, rounding to pixels).
pub const MARGIN_PX: f32 = 2.0;

/// The longest the shapes' diff may take; what it has not matched by then is damaged. The
/// viewer's ~220 shapes take 0.2–1 ms on one core of the CI machine, twice that when the tests
/// share its two cores: 2 ms was too close (the first frame of a drag then damaged the whole
/// window now and then, which a test saw), and a diff this long still costs less than painting
/// everything on a CPU rasteriser.
pub const DIFF_DEADLINE: Duration = Duration::from_millis(10);

/// The last frame's shapes and what they were painted at.
#[derive(Default)]
pub struct Damage {
    last: Vec<ClippedShape>,
    size: [u32; 2],
    pixels_per_point: f32,
}

/// The pixel rectangle (x, y, width, height) round `r` (points), widened by the margin and cut to
/// a `size` target; `None` when empty.
fn to_pixels(r: Rect, pixels_per_point: f32, size: [u32; 2]) -> Option<[u32; 4]> {
    if !r.is_positive() || !r.is_finite() {
        return None;
    }
    let lo =
        |v: f32, max: u32| ((v * pixels_per_point - MARGIN_PX).floor().max(0.0) as u32).min(max);
    let hi =
        |v: f32, max: u32| ((v * pixels_per_point + MARGIN_PX).ceil().max(0.0) as u32).min(max);
    let (x0, y0) = (lo(r.min.x, size[0]), lo(r.min.y, size[1]));
    let (x1, y1) = (hi(r.max.x, size[0]), hi(r.max.y, size[1]));
    (x1 > x0 && y1 > y0).then(|| [x0, y0, x1 - x0, y1 - y0])
}

/// The pixels `shape` can touch.
fn footprint(shape: &ClippedShape, pixels_per_point: f32, size: [u32; 2]) -> Option<[u32; 4]> {
    let bounds = shape.transform_after_tessellation * shape.shape.visual_bounding_rect();
    to_pixels(bounds.intersect(shape.clip_rect), pixels_per_point, size)
}

/// Keeps of `shapes` those that can touch a pixel of `rects` (pixel rectangles of a `size`
/// target at `pixels_per_point`), in their order. A painter that paints only inside `rects` gives
/// the same pixels with the shapes kept as with all of them, since a shape's tessellated mesh lies
/// within its footprint (its bounds cut to its clip rectangle, widened by [`MARGIN_PX`]); egui
/// then tessellates, and the painter's rasteriser bins, only what the damage shows.
pub fn retain_touching(
    shapes: &mut Vec<ClippedShape>,
    rects: &[[u32; 4]],
    pixels_per_point: f32,
    size: [u32; 2],
) {
    shapes.retain(|s| {
        footprint(s, pixels_per_point, size).is_some_and(|f| rects.iter().any(|&r| near(f, r, 0)))
    });
}

/// Pixels [`opaque_interiors`] keeps away from an opaque rectangle's edge: egui's feathering
/// (half a pixel each side of the edge) and rounding the rectangle to pixels.
const INTERIOR_INSET_PX: f32 = 1.5;

/// The pixel rectangles (x, y, width, height; `size` target at `pixels_per_point`) that the
/// opaque filled rectangles among `shapes` cover whole, each with the index of its shape, largest
/// first; rectangles under `min_area` pixels are left out. Painting such a shape gives its pixels
/// its fill colour (or what is painted over it) whatever was there before, so what lies under
/// them need not be reset or drawn. A rounded rectangle gives the two rectangles its corners do
/// not cut (the cross); rotated, blurred, textured or translucent rectangles give none.
pub fn opaque_interiors(
    shapes: &[ClippedShape],
    pixels_per_point: f32,
    size: [u32; 2],
    min_area: u64,
) -> Vec<(usize, [u32; 4])> {
    let mut out = Vec::new();
    for (k, s) in shapes.iter().enumerate() {
        let Shape::Rect(r) = &s.shape else { continue };
        if r.fill.a() != 255
            || r.brush.is_some()
            || r.blur_width != 0.0
            || r.angle != 0.0
            || s.transform_after_tessellation != egui::emath::TSTransform::IDENTITY
        {
            continue;
        }
        let cr = r.corner_radius;
        let radius = f32::from(cr.nw.max(cr.ne).max(cr.sw).max(cr.se));
        let inset = INTERIOR_INSET_PX / pixels_per_point;
        let crosses = [
            r.rect.shrink2(egui::vec2(inset, radius + inset)),
            r.rect.shrink2(egui::vec2(radius + inset, inset)),
        ];
        for (i, c) in crosses.into_iter().enumerate() {
            if i == 1 && radius == 0.0 {
                break;
            }
            let c = c.intersect(s.clip_rect);
            if !c.is_positive() || !c.is_finite() {
                continue;
            }
            // The pixels wholly inside.
            let lo = |v: f32, max: u32| ((v * pixels_per_point).ceil().max(0.0) as u32).min(max);
            let hi = |v: f32, max: u32| ((v * pixels_per_point).floor().max(0.0) as u32).min(max);
            let (x0, y0) = (lo(c.min.x, size[0]), lo(c.min.y, size[1]));
            let (x1, y1) = (hi(c.max.x, size[0]), hi(c.max.y, size[1]));
            if x1 > x0 && y1 > y0 && area([x0, y0, x1 - x0, y1 - y0]) >= min_area {
                out.push((k, [x0, y0, x1 - x0, y1 - y0]));
            }
        }
    }
    out.sort_by_key(|&(_, r)| std::cmp::Reverse(area(r)));
    out
}

/// Collects the footprints of the shapes an edit script removes (from the last frame's) and adds
/// (from this frame's).
struct Footprints<'a> {
    old: &'a [ClippedShape],
    new: &'a [ClippedShape],
    pixels_per_point: f32,
    size: [u32; 2],
    rects: Vec<[u32; 4]>,
}

impl Footprints<'_> {
    fn add_all(&mut self, shapes: &[ClippedShape]) {
        for s in shapes {
            if let Some(r) = footprint(s, self.pixels_per_point, self.size) {
                add(&mut self.rects, r);
            }
        }
    }
}

/// A shape compared as `ClippedShape`'s `==` does, but a text's galley or a mesh held in the
/// same `Arc` as the other's is equal without comparing what it holds (egui keeps the galley of
/// unchanged text; `Arc`'s own `==` compares a galley glyph by glyph, and the diff compares each
/// shape with many others).
struct Same<'a>(&'a ClippedShape);

impl PartialEq for Same<'_> {
    fn eq(&self, other: &Self) -> bool {
        let (a, b) = (self.0, other.0);
        a.clip_rect == b.clip_rect
            && a.transform_after_tessellation == b.transform_after_tessellation
            && same_shape(&a.shape, &b.shape)
    }
}

fn same_shape(a: &Shape, b: &Shape) -> bool {
    match (a, b) {
        (Shape::Text(x), Shape::Text(y)) => {
            // Every field, so that a field egui adds is a compile error here.
            let TextShape {
                pos,
                galley,
                underline,
                fallback_color,
                override_text_color,
                opacity_factor,
                angle,
            } = x;
            *pos == y.pos
                && *underline == y.underline
                && *fallback_color == y.fallback_color
                && *override_text_color == y.override_text_color
                && *opacity_factor == y.opacity_factor
                && *angle == y.angle
                && (Arc::ptr_eq(galley, &y.galley) || galley == &y.galley)
        }
        (Shape::Mesh(x), Shape::Mesh(y)) => Arc::ptr_eq(x, y) || x == y,
        (Shape::Vec(x), Shape::Vec(y)) => {
            x.len() == y.len() && x.iter().zip(y).all(|(p, q)| same_shape(p, q))
        }
        _ => a == b,
    }
}

impl DiffHook for Footprints<'_> {
    type Error = std::convert::Infallible;

    fn delete(&mut self, old_index: usize, old_len: usize, _: usize) -> Result<(), Self::Error> {
        let old = self.old;
        self.add_all(&old[old_index..old_index + old_len]);
        Ok(())
    }

    fn insert(&mut self, _: usize, new_index: usize, new_len: usize) -> Result<(), Self::Error> {
        let new = self.new;
        self.add_all(&new[new_index..new_index + new_len]);
        Ok(())
    }
}

impl Damage {
    /// The pixel rectangles of a `size` target at `pixels_per_point` that `shapes` paint
    /// differently from the last frame's shapes (the whole target when `everything`, or on the
    /// first frame, or at another size or scale); remembers `shapes` for the next frame. The
    /// rectangles do not overlap.
    pub fn update(
        &mut self,
        shapes: &[ClippedShape],
        pixels_per_point: f32,
        size: [u32; 2],
        everything: bool,
    ) -> Vec<[u32; 4]> {
        let comparable =
            !everything && size == self.size && pixels_per_point == self.pixels_per_point;
        let rects = if comparable {
            let mut hook = Footprints {
                old: &self.last,
                new: shapes,
                pixels_per_point,
                size,
                rects: Vec::new(),
            };
            let deadline = Instant::now().checked_add(DIFF_DEADLINE);
            let old: Vec<Same<'_>> = self.last.iter().map(Same).collect();
            let new: Vec<Same<'_>> = shapes.iter().map(Same).collect();
            let Ok(()) = diff_deadline_raw(
                &mut hook,
                old.as_slice(),
                0..old.len(),
                new.as_slice(),
                0..new.len(),
                deadline,
            );
            hook.rects
        } else {
            vec![[0, 0, size[0], size[1]]]
        };
        self.last.clear();
        self.last.extend_from_slice(shapes);
        self.size = size;
        self.pixels_per_point = pixels_per_point;
        rects
    }

    /// Forgets the last frame: the next [`Damage::update`] damages everything.
    pub fn reset(&mut self) {
        self.last.clear();
        self.size = [0, 0];
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use egui::{pos2, Color32, Shape};

    fn rect_shape(x: f32, color: Color32) -> ClippedShape {
        ClippedShape {
            clip_rect: Rect::from_min_max(pos2(0.0, 0.0), pos2(100.0, 100.0)),
            shape: Shape::rect_filled(
                Rect::from_min_max(pos2(x, 10.0), pos2(x + 10.0, 20.0)),
                0.0,
                color,
            ),
            transform_after_tessellation: egui::emath::TSTransform::IDENTITY,
        }
    }

    /// The fast comparison agrees with `ClippedShape`'s `==`: a galley or a mesh in another
    /// `Arc` with the same contents is equal, other contents are not.
    #[test]
    fn shapes_in_other_arcs_compare_by_what_they_hold() {
        let ctx = egui::Context::default();
        let mut output = ctx.run_ui(egui::RawInput::default(), |ui| {
            let font = egui::FontId::proportional(12.0);
            let text = |t: &str| {
                let galley =
                    ui.painter()
                        .layout_no_wrap(t.to_owned(), font.clone(), Color32::WHITE);
                // A copy in its own Arc, as a galley laid out again would be.
                let copy = Arc::new((*galley).clone());
                (
                    Shape::galley(pos2(1.0, 2.0), galley, Color32::WHITE),
                    Shape::galley(pos2(1.0, 2.0), copy, Color32::WHITE),
                )
            };
            let clip = |shape: Shape| ClippedShape {
                clip_rect: Rect::from_min_max(pos2(0.0, 0.0), pos2(100.0, 100.0)),
                shape,
                transform_after_tessellation: egui::emath::TSTransform::IDENTITY,
            };
            let (a, a_copy) = text("cable 1");
            let (b, _) = text("cable 2");
            let mut mesh = egui::Mesh::default();
            mesh.colored_vertex(pos2(0.0, 0.0), Color32::RED);
            let m = Shape::mesh(mesh.clone());
            let m_copy = Shape::mesh(mesh.clone());
            mesh.colored_vertex(pos2(1.0, 0.0), Color32::RED);
            let m_other = Shape::mesh(mesh);
            let shapes = [a, a_copy, b, m, m_copy, m_other];
            for p in &shapes {
                for q in &shapes {
                    let (p, q) = (clip(p.clone()), clip(q.clone()));
                    assert_eq!(
                        Same(&p) == Same(&q),
                        p == q,
                        "{:?} / {:?}",
                        p.shape,
                        q.shape
                    );
                }
                let v = clip(Shape::Vec(vec![p.clone(), shapes[2].clone()]));
                let w = clip(Shape::Vec(vec![p.clone(), shapes[2].clone()]));
                assert!(Same(&v) == Same(&w));
            }
            // The copies really are other Arcs that compare equal.
            assert!(clip(shapes[0].clone()) == clip(shapes[1].clone()));
            assert!(clip(shapes[3].clone()) == clip(shapes[4].clone()));
            assert!(clip(shapes[0].clone()) != clip(shapes[2].clone()));
        });
        // The font atlas egui made: nothing here uploads it.
        output.textures_delta.clear();
    }

    #[test]
    fn only_what_changed_is_damaged() {
        let mut d = Damage::default();
        let a = vec![
            rect_shape(10.0, Color32::RED),
            rect_shape(50.0, Color32::RED),
        ];
        // First frame: everything.
        assert_eq!(d.update(&a, 1.0, [100, 100], false), vec![[0, 0, 100, 100]]);
        // The same shapes: nothing.
        assert!(d.update(&a, 1.0, [100, 100], false).is_empty());
        // The second recoloured: its rectangle, widened by the margin.
        let b = vec![
            rect_shape(10.0, Color32::RED),
            rect_shape(50.0, Color32::BLUE),
        ];
        assert_eq!(d.update(&b, 1.0, [100, 100], false), vec![[48, 8, 14, 14]]);
        // The second moved: where it was and where it is now, merged as they overlap.
        let c = vec![
            rect_shape(10.0, Color32::RED),
            rect_shape(55.0, Color32::BLUE),
        ];
        assert_eq!(d.update(&c, 1.0, [100, 100], false), vec![[48, 8, 19, 14]]);
        // Twice the scale, another size, or new texture data: everything.
        assert_eq!(d.update(&c, 2.0, [100, 100], false), vec![[0, 0, 100, 100]]);
        assert_eq!(d.update(&c, 2.0, [90, 100], false), vec![[0, 0, 90, 100]]);
        assert_eq!(d.update(&c, 2.0, [90, 100], true), vec![[0, 0, 90, 100]]);
        assert!(d.update(&c, 2.0, [90, 100], false).is_empty());
        d.reset();
        assert_eq!(d.update(&c, 2.0, [90, 100], false), vec![[0, 0, 90, 100]]);
    }

    #[test]
    fn a_shape_added_or_removed_damages_only_itself() {
        let mut d = Damage::default();
        let a = vec![
            rect_shape(10.0, Color32::RED),
            rect_shape(50.0, Color32::RED),
        ];
        d.update(&a, 1.0, [100, 100], false);
        // One added between the two (every later shape shifted by one index): its rectangle.
        let b = vec![
            rect_shape(10.0, Color32::RED),
            rect_shape(30.0, Color32::GREEN),
            rect_shape(50.0, Color32::RED),
        ];
        assert_eq!(d.update(&b, 1.0, [100, 100], false), vec![[28, 8, 14, 14]]);
        // The first removed: where it was.
        assert_eq!(
            d.update(&b[1..], 1.0, [100, 100], false),
            vec![[8, 8, 14, 14]]
        );
        // Its order swapped with the next: both (the one painted last changed).
        let c = vec![b[2].clone(), b[1].clone()];
        assert_eq!(d.update(&c, 1.0, [100, 100], false).len(), 1);
    }

    /// Rectangles from a small set of places and colours, so that equal shapes recur.
    fn shapes_of(codes: &[u8]) -> Vec<ClippedShape> {
        codes
            .iter()
            .map(|&c| {
                let x = f32::from(c % 8) * 11.0;
                let color = [Color32::RED, Color32::GREEN, Color32::BLUE][usize::from(c / 8) % 3];
                rect_shape(x, color)
            })
            .collect()
    }

    proptest::proptest! {
        /// Exactness: every pixel outside the damage is covered by the same shapes, in the same
        /// order, in both frames, whatever was added, removed, changed or reordered.
        #[test]
        fn pixels_outside_the_damage_see_the_same_shapes(
            old in proptest::collection::vec(0u8..24, 0..30),
            new in proptest::collection::vec(0u8..24, 0..30),
        ) {
            let (old, new) = (shapes_of(&old), shapes_of(&new));
            let mut d = Damage::default();
            d.update(&old, 1.0, [100, 30], false);
            let rects = d.update(&new, 1.0, [100, 30], false);
            let inside = |r: [u32; 4], x: u32, y: u32| {
                x >= r[0] && x < r[0] + r[2] && y >= r[1] && y < r[1] + r[3]
            };
            let covering = |shapes: &[ClippedShape], x: u32, y: u32| -> Vec<ClippedShape> {
                shapes
                    .iter()
                    .filter(|s| footprint(s, 1.0, [100, 30]).is_some_and(|r| inside(r, x, y)))
                    .cloned()
                    .collect()
            };
            for y in 0..30 {
                for x in 0..100 {
                    if !rects.iter().any(|&r| inside(r, x, y)) {
                        proptest::prop_assert!(covering(&old, x, y) == covering(&new, x, y));
                    }
                }
            }
        }
    }

    #[test]
    fn a_shape_is_cut_to_its_clip_rectangle() {
        let mut d = Damage::default();
        let mut s = rect_shape(10.0, Color32::RED);
        d.update(std::slice::from_ref(&s), 1.0, [200, 200], false);
        s.clip_rect = Rect::from_min_max(pos2(0.0, 0.0), pos2(15.0, 15.0));
        // Old: the whole rectangle (8..22); new: cut at 15 (+ margin).
        assert_eq!(
            d.update(std::slice::from_ref(&s), 1.0, [200, 200], false),
            vec![[8, 8, 14, 14]]
        );
        s.shape = Shape::rect_filled(
            Rect::from_min_max(pos2(30.0, 30.0), pos2(40.0, 40.0)),
            0.0,
            Color32::RED,
        );
        // Outside its clip rectangle: it paints nothing, and what it was is damaged.
        assert_eq!(
            d.update(std::slice::from_ref(&s), 1.0, [200, 200], false),
            vec![[8, 8, 9, 9]]
        );
    }

    /// Only the shapes whose footprint (with the margin) meets a rectangle stay, in their order.
    #[test]
    fn only_shapes_that_reach_the_damage_are_kept() {
        let shapes: Vec<ClippedShape> = [10.0, 30.0, 50.0, 70.0]
            .into_iter()
            .map(|x| rect_shape(x, Color32::RED))
            .collect();
        let mut kept = shapes.clone();
        // Pixels 41..45 are within the margin of the rectangle at 30..40, not of the one at 50.
        retain_touching(
            &mut kept,
            &[[41, 0, 4, 100], [75, 15, 2, 2]],
            1.0,
            [100, 100],
        );
        assert_eq!(kept, vec![shapes[1].clone(), shapes[3].clone()]);
        // Clipped away entirely: dropped wherever the damage is.
        let mut hidden = vec![rect_shape(10.0, Color32::RED)];
        hidden[0].clip_rect = Rect::from_min_max(pos2(80.0, 80.0), pos2(90.0, 90.0));
        retain_touching(&mut hidden, &[[0, 0, 100, 100]], 1.0, [100, 100]);
        assert!(hidden.is_empty());
    }
}
