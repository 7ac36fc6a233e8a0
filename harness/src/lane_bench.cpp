#include "ades/harness/lane_bench.hpp"

#include <algorithm>
#include <filesystem>
#include <sstream>

#include <nlohmann/json.hpp>

#include "ades/harness/run_loop.hpp"
#include "ades/sim/scenario.hpp"
#include "atomic_write.hpp"
#include "report_format.hpp"

namespace fs = std::filesystem;

namespace ades::harness {
namespace {

double stageMs(const RunResult& r, const std::string& stage) {
  const auto it = r.timing.find(stage);
  return it == r.timing.end() ? NAN : it->second.median_ms;
}

nlohmann::json lateral(const std::vector<double>& v) {
  const ground_truth::AbsErrorSummary s = ground_truth::summarizeAbsErrors(v);
  return {{"median", num(s.median)}, {"p95", num(s.p95)}, {"n", s.n}};
}

}  // namespace

std::vector<std::string> libraryScenarios(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".yaml") out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

void runLaneBench(const LaneBenchOptions& opt, std::ostream& os) {
  std::ostringstream md, csv;
  md << "| scenario | method | thesis (r, θ) F1 | TuSimple accuracy | TuSimple FP | TuSimple FN | "
        "CULane F1 | ms per frame (median) |\n|---|---|---|---|---|---|---|---|\n";
  csv << "scenario,method,thesis_f1,tusimple_accuracy,tusimple_fp,tusimple_fn,culane_f1,"
         "ms_median,tusimple_roi_accuracy\n";
  nlohmann::json j = nlohmann::json::array();
  for (const std::string& file : opt.scenarios) {
    const sim::Scenario sc = sim::loadScenario(file);
    RunOptions ro;
    ro.write_outputs = false;
    ro.progress = opt.progress;
    ro.max_frames = opt.max_frames;
    // Lanes only: no sign detector, no classification.
    ro.methods = MethodSelection{opt.methods, {}};
    const RunResult r = runScenario(sc, ro);
    for (const std::string& name : opt.methods) {
      const auto it = r.lane_methods.find(name);
      if (it == r.lane_methods.end()) continue;
      const LaneMethodTotals& t = it->second;
      const double ms = stageMs(r, "lanes_" + name);  // detector + tracker
      md << "| " << sc.name << " | " << name << " | " << fixed(t.thesis.f1(), 3) << " | "
         << fixed(t.tusimple.accuracy(), 3) << " | " << fixed(t.tusimple.fp(), 3) << " | "
         << fixed(t.tusimple.fn(), 3) << " | " << fixed(t.culane.f1(), 3) << " | " << fixed(ms, 3)
         << " |\n";
      csv << sc.name << ',' << name << ',' << fixed(t.thesis.f1(), 4) << ','
          << fixed(t.tusimple.accuracy(), 4) << ',' << fixed(t.tusimple.fp(), 4) << ','
          << fixed(t.tusimple.fn(), 4) << ',' << fixed(t.culane.f1(), 4) << ',' << fixed(ms, 4)
          << ',' << fixed(t.tusimple_roi.accuracy(), 4) << '\n';
      j.push_back(
          {{"scenario", sc.name},
           {"method", name},
           {"frames", r.frames},
           {"thesis_f1", num(t.thesis.f1())},
           {"tusimple",
            {{"accuracy", num(t.tusimple.accuracy())},
             {"fp", num(t.tusimple.fp())},
             {"fn", num(t.tusimple.fn())}}},
           {"tusimple_roi",
            {{"accuracy", num(t.tusimple_roi.accuracy())},
             {"fp", num(t.tusimple_roi.fp())},
             {"fn", num(t.tusimple_roi.fn())}}},
           {"culane",
            {{"precision", num(t.culane.precision())},
             {"recall", num(t.culane.recall())},
             {"f1", num(t.culane.f1())}}},
           {"lateral_error_m", {{"10m", lateral(t.lateral_10m)}, {"20m", lateral(t.lateral_20m)}}},
           {"ms_median", num(ms)}});
    }
  }
  const fs::path dir(opt.out_dir);
  fs::create_directories(dir);
  writeFileAtomically(dir / "lane_bench.md", md.str());
  writeFileAtomically(dir / "lane_bench.csv", csv.str());
  writeFileAtomically(dir / "lane_bench.json", j.dump(2) + "\n");
  os << md.str() << "wrote lane_bench.{md,csv,json} to " << opt.out_dir << "\n";
}

}  // namespace ades::harness
