// CPU-side scene building: triangulation, dashes, mesh layout. No OpenGL.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "ades/renderer/renderer.hpp"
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

// ---- World and vehicle meshes ----------------------------------------------------------------

Eigen::Vector3d pos(const ObjectVertex& v) {
  return Eigen::Vector3d(v.position[0], v.position[1], v.position[2]);
}
Eigen::Vector3d nrm(const ObjectVertex& v) {
  return Eigen::Vector3d(v.normal[0], v.normal[1], v.normal[2]);
}

/// Every triangle of the range is wound counter-clockwise seen from where its vertices' normals
/// point (what back-face culling relies on), and has area.
void expectOutwardWinding(const std::vector<ObjectVertex>& vs, const std::vector<std::uint32_t>& is,
                          const IndexRange& r, const char* what) {
  int bad = 0;
  for (std::uint32_t k = r.first; k < r.first + r.count; k += 3) {
    const ObjectVertex &a = vs[is[k]], &b = vs[is[k + 1]], &c = vs[is[k + 2]];
    const Eigen::Vector3d n = (pos(b) - pos(a)).cross(pos(c) - pos(a));
    if (!(n.norm() > 1e-12)) {
      ++bad;
      continue;
    }
    const Eigen::Vector3d avg = nrm(a) + nrm(b) + nrm(c);
    bad += n.dot(avg) <= 0;
  }
  EXPECT_EQ(bad, 0) << what;
}

sim::Scenery oneOfEach() {
  sim::Scenery s;
  s.objects.push_back(test::sceneryObject(sim::SceneryObject::Kind::kBuilding, 100, 20, 20, 10, 15,
                                          {0.5f, 0.4f, 0.3f}, 0.3));
  s.objects.push_back(
      test::sceneryObject(sim::SceneryObject::Kind::kTree, 40, 8, 4, 4, 7, {0.1f, 0.3f, 0.1f}));
  s.objects.push_back(test::sceneryObject(sim::SceneryObject::Kind::kPole, 60, -5, 0.3, 0.3, 9,
                                          {0.4f, 0.3f, 0.2f}));
  s.objects.push_back(test::sceneryObject(sim::SceneryObject::Kind::kStreetLamp, 80, -4.5, 1.5, 0.2,
                                          8, {0.4f, 0.4f, 0.4f}, M_PI / 2));
  s.strips.push_back(test::strip(sim::RoadsideStrip::Kind::kSidewalk, 0, 200, -6.0, -3.7, 0.12));
  sim::TunnelGeometry t;
  t.centre_m = {{300, 0, 0}, {400, 0, 0}};
  t.lamp_spacing_m = 12.0;
  s.tunnels.push_back(t);
  return s;
}

TEST(BuildWorldMesh, ChunksPartitionTheTrianglesAndBoundThem) {
  const sim::Scenery scenery = oneOfEach();
  const std::vector<sim::SignInstance> signs = {test::roadSign(3, "stop", 50, -4.5, 2.0, 0.9)};
  const Eigen::Vector3d origin(100, 0, 0);
  const WorldMesh m = buildWorldMesh(scenery, signs, origin);
  EXPECT_TRUE(m.origin.isApprox(origin));
  ASSERT_GT(m.chunks.size(), 3u);  // the strip and the tunnel span several cells
  std::uint32_t next = 0;
  size_t faces = 0;
  for (const auto& ch : m.chunks) {
    // casters, others, faces: consecutive runs, chunk after chunk.
    EXPECT_EQ(ch.casters.first, next);
    EXPECT_EQ(ch.others.first, ch.casters.first + ch.casters.count);
    EXPECT_EQ(ch.faces.first, ch.others.first + ch.others.count);
    next = ch.faces.first + ch.faces.count;
    faces += ch.faces.count;
    EXPECT_GT(ch.casters.count + ch.others.count + ch.faces.count, 0u);
    for (std::uint32_t k = ch.casters.first; k < next; ++k) {
      const auto& p = m.vertices[m.indices[k]].position;
      for (int d = 0; d < 3; ++d) {
        ASSERT_GE(p[d], ch.lo[d]);
        ASSERT_LE(p[d], ch.hi[d]);
      }
    }
    for (const IndexRange* r : {&ch.casters, &ch.others, &ch.faces}) {
      expectOutwardWinding(m.vertices, m.indices, *r, "chunk");
      EXPECT_EQ(r->count % 3, 0u);
    }
  }
  EXPECT_EQ(m.tunnel_ceilings.first, next);
  EXPECT_EQ(m.tunnel_ceilings.first + m.tunnel_ceilings.count, m.indices.size());
  EXPECT_EQ(faces, 3u * 6);  // the stop sign's octagon: 6 triangles
  for (const auto i : m.indices) ASSERT_LT(i, m.vertices.size());
  // Ceiling undersides face down at the tunnel height, inside the walls.
  ASSERT_GT(m.tunnel_ceilings.count, 0u);
  for (std::uint32_t k = 0; k < m.tunnel_ceilings.count; ++k) {
    const ObjectVertex& v = m.vertices[m.indices[m.tunnel_ceilings.first + k]];
    EXPECT_NEAR(v.position[2], 5.5f, 1e-4f);
    EXPECT_NEAR(v.normal[2], -1.0f, 1e-6f);
    EXPECT_LE(std::abs(v.position[1]), 6.0f + 1e-4f);
    EXPECT_EQ(v.material[0], -1.0f);  // inside
  }
  // Lamps: one street lamp under its head (arm 1.5 m along +y from the pole), and the tunnel's
  // every 12 m from 6 m in: 6, 18, .., 90 (8 lamps).
  int street = 0, tunnel = 0;
  for (const auto& l : m.lamps) {
    if (l.tunnel) {
      ++tunnel;
      EXPECT_NEAR(l.position_m.z(), 5.5 - 0.08 - 0.2, 1e-9);
      EXPECT_NEAR(std::fmod(l.position_m.x() - 300.0 - 6.0, 12.0), 0.0, 1e-9);
    } else {
      ++street;
      EXPECT_NEAR(l.position_m.x(), 80.0, 1e-9);
      EXPECT_NEAR(l.position_m.y(), -4.5 + 1.5, 1e-9);
      EXPECT_LT(l.position_m.z(), 8.0);
      EXPECT_GT(l.position_m.z(), 7.0);
    }
  }
  EXPECT_EQ(street, 1);
  EXPECT_EQ(tunnel, 8);
}

TEST(BuildWorldMesh, SignFaceFollowsTheOutlineAndTheGroundTruthAxes) {
  sim::SignInstance s = test::roadSign(9, "speed_limit_50", 30, -4.5, 2.1, 0.8);
  s.tilt_rad = 0.2;
  s.facing_rad = 2.5;
  s.fade = 0.4;
  const sim::SignClass* cls = sim::findSignClass(s.class_id);
  ASSERT_NE(cls, nullptr);
  const auto outline = sim::signOutline(cls->shape);
  // Ground under the post: the nearest road point is at z 0.3.
  const WorldMesh m = buildWorldMesh({}, {s}, Eigen::Vector3d(10, 0, 0),
                                     {{0, 0, 0.0}, {29, -3, 0.3}, {100, 0, 1.0}});
  Eigen::Vector3d right, up, normal;
  signFaceAxes(s, right, up, normal);
  EXPECT_NEAR(normal.dot(up), 0.0, 1e-12);
  EXPECT_NEAR(normal.z(), 0.0, 1e-12);
  ASSERT_EQ(m.sign_classes, std::vector<int>{s.class_id});
  int face_vertices = 0;
  double post_lo = 1e9, post_hi = -1e9;
  std::set<std::uint32_t> seen;
  for (const auto& ch : m.chunks)
    for (std::uint32_t k = ch.casters.first; k < ch.faces.first + ch.faces.count; ++k) {
      const std::uint32_t vi = m.indices[k];
      if (!seen.insert(vi).second) continue;
      const ObjectVertex& v = m.vertices[vi];
      const Eigen::Vector3d w = pos(v) + Eigen::Vector3d(10, 0, 0);
      const bool face = k >= ch.faces.first;
      if (face) {
        ++face_vertices;
        EXPECT_EQ(v.id, kIdSignBase + 9);
        EXPECT_FLOAT_EQ(v.material[0], 0.0f);     // layer
        EXPECT_NEAR(v.material[1], 0.4f, 1e-6f);  // fade
        EXPECT_NEAR(nrm(v).dot(normal), 1.0, 1e-6);
        // On the outline: (x, y) in face units from the axes, and the picture coordinates.
        const Eigen::Vector3d d = (w - s.face_centre_m) / s.face_size_m;
        const double x = d.dot(right), y = d.dot(up);
        EXPECT_NEAR(d.dot(normal), 0.0, 1e-5);
        double best = 1e9;
        for (const auto& o : outline) best = std::min(best, std::hypot(o[0] - x, o[1] - y));
        EXPECT_LT(best, 1e-5);
        EXPECT_NEAR(v.uv[0], 0.5 - x, 1e-5);
        EXPECT_NEAR(v.uv[1], 0.5 - y, 1e-5);
      } else {
        EXPECT_EQ(v.id, kIdSignBackBase + 9);
        if (std::abs((w - s.face_centre_m).dot(normal) + kSignBackOffsetM) > 1e-4) {  // post
          post_lo = std::min(post_lo, w.z());
          post_hi = std::max(post_hi, w.z());
        }
      }
    }
  EXPECT_EQ(face_vertices, static_cast<int>(outline.size()));
  EXPECT_NEAR(post_lo, 0.3 - 0.05, 1e-5);  // into the ground under it
  EXPECT_NEAR(post_hi, 2.1, 1e-5);         // up to the face centre
}

TEST(BuildWorldMesh, SkipsDegenerateInput) {
  sim::Scenery s;
  s.objects.push_back(test::sceneryObject(sim::SceneryObject::Kind::kBuilding, 0, 0, 0, 10, 10,
                                          {0.5f, 0.5f, 0.5f}));  // no length
  s.objects.push_back(test::sceneryObject(sim::SceneryObject::Kind::kTree, 0, 0, 4, 4, std::nan(""),
                                          {0.5f, 0.5f, 0.5f}));
  sim::RoadsideStrip bad;
  bad.left_m = {{0, 0, 0}, {1, 0, 0}};
  bad.right_m = {{0, 1, 0}};
  s.strips.push_back(bad);
  sim::TunnelGeometry t;
  t.centre_m = {{0, 0, 0}};
  s.tunnels.push_back(t);
  sim::SignInstance sign = test::roadSign(1, "stop", 0, 0);
  sign.face_size_m = -1;
  const WorldMesh m = buildWorldMesh(s, {sign}, Eigen::Vector3d::Zero());
  EXPECT_TRUE(m.indices.empty());
  EXPECT_TRUE(m.chunks.empty());
  EXPECT_TRUE(m.lamps.empty());
}

TEST(BuildWorldMesh, BuildingsHaveWindowsOnTheirWallsAndSceneryIds) {
  sim::Scenery s;
  // Inside one 32 m cell: centre (16, 16), half diagonal 11.2 m.
  s.objects.push_back(test::sceneryObject(sim::SceneryObject::Kind::kBuilding, 16, 16, 20, 10, 15,
                                          {0.5f, 0.4f, 0.3f}, 0.4));
  const WorldMesh m = buildWorldMesh(s, {}, Eigen::Vector3d::Zero());
  ASSERT_EQ(m.chunks.size(), 1u);
  EXPECT_EQ(m.chunks[0].casters.count, 5u * 6);  // four walls and a roof
  for (std::uint32_t k = 0; k < m.chunks[0].casters.count; ++k) {
    const ObjectVertex& v = m.vertices[m.indices[k]];
    EXPECT_EQ(v.id, kIdScenery);
    if (std::abs(v.normal[2]) < 1e-6f) {  // a wall: windows, facade coordinates in metres
      EXPECT_EQ(v.material[0], 1.0f);
      EXPECT_NEAR(v.uv[1], v.position[2], 1e-5f);
      EXPECT_TRUE(v.uv[0] == 0.0f || std::abs(v.uv[0] - 20.0f) < 1e-4f ||
                  std::abs(v.uv[0] - 10.0f) < 1e-4f);
    } else {
      EXPECT_NEAR(v.normal[2], 1.0f, 1e-6f);
      EXPECT_NEAR(v.position[2], 15.0f, 1e-5f);
      EXPECT_EQ(v.material[0], 0.0f);
    }
  }
  EXPECT_NEAR(m.chunks[0].hi[2], 15.0f, 1e-5f);
  // The bounds of the turned box: its corners' extent about the centre.
  const double ext_x = 10.0 * std::cos(0.4) + 5.0 * std::sin(0.4);
  EXPECT_NEAR(m.chunks[0].hi[0], 16.0 + ext_x, 1e-4);
  EXPECT_NEAR(m.chunks[0].lo[0], 16.0 - ext_x, 1e-4);
}

TEST(BuildVehicleMeshes, UnitShapesFillTheirBoxesAndFaceOutward) {
  const VehicleMeshes v = buildVehicleMeshes();
  for (const auto& [r, name] :
       {std::pair{v.car, "car"}, std::pair{v.truck, "truck"}, std::pair{v.car_shadow, "car shadow"},
        std::pair{v.truck_shadow, "truck shadow"}}) {
    ASSERT_GT(r.count, 0u) << name;
    expectOutwardWinding(v.vertices, v.indices, r, name);
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
    bool tinted = false;
    for (std::uint32_t k = r.first; k < r.first + r.count; ++k) {
      const ObjectVertex& vx = v.vertices[v.indices[k]];
      lo = lo.cwiseMin(pos(vx));
      hi = hi.cwiseMax(pos(vx));
      tinted = tinted || vx.material[3] == 1.0f;
      EXPECT_EQ(vx.id, 0);
    }
    // Front bumper at x = 0, rear at -1, width and height the unit box (lamps stand 2-5 mm
    // proud of the body, side windows 3 mm).
    EXPECT_NEAR(hi.x(), 0.0, 0.005) << name;
    EXPECT_NEAR(lo.x(), -1.0, 0.005) << name;
    EXPECT_NEAR(hi.y(), 0.5, 0.005) << name;
    EXPECT_NEAR(lo.y(), -0.5, 0.005) << name;
    EXPECT_NEAR(hi.z(), 1.0, 1e-9) << name;
    if (r.first < v.car_shadow.first) {  // the shapes stand on their wheels, bodies tinted
      EXPECT_NEAR(lo.z(), 0.0, 1e-6) << name;
      EXPECT_TRUE(tinted) << name;
    } else {  // the shadow proxies: body boxes, no wheels
      EXPECT_NEAR(lo.z(), 0.1, 0.031) << name;
    }
  }
  EXPECT_LT(v.car_shadow.count, v.car.count / 3);
}

}  // namespace
}  // namespace ades::renderer
