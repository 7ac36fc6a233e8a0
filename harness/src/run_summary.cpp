// The score table `ades run` prints: one row per method that ran, in registry order.
#include <iomanip>

#include "ades/harness/run_loop.hpp"
#include "report_format.hpp"
#include "run_report.hpp"

namespace ades::harness {
namespace {

void printLanes(const RunResult& r, std::ostream& os) {
  if (r.methods.lanes.empty()) return;
  os << std::left << std::setw(18) << "lane method" << std::right << std::setw(6) << "tp"
     << std::setw(6) << "fn" << std::setw(6) << "fp" << std::setw(11) << "thesis f1"
     << std::setw(14) << "tusimple acc" << std::setw(11) << "culane f1" << std::setw(9) << "ms"
     << "\n";
  for (const std::string& name : r.methods.lanes) {
    const auto it = r.lane_methods.find(name);
    if (it == r.lane_methods.end()) continue;
    const LaneMethodTotals& t = it->second;
    const auto tm = r.timing.find("lanes_" + name);
    os << std::left << std::setw(18) << name << std::right << std::setw(6) << t.thesis.tp
       << std::setw(6) << t.thesis.fn << std::setw(6) << t.thesis.fp << std::setw(11)
       << fixed(t.thesis.f1(), 3) << std::setw(14) << fixed(t.tusimple.accuracy(), 3)
       << std::setw(11) << fixed(t.culane.f1(), 3) << std::setw(9)
       << fixed(tm == r.timing.end() ? NAN : tm->second.median_ms, 3) << "\n";
  }
  for (const auto& [key, j] : r.jitter)
    os << "lane jitter per frame (" << key << "): " << fixed(j.drPx(), 3) << " px, "
       << fixed(j.dthetaDeg(), 3) << " deg\n";
}

void printSigns(const RunResult& r, std::ostream& os) {
  if (r.methods.signs.empty()) return;
  os << "\n"
     << std::left << std::setw(16) << "signs" << std::right << std::setw(7) << "gt" << std::setw(7)
     << "tp" << std::setw(7) << "fn" << std::setw(7) << "fp" << std::setw(8) << "tpr"
     << std::setw(10) << "fp/frame" << std::setw(11) << "precision" << std::setw(12) << "tracks det"
     << "\n";
  for (const std::string& name : r.methods.signs) {
    const auto acc = r.signs.find(name);
    if (acc == r.signs.end()) continue;
    for (const auto shape : {pipeline::SignShape::kCircle, pipeline::SignShape::kTriangle}) {
      const auto t = acc->second.frames(shape);
      const auto tr = acc->second.tracks(shape);
      if (t.frames == 0) continue;
      os << std::left << std::setw(16) << (name + " " + pipeline::toString(shape)) << std::right
         << std::setw(7) << t.gt << std::setw(7) << t.tp << std::setw(7) << t.fn << std::setw(7)
         << t.fp << std::setw(8) << fixed(t.tpr(), 3) << std::setw(10) << fixed(t.fpPerFrame(), 3)
         << std::setw(11) << fixed(t.precision(), 3) << std::setw(12)
         << (std::to_string(tr.detected) + "/" + std::to_string(tr.gt)) << "\n";
    }
  }
}

void printClassification(const RunResult& r, std::ostream& os) {
  if (r.classification_model.empty() || !r.methods.hasSign("ga")) return;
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
       << t.correct << std::setw(9) << t.unknown << std::setw(8) << fixed(t.errorRate(), 3)
       << std::setw(14) << fixed(t.systemErrorRate(), 3) << "\n";
}

void printTiming(const RunResult& r, std::ostream& os) {
  os << "\n"
     << std::left << std::setw(24) << "timing (ms)" << std::right << std::setw(10) << "median"
     << std::setw(10) << "p95"
     << "\n";
  for (const std::string& k : timingStages(r.methods)) {
    const auto it = r.timing.find(k);
    if (it == r.timing.end()) continue;
    os << std::left << std::setw(24) << k << std::right << std::setw(10)
       << fixed(it->second.median_ms, 3) << std::setw(10) << fixed(it->second.p95_ms, 3) << "\n";
  }
  os << "\nloop throughput: " << fixed(r.loop_fps, 1) << " frames/s\n";
}

}  // namespace

void printSummary(const RunResult& r, std::ostream& os) {
  os << "scenario " << r.scenario << ": " << r.frames << " frames"
     << (r.ended_early ? " (ego left the network early)" : "") << ", " << r.gt_boundaries
     << " ground-truth boundaries; methods " << r.methods.str() << "\n\n";
  printLanes(r, os);
  printSigns(r, os);
  printClassification(r, os);
  printTiming(r, os);
  if (!r.out_dir.empty()) os << "outputs: " << r.out_dir << "\n";
}

}  // namespace ades::harness
