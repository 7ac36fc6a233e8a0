// The three neural networks of Section 5.1.4 (delta rule, backpropagation, Levenberg-Marquardt).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "ades/pipeline/sign_classifier.hpp"

namespace ades::pipeline::detail {
// Defined in pipeline/src/sign_nn.cpp; declared here so the tests need no private header.
std::unique_ptr<SignClassifier> makeNeuralNetwork(const ClassifierParams& p);
}  // namespace ades::pipeline::detail

namespace ades::pipeline {
namespace {

struct Data {
  cv::Mat x;  ///< samples x dims, CV_32F
  std::vector<int> labels;
};

/// Class c lights inputs 4c..4c+3 of 16; every input gets uniform noise in ±0.3, so the
/// classes stay linearly separable.
Data patterns(int per_class, std::uint64_t seed, int classes = 4) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> noise(-0.3f, 0.3f);
  const int dims = 4 * classes;
  Data d;
  d.x.create(per_class * classes, dims, CV_32F);
  for (int i = 0; i < d.x.rows; ++i) {
    const int c = i % classes;
    for (int j = 0; j < dims; ++j) d.x.at<float>(i, j) = (j / 4 == c ? 1.0f : 0.0f) + noise(rng);
    d.labels.push_back(c);
  }
  return d;
}

/// XOR of two inputs with small noise: no single layer separates it.
Data xorData(int per_corner, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> noise(-0.1f, 0.1f);
  Data d;
  d.x.create(4 * per_corner, 2, CV_32F);
  for (int i = 0; i < d.x.rows; ++i) {
    const int a = i % 2, b = (i / 2) % 2;
    d.x.at<float>(i, 0) = static_cast<float>(a) + noise(rng);
    d.x.at<float>(i, 1) = static_cast<float>(b) + noise(rng);
    d.labels.push_back(a ^ b);
  }
  return d;
}

ClassifierParams params(ClassifierKind kind, int epochs) {
  ClassifierParams p;
  p.kind = kind;
  p.nn.epochs = epochs;
  p.nn.hidden = 8;
  p.nn.learning_rate = kind == ClassifierKind::kBackprop ? 0.5 : 1.0;
  return p;
}

int argmax(const std::vector<float>& v) {
  int best = 0;
  for (int i = 1; i < static_cast<int>(v.size()); ++i)
    if (v[i] > v[best]) best = i;
  return best;
}

/// Share of rows of d that c classifies wrong.
double errorRate(const SignClassifier& c, const Data& d) {
  std::vector<float> s;
  int wrong = 0;
  for (int i = 0; i < d.x.rows; ++i) {
    c.scores(d.x.ptr<float>(i), d.x.cols, s);
    if (argmax(s) != d.labels[i]) ++wrong;
  }
  return static_cast<double>(wrong) / d.x.rows;
}

std::string serialize(const SignClassifier& c) {
  cv::FileStorage fs(".yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  fs << "classifier"
     << "{";
  c.write(fs);
  fs << "}";
  return fs.releaseAndGetString();
}

void deserialize(const std::string& text, SignClassifier& c) {
  cv::FileStorage fs(text, cv::FileStorage::READ | cv::FileStorage::MEMORY);
  c.read(fs["classifier"]);
}

class SignNnKinds : public ::testing::TestWithParam<ClassifierKind> {};

TEST_P(SignNnKinds, LearnsSeparablePatternsAndGeneralizes) {
  const Data train = patterns(20, 1), test = patterns(25, 2);
  auto c = detail::makeNeuralNetwork(params(GetParam(), 200));
  const TrainingReport r = c->train(train.x, train.labels, 4);
  EXPECT_EQ(c->kind(), GetParam());
  EXPECT_EQ(c->inputs(), 16);
  EXPECT_EQ(c->classes(), 4);
  EXPECT_EQ(r.samples, 80);
  EXPECT_GT(r.epochs, 0);
  EXPECT_GE(r.seconds, 0.0);
  EXPECT_EQ(r.train_misclassified, 0.0);
  EXPECT_LT(r.train_error, 0.05);
  EXPECT_EQ(errorRate(*c, test), 0.0);
  std::vector<float> s;
  c->scores(test.x.ptr<float>(0), 16, s);
  ASSERT_EQ(s.size(), 4u);
  for (const float v : s) {
    EXPECT_GE(v, 0.0f);
    EXPECT_LE(v, 1.0f);
  }
}

TEST_P(SignNnKinds, TrainErrorDecreasesWithMoreEpochs) {
  const Data d = patterns(10, 3);
  const bool lm = GetParam() == ClassifierKind::kLevenbergMarquardt;
  auto few = detail::makeNeuralNetwork(params(GetParam(), lm ? 1 : 3));
  auto many = detail::makeNeuralNetwork(params(GetParam(), lm ? 10 : 100));
  const double e_few = few->train(d.x, d.labels, 4).train_error;
  const double e_many = many->train(d.x, d.labels, 4).train_error;
  EXPECT_LT(e_many, e_few);
}

TEST_P(SignNnKinds, SameSeedSameModelOtherSeedOtherWeights) {
  const Data d = patterns(10, 4);
  ClassifierParams p = params(GetParam(), 30);
  auto a = detail::makeNeuralNetwork(p);
  auto b = detail::makeNeuralNetwork(p);
  const TrainingReport ra = a->train(d.x, d.labels, 4);
  const TrainingReport rb = b->train(d.x, d.labels, 4);
  EXPECT_EQ(ra.train_error, rb.train_error);
  EXPECT_EQ(serialize(*a), serialize(*b));
  std::vector<float> sa, sb;
  for (int i = 0; i < d.x.rows; ++i) {
    a->scores(d.x.ptr<float>(i), d.x.cols, sa);
    b->scores(d.x.ptr<float>(i), d.x.cols, sb);
    EXPECT_EQ(sa, sb);
  }
  p.seed = 2;
  auto c = detail::makeNeuralNetwork(p);
  c->train(d.x, d.labels, 4);
  EXPECT_NE(serialize(*a), serialize(*c));
}

TEST_P(SignNnKinds, WriteReadRoundTripGivesIdenticalScores) {
  const Data d = patterns(10, 5), test = patterns(5, 6);
  const ClassifierParams p = params(GetParam(), 30);
  auto a = detail::makeNeuralNetwork(p);
  a->train(d.x, d.labels, 4);
  const std::string text = serialize(*a);
  auto b = detail::makeNeuralNetwork(p);
  deserialize(text, *b);
  EXPECT_EQ(b->inputs(), 16);
  EXPECT_EQ(b->classes(), 4);
  EXPECT_EQ(serialize(*b), text);
  std::vector<float> sa, sb;
  for (int i = 0; i < test.x.rows; ++i) {
    a->scores(test.x.ptr<float>(i), test.x.cols, sa);
    b->scores(test.x.ptr<float>(i), test.x.cols, sb);
    EXPECT_EQ(sa, sb);
  }
}

TEST_P(SignNnKinds, RejectsBadTrainingInput) {
  const Data d = patterns(3, 7);
  auto c = detail::makeNeuralNetwork(params(GetParam(), 2));
  std::vector<int> labels = d.labels;
  labels.back() = 4;
  EXPECT_THROW(c->train(d.x, labels, 4), cv::Exception);
  labels.back() = -1;
  EXPECT_THROW(c->train(d.x, labels, 4), cv::Exception);
  labels.pop_back();
  EXPECT_THROW(c->train(d.x, labels, 4), cv::Exception);
  EXPECT_THROW(c->train(cv::Mat(), {}, 4), cv::Exception);
  cv::Mat x64;
  d.x.convertTo(x64, CV_64F);
  EXPECT_THROW(c->train(x64, d.labels, 4), cv::Exception);
  c->train(d.x, d.labels, 4);
  std::vector<float> s;
  EXPECT_THROW(c->scores(d.x.ptr<float>(0), 15, s), cv::Exception);
}

INSTANTIATE_TEST_SUITE_P(SignNn, SignNnKinds,
                         ::testing::Values(ClassifierKind::kDeltaRule, ClassifierKind::kBackprop,
                                           ClassifierKind::kLevenbergMarquardt),
                         [](const ::testing::TestParamInfo<ClassifierKind>& info) {
                           return std::string(toString(info.param));
                         });

TEST(SignNn, BackpropLearnsXorTheSingleLayerCannot) {
  const Data d = xorData(10, 8);
  ClassifierParams p = params(ClassifierKind::kDeltaRule, 500);
  const TrainingReport single = detail::makeNeuralNetwork(p)->train(d.x, d.labels, 2);
  EXPECT_GE(single.train_misclassified, 0.25);
  p.kind = ClassifierKind::kLevenbergMarquardt;
  const TrainingReport lm = detail::makeNeuralNetwork(p)->train(d.x, d.labels, 2);
  EXPECT_GE(lm.train_misclassified, 0.25);
  p = params(ClassifierKind::kBackprop, 2000);
  const TrainingReport two = detail::makeNeuralNetwork(p)->train(d.x, d.labels, 2);
  EXPECT_EQ(two.train_misclassified, 0.0);
  EXPECT_LT(two.train_error, 0.05);
}

TEST(SignNn, BackpropMomentumTrainsToo) {
  const Data d = patterns(10, 9);
  ClassifierParams p = params(ClassifierKind::kBackprop, 200);
  p.nn.momentum = 0.5;
  auto c = detail::makeNeuralNetwork(p);
  const TrainingReport r = c->train(d.x, d.labels, 4);
  EXPECT_EQ(r.train_misclassified, 0.0);
  p.nn.momentum = 0.0;
  EXPECT_NE(detail::makeNeuralNetwork(p)->train(d.x, d.labels, 4).train_error, r.train_error);
}

// Tables 5.1 and 5.2: the sigmoid's α changes what the delta rule reaches.
TEST(SignNn, SigmoidAlphaChangesTheOutcome) {
  const Data d = patterns(10, 10);
  ClassifierParams p = params(ClassifierKind::kDeltaRule, 100);
  const double e1 = detail::makeNeuralNetwork(p)->train(d.x, d.labels, 4).train_error;
  p.nn.sigmoid_alpha = 8.0;
  const double e8 = detail::makeNeuralNetwork(p)->train(d.x, d.labels, 4).train_error;
  EXPECT_GT(std::abs(e1 - e8), 1e-4 * std::max(e1, e8));
}

/// A classifier node written by hand, leaving out the field named skip; w1_rows wrong sizes w1.
std::string handWritten(const std::string& skip, int w1_rows = 3) {
  cv::FileStorage fs(".yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  fs << "classifier"
     << "{";
  if (skip != "kind")
    fs << "kind"
       << "delta_rule";
  if (skip != "inputs") fs << "inputs" << 2;
  if (skip != "classes") fs << "classes" << 3;
  if (skip != "hidden") fs << "hidden" << 0;
  if (skip != "sigmoid_alpha") fs << "sigmoid_alpha" << 1.0;
  if (skip != "w1") fs << "w1" << cv::Mat(w1_rows, 2, CV_64F, cv::Scalar(0.5));
  if (skip != "b1") fs << "b1" << cv::Mat(3, 1, CV_32F, cv::Scalar(0.25));
  fs << "}";
  return fs.releaseAndGetString();
}

TEST(SignNn, ReadNamesTheMissingOrMalformedField) {
  auto c = detail::makeNeuralNetwork(params(ClassifierKind::kDeltaRule, 1));
  deserialize(handWritten(""), *c);  // complete: reads, CV_64F weights too
  EXPECT_EQ(c->inputs(), 2);
  EXPECT_EQ(c->classes(), 3);
  const float x[2] = {0.0f, 0.0f};
  std::vector<float> s;
  c->scores(x, 2, s);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_FLOAT_EQ(s[0], 1.0f / (1.0f + std::exp(-0.25f)));

  for (const std::string field :
       {"kind", "inputs", "classes", "hidden", "sigmoid_alpha", "w1", "b1"}) {
    auto fresh = detail::makeNeuralNetwork(params(ClassifierKind::kDeltaRule, 1));
    try {
      deserialize(handWritten(field), *fresh);
      ADD_FAILURE() << "no throw without " << field;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("'" + field + "'"), std::string::npos) << e.what();
    }
    EXPECT_EQ(fresh->inputs(), 0);  // a failed read changes nothing
  }
  try {
    deserialize(handWritten("", 4), *c);
    ADD_FAILURE() << "no throw with a 4 x 2 w1";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'w1'"), std::string::npos) << e.what();
  }
  // A delta-rule node is not a backprop network: no hidden layer, no w2.
  auto bp = detail::makeNeuralNetwork(params(ClassifierKind::kBackprop, 1));
  EXPECT_THROW(deserialize(handWritten(""), *bp), std::runtime_error);
}

TEST(SignNn, ReadOfBackpropNeedsTheOutputLayer) {
  const Data d = xorData(2, 11);
  auto a = detail::makeNeuralNetwork(params(ClassifierKind::kBackprop, 2));
  a->train(d.x, d.labels, 2);
  std::string text = serialize(*a);
  const auto at = text.find("w2:");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 3, "xx:");
  auto b = detail::makeNeuralNetwork(params(ClassifierKind::kBackprop, 2));
  try {
    deserialize(text, *b);
    ADD_FAILURE() << "no throw without w2";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'w2'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ades::pipeline
