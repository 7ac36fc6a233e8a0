// `ades bench classify`: classification of the GA's signs over a split or a folder of scenarios.
#include <iostream>
#include <memory>

#include "ades/harness/input_error.hpp"
#include "ades/harness/sign_training.hpp"
#include "commands.hpp"
#include "split_bench_cli.hpp"

namespace ades::cli {

void addBenchClassifyCommand(CLI::App& bench, int& exit_code) {
  auto a = std::make_shared<SplitBenchArgs>();
  a->out_dir = "out/classify";
  CLI::App* cmd = bench.add_subcommand("classify",
                                       "Sign classification over a split or a folder of scenarios: "
                                       "error on detected signs, 95% CI.");
  cmd->footer(splitBenchFooter(
      "The classification error on properly detected signs (a GA detection matched to a target; "
      "\"unknown\" is wrong), overall and per shape, and the system error (Table 5.5: a counted "
      "target view is right only when detected and classified right), per scenario and pooled.",
      "ades-bench-classify"));
  addSplitBenchOptions(*cmd, *a, "Sign detectors; must name ga, whose signs are classified");
  cmd->add_option("--model", a->model_path,
                  "Sign classification model (`ades train`; default: models/default.model, as "
                  "`ades run` uses)")
      ->check(CLI::ExistingFile);
  cmd->callback([a, &exit_code] {
    harness::SplitBenchOptions o = toOptions(*a, harness::BenchKind::kClassify);
    o.model_path = a->model_path.empty() ? defaultModelPath() : a->model_path;
    if (o.model_path.empty())
      throw harness::InputError("bench classify: models/default.model is absent; give --model");
    o.model = std::make_shared<const pipeline::SignClassificationModel>(
        harness::loadSignModel(o.model_path));
    harness::runSplitBench(o, std::cout);
    exit_code = kExitOk;
  });
}

}  // namespace ades::cli
