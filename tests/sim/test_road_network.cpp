// Geometry of lane borders without SUMO: offsetPolyline, linkOppositeEdges, deriveBoundaries.
#include "ades/sim/road_network.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace ades::sim {
namespace {

using Points = std::vector<Eigen::Vector3d>;

void expectPoint(const Eigen::Vector3d& actual, double x, double y, double z = 0.0,
                 double tol = 1e-9) {
  EXPECT_NEAR(actual.x(), x, tol);
  EXPECT_NEAR(actual.y(), y, tol);
  EXPECT_NEAR(actual.z(), z, tol);
}

// ---------------------------------------------------------------------------------------------
// offsetPolyline

TEST(OffsetPolyline, StraightLineMovesToTheLeftForPositiveOffsets) {
  const Points east = {{0, 0, 0}, {10, 0, 0}};
  const Points left = offsetPolyline(east, 2.0);
  ASSERT_EQ(left.size(), 2u);
  expectPoint(left[0], 0, 2);  // left of +x is +y
  expectPoint(left[1], 10, 2);
  const Points right = offsetPolyline(east, -1.5);
  ASSERT_EQ(right.size(), 2u);
  expectPoint(right[0], 0, -1.5);
  expectPoint(right[1], 10, -1.5);
}

TEST(OffsetPolyline, DirectionDecidesTheSide) {
  // Driving west, the left is south.
  const Points west = {{10, 0, 0}, {0, 0, 0}};
  const Points left = offsetPolyline(west, 1.0);
  expectPoint(left[0], 10, -1);
  expectPoint(left[1], 0, -1);
  // Driving north, the left is west.
  const Points north = {{0, 0, 0}, {0, 5, 0}};
  const Points left_n = offsetPolyline(north, 1.0);
  expectPoint(left_n[0], -1, 0);
  expectPoint(left_n[1], -1, 5);
}

TEST(OffsetPolyline, KeepsHeightAndCollinearPoints) {
  const Points line = {{0, 0, 1}, {5, 0, 2}, {10, 0, 3}};
  const Points out = offsetPolyline(line, 1.0);
  ASSERT_EQ(out.size(), 3u);
  expectPoint(out[0], 0, 1, 1);
  expectPoint(out[1], 5, 1, 2);  // no mitre scaling on a straight joint
  expectPoint(out[2], 10, 1, 3);
}

TEST(OffsetPolyline, RightAngleCornerIsMitred) {
  // East 10 m, then north 10 m: a left turn.
  const Points l = {{0, 0, 0}, {10, 0, 0}, {10, 10, 0}};
  // Inside of the turn: the corner point lies on the bisector at offset * sqrt(2), so both
  // offset segments stay exactly 1 m from the centreline.
  const Points inner = offsetPolyline(l, 1.0);
  ASSERT_EQ(inner.size(), 3u);
  expectPoint(inner[0], 0, 1);
  expectPoint(inner[1], 9, 1);
  expectPoint(inner[2], 9, 10);
  const Points outer = offsetPolyline(l, -1.0);
  ASSERT_EQ(outer.size(), 3u);
  expectPoint(outer[0], 0, -1);
  expectPoint(outer[1], 11, -1);
  expectPoint(outer[2], 11, 10);
}

TEST(OffsetPolyline, RepeatedCornerVertexKeepsTheMitre) {
  const Points l = {{0, 0, 0}, {10, 0, 0}, {10, 0, 0}, {10, 10, 0}};
  const Points inner = offsetPolyline(l, 1.0);
  ASSERT_EQ(inner.size(), 4u);
  expectPoint(inner[0], 0, 1);
  expectPoint(inner[1], 9, 1);
  expectPoint(inner[2], 9, 1);
  expectPoint(inner[3], 9, 10);
}

TEST(OffsetPolyline, SharpCornerMitreIsCappedAtFourTimesTheOffset) {
  // Nearly a reversal: an uncapped mitre would shoot ~20 m away from the vertex.
  const Points l = {{0, 0, 0}, {10, 0, 0}, {0, 1, 0}};
  const Points out = offsetPolyline(l, 1.0);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_NEAR((out[1] - l[1]).norm(), 4.0, 1e-9);
  // The end points are offset by exactly 1 m along their segment's normal.
  EXPECT_NEAR((out[0] - l[0]).norm(), 1.0, 1e-9);
  EXPECT_NEAR((out[2] - l[2]).norm(), 1.0, 1e-9);
}

TEST(OffsetPolyline, DegenerateInputs) {
  EXPECT_TRUE(offsetPolyline({}, 1.0).empty());
  const Points one = offsetPolyline({{3, 4, 5}}, 1.0);
  ASSERT_EQ(one.size(), 1u);
  expectPoint(one[0], 3, 4, 5);  // no direction: left where it is
}

// ---------------------------------------------------------------------------------------------
// A hand-made network: lanes as SUMO lays them out ("right" spread: an edge's lanes lie to the
// right of the line between its junctions).

LaneGeometry lane(const std::string& edge, int index, Points shape, double width = 3.5) {
  LaneGeometry l;
  l.id = edge + "_" + std::to_string(index);
  l.edge_id = edge;
  l.index = index;
  l.shape = std::move(shape);
  l.width_m = width;
  return l;
}

void addEdge(RoadNetwork& net, const std::string& id, const std::string& from,
             const std::string& to, std::vector<LaneGeometry> lanes) {
  EdgeGeometry e;
  e.id = id;
  e.from_junction = from;
  e.to_junction = to;
  for (auto& l : lanes) {
    e.lanes.push_back(static_cast<int>(net.lanes.size()));
    net.lanes.push_back(std::move(l));
  }
  net.edges.push_back(std::move(e));
}

/// "east": 2 lanes J0 -> J1 along y < 0; "west": 1 lane J1 -> J0 along y > 0.
RoadNetwork twoWayRoad(double west_gap_m = 0.0) {
  RoadNetwork net;
  addEdge(net, "east", "J0", "J1",
          {lane("east", 0, {{0, -5.25, 0}, {100, -5.25, 0}}),
           lane("east", 1, {{0, -1.75, 0}, {100, -1.75, 0}})});
  const double y = 1.75 + west_gap_m;
  addEdge(net, "west", "J1", "J0", {lane("west", 0, {{100, y, 0}, {0, y, 0}})});
  return net;
}

const LaneBoundary* findBoundary(const std::vector<LaneBoundary>& bs, const std::string& id) {
  for (const auto& b : bs)
    if (b.id == id) return &b;
  return nullptr;
}

TEST(LinkOppositeEdges, PairsTheTwoDirectionsOfARoad) {
  RoadNetwork net = twoWayRoad();
  linkOppositeEdges(net);
  EXPECT_EQ(net.findEdge("east")->opposite_edge, "west");
  EXPECT_EQ(net.findEdge("west")->opposite_edge, "east");
}

TEST(LinkOppositeEdges, RespectsTheTolerance) {
  // A 2 m median: the left borders are 2 m apart.
  RoadNetwork net = twoWayRoad(2.0);
  linkOppositeEdges(net);
  EXPECT_EQ(net.findEdge("east")->opposite_edge, "");
  EXPECT_EQ(net.findEdge("west")->opposite_edge, "");
  linkOppositeEdges(net, 2.5);
  EXPECT_EQ(net.findEdge("east")->opposite_edge, "west");
}

TEST(LinkOppositeEdges, NeedsReversedJunctions) {
  RoadNetwork net = twoWayRoad();
  net.edges[1].from_junction = "J0";  // same direction as "east": not an opposite
  net.edges[1].to_junction = "J1";
  net.edges[0].opposite_edge = "stale";
  linkOppositeEdges(net);
  EXPECT_EQ(net.findEdge("east")->opposite_edge, "");  // cleared, not kept
  EXPECT_EQ(net.findEdge("west")->opposite_edge, "");
}

TEST(LinkOppositeEdges, WorksOnCurvedRoads) {
  // A two-way road with a 90 degree left bend (for the eastbound direction) at (50, 0).
  RoadNetwork net;
  addEdge(net, "a", "J0", "J1", {lane("a", 0, {{0, -1.75, 0}, {51.75, -1.75, 0}, {51.75, 50, 0}})});
  addEdge(net, "b", "J1", "J0", {lane("b", 0, {{48.25, 50, 0}, {48.25, 1.75, 0}, {0, 1.75, 0}})});
  linkOppositeEdges(net);
  EXPECT_EQ(net.findEdge("a")->opposite_edge, "b");
  EXPECT_EQ(net.findEdge("b")->opposite_edge, "a");
}

TEST(DeriveBoundaries, TwoWayRoadHasSolidEdgesDashedDividerAndOneCentreLine) {
  RoadNetwork net = twoWayRoad();
  linkOppositeEdges(net);
  const auto bs = deriveBoundaries(net);
  // east: k = 0 (solid), 1 (dashed), 2 (centre); west: k = 0 (solid); west's k = 1 is the
  // same centre line and is left out.
  ASSERT_EQ(bs.size(), 4u);

  const LaneBoundary* e0 = findBoundary(bs, "east:0");
  ASSERT_NE(e0, nullptr);
  EXPECT_EQ(e0->type, MarkingType::kSolid);
  EXPECT_EQ(e0->edge_id, "east");
  EXPECT_EQ(e0->left_lane, "east_0");
  EXPECT_EQ(e0->right_lane, "");
  ASSERT_EQ(e0->polyline.size(), 2u);
  expectPoint(e0->polyline[0], 0, -7.0);
  expectPoint(e0->polyline[1], 100, -7.0);

  const LaneBoundary* e1 = findBoundary(bs, "east:1");
  ASSERT_NE(e1, nullptr);
  EXPECT_EQ(e1->type, MarkingType::kDashed);
  EXPECT_EQ(e1->right_lane, "east_0");
  EXPECT_EQ(e1->left_lane, "east_1");
  expectPoint(e1->polyline[0], 0, -3.5);

  const LaneBoundary* centre = findBoundary(bs, "east:2");
  ASSERT_NE(centre, nullptr);
  EXPECT_EQ(centre->type, MarkingType::kCentre);
  EXPECT_EQ(centre->right_lane, "east_1");
  EXPECT_EQ(centre->left_lane, "west_0");
  expectPoint(centre->polyline.front(), 0, 0);
  expectPoint(centre->polyline.back(), 100, 0);
  EXPECT_EQ(findBoundary(bs, "west:1"), nullptr);

  const LaneBoundary* w0 = findBoundary(bs, "west:0");
  ASSERT_NE(w0, nullptr);
  EXPECT_EQ(w0->type, MarkingType::kSolid);
  EXPECT_EQ(w0->left_lane, "west_0");
  expectPoint(w0->polyline.front(), 100, 3.5);  // right of westbound is north
}

TEST(DeriveBoundaries, CentreLineComesFromTheEdgeWhoseIdSortsFirst) {
  RoadNetwork net = twoWayRoad();
  // Swap the ids' order: now "a_west" < "b_east".
  net.edges[0].id = "b_east";
  net.edges[1].id = "a_west";
  for (auto& l : net.lanes) l.edge_id = l.edge_id == "east" ? "b_east" : "a_west";
  linkOppositeEdges(net);
  const auto bs = deriveBoundaries(net);
  ASSERT_EQ(bs.size(), 4u);
  int centres = 0;
  for (const auto& b : bs) {
    if (b.type != MarkingType::kCentre) continue;
    ++centres;
    EXPECT_EQ(b.id, "a_west:1");
    EXPECT_EQ(b.edge_id, "a_west");
    EXPECT_EQ(b.right_lane, "west_0");
    EXPECT_EQ(b.left_lane, "east_1");  // the opposite edge's leftmost lane
    expectPoint(b.polyline.front(), 100, 0);
  }
  EXPECT_EQ(centres, 1);
}

TEST(DeriveBoundaries, EdgeWithoutOppositeGetsSolidLeftBorder) {
  RoadNetwork net = twoWayRoad(3.0);  // too far apart to pair
  linkOppositeEdges(net);
  const auto bs = deriveBoundaries(net);
  ASSERT_EQ(bs.size(), 5u);  // east: 3, west: 2
  const LaneBoundary* e2 = findBoundary(bs, "east:2");
  ASSERT_NE(e2, nullptr);
  EXPECT_EQ(e2->type, MarkingType::kSolid);
  EXPECT_EQ(e2->right_lane, "east_1");
  EXPECT_EQ(e2->left_lane, "");
  const LaneBoundary* w1 = findBoundary(bs, "west:1");
  ASSERT_NE(w1, nullptr);
  EXPECT_EQ(w1->type, MarkingType::kSolid);
}

TEST(DeriveBoundaries, FollowsCurvedLanes) {
  RoadNetwork net;
  addEdge(net, "a", "J0", "J1", {lane("a", 0, {{0, -1.75, 0}, {51.75, -1.75, 0}, {51.75, 50, 0}})});
  const auto bs = deriveBoundaries(net);
  ASSERT_EQ(bs.size(), 2u);
  const LaneBoundary* right = findBoundary(bs, "a:0");
  ASSERT_NE(right, nullptr);
  ASSERT_EQ(right->polyline.size(), 3u);
  expectPoint(right->polyline[1], 53.5, -3.5);  // outside of the bend, mitred
  const LaneBoundary* left = findBoundary(bs, "a:1");
  ASSERT_NE(left, nullptr);
  expectPoint(left->polyline[1], 50, 0);  // inside of the bend
}

TEST(MarkingType, Names) {
  EXPECT_STREQ(toString(MarkingType::kNone), "none");
  EXPECT_STREQ(toString(MarkingType::kSolid), "solid");
  EXPECT_STREQ(toString(MarkingType::kDashed), "dashed");
  EXPECT_STREQ(toString(MarkingType::kCentre), "centre");
}

}  // namespace
}  // namespace ades::sim
