// `ades train`: render a data set through the real detection path and train classifiers.
#include <iostream>
#include <memory>

#include <opencv2/core.hpp>

#include "ades/harness/sign_training.hpp"
#include "ades/sim/environment.hpp"
#include "commands.hpp"

namespace ades::cli {
namespace {

struct TrainArgs {
  harness::TrainOptions opt;
  int epochs = 0;
  CLI::Option* epochs_opt = nullptr;
  bool quiet = false;
};

void addDatasetOptions(CLI::App& cmd, TrainArgs& a) {
  harness::SignDatasetOptions& d = a.opt.data;
  cmd.add_option("--scenario", d.base_scenario,
                 "Base scenario: road, camera, sensor (default straight_day)")
      ->check(CLI::ExistingFile);
  cmd.add_option("--scenes", d.scenes, "Training scenes (default 20)")
      ->check(CLI::NonNegativeNumber);
  cmd.add_option("--test-scenes", d.test_scenes, "Held-out scenes (default 5)")
      ->check(CLI::NonNegativeNumber);
  cmd.add_option("--seed", d.seed, "Seed of every scene and sign draw (default 1)");
  cmd.add_option("--frame-step", d.frame_step,
                 "Keep the crops of every Nth frame (default 2); the detector sees all")
      ->check(CLI::PositiveNumber);
  cmd.add_option("--spacing", d.sign_spacing_m, "m between signs along the route (default 15)")
      ->check(CLI::PositiveNumber);
  cmd.add_option("--lighting", d.lighting,
                 "Lighting presets cycled over the scenes (default day sunny overcast)")
      ->check(CLI::IsMember(sim::lightingPresetNames()));
  cmd.add_option("--frames", d.max_frames_per_scene,
                 "At most N frames per scene (default: the scenario's duration)")
      ->check(CLI::NonNegativeNumber);
}

}  // namespace

void addTrainCommand(CLI::App& app, int& exit_code) {
  auto a = std::make_shared<TrainArgs>();
  a->opt.data.base_scenario = scenarioDir() + "/straight_day.yaml";
  CLI::App* cmd = app.add_subcommand(
      "train", "Train sign classifiers on the crops the real detection path cuts from renders.");
  cmd->footer(
      "Thesis Chapter 5. Renders training and held-out scenes from the base scenario (signs "
      "replaced by red-rimmed targets of every class equally often; lighting cycled; traffic 0, "
      "8, 16 vehicles/km), keeps every detection matched to a target, trains each --models spec "
      "(FEATURE+CLASSIFIER[:key=value,...]; features grid, polar, surf, hog; classifiers "
      "delta_rule, backprop, lm, svm_linear, svm_poly, svm_rbf) and scores it on the held-out "
      "scenes. Writes OUT/dataset/, OUT/<spec>.model, OUT/confusion_<spec>_<shape>.{csv,png} and "
      "OUT/report.json. Exit codes: 0 ok, 1 failed, 2 bad input. " +
      docsPointer("ades-train"));
  cmd->add_option("--out", a->opt.out_dir, "Output folder (default out/train)");
  cmd->add_option("--dataset", a->opt.dataset_dir,
                  "Dataset folder: read when it holds samples.csv, else rendered into it "
                  "(default: OUT/dataset, always rendered)");
  addDatasetOptions(*cmd, *a);
  cmd->add_option("--models", a->opt.models,
                  "Model specs to train, FEATURE+CLASSIFIER[:key=value,...] (default "
                  "grid+backprop, the model committed as models/default.model)");
  a->epochs_opt = cmd->add_option("--epochs", a->epochs,
                                  "Epochs of every network (default: the spec's, 3000 as in the "
                                  "thesis)")
                      ->check(CLI::PositiveNumber);
  cmd->add_flag("-q,--quiet", a->quiet, "No progress output on stderr");
  cmd->callback([a, &exit_code] {
    cv::setNumThreads(1);  // ms per sign on one core
    if (*a->epochs_opt) a->opt.epochs = a->epochs;
    a->opt.progress = !a->quiet;
    harness::runTrain(a->opt, std::cout);
    exit_code = kExitOk;
  });
}

}  // namespace ades::cli
