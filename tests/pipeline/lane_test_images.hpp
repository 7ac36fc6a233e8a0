#pragma once
// Drawn road images with known lane lines, and the matching check, shared by the lane
// detector and lane peer tests.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "ades/pipeline/frame.hpp"
#include "ades/pipeline/polar_line.hpp"

namespace ades::pipeline::lane_test {

constexpr int kW = kFrameWidth, kH = kFrameHeight;
constexpr int kRoiTop = kFrameHeight - kLaneRoiRows;  // 172
constexpr double kTolThetaDeg = 2.0, kTolRPx = 5.0;
inline const cv::Scalar kWhite(255, 255, 255), kYellow(40, 200, 230);  // BGR

/// Grey asphalt, optionally with seeded uniform noise of the given amplitude.
inline cv::Mat asphalt(int noise_amp = 0, int seed = 1) {
  cv::Mat img(kH, kW, CV_8UC3, cv::Scalar(90, 90, 90));
  if (noise_amp > 0) {
    cv::Mat n(img.size(), CV_16SC3), wide;
    cv::RNG rng(seed);
    rng.fill(n, cv::RNG::UNIFORM, -noise_amp, noise_amp + 1);
    img.convertTo(wide, CV_16SC3);
    wide += n;
    wide.convertTo(img, CV_8UC3);
  }
  return img;
}

/// Marking whose centre line runs from `top` to `bottom`, horizontal width growing linearly
/// from w_top to w_bottom (a painted line seen in perspective). Returns the centre line in the
/// thesis frame.
inline PolarLine drawMarking(cv::Mat& img, cv::Point2d top, cv::Point2d bottom, double w_top,
                             double w_bottom, const cv::Scalar& colour = kWhite) {
  constexpr int kShift = 4;  // sub-pixel polygon corners
  auto fx = [](double x, double y) {
    return cv::Point(static_cast<int>(std::lround(x * (1 << kShift))),
                     static_cast<int>(std::lround(y * (1 << kShift))));
  };
  const std::vector<cv::Point> poly = {fx(top.x - w_top / 2, top.y), fx(top.x + w_top / 2, top.y),
                                       fx(bottom.x + w_bottom / 2, bottom.y),
                                       fx(bottom.x - w_bottom / 2, bottom.y)};
  cv::fillConvexPoly(img, poly, colour, cv::LINE_8, kShift);
  return lineThroughPixels(top, bottom, thesisReference(img.cols, img.rows));
}

/// Every truth line has its own detected lane within the tolerances.
inline void expectMatches(const std::vector<PolarLine>& truth,
                          const std::vector<PolarLine>& lanes) {
  std::vector<bool> used(lanes.size(), false);
  for (const PolarLine& t : truth) {
    int best = -1;
    double best_cost = 1e9;
    for (size_t i = 0; i < lanes.size(); ++i) {
      const PolarDelta d = polarDelta(t, lanes[i]);
      const double cost = d.dtheta_deg / kTolThetaDeg + d.dr_px / kTolRPx;
      if (!used[i] && cost < best_cost) {
        best_cost = cost;
        best = static_cast<int>(i);
      }
    }
    ASSERT_GE(best, 0) << "no lane left for truth r=" << t.r << " theta=" << t.theta_deg;
    const PolarDelta d = polarDelta(t, lanes[best]);
    EXPECT_LE(d.dtheta_deg, kTolThetaDeg) << "truth r=" << t.r << " theta=" << t.theta_deg;
    EXPECT_LE(d.dr_px, kTolRPx) << "truth r=" << t.r << " theta=" << t.theta_deg;
    used[best] = true;
  }
}

}  // namespace ades::pipeline::lane_test
