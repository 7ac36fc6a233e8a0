// U-SURF tests (our upright SURF after Bay et al., for the features of thesis Section 5.1.3).
#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "ades/pipeline/usurf.hpp"

using ades::pipeline::detectUsurf;
using ades::pipeline::UsurfParams;
using ades::pipeline::UsurfPoint;

namespace {

/// Anti-aliased disc of radius r (px) centred at (cx, cy) in a size × size CV_32F image.
cv::Mat disc(int size, double cx, double cy, double r, float fg, float bg) {
  cv::Mat img(size, size, CV_32F, cv::Scalar(bg));
  const int ss = 4;  // supersampling per axis
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      int in = 0;
      for (int a = 0; a < ss; ++a)
        for (int b = 0; b < ss; ++b) {
          const double px = x + (b + 0.5) / ss - 0.5, py = y + (a + 0.5) / ss - 0.5;
          if ((px - cx) * (px - cx) + (py - cy) * (py - cy) <= r * r) ++in;
        }
      const float f = static_cast<float>(in) / (ss * ss);
      img.at<float>(y, x) = f * fg + (1 - f) * bg;
    }
  }
  return img;
}

/// The strongest point, or nullptr.
const UsurfPoint* strongest(const std::vector<UsurfPoint>& pts) {
  const UsurfPoint* best = nullptr;
  for (const auto& p : pts)
    if (!best || p.response > best->response) best = &p;
  return best;
}

}  // namespace

TEST(Usurf, FilterSizesFollowBayEtAl) {
  EXPECT_EQ(ades::pipeline::usurfFilterSize(0, 0), 9);
  EXPECT_EQ(ades::pipeline::usurfFilterSize(0, 3), 27);
  EXPECT_EQ(ades::pipeline::usurfFilterSize(1, 0), 15);
  EXPECT_EQ(ades::pipeline::usurfFilterSize(1, 3), 51);
  EXPECT_EQ(ades::pipeline::usurfFilterSize(2, 1), 51);
  EXPECT_EQ(ades::pipeline::usurfFilterSize(2, 3), 99);
}

TEST(Usurf, BrightDiscFoundAtCentreWithScaleProportionalToRadius) {
  const double radii[2] = {6.0, 10.0};
  float scales[2] = {0, 0};
  for (int k = 0; k < 2; ++k) {
    // Off the half-sample grid: a centre exactly between two samples of octave 2 (step 4 px)
    // ties in the 3x3x3 suppression, as in any SURF.
    const cv::Mat img = disc(128, 63.3, 63.9, radii[k], 1.0f, 0.0f);
    const auto pts = detectUsurf(img);
    const UsurfPoint* best = strongest(pts);
    ASSERT_NE(best, nullptr) << "radius " << radii[k];
    EXPECT_NEAR(best->pt.x, 63.3, 1.5);
    EXPECT_NEAR(best->pt.y, 63.9, 1.5);
    EXPECT_EQ(best->laplacian, -1);  // sign(Dxx + Dyy) of a bright blob
    scales[k] = best->scale;
  }
  const double ratio = scales[1] / scales[0];
  EXPECT_NEAR(ratio, radii[1] / radii[0], 0.2 * radii[1] / radii[0]);
}

TEST(Usurf, SubPixelInterpolationBeatsTheSampleGrid) {
  // Radius 6 is detected in the first octave (2 px samples): without the quadratic fit the
  // error would reach 1 px at odd centres.
  double worst = 0.0;
  for (int k = 0; k < 8; ++k) {
    const double c = 60.0 + 0.25 * k;
    const UsurfPoint* best = nullptr;
    const auto pts = detectUsurf(disc(128, c, c + 0.1, 6.0, 1.0f, 0.0f));
    best = strongest(pts);
    ASSERT_NE(best, nullptr);
    worst = std::max(worst, static_cast<double>(cv::norm(best->pt - cv::Point2f(c, c + 0.1))));
  }
  EXPECT_LT(worst, 0.4);
}

TEST(Usurf, DescriptorLayoutFollowsHaarSigns) {
  // Bright disc: in the four central sub-regions (row i, column j; 4 values each, row-major)
  // Σdx > 0 left of the centre, < 0 right of it, Σdy > 0 above, < 0 below (dx, dy: right
  // minus left, bottom minus top); |dx| and |dy| sums mirror each other.
  const auto pts = detectUsurf(disc(128, 63.3, 63.9, 8.0, 1.0f, 0.0f));
  const UsurfPoint* best = strongest(pts);
  ASSERT_NE(best, nullptr);
  const auto& d = best->descriptor;
  auto at = [&](int i, int j, int v) { return d[4 * (4 * i + j) + v]; };
  EXPECT_GT(at(1, 1, 0), 0.05f);
  EXPECT_LT(at(1, 2, 0), -0.05f);
  EXPECT_GT(at(1, 1, 1), 0.05f);
  EXPECT_LT(at(2, 1, 1), -0.05f);
  EXPECT_GT(at(2, 1, 0), 0.05f);
  EXPECT_LT(at(2, 2, 1), -0.05f);
  EXPECT_NEAR(at(1, 1, 2), at(2, 2, 2), 0.1f * at(1, 1, 2));
  EXPECT_NEAR(at(1, 1, 2), at(1, 1, 3), 0.1f * at(1, 1, 2));
}

TEST(Usurf, DarkDiscOnBrightHasOppositeLaplacian) {
  const auto bright = detectUsurf(disc(128, 63.3, 63.9, 8.0, 1.0f, 0.0f));
  const auto dark = detectUsurf(disc(128, 63.3, 63.9, 8.0, 0.0f, 1.0f));
  const UsurfPoint* b = strongest(bright);
  const UsurfPoint* d = strongest(dark);
  ASSERT_NE(b, nullptr);
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(b->laplacian, -1);
  EXPECT_EQ(d->laplacian, 1);
  EXPECT_NEAR(d->pt.x, 63.3, 1.5);
  EXPECT_NEAR(d->pt.y, 63.9, 1.5);
  EXPECT_NEAR(d->scale, b->scale, 0.05 * b->scale);
  EXPECT_NEAR(d->response, b->response, 0.05 * b->response);
}

TEST(Usurf, IntegerShiftMovesPointsAndKeepsResponsesAndDescriptors) {
  // Three blobs of different sizes on a dark background (outside the image counts as 0, so
  // the shift is exact). Shift by a multiple of the coarsest sampling step (8 px) so that
  // the sampling grids coincide.
  cv::Mat base = disc(128, 40.3, 44.7, 5.0, 1.0f, 0.0f);
  base = cv::max(base, disc(128, 75.6, 50.2, 9.0, 0.8f, 0.0f));
  cv::rectangle(base, cv::Rect(45, 70, 14, 10), cv::Scalar(0.6f), cv::FILLED);
  const int sx = 8, sy = 16;
  cv::Mat shifted(base.size(), base.type(), cv::Scalar(0.0f));
  base(cv::Rect(0, 0, 128 - sx, 128 - sy)).copyTo(shifted(cv::Rect(sx, sy, 128 - sx, 128 - sy)));

  const auto a = detectUsurf(base);
  const auto b = detectUsurf(shifted);
  int matched = 0;
  for (const auto& p : a) {
    const cv::Point2f q = p.pt + cv::Point2f(sx, sy);
    if (q.x > 100 || q.y > 100) continue;  // may leave the shifted image's valid region
    const UsurfPoint* best = nullptr;
    for (const auto& o : b)
      if (cv::norm(o.pt - q) < 0.05 && std::abs(o.scale - p.scale) < 0.01f) best = &o;
    ASSERT_NE(best, nullptr) << "no shifted match for (" << p.pt.x << ", " << p.pt.y << ")";
    EXPECT_NEAR(best->response, p.response, 1e-4 * std::abs(p.response));
    EXPECT_EQ(best->laplacian, p.laplacian);
    double diff = 0;
    for (int k = 0; k < 64; ++k) diff += std::abs(best->descriptor[k] - p.descriptor[k]);
    EXPECT_LT(diff, 1e-3);
    ++matched;
  }
  EXPECT_GE(matched, 3);
}

TEST(Usurf, RetryLowersThresholdUntilMinPoints) {
  // Contrast 0.06: det ≈ 0.06² × 0.08 ≈ 3e-4, under 0.001 but over 0.0001.
  const cv::Mat faint = disc(128, 63.3, 63.9, 8.0, 0.06f, 0.0f);
  UsurfParams p;
  EXPECT_TRUE(detectUsurf(faint, p).empty());
  p.min_points = 1;
  p.max_retries = 0;
  EXPECT_TRUE(detectUsurf(faint, p).empty());
  p.max_retries = 2;
  const auto pts = detectUsurf(faint, p);
  ASSERT_FALSE(pts.empty());
  const UsurfPoint* best = strongest(pts);
  EXPECT_NEAR(best->pt.x, 63.3, 1.5);
  EXPECT_NEAR(best->pt.y, 63.9, 1.5);
  EXPECT_LT(best->response, 0.001f);
  EXPECT_GE(best->response, 0.0001f);
  // The retry stops at the first threshold that suffices: 0.0001 directly gives the same.
  UsurfParams direct;
  direct.threshold = 0.0001;
  EXPECT_EQ(detectUsurf(faint, direct).size(), pts.size());
}

TEST(Usurf, MaskKeepsOnlyPointsOnItAndDescriptorsHaveUnitLength) {
  cv::Mat img = disc(128, 40.3, 44.7, 7.0, 1.0f, 0.0f);
  img = cv::max(img, disc(128, 85.6, 80.2, 7.0, 1.0f, 0.0f));
  const auto all = detectUsurf(img);
  cv::Mat mask(img.size(), CV_8U, cv::Scalar(0));
  cv::circle(mask, cv::Point(40, 45), 10, cv::Scalar(255), cv::FILLED);
  const auto kept = detectUsurf(img, {}, mask);
  ASSERT_FALSE(kept.empty());
  EXPECT_LT(kept.size(), all.size());
  bool near_second = false;
  for (const auto& p : all) near_second |= cv::norm(p.pt - cv::Point2f(85.6f, 80.2f)) < 2.0;
  EXPECT_TRUE(near_second);
  for (const auto& p : kept) {
    EXPECT_NE(mask.at<unsigned char>(cvRound(p.pt.y), cvRound(p.pt.x)), 0);
    double n2 = 0;
    for (float d : p.descriptor) n2 += d * d;
    EXPECT_NEAR(n2, 1.0, 1e-4);
  }
  for (const auto& p : all) {
    double n2 = 0;
    for (float d : p.descriptor) n2 += d * d;
    EXPECT_NEAR(n2, 1.0, 1e-4);
  }
  UsurfParams no_desc;
  no_desc.descriptors = false;
  for (const auto& p : detectUsurf(img, no_desc, mask))
    for (float d : p.descriptor) EXPECT_EQ(d, 0.0f);
}

TEST(Usurf, BinarySignCropBlackPixelsOnly) {
  // A 128x128 binarized crop as in thesis 5.1.3: black figure (0) on white (255), and
  // U-SURF on its black pixels only.
  cv::Mat crop(128, 128, CV_8U, cv::Scalar(255));
  cv::circle(crop, cv::Point(64, 64), 50, cv::Scalar(0), 8);
  cv::line(crop, cv::Point(40, 90), cv::Point(88, 38), cv::Scalar(0), 10);
  cv::rectangle(crop, cv::Rect(50, 30, 12, 20), cv::Scalar(0), cv::FILLED);
  const cv::Mat black = (crop == 0);
  UsurfParams p;
  p.min_points = 10;
  const auto pts = detectUsurf(crop, p, black);
  ASSERT_FALSE(pts.empty());
  for (const auto& q : pts) EXPECT_EQ(crop.at<unsigned char>(cvRound(q.pt.y), cvRound(q.pt.x)), 0);
}
