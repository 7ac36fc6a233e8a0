#include "ades/ground_truth/lane_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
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

std::vector<int> tusimpleFullHSamples(int height) {
  CV_Assert(height > 0);
  std::vector<int> rows;
  for (int r = 160; r <= 710; r += 10) rows.push_back(int(std::lround(double(r) * height / 720.0)));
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

LanePointAhead lanePointAhead(const LanePolyline& gt, double distance_m,
                              const sim::PinholeCamera& camera, double ground_z) {
  CV_Assert(distance_m > 0);
  LanePointAhead out;
  const Eigen::Vector3d cam = camera.position();
  Eigen::Vector3d fwd = camera.pixelRay({camera.cx(), camera.cy()});
  fwd.z() = 0;
  if (fwd.norm() < 1e-9) return out;
  fwd.normalize();
  out.right = fwd.cross(Eigen::Vector3d::UnitZ());
  auto ground = [&](const cv::Point2d& q) { return camera.pixelToGround({q.x, q.y}, ground_z); };
  auto ahead = [&](const Eigen::Vector3d& w) { return (w - cam).dot(fwd); };
  // Each vertex is back-projected once: the next segment starts where this one ends.
  std::optional<Eigen::Vector3d> next = gt.size() >= 2 ? ground(gt[0]) : std::nullopt;
  for (size_t i = 0; i + 1 < gt.size(); ++i) {
    const std::optional<Eigen::Vector3d> a = next;
    next = ground(gt[i + 1]);
    const std::optional<Eigen::Vector3d>& b = next;
    if (!a || !b) continue;
    const double fa = ahead(*a), fb = ahead(*b);
    if ((fa - distance_m) * (fb - distance_m) > 0 || fa == fb) continue;
    // Between two dense vertices the image segment is straight; interpolate on the ground.
    const double t = (distance_m - fa) / (fb - fa);
    out.ground = *a + t * (*b - *a);
    const auto at = camera.project(out.ground);
    if (!at) return out;
    out.v = at->y();
    out.valid = true;
    return out;
  }
  return out;
}

double lateralErrorMetres(const LanePointAhead& at, const LanePolyline& pred,
                          const sim::PinholeCamera& camera, double ground_z) {
  if (!at.valid) return NAN;
  const double u_pred = laneXAtRow(pred, at.v);
  if (!std::isfinite(u_pred)) return NAN;
  const auto p = camera.pixelToGround({u_pred, at.v}, ground_z);
  if (!p) return NAN;
  return (*p - at.ground).dot(at.right);
}

double lateralErrorMetres(const LanePolyline& gt, const LanePolyline& pred, double distance_m,
                          const sim::PinholeCamera& camera, double ground_z) {
  return lateralErrorMetres(lanePointAhead(gt, distance_m, camera, ground_z), pred, camera,
                            ground_z);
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

std::vector<LanePolyline> fullLanesFromGroundTruth(const std::vector<LaneBoundaryGt>& gt) {
  std::vector<LanePolyline> out;
  out.reserve(gt.size());
  for (const auto& g : gt) out.push_back(g.full_polyline);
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

namespace {

void checkTusimpleLengths(const std::vector<TusimpleLane>& pred,
                          const std::vector<TusimpleLane>& gt, const std::vector<int>& h_samples) {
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
}

/// LaneEval.bench with cos(tusimpleLaneAngle()) of each ground-truth lane given, so a scorer
/// that holds one frame's ground truth computes them once for all methods. The lengths are
/// checked by the caller.
TusimpleFrameScore tusimpleBench(const std::vector<TusimpleLane>& pred,
                                 const std::vector<TusimpleLane>& gt,
                                 const std::vector<double>& gt_cos, int frame_width,
                                 double run_time_ms, const TusimpleParams& p) {
  if (run_time_ms > p.max_run_time_ms || gt.size() + 2 < pred.size()) return {0.0, 0.0, 1.0};
  const double base = p.pixel_thresh_px * frame_width / double(TusimpleParams::kTusimpleWidthPx);
  double fn = 0, matched = 0;
  // lane.py sums the best accuracies in ground-truth order and, past 4 lanes, takes off the
  // lowest; summing on the fly in the same order gives the same double.
  double s = 0, lowest = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < gt.size(); ++i) {
    const double thresh = base / gt_cos[i];
    double max_acc = 0.0;
    for (const auto& d : pred) max_acc = std::max(max_acc, tusimpleLineAccuracy(d, gt[i], thresh));
    if (max_acc < p.pt_thresh)
      fn += 1;
    else
      matched += 1;
    s += max_acc;
    lowest = std::min(lowest, max_acc);
  }
  const double fp = double(pred.size()) - matched;
  if (gt.size() > 4 && fn > 0) fn -= 1;
  if (gt.size() > 4) s -= lowest;
  const double denom = std::max(std::min(4.0, double(gt.size())), 1.0);
  return {s / denom, pred.empty() ? 0.0 : fp / double(pred.size()), fn / denom};
}

}  // namespace

TusimpleFrameScore scoreTusimple(const std::vector<TusimpleLane>& pred,
                                 const std::vector<TusimpleLane>& gt,
                                 const std::vector<int>& h_samples, int frame_width,
                                 double run_time_ms, const TusimpleParams& p) {
  CV_Assert(frame_width > 0);
  checkTusimpleLengths(pred, gt, h_samples);
  if (run_time_ms > p.max_run_time_ms || gt.size() + 2 < pred.size()) return {0.0, 0.0, 1.0};
  std::vector<double> gt_cos;
  gt_cos.reserve(gt.size());
  for (const auto& g : gt) gt_cos.push_back(std::cos(tusimpleLaneAngle(g, h_samples)));
  return tusimpleBench(pred, gt, gt_cos, frame_width, run_time_ms, p);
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

namespace {

/// cv::Point2f -> cv::Point rounds, as CULane's calls of cv::line do.
cv::Point culanePixel(const cv::Point2d& p) {
  return cv::Point(cvRound(p.x), cvRound(p.y));
}

/// Set bits of x (portable: the build targets x86-64 without the popcnt instruction).
inline int popcount64(uint64_t x) {
  x = x - ((x >> 1) & 0x5555555555555555ULL);
  x = (x & 0x3333333333333333ULL) + ((x >> 2) & 0x3333333333333333ULL);
  x = (x + (x >> 4)) & 0x0f0f0f0f0f0f0f0fULL;
  return int((x * 0x0101010101010101ULL) >> 56);
}

/// n <= 64 pixels of 0 or 1 as bits (bit i is p[i]), set to 0 on the way. Eight at a time:
/// with bytes b_i of 0 or 1 (little-endian), x * 0x0102040810204080 puts b_i at bit 56 + i and
/// nothing else in the top byte (the partial products are distinct powers of two, so nothing
/// carries).
inline uint64_t takeBits(uchar* p, int n) {
  uint64_t word = 0;
  int i = 0;
  for (; i + 8 <= n; i += 8) {
    uint64_t x;
    std::memcpy(&x, p + i, 8);
    word |= ((x * 0x0102040810204080ULL) >> 56) << i;
    const uint64_t zero = 0;
    std::memcpy(p + i, &zero, 8);
  }
  for (; i < n; ++i) {
    word |= uint64_t(p[i] != 0) << i;
    p[i] = 0;
  }
  return word;
}

}  // namespace

cv::Mat culaneLaneMask(const LanePolyline& lane, cv::Size frame, int width_px) {
  cv::Mat m = cv::Mat::zeros(frame, CV_8UC1);
  for (size_t i = 0; i + 1 < lane.size(); ++i)
    cv::line(m, culanePixel(lane[i]), culanePixel(lane[i + 1]), cv::Scalar(1), width_px,
             cv::LINE_8);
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
  std::vector<double> minv(m + 1);
  std::vector<char> used(m + 1);
  for (size_t i = 1; i <= n; ++i) {
    p[0] = i;
    size_t j0 = 0;
    std::fill(minv.begin(), minv.end(), inf);
    std::fill(used.begin(), used.end(), 0);
    do {
      used[j0] = 1;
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

namespace {

/// The assignment maximising the summed IoU and CULane's counts, from s.iou.
void countCulane(CulaneFrameScore& s, size_t n_gt, size_t n_pred, double iou_threshold) {
  const std::vector<int> assign = maxWeightAssignment(s.iou);
  for (size_t g = 0; g < n_gt; ++g)
    if (assign[g] >= 0 && s.iou[g][size_t(assign[g])] > iou_threshold)
      s.matches.emplace_back(int(g), assign[g]);
  s.tp = int(s.matches.size());
  s.fp = int(n_pred) - s.tp;
  s.fn = int(n_gt) - s.tp;
}

}  // namespace

CulaneFrameScore scoreCulane(const std::vector<LanePolyline>& pred,
                             const std::vector<LanePolyline>& gt, cv::Size frame,
                             const CulaneParams& p) {
  CV_Assert(frame.width > 0 && frame.height > 0);
  LaneFrameScorer scorer(frame, {}, p);
  scorer.setGroundTruth(gt);
  return scorer.scoreCulane(pred);
}

// ---------------------------------------------------------------------------------------------
// Per-frame scoring of several methods

LaneFrameScorer::LaneFrameScorer(cv::Size frame, std::vector<int> h_samples, const CulaneParams& p)
    : frame_(frame), h_samples_(std::move(h_samples)), culane_(p) {
  CV_Assert(frame.width > 0 && frame.height > 0);
  width_px_ = p.width_px > 0 ? p.width_px : culaneLaneWidthPx(frame.width);
  // cv::line draws a thick segment as the rectangle of half-width ceil(thickness / 2) around
  // the segment between the rounded vertices, outlined and rounded to pixels, plus a filled
  // circle of that radius at each end: every pixel it sets is within about a pixel beyond that
  // (the random lanes of the tests reach 5.5..6 px at 9 px thickness). reach_ allows two
  // pixels more. drawMask() searches the canvas for a lane's pixels only there.
  reach_ = 0.5 * width_px_ + 3.0;
  canvas_ = cv::Mat::zeros(frame, CV_8UC1);
  cand_lo_.assign(size_t(frame.height), std::numeric_limits<int>::max());
  cand_hi_.assign(size_t(frame.height), std::numeric_limits<int>::min());
}

void LaneFrameScorer::setGroundTruth(const std::vector<LanePolyline>& gt,
                                     const std::vector<bool>* tusimple) {
  CV_Assert(!tusimple || tusimple->size() == gt.size());
  if (tusimple) {
    tusimple_gt_.clear();
    for (size_t g = 0; g < gt.size(); ++g)
      if ((*tusimple)[g]) tusimple_gt_.push_back(gt[g]);
  }
  gt_x_ = tusimpleLanes(tusimple ? tusimple_gt_ : gt, h_samples_, frame_.width);
  gt_cos_.clear();
  for (const auto& g : gt_x_) gt_cos_.push_back(std::cos(tusimpleLaneAngle(g, h_samples_)));
  // Grown, never shrunk: the masks' buffers serve the next frames.
  if (gt_masks_.size() < gt.size()) gt_masks_.resize(gt.size());
  gt_drawn_.assign(gt.size(), false);
  for (size_t g = 0; g < gt.size(); ++g) {
    // CULane: similarity 0 for lanes of fewer than 2 points.
    gt_drawn_[g] = gt[g].size() >= 2;
    if (!gt_drawn_[g]) continue;
    roundVertices(gt[g]);
    drawMask(gt_masks_[g]);
  }
  n_pred_ = 0;
}

TusimpleFrameScore LaneFrameScorer::scoreTusimple(const std::vector<TusimpleLane>& pred_x,
                                                  double run_time_ms,
                                                  const TusimpleParams& p) const {
  checkTusimpleLengths(pred_x, gt_x_, h_samples_);
  return tusimpleBench(pred_x, gt_x_, gt_cos_, frame_.width, run_time_ms, p);
}

CulaneFrameScore LaneFrameScorer::scoreCulane(const std::vector<LanePolyline>& pred) {
  const size_t n_gt = gt_drawn_.size();
  pred_index_.assign(pred.size(), -1);
  for (size_t d = 0; d < pred.size(); ++d) {
    if (pred[d].size() < 2) continue;  // IoU 0
    roundVertices(pred[d]);
    if (!mayMeetGroundTruth()) continue;  // IoU 0 with every ground-truth lane
    // Methods often report the same lanes (a tracker shows its detector's polylines): the
    // mask is a function of the rounded vertices, so one drawing serves them all.
    size_t j = 0;
    while (j < n_pred_ && pred_keys_[j] != pts_) ++j;
    if (j == n_pred_) {
      if (pred_masks_.size() <= j) {
        pred_masks_.resize(j + 1);
        pred_keys_.resize(j + 1);
      }
      pred_keys_[j] = pts_;
      drawMask(pred_masks_[j]);
      ++n_pred_;
    }
    pred_index_[d] = int(j);
  }
  CulaneFrameScore s;
  s.iou.assign(n_gt, std::vector<double>(pred.size(), 0.0));
  for (size_t g = 0; g < n_gt; ++g) {
    if (!gt_drawn_[g]) continue;
    for (size_t d = 0; d < pred.size(); ++d)
      if (pred_index_[d] >= 0) s.iou[g][d] = iou(gt_masks_[g], pred_masks_[size_t(pred_index_[d])]);
  }
  countCulane(s, n_gt, pred.size(), culane_.iou_threshold);
  return s;
}

void LaneFrameScorer::roundVertices(const LanePolyline& lane) {
  // One cv::polylines call draws the same pixels as culaneLaneMask()'s cv::line per segment:
  // the same rectangle per segment, and the end circles once per vertex instead of twice (the
  // pixels are set to 1 either way). A segment whose ends round to one pixel draws only the
  // circle its neighbours draw at that vertex, so repeated vertices are dropped; dense far
  // parts of the ground truth have many. A lane that is all one pixel keeps two vertices: its
  // lone circle.
  pts_.clear();
  for (const auto& q : lane) {
    const cv::Point c = culanePixel(q);
    if (pts_.empty() || c != pts_.back()) pts_.push_back(c);
  }
  if (pts_.size() == 1) pts_.push_back(pts_.back());
}

bool LaneFrameScorer::mayMeetGroundTruth() const {
  // The pixels drawn lie within reach_ of the vertices' box (doubles: far-off vertices).
  double x_lo = pts_[0].x, x_hi = x_lo, y_lo = pts_[0].y, y_hi = y_lo;
  for (const auto& q : pts_) {
    x_lo = std::min(x_lo, double(q.x));
    x_hi = std::max(x_hi, double(q.x));
    y_lo = std::min(y_lo, double(q.y));
    y_hi = std::max(y_hi, double(q.y));
  }
  for (size_t g = 0; g < gt_drawn_.size(); ++g) {
    const BitMask& m = gt_masks_[g];
    if (!gt_drawn_[g] || m.y1 < m.y0) continue;
    if (y_hi + reach_ < m.y0 || y_lo - reach_ > m.y1) continue;
    if (x_hi + reach_ < 64.0 * m.k_min || x_lo - reach_ > 64.0 * m.k_max + 63) continue;
    return true;
  }
  return false;
}

void LaneFrameScorer::drawMask(BitMask& m) {
  m.y0 = 0;
  m.y1 = -1;
  m.rows.clear();
  m.bits.clear();
  m.count = 0;
  const int w = frame_.width, h = frame_.height;
  const cv::Point* pts = pts_.data();
  const int n_pts = int(pts_.size());
  cv::polylines(canvas_, &pts, &n_pts, 1, false, cv::Scalar(1), width_px_, cv::LINE_8);
  // The columns each row's pixels may be in (cand_lo_, cand_hi_): only those are read off the
  // canvas and cleared.
  int row_lo = h, row_hi = -1;
  auto markRow = [&](int y, double lo, double hi) {
    lo = std::max(0.0, lo);
    hi = std::min(double(w - 1), hi);
    if (lo > hi) return;
    // Clamped into the frame: int() floors, + 1 ceils.
    const size_t r = size_t(y);
    cand_lo_[r] = std::min(cand_lo_[r], int(lo));
    cand_hi_[r] = std::max(cand_hi_[r], std::min(w - 1, int(hi) + 1));
    row_lo = std::min(row_lo, y);
    row_hi = std::max(row_hi, y);
  };
  // Rows within reach_ of [y_lo, y_hi], clipped to the frame.
  auto rowsNear = [&](double y_lo, double y_hi, int& from, int& to) {
    from = int(std::ceil(std::max(0.0, y_lo - reach_)));
    to = int(std::min(double(h - 1), y_hi + reach_));
    return from <= to;
  };
  // Short segments (the dense ground truth's) go in boxes of up to kBox px a side, each
  // marked once: the box holds its segments, so their pixels are within reach_ of it.
  constexpr double kBox = 8.0;
  bool box_open = false;
  double bx_lo = 0, bx_hi = 0, by_lo = 0, by_hi = 0;
  auto closeBox = [&] {
    int from, to;
    if (box_open && rowsNear(by_lo, by_hi, from, to))
      for (int y = from; y <= to; ++y) markRow(y, bx_lo - reach_, bx_hi + reach_);
    box_open = false;
  };
  for (size_t i = 0; i + 1 < pts_.size(); ++i) {
    // Doubles: rounded coordinates of far-off vertices may be near the int limits.
    const double ax = pts_[i].x, ay = pts_[i].y, bx = pts_[i + 1].x, by = pts_[i + 1].y;
    const double x_lo = std::min(ax, bx), x_hi = std::max(ax, bx);
    const double y_lo = std::min(ay, by), y_hi = std::max(ay, by);
    if (x_hi - x_lo <= kBox && y_hi - y_lo <= kBox) {
      if (box_open && std::max(bx_hi, x_hi) - std::min(bx_lo, x_lo) <= kBox &&
          std::max(by_hi, y_hi) - std::min(by_lo, y_lo) <= kBox) {
        bx_lo = std::min(bx_lo, x_lo);
        bx_hi = std::max(bx_hi, x_hi);
        by_lo = std::min(by_lo, y_lo);
        by_hi = std::max(by_hi, y_hi);
        continue;
      }
      closeBox();
      box_open = true;
      bx_lo = x_lo;
      bx_hi = x_hi;
      by_lo = y_lo;
      by_hi = y_hi;
      continue;
    }
    closeBox();
    int from, to;
    if (!rowsNear(y_lo, y_hi, from, to)) continue;
    // A long segment: on row y its pixels lie within reach_ * sqrt(1 + slope^2) columns of its
    // line (the horizontal width of a band of half-width reach_) and within reach_ of its
    // columns.
    const double slope = ay == by ? 0.0 : (bx - ax) / (by - ay);
    const double half = reach_ * std::sqrt(1.0 + slope * slope);
    const bool use_line = ay != by && half < x_hi - x_lo + 2 * reach_;
    for (int y = from; y <= to; ++y) {
      double lo = x_lo - reach_, hi = x_hi + reach_;
      if (use_line) {
        const double x = ax + slope * (y - ay);
        lo = std::max(lo, x - half);
        hi = std::min(hi, x + half);
      }
      markRow(y, lo, hi);
    }
  }
  closeBox();
  m.k_min = std::numeric_limits<int>::max();
  m.k_max = std::numeric_limits<int>::min();
  for (int y = row_lo; y <= row_hi; ++y) {
    const int lo = cand_lo_[size_t(y)], hi = cand_hi_[size_t(y)];
    cand_lo_[size_t(y)] = std::numeric_limits<int>::max();
    cand_hi_[size_t(y)] = std::numeric_limits<int>::min();
    MaskRow sp{1, 0, m.bits.size()};  // empty
    if (lo <= hi) {
      uchar* row = canvas_.ptr<uchar>(y);
      // Read and cleared in 8-column chunks from the one holding lo to the one holding hi.
      const int c_lo = lo & ~7, c_hi = std::min(w, (hi | 7) + 1);
      for (int k = lo / 64; k <= hi / 64; ++k) {
        const int c0 = std::max(c_lo, 64 * k), c1 = std::min(c_hi, 64 * k + 64);
        if (c1 <= c0) break;  // not reached: c_hi > hi
        const uint64_t word = takeBits(row + c0, c1 - c0) << (c0 - 64 * k);
        if (word == 0 && sp.k0 > sp.k1) continue;  // before the row's first pixel
        if (sp.k0 > sp.k1) sp.k0 = k;
        sp.k1 = k;
        m.bits.push_back(word);
        m.count += popcount64(word);
      }
      while (sp.k0 <= sp.k1 && m.bits.back() == 0) {  // words after the row's last pixel
        m.bits.pop_back();
        --sp.k1;
      }
      if (sp.k0 <= sp.k1) {
        m.k_min = std::min(m.k_min, sp.k0);
        m.k_max = std::max(m.k_max, sp.k1);
      }
    }
    if (sp.k0 > sp.k1 && m.rows.empty()) continue;  // leading empty rows
    if (m.rows.empty()) m.y0 = y;
    m.rows.push_back(sp);
  }
  while (!m.rows.empty() && m.rows.back().k0 > m.rows.back().k1) m.rows.pop_back();
  m.y1 = m.y0 + int(m.rows.size()) - 1;
}

double LaneFrameScorer::iou(const BitMask& a, const BitMask& b) {
  long both = 0;
  const int y_from = std::max(a.y0, b.y0), y_to = std::min(a.y1, b.y1);
  // Masks whose boxes do not meet share no pixel.
  if (y_from <= y_to && a.k_min <= b.k_max && b.k_min <= a.k_max) {
    for (int y = y_from; y <= y_to; ++y) {
      const MaskRow& sa = a.rows[size_t(y - a.y0)];
      const MaskRow& sb = b.rows[size_t(y - b.y0)];
      const int lo = std::max(sa.k0, sb.k0), hi = std::min(sa.k1, sb.k1);
      for (int k = lo; k <= hi; ++k)
        both += popcount64(a.bits[sa.offset + size_t(k - sa.k0)] &
                           b.bits[sb.offset + size_t(k - sb.k0)]);
    }
  }
  // |a or b| = |a| + |b| - |a and b|: the same integers as countNonZero() of the full masks.
  const long either = a.count + b.count - both;
  return either > 0 ? double(both) / double(either) : 0.0;
}

}  // namespace ades::ground_truth
