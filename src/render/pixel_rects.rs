//! Pixel rectangles `[x, y, width, height]` (integers, the top-left pixel first) and lists of
//! them that never overlap: what a frame repaints.
//!
//! [`add`] keeps a list free of overlaps by merging a new rectangle with every one it overlaps
//! or nearly touches (within 4 pixels: two draws cost more than the few pixels between them), and
//! keeps it short: beyond [`MAX_RECTS`] the two rectangles whose bounding rectangle wastes the
//! fewest pixels are merged. Both the window's egui damage ([`super::egui_damage`]) and the 3D
//! picture's change ([`super::renderer::Renderer::change`]) are such lists.

/// At most this many separate rectangles; beyond, the two whose bounding rectangle adds the least
/// area are merged.
pub const MAX_RECTS: usize = 16;

/// The overlap of two pixel rectangles, if they overlap.
pub fn intersect(a: [u32; 4], b: [u32; 4]) -> Option<[u32; 4]> {
    let x0 = a[0].max(b[0]);
    let y0 = a[1].max(b[1]);
    let x1 = (a[0] + a[2]).min(b[0] + b[2]);
    let y1 = (a[1] + a[3]).min(b[1] + b[3]);
    (x1 > x0 && y1 > y0).then(|| [x0, y0, x1 - x0, y1 - y0])
}

/// Whether two pixel rectangles overlap or lie within `gap` pixels of each other.
pub fn near(a: [u32; 4], b: [u32; 4], gap: u32) -> bool {
    a[0] <= b[0] + b[2] + gap
        && b[0] <= a[0] + a[2] + gap
        && a[1] <= b[1] + b[3] + gap
        && b[1] <= a[1] + a[3] + gap
}

/// The bounding rectangle of two pixel rectangles.
pub fn union(a: [u32; 4], b: [u32; 4]) -> [u32; 4] {
    let x0 = a[0].min(b[0]);
    let y0 = a[1].min(b[1]);
    let x1 = (a[0] + a[2]).max(b[0] + b[2]);
    let y1 = (a[1] + a[3]).max(b[1] + b[3]);
    [x0, y0, x1 - x0, y1 - y0]
}

/// The number of pixels of `r`.
pub fn area(r: [u32; 4]) -> u64 {
    u64::from(r[2]) * u64::from(r[3])
}

/// Adds `r` to `rects`, merging it with every rectangle it overlaps or nearly touches (so the
/// list never holds two rectangles that overlap); beyond [`MAX_RECTS`], the two rectangles whose
/// bounding rectangle covers the least area besides their own are merged (and that with any it
/// then meets).
pub fn add(rects: &mut Vec<[u32; 4]>, r: [u32; 4]) {
    insert(rects, r, Some(4));
}

/// [`add`], but `r` is merged only with the rectangles it overlaps: rectangles that touch stay
/// apart (a staircase of tiles along a diagonal line stays one, not its bounding rectangle)
/// until the list is too long.
pub fn add_apart(rects: &mut Vec<[u32; 4]>, r: [u32; 4]) {
    insert(rects, r, None);
}

/// Adds `r`, merging it with the rectangles within `gap` pixels of it (`None`: that overlap it),
/// then the cheapest pairs while the list is too long.
fn insert(rects: &mut Vec<[u32; 4]>, r: [u32; 4], gap: Option<u32>) {
    let meets = |q: [u32; 4], r: [u32; 4]| match gap {
        Some(g) => near(q, r, g),
        None => intersect(q, r).is_some(),
    };
    let mut r = r;
    while let Some(k) = rects.iter().position(|&q| meets(q, r)) {
        r = union(r, rects.swap_remove(k));
    }
    rects.push(r);
    if rects.len() > MAX_RECTS {
        let mut best = (u64::MAX, 0, 1);
        for i in 0..rects.len() {
            for j in i + 1..rects.len() {
                let waste =
                    area(union(rects[i], rects[j])).saturating_sub(area(rects[i]) + area(rects[j]));
                if waste < best.0 {
                    best = (waste, i, j);
                }
            }
        }
        let (_, i, j) = best;
        let b = rects.swap_remove(j);
        let a = rects.swap_remove(i);
        insert(rects, union(a, b), gap);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn added_rectangles_never_overlap_and_stay_few() {
        let mut rects = Vec::new();
        for k in 0..40u32 {
            add(
                &mut rects,
                [(k * 37) % 300, (k * 53) % 200, 5 + k % 7, 6 + k % 5],
            );
            assert!(rects.len() <= MAX_RECTS);
            for (i, a) in rects.iter().enumerate() {
                for b in &rects[i + 1..] {
                    assert!(!near(*a, *b, 0), "{a:?} and {b:?} overlap");
                }
            }
        }
        // Every added rectangle stays covered.
        for k in 0..40u32 {
            let r = [(k * 37) % 300, (k * 53) % 200, 5 + k % 7, 6 + k % 5];
            assert!(
                rects.iter().any(|q| union(*q, r) == *q),
                "{r:?} not covered by {rects:?}"
            );
        }
    }

    #[test]
    fn rectangles_added_apart_stay_apart_until_there_are_too_many() {
        let mut rects = Vec::new();
        // A staircase of touching tiles: kept as they are.
        for k in 0..6u32 {
            add_apart(&mut rects, [16 * k, 16 * k, 16, 16]);
        }
        assert_eq!(rects.len(), 6);
        // One over two of them: merged with those.
        add_apart(&mut rects, [20, 20, 16, 16]);
        assert_eq!(rects.len(), 5);
        assert!(rects.contains(&[16, 16, 32, 32]));
        // Beyond the limit: never more, never overlapping, every tile covered.
        for k in 0..40u32 {
            add_apart(&mut rects, [16 * k, 200 + 16 * (k % 3), 16, 16]);
            assert!(rects.len() <= MAX_RECTS);
            for (i, a) in rects.iter().enumerate() {
                for b in &rects[i + 1..] {
                    assert!(intersect(*a, *b).is_none(), "{a:?} and {b:?} overlap");
                }
            }
        }
        for k in 0..40u32 {
            let r = [16 * k, 200 + 16 * (k % 3), 16, 16];
            assert!(rects.iter().any(|q| union(*q, r) == *q));
        }
    }
}
