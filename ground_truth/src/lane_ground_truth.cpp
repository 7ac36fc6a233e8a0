#include "ades/ground_truth/lane_ground_truth.hpp"

#include <algorithm>
#include <cmath>

namespace ades::ground_truth {
namespace {

// Liang-Barsky clip of segment a-b to [x0,x1]x[y0,y1]; false when fully outside.
bool clipSegment(cv::Point2d& a, cv::Point2d& b, double x0, double x1, double y0, double y1) {
  double t0 = 0.0, t1 = 1.0;
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double p[4] = {-dx, dx, -dy, dy};
  const double q[4] = {a.x - x0, x1 - a.x, a.y - y0, y1 - a.y};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.0) {
      if (q[i] < 0) return false;
      continue;
    }
    const double t = q[i] / p[i];
    if (p[i] < 0)
      t0 = std::max(t0, t);
    else
      t1 = std::min(t1, t);
    if (t0 > t1) return false;
  }
  const cv::Point2d a0 = a;
  a = a0 + t0 * (b - a0);
  b = a0 + t1 * (b - a0);
  return true;
}

// World polyline densified to at most step_m between points.
std::vector<Eigen::Vector3d> densify(const std::vector<Eigen::Vector3d>& line, double step_m) {
  std::vector<Eigen::Vector3d> out;
  for (size_t i = 0; i + 1 < line.size(); ++i) {
    const double len = (line[i + 1] - line[i]).norm();
    const int n = std::max(1, static_cast<int>(std::ceil(len / step_m)));
    for (int k = 0; k < n; ++k) out.push_back(line[i] + (line[i + 1] - line[i]) * (double(k) / n));
  }
  if (!line.empty()) out.push_back(line.back());
  return out;
}

}  // namespace

std::vector<LaneBoundaryGt> computeLaneGroundTruth(const sim::RoadNetwork& net,
                                                   const sim::PinholeCamera& camera,
                                                   const sim::VehiclePose& ego,
                                                   const LaneGtParams& p) {
  return computeLaneGroundTruth(net, camera, ego, cv::Mat(), sim::MarkingStyle{}, p);
}

std::vector<LaneBoundaryGt> computeLaneGroundTruth(const sim::RoadNetwork& net,
                                                   const sim::PinholeCamera& camera,
                                                   const sim::VehiclePose& ego, const cv::Mat& ids,
                                                   const sim::MarkingStyle& style,
                                                   const LaneGtParams& p) {
  CV_Assert(ids.empty() ||
            (ids.type() == CV_32SC1 && ids.rows == camera.height() && ids.cols == camera.width()));
  CV_Assert(p.roi_rows > 0 && p.roi_rows <= camera.height() && p.sample_step_m > 0 &&
            p.image_step_px > 0);
  const pipeline::PolarFrame frame = pipeline::thesisReference(camera.width(), camera.height());
  // Pixel centres run 0..W-1; the ROI spans the pixel areas of its rows.
  const double x0 = -0.5, x1 = camera.width() - 0.5;
  const double y0 = camera.height() - p.roi_rows - 0.5, y1 = camera.height() - 0.5;
  const Eigen::Vector3d cam_pos = camera.position();
  const sim::LaneGeometry* ego_lane = net.findLane(ego.lane_id);
  const std::string ego_edge = ego_lane ? ego_lane->edge_id : std::string();

  std::vector<LaneBoundaryGt> out;
  for (const auto& b : net.boundaries) {
    if (b.type == sim::MarkingType::kNone || b.polyline.size() < 2) continue;
    const auto pts = densify(b.polyline, p.sample_step_m);
    std::vector<cv::Point2d> img;
    bool open = false;  // last appended point continues the current piece
    for (size_t i = 0; i + 1 < pts.size(); ++i) {
      if ((pts[i] - cam_pos).norm() > p.max_distance_m &&
          (pts[i + 1] - cam_pos).norm() > p.max_distance_m) {
        open = false;
        continue;
      }
      Eigen::Vector3d ca = camera.toCamera(pts[i]), cb = camera.toCamera(pts[i + 1]);
      if (ca.z() <= p.near_m && cb.z() <= p.near_m) {
        open = false;
        continue;
      }
      // Clip at the near plane.
      if (ca.z() < p.near_m) ca = ca + (cb - ca) * ((p.near_m - ca.z()) / (cb.z() - ca.z()));
      if (cb.z() < p.near_m) cb = cb + (ca - cb) * ((p.near_m - cb.z()) / (ca.z() - cb.z()));
      const auto ua = camera.projectCamera(ca, 0.0), ub = camera.projectCamera(cb, 0.0);
      if (!ua || !ub) {
        open = false;
        continue;
      }
      cv::Point2d a(ua->x(), ua->y()), c(ub->x(), ub->y());
      if (!clipSegment(a, c, x0, x1, y0, y1)) {
        open = false;
        continue;
      }
      if (!open || cv::norm(img.back() - a) > 1e-6) img.push_back(a);
      img.push_back(c);
      open = true;
    }
    if (img.size() < 2) continue;
    double vmin = img[0].y, vmax = img[0].y;
    for (const auto& q : img) {
      vmin = std::min(vmin, q.y);
      vmax = std::max(vmax, q.y);
    }
    if (vmax - vmin < p.min_visible_rows) continue;
    // Resample uniformly in the image so near and far parts weigh the same in the fit.
    std::vector<cv::Point2d> samples;
    for (size_t i = 0; i + 1 < img.size(); ++i) {
      const double len = cv::norm(img[i + 1] - img[i]);
      const int n = std::max(1, static_cast<int>(std::ceil(len / p.image_step_px)));
      for (int k = 0; k < n; ++k)
        samples.push_back(img[i] + (img[i + 1] - img[i]) * (double(k) / n));
    }
    samples.push_back(img.back());

    double visible = 1.0;
    if (!ids.empty()) {
      long open_px = 0;
      for (const auto& q : samples) {
        const int x = std::clamp(cvRound(q.x), 0, ids.cols - 1);
        const int y = std::clamp(cvRound(q.y), 0, ids.rows - 1);
        open_px += ids.at<int>(y, x) == 0;
      }
      visible = double(open_px) / double(samples.size());
      if (visible < p.min_visible_fraction) continue;
    }

    LaneBoundaryGt g;
    g.boundary_id = b.id;
    g.visible_fraction = visible;
    const sim::Rgb& rgb = b.type == sim::MarkingType::kCentre ? style.centre_colour : style.colour;
    g.colour = rgb[2] < 0.5f * rgb[0] ? "yellow" : "white";
    g.type = b.type;
    g.image_polyline = std::move(img);
    g.line = pipeline::fitLine(samples, frame);
    g.line.intensity = 0.0;
    g.visible_rows = vmax - vmin;
    if (!ego.lane_id.empty()) {
      // Sides are named along the boundary's own edge; a centre line emitted by the opposite
      // edge runs the other way, so its sides swap for the ego.
      const bool same_direction = b.edge_id == ego_edge;
      const bool ego_on_left = b.left_lane == ego.lane_id,
                 ego_on_right = b.right_lane == ego.lane_id;
      g.ego_right = same_direction ? ego_on_left : ego_on_right;
      g.ego_left = same_direction ? ego_on_right : ego_on_left;
      g.bounds_ego = g.ego_left || g.ego_right;
    }
    out.push_back(std::move(g));
  }
  return out;
}

}  // namespace ades::ground_truth
