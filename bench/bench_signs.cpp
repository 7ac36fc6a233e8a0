// Sign detectors on rendered straight_day frames, single-threaded: the thesis' GA (Chapter 4:
// binarization, GA, radial symmetry, tracking and the 4.1.4-4.1.6 extraction) and the peer
// (HoughCircles + approxPolyDP on the same Eq. 4.1 mask), each also without the extraction,
// as the thesis' tables time it. Compare them in one run (the machines are noisy).
#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>

#include "ades/pipeline/sign_detection.hpp"
#include "ades/pipeline/sign_peers.hpp"
#include "bench_scene.hpp"

namespace {

void runDetector(benchmark::State& state, ades::pipeline::SignDetector& det) {
  cv::setNumThreads(1);
  const auto& frames = ades::bench::plainScene().frames;
  size_t i = 0, signs = 0, crops = 0;
  for (auto _ : state) {
    auto r = det.detect(frames[i++ % frames.size()]);
    signs += r.signs.size();
    for (const auto& s : r.signs) crops += !s.crop.empty();
    benchmark::DoNotOptimize(r);
  }
  state.counters["signs_per_frame"] = double(signs) / double(state.iterations());
  state.counters["crops_per_frame"] = double(crops) / double(state.iterations());
}

void BM_SignDetectionGa(benchmark::State& state) {
  auto det = ades::pipeline::makeGaSignDetector({}, 42);
  runDetector(state, *det);
}

void BM_SignDetectionGaNoExtract(benchmark::State& state) {
  ades::pipeline::SignDetectorParams p;
  p.extract = false;
  auto det = ades::pipeline::makeGaSignDetector(p, 42);
  runDetector(state, *det);
}

void BM_SignDetectionPeer(benchmark::State& state) {
  auto det = ades::pipeline::makePeerSignDetector();
  runDetector(state, *det);
}

void BM_SignDetectionPeerNoExtract(benchmark::State& state) {
  ades::pipeline::PeerSignParams p;
  p.extract = false;
  auto det = ades::pipeline::makePeerSignDetector(p);
  runDetector(state, *det);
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
BENCHMARK(BM_SignDetectionPeer)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_SignDetectionPeerNoExtract)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
