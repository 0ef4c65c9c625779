// The post pass of the one-sample path (CPU rasterisers): lays the scene picture over the
// background gradient and smooths its edges.
//
// The scene pass cleared its picture to transparent and blended the floor over it, so the
// picture holds premultiplied colour: over the background it is `scene.rgb + bg * (1 - scene.a)`.
// The background is the same vertical gradient as background.wgsl (0 at the top, 1 at the bottom,
// smoothstep), computed here instead of in a pass of its own.
//
// The edge filter works on luma (the square root of the linear luma, close to perceptual). The
// centre and its four diagonal neighbours (plain texel loads, no filtering: this pass runs on a
// CPU rasteriser) give the local contrast; where it is low (most of the picture) the pixel is
// kept as it is. Where it is high, the luma gradient gives the edge's direction, and the pixel
// becomes the mean of bilinear samples along the edge: two close ones, or four reaching further
// when those stay within the neighbourhood's luma range (so a thin line is not smeared into the
// background).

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
    // x: 1 to encode sRGB here (non-sRGB target); y, z: 1 / width, 1 / height in pixels.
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

fn linear_to_srgb(c: vec3<f32>) -> vec3<f32> {
    let lo = c * 12.92;
    let hi = 1.055 * pow(max(c, vec3<f32>(0.0)), vec3<f32>(1.0 / 2.4)) - 0.055;
    return select(hi, lo, c <= vec3<f32>(0.0031308));
}

fn background(v: f32) -> vec3<f32> {
    let t = clamp(v, 0.0, 1.0);
    return mix(globals.bg_top.rgb, globals.bg_bottom.rgb, t * t * (3.0 - 2.0 * t));
}

// The picture over the background at `uv` (bilinear).
fn over(uv: vec2<f32>) -> vec3<f32> {
    let s = textureSampleLevel(picture, picture_sampler, uv, 0.0);
    return s.rgb + background(uv.y) * (1.0 - s.a);
}

// The picture over the background at pixel `p` (clamped to the picture).
fn over_at(p: vec2<i32>) -> vec3<f32> {
    let size = vec2<i32>(textureDimensions(picture));
    let q = clamp(p, vec2<i32>(0), size - vec2<i32>(1));
    let s = textureLoad(picture, q, 0);
    return s.rgb + background((f32(q.y) + 0.5) * globals.params.z) * (1.0 - s.a);
}

fn luma(c: vec3<f32>) -> f32 {
    return sqrt(dot(c, vec3<f32>(0.299, 0.587, 0.114)));
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    let px = globals.params.yz;
    let p = vec2<i32>(floor(in.clip.xy));
    let m = over_at(p);
    let l_m = luma(m);
    let l_nw = luma(over_at(p + vec2<i32>(-1, -1)));
    let l_ne = luma(over_at(p + vec2<i32>(1, -1)));
    let l_sw = luma(over_at(p + vec2<i32>(-1, 1)));
    let l_se = luma(over_at(p + vec2<i32>(1, 1)));
    let l_min = min(l_m, min(min(l_nw, l_ne), min(l_sw, l_se)));
    let l_max = max(l_m, max(max(l_nw, l_ne), max(l_sw, l_se)));
    var c = m;
    if l_max - l_min > max(0.04, 0.12 * l_max) {
        // Across the luma gradient is along the edge.
        var dir = vec2<f32>(-((l_nw + l_ne) - (l_sw + l_se)), (l_nw + l_sw) - (l_ne + l_se));
        let reduce = max(0.03125 * (l_nw + l_ne + l_sw + l_se), 1.0 / 128.0);
        let scale = 1.0 / (min(abs(dir.x), abs(dir.y)) + reduce);
        dir = clamp(dir * scale, vec2<f32>(-6.0), vec2<f32>(6.0)) * px;
        let near = 0.5 * (over(in.uv - dir / 6.0) + over(in.uv + dir / 6.0));
        let far = 0.5 * near + 0.25 * (over(in.uv - dir * 0.5) + over(in.uv + dir * 0.5));
        let l_far = luma(far);
        c = select(far, near, l_far < l_min || l_far > l_max);
    }
    if globals.params.x > 0.5 {
        return vec4<f32>(linear_to_srgb(c), 1.0);
    }
    return vec4<f32>(c, 1.0);
}
