#include "run_outputs.hpp"

#include <algorithm>
#include <cstdio>

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "ades/ground_truth/lane_metrics.hpp"
#include "ades/harness/sign_training.hpp"
#include "ades/pipeline/frame.hpp"
#include "ades/sim/sign_catalog.hpp"
#include "ades/sim/world.hpp"

namespace fs = std::filesystem;

namespace ades::harness {

namespace {

nlohmann::json groundTruthJson(const SceneFrame& f) {
  nlohmann::json lj = nlohmann::json::array(), fj = nlohmann::json::array(),
                 sj = nlohmann::json::array();
  for (const auto& g : f.lanes)
    lj.push_back({{"id", g.boundary_id},
                  {"type", sim::toString(g.type)},
                  {"colour", g.colour},
                  {"r", g.line.r},
                  {"theta_deg", g.line.theta_deg},
                  {"visible_fraction", g.visible_fraction},
                  {"bounds_ego", g.bounds_ego}});
  for (const auto& g : f.lanes_full) {
    double top = g.full_polyline.front().y;
    for (const auto& q : g.full_polyline) top = std::min(top, q.y);
    fj.push_back({{"id", g.boundary_id},
                  {"in_roi", g.in_roi},
                  {"rows", g.full_rows},
                  {"top_row", top},
                  {"bounds_ego", g.bounds_ego}});
  }
  for (const auto& g : f.signs) {
    const sim::SignClass* c = sim::findSignClass(g.class_id);
    sj.push_back({{"instance", g.instance_id},
                  {"class_id", g.class_id},
                  {"class", c ? c->key : std::string()},
                  {"shape", sim::toString(g.shape)},
                  {"bbox", {g.bbox.x, g.bbox.y, g.bbox.width, g.bbox.height}},
                  {"centre", {g.centre.x, g.centre.y}},
                  {"diameter_px", g.diameter_px},
                  {"distance_m", g.distance_m},
                  {"visible_fraction", g.visible_fraction},
                  {"counted", g.counted}});
  }
  return {{"frame", f.index},
          {"time_s", f.pose.time_s},
          {"lanes", lj},
          {"lanes_full", fj},
          {"signs", sj}};
}

nlohmann::json detectionsJson(const std::vector<pipeline::SignDetection>& d,
                              const ground_truth::SignFrameScore& score) {
  nlohmann::json out = nlohmann::json::array();
  for (size_t i = 0; i < d.size(); ++i) {
    const char* outcome = "dont_care";
    if (score.outcomes[i] == ground_truth::DetectionOutcome::kTruePositive) outcome = "tp";
    if (score.outcomes[i] == ground_truth::DetectionOutcome::kFalsePositive) outcome = "fp";
    out.push_back({{"bbox", {d[i].bbox.x, d[i].bbox.y, d[i].bbox.width, d[i].bbox.height}},
                   {"shape", pipeline::toString(d[i].shape)},
                   {"fitness", d[i].fitness},
                   {"symmetry_score", d[i].symmetry_score},
                   {"track_id", d[i].track_id},
                   {"outcome", outcome}});
    if (d[i].class_id >= 0) {
      const sim::SignClass* c = sim::findSignClass(d[i].class_id);
      out.back()["class_id"] = d[i].class_id;
      out.back()["class"] = c ? c->key : std::string();
      out.back()["class_score"] = d[i].class_score;
    }
  }
  return out;
}

long countOutcome(const ground_truth::SignFrameScore& s, bool tp) {
  const auto want = tp ? ground_truth::DetectionOutcome::kTruePositive
                       : ground_truth::DetectionOutcome::kFalsePositive;
  return std::count(s.outcomes.begin(), s.outcomes.end(), want);
}

// The full-lane truth dark green, the ROI truth (the thesis') over it in green.
void drawGroundTruth(cv::Mat& img, const SceneFrame& f, int roi_top) {
  cv::line(img, {0, roi_top}, {img.cols - 1, roi_top}, {128, 128, 128}, 1);
  const auto draw = [&](const std::vector<cv::Point2d>& line, const cv::Scalar& colour) {
    std::vector<cv::Point> pts;
    for (const auto& q : line) pts.emplace_back(cvRound(q.x), cvRound(q.y));
    cv::polylines(img, pts, false, colour, 1, cv::LINE_AA);
  };
  for (const auto& g : f.lanes_full) draw(g.full_polyline, {0, 128, 0});
  for (const auto& g : f.lanes) draw(g.image_polyline, {0, 255, 0});
  for (const auto& g : f.signs) {
    const cv::Scalar colour = g.counted ? cv::Scalar(0, 255, 255) : cv::Scalar(0, 140, 255);
    cv::rectangle(img, cv::Rect(g.bbox), colour, 1);
  }
}

void drawDetections(cv::Mat& img, const std::vector<pipeline::SignDetection>& d,
                    const ground_truth::SignFrameScore& score) {
  for (size_t i = 0; i < d.size(); ++i) {
    const bool fp = score.outcomes[i] == ground_truth::DetectionOutcome::kFalsePositive;
    const cv::Scalar colour = fp ? cv::Scalar(0, 0, 255) : cv::Scalar(255, 0, 255);
    const cv::Rect r(d[i].bbox);
    cv::rectangle(img, r, colour, 1);
    char label[64];
    const sim::SignClass* c = d[i].class_id >= 0 ? sim::findSignClass(d[i].class_id) : nullptr;
    std::snprintf(label, sizeof label, "%c%d %s",
                  d[i].shape == pipeline::SignShape::kCircle ? 'C' : 'T', d[i].track_id,
                  c ? c->key.c_str() : "");
    cv::putText(img, label, {r.x, std::max(8, r.y - 2)}, cv::FONT_HERSHEY_SIMPLEX, 0.3, colour, 1,
                cv::LINE_AA);
  }
}

// Lane colours in the video (BGR): the shipped method red and thick, the thesis' MHT orange,
// the classical Hough blue, anything else light grey.
cv::Scalar laneColour(const std::string& name) {
  if (name == kShippedLaneMethod) return {0, 0, 255};
  if (name == kThesisMht) return {0, 165, 255};
  if (name == kThesisClassical) return {255, 128, 0};
  return {200, 200, 200};
}

// False colours for an ID buffer: road black, scenery grey, vehicles and signs hashed.
cv::Mat colourIds(const cv::Mat& ids) {
  cv::Mat out(ids.size(), CV_8UC3, cv::Scalar(0, 0, 0));
  for (int y = 0; y < ids.rows; ++y) {
    const int* in = ids.ptr<int>(y);
    cv::Vec3b* o = out.ptr<cv::Vec3b>(y);
    for (int x = 0; x < ids.cols; ++x) {
      const int id = in[x];
      if (id == 0) continue;
      if (id == sim::kIdScenery) {
        o[x] = {90, 90, 90};
        continue;
      }
      const unsigned h = static_cast<unsigned>(id) * 2654435761u;
      o[x] = {static_cast<uchar>(64 + (h >> 8) % 192), static_cast<uchar>(64 + (h >> 16) % 192),
              static_cast<uchar>(64 + (h >> 24) % 192)};
    }
  }
  return out;
}

void writeInspectionPngs(const fs::path& dir, const SceneFrame& f, int roi_top) {
  char name[64];
  std::snprintf(name, sizeof name, "%05ld", f.index);
  writePngAtomically(dir / (std::string("frame_") + name + ".png"), f.bgr);
  writePngAtomically(dir / (std::string("ids_") + name + ".png"), colourIds(f.ids));
  cv::Mat vis = f.bgr.clone();
  drawGroundTruth(vis, f, roi_top);
  writePngAtomically(dir / (std::string("gt_") + name + ".png"), vis);
}

// confusion_{circle,triangle}.{csv,png}: rows in the model's class order.
void writeConfusion(const pipeline::SignClassificationModel& model,
                    const ground_truth::ClassificationAccumulator& acc, const fs::path& dir) {
  std::map<int, std::string> keys;
  for (const auto& c : sim::signCatalog()) keys[c.id] = c.key;
  for (const auto shape : {pipeline::SignShape::kCircle, pipeline::SignShape::kTriangle}) {
    if (!model.has(shape)) continue;
    const auto& ids = model.part(shape).class_ids;
    const std::string stem = std::string("confusion_") + pipeline::toString(shape);
    const auto& m = acc.confusion(shape);
    writeFileAtomically(dir / (stem + ".csv"), ground_truth::confusionCsv(m, ids, keys));
    writePngAtomically(dir / (stem + ".png"), renderConfusionImage(m, ids, keys));
  }
}

std::string csvHeader(const MethodSelection& methods) {
  std::string h =
      "frame,time_s,x_m,y_m,z_m,heading_rad,speed_mps,lane_id,lane_index,lateral_offset_m,"
      "gt_lanes,gt_ego_lanes";
  for (const auto& m : methods.lanes)
    h += "," + m + "_detections," + m + "_tp," + m + "_fn," + m + "_fp";
  h += ",vehicles,signs_in_view,signs_counted";
  for (const auto& d : methods.signs) h += "," + d + "_detections," + d + "_tp," + d + "_fp";
  return h + ",alpha\n";
}

}  // namespace

RunOutputs::RunOutputs(const sim::Scenario& sc, const RunOptions& opt,
                       const MethodSelection& methods, double time0_s)
    : sc_(sc),
      opt_(opt),
      h_samples_(ground_truth::tusimpleFullHSamples(sc.camera.height)),
      roi_top_(sc.camera.height - pipeline::kLaneRoiRows),
      time0_s_(time0_s) {
  if (!opt.png_dir.empty()) fs::create_directories(opt.png_dir);
  if (opt.write_outputs || opt.write_video) {
    dir_ = opt.out_dir.empty() ? fs::path("out") / sc.name : fs::path(opt.out_dir);
    fs::create_directories(dir_);
  }
  if (opt.write_video)
    video_ = std::make_unique<AtomicVideoWriter>(dir_ / "video.mp4", pipeline::kFrameRateHz,
                                                 cv::Size(sc.camera.width, sc.camera.height));
  csv_ << std::setprecision(10) << csvHeader(methods);
}

void RunOutputs::addCsvRow(const SceneFrame& f, const std::vector<LaneMethodOutput>& lanes,
                           const std::vector<LaneFrameScores>& scores,
                           const std::vector<SignRun>& signs) {
  const sim::VehiclePose& p = f.pose;
  const long ego_lanes =
      std::count_if(f.lanes.begin(), f.lanes.end(), [](const auto& g) { return g.bounds_ego; });
  const long counted =
      std::count_if(f.signs.begin(), f.signs.end(), [](const auto& g) { return g.counted; });
  csv_ << f.index << ',' << p.time_s << ',' << p.x_m << ',' << p.y_m << ',' << p.z_m << ','
       << p.heading_rad << ',' << p.speed_mps << ',' << p.lane_id << ',' << p.lane_index << ','
       << p.lateral_offset_m << ',' << f.lanes.size() << ',' << ego_lanes;
  for (size_t i = 0; i < lanes.size(); ++i)
    csv_ << ',' << lanes[i].lines.size() << ',' << scores[i].thesis.tp << ',' << scores[i].thesis.fn
         << ',' << scores[i].thesis.fp;
  csv_ << ',' << f.vehicles << ',' << f.signs.size() << ',' << counted;
  for (const SignRun& s : signs)
    csv_ << ',' << s.result.signs.size() << ',' << countOutcome(s.score, true) << ','
         << countOutcome(s.score, false);
  csv_ << ',';
  if (!signs.empty()) csv_ << signs.front().result.alpha;
  csv_ << '\n';
}

void RunOutputs::addVideoFrame(const SceneFrame& f, const std::vector<LaneMethodOutput>& lanes,
                               const std::vector<SignRun>& signs) {
  cv::Mat vis = f.bgr.clone();
  drawGroundTruth(vis, f, roi_top_);
  for (const SignRun& s : signs)
    if (s.entry->name == "ga") drawDetections(vis, s.result.signs, s.score);
  std::string legend =
      "green/yellow: ground truth (dark green: full lanes)  magenta: GA signs (red: FP)";
  for (const LaneMethodOutput& m : lanes) {
    const cv::Scalar colour = laneColour(m.method->name);
    const int thickness = m.method->name == kShippedLaneMethod ? 2 : 1;
    for (const auto& line : m.polylines) {
      std::vector<cv::Point> pts;
      for (const auto& q : line) pts.emplace_back(cvRound(q.x), cvRound(q.y));
      cv::polylines(vis, pts, false, colour, thickness, cv::LINE_AA);
    }
  }
  char text[160];
  std::snprintf(text, sizeof text, "%s  t=%.2fs  GT lanes %zu  signs %zu", sc_.name.c_str(),
                f.pose.time_s - time0_s_, f.lanes.size(), f.signs.size());
  for (const auto& [str, y] : {std::pair<std::string, int>{text, 16}, {legend, 32}}) {
    cv::putText(vis, str, {6, y}, cv::FONT_HERSHEY_SIMPLEX, 0.35, {0, 0, 0}, 3, cv::LINE_AA);
    cv::putText(vis, str, {6, y}, cv::FONT_HERSHEY_SIMPLEX, 0.35, {255, 255, 255}, 1, cv::LINE_AA);
  }
  int y = 48;
  for (const LaneMethodOutput& m : lanes) {
    cv::putText(vis, m.method->name, {6, y}, cv::FONT_HERSHEY_SIMPLEX, 0.35,
                laneColour(m.method->name), 1, cv::LINE_AA);
    y += 12;
  }
  video_->write(vis);
}

void RunOutputs::addFrame(const SceneFrame& f, const std::vector<LaneMethodOutput>& lanes,
                          const std::vector<LaneFrameScores>& scores,
                          const std::vector<std::vector<int>>& gt_x,
                          const std::vector<SignRun>& signs) {
  if (opt_.write_outputs) {
    addCsvRow(f, lanes, scores, signs);
    gt_lines_ << groundTruthJson(f).dump() << '\n';
    nlohmann::json dj = {{"frame", f.index}};
    for (const SignRun& s : signs) {
      if (s.entry->name == "ga") {
        dj["l_mean"] = s.result.l_mean;
        dj["alpha"] = s.result.alpha;
        dj["beta"] = s.result.beta;
      }
      dj[s.entry->name] = detectionsJson(s.result.signs, s.score);
    }
    det_lines_ << dj.dump() << '\n';
    char raw_file[32];
    std::snprintf(raw_file, sizeof raw_file, "frame_%05ld.png", f.index);
    tusimple_["gt"] << ground_truth::tusimpleJsonLine(gt_x, h_samples_, raw_file) << '\n';
    for (size_t i = 0; i < lanes.size(); ++i)
      tusimple_[lanes[i].method->name]
          << ground_truth::tusimpleJsonLine(scores[i].tusimple_x, h_samples_, raw_file, lanes[i].ms)
          << '\n';
  }
  if (!opt_.png_dir.empty() && f.index % std::max(1L, opt_.png_every) == 0)
    writeInspectionPngs(opt_.png_dir, f, roi_top_);
  if (video_) addVideoFrame(f, lanes, signs);
}

void RunOutputs::commit(const RunResult& r, const pipeline::SignClassificationModel* model) {
  if (video_) video_->commit();
  video_.reset();
  if (!opt_.write_outputs) return;
  writeFileAtomically(dir_ / "frames.csv", csv_.str());
  writeFileAtomically(dir_ / "ground_truth.jsonl", gt_lines_.str());
  writeFileAtomically(dir_ / "detections.jsonl", det_lines_.str());
  for (const auto& [key, text] : tusimple_)
    writeFileAtomically(dir_ / ("tusimple_" + key + ".jsonl"), text.str());
  if (model) writeConfusion(*model, r.classification, dir_);
  writeFileAtomically(dir_ / "metrics.json", r.metrics_json);
}

}  // namespace ades::harness
