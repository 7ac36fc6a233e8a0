// Sign features (thesis Sections 5.1.1-5.1.3) and the HOG peer.
#include "ades/pipeline/sign_features.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <sstream>

#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

namespace ades::pipeline {
namespace {

constexpr int kCropSize = 64;         ///< px, the extraction's interior (4.1.6)
constexpr unsigned char kHalf = 128;  ///< grey level: below is black

struct KindName {
  SignFeatureKind kind;
  const char* name;
};
constexpr KindName kKinds[] = {{SignFeatureKind::kGrid, "grid"},
                               {SignFeatureKind::kPolar, "polar"},
                               {SignFeatureKind::kSurf, "surf"},
                               {SignFeatureKind::kHog, "hog"}};

/// Shortest text that reads back as the same double, so describe() is canonical.
std::string shortest(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, r.ptr);
}

/// Left (or top) edge, px, of a `size` px window centred on c (px, pixel centres at integers):
/// an even window centred on a half-integer and an odd one on an integer cover the pixels
/// symmetrically about c.
int windowStart(double c, int size) {
  return static_cast<int>(std::floor(c - (size - 1) / 2.0 + 0.5));
}

/// The `size` square of the crop at (x0, y0) as black = 1.0f, white = 0.0f (CV_32F); pixels
/// outside the crop are white.
cv::Mat blackWindow(const cv::Mat& crop, int x0, int y0, int size) {
  cv::Mat out(size, size, CV_32F, cv::Scalar(0.0f));
  const int ys = std::max(0, y0), ye = std::min(crop.rows, y0 + size);
  const int xs = std::max(0, x0), xe = std::min(crop.cols, x0 + size);
  for (int y = ys; y < ye; ++y) {
    const unsigned char* src = crop.ptr<unsigned char>(y);
    float* dst = out.ptr<float>(y - y0) - x0;
    for (int x = xs; x < xe; ++x) dst[x] = src[x] < kHalf ? 1.0f : 0.0f;
  }
  return out;
}

}  // namespace

std::optional<cv::Point2d> centerOfMass(const cv::Mat& crop) {
  CV_Assert(crop.type() == CV_8UC1);
  // Integer sums: exact, so an integer shift of the figure shifts the CoM exactly.
  std::int64_t n = 0, sx = 0, sy = 0;
  for (int y = 0; y < crop.rows; ++y) {
    const unsigned char* row = crop.ptr<unsigned char>(y);
    std::int64_t rn = 0, rx = 0;
    for (int x = 0; x < crop.cols; ++x) {
      const int black = row[x] < kHalf;
      rn += black;
      rx += black * x;
    }
    n += rn;
    sx += rx;
    sy += rn * y;
  }
  if (n == 0) return std::nullopt;
  return cv::Point2d(static_cast<double>(sx) / static_cast<double>(n),
                     static_cast<double>(sy) / static_cast<double>(n));
}

const char* toString(SignFeatureKind k) {
  for (const auto& e : kKinds)
    if (e.kind == k) return e.name;
  return "?";
}

std::optional<SignFeatureKind> parseSignFeatureKind(const std::string& s) {
  for (const auto& e : kKinds)
    if (s == e.name) return e.kind;
  return std::nullopt;
}

int featureLength(const SignFeatureParams& p) {
  switch (p.kind) {
    case SignFeatureKind::kGrid:
      return p.grid.cells * p.grid.cells;
    case SignFeatureKind::kPolar:
      return p.polar.regions;
    case SignFeatureKind::kSurf:
      return p.surf.cells * p.surf.cells;
    case SignFeatureKind::kHog: {
      const HogFeatureParams& h = p.hog;
      const int blocks = (h.window_px - h.block_px) / h.stride_px + 1;  // per axis
      const int cells = h.block_px / h.cell_px;                         // per block axis
      return blocks * blocks * cells * cells * h.bins;
    }
  }
  return 0;
}

std::string describe(const SignFeatureParams& p) {
  std::ostringstream s;
  s << toString(p.kind);
  switch (p.kind) {
    case SignFeatureKind::kGrid:
      s << " crop_px=" << p.grid.crop_px << " cells=" << p.grid.cells;
      break;
    case SignFeatureKind::kPolar:
      s << " regions=" << p.polar.regions;
      break;
    case SignFeatureKind::kSurf: {
      const SurfFeatureParams& f = p.surf;
      const UsurfParams& u = f.usurf;
      // descriptors is left out: surfFeatures turns it off, only positions count.
      s << " crop_px=" << f.crop_px << " magnified_px=" << f.magnified_px
        << " cell_px=" << f.cell_px << " cells=" << f.cells << " octaves=" << u.octaves
        << " intervals=" << u.intervals << " init_sample=" << u.init_sample
        << " threshold=" << shortest(u.threshold) << " min_points=" << u.min_points
        << " threshold_factor=" << shortest(u.threshold_factor) << " max_retries=" << u.max_retries;
      break;
    }
    case SignFeatureKind::kHog:
      s << " window_px=" << p.hog.window_px << " block_px=" << p.hog.block_px
        << " stride_px=" << p.hog.stride_px << " cell_px=" << p.hog.cell_px
        << " bins=" << p.hog.bins;
      break;
  }
  return s.str();
}

std::vector<float> gridFeatures(const cv::Mat& crop, const GridFeatureParams& p) {
  CV_Assert(crop.type() == CV_8UC1 && p.crop_px >= 1 && p.cells >= 1);
  const auto com = centerOfMass(crop);
  if (!com) return {};
  const cv::Mat window =
      blackWindow(crop, windowStart(com->x, p.crop_px), windowStart(com->y, p.crop_px), p.crop_px);
  cv::Mat small;
  cv::resize(window, small, cv::Size(p.cells, p.cells), 0, 0, cv::INTER_AREA);
  std::vector<float> out(static_cast<size_t>(p.cells) * p.cells);
  // Black where more than half of the cell is black; exactly half counts as white.
  for (int r = 0; r < p.cells; ++r) {
    const float* row = small.ptr<float>(r);
    for (int c = 0; c < p.cells; ++c)
      out[static_cast<size_t>(r) * p.cells + c] = row[c] > 0.5f ? 1.0f : 0.0f;
  }
  return out;
}

std::vector<float> polarFeatures(const cv::Mat& crop, const PolarFeatureParams& p) {
  CV_Assert(crop.type() == CV_8UC1 && p.regions >= 1);
  const auto com = centerOfMass(crop);
  if (!com) return {};
  std::vector<double> counts(p.regions, 0.0);
  const double sector = 2.0 * CV_PI / p.regions;  // rad
  double total = 0.0;
  for (int y = 0; y < crop.rows; ++y) {
    const unsigned char* row = crop.ptr<unsigned char>(y);
    for (int x = 0; x < crop.cols; ++x) {
      if (row[x] >= kHalf) continue;
      // Image y points down: -dy makes the angle counter-clockwise as seen. A pixel exactly
      // on the CoM has atan2(0, 0) = 0, so it lands in sector 0 (and counts in the total).
      double a = std::atan2(-(y - com->y), x - com->x);
      if (a < 0.0) a += 2.0 * CV_PI;
      const int k = std::min(p.regions - 1, static_cast<int>(a / sector));
      counts[k] += 1.0;
      total += 1.0;
    }
  }
  std::vector<float> out(p.regions);
  for (int k = 0; k < p.regions; ++k) out[k] = static_cast<float>(counts[k] / total);
  return out;
}

std::vector<float> surfFeatures(const cv::Mat& crop, const SurfFeatureParams& p) {
  CV_Assert(crop.type() == CV_8UC1 && p.crop_px >= 1 && p.magnified_px >= 16);
  CV_Assert(p.cell_px >= 1 && p.cells >= 1);
  const auto com = centerOfMass(crop);
  if (!com) return {};
  std::vector<float> out(static_cast<size_t>(p.cells) * p.cells, 0.0f);

  // (b) crop_px square on the rounded CoM, outside the crop white.
  const int x0 = static_cast<int>(std::lround(com->x)) - p.crop_px / 2;
  const int y0 = static_cast<int>(std::lround(com->y)) - p.crop_px / 2;
  const cv::Mat window = blackWindow(crop, x0, y0, p.crop_px);

  // (c) tight crop to the black extent of the window.
  int xmin = p.crop_px, xmax = -1, ymin = p.crop_px, ymax = -1;
  for (int y = 0; y < p.crop_px; ++y) {
    const float* row = window.ptr<float>(y);
    for (int x = 0; x < p.crop_px; ++x) {
      if (row[x] == 0.0f) continue;
      xmin = std::min(xmin, x);
      xmax = std::max(xmax, x);
      ymin = std::min(ymin, y);
      ymax = std::max(ymax, y);
    }
  }
  if (xmax < 0) return out;  // the black pixels lie outside the window: no point
  const int w = xmax - xmin + 1, h = ymax - ymin + 1;
  cv::Mat tight(h, w, CV_8UC1);
  for (int y = 0; y < h; ++y) {
    const float* src = window.ptr<float>(y + ymin) + xmin;
    unsigned char* dst = tight.ptr<unsigned char>(y);
    for (int x = 0; x < w; ++x) dst[x] = src[x] != 0.0f ? 0 : 255;
  }

  // (d) magnify (stretching, as the thesis' 128x128 does) and (e) binarize at 128.
  const int m = p.magnified_px;
  cv::Mat big, black;
  cv::resize(tight, big, cv::Size(m, m), 0, 0, cv::INTER_LINEAR);
  cv::threshold(big, big, kHalf - 1, 255, cv::THRESH_BINARY);  // < 128: 0, else 255
  cv::compare(big, 0, black, cv::CMP_EQ);

  // (f) U-SURF on the black pixels; positions only.
  UsurfParams u = p.usurf;
  u.descriptors = false;
  const std::vector<UsurfPoint> pts = detectUsurf(big, u, black);

  // The CoM mapped into the magnified image (resize's pixel-centre convention).
  const double sx = static_cast<double>(m) / w, sy = static_cast<double>(m) / h;
  const double mx = (com->x - (x0 + xmin) + 0.5) * sx - 0.5;
  const double my = (com->y - (y0 + ymin) + 0.5) * sy - 0.5;

  // Figure 5.8: cells of cell_px centred on the CoM's cell (index cells / 2 per axis; the
  // thesis' "segment zero"). Points off the cells x cells block count in neither the cells
  // nor the total, so the features sum to 1 whenever a point lands on the block.
  const int centre = p.cells / 2;
  int total = 0;
  for (const UsurfPoint& q : pts) {
    const int c = static_cast<int>(std::floor((q.pt.x - mx) / p.cell_px + 0.5)) + centre;
    const int r = static_cast<int>(std::floor((q.pt.y - my) / p.cell_px + 0.5)) + centre;
    if (c < 0 || r < 0 || c >= p.cells || r >= p.cells) continue;
    out[static_cast<size_t>(r) * p.cells + c] += 1.0f;
    ++total;
  }
  if (total > 0)
    for (float& v : out) v /= static_cast<float>(total);
  return out;
}

std::vector<float> hogFeatures(const cv::Mat& crop, const HogFeatureParams& p) {
  CV_Assert(crop.type() == CV_8UC1);
  CV_Assert(crop.cols >= p.window_px && crop.rows >= p.window_px);
  cv::HOGDescriptor hog(cv::Size(p.window_px, p.window_px), cv::Size(p.block_px, p.block_px),
                        cv::Size(p.stride_px, p.stride_px), cv::Size(p.cell_px, p.cell_px), p.bins);
  std::vector<float> out;
  // One window at the top-left corner: the whole crop at the default window_px = 64.
  hog.compute(crop(cv::Rect(0, 0, p.window_px, p.window_px)), out);
  return out;
}

std::vector<float> extractSignFeatures(const cv::Mat& crop, const SignFeatureParams& p) {
  CV_Assert(crop.type() == CV_8UC1 && crop.rows == kCropSize && crop.cols == kCropSize);
  switch (p.kind) {
    case SignFeatureKind::kGrid:
      return gridFeatures(crop, p.grid);
    case SignFeatureKind::kPolar:
      return polarFeatures(crop, p.polar);
    case SignFeatureKind::kSurf:
      return surfFeatures(crop, p.surf);
    case SignFeatureKind::kHog: {
      // Empty without black pixels, like the others (a blank crop is no sign).
      if (!centerOfMass(crop)) return {};
      return hogFeatures(crop, p.hog);
    }
  }
  return {};
}

}  // namespace ades::pipeline
