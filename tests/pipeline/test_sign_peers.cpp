// The HoughCircles / approxPolyDP peer on drawn red rings, triangles and distractors.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "ades/pipeline/sign_peers.hpp"

namespace ap = ades::pipeline;

namespace {

const cv::Scalar kRed(46, 16, 200);  // BGR
const cv::Scalar kWhite(240, 240, 240);
const cv::Scalar kBlack(20, 20, 20);
const cv::Scalar kBackground(150, 160, 140);  // grey-green, not red by Eq. 4.1

cv::Mat blankFrame() {
  return cv::Mat(288, 512, CV_8UC3, kBackground);
}

/// Prohibition-style face of outer radius r at c: ring 0.8 r..r, white inside, a black "50".
void drawRing(cv::Mat& img, cv::Point2d c, double r) {
  cv::circle(img, cv::Point(cvRound(c.x * 16), cvRound(c.y * 16)), cvRound(r * 16), kRed,
             cv::FILLED, cv::LINE_AA, 4);
  cv::circle(img, cv::Point(cvRound(c.x * 16), cvRound(c.y * 16)), cvRound(0.8 * r * 16), kWhite,
             cv::FILLED, cv::LINE_AA, 4);
  // "50" centred, 0.9 r wide: well clear of the ring, as on a real sign.
  const int thick = std::max(1, cvRound(r / 10));
  int base = 0;
  const cv::Size unit = cv::getTextSize("50", cv::FONT_HERSHEY_SIMPLEX, 1.0, thick, &base);
  const double scale = 0.9 * r / unit.width;
  cv::putText(img, "50",
              cv::Point(cvRound(c.x - 0.45 * r), cvRound(c.y + 0.5 * scale * unit.height)),
              cv::FONT_HERSHEY_SIMPLEX, scale, kBlack, thick, cv::LINE_AA);
}

/// Vertex-up warning face of side s with its box's top left at tl; returns the box.
cv::Rect2d drawTriangle(cv::Mat& img, cv::Point2d tl, double s) {
  const double h = s * std::sqrt(3.0) / 2.0;
  const cv::Point2d apex(tl.x + s / 2, tl.y), bl(tl.x, tl.y + h), br(tl.x + s, tl.y + h);
  const cv::Point2d g = (apex + bl + br) / 3.0;
  auto poly = [&](double k) {
    std::vector<cv::Point> p;
    for (const cv::Point2d& v : {apex, br, bl}) {
      const cv::Point2d q = g + k * (v - g) - cv::Point2d(0.5, 0.5);
      p.emplace_back(cvRound(q.x * 16), cvRound(q.y * 16));
    }
    return p;
  };
  cv::fillConvexPoly(img, poly(1.0), kRed, cv::LINE_AA, 4);
  cv::fillConvexPoly(img, poly(0.706), kWhite, cv::LINE_AA, 4);
  cv::rectangle(img,
                cv::Rect(cvRound(g.x - 0.05 * s), cvRound(g.y - 0.15 * s), cvRound(0.1 * s),
                         cvRound(0.22 * s)),
                kBlack, cv::FILLED);
  return cv::Rect2d(tl.x, tl.y, s, h);
}

std::vector<ap::SignDetection> ofShape(const ap::SignResult& r, ap::SignShape s) {
  std::vector<ap::SignDetection> out;
  for (const auto& d : r.signs)
    if (d.shape == s) out.push_back(d);
  return out;
}

void expectBoxNear(const cv::Rect2d& got, const cv::Rect2d& want, double tol) {
  EXPECT_NEAR(got.x, want.x, tol);
  EXPECT_NEAR(got.y, want.y, tol);
  EXPECT_NEAR(got.width, want.width, tol);
  EXPECT_NEAR(got.height, want.height, tol);
}

}  // namespace

TEST(PeerSignDetector, FindsARedRing) {
  for (const double r : {10.0, 18.0, 30.0}) {
    SCOPED_TRACE(r);
    cv::Mat img = blankFrame();
    const cv::Point2d c(330.5, 120.5);  // drawing (pixel-index) coordinates
    drawRing(img, c, r);
    // In box coordinates (pixel i spans [i, i + 1]) the centre is 0.5 further, and
    // cv::circle's disc of radius r reaches r + 0.5.
    const cv::Rect2d want(c.x + 0.5 - (r + 0.5), c.y + 0.5 - (r + 0.5), 2 * r + 1, 2 * r + 1);
    auto det = ap::makePeerSignDetector();
    const ap::SignResult res = det->detect(img);
    const auto circles = ofShape(res, ap::SignShape::kCircle);
    ASSERT_EQ(circles.size(), 1u);
    EXPECT_TRUE(ofShape(res, ap::SignShape::kTriangle).empty());
    expectBoxNear(circles[0].bbox, want, 1.0);
    EXPECT_GT(ap::boxIou(circles[0].bbox, want), 0.85);
    // The crop of 4.1.6 comes along, with the digits in it.
    ASSERT_EQ(circles[0].crop.size(), cv::Size(64, 64));
    EXPECT_GT(cv::countNonZero(circles[0].crop == 0), 40);
    EXPECT_GE(circles[0].track_id, 1);
  }
}

TEST(PeerSignDetector, FindsARedBorderedTriangle) {
  for (const double s : {20.0, 36.0, 60.0}) {
    SCOPED_TRACE(s);
    cv::Mat img = blankFrame();
    const cv::Rect2d box = drawTriangle(img, {300, 80}, s);
    auto det = ap::makePeerSignDetector();
    const ap::SignResult res = det->detect(img);
    const auto tris = ofShape(res, ap::SignShape::kTriangle);
    ASSERT_EQ(tris.size(), 1u);
    EXPECT_TRUE(ofShape(res, ap::SignShape::kCircle).empty());
    expectBoxNear(tris[0].bbox, box, 2.5);
    EXPECT_GT(ap::boxIou(tris[0].bbox, box), 0.75);
    EXPECT_EQ(tris[0].crop.size(), cv::Size(64, 64));
  }
}

TEST(PeerSignDetector, FindsATriangleMergedWithRedBehindIt) {
  // A warning sign in front of a red wall: the border joins the wall, the white field stays a
  // hole in the mask.
  cv::Mat img = blankFrame();
  cv::rectangle(img, cv::Rect(260, 40, 140, 120), kRed, cv::FILLED);
  const cv::Rect2d box = drawTriangle(img, {300, 70}, 44);
  auto det = ap::makePeerSignDetector();
  const auto tris = ofShape(det->detect(img), ap::SignShape::kTriangle);
  ASSERT_EQ(tris.size(), 1u);
  EXPECT_GT(ap::boxIou(tris[0].bbox, box), 0.7);
}

TEST(PeerSignDetector, IgnoresFilledRedShapesAndVertexDownTriangles) {
  cv::Mat img = blankFrame();
  cv::rectangle(img, cv::Rect(60, 60, 60, 40), kRed, cv::FILLED);    // red rectangle
  cv::rectangle(img, cv::Rect(180, 150, 30, 30), kRed, cv::FILLED);  // red square
  cv::circle(img, {300, 100}, 20, kRed, cv::FILLED, cv::LINE_AA);    // red disc (no hole)
  // A filled red triangle (no white field) and an inverted bordered one (yield).
  const std::vector<cv::Point> filled = {{400, 60}, {440, 60 + 35}, {360, 60 + 35}};
  cv::fillConvexPoly(img, filled, kRed, cv::LINE_AA);
  const std::vector<cv::Point> down = {{380, 160}, {440, 160}, {410, 212}};
  const std::vector<cv::Point> down_in = {{393, 167}, {427, 167}, {410, 197}};
  cv::fillConvexPoly(img, down, kRed, cv::LINE_AA);
  cv::fillConvexPoly(img, down_in, kWhite, cv::LINE_AA);
  auto det = ap::makePeerSignDetector();
  const ap::SignResult res = det->detect(img);
  for (const auto& d : res.signs)
    ADD_FAILURE() << ap::toString(d.shape) << " at " << d.bbox.x << "," << d.bbox.y << " "
                  << d.bbox.width << "x" << d.bbox.height;
}

TEST(PeerSignDetector, IgnoresAWindowInARedWall) {
  // Square dark holes in a red facade are not rings.
  cv::Mat img = blankFrame();
  cv::rectangle(img, cv::Rect(40, 20, 220, 200), kRed, cv::FILLED);
  for (int y = 35; y < 200; y += 30)
    for (int x = 55; x < 240; x += 30)
      cv::rectangle(img, cv::Rect(x, y, 14, 14), cv::Scalar(70, 60, 60), cv::FILLED);
  auto det = ap::makePeerSignDetector();
  EXPECT_TRUE(ofShape(det->detect(img), ap::SignShape::kCircle).empty());
}

TEST(PeerSignDetector, ReportsBinarizationAndKeepsTrackIds) {
  cv::Mat img = blankFrame();
  drawRing(img, {200.5, 100.5}, 16);
  drawTriangle(img, {350, 90}, 40);
  ap::PeerSignParams p;
  p.extract = false;
  auto det = ap::makePeerSignDetector(p);
  EXPECT_STREQ(det->name(), "peer");
  const ap::SignResult a = det->detect(img);
  ASSERT_EQ(a.signs.size(), 2u);
  EXPECT_GT(a.l_mean, 0.0);
  EXPECT_DOUBLE_EQ(a.alpha, ap::coefficientFromLuminance(a.l_mean));  // Eq. 4.3
  EXPECT_DOUBLE_EQ(a.beta, a.alpha);
  for (const auto& d : a.signs) EXPECT_TRUE(d.crop.empty());
  const ap::SignResult b = det->detect(img);
  ASSERT_EQ(b.signs.size(), 2u);
  for (const auto& d : b.signs) {
    bool same = false;
    for (const auto& e : a.signs) same |= e.shape == d.shape && e.track_id == d.track_id;
    EXPECT_TRUE(same);
  }
  det->reset();
  const ap::SignResult c = det->detect(img);
  for (const auto& d : c.signs) EXPECT_LE(d.track_id, 2);  // ids start again
}
