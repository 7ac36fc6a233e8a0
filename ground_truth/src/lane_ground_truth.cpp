#include "ades/ground_truth/lane_ground_truth.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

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

// The frame's pixel areas: centres run 0..W-1 and 0..H-1.
struct Box {
  double x0, x1, y0, y1;
};

// The ROI part of a boundary's densified polyline, in polyline order: every piece inside the
// ROI box, joined where consecutive.
std::vector<cv::Point2d> roiPolyline(const std::vector<Eigen::Vector3d>& pts,
                                     const sim::PinholeCamera& camera, const Box& roi,
                                     const LaneGtParams& p) {
  const Eigen::Vector3d cam_pos = camera.position();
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
    if (!clipSegment(a, c, roi.x0, roi.x1, roi.y0, roi.y1)) {
      open = false;
      continue;
    }
    if (!open || cv::norm(img.back() - a) > 1e-6) img.push_back(a);
    img.push_back(c);
    open = true;
  }
  return img;
}

double rowSpan(const std::vector<cv::Point2d>& img) {
  if (img.empty()) return 0.0;
  double vmin = img[0].y, vmax = img[0].y;
  for (const auto& q : img) {
    vmin = std::min(vmin, q.y);
    vmax = std::max(vmax, q.y);
  }
  return vmax - vmin;
}

// Points every step_px or closer along the polyline, both ends included.
std::vector<cv::Point2d> resample(const std::vector<cv::Point2d>& img, double step_px) {
  std::vector<cv::Point2d> samples;
  for (size_t i = 0; i + 1 < img.size(); ++i) {
    const double len = cv::norm(img[i + 1] - img[i]);
    const int n = std::max(1, static_cast<int>(std::ceil(len / step_px)));
    for (int k = 0; k < n; ++k) samples.push_back(img[i] + (img[i + 1] - img[i]) * (double(k) / n));
  }
  if (!img.empty()) samples.push_back(img.back());
  return samples;
}

bool hidden(const cv::Mat& ids, const cv::Point2d& q) {
  const int x = std::clamp(cvRound(q.x), 0, ids.cols - 1);
  const int y = std::clamp(cvRound(q.y), 0, ids.rows - 1);
  return ids.at<int>(y, x) != 0;
}

// The runs of densified points in front of the near plane, each in camera coordinates with the
// near-plane crossings at its ends, oriented near to far (the nearer end first).
std::vector<std::vector<Eigen::Vector3d>> frontRuns(const std::vector<Eigen::Vector3d>& pts,
                                                    const sim::PinholeCamera& camera,
                                                    double near_m) {
  std::vector<std::vector<Eigen::Vector3d>> runs;
  std::vector<Eigen::Vector3d> run;
  Eigen::Vector3d prev = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < pts.size(); ++i) {
    const Eigen::Vector3d c = camera.toCamera(pts[i]);
    const bool front = c.z() > near_m, prev_front = i > 0 && prev.z() > near_m;
    if (i > 0 && front != prev_front)  // crossing the near plane between prev and c
      run.push_back(prev + (c - prev) * ((near_m - prev.z()) / (c.z() - prev.z())));
    if (front) run.push_back(c);
    if (!front && prev_front) runs.push_back(std::move(run)), run.clear();
    prev = c;
  }
  if (!run.empty()) runs.push_back(std::move(run));
  for (auto& r : runs)
    if (r.front().z() > r.back().z()) std::reverse(r.begin(), r.end());
  return runs;
}

// A near-to-far run projected and walked until it passes max_distance_m or goes behind a crest:
// the pinhole row (lens distortion aside, so that points far outside the frame do not fold
// back) may not fall back below the highest row reached by more than crest_tolerance_px.
std::vector<cv::Point2d> projectUntilHidden(const std::vector<Eigen::Vector3d>& run,
                                            const sim::PinholeCamera& camera,
                                            const LaneGtParams& p) {
  std::vector<cv::Point2d> out;
  double v_top = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& c : run) {
    if (c.norm() > p.max_distance_m) break;
    const double v_pinhole = camera.cy() + camera.fy() * c.y() / c.z();
    if (v_pinhole > v_top + p.crest_tolerance_px) break;
    v_top = std::min(v_top, v_pinhole);
    const auto uv = camera.projectCamera(c, 0.0);
    // Near points beside the camera can lie past the lens model's fold (no pixel images
    // them): skip those at the start; a gap later ends the run.
    if (!uv) {
      if (out.empty()) continue;
      break;
    }
    out.emplace_back(uv->x(), uv->y());
  }
  return out;
}

// The first piece of the polyline inside the box: from where it enters to where it leaves.
std::vector<cv::Point2d> firstPieceInside(const std::vector<cv::Point2d>& img, const Box& box) {
  std::vector<cv::Point2d> piece;
  for (size_t i = 0; i + 1 < img.size(); ++i) {
    cv::Point2d a = img[i], b = img[i + 1];
    if (!clipSegment(a, b, box.x0, box.x1, box.y0, box.y1)) {
      if (!piece.empty()) break;
      continue;
    }
    if (piece.empty()) piece.push_back(a);
    piece.push_back(b);
    if (cv::norm(b - img[i + 1]) > 1e-9) break;  // the segment leaves the box
  }
  return piece;
}

// The polyline between arc lengths t0 and t1 (px from its start), ends interpolated.
std::vector<cv::Point2d> subPolyline(const std::vector<cv::Point2d>& img, double t0, double t1) {
  std::vector<cv::Point2d> out;
  double t = 0.0;
  for (size_t i = 0; i + 1 < img.size() && t <= t1; ++i) {
    const double len = cv::norm(img[i + 1] - img[i]);
    const auto at = [&](double s) { return img[i] + (img[i + 1] - img[i]) * ((s - t) / len); };
    if (len > 0 && t + len >= t0) {
      if (out.empty()) out.push_back(at(std::max(t0, t)));
      out.push_back(t + len <= t1 ? img[i + 1] : at(t1));
    }
    t += len;
  }
  return out;
}

// The polyline from its first visible sample to the start of the first hidden run longer than
// occlusion_gap_px; empty when no sample is visible.
std::vector<cv::Point2d> cutAtOcclusion(const std::vector<cv::Point2d>& img, const cv::Mat& ids,
                                        const LaneGtParams& p) {
  if (ids.empty() || img.size() < 2) return img;
  double t = 0.0, t_first = -1.0, t_last = -1.0, run_start = -1.0;
  bool cut = false;
  for (size_t i = 0; i + 1 < img.size() && !cut; ++i) {
    const double len = cv::norm(img[i + 1] - img[i]);
    const int n = std::max(1, static_cast<int>(std::ceil(len / p.occlusion_step_px)));
    for (int k = 0; k <= n && !cut; ++k) {
      if (k == n && i + 2 < img.size()) break;  // the next segment's first sample
      const double s = t + len * double(k) / n;
      if (!hidden(ids, img[i] + (img[i + 1] - img[i]) * (double(k) / n))) {
        if (t_first < 0) t_first = s;
        t_last = s;
        run_start = -1.0;
      } else if (t_first >= 0) {
        if (run_start < 0) run_start = t_last;
        cut = s - run_start > p.occlusion_gap_px;
      }
    }
    t += len;
  }
  if (t_first < 0) return {};
  return subPolyline(img, t_first, t_last);
}

// The boundary's whole visible image polyline, near to far: of its runs in front of the
// camera, the one spanning the most rows.
std::vector<cv::Point2d> fullPolyline(const std::vector<Eigen::Vector3d>& pts,
                                      const sim::PinholeCamera& camera, const cv::Mat& ids,
                                      const Box& frame, const LaneGtParams& p) {
  std::vector<cv::Point2d> best;
  for (const auto& run : frontRuns(pts, camera, p.near_m)) {
    std::vector<cv::Point2d> img =
        cutAtOcclusion(firstPieceInside(projectUntilHidden(run, camera, p), frame), ids, p);
    if (img.size() >= 2 && rowSpan(img) > rowSpan(best)) best = std::move(img);
  }
  return best;
}

// Camera x of the boundary's nearest point in front of the near plane, m; NaN when none is.
double nearestLateral(const std::vector<Eigen::Vector3d>& pts, const sim::PinholeCamera& camera,
                      double near_m) {
  double best_z = std::numeric_limits<double>::infinity(), x = NAN;
  for (const Eigen::Vector3d& q : pts) {
    const Eigen::Vector3d c = camera.toCamera(q);
    if (c.z() > near_m && c.z() < best_z) best_z = c.z(), x = c.x();
  }
  return x;
}

// Colour and the ego roles, shared by both truths.
void describe(LaneBoundaryGt& g, const sim::LaneBoundary& b, const sim::VehiclePose& ego,
              const std::string& ego_edge, const sim::MarkingStyle& style) {
  g.boundary_id = b.id;
  const sim::Rgb& rgb = b.type == sim::MarkingType::kCentre ? style.centre_colour : style.colour;
  g.colour = rgb[2] < 0.5f * rgb[0] ? "yellow" : "white";
  g.type = b.type;
  if (ego.lane_id.empty()) return;
  // Sides are named along the boundary's own edge; a centre line emitted by the opposite edge
  // runs the other way, so its sides swap for the ego.
  const bool same_direction = b.edge_id == ego_edge;
  const bool ego_on_left = b.left_lane == ego.lane_id, ego_on_right = b.right_lane == ego.lane_id;
  g.ego_right = same_direction ? ego_on_left : ego_on_right;
  g.ego_left = same_direction ? ego_on_right : ego_on_left;
  g.bounds_ego = g.ego_left || g.ego_right;
}

// The ROI truth of one boundary: its ROI polyline, the thesis line and the visible share;
// in_roi when it spans min_visible_rows and is visible enough.
void addRoiTruth(LaneBoundaryGt& g, std::vector<cv::Point2d> img, const cv::Mat& ids,
                 const pipeline::PolarFrame& frame, const LaneGtParams& p) {
  if (img.size() < 2) return;
  const double rows = rowSpan(img);
  if (rows < p.min_visible_rows) return;
  // Resample uniformly in the image so near and far parts weigh the same in the fit.
  const std::vector<cv::Point2d> samples = resample(img, p.image_step_px);
  double visible = 1.0;
  if (!ids.empty()) {
    long open_px = 0;
    for (const auto& q : samples) open_px += !hidden(ids, q);
    visible = double(open_px) / double(samples.size());
    if (visible < p.min_visible_fraction) return;
  }
  g.visible_fraction = visible;
  g.image_polyline = std::move(img);
  g.line = pipeline::fitLine(samples, frame);
  g.line.intensity = 0.0;
  g.visible_rows = rows;
  g.in_roi = true;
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
  return computeLaneGroundTruthViews(net, camera, ego, ids, style, p).roi;
}

LaneGroundTruth computeLaneGroundTruthViews(const sim::RoadNetwork& net,
                                            const sim::PinholeCamera& camera,
                                            const sim::VehiclePose& ego, const cv::Mat& ids,
                                            const sim::MarkingStyle& style, const LaneGtParams& p) {
  CV_Assert(ids.empty() ||
            (ids.type() == CV_32SC1 && ids.rows == camera.height() && ids.cols == camera.width()));
  CV_Assert(p.roi_rows > 0 && p.roi_rows <= camera.height() && p.sample_step_m > 0 &&
            p.image_step_px > 0 && p.occlusion_step_px > 0);
  const pipeline::PolarFrame frame = pipeline::thesisReference(camera.width(), camera.height());
  // Pixel centres run 0..W-1; the ROI spans the pixel areas of its rows.
  const Box full{-0.5, camera.width() - 0.5, -0.5, camera.height() - 0.5};
  const Box roi{full.x0, full.x1, camera.height() - p.roi_rows - 0.5, full.y1};
  const sim::LaneGeometry* ego_lane = net.findLane(ego.lane_id);
  const std::string ego_edge = ego_lane ? ego_lane->edge_id : std::string();

  LaneGroundTruth out;
  for (const auto& b : net.boundaries) {
    if (b.type == sim::MarkingType::kNone || b.polyline.size() < 2) continue;
    const auto pts = densify(b.polyline, p.sample_step_m);
    LaneBoundaryGt g;
    addRoiTruth(g, roiPolyline(pts, camera, roi, p), ids, frame, p);
    g.full_polyline = fullPolyline(pts, camera, ids, full, p);
    g.lateral_m = nearestLateral(pts, camera, p.near_m);
    g.full_rows = rowSpan(g.full_polyline);
    g.in_full = g.full_polyline.size() >= 2 && g.full_rows >= p.min_full_rows;
    if (!g.in_roi && !g.in_full) continue;
    describe(g, b, ego, ego_edge, style);
    if (g.in_roi) out.roi.push_back(g);
    if (g.in_full) out.full.push_back(std::move(g));
  }
  return out;
}

std::vector<bool> tusimpleSelection(const std::vector<LaneBoundaryGt>& gt, size_t max_lanes) {
  std::vector<bool> keep(gt.size(), gt.size() <= max_lanes);
  if (gt.size() <= max_lanes) return keep;
  std::vector<size_t> order(gt.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  const auto dist = [&](size_t i) {
    return std::isnan(gt[i].lateral_m) ? HUGE_VAL : std::abs(gt[i].lateral_m);
  };
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return dist(a) < dist(b); });
  for (size_t k = 0; k < max_lanes; ++k) keep[order[k]] = true;
  return keep;
}

}  // namespace ades::ground_truth
