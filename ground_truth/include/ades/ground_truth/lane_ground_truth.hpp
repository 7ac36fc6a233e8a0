#pragma once
/// Lane-boundary ground truth, computed from the road geometry and the shared camera model,
/// never from rendered pixels (the ID buffer only says where objects hide the road).
///
/// Two truths come from one computation. The ROI truth is the thesis' (Section 3.2): each
/// boundary's part inside the lane ROI, the bottom roi_rows rows, and the (r, θ) line fit to it.
/// The full-lane truth is the benchmarks' (TuSimple labels lanes up to the horizon): each
/// boundary's whole visible image polyline, near to far, from where it comes into view to where
/// it leaves the frame, goes behind an object or a crest of the road, ends, or passes
/// max_distance_m.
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
  /// px, full polyline: walking near to far, once the (pinhole) row falls back below the highest
  /// row reached so far by more than this, the rest is hidden behind a crest of the road (the ID
  /// buffer holds no road-on-road occlusion), or the road turns back toward the camera
  double crest_tolerance_px = 0.5;
  /// px, full polyline: the ID buffer is read every occlusion_step_px along it; a run of hidden
  /// samples longer than occlusion_gap_px ends it at the run's start (shorter runs, such as a
  /// pole a pixel wide, are bridged), and hidden samples before the first visible one are left
  /// out (the boundary comes into view from behind an object)
  double occlusion_step_px = 1.0;
  double occlusion_gap_px = 3.0;
  double min_full_rows = 20.0;  ///< px, row span of the full polyline for the full-lane truth
};

struct LaneBoundaryGt {
  std::string boundary_id;  ///< sim::LaneBoundary::id
  sim::MarkingType type = sim::MarkingType::kSolid;
  // The ROI truth (meaningful when in_roi).
  std::vector<cv::Point2d> image_polyline;  ///< px, the part inside the ROI, near to far
  pipeline::PolarLine line;                 ///< thesis convention, fit to image_polyline
  double visible_rows = 0.0;                ///< px, row span inside the ROI
  double visible_fraction = 1.0;            ///< share of the ROI polyline not hidden by objects
  // The full-lane truth (meaningful when in_full).
  std::vector<cv::Point2d> full_polyline;  ///< px, the whole visible boundary, near to far
  double full_rows = 0.0;                  ///< px, row span of full_polyline
  bool in_roi = false;   ///< part of the ROI truth: min_visible_rows and min_visible_fraction met
  bool in_full = false;  ///< part of the full-lane truth: min_full_rows met
  /// m, the boundary's sideways offset from the camera at its nearest point ahead (camera x,
  /// right positive); NaN when no point is ahead. Picks the lanes TuSimple labels.
  double lateral_m = NAN;
  std::string colour = "white";  ///< painted colour: "white" or "yellow"
  bool bounds_ego = false;       ///< borders the ego's lane
  bool ego_left = false;         ///< the ego lane's left boundary
  bool ego_right = false;        ///< the ego lane's right boundary
};

/// TuSimple's labels hold at most five lanes, those nearest the car; with more, LaneEval's
/// rule (the lowest accuracy forgiven, the sum divided by 4) gives accuracies above 1.
inline constexpr size_t kTusimpleMaxLanes = 5;

/// Which boundaries TuSimple scores: all of them up to kTusimpleMaxLanes, else the
/// kTusimpleMaxLanes with the smallest |lateral_m| (ties: the first in order).
std::vector<bool> tusimpleSelection(const std::vector<LaneBoundaryGt>& gt,
                                    size_t max_lanes = kTusimpleMaxLanes);

/// Both truths of one view, each in network order. A boundary in both is in both vectors.
struct LaneGroundTruth {
  std::vector<LaneBoundaryGt> roi;   ///< the thesis' truth, (r, θ) scoring (in_roi)
  std::vector<LaneBoundaryGt> full;  ///< the full-lane truth, TuSimple and CULane (in_full)
};

/// The ROI and full-lane truths for a camera already placed at the ego pose, with occlusion
/// from the renderer's ID buffer of the view (CV_32SC1, a pixel that is not 0 hides the road;
/// empty: nothing hides it) and colours from the marking style.
LaneGroundTruth computeLaneGroundTruthViews(const sim::RoadNetwork& net,
                                            const sim::PinholeCamera& camera,
                                            const sim::VehiclePose& ego, const cv::Mat& ids,
                                            const sim::MarkingStyle& style,
                                            const LaneGtParams& p = {});

/// Boundaries visible in the ROI for a camera already placed at the ego pose (the ROI truth).
std::vector<LaneBoundaryGt> computeLaneGroundTruth(const sim::RoadNetwork& net,
                                                   const sim::PinholeCamera& camera,
                                                   const sim::VehiclePose& ego,
                                                   const LaneGtParams& p = {});

/// The same, with occlusion from the renderer's ID buffer of the view (CV_32SC1; a pixel that
/// is not 0 hides the road) and colours from the marking style. Boundaries hidden beyond
/// min_visible_fraction are left out. == computeLaneGroundTruthViews(...).roi.
std::vector<LaneBoundaryGt> computeLaneGroundTruth(const sim::RoadNetwork& net,
                                                   const sim::PinholeCamera& camera,
                                                   const sim::VehiclePose& ego, const cv::Mat& ids,
                                                   const sim::MarkingStyle& style,
                                                   const LaneGtParams& p = {});

}  // namespace ades::ground_truth
