#pragma once
// The options that `ades bench lanes|signs|classify` share for scoring over a split of a
// distribution or a folder of scenarios (harness/split_bench.hpp).
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "ades/harness/split_bench.hpp"

namespace ades::cli {

/// Parsed arguments of a split bench; toOptions() turns them into SplitBenchOptions.
struct SplitBenchArgs {
  std::vector<std::string> split;      ///< --split NAME DIST: the split's name, the file
  std::vector<std::string> scenarios;  ///< --scenarios PATH...: files and folders of *.yaml
  std::vector<std::string> methods;    ///< --methods, as given
  long max_frames = -1;                ///< --frames: frames per scenario; -1: all
  std::string out_dir;                 ///< --out
  std::string model_path;              ///< --model (bench classify)
  bool quiet = false;                  ///< -q
};

/// Adds `--split NAME DIST`, excluding `scen` (the command's --scenarios option).
CLI::Option* addSplitOption(CLI::App& cmd, std::vector<std::string>& split, CLI::Option* scen);

/// The footer text on the two forms and the intervals, shared by the three commands.
std::string splitBenchFooter(const std::string& what, const std::string& anchor);

/// Adds --split, --scenarios, --frames, --out, --methods and -q (bench signs, bench classify).
void addSplitBenchOptions(CLI::App& cmd, SplitBenchArgs& a, const std::string& methods_help);

/// The bench's options from the arguments: `methods` parsed (empty: the registry's default
/// set), the output folder, the quiet flag. Throws harness::InputError when neither --split
/// nor --scenarios is given.
harness::SplitBenchOptions toOptions(const SplitBenchArgs& a, harness::BenchKind kind);

}  // namespace ades::cli
