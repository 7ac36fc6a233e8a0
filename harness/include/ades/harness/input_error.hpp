#pragma once
/// The one error type for bad user input outside scenario files (options, data sets, model
/// specs, ground-truth files): the CLI prints its message and exits 2. Scenario files have
/// sim::ScenarioError, which names file:line:column.
#include <stdexcept>

namespace ades::harness {

struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace ades::harness
