// Placeholder: `ades detect` (issue 4) is being written.
#include "ades/harness/detect.hpp"

#include <stdexcept>

namespace ades::harness {

int runDetect(const DetectOptions&) { throw std::logic_error("ades detect: not implemented yet"); }

}  // namespace ades::harness
