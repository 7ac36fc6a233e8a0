// Tests for Eq. 4.1 / 4.3 binarization (thesis Section 4.1.1) and its bad-light options
// (ours): small drawn images with known answers.
#include <gtest/gtest.h>

#include <algorithm>

#include <opencv2/core.hpp>

#include "ades/pipeline/sign_binarization.hpp"

namespace ades::pipeline {
namespace {

/// A 1x1 BGR image.
cv::Mat pixel(int b, int g, int r) {
  return cv::Mat(1, 1, CV_8UC3, cv::Scalar(b, g, r));
}

bool isRed(const cv::Mat& px, double alpha, double beta) {
  cv::Mat bin;
  binarizeRed(px, bin, alpha, beta);
  return bin.at<uchar>(0, 0) == 255;
}

/// A 64x32 frame of one colour, with `inside` painted over the Eq. 4.3 crop.
cv::Mat frameWithCrop(const cv::Scalar& outside, const cv::Scalar& inside) {
  cv::Mat f(32, 64, CV_8UC3, outside);
  f(cv::Rect(32, 8, 32, 16)).setTo(inside);
  return f;
}

TEST(SignBinarization, Eq41HandPixelsStrictAtTheBoundary) {
  EXPECT_TRUE(isRed(pixel(40, 30, 200), 1.25, 1.25));
  EXPECT_FALSE(isRed(pixel(235, 235, 235), 1.0, 1.0));    // r = g: not r > g
  EXPECT_FALSE(isRed(pixel(100, 100, 125), 1.25, 1.25));  // r = 1.25 g exactly
  EXPECT_TRUE(isRed(pixel(100, 100, 126), 1.25, 1.25));
  EXPECT_FALSE(isRed(pixel(100, 80, 125), 1.25, 1.25));  // passes α (g), fails β (b)
  EXPECT_FALSE(isRed(pixel(80, 100, 125), 1.25, 1.25));  // passes β, fails α
  EXPECT_TRUE(isRed(pixel(80, 100, 125), 1.2, 1.25));
}

TEST(SignBinarization, Eq43OnUniformGrey) {
  EXPECT_DOUBLE_EQ(coefficientFromLuminance(0.0), 1.0);
  EXPECT_DOUBLE_EQ(coefficientFromLuminance(1.0), 1.5);
  const cv::Mat grey(32, 64, CV_8UC3, cv::Scalar::all(102));  // L = 0.4
  EXPECT_NEAR(cropLuminance(grey), 0.4, 1e-12);
  EXPECT_NEAR(coefficientFromLuminance(cropLuminance(grey)), 1.2, 1e-12);
  // HSL lightness is (max + min) / 2, not the channel mean.
  const cv::Mat colour(32, 64, CV_8UC3, cv::Scalar(0, 51, 204));
  EXPECT_NEAR(cropLuminance(colour), 0.4, 1e-12);
}

TEST(SignBinarization, CropLuminanceLooksOnlyAtTheCrop) {
  const cv::Mat f = frameWithCrop(cv::Scalar::all(255), cv::Scalar::all(51));  // L = 0.2 inside
  EXPECT_NEAR(cropLuminance(f), 0.2, 1e-12);
  const CropStats s = cropStats(frameWithCrop(cv::Scalar::all(0), cv::Scalar(10, 20, 30)));
  EXPECT_DOUBLE_EQ(s.b_mean, 10.0);
  EXPECT_DOUBLE_EQ(s.g_mean, 20.0);
  EXPECT_DOUBLE_EQ(s.r_mean, 30.0);
}

TEST(SignBinarization, RedBinarizerUpdatesOnlyEveryUpdateEveryFrames) {
  BinarizationParams p;
  p.update_every = 3;
  RedBinarizer rb(p);
  const cv::Mat dark(32, 64, CV_8UC3, cv::Scalar::all(0));      // α = 1.0
  const cv::Mat bright(32, 64, CV_8UC3, cv::Scalar::all(255));  // α = 1.5
  cv::Mat bin;
  rb.apply(dark, bin);
  EXPECT_DOUBLE_EQ(rb.alpha(), 1.0);
  rb.apply(bright, bin);
  rb.apply(bright, bin);
  EXPECT_DOUBLE_EQ(rb.alpha(), 1.0);  // frames 1 and 2 keep frame 0's value
  rb.apply(bright, bin);
  EXPECT_DOUBLE_EQ(rb.alpha(), 1.5);
  EXPECT_DOUBLE_EQ(rb.beta(), 1.5);
  EXPECT_DOUBLE_EQ(rb.lMean(), 1.0);
  rb.reset();
  rb.apply(dark, bin);  // after reset, frame 0 again refreshes
  EXPECT_DOUBLE_EQ(rb.alpha(), 1.0);
}

TEST(SignBinarization, FixedModeUsesTheFixedValues) {
  BinarizationParams p;
  p.dynamic = false;
  p.alpha = 1.4;
  p.beta = 1.1;
  RedBinarizer rb(p);
  cv::Mat bin;
  for (const int v : {0, 128, 255}) {
    rb.apply(cv::Mat(32, 64, CV_8UC3, cv::Scalar::all(v)), bin);
    EXPECT_DOUBLE_EQ(rb.alpha(), 1.4);
    EXPECT_DOUBLE_EQ(rb.beta(), 1.1);
  }
}

TEST(SignBinarization, DefaultsAreTheThesis) {
  const BinarizationParams p;
  EXPECT_TRUE(p.dynamic);
  EXPECT_FALSE(p.cast_correction);
  EXPECT_EQ(p.min_chroma, 0);
  EXPECT_LE(p.alpha_min, 1.0);  // the clamp covers Eq. 4.3's whole range
  EXPECT_GE(p.alpha_max, 1.5);
  // Default RedBinarizer == Eq. 4.3 + Eq. 4.1 on a random frame.
  cv::Mat f(32, 64, CV_8UC3);
  cv::randu(f, cv::Scalar::all(0), cv::Scalar::all(256));
  RedBinarizer rb;
  cv::Mat a, b;
  rb.apply(f, a);
  const double c = coefficientFromLuminance(cropLuminance(f));
  EXPECT_DOUBLE_EQ(rb.alpha(), c);
  binarizeRed(f, b, c, c);
  EXPECT_EQ(cv::countNonZero(a != b), 0);
  EXPECT_DOUBLE_EQ(rb.gains().g, 1.0);
  EXPECT_DOUBLE_EQ(rb.gains().b, 1.0);
}

TEST(SignBinarization, ClampRaisesAlphaInTheDarkAndLowersItInFog) {
  const cv::Mat noise = pixel(100, 100, 110);  // sensor noise: r 10% over g, b
  const cv::Mat rim = pixel(130, 130, 180);    // a faded rim: r 38% over g, b
  cv::Mat dark = frameWithCrop(cv::Scalar::all(0), cv::Scalar::all(0));
  cv::Mat fog = frameWithCrop(cv::Scalar::all(250), cv::Scalar::all(250));
  dark.at<cv::Vec3b>(0, 0) = noise.at<cv::Vec3b>(0, 0);  // outside the crop
  fog.at<cv::Vec3b>(0, 0) = rim.at<cv::Vec3b>(0, 0);
  cv::Mat bin;
  RedBinarizer plain;
  plain.apply(dark, bin);
  EXPECT_EQ(bin.at<uchar>(0, 0), 255);  // α = 1: noise is red
  plain.reset();
  plain.apply(fog, bin);
  EXPECT_EQ(bin.at<uchar>(0, 0), 0);  // α ≈ 1.49: the rim is lost

  BinarizationParams p;
  p.alpha_min = 1.2;
  p.alpha_max = 1.3;
  RedBinarizer clamped(p);
  clamped.apply(dark, bin);
  EXPECT_DOUBLE_EQ(clamped.alpha(), 1.2);
  EXPECT_EQ(bin.at<uchar>(0, 0), 0);
  clamped.reset();
  clamped.apply(fog, bin);
  EXPECT_DOUBLE_EQ(clamped.alpha(), 1.3);
  EXPECT_EQ(bin.at<uchar>(0, 0), 255);
}

TEST(SignBinarization, GrayWorldGainsAreClamped) {
  CropStats s;
  s.b_mean = 50.0;
  s.g_mean = 80.0;
  s.r_mean = 100.0;
  const ChannelGains k = grayWorldGains(s, 1.3);
  EXPECT_DOUBLE_EQ(k.g, 1.25);
  EXPECT_DOUBLE_EQ(k.b, 1.3);  // 2.0 clamped
  s.r_mean = 10.0;
  EXPECT_NEAR(grayWorldGains(s, 1.3).b, 1.0 / 1.3, 1e-12);
  const ChannelGains none = grayWorldGains(CropStats{}, 1.3);  // a black crop: no cast
  EXPECT_DOUBLE_EQ(none.g, 1.0);
  EXPECT_DOUBLE_EQ(none.b, 1.0);
}

TEST(SignBinarization, CastCorrectionRejectsWhiteUnderAnOrangeCast) {
  // A dusk-like crop (warm grey, L ≈ 0.27, α ≈ 1.14) and, left of it, a sign's white
  // interior and its red rim under the same orange cast.
  cv::Mat f = frameWithCrop(cv::Scalar(50, 65, 90), cv::Scalar(50, 65, 90));
  f.at<cv::Vec3b>(0, 0) = cv::Vec3b(180, 215, 250);  // white under the cast
  f.at<cv::Vec3b>(0, 1) = cv::Vec3b(60, 70, 200);    // red under the cast
  cv::Mat bin;
  RedBinarizer plain;
  plain.apply(f, bin);
  EXPECT_EQ(bin.at<uchar>(0, 0), 255);  // without correction white counts as red
  EXPECT_EQ(bin.at<uchar>(0, 1), 255);

  BinarizationParams p;
  p.cast_correction = true;
  RedBinarizer corrected(p);
  corrected.apply(f, bin);
  EXPECT_DOUBLE_EQ(corrected.alpha(), plain.alpha());  // α itself stays Eq. 4.3's
  EXPECT_GT(corrected.gains().g, 1.0);
  EXPECT_EQ(bin.at<uchar>(0, 0), 0);
  EXPECT_EQ(bin.at<uchar>(0, 1), 255);
}

TEST(SignBinarization, CastCorrectionChangesNothingOnANeutralCrop) {
  cv::Mat f(32, 64, CV_8UC3);
  cv::randu(f, cv::Scalar::all(0), cv::Scalar::all(256));
  f(cv::Rect(32, 8, 32, 16)).setTo(cv::Scalar::all(120));
  BinarizationParams p;
  p.cast_correction = true;
  RedBinarizer corrected(p), plain;
  cv::Mat a, b;
  corrected.apply(f, a);
  plain.apply(f, b);
  EXPECT_EQ(cv::countNonZero(a != b), 0);
}

TEST(SignBinarization, ChromaFloorRejectsDimNoise) {
  const cv::Mat f = frameWithCrop(cv::Scalar::all(0), cv::Scalar::all(5));  // α ≈ 1.01
  cv::Mat img = f.clone();
  img.at<cv::Vec3b>(0, 0) = cv::Vec3b(20, 20, 28);  // dim noise: r 40% over g, b
  img.at<cv::Vec3b>(0, 1) = cv::Vec3b(15, 10, 60);  // a dim red rim
  cv::Mat bin;
  RedBinarizer plain;
  plain.apply(img, bin);
  EXPECT_EQ(bin.at<uchar>(0, 0), 255);
  EXPECT_EQ(bin.at<uchar>(0, 1), 255);

  BinarizationParams p;
  p.min_chroma = 20;
  RedBinarizer floored(p);
  floored.apply(img, bin);
  EXPECT_EQ(bin.at<uchar>(0, 0), 0);    // 28 − 20 = 8 < 20
  EXPECT_EQ(bin.at<uchar>(0, 1), 255);  // 60 − 15 = 45
  // The floor is inclusive: r − max(g, b) = 20 passes.
  cv::Mat edge;
  binarizeRed(pixel(20, 20, 40), edge, 1.0, 1.0, ChannelGains{}, 20);
  EXPECT_EQ(edge.at<uchar>(0, 0), 255);
  binarizeRed(pixel(20, 21, 40), edge, 1.0, 1.0, ChannelGains{}, 20);
  EXPECT_EQ(edge.at<uchar>(0, 0), 0);
}

TEST(SignBinarization, GainedPathMatchesTheFoldedCoefficients) {
  // Without a floor the gains fold into α, β; with unit gains and α ≥ 1, r > α g already
  // implies r − g ≥ 1, so a floor of 1 changes nothing.
  cv::Mat f(64, 64, CV_8UC3);
  cv::randu(f, cv::Scalar::all(0), cv::Scalar::all(256));
  const ChannelGains k{1.2, 1.1};
  cv::Mat a, b;
  binarizeRed(f, a, 1.1, 1.05, k, 0);
  binarizeRed(f, b, 1.1 * 1.2, 1.05 * 1.1);
  EXPECT_EQ(cv::countNonZero(a != b), 0);
  cv::Mat c;
  binarizeRed(f, c, 1.1, 1.05, ChannelGains{}, 1);
  binarizeRed(f, b, 1.1, 1.05);
  EXPECT_EQ(cv::countNonZero(c != b), 0);
}

TEST(SignBinarization, ThresholdTablesMatchThePerPixelTests) {
  // binarizeRed reduces the tests to per-red-value thresholds; check against the tests as
  // written, in the same 1/256 integer steps, on every (r, g) pair and random blues.
  cv::Mat f(256, 256, CV_8UC3);
  cv::Mat blue(256, 256, CV_8UC1);
  cv::randu(blue, 0, 256);
  for (int r = 0; r < 256; ++r)
    for (int g = 0; g < 256; ++g) f.at<cv::Vec3b>(r, g) = cv::Vec3b(blue.at<uchar>(r, g), g, r);
  struct Case {
    double alpha, beta;
    ChannelGains k;
    int floor;
  };
  for (const Case& c : {Case{1.25, 1.25, {}, 0}, Case{1.0, 1.5, {}, 0}, Case{1.13, 1.37, {}, 30},
                        Case{1.2, 1.2, {1.3, 0.8}, 0}, Case{1.1, 1.2, {1.25, 1.3}, 15}}) {
    cv::Mat bin;
    binarizeRed(f, bin, c.alpha, c.beta, c.k, c.floor);
    const int ia = cvRound(c.alpha * c.k.g * 256), ib = cvRound(c.beta * c.k.b * 256);
    const int kg = cvRound(c.k.g * 256), kb = cvRound(c.k.b * 256);
    int wrong = 0;
    for (int y = 0; y < 256; ++y)
      for (int x = 0; x < 256; ++x) {
        const cv::Vec3b v = f.at<cv::Vec3b>(y, x);
        const int r = 256 * v[2];
        bool red = r > ia * v[1] && r > ib * v[0];
        if (c.floor > 0) red = red && r - std::max(kg * v[1], kb * v[0]) >= 256 * c.floor;
        wrong += red != (bin.at<uchar>(y, x) == 255);
      }
    EXPECT_EQ(wrong, 0) << "alpha " << c.alpha << " floor " << c.floor;
  }
}

}  // namespace
}  // namespace ades::pipeline
