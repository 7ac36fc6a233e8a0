#pragma once
/// `ades bench lanes|signs|classify` over a split or a folder of scenarios: each scenario runs
/// through the normal run loop (its outputs under OUT/runs/<name>/), its counts are kept per
/// scenario and pooled over all scenarios (counts are summed, never rates averaged), and every
/// rate that is a share of trials gets a 95% Clopper–Pearson interval. Writes OUT/bench.json
/// and OUT/bench.csv and prints a table.
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "ades/harness/methods.hpp"
#include "ades/pipeline/sign_model.hpp"

namespace ades::harness {

/// What a bench scores.
enum class BenchKind {
  kLanes,     ///< lane methods: thesis (r, θ), TuSimple, CULane
  kSigns,     ///< sign detectors: TPR and false positives per frame, overall and per shape
  kClassify,  ///< the GA's properly detected signs through a classification model
};
const char* toString(BenchKind kind);  ///< "lanes", "signs", "classify"

/// How a rate is made from a run's counts, which fixes how it pools and what interval it gets.
/// Every kind pools by summing k and n over scenarios; the value is k / n.
enum class RateKind {
  kProportion,  ///< k successes of n trials (recall, precision, TPR, error): Clopper–Pearson
  kPerFrame,    ///< k events over n frames (false positives per frame; k may exceed n)
  kFrameMean,   ///< k = the sum over n frames of a per-frame share (TuSimple accuracy, FP, FN)
  kF1,          ///< k = 2 tp, n = 2 tp + fp + fn
};
const char* toString(RateKind kind);  ///< "proportion", "per_frame", "frame_mean", "f1"

/// One rate of one method on one scenario (or pooled).
struct Rate {
  RateKind kind = RateKind::kProportion;
  double k = 0.0;        ///< numerator (a count; the sum of per-frame shares for kFrameMean)
  long n = 0;            ///< denominator (trials or frames)
  double value() const;  ///< k / n; NaN when n == 0
};

/// A rate with its method and metric name, e.g. {"mht", "thesis.recall", ...}.
struct BenchRow {
  std::string method;  ///< registry name (lanes, signs) or the model's file stem (classify)
  std::string metric;  ///< "thesis.recall", "circle.tpr", "overall.error", ...
  Rate rate;
};

/// One scenario's rows.
struct ScenarioRows {
  std::string name;  ///< the scenario's `name`
  std::string file;  ///< its file
  long frames = 0;   ///< frames scored
  std::vector<BenchRow> rows;
};

/// Sums k and n of the same (method, metric) over the scenarios, in the order first seen.
std::vector<BenchRow> poolRows(const std::vector<ScenarioRows>& scenarios);

/// Percentile interval of the pooled value k / n from resampling whole scenarios with
/// replacement (`reps` times, fixed seed): the scene-to-scene spread that an interval over
/// pooled frames cannot show. rows[i] is scenario i's rate. NaN ends with fewer than 2 rates.
struct BootstrapInterval {
  double low = NAN;   ///< 2.5th percentile of the resampled pooled value
  double high = NAN;  ///< 97.5th percentile
};
BootstrapInterval scenarioBootstrap(const std::vector<Rate>& per_scenario, int reps = 2000,
                                    unsigned seed = 1);

/// The scenario files of PATHs: files as given, folders as their *.yaml (sorted, not
/// recursive). Throws InputError for a folder without *.yaml or a path that does not exist.
std::vector<std::string> expandScenarioPaths(const std::vector<std::string>& paths);

struct SplitBenchOptions {
  BenchKind kind = BenchKind::kLanes;
  /// Split form: the split's name and the distribution file (sampled into OUT/scenarios/).
  std::string split, distribution;
  /// Folder form (used when `split` is empty): scenario files and folders of *.yaml.
  std::vector<std::string> scenarios;
  MethodSelection methods = defaultMethods();  ///< lanes: .lanes run; signs, classify: .signs
  long max_frames = -1;                        ///< frames per scenario; -1: its duration
  std::string out_dir;                         ///< bench.json, bench.csv, runs/, scenarios/
  bool progress = true;                        ///< progress on stderr
  /// kClassify: the model that classifies the GA's signs, and its file.
  std::shared_ptr<const pipeline::SignClassificationModel> model;
  std::string model_path;
};

/// Loads every scenario first (ScenarioError / InputError: nothing is run), then runs each,
/// prints the pooled and per-scenario tables to `os` and writes bench.json and bench.csv.
/// A scenario that fails to run throws std::runtime_error naming it; bench.json and bench.csv
/// are then absent (a stale pair from an earlier bench is removed before the first run).
void runSplitBench(const SplitBenchOptions& options, std::ostream& os);

}  // namespace ades::harness
