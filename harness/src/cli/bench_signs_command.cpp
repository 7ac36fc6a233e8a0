// `ades bench signs`: the sign detectors over a split or a folder of scenarios, with intervals.
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "split_bench_cli.hpp"

namespace ades::cli {

void addBenchSignsCommand(CLI::App& bench, int& exit_code) {
  auto a = std::make_shared<SplitBenchArgs>();
  a->out_dir = "out/signs";
  CLI::App* cmd = bench.add_subcommand(
      "signs",
      "Sign detectors over a split or a folder of scenarios: TPR and FP per frame, 95% CI.");
  cmd->footer(splitBenchFooter(
      "Per sign detector: the true-positive rate and false positives per frame, both shapes "
      "together and per shape (circle, triangle), per scenario and pooled.",
      "ades-bench-signs"));
  addSplitBenchOptions(*cmd, *a, "Sign detectors (default: the registry's default, ga)");
  cmd->callback([a, &exit_code] {
    harness::runSplitBench(toOptions(*a, harness::BenchKind::kSigns), std::cout);
    exit_code = kExitOk;
  });
}

}  // namespace ades::cli
