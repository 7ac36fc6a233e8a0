#pragma once
/// Scores sign detections against sign ground truth, per shape family (thesis Tables 4.1 and
/// 4.2: true positives and misses sum to 100%; false positives are detections where no sign
/// is, Section 4.2).
#include <map>
#include <optional>
#include <set>
#include <vector>

#include <opencv2/core.hpp>

#include "ades/ground_truth/sign_ground_truth.hpp"
#include "ades/pipeline/sign_types.hpp"

namespace ades::ground_truth {

struct SignScoreParams {
  double min_iou = 0.5;  ///< a detection matches a ground-truth face at this IoU or more
};

/// The detector shape a catalog class is a target of: red-rimmed white circles and vertex-up
/// triangles (sim::SignClass::red_rim). Others (blue discs, stop, yield, rectangles, ...) give
/// nullopt: they are don't-care for the detector.
std::optional<pipeline::SignShape> targetShape(int class_id);

/// What became of one detection.
enum class DetectionOutcome {
  kTruePositive,   ///< matched a counted target of its shape
  kFalsePositive,  ///< no sign there (and no duplicate of a matched one)
  kDontCare,       ///< on a sign that is not a counted target of its shape: neither
};

struct SignShapeCounts {
  long gt = 0;  ///< counted targets of the shape
  long tp = 0;
  long fn = 0;
  long fp = 0;
};

struct SignFrameScore {
  std::map<pipeline::SignShape, SignShapeCounts> by_shape;  ///< both shapes always present
  std::vector<DetectionOutcome> outcomes;                   ///< per detection, in input order
  std::vector<int> matched_gt;  ///< per detection: index into gt when a TP, else -1
};

/// One frame. Per shape: counted targets and detections of that shape are matched one to one,
/// greedily by IoU (highest first), at IoU >= min_iou. An unmatched detection is don't-care
/// when it overlaps any other ground-truth face (not counted, another shape's target, not a
/// target) at IoU >= min_iou, else a false positive; a second detection on a matched target
/// is a false positive.
SignFrameScore scoreSigns(const std::vector<SignGt>& gt,
                          const std::vector<pipeline::SignDetection>& detections,
                          const SignScoreParams& p = {});

/// Rates over frames for one shape. NaN when undefined (no ground truth / no detections).
struct SignShapeTotals {
  long gt = 0, tp = 0, fn = 0, fp = 0;
  long frames = 0;
  double tpr() const;         ///< tp / gt
  double missRate() const;    ///< fn / gt (tpr + miss rate = 1)
  double fpPerFrame() const;  ///< fp / frames
  double precision() const;   ///< tp / (tp + fp)
};

/// Per track: a target sign instance counts as detected when it is matched in at least one
/// frame while counted.
struct SignTrackTotals {
  long gt = 0;         ///< target instances counted in at least one frame
  long detected = 0;   ///< of those, matched in at least one frame
  double tpr() const;  ///< detected / gt
};

/// Accumulates frame scores over a run.
class SignScoreAccumulator {
 public:
  void add(const std::vector<SignGt>& gt, const std::vector<pipeline::SignDetection>& detections,
           const SignFrameScore& score);
  SignShapeTotals frames(pipeline::SignShape s) const;
  SignTrackTotals tracks(pipeline::SignShape s) const;
  /// Detector tracks (distinct track ids) never matched to a target: false tracks.
  long falseTracks() const;

 private:
  std::map<pipeline::SignShape, SignShapeTotals> totals_;
  std::map<pipeline::SignShape, std::set<int>> gt_instances_, detected_instances_;
  std::set<int> track_ids_, matched_track_ids_;
  long frames_ = 0;
};

/// One-to-one greedy IoU matching of boxes (highest IoU first, ties by index). Returns for
/// each detection the index of its ground-truth box or -1. Shared with `ades detect`'s
/// evaluation on real images.
std::vector<int> matchBoxes(const std::vector<cv::Rect2d>& gt,
                            const std::vector<cv::Rect2d>& detections, double min_iou);

}  // namespace ades::ground_truth
