// `ades detect` outputs: signs.json entries, the annotated images or MP4, summary.json, the
// output files and the printed report.
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include <opencv2/imgproc.hpp>

#include "ades/sim/sign_catalog.hpp"
#include "detect_internal.hpp"
#include "report_format.hpp"
#include "timing.hpp"

namespace fs = std::filesystem;

namespace ades::harness::detect_impl {
namespace {

constexpr double kMaxCircleScore = 36.0;    // 4.1.3: 36 points at 10° steps
constexpr double kMaxTriangleScore = 27.0;  // 4.1.3: 3 sides x 9 points

// The symmetry score over its maximum; none when the detector gives none (the peers do not
// run the symmetry validation).
std::optional<double> normalizedScore(const SignDetection& d) {
  if (!(d.symmetry_score > 0.0)) return std::nullopt;
  const double max = d.shape == SignShape::kCircle ? kMaxCircleScore : kMaxTriangleScore;
  return std::clamp(d.symmetry_score / max, 0.0, 1.0);
}

// Boxes come from float arithmetic; a hundredth of a pixel is plenty and keeps the file short.
double round2(double v) {
  return std::round(v * 100.0) / 100.0;
}

void drawLabel(cv::Mat& img, const std::string& text, cv::Point at, const cv::Scalar& colour,
               double scale, int thick) {
  int base = 0;
  const cv::Size sz = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, thick, &base);
  at.y = std::max(at.y, sz.height + 2);
  at.x = std::clamp(at.x, 0, std::max(0, img.cols - sz.width));
  cv::rectangle(img, {at.x, at.y - sz.height - 2}, {at.x + sz.width, at.y + base}, {0, 0, 0},
                cv::FILLED);
  cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, colour, thick, cv::LINE_AA);
}

// Ground truth: targets yellow (missed ones thicker), other signs grey.
void drawGt(cv::Mat& img, const std::vector<GtBox>& gt, const ImageEval* ev, int thick) {
  for (size_t i = 0; i < gt.size(); ++i) {
    const bool target = gtsdbTarget(gt[i].class_id).has_value();
    const bool missed = target && ev && !ev->gt_found[i];
    cv::rectangle(img, cv::Rect(gt[i].box),
                  target ? cv::Scalar(0, 255, 255) : cv::Scalar(160, 160, 160),
                  missed ? 2 * thick : thick);
  }
}

std::string joinArray(const std::vector<std::string>& entries) {
  std::string s = "[\n";
  for (size_t i = 0; i < entries.size(); ++i) {
    s += entries[i];
    s += i + 1 < entries.size() ? ",\n" : "\n";
  }
  return s + "]\n";
}

Json msJson(const std::vector<double>& ms) {
  return {{"median", num(percentile(ms, 0.5))}, {"p95", num(percentile(ms, 0.95))}};
}

// How much was read: frames of a video, images of a folder (and files that were not images).
void readJson(const DetectRun& run, Json& sum) {
  const DetectInput& in = run.input;
  if (in.isVideo()) {
    sum["frames_read"] = run.read.read;
    sum["frames_expected"] = in.frames_expected;
    sum["fps"] = in.fps;
    sum["ended_early"] = run.read.ended_early;
    if (run.read.ended_early) sum["end_reason"] = run.read.end_reason;
  } else {
    sum["images_read"] = run.read.read;
    sum["image_files"] = in.files.size();
    sum["ignored_files"] = in.ignored_files;  // not images by extension
  }
  sum["skipped"] = run.read.skipped.size();
  Json sk = Json::array();
  for (const auto& s : run.read.skipped) sk.push_back({{"file", s.file}, {"reason", s.reason}});
  sum["skipped_files"] = sk;
}

}  // namespace

Json signsJson(const std::vector<SignDetection>& det, bool tracks, bool classified) {
  Json a = Json::array();
  for (const auto& d : det) {
    Json j;
    j["bbox"] = {round2(d.bbox.x), round2(d.bbox.y), round2(d.bbox.width), round2(d.bbox.height)};
    j["shape"] = pipeline::toString(d.shape);
    if (classified) {
      const sim::SignClass* c = d.class_id >= 0 ? sim::findSignClass(d.class_id) : nullptr;
      j["class"] = c ? c->key : std::string("unknown");
      j["class_id"] = d.class_id >= 0 ? Json(d.class_id) : Json();
      j["class_score"] = std::round(double(d.class_score) * 1e4) / 1e4;
    } else {
      j["class"] = nullptr;
    }
    const auto score = normalizedScore(d);
    j["score"] = score ? Json(std::round(*score * 1e4) / 1e4) : Json();
    j["track_id"] = tracks && d.track_id >= 0 ? Json(d.track_id) : Json();
    a.push_back(j);
  }
  return a;
}

// Detections by shape (circle magenta, triangle cyan); with ground truth instead by outcome
// (TP green, FP red, don't-care orange) and the ground truth itself.
cv::Mat annotate(const cv::Mat& bgr, const std::vector<SignDetection>& det,
                 const std::vector<GtBox>* gt, const ImageEval* ev, bool tracks) {
  cv::Mat img = bgr.clone();
  const int thick = std::max(1, int(std::lround(std::min(img.cols, img.rows) / 400.0)));
  const double scale = 0.4 * thick;
  if (gt) drawGt(img, *gt, ev, thick);
  for (size_t k = 0; k < det.size(); ++k) {
    const auto& d = det[k];
    cv::Scalar colour =
        d.shape == SignShape::kCircle ? cv::Scalar(255, 0, 255) : cv::Scalar(255, 255, 0);
    if (ev) {
      colour = ev->outcomes[k] == Outcome::kTp   ? cv::Scalar(0, 220, 0)
               : ev->outcomes[k] == Outcome::kFp ? cv::Scalar(0, 0, 255)
                                                 : cv::Scalar(0, 140, 255);
    }
    const cv::Rect r(d.bbox);
    cv::rectangle(img, r, colour, thick, cv::LINE_AA);
    std::ostringstream label;
    label << pipeline::toString(d.shape);
    if (const auto score = normalizedScore(d))
      label << " " << std::fixed << std::setprecision(2) << *score;
    if (tracks && d.track_id >= 0) label << " #" << d.track_id;
    if (d.class_id >= 0)
      if (const sim::SignClass* c = sim::findSignClass(d.class_id)) label << " " << c->key;
    drawLabel(img, label.str(), {r.x, r.y - 3}, colour, scale, thick);
  }
  return img;
}

Annotator::Annotator(fs::path dir, const DetectInput& in)
    : dir_(std::move(dir)),
      video_path_(dir_ / (in.path.stem().string() + ".mp4")),
      video_input_(in.isVideo()),
      fps_(in.fps) {
  for (const auto& f : in.files) ++stem_count_[f.stem().string()];
}

void Annotator::add(const cv::Mat& vis, const fs::path& src) {
  fs::create_directories(dir_);
  if (!video_input_) {
    const std::string stem = src.stem().string();
    const std::string base = stem_count_[stem] > 1 ? src.filename().string() : stem;
    writePngAtomically(dir_ / (base + ".png"), vis);
    return;
  }
  if (!video_) {
    video_size_ = vis.size();
    video_ = std::make_unique<AtomicVideoWriter>(video_path_, fps_, video_size_);
  }
  if (vis.size() == video_size_) {
    video_->write(vis);
  } else {  // a video whose frames change size: the MP4 keeps the first frame's
    cv::Mat scaled;
    cv::resize(vis, scaled, video_size_);
    video_->write(scaled);
  }
}

void Annotator::commit() {
  if (video_) video_->commit();
}

Json summaryJson(const DetectRun& run) {
  const DetectOptions& opt = run.opt;
  Json sum;
  sum["input"] = opt.input;
  sum["input_kind"] = run.input.kindName();
  sum["methods"] = {run.lane_method.name, run.sign_method.name};
  sum["detector"] = run.sign_method.name;
  sum["detector_name"] = run.detector->name();
  sum["seed"] = opt.seed;
  readJson(run, sum);
  const auto& count = run.signs.count;
  sum["detections"] = {{"circle", count.at(SignShape::kCircle)},
                       {"triangle", count.at(SignShape::kTriangle)},
                       {"total", count.at(SignShape::kCircle) + count.at(SignShape::kTriangle)}};
  sum["ms_per_image"] = msJson(run.signs.ms);
  if (run.model) {
    sum["classification_model"] = opt.model_path + " (" + run.model->name() + ")";
    sum["ms_classification_per_image"] = msJson(run.signs.classify_ms);
  }
  sum["total_s"] = run.total_s;
  sum["score"] =
      "radial symmetry score / maximum (36 circle, 27 triangle), 0..1; null when the detector "
      "has none";
  sum["lanes"] = run.lanes.json(run.read.read, opt.lane_gt_file);
  if (run.gtsdb)
    sum["evaluation"] = run.gtsdb->json(opt, run.read.read, run.gt_not_read, run.model.get());
  return sum;
}

void writeOutputs(const DetectRun& run, const Json& summary) {
  const fs::path out_dir(run.opt.out_dir);
  fs::create_directories(out_dir);
  if (run.model && run.gtsdb) run.gtsdb->writeConfusion(out_dir, *run.model);
  writeFileAtomically(out_dir / "signs.json", joinArray(run.signs.entries));
  writeFileAtomically(out_dir / "lanes.tusimple.jsonl", run.lanes.jsonLines());
  writeFileAtomically(out_dir / "summary.json", summary.dump(2) + "\n");
}

void printReport(const DetectRun& run, std::ostream& os) {
  const DetectOptions& opt = run.opt;
  const long read = run.read.read;
  const auto& count = run.signs.count;
  const std::string unit = run.input.isVideo() ? "frame" : "image";
  os << "read " << read << " " << unit << (read == 1 ? "" : "s") << " of " << opt.input;
  if (!run.read.skipped.empty()) os << " (" << run.read.skipped.size() << " skipped)";
  os << " with the " << run.sign_method.name << " detector: " << count.at(SignShape::kCircle)
     << " circles, " << count.at(SignShape::kTriangle) << " triangles; " << std::fixed
     << std::setprecision(1) << percentile(run.signs.ms, 0.5) << " ms per " << unit
     << " (median)\n";
  if (run.gtsdb) run.gtsdb->print(os, opt, read, run.model != nullptr);
  run.lanes.print(os, read, unit, opt.lane_gt_file);
  os << "\n";
  os << "wrote signs.json, lanes.tusimple.jsonl and summary.json"
     << (opt.annotate ? " and annotated/" : "") << " to " << opt.out_dir << "\n";
}

}  // namespace ades::harness::detect_impl
