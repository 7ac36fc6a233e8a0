#include <gtest/gtest.h>

#include <cmath>

#include "ades/ground_truth/sign_scoring.hpp"
#include "ades/sim/sign_catalog.hpp"
#include "sign_gt_fixture.hpp"

namespace ades::ground_truth {
namespace {

using pipeline::SignDetection;
using pipeline::SignShape;

// First catalog class of a face shape with (or without) a red rim.
int classOf(sim::SignShape shape, bool red_rim) {
  for (const auto& c : sim::signCatalog())
    if (c.shape == shape && c.red_rim == red_rim) return c.id;
  return -1;
}

const int kRedCircle = classOf(sim::SignShape::kCircle, true);
const int kRedTriangle = classOf(sim::SignShape::kTriangle, true);
const int kPlainCircle = classOf(sim::SignShape::kCircle, false);  // e.g. a blue disc

using test::gtAt;

SignDetection detAt(cv::Rect2d box, SignShape shape, int track = -1) {
  SignDetection d;
  d.bbox = box;
  d.shape = shape;
  d.track_id = track;
  return d;
}

// A 100x100 box shifted right by dx has IoU (100 - dx) / (100 + dx).
cv::Rect2d shifted(double dx) {
  return {100 + dx, 100, 100, 100};
}
const cv::Rect2d kBox{100, 100, 100, 100};

TEST(SignScoring, CatalogClassesExist) {
  ASSERT_GT(kRedCircle, 0);
  ASSERT_GT(kRedTriangle, 0);
  ASSERT_GT(kPlainCircle, 0);
}

TEST(SignScoring, TargetShapeFollowsShapeAndRedRim) {
  EXPECT_EQ(targetShape(kRedCircle), SignShape::kCircle);
  EXPECT_EQ(targetShape(kRedTriangle), SignShape::kTriangle);
  EXPECT_FALSE(targetShape(kPlainCircle).has_value());
  EXPECT_FALSE(targetShape(-12345).has_value());
  for (const auto& c : sim::signCatalog()) {
    if (c.shape == sim::SignShape::kRectangle || c.shape == sim::SignShape::kOctagon ||
        c.shape == sim::SignShape::kInvertedTriangle) {
      EXPECT_FALSE(targetShape(c.id).has_value()) << c.key;
    }
  }
}

TEST(SignScoring, ExactMatchIsATruePositive) {
  const auto s = scoreSigns({gtAt(1, kRedCircle, kBox)}, {detAt(kBox, SignShape::kCircle)});
  ASSERT_EQ(s.outcomes.size(), 1u);
  EXPECT_EQ(s.outcomes[0], DetectionOutcome::kTruePositive);
  EXPECT_EQ(s.matched_gt[0], 0);
  const auto& c = s.by_shape.at(SignShape::kCircle);
  EXPECT_EQ(c.gt, 1);
  EXPECT_EQ(c.tp, 1);
  EXPECT_EQ(c.fn, 0);
  EXPECT_EQ(c.fp, 0);
  ASSERT_EQ(s.by_shape.count(SignShape::kTriangle), 1u);  // both shapes always present
  EXPECT_EQ(s.by_shape.at(SignShape::kTriangle).gt, 0);
}

TEST(SignScoring, IouBoundaryAtHalf) {
  // dx = 100/3 gives exactly 0.5; 34 gives 0.4925, 32 gives 0.5152.
  EXPECT_LT(pipeline::boxIou(kBox, shifted(34)), 0.5);
  EXPECT_GT(pipeline::boxIou(kBox, shifted(32)), 0.5);
  const auto below =
      scoreSigns({gtAt(1, kRedCircle, kBox)}, {detAt(shifted(34), SignShape::kCircle)});
  EXPECT_EQ(below.outcomes[0], DetectionOutcome::kFalsePositive);
  EXPECT_EQ(below.by_shape.at(SignShape::kCircle).fn, 1);
  EXPECT_EQ(below.by_shape.at(SignShape::kCircle).fp, 1);
  const auto above =
      scoreSigns({gtAt(1, kRedCircle, kBox)}, {detAt(shifted(32), SignShape::kCircle)});
  EXPECT_EQ(above.outcomes[0], DetectionOutcome::kTruePositive);
  // A stricter threshold turns the same detection into a miss and a false positive.
  const auto strict =
      scoreSigns({gtAt(1, kRedCircle, kBox)}, {detAt(shifted(32), SignShape::kCircle)}, {0.6});
  EXPECT_EQ(strict.outcomes[0], DetectionOutcome::kFalsePositive);
}

TEST(SignScoring, WrongShapeIsNotATruePositive) {
  // A triangle detection on a red circle: the circle is missed; the triangle lies on a sign
  // that is not a triangle target, so it is don't-care rather than a false positive.
  const auto s = scoreSigns({gtAt(1, kRedCircle, kBox)}, {detAt(kBox, SignShape::kTriangle)});
  EXPECT_EQ(s.outcomes[0], DetectionOutcome::kDontCare);
  EXPECT_EQ(s.matched_gt[0], -1);
  EXPECT_EQ(s.by_shape.at(SignShape::kCircle).tp, 0);
  EXPECT_EQ(s.by_shape.at(SignShape::kCircle).fn, 1);
  EXPECT_EQ(s.by_shape.at(SignShape::kTriangle).fp, 0);
  EXPECT_EQ(s.by_shape.at(SignShape::kTriangle).gt, 0);
}

TEST(SignScoring, DetectionOnNonCountedOrNonTargetSignIsDontCare) {
  const std::vector<SignGt> gt = {gtAt(1, kRedCircle, kBox, /*counted=*/false),
                                  gtAt(2, kPlainCircle, {400, 100, 60, 60})};
  const auto s = scoreSigns(
      gt, {detAt(kBox, SignShape::kCircle), detAt({400, 100, 60, 60}, SignShape::kCircle)});
  EXPECT_EQ(s.outcomes[0], DetectionOutcome::kDontCare);
  EXPECT_EQ(s.outcomes[1], DetectionOutcome::kDontCare);
  const auto& c = s.by_shape.at(SignShape::kCircle);
  EXPECT_EQ(c.gt, 0);
  EXPECT_EQ(c.tp, 0);
  EXPECT_EQ(c.fn, 0);
  EXPECT_EQ(c.fp, 0);
}

TEST(SignScoring, DuplicateOnAMatchedTargetIsAFalsePositive) {
  const auto s = scoreSigns({gtAt(1, kRedCircle, kBox)}, {detAt(shifted(10), SignShape::kCircle),
                                                          detAt(kBox, SignShape::kCircle)});
  EXPECT_EQ(s.outcomes[1], DetectionOutcome::kTruePositive);  // the better one wins
  EXPECT_EQ(s.outcomes[0], DetectionOutcome::kFalsePositive);
  EXPECT_EQ(s.by_shape.at(SignShape::kCircle).tp, 1);
  EXPECT_EQ(s.by_shape.at(SignShape::kCircle).fp, 1);
}

TEST(SignScoring, DetectionInAnEmptyFrameIsAFalsePositive) {
  const auto s = scoreSigns({}, {detAt(kBox, SignShape::kTriangle)});
  EXPECT_EQ(s.outcomes[0], DetectionOutcome::kFalsePositive);
  EXPECT_EQ(s.by_shape.at(SignShape::kTriangle).fp, 1);
  EXPECT_EQ(s.by_shape.at(SignShape::kCircle).fp, 0);
}

TEST(SignScoring, GreedyMatchingPicksTheHigherIou) {
  // Two targets side by side and one detection overlapping both: it goes to the closer one.
  const std::vector<SignGt> gt = {gtAt(1, kRedCircle, {100, 100, 100, 100}),
                                  gtAt(2, kRedCircle, {130, 100, 100, 100})};
  const auto s = scoreSigns(gt, {detAt({125, 100, 100, 100}, SignShape::kCircle)});
  EXPECT_EQ(s.matched_gt[0], 1);

  // matchBoxes: the pair with the highest IoU is taken first even when listed last.
  const std::vector<cv::Rect2d> g = {kBox};
  const auto m = matchBoxes(g, {shifted(20), shifted(5), shifted(40)}, 0.5);
  EXPECT_EQ(m, (std::vector<int>{-1, 0, -1}));
  EXPECT_TRUE(matchBoxes({}, {kBox}, 0.5) == std::vector<int>{-1});
  EXPECT_TRUE(matchBoxes({kBox}, {}, 0.5).empty());
}

TEST(SignScoring, TprPlusMissRateIsOne) {
  SignScoreAccumulator acc;
  const std::vector<SignGt> gt = {gtAt(1, kRedCircle, kBox),
                                  gtAt(2, kRedCircle, {400, 100, 50, 50}),
                                  gtAt(3, kRedCircle, {600, 100, 50, 50})};
  const std::vector<SignDetection> det = {detAt(kBox, SignShape::kCircle)};
  acc.add(gt, det, scoreSigns(gt, det));
  const auto t = acc.frames(SignShape::kCircle);
  EXPECT_EQ(t.gt, 3);
  EXPECT_NEAR(t.tpr(), 1.0 / 3, 1e-12);
  EXPECT_NEAR(t.tpr() + t.missRate(), 1.0, 1e-12);
  EXPECT_NEAR(t.precision(), 1.0, 1e-12);
  EXPECT_NEAR(t.fpPerFrame(), 0.0, 1e-12);
}

TEST(SignScoring, RatesAreNanWhenUndefined) {
  SignShapeTotals empty;
  EXPECT_TRUE(std::isnan(empty.tpr()));
  EXPECT_TRUE(std::isnan(empty.missRate()));
  EXPECT_TRUE(std::isnan(empty.fpPerFrame()));
  EXPECT_TRUE(std::isnan(empty.precision()));
  EXPECT_TRUE(std::isnan(SignTrackTotals{}.tpr()));
  SignScoreAccumulator acc;
  acc.add({}, {}, scoreSigns({}, {}));
  const auto t = acc.frames(SignShape::kTriangle);
  EXPECT_EQ(t.frames, 1);
  EXPECT_TRUE(std::isnan(t.tpr()));
  EXPECT_TRUE(std::isnan(t.precision()));
  EXPECT_EQ(t.fpPerFrame(), 0.0);
}

TEST(SignScoring, TrackTotalsOverFrames) {
  SignScoreAccumulator acc;
  auto step = [&](const std::vector<SignGt>& gt, const std::vector<SignDetection>& det) {
    acc.add(gt, det, scoreSigns(gt, det));
  };
  const cv::Rect2d a{100, 100, 40, 40}, b{300, 100, 40, 40}, c{500, 100, 40, 40};
  // Frame 1: sign 1 counted, detected by track 5; sign 2 too small (not counted) but detected
  // by track 6; a false positive track 7 in the sky.
  step({gtAt(1, kRedCircle, a), gtAt(2, kRedCircle, b, false)},
       {detAt(a, SignShape::kCircle, 5), detAt(b, SignShape::kCircle, 6),
        detAt({0, 0, 20, 20}, SignShape::kCircle, 7)});
  // Frame 2: sign 2 counted now and missed; a triangle 3 appears and is missed.
  step({gtAt(1, kRedCircle, a), gtAt(2, kRedCircle, b), gtAt(3, kRedTriangle, c)},
       {detAt(a, SignShape::kCircle, 5)});
  // Frame 3: the triangle is detected by track 8.
  step({gtAt(3, kRedTriangle, c)}, {detAt(c, SignShape::kTriangle, 8)});

  const auto circle = acc.frames(SignShape::kCircle);
  EXPECT_EQ(circle.frames, 3);
  EXPECT_EQ(circle.gt, 3);
  EXPECT_EQ(circle.tp, 2);
  EXPECT_EQ(circle.fn, 1);
  EXPECT_EQ(circle.fp, 1);
  EXPECT_NEAR(circle.fpPerFrame(), 1.0 / 3, 1e-12);
  const auto tri = acc.frames(SignShape::kTriangle);
  EXPECT_EQ(tri.gt, 2);
  EXPECT_EQ(tri.tp, 1);

  const auto ct = acc.tracks(SignShape::kCircle);
  EXPECT_EQ(ct.gt, 2);        // signs 1 and 2
  EXPECT_EQ(ct.detected, 1);  // sign 2 was only detected while not counted
  EXPECT_NEAR(ct.tpr(), 0.5, 1e-12);
  const auto tt = acc.tracks(SignShape::kTriangle);
  EXPECT_EQ(tt.gt, 1);
  EXPECT_EQ(tt.detected, 1);
  EXPECT_EQ(acc.falseTracks(), 2);  // tracks 6 (don't-care only) and 7
}

TEST(SignScoring, AccumulatorRejectsAMismatchedScore) {
  SignScoreAccumulator acc;
  EXPECT_THROW(acc.add({}, {detAt(kBox, SignShape::kCircle)}, scoreSigns({}, {})),
               std::invalid_argument);
}

}  // namespace
}  // namespace ades::ground_truth
