#pragma once
/// Traffic-sign ground truth from the signs' poses and the shared camera model. The visible
/// fraction comes from the renderer's ID buffer (an exact geometric pass, not the colour image).
#include <vector>

#include <opencv2/core.hpp>

#include "ades/sim/camera.hpp"
#include "ades/sim/world.hpp"

namespace ades::ground_truth {

struct SignGtParams {
  double min_face_px = 16.0;          ///< px, smallest face counted (across)
  double min_visible_fraction = 0.8;  ///< smallest visible share of the face counted
  double max_distance_m = 250.0;      ///< m, farther signs are left out
  double near_m = 0.3;                ///< m, the renderer's near plane
};

struct SignGt {
  int instance_id = 0;
  int class_id = 0;
  sim::SignShape shape = sim::SignShape::kCircle;
  cv::Rect2d bbox;                ///< px, the projected face, clipped to the frame
  cv::Rect2d bbox_unclipped;      ///< px, the projected face
  cv::Point2d centre;             ///< px, projection of the face centre
  double diameter_px = 0.0;       ///< px, largest extent of the projected face
  double distance_m = 0.0;        ///< m, camera to face centre
  double visible_fraction = 0.0;  ///< 0..1, after clipping at the frame edge and occlusion
  bool counted = false;           ///< large and visible enough to score; else don't care
};

/// Projected outline of a sign's face in pixels (empty when behind the camera).
std::vector<cv::Point2d> projectSignFace(const sim::SignInstance& sign,
                                         const sim::PinholeCamera& camera, double near_m = 0.3);

/// Signs whose face looks toward the camera and lies at least partly in front of it and in the
/// frame. ids: the renderer's ID buffer (CV_32SC1) of the same view, or empty to count only
/// clipping at the frame edge.
std::vector<SignGt> computeSignGroundTruth(const std::vector<sim::SignInstance>& signs,
                                           const sim::PinholeCamera& camera, const cv::Mat& ids,
                                           const SignGtParams& p = {});

}  // namespace ades::ground_truth
