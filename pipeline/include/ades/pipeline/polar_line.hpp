#pragma once
/// Lines in the thesis' polar form x cos(theta) + y sin(theta) = r (Eq. 3.1).
///
/// Convention (Section 3.2): the reference point is the centre of the bottom edge of the frame,
/// X points right and Y points up, so every pixel of the bottom kLaneRoiRows rows has
/// Y in (0, 116] and |X| <= 256. theta is kept in [0, 180) degrees and r is signed; every line
/// through the ROI that is not within a few degrees of vertical has r in [0, 282]
/// (282 = ceil(hypot(256, 116)), Section 3.2.1). Near-vertical lines wrap: (r, theta) and
/// (-r, theta - 180) are the same line, which polarDelta() accounts for.
#include <opencv2/core.hpp>

namespace ades::pipeline {

struct PolarLine {
  double r = 0.0;          ///< px, signed distance of the line from the reference point
  double theta_deg = 0.0;  ///< deg, direction of the normal, in [0, 180)
  double intensity = 0.0;  ///< Hough votes (a cluster's sum of candidate votes)
};

/// Pixel position of a polar frame's origin. Pixel centres are at integer (u, v), v down.
struct PolarFrame {
  double origin_u = 0.0;  ///< px, column of the origin
  double origin_v = 0.0;  ///< px, row of the origin (Y = origin_v - v)
};

/// The thesis' global reference for a frame of the given size: (width / 2, height).
PolarFrame thesisReference(int width, int height);

/// theta into [0, 180), flipping the sign of r where needed.
PolarLine normalizeLine(PolarLine line);

/// Eq. 3.2: re-expresses a line given relative to origin (x, y) relative to origin (x2, y2).
/// All four coordinates are in one Y-up axis system. theta is unchanged (before normalising).
PolarLine translateLine(const PolarLine& line, double x, double y, double x2, double y2);

/// Same as translateLine() between two pixel-anchored frames (both Y up).
PolarLine changeFrame(const PolarLine& line, const PolarFrame& from, const PolarFrame& to);

/// The line through two pixel positions, in the given frame, normalised.
PolarLine lineThroughPixels(const cv::Point2d& a, const cv::Point2d& b, const PolarFrame& frame);

/// Total-least-squares line through pixel positions (at least two, not all equal), normalised.
PolarLine fitLine(const std::vector<cv::Point2d>& pixels, const PolarFrame& frame);

/// Column of the line at row v, or NaN when the line is horizontal.
double columnAtRow(const PolarLine& line, const PolarFrame& frame, double v);

/// Wrap-aware difference between two lines: |dtheta| in [0, 90] deg and the matching |dr|.
struct PolarDelta {
  double dr_px = 0.0;       ///< px
  double dtheta_deg = 0.0;  ///< deg
};
PolarDelta polarDelta(const PolarLine& a, const PolarLine& b);

/// Segment of the line between rows v_top and v_bottom, clipped to columns [0, width - 1].
/// Returns false when the line does not cross that band inside the frame.
bool clipToRows(const PolarLine& line, const PolarFrame& frame, double v_top, double v_bottom,
                int width, cv::Point2d& p0, cv::Point2d& p1);

}  // namespace ades::pipeline
