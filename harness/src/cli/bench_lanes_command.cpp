// `ades bench lanes`: every lane method over the scenario library.
#include <iostream>
#include <memory>

#include <opencv2/core.hpp>

#include "ades/harness/lane_bench.hpp"
#include "commands.hpp"

namespace ades::cli {

void addBenchLanesCommand(CLI::App& bench, int& exit_code) {
  auto opt = std::make_shared<harness::LaneBenchOptions>();
  auto methods = std::make_shared<std::vector<std::string>>();
  auto quiet = std::make_shared<bool>(false);
  CLI::App* cmd = bench.add_subcommand(
      "lanes", "Lane methods on the same frames of each scenario, scored three ways, with ms.");
  cmd->footer(
      "Scores: the thesis' (r, theta) matching, TuSimple (lane.py rules) and CULane F1; ms per "
      "frame is detector + tracker. One table over the scenarios; writes "
      "lane_bench.{md,csv,json}. " +
      docsPointer("ades-bench-lanes"));
  cmd->add_option("--scenarios", opt->scenarios, "Scenario files (default: the library)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--frames", opt->max_frames, "At most N frames per scenario")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--out", opt->out_dir, "Output folder (default out/lanes)");
  addMethodsOption(*cmd, *methods, "Lane methods (default: every lane method)");
  cmd->add_flag("-q,--quiet", *quiet, "No progress output on stderr");
  cmd->callback([opt, methods, quiet, &exit_code] {
    cv::setNumThreads(1);
    if (opt->scenarios.empty()) opt->scenarios = harness::libraryScenarios(scenarioDir());
    if (!methods->empty()) opt->methods = harness::parseMethods(*methods).lanes;
    opt->progress = !*quiet;
    harness::runLaneBench(*opt, std::cout);
    exit_code = kExitOk;
  });
}

}  // namespace ades::cli
