// The MHT options of robustMhtParams() (ours): ridge check, extended polylines, min slant,
// min lane rows; and the tracker's report rule and curve-aware output.
#include <gtest/gtest.h>

#include <cmath>

#include "ades/pipeline/lane_detection.hpp"
#include "ades/pipeline/lane_tracking.hpp"
#include "lane_test_images.hpp"

namespace ades::pipeline {
namespace {

using namespace lane_test;

/// Row rows of a frame painted in bands [x0, x1) of given grey levels, left to right.
cv::Mat bands(const std::vector<std::pair<int, int>>& stops) {
  cv::Mat img = asphalt();
  int x0 = 0;
  for (const auto& [x1, level] : stops) {
    img.colRange(x0, x1).setTo(cv::Scalar(level, level, level));
    x0 = x1;
  }
  return img;
}

int marked(const cv::Mat& binary, int x0, int x1) {
  return cv::countNonZero(binary.colRange(x0, x1));
}

TEST(RidgeCheck, CurbBesideALitSidewalkGoesAndTheMarkingStays) {
  // straight_day's right edge at row 280: asphalt 89, marking 245, gutter 124, curb top 195,
  // sidewalk 163 (all pass or fail Table 3.2 as measured: marking and curb top pass).
  const cv::Mat img = bands({{300, 89}, {309, 245}, {323, 124}, {338, 195}, {512, 163}});
  cv::Mat thesis, ridge;
  RemapParams p;
  remapColors(img, thesis, p);
  EXPECT_GT(marked(thesis, 323, 338), 0);  // Table 3.2 keeps the curb top
  p.ridge_check = true;
  remapColors(img, ridge, p);
  EXPECT_EQ(marked(ridge, 309, 512), 0);
  EXPECT_EQ(marked(ridge, 300, 309), 9 * img.rows);
}

TEST(RidgeCheck, ShadowedMarkingSurvivesBesideASunlitOne) {
  // urban_grid_traffic: marking 165 on shadowed asphalt 56, another 245 on sunlit 89.
  const cv::Mat img = bands({{100, 56}, {108, 165}, {256, 56}, {300, 89}, {308, 245}, {512, 89}});
  cv::Mat thesis, ridge;
  RemapParams p;
  remapColors(img, thesis, p);
  EXPECT_EQ(marked(thesis, 100, 108), 0);  // 165 < 175
  p.ridge_check = true;
  remapColors(img, ridge, p);
  EXPECT_EQ(marked(ridge, 100, 108), 8 * img.rows);
  EXPECT_EQ(marked(ridge, 300, 308), 8 * img.rows);
  EXPECT_EQ(cv::countNonZero(ridge), 16 * img.rows);
}

TEST(RidgeCheck, WideRunsAndEdgeRunsJudgedAsDocumented) {
  cv::Mat ridge;
  RemapParams p;
  p.ridge_check = true;
  // A 60 px bright run (white car body) is too wide; one touching the left frame edge is
  // judged by its right side only.
  remapColors(bands({{40, 240}, {200, 90}, {260, 240}, {512, 90}}), ridge, p);
  EXPECT_EQ(marked(ridge, 0, 40), 40 * ridge.rows);
  EXPECT_EQ(marked(ridge, 200, 260), 0);
  p.ridge_threshold_scale = 0;
  EXPECT_THROW(remapColors(bands({{512, 90}}), ridge, p), cv::Exception);
}

TEST(RobustMht, ExtendedPolylinesReachTheRoiTopAndBottom) {
  cv::Mat img = asphalt();
  // A far-left edge line x(v) = 250 - 5.6 (v - 170) whose far part is hidden (by a car, or
  // too faint to vote): only rows 200-220 are painted, where it leaves the frame's left side.
  auto x = [](double v) { return 250 - 5.6 * (v - 170); };
  drawMarking(img, {x(200), 200}, {x(220), 220}, 3, 6);
  MhtParams plain;
  MhtParams ext = plain;
  ext.extend_polylines = true;
  const LaneResult a = detectLanesMht(img, plain), b = detectLanesMht(img, ext);
  ASSERT_EQ(a.lanes.size(), 1u);
  ASSERT_EQ(b.polylines.size(), 1u);
  const double top_a = a.polylines[0].back().y, top_b = b.polylines[0].back().y;
  EXPECT_NEAR(top_b, kRoiTop - 0.5, 1e-6);
  EXPECT_NEAR(b.polylines[0].back().x, x(kRoiTop - 0.5), 6.0);
  EXPECT_GT(top_a, top_b + 4.0) << "the plain polyline should stop short of the ROI top";
  // The near end stops at the frame's left side, not below it.
  EXPECT_NEAR(b.polylines[0].front().x, -0.5, 1e-6);
  EXPECT_LT(b.polylines[0].front().y, kH - 0.5);
}

TEST(RobustMht, NearHorizontalAndShortLanesAreDropped) {
  std::vector<PolarLine> truth;
  cv::Mat img = asphalt();
  truth.push_back(drawMarking(img, {256, kRoiTop - 5.0}, {480, kH - 1.0}, 2, 12));
  // A stop line across the far ROI (2 deg), and a short bright post foot (12 rows).
  cv::line(img, {20, 200}, {400, 213}, kWhite, 5);
  cv::rectangle(img, {60, 270}, {70, 281}, kWhite, cv::FILLED);
  MhtParams p;
  p.max_lanes = 4;
  const LaneResult thesis = detectLanesMht(img, p);
  EXPECT_GT(thesis.lanes.size(), 1u);
  p.min_slant_deg = 8;
  p.min_lane_rows = 20;
  const LaneResult robust = detectLanesMht(img, p);
  ASSERT_EQ(robust.lanes.size(), 1u);
  expectMatches(truth, robust.lanes);
  ASSERT_EQ(robust.polylines.size(), 1u);
}

TEST(RobustMht, FindsTheDrawnRoadLikeTheThesisDefaults) {
  std::vector<PolarLine> truth;
  cv::Mat img = asphalt(6);
  truth.push_back(drawMarking(img, {256, 167}, {480, kH - 1.0}, 1, 12));
  truth.push_back(drawMarking(img, {256, 167}, {130, kH - 1.0}, 1, 12));
  truth.push_back(drawMarking(img, {256, 167}, {-200, kH - 1.0}, 1, 14));
  const LaneResult r = detectLanesMht(img, robustMhtParams());
  ASSERT_EQ(r.lanes.size(), 3u);
  expectMatches(truth, r.lanes);
}

// ---- tracker output ----

TEST(ReportedTracks, NeedsTwoHitsAndAtMostTwoMisses) {
  auto t = makeHmmTracker();
  const PolarLine lane{150, 60, 100}, spurious{40, 130, 50};
  auto r = reportedTracks(t->update({lane}));
  EXPECT_TRUE(r.empty());  // one hit
  r = reportedTracks(t->update({lane, spurious}));
  ASSERT_EQ(r.size(), 1u);  // the lane (2 hits), not the newborn
  EXPECT_EQ(r[0].hits, 2);
  for (int k = 1; k <= 3; ++k) {
    r = reportedTracks(t->update({}));
    EXPECT_EQ(r.size(), k <= 2 ? 1u : 0u) << "misses " << k;
  }
  EXPECT_THROW(reportedTracks({}, TrackReportParams{0, 2}), cv::Exception);
}

TEST(TrackedLanePolylines, ShiftsTheDetectedCurveByTheSmoothing) {
  const PolarFrame g = thesisReference(kW, kH);
  LaneResult det;
  det.lanes = {lineThroughPixels({300, kRoiTop - 0.5}, {420, kH - 0.5}, g)};
  det.polylines = {{{420, kH - 0.5}, {350, 230}, {305, kRoiTop - 0.5}}};  // bent
  TrackedLane tr;
  tr.updated_this_frame = true;
  tr.detection = 0;
  tr.line = lineThroughPixels({303, kRoiTop - 0.5}, {423, kH - 0.5}, g);  // 3 px to the right
  // By default the detection's curve as it is; with apply_smoothing shifted by the tracker.
  const auto plain = trackedLanePolylines({tr}, det, {kW, kH});
  ASSERT_EQ(plain.size(), 1u);
  ASSERT_EQ(plain[0].size(), 3u);
  for (size_t i = 0; i < 3; ++i) EXPECT_EQ(plain[0][i], det.polylines[0][i]);
  const auto out = trackedLanePolylines({tr}, det, {kW, kH}, kLaneRoiRows, true);
  ASSERT_EQ(out.size(), 1u);
  ASSERT_EQ(out[0].size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(out[0][i].x, det.polylines[0][i].x + 3.0, 1e-6);
    EXPECT_DOUBLE_EQ(out[0][i].y, det.polylines[0][i].y);
  }
  // Coasting: the track's straight line across the ROI.
  tr.updated_this_frame = false;
  const auto coast = trackedLanePolylines({tr}, det, {kW, kH});
  ASSERT_EQ(coast[0].size(), 2u);
  EXPECT_NEAR(coast[0][0].x, 423, 1e-6);
  EXPECT_NEAR(coast[0][1].x, 303, 1e-6);
}

}  // namespace
}  // namespace ades::pipeline
