// Placeholder: the GA detector (issue 4) is being written.
#include "ades/pipeline/sign_detection.hpp"

#include <stdexcept>

namespace ades::pipeline {

std::unique_ptr<SignDetector> makeGaSignDetector(const SignDetectorParams&, std::uint64_t) {
  throw std::logic_error("makeGaSignDetector: not implemented yet");
}

}  // namespace ades::pipeline
