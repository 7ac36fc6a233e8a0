// Placeholder: the HoughCircles / approxPolyDP peer (issue 4) is being written.
#include "ades/pipeline/sign_peers.hpp"

#include <stdexcept>

namespace ades::pipeline {

std::unique_ptr<SignDetector> makePeerSignDetector(const PeerSignParams&) {
  throw std::logic_error("makePeerSignDetector: not implemented yet");
}

}  // namespace ades::pipeline
