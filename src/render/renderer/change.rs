//! Where a picture differs from the one the renderer drew before it: the pixels a window that
//! keeps its last frame must show again.
//!
//! A pixel's colour comes from the fragments that cover it, drawn in the draw list's order, and
//! from the globals (camera, size, light, floor, background) every shader reads. So when the
//! globals, the edge filter, the draw list's pipelines, meshes and ranges, and the uploaded meshes
//! (workspace surface, obstacles) are those of the last picture, a pixel can only change where an
//! instance that changed covered it before or covers it now. [`Shown`] keeps what a picture showed;
//! [`Shown::change`] compares it with this frame's and bounds each changed instance, before and
//! after, on screen: the eight corners of its unit mesh's bounding box (`MeshKind::unit_box`)
//! projected, their bounding
//! rectangle widened by [`MARGIN_PX`]. A perspective projection maps a box in front of the eye onto
//! the convex hull of its projected corners, so the rectangle holds every pixel the instance can
//! cover. A cable is long and thin and runs diagonally across the view; its one rectangle would be
//! most of the view, so a cylinder or a cone is bounded in pieces along its axis, each at most
//! [`PIECE_PX`] long on screen. The pieces overlap where they meet, so their rectangles
//! are rounded out to tiles ([`TILE_PX`]) and the tiles' rows collected into rectangles that do
//! not overlap (a staircase along a cable), merged only when there are too many
//! ([`crate::render::pixel_rects::add_apart`]). Anything it cannot bound this way (a corner
//! behind the eye, a changed surface or obstacle mesh, another draw list) changes everything.

use glam::{Mat4, Vec3, Vec4};

use super::{Draw, Globals, Instance, MeshKind, Renderer};
use crate::render::pixel_rects;

/// Pixels round an instance's projected bounds that it may still change: rasterisation's
/// rounding (one), and the edge filter's reach (two: it loads the four diagonal neighbours and
/// takes two bilinear samples within a pixel of the centre).
pub const MARGIN_PX: f32 = 3.0;

/// The longest piece of a cylinder or a cone bounded by one rectangle, pixels on screen.
pub const PIECE_PX: f32 = 48.0;

/// At most this many pieces to one cylinder or cone.
const MAX_PIECES: u32 = 64;

/// The pieces' rectangles are rounded out to tiles this many pixels a side, so that the pieces
/// of a cable, which overlap where they meet, give a staircase of tiles along it and not its
/// bounding rectangle.
pub const TILE_PX: u32 = 16;

/// Where the last picture may differ from the one drawn before it ([`super::Renderer::change`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PictureChange<'a> {
    /// Any pixel may differ (the first picture, another camera or size, a change it cannot
    /// bound).
    Everything,
    /// Only pixels inside these rectangles (x, y, width, height; none overlapping) may differ.
    /// None: the same picture.
    Within(&'a [[u32; 4]]),
}

impl PictureChange<'_> {
    /// The same picture as before.
    pub const NOTHING: PictureChange<'static> = PictureChange::Within(&[]);
}

/// What a picture showed: everything its pixels depend on.
#[derive(Clone, Default, PartialEq)]
pub(super) struct Shown {
    /// The uniforms every shader read (`None`: nothing drawn yet).
    pub globals: Option<Globals>,
    /// Whether the edge filter ran.
    pub filter: bool,
    /// The draw list: pipeline, unit mesh and instance range of each draw.
    pub draws: Vec<Draw>,
    /// Every instance, the obstacles' last.
    pub instances: Vec<Instance>,
    /// The uploaded meshes drawn (workspace surface, obstacles), by address.
    pub meshes: Vec<usize>,
}

impl Shown {
    /// The pixel rectangles of a `size` picture where `now` may differ from `self`, the last
    /// picture; `None` when any pixel may.
    pub fn change(&self, now: &Shown, size: [u32; 2]) -> Option<Vec<[u32; 4]>> {
        let globals = now.globals?;
        if self.globals != now.globals
            || self.filter != now.filter
            || self.draws != now.draws
            || self.meshes != now.meshes
            || self.instances.len() != now.instances.len()
        {
            return None;
        }
        let clip_from_world = Mat4::from_cols_array_2d(&globals.clip_from_world);
        let mut drawn = vec![false; now.instances.len()];
        let mut pieces = Vec::new();
        for &(_, kind, start, end) in &now.draws {
            let range = start as usize..end as usize;
            let (old, new) = (
                self.instances.get(range.clone())?,
                now.instances.get(range.clone())?,
            );
            drawn.get_mut(range)?.fill(true);
            for (old, new) in old.iter().zip(new).filter(|(a, b)| a != b) {
                for inst in [old, new] {
                    footprint(kind, inst, clip_from_world, size, &mut pieces)?;
                }
            }
        }
        // Instances outside the draw list (the obstacles' meshes) are not unit meshes.
        let unbounded = drawn
            .iter()
            .zip(self.instances.iter().zip(&now.instances))
            .any(|(&drawn, (a, b))| !drawn && a != b);
        (!unbounded).then(|| tiled(&pieces, size))
    }
}

impl Renderer {
    /// Remembers what this frame's picture shows and where it differs from the last one.
    pub(super) fn record_shown(&mut self, globals: Globals, filter: bool, size: [u32; 2]) {
        let now = &mut self.showing;
        now.globals = Some(globals);
        now.filter = filter;
        now.draws.clear();
        now.draws.extend_from_slice(&self.draws[..self.n_draws]);
        now.instances.clone_from(&self.scratch);
        // By address: the renderer holds each mesh it drew until the next frame, so a new mesh
        // never has the address of the one it replaces.
        now.meshes.clear();
        now.meshes.extend(
            self.surface
                .iter()
                .map(|(m, _)| std::sync::Arc::as_ptr(m) as usize),
        );
        now.meshes.extend(
            self.room_meshes
                .iter()
                .map(|(m, _)| std::sync::Arc::as_ptr(m) as usize),
        );
        self.change = self.shown.change(now, size);
        std::mem::swap(&mut self.shown, &mut self.showing);
    }
}

/// The tiles ([`TILE_PX`]) that `pieces` (pixel rectangles of a `size` picture) meet, as
/// rectangles that do not overlap: each row's runs of tiles, a run carried down while the next
/// row has the same; merged when there are too many ([`pixel_rects::add_apart`]).
fn tiled(pieces: &[[u32; 4]], size: [u32; 2]) -> Vec<[u32; 4]> {
    let (cols, rows) = (size[0].div_ceil(TILE_PX), size[1].div_ceil(TILE_PX));
    let mut on = vec![false; (cols * rows) as usize];
    for &[x, y, w, h] in pieces.iter().filter(|r| r[2] > 0 && r[3] > 0) {
        for ty in y / TILE_PX..=((y + h - 1) / TILE_PX).min(rows - 1) {
            for tx in x / TILE_PX..=((x + w - 1) / TILE_PX).min(cols - 1) {
                on[(ty * cols + tx) as usize] = true;
            }
        }
    }
    // In tiles: x, y, width, height.
    let mut done: Vec<[u32; 4]> = Vec::new();
    let mut open: Vec<[u32; 4]> = Vec::new();
    for ty in 0..rows {
        let row = &on[(ty * cols) as usize..((ty + 1) * cols) as usize];
        let mut next = Vec::new();
        let mut tx = 0;
        while tx < cols {
            if !row[tx as usize] {
                tx += 1;
                continue;
            }
            let x0 = tx;
            while tx < cols && row[tx as usize] {
                tx += 1;
            }
            match open.iter().position(|o| o[0] == x0 && o[2] == tx - x0) {
                Some(k) => {
                    let mut o = open.swap_remove(k);
                    o[3] += 1;
                    next.push(o);
                }
                None => next.push([x0, ty, tx - x0, 1]),
            }
        }
        done.append(&mut open);
        open = next;
    }
    done.append(&mut open);
    let mut rects = Vec::new();
    for [x, y, w, h] in done {
        let (x0, y0) = (x * TILE_PX, y * TILE_PX);
        let (x1, y1) = (
            ((x + w) * TILE_PX).min(size[0]),
            ((y + h) * TILE_PX).min(size[1]),
        );
        pixel_rects::add_apart(&mut rects, [x0, y0, x1 - x0, y1 - y0]);
    }
    rects
}

/// A point of model space in pixels of a `size` picture (x right, y down); `None` behind the
/// eye.
fn to_pixels(clip_from_model: Mat4, p: Vec3, size: [u32; 2]) -> Option<[f32; 2]> {
    let c: Vec4 = clip_from_model * p.extend(1.0);
    if c.w <= 1e-6 || !c.is_finite() {
        return None;
    }
    let (x, y) = (c.x / c.w, c.y / c.w);
    Some([
        (x + 1.0) * 0.5 * size[0] as f32,
        (1.0 - y) * 0.5 * size[1] as f32,
    ])
}

/// Pushes rectangles that hold every pixel `inst` of `kind` covers onto `rects`; `None` when it
/// cannot be bounded.
fn footprint(
    kind: MeshKind,
    inst: &Instance,
    clip_from_world: Mat4,
    size: [u32; 2],
    rects: &mut Vec<[u32; 4]>,
) -> Option<()> {
    let (center, half) = kind.unit_box()?;
    let m = clip_from_world * Mat4::from_cols_array_2d(&inst.model);
    let lo = center - half;
    let hi = center + half;
    let pieces = match kind {
        MeshKind::Cylinder | MeshKind::CoarseCylinder | MeshKind::Cone => {
            let [a, b] = [lo.z, hi.z].map(|z| to_pixels(m, Vec3::new(0.0, 0.0, z), size));
            let (a, b) = (a?, b?);
            let len = (a[0] - b[0]).hypot(a[1] - b[1]);
            ((len / PIECE_PX).ceil() as u32).clamp(1, MAX_PIECES)
        }
        _ => 1,
    };
    for k in 0..pieces {
        let z0 = lo.z + (hi.z - lo.z) * k as f32 / pieces as f32;
        let z1 = lo.z + (hi.z - lo.z) * (k + 1) as f32 / pieces as f32;
        let (mut x0, mut y0, mut x1, mut y1) = (f32::MAX, f32::MAX, f32::MIN, f32::MIN);
        for c in 0..8 {
            let p = Vec3::new(
                if c & 1 == 0 { lo.x } else { hi.x },
                if c & 2 == 0 { lo.y } else { hi.y },
                if c & 4 == 0 { z0 } else { z1 },
            );
            let [x, y] = to_pixels(m, p, size)?;
            (x0, y0, x1, y1) = (x0.min(x), y0.min(y), x1.max(x), y1.max(y));
        }
        let clamp = |v: f32, max: u32| v.clamp(0.0, max as f32) as u32;
        let (px0, py0) = (
            clamp((x0 - MARGIN_PX).floor(), size[0]),
            clamp((y0 - MARGIN_PX).floor(), size[1]),
        );
        let (px1, py1) = (
            clamp((x1 + MARGIN_PX).ceil(), size[0]),
            clamp((y1 + MARGIN_PX).ceil(), size[1]),
        );
        if px1 > px0 && py1 > py0 {
            rects.push([px0, py0, px1 - px0, py1 - py0]);
        }
    }
    Some(())
}

#[cfg(test)]
mod tests {
    use super::super::Pipe;
    use super::*;
    use bytemuck::Zeroable;
    use glam::Quat;

    const SIZE: [u32; 2] = [640, 480];

    /// A picture of a camera at (0, -6, 2) looking at the origin, with `instances` drawn as
    /// `draws`.
    fn shown(instances: Vec<Instance>, draws: Vec<Draw>) -> Shown {
        let view = Mat4::look_at_rh(Vec3::new(0.0, -6.0, 2.0), Vec3::ZERO, Vec3::Z);
        let proj = Mat4::perspective_rh(0.8, 640.0 / 480.0, 0.05, 100.0);
        let mut globals = Globals::zeroed();
        globals.clip_from_world = (proj * view).to_cols_array_2d();
        Shown {
            globals: Some(globals),
            filter: true,
            draws,
            instances,
            meshes: Vec::new(),
        }
    }

    fn cube(at: Vec3) -> Instance {
        Instance::new(
            at,
            Quat::IDENTITY,
            Vec3::splat(0.3),
            [200, 0, 0, 255],
            1.0,
            0.0,
        )
    }

    fn inside(rects: &[[u32; 4]], p: [f32; 2]) -> bool {
        rects.iter().any(|r| {
            p[0] >= r[0] as f32
                && p[0] <= (r[0] + r[2]) as f32
                && p[1] >= r[1] as f32
                && p[1] <= (r[1] + r[3]) as f32
        })
    }

    fn area(rects: &[[u32; 4]]) -> u32 {
        rects.iter().map(|r| r[2] * r[3]).sum()
    }

    #[test]
    fn nothing_changed_names_no_pixel_and_a_new_camera_every_pixel() {
        let draws = vec![(Pipe::Lit, MeshKind::Cube, 0, 1)];
        let a = shown(vec![cube(Vec3::ZERO)], draws.clone());
        assert_eq!(a.change(&a.clone(), SIZE), Some(vec![]));
        let mut b = a.clone();
        b.globals.as_mut().expect("set").eye = [1.0, 0.0, 0.0, 1.0];
        assert_eq!(a.change(&b, SIZE), None);
        let mut c = a.clone();
        c.filter = false;
        assert_eq!(a.change(&c, SIZE), None);
        let d = shown(
            vec![cube(Vec3::ZERO)],
            vec![(Pipe::Ghost, MeshKind::Cube, 0, 1)],
        );
        assert_eq!(a.change(&d, SIZE), None, "another draw list");
        assert_eq!(Shown::default().change(&a, SIZE), None, "the first picture");
    }

    /// A cube moved: every vertex of its mesh, before and after, projects inside the rectangles,
    /// which leave most of the picture out.
    #[test]
    fn a_moved_cube_names_where_it_was_and_where_it_is() {
        let draws = vec![(Pipe::Lit, MeshKind::Cube, 0, 2)];
        let still = cube(Vec3::new(-1.0, 0.0, 0.5));
        let (from, to) = (Vec3::new(0.5, 0.0, 0.0), Vec3::new(0.9, 0.4, 0.3));
        let a = shown(vec![still, cube(from)], draws.clone());
        let mut moved = cube(to);
        moved.color = [0.0, 0.0, 1.0, 1.0];
        let b = shown(vec![still, moved], draws);
        let rects = a.change(&b, SIZE).expect("bounded");
        let m = Mat4::from_cols_array_2d(&a.globals.expect("set").clip_from_world);
        let mesh = crate::render::mesh::Mesh::cube();
        for inst in [cube(from), cube(to)] {
            let model = Mat4::from_cols_array_2d(&inst.model);
            for v in &mesh.vertices {
                let p = to_pixels(m * model, Vec3::from(v.position), SIZE).expect("in front");
                assert!(inside(&rects, p), "{p:?} outside {rects:?}");
            }
        }
        // The cube that stayed is not named.
        let model = Mat4::from_cols_array_2d(&still.model);
        let c = to_pixels(m * model, Vec3::ZERO, SIZE).expect("in front");
        assert!(!inside(&rects, c));
        assert!(area(&rects) < SIZE[0] * SIZE[1] / 10);
    }

    /// A cable across the picture is bounded piece by piece: its points, before and after, lie
    /// inside, in far less than the rectangle round its ends.
    #[test]
    fn a_long_cable_is_bounded_in_pieces() {
        let draws = vec![(Pipe::Lit, MeshKind::Cylinder, 0, 1)];
        let top = Vec3::new(-2.5, 1.0, 2.5);
        let cable = |end: Vec3| Instance::segment(top, end, 0.01, [0, 200, 0, 255], 0.55, 0.0);
        let (e0, e1) = (Vec3::new(1.0, 0.0, 0.0), Vec3::new(1.05, 0.0, 0.02));
        let a = shown(vec![cable(e0)], draws.clone());
        let b = shown(vec![cable(e1)], draws);
        let rects = a.change(&b, SIZE).expect("bounded");
        let m = Mat4::from_cols_array_2d(&a.globals.expect("set").clip_from_world);
        let px = |p: Vec3| to_pixels(m, p, SIZE).expect("in front");
        for end in [e0, e1] {
            for k in 0..=100 {
                let p = px(top.lerp(end, k as f32 / 100.0));
                assert!(inside(&rects, p), "{p:?} outside {rects:?}");
            }
        }
        let (p, q) = (px(top), px(e1));
        let bbox = (p[0] - q[0]).abs() * (p[1] - q[1]).abs();
        assert!(rects.len() > 3);
        assert!(
            (area(&rects) as f32) < 0.6 * bbox,
            "{} px of a {bbox} px box",
            area(&rects)
        );
    }

    #[test]
    fn what_cannot_be_bounded_changes_everything() {
        let draws = vec![(Pipe::Lit, MeshKind::Cube, 0, 1)];
        let a = shown(vec![cube(Vec3::ZERO)], draws.clone());
        // Behind the eye.
        let b = shown(vec![cube(Vec3::new(0.0, -9.0, 2.0))], draws.clone());
        assert_eq!(a.change(&b, SIZE), None);
        // An obstacle's instance, outside the draw list.
        let c = shown(vec![cube(Vec3::ZERO), cube(Vec3::X)], draws.clone());
        let d = shown(vec![cube(Vec3::ZERO), cube(Vec3::Y)], draws);
        assert_eq!(c.change(&d, SIZE), None);
        // The workspace surface (a mesh of its own) moved.
        let surface = vec![(Pipe::Ghost, MeshKind::Surface, 0, 1)];
        let e = shown(vec![cube(Vec3::ZERO)], surface.clone());
        let f = shown(vec![cube(Vec3::X)], surface);
        assert_eq!(e.change(&f, SIZE), None);
    }
}
