#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "ades/ground_truth/sign_ground_truth.hpp"

namespace ades::ground_truth {
namespace {

// Level camera at the origin looking along +x (no mounting offsets), 1.25 m high.
sim::PinholeCamera levelCamera() {
  sim::CameraParams p;
  p.pitch_deg = 0;
  p.forward_offset_m = 0;
  sim::PinholeCamera cam(p);
  cam.setVehiclePose(sim::VehiclePose{});
  return cam;
}

sim::SignInstance signAt(double x, double y, double z, int class_key_id, double size = 0.7) {
  sim::SignInstance s;
  s.instance_id = 7;
  s.class_id = class_key_id;
  s.face_centre_m = {x, y, z};
  s.facing_rad = M_PI;  // looks back at the camera
  s.face_size_m = size;
  return s;
}

int classOf(sim::SignShape shape) {
  for (const auto& c : sim::signCatalog())
    if (c.shape == shape) return c.id;
  return -1;
}

TEST(SignGroundTruth, RectangleFaceProjectsToTheHandComputedBox) {
  const auto cam = levelCamera();
  const int rect = classOf(sim::SignShape::kRectangle);
  ASSERT_GT(rect, 0);
  // 20 m ahead, 3 m right, face centre 2.25 m up (1 m above the camera).
  const auto gt = computeSignGroundTruth({signAt(20, -3, 2.25, rect, 0.8)}, cam, cv::Mat());
  ASSERT_EQ(gt.size(), 1u);
  const double f = cam.fx();
  // Right edge of the face is at y = -3.4 (right of the camera), left edge at -2.6.
  EXPECT_NEAR(gt[0].bbox.x, cam.cx() + f * 2.6 / 20, 1e-6);
  EXPECT_NEAR(gt[0].bbox.width, f * 0.8 / 20, 1e-6);
  EXPECT_NEAR(gt[0].bbox.y, cam.cy() - f * 1.4 / 20, 1e-6);
  EXPECT_NEAR(gt[0].bbox.height, f * 0.8 / 20, 1e-6);
  EXPECT_NEAR(gt[0].centre.x, cam.cx() + f * 3.0 / 20, 1e-6);
  EXPECT_NEAR(gt[0].diameter_px, f * 0.8 / 20, 1e-6);
  EXPECT_NEAR(gt[0].distance_m, std::sqrt(400 + 9 + 1), 1e-9);
  EXPECT_NEAR(gt[0].visible_fraction, 1.0, 1e-9);
  EXPECT_TRUE(gt[0].counted);  // 17.7 px across
  EXPECT_EQ(gt[0].shape, sim::SignShape::kRectangle);
}

TEST(SignGroundTruth, SmallOrBackwardOrBehindSignsAreHandled) {
  const auto cam = levelCamera();
  const int circle = classOf(sim::SignShape::kCircle);
  // 60 m away a 0.7 m disc is 5.2 px: in view but not counted.
  auto far = computeSignGroundTruth({signAt(60, -3, 2.25, circle)}, cam, cv::Mat());
  ASSERT_EQ(far.size(), 1u);
  EXPECT_FALSE(far[0].counted);
  EXPECT_NEAR(far[0].diameter_px, cam.fx() * 0.7 / 60, 0.05);
  // Facing away from the camera.
  auto back = signAt(20, -3, 2.25, circle);
  back.facing_rad = 0.0;
  EXPECT_TRUE(computeSignGroundTruth({back}, cam, cv::Mat()).empty());
  // Behind the camera.
  auto behind = signAt(-10, 0, 2.25, circle);
  behind.facing_rad = 0.0;
  EXPECT_TRUE(computeSignGroundTruth({behind}, cam, cv::Mat()).empty());
}

TEST(SignGroundTruth, ClippingAtTheFrameEdgeLowersTheVisibleFraction) {
  const auto cam = levelCamera();
  const int rect = classOf(sim::SignShape::kRectangle);
  // Place the face centre exactly on the right frame edge: half of it is outside.
  const double x = 10.0;
  const double y = -(cam.width() - 0.5 - cam.cx()) / cam.fx() * x;
  const auto gt = computeSignGroundTruth({signAt(x, y, 1.25, rect, 0.8)}, cam, cv::Mat());
  ASSERT_EQ(gt.size(), 1u);
  EXPECT_NEAR(gt[0].visible_fraction, 0.5, 1e-6);
  EXPECT_FALSE(gt[0].counted);
  EXPECT_NEAR(gt[0].bbox.x + gt[0].bbox.width, cam.width() - 0.5, 1e-6);
  EXPECT_GT(gt[0].bbox_unclipped.width, gt[0].bbox.width);
}

TEST(SignGroundTruth, IdBufferGivesOcclusion) {
  const auto cam = levelCamera();
  const int rect = classOf(sim::SignShape::kRectangle);
  const auto s = signAt(10, -2, 1.5, rect, 0.9);
  const auto poly = projectSignFace(s, cam);
  ASSERT_EQ(poly.size(), 4u);
  cv::Mat ids(cam.height(), cam.width(), CV_32SC1, cv::Scalar(0));
  std::vector<cv::Point> pts;
  // fillPoly samples pixel centres; shift by half a pixel to cover the same area.
  for (const auto& q : poly) pts.emplace_back(cvRound(q.x + 0.5), cvRound(q.y + 0.5));
  cv::fillPoly(ids, std::vector<std::vector<cv::Point>>{pts}, cv::Scalar(sim::kIdSignBase + 7));
  const auto full = computeSignGroundTruth({s}, cam, ids);
  ASSERT_EQ(full.size(), 1u);
  EXPECT_NEAR(full[0].visible_fraction, 1.0, 0.08);
  // A vehicle hides the left 40% of the face.
  const cv::Rect2d b = full[0].bbox;
  const int cut = cvRound(b.x + 0.4 * b.width);
  ids(cv::Rect(0, 0, cut, ids.rows)).setTo(sim::kIdVehicleBase);
  const auto hidden = computeSignGroundTruth({s}, cam, ids);
  ASSERT_EQ(hidden.size(), 1u);
  EXPECT_NEAR(hidden[0].visible_fraction, 0.6, 0.08);
  EXPECT_FALSE(hidden[0].counted);
}

TEST(SignGroundTruth, OutlinesHaveTheirShapes) {
  using sim::SignShape;
  auto area = [](SignShape s) {
    const auto o = sim::signOutline(s);
    double a = 0;
    for (size_t i = 0; i < o.size(); ++i) {
      const auto& p = o[i];
      const auto& q = o[(i + 1) % o.size()];
      a += p[0] * q[1] - q[0] * p[1];
    }
    return a / 2;  // positive: counter-clockwise
  };
  EXPECT_NEAR(area(SignShape::kCircle), M_PI / 4, 0.01);
  EXPECT_NEAR(area(SignShape::kTriangle), std::sqrt(3.0) / 4, 1e-9);
  EXPECT_NEAR(area(SignShape::kInvertedTriangle), std::sqrt(3.0) / 4, 1e-9);
  EXPECT_NEAR(area(SignShape::kOctagon), 2 * (std::sqrt(2.0) - 1), 1e-9);  // 1 across flats
  EXPECT_NEAR(area(SignShape::kRectangle), 1.0, 1e-9);
}

}  // namespace
}  // namespace ades::ground_truth
