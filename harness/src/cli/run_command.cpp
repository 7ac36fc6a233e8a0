// `ades run SCENARIO`: drive, detect, score, write the outputs.
#include <cstdint>
#include <iostream>
#include <memory>

#include "ades/harness/run_loop.hpp"
#include "ades/harness/sign_training.hpp"
#include "ades/pipeline/sign_binarization.hpp"
#include "commands.hpp"

namespace ades::cli {
namespace {

struct RunArgs {
  std::string scenario;
  harness::RunOptions opt;
  std::vector<std::string> methods;
  std::string binarization = "thesis";
  std::string model_path;
  bool no_classify = false;
  bool quiet = false;
};

int run(RunArgs& a) {
  const sim::Scenario sc = sim::loadScenario(a.scenario);  // validates first
  if (!a.methods.empty()) a.opt.methods = harness::parseMethods(a.methods);
  harness::validateExpectations(sc, harness::resolveMethods(sc, a.opt.methods));
  if (a.model_path.empty() && !a.no_classify) a.model_path = defaultModelPath();
  if (!a.model_path.empty() && !a.no_classify) {
    a.opt.sign_model = std::make_shared<const pipeline::SignClassificationModel>(
        harness::loadSignModel(a.model_path));
    a.opt.sign_model_path = a.model_path;
  }
  if (a.binarization == "bad-light")
    a.opt.sign_params.binarization = a.opt.peer_params.binarization =
        pipeline::badLightBinarization();
  a.opt.progress = !a.quiet;
  const harness::RunResult r = harness::runScenario(sc, a.opt);
  harness::printSummary(r, std::cout);
  const auto checks = harness::checkExpectations(sc, r);
  harness::printExpectations(checks, std::cout);
  for (const auto& c : checks)
    if (!c.passed) return kExitExpectationFailed;
  return kExitOk;
}

}  // namespace

void addRunCommand(CLI::App& app, int& exit_code) {
  auto a = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand(
      "run", "Drive a scenario, run the chosen methods on every frame, score them, write outputs.");
  cmd->footer(
      "Per frame: SUMO step, render (one frame ahead, on a second thread), lane and sign ground "
      "truth, the methods, scoring. Prints the score table; writes metrics.json, frames.csv, "
      "ground_truth.jsonl, detections.jsonl, tusimple_<method>.jsonl, confusion_<shape>.{csv,png} "
      "(with a model) and video.mp4 (--video) to the output folder. Exit codes: 0 ok, 1 run "
      "failed, 2 bad scenario or usage, 3 an `expect` threshold failed. " +
      docsPointer("ades-run"));
  cmd->add_option("scenario", a->scenario, "Scenario YAML file (docs/scenario_format.md)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", a->opt.out_dir, "Output folder (default: out/<scenario name>)");
  cmd->add_flag("--video", a->opt.write_video,
                "Also write video.mp4 with ground truth (green) and detections drawn");
  cmd->add_option("--frames", a->opt.max_frames, "Score at most this many frames (default: all)")
      ->check(CLI::NonNegativeNumber);
  addMethodsOption(*cmd, a->methods,
                   "Methods to run (default: the scenario's `methods`, else "
                   "mht_robust_hmm,mht,classical,ga)");
  cmd->add_option("--sign-binarization", a->binarization,
                  "Red mask of the sign detectors: thesis (Eq. 4.1 with Eq. 4.3, default) or "
                  "bad-light (ours: gray-world cast correction, alpha <= 1.3, chroma >= 20)")
      ->check(CLI::IsMember({"thesis", "bad-light"}));
  cmd->add_option("--model", a->model_path,
                  "Sign classification model (`ades train`) for the GA's signs (default: "
                  "models/default.model)")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--no-classify", a->no_classify, "Skip sign classification");
  cmd->add_flag(
      "--no-render-ahead", [a](std::int64_t) { a->opt.render_ahead = false; },
      "Render on the pipeline's thread instead of one frame ahead on a second one (the "
      "same frames and metrics; for timing comparisons)");
  cmd->add_flag("-q,--quiet", a->quiet, "No progress output on stderr");
  cmd->callback([a, &exit_code] { exit_code = run(*a); });
}

}  // namespace ades::cli
