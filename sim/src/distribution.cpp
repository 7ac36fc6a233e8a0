#include "ades/sim/distribution.hpp"

#include <yaml-cpp/yaml.h>

#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "ades/sim/network_builder.hpp"
#include "ades/sim/road_generator.hpp"

namespace ades::sim {

/// The parsed file: the template and the road generator's settings, kept as YAML so that each
/// sample resolves them afresh and every value keeps its position for errors.
struct DistributionData {
  YAML::Node scenario;  ///< the scenario template (a map)
  YAML::Node road;      ///< the road generator (a map), or null: the template has its network
  YAML::Node drive;     ///< the ego's drive on a generated road (a map), or null
  YAML::Mark road_mark;
  bool has_road = false;     ///< `road` is given
  bool has_drive = false;    ///< `drive` is given
  int max_alternatives = 1;  ///< most items of any choice, for the load-time probes
};

namespace {

namespace fs = std::filesystem;

// ------------------------------------------------------------------------------------------
// Errors

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& s : items) out += (out.empty() ? "" : ", ") + s;
  return out;
}

class Reporter {
 public:
  explicit Reporter(std::string file) : file_(std::move(file)) {}
  [[noreturn]] void fail(const YAML::Mark& m, const std::string& field,
                         const std::string& what) const {
    throw ScenarioError(file_, m.is_null() ? 1 : m.line + 1, m.is_null() ? 1 : m.column + 1, field,
                        what);
  }
  [[noreturn]] void failAt(const YAML::Node& n, const std::string& field,
                           const std::string& what) const {
    fail(n.Mark(), field, what);
  }
  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

std::string childPath(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

/// Rejects keys outside `allowed` and repeated keys, at the key.
void checkKeys(const Reporter& rep, const YAML::Node& map, const std::string& path,
               const std::vector<std::string>& allowed) {
  std::set<std::string> seen;
  for (const auto& kv : map) {
    const YAML::Node key = kv.first;
    if (!key.IsScalar()) rep.failAt(key, childPath(path, "?"), "expected a key name (a string)");
    const std::string k = key.Scalar();
    if (std::find(allowed.begin(), allowed.end(), k) == allowed.end())
      rep.failAt(key, childPath(path, k),
                 "unknown key '" + k + "'; expected one of: " + join(allowed));
    if (!seen.insert(k).second) rep.failAt(key, childPath(path, k), "duplicate key '" + k + "'");
  }
}

// ------------------------------------------------------------------------------------------
// Random numbers: one stream per value path, so that adding a key never moves another draw,
// and arithmetic of our own, so that the same seed gives the same files on every platform.

std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : s) h = (h ^ c) * 0x100000001b3ull;
  return h;
}

class Stream {
 public:
  explicit Stream(std::uint64_t seed) : state_(seed) {}
  double uniform01() { return double(splitmix64(state_) >> 11) * 0x1.0p-53; }  // [0, 1)
  double normal() {                                                            // Box-Muller
    const double u1 = 1.0 - uniform01(), u2 = uniform01();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }

 private:
  std::uint64_t state_;
};

// ------------------------------------------------------------------------------------------
// Samplers

const std::vector<std::string> kSamplerKinds = {"uniform", "int_uniform", "normal", "choice"};
// Names of distributions elsewhere: caught as unknown kinds rather than read as scenario keys.
const std::set<std::string> kForeignKinds = {
    "lognormal", "loguniform",  "log_uniform", "beta",     "gamma",       "exponential",
    "poisson",   "bernoulli",   "triangular",  "randint",  "uniform_int", "gauss",
    "gaussian",  "categorical", "discrete",    "one_of",   "range",       "int",
    "truncnorm", "normal_int",  "weibull",     "binomial", "choose",      "pick"};

std::optional<std::string> samplerKind(const YAML::Node& n) {
  if (!n.IsMap()) return std::nullopt;
  for (const std::string& k : kSamplerKinds)
    if (n[k]) return k;
  return std::nullopt;
}

bool isForeignSampler(const YAML::Node& n) {
  if (!n.IsMap() || n.size() == 0 || n.size() > 2) return false;
  const YAML::Node first = n.begin()->first;
  return first.IsScalar() && kForeignKinds.count(first.Scalar()) > 0;
}

double finiteNumber(const Reporter& rep, const YAML::Node& n, const std::string& field) {
  double v = 0;
  if (!n.IsScalar() || n.Tag() == "!" || !YAML::convert<double>::decode(n, v) || !std::isfinite(v))
    rep.failAt(n, field, "expected a finite number");
  return v;
}

/// [a, b] of two numbers with a <= b (integers when `integers`).
std::pair<double, double> readInterval(const Reporter& rep, const YAML::Node& n,
                                       const std::string& field, bool integers) {
  const std::string form = integers ? "[a, b] of two integers, a <= b" : "[a, b], a <= b";
  if (!n.IsSequence() || n.size() != 2) rep.failAt(n, field, "expected " + form);
  const double a = finiteNumber(rep, n[0], field + "[0]");
  const double b = finiteNumber(rep, n[1], field + "[1]");
  if (integers) {
    long long ia = 0, ib = 0;
    if (!YAML::convert<long long>::decode(n[0], ia))
      rep.failAt(n[0], field + "[0]", "expected an integer");
    if (!YAML::convert<long long>::decode(n[1], ib))
      rep.failAt(n[1], field + "[1]", "expected an integer");
  }
  if (a > b) {
    std::ostringstream os;
    os << "expected " << form << ", got a = " << a << " > b = " << b;
    rep.failAt(n, field, os.str());
  }
  return {a, b};
}

/// Checks one sampler's form; returns the number of alternatives it has (1 for numbers).
int checkSampler(const Reporter& rep, const YAML::Node& n, const std::string& path,
                 const std::string& kind) {
  const std::string f = childPath(path, kind);
  if (kind == "uniform" || kind == "int_uniform") {
    checkKeys(rep, n, path, {kind});
    readInterval(rep, n[kind], f, kind == "int_uniform");
    return 1;
  }
  if (kind == "normal") {
    checkKeys(rep, n, path, {"normal", "clip"});
    const YAML::Node p = n["normal"];
    if (!p.IsSequence() || p.size() != 2) rep.failAt(p, f, "expected [mu, sigma]");
    finiteNumber(rep, p[0], f + "[0]");
    if (finiteNumber(rep, p[1], f + "[1]") < 0) rep.failAt(p[1], f + "[1]", "expected sigma >= 0");
    if (n["clip"]) readInterval(rep, n["clip"], childPath(path, "clip"), false);
    return 1;
  }
  checkKeys(rep, n, path, {"choice", "weights"});
  const YAML::Node items = n["choice"];
  if (!items.IsSequence() || items.size() == 0)
    rep.failAt(items, f, "expected a non-empty list of values");
  if (const YAML::Node w = n["weights"]) {
    const std::string wf = childPath(path, "weights");
    if (!w.IsSequence() || w.size() != items.size())
      rep.failAt(w, wf,
                 "expected a list of " + std::to_string(items.size()) +
                     " weights, one per choice (got " +
                     (w.IsSequence() ? std::to_string(w.size()) : std::string("no list")) + ")");
    double sum = 0;
    for (size_t i = 0; i < w.size(); ++i) {
      const double v = finiteNumber(rep, w[i], wf + "[" + std::to_string(i) + "]");
      if (v < 0) rep.failAt(w[i], wf + "[" + std::to_string(i) + "]", "expected a weight >= 0");
      sum += v;
    }
    if (!(sum > 0)) rep.failAt(w, wf, "expected at least one weight > 0");
  }
  return static_cast<int>(items.size());
}

/// Checks every sampler in a template; returns the most alternatives of any choice.
int checkTemplate(const Reporter& rep, const YAML::Node& n, const std::string& path) {
  if (isForeignSampler(n)) {
    const std::string k = n.begin()->first.Scalar();
    rep.failAt(n.begin()->first, childPath(path, k),
               "unknown distribution kind '" + k + "'; expected one of: " + join(kSamplerKinds));
  }
  int most = 1;
  if (const auto kind = samplerKind(n)) {
    most = checkSampler(rep, n, path, *kind);
    if (*kind == "choice")
      for (size_t i = 0; i < n["choice"].size(); ++i)
        most = std::max(most, checkTemplate(rep, n["choice"][i], path));
    return most;
  }
  if (n.IsMap()) {
    for (const auto& kv : n) {
      if (kv.first.IsScalar() && (kv.first.Scalar() == "clip" || kv.first.Scalar() == "weights"))
        rep.failAt(kv.first, childPath(path, kv.first.Scalar()),
                   "'" + kv.first.Scalar() +
                       "' without a sampler; expected one of: " + join(kSamplerKinds));
      most = std::max(most, checkTemplate(rep, kv.second, childPath(path, kv.first.Scalar())));
    }
  } else if (n.IsSequence()) {
    for (size_t i = 0; i < n.size(); ++i)
      most = std::max(most, checkTemplate(rep, n[i], path + "[" + std::to_string(i) + "]"));
  }
  return most;
}

std::string formatDouble(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  std::string s = buf;
  if (s == "-0") s = "0";
  return s;
}

/// Load-time probe: every choice takes alternative `alternative` (modulo its size), every range
/// its low or high end, so that whatever a sample can draw has been read by the scenario loader.
struct Probe {
  int alternative = 0;
  bool high = false;
};

/// Resolves template nodes for one sample: samplers are drawn, everything else is copied. The
/// position in the distribution file of every value written is kept, so that an error the
/// scenario loader finds in a sample is reported at the line that produced the value.
class Resolver {
 public:
  Resolver(std::uint64_t base, const Probe* probe) : base_(base), probe_(probe) {}

  YAML::Node resolve(const YAML::Node& t, const std::string& path) {
    marks_[path] = t.Mark();
    if (const auto kind = samplerKind(t)) return draw(t, path, *kind);
    if (t.IsMap()) {
      YAML::Node out(YAML::NodeType::Map);
      for (const auto& kv : t) {
        const std::string key = kv.first.Scalar();
        out[key] = resolve(kv.second, childPath(path, key));
      }
      return out;
    }
    if (t.IsSequence()) {
      YAML::Node out(YAML::NodeType::Sequence);
      for (size_t i = 0; i < t.size(); ++i)
        out.push_back(resolve(t[i], path + "[" + std::to_string(i) + "]"));
      return out;
    }
    return YAML::Clone(t);
  }

  /// Where in the distribution the value at a scenario path came from: the longest recorded
  /// path that is the field or one of its parents.
  std::optional<YAML::Mark> markOf(std::string field) const {
    while (true) {
      const auto it = marks_.find(field);
      if (it != marks_.end() && !it->second.is_null()) return it->second;
      const size_t cut = field.find_last_of(".[");
      if (cut == std::string::npos || cut == 0) return std::nullopt;
      field.resize(cut);
    }
  }
  /// A uniform number in [0, 1) of its own stream, for the generator's internal choices.
  double uniform01(const std::string& path) const {
    if (probe_) return probe_->high ? 0.999 : 0.0;
    return stream(path).uniform01();
  }
  bool probing() const { return probe_ != nullptr; }

  /// The value drawn at a path ("" when none was).
  std::string drawnAt(const std::string& path) const {
    const auto it = drawn_.find(path);
    return it == drawn_.end() ? std::string() : it->second;
  }

 private:
  Stream stream(const std::string& path) const {
    std::uint64_t s = base_ ^ fnv1a(path);
    return Stream(splitmix64(s));
  }

  YAML::Node draw(const YAML::Node& t, const std::string& path, const std::string& kind) {
    Stream rng = stream(path);
    YAML::Node out;
    if (kind == "choice") {
      const size_t i = pick(t, rng);
      drawn_[path] = "choice " + std::to_string(i);
      return resolve(t["choice"][i], path);
    }
    if (kind == "int_uniform") {
      const long long a = t[kind][0].as<long long>(), b = t[kind][1].as<long long>();
      const long long v =
          probe_ ? (probe_->high ? b : a)
                 : a + std::min(b - a, static_cast<long long>(rng.uniform01() * double(b - a + 1)));
      out = std::to_string(v);
    } else {
      out = formatDouble(number(t, kind, rng));
    }
    drawn_[path] = out.Scalar();
    return out;
  }

  double number(const YAML::Node& t, const std::string& kind, Stream& rng) const {
    if (kind == "uniform") {
      const double a = t[kind][0].as<double>(), b = t[kind][1].as<double>();
      return probe_ ? (probe_->high ? b : a) : a + (b - a) * rng.uniform01();
    }
    const double mu = t["normal"][0].as<double>(), sigma = t["normal"][1].as<double>();
    const YAML::Node clip = t["clip"];
    if (probe_) return clip ? clip[probe_->high ? 1 : 0].as<double>() : mu;
    const double v = mu + sigma * rng.normal();
    return clip ? std::clamp(v, clip[0].as<double>(), clip[1].as<double>()) : v;
  }

  size_t pick(const YAML::Node& t, Stream& rng) const {
    const YAML::Node items = t["choice"];
    if (probe_) return size_t(probe_->alternative) % items.size();
    std::vector<double> w(items.size(), 1.0);
    if (t["weights"])
      for (size_t i = 0; i < w.size(); ++i) w[i] = t["weights"][i].as<double>();
    double sum = 0;
    for (double x : w) sum += x;
    double u = rng.uniform01() * sum;
    for (size_t i = 0; i < w.size(); ++i) {
      if (u < w[i]) return i;
      u -= w[i];
    }
    for (size_t i = w.size(); i-- > 0;)
      if (w[i] > 0) return i;
    return 0;
  }

  std::uint64_t base_;
  const Probe* probe_;
  std::map<std::string, YAML::Mark> marks_;
  std::map<std::string, std::string> drawn_;
};

// ------------------------------------------------------------------------------------------
// The road generator's settings, drawn for one sample

const std::vector<std::string> kTopKeys = {"name", "description", "splits",
                                           "road", "drive",       "scenario"};
const std::vector<std::string> kRoadKeys = {
    "layout",    "lanes_per_direction", "lane_width_m", "one_way",
    "speed_mps", "min_length_m",        "piece",        "grid"};
const std::vector<std::string> kPieceKeys = {"kind",         "length_m",  "radius_m",
                                             "transition_m", "grade_pct", "turn"};
const std::vector<std::string> kGridKeys = {"blocks", "block_m", "traffic_lights", "turn",
                                            "turn_block"};
const std::vector<std::string> kDriveKeys = {"lane_changes", "change_duration_s"};
constexpr int kMaxPieces = 60;
constexpr double kRouteMarginM = 60.0;  // m past the last frame's position (ours)

/// Typed reads of the values of one generator section, drawn through the resolver; an error
/// is reported at the value's line in the distribution, with what was drawn.
class SectionReader {
 public:
  SectionReader(const Reporter& rep, Resolver& r, YAML::Node section, std::string path)
      : rep_(rep), r_(r), section_(std::move(section)), path_(std::move(path)) {}

  bool has(const std::string& key) const { return section_.IsMap() && section_[key]; }

  double number(const std::string& key, double lo, double hi, double dflt) {
    if (!has(key)) return dflt;
    const YAML::Node v = value(key);
    double x = 0;
    if (!v.IsScalar() || !YAML::convert<double>::decode(v, x) || !(x >= lo && x <= hi))
      fail(key, v, "expected a number in [" + formatDouble(lo) + ", " + formatDouble(hi) + "]");
    return x;
  }
  long long integer(const std::string& key, long long lo, long long hi, long long dflt) {
    if (!has(key)) return dflt;
    const YAML::Node v = value(key);
    long long x = 0;
    if (!v.IsScalar() || !YAML::convert<long long>::decode(v, x) || x < lo || x > hi)
      fail(key, v,
           "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return x;
  }
  bool boolean(const std::string& key, bool dflt) {
    if (!has(key)) return dflt;
    const YAML::Node v = value(key);
    bool x = false;
    if (!v.IsScalar() || !YAML::convert<bool>::decode(v, x))
      fail(key, v, "expected a boolean (true or false)");
    return x;
  }
  std::string word(const std::string& key, const std::vector<std::string>& allowed,
                   const std::string& dflt) {
    if (!has(key)) return dflt;
    const YAML::Node v = value(key);
    if (!v.IsScalar() || std::find(allowed.begin(), allowed.end(), v.Scalar()) == allowed.end())
      fail(key, v, "expected one of: " + join(allowed));
    return v.Scalar();
  }

 private:
  YAML::Node value(const std::string& key) {
    return r_.resolve(section_[key], childPath(path_, key));
  }
  [[noreturn]] void fail(const std::string& key, const YAML::Node& drawn, const std::string& what) {
    const std::string got =
        drawn.IsScalar() ? drawn.Scalar() : std::string("a ") + (drawn.IsMap() ? "map" : "list");
    rep_.failAt(section_[key], childPath(path_, key), what + " (drawn: " + got + ")");
  }

  const Reporter& rep_;
  Resolver& r_;
  YAML::Node section_;
  std::string path_;
};

RoadPiece drawPiece(const Reporter& rep, Resolver& r, const YAML::Node& piece, int index) {
  const std::string path = "road.piece[" + std::to_string(index) + "]";
  SectionReader in(rep, r, piece, path);
  RoadPiece p;
  const std::string kind = in.word("kind", {"straight", "curve", "s_bend"}, "straight");
  p.kind = kind == "curve"    ? RoadPiece::Kind::kCurve
           : kind == "s_bend" ? RoadPiece::Kind::kSBend
                              : RoadPiece::Kind::kStraight;
  p.length_m = in.number("length_m", 1, 5000, 150);
  p.radius_m = in.number("radius_m", 30, 100000, 500);
  p.transition_m = in.number("transition_m", 0, 500, 30);
  p.grade_pct = in.number("grade_pct", -12, 12, 0);
  const std::string turn =
      in.word("turn", {"left", "right"}, r.uniform01(path + ".turn") < 0.5 ? "left" : "right");
  p.left = turn == "left";
  return p;
}

GridLayout drawGrid(const Reporter& rep, Resolver& r, const YAML::Node& grid, double needed_m) {
  SectionReader in(rep, r, grid, "road.grid");
  GridLayout g;
  g.block_m = in.number("block_m", 30, 1000, 120);
  // Enough blocks for the drive when the distribution does not fix them.
  const long long fit =
      std::clamp<long long>(std::llround(std::ceil(needed_m / g.block_m)) + 1, 2, 20);
  g.blocks = static_cast<int>(in.integer("blocks", 1, 20, fit));
  g.traffic_lights = in.boolean("traffic_lights", false);
  const std::string turn = in.word("turn", {"none", "left", "right"}, "none");
  g.turn = turn == "left"    ? GridLayout::Turn::kLeft
           : turn == "right" ? GridLayout::Turn::kRight
                             : GridLayout::Turn::kNone;
  const long long dflt =
      1 + std::min<long long>(g.blocks - 1,
                              std::llround(std::floor(r.uniform01("road.grid.turn_block") *
                                                      std::max(1, g.blocks - 1))));
  g.turn_block = static_cast<int>(in.integer("turn_block", 1, g.blocks, dflt));
  return g;
}

RoadSpec drawRoad(const Reporter& rep, Resolver& r, const YAML::Node& road, double needed_m) {
  SectionReader in(rep, r, road, "road");
  RoadSpec spec;
  spec.layout = in.word("layout", {"sequence", "grid"}, "sequence") == "grid"
                    ? RoadSpec::Layout::kGrid
                    : RoadSpec::Layout::kSequence;
  spec.lanes_per_direction = static_cast<int>(in.integer("lanes_per_direction", 1, 4, 1));
  spec.lane_width_m = in.number("lane_width_m", 2.5, 4.5, 3.5);
  spec.one_way = in.boolean("one_way", false) && spec.layout == RoadSpec::Layout::kSequence;
  spec.speed_mps = in.number("speed_mps", 1, 70, 13.89);
  const double want = std::max(in.number("min_length_m", 0, 20000, 0), needed_m);
  if (spec.layout == RoadSpec::Layout::kGrid) {
    spec.grid = drawGrid(rep, r, road["grid"], needed_m);
    return spec;
  }
  double length = 0;
  while (length < want) {
    if (spec.pieces.size() >= size_t(kMaxPieces))
      rep.failAt(road, "road",
                 "the drive needs " + formatDouble(want) + " m of road, more than " +
                     std::to_string(kMaxPieces) + " pieces give; lengthen the pieces");
    spec.pieces.push_back(drawPiece(rep, r, road["piece"], static_cast<int>(spec.pieces.size())));
    length += pieceLength(spec.pieces.back());
  }
  return spec;
}

// ------------------------------------------------------------------------------------------
// One sample

double numberOr(const YAML::Node& map, const std::string& key, double dflt) {
  double v = dflt;
  if (map.IsMap() && map[key] && map[key].IsScalar()) YAML::convert<double>::decode(map[key], v);
  return std::isfinite(v) ? v : dflt;
}

std::uint64_t sampleBase(const std::string& name, std::uint32_t seed) {
  std::uint64_t s = fnv1a(name) ^ (std::uint64_t(seed) * 0x9E3779B97F4A7C15ull);
  return splitmix64(s);
}

std::string sampleName(const Distribution& d, std::uint32_t seed) {
  return d.name + "_" + std::to_string(seed);
}

/// Lane changes on a multi-lane generated road: spread over the drive, away from the right
/// lane first, each `change_duration_s` long.
YAML::Node laneChanges(const Reporter& rep, Resolver& r, const YAML::Node& drive, int lanes,
                       long long depart_lane, double duration_s) {
  SectionReader in(rep, r, drive, "drive");
  const long long n = in.integer("lane_changes", 0, 6, 0);
  const double dur = in.number("change_duration_s", 1, 10, 3);
  YAML::Node list(YAML::NodeType::Sequence);
  long long lane = depart_lane;
  for (long long i = 0; i < n && lanes > 1; ++i) {
    const double at = duration_s * double(i + 1) / double(n + 1);
    if (at + dur > duration_s) break;
    const bool left = lane + 1 < lanes;
    lane += left ? 1 : -1;
    YAML::Node m(YAML::NodeType::Map);
    m["at_s"] = formatDouble(at);
    m["change_lane"] = left ? "left" : "right";
    m["duration_s"] = formatDouble(dur);
    list.push_back(m);
  }
  return list;
}

struct SampleText {
  std::string name;
  std::string scenario_yaml;
  std::string nodes_xml, edges_xml;  // empty without a generated road
  RoadSpec road;
};

/// The ego map of a sample on a generated road: the route first, the template's keys, the lane
/// taken modulo the road's lanes, generated lane changes unless the template has manoeuvres.
YAML::Node egoOnRoad(const Reporter& rep, Resolver& r, const DistributionData& data,
                     const YAML::Node& ego_t, const GeneratedRoad& road, const RoadSpec& spec,
                     double duration_s) {
  YAML::Node ego(YAML::NodeType::Map);
  YAML::Node route(YAML::NodeType::Sequence);
  for (const std::string& e : road.route) route.push_back(e);
  ego["route"] = route;
  long long lane = 0;
  if (ego_t.IsMap())
    for (const auto& kv : ego_t) ego[kv.first.Scalar()] = kv.second;
  if (ego["depart_lane"] && YAML::convert<long long>::decode(ego["depart_lane"], lane) && lane >= 0)
    ego["depart_lane"] = std::to_string(lane % spec.lanes_per_direction);
  lane = lane % spec.lanes_per_direction;
  // SUMO refuses a departure faster than the lane allows.
  double v = 0;
  if (ego["depart_speed_mps"] && YAML::convert<double>::decode(ego["depart_speed_mps"], v) &&
      v > spec.speed_mps)
    ego["depart_speed_mps"] = formatDouble(spec.speed_mps);
  if (!ego["maneuvers"] && spec.layout == RoadSpec::Layout::kSequence && data.has_drive) {
    const YAML::Node m =
        laneChanges(rep, r, data.drive, spec.lanes_per_direction, lane, duration_s);
    if (m.size() > 0) ego["maneuvers"] = m;
  }
  return ego;
}

SampleText drawSample(const Reporter& rep, const Distribution& d, std::uint32_t seed, Resolver& r) {
  const DistributionData& data = *d.data;
  SampleText out;
  out.name = sampleName(d, seed);
  const YAML::Node sc = r.resolve(data.scenario, "");
  YAML::Node doc(YAML::NodeType::Map);
  doc["name"] = out.name;
  // 31 bits: SUMO and netconvert take a signed int seed.
  doc["seed"] = std::to_string(std::uint32_t(sampleBase(d.name, seed) >> 33));
  std::optional<GeneratedRoad> road;
  if (data.has_road) {
    const double duration = numberOr(sc, "duration_s", 30);
    const YAML::Node ego = sc["ego"];
    const double needed = numberOr(ego, "depart_pos_m", 0) +
                          numberOr(ego, "max_speed_mps", 13.89) * duration + kRouteMarginM;
    out.road = drawRoad(rep, r, data.road, needed);
    road = generateRoad(out.road);
    out.nodes_xml = road->nodes_xml;
    out.edges_xml = road->edges_xml;
  }
  for (const auto& kv : sc) {
    const std::string key = kv.first.Scalar();
    if (key == "ego" && road) {
      YAML::Node net(YAML::NodeType::Map);
      net["nodes"] = "networks/" + out.name + ".nod.xml";
      net["edges"] = "networks/" + out.name + ".edg.xml";
      doc["network"] = net;
      doc["ego"] =
          egoOnRoad(rep, r, data, kv.second, *road, out.road, numberOr(sc, "duration_s", 30));
      continue;
    }
    doc[key] = kv.second;
  }
  YAML::Emitter em;
  em << doc;
  out.scenario_yaml = "# Sampled by `ades sample` from " +
                      fs::path(d.source_file).filename().string() + " (distribution " + d.name +
                      "), sample seed " + std::to_string(seed) + ". Do not edit; sample again.\n" +
                      em.c_str() + "\n";
  return out;
}

// ------------------------------------------------------------------------------------------
// Writing and checking samples

/// The part of a ScenarioError's message after "file:line:column: field: ".
std::string whatOf(const ScenarioError& e) {
  const std::string msg = e.what();
  const std::string tag = e.field() + ": ";
  const size_t at = msg.find(tag);
  return at == std::string::npos ? msg : msg.substr(at + tag.size());
}

/// Reports a sample's scenario error at the distribution's line of the value.
[[noreturn]] void failAtSource(const Reporter& rep, const DistributionData& data,
                               const ScenarioError& e, const Resolver& r,
                               const std::string& context) {
  const std::string field = e.field();
  const bool generated = field.rfind("network", 0) == 0 || field.rfind("ego.route", 0) == 0;
  if (const auto mark = r.markOf(field); mark && !generated) {
    const std::string drawn = r.drawnAt(field);
    rep.fail(*mark, "scenario." + field,
             whatOf(e) + " (" + context + (drawn.empty() ? "" : ", drawn: " + drawn) + ")");
  }
  rep.fail(data.has_road ? data.road_mark : YAML::Mark::null_mark(), "scenario." + field,
           whatOf(e) + " (" + context + ", in the generated " + e.file() + ")");
}

void writeText(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw ScenarioError(path.string(), 0, 0, "(file)", "cannot write " + path.string());
}

/// Writes one sample into dir (and dir/networks); returns its scenario path.
fs::path writeSample(const SampleText& s, const fs::path& dir) {
  const fs::path yaml = dir / (s.name + ".yaml");
  if (!s.nodes_xml.empty()) {
    fs::create_directories(dir / "networks");
    writeText(dir / "networks" / (s.name + ".nod.xml"), s.nodes_xml);
    writeText(dir / "networks" / (s.name + ".edg.xml"), s.edges_xml);
  }
  writeText(yaml, s.scenario_yaml);
  return yaml;
}

/// A scratch folder removed when it goes out of scope.
class ScratchDir {
 public:
  explicit ScratchDir(const fs::path& near, const std::string& tag) {
    path_ = near / ("." + tag + "-" + std::to_string(::getpid()));
    std::error_code ec;
    fs::remove_all(path_, ec);
    fs::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

std::string roadSummary(const RoadSpec& s) {
  std::string out =
      std::to_string(s.lanes_per_direction) + " lane(s) of " + formatDouble(s.lane_width_m) + " m";
  if (s.layout == RoadSpec::Layout::kGrid)
    return out + ", grid of " + std::to_string(s.grid.blocks) + " blocks of " +
           formatDouble(s.grid.block_m) + " m";
  for (size_t i = 0; i < s.pieces.size(); ++i)
    if (s.pieces[i].kind != RoadPiece::Kind::kStraight)
      out +=
          ", piece[" + std::to_string(i) + "] radius " + formatDouble(s.pieces[i].radius_m) + " m";
  return out;
}

/// Draws, writes and loads one sample in dir; with build_net, netconvert builds its road too.
fs::path makeSample(const Reporter& rep, const Distribution& d, std::uint32_t seed,
                    const Probe* probe, const fs::path& dir, bool build_net) {
  Resolver r(sampleBase(d.name, seed), probe);
  const std::string context =
      probe ? "a value this distribution can draw" : "sample seed " + std::to_string(seed);
  SampleText s;
  try {
    s = drawSample(rep, d, seed, r);
  } catch (const std::invalid_argument& e) {
    rep.fail(d.data->road_mark, "road", std::string(e.what()) + " (" + context + ")");
  }
  const fs::path yaml = writeSample(s, dir);
  Scenario sc;
  try {
    sc = loadScenario(yaml.string());
  } catch (const ScenarioError& e) {
    failAtSource(rep, *d.data, e, r, context);
  }
  if (build_net && !s.nodes_xml.empty()) {
    ScratchDir work(dir, "net-" + std::to_string(seed));
    try {
      buildNetwork(sc.network, work.path().string(), sc.seed);
    } catch (const NetworkBuildError& e) {
      std::string msg = e.what();
      if (msg.size() > 600) msg = msg.substr(0, 600) + " ...";
      rep.fail(d.data->road_mark, "road",
               context + ": netconvert rejected the generated road (" + roadSummary(s.road) +
                   "): " + msg);
    }
  }
  return yaml;
}

// ------------------------------------------------------------------------------------------
// Loading

bool isSplitName(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
  });
}

SplitSpec readSplit(const Reporter& rep, const YAML::Node& key, const YAML::Node& v) {
  const std::string name = key.Scalar();
  const std::string path = "splits." + name;
  if (!isSplitName(name)) rep.failAt(key, path, "expected a split name of [a-z0-9_]+");
  if (!v.IsMap() || v.size() == 0)
    rep.failAt(v.IsNull() ? key : v, path,
               "a split with no seeds; expected {seeds: [first, last]} "
               "or {seed_list: [...]}");
  checkKeys(rep, v, path, {"seeds", "seed_list"});
  if (v["seeds"] && v["seed_list"])
    rep.failAt(v["seed_list"], path + ".seed_list", "give either seeds or seed_list, not both");
  SplitSpec sp{name, {}, key.Mark().line + 1, key.Mark().column + 1};
  const auto seed = [&](const YAML::Node& n, const std::string& f) {
    long long x = -1;
    if (!n.IsScalar() || !YAML::convert<long long>::decode(n, x) || x < 0 || x > 4294967295LL)
      rep.failAt(n, f, "expected a seed, an integer in [0, 4294967295]");
    return std::uint32_t(x);
  };
  if (const YAML::Node r = v["seeds"]) {
    if (!r.IsSequence() || r.size() != 2) rep.failAt(r, path + ".seeds", "expected [first, last]");
    const std::uint32_t a = seed(r[0], path + ".seeds[0]"), b = seed(r[1], path + ".seeds[1]");
    if (a > b) rep.failAt(r, path + ".seeds", "expected [first, last] with first <= last");
    if (b - a >= 100000) rep.failAt(r, path + ".seeds", "expected at most 100000 seeds");
    for (std::uint64_t s = a; s <= b; ++s) sp.seeds.push_back(std::uint32_t(s));
  } else {
    const YAML::Node l = v["seed_list"];
    if (!l.IsSequence() || l.size() == 0)
      rep.failAt(l, path + ".seed_list", "a split with no seeds; expected a non-empty list");
    std::set<std::uint32_t> seen;
    for (size_t i = 0; i < l.size(); ++i) {
      const std::string f = path + ".seed_list[" + std::to_string(i) + "]";
      const std::uint32_t s = seed(l[i], f);
      if (!seen.insert(s).second) rep.failAt(l[i], f, "duplicate seed " + std::to_string(s));
      sp.seeds.push_back(s);
    }
  }
  return sp;
}

std::vector<SplitSpec> readSplits(const Reporter& rep, const YAML::Node& root) {
  const YAML::Node n = root["splits"];
  if (!n) rep.failAt(root, "splits", "missing required key 'splits'");
  if (!n.IsMap() || n.size() == 0)
    rep.failAt(n, "splits", "expected a map of splits, e.g. {dev: {seeds: [0, 49]}, test: ...}");
  std::vector<SplitSpec> out;
  std::map<std::uint32_t, std::string> owner;
  for (const auto& kv : n) {
    for (const SplitSpec& s : out)
      if (s.name == kv.first.Scalar())
        rep.failAt(kv.first, "splits." + s.name, "duplicate split '" + s.name + "'");
    SplitSpec sp = readSplit(rep, kv.first, kv.second);
    // Dev and test must never share a scene: a seed in two splits would leak test into dev.
    for (std::uint32_t s : sp.seeds)
      if (auto [it, fresh] = owner.emplace(s, sp.name); !fresh)
        rep.failAt(kv.second, "splits." + sp.name,
                   "seed " + std::to_string(s) + " is also in split '" + it->second +
                       "'; splits must not share seeds");
    out.push_back(std::move(sp));
  }
  return out;
}

void checkRoadSections(const Reporter& rep, const YAML::Node& root, DistributionData& data) {
  // Const copies: yaml-cpp's non-const operator[] may add the keys it looks up.
  const YAML::Node sc = data.scenario, road = data.road, drive = data.drive;
  for (const char* k : {"name", "seed"})
    if (sc[k])
      rep.failAt(sc[k], std::string("scenario.") + k,
                 "set by the sampler (name <distribution>_<seed>, seed drawn from both)");
  if (!data.has_road) {
    if (data.has_drive) rep.failAt(root["drive"], "drive", "needs a `road` generator");
    return;
  }
  data.road_mark = root["road"].Mark();
  if (!road.IsMap()) rep.failAt(road, "road", "expected a map with keys: " + join(kRoadKeys));
  checkKeys(rep, road, "road", kRoadKeys);
  if (road["piece"]) {
    if (!road["piece"].IsMap()) rep.failAt(road["piece"], "road.piece", "expected a map");
    checkKeys(rep, road["piece"], "road.piece", kPieceKeys);
  }
  if (road["grid"]) {
    if (!road["grid"].IsMap()) rep.failAt(road["grid"], "road.grid", "expected a map");
    checkKeys(rep, road["grid"], "road.grid", kGridKeys);
  }
  if (data.has_drive) {
    if (!drive.IsMap()) rep.failAt(drive, "drive", "expected a map");
    checkKeys(rep, drive, "drive", kDriveKeys);
  }
  if (sc["network"])
    rep.failAt(sc["network"], "scenario.network",
               "set by the `road` generator; remove one of them");
  if (!sc["ego"] || !sc["ego"].IsMap())
    rep.failAt(sc, "scenario.ego", "expected an `ego` map (its route comes from the road)");
  if (sc["ego"]["route"])
    rep.failAt(sc["ego"]["route"], "scenario.ego.route", "set by the `road` generator");
}

YAML::Node readRoot(const std::string& path, const Reporter& rep) {
  std::ifstream in(path, std::ios::binary);
  if (!in.is_open()) throw ScenarioError(path, 0, 0, "(file)", "cannot read " + path);
  std::ostringstream text;
  text << in.rdbuf();
  std::vector<YAML::Node> docs;
  try {
    docs = YAML::LoadAll(text.str());
  } catch (const YAML::Exception& e) {
    rep.fail(e.mark, "(syntax)", e.msg);
  }
  if (docs.empty())
    rep.fail(YAML::Mark::null_mark(), "(root)",
             "empty distribution; expected a map with keys: " + join(kTopKeys));
  if (docs.size() > 1) rep.failAt(docs[1], "(root)", "expected a single YAML document");
  if (!docs[0].IsMap())
    rep.failAt(docs[0], "(root)", "expected a map with keys: " + join(kTopKeys));
  return docs[0];
}

Distribution readDistribution(const Reporter& rep, const YAML::Node& root, const fs::path& abs) {
  checkKeys(rep, root, "", kTopKeys);
  Distribution d;
  d.source_file = abs.string();
  const YAML::Node name = root["name"];
  if (!name) rep.failAt(root, "name", "missing required key 'name'");
  d.name = name.IsScalar() ? name.Scalar() : "";
  if (d.name.empty() || !std::all_of(d.name.begin(), d.name.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
      }))
    rep.failAt(name, "name", "expected a name of [A-Za-z0-9_-]+");
  d.splits = readSplits(rep, root);
  for (const auto& kv : root)
    if (kv.first.Scalar() == "splits")
      d.splits_line = kv.first.Mark().line + 1, d.splits_column = kv.first.Mark().column + 1;
  auto data = std::make_shared<DistributionData>();
  data->scenario = root["scenario"];
  if (!data->scenario) rep.failAt(root, "scenario", "missing required key 'scenario'");
  if (!data->scenario.IsMap())
    rep.failAt(data->scenario, "scenario", "expected a scenario template (a map)");
  // Assigned only when present: yaml-cpp throws on assigning a missing node.
  data->has_road = bool(root["road"]);
  data->has_drive = bool(root["drive"]);
  if (data->has_road) data->road = root["road"];
  if (data->has_drive) data->drive = root["drive"];
  checkRoadSections(rep, root, *data);
  data->max_alternatives = checkTemplate(rep, data->scenario, "scenario");
  for (const char* k : {"road", "drive"})
    if (root[k])
      data->max_alternatives = std::max(data->max_alternatives, checkTemplate(rep, root[k], k));
  d.data = std::move(data);
  return d;
}

/// Every choice alternative and both ends of every range through the scenario loader, so a
/// value no sample could use is an error at load, at its line.
void probe(const Reporter& rep, const Distribution& d) {
  ScratchDir dir(fs::temp_directory_path(), "ades-probe-" + d.name);
  for (int alt = 0; alt < d.data->max_alternatives; ++alt)
    for (bool high : {false, true}) {
      const Probe p{alt, high};
      const fs::path sub = dir.path() / (std::to_string(alt) + (high ? "h" : "l"));
      fs::create_directories(sub);
      makeSample(rep, d, 0, &p, sub, false);
    }
}

}  // namespace

Distribution loadDistribution(const std::string& path) {
  std::error_code ec;
  fs::path abs = fs::absolute(fs::path(path), ec).lexically_normal();
  if (!fs::is_regular_file(abs, ec))
    throw ScenarioError(path, 0, 0, "(file)", "file not found: " + abs.string());
  const Reporter rep(path);
  try {
    Distribution d = readDistribution(rep, readRoot(abs.string(), rep), abs);
    probe(rep, d);
    return d;
  } catch (const YAML::Exception& e) {
    rep.fail(e.mark, "(yaml)", e.msg);
  }
}

const SplitSpec& findSplit(const Distribution& d, const std::string& split) {
  for (const SplitSpec& s : d.splits)
    if (s.name == split) return s;
  std::vector<std::string> names;
  for (const SplitSpec& s : d.splits) names.push_back(s.name);
  throw ScenarioError(d.source_file, d.splits_line, d.splits_column, "splits",
                      "no split '" + split + "'; this distribution has: " + join(names));
}

std::vector<SampledScenario> sampleScenarios(const Distribution& d,
                                             const std::vector<std::uint32_t>& seeds,
                                             const std::string& out_dir, const SampleOptions& opt) {
  const Reporter rep(d.source_file);
  const fs::path out = fs::absolute(fs::path(out_dir)).lexically_normal();
  const fs::path parent = out.has_filename() ? out.parent_path() : out.parent_path().parent_path();
  fs::create_directories(parent);
  ScratchDir tmp(parent, out.filename().string() + ".sampling");
  std::vector<SampledScenario> done;
  for (std::uint32_t seed : seeds) {
    makeSample(rep, d, seed, nullptr, tmp.path(), opt.build_networks);
    done.push_back({seed, sampleName(d, seed), (out / (sampleName(d, seed) + ".yaml")).string()});
    if (opt.progress) opt.progress(done.size(), seeds.size());
  }
  // Every seed succeeded: move the files in (a rerun into the same folder replaces them).
  fs::create_directories(out / "networks");
  for (const auto& entry : fs::recursive_directory_iterator(tmp.path())) {
    if (!entry.is_regular_file()) continue;
    const fs::path rel = fs::relative(entry.path(), tmp.path());
    fs::rename(entry.path(), out / rel);
  }
  if (fs::is_empty(out / "networks")) fs::remove(out / "networks");
  return done;
}

std::vector<SampledScenario> sampleSplit(const std::string& path, const std::string& split,
                                         const std::string& out_dir, const SampleOptions& opt) {
  const Distribution d = loadDistribution(path);
  return sampleScenarios(d, findSplit(d, split).seeds, out_dir, opt);
}

}  // namespace ades::sim
