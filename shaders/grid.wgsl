// The floor: a rectangle at z = floor_min.z with anti-aliased grid lines every floor_min.w metres
// (line width from screen-space derivatives, so lines stay about one pixel wide at any distance),
// a slightly darker tint, and a soft fade at its border. Alpha-blended over what is behind it.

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
    @location(0) xy: vec2<f32>,
};

@vertex
fn vs_main(@builtin(vertex_index) index: u32) -> VertexOut {
    // Two triangles: corners (0,0) (1,0) (1,1) (0,0) (1,1) (0,1).
    var corners = array<vec2<f32>, 6>(
        vec2<f32>(0.0, 0.0), vec2<f32>(1.0, 0.0), vec2<f32>(1.0, 1.0),
        vec2<f32>(0.0, 0.0), vec2<f32>(1.0, 1.0), vec2<f32>(0.0, 1.0),
    );
    let c = corners[index];
    let xy = mix(globals.floor_min.xy, globals.floor_max.xy, c);
    var out: VertexOut;
    out.clip = globals.clip_from_world * vec4<f32>(xy, globals.floor_min.z, 1.0);
    out.xy = xy;
    return out;
}

fn linear_to_srgb(c: vec3<f32>) -> vec3<f32> {
    let lo = c * 12.92;
    let hi = 1.055 * pow(max(c, vec3<f32>(0.0)), vec3<f32>(1.0 / 2.4)) - 0.055;
    return select(hi, lo, c <= vec3<f32>(0.0031308));
}

// How much of a grid line covers the pixel at floor point `xy` (0..1), and the border's fade.
fn line_and_fade(xy: vec2<f32>) -> vec2<f32> {
    let spacing = max(globals.floor_min.w, 1e-6);
    let g = xy / spacing;
    let w = max(fwidth(g), vec2<f32>(1e-6));
    let d = abs(fract(g - 0.5) - 0.5) / w;
    let line = 1.0 - clamp(min(d.x, d.y) - 0.25, 0.0, 1.0);
    // Fade out over the last 4 % of the rectangle.
    let size = globals.floor_max.xy - globals.floor_min.xy;
    let e = min(xy - globals.floor_min.xy, globals.floor_max.xy - xy) / (0.04 * size);
    return vec2<f32>(line, clamp(min(e.x, e.y), 0.0, 1.0));
}

const TINT: vec3<f32> = vec3<f32>(0.30, 0.34, 0.40);
const INK: vec3<f32> = vec3<f32>(0.16, 0.19, 0.23);

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    let lf = line_and_fade(in.xy);
    let c = mix(TINT, INK, lf.x);
    let a = lf.y * mix(0.16, 0.55, lf.x);
    if globals.params.x > 0.5 {
        return vec4<f32>(linear_to_srgb(c), a);
    }
    return vec4<f32>(c, a);
}

// The one-sample path (CPU rasterisers, a non-sRGB target): the same floor mixing the two colours
// already encoded (TINT and INK through linear_to_srgb), so no pixel pays for the encoding's
// powers; the mix differs from the encoded mix only on a line's anti-aliased edge.
@fragment
fn fs_encoded(in: VertexOut) -> @location(0) vec4<f32> {
    let lf = line_and_fade(in.xy);
    let c = mix(vec3<f32>(0.5838, 0.6180, 0.6652), vec3<f32>(0.4366, 0.4731, 0.5169), lf.x);
    return vec4<f32>(c, lf.y * mix(0.16, 0.55, lf.x));
}
