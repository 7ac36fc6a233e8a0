// Lane tracking on rendered straight_day frames: MHT detection + HMM tracker per frame, and the
// tracker update alone on the detections of those frames. Single-threaded.
#include <vector>

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>

#include "ades/pipeline/lane_detection.hpp"
#include "ades/pipeline/lane_tracking.hpp"
#include "bench_scene.hpp"

namespace {

using ades::pipeline::LaneTracker;
using ades::pipeline::PolarLine;

/// The MHT detections of the plain scene's frames, computed once.
const std::vector<std::vector<PolarLine>>& plainDetections() {
  static const std::vector<std::vector<PolarLine>> dets = [] {
    cv::setNumThreads(1);
    auto det = ades::pipeline::makeMhtDetector();
    std::vector<std::vector<PolarLine>> d;
    for (const auto& f : ades::bench::plainScene().frames) d.push_back(det->detect(f).lanes);
    return d;
  }();
  return dets;
}

void runMhtHmm(benchmark::State& state, const ades::pipeline::MhtParams& p, bool curves) {
  cv::setNumThreads(1);
  const auto& frames = ades::bench::plainScene().frames;
  auto det = ades::pipeline::makeMhtDetector(p);
  auto tracker = ades::pipeline::makeHmmTracker();
  size_t i = 0, tracks = 0;
  const cv::Size size = frames.front().size();
  for (auto _ : state) {
    auto r = det->detect(frames[i++ % frames.size()]);
    auto t = tracker->update(r.lanes);
    tracks += t.size();
    benchmark::DoNotOptimize(t);
    if (curves) {
      // The output `ades run` scores as lanes.tracked: reported tracks with their curves.
      auto poly = ades::pipeline::trackedLanePolylines(ades::pipeline::reportedTracks(t), r, size);
      benchmark::DoNotOptimize(poly);
    }
  }
  state.counters["tracks_per_frame"] = double(tracks) / double(state.iterations());
}

/// The thesis' MHT (Table 3.2 remap, lines) and HMM: the speed target, <= 0.3 ms per frame.
void BM_LanesMhtHmm(benchmark::State& state) {
  runMhtHmm(state, {}, false);
}
/// robustMhtParams() + HMM + curve output: what `ades run` ships as lanes.tracked.
void BM_LanesMhtRobustHmm(benchmark::State& state) {
  runMhtHmm(state, ades::pipeline::robustMhtParams(), true);
}

void runTracker(benchmark::State& state, LaneTracker& tracker) {
  const auto& dets = plainDetections();
  size_t i = 0, tracks = 0;
  for (auto _ : state) {
    auto t = tracker.update(dets[i++ % dets.size()]);
    tracks += t.size();
    benchmark::DoNotOptimize(t);
  }
  state.counters["tracks_per_frame"] = double(tracks) / double(state.iterations());
}

void BM_LaneTrackerHmmUpdate(benchmark::State& state) {
  auto t = ades::pipeline::makeHmmTracker();
  runTracker(state, *t);
}
void BM_LaneTrackerKalmanUpdate(benchmark::State& state) {
  auto t = ades::pipeline::makeKalmanTracker();
  runTracker(state, *t);
}

}  // namespace

BENCHMARK(BM_LanesMhtHmm)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_LanesMhtRobustHmm)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_LaneTrackerHmmUpdate)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_LaneTrackerKalmanUpdate)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
