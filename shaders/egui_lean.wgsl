// egui's meshes for the window (src/render/egui_paint.rs): the same vertices, textures and
// premultiplied-alpha blending as egui-wgpu's own shader, without its branches.
//
// egui-wgpu's fragment shader carries a "predictable texture filtering" path for snapshot tests
// (manual bilinear filtering with integer modulo wrapping) behind a uniform flag. A GPU skips it;
// a CPU rasteriser (llvmpipe, lavapipe) runs a shader on vectors of pixels and executes both sides
// of such a branch, so every egui pixel paid for four texel loads and eight integer divisions:
// ~130 ns a pixel, 126 ms for a 1280×720 window on two cores. This shader samples once
// (textureSample with the texture's own sampler) and multiplies by the vertex colour: what egui's
// shader computes on its fast path, on a non-sRGB (gamma-space) framebuffer.

struct Locals {
    screen_size: vec2<f32>,
    _pad: vec2<f32>,
};
@group(0) @binding(0) var<uniform> r_locals: Locals;

struct VertexOutput {
    @location(0) tex_coord: vec2<f32>,
    @location(1) color: vec4<f32>, // gamma 0-1, premultiplied
    @builtin(position) position: vec4<f32>,
};

// [u8; 4] sRGB as u32 -> [r, g, b, a] in 0..1
fn unpack_color(color: u32) -> vec4<f32> {
    return vec4<f32>(
        f32(color & 255u),
        f32((color >> 8u) & 255u),
        f32((color >> 16u) & 255u),
        f32((color >> 24u) & 255u),
    ) / 255.0;
}

@vertex
fn vs_main(
    @location(0) a_pos: vec2<f32>,
    @location(1) a_tex_coord: vec2<f32>,
    @location(2) a_color: u32,
) -> VertexOutput {
    var out: VertexOutput;
    out.tex_coord = a_tex_coord;
    out.color = unpack_color(a_color);
    out.position = vec4<f32>(
        2.0 * a_pos.x / r_locals.screen_size.x - 1.0,
        1.0 - 2.0 * a_pos.y / r_locals.screen_size.y,
        0.0,
        1.0,
    );
    return out;
}

// egui-wgpu's texture bind group (its layout: texture, sampler, flags; the flags are not read).
@group(1) @binding(0) var r_tex_color: texture_2d<f32>;
@group(1) @binding(1) var r_tex_sampler: sampler;

@fragment
fn fs_main(in: VertexOutput) -> @location(0) vec4<f32> {
    return in.color * textureSample(r_tex_color, r_tex_sampler, in.tex_coord);
}
