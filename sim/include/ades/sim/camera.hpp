#pragma once
/// The one pinhole camera model. The renderer draws through it and ground truth projects
/// through it, so both agree to the pixel.
///
/// Pixel convention: the centre of pixel (col, row) is at (u, v) = (col, row), v down.
/// Camera axes follow OpenCV: x right, y down, z forward.
#include <optional>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "ades/pipeline/frame.hpp"
#include "ades/sim/vehicle_pose.hpp"

namespace ades::sim {

/// Mounting and optics. The defaults put the horizon near row 167, so the road fills about the
/// bottom 116 rows of the 512x288 frame, as in the thesis (Section 3.2.1).
struct CameraParams {
  int width = pipeline::kFrameWidth;    ///< px
  int height = pipeline::kFrameHeight;  ///< px
  double hfov_deg = 60.0;               ///< deg, horizontal field of view
  double mount_height_m = 1.25;         ///< m, above the road (front console)
  double pitch_deg = 3.0;               ///< deg, nose up positive
  double forward_offset_m = -1.5;       ///< m, along the heading from the front bumper
  double lateral_offset_m = 0.0;        ///< m, left positive
  double k1 = 0.0;  ///< radial lens distortion, OpenCV model x_d = x (1 + k1 r^2 + k2 r^4)
  double k2 = 0.0;  ///< radial lens distortion, r^4 term
};

class PinholeCamera {
 public:
  explicit PinholeCamera(const CameraParams& p = {});

  /// Places the camera on a vehicle at the given pose.
  void setVehiclePose(const VehiclePose& pose);
  /// Places the camera directly: position in world, heading (rad, CCW from +x), pitch (rad,
  /// nose up) of the optical axis.
  void setPose(const Eigen::Vector3d& position, double heading_rad, double pitch_rad);

  const CameraParams& params() const { return params_; }
  int width() const { return params_.width; }
  int height() const { return params_.height; }
  double fx() const { return fx_; }
  double fy() const { return fy_; }
  double cx() const { return cx_; }
  double cy() const { return cy_; }
  const Eigen::Vector3d& position() const { return position_; }

  /// World point to camera coordinates.
  Eigen::Vector3d toCamera(const Eigen::Vector3d& world) const;
  bool hasDistortion() const { return params_.k1 != 0.0 || params_.k2 != 0.0; }
  /// Ideal (pinhole) pixel to the pixel the distorted lens shows it at.
  Eigen::Vector2d distort(const Eigen::Vector2d& ideal_uv) const;
  /// Inverse of distort() (fixed-point iteration).
  Eigen::Vector2d undistort(const Eigen::Vector2d& distorted_uv) const;

  /// Camera coordinates to pixel, lens distortion included; nullopt when z <= near_m or the
  /// point lies past the radius where the distortion polynomial folds back.
  std::optional<Eigen::Vector2d> projectCamera(const Eigen::Vector3d& cam,
                                               double near_m = 0.05) const;
  /// World point to pixel; nullopt when behind the camera (z <= near_m).
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& world, double near_m = 0.05) const;
  /// Unit ray through a (distorted) pixel, in world coordinates.
  Eigen::Vector3d pixelRay(const Eigen::Vector2d& uv) const;
  /// Where the ray through a pixel meets the plane z = ground_z; nullopt above the horizon.
  std::optional<Eigen::Vector3d> pixelToGround(const Eigen::Vector2d& uv,
                                               double ground_z = 0.0) const;
  /// Row of the horizon of a level road (the vanishing line of z = const planes).
  double horizonRow() const;

  /// OpenGL matrices (column-major, right-handed, camera looking down -z) that rasterise
  /// exactly the pixels project() predicts without distortion (the output stage applies it).
  Eigen::Matrix4f glProjection(double near_m, double far_m) const;
  Eigen::Matrix4f glView() const;

 private:
  CameraParams params_;
  double fx_, fy_, cx_, cy_;
  Eigen::Vector3d position_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d world_to_cam_ = Eigen::Matrix3d::Identity();
};

}  // namespace ades::sim
