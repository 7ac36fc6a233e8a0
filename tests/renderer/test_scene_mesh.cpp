// CPU-side scene building: triangulation, dashes, mesh layout. No OpenGL.
#include <gtest/gtest.h>

#include <cmath>

#include "ades/renderer/scene_mesh.hpp"
#include "test_scenes.hpp"

namespace ades::renderer {
namespace {

double triArea(const std::vector<Eigen::Vector2d>& p, const std::array<int, 3>& t) {
  const Eigen::Vector2d a = p[t[0]], b = p[t[1]], c = p[t[2]];
  return 0.5 * ((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x());
}

double polygonArea(const std::vector<Eigen::Vector2d>& p) {
  double a = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    const auto& u = p[i];
    const auto& v = p[(i + 1) % p.size()];
    a += u.x() * v.y() - u.y() * v.x();
  }
  return 0.5 * std::abs(a);
}

bool insideOrOn(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& q) {
  bool in = false;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const auto& a = poly[i];
    const auto& b = poly[j];
    if ((a.y() > q.y()) != (b.y() > q.y()) &&
        q.x() < (b.x() - a.x()) * (q.y() - a.y()) / (b.y() - a.y()) + a.x())
      in = !in;
  }
  return in;
}

void expectExactTriangulation(const std::vector<Eigen::Vector2d>& outline,
                              const std::vector<Eigen::Vector2d>& polygon_for_area) {
  const auto tris = triangulatePolygon(outline);
  ASSERT_FALSE(tris.empty());
  double sum = 0;
  double abs_sum = 0;
  for (const auto& t : tris) {
    const double a = triArea(outline, t);
    sum += a;
    abs_sum += std::abs(a);
    // Every triangle lies inside the polygon (checked at its centroid).
    const Eigen::Vector2d c = (outline[t[0]] + outline[t[1]] + outline[t[2]]) / 3.0;
    EXPECT_TRUE(insideOrOn(polygon_for_area, c)) << c.transpose();
  }
  // Same orientation for all and no overlap: the areas add up to the polygon's.
  EXPECT_NEAR(std::abs(sum), polygonArea(polygon_for_area), 1e-9);
  EXPECT_NEAR(abs_sum, polygonArea(polygon_for_area), 1e-9);
}

TEST(TriangulatePolygon, NonConvexClockwiseClosedOutline) {
  // An L, clockwise, closed with the first point repeated (as SUMO shapes may be).
  const std::vector<Eigen::Vector2d> l = {{0, 0}, {0, 10}, {4, 10}, {4, 4}, {10, 4}, {10, 0}};
  std::vector<Eigen::Vector2d> closed = l;
  closed.push_back(l.front());
  expectExactTriangulation(closed, l);
  EXPECT_EQ(triangulatePolygon(closed).size(), l.size() - 2);
}

TEST(TriangulatePolygon, CombWithCollinearAndRepeatedPoints) {
  // A U with a notch, counter-clockwise, with a repeated point and collinear points.
  const std::vector<Eigen::Vector2d> u = {{0, 0}, {5, 0}, {5, 0},  {10, 0}, {10, 10}, {7, 10},
                                          {7, 3}, {3, 3}, {3, 10}, {0, 10}, {0, 5}};
  std::vector<Eigen::Vector2d> clean = {{0, 0}, {10, 0}, {10, 10}, {7, 10},
                                        {7, 3}, {3, 3},  {3, 10},  {0, 10}};
  expectExactTriangulation(u, clean);
}

TEST(TriangulatePolygon, DegenerateInputGivesNothing) {
  EXPECT_TRUE(triangulatePolygon({}).empty());
  EXPECT_TRUE(triangulatePolygon({{0, 0}, {1, 1}}).empty());
  EXPECT_TRUE(triangulatePolygon({{0, 0}, {1, 1}, {2, 2}, {0, 0}}).empty());  // no area
}

double length(const std::vector<Eigen::Vector3d>& l) {
  double s = 0;
  for (size_t i = 1; i < l.size(); ++i) s += (l[i] - l[i - 1]).norm();
  return s;
}

TEST(DashPieces, DashesRunOnAcrossVertices) {
  // 10 m along +x, then 10 m along +y; 3 m dashes, 5 m gaps: [0,3], [8,11], [16,19].
  const std::vector<Eigen::Vector3d> line = {{0, 0, 0}, {10, 0, 0}, {10, 10, 0}};
  const auto d = dashPieces(line, 3.0, 5.0);
  ASSERT_EQ(d.size(), 3u);
  for (const auto& p : d) EXPECT_NEAR(length(p), 3.0, 1e-9);
  EXPECT_TRUE(d[0].front().isApprox(Eigen::Vector3d(0, 0, 0)));
  EXPECT_TRUE(d[0].back().isApprox(Eigen::Vector3d(3, 0, 0)));
  // The second dash bends round the corner: it keeps the vertex.
  ASSERT_EQ(d[1].size(), 3u);
  EXPECT_TRUE(d[1][0].isApprox(Eigen::Vector3d(8, 0, 0)));
  EXPECT_TRUE(d[1][1].isApprox(Eigen::Vector3d(10, 0, 0)));
  EXPECT_TRUE(d[1][2].isApprox(Eigen::Vector3d(10, 1, 0)));
  EXPECT_TRUE(d[2].front().isApprox(Eigen::Vector3d(10, 6, 0)));
  EXPECT_TRUE(d[2].back().isApprox(Eigen::Vector3d(10, 9, 0)));
}

TEST(DashPieces, LastDashIsCutAndEdgeCases) {
  const std::vector<Eigen::Vector3d> line = {{0, 0, 0}, {10, 0, 0}};
  const auto d = dashPieces(line, 3.0, 5.0);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_NEAR(length(d[1]), 2.0, 1e-9);  // [8, 10]
  EXPECT_EQ(dashPieces(line, 3.0, 0.0).size(), 1u);
  EXPECT_TRUE(dashPieces(line, 0.0, 5.0).empty());
  EXPECT_TRUE(dashPieces({{1, 1, 0}}, 3.0, 5.0).empty());
}

TEST(BuildSceneMesh, LayoutOfTheStraightRoad) {
  const sim::RoadNetwork net = test::straightRoad(2000.0, 3.5);
  ASSERT_EQ(net.boundaries.size(), 3u);  // two edge lines, one centre line
  const SceneMesh m = buildSceneMesh(net, sim::MarkingStyle{});
  EXPECT_EQ(m.markings.first, 0u);
  EXPECT_EQ(m.asphalt.first, m.markings.count);
  EXPECT_EQ(m.ground.first, m.asphalt.first + m.asphalt.count);
  EXPECT_EQ(m.ground.first + m.ground.count, m.indices.size());
  EXPECT_GT(m.markings.count, 0u);
  EXPECT_GT(m.asphalt.count, 0u);
  for (const auto i : m.indices) ASSERT_LT(i, m.vertices.size());
  EXPECT_NEAR(m.origin.x(), 1000.0, 1e-9);  // bbox centre incl. the junction pads
  // Marking vertices are stripe edges 7.5 cm from their centre line; others carry no lateral.
  float min_x = 1e9f, max_x = -1e9f;
  for (std::uint32_t k = 0; k < m.indices.size(); ++k) {
    const MeshVertex& v = m.vertices[m.indices[k]];
    const Eigen::Vector3f lat(v.lateral[0], v.lateral[1], v.lateral[2]);
    if (k < m.markings.count) {
      EXPECT_NEAR(lat.norm(), 0.075f, 1e-5f);
      EXPECT_EQ(std::abs(v.across), 1.0f);
    } else {
      EXPECT_EQ(lat.norm(), 0.0f);
      EXPECT_EQ(v.across, 0.0f);
    }
    if (k >= m.ground.first) {
      min_x = std::min(min_x, v.position[0]);
      max_x = std::max(max_x, v.position[0]);
      EXPECT_NEAR(v.position[2], -0.02f, 1e-6f);
    }
  }
  // Ground: bbox (-4 .. 2004 m) plus 1000 m each side, relative to the origin.
  EXPECT_NEAR(min_x, -4.0 - 1000.0 - 1000.0, 1e-3);
  EXPECT_NEAR(max_x, 2004.0 + 1000.0 - 1000.0, 1e-3);
}

TEST(BuildSceneMesh, MarkingTypes) {
  sim::RoadNetwork net;
  sim::LaneBoundary b;
  b.polyline = {{0, 0, 0}, {80, 0, 0}};
  for (const auto t : {sim::MarkingType::kNone, sim::MarkingType::kSolid, sim::MarkingType::kDashed,
                       sim::MarkingType::kCentre}) {
    b.type = t;
    net.boundaries.push_back(b);
  }
  sim::MarkingStyle style;
  style.centre_colour = {0.8f, 0.6f, 0.1f};
  const auto count = [&](const sim::RoadNetwork& n, const sim::MarkingStyle& s) {
    return buildSceneMesh(n, s).markings.count / 6;  // quads
  };
  auto only = [&](sim::MarkingType t) {
    sim::RoadNetwork n;
    b.type = t;
    n.boundaries = {b};
    return n;
  };
  EXPECT_EQ(count(only(sim::MarkingType::kNone), style), 0u);
  EXPECT_EQ(count(only(sim::MarkingType::kSolid), style), 4u);    // 80 m in 20 m segments
  EXPECT_EQ(count(only(sim::MarkingType::kDashed), style), 10u);  // 10 dashes of 3 m
  EXPECT_EQ(count(only(sim::MarkingType::kCentre), style), 4u);   // solid by default
  style.centre_dashed = true;
  EXPECT_EQ(count(only(sim::MarkingType::kCentre), style), 10u);
  const SceneMesh m = buildSceneMesh(only(sim::MarkingType::kCentre), style);
  EXPECT_EQ(m.vertices[m.indices[0]].albedo, style.centre_colour);
  EXPECT_EQ(count(net, style), 4u + 10u + 10u);
}

}  // namespace
}  // namespace ades::renderer
