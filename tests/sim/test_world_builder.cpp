// Sign placement and roadside scenery: positions and facings computed by hand on straight
// roads, the scatter's statistics, what scenery must keep clear of, tunnels, errors with their
// scenario positions, timing; and every library scenario's network built and driven in SUMO.
#include "ades/sim/world_builder.hpp"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "ades/sim/network_builder.hpp"
#include "ades/sim/sign_catalog.hpp"
#include "ades/sim/sumo_session.hpp"

namespace ades::sim {
namespace {

namespace fs = std::filesystem;
using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;

constexpr double kPi = 3.14159265358979323846;

/// a - b wrapped into (-pi, pi].
double angleDiff(double a, double b) {
  return std::remainder(a - b, 2 * kPi);
}

// ---------------------------------------------------------------------------------------------
// Hand-made networks

class NetBuilder {
 public:
  /// An edge whose lanes lie right of `ref` (SUMO's default spread), lane 0 rightmost: lane k's
  /// centre is ref offset by -(lanes - k - 0.5) * width.
  NetBuilder& edge(const std::string& id, const std::string& from, const std::string& to,
                   const std::vector<Vec3>& ref, int lanes, double width = 3.5) {
    EdgeGeometry e;
    e.id = id;
    e.from_junction = from;
    e.to_junction = to;
    for (int k = 0; k < lanes; ++k) {
      LaneGeometry l;
      l.id = id + "_" + std::to_string(k);
      l.edge_id = id;
      l.index = k;
      l.width_m = width;
      l.shape = offsetPolyline(ref, -(lanes - k - 0.5) * width);
      e.lanes.push_back(static_cast<int>(net_.lanes.size()));
      net_.lanes.push_back(l);
    }
    net_.edges.push_back(e);
    return *this;
  }
  /// Both directions along ref (ref is the shared centre).
  NetBuilder& twoWay(const std::string& id, const std::string& from, const std::string& to,
                     std::vector<Vec3> ref, int lanes, double width = 3.5) {
    edge(id, from, to, ref, lanes, width);
    std::reverse(ref.begin(), ref.end());
    return edge("-" + id, to, from, ref, lanes, width);
  }
  NetBuilder& junction(const std::string& id, double x0, double y0, double x1, double y1) {
    JunctionGeometry j;
    j.id = id;
    j.shape = {{x0, y0, 0}, {x1, y0, 0}, {x1, y1, 0}, {x0, y1, 0}};
    net_.junctions.push_back(j);
    return *this;
  }
  RoadNetwork build() {
    linkOppositeEdges(net_);
    net_.boundaries = deriveBoundaries(net_);
    return net_;
  }

 private:
  RoadNetwork net_;
};

/// E0 (+x) and -E0 on a straight road of the given length, one 3.5 m lane each way, with
/// dead-end junctions at both ends.
RoadNetwork straightRoad(double length = 2000.0, int lanes = 1) {
  return NetBuilder()
      .twoWay("E0", "n0", "n1", {{0, 0, 0}, {length, 0, 0}}, lanes)
      .junction("n0", -4, -4.0 * lanes, 0, 4.0 * lanes)
      .junction("n1", length, -4.0 * lanes, length + 4, 4.0 * lanes)
      .build();
}

/// A crossroads at the origin: a two-lane-per-direction east-west road and a one-lane
/// north-south road, arms about 400 m long. The junction (24 m x 36 m) reaches well beyond the
/// east-west road's sides and 2 m over the arms' ends (as SUMO's rounded corners do), so only
/// the junction rule keeps its corners free.
RoadNetwork crossroads() {
  return NetBuilder()
      .twoWay("WC", "w", "c", {{-400, 0, 0}, {-10, 0, 0}}, 2, 3.2)
      .twoWay("CE", "c", "e", {{10, 0, 0}, {400, 0, 0}}, 2, 3.2)
      .twoWay("SC", "s", "c", {{0, -400, 0}, {0, -16, 0}}, 1, 3.2)
      .twoWay("CN", "c", "n", {{0, 16, 0}, {0, 400, 0}}, 1, 3.2)
      .junction("c", -12, -18, 12, 18)
      .junction("w", -404, -7, -400, 7)
      .junction("e", 400, -7, 404, 7)
      .junction("s", -4, -404, 4, -400)
      .junction("n", -4, 400, 4, 404)
      .build();
}

Scenario baseScenario(std::vector<std::string> route = {"E0"}) {
  Scenario sc;
  sc.name = "test";
  sc.source_file = "/virtual/test_world.yaml";
  sc.seed = 1234;
  sc.ego.route = std::move(route);
  sc.scatter.enabled = false;
  sc.scenery.enabled = false;
  return sc;
}

SignPlacement placement(const std::string& cls, const std::string& edge, double pos,
                        bool left = false, double offset = 0.8) {
  SignPlacement p;
  p.class_key = cls;
  p.edge_id = edge;
  p.pos_m = pos;
  p.left_side = left;
  p.lateral_offset_m = offset;
  return p;
}

ScenarioError placeError(const RoadNetwork& net, const Scenario& sc) {
  try {
    placeSigns(net, sc);
  } catch (const ScenarioError& e) {
    return e;
  }
  ADD_FAILURE() << "accepted";
  return ScenarioError("", -1, -1, "", "");
}

ScenarioError sceneryError(const RoadNetwork& net, const Scenario& sc) {
  try {
    generateScenery(net, sc, {});
  } catch (const ScenarioError& e) {
    return e;
  }
  ADD_FAILURE() << "accepted";
  return ScenarioError("", -1, -1, "", "");
}

// ---------------------------------------------------------------------------------------------
// Explicit placements

TEST(PlaceSigns, RightSideOfE0StandsBesideTheRoadEdgeFacingOncomingTraffic) {
  const RoadNetwork net = straightRoad();
  Scenario sc = baseScenario();
  sc.signs = {placement("speed_limit_50", "E0", 100.0, false, 0.8)};
  const std::vector<SignInstance> signs = placeSigns(net, sc);
  ASSERT_EQ(signs.size(), 1u);
  const SignInstance& s = signs[0];
  // Lane 0 of E0 is 3.5 m wide with its centre at y = -1.75: its right border is y = -3.5, and
  // the post stands 0.8 m beyond it; the face centre is 2.2 m (the default) above the road.
  EXPECT_NEAR(s.face_centre_m.x(), 100.0, 1e-9);
  EXPECT_NEAR(s.face_centre_m.y(), -3.5 - 0.8, 1e-9);
  EXPECT_NEAR(s.face_centre_m.z(), 2.2, 1e-9);
  // E0 runs along +x; the face looks back at the traffic coming along it: toward -x.
  EXPECT_NEAR(std::abs(angleDiff(s.facing_rad, kPi)), 0.0, 1e-9);
  EXPECT_EQ(s.instance_id, 1);
  EXPECT_EQ(s.class_id, findSignClass("speed_limit_50")->id);
  EXPECT_EQ(s.edge_id, "E0");
  EXPECT_TRUE(s.has_post);
  EXPECT_DOUBLE_EQ(s.face_size_m, 0.7);
  EXPECT_DOUBLE_EQ(s.fade, 0.0);
  EXPECT_DOUBLE_EQ(s.tilt_rad, 0.0);
}

TEST(PlaceSigns, LeftSideOfATwoWayRoadIsTheFarSide) {
  const RoadNetwork net = straightRoad();
  Scenario sc = baseScenario();
  sc.signs = {placement("speed_limit_50", "E0", 250.0, true, 1.5)};
  const SignInstance s = placeSigns(net, sc).at(0);
  // Beyond the opposite lane: -E0's right border is y = +3.5.
  EXPECT_NEAR(s.face_centre_m.x(), 250.0, 1e-9);
  EXPECT_NEAR(s.face_centre_m.y(), 3.5 + 1.5, 1e-9);
  EXPECT_NEAR(std::abs(angleDiff(s.facing_rad, kPi)), 0.0, 1e-9);
}

TEST(PlaceSigns, LeftSideOfAOneWayRoadIsItsLeftmostLane) {
  // One-way, three 3 m lanes right of the reference line y = 0: lane 2's left border is y = 0.
  const RoadNetwork net =
      NetBuilder().edge("E0", "a", "b", {{0, 0, 0}, {500, 0, 0}}, 3, 3.0).build();
  Scenario sc = baseScenario();
  sc.signs = {placement("speed_limit_50", "E0", 50.0, true, 1.0),
              placement("speed_limit_50", "E0", 60.0, false, 1.0)};
  const auto signs = placeSigns(net, sc);
  ASSERT_EQ(signs.size(), 2u);
  EXPECT_NEAR(signs[0].face_centre_m.y(), 1.0, 1e-9);
  EXPECT_NEAR(signs[1].face_centre_m.y(), -9.0 - 1.0, 1e-9);
  EXPECT_EQ(signs[1].instance_id, 2);
}

TEST(PlaceSigns, OppositeEdgeFacesTheOtherWay) {
  const RoadNetwork net = straightRoad(2000.0);
  Scenario sc = baseScenario({"-E0"});
  sc.signs = {placement("speed_limit_50", "-E0", 100.0, false, 0.5)};
  const SignInstance s = placeSigns(net, sc).at(0);
  // -E0 runs along -x from x = 2000: 100 m along it is x = 1900; its right is +y.
  EXPECT_NEAR(s.face_centre_m.x(), 1900.0, 1e-9);
  EXPECT_NEAR(s.face_centre_m.y(), 3.5 + 0.5, 1e-9);
  EXPECT_NEAR(angleDiff(s.facing_rad, 0.0), 0.0, 1e-9);
  EXPECT_EQ(s.edge_id, "-E0");
}

TEST(PlaceSigns, YawTiltFadeSizeAndHeightAreApplied) {
  const RoadNetwork net = straightRoad();
  Scenario sc = baseScenario();
  SignPlacement p = placement("speed_limit_50", "E0", 100.0);
  p.yaw_deg = 30.0;
  p.tilt_deg = -12.0;
  p.fade = 0.4;
  p.face_size_m = 0.9;
  p.mount_height_m = 3.1;
  sc.signs = {p};
  const SignInstance s = placeSigns(net, sc).at(0);
  EXPECT_NEAR(angleDiff(s.facing_rad, kPi + 30.0 * kPi / 180.0), 0.0, 1e-9);
  EXPECT_NEAR(s.tilt_rad, -12.0 * kPi / 180.0, 1e-12);
  EXPECT_DOUBLE_EQ(s.fade, 0.4);
  EXPECT_DOUBLE_EQ(s.face_size_m, 0.9);
  EXPECT_NEAR(s.face_centre_m.z(), 3.1, 1e-9);
  // Yaw turns the face, not the post.
  EXPECT_NEAR(s.face_centre_m.y(), -4.3, 1e-9);
}

TEST(PlaceSigns, FollowsAHeadingOnADiagonalRoad) {
  // A road heading north-east: the right side is south-east of the centre.
  const double c = std::sqrt(0.5);
  const RoadNetwork net =
      NetBuilder().twoWay("E0", "a", "b", {{0, 0, 0}, {1000 * c, 1000 * c, 5}}, 1).build();
  Scenario sc = baseScenario();
  sc.signs = {placement("speed_limit_50", "E0", 100.0, false, 1.0)};
  const SignInstance s = placeSigns(net, sc).at(0);
  const Vec2 along(c, c), right(c, -c);
  const Vec2 expected = along * 100.0 + right * (3.5 + 1.0);
  EXPECT_NEAR(s.face_centre_m.x(), expected.x(), 1e-6);
  EXPECT_NEAR(s.face_centre_m.y(), expected.y(), 1e-6);
  // Lane 0 climbs 5 m over its length; the face is 2.2 m above the road there.
  const double len = 1000.0;
  EXPECT_NEAR(s.face_centre_m.z(), 5.0 * 100.0 / len + 2.2, 1e-3);
  EXPECT_NEAR(angleDiff(s.facing_rad, kPi / 4 + kPi), 0.0, 1e-9);
}

TEST(PlaceSigns, UnknownEdgeIsReportedAtThePlacement) {
  const RoadNetwork net = straightRoad();
  Scenario sc = baseScenario();
  sc.signs = {placement("speed_limit_50", "E0", 10.0), placement("speed_limit_50", "E9", 10.0)};
  sc.signs[1].line = 17;
  sc.signs[1].column = 5;
  const ScenarioError e = placeError(net, sc);
  EXPECT_EQ(e.file(), sc.source_file);
  EXPECT_EQ(e.line(), 17);
  EXPECT_EQ(e.column(), 5);
  EXPECT_EQ(e.field(), "signs[1].edge");
  const std::string what = e.what();
  EXPECT_EQ(what.rfind("/virtual/test_world.yaml:17:5: signs[1].edge: unknown edge 'E9'", 0), 0u)
      << what;
  EXPECT_NE(what.find("E0"), std::string::npos) << what;  // names some valid edges
}

TEST(PlaceSigns, PositionPastTheEdgeEndIsReportedAtThePlacement) {
  const RoadNetwork net = straightRoad(300.0);
  Scenario sc = baseScenario();
  sc.signs = {placement("speed_limit_50", "E0", 300.0),  // exactly at the end: fine
              placement("speed_limit_50", "E0", 300.5)};
  sc.signs[1].line = 22;
  sc.signs[1].column = 7;
  const ScenarioError e = placeError(net, sc);
  EXPECT_EQ(e.line(), 22);
  EXPECT_EQ(e.column(), 7);
  EXPECT_EQ(e.field(), "signs[1].pos_m");
  EXPECT_NE(std::string(e.what()).find("<= the edge's length (300 m)"), std::string::npos)
      << e.what();
}

// ---------------------------------------------------------------------------------------------
// Scatter

Scenario scatterScenario(double spacing, std::vector<std::string> route = {"E0"}) {
  Scenario sc = baseScenario(std::move(route));
  sc.scatter.enabled = true;
  sc.scatter.spacing_m = spacing;
  sc.scatter.mix = {{"warning", 1}, {"prohibition", 1}, {"regulatory", 1}, {"informational", 1}};
  return sc;
}

TEST(Scatter, CountFollowsTheRouteLengthOverTheSpacing) {
  const RoadNetwork net = straightRoad(2000.0);
  Scenario sc = scatterScenario(50.0);
  sc.ego.depart_pos_m = 100.0;
  const auto signs = placeSigns(net, sc);
  // 100 m to 1985 m (15 m short of the junction) = 1885 m / 50 m = 37.7 signs on average; the
  // spacing's spread (x 0.6-1.4) leaves a standard deviation of about 1.5.
  EXPECT_GE(signs.size(), 32u);
  EXPECT_LE(signs.size(), 44u);
  std::vector<double> xs;
  for (const auto& s : signs) xs.push_back(s.face_centre_m.x());
  std::sort(xs.begin(), xs.end());
  EXPECT_GE(xs.front(), 100.0 + 0.6 * 50.0 - 1e-9);  // the first is one spacing past the start
  EXPECT_LE(xs.back(), 1985.0 + 1e-9);
  for (std::size_t i = 1; i < xs.size(); ++i) {
    EXPECT_GE(xs[i] - xs[i - 1], 0.6 * 50.0 - 1e-9);
    EXPECT_LE(xs[i] - xs[i - 1], 1.4 * 50.0 + 1e-9);
  }
  for (std::size_t i = 0; i < signs.size(); ++i) {
    EXPECT_EQ(signs[i].instance_id, static_cast<int>(i) + 1);
    EXPECT_EQ(signs[i].edge_id, "E0");
    EXPECT_DOUBLE_EQ(signs[i].face_size_m, 0.7);
  }
}

TEST(Scatter, IdsContinueAfterTheExplicitSigns) {
  const RoadNetwork net = straightRoad(1000.0);
  Scenario sc = scatterScenario(40.0);
  sc.signs = {placement("speed_limit_50", "E0", 10.0), placement("speed_limit_50", "E0", 20.0)};
  const auto signs = placeSigns(net, sc);
  ASSERT_GT(signs.size(), 10u);
  for (std::size_t i = 0; i < signs.size(); ++i) {
    EXPECT_EQ(signs[i].instance_id, static_cast<int>(i) + 1);
  }
  EXPECT_NEAR(signs[0].face_centre_m.x(), 10.0, 1e-9);
  EXPECT_NEAR(signs[1].face_centre_m.x(), 20.0, 1e-9);
}

TEST(Scatter, IsDeterministicAndFollowsTheSeed) {
  const RoadNetwork net = straightRoad(2000.0);
  Scenario sc = scatterScenario(40.0);
  sc.scatter.left_fraction = 0.5;
  const auto a = placeSigns(net, sc);
  const auto b = placeSigns(net, sc);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].class_id, b[i].class_id);
    EXPECT_EQ(a[i].face_centre_m, b[i].face_centre_m);
    EXPECT_EQ(a[i].facing_rad, b[i].facing_rad);
  }
  sc.seed += 1;
  const auto c = placeSigns(net, sc);
  bool differs = c.size() != a.size();
  for (std::size_t i = 0; !differs && i < a.size(); ++i) {
    differs = a[i].face_centre_m != c[i].face_centre_m;
  }
  EXPECT_TRUE(differs);
}

TEST(Scatter, NoSignWithin15mOfAnEdgeEnd) {
  // Three edges in a row, 300, 200 and 400 m, with 10 m junctions between them.
  const RoadNetwork net = NetBuilder()
                              .twoWay("A", "j0", "j1", {{0, 0, 0}, {300, 0, 0}}, 1)
                              .twoWay("B", "j1", "j2", {{310, 0, 0}, {510, 0, 0}}, 1)
                              .twoWay("C", "j2", "j3", {{520, 0, 0}, {920, 0, 0}}, 1)
                              .junction("j1", 300, -4, 310, 4)
                              .junction("j2", 510, -4, 520, 4)
                              .build();
  Scenario sc = scatterScenario(10.0, {"A", "B", "C"});
  int total = 0;
  for (std::uint32_t seed = 1; seed <= 20; ++seed) {
    sc.seed = seed;
    const auto signs = placeSigns(net, sc);
    // Allowed: 270 + 170 + 370 = 810 m, ~81 signs.
    EXPECT_GT(signs.size(), 65u);
    EXPECT_LT(signs.size(), 97u);
    for (const auto& s : signs) {
      const std::map<std::string, std::pair<double, double>> span = {
          {"A", {0, 300}}, {"B", {310, 510}}, {"C", {520, 920}}};
      const auto [x0, x1] = span.at(s.edge_id);
      const double x = s.face_centre_m.x();
      EXPECT_GE(x, x0 + 15.0 - 1e-9) << s.edge_id;
      EXPECT_LE(x, x1 - 15.0 + 1e-9) << s.edge_id;
      ++total;
    }
  }
  EXPECT_GT(total, 1300);
}

TEST(Scatter, FamilyWeightsAreRespected) {
  // 100 km at 10 m: ~10000 signs, enough for every class of a full catalog's family.
  const RoadNetwork net = straightRoad(100000.0);
  Scenario sc = scatterScenario(10.0);
  sc.scatter.mix = {{"prohibition", 3.0}, {"warning", 1.0}, {"informational", 0.0}};
  const auto signs = placeSigns(net, sc);
  ASSERT_GT(signs.size(), 9000u);
  std::map<SignFamily, int> by_family;
  std::map<int, int> by_class;
  for (const auto& s : signs) {
    const SignClass* c = findSignClass(s.class_id);
    ASSERT_NE(c, nullptr);
    ++by_family[c->family];
    ++by_class[s.class_id];
  }
  EXPECT_EQ(by_family[SignFamily::kRegulatory], 0);
  EXPECT_EQ(by_family[SignFamily::kInformational], 0);
  const double share = static_cast<double>(by_family[SignFamily::kProhibition]) / signs.size();
  EXPECT_NEAR(share, 0.75, 0.02);  // 4.6 standard deviations at n ~ 10000
  // A family's weight is spread evenly over its classes.
  std::vector<int> warning;
  for (const SignClass& c : signCatalog()) {
    if (c.family == SignFamily::kWarning) warning.push_back(c.id);
  }
  const double per_class = 0.25 * signs.size() / warning.size();
  for (int id : warning) {
    EXPECT_GT(by_class[id], 0.5 * per_class) << findSignClass(id)->key;
    EXPECT_LT(by_class[id], 1.6 * per_class) << findSignClass(id)->key;
  }
}

TEST(Scatter, ClassKeysMixWithFamilies) {
  const RoadNetwork net = straightRoad(20000.0);
  Scenario sc = scatterScenario(10.0);
  sc.scatter.mix = {{"speed_limit_50", 1.0}, {"warning", 1.0}};
  const auto signs = placeSigns(net, sc);
  const int limit = findSignClass("speed_limit_50")->id;
  int n_limit = 0, n_warning = 0;
  for (const auto& s : signs) {
    if (s.class_id == limit) ++n_limit;
    if (findSignClass(s.class_id)->family == SignFamily::kWarning) ++n_warning;
  }
  EXPECT_EQ(n_limit + n_warning, static_cast<int>(signs.size()));
  EXPECT_NEAR(static_cast<double>(n_limit) / signs.size(), 0.5, 0.045);
}

TEST(Scatter, LeftFractionAndFaceSize) {
  const RoadNetwork net = straightRoad(20000.0);
  Scenario sc = scatterScenario(10.0);
  sc.scatter.left_fraction = 0.3;
  sc.scatter.face_size_m = 0.9;
  const auto signs = placeSigns(net, sc);
  int left = 0;
  for (const auto& s : signs) {
    const double y = s.face_centre_m.y();
    // Right: 0.5-1.5 m beyond y = -3.5; left: beyond y = +3.5.
    if (y > 0) {
      ++left;
      EXPECT_GE(y, 3.5 + 0.5 - 1e-9);
      EXPECT_LE(y, 3.5 + 1.5 + 1e-9);
    } else {
      EXPECT_LE(y, -3.5 - 0.5 + 1e-9);
      EXPECT_GE(y, -3.5 - 1.5 - 1e-9);
    }
    EXPECT_DOUBLE_EQ(s.face_size_m, 0.9);
    EXPECT_GE(s.face_centre_m.z(), 2.0 - 1e-9);
    EXPECT_LE(s.face_centre_m.z(), 2.6 + 1e-9);
    // Within a few degrees of facing the traffic.
    EXPECT_LE(std::abs(angleDiff(s.facing_rad, kPi)), 5.0 * kPi / 180.0 + 1e-9);
  }
  EXPECT_NEAR(static_cast<double>(left) / signs.size(), 0.3, 0.04);
}

TEST(Scatter, DisabledOrAllZeroWeightsPlaceNothing) {
  const RoadNetwork net = straightRoad(2000.0);
  Scenario sc = scatterScenario(20.0);
  sc.scatter.enabled = false;
  EXPECT_TRUE(placeSigns(net, sc).empty());
  sc.scatter.enabled = true;
  sc.scatter.mix = {{"warning", 0.0}};
  EXPECT_TRUE(placeSigns(net, sc).empty());
}

TEST(Scatter, SkipsTunnels) {
  const RoadNetwork net = straightRoad(2000.0);
  Scenario sc = scatterScenario(10.0);
  TunnelSpec t;
  t.edge_id = "E0";
  t.start_m = 500;
  t.end_m = 900;
  sc.tunnels = {t};
  const auto signs = placeSigns(net, sc);
  EXPECT_GT(signs.size(), 100u);
  for (const auto& s : signs) {
    const double x = s.face_centre_m.x();
    EXPECT_TRUE(x < 500.0 || x > 900.0) << x;
  }
}

// ---------------------------------------------------------------------------------------------
// Scenery: what it must keep clear of

/// Corners of an object's footprint on the ground (a street lamp's length is its arm overhead:
/// its footprint is the post, width x width).
std::vector<Vec2> footprint(const SceneryObject& o) {
  const Vec2 u(std::cos(o.yaw_rad), std::sin(o.yaw_rad));
  const Vec2 v(-u.y(), u.x());
  const Vec2 c = o.base_m.head<2>();
  const bool lamp = o.kind == SceneryObject::Kind::kStreetLamp;
  const double l = (lamp ? o.width_m : o.length_m) / 2, w = o.width_m / 2;
  return {c + u * l + v * w, c - u * l + v * w, c - u * l - v * w, c + u * l - v * w};
}

double pointSegment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double t =
      ab.squaredNorm() > 0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0., 1.) : 0.0;
  return (a + t * ab - p).norm();
}

bool inside(const Vec2& p, const std::vector<Vec2>& poly) {
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    if ((poly[i].y() > p.y()) != (poly[j].y() > p.y()) &&
        p.x() < (poly[j].x() - poly[i].x()) * (p.y() - poly[i].y()) / (poly[j].y() - poly[i].y()) +
                    poly[i].x()) {
      in = !in;
    }
  }
  return in;
}

double orient(const Vec2& a, const Vec2& b, const Vec2& c) {
  return (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
}

double segmentSegment(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const double o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a),
               o4 = orient(c, d, b);
  if (o1 * o2 < 0 && o3 * o4 < 0) return 0.0;
  return std::min(
      {pointSegment(a, c, d), pointSegment(b, c, d), pointSegment(c, a, b), pointSegment(d, a, b)});
}

/// Distance between two closed polygons; 0 when they overlap.
double polygonDistance(const std::vector<Vec2>& p, const std::vector<Vec2>& q) {
  for (const Vec2& a : p) {
    if (inside(a, q)) return 0.0;
  }
  for (const Vec2& a : q) {
    if (inside(a, p)) return 0.0;
  }
  double best = 1e300;
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::size_t j = 0; j < q.size(); ++j) {
      best =
          std::min(best, segmentSegment(p[i], p[(i + 1) % p.size()], q[j], q[(j + 1) % q.size()]));
    }
  }
  return best;
}

/// Distance from a polygon to an open polyline.
double polylineDistance(const std::vector<Vec2>& p, const std::vector<Vec3>& line) {
  double best = 1e300;
  for (std::size_t k = 0; k + 1 < line.size(); ++k) {
    const Vec2 a = line[k].head<2>(), b = line[k + 1].head<2>();
    if (inside(a, p)) return 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      best = std::min(best, segmentSegment(p[i], p[(i + 1) % p.size()], a, b));
    }
  }
  return best;
}

/// The 12 m in front of a sign's face, 2 m wide.
std::vector<Vec2> frontZone(const SignInstance& s) {
  const Vec2 f(std::cos(s.facing_rad), std::sin(s.facing_rad));
  const Vec2 v(-f.y(), f.x());
  const Vec2 c = s.face_centre_m.head<2>();
  return {c + v, c + f * 12.0 + v, c + f * 12.0 - v, c - v};
}

const char* kindName(SceneryObject::Kind k) {
  switch (k) {
    case SceneryObject::Kind::kBuilding:
      return "building";
    case SceneryObject::Kind::kTree:
      return "tree";
    case SceneryObject::Kind::kPole:
      return "pole";
    case SceneryObject::Kind::kStreetLamp:
      return "lamp";
  }
  return "?";
}

/// Checks every rule scenery must keep; returns the number of objects checked.
void expectSceneryKeepsClear(const RoadNetwork& net, const std::vector<SignInstance>& signs,
                             const Scenery& scenery) {
  for (const SceneryObject& o : scenery.objects) {
    const auto fp = footprint(o);
    for (const LaneGeometry& l : net.lanes) {
      const double d = polylineDistance(fp, l.shape);
      ASSERT_GT(d, l.width_m / 2 + 0.1)
          << kindName(o.kind) << " at " << o.base_m.transpose() << " on lane " << l.id;
    }
    for (const JunctionGeometry& j : net.junctions) {
      std::vector<Vec2> poly;
      for (const Vec3& p : j.shape) poly.push_back(p.head<2>());
      ASSERT_GT(polygonDistance(fp, poly), 0.1)
          << kindName(o.kind) << " at " << o.base_m.transpose() << " on junction " << j.id;
    }
    for (const SignInstance& s : signs) {
      ASSERT_GT(polygonDistance(fp, frontZone(s)), 0.0)
          << kindName(o.kind) << " at " << o.base_m.transpose() << " in front of sign "
          << s.instance_id;
    }
  }
  // No two footprints overlap (sorted by x so that only neighbours are compared).
  std::vector<std::pair<std::vector<Vec2>, const SceneryObject*>> fps;
  for (const SceneryObject& o : scenery.objects) fps.emplace_back(footprint(o), &o);
  const auto minX = [](const std::vector<Vec2>& p) {
    double m = 1e300;
    for (const Vec2& a : p) m = std::min(m, a.x());
    return m;
  };
  const auto maxX = [](const std::vector<Vec2>& p) {
    double m = -1e300;
    for (const Vec2& a : p) m = std::max(m, a.x());
    return m;
  };
  std::sort(fps.begin(), fps.end(),
            [&](const auto& a, const auto& b) { return minX(a.first) < minX(b.first); });
  for (std::size_t i = 0; i < fps.size(); ++i) {
    for (std::size_t j = i + 1; j < fps.size() && minX(fps[j].first) <= maxX(fps[i].first); ++j) {
      ASSERT_GT(polygonDistance(fps[i].first, fps[j].first), 0.0)
          << kindName(fps[i].second->kind) << " at " << fps[i].second->base_m.transpose()
          << " overlaps " << kindName(fps[j].second->kind) << " at "
          << fps[j].second->base_m.transpose();
    }
  }
  // Strips never reach into a lane or over a junction (a quad may touch a junction's outline
  // at an edge's end: each quad is checked shrunk by 1 % about its centre).
  for (const RoadsideStrip& s : scenery.strips) {
    ASSERT_EQ(s.left_m.size(), s.right_m.size());
    ASSERT_GE(s.left_m.size(), 2u);
    for (std::size_t i = 0; i + 1 < s.left_m.size(); ++i) {
      std::vector<Vec2> quad = {s.left_m[i].head<2>(), s.left_m[i + 1].head<2>(),
                                s.right_m[i + 1].head<2>(), s.right_m[i].head<2>()};
      const Vec2 c = (quad[0] + quad[1] + quad[2] + quad[3]) / 4;
      for (Vec2& p : quad) p = c + (p - c) * 0.99;
      for (const JunctionGeometry& j : net.junctions) {
        std::vector<Vec2> poly;
        for (const Vec3& p : j.shape) poly.push_back(p.head<2>());
        ASSERT_GT(polygonDistance(quad, poly), 0.0)
            << "strip quad at " << c.transpose() << " on junction " << j.id;
      }
    }
    for (const auto* border : {&s.left_m, &s.right_m}) {
      for (const Vec3& p : *border) {
        for (const LaneGeometry& l : net.lanes) {
          double d = 1e300;
          for (std::size_t k = 0; k + 1 < l.shape.size(); ++k) {
            d = std::min(d,
                         pointSegment(p.head<2>(), l.shape[k].head<2>(), l.shape[k + 1].head<2>()));
          }
          ASSERT_GE(d, l.width_m / 2 - 1e-6) << "strip point " << p.transpose() << " on " << l.id;
        }
      }
    }
  }
}

std::map<SceneryObject::Kind, int> countKinds(const Scenery& s) {
  std::map<SceneryObject::Kind, int> n;
  for (const auto& o : s.objects) ++n[o.kind];
  return n;
}

Scenario sceneryScenario(double buildings, double trees, std::vector<std::string> route = {"E0"}) {
  Scenario sc = scatterScenario(40.0, std::move(route));
  sc.scatter.left_fraction = 0.3;
  sc.scenery.enabled = true;
  sc.scenery.building_density = buildings;
  sc.scenery.tree_density = trees;
  return sc;
}

TEST(Scenery, StraightRoadAtFullDensityKeepsEverythingClear) {
  const RoadNetwork net = straightRoad(2000.0);
  Scenario sc = sceneryScenario(1.0, 1.0);
  sc.signs = {placement("speed_limit_50", "E0", 300.0),
              placement("speed_limit_50", "E0", 320.0, true)};
  const auto signs = placeSigns(net, sc);
  const Scenery s = generateScenery(net, sc, signs);
  const auto n = countKinds(s);
  EXPECT_GT(n.at(SceneryObject::Kind::kBuilding), 100);  // 2 x 2000 m of frontage
  EXPECT_GT(n.at(SceneryObject::Kind::kTree), 100);
  EXPECT_GT(n.at(SceneryObject::Kind::kStreetLamp), 40);
  EXPECT_GT(n.at(SceneryObject::Kind::kPole), 20);
  expectSceneryKeepsClear(net, signs, s);
}

TEST(Scenery, CrossroadsKeepsJunctionsAndAllArmsClear) {
  const RoadNetwork net = crossroads();
  Scenario sc = sceneryScenario(1.0, 1.0, {"WC", "CE"});
  sc.scatter.spacing_m = 25.0;
  const auto signs = placeSigns(net, sc);
  ASSERT_GT(signs.size(), 10u);
  const Scenery s = generateScenery(net, sc, signs);
  EXPECT_GT(s.objects.size(), 100u);
  expectSceneryKeepsClear(net, signs, s);
  // Sidewalks stop short of the central junction: nothing of them inside it.
  for (const RoadsideStrip& strip : s.strips) {
    for (const auto* border : {&strip.left_m, &strip.right_m}) {
      for (const Vec3& p : *border) {
        EXPECT_FALSE(std::abs(p.x()) < 11.9 && std::abs(p.y()) < 17.9) << p.transpose();
      }
    }
  }
}

TEST(Scenery, BuildingsTreesLampsAndPolesStandWhereTheyShould) {
  const RoadNetwork net = straightRoad(2000.0);
  const Scenario sc = sceneryScenario(1.0, 1.0);
  const Scenery s = generateScenery(net, sc, {});
  const double verge = 3.5 + 0.15 + 2.5;  // |y| of the sidewalk's back
  std::vector<double> lamp_x;
  int lamps_left = 0;
  for (const SceneryObject& o : s.objects) {
    const double y = std::abs(o.base_m.y());
    EXPECT_NEAR(o.base_m.z(), 0.0, 1e-9);
    // Straight road along x: everything is aligned with it (yaw 0 or pi) except lamps, whose
    // yaw points at the road.
    switch (o.kind) {
      case SceneryObject::Kind::kBuilding:
        EXPECT_NEAR(std::sin(o.yaw_rad), 0.0, 1e-9);
        EXPECT_GE(o.length_m, 8.0);
        EXPECT_LE(o.length_m, 25.0);
        EXPECT_GE(o.width_m, 6.0);
        EXPECT_LE(o.width_m, 15.0);
        EXPECT_GE(o.height_m, 6.0);
        EXPECT_LE(o.height_m, 30.0);
        // Front wall 4-12 m behind the sidewalk.
        EXPECT_GE(y - o.width_m / 2, verge + 4.0 - 1e-9);
        EXPECT_LE(y - o.width_m / 2, verge + 12.0 + 1e-9);
        break;
      case SceneryObject::Kind::kTree:
        EXPECT_GE(o.height_m, 3.0);
        EXPECT_LE(o.height_m, 8.0);
        EXPECT_GE(o.length_m, 2.0);
        EXPECT_LE(o.length_m, 4.0);
        EXPECT_DOUBLE_EQ(o.length_m, o.width_m);
        EXPECT_GE(y - o.length_m / 2, verge - 1e-9);  // the crown stays off the sidewalk
        EXPECT_LE(y, verge + 12.0);                   // and in front of the buildings
        break;
      case SceneryObject::Kind::kStreetLamp:
        EXPECT_GT(y, 3.5 + 0.15);  // on the sidewalk
        EXPECT_LT(y, verge);
        EXPECT_NEAR(std::cos(o.yaw_rad), 0.0, 1e-9);         // arm across the road
        EXPECT_LT(std::sin(o.yaw_rad) * o.base_m.y(), 0.0);  // ... toward it
        EXPECT_GE(o.height_m, 6.0);
        // The arm reaches over the road (the head above the road's edge or beyond it).
        EXPECT_GT(y - o.length_m, 2.0);
        EXPECT_LT(y - o.length_m, 3.5);
        lamp_x.push_back(o.base_m.x());
        if (o.base_m.y() > 0) ++lamps_left;
        break;
      case SceneryObject::Kind::kPole:
        EXPECT_GT(y, 3.5 + 0.15);
        EXPECT_LT(y, verge);
        break;
    }
  }
  // Lamps every 35 m (the default), alternating sides on this two-way road.
  const int expected = static_cast<int>(2000.0 / 35.0);
  EXPECT_NEAR(static_cast<double>(lamp_x.size()), expected, 2.0);
  EXPECT_NEAR(static_cast<double>(lamps_left), lamp_x.size() / 2.0, 2.0);
  std::sort(lamp_x.begin(), lamp_x.end());
  for (std::size_t i = 1; i < lamp_x.size(); ++i)
    EXPECT_NEAR(lamp_x[i] - lamp_x[i - 1], 35.0, 1e-6);
}

TEST(Scenery, SidewalksAndCurbsLineBothOuterEdgesButNotTheCentre) {
  const RoadNetwork net = straightRoad(1000.0);
  const Scenario sc = sceneryScenario(0.0, 0.0);
  const Scenery s = generateScenery(net, sc, {});
  double curb_len[2] = {0, 0}, walk_len[2] = {0, 0};  // [south, north]
  for (const RoadsideStrip& strip : s.strips) {
    const bool north = strip.left_m.front().y() > 0;
    for (std::size_t i = 0; i < strip.left_m.size(); ++i) {
      const double w = (strip.left_m[i] - strip.right_m[i]).head<2>().norm();
      const double inner = std::min(std::abs(strip.left_m[i].y()), std::abs(strip.right_m[i].y()));
      if (strip.kind == RoadsideStrip::Kind::kCurb) {
        EXPECT_NEAR(w, 0.15, 1e-9);
        EXPECT_NEAR(inner, 3.5, 1e-9);  // at the road's edge
      } else {
        EXPECT_NEAR(w, 2.5, 1e-9);
        EXPECT_NEAR(inner, 3.65, 1e-9);  // behind the curb
      }
      // Seen along the edge: the right border is the outer one.
      EXPECT_GT(std::abs(strip.right_m[i].y()), std::abs(strip.left_m[i].y()));
    }
    const double len = std::abs(strip.left_m.back().x() - strip.left_m.front().x());
    (strip.kind == RoadsideStrip::Kind::kCurb ? curb_len : walk_len)[north ? 1 : 0] += len;
  }
  for (int side = 0; side < 2; ++side) {
    // Nearly the whole 1000 m, short only at the dead-end junctions.
    EXPECT_GT(curb_len[side], 980.0);
    EXPECT_GT(walk_len[side], 980.0);
    EXPECT_LE(walk_len[side], 1000.0);
  }
  Scenario off = sc;
  off.scenery.sidewalks = false;
  EXPECT_TRUE(generateScenery(net, off, {}).strips.empty());
}

TEST(Scenery, OneWayRoadHasSidewalksOnBothSides) {
  const RoadNetwork net =
      NetBuilder().edge("E0", "a", "b", {{0, 0, 0}, {500, 0, 0}}, 2, 3.0).build();
  Scenario sc = sceneryScenario(0.5, 0.5);
  const Scenery s = generateScenery(net, sc, {});
  bool left = false, right = false;
  for (const RoadsideStrip& strip : s.strips) {
    if (strip.kind != RoadsideStrip::Kind::kCurb) continue;
    // Seen along the edge, the road is right of a left-hand curb and left of a right-hand one.
    if (std::abs(strip.right_m.front().y() - 0.0) < 1e-9) left = true;  // lane 1's left border
    if (std::abs(strip.left_m.front().y() + 6.0) < 1e-9) right = true;  // lane 0's right border
  }
  EXPECT_TRUE(left);
  EXPECT_TRUE(right);
  expectSceneryKeepsClear(net, {}, s);
}

TEST(Scenery, DensityChangesCounts) {
  const RoadNetwork net = straightRoad(2000.0);
  const auto count = [&](double b, double t) {
    return countKinds(generateScenery(net, sceneryScenario(b, t), {}));
  };
  const auto none = count(0.0, 0.0);
  const auto half = count(0.5, 0.5);
  const auto full = count(1.0, 1.0);
  const auto B = SceneryObject::Kind::kBuilding, T = SceneryObject::Kind::kTree;
  EXPECT_EQ(none.count(B), 0u);
  EXPECT_EQ(none.count(T), 0u);
  EXPECT_GT(half.at(B), 20);
  EXPECT_GT(full.at(B), half.at(B) * 1.4);
  EXPECT_GT(half.at(T), 20);
  EXPECT_GT(full.at(T), half.at(T) * 1.3);
  // Full density covers most of the frontage: 2 x 2000 m, buildings 8-25 m long.
  double frontage = 0.0;
  for (const auto& o : generateScenery(net, sceneryScenario(1.0, 0.0), {}).objects) {
    if (o.kind == B) frontage += o.length_m;
  }
  EXPECT_GT(frontage, 0.75 * 4000.0);
  EXPECT_LE(frontage, 4000.0);
}

TEST(Scenery, TreeDensityDoesNotMoveBuildings) {
  const RoadNetwork net = straightRoad(1000.0);
  std::vector<Vec3> a, b;
  for (const auto& o : generateScenery(net, sceneryScenario(0.7, 0.0), {}).objects) {
    if (o.kind == SceneryObject::Kind::kBuilding) a.push_back(o.base_m);
  }
  for (const auto& o : generateScenery(net, sceneryScenario(0.7, 1.0), {}).objects) {
    if (o.kind == SceneryObject::Kind::kBuilding) b.push_back(o.base_m);
  }
  EXPECT_EQ(a, b);
}

TEST(Scenery, IsDeterministicAndFollowsTheSeed) {
  const RoadNetwork net = crossroads();
  Scenario sc = sceneryScenario(0.8, 0.8, {"WC", "CE"});
  const auto signs = placeSigns(net, sc);
  const Scenery a = generateScenery(net, sc, signs);
  const Scenery b = generateScenery(net, sc, signs);
  ASSERT_EQ(a.objects.size(), b.objects.size());
  for (std::size_t i = 0; i < a.objects.size(); ++i) {
    EXPECT_EQ(a.objects[i].kind, b.objects[i].kind);
    EXPECT_EQ(a.objects[i].base_m, b.objects[i].base_m);
    EXPECT_EQ(a.objects[i].height_m, b.objects[i].height_m);
    EXPECT_EQ(a.objects[i].colour, b.objects[i].colour);
  }
  ASSERT_EQ(a.strips.size(), b.strips.size());
  sc.seed += 1;
  const Scenery c = generateScenery(net, sc, placeSigns(net, sc));
  bool differs = c.objects.size() != a.objects.size();
  for (std::size_t i = 0; !differs && i < a.objects.size(); ++i) {
    differs = a.objects[i].base_m != c.objects[i].base_m;
  }
  EXPECT_TRUE(differs);
}

TEST(Scenery, PaletteOverrideAndHeightAndSetbackRanges) {
  const RoadNetwork net = straightRoad(1000.0);
  Scenario sc = sceneryScenario(1.0, 0.0);
  sc.scenery.building_colours = {{0.6f, 0.1f, 0.08f}, {0.7f, 0.15f, 0.1f}};
  sc.scenery.building_min_height_m = 20.0;
  sc.scenery.building_max_height_m = 40.0;
  sc.scenery.building_min_setback_m = 1.0;
  sc.scenery.building_max_setback_m = 2.0;
  int n = 0;
  for (const auto& o : generateScenery(net, sc, {}).objects) {
    if (o.kind != SceneryObject::Kind::kBuilding) continue;
    ++n;
    EXPECT_GT(o.colour[0], o.colour[1] + 0.3f);  // red walls
    EXPECT_GE(o.height_m, 20.0);
    EXPECT_LE(o.height_m, 40.0);
    const double front = std::abs(o.base_m.y()) - o.width_m / 2 - (3.5 + 2.65);
    EXPECT_GE(front, 1.0 - 1e-9);
    EXPECT_LE(front, 2.0 + 1e-9);
  }
  EXPECT_GT(n, 40);
  // The default palette is muted: no wall is as red as a sign.
  for (const auto& o : generateScenery(net, sceneryScenario(1.0, 0.0), {}).objects) {
    if (o.kind == SceneryObject::Kind::kBuilding) {
      EXPECT_LT(o.colour[0] - o.colour[2], 0.25f);
    }
  }
}

TEST(Scenery, DisabledGivesNothingButTunnels) {
  const RoadNetwork net = straightRoad(1000.0);
  Scenario sc = sceneryScenario(1.0, 1.0);
  sc.scenery.enabled = false;
  TunnelSpec t;
  t.edge_id = "E0";
  t.start_m = 100;
  t.end_m = 400;
  sc.tunnels = {t};
  const Scenery s = generateScenery(net, sc, {});
  EXPECT_TRUE(s.objects.empty());
  EXPECT_TRUE(s.strips.empty());
  EXPECT_EQ(s.tunnels.size(), 1u);
}

// ---------------------------------------------------------------------------------------------
// Fingerprint: generateScenery's exact output, pinned

/// A compact fingerprint of a scenery: object counts per kind, strip counts per kind, strip
/// points, tunnels, and an order-sensitive FNV-1a hash over every number of every object, strip
/// and tunnel in output order (lengths and angles rounded to 1e-6, colours to 1e-6), so a change
/// of order, of a random draw or of one position shows.
std::string fingerprint(const Scenery& s) {
  std::uint64_t h = 1469598103934665603ull;
  const auto mix = [&](long long v) {
    for (int k = 0; k < 8; ++k) {
      h ^= static_cast<std::uint64_t>(v >> (8 * k)) & 0xFFu;
      h *= 1099511628211ull;
    }
  };
  const auto num = [&](double v) { mix(std::llround(v * 1e6)); };
  const auto vec = [&](const Vec3& v) {
    for (int k = 0; k < 3; ++k) num(v[k]);
  };
  std::map<SceneryObject::Kind, int> objects;
  for (const SceneryObject& o : s.objects) {
    ++objects[o.kind];
    mix(static_cast<int>(o.kind));
    vec(o.base_m);
    num(o.yaw_rad);
    num(o.length_m);
    num(o.width_m);
    num(o.height_m);
    for (const float c : o.colour) num(c);
  }
  int curbs = 0, sidewalks = 0, points = 0;
  for (const RoadsideStrip& r : s.strips) {
    ++(r.kind == RoadsideStrip::Kind::kCurb ? curbs : sidewalks);
    mix(static_cast<int>(r.kind));
    num(r.height_m);
    mix(static_cast<long long>(r.left_m.size()));
    for (std::size_t i = 0; i < r.left_m.size(); ++i) {
      vec(r.left_m[i]);
      vec(r.right_m.at(i));
    }
    points += static_cast<int>(r.left_m.size());
  }
  for (const TunnelGeometry& t : s.tunnels) {
    mix(static_cast<long long>(t.centre_m.size()));
    for (const Vec3& p : t.centre_m) vec(p);
    num(t.half_width_m);
    num(t.height_m);
    num(t.lamp_spacing_m);
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  const auto n = [&](SceneryObject::Kind k) { return std::to_string(objects[k]); };
  return "buildings=" + n(SceneryObject::Kind::kBuilding) +
         " trees=" + n(SceneryObject::Kind::kTree) + " poles=" + n(SceneryObject::Kind::kPole) +
         " lamps=" + n(SceneryObject::Kind::kStreetLamp) + " curbs=" + std::to_string(curbs) +
         " sidewalks=" + std::to_string(sidewalks) + " strip_points=" + std::to_string(points) +
         " tunnels=" + std::to_string(s.tunnels.size()) + " hash=" + hex;
}

// ---------------------------------------------------------------------------------------------
// Sign wear, scattered ranges and shoulders

TEST(PlaceSigns, WearKeysAreCarriedToTheInstance) {
  const RoadNetwork net = straightRoad();
  Scenario sc = baseScenario();
  SignPlacement p = placement("stop", "E0", 100.0);
  p.hue_shift_deg = -20.0;
  p.rim_dark = 0.7;
  p.grime = 0.4;
  p.stickers = 3;
  p.bend_deg = 24.0;
  p.retro = 2.0;
  sc.signs = {p, placement("stop", "E0", 200.0)};
  const auto signs = placeSigns(net, sc);
  const SignInstance& s = signs.at(0);
  EXPECT_DOUBLE_EQ(s.wear.hue_shift_deg, -20.0);
  EXPECT_DOUBLE_EQ(s.wear.rim_dark, 0.7);
  EXPECT_DOUBLE_EQ(s.wear.grime, 0.4);
  EXPECT_EQ(s.wear.stickers, 3);
  EXPECT_NEAR(s.bend_rad, 24.0 * kPi / 180.0, 1e-12);
  EXPECT_DOUBLE_EQ(s.retro, 2.0);
  EXPECT_TRUE(s.wear.any());
  // The second sign keeps today's look; seeds differ by sign and follow the scenario seed.
  EXPECT_FALSE(signs.at(1).wear.any());
  EXPECT_DOUBLE_EQ(signs.at(1).retro, 1.0);
  EXPECT_DOUBLE_EQ(signs.at(1).bend_rad, 0.0);
  EXPECT_NE(s.wear.seed, signs.at(1).wear.seed);
  EXPECT_EQ(placeSigns(net, sc).at(0).wear.seed, s.wear.seed);
  sc.seed += 1;
  EXPECT_NE(placeSigns(net, sc).at(0).wear.seed, s.wear.seed);
}

TEST(SignFacePoint, FlatFaceIsTheAxesAndABentFaceFoldsBack) {
  SignInstance s;
  s.face_centre_m = Vec3(10, -4, 2.2);
  s.facing_rad = kPi;  // looking toward -x
  s.face_size_m = 0.8;
  Vec3 right, up, normal;
  signFaceAxes(s, right, up, normal);
  EXPECT_LT(
      (signFacePoint(s, 0.5, 0.25) - (s.face_centre_m + 0.8 * (0.5 * right + 0.25 * up))).norm(),
      1e-12);
  s.bend_rad = 30.0 * kPi / 180.0;
  const double h = 15.0 * kPi / 180.0;
  for (const double x : {-0.5, 0.5}) {
    const Vec3 d = (signFacePoint(s, x, 0.25) - s.face_centre_m) / 0.8;
    EXPECT_NEAR(d.dot(right), x * std::cos(h), 1e-12);
    EXPECT_NEAR(d.dot(up), 0.25, 1e-12);
    EXPECT_NEAR(d.dot(normal), -0.5 * std::sin(h), 1e-12);  // both edges move back
  }
  EXPECT_LT((signFacePoint(s, 0.0, 0.3) - (s.face_centre_m + 0.8 * 0.3 * up)).norm(), 1e-12);
}

TEST(Scatter, WearRangesAreDrawnPerSignWithoutMovingThePlacement) {
  const RoadNetwork net = straightRoad(5000.0);
  const Scenario plain = scatterScenario(25.0);
  Scenario worn = plain;
  SignScatter& w = worn.scatter;
  w.face_size_m = {0.6, 0.9};
  w.tilt_deg = {-4.0, 4.0};
  w.fade = {0.0, 0.5};
  w.hue_shift_deg = {-30.0, 30.0};
  w.rim_dark = {0.2, 1.0};
  w.grime = {0.0, 0.6};
  w.bend_deg = {0.0, 20.0};
  w.retro = {0.5, 2.0};
  w.stickers = {1, 3};
  const auto a = placeSigns(net, plain);
  const auto b = placeSigns(net, worn);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), 150u);
  std::set<int> stickers;
  double hue_lo = 1e9, hue_hi = -1e9;
  for (std::size_t i = 0; i < a.size(); ++i) {
    // The wear stream is separate: classes, positions, heights and facings do not move.
    EXPECT_EQ(a[i].class_id, b[i].class_id);
    EXPECT_EQ(a[i].face_centre_m, b[i].face_centre_m);
    EXPECT_EQ(a[i].facing_rad, b[i].facing_rad);
    EXPECT_EQ(a[i].face_size_m, 0.7);
    EXPECT_FALSE(a[i].wear.any());
    EXPECT_EQ(a[i].retro, 1.0);
    const SignInstance& s = b[i];
    EXPECT_GE(s.face_size_m, 0.6);
    EXPECT_LE(s.face_size_m, 0.9);
    EXPECT_LE(std::abs(s.tilt_rad), 4.0 * kPi / 180.0 + 1e-12);
    EXPECT_GE(s.fade, 0.0);
    EXPECT_LE(s.fade, 0.5);
    EXPECT_GE(s.wear.rim_dark, 0.2);
    EXPECT_LE(s.wear.rim_dark, 1.0);
    EXPECT_LE(s.wear.grime, 0.6);
    EXPECT_LE(s.bend_rad, 20.0 * kPi / 180.0 + 1e-12);
    EXPECT_GE(s.retro, 0.5);
    EXPECT_LE(s.retro, 2.0);
    stickers.insert(s.wear.stickers);
    hue_lo = std::min(hue_lo, s.wear.hue_shift_deg);
    hue_hi = std::max(hue_hi, s.wear.hue_shift_deg);
  }
  EXPECT_EQ(stickers, (std::set<int>{1, 2, 3}));  // every count of the range, none outside
  EXPECT_LT(hue_lo, -25.0);                       // spread over the range
  EXPECT_GT(hue_hi, 25.0);
  // Deterministic.
  const auto again = placeSigns(net, worn);
  for (std::size_t i = 0; i < b.size(); ++i) {
    EXPECT_EQ(again[i].wear.hue_shift_deg, b[i].wear.hue_shift_deg);
    EXPECT_EQ(again[i].face_size_m, b[i].face_size_m);
  }
}

TEST(Scatter, PlacementRangesReplaceTheFixedOnes) {
  const RoadNetwork net = straightRoad(5000.0);
  Scenario sc = scatterScenario(25.0);
  sc.scatter.lateral_offset_m = {2.0, 3.0};
  sc.scatter.mount_height_m = 1.5;  // fixed
  sc.scatter.yaw_deg = {10.0, 20.0};
  const auto signs = placeSigns(net, sc);
  ASSERT_GT(signs.size(), 150u);
  for (const SignInstance& s : signs) {
    EXPECT_GE(-s.face_centre_m.y(), 3.5 + 2.0 - 1e-9);
    EXPECT_LE(-s.face_centre_m.y(), 3.5 + 3.0 + 1e-9);
    EXPECT_NEAR(s.face_centre_m.z(), 1.5, 1e-9);
    const double yaw = angleDiff(s.facing_rad, kPi);
    EXPECT_GE(yaw, 10.0 * kPi / 180.0 - 1e-9);
    EXPECT_LE(yaw, 20.0 * kPi / 180.0 + 1e-9);
  }
}

TEST(Scenery, ShoulderMovesTheRoadsideOutAndIsPavedAsRoad) {
  const RoadNetwork net = straightRoad(1000.0);
  Scenario sc = sceneryScenario(1.0, 1.0);
  sc.scenery.shoulder_m = 1.5;
  sc.signs = {placement("stop", "E0", 300.0, false, 0.8)};
  const auto signs = placeSigns(net, sc);
  // The sign's offset is measured from the shoulder's outer edge.
  EXPECT_NEAR(signs.at(0).face_centre_m.y(), -(3.5 + 1.5 + 0.8), 1e-9);
  const Scenery s = generateScenery(net, sc, signs);
  double shoulder_len = 0;
  for (const RoadsideStrip& strip : s.shoulders) {
    EXPECT_EQ(strip.height_m, 0.0);
    for (std::size_t i = 0; i < strip.left_m.size(); ++i) {
      const double a = std::abs(strip.left_m[i].y()), b = std::abs(strip.right_m[i].y());
      EXPECT_NEAR(std::min(a, b), 3.5, 1e-9);  // from the road's edge
      EXPECT_NEAR(std::max(a, b), 5.0, 1e-9);  // to the curb
    }
    shoulder_len += std::abs(strip.left_m.back().x() - strip.left_m.front().x());
  }
  EXPECT_GT(shoulder_len, 2 * 980.0);  // both sides, nearly the whole road
  for (const RoadsideStrip& strip : s.strips) {
    for (std::size_t i = 0; i < strip.left_m.size(); ++i) {
      const double inner = std::min(std::abs(strip.left_m[i].y()), std::abs(strip.right_m[i].y()));
      EXPECT_NEAR(inner, strip.kind == RoadsideStrip::Kind::kCurb ? 5.0 : 5.15, 1e-9);
    }
  }
  // Every object stands at least as far out as without the shoulder, lamps 1.5 m further.
  Scenario flat = sc;
  flat.scenery.shoulder_m = 0.0;
  const Scenery f = generateScenery(net, flat, placeSigns(net, flat));
  EXPECT_TRUE(f.shoulders.empty());
  double lamp_y = 0, flat_lamp_y = 0;
  for (const SceneryObject& o : s.objects) {
    if (o.kind == SceneryObject::Kind::kStreetLamp)
      lamp_y = std::max(lamp_y, std::abs(o.base_m.y()));
    if (o.kind == SceneryObject::Kind::kBuilding) {
      EXPECT_GT(std::abs(o.base_m.y()), 5.0 + 2.65);
    }
  }
  for (const SceneryObject& o : f.objects) {
    if (o.kind == SceneryObject::Kind::kStreetLamp)
      flat_lamp_y = std::max(flat_lamp_y, std::abs(o.base_m.y()));
  }
  EXPECT_NEAR(lamp_y - flat_lamp_y, 1.5, 1e-9);
}

// The golden fingerprints below were printed by this test (the EXPECT_EQ failure message) from
// the single-function generateScenery of commit a695163, before it was split into one function
// per kind of scenery; the split must keep every object, strip, order and random draw. Update
// them only for a deliberate change of the scenery.

TEST(SceneryFingerprint, StraightRoadWithSignsAndATunnel) {
  const RoadNetwork net = straightRoad(2000.0);
  Scenario sc = sceneryScenario(0.8, 0.7);
  sc.signs = {placement("speed_limit_50", "E0", 300.0),
              placement("speed_limit_50", "E0", 320.0, true)};
  TunnelSpec t;
  t.edge_id = "E0";
  t.start_m = 900;
  t.end_m = 1200;
  sc.tunnels = {t};
  const Scenery s = generateScenery(net, sc, placeSigns(net, sc));
  EXPECT_EQ(fingerprint(s),
            "buildings=141 trees=205 poles=38 lamps=48 curbs=2 sidewalks=4 strip_points=1482 "
            "tunnels=1 hash=183f002de85937a0");
}

TEST(SceneryFingerprint, CrossroadsAtFullDensity) {
  const RoadNetwork net = crossroads();
  Scenario sc = sceneryScenario(1.0, 1.0, {"WC", "CE"});
  sc.seed = 99;
  sc.scatter.spacing_m = 25.0;
  const Scenery s = generateScenery(net, sc, placeSigns(net, sc));
  EXPECT_EQ(fingerprint(s),
            "buildings=158 trees=287 poles=38 lamps=44 curbs=8 sidewalks=8 strip_points=1240 "
            "tunnels=0 hash=7446207a9f1273f7");
}

TEST(SceneryFingerprint, OneWayRoadWithAPaletteAndNoSidewalksOrLamps) {
  const RoadNetwork net =
      NetBuilder().edge("E0", "a", "b", {{0, 0, 0}, {800, 0, 0}}, 2, 3.0).build();
  Scenario sc = sceneryScenario(0.6, 0.9);
  sc.seed = 7;
  sc.scenery.sidewalks = false;
  sc.scenery.street_lamps = false;
  sc.scenery.building_colours = {{0.6f, 0.5f, 0.4f}, {0.3f, 0.3f, 0.35f}, {0.8f, 0.7f, 0.6f}};
  sc.scenery.building_min_height_m = 10.0;
  sc.scenery.building_max_height_m = 14.0;
  const Scenery s = generateScenery(net, sc, placeSigns(net, sc));
  EXPECT_EQ(fingerprint(s),
            "buildings=56 trees=134 poles=16 lamps=0 curbs=0 sidewalks=0 strip_points=0 tunnels=0 "
            "hash=daad6080220a697c");
}

TEST(SceneryFingerprint, LampsAtAShortSpacingOnATwoWayRoad) {
  const RoadNetwork net = straightRoad(600.0, 2);
  Scenario sc = sceneryScenario(0.3, 0.3);
  sc.seed = 4242;
  sc.scenery.lamp_spacing_m = 12.0;
  const Scenery s = generateScenery(net, sc, placeSigns(net, sc));
  EXPECT_EQ(fingerprint(s),
            "buildings=26 trees=31 poles=15 lamps=50 curbs=2 sidewalks=2 strip_points=484 "
            "tunnels=0 hash=55f270897ceaa352");
}

// ---------------------------------------------------------------------------------------------
// Tunnels

TEST(Tunnel, FollowsTheRoadCentreAndKeepsScenerySpaceFree) {
  const RoadNetwork net = straightRoad(2000.0);
  Scenario sc = sceneryScenario(1.0, 1.0);
  TunnelSpec t;
  t.edge_id = "E0";
  t.start_m = 100;
  t.end_m = 400;
  sc.tunnels = {t};
  const Scenery s = generateScenery(net, sc, placeSigns(net, sc));
  ASSERT_EQ(s.tunnels.size(), 1u);
  const TunnelGeometry& g = s.tunnels[0];
  // Along the shared centre (y = 0) of the two-way road, from 100 m to 400 m, in steps of at
  // most 5 m.
  ASSERT_GE(g.centre_m.size(), 61u);
  EXPECT_NEAR(g.centre_m.front().x(), 100.0, 1e-9);
  EXPECT_NEAR(g.centre_m.back().x(), 400.0, 1e-9);
  for (std::size_t i = 0; i < g.centre_m.size(); ++i) {
    EXPECT_NEAR(g.centre_m[i].y(), 0.0, 1e-9);
    EXPECT_NEAR(g.centre_m[i].z(), 0.0, 1e-9);
    if (i > 0) {
      EXPECT_GT(g.centre_m[i].x(), g.centre_m[i - 1].x());
      EXPECT_LE(g.centre_m[i].x() - g.centre_m[i - 1].x(), 5.0 + 1e-9);
    }
  }
  // Walls outside both lanes (3.5 m each side), but not far out.
  EXPECT_GT(g.half_width_m, 3.5 + 0.5);
  EXPECT_LT(g.half_width_m, 3.5 + 3.0);
  EXPECT_GT(g.height_m, 4.5);
  // No building or tree in or beside the tunnel, none of the sidewalk inside it.
  const double hw = g.half_width_m;
  int outside = 0;
  for (const SceneryObject& o : s.objects) {
    const auto fp = footprint(o);
    const std::vector<Vec2> shell = {{100, -hw - 3}, {400, -hw - 3}, {400, hw + 3}, {100, hw + 3}};
    EXPECT_GT(polygonDistance(fp, shell), 0.0)
        << kindName(o.kind) << " at " << o.base_m.transpose();
    if (o.kind == SceneryObject::Kind::kBuilding && o.base_m.x() > 500) ++outside;
  }
  EXPECT_GT(outside, 50);  // elsewhere the road is still built up
  for (const RoadsideStrip& strip : s.strips) {
    if (strip.kind != RoadsideStrip::Kind::kSidewalk) continue;
    for (const Vec3& p : strip.left_m) EXPECT_FALSE(p.x() > 101 && p.x() < 399) << p.transpose();
  }
}

TEST(Tunnel, ErrorsAreReportedAtTheTunnelItem) {
  const RoadNetwork net = straightRoad(500.0);
  Scenario sc = baseScenario();
  TunnelSpec ok;
  ok.edge_id = "E0";
  ok.start_m = 10;
  ok.end_m = 500;  // exactly the length: fine
  TunnelSpec bad = ok;
  bad.line = 31;
  bad.column = 5;

  bad.edge_id = "E7";
  sc.tunnels = {ok, bad};
  ScenarioError e = sceneryError(net, sc);
  EXPECT_EQ(e.file(), sc.source_file);
  EXPECT_EQ(e.line(), 31);
  EXPECT_EQ(e.column(), 5);
  EXPECT_EQ(e.field(), "tunnels[1].edge");
  EXPECT_NE(std::string(e.what()).find("unknown edge 'E7'"), std::string::npos);

  bad.edge_id = "E0";
  bad.end_m = 500.5;
  sc.tunnels = {ok, bad};
  e = sceneryError(net, sc);
  EXPECT_EQ(e.line(), 31);
  EXPECT_EQ(e.field(), "tunnels[1].end_m");
  EXPECT_NE(std::string(e.what()).find("<= the edge's length (500 m)"), std::string::npos)
      << e.what();

  bad.start_m = 600;
  bad.end_m = 700;
  sc.tunnels = {bad};
  e = sceneryError(net, sc);
  EXPECT_EQ(e.field(), "tunnels[0].start_m");
}

// ---------------------------------------------------------------------------------------------
// Cost

TEST(Scenery, TwoKilometresAtFullDensityTakeUnder50ms) {
  const RoadNetwork net = straightRoad(2000.0);
  Scenario sc = sceneryScenario(1.0, 1.0);
  sc.scatter.spacing_m = 30.0;
  const auto signs = placeSigns(net, sc);
  double best_ms = 1e300;
  std::size_t objects = 0;
  for (int run = 0; run < 3; ++run) {
    const auto t0 = std::chrono::steady_clock::now();
    const Scenery s = generateScenery(net, sc, signs);
    const auto t1 = std::chrono::steady_clock::now();
    best_ms = std::min(best_ms, std::chrono::duration<double, std::milli>(t1 - t0).count());
    objects = s.objects.size();
  }
  EXPECT_GT(objects, 300u);
  EXPECT_LT(best_ms, 50.0) << objects << " objects";
  std::cout << "generateScenery, 2 km, full density: " << best_ms << " ms, " << objects
            << " objects\n";
}

// ---------------------------------------------------------------------------------------------
// The scenario library: every file loads, its network builds, its route drives for the whole
// duration, and its world builds without breaking the rules. One SUMO session per test (ctest
// runs each in its own process).

std::vector<std::string> libraryScenarios() {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(ADES_SCENARIO_DIR)) {
    if (e.path().extension() == ".yaml") out.push_back(e.path().stem().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

class TempDir {
 public:
  TempDir() {
    char tmpl[] = "/tmp/ades_world_builder_XXXXXX";
    const char* p = ::mkdtemp(tmpl);
    if (p == nullptr) throw std::runtime_error("mkdtemp failed");
    path_ = p;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

class LibraryScenario : public testing::TestWithParam<std::string> {};

TEST_P(LibraryScenario, NetworkBuildsRouteDrivesAndWorldKeepsClear) {
  const Scenario sc = loadScenario(std::string(ADES_SCENARIO_DIR) + "/" + GetParam() + ".yaml");
  const TempDir dir;
  const std::string net_file = buildNetwork(sc.network, dir.path(), sc.seed);
  SumoOptions opt;
  opt.net_file = net_file;
  opt.seed = sc.seed;
  opt.step_length_s = std::max(sc.sumo_step_s, 0.01);  // the route check needs no 1 ms steps
  opt.continuous_lane_changes = usesContinuousLaneChanges(sc.ego);
  SumoSession sumo(opt);
  const RoadNetwork net = sumo.network();
  checkEgoManeuvers(net, sc);
  for (const std::string& id : sc.ego.route) {
    const EdgeGeometry* e = net.findEdge(id);
    ASSERT_NE(e, nullptr) << "route edge " << id;
    ASSERT_GT(static_cast<int>(e->lanes.size()), sc.ego.depart_lane) << id;
  }
  sumo.addEgo(sc.ego);
  // Without other traffic the ego is at its fastest: it must still be on its route at the end.
  sumo.stepTo(sc.duration_s);
  EXPECT_TRUE(sumo.egoActive()) << "the ego left the network before " << sc.duration_s << " s";

  const auto signs = placeSigns(net, sc);
  std::set<SignFamily> families;
  for (const auto& s : signs) families.insert(findSignClass(s.class_id)->family);
  EXPECT_EQ(families.size(), 4u) << "signs of all four families";
  const auto t0 = std::chrono::steady_clock::now();
  const Scenery scenery = generateScenery(net, sc, signs);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(ms, 200.0);
  EXPECT_EQ(scenery.tunnels.size(), sc.tunnels.size());
  if (sc.scenery.enabled) {
    EXPECT_FALSE(scenery.objects.empty());
  }
  expectSceneryKeepsClear(net, signs, scenery);
  std::cout << GetParam() << ": " << net.edges.size() << " edges, " << signs.size() << " signs, "
            << scenery.objects.size() << " objects, " << scenery.strips.size() << " strips, " << ms
            << " ms\n";
  std::cout << GetParam() << " scenery: " << fingerprint(scenery) << "\n";
}

INSTANTIATE_TEST_SUITE_P(Library, LibraryScenario, testing::ValuesIn(libraryScenarios()),
                         [](const testing::TestParamInfo<std::string>& i) { return i.param; });

// ---------------------------------------------------------------------------------------------
// Ego manoeuvres against the network

EgoManeuver maneuver(EgoManeuver::Action a, double at_s, int line) {
  EgoManeuver m;
  m.action = a;
  m.at_s = at_s;
  m.line = line;
  m.column = 7;
  return m;
}

TEST(CheckEgoManeuvers, LaneChangesMustStayOnTheRoutesLanes) {
  const RoadNetwork net = straightRoad(2000.0, 2);
  Scenario sc = baseScenario();
  EgoManeuver left = maneuver(EgoManeuver::Action::kChangeLane, 1.0, 11);
  left.lane_delta = 1;
  EgoManeuver right = left;
  right.lane_delta = -1;
  right.line = 12;
  sc.ego.maneuvers = {left, right, left};
  EXPECT_NO_THROW(checkEgoManeuvers(net, sc));
  sc.ego.maneuvers = {left, left};
  sc.ego.maneuvers[1].line = 12;
  try {
    checkEgoManeuvers(net, sc);
    FAIL() << "a change into a third lane of a two-lane road was accepted";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.file(), sc.source_file);
    EXPECT_EQ(e.line(), 12);
    EXPECT_EQ(e.column(), 7);
    EXPECT_EQ(e.field(), "ego.maneuvers[1].change_lane");
    EXPECT_NE(std::string(e.what()).find("the route's edges have 2 lanes, the ego would be in "
                                         "lane 2"),
              std::string::npos)
        << e.what();
  }
  // From lane 1 a single change to the left is already too many.
  sc.ego.depart_lane = 1;
  sc.ego.maneuvers = {left};
  EXPECT_THROW(checkEgoManeuvers(net, sc), ScenarioError);
}

TEST(CheckEgoManeuvers, DriftKeepsTheEgoInsideTheNarrowestLane) {
  const RoadNetwork net = straightRoad(2000.0, 1);  // 3.5 m lanes: |drift| <= 0.85 m
  Scenario sc = baseScenario();
  EgoManeuver d = maneuver(EgoManeuver::Action::kDrift, 2.0, 11);
  d.drift_m = -0.85;
  sc.ego.maneuvers = {d};
  EXPECT_NO_THROW(checkEgoManeuvers(net, sc));
  sc.ego.maneuvers[0].drift_m = 0.9;
  try {
    checkEgoManeuvers(net, sc);
    FAIL() << "a drift beyond the lane was accepted";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.field(), "ego.maneuvers[0].drift_m");
    EXPECT_NE(std::string(e.what()).find("expected a number in [-0.85, 0.85]"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace ades::sim
