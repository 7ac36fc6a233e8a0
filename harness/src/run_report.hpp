#pragma once
// metrics.json of a run, built from the registry: keys only for the methods that ran.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ades/harness/run_loop.hpp"

namespace ades::harness {

nlohmann::json metricsJson(const RunResult& r, const sim::Scenario& scenario);
/// timing_ms keys, in report order, for the methods that run.
std::vector<std::string> timingStages(const MethodSelection& methods);

}  // namespace ades::harness
