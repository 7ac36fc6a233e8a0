// The outputs of `ades bench sign-colours`: sign_colours.csv, sign_colours.json, the printed
// quantile table and the hue / saturation / value histograms.
#include <cstdio>
#include <iomanip>
#include <ostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "atomic_write.hpp"
#include "plot.hpp"
#include "sign_colours.hpp"

namespace fs = std::filesystem;

namespace ades::harness {
namespace {

using Json = nlohmann::ordered_json;

constexpr double kQuantiles[] = {0.05, 0.25, 0.50, 0.75, 0.95};
constexpr const char* kQuantileKeys[] = {"p5", "p25", "p50", "p75", "p95"};

/// The q-quantile of v (linear between order statistics); v is sorted in place.
double quantile(std::vector<double>& v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const size_t i = static_cast<size_t>(pos);
  const double frac = pos - i;
  return i + 1 < v.size() ? v[i] * (1 - frac) + v[i + 1] * frac : v[i];
}

/// One per-sign field of every row.
template <typename F>
std::vector<double> column(const SourceColours& s, F field) {
  std::vector<double> v;
  for (const SignColourRow& r : s.rows) v.push_back(field(r));
  return v;
}

Json quantiles(std::vector<double> v) {
  if (v.empty()) return nullptr;
  Json q = Json::object();
  for (size_t i = 0; i < 5; ++i) q[kQuantileKeys[i]] = quantile(v, kQuantiles[i]);
  return q;
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (const double x : v) s += x;
  return v.empty() ? 0.0 : s / v.size();
}

/// The per-sign columns that get quantiles, by JSON key.
const std::vector<std::pair<std::string, double (*)(const SignColourRow&)>>& fields() {
  static const std::vector<std::pair<std::string, double (*)(const SignColourRow&)>> f = {
      {"hue_med_deg", [](const SignColourRow& r) { return r.stats.hue_med_deg; }},
      {"sat_med", [](const SignColourRow& r) { return r.stats.sat_med; }},
      {"val_med", [](const SignColourRow& r) { return r.stats.val_med; }},
      {"red41_share", [](const SignColourRow& r) { return r.stats.red41_share; }},
      {"red41_fixed_share", [](const SignColourRow& r) { return r.stats.red41_fixed_share; }},
      {"width_px", [](const SignColourRow& r) { return r.width_px; }},
  };
  return f;
}

Json sourceJson(const SourceColours& s) {
  Json j;
  j["signs"] = s.rows.size();
  Json shapes = Json::object();
  long px = 0;
  double marked = 0;
  for (const SignColourRow& r : s.rows) {
    shapes[toString(r.shape)] = shapes.value(toString(r.shape), 0) + 1;
    px += r.stats.n_px;
    marked += r.stats.red41_share * r.stats.n_px;
  }
  j["by_shape"] = shapes;
  j["rim_pixels"] = px;
  Json q = Json::object();
  for (const auto& [key, f] : fields()) q[key] = quantiles(column(s, f));
  j["quantiles"] = q;
  j["red41_share_mean"] =
      s.rows.empty() ? Json(nullptr) : Json(mean(column(s, fields()[3].second)));
  j["red41_fixed_share_mean"] =
      s.rows.empty() ? Json(nullptr) : Json(mean(column(s, fields()[4].second)));
  j["red41_pixel_share"] = px ? Json(marked / px) : Json(nullptr);
  return j;
}

std::string csv(const std::vector<SourceColours>& sources) {
  std::ostringstream o;
  o << "source,file,class,width_px,hue_med_deg,sat_med,val_med,n_px,shape,red41_share,"
       "red41_fixed_share\n"
    << std::fixed;
  for (const SourceColours& s : sources)
    for (const SignColourRow& r : s.rows)
      o << r.source << ',' << r.file << ',' << r.cls << ',' << std::setprecision(1) << r.width_px
        << ',' << r.stats.hue_med_deg << ',' << std::setprecision(4) << r.stats.sat_med << ','
        << r.stats.val_med << ',' << r.stats.n_px << ',' << toString(r.shape) << ','
        << r.stats.red41_share << ',' << r.stats.red41_fixed_share << '\n';
  return o.str();
}

void printTable(const std::vector<SourceColours>& sources, const Json& js, std::ostream& os) {
  char line[256];
  std::snprintf(line, sizeof line, "%-16s %6s  %-20s  %-17s  %-17s  %s\n", "source", "signs",
                "hue deg p5/p50/p95", "sat p5/p50/p95", "val p5/p50/p95", "Eq4.1 share");
  os << line;
  for (const SourceColours& s : sources) {
    const Json& j = js.at(s.name);
    if (s.rows.empty()) {
      os << s.name << ": no signs\n";
      continue;
    }
    const Json& q = j.at("quantiles");
    auto three = [&](const char* k, const char* fmt) {
      char b[64];
      std::snprintf(b, sizeof b, fmt, q[k]["p5"].get<double>(), q[k]["p50"].get<double>(),
                    q[k]["p95"].get<double>());
      return std::string(b);
    };
    std::snprintf(line, sizeof line, "%-16s %6zu  %-20s  %-17s  %-17s  %.2f (fixed %.2f)\n",
                  s.name.c_str(), s.rows.size(), three("hue_med_deg", "%.0f/%.0f/%.0f").c_str(),
                  three("sat_med", "%.2f/%.2f/%.2f").c_str(),
                  three("val_med", "%.2f/%.2f/%.2f").c_str(), j["red41_share_mean"].get<double>(),
                  j["red41_fixed_share_mean"].get<double>());
    os << line;
  }
}

/// Pooled rim pixels of each source, each sign weighing the same (1 / its pixels).
void plots(const std::vector<SourceColours>& sources, const fs::path& out,
           const std::string& gnuplot) {
  struct Channel {
    const char* stem;
    const char* label;
    double lo, hi;
    int bins;
    std::vector<float> RimStats::*px;
  };
  const Channel channels[] = {
      {"sign_colours_hue", "hue (degrees, 0 = red; beyond +-90 not drawn)", -90, 90, 60,
       &RimStats::hue_deg},
      {"sign_colours_sat", "saturation (max - min) / max", 0, 1, 50, &RimStats::sat},
      {"sign_colours_val", "value max / 255", 0, 1, 50, &RimStats::val}};
  for (const Channel& c : channels) {
    HistogramChart chart;
    chart.style.gnuplot = gnuplot;
    chart.style.title = std::string("Red sign rims: ") + c.label +
                        ", rim pixels pooled, each sign weighing the same";
    chart.style.x_label = c.label;
    chart.style.y_label = "share of rim pixels per bin";
    chart.lo = c.lo;
    chart.hi = c.hi;
    chart.bins = c.bins;
    for (const SourceColours& s : sources) {
      HistogramSeries series{s.name + " (" + std::to_string(s.rows.size()) + " signs)", {}, {}};
      for (const SignColourRow& r : s.rows)
        for (const float v : r.stats.*(c.px)) {
          series.values.push_back(v);
          series.weights.push_back(1.0 / r.stats.n_px);
        }
      chart.series.push_back(std::move(series));
    }
    plotHistograms(chart, out / c.stem);
  }
}

}  // namespace

void writeSignColours(const std::vector<SourceColours>& sources, const fs::path& out_dir,
                      const std::string& gnuplot, std::ostream& os) {
  fs::create_directories(out_dir);
  Json j;
  j["quantiles"] = {5, 25, 50, 75, 95};
  Json by_source = Json::object();
  for (const SourceColours& s : sources) by_source[s.name] = sourceJson(s);
  j["sources"] = by_source;
  plots(sources, out_dir, gnuplot);
  writeFileAtomically(out_dir / "sign_colours.csv", csv(sources));
  writeFileAtomically(out_dir / "sign_colours.json", j.dump(2) + "\n");
  printTable(sources, by_source, os);
}

}  // namespace ades::harness
