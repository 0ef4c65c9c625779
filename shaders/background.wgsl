// The background: one full-screen triangle with a vertical gradient from `bg_top` to `bg_bottom`
// (linear colours, mixed in linear space, encoded to sRGB here when the target is not sRGB).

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
