#include "ades/sim/camera.hpp"

#include <cmath>
#include <stdexcept>

namespace ades::sim {
namespace {
constexpr double kDegToRad = M_PI / 180.0;
}

PinholeCamera::PinholeCamera(const CameraParams& p) : params_(p) {
  if (p.width <= 0 || p.height <= 0) throw std::invalid_argument("camera: size must be positive");
  if (!(p.hfov_deg > 1.0 && p.hfov_deg < 179.0))
    throw std::invalid_argument("camera: hfov_deg must be in (1, 179)");
  fx_ = (p.width / 2.0) / std::tan(p.hfov_deg * kDegToRad / 2.0);
  fy_ = fx_;  // square pixels
  cx_ = (p.width - 1) / 2.0;
  cy_ = (p.height - 1) / 2.0;
  setPose(Eigen::Vector3d(0, 0, p.mount_height_m), 0.0, p.pitch_deg * kDegToRad);
}

void PinholeCamera::setVehiclePose(const VehiclePose& pose) {
  const double c = std::cos(pose.heading_rad), s = std::sin(pose.heading_rad);
  const Eigen::Vector3d forward(c, s, 0), left(-s, c, 0);
  const Eigen::Vector3d pos = Eigen::Vector3d(pose.x_m, pose.y_m, pose.z_m) +
                              params_.forward_offset_m * forward + params_.lateral_offset_m * left +
                              Eigen::Vector3d(0, 0, params_.mount_height_m);
  setPose(pos, pose.heading_rad, pose.slope_rad + params_.pitch_deg * kDegToRad);
}

void PinholeCamera::setPose(const Eigen::Vector3d& position, double heading_rad, double pitch_rad) {
  position_ = position;
  const double cp = std::cos(pitch_rad), sp = std::sin(pitch_rad);
  const double ch = std::cos(heading_rad), sh = std::sin(heading_rad);
  const Eigen::Vector3d f(ch * cp, sh * cp, sp);  // optical axis
  const Eigen::Vector3d r(sh, -ch, 0);            // image right
  const Eigen::Vector3d d = f.cross(r);           // image down
  world_to_cam_.row(0) = r.transpose();
  world_to_cam_.row(1) = d.transpose();
  world_to_cam_.row(2) = f.transpose();
}

Eigen::Vector3d PinholeCamera::toCamera(const Eigen::Vector3d& world) const {
  return world_to_cam_ * (world - position_);
}

Eigen::Vector2d PinholeCamera::distort(const Eigen::Vector2d& uv) const {
  if (!hasDistortion()) return uv;
  const double x = (uv.x() - cx_) / fx_, y = (uv.y() - cy_) / fy_;
  const double r2 = x * x + y * y;
  const double f = 1.0 + params_.k1 * r2 + params_.k2 * r2 * r2;
  return Eigen::Vector2d(fx_ * x * f + cx_, fy_ * y * f + cy_);
}

Eigen::Vector2d PinholeCamera::undistort(const Eigen::Vector2d& uv) const {
  if (!hasDistortion()) return uv;
  const double xd = (uv.x() - cx_) / fx_, yd = (uv.y() - cy_) / fy_;
  double x = xd, y = yd;
  for (int i = 0; i < 20; ++i) {
    const double r2 = x * x + y * y;
    const double f = 1.0 + params_.k1 * r2 + params_.k2 * r2 * r2;
    x = xd / f;
    y = yd / f;
  }
  return Eigen::Vector2d(fx_ * x + cx_, fy_ * y + cy_);
}

std::optional<Eigen::Vector2d> PinholeCamera::projectCamera(const Eigen::Vector3d& cam,
                                                            double near_m) const {
  if (cam.z() <= near_m) return std::nullopt;
  if (hasDistortion()) {
    // Past the radius where r (1 + k1 r^2 + k2 r^4) stops growing the polynomial folds back,
    // and points far outside the view would land inside the frame: no lens images them there.
    const double x = cam.x() / cam.z(), y = cam.y() / cam.z(), r2 = x * x + y * y;
    if (1.0 + 3.0 * params_.k1 * r2 + 5.0 * params_.k2 * r2 * r2 <= 0.0) return std::nullopt;
  }
  return distort(Eigen::Vector2d(fx_ * cam.x() / cam.z() + cx_, fy_ * cam.y() / cam.z() + cy_));
}

std::optional<Eigen::Vector2d> PinholeCamera::project(const Eigen::Vector3d& world,
                                                      double near_m) const {
  return projectCamera(toCamera(world), near_m);
}

Eigen::Vector3d PinholeCamera::pixelRay(const Eigen::Vector2d& distorted_uv) const {
  const Eigen::Vector2d uv = undistort(distorted_uv);
  const Eigen::Vector3d cam((uv.x() - cx_) / fx_, (uv.y() - cy_) / fy_, 1.0);
  return (world_to_cam_.transpose() * cam).normalized();
}

std::optional<Eigen::Vector3d> PinholeCamera::pixelToGround(const Eigen::Vector2d& uv,
                                                            double ground_z) const {
  const Eigen::Vector3d ray = pixelRay(uv);
  if (ray.z() >= -1e-9) return std::nullopt;
  const double t = (ground_z - position_.z()) / ray.z();
  if (t <= 0) return std::nullopt;
  return position_ + t * ray;
}

double PinholeCamera::horizonRow() const {
  // Vanishing point of the horizontal direction under the optical axis.
  const Eigen::Vector3d f = world_to_cam_.row(2).transpose();
  Eigen::Vector3d h(f.x(), f.y(), 0.0);
  if (h.norm() < 1e-12) return std::nan("");
  const Eigen::Vector3d cam = world_to_cam_ * h.normalized();
  return fy_ * cam.y() / cam.z() + cy_;
}

Eigen::Matrix4f PinholeCamera::glProjection(double near_m, double far_m) const {
  const double w = params_.width, h = params_.height;
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  // Pixel centre (u, v) maps to window coordinates (u + 0.5, h - v - 0.5).
  p(0, 0) = 2.0 * fx_ / w;
  p(0, 2) = -(2.0 * (cx_ + 0.5) / w - 1.0);
  p(1, 1) = 2.0 * fy_ / h;
  p(1, 2) = -(1.0 - 2.0 * (cy_ + 0.5) / h);
  p(2, 2) = -(far_m + near_m) / (far_m - near_m);
  p(2, 3) = -2.0 * far_m * near_m / (far_m - near_m);
  p(3, 2) = -1.0;
  return p.cast<float>();
}

Eigen::Matrix4f PinholeCamera::glView() const {
  Eigen::Matrix3d r_gl = world_to_cam_;
  r_gl.row(1) *= -1.0;  // y up
  r_gl.row(2) *= -1.0;  // looking down -z
  Eigen::Matrix4d v = Eigen::Matrix4d::Identity();
  v.topLeftCorner<3, 3>() = r_gl;
  v.topRightCorner<3, 1>() = -r_gl * position_;
  return v.cast<float>();
}

}  // namespace ades::sim
