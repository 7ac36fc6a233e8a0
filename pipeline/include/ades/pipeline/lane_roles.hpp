#pragma once
/// Which tracked lane markings bound the ego's own lane, from the image alone (ours; the thesis
/// tracks lanes but does not name them). A marking's role is decided where it meets the bottom
/// of the frame: the camera looks along the ego's heading from the lane centre, so the
/// boundary nearest left of the camera's centre column there is the ego lane's left boundary
/// and the nearest right of it the right boundary. During a lane change the crossed marking
/// passes the centre column and its role flips from one side to the other.
#include <vector>

#include <opencv2/core.hpp>

#include "ades/pipeline/lane_tracking.hpp"

namespace ades::pipeline {

struct LaneRoleParams {
  /// px, column of the camera's optical centre in the frame; < 0 means frame.width / 2.
  double centre_column_px = -1.0;
  /// px, row at which the markings' columns are compared; < 0 means the bottom row
  /// (frame.height - 1).
  double row_px = -1.0;
};

/// Track ids of the ego lane's boundaries, -1 where no track qualifies.
struct EgoLaneRoles {
  int left_id = -1;   ///< TrackedLane::id of the nearest marking left of the centre column
  int right_id = -1;  ///< TrackedLane::id of the nearest marking at or right of it
};

/// Among tracks (lines in thesisReference(frame.width, frame.height)), the nearest left and
/// right of the centre column at the comparison row (columnAtRow()). A line parallel to the
/// rows (no column) is ignored; equal distances go to the lower id.
EgoLaneRoles egoLaneRoles(const std::vector<TrackedLane>& tracks, cv::Size frame,
                          const LaneRoleParams& p = {});

}  // namespace ades::pipeline
