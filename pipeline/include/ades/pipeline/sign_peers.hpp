#pragma once
/// The peer baseline a practitioner would use instead of the thesis' GA, on the same Eq. 4.1
/// red mask: cv::HoughCircles for circles, cv::approxPolyDP on the mask's contours for
/// vertex-up triangles. SignDetection::fitness and symmetry_score stay 0 (they are the GA's).
#include <memory>

#include "ades/pipeline/sign_binarization.hpp"
#include "ades/pipeline/sign_extraction.hpp"
#include "ades/pipeline/sign_types.hpp"

namespace ades::pipeline {

/// cv::HoughCircles (HOUGH_GRADIENT) on the median-filtered, smoothed red mask, then checks of
/// each candidate: rays from its centre meet red at one distance (the white field's edge, to
/// which a circle is fitted), a red ring just outside it, not red inside (a red blob is no
/// prohibition sign) and not red all round further out (a window in a red wall is not
/// either). All values are ours, set on the development frames (see sign_peers.cpp).
struct PeerCircleParams {
  int median_ksize = 3;     ///< px, median filter of the mask against pixel noise (0: none)
  int blur_ksize = 5;       ///< px, Gaussian smoothing of the mask before the transform
  double blur_sigma = 1.5;  ///< px
  double dp = 1.0;          ///< accumulator resolution: image px per accumulator cell
  double min_dist = 4.0;    ///< px, least distance between two Hough centres (duplicates go later)
  double canny_high = 100.0;        ///< Canny high threshold (param1) on the smoothed 0/255 mask
  double votes = 20.0;              ///< accumulator threshold (param2): edge votes for a centre
  int min_radius = 7;               ///< px, smallest outer radius searched
  int max_radius = 45;              ///< px, largest
  int rim_points = 36;              ///< rays from the centre, 10° apart
  double ray_from = 0.5;            ///< rays run from this radius, of Hough's r ...
  double ray_to = 1.5;              ///< ... to this one
  double min_rim_red = 0.75;        ///< share of rays that must meet red
  double round_tolerance = 0.15;    ///< a ray's hit is "round" within this share of the median
  double round_tolerance_px = 1.5;  ///< px, or within this, whichever is larger
  double min_round = 0.6;           ///< share of rays with a round hit
  /// Inner over outer radius of the red ring (0.4 / 0.5 on the rendered and Vienna-convention
  /// prohibition signs): the face's radius is the white field's over this.
  double ring_ratio = 0.8;
  double ring_at = 0.1;        ///< ring test radius: white field's + this share (>= 1 px)
  double min_ring_red = 0.9;   ///< share of ring test points that must be red
  double inner_at = 0.7;       ///< interior sampled inside this radius, of the white field's
  double max_inner_red = 0.3;  ///< largest red share inside (a prohibition bar is ~0.2)
  double outer_at = 1.3;       ///< outside sampled at this radius, of the face's
  double max_outer_red = 0.7;  ///< largest red share outside: not a hole in a red wall
  double max_overlap = 0.3;    ///< IoU above which a second circle box is a duplicate
};

/// cv::findContours on the red mask (outlines and their holes), cv::approxPolyDP, and vertex-up,
/// roughly equilateral, convex three-vertex outlines of a plausible size, white inside. Values
/// are ours, set on the development frames.
struct PeerTriangleParams {
  int median_ksize = 3;  ///< px, median filter for a second pass against noise (0: no pass)
  /// px, morphological closing of the mask (0: none; closing joined signs to red behind them
  /// more often than it mended broken borders on the development frames)
  int close_ksize = 0;
  /// Also take holes of the red mask (the white field inside the border) as outlines; a sign
  /// in front of red clutter merges with it outside but keeps its hole.
  bool use_holes = true;
  /// Face side over white-field side, to turn a hole into the face's box: 1 / 0.706 for a
  /// border of 0.085 of the side (renderer; Vienna-convention signs are alike).
  double hole_scale = 1.417;
  double approx_epsilon = 0.06;  ///< approxPolyDP tolerance, of the contour's perimeter
  double min_side = 14.0;        ///< px, shortest side accepted
  double max_side = 100.0;       ///< px, longest side accepted
  double max_side_ratio = 1.35;  ///< longest over shortest side
  double max_base_tilt = 0.2;    ///< |Δy| of the two lower vertices, of the mean side
  double max_apex_offset = 0.2;  ///< apex's |Δx| from the base's middle, of the mean side
  double min_fill = 0.8;         ///< contour area over the polygon's area
  double max_inner_red = 0.35;   ///< red share inside the inner half-size triangle
  double max_overlap = 0.3;      ///< IoU above which a second triangle box is a duplicate
};

struct PeerSignParams {
  BinarizationParams binarization;
  TrackingParams tracking;
  ExtractionParams extraction;
  bool extract = true;  ///< fill SignDetection::crop
  PeerCircleParams circle;
  PeerTriangleParams triangle;
};

std::unique_ptr<SignDetector> makePeerSignDetector(const PeerSignParams& p = {});

}  // namespace ades::pipeline
