// `ades bench chapter5`: Tables 5.1-5.5.
#include <iostream>
#include <memory>

#include <opencv2/core.hpp>

#include "ades/harness/sign_tables.hpp"
#include "ades/harness/sign_training.hpp"
#include "commands.hpp"

namespace ades::cli {

void addBenchChapter5Command(CLI::App& bench, int& exit_code) {
  auto opt = std::make_shared<harness::Chapter5TableOptions>();
  auto epochs = std::make_shared<int>(0);
  auto quiet = std::make_shared<bool>(false);
  auto frames = std::make_shared<long>(-1);
  CLI::App* cmd = bench.add_subcommand(
      "chapter5", "Tables 5.1-5.5: the sign classifiers' training, test and system errors.");
  cmd->footer(
      "On one dataset of `ades train` (--dataset, or rendered with its defaults into "
      "OUT/dataset): the networks' training error for the thesis' parameter columns plus "
      "backprop, Levenberg-Marquardt and the polar features; held-out error and ms per sign of "
      "NN / SVM with grid / SURF features, linear and RBF SVMs and HOG + linear SVM; the system "
      "error of detection and classification together. Writes table_5_{1..5}.{md,csv} and "
      "tables_5.json. " +
      docsPointer("ades-bench-chapter5"));
  cmd->add_option("--dataset", opt->train.dataset_dir,
                  "Dataset folder of `ades train` (read when it holds samples.csv, else rendered "
                  "into it)");
  cmd->add_option("--frames", *frames, "At most N frames per rendered scene")
      ->check(CLI::NonNegativeNumber);
  CLI::Option* epochs_opt =
      cmd->add_option("--epochs", *epochs,
                      "Epochs of every network (default 3000, as in the thesis)")
          ->check(CLI::PositiveNumber);
  cmd->add_option("--out", opt->out_dir, "Output folder (default out/tables)");
  cmd->add_flag("-q,--quiet", *quiet, "No progress output on stderr");
  cmd->callback([opt, epochs, epochs_opt, frames, quiet, &exit_code] {
    cv::setNumThreads(1);               // ms per sign on one core, as the thesis' tables time it
    opt->train.out_dir = opt->out_dir;  // a rendered dataset goes to OUT/dataset
    opt->train.data.base_scenario = scenarioDir() + "/straight_day.yaml";
    opt->train.data.max_frames_per_scene = *frames;
    if (*epochs_opt) opt->train.epochs = *epochs;
    opt->train.progress = !*quiet;
    harness::runChapter5Tables(*opt, std::cout);
    exit_code = kExitOk;
  });
}

}  // namespace ades::cli
