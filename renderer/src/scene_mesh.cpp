#include "ades/renderer/scene_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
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

SceneMesh buildSceneMesh(const sim::RoadNetwork& net, const sim::MarkingStyle& style,
                         const SurfaceAlbedo& albedo, double ground_margin_m) {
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
    if (dashed) {
      for (const auto& piece : dashPieces(b.polyline, style.dash_length_m, style.gap_length_m))
        mb.addStrip(piece, half, colour, true);
    } else {
      mb.addStrip(b.polyline, half, colour, true);
    }
  }
  const IndexRange markings = mb.closeRange();
  for (const auto& l : net.lanes) mb.addStrip(l.shape, l.width_m / 2, albedo.asphalt, false);
  for (const auto& j : net.junctions) mb.addPolygon(j.shape, albedo.asphalt);
  const IndexRange asphalt = mb.closeRange();
  const Eigen::Vector2d margin = Eigen::Vector2d::Constant(ground_margin_m);
  mb.addGrid(lo.head<2>() - margin, hi.head<2>() + margin, lo.z() - kGroundDropM, albedo.ground);
  const IndexRange ground = mb.closeRange();

  SceneMesh mesh = std::move(mb.mesh());
  mesh.origin = origin;
  mesh.markings = markings;
  mesh.asphalt = asphalt;
  mesh.ground = ground;
  return mesh;
}

}  // namespace ades::renderer
