// egoLaneRoles(): the ego lane's left and right boundary among hand-made tracks, by the column
// where each line meets the bottom row, and the flip of a marking's role as it passes under the
// camera.
#include "ades/pipeline/lane_roles.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "ades/pipeline/frame.hpp"
#include "ades/pipeline/polar_line.hpp"

namespace ades::pipeline {
namespace {

const cv::Size kFrame(512, 288);

/// A track through bottom-row column u_bottom and column u_top 116 rows higher (the ROI top).
TrackedLane track(int id, double u_bottom, double u_top) {
  TrackedLane t;
  t.id = id;
  t.line = lineThroughPixels({u_bottom, 287.0}, {u_top, 171.0},
                             thesisReference(kFrame.width, kFrame.height));
  return t;
}

TEST(EgoLaneRoles, NearestLeftAndRightOfTheCentreColumn) {
  // A two-lane view: far left marking, the ego lane's two markings, a far right one; ids out
  // of position order so that the answer cannot come from the list order.
  const std::vector<TrackedLane> tracks = {track(7, 480.0, 300.0), track(3, 140.0, 230.0),
                                           track(5, -200.0, 160.0), track(9, 372.0, 282.0)};
  const EgoLaneRoles r = egoLaneRoles(tracks, kFrame);
  EXPECT_EQ(r.left_id, 3);
  EXPECT_EQ(r.right_id, 9);
}

TEST(EgoLaneRoles, ColumnsAreTakenAtTheBottomRowNotAtTheTop) {
  // Both lines lie left of the centre at the top of the ROI; at the bottom one is right of it.
  const std::vector<TrackedLane> tracks = {track(1, 200.0, 250.0), track(2, 300.0, 200.0)};
  const EgoLaneRoles r = egoLaneRoles(tracks, kFrame);
  EXPECT_EQ(r.left_id, 1);
  EXPECT_EQ(r.right_id, 2);
}

TEST(EgoLaneRoles, NoTracksOrOneSideOnlyGiveMinusOne) {
  EXPECT_EQ(egoLaneRoles({}, kFrame).left_id, -1);
  EXPECT_EQ(egoLaneRoles({}, kFrame).right_id, -1);
  const EgoLaneRoles left_only = egoLaneRoles({track(4, 100.0, 220.0)}, kFrame);
  EXPECT_EQ(left_only.left_id, 4);
  EXPECT_EQ(left_only.right_id, -1);
  const EgoLaneRoles right_only = egoLaneRoles({track(6, 400.0, 290.0)}, kFrame);
  EXPECT_EQ(right_only.left_id, -1);
  EXPECT_EQ(right_only.right_id, 6);
}

TEST(EgoLaneRoles, AMarkingPassingUnderTheCameraChangesSides) {
  // A change to the left: the ego lane's left marking (id 2) slides right through the centre
  // column and becomes the right boundary; the next marking to the left (id 1) becomes left.
  std::vector<int> left, right;
  for (double u = 150.0; u <= 370.0; u += 20.0) {
    const std::vector<TrackedLane> tracks = {track(1, u - 330.0, u / 3 + 100.0),
                                             track(2, u, u / 3 + 170.0),
                                             track(3, u + 330.0, u / 3 + 240.0)};
    const EgoLaneRoles r = egoLaneRoles(tracks, kFrame);
    left.push_back(r.left_id);
    right.push_back(r.right_id);
  }
  // u = 150 .. 250: marking 2 left of the centre 256; u = 270 .. 370: right of it.
  const std::vector<int> want_left = {2, 2, 2, 2, 2, 2, 1, 1, 1, 1, 1, 1};
  const std::vector<int> want_right = {3, 3, 3, 3, 3, 3, 2, 2, 2, 2, 2, 2};
  EXPECT_EQ(left, want_left);
  EXPECT_EQ(right, want_right);
}

TEST(EgoLaneRoles, NearVerticalMarkingUnderTheCameraOnBothBranches) {
  // theta near 0 / 180: the same near-vertical line written (r, theta) and (-r, theta + 180).
  TrackedLane a = track(1, 250.0, 251.0);
  TrackedLane b = a;
  b.id = 2;
  b.line = {-a.line.r, a.line.theta_deg + 180.0, 0.0};  // the other branch, not normalised
  EXPECT_EQ(egoLaneRoles({a}, kFrame).left_id, 1);
  EXPECT_EQ(egoLaneRoles({b}, kFrame).left_id, 2);
  const TrackedLane c = track(3, 262.0, 261.0);
  EXPECT_EQ(egoLaneRoles({c}, kFrame).right_id, 3);
}

TEST(EgoLaneRoles, HorizontalLinesAreIgnoredAndParamsMoveTheCentre) {
  TrackedLane horizontal;
  horizontal.id = 8;
  horizontal.line = {100.0, 90.0, 0.0};  // Y = 100 px above the bottom: no column
  const std::vector<TrackedLane> tracks = {horizontal, track(1, 200.0, 240.0),
                                           track(2, 300.0, 270.0)};
  EgoLaneRoles r = egoLaneRoles(tracks, kFrame);
  EXPECT_EQ(r.left_id, 1);
  EXPECT_EQ(r.right_id, 2);
  // A camera mounted off the frame centre: both markings right of column 180.
  LaneRoleParams p;
  p.centre_column_px = 180.0;
  r = egoLaneRoles(tracks, kFrame, p);
  EXPECT_EQ(r.left_id, -1);
  EXPECT_EQ(r.right_id, 1);
  // Compared at the ROI top instead (row 171): marking 2 is at 270, marking 1 at 240.
  p = {};
  p.row_px = 171.0;
  p.centre_column_px = 250.0;
  r = egoLaneRoles(tracks, kFrame, p);
  EXPECT_EQ(r.left_id, 1);
  EXPECT_EQ(r.right_id, 2);
}

TEST(EgoLaneRoles, EqualDistancesGoToTheLowerId) {
  const std::vector<TrackedLane> tracks = {track(5, 200.0, 240.0), track(2, 200.0, 240.0)};
  EXPECT_EQ(egoLaneRoles(tracks, kFrame).left_id, 2);
}

}  // namespace
}  // namespace ades::pipeline
