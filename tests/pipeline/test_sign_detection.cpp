// The thesis' GA sign detector (Chapter 4): Eq. 4.4-4.9, the fitness of 4.1.2, the modified
// radial symmetry of 4.1.3 and the detector on small drawn frames with known answers.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "ades/pipeline/sign_detection.hpp"

namespace ades::pipeline {
namespace {

const cv::Scalar kRed(40, 30, 200), kWhite(235, 235, 235), kBlack(20, 20, 20);
const cv::Scalar kGrass(70, 120, 90);

/// A prohibition sign: red ring from 0.8 r to r, white disc, a black pictogram.
void drawCircleSign(cv::Mat& img, cv::Point2d c, double r) {
  const int shift = 4;  // sub-pixel centre
  const cv::Point cs(cvRound(c.x * 16), cvRound(c.y * 16));
  cv::circle(img, cs, cvRound(r * 16), kRed, cv::FILLED, cv::LINE_8, shift);
  cv::circle(img, cs, cvRound(0.8 * r * 16), kWhite, cv::FILLED, cv::LINE_8, shift);
  cv::rectangle(img, cv::Point2d(c.x - 0.35 * r, c.y - 0.3 * r),
                cv::Point2d(c.x - 0.05 * r, c.y + 0.3 * r), kBlack, cv::FILLED);
  cv::rectangle(img, cv::Point2d(c.x + 0.05 * r, c.y - 0.3 * r),
                cv::Point2d(c.x + 0.35 * r, c.y + 0.3 * r), kBlack, 2);
}

/// Vertex-up triangle of side s with its base's middle at (cx, base_y).
std::vector<cv::Point> trianglePoly(double cx, double base_y, double s) {
  return {cv::Point(cvRound(cx), cvRound(base_y - s * std::sqrt(3.0) / 2.0)),
          cv::Point(cvRound(cx + s / 2.0), cvRound(base_y)),
          cv::Point(cvRound(cx - s / 2.0), cvRound(base_y))};
}

/// A warning sign: red border 0.085 s wide, white inside, a black pictogram.
void drawTriangleSign(cv::Mat& img, double cx, double base_y, double s) {
  const double t = 0.085 * s;
  const double inner = s - 2.0 * std::sqrt(3.0) * t;
  cv::fillConvexPoly(img, trianglePoly(cx, base_y, s), kRed);
  cv::fillConvexPoly(img, trianglePoly(cx, base_y - t, inner), kWhite);
  cv::rectangle(img, cv::Point2d(cx - 0.06 * s, base_y - 0.45 * s),
                cv::Point2d(cx + 0.06 * s, base_y - 0.15 * s), kBlack, cv::FILLED);
}

SignDetectorParams testParams() {
  SignDetectorParams p;
  p.binarization.dynamic = false;  // α = β = 1.25 whatever the drawing's brightness
  p.extract = false;
  return p;
}

cv::Mat binaryOf(const cv::Mat& bgr) {
  cv::Mat b;
  binarizeRed(bgr, b, 1.25, 1.25);
  return b;
}

cv::Point2d centre(const cv::Rect2d& r) {
  return {r.x + r.width / 2.0, r.y + r.height / 2.0};
}

const SignDetection* findShape(const SignResult& r, SignShape s) {
  for (const SignDetection& d : r.signs)
    if (d.shape == s) return &d;
  return nullptr;
}

// --- Eq. 4.4-4.9 -----------------------------------------------------------------------------

TEST(SignGa, TransformPointMatchesEquation47) {
  Chromosome c;
  c.coeffs = {2, 1, 100, 1, 2, 50, 0, 0};  // Eq. 4.7
  EXPECT_EQ(transformPoint(c, {0, 0}), cv::Point2d(100, 50));
  EXPECT_EQ(transformPoint(c, {1, 0}), cv::Point2d(102, 51));
  EXPECT_EQ(transformPoint(c, {0, 1}), cv::Point2d(101, 52));
  EXPECT_EQ(transformPoint(c, {3, -2}), cv::Point2d(104, 49));
  // Eq. 4.5, 4.6: the perspective row divides.
  c.coeffs[6] = 0.5;                                // g
  const cv::Point2d p = transformPoint(c, {2, 0});  // w = 2
  EXPECT_DOUBLE_EQ(p.x, 104.0 / 2.0);
  EXPECT_DOUBLE_EQ(p.y, 52.0 / 2.0);
}

TEST(SignGa, BlendCrossoverIsEquation49) {
  Chromosome p1, p2;
  p1.coeffs = {2, 0, 100, 0, 2, 50, 0, 0};
  p2.coeffs = {4, 0, 120, 0, 4, 70, 0, 0};
  const Chromosome c = blendCrossover(p1, p2, 0.25);  // β = 0.75
  EXPECT_DOUBLE_EQ(c.coeffs[0], 3.5);                 // a = 0.25·2 + 0.75·4
  EXPECT_DOUBLE_EQ(c.coeffs[2], 115.0);               // c = 25 + 90
  EXPECT_DOUBLE_EQ(c.coeffs[4], 3.5);                 // e follows a
  EXPECT_DOUBLE_EQ(c.coeffs[5], 65.0);                // f = 12.5 + 52.5
  EXPECT_EQ(blendCrossover(p1, p2, 1.0).coeffs, p1.coeffs);
  EXPECT_EQ(blendCrossover(p1, p2, 0.0).coeffs, p2.coeffs);
}

TEST(SignGa, FitnessCountsExpectedColours) {
  cv::Mat bin(10, 10, CV_8UC1, cv::Scalar(0));
  bin.at<uchar>(2, 3) = 255;  // (x 3, y 2)
  bin.at<uchar>(5, 5) = 255;
  SignTemplate t;
  t.red = {{3, 2}, {5, 5}, {1, 1}};  // red, red, not red
  t.non_red = {{7, 7}, {5, 5}};      // not red, red
  Chromosome id;                     // identity
  EXPECT_DOUBLE_EQ(evaluateFitness(t, id, bin), 1 + 1 - 1 + 1 - 1);
  t.red.push_back({30, 2});  // outside the image: failed
  EXPECT_DOUBLE_EQ(evaluateFitness(t, id, bin), 0.0);
  // Translated by (1, 0): (4,2) (6,5) (2,1) (31,2) are not red, (8,7) (6,5) are not red.
  Chromosome shifted;
  shifted.coeffs[2] = 1;
  EXPECT_DOUBLE_EQ(evaluateFitness(t, shifted, bin), -4 + 2);
}

TEST(SignGa, TemplatesAllowTheThesisThresholds) {
  const SignTemplate c = makeTemplate(SignShape::kCircle);
  const SignTemplate t = makeTemplate(SignShape::kTriangle);
  EXPECT_EQ(c.red.size() + c.non_red.size(), 36u);  // threshold 30 (Table 4.1): 3 misses
  EXPECT_EQ(t.red.size() + t.non_red.size(), 24u);  // threshold 16 (Table 4.2): 4 misses
  for (const cv::Point2d& p : c.red) EXPECT_NEAR(cv::norm(p), 1.0, 1e-12);
  for (const cv::Point2d& p : c.non_red) EXPECT_LT(cv::norm(p), 0.8);
  for (const cv::Point2d& p : t.non_red) EXPECT_LT(cv::norm(p), 0.5);
  // A filled red area scores below both thresholds.
  cv::Mat red(50, 50, CV_8UC1, cv::Scalar(255));
  Chromosome g;
  g.coeffs = {10, 0, 25, 0, 10, 25, 0, 0};
  EXPECT_LT(evaluateFitness(c, g, red), 30);
  EXPECT_LT(evaluateFitness(t, g, red), 16);
}

// --- 4.1.3 Modified radial symmetry ----------------------------------------------------------

TEST(SignSymmetry, AcceptsARingAndMeasuresIt) {
  cv::Mat img(100, 100, CV_8UC3, kGrass);
  drawCircleSign(img, {50.3, 47.6}, 20);
  const SymmetryResult r = validateCircle(binaryOf(img), {46, 51});  // off-centre start
  ASSERT_TRUE(r.found);
  EXPECT_NEAR(r.centre.x, 50.3, 1.0);
  EXPECT_NEAR(r.centre.y, 47.6, 1.0);
  EXPECT_NEAR(r.radius, 20.0, 1.5);
  EXPECT_GE(r.score, 34);
  EXPECT_NEAR(r.bbox.width, 40.0, 3.0);
}

TEST(SignSymmetry, AcceptsARingWithAProhibitionBar) {
  cv::Mat img(100, 100, CV_8UC3, kGrass);
  drawCircleSign(img, {50, 50}, 20);
  cv::line(img, {37, 37}, {63, 63}, kRed, 4);  // through the centre, like no-left-turn
  const SymmetryResult r = validateCircle(binaryOf(img), {50, 50});
  ASSERT_TRUE(r.found);
  EXPECT_NEAR(r.radius, 20.0, 1.5);
}

TEST(SignSymmetry, RejectsRedBlobsThatAreNoSigns) {
  cv::Mat filled(100, 100, CV_8UC3, kGrass);
  cv::rectangle(filled, {30, 30}, {70, 70}, kRed, cv::FILLED);
  EXPECT_FALSE(validateCircle(binaryOf(filled), {50, 50}).found);
  EXPECT_FALSE(validateTriangle(binaryOf(filled), {50, 50}).found);

  // A square frame, as thick as a sign's ring: round in the scans along the axes, not along
  // the diagonals.
  cv::Mat frame(100, 100, CV_8UC3, kGrass);
  cv::rectangle(frame, {30, 30}, {70, 70}, kRed, cv::FILLED);
  cv::rectangle(frame, {34, 34}, {66, 66}, kWhite, cv::FILLED);
  EXPECT_FALSE(validateCircle(binaryOf(frame), {50, 50}).found);
  EXPECT_FALSE(validateTriangle(binaryOf(frame), {50, 50}).found);

  // A square window in a red wall, the wall a little narrower than the window: the ring's
  // middle circle lies on the wall all round, but the window's corners are √2 further out.
  cv::Mat window(100, 100, CV_8UC3, kGrass);
  cv::rectangle(window, {27, 27}, {73, 73}, kRed, cv::FILLED);
  cv::rectangle(window, {38, 38}, {61, 61}, kWhite, cv::FILLED);
  EXPECT_FALSE(validateCircle(binaryOf(window), {50, 50}).found);

  // A white disc in a red area is no triangle (its would-be corners are red).
  cv::Mat disc(100, 100, CV_8UC3, kGrass);
  cv::rectangle(disc, {10, 10}, {90, 90}, kRed, cv::FILLED);
  cv::circle(disc, {50, 50}, 14, kWhite, cv::FILLED);
  EXPECT_FALSE(validateTriangle(binaryOf(disc), {50, 50}).found);
  EXPECT_FALSE(validateTriangle(binaryOf(disc), {50, 55}).found);

  // A disc with a small hole (a thick ring): the rim is too thick for a sign.
  cv::Mat thick(100, 100, CV_8UC3, kGrass);
  cv::circle(thick, {50, 50}, 20, kRed, cv::FILLED);
  cv::circle(thick, {50, 50}, 8, kWhite, cv::FILLED);
  EXPECT_FALSE(validateCircle(binaryOf(thick), {50, 50}).found);
}

TEST(SignSymmetry, TriangleValidationMeasuresTheOuterFace) {
  cv::Mat img(100, 100, CV_8UC3, kGrass);
  drawTriangleSign(img, 50, 80, 50);
  const cv::Mat bin = binaryOf(img);
  const double centroid_y = 80 - 50 * std::sqrt(3.0) / 6.0;
  const SymmetryResult r = validateTriangle(bin, {51, centroid_y + 2});
  ASSERT_TRUE(r.found);
  EXPECT_GE(r.score, 24);
  EXPECT_NEAR(r.bbox.width, 50.0, 3.0);
  EXPECT_NEAR(r.bbox.height, 50.0 * std::sqrt(3.0) / 2.0, 3.0);
  EXPECT_NEAR(r.bbox.y + r.bbox.height, 80.5, 1.5);  // the base's lower edge
  EXPECT_NEAR(centre(r.bbox).x, 50.0, 1.0);
  // A ring is no triangle, a triangle no ring.
  cv::Mat ring(100, 100, CV_8UC3, kGrass);
  drawCircleSign(ring, {50, 50}, 20);
  EXPECT_FALSE(validateTriangle(binaryOf(ring), {50, 50}).found);
  EXPECT_FALSE(validateCircle(bin, {51, centroid_y}).found);
}

// --- The detector ----------------------------------------------------------------------------

TEST(SignDetector, FindsADrawnCircleAtItsPositionAndScale) {
  cv::Mat img(120, 160, CV_8UC3, kGrass);
  drawCircleSign(img, {97.4, 52.7}, 13);
  auto det = makeGaSignDetector(testParams(), 7);
  const SignResult r = det->detect(img);
  const SignDetection* d = findShape(r, SignShape::kCircle);
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(r.signs.size(), 1u);
  EXPECT_NEAR(centre(d->bbox).x, 97.4, 2.0);
  EXPECT_NEAR(centre(d->bbox).y, 52.7, 2.0);
  EXPECT_NEAR(d->bbox.width, 26.0, 2.0);
  EXPECT_NEAR(d->bbox.height, 26.0, 2.0);
  EXPECT_GE(d->fitness, 30);  // Table 4.1 threshold
  EXPECT_GE(d->symmetry_score, 30);
  EXPECT_GT(d->track_id, 0);
}

TEST(SignDetector, FindsADrawnTriangleAtItsPositionAndScale) {
  cv::Mat img(120, 160, CV_8UC3, kGrass);
  const double s = 34, cx = 60, base = 90;
  drawTriangleSign(img, cx, base, s);
  auto det = makeGaSignDetector(testParams(), 7);
  const SignResult r = det->detect(img);
  const SignDetection* d = findShape(r, SignShape::kTriangle);
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(r.signs.size(), 1u);
  EXPECT_NEAR(centre(d->bbox).x, cx, 2.0);
  EXPECT_NEAR(centre(d->bbox).y, base - s * std::sqrt(3.0) / 4.0, 2.0);
  EXPECT_NEAR(d->bbox.width, s, 2.0);
  EXPECT_NEAR(d->bbox.height, s * std::sqrt(3.0) / 2.0, 2.0);
  EXPECT_GE(d->fitness, 16);  // Table 4.2 threshold
}

TEST(SignDetector, IgnoresRedThingsThatAreNoSigns) {
  cv::Mat img(120, 160, CV_8UC3, kGrass);
  cv::rectangle(img, {10, 10}, {50, 40}, kRed, cv::FILLED);   // a red car's side
  cv::rectangle(img, {70, 20}, {110, 60}, kRed, cv::FILLED);  // a red wall with a window
  cv::rectangle(img, {80, 30}, {100, 50}, cv::Scalar(60, 60, 60), cv::FILLED);
  cv::circle(img, {130, 90}, 12, kRed, cv::FILLED);  // a red disc (tail light, balloon)
  // A ring shaped like a sign's but dark inside (a tree crown before a red wall).
  cv::circle(img, {30, 90}, 16, kRed, cv::FILLED);
  cv::circle(img, {30, 90}, 13, cv::Scalar(40, 70, 50), cv::FILLED);
  auto det = makeGaSignDetector(testParams(), 7);
  EXPECT_TRUE(det->detect(img).signs.empty());
}

/// Frames with three signs moving apart a little each frame.
std::vector<cv::Mat> threeSignFrames(int n) {
  std::vector<cv::Mat> frames;
  for (int k = 0; k < n; ++k) {
    cv::Mat img(150, 240, CV_8UC3, kGrass);
    drawCircleSign(img, {50.0 - 0.7 * k, 50.0 - 0.3 * k}, 12 + 0.3 * k);
    drawCircleSign(img, {120.0 + 0.5 * k, 90.0}, 16 + 0.4 * k);
    drawTriangleSign(img, 190.0 + 0.8 * k, 70.0 - 0.2 * k, 30 + 0.6 * k);
    frames.push_back(img);
  }
  return frames;
}

TEST(SignDetector, SameSeedSameDetectionsAndAllSignsFound) {
  const std::vector<cv::Mat> frames = threeSignFrames(6);
  auto a = makeGaSignDetector(testParams(), 42);
  auto b = makeGaSignDetector(testParams(), 42);
  for (const cv::Mat& f : frames) {
    const SignResult ra = a->detect(f), rb = b->detect(f);
    ASSERT_EQ(ra.signs.size(), 3u);
    ASSERT_EQ(rb.signs.size(), ra.signs.size());
    int circles = 0;
    for (size_t i = 0; i < ra.signs.size(); ++i) {
      EXPECT_EQ(ra.signs[i].bbox, rb.signs[i].bbox);
      EXPECT_EQ(ra.signs[i].shape, rb.signs[i].shape);
      EXPECT_EQ(ra.signs[i].fitness, rb.signs[i].fitness);
      EXPECT_EQ(ra.signs[i].track_id, rb.signs[i].track_id);
      circles += ra.signs[i].shape == SignShape::kCircle;
    }
    EXPECT_EQ(circles, 2);
  }
  // reset() starts the same sequence again.
  a->reset();
  const SignResult again = a->detect(frames[0]);
  b->reset();
  const SignResult fresh = b->detect(frames[0]);
  ASSERT_EQ(again.signs.size(), fresh.signs.size());
  for (size_t i = 0; i < again.signs.size(); ++i)
    EXPECT_EQ(again.signs[i].bbox, fresh.signs[i].bbox);
}

/// Two signs with specks of background on them (a dirty, noisy view): how close the GA gets to
/// the full fitness depends on its random draws.
std::vector<cv::Mat> speckledFrames(int n) {
  std::vector<cv::Mat> frames;
  cv::RNG specks(1);
  for (int k = 0; k < n; ++k) {
    cv::Mat img(120, 160, CV_8UC3, kGrass);
    drawCircleSign(img, {50.0 + k, 60.0}, 14);
    drawCircleSign(img, {115.0 - k, 55.0}, 18);
    for (int q = 0; q < 600; ++q)
      img.at<cv::Vec3b>(specks.uniform(0, img.rows), specks.uniform(0, img.cols)) =
          cv::Vec3b(70, 120, 90);
    frames.push_back(img);
  }
  return frames;
}

std::vector<double> fitnessSequence(std::uint64_t seed, const std::vector<cv::Mat>& frames) {
  auto det = makeGaSignDetector(testParams(), seed);
  std::vector<double> out;
  for (const cv::Mat& f : frames)
    for (const SignDetection& d : det->detect(f).signs) {
      out.push_back(d.fitness);
      out.push_back(d.bbox.x);
      out.push_back(d.bbox.width);
    }
  return out;
}

TEST(SignDetector, TheSeedDrivesTheSearch) {
  const std::vector<cv::Mat> frames = speckledFrames(10);
  const std::vector<double> a = fitnessSequence(42, frames);
  EXPECT_EQ(a.size(), 2u * 3u * frames.size());  // both signs in every frame
  EXPECT_EQ(fitnessSequence(42, frames), a);
  EXPECT_NE(fitnessSequence(43, frames), a);  // the draws come from the seed
}

/// A sign moving right; from frame 1 on its rim merges with a red block and a dark crack joins
/// its interior to the outside, so no blob or hole of the binary image seeds it: only the
/// chromosomes passed on from the previous frame can (4.1.2).
std::vector<cv::Mat> hiddenSignFrames(int n) {
  std::vector<cv::Mat> frames;
  for (int k = 0; k < n; ++k) {
    cv::Mat img(120, 200, CV_8UC3, kGrass);
    const cv::Point2d c(60.0 + 1.5 * k, 60.0 + 0.5 * k);
    const double r = 16;
    if (k > 0) {
      cv::rectangle(img, cv::Point2d(c.x + 0.8 * r, 10), cv::Point2d(199, 110), kRed, cv::FILLED);
      drawCircleSign(img, c, r);
      cv::line(img, c + cv::Point2d(0.55 * r, -0.55 * r), c + cv::Point2d(1.0 * r, -1.0 * r),
               cv::Scalar(90, 90, 90), 2);
    } else {
      drawCircleSign(img, c, r);
    }
    frames.push_back(img);
  }
  return frames;
}

TEST(SignDetector, PassedOnChromosomesKeepTheTrack) {
  const std::vector<cv::Mat> frames = hiddenSignFrames(6);
  auto det = makeGaSignDetector(testParams(), 3);
  int id = -1;
  for (size_t k = 0; k < frames.size(); ++k) {
    const SignResult r = det->detect(frames[k]);
    const SignDetection* d = findShape(r, SignShape::kCircle);
    ASSERT_NE(d, nullptr) << "frame " << k;
    const cv::Point2d truth(60.0 + 1.5 * k, 60.0 + 0.5 * k);
    EXPECT_LT(cv::norm(centre(d->bbox) - truth), 2.0) << "frame " << k;
    if (k == 0) id = d->track_id;
    EXPECT_EQ(d->track_id, id) << "frame " << k;
  }
  // Without tracking the hidden sign is found in the first frame only.
  SignDetectorParams p = testParams();
  p.ga.track_fraction = 0.0;
  auto blind = makeGaSignDetector(p, 3);
  EXPECT_FALSE(blind->detect(frames[0]).signs.empty());
  for (size_t k = 1; k < frames.size(); ++k) {
    const SignResult r = blind->detect(frames[k]);
    EXPECT_EQ(findShape(r, SignShape::kCircle), nullptr) << "frame " << k;
  }
}

TEST(SignDetector, FullTransformFindsTheCircleToo) {
  cv::Mat img(120, 160, CV_8UC3, kGrass);
  drawCircleSign(img, {80, 60}, 15);
  SignDetectorParams p = testParams();
  p.ga.full_transform = true;
  auto det = makeGaSignDetector(p, 5);
  const SignResult r = det->detect(img);
  const SignDetection* d = findShape(r, SignShape::kCircle);
  ASSERT_NE(d, nullptr);
  EXPECT_NEAR(centre(d->bbox).x, 80, 2.0);
  EXPECT_NEAR(d->bbox.width, 30, 2.0);
}

TEST(SignDetector, ReportsTheBinarizationInUse) {
  cv::Mat img(120, 160, CV_8UC3, cv::Scalar(128, 128, 128));
  SignDetectorParams p;
  p.extract = false;
  auto det = makeGaSignDetector(p, 1);
  const SignResult r = det->detect(img);
  EXPECT_NEAR(r.l_mean, 128.0 / 255.0, 1e-3);
  EXPECT_NEAR(r.alpha, 1.0 + r.l_mean / 2.0, 1e-9);  // Eq. 4.3
  EXPECT_DOUBLE_EQ(r.beta, r.alpha);
  EXPECT_THROW(det->detect(cv::Mat(10, 10, CV_8UC1)), cv::Exception);
}

}  // namespace
}  // namespace ades::pipeline
