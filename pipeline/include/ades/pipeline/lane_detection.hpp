#pragma once
/// Lane-marking detection of thesis Chapter 3: the colour remap of Table 3.2, the
/// multiresolution Hough transform (MHT, Section 3.1.2) and the classical whole-ROI Hough
/// baseline (Section 3.2.2). Pixels in, lines out (plus, ours: an adaptive remap and per-lane
/// polylines from the MHT partitions, both of Section 6's future work).
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "ades/pipeline/frame.hpp"
#include "ades/pipeline/polar_line.hpp"

namespace ades::pipeline {

/// Per-channel remap of Table 3.2. A pixel is a marking candidate when its remapped colour is
/// white (1,1,1) or yellow (1,1,0), i.e. remapped red and green are both 1 (Section 3.2.1:
/// "favors the white and yellow parts").
struct RemapParams {
  int low_max = 175;  ///< channel value, top of the 0 band, Table 3.2
  int mid_max = 195;  ///< channel value, top of the (1,1,0) band, Table 3.2

  /// Adaptive remap (ours; Section 6 names fixed thresholds as the limitation under other
  /// light). When on, both thresholds are scaled by s = L / adaptive_ref_level, where L is the
  /// adaptive_percentile of min(R, G) (the two channels the rule reads) over the image given to
  /// remapColors (the lane ROI): low_max' = round(s * low_max), mid_max' = round(s * mid_max).
  /// The road surface dominates the ROI, so L follows the light on the asphalt the way Eq. 4.3's
  /// L_mean does for signs; scaling the whole frame by k scales L and both thresholds by k.
  bool adaptive = false;
  /// fraction in (0, 1]. The median: on the day preset's ROI (docs/presets.png) the 80-95th
  /// percentiles already fall on the sidewalk and the markings, the median stays on asphalt.
  double adaptive_percentile = 0.5;
  /// channel value of that percentile on a normal day frame: the day preset's ROI and the drawn
  /// test road, so a day frame gets Table 3.2's 175 / 195 (calibration ours; the levels of the
  /// presets are in docs/results.md, "Tuning measurements behind defaults").
  double adaptive_ref_level = 90.0;
  /// |s - 1| at or below this keeps Table 3.2 exactly (day-like frames are not perturbed; ours)
  double adaptive_dead_band = 0.15;
  double adaptive_min_scale = 0.3;   ///< floor of s: a black frame must not mark its noise (ours)
  double adaptive_max_scale = 1.25;  ///< ceiling of s: 175 * 1.25 = 219 < 255 (fog; ours)

  /// Ridge check (ours): a painted line is a bright ridge on darker asphalt, so a run of
  /// marked pixels along a row is kept only when it is at most ridge_max_run_px long and the
  /// darkest min(R, G) within ridge_side_px beyond each of its ends is at most ridge_ratio x
  /// the run's brightest min(R, G). A light curb top next to a lit sidewalk, a white car body or
  /// a sunlit pavement passes Table 3.2 but is bright on one side; a run touching the frame's
  /// edge is judged by its other side only.
  bool ridge_check = false;
  /// side / run brightness, set between a light curb top beside its sidewalk (dropped) and a
  /// marking beside a sunlit kerb face (kept; curve_day's left edge); levels in docs/results.md
  double ridge_ratio = 0.8;
  int ridge_side_px = 6;  ///< px beyond each end searched for the dark side (past anti-aliasing)
  int ridge_max_run_px = 48;  ///< px, longest run kept: wider than a slanted edge line up close
  /// With ridge_check, pixels are first marked where min(R, G) > ridge_threshold_scale x
  /// low_max (after adaptation): the ridge test, relative to each run's own brightness, then
  /// decides, so a marking in a building's shadow (urban_grid_traffic) survives beside sunlit
  /// ones in the same frame, where one global level cannot serve both (levels in
  /// docs/results.md). 1 keeps Table 3.2's threshold.
  double ridge_threshold_scale = 0.6;
  /// Each run is first cut to its pixels at least this x its brightest: a marking touching a
  /// lighter gutter or curb top is split from them before the side test.
  double ridge_core_ratio = 0.85;
};

/// Binary marking mask (CV_8UC1, 0 or 255) of a BGR image (CV_8UC3), same size.
void remapColors(const cv::Mat& bgr, cv::Mat& binary, const RemapParams& p = {});

/// The thresholds remapColors() applies to this image: p itself when !p.adaptive, else the
/// adapted low_max / mid_max (returned with adaptive = false).
RemapParams effectiveRemap(const cv::Mat& bgr, const RemapParams& p);

/// Multiresolution Hough transform (Section 3.1.2, partitions of Section 3.2.1).
struct MhtParams {
  RemapParams remap;
  int roi_rows = kLaneRoiRows;              ///< px, bottom rows processed, Section 3.2.1
  int partition_widths[3] = {32, 64, 128};  ///< px, top to bottom, Section 3.2.1
  int partition_heights[3] = {32, 42, 42};  ///< px, top to bottom, Section 3.2.1
  double theta_step_deg = 1.0;              ///< deg, Hough resolution, Section 3.1.3
  double rho_step_px = 1.0;                 ///< px, Hough resolution, Section 3.1.3
  double min_partition_votes = 0.5;         ///< x partition height: weakest candidate kept (ours)
  double group_theta_deg = 5.0;             ///< deg, grouping by slope, Section 3.1.2 (value ours)
  double group_r_px = 15.0;             ///< px, grouping by distance, Section 3.1.2 (value ours)
  int max_lanes = 3;                    ///< most intense clusters kept, Section 3.1.2
  double min_cluster_intensity = 60.0;  ///< votes, cluster threshold, Section 3.1.2 (value ours)
  /// px, half-width of the band of partition pixels a candidate is refitted to (total least
  /// squares), 0 = the raw Hough peak (ours). On a binary, not edge, image the most voted line
  /// of a thick stripe is its long diagonal, several degrees off in a 32-42 row partition.
  double refine_band_px = 6.0;
  int refine_iterations = 2;  ///< refits per candidate, each around the previous fit (ours)
  /// Replace each lane's polyline by a least-squares quadratic x(row) through points sampled
  /// every row along its segments, evaluated at the polyline's vertex rows (ours; Section 6's
  /// "combination of line segments detected at each image partition", smoothed).
  bool fit_polynomial = false;
  /// Extend each polyline from its end vertices, along its end segments, to the ROI's bottom and
  /// top rows (stopping at the frame's sides) (ours). A far partition where a slanted line
  /// crosses only a few rows gathers too few votes for a candidate, so the joined pieces stop
  /// short of where the boundary is still visible; TuSimple and CULane score the missing rows.
  bool extend_polylines = false;
  /// The extension stops before it runs over more than extend_max_off_rows consecutive rows of
  /// coloured pixels (max - min of B, G, R above extend_max_spread): a red or blue vehicle hides
  /// the boundary, and beyond it the boundary may end (a junction). Asphalt and paint are grey.
  /// 0 = no check.
  int extend_max_spread = 30;
  int extend_max_off_rows = 2;  ///< rows
  /// px, the far end is extended by at most this many rows (0: up to the ROI top). Straight
  /// ahead the boundary goes on; on a bend it turns away from the end segment's direction. 24
  /// (ours, from the library: the cap gains more on the bend than it costs on the straight;
  /// figures in docs/results.md, "Tuning measurements behind defaults").
  double extend_far_max_rows = 0.0;
  /// deg, candidates within this of horizontal in the image are dropped before grouping (ours;
  /// 0 keeps all, the thesis). A forward camera sees lane boundaries slanted; near-horizontal
  /// lines are stop lines, kerbs and building bases across the far ROI.
  double min_slant_deg = 0.0;
  /// px, a lane whose joined pieces span fewer image rows is dropped before the max_lanes most
  /// intense are kept (ours; 0 keeps all, the thesis). Ground truth counts a boundary from 20
  /// visible rows (LaneGtParams::min_visible_rows); shorter clusters are posts, shadows and
  /// vehicle edges.
  double min_lane_rows = 0.0;
  /// px, lanes (clusters) whose joined polylines run within this of each other over the rows
  /// they share, or continue each other across a gap (each end segment extended meets the
  /// other's end within this plus 0.2 px per row of gap), are one boundary: the weaker's
  /// candidates join the stronger's polyline and intensity (ours; 0 = off, the thesis). On a
  /// bend the partitions' slopes drift by more than group_theta_deg from near to far, so the
  /// grouping alone splits one curved marking into two lanes.
  double merge_lanes_px = 0.0;
};

/// The thesis' MHT with this project's options on (all ours, each documented at its field):
/// the adaptive remap, the ridge check, quadratic polylines, and up to 4 lanes (TuSimple's
/// most). The harness runs it beside the thesis' defaults as "mht_robust".
MhtParams robustMhtParams();

/// Classical Hough over the whole ROI (Section 3.2.2).
struct ClassicalHoughParams {
  RemapParams remap;
  int roi_rows = kLaneRoiRows;   ///< px, same ROI as the MHT, Section 3.2.2
  double theta_step_deg = 1.0;   ///< deg
  double rho_step_px = 1.0;      ///< px
  int top_lines = 10;            ///< most intense lines merged, Section 3.2.2
  double merge_theta_deg = 5.0;  ///< deg, merging by theta (value ours)
  double merge_r_px = 15.0;      ///< px, merging by r (value ours)
  int max_lanes = 3;             ///< lines kept, Section 3.2.2
  double min_line_votes = 40.0;  ///< votes, weakest Hough line considered (ours)
};

struct LaneResult {
  /// Detected lane markings in the thesis' global reference (thesisReference(width, height)),
  /// most intense first, at most max_lanes.
  std::vector<PolarLine> lanes;
  /// The candidates before grouping, in the same reference: one per partition that had one
  /// (MHT), or the top Hough lines (classical).
  std::vector<PolarLine> candidates;
  /// One polyline per lane, in `lanes` order, image px (u right, v down), near (bottom) to far.
  /// MHT: the lane's member candidates, each clipped to its partition cell (rows and columns),
  /// joined bottom to top (where several cover a row, their vote-weighted mean column), so a
  /// curved boundary is followed partition by partition (Section 6); optionally a quadratic
  /// fit. Other detectors: the straight lane clipped to the ROI (two points). Empty for a lane
  /// that does not cross the ROI.
  std::vector<std::vector<cv::Point2d>> polylines;
};

/// The straight lane's polyline: the line clipped to the ROI rows [rows - roi_rows - 0.5,
/// rows - 0.5] and to the frame's columns, near end first; empty when it misses the ROI.
std::vector<cv::Point2d> linePolyline(const PolarLine& lane, int cols, int rows, int roi_rows);

/// Grouping of Section 3.1.2 (also the classical merge): lines sorted by intensity, each joins
/// the first cluster whose representative (its most intense line) is within tol_theta_deg and
/// tol_r_px by polarDelta(), else founds one. A cluster is the intensity-weighted mean of its
/// lines, each first written on the representative's side of the theta wrap, with the summed
/// intensity. Returns clusters with intensity >= min_intensity, most intense first, at most
/// max_lines.
std::vector<PolarLine> groupLines(std::vector<PolarLine> lines, double tol_theta_deg,
                                  double tol_r_px, double min_intensity, int max_lines);

/// MHT detection on a BGR frame (CV_8UC3, any size with at least roi_rows rows; the
/// partitions tile the ROI from the left, the last one in a band may be narrower).
LaneResult detectLanesMht(const cv::Mat& bgr, const MhtParams& p = {});
/// Classical Hough detection on a BGR frame.
LaneResult detectLanesClassical(const cv::Mat& bgr, const ClassicalHoughParams& p = {});

/// The two detectors behind one interface, so the harness and benchmarks can run either.
/// Implementations may keep scratch buffers between calls; they hold no other state.
class LaneDetector {
 public:
  virtual ~LaneDetector() = default;
  virtual LaneResult detect(const cv::Mat& bgr) = 0;
  virtual std::string name() const = 0;  ///< "mht" or "classical", used as metrics keys
};

std::unique_ptr<LaneDetector> makeMhtDetector(const MhtParams& p = {});
std::unique_ptr<LaneDetector> makeClassicalDetector(const ClassicalHoughParams& p = {});

}  // namespace ades::pipeline
