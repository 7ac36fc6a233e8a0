#include <gtest/gtest.h>

#include <cmath>

#include "ades/ground_truth/lane_scoring.hpp"

namespace ades::ground_truth {
namespace {

LaneBoundaryGt gtLine(double r, double theta) {
  LaneBoundaryGt g;
  g.line = {r, theta, 0.0};
  return g;
}

TEST(LaneScoring, PerfectMatch) {
  const std::vector<LaneBoundaryGt> gt = {gtLine(100, 60), gtLine(100, 120)};
  const auto s = scoreLanes(gt, {{101, 61, 5}, {99, 119, 5}});
  EXPECT_EQ(s.tp, 2);
  EXPECT_EQ(s.fn, 0);
  EXPECT_EQ(s.fp, 0);
  ASSERT_EQ(s.matches.size(), 2u);
}

TEST(LaneScoring, OneToOne) {
  const auto s = scoreLanes({gtLine(100, 60)}, {{100, 60, 5}, {102, 61, 5}});
  EXPECT_EQ(s.tp, 1);
  EXPECT_EQ(s.fp, 1);
  EXPECT_EQ(s.fn, 0);
}

TEST(LaneScoring, Tolerances) {
  const std::vector<LaneBoundaryGt> gt = {gtLine(100, 60)};
  EXPECT_EQ(scoreLanes(gt, {{100, 64.9, 1}}).tp, 1);
  EXPECT_EQ(scoreLanes(gt, {{100, 65.1, 1}}).tp, 0);
  EXPECT_EQ(scoreLanes(gt, {{114.9, 60, 1}}).tp, 1);
  EXPECT_EQ(scoreLanes(gt, {{115.1, 60, 1}}).tp, 0);
  LaneMatchParams loose;
  loose.max_dr_px = 20;
  EXPECT_EQ(scoreLanes(gt, {{115.1, 60, 1}}, loose).tp, 1);
}

TEST(LaneScoring, MatchesAcrossThetaWrap) {
  // (100, 0.5) and (-100, 179.5) are the same line but for 1 degree.
  const auto s = scoreLanes({gtLine(100, 0.5)}, {{-100, 179.5, 1}});
  EXPECT_EQ(s.tp, 1);
}

TEST(LaneScoring, MaximisesMatchesOverGreedy) {
  // Detection 0 fits B best but also fits A; detection 1 fits only B. Greedy by distance would
  // pair 0-B and leave 1 unmatched.
  const std::vector<LaneBoundaryGt> gt = {gtLine(100, 60), gtLine(110, 60)};
  const auto s = scoreLanes(gt, {{109, 60, 1}, {121, 60, 1}});
  EXPECT_EQ(s.tp, 2);
  ASSERT_EQ(s.matches.size(), 2u);
  for (const auto& [g, d] : s.matches) EXPECT_EQ(g, d == 0 ? 0 : 1);
}

TEST(LaneScoring, Totals) {
  LaneScoreTotals t;
  EXPECT_TRUE(std::isnan(t.recall()));
  t.add({3, 1, 0, {}});
  t.add({1, 0, 1, {}});
  EXPECT_DOUBLE_EQ(t.recall(), 4.0 / 5.0);
  EXPECT_DOUBLE_EQ(t.precision(), 4.0 / 5.0);
  EXPECT_DOUBLE_EQ(t.f1(), 0.8);
}

TEST(LaneScoring, EmptyInputs) {
  EXPECT_EQ(scoreLanes({}, {{1, 2, 3}}).fp, 1);
  EXPECT_EQ(scoreLanes({gtLine(1, 2)}, {}).fn, 1);
}

}  // namespace
}  // namespace ades::ground_truth
