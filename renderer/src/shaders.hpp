#pragma once
/// GLSL 3.30 core sources of the renderer (private to renderer/src).

namespace ades::renderer::shaders {

/// Shared by both fragment shaders (passed as a second source string): tone curve and sRGB
/// encoding of linear colour.
inline constexpr const char* kTone = R"(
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
)";

/// Scene vertex shader. Marking stripes (a_lateral != 0) are widened by u_widen m per m of depth
/// (a pixel each side) so the fragment shader can fade their edges by pixel coverage.
inline constexpr const char* kSceneVertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec3 a_albedo;
layout(location = 3) in vec3 a_lateral;
layout(location = 4) in float a_across;
uniform mat4 u_view_proj;
uniform float u_widen;
out vec3 v_position;
out vec3 v_normal;
out vec3 v_albedo;
out float v_across;
void main() {
  vec4 clip = u_view_proj * vec4(a_position, 1.0);
  float hw = length(a_lateral);
  float k = hw > 0.0 ? u_widen * max(clip.w, 0.0) / hw : 0.0;  // extra half widths
  v_position = a_position + k * a_lateral;
  v_normal = a_normal;
  v_albedo = a_albedo;
  v_across = a_across * (1.0 + k);
  gl_Position = clip + u_view_proj * vec4(k * a_lateral, 0.0);
}
)";

/// Scene fragment shader: declarations (first source string, then kTone, then the body).
inline constexpr const char* kSceneFragmentHead =
    "#version 330 core\n"
    "in vec3 v_position;\n"
    "in vec3 v_normal;\n"
    "in vec3 v_albedo;\n"
    "in float v_across;            // stripe half widths from its centre line (markings)\n"
    "out vec4 o_colour;\n"
    "uniform int u_material;      // 0 ground, 1 asphalt, 2 marking\n"
    "uniform uint u_seed;\n"
    "uniform vec2 u_noise_offset; // m, origin of the noise lattice relative to the mesh\n"
    "uniform vec3 u_eye;          // m, camera relative to the mesh origin\n"
    "uniform vec3 u_sun_dir;\n"
    "uniform vec3 u_sun_colour;\n"
    "uniform float u_sun_intensity;\n"
    "uniform float u_ambient;\n"
    "uniform float u_exposure;\n"
    "uniform float u_fog_density;\n"
    "uniform vec3 u_fog_colour;\n";

inline constexpr const char* kSceneFragmentBody = R"(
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
  uint s = (u_seed ^ (salt * 0x9e3779b9u));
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
void main() {
  vec2 p = v_position.xy + u_noise_offset;
  vec2 dx = dFdx(p), dy = dFdy(p);
  float footprint = max(length(dx), length(dy));
  vec3 albedo = v_albedo;
  if (u_material == 1) {  // asphalt: +-10 %
    float n = 0.04 * octave(p, footprint, 5.0, 1u) + 0.035 * octave(p, footprint, 0.9, 2u) +
              0.025 * octave(p, footprint, 0.15, 3u);
    albedo *= 1.0 + n;
  } else if (u_material == 2) {  // paint: slight wear
    float n = 0.03 * octave(p, footprint, 0.5, 5u);
    albedo *= 1.0 + n;
  } else {  // ground: grass with patches of soil
    float patches = 0.5 + 0.5 * (0.7 * octave(p, footprint, 25.0, 7u) +
                                 0.3 * octave(p, footprint, 6.0, 8u));
    vec3 soil = vec3(0.13, 0.10, 0.07);
    albedo = mix(albedo, soil, smoothstep(0.62, 0.85, patches));
    float n = 0.08 * octave(p, footprint, 1.5, 9u);
    albedo *= 1.0 + n;
  }
  vec3 nrm = normalize(v_normal);
  float sun = u_sun_intensity * max(dot(nrm, u_sun_dir), 0.0);
  vec3 lit = albedo * (u_ambient + sun) * u_sun_colour * u_exposure;
  float fog = exp(-u_fog_density * length(v_position - u_eye));
  vec3 c = mix(u_fog_colour * u_exposure, lit, fog);
  float alpha = 1.0;
  if (u_material == 2) {  // box-filtered coverage of the pixel across the stripe |across| <= 1
    float f = max(length(vec2(dFdx(v_across), dFdy(v_across))), 1e-6);
    alpha = clamp((min(v_across + 0.5 * f, 1.0) - max(v_across - 0.5 * f, -1.0)) / f, 0.0, 1.0);
  }
  o_colour = vec4(encodeSrgb(toneMap(c)), alpha);
}
)";

/// Fullscreen triangle at the far plane; drawn last with GL_LEQUAL so it fills only the pixels
/// no surface covered.
inline constexpr const char* kSkyVertex = R"(#version 330 core
void main() {
  vec2 p = vec2(float((gl_VertexID & 1) << 2) - 1.0, float((gl_VertexID & 2) << 1) - 1.0);
  gl_Position = vec4(p, 1.0, 1.0);
}
)";

inline constexpr const char* kSkyFragmentHead =
    "#version 330 core\n"
    "out vec4 o_colour;\n"
    "uniform mat3 u_frag_to_ray;  // gl_FragCoord (x, y, 1) to a world ray\n"
    "uniform vec3 u_sky_zenith;\n"
    "uniform vec3 u_sky_horizon;\n"
    "uniform vec3 u_sun_dir;\n"
    "uniform vec3 u_sun_colour;\n"
    "uniform float u_sun_intensity;\n"
    "uniform float u_exposure;\n"
    "uniform float u_veil;       // 0..1, fog veil over the sky\n";

inline constexpr const char* kSkyFragmentBody = R"(
void main() {
  vec3 ray = normalize(u_frag_to_ray * vec3(gl_FragCoord.xy, 1.0));
  float up = max(ray.z, 0.0);
  vec3 sky = mix(u_sky_horizon, u_sky_zenith, sqrt(up));
  float cs = max(dot(ray, u_sun_dir), 0.0);
  float halo = cs * cs;
  halo *= halo;
  halo *= halo;
  halo *= halo;  // cs^16
  vec3 sun = u_sun_colour * u_sun_intensity * (0.25 * halo + 8.0 * step(0.99999, cs));
  sky += sun * step(0.0, ray.z);
  // Fog hides the sky behind a uniform veil of the horizon colour.
  sky = mix(sky, u_sky_horizon, u_veil);
  o_colour = vec4(encodeSrgb(toneMap(sky * u_exposure)), 1.0);
}
)";

}  // namespace ades::renderer::shaders
