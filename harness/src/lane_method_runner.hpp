#pragma once
// The chosen lane methods on one frame: each detector the methods need runs once, each
// method's tracker (with its report rule) runs on its detector's lanes, and each method is
// timed as one unit, detector plus tracker.
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "ades/harness/methods.hpp"
#include "ades/harness/run_loop.hpp"
#include "ades/pipeline/lane_detection.hpp"
#include "ades/pipeline/lane_tracking.hpp"

namespace ades::harness {

/// One method's output on the current frame.
struct LaneMethodOutput {
  const LaneMethod* method = nullptr;
  std::vector<pipeline::PolarLine> lines;           ///< thesis reference
  std::vector<std::vector<cv::Point2d>> polylines;  ///< image px, near to far, per line
  std::vector<pipeline::TrackedLane> tracks;        ///< with a tracker: the reported tracks
  const pipeline::LaneResult* detection = nullptr;  ///< its detector's result this frame
  double ms = 0.0;                                  ///< ms, detector + tracker
};

class LaneMethodRunner {
 public:
  /// names: LaneMethod names (checked: CV_Assert on an unknown one, a caller's bug).
  explicit LaneMethodRunner(const std::vector<std::string>& names);

  /// Runs every method on the frame; the outputs are in `names` order and stay valid until the
  /// next call.
  const std::vector<LaneMethodOutput>& run(const cv::Mat& bgr);

  /// Adds each jitter-measured method's frame-to-frame change into jitter[key].
  void addJitter(std::map<std::string, LaneJitterTotals>& jitter);

 private:
  struct Detector {
    std::unique_ptr<pipeline::LaneDetector> detector;
    pipeline::LaneResult result;
    double ms = 0.0;
  };
  struct Method {
    const LaneMethod* method;
    Detector* detector;
    std::unique_ptr<pipeline::LaneTracker> tracker;
    std::unique_ptr<pipeline::LaneTracker> jitter_ids;  ///< untracked methods: ids only
    std::map<int, pipeline::PolarLine> last;            ///< previous frame's lines by track id
  };
  std::map<std::string, Detector> detectors_;
  std::vector<Method> methods_;
  std::vector<LaneMethodOutput> outputs_;
  cv::Size frame_size_;
};

}  // namespace ades::harness
