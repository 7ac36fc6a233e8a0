#pragma once
/// Sign-detection studies over scenarios: several detector variants run on the same rendered
/// frames and scored the same way. They regenerate the thesis' Tables 4.1 and 4.2 (`ades bench
/// tables --chapter 4`) and sweep the lighting presets for dynamic vs fixed α, β (Figure 4.5,
/// `ades bench lighting`).
#include <cstdint>
#include <functional>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "ades/ground_truth/sign_scoring.hpp"
#include "ades/harness/input_error.hpp"
#include "ades/harness/run_loop.hpp"
#include "ades/pipeline/sign_types.hpp"
#include "ades/sim/scenario.hpp"

namespace ades::harness {

/// A detector configuration; `make` builds a fresh detector for a scenario from its seed.
struct SignVariant {
  std::string name;
  std::function<std::unique_ptr<pipeline::SignDetector>(std::uint64_t seed)> make;
};

/// One variant's totals over one or more scenarios.
struct SignVariantResult {
  std::string name;
  ground_truth::SignShapeTotals circle, triangle;
  ground_truth::SignTrackTotals circle_tracks, triangle_tracks;
  std::vector<double> ms;   ///< ms per frame of the detector, every frame
  double l_mean_sum = 0.0;  ///< sum over frames of the detector's Eq. 4.3 Lmean
  double alpha_sum = 0.0;   ///< sum over frames of its α
  long frames = 0;
  void add(const SignVariantResult& o);  ///< sums another scenario's totals into this
};

struct SignStudyOptions {
  long max_frames = -1;  ///< frames per scenario; -1: the scenario's duration
  bool progress = true;  ///< progress lines on stderr
};

/// Drives the scenario once; every variant sees every frame in order, with its own state.
std::vector<SignVariantResult> runSignStudy(const sim::Scenario& scenario,
                                            const std::vector<SignVariant>& variants,
                                            const SignStudyOptions& options = {});

struct Chapter4TableOptions {
  std::vector<std::string> scenarios;  ///< scenario files; empty: the default set
  long max_frames = -1;                ///< per scenario
  std::string out_dir = "out/tables";  ///< table_4_1.{md,csv}, table_4_2.{md,csv}, tables_4.json
  /// Sign detectors of the registry (methods.hpp) to run: "ga" (required: the tables' columns
  /// are the GA's settings) and "peer" (the peer column; without it the tables have none).
  /// Anything else, or no "ga", is an InputError.
  std::vector<std::string> detectors = {"ga", "peer"};
  bool progress = true;
};
/// The default scenario set of the tables (in ADES_SCENARIO_DIR order given by the caller).
std::vector<std::string> defaultChapter4Scenarios(const std::string& scenario_dir);
/// Runs Tables 4.1 and 4.2's parameter columns (plus the peer) and prints and writes them.
/// Throws InputError for a detector list it cannot run.
void runChapter4Tables(const Chapter4TableOptions& options, std::ostream& os);

struct LightingSweepOptions {
  std::string scenario;              ///< the scenario whose lighting is replaced by each preset
  std::vector<std::string> presets;  ///< empty: every preset
  long max_frames = -1;
  std::string out_dir = "out/lighting";  ///< lighting_sweep.{csv,json,png}
  /// Sign detectors of the registry to sweep: "ga" (dynamic, fixed and bad-light rows) and
  /// "peer" (dynamic and fixed rows); either alone gives only its rows. Anything else, or an
  /// empty list, is an InputError.
  std::vector<std::string> detectors = {"ga", "peer"};
  bool progress = true;
};
/// Dynamic (Eq. 4.3) vs fixed α, β for the GA and the peer under each lighting preset.
/// Throws InputError for a detector list it cannot run.
void runLightingSweep(const LightingSweepOptions& options, std::ostream& os);

}  // namespace ades::harness
