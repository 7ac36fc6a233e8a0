// Scenario files: the default scenario, every validation error at its exact position, the
// lighting and marking presets, and overrides on top of them.
#include "ades/sim/scenario.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "ades/sim/sign_catalog.hpp"

namespace ades::sim {
namespace {

namespace fs = std::filesystem;

const std::string kData = ADES_TEST_DATA_DIR "/scenarios";
const std::string kScenarios = ADES_SCENARIO_DIR;

std::string good(const std::string& name) {
  return kData + "/good/" + name + ".yaml";
}
std::string bad(const std::string& name) {
  return kData + "/bad/" + name + ".yaml";
}

std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

/// Writes text to a fresh file under the test temp dir and returns its path.
std::string writeTemp(const std::string& name, const std::string& text) {
  const fs::path dir = fs::path(testing::TempDir()) / "ades_test_scenario";
  fs::create_directories(dir);
  const fs::path p = dir / name;
  std::ofstream(p, std::ios::binary) << text;
  return p.string();
}

/// Loads a file that must be rejected and returns the error.
ScenarioError loadError(const std::string& path) {
  try {
    loadScenario(path);
  } catch (const ScenarioError& e) {
    return e;
  }
  ADD_FAILURE() << path << " was accepted";
  return ScenarioError(path, -1, -1, "", "");
}

bool sameRgb(const Rgb& a, const Rgb& b) {
  return a == b;
}

// ---------------------------------------------------------------------------------------------
// The default scenario

TEST(DefaultScenario, LoadsWithTheDocumentedValues) {
  const std::string path = kScenarios + "/straight_day.yaml";
  const Scenario sc = loadScenario(path);
  EXPECT_EQ(sc.name, "straight_day");
  EXPECT_EQ(sc.source_file, fs::path(path).lexically_normal().string());
  EXPECT_EQ(sc.seed, 42u);
  EXPECT_DOUBLE_EQ(sc.duration_s, 30.0);
  EXPECT_DOUBLE_EQ(sc.sumo_step_s, 0.001);

  ASSERT_EQ(sc.network.kind, NetworkSpec::Kind::kPlainXml);
  EXPECT_EQ(sc.network.node_file, kScenarios + "/networks/straight_2lane.nod.xml");
  EXPECT_EQ(sc.network.edge_file, kScenarios + "/networks/straight_2lane.edg.xml");
  EXPECT_TRUE(fs::path(sc.network.node_file).is_absolute());
  EXPECT_TRUE(fs::is_regular_file(sc.network.node_file));
  EXPECT_TRUE(fs::is_regular_file(sc.network.edge_file));
  EXPECT_TRUE(sc.network.net_file.empty());

  EXPECT_EQ(sc.ego.route, std::vector<std::string>{"E0"});
  EXPECT_DOUBLE_EQ(sc.ego.depart_speed_mps, 13.89);
  EXPECT_DOUBLE_EQ(sc.ego.max_speed_mps, 13.89);
  EXPECT_DOUBLE_EQ(sc.ego.depart_pos_m, 20.0);
  EXPECT_EQ(sc.ego.depart_lane, 0);

  const CameraParams def;
  EXPECT_EQ(sc.camera.width, 512);
  EXPECT_EQ(sc.camera.height, 288);
  EXPECT_DOUBLE_EQ(sc.camera.hfov_deg, def.hfov_deg);
  EXPECT_DOUBLE_EQ(sc.camera.mount_height_m, def.mount_height_m);
  EXPECT_DOUBLE_EQ(sc.camera.pitch_deg, def.pitch_deg);

  EXPECT_EQ(sc.lighting.preset, "day");
  EXPECT_DOUBLE_EQ(sc.lighting.sun_elevation_deg, lightingPreset("day").sun_elevation_deg);
  EXPECT_EQ(sc.markings.preset, "standard");
  EXPECT_FALSE(sc.markings.centre_dashed);
}

TEST(DefaultScenario, CarriesItsRegressionThresholds) {
  const Scenario sc = loadScenario(kScenarios + "/straight_day.yaml");
  ASSERT_EQ(sc.expectations.size(), 12u);
  EXPECT_EQ(sc.expectations[2].metric, "signs_gt.views_counted");
  // The GA sign detector: TPR floors per shape and a false-positive ceiling.
  EXPECT_EQ(sc.expectations[3].metric, "signs.circle.tpr");
  EXPECT_DOUBLE_EQ(sc.expectations[3].min, 0.95);
  EXPECT_EQ(sc.expectations[4].metric, "signs.triangle.tpr");
  EXPECT_DOUBLE_EQ(sc.expectations[4].min, 0.90);
  EXPECT_EQ(sc.expectations[5].metric, "signs.fp_per_frame");
  EXPECT_DOUBLE_EQ(sc.expectations[5].max, 0.05);
  EXPECT_TRUE(std::isinf(sc.expectations[5].min));
  // Classification error ceilings for the default model.
  EXPECT_EQ(sc.expectations[8].metric, "classification.overall.error_rate");
  EXPECT_DOUBLE_EQ(sc.expectations[8].max, 0.10);
  // The shipped tracked lanes by TuSimple and CULane rules.
  EXPECT_EQ(sc.expectations[9].metric, "lanes.tusimple.accuracy");
  EXPECT_DOUBLE_EQ(sc.expectations[9].min, 0.95);
  EXPECT_EQ(sc.expectations[10].metric, "lanes.culane.f1");
  EXPECT_EQ(sc.expectations[11].metric, "lanes.lateral_error_m.20m.median");
  EXPECT_EQ(sc.expectations[0].metric, "lanes.mht.recall");
  EXPECT_DOUBLE_EQ(sc.expectations[0].min, 0.95);
  EXPECT_TRUE(std::isinf(sc.expectations[0].max));
  EXPECT_EQ(sc.expectations[1].metric, "lanes.mht.precision");
  EXPECT_GT(sc.expectations[1].line, sc.expectations[0].line);
}

TEST(DefaultScenario, NetworkFilesDescribeTheStraightTwoWayRoad) {
  const std::string nodes = readText(kScenarios + "/networks/straight_2lane.nod.xml");
  const std::string edges = readText(kScenarios + "/networks/straight_2lane.edg.xml");
  EXPECT_NE(nodes.find(R"(id="n0" x="0.00" y="0.00")"), std::string::npos);
  EXPECT_NE(nodes.find(R"(id="n1" x="2000.00" y="0.00")"), std::string::npos);
  EXPECT_NE(edges.find(R"(id="E0" from="n0" to="n1")"), std::string::npos);
  EXPECT_NE(edges.find(R"(id="-E0" from="n1" to="n0")"), std::string::npos);
  // Both directions: one 3.5 m lane at 13.89 m/s.
  std::size_t count = 0;
  for (std::size_t at = 0;
       (at = edges.find(R"(numLanes="1" speed="13.89" width="3.5")", at)) != std::string::npos;
       ++at) {
    ++count;
  }
  EXPECT_EQ(count, 2u);
}

TEST(DefaultScenario, StaysAStraightTwoWayRoadWithSignsAndScenery) {
  const Scenario sc = loadScenario(kScenarios + "/straight_day.yaml");
  EXPECT_GE(sc.signs.size(), 4u);
  EXPECT_TRUE(sc.scatter.enabled);
  EXPECT_TRUE(sc.scenery.enabled);
  EXPECT_TRUE(sc.tunnels.empty());
  EXPECT_DOUBLE_EQ(sc.traffic.vehicles_per_km, 0.0);
}

// ---------------------------------------------------------------------------------------------
// The scenario library (scenarios/*.yaml)

std::vector<std::string> libraryScenarios() {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(kScenarios)) {
    if (e.path().extension() == ".yaml") out.push_back(e.path().stem().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(ScenarioLibrary, HoldsTheAgreedScenariosWithinTheTimeBudget) {
  const std::vector<std::string> expected = {"curve_day",    "dusk",
                                             "fog",          "lane_change",
                                             "night",        "opendrive_curve",
                                             "osm_town",     "overcast",
                                             "rain",         "red_clutter",
                                             "shadows_noon", "straight_day",
                                             "tunnel",       "urban_grid_traffic"};
  EXPECT_EQ(libraryScenarios(), expected);
  // The suite drives every scenario fully with the default methods, at 70-180 frames/s on two
  // cores: about 6 min of driving is under 2 min of the suite's time.
  double total_s = 0.0;
  for (const std::string& name : libraryScenarios()) {
    total_s += loadScenario(kScenarios + "/" + name + ".yaml").duration_s;
  }
  EXPECT_LE(total_s, 375.0);
}

class LibraryFile : public testing::TestWithParam<std::string> {};

TEST_P(LibraryFile, LoadsAndStatesItsPurposeSignsAndThresholds) {
  const std::string path = kScenarios + "/" + GetParam() + ".yaml";
  const Scenario sc = loadScenario(path);
  EXPECT_EQ(sc.name, GetParam());
  EXPECT_GE(sc.duration_s, 20.0);
  EXPECT_LE(sc.duration_s, 30.0);
  // A comment at the top says what the scenario is for.
  const std::string text = readText(path);
  EXPECT_EQ(text.rfind("# ", 0), 0u);
  EXPECT_NE(text.find("What it is for"), std::string::npos);
  // Every library scenario guards something; rates are bounded in [0, 1].
  ASSERT_FALSE(sc.expectations.empty());
  for (const Expectation& x : sc.expectations) {
    EXPECT_TRUE(std::isfinite(x.min) || std::isfinite(x.max)) << x.metric;
    const bool rate = x.metric.find("recall") != std::string::npos ||
                      x.metric.find("precision") != std::string::npos;
    if (rate) {
      EXPECT_GE(x.min, 0.0) << x.metric;
      EXPECT_LE(x.min, 1.0) << x.metric;
    }
  }
  // Signs of all four families: placed explicitly, or in the scatter's mix.
  std::set<SignFamily> families;
  for (const SignPlacement& p : sc.signs) {
    const SignClass* c = findSignClass(p.class_key);
    ASSERT_NE(c, nullptr) << p.class_key;
    families.insert(c->family);
  }
  if (sc.scatter.enabled) {
    for (const auto& [key, weight] : sc.scatter.mix) {
      if (weight <= 0.0) continue;
      if (const SignClass* c = findSignClass(key)) families.insert(c->family);
      for (const SignFamily f : {SignFamily::kWarning, SignFamily::kProhibition,
                                 SignFamily::kRegulatory, SignFamily::kInformational}) {
        if (key == toString(f)) families.insert(f);
      }
    }
  }
  EXPECT_EQ(families.size(), 4u);
  // Explicit signs stand ahead of the ego, on its route, within what it drives.
  const double reach = sc.ego.depart_pos_m + sc.ego.max_speed_mps * sc.duration_s;
  for (const SignPlacement& p : sc.signs) {
    const bool on_route =
        std::find(sc.ego.route.begin(), sc.ego.route.end(), p.edge_id) != sc.ego.route.end();
    if (on_route && p.edge_id == sc.ego.route.front()) {
      EXPECT_GT(p.pos_m, sc.ego.depart_pos_m) << p.class_key << " at line " << p.line;
      EXPECT_LT(p.pos_m, reach) << p.class_key << " at line " << p.line;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Scenarios, LibraryFile, testing::ValuesIn(libraryScenarios()),
                         [](const testing::TestParamInfo<std::string>& info) {
                           return info.param;
                         });

// ---------------------------------------------------------------------------------------------
// Good files: every key, the other network forms, defaults and overrides

TEST(LoadScenario, EveryKeyGiven) {
  const Scenario sc = loadScenario(good("full_net"));
  EXPECT_EQ(sc.name, "full-net_1");
  EXPECT_EQ(sc.seed, 4294967295u);
  EXPECT_DOUBLE_EQ(sc.duration_s, 12.5);
  EXPECT_DOUBLE_EQ(sc.sumo_step_s, 0.05);

  ASSERT_EQ(sc.network.kind, NetworkSpec::Kind::kNetFile);
  EXPECT_EQ(sc.network.net_file, kData + "/networks/tiny.net.xml");
  EXPECT_TRUE(sc.network.node_file.empty());

  EXPECT_EQ(sc.ego.route, (std::vector<std::string>{"E0", "-E0"}));
  EXPECT_DOUBLE_EQ(sc.ego.depart_speed_mps, 5.0);
  EXPECT_DOUBLE_EQ(sc.ego.max_speed_mps, 20.5);
  EXPECT_DOUBLE_EQ(sc.ego.depart_pos_m, 7.25);
  EXPECT_EQ(sc.ego.depart_lane, 1);

  EXPECT_EQ(sc.camera.width, 512);
  EXPECT_EQ(sc.camera.height, 288);
  EXPECT_DOUBLE_EQ(sc.camera.hfov_deg, 75.0);
  EXPECT_DOUBLE_EQ(sc.camera.mount_height_m, 1.6);
  EXPECT_DOUBLE_EQ(sc.camera.pitch_deg, -2.5);
  EXPECT_DOUBLE_EQ(sc.camera.forward_offset_m, -2.0);
  EXPECT_DOUBLE_EQ(sc.camera.lateral_offset_m, 0.4);
  EXPECT_DOUBLE_EQ(sc.camera.k1, -0.12);
  EXPECT_DOUBLE_EQ(sc.camera.k2, 0.03);

  // dusk, with three fields overridden; the rest stay dusk's.
  const Lighting dusk = lightingPreset("dusk");
  EXPECT_EQ(sc.lighting.preset, "dusk");
  EXPECT_DOUBLE_EQ(sc.lighting.sun_azimuth_deg, 300.0);
  EXPECT_DOUBLE_EQ(sc.lighting.fog_density, 0.02);
  EXPECT_DOUBLE_EQ(sc.lighting.rain, 0.5);
  EXPECT_DOUBLE_EQ(sc.lighting.sun_elevation_deg, dusk.sun_elevation_deg);
  EXPECT_DOUBLE_EQ(sc.lighting.exposure, dusk.exposure);
  EXPECT_TRUE(sameRgb(sc.lighting.sun_colour, dusk.sun_colour));
  ASSERT_TRUE(dusk.shadows);  // so that false below is the file's
  EXPECT_FALSE(sc.lighting.shadows);
  EXPECT_DOUBLE_EQ(sc.lighting.headlight_intensity, 0.8);
  EXPECT_DOUBLE_EQ(sc.lighting.lamp_intensity, 1.5);
  EXPECT_DOUBLE_EQ(sc.lighting.retroreflection, 2.0);

  const MarkingStyle yellow = markingPreset("yellow_centre");
  EXPECT_EQ(sc.markings.preset, "yellow_centre");
  EXPECT_DOUBLE_EQ(sc.markings.line_width_m, 0.2);
  EXPECT_DOUBLE_EQ(sc.markings.dash_length_m, 4.0);
  EXPECT_DOUBLE_EQ(sc.markings.gap_length_m, 8.0);
  EXPECT_TRUE(sc.markings.centre_dashed);
  EXPECT_TRUE(sameRgb(sc.markings.centre_colour, yellow.centre_colour));

  ASSERT_EQ(sc.signs.size(), 2u);
  const SignPlacement& s0 = sc.signs[0];
  EXPECT_EQ(s0.class_key, "speed_limit_50");
  EXPECT_EQ(s0.edge_id, "E0");
  EXPECT_DOUBLE_EQ(s0.pos_m, 40.0);
  EXPECT_TRUE(s0.left_side);
  EXPECT_DOUBLE_EQ(s0.lateral_offset_m, 1.2);
  EXPECT_DOUBLE_EQ(s0.mount_height_m, 2.5);
  EXPECT_DOUBLE_EQ(s0.yaw_deg, -10.0);
  EXPECT_DOUBLE_EQ(s0.face_size_m, 0.9);
  EXPECT_DOUBLE_EQ(s0.fade, 0.3);
  EXPECT_DOUBLE_EQ(s0.tilt_deg, 5.0);
  EXPECT_EQ(s0.line, 38);  // the item's first key
  EXPECT_EQ(s0.column, 5);
  // The flow-map item takes the SignPlacement defaults.
  const SignPlacement& s1 = sc.signs[1];
  const SignPlacement def_sign;
  EXPECT_EQ(s1.edge_id, "-E0");
  EXPECT_DOUBLE_EQ(s1.pos_m, 10.0);
  EXPECT_FALSE(s1.left_side);
  EXPECT_DOUBLE_EQ(s1.lateral_offset_m, def_sign.lateral_offset_m);
  EXPECT_DOUBLE_EQ(s1.mount_height_m, def_sign.mount_height_m);
  EXPECT_DOUBLE_EQ(s1.face_size_m, def_sign.face_size_m);
  EXPECT_EQ(s1.line, 48);
  EXPECT_EQ(s1.column, 5);

  EXPECT_TRUE(sc.scatter.enabled);
  EXPECT_DOUBLE_EQ(sc.scatter.spacing_m, 45.0);
  const std::vector<std::pair<std::string, double>> mix = {
      {"warning", 2.0}, {"speed_limit_50", 0.5}, {"informational", 0.0}};
  EXPECT_EQ(sc.scatter.mix, mix);
  EXPECT_DOUBLE_EQ(sc.scatter.face_size_m.min, 0.6);
  EXPECT_DOUBLE_EQ(sc.scatter.face_size_m.max, 0.6);
  EXPECT_DOUBLE_EQ(sc.scatter.left_fraction, 0.25);

  EXPECT_DOUBLE_EQ(sc.traffic.vehicles_per_km, 12.0);
  EXPECT_DOUBLE_EQ(sc.traffic.truck_fraction, 0.2);
  EXPECT_DOUBLE_EQ(sc.traffic.red_fraction, 0.5);

  EXPECT_FALSE(sc.scenery.enabled);
  EXPECT_DOUBLE_EQ(sc.scenery.building_density, 0.8);
  EXPECT_DOUBLE_EQ(sc.scenery.tree_density, 0.1);
  EXPECT_FALSE(sc.scenery.sidewalks);
  EXPECT_FALSE(sc.scenery.street_lamps);
  EXPECT_DOUBLE_EQ(sc.scenery.lamp_spacing_m, 50.0);
  ASSERT_EQ(sc.scenery.building_colours.size(), 2u);
  EXPECT_TRUE(sameRgb(sc.scenery.building_colours[0], Rgb{0.7f, 0.1f, 0.1f}));
  EXPECT_TRUE(sameRgb(sc.scenery.building_colours[1], Rgb{0.5f, 0.5f, 0.5f}));
  EXPECT_DOUBLE_EQ(sc.scenery.building_min_height_m, 10.0);
  EXPECT_DOUBLE_EQ(sc.scenery.building_max_height_m, 40.0);
  EXPECT_DOUBLE_EQ(sc.scenery.building_min_setback_m, 1.0);
  EXPECT_DOUBLE_EQ(sc.scenery.building_max_setback_m, 3.0);

  ASSERT_EQ(sc.tunnels.size(), 1u);
  EXPECT_EQ(sc.tunnels[0].edge_id, "E0");
  EXPECT_DOUBLE_EQ(sc.tunnels[0].start_m, 20.0);
  EXPECT_DOUBLE_EQ(sc.tunnels[0].end_m, 60.0);
  EXPECT_EQ(sc.tunnels[0].line, 70);
  EXPECT_EQ(sc.tunnels[0].column, 5);

  EXPECT_DOUBLE_EQ(sc.sensor.noise_sigma, 3.0);
  EXPECT_DOUBLE_EQ(sc.sensor.shot_noise, 0.5);
  EXPECT_DOUBLE_EQ(sc.sensor.gain, 2.0);
  EXPECT_DOUBLE_EQ(sc.sensor.exposure_time_s, 0.01);
  EXPECT_DOUBLE_EQ(sc.sensor.vignetting, 0.3);
  EXPECT_TRUE(sc.sensor.auto_exposure);
  EXPECT_DOUBLE_EQ(sc.sensor.auto_exposure_tau_s, 1.5);
  EXPECT_EQ(sc.sensor.jpeg_quality, 80);
}

TEST(LoadScenario, OsmNetworkForm) {
  const Scenario sc = loadScenario(good("osm"));
  ASSERT_EQ(sc.network.kind, NetworkSpec::Kind::kOsm);
  EXPECT_EQ(sc.network.osm_file, kData + "/networks/tiny.osm");
  EXPECT_TRUE(sc.network.node_file.empty());
  EXPECT_TRUE(sc.network.net_file.empty());
  EXPECT_EQ(sc.ego.route, std::vector<std::string>{"10"});
}

TEST(LoadScenario, OpenDriveNetworkForm) {
  const Scenario sc = loadScenario(kScenarios + "/opendrive_curve.yaml");
  ASSERT_EQ(sc.network.kind, NetworkSpec::Kind::kOpenDrive);
  EXPECT_EQ(sc.network.opendrive_file, kScenarios + "/networks/straight_curve.xodr");
  EXPECT_TRUE(sc.network.osm_file.empty());
  EXPECT_EQ(sc.ego.route, std::vector<std::string>{"-1"});
}

TEST(LoadScenario, NetgenerateKeepsOptionsInFileOrder) {
  const Scenario sc = loadScenario(good("netgenerate"));
  EXPECT_EQ(sc.seed, 0u);
  EXPECT_DOUBLE_EQ(sc.duration_s, 3600.0);
  ASSERT_EQ(sc.network.kind, NetworkSpec::Kind::kNetgenerate);
  EXPECT_EQ(sc.network.netgenerate_type, "grid");
  const std::vector<std::pair<std::string, std::string>> expected = {
      {"grid.number", "3"},
      {"grid.length", "200"},
      {"default-junction-type", "traffic_light"},
      {"no-turnarounds", "true"}};
  EXPECT_EQ(sc.network.netgenerate_options, expected);
  EXPECT_EQ(sc.ego.route, (std::vector<std::string>{"A0B0", "B0C0"}));
  EXPECT_EQ(sc.lighting.preset, "overcast");
  EXPECT_DOUBLE_EQ(sc.lighting.ambient, lightingPreset("overcast").ambient);
  EXPECT_EQ(sc.markings.preset, "dashed_centre");
  EXPECT_TRUE(sc.markings.centre_dashed);
}

TEST(LoadScenario, OptionalKeysTakeTheirDefaults) {
  const Scenario sc = loadScenario(good("minimal"));
  ASSERT_EQ(sc.network.kind, NetworkSpec::Kind::kPlainXml);
  EXPECT_EQ(sc.network.node_file, kData + "/networks/tiny.nod.xml");
  const EgoSpec ego;
  EXPECT_DOUBLE_EQ(sc.ego.depart_speed_mps, ego.depart_speed_mps);
  EXPECT_DOUBLE_EQ(sc.ego.max_speed_mps, 13.89);
  EXPECT_DOUBLE_EQ(sc.ego.depart_pos_m, 0.0);
  EXPECT_EQ(sc.ego.depart_lane, 0);
  const CameraParams cam;
  EXPECT_DOUBLE_EQ(sc.camera.hfov_deg, cam.hfov_deg);
  EXPECT_DOUBLE_EQ(sc.camera.mount_height_m, cam.mount_height_m);
  EXPECT_DOUBLE_EQ(sc.camera.pitch_deg, cam.pitch_deg);
  EXPECT_DOUBLE_EQ(sc.camera.forward_offset_m, cam.forward_offset_m);
  EXPECT_DOUBLE_EQ(sc.camera.lateral_offset_m, cam.lateral_offset_m);
  EXPECT_EQ(sc.lighting.preset, "day");
  EXPECT_DOUBLE_EQ(sc.lighting.sun_intensity, lightingPreset("day").sun_intensity);
  EXPECT_EQ(sc.markings.preset, "standard");
  EXPECT_DOUBLE_EQ(sc.sumo_step_s, 0.001);
  EXPECT_DOUBLE_EQ(sc.camera.k1, 0.0);
  EXPECT_DOUBLE_EQ(sc.camera.k2, 0.0);

  // No signs, no scatter, no tunnels, no traffic; scenery on with the header defaults; a clean
  // sensor.
  EXPECT_TRUE(sc.signs.empty());
  EXPECT_FALSE(sc.scatter.enabled);
  EXPECT_TRUE(sc.tunnels.empty());
  EXPECT_DOUBLE_EQ(sc.traffic.vehicles_per_km, 0.0);
  const SceneryParams scenery;
  EXPECT_TRUE(sc.scenery.enabled);
  EXPECT_DOUBLE_EQ(sc.scenery.building_density, scenery.building_density);
  EXPECT_DOUBLE_EQ(sc.scenery.lamp_spacing_m, scenery.lamp_spacing_m);
  EXPECT_TRUE(sc.scenery.building_colours.empty());
  EXPECT_DOUBLE_EQ(sc.scenery.building_min_setback_m, 4.0);
  EXPECT_DOUBLE_EQ(sc.scenery.building_max_height_m, 30.0);
  EXPECT_DOUBLE_EQ(sc.sensor.noise_sigma, 0.0);
  EXPECT_DOUBLE_EQ(sc.sensor.gain, 1.0);
  EXPECT_FALSE(sc.sensor.auto_exposure);
  EXPECT_EQ(sc.sensor.jpeg_quality, 0);
  // No `methods`: the harness runs its default set.
  EXPECT_TRUE(sc.methods.empty());
  EXPECT_EQ(sc.methods_line, 0);
  EXPECT_EQ(sc.methods_column, 0);
}

TEST(LoadScenario, MethodsKeepFileOrderAndPositions) {
  // Flow form, last line of full_net.yaml: `methods: [mht_robust_hmm, mht, peer]`.
  const Scenario sc = loadScenario(good("full_net"));
  EXPECT_EQ(sc.methods_line, 82);
  EXPECT_EQ(sc.methods_column, 1);
  ASSERT_EQ(sc.methods.size(), 3u);
  EXPECT_EQ(sc.methods[0].name, "mht_robust_hmm");
  EXPECT_EQ(sc.methods[1].name, "mht");
  EXPECT_EQ(sc.methods[2].name, "peer");
  EXPECT_EQ(sc.methods[0].line, 82);
  EXPECT_EQ(sc.methods[0].column, 11);
  EXPECT_EQ(sc.methods[1].line, 82);
  EXPECT_EQ(sc.methods[1].column, 27);
  EXPECT_EQ(sc.methods[2].line, 82);
  EXPECT_EQ(sc.methods[2].column, 32);

  // Block form; quoted names and names sim does not know are kept (the harness checks them
  // against its registry), as are the words `all` and `default`.
  const std::string path = writeTemp(
      "methods_block.yaml", "name: m\nseed: 1\nduration_s: 5\nnetwork: {net: " + kData +
                                "/networks/tiny.net.xml}\nego: {route: [E0]}\n"
                                "methods:\n  - classical\n  - \"ga\"\n  - all\n  - default\n"
                                "  - no_such_method_2\n");
  const Scenario b = loadScenario(path);
  EXPECT_EQ(b.methods_line, 6);
  EXPECT_EQ(b.methods_column, 1);
  std::vector<std::string> names;
  for (const MethodName& m : b.methods) {
    names.push_back(m.name);
    EXPECT_EQ(m.column, 5) << m.name;
  }
  EXPECT_EQ(names,
            (std::vector<std::string>{"classical", "ga", "all", "default", "no_such_method_2"}));
  ASSERT_EQ(b.methods.size(), 5u);
  for (std::size_t i = 0; i < b.methods.size(); ++i) {
    EXPECT_EQ(b.methods[i].line, 7 + static_cast<int>(i)) << b.methods[i].name;
  }
}

TEST(LoadScenario, EgoManeuversEveryActionWithAndWithoutOptions) {
  const Scenario sc = loadScenario(good("maneuvers"));
  using A = EgoManeuver::Action;
  const std::vector<EgoManeuver>& m = sc.ego.maneuvers;
  ASSERT_EQ(m.size(), 7u);
  // In file order, with their positions.
  EXPECT_EQ(m[0].action, A::kSpeed);
  EXPECT_DOUBLE_EQ(m[0].at_s, 0.0);
  EXPECT_DOUBLE_EQ(m[0].speed_mps, 10.0);
  EXPECT_DOUBLE_EQ(m[0].accel_duration_s, 0.0);
  EXPECT_EQ(m[0].line, 11);
  EXPECT_EQ(m[0].column, 7);
  EXPECT_EQ(m[1].action, A::kChangeLane);
  EXPECT_DOUBLE_EQ(m[1].at_s, 1.5);
  EXPECT_EQ(m[1].lane_delta, 1);
  EXPECT_DOUBLE_EQ(m[1].duration_s, 3.0);  // the default
  EXPECT_EQ(m[2].action, A::kChangeLane);
  EXPECT_EQ(m[2].lane_delta, -1);
  EXPECT_DOUBLE_EQ(m[2].duration_s, 4.5);
  EXPECT_EQ(m[3].action, A::kDrift);
  EXPECT_DOUBLE_EQ(m[3].at_s, 6.0);  // equal times keep file order
  EXPECT_DOUBLE_EQ(m[3].drift_m, -0.4);
  EXPECT_DOUBLE_EQ(m[3].duration_s, 3.0);
  EXPECT_EQ(m[4].action, A::kDrift);
  EXPECT_DOUBLE_EQ(m[4].drift_m, 0.25);
  EXPECT_DOUBLE_EQ(m[4].duration_s, 2.0);
  EXPECT_EQ(m[4].line, 15);
  EXPECT_EQ(m[4].column, 7);
  EXPECT_EQ(m[5].action, A::kSpeed);
  EXPECT_DOUBLE_EQ(m[5].speed_mps, 15.0);  // max_speed_mps itself is allowed
  EXPECT_DOUBLE_EQ(m[5].accel_duration_s, 3.0);
  EXPECT_EQ(m[6].lane_delta, -1);  // back to lane 0: allowed
  // No manoeuvres by default.
  EXPECT_TRUE(loadScenario(good("minimal")).ego.maneuvers.empty());
}

TEST(LoadScenario, ScatterWithoutMixWeighsTheFourFamiliesEqually) {
  const std::string path =
      writeTemp("scatter_default.yaml", "name: s\nseed: 1\nduration_s: 5\nnetwork: {net: " + kData +
                                            "/networks/tiny.net.xml}\nego: {route: [E0]}\n"
                                            "scatter: {spacing_m: 30}\n");
  const Scenario sc = loadScenario(path);
  EXPECT_TRUE(sc.scatter.enabled);
  EXPECT_DOUBLE_EQ(sc.scatter.spacing_m, 30.0);
  const std::vector<std::pair<std::string, double>> mix = {
      {"warning", 1.0}, {"prohibition", 1.0}, {"regulatory", 1.0}, {"informational", 1.0}};
  EXPECT_EQ(sc.scatter.mix, mix);
  EXPECT_DOUBLE_EQ(sc.scatter.face_size_m.min, 0.7);
  EXPECT_DOUBLE_EQ(sc.scatter.face_size_m.max, 0.7);
  EXPECT_DOUBLE_EQ(sc.scatter.left_fraction, 0.0);
}

TEST(LoadScenario, ScatterCanBeSwitchedOff) {
  const std::string path =
      writeTemp("scatter_off.yaml", "name: s\nseed: 1\nduration_s: 5\nnetwork: {net: " + kData +
                                        "/networks/tiny.net.xml}\nego: {route: [E0]}\n"
                                        "scatter: {enabled: false, spacing_m: 30}\n");
  EXPECT_FALSE(loadScenario(path).scatter.enabled);
}

TEST(LoadScenario, LightingPresetNamesEveryNewPreset) {
  for (const std::string name : {"sunny", "night", "fog", "rain"}) {
    const std::string path = writeTemp(
        "preset.yaml", "name: p\nseed: 1\nduration_s: 5\nnetwork: {net: " + kData +
                           "/networks/tiny.net.xml}\nego: {route: [E0]}\nlighting: " + name + "\n");
    const Scenario sc = loadScenario(path);
    EXPECT_EQ(sc.lighting.preset, name);
    EXPECT_DOUBLE_EQ(sc.lighting.ambient, lightingPreset(name).ambient);
  }
}

TEST(LoadScenario, MapWithoutPresetOverridesDayAndStandard) {
  const Scenario sc = loadScenario(good("lighting_override"));
  const Lighting day = lightingPreset("day");
  EXPECT_EQ(sc.lighting.preset, "day");
  EXPECT_DOUBLE_EQ(sc.lighting.sun_elevation_deg, -5.0);
  EXPECT_DOUBLE_EQ(sc.lighting.sun_intensity, 0.0);
  EXPECT_DOUBLE_EQ(sc.lighting.ambient, 10.0);
  EXPECT_DOUBLE_EQ(sc.lighting.exposure, 2.5);
  EXPECT_DOUBLE_EQ(sc.lighting.sun_azimuth_deg, day.sun_azimuth_deg);
  EXPECT_TRUE(sameRgb(sc.lighting.sky_zenith, day.sky_zenith));
  const MarkingStyle standard = markingPreset("standard");
  EXPECT_EQ(sc.markings.preset, "standard");
  EXPECT_DOUBLE_EQ(sc.markings.line_width_m, 0.5);
  EXPECT_DOUBLE_EQ(sc.markings.dash_length_m, standard.dash_length_m);
}

TEST(LoadScenario, SourceFileAndPathsAreAbsoluteAndNormalised) {
  const Scenario sc = loadScenario(kData + "/bad/../good/minimal.yaml");
  EXPECT_EQ(sc.source_file, good("minimal"));
  EXPECT_EQ(sc.network.edge_file, kData + "/networks/tiny.edg.xml");
}

TEST(LoadScenario, AbsoluteNetworkPathIsKept) {
  const std::string net = kData + "/networks/tiny.net.xml";
  const std::string path = writeTemp("absolute.yaml",
                                     "name: abs\nseed: 1\nduration_s: 5\n"
                                     "network: {net: " +
                                         net + "}\nego: {route: [E0]}\n");
  const Scenario sc = loadScenario(path);
  EXPECT_EQ(sc.network.net_file, net);
}

TEST(LoadScenario, BoundariesOfClosedRangesAreAccepted) {
  const std::string path = writeTemp(
      "bounds.yaml",
      "name: b\nseed: 0\nduration_s: 3600\nnetwork: {net: " + kData +
          "/networks/tiny.net.xml}\n"
          "ego: {route: [E0], depart_speed_mps: 70, max_speed_mps: 70, depart_pos_m: 0}\n"
          "camera: {hfov_deg: 20, mount_height_m: 5, pitch_deg: -30, forward_offset_m: -10,"
          " lateral_offset_m: 3}\n"
          "lighting: {sun_elevation_deg: 90, sun_azimuth_deg: 0, fog_density: 1, rain: 1}\n"
          "sumo: {step_length_s: 1}\n");
  const Scenario sc = loadScenario(path);
  EXPECT_DOUBLE_EQ(sc.ego.depart_speed_mps, 70.0);
  EXPECT_DOUBLE_EQ(sc.camera.hfov_deg, 20.0);
  EXPECT_DOUBLE_EQ(sc.lighting.sun_elevation_deg, 90.0);
  EXPECT_DOUBLE_EQ(sc.sumo_step_s, 1.0);
}

TEST(LoadScenario, BoundariesOfTheNewRangesAreAccepted) {
  const std::string head = "name: b\nseed: 0\nduration_s: 10\nnetwork: {net: " + kData +
                           "/networks/tiny.net.xml}\nego: {route: [E0]}\n";
  const std::string lo = writeTemp(
      "bounds_lo.yaml",
      head +
          "camera: {k1: -1, k2: -1}\n"
          "lighting: {headlight_intensity: 0, lamp_intensity: 0, retroreflection: 0}\n"
          "signs:\n  - {class: speed_limit_50, edge: E0, pos_m: 0, lateral_offset_m: 0,"
          " mount_height_m: 0.5, yaw_deg: -90, face_size_m: 0.3, fade: 0, tilt_deg: -45}\n"
          "scatter: {spacing_m: 10, face_size_m: 0.3, left_fraction: 0, mix: {warning: 0.001}}\n"
          "traffic: {vehicles_per_km: 0, truck_fraction: 0, red_fraction: 0}\n"
          "scenery: {building_density: 0, tree_density: 0, lamp_spacing_m: 10,"
          " building_height_m: [3, 3], building_setback_m: [0.5, 0.5]}\n"
          "tunnels: [{edge: E0, start_m: 0, end_m: 0.001}]\n"
          "sensor: {noise_sigma: 0, shot_noise: 0, gain: 0.1, exposure_time_s: 0, vignetting: 0,"
          " auto_exposure_tau_s: 0.001, jpeg_quality: 0}\n");
  const Scenario a = loadScenario(lo);
  EXPECT_DOUBLE_EQ(a.camera.k1, -1.0);
  EXPECT_DOUBLE_EQ(a.signs.at(0).mount_height_m, 0.5);
  EXPECT_DOUBLE_EQ(a.signs.at(0).face_size_m, 0.3);
  EXPECT_DOUBLE_EQ(a.signs.at(0).yaw_deg, -90.0);
  EXPECT_DOUBLE_EQ(a.scatter.spacing_m, 10.0);
  EXPECT_DOUBLE_EQ(a.scenery.lamp_spacing_m, 10.0);
  EXPECT_DOUBLE_EQ(a.scenery.building_min_height_m, 3.0);
  EXPECT_DOUBLE_EQ(a.sensor.gain, 0.1);
  EXPECT_DOUBLE_EQ(a.tunnels.at(0).end_m, 0.001);

  const std::string hi = writeTemp(
      "bounds_hi.yaml",
      head +
          "camera: {k1: 1, k2: 1}\n"
          "lighting: {headlight_intensity: 10, lamp_intensity: 10, retroreflection: 10,"
          " shadows: true}\n"
          "signs:\n  - {class: speed_limit_50, edge: E0, pos_m: 1e6, side: right,"
          " lateral_offset_m: 10, mount_height_m: 6, yaw_deg: 90, face_size_m: 1.5, fade: 1,"
          " tilt_deg: 45}\n"
          "scatter: {left_fraction: 1, face_size_m: 1.5}\n"
          "traffic: {vehicles_per_km: 100, truck_fraction: 1, red_fraction: 1}\n"
          "scenery: {enabled: true, building_density: 1, tree_density: 1, lamp_spacing_m: 200,"
          " building_height_m: [80, 80], building_setback_m: [30, 30]}\n"
          "sensor: {noise_sigma: 50, shot_noise: 10, gain: 16, exposure_time_s: 0.1,"
          " vignetting: 1, auto_exposure: true, auto_exposure_tau_s: 10, jpeg_quality: 100}\n");
  const Scenario b = loadScenario(hi);
  EXPECT_DOUBLE_EQ(b.camera.k2, 1.0);
  EXPECT_DOUBLE_EQ(b.lighting.retroreflection, 10.0);
  EXPECT_DOUBLE_EQ(b.signs.at(0).lateral_offset_m, 10.0);
  EXPECT_DOUBLE_EQ(b.signs.at(0).tilt_deg, 45.0);
  EXPECT_DOUBLE_EQ(b.signs.at(0).fade, 1.0);
  EXPECT_DOUBLE_EQ(b.traffic.vehicles_per_km, 100.0);
  EXPECT_DOUBLE_EQ(b.scenery.building_max_height_m, 80.0);
  EXPECT_DOUBLE_EQ(b.scenery.building_max_setback_m, 30.0);
  EXPECT_DOUBLE_EQ(b.sensor.exposure_time_s, 0.1);
  EXPECT_EQ(b.sensor.jpeg_quality, 100);
}

// ---------------------------------------------------------------------------------------------
// Errors

TEST(ScenarioErrorTest, WhatReadsFileLineColumnFieldMessage) {
  const ScenarioError e("a/b.yaml", 3, 14, "ego.route", "expected a list of edge ids");
  EXPECT_STREQ(e.what(), "a/b.yaml:3:14: ego.route: expected a list of edge ids");
  EXPECT_EQ(e.file(), "a/b.yaml");
  EXPECT_EQ(e.line(), 3);
  EXPECT_EQ(e.column(), 14);
  EXPECT_EQ(e.field(), "ego.route");
}

TEST(ScenarioErrorTest, FullMessageOfAnUnknownKey) {
  const std::string path = bad("unknown_key_top");
  const ScenarioError e = loadError(path);
  EXPECT_EQ(std::string(e.what()),
            path +
                ":4:1: colour: unknown key 'colour'; expected one of: name, seed, duration_s, "
                "network, ego, camera, lighting, markings, signs, scatter, traffic, scenery, "
                "tunnels, sensor, sumo, expect, methods");
  EXPECT_EQ(e.file(), path);
}

TEST(ScenarioErrorTest, MissingScenarioFileIsAtLineZero) {
  const std::string path = kData + "/bad/does_not_exist.yaml";
  const ScenarioError e = loadError(path);
  EXPECT_EQ(e.line(), 0);
  EXPECT_EQ(e.column(), 0);
  EXPECT_EQ(e.field(), "(file)");
  EXPECT_EQ(std::string(e.what()), path + ":0:0: (file): file not found: " + path);
}

TEST(ScenarioErrorTest, DirectoryAsScenarioIsAtLineZero) {
  const ScenarioError e = loadError(kData + "/bad");
  EXPECT_EQ(e.line(), 0);
  EXPECT_EQ(e.column(), 0);
  EXPECT_EQ(e.field(), "(file)");
  EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos);
}

/// One bad file and where its error must be reported.
struct BadCase {
  std::string file;  ///< stem under tests/sim/data/scenarios/bad/
  int line;          ///< 1-based
  int column;        ///< 1-based
  std::string field;
  std::string message;  ///< must occur in what(); "@DATA@" stands for the data folder
};

std::ostream& operator<<(std::ostream& os, const BadCase& c) {
  return os << c.file;
}

class BadScenario : public testing::TestWithParam<BadCase> {};

TEST_P(BadScenario, IsRejectedAtTheOffendingNode) {
  const BadCase& c = GetParam();
  const std::string path = bad(c.file);
  ASSERT_TRUE(fs::is_regular_file(path)) << path;
  const ScenarioError e = loadError(path);
  std::string message = c.message;
  if (const auto at = message.find("@DATA@"); at != std::string::npos) {
    message.replace(at, 6, kData);
  }
  EXPECT_EQ(e.file(), path);
  EXPECT_EQ(e.line(), c.line) << e.what();
  EXPECT_EQ(e.column(), c.column) << e.what();
  EXPECT_EQ(e.field(), c.field) << e.what();
  const std::string what = e.what();
  EXPECT_NE(what.find(message), std::string::npos) << what << "\n  lacks: " << message;
  const std::string prefix =
      path + ":" + std::to_string(c.line) + ":" + std::to_string(c.column) + ": " + c.field + ": ";
  EXPECT_EQ(what.rfind(prefix, 0), 0u) << what;
}

const std::vector<BadCase> kBadCases = {
    // Unknown keys: reported at the key.
    {"unknown_key_top", 4, 1, "colour", "unknown key 'colour'; expected one of: name, seed"},
    {"unknown_key_nested", 9, 3, "ego.depart_speed",
     "unknown key 'depart_speed'; expected one of: route, depart_speed_mps, max_speed_mps, "
     "depart_pos_m, depart_lane"},
    {"unknown_key_lighting", 11, 3, "lighting.sun_colour",
     "unknown key 'sun_colour'; expected one of: preset, sun_elevation_deg"},
    {"duplicate_key", 4, 1, "seed", "duplicate key 'seed' (first given at line 2)"},
    {"netgenerate_bad_option", 7, 31, "network.netgenerate.options.Grid_Length",
     "expected an option name matching [a-z0-9.-]+"},
    // Wrong types: reported at the value.
    {"wrong_type_number", 3, 13, "duration_s", "expected a number in (0, 3600]"},
    {"wrong_type_quoted_number", 3, 13, "duration_s", "expected a number"},
    {"wrong_type_integer", 2, 7, "seed", "expected an integer in [0, 4294967295]"},
    {"wrong_type_route", 8, 10, "ego.route", "expected a list of edge ids"},
    {"wrong_type_route_item", 8, 15, "ego.route[1]", "expected an edge id"},
    {"wrong_type_bool", 9, 27, "markings.centre_dashed", "expected a boolean"},
    {"wrong_type_scalar_for_map", 7, 6, "ego", "expected a map with keys: route, "},
    // An empty value has no position of its own: reported at its key.
    {"wrong_type_empty_value", 7, 1, "ego", "expected a map with keys: route, "},
    {"bad_name", 1, 7, "name", "expected a name of letters, digits, '_' and '-'"},
    // Missing required keys: reported at the parent map.
    {"missing_required_top", 1, 1, "seed", "missing required key 'seed'"},
    {"missing_required_nested", 8, 3, "ego.route", "missing required key 'route'"},
    {"missing_required_edges", 5, 3, "network.edges", "missing required key 'edges'"},
    // Out of range.
    {"out_of_range_hfov", 10, 13, "camera.hfov_deg", "expected a number in [20, 120]"},
    {"out_of_range_depart_speed", 9, 21, "ego.depart_speed_mps",
     "expected a number <= max_speed_mps (15)"},
    {"out_of_range_seed", 2, 7, "seed", "expected an integer in [0, 4294967295]"},
    {"out_of_range_nan", 3, 13, "duration_s", "expected a number in (0, 3600]"},
    {"out_of_range_step", 10, 18, "sumo.step_length_s", "expected a number in [0.001, 1]"},
    {"wrong_resolution", 10, 15, "camera.resolution", "expected [512, 288]"},
    // Files and presets.
    {"missing_file", 5, 10, "network.nodes", "file not found: @DATA@/networks/nope.nod.xml"},
    {"bad_preset_lighting", 9, 11, "lighting",
     "unknown lighting preset 'midnight'; expected one of: day, sunny, overcast, dusk, night, "
     "fog, rain"},
    {"bad_preset_markings", 10, 11, "markings.preset",
     "unknown markings preset 'zebra'; expected one of: standard, yellow_centre, dashed_centre"},
    {"netgenerate_bad_type", 5, 23, "network.netgenerate.type",
     "unknown netgenerate type 'hexagon'; expected one of: grid, spider, rand"},
    // Network forms.
    {"two_network_forms", 7, 3, "network.net",
     "only one network form is allowed, but 'nodes' is given too"},
    {"no_network_form", 4, 10, "network",
     "expected exactly one of: nodes + edges, net, netgenerate, osm, opendrive"},
    {"osm_missing_file", 5, 8, "network.osm", "file not found: @DATA@/networks/nope.osm"},
    {"osm_and_net", 6, 3, "network.net",
     "only one network form is allowed, but 'osm' is given too"},
    {"opendrive_missing_file", 5, 14, "network.opendrive",
     "file not found: @DATA@/networks/nope.xodr"},
    // Documents.
    {"syntax_error", 7, 11, "(syntax)", "illegal map value"},
    {"empty", 1, 1, "(root)", "empty scenario; expected a map with keys: name, seed"},
    {"comments_only", 1, 1, "(root)", "empty scenario"},
    {"top_level_list", 1, 1, "(root)", "expected a map with keys: name, seed"},
    {"two_documents", 10, 1, "(root)", "expected a single YAML document"},
    // Expectations.
    {"expect_unknown_key", 10, 22, "expect.lanes.mht.recall.minimum",
     "unknown key 'minimum'; expected one of: min, max"},
    {"expect_bad_path", 10, 3, "expect.lanes..recall", "expected a metrics.json path"},
    {"expect_min_above_max", 10, 21, "expect.lanes.mht.recall", "expected min <= max"},
    {"expect_wrong_type", 10, 27, "expect.lanes.mht.recall.min", "expected a number"},
    // Camera distortion and the new lighting fields.
    {"out_of_range_k1", 10, 7, "camera.k1", "expected a number in [-1, 1]"},
    {"wrong_type_shadows", 11, 12, "lighting.shadows", "expected a boolean (true or false)"},
    {"out_of_range_lamp_intensity", 9, 43, "lighting.lamp_intensity",
     "expected a number in [0, 10]"},
    // Signs: errors carry the item index.
    {"sign_unknown_class", 11, 12, "signs[1].class",
     "unknown sign class 'stopp'; expected a catalog key such as: "},
    {"sign_missing_edge", 10, 5, "signs[0].edge", "missing required key 'edge'"},
    {"sign_bad_side", 10, 46, "signs[0].side",
     "unknown side 'middle'; expected one of: right, left"},
    {"sign_out_of_range_face", 13, 18, "signs[0].face_size_m", "expected a number in [0.3, 1.5]"},
    {"sign_out_of_range_yaw", 11, 49, "signs[1].yaw_deg", "expected a number in [-90, 90]"},
    {"signs_not_a_list", 9, 8, "signs", "expected a list of sign placements (maps)"},
    {"sign_item_scalar", 9, 9, "signs[0]", "expected a map with keys: class, edge, pos_m, side"},
    // Scatter.
    {"scatter_spacing", 10, 14, "scatter.spacing_m", "expected a number >= 10"},
    {"scatter_unknown_family", 10, 21, "scatter.mix.warnings",
     "unknown sign family or class 'warnings'; expected a family (warning, prohibition, "
     "regulatory, informational) or a catalog key such as: "},
    {"scatter_zero_weights", 12, 5, "scatter.mix", "expected at least one weight > 0"},
    {"scatter_negative_weight", 9, 29, "scatter.mix.regulatory", "expected a number >= 0"},
    {"scatter_unknown_key", 9, 11, "scatter.density",
     "unknown key 'density'; expected one of: enabled, spacing_m, mix, face_size_m, "
     "left_fraction"},
    // Traffic, scenery, tunnels, sensor.
    {"traffic_out_of_range", 11, 17, "traffic.red_fraction", "expected a number in [0, 1]"},
    {"scenery_bad_colour", 10, 39, "scenery.building_colours[1]",
     "expected [r, g, b] with each in [0, 1] (linear)"},
    {"scenery_lamp_spacing", 9, 42, "scenery.lamp_spacing_m", "expected a number in [10, 200]"},
    {"scenery_bad_interval", 10, 22, "scenery.building_height_m",
     "expected [min, max] with 3 <= min <= max <= 80"},
    {"tunnel_end_before_start", 12, 12, "tunnels[0].end_m", "expected a number > start_m (200)"},
    {"tunnel_unknown_key", 10, 29, "tunnels[0].length_m",
     "unknown key 'length_m'; expected one of: edge, start_m, end_m"},
    {"sensor_jpeg_quality", 10, 17, "sensor.jpeg_quality", "expected an integer in [0, 100]"},
    {"sensor_tau_zero", 9, 52, "sensor.auto_exposure_tau_s", "expected a number in (0, 10]"},
    {"sensor_gain", 10, 9, "sensor.gain", "expected a number in [0.1, 16]"},
    // Ego manoeuvres: errors carry the item index.
    {"maneuver_bad_side", 12, 30, "ego.maneuvers[2].change_lane", "expected left or right"},
    {"maneuver_two_actions", 10, 36, "ego.maneuvers[0].speed_mps",
     "expected exactly one action of: change_lane, speed_mps, drift_m, but 'change_lane' is "
     "given too"},
    {"maneuver_no_action", 10, 7, "ego.maneuvers[0]",
     "expected exactly one action of: change_lane, speed_mps, drift_m"},
    {"maneuver_unknown_key", 10, 31, "ego.maneuvers[0].duratoin_s",
     "unknown key 'duratoin_s'; expected one of: at_s, change_lane, speed_mps, drift_m, "
     "duration_s, accel_duration_s"},
    {"maneuver_option_of_other_action", 10, 31, "ego.maneuvers[0].duration_s",
     "only allowed with change_lane, drift_m"},
    {"maneuver_speed_above_max", 11, 28, "ego.maneuvers[0].speed_mps",
     "expected a number in [0, 13.89]"},
    {"maneuver_right_of_lane_0", 12, 30, "ego.maneuvers[1].change_lane",
     "no lane to the right: the ego would be in lane -1 (0 is the rightmost lane)"},
    {"maneuver_time_order", 11, 14, "ego.maneuvers[1].at_s",
     "expected a number >= the previous manoeuvre's at_s (4): list them in time order"},
    {"maneuver_missing_at", 10, 7, "ego.maneuvers[0].at_s", "missing required key 'at_s'"},
    {"maneuvers_not_a_list", 9, 14, "ego.maneuvers", "expected a list of manoeuvres (maps)"},
    {"maneuver_drift_range", 10, 26, "ego.maneuvers[0].drift_m", "expected a number in [-1, 1]"},
    {"maneuver_zero_duration", 12, 19, "ego.maneuvers[0].duration_s",
     "expected a number in (0, 30]"},
    // `methods`: a non-empty list of distinct names of [a-z0-9_]+ (known or not is the
    // harness' check).
    {"methods_not_a_list", 9, 10, "methods",
     "expected a non-empty list of method names ([a-z0-9_]+)"},
    {"methods_empty", 9, 10, "methods", "expected a non-empty list of method names ([a-z0-9_]+)"},
    {"methods_no_value", 9, 1, "methods", "expected a non-empty list of method names ([a-z0-9_]+)"},
    {"methods_item_not_a_string", 9, 16, "methods[1]", "expected a method name ([a-z0-9_]+)"},
    {"methods_bad_name", 9, 16, "methods[1]", "expected a method name ([a-z0-9_]+)"},
    {"methods_duplicate", 12, 5, "methods[2]", "duplicate method 'mht'"},
};

INSTANTIATE_TEST_SUITE_P(Files, BadScenario, testing::ValuesIn(kBadCases),
                         [](const testing::TestParamInfo<BadCase>& info) {
                           return info.param.file;
                         });

TEST(BadScenarioFiles, EveryFileHasACase) {
  std::vector<std::string> stems;
  for (const auto& entry : fs::directory_iterator(kData + "/bad")) {
    if (entry.path().extension() == ".yaml") stems.push_back(entry.path().stem().string());
  }
  std::sort(stems.begin(), stems.end());
  std::vector<std::string> cases;
  for (const BadCase& c : kBadCases) cases.push_back(c.file);
  std::sort(cases.begin(), cases.end());
  EXPECT_EQ(stems, cases);
}

TEST(LoadScenario, EmptyRouteIsRejected) {
  const std::string path =
      writeTemp("empty_route.yaml", "name: r\nseed: 1\nduration_s: 5\nnetwork: {net: " + kData +
                                        "/networks/tiny.net.xml}\nego: {route: []}\n");
  const ScenarioError e = loadError(path);
  EXPECT_EQ(e.line(), 5);
  EXPECT_EQ(e.column(), 14);
  EXPECT_EQ(e.field(), "ego.route");
  EXPECT_NE(std::string(e.what()).find("expected a non-empty list of edge ids"), std::string::npos);
}

// Any value in place of any value of a good file, and assorted malformed documents, must give a
// ScenarioError or a scenario, never another exception or a crash.
TEST(LoadScenario, NeverThrowsAnythingButScenarioError) {
  const std::vector<std::string> values = {"",
                                           "~",
                                           "[]",
                                           "{}",
                                           "[[[]]]",
                                           "{a: {b: {c: d}}}",
                                           "\"\"",
                                           "\"x y\"",
                                           "-1",
                                           "0",
                                           "1e308",
                                           "-.inf",
                                           ".nan",
                                           "true",
                                           "0x10",
                                           "[1, 2]",
                                           "[512, 288, 1]",
                                           "*nope",
                                           "&a [*a]",
                                           "!!binary aGk=",
                                           "{? [a]: b}",
                                           "[E0, ~]",
                                           "99999999999999999999999"};
  const std::string base = readText(good("full_net"));
  std::vector<std::string> lines;
  {
    std::istringstream in(base);
    for (std::string l; std::getline(in, l);) lines.push_back(l);
  }
  int variants = 0;
  int rejected = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::size_t colon = lines[i].find(": ");
    if (colon == std::string::npos || lines[i][0] == '#') continue;
    for (const std::string& v : values) {
      std::string text;
      for (std::size_t j = 0; j < lines.size(); ++j) {
        text += (j == i ? lines[j].substr(0, colon + 2) + v : lines[j]) + "\n";
      }
      // The variant lives in the temp dir: make its network path absolute.
      const std::string rel = "../networks/";
      if (const auto at = text.find(rel); at != std::string::npos) {
        text.replace(at, rel.size(), kData + "/networks/");
      }
      const std::string path = writeTemp("variant.yaml", text);
      ++variants;
      try {
        loadScenario(path);
      } catch (const ScenarioError& e) {
        ++rejected;
        EXPECT_GE(e.line(), 1) << e.what();
        EXPECT_GE(e.column(), 1) << e.what();
      } catch (const std::exception& e) {
        ADD_FAILURE() << "line " << i + 1 << " = '" << v << "': " << typeid(e).name() << ": "
                      << e.what();
      }
    }
  }
  EXPECT_GT(variants, 400);
  EXPECT_GT(rejected, variants / 2);  // most substitutions are invalid

  const std::vector<std::string> documents = {"[",
                                              "{",
                                              "]",
                                              "a",
                                              ":",
                                              "- - -",
                                              "name: [",
                                              "\t- x",
                                              "? [a]\n: b",
                                              "%YAML 9.9\n---\na: 1",
                                              "&a a: *a",
                                              "name: x\n  seed: 1",
                                              std::string("na\0me: x", 8),
                                              "\xff\xfe\x00",
                                              "---\n...\n---\n"};
  for (const std::string& d : documents) {
    const std::string path = writeTemp("document.yaml", d);
    try {
      loadScenario(path);
      ADD_FAILURE() << "accepted: " << d;
    } catch (const ScenarioError&) {
    } catch (const std::exception& e) {
      ADD_FAILURE() << "'" << d << "': " << e.what();
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Presets

TEST(LightingPreset, NamesAndPresetField) {
  EXPECT_EQ(lightingPresetNames(),
            (std::vector<std::string>{"day", "sunny", "overcast", "dusk", "night", "fog", "rain"}));
  for (const std::string& n : lightingPresetNames()) EXPECT_EQ(lightingPreset(n).preset, n);
}

TEST(LightingPreset, DayIsTheHeaderDefault) {
  const Lighting day = lightingPreset("day");
  const Lighting def;
  EXPECT_DOUBLE_EQ(day.sun_elevation_deg, def.sun_elevation_deg);
  EXPECT_DOUBLE_EQ(day.sun_intensity, def.sun_intensity);
  EXPECT_DOUBLE_EQ(day.ambient, def.ambient);
  EXPECT_DOUBLE_EQ(day.exposure, def.exposure);
  EXPECT_GE(day.sun_elevation_deg, 40.0);  // sun high
  EXPECT_TRUE(sameRgb(day.sky_zenith, def.sky_zenith));
}

float saturation(const Rgb& c) {
  return *std::max_element(c.begin(), c.end()) - *std::min_element(c.begin(), c.end());
}

TEST(LightingPreset, OvercastIsDiffuseAndGrey) {
  const Lighting day = lightingPreset("day");
  const Lighting oc = lightingPreset("overcast");
  EXPECT_LT(oc.sun_intensity, 0.5 * day.sun_intensity);
  EXPECT_GT(oc.ambient, day.ambient);
  EXPECT_LT(saturation(oc.sky_zenith), 0.5f * saturation(day.sky_zenith));
  EXPECT_LT(saturation(oc.sky_horizon), saturation(day.sky_horizon));
}

TEST(LightingPreset, DuskIsLowWarmAndDim) {
  const Lighting day = lightingPreset("day");
  const Lighting dusk = lightingPreset("dusk");
  EXPECT_NEAR(dusk.sun_elevation_deg, 8.0, 2.0);
  EXPECT_GT(dusk.sun_colour[0], dusk.sun_colour[2] + 0.4f);  // warm: red well above blue
  EXPECT_LT(dusk.exposure, day.exposure);
  EXPECT_LT(dusk.ambient, day.ambient);
  EXPECT_LT(dusk.sun_intensity, day.sun_intensity);
}

TEST(LightingPreset, DayAndSunnyCastShadowsOvercastDoesNot) {
  EXPECT_TRUE(lightingPreset("day").shadows);
  const Lighting sunny = lightingPreset("sunny");
  EXPECT_TRUE(sunny.shadows);
  EXPECT_NEAR(sunny.sun_elevation_deg, 60.0, 5.0);
  EXPECT_GE(sunny.sun_intensity, lightingPreset("day").sun_intensity);
  EXPECT_FALSE(lightingPreset("overcast").shadows);
  EXPECT_TRUE(lightingPreset("dusk").shadows);  // long ones: the sun is low
  // Daylight needs no lamps or beams.
  for (const char* n : {"day", "sunny", "overcast"}) {
    EXPECT_DOUBLE_EQ(lightingPreset(n).headlight_intensity, 0.0) << n;
    EXPECT_DOUBLE_EQ(lightingPreset(n).lamp_intensity, 0.0) << n;
  }
}

TEST(LightingPreset, NightIsLitByLampsAndBeams) {
  const Lighting day = lightingPreset("day");
  const Lighting night = lightingPreset("night");
  EXPECT_LT(night.sun_elevation_deg, 0.0);
  EXPECT_DOUBLE_EQ(night.sun_intensity, 0.0);
  EXPECT_NEAR(night.ambient, 0.03, 0.02);
  EXPECT_FALSE(night.shadows);
  EXPECT_DOUBLE_EQ(night.headlight_intensity, 1.0);
  EXPECT_DOUBLE_EQ(night.lamp_intensity, 1.0);
  EXPECT_DOUBLE_EQ(night.retroreflection, 1.0);
  EXPECT_GT(night.exposure, day.exposure);
  for (int k = 0; k < 3; ++k) {
    EXPECT_LT(night.sky_zenith[k], 0.1f * day.sky_zenith[k]);
    EXPECT_LT(night.sky_horizon[k], 0.1f * day.sky_horizon[k]);
  }
}

TEST(LightingPreset, FogIsOvercastWithFog) {
  const Lighting fog = lightingPreset("fog");
  const Lighting oc = lightingPreset("overcast");
  EXPECT_GE(fog.fog_density, 0.02);
  EXPECT_LE(fog.fog_density, 0.03);
  EXPECT_FALSE(fog.shadows);
  EXPECT_LT(fog.sun_intensity, 0.5 * lightingPreset("day").sun_intensity);
  EXPECT_NEAR(fog.ambient, oc.ambient, 0.2);
  EXPECT_LT(saturation(fog.sky_zenith), 0.1f);
  EXPECT_DOUBLE_EQ(oc.fog_density, 0.0);
}

TEST(LightingPreset, RainIsDimAndWet) {
  const Lighting day = lightingPreset("day");
  const Lighting rain = lightingPreset("rain");
  EXPECT_DOUBLE_EQ(rain.rain, 1.0);
  EXPECT_LT(rain.sun_intensity, 0.5 * day.sun_intensity);
  EXPECT_LE(rain.exposure, day.exposure);
  EXPECT_FALSE(rain.shadows);
  EXPECT_LT(saturation(rain.sky_zenith), saturation(day.sky_zenith));
  for (const std::string& n : lightingPresetNames()) {
    if (n != "rain") {
      EXPECT_DOUBLE_EQ(lightingPreset(n).rain, 0.0) << n;
    }
  }
}

TEST(LightingPreset, UnknownNameListsTheValidOnes) {
  try {
    lightingPreset("midnight");
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'midnight'"), std::string::npos) << what;
    for (const std::string& n : lightingPresetNames()) {
      EXPECT_NE(what.find(n), std::string::npos) << what;
    }
  }
}

TEST(MarkingPreset, NamesAndPresetField) {
  EXPECT_EQ(markingPresetNames(),
            (std::vector<std::string>{"standard", "yellow_centre", "dashed_centre"}));
  for (const std::string& n : markingPresetNames()) EXPECT_EQ(markingPreset(n).preset, n);
}

TEST(MarkingPreset, StandardIsTheHeaderDefault) {
  const MarkingStyle s = markingPreset("standard");
  const MarkingStyle def;
  EXPECT_DOUBLE_EQ(s.line_width_m, def.line_width_m);
  EXPECT_DOUBLE_EQ(s.dash_length_m, def.dash_length_m);
  EXPECT_DOUBLE_EQ(s.gap_length_m, def.gap_length_m);
  EXPECT_TRUE(sameRgb(s.colour, def.colour));
  EXPECT_TRUE(sameRgb(s.centre_colour, def.centre_colour));
  EXPECT_FALSE(s.centre_dashed);
}

TEST(MarkingPreset, YellowCentreChangesOnlyTheCentreColour) {
  const MarkingStyle s = markingPreset("yellow_centre");
  const MarkingStyle def;
  EXPECT_NEAR(s.centre_colour[0], 0.85f, 1e-6f);
  EXPECT_NEAR(s.centre_colour[1], 0.65f, 1e-6f);
  EXPECT_NEAR(s.centre_colour[2], 0.10f, 1e-6f);
  EXPECT_TRUE(sameRgb(s.colour, def.colour));
  EXPECT_FALSE(s.centre_dashed);
}

TEST(MarkingPreset, DashedCentreDashesOnlyTheCentre) {
  const MarkingStyle s = markingPreset("dashed_centre");
  const MarkingStyle def;
  EXPECT_TRUE(s.centre_dashed);
  EXPECT_TRUE(sameRgb(s.centre_colour, def.centre_colour));
  EXPECT_DOUBLE_EQ(s.dash_length_m, def.dash_length_m);
}

TEST(MarkingPreset, UnknownNameListsTheValidOnes) {
  try {
    markingPreset("zebra");
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'zebra'"), std::string::npos) << what;
    for (const std::string& n : markingPresetNames()) {
      EXPECT_NE(what.find(n), std::string::npos) << what;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Wear, sensor colour and shoulder keys

/// Head of a small scenario: five lines, so a snippet starts on line 6.
std::string wearHead() {
  return "name: w\nseed: 3\nduration_s: 5\nnetwork: {net: " + kData +
         "/networks/tiny.net.xml}\nego: {route: [E0]}\n";
}

TEST(LoadScenario, WearKeysAreReadWithTheirValues) {
  const std::string path = writeTemp(
      "wear_all.yaml",
      wearHead() +
          "signs:\n  - {class: stop, edge: E0, pos_m: 5, hue_shift_deg: -12.5, rim_dark: 0.6,"
          " grime: 0.3, stickers: 2, bend_deg: 20, retro: 2.5, fade: 0.4}\n"
          "scatter: {face_size_m: [0.6, 0.9], lateral_offset_m: 2, mount_height_m: [1.5, 3],"
          " yaw_deg: [-10, 10], tilt_deg: [-3, 3], fade: [0, 0.5], hue_shift_deg: [-20, 30],"
          " rim_dark: [0.1, 1], grime: 0.2, bend_deg: [0, 15], retro: [0.5, 2], stickers: [0, 3]}\n"
          "markings: {preset: yellow_centre, wear: 0.4, fade: 0.3, missing: 0.2,"
          " patches_per_km: 12, road_albedo: [0.2, 0.21, 0.22], colour: [0.7, 0.7, 0.6],"
          " double_centre: true, double_gap_m: 0.2}\n"
          "sensor: {colour_cast: [1.1, 1, 0.8], saturation: 0.7, gamma: 1.4, black_level: 12}\n"
          "scenery: {shoulder_m: 1.5}\n");
  const Scenario sc = loadScenario(path);
  const SignPlacement& p = sc.signs.at(0);
  EXPECT_DOUBLE_EQ(p.hue_shift_deg, -12.5);
  EXPECT_DOUBLE_EQ(p.rim_dark, 0.6);
  EXPECT_DOUBLE_EQ(p.grime, 0.3);
  EXPECT_EQ(p.stickers, 2);
  EXPECT_DOUBLE_EQ(p.bend_deg, 20.0);
  EXPECT_DOUBLE_EQ(p.retro, 2.5);
  EXPECT_DOUBLE_EQ(p.fade, 0.4);
  const SignScatter& s = sc.scatter;
  EXPECT_DOUBLE_EQ(s.face_size_m.min, 0.6);
  EXPECT_DOUBLE_EQ(s.face_size_m.max, 0.9);
  EXPECT_DOUBLE_EQ(s.lateral_offset_m.min, 2.0);  // a number: fixed
  EXPECT_DOUBLE_EQ(s.lateral_offset_m.max, 2.0);
  EXPECT_DOUBLE_EQ(s.mount_height_m.max, 3.0);
  EXPECT_DOUBLE_EQ(s.yaw_deg.min, -10.0);
  EXPECT_DOUBLE_EQ(s.tilt_deg.max, 3.0);
  EXPECT_DOUBLE_EQ(s.fade.max, 0.5);
  EXPECT_DOUBLE_EQ(s.hue_shift_deg.min, -20.0);
  EXPECT_DOUBLE_EQ(s.rim_dark.min, 0.1);
  EXPECT_DOUBLE_EQ(s.grime.min, 0.2);
  EXPECT_DOUBLE_EQ(s.grime.max, 0.2);
  EXPECT_DOUBLE_EQ(s.bend_deg.max, 15.0);
  EXPECT_DOUBLE_EQ(s.retro.min, 0.5);
  EXPECT_EQ(s.stickers.min, 0);
  EXPECT_EQ(s.stickers.max, 3);
  const MarkingStyle& m = sc.markings;
  EXPECT_DOUBLE_EQ(m.wear, 0.4);
  EXPECT_DOUBLE_EQ(m.fade, 0.3);
  EXPECT_DOUBLE_EQ(m.missing, 0.2);
  EXPECT_DOUBLE_EQ(m.patches_per_km, 12.0);
  ASSERT_TRUE(m.road_albedo.has_value());
  EXPECT_TRUE(sameRgb(*m.road_albedo, Rgb{0.2f, 0.21f, 0.22f}));
  EXPECT_TRUE(sameRgb(m.colour, Rgb{0.7f, 0.7f, 0.6f}));
  // The preset's centre colour stays unless centre_colour is given.
  EXPECT_TRUE(sameRgb(m.centre_colour, markingPreset("yellow_centre").centre_colour));
  EXPECT_TRUE(m.double_centre);
  EXPECT_DOUBLE_EQ(m.double_gap_m, 0.2);
  EXPECT_DOUBLE_EQ(sc.sensor.colour_cast[0], 1.1);
  EXPECT_DOUBLE_EQ(sc.sensor.colour_cast[2], 0.8);
  EXPECT_DOUBLE_EQ(sc.sensor.saturation, 0.7);
  EXPECT_DOUBLE_EQ(sc.sensor.gamma, 1.4);
  EXPECT_DOUBLE_EQ(sc.sensor.black_level, 12.0);
  EXPECT_DOUBLE_EQ(sc.scenery.shoulder_m, 1.5);
}

TEST(LoadScenario, WearKeysDefaultToTodaysLook) {
  const Scenario sc = loadScenario(writeTemp(
      "wear_none.yaml", wearHead() + "signs: [{class: stop, edge: E0, pos_m: 5}]\nscatter: {}\n"
                                     "markings: {preset: standard}\nsensor: {}\n"));
  const SignPlacement& p = sc.signs.at(0);
  EXPECT_EQ(p.hue_shift_deg, 0.0);
  EXPECT_EQ(p.rim_dark, 0.0);
  EXPECT_EQ(p.grime, 0.0);
  EXPECT_EQ(p.stickers, 0);
  EXPECT_EQ(p.bend_deg, 0.0);
  EXPECT_EQ(p.retro, 1.0);
  const SignScatter& s = sc.scatter;
  const auto range = [](const UniformRange& r) { return std::make_pair(r.min, r.max); };
  EXPECT_EQ(range(s.face_size_m), std::make_pair(0.7, 0.7));
  EXPECT_EQ(range(s.lateral_offset_m), std::make_pair(0.5, 1.5));
  EXPECT_EQ(range(s.mount_height_m), std::make_pair(2.0, 2.6));
  EXPECT_EQ(range(s.yaw_deg), std::make_pair(-5.0, 5.0));
  for (const UniformRange* r :
       {&s.tilt_deg, &s.fade, &s.hue_shift_deg, &s.rim_dark, &s.grime, &s.bend_deg}) {
    EXPECT_EQ(range(*r), std::make_pair(0.0, 0.0));
  }
  EXPECT_EQ(range(s.retro), std::make_pair(1.0, 1.0));
  EXPECT_EQ(s.stickers.min, 0);
  EXPECT_EQ(s.stickers.max, 0);
  const MarkingStyle& m = sc.markings;
  EXPECT_EQ(m.wear, 0.0);
  EXPECT_EQ(m.fade, 0.0);
  EXPECT_EQ(m.missing, 0.0);
  EXPECT_EQ(m.patches_per_km, 0.0);
  EXPECT_FALSE(m.road_albedo.has_value());
  EXPECT_FALSE(m.double_centre);
  EXPECT_EQ(sc.sensor.colour_cast, (std::array<double, 3>{1.0, 1.0, 1.0}));
  EXPECT_EQ(sc.sensor.saturation, 1.0);
  EXPECT_EQ(sc.sensor.gamma, 1.0);
  EXPECT_EQ(sc.sensor.black_level, 0.0);
  EXPECT_EQ(sc.scenery.shoulder_m, 0.0);
}

TEST(LoadScenario, WearKeyBoundariesAreAccepted) {
  const Scenario lo = loadScenario(writeTemp(
      "wear_lo.yaml",
      wearHead() +
          "signs: [{class: stop, edge: E0, pos_m: 5, hue_shift_deg: -40, rim_dark: 0, grime: 0,"
          " stickers: 0, bend_deg: 0, retro: 0}]\n"
          "scatter: {stickers: 4, retro: [0, 3], hue_shift_deg: [-40, 40]}\n"
          "markings: {road_albedo: 0, double_gap_m: 0.05, patches_per_km: 0}\n"
          "sensor: {colour_cast: [0.5, 0.5, 0.5], saturation: 0, gamma: 0.3, black_level: 0}\n"
          "scenery: {shoulder_m: 0}\n"));
  EXPECT_EQ(lo.signs.at(0).hue_shift_deg, -40.0);
  EXPECT_EQ(lo.signs.at(0).retro, 0.0);
  EXPECT_EQ(lo.scatter.stickers.min, 4);
  EXPECT_EQ(lo.scatter.retro.max, 3.0);
  EXPECT_TRUE(sameRgb(*lo.markings.road_albedo, Rgb{0.0f, 0.0f, 0.0f}));
  EXPECT_EQ(lo.markings.double_gap_m, 0.05);
  EXPECT_EQ(lo.sensor.gamma, 0.3);
  const Scenario hi = loadScenario(writeTemp(
      "wear_hi.yaml",
      wearHead() +
          "signs: [{class: stop, edge: E0, pos_m: 5, hue_shift_deg: 40, rim_dark: 1, grime: 1,"
          " stickers: 4, bend_deg: 30, retro: 3}]\n"
          "markings: {wear: 1, fade: 1, missing: 1, patches_per_km: 50, road_albedo: 1,"
          " double_gap_m: 0.5, centre_colour: [1, 1, 1]}\n"
          "sensor: {colour_cast: [2, 2, 2], saturation: 2, gamma: 3, black_level: 40}\n"
          "scenery: {shoulder_m: 4}\n"));
  EXPECT_EQ(hi.signs.at(0).bend_deg, 30.0);
  EXPECT_EQ(hi.signs.at(0).stickers, 4);
  EXPECT_EQ(hi.markings.missing, 1.0);
  EXPECT_TRUE(sameRgb(*hi.markings.road_albedo, Rgb{1.0f, 1.0f, 1.0f}));
  EXPECT_EQ(hi.sensor.black_level, 40.0);
  EXPECT_EQ(hi.scenery.shoulder_m, 4.0);
}

/// A snippet (from line 6 of a file) that must be rejected at line:column, field, message.
struct WearBadCase {
  std::string name;
  std::string snippet;
  int line;
  int column;
  std::string field;
  std::string message;
};

std::ostream& operator<<(std::ostream& os, const WearBadCase& c) {
  return os << c.name;
}

class WearKeyError : public testing::TestWithParam<WearBadCase> {};

TEST_P(WearKeyError, IsReportedAtTheValue) {
  const WearBadCase& c = GetParam();
  const std::string path = writeTemp("wear_bad_" + c.name + ".yaml", wearHead() + c.snippet);
  const ScenarioError e = loadError(path);
  const std::string prefix =
      path + ":" + std::to_string(c.line) + ":" + std::to_string(c.column) + ": " + c.field + ": ";
  const std::string what = e.what();
  EXPECT_EQ(what.rfind(prefix, 0), 0u) << what << "\n  expected prefix: " << prefix;
  EXPECT_NE(what.find(c.message), std::string::npos) << what << "\n  lacks: " << c.message;
}

const std::string kSign =
    "signs:\n  - {class: stop, edge: E0, pos_m: 5, ";  // a key after it at column 39
const std::vector<WearBadCase> kWearBadCases = {
    {"hue_high", kSign + "hue_shift_deg: 41}\n", 7, 54, "signs[0].hue_shift_deg",
     "expected a number in [-40, 40]"},
    {"rim_dark_neg", kSign + "rim_dark: -0.1}\n", 7, 49, "signs[0].rim_dark",
     "expected a number in [0, 1]"},
    {"grime_string", kSign + "grime: \"0.5\"}\n", 7, 46, "signs[0].grime",
     "expected a number in [0, 1]"},
    {"stickers_five", kSign + "stickers: 5}\n", 7, 49, "signs[0].stickers",
     "expected an integer in [0, 4]"},
    {"stickers_fraction", kSign + "stickers: 1.5}\n", 7, 49, "signs[0].stickers",
     "expected an integer in [0, 4]"},
    {"bend_high", kSign + "bend_deg: 31}\n", 7, 49, "signs[0].bend_deg",
     "expected a number in [0, 30]"},
    {"retro_high", kSign + "retro: 3.5}\n", 7, 46, "signs[0].retro", "expected a number in [0, 3]"},
    {"sign_unknown_wear_key", kSign + "rust: 1}\n", 7, 39, "signs[0].rust",
     "unknown key 'rust'; expected one of: class, edge"},
    {"scatter_min_above_max", "scatter:\n  rim_dark: [0.8, 0.2]\n", 7, 13, "scatter.rim_dark",
     "expected a number in [0, 1] or [min, max] with both in [0, 1] and min <= max"},
    {"scatter_range_out", "scatter:\n  face_size_m: [0.2, 0.9]\n", 7, 16, "scatter.face_size_m",
     "expected a number in [0.3, 1.5] or [min, max]"},
    {"scatter_three_numbers", "scatter:\n  yaw_deg: [1, 2, 3]\n", 7, 12, "scatter.yaw_deg",
     "or [min, max] with both in [-90, 90]"},
    {"scatter_stickers_range", "scatter:\n  stickers: [1, 5]\n", 7, 13, "scatter.stickers",
     "expected an integer in [0, 4] or [min, max] of integers in [0, 4] with min <= max"},
    {"scatter_stickers_reversed", "scatter:\n  stickers: [3, 1]\n", 7, 13, "scatter.stickers",
     "with min <= max"},
    {"scatter_retro_map", "scatter:\n  retro: {min: 1}\n", 7, 10, "scatter.retro",
     "expected a number in [0, 3] or [min, max]"},
    {"markings_wear", "markings:\n  wear: 1.5\n", 7, 9, "markings.wear",
     "expected a number in [0, 1]"},
    {"markings_fade", "markings:\n  fade: -1\n", 7, 9, "markings.fade",
     "expected a number in [0, 1]"},
    {"markings_missing", "markings:\n  missing: 2\n", 7, 12, "markings.missing",
     "expected a number in [0, 1]"},
    {"markings_patches", "markings:\n  patches_per_km: 51\n", 7, 19, "markings.patches_per_km",
     "expected a number in [0, 50]"},
    {"markings_road_albedo", "markings:\n  road_albedo: [0.1, 0.2]\n", 7, 16,
     "markings.road_albedo", "expected [r, g, b] with each in [0, 1]"},
    {"markings_road_albedo_high", "markings:\n  road_albedo: 1.2\n", 7, 16, "markings.road_albedo",
     "expected a number in [0, 1] or [r, g, b] with each in [0, 1]"},
    {"markings_colour", "markings:\n  colour: [1, 1, 1.1]\n", 7, 11, "markings.colour",
     "expected [r, g, b] with each in [0, 1]"},
    {"markings_centre_colour", "markings:\n  centre_colour: white\n", 7, 18,
     "markings.centre_colour", "expected [r, g, b] with each in [0, 1]"},
    {"markings_double", "markings:\n  double_centre: 2\n", 7, 18, "markings.double_centre",
     "expected a boolean"},
    {"markings_gap", "markings:\n  double_gap_m: 0.01\n", 7, 17, "markings.double_gap_m",
     "expected a number in [0.05, 0.5]"},
    {"sensor_cast", "sensor:\n  colour_cast: [1, 2.5, 1]\n", 7, 16, "sensor.colour_cast",
     "expected [r, g, b] with each in [0.5, 2]"},
    {"sensor_saturation", "sensor:\n  saturation: 2.1\n", 7, 15, "sensor.saturation",
     "expected a number in [0, 2]"},
    {"sensor_gamma", "sensor:\n  gamma: 0.2\n", 7, 10, "sensor.gamma",
     "expected a number in [0.3, 3]"},
    {"sensor_black", "sensor:\n  black_level: 41\n", 7, 16, "sensor.black_level",
     "expected a number in [0, 40]"},
    {"scenery_shoulder", "scenery:\n  shoulder_m: 4.5\n", 7, 15, "scenery.shoulder_m",
     "expected a number in [0, 4]"},
};

INSTANTIATE_TEST_SUITE_P(Snippets, WearKeyError, testing::ValuesIn(kWearBadCases),
                         [](const testing::TestParamInfo<WearBadCase>& info) {
                           return info.param.name;
                         });

}  // namespace
}  // namespace ades::sim
