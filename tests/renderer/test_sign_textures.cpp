// Procedural sign pictures: format, alpha = the face's shape, border and background colours,
// pictograms that make every class of a family distinct, determinism, and the contact sheet.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <functional>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "ades/renderer/sign_textures.hpp"
#include "ades/sim/sign_catalog.hpp"

namespace ades::renderer {
namespace {

using sim::SignClass;
using sim::SignFamily;
using sim::SignShape;

const double kH = std::sqrt(3.0) / 4.0;  // half height of the triangle of side 1

// Face coordinates (x right, y up, square [-0.5, 0.5]^2) of pixel (col, row)'s centre.
cv::Point2d faceOf(int col, int row, int size) {
  return {(col + 0.5) / size - 0.5, 0.5 - (row + 0.5) / size};
}
// Pixel holding face point (x, y).
cv::Point pixelOf(double x, double y, int size) {
  return {static_cast<int>(std::floor((x + 0.5) * size)),
          static_cast<int>(std::floor((0.5 - y) * size))};
}

// Ideal face shapes, written independently of the code under test: circle of diameter 1,
// equilateral triangle of side 1 centred in the square (vertex up or down), regular octagon
// 1 across the flats with flats at top, bottom and sides, the whole square.
double idealArea(SignShape s) {
  switch (s) {
    case SignShape::kCircle:
      return M_PI / 4;
    case SignShape::kTriangle:
    case SignShape::kInvertedTriangle:
      return std::sqrt(3.0) / 4;
    case SignShape::kOctagon:
      return 2 * (std::sqrt(2.0) - 1);
    case SignShape::kRectangle:
      return 1.0;
  }
  return 0;
}

// Triangle edges as (unit inward normal, offset): inside when n.p + c >= 0 for all three.
std::vector<std::array<double, 3>> triangleEdges(bool inverted) {
  const double s = inverted ? -1 : 1;
  std::vector<std::array<double, 3>> e;
  e.push_back({0, s, kH});  // base: y >= -h (vertex up)
  for (double sx : {-1.0, 1.0}) {
    // Slanted sides through the apex (0, s h) and base corner (sx 0.5, -s h).
    const double nx = -sx * std::sqrt(3.0) / 2, ny = -s * 0.5;
    e.push_back({nx, ny, -(ny * s * kH)});
  }
  return e;
}

// Signed distance inside the ideal shape (positive inside), in face units.
double insideDistance(SignShape s, double x, double y) {
  switch (s) {
    case SignShape::kCircle:
      return 0.5 - std::hypot(x, y);
    case SignShape::kTriangle:
    case SignShape::kInvertedTriangle: {
      double d = 1e9;
      for (const auto& e : triangleEdges(s == SignShape::kInvertedTriangle))
        d = std::min(d, e[0] * x + e[1] * y + e[2]);
      return d;
    }
    case SignShape::kOctagon:
      return std::min({0.5 - std::abs(x), 0.5 - std::abs(y),
                       0.5 - (std::abs(x) + std::abs(y)) / std::sqrt(2.0)});
    case SignShape::kRectangle:
      return std::min(0.5 - std::abs(x), 0.5 - std::abs(y));
  }
  return 0;
}

bool isRed(const cv::Vec4b& p) {
  return p[2] > 150 && p[1] < 80 && p[0] < 100;
}
bool isWhite(const cv::Vec4b& p) {
  return p[0] > 200 && p[1] > 200 && p[2] > 200;
}
bool isBlue(const cv::Vec4b& p) {
  return p[0] > 110 && p[2] < 60 && p[0] > p[1] + 30;
}
bool isDark(const cv::Vec4b& p) {
  return p[0] < 70 && p[1] < 70 && p[2] < 70;
}

cv::Vec4b at(const cv::Mat& img, double x, double y) {
  const cv::Point q = pixelOf(x, y, img.cols);
  return img.at<cv::Vec4b>(q.y, q.x);
}

// Fraction of the opaque pixels within `region` (face coordinates) that satisfy pred.
double fraction(const cv::Mat& img, const std::function<bool(double, double)>& region,
                const std::function<bool(const cv::Vec4b&)>& pred) {
  int n = 0, hit = 0;
  for (int r = 0; r < img.rows; ++r)
    for (int c = 0; c < img.cols; ++c) {
      const cv::Point2d f = faceOf(c, r, img.cols);
      const cv::Vec4b& p = img.at<cv::Vec4b>(r, c);
      if (p[3] < 255 || !region(f.x, f.y)) continue;
      ++n;
      hit += pred(p) ? 1 : 0;
    }
  return n ? static_cast<double>(hit) / n : 0.0;
}

// Red-bordered faces: warning triangles, yield and the prohibition discs except the end of
// restrictions (which has no red).
bool redBordered(const SignClass& c) {
  if (c.family == SignFamily::kWarning || c.key == "yield") return true;
  return c.family == SignFamily::kProhibition && c.key != "end_of_restrictions";
}

const std::vector<SignClass>& all() {
  return sim::signCatalog();
}

struct Faces {
  std::vector<cv::Mat> img;  // at 256 px, catalog order
  Faces() {
    for (const auto& c : all()) img.push_back(drawSign(c, 256));
  }
};
const Faces& faces() {
  static const Faces f;
  return f;
}

TEST(SignTextures, SizeAndTypeAtEverySize) {
  for (int size : {16, 32, 64, 256, 512})
    for (const auto& c : all()) {
      const cv::Mat img = drawSign(c, size);
      ASSERT_EQ(img.type(), CV_8UC4) << c.key;
      EXPECT_EQ(img.rows, size) << c.key;
      EXPECT_EQ(img.cols, size) << c.key;
    }
  EXPECT_EQ(drawSign(all().front()).rows, 256);  // default size
}

TEST(SignTextures, AlphaIsTheFaceShape) {
  for (size_t i = 0; i < all().size(); ++i) {
    const SignClass& c = all()[i];
    const cv::Mat& img = faces().img[i];
    const int s = img.cols;
    double coverage = 0;
    int wrong = 0;
    for (int r = 0; r < s; ++r)
      for (int col = 0; col < s; ++col) {
        const int a = img.at<cv::Vec4b>(r, col)[3];
        coverage += a / 255.0;
        const cv::Point2d f = faceOf(col, r, s);
        const double d = insideDistance(c.shape, f.x, f.y) * s;  // px
        if (d > 1.5 && a != 255) ++wrong;
        if (d < -1.5 && a != 0) ++wrong;
      }
    EXPECT_NEAR(coverage / (s * s), idealArea(c.shape), 0.03 * idealArea(c.shape)) << c.key;
    EXPECT_EQ(wrong, 0) << c.key << ": alpha is not the " << sim::toString(c.shape);
  }
  // The triangle's corners and the circle's corners are transparent, the centre opaque.
  const cv::Mat tri = drawSign(*sim::findSignClass("bend_left"), 256);
  EXPECT_EQ(tri.at<cv::Vec4b>(2, 2)[3], 0);
  EXPECT_EQ(tri.at<cv::Vec4b>(2, 253)[3], 0);
  EXPECT_EQ(tri.at<cv::Vec4b>(253, 128)[3], 0);  // below the base (y < -h)
  EXPECT_EQ(tri.at<cv::Vec4b>(140, 128)[3], 255);
  const cv::Mat disc = drawSign(*sim::findSignClass("speed_limit_50"), 256);
  EXPECT_EQ(disc.at<cv::Vec4b>(5, 5)[3], 0);
  EXPECT_EQ(disc.at<cv::Vec4b>(128, 2)[3], 255);
}

TEST(SignTextures, AlphaEdgeIsAntiAliased) {
  const cv::Mat img = drawSign(*sim::findSignClass("speed_limit_50"), 256);
  int partial = 0;
  for (int r = 0; r < img.rows; ++r)
    for (int c = 0; c < img.cols; ++c) {
      const int a = img.at<cv::Vec4b>(r, c)[3];
      if (a > 0 && a < 255) ++partial;
    }
  // The circle's rim is about pi * 256 = 800 px long: most of its pixels are partial.
  EXPECT_GT(partial, 400);
  EXPECT_LT(partial, 2000);
}

TEST(SignTextures, RedBordersAroundWhiteFaces) {
  for (size_t i = 0; i < all().size(); ++i) {
    const SignClass& c = all()[i];
    if (!redBordered(c)) continue;
    const cv::Mat& img = faces().img[i];
    if (c.shape == SignShape::kCircle) {
      for (int k = 0; k < 72; ++k) {
        const double a = 2 * M_PI * k / 72;
        EXPECT_TRUE(isRed(at(img, 0.455 * std::cos(a), 0.455 * std::sin(a))))
            << c.key << " ring at " << k * 5 << " deg";
      }
      if (c.key == "no_entry") {
        // A red disc with a white bar.
        EXPECT_TRUE(isWhite(at(img, 0, 0)));
        EXPECT_TRUE(isWhite(at(img, 0.25, 0)));
        EXPECT_TRUE(isRed(at(img, 0, 0.25)));
        EXPECT_TRUE(isRed(at(img, 0, -0.25)));
        continue;
      }
      // The inner disc is not red (the diagonal bars of the prohibitions cross it).
      auto centre = [](double x, double y) { return std::hypot(x, y) < 0.3; };
      EXPECT_LT(fraction(img, centre, isRed), 0.4) << c.key << ": centre is red";
      // Just inside the ring the face is its background (white, or blue for the parking
      // prohibitions) except where a pictogram or the diagonal bar crosses.
      auto inside = [](double x, double y) {
        const double r = std::hypot(x, y);
        return r > 0.37 && r < 0.385;
      };
      const bool blue = c.key == "no_parking" || c.key == "no_stopping";
      EXPECT_GT(fraction(img, inside, blue ? isBlue : isWhite), 0.75) << c.key;
    } else {
      const bool inv = c.shape == SignShape::kInvertedTriangle;
      ASSERT_TRUE(c.shape == SignShape::kTriangle || inv) << c.key;
      const double sy = inv ? -1 : 1;
      const std::vector<cv::Point2d> v{{-0.5, -sy * kH}, {0.5, -sy * kH}, {0, sy * kH}};
      const cv::Point2d centroid(0, -sy * kH / 3);
      for (int e = 0; e < 3; ++e) {
        // Points along each edge, 0.04 inside it, away from the corners.
        const cv::Point2d a = v[e], b = v[(e + 1) % 3];
        const cv::Point2d t = (b - a) / cv::norm(b - a);
        cv::Point2d n(-t.y, t.x);
        if ((centroid - a).dot(n) < 0) n = -n;
        for (int k = 0; k <= 14; ++k) {
          const cv::Point2d q = a + (0.15 + 0.05 * k) * (b - a) + 0.04 * n;
          EXPECT_TRUE(isRed(at(img, q.x, q.y))) << c.key << " border at " << q;
        }
      }
      const double cy = (inv ? 1 : -1) * kH / 3;  // centroid
      auto centre = [cy](double x, double y) { return std::hypot(x, y - cy) < 0.15; };
      EXPECT_LT(fraction(img, centre, isRed), 0.05) << c.key << ": centre is red";
      // A band just inside the border is white.
      auto band = [&](double x, double y) {
        const double d = insideDistance(c.shape, x, y);
        return d > 0.1 && d < 0.11;
      };
      EXPECT_GT(fraction(img, band, isWhite), 0.9) << c.key;
      if (c.key == "yield") {
        auto inner = [&](double x, double y) { return insideDistance(c.shape, x, y) > 0.1; };
        EXPECT_GT(fraction(img, inner, isWhite), 0.99);
      } else {
        // Warning signs carry a black pictogram.
        auto inner = [&](double x, double y) { return insideDistance(c.shape, x, y) > 0.1; };
        EXPECT_GT(fraction(img, inner, isDark), 0.05) << c.key << ": no black pictogram";
      }
    }
  }
}

TEST(SignTextures, BlueFacesAreMostlyBlue) {
  for (size_t i = 0; i < all().size(); ++i) {
    const SignClass& c = all()[i];
    const cv::Mat& img = faces().img[i];
    auto face = [](double, double) { return true; };
    if (c.family == SignFamily::kInformational ||
        (c.family == SignFamily::kRegulatory && c.shape == SignShape::kCircle)) {
      EXPECT_GT(fraction(img, face, isBlue), 0.5) << c.key;
      EXPECT_GT(fraction(img, face, isWhite), 0.04) << c.key << ": no white symbol";
      EXPECT_LT(fraction(img, face, isRed), 0.1) << c.key;
    }
    if (c.key == "no_parking" || c.key == "no_stopping") {
      auto disc = [](double x, double y) { return std::hypot(x, y) < 0.38; };
      EXPECT_GT(fraction(img, disc, isBlue), 0.5) << c.key;
    }
  }
}

TEST(SignTextures, StopAndEndOfRestrictionsColours) {
  auto face = [](double, double) { return true; };
  const cv::Mat stop = drawSign(*sim::findSignClass("stop"), 256);
  EXPECT_GT(fraction(stop, face, isRed), 0.55);
  EXPECT_GT(fraction(stop, face, isWhite), 0.12);  // rim and DUR
  EXPECT_TRUE(isRed(at(stop, 0, 0.3)));
  EXPECT_TRUE(isWhite(at(stop, 0, 0.49)));  // white rim

  const cv::Mat end = drawSign(*sim::findSignClass("end_of_restrictions"), 256);
  EXPECT_EQ(fraction(end, face, isRed), 0.0);
  EXPECT_GT(fraction(end, face, isWhite), 0.6);
  EXPECT_GT(fraction(end, face, isDark), 0.03);  // the diagonal stripes
  // Stripes run bottom left to top right: dark on that diagonal, white on the other.
  auto diag = [](double x, double y) { return std::abs(x - y) < 0.02 && std::hypot(x, y) < 0.4; };
  auto anti = [](double x, double y) {
    return std::abs(x + y) < 0.02 && std::hypot(x, y) > 0.2 && std::hypot(x, y) < 0.4;
  };
  EXPECT_GT(fraction(end, diag, isDark), 0.3);
  EXPECT_GT(fraction(end, anti, isWhite), 0.9);
}

// Centroid x of the pixels satisfying pred within region.
double centroidX(const cv::Mat& img, const std::function<bool(double, double)>& region,
                 const std::function<bool(const cv::Vec4b&)>& pred) {
  double sum = 0;
  int n = 0;
  for (int r = 0; r < img.rows; ++r)
    for (int c = 0; c < img.cols; ++c) {
      const cv::Point2d f = faceOf(c, r, img.cols);
      if (region(f.x, f.y) && pred(img.at<cv::Vec4b>(r, c)) && img.at<cv::Vec4b>(r, c)[3] == 255) {
        sum += f.x;
        ++n;
      }
    }
  return n ? sum / n : 0;
}

TEST(SignTextures, DirectionalPictogramsPointTheRightWay) {
  auto img = [](const char* key) { return drawSign(*sim::findSignClass(key), 256); };
  auto upper = [](double, double y) { return y > -0.02; };
  auto lower = [](double, double y) { return y < -0.05; };
  // A bend sign's arrow leaves its stem towards the side of the bend.
  auto head = [](double, double y) { return y > -0.05; };
  auto stem = [](double, double y) { return y < -0.2; };
  for (const char* key : {"bend_left", "double_bend_left"}) {
    EXPECT_LT(centroidX(img(key), head, isDark), centroidX(img(key), stem, isDark) - 0.05) << key;
  }
  for (const char* key : {"bend_right", "double_bend_right"}) {
    EXPECT_GT(centroidX(img(key), head, isDark), centroidX(img(key), stem, isDark) + 0.05) << key;
  }
  EXPECT_LT(centroidX(img("turn_left"), upper, isWhite), -0.03);
  EXPECT_GT(centroidX(img("turn_right"), upper, isWhite), 0.03);
  EXPECT_LT(centroidX(img("no_left_turn"), upper, isDark), -0.03);
  EXPECT_GT(centroidX(img("no_right_turn"), upper, isDark), 0.03);
  // Keep right: the arrow points down to the right.
  EXPECT_GT(centroidX(img("keep_right"), lower, isWhite), 0.03);
  EXPECT_LT(centroidX(img("keep_left"), lower, isWhite), -0.03);
  // Narrowing: the narrowed side's edge moves in, so the top of the road shifts away from it.
  auto top = [](double, double y) { return y > -0.04 && y < 0.05; };
  EXPECT_LT(centroidX(img("road_narrows_right"), top, isDark), -0.005);
  EXPECT_GT(centroidX(img("road_narrows_left"), top, isDark), 0.005);
  EXPECT_NEAR(centroidX(img("road_narrows_both"), top, isDark), 0.0, 0.004);
  // No overtaking: the red car is the left one.
  EXPECT_LT(
      centroidX(
          img("no_overtaking"), [](double x, double y) { return std::hypot(x, y) < 0.38; }, isRed),
      -0.05);
}

TEST(SignTextures, MirroredPairsAreMirrorImages) {
  for (const auto& [a, b] :
       std::vector<std::pair<const char*, const char*>>{{"bend_left", "bend_right"},
                                                        {"double_bend_left", "double_bend_right"},
                                                        {"turn_left", "turn_right"},
                                                        {"keep_left", "keep_right"}}) {
    const cv::Mat l = drawSign(*sim::findSignClass(a), 128);
    const cv::Mat r = drawSign(*sim::findSignClass(b), 128);
    cv::Mat flipped;
    cv::flip(l, flipped, 1);
    EXPECT_LT(cv::norm(flipped, r, cv::NORM_L1) / r.total(), 2.0) << a << " / " << b;
    EXPECT_GT(cv::norm(l, r, cv::NORM_L1) / r.total(), 20.0) << a << " / " << b;
  }
}

// Fraction of pixels where two pictures differ clearly in some channel.
double differing(const cv::Mat& a, const cv::Mat& b) {
  int n = 0;
  for (int r = 0; r < a.rows; ++r)
    for (int c = 0; c < a.cols; ++c) {
      const cv::Vec4b p = a.at<cv::Vec4b>(r, c), q = b.at<cv::Vec4b>(r, c);
      for (int k = 0; k < 4; ++k)
        if (std::abs(p[k] - q[k]) > 40) {
          ++n;
          break;
        }
    }
  return static_cast<double>(n) / a.total();
}

TEST(SignTextures, ClassesOfAFamilyAreDistinct) {
  double least = 1;
  std::string least_pair;
  for (size_t i = 0; i < all().size(); ++i)
    for (size_t j = i + 1; j < all().size(); ++j) {
      if (all()[i].family != all()[j].family) continue;
      const double d = differing(faces().img[i], faces().img[j]);
      EXPECT_GT(d, 0.02) << all()[i].key << " vs " << all()[j].key;
      if (d < least) {
        least = d;
        least_pair = all()[i].key + " vs " + all()[j].key;
      }
    }
  std::cout << "closest pair: " << least_pair << " (" << least * 100 << "% of pixels)\n";
}

TEST(SignTextures, Deterministic) {
  for (size_t i = 0; i < all().size(); ++i) {
    const cv::Mat again = drawSign(all()[i], 256);
    EXPECT_EQ(cv::norm(again, faces().img[i], cv::NORM_INF), 0.0) << all()[i].key;
  }
}

TEST(SignTextures, SmallAndLargeSizesKeepTheShape) {
  for (int size : {16, 512})
    for (const auto& c : all()) {
      const cv::Mat img = drawSign(c, size);
      double coverage = 0;
      for (int r = 0; r < size; ++r)
        for (int col = 0; col < size; ++col) coverage += img.at<cv::Vec4b>(r, col)[3] / 255.0;
      const double tol = 0.03;
      EXPECT_NEAR(coverage / (size * size), idealArea(c.shape), tol * idealArea(c.shape))
          << c.key << " at " << size;
    }
  // At 16 px a speed limit is still a red ring around a white face.
  const cv::Mat small = drawSign(*sim::findSignClass("speed_limit_50"), 16);
  EXPECT_TRUE(isRed(small.at<cv::Vec4b>(8, 0)));
  EXPECT_TRUE(isRed(small.at<cv::Vec4b>(0, 8)));
}

TEST(SignTextures, WholeCatalogDrawsQuickly) {
  const auto t0 = std::chrono::steady_clock::now();
  for (const auto& c : all()) drawSign(c, 256);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << all().size() << " faces at 256 px in " << s * 1000 << " ms\n";
#ifdef NDEBUG
  EXPECT_LT(s, 1.0);
#else
  EXPECT_LT(s, 5.0);  // unoptimised build
#endif
}

TEST(SignTextures, ClassesWithoutAPictogramGetTheirFamilysPlainFace) {
  const SignClass custom{999,      "custom_warning",     "",
                         "Custom", SignFamily::kWarning, SignShape::kTriangle};
  const cv::Mat img = drawSign(custom, 128);
  ASSERT_EQ(img.type(), CV_8UC4);
  auto inner = [](double x, double y) { return insideDistance(SignShape::kTriangle, x, y) > 0.1; };
  auto rim = [](double x, double y) {
    const double d = insideDistance(SignShape::kTriangle, x, y);
    return d > 0.01 && d < 0.07;
  };
  EXPECT_GT(fraction(img, inner, isWhite), 0.99);
  EXPECT_GT(fraction(img, rim, isRed), 0.99);
  const SignClass round{998,      "custom_mandatory",      "",
                        "Custom", SignFamily::kRegulatory, SignShape::kCircle};
  EXPECT_GT(fraction(
                drawSign(round, 128), [](double, double) { return true; }, isBlue),
            0.97);
}

TEST(SignTextures, ContactSheetHasOneCellPerClass) {
  const int cell = 96;
  const cv::Mat sheet = catalogContactSheet(cell);
  const int n = static_cast<int>(all().size());
  const int cols = kContactSheetColumns;
  const int rows = (n + cols - 1) / cols;
  ASSERT_EQ(sheet.type(), CV_8UC3);
  ASSERT_EQ(sheet.cols, cols * cell);
  ASSERT_EQ(sheet.rows, rows * cell);
  const cv::Vec3b grey(128, 128, 128);
  for (int i = 0; i < rows * cols; ++i) {
    const cv::Rect r((i % cols) * cell, (i / cols) * cell, cell, cell);
    const cv::Mat cellImg = sheet(r);
    int non_grey = 0, contrast = 0, dark = 0;
    for (int y = 0; y < cell; ++y)
      for (int x = 0; x < cell; ++x) {
        const cv::Vec3b p = cellImg.at<cv::Vec3b>(y, x);
        if (p != grey) ++non_grey;
        if (std::abs(p[0] - 128) > 80 || std::abs(p[1] - 128) > 80 || std::abs(p[2] - 128) > 80)
          ++contrast;
        if (y > cell * 0.7 && p[0] < 40 && p[1] < 40 && p[2] < 40) ++dark;
      }
    if (i < n) {
      EXPECT_GT(non_grey, cell * cell / 5) << "cell " << i << " (" << all()[i].key << ")";
      EXPECT_GT(contrast, cell * cell / 8) << "cell " << i << ": no face";
      EXPECT_GT(dark, 20) << "cell " << i << ": no label";
    } else {
      EXPECT_EQ(non_grey, 0) << "cell " << i << " should be empty";
    }
  }
  // Cell size changes the sheet accordingly.
  const cv::Mat big = catalogContactSheet(160);
  EXPECT_EQ(big.cols, cols * 160);
  EXPECT_EQ(big.rows, rows * 160);
}

}  // namespace
}  // namespace ades::renderer
