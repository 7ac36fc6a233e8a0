#pragma once
/// GLSL 3.30 core sources of the renderer (private to renderer/src).
///
/// A program is assembled from several source strings: kVersion, a line of #defines choosing
/// its variant, kFrameBlock, then the stage's sources. Optional features are compile-time
/// variants, not uniform branches: llvmpipe (Mesa 22) executes both sides of every branch under
/// a mask, so only code that is compiled out costs nothing.
///   material: GROUND, ASPHALT, MARKING (road programs); OBJECT, SIGN (object programs)
///   features: SHADOWS (sun shadow map), LIGHTS (headlights and street lamps), RAIN (wet road),
///             TUNNELS (tunnel cover map: no sky light and no sun inside)
///   passes:   DEPTH_ONLY (shadow and cover maps: object vertex shader with u_light)

namespace ades::renderer::shaders {

inline constexpr const char* kVersion = "#version 330 core\n";

/// Per-frame values shared by every program (std140; mirrors Renderer::Impl::FrameBlock).
/// Positions are relative to the road mesh origin.
inline constexpr const char* kFrameBlock = R"(
layout(std140) uniform Frame {
  mat4 u_view_proj;
  mat4 u_shadow_matrix;  // position -> shadow map (s, t, depth)
  mat4 u_cover_matrix;   // position -> tunnel cover map (s, t, depth)
  vec4 u_eye;            // xyz camera; w fog density (1/m), rain's veil included
  vec4 u_sun;            // xyz unit toward the sun; w sun intensity
  vec4 u_sun_colour;     // rgb; w ambient
  vec4 u_sky_zenith;     // rgb; w exposure
  vec4 u_sky_horizon;    // rgb (also the fog colour); w rain 0..1
  vec4 u_head_left;      // xyz left headlight; w intensity
  vec4 u_head_right;     // xyz right headlight; w retroreflection
  vec4 u_head_dir;       // xyz beam axis (unit, horizontal); w lamp intensity
  vec4 u_lamps[8];       // xyz street lamp; w intensity (0 = unused)
  vec4 u_misc;           // x lamp count, y PCF offset (texture units), z vehicle lights, w unused
  vec4 u_noise;          // xy noise lattice offset (m), z marking widening (m per m), w normal offset (m)
  vec4 u_tunnel;         // rgb light inside tunnels (before exposure), w marking wear 0..1
  uvec4 u_ints;          // x surface-texture seed
};
)";

// ---- Vertex shaders -------------------------------------------------------------------------

/// Road surfaces (MeshVertex). Marking stripes (a_lateral != 0) are widened by u_noise.z m per m
/// of depth (a pixel each side) so the fragment shader can fade their edges by pixel coverage.
inline constexpr const char* kRoadVertex = R"(
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec3 a_albedo;
layout(location = 3) in vec3 a_lateral;
layout(location = 4) in float a_across;
out vec3 v_position;
out vec3 v_normal;
out vec3 v_albedo;
out float v_across;
#ifdef SHADOWS
out vec3 v_shadow;
#endif
#ifdef TUNNELS
out vec3 v_cover;
#endif
void main() {
  vec4 clip = u_view_proj * vec4(a_position, 1.0);
  float hw = length(a_lateral);
  float k = hw > 0.0 ? u_noise.z * max(clip.w, 0.0) / hw : 0.0;  // extra half widths
  v_position = a_position + k * a_lateral;
  v_normal = a_normal;
  v_albedo = a_albedo;
  v_across = a_across * (1.0 + k);
#ifdef SHADOWS
  v_shadow = (u_shadow_matrix * vec4(v_position, 1.0)).xyz;
#endif
#ifdef TUNNELS
  v_cover = (u_cover_matrix * vec4(v_position, 1.0)).xyz;
#endif
  gl_Position = clip + u_view_proj * vec4(k * a_lateral, 0.0);
}
)";

/// Objects (ObjectVertex): static world meshes with the instance attributes constant (i_front =
/// the world mesh's offset, heading (1, 0), size (1, 1, 1), colour white, id 0), or the unit
/// vehicle shapes instanced per vehicle.
inline constexpr const char* kObjectVertex = R"(
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec3 a_albedo;
layout(location = 3) in vec2 a_uv;
layout(location = 4) in vec4 a_material;
layout(location = 5) in int a_id;
layout(location = 6) in vec3 i_front;    // m, front bumper centre (static: mesh offset)
layout(location = 7) in vec2 i_heading;  // cos, sin of the heading
layout(location = 8) in vec3 i_size;     // m, length, width, height
layout(location = 9) in vec3 i_colour;   // linear body albedo
layout(location = 10) in int i_id;
#ifdef DEPTH_ONLY
uniform mat4 u_light;
#else
out vec3 v_position;
out vec3 v_normal;
out vec3 v_albedo;
out vec2 v_uv;
flat out vec4 v_material;
flat out int v_id;
#ifdef SHADOWS
out vec3 v_shadow;
#endif
#ifdef TUNNELS
out vec3 v_cover;
#endif
#endif
vec3 turn(vec3 v) {
  return vec3(i_heading.x * v.x - i_heading.y * v.y, i_heading.y * v.x + i_heading.x * v.y, v.z);
}
void main() {
  vec3 p = i_front + turn(a_position * i_size);
#ifdef DEPTH_ONLY
  gl_Position = u_light * vec4(p, 1.0);
#else
  vec3 n = normalize(turn(a_normal / i_size));
  v_position = p;
  v_normal = n;
  v_albedo = mix(a_albedo, a_albedo * i_colour, a_material.w);
  v_uv = a_uv;
  v_material = a_material;
  v_id = a_id + i_id;
#ifdef SHADOWS
  v_shadow = (u_shadow_matrix * vec4(p + u_noise.w * n, 1.0)).xyz;
#endif
#ifdef TUNNELS
  v_cover = (u_cover_matrix * vec4(p, 1.0)).xyz;
#endif
  gl_Position = u_view_proj * vec4(p, 1.0);
#endif
}
)";

/// Sky: a grid of kCols x kRows cells over the screen at the far plane, drawn last with GL_LEQUAL
/// so it fills only the pixels no surface covered (kVersion, kFrameBlock, kCommon, then this).
/// The smooth gradient, halo and veils are evaluated per vertex (cells of 32 x 16 px at
/// 512 x 288); the fragment shader only adds the sun's disc from the interpolated ray, which is
/// exact because the unnormalised ray is affine in the pixel.
inline constexpr const char* kSkyVertex = R"(
uniform mat3 u_frag_to_ray;  // gl_FragCoord (x, y, 1) to a world ray
uniform vec2 u_viewport;     // px
uniform float u_veil;        // 0..1, fog veil over the sky
out vec3 v_colour;           // encoded sky
out vec3 v_disc;             // encoded sky with the sun's disc
out vec3 v_ray;
const int kCols = 16, kRows = 18;
const ivec2 kCorner[6] =
    ivec2[6](ivec2(0, 0), ivec2(1, 0), ivec2(1, 1), ivec2(0, 0), ivec2(1, 1), ivec2(0, 1));
vec3 finishSky(vec3 sky) {
  // Fog (and rain, as extra fog) hides the sky behind a uniform veil of the horizon colour.
  sky = mix(sky, u_sky_horizon.rgb, u_veil) * u_sky_zenith.w;
  return encodeSrgb(toneMap(sky));
}
void main() {
  int cell = gl_VertexID / 6;
  ivec2 c = ivec2(cell % kCols, cell / kCols) + kCorner[gl_VertexID % 6];
  vec2 g = vec2(c) / vec2(kCols, kRows);
  v_ray = u_frag_to_ray * vec3(g * u_viewport, 1.0);
  vec3 ray = normalize(v_ray);
  vec3 sky = skyColour(ray);
  float cs = max(dot(ray, u_sun.xyz), 0.0);
  float halo = cs * cs;
  halo *= halo;
  halo *= halo;
  halo *= halo;  // cs^16
  vec3 sun = u_sun_colour.rgb * u_sun.w * step(0.0, ray.z);
  v_colour = finishSky(sky + 0.25 * halo * sun);
  v_disc = finishSky(sky + 8.25 * sun);
  gl_Position = vec4(2.0 * g - 1.0, 1.0, 1.0);
}
)";

// ---- Fragment shaders -----------------------------------------------------------------------

/// Tone curve, sRGB encoding, noise, and the lighting shared by all surfaces.
inline constexpr const char* kCommon = R"(
vec3 toneMap(vec3 x) {
  // Linear up to the knee k, then a rational shoulder (C1 at the knee) that reaches 1 only at
  // infinity: y = k + (1 - k) d / (d + 1 - k), d = x - k.
  const float k = 0.8;
  vec3 d = max(x - k, vec3(0.0));
  return min(max(x, vec3(0.0)), vec3(k)) + (1.0 - k) * d / (d + (1.0 - k));
}
vec3 encodeSrgb(vec3 c) {
  // sRGB transfer function via square roots (max error 0.001, under half an 8-bit step); pow()
  // costs several times as much on llvmpipe.
  c = clamp(c, 0.0, 1.0);
  vec3 s1 = sqrt(c);
  vec3 s2 = sqrt(s1);
  vec3 s3 = sqrt(s2);
  vec3 hi = 0.662002687 * s1 + 0.684122060 * s2 - 0.323583601 * s3 - 0.0225411470 * c;
  return mix(c * 12.92, hi, step(vec3(0.0031308), c));
}
// Value noise in [-1, 1] with smooth interpolation: lattice values from an integer hash of the
// cell corner, the seed and a per-octave salt.
uint mixBits(uint h) {
  h ^= h >> 15u;
  h *= 0x2c1b3c6du;
  h ^= h >> 12u;
  h *= 0x297a2d39u;
  h ^= h >> 15u;
  return h;
}
float valueNoise(vec2 p, uint salt) {
  vec2 i = floor(p);
  vec2 f = p - i;
  f = f * f * (3.0 - 2.0 * f);
  ivec2 c = ivec2(i);
  uint s = (u_ints.x ^ (salt * 0x9e3779b9u));
  uint x0 = uint(c.x) * 0x8da6b343u, x1 = x0 + 0x8da6b343u;
  uint y0 = uint(c.y) * 0xd8163841u ^ s, y1 = (uint(c.y) + 1u) * 0xd8163841u ^ s;
  float a = float(mixBits(x0 + y0) >> 8u);
  float b = float(mixBits(x1 + y0) >> 8u);
  float d = float(mixBits(x0 + y1) >> 8u);
  float e = float(mixBits(x1 + y1) >> 8u);
  return mix(mix(a, b, f.x), mix(d, e, f.x), f.y) * (2.0 / 16777215.0) - 1.0;
}
// One octave of cell size cell_m, faded out where a pixel covers more than half a cell, so far
// surfaces do not alias into speckle.
float octave(vec2 p, float footprint, float cell_m, uint salt) {
  float w = 1.0 - smoothstep(0.25 * cell_m, 0.6 * cell_m, footprint);
  if (w <= 0.0) return 0.0;
  return w * valueNoise(p / cell_m, salt);
}
vec3 skyColour(vec3 dir) {
  return mix(u_sky_horizon.rgb, u_sky_zenith.rgb, sqrt(max(dir.z, 0.0)));
}
// Fresnel reflectance (Schlick) for reflectance f0 at normal incidence.
float fresnel(float f0, float cos_v) {
  float m = 1.0 - clamp(cos_v, 0.0, 1.0);
  float m2 = m * m;
  return f0 + (1.0 - f0) * m2 * m2 * m;
}

#ifdef SHADOWS
uniform sampler2DShadow u_shadow_map;
in vec3 v_shadow;
// Sun visibility 0..1: two bilinear depth comparisons (percentage-closer filtering) offset
// along a skewed diagonal, about 3 x 3 texels of soft edge. Outside the map the border (depth 1)
// passes.
float shadowMap(out float in_map) {
  vec3 c = vec3(v_shadow.xy, min(v_shadow.z, 1.0));
  vec2 d = abs(c.xy - 0.5);
  in_map = step(max(d.x, d.y), 0.5);
  vec3 o = vec3(u_misc.y, 0.33 * u_misc.y, 0.0);
  return 0.5 * (texture(u_shadow_map, c - o) + texture(u_shadow_map, c + o));
}
#endif
#ifdef TUNNELS
uniform sampler2DShadow u_cover_map;
in vec3 v_cover;
#endif

#ifdef LIGHTS
const vec3 kHeadColour = vec3(1.0, 0.96, 0.88);
const vec3 kLampColour = vec3(1.0, 0.84, 0.60);
const float kBeamZ = -0.026;       // beam axis 1.5 deg below horizontal
const float kBeamSigmaV = 0.085;   // vertical spread (sine of elevation)
const float kBeamSigmaH = 0.42;    // horizontal spread (sine of azimuth)
const float kBeamSpill = 0.12;     // share of the beam above the cut-off
const float kHeadRange2 = 6400.0;  // m^2, no headlight light beyond 80 m
const float kLampRange2 = 1600.0;  // m^2, no lamp light beyond 40 m
// Irradiance (lux-like, white) of one low beam at p on a surface of normal n.
float lowBeam(vec4 lamp, vec3 p, vec3 n) {
  vec3 L = lamp.xyz - p;
  float d2 = max(dot(L, L), 0.04);
  vec3 b = -L * inversesqrt(d2);  // lamp to point
  vec3 axis = u_head_dir.xyz;
  float dv = (b.z - kBeamZ) / kBeamSigmaV;
  float dh = dot(b, vec3(-axis.y, axis.x, 0.0)) / kBeamSigmaH;
  float profile = step(0.0, dot(b, axis)) * exp(-(dv * dv + dh * dh)) *
                  mix(1.0, kBeamSpill, smoothstep(-0.004, 0.012, b.z));
  float range = clamp(1.0 - d2 / kHeadRange2, 0.0, 1.0);
  return lamp.w * profile * range * max(dot(n, -b), 0.0) / d2;
}
// Headlights (returned in head as well, for retroreflection) and the nearest street lamps.
vec3 localLights(vec3 p, vec3 n, out float head) {
  head = lowBeam(u_head_left, p, n) + lowBeam(u_head_right, p, n);
  vec3 e = head * kHeadColour;
  int count = int(u_misc.x);
  for (int k = 0; k < count; ++k) {
    vec4 l = u_lamps[k];
    vec3 L = l.xyz - p;
    float d2 = dot(L, L) + 0.25;
    float inv = inversesqrt(d2);
    float w = clamp(1.0 - d2 / kLampRange2, 0.0, 1.0);
    float ndl = max(dot(n, L), 0.0) * inv;
    // Cut-off luminaire: the light goes down, little of it toward the horizontal.
    float down = clamp(L.z * inv * 1.6 - 0.1, 0.0, 1.0);
    e += kLampColour * (l.w * ndl * w * w * down / d2);
  }
  return e;
}
#endif

// Irradiance (linear, before exposure) at p with normal n. interior: 1 on a tunnel's inner
// surfaces. head: the headlights' part (for retroreflection); sun_vis: 0..1 sun visibility.
vec3 irradiance(vec3 p, vec3 n, float interior, out float head, out float sun_vis) {
  float inside = interior;
#ifdef TUNNELS
  inside = max(inside, texture(u_cover_map, v_cover));
#endif
#ifdef SHADOWS
  float in_map;
  float vis = shadowMap(in_map);
  sun_vis = mix(1.0 - inside, vis, in_map);
#else
  sun_vis = 1.0 - inside;
#endif
  vec3 e = u_sun_colour.rgb *
               (u_sun_colour.w * (1.0 - inside) + u_sun.w * max(dot(n, u_sun.xyz), 0.0) * sun_vis) +
           inside * u_tunnel.rgb;
  head = 0.0;
#ifdef LIGHTS
  e += localLights(p, n, head);
#endif
  return e;
}
// Fog toward the horizon colour by distance (u_eye.w includes the rain's veil), tone map, sRGB.
vec4 finish(vec3 c, vec3 p, float alpha) {
  float fog = exp(-u_eye.w * length(p - u_eye.xyz));
  c = mix(u_sky_horizon.rgb * u_sky_zenith.w, c, fog);
  return vec4(encodeSrgb(toneMap(c)), alpha);
}
)";

/// Ground, asphalt and markings (one of GROUND, ASPHALT, MARKING defined).
inline constexpr const char* kRoadFragment = R"(
in vec3 v_position;
in vec3 v_normal;
in vec3 v_albedo;
in float v_across;  // stripe half widths from its centre line (markings)
layout(location = 0) out vec4 o_colour;
layout(location = 1) out int o_id;  // the ID buffer of a one-pass render: the road is 0
void main() {
  vec2 p = v_position.xy + u_noise.xy;
  vec2 dx = dFdx(p), dy = dFdy(p);
  float footprint = max(length(dx), length(dy));
  vec3 albedo = v_albedo;
  float rain = u_sky_horizon.w;
#if defined(ASPHALT)
  float n = 0.04 * octave(p, footprint, 5.0, 1u) + 0.035 * octave(p, footprint, 0.9, 2u) +
            0.025 * octave(p, footprint, 0.15, 3u);
  albedo *= 1.0 + n;
#elif defined(MARKING)
  float n = 0.03 * octave(p, footprint, 0.5, 5u);
  albedo *= 1.0 + n;
#else
  // Grass with patches of soil.
  float patches = 0.5 + 0.5 * (0.7 * octave(p, footprint, 25.0, 7u) +
                               0.3 * octave(p, footprint, 6.0, 8u));
  vec3 soil = vec3(0.13, 0.10, 0.07);
  albedo = mix(albedo, soil, smoothstep(0.62, 0.85, patches));
  float n = 0.08 * octave(p, footprint, 1.5, 9u);
  albedo *= 1.0 + n;
#endif
#ifdef RAIN
#if defined(ASPHALT)
  // Wet asphalt: darker, with wetter patches that mirror the sky and bright lights.
  float puddle = 0.5 + 0.5 * valueNoise(p / 4.0, 11u);
  float wet = rain * (0.55 + 0.45 * puddle);
  albedo *= 1.0 - 0.65 * wet;
#elif defined(MARKING)
  albedo *= 1.0 - 0.2 * rain;
#else
  albedo *= 1.0 - 0.25 * rain;
#endif
#endif
  vec3 nrm = normalize(v_normal);
  float head, sun_vis;
  vec3 e = irradiance(v_position, nrm, 0.0, head, sun_vis);
  vec3 c = albedo * e;
#if defined(MARKING) && defined(LIGHTS)
  // Glass beads return the headlights toward the camera.
  vec3 view = normalize(u_eye.xyz - v_position);
  c += albedo * (6.0 * u_head_right.w * head * max(dot(view, nrm), 0.0)) * kHeadColour;
#endif
#if defined(RAIN) && defined(ASPHALT)
  {
    vec3 view = normalize(u_eye.xyz - v_position);
    vec3 r = reflect(-view, nrm);
    float f = fresnel(0.02, dot(view, nrm)) * wet;
    // Blurred mirror of the sky (a rough film of water).
    c += 0.06 * f * skyColour(r);
    // Streaks: a light shows where the reflected ray points at it in azimuth (narrow) and
    // roughly in elevation (wide), so its reflection stretches along the road toward the camera.
    vec2 rh = normalize(r.xy + vec2(1e-6, 0.0));
    vec3 sd = u_sun.xyz;
    vec2 sh = normalize(sd.xy + vec2(1e-6, 0.0));
    float da = 1.0 - dot(rh, sh), de = r.z - sd.z;
    c += wet * 3.0 * u_sun.w * sun_vis * exp(-da * 800.0 - de * de * 12.0) * u_sun_colour.rgb;
#ifdef LIGHTS
    int count = int(u_misc.x);
    for (int k = 0; k < count; ++k) {
      vec3 L = u_lamps[k].xyz - v_position;
      float d = length(L);
      vec3 l = L / d;
      vec2 lh = normalize(l.xy + vec2(1e-6, 0.0));
      float a = 1.0 - dot(rh, lh), b = r.z - l.z;
      c += wet * u_lamps[k].w * (0.015 / (1.0 + 0.03 * d)) * exp(-a * 2000.0 - b * b * 6.0) *
           kLampColour;
    }
#endif
  }
#endif
  c *= u_sky_zenith.w;
  float alpha = 1.0;
#ifdef MARKING
  {  // box-filtered coverage of the pixel across the stripe |across| <= 1
    float f = max(length(vec2(dFdx(v_across), dFdy(v_across))), 1e-6);
#ifdef WEAR
    // Worn paint (ours): the stripe thinned by up to 35 % (slow noise along it) and holes where
    // blotchy noise falls below a level that rises with the wear (u_tunnel.w).
    float wear = u_tunnel.w;
    float edge = 1.0 - 0.35 * wear * (0.5 + 0.5 * octave(p, footprint, 1.5, 21u));
    float hole = 0.5 + 0.5 * (0.65 * octave(p, footprint, 0.4, 22u) +
                              0.35 * octave(p, footprint, 0.1, 23u));
    float keep = smoothstep(0.8 * wear - 0.1, 0.8 * wear + 0.02, hole);
    alpha = keep * clamp((min(v_across + 0.5 * f, edge) - max(v_across - 0.5 * f, -edge)) / f,
                         0.0, 1.0);
#else
    alpha = clamp((min(v_across + 0.5 * f, 1.0) - max(v_across - 0.5 * f, -1.0)) / f, 0.0, 1.0);
#endif
  }
#endif
  o_colour = finish(c, v_position, alpha);
  o_id = 0;
}
)";

/// Scenery and vehicles (OBJECT) or sign faces (SIGN).
inline constexpr const char* kObjectFragment = R"(
in vec3 v_position;
in vec3 v_normal;
in vec3 v_albedo;
in vec2 v_uv;
flat in vec4 v_material;
flat in int v_id;
layout(location = 0) out vec4 o_colour;
layout(location = 1) out int o_id;  // the ID buffer of a one-pass render
#ifdef SIGN
uniform sampler2DArray u_signs;
#endif
// Integer hash of a window cell: some windows are lit at night.
float cellHash(vec2 cell) {
  ivec2 c = ivec2(cell);
  return float(mixBits(uint(c.x) * 0x8da6b343u ^ uint(c.y) * 0xd8163841u ^ 0x5bd1e995u) >> 8u) /
         16777215.0;
}
void main() {
  vec3 nrm = normalize(v_normal);
  vec3 view = normalize(u_eye.xyz - v_position);
  vec3 albedo = v_albedo;
  float spec = 0.0, emit = 0.0, interior = 0.0;
  vec3 glow = vec3(0.0);
#ifdef SIGN
  albedo = 0.85 * texture(u_signs, vec3(v_uv, v_material.x)).rgb;
  // Fade (ours): toward a grey as light as the paint's brightest channel (dark paint toward a
  // light grey of its luma), so the weaker channels rise and a faded red lightens through pink,
  // as sun-bleached paint does, rather than darkening toward a mid grey.
  float grey = dot(albedo, vec3(0.30, 0.59, 0.11));
  float washed = max(0.75 * grey + 0.12, max(albedo.r, max(albedo.g, albedo.b)));
  albedo = mix(albedo, vec3(washed), v_material.y);
#else
  spec = v_material.y;
  interior = step(v_material.x, -0.5);
  // Facade: floors of 3.2 m with a window band, window columns of 2.6 m. The pattern fades to
  // its mean where a pixel covers more than about half a window (no aliasing far away).
  float facade = step(0.5, v_material.x);
  vec2 fw = max(fwidth(v_uv), vec2(1e-4));
  vec2 period = vec2(2.6, 3.2);
  vec2 q = v_uv / period;
  vec2 f = fract(q);
  vec2 lo = vec2(0.2, 0.3), hi = vec2(0.8, 0.75);  // window from lo to hi in each cell
  vec2 w = fw / period;
  vec2 win2 = clamp((min(f + 0.5 * w, hi) - max(f - 0.5 * w, lo)) / w, 0.0, 1.0);
  vec2 mean = hi - lo;
  vec2 fade = smoothstep(0.3, 0.6, w);
  win2 = mix(win2, mean, fade);
  float win = facade * win2.x * win2.y * step(1.0, v_uv.y);
  albedo = mix(albedo, vec3(0.05, 0.055, 0.06), win);
  spec = mix(spec, 0.7, win);
  // Lit windows at night (warm), a third of them.
  float lit = step(0.75, cellHash(floor(q)));
  glow += win * mix(lit, 0.25, fade.x * fade.y) * u_head_dir.w * 0.22 * vec3(1.0, 0.8, 0.5);
  // Emission: lamps (by lamp intensity; tunnel lamps, inside, burn day and night) and vehicle
  // lights.
  emit = v_material.z;
  float lamp_level = mix(u_head_dir.w, max(u_head_dir.w, 1.0), interior);
  glow += albedo * (max(emit, 0.0) * 4.0 * lamp_level + max(-emit, 0.0) * 3.0 * u_misc.z);
#endif
  float head, sun_vis;
  vec3 e = irradiance(v_position, nrm, interior, head, sun_vis);
  vec3 c = albedo * e + glow;
#ifdef SIGN
#ifdef LIGHTS
  c += albedo * (v_material.z * u_head_right.w * head * max(dot(view, nrm), 0.0)) * kHeadColour;
#endif
#else
  // Sun highlight and a blurred sky reflection (Fresnel) on paint and glass.
  vec3 h = normalize(view + u_sun.xyz);
  float nh = max(dot(nrm, h), 0.0);
  float nh2 = nh * nh, nh4 = nh2 * nh2, nh8 = nh4 * nh4, nh16 = nh8 * nh8;
  float fr = fresnel(0.04, dot(view, nrm));
  c += spec * (u_sun.w * sun_vis * nh16 * nh16 * u_sun_colour.rgb +
               fr * skyColour(reflect(-view, nrm)) * (1.0 - interior));
#endif
  o_colour = finish(c * u_sky_zenith.w, v_position, 1.0);
  o_id = v_id;
}
)";

/// Sky fragments: the interpolated gradient, and the sun's disc (0.26 deg radius).
inline constexpr const char* kSkyFragment = R"(
in vec3 v_colour;
in vec3 v_disc;
in vec3 v_ray;
out vec4 o_colour;
void main() {
  float cs = dot(v_ray, u_sun.xyz) * inversesqrt(dot(v_ray, v_ray));
  o_colour = vec4(mix(v_colour, v_disc, step(0.99999, cs)), 1.0);
}
)";

/// Shadow and cover maps: depth only.
inline constexpr const char* kDepthFragment = R"(
void main() {}
)";

/// ID buffer: the object's id (objects), or 0 (road programs, with ROAD defined).
inline constexpr const char* kIdFragment = R"(
#ifndef ROAD
flat in int v_id;
#endif
out int o_id;
void main() {
#ifdef ROAD
  o_id = 0;
#else
  o_id = v_id;
#endif
}
)";

}  // namespace ades::renderer::shaders
