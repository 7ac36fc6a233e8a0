// `ades bench chapter4`: Tables 4.1 and 4.2.
#include <iostream>
#include <memory>

#include <opencv2/core.hpp>

#include "ades/harness/sign_tables.hpp"
#include "commands.hpp"

namespace ades::cli {

void addBenchChapter4Command(CLI::App& bench, int& exit_code) {
  auto opt = std::make_shared<harness::Chapter4TableOptions>();
  auto methods = std::make_shared<std::vector<std::string>>();
  auto quiet = std::make_shared<bool>(false);
  CLI::App* cmd = bench.add_subcommand(
      "chapter4", "Tables 4.1 and 4.2: the GA's parameter columns and the peer, measured.");
  cmd->footer(
      "On a fixed scenario set (default straight_day, shadows_noon, red_clutter): ms per frame on "
      "one core, true positives, misses, false positives per 100 frames and precision beside the "
      "thesis' figures. Writes table_4_1.{md,csv}, table_4_2.{md,csv} and tables_4.json. " +
      docsPointer("ades-bench-chapter4"));
  cmd->add_option("--scenarios", opt->scenarios, "Scenario files (default: the set above)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--frames", opt->max_frames, "At most N frames per scenario")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--out", opt->out_dir, "Output folder (default out/tables)");
  addMethodsOption(*cmd, *methods, "Sign detectors (default ga,peer; without peer no peer column)");
  cmd->add_flag("-q,--quiet", *quiet, "No progress output on stderr");
  cmd->callback([opt, methods, quiet, &exit_code] {
    cv::setNumThreads(1);  // ms per frame on one core, as the speed targets are stated
    if (opt->scenarios.empty()) opt->scenarios = harness::defaultChapter4Scenarios(scenarioDir());
    if (!methods->empty()) opt->detectors = harness::parseMethods(*methods).signs;
    opt->progress = !*quiet;
    harness::runChapter4Tables(*opt, std::cout);
    exit_code = kExitOk;
  });
}

}  // namespace ades::cli
