#pragma once
/// Hand-built road networks (no SUMO) for the renderer tests and the timing tool.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ades/sim/camera.hpp"
#include "ades/sim/environment.hpp"
#include "ades/sim/road_network.hpp"
#include "ades/sim/sign_catalog.hpp"
#include "ades/sim/world.hpp"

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

/// Class id of a catalog key (the first class when the key is unknown).
inline int signClassId(const std::string& key) {
  const sim::SignClass* c = sim::findSignClass(key);
  return c ? c->id : sim::signCatalog().front().id;
}

/// A sign at (x, y) with its face centre at z_m, facing -x (toward a driver heading +x).
inline sim::SignInstance roadSign(int instance_id, const std::string& key, double x_m, double y_m,
                                  double z_m = 2.0, double size_m = 0.7) {
  sim::SignInstance s;
  s.instance_id = instance_id;
  s.class_id = signClassId(key);
  s.face_centre_m = Eigen::Vector3d(x_m, y_m, z_m);
  s.facing_rad = M_PI;
  s.face_size_m = size_m;
  return s;
}

/// A vehicle on the straight road: its front bumper at x (heading +x, or -x when oncoming).
inline sim::VehicleState roadVehicle(double front_x_m, double y_m, bool oncoming = false,
                                     bool truck = false, sim::Rgb colour = {0.6f, 0.6f, 0.6f}) {
  sim::VehicleState v;
  v.id = "v" + std::to_string(static_cast<int>(front_x_m));
  v.truck = truck;
  v.front_m = Eigen::Vector3d(front_x_m, y_m, 0.0);
  v.heading_rad = oncoming ? M_PI : 0.0;
  if (truck) {
    v.length_m = 12.0;
    v.width_m = 2.5;
    v.height_m = 3.6;
  }
  v.colour = colour;
  return v;
}

inline sim::SceneryObject sceneryObject(sim::SceneryObject::Kind kind, double x_m, double y_m,
                                        double length_m, double width_m, double height_m,
                                        sim::Rgb colour, double yaw_rad = 0.0) {
  sim::SceneryObject o;
  o.kind = kind;
  o.base_m = Eigen::Vector3d(x_m, y_m, 0.0);
  o.length_m = length_m;
  o.width_m = width_m;
  o.height_m = height_m;
  o.colour = colour;
  o.yaw_rad = yaw_rad;
  return o;
}

/// A straight strip along x between y0 and y1 from x0 to x1.
inline sim::RoadsideStrip strip(sim::RoadsideStrip::Kind kind, double x0, double x1, double y0,
                                double y1, double height_m) {
  sim::RoadsideStrip s;
  s.kind = kind;
  for (double x = x0; x <= x1 + 1e-9; x += (x1 - x0) / 10.0) {
    s.left_m.emplace_back(x, y1, 0.0);
    s.right_m.emplace_back(x, y0, 0.0);
  }
  s.height_m = height_m;
  return s;
}

/// Lighting states built from Lighting's fields (the named presets live elsewhere).
inline sim::Lighting dayLight() {
  return sim::Lighting{};
}
inline sim::Lighting overcastLight() {
  sim::Lighting l;
  l.sun_elevation_deg = 45.0;
  l.sun_intensity = 0.2;
  l.ambient = 0.8;
  l.sky_zenith = {0.62f, 0.64f, 0.67f};
  l.sky_horizon = {0.78f, 0.79f, 0.80f};
  l.sun_colour = {0.95f, 0.95f, 0.95f};
  l.shadows = false;
  return l;
}
inline sim::Lighting duskLight() {
  sim::Lighting l;
  l.sun_elevation_deg = 8.0;
  l.sun_azimuth_deg = 260.0;
  l.sun_intensity = 0.6;
  l.ambient = 0.2;
  l.exposure = 0.7;
  l.sky_zenith = {0.20f, 0.25f, 0.45f};
  l.sky_horizon = {0.95f, 0.60f, 0.35f};
  l.sun_colour = {1.0f, 0.62f, 0.32f};
  l.lamp_intensity = 0.5;
  l.headlight_intensity = 0.5;
  return l;
}
inline sim::Lighting nightLight() {
  sim::Lighting l;
  l.sun_elevation_deg = -20.0;
  l.sun_intensity = 0.0;
  l.ambient = 0.02;
  l.exposure = 1.0;
  l.sky_zenith = {0.02f, 0.025f, 0.04f};
  l.sky_horizon = {0.05f, 0.05f, 0.06f};
  l.sun_colour = {1.0f, 1.0f, 1.0f};
  l.shadows = false;
  l.headlight_intensity = 1.0;
  l.lamp_intensity = 1.0;
  l.retroreflection = 4.0;
  return l;
}

/// A town street on straightRoad(): buildings, trees, street lamps, sidewalks and curbs on
/// both sides, 20 signs and 30 vehicles (4 trucks) around an ego at x_m = ego_x.
struct TownScene {
  sim::RoadNetwork net = straightRoad();
  sim::Scenery scenery;
  std::vector<sim::SignInstance> signs;
  std::vector<sim::VehicleState> vehicles;
};

inline TownScene townScene(double ego_x = 50.0, bool tunnel = false) {
  TownScene t;
  const double x0 = 0.0, x1 = 1000.0;
  for (const double side : {-1.0, 1.0}) {
    t.scenery.strips.push_back(
        strip(sim::RoadsideStrip::Kind::kCurb, x0, x1, side * 3.5, side * 3.7, 0.14));
    t.scenery.strips.push_back(
        strip(sim::RoadsideStrip::Kind::kSidewalk, x0, x1, side * 3.7, side * 6.2, 0.12));
  }
  const std::vector<sim::Rgb> walls = {
      {0.55f, 0.50f, 0.42f}, {0.62f, 0.60f, 0.58f}, {0.45f, 0.36f, 0.30f}, {0.70f, 0.66f, 0.55f}};
  int k = 0;
  for (double x = 10.0; x < x1; x += 26.0, ++k) {
    if (tunnel && x > 110.0 && x < 420.0) continue;
    for (const double side : {-1.0, 1.0}) {
      const double h = 8.0 + 4.0 * ((k * 7 + (side > 0 ? 3 : 0)) % 5);
      t.scenery.objects.push_back(sceneryObject(sim::SceneryObject::Kind::kBuilding, x, side * 19.0,
                                                20.0, 12.0, h,
                                                walls[static_cast<size_t>(k + (side > 0)) % 4]));
      t.scenery.objects.push_back(sceneryObject(sim::SceneryObject::Kind::kTree, x + 13.0,
                                                side * 8.0, 4.0, 4.0, 7.0, {0.10f, 0.20f, 0.06f}));
    }
  }
  for (double x = 20.0; x < x1; x += 35.0) {
    if (tunnel && x > 110.0 && x < 420.0) continue;
    t.scenery.objects.push_back(sceneryObject(sim::SceneryObject::Kind::kStreetLamp, x, -4.4, 1.8,
                                              0.2, 8.0, {0.4f, 0.4f, 0.42f}, M_PI / 2));
    t.scenery.objects.push_back(sceneryObject(sim::SceneryObject::Kind::kPole, x + 17.0, 4.4, 0.25,
                                              0.25, 9.0, {0.35f, 0.28f, 0.2f}));
  }
  if (tunnel) {
    sim::TunnelGeometry g;
    g.centre_m = {{120.0, 0.0, 0.0}, {400.0, 0.0, 0.0}};
    t.scenery.tunnels.push_back(g);
  }
  const char* keys[] = {"speed_limit_50", "stop", "bend_left", "parking"};
  for (int i = 0; i < 20; ++i) {
    const double x = ego_x + 20.0 + 20.0 * i;
    const bool left = i % 3 == 2;
    t.signs.push_back(roadSign(i + 1, keys[i % 4], x, left ? 4.6 : -4.6, 2.2));
  }
  const std::vector<sim::Rgb> paints = {{0.55f, 0.04f, 0.03f},
                                        {0.05f, 0.10f, 0.35f},
                                        {0.75f, 0.75f, 0.72f},
                                        {0.03f, 0.03f, 0.03f},
                                        {0.40f, 0.42f, 0.45f}};
  for (int i = 0; i < 15; ++i) {  // ahead in the ego lane and oncoming
    const sim::Rgb& c = paints[static_cast<size_t>(i) % paints.size()];
    t.vehicles.push_back(roadVehicle(ego_x + 14.0 + 22.0 * i, -1.75, false, i % 6 == 3, c));
    t.vehicles.push_back(roadVehicle(ego_x + 4.0 + 25.0 * i, 1.75, true, i % 7 == 5,
                                     paints[static_cast<size_t>(i + 2) % paints.size()]));
  }
  return t;
}

}  // namespace ades::renderer::test
