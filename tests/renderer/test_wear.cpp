// Sign and marking wear, drawn on small scenes with known answers: the worn pictures
// (wearSign), worn signs rendered (rim value and hue, fade toward pink, bend shading,
// retroreflection, backlighting), and worn markings (missing paint, double centre lines, fade,
// patches, road albedo, wear).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <set>
#include <vector>

#include <opencv2/core.hpp>

#include "ades/renderer/renderer.hpp"
#include "ades/renderer/scene_mesh.hpp"
#include "ades/renderer/sign_textures.hpp"
#include "ades/sim/sign_catalog.hpp"
#include "test_scenes.hpp"

namespace ades::renderer {
namespace {

/// HSV of an 8-bit BGR pixel: hue in degrees [0, 360), saturation and value 0..1.
std::array<double, 3> hsv(const cv::Vec3b& p) {
  const double b = p[0] / 255.0, g = p[1] / 255.0, r = p[2] / 255.0;
  const double mx = std::max({r, g, b}), mn = std::min({r, g, b}), d = mx - mn;
  double h = 0;
  if (d > 0) {
    if (mx == r) {
      h = 60 * std::fmod((g - b) / d + 6, 6);
    } else if (mx == g) {
      h = 60 * ((b - r) / d + 2);
    } else {
      h = 60 * ((r - g) / d + 4);
    }
  }
  return {h, mx > 0 ? d / mx : 0, mx};
}

double grey3(const cv::Mat& bgr, int row, int col) {
  const cv::Vec3b p = bgr.at<cv::Vec3b>(row, col);
  return (p[0] + p[1] + p[2]) / 3.0;
}

/// Hue as a signed angle about red: (-180, 180], negative toward magenta, positive toward orange.
double hueAboutRed(double h) {
  return h > 180 ? h - 360 : h;
}

/// A red-rimmed circle (white ground) of the catalog.
const sim::SignClass& redRimCircle() {
  for (const auto& c : sim::signCatalog())
    if (c.red_rim && c.shape == sim::SignShape::kCircle) return c;
  throw std::runtime_error("no red-rimmed circle");
}

/// Pixels of a BGRA picture that are fully opaque and clearly the red paint / the white ground.
struct PaintMasks {
  std::vector<cv::Point> red, white;
};
PaintMasks paintMasks(const cv::Mat& bgra) {
  PaintMasks m;
  for (int y = 0; y < bgra.rows; ++y)
    for (int x = 0; x < bgra.cols; ++x) {
      const cv::Vec4b p = bgra.at<cv::Vec4b>(y, x);
      if (p[3] < 255) continue;
      if (p[2] > 180 && p[1] < 40 && p[0] < 70) m.red.emplace_back(x, y);
      if (p[0] > 245 && p[1] > 245 && p[2] > 245) m.white.emplace_back(x, y);
    }
  return m;
}

/// Mean HSV over pixels (hue as hueAboutRed).
std::array<double, 3> meanHsv(const cv::Mat& img, const std::vector<cv::Point>& pts) {
  std::array<double, 3> s{0, 0, 0};
  for (const auto& q : pts) {
    const cv::Vec3b p =
        img.type() == CV_8UC4
            ? cv::Vec3b(img.at<cv::Vec4b>(q)[0], img.at<cv::Vec4b>(q)[1], img.at<cv::Vec4b>(q)[2])
            : img.at<cv::Vec3b>(q);
    const auto h = hsv(p);
    s[0] += hueAboutRed(h[0]);
    s[1] += h[1];
    s[2] += h[2];
  }
  for (double& v : s) v /= static_cast<double>(std::max<size_t>(pts.size(), 1));
  return s;
}

// ---------------------------------------------------------------------------------------------
// The worn pictures

TEST(WearSign, NoWearIsTheCatalogPicture) {
  const cv::Mat pic = drawSign(redRimCircle(), 128);
  sim::SignWear w;
  w.seed = 99;  // a seed alone changes nothing
  const cv::Mat out = wearSign(pic, w);
  ASSERT_EQ(out.size(), pic.size());
  EXPECT_EQ(cv::norm(out, pic, cv::NORM_INF), 0.0);
}

// rim_dark mixes the red toward sRGB (90, 32, 26): value 0.78 -> 0.35 at 1, halfway at 0.5; the
// white ground and the alpha do not change.
TEST(WearSign, RimDarkLowersTheRedsValueByTheMix) {
  const cv::Mat pic = drawSign(redRimCircle(), 256);
  const PaintMasks m = paintMasks(pic);
  ASSERT_GT(m.red.size(), 3000u);
  ASSERT_GT(m.white.size(), 3000u);
  const double v0 = meanHsv(pic, m.red)[2];
  EXPECT_NEAR(v0, 200.0 / 255.0, 0.02);
  for (const double k : {0.5, 1.0}) {
    sim::SignWear w;
    w.rim_dark = k;
    const cv::Mat out = wearSign(pic, w);
    const auto red = meanHsv(out, m.red);
    EXPECT_NEAR(red[2], (1 - k) * v0 + k * 90.0 / 255.0, 0.02) << "rim_dark " << k;
    EXPECT_NEAR(red[0], k == 1.0 ? 5.0 : 0.0, 6.0) << "still a red hue";
    // The ground changes only where it has a trace of red (anti-aliased next to the rim).
    EXPECT_NEAR(meanHsv(out, m.white)[2], meanHsv(pic, m.white)[2], 0.002);
    std::vector<cv::Mat> a, b;
    cv::split(pic, a);
    cv::split(out, b);
    EXPECT_EQ(cv::norm(a[3], b[3], cv::NORM_INF), 0.0);
  }
}

// hue_shift_deg rotates the red's hue: +30 toward orange, -30 toward magenta; value stays.
TEST(WearSign, HueShiftRotatesTheRedTowardOrangeOrPink) {
  const cv::Mat pic = drawSign(redRimCircle(), 256);
  const PaintMasks m = paintMasks(pic);
  const auto base = meanHsv(pic, m.red);
  EXPECT_NEAR(base[0], -9.7, 1.5);  // the standard red RGB(200, 16, 46)
  for (const double shift : {30.0, -30.0}) {
    sim::SignWear w;
    w.hue_shift_deg = shift;
    const auto red = meanHsv(wearSign(pic, w), m.red);
    EXPECT_NEAR(red[0] - base[0], shift, 2.0) << "shift " << shift;
    EXPECT_NEAR(red[2], base[2], 0.02);
  }
}

// Grime darkens and desaturates in blotches; the pattern follows the seed.
TEST(WearSign, GrimeDarkensInSeededBlotches) {
  const cv::Mat pic = drawSign(redRimCircle(), 256);
  const PaintMasks m = paintMasks(pic);
  sim::SignWear w;
  w.grime = 1.0;
  w.seed = 7;
  const cv::Mat a = wearSign(pic, w);
  const auto white = meanHsv(a, m.white), red = meanHsv(a, m.red);
  EXPECT_LT(white[2], 0.85);
  EXPECT_GT(white[2], 0.55);
  EXPECT_LT(red[1], meanHsv(pic, m.red)[1] - 0.1);  // less saturated
  // Blotchy: the white ground's value spreads.
  double lo = 1, hi = 0;
  for (const auto& q : m.white) {
    const double v =
        hsv(cv::Vec3b(a.at<cv::Vec4b>(q)[0], a.at<cv::Vec4b>(q)[1], a.at<cv::Vec4b>(q)[2]))[2];
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  EXPECT_GT(hi - lo, 0.15);
  EXPECT_EQ(cv::norm(a, wearSign(pic, w), cv::NORM_INF), 0.0);  // deterministic
  w.seed = 8;
  EXPECT_GT(cv::norm(a, wearSign(pic, w), cv::NORM_L1), 0.0);
}

// Stickers: light patches on the face; their count grows the changed area.
TEST(WearSign, StickersCoverSmallPartsOfTheFace) {
  const cv::Mat pic = drawSign(redRimCircle(), 256);
  std::vector<int> changed;
  for (const int n : {0, 1, 4}) {
    sim::SignWear w;
    w.stickers = n;
    w.seed = 3;
    const cv::Mat out = wearSign(pic, w);
    cv::Mat d;
    cv::absdiff(out, pic, d);
    int c = 0;
    for (int y = 0; y < d.rows; ++y)
      for (int x = 0; x < d.cols; ++x) {
        const cv::Vec4b p = d.at<cv::Vec4b>(y, x);
        c += std::max({p[0], p[1], p[2]}) > 20;
      }
    changed.push_back(c);
  }
  EXPECT_EQ(changed[0], 0);
  EXPECT_GT(changed[1], 150);             // at least 6 % x 4 % of 256^2
  EXPECT_LT(changed[1], 256 * 256 / 20);  // at most 16 % x 12 %
  EXPECT_GT(changed[2], changed[1]);
}

// ---------------------------------------------------------------------------------------------
// Worn signs rendered

/// One red-rimmed circle 0.9 m wide, 8 m ahead on the right, lit from behind the camera.
struct OneSign {
  sim::RoadNetwork net = test::straightRoad();
  sim::PinholeCamera cam{sim::CameraParams{}};
  sim::SignInstance sign;
  sim::Lighting light;
  OneSign() {
    cam.setVehiclePose(test::straightRoadPose(50.0));
    sign = test::roadSign(1, redRimCircle().key, cam.position().x() + 8.0, -3.0, 1.6, 0.9);
    light.sun_azimuth_deg = 270.0;  // west: behind the camera, which looks east (+x)
    light.sun_elevation_deg = 20.0;
    light.shadows = false;
  }
  void render(const std::vector<sim::SignInstance>& signs, cv::Mat& bgr, cv::Mat& ids) const {
    Renderer r(cam.params());
    r.setScene(net, sim::MarkingStyle{}, 1);
    r.setWorld(sim::Scenery{}, signs);
    r.renderWithIds(cam, light, {}, bgr, ids);
  }
};

/// Face pixels of an id whose colour in bgr is clearly the red paint / white ground.
PaintMasks renderedPaint(const cv::Mat& bgr, const cv::Mat& ids, int id) {
  PaintMasks m;
  for (int y = 1; y + 1 < ids.rows; ++y)
    for (int x = 1; x + 1 < ids.cols; ++x) {
      bool inside = true;  // away from the face's outline
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) inside = inside && ids.at<int>(y + dy, x + dx) == id;
      if (!inside) continue;
      const cv::Vec3b p = bgr.at<cv::Vec3b>(y, x);
      if (p[2] > p[1] + 80 && p[2] > p[0] + 60) m.red.emplace_back(x, y);
      if (std::min({p[0], p[1], p[2]}) > 180) m.white.emplace_back(x, y);
    }
  return m;
}

// Measured rim HSV of the rendered sign (value 0.78 -> 0.59 -> 0.39 as rim_dark 0 -> 0.5 -> 1):
// the rim's value drops by about the picture's mix; the white ground stays.
TEST(WornSignRendered, RimDarkLowersTheRimsValue) {
  const OneSign sc;
  cv::Mat bgr0, ids;
  sc.render({sc.sign}, bgr0, ids);
  const PaintMasks m = renderedPaint(bgr0, ids, kIdSignBase + 1);
  ASSERT_GT(m.red.size(), 150u);
  ASSERT_GT(m.white.size(), 150u);
  const auto rim0 = meanHsv(bgr0, m.red);
  std::vector<double> values = {rim0[2]};
  for (const double k : {0.5, 1.0}) {
    sim::SignInstance s = sc.sign;
    s.wear.rim_dark = k;
    cv::Mat bgr, ids_k;
    sc.render({s}, bgr, ids_k);
    EXPECT_EQ(cv::norm(ids, ids_k, cv::NORM_INF), 0.0);  // ground truth does not move
    const auto rim = meanHsv(bgr, m.red);
    values.push_back(rim[2]);
    EXPECT_NEAR(meanHsv(bgr, m.white)[2], meanHsv(bgr0, m.white)[2], 0.01);
    RecordProperty("rim_value_" + std::to_string(static_cast<int>(k * 10)), rim[2]);
  }
  EXPECT_LT(values[1], values[0] - 0.12) << values[0] << " " << values[1];
  EXPECT_LT(values[2], values[1] - 0.12) << values[1] << " " << values[2];
  EXPECT_LT(values[2], 0.45);
  std::printf("rim value at rim_dark 0 / 0.5 / 1: %.3f / %.3f / %.3f\n", values[0], values[1],
              values[2]);
}

TEST(WornSignRendered, HueShiftPlus30MovesTheRimTowardOrange) {
  const OneSign sc;
  cv::Mat bgr0, ids;
  sc.render({sc.sign}, bgr0, ids);
  const PaintMasks m = renderedPaint(bgr0, ids, kIdSignBase + 1);
  ASSERT_GT(m.red.size(), 150u);
  const double h0 = meanHsv(bgr0, m.red)[0];
  double h[2];
  for (const int k : {0, 1}) {
    sim::SignInstance s = sc.sign;
    s.wear.hue_shift_deg = k == 0 ? 30.0 : -30.0;
    cv::Mat bgr, ids_k;
    sc.render({s}, bgr, ids_k);
    h[k] = meanHsv(bgr, m.red)[0];
  }
  EXPECT_GT(h[0], h0 + 15.0) << h0 << " -> " << h[0];  // toward orange (yellow side)
  EXPECT_GT(h[0], 5.0);
  EXPECT_LT(h[1], h0 - 15.0) << h0 << " -> " << h[1];  // toward magenta
  std::printf("rim hue at hue_shift 0 / +30 / -30: %.1f / %.1f / %.1f deg\n", h0, h[0], h[1]);
}

// A faded red lightens through pink: its value does not drop, it is much less saturated, and
// its green channel rises.
TEST(WornSignRendered, FadedRedLightensTowardPink) {
  const OneSign sc;
  cv::Mat bgr0, ids;
  sc.render({sc.sign}, bgr0, ids);
  const PaintMasks m = renderedPaint(bgr0, ids, kIdSignBase + 1);
  ASSERT_GT(m.red.size(), 150u);
  sim::SignInstance s = sc.sign;
  s.fade = 0.5;
  cv::Mat bgr, ids_f;
  sc.render({s}, bgr, ids_f);
  const auto a = meanHsv(bgr0, m.red), b = meanHsv(bgr, m.red);
  EXPECT_GE(b[2], a[2] - 0.01) << "value " << a[2] << " -> " << b[2];
  EXPECT_LT(b[1], a[1] - 0.25) << "saturation " << a[1] << " -> " << b[1];
  EXPECT_LT(std::abs(b[0]), 15.0) << "still a red hue (pink), " << b[0];
  double g0 = 0, g1 = 0;
  for (const auto& q : m.red) {
    g0 += bgr0.at<cv::Vec3b>(q)[1];
    g1 += bgr.at<cv::Vec3b>(q)[1];
  }
  EXPECT_GT(g1 / m.red.size(), g0 / m.red.size() + 60);
}

// A worn sign gets its own picture layer; an unworn one of the same class beside it renders
// exactly as it does alone.
TEST(WornSignRendered, WornLayersLeaveUnwornSignsUntouched) {
  const OneSign sc;
  sim::SignInstance worn = sc.sign;
  worn.instance_id = 2;
  worn.face_centre_m.x() += 20.0;
  worn.wear.rim_dark = 1.0;
  worn.wear.grime = 0.5;
  worn.wear.stickers = 2;
  cv::Mat alone, both, ids_a, ids_b;
  sc.render({sc.sign}, alone, ids_a);
  sc.render({worn, sc.sign}, both, ids_b);
  double diff = 0;
  int n = 0;
  for (int y = 0; y < ids_a.rows; ++y)
    for (int x = 0; x < ids_a.cols; ++x)
      if (ids_a.at<int>(y, x) == kIdSignBase + 1) {
        ++n;
        diff += cv::norm(alone.at<cv::Vec3b>(y, x), both.at<cv::Vec3b>(y, x), cv::NORM_L1);
      }
  ASSERT_GT(n, 1000);
  EXPECT_EQ(diff, 0.0);
}

/// Mean grey of an id's pixels in columns left / right of col_split.
std::array<double, 2> halves(const cv::Mat& bgr, const cv::Mat& ids, int id) {
  int c0 = ids.cols, c1 = -1;
  for (int y = 0; y < ids.rows; ++y)
    for (int x = 0; x < ids.cols; ++x)
      if (ids.at<int>(y, x) == id) c0 = std::min(c0, x), c1 = std::max(c1, x);
  const int mid = (c0 + c1) / 2;
  std::array<double, 2> sum{0, 0}, n{0, 0};
  for (int y = 0; y < ids.rows; ++y)
    for (int x = c0 + 2; x <= c1 - 2; ++x) {
      if (ids.at<int>(y, x) != id || std::abs(x - mid) < 3) continue;
      const cv::Vec3b p = bgr.at<cv::Vec3b>(y, x);
      const size_t k = x < mid ? 0 : 1;
      sum[k] += (p[0] + p[1] + p[2]) / 3.0;
      ++n[k];
    }
  return {sum[0] / n[0], sum[1] / n[1]};
}

// A bent face is two planes: lit from one side, its halves shade differently (a flat face's
// do not), and its outline narrows (the halves turn away).
TEST(WornSignRendered, BentFaceShadesItsHalvesDifferently) {
  OneSign sc;
  sc.sign.class_id =
      sim::findSignClass("parking") ? sim::findSignClass("parking")->id : sc.sign.class_id;
  sc.light.sun_azimuth_deg = 200.0;  // low from the south-south-west: across the face
  sc.light.sun_elevation_deg = 10.0;
  cv::Mat flat, ids_flat;
  sc.render({sc.sign}, flat, ids_flat);
  sim::SignInstance bent = sc.sign;
  bent.bend_rad = 30.0 * M_PI / 180.0;
  cv::Mat img, ids;
  sc.render({bent}, img, ids);
  // Relative to the flat face (the picture itself is not symmetric), one half brightens and
  // the other darkens.
  const auto f = halves(flat, ids_flat, kIdSignBase + 1);
  const auto b = halves(img, ids, kIdSignBase + 1);
  const double left = b[0] / f[0], right = b[1] / f[1];
  EXPECT_GT(std::abs(left - right), 0.1) << "left x" << left << " right x" << right;
  EXPECT_TRUE((left - 1) * (right - 1) < 0) << "left x" << left << " right x" << right;
  const auto count = [](const cv::Mat& m) {
    int n = 0;
    for (int y = 0; y < m.rows; ++y)
      for (int x = 0; x < m.cols; ++x) n += m.at<int>(y, x) == kIdSignBase + 1;
    return n;
  };
  EXPECT_LT(count(ids), 0.99 * count(ids_flat));
}

// Per-sign retro scales the beams' return: at night a retro 2 face is brighter than a retro 1
// face, and retro 0 darker.
TEST(WornSignRendered, RetroScalesTheRetroreflection) {
  OneSign sc;
  sc.light = sim::lightingPreset("night");
  sc.light.retroreflection = 1.0;
  sc.sign.face_centre_m = Eigen::Vector3d(sc.cam.position().x() + 15.0, -3.0, 1.4);
  std::array<double, 3> mean{};
  cv::Mat ids0;
  for (const int k : {0, 1, 2}) {
    sim::SignInstance s = sc.sign;
    s.retro = k;
    cv::Mat bgr, ids;
    sc.render({s}, bgr, ids);
    if (k == 0) ids0 = ids.clone();
    double sum = 0;
    int n = 0;
    for (int y = 0; y < ids0.rows; ++y)
      for (int x = 0; x < ids0.cols; ++x)
        if (ids0.at<int>(y, x) == kIdSignBase + 1) {
          const cv::Vec3b p = bgr.at<cv::Vec3b>(y, x);
          sum += (p[0] + p[1] + p[2]) / 3.0;
          ++n;
        }
    ASSERT_GT(n, 100);
    mean[static_cast<size_t>(k)] = sum / n;
  }
  EXPECT_GT(mean[1], mean[0] + 10.0) << mean[0] << " " << mean[1];
  EXPECT_GT(mean[2], mean[1] + 10.0) << mean[1] << " " << mean[2];
}

// Backlit: with the sun low ahead of the camera (behind the sign) the face is lit by the sky
// alone, darker than the sky around it and far darker than the same face lit from the front.
TEST(WornSignRendered, BacklitFaceIsDarkAgainstTheSky) {
  OneSign sc;
  sc.sign.face_centre_m.z() = 3.2;  // against the sky
  sc.light.sun_elevation_deg = 8.0;
  sc.light.sun_intensity = 1.0;
  double face[2] = {0, 0};
  double sky = 0;
  for (const int back : {0, 1}) {
    sc.light.sun_azimuth_deg = back ? 90.0 : 270.0;  // east: ahead; west: behind the camera
    cv::Mat bgr, ids;
    sc.render({sc.sign}, bgr, ids);
    int n = 0;
    for (int y = 0; y < ids.rows; ++y)
      for (int x = 0; x < ids.cols; ++x)
        if (ids.at<int>(y, x) == kIdSignBase + 1) {
          const cv::Vec3b p = bgr.at<cv::Vec3b>(y, x);
          face[back] += std::max({p[0], p[1], p[2]});
          ++n;
        }
    ASSERT_GT(n, 100);
    face[back] /= n;
    if (back) {
      // Sky: the rows above the face, same columns.
      int r0 = ids.rows, c0 = ids.cols, c1 = -1;
      for (int y = 0; y < ids.rows; ++y)
        for (int x = 0; x < ids.cols; ++x)
          if (ids.at<int>(y, x) == kIdSignBase + 1)
            r0 = std::min(r0, y), c0 = std::min(c0, x), c1 = std::max(c1, x);
      ASSERT_GT(r0, 12);
      int k = 0;
      for (int y = r0 - 12; y < r0 - 4; ++y)
        for (int x = c0; x <= c1; ++x, ++k) sky += grey3(bgr, y, x);
      sky /= k;
    }
  }
  EXPECT_LT(face[1], 0.75 * face[0]) << "backlit " << face[1] << " front-lit " << face[0];
  EXPECT_LT(face[1], sky - 25.0) << "backlit face " << face[1] << " sky " << sky;
}

// ---------------------------------------------------------------------------------------------
// Worn markings

/// Marking vertices of a mesh (in its markings range), as world points with their albedo.
std::vector<std::pair<Eigen::Vector3d, sim::Rgb>> paintVertices(const SceneMesh& m) {
  std::vector<std::pair<Eigen::Vector3d, sim::Rgb>> out;
  for (std::uint32_t k = 0; k < m.markings.count; ++k) {
    const MeshVertex& v = m.vertices[m.indices[m.markings.first + k]];
    out.emplace_back(m.origin + Eigen::Vector3d(v.position[0], v.position[1], v.position[2]),
                     v.albedo);
  }
  return out;
}

TEST(WornMarkings, MissingOneLeavesNoPaintAndAHalfLeavesAboutHalf) {
  const sim::RoadNetwork net = test::straightRoad(2000.0);
  sim::MarkingStyle style = sim::markingPreset("dashed_centre");
  const SceneMesh full = buildSceneMesh(net, style, {}, 100.0, 5);
  style.missing = 1.0;
  EXPECT_EQ(buildSceneMesh(net, style, {}, 100.0, 5).markings.count, 0u);
  // Half: the painted length of every line is about half (dashes and 3-10 m solid pieces).
  style.missing = 0.5;
  const SceneMesh half = buildSceneMesh(net, style, {}, 100.0, 5);
  const auto length = [](const SceneMesh& m) {
    double area = 0;  // of the stripes, m^2
    for (std::uint32_t k = 0; k + 2 < m.markings.count; k += 3) {
      const auto p = [&](std::uint32_t i) {
        const auto& q = m.vertices[m.indices[m.markings.first + k + i]].position;
        return Eigen::Vector3d(q[0], q[1], q[2]);
      };
      area += 0.5 * (p(1) - p(0)).cross(p(2) - p(0)).norm();
    }
    return area;
  };
  EXPECT_NEAR(length(half) / length(full), 0.5, 0.06);
  // Seeded: the same seed, the same pieces; another seed, others.
  EXPECT_EQ(buildSceneMesh(net, style, {}, 100.0, 5).markings.count, half.markings.count);
  EXPECT_NE(length(buildSceneMesh(net, style, {}, 100.0, 6)), length(half));
}

TEST(WornMarkings, DoubleCentreIsTwoStripesAtTheGap) {
  const sim::RoadNetwork net = test::straightRoad(200.0);
  sim::MarkingStyle style;
  style.centre_colour = {0.8f, 0.6f, 0.1f};
  style.double_centre = true;
  style.double_gap_m = 0.2;
  std::set<long> ys;  // centre-colour vertices' y, in mm
  for (const auto& [p, a] : paintVertices(buildSceneMesh(net, style, {}, 10.0)))
    if (a == style.centre_colour) ys.insert(std::lround(p.y() * 1000));
  // Stripes 0.15 m wide with a 0.2 m gap: edges at +-0.1 and +-0.25 m.
  EXPECT_EQ(ys, (std::set<long>{-250, -100, 100, 250}));
}

TEST(WornMarkings, FadeColourAndRoadAlbedoSetTheAlbedos) {
  const sim::RoadNetwork net = test::straightRoad(200.0);
  sim::MarkingStyle style;
  style.colour = {0.9f, 0.9f, 0.5f};
  style.road_albedo = sim::Rgb{0.3f, 0.3f, 0.3f};
  style.fade = 0.5;
  const SceneMesh m = buildSceneMesh(net, style, {}, 10.0);
  const sim::Rgb faded = {0.6f, 0.6f, 0.4f};
  int edge = 0;
  for (const auto& [p, a] : paintVertices(m)) {
    if (std::abs(p.y()) < 1.0) continue;  // the centre line
    ++edge;
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(a[static_cast<size_t>(c)], faded[static_cast<size_t>(c)], 1e-6);
  }
  EXPECT_GT(edge, 0);
  const MeshVertex& asphalt = m.vertices[m.indices[m.asphalt.first]];
  EXPECT_EQ(asphalt.albedo, (sim::Rgb{0.3f, 0.3f, 0.3f}));
}

TEST(WornMarkings, PatchesFollowTheirDensity) {
  const sim::RoadNetwork net = test::straightRoad(2000.0);  // 4 km of lane
  sim::MarkingStyle style;
  EXPECT_EQ(buildSceneMesh(net, style, {}, 10.0, 3).patches.count, 0u);
  style.patches_per_km = 20;
  const SceneMesh m = buildSceneMesh(net, style, {}, 10.0, 3);
  const double n = m.patches.count / 6.0;  // two triangles each
  EXPECT_NEAR(n, 80.0, 3.0);
  int darker = 0;
  for (std::uint32_t k = 0; k < m.patches.count; k += 6) {
    const float a = m.vertices[m.indices[m.patches.first + k]].albedo[0];
    EXPECT_TRUE(a < 0.085f * 0.86f || a > 0.085f * 1.29f) << a;
    darker += a < 0.085f;
  }
  EXPECT_GT(darker, 20);
  EXPECT_LT(darker, 60);
}

/// Brightness above the asphalt (each row's median) in the rows 40-80 px above the frame
/// bottom: a measure of the painted area seen.
double paintSeen(const sim::MarkingStyle& style, std::uint32_t seed = 2) {
  const sim::RoadNetwork net = test::straightRoad(400.0);
  sim::PinholeCamera cam{sim::CameraParams{}};
  cam.setVehiclePose(test::straightRoadPose(50.0));
  Renderer r(cam.params());
  r.setScene(net, style, seed);
  r.setWorld(sim::Scenery{}, {});
  sim::Lighting l;
  l.shadows = false;
  cv::Mat bgr;
  r.render(cam, l, bgr);
  double sum = 0;
  for (int y = bgr.rows - 80; y < bgr.rows - 40; ++y) {
    std::vector<double> row;
    for (int x = 0; x < bgr.cols; ++x) row.push_back(grey3(bgr, y, x));
    std::vector<double> sorted = row;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const double road = sorted[sorted.size() / 2];  // the asphalt
    for (const double g : row) sum += std::max(0.0, g - road - 25.0);
  }
  return sum;
}

TEST(WornMarkingsRendered, WearErodesAndMissingRemovesThePaint) {
  sim::MarkingStyle style;
  const double fresh = paintSeen(style);
  ASSERT_GT(fresh, 10000.0);
  style.wear = 0.8;
  const double worn = paintSeen(style);
  EXPECT_LT(worn, 0.75 * fresh) << fresh << " -> " << worn;
  EXPECT_GT(worn, 0.05 * fresh);
  style.wear = 0.0;
  style.missing = 1.0;
  EXPECT_LT(paintSeen(style), 0.01 * fresh);
}

// A light concrete road leaves the white paint little contrast.
TEST(WornMarkingsRendered, LightRoadAlbedoLowersTheContrast) {
  const sim::RoadNetwork net = test::straightRoad(400.0);
  sim::PinholeCamera cam{sim::CameraParams{}};
  cam.setVehiclePose(test::straightRoadPose(50.0));
  double contrast[2];
  for (const int k : {0, 1}) {
    sim::MarkingStyle style;
    if (k) style.road_albedo = sim::Rgb{0.45f, 0.45f, 0.43f};
    Renderer r(cam.params());
    r.setScene(net, style, 1);
    r.setWorld(sim::Scenery{}, {});
    sim::Lighting l;
    l.shadows = false;
    cv::Mat bgr;
    r.render(cam, l, bgr);
    // Row 250: the brightest pixel (paint) against the median (asphalt).
    std::vector<double> row;
    for (int x = 0; x < bgr.cols; ++x) row.push_back(grey3(bgr, 250, x));
    std::sort(row.begin(), row.end());
    contrast[k] = row.back() / row[row.size() / 2];
  }
  EXPECT_GT(contrast[0], 2.5);
  EXPECT_LT(contrast[1], 1.5);
}

// A shoulder strip is paved like the road: grey asphalt where the verge's grass was; the ID
// buffer keeps it road (0).
TEST(Shoulders, ArePavedAsRoad) {
  const sim::RoadNetwork net = test::straightRoad(400.0);
  sim::PinholeCamera cam{sim::CameraParams{}};
  cam.setVehiclePose(test::straightRoadPose(50.0));
  sim::RoadsideStrip shoulder;
  shoulder.height_m = 0.0;
  for (double x = 0; x <= 400; x += 5) {
    shoulder.left_m.emplace_back(x, -3.5, 0.0);
    shoulder.right_m.emplace_back(x, -5.5, 0.0);
  }
  const auto uv = cam.project(Eigen::Vector3d(cam.position().x() + 12.0, -4.8, 0.0));
  ASSERT_TRUE(uv.has_value());
  const int col = static_cast<int>(uv->x()), row = static_cast<int>(uv->y());
  cv::Vec3b px[2];
  for (const int k : {0, 1}) {
    sim::Scenery scenery;
    if (k) scenery.shoulders = {shoulder};
    Renderer r(cam.params());
    r.setScene(net, sim::MarkingStyle{}, 1);
    r.setWorld(scenery, {});
    sim::Lighting l;
    l.shadows = false;
    cv::Mat bgr, ids;
    r.renderWithIds(cam, l, {}, bgr, ids);
    px[k] = bgr.at<cv::Vec3b>(row, col);
    EXPECT_EQ(ids.at<int>(row, col), 0);
  }
  // Grass has little blue; asphalt is neutral grey.
  EXPECT_GT(px[0][1], px[0][0] + 20) << "grass without a shoulder: " << px[0];
  EXPECT_LT(std::abs(px[1][1] - px[1][0]), 8) << "grey asphalt with it: " << px[1];
  EXPECT_LT(std::abs(px[1][2] - px[1][0]), 8) << "grey asphalt with it: " << px[1];
}

}  // namespace
}  // namespace ades::renderer
