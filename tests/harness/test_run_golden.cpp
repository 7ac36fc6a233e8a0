// The run loop's metrics must not move when the harness is reorganised or sped up: short drives
// of two scenarios are compared, number by number, with golden metrics.json files (timings
// aside). The golden files were written by `ades run SCENARIO --frames 90` of the harness before
// its methods were put in one registry (every method ran then, the peer included, with
// models/default.model). To regenerate them from the current code after an intended change of a
// metric, run this test with ADES_REGENERATE_GOLDEN=1 and commit the files it rewrites.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ades/harness/run_loop.hpp"
#include "ades/harness/sign_training.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace ades::harness {
namespace {

constexpr long kFrames = 90;

fs::path goldenPath(const std::string& scenario) {
  return fs::path(ADES_TEST_DATA_DIR) / "golden" / (scenario + "_90.metrics.json");
}

json runMetrics(const std::string& scenario, const std::optional<MethodSelection>& methods,
                bool render_ahead = true) {
  const sim::Scenario sc =
      sim::loadScenario(std::string(ADES_SCENARIO_DIR) + "/" + scenario + ".yaml");
  RunOptions opt;
  opt.write_outputs = false;
  opt.progress = false;
  opt.max_frames = kFrames;
  opt.methods = methods;
  opt.render_ahead = render_ahead;
  opt.sign_model_path = std::string(ADES_MODEL_DIR) + "/default.model";
  opt.sign_model =
      std::make_shared<const pipeline::SignClassificationModel>(loadSignModel(opt.sign_model_path));
  return json::parse(runScenario(sc, opt).metrics_json);
}

// Timings vary from run to run; `methods` (the list that ran) is newer than the golden files.
bool isTiming(const std::string& path) {
  return path.rfind("timing_ms", 0) == 0 || path == "loop_fps" || path == "methods";
}

// Every number and boolean of `golden` (timings aside) must be in `now` with the same value;
// the paths compared are appended to `compared`.
void expectSameNumbers(const json& golden, const json& now, const std::string& path,
                       std::vector<std::string>& compared) {
  if (isTiming(path)) return;
  if (golden.is_object()) {
    for (auto it = golden.begin(); it != golden.end(); ++it) {
      const std::string p = path.empty() ? it.key() : path + "." + it.key();
      if (isTiming(p)) continue;
      if (!now.is_object() || !now.contains(it.key())) {
        ADD_FAILURE() << p << " is missing";
        continue;
      }
      expectSameNumbers(*it, now[it.key()], p, compared);
    }
    return;
  }
  if (golden.is_number()) {
    ASSERT_TRUE(now.is_number()) << path << " = " << now;
    const double g = golden.get<double>(), n = now.get<double>();
    EXPECT_NEAR(n, g, 1e-9 * std::max(1.0, std::abs(g))) << path;
    compared.push_back(path);
  } else if (golden.is_null() || golden.is_boolean()) {
    EXPECT_EQ(now, golden) << path;
    compared.push_back(path);
  }
}

json readJson(const fs::path& p) {
  std::ifstream f(p);
  return json::parse(f);
}

void regenerateIfAsked(const std::string& scenario, const json& now) {
  if (!std::getenv("ADES_REGENERATE_GOLDEN")) return;
  std::ofstream(goldenPath(scenario)) << now.dump(2) << "\n";
}

class GoldenRun : public testing::TestWithParam<std::string> {};

// Every method: each metric the old harness wrote is unchanged.
TEST_P(GoldenRun, AllMethodsKeepEveryMetric) {
  const json now = runMetrics(GetParam(), allMethods());
  regenerateIfAsked(GetParam(), now);
  const json golden = readJson(goldenPath(GetParam()));
  std::vector<std::string> compared;
  expectSameNumbers(golden, now, "", compared);
  EXPECT_GT(compared.size(), 250u);  // the whole schema (254 numbers), not a corner of it
  EXPECT_EQ(now["frames"], kFrames);
}

INSTANTIATE_TEST_SUITE_P(Library, GoldenRun, testing::Values("straight_day", "urban_grid_traffic"),
                         [](const testing::TestParamInfo<std::string>& i) { return i.param; });

// The default methods: their metrics equal the same methods' in the full run, and the
// metrics of methods that did not run are absent.
TEST(GoldenRun, DefaultMethodsKeepTheirMetricsAndOnlyThose) {
  const json now = runMetrics("straight_day", std::nullopt);
  const json golden = readJson(goldenPath("straight_day"));
  std::vector<std::string> compared;
  expectSameNumbers(now, golden, "", compared);  // everything the default run wrote, as before
  EXPECT_GT(compared.size(), 100u);
  for (const char* k : {"mht", "classical", "mht_robust_hmm"})
    EXPECT_TRUE(now["lanes"]["methods"].contains(k)) << k;
  for (const char* k : {"houghp", "udacity", "mht_hmm", "mht_adaptive", "mht_robust"})
    EXPECT_FALSE(now["lanes"]["methods"].contains(k)) << k;
  EXPECT_FALSE(now.contains("signs_peer"));
  EXPECT_TRUE(now.contains("signs"));
  EXPECT_TRUE(now["lanes"].contains("tracked"));
  EXPECT_FALSE(now["timing_ms"].contains("lanes_houghp"));
  EXPECT_TRUE(now["timing_ms"].contains("lanes_mht_robust_hmm"));
}

// Rendering ahead on a second thread gives the same frames, so the same metrics.
TEST(GoldenRun, RenderAheadChangesNothing) {
  const MethodSelection some = parseMethods({"mht_robust_hmm", "ga"});
  const json ahead = runMetrics("urban_grid_traffic", some, true);
  const json inline_ = runMetrics("urban_grid_traffic", some, false);
  std::vector<std::string> compared;
  expectSameNumbers(inline_, ahead, "", compared);
  EXPECT_GT(compared.size(), 50u);
}

}  // namespace
}  // namespace ades::harness
