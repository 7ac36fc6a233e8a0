// The camera output stage; the models are documented in camera_effects.hpp.
#include "ades/renderer/camera_effects.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace ades::renderer {
namespace {

double srgbToLinear(double c) {
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

/// Standard normal quantile (Acklam's rational approximation, one Halley step on erfc).
double normalQuantile(double p) {
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,
                                 -2.759285104469687e+02, 1.383577518672690e+02,
                                 -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02,
                                 -1.556989798598866e+02, 6.680131188771972e+01,
                                 -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01,
                                 -2.400758277161838e+00, -2.549732539343734e+00,
                                 4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01,
                                 2.445134137142996e+00, 3.754408661907416e+00};
  auto tail = [&](double q) {
    return (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
           ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  };
  double x;
  if (p < 0.02425) {
    x = tail(std::sqrt(-2 * std::log(p)));
  } else if (p > 1 - 0.02425) {
    x = -tail(std::sqrt(-2 * std::log(1 - p)));
  } else {
    const double q = p - 0.5, r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
  }
  const double e = 0.5 * std::erfc(-x / std::sqrt(2.0)) - p;
  const double u = e * std::sqrt(2 * M_PI) * std::exp(x * x / 2);
  return x - u / (1 + x * u / 2);
}

constexpr int kNormalTableBits = 16;

/// 2^16 normal quantiles at (i + 1/2) / 2^16, rescaled to exactly unit variance (the tails
/// beyond 4.2 sigma are missing). Indexed by uniform 16-bit numbers they are N(0, 1) draws.
const std::vector<float>& normalTable() {
  static const std::vector<float> table = [] {
    const int n = 1 << kNormalTableBits;
    std::vector<double> q(n);
    double sum2 = 0;
    for (int i = 0; i < n; ++i) {
      q[i] = normalQuantile((i + 0.5) / n);
      sum2 += q[i] * q[i];
    }
    const double scale = 1.0 / std::sqrt(sum2 / n);
    std::vector<float> t(n);
    for (int i = 0; i < n; ++i) t[i] = static_cast<float>(q[i] * scale);
    return t;
  }();
  return table;
}

/// splitmix64 (Steele, Lea, Flood 2014): a fast 64-bit generator passing BigCrush.
inline std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("CameraEffects: " + what);
}

}  // namespace

CameraEffects::CameraEffects(const sim::SensorParams& p, const sim::PinholeCamera& camera,
                             std::uint32_t seed)
    : p_(p),
      width_(camera.width()),
      height_(camera.height()),
      cx_(camera.cx()),
      cy_(camera.cy()),
      distortion_(camera.hasDistortion()),
      rng_(seed) {
  require(width_ >= 2 && height_ >= 2, "the frame must be at least 2x2");
  require(p.noise_sigma >= 0, "noise_sigma must be >= 0");
  require(p.shot_noise >= 0, "shot_noise must be >= 0");
  require(p.gain >= 0, "gain must be >= 0");
  require(p.exposure_time_s >= 0, "exposure_time_s must be >= 0");
  require(p.vignetting >= 0 && p.vignetting <= 1, "vignetting must be in [0, 1]");
  require(p.jpeg_quality >= 0 && p.jpeg_quality <= 100, "jpeg_quality must be in [0, 100]");
  require(!p.auto_exposure || p.auto_exposure_tau_s > 0, "auto_exposure_tau_s must be > 0");
  for (const double g : p.colour_cast)
    require(g >= 0 && std::isfinite(g), "colour_cast must be >= 0");
  require(p.saturation >= 0 && std::isfinite(p.saturation), "saturation must be >= 0");
  require(p.gamma > 0 && std::isfinite(p.gamma), "gamma must be > 0");
  require(p.black_level >= 0 && p.black_level <= 255, "black_level must be in [0, 255]");
  colour_mix_ = p.colour_cast != std::array<double, 3>{1.0, 1.0, 1.0} || p.saturation != 1.0 ||
                p.black_level != 0.0;
  if (p.gamma != 1.0) {
    gamma_lut_.resize(256);
    for (int v = 0; v < 256; ++v)
      gamma_lut_[static_cast<size_t>(v)] =
          cv::saturate_cast<std::uint8_t>(255.0 * std::pow(v / 255.0, 1.0 / p.gamma));
  }

  const std::uint64_t hi = rng_(), lo = rng_();
  noise_state_ = (hi << 32) | lo;

  const cv::Size size(width_, height_);
  for (double u : {0.0, width_ - 1.0})
    for (double v : {0.0, height_ - 1.0})
      r_corner_px_ = std::max(r_corner_px_, std::hypot(u - cx_, v - cy_));
  foe_ = Eigen::Vector2d(cx_, cy_ + camera.fy() * std::tan(camera.params().pitch_deg * M_PI / 180));
  for (double u : {0.0, width_ - 1.0})
    for (double v : {0.0, height_ - 1.0})
      r_foe_px_ = std::max(r_foe_px_, std::hypot(u - foe_.x(), v - foe_.y()));

  vignette_.create(size, CV_32FC1);
  for (int y = 0; y < height_; ++y) {
    float* g = vignette_.ptr<float>(y);
    for (int x = 0; x < width_; ++x) {
      const double r2 =
          ((x - cx_) * (x - cx_) + (y - cy_) * (y - cy_)) / (r_corner_px_ * r_corner_px_);
      g[x] = static_cast<float>(1.0 - p_.vignetting * r2);
    }
  }

  if (distortion_) {
    cv::Mat fx(size, CV_32FC1), fy(size, CV_32FC1);
    for (int y = 0; y < height_; ++y) {
      float* mx = fx.ptr<float>(y);
      float* my = fy.ptr<float>(y);
      for (int x = 0; x < width_; ++x) {
        const Eigen::Vector2d src = camera.undistort(Eigen::Vector2d(x, y));
        mx[x] = static_cast<float>(src.x());
        my[x] = static_cast<float>(src.y());
      }
    }
    cv::convertMaps(fx, fy, map_x_, map_y_, CV_16SC2);
    cv::Mat unused;
    cv::convertMaps(fx, fy, ids_map_, unused, CV_16SC2, /*nninterpolation=*/true);
  }

  const double read_var = p_.gain * p_.gain * p_.noise_sigma * p_.noise_sigma;
  const double shot_k = p_.gain * p_.shot_noise;
  noise_ = read_var > 0 || shot_k > 0;
  for (int v = 0; v < 256; ++v) {
    noise_std_[v] = static_cast<float>(std::sqrt(read_var + shot_k * v));
    linear_[v] = static_cast<float>(srgbToLinear(v / 255.0));
  }
  if (p_.jpeg_quality >= 1) jpeg_params_ = {cv::IMWRITE_JPEG_QUALITY, p_.jpeg_quality};

  work_.create(size, CV_32FC3);
  if (distortion_) remapped_.create(size, CV_32FC3);
  if (p_.exposure_time_s > 0) {
    blur_x0_.resize(width_);
    blur_wx_.resize(width_);
    blur_row_.resize(3 * static_cast<size_t>(width_));
  }
  if (noise_) normalTable();  // built once per process, not in the first frame
}

bool CameraEffects::active() const {
  return p_.exposure_time_s > 0 || p_.vignetting > 0 || distortion_ || noise_ ||
         p_.jpeg_quality >= 1 || p_.auto_exposure || colour_mix_ || !gamma_lut_.empty();
}

bool CameraEffects::motionBlur(const cv::Mat& bgr, double speed_mps) {
  const double s = std::abs(speed_mps) * p_.exposure_time_s / kTypicalDepthM;
  const double length_px = s * r_foe_px_;  // blur length at the farthest pixel
  if (!(length_px > 0.05)) return false;   // also catches a NaN speed
  const int n = std::clamp(static_cast<int>(std::ceil(length_px)), 2, kMaxBlurCopies);
  for (int k = 0; k < n; ++k) addZoomed(bgr, 1.0 + s * ((k + 0.5) / n - 0.5), 1.0f / n, k == 0);
  return true;
}

void CameraEffects::addZoomed(const cv::Mat& bgr, double m, float weight, bool first) {
  // Output pixel (x, y) samples the source at (foe + (x - foe) / m); the zoom is separable, so
  // interpolate each needed source row pair vertically, then gather along the row.
  auto source = [m](int out, double c, int size, int& i0) {
    const double src = std::clamp(c + (out - c) / m, 0.0, size - 1.0);  // replicated border
    i0 = std::min(static_cast<int>(src), size - 2);
    return static_cast<float>(src - i0);
  };
  for (int x = 0; x < width_; ++x) {
    int x0;
    blur_wx_[x] = source(x, foe_.x(), width_, x0);
    blur_x0_[x] = 3 * x0;
  }
  float* row = blur_row_.data();
  for (int y = 0; y < height_; ++y) {
    int y0;
    const float wy = source(y, foe_.y(), height_, y0);
    const std::uint8_t* a = bgr.ptr<std::uint8_t>(y0);
    const std::uint8_t* b = bgr.ptr<std::uint8_t>(y0 + 1);
    for (int i = 0; i < 3 * width_; ++i) row[i] = weight * (a[i] + wy * (b[i] - a[i]));
    float* out = work_.ptr<float>(y);
    for (int x = 0; x < width_; ++x, out += 3) {
      const float* p = row + blur_x0_[x];
      const float w = blur_wx_[x];
      const float v0 = p[0] + w * (p[3] - p[0]), v1 = p[1] + w * (p[4] - p[1]),
                  v2 = p[2] + w * (p[5] - p[2]);
      if (first) {
        out[0] = v0;
        out[1] = v1;
        out[2] = v2;
      } else {
        out[0] += v0;
        out[1] += v1;
        out[2] += v2;
      }
    }
  }
}

void CameraEffects::applyVignette() {
  for (int y = 0; y < height_; ++y) {
    float* px = work_.ptr<float>(y);
    const float* g = vignette_.ptr<float>(y);
    for (int x = 0; x < width_; ++x, px += 3) {
      px[0] *= g[x];
      px[1] *= g[x];
      px[2] *= g[x];
    }
  }
}

void CameraEffects::addNoise() {
  const float* table = normalTable().data();
  const std::uint64_t mask = (1u << kNormalTableBits) - 1;
  float* v = work_.ptr<float>();  // continuous: made by create()
  const size_t n = work_.total() * 3;
  for (size_t i = 0; i < n; i += 4) {
    std::uint64_t z = splitmix64(noise_state_);  // four 16-bit table indices
    for (size_t j = i; j < std::min(i + 4, n); ++j, z >>= kNormalTableBits) {
      const int level = std::clamp(static_cast<int>(v[j] + 0.5f), 0, 255);
      v[j] += noise_std_[level] * table[z & mask];
    }
  }
}

void CameraEffects::applyColour(cv::Mat& bgr) const {
  if (colour_mix_) {
    const float gb = static_cast<float>(p_.colour_cast[2]),
                gg = static_cast<float>(p_.colour_cast[1]),
                gr = static_cast<float>(p_.colour_cast[0]);
    const float sat = static_cast<float>(p_.saturation), black = static_cast<float>(p_.black_level);
    for (int y = 0; y < bgr.rows; ++y) {
      std::uint8_t* px = bgr.ptr<std::uint8_t>(y);
      for (int x = 0; x < bgr.cols; ++x, px += 3) {
        const float b = gb * px[0], g = gg * px[1], r = gr * px[2];
        const float luma = 0.114f * b + 0.587f * g + 0.299f * r;  // Rec. 601, encoded values
        px[0] = cv::saturate_cast<std::uint8_t>(luma + sat * (b - luma) + black);
        px[1] = cv::saturate_cast<std::uint8_t>(luma + sat * (g - luma) + black);
        px[2] = cv::saturate_cast<std::uint8_t>(luma + sat * (r - luma) + black);
      }
    }
  }
  if (!gamma_lut_.empty()) {
    const cv::Mat lut(1, 256, CV_8U, const_cast<std::uint8_t*>(gamma_lut_.data()));
    cv::LUT(bgr, lut, bgr);
  }
}

void CameraEffects::updateExposure(const cv::Mat& bgr, double dt_s) {
  if (!(dt_s > 0)) return;
  constexpr float kFloor = 1e-3f;  // linear luminance, keeps log() finite on black
  const int x0 = width_ / 8, x1 = width_ - width_ / 8, y0 = height_ / 2;
  double sum = 0;
  int n = 0;
  for (int y = y0; y < height_; y += 2) {
    const std::uint8_t* px = bgr.ptr<std::uint8_t>(y) + 3 * x0;
    float row = 0;
    for (int x = x0; x < x1; x += 2, px += 6, ++n)
      row += std::log(std::max(
          kFloor, 0.0722f * linear_[px[0]] + 0.7152f * linear_[px[1]] + 0.2126f * linear_[px[2]]));
    sum += row;
  }
  const double log_meter = sum / n;
  const double alpha = 1.0 - std::exp(-dt_s / p_.auto_exposure_tau_s);
  const double log_e = std::log(exposure_) + alpha * (std::log(kTargetLuminance) - log_meter);
  exposure_ = std::clamp(std::exp(log_e), kMinExposure, kMaxExposure);
}

void CameraEffects::warpIds(cv::Mat& ids) const {
  if (ids.cols != width_ || ids.rows != height_ || ids.channels() != 1)
    throw std::invalid_argument("CameraEffects::warpIds: expected a " + std::to_string(width_) +
                                "x" + std::to_string(height_) + " single-channel image");
  if (!distortion_) return;
  cv::remap(ids, ids_scratch_, ids_map_, cv::noArray(), cv::INTER_NEAREST, cv::BORDER_REPLICATE);
  ids_scratch_.copyTo(ids);
}

void CameraEffects::apply(cv::Mat& bgr, const EffectInputs& in) {
  if (bgr.type() != CV_8UC3 || bgr.cols != width_ || bgr.rows != height_)
    throw std::invalid_argument("CameraEffects::apply: expected a " + std::to_string(width_) + "x" +
                                std::to_string(height_) + " CV_8UC3 image");
  const bool blur = p_.exposure_time_s > 0 && motionBlur(bgr, in.ego_speed_mps);
  const bool vignette = p_.vignetting > 0;
  if (blur || vignette || distortion_ || noise_) {
    if (!blur) bgr.convertTo(work_, CV_32F);
    if (vignette) applyVignette();
    if (distortion_) {
      cv::remap(work_, remapped_, map_x_, map_y_, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
      cv::swap(work_, remapped_);
    }
    if (noise_) addNoise();
    work_.convertTo(bgr, CV_8U);  // rounds and saturates
  }
  applyColour(bgr);
  if (!jpeg_params_.empty()) {
    cv::imencode(".jpg", bgr, jpeg_buf_, jpeg_params_);
    cv::imdecode(jpeg_buf_, cv::IMREAD_COLOR, &bgr);
    if (bgr.type() != CV_8UC3 || bgr.cols != width_ || bgr.rows != height_)
      throw std::runtime_error("CameraEffects::apply: JPEG round trip failed");
  }
  if (p_.auto_exposure) updateExposure(bgr, in.frame_dt_s);
}

}  // namespace ades::renderer
