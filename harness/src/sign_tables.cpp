#include "ades/harness/sign_tables.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "ades/ground_truth/sign_ground_truth.hpp"
#include "ades/harness/methods.hpp"
#include "ades/harness/scenario_world.hpp"
#include "ades/pipeline/sign_detection.hpp"
#include "ades/pipeline/sign_peers.hpp"
#include "ades/sim/environment.hpp"
#include "atomic_write.hpp"
#include "progress.hpp"
#include "report_format.hpp"
#include "score_json.hpp"
#include "timing.hpp"

namespace fs = std::filesystem;

namespace ades::harness {

void SignVariantResult::add(const SignVariantResult& o) {
  auto sum = [](ground_truth::SignShapeTotals& a, const ground_truth::SignShapeTotals& b) {
    a.gt += b.gt;
    a.tp += b.tp;
    a.fn += b.fn;
    a.fp += b.fp;
    a.frames += b.frames;
  };
  sum(circle, o.circle);
  sum(triangle, o.triangle);
  circle_tracks.gt += o.circle_tracks.gt;
  circle_tracks.detected += o.circle_tracks.detected;
  triangle_tracks.gt += o.triangle_tracks.gt;
  triangle_tracks.detected += o.triangle_tracks.detected;
  ms.insert(ms.end(), o.ms.begin(), o.ms.end());
  l_mean_sum += o.l_mean_sum;
  alpha_sum += o.alpha_sum;
  frames += o.frames;
}

namespace {

nlohmann::json resultJson(const SignVariantResult& r) {
  auto shape = [](const ground_truth::SignShapeTotals& t, const ground_truth::SignTrackTotals& tr) {
    nlohmann::json j = signShapeJson(t);
    j["tracks"] = {{"gt", tr.gt}, {"detected", tr.detected}};
    return j;
  };
  return {{"name", r.name},
          {"frames", r.frames},
          {"ms_per_frame_median", num(median(r.ms))},
          {"l_mean", num(r.frames ? r.l_mean_sum / r.frames : NAN)},
          {"alpha", num(r.frames ? r.alpha_sum / r.frames : NAN)},
          {"circle", shape(r.circle, r.circle_tracks)},
          {"triangle", shape(r.triangle, r.triangle_tracks)}};
}

// A registry detector with the study's parameters; the seed is the scenario's.
SignVariant registryVariant(const std::string& name, const std::string& detector,
                            SignDetectorConfig config) {
  const SignDetectorEntry* entry = findSignDetector(detector);
  if (!entry) throw std::logic_error("no sign detector '" + detector + "' in the registry");
  return {name, [entry, config](std::uint64_t seed) {
            SignDetectorConfig c = config;
            c.seed = seed;
            return entry->make(c);
          }};
}

SignVariant gaVariant(const std::string& name, const pipeline::SignDetectorParams& p) {
  SignDetectorConfig c;
  c.ga = p;
  return registryVariant(name, "ga", c);
}

SignVariant peerVariant(const std::string& name, const pipeline::PeerSignParams& p) {
  SignDetectorConfig c;
  c.peer = p;
  return registryVariant(name, "peer", c);
}

// The studies compare the GA's settings with the peer: a list may name those two only; `what`
// names the study in the message.
void checkDetectors(const std::vector<std::string>& names, const std::string& what) {
  if (names.empty()) throw InputError("--methods: " + what + " needs a sign detector (ga, peer)");
  for (const auto& n : names) {
    if (n != "ga" && n != "peer")
      throw InputError("--methods: " + what + " runs the sign detectors ga and peer; got '" + n +
                       "'");
  }
}

bool has(const std::vector<std::string>& names, const char* name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

}  // namespace

std::vector<SignVariantResult> runSignStudy(const sim::Scenario& sc,
                                            const std::vector<SignVariant>& variants,
                                            const SignStudyOptions& opt) {
  const double dt = 1.0 / pipeline::kFrameRateHz;
  long planned = static_cast<long>(std::floor(sc.duration_s / dt + 1e-9));
  if (opt.max_frames >= 0) planned = std::min(planned, opt.max_frames);

  ScenarioWorld world(sc);
  std::vector<std::unique_ptr<pipeline::SignDetector>> detectors;
  std::vector<ground_truth::SignScoreAccumulator> acc(variants.size());
  std::vector<SignVariantResult> out(variants.size());
  for (size_t i = 0; i < variants.size(); ++i) {
    detectors.push_back(variants[i].make(sc.seed));
    out[i].name = variants[i].name;
    out[i].ms.reserve(planned);
  }
  Progress progress(opt.progress, "ades", "frames per s");
  const std::string label = sc.name + ": frame";
  const std::string count = std::to_string(variants.size()) + " detectors";
  cv::Mat frame, ids;
  long k = 0;
  for (; k < planned; ++k) {
    if (!world.advanceTo(k)) break;
    world.renderColour(frame);
    world.renderIds(ids);
    world.applyEffects(frame);
    const auto gt = ground_truth::computeSignGroundTruth(world.signs(), world.camera(), ids);
    for (size_t i = 0; i < variants.size(); ++i) {
      const auto t = Clock::now();
      const pipeline::SignResult r = detectors[i]->detect(frame);
      out[i].ms.push_back(msSince(t));
      acc[i].add(gt, r.signs, ground_truth::scoreSigns(gt, r.signs));
      out[i].l_mean_sum += r.l_mean;
      out[i].alpha_sum += r.alpha;
      ++out[i].frames;
    }
    progress.update(label, k + 1, planned, false, count);
  }
  progress.update(label, k, planned, true, count);
  for (size_t i = 0; i < variants.size(); ++i) {
    out[i].circle = acc[i].frames(pipeline::SignShape::kCircle);
    out[i].triangle = acc[i].frames(pipeline::SignShape::kTriangle);
    out[i].circle_tracks = acc[i].tracks(pipeline::SignShape::kCircle);
    out[i].triangle_tracks = acc[i].tracks(pipeline::SignShape::kTriangle);
  }
  return out;
}

std::vector<std::string> defaultChapter4Scenarios(const std::string& dir) {
  std::vector<std::string> out;
  for (const char* n : {"straight_day", "shadows_noon", "red_clutter"})
    out.push_back((fs::path(dir) / (std::string(n) + ".yaml")).string());
  return out;
}

namespace {

// One column of Table 4.1 / 4.2: the thesis' parameters and its measured rows.
struct ThesisColumn {
  double threshold;
  int population, epochs;
  double ms, tp, miss, fp;  ///< thesis: ms per frame, percent
};
const ThesisColumn kTable41[] = {{30, 60, 2, 9, 95, 5, 5},
                                 {30, 120, 2, 14, 96, 4, 7},
                                 {30, 60, 4, 14, 96, 4, 6},
                                 {35, 60, 2, 9, 65, 35, 1}};
const ThesisColumn kTable42[] = {{16, 60, 2, 9, 87, 13, 4},
                                 {16, 150, 2, 16, 88, 12, 4},
                                 {16, 60, 6, 14, 90, 10, 5},
                                 {12, 60, 2, 9, 94, 6, 9}};

pipeline::SignDetectorParams columnParams(const ThesisColumn& c, bool circle) {
  pipeline::SignDetectorParams p;
  p.extract = false;  // detection only, as the thesis' tables time it
  p.ga.population = c.population;
  p.ga.epochs = c.epochs;
  (circle ? p.ga.circle_fitness_threshold : p.ga.triangle_fitness_threshold) = c.threshold;
  return p;
}

struct TableText {
  std::string md, csv;
};

// peer: the peer's totals, or null for a table without the peer column.
TableText formatTable(const char* title, const ThesisColumn (&cols)[4],
                      const std::vector<const SignVariantResult*>& ours,
                      const SignVariantResult* peer_result, bool circle) {
  auto shape = [&](const SignVariantResult& r) -> const ground_truth::SignShapeTotals& {
    return circle ? r.circle : r.triangle;
  };
  // Without the peer its cells are computed on empty totals and dropped.
  const SignVariantResult none;
  const SignVariantResult& peer = peer_result ? *peer_result : none;
  std::vector<std::vector<std::string>> rows;
  auto row = [&](std::string label, auto cell, std::string peer_cell) {
    std::vector<std::string> r{std::move(label)};
    for (int i = 0; i < 4; ++i) r.push_back(cell(i));
    if (peer_result) r.push_back(std::move(peer_cell));
    rows.push_back(r);
  };
  row(
      "Fitness threshold", [&](int i) { return fixed(cols[i].threshold, 0); }, "-");
  row(
      "Population size", [&](int i) { return std::to_string(cols[i].population); }, "-");
  row(
      "Epoch number", [&](int i) { return std::to_string(cols[i].epochs); }, "-");
  row(
      "Mutation rate", [&](int) { return std::string("0.35"); }, "-");
  row(
      "Crossover rate", [&](int) { return std::string("0.75"); }, "-");
  row(
      "Selection method", [&](int) { return std::string("Elitist"); }, "-");
  row(
      "Milliseconds per frame", [&](int i) { return fixed(median(ours[i]->ms), 2); },
      fixed(median(peer.ms), 2));
  auto pct = [](double v) { return std::isfinite(v) ? fixed(100 * v, 1) + " %" : "n/a"; };
  row(
      "True positives", [&](int i) { return pct(shape(*ours[i]).tpr()); }, pct(shape(peer).tpr()));
  row(
      "Misses", [&](int i) { return pct(shape(*ours[i]).missRate()); },
      pct(shape(peer).missRate()));
  row(
      "False positives per 100 frames",
      [&](int i) { return fixed(100 * shape(*ours[i]).fpPerFrame(), 1); },
      fixed(100 * shape(peer).fpPerFrame(), 1));
  row(
      "Precision", [&](int i) { return pct(shape(*ours[i]).precision()); },
      pct(shape(peer).precision()));
  row(
      "Thesis: ms per frame", [&](int i) { return fixed(cols[i].ms, 0); }, "");
  row(
      "Thesis: true positives", [&](int i) { return fixed(cols[i].tp, 0) + " %"; }, "");
  row(
      "Thesis: misses", [&](int i) { return fixed(cols[i].miss, 0) + " %"; }, "");
  row(
      "Thesis: false positives", [&](int i) { return fixed(cols[i].fp, 0) + " %"; }, "");

  TableText t;
  std::ostringstream md, csv;
  md << "### " << title << "\n\n| | 1 | 2 | 3 | 4 |" << (peer_result ? " peer |" : "")
     << "\n|---|---|---|---|---|" << (peer_result ? "---|" : "") << "\n";
  csv << "row,col1,col2,col3,col4" << (peer_result ? ",peer" : "") << "\n";
  for (const auto& r : rows) {
    md << "|";
    for (const auto& c : r) md << " " << c << " |";
    md << "\n";
    for (size_t i = 0; i < r.size(); ++i) csv << (i ? "," : "") << r[i];
    csv << "\n";
  }
  t.md = md.str();
  t.csv = csv.str();
  return t;
}

}  // namespace

void runChapter4Tables(const Chapter4TableOptions& opt, std::ostream& os) {
  checkDetectors(opt.detectors, "chapter 4");
  if (!has(opt.detectors, "ga"))
    throw InputError("--methods: Tables 4.1 and 4.2 are the GA's parameter columns; add ga");
  const bool with_peer = has(opt.detectors, "peer");
  // Seven GA configurations cover both tables' columns (column 1 is shared), plus the peer.
  std::vector<SignVariant> variants;
  for (const auto& c : kTable41) variants.push_back(gaVariant("", columnParams(c, true)));
  for (int i = 1; i < 4; ++i) variants.push_back(gaVariant("", columnParams(kTable42[i], false)));
  const char* names[] = {"4.1/4.2 col 1", "4.1 col 2", "4.1 col 3", "4.1 col 4",
                         "4.2 col 2",     "4.2 col 3", "4.2 col 4"};
  for (size_t i = 0; i < variants.size(); ++i) variants[i].name = names[i];
  if (with_peer) {
    pipeline::PeerSignParams peer;
    peer.extract = false;
    variants.push_back(peerVariant("peer", peer));
  }

  std::vector<SignVariantResult> total(variants.size());
  for (size_t i = 0; i < variants.size(); ++i) total[i].name = variants[i].name;
  std::vector<std::string> names_run;
  for (const auto& path : opt.scenarios) {
    const sim::Scenario sc = sim::loadScenario(path);
    names_run.push_back(sc.name);
    SignStudyOptions so;
    so.max_frames = opt.max_frames;
    so.progress = opt.progress;
    const auto r = runSignStudy(sc, variants, so);
    for (size_t i = 0; i < r.size(); ++i) total[i].add(r[i]);
  }
  std::string set;
  for (const auto& n : names_run) set += (set.empty() ? "" : ", ") + n;
  const std::string scope = " (measured on " + set + ", " + std::to_string(total[0].frames) +
                            " frames; ms on one core, detection without extraction)";
  const SignVariantResult* peer = with_peer ? &total[7] : nullptr;
  const TableText t41 =
      formatTable(("Table 4.1. Detection rate of circular signs" + scope).c_str(), kTable41,
                  {&total[0], &total[1], &total[2], &total[3]}, peer, true);
  const TableText t42 =
      formatTable(("Table 4.2. Detection rate of triangular signs" + scope).c_str(), kTable42,
                  {&total[0], &total[4], &total[5], &total[6]}, peer, false);

  fs::create_directories(opt.out_dir);
  const fs::path dir(opt.out_dir);
  writeFileAtomically(dir / "table_4_1.md", t41.md);
  writeFileAtomically(dir / "table_4_1.csv", t41.csv);
  writeFileAtomically(dir / "table_4_2.md", t42.md);
  writeFileAtomically(dir / "table_4_2.csv", t42.csv);
  nlohmann::json j = {{"scenarios", names_run}, {"variants", nlohmann::json::array()}};
  for (const auto& r : total) j["variants"].push_back(resultJson(r));
  writeFileAtomically(dir / "tables_4.json", j.dump(2) + "\n");
  os << t41.md << "\n"
     << t42.md << "\nwrote table_4_1.{md,csv}, table_4_2.{md,csv} and tables_4.json to "
     << opt.out_dir << "\n";
}

namespace {

// One line of the chart: a value per preset.
struct ChartSeries {
  std::string name;
  std::vector<double> values;
  cv::Scalar colour;
};

// A line chart of TPR per preset: one polyline per series, presets along x.
cv::Mat drawSweepChart(const std::vector<std::string>& presets,
                       const std::vector<ChartSeries>& series) {
  const int w = 760, h = 420, left = 60, right = 190, top = 40, bottom = 60;
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  const int pw = w - left - right, ph = h - top - bottom;
  auto px = [&](size_t i) {
    return left + static_cast<int>(presets.size() > 1 ? pw * i / (presets.size() - 1) : pw / 2);
  };
  auto py = [&](double v) { return top + static_cast<int>(ph * (1.0 - v)); };
  for (int g = 0; g <= 10; g += 2) {
    const int y = py(g / 10.0);
    cv::line(img, {left, y}, {left + pw, y}, {220, 220, 220}, 1);
    cv::putText(img, fixed(g / 10.0, 1), {left - 34, y + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.4,
                {0, 0, 0}, 1, cv::LINE_AA);
  }
  for (size_t i = 0; i < presets.size(); ++i)
    cv::putText(img, presets[i], {px(i) - 20, top + ph + 20}, cv::FONT_HERSHEY_SIMPLEX, 0.4,
                {0, 0, 0}, 1, cv::LINE_AA);
  cv::putText(img, "circle true-positive rate per lighting preset (dashed: fixed alpha, beta)",
              {left, 22}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0}, 1, cv::LINE_AA);
  for (size_t s = 0; s < series.size(); ++s) {
    const cv::Scalar c = series[s].colour;
    const bool dashed = series[s].name.find("fixed") != std::string::npos;
    cv::Point prev(-1, -1);
    for (size_t i = 0; i < presets.size(); ++i) {
      const double v = series[s].values[i];
      if (!std::isfinite(v)) {
        prev = {-1, -1};
        continue;
      }
      const cv::Point p(px(i), py(v));
      if (prev.x >= 0) {
        if (dashed) {
          for (int k = 0; k < 10; k += 2)
            cv::line(img, prev + (p - prev) * k / 10, prev + (p - prev) * (k + 1) / 10, c, 2,
                     cv::LINE_AA);
        } else {
          cv::line(img, prev, p, c, 2, cv::LINE_AA);
        }
      }
      cv::circle(img, p, 3, c, cv::FILLED, cv::LINE_AA);
      prev = p;
    }
    const int ly = top + 10 + static_cast<int>(s) * 18;
    for (int x = w - right + 10; x < w - right + 30; x += dashed ? 6 : 20)
      cv::line(img, {x, ly}, {std::min(x + (dashed ? 3 : 20), w - right + 30), ly}, c, 2,
               cv::LINE_AA);
    cv::putText(img, series[s].name, {w - right + 36, ly + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.38,
                {0, 0, 0}, 1, cv::LINE_AA);
  }
  return img;
}

// A variant of the sweep with its chart colour: one per detector family (the GA's dynamic and
// fixed share one, its bad-light has its own), so a line keeps its colour whichever run.
struct SweepVariant {
  SignVariant variant;
  cv::Scalar colour;
};

// The GA with dynamic (Eq. 4.3), fixed and bad-light alpha, beta; the peer with dynamic and
// fixed; of the detectors named.
std::vector<SweepVariant> sweepVariants(const std::vector<std::string>& detectors) {
  std::vector<SweepVariant> out;
  if (has(detectors, "ga")) {
    pipeline::SignDetectorParams ga_dyn, ga_fix, ga_bad;
    ga_dyn.extract = ga_fix.extract = ga_bad.extract = false;
    ga_fix.binarization.dynamic = false;
    ga_bad.binarization = pipeline::badLightBinarization();
    out.push_back({gaVariant("ga dynamic", ga_dyn), {200, 60, 0}});
    out.push_back({gaVariant("ga fixed", ga_fix), {200, 60, 0}});
    out.push_back({gaVariant("ga bad-light", ga_bad), {0, 150, 0}});
  }
  if (has(detectors, "peer")) {
    pipeline::PeerSignParams peer_dyn, peer_fix;
    peer_dyn.extract = peer_fix.extract = false;
    peer_fix.binarization.dynamic = false;
    out.push_back({peerVariant("peer dynamic", peer_dyn), {0, 80, 220}});
    out.push_back({peerVariant("peer fixed", peer_fix), {0, 80, 220}});
  }
  return out;
}

}  // namespace

void runLightingSweep(const LightingSweepOptions& opt, std::ostream& os) {
  checkDetectors(opt.detectors, "the lighting sweep");
  const sim::Scenario base = sim::loadScenario(opt.scenario);
  const std::vector<std::string> presets =
      opt.presets.empty() ? sim::lightingPresetNames() : opt.presets;
  for (const auto& p : presets) sim::lightingPreset(p);  // unknown names fail before any run

  const std::vector<SweepVariant> sweep = sweepVariants(opt.detectors);
  std::vector<SignVariant> variants;
  // The chart shows circles, one line per detector (triangles are in the CSV and JSON).
  std::vector<ChartSeries> chart;
  for (const auto& v : sweep) {
    variants.push_back(v.variant);
    chart.push_back({v.variant.name + " circle", {}, v.colour});
  }

  nlohmann::json j = {{"scenario", base.name}, {"presets", nlohmann::json::array()}};
  std::ostringstream csv;
  csv << "preset,detector,frames,l_mean,alpha,circle_gt,circle_tp,circle_tpr,triangle_gt,"
         "triangle_tp,triangle_tpr,fp_per_frame\n";
  os << std::left << std::setw(10) << "preset" << std::setw(14) << "detector" << std::right
     << std::setw(8) << "Lmean" << std::setw(8) << "alpha" << std::setw(10) << "circle"
     << std::setw(10) << "triangle" << std::setw(10) << "fp/frame"
     << "\n";
  for (const auto& preset : presets) {
    sim::Scenario sc = base;
    sc.lighting = sim::lightingPreset(preset);
    SignStudyOptions so;
    so.max_frames = opt.max_frames;
    so.progress = opt.progress;
    const auto r = runSignStudy(sc, variants, so);
    nlohmann::json pj = {{"preset", preset}, {"detectors", nlohmann::json::array()}};
    for (size_t i = 0; i < r.size(); ++i) {
      const double fpf =
          r[i].frames ? double(r[i].circle.fp + r[i].triangle.fp) / r[i].frames : NAN;
      const double lm = r[i].frames ? r[i].l_mean_sum / r[i].frames : NAN;
      const double al = r[i].frames ? r[i].alpha_sum / r[i].frames : NAN;
      csv << preset << ',' << r[i].name << ',' << r[i].frames << ',' << lm << ',' << al << ','
          << r[i].circle.gt << ',' << r[i].circle.tp << ',' << r[i].circle.tpr() << ','
          << r[i].triangle.gt << ',' << r[i].triangle.tp << ',' << r[i].triangle.tpr() << ',' << fpf
          << '\n';
      os << std::left << std::setw(10) << preset << std::setw(14) << r[i].name << std::right
         << std::setw(8) << fixed(lm, 3) << std::setw(8) << fixed(al, 3) << std::setw(10)
         << fixed(r[i].circle.tpr(), 3) << std::setw(10) << fixed(r[i].triangle.tpr(), 3)
         << std::setw(10) << fixed(fpf, 3) << "\n";
      nlohmann::json dj = resultJson(r[i]);
      dj["fp_per_frame"] = num(fpf);
      pj["detectors"].push_back(dj);
      chart[i].values.push_back(r[i].circle.tpr());
    }
    j["presets"].push_back(pj);
  }

  fs::create_directories(opt.out_dir);
  const fs::path dir(opt.out_dir);
  writeFileAtomically(dir / "lighting_sweep.csv", csv.str());
  writeFileAtomically(dir / "lighting_sweep.json", j.dump(2) + "\n");
  writePngAtomically(dir / "lighting_sweep.png", drawSweepChart(presets, chart));
  os << "\nwrote lighting_sweep.{csv,json,png} to " << opt.out_dir << "\n";
}

}  // namespace ades::harness
