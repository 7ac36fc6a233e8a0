#pragma once
// Rendered frames of the default scenario, made once per process for the benchmarks.
#include <vector>

#include <opencv2/core.hpp>

#include "ades/renderer/renderer.hpp"
#include "ades/sim/camera.hpp"
#include "ades/sim/scenario.hpp"

namespace ades::bench {

struct BenchScene {
  sim::Scenario scenario;
  std::vector<sim::PinholeCamera> cameras;  ///< camera placed at sampled ego poses
  std::vector<cv::Mat> frames;              ///< the frames rendered from them
  renderer::Renderer* renderer = nullptr;   ///< the renderer that drew them, scene loaded
};

/// straight_day, 60 poses spread over its drive.
BenchScene& benchScene();

}  // namespace ades::bench
