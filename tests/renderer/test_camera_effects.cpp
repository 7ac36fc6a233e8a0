// The camera output stage on small synthetic images: each effect against its model
// (camera_effects.hpp), determinism from the seed, and the auto-exposure loop.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "ades/renderer/camera_effects.hpp"
#include "ades/renderer/renderer.hpp"
#include "ades/sim/environment.hpp"
#include "test_scenes.hpp"

namespace ades::renderer {
namespace {

constexpr int kW = 512;
constexpr int kH = 288;

sim::PinholeCamera camera(double k1 = 0.0, double k2 = 0.0) {
  sim::CameraParams p;
  p.k1 = k1;
  p.k2 = k2;
  return sim::PinholeCamera(p);
}

cv::Mat flat(int level) {
  return cv::Mat(kH, kW, CV_8UC3, cv::Scalar::all(level));
}

/// Gradients, shapes and fine stripes: something with edges and texture for JPEG and seeds.
cv::Mat textured() {
  cv::Mat img(kH, kW, CV_8UC3);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x)
      img.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<uchar>(x / 2), static_cast<uchar>(y),
                                          static_cast<uchar>((x + y) % 256));
  cv::rectangle(img, {40, 40}, {200, 120}, {255, 255, 255}, cv::FILLED);
  cv::circle(img, {350, 180}, 60, {20, 40, 220}, cv::FILLED);
  for (int x = 220; x < 300; x += 3) cv::line(img, {x, 150}, {x, 280}, {0, 0, 0}, 1);
  cv::putText(img, "ADES 2024", {60, 250}, cv::FONT_HERSHEY_SIMPLEX, 1.2, {240, 240, 0}, 2);
  return img;
}

/// A Gaussian spot of peak 255 centred at (u, v) (pixel-centre convention), added to img.
void drawSpot(cv::Mat& img, double u, double v, double sigma = 1.2) {
  const int r = static_cast<int>(std::ceil(4 * sigma));
  for (int y = static_cast<int>(v) - r; y <= static_cast<int>(v) + r + 1; ++y)
    for (int x = static_cast<int>(u) - r; x <= static_cast<int>(u) + r + 1; ++x) {
      if (x < 0 || y < 0 || x >= img.cols || y >= img.rows) continue;
      const double d2 = (x - u) * (x - u) + (y - v) * (y - v);
      const double val = 255.0 * std::exp(-d2 / (2 * sigma * sigma));
      cv::Vec3b& p = img.at<cv::Vec3b>(y, x);
      for (int c = 0; c < 3; ++c) p[c] = cv::saturate_cast<uchar>(p[c] + val);
    }
}

/// Intensity moments (of channel 1) inside a window: centroid and covariance.
struct Moments {
  double mass = 0, u = 0, v = 0, uu = 0, uv = 0, vv = 0;
  /// Variance along the unit direction (du, dv).
  double varAlong(double du, double dv) const {
    return du * du * uu + 2 * du * dv * uv + dv * dv * vv;
  }
};

Moments moments(const cv::Mat& img, cv::Rect win = {0, 0, kW, kH}) {
  win &= cv::Rect(0, 0, img.cols, img.rows);
  Moments m;
  for (int y = win.y; y < win.y + win.height; ++y)
    for (int x = win.x; x < win.x + win.width; ++x) {
      const double w = img.at<cv::Vec3b>(y, x)[1];
      m.mass += w;
      m.u += w * x;
      m.v += w * y;
    }
  m.u /= m.mass;
  m.v /= m.mass;
  for (int y = win.y; y < win.y + win.height; ++y)
    for (int x = win.x; x < win.x + win.width; ++x) {
      const double w = img.at<cv::Vec3b>(y, x)[1];
      m.uu += w * (x - m.u) * (x - m.u);
      m.uv += w * (x - m.u) * (y - m.v);
      m.vv += w * (y - m.v) * (y - m.v);
    }
  m.uu /= m.mass;
  m.uv /= m.mass;
  m.vv /= m.mass;
  return m;
}

double variance(const cv::Mat& img) {
  cv::Scalar mean, std;
  cv::meanStdDev(img.reshape(1), mean, std);
  return std[0] * std[0];
}

double meanAbsDiff(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat d;
  cv::absdiff(a, b, d);
  return cv::mean(d.reshape(1))[0];
}

bool same(const cv::Mat& a, const cv::Mat& b) {
  return cv::norm(a, b, cv::NORM_INF) == 0;
}

double srgbEncode(double c) {
  c = std::clamp(c, 0.0, 1.0);
  return c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1 / 2.4) - 0.055;
}
double srgbDecode(double c) {
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

TEST(CameraEffects, DefaultsAreInactiveAndLeaveTheFrameAlone) {
  CameraEffects fx(sim::SensorParams{}, camera(), 1);
  EXPECT_FALSE(fx.active());
  const cv::Mat in = textured();
  cv::Mat out = in.clone();
  fx.apply(out, {12.0, 1 / 29.97});
  EXPECT_TRUE(same(in, out));
  EXPECT_EQ(fx.exposure(), 1.0);

  // Each effect alone makes the stage active.
  auto activeWith = [](auto set, double k1 = 0.0) {
    sim::SensorParams p;
    set(p);
    return CameraEffects(p, camera(k1), 1).active();
  };
  EXPECT_TRUE(activeWith([](sim::SensorParams& p) { p.noise_sigma = 1; }));
  EXPECT_TRUE(activeWith([](sim::SensorParams& p) { p.shot_noise = 0.5; }));
  EXPECT_TRUE(activeWith([](sim::SensorParams& p) { p.exposure_time_s = 0.01; }));
  EXPECT_TRUE(activeWith([](sim::SensorParams& p) { p.vignetting = 0.2; }));
  EXPECT_TRUE(activeWith([](sim::SensorParams& p) { p.auto_exposure = true; }));
  EXPECT_TRUE(activeWith([](sim::SensorParams& p) { p.jpeg_quality = 80; }));
  EXPECT_TRUE(activeWith([](sim::SensorParams&) {}, -0.1));
  EXPECT_FALSE(activeWith([](sim::SensorParams& p) { p.gain = 4; }));  // gain alone: no noise
}

TEST(CameraEffects, RejectsBadInput) {
  CameraEffects fx(sim::SensorParams{}, camera(), 1);
  cv::Mat small(100, 100, CV_8UC3, cv::Scalar::all(0));
  EXPECT_THROW(fx.apply(small, {}), std::invalid_argument);
  cv::Mat grey(kH, kW, CV_8UC1, cv::Scalar::all(0));
  EXPECT_THROW(fx.apply(grey, {}), std::invalid_argument);
  auto make = [](auto set) {
    sim::SensorParams p;
    set(p);
    CameraEffects(p, camera(), 1);
  };
  EXPECT_THROW(make([](sim::SensorParams& p) { p.noise_sigma = -1; }), std::invalid_argument);
  EXPECT_THROW(make([](sim::SensorParams& p) { p.vignetting = 1.5; }), std::invalid_argument);
  EXPECT_THROW(make([](sim::SensorParams& p) { p.jpeg_quality = 101; }), std::invalid_argument);
  EXPECT_THROW(make([](sim::SensorParams& p) { p.exposure_time_s = -0.01; }),
               std::invalid_argument);
  EXPECT_THROW(make([](sim::SensorParams& p) {
                 p.auto_exposure = true;
                 p.auto_exposure_tau_s = 0;
               }),
               std::invalid_argument);
}

TEST(CameraEffects, NoiseVarianceMatchesTheModel) {
  struct Case {
    double sigma, gain, shot;
  };
  for (const Case c : {Case{5, 1, 0}, Case{4, 2, 0}, Case{0, 1, 0.8}, Case{3, 1.5, 0.5}}) {
    SCOPED_TRACE(testing::Message()
                 << "sigma " << c.sigma << " gain " << c.gain << " shot " << c.shot);
    sim::SensorParams p;
    p.noise_sigma = c.sigma;
    p.gain = c.gain;
    p.shot_noise = c.shot;
    CameraEffects fx(p, camera(), 3);
    cv::Mat img = flat(100);
    fx.apply(img, {});
    const double model = c.gain * c.gain * c.sigma * c.sigma + c.gain * c.shot * 100;
    EXPECT_NEAR(variance(img) / model, 1.0, 0.1);
    EXPECT_NEAR(cv::mean(img.reshape(1))[0], 100.0, 0.2);  // zero-mean noise
    // Independent per channel: B and G of one pixel are uncorrelated.
    std::vector<cv::Mat> ch;
    cv::split(img, ch);
    cv::Mat b, g;
    ch[0].convertTo(b, CV_64F, 1, -100);
    ch[1].convertTo(g, CV_64F, 1, -100);
    EXPECT_LT(std::abs(b.dot(g) / b.total()) / model, 0.02);
  }
}

TEST(CameraEffects, ShotNoiseGrowsWithSignal) {
  sim::SensorParams p;
  p.shot_noise = 1.0;  // variance = level
  CameraEffects fx(p, camera(), 5);
  double last = 0;
  for (int level : {16, 64, 200}) {
    cv::Mat img = flat(level);
    fx.apply(img, {});
    const double var = variance(img);
    EXPECT_NEAR(var / level, 1.0, 0.1) << "level " << level;
    EXPECT_GT(var, 2 * last);
    last = var;
  }
}

TEST(CameraEffects, SameSeedSameFramesOtherSeedDifferent) {
  sim::SensorParams p;
  p.noise_sigma = 3;
  p.shot_noise = 0.2;
  p.jpeg_quality = 85;
  CameraEffects a(p, camera(), 42), b(p, camera(), 42), c(p, camera(), 43);
  const cv::Mat in = textured();
  std::vector<cv::Mat> fa, fb, fc;
  for (int i = 0; i < 3; ++i) {
    cv::Mat x = in.clone(), y = in.clone(), z = in.clone();
    a.apply(x, {});
    b.apply(y, {});
    c.apply(z, {});
    fa.push_back(x);
    fb.push_back(y);
    fc.push_back(z);
  }
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(same(fa[i], fb[i])) << "frame " << i;
    EXPECT_GT(meanAbsDiff(fa[i], fc[i]), 1.0) << "frame " << i;
    EXPECT_GT(meanAbsDiff(fa[i], in), 1.0) << "frame " << i;
  }
  EXPECT_GT(meanAbsDiff(fa[0], fa[1]), 1.0);  // fresh noise every frame
}

TEST(CameraEffects, VignettingDarkensCornersByTheFractionAndLeavesTheCentre) {
  sim::SensorParams p;
  p.vignetting = 0.3;
  const sim::PinholeCamera cam = camera();
  CameraEffects fx(p, cam, 1);
  cv::Mat img = flat(200);
  fx.apply(img, {});
  for (cv::Point corner :
       {cv::Point(0, 0), cv::Point(kW - 1, 0), cv::Point(0, kH - 1), cv::Point(kW - 1, kH - 1)})
    EXPECT_NEAR(img.at<cv::Vec3b>(corner)[1], 140, 1) << corner;  // 200 (1 - 0.3)
  EXPECT_NEAR(img.at<cv::Vec3b>(kH / 2, kW / 2)[0], 200, 1);
  // Half-way to the corner: 200 (1 - 0.3 / 4) = 185.
  const int hx = static_cast<int>(std::lround(cam.cx() / 2)),
            hy = static_cast<int>(std::lround(cam.cy() / 2));
  EXPECT_NEAR(img.at<cv::Vec3b>(hy, hx)[2], 185, 1);
  // Falls monotonically from the centre to the edge along the middle row.
  for (int x = kW / 2 + 1; x < kW; ++x)
    EXPECT_LE(img.at<cv::Vec3b>(kH / 2, x)[1], img.at<cv::Vec3b>(kH / 2, x - 1)[1]);
  EXPECT_LT(img.at<cv::Vec3b>(kH / 2, kW - 1)[1], 190);
}

TEST(CameraEffects, MotionBlurSmearsRadiallyFromTheFocusOfExpansion) {
  sim::SensorParams p;
  p.exposure_time_s = 0.03;
  const sim::PinholeCamera cam = camera();
  CameraEffects fx(p, cam, 1);
  // Forward motion expands from the heading's vanishing point: on the horizon, above-centre.
  const Eigen::Vector2d foe = fx.focusOfExpansion();
  EXPECT_DOUBLE_EQ(foe.x(), cam.cx());
  EXPECT_NEAR(foe.y(), cam.horizonRow(), 1e-6);
  const double speed = 30;  // m/s: 0.9 m during the exposure, s = 0.06
  const double s = speed * p.exposure_time_s / CameraEffects::kTypicalDepthM;

  for (const Eigen::Vector2d& dot : {Eigen::Vector2d(386, 250), Eigen::Vector2d(120, 60)}) {
    SCOPED_TRACE(testing::Message() << "dot at " << dot.transpose());
    cv::Mat in = flat(0);
    drawSpot(in, dot.x(), dot.y(), 1.0);
    const Eigen::Vector2d ray = dot - foe;
    const double r = ray.norm(), du = ray.x() / r, dv = ray.y() / r;  // radial unit vector
    const Moments before = moments(in);
    cv::Mat out = in.clone();
    fx.apply(out, {speed, 1 / 29.97});
    const Moments after = moments(out);
    // Smear length s r along the ray, uniform over the exposure: variance (s r)^2 / 12 added.
    const double len = s * r;
    ASSERT_GT(len, 8.0);
    const double added = after.varAlong(du, dv) - before.varAlong(du, dv);
    EXPECT_NEAR(added, len * len / 12, 0.15 * len * len / 12);
    EXPECT_LT(after.varAlong(-dv, du) - before.varAlong(-dv, du), 0.3);  // not across the ray
    // Mid-exposure pose: the smear is centred where the dot was; brightness is preserved.
    EXPECT_NEAR(after.u, before.u, 0.3);
    EXPECT_NEAR(after.v, before.v, 0.3);
    EXPECT_NEAR(after.mass / before.mass, 1.0, 0.03);
  }

  // A dot at the focus of expansion does not move.
  cv::Mat centre = flat(0);
  drawSpot(centre, foe.x(), foe.y(), 1.0);
  const Moments c0 = moments(centre);
  fx.apply(centre, {speed, 1 / 29.97});
  const Moments c1 = moments(centre);
  EXPECT_LT(c1.uu + c1.vv - c0.uu - c0.vv, 0.1);
  EXPECT_NEAR(c1.u, c0.u, 0.05);
  EXPECT_NEAR(c1.v, c0.v, 0.05);

  // Standing still, or a zero exposure time: no blur at all.
  const cv::Mat in = textured();
  cv::Mat still = in.clone();
  fx.apply(still, {0.0, 1 / 29.97});
  EXPECT_TRUE(same(still, in));
  CameraEffects no_time(sim::SensorParams{}, cam, 1);
  cv::Mat fast = in.clone();
  no_time.apply(fast, {speed, 1 / 29.97});
  EXPECT_TRUE(same(fast, in));
  // Reversing blurs like driving forward (the exposure is symmetric about the frame's time).
  cv::Mat fwd = in.clone(), back = in.clone();
  fx.apply(fwd, {speed, 1 / 29.97});
  fx.apply(back, {-speed, 1 / 29.97});
  EXPECT_TRUE(same(fwd, back));
  EXPECT_GT(meanAbsDiff(fwd, in), 1.0);
}

TEST(CameraEffects, LensDistortionPutsPointsWhereTheCameraModelSays) {
  const sim::PinholeCamera cam = camera(-0.25, 0.05);  // barrel
  CameraEffects fx(sim::SensorParams{}, cam, 1);
  ASSERT_TRUE(fx.active());
  const std::vector<Eigen::Vector2d> ideal = {{40, 30},  {470, 255}, {256, 25},
                                              {90, 200}, {420, 60},  {cam.cx(), cam.cy()}};
  cv::Mat img = flat(0);
  for (const auto& q : ideal) drawSpot(img, q.x(), q.y());
  fx.apply(img, {});
  double max_shift = 0;
  for (const auto& q : ideal) {
    const Eigen::Vector2d d = cam.distort(q);
    max_shift = std::max(max_shift, (d - q).norm());
    const Moments m =
        moments(img, cv::Rect(static_cast<int>(d.x()) - 7, static_cast<int>(d.y()) - 7, 15, 15));
    EXPECT_NEAR(m.u, d.x(), 0.5) << "ideal " << q.transpose();
    EXPECT_NEAR(m.v, d.y(), 0.5) << "ideal " << q.transpose();
  }
  EXPECT_GT(max_shift, 15.0);  // the corners really move

  // A straight ideal line bends as distort() says.
  cv::Mat line = flat(0);
  const int row = 30;
  line.row(row).setTo(cv::Scalar::all(255));
  fx.apply(line, {});
  std::vector<double> rows;
  for (double x0 : {60.0, 140.0, 256.0, 372.0, 452.0}) {
    const int col = static_cast<int>(std::lround(cam.distort({x0, row}).x()));
    // Expected row at this column: distort() of the line point whose image is in this column
    // (Newton on x with a numeric derivative).
    double x = x0;
    for (int it = 0; it < 10; ++it) {
      const double a = cam.distort({x, row}).x(), b = cam.distort({x + 0.01, row}).x();
      x += (col - a) * 0.01 / (b - a);
    }
    const Eigen::Vector2d e = cam.distort({x, row});
    ASSERT_NEAR(e.x(), col, 1e-3);
    double mass = 0, sum = 0;
    for (int y = static_cast<int>(e.y()) - 6; y <= static_cast<int>(e.y()) + 6; ++y) {
      const double w = line.at<cv::Vec3b>(y, col)[0];
      mass += w;
      sum += w * y;
    }
    EXPECT_NEAR(sum / mass, e.y(), 0.5) << "column " << col;
    rows.push_back(e.y());
  }
  // Curved (barrel, above the centre): the ends are pulled down toward the centre.
  EXPECT_GT(rows[0] - rows[2], 3.0);
  EXPECT_GT(rows[4] - rows[2], 3.0);
}

TEST(CameraEffects, IdBufferIsWarpedLikeTheFrame) {
  const sim::PinholeCamera cam = camera(-0.25, 0.05);
  CameraEffects fx(sim::SensorParams{}, cam, 1);
  // Ids: a distinct label per 16x16 block of the ideal image.
  cv::Mat ids(kH, kW, CV_32SC1);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) ids.at<int>(y, x) = 1000 + (y / 16) * 100 + x / 16;
  cv::Mat warped = ids.clone();
  fx.warpIds(warped);
  ASSERT_EQ(warped.type(), CV_32SC1);
  int checked = 0;
  for (int y = 0; y < kH; y += 7)
    for (int x = 0; x < kW; x += 7) {
      // Nearest neighbour: each output pixel carries the label at the rounded undistorted
      // position (no blended, invented labels).
      const Eigen::Vector2d src = cam.undistort(Eigen::Vector2d(x, y));
      const int sx = std::clamp(static_cast<int>(std::lround(src.x())), 0, kW - 1);
      const int sy = std::clamp(static_cast<int>(std::lround(src.y())), 0, kH - 1);
      const double fx_ = src.x() - std::floor(src.x()), fy_ = src.y() - std::floor(src.y());
      if (std::abs(fx_ - 0.5) < 0.05 || std::abs(fy_ - 0.5) < 0.05) continue;  // ties
      EXPECT_EQ(warped.at<int>(y, x), ids.at<int>(sy, sx)) << x << "," << y;
      ++checked;
    }
  EXPECT_GT(checked, 2000);
  // The colour frame and the ids agree: a block drawn in both lands on the same pixels.
  cv::Mat bgr = flat(0), block_ids(kH, kW, CV_32SC1, cv::Scalar(0));
  const cv::Rect block(30, 20, 40, 30);
  bgr(block).setTo(cv::Scalar::all(255));
  block_ids(block).setTo(cv::Scalar(7));
  fx.apply(bgr, {});
  fx.warpIds(block_ids);
  int mismatched = 0, inside = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const int v = bgr.at<cv::Vec3b>(y, x)[0];
      if (v < 20 || v > 235) mismatched += (v > 235) != (block_ids.at<int>(y, x) == 7);
      inside += block_ids.at<int>(y, x) == 7;
    }
  EXPECT_GT(inside, 900);
  EXPECT_EQ(mismatched, 0);
  // No distortion: untouched; wrong size: rejected.
  CameraEffects plain(sim::SensorParams{}, camera(), 1);
  cv::Mat same_ids = ids.clone();
  plain.warpIds(same_ids);
  EXPECT_TRUE(same(same_ids, ids));
  cv::Mat small(10, 10, CV_32SC1);
  EXPECT_THROW(fx.warpIds(small), std::invalid_argument);
}

TEST(CameraEffects, JpegQuality) {
  const cv::Mat in = textured();
  cv::Mat in_luma;
  cv::cvtColor(in, in_luma, cv::COLOR_BGR2GRAY);
  struct Error {
    double bgr, luma;  ///< mean absolute difference to the input, 8-bit levels
  };
  auto roundTrip = [&](int q) {
    sim::SensorParams p;
    p.jpeg_quality = q;
    CameraEffects fx(p, camera(), 1);
    cv::Mat img = in.clone();
    const uchar* data = img.data;
    fx.apply(img, {});
    EXPECT_EQ(img.data, data);  // decoded into the caller's buffer
    cv::Mat luma;
    cv::cvtColor(img, luma, cv::COLOR_BGR2GRAY);
    return Error{meanAbsDiff(img, in), meanAbsDiff(luma, in_luma)};
  };
  const Error q20 = roundTrip(20), q100 = roundTrip(100);
  EXPECT_GT(q20.bgr, 3.0);
  EXPECT_GT(q20.luma, 2.0);
  // Quality 100 keeps the luma; colour edges still lose some to 4:2:0 chroma subsampling.
  EXPECT_LT(q100.luma, 0.6);
  EXPECT_GT(q20.luma, 5 * q100.luma);
  EXPECT_LT(q100.bgr, q20.bgr);
}

/// Feeds the same frame n times.
std::vector<double> feedConstant(CameraEffects& fx, const cv::Mat& frame, int n, double dt) {
  std::vector<double> out;
  for (int i = 0; i < n; ++i) {
    cv::Mat f = frame.clone();
    fx.apply(f, {0.0, dt});
    out.push_back(fx.exposure());
  }
  return out;
}

TEST(CameraEffects, AutoExposureOpenLoop) {
  sim::SensorParams p;
  p.auto_exposure = true;
  p.auto_exposure_tau_s = 0.8;
  const double dt = 1 / 29.97;
  const double alpha = 1 - std::exp(-dt / p.auto_exposure_tau_s);
  {
    CameraEffects fx(p, camera(), 1);
    const std::vector<double> e = feedConstant(fx, flat(30), 200, dt);
    const double meter = srgbDecode(30 / 255.0);
    const double step = std::pow(CameraEffects::kTargetLuminance / meter, alpha);
    EXPECT_NEAR(e[0], step, 1e-3);  // one lag step of the way to target / meter
    EXPECT_NEAR(e[1], step * step, 2e-3);
    for (size_t i = 1; i < e.size(); ++i) EXPECT_GE(e[i], e[i - 1]);
    EXPECT_GT(e[1], e[0]);
    EXPECT_DOUBLE_EQ(e.back(), CameraEffects::kMaxExposure);  // clamped
  }
  {
    CameraEffects fx(p, camera(), 1);
    const std::vector<double> e = feedConstant(fx, flat(230), 400, dt);
    EXPECT_LT(e[0], 1.0);
    for (size_t i = 1; i < e.size(); ++i) EXPECT_LE(e[i], e[i - 1]);
    EXPECT_DOUBLE_EQ(e.back(), CameraEffects::kMinExposure);
  }
  {
    CameraEffects fx(p, camera(), 1);  // at the target level nothing moves
    const int target = static_cast<int>(std::lround(255 * srgbEncode(0.18)));
    EXPECT_NEAR(feedConstant(fx, flat(target), 30, dt).back(), 1.0, 0.02);
  }
  {
    p.auto_exposure = false;
    CameraEffects fx(p, camera(), 1);
    for (double e : feedConstant(fx, flat(30), 30, dt)) EXPECT_EQ(e, 1.0);
  }
}

TEST(CameraEffects, AutoExposureMetersTheRoadRegion) {
  sim::SensorParams p;
  p.auto_exposure = true;
  const cv::Rect road(kW / 8, kH / 2, kW - kW / 4, kH / 2);  // lower half, outer eighths off
  // Dark road, saturated sky and sides: exposure rises.
  cv::Mat dark_road = flat(255);
  dark_road(road).setTo(cv::Scalar::all(30));
  CameraEffects a(p, camera(), 1);
  EXPECT_GT(feedConstant(a, dark_road, 5, 1 / 29.97).back(), 1.5);
  // And the reverse: falls.
  cv::Mat bright_road = flat(0);
  bright_road(road).setTo(cv::Scalar::all(230));
  CameraEffects b(p, camera(), 1);
  EXPECT_LT(feedConstant(b, bright_road, 5, 1 / 29.97).back(), 0.8);
  // The meter is the log-average: with a lag step of dt >> tau, one frame sets the exposure to
  // target / meter. White stripes on 1/8 of a mid-grey road lower it by 1.24x (a linear mean
  // would by 1.6x).
  const int grey = static_cast<int>(std::lround(255 * srgbEncode(0.18)));
  cv::Mat marked = flat(grey);
  for (int x = road.x; x < road.x + road.width; x += 16)
    marked(cv::Rect(x, road.y, 2, road.height)).setTo(cv::Scalar::all(255));
  CameraEffects c(p, camera(), 1);
  cv::Mat f = marked.clone();
  c.apply(f, {0.0, 100 * p.auto_exposure_tau_s});
  const double log_average = std::exp(7.0 / 8 * std::log(srgbDecode(grey / 255.0)));
  EXPECT_NEAR(c.exposure(), CameraEffects::kTargetLuminance / log_average, 0.005);
}

/// Closed loop as in the harness: each frame is rendered with the previous exposure(); the
/// "renderer" is linear (below clipping) and sRGB-encodes.
TEST(CameraEffects, AutoExposureFollowsATunnelWithTheTimeConstant) {
  sim::SensorParams p;
  p.auto_exposure = true;
  p.auto_exposure_tau_s = 0.8;
  const int frames_per_tau = 24;
  const double dt = p.auto_exposure_tau_s / frames_per_tau;
  CameraEffects fx(p, camera(), 1);
  auto render = [&](double scene) {  // scene: linear luminance at exposure 1
    const double level = 255 * srgbEncode(scene * fx.exposure());
    cv::Mat img = flat(static_cast<int>(std::lround(level)));
    const double mean = cv::mean(img)[0];
    fx.apply(img, {10.0, dt});
    return mean;
  };
  const double daylight = 0.18, tunnel = 0.18 / 8;
  for (int i = 0; i < 30; ++i) render(daylight);
  EXPECT_NEAR(fx.exposure(), 1.0, 0.02);  // already at the target

  // Tunnel entry: the first frame is dark, then exposure rises monotonically.
  EXPECT_LT(render(tunnel), 50);
  std::vector<double> e = {fx.exposure()};
  for (int i = 1; i < frames_per_tau; ++i) {
    render(tunnel);
    e.push_back(fx.exposure());
    EXPECT_GT(e[i], e[i - 1]);
  }
  // After tau, 1 - 1/e of the way in log space toward the exposure that reaches the target.
  EXPECT_NEAR(std::log(e.back()) / std::log(8.0), 1 - std::exp(-1.0), 0.03);
  for (int i = 0; i < 10 * frames_per_tau; ++i) render(tunnel);
  EXPECT_NEAR(fx.exposure(), 8.0, 8.0 * 0.03);
  EXPECT_NEAR(render(tunnel), 255 * srgbEncode(0.18), 2.0);  // frames recovered

  // Tunnel exit: frames are bright (clipped) first and exposure falls back.
  EXPECT_GT(render(daylight), 250);
  for (int i = 0; i < 10 * frames_per_tau; ++i) render(daylight);
  EXPECT_NEAR(fx.exposure(), 1.0, 0.03);
}

/// The metering on real renders (closed loop, lag step dt >> tau so each frame jumps to target /
/// meter): daylight stays near the renderer's tuned exposure 1, dusk is brightened.
TEST(CameraEffects, AutoExposureOnRenderedRoads) {
  const sim::RoadNetwork net = test::straightRoad();
  sim::PinholeCamera cam{sim::CameraParams{}};
  cam.setVehiclePose(test::straightRoadPose());
  Renderer renderer(cam.params());
  renderer.setScene(net, sim::MarkingStyle{}, 1);
  sim::SensorParams p;
  p.auto_exposure = true;
  auto settle = [&](const std::string& preset) {
    CameraEffects fx(p, cam, 1);
    const sim::Lighting base = sim::lightingPreset(preset);
    cv::Mat bgr;
    std::vector<double> e;
    for (int i = 0; i < 8; ++i) {
      sim::Lighting light = base;
      light.exposure = base.exposure * fx.exposure();
      renderer.render(cam, light, bgr);
      fx.apply(bgr, {0.0, 100 * p.auto_exposure_tau_s});
      e.push_back(fx.exposure());
    }
    EXPECT_NEAR(e[7], e[6], 0.02 * e[7]) << preset << ": settled";
    return e.back();
  };
  const double day = settle("day"), dusk = settle("dusk");
  EXPECT_GT(day, 0.9);
  EXPECT_LT(day, 1.4);
  EXPECT_GT(dusk, 3 * day);
}

TEST(CameraEffects, Timing) {
  const cv::Mat in = textured();
  auto time = [&](const sim::SensorParams& p, double k1) {
    CameraEffects fx(p, camera(k1, 0.0), 9);
    cv::Mat img = in.clone();
    const uchar* data = img.data;
    fx.apply(img, {20.0, 1 / 29.97});  // warm-up (first-frame allocations)
    const int n = 50;
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < n; ++i) {
      in.copyTo(img);
      fx.apply(img, {20.0, 1 / 29.97});
    }
    const auto t1 = std::chrono::steady_clock::now();
    EXPECT_EQ(img.data, data);
    return std::chrono::duration<double, std::milli>(t1 - t0).count() / n;
  };
  sim::SensorParams all;
  all.noise_sigma = 2;
  all.shot_noise = 0.3;
  all.gain = 1.5;
  all.exposure_time_s = 0.01;
  all.vignetting = 0.3;
  all.auto_exposure = true;
  all.jpeg_quality = 90;
  sim::SensorParams noise;
  noise.noise_sigma = 2;
  noise.shot_noise = 0.3;
  const double all_ms = time(all, -0.1), noise_ms = time(noise, 0.0);
  std::printf("apply() 512x288: all effects %.2f ms, noise only %.2f ms\n", all_ms, noise_ms);
  RecordProperty("all_effects_ms", std::to_string(all_ms));
  RecordProperty("noise_only_ms", std::to_string(noise_ms));
}

/// Mean level of a flat grey frame after the effects.
double throughColourMean(const sim::SensorParams& p, int level) {
  CameraEffects fx(p, camera(), 1);
  cv::Mat img = flat(level);
  fx.apply(img, {});
  return cv::mean(img)[0];
}

// ---------------------------------------------------------------------------------------------
// Colour: cast, saturation, black level, gamma (stage 5)

/// One frame of a flat BGR colour through effects with the given sensor parameters.
cv::Vec3b throughColour(const sim::SensorParams& p, const cv::Vec3b& in) {
  CameraEffects fx(p, camera(), 1);
  cv::Mat img(kH, kW, CV_8UC3, cv::Scalar(in[0], in[1], in[2]));
  fx.apply(img, {});
  // Flat in, flat out: every pixel the same.
  cv::Mat first(kH, kW, CV_8UC3,
                cv::Scalar(img.at<cv::Vec3b>(0, 0)[0], img.at<cv::Vec3b>(0, 0)[1],
                           img.at<cv::Vec3b>(0, 0)[2]));
  EXPECT_EQ(cv::norm(img, first, cv::NORM_INF), 0.0);
  return img.at<cv::Vec3b>(kH / 2, kW / 2);
}

TEST(CameraColour, NeutralValuesLeaveTheFrameAndAreInactive) {
  const sim::SensorParams p;
  EXPECT_FALSE(CameraEffects(p, camera(), 1).active());
  const cv::Mat in = textured();
  cv::Mat out = in.clone();
  CameraEffects(p, camera(), 1).apply(out, {});
  EXPECT_EQ(cv::norm(in, out, cv::NORM_INF), 0.0);
  sim::SensorParams g;
  g.gamma = 1.5;
  EXPECT_TRUE(CameraEffects(g, camera(), 1).active());
}

TEST(CameraColour, CastMultipliesEachChannel) {
  sim::SensorParams p;
  p.colour_cast = {1.5, 1.0, 0.5};                          // r, g, b
  const cv::Vec3b out = throughColour(p, {200, 100, 100});  // B, G, R
  EXPECT_EQ(out, cv::Vec3b(100, 100, 150));
  EXPECT_EQ(throughColour(p, {10, 10, 200})[2], 255);  // saturates
}

TEST(CameraColour, SaturationScalesAboutTheLuma) {
  sim::SensorParams p;
  p.saturation = 0.0;
  const cv::Vec3b in(40, 120, 200);  // B, G, R
  const double y = 0.114 * 40 + 0.587 * 120 + 0.299 * 200;
  const cv::Vec3b grey = throughColour(p, in);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(grey[c], y, 0.51);
  p.saturation = 1.5;
  const cv::Vec3b vivid = throughColour(p, in);
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(vivid[c], std::clamp(y + 1.5 * (in[c] - y), 0.0, 255.0), 0.51);
}

TEST(CameraColour, BlackLevelLiftsEveryLevel) {
  sim::SensorParams p;
  p.black_level = 20;
  EXPECT_EQ(throughColour(p, {0, 0, 0}), cv::Vec3b(20, 20, 20));
  EXPECT_EQ(throughColour(p, {100, 7, 250}), cv::Vec3b(120, 27, 255));
}

TEST(CameraColour, GammaFollowsTheFormulaOnEveryLevel) {
  for (const double gamma : {0.5, 2.2}) {
    sim::SensorParams p;
    p.gamma = gamma;
    for (const int v : {0, 1, 30, 64, 128, 200, 255}) {
      const double want = 255.0 * std::pow(v / 255.0, 1.0 / gamma);
      const cv::Vec3b out = throughColour(p, cv::Vec3b(v, v, v));
      EXPECT_NEAR(out[0], want, 0.5) << "gamma " << gamma << " level " << v;
      EXPECT_EQ(out[0], out[2]);
    }
  }
}

// Runs after the noise and before the JPEG: the lifted black is there before compression
// (a JPEG of black plus 30 stays near 30) and the noise is lifted with it.
TEST(CameraColour, RunsAfterTheNoiseAndBeforeTheJpeg) {
  sim::SensorParams p;
  p.black_level = 30;
  p.jpeg_quality = 90;
  EXPECT_NEAR(throughColourMean(p, 0), 30.0, 1.0);
  p.jpeg_quality = 0;
  p.noise_sigma = 4;
  // Black with noise clips at 0 first (mean about sigma / sqrt(2 pi)), then is lifted by 30.
  EXPECT_NEAR(throughColourMean(p, 0), 30.0 + 4.0 / std::sqrt(2 * M_PI), 0.3);
}

}  // namespace
}  // namespace ades::renderer
