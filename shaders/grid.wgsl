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

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    let spacing = max(globals.floor_min.w, 1e-6);
    let g = in.xy / spacing;
    let w = max(fwidth(g), vec2<f32>(1e-6));
    let d = abs(fract(g - 0.5) - 0.5) / w;
    let line = 1.0 - clamp(min(d.x, d.y) - 0.25, 0.0, 1.0);
    // Fade out over the last 4 % of the rectangle.
    let size = globals.floor_max.xy - globals.floor_min.xy;
    let e = min(in.xy - globals.floor_min.xy, globals.floor_max.xy - in.xy) / (0.04 * size);
    let fade = clamp(min(e.x, e.y), 0.0, 1.0);
    let tint = vec3<f32>(0.30, 0.34, 0.40);
    let ink = vec3<f32>(0.16, 0.19, 0.23);
    let c = mix(tint, ink, line);
    let a = fade * mix(0.16, 0.55, line);
    if globals.params.x > 0.5 {
        return vec4<f32>(linear_to_srgb(c), a);
    }
    return vec4<f32>(c, a);
}
