#pragma once
/// `ades bench lanes`: every lane method on the same frames of each scenario, scored by the
/// thesis' (r, θ) matching, TuSimple and CULane, with its ms per frame: one table over the
/// scenario library.
#include <ostream>
#include <string>
#include <vector>

#include "ades/harness/methods.hpp"

namespace ades::harness {

struct LaneBenchOptions {
  std::vector<std::string> scenarios;  ///< scenario files; empty: every scenario of the library
  long max_frames = -1;                ///< per scenario; -1: its duration
  std::string out_dir = "out/lanes";   ///< lane_bench.{md,csv,json}
  /// LaneMethod names, in registry order; default: every lane method.
  std::vector<std::string> methods = allMethods().lanes;
  bool progress = true;
};

/// Scenario files of a folder (its *.yaml, sorted).
std::vector<std::string> libraryScenarios(const std::string& scenario_dir);

/// Runs each scenario (signs not classified, no sign peer), prints the table and writes it.
void runLaneBench(const LaneBenchOptions& options, std::ostream& os);

}  // namespace ades::harness
