#pragma once
/// Turns a NetworkSpec into a .net.xml that SUMO loads: as is, through netconvert (plain
/// node/edge XML) or through netgenerate.
#include <stdexcept>
#include <string>

#include "ades/sim/scenario.hpp"

namespace ades::sim {

class NetworkBuildError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The seed SUMO's tools are given for a scenario seed: netconvert, netgenerate and sumo take
/// a signed 32-bit --seed, so the scenario's [0, 2^32) is taken modulo 2^31.
inline std::uint32_t toolSeed(std::uint32_t seed) {
  return seed & 0x7fffffffu;
}

/// Returns the path of a .net.xml. For the generated kinds it is written into work_dir (which
/// must exist). The tool's own error output is part of the exception's message.
std::string buildNetwork(const NetworkSpec& spec, const std::string& work_dir, std::uint32_t seed);

}  // namespace ades::sim
