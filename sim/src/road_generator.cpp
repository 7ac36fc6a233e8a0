#include "ades/sim/road_generator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace ades::sim {
namespace {

constexpr double kStepM = 0.5;         // m, integration step of the centreline
constexpr double kShapeStepM = 2.0;    // m, spacing of the written shape points
constexpr double kGradeBlendM = 40.0;  // m, box filter over the grade profile (ours)

struct Point3 {
  double x, y, z;
};

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

// Signed curvature of a piece at s (m from its start), 1/m, left positive.
double pieceCurvature(const RoadPiece& p, double s) {
  if (p.kind == RoadPiece::Kind::kStraight) return 0.0;
  const double arc = p.length_m + 2.0 * p.transition_m;  // one arc with its transitions
  double sign = p.left ? 1.0 : -1.0;
  if (p.kind == RoadPiece::Kind::kSBend && s >= arc) {
    s -= arc;
    sign = -sign;
  }
  const double k = sign / p.radius_m;
  if (s < p.transition_m) return k * s / p.transition_m;
  if (s < p.transition_m + p.length_m) return k;
  return k * std::max(0.0, arc - s) / p.transition_m;
}

void checkSpec(const RoadSpec& spec) {
  const auto bad = [](const std::string& what) { throw std::invalid_argument("road: " + what); };
  if (spec.lanes_per_direction < 1 || spec.lanes_per_direction > 4)
    bad("lanes_per_direction must be in [1, 4]");
  if (!(spec.lane_width_m >= 2.0 && spec.lane_width_m <= 5.0)) bad("lane_width_m out of range");
  if (!(spec.speed_mps > 0 && spec.speed_mps <= 70)) bad("speed_mps out of range");
  if (spec.layout == RoadSpec::Layout::kSequence) {
    if (spec.pieces.empty()) bad("a sequence needs at least one piece");
    for (const RoadPiece& p : spec.pieces) {
      if (!(p.length_m > 0)) bad("piece length_m must be > 0");
      if (p.kind != RoadPiece::Kind::kStraight &&
          !(p.radius_m > spec.lanes_per_direction * spec.lane_width_m * 2 + 5))
        bad("curve radius too small for the road's width");
      if (!(p.transition_m >= 0)) bad("transition_m must be >= 0");
      if (!(std::abs(p.grade_pct) <= 15)) bad("grade_pct must be in [-15, 15]");
    }
  } else {
    const GridLayout& g = spec.grid;
    if (g.blocks < 1 || g.blocks > 20) bad("grid blocks must be in [1, 20]");
    if (!(g.block_m >= 30)) bad("grid block_m must be >= 30");
    if (g.turn != GridLayout::Turn::kNone && (g.turn_block < 1 || g.turn_block > g.blocks))
      bad("grid turn_block must be in [1, blocks]");
  }
}

// The sequence's centreline every kStepM, from the origin heading east.
std::vector<Point3> integrateCentreline(const std::vector<RoadPiece>& pieces) {
  // Each piece in whole steps of about kStepM, so that its length is kept exactly.
  std::vector<double> kappa, grade, step;
  for (const RoadPiece& p : pieces) {
    const double len = pieceLength(p);
    const int n = std::max(1, static_cast<int>(std::lround(len / kStepM)));
    for (int i = 0; i < n; ++i) {
      kappa.push_back(pieceCurvature(p, (i + 0.5) * len / n));
      grade.push_back(p.grade_pct / 100.0);
      step.push_back(len / n);
    }
  }
  // Grades change over kGradeBlendM instead of at a kink, so the ego does not pitch in a step.
  const int half = static_cast<int>(kGradeBlendM / kStepM / 2);
  std::vector<double> smooth(grade.size());
  for (size_t i = 0; i < grade.size(); ++i) {
    const size_t a = i >= size_t(half) ? i - half : 0, b = std::min(grade.size() - 1, i + half);
    double sum = 0;
    for (size_t j = a; j <= b; ++j) sum += grade[j];
    smooth[i] = sum / double(b - a + 1);
  }
  std::vector<Point3> pts{{0, 0, 0}};
  double heading = 0.0;
  for (size_t i = 0; i < kappa.size(); ++i) {
    const double ds = step[i];
    const double mid = heading + 0.5 * kappa[i] * ds;
    heading += kappa[i] * ds;
    const Point3& q = pts.back();
    pts.push_back({q.x + ds * std::cos(mid), q.y + ds * std::sin(mid), q.z + ds * smooth[i]});
  }
  return pts;
}

std::string shapeAttribute(const std::vector<Point3>& pts, bool reversed) {
  std::string s;
  const size_t n = pts.size();
  for (size_t k = 0; k < n; ++k) {
    const Point3& p = pts[reversed ? n - 1 - k : k];
    if (!s.empty()) s += ' ';
    s += fmt("%.2f", p.x) + "," + fmt("%.2f", p.y) + "," + fmt("%.3f", p.z);
  }
  return s;
}

std::string edgeXml(const std::string& id, const std::string& from, const std::string& to,
                    const RoadSpec& spec, const std::string& shape) {
  std::string s = "    <edge id=\"" + id + "\" from=\"" + from + "\" to=\"" + to +
                  "\" priority=\"1\" numLanes=\"" + std::to_string(spec.lanes_per_direction) +
                  "\" speed=\"" + fmt("%.2f", spec.speed_mps) + "\" width=\"" +
                  fmt("%.2f", spec.lane_width_m) + "\"";
  if (!shape.empty()) s += "\n          shape=\"" + shape + "\"";
  return s + "/>\n";
}

const char* kHeader = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";

GeneratedRoad sequenceRoad(const RoadSpec& spec) {
  const std::vector<Point3> all = integrateCentreline(spec.pieces);
  // Shape points every kShapeStepM, and the end point.
  const int every = static_cast<int>(kShapeStepM / kStepM);
  std::vector<Point3> pts;
  for (size_t i = 0; i < all.size(); i += every) pts.push_back(all[i]);
  if ((all.size() - 1) % every != 0) pts.push_back(all.back());
  const Point3 a = pts.front(), b = pts.back();
  GeneratedRoad out;
  out.nodes_xml =
      std::string(kHeader) + "<!-- Generated road: " + std::to_string(spec.pieces.size()) +
      " pieces from the origin heading east. -->\n<nodes>\n" + "    <node id=\"n0\" x=\"" +
      fmt("%.2f", a.x) + "\" y=\"" + fmt("%.2f", a.y) + "\" z=\"" + fmt("%.3f", a.z) +
      "\" type=\"priority\"/>\n" + "    <node id=\"n1\" x=\"" + fmt("%.2f", b.x) + "\" y=\"" +
      fmt("%.2f", b.y) + "\" z=\"" + fmt("%.3f", b.z) + "\" type=\"priority\"/>\n</nodes>\n";
  // One edge for the whole sequence: no junction inside it, so the lines run on unbroken.
  out.edges_xml = std::string(kHeader) + "<edges>\n" +
                  edgeXml("E0", "n0", "n1", spec, shapeAttribute(pts, false));
  if (!spec.one_way) out.edges_xml += edgeXml("-E0", "n1", "n0", spec, shapeAttribute(pts, true));
  out.edges_xml += "</edges>\n";
  out.route = {"E0"};
  for (size_t i = 1; i < all.size(); ++i)
    out.route_length_m += std::hypot(all[i].x - all[i - 1].x, all[i].y - all[i - 1].y);
  return out;
}

std::string gridNode(int i, int j) {
  return "g" + std::to_string(i) + "_" + std::to_string(j);
}

GeneratedRoad gridRoad(const RoadSpec& spec) {
  const GridLayout& g = spec.grid;
  const int n = g.blocks;
  GeneratedRoad out;
  out.nodes_xml = std::string(kHeader) + "<!-- Generated junction grid: " + std::to_string(n) +
                  " x " + std::to_string(n) + " blocks of " + fmt("%.1f", g.block_m) +
                  " m. -->\n<nodes>\n";
  const std::string type = g.traffic_lights ? "traffic_light" : "priority";
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j)
      out.nodes_xml += "    <node id=\"" + gridNode(i, j) + "\" x=\"" + fmt("%.2f", i * g.block_m) +
                       "\" y=\"" + fmt("%.2f", j * g.block_m) + "\" type=\"" + type + "\"/>\n";
  out.nodes_xml += "</nodes>\n";
  out.edges_xml = std::string(kHeader) + "<edges>\n";
  const auto edge = [&](int i, int j, int k, int l) {
    const std::string a = gridNode(i, j), b = gridNode(k, l);
    out.edges_xml += edgeXml(a + b, a, b, spec, "");
  };
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) {
      if (i < n) edge(i, j, i + 1, j), edge(i + 1, j, i, j);
      if (j < n) edge(i, j, i, j + 1), edge(i, j + 1, i, j);
    }
  out.edges_xml += "</edges>\n";
  // East along a street one block in from the grid's edge, then (maybe) one turn to the far
  // edge, so that the route keeps junctions on both sides.
  const int row = n >= 2 ? (g.turn == GridLayout::Turn::kRight ? n - 1 : 1) : 0;
  const int stop_i = g.turn == GridLayout::Turn::kNone ? n : g.turn_block;
  for (int i = 0; i < stop_i; ++i) out.route.push_back(gridNode(i, row) + gridNode(i + 1, row));
  if (g.turn == GridLayout::Turn::kLeft)
    for (int j = row; j < n; ++j)
      out.route.push_back(gridNode(stop_i, j) + gridNode(stop_i, j + 1));
  if (g.turn == GridLayout::Turn::kRight)
    for (int j = row; j > 0; --j)
      out.route.push_back(gridNode(stop_i, j) + gridNode(stop_i, j - 1));
  out.route_length_m = double(out.route.size()) * g.block_m;
  return out;
}

}  // namespace

double pieceLength(const RoadPiece& p) {
  if (p.kind == RoadPiece::Kind::kStraight) return p.length_m;
  const double arc = p.length_m + 2.0 * p.transition_m;
  return p.kind == RoadPiece::Kind::kSBend ? 2.0 * arc : arc;
}

GeneratedRoad generateRoad(const RoadSpec& spec) {
  checkSpec(spec);
  return spec.layout == RoadSpec::Layout::kSequence ? sequenceRoad(spec) : gridRoad(spec);
}

}  // namespace ades::sim
