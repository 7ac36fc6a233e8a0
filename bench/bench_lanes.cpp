// Lane detectors on rendered straight_day frames. Run single-threaded detectors; compare the
// two in one run (the machines are noisy).
#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>

#include "ades/pipeline/lane_detection.hpp"
#include "bench_scene.hpp"

namespace {

void runDetector(benchmark::State& state, ades::pipeline::LaneDetector& det) {
  cv::setNumThreads(1);
  const auto& frames = ades::bench::plainScene().frames;
  size_t i = 0, lanes = 0;
  for (auto _ : state) {
    auto r = det.detect(frames[i++ % frames.size()]);
    lanes += r.lanes.size();
    benchmark::DoNotOptimize(r);
  }
  state.counters["lanes_per_frame"] = double(lanes) / double(state.iterations());
}

void BM_LanesMht(benchmark::State& state) {
  auto det = ades::pipeline::makeMhtDetector();
  runDetector(state, *det);
}
void BM_LanesClassical(benchmark::State& state) {
  auto det = ades::pipeline::makeClassicalDetector();
  runDetector(state, *det);
}
void BM_RemapColors(benchmark::State& state) {
  cv::setNumThreads(1);
  const auto& frames = ades::bench::plainScene().frames;
  cv::Mat bin;
  size_t i = 0;
  for (auto _ : state) {
    ades::pipeline::remapColors(frames[i++ % frames.size()], bin);
    benchmark::DoNotOptimize(bin.data);
  }
}

}  // namespace

BENCHMARK(BM_LanesMht)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_LanesClassical)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_RemapColors)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
