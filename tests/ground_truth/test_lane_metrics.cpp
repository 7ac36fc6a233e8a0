#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>

#include "ades/ground_truth/lane_metrics.hpp"
#include "ades/pipeline/frame.hpp"

namespace ades::ground_truth {
namespace {

constexpr int kW = pipeline::kFrameWidth;
constexpr int kH = pipeline::kFrameHeight;

/// A lane x = x0 + slope * (v - v0) on every row.
TusimpleLane laneAt(const std::vector<int>& rows, double x0, double slope = 0.0) {
  TusimpleLane xs;
  for (int v : rows) xs.push_back(int(std::lround(x0 + slope * (v - rows.front()))));
  return xs;
}

TusimpleLane shifted(TusimpleLane xs, int dx) {
  for (int& x : xs)
    if (x >= 0) x += dx;
  return xs;
}

TEST(LaneMetrics, HSamplesScaleTusimpleRows) {
  const auto rows = tusimpleHSamples(kH);
  ASSERT_EQ(rows.size(), 29u);
  EXPECT_EQ(rows.front(), kH - pipeline::kLaneRoiRows);  // 172, the ROI's top row
  EXPECT_EQ(rows.back(), 284);
  for (size_t i = 1; i < rows.size(); ++i) EXPECT_EQ(rows[i] - rows[i - 1], 4);
  // At TuSimple's own size and road rows: 160..710 step 10.
  const auto ts = tusimpleHSamples(720, 560);
  ASSERT_EQ(ts.size(), 56u);
  EXPECT_EQ(ts.front(), 160);
  EXPECT_EQ(ts.back(), 710);
}

TEST(LaneMetrics, PolylineToTusimpleXs) {
  const std::vector<int> rows = {100, 110, 120, 130, 140};
  // Near to far, covering rows 105..135 only.
  const LanePolyline lane = {{50, 135}, {60, 125}, {80, 105}};
  const auto xs = tusimpleLaneXs(lane, rows, kW);
  EXPECT_EQ(xs, (TusimpleLane{-2, 75, 65, 55, -2}));
  // Off the frame's columns: absent.
  EXPECT_EQ(tusimpleLaneXs({{-30, 140}, {-10, 100}}, rows, kW), TusimpleLane(5, -2));
  // Lanes on no row are left out of the TuSimple list.
  EXPECT_EQ(tusimpleLanes({lane, {{10, 10}, {20, 20}}}, rows, kW).size(), 1u);
}

TEST(LaneMetrics, LanesFromVerticalLine) {
  // theta 0: X = r, so column 256 + 50 on every row.
  const auto lanes = lanesFromLines({{50.0, 0.0, 1.0}}, {kW, kH});
  ASSERT_EQ(lanes.size(), 1u);
  ASSERT_EQ(lanes[0].size(), 2u);
  EXPECT_NEAR(lanes[0][0].y, kH - 1, 1e-9);  // near end first
  EXPECT_NEAR(lanes[0][1].y, kH - pipeline::kLaneRoiRows, 1e-9);
  const auto rows = tusimpleHSamples(kH);
  EXPECT_EQ(tusimpleLaneXs(lanes[0], rows, kW), TusimpleLane(rows.size(), 306));
}

TEST(LaneMetrics, LanesFromSlantedLine) {
  const pipeline::PolarLine line{60.0, 40.0, 1.0};
  const auto lanes = lanesFromLines({line, {1000.0, 90.0, 1.0}}, {kW, kH});
  ASSERT_EQ(lanes.size(), 1u);  // the second line (Y = 1000) misses the ROI
  const auto ref = pipeline::thesisReference(kW, kH);
  for (const auto& p : lanes[0]) EXPECT_NEAR(p.x, pipeline::columnAtRow(line, ref, p.y), 1e-9);
  EXPECT_GT(lanes[0][0].y, lanes[0][1].y);
  const auto rows = tusimpleHSamples(kH);
  const auto xs = tusimpleLaneXs(lanes[0], rows, kW);
  for (size_t i = 0; i < rows.size(); ++i) {
    const double x = pipeline::columnAtRow(line, ref, rows[i]);
    if (x >= 0 && x <= kW - 1)
      EXPECT_EQ(xs[i], std::lround(x)) << rows[i];
    else
      EXPECT_EQ(xs[i], kTusimpleAbsent) << rows[i];
  }
}

TEST(LaneMetrics, TusimpleIdentical) {
  const auto rows = tusimpleHSamples(kH);
  const std::vector<TusimpleLane> gt = {laneAt(rows, 100, -1.5), laneAt(rows, 300, 1.2)};
  const auto s = scoreTusimple(gt, gt, rows, kW);
  EXPECT_DOUBLE_EQ(s.accuracy, 1.0);
  EXPECT_DOUBLE_EQ(s.fp, 0.0);
  EXPECT_DOUBLE_EQ(s.fn, 0.0);
}

TEST(LaneMetrics, TusimpleScaledThreshold) {
  // 20 px at 1280 -> 8 px at 512 for a vertical lane; |dx| < thresh is a hit.
  const auto rows = tusimpleHSamples(kH);
  const std::vector<TusimpleLane> gt = {laneAt(rows, 200)};
  EXPECT_DOUBLE_EQ(scoreTusimple({shifted(gt[0], 7)}, gt, rows, kW).accuracy, 1.0);
  const auto miss = scoreTusimple({shifted(gt[0], 8)}, gt, rows, kW);
  EXPECT_DOUBLE_EQ(miss.accuracy, 0.0);
  EXPECT_DOUBLE_EQ(miss.fn, 1.0);
  EXPECT_DOUBLE_EQ(miss.fp, 1.0);
  // At TuSimple's width the threshold is 20 px.
  EXPECT_DOUBLE_EQ(scoreTusimple({shifted(gt[0], 19)}, gt, rows, 1280).accuracy, 1.0);
  EXPECT_DOUBLE_EQ(scoreTusimple({shifted(gt[0], 20)}, gt, rows, 1280).accuracy, 0.0);
}

TEST(LaneMetrics, TusimpleThresholdCosineCorrected) {
  // Slope dx/dy = 1: angle 45 deg, threshold 8 / cos(45) = 11.3 px.
  const auto rows = tusimpleHSamples(kH);
  const std::vector<TusimpleLane> gt = {laneAt(rows, 100, 1.0)};
  EXPECT_NEAR(tusimpleLaneAngle(gt[0], rows), M_PI / 4, 1e-12);
  EXPECT_DOUBLE_EQ(scoreTusimple({shifted(gt[0], 11)}, gt, rows, kW).accuracy, 1.0);
  EXPECT_DOUBLE_EQ(scoreTusimple({shifted(gt[0], 12)}, gt, rows, kW).accuracy, 0.0);
  // Partly within: 24 of 29 rows (0.83) is below pt_thresh, so a miss.
  TusimpleLane part = shifted(gt[0], 5);
  for (size_t i = 0; i < 5; ++i) part[i] += 20;
  const auto s = scoreTusimple({part}, gt, rows, kW);
  EXPECT_NEAR(s.accuracy, 24.0 / 29.0, 1e-12);
  EXPECT_DOUBLE_EQ(s.fn, 1.0);
}

TEST(LaneMetrics, TusimpleMissingAndExtraLanes) {
  const auto rows = tusimpleHSamples(kH);
  const std::vector<TusimpleLane> gt = {laneAt(rows, 100), laneAt(rows, 200), laneAt(rows, 300)};
  const auto missing = scoreTusimple({gt[0], gt[2]}, gt, rows, kW);
  EXPECT_NEAR(missing.accuracy, 2.0 / 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(missing.fp, 0.0);
  EXPECT_NEAR(missing.fn, 1.0 / 3.0, 1e-12);
  const auto extra = scoreTusimple({gt[0], gt[1], gt[2], laneAt(rows, 450)}, gt, rows, kW);
  EXPECT_DOUBLE_EQ(extra.accuracy, 1.0);
  EXPECT_DOUBLE_EQ(extra.fp, 0.25);
  EXPECT_DOUBLE_EQ(extra.fn, 0.0);
  // No predictions: fp is 0 by definition.
  const auto none = scoreTusimple({}, gt, rows, kW);
  EXPECT_DOUBLE_EQ(none.accuracy, 0.0);
  EXPECT_DOUBLE_EQ(none.fp, 0.0);
  EXPECT_DOUBLE_EQ(none.fn, 1.0);
}

TEST(LaneMetrics, TusimpleTooManyPredictions) {
  const auto rows = tusimpleHSamples(kH);
  const std::vector<TusimpleLane> gt = {laneAt(rows, 100)};
  // gt + 2 is still scored; gt + 3 gives (0, 0, 1).
  const auto ok = scoreTusimple({gt[0], laneAt(rows, 200), laneAt(rows, 300)}, gt, rows, kW);
  EXPECT_DOUBLE_EQ(ok.accuracy, 1.0);
  EXPECT_NEAR(ok.fp, 2.0 / 3.0, 1e-12);
  const auto s =
      scoreTusimple({gt[0], laneAt(rows, 200), laneAt(rows, 300), laneAt(rows, 400)}, gt, rows, kW);
  EXPECT_DOUBLE_EQ(s.accuracy, 0.0);
  EXPECT_DOUBLE_EQ(s.fp, 0.0);
  EXPECT_DOUBLE_EQ(s.fn, 1.0);
  // So does a run time above 200 ms.
  EXPECT_DOUBLE_EQ(scoreTusimple(gt, gt, rows, kW, 201.0).fn, 1.0);
}

TEST(LaneMetrics, TusimpleMoreThanFourGroundTruthLanes) {
  // Five lanes, four found: the lowest accuracy and one miss are forgiven.
  const auto rows = tusimpleHSamples(kH);
  std::vector<TusimpleLane> gt;
  for (int k = 0; k < 5; ++k) gt.push_back(laneAt(rows, 50 + 100 * k));
  const auto s = scoreTusimple({gt[0], gt[1], gt[2], gt[3]}, gt, rows, kW);
  EXPECT_DOUBLE_EQ(s.accuracy, 1.0);
  EXPECT_DOUBLE_EQ(s.fp, 0.0);
  EXPECT_DOUBLE_EQ(s.fn, 0.0);
}

TEST(LaneMetrics, TusimpleAbsentRows) {
  const auto rows = tusimpleHSamples(kH);
  // Ground truth on the near 15 rows only; absent rows count as right where both are absent.
  TusimpleLane gt = laneAt(rows, 250);
  std::fill(gt.begin(), gt.begin() + 14, kTusimpleAbsent);
  EXPECT_DOUBLE_EQ(scoreTusimple({gt}, {gt}, rows, kW).accuracy, 1.0);
  // The angle uses the present rows only.
  EXPECT_DOUBLE_EQ(tusimpleLaneAngle(gt, rows), 0.0);
  // A prediction over every row is wrong where the ground truth is absent: 15 / 29 < 0.85.
  const auto s = scoreTusimple({laneAt(rows, 250)}, {gt}, rows, kW);
  EXPECT_NEAR(s.accuracy, 15.0 / 29.0, 1e-12);
  EXPECT_DOUBLE_EQ(s.fn, 1.0);
  // A lane of the wrong length is lane.py's "Format of lanes error".
  EXPECT_THROW(scoreTusimple({TusimpleLane(3, 1)}, {gt}, rows, kW), std::invalid_argument);
}

TEST(LaneMetrics, TusimpleTotalsAverageOverFrames) {
  TusimpleTotals t;
  EXPECT_TRUE(std::isnan(t.accuracy()));
  t.add({1.0, 0.0, 0.0});
  t.add({0.5, 0.5, 0.25});
  t.add({0.0, 0.0, 1.0});
  EXPECT_DOUBLE_EQ(t.accuracy(), 0.5);
  EXPECT_DOUBLE_EQ(t.fp(), 0.5 / 3);
  EXPECT_DOUBLE_EQ(t.fn(), 1.25 / 3);
}

TEST(LaneMetrics, TusimpleJsonRoundTrip) {
  const std::vector<int> rows = {172, 176, 180};
  const std::vector<std::vector<int>> lanes = {{10, 12, -2}, {-2, 300, 301}};
  const std::string line = tusimpleJsonLine(lanes, rows, "clips/a/20.jpg", 12.5);
  EXPECT_EQ(line, R"({"lanes":[[10,12,-2],[-2,300,301]],"h_samples":[172,176,180],)"
                  R"("raw_file":"clips/a/20.jpg","run_time":12.5})");
  const auto r = parseTusimpleJsonLine(line, "pred.json", 1);
  EXPECT_EQ(r.lanes, lanes);
  EXPECT_EQ(r.h_samples, rows);
  EXPECT_EQ(r.raw_file, "clips/a/20.jpg");
  EXPECT_DOUBLE_EQ(r.run_time_ms, 12.5);
  const auto label = parseTusimpleJsonLine(tusimpleJsonLine(lanes, rows, "x.jpg"), "gt.json", 2);
  EXPECT_DOUBLE_EQ(label.run_time_ms, -1.0);
  EXPECT_EQ(tusimpleJsonLine(lanes, rows, "x.jpg").find("run_time"), std::string::npos);
}

void expectParseError(const std::string& text, const std::string& expected) {
  try {
    parseTusimpleJsonLine(text, "test.json", 7);
    FAIL() << "no error for " << text;
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
  }
}

TEST(LaneMetrics, TusimpleJsonBadLines) {
  expectParseError(R"({"lanes":[[1,2]],"h_samples":[1,2]})", "test.json:7: field 'raw_file'");
  expectParseError(R"({"lanes":[[1,"a"]],"h_samples":[1,2],"raw_file":"f"})",
                   "test.json:7: field 'lanes[0][1]': not a number");
  expectParseError(R"({"lanes":[[1,2],[3]],"h_samples":[1,2],"raw_file":"f"})",
                   "test.json:7: field 'lanes[1]'");
  expectParseError(R"({"lanes":[],"h_samples":5,"raw_file":"f"})",
                   "test.json:7: field 'h_samples'");
  expectParseError(R"({"lanes":[],"h_samples":[],"raw_file":3})", "test.json:7: field 'raw_file'");
  expectParseError(R"({"lanes":[],"h_samples":[],"raw_file":"f","run_time":"x"})",
                   "test.json:7: field 'run_time'");
  expectParseError(R"({"lanes":[)", "test.json:7:");
}

TEST(LaneMetrics, CulaneLaneWidth) {
  EXPECT_EQ(culaneLaneWidthPx(1640), 30);
  EXPECT_EQ(culaneLaneWidthPx(kW), 9);  // 9.37 rounded
  EXPECT_EQ(culaneLaneWidthPx(10), 1);
}

LanePolyline vertical(double x) {
  return {{x, double(kH - 1)}, {x, double(kH - 100)}};
}

TEST(LaneMetrics, CulaneIdentical) {
  const std::vector<LanePolyline> gt = {vertical(100), {{300, 287}, {350, 200}, {380, 172}}};
  const auto s = scoreCulane(gt, gt, {kW, kH});
  EXPECT_EQ(s.tp, 2);
  EXPECT_EQ(s.fp, 0);
  EXPECT_EQ(s.fn, 0);
  EXPECT_DOUBLE_EQ(s.iou[0][0], 1.0);
  CulaneTotals t;
  t.add(s);
  EXPECT_DOUBLE_EQ(t.f1(), 1.0);
}

TEST(LaneMetrics, CulaneShiftedBeyondWidth) {
  const auto s = scoreCulane({vertical(120)}, {vertical(100)}, {kW, kH});
  EXPECT_DOUBLE_EQ(s.iou[0][0], 0.0);
  EXPECT_EQ(s.tp, 0);
  EXPECT_EQ(s.fp, 1);
  EXPECT_EQ(s.fn, 1);
  CulaneTotals t;
  t.add(s);
  EXPECT_DOUBLE_EQ(t.f1(), 0.0);
  EXPECT_DOUBLE_EQ(t.precision(), 0.0);
  // Within the width: overlap (9 - 2) / (9 + 2) of the columns, above 0.5.
  EXPECT_EQ(scoreCulane({vertical(102)}, {vertical(100)}, {kW, kH}).tp, 1);
}

TEST(LaneMetrics, CulaneEmptyAndDegenerate) {
  EXPECT_EQ(scoreCulane({vertical(100)}, {}, {kW, kH}).fp, 1);
  EXPECT_EQ(scoreCulane({}, {vertical(100)}, {kW, kH}).fn, 1);
  // A lane of one point has IoU 0, as in CULane.
  const auto s = scoreCulane({{{100, 280}}}, {vertical(100)}, {kW, kH});
  EXPECT_EQ(s.tp, 0);
  EXPECT_TRUE(std::isnan(CulaneTotals{}.f1()));
}

TEST(LaneMetrics, HungarianBeatsGreedy) {
  // Greedy takes the 0.9 pair and is left with 0.1; the optimum pairs 0-1 and 1-0 (1.6).
  EXPECT_EQ(maxWeightAssignment({{0.9, 0.8}, {0.8, 0.1}}), (std::vector<int>{1, 0}));
  // Rectangular both ways.
  EXPECT_EQ(maxWeightAssignment({{0.1, 0.9, 0.2}, {0.0, 0.95, 0.8}}), (std::vector<int>{1, 2}));
  EXPECT_EQ(maxWeightAssignment({{0.5}, {0.7}, {0.2}}), (std::vector<int>{-1, 0, -1}));
  EXPECT_TRUE(maxWeightAssignment({}).empty());
}

TEST(LaneMetrics, HungarianIsOptimal) {
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 1 + trial % 6, m = 1 + (trial / 6) % 6;
    std::vector<std::vector<double>> w(n, std::vector<double>(m));
    for (auto& r : w)
      for (double& x : r) x = u(rng);
    const auto a = maxWeightAssignment(w);
    double got = 0;
    int pairs = 0;
    std::vector<bool> used(m, false);
    for (int i = 0; i < n; ++i)
      if (a[i] >= 0) {
        ASSERT_FALSE(used[a[i]]);
        used[a[i]] = true;
        got += w[i][a[i]];
        ++pairs;
      }
    EXPECT_EQ(pairs, std::min(n, m));
    // Brute force over the permutations of the longer side.
    const int k = std::max(n, m);
    std::vector<int> perm(k);
    std::iota(perm.begin(), perm.end(), 0);
    double best = -1;
    do {
      double sum = 0;
      for (int i = 0; i < std::min(n, m); ++i) sum += n <= m ? w[i][perm[i]] : w[perm[i]][i];
      best = std::max(best, sum);
    } while (std::next_permutation(perm.begin(), perm.end()));
    EXPECT_NEAR(got, best, 1e-9) << "trial " << trial;
  }
}

TEST(LaneMetrics, CulaneUsesOptimalMatching) {
  // At CULane's own width (30 px lanes): gt A at 0 and B at +10, predictions P1 at +3 and P2 at
  // -6 (offsets from column 800). P1-A has the largest IoU, but taking it leaves P2-B below 0.5;
  // the largest summed IoU pairs P1-B and P2-A, both above 0.5.
  const cv::Size frame(1640, 590);
  auto lane = [](double dx) { return LanePolyline{{800 + dx, 589}, {800 + dx, 300}}; };
  const auto s = scoreCulane({lane(3), lane(-6)}, {lane(0), lane(10)}, frame);
  EXPECT_GT(s.iou[0][0], s.iou[1][0]);  // greedy's first pick: A-P1
  EXPECT_LT(s.iou[1][1], 0.5);
  EXPECT_EQ(s.tp, 2);
  ASSERT_EQ(s.matches.size(), 2u);
  EXPECT_EQ(s.matches[0], std::make_pair(0, 1));
  EXPECT_EQ(s.matches[1], std::make_pair(1, 0));
}

TEST(LaneMetrics, LateralError) {
  const LanePolyline gt = {{100, 287}, {140, 187}};
  const LanePolyline pred = {{110, 287}, {130, 187}};
  // Row 237: gt at 120, prediction at 120; row 287: +10 px.
  EXPECT_NEAR(lateralErrorAt(gt, pred, 237, 20.0), 0.0, 1e-12);
  EXPECT_NEAR(lateralErrorAt(gt, pred, 287, 20.0), 0.5, 1e-12);
  EXPECT_NEAR(laneXAtRow(gt, 212), 130.0, 1e-12);
  EXPECT_TRUE(std::isnan(lateralErrorAt(gt, pred, 150, 20.0)));
}

/// Image polyline of the ground line y = y_m (z = 0) from x = 4 m to x = x_far_m, camera at
/// the origin looking along +x, 1.25 m up, pitched 3 deg (the default mount).
LanePolyline groundLine(const sim::PinholeCamera& cam, double y_m, double x_far_m = 60.0) {
  LanePolyline out;
  for (double x = 4.0; x <= x_far_m; x += 0.5) {
    const auto uv = cam.project({x, y_m, 0.0});
    if (uv) out.push_back({uv->x(), uv->y()});
  }
  return out;
}

TEST(LaneMetrics, LateralErrorMetresOnTheGroundPlane) {
  sim::PinholeCamera cam;
  cam.setPose({0, 0, 1.25}, 0.0, 3.0 * M_PI / 180.0);
  // Ground truth 1.75 m to the right, prediction 0.10 m further right: +0.10 m at any distance
  // (a pixel offset would shrink with distance; metres must not).
  const LanePolyline gt = groundLine(cam, -1.75), pred = groundLine(cam, -1.85);
  EXPECT_NEAR(lateralErrorMetres(gt, pred, 10.0, cam, 0.0), 0.10, 1e-3);
  EXPECT_NEAR(lateralErrorMetres(gt, pred, 20.0, cam, 0.0), 0.10, 1e-3);
  EXPECT_NEAR(lateralErrorMetres(pred, gt, 20.0, cam, 0.0), -0.10, 1e-3);
  // A left boundary predicted 0.3 m too far left: -0.3 m.
  EXPECT_NEAR(lateralErrorMetres(groundLine(cam, 1.75), groundLine(cam, 2.05), 10.0, cam, 0.0),
              -0.30, 1e-3);
  // The ground truth ends at 15 m: nothing at 20 m. A prediction that stops at 8 m: nothing at 10.
  EXPECT_TRUE(std::isnan(lateralErrorMetres(groundLine(cam, -1.75, 15.0), pred, 20.0, cam, 0.0)));
  EXPECT_TRUE(std::isnan(lateralErrorMetres(gt, groundLine(cam, -1.85, 8.0), 10.0, cam, 0.0)));
}

TEST(LaneMetrics, AbsErrorSummary) {
  const AbsErrorSummary s = summarizeAbsErrors({-3.0, 1.0, 2.0, NAN});
  EXPECT_EQ(s.n, 3);
  EXPECT_DOUBLE_EQ(s.median, 2.0);
  EXPECT_DOUBLE_EQ(s.p95, 2.9);  // 2 + 0.9 x (3 - 2)
  const AbsErrorSummary e = summarizeAbsErrors({});
  EXPECT_EQ(e.n, 0);
  EXPECT_TRUE(std::isnan(e.median) && std::isnan(e.p95));
}

TEST(LaneMetrics, GroundTruthPolylines) {
  LaneBoundaryGt g;
  g.image_polyline = {{100, 287}, {110, 200}};
  const auto lanes = lanesFromGroundTruth({g});
  ASSERT_EQ(lanes.size(), 1u);
  EXPECT_EQ(lanes[0], g.image_polyline);
}

}  // namespace
}  // namespace ades::ground_truth
