// Instanced meshes (boxes, cylinders, cones, spheres) with directional + fill + hemisphere light.
//
// Each instance carries its model matrix, the matching normal matrix, a linear colour and params:
// x = how much lighting applies (0 = flat colour, 1 = fully lit), y = number of dashes along the
// mesh's local z (0 = solid; used for cables outside their limits). `fs_lit` shades, `fs_flat`
// paints the flat colour (the outline hull of a flagged cable, drawn with front faces culled),
// `fs_ghost` shades and keeps the colour's alpha (translucent boxes, alpha-blended).
//
// The one-sample path of CPU rasterisers (`vs_gouraud` with `fs_gouraud` / `fs_gouraud_ghost`)
// lights and encodes each vertex instead of each pixel: a CPU rasteriser pays for every
// per-pixel instruction (the normalisations, the specular power, the sRGB encoding), and the
// meshes are fine enough (20 sides round a cylinder, flat box faces) that per-vertex light looks
// the same. Only the dashes stay per pixel.

struct Globals {
    clip_from_world: mat4x4<f32>,
    eye: vec4<f32>,
    light_dir: vec4<f32>,   // xyz: towards the key light; w: key strength
    fill_dir: vec4<f32>,    // xyz: towards the fill light; w: fill strength
    sky: vec4<f32>,         // hemisphere ambient from above (linear rgb), w: unused
    ground: vec4<f32>,      // hemisphere ambient from below
    bg_top: vec4<f32>,
    bg_bottom: vec4<f32>,
    floor_min: vec4<f32>,   // xy: corner, z: height, w: grid spacing
    floor_max: vec4<f32>,   // xy: corner, z: 1 when the floor is drawn, w: unused
    params: vec4<f32>,      // x: 1 to encode sRGB in the shader (non-sRGB target)
};

@group(0) @binding(0) var<uniform> globals: Globals;

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
};

struct InstanceIn {
    @location(2) model_0: vec4<f32>,
    @location(3) model_1: vec4<f32>,
    @location(4) model_2: vec4<f32>,
    @location(5) model_3: vec4<f32>,
    @location(6) normal_0: vec4<f32>,
    @location(7) normal_1: vec4<f32>,
    @location(8) normal_2: vec4<f32>,
    @location(9) color: vec4<f32>,
    @location(10) params: vec4<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec4<f32>,
    @location(3) params: vec4<f32>,
    @location(4) local_z: f32,
};

@vertex
fn vs_main(v: VertexIn, i: InstanceIn) -> VertexOut {
    return transform(v, i);
}

fn transform(v: VertexIn, i: InstanceIn) -> VertexOut {
    let model = mat4x4<f32>(i.model_0, i.model_1, i.model_2, i.model_3);
    let normal_m = mat3x3<f32>(i.normal_0.xyz, i.normal_1.xyz, i.normal_2.xyz);
    let world = model * vec4<f32>(v.position, 1.0);
    var out: VertexOut;
    out.clip = globals.clip_from_world * world;
    out.world = world.xyz;
    out.normal = normal_m * v.normal;
    out.color = i.color;
    out.params = i.params;
    out.local_z = v.position.z;
    return out;
}

fn linear_to_srgb(c: vec3<f32>) -> vec3<f32> {
    let lo = c * 12.92;
    let hi = 1.055 * pow(max(c, vec3<f32>(0.0)), vec3<f32>(1.0 / 2.4)) - 0.055;
    return select(hi, lo, c <= vec3<f32>(0.0031308));
}

fn encode(c: vec3<f32>) -> vec4<f32> {
    if globals.params.x > 0.5 {
        return vec4<f32>(linear_to_srgb(c), 1.0);
    }
    return vec4<f32>(c, 1.0);
}

fn dashed_out(in: VertexOut) -> bool {
    return in.params.y > 0.0 && fract(in.local_z * in.params.y) > 0.55;
}

fn shade(in: VertexOut) -> vec3<f32> {
    let n = normalize(in.normal);
    let view = normalize(globals.eye.xyz - in.world);
    let key_l = normalize(globals.light_dir.xyz);
    let fill_l = normalize(globals.fill_dir.xyz);
    let hemi = mix(globals.ground.rgb, globals.sky.rgb, 0.5 + 0.5 * n.z);
    let key = globals.light_dir.w * max(dot(n, key_l), 0.0);
    let fill = globals.fill_dir.w * max(dot(n, fill_l), 0.0);
    let half_v = normalize(key_l + view);
    let spec = 0.18 * pow(max(dot(n, half_v), 0.0), 48.0) * step(0.0, dot(n, key_l));
    let albedo = in.color.rgb;
    let lit = albedo * (hemi + vec3<f32>(key + fill)) + vec3<f32>(spec);
    return mix(albedo, lit, in.params.x);
}

@fragment
fn fs_lit(in: VertexOut) -> @location(0) vec4<f32> {
    if dashed_out(in) {
        discard;
    }
    return encode(shade(in));
}

@fragment
fn fs_ghost(in: VertexOut) -> @location(0) vec4<f32> {
    return vec4<f32>(encode(shade(in)).rgb, in.color.a);
}

@fragment
fn fs_flat(in: VertexOut) -> @location(0) vec4<f32> {
    return encode(in.color.rgb);
}

struct GouraudOut {
    @builtin(position) clip: vec4<f32>,
    // Shaded and encoded for the target; alpha as given.
    @location(0) color: vec4<f32>,
    @location(1) dashes: f32,
    @location(2) local_z: f32,
};

@vertex
fn vs_gouraud(v: VertexIn, i: InstanceIn) -> GouraudOut {
    let lit = transform(v, i);
    var out: GouraudOut;
    out.clip = lit.clip;
    out.color = vec4<f32>(encode(shade(lit)).rgb, i.color.a);
    out.dashes = i.params.y;
    out.local_z = v.position.z;
    return out;
}

@fragment
fn fs_gouraud(in: GouraudOut) -> @location(0) vec4<f32> {
    if in.dashes > 0.0 && fract(in.local_z * in.dashes) > 0.55 {
        discard;
    }
    return vec4<f32>(in.color.rgb, 1.0);
}

@fragment
fn fs_gouraud_ghost(in: GouraudOut) -> @location(0) vec4<f32> {
    return in.color;
}
