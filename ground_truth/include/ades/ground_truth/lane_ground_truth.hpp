#pragma once
/// Lane-boundary ground truth, computed from the road geometry and the shared camera model,
/// never from rendered pixels.
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "ades/pipeline/frame.hpp"
#include "ades/pipeline/polar_line.hpp"
#include "ades/sim/camera.hpp"
#include "ades/sim/environment.hpp"
#include "ades/sim/road_network.hpp"
#include "ades/sim/vehicle_pose.hpp"

namespace ades::ground_truth {

struct LaneGtParams {
  int roi_rows = pipeline::kLaneRoiRows;  ///< px, bottom rows the detector sees, Section 3.2.1
  double sample_step_m = 0.5;             ///< m, densification of world polylines
  double max_distance_m = 300.0;          ///< m, boundaries farther from the camera are ignored
  double near_m = 0.3;                    ///< m, near clip plane (the renderer's)
  double min_visible_rows = 20.0;         ///< px, row span inside the ROI for a boundary to count
  double image_step_px = 2.0;             ///< px, resampling of the image polyline for the fit
  double min_visible_fraction = 0.5;      ///< share of the ROI polyline not hidden, to count (ours)
};

struct LaneBoundaryGt {
  std::string boundary_id;  ///< sim::LaneBoundary::id
  sim::MarkingType type = sim::MarkingType::kSolid;
  std::vector<cv::Point2d> image_polyline;  ///< px, the part inside the ROI, near to far
  pipeline::PolarLine line;                 ///< thesis convention, fit to image_polyline
  double visible_rows = 0.0;                ///< px, row span inside the ROI
  double visible_fraction = 1.0;            ///< share of the ROI polyline not hidden by objects
  std::string colour = "white";             ///< painted colour: "white" or "yellow"
  bool bounds_ego = false;                  ///< borders the ego's lane
  bool ego_left = false;                    ///< the ego lane's left boundary
  bool ego_right = false;                   ///< the ego lane's right boundary
};

/// Boundaries visible in the ROI for a camera already placed at the ego pose.
std::vector<LaneBoundaryGt> computeLaneGroundTruth(const sim::RoadNetwork& net,
                                                   const sim::PinholeCamera& camera,
                                                   const sim::VehiclePose& ego,
                                                   const LaneGtParams& p = {});

/// The same, with occlusion from the renderer's ID buffer of the view (CV_32SC1; a pixel that
/// is not 0 hides the road) and colours from the marking style. Boundaries hidden beyond
/// min_visible_fraction are left out.
std::vector<LaneBoundaryGt> computeLaneGroundTruth(const sim::RoadNetwork& net,
                                                   const sim::PinholeCamera& camera,
                                                   const sim::VehiclePose& ego, const cv::Mat& ids,
                                                   const sim::MarkingStyle& style,
                                                   const LaneGtParams& p = {});

}  // namespace ades::ground_truth
