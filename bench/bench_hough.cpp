// The MHT partition Hough alone (pipeline/src/hough_accumulator.hpp, private to the pipeline
// library) on the binary ROIs of the rendered straight_day frames: the full accumulator then
// its scan (vote() + bestLine(), as the classical detector votes) against voteBest(), which the
// MHT uses. Same partitions and minimum as MhtDetector::detect(); single-threaded.
#include <algorithm>
#include <cmath>
#include <vector>

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>

#include "ades/pipeline/lane_detection.hpp"
#include "bench_scene.hpp"
#include "hough_accumulator.hpp"

namespace {

using ades::pipeline::HoughAccumulator;
using ades::pipeline::HoughPeak;

/// Per plain-scene frame, the partitions MhtDetector::detect() votes (enough pixels).
const std::vector<std::vector<cv::Mat>>& votedPartitions() {
  static const std::vector<std::vector<cv::Mat>> parts = [] {
    const ades::pipeline::MhtParams p;
    std::vector<std::vector<cv::Mat>> out;
    for (const cv::Mat& f : ades::bench::plainScene().frames) {
      out.emplace_back();
      cv::Mat bin;
      ades::pipeline::remapColors(f.rowRange(f.rows - p.roi_rows, f.rows), bin, p.remap);
      int top = 0;
      for (int b = 0; b < 3; ++b) {
        const int h = p.partition_heights[b];
        const int min_votes = static_cast<int>(std::ceil(p.min_partition_votes * h));
        for (int x0 = 0; x0 < bin.cols; x0 += p.partition_widths[b]) {
          const int w = std::min(p.partition_widths[b], bin.cols - x0);
          const cv::Mat part = bin(cv::Rect(x0, top, w, h));
          if (cv::countNonZero(part) >= std::max(min_votes, 1)) out.back().push_back(part.clone());
        }
        top += h;
      }
    }
    return out;
  }();
  return parts;
}

template <class Vote>
void runPartitions(benchmark::State& state, Vote vote) {
  const auto& frames = votedPartitions();
  HoughAccumulator hough;
  hough.setResolution(1.0, 1.0);
  size_t i = 0;
  long votes = 0;
  for (auto _ : state) {  // one frame's partitions
    for (const cv::Mat& part : frames[i++ % frames.size()]) {
      hough.collectPoints(part);
      const HoughPeak pk = vote(hough, part.size());
      votes += pk.votes;
      benchmark::DoNotOptimize(pk);
    }
  }
  benchmark::DoNotOptimize(votes);
}

void BM_HoughVoteThenBestLine(benchmark::State& state) {
  runPartitions(state, [](HoughAccumulator& h, cv::Size s) {
    h.vote(s);
    return h.bestLine();
  });
}
void BM_HoughVoteBest(benchmark::State& state) {
  runPartitions(state, [](HoughAccumulator& h, cv::Size s) { return h.voteBest(s); });
}

}  // namespace

BENCHMARK(BM_HoughVoteThenBestLine)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_HoughVoteBest)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
