// The sign classification model (thesis Chapter 5): training from crops, classification,
// the match threshold, and the model file's round trip and refusals.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "ades/pipeline/sign_model.hpp"

namespace ades::pipeline {
namespace {

enum class Figure { kRectangle, kDisc, kCross, kBar };

/// 64x64 white crop with one black figure near the centre, shifted by up to 2 px and with a
/// few flipped pixels far from it (seeded).
cv::Mat crop(Figure f, cv::RNG& rng) {
  cv::Mat m(64, 64, CV_8UC1, cv::Scalar(255));
  const cv::Point c(32 + rng.uniform(-2, 3), 32 + rng.uniform(-2, 3));
  switch (f) {
    case Figure::kRectangle:
      cv::rectangle(m, cv::Rect(c.x - 9, c.y - 5, 18, 10), cv::Scalar(0), cv::FILLED);
      break;
    case Figure::kDisc:
      cv::circle(m, c, 8, cv::Scalar(0), cv::FILLED);
      break;
    case Figure::kCross:
      cv::rectangle(m, cv::Rect(c.x - 9, c.y - 2, 18, 4), cv::Scalar(0), cv::FILLED);
      cv::rectangle(m, cv::Rect(c.x - 2, c.y - 9, 4, 18), cv::Scalar(0), cv::FILLED);
      break;
    case Figure::kBar:
      cv::rectangle(m, cv::Rect(c.x - 2, c.y - 10, 4, 20), cv::Scalar(0), cv::FILLED);
      break;
  }
  // Noise: single pixels flipped inside the figure's neighbourhood.
  for (int i = 0; i < 4; ++i) {
    uchar& p = m.at<uchar>(c.y + rng.uniform(-10, 11), c.x + rng.uniform(-10, 11));
    p = uchar(255 - p);
  }
  return m;
}

struct Set {
  std::vector<cv::Mat> crops;
  std::vector<int> ids;
};

/// per_class crops of each (figure, catalog id).
Set makeSet(const std::vector<std::pair<Figure, int>>& classes, int per_class, std::uint64_t seed) {
  cv::RNG rng(seed);
  Set s;
  for (int i = 0; i < per_class; ++i)
    for (const auto& [f, id] : classes) {
      s.crops.push_back(crop(f, rng));
      s.ids.push_back(id);
    }
  return s;
}

using Classes = std::vector<std::pair<Figure, int>>;
Classes circleClasses() {
  return {
      {Figure::kRectangle, 104}, {Figure::kDisc, 111}, {Figure::kCross, 107}, {Figure::kBar, 101}};
}
Classes triangleClasses() {
  return {{Figure::kBar, 1}, {Figure::kCross, 5}, {Figure::kDisc, 9}};
}
/// Catalog keys of the test classes; 101 and 9 have none.
std::map<int, std::string> keys() {
  return {{104, "speed_limit_50"},
          {111, "no_entry"},
          {107, "speed_limit_80"},
          {1, "bend_left"},
          {5, "crossroads"}};
}

ClassifierParams params(ClassifierKind k) {
  ClassifierParams p;
  p.kind = k;
  p.nn.epochs = 300;
  return p;
}

/// A model with both shapes: grid features, the given classifier(s).
SignClassificationModel trained(ClassifierKind circle = ClassifierKind::kSvmLinear,
                                ClassifierKind triangle = ClassifierKind::kSvmLinear) {
  SignClassificationModel m;
  const Set c = makeSet(circleClasses(), 12, 1);
  const Set t = makeSet(triangleClasses(), 12, 2);
  m.train(SignShape::kCircle, c.crops, c.ids, keys(), SignFeatureParams{}, params(circle));
  m.train(SignShape::kTriangle, t.crops, t.ids, keys(), SignFeatureParams{}, params(triangle));
  m.note() = "test model: \"quoted\", with a colon\nand a second line";
  return m;
}

/// Header and body of a model file.
std::pair<std::string, std::string> split(const std::string& bytes) {
  const size_t at = bytes.find("\n\n");
  return {bytes.substr(0, at + 2), bytes.substr(at + 2)};
}

std::uint64_t fnv1a64(const std::string& s) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (const unsigned char c : s) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  return h;
}

/// A valid header over `body`, so that a modified body reaches the field checks.
std::string withHeader(const std::string& body) {
  char sum[17];
  std::snprintf(sum, sizeof sum, "%016llx", static_cast<unsigned long long>(fnv1a64(body)));
  return "ADES-SIGN-MODEL\nformat: 1\nbytes: " + std::to_string(body.size()) + "\nfnv1a64: " + sum +
         "\n\n" + body;
}

/// body without its first line that contains `needle`.
std::string dropLine(const std::string& body, const std::string& needle) {
  const size_t at = body.find(needle);
  EXPECT_NE(at, std::string::npos) << needle;
  if (at == std::string::npos) return body;
  const size_t begin = body.rfind('\n', at) + 1;
  const size_t end = body.find('\n', at);
  return body.substr(0, begin) + body.substr(end + 1);
}

/// The message of the ModelFormatError deserialize throws on `bytes` ("" when none).
std::string refusal(const std::string& bytes, const SignFeatureParams* expected = nullptr) {
  try {
    SignClassificationModel::deserialize(bytes, "models/signs.model", expected);
  } catch (const ModelFormatError& e) {
    return e.what();
  }
  return "";
}

#define EXPECT_REFUSED(message, part)                                                          \
  do {                                                                                         \
    const std::string m_ = (message);                                                          \
    EXPECT_EQ(m_.rfind("models/signs.model: ", 0), 0u) << m_;                                  \
    EXPECT_NE(m_.find(part), std::string::npos) << "message: '" << m_ << "', wants: " << part; \
  } while (0)

TEST(SignModel, TrainsAndClassifiesHeldOutCrops) {
  const SignClassificationModel m = trained();
  ASSERT_TRUE(m.has(SignShape::kCircle));
  ASSERT_TRUE(m.has(SignShape::kTriangle));
  const SignShapeModel& p = m.part(SignShape::kCircle);
  EXPECT_EQ(p.class_ids, (std::vector<int>{101, 104, 107, 111}));
  EXPECT_EQ(p.class_keys,
            (std::vector<std::string>{"", "speed_limit_50", "speed_limit_80", "no_entry"}));
  EXPECT_EQ(p.report.samples, 48);
  EXPECT_EQ(p.report.skipped, 0);
  EXPECT_EQ(p.report.train_misclassified, 0.0);
  EXPECT_EQ(p.clf->inputs(), featureLength(SignFeatureParams{}));

  for (const auto& [shape, classes] : {std::pair{SignShape::kCircle, circleClasses()},
                                       {SignShape::kTriangle, triangleClasses()}}) {
    const Set test = makeSet(classes, 5, 99);
    for (size_t i = 0; i < test.crops.size(); ++i) {
      const SignClassification c = m.classify(test.crops[i], shape);
      EXPECT_TRUE(c.has_features);
      EXPECT_EQ(c.class_id, test.ids[i]) << toString(shape) << " crop " << i;
      ASSERT_GE(c.index, 0);
      EXPECT_EQ(m.part(shape).class_ids[size_t(c.index)], c.class_id);
      EXPECT_GE(c.score, matchThreshold(m.part(shape).classifier));
    }
  }
}

TEST(SignModel, CropsWithoutFeaturesAreSkippedAndUnknown) {
  SignClassificationModel m;
  Set s = makeSet(circleClasses(), 8, 3);
  const cv::Mat white(64, 64, CV_8UC1, cv::Scalar(255));
  s.crops.push_back(white);
  s.ids.push_back(104);  // one blank crop among eight good ones: not a blank class
  const TrainingReport r = m.train(SignShape::kCircle, s.crops, s.ids, keys(), SignFeatureParams{},
                                   params(ClassifierKind::kSvmLinear));
  EXPECT_EQ(r.skipped, 1);
  EXPECT_EQ(r.samples, 32);
  EXPECT_EQ(m.part(SignShape::kCircle).report.skipped, 1);
  EXPECT_EQ(m.part(SignShape::kCircle).class_ids, (std::vector<int>{101, 104, 107, 111}));
  EXPECT_EQ(m.part(SignShape::kCircle).blank_class_id, -1);

  const SignClassification c = m.classify(white, SignShape::kCircle);
  EXPECT_FALSE(c.has_features);
  EXPECT_EQ(c.class_id, -1);
  EXPECT_EQ(c.index, -1);
  // No part for triangles: unknown.
  EXPECT_EQ(m.classify(s.crops[0], SignShape::kTriangle).class_id, -1);
}

TEST(SignModel, AClassOfMostlyBlankCropsIsWhatABlankCropMeans) {
  SignClassificationModel m;
  Set s = makeSet(circleClasses(), 8, 3);
  const cv::Mat white(64, 64, CV_8UC1, cv::Scalar(255));
  for (int i = 0; i < 3; ++i) {
    s.crops.push_back(white);
    s.ids.push_back(119);  // closed to all vehicles: an empty interior
  }
  s.crops.push_back(white);
  s.ids.push_back(104);
  m.train(SignShape::kCircle, s.crops, s.ids, keys(), SignFeatureParams{},
          params(ClassifierKind::kSvmLinear));
  EXPECT_EQ(m.part(SignShape::kCircle).blank_class_id, 119);
  // Not a class of the classifier (no features to learn from), yet the answer for blanks.
  EXPECT_EQ(m.part(SignShape::kCircle).class_ids, (std::vector<int>{101, 104, 107, 111}));
  const SignClassification c = m.classify(white, SignShape::kCircle);
  EXPECT_FALSE(c.has_features);
  EXPECT_EQ(c.class_id, 119);
  const auto back = SignClassificationModel::deserialize(m.serialize(), "mem");
  EXPECT_EQ(back.part(SignShape::kCircle).blank_class_id, 119);
  EXPECT_EQ(back.classify(white, SignShape::kCircle).class_id, 119);
}

TEST(SignModel, HugeMatchThresholdGivesUnknownButKeepsTheScore) {
  const Set s = makeSet(circleClasses(), 8, 4);
  ClassifierParams strict = params(ClassifierKind::kSvmLinear);
  strict.match_threshold = 1e9;
  SignClassificationModel normal, picky;
  normal.train(SignShape::kCircle, s.crops, s.ids, keys(), {}, params(ClassifierKind::kSvmLinear));
  picky.train(SignShape::kCircle, s.crops, s.ids, keys(), {}, strict);
  const SignClassification a = normal.classify(s.crops[0], SignShape::kCircle);
  const SignClassification b = picky.classify(s.crops[0], SignShape::kCircle);
  EXPECT_EQ(a.class_id, s.ids[0]);
  EXPECT_TRUE(b.has_features);
  EXPECT_EQ(b.class_id, -1);
  EXPECT_EQ(b.index, -1);
  EXPECT_EQ(b.score, a.score);
}

TEST(SignModel, ClassifiesDetectionsInPlace) {
  SignClassificationModel m;
  const Set s = makeSet(circleClasses(), 8, 5);
  m.train(SignShape::kCircle, s.crops, s.ids, keys(), {}, params(ClassifierKind::kSvmLinear));
  std::vector<SignDetection> d(3);
  d[0].shape = SignShape::kCircle;
  d[0].crop = s.crops[1];
  d[1].shape = SignShape::kCircle;  // no crop (extraction failed)
  d[1].class_id = 55;
  d[2].shape = SignShape::kTriangle;  // no part for triangles
  d[2].crop = s.crops[1];
  d[2].class_id = 56;
  m.classify(d);
  EXPECT_EQ(d[0].class_id, s.ids[1]);
  EXPECT_EQ(d[0].class_score, m.classify(s.crops[1], SignShape::kCircle).score);
  EXPECT_EQ(d[1].class_id, -1);
  EXPECT_EQ(d[2].class_id, -1);
}

TEST(SignModel, Name) {
  EXPECT_EQ(trained().name(), "grid+svm_linear");
  EXPECT_EQ(trained(ClassifierKind::kSvmLinear, ClassifierKind::kSvmRbf).name(),
            "circle: grid+svm_linear, triangle: grid+svm_rbf");
}

TEST(SignModel, SerializeRoundTripIsExact) {
  const SignClassificationModel m = trained(ClassifierKind::kSvmPoly, ClassifierKind::kSvmLinear);
  const std::string bytes = m.serialize();
  EXPECT_EQ(bytes.rfind("ADES-SIGN-MODEL\nformat: 1\nbytes: ", 0), 0u);
  const SignClassificationModel back = SignClassificationModel::deserialize(bytes, "mem");
  EXPECT_EQ(back.name(), m.name());
  EXPECT_EQ(back.note(), m.note());
  EXPECT_EQ(back.serialize(), bytes);  // every field restored, byte for byte
  for (const SignShape shape : {SignShape::kCircle, SignShape::kTriangle}) {
    const SignShapeModel& a = m.part(shape);
    const SignShapeModel& b = back.part(shape);
    EXPECT_EQ(describe(b.features), describe(a.features));
    EXPECT_EQ(b.classifier.kind, a.classifier.kind);
    EXPECT_TRUE(std::isnan(b.classifier.match_threshold));
    EXPECT_EQ(b.classifier.seed, a.classifier.seed);
    EXPECT_EQ(b.class_ids, a.class_ids);
    EXPECT_EQ(b.class_keys, a.class_keys);
    EXPECT_EQ(b.report.samples, a.report.samples);
    EXPECT_EQ(b.report.seconds, a.report.seconds);
    const Set test =
        makeSet(shape == SignShape::kCircle ? circleClasses() : triangleClasses(), 4, 7);
    for (const cv::Mat& c : test.crops) {
      const SignClassification x = m.classify(c, shape), y = back.classify(c, shape);
      EXPECT_EQ(y.class_id, x.class_id);
      EXPECT_EQ(y.index, x.index);
      EXPECT_EQ(y.score, x.score);
    }
  }
  // With the matching feature settings given.
  const SignFeatureParams same;
  EXPECT_NO_THROW(SignClassificationModel::deserialize(bytes, "mem", &same));
  // An empty model round-trips too.
  EXPECT_EQ(SignClassificationModel::deserialize(SignClassificationModel().serialize(), "mem")
                .has(SignShape::kCircle),
            false);
}

TEST(SignModel, RefusesWrongMagic) {
  std::string bytes = trained().serialize();
  bytes[0] = 'X';
  EXPECT_REFUSED(refusal(bytes), "not an ADES sign model (bad magic)");
  EXPECT_REFUSED(refusal(""), "not an ADES sign model");
  EXPECT_REFUSED(refusal("%YAML:1.0\n---\nformat: 1\n"), "not an ADES sign model");
  EXPECT_REFUSED(refusal("ADES-SIGN"), "truncated");
}

TEST(SignModel, RefusesAnotherFormatVersion) {
  std::string bytes = trained().serialize();
  const size_t at = bytes.find("format: 1\n");
  ASSERT_LT(at, 20u);
  bytes.replace(at, 10, "format: 2\n");
  EXPECT_REFUSED(refusal(bytes), "written by model format 2, this build reads 1");
  // Checked before anything else of the header or body: a v2 file may look different.
  EXPECT_REFUSED(refusal("ADES-SIGN-MODEL\nformat: 2\nsomething else\n"), "model format 2");
}

TEST(SignModel, RefusesATruncatedFile) {
  const std::string bytes = trained().serialize();
  const size_t body = split(bytes).second.size();
  const std::string cut = bytes.substr(0, bytes.size() - 100);
  EXPECT_REFUSED(refusal(cut), "truncated: header says " + std::to_string(body) +
                                   " bytes, file has " + std::to_string(body - 100));
  EXPECT_REFUSED(refusal(bytes.substr(0, 30)), "truncated");
  EXPECT_REFUSED(refusal(bytes + "x"), "corrupt");
}

TEST(SignModel, RefusesAFlippedByte) {
  std::string bytes = trained().serialize();
  bytes[bytes.size() / 2] ^= 0x01;
  EXPECT_REFUSED(refusal(bytes), "corrupt: checksum");
}

TEST(SignModel, RefusesOtherFeatureSettings) {
  const std::string bytes = trained().serialize();
  SignFeatureParams other;
  other.grid.crop_px = 20;
  EXPECT_REFUSED(refusal(bytes, &other), "trained for features '" + describe(SignFeatureParams{}) +
                                             "', this run asks for '" + describe(other) + "'");
}

TEST(SignModel, RefusesMalformedFieldsBehindAValidHeader) {
  const std::string body = split(trained().serialize()).second;
  ASSERT_EQ(refusal(withHeader(body)), "");  // the helper itself is right

  EXPECT_REFUSED(refusal(withHeader(dropLine(body, "features_text:"))),
                 "circle: missing or malformed field 'features_text'");
  EXPECT_REFUSED(refusal(withHeader(dropLine(body, "   crop_px:"))),
                 "circle.features: missing or malformed field 'crop_px'");
  EXPECT_REFUSED(refusal(withHeader(dropLine(body, "match_threshold:"))),
                 "circle.classifier_params: missing or malformed field 'match_threshold'");
  EXPECT_REFUSED(refusal(withHeader(dropLine(body, "      inputs:"))),
                 "circle.classifier: missing or malformed field 'inputs'");
  EXPECT_REFUSED(refusal(withHeader(dropLine(body, "note:"))), "missing or malformed field 'note'");

  // Feature settings whose text no longer matches what this build makes of the fields.
  std::string edited = body;
  const size_t line = edited.find("features_text:");
  ASSERT_NE(line, std::string::npos);
  size_t end = edited.find('\n', line);
  if (edited[end - 1] == '"') --end;  // inside the quotes, if any
  edited.insert(end, " extra=1");
  EXPECT_REFUSED(refusal(withHeader(edited)), "circle: feature settings");

  // Not YAML at all.
  EXPECT_REFUSED(refusal(withHeader("{{{ not yaml")), "");
}

TEST(SignModel, EveryFeatureKindRoundTrips) {
  // Each kind's settings are written field by field and rebuilt to the same describe().
  const Set s = makeSet(circleClasses(), 4, 10);
  for (const SignFeatureKind k :
       {SignFeatureKind::kPolar, SignFeatureKind::kSurf, SignFeatureKind::kHog}) {
    SCOPED_TRACE(toString(k));
    SignFeatureParams f;
    f.kind = k;
    f.polar.regions = 12;
    f.surf.cell_px = 10;
    f.surf.usurf.threshold = 0.002;
    f.hog.bins = 6;
    SignClassificationModel m;
    m.train(SignShape::kCircle, s.crops, s.ids, keys(), f, params(ClassifierKind::kSvmLinear));
    const std::string bytes = m.serialize();
    const SignClassificationModel back = SignClassificationModel::deserialize(bytes, "mem", &f);
    EXPECT_EQ(describe(back.part(SignShape::kCircle).features), describe(f));
    EXPECT_EQ(back.serialize(), bytes);
    EXPECT_EQ(back.classify(s.crops[0], SignShape::kCircle).score,
              m.classify(s.crops[0], SignShape::kCircle).score);
    const SignFeatureParams grid;
    EXPECT_REFUSED(refusal(bytes, &grid), "this run asks for '" + describe(grid) + "'");
  }
}

TEST(SignModel, DeltaRuleNetworkTrainsAndRoundTrips) {
  const SignClassificationModel m = trained(ClassifierKind::kDeltaRule, ClassifierKind::kDeltaRule);
  EXPECT_EQ(m.name(), "grid+delta_rule");
  const SignClassificationModel back = SignClassificationModel::deserialize(m.serialize(), "mem");
  const Set test = makeSet(circleClasses(), 4, 8);
  for (size_t i = 0; i < test.crops.size(); ++i) {
    const SignClassification x = m.classify(test.crops[i], SignShape::kCircle);
    EXPECT_EQ(x.class_id, test.ids[i]);
    const SignClassification y = back.classify(test.crops[i], SignShape::kCircle);
    EXPECT_EQ(y.class_id, x.class_id);
    EXPECT_EQ(y.score, x.score);
  }
}

}  // namespace
}  // namespace ades::pipeline
