#pragma once
/// `ades detect`: the pipeline on real footage (an image, a folder of images or a video) at
/// any resolution, writing signs.json, lanes.tusimple.jsonl and summary.json; optionally
/// evaluated against GTSDB-style sign ground truth and TuSimple-style lane labels.
#include <stdexcept>
#include <string>

namespace ades::harness {

/// Bad input the user can fix (nothing readable, bad ground-truth line, bad option value):
/// the CLI prints it and exits 2.
struct DetectInputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct DetectOptions {
  std::string input;            ///< a video, an image or a folder of images
  std::string out_dir;          ///< signs.json and summary.json (and annotated/) go here
  std::string detector = "ga";  ///< "ga" (thesis) or "peer" (HoughCircles / approxPolyDP)
  std::string gt_file;          ///< GTSDB gt.txt (file;left;top;right;bottom;classId); empty: none
  unsigned long long seed = 0;  ///< GA seed
  long max_frames = -1;         ///< videos: frames to read at most; -1 all
  double min_iou = 0.5;         ///< evaluation: a detection matches a sign at this IoU or more
  bool annotate = false;        ///< also write annotated images (or an MP4) into annotated/
  /// Sign classification model (`ades train`) for the detections (GA or peer); empty: none.
  /// With --gt, the German classes that exist in the Turkish catalog are scored.
  std::string model_path;
  /// TuSimple label JSON lines (one {"lanes", "h_samples", "raw_file"} per line) to score the
  /// lanes against, matched by raw_file's file name; empty: none.
  std::string lane_gt_file;
  bool progress = true;  ///< progress lines on stderr
};

/// Runs the detector; returns the process exit code (0 ok). Throws DetectInputError for
/// bad input and std::runtime_error when an output cannot be written.
int runDetect(const DetectOptions& options);

}  // namespace ades::harness
