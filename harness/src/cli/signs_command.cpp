// `ades signs list` and `ades signs sheet FILE.png`: the Turkish sign catalog.
#include <filesystem>
#include <iostream>
#include <memory>

#include "../atomic_write.hpp"
#include "ades/renderer/sign_textures.hpp"
#include "ades/sim/sign_catalog.hpp"
#include "commands.hpp"

namespace ades::cli {
namespace {

int list() {
  for (const auto& c : sim::signCatalog())
    std::cout << c.id << "\t" << c.key << "\t" << (c.tr_code.empty() ? "-" : c.tr_code) << "\t"
              << sim::toString(c.family) << "\t" << sim::toString(c.shape) << "\t" << c.name
              << "\n";
  return kExitOk;
}

int sheet(const std::string& file, int cell) {
  const std::filesystem::path path(file);
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  harness::writePngAtomically(path, renderer::catalogContactSheet(cell));
  std::cout << "wrote the catalog (" << sim::signCatalog().size() << " classes) to " << file
            << "\n";
  return kExitOk;
}

}  // namespace

void addSignsCommand(CLI::App& app, int& exit_code) {
  CLI::App* signs = app.add_subcommand("signs", "The Turkish sign catalog, as text or a picture.");
  signs->footer(docsPointer("ades-signs"));
  signs->require_subcommand(1);
  CLI::App* ls = signs->add_subcommand(
      "list", "Print the catalog: id, key, Turkish code, family, shape, name (tab-separated).");
  ls->callback([&exit_code] { exit_code = list(); });

  auto file = std::make_shared<std::string>();
  auto cell = std::make_shared<int>(160);
  CLI::App* sh = signs->add_subcommand("sheet", "Write a contact sheet of every sign face.");
  sh->add_option("file", *file, "PNG file to write")->required();
  sh->add_option("--cell", *cell, "Cell size in px (default 160)")->check(CLI::Range(48, 512));
  sh->callback([file, cell, &exit_code] { exit_code = sheet(*file, *cell); });
}

}  // namespace ades::cli
