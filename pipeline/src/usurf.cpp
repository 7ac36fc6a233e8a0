// U-SURF (thesis Section 5.1.3; Bay et al. 2006 / 2008).
#include "ades/pipeline/usurf.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace ades::pipeline {
namespace {

/// Sum of the image over rows [row, row + rows) and columns [col, col + cols), the
/// rectangle clipped to the image. `s` is a CV_64F integral image ((H + 1) × (W + 1)).
double boxSum(const cv::Mat& s, int row, int col, int rows, int cols) {
  const int h = s.rows - 1, w = s.cols - 1;
  const int r0 = std::clamp(row, 0, h), r1 = std::clamp(row + rows, 0, h);
  const int c0 = std::clamp(col, 0, w), c1 = std::clamp(col + cols, 0, w);
  return s.at<double>(r1, c1) - s.at<double>(r0, c1) - s.at<double>(r1, c0) + s.at<double>(r0, c0);
}

/// Hessian determinant (and trace sign) of one filter size on one octave's sampling grid.
struct ResponseLayer {
  int filter = 0;  ///< box filter size L, px
  int step = 0;    ///< sampling step, px
  int rows = 0, cols = 0;
  std::vector<float> response;
  std::vector<signed char> laplacian;

  float at(int r, int c) const { return response[static_cast<size_t>(r) * cols + c]; }
};

ResponseLayer buildLayer(const cv::Mat& s, int filter, int step, int height, int width) {
  ResponseLayer layer;
  layer.filter = filter;
  layer.step = step;
  layer.rows = height / step;
  layer.cols = width / step;
  layer.response.resize(static_cast<size_t>(layer.rows) * layer.cols);
  layer.laplacian.resize(layer.response.size());
  const int b = (filter - 1) / 2;  // half size
  const int l = filter / 3;        // lobe
  const double inv_area = 1.0 / (static_cast<double>(filter) * filter);
  for (int ri = 0; ri < layer.rows; ++ri) {
    for (int ci = 0; ci < layer.cols; ++ci) {
      const int r = ri * step, c = ci * step;
      // Bay et al. Figure 1: Dxx, Dyy as +1 −2 +1 lobes, Dxy as four ±1 quadrants.
      double dxx = boxSum(s, r - l + 1, c - b, 2 * l - 1, filter) -
                   3.0 * boxSum(s, r - l + 1, c - l / 2, 2 * l - 1, l);
      double dyy = boxSum(s, r - b, c - l + 1, filter, 2 * l - 1) -
                   3.0 * boxSum(s, r - l / 2, c - l + 1, l, 2 * l - 1);
      double dxy = boxSum(s, r - l, c + 1, l, l) + boxSum(s, r + 1, c - l, l, l) -
                   boxSum(s, r - l, c - l, l, l) - boxSum(s, r + 1, c + 1, l, l);
      dxx *= inv_area;
      dyy *= inv_area;
      dxy *= inv_area;
      const size_t k = static_cast<size_t>(ri) * layer.cols + ci;
      layer.response[k] = static_cast<float>(dxx * dyy - 0.81 * dxy * dxy);  // w = 0.9
      layer.laplacian[k] = (dxx + dyy >= 0.0) ? 1 : -1;
    }
  }
  return layer;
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
  out.laplacian = m.laplacian[static_cast<size_t>(r) * m.cols + c];
  return true;
}

/// Upright descriptor (Bay et al. 4.2): 20s window, 4×4 sub-regions of 5×5 samples spaced s,
/// Haar wavelets of size 2s weighted by a Gaussian σ = 3.3s centred on the point.
void describe(const cv::Mat& s, UsurfPoint& p) {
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
          const double rx =
              boxSum(s, y - half, x, size, half) - boxSum(s, y - half, x - half, size, half);
          const double ry =
              boxSum(s, y, x - half, half, size) - boxSum(s, y - half, x - half, half, size);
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

  cv::Mat img;
  gray.convertTo(img, CV_64F, gray.depth() == CV_8U ? 1.0 / 255.0 : 1.0);
  cv::Mat s;
  cv::integral(img, s, CV_64F);

  // Response layers, once; the retry loop only re-thresholds them.
  std::vector<std::vector<ResponseLayer>> layers(p.octaves);
  for (int o = 0; o < p.octaves; ++o) {
    const int step = p.init_sample << o;
    if (gray.rows / step < 3 || gray.cols / step < 3) break;
    for (int i = 0; i < p.intervals; ++i)
      layers[o].push_back(buildLayer(s, usurfFilterSize(o, i), step, gray.rows, gray.cols));
  }

  // Candidates that survive suppression and interpolation, with their responses, so every
  // retry reuses them.
  std::vector<UsurfPoint> candidates;
  for (const auto& oct : layers) {
    for (size_t i = 1; i + 1 < oct.size(); ++i) {
      const ResponseLayer &b = oct[i - 1], &m = oct[i], &t = oct[i + 1];
      const int border = (t.filter + 1) / (2 * t.step);  // the top filter fits the image
      for (int r = border + 1; r < m.rows - border; ++r) {
        for (int c = border + 1; c < m.cols - border; ++c) {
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
