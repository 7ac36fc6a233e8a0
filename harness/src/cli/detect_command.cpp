// `ades detect INPUT --out DIR`: the pipeline on real images or video.
#include <memory>

#include "ades/harness/detect.hpp"
#include "ades/harness/input_error.hpp"
#include "commands.hpp"

namespace ades::cli {
namespace {

struct DetectArgs {
  harness::DetectOptions opt;
  std::vector<std::string> methods;
  bool quiet = false;
};

int detect(DetectArgs& a) {
  if (!a.methods.empty()) {
    try {
      a.opt.methods = harness::parseMethods(a.methods);
    } catch (const std::invalid_argument& e) {
      throw harness::InputError(std::string("--methods: ") + e.what());
    }
  }
  a.opt.progress = !a.quiet;
  return harness::runDetect(a.opt);
}

void addEvaluationOptions(CLI::App& cmd, harness::DetectOptions& o) {
  cmd.add_option("--gt", o.gt_file,
                 "GTSDB gt.txt (file;left;top;right;bottom;classId) to score red-rimmed signs "
                 "against at IoU >= --min-iou")
      ->check(CLI::ExistingFile);
  cmd.add_option("--lane-gt", o.lane_gt_file,
                 "TuSimple lane labels (JSON lines, matched by raw_file) to score the lanes "
                 "against (TuSimple accuracy / FP / FN, CULane P / R / F1)")
      ->check(CLI::ExistingFile);
  cmd.add_option("--min-iou", o.min_iou, "Evaluation IoU threshold (default 0.5)")
      ->check(CLI::Range(0.01, 1.0));
  cmd.add_option("--min-width-px", o.min_width_px,
                 "Evaluation: signs narrower than this (input px) are don't-care (default 0: all)")
      ->check(CLI::NonNegativeNumber);
  cmd.add_option("--model", o.model_path,
                 "Sign classification model (`ades train`): fills each sign's class; with --gt, "
                 "scores the GTSDB classes that exist in the Turkish catalog")
      ->check(CLI::ExistingFile);
}

}  // namespace

void addDetectCommand(CLI::App& app, int& exit_code) {
  auto a = std::make_shared<DetectArgs>();
  CLI::App* cmd = app.add_subcommand(
      "detect", "Run a sign detector and a lane method on real images or video, any resolution.");
  cmd->footer(
      "INPUT: a video (a sequence: tracks carry over), one image, or a folder of images (each on "
      "its own). For the lanes each frame is resized to 512x288 (stretched when it is not 16:9; "
      "summary.json counts those). Writes OUT/signs.json (boxes in "
      "input pixels), OUT/lanes.tusimple.jsonl (one TuSimple line per image or frame) and "
      "OUT/summary.json (counts, skipped files, timing, evaluation). Exit codes: 0 ok, 1 failed, "
      "2 bad input (missing or unreadable input, malformed gt line, bad option). " +
      docsPointer("ades-detect"));
  cmd->add_option("input", a->opt.input, "Video file, image file or folder of images")->required();
  cmd->add_option("--out", a->opt.out_dir, "Output folder")->required();
  cmd->add_option("--methods", a->methods,
                  "One lane method and one sign detector, comma-separated (`ades methods`); "
                  "default mht_robust_hmm,ga; a list without a lane method keeps mht_robust_hmm, "
                  "one without a sign detector keeps ga; on still images a tracked method runs "
                  "its detector alone")
      ->delimiter(',');
  cmd->add_option("--seed", a->opt.seed, "GA seed (default 0)");
  cmd->add_option("--frames", a->opt.max_frames, "Read at most N frames (or images)")
      ->check(CLI::NonNegativeNumber);
  addEvaluationOptions(*cmd, a->opt);
  cmd->add_flag("--annotate", a->opt.annotate,
                "Also write OUT/annotated/: STEM.png per image, or STEM.mp4 for a video");
  cmd->add_flag("-q,--quiet", a->quiet, "No progress output on stderr");
  cmd->callback([a, &exit_code] { exit_code = detect(*a); });
}

}  // namespace ades::cli
