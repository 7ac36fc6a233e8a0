#pragma once
/// The one registry of what the harness can run and score: lane methods (a detector, an
/// optional tracker and its report rule) and sign detectors. The run loop, metrics.json, the
/// printed tables, `ades bench`, `--help`, `ades methods` and the README's method table all
/// read these lists, so adding a method is one entry here.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "ades/pipeline/lane_detection.hpp"
#include "ades/pipeline/lane_tracking.hpp"
#include "ades/pipeline/sign_detection.hpp"
#include "ades/pipeline/sign_peers.hpp"

namespace ades::harness {

/// A lane detector that several methods may share: it runs once per frame however many
/// methods use its output.
struct LaneDetectorEntry {
  std::string name;  ///< key, e.g. "mht_robust"
  std::function<std::unique_ptr<pipeline::LaneDetector>()> make;
};

/// Which of a tracker's live tracks a method outputs.
enum class TrackReport {
  kAll,       ///< every live track (the thesis reports every lane it tracks)
  kReported,  ///< pipeline::reportedTracks(): confirmed and not coasting long (ours)
};

struct LaneMethod {
  std::string name;      ///< metrics key (lanes.methods.<name>) and --methods name
  std::string detector;  ///< LaneDetectorEntry::name whose output it takes
  /// Tracker over the detector's lanes; empty: the detections are the output.
  std::function<std::unique_ptr<pipeline::LaneTracker>()> make_tracker;
  TrackReport report = TrackReport::kAll;
  /// lanes.jitter.<key> is measured on this method's lines (untracked ones get ids by
  /// association only); empty: not measured.
  std::string jitter_key;
  bool by_default = false;  ///< run by `ades run` without --methods
  std::string summary;      ///< one line, for --help, `ades methods` and the README
};

/// What a run builds its sign detectors from: each detector takes its own parameters.
struct SignDetectorConfig {
  pipeline::SignDetectorParams ga;  ///< the thesis' detector
  pipeline::PeerSignParams peer;    ///< the HoughCircles / approxPolyDP peer
  std::uint64_t seed = 0;           ///< the GA's seed: the scenario's
};

struct SignDetectorEntry {
  std::string name;  ///< metrics key ("ga" is `signs`, others `signs_<name>`) and --methods name
  std::function<std::unique_ptr<pipeline::SignDetector>(const SignDetectorConfig&)> make;
  bool by_default = false;
  std::string summary;
};

/// Lane methods in registry order (also the order of every table).
const std::vector<LaneMethod>& laneMethods();
const std::vector<LaneDetectorEntry>& laneDetectors();
const std::vector<SignDetectorEntry>& signDetectors();

const LaneMethod* findLaneMethod(const std::string& name);
const LaneDetectorEntry* findLaneDetector(const std::string& name);
const SignDetectorEntry* findSignDetector(const std::string& name);

/// The tracked lane output ADES ships: lanes.tracked, lanes.tusimple, lanes.tusimple_roi,
/// lanes.culane and lanes.lateral_error_m report it.
constexpr const char* kShippedLaneMethod = "mht_robust_hmm";
/// The thesis' own two detectors: lanes.mht and lanes.classical report them.
constexpr const char* kThesisMht = "mht";
constexpr const char* kThesisClassical = "classical";
/// metrics.json key of a sign detector's scores: "signs" for the GA, "signs_<name>" else.
std::string signMetricsKey(const std::string& detector);

/// A chosen set of methods, each list in registry order.
struct MethodSelection {
  std::vector<std::string> lanes;  ///< LaneMethod names
  std::vector<std::string> signs;  ///< SignDetectorEntry names
  bool hasLane(const std::string& name) const;
  bool hasSign(const std::string& name) const;
  bool operator==(const MethodSelection& o) const { return lanes == o.lanes && signs == o.signs; }
  /// "mht_robust_hmm,mht,classical,ga": comma-separated, registry order.
  std::string str() const;
};

MethodSelection defaultMethods();
MethodSelection allMethods();

/// Parses names ("all", "default", lane method and sign detector names) into a selection.
/// Throws std::invalid_argument naming the first unknown name and listing the valid ones.
MethodSelection parseMethods(const std::vector<std::string>& names);
/// Every valid name for --methods, in order: all, default, lane methods, sign detectors.
std::vector<std::string> methodNames();

/// The registry as a Markdown table (name, kind, default, what it is): the README's and
/// docs/cli.md's method table, and `ades methods --markdown`.
std::string methodsMarkdown();
/// The same as tab-separated text: name, kind, default (yes/no), summary.
std::string methodsText();

}  // namespace ades::harness
