#include "ades/harness/split_bench.hpp"

#include <algorithm>
#include <filesystem>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <utility>

#include <nlohmann/json.hpp>

#include "ades/harness/clopper_pearson.hpp"
#include "ades/harness/input_error.hpp"
#include "ades/harness/run_loop.hpp"
#include "ades/sim/distribution.hpp"
#include "ades/sim/scenario.hpp"
#include "atomic_write.hpp"
#include "progress.hpp"
#include "report_format.hpp"

namespace fs = std::filesystem;

namespace ades::harness {
namespace {

constexpr double kConfidence = 0.95;
constexpr int kBootstrapReps = 2000;
constexpr unsigned kBootstrapSeed = 1;

Rate proportion(long k, long n) {
  return {RateKind::kProportion, double(k), n};
}
Rate perFrame(long k, long frames) {
  return {RateKind::kPerFrame, double(k), frames};
}
Rate frameMean(double sum, long frames) {
  return {RateKind::kFrameMean, sum, frames};
}
Rate f1(long tp, long fp, long fn) {
  return {RateKind::kF1, double(2 * tp), 2 * tp + fp + fn};
}

// -- the rates of one run ---------------------------------------------------------------------

void laneRows(const RunResult& r, const MethodSelection& m, std::vector<BenchRow>& out) {
  for (const std::string& name : m.lanes) {
    const auto it = r.lane_methods.find(name);
    if (it == r.lane_methods.end()) continue;
    const LaneMethodTotals& t = it->second;
    const auto add = [&](const char* metric, Rate rate) { out.push_back({name, metric, rate}); };
    add("thesis.recall", proportion(t.thesis.tp, t.thesis.tp + t.thesis.fn));
    add("thesis.precision", proportion(t.thesis.tp, t.thesis.tp + t.thesis.fp));
    add("thesis.f1", f1(t.thesis.tp, t.thesis.fp, t.thesis.fn));
    add("tusimple.accuracy", frameMean(t.tusimple.accuracy_sum, t.tusimple.frames));
    add("tusimple.fp", frameMean(t.tusimple.fp_sum, t.tusimple.frames));
    add("tusimple.fn", frameMean(t.tusimple.fn_sum, t.tusimple.frames));
    add("culane.precision", proportion(t.culane.tp, t.culane.tp + t.culane.fp));
    add("culane.recall", proportion(t.culane.tp, t.culane.tp + t.culane.fn));
    add("culane.f1", f1(t.culane.tp, t.culane.fp, t.culane.fn));
  }
}

void signRows(const RunResult& r, const MethodSelection& m, std::vector<BenchRow>& out) {
  using pipeline::SignShape;
  for (const std::string& name : m.signs) {
    const auto it = r.signs.find(name);
    if (it == r.signs.end()) continue;
    const auto c = it->second.frames(SignShape::kCircle);
    const auto t = it->second.frames(SignShape::kTriangle);
    const auto add = [&](const char* metric, Rate rate) { out.push_back({name, metric, rate}); };
    add("overall.tpr", proportion(c.tp + t.tp, c.gt + t.gt));
    add("circle.tpr", proportion(c.tp, c.gt));
    add("triangle.tpr", proportion(t.tp, t.gt));
    add("overall.fp_per_frame", perFrame(c.fp + t.fp, c.frames));  // one frame count per run
    add("circle.fp_per_frame", perFrame(c.fp, c.frames));
    add("triangle.fp_per_frame", perFrame(t.fp, t.frames));
  }
}

void classifyRows(const RunResult& r, const std::string& model, std::vector<BenchRow>& out) {
  using pipeline::SignShape;
  const auto error = [](const ground_truth::ClassificationTotals& t) {
    return proportion(t.n - t.correct, t.n);  // "unknown" counts as wrong
  };
  const auto o = r.classification.overall();
  out.push_back({model, "overall.error", error(o)});
  out.push_back({model, "circle.error", error(r.classification.totals(SignShape::kCircle))});
  out.push_back({model, "triangle.error", error(r.classification.totals(SignShape::kTriangle))});
  out.push_back(
      {model, "overall.system_error", proportion(o.system_gt - o.system_correct, o.system_gt)});
}

std::string modelName(const SplitBenchOptions& opt) {
  return fs::path(opt.model_path).stem().string();
}

std::vector<BenchRow> rowsOf(const RunResult& r, const SplitBenchOptions& opt) {
  std::vector<BenchRow> out;
  switch (opt.kind) {
    case BenchKind::kLanes:
      laneRows(r, opt.methods, out);
      break;
    case BenchKind::kSigns:
      signRows(r, opt.methods, out);
      break;
    case BenchKind::kClassify:
      // The detection rates of the signs being classified come along: the same run has them.
      signRows(r, opt.methods, out);
      classifyRows(r, modelName(opt), out);
      break;
  }
  return out;
}

// -- JSON, CSV, tables ------------------------------------------------------------------------

bool hasInterval(const Rate& r) {
  return r.kind == RateKind::kProportion;
}

ProportionInterval intervalOf(const Rate& r) {
  return hasInterval(r) ? clopperPearson(long(r.k), r.n, kConfidence) : ProportionInterval{};
}

nlohmann::json kJson(const Rate& r) {
  return r.kind == RateKind::kFrameMean ? nlohmann::json(r.k) : nlohmann::json(long(r.k));
}

nlohmann::json rateJson(const Rate& r) {
  const ProportionInterval ci = intervalOf(r);
  return {{"kind", toString(r.kind)},
          {"k", kJson(r)},
          {"n", r.n},
          {"value", num(r.value())},
          {"ci_low", num(ci.low)},
          {"ci_high", num(ci.high)},
          {"interval", hasInterval(r) ? "clopper_pearson" : "none"}};
}

using RowKey = std::pair<std::string, std::string>;  // method, metric

// Scenario i's rate of each pooled row (n = 0 where the scenario lacks the row).
std::vector<Rate> perScenario(const std::vector<ScenarioRows>& sc, const BenchRow& pooled) {
  std::vector<Rate> out;
  for (const ScenarioRows& s : sc) {
    Rate r{pooled.rate.kind, 0.0, 0};
    for (const BenchRow& row : s.rows)
      if (row.method == pooled.method && row.metric == pooled.metric) r = row.rate;
    out.push_back(r);
  }
  return out;
}

struct PooledRow {
  BenchRow row;
  BootstrapInterval boot;
};

std::vector<PooledRow> pooledWithBootstrap(const std::vector<ScenarioRows>& sc) {
  std::vector<PooledRow> out;
  for (const BenchRow& row : poolRows(sc))
    out.push_back({row, scenarioBootstrap(perScenario(sc, row), kBootstrapReps, kBootstrapSeed)});
  return out;
}

nlohmann::json benchJson(const SplitBenchOptions& opt, const std::vector<ScenarioRows>& sc,
                         const std::vector<PooledRow>& pooled) {
  nlohmann::json j;
  j["bench"] = toString(opt.kind);
  if (!opt.split.empty())
    j["source"] = {{"split", opt.split}, {"distribution", opt.distribution}};
  else
    j["source"] = {{"scenarios", opt.scenarios}};
  j["methods"] = opt.kind == BenchKind::kLanes ? opt.methods.lanes : opt.methods.signs;
  if (opt.kind == BenchKind::kClassify) j["model"] = opt.model_path;
  j["frames_cap"] = opt.max_frames >= 0 ? nlohmann::json(opt.max_frames) : nlohmann::json();
  j["confidence"] = kConfidence;
  j["bootstrap"] = {{"unit", "scenario"}, {"reps", kBootstrapReps}, {"seed", kBootstrapSeed}};
  long frames = 0;
  j["scenarios"] = nlohmann::json::array();
  for (const ScenarioRows& s : sc) {
    nlohmann::json rates = nlohmann::json::object();
    for (const BenchRow& row : s.rows) rates[row.method][row.metric] = rateJson(row.rate);
    j["scenarios"].push_back({{"name", s.name},
                              {"file", s.file},
                              {"frames", s.frames},
                              {"run_dir", "runs/" + s.name},
                              {"rates", rates}});
    frames += s.frames;
  }
  nlohmann::json rates = nlohmann::json::object();
  for (const PooledRow& p : pooled) {
    nlohmann::json r = rateJson(p.row.rate);
    r["bootstrap_low"] = num(p.boot.low);
    r["bootstrap_high"] = num(p.boot.high);
    rates[p.row.method][p.row.metric] = r;
  }
  j["pooled"] = {{"scenarios", sc.size()}, {"frames", frames}, {"rates", rates}};
  return j;
}

std::string kText(const Rate& r, int digits) {
  return r.kind == RateKind::kFrameMean ? fixed(r.k, digits) : std::to_string(long(r.k));
}

void csvLine(std::ostringstream& csv, const std::string& scope, const std::string& scenario,
             const BenchRow& row, const BootstrapInterval& boot) {
  const ProportionInterval ci = intervalOf(row.rate);
  csv << scope << ',' << scenario << ',' << row.method << ',' << row.metric << ','
      << toString(row.rate.kind) << ',' << kText(row.rate, 6) << ',' << row.rate.n << ','
      << fixed(row.rate.value(), 6) << ',' << fixed(ci.low, 6) << ',' << fixed(ci.high, 6) << ','
      << fixed(boot.low, 6) << ',' << fixed(boot.high, 6) << '\n';
}

std::string benchCsv(const std::vector<ScenarioRows>& sc, const std::vector<PooledRow>& pooled) {
  std::ostringstream csv;
  csv << "scope,scenario,method,metric,kind,k,n,value,ci_low,ci_high,bootstrap_low,"
         "bootstrap_high\n";
  for (const ScenarioRows& s : sc)
    for (const BenchRow& row : s.rows) csvLine(csv, "scenario", s.name, row, {});
  for (const PooledRow& p : pooled) csvLine(csv, "pooled", "", p.row, p.boot);
  return csv.str();
}

std::string range(double lo, double hi) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) return "n/a";
  return "[" + fixed(lo, 3) + ", " + fixed(hi, 3) + "]";
}

// The headline metrics of the per-scenario table.
std::vector<std::string> headline(BenchKind kind) {
  switch (kind) {
    case BenchKind::kLanes:
      return {"thesis.recall", "tusimple.accuracy", "culane.f1"};
    case BenchKind::kSigns:
      return {"overall.tpr", "overall.fp_per_frame"};
    case BenchKind::kClassify:
      return {"overall.tpr", "overall.error", "overall.system_error"};
  }
  return {};
}

void printTables(const SplitBenchOptions& opt, const std::vector<ScenarioRows>& sc,
                 const std::vector<PooledRow>& pooled, std::ostream& os) {
  long frames = 0;
  for (const ScenarioRows& s : sc) frames += s.frames;
  os << "bench " << toString(opt.kind) << ": " << sc.size() << " scenarios, " << frames
     << " frames, pooled counts\n\n"
     << "| method | metric | k | n | value | 95% CI (Clopper–Pearson) | 95% scenario bootstrap "
        "|\n|---|---|---|---|---|---|---|\n";
  for (const PooledRow& p : pooled) {
    const ProportionInterval ci = intervalOf(p.row.rate);
    os << "| " << p.row.method << " | " << p.row.metric << " | " << kText(p.row.rate, 2) << " | "
       << p.row.rate.n << " | " << fixed(p.row.rate.value(), 3) << " | "
       << (hasInterval(p.row.rate) ? range(ci.low, ci.high) : "–") << " | "
       << range(p.boot.low, p.boot.high) << " |\n";
  }
  const std::vector<std::string> cols = headline(opt.kind);
  os << "\n| scenario | frames | method |";
  for (const auto& c : cols) os << ' ' << c << " |";
  os << "\n|---|---|---|";
  for (size_t i = 0; i < cols.size(); ++i) os << "---|";
  os << '\n';
  for (const ScenarioRows& s : sc) {
    std::map<std::string, std::map<std::string, Rate>> by;
    std::vector<std::string> methods;
    for (const BenchRow& row : s.rows) {
      if (!by.count(row.method)) methods.push_back(row.method);
      by[row.method][row.metric] = row.rate;
    }
    for (const std::string& m : methods) {
      os << "| " << s.name << " | " << s.frames << " | " << m << " |";
      for (const auto& c : cols) {
        const auto it = by[m].find(c);
        os << ' ' << (it == by[m].end() ? "n/a" : fixed(it->second.value(), 3)) << " |";
      }
      os << '\n';
    }
  }
}

// -- the scenarios ----------------------------------------------------------------------------

struct LoadedScenario {
  std::string file;
  sim::Scenario scenario;
};

// Split form: validates the distribution and the split, then samples into OUT/scenarios/.
std::vector<std::string> sampledFiles(const SplitBenchOptions& opt) {
  const sim::Distribution d = sim::loadDistribution(opt.distribution);
  const auto has = [&](const sim::SplitSpec& sp) { return sp.name == opt.split; };
  if (!d.splits.empty() && std::none_of(d.splits.begin(), d.splits.end(), has)) {
    std::string names;
    for (const sim::SplitSpec& sp : d.splits) names += (names.empty() ? "" : ", ") + sp.name;
    // At the first split's line, so that the message points into the `splits` block.
    throw sim::ScenarioError(d.source_file, d.splits.front().line, d.splits.front().column,
                             "splits",
                             "no split '" + opt.split + "'; this distribution has: " + names);
  }
  sim::findSplit(d, opt.split);  // the sampler's own check (a distribution without splits)
  const fs::path out(opt.out_dir), dir = out / "scenarios";
  const bool created = !fs::exists(out);
  fs::create_directories(out);
  fs::remove_all(dir);  // a stale sample of an earlier bench
  try {
    std::vector<std::string> files;
    for (const sim::SampledScenario& s :
         sim::sampleSplit(opt.distribution, opt.split, dir.string()))
      files.push_back(s.path);
    return files;
  } catch (...) {
    if (created) fs::remove_all(out);
    throw;
  }
}

std::vector<LoadedScenario> loadAll(const std::vector<std::string>& files) {
  std::vector<LoadedScenario> out;
  std::map<std::string, std::string> names;
  for (const std::string& f : files) {
    sim::Scenario sc = sim::loadScenario(f);  // ScenarioError: file:line:column
    const auto [it, fresh] = names.emplace(sc.name, f);
    if (!fresh)
      throw InputError("two scenarios are named '" + sc.name + "' (" + it->second + " and " + f +
                       "); each needs its own runs/<name>/ folder");
    out.push_back({f, std::move(sc)});
  }
  return out;
}

RunOptions runOptions(const SplitBenchOptions& opt, const std::string& name) {
  RunOptions ro;
  ro.out_dir = (fs::path(opt.out_dir) / "runs" / name).string();
  ro.max_frames = opt.max_frames;
  ro.progress = opt.progress;
  if (opt.kind == BenchKind::kLanes) {
    ro.methods = MethodSelection{opt.methods.lanes, {}};
  } else {
    ro.methods = MethodSelection{{}, opt.methods.signs};
  }
  if (opt.kind == BenchKind::kClassify) {
    ro.sign_model = opt.model;
    ro.sign_model_path = opt.model_path;
  }
  return ro;
}

void checkOptions(const SplitBenchOptions& opt) {
  if (opt.out_dir.empty()) throw InputError("bench: no output folder");
  if (opt.kind == BenchKind::kLanes && opt.methods.lanes.empty())
    throw InputError("bench lanes: --methods names no lane method");
  if (opt.kind == BenchKind::kSigns && opt.methods.signs.empty())
    throw InputError("bench signs: --methods names no sign detector");
  if (opt.kind == BenchKind::kClassify && !opt.methods.hasSign("ga"))
    throw InputError("bench classify: the model classifies the GA's signs; --methods must name ga");
  if (opt.kind == BenchKind::kClassify && !opt.model)
    throw InputError("bench classify: no classification model (--model FILE)");
}

ScenarioRows runOne(const SplitBenchOptions& opt, const LoadedScenario& ls) {
  const std::string& name = ls.scenario.name;
  fs::remove_all(fs::path(opt.out_dir) / "runs" / name);  // files of an earlier run's methods
  try {
    const RunResult r = runScenario(ls.scenario, runOptions(opt, name));
    return {name, ls.file, r.frames, rowsOf(r, opt)};
  } catch (const std::exception& e) {
    throw std::runtime_error("bench: scenario '" + name + "' (" + ls.file +
                             ") failed to run: " + e.what());
  }
}

}  // namespace

const char* toString(BenchKind kind) {
  switch (kind) {
    case BenchKind::kLanes:
      return "lanes";
    case BenchKind::kSigns:
      return "signs";
    case BenchKind::kClassify:
      return "classify";
  }
  return "?";
}

const char* toString(RateKind kind) {
  switch (kind) {
    case RateKind::kProportion:
      return "proportion";
    case RateKind::kPerFrame:
      return "per_frame";
    case RateKind::kFrameMean:
      return "frame_mean";
    case RateKind::kF1:
      return "f1";
  }
  return "?";
}

double Rate::value() const {
  return n > 0 ? k / double(n) : NAN;
}

std::vector<BenchRow> poolRows(const std::vector<ScenarioRows>& scenarios) {
  std::vector<BenchRow> out;
  std::map<RowKey, size_t> index;
  for (const ScenarioRows& s : scenarios)
    for (const BenchRow& row : s.rows) {
      const auto [it, fresh] = index.emplace(RowKey{row.method, row.metric}, out.size());
      if (fresh) {
        out.push_back({row.method, row.metric, {row.rate.kind, 0.0, 0}});
      }
      Rate& p = out[it->second].rate;
      p.k += row.rate.k;
      p.n += row.rate.n;
    }
  return out;
}

BootstrapInterval scenarioBootstrap(const std::vector<Rate>& per_scenario, int reps,
                                    unsigned seed) {
  BootstrapInterval out;
  const size_t s = per_scenario.size();
  if (s < 2 || reps < 1) return out;
  std::mt19937 rng(seed);
  std::uniform_int_distribution<size_t> pick(0, s - 1);
  std::vector<double> values;
  values.reserve(size_t(reps));
  for (int rep = 0; rep < reps; ++rep) {
    double k = 0.0;
    long n = 0;
    for (size_t i = 0; i < s; ++i) {
      const Rate& r = per_scenario[pick(rng)];
      k += r.k;
      n += r.n;
    }
    if (n > 0) values.push_back(k / double(n));  // a draw of scenarios without trials: skipped
  }
  if (values.empty()) return out;
  out.low = percentile(values, 0.025);
  out.high = percentile(values, 0.975);
  return out;
}

std::vector<std::string> expandScenarioPaths(const std::vector<std::string>& paths) {
  std::vector<std::string> out;
  for (const std::string& p : paths) {
    if (!fs::exists(p)) throw InputError(p + ": no such file or folder");
    if (!fs::is_directory(p)) {
      out.push_back(p);
      continue;
    }
    std::vector<std::string> files;
    for (const auto& e : fs::directory_iterator(p))
      if (e.is_regular_file() && e.path().extension() == ".yaml") files.push_back(e.path());
    if (files.empty()) throw InputError(p + ": no *.yaml scenario files in this folder");
    std::sort(files.begin(), files.end());
    out.insert(out.end(), files.begin(), files.end());
  }
  if (out.empty()) throw InputError("bench: no scenarios given");
  return out;
}

void runSplitBench(const SplitBenchOptions& opt, std::ostream& os) {
  checkOptions(opt);
  // Everything that can be bad input is checked before the first run.
  const std::vector<std::string> files =
      opt.split.empty() ? expandScenarioPaths(opt.scenarios) : sampledFiles(opt);
  const std::vector<LoadedScenario> loaded = loadAll(files);
  const fs::path out(opt.out_dir);
  fs::create_directories(out / "runs");
  fs::remove(out / "bench.json");  // never a complete-looking result of an earlier bench
  fs::remove(out / "bench.csv");
  Progress progress(opt.progress, "ades bench " + std::string(toString(opt.kind)), "scenarios/s");
  std::vector<ScenarioRows> rows;
  for (size_t i = 0; i < loaded.size(); ++i) {
    progress.update("scenario " + loaded[i].scenario.name, long(i), long(loaded.size()), true);
    rows.push_back(runOne(opt, loaded[i]));
  }
  progress.update("scenarios", long(loaded.size()), long(loaded.size()), true);
  const std::vector<PooledRow> pooled = pooledWithBootstrap(rows);
  writeFileAtomically(out / "bench.csv", benchCsv(rows, pooled));
  writeFileAtomically(out / "bench.json", benchJson(opt, rows, pooled).dump(2) + "\n");
  printTables(opt, rows, pooled, os);
  os << "\nwrote bench.{json,csv} and runs/ to " << opt.out_dir << "\n";
}

}  // namespace ades::harness
