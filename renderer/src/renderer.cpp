#include "ades/renderer/renderer.hpp"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <vector>

#include "ades/renderer/scene_mesh.hpp"
#include "shaders.hpp"

namespace ades::renderer {
namespace {

constexpr double kDegToRad = M_PI / 180.0;
// Depth offsets (factor, units) that keep coplanar layers ordered: paint over asphalt over
// ground. The factor term scales with the depth slope, so it holds at grazing angles far away.
constexpr GLfloat kMarkingOffset[2] = {-2.0f, -4.0f};
constexpr GLfloat kAsphaltOffset[2] = {-1.0f, -2.0f};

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

GLuint compileShader(GLenum type, std::initializer_list<const char*> sources, const char* name) {
  const GLuint s = glCreateShader(type);
  if (s == 0) throw RenderError(std::string("renderer: glCreateShader failed for ") + name);
  std::vector<const GLchar*> src(sources.begin(), sources.end());
  glShaderSource(s, static_cast<GLsizei>(src.size()), src.data(), nullptr);
  glCompileShader(s);
  GLint ok = GL_FALSE;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    GLint len = 0;
    glGetShaderiv(s, GL_INFO_LOG_LENGTH, &len);
    std::string log(static_cast<size_t>(std::max(len, 1)), '\0');
    glGetShaderInfoLog(s, len, nullptr, log.data());
    glDeleteShader(s);
    throw RenderError(std::string("renderer: compiling ") + name + " failed: " + log.c_str());
  }
  return s;
}

GLuint linkProgram(GLuint vs, GLuint fs, const char* name) {
  const GLuint p = glCreateProgram();
  glAttachShader(p, vs);
  glAttachShader(p, fs);
  glLinkProgram(p);
  glDeleteShader(vs);  // flagged; freed with the program
  glDeleteShader(fs);
  GLint ok = GL_FALSE;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    GLint len = 0;
    glGetProgramiv(p, GL_INFO_LOG_LENGTH, &len);
    std::string log(static_cast<size_t>(std::max(len, 1)), '\0');
    glGetProgramInfoLog(p, len, nullptr, log.data());
    glDeleteProgram(p);
    throw RenderError(std::string("renderer: linking ") + name + " failed: " + log.c_str());
  }
  return p;
}

void checkFramebuffer(const char* name) {
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE)
    throw RenderError(std::string("renderer: framebuffer ") + name + " incomplete (status " +
                      hex(status) + ")");
}

void setRgb(GLint loc, const sim::Rgb& c) {
  glUniform3f(loc, c[0], c[1], c[2]);
}

}  // namespace

struct Renderer::Impl {
  sim::CameraParams camera;
  RenderParams params;
  OSMesaContext context = nullptr;
  unsigned char default_buffer[4] = {0, 0, 0, 0};  // 1x1 window buffer; never drawn to

  // Multisampled render target (0 when msaa_samples == 1) and the single-sample target that
  // is rendered into directly or resolved into, then read back.
  GLuint msaa_fbo = 0, msaa_colour = 0, msaa_depth = 0;
  GLuint fbo = 0, colour = 0, depth = 0;

  GLuint scene_program = 0, sky_program = 0;
  GLuint scene_vao = 0, sky_vao = 0, vbo = 0, ibo = 0;

  // Scene state from setScene().
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector2d noise_offset = Eigen::Vector2d::Zero();
  IndexRange markings, asphalt, ground;
  std::uint32_t seed = 0;

  struct {
    GLint view_proj, widen, material, seed, noise_offset, eye, sun_dir, sun_colour, sun_intensity,
        ambient, exposure, fog_density, fog_colour;
  } su{};  // scene program uniforms
  struct {
    GLint frag_to_ray, sky_zenith, sky_horizon, sun_dir, sun_colour, sun_intensity, exposure, veil;
  } ku{};  // sky program uniforms

  ~Impl() {
    if (!context) return;
    if (makeCurrentNoThrow()) {
      const GLuint fbos[] = {msaa_fbo, fbo};
      glDeleteFramebuffers(2, fbos);
      const GLuint rbs[] = {msaa_colour, msaa_depth, colour, depth};
      glDeleteRenderbuffers(4, rbs);
      const GLuint bufs[] = {vbo, ibo};
      glDeleteBuffers(2, bufs);
      const GLuint vaos[] = {scene_vao, sky_vao};
      glDeleteVertexArrays(2, vaos);
      if (scene_program) glDeleteProgram(scene_program);
      if (sky_program) glDeleteProgram(sky_program);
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
    checkGl("creating framebuffers");
  }

  void createPrograms() {
    using namespace shaders;
    scene_program = linkProgram(
        compileShader(GL_VERTEX_SHADER, {kSceneVertex}, "scene vertex shader"),
        compileShader(GL_FRAGMENT_SHADER, {kSceneFragmentHead, kTone, kSceneFragmentBody},
                      "scene fragment shader"),
        "scene program");
    sky_program =
        linkProgram(compileShader(GL_VERTEX_SHADER, {kSkyVertex}, "sky vertex shader"),
                    compileShader(GL_FRAGMENT_SHADER, {kSkyFragmentHead, kTone, kSkyFragmentBody},
                                  "sky fragment shader"),
                    "sky program");
    const auto sl = [&](const char* n) { return glGetUniformLocation(scene_program, n); };
    su = {sl("u_view_proj"),     sl("u_widen"),   sl("u_material"), sl("u_seed"),
          sl("u_noise_offset"),  sl("u_eye"),     sl("u_sun_dir"),  sl("u_sun_colour"),
          sl("u_sun_intensity"), sl("u_ambient"), sl("u_exposure"), sl("u_fog_density"),
          sl("u_fog_colour")};
    const auto kl = [&](const char* n) { return glGetUniformLocation(sky_program, n); };
    ku = {kl("u_frag_to_ray"), kl("u_sky_zenith"),    kl("u_sky_horizon"), kl("u_sun_dir"),
          kl("u_sun_colour"),  kl("u_sun_intensity"), kl("u_exposure"),    kl("u_veil")};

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
    glBindVertexArray(0);
    checkGl("creating programs");
  }

  void drawRange(const IndexRange& r) {
    if (r.count == 0) return;
    glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(r.count), GL_UNSIGNED_INT,
                   reinterpret_cast<const void*>(static_cast<std::uintptr_t>(r.first) *
                                                 sizeof(std::uint32_t)));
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
}

Renderer::~Renderer() = default;

void Renderer::setScene(const sim::RoadNetwork& net, const sim::MarkingStyle& style,
                        std::uint32_t seed) {
  if (!(style.line_width_m >= 0)) throw std::invalid_argument("renderer: negative line width");
  SurfaceAlbedo albedo;
  albedo.asphalt = impl_->params.asphalt_albedo;
  albedo.ground = impl_->params.ground_albedo;
  const SceneMesh mesh = buildSceneMesh(net, style, albedo, impl_->params.ground_margin_m);
  Impl& m = *impl_;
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
  m.seed = seed;
}

void Renderer::render(const sim::PinholeCamera& camera, const sim::Lighting& light, cv::Mat& bgr) {
  Impl& m = *impl_;
  const int w = m.camera.width, h = m.camera.height;
  if (camera.width() != w || camera.height() != h)
    throw std::invalid_argument("renderer: camera size differs from the renderer's");
  m.makeCurrent();

  // Matrices. The view is built relative to the mesh origin in double precision; the
  // projection is the camera model's, with y negated so GL row 0 is the image's top row.
  Eigen::Matrix3d r_cv;  // world to camera (x right, y down, z forward)
  for (int i = 0; i < 3; ++i)
    r_cv.col(i) = camera.toCamera(camera.position() + Eigen::Vector3d::Unit(i));
  Eigen::Matrix3d r_gl = r_cv;
  r_gl.row(1) *= -1.0;
  r_gl.row(2) *= -1.0;
  const Eigen::Vector3d eye = camera.position() - m.origin;
  Eigen::Matrix4d view = Eigen::Matrix4d::Identity();
  view.topLeftCorner<3, 3>() = r_gl;
  view.topRightCorner<3, 1>() = -r_gl * eye;
  Eigen::Matrix4d proj = camera.glProjection(m.params.near_m, m.params.far_m).cast<double>();
  proj.row(1) *= -1.0;
  const Eigen::Matrix4f view_proj = (proj * view).cast<float>();
  // gl_FragCoord (x, y) = (u + 0.5, v + 0.5) in the flipped frame.
  Eigen::Matrix3d k_inv;
  k_inv << 1.0 / camera.fx(), 0.0, -(camera.cx() + 0.5) / camera.fx(), 0.0, 1.0 / camera.fy(),
      -(camera.cy() + 0.5) / camera.fy(), 0.0, 0.0, 1.0;
  const Eigen::Matrix3f frag_to_ray = (r_cv.transpose() * k_inv).cast<float>();
  const double el = light.sun_elevation_deg * kDegToRad, az = light.sun_azimuth_deg * kDegToRad;
  const Eigen::Vector3f sun(static_cast<float>(std::sin(az) * std::cos(el)),
                            static_cast<float>(std::cos(az) * std::cos(el)),
                            static_cast<float>(std::sin(el)));

  glBindFramebuffer(GL_FRAMEBUFFER, m.msaa_fbo ? m.msaa_fbo : m.fbo);
  glViewport(0, 0, w, h);
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);
  glEnable(GL_DEPTH_TEST);
  glDepthMask(GL_TRUE);
  glClearColor(0.0f, 0.0f, 0.0f, 1.0f);
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);

  // Scene.
  glUseProgram(m.scene_program);
  glUniformMatrix4fv(m.su.view_proj, 1, GL_FALSE, view_proj.data());
  glUniform1ui(m.su.seed, m.seed);
  glUniform2f(m.su.noise_offset, static_cast<float>(m.noise_offset.x()),
              static_cast<float>(m.noise_offset.y()));
  glUniform3f(m.su.eye, static_cast<float>(eye.x()), static_cast<float>(eye.y()),
              static_cast<float>(eye.z()));
  glUniform3f(m.su.sun_dir, sun.x(), sun.y(), sun.z());
  setRgb(m.su.sun_colour, light.sun_colour);
  glUniform1f(m.su.sun_intensity, static_cast<float>(light.sun_intensity));
  glUniform1f(m.su.ambient, static_cast<float>(light.ambient));
  glUniform1f(m.su.exposure, static_cast<float>(light.exposure));
  glUniform1f(m.su.fog_density, static_cast<float>(light.fog_density));
  setRgb(m.su.fog_colour, light.sky_horizon);
  glBindVertexArray(m.scene_vao);
  // Asphalt, then the ground it covers (nearer layer first, so early depth rejection saves
  // shading); then the paint, blended by its pixel coverage over what lies under it.
  glDepthFunc(GL_LESS);
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(kAsphaltOffset[0], kAsphaltOffset[1]);
  glUniform1f(m.su.widen, 0.0f);
  glUniform1i(m.su.material, 1);
  m.drawRange(m.asphalt);
  glDisable(GL_POLYGON_OFFSET_FILL);
  glUniform1i(m.su.material, 0);
  m.drawRange(m.ground);
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(kMarkingOffset[0], kMarkingOffset[1]);
  glDepthFunc(GL_LEQUAL);
  glDepthMask(GL_FALSE);
  glEnable(GL_BLEND);
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);
  glUniform1f(m.su.widen, static_cast<float>(m.params.marking_aa_px / camera.fx()));
  glUniform1i(m.su.material, 2);
  m.drawRange(m.markings);
  glDisable(GL_BLEND);
  glDisable(GL_POLYGON_OFFSET_FILL);

  // Sky where nothing was drawn (depth still 1: GL_LEQUAL, no depth writes).
  glUseProgram(m.sky_program);
  glUniformMatrix3fv(m.ku.frag_to_ray, 1, GL_FALSE, frag_to_ray.data());
  setRgb(m.ku.sky_zenith, light.sky_zenith);
  setRgb(m.ku.sky_horizon, light.sky_horizon);
  glUniform3f(m.ku.sun_dir, sun.x(), sun.y(), sun.z());
  setRgb(m.ku.sun_colour, light.sun_colour);
  glUniform1f(m.ku.sun_intensity, static_cast<float>(light.sun_intensity));
  glUniform1f(m.ku.exposure, static_cast<float>(light.exposure));
  // Fog seen against the sky: the veil of 1 km of fog.
  glUniform1f(m.ku.veil, static_cast<float>(1.0 - std::exp(-light.fog_density * 1000.0)));
  glBindVertexArray(m.sky_vao);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glDepthMask(GL_TRUE);
  glBindVertexArray(0);
  glUseProgram(0);

  if (m.msaa_fbo) {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, m.msaa_fbo);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, m.fbo);
    glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  }
  glBindFramebuffer(GL_READ_FRAMEBUFFER, m.fbo);
  bgr.create(h, w, CV_8UC3);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glPixelStorei(GL_PACK_ROW_LENGTH, static_cast<GLint>(bgr.step[0] / bgr.elemSize()));
  glReadPixels(0, 0, w, h, GL_BGR, GL_UNSIGNED_BYTE, bgr.data);
  glPixelStorei(GL_PACK_ROW_LENGTH, 0);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  checkGl("rendering");
}

}  // namespace ades::renderer
