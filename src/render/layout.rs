//! Where the overlays of the 3D view go, so that none ever covers another.
//!
//! [`OverlayLayout::for_viewport`] is a pure function of the view's rectangle (points): it reserves
//! one rectangle per overlay, in two columns with a [`MARGIN`] at the view's edges and a [`GAP`]
//! between neighbours. The right column ([`RIGHT_W`] wide) holds the colour bar at the top and the
//! view cube at the bottom; the left column (the rest of the width) holds the verdict banner at
//! the top, the F3 frame-time text under it and the status line at the bottom. Heights are fixed
//! or proportional to the view's height and shrink, in order of importance, when the view is
//! short: the frame-time text and then the view cube are left out (`None`) rather than overlap.
//! Each overlay draws only inside its rectangle (wrapping, eliding or dropping lines that do not
//! fit), and the cable numbers avoid every rectangle drawn, so nothing overlaps at any size; the
//! unit tests check the rectangles at the usual window sizes and over a sweep of sizes.

use egui::{Pos2, Rect, Vec2};

/// Space between the view's edges and the overlays, points.
pub const MARGIN: f32 = 12.0;
/// Space between two overlays, points.
pub const GAP: f32 = 8.0;
/// Width of the right column (colour bar, view cube), points.
pub const RIGHT_W: f32 = 100.0;
/// Height of the view cube's rectangle (the cube and its projection button), points.
pub const CUBE_H: f32 = 112.0;
/// Height of the verdict banner's rectangle: four lines of text, points.
pub const BANNER_H: f32 = 82.0;
/// Least height of the frame-time text's rectangle (its first lines), points.
pub const STATS_MIN_H: f32 = 48.0;
/// Height the frame-time text takes at most (all its lines), points.
pub const STATS_H: f32 = 104.0;
/// Least height of the colour bar's rectangle, points.
pub const COLOR_BAR_MIN_H: f32 = 120.0;

/// The rectangles reserved for the overlays of a 3D view, points (screen coordinates).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OverlayLayout {
    /// The view itself.
    pub viewport: Rect,
    /// The verdict banner (top left).
    pub banner: Rect,
    /// The F3 frame-time text (under the banner), when there is room.
    pub stats: Option<Rect>,
    /// The colour bar with its title and ticks (top right).
    pub color_bar: Rect,
    /// The view cube (bottom right), when there is room.
    pub view_cube: Option<Rect>,
    /// The status line (bottom left).
    pub status: Rect,
}

impl OverlayLayout {
    /// The layout for a 3D view covering `viewport`.
    pub fn for_viewport(viewport: Rect) -> Self {
        let (w, h) = (viewport.width().max(1.0), viewport.height().max(1.0));
        let o = viewport.min;
        let right_w = RIGHT_W.min(0.4 * w);
        let left_w = (w - 2.0 * MARGIN - GAP - right_w).max(1.0);
        let inner_h = (h - 2.0 * MARGIN).max(1.0);
        let at = |x: f32, y: f32, w: f32, h: f32| {
            Rect::from_min_size(o + Vec2::new(x, y), Vec2::new(w.max(0.0), h.max(0.0)))
        };
        // Left column: banner at the top, status at the bottom, the frame times between them.
        let banner_h = BANNER_H.min(0.25 * inner_h);
        let status_h = (0.3 * h).clamp(60.0, 170.0).min(0.4 * inner_h);
        let banner = at(MARGIN, MARGIN, left_w, banner_h);
        let status = at(MARGIN, h - MARGIN - status_h, left_w, status_h);
        let between = status.top() - GAP - (banner.bottom() + GAP);
        let stats = (between >= STATS_MIN_H).then(|| {
            at(
                MARGIN,
                banner_h + MARGIN + GAP,
                left_w,
                between.min(STATS_H),
            )
        });
        // Right column: the colour bar at the top (as tall as it would be alone), the cube under
        // it where it fits.
        let x = w - MARGIN - right_w;
        let bar_alone = (0.42 * h).clamp(80.0, 320.0) + 47.0;
        let cube_fits = inner_h >= COLOR_BAR_MIN_H + GAP + CUBE_H;
        let bar_h = if cube_fits {
            bar_alone.min(inner_h - GAP - CUBE_H)
        } else {
            bar_alone.min(inner_h)
        };
        let color_bar = at(x, MARGIN, right_w, bar_h);
        let view_cube = cube_fits.then(|| at(x, h - MARGIN - CUBE_H, right_w, CUBE_H));
        Self {
            viewport,
            banner,
            stats,
            color_bar,
            view_cube,
            status,
        }
    }

    /// Every rectangle reserved.
    pub fn rects(&self) -> Vec<Rect> {
        [
            Some(self.banner),
            self.stats,
            Some(self.color_bar),
            self.view_cube,
            Some(self.status),
        ]
        .into_iter()
        .flatten()
        .collect()
    }
}

/// The part of `rect` a panel of `size` takes when anchored at `anchor` (0 or 1 per axis: left or
/// right, top or bottom), never larger than `rect`.
pub fn anchored(rect: Rect, size: Vec2, anchor: Vec2) -> Rect {
    let size = size.min(rect.size());
    let min = Pos2::new(
        rect.left() + anchor.x * (rect.width() - size.x),
        rect.top() + anchor.y * (rect.height() - size.y),
    );
    Rect::from_min_size(min, size)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The side panel's default width, points (`ui::PANEL_WIDTH`; the render module cannot see it).
    const PANEL: f32 = 370.0;

    fn check(viewport: Rect) -> OverlayLayout {
        let l = OverlayLayout::for_viewport(viewport);
        let rects = l.rects();
        for (i, a) in rects.iter().enumerate() {
            assert!(a.is_positive(), "{viewport:?}: empty {a:?}");
            assert!(
                viewport.shrink(MARGIN - 0.01).contains_rect(*a),
                "{viewport:?}: {a:?} leaves the view"
            );
            for b in &rects[i + 1..] {
                assert!(
                    !a.expand(0.5 * GAP - 0.01)
                        .intersects(b.expand(0.5 * GAP - 0.01)),
                    "{viewport:?}: {a:?} and {b:?} overlap"
                );
            }
        }
        l
    }

    #[test]
    fn overlays_never_overlap_at_the_usual_window_sizes() {
        for (w, h) in [
            (800.0, 600.0),
            (1024.0, 640.0),
            (1280.0, 800.0),
            (1920.0, 1080.0),
        ] {
            // The whole picture (a snapshot), and the 3D view beside the side panel (the window).
            for viewport in [
                Rect::from_min_size(Pos2::ZERO, Vec2::new(w, h)),
                Rect::from_min_size(Pos2::new(PANEL, 0.0), Vec2::new(w - PANEL, h)),
            ] {
                let l = check(viewport);
                assert!(l.stats.is_some() && l.view_cube.is_some(), "{viewport:?}");
                // The colour bar keeps the size it has alone (the snapshots' legend).
                let alone = (0.42 * h).clamp(80.0, 320.0) + 47.0;
                assert_eq!(l.color_bar.height(), alone, "{viewport:?}");
                assert!(l.banner.width() >= 280.0, "{viewport:?}: {:?}", l.banner);
            }
        }
    }

    #[test]
    fn overlays_never_overlap_at_any_size() {
        // Down to a view of 120 × 120 points (a timeline under the view makes it short), and
        // offset as the 3D view is in the window.
        let mut w = 120.0;
        while w <= 2600.0 {
            let mut h = 120.0;
            while h <= 1600.0 {
                check(Rect::from_min_size(Pos2::new(PANEL, 31.0), Vec2::new(w, h)));
                h += 37.0;
            }
            w += 41.0;
        }
    }

    #[test]
    fn a_panel_anchors_inside_its_rectangle() {
        let r = Rect::from_min_size(Pos2::new(10.0, 20.0), Vec2::new(100.0, 50.0));
        let a = anchored(r, Vec2::new(40.0, 10.0), Vec2::new(1.0, 0.0));
        assert_eq!(
            a,
            Rect::from_min_size(Pos2::new(70.0, 20.0), Vec2::new(40.0, 10.0))
        );
        let b = anchored(r, Vec2::new(400.0, 10.0), Vec2::new(0.0, 1.0));
        assert_eq!(
            b,
            Rect::from_min_size(Pos2::new(10.0, 60.0), Vec2::new(100.0, 10.0))
        );
    }
}
