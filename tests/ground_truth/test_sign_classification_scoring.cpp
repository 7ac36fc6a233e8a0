// Sign classification scoring (thesis Tables 5.3-5.5): properly detected signs, the overall
// system rate, confusion matrices and their CSV.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "ades/ground_truth/sign_classification_scoring.hpp"
#include "ades/ground_truth/sign_scoring.hpp"
#include "ades/sim/sign_catalog.hpp"
#include "sign_gt_fixture.hpp"

namespace ades::ground_truth {
namespace {

using pipeline::SignDetection;
using pipeline::SignShape;

constexpr int kLimit50 = 104;  // red-rimmed circles: circle targets
constexpr int kLimit60 = 105;
constexpr int kBendLeft = 1;  // red-rimmed triangles: triangle targets
constexpr int kBendRight = 2;
constexpr int kBlueDisc = 111;  // no red rim: no target

using test::gtAt;

SignDetection detAt(cv::Rect2d box, SignShape shape, int class_id) {
  SignDetection d;
  d.bbox = box;
  d.shape = shape;
  d.class_id = class_id;
  return d;
}

cv::Rect2d box(int i) {
  return {double(200 * i), 100.0, 100.0, 100.0};
}

TEST(SignClassificationScoring, CatalogAssumptionsHold) {
  EXPECT_EQ(targetShape(kLimit50), SignShape::kCircle);
  EXPECT_EQ(targetShape(kLimit60), SignShape::kCircle);
  EXPECT_EQ(targetShape(kBendLeft), SignShape::kTriangle);
  EXPECT_EQ(targetShape(kBendRight), SignShape::kTriangle);
  EXPECT_FALSE(targetShape(kBlueDisc).has_value());
}

TEST(SignClassificationScoring, EmptyHasNaNRatesAndNoConfusion) {
  const ClassificationAccumulator acc;
  const ClassificationTotals t = acc.totals(SignShape::kCircle);
  EXPECT_EQ(t.n, 0);
  EXPECT_EQ(t.system_gt, 0);
  EXPECT_TRUE(std::isnan(t.errorRate()));
  EXPECT_TRUE(std::isnan(t.systemErrorRate()));
  EXPECT_TRUE(std::isnan(acc.overall().errorRate()));
  EXPECT_TRUE(acc.confusion(SignShape::kTriangle).empty());
}

/// One frame with: a right, a wrong and an unknown circle, a right triangle, an undetected
/// triangle target, an uncounted circle target (detected, don't care), a blue disc (detected,
/// don't care) and a false positive.
class SignClassificationScoringFrame : public ::testing::Test {
 protected:
  void SetUp() override {
    gt_ = {gtAt(1, kLimit50, box(0)),   gtAt(2, kLimit60, box(1)),
           gtAt(3, kLimit50, box(2)),   gtAt(4, kBendLeft, box(3)),
           gtAt(5, kBendRight, box(4)), gtAt(6, kLimit60, box(5), false),
           gtAt(7, kBlueDisc, box(6))};
    dets_ = {detAt(box(0), SignShape::kCircle, kLimit50),     // right
             detAt(box(1), SignShape::kCircle, kLimit50),     // wrong: 60 read as 50
             detAt(box(2), SignShape::kCircle, -1),           // unknown
             detAt(box(3), SignShape::kTriangle, kBendLeft),  // right
             detAt(box(5), SignShape::kCircle, kLimit60),     // uncounted target
             detAt(box(6), SignShape::kCircle, kLimit50),     // blue disc
             detAt(box(9), SignShape::kCircle, kLimit60)};    // false positive
    score_ = scoreSigns(gt_, dets_);
  }
  std::vector<SignGt> gt_;
  std::vector<SignDetection> dets_;
  SignFrameScore score_;
};

TEST_F(SignClassificationScoringFrame, DetectionScoreIsAsBuilt) {
  const std::vector<int> want = {0, 1, 2, 3, -1, -1, -1};
  EXPECT_EQ(score_.matched_gt, want);
}

TEST_F(SignClassificationScoringFrame, TotalsAndRates) {
  ClassificationAccumulator acc;
  acc.add(gt_, dets_, score_);
  const ClassificationTotals c = acc.totals(SignShape::kCircle);
  EXPECT_EQ(c.n, 3);
  EXPECT_EQ(c.correct, 1);
  EXPECT_EQ(c.unknown, 1);
  EXPECT_EQ(c.system_gt, 3);  // the uncounted one and the blue disc are no targets
  EXPECT_EQ(c.system_correct, 1);
  EXPECT_DOUBLE_EQ(c.errorRate(), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(c.systemErrorRate(), 2.0 / 3.0);

  const ClassificationTotals t = acc.totals(SignShape::kTriangle);
  EXPECT_EQ(t.n, 1);
  EXPECT_EQ(t.correct, 1);
  EXPECT_EQ(t.unknown, 0);
  EXPECT_EQ(t.system_gt, 2);  // the undetected target counts against the system
  EXPECT_EQ(t.system_correct, 1);
  EXPECT_DOUBLE_EQ(t.errorRate(), 0.0);
  EXPECT_DOUBLE_EQ(t.systemErrorRate(), 0.5);

  const ClassificationTotals o = acc.overall();
  EXPECT_EQ(o.n, 4);
  EXPECT_EQ(o.correct, 2);
  EXPECT_EQ(o.unknown, 1);
  EXPECT_EQ(o.system_gt, 5);
  EXPECT_EQ(o.system_correct, 2);
  EXPECT_DOUBLE_EQ(o.errorRate(), 0.5);
  EXPECT_DOUBLE_EQ(o.systemErrorRate(), 0.6);

  // A second identical frame doubles the counts, not the rates.
  acc.add(gt_, dets_, score_);
  EXPECT_EQ(acc.overall().n, 8);
  EXPECT_EQ(acc.overall().system_gt, 10);
  EXPECT_DOUBLE_EQ(acc.overall().systemErrorRate(), 0.6);
}

TEST_F(SignClassificationScoringFrame, ConfusionEntries) {
  ClassificationAccumulator acc;
  acc.add(gt_, dets_, score_);
  // Rows by true id: 104 -> 104 once and -> unknown once; 105 -> 104 once.
  const ConfusionMatrix& c = acc.confusion(SignShape::kCircle);
  EXPECT_EQ(c.size(), 3u);
  EXPECT_EQ(c.at({kLimit50, kLimit50}), 1);
  EXPECT_EQ(c.at({kLimit50, -1}), 1);
  EXPECT_EQ(c.at({kLimit60, kLimit50}), 1);
  const ConfusionMatrix& t = acc.confusion(SignShape::kTriangle);
  EXPECT_EQ(t.size(), 1u);
  EXPECT_EQ(t.at({kBendLeft, kBendLeft}), 1);
}

TEST_F(SignClassificationScoringFrame, RefusesAScoreOfOtherDetections) {
  ClassificationAccumulator acc;
  SignFrameScore bad = score_;
  bad.matched_gt.pop_back();
  EXPECT_THROW(acc.add(gt_, dets_, bad), std::invalid_argument);
}

TEST(SignClassificationScoring, SamplesCountAsDetectedViews) {
  ClassificationAccumulator acc;
  acc.addSample(SignShape::kCircle, kLimit50, kLimit50);
  acc.addSample(SignShape::kCircle, kLimit50, kLimit60);
  acc.addSample(SignShape::kCircle, kLimit60, -1);
  acc.addSample(SignShape::kTriangle, kBendLeft, kBendLeft);
  const ClassificationTotals c = acc.totals(SignShape::kCircle);
  EXPECT_EQ(c.n, 3);
  EXPECT_EQ(c.correct, 1);
  EXPECT_EQ(c.unknown, 1);
  EXPECT_EQ(c.system_gt, 3);
  EXPECT_EQ(c.system_correct, 1);
  EXPECT_DOUBLE_EQ(c.errorRate(), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(acc.overall().errorRate(), 0.5);
  EXPECT_DOUBLE_EQ(acc.overall().systemErrorRate(), 0.5);
  EXPECT_EQ(acc.confusion(SignShape::kCircle).at({kLimit60, -1}), 1);
  EXPECT_EQ(acc.confusion(SignShape::kTriangle).at({kBendLeft, kBendLeft}), 1);
}

TEST(SignClassificationScoring, ConfusionCsv) {
  const ConfusionMatrix m = {
      {{104, 104}, 5}, {{104, -1}, 1}, {{105, 104}, 2}, {{107, 107}, 3}, {{105, 109}, 1}};
  const std::map<int, std::string> keys = {{104, "speed_limit_50"}, {105, "speed_limit_60"}};
  // Given ids first (106 never seen: a zero row), then other true ids (107), then other
  // predicted ids as columns only (109), unknown last.
  const std::string want =
      "true\\predicted,104 speed_limit_50,105 speed_limit_60,106,107,109,unknown\n"
      "104 speed_limit_50,5,0,0,0,0,1\n"
      "105 speed_limit_60,2,0,0,0,1,0\n"
      "106,0,0,0,0,0,0\n"
      "107,0,0,0,3,0,0\n";
  EXPECT_EQ(confusionCsv(m, {104, 105, 106}, keys), want);
  EXPECT_EQ(confusionCsv({}, {}, {}), "true\\predicted,unknown\n");
}

TEST(SignClassificationScoring, ConfusionCsvQuotesOddKeys) {
  const ConfusionMatrix m = {{{1, 1}, 1}};
  EXPECT_EQ(confusionCsv(m, {1}, {{1, "a,b"}}),
            "true\\predicted,\"1 a,b\",unknown\n\"1 a,b\",1,0\n");
}

}  // namespace
}  // namespace ades::ground_truth
