#pragma once
// Private to `ades detect` (detect*.cpp): the pieces of one run and the small structs that pass
// its state between them. detect.cpp drives them; each concern has its own file:
//   detect_inputs.cpp  the input (validation, a folder's listing, reading images or a video)
//   detect_gtsdb.cpp   --gt: GTSDB ground truth, matching, classification scoring
//   detect_lanes.cpp   the lane method, lanes.tusimple.jsonl and --lane-gt scoring
//   detect_report.cpp  signs.json entries, annotation, summary.json and the printed report
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <ostream>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include "ades/ground_truth/lane_metrics.hpp"
#include "ades/ground_truth/sign_classification_scoring.hpp"
#include "ades/harness/detect.hpp"
#include "ades/harness/methods.hpp"
#include "ades/pipeline/lane_detection.hpp"
#include "ades/pipeline/lane_tracking.hpp"
#include "ades/pipeline/sign_model.hpp"
#include "ades/pipeline/sign_types.hpp"
#include "atomic_write.hpp"
#include "progress.hpp"

namespace ades::harness::detect_impl {

using Json = nlohmann::ordered_json;  // keys in the order written, as documented
using pipeline::SignDetection;
using pipeline::SignShape;

constexpr SignShape kShapes[] = {SignShape::kCircle, SignShape::kTriangle};

/// NaN for no denominator, so that the report writes null rather than a made-up zero.
inline double ratio(long num, long den) {
  return den > 0 ? double(num) / double(den) : std::numeric_limits<double>::quiet_NaN();
}

/// "ades detect: warning: ..." on a line of its own (not glued to a progress line).
void warn(Progress& progress, const std::string& message);

// --- Inputs (detect_inputs.cpp) ----------------------------------------------------------------

enum class InputKind { kImage, kFolder, kVideo };

struct Skipped {
  std::string file, reason;
};

/// The input named on the command line, listed (and for a video opened) before anything is
/// written.
struct DetectInput {
  InputKind kind = InputKind::kImage;
  std::filesystem::path path;
  std::vector<std::filesystem::path> files;  ///< images, sorted by name; none for a video
  long ignored_files = 0;                    ///< in a folder: files not images by extension
  cv::VideoCapture video;
  long frames_expected = 0;  ///< the video header's frame count; 0 when unknown
  double fps = 25.0;         ///< the video's, when plausible; the annotated MP4 uses it
  bool isVideo() const { return kind == InputKind::kVideo; }
  const char* kindName() const;
};

/// Checks that the input exists and lists it: a folder's images, one image, else a video
/// (opened by openVideo). Throws InputError.
DetectInput listInput(const std::string& input);
/// Opens a video input and reads its frame count and rate. Throws InputError.
void openVideo(DetectInput& in);

/// One image or frame as read: its file name, frame index (-1 for an image), pixels and path.
using FrameSink = std::function<void(const std::string& name, long frame, const cv::Mat& img,
                                     const std::filesystem::path& src)>;

/// What reading the input came to.
struct ReadSummary {
  long read = 0;  ///< images or frames given to the sink
  std::vector<Skipped> skipped;
  bool ended_early = false;  ///< a video that ended before its header's frame count
  std::string end_reason;
};

/// Reads at most `limit` images or frames (-1: all) into sink, updating progress. Unreadable
/// images of a folder are skipped with a warning; nothing readable at all is an InputError.
ReadSummary readFrames(DetectInput& in, long limit, const FrameSink& sink, Progress& progress);

// --- GTSDB evaluation (detect_gtsdb.cpp) -------------------------------------------------------

struct GtBox {
  cv::Rect2d box;  ///< px; GTSDB's right/bottom are inclusive, so w = right - left + 1
  int class_id = 0;
};
using GtsdbTruth = std::map<std::string, std::vector<GtBox>>;  ///< by image file name

/// The detector's target shape of a GTSDB class; none for the don't-care classes.
std::optional<SignShape> gtsdbTarget(int class_id);
/// Ground truth by image file name (without folders). Throws InputError naming file:line.
GtsdbTruth loadGtsdb(const std::string& path);

/// What became of each detection of one image.
enum class Outcome { kTp, kFp, kDontCare };

struct ShapeEval {
  long gt = 0, tp = 0, fn = 0, fp = 0, dont_care = 0;
  void add(const ShapeEval& o);
  Json json() const;
};

struct ImageEval {
  std::map<SignShape, ShapeEval> by_shape;
  std::vector<Outcome> outcomes;  ///< per detection
  std::vector<bool> gt_found;     ///< per gt box: a target that was matched
  std::vector<int> matched_gt;    ///< per detection: the gt box it matched, or -1
};

/// --gt: the ground truth and the totals over the images read.
class GtsdbScore {
 public:
  GtsdbScore(GtsdbTruth gt, double min_iou, double min_width_px = 0.0);

  /// One image's boxes (none when gt.txt does not list it) and its evaluation.
  struct Image {
    const std::vector<GtBox>* boxes = nullptr;
    ImageEval eval;
  };
  /// Scores one image's detections; `classified`: their classes too (a model ran).
  Image add(const std::string& name, const std::vector<SignDetection>& signs, bool classified);

  /// Warns about images gt.txt lists that were not read (a folder only: a single image is
  /// meant to be one of many) and returns them.
  std::vector<std::string> finish(Progress& progress, const std::string& gt_file, bool folder);

  /// summary.json "evaluation"; read: images read; model: the classification model, or null.
  Json json(const DetectOptions& opt, long read, const std::vector<std::string>& not_read,
            const pipeline::SignClassificationModel* model) const;
  /// The evaluation table (and the classification line with a model).
  void print(std::ostream& os, const DetectOptions& opt, long read, bool classified) const;
  /// classification_confusion_<shape>.csv for each shape the model has.
  void writeConfusion(const std::filesystem::path& out_dir,
                      const pipeline::SignClassificationModel& model) const;

 private:
  ShapeEval overall() const;

  GtsdbTruth gt_;
  std::map<std::string, std::string> by_stem_;  ///< so that gt.txt's 00001.ppm finds 00001.jpg
  double min_iou_;
  double min_width_;  ///< px, narrower targets are don't-care
  std::set<std::string> used_;
  std::map<SignShape, ShapeEval> totals_ = {{SignShape::kCircle, {}}, {SignShape::kTriangle, {}}};
  long other_signs_ = 0, images_with_gt_ = 0;
  ground_truth::ClassificationAccumulator cls_;  ///< matched signs of mapped GTSDB classes
  long cls_unmapped_ = 0;                        ///< matched signs of classes not in the catalog
};

// --- Lanes (detect_lanes.cpp) ------------------------------------------------------------------

using ground_truth::LanePolyline;
using LaneLabels = std::map<std::string, ground_truth::TusimpleRecord>;  ///< by file name

/// TuSimple labels by file name (raw_file without folders). Errors name file:line:field.
LaneLabels loadLaneLabels(const std::string& path);

/// Lanes of one image or frame, input pixels.
struct LaneFrame {
  std::vector<LanePolyline> polylines;  ///< non-empty ones, input px, near to far
  double ms = 0.0;                      ///< resize + detection (+ tracking)
};

/// The lanes (light blue) and a label's points (white dots) over an annotated image.
void drawLanes(cv::Mat& img, const std::vector<LanePolyline>& lanes,
               const ground_truth::TusimpleRecord* label);

/// The run's lane method: detection (and on a video its tracker) per frame, one TuSimple line
/// per frame, and with labels the TuSimple and CULane scores.
class LaneRun {
 public:
  LaneRun(const LaneMethod& method, const LaneDetectorEntry& detector, bool video,
          std::optional<LaneLabels> labels);

  /// The lanes of one image or frame: resized to the pipeline's frame, detected (and tracked),
  /// scaled back.
  LaneFrame detect(const cv::Mat& img);
  /// Records a frame's lanes (its TuSimple line, counts, scores); returns its label, if any.
  const ground_truth::TusimpleRecord* record(const std::string& raw_file, cv::Size size,
                                             const LaneFrame& lanes);
  /// Scores labelled frames that were not read as frames without lanes, with a warning.
  void finish(Progress& progress, const std::string& lane_gt_file);

  /// summary.json "lanes"; read: images or frames read.
  Json json(long read, const std::string& lane_gt_file) const;
  /// The "lanes: ..." line of the report (without its newline).
  void print(std::ostream& os, long read, const std::string& unit,
             const std::string& lane_gt_file) const;
  /// lanes.tusimple.jsonl.
  std::string jsonLines() const;

 private:
  const LaneMethod& method_;
  const LaneDetectorEntry& entry_;
  std::unique_ptr<pipeline::LaneDetector> detector_;
  std::unique_ptr<pipeline::LaneTracker> tracker_;  ///< videos of a tracked method only
  std::optional<LaneLabels> labels_;
  std::vector<std::string> lines_;  ///< lanes.tusimple.jsonl
  std::vector<double> ms_;
  long lanes_ = 0, frames_with_lanes_ = 0, frames_not_16_9_ = 0;
  ground_truth::TusimpleTotals tusimple_;
  ground_truth::CulaneTotals culane_;
  std::set<std::string> labels_used_;
  std::vector<std::string> labels_missing_;
};

// --- Report (detect_report.cpp) ----------------------------------------------------------------

/// signs.json's "signs" of one image or frame.
Json signsJson(const std::vector<SignDetection>& det, bool tracks, bool classified);

/// Detections by shape; with ground truth by outcome, and the ground truth itself.
cv::Mat annotate(const cv::Mat& bgr, const std::vector<SignDetection>& det,
                 const std::vector<GtBox>* gt, const ImageEval* ev, bool tracks);

/// annotated/: a PNG per image (its stem, or its whole name when two images share a stem), or
/// one MP4 for a video, opened at the first frame's size.
class Annotator {
 public:
  Annotator(std::filesystem::path dir, const DetectInput& in);
  void add(const cv::Mat& vis, const std::filesystem::path& src);
  /// Gives the MP4 its final name; without a commit it is removed.
  void commit();

 private:
  std::filesystem::path dir_, video_path_;
  bool video_input_;
  double fps_;
  std::map<std::string, int> stem_count_;
  std::unique_ptr<AtomicVideoWriter> video_;
  cv::Size video_size_;
};

/// The sign side of a run: signs.json's entries, counts and timing.
struct SignRun {
  std::vector<std::string> entries;  ///< one JSON object per image or frame
  std::map<SignShape, long> count = {{SignShape::kCircle, 0}, {SignShape::kTriangle, 0}};
  std::vector<double> ms, classify_ms;
};

/// Everything one run holds, from the validated options to the totals the report needs.
struct DetectRun {
  const DetectOptions& opt;
  const LaneMethod& lane_method;
  const SignDetectorEntry& sign_method;
  DetectInput input;
  std::unique_ptr<pipeline::SignClassificationModel> model;  ///< --model; null: none
  std::unique_ptr<pipeline::SignDetector> detector;
  std::optional<GtsdbScore> gtsdb;  ///< --gt
  LaneRun lanes;
  SignRun signs;
  ReadSummary read;
  std::vector<std::string> gt_not_read;  ///< --gt: listed images that were not read
  double total_s = 0.0;
};

/// summary.json.
Json summaryJson(const DetectRun& run);
/// signs.json, lanes.tusimple.jsonl, summary.json (and the confusion CSVs), atomically.
void writeOutputs(const DetectRun& run, const Json& summary);
/// What the run found, printed.
void printReport(const DetectRun& run, std::ostream& os);

}  // namespace ades::harness::detect_impl
