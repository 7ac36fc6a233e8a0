// Procedural sign faces: every class of the catalog drawn with OpenCV from its specification
// (face shape, border, standard colours, pictogram), anti-aliased, at any size.
//
// Drawing happens in face coordinates: x right, y up, the picture's square is [-0.5, 0.5]^2
// (the convention of sim::signOutline). Colours are drawn with cv::LINE_AA at two to eight
// times the requested size and box-filtered down; the colour outside the face is its
// outermost colour, so edge pixels do not fringe when the picture is blended or mip-mapped.
// The alpha is the exact pixel coverage of sim::signOutline(shape), the outline ground truth
// projects.
#include "ades/renderer/sign_textures.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>
#include <random>

namespace ades::renderer {
namespace {

// --- Colours (BGR) --------------------------------------------------------------------------

const cv::Scalar kRed(46, 16, 200);  ///< RGB(200, 16, 46)
const cv::Scalar kWhite(255, 255, 255);
const cv::Scalar kBlue(147, 82, 0);     ///< RGB(0, 82, 147)
const cv::Scalar kYellow(0, 190, 255);  ///< RGB(255, 190, 0), amber
const cv::Scalar kGreen(80, 150, 0);    ///< RGB(0, 150, 80)
const cv::Scalar kBlack(20, 20, 20);
const cv::Scalar kGrey(110, 110, 110);
const cv::Scalar kSheetGrey(128, 128, 128);

// --- Face geometry (units of the face size) --------------------------------------------------

const double kSqrt3 = std::sqrt(3.0);
const double kTriHalfHeight = kSqrt3 / 4.0;  ///< the triangle spans y in [-h, h]
const double kTriInradius = 1.0 / (2.0 * kSqrt3);
const double kTriBorder = 0.085;      ///< red border of triangles, perpendicular to the edges
const double kRingInner = 0.4;        ///< red ring of circles: 0.1 of the size wide
const double kBarWidth = 0.09;        ///< red diagonal bar of prohibitions
const double kWarningScale = 0.97;    ///< warning pictograms' scale as drawn
const double kWarningLift = 0.028;    ///< warning pictograms' upward shift as drawn
constexpr int kSupersampledPx = 512;  ///< colours are drawn at about this size, at least 2x

constexpr int kShift = 8;  ///< fractional bits of the drawing coordinates
constexpr double kOne = 1 << kShift;

struct V2 {
  double x = 0, y = 0;
};
V2 operator+(V2 a, V2 b) {
  return {a.x + b.x, a.y + b.y};
}
V2 operator-(V2 a, V2 b) {
  return {a.x - b.x, a.y - b.y};
}
V2 operator*(double s, V2 a) {
  return {s * a.x, s * a.y};
}
double length(V2 a) {
  return std::hypot(a.x, a.y);
}
V2 unit(V2 a) {
  const double l = length(a);
  return l > 0 ? V2{a.x / l, a.y / l} : V2{0, 0};
}
V2 perp(V2 a) {
  return {-a.y, a.x};
}  ///< a turned 90 degrees counter-clockwise
V2 polar(double r, double deg) {
  const double a = deg * M_PI / 180.0;
  return {r * std::cos(a), r * std::sin(a)};
}

/// Points of a circular arc around c, radius r, from angle a0 to a1 (degrees, ccw positive).
std::vector<V2> arc(V2 c, double r, double a0, double a1) {
  const int n = std::max(4, static_cast<int>(std::ceil(std::abs(a1 - a0) / 6.0)));
  std::vector<V2> pts;
  for (int i = 0; i <= n; ++i) pts.push_back(c + polar(r, a0 + (a1 - a0) * i / n));
  return pts;
}

/// A path built by walking: forward() and turn() (left positive) append points.
class Turtle {
 public:
  Turtle(V2 start, double heading_deg) : pos_(start), heading_(heading_deg) {
    pts_.push_back(pos_);
  }
  Turtle& forward(double len) {
    pos_ = pos_ + polar(len, heading_);
    pts_.push_back(pos_);
    return *this;
  }
  /// Arc of the given radius through `deg` degrees: left turn for deg > 0, right for deg < 0.
  Turtle& turn(double radius, double deg) {
    const double side = deg > 0 ? 90.0 : -90.0;
    const V2 c = pos_ + polar(radius, heading_ + side);
    const double a0 = heading_ - side;
    const auto pts = arc(c, radius, a0, a0 + deg);
    pts_.insert(pts_.end(), pts.begin() + 1, pts.end());
    pos_ = pts.back();
    heading_ += deg;
    return *this;
  }
  const std::vector<V2>& points() const { return pts_; }
  V2 pos() const { return pos_; }
  V2 dir() const { return polar(1.0, heading_); }

 private:
  V2 pos_;
  double heading_;
  std::vector<V2> pts_;
};

/// Draws in face coordinates on a BGR canvas of size_px squared.
class Painter {
 public:
  Painter(int size_px, const cv::Scalar& base)
      : size_(size_px), img_(size_px, size_px, CV_8UC3, base) {}

  cv::Mat& image() { return img_; }
  int size() const { return size_; }
  /// Mirror left-right (x -> -x) everything but text until reset.
  void setMirror(bool m) { mirror_ = m; }
  /// Draw everything scaled by `scale` about the origin, then shifted by `offset`, until reset.
  void setTransform(double scale, V2 offset) {
    scale_ = scale;
    offset_ = offset;
  }

  /// Face point to fixed-point pixel coordinates; the square [-0.5, 0.5]^2 covers the pixel
  /// area [0, size] exactly (pixel centres are at integer + 0.5 of it).
  cv::Point px(V2 p) const {
    p = offset_ + scale_ * V2{mirror_ ? -p.x : p.x, p.y};
    const double x = (p.x + 0.5) * size_ - 0.5;
    const double y = (0.5 - p.y) * size_ - 0.5;
    return {static_cast<int>(std::lround(x * kOne)), static_cast<int>(std::lround(y * kOne))};
  }

  void fill(const std::vector<V2>& poly, const cv::Scalar& c) {
    std::vector<cv::Point> pts;
    for (const V2& p : poly) pts.push_back(px(p));
    const std::vector<std::vector<cv::Point>> polys{pts};
    cv::fillPoly(img_, polys, c, cv::LINE_AA, kShift);
  }

  void disc(V2 centre, double r, const cv::Scalar& c) {
    cv::circle(img_, px(centre), static_cast<int>(std::lround(scale_ * r * size_ * kOne)), c,
               cv::FILLED, cv::LINE_AA, kShift);
  }

  void ring(V2 centre, double r, double width, const cv::Scalar& c) {
    std::vector<V2> outer = arc(centre, r + width / 2, 0, 360);
    std::vector<V2> inner = arc(centre, r - width / 2, 360, 0);
    // One polygon: outer ring ccw, a cut, inner ring cw (even-odd is not needed: the cut has
    // zero width).
    outer.insert(outer.end(), inner.begin(), inner.end());
    fill(outer, c);
  }

  void rect(double x0, double y0, double x1, double y1, const cv::Scalar& c) {
    fill({{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, c);
  }

  /// A thick polyline of the given width with round joins; round or butt ends.
  void stroke(const std::vector<V2>& path, double width, const cv::Scalar& c,
              bool round_caps = true) {
    for (size_t i = 0; i + 1 < path.size(); ++i) {
      const V2 n = (width / 2) * unit(perp(path[i + 1] - path[i]));
      fill({path[i] + n, path[i + 1] + n, path[i + 1] - n, path[i] - n}, c);
    }
    for (size_t i = 0; i < path.size(); ++i) {
      const bool end = i == 0 || i + 1 == path.size();
      if (!end || round_caps) disc(path[i], width / 2, c);
    }
  }

  /// Filled arrow head: tip, pointing along dir, of the given length and half width.
  void arrowHead(V2 tip, V2 dir, double len, double half_width, const cv::Scalar& c) {
    const V2 d = unit(dir);
    const V2 base = tip - len * d;
    fill({tip, base + half_width * perp(d), base - half_width * perp(d)}, c);
  }

  /// Stroke of a turtle path ending in an arrow head that continues its last heading.
  void arrow(const Turtle& t, double width, double head_len, double head_half_width,
             const cv::Scalar& c) {
    stroke(t.points(), width, c, false);
    arrowHead(t.pos() + head_len * t.dir(), t.dir(), head_len, head_half_width, c);
  }

  /// Text centred on `centre` and scaled into a box of w x h (face units); with keep_aspect
  /// false it fills the box exactly (condensed numerals), else it fits inside it.
  void text(const std::string& s, V2 centre, double w, double h, const cv::Scalar& c,
            bool keep_aspect, double weight = 0.15, int font = cv::FONT_HERSHEY_SIMPLEX) {
    const cv::Mat glyphs = textMask(s, font, weight);
    centre = offset_ + scale_ * centre;
    double tw = scale_ * w * size_, th = scale_ * h * size_;
    if (keep_aspect) {
      const double k = std::min(tw / glyphs.cols, th / glyphs.rows);
      tw = glyphs.cols * k;
      th = glyphs.rows * k;
    }
    const int iw = std::max(1, static_cast<int>(std::lround(tw)));
    const int ih = std::max(1, static_cast<int>(std::lround(th)));
    cv::Mat m;
    cv::resize(glyphs, m, {iw, ih}, 0, 0, cv::INTER_AREA);
    const double cx = (centre.x + 0.5) * size_, cy = (0.5 - centre.y) * size_;
    const int x0 = static_cast<int>(std::lround(cx - iw / 2.0));
    const int y0 = static_cast<int>(std::lround(cy - ih / 2.0));
    for (int y = 0; y < ih; ++y) {
      const int iy = y0 + y;
      if (iy < 0 || iy >= size_) continue;
      for (int x = 0; x < iw; ++x) {
        const int ix = x0 + x;
        if (ix < 0 || ix >= size_) continue;
        const double a = m.at<uchar>(y, x) / 255.0;
        if (a <= 0) continue;
        cv::Vec3b& p = img_.at<cv::Vec3b>(iy, ix);
        for (int k = 0; k < 3; ++k) p[k] = cv::saturate_cast<uchar>(p[k] + (c[k] - p[k]) * a);
      }
    }
  }

 private:
  /// Tight white-on-black mask of the text, drawn large (about 100 px tall).
  static cv::Mat textMask(const std::string& s, int font, double weight) {
    const double scale = 4.0;
    int baseline = 0;
    const cv::Size probe = cv::getTextSize(s, font, scale, 1, &baseline);
    const int thick = std::max(1, static_cast<int>(std::lround(weight * probe.height)));
    const cv::Size sz = cv::getTextSize(s, font, scale, thick, &baseline);
    const int pad = thick + 4;
    cv::Mat m = cv::Mat::zeros(sz.height + baseline + 2 * pad, sz.width + 2 * pad, CV_8U);
    cv::putText(m, s, {pad, pad + sz.height}, font, scale, cv::Scalar(255), thick, cv::LINE_AA);
    return m(cv::boundingRect(m)).clone();
  }

  int size_;
  cv::Mat img_;
  bool mirror_ = false;
  double scale_ = 1.0;
  V2 offset_;
};

std::vector<V2> outline(sim::SignShape shape) {
  std::vector<V2> o;
  for (const auto& p : sim::signOutline(shape)) o.push_back({p[0], p[1]});
  return o;
}

/// The outline shrunk towards `centre` by factor k.
std::vector<V2> scaled(const std::vector<V2>& poly, V2 centre, double k) {
  std::vector<V2> o;
  for (const V2& p : poly) o.push_back(centre + k * (p - centre));
  return o;
}

/// Exact anti-aliased mask of a convex polygon (face coordinates): each pixel is the area of
/// its square inside the polygon, 0..255.
cv::Mat coverage(const std::vector<V2>& poly, int size) {
  // Half-planes n.q + c >= 0 in pixel coordinates (pixel (col, row) covers [col, col + 1] x
  // [row, row + 1]), n of unit length.
  std::vector<cv::Point2d> v;
  for (const V2& f : poly) v.push_back({(f.x + 0.5) * size, (0.5 - f.y) * size});
  double area2 = 0;
  for (size_t i = 0; i < v.size(); ++i) area2 += v[i].cross(v[(i + 1) % v.size()]);
  std::vector<std::array<double, 3>> half;
  for (size_t i = 0; i < v.size(); ++i) {
    const cv::Point2d a = v[i], b = v[(i + 1) % v.size()];
    cv::Point2d n(-(b.y - a.y), b.x - a.x);  // left of a->b
    if (area2 < 0) n = -n;
    n /= cv::norm(n);
    half.push_back({n.x, n.y, -n.dot(a)});
  }
  cv::Mat m = cv::Mat::zeros(size, size, CV_8U);
  const double kHalfDiag = std::sqrt(0.5);
  std::vector<cv::Point2d> cell, next;
  for (int r = 0; r < size; ++r)
    for (int c = 0; c < size; ++c) {
      const cv::Point2d q(c + 0.5, r + 0.5);
      double d = 1e9;
      for (const auto& h : half) d = std::min(d, h[0] * q.x + h[1] * q.y + h[2]);
      if (d <= -kHalfDiag) continue;
      if (d >= kHalfDiag) {
        m.at<uchar>(r, c) = 255;
        continue;
      }
      // Clip the pixel's square against every half-plane (Sutherland-Hodgman).
      cell = {{c + 0.0, r + 0.0}, {c + 1.0, r + 0.0}, {c + 1.0, r + 1.0}, {c + 0.0, r + 1.0}};
      for (const auto& h : half) {
        next.clear();
        for (size_t i = 0; i < cell.size(); ++i) {
          const cv::Point2d a = cell[i], b = cell[(i + 1) % cell.size()];
          const double da = h[0] * a.x + h[1] * a.y + h[2], db = h[0] * b.x + h[1] * b.y + h[2];
          if (da >= 0) next.push_back(a);
          if ((da >= 0) != (db >= 0)) next.push_back(a + (da / (da - db)) * (b - a));
        }
        cell.swap(next);
        if (cell.empty()) break;
      }
      double a2 = 0;
      for (size_t i = 0; i < cell.size(); ++i) a2 += cell[i].cross(cell[(i + 1) % cell.size()]);
      m.at<uchar>(r, c) = cv::saturate_cast<uchar>(std::abs(a2) / 2 * 255);
    }
  return m;
}

// --- Backgrounds -----------------------------------------------------------------------------

enum class Face {
  kRedTriangle,  ///< red-bordered white triangle (vertex up or down by shape)
  kRedRing,      ///< red-bordered white disc
  kRedDisc,      ///< red disc (no entry)
  kRedRingBlue,  ///< red-bordered blue disc (no parking, no stopping)
  kEndDisc,      ///< white disc, thin grey rim (end of restrictions)
  kBlueDisc,     ///< blue disc (mandatory)
  kBlueSquare,   ///< blue square with a thin white frame (information)
  kStopOctagon,  ///< red octagon with a white rim
};

cv::Scalar baseColour(Face f) {
  switch (f) {
    case Face::kRedTriangle:
    case Face::kRedRing:
    case Face::kRedDisc:
    case Face::kRedRingBlue:
      return kRed;
    case Face::kEndDisc:
      return kGrey;
    case Face::kBlueDisc:
    case Face::kBlueSquare:
      return kBlue;
    case Face::kStopOctagon:
      return kWhite;
  }
  return kWhite;
}

void drawFace(Painter& p, Face f, sim::SignShape shape) {
  switch (f) {
    case Face::kRedTriangle: {
      const bool down = shape == sim::SignShape::kInvertedTriangle;
      const V2 centroid{0, (down ? 1 : -1) * kTriHalfHeight / 3};
      p.fill(scaled(outline(shape), centroid, (kTriInradius - kTriBorder) / kTriInradius), kWhite);
      break;
    }
    case Face::kRedRing:
      p.disc({0, 0}, kRingInner, kWhite);
      break;
    case Face::kRedDisc:
      break;
    case Face::kRedRingBlue:
      p.disc({0, 0}, kRingInner, kBlue);
      break;
    case Face::kEndDisc:
      p.disc({0, 0}, 0.485, kWhite);
      break;
    case Face::kBlueDisc:
      break;
    case Face::kBlueSquare: {
      const double a = 0.455, b = 0.435;
      p.fill({{-a, -a}, {a, -a}, {a, a}, {-a, a}}, kWhite);
      p.fill({{-b, -b}, {b, -b}, {b, b}, {-b, b}}, kBlue);
      break;
    }
    case Face::kStopOctagon: {
      p.fill(scaled(outline(sim::SignShape::kOctagon), {0, 0}, 0.95), kRed);
      break;
    }
  }
}

// --- Pictogram parts -------------------------------------------------------------------------

/// Walking figure, feet at `feet`, of the given height; facing right.
void person(Painter& p, V2 feet, double height, const cv::Scalar& c, double stride = 1.0) {
  auto at = [&](double x, double y) { return feet + height * V2{x, y}; };
  const double limb = 0.12 * height;
  p.disc(at(0.07, 0.90), 0.085 * height, c);
  p.stroke({at(0.05, 0.76), at(0.0, 0.46)}, 0.17 * height, c);
  p.stroke({at(0.0, 0.46), at(-0.11 * stride, 0.24), at(-0.24 * stride, 0.03)}, limb, c);
  p.stroke({at(0.0, 0.46), at(0.11 * stride, 0.25), at(0.21 * stride, 0.03)}, limb, c);
  p.stroke({at(0.03, 0.72), at(-0.10, 0.57), at(-0.15, 0.44)}, 0.09 * height, c);
  p.stroke({at(0.05, 0.72), at(0.15, 0.59), at(0.25, 0.52)}, 0.09 * height, c);
}

/// Car seen from behind, centred on c, of the given width.
void carRear(Painter& p, V2 c, double w, const cv::Scalar& col) {
  auto at = [&](double x, double y) { return c + w * V2{x, y}; };
  // Body and cabin as one silhouette, wheels below.
  p.fill({at(-0.5, -0.25), at(0.5, -0.25), at(0.5, 0.05), at(0.36, 0.12), at(0.27, 0.42),
          at(-0.27, 0.42), at(-0.36, 0.12), at(-0.5, 0.05)},
         col);
  p.rect(c.x - 0.46 * w, c.y - 0.42 * w, c.x - 0.26 * w, c.y - 0.2 * w, col);
  p.rect(c.x + 0.26 * w, c.y - 0.42 * w, c.x + 0.46 * w, c.y - 0.2 * w, col);
}

/// Red diagonal bar of a prohibition, top left to bottom right, drawn over the pictogram.
void prohibitionBar(Painter& p, double deg = 135) {
  p.setMirror(false);
  const V2 a = polar(0.45, deg), b = polar(0.45, deg + 180);
  p.stroke({a, b}, kBarWidth, kRed, false);
}

// --- Warning pictograms (black on the white triangle, centred about (0, -0.12)) --------------

void bend(Painter& p) {
  Turtle t({0.07, -0.31}, 90);
  t.forward(0.16).turn(0.15, 55);
  p.arrow(t, 0.06, 0.10, 0.07, kBlack);
}

void doubleBend(Painter& p) {
  Turtle t({0.075, -0.33}, 90);
  t.forward(0.05).turn(0.11, 60).forward(0.05).turn(0.11, -80);
  p.arrow(t, 0.055, 0.10, 0.065, kBlack);
}

void crossroads(Painter& p) {
  p.stroke({{0, -0.32}, {0, 0.10}}, 0.07, kBlack, false);
  p.stroke({{-0.18, -0.13}, {0.18, -0.13}}, 0.07, kBlack, false);
}

void sideRoadRight(Painter& p) {
  p.stroke({{0, -0.32}, {0, 0.10}}, 0.08, kBlack, false);
  p.stroke({{0, -0.09}, {0.17, -0.09}}, 0.055, kBlack, false);
}

void pedestrianAhead(Painter& p) {
  for (int i = 0; i < 5; ++i) {
    const double x = -0.2 + 0.1 * i;
    p.rect(x - 0.03, -0.33, x + 0.03, -0.29, kBlack);
  }
  person(p, {-0.01, -0.27}, 0.36, kBlack);
}

void children(Painter& p) {
  person(p, {-0.08, -0.31}, 0.34, kBlack, 1.2);
  person(p, {0.11, -0.31}, 0.25, kBlack, 1.2);
  p.stroke({{0.0, -0.13}, {0.06, -0.16}}, 0.022, kBlack);  // holding hands
}

void roadWorks(Painter& p) {
  // Worker leaning on a shovel, a heap of earth to the right.
  p.disc({-0.05, 0.02}, 0.035, kBlack);
  p.stroke({{-0.07, -0.03}, {-0.02, -0.15}}, 0.06, kBlack);                      // torso
  p.stroke({{-0.02, -0.15}, {-0.10, -0.22}, {-0.12, -0.31}}, 0.042, kBlack);     // leg
  p.stroke({{-0.02, -0.15}, {0.04, -0.23}, {0.03, -0.31}}, 0.042, kBlack);       // leg
  p.stroke({{-0.06, -0.05}, {-0.12, -0.10}, {-0.07, -0.15}}, 0.032, kBlack);     // arm
  p.stroke({{-0.15, -0.05}, {0.06, -0.23}}, 0.022, kBlack);                      // handle
  p.fill({{0.04, -0.20}, {0.10, -0.25}, {0.08, -0.29}, {0.02, -0.24}}, kBlack);  // blade
  p.fill({{0.08, -0.31}, {0.13, -0.25}, {0.18, -0.23}, {0.24, -0.26}, {0.28, -0.31}}, kBlack);
}

void slipperyRoad(Painter& p) {
  carRear(p, {0.0, -0.02}, 0.19, kBlack);
  for (int side = -1; side <= 1; side += 2) {
    std::vector<V2> track;
    for (int i = 0; i <= 24; ++i) {
      const double s = i / 24.0;
      track.push_back({side * 0.065 + 0.06 * std::sin(2 * M_PI * s * 1.2), -0.13 - 0.19 * s});
    }
    p.stroke(track, 0.028, kBlack);
  }
}

/// Road edges converging: left and right edge each either straight or narrowing.
void narrows(Painter& p, bool left, bool right) {
  const double w = 0.05;
  auto edge = [&](int side, bool narrowing) {
    const double x0 = side * 0.15, x1 = side * (narrowing ? 0.05 : 0.15);
    const double xs = side * 0.15 * (narrowing ? 1.0 : 0.6);  // straight edges sit further in
    if (narrowing)
      p.stroke({{x0, -0.32}, {x0, -0.18}, {x1, -0.06}, {x1, 0.04}}, w, kBlack, false);
    else
      p.stroke({{xs, -0.32}, {xs, 0.04}}, w, kBlack, false);
  };
  edge(-1, left);
  edge(1, right);
}

void unevenRoad(Painter& p) {
  std::vector<V2> shape{{-0.26, -0.32}, {0.26, -0.32}, {0.26, -0.25}};
  for (double cx : {0.11, -0.11}) {
    const auto a = arc({cx, -0.25}, 0.075, 0, 180);
    shape.insert(shape.end(), a.begin(), a.end());
  }
  shape.push_back({-0.26, -0.25});
  p.fill(shape, kBlack);
}

void fallingRocks(Painter& p) {
  p.fill({{0.03, -0.32}, {0.29, -0.32}, {0.10, 0.03}, {0.06, 0.02}, {0.07, -0.08}, {0.02, -0.17}},
         kBlack);
  p.fill({{-0.04, -0.04}, {0.0, -0.02}, {0.02, -0.07}, {-0.02, -0.09}}, kBlack);
  p.fill({{-0.13, -0.13}, {-0.07, -0.12}, {-0.06, -0.18}, {-0.12, -0.20}}, kBlack);
  p.fill({{-0.05, -0.24}, {0.0, -0.23}, {0.0, -0.28}, {-0.05, -0.29}}, kBlack);
  p.fill({{-0.22, -0.27}, {-0.16, -0.25}, {-0.14, -0.31}, {-0.21, -0.32}}, kBlack);
}

void trafficLights(Painter& p) {
  p.fill({{-0.075, -0.32}, {0.075, -0.32}, {0.075, 0.06}, {-0.075, 0.06}}, kBlack);
  p.disc({0, -0.02}, 0.045, kRed);
  p.disc({0, -0.13}, 0.045, kYellow);
  p.disc({0, -0.24}, 0.045, kGreen);
}

void twoWayTraffic(Painter& p) {
  p.stroke({{-0.075, 0.02}, {-0.075, -0.22}}, 0.055, kBlack, false);
  p.arrowHead({-0.075, -0.32}, {0, -1}, 0.10, 0.06, kBlack);
  p.stroke({{0.075, -0.32}, {0.075, -0.08}}, 0.055, kBlack, false);
  p.arrowHead({0.075, 0.02}, {0, 1}, 0.10, 0.06, kBlack);
}

/// A cow, facing left.
void cow(Painter& p) {
  const double k = 0.85;
  const V2 o{0.0, -0.03};
  auto at = [&](double x, double y) { return o + k * V2{x, y}; };
  p.fill({at(-0.09, -0.20), at(0.17, -0.20), at(0.18, -0.09), at(0.14, -0.06), at(-0.07, -0.06),
          at(-0.10, -0.09)},
         kBlack);  // body
  p.fill({at(-0.08, -0.06), at(-0.12, -0.03), at(-0.19, -0.10), at(-0.18, -0.14), at(-0.14, -0.14),
          at(-0.09, -0.12)},
         kBlack);                                                       // neck and head
  p.stroke({at(-0.13, -0.04), at(-0.125, -0.005)}, k * 0.018, kBlack);  // horn
  for (double x : {-0.07, -0.025, 0.11, 0.155})
    p.stroke({at(x, -0.19), at(x, -0.31)}, k * 0.032, kBlack);                        // legs
  p.stroke({at(0.175, -0.09), at(0.21, -0.13), at(0.21, -0.21)}, k * 0.016, kBlack);  // tail
}

/// A deer leaping to the left.
void deer(Painter& p) {
  const V2 o{0.02, -0.035};
  auto at = [&](double x, double y) { return o + V2{x, y}; };
  p.fill({at(-0.10, -0.06), at(0.10, -0.14), at(0.15, -0.20), at(0.09, -0.23), at(-0.06, -0.17),
          at(-0.12, -0.12)},
         kBlack);                                                                          // body
  p.stroke({at(-0.09, -0.09), at(-0.13, 0.0)}, 0.045, kBlack);                             // neck
  p.fill({at(-0.15, 0.02), at(-0.11, 0.01), at(-0.19, -0.04), at(-0.21, -0.02)}, kBlack);  // head
  p.stroke({at(-0.13, 0.02), at(-0.115, 0.075), at(-0.08, 0.095)}, 0.014, kBlack);         // antler
  p.stroke({at(-0.12, 0.055), at(-0.15, 0.08)}, 0.014, kBlack);
  p.stroke({at(-0.08, -0.14), at(-0.16, -0.17), at(-0.22, -0.22)}, 0.028, kBlack);  // fore legs
  p.stroke({at(-0.05, -0.16), at(-0.11, -0.21), at(-0.14, -0.27)}, 0.028, kBlack);
  p.stroke({at(0.11, -0.20), at(0.18, -0.24), at(0.25, -0.26)}, 0.028, kBlack);  // hind legs
  p.stroke({at(0.07, -0.21), at(0.11, -0.26), at(0.17, -0.28)}, 0.028, kBlack);
}

void bicycle(Painter& p) {
  const double r = 0.075, w = 0.022;
  const V2 rear{-0.13, -0.23}, front{0.13, -0.23}, crank{-0.01, -0.23};
  const V2 seat{-0.05, -0.11}, head{0.08, -0.10};
  p.ring(rear, r, w, kBlack);
  p.ring(front, r, w, kBlack);
  p.stroke({rear, crank, seat, rear}, w, kBlack);
  p.stroke({seat, head, crank}, w, kBlack);
  p.stroke({head, front}, w, kBlack);
  p.stroke({{-0.085, -0.09}, {-0.025, -0.09}}, 0.025, kBlack);  // saddle
  p.stroke({head, {0.06, -0.06}, {0.10, -0.05}}, w, kBlack);    // handlebar
}

/// Three arrows chasing each other counter-clockwise around `c`.
void roundaboutArrows(Painter& p, V2 c, double r, double width, double head,
                      const cv::Scalar& col) {
  for (int i = 0; i < 3; ++i) {
    const double a0 = 90 + 120 * i + 15, a1 = a0 + 70;
    const auto pts = arc(c, r, a0, a1);
    p.stroke(pts, width, col, false);
    const V2 dir = polar(1.0, a1 + 90);
    p.arrowHead(pts.back() + head * dir, dir, head, 0.9 * head, col);
  }
}

void roundaboutAhead(Painter& p) {
  roundaboutArrows(p, {0, -0.13}, 0.11, 0.045, 0.07, kBlack);
}

void generalDanger(Painter& p) {
  p.fill({{-0.035, 0.09}, {0.035, 0.09}, {0.018, -0.17}, {-0.018, -0.17}}, kBlack);
  p.disc({0, -0.25}, 0.037, kBlack);
}

// --- Prohibition pictograms ------------------------------------------------------------------

void speedLimit(Painter& p, const std::string& value) {
  if (value.size() >= 3)
    p.text(value, {0, 0}, 0.66, 0.40, kBlack, false, 0.21);
  else
    p.text(value, {0, 0}, 0.58, 0.48, kBlack, false, 0.21);
}

void noTurn(Painter& p) {
  Turtle t({0.07, -0.27}, 90);
  t.forward(0.16).turn(0.10, 90).forward(0.04);
  p.arrow(t, 0.075, 0.12, 0.095, kBlack);
  prohibitionBar(p);
}

void noUTurn(Painter& p) {
  Turtle t({0.10, -0.27}, 90);
  t.forward(0.22).turn(0.10, 180).forward(0.06);
  p.arrow(t, 0.075, 0.11, 0.09, kBlack);
  prohibitionBar(p);
}

void noOvertaking(Painter& p) {
  carRear(p, {-0.145, -0.02}, 0.25, kRed);
  carRear(p, {0.145, -0.02}, 0.25, kBlack);
}

void noHorn(Painter& p) {
  p.rect(-0.22, -0.03, -0.15, 0.03, kBlack);
  p.fill({{-0.15, -0.03}, {0.12, -0.11}, {0.12, 0.11}, {-0.15, 0.03}}, kBlack);
  std::vector<V2> bell;
  for (int i = 0; i <= 24; ++i) {
    const double a = -M_PI / 2 + M_PI * i / 24;
    bell.push_back({0.12 + 0.04 * std::cos(a), 0.12 * std::sin(a)});
  }
  p.fill(bell, kBlack);
  prohibitionBar(p);
}

void endOfRestrictions(Painter& p) {
  // Five thin black lines running from bottom left to top right, clipped to the disc.
  const double rmax = 0.46;
  for (int i = -2; i <= 2; ++i) {
    const double d = 0.05 * i;
    const double half = std::sqrt(rmax * rmax - d * d);
    const V2 n = polar(d, 135), t = polar(half, 45);
    p.stroke({n - t, n + t}, 0.022, kBlack, false);
  }
}

// --- Regulatory pictograms (white on blue) ---------------------------------------------------

void stopText(Painter& p) {
  p.text("DUR", {0, 0}, 0.68, 0.30, kWhite, false, 0.17);
}

void aheadOnly(Painter& p) {
  p.stroke({{0, -0.30}, {0, 0.06}}, 0.10, kWhite, false);
  p.arrowHead({0, 0.29}, {0, 1}, 0.24, 0.16, kWhite);
}

void turnArrow(Painter& p) {
  Turtle t({0.10, -0.30}, 90);
  t.forward(0.22).turn(0.12, 90);
  p.arrow(t, 0.10, 0.22, 0.15, kWhite);
}

void keepArrow(Painter& p) {
  const V2 d = unit({1, -1});
  p.stroke({{-0.17, 0.17}, {0.05, -0.05}}, 0.10, kWhite, false);
  p.arrowHead(V2{0.05, -0.05} + 0.21 * d, d, 0.22, 0.15, kWhite);
}

void roundaboutMandatory(Painter& p) {
  roundaboutArrows(p, {0, 0}, 0.21, 0.075, 0.12, kWhite);
}

// --- Informational pictograms ----------------------------------------------------------------

void pedestrianCrossingInfo(Painter& p) {
  p.fill({{-0.33, -0.27}, {0.33, -0.27}, {0, 0.31}}, kWhite);
  for (int i = 0; i < 4; ++i) {
    const double x = -0.135 + 0.09 * i;
    p.rect(x - 0.028, -0.24, x + 0.028, -0.20, kBlack);
  }
  person(p, {-0.01, -0.18}, 0.30, kBlack);
}

void letter(Painter& p, const char* s) {
  p.text(s, {0, 0}, 0.62, 0.64, kWhite, true, 0.17);
}

void oneWay(Painter& p) {
  p.stroke({{0, -0.36}, {0, 0.08}}, 0.13, kWhite, false);
  p.arrowHead({0, 0.35}, {0, 1}, 0.28, 0.2, kWhite);
}

void deadEnd(Painter& p) {
  p.rect(-0.075, -0.36, 0.075, 0.12, kWhite);
  p.rect(-0.24, 0.12, 0.24, 0.27, kRed);
}

// --- The table -------------------------------------------------------------------------------

using Pictogram = void (*)(Painter&);

struct Style {
  const char* key;
  Face face;
  Pictogram draw;       ///< nullptr: plain face
  bool mirror = false;  ///< draw the pictogram mirrored left-right
};

// clang-format off
const Style kStyles[] = {
    {"bend_left", Face::kRedTriangle, bend},
    {"bend_right", Face::kRedTriangle, bend, true},
    {"double_bend_left", Face::kRedTriangle, doubleBend},
    {"double_bend_right", Face::kRedTriangle, doubleBend, true},
    {"crossroads", Face::kRedTriangle, crossroads},
    {"side_road_right", Face::kRedTriangle, sideRoadRight},
    {"pedestrian_crossing_ahead", Face::kRedTriangle, pedestrianAhead},
    {"children", Face::kRedTriangle, children},
    {"road_works", Face::kRedTriangle, roadWorks},
    {"slippery_road", Face::kRedTriangle, slipperyRoad},
    {"road_narrows_both", Face::kRedTriangle, [](Painter& p) { narrows(p, true, true); }},
    {"road_narrows_left", Face::kRedTriangle, [](Painter& p) { narrows(p, true, false); }},
    {"road_narrows_right", Face::kRedTriangle, [](Painter& p) { narrows(p, false, true); }},
    {"uneven_road", Face::kRedTriangle, unevenRoad},
    {"falling_rocks", Face::kRedTriangle, fallingRocks},
    {"traffic_lights_ahead", Face::kRedTriangle, trafficLights},
    {"two_way_traffic", Face::kRedTriangle, twoWayTraffic},
    {"domestic_animals", Face::kRedTriangle, cow},
    {"wild_animals", Face::kRedTriangle, deer},
    {"cyclists", Face::kRedTriangle, bicycle},
    {"roundabout_ahead", Face::kRedTriangle, roundaboutAhead},
    {"general_danger", Face::kRedTriangle, generalDanger},

    {"speed_limit_20", Face::kRedRing, [](Painter& p) { speedLimit(p, "20"); }},
    {"speed_limit_30", Face::kRedRing, [](Painter& p) { speedLimit(p, "30"); }},
    {"speed_limit_40", Face::kRedRing, [](Painter& p) { speedLimit(p, "40"); }},
    {"speed_limit_50", Face::kRedRing, [](Painter& p) { speedLimit(p, "50"); }},
    {"speed_limit_60", Face::kRedRing, [](Painter& p) { speedLimit(p, "60"); }},
    {"speed_limit_70", Face::kRedRing, [](Painter& p) { speedLimit(p, "70"); }},
    {"speed_limit_80", Face::kRedRing, [](Painter& p) { speedLimit(p, "80"); }},
    {"speed_limit_90", Face::kRedRing, [](Painter& p) { speedLimit(p, "90"); }},
    {"speed_limit_100", Face::kRedRing, [](Painter& p) { speedLimit(p, "100"); }},
    {"speed_limit_120", Face::kRedRing, [](Painter& p) { speedLimit(p, "120"); }},
    {"no_entry", Face::kRedDisc, [](Painter& p) { p.rect(-0.31, -0.085, 0.31, 0.085, kWhite); }},
    {"no_left_turn", Face::kRedRing, noTurn},
    {"no_right_turn", Face::kRedRing, noTurn, true},
    {"no_u_turn", Face::kRedRing, noUTurn},
    {"no_overtaking", Face::kRedRing, noOvertaking},
    {"no_parking", Face::kRedRingBlue, [](Painter& p) { prohibitionBar(p); }},
    {"no_stopping", Face::kRedRingBlue, [](Painter& p) { prohibitionBar(p); prohibitionBar(p, 45); }},
    {"no_horn", Face::kRedRing, noHorn},
    {"closed_to_all_vehicles", Face::kRedRing, nullptr},
    {"end_of_restrictions", Face::kEndDisc, endOfRestrictions},

    {"stop", Face::kStopOctagon, stopText},
    {"yield", Face::kRedTriangle, nullptr},
    {"ahead_only", Face::kBlueDisc, aheadOnly},
    {"turn_left", Face::kBlueDisc, turnArrow},
    {"turn_right", Face::kBlueDisc, turnArrow, true},
    {"keep_right", Face::kBlueDisc, keepArrow},
    {"keep_left", Face::kBlueDisc, keepArrow, true},
    {"roundabout", Face::kBlueDisc, roundaboutMandatory},

    {"pedestrian_crossing", Face::kBlueSquare, pedestrianCrossingInfo},
    {"parking", Face::kBlueSquare, [](Painter& p) { letter(p, "P"); }},
    {"hospital", Face::kBlueSquare, [](Painter& p) { letter(p, "H"); }},
    {"one_way", Face::kBlueSquare, oneWay},
    {"dead_end", Face::kBlueSquare, deadEnd},
};
// clang-format on

/// The class's style; a class without one gets its family's plain face.
Style styleOf(const sim::SignClass& sign) {
  for (const Style& s : kStyles)
    if (sign.key == s.key) return s;
  switch (sign.shape) {
    case sim::SignShape::kTriangle:
    case sim::SignShape::kInvertedTriangle:
      return {"", Face::kRedTriangle, nullptr};
    case sim::SignShape::kOctagon:
      return {"", Face::kStopOctagon, nullptr};
    case sim::SignShape::kRectangle:
      return {"", Face::kBlueSquare, nullptr};
    case sim::SignShape::kCircle:
      break;
  }
  return {"", sign.family == sim::SignFamily::kRegulatory ? Face::kBlueDisc : Face::kRedRing,
          nullptr};
}

/// Words of `s` greedily packed into lines no wider than max_px; the last line is cut with
/// ".." when more than max_lines would be needed.
std::vector<std::string> wrap(const std::string& s, int font, double scale, int max_px,
                              int max_lines) {
  std::vector<std::string> words;
  for (size_t i = 0; i < s.size();) {
    const size_t j = std::min(s.find(' ', i), s.size());
    if (j > i) words.push_back(s.substr(i, j - i));
    i = j + 1;
  }
  auto width = [&](const std::string& t) {
    int b = 0;
    return cv::getTextSize(t, font, scale, 1, &b).width;
  };
  std::vector<std::string> lines;
  std::string cur;
  for (const auto& w : words) {
    const std::string cand = cur.empty() ? w : cur + " " + w;
    if (cur.empty() || width(cand) <= max_px) {
      cur = cand;
    } else {
      lines.push_back(cur);
      cur = w;
    }
  }
  if (!cur.empty()) lines.push_back(cur);
  if (static_cast<int>(lines.size()) > max_lines) {
    lines.resize(max_lines);
    lines.back() += "..";
  }
  for (auto& l : lines)
    while (l.size() > 2 && width(l) > max_px) l = l.substr(0, l.size() - 3) + "..";
  return lines;
}

}  // namespace

cv::Mat drawSign(const sim::SignClass& sign, int size_px) {
  CV_Assert(size_px >= 8);
  const Style style = styleOf(sign);
  // Colours are drawn supersampled and box-filtered down: OpenCV's anti-aliased fills spread
  // about half a pixel outwards, which at the output size becomes 0.5 / ss px.
  const int ss = std::clamp((kSupersampledPx + size_px - 1) / size_px, 2, 8);
  Painter p(size_px * ss, baseColour(style.face));
  drawFace(p, style.face, sign.shape);
  if (style.draw) {
    // Warning pictograms are laid out about the triangle's centroid; lift them a little so
    // the margin to the base matches the margin to the sides.
    if (style.face == Face::kRedTriangle) p.setTransform(kWarningScale, {0, kWarningLift});
    p.setMirror(style.mirror);
    style.draw(p);
    p.setMirror(false);
    p.setTransform(1.0, {0, 0});
  }
  cv::Mat bgr;
  cv::resize(p.image(), bgr, {size_px, size_px}, 0, 0, cv::INTER_AREA);
  cv::Mat bgra;
  const std::array<cv::Mat, 2> parts{bgr, coverage(outline(sign.shape), size_px)};
  cv::merge(parts.data(), parts.size(), bgra);
  return bgra;
}

cv::Mat catalogContactSheet(int cell_px) {
  CV_Assert(cell_px >= 48);
  const auto& catalog = sim::signCatalog();
  const int n = static_cast<int>(catalog.size());
  const int cols = kContactSheetColumns;
  const int rows = (n + cols - 1) / cols;
  cv::Mat sheet(rows * cell_px, cols * cell_px, CV_8UC3, kSheetGrey);
  const int face_px = static_cast<int>(std::lround(cell_px * 0.66));
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  const double scale = cell_px / 420.0;
  int baseline = 0;
  const int line_px = cv::getTextSize("Ag", font, scale, 1, &baseline).height + baseline + 1;
  for (int i = 0; i < n; ++i) {
    const sim::SignClass& c = catalog[i];
    const int x0 = (i % cols) * cell_px, y0 = (i / cols) * cell_px;
    const cv::Mat face = drawSign(c, face_px);
    const int fx = x0 + (cell_px - face_px) / 2, fy = y0 + cell_px / 25;
    for (int y = 0; y < face_px; ++y)
      for (int x = 0; x < face_px; ++x) {
        const cv::Vec4b& s = face.at<cv::Vec4b>(y, x);
        cv::Vec3b& d = sheet.at<cv::Vec3b>(fy + y, fx + x);
        for (int k = 0; k < 3; ++k)
          d[k] = static_cast<uchar>((s[k] * s[3] + d[k] * (255 - s[3]) + 127) / 255);
      }
    std::vector<std::string> lines{std::to_string(c.id) + " " +
                                   (c.tr_code.empty() ? "-" : c.tr_code)};
    for (const auto& l : wrap(c.name, font, scale, cell_px - 6, 2)) lines.push_back(l);
    int y = fy + face_px + line_px;
    for (const auto& l : lines) {
      if (y > y0 + cell_px - 2) break;
      cv::putText(sheet, l, {x0 + 3, y}, font, scale, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
      y += line_px;
    }
  }
  return sheet;
}

namespace {

// --- Wear (ours: looks matched by eye to worn signs of GTSDB photos) ----------------------------

/// sRGB of a dark, dirty red that a red threshold misses (value 0.35 against the paint's 0.78).
constexpr std::array<double, 3> kDirtyRed = {90.0, 32.0, 26.0};
/// sRGB of road dust and grime.
constexpr std::array<double, 3> kDirt = {72.0, 64.0, 52.0};
/// Sticker colours (sRGB): white, cream, light yellow, light blue, silver, light green.
constexpr std::array<std::array<double, 3>, 6> kStickerColours = {{{242, 242, 236},
                                                                   {236, 228, 200},
                                                                   {240, 228, 140},
                                                                   {168, 200, 236},
                                                                   {200, 200, 204},
                                                                   {182, 226, 170}}};

std::array<double, 3> hsvFromRgb(const std::array<double, 3>& c) {
  const double mx = std::max({c[0], c[1], c[2]}), mn = std::min({c[0], c[1], c[2]});
  const double d = mx - mn;
  double h = 0.0;
  if (d > 0) {
    if (mx == c[0])
      h = 60.0 * std::fmod((c[1] - c[2]) / d + 6.0, 6.0);
    else if (mx == c[1])
      h = 60.0 * ((c[2] - c[0]) / d + 2.0);
    else
      h = 60.0 * ((c[0] - c[1]) / d + 4.0);
  }
  return {h, mx > 0 ? d / mx : 0.0, mx};
}

std::array<double, 3> rgbFromHsv(const std::array<double, 3>& hsv) {
  const double h = std::fmod(std::fmod(hsv[0], 360.0) + 360.0, 360.0) / 60.0;
  const double c = hsv[2] * hsv[1], x = c * (1 - std::abs(std::fmod(h, 2.0) - 1)), m = hsv[2] - c;
  std::array<double, 3> r{};
  switch (static_cast<int>(h)) {
    case 0:
      r = {c, x, 0};
      break;
    case 1:
      r = {x, c, 0};
      break;
    case 2:
      r = {0, c, x};
      break;
    case 3:
      r = {0, x, c};
      break;
    case 4:
      r = {x, 0, c};
      break;
    default:
      r = {c, 0, x};
      break;
  }
  return {r[0] + m, r[1] + m, r[2] + m};
}

/// Coverage of the standard red paint in an sRGB pixel (0..1): pixels are mixes of the red and
/// another paint at anti-aliased edges, so R - max(G, B) scales with the red's share; amber and
/// yellow (G well above B) are no red.
double redShare(double r, double g, double b) {
  const double red_span = kRed[2] - std::max(kRed[1], kRed[0]);
  const double share = std::clamp((r - std::max(g, b)) / red_span, 0.0, 1.0);
  return share * std::clamp(1.0 - (g - b) / 40.0, 0.0, 1.0);
}

/// Blotchy noise in [0, 1] over size x size px: three octaves of bicubically upsampled random
/// lattices (6, 12 and 24 cells across).
cv::Mat blotches(int size, std::mt19937& rng) {
  cv::Mat sum(size, size, CV_32F, cv::Scalar(0));
  const std::array<std::pair<int, float>, 3> octaves = {{{6, 0.55f}, {12, 0.3f}, {24, 0.15f}}};
  for (const auto& [cells, weight] : octaves) {
    cv::Mat lattice(cells + 1, cells + 1, CV_32F);
    for (int y = 0; y <= cells; ++y)
      for (int x = 0; x <= cells; ++x)
        lattice.at<float>(y, x) = static_cast<float>(rng() >> 8) / 16777216.0f;
    cv::Mat up;
    cv::resize(lattice, up, cv::Size(size, size), 0, 0, cv::INTER_CUBIC);
    sum += weight * up;
  }
  return sum;
}

/// The red paint replaced: hue rotated by hue_shift_deg, then darkened toward kDirtyRed.
void wearRed(cv::Mat& bgra, const sim::SignWear& w) {
  const std::array<double, 3> red = {kRed[2], kRed[1], kRed[0]};
  std::array<double, 3> hsv = hsvFromRgb({red[0] / 255, red[1] / 255, red[2] / 255});
  hsv[0] += w.hue_shift_deg;
  std::array<double, 3> worn = rgbFromHsv(hsv);
  const double k = std::clamp(w.rim_dark, 0.0, 1.0);
  for (int c = 0; c < 3; ++c)
    worn[static_cast<size_t>(c)] =
        (1 - k) * 255 * worn[static_cast<size_t>(c)] + k * kDirtyRed[static_cast<size_t>(c)];
  for (int y = 0; y < bgra.rows; ++y) {
    auto* px = bgra.ptr<cv::Vec4b>(y);
    for (int x = 0; x < bgra.cols; ++x) {
      cv::Vec4b& p = px[x];
      const double a = redShare(p[2], p[1], p[0]);
      if (a <= 0) continue;
      for (int c = 0; c < 3; ++c) {  // c in RGB order, p in BGR
        const double v =
            p[2 - c] + a * (worn[static_cast<size_t>(c)] - red[static_cast<size_t>(c)]);
        p[2 - c] = cv::saturate_cast<uchar>(v);
      }
    }
  }
}

/// Small light rectangles, 6-16 % of the face wide, turned up to 30 deg, inside the face.
void addStickers(cv::Mat& bgra, int count, std::mt19937& rng) {
  const auto u = [&](double a, double b) { return a + (b - a) * (rng() / 4294967296.0); };
  const double n = bgra.cols;
  cv::Mat layer = cv::Mat::zeros(bgra.size(), CV_8UC3), mask = cv::Mat::zeros(bgra.size(), CV_8U);
  for (int k = 0; k < count; ++k) {
    const cv::Point2f c(static_cast<float>(n * u(0.25, 0.75)),
                        static_cast<float>(n * u(0.3, 0.75)));
    const cv::Size2f size(static_cast<float>(n * u(0.06, 0.16)),
                          static_cast<float>(n * u(0.04, 0.12)));
    const auto& col = kStickerColours[static_cast<size_t>(u(0.0, 1.0) * kStickerColours.size()) %
                                      kStickerColours.size()];
    cv::Point2f corners[4];
    cv::RotatedRect(c, size, static_cast<float>(u(-30.0, 30.0))).points(corners);
    std::vector<cv::Point> pts;
    for (const auto& q : corners) pts.emplace_back(cvRound(q.x * 16), cvRound(q.y * 16));
    cv::fillConvexPoly(layer, pts, cv::Scalar(col[2], col[1], col[0]), cv::LINE_AA, 4);
    cv::fillConvexPoly(mask, pts, cv::Scalar(255), cv::LINE_AA, 4);
  }
  for (int y = 0; y < bgra.rows; ++y)
    for (int x = 0; x < bgra.cols; ++x) {
      const double a = mask.at<uchar>(y, x) / 255.0;
      if (a <= 0) continue;
      cv::Vec4b& p = bgra.at<cv::Vec4b>(y, x);
      const cv::Vec3b s = layer.at<cv::Vec3b>(y, x);
      // fillConvexPoly's anti-aliased edge already blends s with black: un-premultiply.
      for (int c = 0; c < 3; ++c) p[c] = cv::saturate_cast<uchar>((1 - a) * p[c] + s[c]);
    }
}

/// Dirt: blotches that darken and desaturate, 25 % of the grime everywhere, the rest by blotch.
void addGrime(cv::Mat& bgra, double grime, std::mt19937& rng) {
  const cv::Mat b = blotches(bgra.cols, rng);
  const double g = std::clamp(grime, 0.0, 1.0);
  for (int y = 0; y < bgra.rows; ++y)
    for (int x = 0; x < bgra.cols; ++x) {
      const double blot = std::clamp((b.at<float>(y, x) - 0.3) / 0.4, 0.0, 1.0);
      const double amount = 0.85 * g * (0.25 + 0.75 * blot * blot * (3 - 2 * blot));
      cv::Vec4b& p = bgra.at<cv::Vec4b>(y, x);
      const double grey = 0.114 * p[0] + 0.587 * p[1] + 0.299 * p[2];
      for (int c = 0; c < 3; ++c) {
        const double target = 0.55 * grey + 0.45 * kDirt[static_cast<size_t>(2 - c)];
        p[c] = cv::saturate_cast<uchar>((1 - amount) * p[c] + amount * target);
      }
    }
}

}  // namespace

cv::Mat wearSign(const cv::Mat& bgra, const sim::SignWear& wear) {
  CV_Assert(bgra.type() == CV_8UC4 && bgra.rows == bgra.cols);
  cv::Mat out = bgra.clone();
  if (!wear.any()) return out;
  if (wear.hue_shift_deg != 0.0 || wear.rim_dark > 0.0) wearRed(out, wear);
  // Separate generators, so the sticker count does not move the grime.
  std::mt19937 sticker_rng(wear.seed ^ 0x571C4E85u), grime_rng(wear.seed ^ 0x6A1E0B3Du);
  if (wear.stickers > 0) addStickers(out, std::min(wear.stickers, 4), sticker_rng);
  if (wear.grime > 0.0) addGrime(out, wear.grime, grime_rng);
  return out;
}

}  // namespace ades::renderer
