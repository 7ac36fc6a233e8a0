#include "ades/harness/scenario_world.hpp"

#include <stdlib.h>

#include <filesystem>

#include "ades/pipeline/frame.hpp"
#include "ades/sim/network_builder.hpp"
#include "ades/sim/world_builder.hpp"

namespace fs = std::filesystem;

namespace ades::harness {

// The generated network lives in a temporary folder removed with the world.
struct ScenarioWorld::Files {
  fs::path dir;
  Files() {
    std::string tmpl = (fs::temp_directory_path() / "ades-XXXXXX").string();
    if (!mkdtemp(tmpl.data())) throw std::runtime_error("cannot create a temporary folder");
    dir = tmpl;
  }
  ~Files() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

ScenarioWorld::ScenarioWorld(const sim::Scenario& scenario)
    : scenario_(scenario), files_(std::make_unique<Files>()), camera_(scenario.camera) {
  const auto& sc = scenario_;
  sim::SumoOptions so;
  so.net_file = sim::buildNetwork(sc.network, files_->dir.string(), sc.seed);
  so.seed = sc.seed;
  so.step_length_s = sc.sumo_step_s;
  so.continuous_lane_changes = sim::usesContinuousLaneChanges(sc.ego);
  session_ = std::make_unique<sim::SumoSession>(so);
  net_ = session_->network();
  // The manoeuvres against the network before the ego drives (lane counts, lane widths).
  sim::checkEgoManeuvers(net_, sc);
  session_->addEgo(sc.ego);
  for (int i = 0; i < 1000 && !session_->egoActive(); ++i)
    session_->stepTo(session_->time() + sc.sumo_step_s);
  if (!session_->egoActive()) throw sim::SumoError("the ego vehicle could not be inserted");
  t0_ = session_->time();

  signs_ = sim::placeSigns(net_, sc);
  scenery_ = sim::generateScenery(net_, sc, signs_);
  session_->addTraffic(sc.traffic, sc.seed);

  renderer_ = std::make_unique<renderer::Renderer>(sc.camera);
  renderer_->setScene(net_, sc.markings, sc.seed);
  renderer_->setWorld(scenery_, signs_);
  effects_ = std::make_unique<renderer::CameraEffects>(sc.sensor, camera_, sc.seed);
  pose_ = session_->egoPose();
  camera_.setVehiclePose(pose_);
  vehicles_ = session_->vehicles();
}

ScenarioWorld::~ScenarioWorld() = default;

double ScenarioWorld::frameTime(long k) const {
  return t0_ + k / pipeline::kFrameRateHz;
}

bool ScenarioWorld::advanceTo(long k) {
  if (k > frame_) session_->stepTo(frameTime(k));
  frame_ = std::max(frame_, k);
  if (!session_->egoActive()) return false;
  pose_ = session_->egoPose();
  camera_.setVehiclePose(pose_);
  vehicles_ = session_->vehicles();
  return true;
}

void ScenarioWorld::renderColour(cv::Mat& bgr, const sim::Lighting* light) {
  sim::Lighting l = light ? *light : scenario_.lighting;
  l.exposure *= effects_->exposure();
  renderer_->render(camera_, l, vehicles_, bgr);
}

void ScenarioWorld::renderColourAndIds(cv::Mat& bgr, cv::Mat& ids) {
  sim::Lighting l = scenario_.lighting;
  l.exposure *= effects_->exposure();
  renderer_->renderWithIds(camera_, l, vehicles_, bgr, ids);
  effects_->warpIds(ids);
}

void ScenarioWorld::renderIds(cv::Mat& ids) {
  renderer_->renderIds(camera_, vehicles_, ids);
  effects_->warpIds(ids);
}

void ScenarioWorld::applyEffects(cv::Mat& bgr) {
  effects_->apply(bgr, {pose_.speed_mps, 1.0 / pipeline::kFrameRateHz});
}

}  // namespace ades::harness
