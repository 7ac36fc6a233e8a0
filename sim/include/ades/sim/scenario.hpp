#pragma once
/// Scenario files (YAML): what to drive, where, seen through which camera, under which light.
/// The format is documented in docs/scenario_format.md.
#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "ades/sim/camera.hpp"
#include "ades/sim/environment.hpp"

namespace ades::sim {

struct NetworkSpec {
  enum class Kind { kNetFile, kPlainXml, kNetgenerate, kOsm, kOpenDrive };
  Kind kind = Kind::kNetFile;
  std::string net_file;          ///< kNetFile: absolute path of a .net.xml
  std::string node_file;         ///< kPlainXml: absolute path of a .nod.xml
  std::string edge_file;         ///< kPlainXml: absolute path of a .edg.xml
  std::string netgenerate_type;  ///< kNetgenerate: "grid", "spider" or "rand"
  /// kNetgenerate: extra options passed as --key value, in file order
  std::vector<std::pair<std::string, std::string>> netgenerate_options;
  std::string osm_file;        ///< kOsm: absolute path of an OpenStreetMap XML file (.osm)
  std::string opendrive_file;  ///< kOpenDrive: absolute path of an OpenDRIVE file (.xodr)
};

/// One commanded ego manoeuvre (`ego.maneuvers[i]`), executed by SumoSession at a fixed time.
struct EgoManeuver {
  enum class Action {
    kChangeLane,  ///< to the neighbouring lane, lane_delta +1 (left) or -1 (right)
    kSpeed,       ///< to a new speed, held from then on
    kDrift,       ///< a slow sideways drift to lateral offset drift_m inside the lane
  };
  Action action = Action::kChangeLane;
  double at_s = 0.0;   ///< s after frame 0 (the first step the ego is on the road)
  int lane_delta = 0;  ///< kChangeLane: +1 = one lane to the left, -1 = one lane to the right
  /// s, kChangeLane: time from leaving the lane centre to reaching the new one; kDrift: time to
  /// reach drift_m (both move at constant lateral speed)
  double duration_s = 3.0;
  double speed_mps = 0.0;         ///< m/s, kSpeed: the new speed, <= EgoSpec::max_speed_mps
  double accel_duration_s = 0.0;  ///< s, kSpeed: linear ramp time; 0 = the driver's own accel
  double drift_m = 0.0;           ///< m, kDrift: target offset from the lane centre, + left
  int line = 0;                   ///< position of the item in the scenario file
  int column = 0;
};

struct EgoSpec {
  std::vector<std::string> route;  ///< edge ids, in driving order
  double depart_speed_mps = 0.0;   ///< m/s
  double max_speed_mps = 13.89;    ///< m/s
  double depart_pos_m = 0.0;       ///< m along the first edge
  int depart_lane = 0;             ///< lane index on the first edge, 0 = rightmost
  /// Commanded manoeuvres in file order, at_s non-decreasing. Empty: the ego keeps its lane
  /// and the lane's speed as it always did.
  std::vector<EgoManeuver> maneuvers;
};

/// A regression threshold on one metrics.json value (dotted path), checked after a run.
struct Expectation {
  std::string metric;      ///< dotted path into metrics.json, e.g. "lanes.mht.recall"
  double min = -HUGE_VAL;  ///< the value must be >= min
  double max = HUGE_VAL;   ///< the value must be <= max
  int line = 0;            ///< 1-based position of the key in the scenario file
  int column = 0;
};

/// A value drawn uniformly from [min, max] for each item (min == max: a fixed value). A plain
/// number converts to the fixed value.
struct UniformRange {
  double min = 0.0;
  double max = 0.0;
  UniformRange() = default;
  UniformRange(double v) : min(v), max(v) {}  // NOLINT(google-explicit-constructor): fixed value
  UniformRange(double lo, double hi) : min(lo), max(hi) {}
};

/// An integer drawn uniformly from {min, ..., max} for each item.
struct IntRange {
  int min = 0;
  int max = 0;
};

/// One sign placed explicitly along an edge.
struct SignPlacement {
  std::string class_key;          ///< SignClass::key
  std::string edge_id;            ///< edge it stands along
  double pos_m = 0.0;             ///< m along the edge from its start, <= the edge's length
  bool left_side = false;         ///< left of the driving direction (default right)
  double lateral_offset_m = 0.8;  ///< m, from the road's outer edge outward to the post
  double mount_height_m = 2.2;    ///< m, road to the face centre
  double yaw_deg = 0.0;           ///< deg, extra turn of the face away from facing traffic
  double face_size_m = 0.7;       ///< m, 0.6, 0.7 or 0.9 (Turkish standard sizes)
  double fade = 0.0;              ///< 0..1, colours washed toward a light grey
  double tilt_deg = 0.0;          ///< deg, rotation of the face about its normal
  double hue_shift_deg = 0.0;     ///< deg, -40..40, red paint's hue: - pink, + orange
  double rim_dark = 0.0;          ///< 0..1, red paint darkened toward a dirty brownish red
  double grime = 0.0;             ///< 0..1, seeded blotchy dirt over the face
  int stickers = 0;               ///< 0..4, small light rectangles stuck on the face
  double bend_deg = 0.0;          ///< deg, 0..30, fold of the face along its vertical centre
  double retro = 1.0;             ///< 0..3, retroreflection relative to lighting.retroreflection
  int line = 0;                   ///< position in the scenario file, for errors found later
  int column = 0;
};

/// Signs scattered along the ego route at random (from the scenario seed).
struct SignScatter {
  bool enabled = false;
  double spacing_m = 60.0;  ///< m, mean distance between signs along the route
  /// Weights by family ("warning", "prohibition", "regulatory", "informational") or class key.
  std::vector<std::pair<std::string, double>> mix;
  UniformRange face_size_m{0.7};            ///< m
  double left_fraction = 0.0;               ///< share placed on the left side
  UniformRange lateral_offset_m{0.5, 1.5};  ///< m, from the road's outer edge to the post
  UniformRange mount_height_m{2.0, 2.6};    ///< m, road to the face centre
  UniformRange yaw_deg{-5.0, 5.0};          ///< deg, extra turn away from facing traffic
  UniformRange tilt_deg{0.0};               ///< deg, rotation about the face normal
  UniformRange fade{0.0};                   ///< 0..1 (SignPlacement::fade)
  UniformRange hue_shift_deg{0.0};          ///< deg (SignPlacement::hue_shift_deg)
  UniformRange rim_dark{0.0};               ///< 0..1 (SignPlacement::rim_dark)
  UniformRange grime{0.0};                  ///< 0..1 (SignPlacement::grime)
  UniformRange bend_deg{0.0};               ///< deg (SignPlacement::bend_deg)
  UniformRange retro{1.0};                  ///< 0..3 (SignPlacement::retro)
  IntRange stickers;                        ///< count 0..4 (SignPlacement::stickers)
};

/// Other traffic, inserted by the session from the scenario seed.
struct TrafficSpec {
  double vehicles_per_km = 0.0;  ///< vehicles per km of lane, kept roughly constant
  double truck_fraction = 0.1;   ///< share of trucks
  double red_fraction = 0.15;    ///< share of red bodies (the thesis' false-positive source)
};

/// Roadside scenery generated from the seed.
struct SceneryParams {
  bool enabled = true;
  double building_density = 0.5;  ///< 0..1, share of frontage with buildings
  double tree_density = 0.5;      ///< 0..1
  bool sidewalks = true;          ///< sidewalks and curbs along edges
  bool street_lamps = true;       ///< lamp posts (lit at night)
  double lamp_spacing_m = 35.0;   ///< m
  /// Building wall colours (linear 0..1) drawn from uniformly; empty = the built-in muted palette.
  std::vector<Rgb> building_colours;
  double building_min_height_m = 6.0;    ///< m
  double building_max_height_m = 30.0;   ///< m
  double building_min_setback_m = 4.0;   ///< m, from the sidewalk's outer border to the front wall
  double building_max_setback_m = 12.0;  ///< m
  /// m, asphalt strip beyond the road's outer edge (edge line) before the curb; the roadside
  /// (curbs, sidewalks, objects, signs) moves out by it
  double shoulder_m = 0.0;
};

struct TunnelSpec {
  std::string edge_id;  ///< edge it covers (and its opposite edge)
  double start_m = 0;   ///< m along the edge
  double end_m = 0;     ///< m along the edge, > start_m
  int line = 0;
  int column = 0;
};

/// Sensor and output-stage effects (seeded).
struct SensorParams {
  double noise_sigma = 0.0;          ///< 8-bit levels, Gaussian read noise at gain 1
  double shot_noise = 0.0;           ///< 0.., shot-noise scale (variance proportional to signal)
  double gain = 1.0;                 ///< analogue gain; noise grows with it
  double exposure_time_s = 0.0;      ///< s, motion blur length = speed x exposure time
  double vignetting = 0.0;           ///< 0..1, corner darkening
  bool auto_exposure = false;        ///< exposure follows scene brightness with a lag
  double auto_exposure_tau_s = 0.8;  ///< s, time constant of that lag
  int jpeg_quality = 0;              ///< 1..100, 0 = no JPEG round trip
  /// Channel gains (r, g, b), 0.5..2 each: a white-balance error
  std::array<double, 3> colour_cast = {1.0, 1.0, 1.0};
  double saturation = 1.0;   ///< 0..2, 1 unchanged, 0 grey (about Rec. 601 luma)
  double gamma = 1.0;        ///< 0.3..3, output = 255 (v / 255)^(1 / gamma); 1 unchanged
  double black_level = 0.0;  ///< 8-bit levels 0..40 added (lifted blacks, flare)
};

/// One name of the optional top-level `methods` list, with its position for errors.
struct MethodName {
  std::string name;
  int line = 0;  ///< 1-based
  int column = 0;
};

struct Scenario {
  std::string name;
  std::string source_file;     ///< absolute path of the YAML file
  std::uint32_t seed = 1;      ///< drives every random choice (SUMO --seed, renderer noise)
  double duration_s = 30.0;    ///< s of driving to score
  double sumo_step_s = 0.001;  ///< s, SUMO's internal step; frames are sampled every 1/29.97 s
  NetworkSpec network;
  EgoSpec ego;
  CameraParams camera;
  Lighting lighting;
  MarkingStyle markings;
  std::vector<SignPlacement> signs;  ///< explicit placements, in file order
  SignScatter scatter;
  TrafficSpec traffic;
  SceneryParams scenery;
  std::vector<TunnelSpec> tunnels;
  SensorParams sensor;
  std::vector<Expectation> expectations;  ///< from the optional `expect` map, in file order
  /// `methods`, in file order, distinct, each of [a-z0-9_]+; empty: the harness' default set.
  /// The names are not checked here: the harness checks them against its registry.
  std::vector<MethodName> methods;
  int methods_line = 0, methods_column = 0;  ///< position of the `methods` key (0: absent)
};

/// A rejected scenario: message() reads "file:line:column: field: what was expected".
class ScenarioError : public std::runtime_error {
 public:
  ScenarioError(std::string file, int line, int column, std::string field, std::string what);
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  int column() const { return column_; }
  const std::string& field() const { return field_; }

 private:
  std::string file_;
  int line_;
  int column_;
  std::string field_;
};

/// Parses and validates a scenario file. Relative paths inside it are resolved against the
/// file's folder. Throws ScenarioError.
Scenario loadScenario(const std::string& path);

}  // namespace ades::sim
