#include "ades/pipeline/polar_line.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace ades::pipeline {
namespace {

constexpr double kEps = 1e-9;

TEST(ThesisReference, IsBottomCentre) {
  const PolarFrame f = thesisReference(512, 288);
  EXPECT_DOUBLE_EQ(f.origin_u, 256.0);
  EXPECT_DOUBLE_EQ(f.origin_v, 288.0);
  EXPECT_THROW(thesisReference(0, 288), cv::Exception);
}

TEST(NormalizeLine, WrapsThetaIntoHalfTurnAndFlipsR) {
  PolarLine l = normalizeLine({10.0, 190.0, 7.0});
  EXPECT_NEAR(l.r, -10.0, kEps);
  EXPECT_NEAR(l.theta_deg, 10.0, kEps);
  EXPECT_EQ(l.intensity, 7.0);  // untouched

  l = normalizeLine({5.0, -30.0});
  EXPECT_NEAR(l.r, -5.0, kEps);
  EXPECT_NEAR(l.theta_deg, 150.0, kEps);

  l = normalizeLine({3.0, 360.0});
  EXPECT_NEAR(l.r, 3.0, kEps);
  EXPECT_NEAR(l.theta_deg, 0.0, kEps);

  l = normalizeLine({4.0, 180.0});
  EXPECT_NEAR(l.r, -4.0, kEps);
  EXPECT_NEAR(l.theta_deg, 0.0, kEps);

  l = normalizeLine({2.0, 45.0 + 720.0});
  EXPECT_NEAR(l.r, 2.0, kEps);
  EXPECT_NEAR(l.theta_deg, 45.0, kEps);
}

TEST(NormalizeLine, TinyNegativeThetaKeepsR) {
  // -1e-20 + 360 rounds to 360: the line is (5, 0), not (-5, 0).
  const PolarLine l = normalizeLine({5.0, -1e-20});
  EXPECT_NEAR(l.theta_deg, 0.0, kEps);
  EXPECT_NEAR(l.r, 5.0, kEps);
  EXPECT_LT(l.theta_deg, 180.0);
}

TEST(TranslateLine, MatchesEq32ByHand) {
  // Line r = 10, theta = 60 deg about origin (x, y) = (2, 3), moved to origin (x', y') = (5, -1):
  // r' = 10 + (2 - 5) cos 60 + (3 - (-1)) sin 60 = 10 - 1.5 + 4 * 0.8660254 = 11.9641016.
  const PolarLine out = translateLine({10.0, 60.0, 3.0}, 2.0, 3.0, 5.0, -1.0);
  EXPECT_NEAR(out.r, 11.9641016, 1e-6);
  EXPECT_DOUBLE_EQ(out.theta_deg, 60.0);
  EXPECT_EQ(out.intensity, 3.0);
  // Cross-check: the foot of the normal, (2, 3) + 10 (cos 60, sin 60), is on the new line.
  const double px = 2.0 + 10.0 * 0.5 - 5.0, py = 3.0 + 10.0 * std::sqrt(3.0) / 2.0 + 1.0;
  EXPECT_NEAR(px * 0.5 + py * std::sqrt(3.0) / 2.0, out.r, 1e-9);
}

TEST(ChangeFrame, AgreesWithLineThroughPixelsInBothFrames) {
  const cv::Point2d a(130.0, 200.0), b(170.0, 240.0);
  const PolarFrame local{128.0, 172.0}, global = thesisReference(512, 288);
  const PolarLine moved = normalizeLine(changeFrame(lineThroughPixels(a, b, local), local, global));
  const PolarLine direct = lineThroughPixels(a, b, global);
  EXPECT_NEAR(moved.r, direct.r, 1e-9);
  EXPECT_NEAR(moved.theta_deg, direct.theta_deg, 1e-9);
}

TEST(LineThroughPixels, AxisAlignedAndThroughOrigin) {
  const PolarFrame g = thesisReference(512, 288);
  // Column u = 300 is X = 44.
  PolarLine l = lineThroughPixels({300, 180}, {300, 280}, g);
  EXPECT_NEAR(std::abs(l.r), 44.0, 1e-9);
  EXPECT_NEAR(polarDelta(l, {44.0, 0.0}).dtheta_deg, 0.0, 1e-9);
  EXPECT_NEAR(polarDelta(l, {44.0, 0.0}).dr_px, 0.0, 1e-9);
  // Row v = 200 is Y = 88.
  l = lineThroughPixels({10, 200}, {400, 200}, g);
  EXPECT_NEAR(l.r, 88.0, 1e-9);
  EXPECT_NEAR(l.theta_deg, 90.0, 1e-9);
  // Through the origin with direction (1, 1) in Y-up: normal at 135 deg, r = 0.
  l = lineThroughPixels({256, 288}, {356, 188}, g);
  EXPECT_NEAR(l.r, 0.0, 1e-9);
  EXPECT_NEAR(l.theta_deg, 135.0, 1e-9);
}

TEST(FitLine, RecoversLineFromSymmetricScatter) {
  const PolarFrame g = thesisReference(512, 288);
  const double th = 30.0 * M_PI / 180.0, r = 50.0;
  const cv::Point2d n(std::cos(th), std::sin(th)), d(-std::sin(th), std::cos(th));
  std::vector<cv::Point2d> px;
  for (int i = -20; i <= 20; ++i) {
    // Alternate +-0.5 px off the line: the best fit is still the line itself.
    const double off = (i % 2 == 0) ? 0.5 : -0.5;
    const cv::Point2d p = r * n + i * 3.0 * d + off * n;  // Y-up
    px.emplace_back(p.x + g.origin_u, g.origin_v - p.y);
  }
  const PolarLine l = fitLine(px, g);
  EXPECT_NEAR(l.theta_deg, 30.0, 0.05);
  EXPECT_NEAR(l.r, 50.0, 0.05);
}

TEST(FitLine, RejectsDegenerateInput) {
  const PolarFrame g = thesisReference(512, 288);
  EXPECT_THROW(fitLine({{1, 1}}, g), cv::Exception);
  EXPECT_THROW(fitLine({{1, 1}, {1, 1}, {1, 1}}, g), cv::Exception);
}

TEST(ColumnAtRow, InterpolatesAndIsNanWhenHorizontal) {
  const PolarFrame g = thesisReference(512, 288);
  const PolarLine l = lineThroughPixels({100, 287}, {200, 187}, g);
  EXPECT_NEAR(columnAtRow(l, g, 237), 150.0, 1e-9);
  EXPECT_NEAR(columnAtRow(l, g, 287), 100.0, 1e-9);
  EXPECT_TRUE(std::isnan(columnAtRow({88.0, 90.0}, g, 200)));
}

TEST(PolarDelta, AccountsForTheWrap) {
  // (-10, 179) is (10, -1): 2 deg from (10, 1), same r.
  PolarDelta d = polarDelta({10.0, 1.0}, {-10.0, 179.0});
  EXPECT_NEAR(d.dtheta_deg, 2.0, 1e-9);
  EXPECT_NEAR(d.dr_px, 0.0, 1e-9);
  // (10, 179) is (-10, -1): 2 deg apart but r differs by 20.
  d = polarDelta({10.0, 1.0}, {10.0, 179.0});
  EXPECT_NEAR(d.dtheta_deg, 2.0, 1e-9);
  EXPECT_NEAR(d.dr_px, 20.0, 1e-9);
  d = polarDelta({50.0, 30.0}, {45.0, 33.0});
  EXPECT_NEAR(d.dtheta_deg, 3.0, 1e-9);
  EXPECT_NEAR(d.dr_px, 5.0, 1e-9);
  // Symmetric, and un-normalised input is normalised first.
  d = polarDelta({45.0, 33.0 + 360.0}, {50.0, 30.0});
  EXPECT_NEAR(d.dtheta_deg, 3.0, 1e-9);
  EXPECT_NEAR(d.dr_px, 5.0, 1e-9);
}

// Endpoints in either order.
void expectSegment(const cv::Point2d& p0, const cv::Point2d& p1, const cv::Point2d& a,
                   const cv::Point2d& b) {
  const bool fwd = cv::norm(p0 - a) < cv::norm(p0 - b);
  const cv::Point2d& q0 = fwd ? a : b;
  const cv::Point2d& q1 = fwd ? b : a;
  EXPECT_NEAR(p0.x, q0.x, 1e-6);
  EXPECT_NEAR(p0.y, q0.y, 1e-6);
  EXPECT_NEAR(p1.x, q1.x, 1e-6);
  EXPECT_NEAR(p1.y, q1.y, 1e-6);
}

TEST(ClipToRows, ClipsToRowBandAndColumns) {
  const PolarFrame g = thesisReference(512, 288);
  const PolarLine l = lineThroughPixels({100, 287}, {200, 187}, g);
  cv::Point2d p0, p1;
  ASSERT_TRUE(clipToRows(l, g, 187, 287, 512, p0, p1));
  expectSegment(p0, p1, {200, 187}, {100, 287});
  ASSERT_TRUE(clipToRows(l, g, 237, 287, 512, p0, p1));
  expectSegment(p0, p1, {150, 237}, {100, 287});
  // Column 0 cuts the segment: the line reaches u = 0 at v = 387, below the band, so a band
  // of rows 300..400 (outside any 288 frame, but the function only clips) ends at u = 0.
  ASSERT_TRUE(clipToRows(l, g, 300, 400, 512, p0, p1));
  expectSegment(p0, p1, {87, 300}, {0, 387});
  // Horizontal line outside the band, and a line leaving the frame sideways.
  EXPECT_FALSE(clipToRows({88.0, 90.0}, g, 210, 280, 512, p0, p1));
  EXPECT_TRUE(clipToRows({88.0, 90.0}, g, 190, 280, 512, p0, p1));
  EXPECT_FALSE(clipToRows(lineThroughPixels({600, 0}, {700, 287}, g), g, 172, 287, 512, p0, p1));
}

}  // namespace
}  // namespace ades::pipeline
