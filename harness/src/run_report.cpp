#include "run_report.hpp"

#include <iomanip>
#include <sstream>

#include "report_format.hpp"
#include "score_json.hpp"

namespace ades::harness {
namespace {

using pipeline::SignShape;

nlohmann::json laneJson(const ground_truth::LaneScoreTotals& t) {
  return {{"tp", t.tp},
          {"fn", t.fn},
          {"fp", t.fp},
          {"recall", num(t.recall())},
          {"precision", num(t.precision())},
          {"f1", num(t.f1())}};
}

nlohmann::json tusimpleJson(const ground_truth::TusimpleTotals& t) {
  return {{"accuracy", num(t.accuracy())}, {"fp", num(t.fp())}, {"fn", num(t.fn())}};
}

nlohmann::json culaneJson(const ground_truth::CulaneTotals& t) {
  return {{"precision", num(t.precision())}, {"recall", num(t.recall())}, {"f1", num(t.f1())}};
}

nlohmann::json lateralJson(const LaneMethodTotals& t) {
  auto one = [](const std::vector<double>& v) {
    const ground_truth::AbsErrorSummary s = ground_truth::summarizeAbsErrors(v);
    return nlohmann::json{{"median", num(s.median)}, {"p95", num(s.p95)}, {"n", s.n}};
  };
  return {{"10m", one(t.lateral_10m)}, {"20m", one(t.lateral_20m)}};
}

nlohmann::json trackJson(const ground_truth::SignTrackTotals& t) {
  return {{"gt", t.gt}, {"detected", t.detected}, {"tpr", num(t.tpr())}};
}

nlohmann::json signsJson(const ground_truth::SignScoreAccumulator& a) {
  const auto c = a.frames(SignShape::kCircle), t = a.frames(SignShape::kTriangle);
  const double fpf = c.frames > 0 ? double(c.fp + t.fp) / c.frames : NAN;
  return {{"fp_per_frame", num(fpf)},
          {"circle", signShapeJson(c)},
          {"triangle", signShapeJson(t)},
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
                          {"error_rate", num(t.errorRate())},
                          {"system_views", t.system_gt},
                          {"system_error_rate", num(t.systemErrorRate())}};
  };
  const auto& a = r.classification;
  return {{"circle", part(a.totals(SignShape::kCircle))},
          {"triangle", part(a.totals(SignShape::kTriangle))},
          {"overall", part(a.overall())},
          {"model", r.classification_model}};
}

template <class T>
const T& findOr(const std::map<std::string, T>& m, const std::string& key) {
  static const T kEmpty{};
  const auto it = m.find(key);
  return it == m.end() ? kEmpty : it->second;
}

nlohmann::json lanesJson(const RunResult& r) {
  nlohmann::json lanes = nlohmann::json::object(), methods = nlohmann::json::object();
  for (const std::string& name : r.methods.lanes) {
    const LaneMethodTotals& t = findOr(r.lane_methods, name);
    methods[name] = {{"thesis", laneJson(t.thesis)},
                     {"tusimple", tusimpleJson(t.tusimple)},
                     {"tusimple_roi", tusimpleJson(t.tusimple_roi)},
                     {"culane", culaneJson(t.culane)},
                     {"lateral_error_m", lateralJson(t)}};
  }
  // The thesis' two detectors, which it compares, under their own keys.
  for (const char* name : {kThesisMht, kThesisClassical})
    if (r.methods.hasLane(name)) lanes[name] = laneJson(findOr(r.lane_methods, name).thesis);
  // The tracked output ADES ships.
  if (r.methods.hasLane(kShippedLaneMethod)) {
    const LaneMethodTotals& t = findOr(r.lane_methods, kShippedLaneMethod);
    lanes["tracked_method"] = kShippedLaneMethod;
    lanes["tracked"] = laneJson(t.thesis);
    lanes["tusimple"] = tusimpleJson(t.tusimple);
    lanes["tusimple_roi"] = tusimpleJson(t.tusimple_roi);
    lanes["culane"] = culaneJson(t.culane);
    lanes["lateral_error_m"] = lateralJson(t);
  }
  nlohmann::json jitter = nlohmann::json::object();
  for (const std::string& name : r.methods.lanes) {
    const std::string& key = findLaneMethod(name)->jitter_key;
    if (key.empty()) continue;
    const LaneJitterTotals& j = findOr(r.jitter, key);
    jitter[key] = {{"r_px", num(j.drPx())}, {"theta_deg", num(j.dthetaDeg())}};
  }
  if (!jitter.empty()) lanes["jitter"] = jitter;
  lanes["methods"] = methods;
  lanes["gt_boundaries"] = r.gt_boundaries;
  lanes["gt_boundaries_full"] = r.gt_boundaries_full;
  return lanes;
}

}  // namespace

std::vector<std::string> timingStages(const MethodSelection& methods) {
  std::vector<std::string> out = {"sim", "render", "effects", "ground_truth"};
  for (const auto& m : methods.lanes) out.push_back("lanes_" + m);
  out.push_back("lanes_metrics");
  for (const auto& d : methods.signs)
    out.push_back(d == "ga" ? "sign_detection" : "sign_detection_" + d);
  if (methods.hasSign("ga")) out.push_back("sign_classification");
  out.push_back("score");
  out.push_back("total");
  return out;
}

nlohmann::json metricsJson(const RunResult& r, const sim::Scenario& sc) {
  nlohmann::json m;
  m["scenario"] = sc.name;
  m["methods"] = r.methods.lanes;
  for (const auto& d : r.methods.signs) m["methods"].push_back(d);
  m["frames"] = r.frames;
  m["frames_planned"] = r.frames_planned;
  m["ended_early"] = r.ended_early;
  m["seed"] = sc.seed;
  m["lanes"] = lanesJson(r);
  m["signs_gt"] = {
      {"placed", r.signs_placed}, {"views", r.sign_views}, {"views_counted", r.sign_views_counted}};
  for (const auto& d : r.methods.signs) m[signMetricsKey(d)] = signsJson(findOr(r.signs, d));
  if (r.methods.hasSign("ga")) m["classification"] = classificationJson(r);
  nlohmann::json tj = nlohmann::json::object();
  for (const std::string& k : timingStages(r.methods)) {
    const StageTiming& t = findOr(r.timing, k);
    tj[k] = {{"median", t.median_ms}, {"p95", t.p95_ms}};
  }
  m["timing_ms"] = tj;
  m["loop_fps"] = r.loop_fps;
  return m;
}

}  // namespace ades::harness
