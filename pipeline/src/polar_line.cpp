#include "ades/pipeline/polar_line.hpp"

#include <cmath>
#include <limits>

namespace ades::pipeline {
namespace {
constexpr double kDegToRad = M_PI / 180.0;
}

PolarFrame thesisReference(int width, int height) {
  CV_Assert(width > 0 && height > 0);
  return {width / 2.0, static_cast<double>(height)};
}

PolarLine normalizeLine(PolarLine line) {
  double t = std::fmod(line.theta_deg, 360.0);
  if (t < 0) t += 360.0;
  // A tiny negative angle plus 360 rounds to 360, which is theta 0 with r unchanged.
  if (t >= 360.0) t = 0.0;
  if (t >= 180.0) {
    t -= 180.0;  // exact for t in [180, 360)
    line.r = -line.r;
  }
  line.theta_deg = t == 0.0 ? 0.0 : t;  // no -0 from fmod(-0.0)
  return line;
}

PolarLine translateLine(const PolarLine& line, double x, double y, double x2, double y2) {
  const double th = line.theta_deg * kDegToRad;
  PolarLine out = line;
  out.r = line.r + (x - x2) * std::cos(th) + (y - y2) * std::sin(th);
  return out;
}

PolarLine changeFrame(const PolarLine& line, const PolarFrame& from, const PolarFrame& to) {
  // Both origins in one Y-up system: X = u, Y = -v.
  return translateLine(line, from.origin_u, -from.origin_v, to.origin_u, -to.origin_v);
}

PolarLine lineThroughPixels(const cv::Point2d& a, const cv::Point2d& b, const PolarFrame& frame) {
  return fitLine({a, b}, frame);
}

PolarLine fitLine(const std::vector<cv::Point2d>& pixels, const PolarFrame& frame) {
  CV_Assert(pixels.size() >= 2);
  double mx = 0, my = 0;
  for (const auto& p : pixels) {
    mx += p.x - frame.origin_u;
    my += frame.origin_v - p.y;
  }
  mx /= pixels.size();
  my /= pixels.size();
  double sxx = 0, syy = 0, sxy = 0;
  for (const auto& p : pixels) {
    const double dx = p.x - frame.origin_u - mx, dy = frame.origin_v - p.y - my;
    sxx += dx * dx;
    syy += dy * dy;
    sxy += dx * dy;
  }
  CV_Assert(sxx + syy > 0);
  // The normal is the eigenvector of the scatter matrix with the smaller eigenvalue.
  const double dir = 0.5 * std::atan2(2 * sxy, sxx - syy);  // direction of the line
  const double nt = dir + M_PI / 2;
  PolarLine l;
  l.theta_deg = nt / kDegToRad;
  l.r = mx * std::cos(nt) + my * std::sin(nt);
  return normalizeLine(l);
}

double columnAtRow(const PolarLine& line, const PolarFrame& frame, double v) {
  const double th = line.theta_deg * kDegToRad;
  const double c = std::cos(th);
  if (std::abs(c) < 1e-12) return std::numeric_limits<double>::quiet_NaN();
  const double y = frame.origin_v - v;
  return (line.r - y * std::sin(th)) / c + frame.origin_u;
}

PolarDelta polarDelta(const PolarLine& a, const PolarLine& b) {
  const PolarLine na = normalizeLine(a), nb = normalizeLine(b);
  double dt = na.theta_deg - nb.theta_deg;  // in (-180, 180)
  double dr = na.r - nb.r;
  if (dt > 90.0) {
    dt -= 180.0;
    dr = na.r + nb.r;
  } else if (dt < -90.0) {
    dt += 180.0;
    dr = na.r + nb.r;
  }
  return {std::abs(dr), std::abs(dt)};
}

bool clipToRows(const PolarLine& line, const PolarFrame& frame, double v_top, double v_bottom,
                int width, cv::Point2d& p0, cv::Point2d& p1) {
  const double th = line.theta_deg * kDegToRad;
  const double c = std::cos(th), s = std::sin(th);
  // Parametrise along the line: point on it closest to the origin plus t * direction.
  const double px = line.r * c, py = line.r * s;  // Y-up coordinates
  const double dx = -s, dy = c;
  double t0 = -std::numeric_limits<double>::infinity(), t1 = -t0;
  auto clip = [&](double p, double d, double lo, double hi) {
    if (std::abs(d) < 1e-12) return p >= lo && p <= hi;
    double a = (lo - p) / d, b = (hi - p) / d;
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    return t0 <= t1;
  };
  const double x_lo = 0 - frame.origin_u, x_hi = (width - 1) - frame.origin_u;
  const double y_lo = frame.origin_v - v_bottom, y_hi = frame.origin_v - v_top;
  if (!clip(px, dx, x_lo, x_hi) || !clip(py, dy, y_lo, y_hi)) return false;
  p0 = {px + t0 * dx + frame.origin_u, frame.origin_v - (py + t0 * dy)};
  p1 = {px + t1 * dx + frame.origin_u, frame.origin_v - (py + t1 * dy)};
  return true;
}

}  // namespace ades::pipeline
