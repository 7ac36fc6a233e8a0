// U-SURF (thesis Section 5.1.3; Bay et al. 2006 / 2008).
#include "ades/pipeline/usurf.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <memory>

#include <opencv2/imgproc.hpp>

namespace ades::pipeline {
namespace {

/// A CV_64F integral image ((H + 1) × (W + 1)) with box sums over the H × W image.
struct Integral {
  const double* data = nullptr;
  size_t stride = 0;  ///< elements per row
  int h = 0, w = 0;   ///< image height and width, px

  Integral(const double* data, int h, int w)
      : data(data), stride(static_cast<size_t>(w) + 1), h(h), w(w) {}

  double at(int r, int c) const { return data[static_cast<size_t>(r) * stride + c]; }

  /// Sum over rows [row, row + rows) and columns [col, col + cols), the rectangle clipped to
  /// the image.
  double box(int row, int col, int rows, int cols) const {
    const int r0 = std::clamp(row, 0, h), r1 = std::clamp(row + rows, 0, h);
    const int c0 = std::clamp(col, 0, w), c1 = std::clamp(col + cols, 0, w);
    return at(r1, c1) - at(r0, c1) - at(r1, c0) + at(r0, c0);
  }
};

/// Hessian determinant (and trace sign) of one filter size on one octave's sampling grid,
/// computed on first access (a memo behind const accessors): suppression rejects most
/// samples after a few neighbours and a mask leaves many out, so on sign crops only about a
/// third of the samples are ever computed. Values are those of computing every sample.
class ResponseLayer {
 public:
  /// response, laplacian, done: rows × cols each, owned by the caller.
  ResponseLayer(const Integral& s, int filter, int step, int rows, int cols, float* response,
                signed char* laplacian, unsigned char* done)
      : filter(filter),
        step(step),
        rows(rows),
        cols(cols),
        s_(&s),
        b_((filter - 1) / 2),
        l_(filter / 3),
        inv_area_(1.0 / (static_cast<double>(filter) * filter)),
        response_(response),
        laplacian_(laplacian),
        done_(done) {
    std::fill_n(done_, static_cast<size_t>(rows) * cols, 0);
    // The eight boxes of compute(), rows [r0, r1) × columns [c0, c1) about the sample, as
    // integral-image offsets of the corners (r1, c1), (r0, c1), (r1, c0), (r0, c0).
    const int b = b_, l = l_;
    const int boxes[8][4] = {{-l + 1, l, -b, b + 1}, {-l + 1, l, -l / 2, -l / 2 + l},
                             {-b, b + 1, -l + 1, l}, {-l / 2, -l / 2 + l, -l + 1, l},
                             {-l, 0, 1, l + 1},      {1, l + 1, -l, 0},
                             {-l, 0, -l, 0},         {1, l + 1, 1, l + 1}};
    const auto at = [&](int r, int c) {
      return static_cast<std::ptrdiff_t>(r) * static_cast<std::ptrdiff_t>(s.stride) + c;
    };
    for (int i = 0; i < 8; ++i) {
      const int r0 = boxes[i][0], r1 = boxes[i][1], c0 = boxes[i][2], c1 = boxes[i][3];
      offsets_[4 * i] = at(r1, c1);
      offsets_[4 * i + 1] = at(r0, c1);
      offsets_[4 * i + 2] = at(r1, c0);
      offsets_[4 * i + 3] = at(r0, c0);
    }
  }

  int filter = 0;  ///< box filter size L, px
  int step = 0;    ///< sampling step, px
  int rows = 0, cols = 0;

  float at(int r, int c) const {
    const size_t k = static_cast<size_t>(r) * cols + c;
    if (!done_[k]) compute(r, c, k);
    return response_[k];
  }
  int laplacian(int r, int c) const {
    const size_t k = static_cast<size_t>(r) * cols + c;
    if (!done_[k]) compute(r, c, k);
    return laplacian_[k];
  }

 private:
  /// Bay et al. Figure 1: Dxx, Dyy as +1 −2 +1 lobes, Dxy as four ±1 quadrants, all within
  /// [y − b, y + b] × [x − b, x + b] of the sample's pixel (y, x).
  void compute(int ri, int ci, size_t k) const {
    const Integral& s = *s_;
    const int b = b_, l = l_, filter = this->filter;
    const int r = ri * step, c = ci * step;
    double dxx, dyy, dxy;
    if (r - b >= 0 && r + b + 1 <= s.h && c - b >= 0 && c + b + 1 <= s.w) {
      // Inside: Integral::box without clamping, the same arithmetic (and result).
      const double* q = s.data + static_cast<size_t>(r) * s.stride + c;
      const std::ptrdiff_t* o = offsets_.data();
      auto box = [q](const std::ptrdiff_t* o4) {
        return q[o4[0]] - q[o4[1]] - q[o4[2]] + q[o4[3]];
      };
      dxx = box(o) - 3.0 * box(o + 4);
      dyy = box(o + 8) - 3.0 * box(o + 12);
      dxy = box(o + 16) + box(o + 20) - box(o + 24) - box(o + 28);
    } else {
      dxx = s.box(r - l + 1, c - b, 2 * l - 1, filter) -
            3.0 * s.box(r - l + 1, c - l / 2, 2 * l - 1, l);
      dyy = s.box(r - b, c - l + 1, filter, 2 * l - 1) -
            3.0 * s.box(r - l / 2, c - l + 1, l, 2 * l - 1);
      dxy = s.box(r - l, c + 1, l, l) + s.box(r + 1, c - l, l, l) - s.box(r - l, c - l, l, l) -
            s.box(r + 1, c + 1, l, l);
    }
    dxx *= inv_area_;
    dyy *= inv_area_;
    dxy *= inv_area_;
    response_[k] = static_cast<float>(dxx * dyy - 0.81 * dxy * dxy);  // w = 0.9
    laplacian_[k] = (dxx + dyy >= 0.0) ? 1 : -1;
    done_[k] = 1;
  }

  const Integral* s_;
  int b_, l_;  ///< half size and lobe, px
  double inv_area_;
  std::array<std::ptrdiff_t, 32> offsets_{};  ///< corners of the boxes inside the image
  float* response_;                           ///< valid where done_
  signed char* laplacian_;
  unsigned char* done_;
};

/// Row / column border of the suppression loop whose top layer has filter `top` and `step`:
/// samples [border + 1, n − border) are examined, so the top filter fits the image.
int suppressionBorder(int top, int step) {
  return (top + 1) / (2 * step);
}

/// Strict maximum of the 3×3×3 neighbourhood of (r, c) in m, t (above) and b (below).
bool isMaximum(const ResponseLayer& t, const ResponseLayer& m, const ResponseLayer& b, int r,
               int c) {
  const float v = m.at(r, c);
  for (int dr = -1; dr <= 1; ++dr) {
    for (int dc = -1; dc <= 1; ++dc) {
      if (t.at(r + dr, c + dc) >= v || b.at(r + dr, c + dc) >= v) return false;
      if ((dr != 0 || dc != 0) && m.at(r + dr, c + dc) >= v) return false;
    }
  }
  return true;
}

/// Fits a 3D quadratic to the neighbourhood (Bay et al. 3.4, after Brown and Lowe); false if
/// the Hessian is singular or the offset exceeds half a sample in any dimension.
bool interpolate(const ResponseLayer& t, const ResponseLayer& m, const ResponseLayer& b, int r,
                 int c, UsurfPoint& out) {
  const double v = m.at(r, c);
  const double dx = (m.at(r, c + 1) - m.at(r, c - 1)) / 2.0;
  const double dy = (m.at(r + 1, c) - m.at(r - 1, c)) / 2.0;
  const double ds = (t.at(r, c) - b.at(r, c)) / 2.0;
  const double dxx = m.at(r, c + 1) + m.at(r, c - 1) - 2.0 * v;
  const double dyy = m.at(r + 1, c) + m.at(r - 1, c) - 2.0 * v;
  const double dss = t.at(r, c) + b.at(r, c) - 2.0 * v;
  const double dxy =
      (m.at(r + 1, c + 1) - m.at(r + 1, c - 1) - m.at(r - 1, c + 1) + m.at(r - 1, c - 1)) / 4.0;
  const double dxs = (t.at(r, c + 1) - t.at(r, c - 1) - b.at(r, c + 1) + b.at(r, c - 1)) / 4.0;
  const double dys = (t.at(r + 1, c) - t.at(r - 1, c) - b.at(r + 1, c) + b.at(r - 1, c)) / 4.0;
  const cv::Matx33d h(dxx, dxy, dxs, dxy, dyy, dys, dxs, dys, dss);
  const cv::Vec3d g(dx, dy, ds);
  cv::Vec3d o;
  if (!cv::solve(h, -g, o, cv::DECOMP_LU)) return false;
  if (std::abs(o[0]) >= 0.5 || std::abs(o[1]) >= 0.5 || std::abs(o[2]) >= 0.5) return false;
  const double filter_step = m.filter - b.filter;
  out.pt =
      cv::Point2f(static_cast<float>((c + o[0]) * m.step), static_cast<float>((r + o[1]) * m.step));
  out.scale = static_cast<float>(1.2 / 9.0 * (m.filter + o[2] * filter_step));
  out.response = static_cast<float>(v);
  out.laplacian = m.laplacian(r, c);
  return true;
}

/// Upright descriptor (Bay et al. 4.2): 20s window, 4×4 sub-regions of 5×5 samples spaced s,
/// Haar wavelets of size 2s weighted by a Gaussian σ = 3.3s centred on the point.
void describe(const Integral& s, UsurfPoint& p) {
  const double scale = p.scale;
  const int half = std::max(1, static_cast<int>(std::lround(scale)));  // Haar size 2·half
  const int size = 2 * half;
  const double inv_two_sigma2 = 1.0 / (2.0 * (3.3 * scale) * (3.3 * scale));
  float norm2 = 0.0f;
  int k = 0;
  for (int i = 0; i < 4; ++i) {    // sub-region row
    for (int j = 0; j < 4; ++j) {  // sub-region column
      double sdx = 0, sdy = 0, sadx = 0, sady = 0;
      for (int a = 0; a < 5; ++a) {
        for (int bb = 0; bb < 5; ++bb) {
          const double v = (i * 5 + a - 9.5) * scale;   // y offset, px
          const double u = (j * 5 + bb - 9.5) * scale;  // x offset, px
          const int y = static_cast<int>(std::lround(p.pt.y + v));
          const int x = static_cast<int>(std::lround(p.pt.x + u));
          const double w = std::exp(-(u * u + v * v) * inv_two_sigma2);
          const double rx = s.box(y - half, x, size, half) - s.box(y - half, x - half, size, half);
          const double ry = s.box(y, x - half, half, size) - s.box(y - half, x - half, half, size);
          sdx += w * rx;
          sdy += w * ry;
          sadx += w * std::abs(rx);
          sady += w * std::abs(ry);
        }
      }
      const double vals[4] = {sdx, sdy, sadx, sady};
      for (double val : vals) {
        p.descriptor[k++] = static_cast<float>(val);
        norm2 += static_cast<float>(val * val);
      }
    }
  }
  if (norm2 > 0.0f) {
    const float inv = 1.0f / std::sqrt(norm2);
    for (float& d : p.descriptor) d *= inv;
  }
}

}  // namespace

int usurfFilterSize(int octave, int interval) {
  return 3 * ((1 << (octave + 1)) * (interval + 1) + 1);
}

std::vector<UsurfPoint> detectUsurf(const cv::Mat& gray, const UsurfParams& p,
                                    const cv::Mat& mask) {
  CV_Assert(!gray.empty() && gray.channels() == 1);
  CV_Assert(gray.depth() == CV_8U || gray.depth() == CV_32F || gray.depth() == CV_64F);
  CV_Assert(p.octaves >= 1 && p.intervals >= 3 && p.init_sample >= 1);
  CV_Assert(p.threshold >= 0.0 && p.min_points >= 0 && p.max_retries >= 0);
  CV_Assert(p.threshold_factor > 0.0 && p.threshold_factor < 1.0);
  CV_Assert(mask.empty() || (mask.type() == CV_8UC1 && mask.size() == gray.size()));

  // One scratch block for the call: the integral images, the sample mask and one octave's
  // layers. As many separate buffers, malloc handed them back to the system after every call
  // and faulted them in again on the next, which cost more than the computation itself on a
  // 128x128 sign crop (one block raises glibc's dynamic thresholds above its size).
  const int h = gray.rows, w = gray.cols;
  const size_t pixels = static_cast<size_t>(h + 1) * (w + 1);
  const size_t samples = static_cast<size_t>(h / p.init_sample) * (w / p.init_sample);
  const auto round8 = [](size_t bytes) { return (bytes + 7) / 8 * 8; };  // keeps 8-alignment
  const size_t sum_bytes = pixels * sizeof(double);
  const size_t mask_bytes = mask.empty() ? 0 : round8(pixels * sizeof(int));
  const size_t reach_bytes = round8(samples);
  const size_t layer_bytes = static_cast<size_t>(p.intervals) * samples;  // per field
  const std::unique_ptr<unsigned char[]> scratch(
      new unsigned char[sum_bytes + mask_bytes + reach_bytes + layer_bytes * 6]);
  double* sum = reinterpret_cast<double*>(scratch.get());
  int* mask_sum = reinterpret_cast<int*>(scratch.get() + sum_bytes);
  unsigned char* reach = scratch.get() + sum_bytes + mask_bytes;
  float* responses = reinterpret_cast<float*>(reach + reach_bytes);  // intervals × samples
  signed char* laplacians = reinterpret_cast<signed char*>(responses + layer_bytes);
  unsigned char* done = reinterpret_cast<unsigned char*>(laplacians + layer_bytes);

  // Integral image of the image on 0..1 (as cv::integral of convertTo(CV_64F, 1/255) does,
  // bit for bit: the same products and the same order of additions).
  std::fill_n(sum, w + 1, 0.0);
  for (int y = 0; y < h; ++y) {
    const double* above = sum + static_cast<size_t>(y) * (w + 1);
    double* row = sum + static_cast<size_t>(y + 1) * (w + 1);
    row[0] = 0.0;
    double acc = 0.0;
    if (gray.depth() == CV_8U) {
      const unsigned char* src = gray.ptr<unsigned char>(y);
      for (int x = 0; x < w; ++x) {
        acc += src[x] * (1.0 / 255.0);
        row[x + 1] = above[x + 1] + acc;
      }
    } else if (gray.depth() == CV_32F) {
      const float* src = gray.ptr<float>(y);
      for (int x = 0; x < w; ++x) {
        acc += static_cast<double>(src[x]);
        row[x + 1] = above[x + 1] + acc;
      }
    } else {
      const double* src = gray.ptr<double>(y);
      for (int x = 0; x < w; ++x) {
        acc += src[x];
        row[x + 1] = above[x + 1] + acc;
      }
    }
  }
  const Integral s(sum, h, w);

  // With a mask, a sample can only give a point on a mask pixel within step / 2 + 1 px of it
  // (interpolation moves it by less than half a sample, then it is rounded): only those
  // samples ("reach") are examined. mask_sum counts the mask's non-zero pixels.
  if (!mask.empty()) {
    std::fill_n(mask_sum, w + 1, 0);
    for (int y = 0; y < h; ++y) {
      const int* above = mask_sum + static_cast<size_t>(y) * (w + 1);
      int* row = mask_sum + static_cast<size_t>(y + 1) * (w + 1);
      const unsigned char* m = mask.ptr<unsigned char>(y);
      row[0] = 0;
      int acc = 0;
      for (int x = 0; x < w; ++x) {
        acc += m[x] != 0;
        row[x + 1] = above[x + 1] + acc;
      }
    }
  }
  const auto maskCount = [&](int y0, int x0, int y1, int x1) {
    const auto at = [&](int y, int x) { return mask_sum[static_cast<size_t>(y) * (w + 1) + x]; };
    return at(y1, x1) - at(y0, x1) - at(y1, x0) + at(y0, x0);
  };

  // Candidates that survive suppression and interpolation, with their responses, so every
  // retry reuses them.
  std::vector<UsurfPoint> candidates;
  std::vector<ResponseLayer> oct;
  for (int o = 0; o < p.octaves; ++o) {
    const int step = p.init_sample << o;
    const int rows = gray.rows / step, cols = gray.cols / step;
    if (rows < 3 || cols < 3) break;
    std::fill_n(reach, static_cast<size_t>(rows) * cols, 1);
    if (!mask.empty()) {
      const int pad = step / 2 + 1;
      for (int r = 0; r < rows; ++r) {
        const int y0 = std::max(0, r * step - pad), y1 = std::min(gray.rows, r * step + pad + 1);
        for (int c = 0; c < cols; ++c) {
          const int x0 = std::max(0, c * step - pad), x1 = std::min(gray.cols, c * step + pad + 1);
          reach[static_cast<size_t>(r) * cols + c] = maskCount(y0, x0, y1, x1) > 0;
        }
      }
    }
    // Response layers, once per call; the retry loop only re-thresholds the candidates.
    // Layer i's response, laplacian and done flags in the scratch block.
    oct.clear();
    for (int i = 0; i < p.intervals; ++i) {
      const size_t at = static_cast<size_t>(i) * samples;  // n <= samples: octave 0 is largest
      oct.emplace_back(s, usurfFilterSize(o, i), step, rows, cols, responses + at, laplacians + at,
                       done + at);
    }
    for (size_t i = 1; i + 1 < oct.size(); ++i) {
      const ResponseLayer &b = oct[i - 1], &m = oct[i], &t = oct[i + 1];
      const int border = suppressionBorder(t.filter, t.step);
      // At least one sample off the edge, for the 3×3 neighbourhood.
      for (int r = std::max(1, border + 1); r < std::min(rows - 1, rows - border); ++r) {
        for (int c = std::max(1, border + 1); c < std::min(cols - 1, cols - border); ++c) {
          if (!reach[static_cast<size_t>(r) * cols + c]) continue;
          if (m.at(r, c) <= 0.0f || !isMaximum(t, m, b, r, c)) continue;
          UsurfPoint pt;
          if (!interpolate(t, m, b, r, c, pt)) continue;
          if (!mask.empty()) {
            const int x = static_cast<int>(std::lround(pt.pt.x));
            const int y = static_cast<int>(std::lround(pt.pt.y));
            if (x < 0 || y < 0 || x >= mask.cols || y >= mask.rows) continue;
            if (mask.at<unsigned char>(y, x) == 0) continue;
          }
          candidates.push_back(pt);
        }
      }
    }
  }

  double threshold = p.threshold;
  std::vector<UsurfPoint> out;
  for (int attempt = 0;; ++attempt) {
    out.clear();
    for (const UsurfPoint& c : candidates)
      if (c.response >= threshold) out.push_back(c);
    if (p.min_points == 0 || static_cast<int>(out.size()) >= p.min_points ||
        attempt >= p.max_retries)
      break;
    threshold *= p.threshold_factor;
  }
  if (p.descriptors)
    for (UsurfPoint& pt : out) describe(s, pt);
  return out;
}

}  // namespace ades::pipeline
