#include "hough_accumulator.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace ades::pipeline {

void HoughAccumulator::setResolution(double theta_step_deg, double rho_step_px) {
  CV_Assert(theta_step_deg > 0.0 && theta_step_deg <= 90.0 && rho_step_px > 0.0);
  if (theta_step_deg == theta_step_deg_ && rho_step_px == rho_step_px_) return;
  theta_step_deg_ = theta_step_deg;
  rho_step_px_ = rho_step_px;
  const int n = static_cast<int>(std::lround(180.0 / theta_step_deg));
  cos_.resize(n);
  sin_.resize(n);
  for (int i = 0; i < n; ++i) {
    const double t = i * theta_step_deg * M_PI / 180.0;
    cos_[i] = static_cast<float>(std::cos(t) / rho_step_px);
    sin_[i] = static_cast<float>(std::sin(t) / rho_step_px);
  }
}

int HoughAccumulator::collectPoints(const cv::Mat& binary) {
  CV_Assert(binary.type() == CV_8UC1);
  xs_.clear();
  ys_.clear();
  for (int y = 0; y < binary.rows; ++y) {
    const uchar* row = binary.ptr<uchar>(y);
    int x = 0;
    // Markings are sparse: skip empty 8-pixel words without testing each byte.
    for (; x + 8 <= binary.cols; x += 8) {
      std::uint64_t word;
      std::memcpy(&word, row + x, sizeof word);
      if (!word) continue;
      for (int k = x; k < x + 8; ++k) {
        if (row[k]) {
          xs_.push_back(static_cast<float>(k));
          ys_.push_back(static_cast<float>(y));
        }
      }
    }
    for (; x < binary.cols; ++x) {
      if (row[x]) {
        xs_.push_back(static_cast<float>(x));
        ys_.push_back(static_cast<float>(y));
      }
    }
  }
  return static_cast<int>(xs_.size());
}

void HoughAccumulator::vote(cv::Size view_size) {
  CV_Assert(!cos_.empty() && view_size.width > 0 && view_size.height > 0);
  // theta in [0, 180) puts rho in [-(w - 1), hypot(w - 1, h - 1)]; one spare bin each side
  // keeps rounding and the local-maximum test in range.
  const double w1 = view_size.width - 1, h1 = view_size.height - 1;
  rho_offset_ = static_cast<int>(std::ceil(w1 / rho_step_px_)) + 1;
  num_rho_ = rho_offset_ + static_cast<int>(std::ceil(std::hypot(w1, h1) / rho_step_px_)) + 2;
  // A cell counts the pixels of a band rho_step wide across the view: far below int16 range
  // for any frame-sized view, and int16 halves the memory cleared and scanned per partition.
  CV_Assert((rho_step_px_ + 2.0) * (std::hypot(w1, h1) + 2.0) < 32767.0);
  const int num_theta = static_cast<int>(cos_.size());
  acc_.assign(static_cast<size_t>(num_theta) * num_rho_, 0);

  const int n = static_cast<int>(xs_.size());
  bins_.resize(n);
  const float* xs = xs_.data();
  const float* ys = ys_.data();
  int* bins = bins_.data();
  // Non-negative after the offset, so truncation of +0.5 rounds (and vectorises).
  const float bias = rho_offset_ + 0.5f;
  for (int t = 0; t < num_theta; ++t) {
    const float c = cos_[t], s = sin_[t];
    for (int i = 0; i < n; ++i) bins[i] = static_cast<int>(xs[i] * c + ys[i] * s + bias);
    int16_t* row = acc_.data() + static_cast<size_t>(t) * num_rho_;
    for (int i = 0; i < n; ++i) ++row[bins[i]];
  }
}

HoughPeak HoughAccumulator::bestLine() const {
  const int num_theta = static_cast<int>(cos_.size());
  int best = -1, best_t = 0;
  for (int t = 0; t < num_theta; ++t) {
    const int16_t* row = acc_.data() + static_cast<size_t>(t) * num_rho_;
    int16_t m = 0;
    for (int r = 0; r < num_rho_; ++r) m = std::max(m, row[r]);  // vectorises (pmaxsw)
    if (m > best) {
      best = m;
      best_t = t;
    }
  }
  const int16_t* row = acc_.data() + static_cast<size_t>(best_t) * num_rho_;
  const int best_r = static_cast<int>(std::find(row, row + num_rho_, best) - row);
  return {(best_r - rho_offset_) * rho_step_px_, best_t * theta_step_deg_, best};
}

HoughPeak HoughAccumulator::refine(const HoughPeak& peak, double band_px, int iterations) const {
  HoughPeak line = peak;
  const int n = static_cast<int>(xs_.size());
  for (int it = 0; it < iterations; ++it) {
    const double th = line.theta_deg * M_PI / 180.0;
    const double c = std::cos(th), s = std::sin(th);
    double sw = 0, mx = 0, my = 0;
    for (int i = 0; i < n; ++i) {
      if (std::abs(xs_[i] * c + ys_[i] * s - line.rho_px) <= band_px) {
        sw += 1;
        mx += xs_[i];
        my += ys_[i];
      }
    }
    if (sw < 2) break;
    mx /= sw;
    my /= sw;
    double sxx = 0, syy = 0, sxy = 0;
    for (int i = 0; i < n; ++i) {
      if (std::abs(xs_[i] * c + ys_[i] * s - line.rho_px) <= band_px) {
        const double dx = xs_[i] - mx, dy = ys_[i] - my;
        sxx += dx * dx;
        syy += dy * dy;
        sxy += dx * dy;
      }
    }
    if (sxx + syy <= 0) break;
    // Normal of the total-least-squares line: the scatter's minor axis.
    double nt = 0.5 * std::atan2(2 * sxy, sxx - syy) + M_PI / 2;
    if (nt >= M_PI) nt -= M_PI;
    line.theta_deg = nt * 180.0 / M_PI;
    line.rho_px = mx * std::cos(nt) + my * std::sin(nt);
  }
  return line;
}

void HoughAccumulator::topLines(int max_lines, int min_votes, std::vector<HoughPeak>& out) {
  out.clear();
  const int num_theta = static_cast<int>(cos_.size());
  peaks_.clear();
  auto at = [&](int t, int r) {
    return (t < 0 || t >= num_theta) ? 0 : acc_[static_cast<size_t>(t) * num_rho_ + r];
  };
  for (int t = 0; t < num_theta; ++t) {
    for (int r = 1; r + 1 < num_rho_; ++r) {
      const int v = at(t, r);
      // Same asymmetric test as cv::HoughLines, so a two-cell plateau yields one peak.
      if (v >= min_votes && v > at(t, r - 1) && v >= at(t, r + 1) && v > at(t - 1, r) &&
          v >= at(t + 1, r)) {
        peaks_.push_back({(r - rho_offset_) * rho_step_px_, t * theta_step_deg_, v});
      }
    }
  }
  std::stable_sort(peaks_.begin(), peaks_.end(),
                   [](const HoughPeak& a, const HoughPeak& b) { return a.votes > b.votes; });
  const size_t k = std::min(peaks_.size(), static_cast<size_t>(std::max(max_lines, 0)));
  out.assign(peaks_.begin(), peaks_.begin() + k);
}

}  // namespace ades::pipeline
