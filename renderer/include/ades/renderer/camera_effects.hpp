#pragma once
/// The camera's output stage: what a real sensor and lens do to a clean render. Seeded, so one
/// scenario always gives the same frames.
///
/// Stages, in order (each skipped when its parameter is off):
///  1. Motion blur: the camera moves forward by d = |speed| x exposure_time_s during the
///     exposure, so a point at depth Z and image offset r from the focus of expansion (FOE)
///     moves radially by r d / Z. The camera moves along the vehicle heading, pitch_deg below
///     its optical axis, so the FOE is (cx, cy + fy tan(pitch)), the heading's vanishing point
///     on the horizon (row 166.7 by default). With one typical depth for the whole frame
///     (kTypicalDepthM) this is a zoom about the FOE by 1 + s t, s = d / kTypicalDepthM,
///     t uniform in [-1/2, 1/2] over the exposure (the frame's pose is mid-exposure, so the blur
///     is centred on where ground truth projects). It is approximated by the mean of N bilinear
///     copies zoomed by 1 + s ((k + 1/2) / N - 1/2), k = 0..N-1 (midpoint rule), with
///     N = clamp(ceil(L), 2, kMaxBlurCopies), L = s r_foe the blur length in px at the pixel
///     centre farthest from the FOE; borders are replicated. Off below L = 0.05 px.
///  2. Vignetting: gain 1 - vignetting (r / r_corner)^2, r the distance from the principal
///     point (cx, cy), r_corner that of the farthest pixel centre; the corners are darkened by
///     exactly the vignetting fraction, the centre not at all.
///  3. Lens distortion: the render is the ideal pinhole image; each output (distorted) pixel
///     samples it at camera.undistort(pixel) (bilinear, border replicated), so a point lands
///     where camera.distort() puts it, as ground truth projects it.
///  4. Noise: each channel value v (8-bit levels, before rounding) gets Gaussian noise of
///     variance gain^2 noise_sigma^2 + gain shot_noise v (v rounded to a level for the lookup).
///     gain scales only the noise (the render's exposure already sets the brightness). The
///     normal deviates are a 65536-entry table of normal quantiles indexed by 16-bit slices of
///     a splitmix64 stream seeded from the std::mt19937 (seed): same seed, same frames.
///  5. Colour (ours; on the 8-bit image after the noise, before the JPEG, as a camera's ISP
///     does): each channel times colour_cast (r, g, b), then the saturation about the Rec. 601
///     luma Y = 0.299 R + 0.587 G + 0.114 B of those values (c -> Y + saturation (c - Y)), plus
///     black_level, rounded and saturated to 8 bits; then gamma through a 256-entry table,
///     255 (v / 255)^(1 / gamma) rounded. Each part is skipped at its neutral value (cast 1,
///     saturation 1, black level 0, gamma 1).
///  6. JPEG round trip at jpeg_quality (1..100).
///  7. Auto exposure: the meter is the log-average (geometric mean) of the linear luminance
///     Y = 0.2126 R + 0.7152 G + 0.0722 B (sRGB decoded, each pixel floored at 1e-3) over the
///     road region: the lower half of the output frame without its outer eighths left and right
///     (every second row and column). The sky is left out because it would set the exposure
///     for itself and darken the road (the mean over the central region underexposed the
///     default daylight road badly; docs/results.md). The log-average keeps the few bright
///     markings from doing the same. The target is Reinhard's key, mid grey
///     kTargetLuminance = 0.18 (sRGB 118/255, 0.46 x 255); the default daylight straight road
///     then settles near exposure 1. The frame was
///     rendered at exposure(), so with a linear response (the renderer's tone map is linear
///     below 0.8) the exposure that brings the meter to the target is exposure() x target /
///     meter; exposure() follows it with a first-order lag in log space:
///       log e <- log e + (1 - exp(-dt / tau)) log(kTargetLuminance / meter),
///     clamped to [kMinExposure, kMaxExposure]. In the closed loop (the harness renders the next
///     frame with exposure()) a step of scene brightness is thus followed exponentially with time
///     constant tau: after tau, log e has gone 1 - 1/e (63%) of the way. Fed one constant frame
///     (open loop), exposure() keeps moving by the same factor each frame until it clamps.
#include <array>
#include <cstdint>
#include <random>
#include <vector>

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
  static constexpr double kTypicalDepthM = 15.0;  ///< m, depth assumed for the motion blur
  static constexpr int kMaxBlurCopies = 6;        ///< zoomed copies averaged at most
  /// Auto-exposure target: log-average linear luminance of the road region, 0.18 (mid grey,
  /// sRGB 118/255).
  static constexpr double kTargetLuminance = 0.18;
  static constexpr double kMinExposure = 1.0 / 16.0;  ///< auto-exposure clamp
  static constexpr double kMaxExposure = 16.0;        ///< auto-exposure clamp

  /// Throws std::invalid_argument for negative noise, gain or exposure time, vignetting outside
  /// [0, 1], jpeg_quality outside [0, 100] or a non-positive tau with auto exposure.
  CameraEffects(const sim::SensorParams& p, const sim::PinholeCamera& camera, std::uint32_t seed);

  /// px, the focus of expansion of forward motion (centre of the motion blur).
  const Eigen::Vector2d& focusOfExpansion() const { return foe_; }
  /// Exposure multiplier to render the next frame with (auto exposure); 1 when off.
  double exposure() const { return exposure_; }
  /// Applies motion blur, vignetting, lens distortion, noise, colour and JPEG to bgr (CV_8UC3,
  /// camera size, else std::invalid_argument) in place, and updates the auto-exposure state from
  /// it.
  void apply(cv::Mat& bgr, const EffectInputs& in);
  /// Applies the lens distortion (nearest neighbour) to an ID buffer of the same view, so it
  /// lines up with the output frame and with PinholeCamera::project().
  void warpIds(cv::Mat& ids) const;
  /// True when any effect is enabled.
  bool active() const;

 private:
  /// Writes the motion-blurred bgr to work_; false (work_ untouched) when there is no blur.
  bool motionBlur(const cv::Mat& bgr, double speed_mps);
  /// Adds weight x (bgr zoomed by m about the FOE) to work_, or sets work_ to it when first.
  void addZoomed(const cv::Mat& bgr, double m, float weight, bool first);
  void applyVignette();
  void addNoise();
  void updateExposure(const cv::Mat& bgr, double dt_s);
  /// Stage 5: colour cast, saturation, black level and gamma, in place on CV_8UC3.
  void applyColour(cv::Mat& bgr) const;

  sim::SensorParams p_;
  int width_ = 0, height_ = 0;  ///< px, frame size
  double cx_ = 0, cy_ = 0;      ///< px, principal point (vignetting centre)
  double r_corner_px_ = 1;      ///< px, principal point to the farthest pixel centre
  Eigen::Vector2d foe_;         ///< px, focus of expansion (motion blur centre)
  double r_foe_px_ = 1;         ///< px, focus of expansion to the farthest pixel centre
  bool distortion_ = false;     ///< camera has lens distortion
  bool noise_ = false;          ///< some noise variance is non-zero
  double exposure_ = 1.0;
  std::mt19937 rng_;
  std::uint64_t noise_state_ = 0;  ///< splitmix64 state of the noise, seeded from rng_
  cv::Mat map_x_, map_y_;  ///< lens distortion remap (CV_16SC2 + CV_16UC1 fixed point), built once
  cv::Mat ids_map_;        ///< lens distortion remap, nearest pixel (CV_16SC2), built once
  mutable cv::Mat ids_scratch_;  ///< CV_32SC1, warpIds() output before it is copied back
  cv::Mat vignette_;             ///< CV_32FC1 gain, built once
  cv::Mat work_;                 ///< CV_32FC3, the image between the float stages (8-bit levels)
  cv::Mat remapped_;             ///< CV_32FC3, lens distortion output
  std::vector<int> blur_x0_;     ///< motion blur: per output column, 3 x left source column
  std::vector<float> blur_wx_;   ///< motion blur: per output column, weight of the right one
  std::vector<float> blur_row_;  ///< motion blur: one vertically interpolated source row
  std::array<float, 256> noise_std_{};   ///< 8-bit levels, noise std by signal level
  std::array<float, 256> linear_{};      ///< 8-bit sRGB level to linear 0..1
  bool colour_mix_ = false;              ///< cast, saturation or black level set
  std::vector<std::uint8_t> gamma_lut_;  ///< 256 entries when gamma != 1, else empty
  std::vector<int> jpeg_params_;
  std::vector<std::uint8_t> jpeg_buf_;
};

}  // namespace ades::renderer
