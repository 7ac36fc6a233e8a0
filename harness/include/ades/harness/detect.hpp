#pragma once
/// `ades detect`: the pipeline on real footage (an image, a folder of images or a video) at
/// any resolution, writing signs.json, lanes.tusimple.jsonl and summary.json; optionally
/// evaluated against GTSDB-style sign ground truth and TuSimple-style lane labels.
#include <string>

#include "ades/harness/input_error.hpp"
#include "ades/harness/methods.hpp"

namespace ades::harness {

struct DetectOptions {
  std::string input;    ///< a video, an image or a folder of images
  std::string out_dir;  ///< signs.json and summary.json (and annotated/) go here
  /// At most one lane method and one sign detector of the registry (methods.hpp). A list that
  /// names no lane method keeps the shipped one (mht_robust_hmm), one that names no sign
  /// detector keeps the GA, so `--methods peer` swaps the sign detector alone. A tracked
  /// method runs its tracker on videos only: independent images are no sequence, so there its
  /// detector runs alone.
  MethodSelection methods{{kShippedLaneMethod}, {"ga"}};
  std::string gt_file;          ///< GTSDB gt.txt (file;left;top;right;bottom;classId); empty: none
  unsigned long long seed = 0;  ///< GA seed
  long max_frames = -1;         ///< videos: frames to read at most; -1 all
  double min_iou = 0.5;         ///< evaluation: a detection matches a sign at this IoU or more
  /// px, evaluation: red-rimmed signs narrower than this in the input image are don't-care
  /// (neither a miss when missed nor a false positive when found); 0 counts every sign.
  double min_width_px = 0.0;
  bool annotate = false;  ///< also write annotated images (or an MP4) into annotated/
  /// Sign classification model (`ades train`) for the detections (GA or peer); empty: none.
  /// With --gt, the German classes that exist in the Turkish catalog are scored.
  std::string model_path;
  /// TuSimple label JSON lines (one {"lanes", "h_samples", "raw_file"} per line) to score the
  /// lanes against, matched by raw_file's file name; empty: none.
  std::string lane_gt_file;
  bool progress = true;  ///< progress lines on stderr
};

/// Runs the detectors; returns the process exit code (0 ok). Throws InputError for
/// bad input and std::runtime_error when an output cannot be written.
int runDetect(const DetectOptions& options);

}  // namespace ades::harness
