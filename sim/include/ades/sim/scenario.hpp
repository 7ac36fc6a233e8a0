#pragma once
/// Scenario files (YAML): what to drive, where, seen through which camera, under which light.
/// The format is documented in README.md ("Scenario format").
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
  enum class Kind { kNetFile, kPlainXml, kNetgenerate };
  Kind kind = Kind::kNetFile;
  std::string net_file;          ///< kNetFile: absolute path of a .net.xml
  std::string node_file;         ///< kPlainXml: absolute path of a .nod.xml
  std::string edge_file;         ///< kPlainXml: absolute path of a .edg.xml
  std::string netgenerate_type;  ///< kNetgenerate: "grid", "spider" or "rand"
  /// kNetgenerate: extra options passed as --key value, in file order
  std::vector<std::pair<std::string, std::string>> netgenerate_options;
};

struct EgoSpec {
  std::vector<std::string> route;  ///< edge ids, in driving order
  double depart_speed_mps = 0.0;   ///< m/s
  double max_speed_mps = 13.89;    ///< m/s
  double depart_pos_m = 0.0;       ///< m along the first edge
  int depart_lane = 0;             ///< lane index on the first edge, 0 = rightmost
};

/// A regression threshold on one metrics.json value (dotted path), checked after a run.
struct Expectation {
  std::string metric;      ///< dotted path into metrics.json, e.g. "lanes.mht.recall"
  double min = -HUGE_VAL;  ///< the value must be >= min
  double max = HUGE_VAL;   ///< the value must be <= max
  int line = 0;            ///< 1-based position of the key in the scenario file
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
  std::vector<Expectation> expectations;  ///< from the optional `expect` map, in file order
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
