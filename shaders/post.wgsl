// The post pass of the one-sample path (CPU rasterisers): smooths the edges of the scene picture.
//
// The scene pass drew the background gradient first, so the picture is opaque and final but for
// its edges; it holds sRGB-encoded bytes in a plain format (read as they are, no decoding per
// texel), and the filter works on those encoded values, as FXAA usually does. The edge filter works on luma (the square root of the linear luma, close to
// perceptual; here simply the luma of the encoded colour): the centre and its four diagonal neighbours (plain texel loads) give the local
// contrast and the edge's direction; where the contrast is high the pixel becomes the mean of two
// bilinear samples a third of a pixel or more to either side along the edge, otherwise it stays.
//
// Written for a CPU rasteriser, which shades vectors of pixels and runs both sides of every
// branch: the pass costs its texture reads whatever the picture, so it makes seven (five loads,
// two filtered samples) and no more; a longer search along the edge (two more samples) cost more
// than the whole scene pass.

struct Globals {
    clip_from_world: mat4x4<f32>,
    eye: vec4<f32>,
    light_dir: vec4<f32>,
    fill_dir: vec4<f32>,
    sky: vec4<f32>,
    ground: vec4<f32>,
    bg_top: vec4<f32>,
    bg_bottom: vec4<f32>,
    floor_min: vec4<f32>,
    floor_max: vec4<f32>,
    // x: unused here; y, z: 1 / width, 1 / height in pixels.
    params: vec4<f32>,
};

@group(0) @binding(0) var<uniform> globals: Globals;
@group(0) @binding(1) var picture: texture_2d<f32>;
@group(0) @binding(2) var picture_sampler: sampler;

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) uv: vec2<f32>,
};

@vertex
fn vs_main(@builtin(vertex_index) index: u32) -> VertexOut {
    // (-1,-1), (3,-1), (-1,3): covers the screen.
    let x = f32((index << 1u) & 2u) * 2.0 - 1.0;
    let y = f32(index & 2u) * 2.0 - 1.0;
    var out: VertexOut;
    out.clip = vec4<f32>(x, y, 0.0, 1.0);
    out.uv = vec2<f32>(0.5 + 0.5 * x, 0.5 - 0.5 * y);
    return out;
}

// 1 when the target is an sRGB texture (it encodes what it is given): the result is decoded
// first. Set when the pipeline is made.
override SRGB_TARGET: f32 = 0.0;

fn srgb_to_linear(c: vec3<f32>) -> vec3<f32> {
    let lo = c / 12.92;
    let hi = pow((c + vec3<f32>(0.055)) / 1.055, vec3<f32>(2.4));
    return select(hi, lo, c <= vec3<f32>(0.04045));
}

// The picture at `uv` (bilinear).
fn sample(uv: vec2<f32>) -> vec3<f32> {
    return textureSampleLevel(picture, picture_sampler, uv, 0.0).rgb;
}

// The picture at pixel `p` (clamped to the picture).
fn load(p: vec2<i32>) -> vec3<f32> {
    let size = vec2<i32>(textureDimensions(picture));
    return textureLoad(picture, clamp(p, vec2<i32>(0), size - vec2<i32>(1)), 0).rgb;
}

fn luma(c: vec3<f32>) -> f32 {
    return dot(c, vec3<f32>(0.299, 0.587, 0.114));
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    let px = globals.params.yz;
    let p = vec2<i32>(floor(in.clip.xy));
    let m = load(p);
    let l_m = luma(m);
    let l_nw = luma(load(p + vec2<i32>(-1, -1)));
    let l_ne = luma(load(p + vec2<i32>(1, -1)));
    let l_sw = luma(load(p + vec2<i32>(-1, 1)));
    let l_se = luma(load(p + vec2<i32>(1, 1)));
    let l_min = min(l_m, min(min(l_nw, l_ne), min(l_sw, l_se)));
    let l_max = max(l_m, max(max(l_nw, l_ne), max(l_sw, l_se)));
    // Across the luma gradient is along the edge.
    var dir = vec2<f32>(-((l_nw + l_ne) - (l_sw + l_se)), (l_nw + l_sw) - (l_ne + l_se));
    let reduce = max(0.03125 * (l_nw + l_ne + l_sw + l_se), 1.0 / 128.0);
    let scale = 1.0 / (min(abs(dir.x), abs(dir.y)) + reduce);
    dir = clamp(dir * scale, vec2<f32>(-6.0), vec2<f32>(6.0)) * px;
    let near = 0.5 * (sample(in.uv - dir / 6.0) + sample(in.uv + dir / 6.0));
    let edge = l_max - l_min > max(0.04, 0.12 * l_max);
    let c = select(m, near, edge);
    if SRGB_TARGET > 0.5 {
        return vec4<f32>(srgb_to_linear(c), 1.0);
    }
    return vec4<f32>(c, 1.0);
}
