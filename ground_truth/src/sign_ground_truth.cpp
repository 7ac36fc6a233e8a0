#include "ades/ground_truth/sign_ground_truth.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "ades/sim/world.hpp"

namespace ades::ground_truth {
namespace {

double polygonArea(const std::vector<cv::Point2d>& poly) {
  double a = 0.0;
  for (size_t i = 0; i < poly.size(); ++i) {
    const auto& p = poly[i];
    const auto& q = poly[(i + 1) % poly.size()];
    a += p.x * q.y - q.x * p.y;
  }
  return std::abs(a) / 2.0;
}

// Sutherland-Hodgman clip of a polygon to the frame's pixel area.
std::vector<cv::Point2d> clipToRect(std::vector<cv::Point2d> poly, double x0, double y0, double x1,
                                    double y1) {
  auto clipEdge = [&](auto inside, auto intersect) {
    std::vector<cv::Point2d> out;
    for (size_t i = 0; i < poly.size(); ++i) {
      const cv::Point2d a = poly[i], b = poly[(i + 1) % poly.size()];
      const bool ia = inside(a), ib = inside(b);
      if (ia) out.push_back(a);
      if (ia != ib) out.push_back(intersect(a, b));
    }
    poly = std::move(out);
  };
  auto lerpX = [](double x) {
    return [x](const cv::Point2d& a, const cv::Point2d& b) {
      const double t = (x - a.x) / (b.x - a.x);
      return cv::Point2d(x, a.y + t * (b.y - a.y));
    };
  };
  auto lerpY = [](double y) {
    return [y](const cv::Point2d& a, const cv::Point2d& b) {
      const double t = (y - a.y) / (b.y - a.y);
      return cv::Point2d(a.x + t * (b.x - a.x), y);
    };
  };
  clipEdge([&](const cv::Point2d& p) { return p.x >= x0; }, lerpX(x0));
  if (poly.empty()) return poly;
  clipEdge([&](const cv::Point2d& p) { return p.x <= x1; }, lerpX(x1));
  if (poly.empty()) return poly;
  clipEdge([&](const cv::Point2d& p) { return p.y >= y0; }, lerpY(y0));
  if (poly.empty()) return poly;
  clipEdge([&](const cv::Point2d& p) { return p.y <= y1; }, lerpY(y1));
  return poly;
}

cv::Rect2d boundsOf(const std::vector<cv::Point2d>& poly) {
  double x0 = poly[0].x, x1 = x0, y0 = poly[0].y, y1 = y0;
  for (const auto& p : poly) {
    x0 = std::min(x0, p.x);
    x1 = std::max(x1, p.x);
    y0 = std::min(y0, p.y);
    y1 = std::max(y1, p.y);
  }
  return {x0, y0, x1 - x0, y1 - y0};
}

}  // namespace

std::vector<cv::Point2d> projectSignFace(const sim::SignInstance& sign,
                                         const sim::PinholeCamera& camera, double near_m) {
  const sim::SignClass* cls = sim::findSignClass(sign.class_id);
  const sim::SignShape shape = cls ? cls->shape : sim::SignShape::kRectangle;
  Eigen::Vector3d right, up, normal;
  sim::signFaceAxes(sign, right, up, normal);
  std::vector<cv::Point2d> out;
  for (const auto& v : sim::signOutline(shape)) {
    const Eigen::Vector3d w = sign.face_centre_m + sign.face_size_m * (v[0] * right + v[1] * up);
    const auto uv = camera.project(w, near_m);
    if (!uv) return {};
    out.emplace_back(uv->x(), uv->y());
  }
  return out;
}

std::vector<SignGt> computeSignGroundTruth(const std::vector<sim::SignInstance>& signs,
                                           const sim::PinholeCamera& camera, const cv::Mat& ids,
                                           const SignGtParams& p) {
  CV_Assert(ids.empty() ||
            (ids.type() == CV_32SC1 && ids.rows == camera.height() && ids.cols == camera.width()));
  const double x0 = -0.5, y0 = -0.5, x1 = camera.width() - 0.5, y1 = camera.height() - 0.5;
  std::vector<SignGt> out;
  for (const auto& s : signs) {
    const Eigen::Vector3d to_cam = camera.position() - s.face_centre_m;
    const double dist = to_cam.norm();
    if (dist > p.max_distance_m) continue;
    Eigen::Vector3d right, up, normal;
    sim::signFaceAxes(s, right, up, normal);
    if (normal.dot(to_cam) <= 0.0) continue;  // seen from behind or edge-on
    const auto poly = projectSignFace(s, camera, p.near_m);
    if (poly.size() < 3) continue;
    const double area = polygonArea(poly);
    if (area <= 0.0) continue;
    const auto clipped = clipToRect(poly, x0, y0, x1, y1);
    if (clipped.size() < 3) continue;

    SignGt g;
    g.instance_id = s.instance_id;
    g.class_id = s.class_id;
    const sim::SignClass* cls = sim::findSignClass(s.class_id);
    g.shape = cls ? cls->shape : sim::SignShape::kRectangle;
    g.bbox_unclipped = boundsOf(poly);
    g.bbox = boundsOf(clipped);
    const auto c = camera.project(s.face_centre_m, p.near_m);
    g.centre = c ? cv::Point2d(c->x(), c->y())
                 : cv::Point2d(g.bbox.x + g.bbox.width / 2, g.bbox.y + g.bbox.height / 2);
    g.diameter_px = std::max(g.bbox_unclipped.width, g.bbox_unclipped.height);
    g.distance_m = dist;
    if (ids.empty()) {
      g.visible_fraction = polygonArea(clipped) / area;
    } else {
      // Face pixels of this sign in the ID buffer over the whole projected face area.
      const int want = sim::kIdSignBase + s.instance_id;
      const cv::Rect box = cv::Rect(cvFloor(g.bbox.x), cvFloor(g.bbox.y), cvCeil(g.bbox.width) + 2,
                                    cvCeil(g.bbox.height) + 2) &
                           cv::Rect(0, 0, ids.cols, ids.rows);
      long n = 0;
      for (int y = box.y; y < box.y + box.height; ++y) {
        const int* row = ids.ptr<int>(y);
        for (int x = box.x; x < box.x + box.width; ++x) n += row[x] == want;
      }
      g.visible_fraction = std::min(1.0, n / area);
    }
    g.counted = g.diameter_px >= p.min_face_px && g.visible_fraction >= p.min_visible_fraction;
    out.push_back(g);
  }
  return out;
}

}  // namespace ades::ground_truth
