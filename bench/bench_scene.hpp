#pragma once
// Rendered frames of scenarios, made once per process for the benchmarks.
#include <memory>
#include <vector>

#include <opencv2/core.hpp>

#include "ades/harness/scenario_world.hpp"

namespace ades::bench {

struct BenchScene {
  std::unique_ptr<harness::ScenarioWorld> world;
  std::vector<cv::Mat> frames;  ///< output frames at the sampled poses
  long first_frame = 0;         ///< the world stands at this frame after setup
};

/// straight_day as shipped: 60 frames spread over its drive.
BenchScene& plainScene();
/// The "full scene" of the renderer target: straight_day with 20 signs close ahead, roadside
/// scenery, sun shadows and 30 vehicles; the world stands at a frame with traffic in view.
BenchScene& fullScene();

}  // namespace ades::bench
