#pragma once
/// The camera's output stage: what a real sensor and lens do to a clean render. Seeded, so one
/// scenario always gives the same frames.
#include <cstdint>
#include <random>

#include <opencv2/core.hpp>

#include "ades/sim/camera.hpp"
#include "ades/sim/scenario.hpp"

namespace ades::renderer {

/// Per-frame inputs of the effects.
struct EffectInputs {
  double ego_speed_mps = 0.0;       ///< m/s, for motion blur
  double frame_dt_s = 1.0 / 29.97;  ///< s, for the auto-exposure lag
};

class CameraEffects {
 public:
  CameraEffects(const sim::SensorParams& p, const sim::PinholeCamera& camera, std::uint32_t seed);

  /// Exposure multiplier to render the next frame with (auto exposure); 1 when off.
  double exposure() const { return exposure_; }
  /// Applies motion blur, vignetting, lens distortion, noise and JPEG to bgr (CV_8UC3) in place,
  /// and updates the auto-exposure state from it.
  void apply(cv::Mat& bgr, const EffectInputs& in);
  /// True when any effect is enabled.
  bool active() const;

 private:
  sim::SensorParams p_;
  double exposure_ = 1.0;
  std::mt19937 rng_;
  cv::Mat map_x_, map_y_;  ///< lens distortion remap, built once
  cv::Mat vignette_;       ///< CV_32FC1 gain, built once
  cv::Mat scratch_;
  double focal_px_ = 0.0;
};

}  // namespace ades::renderer
