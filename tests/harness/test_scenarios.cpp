// Scenario regression tests: every scenario in scenarios/ is driven for its full duration and
// must meet the `expect` thresholds it declares. Labelled "scenario" (slow).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "ades/harness/run_loop.hpp"
#include "ades/harness/sign_training.hpp"

namespace fs = std::filesystem;

namespace ades::harness {
namespace {

std::vector<std::string> scenarioFiles() {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(ADES_SCENARIO_DIR))
    if (e.path().extension() == ".yaml") out.push_back(e.path().stem().string());
  std::sort(out.begin(), out.end());
  return out;
}

class ScenarioRun : public testing::TestWithParam<std::string> {};

TEST_P(ScenarioRun, MeetsItsExpectations) {
  const sim::Scenario sc =
      sim::loadScenario(std::string(ADES_SCENARIO_DIR) + "/" + GetParam() + ".yaml");
  ASSERT_FALSE(sc.expectations.empty()) << "a library scenario must declare what it expects";
  validateExpectations(sc);
  RunOptions opt;
  opt.write_outputs = false;
  opt.progress = false;
  // The scenario's own `methods` (or the default set) run: every expectation names one of
  // them, or validateExpectations() above has thrown.
  // The committed default model classifies when a scenario expects classification figures.
  if (std::any_of(sc.expectations.begin(), sc.expectations.end(),
                  [](const auto& x) { return x.metric.rfind("classification.", 0) == 0; })) {
    opt.sign_model_path = std::string(ADES_MODEL_DIR) + "/default.model";
    opt.sign_model = std::make_shared<const pipeline::SignClassificationModel>(
        loadSignModel(opt.sign_model_path));
  }
  const RunResult r = runScenario(sc, opt);
  EXPECT_FALSE(r.ended_early);
  EXPECT_EQ(r.frames, r.frames_planned);
  for (const auto& c : checkExpectations(sc, r))
    EXPECT_TRUE(c.passed) << c.expectation.metric << " = " << c.value << " (min "
                          << c.expectation.min << ", max " << c.expectation.max << ")";
}

INSTANTIATE_TEST_SUITE_P(Library, ScenarioRun, testing::ValuesIn(scenarioFiles()),
                         [](const testing::TestParamInfo<std::string>& i) { return i.param; });

}  // namespace
}  // namespace ades::harness
