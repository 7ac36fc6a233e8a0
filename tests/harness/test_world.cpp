// The rendered world through the real scenario path (network build, SUMO, world builder,
// renderer, output stage): presets, determinism, and sign ground truth against the ID mask.
#include <gtest/gtest.h>

#include <cstdint>
#include <map>
#include <string>

#include <opencv2/imgproc.hpp>

#include "ades/ground_truth/sign_ground_truth.hpp"
#include "ades/harness/scenario_world.hpp"

namespace ades::harness {
namespace {

const std::string kScenarios = ADES_SCENARIO_DIR;

sim::Scenario plainStraight() {
  sim::Scenario sc = sim::loadScenario(kScenarios + "/straight_day.yaml");
  sc.scenery.enabled = false;
  sc.traffic.vehicles_per_km = 0;
  sc.scatter.enabled = false;
  sc.signs.clear();
  return sc;
}

std::uint64_t hashOf(const cv::Mat& m) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a
  for (int y = 0; y < m.rows; ++y) {
    const uchar* p = m.ptr(y);
    for (size_t i = 0; i < m.cols * m.elemSize(); ++i) h = (h ^ p[i]) * 1099511628211ull;
  }
  return h;
}

// Mean luminance of the ego lane's asphalt from just below the horizon to the bottom row:
// pixels within 80% of the half lane width (1.75 m) of the centre column, camera on the lane
// centre. It covers near and far road, so headlights alone cannot make night bright.
double roadLuminance(const cv::Mat& bgr, const sim::PinholeCamera& cam) {
  cv::Mat grey;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  const double vh = cam.horizonRow(), h = cam.params().mount_height_m;
  double sum = 0;
  long n = 0;
  for (int v = static_cast<int>(vh) + 6; v < grey.rows; ++v) {
    const double half = 0.8 * 1.75 * (v - vh) / h;
    for (int u = std::max(0, int(cam.cx() - half));
         u <= std::min(grey.cols - 1, int(cam.cx() + half)); ++u) {
      sum += grey.at<uchar>(v, u);
      ++n;
    }
  }
  return sum / n;
}

TEST(World, PresetsOrderRoadLuminance) {
  ScenarioWorld world(plainStraight());
  ASSERT_TRUE(world.advanceTo(30));
  cv::Mat f;
  std::map<std::string, double> lum;
  for (const char* name : {"sunny", "overcast", "dusk", "night"}) {
    const sim::Lighting l = sim::lightingPreset(name);
    world.renderColour(f, &l);
    lum[name] = roadLuminance(f, world.camera());
  }
  EXPECT_GT(lum["sunny"], lum["overcast"]);
  EXPECT_GT(lum["overcast"], lum["dusk"]);
  EXPECT_GT(lum["dusk"], lum["night"]);
  // Night: the headlights light the near road.
  sim::Lighting dark = sim::lightingPreset("night");
  dark.headlight_intensity = 0.0;
  world.renderColour(f, &dark);
  EXPECT_LT(roadLuminance(f, world.camera()), lum["night"] - 1.0);
}

TEST(World, SameScenarioAndSeedGiveBitIdenticalFrames) {
  sim::Scenario sc = sim::loadScenario(kScenarios + "/straight_day.yaml");
  sc.traffic.vehicles_per_km = 8;
  sc.sensor.noise_sigma = 2.0;
  auto hashes = [&](const sim::Scenario& s) {
    ScenarioWorld world(s);
    std::vector<std::uint64_t> out;
    cv::Mat f, ids;
    for (long k = 0; k < 40; k += 8) {
      EXPECT_TRUE(world.advanceTo(k));
      world.renderColour(f);
      world.renderIds(ids);
      world.applyEffects(f);
      out.push_back(hashOf(f) ^ (hashOf(ids) << 1));
    }
    return out;
  };
  const auto a = hashes(sc);
  const auto b = hashes(sc);
  EXPECT_EQ(a, b);
  sc.seed += 1;
  EXPECT_NE(hashes(sc), a);
}

double iou(const cv::Rect2d& a, const cv::Rect2d& b) {
  const double inter = (a & b).area();
  return inter / (a.area() + b.area() - inter);
}

// The ID-mask box of each sign matches its ground-truth box, near (20 m) and far (60 m).
// At 60 m a 0.9 m face is 6.5 px across and pixel-centre sampling alone costs IoU 0.7-0.8.
void checkSignBoxes(int scale, double min_iou_far);

TEST(World, SignIdMaskMatchesGroundTruthBox) {
  checkSignBoxes(1, 0.0);
}

// The same view rendered at 4x the resolution (same field of view): the mask then resolves a
// quarter of a frame pixel, and the boxes agree with IoU >= 0.9 at 60 m too.
TEST(World, SignIdMaskMatchesGroundTruthBoxAt4x) {
  checkSignBoxes(4, 0.9);
}

void checkSignBoxes(int scale, double min_iou_far) {
  sim::Scenario sc = plainStraight();
  sc.camera.width *= scale;
  sc.camera.height *= scale;
  for (double ahead : {20.0, 60.0}) {
    sim::SignPlacement p;
    p.class_key = sim::signCatalog().front().key;
    p.edge_id = "E0";
    p.pos_m = sc.ego.depart_pos_m + ahead;
    p.face_size_m = 0.9;
    sc.signs.push_back(p);
  }
  ScenarioWorld world(sc);
  ASSERT_TRUE(world.advanceTo(0));
  cv::Mat ids;
  world.renderIds(ids);
  const auto gt = ground_truth::computeSignGroundTruth(world.signs(), world.camera(), ids);
  ASSERT_EQ(gt.size(), 2u);
  for (const auto& g : gt) {
    cv::Mat mask = ids == (sim::kIdSignBase + g.instance_id);
    const cv::Rect box = cv::boundingRect(mask);
    ASSERT_GT(box.area(), 0) << g.instance_id;
    // The mask samples pixel centres: its box (as pixel areas) lies inside the exact box grown
    // by one pixel and covers the exact box shrunk by one pixel, at any distance.
    const cv::Rect2d px(box.x - 0.5, box.y - 0.5, box.width, box.height);
    const cv::Rect2d grown(g.bbox.x - 1, g.bbox.y - 1, g.bbox.width + 2, g.bbox.height + 2);
    const cv::Rect2d shrunk(g.bbox.x + 1, g.bbox.y + 1, g.bbox.width - 2, g.bbox.height - 2);
    EXPECT_EQ((px & grown).area(), px.area()) << px << " vs " << g.bbox;
    EXPECT_EQ((px & shrunk).area(), shrunk.area()) << px << " vs " << g.bbox;
    // Near signs are many pixels across, so the boxes agree closely.
    const double min_iou = g.distance_m < 30 ? 0.9 : min_iou_far;
    EXPECT_GE(iou(px, g.bbox), min_iou) << px << " vs " << g.bbox << " at " << g.distance_m;
    ::testing::Test::RecordProperty(
        "iou_" + std::to_string(scale) + "x_" + std::to_string(int(g.distance_m)),
        std::to_string(iou(px, g.bbox)));
    EXPECT_GT(g.visible_fraction, 0.8);
  }
}

}  // namespace
}  // namespace ades::harness
