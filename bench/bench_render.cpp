// One full render of a straight_day frame (sky, ground, asphalt, markings, read-back).
#include <benchmark/benchmark.h>

#include "bench_scene.hpp"

namespace {

void BM_Render(benchmark::State& state) {
  auto& scene = ades::bench::benchScene();
  cv::Mat frame;
  size_t i = 0;
  for (auto _ : state) {
    scene.renderer->render(scene.cameras[i++ % scene.cameras.size()], scene.scenario.lighting,
                           frame);
    benchmark::DoNotOptimize(frame.data);
  }
}

}  // namespace

BENCHMARK(BM_Render)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);
