// Other traffic in the SUMO session (SumoSession::addTraffic, vehicles()) on a netgenerate grid.
// Every test creates and destroys its own session (libsumo allows one per process).
#include <gtest/gtest.h>
#include <stdlib.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "ades/sim/network_builder.hpp"
#include "ades/sim/sumo_session.hpp"

#include "temp_dir.hpp"

namespace ades::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kFrame = 1.0 / 29.97;  // s, one video frame

using test::TempDir;

/// netgenerate grid: 4 x 4 junctions 150 m apart (A0..D3), two 3.2 m lanes per direction.
/// Edges are named by their junctions: A0B0 runs east along y = 0, A0A1 north along x = 0.
class Grid {
 public:
  Grid() {
    NetworkSpec spec;
    spec.kind = NetworkSpec::Kind::kNetgenerate;
    spec.netgenerate_type = "grid";
    spec.netgenerate_options = {
        {"grid.number", "4"}, {"grid.length", "150"}, {"default.lanenumber", "2"}};
    file_ = buildNetwork(spec, dir_.path(), 1);
  }
  SumoOptions options() const {
    SumoOptions o;
    o.net_file = file_;
    return o;
  }

 private:
  TempDir dir_;
  std::string file_;
};

EgoSpec eastboundEgo() {
  EgoSpec e;
  e.route = {"A0B0", "B0C0", "C0D0"};  // along the bottom row, 3 x 133 m of lane
  e.depart_pos_m = 20.0;
  e.depart_speed_mps = 10.0;
  e.max_speed_mps = 13.89;
  e.depart_lane = 0;
  return e;
}

TrafficSpec traffic(double per_km, double trucks = 0.1, double red = 0.15) {
  TrafficSpec t;
  t.vehicles_per_km = per_km;
  t.truck_fraction = trucks;
  t.red_fraction = red;
  return t;
}

/// Total length of the normal lanes (all of them open to cars on the grid), km.
double laneKm(const RoadNetwork& net) {
  double m = 0;
  for (const auto& l : net.lanes) {
    for (size_t i = 1; i < l.shape.size(); ++i) m += (l.shape[i] - l.shape[i - 1]).norm();
  }
  return m / 1000.0;
}

/// Steps frame by frame (as the harness does) from the session's time to t_s.
void runFrames(SumoSession& sumo, double t_s) {
  const int first = static_cast<int>(std::floor(sumo.time() / kFrame)) + 1;
  const int last = static_cast<int>(std::ceil(t_s / kFrame));
  for (int k = first; k <= last; ++k) sumo.stepTo(k * kFrame);
}

struct Projection {
  double distance_m = std::numeric_limits<double>::infinity();  ///< to the centreline
  double along_m = 0;                                           ///< from the lane start
  double heading_rad = 0;                                       ///< of the nearest segment
};

Projection project(const LaneGeometry& lane, const Eigen::Vector3d& p) {
  Projection best;
  double along = 0;
  for (size_t i = 1; i < lane.shape.size(); ++i) {
    const Eigen::Vector2d a = lane.shape[i - 1].head<2>();
    const Eigen::Vector2d b = lane.shape[i].head<2>();
    const Eigen::Vector2d d = b - a;
    const double len = d.norm();
    if (len <= 0) continue;
    const double s = std::clamp((p.head<2>() - a).dot(d) / (len * len), 0.0, 1.0);
    const double dist = (a + s * d - p.head<2>()).norm();
    if (dist < best.distance_m) {
      best.distance_m = dist;
      best.along_m = along + s * len;
      best.heading_rad = std::atan2(d.y(), d.x());
    }
    along += len;
  }
  return best;
}

/// Nearest normal lane.
std::pair<const LaneGeometry*, Projection> nearestLane(const RoadNetwork& net,
                                                       const Eigen::Vector3d& p) {
  std::pair<const LaneGeometry*, Projection> best{nullptr, Projection{}};
  for (const auto& l : net.lanes) {
    const Projection q = project(l, p);
    if (q.distance_m < best.second.distance_m) best = {&l, q};
  }
  return best;
}

bool insidePolygon(const std::vector<Eigen::Vector3d>& poly, const Eigen::Vector3d& p) {
  bool inside = false;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const double xi = poly[i].x(), yi = poly[i].y(), xj = poly[j].x(), yj = poly[j].y();
    if ((yi > p.y()) != (yj > p.y()) && p.x() < (xj - xi) * (p.y() - yi) / (yj - yi) + xi) {
      inside = !inside;
    }
  }
  return inside;
}

bool onAJunction(const RoadNetwork& net, const Eigen::Vector3d& p) {
  for (const auto& j : net.junctions)
    if (insidePolygon(j.shape, p)) return true;
  return false;
}

double angleDiff(double a, double b) {
  return std::abs(std::remainder(a - b, 2 * kPi));
}

bool isRed(const Rgb& c) {
  return c[0] > 0.5f && c[1] < 0.1f && c[2] < 0.1f;
}

// ---------------------------------------------------------------------------------------------

TEST(Traffic, KeepsAboutTheDensityAndStartsSpreadOut) {
  const Grid grid;
  SumoSession sumo(grid.options());
  const RoadNetwork net = sumo.network();
  const double km = laneKm(net);
  ASSERT_GT(km, 12.0);  // 96 lanes of 133 m
  const double target = 10.0 * km;
  sumo.addEgo(eastboundEgo());
  sumo.addTraffic(traffic(10.0), 7);
  EXPECT_TRUE(sumo.vehicles().empty());  // everything enters with the next steps

  sumo.stepTo(0.1);
  ASSERT_TRUE(sumo.egoActive());
  const Eigen::Vector3d ego(sumo.egoPose().x_m, sumo.egoPose().y_m, 0.0);
  std::vector<VehicleState> v = sumo.vehicles();
  // Already on the network at t = 0.1 s, at random positions along the edges (vehicles queued
  // at edge starts would all be within ~15 m of a lane start). The ones SUMO could not insert
  // at once were retried elsewhere in the next steps.
  std::cout << v.size() << " vehicles at t=0.1 s, target " << target << "\n";
  EXPECT_NEAR(static_cast<double>(v.size()), target, 0.05 * target);
  std::vector<double> along;
  for (const auto& x : v) {
    EXPECT_NE(x.id, "ego");
    // Nothing was inserted within 30 m of the ego (it and they moved < 1.5 m since).
    EXPECT_GT((x.front_m - ego).head<2>().norm(), 28.0) << x.id;
    const auto [lane, q] = nearestLane(net, x.front_m);
    ASSERT_NE(lane, nullptr);
    along.push_back(q.along_m);
  }
  std::sort(along.begin(), along.end());
  ASSERT_FALSE(along.empty());
  EXPECT_GT(along[along.size() / 2], 40.0) << "median distance from the lane start";
  EXPECT_GT(along[along.size() / 10], 10.0) << "10th percentile";

  for (const double t : {10.0, 30.0, 60.0}) {
    runFrames(sumo, t);
    v = sumo.vehicles();
    EXPECT_NEAR(static_cast<double>(v.size()), target, 0.3 * target) << "t=" << t;
    std::set<std::string> ids;
    for (const auto& x : v) {
      EXPECT_NE(x.id, "ego");
      EXPECT_TRUE(ids.insert(x.id).second) << "duplicate " << x.id;
    }
  }
}

TEST(Traffic, VehiclesKeepDrivingInsteadOfVanishing) {
  // Every grid edge continues somewhere (netgenerate adds turnarounds at the border), so a
  // vehicle reaching its destination gets a new one rather than disappearing mid network.
  const Grid grid;
  SumoSession sumo(grid.options());
  sumo.addTraffic(traffic(10.0), 9);
  std::set<std::string> before, seen;
  int vanished = 0;
  for (int s = 1; s <= 90; ++s) {
    runFrames(sumo, s);
    std::set<std::string> now;
    for (const auto& x : sumo.vehicles()) now.insert(x.id);
    for (const auto& id : before) vanished += now.count(id) == 0;
    seen.insert(now.begin(), now.end());
    before = std::move(now);
  }
  std::cout << seen.size() << " vehicles seen in 90 s, " << vanished << " vanished\n";
  ASSERT_GE(seen.size(), 100u);
  // Random routes on this grid are ~4 edges (~40 s) long: without new destinations nearly every
  // vehicle would have vanished by now.
  EXPECT_LT(vanished, static_cast<int>(seen.size() / 20));
}

TEST(Traffic, TwoWayRoadWithoutTurnarounds) {
  // 1 km, one lane each way, dead ends at both ends: vehicles drive to an end and leave, and
  // are replaced (not within 100 m of the ego).
  TempDir dir;
  NetworkSpec spec;
  spec.kind = NetworkSpec::Kind::kPlainXml;
  spec.node_file = std::string(ADES_TEST_DATA_DIR) + "/networks/straight.nod.xml";
  spec.edge_file = std::string(ADES_TEST_DATA_DIR) + "/networks/straight.edg.xml";
  SumoOptions o;
  o.net_file = buildNetwork(spec, dir.path(), 1);
  SumoSession sumo(o);
  EgoSpec e;
  e.route = {"E0"};
  e.depart_pos_m = 20.0;
  e.depart_speed_mps = 10.0;
  e.max_speed_mps = 10.0;
  sumo.addEgo(e);
  sumo.addTraffic(traffic(10.0), 1);  // 2 km of lane: 20 vehicles
  sumo.stepTo(kFrame);
  std::set<std::string> seen;
  for (const auto& x : sumo.vehicles()) seen.insert(x.id);
  int replacements = 0;
  for (int k = 2; k <= 90 * 30; ++k) {
    sumo.stepTo(k * kFrame);
    ASSERT_TRUE(sumo.egoActive());
    const VehiclePose ego = sumo.egoPose();
    const std::vector<VehicleState> v = sumo.vehicles();
    if (k % 300 == 0) {
      EXPECT_NEAR(static_cast<double>(v.size()), 20.0, 6.0) << "frame " << k;
    }
    for (const auto& x : v) {
      if (seen.insert(x.id).second) {
        // A replacement, seen in the frame it appeared: not right in front of the camera.
        ++replacements;
        EXPECT_GT(std::hypot(x.front_m.x() - ego.x_m, x.front_m.y() - ego.y_m), 98.0) << x.id;
      }
      if (x.front_m.y() < 0) {  // E0, eastbound
        ASSERT_NEAR(x.front_m.y(), -1.75, 1e-6) << x.id;
        ASSERT_NEAR(x.heading_rad, 0.0, 1e-6) << x.id;
      } else {  // -E0, westbound
        ASSERT_NEAR(x.front_m.y(), 1.75, 1e-6) << x.id;
        ASSERT_NEAR(x.heading_rad, kPi, 1e-6) << x.id;
      }
    }
  }
  EXPECT_GT(replacements, 10) << "vehicles that left at the ends were replaced";
  EXPECT_TRUE(sumo.egoActive());
}

TEST(Traffic, VehiclesStandOnLanesFacingAlongThem) {
  const Grid grid;
  SumoSession sumo(grid.options());
  const RoadNetwork net = sumo.network();
  sumo.addTraffic(traffic(10.0, 0.2), 3);
  int on_lanes = 0, on_junctions = 0, heading_checked = 0;
  for (const double t : {1.0, 5.0, 15.0, 30.0}) {
    runFrames(sumo, t);
    for (const auto& x : sumo.vehicles()) {
      EXPECT_NEAR(x.front_m.z(), 0.0, 1e-9);  // flat network
      const auto [lane, q] = nearestLane(net, x.front_m);
      ASSERT_NE(lane, nullptr);
      if (onAJunction(net, x.front_m)) {
        ++on_junctions;  // on an internal lane, which network() leaves out
        continue;
      }
      ++on_lanes;
      // SUMO keeps vehicles on the lane centre (no sublane model): far below the 3.2 m width.
      EXPECT_LT(q.distance_m, 0.05) << x.id << " t=" << t;
      // Once the whole body is on the lane, the vehicle faces along it.
      if (q.along_m > x.length_m + 1.0) {
        ++heading_checked;
        EXPECT_LT(angleDiff(x.heading_rad, q.heading_rad), 0.05)
            << x.id << " heading " << x.heading_rad << " lane " << lane->id;
      }
      EXPECT_GT(x.heading_rad, -kPi - 1e-9);
      EXPECT_LE(x.heading_rad, kPi + 1e-9);
    }
  }
  EXPECT_GT(on_lanes, 200);
  EXPECT_GT(heading_checked, 150);
  EXPECT_GT(on_junctions, 0);  // they do cross junctions
}

TEST(Traffic, RedShareFollowsRedFractionAndColoursStayPerVehicle) {
  const Grid grid;
  SumoOptions o = grid.options();
  o.step_length_s = 0.01;  // looks do not depend on it; 10x quicker with this many vehicles
  SumoSession sumo(o);
  sumo.addTraffic(traffic(40.0, 0.1, 0.5), 11);  // ~500 vehicles
  std::map<std::string, Rgb> colour;
  for (int s = 1; s <= 20; ++s) {
    runFrames(sumo, s);
    for (const auto& x : sumo.vehicles()) {
      const auto [it, fresh] = colour.emplace(x.id, x.colour);
      if (!fresh) {
        ASSERT_EQ(it->second, x.colour) << x.id << " changed colour at t=" << s;
      }
    }
  }
  ASSERT_GE(colour.size(), 400u);
  int red = 0;
  std::set<Rgb> others;
  for (const auto& [id, c] : colour) {
    if (isRed(c)) {
      ++red;
      EXPECT_NEAR(c[0], 0.7f, 0.08f) << id;
    } else {
      others.insert(c);
      for (const float ch : c) {
        EXPECT_GE(ch, 0.0f);
        EXPECT_LE(ch, 1.0f);
      }
    }
  }
  const double share = static_cast<double>(red) / static_cast<double>(colour.size());
  std::cout << colour.size() << " vehicles seen, red share " << share << "\n";
  EXPECT_NEAR(share, 0.5, 0.08);
  EXPECT_GE(others.size(), 5u) << "non-red bodies come from a palette with variation";
}

TEST(Traffic, NoRedBodiesWithRedFractionZero) {
  const Grid grid;
  SumoSession sumo(grid.options());
  sumo.addTraffic(traffic(10.0, 0.1, 0.0), 11);
  sumo.stepTo(5.0);
  const std::vector<VehicleState> v = sumo.vehicles();
  ASSERT_GE(v.size(), 50u);
  for (const auto& x : v) EXPECT_FALSE(isRed(x.colour)) << x.id;
}

TEST(Traffic, TrucksHaveTruckDimensions) {
  const Grid grid;
  SumoOptions o = grid.options();
  o.step_length_s = 0.01;
  SumoSession sumo(o);
  sumo.addTraffic(traffic(30.0, 0.3), 5);  // ~380 vehicles
  std::map<std::string, bool> kind;
  for (const double t : {1.0, 20.0}) {
    runFrames(sumo, t);
    for (const auto& x : sumo.vehicles()) {
      kind[x.id] = x.truck;
      if (x.truck) {
        EXPECT_DOUBLE_EQ(x.length_m, 10.0) << x.id;
        EXPECT_DOUBLE_EQ(x.width_m, 2.5) << x.id;
        EXPECT_DOUBLE_EQ(x.height_m, 3.2) << x.id;
      } else {
        EXPECT_DOUBLE_EQ(x.length_m, 4.5) << x.id;
        EXPECT_DOUBLE_EQ(x.width_m, 1.8) << x.id;
        EXPECT_DOUBLE_EQ(x.height_m, 1.5) << x.id;
      }
    }
  }
  ASSERT_GE(kind.size(), 300u);
  int trucks = 0;
  for (const auto& [id, truck] : kind) trucks += truck;
  EXPECT_NEAR(static_cast<double>(trucks) / static_cast<double>(kind.size()), 0.3, 0.1);
}

/// Traffic at the 600th frame (20.02 s).
std::vector<VehicleState> runTo20s(std::uint32_t seed, bool frames) {
  const Grid grid;
  SumoSession sumo(grid.options());
  sumo.addEgo(eastboundEgo());
  sumo.addTraffic(traffic(10.0, 0.2, 0.3), seed);
  if (frames) {
    runFrames(sumo, 600 * kFrame);
  } else {
    sumo.stepTo(0.5);  // other slices of the same time
    sumo.stepTo(7.3);
    sumo.stepTo(600 * kFrame);
  }
  EXPECT_NEAR(sumo.time(), 20.021, 1e-9);
  return sumo.vehicles();
}

void expectSame(const std::vector<VehicleState>& a, const std::vector<VehicleState>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].id, b[i].id);
    EXPECT_EQ(a[i].truck, b[i].truck) << a[i].id;
    EXPECT_EQ(a[i].front_m, b[i].front_m) << a[i].id;
    EXPECT_EQ(a[i].heading_rad, b[i].heading_rad) << a[i].id;
    EXPECT_EQ(a[i].length_m, b[i].length_m) << a[i].id;
    EXPECT_EQ(a[i].colour, b[i].colour) << a[i].id;
  }
}

TEST(Traffic, SameSeedSameTrafficAnotherSeedOther) {
  const std::vector<VehicleState> a = runTo20s(21, true);
  const std::vector<VehicleState> b = runTo20s(21, true);
  ASSERT_GE(a.size(), 50u);
  expectSame(a, b);
  // Top-ups happen at fixed SUMO times, so slicing time differently changes nothing.
  const std::vector<VehicleState> c = runTo20s(21, false);
  expectSame(a, c);

  const std::vector<VehicleState> d = runTo20s(22, true);
  std::map<std::string, Eigen::Vector3d> where;
  for (const auto& x : a) where[x.id] = x.front_m;
  int same = 0;
  for (const auto& x : d) {
    const auto it = where.find(x.id);
    same += it != where.end() && (it->second - x.front_m).norm() < 1e-6;
  }
  EXPECT_LT(same, 5) << "another seed gives other vehicles";
}

TEST(Traffic, ZeroDensityMeansNoTraffic) {
  const Grid grid;
  SumoSession sumo(grid.options());
  sumo.addEgo(eastboundEgo());
  sumo.addTraffic(traffic(0.0), 1);
  runFrames(sumo, 10.0);
  EXPECT_TRUE(sumo.egoActive());
  EXPECT_TRUE(sumo.vehicles().empty());
}

TEST(Traffic, BadSpecsAreSumoErrors) {
  const Grid grid;
  SumoSession sumo(grid.options());
  EXPECT_THROW(sumo.addTraffic(traffic(-1.0), 1), SumoError);
  EXPECT_THROW(sumo.addTraffic(traffic(std::nan("")), 1), SumoError);
  EXPECT_THROW(sumo.addTraffic(traffic(5.0, 1.5), 1), SumoError);
  EXPECT_THROW(sumo.addTraffic(traffic(5.0, 0.1, -0.1), 1), SumoError);
  sumo.addTraffic(traffic(5.0), 1);  // nothing was left behind by the rejected ones
  EXPECT_THROW(sumo.addTraffic(traffic(5.0), 1), SumoError);
  sumo.stepTo(1.0);
  EXPECT_FALSE(sumo.vehicles().empty());
}

TEST(Traffic, EgoStillDrivesItsRoute) {
  const Grid grid;
  SumoSession sumo(grid.options());
  sumo.addEgo(eastboundEgo());
  sumo.addTraffic(traffic(15.0), 2);
  sumo.stepTo(kFrame);
  double x = sumo.egoPose().x_m;
  const double x0 = x;
  double max_speed = 0;
  int frames = 1;
  for (; frames < 60 * 30 && sumo.egoActive(); ++frames) {
    const VehiclePose p = sumo.egoPose();
    EXPECT_GE(p.x_m, x - 1e-6) << "the ego drives east only, t=" << p.time_s;
    EXPECT_NEAR(p.heading_rad, 0.0, 1e-6);
    x = p.x_m;
    max_speed = std::max(max_speed, p.speed_mps);
    sumo.stepTo((frames + 1) * kFrame);
  }
  // Either it drove the whole 3-edge route and left, or it got well along it in 60 s.
  EXPECT_TRUE(!sumo.egoActive() || x > x0 + 250.0) << "x " << x << " after " << frames;
  EXPECT_GT(x, x0 + 250.0);
  EXPECT_GT(max_speed, 10.0);
}

/// Step cost per frame interval and vehicles() cost with about n vehicles on the grid.
void measure(int n) {
  const Grid grid;
  SumoSession sumo(grid.options());
  const double km = laneKm(sumo.network());
  sumo.addEgo(eastboundEgo());
  sumo.addTraffic(traffic(n / km), 4);
  runFrames(sumo, 2.0);
  const int frames = 600;  // 20 s
  double step_s = 0, vehicles_s = 0;
  size_t seen = 0;
  for (int k = 0; k < frames; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    sumo.stepTo(sumo.time() + kFrame);
    const auto t1 = std::chrono::steady_clock::now();
    const std::vector<VehicleState> v = sumo.vehicles();
    const auto t2 = std::chrono::steady_clock::now();
    seen += v.size();
    step_s += std::chrono::duration<double>(t1 - t0).count();
    vehicles_s += std::chrono::duration<double>(t2 - t1).count();
  }
  const double mean_n = static_cast<double>(seen) / frames;
  const double step_us = step_s / frames * 1e6;
  const double vehicles_us = vehicles_s / frames * 1e6;
  std::cout << "~" << n << " vehicles (mean " << mean_n << "): stepTo per frame " << step_us
            << " us, vehicles() " << vehicles_us << " us (" << vehicles_us / mean_n
            << " us per vehicle)\n";
  ::testing::Test::RecordProperty("step_us_" + std::to_string(n), std::to_string(step_us));
  ::testing::Test::RecordProperty("vehicles_us_" + std::to_string(n), std::to_string(vehicles_us));
  EXPECT_NEAR(mean_n, n, 0.3 * n);
  // Loose bounds on a shared machine: both are meant to be far below a 33 ms frame.
  EXPECT_LT(step_us, 20000.0);
  EXPECT_LT(vehicles_us, 2000.0);
}

TEST(Traffic, CostWith30Vehicles) {
  measure(30);
}
TEST(Traffic, CostWith100Vehicles) {
  measure(100);
}

}  // namespace
}  // namespace ades::sim
