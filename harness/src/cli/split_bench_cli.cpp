#include "split_bench_cli.hpp"

#include "ades/harness/input_error.hpp"
#include "commands.hpp"

namespace ades::cli {

CLI::Option* addSplitOption(CLI::App& cmd, std::vector<std::string>& split, CLI::Option* scen) {
  CLI::Option* o =
      cmd.add_option("--split", split,
                     "Sample the split NAME (e.g. dev, test) of the distribution file DIST into "
                     "OUT/scenarios/ and score those scenarios")
          ->expected(2)
          ->type_name("NAME DIST");
  if (scen) o->excludes(scen);
  return o;
}

std::string splitBenchFooter(const std::string& what, const std::string& anchor) {
  return (what.empty() ? "" : what + " ") +
         "Each scenario runs as `ades run` does (outputs in OUT/runs/<name>/). Counts are "
         "pooled over the scenarios; every share of trials (k of n) gets a 95% Clopper-Pearson "
         "interval, every pooled rate a 95% bootstrap over scenarios. Writes OUT/bench.json and "
         "OUT/bench.csv. Exit codes: 0 ok, 1 a scenario failed to run, 2 bad input (split, "
         "distribution, scenario file, empty folder, usage). " +
         docsPointer(anchor);
}

void addSplitBenchOptions(CLI::App& cmd, SplitBenchArgs& a, const std::string& methods_help) {
  CLI::Option* scen =
      cmd.add_option("--scenarios", a.scenarios, "Scenario files and folders of *.yaml")
          ->check(CLI::ExistingPath)
          ->type_name("PATH...");
  addSplitOption(cmd, a.split, scen);
  cmd.add_option("--frames", a.max_frames, "At most N frames per scenario (default: all)")
      ->check(CLI::NonNegativeNumber);
  cmd.add_option("--out", a.out_dir, "Output folder (default " + a.out_dir + ")");
  addMethodsOption(cmd, a.methods, methods_help);
  cmd.add_flag("-q,--quiet", a.quiet, "No progress output on stderr");
}

harness::SplitBenchOptions toOptions(const SplitBenchArgs& a, harness::BenchKind kind) {
  harness::SplitBenchOptions o;
  o.kind = kind;
  if (a.split.size() == 2) {
    o.split = a.split[0];
    o.distribution = a.split[1];
  } else if (a.scenarios.empty()) {
    throw harness::InputError(std::string("bench ") + harness::toString(kind) +
                              ": give --split NAME DIST or --scenarios PATH...");
  }
  o.scenarios = a.scenarios;
  if (!a.methods.empty()) o.methods = harness::parseMethods(a.methods);
  o.max_frames = a.max_frames;
  o.out_dir = a.out_dir;
  o.progress = !a.quiet;
  return o;
}

}  // namespace ades::cli
