#include "ades/pipeline/lane_detection.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "lane_test_images.hpp"

namespace ades::pipeline {
namespace {

using namespace lane_test;

/// Three markings converging toward a vanishing point: right edge, centre, far-left edge
/// (which leaves the frame on the left), 2 px wide at the ROI top, 10 px at the bottom.
cv::Mat roadImage(std::vector<PolarLine>& truth, cv::Point2d vp = {256, 167},
                  std::vector<double> bottoms = {480, 130, -200}, int noise_amp = 0) {
  cv::Mat img = asphalt(noise_amp);
  const double vt = kRoiTop, vb = kH - 1;
  for (double ub : bottoms) {
    const double ut = vp.x + (ub - vp.x) * (vt - vp.y) / (vb - vp.y);
    truth.push_back(drawMarking(img, {ut, vt}, {ub, vb}, 2.0, 10.0));
  }
  return img;
}

void expectSortedByIntensity(const std::vector<PolarLine>& lines) {
  for (size_t i = 1; i < lines.size(); ++i) EXPECT_GE(lines[i - 1].intensity, lines[i].intensity);
}

// ---- remapColors (Table 3.2) ----

uchar remapOf(cv::Vec3b bgr, const RemapParams& p = {}) {
  cv::Mat img(1, 1, CV_8UC3, cv::Scalar(bgr[0], bgr[1], bgr[2])), bin;
  remapColors(img, bin, p);
  return bin.at<uchar>(0, 0);
}

TEST(RemapColors, FollowsTable32) {
  // Vec3b is B, G, R.
  EXPECT_EQ(remapOf({255, 255, 255}), 255);  // white -> (1,1,1)
  EXPECT_EQ(remapOf({50, 255, 255}), 255);   // yellow, B = 50 -> (1,1,0)
  EXPECT_EQ(remapOf({180, 180, 180}), 255);  // 176-195 band -> (1,1,0)
  EXPECT_EQ(remapOf({0, 176, 176}), 255);    // lowest value of the band
  EXPECT_EQ(remapOf({255, 175, 255}), 0);    // G at the top of the 0 band
  EXPECT_EQ(remapOf({170, 170, 170}), 0);    // light grey
  EXPECT_EQ(remapOf({250, 100, 250}), 0);    // magenta-ish: G' = 0
  EXPECT_EQ(remapOf({0, 0, 255}), 0);        // red
  EXPECT_EQ(remapOf({0, 255, 0}), 0);        // green
  EXPECT_EQ(remapOf({255, 0, 0}), 0);        // blue
  EXPECT_EQ(remapOf({90, 90, 90}), 0);       // asphalt
  RemapParams low;
  low.low_max = 100;
  EXPECT_EQ(remapOf({150, 150, 150}, low), 255);
  EXPECT_EQ(remapOf({150, 100, 150}, low), 0);
}

TEST(RemapColors, MatchesPerPixelRuleOnOddSizedViews) {
  // 37 columns exercise both the SIMD body and the scalar tail; a view is not continuous.
  cv::Mat big(40, 60, CV_8UC3);
  cv::randu(big, cv::Scalar::all(150), cv::Scalar::all(220));
  const cv::Mat view = big(cv::Rect(5, 3, 37, 29));
  cv::Mat bin;
  remapColors(view, bin);
  ASSERT_EQ(bin.type(), CV_8UC1);
  ASSERT_EQ(bin.size(), view.size());
  int on = 0;
  for (int y = 0; y < view.rows; ++y) {
    for (int x = 0; x < view.cols; ++x) {
      const cv::Vec3b p = view.at<cv::Vec3b>(y, x);
      const uchar want = (p[1] > 175 && p[2] > 175) ? 255 : 0;
      ASSERT_EQ(bin.at<uchar>(y, x), want) << "at " << x << "," << y;
      on += want != 0;
    }
  }
  EXPECT_GT(on, 0);
  EXPECT_LT(on, view.rows * view.cols);
}

TEST(RemapColors, RejectsWrongInput) {
  cv::Mat bin;
  EXPECT_THROW(remapColors(cv::Mat(4, 4, CV_8UC1, cv::Scalar(255)), bin), cv::Exception);
  EXPECT_THROW(remapColors(cv::Mat(), bin), cv::Exception);
  RemapParams bad;
  bad.low_max = 200;  // above mid_max
  EXPECT_THROW(remapColors(cv::Mat(4, 4, CV_8UC3), bin, bad), cv::Exception);
}

// ---- MHT ----

TEST(Mht, SingleThickLine) {
  cv::Mat img = asphalt();
  const PolarFrame g = thesisReference(kW, kH);
  const cv::Point a(330, kRoiTop), b(150, kH - 1);
  cv::line(img, a, b, cv::Scalar(255, 255, 255), 8);
  const PolarLine truth = lineThroughPixels(a, b, g);
  const LaneResult r = detectLanesMht(img);
  ASSERT_EQ(r.lanes.size(), 1u);  // one marking, one cluster
  expectMatches({truth}, r.lanes);
  EXPECT_GE(r.candidates.size(), 4u);
}

cv::Mat verticalStripe() {
  // Columns 297..303 around u = 300, i.e. (r, theta) = (44, 0) ~ (-44, 180).
  cv::Mat img = asphalt();
  cv::rectangle(img, cv::Point(297, kRoiTop), cv::Point(303, kH - 1), cv::Scalar(255, 255, 255),
                cv::FILLED);
  return img;
}

TEST(Mht, RefitRemovesTheThickStripeDiagonalBias) {
  // The most voted line of a 7 px stripe in a 32-42 row partition is its long diagonal,
  // atan(7 / 42) ~ 10 deg off; the TLS refit puts every candidate on the axis.
  const cv::Mat img = verticalStripe();
  const PolarLine truth{44.0, 0.0};
  auto worst = [&](const MhtParams& p, double PolarDelta::*field) {
    const LaneResult r = detectLanesMht(img, p);
    EXPECT_GE(r.candidates.size(), 3u);
    double w = 0;
    for (const PolarLine& c : r.candidates) w = std::max(w, polarDelta(c, truth).*field);
    return w;
  };
  MhtParams raw;
  raw.refine_band_px = 0;
  EXPECT_GT(worst(raw, &PolarDelta::dtheta_deg), 3.0);
  EXPECT_LT(worst(MhtParams{}, &PolarDelta::dtheta_deg), 0.5);
  EXPECT_LT(worst(MhtParams{}, &PolarDelta::dr_px), 1.0);
  const LaneResult r = detectLanesMht(img);
  ASSERT_EQ(r.lanes.size(), 1u);
  expectMatches({truth}, r.lanes);
}

TEST(Mht, FindsTheThreeRoadLines) {
  std::vector<PolarLine> truth;
  const cv::Mat img = roadImage(truth);
  const LaneResult r = detectLanesMht(img);
  ASSERT_EQ(r.lanes.size(), 3u);
  expectMatches(truth, r.lanes);
  expectSortedByIntensity(r.lanes);
}

TEST(Mht, FindsTheThreeRoadLinesOnVariedRoads) {
  // Fixed-seed variations of the road: vanishing point, lane positions, wider markings, noise.
  std::mt19937 rng(3);
  auto u = [&](double lo, double hi) { return std::uniform_real_distribution<>(lo, hi)(rng); };
  for (int i = 0; i < 8; ++i) {
    std::vector<PolarLine> truth;
    const cv::Mat img =
        roadImage(truth, {u(236, 276), u(160, 170)}, {u(420, 520), u(80, 200), u(-320, -120)}, 15);
    const LaneResult r = detectLanesMht(img);
    SCOPED_TRACE(i);
    ASSERT_EQ(r.lanes.size(), 3u);
    expectMatches(truth, r.lanes);
  }
}

TEST(Mht, CandidatesLieOnTheDrawnLines) {
  std::vector<PolarLine> truth;
  const cv::Mat img = roadImage(truth);
  const LaneResult r = detectLanesMht(img);
  ASSERT_GE(r.candidates.size(), 10u);
  const PolarFrame g = thesisReference(kW, kH);
  for (const PolarLine& c : r.candidates) {
    // Inside the ROI, the candidate runs within a few px of one drawn centre line.
    bool on_some = false;
    for (const PolarLine& t : truth) {
      cv::Point2d p0, p1;
      if (!clipToRows(c, g, kRoiTop, kH - 1, kW, p0, p1)) continue;
      const double mid_v = 0.5 * (p0.y + p1.y);
      const double d = std::abs(columnAtRow(c, g, mid_v) - columnAtRow(t, g, mid_v));
      if (polarDelta(c, t).dtheta_deg <= 3.0 && d <= 4.0) on_some = true;
    }
    EXPECT_TRUE(on_some) << "candidate r=" << c.r << " theta=" << c.theta_deg;
    EXPECT_GE(c.intensity, 0.5 * 32);  // min_partition_votes x smallest partition height
  }
}

TEST(Mht, NoLanesOnEmptyOrNoisyAsphalt) {
  for (int noise : {0, 15}) {
    const LaneResult r = detectLanesMht(asphalt(noise, 7));
    EXPECT_TRUE(r.lanes.empty()) << noise;
    EXPECT_TRUE(r.candidates.empty()) << noise;
  }
}

TEST(Mht, IgnoresEverythingAboveTheRoi) {
  cv::Mat img = asphalt();
  img.rowRange(0, kRoiTop).setTo(cv::Scalar(255, 255, 255));  // bright sky
  cv::line(img, {0, 100}, {511, 20}, cv::Scalar(255, 255, 255), 5);
  EXPECT_TRUE(detectLanesMht(img).candidates.empty());
}

TEST(Mht, AtMostMaxLanesMostIntenseFirst) {
  std::vector<PolarLine> truth;
  const cv::Mat img = roadImage(truth);
  const LaneResult all = detectLanesMht(img);
  ASSERT_EQ(all.lanes.size(), 3u);
  MhtParams p;
  p.max_lanes = 2;
  const LaneResult two = detectLanesMht(img, p);
  ASSERT_EQ(two.lanes.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    EXPECT_DOUBLE_EQ(two.lanes[i].intensity, all.lanes[i].intensity);
    EXPECT_DOUBLE_EQ(two.lanes[i].r, all.lanes[i].r);
  }
  p.max_lanes = 0;
  EXPECT_TRUE(detectLanesMht(img, p).lanes.empty());
  // Cluster intensity is a sum of candidate votes.
  double lanes_sum = 0, cand_sum = 0;
  for (const PolarLine& l : all.lanes) lanes_sum += l.intensity;
  for (const PolarLine& c : all.candidates) cand_sum += c.intensity;
  EXPECT_LE(lanes_sum, cand_sum);
  EXPECT_GT(lanes_sum, 0.8 * cand_sum);
}

TEST(Mht, ClusterThresholdDropsWeakLanes) {
  std::vector<PolarLine> truth;
  const cv::Mat img = roadImage(truth);
  const LaneResult r = detectLanesMht(img);
  ASSERT_EQ(r.lanes.size(), 3u);
  MhtParams p;
  p.min_cluster_intensity = r.lanes[1].intensity + 1;  // only the strongest survives
  const LaneResult strong = detectLanesMht(img, p);
  ASSERT_EQ(strong.lanes.size(), 1u);
  EXPECT_DOUBLE_EQ(strong.lanes[0].intensity, r.lanes[0].intensity);
}

TEST(Mht, TilesFrameWidthsThatPartitionsDoNotDivide) {
  // 500 px: the last partition of each band is narrower; a marking inside it is still found.
  cv::Mat img(kH, 500, CV_8UC3, cv::Scalar(90, 90, 90));
  const PolarLine truth = drawMarking(img, {470, kRoiTop}, {492, kH - 1}, 3, 6);
  const LaneResult r = detectLanesMht(img);
  ASSERT_EQ(r.lanes.size(), 1u);
  expectMatches({truth}, r.lanes);
}

TEST(Mht, RejectsBadInputAndParams) {
  EXPECT_THROW(detectLanesMht(cv::Mat(kH, kW, CV_8UC1, cv::Scalar(0))), cv::Exception);
  EXPECT_THROW(detectLanesMht(cv::Mat(kLaneRoiRows - 1, kW, CV_8UC3)), cv::Exception);
  EXPECT_THROW(detectLanesMht(cv::Mat()), cv::Exception);
  MhtParams p;
  p.partition_heights[2] = 40;  // no longer sums to roi_rows
  EXPECT_THROW(makeMhtDetector(p), cv::Exception);
  p = MhtParams{};
  p.partition_widths[0] = 0;
  EXPECT_THROW(makeMhtDetector(p), cv::Exception);
  p = MhtParams{};
  p.theta_step_deg = 0;
  EXPECT_THROW(makeMhtDetector(p), cv::Exception);
}

// ---- classical Hough ----

TEST(Classical, SingleThickLine) {
  cv::Mat img = asphalt();
  const cv::Point a(330, kRoiTop), b(150, kH - 1);
  cv::line(img, a, b, cv::Scalar(255, 255, 255), 8);
  const PolarLine truth = lineThroughPixels(a, b, thesisReference(kW, kH));
  const LaneResult r = detectLanesClassical(img);
  ASSERT_EQ(r.lanes.size(), 1u);  // the top lines of one marking merge into one
  expectMatches({truth}, r.lanes);
}

TEST(Classical, FindsTheThreeRoadLines) {
  std::vector<PolarLine> truth;
  const cv::Mat img = roadImage(truth);
  const ClassicalHoughParams p;
  const LaneResult r = detectLanesClassical(img, p);
  ASSERT_EQ(r.lanes.size(), 3u);
  expectMatches(truth, r.lanes);
  expectSortedByIntensity(r.lanes);
  EXPECT_LE(r.candidates.size(), static_cast<size_t>(p.top_lines));
  expectSortedByIntensity(r.candidates);
  for (const PolarLine& c : r.candidates) EXPECT_GE(c.intensity, p.min_line_votes);
}

TEST(Classical, NoLanesOnEmptyOrNoisyAsphalt) {
  for (int noise : {0, 15}) {
    const LaneResult r = detectLanesClassical(asphalt(noise, 7));
    EXPECT_TRUE(r.lanes.empty()) << noise;
    EXPECT_TRUE(r.candidates.empty()) << noise;
  }
}

TEST(Classical, NearVerticalLine) {
  // The chords of a thick stripe are local maxima too (cv::HoughLines' 4-neighbour test). The
  // merge averages those within merge_theta_deg of the strongest, mostly on one side of the
  // axis here, so the lane is ~3 deg off; chords beyond the tolerance stay as weak extra lanes.
  // The baseline's known weakness (Section 3.2.2, Figure 3.7); the MHT test above gets 0.5 deg.
  const LaneResult r = detectLanesClassical(verticalStripe());
  ASSERT_FALSE(r.lanes.empty());
  const PolarDelta d = polarDelta(r.lanes[0], {44.0, 0.0});
  EXPECT_LE(d.dtheta_deg, 3.5);
  EXPECT_LE(d.dr_px, kTolRPx);
  for (size_t i = 1; i < r.lanes.size(); ++i)
    EXPECT_GT(r.lanes[0].intensity, 3 * r.lanes[i].intensity);
}

TEST(Classical, AtMostMaxLanes) {
  std::vector<PolarLine> truth;
  const cv::Mat img = roadImage(truth);
  ClassicalHoughParams p;
  p.max_lanes = 1;
  EXPECT_EQ(detectLanesClassical(img, p).lanes.size(), 1u);
  p.max_lanes = 3;
  p.top_lines = 2;
  const LaneResult r = detectLanesClassical(img, p);
  EXPECT_EQ(r.candidates.size(), 2u);
  EXPECT_LE(r.lanes.size(), 2u);
}

TEST(Classical, RejectsBadInput) {
  EXPECT_THROW(detectLanesClassical(cv::Mat(kH, kW, CV_8UC4)), cv::Exception);
  EXPECT_THROW(detectLanesClassical(cv::Mat(10, kW, CV_8UC3)), cv::Exception);
  ClassicalHoughParams p;
  p.rho_step_px = -1;
  EXPECT_THROW(makeClassicalDetector(p), cv::Exception);
}

// ---- grouping (Section 3.1.2) ----

TEST(GroupLines, AveragesAcrossTheThetaWrap) {
  // (-44, 179) is (44, -1). Aligned to the representative (44, 0.5) the weighted mean is
  // theta = (20 * 0.5 + 10 * 1 + 10 * -1) / 40 = 0.25, r = 44; a naive mean of theta would
  // give (20 * 0.5 + 10 * 1 + 10 * 179) / 40 = 45.25.
  const std::vector<PolarLine> g =
      groupLines({{44.0, 1.0, 10.0}, {-44.0, 179.0, 10.0}, {44.0, 0.5, 20.0}}, 5.0, 15.0, 0.0, 3);
  ASSERT_EQ(g.size(), 1u);
  EXPECT_NEAR(g[0].theta_deg, 0.25, 1e-9);
  EXPECT_NEAR(g[0].r, 44.0, 1e-9);
  EXPECT_DOUBLE_EQ(g[0].intensity, 40.0);
}

TEST(GroupLines, RepresentativeIsTheStrongestMemberAndOrderIsByIntensity) {
  // (100, 60) founds the first cluster; (100, 64) joins it (4 deg), (100, 68) is 8 deg from
  // the representative and founds its own although it is 4 deg from the second.
  const std::vector<PolarLine> in = {
      {100.0, 64.0, 20.0}, {100.0, 60.0, 30.0}, {100.0, 68.0, 10.0}, {30.0, 120.0, 45.0}};
  std::vector<PolarLine> g = groupLines(in, 5.0, 15.0, 0.0, 5);
  ASSERT_EQ(g.size(), 3u);
  EXPECT_DOUBLE_EQ(g[0].intensity, 50.0);
  EXPECT_NEAR(g[0].theta_deg, (30.0 * 60 + 20.0 * 64) / 50.0, 1e-9);
  EXPECT_DOUBLE_EQ(g[1].intensity, 45.0);
  EXPECT_NEAR(g[1].theta_deg, 120.0, 1e-9);
  EXPECT_DOUBLE_EQ(g[2].intensity, 10.0);
  // r tolerance separates parallel lines.
  g = groupLines({{100.0, 60.0, 1.0}, {120.0, 60.0, 1.0}}, 5.0, 15.0, 0.0, 5);
  EXPECT_EQ(g.size(), 2u);
  // Threshold and cap.
  g = groupLines(in, 5.0, 15.0, 40.0, 5);
  ASSERT_EQ(g.size(), 2u);
  EXPECT_EQ(groupLines(in, 5.0, 15.0, 0.0, 1).size(), 1u);
  EXPECT_TRUE(groupLines({}, 5.0, 15.0, 0.0, 3).empty());
  EXPECT_THROW(groupLines(in, -1.0, 15.0, 0.0, 3), cv::Exception);
}

// ---- the LaneDetector interface ----

TEST(LaneDetector, NamesAndStatelessReuse) {
  std::vector<PolarLine> truth;
  const cv::Mat road = roadImage(truth);
  cv::Mat narrow(kH, 300, CV_8UC3, cv::Scalar(90, 90, 90));
  const PolarLine narrow_truth = drawMarking(narrow, {150, kRoiTop}, {60, kH - 1}, 2, 8);
  auto mht = makeMhtDetector();
  auto classical = makeClassicalDetector();
  EXPECT_EQ(mht->name(), "mht");
  EXPECT_EQ(classical->name(), "classical");
  for (LaneDetector* d : {mht.get(), classical.get()}) {
    const LaneResult first = d->detect(road);
    EXPECT_TRUE(d->detect(asphalt()).lanes.empty());
    const LaneResult n = d->detect(narrow);  // another frame size in between
    ASSERT_FALSE(n.lanes.empty());
    expectMatches({narrow_truth}, {n.lanes[0]});
    const LaneResult again = d->detect(road);
    ASSERT_EQ(again.lanes.size(), first.lanes.size());
    for (size_t i = 0; i < first.lanes.size(); ++i) {
      EXPECT_DOUBLE_EQ(again.lanes[i].r, first.lanes[i].r);
      EXPECT_DOUBLE_EQ(again.lanes[i].theta_deg, first.lanes[i].theta_deg);
      EXPECT_DOUBLE_EQ(again.lanes[i].intensity, first.lanes[i].intensity);
    }
  }
  // The free functions are the same computation.
  const LaneResult f = detectLanesMht(road), m = mht->detect(road);
  ASSERT_EQ(f.lanes.size(), m.lanes.size());
  EXPECT_DOUBLE_EQ(f.lanes[0].r, m.lanes[0].r);
}

}  // namespace
}  // namespace ades::pipeline
