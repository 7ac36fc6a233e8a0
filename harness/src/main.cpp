// The ades command line. Errors are caught here and turned into messages and exit codes:
// 0 success, 1 a run failed (SUMO, rendering, output), 2 bad input (scenario file, usage),
// 3 the run finished but one of the scenario's `expect` thresholds was not met.
#include <exception>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "ades/harness/run_loop.hpp"
#include "ades/renderer/renderer.hpp"
#include "ades/sim/network_builder.hpp"
#include "ades/sim/scenario.hpp"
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
