#pragma once
// A hand-built straight two-way road along +x: one 3.5 m lane each way, 2 km long.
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

}  // namespace ades::testing
