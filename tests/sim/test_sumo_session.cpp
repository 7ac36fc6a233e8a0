// SumoSession against real SUMO runs on small plain-XML networks built with netconvert.
// Every test creates and destroys its own session (libsumo allows one per process).
#include "ades/sim/sumo_session.hpp"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "ades/sim/network_builder.hpp"

#include "temp_dir.hpp"

namespace ades::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kFrame = 1.0 / 29.97;  // s, one video frame
const std::string kNetworks = std::string(ADES_TEST_DATA_DIR) + "/networks/";

using test::TempDir;

/// Builds tests/sim/data/networks/<name>.{nod,edg}.xml into a fresh temp dir.
class Net {
 public:
  explicit Net(const std::string& name) {
    NetworkSpec spec;
    spec.kind = NetworkSpec::Kind::kPlainXml;
    spec.node_file = kNetworks + name + ".nod.xml";
    spec.edge_file = kNetworks + name + ".edg.xml";
    file_ = buildNetwork(spec, dir_.path(), 1);
  }
  const std::string& file() const { return file_; }
  SumoOptions options() const {
    SumoOptions o;
    o.net_file = file_;
    return o;
  }

 private:
  TempDir dir_;
  std::string file_;
};

EgoSpec ego(std::vector<std::string> route, double pos_m, double speed_mps, double max_mps,
            int lane = 0) {
  EgoSpec e;
  e.route = std::move(route);
  e.depart_pos_m = pos_m;
  e.depart_speed_mps = speed_mps;
  e.max_speed_mps = max_mps;
  e.depart_lane = lane;
  return e;
}

const LaneBoundary* findBoundary(const RoadNetwork& net, const std::string& id) {
  for (const auto& b : net.boundaries)
    if (b.id == id) return &b;
  return nullptr;
}

void expectContains(const std::string& text, const std::string& part) {
  EXPECT_NE(text.find(part), std::string::npos) << "'" << part << "' not in:\n" << text;
}

// ---------------------------------------------------------------------------------------------
// Driving

TEST(SumoSession, EgoCruisesAtItsMaxSpeedOnAStraightRoad) {
  const Net net("straight");
  SumoSession sumo(net.options());
  EXPECT_DOUBLE_EQ(sumo.time(), 0.0);
  sumo.addEgo(ego({"E0"}, 20.0, 10.0, 10.0));
  EXPECT_FALSE(sumo.egoActive());  // departs with the next SUMO step
  EXPECT_THROW(sumo.egoPose(), SumoError);

  sumo.stepTo(10.0);
  EXPECT_NEAR(sumo.time(), 10.0, 1e-9);
  ASSERT_TRUE(sumo.egoActive());
  const VehiclePose p = sumo.egoPose();
  // The ego enters at 20 m in the first 1 ms step (t = 0.001 s) and drives 10 m/s without
  // dawdling or a personal speed factor, so after 10 s its front bumper is at
  // 20 + 10 * (10 - 0.001) = 119.99 m exactly; 1 mm allows for float noise only. (With SUMO's
  // default driver - sigma 0.5, speed factor ~N(1, 0.1) - it would be off by metres.)
  EXPECT_NEAR(p.x_m, 119.99, 1e-3);
  EXPECT_NEAR(p.y_m, -1.75, 1e-6);  // centre of E0_0
  EXPECT_NEAR(p.z_m, 0.0, 1e-9);
  EXPECT_NEAR(p.heading_rad, 0.0, 1e-6);
  EXPECT_NEAR(p.slope_rad, 0.0, 1e-9);
  EXPECT_NEAR(p.speed_mps, 10.0, 1e-6);
  EXPECT_NEAR(p.lateral_offset_m, 0.0, 1e-6);
  EXPECT_EQ(p.lane_id, "E0_0");
  EXPECT_EQ(p.lane_index, 0);
  EXPECT_NEAR(p.time_s, 10.0, 1e-9);
}

TEST(SumoSession, WestboundHeadingIsPlusPi) {
  const Net net("straight");
  SumoSession sumo(net.options());
  sumo.addEgo(ego({"-E0"}, 20.0, 10.0, 10.0));
  sumo.stepTo(1.0);
  const VehiclePose p = sumo.egoPose();
  EXPECT_NEAR(p.x_m, 1000.0 - 20.0 - 10.0 * 0.999, 1e-3);
  EXPECT_NEAR(p.y_m, 1.75, 1e-6);
  // SUMO angle 270 deg -> 90 - 270 = -180 deg, normalised into (-pi, pi] as +pi.
  EXPECT_GT(p.heading_rad, 0.0);
  EXPECT_NEAR(p.heading_rad, kPi, 1e-6);
  EXPECT_EQ(p.lane_id, "-E0_0");
}

TEST(SumoSession, SpeedIsCappedByTheLaneLimit) {
  const Net net("straight");  // 13.89 m/s lanes
  SumoSession sumo(net.options());
  sumo.addEgo(ego({"E0"}, 20.0, 5.0, 30.0));
  sumo.stepTo(20.0);
  EXPECT_NEAR(sumo.egoPose().speed_mps, 13.89, 1e-3);
}

TEST(SumoSession, LShapedRouteTurnsFromEastToNorth) {
  const Net net("lshape");  // A(100,50) -> B(300,50) -> C(300,250)
  SumoSession sumo(net.options());
  sumo.addEgo(ego({"AB", "BC"}, 10.0, 10.0, 10.0));
  sumo.stepTo(kFrame);
  VehiclePose p = sumo.egoPose();
  EXPECT_NEAR(p.x_m, 100.0 + 10.0 + 10.0 * (0.034 - 0.001), 1e-3);  // netconvert kept x = 100
  EXPECT_NEAR(p.y_m, 50.0 - 1.75, 1e-6);
  EXPECT_NEAR(p.heading_rad, 0.0, 1e-6);
  EXPECT_EQ(p.lane_id, "AB_0");

  std::vector<double> headings;
  VehiclePose last = p;
  bool saw_internal_lane = false;
  for (int k = 2; k < 60 * 30 && sumo.egoActive(); ++k) {
    last = sumo.egoPose();
    headings.push_back(last.heading_rad);
    saw_internal_lane = saw_internal_lane || (!last.lane_id.empty() && last.lane_id[0] == ':');
    sumo.stepTo(k * kFrame);
  }
  EXPECT_FALSE(sumo.egoActive()) << "the ego should have reached C and left";
  EXPECT_THROW(sumo.egoPose(), SumoError);
  EXPECT_TRUE(saw_internal_lane);
  EXPECT_EQ(last.lane_id, "BC_0");
  EXPECT_NEAR(last.heading_rad, kPi / 2, 1e-6);
  EXPECT_NEAR(last.x_m, 300.0 + 1.75, 1e-3);  // right lane of the northbound edge
  EXPECT_GT(last.y_m, 200.0);
  // A left turn: the heading only grows, from 0 to pi/2.
  for (size_t i = 0; i < headings.size(); ++i) {
    EXPECT_GE(headings[i], -1e-6) << i;
    EXPECT_LE(headings[i], kPi / 2 + 1e-6) << i;
    if (i > 0) {
      EXPECT_GE(headings[i], headings[i - 1] - 1e-6) << i;
    }
  }
}

TEST(SumoSession, SlopeAndHeightOnAHill) {
  const Net net("hill");  // 1 km east, 50 m up
  SumoSession sumo(net.options());
  sumo.addEgo(ego({"E0"}, 20.0, 10.0, 10.0));
  sumo.stepTo(10.0);
  const VehiclePose p = sumo.egoPose();
  const double grade = std::atan(0.05);
  EXPECT_NEAR(p.slope_rad, grade, 1e-4);  // nose up positive
  // SUMO positions run along the 3D lane (1001.25 m long).
  EXPECT_NEAR(p.x_m, 119.99 * std::cos(grade), 1e-2);
  EXPECT_NEAR(p.z_m, 119.99 * std::sin(grade), 1e-2);
  const RoadNetwork road = sumo.network();
  const LaneGeometry* l = road.findLane("E0_0");
  ASSERT_NE(l, nullptr);
  EXPECT_NEAR(l->shape.front().z(), 0.0, 1e-9);
  EXPECT_NEAR(l->shape.back().z(), 50.0, 1e-9);
}

// ---------------------------------------------------------------------------------------------
// Time

TEST(SumoSession, StepToAdvancesToTheFirstSumoStepAtOrAfterT) {
  const Net net("straight");
  SumoSession sumo(net.options());
  sumo.addEgo(ego({"E0"}, 20.0, 10.0, 10.0));
  sumo.stepTo(0.0);
  EXPECT_DOUBLE_EQ(sumo.time(), 0.0);  // nothing to do (libsumo's step(0) would take a step)
  for (int k = 1; k <= 290; ++k) {     // up to 9.68 s
    const double t = k * kFrame;
    sumo.stepTo(t);
    const double now = sumo.time();
    ASSERT_GE(now, t - 1e-9) << k;  // SUMO alone would stop at round(t) < t, e.g. 0.033 s
    ASSERT_LT(now, t + 0.001) << k;
    ASSERT_NEAR(now * 1000.0, std::round(now * 1000.0), 1e-6) << k;  // whole milliseconds
  }
  sumo.stepTo(10.0);
  EXPECT_NEAR(sumo.time(), 10.0, 1e-9);  // exact millisecond times are not rounded up
  sumo.stepTo(10.0);
  EXPECT_NEAR(sumo.time(), 10.0, 1e-9);
  sumo.stepTo(5.0);  // the past: no-op
  EXPECT_NEAR(sumo.time(), 10.0, 1e-9);
  EXPECT_THROW(sumo.stepTo(std::nan("")), SumoError);
}

TEST(SumoSession, StepToWithACoarserStepLength) {
  const Net net("straight");
  SumoOptions o = net.options();
  o.step_length_s = 0.01;
  SumoSession sumo(o);
  sumo.stepTo(kFrame);  // 0.0334 s -> 0.04 s
  EXPECT_NEAR(sumo.time(), 0.04, 1e-9);
  sumo.stepTo(2 * kFrame);  // 0.0667 s -> 0.07 s
  EXPECT_NEAR(sumo.time(), 0.07, 1e-9);
}

TEST(SumoSession, CostOfOneFrameInterval) {
  const Net net("straight");
  SumoSession sumo(net.options());
  sumo.addEgo(ego({"E0"}, 20.0, 10.0, 10.0));
  sumo.stepTo(kFrame);
  const int frames = 2500;  // 83 s of driving; the ego stays on the 1 km road throughout
  const auto start = std::chrono::steady_clock::now();
  for (int k = 2; k < frames + 2; ++k) sumo.stepTo(k * kFrame);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_TRUE(sumo.egoActive());
  const double us_per_frame = seconds / frames * 1e6;
  std::cout << "stepTo of one frame interval (33.37 ms = 33-34 SUMO steps of 1 ms): "
            << us_per_frame << " us\n";
  RecordProperty("us_per_frame", std::to_string(us_per_frame));
  // ~50 us expected; 2 ms per frame would mean something pathological (e.g. a syscall per step).
  EXPECT_LT(us_per_frame, 2000.0);
}

// ---------------------------------------------------------------------------------------------
// Network geometry

TEST(SumoSession, NetworkOfATwoWayRoad) {
  const Net net("straight");
  SumoSession sumo(net.options());
  const RoadNetwork road = sumo.network();

  ASSERT_EQ(road.lanes.size(), 2u);  // internal lanes are left out
  const LaneGeometry* east = road.findLane("E0_0");
  const LaneGeometry* west = road.findLane("-E0_0");
  ASSERT_NE(east, nullptr);
  ASSERT_NE(west, nullptr);
  EXPECT_EQ(east->edge_id, "E0");
  EXPECT_EQ(east->index, 0);
  EXPECT_DOUBLE_EQ(east->width_m, 3.5);
  EXPECT_DOUBLE_EQ(west->width_m, 3.5);
  ASSERT_EQ(east->shape.size(), 2u);
  EXPECT_NEAR(east->shape.front().x(), 0.0, 1e-9);
  EXPECT_NEAR(east->shape.front().y(), -1.75, 1e-9);
  EXPECT_NEAR(east->shape.back().x(), 1000.0, 1e-9);
  EXPECT_NEAR(east->shape.back().y(), -1.75, 1e-9);
  EXPECT_NEAR(east->shape.back().z(), 0.0, 1e-9);
  EXPECT_NEAR(west->shape.front().x(), 1000.0, 1e-9);
  EXPECT_NEAR(west->shape.front().y(), 1.75, 1e-9);
  EXPECT_NEAR(west->shape.back().x(), 0.0, 1e-9);
  EXPECT_TRUE(east->left_neighbour.empty());
  EXPECT_TRUE(east->right_neighbour.empty());

  ASSERT_EQ(road.edges.size(), 2u);
  const EdgeGeometry* e0 = road.findEdge("E0");
  const EdgeGeometry* e1 = road.findEdge("-E0");
  ASSERT_NE(e0, nullptr);
  ASSERT_NE(e1, nullptr);
  EXPECT_EQ(e0->from_junction, "J0");
  EXPECT_EQ(e0->to_junction, "J1");
  EXPECT_EQ(e1->from_junction, "J1");
  EXPECT_EQ(e1->to_junction, "J0");
  ASSERT_EQ(e0->lanes.size(), 1u);
  EXPECT_EQ(road.lanes.at(static_cast<size_t>(e0->lanes[0])).id, "E0_0");
  EXPECT_EQ(e0->opposite_edge, "-E0");
  EXPECT_EQ(e1->opposite_edge, "E0");

  ASSERT_EQ(road.junctions.size(), 2u);
  for (const auto& j : road.junctions) {
    EXPECT_TRUE(j.id == "J0" || j.id == "J1") << j.id;
    EXPECT_FALSE(j.shape.empty());
    for (const auto& q : j.shape) EXPECT_NEAR(q.z(), 0.0, 1e-9);  // "no z" becomes 0
  }

  // One solid border per side and one centre line (emitted by "-E0", which sorts first).
  ASSERT_EQ(road.boundaries.size(), 3u);
  int solid = 0, centre = 0;
  for (const auto& b : road.boundaries) {
    solid += b.type == MarkingType::kSolid;
    centre += b.type == MarkingType::kCentre;
  }
  EXPECT_EQ(solid, 2);
  EXPECT_EQ(centre, 1);
  const LaneBoundary* c = findBoundary(road, "-E0:1");
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->type, MarkingType::kCentre);
  EXPECT_EQ(c->right_lane, "-E0_0");
  EXPECT_EQ(c->left_lane, "E0_0");
  for (const auto& q : c->polyline) EXPECT_NEAR(q.y(), 0.0, 1e-9);
  const LaneBoundary* south = findBoundary(road, "E0:0");
  ASSERT_NE(south, nullptr);
  EXPECT_EQ(south->type, MarkingType::kSolid);
  EXPECT_EQ(south->left_lane, "E0_0");
  EXPECT_EQ(south->right_lane, "");
  for (const auto& q : south->polyline) EXPECT_NEAR(q.y(), -3.5, 1e-9);
  const LaneBoundary* north = findBoundary(road, "-E0:0");
  ASSERT_NE(north, nullptr);
  EXPECT_EQ(north->type, MarkingType::kSolid);
  EXPECT_EQ(north->left_lane, "-E0_0");
  for (const auto& q : north->polyline) EXPECT_NEAR(q.y(), 3.5, 1e-9);
}

TEST(SumoSession, NetworkOfATwoLaneOneWayEdge) {
  const Net net("oneway2");
  SumoSession sumo(net.options());
  const RoadNetwork road = sumo.network();
  ASSERT_EQ(road.lanes.size(), 2u);
  ASSERT_EQ(road.edges.size(), 1u);
  const EdgeGeometry& e = road.edges[0];
  EXPECT_EQ(e.id, "E0");
  EXPECT_EQ(e.opposite_edge, "");
  ASSERT_EQ(e.lanes.size(), 2u);
  const LaneGeometry& right = road.lanes.at(static_cast<size_t>(e.lanes[0]));
  const LaneGeometry& left = road.lanes.at(static_cast<size_t>(e.lanes[1]));
  EXPECT_EQ(right.id, "E0_0");
  EXPECT_EQ(left.id, "E0_1");
  EXPECT_EQ(right.index, 0);
  EXPECT_EQ(left.index, 1);
  EXPECT_EQ(right.left_neighbour, "E0_1");
  EXPECT_EQ(right.right_neighbour, "");
  EXPECT_EQ(left.right_neighbour, "E0_0");
  EXPECT_EQ(left.left_neighbour, "");
  EXPECT_NEAR(right.shape.front().y(), -5.25, 1e-9);
  EXPECT_NEAR(left.shape.front().y(), -1.75, 1e-9);

  ASSERT_EQ(road.boundaries.size(), 3u);
  const struct {
    const char* id;
    MarkingType type;
    const char* left_lane;
    const char* right_lane;
    double y;
  } expected[] = {{"E0:0", MarkingType::kSolid, "E0_0", "", -7.0},
                  {"E0:1", MarkingType::kDashed, "E0_1", "E0_0", -3.5},
                  {"E0:2", MarkingType::kSolid, "", "E0_1", 0.0}};
  for (const auto& x : expected) {
    const LaneBoundary* b = findBoundary(road, x.id);
    ASSERT_NE(b, nullptr) << x.id;
    EXPECT_EQ(b->type, x.type) << x.id;
    EXPECT_EQ(b->edge_id, "E0");
    EXPECT_EQ(b->left_lane, x.left_lane) << x.id;
    EXPECT_EQ(b->right_lane, x.right_lane) << x.id;
    ASSERT_EQ(b->polyline.size(), 2u);
    EXPECT_NEAR(b->polyline.front().x(), 0.0, 1e-9) << x.id;
    EXPECT_NEAR(b->polyline.back().x(), 500.0, 1e-9) << x.id;
    for (const auto& q : b->polyline) EXPECT_NEAR(q.y(), x.y, 1e-9) << x.id;
  }
}

TEST(SumoSession, DepartLaneSelectsTheLane) {
  const Net net("oneway2");
  SumoSession sumo(net.options());
  sumo.addEgo(ego({"E0"}, 20.0, 10.0, 10.0, 1));
  sumo.stepTo(1.0);
  const VehiclePose p = sumo.egoPose();
  EXPECT_EQ(p.lane_id, "E0_1");
  EXPECT_EQ(p.lane_index, 1);
  EXPECT_NEAR(p.y_m, -1.75, 1e-6);
}

// ---------------------------------------------------------------------------------------------
// Ego manoeuvres

EgoManeuver changeLane(double at_s, int delta, double duration_s) {
  EgoManeuver m;
  m.action = EgoManeuver::Action::kChangeLane;
  m.at_s = at_s;
  m.lane_delta = delta;
  m.duration_s = duration_s;
  return m;
}

EgoManeuver drift(double at_s, double drift_m, double duration_s) {
  EgoManeuver m;
  m.action = EgoManeuver::Action::kDrift;
  m.at_s = at_s;
  m.drift_m = drift_m;
  m.duration_s = duration_s;
  return m;
}

EgoManeuver speed(double at_s, double speed_mps, double accel_duration_s) {
  EgoManeuver m;
  m.action = EgoManeuver::Action::kSpeed;
  m.at_s = at_s;
  m.speed_mps = speed_mps;
  m.accel_duration_s = accel_duration_s;
  return m;
}

SumoOptions continuous(const Net& net) {
  SumoOptions o = net.options();
  o.continuous_lane_changes = true;
  return o;
}

/// Poses every frame from the ego's first step on the road (t0) until t0 + seconds.
std::vector<VehiclePose> drive(SumoSession& sumo, double seconds) {
  sumo.stepTo(0.001);
  EXPECT_TRUE(sumo.egoActive());
  const double t0 = sumo.time();
  std::vector<VehiclePose> out;
  for (long k = 0; k * kFrame <= seconds + 1e-9; ++k) {
    sumo.stepTo(t0 + k * kFrame);
    out.push_back(sumo.egoPose());
  }
  return out;
}

TEST(SumoSession, LaneChangeLeftAndBackFollowsLaneAndOffset) {
  const Net net("oneway2");  // E0: lane 0 at y = -5.25, lane 1 at y = -1.75, 3.5 m wide
  SumoSession sumo(continuous(net));
  EgoSpec e = ego({"E0"}, 20.0, 10.0, 10.0);
  e.maneuvers = {changeLane(1.0, +1, 2.0), changeLane(6.0, -1, 3.5)};
  sumo.addEgo(e);
  const std::vector<VehiclePose> poses = drive(sumo, 11.0);
  const double t0 = poses.front().time_s;
  int switches = 0;
  for (size_t k = 0; k < poses.size(); ++k) {
    const VehiclePose& p = poses[k];
    const double t = p.time_s - t0;
    if (k > 0 && p.lane_index != poses[k - 1].lane_index) ++switches;
    // Where the ego should be: a constant lateral speed of 3.5 m / duration in each change.
    double y = -5.25;
    if (t >= 1.0 && t < 3.0) y = -5.25 + 3.5 * (t - 1.0) / 2.0;
    if (t >= 3.0 && t < 6.0) y = -1.75;
    if (t >= 6.0 && t < 9.5) y = -1.75 - 3.5 * (t - 6.0) / 3.5;
    EXPECT_NEAR(p.y_m, y, 0.02) << "t " << t;
    // The lane is the one under the ego's centre, the offset measured from its centre.
    const int lane = p.y_m < -3.5 ? 0 : 1;
    if (std::abs(p.y_m + 3.5) > 0.02) {
      EXPECT_EQ(p.lane_index, lane) << "t " << t;
      EXPECT_EQ(p.lane_id, "E0_" + std::to_string(lane)) << "t " << t;
    }
    EXPECT_NEAR(p.lateral_offset_m, p.y_m - (p.lane_index == 0 ? -5.25 : -1.75), 1e-6) << "t " << t;
  }
  EXPECT_EQ(switches, 2);
  // Nothing took the ego back to the right between the changes (SUMO's keep-right rule would).
  for (const VehiclePose& p : poses) {
    const double t = p.time_s - t0;
    if (t > 3.05 && t < 6.0) {
      EXPECT_EQ(p.lane_index, 1) << "t " << t;
    }
  }
}

TEST(SumoSession, ACommandedChangeIsNotUndoneByTheKeepRightRule) {
  // With SUMO's default lane-change mode the ego is back in lane 0 about 7 s after a change
  // to the left (keep right, measured); with the session's mode it stays.
  const Net net("oneway2");
  SumoSession sumo(continuous(net));
  EgoSpec e = ego({"E0"}, 20.0, 10.0, 10.0);
  e.maneuvers = {changeLane(1.0, +1, 2.0)};
  sumo.addEgo(e);
  const std::vector<VehiclePose> poses = drive(sumo, 20.0);
  const double t0 = poses.front().time_s;
  for (const VehiclePose& p : poses) {
    const double t = p.time_s - t0;
    if (t > 3.05) {
      ASSERT_EQ(p.lane_index, 1) << "t " << t;
      EXPECT_NEAR(p.y_m, -1.75, 1e-6) << "t " << t;
    }
  }
}

TEST(SumoSession, ManeuversLandOnTheSameStepHoweverTimeIsSliced) {
  const Net net("oneway2");
  EgoSpec e = ego({"E0"}, 20.0, 10.0, 10.0);
  e.maneuvers = {changeLane(0.5, +1, 1.7), drift(1.234, -0.5, 0.8), speed(2.0, 6.0, 1.5)};
  VehiclePose by_frames, at_once;
  {
    SumoSession sumo(continuous(net));
    sumo.addEgo(e);
    by_frames = drive(sumo, 120 * kFrame).back();
  }
  {
    SumoSession sumo(continuous(net));
    sumo.addEgo(e);
    sumo.stepTo(0.001);
    const double t0 = sumo.time();
    sumo.stepTo(t0 + 1.3);
    sumo.stepTo(t0 + 120 * kFrame);
    at_once = sumo.egoPose();
  }
  EXPECT_EQ(by_frames.time_s, at_once.time_s);
  EXPECT_EQ(by_frames.x_m, at_once.x_m);
  EXPECT_EQ(by_frames.y_m, at_once.y_m);
  EXPECT_EQ(by_frames.speed_mps, at_once.speed_mps);
  EXPECT_EQ(by_frames.lateral_offset_m, at_once.lateral_offset_m);
  EXPECT_EQ(by_frames.lane_index, 1);
}

TEST(SumoSession, DriftMovesTheEgoInsideItsLane) {
  const Net net("oneway2");
  SumoSession sumo(net.options());  // no lane change: no continuous model needed
  EgoSpec e = ego({"E0"}, 20.0, 10.0, 10.0);
  e.maneuvers = {drift(1.0, 0.6, 2.0), drift(5.0, 0.0, 1.0)};
  sumo.addEgo(e);
  const std::vector<VehiclePose> poses = drive(sumo, 7.0);
  const double t0 = poses.front().time_s;
  for (const VehiclePose& p : poses) {
    const double t = p.time_s - t0;
    double off = 0.0;
    if (t >= 1.0 && t < 3.0) off = 0.6 * (t - 1.0) / 2.0;
    if (t >= 3.0 && t < 5.0) off = 0.6;
    if (t >= 5.0 && t < 6.0) off = 0.6 * (1.0 - (t - 5.0));
    EXPECT_NEAR(p.lateral_offset_m, off, 0.002) << "t " << t;
    EXPECT_NEAR(p.y_m, -5.25 + off, 0.002) << "t " << t;
    EXPECT_EQ(p.lane_index, 0) << "t " << t;
    EXPECT_NEAR(p.heading_rad, 0.0, 1e-9);
  }
}

TEST(SumoSession, SpeedChangesRampAndHold) {
  const Net net("oneway2");
  SumoSession sumo(net.options());
  EgoSpec e = ego({"E0"}, 20.0, 10.0, 10.0);
  e.maneuvers = {speed(1.0, 5.0, 2.0), speed(6.0, 8.0, 0.0)};
  sumo.addEgo(e);
  const std::vector<VehiclePose> poses = drive(sumo, 12.0);
  const double t0 = poses.front().time_s;
  for (const VehiclePose& p : poses) {
    const double t = p.time_s - t0;
    if (t < 0.99) {
      EXPECT_NEAR(p.speed_mps, 10.0, 1e-6) << "t " << t;
    }
    if (t > 1.0 && t < 3.0) {
      EXPECT_NEAR(p.speed_mps, 10.0 - 2.5 * (t - 1.0), 0.05) << "t " << t;
    }
    if (t > 3.05 && t < 6.0) {
      EXPECT_NEAR(p.speed_mps, 5.0, 1e-6) << "t " << t;
    }
    // setSpeed without a ramp: the driver's own acceleration (2.6 m/s^2 default), then held.
    if (t > 8.0) {
      EXPECT_NEAR(p.speed_mps, 8.0, 1e-6) << "t " << t;
    }
  }
}

TEST(SumoSession, ManeuverErrorsAreSumoErrors) {
  const Net net("oneway2");
  {
    // A change to a lane that does not exist: reported when it is due.
    SumoSession sumo(continuous(net));
    EgoSpec e = ego({"E0"}, 20.0, 10.0, 10.0, 1);
    e.maneuvers = {changeLane(0.5, +1, 2.0)};
    sumo.addEgo(e);
    sumo.stepTo(0.3);
    try {
      sumo.stepTo(1.0);
      FAIL() << "no exception";
    } catch (const SumoError& x) {
      expectContains(x.what(), "ego.maneuvers[0] (change_lane left at 0.5 s)");
      expectContains(x.what(), "edge 'E0' has no lane to the left of the ego's lane 1 (2 lanes)");
    }
  }
  {
    SumoSession sumo(net.options());
    EgoSpec e = ego({"E0"}, 20.0, 10.0, 10.0);
    e.maneuvers = {changeLane(0.5, +1, 2.0)};
    try {
      sumo.addEgo(e);
      FAIL() << "no exception";
    } catch (const SumoError& x) {
      expectContains(x.what(), "continuous_lane_changes");
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Failures: SumoError with SUMO's message, and the process carries on

TEST(SumoSession, MissingNetFileIsSumoError) {
  SumoOptions o;
  o.net_file = "/nonexistent/dir/missing.net.xml";
  try {
    SumoSession sumo(o);
    FAIL() << "no exception";
  } catch (const SumoError& e) {
    expectContains(e.what(), "/nonexistent/dir/missing.net.xml");
    expectContains(e.what(), "is not accessible");  // SUMO's own words, from its stderr
  }
  // The failed session released libsumo: a good one loads now.
  const Net net("straight");
  SumoSession sumo(net.options());
  EXPECT_EQ(sumo.network().lanes.size(), 2u);
}

TEST(SumoSession, CorruptNetFileIsSumoError) {
  SumoOptions o;
  o.net_file = kNetworks + "corrupt.net.xml";
  try {
    SumoSession sumo(o);
    FAIL() << "no exception";
  } catch (const SumoError& e) {
    expectContains(e.what(), "corrupt.net.xml");
    expectContains(e.what(), "attribute value expected");  // SUMO's XML parser
  }
  const Net net("straight");
  SumoSession sumo(net.options());
  sumo.addEgo(ego({"E0"}, 20.0, 10.0, 10.0));
  sumo.stepTo(1.0);
  EXPECT_TRUE(sumo.egoActive());
}

TEST(SumoSession, BadOptionsAreSumoErrors) {
  const Net net("straight");
  SumoOptions o = net.options();
  o.extra_args = {"--no-such-option", "1"};
  try {
    SumoSession sumo(o);
    FAIL() << "no exception";
  } catch (const SumoError& e) {
    expectContains(e.what(), "No option with the name 'no-such-option' exists.");
  }
  o.extra_args = {"--version"};  // libsumo prints the version and returns without loading
  EXPECT_THROW(SumoSession{o}, SumoError);
  o.extra_args.clear();
  o.step_length_s = 0.0;
  EXPECT_THROW(SumoSession{o}, SumoError);
  o = net.options();
  o.net_file.clear();
  EXPECT_THROW(SumoSession{o}, SumoError);
  SumoSession sumo(net.options());  // still usable
  EXPECT_DOUBLE_EQ(sumo.time(), 0.0);
}

TEST(SumoSession, SecondLiveSessionThrows) {
  const Net net("straight");
  auto first = std::make_unique<SumoSession>(net.options());
  try {
    SumoSession second(net.options());
    FAIL() << "no exception";
  } catch (const SumoError& e) {
    expectContains(e.what(), "already live");
  }
  first->stepTo(1.0);  // the first session was not disturbed
  EXPECT_NEAR(first->time(), 1.0, 1e-9);
  first.reset();
  SumoSession third(net.options());  // freed by the destructor
  EXPECT_DOUBLE_EQ(third.time(), 0.0);
}

TEST(SumoSession, BadEgoRoutesAreSumoErrors) {
  const Net net("straight");
  SumoSession sumo(net.options());
  try {
    sumo.addEgo(ego({"E0", "nope"}, 20.0, 10.0, 10.0));
    FAIL() << "no exception";
  } catch (const SumoError& e) {
    expectContains(e.what(), "unknown edge 'nope'");
  }
  try {
    // E0 -> -E0 would be a U-turn, and the network was built with --no-turnarounds.
    sumo.addEgo(ego({"E0", "-E0"}, 20.0, 10.0, 10.0));
    FAIL() << "no exception";
  } catch (const SumoError& e) {
    expectContains(e.what(), "disconnected");
    expectContains(e.what(), "'E0' to edge '-E0'");
  }
  EXPECT_THROW(sumo.addEgo(ego({}, 20.0, 10.0, 10.0)), SumoError);
  EXPECT_THROW(sumo.addEgo(ego({"E0"}, 20.0, 10.0, 10.0, 1)), SumoError);  // one lane only
  EXPECT_THROW(sumo.addEgo(ego({"E0"}, 20.0, 10.0, 10.0, -1)), SumoError);
  EXPECT_THROW(sumo.addEgo(ego({"E0"}, 1500.0, 10.0, 10.0)), SumoError);  // past the end
  EXPECT_THROW(sumo.addEgo(ego({"E0"}, 20.0, 12.0, 10.0)), SumoError);    // faster than max
  EXPECT_THROW(sumo.addEgo(ego({"E0"}, 20.0, 0.0, 0.0)), SumoError);
  // None of that left anything behind: a good ego can still be added, once.
  sumo.addEgo(ego({"E0"}, 20.0, 10.0, 10.0));
  EXPECT_THROW(sumo.addEgo(ego({"E0"}, 20.0, 10.0, 10.0)), SumoError);
  sumo.stepTo(1.0);
  EXPECT_TRUE(sumo.egoActive());
}

TEST(SumoSession, EgoThatCannotBeInsertedIsSumoError) {
  const Net net("lshape");  // AB is 196 m long and ends in a left turn
  SumoSession sumo(net.options());
  // 1 m before the junction at 10 m/s it cannot slow down for the turn: SUMO drops the vehicle
  // and only prints why.
  sumo.addEgo(ego({"AB", "BC"}, 195.0, 10.0, 10.0));
  try {
    sumo.stepTo(1.0);
    FAIL() << "no exception";
  } catch (const SumoError& e) {
    expectContains(e.what(), "could not insert the ego");
    expectContains(e.what(), "Vehicle 'ego' will not be able to depart");
  }
  EXPECT_FALSE(sumo.egoActive());
}

}  // namespace
}  // namespace ades::sim
