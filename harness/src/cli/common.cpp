#include <filesystem>

#include "commands.hpp"

namespace ades::cli {

std::string docsPointer(const std::string& anchor) {
  return "See docs/cli.md#" + anchor + ".";
}

CLI::Option* addMethodsOption(CLI::App& cmd, std::vector<std::string>& names,
                              const std::string& what) {
  std::string list;
  for (const auto& n : harness::methodNames()) list += (list.empty() ? "" : ", ") + n;
  return cmd.add_option("--methods", names, what + ". Names: " + list + " (`ades methods`)")
      ->delimiter(',')
      ->check(CLI::IsMember(harness::methodNames()));
}

std::string scenarioDir() {
  return ADES_SCENARIO_DIR;
}

std::string defaultModelPath() {
  const std::filesystem::path def = std::filesystem::path(ADES_MODEL_DIR) / "default.model";
  return std::filesystem::exists(def) ? def.string() : std::string();
}

}  // namespace ades::cli
