#pragma once
/// Lane metrics of the public benchmarks, reproduced on our frames: TuSimple (LaneEval in the
/// benchmark's evaluate/lane.py) and CULane (the IoU of 30 px wide lane masks in its C++
/// evaluation). Pixel widths are scaled by the frame width: TuSimple's 20 px belong to a 1280 px
/// wide image, CULane's 30 px to a 1640 px wide one. The pixels-only parts take plain polylines
/// so they serve real footage as well as ground truth.
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "ades/ground_truth/lane_ground_truth.hpp"
#include "ades/pipeline/frame.hpp"
#include "ades/pipeline/polar_line.hpp"

namespace ades::ground_truth {

/// A lane for the metrics: image positions in px (pixel centres at integers, v down), ordered
/// along the lane (ours run near to far).
using LanePolyline = std::vector<cv::Point2d>;

/// TuSimple's x of a lane per h_sample, px; kTusimpleAbsent where the lane is not on that row.
using TusimpleLane = std::vector<int>;
inline constexpr int kTusimpleAbsent = -2;

// ---------------------------------------------------------------------------------------------
// Lane representation

/// TuSimple rows over the lane ROI for a frame of the given height. TuSimple samples rows
/// 160..710 step 10 of a 720 px image: every 10 px from 10 px above the bottom edge up to where
/// the road starts. Here the step is 10 * height / 720 rounded (4 px at 288) unless step_px > 0,
/// the rows run from height - step up to the top of the lane ROI (the bottom roi_rows rows), and
/// are returned top to bottom as in TuSimple. At 512x288 that is 172, 176, ..., 284 (29 rows):
/// the rows of `tusimple_roi` in metrics.json, and of `ades detect`.
std::vector<int> tusimpleHSamples(int height, int roi_rows = pipeline::kLaneRoiRows,
                                  int step_px = 0);

/// TuSimple's own rows scaled to a frame of the given height, top to bottom: round(r * height /
/// 720) for r = 160, 170, ..., 710 (the benchmark labels lanes up to the horizon). At 288 px:
/// 64, 68, ..., 284 (56 rows); at 720 px TuSimple's h_samples themselves. The rows of the
/// full-lane `tusimple` scores.
std::vector<int> tusimpleFullHSamples(int height);

/// x of the polyline on each row, by linear interpolation between the two vertices around the
/// row (the first such segment from the start), rounded to px. kTusimpleAbsent where no
/// segment spans the row or x falls outside columns [0, width).
TusimpleLane tusimpleLaneXs(const LanePolyline& lane, const std::vector<int>& h_samples, int width);

/// tusimpleLaneXs() of each lane, leaving out lanes on none of the rows: TuSimple labels hold no
/// empty lanes, and an empty prediction would only count as a false positive.
std::vector<TusimpleLane> tusimpleLanes(const std::vector<LanePolyline>& lanes,
                                        const std::vector<int>& h_samples, int width);

/// The thesis' lines (global reference, thesisReference()) as two-point polylines across the
/// lane ROI (the bottom roi_rows rows, clipped to the frame's columns), near end first. Lines
/// that do not cross the ROI inside the frame are left out.
std::vector<LanePolyline> lanesFromLines(const std::vector<pipeline::PolarLine>& lines,
                                         cv::Size frame, int roi_rows = pipeline::kLaneRoiRows);

/// The ground truth's ROI polylines (image_polyline: already inside the ROI, near to far).
std::vector<LanePolyline> lanesFromGroundTruth(const std::vector<LaneBoundaryGt>& gt);

/// The ground truth's full polylines (full_polyline: the whole visible boundary, near to far).
std::vector<LanePolyline> fullLanesFromGroundTruth(const std::vector<LaneBoundaryGt>& gt);

/// x of the polyline at row v, px, by linear interpolation along rows (the first segment from
/// the start that spans the row); NaN when none does.
double laneXAtRow(const LanePolyline& lane, double v);

/// Signed lateral error of a predicted lane against the ground truth's image polyline at image
/// row v: (x_pred - x_gt) / px_per_m, m (positive: prediction to the right). Pixels only: the
/// caller picks the row of the distance of interest and the scale there from the camera (on a
/// flat road with a level pinhole camera, v = cy + fy * mount_height / d and px_per_m = fx / d
/// for distance d). NaN when either lane does not span the row.
double lateralErrorAt(const LanePolyline& gt, const LanePolyline& pred, double v, double px_per_m);

/// Signed lateral error in metres of a predicted lane against a ground-truth lane at a forward
/// distance: on the flat road plane z = ground_z seen through the camera, the point of
/// the ground-truth polyline whose distance ahead of the camera (along its horizontal viewing
/// direction) is distance_m fixes an image row; the prediction's column on that row is
/// back-projected too, and the error is the offset between the two ground points along the
/// camera's horizontal right axis (positive: prediction to the right). NaN when the
/// ground-truth lane does not reach that distance or the prediction does not span the row.
double lateralErrorMetres(const LanePolyline& gt, const LanePolyline& pred, double distance_m,
                          const sim::PinholeCamera& camera, double ground_z);

/// The ground-truth side of lateralErrorMetres(), which depends on the ground truth alone: the
/// point of the lane distance_m ahead, so that several methods' lanes are measured against one
/// back-projection of the ground truth per frame.
struct LanePointAhead {
  bool valid = false;      ///< false: the lane does not reach distance_m (every error is NaN)
  double v = NAN;          ///< px, image row of the point
  Eigen::Vector3d ground;  ///< m, the point on the road plane (world frame)
  Eigen::Vector3d right;   ///< the camera's horizontal right axis
};
LanePointAhead lanePointAhead(const LanePolyline& gt, double distance_m,
                              const sim::PinholeCamera& camera, double ground_z);
/// == lateralErrorMetres(gt, pred, distance_m, camera, ground_z) for at = lanePointAhead(gt, ...).
double lateralErrorMetres(const LanePointAhead& at, const LanePolyline& pred,
                          const sim::PinholeCamera& camera, double ground_z);

/// Median and 95th percentile (linear interpolation) of |values|; NaN when empty.
struct AbsErrorSummary {
  double median = NAN;
  double p95 = NAN;
  long n = 0;
};
AbsErrorSummary summarizeAbsErrors(std::vector<double> values);

// ---------------------------------------------------------------------------------------------
// TuSimple (evaluate/lane.py, LaneEval)

struct TusimpleParams {
  double pixel_thresh_px = 20.0;   ///< px at kTusimpleWidthPx, LaneEval.pixel_thresh
  double pt_thresh = 0.85;         ///< share of rows within threshold, LaneEval.pt_thresh
  double max_run_time_ms = 200.0;  ///< ms, slower frames score (0, 0, 1)
  static constexpr int kTusimpleWidthPx = 1280;  ///< px, TuSimple's image width
};

/// LaneEval.get_angle: atan of the least-squares slope dx/dy over the rows where x >= 0, rad;
/// 0 with fewer than two such rows.
double tusimpleLaneAngle(const TusimpleLane& xs, const std::vector<int>& h_samples);

/// LaneEval.line_accuracy: share of all rows (absent ones included) where |pred - gt| < thresh,
/// an absent x (< 0) taken as -100 on either side, so rows absent in both count as right.
double tusimpleLineAccuracy(const TusimpleLane& pred, const TusimpleLane& gt, double thresh_px);

struct TusimpleFrameScore {
  double accuracy = 0.0;  ///< LaneEval.bench's first value
  double fp = 0.0;        ///< share of predictions not matched (may be < 0, as lane.py)
  double fn = 0.0;        ///< share of ground-truth lanes missed
};

/// LaneEval.bench for one frame. The threshold of each ground-truth lane is
/// pixel_thresh * frame_width / 1280 / cos(tusimpleLaneAngle(gt)). A ground-truth lane is
/// matched when its best prediction (any, not one-to-one) reaches pt_thresh. accuracy = sum of
/// the best accuracies / max(min(4, #gt), 1), fp = (#pred - #matched) / #pred (0 without
/// predictions), fn = #missed / max(min(#gt, 4), 1); with more than 4 ground-truth lanes the
/// lowest best accuracy and one miss are forgiven. More than #gt + 2 predictions, or a
/// run time above max_run_time_ms, scores (0, 0, 1). Throws std::invalid_argument when a lane's
/// length differs from h_samples' (lane.py's "Format of lanes error").
TusimpleFrameScore scoreTusimple(const std::vector<TusimpleLane>& pred,
                                 const std::vector<TusimpleLane>& gt,
                                 const std::vector<int>& h_samples, int frame_width,
                                 double run_time_ms = 0.0, const TusimpleParams& p = {});

/// LaneEval.bench_one_submit: the sums over frames divided by the number of frames. Add one
/// score per ground-truth frame (a frame without prediction: score it with no lanes). Empty
/// totals give NaN.
struct TusimpleTotals {
  double accuracy_sum = 0.0;
  double fp_sum = 0.0;
  double fn_sum = 0.0;
  long frames = 0;
  void add(const TusimpleFrameScore& s) {
    accuracy_sum += s.accuracy;
    fp_sum += s.fp;
    fn_sum += s.fn;
    ++frames;
  }
  double accuracy() const { return frames > 0 ? accuracy_sum / double(frames) : NAN; }
  double fp() const { return frames > 0 ? fp_sum / double(frames) : NAN; }
  double fn() const { return frames > 0 ? fn_sum / double(frames) : NAN; }
};

// ---------------------------------------------------------------------------------------------
// TuSimple JSON lines (one object per line, as the benchmark's label and submission files)

struct TusimpleRecord {
  std::vector<TusimpleLane> lanes;  ///< px, each as long as h_samples
  std::vector<int> h_samples;       ///< px, rows
  std::string raw_file;             ///< the frame's path
  double run_time_ms = -1.0;        ///< ms, -1 when absent (labels carry none)
};

/// {"lanes": [[...], ...], "h_samples": [...], "raw_file": "...", "run_time": ...} on one line,
/// without a newline; "run_time" (ms) only when run_time_ms >= 0.
std::string tusimpleJsonLine(const std::vector<std::vector<int>>& lanes_x,
                             const std::vector<int>& h_samples, const std::string& raw_file,
                             double run_time_ms = -1);

/// Parses one line. Numbers that are not integers are rounded to px (TuSimple stores integers).
/// Throws std::runtime_error "file:line: field 'name': reason" on bad JSON, a missing or
/// mistyped field, or a lane whose length differs from h_samples'.
TusimpleRecord parseTusimpleJsonLine(const std::string& text, const std::string& file, int line_no);

// ---------------------------------------------------------------------------------------------
// CULane (evaluate/src/lane_compare.cpp, counter.cpp)

/// CULane's lane width, 30 px at 1640 px, scaled to frame_width, rounded, at least 1.
int culaneLaneWidthPx(int frame_width);

/// A lane drawn as CULane does: cv::line of the given thickness between consecutive vertices
/// (rounded to px, 8-connected) into a CV_8UC1 mask of the frame size, 1 on the lane.
/// CULane spline-interpolates annotations of more than two points first; ours are dense
/// polylines (or straight lines), so they are drawn as they are.
cv::Mat culaneLaneMask(const LanePolyline& lane, cv::Size frame, int width_px);

/// IoU of two masks from culaneLaneMask(); 0 when the union is empty.
double maskIou(const cv::Mat& a, const cv::Mat& b);

/// One-to-one assignment of rows to columns with the largest summed weight (Hungarian method,
/// O(n^2 m)); min(rows, cols) pairs. Returns the column of each row, -1 when unassigned.
std::vector<int> maxWeightAssignment(const std::vector<std::vector<double>>& weight);

struct CulaneParams {
  double iou_threshold = 0.5;  ///< a matched pair counts when its IoU is above this
  int width_px = 0;            ///< px, lane width; 0: culaneLaneWidthPx(frame width)
};

struct CulaneFrameScore {
  int tp = 0;
  int fp = 0;
  int fn = 0;
  std::vector<std::pair<int, int>> matches;  ///< (ground-truth index, prediction index), tp ones
  std::vector<std::vector<double>> iou;      ///< [gt][pred]
};

/// CULane's Counter::count_im_pair: IoU of every (gt, pred) pair (0 when either lane has fewer
/// than two vertices), the assignment maximising the summed IoU, tp = assigned pairs with IoU
/// above the threshold, fp = #pred - tp, fn = #gt - tp.
CulaneFrameScore scoreCulane(const std::vector<LanePolyline>& pred,
                             const std::vector<LanePolyline>& gt, cv::Size frame,
                             const CulaneParams& p = {});

// ---------------------------------------------------------------------------------------------
// Per-frame scoring of several methods

/// Scores several methods' lanes against one frame's ground truth, with the results of
/// tusimpleLanes(), scoreTusimple() and scoreCulane() to the bit. `ades run` scores every lane
/// method on every frame against the same ground truth, so what depends on the ground truth
/// alone (its TuSimple xs and thresholds, its CULane masks) is made once per frame in
/// setGroundTruth(), and the buffers are kept from frame to frame. A CULane mask is kept as
/// the bits of the rows' words that hold its pixels (a 9 px wide lane covers a few percent of a
/// 512x288 frame), so a pair's IoU counts the common bits of the rows both lanes cover instead
/// of two full frames. A predicted lane is drawn once per frame however many methods report
/// it, and not at all when it cannot reach any ground-truth lane (its IoUs are 0 then). Not
/// thread-safe: scoreCulane() reuses the object's buffers.
class LaneFrameScorer {
 public:
  /// frame: px, the image size the lanes are in; h_samples: px, TuSimple rows
  /// (tusimpleFullHSamples() or tusimpleHSamples()); p: CULane's threshold and lane width.
  LaneFrameScorer(cv::Size frame, std::vector<int> h_samples, const CulaneParams& p = {});

  /// The frame's ground truth (image polylines, near to far), once per frame before scoring.
  /// tusimple: which lanes TuSimple scores (tusimpleSelection()); null: all. CULane scores all.
  void setGroundTruth(const std::vector<LanePolyline>& gt,
                      const std::vector<bool>* tusimple = nullptr);

  /// tusimpleLanes(gt, h_samples, frame width) of the current ground truth.
  const std::vector<TusimpleLane>& gtTusimple() const { return gt_x_; }

  /// scoreTusimple(pred_x, gtTusimple(), h_samples, frame width, run_time_ms, p).
  TusimpleFrameScore scoreTusimple(const std::vector<TusimpleLane>& pred_x,
                                   double run_time_ms = 0.0, const TusimpleParams& p = {}) const;

  /// scoreCulane(pred, gt, frame, CulaneParams of the constructor) of the current ground truth.
  CulaneFrameScore scoreCulane(const std::vector<LanePolyline>& pred);

  cv::Size frameSize() const { return frame_; }                    ///< px
  const std::vector<int>& hSamples() const { return h_samples_; }  ///< px, TuSimple rows
  int laneWidthPx() const { return width_px_; }  ///< px, the CULane masks' line width

 private:
  /// Row y of a mask: its nonzero pixels lie in words k0..k1 of the row (columns 64 k0 to
  /// 64 k1 + 63; none when k0 > k1), stored from bits[offset] on.
  struct MaskRow {
    int k0, k1;     ///< first and last word of the row holding a nonzero pixel
    size_t offset;  ///< index of word k0 in bits
  };
  /// A CULane mask (culaneLaneMask()) as bits, one per pixel, in 64-column words. Pixels
  /// outside the rows' words are zero.
  struct BitMask {
    int y0 = 0;                  ///< px, first row with a nonzero pixel
    int y1 = -1;                 ///< px, last such row; y1 < y0 when the mask is empty
    int k_min = 0, k_max = -1;   ///< first and last word holding a nonzero pixel, any row
    std::vector<MaskRow> rows;   ///< rows y0..y1
    std::vector<uint64_t> bits;  ///< bit c % 64 of word c / 64: the pixel in column c
    long count = 0;              ///< nonzero pixels, countNonZero() of the full mask
  };

  /// pts_ := the lane's vertices rounded as culaneLaneMask() rounds them, repeats dropped.
  void roundVertices(const LanePolyline& lane);
  /// Draws pts_ and takes the mask off the canvas into out, leaving the canvas zero.
  void drawMask(BitMask& out);
  /// False when no pixel pts_ draws can fall on a ground-truth lane's pixels.
  bool mayMeetGroundTruth() const;
  /// maskIou() of the two full masks.
  static double iou(const BitMask& a, const BitMask& b);

  cv::Size frame_;
  std::vector<int> h_samples_;
  CulaneParams culane_;
  int width_px_ = 1;                       ///< px
  double reach_ = 0;                       ///< px, no pixel of a drawn segment lies farther from it
  std::vector<LanePolyline> tusimple_gt_;  ///< the lanes TuSimple scores, when a subset
  std::vector<TusimpleLane> gt_x_;         ///< px
  std::vector<double> gt_cos_;             ///< cos(tusimpleLaneAngle()) of each gt_x_ lane
  std::vector<BitMask> gt_masks_;  ///< the first gt_drawn_.size() hold the ground truth's lanes
  std::vector<bool> gt_drawn_;     ///< per ground-truth lane: 2 vertices or more (else IoU 0)
  /// This frame's distinct predicted lanes: the rounded vertices and the mask of the first
  /// n_pred_ entries. Buffers are kept for the next frames.
  std::vector<std::vector<cv::Point>> pred_keys_;
  std::vector<BitMask> pred_masks_;
  size_t n_pred_ = 0;
  std::vector<int> pred_index_;  ///< per lane of the current call: its pred_masks_ entry, or -1
  cv::Mat canvas_;               ///< CV_8UC1 of the frame size, all zero between masks
  std::vector<int> cand_lo_, cand_hi_;  ///< px, per frame row, the columns a lane may cover
  std::vector<cv::Point> pts_;          ///< px, the rounded vertices of the lane being drawn
};

/// Run totals; precision, recall and F1 as CULane's evaluation prints them. A rate with an
/// empty denominator is NaN.
struct CulaneTotals {
  long tp = 0;
  long fp = 0;
  long fn = 0;
  void add(const CulaneFrameScore& s) {
    tp += s.tp;
    fp += s.fp;
    fn += s.fn;
  }
  double precision() const { return tp + fp > 0 ? double(tp) / double(tp + fp) : NAN; }
  double recall() const { return tp + fn > 0 ? double(tp) / double(tp + fn) : NAN; }
  double f1() const {
    const double p = precision(), r = recall();
    if (std::isnan(p) || std::isnan(r)) return NAN;
    return p + r > 0 ? 2 * p * r / (p + r) : 0.0;
  }
};

}  // namespace ades::ground_truth
