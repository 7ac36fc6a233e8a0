#pragma once
// Hand-built two-way roads: straight ones along +x, one or two 3.5 m lanes each way, 2 km
// long, and one lane each way along any drawn centreline (curves, grades).
#include <cmath>
#include <vector>

#include "ades/sim/road_network.hpp"

namespace ades::testing {

inline sim::RoadNetwork straightTwoWayRoad(double lane_width = 3.5, double length = 2000.0) {
  sim::RoadNetwork net;
  const double c = lane_width / 2;
  net.lanes.push_back({"E0_0", "E0", 0, {{0, -c, 0}, {length, -c, 0}}, lane_width, "", ""});
  net.lanes.push_back({"-E0_0", "-E0", 0, {{length, c, 0}, {0, c, 0}}, lane_width, "", ""});
  net.edges.push_back({"E0", "n0", "n1", {0}, ""});
  net.edges.push_back({"-E0", "n1", "n0", {1}, ""});
  sim::linkOppositeEdges(net);
  net.boundaries = sim::deriveBoundaries(net);
  return net;
}

/// Two lanes each way (like scenarios/networks/straight_4lane): E0_0 at y = -1.5 w, E0_1 at
/// -0.5 w, -E0_1 at +0.5 w, -E0_0 at +1.5 w.
inline sim::RoadNetwork straightFourLaneRoad(double lane_width = 3.5, double length = 2000.0) {
  sim::RoadNetwork net;
  const double w = lane_width;
  net.lanes.push_back({"E0_0", "E0", 0, {{0, -1.5 * w, 0}, {length, -1.5 * w, 0}}, w, "E0_1", ""});
  net.lanes.push_back({"E0_1", "E0", 1, {{0, -0.5 * w, 0}, {length, -0.5 * w, 0}}, w, "", "E0_0"});
  net.lanes.push_back({"-E0_0", "-E0", 0, {{length, 1.5 * w, 0}, {0, 1.5 * w, 0}}, w, "-E0_1", ""});
  net.lanes.push_back({"-E0_1", "-E0", 1, {{length, 0.5 * w, 0}, {0, 0.5 * w, 0}}, w, "", "-E0_0"});
  net.edges.push_back({"E0", "n0", "n1", {0, 1}, ""});
  net.edges.push_back({"-E0", "n1", "n0", {2, 3}, ""});
  sim::linkOppositeEdges(net);
  net.boundaries = sim::deriveBoundaries(net);
  return net;
}

/// One lane each way along a drawn road centreline (dense points, z kept): E0_0 right of it in
/// its direction, -E0_0 left of it running back, as straightTwoWayRoad() along +x.
inline sim::RoadNetwork twoWayRoadAlong(const std::vector<Eigen::Vector3d>& centre,
                                        double lane_width = 3.5) {
  std::vector<Eigen::Vector3d> right, left;
  for (size_t i = 0; i < centre.size(); ++i) {
    const Eigen::Vector3d& a = centre[i == 0 ? 0 : i - 1];
    const Eigen::Vector3d& b = centre[i + 1 < centre.size() ? i + 1 : i];
    const double dx = b.x() - a.x(), dy = b.y() - a.y(), n = std::hypot(dx, dy);
    const Eigen::Vector3d to_left(-dy / n, dx / n, 0.0);
    right.push_back(centre[i] - 0.5 * lane_width * to_left);
    left.insert(left.begin(), centre[i] + 0.5 * lane_width * to_left);
  }
  sim::RoadNetwork net;
  net.lanes.push_back({"E0_0", "E0", 0, right, lane_width, "", ""});
  net.lanes.push_back({"-E0_0", "-E0", 0, left, lane_width, "", ""});
  net.edges.push_back({"E0", "n0", "n1", {0}, ""});
  net.edges.push_back({"-E0", "n1", "n0", {1}, ""});
  sim::linkOppositeEdges(net);
  net.boundaries = sim::deriveBoundaries(net);
  return net;
}

}  // namespace ades::testing
