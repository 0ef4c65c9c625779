//! The legend drawn with egui over the 3D picture: colour bar, cable numbers and status line.
//!
//! [`overlay_ui`] paints on a foreground layer of an egui context, inside the rectangles that
//! [`OverlayLayout`] reserved in the 3D view (points): a vertical colour bar at the right drawn from
//! [`ColorMap::color_at`] itself, with its tension values in N and a marker per cable; each cable's
//! number at the screen projection of its midpoint (flagged cables on a magenta tag); and a status
//! line at the bottom left (robot, method, the assessment's verdict, residual, pose), in a warning
//! colour when the verdict is not feasible or cables are outside their limits. Each part is drawn
//! only inside its own rectangle (the status line wraps its lines and leaves out the least
//! important ones when they do not fit), and a cable number never lands on a rectangle drawn (the
//! legend's, or the viewer's own: banner, frame times, view cube). Only painter calls
//! are used — no windows, no animation — so the pixels depend on nothing but the scene and camera.
//! The offscreen snapshot and the viewer both call it.

use egui::{Align2, Color32, FontId, Pos2, Rect, Shape, Stroke, Vec2};

use super::camera::Camera;
use super::colormap::{ColorMap, Rgba8};
use super::layout::{anchored, OverlayLayout};
use super::lean_shapes::{bordered, rounded_rect};
use super::scene::{palette, Scene};
use crate::core::Verdict;
use crate::numbers::fixed;

fn c32(c: Rgba8) -> Color32 {
    Color32::from_rgba_unmultiplied(c[0], c[1], c[2], c[3])
}

/// Text colour of the panels.
const INK: Color32 = Color32::from_rgb(236, 239, 243);
/// Panel background.
const PANEL: Color32 = Color32::from_rgba_premultiplied(22, 26, 33, 214);

/// A tension as text: no decimals for ranges of 10 N and more.
fn fmt_tension(t: f32, span: f32) -> String {
    let decimals = if span >= 10.0 {
        0
    } else if span >= 1.0 {
        1
    } else {
        3
    };
    fixed(f64::from(t), decimals)
}

/// Paints the legend of `scene` seen by `camera` in the 3D view of `layout` (points) of `ctx`;
/// the cable numbers also keep clear of `occupied` (what the viewer drew there itself).
pub fn overlay_ui(
    ctx: &egui::Context,
    scene: &Scene,
    camera: &Camera,
    layout: &OverlayLayout,
    occupied: &[Rect],
) {
    // A background layer of its own: egui paints it after the panels (so over the 3D picture)
    // and below every window, menu and the modal prompt.
    let painter = ctx.layer_painter(egui::LayerId::new(
        egui::Order::Background,
        egui::Id::unique("cdpr_overlay"),
    ));
    let viewport = layout.viewport;
    let mut panels = vec![
        color_bar(&painter.with_clip_rect(layout.color_bar), scene, layout),
        status_line(&painter.with_clip_rect(layout.status), scene, layout.status),
    ];
    panels.extend_from_slice(occupied);
    cable_labels(
        &painter.with_clip_rect(viewport),
        scene,
        camera,
        viewport,
        &panels,
    );
}

/// Cable numbers; a tag that would fall on a legend panel is left out (the panel wins).
/// Corner radius of a cable's number tag, points.
const TAG_RADIUS: f32 = 5.0;

fn cable_labels(
    painter: &egui::Painter,
    scene: &Scene,
    camera: &Camera,
    viewport: Rect,
    panels: &[Rect],
) {
    let size = glam::Vec2::new(viewport.width(), viewport.height());
    let font = FontId::proportional(12.0);
    // Tags avoid the legend panels and each other.
    let mut placed: Vec<Rect> = panels.to_vec();
    for c in &scene.cables {
        let (fill, ink) = if c.outside_limits {
            (c32(palette::OUTSIDE_LIMITS), Color32::WHITE)
        } else {
            (
                Color32::from_rgba_premultiplied(245, 246, 248, 230),
                Color32::from_rgb(30, 34, 40),
            )
        };
        let galley = painter.layout_no_wrap(c.number.to_string(), font.clone(), ink);
        let half = Vec2::new(
            (galley.size().x * 0.5 + 4.0).max(8.0),
            galley.size().y * 0.5 + 1.0,
        );
        // At the midpoint, or further along the cable where that tag would cover another one
        // (cables leaving the same pulley have nearby midpoints).
        let mut best: Option<Rect> = None;
        for t in [0.5f32, 0.62, 0.38, 0.72, 0.28] {
            let p = c.start.lerp(c.end, t);
            let Some((s, _)) = camera.world_to_screen(p, size) else {
                continue;
            };
            let center =
                viewport.min + Vec2::new(s.x, s.y) + Vec2::new(half.x + 2.0, -half.y - 2.0);
            let rect = Rect::from_center_size(center, 2.0 * half);
            let free = placed.iter().all(|r| !r.expand(1.0).intersects(rect));
            let on_panel = panels.iter().any(|p| p.intersects(rect));
            if (best.is_none() && !on_panel) || free {
                best = Some(rect);
            }
            if free {
                break;
            }
        }
        let Some(rect) = best else { continue };
        placed.push(rect);
        // Fill and border in one mesh of 78 triangles (egui's rect_filled and rect_stroke: 320):
        // the window repaints the tags with the 3D picture every drag frame, and a CPU
        // rasteriser pays per triangle.
        painter.add(Shape::mesh(bordered(
            &rounded_rect(rect, TAG_RADIUS, 4),
            fill,
            Stroke::new(1.0, Color32::from_rgb(40, 44, 52)),
            1.0 / painter.pixels_per_point(),
        )));
        painter.galley(rect.center() - 0.5 * galley.size(), galley, ink);
    }
}

fn color_bar(painter: &egui::Painter, scene: &Scene, layout: &OverlayLayout) -> Rect {
    let map = scene.color_map;
    let room = layout.color_bar;
    let bar_w = 14.0;
    let font = FontId::proportional(12.0);
    let span = map.max - map.min;
    let ticks = map.ticks(5);
    let label_w = ticks
        .iter()
        .map(|t| {
            painter
                .layout_no_wrap(fmt_tension(*t, span), font.clone(), INK)
                .size()
                .x
        })
        .fold(0.0f32, f32::max);
    let title = painter.layout_no_wrap("tension (N)".to_owned(), font.clone(), INK);
    let panel_w = (bar_w + 8.0 + 6.0 + label_w + 10.0 + 10.0).max(title.size().x + 20.0);
    // As tall as the view's height asks for, within the rectangle reserved.
    let bar_h = (layout.viewport.height() * 0.42)
        .clamp(80.0, 320.0)
        .min(room.height() - title.size().y - 30.0)
        .max(8.0);
    let panel = anchored(
        room,
        Vec2::new(panel_w, bar_h + title.size().y + 30.0),
        Vec2::new(1.0, 0.0),
    );
    painter.rect_filled(panel, 6.0, PANEL);
    painter.galley(panel.min + Vec2::new(10.0, 8.0), title.clone(), INK);
    let bar = Rect::from_min_size(
        panel.min + Vec2::new(18.0, title.size().y + 18.0),
        Vec2::new(bar_w, bar_h),
    );
    // The gradient: strips with the map's own colours, max at the top.
    let steps = 64;
    let mut mesh = egui::Mesh::default();
    for k in 0..=steps {
        let t = k as f32 / steps as f32;
        let y = bar.bottom() - t * bar.height();
        let col = c32(ColorMap::color_at(t));
        mesh.colored_vertex(Pos2::new(bar.left(), y), col);
        mesh.colored_vertex(Pos2::new(bar.right(), y), col);
        if k > 0 {
            let i = 2 * k as u32;
            mesh.add_triangle(i - 2, i - 1, i + 1);
            mesh.add_triangle(i - 2, i + 1, i);
        }
    }
    painter.add(Shape::mesh(mesh));
    painter.rect_stroke(
        bar,
        0.0,
        Stroke::new(1.0, Color32::from_gray(20)),
        egui::StrokeKind::Outside,
    );
    for t in &ticks {
        let y = bar.bottom() - map.normalized(*t) * bar.height();
        painter.line_segment(
            [Pos2::new(bar.right(), y), Pos2::new(bar.right() + 5.0, y)],
            Stroke::new(1.0, INK),
        );
        painter.text(
            Pos2::new(bar.right() + 8.0, y),
            Align2::LEFT_CENTER,
            fmt_tension(*t, span),
            font.clone(),
            INK,
        );
    }
    // A marker per cable at its tension, left of the bar (flagged cables in magenta; beyond the
    // range they sit at the end).
    for c in &scene.cables {
        let y = bar.bottom() - map.normalized(c.tension) * bar.height();
        let x = bar.left() - 2.0;
        let fill = if c.outside_limits {
            c32(palette::OUTSIDE_LIMITS)
        } else {
            INK
        };
        painter.add(Shape::convex_polygon(
            vec![
                Pos2::new(x, y),
                Pos2::new(x - 7.0, y - 4.0),
                Pos2::new(x - 7.0, y + 4.0),
            ],
            fill,
            Stroke::NONE,
        ));
    }
    panel
}

/// ‖J_invᵀ τ − w‖ for the status line. Below 1 nN it is rounding noise, whose digits would only
/// flicker (and change with the summation order of the solver): it reads "< 1e-9 N".
fn residual_text(residual: f32) -> String {
    if residual < 1e-9 {
        "residual < 1e-9 N".to_owned()
    } else {
        format!("residual {residual:.1e} N")
    }
}

/// Lines of the status box as (text, colour, importance: lower is kept longer).
fn status_lines(scene: &Scene) -> Vec<(String, Color32, u8)> {
    let s = &scene.status;
    let warn = c32(palette::WARNING);
    let mut lines: Vec<(String, Color32, u8)> = vec![(
        format!(
            "{}  ·  method {}  ·  {}  ·  {}",
            s.robot,
            s.method,
            if s.feasible {
                "feasible"
            } else {
                "NOT feasible"
            },
            residual_text(s.residual)
        ),
        if s.is_warning() { warn } else { INK },
        0,
    )];
    if let Some(model) = &s.cable_model {
        lines.push((model.clone(), INK, 2));
    }
    // The outside-limits verdict is spelled out by the next line already.
    if !s.feasible
        && !matches!(
            s.verdict,
            Verdict::OutsideLimits { .. } | Verdict::SimulatedOutsideLimits { .. }
        )
    {
        lines.push((s.text.clone(), warn, 1));
    }
    if !s.outside_limits.is_empty() {
        let list: Vec<String> = s.outside_limits.iter().map(ToString::to_string).collect();
        lines.push((
            format!(
                "cable{} {} outside {} limits (dashed, magenta rim)",
                if list.len() > 1 { "s" } else { "" },
                list.join(", "),
                if list.len() > 1 { "their" } else { "its" }
            ),
            warn,
            1,
        ));
    }
    let (p, a) = (s.position, s.rpy_deg);
    let f = |v: f32, decimals: usize| fixed(f64::from(v), decimals);
    lines.push((
        format!(
            "position ({}, {}, {}) m   rpy ({}, {}, {}) deg",
            f(p.x, 3),
            f(p.y, 3),
            f(p.z, 3),
            f(a.x, 1),
            f(a.y, 1),
            f(a.z, 1)
        ),
        INK,
        3,
    ));
    lines
}

/// The status box at the bottom left of `room`: its lines wrapped to the room's width; when they
/// do not all fit its height, the least important go (pose, then the model row).
fn status_line(painter: &egui::Painter, scene: &Scene, room: Rect) -> Rect {
    let font = FontId::proportional(13.0);
    let wrap = (room.width() - 20.0).max(1.0);
    let mut lines: Vec<_> = status_lines(scene)
        .into_iter()
        .map(|(text, color, rank)| {
            let galley = painter.layout(text, font.clone(), color, wrap);
            (galley, rank)
        })
        .collect();
    let height = |lines: &[(std::sync::Arc<egui::Galley>, u8)]| {
        lines.iter().map(|(g, _)| g.size().y + 3.0).sum::<f32>() + 12.0
    };
    while height(&lines) > room.height() && lines.len() > 1 {
        let Some(worst) = lines
            .iter()
            .enumerate()
            .max_by_key(|(k, (_, rank))| (*rank, *k))
            .map(|(k, _)| k)
        else {
            break;
        };
        lines.remove(worst);
    }
    let w = lines.iter().map(|(g, _)| g.size().x).fold(0.0f32, f32::max);
    let panel = anchored(
        room,
        Vec2::new(w + 20.0, height(&lines)),
        Vec2::new(0.0, 1.0),
    );
    painter.rect_filled(panel, 6.0, PANEL);
    if scene.status.is_warning() {
        let warn = c32(palette::WARNING);
        painter.rect_stroke(panel, 6.0, Stroke::new(2.0, warn), egui::StrokeKind::Inside);
    }
    let mut y = panel.top() + 6.0;
    for (g, _) in lines {
        let h = g.size().y + 3.0;
        painter.galley(Pos2::new(panel.left() + 10.0, y), g, INK);
        y += h;
    }
    panel
}

/// Paints tessellated egui output into `view`: uploads its vertex buffers, then one render pass
/// that loads (`load`) the view and draws the primitives. Returns the command buffers egui
/// prepared, to submit before `encoder`'s. Texture deltas are the caller's (apply `set` before,
/// `free` after the submit). Shared by the window, the offscreen snapshot and the bench.
// The arguments are wgpu's and egui-wgpu's own pieces; bundling them in a struct would only rename them.
#[allow(clippy::too_many_arguments)]
pub fn paint_egui(
    egui_renderer: &mut egui_wgpu::Renderer,
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    encoder: &mut wgpu::CommandEncoder,
    view: &wgpu::TextureView,
    load: wgpu::LoadOp<wgpu::Color>,
    jobs: &[egui::ClippedPrimitive],
    screen: &egui_wgpu::ScreenDescriptor,
) -> Vec<wgpu::CommandBuffer> {
    let buffers = egui_renderer.update_buffers(device, queue, encoder, jobs, screen);
    let mut pass = super::gpu::color_pass(encoder, "cdpr egui", view, load).forget_lifetime();
    egui_renderer.render(&mut pass, jobs, screen);
    buffers
}
