#pragma once
/// Thesis Section 4.1.1: red / non-red binarization (Eq. 4.1) with coefficients from the
/// frame's luminance (Eq. 4.3), and optional bad-light aids (ours, off by default).
#include <opencv2/core.hpp>

namespace ades::pipeline {

struct BinarizationParams {
  bool dynamic = true;    ///< α, β from the frame's luminance (Eq. 4.3); false: the fixed values
  double alpha = 1.25;    ///< fixed α of Eq. 4.1 (Eq. 4.3 at Lmean = 0.5; the thesis gives none)
  double beta = 1.25;     ///< fixed β of Eq. 4.1
  int update_every = 10;  ///< frames between updates of α, β ("a specific period", 4.1.1; ours)
  /// Eq. 4.3 crop as fractions of the frame: x = W/2, y = H/4, w = W/2, h = H/2.
  double crop_x = 0.5, crop_y = 0.25, crop_w = 0.5, crop_h = 0.5;

  // Bad-light aids (ours; the defaults leave Eq. 4.1 / 4.3 as the thesis gives them).

  /// Dynamic α, β clamped to [alpha_min, alpha_max], unitless (ours). The defaults are
  /// Eq. 4.3's own range (Lmean in 0..1 gives 1..1.5), so they change nothing.
  double alpha_min = 1.0;
  double alpha_max = 1.5;  ///< upper end of the clamp, unitless (ours)
  /// Gray-world colour-cast correction (ours): each channel is scaled so that the Eq. 4.3
  /// crop's channel means become equal, refreshed with α, β (also in fixed mode). Applied
  /// relative to red, r > α (m_r / m_g) g, r > β (m_r / m_b) b, through binarizeRed's
  /// per-red-value thresholds, so it costs nothing per pixel.
  bool cast_correction = false;
  /// Largest correction ratio m_r / m_g or m_r / m_b (and smallest 1 / it) the cast
  /// correction applies, unitless, so a frame full of red cannot switch Eq. 4.1 off (ours).
  double cast_max_ratio = 1.3;
  /// Chroma floor (ours): also require r − max(g, b) ≥ min_chroma, in 0..255 (g, b scaled
  /// by the cast gains when cast_correction is on); 0: off.
  int min_chroma = 0;
};

/// Statistics of the Eq. 4.3 crop of a BGR frame.
struct CropStats {
  double l_mean = 0.0;                              ///< mean HSL lightness (max + min) / 2, 0..1
  double b_mean = 0.0, g_mean = 0.0, r_mean = 0.0;  ///< channel means, 0..255
};

/// The Eq. 4.3 crop's mean lightness and channel means, in one pass.
CropStats cropStats(const cv::Mat& bgr, const BinarizationParams& p = {});

/// The bad-light setting (ours): Eq. 4.3 plus gray-world cast correction, α capped at 1.3
/// and a chroma floor of 20. With the GA it recovers most signs at dusk and many at night and in
/// fog, and leaves the day scenarios as they were (figures in docs/results.md).
inline BinarizationParams badLightBinarization() {
  BinarizationParams p;
  p.cast_correction = true;
  p.alpha_max = 1.3;
  p.min_chroma = 20;
  return p;
}

/// Mean HSL lightness L = (max + min) / 2, in 0..1, over the Eq. 4.3 crop of a BGR frame.
double cropLuminance(const cv::Mat& bgr, const BinarizationParams& p = {});

/// α = β = 1 + Lmean / 2 (Eq. 4.3), Lmean in 0..1.
double coefficientFromLuminance(double l_mean);

/// Per-channel gains of an Eq. 4.1 test, relative to red (gain_r = 1): the test becomes
/// r > α gain_g g, r > β gain_b b (and the chroma floor uses r, gain_g g, gain_b b).
struct ChannelGains {
  double g = 1.0;  ///< gain on green relative to red (unitless)
  double b = 1.0;  ///< gain on blue relative to red (unitless)
};

/// Gray-world gains from crop channel means: g = m_r / m_g, b = m_r / m_b, each clamped to
/// [1 / max_ratio, max_ratio] (ours).
ChannelGains grayWorldGains(const CropStats& s, double max_ratio);

/// Eq. 4.1: binary = 255 where r > α·g and r > β·b, else 0 (CV_8UC1, the size of bgr).
void binarizeRed(const cv::Mat& bgr, cv::Mat& binary, double alpha, double beta);

/// Eq. 4.1 with channel gains and a chroma floor (ours): 255 where r > α gains.g g,
/// r > β gains.b b and r − max(gains.g g, gains.b b) ≥ min_chroma (0..255; 0: no floor).
void binarizeRed(const cv::Mat& bgr, cv::Mat& binary, double alpha, double beta,
                 const ChannelGains& gains, int min_chroma);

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
  /// The cast-correction gains in use (1, 1 when cast_correction is off).
  const ChannelGains& gains() const { return gains_; }

 private:
  BinarizationParams p_;
  long frame_ = 0;
  double l_mean_ = 0.5, alpha_ = 1.25, beta_ = 1.25;
  ChannelGains gains_;
};

}  // namespace ades::pipeline
