// Per-frame lane scoring as `ades run` does it: TuSimple and CULane scores and the lateral error
// of 9 lane methods against one frame's ground truth. The old path (a full-frame CULane mask
// per lane and method) and the per-frame scorer, on the same frame and checked to give the same
// values. Single-threaded.
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>

#include "ades/ground_truth/lane_metrics.hpp"
#include "ades/pipeline/frame.hpp"
#include "ades/sim/camera.hpp"

namespace {

namespace gtm = ades::ground_truth;
using gtm::LanePolyline;

constexpr int kMethods = 9;        ///< lane methods `ades run` scores
constexpr int kPredPerMethod = 3;  ///< predicted lanes per method

struct BenchFrame {
  cv::Size size{ades::pipeline::kFrameWidth, ades::pipeline::kFrameHeight};
  ades::sim::PinholeCamera camera;
  double ground_z = 0.0;  ///< m
  std::vector<int> h_samples;
  std::vector<ades::ground_truth::LaneBoundaryGt> gt;  ///< 4 boundaries, the middle two ego
  std::vector<std::vector<LanePolyline>> pred;         ///< [method][lane]
};

/// Image polyline of the ground curve y = y0 + c x^2 (m, z = 0) seen by the camera as the
/// ground truth makes it: world points every 0.5 m, projected, kept inside the lane ROI (the
/// bottom 116 rows) and the frame's columns. Dense far away: many vertices share a pixel there.
LanePolyline groundCurve(const BenchFrame& f, double y0, double c) {
  LanePolyline out;
  const double v_top = f.size.height - ades::pipeline::kLaneRoiRows;
  for (double x = 4.0; x <= 300.0; x += 0.5) {
    const auto uv = f.camera.project({x, y0 + c * x * x, 0.0});
    if (!uv || uv->y() < v_top || uv->y() > f.size.height - 1 || uv->x() < 0 ||
        uv->x() > f.size.width - 1)
      continue;
    out.push_back({uv->x(), uv->y()});
  }
  return out;
}

const BenchFrame& benchFrame() {
  static const BenchFrame frame = [] {
    BenchFrame f;
    f.camera.setPose({0, 0, 1.25}, 0.0, 3.0 * M_PI / 180.0);
    f.h_samples = gtm::tusimpleHSamples(f.size.height);
    const double ys[] = {5.25, 1.75, -1.75, -5.25};  // m, left positive
    for (int i = 0; i < 4; ++i) {
      ades::ground_truth::LaneBoundaryGt g;
      g.image_polyline = groundCurve(f, ys[i], 4e-4);
      g.bounds_ego = i == 1 || i == 2;
      f.gt.push_back(g);
    }
    // Predictions a few px off the ground truth: straight lines across the ROI (two vertices,
    // as lanesFromLines() gives the thesis' lines) for four methods, polylines with a vertex
    // every 8 rows (as the MHT's joined pieces) for the other five.
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> off(-4.0, 4.0);
    for (int m = 0; m < kMethods; ++m) {
      std::vector<LanePolyline> lanes;
      for (int j = 0; j < kPredPerMethod; ++j) {
        const LanePolyline& g = f.gt[size_t((j + m) % 4)].image_polyline;
        const double dx0 = off(rng), dx1 = off(rng);
        const double v0 = g.front().y, v1 = g.back().y;
        auto at = [&](double v) {
          const double t = (v0 - v) / (v0 - v1);
          return cv::Point2d(gtm::laneXAtRow(g, v) + dx0 + (dx1 - dx0) * t, v);
        };
        LanePolyline p;
        if (m < 4) {
          p = {at(v0), at(v1)};
        } else {
          for (double v = v0; v > v1; v -= 8.0) p.push_back(at(v));
          p.push_back(at(v1));
        }
        lanes.push_back(p);
      }
      f.pred.push_back(lanes);
    }
    return f;
  }();
  return frame;
}

/// scoreCulane() as first written: a full-frame mask per lane, drawn again for every method,
/// and full-frame bitwise_and/or per pair.
gtm::CulaneFrameScore fullFrameCulane(const std::vector<LanePolyline>& pred,
                                      const std::vector<LanePolyline>& gt, cv::Size frame) {
  const int w = gtm::culaneLaneWidthPx(frame.width);
  gtm::CulaneFrameScore s;
  s.iou.assign(gt.size(), std::vector<double>(pred.size(), 0.0));
  std::vector<cv::Mat> pm;
  for (const auto& d : pred) pm.push_back(gtm::culaneLaneMask(d, frame, w));
  for (size_t g = 0; g < gt.size(); ++g) {
    if (gt[g].size() < 2) continue;
    const cv::Mat gm = gtm::culaneLaneMask(gt[g], frame, w);
    for (size_t d = 0; d < pred.size(); ++d)
      if (pred[d].size() >= 2) s.iou[g][d] = gtm::maskIou(gm, pm[d]);
  }
  const auto assign = gtm::maxWeightAssignment(s.iou);
  for (size_t g = 0; g < gt.size(); ++g)
    if (assign[g] >= 0 && s.iou[g][size_t(assign[g])] > 0.5)
      s.matches.emplace_back(int(g), assign[g]);
  s.tp = int(s.matches.size());
  s.fp = int(pred.size()) - s.tp;
  s.fn = int(gt.size()) - s.tp;
  return s;
}

/// lateralErrorMetres() as first written: each vertex back-projected twice.
double firstLateralMetres(const LanePolyline& gt, const LanePolyline& pred, double distance_m,
                          const ades::sim::PinholeCamera& camera, double ground_z) {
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
    const double t = (distance_m - fa) / (fb - fa);
    const auto at = camera.project(*a + t * (*b - *a));
    if (!at) return NAN;
    const double v = at->y();
    const double u_pred = gtm::laneXAtRow(pred, v);
    if (!std::isfinite(u_pred)) return NAN;
    const auto p = ground({u_pred, v});
    if (!p) return NAN;
    return (*p - (*a + t * (*b - *a))).dot(right);
  }
  return NAN;
}

/// Every value one frame's scoring gives, in order: TuSimple (accuracy, fp, fn), CULane (the
/// IoUs, tp, fp, fn) and the lateral errors, per method.
using FrameValues = std::vector<double>;

void addScores(FrameValues& out, const gtm::TusimpleFrameScore& t, const gtm::CulaneFrameScore& c) {
  out.insert(out.end(), {t.accuracy, t.fp, t.fn, double(c.tp), double(c.fp), double(c.fn)});
  for (const auto& row : c.iou) out.insert(out.end(), row.begin(), row.end());
}

/// The run loop's lane scoring of one frame as first written.
void scoreFrameOld(const BenchFrame& f, FrameValues& out) {
  out.clear();
  const auto gt_lanes = gtm::lanesFromGroundTruth(f.gt);
  const auto gt_x = gtm::tusimpleLanes(gt_lanes, f.h_samples, f.size.width);
  for (const auto& pred : f.pred) {
    const auto pred_x = gtm::tusimpleLanes(pred, f.h_samples, f.size.width);
    const auto cu = fullFrameCulane(pred, gt_lanes, f.size);
    addScores(out, gtm::scoreTusimple(pred_x, gt_x, f.h_samples, f.size.width), cu);
    for (const auto& [gi, pi] : cu.matches) {
      if (!f.gt[size_t(gi)].bounds_ego) continue;
      for (double d : {10.0, 20.0})
        out.push_back(
            firstLateralMetres(gt_lanes[size_t(gi)], pred[size_t(pi)], d, f.camera, f.ground_z));
    }
  }
}

/// The same through a LaneFrameScorer kept from frame to frame, as the run loop holds it.
void scoreFrame(const BenchFrame& f, gtm::LaneFrameScorer& scorer, FrameValues& out) {
  out.clear();
  const auto gt_lanes = gtm::lanesFromGroundTruth(f.gt);
  scorer.setGroundTruth(gt_lanes);
  for (const auto& pred : f.pred) {
    const auto pred_x = gtm::tusimpleLanes(pred, f.h_samples, f.size.width);
    const auto cu = scorer.scoreCulane(pred);
    addScores(out, scorer.scoreTusimple(pred_x), cu);
    for (const auto& [gi, pi] : cu.matches) {
      if (!f.gt[size_t(gi)].bounds_ego) continue;
      for (double d : {10.0, 20.0})
        out.push_back(gtm::lateralErrorMetres(gt_lanes[size_t(gi)], pred[size_t(pi)], d, f.camera,
                                              f.ground_z));
    }
  }
}

// The old path allocates and frees a 147 KB mask per lane and method. With glibc's default
// malloc tuning that memory goes back to the kernel after each method (munmap, heap trimming)
// and every mask page-faults in again, which makes this benchmark about 20x slower than the
// same code inside `ades run` (2.4 ms per frame there). MALLOC_TRIM_THRESHOLD_=1000000000
// MALLOC_MMAP_THRESHOLD_=1000000000 in the environment gives the run's conditions.
void BM_LaneMetricsFrameOld(benchmark::State& state) {
  cv::setNumThreads(1);
  const BenchFrame& f = benchFrame();
  FrameValues out;
  for (auto _ : state) {
    scoreFrameOld(f, out);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_LaneMetricsFrameOld)->Unit(benchmark::kMicrosecond);

void BM_LaneMetricsFrame(benchmark::State& state) {
  cv::setNumThreads(1);
  const BenchFrame& f = benchFrame();
  gtm::LaneFrameScorer scorer(f.size, f.h_samples);
  FrameValues out, old;
  scoreFrameOld(f, old);
  scoreFrame(f, scorer, out);
  // Same bits or no figure (NaN lateral errors compare by their bits too).
  if (out.size() != old.size() ||
      std::memcmp(out.data(), old.data(), out.size() * sizeof(double)) != 0) {
    state.SkipWithError("the scorer's values differ from the old path's");
    return;
  }
  state.counters["values"] = double(out.size());
  for (auto _ : state) {
    scoreFrame(f, scorer, out);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_LaneMetricsFrame)->Unit(benchmark::kMicrosecond);

}  // namespace
