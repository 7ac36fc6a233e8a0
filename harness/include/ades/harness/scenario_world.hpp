#pragma once
/// A scenario brought to life: its network built, SUMO running with the ego and traffic, its
/// signs and scenery placed, a renderer and the camera's output stage ready. The run loop,
/// `ades render`, the preset strip, tests and benchmarks all drive a scenario through this.
#include <memory>
#include <vector>

#include <opencv2/core.hpp>

#include "ades/renderer/camera_effects.hpp"
#include "ades/renderer/renderer.hpp"
#include "ades/sim/camera.hpp"
#include "ades/sim/road_network.hpp"
#include "ades/sim/scenario.hpp"
#include "ades/sim/sumo_session.hpp"
#include "ades/sim/world.hpp"

namespace ades::harness {

class ScenarioWorld {
 public:
  /// Builds everything and inserts the ego; frame 0 is the first step it is on the road.
  /// Throws what the parts throw (NetworkBuildError, SumoError, ScenarioError, RenderError).
  explicit ScenarioWorld(const sim::Scenario& scenario);
  ~ScenarioWorld();
  ScenarioWorld(const ScenarioWorld&) = delete;
  ScenarioWorld& operator=(const ScenarioWorld&) = delete;

  /// Advances SUMO to frame k (k >= the current frame) and places the camera on the ego.
  /// Returns false when the ego has left the network.
  bool advanceTo(long k);

  /// The current frame through the renderer (vehicles drawn), before the output stage.
  /// light: the scenario's lighting when null; the auto-exposure gain is applied on top.
  void renderColour(cv::Mat& bgr, const sim::Lighting* light = nullptr);
  /// The ID buffer of the current frame, aligned with the output frame (lens included).
  void renderIds(cv::Mat& ids);
  /// renderColour() (the scenario's lighting) and renderIds() in one render pass.
  void renderColourAndIds(cv::Mat& bgr, cv::Mat& ids);
  /// The camera's output stage (noise, blur, vignetting, distortion, JPEG, auto exposure).
  void applyEffects(cv::Mat& bgr);

  const sim::Scenario& scenario() const { return scenario_; }
  const sim::RoadNetwork& network() const { return net_; }
  const std::vector<sim::SignInstance>& signs() const { return signs_; }
  const sim::Scenery& scenery() const { return scenery_; }
  const sim::VehiclePose& egoPose() const { return pose_; }
  const std::vector<sim::VehicleState>& vehicles() const { return vehicles_; }
  const sim::PinholeCamera& camera() const { return camera_; }
  long frame() const { return frame_; }
  double frameTime(long k) const;  ///< s, SUMO time of frame k

 private:
  struct Files;
  sim::Scenario scenario_;
  std::unique_ptr<Files> files_;  ///< the temporary folder with the built network
  std::unique_ptr<sim::SumoSession> session_;
  sim::RoadNetwork net_;
  std::vector<sim::SignInstance> signs_;
  sim::Scenery scenery_;
  std::unique_ptr<renderer::Renderer> renderer_;
  sim::PinholeCamera camera_;
  std::unique_ptr<renderer::CameraEffects> effects_;
  sim::VehiclePose pose_;
  std::vector<sim::VehicleState> vehicles_;
  double t0_ = 0.0;
  long frame_ = 0;
};

}  // namespace ades::harness
