// Brightness correction (4.1.4), the generic colour labeler (4.1.5, Figures 4.13 and 4.14) and
// sign extraction (4.1.6, Figure 4.16) on hand-computed values and drawn signs.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "ades/pipeline/sign_extraction.hpp"

namespace ap = ades::pipeline;

namespace {

const cv::Scalar kRed(46, 16, 200);  // BGR, the renderer's sign red
const cv::Scalar kWhite(255, 255, 255);
const cv::Scalar kBlack(20, 20, 20);
const cv::Scalar kGrey(120, 130, 125);

/// A speed-limit-like face of size s (px) with its box's top left at (x0, y0): red ring from
/// 0.4 s to 0.5 s, white inside, a black bar and a black upright "1" inside.
struct DrawnCircle {
  cv::Mat frame;
  cv::Rect2d bbox;
  cv::Rect bar, digit;  ///< black rectangles in frame pixels
};

DrawnCircle drawCircleSign(double s, int x0 = 40, int y0 = 30) {
  DrawnCircle d;
  d.frame = cv::Mat(200, 240, CV_8UC3, kGrey);
  d.bbox = cv::Rect2d(x0, y0, s, s);
  const cv::Point c(cvRound(x0 + s / 2 - 0.5), cvRound(y0 + s / 2 - 0.5));
  cv::circle(d.frame, c, cvRound(0.5 * s), kRed, cv::FILLED, cv::LINE_AA);
  cv::circle(d.frame, c, cvRound(0.4 * s), kWhite, cv::FILLED, cv::LINE_AA);
  // Bar across the lower middle and an upright stroke above it; both well inside 0.4 s.
  d.bar =
      cv::Rect(cvRound(x0 + 0.3 * s), cvRound(y0 + 0.55 * s), cvRound(0.4 * s), cvRound(0.1 * s));
  d.digit =
      cv::Rect(cvRound(x0 + 0.45 * s), cvRound(y0 + 0.25 * s), cvRound(0.1 * s), cvRound(0.25 * s));
  cv::rectangle(d.frame, d.bar, kBlack, cv::FILLED);
  cv::rectangle(d.frame, d.digit, kBlack, cv::FILLED);
  return d;
}

/// Crop pixel of a frame point in the box (crop_size 64).
cv::Point toCrop(const cv::Rect2d& box, double x, double y) {
  return {static_cast<int>(std::floor((x - box.x) * 64.0 / box.width)),
          static_cast<int>(std::floor((y - box.y) * 64.0 / box.height))};
}

/// Count of pixels of `img` equal to v inside r (clipped).
int countEq(const cv::Mat& img, const cv::Rect& r, uchar v) {
  const cv::Rect q = r & cv::Rect(0, 0, img.cols, img.rows);
  return q.area() - cv::countNonZero(img(q) != v);
}

/// The interior rectangle of a frame rectangle in crop pixels, shrunk by m crop pixels.
cv::Rect cropRect(const cv::Rect2d& box, const cv::Rect& r, int m) {
  const cv::Point a = toCrop(box, r.x, r.y), b = toCrop(box, r.x + r.width, r.y + r.height);
  return cv::Rect(a.x + m, a.y + m, b.x - a.x - 2 * m, b.y - a.y - 2 * m);
}

}  // namespace

// --- 4.1.4 ----------------------------------------------------------------------------------

TEST(BrightnessCorrection, GainMovesTowardTargetAndIsBounded) {
  ap::BrightnessParams p;
  p.target_luminance = 0.5;
  p.min_gain = 0.5;
  p.max_gain = 4.0;
  EXPECT_DOUBLE_EQ(ap::brightnessGain(0.25, p), 2.0);
  EXPECT_DOUBLE_EQ(ap::brightnessGain(0.5, p), 1.0);
  EXPECT_DOUBLE_EQ(ap::brightnessGain(0.8, p), 0.625);
  EXPECT_DOUBLE_EQ(ap::brightnessGain(0.01, p), 4.0);  // bounded above
  EXPECT_DOUBLE_EQ(ap::brightnessGain(0.0, p), 4.0);
  p.min_gain = 0.8;
  EXPECT_DOUBLE_EQ(ap::brightnessGain(1.0, p), 0.8);  // bounded below
  // The defaults: target 0.55, gain within [0.5, 2].
  const ap::BrightnessParams d;
  EXPECT_DOUBLE_EQ(ap::brightnessGain(0.5, d), 1.1);
  EXPECT_DOUBLE_EQ(ap::brightnessGain(0.1, d), 2.0);
  EXPECT_DOUBLE_EQ(ap::brightnessGain(1.0, d), 0.55);
}

TEST(BrightnessCorrection, DarkCropIsBrightenedWithinTheBound) {
  const cv::Mat dark(64, 64, CV_8UC3, cv::Scalar(30, 40, 50));
  cv::Mat out;
  ap::correctBrightness(dark, 0.275, out);  // gain 0.55 / 0.275 = 2
  ASSERT_EQ(out.type(), CV_8UC3);
  ASSERT_EQ(out.size(), dark.size());
  const cv::Scalar m = cv::mean(out);
  EXPECT_NEAR(m[0], 60, 0.5);
  EXPECT_NEAR(m[1], 80, 0.5);
  EXPECT_NEAR(m[2], 100, 0.5);
  // A nearly black frame asks for a huge gain: the bound (2) holds it.
  ap::correctBrightness(dark, 0.001, out);
  EXPECT_NEAR(cv::mean(out)[0], 60, 0.5);
  EXPECT_NEAR(cv::mean(out)[2], 100, 0.5);
  // A bright (foggy) frame darkens the crop.
  ap::correctBrightness(dark, 0.88, out);  // gain 0.625
  EXPECT_NEAR(cv::mean(out)[1], 25, 0.5);
  // Saturates instead of wrapping.
  const cv::Mat bright(4, 4, CV_8UC3, cv::Scalar(200, 200, 200));
  ap::correctBrightness(bright, 0.1, out);
  EXPECT_EQ(out.at<cv::Vec3b>(0, 0), cv::Vec3b(255, 255, 255));
}

// --- 4.1.5 ----------------------------------------------------------------------------------

TEST(ColourLabeler, RgbDistanceIsL1) {
  EXPECT_DOUBLE_EQ(ap::rgbLabelDistance({10, 20, 30}, {0, 0, 0}), 60);
  EXPECT_DOUBLE_EQ(ap::rgbLabelDistance({10, 20, 30}, {255, 255, 255}), 245 + 235 + 225);
  EXPECT_DOUBLE_EQ(ap::rgbLabelDistance({10, 20, 30}, {20, 10, 40}), 30);
  EXPECT_DOUBLE_EQ(ap::rgbLabelDistance({7, 7, 7}, {7, 7, 7}), 0);
}

TEST(ColourLabeler, BgrToHslOnKnownColours) {
  auto expectHsl = [](cv::Vec3b bgr, double h, double s, double l) {
    const cv::Vec3d v = ap::bgrToHsl(bgr);
    EXPECT_NEAR(v[0], h, 1e-6) << bgr;
    EXPECT_NEAR(v[1], s, 1e-6) << bgr;
    EXPECT_NEAR(v[2], l, 1e-6) << bgr;
  };
  expectHsl({0, 0, 255}, 0, 1, 0.5);      // red
  expectHsl({0, 255, 0}, 60, 1, 0.5);     // green, 120° / 2
  expectHsl({255, 0, 0}, 120, 1, 0.5);    // blue, 240° / 2
  expectHsl({255, 255, 0}, 90, 1, 0.5);   // cyan, 180° / 2
  expectHsl({255, 0, 255}, 150, 1, 0.5);  // magenta, 300° / 2
  expectHsl({255, 255, 255}, 0, 0, 1);
  expectHsl({0, 0, 0}, 0, 0, 0);
  expectHsl({100, 100, 100}, 0, 0, 100 / 255.0);
  // RGB(200, 100, 100): L = (200 + 100) / 510, S = C / (1 - |2L - 1|) with C = 100 / 255.
  const double l = 300.0 / 510.0;
  expectHsl({100, 100, 200}, 0, (100.0 / 255.0) / (1.0 - std::abs(2 * l - 1)), l);
  // RGB(255, 0, 6): just below 360°, so close to 180 on the labeler's scale.
  expectHsl({6, 0, 255}, (360.0 - 60.0 * 6.0 / 255.0) / 2.0, 1, 0.5);
}

TEST(ColourLabeler, HslDistanceWrapsHue) {
  // Figure 4.14: |ΔH| + 180 |ΔS| + 180 |ΔL|.
  EXPECT_NEAR(ap::hslLabelDistance({10, 0.2, 0.3}, {40, 0.5, 0.5}), 30 + 54 + 36, 1e-9);
  EXPECT_NEAR(ap::hslLabelDistance({179, 0.5, 0.5}, {1, 0.5, 0.5}), 2, 1e-9);
  EXPECT_NEAR(ap::hslLabelDistance({1, 0.5, 0.5}, {179, 0.5, 0.5}), 2, 1e-9);
  EXPECT_NEAR(ap::hslLabelDistance({170, 0, 0}, {10, 0, 0}), 20, 1e-9);
  EXPECT_NEAR(ap::hslLabelDistance({90, 0, 0}, {0, 0, 0}), 90, 1e-9);  // farthest hue
  EXPECT_NEAR(ap::hslLabelDistance({100, 0, 0}, {0, 0, 0}), 80, 1e-9);
}

TEST(ColourLabeler, LabelsNearestTargetInRgb) {
  const std::vector<cv::Vec3b> targets = {{0, 0, 0}, {255, 255, 255}, {46, 16, 200}};
  cv::Mat img(1, 4, CV_8UC3);
  img.at<cv::Vec3b>(0, 0) = {30, 30, 30};     // black
  img.at<cv::Vec3b>(0, 1) = {230, 240, 250};  // white
  img.at<cv::Vec3b>(0, 2) = {60, 40, 180};    // red
  img.at<cv::Vec3b>(0, 3) = {128, 128, 128};  // grey: 266 to red, 381 to white, 384 to black
  cv::Mat labels;
  ap::labelColours(img, targets, labels);
  ASSERT_EQ(labels.type(), CV_8UC1);
  EXPECT_EQ(labels.at<uchar>(0, 0), 0);
  EXPECT_EQ(labels.at<uchar>(0, 1), 1);
  EXPECT_EQ(labels.at<uchar>(0, 2), 2);
  EXPECT_EQ(labels.at<uchar>(0, 3), 2);
  // Black / white only (Figure 4.15): the grey goes to white by 3.
  ap::labelColours(img, {targets[0], targets[1]}, labels);
  EXPECT_EQ(labels.at<uchar>(0, 3), 1);
  EXPECT_EQ(labels.at<uchar>(0, 2), 0);  // red is non-white
}

TEST(ColourLabeler, HslLabelingUsesTheHueCircle) {
  // A red just below 360°: 0.7 from pure red the short way round, 6.4 from the rose target.
  // Without the wrap it would be 179.3 from red and go to the rose.
  const std::vector<cv::Vec3b> targets = {{0, 0, 255}, {60, 0, 255}};
  const cv::Mat img(1, 1, CV_8UC3, cv::Scalar(6, 0, 255));
  cv::Mat labels;
  ap::labelColours(img, targets, labels, ap::LabelSpace::kHsl);
  EXPECT_EQ(labels.at<uchar>(0, 0), 0);
  // And the plain RGB distance agrees here (6 vs 54).
  ap::labelColours(img, targets, labels, ap::LabelSpace::kRgb);
  EXPECT_EQ(labels.at<uchar>(0, 0), 0);
  // Lightness dominates black / white in HSL.
  const std::vector<cv::Vec3b> bw = {{0, 0, 0}, {255, 255, 255}};
  cv::Mat px(1, 2, CV_8UC3);
  px.at<cv::Vec3b>(0, 0) = {90, 200, 240};  // light (L 0.65)
  px.at<cv::Vec3b>(0, 1) = {10, 60, 120};   // dark (L 0.25)
  ap::labelColours(px, bw, labels, ap::LabelSpace::kHsl);
  EXPECT_EQ(labels.at<uchar>(0, 0), 1);
  EXPECT_EQ(labels.at<uchar>(0, 1), 0);
}

// --- 4.1.6 ----------------------------------------------------------------------------------

TEST(TriangleMask, FitsInsideTheWhiteFieldOfAWarningSign) {
  const ap::ExtractionParams p;
  const std::vector<cv::Point> t = ap::triangleMask(p);
  ASSERT_EQ(t.size(), 3u);
  // Crop of a vertex-up sign of side s: face from (32, 0) to (0, 64) and (64, 64); its white
  // field is the face scaled about the centroid (32, 42.67) by (r_in - 0.085) / r_in.
  const double k = (1.0 / (2.0 * std::sqrt(3.0)) - 0.085) / (1.0 / (2.0 * std::sqrt(3.0)));
  const cv::Point2d g(32, 64 * 2.0 / 3.0);
  const cv::Point2d face[3] = {{32, 0}, {64, 64}, {0, 64}};
  std::vector<cv::Point2d> field;
  for (const auto& v : face) field.push_back(g + k * (v - g));
  std::vector<cv::Point2f> field_f(field.begin(), field.end());
  for (const cv::Point& v : t) {
    // Mask vertices are pixel indices: their centre is at + 0.5.
    const double d = cv::pointPolygonTest(field_f, cv::Point2f(v.x + 0.5f, v.y + 0.5f), true);
    EXPECT_GE(d, 1.0) << v;  // at least a pixel inside the white field
  }
  // Vertex up and about centred.
  EXPECT_LT(t[0].y, t[1].y);
  EXPECT_NEAR(t[0].x, 31.5, 1.0);
  EXPECT_EQ(t[1].y, t[2].y);
  // Large enough to hold a pictogram: at least half the white field's width.
  EXPECT_GT(t[1].x - t[2].x, 0.5 * k * 64);
}

TEST(SignExtraction, CircleKeepsThePictogramAndNothingOutsideRadius24) {
  for (const double s : {64.0, 40.0, 25.0}) {
    SCOPED_TRACE(s);
    const DrawnCircle d = drawCircleSign(s);
    cv::Mat out;
    ASSERT_TRUE(ap::extractSign(d.frame, d.bbox, ap::SignShape::kCircle, 0.5, out));
    ASSERT_EQ(out.type(), CV_8UC1);
    ASSERT_EQ(out.size(), cv::Size(64, 64));
    // Black where the bar and the stroke are (a crop pixel in from their edges).
    const cv::Rect bar = cropRect(d.bbox, d.bar, 1), digit = cropRect(d.bbox, d.digit, 1);
    EXPECT_EQ(countEq(out, bar, 0), bar.area());
    EXPECT_EQ(countEq(out, digit, 0), digit.area());
    // Nothing outside radius 24, though the red ring and the grey background are there.
    int outside_black = 0, inside_black = 0;
    for (int y = 0; y < 64; ++y)
      for (int x = 0; x < 64; ++x) {
        const bool black = out.at<uchar>(y, x) == 0;
        if (std::hypot(x - 31.5, y - 31.5) > 24.0)
          outside_black += black;
        else
          inside_black += black;
      }
    EXPECT_EQ(outside_black, 0);
    // No black besides the pictogram (allowing for its edges blurring at the smaller sizes).
    cv::Mat allowed = cv::Mat::zeros(64, 64, CV_8UC1);
    allowed(cropRect(d.bbox, d.bar, -3) & cv::Rect(0, 0, 64, 64)).setTo(255);
    allowed(cropRect(d.bbox, d.digit, -3) & cv::Rect(0, 0, 64, 64)).setTo(255);
    EXPECT_EQ(cv::countNonZero((out == 0) & (allowed == 0)), 0);
    EXPECT_GT(inside_black, bar.area() + digit.area());
  }
}

TEST(SignExtraction, MaskRemovesTheRimTheFillDidNotReach) {
  // A light (white-labelled) background at the corner stops Figure 4.16's fill before the red
  // ring; seeded at that corner only, the ring is left to the radius-24 mask.
  const DrawnCircle d = drawCircleSign(64);
  cv::Mat light(d.frame.size(), CV_8UC3, cv::Scalar(235, 235, 235));
  cv::Mat face = cv::Mat::zeros(d.frame.size(), CV_8UC1);
  cv::circle(face, {71, 61}, 33, cv::Scalar(255), cv::FILLED);  // the sign and 1 px of grey
  d.frame.copyTo(light, face);
  ap::ExtractionParams p;
  p.fill_from_edges = false;
  cv::Mat out;
  ASSERT_TRUE(ap::extractSign(light, d.bbox, ap::SignShape::kCircle, 0.5, out, p));
  int outside_black = 0;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x)
      outside_black += std::hypot(x - 31.5, y - 31.5) > 24.0 && out.at<uchar>(y, x) == 0;
  EXPECT_EQ(outside_black, 0);
  const cv::Rect bar = cropRect(d.bbox, d.bar, 1);
  EXPECT_EQ(countEq(out, bar, 0), bar.area());
}

TEST(SignExtraction, CircleBoxIsClampedToTheFrame) {
  DrawnCircle d = drawCircleSign(40, 0, 0);
  cv::Mat out;
  // A box partly outside the frame is clamped; one entirely outside fails.
  EXPECT_TRUE(
      ap::extractSign(d.frame, cv::Rect2d(-5, -5, 45, 45), ap::SignShape::kCircle, 0.5, out));
  EXPECT_EQ(out.size(), cv::Size(64, 64));
  EXPECT_FALSE(
      ap::extractSign(d.frame, cv::Rect2d(500, 500, 40, 40), ap::SignShape::kCircle, 0.5, out));
  EXPECT_TRUE(out.empty());
}

TEST(SignExtraction, TriangleKeepsThePictogramInsideTheMask) {
  for (const double s : {64.0, 36.0}) {
    SCOPED_TRACE(s);
    // Vertex-up warning sign of side s, box s wide and s √3/2 high, red border 0.085 s.
    cv::Mat frame(200, 240, CV_8UC3, kGrey);
    const double h = s * std::sqrt(3.0) / 2.0, x0 = 50, y0 = 40;
    const cv::Point2d apex(x0 + s / 2, y0), bl(x0, y0 + h), br(x0 + s, y0 + h);
    const cv::Point2d g = (apex + bl + br) / 3.0;
    const double k = (1.0 / (2.0 * std::sqrt(3.0)) - 0.085) / (1.0 / (2.0 * std::sqrt(3.0)));
    auto poly = [&](double scale) {
      std::vector<cv::Point> p;
      for (const cv::Point2d& v : {apex, br, bl}) {
        const cv::Point2d q = g + scale * (v - g) - cv::Point2d(0.5, 0.5);
        p.emplace_back(cvRound(q.x * 16), cvRound(q.y * 16));
      }
      return p;
    };
    cv::fillConvexPoly(frame, poly(1.0), kRed, cv::LINE_AA, 4);
    cv::fillConvexPoly(frame, poly(k), kWhite, cv::LINE_AA, 4);
    // A black pictogram about the centroid, and a black blob outside the mask's reach but
    // inside the box (bottom left corner: background there, so it must not survive).
    const cv::Rect picto(cvRound(g.x - 0.08 * s), cvRound(g.y - 0.12 * s), cvRound(0.16 * s),
                         cvRound(0.2 * s));
    cv::rectangle(frame, picto, kBlack, cv::FILLED);
    const cv::Rect2d box(x0, y0, s, h);
    cv::rectangle(frame, cv::Rect(int(x0), int(y0), 4, 4), kBlack, cv::FILLED);
    cv::Mat out;
    ASSERT_TRUE(ap::extractSign(frame, box, ap::SignShape::kTriangle, 0.5, out));
    ASSERT_EQ(out.size(), cv::Size(64, 64));
    const cv::Rect pc = cropRect(box, picto, 1);
    EXPECT_EQ(countEq(out, pc, 0), pc.area());
    cv::Mat mask = cv::Mat::zeros(64, 64, CV_8UC1);
    cv::fillConvexPoly(mask, ap::triangleMask(), cv::Scalar(255));
    EXPECT_EQ(cv::countNonZero((out == 0) & (mask == 0)), 0);  // nothing outside the mask
    const cv::Rect pc_out = cropRect(box, picto, -3);
    EXPECT_EQ(cv::countNonZero(out == 0) - countEq(out, pc_out, 0), 0);  // only the pictogram
  }
}

TEST(SignExtraction, SanityCheckRejectsADarkCrop) {
  const cv::Mat frame(120, 160, CV_8UC3, cv::Scalar(25, 25, 35));
  cv::Mat out;
  // Frame luminance as dark as the crop: even the largest gain leaves it non-white, so the
  // fill from the corner takes the centre too.
  EXPECT_FALSE(
      ap::extractSign(frame, cv::Rect2d(40, 30, 40, 40), ap::SignShape::kCircle, 0.1, out));
  EXPECT_TRUE(out.empty());
  EXPECT_FALSE(
      ap::extractSign(frame, cv::Rect2d(40, 30, 40, 35), ap::SignShape::kTriangle, 0.1, out));
  EXPECT_TRUE(out.empty());
}

TEST(SignExtraction, SanityCheckRejectsAPictogramJoinedToTheRim) {
  // The black bar runs into the red ring, so the fill from the corner reaches it through the
  // ring; it covers most of the centre region.
  DrawnCircle d = drawCircleSign(64);
  cv::rectangle(d.frame, cv::Rect(40, 30 + 16, 64, 32), kBlack, cv::FILLED);
  cv::Mat out;
  ap::ExtractionParams thesis;
  thesis.fill_depth_px = 0;  // the fill goes as deep as it connects
  EXPECT_FALSE(ap::extractSign(d.frame, d.bbox, ap::SignShape::kCircle, 0.5, out, thesis));
  // The same crop passes when the check is switched off (all of the centre may be reached).
  ap::ExtractionParams p = thesis;
  p.max_centre_filled = 1.0;
  EXPECT_TRUE(ap::extractSign(d.frame, d.bbox, ap::SignShape::kCircle, 0.5, out, p));
}

TEST(SignExtraction, FillDepthKeepsAPictogramJoinedToTheRim) {
  // A thin black bar from the ring to the centre, like the no-turn signs' red bar: the
  // thesis' fill erases it whole; with the default fill depth only its outer end goes.
  DrawnCircle d = drawCircleSign(64);
  const cv::Rect bar(d.bbox.x + 2, d.bbox.y + 30, 34, 5);  // from the ring to the middle
  cv::rectangle(d.frame, bar, kBlack, cv::FILLED);
  cv::Mat thesis_out, out;
  ap::ExtractionParams thesis;
  thesis.fill_depth_px = 0;
  thesis.max_centre_filled = 1.0;
  ASSERT_TRUE(ap::extractSign(d.frame, d.bbox, ap::SignShape::kCircle, 0.5, thesis_out, thesis));
  ASSERT_TRUE(ap::extractSign(d.frame, d.bbox, ap::SignShape::kCircle, 0.5, out));
  const cv::Rect core(20, 30, 12, 5);  // crop pixels of the bar inside the fill's reach
  EXPECT_EQ(countEq(thesis_out, core, 0), 0);
  EXPECT_EQ(countEq(out, core, 0), core.area());
}

TEST(SignExtraction, BrightnessCorrectionRescuesADimSign) {
  // The same sign at a quarter of the light: white is 64 (non-white as it is), and the frame's
  // luminance is low. Corrected, it extracts like the bright one.
  DrawnCircle d = drawCircleSign(48);
  cv::Mat dim;
  d.frame.convertTo(dim, CV_8UC3, 0.3);
  cv::Mat out;
  ap::ExtractionParams no_gain;
  no_gain.brightness.max_gain = no_gain.brightness.min_gain = 1.0;
  EXPECT_FALSE(ap::extractSign(dim, d.bbox, ap::SignShape::kCircle, 0.15, out, no_gain));
  ASSERT_TRUE(ap::extractSign(dim, d.bbox, ap::SignShape::kCircle, 0.15, out));
  const cv::Rect bar = cropRect(d.bbox, d.bar, 1);
  EXPECT_EQ(countEq(out, bar, 0), bar.area());
  EXPECT_GT(cv::countNonZero(out), 64 * 64 * 0.8);
}
