#pragma once
/// Scores sign classification (thesis Tables 5.3-5.5). On properly detected signs (a detection
/// matched to a target face, sign_scoring.hpp) the predicted catalog id is right or wrong
/// ("unknown", -1, is wrong); the overall system (Table 5.5) counts a target view as right only
/// when it is detected and classified right. Confusion matrices per shape.
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "ades/ground_truth/sign_ground_truth.hpp"
#include "ades/ground_truth/sign_scoring.hpp"
#include "ades/pipeline/sign_types.hpp"

namespace ades::ground_truth {

/// Totals for one shape family (or both).
struct ClassificationTotals {
  long n = 0;                ///< properly detected signs classified (Tables 5.3, 5.4)
  long correct = 0;          ///< of those, the right catalog id
  long unknown = 0;          ///< of those, "unknown" (below the match threshold / no features)
  long system_gt = 0;        ///< target views (Table 5.5's denominator)
  long system_correct = 0;   ///< of those, detected and classified right
  double errorRate() const;  ///< 1 - correct / n; NaN when n = 0
  double systemErrorRate() const;  ///< 1 - system_correct / system_gt; NaN when 0
};

/// Rows: true catalog id; columns: predicted id (-1 = unknown). Counts.
using ConfusionMatrix = std::map<std::pair<int, int>, long>;

class ClassificationAccumulator {
 public:
  /// One frame: the ground truth, the detections (class_id filled by a model) and their
  /// detection score from scoreSigns on the same gt and detections.
  void add(const std::vector<SignGt>& gt, const std::vector<pipeline::SignDetection>& detections,
           const SignFrameScore& score);
  /// One crop with a known class (training / test sets, real crops).
  void addSample(pipeline::SignShape shape, int true_id, int predicted_id);

  ClassificationTotals totals(pipeline::SignShape s) const;
  ClassificationTotals overall() const;  ///< both shapes summed
  const ConfusionMatrix& confusion(pipeline::SignShape s) const;

 private:
  std::map<pipeline::SignShape, ClassificationTotals> totals_;
  std::map<pipeline::SignShape, ConfusionMatrix> confusion_;
};

/// The confusion matrix as CSV: header "true\\predicted,<id>...,unknown", one row per true id
/// (ids from `ids` in that order, then any other id seen), counts. keys: id -> catalog key for
/// the labels ("104 speed_limit_50"); ids missing from keys print as numbers.
std::string confusionCsv(const ConfusionMatrix& m, const std::vector<int>& ids,
                         const std::map<int, std::string>& keys);

}  // namespace ades::ground_truth
