// The thesis' GA sign detector (Chapter 4) on rendered straight_day frames, single-threaded:
// the whole stage (binarization, GA, radial symmetry, tracking, and 4.1.4-4.1.6 extraction),
// and the same without the extraction, as the thesis' tables time it.
#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>

#include "ades/pipeline/sign_detection.hpp"
#include "bench_scene.hpp"

namespace {

void runDetector(benchmark::State& state, const ades::pipeline::SignDetectorParams& p) {
  cv::setNumThreads(1);
  const auto& frames = ades::bench::plainScene().frames;
  auto det = ades::pipeline::makeGaSignDetector(p, 42);
  size_t i = 0, signs = 0, crops = 0;
  for (auto _ : state) {
    auto r = det->detect(frames[i++ % frames.size()]);
    signs += r.signs.size();
    for (const auto& s : r.signs) crops += !s.crop.empty();
    benchmark::DoNotOptimize(r);
  }
  state.counters["signs_per_frame"] = double(signs) / double(state.iterations());
  state.counters["crops_per_frame"] = double(crops) / double(state.iterations());
}

void BM_SignDetectionGa(benchmark::State& state) {
  runDetector(state, {});
}

void BM_SignDetectionGaNoExtract(benchmark::State& state) {
  ades::pipeline::SignDetectorParams p;
  p.extract = false;
  runDetector(state, p);
}

}  // namespace

BENCHMARK(BM_SignDetectionGa)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_SignDetectionGaNoExtract)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
