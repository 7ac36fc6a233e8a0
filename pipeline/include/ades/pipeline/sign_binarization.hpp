#pragma once
/// Thesis Section 4.1.1: red / non-red binarization (Eq. 4.1) with coefficients from the
/// frame's luminance (Eq. 4.3).
#include <opencv2/core.hpp>

namespace ades::pipeline {

struct BinarizationParams {
  bool dynamic = true;    ///< α, β from the frame's luminance (Eq. 4.3); false: the fixed values
  double alpha = 1.25;    ///< fixed α of Eq. 4.1 (Eq. 4.3 at Lmean = 0.5; the thesis gives none)
  double beta = 1.25;     ///< fixed β of Eq. 4.1
  int update_every = 10;  ///< frames between updates of α, β ("a specific period", 4.1.1; ours)
  /// Eq. 4.3 crop as fractions of the frame: x = W/2, y = H/4, w = W/2, h = H/2.
  double crop_x = 0.5, crop_y = 0.25, crop_w = 0.5, crop_h = 0.5;
};

/// Mean HSL lightness L = (max + min) / 2, in 0..1, over the Eq. 4.3 crop of a BGR frame.
double cropLuminance(const cv::Mat& bgr, const BinarizationParams& p = {});

/// α = β = 1 + Lmean / 2 (Eq. 4.3), Lmean in 0..1.
double coefficientFromLuminance(double l_mean);

/// Eq. 4.1: binary = 255 where r > α·g and r > β·b, else 0 (CV_8UC1, the size of bgr).
void binarizeRed(const cv::Mat& bgr, cv::Mat& binary, double alpha, double beta);

/// Keeps α, β between frames and refreshes them every `update_every` frames (4.1.1).
class RedBinarizer {
 public:
  explicit RedBinarizer(const BinarizationParams& p = {}) : p_(p) {}
  /// Binarizes the frame; l_mean, alpha, beta report the values in use.
  void apply(const cv::Mat& bgr, cv::Mat& binary);
  void reset() { frame_ = 0; }
  double lMean() const { return l_mean_; }
  double alpha() const { return alpha_; }
  double beta() const { return beta_; }

 private:
  BinarizationParams p_;
  long frame_ = 0;
  double l_mean_ = 0.5, alpha_ = 1.25, beta_ = 1.25;
};

}  // namespace ades::pipeline
