// Sign feature tests (thesis Sections 5.1.1-5.1.3).
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include <opencv2/imgproc.hpp>

#include "ades/pipeline/sign_features.hpp"

using ades::pipeline::centerOfMass;
using ades::pipeline::describe;
using ades::pipeline::extractSignFeatures;
using ades::pipeline::featureLength;
using ades::pipeline::gridFeatures;
using ades::pipeline::hogFeatures;
using ades::pipeline::parseSignFeatureKind;
using ades::pipeline::polarFeatures;
using ades::pipeline::SignFeatureKind;
using ades::pipeline::SignFeatureParams;
using ades::pipeline::surfFeatures;

namespace {

cv::Mat white() {
  return cv::Mat(64, 64, CV_8UC1, cv::Scalar(255));
}

/// Black filled rectangle of pixels [x, x + w) x [y, y + h).
void box(cv::Mat& img, int x, int y, int w, int h) {
  cv::rectangle(img, cv::Rect(x, y, w, h), cv::Scalar(0), cv::FILLED);
}

/// An asymmetric figure in a 24x24 frame at (ox, oy) whose CoM is the frame's centre: a 6x6
/// square at the frame's top-left and a 6 x 18 bar at x 12..17, y 6..23 (frame px).
cv::Mat balancedFigure(int ox, int oy) {
  cv::Mat img = white();
  box(img, ox, oy, 6, 6);
  box(img, ox + 12, oy + 6, 6, 18);
  return img;
}

/// A pictogram crop: black "50" and a bar, drawn at offset (dx, dy) px.
cv::Mat pictogram(int dx, int dy) {
  cv::Mat img = white();
  cv::putText(img, "50", cv::Point(14 + dx, 40 + dy), cv::FONT_HERSHEY_SIMPLEX, 0.8, cv::Scalar(0),
              3);
  box(img, 18 + dx, 44 + dy, 24, 3);
  return img;
}

float sum(const std::vector<float>& v) {
  return std::accumulate(v.begin(), v.end(), 0.0f);
}

}  // namespace

TEST(SignFeatures, CenterOfMassOfRectangleIsItsCentre) {
  cv::Mat img = white();
  box(img, 10, 5, 20, 10);  // x 10..29, y 5..14
  const auto com = centerOfMass(img);
  ASSERT_TRUE(com.has_value());
  EXPECT_DOUBLE_EQ(com->x, 19.5);
  EXPECT_DOUBLE_EQ(com->y, 9.5);
  EXPECT_FALSE(centerOfMass(white()).has_value());
  // Black is below 128.
  cv::Mat grey = white();
  grey.at<unsigned char>(3, 7) = 127;
  grey.at<unsigned char>(50, 50) = 128;
  const auto one = centerOfMass(grey);
  ASSERT_TRUE(one.has_value());
  EXPECT_DOUBLE_EQ(one->x, 7.0);
  EXPECT_DOUBLE_EQ(one->y, 3.0);
}

TEST(SignFeatures, GridOfCentredSquareIsAllOnesAnywhere) {
  for (int y = 0; y <= 40; y += 5) {
    for (int x = 0; x <= 40; x += 7) {
      cv::Mat img = white();
      box(img, x, y, 24, 24);
      const auto f = gridFeatures(img);
      ASSERT_EQ(f.size(), 144u);
      EXPECT_EQ(sum(f), 144.0f) << "at " << x << ", " << y;
    }
  }
  EXPECT_TRUE(gridFeatures(white()).empty());
}

TEST(SignFeatures, GridOfAsymmetricFigureIsTranslationInvariant) {
  std::vector<float> expected(144, 0.0f);
  for (int r = 0; r < 12; ++r)
    for (int c = 0; c < 12; ++c)
      if ((r < 3 && c < 3) || (r >= 3 && c >= 6 && c < 9)) expected[r * 12 + c] = 1.0f;
  const std::vector<float> first = gridFeatures(balancedFigure(20, 20));
  EXPECT_EQ(first, expected);
  for (const cv::Point o : {cv::Point(0, 0), cv::Point(40, 3), cv::Point(7, 33), cv::Point(31, 29)})
    EXPECT_EQ(gridFeatures(balancedFigure(o.x, o.y)), first) << "at " << o;
}

TEST(SignFeatures, GridKeepsOffCentreMassAndCountsOutsideAsWhite) {
  // A 12 x 24 bar (the left half of a 24 square): its CoM is its own centre, so the window
  // holds it in columns 3..8 of the 12 cells.
  cv::Mat img = white();
  box(img, 10, 20, 12, 24);
  const auto f = gridFeatures(img);
  ASSERT_EQ(f.size(), 144u);
  for (int r = 0; r < 12; ++r)
    for (int c = 0; c < 12; ++c) EXPECT_EQ(f[r * 12 + c], (c >= 3 && c < 9) ? 1.0f : 0.0f);
  // A square at the crop's corner: the window leaves the crop and that part is white.
  cv::Mat corner = white();
  box(corner, 0, 0, 8, 8);  // CoM (3.5, 3.5): window x, y -8..15
  const auto g = gridFeatures(corner);
  for (int r = 0; r < 12; ++r)
    for (int c = 0; c < 12; ++c)
      EXPECT_EQ(g[r * 12 + c], (r >= 4 && r < 8 && c >= 4 && c < 8) ? 1.0f : 0.0f);
}

TEST(SignFeatures, PolarPutsMassInTheRightSectors) {
  // Two 3x3 blobs at (+12, -5) and (-12, +5) px from the CoM (image y down): 22.6 degrees
  // counter-clockwise from +x (sector 0) and 202.6 degrees (sector 4).
  cv::Mat img = white();
  box(img, 43, 26, 3, 3);
  box(img, 19, 36, 3, 3);
  auto f = polarFeatures(img);
  ASSERT_EQ(f.size(), 8u);
  EXPECT_FLOAT_EQ(f[0], 0.5f);
  EXPECT_FLOAT_EQ(f[4], 0.5f);
  EXPECT_FLOAT_EQ(sum(f), 1.0f);
  // At (-5, -12) (up and left: 112.6 degrees, sector 2) and (+5, +12) (sector 6).
  img = white();
  box(img, 26, 19, 3, 3);
  box(img, 36, 43, 3, 3);
  f = polarFeatures(img);
  EXPECT_FLOAT_EQ(f[2], 0.5f);
  EXPECT_FLOAT_EQ(f[6], 0.5f);
  EXPECT_FLOAT_EQ(sum(f), 1.0f);
  // A disc spreads evenly.
  img = white();
  cv::circle(img, cv::Point(30, 33), 15, cv::Scalar(0), cv::FILLED);
  f = polarFeatures(img);
  for (float v : f) EXPECT_NEAR(v, 0.125f, 0.01f);
  EXPECT_NEAR(sum(f), 1.0f, 1e-5f);
  EXPECT_TRUE(polarFeatures(white()).empty());
}

TEST(SignFeatures, SurfSumsToOneAndIsShiftInvariant) {
  const auto base = surfFeatures(pictogram(0, 0));
  ASSERT_EQ(base.size(), 81u);
  EXPECT_NEAR(sum(base), 1.0f, 1e-5f);
  int occupied = 0;
  for (float v : base) occupied += v > 0.0f;
  EXPECT_GE(occupied, 3);  // several cells, not one blob
  for (const cv::Point s :
       {cv::Point(-5, 0), cv::Point(4, -3), cv::Point(0, 6), cv::Point(-7, -9)}) {
    const auto f = surfFeatures(pictogram(s.x, s.y));
    ASSERT_EQ(f.size(), 81u);
    for (int k = 0; k < 81; ++k)
      EXPECT_NEAR(f[k], base[k], 1e-6f) << "shift " << s << " cell " << k;
  }
}

TEST(SignFeatures, SurfDiffersBetweenFiguresAndIsZeroWithoutPoints) {
  cv::Mat arrow = white();
  const std::vector<cv::Point> head = {{32, 14}, {46, 30}, {18, 30}};
  cv::fillConvexPoly(arrow, head, cv::Scalar(0));
  box(arrow, 28, 30, 8, 20);
  const auto a = surfFeatures(arrow);
  const auto b = surfFeatures(pictogram(0, 0));
  ASSERT_EQ(a.size(), 81u);
  EXPECT_NEAR(sum(a), 1.0f, 1e-5f);
  float diff = 0.0f;
  for (int k = 0; k < 81; ++k) diff += std::abs(a[k] - b[k]);
  EXPECT_GT(diff, 0.2f);
  // A filled square: the tight crop is all black, the magnified image flat, so no point.
  cv::Mat square = white();
  box(square, 20, 20, 10, 10);
  const auto z = surfFeatures(square);
  ASSERT_EQ(z.size(), 81u);
  EXPECT_EQ(sum(z), 0.0f);
  EXPECT_TRUE(surfFeatures(white()).empty());
}

TEST(SignFeatures, HogAndLengths) {
  const auto h = hogFeatures(pictogram(0, 0));
  EXPECT_EQ(h.size(), 1764u);
  SignFeatureParams p;
  for (SignFeatureKind k : {SignFeatureKind::kGrid, SignFeatureKind::kPolar, SignFeatureKind::kSurf,
                            SignFeatureKind::kHog}) {
    p.kind = k;
    const auto f = extractSignFeatures(pictogram(2, 1), p);
    EXPECT_EQ(static_cast<int>(f.size()), featureLength(p)) << describe(p);
    EXPECT_TRUE(extractSignFeatures(white(), p).empty()) << describe(p);
  }
  p.kind = SignFeatureKind::kGrid;
  EXPECT_EQ(featureLength(p), 144);
  p.kind = SignFeatureKind::kPolar;
  EXPECT_EQ(featureLength(p), 8);
  p.kind = SignFeatureKind::kSurf;
  EXPECT_EQ(featureLength(p), 81);
  p.kind = SignFeatureKind::kHog;
  EXPECT_EQ(featureLength(p), 1764);
}

TEST(SignFeatures, ExtractAssertsOnWrongCrop) {
  const cv::Mat small(32, 32, CV_8UC1, cv::Scalar(0));
  const cv::Mat colour(64, 64, CV_8UC3, cv::Scalar(0, 0, 0));
  const cv::Mat wide(64, 65, CV_8UC1, cv::Scalar(0));
  EXPECT_THROW(extractSignFeatures(small), cv::Exception);
  EXPECT_THROW(extractSignFeatures(colour), cv::Exception);
  EXPECT_THROW(extractSignFeatures(wide), cv::Exception);
  EXPECT_THROW(extractSignFeatures(cv::Mat()), cv::Exception);
}

TEST(SignFeatures, DescribeNamesOnlyTheSelectedSettings) {
  SignFeatureParams p;
  EXPECT_EQ(describe(p), "grid crop_px=24 cells=12");
  SignFeatureParams q = p;
  q.surf.cell_px = 10;  // not the grid's business
  q.hog.bins = 12;
  EXPECT_EQ(describe(q), describe(p));
  q.grid.cells = 8;
  EXPECT_NE(describe(q), describe(p));

  p.kind = SignFeatureKind::kSurf;
  EXPECT_EQ(describe(p),
            "surf crop_px=33 magnified_px=128 cell_px=12 cells=9 octaves=3 intervals=5 "
            "init_sample=2 threshold=0.001 min_points=10 threshold_factor=0.1 max_retries=2");
  q = p;
  q.surf.usurf.threshold = 0.0005;
  EXPECT_NE(describe(q), describe(p));
  q = p;
  q.surf.usurf.max_retries = 3;
  EXPECT_NE(describe(q), describe(p));
  q = p;
  q.grid.crop_px = 30;
  EXPECT_EQ(describe(q), describe(p));

  p.kind = SignFeatureKind::kPolar;
  EXPECT_EQ(describe(p), "polar regions=8");
  p.kind = SignFeatureKind::kHog;
  EXPECT_EQ(describe(p), "hog window_px=64 block_px=16 stride_px=8 cell_px=8 bins=9");
  q = p;
  q.hog.stride_px = 16;
  EXPECT_NE(describe(q), describe(p));
}

TEST(SignFeatures, KindNamesRoundTrip) {
  for (SignFeatureKind k : {SignFeatureKind::kGrid, SignFeatureKind::kPolar, SignFeatureKind::kSurf,
                            SignFeatureKind::kHog})
    EXPECT_EQ(parseSignFeatureKind(ades::pipeline::toString(k)), k);
  EXPECT_STREQ(ades::pipeline::toString(SignFeatureKind::kSurf), "surf");
  EXPECT_FALSE(parseSignFeatureKind("Grid").has_value());
  EXPECT_FALSE(parseSignFeatureKind("").has_value());
}
