// Placeholder: brightness correction, colour labeler and extraction (issue 4) are being written.
#include "ades/pipeline/sign_extraction.hpp"

namespace ades::pipeline {

bool extractSign(const cv::Mat&, const cv::Rect2d&, SignShape, double, cv::Mat& interior,
                 const ExtractionParams&) {
  interior.release();
  return false;
}

}  // namespace ades::pipeline
