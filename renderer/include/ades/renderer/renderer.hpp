#pragma once
/// Offscreen OpenGL (OSMesa, llvmpipe, core profile: no X, no GPU) rendering of the world
/// through the shared camera model, into 512x288 BGR frames.
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <vector>

#include <opencv2/core.hpp>

#include "ades/sim/camera.hpp"
#include "ades/sim/environment.hpp"
#include "ades/sim/road_network.hpp"
#include "ades/sim/world.hpp"

namespace ades::renderer {

class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct RenderParams {
  int msaa_samples = 1;  ///< multisample anti-aliasing samples per pixel (1 = off)
  double near_m = 0.3;   ///< m, near clip plane
  double far_m = 500.0;  ///< m, far clip plane
  sim::Rgb asphalt_albedo = {0.085f, 0.085f, 0.09f};  ///< linear 0..1, mean road surface albedo
  sim::Rgb ground_albedo = {0.07f, 0.10f, 0.04f};     ///< linear 0..1, mean verge (grass) albedo
  double ground_margin_m = 1000.0;  ///< m, ground extends this far beyond the network's bbox
  /// px, markings are widened by this much each side and their edges faded by pixel coverage
  /// (anti-aliasing of the paint without MSAA's cost); 0 = hard edges
  double marking_aa_px = 1.0;
};

// ID-buffer encoding (sim/world.hpp, shared with ground truth).
using sim::kIdScenery;
using sim::kIdSignBackBase;
using sim::kIdSignBase;
using sim::kIdVehicleBase;

/// How render() uses the world and the Lighting fields (see scene_mesh.hpp for the geometry):
/// - Surfaces: albedo x (ambient + sun_intensity max(n.sun, 0) sun visibility) x sun_colour, plus
///   the local lights, times exposure; exponential fog (fog_density, plus 0.0015/m x rain) toward
///   sky_horizon; tone curve linear up to 0.8; sRGB. Below the horizon the sun gives no light
///   and the sky darkens to 5 % by -12 deg elevation.
/// - Shadows (shadows && sun_intensity > 0): one 1024^2 sun depth map over the bounding sphere
///   of the view frustum's first 120 m (about 18 cm texels), two bilinear PCF taps; casters are
///   the scenery, tunnels, sign faces and posts, vehicles (as boxes). Outside that range the
///   sun is blocked only inside tunnels.
/// - Tunnels: under a tunnel ceiling there is no sky light and no sun; instead a warm
///   0.32 x max(1, lamp_intensity) light (tunnel lamps burn day and night; they glow but are
///   not evaluated one by one).
/// - Headlights (headlight_intensity): two low beams 0.6 m below and 1.5 m ahead of the
///   camera, +-0.7 m to the sides, axis 1.5 deg down with a cut-off above the horizontal (12 %
///   spill), reaching about 60 m. Calibration: at exposure 1 and intensity 1 the road 5 m ahead
///   is about as bright as the dusk preset's road (level in docs/results.md), so a night preset
///   wants an exposure of about 2-4 (or auto exposure). Other vehicles' lamps glow by the same
///   intensity.
/// - Street lamps (lamp_intensity): the 8 nearest lamp heads (ranked from 20 m ahead; the
///   farthest fade out) light with 60 / d^2, mostly downward, within 40 m; their heads and lit
///   building windows glow with lamp_intensity.
/// - Retroreflection: sign faces and markings return retroreflection x headlight irradiance x
///   (view . normal) (markings x 6) toward the camera.
/// - Rain (0..1): wet asphalt (albedo down to 35 % in wet patches, a Fresnel sheen of the sky,
///   vertical streaks of the sun and the lamps), darker markings and verges, and the veil.
/// Cost at 512x288 on 2 llvmpipe threads: RendererTiming in tests/renderer/test_renderer.cpp
/// measures it (figures in docs/results.md, "Speed"). render() allocates nothing per frame once
/// its output and its vehicle list have reached their sizes.
class Renderer {
 public:
  /// Creates the offscreen context for frames of camera.width x camera.height. Throws
  /// std::invalid_argument for a bad size or parameters, RenderError when the context, the
  /// framebuffers or the shaders cannot be made (msaa_samples above GL_MAX_SAMPLES included).
  /// The context is made current on the calling thread by every call; do not share one
  /// Renderer between threads concurrently.
  explicit Renderer(const sim::CameraParams& camera, const RenderParams& p = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Builds the static scene once: ground, asphalt from the lane shapes and junctions,
  /// markings from the boundaries. seed varies surface texture only.
  void setScene(const sim::RoadNetwork& net, const sim::MarkingStyle& style, std::uint32_t seed);

  /// Adds the rest of the static world: signs (faces with their catalog pictures, posts, plain
  /// back faces) and scenery (buildings, trees, poles, lamps, sidewalks, curbs, tunnels).
  /// Call after setScene(); replaces what an earlier call added.
  void setWorld(const sim::Scenery& scenery, const std::vector<sim::SignInstance>& signs);

  /// Draws the scene through the camera. bgr becomes CV_8UC3 of the camera's size; it is
  /// reallocated only when its size or type differ.
  void render(const sim::PinholeCamera& camera, const sim::Lighting& light, cv::Mat& bgr);
  /// The same with other vehicles drawn (they move, so they come per frame).
  void render(const sim::PinholeCamera& camera, const sim::Lighting& light,
              const std::vector<sim::VehicleState>& vehicles, cv::Mat& bgr);

  /// ID buffer of the same view (no anti-aliasing): CV_32SC1, each pixel the id of the nearest
  /// surface, encoded by the constants below. Ground truth uses it for visible fractions.
  void renderIds(const sim::PinholeCamera& camera, const std::vector<sim::VehicleState>& vehicles,
                 cv::Mat& ids);
  /// render() and renderIds() in one pass: the colour pass writes the nearest surface's id into a
  /// second target as it draws, so the geometry is rasterized once. The same frame and the
  /// same ID buffer as the two calls (with msaa_samples > 1 it makes the two calls).
  void renderWithIds(const sim::PinholeCamera& camera, const sim::Lighting& light,
                     const std::vector<sim::VehicleState>& vehicles, cv::Mat& bgr, cv::Mat& ids);

 private:
  void renderPass(const sim::PinholeCamera& camera, const sim::Lighting& light,
                  const std::vector<sim::VehicleState>& vehicles, cv::Mat& bgr, cv::Mat* ids);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ades::renderer
