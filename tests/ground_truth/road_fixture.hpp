#pragma once
// Hand-built straight two-way roads along +x: one or two 3.5 m lanes each way, 2 km long.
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

}  // namespace ades::testing
