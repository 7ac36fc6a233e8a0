#pragma once
/// Hand-built road networks (no SUMO) for the renderer tests and the timing tool.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ades/sim/camera.hpp"
#include "ades/sim/road_network.hpp"

namespace ades::renderer::test {

inline sim::LaneGeometry makeLane(const std::string& id, const std::string& edge,
                                  std::vector<Eigen::Vector3d> shape, double width_m) {
  sim::LaneGeometry l;
  l.id = id;
  l.edge_id = edge;
  l.index = 0;
  l.shape = std::move(shape);
  l.width_m = width_m;
  return l;
}

/// Two-way road from two lane shapes (forward lane of E0, backward lane of -E0), one lane each
/// way, with opposite edges linked and boundaries derived.
inline sim::RoadNetwork twoWayRoad(std::vector<Eigen::Vector3d> forward,
                                   std::vector<Eigen::Vector3d> backward, double width_m) {
  sim::RoadNetwork net;
  net.lanes.push_back(makeLane("E0_0", "E0", std::move(forward), width_m));
  net.lanes.push_back(makeLane("-E0_0", "-E0", std::move(backward), width_m));
  sim::EdgeGeometry e0;
  e0.id = "E0";
  e0.from_junction = "J0";
  e0.to_junction = "J1";
  e0.lanes = {0};
  sim::EdgeGeometry e1;
  e1.id = "-E0";
  e1.from_junction = "J1";
  e1.to_junction = "J0";
  e1.lanes = {1};
  net.edges = {e0, e1};
  sim::linkOppositeEdges(net);
  net.boundaries = sim::deriveBoundaries(net);
  return net;
}

/// Straight two-way road along +x from x = 0 to length_m, centre line on y = 0, with a
/// dead-end junction pad at each end.
inline sim::RoadNetwork straightRoad(double length_m = 2000.0, double width_m = 3.5) {
  const double h = width_m / 2;
  sim::RoadNetwork net =
      twoWayRoad({{0, -h, 0}, {length_m, -h, 0}}, {{length_m, h, 0}, {0, h, 0}}, width_m);
  sim::JunctionGeometry j0, j1;
  j0.id = "J0";
  j0.shape = {{0, -2 * h, 0}, {0, 2 * h, 0}, {-4, 2 * h, 0}, {-4, -2 * h, 0}, {0, -2 * h, 0}};
  j1.id = "J1";
  j1.shape = {{length_m, -2 * h, 0},
              {length_m + 4, -2 * h, 0},
              {length_m + 4, 2 * h, 0},
              {length_m, 2 * h, 0}};
  net.junctions = {j0, j1};
  return net;
}

/// Left-hand quarter circle of radius_m (centre line), from (0, 0) heading +x to
/// (radius, radius) heading +y, as a polyline of about 1 m segments.
inline sim::RoadNetwork curvedRoad(double radius_m = 100.0, double width_m = 3.5) {
  const int n = static_cast<int>(std::ceil(radius_m * M_PI / 2));  // 1 m segments
  const Eigen::Vector3d c(0, radius_m, 0);
  std::vector<Eigen::Vector3d> fwd, bwd;
  for (int i = 0; i <= n; ++i) {
    const double t = (M_PI / 2) * i / n;
    const Eigen::Vector3d radial(std::sin(t), -std::cos(t), 0);
    fwd.push_back(c + (radius_m + width_m / 2) * radial);
    bwd.push_back(c + (radius_m - width_m / 2) * radial);
  }
  std::reverse(bwd.begin(), bwd.end());
  return twoWayRoad(std::move(fwd), std::move(bwd), width_m);
}

/// Vehicle pose on the forward lane of curvedRoad() at arc length s_m.
inline sim::VehiclePose curvedRoadPose(double s_m, double radius_m = 100.0, double width_m = 3.5) {
  const double r = radius_m + width_m / 2;
  const double t = s_m / r;
  sim::VehiclePose p;
  p.x_m = r * std::sin(t);
  p.y_m = radius_m - r * std::cos(t);
  p.heading_rad = t;
  return p;
}

inline sim::VehiclePose straightRoadPose(double x_m = 50.0) {
  sim::VehiclePose p;
  p.x_m = x_m;
  p.y_m = -1.75;
  p.heading_rad = 0.0;
  return p;
}

}  // namespace ades::renderer::test
