// The ades command line. Errors are caught here and turned into messages and exit codes:
// 0 success, 1 a run failed (SUMO, rendering, output), 2 bad input (scenario file, usage),
// 3 the run finished but one of the scenario's `expect` thresholds was not met.
#include <exception>
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "ades/harness/detect.hpp"
#include "ades/harness/input_error.hpp"
#include "ades/harness/lane_bench.hpp"
#include "ades/harness/run_loop.hpp"
#include "ades/harness/scenario_world.hpp"
#include "ades/harness/sign_tables.hpp"
#include "ades/harness/sign_training.hpp"
#include "ades/renderer/renderer.hpp"
#include "ades/renderer/sign_textures.hpp"
#include "ades/sim/environment.hpp"
#include "ades/sim/network_builder.hpp"
#include "ades/sim/scenario.hpp"
#include "ades/sim/sign_catalog.hpp"
#include "ades/sim/sumo_session.hpp"

namespace {

constexpr int kExitRunFailed = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitExpectationFailed = 3;

int runCommand(const std::string& scenario_path, ades::harness::RunOptions opt, bool quiet) {
  const ades::sim::Scenario sc = ades::sim::loadScenario(scenario_path);  // validates first
  ades::harness::validateExpectations(sc, ades::harness::resolveMethods(sc, opt.methods));
  opt.progress = !quiet;
  const ades::harness::RunResult r = ades::harness::runScenario(sc, opt);
  ades::harness::printSummary(r, std::cout);
  const auto checks = ades::harness::checkExpectations(sc, r);
  ades::harness::printExpectations(checks, std::cout);
  for (const auto& c : checks)
    if (!c.passed) return kExitExpectationFailed;
  return 0;
}

int renderCommand(const std::string& scenario_path, const std::string& out, long every, long frames,
                  bool quiet) {
  const ades::sim::Scenario sc = ades::sim::loadScenario(scenario_path);
  ades::harness::RunOptions opt;
  opt.write_outputs = false;
  opt.methods = ades::harness::MethodSelection{};  // pictures only: nothing to detect
  opt.png_dir = out;
  opt.png_every = every;
  opt.max_frames = frames;
  opt.progress = !quiet;
  const ades::harness::RunResult r = ades::harness::runScenario(sc, opt);
  std::cout << "wrote frame_*.png, ids_*.png and gt_*.png for every " << every << " of " << r.frames
            << " frames to " << out << "\n";
  return 0;
}

int signsCommand(const std::string& sheet, int cell) {
  namespace fs = std::filesystem;
  const cv::Mat img = ades::renderer::catalogContactSheet(cell);
  const fs::path path(sheet);
  if (path.has_parent_path()) fs::create_directories(path.parent_path());
  const fs::path tmp = path.parent_path() / (path.stem().string() + ".partial.png");
  if (!cv::imwrite(tmp.string(), img)) throw std::runtime_error("cannot write " + tmp.string());
  fs::rename(tmp, path);
  std::cout << "wrote the catalog (" << ades::sim::signCatalog().size() << " classes) to " << sheet
            << "\n";
  return 0;
}

// One frame of a scenario under every lighting preset, labelled, in a grid of two columns.
int stripCommand(const std::string& scenario_path, const std::string& out, long frame) {
  namespace fs = std::filesystem;
  const ades::sim::Scenario sc = ades::sim::loadScenario(scenario_path);
  ades::harness::ScenarioWorld world(sc);
  if (!world.advanceTo(frame))
    throw std::runtime_error("the ego left the network before frame " + std::to_string(frame));
  std::vector<cv::Mat> tiles;
  cv::Mat f;
  for (const auto& name : ades::sim::lightingPresetNames()) {
    const ades::sim::Lighting l = ades::sim::lightingPreset(name);
    world.renderColour(f, &l);
    cv::Mat tile = f.clone();
    cv::putText(tile, name, {8, 22}, cv::FONT_HERSHEY_SIMPLEX, 0.6, {0, 0, 0}, 3, cv::LINE_AA);
    cv::putText(tile, name, {8, 22}, cv::FONT_HERSHEY_SIMPLEX, 0.6, {255, 255, 255}, 1,
                cv::LINE_AA);
    tiles.push_back(tile);
  }
  if (tiles.size() % 2) tiles.push_back(cv::Mat(f.size(), f.type(), cv::Scalar(128, 128, 128)));
  std::vector<cv::Mat> rows;
  for (size_t i = 0; i < tiles.size(); i += 2) {
    cv::Mat row;
    cv::hconcat(tiles[i], tiles[i + 1], row);
    rows.push_back(row);
  }
  cv::Mat grid;
  cv::vconcat(rows, grid);
  const fs::path path(out);
  if (path.has_parent_path()) fs::create_directories(path.parent_path());
  const fs::path tmp = path.parent_path() / (path.stem().string() + ".partial.png");
  if (!cv::imwrite(tmp.string(), grid)) throw std::runtime_error("cannot write " + tmp.string());
  fs::rename(tmp, path);
  std::cout << "wrote " << ades::sim::lightingPresetNames().size() << " presets of frame " << frame
            << " to " << out << "\n";
  return 0;
}

int listSigns() {
  for (const auto& c : ades::sim::signCatalog())
    std::cout << c.id << "\t" << c.key << "\t" << (c.tr_code.empty() ? "-" : c.tr_code) << "\t"
              << ades::sim::toString(c.family) << "\t" << ades::sim::toString(c.shape) << "\t"
              << c.name << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "ades: scenario-based testing of a thesis lane and traffic-sign pipeline (Kurtul 2010) on "
      "SUMO traffic rendered offscreen with OSMesa, scored against geometric ground truth."};
  app.require_subcommand(1);

  std::string scenario;
  ades::harness::RunOptions opt;
  bool quiet = false;
  CLI::App* run = app.add_subcommand(
      "run",
      "Drive a scenario: per frame step SUMO, render a 512x288 camera frame, compute lane and "
      "sign ground truth, detect lanes (MHT, MHT + HMM tracking, classical Hough, and the "
      "HoughLinesP and Udacity-style peers) and signs (the thesis' GA and the HoughCircles / "
      "approxPolyDP peer), classify the GA's signs with a model (models/default.model unless "
      "--model or --no-classify), and score them all (lanes also by TuSimple and CULane rules). "
      "Prints a score table and writes metrics.json, frames.csv, ground_truth.jsonl, "
      "detections.jsonl, confusion_<shape>.{csv,png} with a model (and video.mp4 with --video) "
      "to the output folder. "
      "Exit codes: 0 ok, 1 run failed, 2 bad scenario or usage, 3 an `expect` threshold failed.");
  run->add_option("scenario", scenario, "Scenario YAML file (see README: Scenario format)")
      ->required()
      ->check(CLI::ExistingFile);
  run->add_option("--out", opt.out_dir, "Output folder (default: out/<scenario name>)");
  run->add_flag("--video", opt.write_video,
                "Also write video.mp4 (H.264) with ground truth (green) and detections drawn");
  run->add_option("--frames", opt.max_frames, "Score at most this many frames (default: all)")
      ->check(CLI::NonNegativeNumber);
  std::string sign_binarization = "thesis";
  run->add_option("--sign-binarization", sign_binarization,
                  "Red mask for both sign detectors: thesis (Eq. 4.1 with Eq. 4.3, default) or "
                  "bad-light (ours: plus gray-world cast correction, alpha <= 1.3, chroma >= 20)")
      ->check(CLI::IsMember({"thesis", "bad-light"}));
  std::vector<std::string> run_methods;
  run->add_option("--methods", run_methods,
                  "Methods to run, comma-separated: all, default, or names from `ades methods` "
                  "(default: the scenario's `methods`, else mht_robust_hmm,mht,classical,ga)")
      ->delimiter(',');
  std::string model_path;
  run->add_option("--model", model_path,
                  "Sign classification model (from `ades train`) for the GA's detections; "
                  "default: models/default.model of the source tree when present")
      ->check(CLI::ExistingFile);
  bool no_classify = false;
  run->add_flag("--no-classify", no_classify,
                "Skip sign classification; metrics.json classification stays empty");
  run->add_flag("-q,--quiet", quiet, "No progress output on stderr");

  std::string render_scenario, render_out;
  long render_every = 10, render_frames = -1;
  CLI::App* render = app.add_subcommand(
      "render",
      "Drive a scenario and write PNGs for inspection: frame_N.png (the camera frame after the "
      "sensor effects), ids_N.png (the ID buffer in false colours: signs and vehicles hashed, "
      "scenery grey, road black) and gt_N.png (ground truth drawn over the frame: lanes green, "
      "counted signs yellow, don't-care signs orange).");
  render->add_option("scenario", render_scenario, "Scenario YAML file")
      ->required()
      ->check(CLI::ExistingFile);
  render->add_option("--out", render_out, "Folder for the PNGs")->required();
  render->add_option("--every", render_every, "Write every Nth frame (default 10)")
      ->check(CLI::PositiveNumber);
  render->add_option("--frames", render_frames, "Drive at most this many frames")
      ->check(CLI::NonNegativeNumber);
  render->add_flag("-q,--quiet", quiet, "No progress output on stderr");

  std::string sheet;
  int cell = 160;
  bool list = false;
  CLI::App* signs = app.add_subcommand(
      "signs",
      "The Turkish sign catalog: --list prints id, key, code, family, shape and name; "
      "--sheet writes a contact-sheet PNG of every face.");
  signs->add_option("--sheet", sheet, "PNG file for the contact sheet");
  signs->add_option("--cell", cell, "Cell size in px (default 160)")->check(CLI::Range(48, 512));
  signs->add_flag("--list", list, "Print the catalog as tab-separated text");

  std::string strip_scenario, strip_out;
  long strip_frame = 60;
  CLI::App* strip = app.add_subcommand(
      "strip",
      "Render one frame of a scenario under every lighting preset and write them as one "
      "labelled PNG grid (clean frames, no sensor effects).");
  strip->add_option("scenario", strip_scenario, "Scenario YAML file")
      ->required()
      ->check(CLI::ExistingFile);
  strip->add_option("--out", strip_out, "PNG file to write")->required();
  strip->add_option("--frame", strip_frame, "Frame of the drive to show (default 60)")
      ->check(CLI::NonNegativeNumber);

  ades::harness::DetectOptions detect_opt;
  bool detect_quiet = false;
  CLI::App* detect = app.add_subcommand(
      "detect",
      "Run a sign detector and the lane detector on real footage at any resolution. INPUT is a "
      "video (anything "
      "OpenCV reads: .mp4, .avi, .mkv, .mov, ...; a sequence, tracks carry over), one image, or "
      "a folder of images (.png .jpg .jpeg .ppm .bmp .tif .tiff .webp, sorted by name; each "
      "image on its own, the detector is reset before each). Writes OUT/signs.json (one entry "
      "per image or frame: file, [frame,] width, height, signs: bbox [x,y,w,h] in input pixels, "
      "shape circle|triangle, class null, score = radial symmetry score / maximum (36 circle, "
      "27 triangle) in 0..1 or null (peer), track_id (videos)) and OUT/summary.json (counts, "
      "skipped files with reasons, timing, evaluation). With --gt (GTSDB gt.txt: "
      "file;left;top;right;bottom;classId, right/bottom inclusive) scores red-rimmed signs: "
      "circles = classes 0-5,7-10,15,16, "
      "triangles = 11,18-31, others don't care; images not listed have no signs. Unreadable "
      "images in a folder are skipped with a warning. Exit codes: 0 ok, 1 failed (e.g. an "
      "output cannot be written), 2 bad input (missing or unreadable input, nothing readable, "
      "malformed gt line, bad option). Lanes: each image or frame is resized to 512x288 (inputs "
      "of another aspect ratio than 16:9 are stretched, not cropped; summary.json counts them), "
      "the robust MHT runs on it (videos: through the HMM tracker, its reported tracks), and "
      "OUT/lanes.tusimple.jsonl gets one TuSimple line per image or frame in input pixels "
      "(h_samples every round(10*H/720) px from the bottom up to the top of the lane ROI, the "
      "bottom round(116*H/288) rows; raw_file = the image's name or VIDEO#FRAME; run_time = lane "
      "ms). With --lane-gt (TuSimple label lines, matched by raw_file's file name) scores them: "
      "TuSimple accuracy/fp/fn and CULane precision/recall/F1 over the labelled frames, in "
      "summary.json lanes.evaluation; labelled frames not read count as frames without lanes. "
      "--annotate draws the lanes (light blue; labels as white dots).");
  detect->add_option("input", detect_opt.input, "Video file, image file or folder of images")
      ->required();
  detect->add_option("--out", detect_opt.out_dir, "Output folder")->required();
  std::vector<std::string> detect_methods;
  detect
      ->add_option("--methods", detect_methods,
                   "One lane method and one sign detector, comma-separated (`ades methods`); "
                   "default mht_robust_hmm,ga; a list without a lane method keeps "
                   "mht_robust_hmm, one without a sign detector keeps ga")
      ->delimiter(',');
  detect->add_option("--seed", detect_opt.seed, "GA seed (default 0)");
  detect->add_option("--frames", detect_opt.max_frames, "Read at most N frames (or images)")
      ->check(CLI::NonNegativeNumber);
  detect->add_option("--gt", detect_opt.gt_file, "GTSDB gt.txt to evaluate against")
      ->check(CLI::ExistingFile);
  detect
      ->add_option("--lane-gt", detect_opt.lane_gt_file,
                   "TuSimple lane labels (JSON lines) to score the lanes against")
      ->check(CLI::ExistingFile);
  detect->add_option("--min-iou", detect_opt.min_iou, "Evaluation IoU threshold (default 0.5)")
      ->check(CLI::Range(0.01, 1.0));
  detect
      ->add_option("--model", detect_opt.model_path,
                   "Sign classification model (from `ades train`): fills each sign's class; "
                   "with --gt, scores the GTSDB classes that exist in the Turkish catalog")
      ->check(CLI::ExistingFile);
  detect->add_flag("--annotate", detect_opt.annotate,
                   "Also write OUT/annotated/: STEM.png per image, or STEM.mp4 for a video");
  detect->add_flag("-q,--quiet", detect_quiet, "No progress output on stderr");

  ades::harness::TrainOptions train_opt;
  train_opt.data.base_scenario = std::string(ADES_SCENARIO_DIR) + "/straight_day.yaml";
  int train_epochs = 0;
  bool train_quiet = false;
  CLI::App* train = app.add_subcommand(
      "train",
      "Thesis Chapter 5: train sign classifiers on 'imperfect instances' - the 64x64 interiors "
      "that the real detection path (GA, radial symmetry, extraction) cuts from rendered "
      "frames. Renders training and held-out scenes from the base scenario (its signs replaced "
      "by red-rimmed targets of every class equally often, with random size, fade, tilt, yaw "
      "and side; lighting cycled; traffic 0, 8, 16 vehicles/km), keeps every detection matched "
      "to a target, trains each --models spec (FEATURE+CLASSIFIER[:key=value,...]; features "
      "grid, polar, surf, hog; classifiers delta_rule, backprop, lm, svm_linear, svm_poly, "
      "svm_rbf; settings alpha, lr, epochs, hidden or c, degree, gamma; any: threshold, grid_crop) "
      "on the training scenes "
      "and scores it on the held-out ones. Writes OUT/dataset/ (samples.csv, crops.png, "
      "views.json; or to --dataset), OUT/<spec>.model, OUT/confusion_<spec>_<shape>.{csv,png} "
      "and OUT/report.json, and prints a summary. Exit codes: 0 ok, 1 failed, 2 bad input "
      "(dataset files, model spec, usage).");
  train->add_option("--out", train_opt.out_dir, "Output folder (default out/train)");
  train->add_option("--dataset", train_opt.dataset_dir,
                    "Dataset folder: read when it holds samples.csv, else rendered into it "
                    "(default: OUT/dataset, always rendered)");
  train
      ->add_option("--scenario", train_opt.data.base_scenario,
                   "Base scenario: road, camera, sensor (default straight_day)")
      ->check(CLI::ExistingFile);
  train->add_option("--scenes", train_opt.data.scenes, "Training scenes (default 20)")
      ->check(CLI::NonNegativeNumber);
  train->add_option("--test-scenes", train_opt.data.test_scenes, "Held-out scenes (default 5)")
      ->check(CLI::NonNegativeNumber);
  train->add_option("--seed", train_opt.data.seed, "Seed of every scene and sign draw (default 1)");
  train
      ->add_option("--frame-step", train_opt.data.frame_step,
                   "Keep the crops of every Nth frame (default 2); the detector sees all")
      ->check(CLI::PositiveNumber);
  train
      ->add_option("--spacing", train_opt.data.sign_spacing_m,
                   "m between signs along the route (default 15)")
      ->check(CLI::PositiveNumber);
  train
      ->add_option("--lighting", train_opt.data.lighting,
                   "Lighting presets cycled over the scenes (default day sunny overcast)")
      ->check(CLI::IsMember(ades::sim::lightingPresetNames()));
  train
      ->add_option("--frames", train_opt.data.max_frames_per_scene,
                   "At most N frames per scene (default: the scenario's duration)")
      ->check(CLI::NonNegativeNumber);
  train->add_option("--models", train_opt.models,
                    "Model specs to train, FEATURE+CLASSIFIER[:key=value,...] (default "
                    "grid+backprop, the model committed as models/default.model)");
  CLI::Option* train_epochs_opt =
      train
          ->add_option("--epochs", train_epochs,
                       "Epochs of every network (default: the spec's, 3000 as in the thesis)")
          ->check(CLI::PositiveNumber);
  train->add_flag("-q,--quiet", train_quiet, "No progress output on stderr");

  CLI::App* bench = app.add_subcommand(
      "bench",
      "Studies that regenerate the thesis' tables and sweeps on rendered scenarios, every "
      "detector variant on the same frames, scored like `ades run`.");
  bench->require_subcommand(1);
  ades::harness::Chapter4TableOptions tables_opt;
  int chapter = 4;
  bool bench_quiet = false;
  CLI::App* tables = bench->add_subcommand(
      "tables",
      "Chapter 4: Tables 4.1 and 4.2 - the GA's parameter columns (fitness threshold, "
      "population, epochs as in the thesis) and the HoughCircles / approxPolyDP peer, on a "
      "fixed scenario set (default straight_day, shadows_noon, red_clutter). Prints the tables "
      "in the thesis' layout with our measured rows (ms per frame on one core, true "
      "positives, misses, false positives per 100 frames, precision) beside the thesis' "
      "figures, and writes table_4_1.{md,csv}, table_4_2.{md,csv} and tables_4.json. "
      "Chapter 5 (--chapter 5): Tables 5.1-5.5 - on one dataset of `ades train` (--dataset, or "
      "rendered with its defaults into OUT/dataset) the networks' training error for the "
      "thesis' parameter columns (feature, sigmoid alpha) plus backprop, Levenberg-Marquardt "
      "and the polar features, the held-out error and ms per sign of NN / SVM (poly 3) with "
      "grid / SURF features plus linear and RBF SVMs and HOG + linear SVM, and the system "
      "error of detection and classification together; writes table_5_{1..5}.{md,csv} and "
      "tables_5.json.");
  tables->add_option("--chapter", chapter, "Thesis chapter: 4 (default) or 5")
      ->check(CLI::IsMember({4, 5}));
  tables
      ->add_option("--scenarios", tables_opt.scenarios,
                   "Chapter 4: scenario files (default: the set above)")
      ->check(CLI::ExistingFile);
  tables
      ->add_option("--frames", tables_opt.max_frames,
                   "At most N frames per scenario (chapter 5: per rendered scene)")
      ->check(CLI::NonNegativeNumber);
  tables->add_option("--out", tables_opt.out_dir, "Output folder (default out/tables)");
  ades::harness::Chapter5TableOptions tables5_opt;
  tables->add_option("--dataset", tables5_opt.train.dataset_dir,
                     "Chapter 5: dataset folder of `ades train` (read when it holds "
                     "samples.csv, else rendered into it)");
  int tables5_epochs = 0;
  CLI::Option* tables5_epochs_opt =
      tables
          ->add_option("--epochs", tables5_epochs,
                       "Chapter 5: epochs of every network (default 3000, as in the thesis)")
          ->check(CLI::PositiveNumber);
  tables->add_flag("-q,--quiet", bench_quiet, "No progress output on stderr");
  ades::harness::LightingSweepOptions sweep_opt;
  sweep_opt.scenario = std::string(ADES_SCENARIO_DIR) + "/straight_day.yaml";
  CLI::App* lighting = bench->add_subcommand(
      "lighting",
      "Figure 4.5's question in numbers: the scenario under every lighting preset, the GA with "
      "dynamic (Eq. 4.3), fixed and bad-light (ours: cast correction, alpha cap, chroma floor) "
      "alpha, beta, and the peer with dynamic and fixed. Prints TPR per shape and false "
      "positives per frame, and writes lighting_sweep.{csv,json} and a chart, "
      "lighting_sweep.png.");
  lighting->add_option("--scenario", sweep_opt.scenario, "Scenario file (default straight_day)")
      ->check(CLI::ExistingFile);
  lighting->add_option("--presets", sweep_opt.presets, "Presets to run (default: all)")
      ->check(CLI::IsMember(ades::sim::lightingPresetNames()));
  lighting->add_option("--frames", sweep_opt.max_frames, "At most N frames per preset")
      ->check(CLI::NonNegativeNumber);
  lighting->add_option("--out", sweep_opt.out_dir, "Output folder (default out/lighting)");
  lighting->add_flag("-q,--quiet", bench_quiet, "No progress output on stderr");

  ades::harness::LaneBenchOptions lanes_opt;
  CLI::App* lanes = bench->add_subcommand(
      "lanes",
      "Every lane method (MHT, MHT + HMM, classical Hough, HoughLinesP, Udacity-style) on the "
      "same frames of each scenario, scored by the thesis' (r, theta) matching, TuSimple "
      "(lane.py rules) and CULane F1, with ms per frame; one table over the scenario library. "
      "Writes lane_bench.{md,csv,json}.");
  lanes->add_option("--scenarios", lanes_opt.scenarios, "Scenario files (default: the library)")
      ->check(CLI::ExistingFile);
  lanes->add_option("--frames", lanes_opt.max_frames, "At most N frames per scenario")
      ->check(CLI::NonNegativeNumber);
  lanes->add_option("--out", lanes_opt.out_dir, "Output folder (default out/lanes)");
  lanes->add_flag("-q,--quiet", bench_quiet, "No progress output on stderr");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitBadInput;
  }

  try {
    if (run->parsed()) {
      if (!run_methods.empty()) {
        try {
          opt.methods = ades::harness::parseMethods(run_methods);
        } catch (const std::invalid_argument& e) {
          std::cerr << "ades run: --methods: " << e.what() << "\n";
          return kExitBadInput;
        }
      }
      if (model_path.empty() && !no_classify) {
        const std::filesystem::path def = std::filesystem::path(ADES_MODEL_DIR) / "default.model";
        if (std::filesystem::exists(def)) model_path = def.string();
      }
      if (!model_path.empty() && !no_classify) {
        opt.sign_model = std::make_shared<const ades::pipeline::SignClassificationModel>(
            ades::harness::loadSignModel(model_path));
        opt.sign_model_path = model_path;
      }
      if (sign_binarization == "bad-light")
        opt.sign_params.binarization = opt.peer_params.binarization =
            ades::pipeline::badLightBinarization();
      return runCommand(scenario, opt, quiet);
    }
    if (render->parsed())
      return renderCommand(render_scenario, render_out, render_every, render_frames, quiet);
    if (strip->parsed()) return stripCommand(strip_scenario, strip_out, strip_frame);
    if (tables->parsed() && chapter == 5) {
      cv::setNumThreads(1);  // ms per sign on one core, as the thesis' tables time it
      if (!tables_opt.scenarios.empty()) {
        std::cerr << "ades bench tables: --scenarios is for chapter 4; chapter 5 renders from "
                     "straight_day (or reads --dataset)\n";
        return kExitBadInput;
      }
      tables5_opt.out_dir = tables_opt.out_dir;
      tables5_opt.train.out_dir = tables_opt.out_dir;  // a rendered dataset goes to OUT/dataset
      tables5_opt.train.data.base_scenario = std::string(ADES_SCENARIO_DIR) + "/straight_day.yaml";
      tables5_opt.train.data.max_frames_per_scene = tables_opt.max_frames;
      if (*tables5_epochs_opt) tables5_opt.train.epochs = tables5_epochs;
      tables5_opt.train.progress = !bench_quiet;
      ades::harness::runChapter5Tables(tables5_opt, std::cout);
      return 0;
    }
    if (train->parsed()) {
      cv::setNumThreads(1);  // ms per sign on one core
      if (*train_epochs_opt) train_opt.epochs = train_epochs;
      train_opt.progress = !train_quiet;
      ades::harness::runTrain(train_opt, std::cout);
      return 0;
    }
    if (tables->parsed()) {
      cv::setNumThreads(1);  // ms per frame on one core, as the speed targets are stated
      if (tables_opt.scenarios.empty())
        tables_opt.scenarios = ades::harness::defaultChapter4Scenarios(ADES_SCENARIO_DIR);
      tables_opt.progress = !bench_quiet;
      ades::harness::runChapter4Tables(tables_opt, std::cout);
      return 0;
    }
    if (lanes->parsed()) {
      cv::setNumThreads(1);
      if (lanes_opt.scenarios.empty())
        lanes_opt.scenarios = ades::harness::libraryScenarios(ADES_SCENARIO_DIR);
      lanes_opt.progress = !bench_quiet;
      ades::harness::runLaneBench(lanes_opt, std::cout);
      return 0;
    }
    if (lighting->parsed()) {
      cv::setNumThreads(1);
      sweep_opt.progress = !bench_quiet;
      ades::harness::runLightingSweep(sweep_opt, std::cout);
      return 0;
    }
    if (detect->parsed()) {
      if (!detect_methods.empty()) {
        try {
          detect_opt.methods = ades::harness::parseMethods(detect_methods);
        } catch (const std::invalid_argument& e) {
          throw ades::harness::InputError(std::string("--methods: ") + e.what());
        }
      }
      detect_opt.progress = !detect_quiet;
      return ades::harness::runDetect(detect_opt);
    }
    if (signs->parsed()) {
      if (sheet.empty() && !list) {
        std::cerr << "ades signs: give --sheet FILE.png or --list\n";
        return kExitBadInput;
      }
      if (list) listSigns();
      if (!sheet.empty()) signsCommand(sheet, cell);
      return 0;
    }
  } catch (const ades::sim::ScenarioError& e) {
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  } catch (const ades::sim::NetworkBuildError& e) {
    std::cerr << "ades: network: " << e.what() << "\n";
    return kExitRunFailed;
  } catch (const ades::sim::SumoError& e) {
    std::cerr << "ades: SUMO: " << e.what() << "\n";
    return kExitRunFailed;
  } catch (const ades::renderer::RenderError& e) {
    std::cerr << "ades: renderer: " << e.what() << "\n";
    return kExitRunFailed;
  } catch (const ades::harness::InputError& e) {
    std::cerr << "ades: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const ades::pipeline::ModelFormatError& e) {
    std::cerr << "ades: model: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "ades: " << e.what() << "\n";
    return kExitRunFailed;
  }
  return 0;
}
