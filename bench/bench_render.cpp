// Renders of straight_day (sky, ground, asphalt, markings) and of the full scene (20 signs,
// scenery, shadows, 30 vehicles), colour and ID passes.
#include <benchmark/benchmark.h>

#include "bench_scene.hpp"

namespace {

void BM_RenderFullScene(benchmark::State& state) {
  auto& scene = ades::bench::fullScene();
  cv::Mat frame;
  for (auto _ : state) {
    scene.world->renderColour(frame);
    benchmark::DoNotOptimize(frame.data);
  }
  state.counters["vehicles"] = double(scene.world->vehicles().size());
  state.counters["signs"] = double(scene.world->signs().size());
}

void BM_RenderIdsFullScene(benchmark::State& state) {
  auto& scene = ades::bench::fullScene();
  cv::Mat ids;
  for (auto _ : state) {
    scene.world->renderIds(ids);
    benchmark::DoNotOptimize(ids.data);
  }
}

// Both in one pass, as the run loop draws them.
void BM_RenderWithIdsFullScene(benchmark::State& state) {
  auto& scene = ades::bench::fullScene();
  cv::Mat frame, ids;
  for (auto _ : state) {
    scene.world->renderColourAndIds(frame, ids);
    benchmark::DoNotOptimize(ids.data);
  }
}

}  // namespace

BENCHMARK(BM_RenderFullScene)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_RenderIdsFullScene)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_RenderWithIdsFullScene)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
