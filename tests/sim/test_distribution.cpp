// Scenario distributions: every sampler kind, determinism, the road generator, bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include "ades/sim/distribution.hpp"
#include "ades/sim/network_builder.hpp"
#include "ades/sim/road_generator.hpp"
#include "temp_dir.hpp"

namespace ades::sim {
namespace {

namespace fs = std::filesystem;

// Sampling without netconvert: these tests check the files, `ades run` builds the roads.
SampleOptions noNetconvert() {
  SampleOptions o;
  o.build_networks = false;
  return o;
}

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string writeDist(const test::TempDir& dir, const std::string& text,
                      const std::string& name = "dist.yaml") {
  const fs::path p = fs::path(dir.path()) / name;
  std::ofstream(p) << text;
  return p.string();
}

// A distribution on the library's straight road: the template carries its own network.
std::string fixedRoad(const std::string& scenario_extra) {
  const std::string net = std::string(ADES_SCENARIO_DIR) + "/networks/straight_2lane";
  return "name: t\nsplits:\n  dev: {seeds: [0, 9]}\n  test: {seeds: [100, 109]}\nscenario:\n"
         "  duration_s: 5\n  network: {nodes: " +
         net + ".nod.xml, edges: " + net + ".edg.xml}\n  ego: {route: [E0]}\n" + scenario_extra;
}

std::vector<std::uint32_t> seedRange(std::uint32_t n) {
  std::vector<std::uint32_t> s;
  for (std::uint32_t i = 0; i < n; ++i) s.push_back(i);
  return s;
}

std::vector<Scenario> sampleAll(const std::string& dist, std::uint32_t n, const std::string& out) {
  const Distribution d = loadDistribution(dist);
  std::vector<Scenario> out_sc;
  for (const auto& s : sampleScenarios(d, seedRange(n), out, noNetconvert()))
    out_sc.push_back(loadScenario(s.path));
  return out_sc;
}

// Expects a ScenarioError at file:line with the field and a phrase.
void expectError(const std::string& dist, int line, const std::string& field,
                 const std::string& phrase) {
  try {
    loadDistribution(dist);
    FAIL() << "no error; expected " << field;
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(std::string(e.what()).find(phrase), std::string::npos) << e.what();
  }
}

TEST(Distribution, UniformStaysInItsRangeAndSpreadsOverIt) {
  test::TempDir dir;
  const auto sc =
      sampleAll(writeDist(dir, fixedRoad("  camera: {hfov_deg: {uniform: [40, 80]}}\n")), 200,
                dir.path() + "/out");
  double lo = 1e9, hi = -1e9, sum = 0;
  for (const Scenario& s : sc) {
    lo = std::min(lo, s.camera.hfov_deg);
    hi = std::max(hi, s.camera.hfov_deg);
    sum += s.camera.hfov_deg;
  }
  EXPECT_GE(lo, 40.0);
  EXPECT_LE(hi, 80.0);
  EXPECT_LT(lo, 42.0);  // 200 draws reach both ends of the range
  EXPECT_GT(hi, 78.0);
  EXPECT_NEAR(sum / 200, 60.0, 2.5);  // mean of U(40, 80), 3 standard errors
}

TEST(Distribution, IntUniformDrawsEveryIntegerBothEndsIncluded) {
  test::TempDir dir;
  const auto sc =
      sampleAll(writeDist(dir, fixedRoad("  sensor: {jpeg_quality: {int_uniform: [90, 93]}}\n")),
                120, dir.path() + "/out");
  std::map<int, int> count;
  for (const Scenario& s : sc) ++count[s.sensor.jpeg_quality];
  ASSERT_EQ(count.size(), 4u);
  EXPECT_EQ(count.begin()->first, 90);
  EXPECT_EQ(count.rbegin()->first, 93);
  for (const auto& [v, n] : count) EXPECT_GT(n, 15) << v;  // 30 expected each
}

TEST(Distribution, NormalHasItsMeanAndSpreadAndIsClipped) {
  test::TempDir dir;
  const auto sc = sampleAll(
      writeDist(dir, fixedRoad("  camera: {pitch_deg: {normal: [2, 1.5], clip: [-1, 4]}}\n")), 300,
      dir.path() + "/out");
  double sum = 0;
  int at_clip = 0;
  for (const Scenario& s : sc) {
    EXPECT_GE(s.camera.pitch_deg, -1.0);
    EXPECT_LE(s.camera.pitch_deg, 4.0);
    at_clip += s.camera.pitch_deg == 4.0 || s.camera.pitch_deg == -1.0;
    sum += s.camera.pitch_deg;
  }
  // P(x > 4) + P(x < -1) = 0.091 + 0.023 for N(2, 1.5): about 34 of 300 sit on a clip end.
  EXPECT_GT(at_clip, 15);
  EXPECT_LT(at_clip, 60);
  EXPECT_NEAR(sum / 300, 2.0, 0.2);
}

TEST(Distribution, ChoiceFollowsItsWeightsAndResolvesNestedSamplers) {
  test::TempDir dir;
  const auto sc = sampleAll(
      writeDist(dir, fixedRoad("  lighting:\n    preset: {choice: [day, night], weights: [3, 1]}\n"
                               "    fog_density: {choice: [0, {uniform: [0.01, 0.02]}]}\n")),
      400, dir.path() + "/out");
  int night = 0, fog = 0;
  for (const Scenario& s : sc) {
    night += s.lighting.preset == "night";
    if (s.lighting.fog_density > 0) {
      ++fog;
      EXPECT_GE(s.lighting.fog_density, 0.01);
      EXPECT_LE(s.lighting.fog_density, 0.02);
    }
  }
  EXPECT_NEAR(night / 400.0, 0.25, 0.065);  // 3 standard errors
  EXPECT_NEAR(fog / 400.0, 0.5, 0.075);
}

TEST(Distribution, SameSeedSameBytesOtherSeedOtherFile) {
  test::TempDir dir;
  const std::string dist = std::string(ADES_SCENARIO_DIR) + "/distributions/rural.yaml";
  const Distribution d = loadDistribution(dist);
  const auto a = sampleScenarios(d, {3, 4}, dir.path() + "/a", noNetconvert());
  const auto b = sampleScenarios(loadDistribution(dist), {3}, dir.path() + "/b", noNetconvert());
  EXPECT_EQ(readFile(a[0].path), readFile(b[0].path));
  EXPECT_EQ(readFile(fs::path(dir.path()) / "a/networks/rural_3.edg.xml"),
            readFile(fs::path(dir.path()) / "b/networks/rural_3.edg.xml"));
  EXPECT_NE(readFile(a[0].path), readFile(a[1].path));
  EXPECT_EQ(loadScenario(a[0].path).name, "rural_3");
}

TEST(Distribution, SplitsAreNamedSeedSets) {
  test::TempDir dir;
  const Distribution d = loadDistribution(writeDist(dir, fixedRoad("")));
  EXPECT_EQ(findSplit(d, "dev").seeds.size(), 10u);
  EXPECT_EQ(findSplit(d, "test").seeds.front(), 100u);
  try {
    findSplit(d, "train");
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("this distribution has: dev, test"), std::string::npos);
    EXPECT_EQ(e.line(), 2);  // the `splits` key
    EXPECT_EQ(e.column(), 1);
  }
}

TEST(Distribution, BadInputIsReportedAtItsLine) {
  test::TempDir dir;
  const std::string head = "name: t\nsplits:\n  dev: {seeds: [0, 9]}\n";
  // Line numbers count from 1; the scenario template starts on line 4 in these.
  expectError(writeDist(dir, fixedRoad("  camera: {hfov_deg: {lognormal: [4, 0.1]}}\n"), "a.yaml"),
              9, "scenario.camera.hfov_deg.lognormal", "unknown distribution kind 'lognormal'");
  expectError(writeDist(dir, fixedRoad("  camera: {hfov_deg: {uniform: [80, 40]}}\n"), "b.yaml"), 9,
              "scenario.camera.hfov_deg.uniform", "a = 80 > b = 40");
  expectError(
      writeDist(dir, fixedRoad("  lighting: {preset: {choice: [day, dusk], weights: [1]}}\n"),
                "c.yaml"),
      9, "scenario.lighting.preset.weights", "expected a list of 2 weights");
  expectError(writeDist(dir, head + "  test: {}\nscenario: {}\n", "d.yaml"), 4, "splits.test",
              "a split with no seeds");
  expectError(writeDist(dir, head + "  test: {seeds: [5, 20]}\nscenario: {}\n", "e.yaml"), 4,
              "splits.test", "seed 5 is also in split 'dev'");
  // A range the scenario cannot take: found at load by drawing both ends.
  expectError(writeDist(dir, fixedRoad("  camera: {hfov_deg: {uniform: [40, 200]}}\n"), "f.yaml"),
              9, "scenario.camera.hfov_deg", "expected a number in [20, 120]");
  // A typo in the template, in a choice's second alternative.
  expectError(
      writeDist(dir, fixedRoad("  lighting: {choice: [day, {preset: dusk, fogg: 1}]}\n"), "g.yaml"),
      9, "scenario.lighting.fogg", "unknown key 'fogg'");
  expectError(writeDist(dir, fixedRoad("  seed: 3\n"), "h.yaml"), 9, "scenario.seed",
              "set by the sampler");
  expectError(writeDist(dir, head + "road: {lanes: 2}\nscenario: {ego: {}}\n", "i.yaml"), 4,
              "road.lanes", "unknown key 'lanes'");
}

TEST(Distribution, ADrawTheScenarioRejectsNamesItsSeedAndWritesNothing) {
  test::TempDir dir;
  // The probes use the mean of an unclipped normal, so only a sample finds the bad draw.
  const Distribution d =
      loadDistribution(writeDist(dir, fixedRoad("  camera: {hfov_deg: {normal: [100, 40]}}\n")));
  const std::string out = dir.path() + "/out";
  try {
    sampleScenarios(d, seedRange(50), out, noNetconvert());
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.line(), 9) << e.what();
    EXPECT_NE(std::string(e.what()).find("sample seed "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("drawn: "), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(out));
  for (const auto& e : fs::directory_iterator(dir.path()))
    EXPECT_EQ(e.path().filename().string().find(".out.sampling"), std::string::npos);
}

// A road netconvert rejects (here a stand-in netconvert that fails, first on the PATH) names
// the seed and the drawn road, and leaves nothing behind.
TEST(Distribution, ARoadNetconvertRejectsNamesItsSeedAndRoad) {
  test::TempDir dir;
  const fs::path bin = fs::path(dir.path()) / "bin";
  fs::create_directories(bin);
  std::ofstream(bin / "netconvert")
      << "#!/bin/sh\necho 'Error: rejected by the stand-in' >&2\nexit 1\n";
  fs::permissions(bin / "netconvert", fs::perms::owner_all);
  const std::string old_path = std::getenv("PATH") ? std::getenv("PATH") : "";
  setenv("PATH", (bin.string() + ":" + old_path).c_str(), 1);
  const Distribution d =
      loadDistribution(std::string(ADES_SCENARIO_DIR) + "/distributions/rural.yaml");
  const std::string out = dir.path() + "/out";
  try {
    sampleScenarios(d, {4}, out);
    ADD_FAILURE() << "no error";
  } catch (const ScenarioError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.field(), "road") << what;
    EXPECT_NE(what.find("sample seed 4: netconvert rejected the generated road ("),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("rejected by the stand-in"), std::string::npos) << what;
  }
  setenv("PATH", old_path.c_str(), 1);
  EXPECT_FALSE(fs::exists(out));
}

TEST(RoadGenerator, AQuarterArcEndsWhereGeometrySays) {
  RoadSpec spec;
  RoadPiece arc;
  arc.kind = RoadPiece::Kind::kCurve;
  arc.radius_m = 100;
  arc.length_m = 100 * M_PI / 2;
  arc.transition_m = 0;
  arc.left = true;
  spec.pieces = {arc};
  const GeneratedRoad road = generateRoad(spec);
  std::smatch m;
  const std::regex n1("id=\"n1\" x=\"([-0-9.]+)\" y=\"([-0-9.]+)\"");
  ASSERT_TRUE(std::regex_search(road.nodes_xml, m, n1));
  EXPECT_NEAR(std::stod(m[1]), 100.0, 0.05);  // (R sin 90, R (1 - cos 90))
  EXPECT_NEAR(std::stod(m[2]), 100.0, 0.05);
  EXPECT_NEAR(road.route_length_m, arc.length_m, 0.3);
}

TEST(RoadGenerator, ClothoidsTurnByHalfTheirLengthOverTheRadius) {
  // An S-bend returns to its heading; a curve with transitions T turns by (L + T) / R.
  RoadSpec spec;
  RoadPiece c;
  c.kind = RoadPiece::Kind::kCurve;
  c.radius_m = 200;
  c.transition_m = 50;
  c.length_m = 200 * M_PI / 2 - 50;  // total turn 90 deg
  c.left = false;
  RoadPiece straight;
  straight.length_m = 100;
  spec.pieces = {c, straight};
  const GeneratedRoad road = generateRoad(spec);
  // After the curve the road runs south: the last 100 m keep x and lower y by 100.
  const std::regex shape("shape=\"([^\"]+)\"");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(road.edges_xml, m, shape));
  std::istringstream pts(m[1].str());
  std::vector<std::pair<double, double>> xy;
  for (std::string p; pts >> p;) {
    double x = 0, y = 0;
    std::sscanf(p.c_str(), "%lf,%lf", &x, &y);
    xy.push_back({x, y});
  }
  ASSERT_GT(xy.size(), 60u);
  const auto& end = xy.back();
  const auto& before = xy[xy.size() - 51];  // 100 m earlier, 2 m apart
  EXPECT_NEAR(end.first, before.first, 0.05);
  EXPECT_NEAR(before.second - end.second, 100.0, 0.1);
}

TEST(RoadGenerator, GridRouteIsConnectedAndTurns) {
  RoadSpec spec;
  spec.layout = RoadSpec::Layout::kGrid;
  spec.grid.blocks = 4;
  spec.grid.block_m = 100;
  spec.grid.turn = GridLayout::Turn::kLeft;
  spec.grid.turn_block = 2;
  const GeneratedRoad road = generateRoad(spec);
  const std::vector<std::string> want = {"g0_1g1_1", "g1_1g2_1", "g2_1g2_2", "g2_2g2_3",
                                         "g2_3g2_4"};
  EXPECT_EQ(road.route, want);
  for (const std::string& e : road.route)
    EXPECT_NE(road.edges_xml.find("id=\"" + e + "\""), std::string::npos) << e;
}

TEST(RoadGenerator, NetconvertBuildsEveryLayout) {
  test::TempDir dir;
  for (const std::string name : {"rural", "urban", "highway", "adverse"}) {
    const std::string dist = std::string(ADES_SCENARIO_DIR) + "/distributions/" + name + ".yaml";
    const auto written =
        sampleScenarios(loadDistribution(dist), {0, 1, 2}, dir.path() + "/" + name);
    ASSERT_EQ(written.size(), 3u) << name;
    for (const auto& s : written) {
      const Scenario sc = loadScenario(s.path);
      EXPECT_FALSE(sc.ego.route.empty()) << s.path;
    }
  }
}

}  // namespace
}  // namespace ades::sim
