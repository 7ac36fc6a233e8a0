#include "ades/pipeline/lane_peers.hpp"

#include <cmath>
#include <functional>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "lane_test_images.hpp"

namespace ades::pipeline {
namespace {

using namespace lane_test;

/// Markings converging to a vanishing point, bottoms at the given columns, 2 px wide at the
/// ROI top and 10 px at the bottom.
cv::Mat roadImage(std::vector<PolarLine>& truth, const std::vector<double>& bottoms,
                  const std::vector<cv::Scalar>& colours, int noise_amp = 0) {
  cv::Mat img = asphalt(noise_amp);
  const cv::Point2d vp(256, 167);
  const double vt = kRoiTop, vb = kH - 1;
  for (size_t i = 0; i < bottoms.size(); ++i) {
    const double ut = vp.x + (bottoms[i] - vp.x) * (vt - vp.y) / (vb - vp.y);
    truth.push_back(drawMarking(img, {ut, vt}, {bottoms[i], vb}, 2.0, 10.0, colours[i]));
  }
  return img;
}

/// White left marking and yellow right marking.
cv::Mat twoLineRoad(std::vector<PolarLine>& truth, int noise_amp = 0) {
  return roadImage(truth, {130, 430}, {kWhite, kYellow}, noise_amp);
}

/// Column of a near-to-far polyline at row v (NaN outside its rows).
double polylineColumn(const std::vector<cv::Point2d>& poly, double v) {
  for (size_t i = 1; i < poly.size(); ++i) {
    const cv::Point2d a = poly[i - 1], b = poly[i];
    if (v <= a.y + 1e-9 && v >= b.y - 1e-9) {
      if (a.y - b.y < 1e-9) return 0.5 * (a.x + b.x);
      return a.x + (a.y - v) / (a.y - b.y) * (b.x - a.x);
    }
  }
  return std::nan("");
}

void expectLinePolylines(const LaneResult& r) {
  ASSERT_EQ(r.polylines.size(), r.lanes.size());
  const PolarFrame g = thesisReference(kW, kH);
  for (size_t i = 0; i < r.lanes.size(); ++i) {
    ASSERT_EQ(r.polylines[i].size(), 2u);
    EXPECT_GT(r.polylines[i][0].y, r.polylines[i][1].y);  // near end first
    for (const cv::Point2d& q : r.polylines[i])
      EXPECT_NEAR(q.x, columnAtRow(r.lanes[i], g, q.y), 1e-6);
  }
}

// ---- houghp ----

TEST(HoughP, FindsWhiteAndYellowMarkings) {
  for (int noise : {0, 10}) {
    SCOPED_TRACE(noise);
    std::vector<PolarLine> truth;
    const cv::Mat img = twoLineRoad(truth, noise);
    auto d = makeHoughPDetector();
    EXPECT_EQ(d->name(), "houghp");
    const LaneResult r = d->detect(img);
    ASSERT_EQ(r.lanes.size(), 2u);
    expectMatches(truth, r.lanes);
    EXPECT_GE(r.candidates.size(), 2u);
    expectLinePolylines(r);
  }
}

TEST(HoughP, AtMostMaxLanes) {
  std::vector<PolarLine> truth;
  const cv::Mat img = roadImage(truth, {480, 130, -200}, {kWhite, kWhite, kWhite});
  HoughPParams p;
  EXPECT_LE(makeHoughPDetector(p)->detect(img).lanes.size(), 3u);
  p.max_lanes = 1;
  EXPECT_EQ(makeHoughPDetector(p)->detect(img).lanes.size(), 1u);
}

// ---- udacity ----

TEST(Udacity, FindsWhiteAndYellowMarkings) {
  for (int noise : {0, 10}) {
    SCOPED_TRACE(noise);
    std::vector<PolarLine> truth;
    const cv::Mat img = twoLineRoad(truth, noise);
    auto d = makeUdacityDetector();
    EXPECT_EQ(d->name(), "udacity");
    const LaneResult r = d->detect(img);
    ASSERT_EQ(r.lanes.size(), 2u);
    expectMatches(truth, r.lanes);
    expectLinePolylines(r);
  }
}

TEST(Udacity, YellowNeedsTheYellowMask) {
  // A yellow-only road: found through the hue band, lost when the band excludes yellow.
  std::vector<PolarLine> truth;
  const cv::Mat img = roadImage(truth, {430}, {kYellow});
  ASSERT_EQ(makeUdacityDetector()->detect(img).lanes.size(), 1u);
  UdacityParams p;
  p.yellow_hue_min = 100;
  p.yellow_hue_max = 120;
  EXPECT_TRUE(makeUdacityDetector(p)->detect(img).lanes.empty());
}

TEST(Udacity, AtMostOneLeftAndOneRight) {
  // Three markings, two of them left of the car: the left side is averaged into one line.
  std::vector<PolarLine> truth;
  const cv::Mat img = roadImage(truth, {480, 130, -200}, {kWhite, kWhite, kWhite});
  const LaneResult r = makeUdacityDetector()->detect(img);
  ASSERT_LE(r.lanes.size(), 2u);
  ASSERT_EQ(r.polylines.size(), r.lanes.size());
  int left = 0, right = 0;
  for (const auto& poly : r.polylines) {
    ASSERT_EQ(poly.size(), 2u);
    // Near to far: a left boundary moves right going up.
    (poly[1].x > poly[0].x ? left : right)++;
  }
  EXPECT_LE(left, 1);
  EXPECT_LE(right, 1);
  EXPECT_EQ(right, 1);
}

// ---- both peers ----

TEST(LanePeers, NoLanesOnEmptyOrNoisyAsphalt) {
  auto houghp = makeHoughPDetector();
  auto udacity = makeUdacityDetector();
  for (LaneDetector* d : {houghp.get(), udacity.get()}) {
    for (int noise : {0, 15}) {
      const LaneResult r = d->detect(asphalt(noise, 7));
      EXPECT_TRUE(r.lanes.empty()) << d->name() << " " << noise;
      EXPECT_TRUE(r.polylines.empty()) << d->name() << " " << noise;
    }
  }
}

TEST(LanePeers, IgnoreEverythingAboveTheRoiAndRejectBadInput) {
  cv::Mat img = asphalt();
  cv::line(img, {100, 0}, {300, kRoiTop - 10}, kWhite, 8);
  auto houghp = makeHoughPDetector();
  auto udacity = makeUdacityDetector();
  for (LaneDetector* d : {houghp.get(), udacity.get()}) {
    EXPECT_TRUE(d->detect(img).lanes.empty()) << d->name();
    EXPECT_THROW(d->detect(cv::Mat(kH, kW, CV_8UC1)), cv::Exception);
    EXPECT_THROW(d->detect(cv::Mat(kLaneRoiRows - 1, kW, CV_8UC3)), cv::Exception);
  }
  HoughPParams hp;
  hp.blur_kernel = 4;
  EXPECT_THROW(makeHoughPDetector(hp), cv::Exception);
  UdacityParams up;
  up.top_left = 0.8;
  EXPECT_THROW(makeUdacityDetector(up), cv::Exception);
}

// ---- adaptive remap ----

cv::Mat roiOf(const cv::Mat& img) {
  return img.rowRange(kRoiTop, kH);
}

double agreement(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat diff;
  cv::compare(a, b, diff, cv::CMP_EQ);
  return cv::countNonZero(diff) / static_cast<double>(a.total());
}

TEST(AdaptiveRemap, OffByDefault) {
  const RemapParams p;
  EXPECT_FALSE(p.adaptive);
  std::vector<PolarLine> truth;
  const cv::Mat dusk = twoLineRoad(truth) * 0.5;
  const RemapParams e = effectiveRemap(roiOf(dusk), p);
  EXPECT_EQ(e.low_max, 175);
  EXPECT_EQ(e.mid_max, 195);
}

TEST(AdaptiveRemap, DayRoadKeepsTable32) {
  RemapParams adaptive;
  adaptive.adaptive = true;
  for (int noise : {0, 15}) {
    SCOPED_TRACE(noise);
    std::vector<PolarLine> truth;
    const cv::Mat day = roiOf(twoLineRoad(truth, noise));
    const RemapParams e = effectiveRemap(day, adaptive);
    EXPECT_NEAR(e.low_max, 175, 5);
    EXPECT_NEAR(e.mid_max, 195, 5);
    EXPECT_FALSE(e.adaptive);
    cv::Mat fixed_mask, adaptive_mask;
    remapColors(day, fixed_mask);
    remapColors(day, adaptive_mask, adaptive);
    EXPECT_GE(agreement(fixed_mask, adaptive_mask), 0.95);
  }
}

TEST(AdaptiveRemap, DuskRoadKeepsTheMarkings) {
  RemapParams adaptive;
  adaptive.adaptive = true;
  std::vector<PolarLine> truth;
  const cv::Mat day = roiOf(twoLineRoad(truth, 10));
  const cv::Mat dusk = day * 0.5;  // every channel halved
  cv::Mat day_mask, fixed_mask, adaptive_mask;
  remapColors(day, day_mask);
  remapColors(dusk, fixed_mask);
  remapColors(dusk, adaptive_mask, adaptive);
  const int marked = cv::countNonZero(day_mask);
  ASSERT_GT(marked, 500);
  EXPECT_LT(cv::countNonZero(fixed_mask), 0.05 * marked);  // Table 3.2 loses them
  EXPECT_GE(agreement(day_mask, adaptive_mask), 0.95);
  EXPECT_GE(cv::countNonZero(adaptive_mask & day_mask), 0.9 * marked);
  const RemapParams e = effectiveRemap(dusk, adaptive);
  EXPECT_NEAR(e.low_max, 88, 6);  // 175 * 0.5; min(R, G) of noisy asphalt runs a little low
}

TEST(AdaptiveRemap, MhtFindsTheDuskLanesOnlyWhenAdaptive) {
  std::vector<PolarLine> truth;
  const cv::Mat dusk = twoLineRoad(truth, 10) * 0.5;
  EXPECT_TRUE(detectLanesMht(dusk).lanes.empty());
  MhtParams p;
  p.remap.adaptive = true;
  const LaneResult r = detectLanesMht(dusk, p);
  ASSERT_EQ(r.lanes.size(), 2u);
  expectMatches(truth, r.lanes);
}

TEST(AdaptiveRemap, ScaleIsClamped) {
  RemapParams adaptive;
  adaptive.adaptive = true;
  const cv::Mat black(kLaneRoiRows, kW, CV_8UC3, cv::Scalar::all(0));
  const cv::Mat bright(kLaneRoiRows, kW, CV_8UC3, cv::Scalar::all(250));
  EXPECT_EQ(effectiveRemap(black, adaptive).low_max,
            static_cast<int>(std::lround(175 * adaptive.adaptive_min_scale)));
  EXPECT_EQ(effectiveRemap(bright, adaptive).mid_max,
            std::min(255, static_cast<int>(std::lround(195 * adaptive.adaptive_max_scale))));
  adaptive.adaptive_percentile = 0;
  EXPECT_THROW(effectiveRemap(black, adaptive), cv::Exception);
}

// ---- MHT polylines ----

/// x = a + b s + c s^2 with s = (kH - 1) - v rows above the bottom: a marking curving right.
struct Parabola {
  double a = 200, b = 0.6, c = 2.5e-3;
  double operator()(double v) const {
    const double s = (kH - 1) - v;
    return a + b * s + c * s * s;
  }
};

cv::Mat curvedRoad(const Parabola& x) {
  cv::Mat img = asphalt();
  std::vector<cv::Point> pts;
  constexpr int kShift = 4;
  for (int v = kRoiTop - 12; v <= kH + 8; ++v)
    pts.push_back(cv::Point(static_cast<int>(std::lround(x(v) * (1 << kShift))), v << kShift));
  cv::polylines(img, pts, false, kWhite, 8, cv::LINE_8, kShift);
  return img;
}

/// Band boundaries and mid rows of the default partitions (32, 42, 42 rows, top to bottom).
std::vector<double> partitionRows() {
  return {172, 188, 203, 204, 225, 245, 246, 267, 287};
}

MhtParams curveParams() {
  // The curve turns ~19 deg over the ROI: grouping must admit that (with 5 deg it splits into
  // several lanes, each with its own polyline).
  MhtParams p;
  p.group_theta_deg = 25;
  p.group_r_px = 60;
  p.max_lanes = 1;
  return p;
}

TEST(MhtPolyline, FollowsACurvedMarking) {
  const Parabola x;
  const cv::Mat img = curvedRoad(x);
  const LaneResult r = detectLanesMht(img, curveParams());
  ASSERT_EQ(r.lanes.size(), 1u);
  ASSERT_EQ(r.polylines.size(), 1u);
  const auto& poly = r.polylines[0];
  ASSERT_GE(poly.size(), 4u);
  for (size_t i = 1; i < poly.size(); ++i) EXPECT_LT(poly[i].y, poly[i - 1].y);  // near to far
  EXPECT_NEAR(poly.front().y, kH - 0.5, 1.0);
  EXPECT_NEAR(poly.back().y, kRoiTop - 0.5, 1.0);
  const PolarFrame g = thesisReference(kW, kH);
  double worst_poly = 0, worst_line_far = 0;
  for (double v : partitionRows()) {
    const double e = std::abs(polylineColumn(poly, v) - x(v));
    EXPECT_LE(e, 2.5) << "row " << v;
    worst_poly = std::max(worst_poly, e);
    if (v < kRoiTop + 32)
      worst_line_far = std::max(worst_line_far, std::abs(columnAtRow(r.lanes[0], g, v) - x(v)));
  }
  EXPECT_GT(worst_line_far, 4.0);
  EXPECT_GT(worst_line_far, 2 * worst_poly);
}

TEST(MhtPolyline, QuadraticFitFollowsTheCurve) {
  const Parabola x;
  MhtParams p = curveParams();
  p.fit_polynomial = true;
  const LaneResult r = detectLanesMht(curvedRoad(x), p);
  ASSERT_EQ(r.polylines.size(), 1u);
  for (double v : partitionRows())
    EXPECT_LE(std::abs(polylineColumn(r.polylines[0], v) - x(v)), 2.0) << "row " << v;
  // The fit changes only the polyline.
  const LaneResult plain = detectLanesMht(curvedRoad(x), curveParams());
  EXPECT_DOUBLE_EQ(r.lanes[0].r, plain.lanes[0].r);
  EXPECT_DOUBLE_EQ(r.lanes[0].theta_deg, plain.lanes[0].theta_deg);
  EXPECT_EQ(r.polylines[0].size(), plain.polylines[0].size());
}

TEST(MhtPolyline, StraightMarkingsGiveStraightPolylines) {
  std::vector<PolarLine> truth;
  const cv::Mat img = roadImage(truth, {480, 130, -200}, {kWhite, kWhite, kWhite});
  const LaneResult r = detectLanesMht(img);
  ASSERT_EQ(r.lanes.size(), 3u);
  ASSERT_EQ(r.polylines.size(), 3u);
  const PolarFrame g = thesisReference(kW, kH);
  for (size_t i = 0; i < r.lanes.size(); ++i) {
    ASSERT_GE(r.polylines[i].size(), 2u);
    for (const cv::Point2d& q : r.polylines[i]) {
      EXPECT_GE(q.y, kRoiTop - 0.5 - 1e-9);
      EXPECT_LE(q.y, kH - 0.5 + 1e-9);
      EXPECT_NEAR(q.x, columnAtRow(r.lanes[i], g, q.y), 2.0);
    }
  }
  EXPECT_TRUE(detectLanesMht(asphalt()).polylines.empty());
}

TEST(MhtPolyline, ClassicalPolylinesAreItsLines) {
  std::vector<PolarLine> truth;
  const cv::Mat img = roadImage(truth, {480, 130, -200}, {kWhite, kWhite, kWhite});
  expectLinePolylines(detectLanesClassical(img));
}

}  // namespace
}  // namespace ades::pipeline
