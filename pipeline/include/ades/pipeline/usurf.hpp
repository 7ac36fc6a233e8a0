#pragma once
/// Thesis Section 5.1.3: U-SURF (upright SURF) interest points and 64-d descriptors, written
/// from Bay, Tuytelaars, Van Gool, "SURF: Speeded Up Robust Features" (ECCV 2006 / CVIU 2008),
/// since Debian's OpenCV has no xfeatures2d.
#include <array>
#include <vector>

#include <opencv2/core.hpp>

namespace ades::pipeline {

struct UsurfParams {
  int octaves = 3;    ///< octaves of the scale space (thesis Figure 5.5: octaves = 3)
  int intervals = 5;  ///< filter sizes per octave, >= 3 (thesis Figure 5.5: intervals = 5)
  /// Sampling step of the first octave, px; doubled per octave (Bay et al. 2008, Section 3.3).
  int init_sample = 2;
  /// Hessian determinant threshold on the 0..1 image, responses normalised by filter area
  /// (thesis 5.1.3, Figure 5.4: first run at 0.001).
  double threshold = 0.001;
  /// Retry (thesis 5.1.3: "run SURF several times by changing the parameters"): while fewer
  /// than min_points points are found, multiply the threshold by threshold_factor; 0: off.
  int min_points = 0;
  /// Threshold multiplier per retry, unitless (thesis 5.1.3: 0.001 -> 0.0001, so 0.1).
  double threshold_factor = 0.1;
  int max_retries = 2;      ///< at most this many retries (ours)
  bool descriptors = true;  ///< compute the 64-d upright descriptor (Bay et al. Section 4.2)
};

struct UsurfPoint {
  cv::Point2f pt;      ///< centre, px (sub-pixel, from the 3D quadratic fit)
  float scale = 0.0f;  ///< s = 1.2 L / 9, px (L: interpolated filter size, Bay et al. 3.3)
  float response = 0;  ///< Hessian determinant at the sample, normalised by filter area²
  /// sign(Dxx + Dyy): −1 for a bright blob on dark, +1 for a dark blob on bright (Bay et al.
  /// 4.3). The thesis (5.1.3) states the reverse convention in words; we follow the maths.
  int laplacian = 0;
  std::array<float, 64> descriptor{};  ///< unit length (Σdx, Σdy, Σ|dx|, Σ|dy|) × 4×4; zeros if off
};

/// Box filter size L, px, of interval `interval` in octave `octave` (both 0-based):
/// 9, 15, 21, 27; 15, 27, 39, 51; 27, 51, 75, 99; ... (Bay et al. 2008, Section 3.3).
int usurfFilterSize(int octave, int interval);

/// U-SURF interest points of a single-channel image (CV_8U scaled to 0..1, or CV_32F / CV_64F
/// already in 0..1). A non-empty CV_8U `mask` of the image's size keeps only points whose
/// rounded centre lies on a non-zero mask pixel (thesis 5.1.3: "black pixels" only).
std::vector<UsurfPoint> detectUsurf(const cv::Mat& gray, const UsurfParams& p = {},
                                    const cv::Mat& mask = cv::Mat());

}  // namespace ades::pipeline
