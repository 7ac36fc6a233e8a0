// The peer sign detector (HoughCircles + approxPolyDP on the Eq. 4.1 mask) on rendered
// straight_day frames, single-threaded, with and without the 4.1.4-4.1.6 extraction; compare
// with BM_SignDetectionGa in the same run (the machines are noisy).
#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>

#include "ades/pipeline/sign_peers.hpp"
#include "bench_scene.hpp"

namespace {

void runPeer(benchmark::State& state, const ades::pipeline::PeerSignParams& p) {
  cv::setNumThreads(1);
  const auto& frames = ades::bench::plainScene().frames;
  auto det = ades::pipeline::makePeerSignDetector(p);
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

void BM_SignDetectionPeer(benchmark::State& state) {
  runPeer(state, {});
}

void BM_SignDetectionPeerNoExtract(benchmark::State& state) {
  ades::pipeline::PeerSignParams p;
  p.extract = false;
  runPeer(state, p);
}

}  // namespace

BENCHMARK(BM_SignDetectionPeer)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_SignDetectionPeerNoExtract)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
