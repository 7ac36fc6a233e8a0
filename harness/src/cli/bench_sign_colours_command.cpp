// `ades bench sign-colours`: red sign rims measured in real photos and in rendered frames.
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>

#include <opencv2/core.hpp>

#include "../sign_colours.hpp"
#include "ades/harness/input_error.hpp"
#include "commands.hpp"

namespace fs = std::filesystem;

namespace ades::cli {
namespace {

struct SignColoursArgs {
  std::string gtsdb, gtsrb, out = "out/sign_colours", gnuplot = "gnuplot";
  std::vector<std::string> scenarios;
  long frames = 150;
  double min_width_px = 32.0, min_render_width_px = 12.0;
  bool quiet = false;
};

/// The shared data folder beside the source tree (../shared/data).
fs::path sharedData() {
  return fs::path(scenarioDir()).parent_path().parent_path() / "shared" / "data";
}

/// Scenario files of the arguments: files as given, folders' *.yaml sorted by name.
std::vector<std::string> scenarioFiles(const std::vector<std::string>& args) {
  std::vector<std::string> out;
  for (const std::string& a : args) {
    if (a == "none") continue;
    if (fs::is_directory(a)) {
      std::vector<std::string> in;
      for (const auto& e : fs::directory_iterator(a))
        if (e.path().extension() == ".yaml") in.push_back(e.path().string());
      std::sort(in.begin(), in.end());
      if (in.empty()) throw harness::InputError(a + ": no .yaml scenario files in the folder");
      out.insert(out.end(), in.begin(), in.end());
    } else if (fs::is_regular_file(a)) {
      out.push_back(a);
    } else {
      throw harness::InputError(a + ": no such scenario file or folder");
    }
  }
  return out;
}

/// A real set's folder: "none" skips it; a folder given must exist.
bool useSet(const std::string& dir, const char* option) {
  if (dir == "none") return false;
  if (!fs::is_directory(dir))
    throw harness::InputError(std::string(option) + " " + dir + ": no such folder");
  return true;
}

int run(SignColoursArgs a) {
  cv::setNumThreads(1);
  if (a.gtsdb.empty()) a.gtsdb = (sharedData() / "gtsdb-dev").string();
  if (a.gtsrb.empty()) a.gtsrb = (sharedData() / "gtsrb-dev").string();
  if (a.scenarios.empty())
    for (const char* s : {"straight_day", "dusk", "night", "red_clutter"})
      a.scenarios.push_back(scenarioDir() + "/" + s + ".yaml");
  const std::vector<std::string> files = scenarioFiles(a.scenarios);
  const bool gtsdb = useSet(a.gtsdb, "--gtsdb"), gtsrb = useSet(a.gtsrb, "--gtsrb");
  if (!gtsdb && !gtsrb && files.empty())
    throw harness::InputError("nothing to measure: every source is 'none'");
  std::vector<harness::SourceColours> sources;
  if (gtsdb) sources.push_back(harness::measureGtsdb(a.gtsdb, a.min_width_px));
  if (gtsrb) sources.push_back(harness::measureGtsrb(a.gtsrb));
  for (const std::string& f : files)
    sources.push_back(harness::measureScenario(f, a.frames, a.min_render_width_px, !a.quiet));
  harness::writeSignColours(sources, a.out, a.gnuplot, std::cout);
  std::cout << "wrote sign_colours.{csv,json} and sign_colours_{hue,sat,val}.{png,svg} to " << a.out
            << "\n";
  return kExitOk;
}

}  // namespace

void addBenchSignColoursCommand(CLI::App& bench, int& exit_code) {
  auto a = std::make_shared<SignColoursArgs>();
  CLI::App* cmd = bench.add_subcommand(
      "sign-colours", "Hue, saturation and value of red sign rims, real photos vs renders.");
  cmd->footer(
      "Per red-rimmed sign (GTSDB/GTSRB classes 0-5, 7-11, 13, 15, 16, 18-31; renders: the "
      "catalog's red-rimmed circles and triangles and give way), the rim pixels of a shape "
      "mask in its box (circles: the ring 0.80-0.98 of the inscribed ellipse; triangles: the "
      "band 0.015-0.08 of the side inside the edges): circular median hue (degrees, 0 = red), "
      "median saturation and value (0..1), and the share that the Eq. 4.1 red test marks (at "
      "the frame's Eq. 4.3 alpha = beta; GTSRB crops at 1.25). Stop (14) and no entry (17) "
      "have red faces and are left out. Writes sign_colours.csv, sign_colours.json (quantiles "
      "5/25/50/75/95 per source) and sign_colours_{hue,sat,val}.{png,svg} (gnuplot). " +
      docsPointer("ades-bench-sign-colours"));
  cmd->add_option("--gtsdb", a->gtsdb,
                  "GTSDB folder with gt.txt and images/ (default ../shared/data/gtsdb-dev "
                  "beside the source tree; 'none' skips it)");
  cmd->add_option("--gtsrb", a->gtsrb,
                  "GTSRB folder with classes.csv and images/<folder>/ (default "
                  "../shared/data/gtsrb-dev; 'none' skips it)");
  cmd->add_option("--scenarios", a->scenarios,
                  "Scenario files or folders of them (default straight_day, dusk, night, "
                  "red_clutter; 'none': no renders)");
  cmd->add_option("--frames", a->frames, "At most N frames per scenario (default 150)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--min-width-px", a->min_width_px,
                  "px, narrowest GTSDB sign measured, at the photo's own scale (default 32: "
                  "12 px at 512x288; GTSRB crops are all 35x35 and are all measured)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--min-render-width-px", a->min_render_width_px,
                  "px, narrowest rendered sign measured, at 512x288 (default 12)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--out", a->out, "Output folder (default out/sign_colours)");
  cmd->add_option("--gnuplot", a->gnuplot, "gnuplot program (default gnuplot on PATH)");
  cmd->add_flag("-q,--quiet", a->quiet, "No progress output on stderr");
  cmd->callback([a, &exit_code] { exit_code = run(*a); });
}

}  // namespace ades::cli
