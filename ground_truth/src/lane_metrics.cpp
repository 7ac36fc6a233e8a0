#include "ades/ground_truth/lane_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

namespace ades::ground_truth {

// ---------------------------------------------------------------------------------------------
// Lane representation

std::vector<int> tusimpleHSamples(int height, int roi_rows, int step_px) {
  CV_Assert(height > 0 && roi_rows > 0 && roi_rows <= height);
  const int step = step_px > 0 ? step_px : std::max(1, int(std::lround(10.0 * height / 720.0)));
  std::vector<int> rows;
  for (int v = height - step; v >= height - roi_rows; v -= step) rows.push_back(v);
  std::reverse(rows.begin(), rows.end());
  return rows;
}

TusimpleLane tusimpleLaneXs(const LanePolyline& lane, const std::vector<int>& h_samples,
                            int width) {
  TusimpleLane xs(h_samples.size(), kTusimpleAbsent);
  for (size_t k = 0; k < h_samples.size(); ++k) {
    const double x = laneXAtRow(lane, h_samples[k]);
    if (std::isnan(x)) continue;
    const long xi = std::lround(x);
    if (xi >= 0 && xi < width) xs[k] = int(xi);
  }
  return xs;
}

double laneXAtRow(const LanePolyline& lane, double v) {
  for (size_t i = 0; i + 1 < lane.size(); ++i) {
    const cv::Point2d& a = lane[i];
    const cv::Point2d& b = lane[i + 1];
    if (v < std::min(a.y, b.y) || v > std::max(a.y, b.y)) continue;
    return b.y == a.y ? a.x : a.x + (b.x - a.x) * (v - a.y) / (b.y - a.y);
  }
  return std::numeric_limits<double>::quiet_NaN();
}

double lateralErrorAt(const LanePolyline& gt, const LanePolyline& pred, double v, double px_per_m) {
  CV_Assert(px_per_m > 0);
  return (laneXAtRow(pred, v) - laneXAtRow(gt, v)) / px_per_m;  // NaN propagates
}

double lateralErrorMetres(const LanePolyline& gt, const LanePolyline& pred, double distance_m,
                          const sim::PinholeCamera& camera, double ground_z) {
  CV_Assert(distance_m > 0);
  const Eigen::Vector3d cam = camera.position();
  Eigen::Vector3d fwd = camera.pixelRay({camera.cx(), camera.cy()});
  fwd.z() = 0;
  if (fwd.norm() < 1e-9) return NAN;
  fwd.normalize();
  const Eigen::Vector3d right = fwd.cross(Eigen::Vector3d::UnitZ());
  auto ground = [&](const cv::Point2d& q) { return camera.pixelToGround({q.x, q.y}, ground_z); };
  auto ahead = [&](const Eigen::Vector3d& w) { return (w - cam).dot(fwd); };
  for (size_t i = 0; i + 1 < gt.size(); ++i) {
    const auto a = ground(gt[i]), b = ground(gt[i + 1]);
    if (!a || !b) continue;
    const double fa = ahead(*a), fb = ahead(*b);
    if ((fa - distance_m) * (fb - distance_m) > 0 || fa == fb) continue;
    // Between two dense vertices the image segment is straight; interpolate on the ground.
    const double t = (distance_m - fa) / (fb - fa);
    const auto at = camera.project(*a + t * (*b - *a));
    if (!at) return NAN;
    const double v = at->y();
    const double u_pred = laneXAtRow(pred, v);
    if (!std::isfinite(u_pred)) return NAN;
    const auto p = ground({u_pred, v});
    if (!p) return NAN;
    return (*p - (*a + t * (*b - *a))).dot(right);
  }
  return NAN;
}

AbsErrorSummary summarizeAbsErrors(std::vector<double> values) {
  AbsErrorSummary out;
  for (double& v : values) v = std::abs(v);
  values.erase(
      std::remove_if(values.begin(), values.end(), [](double v) { return !std::isfinite(v); }),
      values.end());
  out.n = static_cast<long>(values.size());
  if (values.empty()) return out;
  std::sort(values.begin(), values.end());
  auto quantile = [&](double q) {
    const double pos = q * (values.size() - 1);
    const size_t lo = static_cast<size_t>(std::floor(pos));
    const size_t hi = std::min(values.size() - 1, lo + 1);
    return values[lo] + (pos - lo) * (values[hi] - values[lo]);
  };
  out.median = quantile(0.5);
  out.p95 = quantile(0.95);
  return out;
}

std::vector<TusimpleLane> tusimpleLanes(const std::vector<LanePolyline>& lanes,
                                        const std::vector<int>& h_samples, int width) {
  std::vector<TusimpleLane> out;
  for (const auto& lane : lanes) {
    TusimpleLane xs = tusimpleLaneXs(lane, h_samples, width);
    if (std::any_of(xs.begin(), xs.end(), [](int x) { return x >= 0; }))
      out.push_back(std::move(xs));
  }
  return out;
}

std::vector<LanePolyline> lanesFromLines(const std::vector<pipeline::PolarLine>& lines,
                                         cv::Size frame, int roi_rows) {
  const pipeline::PolarFrame ref = pipeline::thesisReference(frame.width, frame.height);
  const double v_top = frame.height - roi_rows, v_bottom = frame.height - 1;
  std::vector<LanePolyline> out;
  for (const auto& line : lines) {
    cv::Point2d p0, p1;
    if (!pipeline::clipToRows(line, ref, v_top, v_bottom, frame.width, p0, p1)) continue;
    if (p0.y < p1.y) std::swap(p0, p1);  // near (larger v) first
    out.push_back({p0, p1});
  }
  return out;
}

std::vector<LanePolyline> lanesFromGroundTruth(const std::vector<LaneBoundaryGt>& gt) {
  std::vector<LanePolyline> out;
  out.reserve(gt.size());
  for (const auto& g : gt) out.push_back(g.image_polyline);
  return out;
}

// ---------------------------------------------------------------------------------------------
// TuSimple

double tusimpleLaneAngle(const TusimpleLane& xs, const std::vector<int>& h_samples) {
  CV_Assert(xs.size() == h_samples.size());
  // Ordinary least squares of x on y (sklearn's LinearRegression in lane.py).
  double n = 0, sy = 0, sx = 0;
  for (size_t i = 0; i < xs.size(); ++i)
    if (xs[i] >= 0) {
      n += 1;
      sy += h_samples[i];
      sx += xs[i];
    }
  if (n < 2) return 0.0;
  const double my = sy / n, mx = sx / n;
  double syy = 0, syx = 0;
  for (size_t i = 0; i < xs.size(); ++i)
    if (xs[i] >= 0) {
      syy += (h_samples[i] - my) * (h_samples[i] - my);
      syx += (h_samples[i] - my) * (xs[i] - mx);
    }
  // All on one row: sklearn returns slope 0 there too.
  return syy > 0 ? std::atan(syx / syy) : 0.0;
}

double tusimpleLineAccuracy(const TusimpleLane& pred, const TusimpleLane& gt, double thresh_px) {
  CV_Assert(pred.size() == gt.size());
  if (gt.empty()) return 0.0;
  int hits = 0;
  for (size_t i = 0; i < gt.size(); ++i) {
    const double p = pred[i] >= 0 ? pred[i] : -100.0;
    const double g = gt[i] >= 0 ? gt[i] : -100.0;
    if (std::abs(p - g) < thresh_px) ++hits;
  }
  return double(hits) / double(gt.size());
}

TusimpleFrameScore scoreTusimple(const std::vector<TusimpleLane>& pred,
                                 const std::vector<TusimpleLane>& gt,
                                 const std::vector<int>& h_samples, int frame_width,
                                 double run_time_ms, const TusimpleParams& p) {
  CV_Assert(frame_width > 0);
  for (const auto& l : pred)
    if (l.size() != h_samples.size())
      throw std::invalid_argument(
          "scoreTusimple: a predicted lane's length differs from "
          "h_samples'");
  for (const auto& l : gt)
    if (l.size() != h_samples.size())
      throw std::invalid_argument(
          "scoreTusimple: a ground-truth lane's length differs from "
          "h_samples'");
  if (run_time_ms > p.max_run_time_ms || gt.size() + 2 < pred.size()) return {0.0, 0.0, 1.0};

  const double base = p.pixel_thresh_px * frame_width / double(TusimpleParams::kTusimpleWidthPx);
  std::vector<double> line_accs;
  double fn = 0, matched = 0;
  for (const auto& g : gt) {
    const double thresh = base / std::cos(tusimpleLaneAngle(g, h_samples));
    double max_acc = 0.0;
    for (const auto& d : pred) max_acc = std::max(max_acc, tusimpleLineAccuracy(d, g, thresh));
    if (max_acc < p.pt_thresh)
      fn += 1;
    else
      matched += 1;
    line_accs.push_back(max_acc);
  }
  const double fp = double(pred.size()) - matched;
  if (gt.size() > 4 && fn > 0) fn -= 1;
  double s = 0;
  for (double a : line_accs) s += a;
  if (gt.size() > 4) s -= *std::min_element(line_accs.begin(), line_accs.end());
  const double denom = std::max(std::min(4.0, double(gt.size())), 1.0);
  return {s / denom, pred.empty() ? 0.0 : fp / double(pred.size()), fn / denom};
}

// ---------------------------------------------------------------------------------------------
// TuSimple JSON lines

std::string tusimpleJsonLine(const std::vector<std::vector<int>>& lanes_x,
                             const std::vector<int>& h_samples, const std::string& raw_file,
                             double run_time_ms) {
  nlohmann::ordered_json j;  // keeps TuSimple's field order
  j["lanes"] = lanes_x;
  j["h_samples"] = h_samples;
  j["raw_file"] = raw_file;
  if (run_time_ms >= 0) j["run_time"] = run_time_ms;
  return j.dump();
}

namespace {

[[noreturn]] void fail(const std::string& file, int line_no, const std::string& field,
                       const std::string& why) {
  throw std::runtime_error(file + ":" + std::to_string(line_no) + ": field '" + field +
                           "': " + why);
}

int pixelValue(const nlohmann::json& v, const std::string& file, int line_no,
               const std::string& field) {
  if (!v.is_number()) fail(file, line_no, field, "not a number");
  const double d = v.get<double>();
  if (!std::isfinite(d) || std::abs(d) > 1e9) fail(file, line_no, field, "out of range");
  return int(std::lround(d));
}

}  // namespace

TusimpleRecord parseTusimpleJsonLine(const std::string& text, const std::string& file,
                                     int line_no) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw std::runtime_error(file + ":" + std::to_string(line_no) + ": not JSON: " + e.what());
  }
  if (!j.is_object())
    throw std::runtime_error(file + ":" + std::to_string(line_no) + ": not a JSON object");
  TusimpleRecord r;
  for (const char* key : {"lanes", "h_samples", "raw_file"})
    if (!j.contains(key)) fail(file, line_no, key, "missing");

  const auto& hs = j["h_samples"];
  if (!hs.is_array()) fail(file, line_no, "h_samples", "not an array");
  for (size_t i = 0; i < hs.size(); ++i)
    r.h_samples.push_back(pixelValue(hs[i], file, line_no, "h_samples[" + std::to_string(i) + "]"));

  const auto& lanes = j["lanes"];
  if (!lanes.is_array()) fail(file, line_no, "lanes", "not an array");
  for (size_t k = 0; k < lanes.size(); ++k) {
    const std::string name = "lanes[" + std::to_string(k) + "]";
    if (!lanes[k].is_array()) fail(file, line_no, name, "not an array");
    if (lanes[k].size() != r.h_samples.size())
      fail(file, line_no, name,
           std::to_string(lanes[k].size()) + " values for " + std::to_string(r.h_samples.size()) +
               " h_samples");
    TusimpleLane xs;
    for (size_t i = 0; i < lanes[k].size(); ++i)
      xs.push_back(pixelValue(lanes[k][i], file, line_no, name + "[" + std::to_string(i) + "]"));
    r.lanes.push_back(std::move(xs));
  }

  if (!j["raw_file"].is_string()) fail(file, line_no, "raw_file", "not a string");
  r.raw_file = j["raw_file"].get<std::string>();

  if (j.contains("run_time")) {
    if (!j["run_time"].is_number()) fail(file, line_no, "run_time", "not a number");
    r.run_time_ms = j["run_time"].get<double>();
  }
  return r;
}

// ---------------------------------------------------------------------------------------------
// CULane

int culaneLaneWidthPx(int frame_width) {
  return std::max(1, int(std::lround(30.0 * frame_width / 1640.0)));
}

cv::Mat culaneLaneMask(const LanePolyline& lane, cv::Size frame, int width_px) {
  cv::Mat m = cv::Mat::zeros(frame, CV_8UC1);
  // cv::Point2f -> cv::Point rounds, as CULane's calls of cv::line do.
  auto px = [](const cv::Point2d& p) { return cv::Point(cvRound(p.x), cvRound(p.y)); };
  for (size_t i = 0; i + 1 < lane.size(); ++i)
    cv::line(m, px(lane[i]), px(lane[i + 1]), cv::Scalar(1), width_px, cv::LINE_8);
  return m;
}

double maskIou(const cv::Mat& a, const cv::Mat& b) {
  CV_Assert(a.size() == b.size() && a.type() == CV_8UC1 && b.type() == CV_8UC1);
  cv::Mat both, either;
  cv::bitwise_and(a, b, both);
  cv::bitwise_or(a, b, either);
  const int u = cv::countNonZero(either);
  return u > 0 ? double(cv::countNonZero(both)) / double(u) : 0.0;
}

std::vector<int> maxWeightAssignment(const std::vector<std::vector<double>>& weight) {
  const size_t rows = weight.size();
  const size_t cols = rows ? weight[0].size() : 0;
  std::vector<int> result(rows, -1);
  if (rows == 0 || cols == 0) return result;
  for (const auto& r : weight) CV_Assert(r.size() == cols);
  // The method needs n <= m: run on the transpose when there are more rows than columns.
  const bool transpose = rows > cols;
  const size_t n = transpose ? cols : rows, m = transpose ? rows : cols;
  auto cost = [&](size_t i, size_t j) {  // 1-based, minimised
    return -(transpose ? weight[j - 1][i - 1] : weight[i - 1][j - 1]);
  };
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(n + 1, 0.0), v(m + 1, 0.0);
  std::vector<size_t> p(m + 1, 0), way(m + 1, 0);  // p[j]: row assigned to column j
  for (size_t i = 1; i <= n; ++i) {
    p[0] = i;
    size_t j0 = 0;
    std::vector<double> minv(m + 1, inf);
    std::vector<bool> used(m + 1, false);
    do {
      used[j0] = true;
      const size_t i0 = p[j0];
      double delta = inf;
      size_t j1 = 0;
      for (size_t j = 1; j <= m; ++j) {
        if (used[j]) continue;
        const double cur = cost(i0, j) - u[i0] - v[j];
        if (cur < minv[j]) {
          minv[j] = cur;
          way[j] = j0;
        }
        if (minv[j] < delta) {
          delta = minv[j];
          j1 = j;
        }
      }
      for (size_t j = 0; j <= m; ++j) {
        if (used[j]) {
          u[p[j]] += delta;
          v[j] -= delta;
        } else {
          minv[j] -= delta;
        }
      }
      j0 = j1;
    } while (p[j0] != 0);
    do {
      const size_t j1 = way[j0];
      p[j0] = p[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  for (size_t j = 1; j <= m; ++j) {
    if (p[j] == 0) continue;
    if (transpose)
      result[j - 1] = int(p[j] - 1);
    else
      result[p[j] - 1] = int(j - 1);
  }
  return result;
}

CulaneFrameScore scoreCulane(const std::vector<LanePolyline>& pred,
                             const std::vector<LanePolyline>& gt, cv::Size frame,
                             const CulaneParams& p) {
  CV_Assert(frame.width > 0 && frame.height > 0);
  const int width_px = p.width_px > 0 ? p.width_px : culaneLaneWidthPx(frame.width);
  CulaneFrameScore s;
  s.iou.assign(gt.size(), std::vector<double>(pred.size(), 0.0));
  std::vector<cv::Mat> pred_masks;
  for (const auto& d : pred) pred_masks.push_back(culaneLaneMask(d, frame, width_px));
  for (size_t g = 0; g < gt.size(); ++g) {
    if (gt[g].size() < 2) continue;  // CULane: similarity 0 for lanes of fewer than 2 points
    const cv::Mat gm = culaneLaneMask(gt[g], frame, width_px);
    for (size_t d = 0; d < pred.size(); ++d)
      if (pred[d].size() >= 2) s.iou[g][d] = maskIou(gm, pred_masks[d]);
  }
  const std::vector<int> assign = maxWeightAssignment(s.iou);
  for (size_t g = 0; g < gt.size(); ++g)
    if (assign[g] >= 0 && s.iou[g][size_t(assign[g])] > p.iou_threshold)
      s.matches.emplace_back(int(g), assign[g]);
  s.tp = int(s.matches.size());
  s.fp = int(pred.size()) - s.tp;
  s.fn = int(gt.size()) - s.tp;
  return s;
}

}  // namespace ades::ground_truth
