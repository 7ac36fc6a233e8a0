// `ades detect`: a sign detector and a lane method on real images or video, with optional
// GTSDB and TuSimple evaluation. This file drives a run; detect_internal.hpp lists the pieces.
//
// Outputs (in options.out_dir, each written to a temporary file and renamed):
//   signs.json    one entry per image or frame:
//                 {"file", ["frame",] "width", "height", "signs": [{"bbox": [x, y, w, h],
//                  "shape", "class", "class_id", "class_score", "score", "track_id"}]}
//                 class: catalog key from --model ("unknown" below the match threshold),
//                 null without a model.
//                 bbox in input-image pixels; score = the radial symmetry score (4.1.3) divided
//                 by its maximum (36 circle, 27 triangle), 0..1, null when the detector has
//                 none (peer); track_id only for videos (null for independent images).
//   lanes.tusimple.jsonl  one TuSimple JSON line per image or frame, input pixels:
//                 {"lanes", "h_samples", "raw_file", "run_time"}; the frame is resized to
//                 512x288, the lane method runs on it (by default the robust MHT; on videos
//                 through the HMM tracker, the reported tracks), and its polylines are scaled
//                 back. h_samples: every round(10 H / 720) px from H - step up to the top of
//                 the lane ROI, the bottom round(116 H / 288) rows. raw_file: the image's
//                 name, or "<video>#<frame>".
//   summary.json  input, methods, detector, counts, skipped files, timing, evaluation (with
//                 --gt; with --model also classification of the matched signs whose GTSDB
//                 class maps to the Turkish catalog, and classification_confusion_<shape>.csv),
//                 "lanes" (method, counts, timing, with --lane-gt the TuSimple / CULane
//                 evaluation).
//   annotated/    with --annotate: <image stem>.png per image, or <video stem>.mp4.
#include "ades/harness/detect.hpp"

#include <iostream>
#include <stdexcept>

#include "ades/harness/sign_training.hpp"
#include "detect_internal.hpp"
#include "timing.hpp"

namespace fs = std::filesystem;

namespace ades::harness {
namespace {

using namespace detect_impl;

struct Methods {
  const LaneMethod* lane = nullptr;
  const LaneDetectorEntry* lane_detector = nullptr;
  const SignDetectorEntry* sign = nullptr;
};

// The options that need no file, checked first; the methods from the registry.
Methods validate(const DetectOptions& opt) {
  if (opt.input.empty()) throw InputError("no input given");
  if (opt.out_dir.empty()) throw InputError("no output folder given (--out)");
  // A list without a lane method or without a sign detector keeps the default one, so that
  // `--methods peer` means "the peer instead of the GA", not "no lanes".
  MethodSelection sel = opt.methods;
  if (sel.lanes.empty()) sel.lanes = {kShippedLaneMethod};
  if (sel.signs.empty()) sel.signs = {"ga"};
  if (sel.lanes.size() > 1 || sel.signs.size() > 1)
    throw InputError("--methods: ades detect runs one lane method and one sign detector; got " +
                     opt.methods.str());
  Methods m;
  m.lane = findLaneMethod(sel.lanes[0]);
  m.sign = findSignDetector(sel.signs[0]);
  if (!m.lane) throw InputError("--methods: unknown lane method '" + sel.lanes[0] + "'");
  if (!m.sign) throw InputError("--methods: unknown sign detector '" + sel.signs[0] + "'");
  m.lane_detector = findLaneDetector(m.lane->detector);
  if (!m.lane_detector) throw std::logic_error("lane method " + m.lane->name + ": no detector");
  if (!(opt.min_iou > 0.0 && opt.min_iou <= 1.0))
    throw InputError("--min-iou: " + std::to_string(opt.min_iou) + " is not in (0, 1]");
  return m;
}

// Everything is read and checked before anything is written: ground truth, labels, the video,
// the model.
DetectRun prepare(const DetectOptions& opt) {
  const Methods m = validate(opt);
  DetectInput input = listInput(opt.input);
  if (input.isVideo() && !opt.gt_file.empty())
    throw InputError(
        "--gt needs an image or a folder of images: GTSDB ground truth lists "
        "images by file name");
  std::optional<GtsdbScore> gtsdb;
  if (!opt.gt_file.empty()) gtsdb.emplace(loadGtsdb(opt.gt_file), opt.min_iou, opt.min_width_px);
  std::optional<LaneLabels> labels;
  if (!opt.lane_gt_file.empty()) labels = loadLaneLabels(opt.lane_gt_file);
  if (input.isVideo()) openVideo(input);
  std::unique_ptr<pipeline::SignClassificationModel> model;
  if (!opt.model_path.empty())
    model = std::make_unique<pipeline::SignClassificationModel>(loadSignModel(opt.model_path));
  SignDetectorConfig sign_config;  // the detectors' own defaults
  sign_config.seed = opt.seed;
  auto detector = m.sign->make(sign_config);
  const bool video = input.isVideo();
  return DetectRun{opt,
                   *m.lane,
                   *m.sign,
                   std::move(input),
                   std::move(model),
                   std::move(detector),
                   std::move(gtsdb),
                   LaneRun(*m.lane, *m.lane_detector, video, std::move(labels)),
                   SignRun{},
                   ReadSummary{},
                   {},
                   0.0};
}

// The sign detector (and the model) on one image or frame; its signs.json entry.
pipeline::SignResult detectSigns(DetectRun& run, Progress& progress, const std::string& name,
                                 long frame, const cv::Mat& img) {
  const bool video = run.input.isVideo();
  if (!video) run.detector->reset();  // unrelated photos are not a sequence
  const auto t0 = Clock::now();
  pipeline::SignResult r;
  try {
    r = run.detector->detect(img);
  } catch (const std::exception& e) {
    progress.breakLine();
    throw std::runtime_error("the " + run.sign_method.name + " detector failed on " + name +
                             (frame >= 0 ? " frame " + std::to_string(frame) : "") + ": " +
                             e.what());
  }
  run.signs.ms.push_back(msSince(t0));
  for (const auto& d : r.signs) ++run.signs.count[d.shape];

  Json e = {{"file", name}};
  if (frame >= 0) e["frame"] = frame;
  e["width"] = img.cols;
  e["height"] = img.rows;
  if (run.model) {
    const auto tc = Clock::now();
    run.model->classify(r.signs);
    run.signs.classify_ms.push_back(msSince(tc));
  }
  e["signs"] = signsJson(r.signs, video, run.model != nullptr);
  run.signs.entries.push_back(e.dump());
  return r;
}

// One image or frame through signs, lanes, evaluation and annotation.
void processFrame(DetectRun& run, Annotator* annotator, Progress& progress, const std::string& name,
                  long frame, const cv::Mat& img, const fs::path& src) {
  const pipeline::SignResult r = detectSigns(run, progress, name, frame, img);
  LaneFrame lanes;
  try {
    lanes = run.lanes.detect(img);
  } catch (const std::exception& ex) {
    progress.breakLine();
    throw std::runtime_error("the lane detector failed on " + name +
                             (frame >= 0 ? " frame " + std::to_string(frame) : "") + ": " +
                             ex.what());
  }
  const std::string raw_file = frame >= 0 ? name + "#" + std::to_string(frame) : name;
  const ground_truth::TusimpleRecord* label = run.lanes.record(raw_file, img.size(), lanes);
  std::optional<GtsdbScore::Image> gt;
  if (run.gtsdb) gt = run.gtsdb->add(name, r.signs, run.model != nullptr);
  if (!annotator) return;
  cv::Mat vis = annotate(img, r.signs, gt ? gt->boxes : nullptr, gt ? &gt->eval : nullptr,
                         run.input.isVideo());
  drawLanes(vis, lanes.polylines, label);
  annotator->add(vis, src);
}

}  // namespace

int runDetect(const DetectOptions& opt) {
  DetectRun run = prepare(opt);
  Progress progress(opt.progress, "ades detect");
  std::optional<Annotator> annotator;
  if (opt.annotate) annotator.emplace(fs::path(opt.out_dir) / "annotated", run.input);
  const auto t_start = Clock::now();
  run.read = readFrames(
      run.input, opt.max_frames >= 0 ? opt.max_frames : -1,
      [&](const std::string& name, long frame, const cv::Mat& img, const fs::path& src) {
        processFrame(run, annotator ? &*annotator : nullptr, progress, name, frame, img, src);
      },
      progress);
  run.total_s = msSince(t_start) / 1000.0;
  if (annotator) annotator->commit();
  run.lanes.finish(progress, opt.lane_gt_file);
  if (run.gtsdb)
    run.gt_not_read =
        run.gtsdb->finish(progress, opt.gt_file, run.input.kind == InputKind::kFolder);
  writeOutputs(run, summaryJson(run));
  printReport(run, std::cout);
  return 0;
}

}  // namespace ades::harness
