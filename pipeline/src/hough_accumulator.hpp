#pragma once
/// Line Hough transform over a binary image view (private to the pipeline library).
/// Hand-written rather than cv::HoughLines so the cos/sin tables, point list and accumulator
/// are reused across the 28 MHT partitions and across frames (no per-call allocation), the
/// rho range is sized to the partition and empty partitions are skipped.
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

// voteBest() computes its bins with AVX2 when the CPU has it (GCC / Clang on x86-64 only).
#if (defined(__GNUC__) || defined(__clang__)) && defined(__x86_64__)
#define ADES_HOUGH_AVX2 1
#else
#define ADES_HOUGH_AVX2 0
#endif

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

  /// Lets voteBest() use AVX2 when the CPU has it (the default), or keeps it on 128-bit
  /// vectors (tests compare the two). Returns whether AVX2 is used.
  bool allowAvx2(bool allow);

  /// Collects the nonzero pixels of `binary` (CV_8UC1 view). Returns their number, which
  /// bounds the votes of any line, so callers can skip vote() when it is too small.
  int collectPoints(const cv::Mat& binary);

  /// Votes the collected points into a cleared accumulator sized for a view of that size.
  void vote(cv::Size view_size);

  /// The cell with most votes (first in theta-major order on ties).
  HoughPeak bestLine() const;

  /// The peak vote() then bestLine() would give for the collected points, without keeping the
  /// accumulator: each theta row is voted into a small reused buffer, scanned and cleared.
  /// Afterwards bestLine() and topLines() are not valid until the next vote().
  HoughPeak voteBest(cv::Size view_size);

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
  std::vector<int> bins_;         // per-point bin for one theta
  std::vector<int16_t> acc_;      // [theta][rho]
  std::vector<uint16_t> bins16_;  // voteBest(): per-point bin for one theta
  std::vector<int16_t> row_;      // voteBest(): a ring of theta rows, each in kSubRows copies
  /// Sizes num_rho_ and rho_offset_ for a view; returns the number of thetas.
  int sizeRho(cv::Size view_size);
  int num_rho_ = 0;
  int rho_offset_ = 0;  // bin of rho = 0
  std::vector<HoughPeak> peaks_;
  static bool cpuHasAvx2();
  bool avx2_ = cpuHasAvx2();  // voteBest() runs binsAvx2()
};

}  // namespace ades::pipeline
