#pragma once
// Hand-built sign ground truth for the scoring tests.
#include <opencv2/core.hpp>

#include "ades/ground_truth/sign_ground_truth.hpp"
#include "ades/sim/sign_catalog.hpp"

namespace ades::ground_truth::test {

/// A face of a catalog class with its box (clipped and unclipped the same).
inline SignGt gtAt(int instance, int class_id, cv::Rect2d box, bool counted = true) {
  SignGt g;
  g.instance_id = instance;
  g.class_id = class_id;
  g.shape = sim::findSignClass(class_id)->shape;
  g.bbox = box;
  g.bbox_unclipped = box;
  g.counted = counted;
  return g;
}

}  // namespace ades::ground_truth::test
