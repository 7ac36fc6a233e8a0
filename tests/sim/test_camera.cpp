#include <gtest/gtest.h>

#include <cmath>

#include "ades/sim/camera.hpp"

namespace ades::sim {
namespace {

TEST(Camera, IntrinsicsFromFov) {
  PinholeCamera cam;
  EXPECT_EQ(cam.width(), 512);
  EXPECT_EQ(cam.height(), 288);
  EXPECT_NEAR(cam.fx(), 256.0 / std::tan(M_PI / 6), 1e-9);
  EXPECT_DOUBLE_EQ(cam.cx(), 255.5);
  EXPECT_DOUBLE_EQ(cam.cy(), 143.5);
}

TEST(Camera, DefaultsPutTheRoadInTheBottom116Rows) {
  PinholeCamera cam;
  VehiclePose pose;
  cam.setVehiclePose(pose);
  const double horizon = cam.horizonRow();
  EXPECT_NEAR(horizon, 143.5 + cam.fy() * std::tan(3.0 * M_PI / 180), 1e-6);
  // The road reaches from just below the horizon to the bottom row: about 116-121 rows.
  EXPECT_GT(horizon, 288 - 116 - 8);
  EXPECT_LT(horizon, 288 - 116);
}

TEST(Camera, ProjectionRoundTrip) {
  PinholeCamera cam;
  VehiclePose pose;
  pose.x_m = 12;
  pose.y_m = -7;
  pose.heading_rad = 0.7;
  cam.setVehiclePose(pose);
  for (double u : {0.0, 100.0, 255.5, 400.0, 511.0})
    for (double v : {180.0, 220.0, 287.0}) {
      const auto g = cam.pixelToGround({u, v});
      ASSERT_TRUE(g.has_value());
      EXPECT_NEAR(g->z(), 0.0, 1e-9);
      const auto uv = cam.project(*g);
      ASSERT_TRUE(uv.has_value());
      EXPECT_NEAR(uv->x(), u, 1e-6);
      EXPECT_NEAR(uv->y(), v, 1e-6);
    }
  EXPECT_FALSE(cam.pixelToGround({255.5, 100.0}).has_value());  // above the horizon
}

TEST(Camera, PointAheadProjectsBelowCentreAndBehindIsRejected) {
  CameraParams p;
  p.pitch_deg = 0;
  p.forward_offset_m = 0;
  PinholeCamera cam(p);
  VehiclePose pose;  // at the origin heading east
  cam.setVehiclePose(pose);
  // 10 m ahead, 2 m to the right, on the road.
  const auto uv = cam.project({10.0, -2.0, 0.0});
  ASSERT_TRUE(uv.has_value());
  EXPECT_NEAR(uv->x(), 255.5 + cam.fx() * 2.0 / 10.0, 1e-9);
  EXPECT_NEAR(uv->y(), 143.5 + cam.fy() * 1.25 / 10.0, 1e-9);
  EXPECT_FALSE(cam.project({-5.0, 0.0, 0.0}).has_value());
}

TEST(Camera, MountingOffsets) {
  CameraParams p;
  p.forward_offset_m = -1.5;
  p.lateral_offset_m = 0.3;
  p.mount_height_m = 1.4;
  PinholeCamera cam(p);
  VehiclePose pose;
  pose.x_m = 10;
  pose.y_m = 5;
  pose.heading_rad = M_PI / 2;  // north
  cam.setVehiclePose(pose);
  EXPECT_NEAR(cam.position().x(), 10 - 0.3, 1e-12);  // left of north is west
  EXPECT_NEAR(cam.position().y(), 5 - 1.5, 1e-12);
  EXPECT_NEAR(cam.position().z(), 1.4, 1e-12);
}

// The GL matrices must put a world point on the pixel project() predicts.
TEST(Camera, GlMatricesAgreeWithProject) {
  PinholeCamera cam;
  VehiclePose pose;
  pose.x_m = 3;
  pose.y_m = 4;
  pose.heading_rad = -0.4;
  cam.setVehiclePose(pose);
  const Eigen::Matrix4d pv = (cam.glProjection(0.3, 500.0) * cam.glView()).cast<double>();
  for (const Eigen::Vector3d& w :
       {Eigen::Vector3d(40, -10, 0), Eigen::Vector3d(15, 0, 2), Eigen::Vector3d(80, 5, -1)}) {
    const auto uv = cam.project(w);
    ASSERT_TRUE(uv.has_value());
    const Eigen::Vector4d clip = pv * w.homogeneous();
    const double xn = clip.x() / clip.w(), yn = clip.y() / clip.w(), zn = clip.z() / clip.w();
    const double x_win = (xn + 1) / 2 * cam.width(), y_win = (yn + 1) / 2 * cam.height();
    EXPECT_NEAR(x_win - 0.5, uv->x(), 1e-3);
    EXPECT_NEAR(cam.height() - y_win - 0.5, uv->y(), 1e-3);
    EXPECT_GT(zn, -1.0);
    EXPECT_LT(zn, 1.0);
  }
}

TEST(Camera, RejectsBadParams) {
  CameraParams p;
  p.hfov_deg = 0;
  EXPECT_THROW(PinholeCamera{p}, std::invalid_argument);
  p = {};
  p.width = 0;
  EXPECT_THROW(PinholeCamera{p}, std::invalid_argument);
}

}  // namespace
}  // namespace ades::sim

namespace ades::sim {
namespace {

TEST(Camera, DistortionRoundTripAndRadialDirection) {
  CameraParams p;
  p.k1 = -0.2;
  p.k2 = 0.05;
  PinholeCamera cam(p);
  for (const Eigen::Vector2d& uv :
       {Eigen::Vector2d(10, 10), Eigen::Vector2d(500, 280), Eigen::Vector2d(255.5, 143.5)}) {
    const Eigen::Vector2d d = cam.distort(uv);
    EXPECT_NEAR((cam.undistort(d) - uv).norm(), 0.0, 1e-6);
    // Barrel distortion (k1 < 0) pulls points toward the centre.
    EXPECT_LE((d - Eigen::Vector2d(cam.cx(), cam.cy())).norm(),
              (uv - Eigen::Vector2d(cam.cx(), cam.cy())).norm() + 1e-9);
  }
  VehiclePose pose;
  cam.setVehiclePose(pose);
  const auto g = cam.pixelToGround({40.0, 250.0});
  ASSERT_TRUE(g.has_value());
  const auto back = cam.project(*g);
  ASSERT_TRUE(back.has_value());
  EXPECT_NEAR(back->x(), 40.0, 1e-6);
  EXPECT_NEAR(back->y(), 250.0, 1e-6);
}

// Barrel distortion folds back past 1 + 3 k1 r^2 = 0: a point 72 deg off the axis (x = 3) would
// land inside the frame, at x (1 + k1 x^2) = 0.3, so it is not projected; points in view are.
TEST(Camera, PointsPastTheDistortionFoldAreNotProjected) {
  CameraParams p;
  p.k1 = -0.1;  // fold at r^2 = 1 / 0.3, r = 1.83 (61 deg)
  const PinholeCamera cam(p);
  EXPECT_FALSE(cam.projectCamera(Eigen::Vector3d(3.0, 0, 1)).has_value());
  const auto in_view = cam.projectCamera(Eigen::Vector3d(std::tan(25 * M_PI / 180), 0, 1));
  ASSERT_TRUE(in_view.has_value());
  EXPECT_GT(in_view->x(), cam.width() / 2.0);
  EXPECT_LT(in_view->x(), cam.width());
  // What the bare polynomial would make of the far point: inside the frame, hence the check.
  const double x = 3.0;
  const Eigen::Vector2d folded = cam.distort({cam.fx() * x + cam.cx(), cam.cy()});
  EXPECT_GT(folded.x(), 0.0);
  EXPECT_LT(folded.x(), cam.width());
}

}  // namespace
}  // namespace ades::sim
