#pragma once
/// Thesis-style (r, theta) scoring of detected lane lines against ground truth.
#include <cmath>
#include <utility>
#include <vector>

#include "ades/ground_truth/lane_ground_truth.hpp"
#include "ades/pipeline/polar_line.hpp"

namespace ades::ground_truth {

struct LaneMatchParams {
  double max_dtheta_deg = 5.0;  ///< deg, largest |dtheta| of a match
  double max_dr_px = 15.0;      ///< px, largest |dr| of a match
};

struct FrameLaneScore {
  int tp = 0;
  int fn = 0;
  int fp = 0;
  std::vector<std::pair<int, int>> matches;  ///< (ground-truth index, detection index)
};

/// One-to-one matching with the most matches, ties broken by the smallest summed normalised
/// distance.
FrameLaneScore scoreLanes(const std::vector<LaneBoundaryGt>& gt,
                          const std::vector<pipeline::PolarLine>& detections,
                          const LaneMatchParams& p = {});

/// Run totals. A rate with an empty denominator is NaN (written as null).
struct LaneScoreTotals {
  long tp = 0;
  long fn = 0;
  long fp = 0;
  void add(const FrameLaneScore& s) {
    tp += s.tp;
    fn += s.fn;
    fp += s.fp;
  }
  double recall() const { return tp + fn > 0 ? double(tp) / double(tp + fn) : NAN; }
  double precision() const { return tp + fp > 0 ? double(tp) / double(tp + fp) : NAN; }
  double f1() const {
    const double r = recall(), p = precision();
    if (std::isnan(r) || std::isnan(p)) return NAN;
    return r + p > 0 ? 2 * r * p / (r + p) : 0.0;
  }
};

}  // namespace ades::ground_truth
