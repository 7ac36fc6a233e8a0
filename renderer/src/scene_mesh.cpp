#include "ades/renderer/scene_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <stdexcept>

#include <Eigen/Geometry>

namespace ades::renderer {
namespace {

constexpr double kMaxSegmentM = 20.0;   // long segments are split (interpolation precision)
constexpr double kGroundTileM = 100.0;  // ground grid spacing
constexpr int kMaxGroundTiles = 256;    // per axis
constexpr double kGroundDropM = 0.02;   // ground below the lowest road point

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

/// Drops consecutive points closer than 1 mm in x,y.
std::vector<Eigen::Vector3d> dedupe(const std::vector<Eigen::Vector3d>& line) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(line.size());
  for (const auto& p : line) {
    if (!p.allFinite()) continue;
    if (out.empty() || (p - out.back()).head<2>().norm() > 1e-3) out.push_back(p);
  }
  return out;
}

/// Inserts points so no segment is longer than max_m.
std::vector<Eigen::Vector3d> densify(const std::vector<Eigen::Vector3d>& line, double max_m) {
  std::vector<Eigen::Vector3d> out;
  if (line.empty()) return out;
  out.push_back(line.front());
  for (size_t i = 0; i + 1 < line.size(); ++i) {
    const Eigen::Vector3d d = line[i + 1] - line[i];
    const int n = std::max(1, static_cast<int>(std::ceil(d.norm() / max_m)));
    for (int k = 1; k <= n; ++k) out.push_back(line[i] + d * (static_cast<double>(k) / n));
  }
  return out;
}

bool pointInTriangle(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                     const Eigen::Vector2d& c, double eps) {
  // a, b, c counter-clockwise; the boundary counts as inside.
  return cross2(b - a, p - a) >= -eps && cross2(c - b, p - b) >= -eps &&
         cross2(a - c, p - c) >= -eps;
}

class MeshBuilder {
 public:
  explicit MeshBuilder(const Eigen::Vector3d& origin) : origin_(origin) {}

  std::uint32_t addVertex(const Eigen::Vector3d& p, const Eigen::Vector3d& n, const sim::Rgb& a,
                          const Eigen::Vector3d& lateral = Eigen::Vector3d::Zero(),
                          float across = 0.0f) {
    MeshVertex v;
    const Eigen::Vector3d r = p - origin_;
    v.position = {static_cast<float>(r.x()), static_cast<float>(r.y()), static_cast<float>(r.z())};
    v.normal = {static_cast<float>(n.x()), static_cast<float>(n.y()), static_cast<float>(n.z())};
    v.albedo = a;
    v.lateral = {static_cast<float>(lateral.x()), static_cast<float>(lateral.y()),
                 static_cast<float>(lateral.z())};
    v.across = across;
    mesh_.vertices.push_back(v);
    return static_cast<std::uint32_t>(mesh_.vertices.size() - 1);
  }

  void addTriangle(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    mesh_.indices.insert(mesh_.indices.end(), {a, b, c});
  }

  /// A ribbon of the given half width centred on a polyline; a painted stripe when marking.
  void addStrip(const std::vector<Eigen::Vector3d>& centre_in, double half_width,
                const sim::Rgb& albedo, bool marking) {
    const std::vector<Eigen::Vector3d> centre = densify(dedupe(centre_in), kMaxSegmentM);
    if (centre.size() < 2 || !(half_width > 0)) return;
    const auto left = sim::offsetPolyline(centre, half_width);
    const auto right = sim::offsetPolyline(centre, -half_width);
    const size_t n = centre.size();
    std::uint32_t prev_l = 0, prev_r = 0;
    for (size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d t = centre[std::min(i + 1, n - 1)] - centre[i > 0 ? i - 1 : 0];
      Eigen::Vector3d nrm = t.cross(left[i] - right[i]);
      if (nrm.norm() < 1e-12) nrm = Eigen::Vector3d::UnitZ();
      nrm.normalize();
      if (nrm.z() < 0) nrm = -nrm;
      std::uint32_t l, r;
      if (marking) {
        l = addVertex(left[i], nrm, albedo, left[i] - centre[i], 1.0f);
        r = addVertex(right[i], nrm, albedo, right[i] - centre[i], -1.0f);
      } else {
        l = addVertex(left[i], nrm, albedo);
        r = addVertex(right[i], nrm, albedo);
      }
      if (i > 0) {
        addTriangle(prev_r, r, l);
        addTriangle(prev_r, l, prev_l);
      }
      prev_l = l;
      prev_r = r;
    }
  }

  void addPolygon(const std::vector<Eigen::Vector3d>& outline, const sim::Rgb& albedo) {
    std::vector<Eigen::Vector2d> flat;
    flat.reserve(outline.size());
    for (const auto& p : outline) flat.push_back(p.head<2>());
    const auto tris = triangulatePolygon(flat);
    if (tris.empty()) return;
    // Newell normal of the outline, pointing up.
    Eigen::Vector3d nrm = Eigen::Vector3d::Zero();
    for (size_t i = 0; i < outline.size(); ++i) {
      const Eigen::Vector3d& a = outline[i];
      const Eigen::Vector3d& b = outline[(i + 1) % outline.size()];
      nrm += Eigen::Vector3d((a.y() - b.y()) * (a.z() + b.z()), (a.z() - b.z()) * (a.x() + b.x()),
                             (a.x() - b.x()) * (a.y() + b.y()));
    }
    if (nrm.norm() < 1e-12) nrm = Eigen::Vector3d::UnitZ();
    nrm.normalize();
    if (nrm.z() < 0) nrm = -nrm;
    const std::uint32_t base = static_cast<std::uint32_t>(mesh_.vertices.size());
    for (const auto& p : outline) addVertex(p, nrm, albedo);
    for (const auto& t : tris)
      addTriangle(base + static_cast<std::uint32_t>(t[0]), base + static_cast<std::uint32_t>(t[1]),
                  base + static_cast<std::uint32_t>(t[2]));
  }

  void addGrid(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, double z,
               const sim::Rgb& albedo) {
    const Eigen::Vector2d size = hi - lo;
    const int nx =
        std::clamp(static_cast<int>(std::ceil(size.x() / kGroundTileM)), 1, kMaxGroundTiles);
    const int ny =
        std::clamp(static_cast<int>(std::ceil(size.y() / kGroundTileM)), 1, kMaxGroundTiles);
    const std::uint32_t base = static_cast<std::uint32_t>(mesh_.vertices.size());
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i)
        addVertex(Eigen::Vector3d(lo.x() + size.x() * i / nx, lo.y() + size.y() * j / ny, z),
                  Eigen::Vector3d::UnitZ(), albedo);
    const auto at = [&](int i, int j) {
      return base + static_cast<std::uint32_t>(j * (nx + 1) + i);
    };
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        addTriangle(at(i, j), at(i + 1, j), at(i + 1, j + 1));
        addTriangle(at(i, j), at(i + 1, j + 1), at(i, j + 1));
      }
  }

  /// Closes the run of indices added since the last call.
  IndexRange closeRange() {
    IndexRange r;
    r.first = range_start_;
    r.count = static_cast<std::uint32_t>(mesh_.indices.size()) - range_start_;
    range_start_ = static_cast<std::uint32_t>(mesh_.indices.size());
    return r;
  }

  SceneMesh& mesh() { return mesh_; }

 private:
  Eigen::Vector3d origin_;
  SceneMesh mesh_;
  std::uint32_t range_start_ = 0;
};

// ---- Object meshes -----------------------------------------------------------------------

using Vec3 = Eigen::Vector3d;

/// Look of a surface.
struct Style {
  sim::Rgb albedo = {0.5f, 0.5f, 0.5f};
  std::array<float, 4> material = {0.0f, 0.0f, 0.0f, 0.0f};
  std::int32_t id = 0;
};

Style withAlbedo(Style s, const sim::Rgb& a) {
  s.albedo = a;
  return s;
}

sim::Rgb scaled(const sim::Rgb& c, float k) {
  return {c[0] * k, c[1] * k, c[2] * k};
}

bool finitePositive(double v) {
  return std::isfinite(v) && v > 0;
}

/// Newell normal (unnormalised, length = twice the area) of a polygon.
Vec3 newell(const std::vector<Vec3>& pts) {
  Vec3 n = Vec3::Zero();
  for (size_t i = 0; i < pts.size(); ++i) {
    const Vec3& a = pts[i];
    const Vec3& b = pts[(i + 1) % pts.size()];
    n += Vec3((a.y() - b.y()) * (a.z() + b.z()), (a.z() - b.z()) * (a.x() + b.x()),
              (a.x() - b.x()) * (a.y() + b.y()));
  }
  return n;
}

class ObjectBuilder {
 public:
  ObjectBuilder(const Vec3& origin, std::vector<ObjectVertex>& vertices,
                std::vector<std::uint32_t>& indices)
      : origin_(origin), vertices_(vertices), indices_(indices) {}

  std::uint32_t vertex(const Vec3& p, const Vec3& n, const Style& s,
                       const Eigen::Vector2d& uv = Eigen::Vector2d::Zero()) {
    ObjectVertex v;
    const Vec3 r = p - origin_;
    v.position = {static_cast<float>(r.x()), static_cast<float>(r.y()), static_cast<float>(r.z())};
    v.normal = {static_cast<float>(n.x()), static_cast<float>(n.y()), static_cast<float>(n.z())};
    v.albedo = s.albedo;
    v.uv = {static_cast<float>(uv.x()), static_cast<float>(uv.y())};
    v.material = s.material;
    v.id = s.id;
    vertices_.push_back(v);
    return static_cast<std::uint32_t>(vertices_.size() - 1);
  }

  /// Convex planar polygon, wound so that its normal points along `outward`; flat shaded.
  void polygon(std::vector<Vec3> pts, const Vec3& outward, const Style& s,
               std::vector<Eigen::Vector2d> uv = {}) {
    if (pts.size() < 3) return;
    Vec3 n = newell(pts);
    if (!(n.norm() > 1e-12)) return;  // no area
    if (n.dot(outward) < 0) {
      std::reverse(pts.begin(), pts.end());
      std::reverse(uv.begin(), uv.end());
      n = -n;
    }
    n.normalize();
    const std::uint32_t base = static_cast<std::uint32_t>(vertices_.size());
    for (size_t i = 0; i < pts.size(); ++i)
      vertex(pts[i], n, s, uv.empty() ? Eigen::Vector2d::Zero() : uv[i]);
    for (std::uint32_t i = 1; i + 1 < pts.size(); ++i)
      indices_.insert(indices_.end(), {base, base + i, base + i + 1});
  }

  /// Convex hexahedron from its corners c[bits] (bit 0: +x side, bit 1: +y, bit 2: +z of the
  /// local box); face f (0 -x, 1 +x, 2 -y, 3 +y, 4 -z, 5 +z) gets style(f), none when
  /// skip(f).
  void hexahedron(const std::array<Vec3, 8>& c, const std::function<Style(int)>& style,
                  const std::function<bool(int)>& skip = nullptr) {
    static constexpr int kFaces[6][4] = {{0, 2, 6, 4}, {1, 3, 7, 5}, {0, 1, 5, 4},
                                         {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 5, 7, 6}};
    Vec3 centre = Vec3::Zero();
    for (const auto& p : c) centre += p / 8.0;
    for (int f = 0; f < 6; ++f) {
      if (skip && skip(f)) continue;
      std::vector<Vec3> pts;
      Vec3 fc = Vec3::Zero();
      for (const int k : kFaces[f]) {
        pts.push_back(c[static_cast<size_t>(k)]);
        fc += c[static_cast<size_t>(k)] / 4.0;
      }
      polygon(pts, fc - centre, style(f));
    }
  }

  /// Box: centre of its bottom face, unit axes ax (length) and ay (width) horizontal-ish, az up.
  void box(const Vec3& bottom_centre, const Vec3& ax, const Vec3& ay, const Vec3& az, double length,
           double width, double height, const Style& s) {
    hexahedron(boxCorners(bottom_centre, ax, ay, az, length, width, height),
               [&](int) { return s; });
  }

  static std::array<Vec3, 8> boxCorners(const Vec3& bottom_centre, const Vec3& ax, const Vec3& ay,
                                        const Vec3& az, double length, double width,
                                        double height) {
    std::array<Vec3, 8> c;
    for (int k = 0; k < 8; ++k)
      c[static_cast<size_t>(k)] = bottom_centre + ((k & 1) ? 0.5 : -0.5) * length * ax +
                                  ((k & 2) ? 0.5 : -0.5) * width * ay +
                                  ((k & 4) ? height : 0.0) * az;
    return c;
  }

  /// Prism of a convex profile in the (x, z) plane extruded along y from y0 to y1.
  void prismY(const std::vector<Eigen::Vector2d>& profile, double y0, double y1, const Style& sides,
              const Style& caps) {
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    for (const auto& p : profile) c += p / static_cast<double>(profile.size());
    std::vector<Vec3> a, b;
    for (const auto& p : profile) {
      a.emplace_back(p.x(), y0, p.y());
      b.emplace_back(p.x(), y1, p.y());
    }
    polygon(a, Vec3(0, y0 - y1, 0), caps);
    polygon(b, Vec3(0, y1 - y0, 0), caps);
    for (size_t i = 0; i < profile.size(); ++i) {
      const size_t j = (i + 1) % profile.size();
      const Eigen::Vector2d mid = (profile[i] + profile[j]) / 2 - c;
      polygon({a[i], a[j], b[j], b[i]}, Vec3(mid.x(), 0, mid.y()), sides);
    }
  }

  /// Ellipsoid (8 meridians, 4 stacks) with smooth normals; radius and albedo varied per
  /// vertex by +-jitter (deterministic, keyed by salt), so crowns look less regular.
  void ellipsoid(const Vec3& centre, const Vec3& ax, const Vec3& ay, const Vec3& az,
                 const Vec3& radii, const Style& s, double jitter, std::uint32_t salt) {
    constexpr int kMeridians = 8, kStacks = 4;
    const auto rnd = [&](int i, int j, std::uint32_t which) {
      std::uint32_t h = (salt * 0x9e3779b9u) ^ (static_cast<std::uint32_t>(i) * 0x85ebca6bu) ^
                        (static_cast<std::uint32_t>(j) * 0xc2b2ae35u) ^ (which * 0x27d4eb2fu);
      h ^= h >> 15;
      h *= 0x2c1b3c6du;
      h ^= h >> 12;
      return static_cast<double>(h & 0xffffu) / 65535.0 * 2.0 - 1.0;
    };
    const auto unit = [&](int i, int j) {  // j = 0 top .. kStacks bottom
      const double th = M_PI * j / kStacks, ph = 2 * M_PI * (i % kMeridians) / kMeridians;
      return Vec3(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
    };
    const std::uint32_t base = static_cast<std::uint32_t>(vertices_.size());
    const auto index = [&](int i, int j) {
      if (j == 0) return base;
      if (j == kStacks) return base + 1;
      return base + 2 + static_cast<std::uint32_t>((j - 1) * kMeridians + i % kMeridians);
    };
    const auto add = [&](int i, int j) {
      const Vec3 u = unit(i, j);
      const double k = (j == 0 || j == kStacks) ? 1.0 : 1.0 + 0.6 * jitter * rnd(i, j, 1);
      const Vec3 p =
          centre + k * (radii.x() * u.x() * ax + radii.y() * u.y() * ay + radii.z() * u.z() * az);
      const Vec3 n =
          ((u.x() / radii.x()) * ax + (u.y() / radii.y()) * ay + (u.z() / radii.z()) * az)
              .normalized();
      const float f = static_cast<float>(1.0 + jitter * rnd(i, j, 2));
      vertex(p, n, withAlbedo(s, scaled(s.albedo, f)));
    };
    add(0, 0);
    add(0, kStacks);
    for (int j = 1; j < kStacks; ++j)
      for (int i = 0; i < kMeridians; ++i) add(i, j);
    const auto tri = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
      // Outward: counter-clockwise seen from outside.
      const auto pos = [&](std::uint32_t v) {
        const auto& q = vertices_[v].position;
        return Vec3(q[0], q[1], q[2]);
      };
      const Vec3 pa = pos(a), pb = pos(b), pc = pos(c);
      if ((pb - pa).cross(pc - pa).dot((pa + pb + pc) / 3.0 - (centre - origin_)) < 0)
        std::swap(b, c);
      indices_.insert(indices_.end(), {a, b, c});
    };
    for (int i = 0; i < kMeridians; ++i) {
      tri(index(i, 0), index(i, 1), index(i + 1, 1));
      tri(index(i, kStacks), index(i + 1, kStacks - 1), index(i, kStacks - 1));
      for (int j = 1; j + 1 < kStacks; ++j) {
        tri(index(i, j), index(i, j + 1), index(i + 1, j + 1));
        tri(index(i, j), index(i + 1, j + 1), index(i + 1, j));
      }
    }
  }

  std::uint32_t indexCount() const { return static_cast<std::uint32_t>(indices_.size()); }

 private:
  Vec3 origin_;
  std::vector<ObjectVertex>& vertices_;
  std::vector<std::uint32_t>& indices_;
};

IndexRange rangeBetween(std::uint32_t first, std::uint32_t end) {
  IndexRange r;
  r.first = first;
  r.count = end - first;
  return r;
}

// Materials.
constexpr sim::Rgb kSignMetal = {0.30f, 0.30f, 0.31f};
constexpr sim::Rgb kSidewalk = {0.30f, 0.29f, 0.27f};
constexpr sim::Rgb kCurb = {0.45f, 0.45f, 0.43f};
constexpr sim::Rgb kTrunk = {0.12f, 0.08f, 0.05f};
constexpr sim::Rgb kLampHousing = {0.22f, 0.22f, 0.23f};
constexpr sim::Rgb kLampGlow = {1.0f, 0.9f, 0.72f};
constexpr sim::Rgb kTunnelInner = {0.42f, 0.41f, 0.38f};
constexpr sim::Rgb kTunnelCeiling = {0.16f, 0.16f, 0.16f};
constexpr sim::Rgb kConcrete = {0.30f, 0.29f, 0.27f};
constexpr sim::Rgb kGlass = {0.035f, 0.04f, 0.045f};
constexpr sim::Rgb kTyre = {0.03f, 0.03f, 0.03f};
constexpr sim::Rgb kChassis = {0.05f, 0.05f, 0.05f};
constexpr sim::Rgb kHeadlamp = {0.85f, 0.85f, 0.80f};
constexpr sim::Rgb kTaillamp = {0.55f, 0.03f, 0.03f};
constexpr sim::Rgb kWhite = {1.0f, 1.0f, 1.0f};

/// The z of the nearest (in x, y) of the points, else 0.
double groundZ(const std::vector<Vec3>& points, const Vec3& at) {
  double best = std::numeric_limits<double>::infinity(), z = 0.0;
  for (const auto& p : points) {
    const double d = (p - at).head<2>().squaredNorm();
    if (d < best && std::isfinite(p.z())) {
      best = d;
      z = p.z();
    }
  }
  return z;
}

/// The part of a convex outline (face coordinates) on one side of the fold x = 0 (side +1: x >= 0,
/// -1: x <= 0), Sutherland-Hodgman.
std::vector<std::array<double, 2>> halfOutline(const std::vector<std::array<double, 2>>& o,
                                               double side) {
  std::vector<std::array<double, 2>> out;
  for (size_t i = 0; i < o.size(); ++i) {
    const auto& a = o[i];
    const auto& c = o[(i + 1) % o.size()];
    const double da = side * a[0], dc = side * c[0];
    if (da >= 0) out.push_back(a);
    if ((da > 0 && dc < 0) || (da < 0 && dc > 0)) {
      const double t = da / (da - dc);
      out.push_back({0.0, a[1] + t * (c[1] - a[1])});
    }
  }
  return out;
}

/// A bent face (bend_rad > 0): its two halves as separate planes (sim::signFacePoint), each
/// with its back plate kSignBackOffsetM behind it along its own normal.
void addBentFace(ObjectBuilder& b, ObjectBuilder& faces, const sim::SignInstance& sign,
                 const std::vector<std::array<double, 2>>& outline, const Style& fs,
                 const Style& ms) {
  Vec3 right, up, normal;
  signFaceAxes(sign, right, up, normal);
  const double h = sign.bend_rad / 2;
  for (const double side : {-1.0, 1.0}) {
    const Vec3 n = std::cos(h) * normal + side * std::sin(h) * right;
    std::vector<Vec3> face, back;
    std::vector<Eigen::Vector2d> uv;
    for (const auto& o : halfOutline(outline, side)) {
      const Vec3 p = sim::signFacePoint(sign, o[0], o[1]);
      face.push_back(p);
      back.push_back(p - kSignBackOffsetM * n);
      uv.emplace_back(0.5 - o[0], 0.5 - o[1]);
    }
    faces.polygon(face, n, fs, uv);
    b.polygon(back, -n, ms);
  }
}

void addSign(ObjectBuilder& b, const sim::SignInstance& sign, float layer,
             const std::vector<Vec3>& ground_points, std::vector<ObjectVertex>& face_vertices,
             std::vector<std::uint32_t>& face_indices, const Vec3& origin,
             const std::function<void(bool)>& mark) {
  if (!sign.face_centre_m.allFinite() || !finitePositive(sign.face_size_m) ||
      !std::isfinite(sign.facing_rad) || !std::isfinite(sign.tilt_rad) ||
      !std::isfinite(sign.bend_rad) || !std::isfinite(sign.retro))
    return;
  const sim::SignClass* cls = sim::findSignClass(sign.class_id);
  const auto outline = sim::signOutline(cls ? cls->shape : sim::SignShape::kRectangle);
  Vec3 right, up, normal;
  signFaceAxes(sign, right, up, normal);
  Style fs;
  fs.albedo = kWhite;
  fs.material = {layer, static_cast<float>(std::clamp(sign.fade, 0.0, 1.0)),
                 static_cast<float>(std::max(sign.retro, 0.0)), 0.0f};
  fs.id = sim::kIdSignBase + sign.instance_id;
  Style ms;
  ms.albedo = kSignMetal;
  ms.material = {0.0f, 0.2f, 0.0f, 0.0f};
  ms.id = sim::kIdSignBackBase + sign.instance_id;
  ObjectBuilder faces(origin, face_vertices, face_indices);
  if (sign.bend_rad > 0) {
    addBentFace(b, faces, sign, outline, fs, ms);
  } else {
    std::vector<Vec3> face, back;
    std::vector<Eigen::Vector2d> uv;
    for (const auto& o : outline) {
      const Vec3 p = sign.face_centre_m + sign.face_size_m * (o[0] * right + o[1] * up);
      face.push_back(p);
      back.push_back(p - kSignBackOffsetM * normal);
      uv.emplace_back(0.5 - o[0], 0.5 - o[1]);
    }
    faces.polygon(face, normal, fs, uv);
    b.polygon(back, -normal, ms);
  }
  mark(false);  // the face casts the sign's shadow
  if (sign.has_post) {
    const Vec3 across(std::sin(sign.facing_rad), -std::cos(sign.facing_rad), 0.0);
    const Vec3 horiz_n(normal.x(), normal.y(), 0.0);
    const double half = kSignPostSizeM / 2.0;
    // A bent face's halves fold back past the fold: the post stands behind them.
    const double fold = sign.bend_rad > 0 ? kSignPostSizeM * std::sin(sign.bend_rad / 2) : 0.0;
    Vec3 foot = sign.face_centre_m - (kSignBackOffsetM + half + 0.002 + fold) * horiz_n;
    const double z0 = groundZ(ground_points, foot) - 0.05;
    const double top = std::max(sign.face_centre_m.z(), z0 + 0.1);
    foot.z() = z0;
    b.box(foot, horiz_n, across, Vec3::UnitZ(), kSignPostSizeM, kSignPostSizeM, top - z0, ms);
    mark(true);
  }
}

void addBuilding(ObjectBuilder& b, const sim::SceneryObject& o, const Vec3& ax, const Vec3& ay) {
  Style wall;
  wall.albedo = o.colour;
  wall.material = {1.0f, 0.0f, 0.0f, 0.0f};
  wall.id = sim::kIdScenery;
  const auto c =
      ObjectBuilder::boxCorners(o.base_m, ax, ay, Vec3::UnitZ(), o.length_m, o.width_m, o.height_m);
  // Walls with facade coordinates: along the wall (m) and up from its foot (m).
  static constexpr int kWalls[4][2] = {{0, 1}, {1, 3}, {3, 2}, {2, 0}};  // bottom corners, CCW
  const Vec3 centre = o.base_m + 0.5 * o.height_m * Vec3::UnitZ();
  for (const auto& w : kWalls) {
    const Vec3 &p0 = c[static_cast<size_t>(w[0])], &p1 = c[static_cast<size_t>(w[1])];
    const Vec3 q0 = p0 + o.height_m * Vec3::UnitZ(), q1 = p1 + o.height_m * Vec3::UnitZ();
    const double len = (p1 - p0).norm();
    const Vec3 mid = (p0 + p1) / 2 + 0.5 * o.height_m * Vec3::UnitZ();
    b.polygon({p0, p1, q1, q0}, mid - centre, wall,
              {{0.0, 0.0}, {len, 0.0}, {len, o.height_m}, {0.0, o.height_m}});
  }
  Style roof = wall;
  roof.material = {0.0f, 0.0f, 0.0f, 0.0f};
  roof.albedo = scaled(o.colour, 0.6f);
  b.polygon({c[4], c[5], c[7], c[6]}, Vec3::UnitZ(), roof);
}

void addTree(ObjectBuilder& b, const sim::SceneryObject& o, const Vec3& ax, const Vec3& ay,
             std::uint32_t salt) {
  Style trunk;
  trunk.albedo = kTrunk;
  trunk.id = sim::kIdScenery;
  const double h = o.height_m;
  b.box(o.base_m, ax, ay, Vec3::UnitZ(), 0.3, 0.3, 0.4 * h, trunk);
  Style crown = trunk;
  crown.albedo = o.colour;
  const double hi = std::max(0.5, 0.8 * h);
  const double rl = std::clamp(finitePositive(o.length_m) ? o.length_m : h, 0.5, hi) / 2;
  const double rw = std::clamp(finitePositive(o.width_m) ? o.width_m : h, 0.5, hi) / 2;
  const double rz = 0.35 * h;
  b.ellipsoid(o.base_m + 0.65 * h * Vec3::UnitZ(), ax, ay, Vec3::UnitZ(), Vec3(rl, rw, rz), crown,
              0.18, salt);
}

void addPole(ObjectBuilder& b, const sim::SceneryObject& o, const Vec3& ax, const Vec3& ay) {
  Style s;
  s.albedo = o.colour;
  s.material = {0.0f, 0.15f, 0.0f, 0.0f};
  s.id = sim::kIdScenery;
  const double side = std::clamp(std::isfinite(o.width_m) ? o.width_m : 0.2, 0.05, 0.6);
  b.box(o.base_m, ax, ay, Vec3::UnitZ(), side, side, o.height_m, s);
}

void addStreetLamp(ObjectBuilder& b, const sim::SceneryObject& o, const Vec3& ax, const Vec3& ay,
                   std::vector<LampLight>& lamps) {
  Style pole;
  pole.albedo = o.colour;
  pole.material = {0.0f, 0.15f, 0.0f, 0.0f};
  pole.id = sim::kIdScenery;
  const double h = o.height_m;
  const double arm = std::clamp(std::isfinite(o.length_m) ? o.length_m : 1.5, 0.3, 4.0);
  b.box(o.base_m, ax, ay, Vec3::UnitZ(), 0.16, 0.16, h, pole);
  b.box(o.base_m + 0.5 * arm * ax + (h - 0.08) * Vec3::UnitZ(), ax, ay, Vec3::UnitZ(), arm, 0.08,
        0.08, pole);
  const Vec3 head = o.base_m + arm * ax + (h - 0.16) * Vec3::UnitZ();  // bottom centre
  Style housing = pole;
  housing.albedo = kLampHousing;
  Style glow = pole;
  glow.albedo = kLampGlow;
  glow.material = {0.0f, 0.0f, 1.0f, 0.0f};
  b.hexahedron(ObjectBuilder::boxCorners(head, ax, ay, Vec3::UnitZ(), 0.6, 0.28, 0.16),
               [&](int f) { return f == 4 ? glow : housing; });
  LampLight l;
  l.position_m = head - 0.15 * Vec3::UnitZ();
  lamps.push_back(l);
}

void addStrip(ObjectBuilder& b, const sim::RoadsideStrip& s) {
  const size_t n = s.left_m.size();
  if (n < 2 || s.right_m.size() != n || !std::isfinite(s.height_m)) return;
  for (size_t i = 0; i < n; ++i)
    if (!s.left_m[i].allFinite() || !s.right_m[i].allFinite()) return;
  Style st;
  st.albedo = s.kind == sim::RoadsideStrip::Kind::kCurb ? kCurb : kSidewalk;
  st.id = 0;
  const Vec3 up = s.height_m * Vec3::UnitZ();
  const Vec3 sink = -0.03 * Vec3::UnitZ();  // sides reach a little under the road
  for (size_t i = 0; i + 1 < n; ++i) {
    const Vec3 &l0 = s.left_m[i], &l1 = s.left_m[i + 1], &r0 = s.right_m[i], &r1 = s.right_m[i + 1];
    b.polygon({l0 + up, l1 + up, r1 + up, r0 + up}, Vec3::UnitZ(), st);
    b.polygon({l0 + sink, l1 + sink, l1 + up, l0 + up}, (l0 + l1) - (r0 + r1), st);
    b.polygon({r0 + sink, r1 + sink, r1 + up, r0 + up}, (r0 + r1) - (l0 + l1), st);
  }
  const Vec3 t0 = s.left_m[1] + s.right_m[1] - s.left_m[0] - s.right_m[0];
  const Vec3 t1 = s.left_m[n - 1] + s.right_m[n - 1] - s.left_m[n - 2] - s.right_m[n - 2];
  b.polygon({s.left_m[0] + sink, s.right_m[0] + sink, s.right_m[0] + up, s.left_m[0] + up}, -t0,
            st);
  b.polygon({s.left_m[n - 1] + sink, s.right_m[n - 1] + sink, s.right_m[n - 1] + up,
             s.left_m[n - 1] + up},
            t1, st);
}

/// A tunnel's centre line (densified) with unit horizontal left normals.
struct TunnelFrame {
  std::vector<Vec3> centre, left;
  std::vector<double> s;  // arc length
};

TunnelFrame tunnelFrame(const sim::TunnelGeometry& t) {
  TunnelFrame f;
  f.centre = densify(dedupe(t.centre_m), 8.0);
  const size_t n = f.centre.size();
  if (n < 2) return f;
  f.s.assign(n, 0.0);
  for (size_t i = 1; i < n; ++i) f.s[i] = f.s[i - 1] + (f.centre[i] - f.centre[i - 1]).norm();
  for (size_t i = 0; i < n; ++i) {
    Vec3 d = f.centre[std::min(i + 1, n - 1)] - f.centre[i > 0 ? i - 1 : 0];
    d.z() = 0;
    if (d.norm() < 1e-9) d = Vec3::UnitX();
    d.normalize();
    f.left.emplace_back(-d.y(), d.x(), 0.0);
  }
  return f;
}

void addTunnelCeiling(ObjectBuilder& b, const sim::TunnelGeometry& t, const TunnelFrame& f) {
  Style ceil;
  ceil.albedo = kTunnelCeiling;
  ceil.material = {-1.0f, 0.0f, 0.0f, 0.0f};  // inside: no sky light
  ceil.id = sim::kIdScenery;
  const double hw = t.half_width_m;
  for (size_t i = 0; i + 1 < f.centre.size(); ++i) {
    const Vec3 h0 = f.centre[i] + t.height_m * Vec3::UnitZ();
    const Vec3 h1 = f.centre[i + 1] + t.height_m * Vec3::UnitZ();
    b.polygon({h0 + hw * f.left[i], h1 + hw * f.left[i + 1], h1 - hw * f.left[i + 1],
               h0 - hw * f.left[i]},
              -Vec3::UnitZ(), ceil);
  }
}

void addTunnelShell(ObjectBuilder& b, const sim::TunnelGeometry& t, const TunnelFrame& f,
                    std::vector<LampLight>& lamps) {
  Style inner;
  inner.albedo = kTunnelInner;
  inner.material = {-1.0f, 0.0f, 0.0f, 0.0f};  // inside: no sky light
  inner.id = sim::kIdScenery;
  Style outer = withAlbedo(inner, kConcrete);
  outer.material = {0.0f, 0.0f, 0.0f, 0.0f};
  const double hw = t.half_width_m, ho = t.half_width_m + kTunnelWallM;
  const Vec3 z0 = -0.05 * Vec3::UnitZ(), zc = t.height_m * Vec3::UnitZ(),
             zr = (t.height_m + kTunnelWallM) * Vec3::UnitZ();
  const size_t n = f.centre.size();
  for (size_t i = 0; i + 1 < n; ++i) {
    const Vec3 &c0 = f.centre[i], &c1 = f.centre[i + 1], &l0 = f.left[i], &l1 = f.left[i + 1];
    const Vec3 il0 = c0 + hw * l0, il1 = c1 + hw * l1, ir0 = c0 - hw * l0, ir1 = c1 - hw * l1;
    const Vec3 ol0 = c0 + ho * l0, ol1 = c1 + ho * l1, or0 = c0 - ho * l0, or1 = c1 - ho * l1;
    b.polygon({il0 + z0, il1 + z0, il1 + zc, il0 + zc}, -(l0 + l1), inner);
    b.polygon({ir0 + z0, ir1 + z0, ir1 + zc, ir0 + zc}, l0 + l1, inner);
    b.polygon({ol0 + z0, ol1 + z0, ol1 + zr, ol0 + zr}, l0 + l1, outer);
    b.polygon({or0 + z0, or1 + z0, or1 + zr, or0 + zr}, -(l0 + l1), outer);
    b.polygon({ol0 + zr, ol1 + zr, or1 + zr, or0 + zr}, Vec3::UnitZ(), outer);
  }
  // Portals: two pillars and a lintel in the end planes.
  for (const size_t i : {size_t{0}, n - 1}) {
    const Vec3& c = f.centre[i];
    const Vec3& l = f.left[i];
    const Vec3 out = i == 0 ? Vec3(l.y(), -l.x(), 0.0) : Vec3(-l.y(), l.x(), 0.0);
    b.polygon({c + hw * l + z0, c + ho * l + z0, c + ho * l + zr, c + hw * l + zr}, out, outer);
    b.polygon({c - hw * l + z0, c - ho * l + z0, c - ho * l + zr, c - hw * l + zr}, out, outer);
    b.polygon({c + hw * l + zc, c - hw * l + zc, c - hw * l + zr, c + hw * l + zr}, out, outer);
  }
  // Ceiling lamps along the centre line.
  if (!finitePositive(t.lamp_spacing_m)) return;
  Style housing = inner;
  housing.albedo = kLampHousing;
  Style glow = inner;
  glow.albedo = kLampGlow;
  glow.material = {-1.0f, 0.0f, 1.0f, 0.0f};
  const double total = f.s.back();
  size_t seg = 0;
  for (double s = t.lamp_spacing_m / 2; s < total; s += t.lamp_spacing_m) {
    while (seg + 2 < n && f.s[seg + 1] < s) ++seg;
    const double len = f.s[seg + 1] - f.s[seg];
    const double u = len > 0 ? (s - f.s[seg]) / len : 0.0;
    const Vec3 c = f.centre[seg] + u * (f.centre[seg + 1] - f.centre[seg]);
    const Vec3 left = f.left[seg];
    const Vec3 along(left.y(), -left.x(), 0.0);
    const Vec3 foot = c + (t.height_m - 0.08) * Vec3::UnitZ();
    b.hexahedron(
        ObjectBuilder::boxCorners(foot, along, left, Vec3::UnitZ(), 1.2, 0.25, 0.08),
        [&](int face) { return face == 4 ? glow : housing; },
        [](int face) { return face == 5; });  // the top touches the ceiling
    LampLight lamp;
    lamp.position_m = foot - 0.2 * Vec3::UnitZ();
    lamp.tunnel = true;
    lamps.push_back(lamp);
  }
}

// ---- Vehicles -------------------------------------------------------------------------------

/// An elliptic wheel (hexagonal prism along y) in the unit frame: centre x, radii rx, rz, from
/// y0 to y1.
void addWheel(ObjectBuilder& b, double x, double rx, double rz, double y0, double y1,
              const Style& s) {
  std::vector<Eigen::Vector2d> profile;
  for (int k = 0; k < 6; ++k) {  // a corner at the bottom, on the ground
    const double a = M_PI / 6 + k * M_PI / 3;
    profile.emplace_back(x + rx * std::cos(a), rz + rz * std::sin(a));
  }
  b.prismY(profile, y0, y1, s, s);
}

/// A thin box (a lamp or a window pane) in the unit frame.
void addPlate(ObjectBuilder& b, const Vec3& lo, const Vec3& hi, const Style& s) {
  b.box(Vec3((lo.x() + hi.x()) / 2, (lo.y() + hi.y()) / 2, lo.z()), Vec3::UnitX(), Vec3::UnitY(),
        Vec3::UnitZ(), hi.x() - lo.x(), hi.y() - lo.y(), hi.z() - lo.z(), s);
}

/// A lamp (one quad) in the plane x = const of the unit frame, facing forward when x > -0.5.
void addLamp(ObjectBuilder& b, double x, double y0, double y1, double z0, double z1,
             const Style& s) {
  b.polygon({Vec3(x, y0, z0), Vec3(x, y1, z0), Vec3(x, y1, z1), Vec3(x, y0, z1)},
            Vec3(x > -0.5 ? 1.0 : -1.0, 0.0, 0.0), s);
}

// Lamp lenses shared by cars and trucks: glowing at night (negative material slot).
Style headlampStyle() {
  Style s;
  s.albedo = kHeadlamp;
  s.material = {0.0f, 0.5f, -1.0f, 0.0f};
  return s;
}

Style taillampStyle() {
  Style s;
  s.albedo = kTaillamp;
  s.material = {0.0f, 0.3f, -0.7f, 0.0f};
  return s;
}

void addCar(ObjectBuilder& b) {
  Style body;
  body.albedo = kWhite;
  body.material = {0.0f, 0.35f, 0.0f, 1.0f};
  Style glass;
  glass.albedo = kGlass;
  glass.material = {0.0f, 0.8f, 0.0f, 0.0f};
  Style tyre;
  tyre.albedo = kTyre;
  const std::vector<Eigen::Vector2d> profile = {{0.0, 0.13},   {0.0, 0.42},  {-0.06, 0.55},
                                                {-0.96, 0.60}, {-1.0, 0.52}, {-1.0, 0.13}};
  b.prismY(profile, -0.5, 0.5, body, body);
  // Greenhouse: tapered, windows all round, roof in the body colour.
  std::array<Vec3, 8> gh;
  for (int k = 0; k < 8; ++k) {
    const bool top = k & 4;
    const double x = (k & 1) ? (top ? -0.45 : -0.27) : (top ? -0.80 : -0.88);
    const double y = ((k & 2) ? 1.0 : -1.0) * (top ? 0.37 : 0.45);
    gh[static_cast<size_t>(k)] = Vec3(x, y, top ? 1.0 : 0.56);
  }
  b.hexahedron(
      gh, [&](int f) { return f == 5 ? body : glass; }, [](int f) { return f == 4; });
  for (const double x : {-0.17, -0.81})
    for (const double side : {-1.0, 1.0}) {
      const double y0 = side * 0.5, y1 = side * 0.39;
      addWheel(b, x, 0.072, 0.215, std::min(y0, y1), std::max(y0, y1), tyre);
    }
  const Style head = headlampStyle(), tail = taillampStyle();
  for (const double side : {-1.0, 1.0}) {
    const double ya = side * 0.27, yb = side * 0.45;
    addLamp(b, 0.002, ya, yb, 0.33, 0.40, head);
    addLamp(b, -1.002, ya, yb, 0.40, 0.48, tail);
  }
}

void addTruck(ObjectBuilder& b) {
  Style body;
  body.albedo = kWhite;
  body.material = {0.0f, 0.3f, 0.0f, 1.0f};
  Style cargo = withAlbedo(body, {0.9f, 0.9f, 0.9f});
  cargo.material[1] = 0.1f;
  Style glass;
  glass.albedo = kGlass;
  glass.material = {0.0f, 0.8f, 0.0f, 0.0f};
  Style dark;
  dark.albedo = kChassis;
  Style tyre;
  tyre.albedo = kTyre;
  const auto box = [&](const Vec3& lo, const Vec3& hi, const Style& s) { addPlate(b, lo, hi, s); };
  box({-0.17, -0.5, 0.13}, {0.0, 0.5, 0.85}, body);     // cab
  box({-1.0, -0.5, 0.28}, {-0.19, 0.5, 1.0}, cargo);    // cargo box
  box({-1.0, -0.4, 0.10}, {-0.05, 0.4, 0.28}, dark);    // chassis
  box({0.0, -0.43, 0.52}, {0.003, 0.43, 0.80}, glass);  // windscreen
  for (const double side : {-1.0, 1.0}) {
    const double ya = side * 0.5, yb = side * 0.503;
    box({-0.11, std::min(ya, yb), 0.55}, {-0.02, std::max(ya, yb), 0.80}, glass);
  }
  for (const double x : {-0.09, -0.72, -0.83})
    for (const double side : {-1.0, 1.0}) {
      const double y0 = side * 0.5, y1 = side * 0.38;
      addWheel(b, x, 0.042, 0.145, std::min(y0, y1), std::max(y0, y1), tyre);
    }
  const Style head = headlampStyle(), tail = taillampStyle();
  for (const double side : {-1.0, 1.0}) {
    const double ya = side * 0.30, yb = side * 0.45;
    addLamp(b, 0.002, ya, yb, 0.20, 0.27, head);
    addLamp(b, -1.002, ya, yb, 0.30, 0.36, tail);
  }
}

}  // namespace

std::vector<std::array<int, 3>> triangulatePolygon(const std::vector<Eigen::Vector2d>& polygon) {
  std::vector<std::array<int, 3>> out;
  std::vector<int> idx;
  idx.reserve(polygon.size());
  for (size_t i = 0; i < polygon.size(); ++i) {
    if (!polygon[i].allFinite()) continue;
    if (idx.empty() || (polygon[i] - polygon[static_cast<size_t>(idx.back())]).norm() > 1e-9)
      idx.push_back(static_cast<int>(i));
  }
  while (idx.size() > 1 &&
         (polygon[static_cast<size_t>(idx.front())] - polygon[static_cast<size_t>(idx.back())])
                 .norm() <= 1e-9)
    idx.pop_back();
  if (idx.size() < 3) return out;

  const auto pt = [&](int i) -> const Eigen::Vector2d& { return polygon[static_cast<size_t>(i)]; };
  double area2 = 0;
  double extent = 0;
  for (size_t i = 0; i < idx.size(); ++i) {
    area2 += cross2(pt(idx[i]), pt(idx[(i + 1) % idx.size()]));
    extent = std::max(extent, (pt(idx[i]) - pt(idx[0])).norm());
  }
  const double eps = 1e-12 * std::max(1.0, extent * extent);
  if (std::abs(area2) <= eps) return out;
  if (area2 < 0) std::reverse(idx.begin(), idx.end());

  while (idx.size() > 3) {
    const size_t m = idx.size();
    bool clipped = false;
    for (size_t k = 0; k < m && !clipped; ++k) {
      const int a = idx[(k + m - 1) % m], b = idx[k], c = idx[(k + 1) % m];
      const double cr = cross2(pt(b) - pt(a), pt(c) - pt(b));
      if (std::abs(cr) <= eps) {  // collinear or a spike: no area to keep
        idx.erase(idx.begin() + static_cast<std::ptrdiff_t>(k));
        clipped = true;
        break;
      }
      if (cr < 0) continue;  // reflex
      bool empty = true;
      for (const int v : idx) {
        if (v == a || v == b || v == c) continue;
        if ((pt(v) - pt(a)).norm() <= 1e-9 || (pt(v) - pt(b)).norm() <= 1e-9 ||
            (pt(v) - pt(c)).norm() <= 1e-9)
          continue;  // the outline touching itself at a corner
        if (pointInTriangle(pt(v), pt(a), pt(b), pt(c), eps)) {
          empty = false;
          break;
        }
      }
      if (!empty) continue;
      out.push_back({a, b, c});
      idx.erase(idx.begin() + static_cast<std::ptrdiff_t>(k));
      clipped = true;
    }
    if (!clipped) {  // not a simple polygon: fan what is left
      for (size_t k = 1; k + 1 < idx.size(); ++k) out.push_back({idx[0], idx[k], idx[k + 1]});
      return out;
    }
  }
  if (std::abs(cross2(pt(idx[1]) - pt(idx[0]), pt(idx[2]) - pt(idx[1]))) > eps)
    out.push_back({idx[0], idx[1], idx[2]});
  return out;
}

std::vector<std::vector<Eigen::Vector3d>> dashPieces(const std::vector<Eigen::Vector3d>& line_in,
                                                     double dash_m, double gap_m) {
  std::vector<std::vector<Eigen::Vector3d>> out;
  const std::vector<Eigen::Vector3d> line = dedupe(line_in);
  if (line.size() < 2 || !(dash_m > 0)) return out;
  if (!(gap_m > 0)) {
    out.push_back(line);
    return out;
  }
  std::vector<double> cum(line.size(), 0.0);
  for (size_t i = 1; i < line.size(); ++i) cum[i] = cum[i - 1] + (line[i] - line[i - 1]).norm();
  const double total = cum.back();
  const auto pointAt = [&](double s, size_t& seg) {
    while (seg + 2 < line.size() && cum[seg + 1] < s) ++seg;
    const double len = cum[seg + 1] - cum[seg];
    const double t = len > 0 ? std::clamp((s - cum[seg]) / len, 0.0, 1.0) : 0.0;
    return Eigen::Vector3d(line[seg] + t * (line[seg + 1] - line[seg]));
  };
  size_t seg = 0;
  const double period = dash_m + gap_m;
  for (long k = 0;; ++k) {
    const double s0 = static_cast<double>(k) * period;
    if (s0 >= total) break;
    const double s1 = std::min(s0 + dash_m, total);
    if (s1 - s0 < 1e-3) break;
    std::vector<Eigen::Vector3d> piece;
    piece.push_back(pointAt(s0, seg));
    size_t s = seg;
    for (size_t i = seg + 1; i < line.size() && cum[i] < s1; ++i)
      if (cum[i] > s0) piece.push_back(line[i]);
    piece.push_back(pointAt(s1, s));
    out.push_back(std::move(piece));
  }
  return out;
}

namespace {

// Seeded streams of the marking wear (ours), apart from everything else drawn from the seed.
constexpr std::uint32_t kStreamMissingPaint = 0x3A11F00Du;
constexpr std::uint32_t kStreamPatches = 0x9A7C4E5u;

double uniformIn(std::mt19937& rng, double a, double b) {
  return a + (b - a) * (static_cast<double>(rng()) / 4294967296.0);
}

/// The part of a polyline between arc lengths s0 and s1.
std::vector<Eigen::Vector3d> subLine(const std::vector<Eigen::Vector3d>& line,
                                     const std::vector<double>& cum, double s0, double s1) {
  std::vector<Eigen::Vector3d> out;
  const auto at = [&](double s) {
    size_t i = 0;
    while (i + 2 < line.size() && cum[i + 1] < s) ++i;
    const double len = cum[i + 1] - cum[i];
    const double t = len > 0 ? std::clamp((s - cum[i]) / len, 0.0, 1.0) : 0.0;
    return Eigen::Vector3d(line[i] + t * (line[i + 1] - line[i]));
  };
  out.push_back(at(s0));
  for (size_t i = 1; i + 1 < line.size(); ++i)
    if (cum[i] > s0 && cum[i] < s1) out.push_back(line[i]);
  out.push_back(at(s1));
  return out;
}

/// Painted pieces of one marking line with `missing` of them left out: each dash is kept or
/// dropped; a solid line is cut into pieces of 3-10 m first. missing 0 leaves pieces as they are.
std::vector<std::vector<Eigen::Vector3d>> paintedPieces(
    std::vector<std::vector<Eigen::Vector3d>> pieces, bool dashed, double missing,
    std::mt19937& rng) {
  if (!(missing > 0)) return pieces;
  if (!dashed) {
    std::vector<std::vector<Eigen::Vector3d>> cut;
    for (const auto& line : pieces) {
      if (line.size() < 2) continue;
      std::vector<double> cum(line.size(), 0.0);
      for (size_t i = 1; i < line.size(); ++i) cum[i] = cum[i - 1] + (line[i] - line[i - 1]).norm();
      for (double s = 0; s < cum.back();) {
        const double e = std::min(cum.back(), s + uniformIn(rng, 3.0, 10.0));
        cut.push_back(subLine(line, cum, s, e));
        s = e;
      }
    }
    pieces = std::move(cut);
  }
  std::vector<std::vector<Eigen::Vector3d>> kept;
  for (auto& piece : pieces)
    if (uniformIn(rng, 0.0, 1.0) >= missing) kept.push_back(std::move(piece));
  return kept;
}

/// Patched asphalt: per lane, about per_km rectangles per km (seeded), 1.5-8 m long, 0.8 m to
/// 1.2 lane widths wide, up to 0.6 lane widths off its centre (so some cross the lines), darker
/// (x 0.55-0.85) or lighter (x 1.3-1.8) than the road.
void addPatches(MeshBuilder& mb, const sim::RoadNetwork& net, double per_km, const sim::Rgb& road,
                std::uint32_t seed) {
  if (!(per_km > 0)) return;
  std::mt19937 rng(seed ^ kStreamPatches);
  for (const auto& lane : net.lanes) {
    if (lane.shape.size() < 2) continue;
    std::vector<double> cum(lane.shape.size(), 0.0);
    for (size_t i = 1; i < lane.shape.size(); ++i)
      cum[i] = cum[i - 1] + (lane.shape[i] - lane.shape[i - 1]).head<2>().norm();
    const double expected = per_km * cum.back() / 1000.0;
    const int n = static_cast<int>(std::floor(expected + uniformIn(rng, 0.0, 1.0)));
    for (int k = 0; k < n; ++k) {
      const double s = uniformIn(rng, 0.0, cum.back());
      const double len = uniformIn(rng, 1.5, 8.0);
      const double width = uniformIn(rng, 0.8, 1.2 * lane.width_m);
      const double off = uniformIn(rng, -0.6, 0.6) * lane.width_m;
      const bool darker = uniformIn(rng, 0.0, 1.0) < 0.5;
      const double f = darker ? uniformIn(rng, 0.55, 0.85) : uniformIn(rng, 1.3, 1.8);
      const auto mid =
          subLine(lane.shape, cum, std::max(0.0, s - 0.01), std::min(cum.back(), s + 0.01));
      Eigen::Vector2d t = (mid.back() - mid.front()).head<2>();
      if (t.norm() < 1e-9) continue;
      t.normalize();
      const Eigen::Vector2d l(-t.y(), t.x());
      const Eigen::Vector3d c = mid.front();
      std::vector<Eigen::Vector3d> outline;
      for (const auto& [a, b] : std::vector<std::pair<double, double>>{
               {-0.5, -0.5}, {0.5, -0.5}, {0.5, 0.5}, {-0.5, 0.5}}) {
        Eigen::Vector3d p = c;
        p.head<2>() += a * len * t + (off + b * width) * l;
        outline.push_back(p);
      }
      sim::Rgb colour;
      for (size_t i = 0; i < 3; ++i) colour[i] = static_cast<float>(std::min(1.0, road[i] * f));
      mb.addPolygon(outline, colour);
    }
  }
}

sim::Rgb mixRgb(const sim::Rgb& a, const sim::Rgb& b, double t) {
  sim::Rgb out;
  for (size_t k = 0; k < 3; ++k) out[k] = static_cast<float>((1 - t) * a[k] + t * b[k]);
  return out;
}

}  // namespace

SceneMesh buildSceneMesh(const sim::RoadNetwork& net, const sim::MarkingStyle& style,
                         const SurfaceAlbedo& albedo_in, double ground_margin_m,
                         std::uint32_t seed) {
  if (!(ground_margin_m >= 0)) throw std::invalid_argument("buildSceneMesh: negative margin");
  // Bounding box of everything drawn.
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  const auto grow = [&](const std::vector<Eigen::Vector3d>& pts) {
    for (const auto& p : pts) {
      if (!p.allFinite()) continue;
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  };
  for (const auto& l : net.lanes) grow(l.shape);
  for (const auto& j : net.junctions) grow(j.shape);
  for (const auto& b : net.boundaries) grow(b.polyline);
  if (!(lo.x() <= hi.x())) lo = hi = Eigen::Vector3d::Zero();
  const Eigen::Vector3d origin((lo.x() + hi.x()) / 2, (lo.y() + hi.y()) / 2, 0.0);

  SurfaceAlbedo albedo = albedo_in;
  if (style.road_albedo) albedo.asphalt = *style.road_albedo;
  std::mt19937 missing_rng(seed ^ kStreamMissingPaint);
  MeshBuilder mb(origin);
  for (const auto& b : net.boundaries) {
    sim::Rgb colour = style.colour;
    bool dashed = false;
    switch (b.type) {
      case sim::MarkingType::kNone:
        continue;
      case sim::MarkingType::kSolid:
        break;
      case sim::MarkingType::kDashed:
        dashed = true;
        break;
      case sim::MarkingType::kCentre:
        colour = style.centre_colour;
        dashed = style.centre_dashed;
        break;
    }
    const double half = style.line_width_m / 2;
    if (style.fade > 0) colour = mixRgb(colour, albedo.asphalt, std::min(style.fade, 1.0));
    // A double centre line: two stripes double_gap_m apart (clear), centred on the boundary.
    std::vector<double> offsets = {0.0};
    if (b.type == sim::MarkingType::kCentre && style.double_centre)
      offsets = {style.double_gap_m / 2 + half, -(style.double_gap_m / 2 + half)};
    const auto pieces = dashed ? dashPieces(b.polyline, style.dash_length_m, style.gap_length_m)
                               : std::vector<std::vector<Eigen::Vector3d>>{b.polyline};
    for (const auto& piece : paintedPieces(pieces, dashed, style.missing, missing_rng)) {
      for (const double off : offsets)
        mb.addStrip(off == 0.0 ? piece : sim::offsetPolyline(piece, off), half, colour, true);
    }
  }
  const IndexRange markings = mb.closeRange();
  for (const auto& l : net.lanes) mb.addStrip(l.shape, l.width_m / 2, albedo.asphalt, false);
  for (const auto& j : net.junctions) mb.addPolygon(j.shape, albedo.asphalt);
  const IndexRange asphalt = mb.closeRange();
  const Eigen::Vector2d margin = Eigen::Vector2d::Constant(ground_margin_m);
  mb.addGrid(lo.head<2>() - margin, hi.head<2>() + margin, lo.z() - kGroundDropM, albedo.ground);
  const IndexRange ground = mb.closeRange();
  addPatches(mb, net, style.patches_per_km, albedo.asphalt, seed);
  const IndexRange patches = mb.closeRange();

  SceneMesh mesh = std::move(mb.mesh());
  mesh.origin = origin;
  mesh.markings = markings;
  mesh.asphalt = asphalt;
  mesh.ground = ground;
  mesh.patches = patches;
  return mesh;
}

void appendShoulders(SceneMesh& mesh, const std::vector<sim::RoadsideStrip>& strips,
                     const sim::Rgb& albedo) {
  MeshBuilder mb(mesh.origin);
  mb.mesh() = std::move(mesh);
  mb.closeRange();  // start a new range after what the mesh holds
  for (const auto& st : strips) {
    if (st.left_m.size() < 2 || st.right_m.size() != st.left_m.size()) continue;
    for (size_t i = 0; i + 1 < st.left_m.size(); ++i)
      mb.addPolygon({st.left_m[i], st.right_m[i], st.right_m[i + 1], st.left_m[i + 1]}, albedo);
  }
  const IndexRange shoulders = mb.closeRange();
  mesh = std::move(mb.mesh());
  mesh.shoulders = shoulders;
}

WorldMesh buildWorldMesh(const sim::Scenery& scenery, const std::vector<sim::SignInstance>& signs,
                         const Eigen::Vector3d& origin,
                         const std::vector<Eigen::Vector3d>& ground_points) {
  enum Category : std::uint8_t { kCaster, kOther, kFace };
  WorldMesh m;
  m.origin = origin;
  std::vector<std::uint32_t> flat;     // triangles as built
  std::vector<std::uint8_t> category;  // per triangle
  ObjectBuilder b(origin, m.vertices, flat);
  const auto mark = [&](Category c) { category.resize(flat.size() / 3, c); };
  // Sign faces go to their own buffers first and are appended last.
  std::vector<ObjectVertex> face_vertices;
  std::vector<std::uint32_t> face_indices;
  for (const auto& sign : signs) {
    // One layer per class and wear; unworn signs of a class share the catalog picture.
    const sim::SignWear wear = sign.wear.any() ? sign.wear : sim::SignWear{};
    size_t k = 0;
    while (k < m.sign_classes.size() &&
           !(m.sign_classes[k] == sign.class_id && m.sign_wear[k] == wear))
      ++k;
    if (k == m.sign_classes.size()) {
      m.sign_classes.push_back(sign.class_id);
      m.sign_wear.push_back(wear);
    }
    const float layer = static_cast<float>(k);
    addSign(b, sign, layer, ground_points, face_vertices, face_indices, origin,
            [&](bool caster) { mark(caster ? kCaster : kOther); });
  }
  std::uint32_t salt = 1;
  for (const auto& o : scenery.objects) {
    ++salt;
    if (!o.base_m.allFinite() || !std::isfinite(o.yaw_rad) || !finitePositive(o.height_m)) continue;
    const Vec3 ax(std::cos(o.yaw_rad), std::sin(o.yaw_rad), 0.0);
    const Vec3 ay(-ax.y(), ax.x(), 0.0);
    switch (o.kind) {
      case sim::SceneryObject::Kind::kBuilding:
        if (finitePositive(o.length_m) && finitePositive(o.width_m)) addBuilding(b, o, ax, ay);
        break;
      case sim::SceneryObject::Kind::kTree:
        addTree(b, o, ax, ay, salt);
        break;
      case sim::SceneryObject::Kind::kPole:
        addPole(b, o, ax, ay);
        break;
      case sim::SceneryObject::Kind::kStreetLamp:
        addStreetLamp(b, o, ax, ay, m.lamps);
        break;
    }
    mark(kCaster);
  }
  for (const auto& strip : scenery.strips) addStrip(b, strip);
  mark(kOther);

  std::vector<TunnelFrame> frames;
  for (const auto& t : scenery.tunnels) {
    const bool ok = finitePositive(t.half_width_m) && finitePositive(t.height_m);
    frames.push_back(ok ? tunnelFrame(t) : TunnelFrame{});
  }
  const size_t ceilings_first = flat.size();
  for (size_t k = 0; k < frames.size(); ++k)
    if (frames[k].centre.size() >= 2) addTunnelCeiling(b, scenery.tunnels[k], frames[k]);
  const std::vector<std::uint32_t> ceilings(
      flat.begin() + static_cast<std::ptrdiff_t>(ceilings_first), flat.end());
  mark(kCaster);
  for (size_t k = 0; k < frames.size(); ++k)
    if (frames[k].centre.size() >= 2) addTunnelShell(b, scenery.tunnels[k], frames[k], m.lamps);
  mark(kCaster);

  const std::uint32_t base = static_cast<std::uint32_t>(m.vertices.size());
  m.vertices.insert(m.vertices.end(), face_vertices.begin(), face_vertices.end());
  for (const auto i : face_indices) flat.push_back(base + i);
  mark(kFace);

  // Group the triangles by cell and category (stable: build order within a group).
  struct Key {
    std::int64_t cx, cy;
    std::uint8_t cat;
    std::uint32_t tri;
  };
  std::vector<Key> keys;
  keys.reserve(category.size());
  for (std::uint32_t t = 0; t < category.size(); ++t) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) {
      const auto& p = m.vertices[flat[3 * t + static_cast<std::uint32_t>(k)]].position;
      c += Eigen::Vector3d(p[0], p[1], p[2]) / 3.0;
    }
    keys.push_back({static_cast<std::int64_t>(std::floor(c.x() / kWorldChunkM)),
                    static_cast<std::int64_t>(std::floor(c.y() / kWorldChunkM)), category[t], t});
  }
  std::stable_sort(keys.begin(), keys.end(), [](const Key& a, const Key& b) {
    if (a.cx != b.cx) return a.cx < b.cx;
    if (a.cy != b.cy) return a.cy < b.cy;
    return a.cat < b.cat;
  });
  m.indices.reserve(flat.size() + ceilings.size());
  for (size_t k = 0; k < keys.size();) {
    WorldChunk chunk;
    chunk.lo = {std::numeric_limits<float>::infinity(), std::numeric_limits<float>::infinity(),
                std::numeric_limits<float>::infinity()};
    chunk.hi = {-chunk.lo[0], -chunk.lo[1], -chunk.lo[2]};
    IndexRange* ranges[3] = {&chunk.casters, &chunk.others, &chunk.faces};
    for (auto* r : ranges) r->first = static_cast<std::uint32_t>(m.indices.size());
    const size_t start = k;
    for (; k < keys.size() && keys[k].cx == keys[start].cx && keys[k].cy == keys[start].cy; ++k) {
      for (int v = 0; v < 3; ++v) {
        const std::uint32_t vi = flat[3 * keys[k].tri + static_cast<std::uint32_t>(v)];
        m.indices.push_back(vi);
        for (int d = 0; d < 3; ++d) {
          chunk.lo[static_cast<size_t>(d)] = std::min(
              chunk.lo[static_cast<size_t>(d)], m.vertices[vi].position[static_cast<size_t>(d)]);
          chunk.hi[static_cast<size_t>(d)] = std::max(
              chunk.hi[static_cast<size_t>(d)], m.vertices[vi].position[static_cast<size_t>(d)]);
        }
      }
      IndexRange& r = *ranges[keys[k].cat];
      r.count += 3;
      for (int later = keys[k].cat + 1; later < 3; ++later) ranges[later]->first += 3;
    }
    m.chunks.push_back(chunk);
  }
  m.tunnel_ceilings.first = static_cast<std::uint32_t>(m.indices.size());
  m.tunnel_ceilings.count = static_cast<std::uint32_t>(ceilings.size());
  m.indices.insert(m.indices.end(), ceilings.begin(), ceilings.end());
  return m;
}

VehicleMeshes buildVehicleMeshes() {
  VehicleMeshes v;
  ObjectBuilder b(Eigen::Vector3d::Zero(), v.vertices, v.indices);
  addCar(b);
  v.car = rangeBetween(0, b.indexCount());
  addTruck(b);
  v.truck = rangeBetween(v.car.count, b.indexCount());
  Style s;
  std::uint32_t first = b.indexCount();
  addPlate(b, Vec3(-1.0, -0.5, 0.13), Vec3(0.0, 0.5, 0.58), s);      // car body
  addPlate(b, Vec3(-0.84, -0.42, 0.56), Vec3(-0.32, 0.42, 1.0), s);  // greenhouse
  v.car_shadow = rangeBetween(first, b.indexCount());
  first = b.indexCount();
  addPlate(b, Vec3(-0.17, -0.5, 0.13), Vec3(0.0, 0.5, 0.85), s);   // cab
  addPlate(b, Vec3(-1.0, -0.5, 0.28), Vec3(-0.19, 0.5, 1.0), s);   // cargo box
  addPlate(b, Vec3(-1.0, -0.4, 0.10), Vec3(-0.05, 0.4, 0.28), s);  // chassis
  v.truck_shadow = rangeBetween(first, b.indexCount());
  return v;
}

}  // namespace ades::renderer
