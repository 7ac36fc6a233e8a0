#pragma once
/// The run loop: per frame, step SUMO, render, compute ground truth, run the chosen methods,
/// score them. The simulator and renderer work one frame ahead of the pipeline, on their own
/// thread, so that rendering frame k+1 overlaps detecting and scoring frame k.
#include <cmath>
#include <map>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "ades/ground_truth/lane_metrics.hpp"
#include "ades/ground_truth/lane_scoring.hpp"
#include "ades/ground_truth/sign_classification_scoring.hpp"
#include "ades/ground_truth/sign_scoring.hpp"
#include "ades/harness/methods.hpp"
#include "ades/pipeline/sign_detection.hpp"
#include "ades/pipeline/sign_model.hpp"
#include "ades/pipeline/sign_peers.hpp"
#include "ades/sim/scenario.hpp"

namespace ades::harness {

struct RunOptions {
  std::string out_dir;  ///< output folder; empty: out/<scenario name>
  bool write_outputs =
      true;  ///< metrics.json, frames.csv and the jsonl files (tests may score only)
  bool write_video = false;  ///< video.mp4 with ground truth and detections drawn
  long max_frames = -1;      ///< frames to score; -1: the scenario's duration
  bool progress = true;      ///< progress lines on stderr
  std::string png_dir;       ///< when set: frame, ID-mask and ground-truth PNGs go here
  long png_every = 1;        ///< every Nth frame for png_dir
  /// The methods to run; unset: the scenario's `methods`, else defaultMethods().
  std::optional<MethodSelection> methods;
  pipeline::SignDetectorParams sign_params;  ///< the thesis' sign detector (seeded by the scenario)
  pipeline::PeerSignParams peer_params;      ///< the HoughCircles / approxPolyDP peer
  /// Chapter 5: classifies the GA's signs and scores them; none: no classification.
  std::shared_ptr<const pipeline::SignClassificationModel> sign_model;
  std::string sign_model_path;  ///< reported in metrics.json classification.model
  /// Render frame k+1 on a second thread while frame k is scored (same frames and metrics;
  /// false runs everything on the calling thread, for comparison).
  bool render_ahead = true;
};

/// One lane method's scores over a run: the thesis' (r, θ) matching against the ROI truth;
/// TuSimple and CULane against the full-lane truth (TuSimple's rows up to the horizon), and
/// TuSimple on the ROI's rows against the ROI truth.
struct LaneMethodTotals {
  ground_truth::LaneScoreTotals thesis;
  ground_truth::TusimpleTotals tusimple;      ///< tusimpleFullHSamples() rows, full-lane truth
  ground_truth::TusimpleTotals tusimple_roi;  ///< tusimpleHSamples() rows, ROI truth
  ground_truth::CulaneTotals culane;          ///< masks over the full-lane truth
  /// m, signed lateral error of each CULane-matched ego-lane boundary at 10 m / 20 m ahead
  /// (NaN where the lane does not reach that far)
  std::vector<double> lateral_10m, lateral_20m;
};

/// Frame-to-frame change of tracked lines: the mean over consecutive frames of one track.
struct LaneJitterTotals {
  double sum_dr_px = 0.0, sum_dtheta_deg = 0.0;
  long pairs = 0;
  double drPx() const { return pairs ? sum_dr_px / double(pairs) : NAN; }
  double dthetaDeg() const { return pairs ? sum_dtheta_deg / double(pairs) : NAN; }
};

/// Median and 95th percentile of a stage's per-frame time.
struct StageTiming {
  double median_ms = 0.0;  ///< ms
  double p95_ms = 0.0;     ///< ms
};

struct RunResult {
  std::string scenario;
  MethodSelection methods;   ///< what ran
  long frames = 0;           ///< frames scored
  long frames_planned = 0;   ///< frames the duration asks for
  bool ended_early = false;  ///< the ego left the network before the duration
  /// Per lane method that ran (LaneMethod::name).
  std::map<std::string, LaneMethodTotals> lane_methods;
  /// Per LaneMethod::jitter_key of the methods that ran ("none", "hmm", "hmm_adaptive").
  std::map<std::string, LaneJitterTotals> jitter;
  long gt_boundaries = 0;       ///< ROI ground-truth boundaries over all frames
  long gt_boundaries_full = 0;  ///< full-lane ground-truth boundaries over all frames
  long signs_placed = 0;        ///< signs in the world
  long sign_views = 0;          ///< (sign, frame) pairs in view
  long sign_views_counted = 0;  ///< of those, counted (large and visible enough)
  /// Per sign detector that ran (SignDetectorEntry::name: "ga", "peer").
  std::map<std::string, ground_truth::SignScoreAccumulator> signs;
  ground_truth::ClassificationAccumulator
      classification;                         ///< the GA's signs; empty without a model
  std::string classification_model;           ///< model path and name; empty without a model
  std::map<std::string, StageTiming> timing;  ///< keys as in metrics.json timing_ms
  double loop_fps = 0.0;  ///< frames / wall time of the loop (every stage, render-ahead included)
  std::string out_dir;    ///< where outputs went (empty when none)
  std::string metrics_json;  ///< the metrics.json text
};

/// The methods a run of the scenario uses: `cli` when set, else the scenario's `methods`, else
/// defaultMethods(). Throws sim::ScenarioError at an unknown name in the scenario file.
MethodSelection resolveMethods(const sim::Scenario& scenario,
                               const std::optional<MethodSelection>& cli = std::nullopt);

/// Runs a scenario. Throws sim::NetworkBuildError, sim::SumoError, renderer::RenderError or
/// std::runtime_error (output files); never leaves a partial metrics.json or frames.csv.
RunResult runScenario(const sim::Scenario& scenario, const RunOptions& options = {});

/// Checks before a run that every `expect` path of the scenario names a metrics.json number of
/// the methods that will run. Throws sim::ScenarioError at the offending key: an unknown
/// metric, or one of a method that does not run.
void validateExpectations(const sim::Scenario& scenario, const MethodSelection& methods);
/// The same for the methods the scenario itself names (or the default set).
void validateExpectations(const sim::Scenario& scenario);

struct ExpectationResult {
  sim::Expectation expectation;
  double value = 0.0;  ///< the metric's value (NaN when undefined, which fails)
  bool passed = false;
};

/// Evaluates the scenario's expectations on a finished run's metrics.
std::vector<ExpectationResult> checkExpectations(const sim::Scenario& scenario,
                                                 const RunResult& result);
void printExpectations(const std::vector<ExpectationResult>& results, std::ostream& os);

/// The human summary table: one row per method that ran.
void printSummary(const RunResult& r, std::ostream& os);

}  // namespace ades::harness
