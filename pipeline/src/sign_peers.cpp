// The peer baseline: the textbook OpenCV route to red circles and triangles, on the same
// Eq. 4.1 mask the thesis' GA sees. Its settings were chosen on the development frames of all
// six scenarios together (straight_day, shadows_noon, red_clutter, dusk, night, fog), scoring
// per shape at IoU >= 0.5: each was moved until true positives stopped rising or false
// positives started to, and kept at a round value in that range rather than a per-frame best.
// There (every 5th frame) the defaults find 57% of the circles and 77% of the triangles at about
// 0.01 false positives per frame and shape; most misses are dusk and fog, where Eq. 4.1 itself
// loses the rims (dusk's warm light makes the white face red, fog's pale red falls below α).
#include "ades/pipeline/sign_peers.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace ades::pipeline {
namespace {

// Appends a detection unless it overlaps one of out[first..] by more than max_overlap (IoU).
void addUnlessOverlapping(std::vector<SignDetection>& out, size_t first, const cv::Rect2d& box,
                          SignShape shape, double max_overlap) {
  for (size_t k = first; k < out.size(); ++k)
    if (boxIou(out[k].bbox, box) > max_overlap) return;
  SignDetection d;
  d.shape = shape;
  d.bbox = box;
  out.push_back(d);
}

bool redAt(const cv::Mat& mask, double x, double y) {
  const int ix = static_cast<int>(std::lround(x)), iy = static_cast<int>(std::lround(y));
  return ix >= 0 && iy >= 0 && ix < mask.cols && iy < mask.rows && mask.at<uchar>(iy, ix) != 0;
}

/// Share of red pixels of `mask` inside the filled polygon (0 when it covers no pixel).
double redShareInside(const cv::Mat& mask, const std::vector<cv::Point>& poly) {
  const cv::Rect box = cv::boundingRect(poly) & cv::Rect(0, 0, mask.cols, mask.rows);
  if (box.empty()) return 0.0;
  cv::Mat inside = cv::Mat::zeros(box.size(), CV_8UC1);
  std::vector<cv::Point> local;
  for (const cv::Point& q : poly) local.push_back(q - box.tl());
  cv::fillConvexPoly(inside, local, cv::Scalar(255));
  const int area = cv::countNonZero(inside);
  if (area == 0) return 0.0;
  cv::Mat both;
  cv::bitwise_and(mask(box), inside, both);
  return double(cv::countNonZero(both)) / area;
}

/// Least-squares (Kasa) circle through the points: x² + y² + D x + E y + F = 0.
bool fitCircle(const std::vector<cv::Point2d>& pts, cv::Point2d& centre, double& radius) {
  if (pts.size() < 3) return false;
  cv::Mat a(static_cast<int>(pts.size()), 3, CV_64F), b(static_cast<int>(pts.size()), 1, CV_64F);
  for (int i = 0; i < a.rows; ++i) {
    const cv::Point2d& p = pts[size_t(i)];
    a.at<double>(i, 0) = p.x;
    a.at<double>(i, 1) = p.y;
    a.at<double>(i, 2) = 1.0;
    b.at<double>(i, 0) = -(p.x * p.x + p.y * p.y);
  }
  cv::Mat x;
  if (!cv::solve(a, b, x, cv::DECOMP_SVD)) return false;
  const double d = x.at<double>(0), e = x.at<double>(1), f = x.at<double>(2);
  const double r2 = (d * d + e * e) / 4.0 - f;
  if (!(r2 > 0.0)) return false;
  centre = {-d / 2.0, -e / 2.0};
  radius = std::sqrt(r2);
  return true;
}

class PeerSignDetector : public SignDetector {
 public:
  explicit PeerSignDetector(const PeerSignParams& p)
      : p_(p), binarizer_(p.binarization), tracker_(p.tracking) {
    CV_Assert(p.circle.blur_ksize % 2 == 1 && p.circle.min_radius > 0 &&
              p.circle.max_radius >= p.circle.min_radius && p.circle.rim_points > 0);
    CV_Assert(p.triangle.approx_epsilon > 0.0 && p.triangle.min_side > 0.0);
  }

  SignResult detect(const cv::Mat& bgr) override {
    CV_Assert(bgr.type() == CV_8UC3 && !bgr.empty());
    binarizer_.apply(bgr, mask_);
    SignResult out;
    out.l_mean = binarizer_.lMean();
    out.alpha = binarizer_.alpha();
    out.beta = binarizer_.beta();
    findCircles(out.signs);
    findTriangles(out.signs);
    tracker_.assign(out.signs);
    if (p_.extract)
      for (SignDetection& d : out.signs)
        extractSign(bgr, d.bbox, d.shape, out.l_mean, d.crop, p_.extraction);
    return out;
  }

  void reset() override {
    binarizer_.reset();
    tracker_.reset();
  }
  const char* name() const override { return "peer"; }

 private:
  /// The mask median-filtered with ksize (ksize < 3: the mask itself).
  const cv::Mat& denoised(int ksize, cv::Mat& buffer) const {
    if (ksize < 3) return mask_;
    cv::medianBlur(mask_, buffer, ksize);
    return buffer;
  }

  void findCircles(std::vector<SignDetection>& out) {
    const PeerCircleParams& c = p_.circle;
    const cv::Mat& m = denoised(c.median_ksize, median_);
    // Smoothed, as the HoughCircles documentation advises: the 0/255 mask's staircase edges
    // would give noisy gradient directions.
    cv::GaussianBlur(m, smooth_, cv::Size(c.blur_ksize, c.blur_ksize), c.blur_sigma);
    std::vector<cv::Vec3f> circles;
    cv::HoughCircles(smooth_, circles, cv::HOUGH_GRADIENT, c.dp, c.min_dist, c.canny_high, c.votes,
                     c.min_radius, c.max_radius);
    const size_t first = out.size();
    std::vector<double> hits, sorted;
    std::vector<cv::Point2d> dirs, edge;
    for (const cv::Vec3f& k : circles) {
      double cx = k[0], cy = k[1];
      const double r = k[2];
      // Hough settles on the ring's inner or outer edge, or on the background's edge when the
      // ring merges with red behind it. The white field's edge is the one edge every sign
      // keeps: walk each ray outward to the first red pixel.
      hits.clear();
      dirs.clear();
      for (int i = 0; i < c.rim_points; ++i) {
        const double a = 2.0 * CV_PI * i / c.rim_points, ca = std::cos(a), sa = std::sin(a);
        for (double t = c.ray_from * r; t <= c.ray_to * r; t += 0.5)
          if (redAt(m, cx + t * ca, cy + t * sa)) {
            hits.push_back(t - 0.25);  // the edge lies in the last half step
            dirs.emplace_back(ca, sa);
            break;
          }
      }
      if (hits.size() < c.min_rim_red * c.rim_points) continue;
      sorted = hits;
      std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
      double r_in = sorted[sorted.size() / 2];
      // Round: most rays meet red at the same distance (a window or a gap between red cars
      // does not).
      const double tol = std::max(c.round_tolerance_px, c.round_tolerance * r_in);
      edge.clear();
      for (size_t i = 0; i < hits.size(); ++i)
        if (std::abs(hits[i] - r_in) <= tol)
          edge.emplace_back(cx + hits[i] * dirs[i].x, cy + hits[i] * dirs[i].y);
      if (edge.size() < c.min_round * c.rim_points) continue;
      // Hough's centre is good to a cell; a circle fitted to the round hits is better.
      cv::Point2d fc;
      double fr;
      if (fitCircle(edge, fc, fr) && cv::norm(fc - cv::Point2d(cx, cy)) < 0.25 * r_in &&
          std::abs(fr - r_in) < 0.25 * r_in) {
        cx = fc.x;
        cy = fc.y;
        r_in = fr;
      }
      const double r_out = r_in / c.ring_ratio;
      if (r_out < c.min_radius || r_out > c.max_radius) continue;
      int inner = 0, red = 0;
      const double ri = c.inner_at * r_in;
      for (int y = int(std::floor(cy - ri)); y <= int(std::ceil(cy + ri)); ++y)
        for (int x = int(std::floor(cx - ri)); x <= int(std::ceil(cx + ri)); ++x) {
          if ((x - cx) * (x - cx) + (y - cy) * (y - cy) > ri * ri) continue;
          ++inner;
          red += redAt(m, x, y);
        }
      if (inner > 0 && red > c.max_inner_red * inner) continue;
      // The ring just outside the white field: red all round on a sign; the corners of a
      // square hole (a window in a red wall) leave gaps in it. Tested on the unfiltered mask,
      // where the median has not thinned the 1-2 px rings of distant signs.
      int ring = 0, outer = 0;
      const double rr = r_in + std::max(1.0, c.ring_at * r_in);
      for (int i = 0; i < c.rim_points; ++i) {
        const double a = 2.0 * CV_PI * i / c.rim_points, ca = std::cos(a), sa = std::sin(a);
        ring += redAt(mask_, cx + rr * ca, cy + rr * sa);
        outer += redAt(m, cx + c.outer_at * r_out * ca, cy + c.outer_at * r_out * sa);
      }
      if (ring < c.min_ring_red * c.rim_points || outer > c.max_outer_red * c.rim_points) continue;
      // cx, cy are pixel-index coordinates; boxes have pixel i spanning [i, i + 1].
      const cv::Rect2d box(cx + 0.5 - r_out, cy + 0.5 - r_out, 2 * r_out, 2 * r_out);
      // Centres closer than min_dist may be one sign: the better-voted one (first) stays.
      addUnlessOverlapping(out, first, box, SignShape::kCircle, c.max_overlap);
    }
  }

  /// The vertex-up triangle approxPolyDP makes of a contour (apex first), if it is one.
  bool triangleOf(const std::vector<cv::Point>& contour, double scale,
                  std::array<cv::Point2d, 3>& tri) const {
    const PeerTriangleParams& t = p_.triangle;
    const double perimeter = cv::arcLength(contour, true);
    if (perimeter * scale < 3 * t.min_side || perimeter * scale > 3 * t.max_side) return false;
    std::vector<cv::Point> poly;
    cv::approxPolyDP(contour, poly, t.approx_epsilon * perimeter, true);
    if (poly.size() != 3 || !cv::isContourConvex(poly)) return false;
    const double poly_area = cv::contourArea(poly);
    if (poly_area <= 0.0 || cv::contourArea(contour) < t.min_fill * poly_area) return false;
    // Apex: the highest vertex (image y down); the other two form the base.
    std::sort(poly.begin(), poly.end(),
              [](const cv::Point& a, const cv::Point& b) { return a.y < b.y; });
    const cv::Point2d apex = poly[0], b0 = poly[1], b1 = poly[2];
    const double s0 = cv::norm(apex - b0), s1 = cv::norm(apex - b1), s2 = cv::norm(b0 - b1);
    const double lo = std::min({s0, s1, s2}), hi = std::max({s0, s1, s2});
    const double side = (s0 + s1 + s2) / 3.0;
    if (lo * scale < t.min_side || hi * scale > t.max_side || hi > t.max_side_ratio * lo)
      return false;
    // Vertex up: the two lower vertices are level and the apex above their middle (for a
    // vertex-down triangle the two lower ones are a base corner and the tip).
    if (std::abs(b0.y - b1.y) > t.max_base_tilt * side) return false;
    if (std::abs(apex.x - (b0.x + b1.x) / 2.0) > t.max_apex_offset * side) return false;
    // Scaled about the centroid (a hole grows to the face).
    const cv::Point2d g = (apex + b0 + b1) / 3.0;
    tri = {g + scale * (apex - g), g + scale * (b0 - g), g + scale * (b1 - g)};
    return true;
  }

  void findTriangles(std::vector<SignDetection>& out) {
    const PeerTriangleParams& t = p_.triangle;
    const size_t first = out.size();
    // Thin distant borders survive only in the unfiltered mask; night noise breaks the outline
    // there, so a second pass runs on the median-filtered mask.
    findTriangles(mask_, first, out);
    if (t.median_ksize >= 3) findTriangles(denoised(t.median_ksize, median_), first, out);
  }

  /// Triangles of mask m; those overlapping one from out[first..] are dropped.
  void findTriangles(const cv::Mat& m, size_t first, std::vector<SignDetection>& out) {
    const PeerTriangleParams& t = p_.triangle;
    if (t.close_ksize > 1) {
      // Distant borders are 1-2 px wide and broken; closing joins them before tracing.
      cv::morphologyEx(m, closed_, cv::MORPH_CLOSE,
                       cv::getStructuringElement(cv::MORPH_RECT, {t.close_ksize, t.close_ksize}));
    } else {
      m.copyTo(closed_);
    }
    std::vector<std::vector<cv::Point>> contours;
    std::vector<cv::Vec4i> hierarchy;
    // Two levels: outer outlines, and their holes (hierarchy[i][3] >= 0).
    cv::findContours(closed_, contours, hierarchy, t.use_holes ? cv::RETR_CCOMP : cv::RETR_EXTERNAL,
                     cv::CHAIN_APPROX_SIMPLE);
    for (size_t i = 0; i < contours.size(); ++i) {
      const bool hole = t.use_holes && hierarchy[i][3] >= 0;
      std::array<cv::Point2d, 3> tri;
      if (!triangleOf(contours[i], hole ? t.hole_scale : 1.0, tri)) continue;
      // Inner triangle at half size about the centroid: white on a warning sign.
      const cv::Point2d g = (tri[0] + tri[1] + tri[2]) / 3.0;
      std::vector<cv::Point> inner;
      for (const cv::Point2d& v : tri) {
        const cv::Point2d q = g + 0.5 * (v - g);
        inner.emplace_back(static_cast<int>(std::lround(q.x)), static_cast<int>(std::lround(q.y)));
      }
      if (redShareInside(m, inner) > t.max_inner_red) continue;
      const double x0 = std::min({tri[0].x, tri[1].x, tri[2].x});
      const double x1 = std::max({tri[0].x, tri[1].x, tri[2].x});
      const double y0 = tri[0].y, y1 = std::max(tri[1].y, tri[2].y);
      // Vertices are pixel indices; the face spans to their pixels' far edges.
      const cv::Rect2d box(x0, y0, x1 - x0 + 1, y1 - y0 + 1);
      // An outline and its own hole give the same sign: keep the first.
      addUnlessOverlapping(out, first, box, SignShape::kTriangle, t.max_overlap);
    }
  }

  PeerSignParams p_;
  RedBinarizer binarizer_;
  TrackIdAssigner tracker_;
  cv::Mat mask_, median_, smooth_, closed_;  // per-frame buffers, kept to reuse their memory
};

}  // namespace

std::unique_ptr<SignDetector> makePeerSignDetector(const PeerSignParams& p) {
  return std::make_unique<PeerSignDetector>(p);
}

}  // namespace ades::pipeline
