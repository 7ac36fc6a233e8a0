// SVM sign classifiers (thesis 5.1.5): one-vs-rest margins, kernels, serialization.
#include <chrono>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "ades/pipeline/sign_classifier.hpp"

namespace ades::pipeline::detail {
std::unique_ptr<SignClassifier> makeSvm(const ClassifierParams&);
}  // namespace ades::pipeline::detail

namespace ades::pipeline {
namespace {

struct Toy {
  cv::Mat x;
  std::vector<int> labels;
  int classes = 0;
};

ClassifierParams svmParams(ClassifierKind k) {
  ClassifierParams p;
  p.kind = k;
  return p;
}

/// Gaussian blobs in `dims` dimensions, one per class, centres far apart.
Toy blobs(int classes, int per_class, int dims, std::uint64_t seed) {
  cv::RNG rng(seed);
  Toy t;
  t.classes = classes;
  t.x.create(classes * per_class, dims, CV_32FC1);
  for (int c = 0; c < classes; ++c)
    for (int i = 0; i < per_class; ++i) {
      const int r = c * per_class + i;
      for (int d = 0; d < dims; ++d) {
        const float centre = d % classes == c ? 3.0f : 0.0f;
        t.x.at<float>(r, d) = centre + float(rng.gaussian(0.3));
      }
      t.labels.push_back(c);
    }
  return t;
}

/// Class 0 within radius 1 of the origin, class 1 on a ring of radius 2..3: no line splits them.
Toy ring(int per_class, std::uint64_t seed) {
  cv::RNG rng(seed);
  Toy t;
  t.classes = 2;
  t.x.create(2 * per_class, 2, CV_32FC1);
  for (int i = 0; i < 2 * per_class; ++i) {
    const int c = i % 2;
    const double a = rng.uniform(0.0, 2.0 * CV_PI);
    const double r = c == 0 ? rng.uniform(0.0, 1.0) : rng.uniform(2.0, 3.0);
    t.x.at<float>(i, 0) = float(r * std::cos(a));
    t.x.at<float>(i, 1) = float(r * std::sin(a));
    t.labels.push_back(c);
  }
  return t;
}

/// XOR: class 1 where the coordinates' signs differ.
Toy xorProblem(int n, std::uint64_t seed) {
  cv::RNG rng(seed);
  Toy t;
  t.classes = 2;
  t.x.create(n, 2, CV_32FC1);
  for (int i = 0; i < n; ++i) {
    const float a = float(rng.uniform(0.2, 1.0)) * (i % 2 ? 1.0f : -1.0f);
    const float b = float(rng.uniform(0.2, 1.0)) * ((i / 2) % 2 ? 1.0f : -1.0f);
    t.x.at<float>(i, 0) = a;
    t.x.at<float>(i, 1) = b;
    t.labels.push_back((a > 0) != (b > 0) ? 1 : 0);
  }
  return t;
}

int argmax(const std::vector<float>& s) {
  int best = 0;
  for (int k = 1; k < int(s.size()); ++k)
    if (s[size_t(k)] > s[size_t(best)]) best = k;
  return best;
}

double misclassified(const SignClassifier& clf, const Toy& t) {
  std::vector<float> s;
  int wrong = 0;
  for (int i = 0; i < t.x.rows; ++i) {
    clf.scores(t.x.ptr<float>(i), t.x.cols, s);
    wrong += argmax(s) != t.labels[size_t(i)] ? 1 : 0;
  }
  return double(wrong) / double(t.x.rows);
}

std::string writeYaml(const SignClassifier& clf) {
  cv::FileStorage fs(".yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  fs << "classifier"
     << "{";
  clf.write(fs);
  fs << "}";
  return fs.releaseAndGetString();
}

void readYaml(SignClassifier& clf, const std::string& yaml) {
  cv::FileStorage fs(yaml, cv::FileStorage::READ | cv::FileStorage::MEMORY);
  clf.read(fs["classifier"]);
}

/// yaml without the entry `key` (its line and the more indented lines that follow it).
std::string dropKey(const std::string& yaml, const std::string& key) {
  std::string out;
  size_t pos = 0;
  size_t drop_indent = std::string::npos;  // dropping while lines are indented deeper than this
  while (pos < yaml.size()) {
    size_t end = yaml.find('\n', pos);
    if (end == std::string::npos) end = yaml.size();
    const std::string line = yaml.substr(pos, end - pos);
    pos = end + 1;
    const size_t indent = line.find_first_not_of(' ');
    if (drop_indent != std::string::npos && indent != std::string::npos && indent > drop_indent)
      continue;
    drop_indent = std::string::npos;
    if (indent != std::string::npos && line.compare(indent, key.size(), key) == 0) {
      drop_indent = indent;
      continue;
    }
    out += line + "\n";
  }
  return out;
}

const ClassifierKind kSvmKinds[] = {ClassifierKind::kSvmLinear, ClassifierKind::kSvmPoly,
                                    ClassifierKind::kSvmRbf};

TEST(SignSvm, EachKernelSeparatesBlobs) {
  const Toy train = blobs(4, 30, 6, 1);
  const Toy test = blobs(4, 30, 6, 2);
  for (const ClassifierKind k : kSvmKinds) {
    SCOPED_TRACE(toString(k));
    auto clf = detail::makeSvm(svmParams(k));
    EXPECT_EQ(clf->kind(), k);
    EXPECT_EQ(clf->inputs(), 0);
    const TrainingReport r = clf->train(train.x, train.labels, train.classes);
    EXPECT_EQ(clf->inputs(), 6);
    EXPECT_EQ(clf->classes(), 4);
    EXPECT_TRUE(std::isnan(r.train_error));
    EXPECT_EQ(r.train_misclassified, 0.0);
    EXPECT_EQ(r.epochs, 0);
    EXPECT_EQ(r.samples, 120);
    EXPECT_GE(r.seconds, 0.0);
    EXPECT_EQ(misclassified(*clf, test), 0.0);
  }
}

TEST(SignSvm, OwnClassMarginIsPositive) {
  // Orientation: OpenCV's raw output sign depends on its label order; ours must not.
  const Toy t = blobs(3, 20, 4, 3);
  for (const ClassifierKind k : kSvmKinds) {
    SCOPED_TRACE(toString(k));
    auto clf = detail::makeSvm(svmParams(k));
    clf->train(t.x, t.labels, t.classes);
    std::vector<float> s;
    for (int i = 0; i < t.x.rows; ++i) {
      clf->scores(t.x.ptr<float>(i), t.x.cols, s);
      ASSERT_EQ(s.size(), 3u);
      for (int c = 0; c < 3; ++c) {
        if (c == t.labels[size_t(i)])
          EXPECT_GT(s[size_t(c)], 0.0f) << "sample " << i;
        else
          EXPECT_LT(s[size_t(c)], 0.0f) << "sample " << i << " class " << c;
      }
    }
  }
}

TEST(SignSvm, NonlinearKernelsSolveRingAndXor) {
  const Toy problems[] = {ring(60, 4), xorProblem(120, 5)};
  for (const Toy& t : problems) {
    auto linear = detail::makeSvm(svmParams(ClassifierKind::kSvmLinear));
    const TrainingReport rl = linear->train(t.x, t.labels, t.classes);
    EXPECT_GT(rl.train_misclassified, 0.2);
    for (const ClassifierKind k : {ClassifierKind::kSvmPoly, ClassifierKind::kSvmRbf}) {
      SCOPED_TRACE(toString(k));
      ClassifierParams p = svmParams(k);
      p.svm.gamma = 1.0;
      auto clf = detail::makeSvm(p);
      const TrainingReport r = clf->train(t.x, t.labels, t.classes);
      EXPECT_LT(r.train_misclassified, 0.03);
    }
  }
}

TEST(SignSvm, ZeroGammaMeansOneOverInputs) {
  const Toy t = ring(40, 6);
  for (const ClassifierKind k : {ClassifierKind::kSvmPoly, ClassifierKind::kSvmRbf}) {
    SCOPED_TRACE(toString(k));
    ClassifierParams p0 = svmParams(k), p1 = svmParams(k);
    p0.svm.gamma = 0.0;
    p1.svm.gamma = 0.5;  // 1 / 2 inputs
    auto a = detail::makeSvm(p0), b = detail::makeSvm(p1);
    a->train(t.x, t.labels, t.classes);
    b->train(t.x, t.labels, t.classes);
    std::vector<float> sa, sb;
    for (int i = 0; i < t.x.rows; ++i) {
      a->scores(t.x.ptr<float>(i), 2, sa);
      b->scores(t.x.ptr<float>(i), 2, sb);
      EXPECT_EQ(sa, sb);
    }
  }
}

TEST(SignSvm, RoundTripGivesIdenticalScores) {
  const Toy t = blobs(3, 20, 5, 7);
  const Toy probe = blobs(3, 10, 5, 8);
  for (const ClassifierKind k : kSvmKinds) {
    SCOPED_TRACE(toString(k));
    auto clf = detail::makeSvm(svmParams(k));
    clf->train(t.x, t.labels, t.classes);
    const std::string yaml = writeYaml(*clf);
    auto back = detail::makeSvm(svmParams(k));
    readYaml(*back, yaml);
    EXPECT_EQ(back->inputs(), 5);
    EXPECT_EQ(back->classes(), 3);
    std::vector<float> a, b;
    for (int i = 0; i < probe.x.rows; ++i) {
      clf->scores(probe.x.ptr<float>(i), 5, a);
      back->scores(probe.x.ptr<float>(i), 5, b);
      EXPECT_EQ(a, b);
    }
    EXPECT_EQ(writeYaml(*back), yaml);
  }
}

TEST(SignSvm, MissingOrMalformedFieldThrowsNamingIt) {
  const Toy t = blobs(3, 15, 4, 9);
  auto clf = detail::makeSvm(svmParams(ClassifierKind::kSvmRbf));
  clf->train(t.x, t.labels, t.classes);
  const std::string yaml = writeYaml(*clf);
  for (const std::string field : {"inputs", "classes", "signs", "svm_1", "kind"}) {
    SCOPED_TRACE(field);
    auto back = detail::makeSvm(svmParams(ClassifierKind::kSvmRbf));
    try {
      readYaml(*back, dropKey(yaml, field + ":"));
      ADD_FAILURE() << "no throw";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("'" + field + "'"), std::string::npos) << e.what();
    }
    EXPECT_EQ(back->classes(), 0);  // nothing half-loaded
  }
  // A binary SVM's own content broken (its support vectors gone).
  auto back = detail::makeSvm(svmParams(ClassifierKind::kSvmRbf));
  EXPECT_THROW(readYaml(*back, dropKey(yaml, "var_count:")), std::runtime_error);
  // Another kernel's classifier.
  auto other = detail::makeSvm(svmParams(ClassifierKind::kSvmLinear));
  try {
    readYaml(*other, yaml);
    ADD_FAILURE() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'kind'"), std::string::npos) << e.what();
  }
}

TEST(SignSvm, DeterministicForFixedData) {
  const Toy t = ring(30, 10);
  for (const ClassifierKind k : kSvmKinds) {
    SCOPED_TRACE(toString(k));
    auto a = detail::makeSvm(svmParams(k)), b = detail::makeSvm(svmParams(k));
    a->train(t.x, t.labels, t.classes);
    b->train(t.x, t.labels, t.classes);
    EXPECT_EQ(writeYaml(*a), writeYaml(*b));
  }
}

TEST(SignSvm, RefusesBadTrainingData) {
  const Toy t = blobs(3, 10, 4, 11);
  auto clf = detail::makeSvm(svmParams(ClassifierKind::kSvmLinear));
  // Class 3 of 4 has no positive sample.
  EXPECT_THROW(clf->train(t.x, t.labels, 4), cv::Exception);
  std::vector<int> bad = t.labels;
  bad[0] = 7;
  EXPECT_THROW(clf->train(t.x, bad, 3), cv::Exception);
  EXPECT_THROW(clf->train(t.x, std::vector<int>(3, 0), 3), cv::Exception);
}

TEST(SignSvm, LinearScoresAreFast) {
  // One sign's classification on 144 grid inputs must cost microseconds, not a Mat per call.
  const Toy t = blobs(4, 25, 144, 12);
  auto clf = detail::makeSvm(svmParams(ClassifierKind::kSvmLinear));
  clf->train(t.x, t.labels, t.classes);
  std::vector<float> s;
  constexpr int kCalls = 20000;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < kCalls; ++i) clf->scores(t.x.ptr<float>(i % t.x.rows), 144, s);
  const double us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() /
      kCalls;
  EXPECT_LT(us, 20.0);
}

}  // namespace
}  // namespace ades::pipeline
