#include "bench_scene.hpp"

#include <string>

#include "ades/sim/scenario.hpp"

namespace ades::bench {
namespace {

sim::Scenario load(const std::string& name) {
  return sim::loadScenario(std::string(ADES_SCENARIO_DIR) + "/" + name + ".yaml");
}

void sample(BenchScene& s, long first, long step, int n) {
  cv::Mat f;
  for (int i = 0; i < n; ++i) {
    if (!s.world->advanceTo(first + i * step)) break;
    s.world->renderColour(f);
    s.world->applyEffects(f);
    s.frames.push_back(f.clone());
  }
  s.first_frame = s.world->frame();
}

}  // namespace

// libsumo allows one session per process: the two scenes share it by taking turns.
BenchScene& plainScene() {
  static BenchScene scene;
  if (!scene.world) {
    scene.world = std::make_unique<harness::ScenarioWorld>(load("straight_day"));
    sample(scene, 3, 14, 60);
    scene.world.reset();  // frees the SUMO session; the frames stay
  }
  return scene;
}

BenchScene& fullScene() {
  static BenchScene scene;
  if (!scene.world) {
    sim::Scenario sc = load("straight_day");
    sc.signs.clear();
    const char* keys[] = {"speed_limit_50", "bend_left", "stop", "parking"};
    for (int i = 0; i < 20; ++i) {
      sim::SignPlacement p;
      p.class_key = keys[i % 4];
      p.edge_id = "E0";
      p.pos_m = 60.0 + 10.0 * i;
      p.left_side = i % 2 == 1;
      sc.signs.push_back(p);
    }
    sc.scatter.enabled = false;
    sc.scenery.enabled = true;
    sc.lighting.shadows = true;
    sc.traffic.vehicles_per_km = 30.0 / 4.0;  // 4 km of lanes: about 30 vehicles
    scene.world = std::make_unique<harness::ScenarioWorld>(sc);
    sample(scene, 60, 1, 1);  // 2 s in: traffic is on the road
  }
  return scene;
}

}  // namespace ades::bench
