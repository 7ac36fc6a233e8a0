// `ades sample DIST`: concrete scenario files drawn from a scenario distribution.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <memory>

#include "../progress.hpp"
#include "ades/harness/input_error.hpp"
#include "ades/sim/distribution.hpp"
#include "commands.hpp"

namespace ades::cli {
namespace {

struct SampleArgs {
  std::string distribution;
  std::string split;
  long long count = -1;
  long long seed = 0;
  std::string out_dir;
  bool no_netconvert = false;
  bool quiet = false;
};

// The seeds asked for: a split's, or --count from --seed on.
std::vector<std::uint32_t> seedsOf(const sim::Distribution& d, const SampleArgs& a) {
  if (!a.split.empty()) {
    if (a.count >= 0) throw harness::InputError("give either --split or --count, not both");
    return sim::findSplit(d, a.split).seeds;
  }
  if (a.count < 1) throw harness::InputError("give --count N (with --seed S) or --split NAME");
  if (a.seed + a.count - 1 > 4294967295LL)
    throw harness::InputError("--seed + --count - 1 must be at most 4294967295");
  std::vector<std::uint32_t> seeds;
  for (long long s = a.seed; s < a.seed + a.count; ++s) seeds.push_back(std::uint32_t(s));
  return seeds;
}

// A reminder when hand-picked seeds fall into a split: test seeds are for reporting only.
void noteSplits(const sim::Distribution& d, const std::vector<std::uint32_t>& seeds,
                const SampleArgs& a) {
  if (!a.split.empty() || a.quiet) return;
  for (const sim::SplitSpec& sp : d.splits) {
    long long n = 0;
    for (std::uint32_t s : seeds) n += std::count(sp.seeds.begin(), sp.seeds.end(), s);
    if (n > 0)
      std::fprintf(stderr, "[ades] note: %lld of these seeds belong to split '%s'%s\n", n,
                   sp.name.c_str(), sp.name == "test" ? " (report on test, never tune on it)" : "");
  }
}

int sample(const SampleArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  const sim::Distribution d = sim::loadDistribution(a.distribution);
  const std::vector<std::uint32_t> seeds = seedsOf(d, a);
  noteSplits(d, seeds, a);
  const std::string out = a.out_dir.empty() ? "out/samples/" + d.name : a.out_dir;
  sim::SampleOptions opt;
  opt.build_networks = !a.no_netconvert;
  harness::Progress progress(!a.quiet, "ades", "scenarios/s");
  opt.progress = [&](std::size_t done, std::size_t total) {
    progress.update(d.name + ": sample", long(done), long(total), done == total);
  };
  const auto written = sim::sampleScenarios(d, seeds, out, opt);
  for (const auto& s : written) std::cout << s.path << "\n";
  if (!a.quiet) {
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::fprintf(stderr, "[ades] %zu scenario(s) of '%s' in %s (%.1f s)\n", written.size(),
                 d.name.c_str(), out.c_str(), s);
  }
  return kExitOk;
}

}  // namespace

void addSampleCommand(CLI::App& app, int& exit_code) {
  auto a = std::make_shared<SampleArgs>();
  CLI::App* cmd = app.add_subcommand(
      "sample",
      "Draw concrete scenario files from a scenario distribution (docs/distributions.md).");
  cmd->footer(
      "Writes <name>_<seed>.yaml per seed, and its generated road under networks/, each runnable "
      "with `ades run`; prints their paths. The same distribution and seeds give the same files. "
      "Files appear only when every seed succeeded. Tune on the dev split, report on the test "
      "split, never tune on test. Exit codes: 0 ok, 2 bad distribution or usage "
      "(file:line:column), "
      "1 an output that cannot be written. " +
      docsPointer("ades-sample"));
  cmd->add_option("distribution", a->distribution, "Distribution YAML file")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--count", a->count, "Number of scenarios, seeds --seed .. --seed + N - 1")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--seed", a->seed, "First sample seed (default 0)")
      ->check(CLI::Range(0LL, 4294967295LL));
  cmd->add_option("--split", a->split, "Sample a named split's seeds instead (e.g. dev, test)");
  cmd->add_option("--out", a->out_dir, "Output folder (default: out/samples/<distribution name>)");
  cmd->add_flag("--no-netconvert", a->no_netconvert,
                "Do not build each generated road with netconvert while sampling (faster; a road "
                "netconvert rejects then fails at `ades run`)");
  cmd->add_flag("-q,--quiet", a->quiet, "No progress or notes on stderr");
  cmd->callback([a, &exit_code] { exit_code = sample(*a); });
}

}  // namespace ades::cli
