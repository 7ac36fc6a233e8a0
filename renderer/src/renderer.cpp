#include "ades/renderer/renderer.hpp"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "ades/renderer/scene_mesh.hpp"
#include "ades/renderer/sign_textures.hpp"
#include "shaders.hpp"

namespace ades::renderer {
namespace {

constexpr double kDegToRad = M_PI / 180.0;
// Depth offsets (factor, units) that keep coplanar layers ordered: paint over asphalt over
// ground. The factor term scales with the depth slope, so it holds at grazing angles far away.
constexpr GLfloat kMarkingOffset[2] = {-2.0f, -4.0f};
constexpr GLfloat kAsphaltOffset[2] = {-1.0f, -2.0f};
constexpr GLfloat kPatchOffset[2] = {-1.5f, -3.0f};  // patches between asphalt and paint

// Sun shadows: one map over a square (in the sun's view) holding the bounding sphere of the view
// frustum up to kShadowRangeM. Its centre is snapped to cells of kShadowSnapTexels texels, so
// the static casters are drawn only when the camera enters another cell (into a cached map,
// copied each frame before the vehicles are added) and shadow edges do not crawl.
constexpr int kShadowSize = 1024;        // texels
constexpr int kShadowSnapTexels = 64;    // texels, cell of the map's centre
constexpr double kShadowRangeM = 120.0;  // m, frustum depth the map covers
constexpr double kCasterReachM = 300.0;  // m, casters this far toward the sun still count
constexpr GLfloat kShadowOffset[2] = {2.0f, 4.0f};
// Tunnel cover map: tunnel ceilings seen from above around the camera (1 m texels), re-drawn
// when the camera moves to another kCoverSnapM cell.
constexpr int kCoverSize = 1024;       // texels
constexpr double kCoverHalfM = 512.0;  // m
constexpr double kCoverSnapM = 64.0;   // m
constexpr double kCoverLiftM = 0.3;    // m, a surface up to this far above a ceiling is inside
// Lights.
constexpr int kMaxLamps = 8;                 // street lamps evaluated per frame (nearest)
constexpr double kLampFadeM = 10.0;          // m, the farthest chosen lamps fade out over this
constexpr double kLampAheadM = 20.0;         // m, lamps are ranked by distance from this far ahead
constexpr double kLampGain = 60.0;           // lamp intensity 1 gives 60 / d^2 irradiance
constexpr double kHeadlightGain = 160.0;     // headlight intensity 1 at the beam's centre
constexpr double kHeadlightBelowM = 0.6;     // m, headlights below the camera
constexpr double kHeadlightAheadM = 1.5;     // m, and ahead of it
constexpr double kHeadlightHalfSpanM = 0.7;  // m, half the distance between them
constexpr double kTunnelLight = 0.32;        // irradiance inside tunnels at lamp intensity <= 1
constexpr double kRainFog = 0.0015;          // 1/m, rain's veil as extra fog at rain 1
constexpr int kSignPicturePx = 256;
constexpr int kSkyVertices = 16 * 18 * 6;  // the sky grid of shaders::kSkyVertex

enum Feature : unsigned { kShadows = 1u, kLights = 2u, kRain = 4u, kTunnels = 8u, kWear = 16u };
constexpr unsigned kFeatureCombos = 32;
enum Kind : unsigned { kGround, kAsphalt, kMarking, kObject, kSign, kKinds };
const char* const kKindDefine[kKinds] = {"GROUND", "ASPHALT", "MARKING", "OBJECT", "SIGN"};

// Texture units.
constexpr GLint kShadowUnit = 1, kCoverUnit = 2, kSignUnit = 3;

std::string hex(unsigned v) {
  static const char* digits = "0123456789abcdef";
  std::string out;
  do {
    out.insert(out.begin(), digits[v & 0xfu]);
    v >>= 4;
  } while (v);
  return "0x" + out;
}

std::string glErrorName(GLenum e) {
  switch (e) {
    case GL_INVALID_ENUM:
      return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE:
      return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION:
      return "GL_INVALID_OPERATION";
    case GL_INVALID_FRAMEBUFFER_OPERATION:
      return "GL_INVALID_FRAMEBUFFER_OPERATION";
    case GL_OUT_OF_MEMORY:
      return "GL_OUT_OF_MEMORY";
    default:
      return "GL error " + hex(e);
  }
}

void checkGl(const char* where) {
  const GLenum e = glGetError();
  if (e != GL_NO_ERROR)
    throw RenderError(std::string("renderer: ") + where + ": " + glErrorName(e));
}

GLuint compileShader(GLenum type, const std::vector<const char*>& sources,
                     const std::string& name) {
  const GLuint s = glCreateShader(type);
  if (s == 0) throw RenderError("renderer: glCreateShader failed for " + name);
  glShaderSource(s, static_cast<GLsizei>(sources.size()), sources.data(), nullptr);
  glCompileShader(s);
  GLint ok = GL_FALSE;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    GLint len = 0;
    glGetShaderiv(s, GL_INFO_LOG_LENGTH, &len);
    std::string log(static_cast<size_t>(std::max(len, 1)), '\0');
    glGetShaderInfoLog(s, len, nullptr, log.data());
    glDeleteShader(s);
    throw RenderError("renderer: compiling " + name + " failed: " + log.c_str());
  }
  return s;
}

/// Links kVersion + defines + kFrameBlock + the given sources per stage; binds the Frame block
/// to binding 0 and the samplers to their units.
GLuint buildProgram(const std::string& defines, std::initializer_list<const char*> vertex,
                    std::initializer_list<const char*> fragment, const std::string& name) {
  std::vector<const char*> vs = {shaders::kVersion, defines.c_str(), shaders::kFrameBlock};
  vs.insert(vs.end(), vertex.begin(), vertex.end());
  std::vector<const char*> fs = {shaders::kVersion, defines.c_str(), shaders::kFrameBlock};
  fs.insert(fs.end(), fragment.begin(), fragment.end());
  const GLuint v = compileShader(GL_VERTEX_SHADER, vs, name + " vertex shader");
  GLuint f = 0;
  try {
    f = compileShader(GL_FRAGMENT_SHADER, fs, name + " fragment shader");
  } catch (...) {
    glDeleteShader(v);
    throw;
  }
  const GLuint p = glCreateProgram();
  glAttachShader(p, v);
  glAttachShader(p, f);
  glLinkProgram(p);
  glDeleteShader(v);  // flagged; freed with the program
  glDeleteShader(f);
  GLint ok = GL_FALSE;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    GLint len = 0;
    glGetProgramiv(p, GL_INFO_LOG_LENGTH, &len);
    std::string log(static_cast<size_t>(std::max(len, 1)), '\0');
    glGetProgramInfoLog(p, len, nullptr, log.data());
    glDeleteProgram(p);
    throw RenderError("renderer: linking " + name + " failed: " + log.c_str());
  }
  const GLuint block = glGetUniformBlockIndex(p, "Frame");
  if (block != GL_INVALID_INDEX) glUniformBlockBinding(p, block, 0);
  glUseProgram(p);
  const std::pair<const char*, GLint> samplers[] = {
      {"u_shadow_map", kShadowUnit}, {"u_cover_map", kCoverUnit}, {"u_signs", kSignUnit}};
  for (const auto& [n, unit] : samplers) {
    const GLint loc = glGetUniformLocation(p, n);
    if (loc >= 0) glUniform1i(loc, unit);
  }
  glUseProgram(0);
  return p;
}

void checkFramebuffer(const char* name) {
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE)
    throw RenderError(std::string("renderer: framebuffer ") + name + " incomplete (status " +
                      hex(status) + ")");
}

void put3(float* dst, const Eigen::Vector3d& v, double w) {
  dst[0] = static_cast<float>(v.x());
  dst[1] = static_cast<float>(v.y());
  dst[2] = static_cast<float>(v.z());
  dst[3] = static_cast<float>(w);
}

void putRgb(float* dst, const sim::Rgb& c, double scale, double w) {
  dst[0] = static_cast<float>(c[0] * scale);
  dst[1] = static_cast<float>(c[1] * scale);
  dst[2] = static_cast<float>(c[2] * scale);
  dst[3] = static_cast<float>(w);
}

void putMatrix(float* dst, const Eigen::Matrix4d& m) {
  const Eigen::Matrix4f f = m.cast<float>();
  std::copy(f.data(), f.data() + 16, dst);
}

/// 1/m, the fog density with rain's veil added.
double fogDensity(const sim::Lighting& light) {
  return std::max(0.0, light.fog_density) + kRainFog * std::clamp(light.rain, 0.0, 1.0);
}

double smoothstep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

/// Colours of the picture's transparent and edge pixels replaced by those of the nearest
/// opaque ones (pull-push), so neither the face's edge nor its mipmaps take in the undefined
/// colour outside the shape. Returns BGRA with alpha 255.
cv::Mat bleedPicture(const cv::Mat& bgra) {
  CV_Assert(bgra.type() == CV_8UC4);
  cv::Mat w(bgra.size(), CV_32F), c(bgra.size(), CV_32FC3);
  bool any = false;
  for (int y = 0; y < bgra.rows; ++y)
    for (int x = 0; x < bgra.cols; ++x) {
      const cv::Vec4b p = bgra.at<cv::Vec4b>(y, x);
      const float k = p[3] >= 250 ? 1.0f : 0.0f;
      any = any || k > 0;
      w.at<float>(y, x) = k;
      c.at<cv::Vec3f>(y, x) = cv::Vec3f(p[0] * k, p[1] * k, p[2] * k);
    }
  cv::Mat out(bgra.size(), CV_8UC4);
  if (!any) {
    cv::Mat bgr;
    cv::cvtColor(bgra, bgr, cv::COLOR_BGRA2BGR);
    cv::cvtColor(bgr, out, cv::COLOR_BGR2BGRA);
    return out;
  }
  std::vector<cv::Mat> ws = {w}, cs = {c};
  while (ws.back().cols > 1 || ws.back().rows > 1) {
    const cv::Size half(std::max(1, ws.back().cols / 2), std::max(1, ws.back().rows / 2));
    cv::Mat w2, c2;
    cv::resize(ws.back(), w2, half, 0, 0, cv::INTER_AREA);
    cv::resize(cs.back(), c2, half, 0, 0, cv::INTER_AREA);
    ws.push_back(w2);
    cs.push_back(c2);
  }
  cv::Mat fill;  // CV_32FC3, straight colour at the current level
  for (size_t k = ws.size(); k-- > 0;) {
    cv::Mat level(ws[k].size(), CV_32FC3);
    cv::Mat up;
    if (!fill.empty()) cv::resize(fill, up, ws[k].size(), 0, 0, cv::INTER_LINEAR);
    for (int y = 0; y < level.rows; ++y)
      for (int x = 0; x < level.cols; ++x) {
        const float wk = ws[k].at<float>(y, x);
        level.at<cv::Vec3f>(y, x) = wk > 1e-4f   ? cs[k].at<cv::Vec3f>(y, x) / wk
                                    : up.empty() ? cv::Vec3f(128, 128, 128)
                                                 : up.at<cv::Vec3f>(y, x);
      }
    fill = level;
  }
  for (int y = 0; y < bgra.rows; ++y)
    for (int x = 0; x < bgra.cols; ++x) {
      const cv::Vec4b p = bgra.at<cv::Vec4b>(y, x);
      const cv::Vec3f f = fill.at<cv::Vec3f>(y, x);
      out.at<cv::Vec4b>(y, x) =
          p[3] >= 250 ? cv::Vec4b(p[0], p[1], p[2], 255)
                      : cv::Vec4b(cv::saturate_cast<uchar>(f[0]), cv::saturate_cast<uchar>(f[1]),
                                  cv::saturate_cast<uchar>(f[2]), 255);
    }
  return out;
}

/// Per-vehicle instance attributes (locations 6..10 of the object vertex shader).
struct Instance {
  float front[3];    // m, front bumper centre relative to the road mesh origin
  float heading[2];  // cos, sin
  float size[3];     // m, length, width, height
  float colour[3];   // linear body albedo
  std::int32_t id;
};
static_assert(sizeof(Instance) == 48, "tight instance layout");

}  // namespace

struct Renderer::Impl {
  sim::CameraParams camera;
  RenderParams params;
  OSMesaContext context = nullptr;
  unsigned char default_buffer[4] = {0, 0, 0, 0};  // 1x1 window buffer; never drawn to

  // Multisampled render target (0 when msaa_samples == 1) and the single-sample target that
  // is rendered into directly or resolved into, then read back. The ID target (made on first
  // use) is single-sample.
  GLuint msaa_fbo = 0, msaa_colour = 0, msaa_depth = 0;
  GLuint fbo = 0, colour = 0, depth = 0;
  GLuint pass_ids = 0;  ///< R32I, the colour target's second attachment (one-pass ids)
  cv::Mat readback;     ///< the colour buffer as read, BGRA
  GLuint id_fbo = 0, id_colour = 0, id_depth = 0;
  GLuint shadow_fbo = 0, shadow_tex = 0;
  GLuint static_fbo = 0, static_tex = 0;  // static casters only, for the current shadow cell
  GLuint cover_fbo = 0, cover_tex = 0;
  GLuint sign_tex = 0;

  // Programs: surfaces by kind and feature set (built on first use), and the fixed ones.
  std::array<GLuint, kKinds * kFeatureCombos> surface_programs{};
  GLuint sky_program = 0, depth_program = 0, id_object_program = 0, id_road_program = 0;
  GLint sky_frag_to_ray = -1, sky_veil = -1, sky_viewport = -1, depth_light = -1;

  GLuint frame_ubo = 0;
  GLuint scene_vao = 0, sky_vao = 0, vbo = 0, ibo = 0;
  GLuint world_vao = 0, world_vbo = 0, world_ibo = 0;
  GLuint vehicle_vao = 0, vehicle_vbo = 0, vehicle_ibo = 0, instance_vbo = 0;
  size_t instance_capacity = 0;  // vehicles the instance buffer holds

  // Scene state from setScene().
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector2d noise_offset = Eigen::Vector2d::Zero();
  IndexRange markings, asphalt, ground, patches, shoulders;
  SceneMesh scene_mesh;     // the road mesh as built, kept to add the shoulders of a world to
  sim::Rgb road_albedo{};   // linear, the asphalt's (shoulders are paved with it)
  double marking_wear = 0;  // 0..1, MarkingStyle::wear (the WEAR variant of the paint)
  std::uint32_t seed = 0;
  std::vector<Eigen::Vector3d> road_points;  // lane shape points: ground height under signs

  // World state from setWorld().
  Eigen::Vector3d world_origin = Eigen::Vector3d::Zero();
  std::vector<WorldChunk> chunks;
  std::vector<std::pair<float, std::uint32_t>> visible_chunks;  // per pass; capacity kept
  IndexRange tunnel_ceilings;
  std::vector<Eigen::Vector3d> street_lamps;  // m, world
  double cover_top = 0, cover_bottom = 0;     // m, z range of the tunnel ceilings (padded)
  bool cover_valid = false;
  Eigen::Vector2d cover_centre = Eigen::Vector2d::Zero();  // m, mesh coords of the cover map
  Eigen::Matrix4d cover_matrix = Eigen::Matrix4d::Identity();

  VehicleMeshes vehicle_shapes;
  /// Per frame: the vehicles in view (cars, then trucks) and those that may cast a shadow into
  /// the shadow map (cars, then trucks); capacity kept.
  std::vector<Instance> instances;
  struct InstanceSet {
    size_t first = 0, cars = 0, trucks = 0;
  } view_set, shadow_set;

  /// Mirrors the GLSL Frame block (std140: vec4 and mat4 members only).
  struct FrameBlock {
    float view_proj[16];
    float shadow_matrix[16];
    float cover_matrix[16];
    float eye[4];
    float sun[4];
    float sun_colour[4];
    float sky_zenith[4];
    float sky_horizon[4];
    float head_left[4];
    float head_right[4];
    float head_dir[4];
    float lamps[kMaxLamps][4];
    float misc[4];
    float noise[4];
    float tunnel[4];
    std::uint32_t ints[4];
  };
  FrameBlock frame{};

  ~Impl() {
    if (!context) return;
    if (makeCurrentNoThrow()) {
      const GLuint fbos[] = {msaa_fbo, fbo, id_fbo, shadow_fbo, static_fbo, cover_fbo};
      glDeleteFramebuffers(6, fbos);
      const GLuint rbs[] = {msaa_colour, msaa_depth, colour, depth, id_colour, id_depth, pass_ids};
      glDeleteRenderbuffers(7, rbs);
      const GLuint texs[] = {shadow_tex, static_tex, cover_tex, sign_tex};
      glDeleteTextures(4, texs);
      const GLuint bufs[] = {vbo,         ibo,         world_vbo,    world_ibo,
                             vehicle_vbo, vehicle_ibo, instance_vbo, frame_ubo};
      glDeleteBuffers(8, bufs);
      const GLuint vaos[] = {scene_vao, sky_vao, world_vao, vehicle_vao};
      glDeleteVertexArrays(4, vaos);
      for (const GLuint p : surface_programs)
        if (p) glDeleteProgram(p);
      for (const GLuint p : {sky_program, depth_program, id_object_program, id_road_program})
        if (p) glDeleteProgram(p);
    }
    OSMesaDestroyContext(context);
  }

  bool makeCurrentNoThrow() {
    if (OSMesaGetCurrentContext() == context) return true;
    return OSMesaMakeCurrent(context, default_buffer, GL_UNSIGNED_BYTE, 1, 1) == GL_TRUE;
  }

  void makeCurrent() {
    if (!makeCurrentNoThrow()) throw RenderError("renderer: OSMesaMakeCurrent failed");
  }

  void createContext() {
    const int attribs[] = {OSMESA_FORMAT,
                           OSMESA_RGBA,
                           OSMESA_DEPTH_BITS,
                           0,
                           OSMESA_STENCIL_BITS,
                           0,
                           OSMESA_ACCUM_BITS,
                           0,
                           OSMESA_PROFILE,
                           OSMESA_CORE_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION,
                           3,
                           OSMESA_CONTEXT_MINOR_VERSION,
                           3,
                           0};
    context = OSMesaCreateContextAttribs(attribs, nullptr);
    if (!context) throw RenderError("renderer: OSMesaCreateContextAttribs (GL 3.3 core) failed");
    makeCurrent();
    GLint major = 0, minor = 0;
    glGetIntegerv(GL_MAJOR_VERSION, &major);
    glGetIntegerv(GL_MINOR_VERSION, &minor);
    if (major * 10 + minor < 33)
      throw RenderError("renderer: need OpenGL 3.3 core, got " + std::to_string(major) + "." +
                        std::to_string(minor));
    has_copy_image = major * 10 + minor >= 43;
    GLint extensions = 0;
    glGetIntegerv(GL_NUM_EXTENSIONS, &extensions);
    for (GLint i = 0; i < extensions && !has_copy_image; ++i) {
      const GLubyte* e = glGetStringi(GL_EXTENSIONS, static_cast<GLuint>(i));
      has_copy_image = e && std::string(reinterpret_cast<const char*>(e)) == "GL_ARB_copy_image";
    }
  }

  void createTargets() {
    const int w = camera.width, h = camera.height;
    GLint max_size = 0, max_samples = 0;
    glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
    glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
    if (w > max_size || h > max_size)
      throw RenderError("renderer: frame " + std::to_string(w) + "x" + std::to_string(h) +
                        " exceeds GL_MAX_RENDERBUFFER_SIZE " + std::to_string(max_size));
    if (params.msaa_samples > max_samples && params.msaa_samples > 1)
      throw RenderError("renderer: msaa_samples " + std::to_string(params.msaa_samples) +
                        " exceeds GL_MAX_SAMPLES " + std::to_string(max_samples));

    glGenFramebuffers(1, &fbo);
    glGenRenderbuffers(1, &colour);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glBindRenderbuffer(GL_RENDERBUFFER, colour);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour);
    if (params.msaa_samples == 1) {
      glGenRenderbuffers(1, &depth);
      glBindRenderbuffer(GL_RENDERBUFFER, depth);
      glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, w, h);
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
      glGenRenderbuffers(1, &pass_ids);
      glBindRenderbuffer(GL_RENDERBUFFER, pass_ids);
      glRenderbufferStorage(GL_RENDERBUFFER, GL_R32I, w, h);
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_RENDERBUFFER, pass_ids);
    }
    checkFramebuffer("single-sample");

    if (params.msaa_samples > 1) {
      glGenFramebuffers(1, &msaa_fbo);
      glGenRenderbuffers(1, &msaa_colour);
      glGenRenderbuffers(1, &msaa_depth);
      glBindFramebuffer(GL_FRAMEBUFFER, msaa_fbo);
      glBindRenderbuffer(GL_RENDERBUFFER, msaa_colour);
      glRenderbufferStorageMultisample(GL_RENDERBUFFER, params.msaa_samples, GL_RGBA8, w, h);
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, msaa_colour);
      glBindRenderbuffer(GL_RENDERBUFFER, msaa_depth);
      glRenderbufferStorageMultisample(GL_RENDERBUFFER, params.msaa_samples, GL_DEPTH_COMPONENT24,
                                       w, h);
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, msaa_depth);
      checkFramebuffer("multisampled");
    }
    glBindRenderbuffer(GL_RENDERBUFFER, 0);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    checkGl("creating framebuffers");
  }

  /// A depth texture for comparison lookups (border depth 1) and a framebuffer drawing into it.
  static void createDepthMap(int size, GLenum compare, GLuint& tex, GLuint& fb, const char* name) {
    glGenTextures(1, &tex);
    glBindTexture(GL_TEXTURE_2D, tex);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT24, size, size, 0, GL_DEPTH_COMPONENT,
                 GL_UNSIGNED_INT, nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_BORDER);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_BORDER);
    const GLfloat border[4] = {1.0f, 1.0f, 1.0f, 1.0f};
    glTexParameterfv(GL_TEXTURE_2D, GL_TEXTURE_BORDER_COLOR, border);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_FUNC, static_cast<GLint>(compare));
    glBindTexture(GL_TEXTURE_2D, 0);
    glGenFramebuffers(1, &fb);
    glBindFramebuffer(GL_FRAMEBUFFER, fb);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, tex, 0);
    glDrawBuffer(GL_NONE);
    glReadBuffer(GL_NONE);
    checkFramebuffer(name);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
  }

  static void objectAttributes(GLsizei stride) {
    const auto at = [](size_t offset) { return reinterpret_cast<const void*>(offset); };
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, at(offsetof(ObjectVertex, position)));
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride, at(offsetof(ObjectVertex, normal)));
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(2, 3, GL_FLOAT, GL_FALSE, stride, at(offsetof(ObjectVertex, albedo)));
    glEnableVertexAttribArray(3);
    glVertexAttribPointer(3, 2, GL_FLOAT, GL_FALSE, stride, at(offsetof(ObjectVertex, uv)));
    glEnableVertexAttribArray(4);
    glVertexAttribPointer(4, 4, GL_FLOAT, GL_FALSE, stride, at(offsetof(ObjectVertex, material)));
    glEnableVertexAttribArray(5);
    glVertexAttribIPointer(5, 1, GL_INT, stride, at(offsetof(ObjectVertex, id)));
  }

  /// Points the instance attributes at the instance buffer from the first'th instance on.
  void pointInstances(size_t first) {
    glBindBuffer(GL_ARRAY_BUFFER, instance_vbo);
    const GLsizei stride = sizeof(Instance);
    const size_t base = first * sizeof(Instance);
    const auto at = [&](size_t offset) { return reinterpret_cast<const void*>(base + offset); };
    glVertexAttribPointer(6, 3, GL_FLOAT, GL_FALSE, stride, at(offsetof(Instance, front)));
    glVertexAttribPointer(7, 2, GL_FLOAT, GL_FALSE, stride, at(offsetof(Instance, heading)));
    glVertexAttribPointer(8, 3, GL_FLOAT, GL_FALSE, stride, at(offsetof(Instance, size)));
    glVertexAttribPointer(9, 3, GL_FLOAT, GL_FALSE, stride, at(offsetof(Instance, colour)));
    glVertexAttribIPointer(10, 1, GL_INT, stride, at(offsetof(Instance, id)));
    glBindBuffer(GL_ARRAY_BUFFER, 0);
  }

  void createPrograms() {
    using namespace shaders;
    sky_program = buildProgram("", {kCommon, kSkyVertex}, {kSkyFragment}, "sky program");
    sky_frag_to_ray = glGetUniformLocation(sky_program, "u_frag_to_ray");
    sky_veil = glGetUniformLocation(sky_program, "u_veil");
    sky_viewport = glGetUniformLocation(sky_program, "u_viewport");

    glGenBuffers(1, &frame_ubo);
    glBindBuffer(GL_UNIFORM_BUFFER, frame_ubo);
    glBufferData(GL_UNIFORM_BUFFER, sizeof(FrameBlock), nullptr, GL_DYNAMIC_DRAW);
    glBindBuffer(GL_UNIFORM_BUFFER, 0);

    glGenVertexArrays(1, &scene_vao);
    glGenVertexArrays(1, &sky_vao);
    glGenBuffers(1, &vbo);
    glGenBuffers(1, &ibo);
    glBindVertexArray(scene_vao);
    glBindBuffer(GL_ARRAY_BUFFER, vbo);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibo);
    const GLsizei stride = sizeof(MeshVertex);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride,
                          reinterpret_cast<const void*>(offsetof(MeshVertex, position)));
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride,
                          reinterpret_cast<const void*>(offsetof(MeshVertex, normal)));
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(2, 3, GL_FLOAT, GL_FALSE, stride,
                          reinterpret_cast<const void*>(offsetof(MeshVertex, albedo)));
    glEnableVertexAttribArray(3);
    glVertexAttribPointer(3, 3, GL_FLOAT, GL_FALSE, stride,
                          reinterpret_cast<const void*>(offsetof(MeshVertex, lateral)));
    glEnableVertexAttribArray(4);
    glVertexAttribPointer(4, 1, GL_FLOAT, GL_FALSE, stride,
                          reinterpret_cast<const void*>(offsetof(MeshVertex, across)));

    // Static world: instance attributes disabled (constant values set per draw).
    glGenVertexArrays(1, &world_vao);
    glGenBuffers(1, &world_vbo);
    glGenBuffers(1, &world_ibo);
    glBindVertexArray(world_vao);
    glBindBuffer(GL_ARRAY_BUFFER, world_vbo);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, world_ibo);
    objectAttributes(sizeof(ObjectVertex));

    // Vehicles: the unit shapes, instanced.
    vehicle_shapes = buildVehicleMeshes();
    glGenVertexArrays(1, &vehicle_vao);
    glGenBuffers(1, &vehicle_vbo);
    glGenBuffers(1, &vehicle_ibo);
    glGenBuffers(1, &instance_vbo);
    glBindVertexArray(vehicle_vao);
    glBindBuffer(GL_ARRAY_BUFFER, vehicle_vbo);
    glBufferData(GL_ARRAY_BUFFER,
                 static_cast<GLsizeiptr>(vehicle_shapes.vertices.size() * sizeof(ObjectVertex)),
                 vehicle_shapes.vertices.data(), GL_STATIC_DRAW);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, vehicle_ibo);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER,
                 static_cast<GLsizeiptr>(vehicle_shapes.indices.size() * sizeof(std::uint32_t)),
                 vehicle_shapes.indices.data(), GL_STATIC_DRAW);
    objectAttributes(sizeof(ObjectVertex));
    for (GLuint a = 6; a <= 10; ++a) {
      glEnableVertexAttribArray(a);
      glVertexAttribDivisor(a, 1);
    }
    glBindVertexArray(0);
    glBindBuffer(GL_ARRAY_BUFFER, 0);
    instances.reserve(64);
    ensureInstanceCapacity(64);
    checkGl("creating programs");
  }

  void ensureInstanceCapacity(size_t n) {
    if (n <= instance_capacity) return;
    instance_capacity = std::max(n, 2 * instance_capacity);
    glBindBuffer(GL_ARRAY_BUFFER, instance_vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(instance_capacity * sizeof(Instance)),
                 nullptr, GL_STREAM_DRAW);
    glBindBuffer(GL_ARRAY_BUFFER, 0);
  }

  /// Depth-only program for the shadow and cover maps (built on first use).
  GLuint depthProgram() {
    if (!depth_program) {
      depth_program = buildProgram("#define DEPTH_ONLY\n", {shaders::kObjectVertex},
                                   {shaders::kDepthFragment}, "depth program");
      depth_light = glGetUniformLocation(depth_program, "u_light");
    }
    return depth_program;
  }

  /// ID programs (built on first use).
  void ensureIdPrograms() {
    if (!id_object_program)
      id_object_program =
          buildProgram("", {shaders::kObjectVertex}, {shaders::kIdFragment}, "object id program");
    if (!id_road_program)
      id_road_program = buildProgram("#define ROAD\n", {shaders::kRoadVertex},
                                     {shaders::kIdFragment}, "road id program");
  }

  /// The program for a surface kind with the given features (built on first use).
  GLuint surfaceProgram(Kind kind, unsigned features) {
    GLuint& p = surface_programs[kind * kFeatureCombos + features];
    if (p) return p;
    std::string defines = std::string("#define ") + kKindDefine[kind] + "\n";
    if (features & kShadows) defines += "#define SHADOWS\n";
    if (features & kLights) defines += "#define LIGHTS\n";
    if (features & kRain) defines += "#define RAIN\n";
    if (features & kTunnels) defines += "#define TUNNELS\n";
    if (features & kWear) defines += "#define WEAR\n";
    const std::string name =
        std::string(kKindDefine[kind]) + " program (features " + std::to_string(features) + ")";
    using namespace shaders;
    if (kind == kObject || kind == kSign)
      p = buildProgram(defines, {kObjectVertex}, {kCommon, kObjectFragment}, name);
    else
      p = buildProgram(defines, {kRoadVertex}, {kCommon, kRoadFragment}, name);
    return p;
  }

  void drawRange(const IndexRange& r) {
    if (r.count == 0) return;
    glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(r.count), GL_UNSIGNED_INT,
                   reinterpret_cast<const void*>(static_cast<std::uintptr_t>(r.first) *
                                                 sizeof(std::uint32_t)));
  }

  void drawInstanced(const IndexRange& r, size_t count) {
    if (r.count == 0 || count == 0) return;
    glDrawElementsInstanced(
        GL_TRIANGLES, static_cast<GLsizei>(r.count), GL_UNSIGNED_INT,
        reinterpret_cast<const void*>(static_cast<std::uintptr_t>(r.first) * sizeof(std::uint32_t)),
        static_cast<GLsizei>(count));
  }

  /// Constant instance attributes for the static world (its offset from the road origin).
  void staticInstance() {
    const Eigen::Vector3d off = world_origin - origin;
    glVertexAttrib3f(6, static_cast<float>(off.x()), static_cast<float>(off.y()),
                     static_cast<float>(off.z()));
    glVertexAttrib2f(7, 1.0f, 0.0f);
    glVertexAttrib3f(8, 1.0f, 1.0f, 1.0f);
    glVertexAttrib3f(9, 1.0f, 1.0f, 1.0f);
    glVertexAttribI4i(10, 0, 0, 0, 1);
  }

  bool hasWorld() const { return !chunks.empty(); }

  /// True when the box with these corners lies wholly outside one clipping plane of m
  /// (clip = m (p, 1), inside -w <= x, y, z <= w).
  static bool outside(const Eigen::Matrix4d& m, const Eigen::Vector3d* corners, int n) {
    std::array<Eigen::Vector4d, 8> c;
    for (int i = 0; i < n; ++i) c[static_cast<size_t>(i)] = m * corners[i].homogeneous();
    for (int axis = 0; axis < 3; ++axis)
      for (const double sign : {-1.0, 1.0}) {
        bool all = true;
        for (int i = 0; i < n && all; ++i) {
          const Eigen::Vector4d& q = c[static_cast<size_t>(i)];
          all = sign * q[axis] > q.w();
        }
        if (all) return true;
      }
    return false;
  }

  /// The chunks not outside m, nearest (to the eye) first, into visible_chunks.
  void collectChunks(const Eigen::Matrix4d& m, const Eigen::Vector3d& eye) {
    visible_chunks.clear();
    const Eigen::Vector3d off = world_origin - origin;
    for (std::uint32_t k = 0; k < chunks.size(); ++k) {
      const WorldChunk& ch = chunks[k];
      const Eigen::Vector3d lo = Eigen::Vector3d(ch.lo[0], ch.lo[1], ch.lo[2]) + off;
      const Eigen::Vector3d hi = Eigen::Vector3d(ch.hi[0], ch.hi[1], ch.hi[2]) + off;
      Eigen::Vector3d corners[8];
      for (int i = 0; i < 8; ++i)
        corners[i] = Eigen::Vector3d((i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(),
                                     (i & 4) ? hi.z() : lo.z());
      if (outside(m, corners, 8)) continue;
      const Eigen::Vector3d nearest = eye.cwiseMax(lo).cwiseMin(hi);
      visible_chunks.emplace_back(static_cast<float>((nearest - eye).squaredNorm()), k);
    }
    std::sort(visible_chunks.begin(), visible_chunks.end());
  }

  /// Fills the instance buffer with the vehicles not outside view (cars, then trucks) and, when
  /// light is given, those not outside the sun's box. Ids keep the index in the vector.
  void uploadVehicles(const std::vector<sim::VehicleState>& vehicles, const Eigen::Matrix4d& view,
                      const Eigen::Matrix4d* light) {
    instances.clear();
    view_set = shadow_set = InstanceSet{};
    for (const int pass : {0, 1}) {
      if (pass == 1 && !light) break;
      const Eigen::Matrix4d& m = pass == 0 ? view : *light;
      InstanceSet& set = pass == 0 ? view_set : shadow_set;
      set.first = instances.size();
      for (const bool truck : {false, true}) {
        for (size_t i = 0; i < vehicles.size(); ++i) {
          const sim::VehicleState& v = vehicles[i];
          if (v.truck != truck) continue;
          if (!v.front_m.allFinite() || !std::isfinite(v.heading_rad) ||
              !(v.length_m > 0 && v.length_m < 1e4) || !(v.width_m > 0 && v.width_m < 1e4) ||
              !(v.height_m > 0 && v.height_m < 1e4))
            continue;
          const Eigen::Vector3d f = v.front_m - origin;
          const Eigen::Vector3d ax(std::cos(v.heading_rad), std::sin(v.heading_rad), 0.0);
          const Eigen::Vector3d ay(-ax.y(), ax.x(), 0.0);
          Eigen::Vector3d corners[8];
          for (int k = 0; k < 8; ++k)
            corners[k] = f - ((k & 1) ? v.length_m : 0.0) * ax +
                         ((k & 2) ? 0.5 : -0.5) * v.width_m * ay +
                         ((k & 4) ? v.height_m : 0.0) * Eigen::Vector3d::UnitZ();
          if (outside(m, corners, 8)) continue;
          Instance in;
          in.front[0] = static_cast<float>(f.x());
          in.front[1] = static_cast<float>(f.y());
          in.front[2] = static_cast<float>(f.z());
          in.heading[0] = static_cast<float>(ax.x());
          in.heading[1] = static_cast<float>(ax.y());
          in.size[0] = static_cast<float>(v.length_m);
          in.size[1] = static_cast<float>(v.width_m);
          in.size[2] = static_cast<float>(v.height_m);
          for (size_t c = 0; c < 3; ++c) in.colour[c] = std::clamp(v.colour[c], 0.0f, 1.0f);
          in.id = kIdVehicleBase + static_cast<std::int32_t>(i);
          instances.push_back(in);
          ++(truck ? set.trucks : set.cars);
        }
      }
    }
    if (instances.empty()) return;
    ensureInstanceCapacity(instances.size());
    glBindBuffer(GL_ARRAY_BUFFER, instance_vbo);
    glBufferSubData(GL_ARRAY_BUFFER, 0,
                    static_cast<GLsizeiptr>(instances.size() * sizeof(Instance)), instances.data());
    glBindBuffer(GL_ARRAY_BUFFER, 0);
  }

  /// Draws a set of vehicles with the bound program (their shadow proxies when shadow).
  void drawVehicles(const InstanceSet& set, bool shadow = false) {
    if (set.cars + set.trucks == 0) return;
    glBindVertexArray(vehicle_vao);
    if (set.cars > 0) {
      pointInstances(set.first);
      drawInstanced(shadow ? vehicle_shapes.car_shadow : vehicle_shapes.car, set.cars);
    }
    if (set.trucks > 0) {
      pointInstances(set.first + set.cars);
      drawInstanced(shadow ? vehicle_shapes.truck_shadow : vehicle_shapes.truck, set.trucks);
    }
  }

  /// Frame matrices and camera-derived values.
  struct View {
    Eigen::Matrix4d view_proj;
    Eigen::Matrix3d r_cv;  // world to camera
    Eigen::Vector3d eye;   // mesh coords
    Eigen::Vector3d forward_h;
  };

  View viewOf(const sim::PinholeCamera& cam) const {
    View v;
    for (int i = 0; i < 3; ++i)
      v.r_cv.col(i) = cam.toCamera(cam.position() + Eigen::Vector3d::Unit(i));
    Eigen::Matrix3d r_gl = v.r_cv;
    r_gl.row(1) *= -1.0;
    r_gl.row(2) *= -1.0;
    v.eye = cam.position() - origin;
    Eigen::Matrix4d view = Eigen::Matrix4d::Identity();
    view.topLeftCorner<3, 3>() = r_gl;
    view.topRightCorner<3, 1>() = -r_gl * v.eye;
    Eigen::Matrix4d proj = cam.glProjection(params.near_m, params.far_m).cast<double>();
    proj.row(1) *= -1.0;  // GL row 0 is the image's top row
    v.view_proj = proj * view;
    Eigen::Vector3d f = v.r_cv.row(2).transpose();
    f.z() = 0;
    v.forward_h = f.norm() > 1e-9 ? Eigen::Vector3d(f.normalized()) : Eigen::Vector3d::UnitX();
    return v;
  }

  /// Orthographic sun view (mesh coords to NDC) over the square that holds the near frustum's
  /// bounding sphere wherever its centre lies in the current snap cell; sets shadow_key and the
  /// shadow lookup values of the frame block.
  Eigen::Matrix4d fitShadow(const sim::PinholeCamera& cam, const View& v,
                            const Eigen::Vector3d& sun) {
    const Eigen::Vector3d ref =
        std::abs(sun.z()) > 0.99 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d lx = ref.cross(sun).normalized();
    const Eigen::Vector3d ly = sun.cross(lx);
    // Bounding sphere of the frustum slice [near, D]: centre c on the axis, radius r.
    const double th = (cam.width() / 2.0) / cam.fx(), tv = (cam.height() / 2.0) / cam.fy();
    const double k = th * th + tv * tv;
    const double d = std::min(kShadowRangeM, params.far_m), n = params.near_m;
    double c = (d + n) * (1 + k) / 2, r;
    if (c > d) {
      c = d;
      r = d * std::sqrt(k);
    } else {
      r = std::sqrt((d - c) * (d - c) + d * d * k);
    }
    // Half size h of the square: r plus the slack of a snapped centre (half a cell diagonal),
    // a cell being kShadowSnapTexels texels of 2 h / kShadowSize.
    const double h = r / (1.0 - std::sqrt(0.5) * 2.0 * kShadowSnapTexels / kShadowSize);
    const double cell = 2.0 * h * kShadowSnapTexels / kShadowSize;
    const Eigen::Vector3d centre = v.eye + c * Eigen::Vector3d(v.r_cv.row(2).transpose());
    shadow_key.cx = static_cast<std::int64_t>(std::llround(centre.dot(lx) / cell));
    shadow_key.cy = static_cast<std::int64_t>(std::llround(centre.dot(ly) / cell));
    shadow_key.cz = static_cast<std::int64_t>(std::llround(centre.dot(sun) / cell));
    shadow_key.sun = sun;
    shadow_key.world = world_revision;
    const double cx = shadow_key.cx * cell, cy = shadow_key.cy * cell, cz = shadow_key.cz * cell;
    const double zmax = cz + h + cell + kCasterReachM, zmin = cz - h - cell - 10.0;
    Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
    m.row(0) << lx.transpose() / h, -cx / h;
    m.row(1) << ly.transpose() / h, -cy / h;
    // depth (zmax - p.sun) / (zmax - zmin) in [0, 1], as NDC 2 depth - 1
    const double span = zmax - zmin;
    m.row(2) << -2.0 * sun.transpose() / span, 2.0 * zmax / span - 1.0;
    m(3, 3) = 1.0;
    Eigen::Matrix4d to_tex = Eigen::Matrix4d::Identity();
    to_tex.topLeftCorner<3, 3>() *= 0.5;
    to_tex.topRightCorner<3, 1>().setConstant(0.5);
    putMatrix(frame.shadow_matrix, to_tex * m);
    frame.misc[1] = static_cast<float>(0.75 / kShadowSize);
    frame.noise[3] = static_cast<float>(2.0 * h / kShadowSize);  // normal offset: one texel
    return m;
  }

  /// Renders the tunnel ceilings from above around the camera when it entered another cell.
  void updateCover(const View& v) {
    const Eigen::Vector2d cell = (v.eye.head<2>() / kCoverSnapM).array().round().matrix();
    const Eigen::Vector2d centre = cell * kCoverSnapM;
    if (!cover_valid || centre != cover_centre) {
      cover_centre = centre;
      cover_valid = true;
      const double span = cover_top - cover_bottom;
      Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
      m(0, 0) = 1.0 / kCoverHalfM;
      m(0, 3) = -centre.x() / kCoverHalfM;
      m(1, 1) = 1.0 / kCoverHalfM;
      m(1, 3) = -centre.y() / kCoverHalfM;
      m(2, 2) = -2.0 / span;  // depth (top - z) / span
      m(2, 3) = 2.0 * cover_top / span - 1.0;
      m(3, 3) = 1.0;
      glBindFramebuffer(GL_FRAMEBUFFER, cover_fbo);
      glViewport(0, 0, kCoverSize, kCoverSize);
      glDisable(GL_CULL_FACE);
      glDisable(GL_BLEND);
      glDisable(GL_POLYGON_OFFSET_FILL);
      glEnable(GL_DEPTH_TEST);
      glDepthFunc(GL_LESS);
      glDepthMask(GL_TRUE);
      glClearDepth(1.0);
      glClear(GL_DEPTH_BUFFER_BIT);
      glUseProgram(depthProgram());
      const Eigen::Matrix4f mf = m.cast<float>();
      glUniformMatrix4fv(depth_light, 1, GL_FALSE, mf.data());
      glBindVertexArray(world_vao);
      staticInstance();
      drawRange(tunnel_ceilings);
      // Receivers: (top - (z + lift)) / span, so up to kCoverLiftM above a ceiling is inside.
      Eigen::Matrix4d t = Eigen::Matrix4d::Zero();
      t(0, 0) = 0.5 / kCoverHalfM;
      t(0, 3) = 0.5 - 0.5 * centre.x() / kCoverHalfM;
      t(1, 1) = 0.5 / kCoverHalfM;
      t(1, 3) = 0.5 - 0.5 * centre.y() / kCoverHalfM;
      t(2, 2) = -1.0 / span;
      t(2, 3) = (cover_top - kCoverLiftM) / span;
      t(3, 3) = 1.0;
      cover_matrix = t;
    }
    putMatrix(frame.cover_matrix, cover_matrix);
  }

  /// The frame block for a view and lighting; returns the feature set of the surfaces.
  unsigned prepareFrame(const sim::PinholeCamera& cam, const View& v, const sim::Lighting& light,
                        const std::vector<sim::VehicleState>& vehicles, bool for_ids) {
    putMatrix(frame.view_proj, v.view_proj);
    const double el = light.sun_elevation_deg * kDegToRad, az = light.sun_azimuth_deg * kDegToRad;
    const Eigen::Vector3d sun(std::sin(az) * std::cos(el), std::cos(az) * std::cos(el),
                              std::sin(el));
    // The sun sets: no direct light below the horizon, the sky darkens through twilight.
    const double sun_gain = smoothstep(-2.0, 2.0, light.sun_elevation_deg);
    const double sky_gain = light.sun_elevation_deg >= 0
                                ? 1.0
                                : 0.05 + 0.95 * smoothstep(-12.0, 0.0, light.sun_elevation_deg);
    const double sun_intensity = std::max(0.0, light.sun_intensity) * sun_gain;
    const double rain = std::clamp(light.rain, 0.0, 1.0);
    put3(frame.eye, v.eye, fogDensity(light));
    put3(frame.sun, sun, sun_intensity);
    putRgb(frame.sun_colour, light.sun_colour, 1.0, std::max(0.0, light.ambient));
    putRgb(frame.sky_zenith, light.sky_zenith, sky_gain, light.exposure);
    putRgb(frame.sky_horizon, light.sky_horizon, sky_gain, rain);
    const Eigen::Vector3d left(-v.forward_h.y(), v.forward_h.x(), 0.0);
    const Eigen::Vector3d lamp0 =
        v.eye + kHeadlightAheadM * v.forward_h - kHeadlightBelowM * Eigen::Vector3d::UnitZ();
    const double head = std::max(0.0, light.headlight_intensity);
    put3(frame.head_left, lamp0 + kHeadlightHalfSpanM * left, head * kHeadlightGain);
    put3(frame.head_right, lamp0 - kHeadlightHalfSpanM * left,
         std::max(0.0, light.retroreflection));
    const double lamp_intensity = std::max(0.0, light.lamp_intensity);
    put3(frame.head_dir, v.forward_h, lamp_intensity);
    // The nearest street lamps (ranked from a point ahead); the farthest ones fade out so a
    // lamp leaves the set without a jump.
    std::array<std::pair<double, size_t>, kMaxLamps + 1> best;
    size_t nbest = 0;
    if (lamp_intensity > 0) {
      const Eigen::Vector3d ref = cam.position() + kLampAheadM * v.forward_h;
      for (size_t i = 0; i < street_lamps.size(); ++i) {
        const std::pair<double, size_t> cand((street_lamps[i] - ref).norm(), i);
        if (nbest == best.size() && !(cand < best[nbest - 1])) continue;
        size_t k = std::min(nbest, best.size() - 1);
        while (k > 0 && cand < best[k - 1]) {
          best[k] = best[k - 1];
          --k;
        }
        best[k] = cand;
        nbest = std::min(nbest + 1, best.size());
      }
    }
    const size_t nlamps = std::min<size_t>(nbest, kMaxLamps);
    for (size_t k = 0; k < static_cast<size_t>(kMaxLamps); ++k) {
      if (k < nlamps) {
        const double fade =
            nbest > static_cast<size_t>(kMaxLamps)
                ? std::clamp((best[kMaxLamps].first - best[k].first) / kLampFadeM, 0.0, 1.0)
                : 1.0;
        put3(frame.lamps[k], street_lamps[best[k].second] - origin,
             lamp_intensity * kLampGain * fade);
      } else {
        put3(frame.lamps[k], Eigen::Vector3d::Zero(), 0.0);
      }
    }
    frame.misc[0] = static_cast<float>(nlamps);
    frame.misc[2] = static_cast<float>(std::clamp(head, 0.0, 1.0));  // other vehicles' lights
    frame.misc[3] = 0.0f;
    frame.noise[0] = static_cast<float>(noise_offset.x());
    frame.noise[1] = static_cast<float>(noise_offset.y());
    frame.noise[2] = static_cast<float>(params.marking_aa_px / cam.fx());
    const double tunnel_light = kTunnelLight * std::max(1.0, lamp_intensity);
    frame.tunnel[0] = static_cast<float>(tunnel_light * 1.0);
    frame.tunnel[1] = static_cast<float>(tunnel_light * 0.88);
    frame.tunnel[2] = static_cast<float>(tunnel_light * 0.70);
    frame.tunnel[3] = static_cast<float>(marking_wear);
    frame.ints[0] = seed;

    unsigned features = 0;
    if (!for_ids) {
      const bool casters = hasWorld() || !vehicles.empty();
      if (light.shadows && sun_intensity > 0 && casters) features |= kShadows;
      if (head > 0 || nlamps > 0) features |= kLights;
      if (rain > 0) features |= kRain;
      if (tunnel_ceilings.count > 0) features |= kTunnels;
      if (features & kShadows) shadow_light = fitShadow(cam, v, sun);
      if (features & kTunnels) updateCover(v);
    }
    uploadVehicles(vehicles, v.view_proj, (features & kShadows) ? &shadow_light : nullptr);
    glBindBuffer(GL_UNIFORM_BUFFER, frame_ubo);
    glBufferSubData(GL_UNIFORM_BUFFER, 0, sizeof(FrameBlock), &frame);
    glBindBuffer(GL_UNIFORM_BUFFER, 0);
    glBindBufferBase(GL_UNIFORM_BUFFER, 0, frame_ubo);
    return features;
  }
  Eigen::Matrix4d shadow_light = Eigen::Matrix4d::Identity();
  /// What the cached static map shows: the cell and sun it was drawn for, and the world.
  struct ShadowKey {
    std::int64_t cx = 0, cy = 0, cz = 0;
    Eigen::Vector3d sun = Eigen::Vector3d::Zero();
    std::uint64_t world = 0;
    bool operator==(const ShadowKey& o) const {
      return cx == o.cx && cy == o.cy && cz == o.cz && sun == o.sun && world == o.world;
    }
  };
  ShadowKey shadow_key, static_key;
  bool static_valid = false;
  bool has_copy_image = false;       // GL 4.3 or ARB_copy_image: glCopyImageSubData
  std::uint64_t world_revision = 0;  // bumped by setScene and setWorld

  static void beginDepthPass(GLuint framebuffer) {
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
    glViewport(0, 0, kShadowSize, kShadowSize);
    glDisable(GL_CULL_FACE);  // thin one-sided objects (signs, ceilings) cast too
    glDisable(GL_BLEND);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDepthMask(GL_TRUE);
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(kShadowOffset[0], kShadowOffset[1]);
  }

  /// The shadow map of this frame: the static casters (drawn again only for a new key), then
  /// the vehicles.
  void renderShadowMap() {
    const Eigen::Matrix4f m = shadow_light.cast<float>();
    glUseProgram(depthProgram());
    glUniformMatrix4fv(depth_light, 1, GL_FALSE, m.data());
    if (!static_valid || !(static_key == shadow_key)) {
      beginDepthPass(static_fbo);
      glClearDepth(1.0);
      glClear(GL_DEPTH_BUFFER_BIT);
      if (hasWorld()) {
        glBindVertexArray(world_vao);
        staticInstance();
        collectChunks(shadow_light, Eigen::Vector3d::Zero());
        for (const auto& [d, k] : visible_chunks) {
          drawRange(chunks[k].casters);
          drawRange(chunks[k].faces);
        }
      }
      static_key = shadow_key;
      static_valid = true;
    }
    if (has_copy_image) {  // a plain copy of the texels
      glCopyImageSubData(static_tex, GL_TEXTURE_2D, 0, 0, 0, 0, shadow_tex, GL_TEXTURE_2D, 0, 0, 0,
                         0, kShadowSize, kShadowSize, 1);
    } else {
      glBindFramebuffer(GL_READ_FRAMEBUFFER, static_fbo);
      glBindFramebuffer(GL_DRAW_FRAMEBUFFER, shadow_fbo);
      glBlitFramebuffer(0, 0, kShadowSize, kShadowSize, 0, 0, kShadowSize, kShadowSize,
                        GL_DEPTH_BUFFER_BIT, GL_NEAREST);
    }
    beginDepthPass(shadow_fbo);
    drawVehicles(shadow_set, true);
    glDisable(GL_POLYGON_OFFSET_FILL);
  }

  /// Vehicles, static objects and sign faces with the given programs (culling back faces).
  void drawObjects(const View& v, GLuint object_program, GLuint sign_program) {
    glEnable(GL_CULL_FACE);
    glCullFace(GL_BACK);
    glFrontFace(GL_CW);  // the projection flips y, so outward-facing triangles turn clockwise
    glUseProgram(object_program);
    drawVehicles(view_set);
    if (hasWorld()) {
      glBindVertexArray(world_vao);
      staticInstance();
      collectChunks(v.view_proj, v.eye);
      for (const auto& [d, k] : visible_chunks) {
        const WorldChunk& ch = chunks[k];
        drawRange(IndexRange{ch.casters.first, ch.casters.count + ch.others.count});
      }
      glUseProgram(sign_program);
      for (const auto& [d, k] : visible_chunks) drawRange(chunks[k].faces);
    }
    glDisable(GL_CULL_FACE);
  }

  void ensureIdTarget() {
    if (id_fbo) return;
    glGenFramebuffers(1, &id_fbo);
    glGenRenderbuffers(1, &id_colour);
    glGenRenderbuffers(1, &id_depth);
    glBindFramebuffer(GL_FRAMEBUFFER, id_fbo);
    glBindRenderbuffer(GL_RENDERBUFFER, id_colour);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_R32I, camera.width, camera.height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, id_colour);
    glBindRenderbuffer(GL_RENDERBUFFER, id_depth);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, camera.width, camera.height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, id_depth);
    glBindRenderbuffer(GL_RENDERBUFFER, 0);
    checkFramebuffer("id");
    checkGl("creating the id target");
  }
};

Renderer::Renderer(const sim::CameraParams& camera, const RenderParams& p)
    : impl_(std::make_unique<Impl>()) {
  if (camera.width <= 0 || camera.height <= 0)
    throw std::invalid_argument("renderer: camera size must be positive");
  if (p.msaa_samples < 1) throw std::invalid_argument("renderer: msaa_samples must be >= 1");
  if (!(p.near_m > 0) || !(p.far_m > p.near_m))
    throw std::invalid_argument("renderer: need 0 < near_m < far_m");
  if (!(p.marking_aa_px >= 0)) throw std::invalid_argument("renderer: marking_aa_px must be >= 0");
  if (!(p.ground_margin_m >= 0))
    throw std::invalid_argument("renderer: ground_margin_m must be >= 0");
  impl_->camera = camera;
  impl_->params = p;
  // On a throw below, impl_ (already constructed) is destroyed and frees what was made.
  impl_->createContext();
  impl_->createTargets();
  impl_->createPrograms();
  Impl::createDepthMap(kShadowSize, GL_LEQUAL, impl_->shadow_tex, impl_->shadow_fbo, "shadow map");
  Impl::createDepthMap(kShadowSize, GL_LEQUAL, impl_->static_tex, impl_->static_fbo,
                       "static shadow map");
  Impl::createDepthMap(kCoverSize, GL_GREATER, impl_->cover_tex, impl_->cover_fbo, "cover map");
  checkGl("creating depth maps");
}

Renderer::~Renderer() = default;

void Renderer::setScene(const sim::RoadNetwork& net, const sim::MarkingStyle& style,
                        std::uint32_t seed) {
  if (!(style.line_width_m >= 0)) throw std::invalid_argument("renderer: negative line width");
  SurfaceAlbedo albedo;
  albedo.asphalt = impl_->params.asphalt_albedo;
  albedo.ground = impl_->params.ground_albedo;
  const SceneMesh mesh = buildSceneMesh(net, style, albedo, impl_->params.ground_margin_m, seed);
  Impl& m = *impl_;
  m.scene_mesh = mesh;
  m.road_albedo = style.road_albedo ? *style.road_albedo : albedo.asphalt;
  m.marking_wear = std::clamp(style.wear, 0.0, 1.0);
  m.makeCurrent();
  glBindBuffer(GL_ARRAY_BUFFER, m.vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.vertices.size() * sizeof(MeshVertex)),
               mesh.vertices.data(), GL_STATIC_DRAW);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  glBindVertexArray(m.scene_vao);  // the element buffer binding belongs to the VAO
  glBufferData(GL_ELEMENT_ARRAY_BUFFER,
               static_cast<GLsizeiptr>(mesh.indices.size() * sizeof(std::uint32_t)),
               mesh.indices.data(), GL_STATIC_DRAW);
  glBindVertexArray(0);
  checkGl("uploading the scene");
  m.origin = mesh.origin;
  // Noise lattice anchored to world coordinates (wrapped to keep float precision).
  const Eigen::Vector2d o = mesh.origin.head<2>();
  m.noise_offset = o - 4096.0 * (o / 4096.0).array().round().matrix();
  m.markings = mesh.markings;
  m.asphalt = mesh.asphalt;
  m.ground = mesh.ground;
  m.patches = mesh.patches;
  m.shoulders = IndexRange{};
  m.seed = seed;
  m.road_points.clear();
  for (const auto& l : net.lanes)
    m.road_points.insert(m.road_points.end(), l.shape.begin(), l.shape.end());
  for (const auto& j : net.junctions)
    m.road_points.insert(m.road_points.end(), j.shape.begin(), j.shape.end());
  m.cover_valid = false;  // the cover map is in mesh coordinates
  ++m.world_revision;     // and so is the static shadow map
}

void Renderer::setWorld(const sim::Scenery& scenery, const std::vector<sim::SignInstance>& signs) {
  Impl& m = *impl_;
  const WorldMesh mesh = buildWorldMesh(scenery, signs, m.origin, m.road_points);
  if (!scenery.shoulders.empty() || m.shoulders.count > 0) {
    // Shoulders are road surface: re-upload the road mesh with them appended.
    SceneMesh road = m.scene_mesh;
    appendShoulders(road, scenery.shoulders, m.road_albedo);
    m.makeCurrent();
    glBindBuffer(GL_ARRAY_BUFFER, m.vbo);
    glBufferData(GL_ARRAY_BUFFER,
                 static_cast<GLsizeiptr>(road.vertices.size() * sizeof(MeshVertex)),
                 road.vertices.data(), GL_STATIC_DRAW);
    glBindBuffer(GL_ARRAY_BUFFER, 0);
    glBindVertexArray(m.scene_vao);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER,
                 static_cast<GLsizeiptr>(road.indices.size() * sizeof(std::uint32_t)),
                 road.indices.data(), GL_STATIC_DRAW);
    glBindVertexArray(0);
    m.shoulders = road.shoulders;
  }
  // Sign pictures, one layer per class and wear (each class drawn once).
  std::vector<cv::Mat> pictures;
  std::vector<std::pair<int, cv::Mat>> drawn;
  for (size_t k = 0; k < mesh.sign_classes.size(); ++k) {
    const int id = mesh.sign_classes[k];
    auto it =
        std::find_if(drawn.begin(), drawn.end(), [&](const auto& d) { return d.first == id; });
    if (it == drawn.end()) {
      const sim::SignClass* cls = sim::findSignClass(id);
      cv::Mat pic;
      if (cls) pic = drawSign(*cls, kSignPicturePx);
      if (pic.type() != CV_8UC4 || pic.rows != kSignPicturePx || pic.cols != kSignPicturePx)
        pic = cv::Mat(kSignPicturePx, kSignPicturePx, CV_8UC4, cv::Scalar(150, 150, 150, 255));
      it = drawn.insert(drawn.end(), {id, pic});
    }
    const sim::SignWear& wear = mesh.sign_wear[k];
    pictures.push_back(bleedPicture(wear.any() ? wearSign(it->second, wear) : it->second));
  }
  m.makeCurrent();
  glBindBuffer(GL_ARRAY_BUFFER, m.world_vbo);
  glBufferData(GL_ARRAY_BUFFER,
               static_cast<GLsizeiptr>(mesh.vertices.size() * sizeof(ObjectVertex)),
               mesh.vertices.data(), GL_STATIC_DRAW);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  glBindVertexArray(m.world_vao);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER,
               static_cast<GLsizeiptr>(mesh.indices.size() * sizeof(std::uint32_t)),
               mesh.indices.data(), GL_STATIC_DRAW);
  glBindVertexArray(0);
  if (m.sign_tex) {
    glDeleteTextures(1, &m.sign_tex);
    m.sign_tex = 0;
  }
  if (!pictures.empty()) {
    int levels = 1;
    while ((kSignPicturePx >> levels) > 0) ++levels;
    glGenTextures(1, &m.sign_tex);
    glBindTexture(GL_TEXTURE_2D_ARRAY, m.sign_tex);
    glTexImage3D(GL_TEXTURE_2D_ARRAY, 0, GL_SRGB8_ALPHA8, kSignPicturePx, kSignPicturePx,
                 static_cast<GLsizei>(pictures.size()), 0, GL_BGRA, GL_UNSIGNED_BYTE, nullptr);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAX_LEVEL, levels - 1);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    for (size_t k = 0; k < pictures.size(); ++k)
      glTexSubImage3D(GL_TEXTURE_2D_ARRAY, 0, 0, 0, static_cast<GLint>(k), kSignPicturePx,
                      kSignPicturePx, 1, GL_BGRA, GL_UNSIGNED_BYTE, pictures[k].data);
    glGenerateMipmap(GL_TEXTURE_2D_ARRAY);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glBindTexture(GL_TEXTURE_2D_ARRAY, 0);
  }
  checkGl("uploading the world");
  m.world_origin = mesh.origin;
  m.chunks = mesh.chunks;
  m.visible_chunks.clear();
  m.visible_chunks.reserve(m.chunks.size());
  m.tunnel_ceilings = mesh.tunnel_ceilings;
  m.street_lamps.clear();
  for (const auto& l : mesh.lamps)
    if (!l.tunnel) m.street_lamps.push_back(l.position_m);
  // z range of the ceilings for the cover map.
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::uint32_t k = 0; k < mesh.tunnel_ceilings.count; ++k) {
    const ObjectVertex& v = mesh.vertices[mesh.indices[mesh.tunnel_ceilings.first + k]];
    lo = std::min(lo, static_cast<double>(v.position[2]));
    hi = std::max(hi, static_cast<double>(v.position[2]));
  }
  const double off = (m.world_origin - m.origin).z();
  m.cover_top = std::isfinite(hi) ? hi + off + 20.0 : 20.0;
  m.cover_bottom = std::isfinite(lo) ? lo + off - 50.0 : -50.0;
  m.cover_valid = false;
  ++m.world_revision;
}

void Renderer::render(const sim::PinholeCamera& camera, const sim::Lighting& light, cv::Mat& bgr) {
  static const std::vector<sim::VehicleState> kNone;
  render(camera, light, kNone, bgr);
}

void Renderer::render(const sim::PinholeCamera& camera, const sim::Lighting& light,
                      const std::vector<sim::VehicleState>& vehicles, cv::Mat& bgr) {
  renderPass(camera, light, vehicles, bgr, nullptr);
}

void Renderer::renderWithIds(const sim::PinholeCamera& camera, const sim::Lighting& light,
                             const std::vector<sim::VehicleState>& vehicles, cv::Mat& bgr,
                             cv::Mat& ids) {
  if (impl_->msaa_fbo) {  // integer ids cannot share a multisampled target
    renderPass(camera, light, vehicles, bgr, nullptr);
    renderIds(camera, vehicles, ids);
    return;
  }
  renderPass(camera, light, vehicles, bgr, &ids);
}

void Renderer::renderPass(const sim::PinholeCamera& camera, const sim::Lighting& light,
                          const std::vector<sim::VehicleState>& vehicles, cv::Mat& bgr,
                          cv::Mat* ids) {
  Impl& m = *impl_;
  const int w = m.camera.width, h = m.camera.height;
  if (camera.width() != w || camera.height() != h)
    throw std::invalid_argument("renderer: camera size differs from the renderer's");
  m.makeCurrent();
  const Impl::View v = m.viewOf(camera);
  const unsigned features = m.prepareFrame(camera, v, light, vehicles, false);
  glActiveTexture(GL_TEXTURE0 + kShadowUnit);
  glBindTexture(GL_TEXTURE_2D, m.shadow_tex);
  glActiveTexture(GL_TEXTURE0 + kCoverUnit);
  glBindTexture(GL_TEXTURE_2D, m.cover_tex);
  glActiveTexture(GL_TEXTURE0 + kSignUnit);
  glBindTexture(GL_TEXTURE_2D_ARRAY, m.sign_tex);
  glActiveTexture(GL_TEXTURE0);
  if (features & kShadows) m.renderShadowMap();

  glBindFramebuffer(GL_FRAMEBUFFER, m.msaa_fbo ? m.msaa_fbo : m.fbo);
  glViewport(0, 0, w, h);
  glDisable(GL_BLEND);
  glEnable(GL_DEPTH_TEST);
  glDepthMask(GL_TRUE);
  glDepthFunc(GL_LESS);
  glClearColor(0.0f, 0.0f, 0.0f, 1.0f);
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  // With ids: the surfaces that write depth (objects, asphalt, ground) also write their id, in
  // the ID pass' order and depth state, so the nearest surface is the ID pass' one; the paint
  // and the sky (no depth writes) do not.
  const GLenum colour_only[2] = {GL_COLOR_ATTACHMENT0, GL_NONE};
  const GLenum colour_and_ids[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
  if (ids) {
    const GLint zero[4] = {0, 0, 0, 0};
    glDrawBuffers(2, colour_and_ids);
    glClearBufferiv(GL_COLOR, 1, zero);
  }

  // Near objects first (early depth rejection saves shading what they hide).
  if (m.hasWorld() || !m.instances.empty()) {
    const unsigned object_features = features & ~kRain;
    m.drawObjects(v, m.surfaceProgram(kObject, object_features),
                  m.surfaceProgram(kSign, object_features));
  }

  // Asphalt, then the ground it covers (nearer layer first, so early depth rejection saves
  // shading); then the paint, blended by its pixel coverage over what lies under it.
  glBindVertexArray(m.scene_vao);
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(kAsphaltOffset[0], kAsphaltOffset[1]);
  glUseProgram(m.surfaceProgram(kAsphalt, features));
  m.drawRange(m.asphalt);
  m.drawRange(m.shoulders);
  glDisable(GL_POLYGON_OFFSET_FILL);
  glUseProgram(m.surfaceProgram(kGround, features));
  m.drawRange(m.ground);
  if (ids) glDrawBuffers(2, colour_only);
  glEnable(GL_POLYGON_OFFSET_FILL);
  glDepthFunc(GL_LEQUAL);
  glDepthMask(GL_FALSE);
  if (m.patches.count > 0) {  // patched asphalt: opaque decals over the road, under the paint
    glPolygonOffset(kPatchOffset[0], kPatchOffset[1]);
    glUseProgram(m.surfaceProgram(kAsphalt, features));
    m.drawRange(m.patches);
  }
  glPolygonOffset(kMarkingOffset[0], kMarkingOffset[1]);
  glEnable(GL_BLEND);
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);
  glUseProgram(m.surfaceProgram(kMarking, features | (m.marking_wear > 0 ? kWear : 0u)));
  m.drawRange(m.markings);
  glDisable(GL_BLEND);
  glDisable(GL_POLYGON_OFFSET_FILL);

  // Sky where nothing was drawn (depth still 1: GL_LEQUAL, no depth writes).
  // gl_FragCoord (x, y) = (u + 0.5, v + 0.5) in the flipped frame.
  Eigen::Matrix3d k_inv;
  k_inv << 1.0 / camera.fx(), 0.0, -(camera.cx() + 0.5) / camera.fx(), 0.0, 1.0 / camera.fy(),
      -(camera.cy() + 0.5) / camera.fy(), 0.0, 0.0, 1.0;
  const Eigen::Matrix3f frag_to_ray = (v.r_cv.transpose() * k_inv).cast<float>();
  glUseProgram(m.sky_program);
  glUniformMatrix3fv(m.sky_frag_to_ray, 1, GL_FALSE, frag_to_ray.data());
  // Fog seen against the sky: the veil of 1 km of fog.
  glUniform1f(m.sky_veil, static_cast<float>(1.0 - std::exp(-fogDensity(light) * 1000.0)));
  glUniform2f(m.sky_viewport, static_cast<float>(w), static_cast<float>(h));
  glBindVertexArray(m.sky_vao);
  glDrawArrays(GL_TRIANGLES, 0, kSkyVertices);
  glDepthMask(GL_TRUE);
  glDepthFunc(GL_LESS);
  glBindVertexArray(0);
  glUseProgram(0);

  if (m.msaa_fbo) {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, m.msaa_fbo);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, m.fbo);
    glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  }
  glBindFramebuffer(GL_READ_FRAMEBUFFER, m.fbo);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  // Read as BGRA, the colour buffer's own layout (a plain copy in llvmpipe), and drop alpha on
  // the CPU: the same bytes as reading GL_BGR, which Mesa packs pixel by pixel.
  m.readback.create(h, w, CV_8UC4);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glReadPixels(0, 0, w, h, GL_BGRA, GL_UNSIGNED_BYTE, m.readback.data);
  cv::cvtColor(m.readback, bgr, cv::COLOR_BGRA2BGR);
  if (ids) {
    ids->create(h, w, CV_32SC1);
    glReadBuffer(GL_COLOR_ATTACHMENT1);
    glPixelStorei(GL_PACK_ROW_LENGTH, static_cast<GLint>(ids->step[0] / ids->elemSize()));
    glReadPixels(0, 0, w, h, GL_RED_INTEGER, GL_INT, ids->data);
    glPixelStorei(GL_PACK_ROW_LENGTH, 0);
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glDrawBuffers(1, colour_only);
  }
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  checkGl("rendering");
}

void Renderer::renderIds(const sim::PinholeCamera& camera,
                         const std::vector<sim::VehicleState>& vehicles, cv::Mat& ids) {
  Impl& m = *impl_;
  const int w = m.camera.width, h = m.camera.height;
  if (camera.width() != w || camera.height() != h)
    throw std::invalid_argument("renderer: camera size differs from the renderer's");
  m.makeCurrent();
  m.ensureIdTarget();
  m.ensureIdPrograms();
  const Impl::View v = m.viewOf(camera);
  m.prepareFrame(camera, v, sim::Lighting{}, vehicles, true);

  glBindFramebuffer(GL_FRAMEBUFFER, m.id_fbo);
  glViewport(0, 0, w, h);
  glDisable(GL_BLEND);
  glEnable(GL_DEPTH_TEST);
  glDepthMask(GL_TRUE);
  glDepthFunc(GL_LESS);
  const GLint zero[4] = {0, 0, 0, 0};
  const GLfloat one = 1.0f;
  glClearBufferiv(GL_COLOR, 0, zero);
  glClearBufferfv(GL_DEPTH, 0, &one);
  // The same geometry, order and depth state as render(), so the nearest surface agrees.
  m.drawObjects(v, m.id_object_program, m.id_object_program);
  glBindVertexArray(m.scene_vao);
  glUseProgram(m.id_road_program);
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(kAsphaltOffset[0], kAsphaltOffset[1]);
  m.drawRange(m.asphalt);
  m.drawRange(m.shoulders);
  glDisable(GL_POLYGON_OFFSET_FILL);
  m.drawRange(m.ground);
  glBindVertexArray(0);
  glUseProgram(0);

  ids.create(h, w, CV_32SC1);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, m.id_fbo);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glPixelStorei(GL_PACK_ROW_LENGTH, static_cast<GLint>(ids.step[0] / ids.elemSize()));
  glReadPixels(0, 0, w, h, GL_RED_INTEGER, GL_INT, ids.data);
  glPixelStorei(GL_PACK_ROW_LENGTH, 0);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  checkGl("rendering ids");
}

}  // namespace ades::renderer
