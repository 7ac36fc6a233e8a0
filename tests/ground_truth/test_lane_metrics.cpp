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

TEST(LaneMetrics, FullHSamplesAreTusimpleRowsScaled) {
  // TuSimple's own rows, 160..710 step 10 of 720, up to the horizon.
  const auto ts = tusimpleFullHSamples(720);
  ASSERT_EQ(ts.size(), 56u);
  for (size_t i = 0; i < ts.size(); ++i) EXPECT_EQ(ts[i], 160 + 10 * int(i));
  // At 288 rows: round(r * 0.4) = 64, 68, ..., 284, far above the ROI's top row 172.
  const auto rows = tusimpleFullHSamples(kH);
  ASSERT_EQ(rows.size(), 56u);
  for (size_t i = 0; i < rows.size(); ++i) EXPECT_EQ(rows[i], 64 + 4 * int(i));
  // The ROI rows are its bottom 29.
  const auto roi = tusimpleHSamples(kH);
  EXPECT_EQ(std::vector<int>(rows.end() - long(roi.size()), rows.end()), roi);
  // Rounded, not truncated: 1080 rows give 240, 255, ..., 1065 and 540 rows 120, ..., 533.
  EXPECT_EQ(tusimpleFullHSamples(1080).back(), 1065);
  EXPECT_EQ(tusimpleFullHSamples(540)[1], 128);  // 170 * 0.75 = 127.5
  EXPECT_EQ(tusimpleFullHSamples(540).back(), 533);
}

// A lane labelled up to row 100 and a prediction of it that stops at the ROI's top (row 172):
// right on every ROI row, so it matches there; on TuSimple's full rows it is absent on the 18
// rows 100..168 where the label has the lane, 38 of 56 rows right (0.68 < 0.85), a miss.
TEST(LaneMetrics, RoiOnlyPredictionMissesALaneLabelledToTheHorizon) {
  const LanePolyline label = {{200.0, 287.0}, {248.0, 100.0}};
  const double x_at_172 = 200.0 + 48.0 * (287.0 - 172.0) / 187.0;
  const LanePolyline roi_only = {{200.0, 287.0}, {x_at_172, 172.0}};
  const auto full_rows = tusimpleFullHSamples(kH), roi_rows = tusimpleHSamples(kH);
  const auto score = [&](const std::vector<int>& rows, const LanePolyline& pred) {
    return scoreTusimple(tusimpleLanes({pred}, rows, kW), tusimpleLanes({label}, rows, kW), rows,
                         kW);
  };
  const TusimpleFrameScore on_roi = score(roi_rows, roi_only);
  EXPECT_DOUBLE_EQ(on_roi.accuracy, 1.0);
  EXPECT_DOUBLE_EQ(on_roi.fn, 0.0);
  const TusimpleFrameScore on_full = score(full_rows, roi_only);
  EXPECT_NEAR(on_full.accuracy, 38.0 / 56.0, 1e-12);
  EXPECT_DOUBLE_EQ(on_full.fn, 1.0);
  EXPECT_DOUBLE_EQ(on_full.fp, 1.0);
  // The whole lane matches on the full rows.
  EXPECT_DOUBLE_EQ(score(full_rows, label).accuracy, 1.0);
  // The scorer gives the same on the full rows.
  LaneFrameScorer scorer({kW, kH}, full_rows);
  scorer.setGroundTruth({label});
  const TusimpleFrameScore s = scorer.scoreTusimple(tusimpleLanes({roi_only}, full_rows, kW));
  EXPECT_EQ(s.accuracy, on_full.accuracy);
  EXPECT_EQ(s.fn, on_full.fn);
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

// ---------------------------------------------------------------------------------------------
// The per-frame scorer and the rewritten free functions against the straightforward
// implementations they replace, on random lanes: every value must be the same double.

/// scoreCulane() as first written: a full-frame mask per lane, full-frame IoU per pair.
CulaneFrameScore referenceCulane(const std::vector<LanePolyline>& pred,
                                 const std::vector<LanePolyline>& gt, cv::Size frame,
                                 const CulaneParams& p = {}) {
  const int width_px = p.width_px > 0 ? p.width_px : culaneLaneWidthPx(frame.width);
  CulaneFrameScore s;
  s.iou.assign(gt.size(), std::vector<double>(pred.size(), 0.0));
  std::vector<cv::Mat> pred_masks;
  for (const auto& d : pred) pred_masks.push_back(culaneLaneMask(d, frame, width_px));
  for (size_t g = 0; g < gt.size(); ++g) {
    if (gt[g].size() < 2) continue;
    const cv::Mat gm = culaneLaneMask(gt[g], frame, width_px);
    for (size_t d = 0; d < pred.size(); ++d)
      if (pred[d].size() >= 2) s.iou[g][d] = maskIou(gm, pred_masks[d]);
  }
  const std::vector<int> assign = maxWeightAssignment(s.iou);
  for (size_t g = 0; g < gt.size(); ++g)
    if (assign[g] >= 0 && s.iou[g][size_t(assign[g])] > p.iou_threshold)
      s.matches.emplace_back(int(g), assign[g]);
  s.tp = int(s.matches.size());
  s.fp = int(pred.size()) - s.tp;
  s.fn = int(gt.size()) - s.tp;
  return s;
}

/// scoreTusimple() as first written.
TusimpleFrameScore referenceTusimple(const std::vector<TusimpleLane>& pred,
                                     const std::vector<TusimpleLane>& gt,
                                     const std::vector<int>& h_samples, int frame_width,
                                     double run_time_ms = 0.0, const TusimpleParams& p = {}) {
  if (run_time_ms > p.max_run_time_ms || gt.size() + 2 < pred.size()) return {0.0, 0.0, 1.0};
  const double base = p.pixel_thresh_px * frame_width / double(TusimpleParams::kTusimpleWidthPx);
  std::vector<double> line_accs;
  double fn = 0, matched = 0;
  for (const auto& g : gt) {
    const double thresh = base / std::cos(tusimpleLaneAngle(g, h_samples));
    double max_acc = 0.0;
    for (const auto& d : pred) max_acc = std::max(max_acc, tusimpleLineAccuracy(d, g, thresh));
    if (max_acc < p.pt_thresh)
      fn += 1;
    else
      matched += 1;
    line_accs.push_back(max_acc);
  }
  const double fp = double(pred.size()) - matched;
  if (gt.size() > 4 && fn > 0) fn -= 1;
  double s = 0;
  for (double a : line_accs) s += a;
  if (gt.size() > 4) s -= *std::min_element(line_accs.begin(), line_accs.end());
  const double denom = std::max(std::min(4.0, double(gt.size())), 1.0);
  return {s / denom, pred.empty() ? 0.0 : fp / double(pred.size()), fn / denom};
}

/// lateralErrorMetres() as first written (each vertex back-projected twice).
double referenceLateralMetres(const LanePolyline& gt, const LanePolyline& pred, double distance_m,
                              const sim::PinholeCamera& camera, double ground_z) {
  const Eigen::Vector3d cam = camera.position();
  Eigen::Vector3d fwd = camera.pixelRay({camera.cx(), camera.cy()});
  fwd.z() = 0;
  if (fwd.norm() < 1e-9) return NAN;
  fwd.normalize();
  const Eigen::Vector3d right = fwd.cross(Eigen::Vector3d::UnitZ());
  auto ground = [&](const cv::Point2d& q) { return camera.pixelToGround({q.x, q.y}, ground_z); };
  auto ahead = [&](const Eigen::Vector3d& w) { return (w - cam).dot(fwd); };
  for (size_t i = 0; i + 1 < gt.size(); ++i) {
    const auto a = ground(gt[i]), b = ground(gt[i + 1]);
    if (!a || !b) continue;
    const double fa = ahead(*a), fb = ahead(*b);
    if ((fa - distance_m) * (fb - distance_m) > 0 || fa == fb) continue;
    const double t = (distance_m - fa) / (fb - fa);
    const auto at = camera.project(*a + t * (*b - *a));
    if (!at) return NAN;
    const double v = at->y();
    const double u_pred = laneXAtRow(pred, v);
    if (!std::isfinite(u_pred)) return NAN;
    const auto p = ground({u_pred, v});
    if (!p) return NAN;
    return (*p - (*a + t * (*b - *a))).dot(right);
  }
  return NAN;
}

/// Random lanes of every kind the metrics meet: straight and curved lanes across the ROI,
/// lanes running out of the frame (some far out), degenerate ones (empty, one vertex, all
/// vertices in one pixel), dense ground-truth-like polylines with repeated pixels, horizontal
/// and back-and-forth pieces, and noisy copies of reference lanes so that pairs match.
class LaneGen {
 public:
  LaneGen(unsigned seed, cv::Size frame) : rng_(seed), frame_(frame) {}

  double uni(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng_); }
  int pick(int a, int b) { return std::uniform_int_distribution<int>(a, b)(rng_); }

  LanePolyline lane() {
    const double w = frame_.width, h = frame_.height;
    const double v_near = uni(0.6 * h, h + 0.2 * h), v_far = uni(0.3 * h, v_near);
    switch (pick(0, 9)) {
      case 0:  // straight, near end first
        return {{uni(-0.2 * w, 1.2 * w), v_near}, {uni(-0.2 * w, 1.2 * w), v_far}};
      case 1:
      case 2: {  // curve x = c0 + c1 t + c2 t^2 with 2..250 vertices
        const int n = pick(2, 250);
        const double c0 = uni(-0.1 * w, 1.1 * w), c1 = uni(-1.5, 1.5) * (v_near - v_far),
                     c2 = uni(-0.5, 0.5) * w;
        LanePolyline l;
        for (int k = 0; k < n; ++k) {
          const double t = double(k) / (n - 1);
          // Dense far end as projected ground truth: the rows bunch up toward the horizon.
          const double tv = 1.0 - (1.0 - t) * (1.0 - t);
          l.push_back({c0 + c1 * t + c2 * t * t, v_near + (v_far - v_near) * tv});
        }
        return l;
      }
      case 3:  // out of the frame, some far out (int limits of the rounding are not reached)
        return {{uni(-3e4, 3e4), uni(-3e4, 3e4)},
                {uni(-0.5 * w, 1.5 * w), uni(-0.5 * h, 1.5 * h)},
                {uni(-3e4, 3e4), uni(-3e4, 3e4)}};
      case 4: {  // degenerate
        switch (pick(0, 2)) {
          case 0:
            return {};
          case 1:
            return {{uni(0, w), uni(0, h)}};
          default: {
            const cv::Point2d c(std::round(uni(0, w)), std::round(uni(0, h)));
            LanePolyline l;
            for (int k = pick(2, 6); k > 0; --k)
              l.push_back(c + cv::Point2d(uni(-0.4, 0.4), uni(-0.4, 0.4)));
            return l;
          }
        }
      }
      case 5: {  // random walk: horizontal steps, reversals, repeated pixels
        LanePolyline l = {{uni(0, w), uni(0, h)}};
        for (int k = pick(1, 30); k > 0; --k) {
          const double step = pick(0, 3) == 0 ? 0.0 : uni(-15, 15);
          l.push_back(l.back() + cv::Point2d(uni(-15, 15), pick(0, 2) == 0 ? 0.0 : step));
        }
        return l;
      }
      case 6: {  // near the frame's edges and corners
        const double x = pick(0, 1) ? uni(-6, 6) : w - 1 + uni(-6, 6);
        return {{x, uni(-6, h + 6)}, {x + uni(-20, 20), uni(-6, h + 6)}};
      }
      default: {  // a copy of a reference lane, shifted and jittered, some vertices dropped
        if (refs_.empty()) return {{uni(0, w), v_near}, {uni(0, w), v_far}};
        const LanePolyline& r = refs_[size_t(pick(0, int(refs_.size()) - 1))];
        const double dx = uni(-6, 6), dy = uni(-2, 2), jitter = uni(0, 1.5);
        LanePolyline l;
        for (const auto& q : r)
          if (pick(0, 4) != 0 || r.size() <= 2)
            l.push_back(q + cv::Point2d(dx + uni(-jitter, jitter), dy + uni(-jitter, jitter)));
        return l;
      }
    }
  }

  /// 0..max_n lanes; reference lanes are remembered for the copies.
  std::vector<LanePolyline> lanes(int max_n, bool remember) {
    std::vector<LanePolyline> out;
    for (int k = pick(0, max_n); k > 0; --k) out.push_back(lane());
    if (remember) refs_ = out;
    return out;
  }

 private:
  std::mt19937 rng_;
  cv::Size frame_;
  std::vector<LanePolyline> refs_;
};

void expectSameCulane(const CulaneFrameScore& got, const CulaneFrameScore& want,
                      const std::string& what) {
  ASSERT_EQ(got.iou.size(), want.iou.size()) << what;
  for (size_t g = 0; g < want.iou.size(); ++g) {
    ASSERT_EQ(got.iou[g].size(), want.iou[g].size()) << what;
    for (size_t d = 0; d < want.iou[g].size(); ++d)
      EXPECT_EQ(got.iou[g][d], want.iou[g][d]) << what << " gt " << g << " pred " << d;
  }
  EXPECT_EQ(got.matches, want.matches) << what;
  EXPECT_EQ(got.tp, want.tp) << what;
  EXPECT_EQ(got.fp, want.fp) << what;
  EXPECT_EQ(got.fn, want.fn) << what;
}

void expectSameTusimple(const TusimpleFrameScore& got, const TusimpleFrameScore& want,
                        const std::string& what) {
  EXPECT_EQ(got.accuracy, want.accuracy) << what;
  EXPECT_EQ(got.fp, want.fp) << what;
  EXPECT_EQ(got.fn, want.fn) << what;
}

struct ScorerCase {
  cv::Size frame;
  CulaneParams params;
  int frames;  ///< random frames scored
};

TEST(LaneFrameScorer, SameScoresAsFullFrameMasks) {
  const ScorerCase cases[] = {
      {{kW, kH}, {}, 250},       // the run's frames, 9 px lanes
      {{kW, kH}, {0.3, 2}, 80},  // even width
      {{kW, kH}, {0.5, 3}, 80},  // odd width
      {{64, 40}, {}, 200},       // 1 px lanes: thin cv::line
      {{1640, 590}, {}, 12},     // CULane's own frames, 30 px lanes
      {{300, 1}, {}, 50},        // one row
  };

  long matched_pairs = 0, nonzero_ious = 0;
  for (size_t c = 0; c < std::size(cases); ++c) {
    const ScorerCase& sc = cases[c];
    const std::vector<int> rows =
        tusimpleHSamples(sc.frame.height, std::min(sc.frame.height, pipeline::kLaneRoiRows));
    LaneGen gen(unsigned(100 + c), sc.frame);
    LaneFrameScorer scorer(sc.frame, rows, sc.params);  // kept across frames, as in a run
    EXPECT_EQ(scorer.laneWidthPx(),
              sc.params.width_px > 0 ? sc.params.width_px : culaneLaneWidthPx(sc.frame.width));
    for (int f = 0; f < sc.frames; ++f) {
      const std::vector<LanePolyline> gt = gen.lanes(6, true);
      scorer.setGroundTruth(gt);
      const auto gt_x = tusimpleLanes(gt, rows, sc.frame.width);
      EXPECT_EQ(scorer.gtTusimple(), gt_x);
      std::vector<LanePolyline> earlier;  // this frame's lanes of the methods so far
      for (int method = gen.pick(1, 4); method > 0; --method) {
        std::vector<LanePolyline> pred = gen.lanes(6, false);
        // Methods that report lanes another method (or the ground truth) has: a tracker
        // showing its detector's polylines.
        if (gen.pick(0, 2) == 0) {
          std::vector<LanePolyline> shared = earlier;
          shared.insert(shared.end(), gt.begin(), gt.end());
          for (const auto& l : shared)
            if (gen.pick(0, 1) == 0) pred.insert(pred.begin() + gen.pick(0, int(pred.size())), l);
        }
        earlier.insert(earlier.end(), pred.begin(), pred.end());
        const std::string what = "case " + std::to_string(c) + " frame " + std::to_string(f);
        const CulaneFrameScore want = referenceCulane(pred, gt, sc.frame, sc.params);
        expectSameCulane(scorer.scoreCulane(pred), want, what + " scorer");
        expectSameCulane(scoreCulane(pred, gt, sc.frame, sc.params), want, what + " free");
        matched_pairs += want.tp;
        for (const auto& r : want.iou)
          nonzero_ious += std::count_if(r.begin(), r.end(), [](double v) { return v > 0; });

        const auto pred_x = tusimpleLanes(pred, rows, sc.frame.width);
        const double run_ms = gen.pick(0, 9) == 0 ? 250.0 : 10.0;
        const TusimpleFrameScore tw = referenceTusimple(pred_x, gt_x, rows, sc.frame.width, run_ms);
        expectSameTusimple(scorer.scoreTusimple(pred_x, run_ms), tw, what + " scorer");
        expectSameTusimple(scoreTusimple(pred_x, gt_x, rows, sc.frame.width, run_ms), tw,
                           what + " free");
        if (::testing::Test::HasFailure()) return;  // one frame's report is enough
      }
    }
  }
  // The random lanes do exercise matches and partial overlaps, not only IoU 0.
  EXPECT_GT(matched_pairs, 300);
  EXPECT_GT(nonzero_ious, 1000);
}

TEST(LaneFrameScorer, TusimpleWithManyLanesAndOtherParams) {
  // Past 4 ground-truth lanes lane.py forgives one; a tighter threshold changes the matches.
  const auto rows = tusimpleHSamples(kH);
  LaneGen gen(7, {kW, kH});
  LaneFrameScorer scorer({kW, kH}, rows);
  TusimpleParams tight;
  tight.pixel_thresh_px = 8.0;
  tight.pt_thresh = 0.6;
  for (int f = 0; f < 300; ++f) {
    std::vector<LanePolyline> gt = gen.lanes(8, true);
    scorer.setGroundTruth(gt);
    const auto gt_x = tusimpleLanes(gt, rows, kW);
    const auto pred_x = tusimpleLanes(gen.lanes(9, false), rows, kW);
    for (const TusimpleParams& p : {TusimpleParams{}, tight}) {
      const auto want = referenceTusimple(pred_x, gt_x, rows, kW, 0.0, p);
      expectSameTusimple(scorer.scoreTusimple(pred_x, 0.0, p), want, "frame " + std::to_string(f));
      expectSameTusimple(scoreTusimple(pred_x, gt_x, rows, kW, 0.0, p), want, "free");
    }
  }
  // Lengths are still checked.
  EXPECT_THROW(scorer.scoreTusimple({TusimpleLane(3, 1)}), std::invalid_argument);
}

TEST(LaneFrameScorer, EmptyGroundTruthAndPredictions) {
  const auto rows = tusimpleHSamples(kH);
  LaneFrameScorer scorer({kW, kH}, rows);
  scorer.setGroundTruth({});
  EXPECT_TRUE(scorer.gtTusimple().empty());
  const auto none = scorer.scoreCulane({});
  EXPECT_EQ(none.tp + none.fp + none.fn, 0);
  EXPECT_TRUE(none.iou.empty());
  const auto fp = scorer.scoreCulane({vertical(100)});
  EXPECT_EQ(fp.fp, 1);
  expectSameTusimple(scorer.scoreTusimple({}), referenceTusimple({}, {}, rows, kW), "empty");
  // A new frame's ground truth replaces the last one's.
  scorer.setGroundTruth({vertical(100), vertical(300)});
  const auto s = scorer.scoreCulane({vertical(300)});
  EXPECT_EQ(s.matches, (std::vector<std::pair<int, int>>{{1, 0}}));
  EXPECT_DOUBLE_EQ(s.iou[1][0], 1.0);
  scorer.setGroundTruth({vertical(200)});
  EXPECT_EQ(scorer.scoreCulane({vertical(300)}).tp, 0);
  EXPECT_EQ(scorer.gtTusimple().size(), 1u);
}

TEST(LaneMetrics, LateralErrorMetresSameAsFirstWritten) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  sim::PinholeCamera cam;
  int finite = 0;
  for (int trial = 0; trial < 300; ++trial) {
    cam.setPose({u(rng) * 5, u(rng) * 5, 1.25 + 0.2 * u(rng)}, u(rng) * M_PI,
                (3.0 + 2.0 * u(rng)) * M_PI / 180.0);
    const double ground_z = 0.1 * u(rng);
    // Ground lines through the camera's view: image polylines of points 0.5 m apart.
    auto line = [&](double y_m, double c, double far_m) {
      LanePolyline out;
      const Eigen::Vector3d p0 = cam.position();
      const Eigen::Vector3d f = cam.pixelRay({cam.cx(), cam.cy()});
      const Eigen::Vector2d fwd = Eigen::Vector2d(f.x(), f.y()).normalized();
      const Eigen::Vector2d left(-fwd.y(), fwd.x());
      for (double x = 3.0; x <= far_m; x += 0.5) {
        const Eigen::Vector2d q = p0.head<2>() + x * fwd + (y_m + c * x * x) * left;
        const auto uv = cam.project({q.x(), q.y(), ground_z});
        if (uv) out.push_back({uv->x(), uv->y()});
      }
      return out;
    };
    const LanePolyline gt = line(3 * u(rng), 1e-3 * u(rng), 20 + 60 * (u(rng) + 1));
    const LanePolyline pred =
        trial % 5 == 0 ? LanePolyline{} : line(3 * u(rng), 1e-3 * u(rng), 5 + 40 * (u(rng) + 1));
    for (double d : {10.0, 20.0, 35.0}) {
      const double want = referenceLateralMetres(gt, pred, d, cam, ground_z);
      const double got = lateralErrorMetres(gt, pred, d, cam, ground_z);
      if (std::isnan(want))
        EXPECT_TRUE(std::isnan(got)) << trial;
      else
        EXPECT_EQ(got, want) << trial << " at " << d << " m";
      finite += std::isfinite(want);
    }
  }
  EXPECT_GT(finite, 300);  // most trials reach a distance
}

}  // namespace
}  // namespace ades::ground_truth
