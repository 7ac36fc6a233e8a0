// `ades render SCENARIO --out DIR`: inspection PNGs of a drive.
#include <iostream>
#include <memory>

#include "ades/harness/run_loop.hpp"
#include "commands.hpp"

namespace ades::cli {
namespace {

struct RenderArgs {
  std::string scenario, out;
  long every = 10, frames = -1;
  bool quiet = false;
};

int render(const RenderArgs& a) {
  const sim::Scenario sc = sim::loadScenario(a.scenario);
  harness::RunOptions opt;
  opt.write_outputs = false;
  opt.methods = harness::MethodSelection{};  // pictures only: nothing to detect
  opt.png_dir = a.out;
  opt.png_every = a.every;
  opt.max_frames = a.frames;
  opt.progress = !a.quiet;
  const harness::RunResult r = harness::runScenario(sc, opt);
  std::cout << "wrote frame_*.png, ids_*.png and gt_*.png for every " << a.every << " of "
            << r.frames << " frames to " << a.out << "\n";
  return kExitOk;
}

}  // namespace

void addRenderCommand(CLI::App& app, int& exit_code) {
  auto a = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand(
      "render",
      "Drive a scenario and write the camera frames, ID buffers and ground truth as PNGs.");
  cmd->footer(
      "frame_N.png is the output frame (after the sensor effects), ids_N.png the ID buffer in "
      "false colours (signs and vehicles hashed, scenery grey, road black), gt_N.png the ground "
      "truth over the frame (lanes green, counted signs yellow, don't-care signs orange). " +
      docsPointer("ades-render"));
  cmd->add_option("scenario", a->scenario, "Scenario YAML file")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", a->out, "Folder for the PNGs")->required();
  cmd->add_option("--every", a->every, "Write every Nth frame (default 10)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--frames", a->frames, "Drive at most this many frames")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("-q,--quiet", a->quiet, "No progress output on stderr");
  cmd->callback([a, &exit_code] { exit_code = render(*a); });
}

}  // namespace ades::cli
