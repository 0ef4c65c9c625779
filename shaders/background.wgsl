// The background: one full-screen triangle with a vertical gradient from `bg_top` to `bg_bottom`
// (linear colours, mixed in linear space, encoded to sRGB here when the target is not sRGB); or,
// on the one-sample path, the same gradient from bands (`vs_bands`, below).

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
    params: vec4<f32>,
};

@group(0) @binding(0) var<uniform> globals: Globals;

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) t: f32,
};

@vertex
fn vs_main(@builtin(vertex_index) index: u32) -> VertexOut {
    // (-1,-1), (3,-1), (-1,3): covers the screen.
    let x = f32((index << 1u) & 2u) * 2.0 - 1.0;
    let y = f32(index & 2u) * 2.0 - 1.0;
    var out: VertexOut;
    out.clip = vec4<f32>(x, y, 1.0, 1.0);
    out.t = 0.5 - 0.5 * y; // 0 at the top, 1 at the bottom
    return out;
}

fn linear_to_srgb(c: vec3<f32>) -> vec3<f32> {
    let lo = c * 12.92;
    let hi = 1.055 * pow(max(c, vec3<f32>(0.0)), vec3<f32>(1.0 / 2.4)) - 0.055;
    return select(hi, lo, c <= vec3<f32>(0.0031308));
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    let t = clamp(in.t, 0.0, 1.0);
    let c = mix(globals.bg_top.rgb, globals.bg_bottom.rgb, t * t * (3.0 - 2.0 * t));
    if globals.params.x > 0.5 {
        return vec4<f32>(linear_to_srgb(c), 1.0);
    }
    return vec4<f32>(c, 1.0);
}

// The one-sample path (CPU rasterisers): the same gradient from 32 horizontal bands whose corner
// colours are worked out per vertex (encoded there when the target is not sRGB) and interpolated
// across each band, so each pixel only takes its interpolated colour: no smoothstep or sRGB
// encoding per pixel. The bands follow the smoothstep to well under one 8-bit step.
const BANDS: u32 = 32u;

struct BandOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) color: vec3<f32>,
};

@vertex
fn vs_bands(@builtin(vertex_index) index: u32) -> BandOut {
    // Band `index / 6`, two triangles: corners (0,0) (1,0) (1,1) (0,0) (1,1) (0,1).
    var corners = array<vec2<f32>, 6>(
        vec2<f32>(0.0, 0.0), vec2<f32>(1.0, 0.0), vec2<f32>(1.0, 1.0),
        vec2<f32>(0.0, 0.0), vec2<f32>(1.0, 1.0), vec2<f32>(0.0, 1.0),
    );
    let c = corners[index % 6u];
    let t = (f32(index / 6u) + c.y) / f32(BANDS); // 0 at the top, 1 at the bottom
    var out: BandOut;
    out.clip = vec4<f32>(2.0 * c.x - 1.0, 1.0 - 2.0 * t, 1.0, 1.0);
    var color = mix(globals.bg_top.rgb, globals.bg_bottom.rgb, t * t * (3.0 - 2.0 * t));
    if globals.params.x > 0.5 {
        color = linear_to_srgb(color);
    }
    out.color = color;
    return out;
}

@fragment
fn fs_bands(in: BandOut) -> @location(0) vec4<f32> {
    return vec4<f32>(in.color, 1.0);
}
