// Renderer through OSMesa: geometry agrees with the camera model, appearance fits the lane
// detector's thresholds, frames are deterministic. Each test runs in its own process (ctest).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <time.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "ades/renderer/renderer.hpp"
#include "ades/renderer/scene_mesh.hpp"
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

// ---- The world: signs, vehicles, scenery, shadows, night, weather ----------------------------

/// Views of the town scene as PNGs (ADES_RENDER_VIEWS=<dir> writes <dir>/r3_*.png; skipped
/// otherwise). For looking at, not for asserting.
TEST(RendererViews, SavePngs) {
  const char* dir = std::getenv("ADES_RENDER_VIEWS");
  if (!dir) GTEST_SKIP() << "set ADES_RENDER_VIEWS=<dir> to write the views";
  const std::string out(dir);
  sim::PinholeCamera cam{sim::CameraParams{}};
  cam.setVehiclePose(test::straightRoadPose(50.0));
  cv::Mat bgr;
  {
    const test::TownScene town = test::townScene(50.0);
    Renderer r(cam.params());
    r.setScene(town.net, sim::MarkingStyle{}, 3);
    r.setWorld(town.scenery, town.signs);
    r.render(cam, test::dayLight(), town.vehicles, bgr);
    cv::imwrite(out + "/r3_day.png", bgr);
    sim::Lighting noshadow = test::dayLight();
    noshadow.shadows = false;
    r.render(cam, noshadow, town.vehicles, bgr);
    cv::imwrite(out + "/r3_day_noshadow.png", bgr);
    sim::Lighting low = test::dayLight();
    low.sun_elevation_deg = 25.0;
    low.sun_azimuth_deg = 200.0;
    r.render(cam, low, town.vehicles, bgr);
    cv::imwrite(out + "/r3_shadows.png", bgr);
    sim::Lighting night = test::nightLight();
    night.exposure = 3.0;  // as an auto-exposed camera would
    r.render(cam, night, town.vehicles, bgr);
    cv::imwrite(out + "/r3_night.png", bgr);
    r.render(cam, test::duskLight(), town.vehicles, bgr);
    cv::imwrite(out + "/r3_dusk.png", bgr);
    sim::Lighting fog = test::dayLight();
    fog.fog_density = 0.02;
    r.render(cam, fog, town.vehicles, bgr);
    cv::imwrite(out + "/r3_fog.png", bgr);
    sim::Lighting rain = test::overcastLight();
    rain.rain = 1.0;
    r.render(cam, rain, town.vehicles, bgr);
    cv::imwrite(out + "/r3_rain.png", bgr);
    sim::Lighting rain_night = night;
    rain_night.rain = 1.0;
    r.render(cam, rain_night, town.vehicles, bgr);
    cv::imwrite(out + "/r3_rain_night.png", bgr);
    cv::Mat ids;
    r.renderIds(cam, town.vehicles, ids);
    cv::Mat vis(ids.size(), CV_8UC3);
    for (int y = 0; y < ids.rows; ++y)
      for (int x = 0; x < ids.cols; ++x) {
        const int id = ids.at<int>(y, x);
        const unsigned h = static_cast<unsigned>(id) * 2654435761u;
        vis.at<cv::Vec3b>(y, x) =
            id == 0 ? cv::Vec3b(0, 0, 0)
                    : cv::Vec3b(64 + (h >> 8) % 192, 64 + (h >> 16) % 192, 64 + (h >> 24) % 192);
      }
    cv::imwrite(out + "/r3_ids.png", vis);
  }
  {
    const test::TownScene town = test::townScene(50.0, true);
    Renderer r(cam.params());
    r.setScene(town.net, sim::MarkingStyle{}, 3);
    r.setWorld(town.scenery, town.signs);
    sim::PinholeCamera in = cam;
    in.setVehiclePose(test::straightRoadPose(100.0));
    r.render(in, test::dayLight(), town.vehicles, bgr);
    cv::imwrite(out + "/r3_tunnel_portal.png", bgr);
    in.setVehiclePose(test::straightRoadPose(200.0));
    r.render(in, test::dayLight(), town.vehicles, bgr);
    cv::imwrite(out + "/r3_tunnel.png", bgr);
    in.setVehiclePose(test::straightRoadPose(30.0));
    r.render(in, test::dayLight(), town.vehicles, bgr);
    cv::imwrite(out + "/r3_tunnel_far.png", bgr);
    sim::Lighting night = test::nightLight();
    night.exposure = 3.0;
    in.setVehiclePose(test::straightRoadPose(200.0));
    r.render(in, night, town.vehicles, bgr);
    cv::imwrite(out + "/r3_tunnel_night.png", bgr);
  }
}

/// Mean grey of the pixels whose ground point (z = 0) lies in [x0, x1] x [y0, y1].
double groundPatchGrey(const cv::Mat& img, const sim::PinholeCamera& cam, double x0, double x1,
                       double y0, double y1, int* count = nullptr) {
  double sum = 0;
  int n = 0;
  for (int row = kRoiTop; row < img.rows; ++row)
    for (int col = 0; col < img.cols; ++col) {
      const auto g = cam.pixelToGround({static_cast<double>(col), static_cast<double>(row)});
      if (!g || g->x() < x0 || g->x() > x1 || g->y() < y0 || g->y() > y1) continue;
      sum += grey(img, row, col);
      ++n;
    }
  if (count) *count = n;
  return n ? sum / n : std::numeric_limits<double>::quiet_NaN();
}

// A building between the sun and the road: the road in its cast shadow is darker than the lit
// road nearby; with shadows off the same pixels are exactly those of the road without it.
TEST(RendererWorld, BuildingCastsShadowOnTheRoad) {
  const sim::RoadNetwork net = test::straightRoad();
  sim::PinholeCamera cam{sim::CameraParams{}};
  cam.setVehiclePose(test::straightRoadPose(50.0));
  sim::Scenery scenery;
  // 10 m high box right of the road, x 65..75, y -11..-5; the sun due south (from -y) at 40 deg
  // throws its shadow 11.9 m toward +y: over the whole road between x 65 and 75.
  scenery.objects.push_back(test::sceneryObject(sim::SceneryObject::Kind::kBuilding, 70.0, -8.0,
                                                10.0, 6.0, 10.0, {0.6f, 0.6f, 0.6f}));
  sim::Lighting light;
  light.sun_elevation_deg = 40.0;
  light.sun_azimuth_deg = 180.0;
  Renderer r(cam.params());
  r.setScene(net, sim::MarkingStyle{}, 1);
  cv::Mat bare, lit, off;
  light.shadows = true;
  r.render(cam, light, bare);
  bare = bare.clone();
  r.setWorld(scenery, {});
  r.render(cam, light, lit);
  lit = lit.clone();
  light.shadows = false;
  r.render(cam, light, off);
  int n_shadow = 0, n_lit = 0;
  const double in_shadow = groundPatchGrey(lit, cam, 66.5, 73.5, -3.0, 1.0, &n_shadow);
  const double in_sun = groundPatchGrey(lit, cam, 80.0, 90.0, -3.0, 1.0, &n_lit);
  ASSERT_GT(n_shadow, 100);
  ASSERT_GT(n_lit, 100);
  RecordProperty("shadow_grey", std::to_string(in_shadow));
  RecordProperty("sun_grey", std::to_string(in_sun));
  EXPECT_LT(in_shadow, 0.8 * in_sun) << "shadow " << in_shadow << " sun " << in_sun;
  const double bare_shadow = groundPatchGrey(bare, cam, 66.5, 73.5, -3.0, 1.0);
  EXPECT_NEAR(in_sun, groundPatchGrey(bare, cam, 80.0, 90.0, -3.0, 1.0), 0.5);
  // Shadows off: the patch is as without the building, byte for byte.
  EXPECT_NEAR(groundPatchGrey(off, cam, 66.5, 73.5, -3.0, 1.0), bare_shadow, 1e-9);
  EXPECT_NEAR(groundPatchGrey(off, cam, 66.5, 73.5, -3.0, 1.0) /
                  groundPatchGrey(off, cam, 80.0, 90.0, -3.0, 1.0),
              1.0, 0.08);
}

/// The first catalog class of a shape (and family, unless any).
const sim::SignClass& classOf(sim::SignShape shape, std::optional<sim::SignFamily> family = {}) {
  for (const auto& c : sim::signCatalog())
    if (c.shape == shape && (!family || c.family == *family)) return c;
  throw std::runtime_error("no such sign class in the catalog");
}

/// Pixel bounding box (inclusive column and row ranges) and pixel count of an id.
struct IdBox {
  int c0 = 1 << 30, c1 = -1, r0 = 1 << 30, r1 = -1, n = 0;
};
IdBox idBox(const cv::Mat& ids, int id) {
  IdBox b;
  for (int r = 0; r < ids.rows; ++r)
    for (int c = 0; c < ids.cols; ++c)
      if (ids.at<int>(r, c) == id) {
        b.c0 = std::min(b.c0, c);
        b.c1 = std::max(b.c1, c);
        b.r0 = std::min(b.r0, r);
        b.r1 = std::max(b.r1, r);
        ++b.n;
      }
  return b;
}

/// The pixels whose centres lie in the bounding box of the face's four projected corners.
IdBox cornerBox(const sim::SignInstance& s, const sim::PinholeCamera& cam) {
  Eigen::Vector3d right, up, normal;
  signFaceAxes(s, right, up, normal);
  double u0 = 1e9, u1 = -1e9, v0 = 1e9, v1 = -1e9;
  for (const double x : {-0.5, 0.5})
    for (const double y : {-0.5, 0.5}) {
      const auto uv = cam.project(s.face_centre_m + s.face_size_m * (x * right + y * up));
      EXPECT_TRUE(uv.has_value());
      if (!uv) continue;
      u0 = std::min(u0, uv->x());
      u1 = std::max(u1, uv->x());
      v0 = std::min(v0, uv->y());
      v1 = std::max(v1, uv->y());
    }
  IdBox b;
  b.c0 = static_cast<int>(std::ceil(u0));
  b.c1 = static_cast<int>(std::floor(u1));
  b.r0 = static_cast<int>(std::ceil(v0));
  b.r1 = static_cast<int>(std::floor(v1));
  return b;
}

double boxIoU(const IdBox& a, const IdBox& b) {
  const int iw = std::min(a.c1, b.c1) - std::max(a.c0, b.c0) + 1;
  const int ih = std::min(a.r1, b.r1) - std::max(a.r0, b.r0) + 1;
  if (iw <= 0 || ih <= 0) return 0.0;
  const double inter = static_cast<double>(iw) * ih;
  const double area_a = static_cast<double>(a.c1 - a.c0 + 1) * (a.r1 - a.r0 + 1);
  const double area_b = static_cast<double>(b.c1 - b.c0 + 1) * (b.r1 - b.r0 + 1);
  return inter / (area_a + area_b - inter);
}

/// A straight road with signs (and optionally vehicles), the ego at x = 50 (camera x 48.5).
struct SignScene {
  sim::RoadNetwork net = test::straightRoad();
  sim::PinholeCamera cam{sim::CameraParams{}};
  std::vector<sim::SignInstance> signs;
  SignScene() { cam.setVehiclePose(test::straightRoadPose(50.0)); }
  double camX() const { return cam.position().x(); }
};

// Signs 20 m and 60 m ahead on the right: their faces in the ID buffer cover the pixels of
// their projected corners' box; a red-bordered circle renders red-ish there; the rest of the
// view (road, ground, sky) is 0, the post and back plate are the sign's back id.
TEST(RendererWorld, SignsAppearWhereTheCameraProjectsThem) {
  const sim::SignClass& red_circle =
      classOf(sim::SignShape::kCircle, sim::SignFamily::kProhibition);
  const sim::SignClass& square = classOf(sim::SignShape::kRectangle);
  SignScene sc;
  const auto sign = [&](int id, const sim::SignClass& cls, double ahead, double size) {
    sim::SignInstance s;
    s.instance_id = id;
    s.class_id = cls.id;
    s.face_centre_m = Eigen::Vector3d(sc.camX() + ahead, -4.5, 2.0);
    s.facing_rad = M_PI;
    s.face_size_m = size;
    return s;
  };
  sc.signs = {sign(11, red_circle, 20.0, 0.9), sign(12, square, 20.0, 0.7),
              sign(13, red_circle, 60.0, 0.9), sign(14, square, 60.0, 0.9)};
  sc.signs[1].face_centre_m.y() = -6.0;  // beside the first
  sc.signs[3].face_centre_m.y() = -6.5;
  Renderer r(sc.cam.params());
  r.setScene(sc.net, sim::MarkingStyle{}, 1);
  r.setWorld(sim::Scenery{}, sc.signs);
  cv::Mat ids, bgr;
  r.renderIds(sc.cam, {}, ids);
  r.render(sc.cam, sim::Lighting{}, bgr);
  ASSERT_EQ(ids.type(), CV_32SC1);
  ASSERT_EQ(ids.size(), bgr.size());
  for (const auto& s : sc.signs) {
    SCOPED_TRACE("sign " + std::to_string(s.instance_id));
    const IdBox got = idBox(ids, kIdSignBase + s.instance_id);
    const IdBox want = cornerBox(s, sc.cam);
    ASSERT_GT(got.n, 0);
    const double iou = boxIoU(got, want);
    RecordProperty("iou_" + std::to_string(s.instance_id), std::to_string(iou));
    EXPECT_GE(iou, 0.9) << "got cols " << got.c0 << ".." << got.c1 << " rows " << got.r0 << ".."
                        << got.r1 << ", want " << want.c0 << ".." << want.c1 << " rows " << want.r0
                        << ".." << want.r1;
    if (s.class_id == square.id) {  // a full square: every pixel of the box
      EXPECT_GE(got.n, 0.9 * (want.c1 - want.c0 + 1) * (want.r1 - want.r0 + 1));
    }
    if (s.class_id == red_circle.id && s.face_centre_m.x() - sc.camX() < 30) {
      int red = 0;
      for (int row = got.r0; row <= got.r1; ++row)
        for (int col = got.c0; col <= got.c1; ++col) {
          if (ids.at<int>(row, col) != kIdSignBase + s.instance_id) continue;
          const cv::Vec3b p = bgr.at<cv::Vec3b>(row, col);
          red += p[2] > p[1] + 40 && p[2] > p[0] + 40;
        }
      EXPECT_GE(red, got.n / 5) << "red pixels " << red << " of " << got.n;
    }
  }
  // Everything else: the post below the face (back id) and 0.
  const int post_col = (idBox(ids, kIdSignBase + 11).c0 + idBox(ids, kIdSignBase + 11).c1) / 2;
  const int below = idBox(ids, kIdSignBase + 11).r1 + 3;
  EXPECT_EQ(ids.at<int>(below, post_col), kIdSignBackBase + 11);
  int nonzero = 0;
  for (int row = 0; row < ids.rows; ++row)
    for (int col = 0; col < ids.cols; ++col) {
      const int id = ids.at<int>(row, col);
      const bool sign_id = (id > kIdSignBase && id < kIdSignBase + 20) ||
                           (id > kIdSignBackBase && id < kIdSignBackBase + 20);
      if (!sign_id) nonzero += id != 0;
    }
  EXPECT_EQ(nonzero, 0);
}

// The back of a sign seen from behind carries the back id, and no face pixel shows.
TEST(RendererWorld, SignSeenFromBehindShowsItsBack) {
  SignScene sc;
  sim::SignInstance s = test::roadSign(5, "stop", sc.camX() + 15.0, -4.5, 2.0, 0.9);
  s.facing_rad = 0.0;  // facing away from the camera
  sc.signs = {s};
  Renderer r(sc.cam.params());
  r.setScene(sc.net, sim::MarkingStyle{}, 1);
  r.setWorld(sim::Scenery{}, sc.signs);
  cv::Mat ids;
  r.renderIds(sc.cam, {}, ids);
  EXPECT_EQ(idBox(ids, kIdSignBase + 5).n, 0);
  EXPECT_GT(idBox(ids, kIdSignBackBase + 5).n, 50);
}

// A vehicle ahead hides the marking and the sign behind it in the ID buffer; ids are 0 on the
// road around it, and its pixels carry kIdVehicleBase + its index.
TEST(RendererWorld, VehicleOccludesSignAndMarking) {
  SignScene sc;
  // A sign low over the lane, 30 m ahead; a truck 12 m ahead in the same lane hides it.
  sim::SignInstance s = test::roadSign(7, "stop", sc.camX() + 30.0, -1.75, 1.5, 0.9);
  s.has_post = false;
  sc.signs = {s};
  Renderer r(sc.cam.params());
  r.setScene(sc.net, sim::MarkingStyle{}, 1);
  r.setWorld(sim::Scenery{}, sc.signs);
  cv::Mat free_ids, ids;
  r.renderIds(sc.cam, {}, free_ids);
  const IdBox face = idBox(free_ids, kIdSignBase + 7);
  ASSERT_GT(face.n, 50);
  std::vector<sim::VehicleState> vehicles = {
      test::roadVehicle(sc.camX() + 8.0, 1.75, true),  // index 0: oncoming, left of the truck
      test::roadVehicle(sc.camX() + 12.0 + 12.0, -1.75, false, true)};  // index 1: truck ahead
  r.renderIds(sc.cam, vehicles, ids);
  EXPECT_EQ(idBox(ids, kIdSignBase + 7).n, 0) << "the truck hides the sign";
  const IdBox truck = idBox(ids, kIdVehicleBase + 1);
  ASSERT_GT(truck.n, 1000);
  EXPECT_GT(idBox(ids, kIdVehicleBase + 0).n, 0);
  // The truck's box contains the sign's (it is in front of it).
  EXPECT_LE(truck.c0, face.c0);
  EXPECT_GE(truck.c1, face.c1);
  // The markings are road: 0 without vehicles.
  const auto& right = boundary(sc.net, sim::MarkingType::kSolid, "E0");
  int road = 0;
  for (int row = kRoiTop; row < ids.rows; ++row) {
    const auto us = crossings(sc.cam, right.polyline, row);
    if (us.size() != 1 || us[0] < 0 || us[0] > ids.cols - 1) continue;
    const int col = static_cast<int>(std::lround(us[0]));
    EXPECT_EQ(free_ids.at<int>(row, col), 0) << "row " << row;
    road += ids.at<int>(row, col) == 0;
  }
  EXPECT_GT(road, 10);
  // Road centre 5 m ahead is 0 with the vehicles too.
  const auto near_px = sc.cam.project(Eigen::Vector3d(sc.camX() + 6.0, -1.75, 0.0));
  ASSERT_TRUE(near_px.has_value());
  EXPECT_EQ(ids.at<int>(static_cast<int>(std::lround(near_px->y())),
                        static_cast<int>(std::lround(near_px->x()))),
            0);
  // The centre line passes behind the truck: some of its rows belong to the truck.
  const auto& centre = boundary(sc.net, sim::MarkingType::kCentre, "-E0");
  int centre_hidden = 0;
  for (int row = kRoiTop; row < ids.rows; ++row) {
    const auto us = crossings(sc.cam, centre.polyline, row);
    if (us.size() != 1 || us[0] < 0 || us[0] > ids.cols - 1) continue;
    centre_hidden += ids.at<int>(row, static_cast<int>(std::lround(us[0]))) == kIdVehicleBase + 1;
  }
  EXPECT_GT(centre_hidden, 3) << "the truck (2.5 m wide, 1.75 m off the centre line) hides it";
}

// render() and renderIds() rasterise the same pixels: where the ID buffer shows the vehicle,
// the frame differs from the frame without it, and nowhere else (no anti-aliasing on).
TEST(RendererWorld, IdsAlignWithTheRenderedPixels) {
  SignScene sc;
  Renderer r(sc.cam.params());
  r.setScene(sc.net, sim::MarkingStyle{}, 1);
  sim::Lighting light;
  light.shadows = false;  // a shadow would change road pixels outside the vehicle
  std::vector<sim::VehicleState> vehicles = {
      test::roadVehicle(sc.camX() + 15.0, -1.75, false, false, {0.9f, 0.1f, 0.1f})};
  cv::Mat bare, with, ids;
  r.render(sc.cam, light, bare);
  bare = bare.clone();
  r.render(sc.cam, light, vehicles, with);
  r.renderIds(sc.cam, vehicles, ids);
  int inside = 0, mismatch = 0;
  for (int row = 0; row < ids.rows; ++row)
    for (int col = 0; col < ids.cols; ++col) {
      const bool vehicle = ids.at<int>(row, col) == kIdVehicleBase;
      const bool changed = bare.at<cv::Vec3b>(row, col) != with.at<cv::Vec3b>(row, col);
      inside += vehicle;
      mismatch += vehicle != changed;
    }
  ASSERT_GT(inside, 1000);
  // A vehicle pixel may by chance look like the road it hides; allow a few.
  EXPECT_LE(mismatch, inside / 200) << mismatch << " of " << inside;
}

/// Mean grey of the ego lane's asphalt (the middle half between the right edge line and the
/// centre line) over rows [row0, rows).
double laneGrey(const cv::Mat& img, const sim::PinholeCamera& cam, const sim::RoadNetwork& net,
                int row0) {
  const auto& right = boundary(net, sim::MarkingType::kSolid, "E0");
  const auto& centre = boundary(net, sim::MarkingType::kCentre, "-E0");
  double sum = 0;
  int n = 0;
  for (int row = row0; row < img.rows; ++row) {
    const auto ur = crossings(cam, right.polyline, row);
    const auto uc = crossings(cam, centre.polyline, row);
    if (uc.size() != 1) continue;
    const double lo = ur.empty() ? img.cols - 1.0 : ur[0];
    const double a0 = std::max(0.0, uc[0] + 0.25 * (lo - uc[0]));
    const double a1 = std::min(img.cols - 1.0, uc[0] + 0.75 * (lo - uc[0]));
    for (int col = static_cast<int>(std::ceil(a0)); col <= static_cast<int>(a1); ++col) {
      sum += grey(img, row, col);
      ++n;
    }
  }
  return n ? sum / n : std::numeric_limits<double>::quiet_NaN();
}

// The road gets darker from day to overcast to dusk to night (lighting states built from the
// Lighting fields); the night sky is dark.
TEST(RendererLighting, RoadLuminanceOrderDayOvercastDuskNight) {
  const sim::RoadNetwork net = test::straightRoad();
  const sim::Lighting lights[] = {test::dayLight(), test::overcastLight(), test::duskLight(),
                                  test::nightLight()};
  double prev = 1e9;
  for (const auto& l : lights) {
    const Frame f = render(net, test::straightRoadPose(), {}, 1, l);
    const double g = laneGrey(f.bgr, f.camera, net, kRoiTop);
    RecordProperty("lane_grey_" + std::to_string(&l - lights), std::to_string(g));
    EXPECT_LT(g, prev - 3.0) << "lighting " << (&l - lights);
    prev = g;
    if (&l == &lights[3]) {
      EXPECT_LT(grey(f.bgr, 10, f.bgr.cols / 2), 20.0) << "night sky";
    }
  }
}

// Night: the low beams light the near road.
TEST(RendererLighting, HeadlightsLightTheNearRoad) {
  const sim::RoadNetwork net = test::straightRoad();
  sim::Lighting night = test::nightLight();
  night.headlight_intensity = 0.0;
  const Frame dark = render(net, test::straightRoadPose(), {}, 1, night);
  night.headlight_intensity = 1.0;
  const Frame lit = render(net, test::straightRoadPose(), {}, 1, night);
  const int row0 = lit.bgr.rows - 40;
  const double g_dark = laneGrey(dark.bgr, dark.camera, net, row0);
  const double g_lit = laneGrey(lit.bgr, lit.camera, net, row0);
  RecordProperty("dark", std::to_string(g_dark));
  RecordProperty("lit", std::to_string(g_lit));
  EXPECT_GT(g_lit, g_dark + 15.0);
  // The beams reach far less than the horizon: rows just under it stay dark.
  EXPECT_LT(laneGrey(lit.bgr, lit.camera, net, kRoiTop), g_lit);
}

/// Michelson-like contrast of a sign's face against a ring of background pixels around its
/// box: |mean face - mean background| / (mean face + mean background).
double faceContrast(const cv::Mat& bgr, const cv::Mat& ids, int id) {
  const IdBox b = idBox(ids, id);
  EXPECT_GT(b.n, 0);
  double face = 0, bg = 0;
  int nf = 0, nb = 0;
  const int m = std::max(3, (b.c1 - b.c0) / 2);
  for (int row = std::max(0, b.r0 - m); row <= std::min(bgr.rows - 1, b.r1 + m); ++row)
    for (int col = std::max(0, b.c0 - m); col <= std::min(bgr.cols - 1, b.c1 + m); ++col) {
      const int v = ids.at<int>(row, col);
      if (v == id) {
        face += grey(bgr, row, col);
        ++nf;
      } else if (v == 0) {
        bg += grey(bgr, row, col);
        ++nb;
      }
    }
  face /= std::max(nf, 1);
  bg /= std::max(nb, 1);
  return std::abs(face - bg) / (face + bg);
}

// Fog hides far signs: the contrast of a face against its background is lower at 60 m with fog
// than without, and lower at 60 m than at 20 m in fog.
TEST(RendererLighting, FogLowersTheContrastOfFarSigns) {
  SignScene sc;
  const sim::SignClass& square = classOf(sim::SignShape::kRectangle);
  for (const double ahead : {20.0, 60.0}) {
    sim::SignInstance s;
    s.instance_id = static_cast<int>(ahead);
    s.class_id = square.id;
    s.face_centre_m = Eigen::Vector3d(sc.camX() + ahead, -4.5, 2.2);
    s.facing_rad = M_PI;
    s.face_size_m = 0.9;
    sc.signs.push_back(s);
  }
  Renderer r(sc.cam.params());
  r.setScene(sc.net, sim::MarkingStyle{}, 1);
  r.setWorld(sim::Scenery{}, sc.signs);
  cv::Mat ids, clear, fog;
  r.renderIds(sc.cam, {}, ids);
  sim::Lighting light;
  r.render(sc.cam, light, clear);
  clear = clear.clone();
  light.fog_density = 0.03;
  r.render(sc.cam, light, fog);
  const double c20_clear = faceContrast(clear, ids, kIdSignBase + 20);
  const double c60_clear = faceContrast(clear, ids, kIdSignBase + 60);
  const double c20_fog = faceContrast(fog, ids, kIdSignBase + 20);
  const double c60_fog = faceContrast(fog, ids, kIdSignBase + 60);
  RecordProperty("contrast", std::to_string(c20_clear) + " " + std::to_string(c60_clear) + " " +
                                 std::to_string(c20_fog) + " " + std::to_string(c60_fog));
  EXPECT_GT(c60_clear, 0.1);
  EXPECT_LT(c60_fog, 0.7 * c60_clear);
  EXPECT_LT(c60_fog, 0.7 * c20_fog);
}

// Rain darkens the near road (wet asphalt) by day and under cloud.
TEST(RendererLighting, RainDarkensTheRoad) {
  const sim::RoadNetwork net = test::straightRoad();
  for (sim::Lighting l : {test::dayLight(), test::overcastLight()}) {
    const Frame dry = render(net, test::straightRoadPose(), {}, 1, l);
    l.rain = 1.0;
    const Frame wet = render(net, test::straightRoadPose(), {}, 1, l);
    const int row0 = dry.bgr.rows - 50;
    const double g_dry = laneGrey(dry.bgr, dry.camera, net, row0);
    const double g_wet = laneGrey(wet.bgr, wet.camera, net, row0);
    RecordProperty("dry_wet", std::to_string(g_dry) + " " + std::to_string(g_wet));
    EXPECT_LT(g_wet, g_dry - 8.0);
  }
}

// Inside a tunnel the sun does not reach the road, and the sky's light hardly: the road 10 m
// ahead deep inside is much darker than the same road without the tunnel, in its shadow
// range and beyond it (shadows on and off).
TEST(RendererLighting, TunnelBlocksTheSun) {
  const test::TownScene town = test::townScene(50.0, true);
  sim::Scenery only_tunnel;
  only_tunnel.tunnels = town.scenery.tunnels;  // x 120 .. 400
  sim::PinholeCamera cam{sim::CameraParams{}};
  cam.setVehiclePose(test::straightRoadPose(250.0));
  Renderer r(cam.params());
  r.setScene(town.net, sim::MarkingStyle{}, 1);
  for (const bool shadows : {true, false}) {
    sim::Lighting light;
    light.shadows = shadows;
    cv::Mat open, covered;
    r.setWorld(sim::Scenery{}, {});
    r.render(cam, light, open);
    open = open.clone();
    r.setWorld(only_tunnel, {});
    r.render(cam, light, covered);
    const double g_open = laneGrey(open, cam, town.net, open.rows - 40);
    const double g_covered = laneGrey(covered, cam, town.net, covered.rows - 40);
    RecordProperty(std::string("open_covered_") + (shadows ? "shadows" : "noshadows"),
                   std::to_string(g_open) + " " + std::to_string(g_covered));
    EXPECT_LT(g_covered, 0.7 * g_open) << (shadows ? "shadows on" : "shadows off");
  }
}

// The full town (signs, traffic, scenery, a tunnel) renders byte-identically again, from the
// same and from a new renderer, in every lighting variant, and so do the ids.
TEST(RendererWorld, DeterministicWithWorldAndAllVariants) {
  const test::TownScene town = test::townScene(50.0, true);
  sim::PinholeCamera cam{sim::CameraParams{}};
  cam.setVehiclePose(test::straightRoadPose(90.0));
  sim::Lighting rainy_night = test::nightLight();
  rainy_night.rain = 0.7;
  sim::Lighting foggy = test::dayLight();
  foggy.fog_density = 0.01;
  const std::vector<sim::Lighting> lights = {test::dayLight(), test::duskLight(), rainy_night,
                                             foggy};
  std::vector<cv::Mat> first;
  cv::Mat ids_a, ids_b;
  {
    Renderer r(cam.params());
    r.setScene(town.net, sim::MarkingStyle{}, 4);
    r.setWorld(town.scenery, town.signs);
    for (const auto& l : lights) {
      cv::Mat a, b;
      r.render(cam, l, town.vehicles, a);
      a = a.clone();
      r.render(cam, l, town.vehicles, b);
      ASSERT_EQ(std::memcmp(a.data, b.data, a.total() * a.elemSize()), 0);
      first.push_back(a);
    }
    r.renderIds(cam, town.vehicles, ids_a);
  }
  Renderer r(cam.params());
  r.setScene(town.net, sim::MarkingStyle{}, 4);
  r.setWorld(town.scenery, town.signs);
  r.renderIds(cam, town.vehicles, ids_b);
  EXPECT_EQ(std::memcmp(ids_a.data, ids_b.data, ids_a.total() * ids_a.elemSize()), 0);
  for (size_t k = lights.size(); k-- > 0;) {  // other order: no state carried between frames
    cv::Mat c;
    r.render(cam, lights[k], town.vehicles, c);
    EXPECT_EQ(std::memcmp(first[k].data, c.data, c.total() * c.elemSize()), 0) << "lighting " << k;
  }
  // Different views differ (the test would pass on a constant image otherwise).
  EXPECT_NE(std::memcmp(first[0].data, first[1].data, first[0].total() * first[0].elemSize()), 0);
}

// A faded sign's colours are washed toward grey: its face is less saturated than a new one's.
TEST(RendererWorld, FadedSignsAreLessSaturated) {
  const sim::SignClass& red_circle =
      classOf(sim::SignShape::kCircle, sim::SignFamily::kProhibition);
  SignScene sc;
  for (const double fade : {0.0, 1.0}) {
    sim::SignInstance s;
    s.instance_id = fade > 0 ? 2 : 1;
    s.class_id = red_circle.id;
    s.face_centre_m = Eigen::Vector3d(sc.camX() + 12.0, fade > 0 ? -5.5 : -4.3, 2.0);
    s.facing_rad = M_PI;
    s.face_size_m = 0.9;
    s.fade = fade;
    sc.signs.push_back(s);
  }
  Renderer r(sc.cam.params());
  r.setScene(sc.net, sim::MarkingStyle{}, 1);
  r.setWorld(sim::Scenery{}, sc.signs);
  cv::Mat ids, bgr;
  r.renderIds(sc.cam, {}, ids);
  r.render(sc.cam, sim::Lighting{}, bgr);
  double sat[2] = {0, 0};
  for (const int id : {1, 2}) {
    int n = 0;
    for (int row = 0; row < ids.rows; ++row)
      for (int col = 0; col < ids.cols; ++col)
        if (ids.at<int>(row, col) == kIdSignBase + id) {
          sat[id - 1] += maxChannel(bgr, row, col) - minChannel(bgr, row, col);
          ++n;
        }
    ASSERT_GT(n, 200);
    sat[id - 1] /= n;
  }
  EXPECT_LT(sat[1], 0.5 * sat[0]) << "saturation new " << sat[0] << " faded " << sat[1];
}

// The world renders through the multisampled target too, like the single-sample one.
// A renderer of the town scene with the given MSAA samples per pixel.
std::unique_ptr<Renderer> townRenderer(const test::TownScene& town, const sim::PinholeCamera& cam,
                                       int samples) {
  RenderParams p;
  p.msaa_samples = samples;
  auto r = std::make_unique<Renderer>(cam.params(), p);
  r->setScene(town.net, sim::MarkingStyle{}, 1);
  r->setWorld(town.scenery, town.signs);
  return r;
}

TEST(RendererWorld, MultisampledWorldMatchesSingleSample) {
  const test::TownScene town = test::townScene(50.0);
  sim::PinholeCamera cam{sim::CameraParams{}};
  cam.setVehiclePose(test::straightRoadPose(50.0));
  cv::Mat one, four;
  for (const int samples : {1, 4})
    townRenderer(town, cam, samples)
        ->render(cam, sim::Lighting{}, town.vehicles, samples == 1 ? one : four);
  double sum = 0;
  for (int row = 0; row < one.rows; ++row)
    for (int col = 0; col < one.cols; ++col)
      sum += std::abs(grey(one, row, col) - grey(four, row, col));
  EXPECT_LT(sum / one.total(), 3.0);
  EXPECT_GT(sum, 0.0);  // edges are anti-aliased
}

// renderWithIds() draws both in one pass: byte for byte the frame of render() and the ID
// buffer of renderIds(), under every lighting preset (shadows, lamps, fog, rain) and with the
// multisampled target, where it falls back to two passes.
TEST(RendererWorld, OnePassIdsMatchTheIdPass) {
  const test::TownScene town = test::townScene(50.0);
  sim::PinholeCamera cam{sim::CameraParams{}};
  cam.setVehiclePose(test::straightRoadPose(50.0));
  for (const int samples : {1, 4}) {
    const auto r = townRenderer(town, cam, samples);
    for (const auto& name : sim::lightingPresetNames()) {
      const sim::Lighting light = sim::lightingPreset(name);
      cv::Mat bgr, ids, bgr1, ids1;
      r->render(cam, light, town.vehicles, bgr);
      r->renderIds(cam, town.vehicles, ids);
      r->renderWithIds(cam, light, town.vehicles, bgr1, ids1);
      ASSERT_EQ(ids1.type(), CV_32SC1);
      EXPECT_EQ(cv::norm(bgr, bgr1, cv::NORM_INF), 0.0) << name << ", " << samples << " samples";
      EXPECT_EQ(cv::countNonZero(ids != ids1), 0) << name << ", " << samples << " samples";
      EXPECT_GT(cv::countNonZero(ids), 1000) << name;  // objects in view, not an empty buffer
      // And a plain render() afterwards is unchanged by the second target's state.
      cv::Mat again;
      r->render(cam, light, town.vehicles, again);
      EXPECT_EQ(cv::norm(bgr, again, cv::NORM_INF), 0.0) << name;
    }
  }
}

/// Median render() time of 200 frames of the town scene (20 signs, 30 vehicles, scenery) with
/// the ego and the traffic moving, per configuration (ADES_RENDER_TIMING=1; skipped otherwise).
TEST(RendererTiming, MedianOf200Frames) {
  const char* only = std::getenv("ADES_RENDER_TIMING");  // 1, or the name of one configuration
  if (!only) GTEST_SKIP() << "set ADES_RENDER_TIMING=1 to time";
  const int frames = 200;
  const test::TownScene town = test::townScene(50.0);
  sim::PinholeCamera cam{sim::CameraParams{}};
  struct Config {
    const char* name;
    bool world;
    sim::Lighting light;
    bool ids;
  };
  sim::Lighting noshadow = test::dayLight();
  noshadow.shadows = false;
  const std::vector<Config> configs = {{"no_world", false, test::dayLight(), false},
                                       {"world_no_shadows", true, noshadow, false},
                                       {"world_shadows", true, test::dayLight(), false},
                                       {"night", true, test::nightLight(), false},
                                       {"ids", true, test::dayLight(), true}};
  for (const auto& cfg : configs) {
    if (std::string(only) != "1" && std::string(only) != cfg.name) continue;
    Renderer r(cam.params());
    r.setScene(town.net, sim::MarkingStyle{}, 1);
    if (cfg.world) r.setWorld(town.scenery, town.signs);
    std::vector<sim::VehicleState> vehicles =
        cfg.world ? town.vehicles : std::vector<sim::VehicleState>{};
    cv::Mat out;
    std::vector<double> ms, cpu;
    const auto cpuMs = [] {
      timespec ts{};
      clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
      return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
    };
    for (int i = -5; i < frames; ++i) {  // 5 warm-up frames
      const double t = std::max(i, 0);
      cam.setVehiclePose(test::straightRoadPose(50.0 + 0.5 * t));
      for (size_t k = 0; k < vehicles.size(); ++k)
        vehicles[k].front_m.x() =
            town.vehicles[k].front_m.x() + (vehicles[k].heading_rad == 0 ? 0.6 : -0.6) * t;
      const double c0 = cpuMs();
      const auto t0 = std::chrono::steady_clock::now();
      if (cfg.ids)
        r.renderIds(cam, vehicles, out);
      else
        r.render(cam, cfg.light, vehicles, out);
      const auto t1 = std::chrono::steady_clock::now();
      const double c1 = cpuMs();
      if (i >= 0) {
        ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
        cpu.push_back(c1 - c0);
      }
    }
    std::sort(ms.begin(), ms.end());
    std::sort(cpu.begin(), cpu.end());
    const double median = ms[ms.size() / 2];
    std::printf("render timing %-18s median %6.2f ms  p10 %6.2f  p90 %6.2f  cpu median %6.2f ms\n",
                cfg.name, median, ms[ms.size() / 10], ms[ms.size() * 9 / 10], cpu[cpu.size() / 2]);
    RecordProperty(std::string("median_ms_") + cfg.name, std::to_string(median));
  }
}

}  // namespace
}  // namespace ades::renderer
