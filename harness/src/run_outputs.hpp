#pragma once
// What `ades run` writes, owned in one place: frames.csv, ground_truth.jsonl,
// detections.jsonl, tusimple_<key>.jsonl, video.mp4, the inspection PNGs, the confusion
// matrices and metrics.json. Text outputs are kept in memory and written under temporary names
// by commit(), so an interrupted run leaves no file that looks complete.
#include <filesystem>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "ades/ground_truth/sign_scoring.hpp"
#include "ades/harness/run_loop.hpp"
#include "ades/pipeline/sign_types.hpp"
#include "atomic_write.hpp"
#include "frame_source.hpp"
#include "lane_method_runner.hpp"

namespace ades::harness {

/// One sign detector's work on the current frame.
struct SignRun {
  const SignDetectorEntry* entry = nullptr;
  std::unique_ptr<pipeline::SignDetector> detector;
  pipeline::SignResult result;
  ground_truth::SignFrameScore score;
};

/// One lane method's scores on the current frame (what frames.csv and the video show).
struct LaneFrameScores {
  ground_truth::FrameLaneScore thesis;
  std::vector<std::vector<int>> tusimple_x;  ///< the method's xs on TuSimple's rows (-2: absent)
};

class RunOutputs {
 public:
  RunOutputs(const sim::Scenario& scenario, const RunOptions& options,
             const MethodSelection& methods, double time0_s);
  /// The output folder (empty when nothing but PNGs is written).
  const std::filesystem::path& dir() const { return dir_; }

  /// One scored frame. `gt_x`: the full-lane truth's xs on TuSimple's rows
  /// (tusimpleFullHSamples()); lane_scores in `lanes` order.
  void addFrame(const SceneFrame& f, const std::vector<LaneMethodOutput>& lanes,
                const std::vector<LaneFrameScores>& lane_scores,
                const std::vector<std::vector<int>>& gt_x, const std::vector<SignRun>& signs);

  /// Writes every file; the video is closed and renamed.
  void commit(const RunResult& result, const pipeline::SignClassificationModel* model);

 private:
  void addCsvRow(const SceneFrame& f, const std::vector<LaneMethodOutput>& lanes,
                 const std::vector<LaneFrameScores>& lane_scores,
                 const std::vector<SignRun>& signs);
  void addVideoFrame(const SceneFrame& f, const std::vector<LaneMethodOutput>& lanes,
                     const std::vector<SignRun>& signs);

  const sim::Scenario& sc_;
  const RunOptions& opt_;
  std::vector<int> h_samples_;
  int roi_top_ = 0;
  double time0_s_ = 0.0;
  std::filesystem::path dir_;
  std::ostringstream csv_, gt_lines_, det_lines_;
  std::map<std::string, std::ostringstream> tusimple_;
  std::unique_ptr<AtomicVideoWriter> video_;
};

}  // namespace ades::harness
