// `ades methods`: the registry of lane methods and sign detectors.
#include <iostream>
#include <memory>

#include "commands.hpp"

namespace ades::cli {

void addMethodsCommand(CLI::App& app, int& exit_code) {
  auto markdown = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand(
      "methods", "List the lane methods and sign detectors that --methods and `methods:` name.");
  cmd->footer("Tab-separated: name, kind (lanes or signs), run by default (yes/no), summary. " +
              docsPointer("ades-methods"));
  cmd->add_flag("--markdown", *markdown, "Print the Markdown table of README.md and docs/cli.md");
  cmd->callback([markdown, &exit_code] {
    std::cout << (*markdown ? harness::methodsMarkdown() : harness::methodsText());
    exit_code = kExitOk;
  });
}

}  // namespace ades::cli
