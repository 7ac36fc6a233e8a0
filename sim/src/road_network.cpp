#include "ades/sim/road_network.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ades::sim {
namespace {

Eigen::Vector2d leftNormal(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  Eigen::Vector2d d(b.x() - a.x(), b.y() - a.y());
  const double n = d.norm();
  if (n < 1e-9) return Eigen::Vector2d::Zero();
  return Eigen::Vector2d(-d.y() / n, d.x() / n);
}

double pointToPolyline(const Eigen::Vector2d& p, const std::vector<Eigen::Vector3d>& line) {
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i + 1 < line.size(); ++i) {
    const Eigen::Vector2d a = line[i].head<2>(), b = line[i + 1].head<2>();
    const Eigen::Vector2d ab = b - a;
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, (a + t * ab - p).norm());
  }
  if (line.size() == 1) best = (line[0].head<2>() - p).norm();
  return best;
}

Eigen::Vector2d midpoint(const std::vector<Eigen::Vector3d>& line) {
  double total = 0;
  for (size_t i = 0; i + 1 < line.size(); ++i) total += (line[i + 1] - line[i]).head<2>().norm();
  double half = total / 2;
  for (size_t i = 0; i + 1 < line.size(); ++i) {
    const double seg = (line[i + 1] - line[i]).head<2>().norm();
    if (seg >= half && seg > 0) {
      return (line[i] + (line[i + 1] - line[i]) * (half / seg)).head<2>();
    }
    half -= seg;
  }
  return line.empty() ? Eigen::Vector2d::Zero() : Eigen::Vector2d(line.back().head<2>());
}

const LaneGeometry& laneAt(const RoadNetwork& net, const EdgeGeometry& e, size_t k) {
  return net.lanes.at(static_cast<size_t>(e.lanes.at(k)));
}

std::vector<Eigen::Vector3d> leftBorder(const RoadNetwork& net, const EdgeGeometry& e) {
  const LaneGeometry& l = laneAt(net, e, e.lanes.size() - 1);
  return offsetPolyline(l.shape, l.width_m / 2);
}

}  // namespace

const char* toString(MarkingType t) {
  switch (t) {
    case MarkingType::kNone:
      return "none";
    case MarkingType::kSolid:
      return "solid";
    case MarkingType::kDashed:
      return "dashed";
    case MarkingType::kCentre:
      return "centre";
  }
  return "?";
}

const LaneGeometry* RoadNetwork::findLane(const std::string& id) const {
  for (const auto& l : lanes)
    if (l.id == id) return &l;
  return nullptr;
}

const EdgeGeometry* RoadNetwork::findEdge(const std::string& id) const {
  for (const auto& e : edges)
    if (e.id == id) return &e;
  return nullptr;
}

std::vector<Eigen::Vector3d> offsetPolyline(const std::vector<Eigen::Vector3d>& line,
                                            double offset_m) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(line.size());
  const size_t n = line.size();
  for (size_t i = 0; i < n; ++i) {
    // Normals of the nearest segments of non-zero length, so repeated vertices keep the mitre.
    Eigen::Vector2d n_prev = Eigen::Vector2d::Zero(), n_next = Eigen::Vector2d::Zero();
    for (size_t j = i; j > 0 && n_prev.isZero(); --j) n_prev = leftNormal(line[j - 1], line[j]);
    for (size_t j = i; j + 1 < n && n_next.isZero(); ++j) n_next = leftNormal(line[j], line[j + 1]);
    Eigen::Vector2d m = n_prev + n_next;
    double scale = 1.0;
    if (m.norm() < 1e-9) {
      m = n_next.norm() > 0 ? n_next : n_prev;  // end point or a reversal
    } else {
      m.normalize();
      const Eigen::Vector2d ref = n_next.norm() > 0 ? n_next : n_prev;
      const double c = m.dot(ref);
      scale = c > 0.25 ? 1.0 / c : 4.0;  // cap the mitre at sharp corners
    }
    Eigen::Vector3d p = line[i];
    p.x() += m.x() * offset_m * scale;
    p.y() += m.y() * offset_m * scale;
    out.push_back(p);
  }
  return out;
}

void linkOppositeEdges(RoadNetwork& net, double tolerance_m) {
  for (auto& e : net.edges) e.opposite_edge.clear();
  for (size_t i = 0; i < net.edges.size(); ++i) {
    EdgeGeometry& e = net.edges[i];
    if (e.lanes.empty()) continue;
    const auto be = leftBorder(net, e);
    for (size_t j = 0; j < net.edges.size(); ++j) {
      if (i == j) continue;
      const EdgeGeometry& f = net.edges[j];
      if (f.lanes.empty() || f.from_junction != e.to_junction || f.to_junction != e.from_junction)
        continue;
      const auto bf = leftBorder(net, f);
      if (pointToPolyline(midpoint(be), bf) <= tolerance_m &&
          pointToPolyline(midpoint(bf), be) <= tolerance_m) {
        e.opposite_edge = f.id;
        break;
      }
    }
  }
}

std::vector<LaneBoundary> deriveBoundaries(const RoadNetwork& net) {
  std::vector<LaneBoundary> out;
  for (const auto& e : net.edges) {
    const size_t n = e.lanes.size();
    if (n == 0) continue;
    for (size_t k = 0; k <= n; ++k) {
      LaneBoundary b;
      b.id = e.id + ":" + std::to_string(k);
      b.edge_id = e.id;
      if (k == 0) {
        const LaneGeometry& l = laneAt(net, e, 0);
        b.polyline = offsetPolyline(l.shape, -l.width_m / 2);
        b.type = MarkingType::kSolid;
        b.left_lane = l.id;
      } else if (k < n) {
        const LaneGeometry& r = laneAt(net, e, k - 1);
        b.polyline = offsetPolyline(r.shape, r.width_m / 2);
        b.type = MarkingType::kDashed;
        b.right_lane = r.id;
        b.left_lane = laneAt(net, e, k).id;
      } else {
        const LaneGeometry& r = laneAt(net, e, n - 1);
        b.polyline = offsetPolyline(r.shape, r.width_m / 2);
        b.right_lane = r.id;
        const EdgeGeometry* opp = e.opposite_edge.empty() ? nullptr : net.findEdge(e.opposite_edge);
        if (opp && !opp->lanes.empty()) {
          // The pair's centre line is emitted once, by the edge whose id sorts first.
          if (opp->opposite_edge == e.id && opp->id < e.id) continue;
          b.type = MarkingType::kCentre;
          b.left_lane = laneAt(net, *opp, opp->lanes.size() - 1).id;
        } else {
          b.type = MarkingType::kSolid;
        }
      }
      out.push_back(std::move(b));
    }
  }
  return out;
}

}  // namespace ades::sim
