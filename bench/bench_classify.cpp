// Sign features (thesis 5.1.1-5.1.3, HOG peer) and features + delta-rule scores per sign, on
// drawn 64x64 interiors (black pictogram on white, as extraction gives), one core. Speed
// targets per sign: grid + NN <= 0.05 ms, U-SURF + NN <= 1 ms (figures in docs/results.md).
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "ades/harness/sign_training.hpp"
#include "ades/pipeline/sign_classifier.hpp"
#include "ades/pipeline/sign_features.hpp"

namespace {

using ades::pipeline::SignFeatureKind;

/// A blank interior: all white (0 black, 255 white, as extractSign gives).
cv::Mat blank() {
  return cv::Mat(64, 64, CV_8UC1, cv::Scalar(255));
}

cv::Mat speedLimit(const char* text, int dx, int dy) {
  cv::Mat img = blank();
  cv::putText(img, text, cv::Point(13 + dx, 41 + dy), cv::FONT_HERSHEY_SIMPLEX, 0.85, cv::Scalar(0),
              3);
  return img;
}

cv::Mat arrow(bool left, int dx, int dy) {
  cv::Mat img = blank();
  const int s = left ? -1 : 1;
  const std::vector<cv::Point> head = {
      {32 + dx + s * 16, 32 + dy}, {32 + dx + s * 2, 20 + dy}, {32 + dx + s * 2, 44 + dy}};
  cv::fillConvexPoly(img, head, cv::Scalar(0));
  cv::rectangle(img, cv::Rect(left ? 34 + dx : 14 + dx, 28 + dy, 16, 8), cv::Scalar(0), cv::FILLED);
  return img;
}

cv::Mat pedestrian(int dx, int dy) {
  cv::Mat img = blank();
  cv::circle(img, cv::Point(32 + dx, 16 + dy), 4, cv::Scalar(0), cv::FILLED);
  cv::line(img, cv::Point(32 + dx, 21 + dy), cv::Point(31 + dx, 36 + dy), cv::Scalar(0), 4);
  cv::line(img, cv::Point(31 + dx, 36 + dy), cv::Point(24 + dx, 48 + dy), cv::Scalar(0), 3);
  cv::line(img, cv::Point(31 + dx, 36 + dy), cv::Point(39 + dx, 47 + dy), cv::Scalar(0), 3);
  cv::line(img, cv::Point(32 + dx, 24 + dy), cv::Point(24 + dx, 32 + dy), cv::Scalar(0), 3);
  cv::line(img, cv::Point(32 + dx, 24 + dy), cv::Point(40 + dx, 31 + dy), cv::Scalar(0), 3);
  return img;
}

/// Eight interiors of different figures, some off-centre (as detection leaves them).
const std::vector<cv::Mat>& crops() {
  static const std::vector<cv::Mat> c = {speedLimit("50", 0, 0),  speedLimit("30", 3, -2),
                                         speedLimit("70", -2, 3), speedLimit("90", 1, 1),
                                         arrow(true, 0, 0),       arrow(false, 2, -3),
                                         pedestrian(0, 0),        pedestrian(-3, 2)};
  return c;
}

void runFeatures(benchmark::State& state, SignFeatureKind kind) {
  cv::setNumThreads(1);
  ades::pipeline::SignFeatureParams p;
  p.kind = kind;
  const auto& c = crops();
  size_t i = 0;
  double nonzero = 0;
  for (auto _ : state) {
    auto f = ades::pipeline::extractSignFeatures(c[i++ % c.size()], p);
    for (float v : f) nonzero += v != 0.0f;
    benchmark::DoNotOptimize(f);
  }
  state.counters["nonzero"] = nonzero / double(state.iterations());
}

void BM_SignFeaturesGrid(benchmark::State& state) {
  runFeatures(state, SignFeatureKind::kGrid);
}
void BM_SignFeaturesPolar(benchmark::State& state) {
  runFeatures(state, SignFeatureKind::kPolar);
}
void BM_SignFeaturesSurf(benchmark::State& state) {
  runFeatures(state, SignFeatureKind::kSurf);
}
void BM_SignFeaturesHog(benchmark::State& state) {
  runFeatures(state, SignFeatureKind::kHog);
}

/// Features + scores() of a delta-rule network (16 classes) trained for 20 epochs on random
/// features: the timing does not depend on what the weights learned.
void runClassify(benchmark::State& state, SignFeatureKind kind) {
  cv::setNumThreads(1);
  ades::pipeline::SignFeatureParams fp;
  fp.kind = kind;
  const int n = ades::pipeline::featureLength(fp), classes = 16, samples = 160;
  cv::Mat x(samples, n, CV_32F);
  cv::RNG rng(7);
  rng.fill(x, cv::RNG::UNIFORM, 0.0f, 1.0f);
  std::vector<int> labels(samples);
  for (int k = 0; k < samples; ++k) labels[k] = k % classes;
  ades::pipeline::ClassifierParams cp;
  cp.kind = ades::pipeline::ClassifierKind::kDeltaRule;
  cp.nn.epochs = 20;
  auto net = ades::pipeline::makeSignClassifier(cp);
  net->train(x, labels, classes);

  const auto& c = crops();
  size_t i = 0;
  std::vector<float> scores;
  for (auto _ : state) {
    const auto f = ades::pipeline::extractSignFeatures(c[i++ % c.size()], fp);
    net->scores(f.data(), static_cast<int>(f.size()), scores);
    benchmark::DoNotOptimize(scores.data());
  }
}

void BM_SignClassifyGridDeltaRule(benchmark::State& state) {
  runClassify(state, SignFeatureKind::kGrid);
}
void BM_SignClassifySurfDeltaRule(benchmark::State& state) {
  runClassify(state, SignFeatureKind::kSurf);
}

/// The shipped path: models/default.model (grid + backprop) classifying one crop, features
/// included.
void BM_SignClassifyDefaultModel(benchmark::State& state) {
  cv::setNumThreads(1);
  const auto model = ades::harness::loadSignModel(std::string(ADES_MODEL_DIR) + "/default.model");
  const auto& c = crops();
  size_t i = 0;
  for (auto _ : state) {
    const auto r = model.classify(c[i++ % c.size()], ades::pipeline::SignShape::kCircle);
    benchmark::DoNotOptimize(r.score);
  }
}

}  // namespace

BENCHMARK(BM_SignFeaturesGrid)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SignFeaturesPolar)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SignFeaturesSurf)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SignFeaturesHog)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SignClassifyGridDeltaRule)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SignClassifySurfDeltaRule)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SignClassifyDefaultModel)->Unit(benchmark::kMicrosecond);
