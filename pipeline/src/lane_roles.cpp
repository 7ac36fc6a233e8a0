#include "ades/pipeline/lane_roles.hpp"

#include <cmath>
#include <limits>

#include "ades/pipeline/polar_line.hpp"

namespace ades::pipeline {

EgoLaneRoles egoLaneRoles(const std::vector<TrackedLane>& tracks, cv::Size frame,
                          const LaneRoleParams& p) {
  const PolarFrame ref = thesisReference(frame.width, frame.height);
  const double centre = p.centre_column_px >= 0 ? p.centre_column_px : frame.width / 2.0;
  const double row = p.row_px >= 0 ? p.row_px : frame.height - 1.0;
  EgoLaneRoles roles;
  double best_left = std::numeric_limits<double>::infinity();
  double best_right = std::numeric_limits<double>::infinity();
  const auto better = [](double d, int id, double best, int best_id) {
    return d < best || (d == best && best_id >= 0 && id < best_id);
  };
  for (const TrackedLane& t : tracks) {
    const double u = columnAtRow(t.line, ref, row);
    if (!std::isfinite(u)) continue;
    const double d = std::abs(u - centre);
    if (u < centre) {
      if (better(d, t.id, best_left, roles.left_id)) {
        best_left = d;
        roles.left_id = t.id;
      }
    } else if (better(d, t.id, best_right, roles.right_id)) {
      best_right = d;
      roles.right_id = t.id;
    }
  }
  return roles;
}

}  // namespace ades::pipeline
