#pragma once
#include <string>

namespace ades::sim {

/// A vehicle's state at one simulation time, in SUMO's network coordinates
/// (x east, y north, z up, metres). The position is SUMO's: the centre of the front bumper.
struct VehiclePose {
  double time_s = 0.0;            ///< s, simulation time of this pose
  double x_m = 0.0;               ///< m
  double y_m = 0.0;               ///< m
  double z_m = 0.0;               ///< m
  double heading_rad = 0.0;       ///< rad, counter-clockwise from +x (east)
  double slope_rad = 0.0;         ///< rad, nose up positive
  double speed_mps = 0.0;         ///< m/s
  std::string lane_id;            ///< SUMO lane id, empty when not on a lane
  int lane_index = -1;            ///< 0 = rightmost lane of the edge
  double lateral_offset_m = 0.0;  ///< m, from the lane centre, left positive
};

}  // namespace ades::sim
