// `ades strip SCENARIO --out FILE.png`: one frame under every lighting preset.
#include <filesystem>
#include <iostream>
#include <memory>

#include <opencv2/imgproc.hpp>

#include "../atomic_write.hpp"
#include "ades/harness/scenario_world.hpp"
#include "ades/sim/environment.hpp"
#include "commands.hpp"

namespace ades::cli {
namespace {

struct StripArgs {
  std::string scenario, out;
  long frame = 60;
};

// Tiles in a grid of two columns (a grey tile fills an odd count).
cv::Mat grid(std::vector<cv::Mat> tiles) {
  if (tiles.size() % 2)
    tiles.push_back(cv::Mat(tiles[0].size(), tiles[0].type(), cv::Scalar(128, 128, 128)));
  std::vector<cv::Mat> rows;
  for (size_t i = 0; i < tiles.size(); i += 2) {
    cv::Mat row;
    cv::hconcat(tiles[i], tiles[i + 1], row);
    rows.push_back(row);
  }
  cv::Mat out;
  cv::vconcat(rows, out);
  return out;
}

int strip(const StripArgs& a) {
  const sim::Scenario sc = sim::loadScenario(a.scenario);
  harness::ScenarioWorld world(sc);
  if (!world.advanceTo(a.frame))
    throw std::runtime_error("the ego left the network before frame " + std::to_string(a.frame));
  std::vector<cv::Mat> tiles;
  cv::Mat f;
  for (const auto& name : sim::lightingPresetNames()) {
    const sim::Lighting l = sim::lightingPreset(name);
    world.renderColour(f, &l);
    cv::Mat tile = f.clone();
    cv::putText(tile, name, {8, 22}, cv::FONT_HERSHEY_SIMPLEX, 0.6, {0, 0, 0}, 3, cv::LINE_AA);
    cv::putText(tile, name, {8, 22}, cv::FONT_HERSHEY_SIMPLEX, 0.6, {255, 255, 255}, 1,
                cv::LINE_AA);
    tiles.push_back(tile);
  }
  const std::filesystem::path path(a.out);
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  harness::writePngAtomically(path, grid(tiles));
  std::cout << "wrote " << sim::lightingPresetNames().size() << " presets of frame " << a.frame
            << " to " << a.out << "\n";
  return kExitOk;
}

}  // namespace

void addStripCommand(CLI::App& app, int& exit_code) {
  auto a = std::make_shared<StripArgs>();
  CLI::App* cmd = app.add_subcommand(
      "strip", "Render one frame of a scenario under every lighting preset, as one PNG grid.");
  cmd->footer("Clean frames, no sensor effects, each labelled with its preset. " +
              docsPointer("ades-strip"));
  cmd->add_option("scenario", a->scenario, "Scenario YAML file")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", a->out, "PNG file to write")->required();
  cmd->add_option("--frame", a->frame, "Frame of the drive to show (default 60)")
      ->check(CLI::NonNegativeNumber);
  cmd->callback([a, &exit_code] { exit_code = strip(*a); });
}

}  // namespace ades::cli
