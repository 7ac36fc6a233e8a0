#pragma once
/// What besides the road the world holds: signs, other vehicles, roadside scenery. The renderer
/// draws these and ground truth projects them, through the same camera.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ades/sim/environment.hpp"
#include "ades/sim/sign_catalog.hpp"

namespace ades::sim {

/// ID-buffer encoding: 0 sky, ground and road; signs kIdSignBase + instance_id (faces, and
/// kIdSignBackBase + instance_id for backs and posts); vehicles kIdVehicleBase + index in the
/// vector passed; scenery kIdScenery.
inline constexpr int kIdSignBase = 1;            // .. 999999
inline constexpr int kIdSignBackBase = 1000000;  // .. 1999999
inline constexpr int kIdVehicleBase = 2000000;   // .. 2999999
inline constexpr int kIdScenery = 3000000;

/// Wear painted into a sign's picture (renderer::wearSign); all zero: the catalog picture.
struct SignWear {
  double hue_shift_deg = 0.0;  ///< deg, red paint's hue rotated: - toward pink, + toward orange
  double rim_dark = 0.0;       ///< 0..1, red paint darkened toward a dirty brownish red
  double grime = 0.0;          ///< 0..1, seeded blotchy dirt (darker, less saturated)
  int stickers = 0;            ///< 0..4, small light or coloured rectangles on the face
  std::uint32_t seed = 0;      ///< seeds the grime and sticker patterns
  /// True when the picture differs from the catalog's.
  bool any() const { return hue_shift_deg != 0.0 || rim_dark > 0.0 || grime > 0.0 || stickers > 0; }
  bool operator==(const SignWear& o) const {
    return hue_shift_deg == o.hue_shift_deg && rim_dark == o.rim_dark && grime == o.grime &&
           stickers == o.stickers && seed == o.seed;
  }
};

/// A sign standing in the world.
struct SignInstance {
  int instance_id = 0;  ///< unique in the scenario, > 0 (0 is "no sign" in ID buffers)
  int class_id = 0;     ///< SignClass::id
  Eigen::Vector3d face_centre_m = Eigen::Vector3d::Zero();  ///< m, network coords
  double facing_rad = 0.0;   ///< rad, CCW from +x: direction the face looks toward
  double face_size_m = 0.7;  ///< m, diameter / side / width (60, 70 or 90 cm standard)
  double fade = 0.0;         ///< 0..1, colours washed toward a light grey (reds through pink)
  double tilt_rad = 0.0;     ///< rad, rotation about the normal, clockwise seen from the front
  /// rad, 0..pi/6: the face folded back along its vertical centre line (signFacePoint())
  double bend_rad = 0.0;
  double retro = 1.0;    ///< retroreflection relative to Lighting::retroreflection
  SignWear wear;         ///< paint wear of the picture
  bool has_post = true;  ///< a grey post from the ground to the face
  std::string edge_id;   ///< edge it was placed along (for reports)
};

/// Unit axes of a sign's face: "right" (the viewer's left, seen from the front; kept so that a
/// positive tilt turns the face clockwise as seen from the front) and up in the face plane,
/// and the outward normal. The renderer builds faces on these axes and ground truth projects
/// the outline on them, so both agree.
void signFaceAxes(const SignInstance& sign, Eigen::Vector3d& right, Eigen::Vector3d& up,
                  Eigen::Vector3d& normal);

/// World point of face coordinates (x right, y up in units of face_size_m, as signOutline()):
/// face_centre_m + face_size_m (x right + y up) for a flat face; with bend_rad the two halves
/// x < 0 and x > 0 are each turned back by bend_rad / 2 about the vertical centre line (away
/// from the viewer), so the face becomes two planes meeting at the fold.
Eigen::Vector3d signFacePoint(const SignInstance& sign, double x, double y);

/// Another road user at one time.
struct VehicleState {
  std::string id;
  bool truck = false;
  Eigen::Vector3d front_m = Eigen::Vector3d::Zero();  ///< m, centre of the front bumper (SUMO)
  double heading_rad = 0.0;                           ///< rad, CCW from +x
  double length_m = 4.5;                              ///< m
  double width_m = 1.8;                               ///< m
  double height_m = 1.5;                              ///< m
  Rgb colour = {0.6f, 0.6f, 0.6f};                    ///< body albedo
};

struct SceneryObject {
  enum class Kind { kBuilding, kTree, kPole, kStreetLamp };
  Kind kind = Kind::kBuilding;
  Eigen::Vector3d base_m = Eigen::Vector3d::Zero();  ///< m, centre of the footprint on the ground
  double yaw_rad = 0.0;                              ///< rad
  double length_m = 10;                              ///< m, along yaw
  double width_m = 10;                               ///< m
  double height_m = 10;                              ///< m
  Rgb colour = {0.7f, 0.7f, 0.7f};
};

/// Roadside strips drawn beside the carriageway.
struct RoadsideStrip {
  enum class Kind { kSidewalk, kCurb };
  Kind kind = Kind::kSidewalk;
  std::vector<Eigen::Vector3d> left_m;   ///< m, one border
  std::vector<Eigen::Vector3d> right_m;  ///< m, the other border, same count
  double height_m = 0.12;                ///< m, top above the road
};

/// A tunnel shell over a stretch of an edge (and its opposite edge).
struct TunnelGeometry {
  std::vector<Eigen::Vector3d> centre_m;  ///< m, road centreline through the tunnel
  double half_width_m = 6.0;              ///< m, wall distance from the centreline
  double height_m = 5.5;                  ///< m, ceiling above the road
  double lamp_spacing_m = 12.0;           ///< m, ceiling lamps along it
};

struct Scenery {
  std::vector<SceneryObject> objects;
  std::vector<RoadsideStrip> strips;
  /// Asphalt shoulders (SceneryParams::shoulder_m) between the road's outer edges and the curbs;
  /// kind kSidewalk, height 0, drawn as road surface.
  std::vector<RoadsideStrip> shoulders;
  std::vector<TunnelGeometry> tunnels;
};

}  // namespace ades::sim
