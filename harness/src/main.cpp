// The ades command line. Errors are caught here and turned into messages and exit codes:
// 0 success, 1 a run failed (SUMO, rendering, output), 2 bad input (scenario file, usage),
// 3 the run finished but one of the scenario's `expect` thresholds was not met.
#include <exception>
#include <filesystem>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "ades/harness/run_loop.hpp"
#include "ades/harness/scenario_world.hpp"
#include "ades/renderer/renderer.hpp"
#include "ades/renderer/sign_textures.hpp"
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
  ades::harness::validateExpectations(sc);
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
  std::cout << "wrote " << ades::sim::lightingPresetNames().size() << " presets of frame " << frame << " to " << out << "\n";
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
      "Drive a scenario: per frame step SUMO, render a 512x288 camera frame, compute lane ground "
      "truth, detect lanes (MHT and classical Hough) and score them. Prints a score table and "
      "writes metrics.json and frames.csv (and video.mp4 with --video) to the output folder. "
      "Exit codes: 0 ok, 1 run failed, 2 bad scenario or usage, 3 an `expect` threshold failed.");
  run->add_option("scenario", scenario, "Scenario YAML file (see README: Scenario format)")
      ->required()
      ->check(CLI::ExistingFile);
  run->add_option("--out", opt.out_dir, "Output folder (default: out/<scenario name>)");
  run->add_flag("--video", opt.write_video,
                "Also write video.mp4 (H.264) with ground truth (green) and detections drawn");
  run->add_option("--frames", opt.max_frames, "Score at most this many frames (default: all)")
      ->check(CLI::NonNegativeNumber);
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
    if (run->parsed()) return runCommand(scenario, opt, quiet);
    if (render->parsed())
      return renderCommand(render_scenario, render_out, render_every, render_frames, quiet);
    if (strip->parsed()) return stripCommand(strip_scenario, strip_out, strip_frame);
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
  } catch (const std::exception& e) {
    std::cerr << "ades: " << e.what() << "\n";
    return kExitRunFailed;
  }
  return 0;
}
