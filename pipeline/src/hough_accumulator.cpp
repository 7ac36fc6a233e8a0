#include "hough_accumulator.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include <opencv2/core/hal/intrin.hpp>

#if ADES_HOUGH_AVX2
#include <immintrin.h>
#endif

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

bool HoughAccumulator::cpuHasAvx2() {
#if ADES_HOUGH_AVX2
  return __builtin_cpu_supports("avx2");
#else
  return false;
#endif
}

bool HoughAccumulator::allowAvx2(bool allow) {
  avx2_ = allow && cpuHasAvx2();
  return avx2_;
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

int HoughAccumulator::sizeRho(cv::Size view_size) {
  CV_Assert(!cos_.empty() && view_size.width > 0 && view_size.height > 0);
  // theta in [0, 180) puts rho in [-(w - 1), hypot(w - 1, h - 1)]; one spare bin each side
  // keeps rounding and the local-maximum test in range.
  const double w1 = view_size.width - 1, h1 = view_size.height - 1;
  rho_offset_ = static_cast<int>(std::ceil(w1 / rho_step_px_)) + 1;
  num_rho_ = rho_offset_ + static_cast<int>(std::ceil(std::hypot(w1, h1) / rho_step_px_)) + 2;
  // A cell counts the pixels of a band rho_step wide across the view: far below int16 range
  // for any frame-sized view, and int16 halves the memory cleared and scanned per partition.
  CV_Assert((rho_step_px_ + 2.0) * (std::hypot(w1, h1) + 2.0) < 32767.0);
  return static_cast<int>(cos_.size());
}

void HoughAccumulator::vote(cv::Size view_size) {
  const int num_theta = sizeRho(view_size);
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

namespace {

// Bins of voteBest(): for each point trunc(x * c + y * s + bias), the same float operations in
// the same order as vote() (no FMA contraction: neither path enables FMA), as int16, with their
// minimum and maximum. Bins are in [0, 32767) (sizeRho()).
/// The scalar bins of points [i, n), folded into lo and hi.
void binsScalar(const float* xs, const float* ys, int i, int n, float c, float s, float bias,
                uint16_t* bins, int& lo, int& hi) {
  int l = lo, h = hi;
  for (; i < n; ++i) {
    const int b = static_cast<int>(xs[i] * c + ys[i] * s + bias);
    bins[i] = static_cast<uint16_t>(b);
    l = std::min(l, b);
    h = std::max(h, b);
  }
  lo = l;
  hi = h;
}

void binsSimd128(const float* xs, const float* ys, int n, float c, float s, float bias,
                 uint16_t* bins, int& lo, int& hi) {
  lo = std::numeric_limits<int16_t>::max();
  hi = 0;
#if CV_SIMD128
  if (n >= 8) {
    const cv::v_float32x4 vc = cv::v_setall_f32(c), vs = cv::v_setall_f32(s),
                          vb = cv::v_setall_f32(bias);
    cv::v_int16x8 vlo = cv::v_setall_s16(std::numeric_limits<int16_t>::max());
    cv::v_int16x8 vhi = cv::v_setzero_s16();
    // The last vector overlaps the previous one instead of a scalar tail: same bins rewritten.
    for (int i = 0;; i += 8) {
      if (i + 8 > n) i = n - 8;
      const cv::v_float32x4 f0 = cv::v_load(xs + i) * vc + cv::v_load(ys + i) * vs + vb;
      const cv::v_float32x4 f1 = cv::v_load(xs + i + 4) * vc + cv::v_load(ys + i + 4) * vs + vb;
      const cv::v_int16x8 b = cv::v_pack(cv::v_trunc(f0), cv::v_trunc(f1));
      cv::v_store(reinterpret_cast<int16_t*>(bins + i), b);
      vlo = cv::v_min(vlo, b);
      vhi = cv::v_max(vhi, b);
      if (i + 8 == n) break;
    }
    lo = cv::v_reduce_min(vlo);
    hi = cv::v_reduce_max(vhi);
    return;
  }
#endif
  binsScalar(xs, ys, 0, n, c, s, bias, bins, lo, hi);
}

#if ADES_HOUGH_AVX2
// binsSimd128() with 8-float vectors, for CPUs that have AVX2 (checked at run time; the build
// stays baseline x86-64). target("avx2") does not enable FMA, so the rounding is unchanged.
__attribute__((target("avx2"))) void binsAvx2(const float* xs, const float* ys, int n, float c,
                                              float s, float bias, uint16_t* bins, int& lo,
                                              int& hi) {
  if (n < 16) return binsSimd128(xs, ys, n, c, s, bias, bins, lo, hi);
  const __m256 vc = _mm256_set1_ps(c), vs = _mm256_set1_ps(s), vb = _mm256_set1_ps(bias);
  __m256i vlo = _mm256_set1_epi16(std::numeric_limits<int16_t>::max());
  __m256i vhi = _mm256_setzero_si256();
  for (int i = 0;; i += 16) {
    if (i + 16 > n) i = n - 16;  // overlapping last vector, as in binsSimd128()
    const __m256 f0 = _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(_mm256_loadu_ps(xs + i), vc),
                                                  _mm256_mul_ps(_mm256_loadu_ps(ys + i), vs)),
                                    vb);
    const __m256 f1 = _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(_mm256_loadu_ps(xs + i + 8), vc),
                                                  _mm256_mul_ps(_mm256_loadu_ps(ys + i + 8), vs)),
                                    vb);
    // packs works within 128-bit lanes: restore point order with a 64-bit permute.
    const __m256i b = _mm256_permute4x64_epi64(
        _mm256_packs_epi32(_mm256_cvttps_epi32(f0), _mm256_cvttps_epi32(f1)), 0xD8);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(bins + i), b);
    vlo = _mm256_min_epi16(vlo, b);
    vhi = _mm256_max_epi16(vhi, b);
    if (i + 16 == n) break;
  }
  // Reduced in registers (a spill read back lane by lane would stall on store forwarding).
  // Bins are non-negative, so the unsigned minpos applies; the maximum is the minimum of ~b.
  const __m128i l = _mm_min_epi16(_mm256_castsi256_si128(vlo), _mm256_extracti128_si256(vlo, 1));
  const __m128i h = _mm_max_epi16(_mm256_castsi256_si128(vhi), _mm256_extracti128_si256(vhi, 1));
  lo = _mm_cvtsi128_si32(_mm_minpos_epu16(l)) & 0xFFFF;
  hi =
      0xFFFF - (_mm_cvtsi128_si32(_mm_minpos_epu16(_mm_xor_si128(h, _mm_set1_epi32(-1)))) & 0xFFFF);
}
#endif

}  // namespace

HoughPeak HoughAccumulator::voteBest(cv::Size view_size) {
  const int num_theta = sizeRho(view_size);
  const int n = static_cast<int>(xs_.size());
  if (n == 0) return {-rho_offset_ * rho_step_px_, 0.0, 0};   // bestLine() of an empty grid
  if (num_rho_ + 16 > std::numeric_limits<int16_t>::max()) {  // bins beyond int16 (fine rho)
    vote(view_size);
    return bestLine();
  }
  constexpr int kLanes = 8;  // int16 lanes of a 128-bit vector
  // Consecutive points (neighbours in a row) often hit the same bin: alternating them over
  // kSubRows copies of the row breaks the store-to-load chain of their increments.
  constexpr int kSubRows = 4;
  // The row voted next was cleared kRing thetas ago: its zeroing (wide stores) has retired by
  // then, so the narrow increments do not stall on a forwarding from a pending wide store.
  constexpr int kRing = 4;
  const int stride = (num_rho_ + kLanes - 1) / kLanes * kLanes;
  const size_t ring_size = static_cast<size_t>(kSubRows) * stride;
  if (row_.size() < kRing * ring_size) row_.assign(kRing * ring_size, 0);
  // Two bin buffers: theta t + 1's bins are computed before theta t's are voted, so the
  // scalar loads of the votes never wait on the forwarding of a just-issued vector store
  // (which stalls for 256-bit stores on the AVX2 path).
  const size_t bins_stride = (static_cast<size_t>(n) + 15) / 16 * 16;
  bins16_.resize(2 * bins_stride);
  const float* xs = xs_.data();
  const float* ys = ys_.data();
  const float bias = rho_offset_ + 0.5f;
  int lo_next = 0, hi_next = 0;
  auto computeBins = [&](int t) {
    uint16_t* out = bins16_.data() + (t & 1) * bins_stride;
#if ADES_HOUGH_AVX2
    if (avx2_) return binsAvx2(xs, ys, n, cos_[t], sin_[t], bias, out, lo_next, hi_next);
#endif
    binsSimd128(xs, ys, n, cos_[t], sin_[t], bias, out, lo_next, hi_next);
  };
  int best = -1, best_t = 0, best_r = 0;
  // Max of theta t's row over the touched bins [lo, hi], in whole vectors (the rest of the row
  // is zero), then the row is cleared. Thetas are scanned in increasing order, each taking the
  // lead only with strictly more votes and at its first bin: bestLine()'s tie rule.
  auto scanRow = [&](int t, int lo, int hi) {
    int16_t* row = row_.data() + (t % kRing) * ring_size;
    const int r0 = lo / kLanes * kLanes, r1 = (hi / kLanes + 1) * kLanes;
    int m = 0;
    int r = r0;
#if CV_SIMD128
    cv::v_int16x8 vm = cv::v_setzero_s16();
    for (; r < r1; r += kLanes) {
      cv::v_int16x8 v = cv::v_load(row + r);
      for (int k = 1; k < kSubRows; ++k) v = v + cv::v_load(row + k * stride + r);
      vm = cv::v_max(vm, v);
    }
    m = cv::v_reduce_max(vm);
#endif
    for (; r < r1; ++r) {
      int v = 0;
      for (int k = 0; k < kSubRows; ++k) v += row[k * stride + r];
      m = std::max(m, v);
    }
    if (m > best) {
      best = m;
      best_t = t;
      for (r = r0; r < r1; ++r) {
        int v = 0;
        for (int k = 0; k < kSubRows; ++k) v += row[k * stride + r];
        if (v == m) {
          best_r = r;
          break;
        }
      }
    }
    // Cleared inline (a memset call per row costs more than these few vectors).
    for (int k = 0; k < kSubRows; ++k) {
      int16_t* sub = row + k * stride;
#if CV_SIMD128
      for (r = r0; r < r1; r += kLanes) cv::v_store(sub + r, cv::v_setzero_s16());
#else
      std::fill(sub + r0, sub + r1, int16_t{0});
#endif
    }
  };
  computeBins(0);
  int lo_prev = 0, hi_prev = 0;
  for (int t = 0; t < num_theta; ++t) {
    int16_t* row = row_.data() + (t % kRing) * ring_size;
    const uint16_t* bins = bins16_.data() + (t & 1) * bins_stride;
    const int lo = lo_next, hi = hi_next;
    if (t + 1 < num_theta) computeBins(t + 1);
    int i = 0;
    for (; i + kSubRows <= n; i += kSubRows) {
      for (int k = 0; k < kSubRows; ++k) ++row[k * stride + bins[i + k]];
    }
    for (; i < n; ++i) ++row[bins[i]];
    // The previous theta is scanned now, not this one: its increments have retired, so the
    // vector loads of the scan do not wait on forwarding from the narrow stores just issued.
    if (t > 0) scanRow(t - 1, lo_prev, hi_prev);
    lo_prev = lo;
    hi_prev = hi;
  }
  scanRow(num_theta - 1, lo_prev, hi_prev);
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
