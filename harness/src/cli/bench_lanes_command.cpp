// `ades bench lanes`: every lane method over the scenario library, or the default lane methods
// over a split or a folder of scenarios with intervals.
#include <filesystem>
#include <iostream>
#include <memory>

#include <opencv2/core.hpp>

#include "ades/harness/lane_bench.hpp"
#include "commands.hpp"
#include "split_bench_cli.hpp"

namespace ades::cli {
namespace {

// The split form: --split, or a folder among --scenarios.
bool splitForm(const std::vector<std::string>& split, const std::vector<std::string>& paths) {
  if (!split.empty()) return true;
  for (const auto& p : paths)
    if (std::filesystem::is_directory(p)) return true;
  return false;
}

}  // namespace

void addBenchLanesCommand(CLI::App& bench, int& exit_code) {
  auto opt = std::make_shared<harness::LaneBenchOptions>();
  auto methods = std::make_shared<std::vector<std::string>>();
  auto split = std::make_shared<std::vector<std::string>>();
  auto quiet = std::make_shared<bool>(false);
  CLI::App* cmd = bench.add_subcommand(
      "lanes", "Lane methods on the same frames of each scenario, scored three ways, with ms.");
  cmd->footer(
      "Scenario files (default: the library): every lane method (default), scored by the thesis' "
      "(r, theta) matching, TuSimple (lane.py rules) and CULane F1, ms per frame being detector + "
      "tracker; one table over the scenarios, written to lane_bench.{md,csv,json}.\n\n"
      "Split form (--split NAME DIST, or a folder among --scenarios): the registry's default lane "
      "methods (unless --methods), thesis recall / precision / F1, TuSimple accuracy / FP / FN "
      "and CULane precision / recall / F1 per scenario and pooled. " +
      splitBenchFooter("", "ades-bench-lanes"));
  CLI::Option* scen =
      cmd->add_option("--scenarios", opt->scenarios,
                      "Scenario files (default: the library); folders of *.yaml: the split form")
          ->check(CLI::ExistingPath)
          ->type_name("PATH...");
  addSplitOption(*cmd, *split, scen);
  cmd->add_option("--frames", opt->max_frames, "At most N frames per scenario")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--out", opt->out_dir, "Output folder (default out/lanes)");
  addMethodsOption(*cmd, *methods,
                   "Lane methods (default: every lane method; the split form: the default ones)");
  cmd->add_flag("-q,--quiet", *quiet, "No progress output on stderr");
  cmd->callback([opt, methods, split, quiet, &exit_code] {
    if (splitForm(*split, opt->scenarios)) {
      SplitBenchArgs a;
      a.split = *split;
      a.scenarios = opt->scenarios;
      a.methods = *methods;
      a.max_frames = opt->max_frames;
      a.out_dir = opt->out_dir;
      a.quiet = *quiet;
      harness::runSplitBench(toOptions(a, harness::BenchKind::kLanes), std::cout);
      exit_code = kExitOk;
      return;
    }
    cv::setNumThreads(1);
    if (opt->scenarios.empty()) opt->scenarios = harness::libraryScenarios(scenarioDir());
    if (!methods->empty()) opt->methods = harness::parseMethods(*methods).lanes;
    opt->progress = !*quiet;
    harness::runLaneBench(*opt, std::cout);
    exit_code = kExitOk;
  });
}

}  // namespace ades::cli
