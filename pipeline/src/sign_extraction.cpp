#include "ades/pipeline/sign_extraction.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace ades::pipeline {
namespace {

// Figure 4.15: the extraction labels against black and white only; label 1 is white.
const std::vector<cv::Vec3b> kBlackWhite = {cv::Vec3b(0, 0, 0), cv::Vec3b(255, 255, 255)};
constexpr uchar kWhiteLabel = 1;

/// Centre (crop pixel indices) of the region the sanity check guards.
cv::Point2d centreOf(SignShape shape, const ExtractionParams& p) {
  const double c = (p.crop_size - 1) / 2.0;
  if (shape == SignShape::kCircle) return {c, c};
  const std::vector<cv::Point> t = triangleMask(p);
  return {(t[0].x + t[1].x + t[2].x) / 3.0, (t[0].y + t[1].y + t[2].y) / 3.0};
}

/// The sign's box resampled to an n x n BGR crop. Boxes smaller than the crop (the usual case)
/// are sampled bilinearly at sub-pixel positions, so a 16 px sign is not shifted by rounding;
/// larger ones are area-averaged from the rounded box.
bool cropBox(const cv::Mat& bgr, const cv::Rect2d& bbox, int n, cv::Mat& crop) {
  const cv::Rect2d box = bbox & cv::Rect2d(0, 0, bgr.cols, bgr.rows);
  if (box.width < 1.0 || box.height < 1.0) return false;
  const double kx = box.width / n, ky = box.height / n;  // source px per crop px
  if (kx <= 1.0 && ky <= 1.0) {
    // Crop pixel j's centre j + 0.5 sits at source position box.x + (j + 0.5) kx, whose
    // pixel-index coordinate is that minus 0.5.
    const cv::Matx23d m(kx, 0, box.x + 0.5 * kx - 0.5, 0, ky, box.y + 0.5 * ky - 0.5);
    cv::warpAffine(bgr, crop, m, cv::Size(n, n), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                   cv::BORDER_REPLICATE);
    return true;
  }
  const int x0 = static_cast<int>(std::lround(box.x)), y0 = static_cast<int>(std::lround(box.y));
  const int x1 = static_cast<int>(std::lround(box.x + box.width));
  const int y1 = static_cast<int>(std::lround(box.y + box.height));
  const cv::Rect r = cv::Rect(x0, y0, x1 - x0, y1 - y0) & cv::Rect(0, 0, bgr.cols, bgr.rows);
  if (r.empty()) return false;
  cv::resize(bgr(r), crop, cv::Size(n, n), 0, 0, cv::INTER_AREA);
  return true;
}

}  // namespace

// --- 4.1.4 Brightness correction -------------------------------------------------------------

double brightnessGain(double l_mean, const BrightnessParams& p) {
  CV_Assert(p.min_gain > 0.0 && p.min_gain <= p.max_gain && p.target_luminance > 0.0);
  // A black frame would ask for an infinite gain; max_gain bounds it anyway.
  const double g = p.target_luminance / std::max(l_mean, 1e-6);
  return std::clamp(g, p.min_gain, p.max_gain);
}

void correctBrightness(const cv::Mat& bgr, double l_mean, cv::Mat& out, const BrightnessParams& p) {
  CV_Assert(bgr.type() == CV_8UC3);
  bgr.convertTo(out, CV_8UC3, brightnessGain(l_mean, p));
}

// --- 4.1.5 Generic colour labeler ------------------------------------------------------------

cv::Vec3d bgrToHsl(const cv::Vec3b& bgr) {
  const double b = bgr[0] / 255.0, g = bgr[1] / 255.0, r = bgr[2] / 255.0;
  const double mx = std::max({r, g, b}), mn = std::min({r, g, b});
  const double l = (mx + mn) / 2.0, c = mx - mn;
  if (c <= 0.0) return {0.0, 0.0, l};
  const double s = c / (1.0 - std::abs(2.0 * l - 1.0));
  double h_deg;  // 0..360
  if (mx == r)
    h_deg = 60.0 * std::fmod((g - b) / c + 6.0, 6.0);
  else if (mx == g)
    h_deg = 60.0 * ((b - r) / c + 2.0);
  else
    h_deg = 60.0 * ((r - g) / c + 4.0);
  return {h_deg / 2.0, std::min(s, 1.0), l};
}

double rgbLabelDistance(const cv::Vec3b& bgr, const cv::Vec3b& target_bgr) {
  return std::abs(int(bgr[0]) - int(target_bgr[0])) + std::abs(int(bgr[1]) - int(target_bgr[1])) +
         std::abs(int(bgr[2]) - int(target_bgr[2]));
}

double hslLabelDistance(const cv::Vec3d& hsl, const cv::Vec3d& target_hsl) {
  // Hue is an angle: on the 0..180 scale the circle is 180 long, so |ΔH mod 180| is taken the
  // short way round (179 and 1 are 2 apart, at most 90).
  double dh = std::fmod(std::abs(hsl[0] - target_hsl[0]), 180.0);
  dh = std::min(dh, 180.0 - dh);
  return dh + 180.0 * std::abs(hsl[1] - target_hsl[1]) + 180.0 * std::abs(hsl[2] - target_hsl[2]);
}

void labelColours(const cv::Mat& bgr, const std::vector<cv::Vec3b>& targets_bgr, cv::Mat& labels,
                  LabelSpace space) {
  CV_Assert(bgr.type() == CV_8UC3 && !targets_bgr.empty() && targets_bgr.size() <= 256);
  labels.create(bgr.size(), CV_8UC1);
  std::vector<cv::Vec3d> targets_hsl;
  for (const cv::Vec3b& t : targets_bgr) targets_hsl.push_back(bgrToHsl(t));
  for (int y = 0; y < bgr.rows; ++y) {
    const cv::Vec3b* in = bgr.ptr<cv::Vec3b>(y);
    uchar* out = labels.ptr<uchar>(y);
    for (int x = 0; x < bgr.cols; ++x) {
      const cv::Vec3d hsl = space == LabelSpace::kHsl ? bgrToHsl(in[x]) : cv::Vec3d();
      double best = 0.0;
      size_t best_k = 0;
      // Ties go to the first target, as the thesis' loop keeps the first minimum.
      for (size_t k = 0; k < targets_bgr.size(); ++k) {
        const double d = space == LabelSpace::kRgb ? rgbLabelDistance(in[x], targets_bgr[k])
                                                   : hslLabelDistance(hsl, targets_hsl[k]);
        if (k == 0 || d < best) {
          best = d;
          best_k = k;
        }
      }
      out[x] = static_cast<uchar>(best_k);
    }
  }
}

// --- 4.1.6 Sign extraction -------------------------------------------------------------------

std::vector<cv::Point> triangleMask(const ExtractionParams& p) {
  CV_Assert(p.crop_size > 0 && p.triangle_mask_scale > 0.0 && p.triangle_mask_scale <= 1.0);
  // The vertex-up sign fills its box, so in the square crop its face runs from the top centre
  // to the bottom corners (continuous coordinates, pixel centres at i + 0.5). Scaling about
  // the centroid keeps the border's share of the side the same on all three edges.
  const double n = p.crop_size, k = p.triangle_mask_scale;
  const cv::Point2d centroid(n / 2.0, 2.0 * n / 3.0);
  const cv::Point2d outer[3] = {{n / 2.0, 0.0}, {n, n}, {0.0, n}};
  std::vector<cv::Point> pts;
  for (const cv::Point2d& v : outer) {
    const cv::Point2d q = centroid + k * (v - centroid);
    pts.emplace_back(static_cast<int>(std::lround(q.x - 0.5)),
                     static_cast<int>(std::lround(q.y - 0.5)));
  }
  return pts;
}

bool extractSign(const cv::Mat& bgr, const cv::Rect2d& bbox, SignShape shape, double l_mean,
                 cv::Mat& interior, const ExtractionParams& p) {
  CV_Assert(bgr.type() == CV_8UC3 && p.crop_size >= 8 && p.circle_mask_radius > 0);
  interior.release();
  const int n = p.crop_size;
  cv::Mat crop, corrected, labels;
  if (!cropBox(bgr, bbox, n, crop)) return false;
  correctBrightness(crop, l_mean, corrected, p.brightness);
  labelColours(corrected, kBlackWhite, labels, p.space);
  cv::Mat white = labels == kWhiteLabel;  // 255 white, 0 non-white

  // Keep the circle of radius circle_mask_radius or the Figure 4.16 triangle; the rest is white.
  cv::Mat mask = cv::Mat::zeros(n, n, CV_8UC1);
  if (shape == SignShape::kCircle) {
    const double cc = (n - 1) / 2.0, rr = double(p.circle_mask_radius) * p.circle_mask_radius;
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x)
        if ((x - cc) * (x - cc) + (y - cc) * (y - cc) <= rr) mask.at<uchar>(y, x) = 255;
  } else {
    cv::fillConvexPoly(mask, triangleMask(p), cv::Scalar(255));
  }
  // The fill's barrier (floodFill's mask is 2 px larger): the interior deeper than
  // fill_depth_px.
  cv::Mat barrier = cv::Mat::zeros(n + 2, n + 2, CV_8UC1);
  if (p.fill_depth_px > 0) {
    cv::Mat core;
    cv::erode(mask, core,
              cv::getStructuringElement(cv::MORPH_ELLIPSE,
                                        {2 * p.fill_depth_px + 1, 2 * p.fill_depth_px + 1}));
    core.copyTo(barrier(cv::Rect(1, 1, n, n)));
  }

  // Figure 4.16: the non-white surround (red rim and background) is filled white from the
  // upper-left corner. 4-connected, so the fill does not leak through a diagonal gap in the
  // white field into the pictogram (ours).
  const cv::Mat before = white.clone();
  auto fillFrom = [&](int x, int y) {
    if (white.at<uchar>(y, x) == 0 && barrier.at<uchar>(y + 1, x + 1) == 0)
      cv::floodFill(white, barrier, cv::Point(x, y), cv::Scalar(255), nullptr, cv::Scalar(),
                    cv::Scalar(), 4);
  };
  fillFrom(0, 0);
  if (p.fill_from_edges)
    for (int i = 0; i < n; ++i) {
      fillFrom(i, 0);
      fillFrom(i, n - 1);
      fillFrom(0, i);
      fillFrom(n - 1, i);
    }

  // Sanity check: the fill must not have reached the middle of the sign, as it does when the
  // pictogram touches the surround or the crop is dark all over (4.1.6). With a fill depth
  // the centre is out of its reach, so a mostly dark interior fails instead.
  const cv::Point2d c = centreOf(shape, p);
  long region = 0, reached = 0;
  const double r2 = p.centre_radius * p.centre_radius;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      if ((x - c.x) * (x - c.x) + (y - c.y) * (y - c.y) > r2) continue;
      ++region;
      if (before.at<uchar>(y, x) != white.at<uchar>(y, x)) ++reached;
    }
  if (region > 0 && reached > p.max_centre_filled * region) return false;
  if (p.fill_depth_px > 0) {
    const long inside = cv::countNonZero(mask);
    const long dark = inside - cv::countNonZero(before & mask);  // labels before the fill
    if (inside > 0 && dark > p.max_interior_dark * inside) return false;
  }

  interior.create(n, n, CV_8UC1);
  interior.setTo(255);
  white.copyTo(interior, mask);
  return true;
}

}  // namespace ades::pipeline
