#include "bench_scene.hpp"

#include <unistd.h>

#include <filesystem>
#include <memory>

#include "ades/sim/network_builder.hpp"
#include "ades/sim/sumo_session.hpp"

namespace ades::bench {

BenchScene& benchScene() {
  static BenchScene scene;
  static std::unique_ptr<renderer::Renderer> renderer;
  if (renderer) return scene;
  scene.scenario = sim::loadScenario(std::string(ADES_SCENARIO_DIR) + "/straight_day.yaml");
  const auto& sc = scene.scenario;
  std::string dir = (std::filesystem::temp_directory_path() / "ades-bench-XXXXXX").string();
  if (!mkdtemp(dir.data())) throw std::runtime_error("mkdtemp failed");
  const std::string net_file = sim::buildNetwork(sc.network, dir, sc.seed);
  {
    sim::SumoOptions so;
    so.net_file = net_file;
    so.seed = sc.seed;
    so.step_length_s = sc.sumo_step_s;
    sim::SumoSession session(so);
    session.addEgo(sc.ego);
    renderer = std::make_unique<renderer::Renderer>(sc.camera);
    renderer->setScene(session.network(), sc.markings, sc.seed);
    const double dt = sc.duration_s / 60.0;
    for (int i = 0; i < 60; ++i) {
      session.stepTo(0.1 + i * dt);
      if (!session.egoActive()) break;
      sim::PinholeCamera cam(sc.camera);
      cam.setVehiclePose(session.egoPose());
      cv::Mat f;
      renderer->render(cam, sc.lighting, f);
      scene.cameras.push_back(cam);
      scene.frames.push_back(f);
    }
  }
  std::filesystem::remove_all(dir);
  scene.renderer = renderer.get();
  return scene;
}

}  // namespace ades::bench
