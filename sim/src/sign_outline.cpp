#include <cmath>

#include "ades/sim/sign_catalog.hpp"
#include "ades/sim/world.hpp"

namespace ades::sim {

std::vector<std::array<double, 2>> signOutline(SignShape shape) {
  std::vector<std::array<double, 2>> o;
  const double h = std::sqrt(3.0) / 4.0;  // half the height of an equilateral triangle of side 1
  switch (shape) {
    case SignShape::kCircle:
      for (int i = 0; i < 48; ++i) {
        const double a = 2 * M_PI * i / 48;
        o.push_back({0.5 * std::cos(a), 0.5 * std::sin(a)});
      }
      break;
    case SignShape::kTriangle:  // vertex up, side 1, centred in the square
      o = {{-0.5, -h}, {0.5, -h}, {0.0, h}};
      break;
    case SignShape::kInvertedTriangle:
      o = {{-0.5, h}, {0.0, -h}, {0.5, h}};
      break;
    case SignShape::kOctagon: {  // 1 across the flats
      const double r = 0.5 / std::cos(M_PI / 8);
      for (int i = 0; i < 8; ++i) {
        const double a = M_PI / 8 + i * M_PI / 4;
        o.push_back({r * std::cos(a), r * std::sin(a)});
      }
      break;
    }
    case SignShape::kRectangle:  // the whole square
      o = {{-0.5, -0.5}, {0.5, -0.5}, {0.5, 0.5}, {-0.5, 0.5}};
      break;
  }
  return o;
}

void signFaceAxes(const SignInstance& sign, Eigen::Vector3d& right, Eigen::Vector3d& up,
                  Eigen::Vector3d& normal) {
  normal = Eigen::Vector3d(std::cos(sign.facing_rad), std::sin(sign.facing_rad), 0.0);
  const Eigen::Vector3d r0(std::sin(sign.facing_rad), -std::cos(sign.facing_rad), 0.0);
  const Eigen::Vector3d u0(0.0, 0.0, 1.0);
  const double c = std::cos(sign.tilt_rad), t = std::sin(sign.tilt_rad);
  right = c * r0 + t * u0;
  up = -t * r0 + c * u0;
}

Eigen::Vector3d signFacePoint(const SignInstance& sign, double x, double y) {
  Eigen::Vector3d right, up, normal;
  signFaceAxes(sign, right, up, normal);
  const double half = sign.bend_rad / 2;
  // Each half turns about the fold (the up axis through the centre): its edge moves back.
  const Eigen::Vector3d local =
      x * std::cos(half) * right + y * up - std::abs(x) * std::sin(half) * normal;
  return sign.face_centre_m + sign.face_size_m * local;
}

}  // namespace ades::sim
