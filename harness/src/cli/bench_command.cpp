// `ades bench`: the studies that regenerate the thesis' tables and sweeps.
#include "commands.hpp"

namespace ades::cli {

void addBenchCommand(CLI::App& app, int& exit_code) {
  CLI::App* bench = app.add_subcommand(
      "bench", "Studies on rendered scenarios: the thesis' tables, lane methods, lighting sweeps.");
  bench->footer("Every variant sees the same frames and is scored like `ades run`. " +
                docsPointer("ades-bench-chapter4"));
  bench->require_subcommand(1);
  addBenchChapter4Command(*bench, exit_code);
  addBenchChapter5Command(*bench, exit_code);
  addBenchLanesCommand(*bench, exit_code);
  addBenchLightingCommand(*bench, exit_code);
  addBenchSignColoursCommand(*bench, exit_code);
  addBenchSignsCommand(*bench, exit_code);
  addBenchClassifyCommand(*bench, exit_code);
}

}  // namespace ades::cli
