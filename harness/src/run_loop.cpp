#include "ades/harness/run_loop.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "ades/ground_truth/lane_ground_truth.hpp"
#include "ades/ground_truth/sign_ground_truth.hpp"
#include "ades/harness/scenario_world.hpp"
#include "ades/harness/sign_training.hpp"
#include "ades/pipeline/lane_detection.hpp"
#include "ades/pipeline/lane_peers.hpp"
#include "ades/pipeline/lane_tracking.hpp"
#include "ades/sim/sign_catalog.hpp"
#include "atomic_write.hpp"

namespace fs = std::filesystem;

namespace ades::harness {
namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

StageTiming summarize(std::vector<double> v) {
  StageTiming t;
  if (v.empty()) return t;
  std::sort(v.begin(), v.end());
  auto at = [&](double q) {
    const double idx = q * (v.size() - 1);
    const size_t lo = static_cast<size_t>(std::floor(idx)), hi = std::min(lo + 1, v.size() - 1);
    return v[lo] + (v[hi] - v[lo]) * (idx - lo);
  };
  t.median_ms = at(0.5);
  t.p95_ms = at(0.95);
  return t;
}

void writeAtomically(const fs::path& final_path, const std::string& text) {
  writeFileAtomically(final_path, text);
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
    writeAtomically(dir / (stem + ".csv"), ground_truth::confusionCsv(m, ids, keys));
    writePngAtomically(dir / (stem + ".png"), renderConfusionImage(m, ids, keys));
  }
}

nlohmann::json rate(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
}

nlohmann::json shapeJson(const ground_truth::SignShapeTotals& t) {
  return {{"gt", t.gt},
          {"tp", t.tp},
          {"fn", t.fn},
          {"fp", t.fp},
          {"tpr", rate(t.tpr())},
          {"miss_rate", rate(t.missRate())},
          {"fp_per_frame", rate(t.fpPerFrame())},
          {"precision", rate(t.precision())}};
}

nlohmann::json trackJson(const ground_truth::SignTrackTotals& t) {
  return {{"gt", t.gt}, {"detected", t.detected}, {"tpr", rate(t.tpr())}};
}

nlohmann::json signsJson(const ground_truth::SignScoreAccumulator& a) {
  using pipeline::SignShape;
  const auto c = a.frames(SignShape::kCircle), t = a.frames(SignShape::kTriangle);
  const double fpf = c.frames > 0 ? double(c.fp + t.fp) / c.frames : NAN;
  return {{"fp_per_frame", rate(fpf)},
          {"circle", shapeJson(c)},
          {"triangle", shapeJson(a.frames(SignShape::kTriangle))},
          {"tracks",
           {{"circle", trackJson(a.tracks(SignShape::kCircle))},
            {"triangle", trackJson(a.tracks(SignShape::kTriangle))},
            {"false_tracks", a.falseTracks()}}}};
}

// Tables 5.3/5.4 on properly detected signs, Table 5.5 (system) on every target view.
nlohmann::json classificationJson(const RunResult& r) {
  auto part = [](const ground_truth::ClassificationTotals& t) {
    return nlohmann::json{{"n", t.n},
                          {"correct", t.correct},
                          {"unknown", t.unknown},
                          {"error_rate", rate(t.errorRate())},
                          {"system_views", t.system_gt},
                          {"system_error_rate", rate(t.systemErrorRate())}};
  };
  const auto& a = r.classification;
  return {{"circle", part(a.totals(pipeline::SignShape::kCircle))},
          {"triangle", part(a.totals(pipeline::SignShape::kTriangle))},
          {"overall", part(a.overall())},
          {"model", r.classification_model}};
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

nlohmann::json tusimpleJson(const ground_truth::TusimpleTotals& t) {
  return {{"accuracy", rate(t.accuracy())}, {"fp", rate(t.fp())}, {"fn", rate(t.fn())}};
}

constexpr const char* kTrackedMethod = "mht_robust_hmm";

nlohmann::json lateralJson(const LaneMethodTotals& t) {
  auto one = [](const std::vector<double>& v) {
    const ground_truth::AbsErrorSummary s = ground_truth::summarizeAbsErrors(v);
    return nlohmann::json{{"median", rate(s.median)}, {"p95", rate(s.p95)}, {"n", s.n}};
  };
  return {{"10m", one(t.lateral_10m)}, {"20m", one(t.lateral_20m)}};
}

nlohmann::json culaneJson(const ground_truth::CulaneTotals& t) {
  return {{"precision", rate(t.precision())}, {"recall", rate(t.recall())}, {"f1", rate(t.f1())}};
}

// Adds each track's change since the previous frame (ids persist across frames).
void addJitter(const std::vector<pipeline::TrackedLane>& tracks,
               std::map<int, pipeline::PolarLine>& last, LaneJitterTotals& j) {
  std::map<int, pipeline::PolarLine> now;
  for (const auto& tl : tracks) {
    const auto it = last.find(tl.id);
    if (it != last.end()) {
      const pipeline::PolarDelta d = pipeline::polarDelta(it->second, tl.line);
      j.sum_dr_px += d.dr_px;
      j.sum_dtheta_deg += d.dtheta_deg;
      ++j.pairs;
    }
    now[tl.id] = tl.line;
  }
  last = std::move(now);
}

nlohmann::json laneJson(const ground_truth::LaneScoreTotals& t) {
  return {{"tp", t.tp},
          {"fn", t.fn},
          {"fp", t.fp},
          {"recall", rate(t.recall())},
          {"precision", rate(t.precision())},
          {"f1", rate(t.f1())}};
}

void drawLine(cv::Mat& img, const pipeline::PolarLine& l, const pipeline::PolarFrame& f, int top,
              const cv::Scalar& colour, int thickness) {
  cv::Point2d a, b;
  if (pipeline::clipToRows(l, f, top, img.rows - 1, img.cols, a, b))
    cv::line(img, a, b, colour, thickness, cv::LINE_AA);
}

nlohmann::json groundTruthJson(long k, double time_s,
                               const std::vector<ground_truth::LaneBoundaryGt>& lanes,
                               const std::vector<ground_truth::SignGt>& signs) {
  nlohmann::json lj = nlohmann::json::array(), sj = nlohmann::json::array();
  for (const auto& g : lanes)
    lj.push_back({{"id", g.boundary_id},
                  {"type", sim::toString(g.type)},
                  {"colour", g.colour},
                  {"r", g.line.r},
                  {"theta_deg", g.line.theta_deg},
                  {"visible_fraction", g.visible_fraction},
                  {"bounds_ego", g.bounds_ego}});
  for (const auto& g : signs) {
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
  return {{"frame", k}, {"time_s", time_s}, {"lanes", lj}, {"signs", sj}};
}

long countOutcome(const ground_truth::SignFrameScore& s, bool tp) {
  const auto want = tp ? ground_truth::DetectionOutcome::kTruePositive
                       : ground_truth::DetectionOutcome::kFalsePositive;
  return std::count(s.outcomes.begin(), s.outcomes.end(), want);
}

void drawSignBoxes(cv::Mat& img, const std::vector<ground_truth::SignGt>& signs) {
  for (const auto& g : signs) {
    const cv::Scalar colour = g.counted ? cv::Scalar(0, 255, 255) : cv::Scalar(0, 140, 255);
    cv::rectangle(img, cv::Rect(g.bbox), colour, 1);
  }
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

void writePng(const fs::path& path, const cv::Mat& img) {
  writePngAtomically(path, img);
}

void writeInspectionPngs(const std::string& dir, long k, const cv::Mat& frame, const cv::Mat& ids,
                         const std::vector<ground_truth::LaneBoundaryGt>& lanes,
                         const std::vector<ground_truth::SignGt>& signs, int roi_top) {
  char name[64];
  std::snprintf(name, sizeof name, "%05ld", k);
  const fs::path d(dir);
  writePng(d / (std::string("frame_") + name + ".png"), frame);
  writePng(d / (std::string("ids_") + name + ".png"), colourIds(ids));
  cv::Mat vis = frame.clone();
  cv::line(vis, {0, roi_top}, {vis.cols - 1, roi_top}, {128, 128, 128}, 1);
  for (const auto& g : lanes) {
    std::vector<cv::Point> pts;
    for (const auto& q : g.image_polyline) pts.emplace_back(cvRound(q.x), cvRound(q.y));
    cv::polylines(vis, pts, false, {0, 255, 0}, 1, cv::LINE_AA);
  }
  drawSignBoxes(vis, signs);
  writePng(d / (std::string("gt_") + name + ".png"), vis);
}

struct Progress {
  bool enabled, tty;
  long total;
  Clock::time_point start = Clock::now(), last = start;
  int last_decile = -1;
  long last_done = -1;
  void update(const std::string& name, long done, bool final = false) {
    if (!enabled) return;
    const auto now = Clock::now();
    const double el = std::chrono::duration<double>(now - start).count();
    const double fps = el > 0 ? done / el : 0.0;
    const int pct = total > 0 ? static_cast<int>(100 * done / total) : 100;
    if (tty) {
      if (!final && now - last < std::chrono::milliseconds(250)) return;
      last = now;
      std::fprintf(stderr, "\r[ades] %s: frame %ld/%ld (%3d%%) %6.1f fps", name.c_str(), done,
                   total, pct, fps);
      if (final) std::fputc('\n', stderr);
    } else {
      const int decile = pct / 10;
      if (decile == last_decile && (!final || done == last_done)) return;
      last_done = done;
      last_decile = decile;
      std::fprintf(stderr, "[ades] %s: frame %ld/%ld (%d%%) %.1f fps\n", name.c_str(), done, total,
                   pct, fps);
    }
    std::fflush(stderr);
  }
};

const char* const kStages[] = {"sim",
                               "render",
                               "render_ids",
                               "effects",
                               "ground_truth",
                               "lanes_mht",
                               "lanes_mht_adaptive",
                               "lanes_mht_robust",
                               "lanes_tracking_robust",
                               "lanes_classical",
                               "lanes_houghp",
                               "lanes_udacity",
                               "lanes_tracking",
                               "lanes_metrics",
                               "sign_detection",
                               "sign_detection_peer",
                               "sign_classification",
                               "score",
                               "total"};

nlohmann::json metricsJson(const RunResult& res, const sim::Scenario& sc) {
  nlohmann::json m;
  m["scenario"] = sc.name;
  m["frames"] = res.frames;
  m["frames_planned"] = res.frames_planned;
  m["ended_early"] = res.ended_early;
  m["seed"] = sc.seed;
  nlohmann::json methods = nlohmann::json::object();
  for (const char* name : {"mht", "classical", "houghp", "udacity", "mht_hmm", "mht_adaptive",
                           "mht_robust", "mht_robust_hmm"}) {
    const auto it = res.lane_methods.find(name);
    const LaneMethodTotals t = it == res.lane_methods.end() ? LaneMethodTotals{} : it->second;
    methods[name] = {{"thesis", laneJson(t.thesis)},
                     {"tusimple", tusimpleJson(t.tusimple)},
                     {"culane", culaneJson(t.culane)},
                     {"lateral_error_m", lateralJson(t)}};
  }
  // The tracked output ADES ships: the MHT with this project's options, then the HMM.
  const auto hmm = res.lane_methods.find(kTrackedMethod);
  const LaneMethodTotals tracked = hmm == res.lane_methods.end() ? LaneMethodTotals{} : hmm->second;
  m["lanes"] = {
      {"mht", laneJson(res.mht)},
      {"classical", laneJson(res.classical)},
      {"tracked_method", kTrackedMethod},
      {"tracked", laneJson(tracked.thesis)},
      {"tusimple", tusimpleJson(tracked.tusimple)},
      {"culane", culaneJson(tracked.culane)},
      {"lateral_error_m", lateralJson(tracked)},
      {"jitter",
       {{"hmm",
         {{"r_px", rate(res.jitter_hmm.drPx())}, {"theta_deg", rate(res.jitter_hmm.dthetaDeg())}}},
        {"hmm_adaptive",
         {{"r_px", rate(res.jitter_hmm_adaptive.drPx())},
          {"theta_deg", rate(res.jitter_hmm_adaptive.dthetaDeg())}}},
        {"none",
         {{"r_px", rate(res.jitter_none.drPx())},
          {"theta_deg", rate(res.jitter_none.dthetaDeg())}}}}},
      {"methods", methods},
      {"gt_boundaries", res.gt_boundaries}};
  m["signs_gt"] = {{"placed", res.signs_placed},
                   {"views", res.sign_views},
                   {"views_counted", res.sign_views_counted}};
  m["signs"] = signsJson(res.signs);
  m["signs_peer"] = signsJson(res.signs_peer);
  m["classification"] = classificationJson(res);
  nlohmann::json tj = nlohmann::json::object();
  for (const char* k : kStages) {
    const auto it = res.timing.find(k);
    const StageTiming t = it == res.timing.end() ? StageTiming{} : it->second;
    tj[k] = {{"median", t.median_ms}, {"p95", t.p95_ms}};
  }
  m["timing_ms"] = tj;
  m["loop_fps"] = res.loop_fps;
  return m;
}

const nlohmann::json* lookup(const nlohmann::json& j, const std::string& dotted) {
  const nlohmann::json* cur = &j;
  size_t start = 0;
  while (start <= dotted.size()) {
    const size_t dot = std::min(dotted.find('.', start), dotted.size());
    const std::string key = dotted.substr(start, dot - start);
    if (!cur->is_object() || !cur->contains(key)) return nullptr;
    cur = &(*cur)[key];
    start = dot + 1;
  }
  return cur;
}

void listNumbers(const nlohmann::json& j, const std::string& prefix,
                 std::vector<std::string>& out) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string path = prefix.empty() ? it.key() : prefix + "." + it.key();
    if (it->is_object())
      listNumbers(*it, path, out);
    else if (it->is_number() || it->is_null())
      out.push_back(path);
  }
}

}  // namespace

RunResult runScenario(const sim::Scenario& sc, const RunOptions& opt) {
  RunResult res;
  res.scenario = sc.name;
  if (opt.sign_model)
    res.classification_model = opt.sign_model_path + " (" + opt.sign_model->name() + ")";
  const double dt = 1.0 / pipeline::kFrameRateHz;
  res.frames_planned = static_cast<long>(std::floor(sc.duration_s / dt + 1e-9));
  if (opt.max_frames >= 0) res.frames_planned = std::min(res.frames_planned, opt.max_frames);

  ScenarioWorld world(sc);
  res.signs_placed = static_cast<long>(world.signs().size());
  const sim::RoadNetwork& net = world.network();
  const sim::PinholeCamera& camera = world.camera();
  auto mht = pipeline::makeMhtDetector();
  pipeline::MhtParams adaptive_params;
  adaptive_params.remap.adaptive = true;
  auto mht_adaptive = pipeline::makeMhtDetector(adaptive_params);
  auto mht_robust = pipeline::makeMhtDetector(pipeline::robustMhtParams());
  auto robust_tracker = pipeline::makeHmmTracker();
  auto classical = pipeline::makeClassicalDetector();
  auto houghp = pipeline::makeHoughPDetector();
  auto udacity = pipeline::makeUdacityDetector();
  auto hmm_tracker = pipeline::makeHmmTracker();
  pipeline::HmmTrackerParams adaptive_hmm;
  adaptive_hmm.adaptive_emission = true;
  auto hmm_adaptive_tracker = pipeline::makeHmmTracker(adaptive_hmm);
  auto no_tracker = pipeline::makeNoTracker();
  std::map<int, pipeline::PolarLine> last_hmm, last_none, last_hmm_adaptive;
  const cv::Size frame_size(sc.camera.width, sc.camera.height);
  const std::vector<int> h_samples = ground_truth::tusimpleHSamples(sc.camera.height);
  auto sign_detector = pipeline::makeGaSignDetector(opt.sign_params, sc.seed);
  auto peer_detector = opt.sign_peer ? pipeline::makePeerSignDetector(opt.peer_params) : nullptr;
  const pipeline::PolarFrame ref = pipeline::thesisReference(sc.camera.width, sc.camera.height);
  const int roi_top = sc.camera.height - pipeline::kLaneRoiRows;

  if (!opt.png_dir.empty()) fs::create_directories(opt.png_dir);
  fs::path out_dir;
  fs::path video_tmp;
  cv::VideoWriter video;
  if (opt.write_outputs || opt.write_video) {
    out_dir = opt.out_dir.empty() ? fs::path("out") / sc.name : fs::path(opt.out_dir);
    fs::create_directories(out_dir);
    res.out_dir = out_dir.string();
  }
  if (opt.write_video) {
    video_tmp = out_dir / "video.partial.mp4";
    video.open(video_tmp.string(), cv::VideoWriter::fourcc('a', 'v', 'c', '1'),
               pipeline::kFrameRateHz, cv::Size(sc.camera.width, sc.camera.height));
    if (!video.isOpened())
      video.open(video_tmp.string(), cv::VideoWriter::fourcc('m', 'p', '4', 'v'),
                 pipeline::kFrameRateHz, cv::Size(sc.camera.width, sc.camera.height));
    if (!video.isOpened())
      throw std::runtime_error("cannot open a video writer for " + video_tmp.string());
  }

  std::ostringstream gt_lines;   // ground_truth.jsonl: one JSON object per frame
  std::ostringstream det_lines;  // detections.jsonl: the sign detectors' output per frame
  // tusimple_<key>.jsonl: TuSimple label ("gt") and submission (each lane method) lines
  std::map<std::string, std::ostringstream> tusimple_lines;
  std::ostringstream csv;
  csv << std::setprecision(10);
  csv << "frame,time_s,x_m,y_m,z_m,heading_rad,speed_mps,lane_id,lane_index,lateral_offset_m,"
         "gt_lanes,gt_ego_lanes,mht_detections,mht_tp,mht_fn,mht_fp,classical_detections,"
         "classical_tp,classical_fn,classical_fp,vehicles,signs_in_view,signs_counted,"
         "sign_detections,sign_tp,sign_fp,peer_detections,peer_tp,peer_fp,alpha\n";

  std::map<std::string, std::vector<double>> times;
  for (const char* k : kStages) times[k].reserve(res.frames_planned);
  Progress progress{opt.progress, static_cast<bool>(isatty(STDERR_FILENO)), res.frames_planned};
  cv::Mat frame, ids;
  double loop_ms = 0.0;
  for (long k = 0; k < res.frames_planned; ++k) {
    const auto t_start = Clock::now();
    auto t = t_start;
    if (!world.advanceTo(k)) {
      res.ended_early = true;
      break;
    }
    const sim::VehiclePose& pose = world.egoPose();
    const auto& vehicles = world.vehicles();
    times["sim"].push_back(msSince(t));

    t = Clock::now();
    world.renderColour(frame);
    times["render"].push_back(msSince(t));

    t = Clock::now();
    world.renderIds(ids);
    times["render_ids"].push_back(msSince(t));

    t = Clock::now();
    world.applyEffects(frame);
    times["effects"].push_back(msSince(t));

    t = Clock::now();
    const auto gt = ground_truth::computeLaneGroundTruth(net, camera, pose, ids, sc.markings);
    const auto sign_gt = ground_truth::computeSignGroundTruth(world.signs(), camera, ids);
    times["ground_truth"].push_back(msSince(t));
    const long signs_counted =
        std::count_if(sign_gt.begin(), sign_gt.end(), [](const auto& g) { return g.counted; });
    res.sign_views += static_cast<long>(sign_gt.size());
    res.sign_views_counted += signs_counted;

    t = Clock::now();
    const pipeline::LaneResult rm = mht->detect(frame);
    times["lanes_mht"].push_back(msSince(t));
    t = Clock::now();
    const pipeline::LaneResult ra = mht_adaptive->detect(frame);
    times["lanes_mht_adaptive"].push_back(msSince(t));
    t = Clock::now();
    const pipeline::LaneResult rr = mht_robust->detect(frame);
    times["lanes_mht_robust"].push_back(msSince(t));
    t = Clock::now();
    const std::vector<pipeline::TrackedLane> tracked_robust =
        pipeline::reportedTracks(robust_tracker->update(rr.lanes));
    times["lanes_tracking_robust"].push_back(msSince(t));
    t = Clock::now();
    const pipeline::LaneResult rc = classical->detect(frame);
    times["lanes_classical"].push_back(msSince(t));
    t = Clock::now();
    const pipeline::LaneResult rh = houghp->detect(frame);
    times["lanes_houghp"].push_back(msSince(t));
    t = Clock::now();
    const pipeline::LaneResult ru = udacity->detect(frame);
    times["lanes_udacity"].push_back(msSince(t));
    t = Clock::now();
    const std::vector<pipeline::TrackedLane> tracked = hmm_tracker->update(rm.lanes);
    times["lanes_tracking"].push_back(msSince(t));
    const std::vector<pipeline::TrackedLane> untracked = no_tracker->update(rm.lanes);
    const std::vector<pipeline::TrackedLane> tracked_adaptive =
        hmm_adaptive_tracker->update(rm.lanes);
    addJitter(tracked, last_hmm, res.jitter_hmm);
    addJitter(untracked, last_none, res.jitter_none);
    addJitter(tracked_adaptive, last_hmm_adaptive, res.jitter_hmm_adaptive);

    t = Clock::now();
    pipeline::SignResult rs = sign_detector->detect(frame);
    times["sign_detection"].push_back(msSince(t));
    if (opt.sign_model) {
      t = Clock::now();
      opt.sign_model->classify(rs.signs);
      times["sign_classification"].push_back(msSince(t));
    }
    pipeline::SignResult rp;
    if (peer_detector) {
      t = Clock::now();
      rp = peer_detector->detect(frame);
      times["sign_detection_peer"].push_back(msSince(t));
    }

    t = Clock::now();
    const auto sm = ground_truth::scoreLanes(gt, rm.lanes);
    const auto scl = ground_truth::scoreLanes(gt, rc.lanes);
    res.mht.add(sm);
    res.classical.add(scl);

    // Issue 6: every lane method scored three ways on the same frames.
    t = Clock::now();
    {
      const std::vector<ground_truth::LanePolyline> gt_lanes =
          ground_truth::lanesFromGroundTruth(gt);
      const double ground_z = camera.position().z() - camera.params().mount_height_m;
      const auto gt_x = ground_truth::tusimpleLanes(gt_lanes, h_samples, frame_size.width);
      std::vector<pipeline::PolarLine> hmm_lines;
      for (const auto& tl : tracked) hmm_lines.push_back(tl.line);
      const auto hmm_polylines = pipeline::trackedLanePolylines(tracked, rm, frame_size);
      char raw_file[32];
      std::snprintf(raw_file, sizeof raw_file, "frame_%05ld.png", k);
      if (opt.write_outputs)
        tusimple_lines["gt"] << ground_truth::tusimpleJsonLine(gt_x, h_samples, raw_file) << '\n';
      auto score = [&](const char* name, const std::vector<pipeline::PolarLine>& lines,
                       const std::vector<std::vector<cv::Point2d>>& polylines, double ms) {
        LaneMethodTotals& m = res.lane_methods[name];
        m.thesis.add(ground_truth::scoreLanes(gt, lines));
        std::vector<ground_truth::LanePolyline> pred = polylines;
        pred.erase(
            std::remove_if(pred.begin(), pred.end(), [](const auto& l) { return l.size() < 2; }),
            pred.end());
        const auto pred_x = ground_truth::tusimpleLanes(pred, h_samples, frame_size.width);
        m.tusimple.add(ground_truth::scoreTusimple(pred_x, gt_x, h_samples, frame_size.width));
        const auto cu = ground_truth::scoreCulane(pred, gt_lanes, frame_size);
        m.culane.add(cu);
        // Lateral error of the ego lane's boundaries, on the pairs CULane matched.
        for (const auto& [gi, pi] : cu.matches) {
          if (!gt[gi].bounds_ego) continue;
          m.lateral_10m.push_back(
              ground_truth::lateralErrorMetres(gt_lanes[gi], pred[pi], 10.0, camera, ground_z));
          m.lateral_20m.push_back(
              ground_truth::lateralErrorMetres(gt_lanes[gi], pred[pi], 20.0, camera, ground_z));
        }
        if (opt.write_outputs)
          tusimple_lines[name] << ground_truth::tusimpleJsonLine(pred_x, h_samples, raw_file, ms)
                               << '\n';
      };
      score("mht", rm.lanes, rm.polylines, times["lanes_mht"].back());
      score("classical", rc.lanes, rc.polylines, times["lanes_classical"].back());
      score("houghp", rh.lanes, rh.polylines, times["lanes_houghp"].back());
      score("udacity", ru.lanes, ru.polylines, times["lanes_udacity"].back());
      std::vector<pipeline::PolarLine> adaptive_lines;
      for (const auto& tl : tracked_adaptive) adaptive_lines.push_back(tl.line);
      score("mht_hmm_adaptive", adaptive_lines,
            pipeline::trackedLanePolylines(tracked_adaptive, rm, frame_size),
            times["lanes_mht"].back());
      score("mht_hmm", hmm_lines, hmm_polylines,
            times["lanes_mht"].back() + times["lanes_tracking"].back());
      std::vector<pipeline::PolarLine> robust_lines;
      for (const auto& tl : tracked_robust) robust_lines.push_back(tl.line);
      score("mht_adaptive", ra.lanes, ra.polylines, times["lanes_mht_adaptive"].back());
      score("mht_robust", rr.lanes, rr.polylines, times["lanes_mht_robust"].back());
      score("mht_robust_hmm", robust_lines,
            pipeline::trackedLanePolylines(tracked_robust, rr, frame_size),
            times["lanes_mht_robust"].back() + times["lanes_tracking_robust"].back());
    }
    times["lanes_metrics"].push_back(msSince(t));
    t = Clock::now();
    const auto ss = ground_truth::scoreSigns(sign_gt, rs.signs);
    res.signs.add(sign_gt, rs.signs, ss);
    if (opt.sign_model) res.classification.add(sign_gt, rs.signs, ss);
    ground_truth::SignFrameScore sp;
    if (peer_detector) {
      sp = ground_truth::scoreSigns(sign_gt, rp.signs);
      res.signs_peer.add(sign_gt, rp.signs, sp);
    }
    times["score"].push_back(msSince(t));
    const double total = msSince(t_start);
    times["total"].push_back(total);
    loop_ms += total;

    res.gt_boundaries += static_cast<long>(gt.size());
    const long ego_lanes =
        std::count_if(gt.begin(), gt.end(), [](const auto& g) { return g.bounds_ego; });
    csv << k << ',' << pose.time_s << ',' << pose.x_m << ',' << pose.y_m << ',' << pose.z_m << ','
        << pose.heading_rad << ',' << pose.speed_mps << ',' << pose.lane_id << ','
        << pose.lane_index << ',' << pose.lateral_offset_m << ',' << gt.size() << ',' << ego_lanes
        << ',' << rm.lanes.size() << ',' << sm.tp << ',' << sm.fn << ',' << sm.fp << ','
        << rc.lanes.size() << ',' << scl.tp << ',' << scl.fn << ',' << scl.fp << ','
        << vehicles.size() << ',' << sign_gt.size() << ',' << signs_counted << ','
        << rs.signs.size() << ',' << countOutcome(ss, true) << ',' << countOutcome(ss, false) << ','
        << rp.signs.size() << ',' << countOutcome(sp, true) << ',' << countOutcome(sp, false) << ','
        << rs.alpha << '\n';

    if (opt.write_outputs) {
      gt_lines << groundTruthJson(k, pose.time_s, gt, sign_gt).dump() << '\n';
      nlohmann::json dj = {{"frame", k},
                           {"l_mean", rs.l_mean},
                           {"alpha", rs.alpha},
                           {"beta", rs.beta},
                           {"ga", detectionsJson(rs.signs, ss)}};
      if (peer_detector) dj["peer"] = detectionsJson(rp.signs, sp);
      det_lines << dj.dump() << '\n';
    }
    if (!opt.png_dir.empty() && k % std::max(1L, opt.png_every) == 0)
      writeInspectionPngs(opt.png_dir, k, frame, ids, gt, sign_gt, roi_top);

    if (video.isOpened()) {
      cv::Mat vis = frame.clone();
      cv::line(vis, {0, roi_top}, {vis.cols - 1, roi_top}, {128, 128, 128}, 1);
      for (const auto& g : gt) {
        std::vector<cv::Point> pts;
        for (const auto& q : g.image_polyline) pts.emplace_back(cvRound(q.x), cvRound(q.y));
        cv::polylines(vis, pts, false, {0, 255, 0}, 1, cv::LINE_AA);
      }
      drawSignBoxes(vis, sign_gt);
      drawDetections(vis, rs.signs, ss);
      for (const auto& l : rc.lanes) drawLine(vis, l, ref, roi_top, {255, 128, 0}, 1);
      for (const auto& l : rm.lanes) drawLine(vis, l, ref, roi_top, {0, 0, 255}, 2);
      char text[160];
      std::snprintf(text, sizeof text, "%s  t=%.2fs  GT %zu  MHT tp%d fn%d fp%d  HT tp%d fn%d fp%d",
                    sc.name.c_str(), pose.time_s - world.frameTime(0), gt.size(), sm.tp, sm.fn,
                    sm.fp, scl.tp, scl.fn, scl.fp);
      cv::putText(vis, text, {6, 16}, cv::FONT_HERSHEY_SIMPLEX, 0.4, {0, 0, 0}, 3, cv::LINE_AA);
      cv::putText(vis, text, {6, 16}, cv::FONT_HERSHEY_SIMPLEX, 0.4, {255, 255, 255}, 1,
                  cv::LINE_AA);
      cv::putText(vis,
                  "green/yellow: ground truth  red: MHT  blue: classical HT  magenta: signs "
                  "(red box: false positive)",
                  {6, 32}, cv::FONT_HERSHEY_SIMPLEX, 0.35, {255, 255, 255}, 1, cv::LINE_AA);
      video.write(vis);
    }
    res.frames = k + 1;
    progress.update(sc.name, res.frames);
  }
  progress.update(sc.name, res.frames, true);
  if (res.ended_early && opt.progress)
    std::fprintf(stderr, "[ades] %s: the ego left the network after %ld of %ld frames\n",
                 sc.name.c_str(), res.frames, res.frames_planned);

  for (auto& [k, v] : times) res.timing[k] = summarize(v);
  res.loop_fps = loop_ms > 0 ? res.frames / (loop_ms / 1000.0) : 0.0;

  res.metrics_json = metricsJson(res, sc).dump(2) + "\n";

  if (video.isOpened()) {
    video.release();
    fs::rename(video_tmp, out_dir / "video.mp4");
  }
  if (opt.write_outputs) {
    writeAtomically(out_dir / "frames.csv", csv.str());
    writeAtomically(out_dir / "ground_truth.jsonl", gt_lines.str());
    writeAtomically(out_dir / "detections.jsonl", det_lines.str());
    for (const auto& [key, text] : tusimple_lines)
      writeAtomically(out_dir / ("tusimple_" + key + ".jsonl"), text.str());
    if (opt.sign_model) writeConfusion(*opt.sign_model, res.classification, out_dir);
    writeAtomically(out_dir / "metrics.json", res.metrics_json);
  }
  return res;
}

void validateExpectations(const sim::Scenario& sc) {
  const nlohmann::json schema = metricsJson(RunResult{}, sc);
  for (const auto& x : sc.expectations) {
    const nlohmann::json* v = lookup(schema, x.metric);
    if (v && (v->is_number() || v->is_null())) continue;
    std::vector<std::string> known;
    listNumbers(schema, "", known);
    std::string list;
    for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
    throw sim::ScenarioError(sc.source_file, x.line, x.column, "expect." + x.metric,
                             "unknown metric; expected one of: " + list);
  }
}

std::vector<ExpectationResult> checkExpectations(const sim::Scenario& sc, const RunResult& r) {
  const nlohmann::json m = metricsJson(r, sc);
  std::vector<ExpectationResult> out;
  for (const auto& x : sc.expectations) {
    ExpectationResult e;
    e.expectation = x;
    const nlohmann::json* v = lookup(m, x.metric);
    e.value = v && v->is_number() ? v->get<double>() : NAN;
    e.passed = std::isfinite(e.value) && e.value >= x.min && e.value <= x.max;
    out.push_back(e);
  }
  return out;
}

void printExpectations(const std::vector<ExpectationResult>& results, std::ostream& os) {
  if (results.empty()) return;
  os << "\nexpectations\n";
  for (const auto& e : results) {
    std::ostringstream bound;
    if (std::isfinite(e.expectation.min)) bound << ">= " << e.expectation.min;
    if (std::isfinite(e.expectation.min) && std::isfinite(e.expectation.max)) bound << " and ";
    if (std::isfinite(e.expectation.max)) bound << "<= " << e.expectation.max;
    os << "  " << (e.passed ? "PASS  " : "FAIL  ") << std::left << std::setw(28)
       << e.expectation.metric << std::right << std::setw(10) << std::fixed << std::setprecision(4)
       << e.value << std::defaultfloat << "  (" << bound.str() << ")\n";
  }
}

void printSummary(const RunResult& r, std::ostream& os) {
  auto pct = [](double v) {
    std::ostringstream s;
    if (std::isfinite(v))
      s << std::fixed << std::setprecision(3) << v;
    else
      s << "n/a";
    return s.str();
  };
  os << "scenario " << r.scenario << ": " << r.frames << " frames"
     << (r.ended_early ? " (ego left the network early)" : "") << ", " << r.gt_boundaries
     << " ground-truth boundaries\n\n";
  os << std::left << std::setw(12) << "lanes" << std::right << std::setw(8) << "tp" << std::setw(8)
     << "fn" << std::setw(8) << "fp" << std::setw(10) << "recall" << std::setw(11) << "precision"
     << std::setw(8) << "f1"
     << "\n";
  for (const auto& [name, t] : {std::pair{"mht", &r.mht}, std::pair{"classical", &r.classical}}) {
    os << std::left << std::setw(12) << name << std::right << std::setw(8) << t->tp << std::setw(8)
       << t->fn << std::setw(8) << t->fp << std::setw(10) << pct(t->recall()) << std::setw(11)
       << pct(t->precision()) << std::setw(8) << pct(t->f1()) << "\n";
  }
  if (!r.lane_methods.empty()) {
    os << "\n"
       << std::left << std::setw(12) << "lane method" << std::right << std::setw(11) << "thesis f1"
       << std::setw(14) << "tusimple acc" << std::setw(11) << "culane f1"
       << "\n";
    for (const char* name : {"mht", "mht_hmm", "mht_adaptive", "mht_robust", "mht_robust_hmm",
                             "classical", "houghp", "udacity"}) {
      const auto it = r.lane_methods.find(name);
      if (it == r.lane_methods.end()) continue;
      os << std::left << std::setw(12) << name << std::right << std::setw(11)
         << pct(it->second.thesis.f1()) << std::setw(14) << pct(it->second.tusimple.accuracy())
         << std::setw(11) << pct(it->second.culane.f1()) << "\n";
    }
    os << "lane jitter per frame, HMM vs untracked: " << pct(r.jitter_hmm.drPx()) << " vs "
       << pct(r.jitter_none.drPx()) << " px, " << pct(r.jitter_hmm.dthetaDeg()) << " vs "
       << pct(r.jitter_none.dthetaDeg()) << " deg (adaptive emission "
       << pct(r.jitter_hmm_adaptive.drPx()) << " px, " << pct(r.jitter_hmm_adaptive.dthetaDeg())
       << " deg)\n";
  }
  os << "\n"
     << std::left << std::setw(16) << "signs" << std::right << std::setw(7) << "gt" << std::setw(7)
     << "tp" << std::setw(7) << "fn" << std::setw(7) << "fp" << std::setw(8) << "tpr"
     << std::setw(10) << "fp/frame" << std::setw(11) << "precision" << std::setw(12) << "tracks det"
     << "\n";
  const std::pair<const char*, const ground_truth::SignScoreAccumulator*> detectors[] = {
      {"ga", &r.signs}, {"peer", &r.signs_peer}};
  for (const auto& [name, acc] : detectors) {
    for (const auto shape : {pipeline::SignShape::kCircle, pipeline::SignShape::kTriangle}) {
      const auto t = acc->frames(shape);
      const auto tr = acc->tracks(shape);
      if (t.frames == 0) continue;
      const std::string label = std::string(name) + " " + pipeline::toString(shape);
      os << std::left << std::setw(16) << label << std::right << std::setw(7) << t.gt
         << std::setw(7) << t.tp << std::setw(7) << t.fn << std::setw(7) << t.fp << std::setw(8)
         << pct(t.tpr()) << std::setw(10) << pct(t.fpPerFrame()) << std::setw(11)
         << pct(t.precision()) << std::setw(12)
         << (std::to_string(tr.detected) + "/" + std::to_string(tr.gt)) << "\n";
    }
  }
  if (!r.classification_model.empty()) {
    os << "\nclassification: " << r.classification_model << "\n"
       << std::left << std::setw(16) << "" << std::right << std::setw(7) << "n" << std::setw(9)
       << "correct" << std::setw(9) << "unknown" << std::setw(8) << "error" << std::setw(14)
       << "system error"
       << "\n";
    const std::pair<const char*, ground_truth::ClassificationTotals> rows[] = {
        {"circle", r.classification.totals(pipeline::SignShape::kCircle)},
        {"triangle", r.classification.totals(pipeline::SignShape::kTriangle)},
        {"overall", r.classification.overall()}};
    for (const auto& [name, t] : rows)
      os << std::left << std::setw(16) << name << std::right << std::setw(7) << t.n << std::setw(9)
         << t.correct << std::setw(9) << t.unknown << std::setw(8) << pct(t.errorRate())
         << std::setw(14) << pct(t.systemErrorRate()) << "\n";
  }
  os << "\n"
     << std::left << std::setw(20) << "timing (ms)" << std::right << std::setw(10) << "median"
     << std::setw(10) << "p95"
     << "\n";
  for (const char* k : kStages) {
    auto it = r.timing.find(k);
    if (it == r.timing.end()) continue;
    os << std::left << std::setw(20) << k << std::right << std::fixed << std::setprecision(3)
       << std::setw(10) << it->second.median_ms << std::setw(10) << it->second.p95_ms << "\n";
  }
  os << std::defaultfloat << "\nloop throughput: " << std::fixed << std::setprecision(1)
     << r.loop_fps << " frames/s" << std::defaultfloat << "\n";
  if (!r.out_dir.empty()) os << "outputs: " << r.out_dir << "\n";
}

}  // namespace ades::harness
