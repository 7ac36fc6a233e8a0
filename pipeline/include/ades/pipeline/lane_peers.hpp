#pragma once
/// Practitioner lane detectors to compare the thesis' MHT against, behind the same
/// LaneDetector interface and in the same ROI and (r, theta) reference, so the harness scores
/// them identically. Neither is from the thesis; every parameter value here is ours unless a
/// source is named.
#include <memory>

#include "ades/pipeline/lane_detection.hpp"

namespace ades::pipeline {

/// Edge-based probabilistic Hough: grayscale, Gaussian blur, Canny, cv::HoughLinesP, the
/// segments as (r, theta) merged by groupLines() (the common OpenCV recipe).
struct HoughPParams {
  int roi_rows = kLaneRoiRows;       ///< px, bottom rows processed, as the MHT (Section 3.2.1)
  int blur_kernel = 5;               ///< px, odd, Gaussian kernel side
  double canny_low = 50.0;           ///< gradient magnitude, Canny hysteresis low
  double canny_high = 150.0;         ///< gradient magnitude, Canny hysteresis high
  double rho_px = 1.0;               ///< px, HoughLinesP distance resolution
  double theta_deg = 1.0;            ///< deg, HoughLinesP angle resolution
  int threshold = 20;                ///< votes, HoughLinesP accumulator threshold
  double min_line_length_px = 15.0;  ///< px, shortest segment returned
  double max_line_gap_px = 10.0;     ///< px, largest gap bridged along a segment
  /// deg, segments closer than this to horizontal are dropped (stop lines, shadows)
  double min_angle_from_horizontal_deg = 10.0;
  double merge_theta_deg = 5.0;      ///< deg, groupLines() tolerance, as the MHT
  double merge_r_px = 15.0;          ///< px, groupLines() tolerance; spans a marking's two edges
  double min_lane_length_px = 40.0;  ///< px, summed segment length a lane needs
  int max_lanes = 3;                 ///< lanes kept, as the MHT
};

/// The Udacity self-driving-car "finding lane lines" pipeline: white and yellow colour
/// threshold in HLS, grayscale of the masked image, blur, Canny, trapezoid region of interest,
/// HoughLinesP, segments split by slope sign into left and right, each side's segments averaged
/// (weighted by length) and extrapolated over the ROI to one line.
struct UdacityParams {
  int roi_rows = kLaneRoiRows;      ///< px, rows the trapezoid spans (bottom of the frame)
  int white_min_lightness = 200;    ///< HLS L (0..255), white mask: L >= this
  int yellow_hue_min = 10;          ///< HLS H (OpenCV 0..180), yellow mask hue band
  int yellow_hue_max = 40;          ///< HLS H (OpenCV 0..180)
  int yellow_min_saturation = 100;  ///< HLS S (0..255), yellow mask: S >= this
  int blur_kernel = 5;              ///< px, odd
  double canny_low = 50.0;          ///< gradient magnitude
  double canny_high = 150.0;        ///< gradient magnitude
  /// Trapezoid as fractions of the frame width: the bottom edge spans the whole bottom row,
  /// the top edge [top_left, top_right] at the ROI's top row (Udacity's 960x540 trapezoid
  /// adapted to this ROI).
  double top_left = 0.25;
  double top_right = 0.75;
  double rho_px = 1.0;               ///< px
  double theta_deg = 1.0;            ///< deg
  int threshold = 15;                ///< votes
  double min_line_length_px = 10.0;  ///< px
  double max_line_gap_px = 20.0;     ///< px
  /// |dv/du| below this is not a lane segment (Udacity write-ups use ~0.5; lower here because
  /// the near markings of a 512 px frame are flatter)
  double min_abs_slope = 0.3;
  double min_side_length_px = 20.0;  ///< px, summed segment length a side needs for a line
};

/// "houghp". Lanes most intense (summed segment length) first; candidates are the segments.
std::unique_ptr<LaneDetector> makeHoughPDetector(const HoughPParams& p = {});
/// "udacity". At most one left (negative image slope) and one right line, longer side first;
/// candidates are the accepted segments.
std::unique_ptr<LaneDetector> makeUdacityDetector(const UdacityParams& p = {});

}  // namespace ades::pipeline
