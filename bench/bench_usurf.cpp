// U-SURF on a 128x128 binarized sign crop (thesis 5.1.3: black pixels only), one core.
#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "ades/pipeline/usurf.hpp"

namespace {

void BM_UsurfCrop128(benchmark::State& state) {
  cv::setNumThreads(1);
  cv::Mat crop(128, 128, CV_8U, cv::Scalar(255));
  cv::circle(crop, cv::Point(64, 64), 50, cv::Scalar(0), 8);
  cv::line(crop, cv::Point(40, 90), cv::Point(88, 38), cv::Scalar(0), 10);
  cv::rectangle(crop, cv::Rect(50, 30, 12, 20), cv::Scalar(0), cv::FILLED);
  const cv::Mat black = (crop == 0);
  ades::pipeline::UsurfParams p;
  p.min_points = 10;
  size_t points = 0;
  for (auto _ : state) {
    auto pts = ades::pipeline::detectUsurf(crop, p, black);
    points += pts.size();
    benchmark::DoNotOptimize(pts);
  }
  state.counters["points"] = double(points) / double(state.iterations());
}
BENCHMARK(BM_UsurfCrop128)->Unit(benchmark::kMillisecond);

}  // namespace
