// `ades detect` lanes: each image or frame resized to the pipeline's 512x288 frame, the lane
// method run on it (its tracker on a video), the polylines scaled back to input pixels, one
// TuSimple line per frame, and with --lane-gt the TuSimple and CULane scores.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

#include <opencv2/imgproc.hpp>

#include "ades/pipeline/frame.hpp"
#include "detect_internal.hpp"
#include "report_format.hpp"
#include "timing.hpp"

namespace fs = std::filesystem;

namespace ades::harness::detect_impl {
namespace {

using ground_truth::TusimpleLane;

const cv::Size kLaneFrame(pipeline::kFrameWidth, pipeline::kFrameHeight);

/// TuSimple rows of an input of this height: the lane ROI (the bottom 116 of 288 rows) and the
/// 10-of-720 step, both scaled to the height.
std::vector<int> laneHSamples(int height) {
  const int roi = std::clamp(
      int(std::lround(double(pipeline::kLaneRoiRows) * height / double(pipeline::kFrameHeight))), 1,
      height);
  return ground_truth::tusimpleHSamples(height, roi);
}

/// A polyline of the 512x288 frame in input pixels (pixel centres at integers in both).
LanePolyline toInputPixels(const std::vector<cv::Point2d>& line, cv::Size input) {
  const double sx = double(input.width) / pipeline::kFrameWidth;
  const double sy = double(input.height) / pipeline::kFrameHeight;
  LanePolyline out;
  out.reserve(line.size());
  for (const auto& p : line) out.emplace_back((p.x + 0.5) * sx - 0.5, (p.y + 0.5) * sy - 0.5);
  return out;
}

/// A label lane as a polyline (its rows with a marking, bottom to top as ours run).
LanePolyline labelPolyline(const TusimpleLane& xs, const std::vector<int>& h_samples) {
  LanePolyline p;
  for (size_t k = xs.size(); k-- > 0;)
    if (xs[k] >= 0) p.emplace_back(double(xs[k]), double(h_samples[k]));
  return p;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

// Three digits, "-" when undefined: the report's scores.
std::string score(double v) {
  std::ostringstream o;
  if (std::isfinite(v))
    o << std::fixed << std::setprecision(3) << v;
  else
    o << "-";
  return o.str();
}

// The shipped detector keeps the wording summary.json has always had.
std::string detectorText(const LaneDetectorEntry& e) {
  return e.name == "mht_robust" ? "mht (robustMhtParams)" : e.name;
}

}  // namespace

LaneLabels loadLaneLabels(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw InputError(path + ": cannot open the lane label file");
  LaneLabels labels;
  std::map<std::string, int> first_line;
  std::string line;
  int line_no = 0;
  while (std::getline(f, line)) {
    ++line_no;
    if (trim(line).empty()) continue;
    ground_truth::TusimpleRecord r;
    try {
      r = ground_truth::parseTusimpleJsonLine(line, path, line_no);
    } catch (const std::exception& e) {
      throw InputError(e.what());
    }
    const std::string where = path + ":" + std::to_string(line_no) + ": field 'raw_file': ";
    const std::string key = fs::path(r.raw_file).filename().string();
    if (key.empty()) throw InputError(where + "empty");
    if (r.h_samples.empty())
      throw InputError(path + ":" + std::to_string(line_no) + ": field 'h_samples': empty");
    const auto [it, fresh] = first_line.emplace(key, line_no);
    if (!fresh)
      throw InputError(where + "'" + key + "' is labelled already on line " +
                       std::to_string(it->second));
    labels.emplace(key, std::move(r));
  }
  if (f.bad()) throw InputError(path + ": read error");
  return labels;
}

void drawLanes(cv::Mat& img, const std::vector<LanePolyline>& lanes,
               const ground_truth::TusimpleRecord* label) {
  const int thick = std::max(1, int(std::lround(std::min(img.cols, img.rows) / 300.0)));
  if (label)  // the labels as white dots on their rows
    for (const auto& xs : label->lanes)
      for (size_t k = 0; k < xs.size(); ++k)
        if (xs[k] >= 0)
          cv::circle(img, {xs[k], label->h_samples[k]}, thick + 1, {255, 255, 255}, cv::FILLED,
                     cv::LINE_AA);
  for (const auto& l : lanes) {
    std::vector<cv::Point> pts;
    for (const auto& p : l) pts.emplace_back(int(std::lround(p.x)), int(std::lround(p.y)));
    cv::polylines(img, pts, false, {255, 160, 0}, thick + 1, cv::LINE_AA);
  }
}

LaneRun::LaneRun(const LaneMethod& method, const LaneDetectorEntry& detector, bool video,
                 std::optional<LaneLabels> labels)
    : method_(method),
      entry_(detector),
      detector_(detector.make()),
      // Tracking needs a sequence: on independent images the method's detector runs alone.
      tracker_(video && method.make_tracker ? method.make_tracker() : nullptr),
      labels_(std::move(labels)) {}

LaneFrame LaneRun::detect(const cv::Mat& img) {
  LaneFrame lf;
  const auto t0 = Clock::now();
  cv::Mat small;
  cv::resize(img, small, kLaneFrame, 0, 0,
             img.cols > kLaneFrame.width ? cv::INTER_AREA : cv::INTER_LINEAR);
  const pipeline::LaneResult r = detector_->detect(small);
  std::vector<std::vector<cv::Point2d>> lines;
  if (tracker_) {
    std::vector<pipeline::TrackedLane> tracks = tracker_->update(r.lanes);
    if (method_.report == TrackReport::kReported) tracks = pipeline::reportedTracks(tracks);
    lines = pipeline::trackedLanePolylines(tracks, r, kLaneFrame);
  } else {
    lines = r.polylines;
  }
  for (const auto& l : lines)
    if (l.size() >= 2) lf.polylines.push_back(toInputPixels(l, img.size()));
  lf.ms = msSince(t0);
  return lf;
}

const ground_truth::TusimpleRecord* LaneRun::record(const std::string& raw_file, cv::Size size,
                                                    const LaneFrame& lanes) {
  ms_.push_back(lanes.ms);
  if (std::abs(double(size.width) * pipeline::kFrameHeight -
               double(size.height) * pipeline::kFrameWidth) >
      0.01 * double(size.height) * pipeline::kFrameWidth)
    ++frames_not_16_9_;
  const std::vector<int> h_samples = laneHSamples(size.height);
  const std::vector<TusimpleLane> xs =
      ground_truth::tusimpleLanes(lanes.polylines, h_samples, size.width);
  lanes_ += long(xs.size());
  frames_with_lanes_ += xs.empty() ? 0 : 1;
  lines_.push_back(
      ground_truth::tusimpleJsonLine(xs, h_samples, raw_file, std::round(lanes.ms * 1e3) / 1e3));
  if (!labels_) return nullptr;
  const auto it = labels_->find(raw_file);
  if (it == labels_->end()) return nullptr;
  const ground_truth::TusimpleRecord& label = it->second;
  labels_used_.insert(raw_file);
  const std::vector<TusimpleLane> pred =
      label.h_samples == h_samples
          ? xs
          : ground_truth::tusimpleLanes(lanes.polylines, label.h_samples, size.width);
  // Run time is not penalised: the score must not depend on the machine's load.
  tusimple_.add(ground_truth::scoreTusimple(pred, label.lanes, label.h_samples, size.width));
  std::vector<LanePolyline> gt_lines;
  for (const auto& l : label.lanes) {
    LanePolyline p = labelPolyline(l, label.h_samples);
    if (p.size() >= 2) gt_lines.push_back(std::move(p));
  }
  culane_.add(ground_truth::scoreCulane(lanes.polylines, gt_lines, size));
  return &label;
}

void LaneRun::finish(Progress& progress, const std::string& lane_gt_file) {
  if (!labels_) return;
  // A labelled frame that was not read scores as one without lanes (TuSimple counts it).
  for (const auto& [key, rec] : *labels_)
    if (!labels_used_.count(key)) {
      labels_missing_.push_back(key);
      tusimple_.add(ground_truth::scoreTusimple({}, rec.lanes, rec.h_samples,
                                                ground_truth::TusimpleParams::kTusimpleWidthPx));
      long gt_n = 0;
      for (const auto& l : rec.lanes) gt_n += labelPolyline(l, rec.h_samples).size() >= 2;
      ground_truth::CulaneFrameScore none;
      none.fn = int(gt_n);
      culane_.add(none);
    }
  if (!labels_missing_.empty())
    warn(progress, lane_gt_file + " labels " + std::to_string(labels_missing_.size()) +
                       " frame(s) that were not read (e.g. " + labels_missing_.front() +
                       "); they count as frames without lanes");
}

Json LaneRun::json(long read, const std::string& lane_gt_file) const {
  Json lj;
  lj["method"] = method_.name;
  lj["detector"] = detectorText(entry_) + " on the frame resized to " +
                   std::to_string(pipeline::kFrameWidth) + "x" +
                   std::to_string(pipeline::kFrameHeight);
  lj["tracker"] = tracker_ ? Json(tracker_->name()) : Json();
  lj["file"] = "lanes.tusimple.jsonl";
  lj["lanes"] = lanes_;
  lj["frames_with_lanes"] = frames_with_lanes_;
  lj["lanes_per_frame"] = num(ratio(lanes_, read));
  lj["frames_not_16_9"] = frames_not_16_9_;  // resized all the same, so stretched
  lj["ms_per_frame"] = {{"median", num(percentile(ms_, 0.5))}, {"p95", num(percentile(ms_, 0.95))}};
  if (!labels_) return lj;
  lj["evaluation"] = {{"lane_gt_file", lane_gt_file},
                      {"frames", tusimple_.frames},
                      {"frames_missing", labels_missing_.size()},
                      {"missing", labels_missing_},
                      {"tusimple",
                       {{"accuracy", num(tusimple_.accuracy())},
                        {"fp", num(tusimple_.fp())},
                        {"fn", num(tusimple_.fn())}}},
                      {"culane",
                       {{"tp", culane_.tp},
                        {"fp", culane_.fp},
                        {"fn", culane_.fn},
                        {"precision", num(culane_.precision())},
                        {"recall", num(culane_.recall())},
                        {"f1", num(culane_.f1())}}}};
  return lj;
}

void LaneRun::print(std::ostream& os, long read, const std::string& unit,
                    const std::string& lane_gt_file) const {
  os << "lanes: " << lanes_ << " in " << read << " " << unit << (read == 1 ? "" : "s") << " ("
     << frames_with_lanes_ << " with any), " << std::fixed << std::setprecision(1)
     << percentile(ms_, 0.5) << " ms per " << unit << " (median)";
  if (!labels_) return;
  os << "; against " << lane_gt_file << " (" << tusimple_.frames << " labelled frames, "
     << labels_missing_.size() << " missing): TuSimple accuracy " << score(tusimple_.accuracy())
     << " fp " << score(tusimple_.fp()) << " fn " << score(tusimple_.fn()) << ", CULane precision "
     << score(culane_.precision()) << " recall " << score(culane_.recall()) << " F1 "
     << score(culane_.f1());
}

std::string LaneRun::jsonLines() const {
  std::string text;
  for (const auto& l : lines_) text += l + "\n";
  return text;
}

}  // namespace ades::harness::detect_impl
