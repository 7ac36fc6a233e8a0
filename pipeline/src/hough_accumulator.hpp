#pragma once
/// Line Hough transform over a binary image view (private to the pipeline library).
/// Hand-written rather than cv::HoughLines so the cos/sin tables, point list and accumulator
/// are reused across the 28 MHT partitions and across frames (no per-call allocation), the
/// rho range is sized to the partition and empty partitions are skipped.
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

namespace ades::pipeline {

/// One accumulator cell, in the view's own frame: origin at its top-left pixel, y DOWN, so
/// x cos(theta) + y sin(theta) = rho (OpenCV's HoughLines convention).
struct HoughPeak {
  double rho_px = 0.0;     ///< px
  double theta_deg = 0.0;  ///< deg, in [0, 180)
  int votes = 0;           ///< pixels on the line
};

class HoughAccumulator {
 public:
  /// Sets the resolution; tables are rebuilt only when it changes.
  void setResolution(double theta_step_deg, double rho_step_px);

  /// Collects the nonzero pixels of `binary` (CV_8UC1 view). Returns their number, which
  /// bounds the votes of any line, so callers can skip vote() when it is too small.
  int collectPoints(const cv::Mat& binary);

  /// Votes the collected points into a cleared accumulator sized for a view of that size.
  void vote(cv::Size view_size);

  /// The cell with most votes (first in theta-major order on ties).
  HoughPeak bestLine() const;

  /// Total-least-squares fit of the collected points within band_px of the line, repeated
  /// around each new fit; votes unchanged. Keeps the line when too few points are near it.
  HoughPeak refine(const HoughPeak& peak, double band_px, int iterations) const;

  /// Local maxima (4-neighbourhood, as cv::HoughLines) with votes >= min_votes, most votes
  /// first, at most max_lines.
  void topLines(int max_lines, int min_votes, std::vector<HoughPeak>& out);

 private:
  double theta_step_deg_ = 0.0;
  double rho_step_px_ = 0.0;
  std::vector<float> cos_;  // cos(theta) / rho_step
  std::vector<float> sin_;  // sin(theta) / rho_step
  std::vector<float> xs_, ys_;
  std::vector<int> bins_;     // per-point bin for one theta
  std::vector<int16_t> acc_;  // [theta][rho]
  int num_rho_ = 0;
  int rho_offset_ = 0;  // bin of rho = 0
  std::vector<HoughPeak> peaks_;
};

}  // namespace ades::pipeline
