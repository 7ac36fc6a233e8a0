#include <gtest/gtest.h>

#include <cmath>

#include "ades/ground_truth/lane_ground_truth.hpp"
#include "ades/sim/world.hpp"
#include "road_fixture.hpp"

namespace ades::ground_truth {
namespace {

sim::VehiclePose poseAt(double x, double y, double heading, const std::string& lane) {
  sim::VehiclePose p;
  p.x_m = x;
  p.y_m = y;
  p.heading_rad = heading;
  p.lane_id = lane;
  return p;
}

// With a level camera, a ground line at lateral offset L (right positive) from the camera
// projects through the principal point with du/dv = L / h: an analytic reference that does not
// go through the projection code.
pipeline::PolarLine analyticLine(const sim::PinholeCamera& cam, double lateral_right_m) {
  const double h = cam.params().mount_height_m;
  const cv::Point2d a(cam.cx(), cam.cy());
  const cv::Point2d b(cam.cx() + 100.0 * lateral_right_m / h, cam.cy() + 100.0);
  return pipeline::lineThroughPixels(a, b, pipeline::thesisReference(cam.width(), cam.height()));
}

const LaneBoundaryGt* byId(const std::vector<LaneBoundaryGt>& gt, const std::string& id) {
  for (const auto& g : gt)
    if (g.boundary_id == id) return &g;
  return nullptr;
}

TEST(LaneGroundTruth, StraightRoadMatchesAnalyticProjection) {
  const auto net = testing::straightTwoWayRoad();
  sim::CameraParams cp;
  cp.pitch_deg = 0.0;
  cp.forward_offset_m = 0.0;
  sim::PinholeCamera cam(cp);
  const auto ego = poseAt(100, -1.75, 0.0, "E0_0");
  cam.setVehiclePose(ego);
  const auto gt = computeLaneGroundTruth(net, cam, ego);
  ASSERT_EQ(gt.size(), 3u);

  struct Expect {
    const char* id;
    double lateral_right;
    bool left, right;
  };
  // E0:0 right edge (y = -3.5), E0:1 left of E0 -> emitted by -E0 as -E0:1 (centre, y = 0),
  // -E0:0 far left edge (y = 3.5).
  for (const Expect& e : {Expect{"E0:0", 1.75, false, true}, Expect{"-E0:1", -1.75, true, false},
                          Expect{"-E0:0", -5.25, false, false}}) {
    const LaneBoundaryGt* g = byId(gt, e.id);
    ASSERT_NE(g, nullptr) << e.id;
    const auto ref = analyticLine(cam, e.lateral_right);
    const auto d = pipeline::polarDelta(g->line, ref);
    EXPECT_LT(d.dtheta_deg, 0.05) << e.id;
    EXPECT_LT(d.dr_px, 0.1) << e.id;
    EXPECT_EQ(g->ego_left, e.left) << e.id;
    EXPECT_EQ(g->ego_right, e.right) << e.id;
    EXPECT_EQ(g->bounds_ego, e.left || e.right) << e.id;
    for (const auto& q : g->image_polyline) {
      EXPECT_GE(q.y, cam.height() - pipeline::kLaneRoiRows - 0.5 - 1e-9);
      EXPECT_LE(q.y, cam.height() - 0.5 + 1e-9);
      EXPECT_GE(q.x, -0.5 - 1e-9);
      EXPECT_LE(q.x, cam.width() - 0.5 + 1e-9);
    }
  }
  EXPECT_EQ(byId(gt, "-E0:1")->type, sim::MarkingType::kCentre);
  EXPECT_EQ(byId(gt, "E0:0")->type, sim::MarkingType::kSolid);
}

TEST(LaneGroundTruth, OppositeDirectionSwapsCentreSide) {
  const auto net = testing::straightTwoWayRoad();
  sim::PinholeCamera cam;
  const auto ego = poseAt(1500, 1.75, M_PI, "-E0_0");
  cam.setVehiclePose(ego);
  const auto gt = computeLaneGroundTruth(net, cam, ego);
  const LaneBoundaryGt* centre = byId(gt, "-E0:1");
  ASSERT_NE(centre, nullptr);
  EXPECT_TRUE(centre->ego_left);
  EXPECT_FALSE(centre->ego_right);
  const LaneBoundaryGt* own_edge = byId(gt, "-E0:0");
  ASSERT_NE(own_edge, nullptr);
  EXPECT_TRUE(own_edge->ego_right);
}

TEST(LaneGroundTruth, RolesFollowTheEgoLaneThroughALaneChange) {
  // A change from E0_0 to E0_1 on a 2+2 road: the dashed line between them, E0:1, is the ego
  // lane's left boundary before the change and its right boundary after it; the sides switch
  // when the pose's lane does (SUMO switches it when the ego's centre crosses the line).
  const auto net = testing::straightFourLaneRoad();
  sim::PinholeCamera cam;
  struct Step {
    double y;          // m, ego position
    const char* lane;  // the pose's lane
    const char* left;  // expected ego_left boundary
    const char* right;
  };
  for (const Step& s :
       {Step{-5.25, "E0_0", "E0:1", "E0:0"}, Step{-3.6, "E0_0", "E0:1", "E0:0"},
        Step{-3.4, "E0_1", "-E0:2", "E0:1"}, Step{-1.75, "E0_1", "-E0:2", "E0:1"}}) {
    const auto ego = poseAt(100, s.y, 0.0, s.lane);
    cam.setVehiclePose(ego);
    const auto gt = computeLaneGroundTruth(net, cam, ego);
    std::string left, right;
    int bounding = 0;
    for (const auto& g : gt) {
      if (g.ego_left) left += g.boundary_id;
      if (g.ego_right) right += g.boundary_id;
      bounding += g.bounds_ego;
    }
    EXPECT_EQ(left, s.left) << "y " << s.y;
    EXPECT_EQ(right, s.right) << "y " << s.y;
    EXPECT_EQ(bounding, 2) << "y " << s.y;
    ASSERT_NE(byId(gt, "E0:1"), nullptr) << "y " << s.y;
    EXPECT_EQ(byId(gt, "E0:1")->type, sim::MarkingType::kDashed);
  }
}

TEST(LaneGroundTruth, NothingBehindOrBesideTheCamera) {
  const auto net = testing::straightTwoWayRoad(3.5, 200.0);
  sim::PinholeCamera cam;
  // Past the end of the road, looking on: the road is behind.
  auto ego = poseAt(260, -1.75, 0.0, "");
  cam.setVehiclePose(ego);
  EXPECT_TRUE(computeLaneGroundTruth(net, cam, ego).empty());
  // Looking across the road from far away to the side: lines run horizontally in the image,
  // spanning fewer rows than min_visible_rows.
  ego = poseAt(100, -400, M_PI / 2, "");
  cam.setVehiclePose(ego);
  for (const auto& g : computeLaneGroundTruth(net, cam, ego)) EXPECT_GE(g.visible_rows, 20.0);
}

TEST(LaneGroundTruth, MinVisibleRowsFilters) {
  const auto net = testing::straightTwoWayRoad();
  sim::PinholeCamera cam;
  const auto ego = poseAt(100, -1.75, 0.0, "E0_0");
  cam.setVehiclePose(ego);
  LaneGtParams p;
  const auto all = computeLaneGroundTruth(net, cam, ego, p);
  ASSERT_FALSE(all.empty());
  double min_rows = 1e9;
  for (const auto& g : all) min_rows = std::min(min_rows, g.visible_rows);
  p.min_visible_rows = min_rows + 1.0;
  EXPECT_EQ(computeLaneGroundTruth(net, cam, ego, p).size(), all.size() - 1);
}

}  // namespace
}  // namespace ades::ground_truth

namespace ades::ground_truth {
namespace {

TEST(LaneGroundTruth, OcclusionAndColour) {
  const auto net = testing::straightTwoWayRoad();
  sim::PinholeCamera cam;
  sim::VehiclePose ego;
  ego.x_m = 100;
  ego.y_m = -1.75;
  ego.lane_id = "E0_0";
  cam.setVehiclePose(ego);
  cv::Mat ids(cam.height(), cam.width(), CV_32SC1, cv::Scalar(0));
  const auto style = sim::markingPreset("yellow_centre");
  const auto open = computeLaneGroundTruth(net, cam, ego, ids, style);
  ASSERT_EQ(open.size(), 3u);
  for (const auto& g : open) {
    EXPECT_DOUBLE_EQ(g.visible_fraction, 1.0);
    EXPECT_EQ(g.colour, g.type == sim::MarkingType::kCentre ? "yellow" : "white");
  }
  // A vehicle covering the image right of the vanishing point hides the right edge line.
  ids(cv::Rect(254, 0, cam.width() - 254, cam.height())).setTo(sim::kIdVehicleBase);
  const auto hidden = computeLaneGroundTruth(net, cam, ego, ids, style);
  for (const auto& g : hidden) EXPECT_NE(g.boundary_id, "E0:0");
  EXPECT_EQ(hidden.size(), 2u);
  LaneGtParams keep_all;
  keep_all.min_visible_fraction = 0.0;
  const auto all = computeLaneGroundTruth(net, cam, ego, ids, style, keep_all);
  ASSERT_EQ(all.size(), 3u);
  for (const auto& g : all)
    if (g.boundary_id == "E0:0") {
      EXPECT_LT(g.visible_fraction, 0.05);
    }
}

}  // namespace
}  // namespace ades::ground_truth
