// `ades bench lighting`: the sign detectors under every lighting preset (Figure 4.5).
#include <iostream>
#include <memory>

#include <opencv2/core.hpp>

#include "ades/harness/sign_tables.hpp"
#include "ades/sim/environment.hpp"
#include "commands.hpp"

namespace ades::cli {

void addBenchLightingCommand(CLI::App& bench, int& exit_code) {
  auto opt = std::make_shared<harness::LightingSweepOptions>();
  opt->scenario = scenarioDir() + "/straight_day.yaml";
  auto methods = std::make_shared<std::vector<std::string>>();
  auto quiet = std::make_shared<bool>(false);
  CLI::App* cmd = bench.add_subcommand(
      "lighting", "The sign detectors with dynamic and fixed alpha, beta under every preset.");
  cmd->footer(
      "Figure 4.5's question in numbers: the GA with dynamic (Eq. 4.3), fixed and bad-light "
      "alpha, beta, the peer with dynamic and fixed. Prints TPR per shape and false positives "
      "per frame; writes lighting_sweep.{csv,json,png}. " +
      docsPointer("ades-bench-lighting"));
  cmd->add_option("--scenario", opt->scenario, "Scenario file (default straight_day)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--presets", opt->presets, "Presets to run (default: all)")
      ->check(CLI::IsMember(sim::lightingPresetNames()));
  cmd->add_option("--frames", opt->max_frames, "At most N frames per preset")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--out", opt->out_dir, "Output folder (default out/lighting)");
  addMethodsOption(*cmd, *methods, "Sign detectors (default ga,peer)");
  cmd->add_flag("-q,--quiet", *quiet, "No progress output on stderr");
  cmd->callback([opt, methods, quiet, &exit_code] {
    cv::setNumThreads(1);
    if (!methods->empty()) opt->detectors = harness::parseMethods(*methods).signs;
    opt->progress = !*quiet;
    harness::runLightingSweep(*opt, std::cout);
    exit_code = kExitOk;
  });
}

}  // namespace ades::cli
