#include "ades/pipeline/sign_binarization.hpp"

#include <algorithm>

#include <opencv2/core.hpp>

namespace ades::pipeline {

CropStats cropStats(const cv::Mat& bgr, const BinarizationParams& p) {
  CV_Assert(bgr.type() == CV_8UC3 && !bgr.empty());
  const int x0 = std::clamp(static_cast<int>(p.crop_x * bgr.cols), 0, bgr.cols - 1);
  const int y0 = std::clamp(static_cast<int>(p.crop_y * bgr.rows), 0, bgr.rows - 1);
  const int w = std::clamp(static_cast<int>(p.crop_w * bgr.cols), 1, bgr.cols - x0);
  const int h = std::clamp(static_cast<int>(p.crop_h * bgr.rows), 1, bgr.rows - y0);
  // The mean of L = (max + min) / 2 is all Eq. 4.3 uses of the histogram.
  long sum_l = 0, sum_b = 0, sum_g = 0, sum_r = 0;
  for (int y = y0; y < y0 + h; ++y) {
    const cv::Vec3b* row = bgr.ptr<cv::Vec3b>(y);
    for (int x = x0; x < x0 + w; ++x) {
      const cv::Vec3b& v = row[x];
      sum_l += std::max({v[0], v[1], v[2]}) + std::min({v[0], v[1], v[2]});
      sum_b += v[0];
      sum_g += v[1];
      sum_r += v[2];
    }
  }
  const double n = static_cast<double>(w) * h;
  CropStats s;
  s.l_mean = static_cast<double>(sum_l) / (2.0 * 255.0 * n);
  s.b_mean = static_cast<double>(sum_b) / n;
  s.g_mean = static_cast<double>(sum_g) / n;
  s.r_mean = static_cast<double>(sum_r) / n;
  return s;
}

double cropLuminance(const cv::Mat& bgr, const BinarizationParams& p) {
  return cropStats(bgr, p).l_mean;
}

double coefficientFromLuminance(double l_mean) {
  return 1.0 + l_mean / 2.0;
}

ChannelGains grayWorldGains(const CropStats& s, double max_ratio) {
  const double hi = std::max(1.0, max_ratio), lo = 1.0 / hi;
  // A channel mean below 1/255 (a black crop) carries no cast information.
  const double r = std::max(s.r_mean, 1.0);
  ChannelGains k;
  k.g = std::clamp(r / std::max(s.g_mean, 1.0), lo, hi);
  k.b = std::clamp(r / std::max(s.b_mean, 1.0), lo, hi);
  return k;
}

namespace {

/// For each r in 0..255 the largest channel value v (green or blue) that still passes
/// r > coef gain v and, with a floor, r − gain v ≥ min_chroma; −1 when none does. Integer
/// tests in 1/256 steps: 256 r > round(256 coef gain) v and 256 r − round(256 gain) v ≥
/// 256 min_chroma.
void channelThresholds(double coef, double gain, int min_chroma, short* t) {
  const int ia = std::max(1, cvRound(coef * gain * 256.0));
  const int k = std::max(1, cvRound(gain * 256.0));
  for (int r = 0; r < 256; ++r) {
    int v = r == 0 ? -1 : std::min(255, (256 * r - 1) / ia);
    if (min_chroma > 0) {
      const int room = 256 * (r - min_chroma);
      v = std::min(v, room < 0 ? -1 : room / k);
    }
    t[r] = static_cast<short>(v);
  }
}

}  // namespace

void binarizeRed(const cv::Mat& bgr, cv::Mat& binary, double alpha, double beta) {
  binarizeRed(bgr, binary, alpha, beta, ChannelGains{}, 0);
}

void binarizeRed(const cv::Mat& bgr, cv::Mat& binary, double alpha, double beta,
                 const ChannelGains& gains, int min_chroma) {
  CV_Assert(bgr.type() == CV_8UC3);
  binary.create(bgr.size(), CV_8UC1);
  // Both tests of a channel are monotone in it, so per red value they reduce to one
  // threshold: the pixel is red iff g <= tg[r] and b <= tb[r]. Gains and the floor then
  // cost nothing per pixel.
  short tg[256], tb[256];
  channelThresholds(alpha, gains.g, min_chroma, tg);
  channelThresholds(beta, gains.b, min_chroma, tb);
  for (int y = 0; y < bgr.rows; ++y) {
    const uchar* in = bgr.ptr<uchar>(y);
    uchar* out = binary.ptr<uchar>(y);
    for (int x = 0; x < bgr.cols; ++x) {
      const int r = in[3 * x + 2];
      out[x] = static_cast<uchar>(-((in[3 * x + 1] <= tg[r]) & (in[3 * x] <= tb[r])));
    }
  }
}

void RedBinarizer::apply(const cv::Mat& bgr, cv::Mat& binary) {
  const bool refresh = frame_ % std::max(1, p_.update_every) == 0;
  if (!p_.dynamic) {
    alpha_ = p_.alpha;
    beta_ = p_.beta;
    const CropStats s = cropStats(bgr, p_);
    l_mean_ = s.l_mean;
    if (refresh)
      gains_ = p_.cast_correction ? grayWorldGains(s, p_.cast_max_ratio) : ChannelGains{};
  } else if (refresh) {
    const CropStats s = cropStats(bgr, p_);
    l_mean_ = s.l_mean;
    alpha_ = beta_ = std::clamp(coefficientFromLuminance(l_mean_), p_.alpha_min,
                                std::max(p_.alpha_min, p_.alpha_max));
    gains_ = p_.cast_correction ? grayWorldGains(s, p_.cast_max_ratio) : ChannelGains{};
  }
  ++frame_;
  binarizeRed(bgr, binary, alpha_, beta_, gains_, p_.min_chroma);
}

}  // namespace ades::pipeline
