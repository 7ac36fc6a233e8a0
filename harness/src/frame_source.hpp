#pragma once
// The scene side of the run loop: SUMO, the renderer, the camera's output stage and the
// ground truth, one frame at a time. With render-ahead, a second thread owns the world (libsumo
// and the OSMesa context are used from that thread only) and prepares frame k+1 while the
// caller works on frame k; the frames are the same either way.
#include <condition_variable>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include <opencv2/core.hpp>

#include "ades/ground_truth/lane_ground_truth.hpp"
#include "ades/ground_truth/sign_ground_truth.hpp"
#include "ades/sim/camera.hpp"
#include "ades/sim/scenario.hpp"

namespace ades::harness {

class ScenarioWorld;

/// One prepared frame.
struct SceneFrame {
  long index = 0;
  sim::VehiclePose pose;
  long vehicles = 0;                                ///< other vehicles in the simulation
  sim::PinholeCamera camera;                        ///< placed on the ego for this frame
  cv::Mat bgr;                                      ///< the output frame (after the sensor effects)
  cv::Mat ids;                                      ///< the ID buffer, aligned with bgr
  std::vector<ground_truth::LaneBoundaryGt> lanes;  ///< the ROI truth, (r, θ) scoring
  std::vector<ground_truth::LaneBoundaryGt> lanes_full;  ///< the full-lane truth, TuSimple, CULane
  std::vector<ground_truth::SignGt> signs;
  /// ms; render_ms covers the colour frame and the ID buffer, drawn in one pass
  double sim_ms = 0, render_ms = 0, effects_ms = 0, ground_truth_ms = 0;
};

/// What the caller needs to know of the world before the first frame.
struct SceneInfo {
  long signs_placed = 0;
  double time0_s = 0.0;  ///< s, SUMO time of frame 0
};

class FrameSource {
 public:
  /// Builds the world (on the worker thread with render_ahead) for frames [0, frames).
  /// Throws what ScenarioWorld throws.
  FrameSource(const sim::Scenario& scenario, long frames, bool render_ahead);
  ~FrameSource();
  FrameSource(const FrameSource&) = delete;
  FrameSource& operator=(const FrameSource&) = delete;

  const SceneInfo& info() const { return info_; }
  /// The next frame into `out`, whose buffers may be reused (so the caller must not keep
  /// references to the previous frame's images); false when the ego has left the network or
  /// all frames are done. Rethrows an error of the worker.
  bool next(SceneFrame& out);

 private:
  bool produce(SceneFrame& f);  // advances the world one frame; false at the end
  void work();                  // the worker thread's loop

  const sim::Scenario& scenario_;
  long frames_ = 0, produced_ = 0;
  bool ahead_ = false;
  std::unique_ptr<ScenarioWorld> world_;
  SceneInfo info_;

  // Render-ahead: one slot handed from the worker to the caller.
  std::thread worker_;
  std::mutex mu_;
  std::condition_variable cv_;
  bool ready_ = false, full_ = false, done_ = false, stop_ = false;
  SceneFrame slot_;
  std::exception_ptr error_;
};

}  // namespace ades::harness
