// Renderer through OSMesa: geometry agrees with the camera model, appearance fits the lane
// detector's thresholds, frames are deterministic. Each test runs in its own process (ctest).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "ades/renderer/renderer.hpp"
#include "test_scenes.hpp"

namespace ades::renderer {
namespace {

constexpr int kRoiTop = pipeline::kFrameHeight - pipeline::kLaneRoiRows;  // first road row

struct Frame {
  cv::Mat bgr;
  sim::PinholeCamera camera{sim::CameraParams{}};
};

Frame render(const sim::RoadNetwork& net, const sim::VehiclePose& pose,
             const sim::MarkingStyle& style = {}, std::uint32_t seed = 1,
             const sim::Lighting& light = {}, const RenderParams& params = {}) {
  Frame f;
  f.camera.setVehiclePose(pose);
  Renderer r(f.camera.params(), params);
  r.setScene(net, style, seed);
  r.render(f.camera, light, f.bgr);
  return f;
}

int minChannel(const cv::Mat& img, int row, int col) {
  const cv::Vec3b p = img.at<cv::Vec3b>(row, col);
  return std::min({p[0], p[1], p[2]});
}
int maxChannel(const cv::Mat& img, int row, int col) {
  const cv::Vec3b p = img.at<cv::Vec3b>(row, col);
  return std::max({p[0], p[1], p[2]});
}
double grey(const cv::Mat& img, int row, int col) {
  const cv::Vec3b p = img.at<cv::Vec3b>(row, col);
  return (p[0] + p[1] + p[2]) / 3.0;
}

/// Columns where the projection of a polyline crosses the centre line of a pixel row. Each
/// segment (clipped to 0.5 m in front of the camera) projects to a straight image segment, so
/// interpolating in the image is exact.
std::vector<double> crossings(const sim::PinholeCamera& cam,
                              const std::vector<Eigen::Vector3d>& line, double row) {
  constexpr double kNear = 0.5;
  std::vector<double> out;
  for (size_t i = 0; i + 1 < line.size(); ++i) {
    Eigen::Vector3d ca = cam.toCamera(line[i]), cb = cam.toCamera(line[i + 1]);
    if (ca.z() <= kNear && cb.z() <= kNear) continue;
    if (ca.z() <= kNear) ca += (cb - ca) * ((kNear + 1e-6 - ca.z()) / (cb.z() - ca.z()));
    if (cb.z() <= kNear) cb += (ca - cb) * ((kNear + 1e-6 - cb.z()) / (ca.z() - cb.z()));
    const auto a = cam.projectCamera(ca, kNear), b = cam.projectCamera(cb, kNear);
    if (!a || !b) continue;
    const double va = a->y(), vb = b->y();
    if ((va - row) * (vb - row) > 0 || va == vb) continue;
    if (vb == row && i + 2 < line.size()) continue;  // counted by the next segment
    const double t = (row - va) / (vb - va);
    out.push_back(a->x() + t * (b->x() - a->x()));
  }
  return out;
}

/// Where a painted stripe of width_m centred on a polyline crosses a pixel row.
struct Hit {
  double u;        ///< px, column of the centre line
  double slope;    ///< px/row, du/dv of the line in the image
  double perp_px;  ///< px, stripe width perpendicular to its image direction
};

double nearest(const std::vector<double>& us, double u) {
  double best = std::numeric_limits<double>::quiet_NaN();
  for (const double x : us)
    if (!(std::abs(x - u) >= std::abs(best - u))) best = x;
  return best;
}

std::vector<Hit> stripeHits(const sim::PinholeCamera& cam, const std::vector<Eigen::Vector3d>& line,
                            int row, double width_m = 0.15) {
  const auto l = sim::offsetPolyline(line, width_m / 2),
             r = sim::offsetPolyline(line, -width_m / 2);
  std::vector<Hit> out;
  for (const double u : crossings(cam, line, row)) {
    const double ul = nearest(crossings(cam, l, row), u), ur = nearest(crossings(cam, r, row), u);
    const double up = nearest(crossings(cam, line, row - 0.5), u);
    const double dn = nearest(crossings(cam, line, row + 0.5), u);
    const double slope = dn - up;
    out.push_back({u, slope, std::abs(ul - ur) / std::sqrt(1 + slope * slope)});
  }
  return out;
}

double rowMedianGrey(const cv::Mat& img, int row) {
  std::vector<double> g;
  for (int c = 0; c < img.cols; ++c) g.push_back(grey(img, row, c));
  std::nth_element(g.begin(), g.begin() + g.size() / 2, g.end());
  return g[g.size() / 2];
}

/// Centroid of brightness above `floor` (grey levels) within [u0 - half, u0 + half] of a row;
/// nullopt when nothing is bright there.
std::optional<double> brightCentroid(const cv::Mat& img, int row, double u0, double half,
                                     double floor = 130.0) {
  const int c0 = std::max(0, static_cast<int>(std::floor(u0 - half)));
  const int c1 = std::min(img.cols - 1, static_cast<int>(std::ceil(u0 + half)));
  double sw = 0, swu = 0;
  for (int c = c0; c <= c1; ++c) {
    const double w = std::max(0.0, grey(img, row, c) - floor);
    sw += w;
    swu += w * c;
  }
  if (sw < 20.0) return std::nullopt;
  return swu / sw;
}

const sim::LaneBoundary& boundary(const sim::RoadNetwork& net, sim::MarkingType type,
                                  const std::string& edge) {
  for (const auto& b : net.boundaries)
    if (b.type == type && b.edge_id == edge) return b;
  throw std::runtime_error("no such boundary");
}

// (1) A single stripe: per row, the centroid of its bright pixels is where project() puts the
// boundary, within 1 px, over the whole road region of the frame.
TEST(Renderer, ProjectionAgreesWithCameraModel) {
  struct Case {
    Eigen::Vector3d a, b;   // stripe from a to b on the ground
    sim::VehiclePose pose;  // vehicle
  };
  sim::VehiclePose yawed = test::straightRoadPose();
  yawed.heading_rad = 0.15;
  yawed.y_m = -6.0;
  const std::vector<Case> cases = {
      {{0, -3, 0}, {400, 5, 0}, test::straightRoadPose()},     // slanted across the view
      {{0, 2.2, 0}, {600, 2.2, 0}, test::straightRoadPose()},  // straight, left of the car
      {{20, -8, 0}, {300, 40, 0}, yawed},                      // car yawed, line oblique
  };
  for (const auto& cs : cases) {
    SCOPED_TRACE("stripe " + std::to_string(&cs - cases.data()));
    sim::RoadNetwork net;
    sim::LaneBoundary b;
    b.id = "stripe";
    b.type = sim::MarkingType::kSolid;
    b.polyline = {cs.a, cs.b};
    net.boundaries = {b};
    const Frame f = render(net, cs.pose);
    int checked = 0;
    double worst = 0;
    for (int row = kRoiTop; row < f.bgr.rows; ++row) {
      const auto hits = stripeHits(f.camera, b.polyline, row);
      ASSERT_EQ(hits.size(), 1u) << "row " << row;
      const double u = hits[0].u;
      // Whole stripe inside the frame (its extent along the row plus the 1 px fade).
      const double half = 0.5 * hits[0].perp_px * std::sqrt(1 + hits[0].slope * hits[0].slope);
      if (u - half < 2 || u + half > f.bgr.cols - 3) continue;
      // The only bright thing on uniform grass: take the whole row, anything above the grass.
      const auto c =
          brightCentroid(f.bgr, row, f.bgr.cols / 2.0, f.bgr.cols, rowMedianGrey(f.bgr, row) + 8.0);
      ASSERT_TRUE(c.has_value()) << "no stripe on row " << row;
      worst = std::max(worst, std::abs(*c - u));
      EXPECT_NEAR(*c, u, 1.0) << "row " << row;
      ++checked;
    }
    EXPECT_GT(checked, 60) << "stripe " << cs.a.transpose() << " -> " << cs.b.transpose();
    RecordProperty("worst_px_" + std::to_string(&cs - cases.data()), std::to_string(worst));
  }
}

// (2) The straight two-way road in the day preset: paint, asphalt and sky where the detector
// expects them. Paint >= 205 in B, G and R clears the detector's thresholds (176 / 196).
TEST(Renderer, StraightRoadAppearance) {
  const sim::RoadNetwork net = test::straightRoad();
  const Frame f = render(net, test::straightRoadPose());
  const auto& right = boundary(net, sim::MarkingType::kSolid, "E0");
  const auto& left = boundary(net, sim::MarkingType::kSolid, "-E0");
  const auto& centre = boundary(net, sim::MarkingType::kCentre, "-E0");
  int paint_checked = 0, asphalt_checked = 0;
  double asphalt_sum = 0;
  for (int row = kRoiTop; row < f.bgr.rows; ++row) {
    for (const auto* b : {&right, &left, &centre}) {
      for (const Hit& h : stripeHits(f.camera, b->polyline, row)) {
        if (h.u < 2 || h.u > f.bgr.cols - 3) continue;
        if (h.perp_px < 2.0) continue;  // the pixel nearest the centre line is fully covered
        const int col = static_cast<int>(std::lround(h.u));
        EXPECT_GE(minChannel(f.bgr, row, col), 205) << b->id << " row " << row << " col " << col;
        ++paint_checked;
      }
    }
    // Asphalt: the middle half between the right edge line and the centre line.
    const auto ur = crossings(f.camera, right.polyline, row);
    const auto uc = crossings(f.camera, centre.polyline, row);
    ASSERT_EQ(uc.size(), 1u);
    const double lo = ur.empty() ? f.bgr.cols - 1.0 : ur[0];
    const double a0 = std::max(0.0, uc[0] + 0.25 * (lo - uc[0]));
    const double a1 = std::min(f.bgr.cols - 1.0, uc[0] + 0.75 * (lo - uc[0]));
    for (int col = static_cast<int>(std::ceil(a0)); col <= static_cast<int>(a1); ++col) {
      EXPECT_LT(maxChannel(f.bgr, row, col), 150) << "row " << row << " col " << col;
      asphalt_sum += grey(f.bgr, row, col);
      ++asphalt_checked;
    }
  }
  EXPECT_GT(paint_checked, 150);
  ASSERT_GT(asphalt_checked, 3000);
  const double asphalt_mean = asphalt_sum / asphalt_checked;
  EXPECT_GE(asphalt_mean, 70.0);
  EXPECT_LE(asphalt_mean, 110.0);
  // Sky: everything clearly above the horizon is bright and bluish.
  const int sky_rows = static_cast<int>(f.camera.horizonRow()) - 4;
  ASSERT_GT(sky_rows, 100);
  for (int row = 0; row < sky_rows; ++row)
    for (int col = 0; col < f.bgr.cols; ++col) {
      const cv::Vec3b p = f.bgr.at<cv::Vec3b>(row, col);
      ASSERT_GT(p[0], p[2] + 10) << "row " << row << " col " << col;  // B > R
      ASSERT_GT(grey(f.bgr, row, col), 170.0) << "row " << row << " col " << col;
    }
}

// (2b) Dashed centre line: rows that see the middle of a dash are paint, rows that see the
// middle of a gap are asphalt, following the 3 m / 5 m pattern from the polyline's start.
TEST(Renderer, DashedLineShowsGapsWhereThePatternPutsThem) {
  const sim::RoadNetwork net = test::straightRoad();
  sim::MarkingStyle style;
  style.centre_dashed = true;
  const Frame f = render(net, test::straightRoadPose(), style);
  const auto& centre = boundary(net, sim::MarkingType::kCentre, "-E0");
  ASSERT_GT(centre.polyline.front().x(), centre.polyline.back().x());  // runs from x = 2000
  const double start_x = centre.polyline.front().x();
  int bright = 0, dark = 0;
  for (int row = kRoiTop; row < f.bgr.rows; ++row) {
    const auto us = crossings(f.camera, centre.polyline, row);
    ASSERT_EQ(us.size(), 1u);
    const double u = us[0];
    const auto g = f.camera.pixelToGround({u, static_cast<double>(row)});
    ASSERT_TRUE(g.has_value());
    if (f.camera.toCamera(*g).z() > 15.0) continue;     // a row spans < 0.4 m of road here
    const double s = std::fmod(start_x - g->x(), 8.0);  // position in the dash period
    const int col = static_cast<int>(std::lround(u));
    int peak = 0, top = 255;
    for (int c = col - 1; c <= col + 1; ++c) {
      peak = std::max(peak, minChannel(f.bgr, row, c));
      top = std::min(top, maxChannel(f.bgr, row, c));
    }
    if (s > 0.6 && s < 2.4) {  // inside a dash
      EXPECT_GE(peak, 196) << "row " << row << " s " << s;
      ++bright;
    } else if (s > 3.6 && s < 7.4) {  // inside a gap
      EXPECT_LT(top, 150) << "row " << row << " s " << s;
      ++dark;
    }
  }
  EXPECT_GE(bright, 5);
  EXPECT_GE(dark, 5);
}

// Paint stays on top of the coplanar asphalt far away (no z-fighting, no breaks): on every
// road row up to ~110 m the edge and centre lines stand out from the asphalt.
TEST(Renderer, FarMarkingsAreContinuous) {
  const sim::RoadNetwork net = test::straightRoad();
  const Frame f = render(net, test::straightRoadPose());
  for (const auto& b : net.boundaries) {
    int rows = 0;
    for (int row = kRoiTop; row < kRoiTop + 20; ++row) {
      const auto us = crossings(f.camera, b.polyline, row);
      ASSERT_EQ(us.size(), 1u);
      const int col = static_cast<int>(std::lround(us[0]));
      double peak = 0, base = 255;
      for (int c = col - 2; c <= col + 2; ++c) peak = std::max(peak, grey(f.bgr, row, c));
      for (const int c : {col - 6, col + 6}) base = std::min(base, grey(f.bgr, row, c));
      EXPECT_GT(peak, base + 25) << b.id << " row " << row;
      ++rows;
    }
    EXPECT_EQ(rows, 20);
  }
}

// (3) Same scene and seed: byte-identical frames, from the same renderer and from a new one.
// Another seed moves the asphalt texture but hardly the paint.
TEST(Renderer, DeterministicAndSeeded) {
  const sim::RoadNetwork net = test::straightRoad();
  sim::PinholeCamera cam{sim::CameraParams{}};
  cam.setVehiclePose(test::straightRoadPose());
  const sim::Lighting light;
  cv::Mat a, b, c, d;
  {
    Renderer r(cam.params());
    r.setScene(net, sim::MarkingStyle{}, 7);
    r.render(cam, light, a);
    a = a.clone();
    r.render(cam, light, b);
    const uchar* data = b.data;
    r.render(cam, light, b);
    EXPECT_EQ(b.data, data) << "output reallocated";
    r.setScene(net, sim::MarkingStyle{}, 8);
    r.render(cam, light, d);
  }
  {
    Renderer r(cam.params());
    r.setScene(net, sim::MarkingStyle{}, 7);
    r.render(cam, light, c);
  }
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.type(), CV_8UC3);
  EXPECT_EQ(std::memcmp(a.data, b.data, a.total() * a.elemSize()), 0);
  EXPECT_EQ(std::memcmp(a.data, c.data, a.total() * a.elemSize()), 0);

  int asphalt = 0, asphalt_changed = 0, mask_a = 0, mask_xor = 0;
  for (int row = kRoiTop; row < a.rows; ++row)
    for (int col = 0; col < a.cols; ++col) {
      const bool pa = minChannel(a, row, col) >= 196, pd = minChannel(d, row, col) >= 196;
      mask_a += pa;
      mask_xor += pa != pd;
      const cv::Vec3b pix = a.at<cv::Vec3b>(row, col);
      const bool greyish = pix[1] < pix[2] + 5 && std::abs(pix[0] - pix[2]) < 12;  // not grass
      if (maxChannel(a, row, col) < 130 && greyish) {
        ++asphalt;
        asphalt_changed += a.at<cv::Vec3b>(row, col) != d.at<cv::Vec3b>(row, col);
      }
    }
  ASSERT_GT(asphalt, 5000);
  EXPECT_GT(asphalt_changed, asphalt / 4);
  ASSERT_GT(mask_a, 500);
  EXPECT_LT(mask_xor, mask_a / 50);
}

// (4) Quarter circle of radius 100 m in 1 m segments: the paint is where the projected curve is.
TEST(Renderer, CurvedRoadMarkingsFollowTheProjectedCurve) {
  const sim::RoadNetwork net = test::curvedRoad(100.0);
  ASSERT_EQ(net.boundaries.size(), 3u);
  const Frame f = render(net, test::curvedRoadPose(15.0));
  for (const auto& b : net.boundaries) {
    int checked = 0;
    double u_min = 1e9, u_max = -1e9;
    for (int row = kRoiTop; row < f.bgr.rows; ++row) {
      for (const Hit& h : stripeHits(f.camera, b.polyline, row)) {
        const double u = h.u;
        if (u < 8 || u > f.bgr.cols - 9) continue;
        // Rows where the stripe is at least a pixel wide and not too flat for a row centroid.
        if (h.perp_px < 1.0 || std::abs(h.slope) > 4.0) continue;
        const double w = h.perp_px * std::sqrt(1 + h.slope * h.slope);  // along the row
        const auto c = brightCentroid(f.bgr, row, u, w + 5);
        ASSERT_TRUE(c.has_value()) << b.id << " row " << row;
        EXPECT_NEAR(*c, u, 1.5) << b.id << " row " << row;
        u_min = std::min(u_min, u);
        u_max = std::max(u_max, u);
        ++checked;
      }
    }
    EXPECT_GT(checked, 30) << b.id;
    EXPECT_GT(u_max - u_min, 60) << b.id;
  }
  // It is a curve in the image: the centre line's columns leave the chord between its ends.
  const auto& centre = boundary(net, sim::MarkingType::kCentre, "-E0");
  const double r0 = f.bgr.rows - 1, r1 = kRoiTop + 10;
  const double u0 = crossings(f.camera, centre.polyline, r0).at(0);
  const double u1 = crossings(f.camera, centre.polyline, r1).at(0);
  const double rm = (r0 + r1) / 2;
  const double um = crossings(f.camera, centre.polyline, rm).at(0);
  EXPECT_GT(std::abs(um - (u0 + u1) / 2), 5.0);
}

// Fog pulls far surfaces to the horizon colour; a low sun darkens the road.
TEST(Renderer, FogAndSunElevation) {
  const sim::RoadNetwork net = test::straightRoad();
  sim::Lighting foggy;
  foggy.fog_density = 0.05;
  const Frame clear = render(net, test::straightRoadPose());
  const Frame fog = render(net, test::straightRoadPose(), {}, 1, foggy);
  const int far_row = kRoiTop + 2, near_row = clear.bgr.rows - 5;
  const int col = clear.bgr.cols / 2;
  // sky_horizon (0.75, 0.82, 0.90) in sRGB is about (225, 235, 243) in R, G, B.
  const cv::Vec3b far = fog.bgr.at<cv::Vec3b>(far_row, col);
  EXPECT_NEAR(far[2], 225, 12);
  EXPECT_NEAR(far[1], 235, 12);
  EXPECT_NEAR(far[0], 243, 12);
  EXPECT_GT(grey(fog.bgr, near_row, col), grey(clear.bgr, near_row, col) + 20);
  sim::Lighting low;
  low.sun_elevation_deg = 5.0;
  const Frame dusk = render(net, test::straightRoadPose(), {}, 1, low);
  EXPECT_LT(grey(dusk.bgr, near_row, col), grey(clear.bgr, near_row, col) - 10);
}

// MSAA renders the same scene (resolved) with the paint in the same place.
TEST(Renderer, MultisampledMatchesSingleSample) {
  const sim::RoadNetwork net = test::straightRoad();
  RenderParams p;
  p.msaa_samples = 4;
  const Frame one = render(net, test::straightRoadPose());
  const Frame four = render(net, test::straightRoadPose(), {}, 1, {}, p);
  double sum = 0;
  for (int row = 0; row < one.bgr.rows; ++row)
    for (int col = 0; col < one.bgr.cols; ++col)
      sum += std::abs(grey(one.bgr, row, col) - grey(four.bgr, row, col));
  EXPECT_LT(sum / one.bgr.total(), 2.0);
}

// (5) Bad input is refused with an exception, not a crash.
TEST(Renderer, RejectsBadInput) {
  sim::CameraParams cam;
  RenderParams p;
  p.msaa_samples = 0;
  EXPECT_THROW(Renderer r(cam, p), std::invalid_argument);
  p.msaa_samples = -3;
  EXPECT_THROW(Renderer r(cam, p), std::invalid_argument);
  p.msaa_samples = 1024;
  EXPECT_THROW(Renderer r(cam, p), RenderError);
  sim::CameraParams empty;
  empty.width = 0;
  EXPECT_THROW(Renderer r(empty, RenderParams{}), std::invalid_argument);
  empty.width = 512;
  empty.height = 0;
  EXPECT_THROW(Renderer r(empty, RenderParams{}), std::invalid_argument);
  RenderParams clip;
  clip.near_m = 10.0;
  clip.far_m = 5.0;
  EXPECT_THROW(Renderer r(cam, clip), std::invalid_argument);

  // A camera of another size than the renderer's.
  Renderer r(cam);
  r.setScene(test::straightRoad(), sim::MarkingStyle{}, 1);
  sim::CameraParams small = cam;
  small.width = 256;
  small.height = 144;
  const sim::PinholeCamera other(small);
  cv::Mat bgr;
  EXPECT_THROW(r.render(other, sim::Lighting{}, bgr), std::invalid_argument);
  // An empty network renders sky over a plain of grass without trouble.
  r.setScene(sim::RoadNetwork{}, sim::MarkingStyle{}, 1);
  const sim::PinholeCamera ok(cam);
  EXPECT_NO_THROW(r.render(ok, sim::Lighting{}, bgr));
  EXPECT_EQ(bgr.size(), cv::Size(cam.width, cam.height));
}

// Several renderers in one thread each keep their own context.
TEST(Renderer, TwoRenderersInterleaved) {
  sim::PinholeCamera cam{sim::CameraParams{}};
  cam.setVehiclePose(test::straightRoadPose());
  Renderer a(cam.params()), b(cam.params());
  a.setScene(test::straightRoad(), sim::MarkingStyle{}, 1);
  b.setScene(test::curvedRoad(), sim::MarkingStyle{}, 1);
  cv::Mat fa1, fb, fa2;
  a.render(cam, sim::Lighting{}, fa1);
  b.render(cam, sim::Lighting{}, fb);
  a.render(cam, sim::Lighting{}, fa2);
  EXPECT_EQ(std::memcmp(fa1.data, fa2.data, fa1.total() * fa1.elemSize()), 0);
  EXPECT_NE(std::memcmp(fa1.data, fb.data, fa1.total() * fa1.elemSize()), 0);
}

}  // namespace
}  // namespace ades::renderer
