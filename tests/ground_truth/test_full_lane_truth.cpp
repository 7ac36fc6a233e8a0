// The full-lane truth: each boundary's whole visible image polyline, near to far, against
// projections written out here (not through the camera code), with the ID buffer and crests of
// the road cutting it.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>

#include "ades/ground_truth/lane_ground_truth.hpp"
#include "ades/sim/world.hpp"
#include "road_fixture.hpp"

namespace ades::ground_truth {
namespace {

constexpr double kDeg = M_PI / 180.0;

sim::VehiclePose poseAt(double x, double y, const std::string& lane) {
  sim::VehiclePose p;
  p.x_m = x;
  p.y_m = y;
  p.lane_id = lane;
  return p;
}

const LaneBoundaryGt* byId(const std::vector<LaneBoundaryGt>& gt, const std::string& id) {
  for (const auto& g : gt)
    if (g.boundary_id == id) return &g;
  return nullptr;
}

double topRow(const std::vector<cv::Point2d>& line) {
  double top = std::numeric_limits<double>::infinity();
  for (const auto& q : line) top = std::min(top, q.y);
  return top;
}

// A camera at `c` looking along +x, pitched by `pitch` (rad, nose up): a world point's pixel,
// written out from the camera's axes (right = -y, down = (sin p, 0, -cos p), forward =
// (cos p, 0, sin p)); nullopt behind the near plane.
std::optional<cv::Point2d> pinholeAlongX(const sim::PinholeCamera& cam, const Eigen::Vector3d& c,
                                         double pitch, const Eigen::Vector3d& w) {
  const Eigen::Vector3d d = w - c;
  const double z = std::cos(pitch) * d.x() + std::sin(pitch) * d.z();
  if (z <= 0.3) return std::nullopt;
  return cv::Point2d(cam.cx() + cam.fx() * -d.y() / z,
                     cam.cy() + cam.fy() * (std::sin(pitch) * d.x() - std::cos(pitch) * d.z()) / z);
}

bool inFrame(const cv::Point2d& q, const sim::PinholeCamera& cam) {
  return q.x >= -0.5 && q.x <= cam.width() - 0.5 && q.y >= -0.5 && q.y <= cam.height() - 0.5;
}

// A left-hand arc of radius 150 m (the road's centre; circle centre (0, 150)) seen from the
// right lane by a camera pitched 6 deg down, so the road climbs to row ~97, far above the ROI
// (rows 172..287). Each boundary is a circle about the same centre: its full polyline must lie
// on the analytic projection of that circle from where it enters the frame to where it leaves
// it (the left edge: the arc bends out of the 60 deg view before 300 m). The far left edge line
// enters through the left edge above the ROI and leaves through it again: full-lane truth only.
TEST(FullLaneTruth, ArcRoadMatchesItsAnalyticProjectionToWhereItLeavesTheFrame) {
  const double kR = 150.0;
  std::vector<Eigen::Vector3d> centre;
  for (double phi = -0.1; phi <= M_PI / 2; phi += 0.5 / kR)
    centre.emplace_back(kR * std::sin(phi), kR - kR * std::cos(phi), 0.0);
  const auto net = testing::twoWayRoadAlong(centre);
  sim::PinholeCamera cam;
  const double pitch = -6.0 * kDeg;
  const Eigen::Vector3d c(0.0, -1.75, cam.params().mount_height_m);
  cam.setPose(c, 0.0, pitch);
  const auto views = computeLaneGroundTruthViews(net, cam, poseAt(0, -1.75, "E0_0"), cv::Mat(),
                                                 sim::MarkingStyle{});
  ASSERT_EQ(views.full.size(), 3u);
  ASSERT_EQ(views.roi.size(), 2u);
  EXPECT_EQ(byId(views.roi, "-E0:0"), nullptr);
  EXPECT_FALSE(byId(views.full, "-E0:0")->in_roi);
  struct Boundary {
    const char* id;
    double radius;  // m, about the circle's centre
  };
  for (const Boundary& b :
       {Boundary{"E0:0", kR + 3.5}, Boundary{"-E0:1", kR}, Boundary{"-E0:0", kR - 3.5}}) {
    const LaneBoundaryGt* g = byId(views.full, b.id);
    ASSERT_NE(g, nullptr) << b.id;
    EXPECT_TRUE(g->in_full) << b.id;
    // The analytic curve, near to far, every 2e-5 rad (3 mm); its entry into the frame and
    // its exit.
    std::vector<cv::Point2d> curve;
    std::optional<cv::Point2d> entry, exit;
    for (double phi = 0.0; phi <= M_PI / 2 && !exit; phi += 2e-5) {
      const auto q = pinholeAlongX(cam, c, pitch,
                                   {b.radius * std::sin(phi), kR - b.radius * std::cos(phi), 0.0});
      if (!q) continue;
      if (!curve.empty() && inFrame(*q, cam) != inFrame(curve.back(), cam))
        (entry ? exit : entry) = inFrame(*q, cam) ? *q : curve.back();
      curve.push_back(*q);
    }
    ASSERT_TRUE(entry && exit) << b.id;
    EXPECT_NEAR(exit->x, -0.5, 1.0) << b.id << ": the arc leaves through the left edge";
    const auto& line = g->full_polyline;
    ASSERT_GE(line.size(), 2u) << b.id;
    EXPECT_LT(cv::norm(line.front() - *entry), 0.5) << b.id;
    EXPECT_LT(cv::norm(line.back() - *exit), 0.5) << b.id;
    EXPECT_LT(topRow(line), 110.0) << b.id;  // far above the ROI's top row, 172
    // Every vertex on the analytic curve: its column at the vertex's row.
    for (const auto& q : line) {
      ASSERT_TRUE(inFrame(q, cam)) << b.id;
      double u = NAN;
      for (size_t k = 0; k + 1 < curve.size() && std::isnan(u); ++k) {
        const cv::Point2d &p0 = curve[k], &p1 = curve[k + 1];
        if ((q.y - p0.y) * (q.y - p1.y) <= 0 && p0.y != p1.y)
          u = p0.x + (p1.x - p0.x) * (q.y - p0.y) / (p1.y - p0.y);
      }
      ASSERT_FALSE(std::isnan(u)) << b.id << " row " << q.y;
      EXPECT_NEAR(q.x, u, 0.5) << b.id << " row " << q.y;
    }
    // The ROI truth stays the part inside the ROI.
    const LaneBoundaryGt* r = byId(views.roi, b.id);
    if (!r) continue;
    EXPECT_TRUE(g->in_roi) << b.id;
    for (const auto& q : r->image_polyline)
      EXPECT_GE(q.y, cam.height() - pipeline::kLaneRoiRows - 0.5 - 1e-9) << b.id;
  }
}

// A straight road with a profile: flat to x = 20 m, up 6% to a crest at x = 40 m (z 1.2 m),
// then `beyond` per metre. Walked from the camera at x = 0.
sim::RoadNetwork profiledRoad(double beyond) {
  std::vector<Eigen::Vector3d> centre;
  for (double x = -10.0; x <= 400.0; x += 1.0) {
    const double z = x < 20 ? 0.0 : x < 40 ? 0.06 * (x - 20) : 1.2 + beyond * (x - 40);
    centre.emplace_back(x, 0.0, z);
  }
  return testing::twoWayRoadAlong(centre);
}

TEST(FullLaneTruth, RoadBehindACrestIsCutAtTheCrest) {
  sim::PinholeCamera cam;
  const auto ego = poseAt(0, -1.75, "E0_0");
  cam.setVehiclePose(ego);
  // The far side falls at 10%: below the line of sight over the crest.
  const auto crest = computeLaneGroundTruthViews(profiledRoad(-0.10), cam, ego, cv::Mat(), {});
  // The control keeps climbing (2%): nothing hides it up to max_distance_m.
  const auto climb = computeLaneGroundTruthViews(profiledRoad(0.02), cam, ego, cv::Mat(), {});
  ASSERT_EQ(crest.full.size(), 3u);
  ASSERT_EQ(climb.full.size(), 3u);
  for (const auto& [id, y] : {std::pair<const char*, double>{"E0:0", -3.5}, {"-E0:1", 0.0}}) {
    const LaneBoundaryGt* g = byId(crest.full, id);
    ASSERT_NE(g, nullptr) << id;
    const auto at_crest = cam.project({40.0, y, 1.2});
    ASSERT_TRUE(at_crest) << id;
    // Cut at the crest (within a 0.5 m step of it): its far end is the crest's pixel, and the
    // rows never come back down past the tolerance.
    EXPECT_LT(cv::norm(g->full_polyline.back() - cv::Point2d(at_crest->x(), at_crest->y())), 1.0)
        << id;
    EXPECT_NEAR(topRow(g->full_polyline), at_crest->y(), 0.5) << id;
    double top = std::numeric_limits<double>::infinity();
    for (const auto& q : g->full_polyline) {
      EXPECT_LE(q.y, top + 0.5) << id;
      top = std::min(top, q.y);
    }
    const LaneBoundaryGt* h = byId(climb.full, id);
    ASSERT_NE(h, nullptr) << id;
    EXPECT_LT(topRow(h->full_polyline), at_crest->y() - 3.0) << id;
  }
}

// Straight road, default camera: an ID buffer with a vehicle across rows 190..200 and another
// over the bottom rows 270..287, plus a fence of poles every 16 columns.
cv::Mat drawnIds(const sim::PinholeCamera& cam, int pole_width) {
  cv::Mat ids(cam.height(), cam.width(), CV_32SC1, cv::Scalar(0));
  ids.rowRange(190, 201).setTo(sim::kIdVehicleBase);
  ids.rowRange(270, cam.height()).setTo(sim::kIdVehicleBase + 1);
  for (int x = 3; x + pole_width <= cam.width(); x += 16)
    ids(cv::Rect(x, 0, pole_width, cam.height())).setTo(sim::kIdScenery);
  return ids;
}

TEST(FullLaneTruth, ObjectsInTheIdBufferCutTheLaneAndThinOnesDoNot) {
  const auto net = testing::straightTwoWayRoad();
  sim::PinholeCamera cam;
  const auto ego = poseAt(100, -1.75, "E0_0");
  cam.setVehiclePose(ego);
  const auto style = sim::markingPreset("yellow_centre");
  const auto open = computeLaneGroundTruthViews(net, cam, ego, cv::Mat(), style);
  // One-pixel poles are bridged (their runs are shorter than occlusion_gap_px): each lane comes
  // into view above the bottom vehicle (row 269; the far left edge line, -E0:0, through the
  // left edge of the frame at row ~228) and ends below the other vehicle (row 201).
  const auto thin = computeLaneGroundTruthViews(net, cam, ego, drawnIds(cam, 1), style);
  ASSERT_EQ(open.full.size(), 3u);
  ASSERT_EQ(thin.full.size(), 3u);
  for (const auto& g : thin.full) {
    const cv::Point2d start = g.full_polyline.front();
    if (g.boundary_id == "-E0:0")
      EXPECT_NEAR(start.x, -0.5, 1e-9);
    else
      EXPECT_NEAR(start.y, 269.0, 0.6) << g.boundary_id;
    EXPECT_NEAR(g.full_polyline.back().y, 201.0, 0.6) << g.boundary_id;
    EXPECT_NEAR(g.full_rows, start.y - g.full_polyline.back().y, 1e-9) << g.boundary_id;
    // Still on the open road's polyline.
    const LaneBoundaryGt* o = byId(open.full, g.boundary_id);
    ASSERT_NE(o, nullptr);
    EXPECT_LT(topRow(o->full_polyline), 170.0);
  }
  // Poles six pixels wide cut each lane at the first one it meets after it comes into view:
  // within 16 columns, 11.4 rows at the steepest (du/dv = 1.75 / 1.25 m).
  LaneGtParams keep_short;
  keep_short.min_full_rows = 0.0;
  const auto wide = computeLaneGroundTruthViews(net, cam, ego, drawnIds(cam, 6), style, keep_short);
  ASSERT_NE(byId(wide.full, "E0:0"), nullptr);
  ASSERT_NE(byId(wide.full, "-E0:1"), nullptr);
  for (const auto& g : wide.full) {
    const LaneBoundaryGt* t = byId(thin.full, g.boundary_id);
    ASSERT_NE(t, nullptr) << g.boundary_id;
    EXPECT_GT(topRow(g.full_polyline), t->full_polyline.front().y - 12.0) << g.boundary_id;
  }
  // The ROI truth does not depend on where the full polylines stop.
  ASSERT_EQ(thin.roi.size(), 3u);
  for (const auto& g : thin.roi) {
    const LaneBoundaryGt* o = byId(open.roi, g.boundary_id);
    ASSERT_NE(o, nullptr);
    EXPECT_EQ(g.image_polyline, o->image_polyline);
    EXPECT_EQ(g.line.r, o->line.r);
    EXPECT_EQ(g.line.theta_deg, o->line.theta_deg);
    EXPECT_LT(g.visible_fraction, 0.9);
    EXPECT_GT(g.visible_fraction, 0.5);
  }
}

// A road that starts 20 m ahead, seen by a camera pitched 6 deg down: it fills rows ~97..125,
// above the ROI, so it is full-lane truth only.
TEST(FullLaneTruth, BoundariesAboveTheRoiAreFullLaneTruthOnly) {
  const auto net = testing::straightTwoWayRoad(3.5, 2000.0);
  sim::PinholeCamera cam;
  cam.setPose({-20.0, -1.75, cam.params().mount_height_m}, 0.0, -6.0 * kDeg);
  const auto ego = poseAt(-20, -1.75, "E0_0");
  const auto views = computeLaneGroundTruthViews(net, cam, ego, cv::Mat(), {});
  EXPECT_TRUE(views.roi.empty());
  EXPECT_TRUE(computeLaneGroundTruth(net, cam, ego).empty());
  ASSERT_EQ(views.full.size(), 3u);
  for (const auto& g : views.full) {
    EXPECT_FALSE(g.in_roi) << g.boundary_id;
    EXPECT_TRUE(g.in_full) << g.boundary_id;
    EXPECT_GE(g.full_rows, 20.0) << g.boundary_id;
    for (const auto& q : g.full_polyline) EXPECT_LT(q.y, 172.0 - 0.5) << g.boundary_id;
  }
  EXPECT_TRUE(byId(views.full, "E0:0")->ego_right);
  EXPECT_TRUE(byId(views.full, "-E0:1")->ego_left);
}

// Nothing keeps only the ego lane's boundaries or the first three: a 2+2 road has five, in
// both truths, and the ROI truth is computeLaneGroundTruth()'s.
TEST(FullLaneTruth, EveryBoundaryIsKept) {
  const auto net = testing::straightFourLaneRoad();
  sim::PinholeCamera cam;
  const auto ego = poseAt(100, -1.75, "E0_1");
  cam.setVehiclePose(ego);
  const auto views = computeLaneGroundTruthViews(net, cam, ego, cv::Mat(), {});
  EXPECT_EQ(views.full.size(), 5u);
  const auto roi = computeLaneGroundTruth(net, cam, ego);
  ASSERT_EQ(views.roi.size(), 5u);
  ASSERT_EQ(roi.size(), 5u);
  for (size_t i = 0; i < roi.size(); ++i) {
    EXPECT_EQ(views.roi[i].boundary_id, roi[i].boundary_id);
    EXPECT_EQ(views.roi[i].image_polyline, roi[i].image_polyline);
    // Each full polyline runs near to far, from the frame's bottom edge or side toward the
    // horizon, and holds the ROI part.
    const auto& full = views.roi[i].full_polyline;
    ASSERT_GE(full.size(), 2u);
    EXPECT_GT(full.front().y, full.back().y);
    EXPECT_LT(topRow(full), topRow(roi[i].image_polyline));
  }
}

// Barrel distortion folds back far outside the view: the near ends of the lines beside the
// camera are past the fold and have no pixel. They are skipped, not taken for the lane's end,
// so both of the ego's boundaries are still full-lane truth, with the distorted rows.
TEST(FullLaneTruth, LinesStartingPastTheLensFoldAreKept) {
  const auto net = testing::straightTwoWayRoad();
  sim::CameraParams p;
  p.k1 = -0.1;
  sim::PinholeCamera cam(p), pinhole;
  const auto ego = poseAt(100, -1.75, "E0_0");
  cam.setVehiclePose(ego);
  pinhole.setVehiclePose(ego);
  const auto bent = computeLaneGroundTruthViews(net, cam, ego, cv::Mat(), {});
  const auto flat = computeLaneGroundTruthViews(net, pinhole, ego, cv::Mat(), {});
  ASSERT_EQ(flat.full.size(), 3u);
  ASSERT_EQ(bent.full.size(), 3u);
  for (size_t i = 0; i < bent.full.size(); ++i) {
    EXPECT_EQ(bent.full[i].boundary_id, flat.full[i].boundary_id);
    EXPECT_GT(bent.full[i].full_rows, 0.8 * flat.full[i].full_rows) << bent.full[i].boundary_id;
  }
}

// TuSimple labels the five lanes nearest the car; more would let LaneEval's accuracy pass 1.
TEST(FullLaneTruth, TusimpleScoresTheFiveNearestBoundaries) {
  std::vector<LaneBoundaryGt> gt(7);
  const double lateral[7] = {-9, -5.5, -2, 1.5, 5, 8.5, NAN};
  for (size_t i = 0; i < gt.size(); ++i) gt[i].lateral_m = lateral[i];
  const std::vector<bool> keep = tusimpleSelection(gt);
  EXPECT_EQ(keep, std::vector<bool>({false, true, true, true, true, true, false}));
  gt.resize(5);
  EXPECT_EQ(tusimpleSelection(gt), std::vector<bool>(5, true));
  // The boundaries' own offsets: on a 2+2 road seen from the right lane the two far ones
  // (the left edge line at 3 lanes and the right edge at 1 lane) are the farthest.
  const auto net = testing::straightFourLaneRoad();
  sim::PinholeCamera cam;
  const auto ego = poseAt(100, -1.75 * 3, "E0_0");
  cam.setVehiclePose(ego);
  const auto views = computeLaneGroundTruthViews(net, cam, ego, cv::Mat(), {});
  for (const auto& g : views.full) {
    ASSERT_FALSE(std::isnan(g.lateral_m)) << g.boundary_id;
    EXPECT_LT(std::abs(g.lateral_m), 4 * 3.5 + 0.1) << g.boundary_id;
  }
  EXPECT_EQ(tusimpleSelection(views.full, 2).size(), views.full.size());
}

}  // namespace
}  // namespace ades::ground_truth
