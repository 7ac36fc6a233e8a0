#include "ades/sim/world_builder.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace ades::sim {
namespace {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;

constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();

// Cross-section of the roadside, measured outward from the road's outer edge.
constexpr double kCurbWidth_m = 0.15;                         ///< m, curb strip at the road edge
constexpr double kSidewalkWidth_m = 2.5;                      ///< m, sidewalk beyond the curb
constexpr double kVerge_m = kCurbWidth_m + kSidewalkWidth_m;  ///< m, road edge to sidewalk's back
constexpr double kStationStep_m = 5.0;  ///< m, resampling step of roadside borders
constexpr double kLampArm_m = 1.5;      ///< m, reach of a street lamp's arm over the road

// Signs.
constexpr double kSignJunctionClear_m = 15.0;  ///< m, no scattered sign closer to an edge end
constexpr double kSignFrontZone_m = 12.0;      ///< m, kept clear of scenery in front of a face

// Clearances of scenery footprints (m) beyond a lane's half width and from junction outlines.
constexpr double kBuildingLaneClear_m = kVerge_m + 0.5;  ///< never on any sidewalk
constexpr double kTreeLaneClear_m = kVerge_m + 0.25;     ///< crowns stay off the sidewalks
constexpr double kPostLaneClear_m = 0.2;                 ///< lamp and pole posts on the sidewalk
constexpr double kBuildingJunctionClear_m = kVerge_m + 0.5;
constexpr double kTreeJunctionClear_m = 1.0;
constexpr double kPostJunctionClear_m = 0.3;
constexpr double kObjectGap_m = 0.3;             ///< m, between any two scenery footprints
constexpr double kTunnelObjectClear_m = 15.0;    ///< m, beyond a tunnel's wall, kept free
constexpr double kTunnelWallBeyondRoad_m = 1.5;  ///< m, road's outer edge to the tunnel wall

// Random streams, one per kind of choice, so that e.g. the tree density does not move buildings.
constexpr std::uint32_t kStreamScatter = 0x5C47u;
constexpr std::uint32_t kStreamBuildings = 0xB01Du;
constexpr std::uint32_t kStreamTrees = 0x72EEu;
constexpr std::uint32_t kStreamPoles = 0x9013u;
// Streams of the sign-wear keys, apart from the ones above so that scenarios without those keys
// place exactly the signs and scenery they always did.
constexpr std::uint32_t kStreamScatterWear = 0x5C48A3u;   ///< scattered signs' size and wear
constexpr std::uint32_t kStreamSignWearSeed = 0x3EA21Du;  ///< per-sign grime/sticker seeds

/// Portable uniform draws from std::mt19937 (std:: distributions differ between libraries).
class Random {
 public:
  Random(std::uint32_t seed, std::uint32_t stream) {
    std::seed_seq seq{seed, stream};
    rng_.seed(seq);
  }
  double uniform() { return static_cast<double>(rng_()) / 4294967296.0; }  ///< [0, 1)
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  bool chance(double p) { return uniform() < p; }
  std::size_t index(std::size_t n) {
    return std::min(n - 1, static_cast<std::size_t>(uniform() * static_cast<double>(n)));
  }
  double in(const UniformRange& r) { return uniform(r.min, r.max); }
  int in(const IntRange& r) {
    return r.min + static_cast<int>(index(static_cast<std::size_t>(r.max - r.min + 1)));
  }
  std::uint32_t bits() { return rng_(); }

 private:
  std::mt19937 rng_;
};

Vec2 leftOf(const Vec2& t) {
  return Vec2(-t.y(), t.x());
}

std::string formatNumber(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// ---------------------------------------------------------------------------------------------
// Polylines

/// A point on a polyline with the unit direction there.
struct Station {
  Vec3 point = Vec3::Zero();
  Vec2 tangent = Vec2(1, 0);
};

/// Arc-length access to a polyline (lengths in the ground plane).
class Path {
 public:
  explicit Path(std::vector<Vec3> pts) : pts_(std::move(pts)) {
    cum_.push_back(0.0);
    for (std::size_t i = 0; i + 1 < pts_.size(); ++i) {
      cum_.push_back(cum_.back() + (pts_[i + 1] - pts_[i]).head<2>().norm());
    }
  }
  double length() const { return cum_.back(); }
  const std::vector<Vec3>& points() const { return pts_; }

  /// Point and direction at arc length s (clamped to the path).
  Station at(double s) const {
    Station st;
    if (pts_.empty()) return st;
    if (pts_.size() == 1) {
      st.point = pts_[0];
      return st;
    }
    s = std::clamp(s, 0.0, length());
    std::size_t i =
        static_cast<std::size_t>(std::upper_bound(cum_.begin(), cum_.end(), s) - cum_.begin());
    i = std::clamp<std::size_t>(i, 1, pts_.size() - 1) - 1;
    // Skip zero-length segments for the direction.
    std::size_t j = i;
    while (j + 1 < pts_.size() && cum_[j + 1] - cum_[j] < 1e-9) ++j;
    if (j + 1 >= pts_.size()) {
      j = i;
      while (j > 0 && cum_[j + 1] - cum_[j] < 1e-9) --j;
    }
    const double seg = cum_[i + 1] - cum_[i];
    const double f = seg > 1e-9 ? (s - cum_[i]) / seg : 0.0;
    st.point = pts_[i] + (pts_[i + 1] - pts_[i]) * f;
    const Vec2 d = (pts_[j + 1] - pts_[j]).head<2>();
    if (d.norm() > 1e-12) st.tangent = d.normalized();
    return st;
  }

  /// Arc length of the point of the path nearest to p.
  double project(const Vec2& p, double* distance = nullptr) const {
    double best = kInf, best_s = 0.0;
    for (std::size_t i = 0; i + 1 < pts_.size(); ++i) {
      const Vec2 a = pts_[i].head<2>(), b = pts_[i + 1].head<2>();
      const Vec2 ab = b - a;
      const double len2 = ab.squaredNorm();
      const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
      const double d = (a + t * ab - p).norm();
      if (d < best) {
        best = d;
        best_s = cum_[i] + t * (cum_[i + 1] - cum_[i]);
      }
    }
    if (pts_.size() == 1) best = (pts_[0].head<2>() - p).norm();
    if (distance != nullptr) *distance = best;
    return best_s;
  }

  /// Stations at most step apart that include every vertex; the direction at a vertex is the
  /// mean of its two segments'.
  std::vector<Station> resample(double step) const {
    std::vector<Station> out;
    for (std::size_t i = 0; i + 1 < pts_.size(); ++i) {
      const double seg = cum_[i + 1] - cum_[i];
      if (seg < 1e-9) continue;
      const int n = std::max(1, static_cast<int>(std::ceil(seg / step)));
      const Vec2 t = (pts_[i + 1] - pts_[i]).head<2>() / seg;
      for (int k = 0; k < n; ++k) {
        Station st;
        st.point = pts_[i] + (pts_[i + 1] - pts_[i]) * (static_cast<double>(k) / n);
        st.tangent = t;
        if (k == 0 && !out.empty()) {
          const Vec2 m = out.back().tangent + t;  // out.back() is the previous segment's
          if (m.norm() > 1e-9) st.tangent = m.normalized();
        }
        out.push_back(st);
      }
    }
    if (!out.empty()) {
      Station last;
      last.point = pts_.back();
      last.tangent = out.back().tangent;
      // The previous segment's own direction, not a vertex mean.
      for (std::size_t i = pts_.size() - 1; i > 0; --i) {
        const Vec2 d = (pts_[i] - pts_[i - 1]).head<2>();
        if (d.norm() > 1e-9) {
          last.tangent = d.normalized();
          break;
        }
      }
      out.push_back(last);
    }
    return out;
  }

 private:
  std::vector<Vec3> pts_;
  std::vector<double> cum_;
};

// ---------------------------------------------------------------------------------------------
// 2D geometry of footprints

double cross(const Vec2& a, const Vec2& b) {
  return a.x() * b.y() - a.y() * b.x();
}

double pointSegment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

bool segmentsIntersect(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a);
  const double d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
  return ((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0));
}

double segmentSegment(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  if (segmentsIntersect(a, b, c, d)) return 0.0;
  return std::min(
      {pointSegment(a, c, d), pointSegment(b, c, d), pointSegment(c, a, b), pointSegment(d, a, b)});
}

bool insidePolygon(const Vec2& p, const std::vector<Vec2>& poly) {
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Vec2& a = poly[i];
    const Vec2& b = poly[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) {
      in = !in;
    }
  }
  return in;
}

/// An axis-aligned bounding box.
struct Aabb {
  Vec2 lo = Vec2(kInf, kInf);
  Vec2 hi = Vec2(-kInf, -kInf);
  void add(const Vec2& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  Aabb grown(double m) const { return {lo - Vec2(m, m), hi + Vec2(m, m)}; }
  bool overlaps(const Aabb& o) const {
    return lo.x() <= o.hi.x() && o.lo.x() <= hi.x() && lo.y() <= o.hi.y() && o.lo.y() <= hi.y();
  }
};

/// A closed convex polygon (a footprint: an oriented box or a quad of a strip).
struct Footprint {
  std::vector<Vec2> corners;  ///< counter-clockwise or clockwise, not closed
  Aabb box;

  static Footprint orientedBox(const Vec2& c, double yaw, double half_length, double half_width) {
    const Vec2 u(std::cos(yaw), std::sin(yaw));
    const Vec2 v = leftOf(u);
    Footprint f;
    f.corners = {c + u * half_length + v * half_width, c - u * half_length + v * half_width,
                 c - u * half_length - v * half_width, c + u * half_length - v * half_width};
    for (const Vec2& p : f.corners) f.box.add(p);
    return f;
  }
  static Footprint polygon(std::vector<Vec2> pts) {
    Footprint f;
    f.corners = std::move(pts);
    for (const Vec2& p : f.corners) f.box.add(p);
    return f;
  }

  Vec2 centroid() const {
    Vec2 c = Vec2::Zero();
    for (const Vec2& p : corners) c += p;
    return c / static_cast<double>(corners.size());
  }
  /// Scaled about its centroid.
  Footprint shrunk(double factor) const {
    const Vec2 c = centroid();
    std::vector<Vec2> pts;
    for (const Vec2& p : corners) pts.push_back(c + (p - c) * factor);
    return polygon(std::move(pts));
  }
  bool contains(const Vec2& p) const { return insidePolygon(p, corners); }

  /// Distance to a segment; 0 when it touches or crosses the footprint.
  double distanceTo(const Vec2& a, const Vec2& b) const {
    if (contains(a) || contains(b)) return 0.0;
    double best = kInf;
    for (std::size_t i = 0; i < corners.size(); ++i) {
      best = std::min(best, segmentSegment(corners[i], corners[(i + 1) % corners.size()], a, b));
    }
    return best;
  }
  /// Distance to a closed polygon; 0 when they overlap.
  double distanceTo(const std::vector<Vec2>& poly) const {
    for (const Vec2& p : corners) {
      if (insidePolygon(p, poly)) return 0.0;
    }
    for (const Vec2& p : poly) {
      if (contains(p)) return 0.0;
    }
    double best = kInf;
    for (std::size_t i = 0; i < poly.size(); ++i) {
      best = std::min(best, distanceTo(poly[i], poly[(i + 1) % poly.size()]));
    }
    return best;
  }
  /// True when the two convex footprints are closer than gap (separating axis test).
  bool overlaps(const Footprint& o, double gap) const {
    if (!box.grown(gap).overlaps(o.box)) return false;
    for (const Footprint* f : {this, &o}) {
      for (std::size_t i = 0; i < f->corners.size(); ++i) {
        const Vec2 e = f->corners[(i + 1) % f->corners.size()] - f->corners[i];
        if (e.norm() < 1e-12) continue;
        const Vec2 n = leftOf(e).normalized();
        double a_lo = kInf, a_hi = -kInf, b_lo = kInf, b_hi = -kInf;
        for (const Vec2& p : corners) {
          a_lo = std::min(a_lo, n.dot(p));
          a_hi = std::max(a_hi, n.dot(p));
        }
        for (const Vec2& p : o.corners) {
          b_lo = std::min(b_lo, n.dot(p));
          b_hi = std::max(b_hi, n.dot(p));
        }
        if (a_hi + gap <= b_lo || b_hi + gap <= a_lo) return false;
      }
    }
    return true;
  }
};

/// A uniform grid over items with bounding boxes, for neighbourhood queries.
class Grid {
 public:
  explicit Grid(double cell_m) : cell_(cell_m) {}
  void insert(const Aabb& box, int item) {
    forCells(box, [&](std::int64_t key) { cells_[key].push_back(item); });
  }
  /// Items whose cells meet box (with repeats removed).
  std::vector<int> query(const Aabb& box) const {
    std::vector<int> out;
    forCells(box, [&](std::int64_t key) {
      const auto it = cells_.find(key);
      if (it != cells_.end()) out.insert(out.end(), it->second.begin(), it->second.end());
    });
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }

 private:
  template <typename F>
  void forCells(const Aabb& box, F f) const {
    const auto ix0 = static_cast<std::int64_t>(std::floor(box.lo.x() / cell_));
    const auto ix1 = static_cast<std::int64_t>(std::floor(box.hi.x() / cell_));
    const auto iy0 = static_cast<std::int64_t>(std::floor(box.lo.y() / cell_));
    const auto iy1 = static_cast<std::int64_t>(std::floor(box.hi.y() / cell_));
    for (std::int64_t ix = ix0; ix <= ix1; ++ix) {
      for (std::int64_t iy = iy0; iy <= iy1; ++iy) f(ix * 73856093 ^ iy * 19349663);
    }
  }
  double cell_;
  std::unordered_map<std::int64_t, std::vector<int>> cells_;
};

// ---------------------------------------------------------------------------------------------
// The road network

const LaneGeometry& laneOf(const RoadNetwork& net, const EdgeGeometry& e, std::size_t k) {
  return net.lanes.at(static_cast<std::size_t>(e.lanes.at(k)));
}

/// Lane 0's centreline: defines an edge's length and positions along it.
Path edgePath(const RoadNetwork& net, const EdgeGeometry& e) {
  return Path(laneOf(net, e, 0).shape);
}

/// The road across one point of an edge: lane 0's centre and the offsets (m, left positive,
/// along `left`) of the road's two outer edges.
struct CrossSection {
  Vec3 centre = Vec3::Zero();  ///< m, lane 0's centreline
  Vec2 tangent = Vec2(1, 0);   ///< driving direction
  Vec2 left = Vec2(0, 1);
  double right_m = 0.0;  ///< offset of the right outer edge (lane 0's right border), < 0
  double left_m = 0.0;   ///< offset of the far outer edge (opposite edge's right border), > 0

  Vec3 at(double offset_m) const {
    Vec3 p = centre;
    p.head<2>() += left * offset_m;
    return p;
  }
  double heading() const { return std::atan2(tangent.y(), tangent.x()); }
};

CrossSection crossSection(const RoadNetwork& net, const EdgeGeometry& e, const Path& path,
                          double s) {
  const Station st = path.at(s);
  CrossSection cs;
  cs.centre = st.point;
  cs.tangent = st.tangent;
  cs.left = leftOf(st.tangent);
  const LaneGeometry& l0 = laneOf(net, e, 0);
  cs.right_m = -l0.width_m / 2;
  double own_left = l0.width_m / 2;
  for (std::size_t k = 1; k < e.lanes.size(); ++k) own_left += laneOf(net, e, k).width_m;
  cs.left_m = own_left;
  const EdgeGeometry* opp = e.opposite_edge.empty() ? nullptr : net.findEdge(e.opposite_edge);
  if (opp != nullptr && !opp->lanes.empty()) {
    const LaneGeometry& o0 = laneOf(net, *opp, 0);
    const Path border(offsetPolyline(o0.shape, -o0.width_m / 2));
    const Station q = border.at(border.project(cs.centre.head<2>()));
    const double d = (q.point - cs.centre).head<2>().dot(cs.left);
    if (d > own_left - 1e-6) cs.left_m = d;
  }
  return cs;
}

/// "a, b, c, ..." of the first edge ids, for error messages.
std::string someEdges(const RoadNetwork& net) {
  std::string out;
  for (std::size_t i = 0; i < net.edges.size() && i < 6; ++i) {
    out += (i == 0 ? "" : ", ") + net.edges[i].id;
  }
  return out + (net.edges.size() > 6 ? ", ..." : "");
}

/// The edge an error-checked item refers to.
const EdgeGeometry& requireEdge(const RoadNetwork& net, const Scenario& sc, const std::string& id,
                                int line, int column, const std::string& field) {
  const EdgeGeometry* e = net.findEdge(id);
  if (e == nullptr || e->lanes.empty()) {
    throw ScenarioError(
        sc.source_file, line, column, field,
        "unknown edge '" + id + "'; expected an edge of the network such as: " + someEdges(net));
  }
  return *e;
}

std::string lengthLimit(double length_m) {
  return "expected a number <= the edge's length (" + formatNumber(length_m) + " m)";
}

/// A tunnel's shell; nullopt (or a ScenarioError when `report`) for a bad edge or range.
std::optional<TunnelGeometry> tunnelGeometry(const RoadNetwork& net, const Scenario& sc,
                                             std::size_t i, bool report) {
  const TunnelSpec& t = sc.tunnels[i];
  const std::string field = "tunnels[" + std::to_string(i) + "]";
  const EdgeGeometry* e = net.findEdge(t.edge_id);
  if (e == nullptr || e->lanes.empty()) {
    if (report) requireEdge(net, sc, t.edge_id, t.line, t.column, field + ".edge");
    return std::nullopt;
  }
  const Path path = edgePath(net, *e);
  const double len = path.length();
  if (t.start_m > len || t.end_m > len || t.end_m <= t.start_m) {
    if (report) {
      throw ScenarioError(sc.source_file, t.line, t.column,
                          field + (t.start_m > len ? ".start_m" : ".end_m"), lengthLimit(len));
    }
    return std::nullopt;
  }
  TunnelGeometry g;
  double half = 0.0;
  const int n = std::max(1, static_cast<int>(std::ceil((t.end_m - t.start_m) / kStationStep_m)));
  for (int k = 0; k <= n; ++k) {
    const double s = t.start_m + (t.end_m - t.start_m) * k / n;
    const CrossSection cs = crossSection(net, *e, path, s);
    g.centre_m.push_back(cs.at((cs.right_m + cs.left_m) / 2));
    half = std::max(half, (cs.left_m - cs.right_m) / 2);
  }
  g.half_width_m = half + kTunnelWallBeyondRoad_m;
  return g;
}

/// Distance from a footprint to a polyline.
double distanceToPolyline(const Footprint& f, const std::vector<Vec3>& line) {
  double best = kInf;
  for (std::size_t i = 0; i + 1 < line.size(); ++i) {
    best = std::min(best, f.distanceTo(line[i].head<2>(), line[i + 1].head<2>()));
  }
  if (line.size() == 1) best = f.distanceTo(line[0].head<2>(), line[0].head<2>());
  return best;
}

/// What scenery must keep clear of: lanes, junctions, sign front zones, tunnels, and what was
/// already placed.
class Clearance {
 public:
  Clearance(const RoadNetwork& net, const std::vector<SignInstance>& signs,
            const std::vector<TunnelGeometry>& tunnels)
      : lane_grid_(25.0), object_grid_(25.0) {
    for (const LaneGeometry& l : net.lanes) {
      for (std::size_t i = 0; i + 1 < l.shape.size(); ++i) {
        Segment s{l.shape[i].head<2>(), l.shape[i + 1].head<2>(), l.width_m / 2};
        Aabb box;
        box.add(s.a);
        box.add(s.b);
        lane_grid_.insert(box.grown(s.half_width), static_cast<int>(segments_.size()));
        segments_.push_back(s);
      }
    }
    for (const JunctionGeometry& j : net.junctions) {
      if (j.shape.size() < 3) continue;
      std::vector<Vec2> poly;
      for (const Vec3& p : j.shape) poly.push_back(p.head<2>());
      junctions_.push_back(Footprint::polygon(std::move(poly)));
    }
    for (const SignInstance& s : signs) {
      const Vec2 f(std::cos(s.facing_rad), std::sin(s.facing_rad));
      const double half_width = std::max(2.0, s.face_size_m);
      const Vec2 c = s.face_centre_m.head<2>() + f * (kSignFrontZone_m / 2 - 0.25);
      sign_zones_.push_back(
          Footprint::orientedBox(c, s.facing_rad, kSignFrontZone_m / 2 + 0.25, half_width));
    }
    tunnels_ = tunnels;
    for (const TunnelGeometry& t : tunnels_) {
      Aabb box;
      for (const Vec3& p : t.centre_m) box.add(p.head<2>());
      tunnel_boxes_.push_back(box);
    }
  }

  /// True when no lane centreline is within its half width plus clear_m.
  bool clearOfLanes(const Footprint& f, double clear_m) const {
    for (int id : lane_grid_.query(f.box.grown(clear_m))) {
      const Segment& s = segments_[static_cast<std::size_t>(id)];
      if (f.distanceTo(s.a, s.b) <= s.half_width + clear_m) return false;
    }
    return true;
  }
  bool clearOfJunctions(const Footprint& f, double clear_m) const {
    for (const Footprint& j : junctions_) {
      if (!f.box.grown(clear_m).overlaps(j.box)) continue;
      if (f.distanceTo(j.corners) <= clear_m) return false;
    }
    return true;
  }
  bool clearOfSignZones(const Footprint& f) const {
    for (const Footprint& z : sign_zones_) {
      if (f.overlaps(z, 0.0)) return false;
    }
    return true;
  }
  bool clearOfTunnels(const Footprint& f, double beyond_wall_m) const {
    for (std::size_t i = 0; i < tunnels_.size(); ++i) {
      const TunnelGeometry& t = tunnels_[i];
      const double reach = t.half_width_m + beyond_wall_m;
      if (!f.box.grown(reach).overlaps(tunnel_boxes_[i])) continue;
      if (distanceToPolyline(f, t.centre_m) <= reach) return false;
    }
    return true;
  }
  bool clearOfObjects(const Footprint& f) const {
    for (int id : object_grid_.query(f.box.grown(kObjectGap_m))) {
      if (f.overlaps(objects_[static_cast<std::size_t>(id)], kObjectGap_m)) return false;
    }
    return true;
  }
  void addObject(const Footprint& f) {
    object_grid_.insert(f.box, static_cast<int>(objects_.size()));
    objects_.push_back(f);
  }

 private:
  struct Segment {
    Vec2 a, b;
    double half_width;
  };
  std::vector<Segment> segments_;
  Grid lane_grid_;
  std::vector<Footprint> junctions_;
  std::vector<Footprint> sign_zones_;
  std::vector<TunnelGeometry> tunnels_;
  std::vector<Aabb> tunnel_boxes_;  ///< of each tunnel's centreline
  std::vector<Footprint> objects_;
  Grid object_grid_;
};

/// One outer edge of a road: a border polyline in the edge's driving direction and the side
/// on which the roadside lies.
struct Roadside {
  const EdgeGeometry* edge = nullptr;
  std::vector<Vec3> border;     ///< m, the road's outer edge (beyond the shoulder, if any)
  double outward = -1.0;        ///< -1: the roadside is right of the border, +1: left
  std::vector<Vec3> road_edge;  ///< m, with a shoulder: the carriageway's own edge, else empty
};

/// Every outer edge once: the right of every edge (both sides of a two-way road) and the left
/// of one-way edges; the shared centre of a two-way road is not a roadside. shoulder_m moves
/// the borders outward (the roadside starts at the shoulder's outer edge); road_edge keeps the
/// road's own edge.
std::vector<Roadside> roadsides(const RoadNetwork& net, double shoulder_m) {
  std::vector<Roadside> out;
  for (const EdgeGeometry& e : net.edges) {
    if (e.lanes.empty()) continue;
    const LaneGeometry& l0 = laneOf(net, e, 0);
    const auto side = [&](const LaneGeometry& l, double outward) {
      Roadside r{&e, offsetPolyline(l.shape, outward * (l.width_m / 2 + shoulder_m)), outward, {}};
      if (shoulder_m > 0) r.road_edge = offsetPolyline(l.shape, outward * l.width_m / 2);
      return r;
    };
    out.push_back(side(l0, -1.0));
    const EdgeGeometry* opp = e.opposite_edge.empty() ? nullptr : net.findEdge(e.opposite_edge);
    if (opp == nullptr || opp->lanes.empty())
      out.push_back(side(laneOf(net, e, e.lanes.size() - 1), +1.0));
  }
  return out;
}

Vec2 outwardAt(const Roadside& side, const Vec2& tangent) {
  return leftOf(tangent) * side.outward;
}

Rgb scaled(const Rgb& c, double f) {
  Rgb out;
  for (std::size_t k = 0; k < 3; ++k) {
    out[k] = static_cast<float>(std::clamp(static_cast<double>(c[k]) * f, 0.0, 1.0));
  }
  return out;
}

const std::vector<Rgb>& defaultBuildingPalette() {
  // Muted plaster, concrete and brick tones; nothing saturated enough to pass for a red sign.
  static const std::vector<Rgb> kPalette = {
      {0.72f, 0.68f, 0.60f}, {0.60f, 0.58f, 0.55f}, {0.80f, 0.78f, 0.72f}, {0.55f, 0.45f, 0.38f},
      {0.68f, 0.61f, 0.50f}, {0.50f, 0.52f, 0.55f}, {0.76f, 0.71f, 0.63f}, {0.62f, 0.56f, 0.49f}};
  return kPalette;
}

constexpr std::array<Rgb, 3> kTreeColours = {Rgb{0.20f, 0.34f, 0.14f}, Rgb{0.26f, 0.40f, 0.17f},
                                             Rgb{0.17f, 0.29f, 0.12f}};
constexpr Rgb kLampColour = {0.45f, 0.46f, 0.48f};
constexpr Rgb kPoleColour = {0.38f, 0.33f, 0.27f};

/// Seed of a sign's grime and sticker patterns, from the scenario seed and its instance id.
std::uint32_t wearSeed(std::uint32_t seed, int instance_id) {
  std::seed_seq seq{seed, kStreamSignWearSeed, static_cast<std::uint32_t>(instance_id)};
  std::array<std::uint32_t, 1> out{};
  seq.generate(out.begin(), out.end());
  return out[0];
}

/// A scattered sign's size and wear, drawn from kStreamScatterWear.
struct ScatterLook {
  double face_size_m = 0.7, tilt_deg = 0, fade = 0, hue_shift_deg = 0, rim_dark = 0, grime = 0,
         bend_deg = 0, retro = 1;
  int stickers = 0;
  void applyTo(SignInstance& s) const {
    s.face_size_m = face_size_m;
    s.tilt_rad = tilt_deg * kPi / 180.0;
    s.fade = fade;
    s.bend_rad = bend_deg * kPi / 180.0;
    s.retro = retro;
    s.wear.hue_shift_deg = hue_shift_deg;
    s.wear.rim_dark = rim_dark;
    s.wear.grime = grime;
    s.wear.stickers = stickers;
  }
};

/// Every draw is made for every candidate sign, kept or not, in a fixed order.
ScatterLook drawLook(Random& rng, const SignScatter& sct) {
  ScatterLook l;
  l.face_size_m = rng.in(sct.face_size_m);
  l.tilt_deg = rng.in(sct.tilt_deg);
  l.fade = rng.in(sct.fade);
  l.hue_shift_deg = rng.in(sct.hue_shift_deg);
  l.rim_dark = rng.in(sct.rim_dark);
  l.grime = rng.in(sct.grime);
  l.bend_deg = rng.in(sct.bend_deg);
  l.retro = rng.in(sct.retro);
  l.stickers = rng.in(sct.stickers);
  return l;
}

/// Road height near a point of a roadside.
double groundZ(const Station& st) {
  return st.point.z();
}

}  // namespace

// ---------------------------------------------------------------------------------------------

std::vector<SignInstance> placeSigns(const RoadNetwork& net, const Scenario& sc) {
  std::vector<SignInstance> out;
  const auto make = [&](const EdgeGeometry& e, const Path& path, double pos_m, bool left,
                        double lateral_m, double height_m, double yaw_rad, int class_id) {
    const CrossSection cs = crossSection(net, e, path, pos_m);
    SignInstance s;
    s.instance_id = static_cast<int>(out.size()) + 1;
    s.class_id = class_id;
    // lateral_m is measured from the shoulder's outer edge (the curb line).
    const double out_m = sc.scenery.shoulder_m + lateral_m;
    s.face_centre_m = left ? cs.at(cs.left_m + out_m) : cs.at(cs.right_m - out_m);
    s.face_centre_m.z() += height_m;
    s.facing_rad = std::remainder(cs.heading() + kPi + yaw_rad, 2 * kPi);
    s.edge_id = e.id;
    s.wear.seed = wearSeed(sc.seed, s.instance_id);
    return s;
  };

  for (std::size_t i = 0; i < sc.signs.size(); ++i) {
    const SignPlacement& p = sc.signs[i];
    const std::string field = "signs[" + std::to_string(i) + "]";
    const EdgeGeometry& e = requireEdge(net, sc, p.edge_id, p.line, p.column, field + ".edge");
    const Path path = edgePath(net, e);
    if (p.pos_m > path.length()) {
      throw ScenarioError(sc.source_file, p.line, p.column, field + ".pos_m",
                          lengthLimit(path.length()));
    }
    const SignClass* cls = findSignClass(p.class_key);
    if (cls == nullptr) {
      throw ScenarioError(sc.source_file, p.line, p.column, field + ".class",
                          "unknown sign class '" + p.class_key + "'");
    }
    SignInstance s = make(e, path, p.pos_m, p.left_side, p.lateral_offset_m, p.mount_height_m,
                          p.yaw_deg * kPi / 180.0, cls->id);
    s.face_size_m = p.face_size_m;
    s.fade = p.fade;
    s.tilt_rad = p.tilt_deg * kPi / 180.0;
    s.bend_rad = p.bend_deg * kPi / 180.0;
    s.retro = p.retro;
    s.wear.hue_shift_deg = p.hue_shift_deg;
    s.wear.rim_dark = p.rim_dark;
    s.wear.grime = p.grime;
    s.wear.stickers = p.stickers;
    out.push_back(s);
  }

  const SignScatter& sct = sc.scatter;
  if (!sct.enabled) return out;

  // Class weights: a family's weight is spread evenly over its classes.
  std::vector<std::pair<int, double>> weights;
  const auto addWeight = [&](int id, double w) {
    for (auto& [cid, cw] : weights) {
      if (cid == id) {
        cw += w;
        return;
      }
    }
    weights.emplace_back(id, w);
  };
  for (const auto& [key, w] : sct.mix) {
    if (w <= 0.0) continue;
    if (const SignClass* c = findSignClass(key)) {
      addWeight(c->id, w);
      continue;
    }
    std::vector<int> members;
    for (const SignClass& c : signCatalog()) {
      if (key == toString(c.family)) members.push_back(c.id);
    }
    for (int id : members) addWeight(id, w / static_cast<double>(members.size()));
  }
  double total = 0.0;
  for (const auto& [id, w] : weights) total += w;
  if (total <= 0.0) return out;

  std::vector<TunnelGeometry> tunnels;
  for (std::size_t i = 0; i < sc.tunnels.size(); ++i) {
    if (auto t = tunnelGeometry(net, sc, i, false)) tunnels.push_back(std::move(*t));
  }
  const Clearance clear(net, {}, tunnels);

  Random rng(sc.seed, kStreamScatter);
  Random wear_rng(sc.seed, kStreamScatterWear);
  double ahead = sct.spacing_m * rng.uniform(0.6, 1.4);  // distance to the next sign
  for (std::size_t k = 0; k < sc.ego.route.size(); ++k) {
    const EdgeGeometry* e = net.findEdge(sc.ego.route[k]);
    if (e == nullptr || e->lanes.empty()) continue;  // SUMO reports a bad route
    const Path path = edgePath(net, *e);
    const double lo = std::max(kSignJunctionClear_m, k == 0 ? sc.ego.depart_pos_m : 0.0);
    const double hi = path.length() - kSignJunctionClear_m;
    if (hi <= lo) continue;
    double s = lo + ahead;
    while (s <= hi) {
      // Every draw is made whether or not the sign is kept, so one rejection does not move the
      // rest.
      const double r = rng.uniform(0.0, total);
      const bool left = rng.chance(sct.left_fraction);
      const double lateral = rng.in(sct.lateral_offset_m);
      const double height = rng.in(sct.mount_height_m);
      const double yaw = rng.in(sct.yaw_deg) * kPi / 180.0;
      const ScatterLook look = drawLook(wear_rng, sct);
      int class_id = weights.back().first;
      double acc = 0.0;
      for (const auto& [id, w] : weights) {
        acc += w;
        if (r < acc) {
          class_id = id;
          break;
        }
      }
      SignInstance sign = make(*e, path, s, left, lateral, height, yaw, class_id);
      look.applyTo(sign);
      const Footprint post =
          Footprint::orientedBox(sign.face_centre_m.head<2>(), sign.facing_rad, 0.1, 0.1);
      if (clear.clearOfLanes(post, 0.3) && clear.clearOfTunnels(post, 1.0)) {
        out.push_back(sign);
      }
      s += sct.spacing_m * rng.uniform(0.6, 1.4);
    }
    ahead = s - hi;
  }
  return out;
}

namespace {

/// Where a strip lies across a roadside: m outward from the stations, its height, and whether
/// it is cut inside tunnels.
struct StripBand {
  double inner_m = 0.0;
  double outer_m = 0.0;
  double height_m = 0.12;
  bool avoid_tunnels = false;
};

/// A strip of one kind along one roadside: quads between its stations, kept in runs of quads
/// that stay off every lane, junction and (band.avoid_tunnels) tunnel.
void addStripsAlong(const Roadside& side, const std::vector<Station>& st, RoadsideStrip::Kind kind,
                    const StripBand& band, const Clearance& clear,
                    std::vector<RoadsideStrip>& out) {
  const double inner = band.inner_m;
  const double outer = band.outer_m;
  std::vector<Vec3> a, b;  // inner and outer borders
  for (const Station& s : st) {
    const Vec2 o = outwardAt(side, s.tangent);
    Vec3 pa = s.point, pb = s.point;
    pa.head<2>() += o * inner;
    pb.head<2>() += o * outer;
    a.push_back(pa);
    b.push_back(pb);
  }
  RoadsideStrip strip;
  strip.kind = kind;
  strip.height_m = band.height_m;
  const auto flush = [&]() {
    if (strip.left_m.size() >= 2) out.push_back(strip);
    strip.left_m.clear();
    strip.right_m.clear();
  };
  for (std::size_t i = 0; i + 1 < st.size(); ++i) {
    const Footprint quad = Footprint::polygon(
        {a[i].head<2>(), a[i + 1].head<2>(), b[i + 1].head<2>(), b[i].head<2>()});
    // A curb touches its own lane's border and a strip may touch a junction's outline at the
    // edge's end: lanes are checked with the quad as it is, junctions and tunnels with the quad
    // shrunk a little.
    const Footprint inner_quad = quad.shrunk(0.98);
    const bool ok = clear.clearOfLanes(quad, -1e-6) && clear.clearOfJunctions(inner_quad, 0.0) &&
                    (!band.avoid_tunnels || clear.clearOfTunnels(inner_quad, 0.0));
    if (!ok) {
      flush();
      continue;
    }
    // Seen along the edge's driving direction: a right-hand roadside has its outer border on
    // the right.
    const Vec3& left0 = side.outward < 0 ? a[i] : b[i];
    const Vec3& right0 = side.outward < 0 ? b[i] : a[i];
    const Vec3& left1 = side.outward < 0 ? a[i + 1] : b[i + 1];
    const Vec3& right1 = side.outward < 0 ? b[i + 1] : a[i + 1];
    if (strip.left_m.empty()) {
      strip.left_m.push_back(left0);
      strip.right_m.push_back(right0);
    }
    strip.left_m.push_back(left1);
    strip.right_m.push_back(right1);
  }
  flush();
}

/// Asphalt shoulders: per roadside, quads from the road's own edge out to the shifted border,
/// in runs that stay off every other lane and junction (tunnels keep theirs: it is road).
void addShoulders(const std::vector<Roadside>& sides, double shoulder_m, const Clearance& clear,
                  std::vector<RoadsideStrip>& out) {
  for (const Roadside& side : sides) {
    const std::vector<Station> st = Path(side.road_edge).resample(kStationStep_m);
    addStripsAlong(side, st, RoadsideStrip::Kind::kSidewalk, {0.0, shoulder_m, 0.0, false}, clear,
                   out);
  }
}

/// Curbs and sidewalks along every roadside: per roadside, its curbs, then its sidewalks.
void addRoadsideStrips(const std::vector<Roadside>& sides, const Clearance& clear,
                       std::vector<RoadsideStrip>& out) {
  for (const Roadside& side : sides) {
    const std::vector<Station> st = Path(side.border).resample(kStationStep_m);
    addStripsAlong(side, st, RoadsideStrip::Kind::kCurb, {0.0, kCurbWidth_m, 0.12, false}, clear,
                   out);
    addStripsAlong(side, st, RoadsideStrip::Kind::kSidewalk, {kCurbWidth_m, kVerge_m, 0.12, true},
                   clear, out);
  }
}

/// Places obj when its footprint keeps clear of lanes (lane_clear_m beyond their half width),
/// junctions (junction_clear_m), sign front zones, tunnels and every object placed before it;
/// returns whether it was placed.
bool tryPlace(const SceneryObject& obj, double lane_clear_m, double junction_clear_m,
              Clearance& clear, std::vector<SceneryObject>& out) {
  // A lamp's length is its arm's reach overhead: on the ground it is just its post.
  const bool lamp = obj.kind == SceneryObject::Kind::kStreetLamp;
  const double half_l = (lamp ? obj.width_m : obj.length_m) / 2, half_w = obj.width_m / 2;
  const Footprint f = Footprint::orientedBox(obj.base_m.head<2>(), obj.yaw_rad, half_l, half_w);
  if (!clear.clearOfLanes(f, lane_clear_m) || !clear.clearOfJunctions(f, junction_clear_m) ||
      !clear.clearOfSignZones(f) || !clear.clearOfTunnels(f, kTunnelObjectClear_m) ||
      !clear.clearOfObjects(f)) {
    return false;
  }
  clear.addObject(f);
  out.push_back(obj);
  return true;
}

/// Street lamps: every lamp_spacing_m along each road, alternating sides on a two-way road, at
/// the kerb side of the sidewalk; yaw points the arm (length_m) over the road. A lamp that
/// would stand in a sign's front zone or on a junction moves up to 8 m along the road.
void addStreetLamps(const RoadNetwork& net, const SceneryParams& p, Clearance& clear,
                    std::vector<SceneryObject>& out) {
  for (const EdgeGeometry& e : net.edges) {
    if (e.lanes.empty()) continue;
    const EdgeGeometry* opp = e.opposite_edge.empty() ? nullptr : net.findEdge(e.opposite_edge);
    const bool two_way = opp != nullptr && !opp->lanes.empty();
    if (two_way && opp->id < e.id) continue;  // the pair's lamps come from the first id
    const Path path = edgePath(net, e);
    for (int k = 0; (k + 0.5) * p.lamp_spacing_m < path.length(); ++k) {
      const bool far_side = two_way && k % 2 == 1;
      for (const double shift : {0.0, 4.0, -4.0, 8.0, -8.0}) {
        const double s = (k + 0.5) * p.lamp_spacing_m + shift;
        if (s < 0.0 || s > path.length()) continue;
        const CrossSection cs = crossSection(net, e, path, s);
        const double off = p.shoulder_m + kCurbWidth_m + 0.5;
        SceneryObject lamp;
        lamp.kind = SceneryObject::Kind::kStreetLamp;
        lamp.base_m = far_side ? cs.at(cs.left_m + off) : cs.at(cs.right_m - off);
        const Vec2 to_road = far_side ? Vec2(-cs.left) : cs.left;
        lamp.yaw_rad = std::atan2(to_road.y(), to_road.x());
        lamp.length_m = kLampArm_m;
        lamp.width_m = 0.2;
        lamp.height_m = 8.0;
        lamp.colour = kLampColour;
        if (tryPlace(lamp, kPostLaneClear_m, kPostJunctionClear_m, clear, out)) break;
      }
    }
  }
}

/// An object standing outward_m beyond the road's outer edge at a station of a roadside, on
/// the ground there and aligned with the road; `size_m` = {length, width, height}.
SceneryObject roadsideObject(SceneryObject::Kind kind, const Roadside& side, const Station& st,
                             double outward_m, const Eigen::Vector3d& size_m, const Rgb& colour) {
  SceneryObject o;
  o.kind = kind;
  o.base_m = st.point;
  o.base_m.head<2>() += outwardAt(side, st.tangent) * outward_m;
  o.base_m.z() = groundZ(st);
  o.yaw_rad = std::atan2(st.tangent.y(), st.tangent.x());
  o.length_m = size_m.x();
  o.width_m = size_m.y();
  o.height_m = size_m.z();
  o.colour = colour;
  return o;
}

/// Utility poles at the back of the sidewalk, one every 50-100 m of each roadside (stream
/// kStreamPoles).
void addPoles(const std::vector<Roadside>& sides, std::uint32_t seed, Clearance& clear,
              std::vector<SceneryObject>& out) {
  Random rng(seed, kStreamPoles);
  for (const Roadside& side : sides) {
    const Path path(side.border);
    for (double s = rng.uniform(10.0, 60.0); s < path.length(); s += rng.uniform(50.0, 100.0)) {
      const double height = rng.uniform(7.0, 9.0);
      const Station st = path.at(s);
      const SceneryObject pole = roadsideObject(SceneryObject::Kind::kPole, side, st,
                                                kVerge_m - 0.3, {0.25, 0.25, height}, kPoleColour);
      tryPlace(pole, kPostLaneClear_m, kPostJunctionClear_m, clear, out);
    }
  }
}

/// Buildings: frontage lots of 8-25 m along each roadside; a lot is built on with probability
/// building_density (stream kStreamBuildings; every lot makes the same draws, built or not).
void addBuildings(const std::vector<Roadside>& sides, const SceneryParams& p, std::uint32_t seed,
                  Clearance& clear, std::vector<SceneryObject>& out) {
  Random rng(seed, kStreamBuildings);
  const std::vector<Rgb>& palette =
      p.building_colours.empty() ? defaultBuildingPalette() : p.building_colours;
  for (const Roadside& side : sides) {
    const Path path(side.border);
    double s = rng.uniform(0.0, 10.0);
    while (s < path.length()) {
      const double len = rng.uniform(8.0, 25.0);
      const bool built = rng.chance(p.building_density);
      const double depth = rng.uniform(6.0, 15.0);
      const double height = rng.uniform(p.building_min_height_m, p.building_max_height_m);
      const double setback = rng.uniform(p.building_min_setback_m, p.building_max_setback_m);
      const Rgb colour = scaled(palette[rng.index(palette.size())], rng.uniform(0.9, 1.1));
      const double gap = rng.uniform(0.5, 3.0);
      if (built && s + len <= path.length()) {
        const Station st = path.at(s + len / 2);
        const SceneryObject b =
            roadsideObject(SceneryObject::Kind::kBuilding, side, st, kVerge_m + setback + depth / 2,
                           {len, depth, height}, colour);
        tryPlace(b, kBuildingLaneClear_m, kBuildingJunctionClear_m, clear, out);
        s += len + gap;
      } else {
        s += len;
      }
    }
  }
}

/// Trees between the sidewalk and the buildings, every 7-13 m of each roadside with
/// probability tree_density (stream kStreamTrees; every spot makes the same draws).
void addTrees(const std::vector<Roadside>& sides, const SceneryParams& p, std::uint32_t seed,
              Clearance& clear, std::vector<SceneryObject>& out) {
  Random rng(seed, kStreamTrees);
  for (const Roadside& side : sides) {
    const Path path(side.border);
    for (double s = rng.uniform(0.0, 8.0); s < path.length(); s += rng.uniform(7.0, 13.0)) {
      const bool grow = rng.chance(p.tree_density);
      const double crown = rng.uniform(2.0, 4.0);
      const double height = rng.uniform(3.0, 8.0);
      const double back = rng.uniform(0.3, 1.5);
      const Rgb colour = kTreeColours[rng.index(kTreeColours.size())];
      if (!grow) continue;
      const Station st = path.at(s);
      const SceneryObject t =
          roadsideObject(SceneryObject::Kind::kTree, side, st, kVerge_m + back + crown / 2,
                         {crown, crown, height}, colour);
      tryPlace(t, kTreeLaneClear_m, kTreeJunctionClear_m, clear, out);
    }
  }
}

}  // namespace

Scenery generateScenery(const RoadNetwork& net, const Scenario& sc,
                        const std::vector<SignInstance>& signs) {
  Scenery out;
  for (std::size_t i = 0; i < sc.tunnels.size(); ++i) {
    out.tunnels.push_back(*tunnelGeometry(net, sc, i, true));
  }
  const SceneryParams& p = sc.scenery;
  if (!p.enabled) return out;

  // Each kind keeps clear of the objects placed before it: the order below is part of the
  // output, as are the separate random streams of poles, buildings and trees.
  Clearance clear(net, signs, out.tunnels);
  const std::vector<Roadside> sides = roadsides(net, p.shoulder_m);
  if (p.shoulder_m > 0) addShoulders(sides, p.shoulder_m, clear, out.shoulders);
  if (p.sidewalks) addRoadsideStrips(sides, clear, out.strips);
  if (p.street_lamps) addStreetLamps(net, p, clear, out.objects);
  addPoles(sides, sc.seed, clear, out.objects);
  addBuildings(sides, p, sc.seed, clear, out.objects);
  addTrees(sides, p, sc.seed, clear, out.objects);
  return out;
}

void checkEgoManeuvers(const RoadNetwork& net, const Scenario& sc) {
  const EgoSpec& ego = sc.ego;
  int lanes = -1;  // the route's common lane count, -1 if unknown, 0 if it differs
  double narrowest_m = std::numeric_limits<double>::infinity();
  for (const std::string& id : ego.route) {
    const EdgeGeometry* e = net.findEdge(id);
    if (e == nullptr) return;  // SumoSession::addEgo reports unknown edges
    const int n = static_cast<int>(e->lanes.size());
    lanes = lanes < 0 || lanes == n ? n : 0;
    for (const int k : e->lanes) {
      narrowest_m = std::min(narrowest_m, net.lanes[static_cast<std::size_t>(k)].width_m);
    }
  }
  int lane = ego.depart_lane;
  for (std::size_t i = 0; i < ego.maneuvers.size(); ++i) {
    const EgoManeuver& m = ego.maneuvers[i];
    const std::string field = "ego.maneuvers[" + std::to_string(i) + "]";
    if (m.action == EgoManeuver::Action::kChangeLane && lanes > 0) {
      lane += m.lane_delta;
      if (lane >= lanes) {
        throw ScenarioError(sc.source_file, m.line, m.column, field + ".change_lane",
                            "no lane to the left: the route's edges have " + std::to_string(lanes) +
                                " lanes, the ego would be in lane " + std::to_string(lane) +
                                " (0 is the rightmost lane)");
      }
    }
    if (m.action == EgoManeuver::Action::kDrift && std::isfinite(narrowest_m)) {
      const double limit = narrowest_m / 2 - kEgoWidthM / 2;
      if (std::abs(m.drift_m) > limit + 1e-9) {
        std::ostringstream os;
        os << "expected a number in [" << -limit << ", " << limit << "]: the ego (" << kEgoWidthM
           << " m wide) must stay inside the route's narrowest lane (" << narrowest_m << " m)";
        throw ScenarioError(sc.source_file, m.line, m.column, field + ".drift_m", os.str());
      }
    }
  }
}

}  // namespace ades::sim
