#pragma once
// The `ades` subcommands, one file each. Each add*Command() registers its subcommand on the
// app with its options and a callback that runs it and sets the process exit code; errors are
// thrown and turned into messages and exit codes by main().
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "ades/harness/methods.hpp"

namespace ades::cli {

constexpr int kExitOk = 0;
constexpr int kExitRunFailed = 1;          ///< SUMO, rendering, an output that cannot be written
constexpr int kExitBadInput = 2;           ///< scenario file, usage, input data
constexpr int kExitExpectationFailed = 3;  ///< `ades run`: an `expect` threshold failed

void addRunCommand(CLI::App& app, int& exit_code);
void addRenderCommand(CLI::App& app, int& exit_code);
void addStripCommand(CLI::App& app, int& exit_code);
void addSignsCommand(CLI::App& app, int& exit_code);
void addDetectCommand(CLI::App& app, int& exit_code);
void addTrainCommand(CLI::App& app, int& exit_code);
void addMethodsCommand(CLI::App& app, int& exit_code);
void addSampleCommand(CLI::App& app, int& exit_code);
void addBenchCommand(CLI::App& app, int& exit_code);  ///< its four subcommands
void addBenchChapter4Command(CLI::App& bench, int& exit_code);
void addBenchChapter5Command(CLI::App& bench, int& exit_code);
void addBenchLanesCommand(CLI::App& bench, int& exit_code);
void addBenchLightingCommand(CLI::App& bench, int& exit_code);
void addBenchSignColoursCommand(CLI::App& bench, int& exit_code);
void addBenchSignsCommand(CLI::App& bench, int& exit_code);
void addBenchClassifyCommand(CLI::App& bench, int& exit_code);

/// "See docs/cli.md#<anchor>": the help of every command points to its documentation.
std::string docsPointer(const std::string& anchor);

/// Adds `--methods LIST` (comma-separated names of the registry, `all`, `default`), checked by
/// CLI11 against harness::methodNames() (a bad name is a usage error, exit 2).
CLI::Option* addMethodsOption(CLI::App& cmd, std::vector<std::string>& names,
                              const std::string& what);

/// The scenario folder and the default model of the source tree (CMake definitions).
std::string scenarioDir();
std::string defaultModelPath();  ///< empty when models/default.model is absent

}  // namespace ades::cli
