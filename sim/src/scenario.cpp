#include "ades/sim/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include "ades/sim/sign_catalog.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <tuple>

namespace ades::sim {

ScenarioError::ScenarioError(std::string file, int line, int column, std::string field,
                             std::string what)
    : std::runtime_error(file + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " +
                         field + ": " + what),
      file_(std::move(file)),
      line_(line),
      column_(column),
      field_(std::move(field)) {}

namespace {

namespace fs = std::filesystem;

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& s : items) {
    if (!out.empty()) out += ", ";
    out += s;
  }
  return out;
}

std::string formatNumber(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

/// An interval of accepted values; hi = +inf means unbounded above.
struct Range {
  double lo;
  double hi;
  bool lo_open = false;
  bool hi_open = false;

  bool contains(double v) const {
    // Written so that NaN is never contained.
    const bool above = lo_open ? v > lo : v >= lo;
    const bool below = hi_open ? v < hi : v <= hi;
    return above && below;
  }
  std::string describe() const {
    if (lo == -kInf && hi == kInf) return "(finite)";
    if (hi == kInf) return (lo_open ? "> " : ">= ") + formatNumber(lo);
    return std::string("in ") + (lo_open ? "(" : "[") + formatNumber(lo) + ", " + formatNumber(hi) +
           (hi_open ? ")" : "]");
  }
};

/// One key/value pair of a map, with the dotted path of the value.
struct Entry {
  YAML::Node key;
  YAML::Node value;
  std::string path;
};

/// Reports problems at a node of the file being read.
class Reporter {
 public:
  explicit Reporter(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const YAML::Mark& mark, const std::string& field,
                         const std::string& what) const {
    // yaml-cpp marks are 0-based; a null mark (no position known) is reported at 1:1.
    const int line = mark.is_null() ? 1 : mark.line + 1;
    const int column = mark.is_null() ? 1 : mark.column + 1;
    throw ScenarioError(file_, line, column, field, what);
  }
  [[noreturn]] void failAt(const YAML::Node& node, const std::string& field,
                           const std::string& what) const {
    fail(node.Mark(), field, what);
  }
  /// Errors about a value are reported at the value, except an empty value (`key:` with nothing
  /// after it), which has no position of its own and is reported at its key.
  [[noreturn]] void failValue(const Entry& e, const std::string& what) const {
    const YAML::Mark vm = e.value.Mark();
    const YAML::Mark km = e.key.Mark();
    if (e.value.IsNull() && (vm.is_null() || vm.line != km.line)) fail(km, e.path, what);
    fail(vm, e.path, what);
  }

 private:
  std::string file_;
};

/// A map whose keys have been checked against the keys it may hold.
class MapView {
 public:
  MapView(const Reporter& rep, const YAML::Node& map, std::string path,
          const std::vector<std::string>& allowed)
      : rep_(rep), map_(map), path_(std::move(path)) {
    for (const auto& kv : map) {
      // Copies: the iterator's pair is a temporary.
      const YAML::Node key = kv.first;
      if (!key.IsScalar()) rep_.failAt(key, pathOf("?"), "expected a key name (a string)");
      const std::string name = key.Scalar();
      bool known = false;
      for (const std::string& a : allowed) known = known || a == name;
      if (!known) {
        rep_.failAt(key, pathOf(name),
                    "unknown key '" + name + "'; expected one of: " + join(allowed));
      }
      for (const Entry& prev : entries_) {
        if (prev.key.Scalar() == name) {
          rep_.failAt(key, pathOf(name),
                      "duplicate key '" + name + "' (first given at line " +
                          std::to_string(prev.key.Mark().line + 1) + ")");
        }
      }
      entries_.push_back({key, kv.second, pathOf(name)});
    }
  }

  std::optional<Entry> get(const std::string& key) const {
    for (const Entry& e : entries_) {
      if (e.key.Scalar() == key) return e;
    }
    return std::nullopt;
  }
  Entry require(const std::string& key) const {
    if (auto e = get(key)) return *e;
    rep_.failAt(map_, pathOf(key), "missing required key '" + key + "'");
  }
  const std::vector<Entry>& entries() const { return entries_; }

 private:
  std::string pathOf(const std::string& key) const {
    return path_.empty() ? key : path_ + "." + key;
  }

  const Reporter& rep_;
  YAML::Node map_;
  std::string path_;
  std::vector<Entry> entries_;
};

/// Typed reads of entry values; each reports a failure at the value.
class Reader {
 public:
  Reader(const Reporter& rep, fs::path dir) : rep_(rep), dir_(std::move(dir)) {}

  const Reporter& reporter() const { return rep_; }

  MapView map(const Entry& e, const std::vector<std::string>& allowed) const {
    if (!e.value.IsMap()) rep_.failValue(e, "expected a map with keys: " + join(allowed));
    return MapView(rep_, e.value, e.path, allowed);
  }

  double number(const Entry& e, const Range& r) const {
    double v = 0.0;
    // A quoted scalar (tag "!") is a string, not a number.
    if (!e.value.IsScalar() || e.value.Tag() == "!" || !YAML::convert<double>::decode(e.value, v)) {
      rep_.failValue(e, "expected a number " + r.describe());
    }
    if (!std::isfinite(v) || !r.contains(v)) rep_.failValue(e, "expected a number " + r.describe());
    return v;
  }

  long long integer(const Entry& e, long long lo, long long hi) const {
    const std::string expected = hi == INT_MAX ? "expected an integer >= " + std::to_string(lo)
                                               : "expected an integer in [" + std::to_string(lo) +
                                                     ", " + std::to_string(hi) + "]";
    long long v = 0;
    if (!e.value.IsScalar() || e.value.Tag() == "!" ||
        !YAML::convert<long long>::decode(e.value, v) || v < lo || v > hi) {
      rep_.failValue(e, expected);
    }
    return v;
  }

  bool boolean(const Entry& e) const {
    bool v = false;
    if (!e.value.IsScalar() || e.value.Tag() == "!" || !YAML::convert<bool>::decode(e.value, v)) {
      rep_.failValue(e, "expected a boolean (true or false)");
    }
    return v;
  }

  std::string string(const Entry& e, const std::string& expected) const {
    if (!e.value.IsScalar() || e.value.Scalar().empty()) rep_.failValue(e, "expected " + expected);
    return e.value.Scalar();
  }

  /// A file path, resolved against the scenario's folder; the file must exist.
  std::string file(const Entry& e) const {
    const std::string s = string(e, "a file path");
    fs::path p(s);
    if (p.is_relative()) p = dir_ / p;
    p = p.lexically_normal();
    std::error_code ec;
    if (!fs::is_regular_file(p, ec)) rep_.failValue(e, "file not found: " + p.string());
    return p.string();
  }

 private:
  const Reporter& rep_;
  fs::path dir_;
};

/// True when n is a plain YAML number (not a quoted string), stored in out.
bool plainNumber(const YAML::Node& n, double& out) {
  return n.IsScalar() && n.Tag() != "!" && YAML::convert<double>::decode(n, out) &&
         std::isfinite(out);
}

/// A number in r (a fixed value) or [min, max] with both in r and min <= max.
UniformRange readRange(const Reader& rd, const Entry& e, const Range& r) {
  const std::string expected = "expected a number " + r.describe() + " or [min, max] with both " +
                               r.describe() + " and min <= max";
  double a = 0.0, b = 0.0;
  if (e.value.IsScalar()) {
    if (!plainNumber(e.value, a) || !r.contains(a)) rd.reporter().failValue(e, expected);
    return UniformRange(a);
  }
  const YAML::Node& v = e.value;
  if (!v.IsSequence() || v.size() != 2 || !plainNumber(v[0], a) || !plainNumber(v[1], b) ||
      !r.contains(a) || !r.contains(b) || a > b) {
    rd.reporter().failValue(e, expected);
  }
  return UniformRange(a, b);
}

/// An integer in [lo, hi] (a fixed value) or [min, max] with lo <= min <= max <= hi.
IntRange readIntRange(const Reader& rd, const Entry& e, int lo, int hi) {
  const std::string in = "in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  const std::string expected =
      "expected an integer " + in + " or [min, max] of integers " + in + " with min <= max";
  const auto integer = [&](const YAML::Node& n, long long& out) {
    return n.IsScalar() && n.Tag() != "!" && YAML::convert<long long>::decode(n, out) &&
           out >= lo && out <= hi;
  };
  long long a = 0, b = 0;
  if (e.value.IsScalar()) {
    if (!integer(e.value, a)) rd.reporter().failValue(e, expected);
    return {static_cast<int>(a), static_cast<int>(a)};
  }
  const YAML::Node& v = e.value;
  if (!v.IsSequence() || v.size() != 2 || !integer(v[0], a) || !integer(v[1], b) || a > b) {
    rd.reporter().failValue(e, expected);
  }
  return {static_cast<int>(a), static_cast<int>(b)};
}

/// [r, g, b] with each in r.
std::array<double, 3> readTriple(const Reader& rd, const Entry& e, const Range& r) {
  const std::string expected = "expected [r, g, b] with each " + r.describe();
  std::array<double, 3> c{};
  const YAML::Node& v = e.value;
  bool ok = v.IsSequence() && v.size() == 3;
  for (size_t k = 0; ok && k < 3; ++k) ok = plainNumber(v[k], c[k]) && r.contains(c[k]);
  if (!ok) rd.reporter().failValue(e, expected);
  return c;
}

Rgb toRgb(const std::array<double, 3>& c) {
  return {static_cast<float>(c[0]), static_cast<float>(c[1]), static_cast<float>(c[2])};
}

bool isNameChar(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '-';
}

bool isOptionChar(char c) {
  return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '.' || c == '-';
}

const std::vector<std::string> kTopKeys = {
    "name",     "seed",     "duration_s", "network", "ego",     "camera",
    "lighting", "markings", "signs",      "scatter", "traffic", "scenery",
    "tunnels",  "sensor",   "sumo",       "expect",  "methods"};
const std::vector<std::string> kExpectKeys = {"min", "max"};
const std::vector<std::string> kNetworkKeys = {"nodes",       "edges", "net",
                                               "netgenerate", "osm",   "opendrive"};
const std::vector<std::string> kNetgenerateKeys = {"type", "options"};
const std::vector<std::string> kNetgenerateTypes = {"grid", "spider", "rand"};
const std::vector<std::string> kEgoKeys = {"route",        "depart_speed_mps", "max_speed_mps",
                                           "depart_pos_m", "depart_lane",      "maneuvers"};
const std::vector<std::string> kManeuverKeys = {"at_s",    "change_lane", "speed_mps",
                                                "drift_m", "duration_s",  "accel_duration_s"};
const std::vector<std::string> kCameraKeys = {
    "resolution", "hfov_deg", "mount_height_m", "pitch_deg", "forward_offset_m", "lateral_offset_m",
    "k1",         "k2"};
const std::vector<std::string> kLightingKeys = {"preset",          "sun_elevation_deg",
                                                "sun_azimuth_deg", "sun_intensity",
                                                "ambient",         "exposure",
                                                "fog_density",     "rain",
                                                "shadows",         "headlight_intensity",
                                                "lamp_intensity",  "retroreflection"};
const std::vector<std::string> kMarkingKeys = {
    "preset", "line_width_m",  "dash_length_m", "gap_length_m",   "centre_dashed",
    "wear",   "fade",          "missing",       "patches_per_km", "road_albedo",
    "colour", "centre_colour", "double_centre", "double_gap_m"};
const std::vector<std::string> kSignKeys = {
    "class",   "edge",        "pos_m",    "side",     "lateral_offset_m", "mount_height_m",
    "yaw_deg", "face_size_m", "fade",     "tilt_deg", "hue_shift_deg",    "rim_dark",
    "grime",   "stickers",    "bend_deg", "retro"};
const std::vector<std::string> kSides = {"right", "left"};
const std::vector<std::string> kScatterKeys = {
    "enabled",        "spacing_m", "mix",      "face_size_m", "left_fraction", "lateral_offset_m",
    "mount_height_m", "yaw_deg",   "tilt_deg", "fade",        "hue_shift_deg", "rim_dark",
    "grime",          "bend_deg",  "retro",    "stickers"};
const std::vector<std::string> kTrafficKeys = {"vehicles_per_km", "truck_fraction", "red_fraction"};
const std::vector<std::string> kSceneryKeys = {
    "enabled",        "building_density", "tree_density",      "sidewalks",          "street_lamps",
    "lamp_spacing_m", "building_colours", "building_height_m", "building_setback_m", "shoulder_m"};
const std::vector<std::string> kTunnelKeys = {"edge", "start_m", "end_m"};
const std::vector<std::string> kSensorKeys = {
    "noise_sigma",   "shot_noise",          "gain",         "exposure_time_s", "vignetting",
    "auto_exposure", "auto_exposure_tau_s", "jpeg_quality", "colour_cast",     "saturation",
    "gamma",         "black_level"};
const std::vector<std::string> kSumoKeys = {"step_length_s"};
const char* const kNetworkForms = "nodes + edges, net, netgenerate, osm, opendrive";
/// Sign faces, m: 0.6, 0.7 and 0.9 are the Turkish standard sizes; anything in between and a
/// little beyond is accepted for sweeps.
const Range kFaceSize{0.3, 1.5};
// Sign wear (SignPlacement and SignScatter share them).
const Range kFade{0.0, 1.0};
const Range kTilt{-45.0, 45.0};
const Range kHueShift{-40.0, 40.0};
const Range kRimDark{0.0, 1.0};
const Range kGrime{0.0, 1.0};
const Range kBend{0.0, 30.0};
const Range kRetro{0.0, 3.0};
constexpr int kMaxStickers = 4;

NetworkSpec readNetwork(const Reader& rd, const Entry& e) {
  const Reporter& rep = rd.reporter();
  if (!e.value.IsMap()) {
    rep.failValue(e, std::string("expected a map with exactly one of: ") + kNetworkForms);
  }
  const MapView m(rep, e.value, e.path, kNetworkKeys);

  // Which form each key belongs to; a second form is reported at its first key.
  auto formOf = [](const std::string& key) {
    return key == "nodes" || key == "edges" ? std::string("nodes + edges") : key;
  };
  std::string form;
  std::string form_key;
  for (const Entry& k : m.entries()) {
    const std::string f = formOf(k.key.Scalar());
    if (form.empty()) {
      form = f;
      form_key = k.key.Scalar();
    } else if (f != form) {
      rep.failAt(k.key, k.path,
                 "only one network form is allowed, but '" + form_key +
                     "' is given too; expected exactly one of: " + kNetworkForms);
    }
  }
  if (form.empty())
    rep.failAt(e.value, e.path, std::string("expected exactly one of: ") + kNetworkForms);

  NetworkSpec net;
  if (form == "osm") {
    net.kind = NetworkSpec::Kind::kOsm;
    net.osm_file = rd.file(m.require("osm"));
  } else if (form == "opendrive") {
    net.kind = NetworkSpec::Kind::kOpenDrive;
    net.opendrive_file = rd.file(m.require("opendrive"));
  } else if (form == "net") {
    net.kind = NetworkSpec::Kind::kNetFile;
    net.net_file = rd.file(m.require("net"));
  } else if (form == "nodes + edges") {
    net.kind = NetworkSpec::Kind::kPlainXml;
    net.node_file = rd.file(m.require("nodes"));
    net.edge_file = rd.file(m.require("edges"));
  } else {
    net.kind = NetworkSpec::Kind::kNetgenerate;
    const MapView g = rd.map(m.require("netgenerate"), kNetgenerateKeys);
    const Entry type = g.require("type");
    net.netgenerate_type = rd.string(type, "a netgenerate type (" + join(kNetgenerateTypes) + ")");
    bool known = false;
    for (const std::string& t : kNetgenerateTypes) known = known || t == net.netgenerate_type;
    if (!known) {
      rep.failValue(type, "unknown netgenerate type '" + net.netgenerate_type +
                              "'; expected one of: " + join(kNetgenerateTypes));
    }
    if (auto opts = g.get("options")) {
      if (!opts->value.IsMap()) rep.failValue(*opts, "expected a map of netgenerate options");
      std::vector<std::string> seen;
      for (const auto& kv : opts->value) {
        const YAML::Node key = kv.first;
        if (!key.IsScalar()) rep.failAt(key, opts->path + ".?", "expected an option name");
        const std::string name = key.Scalar();
        const Entry opt{key, kv.second, opts->path + "." + name};
        bool ok = !name.empty();
        for (char c : name) ok = ok && isOptionChar(c);
        if (!ok) rep.failAt(key, opt.path, "expected an option name matching [a-z0-9.-]+");
        for (const std::string& s : seen) {
          if (s == name) rep.failAt(key, opt.path, "duplicate key '" + name + "'");
        }
        seen.push_back(name);
        if (!opt.value.IsScalar()) {
          rep.failValue(opt, "expected a scalar option value (number, string or boolean)");
        }
        net.netgenerate_options.emplace_back(name, opt.value.Scalar());
      }
    }
  }
  return net;
}

std::vector<Entry> listItems(const Reader& rd, const Entry& e, const std::string& expected);

/// `ego.maneuvers`: a list of maps, each `at_s` plus exactly one action. Checked here: types,
/// ranges, the action's own options, and that no lane change leads right of lane 0 (the lane
/// count of the network is checked when the world is built, sim::checkEgoManeuvers()).
std::vector<EgoManeuver> readManeuvers(const Reader& rd, const Entry& e, const EgoSpec& ego) {
  const Reporter& rep = rd.reporter();
  struct Read {
    EgoManeuver m;
    Entry action;  ///< the action's entry, for the lane check below
  };
  std::vector<Read> items;
  for (const Entry& item : listItems(rd, e, "a list of manoeuvres (maps)")) {
    const MapView m = rd.map(item, kManeuverKeys);
    EgoManeuver mv;
    const YAML::Mark mark = item.value.Mark();
    mv.line = mark.line + 1;
    mv.column = mark.column + 1;
    const Entry at = m.require("at_s");
    mv.at_s = rd.number(at, Range{0.0, 3600.0});
    if (!items.empty() && mv.at_s < items.back().m.at_s) {
      rep.failValue(at, "expected a number >= the previous manoeuvre's at_s (" +
                            formatNumber(items.back().m.at_s) + "): list them in time order");
    }
    std::vector<Entry> actions;
    for (const char* a : {"change_lane", "speed_mps", "drift_m"}) {
      if (auto v = m.get(a)) actions.push_back(*v);
    }
    if (actions.size() != 1) {
      const std::string what = "expected exactly one action of: change_lane, speed_mps, drift_m";
      if (actions.size() > 1) {
        rep.failAt(actions[1].key, actions[1].path,
                   what + ", but '" + actions[0].key.Scalar() + "' is given too");
      }
      rep.failAt(item.value, item.path, what);
    }
    const Entry& action = actions.front();
    const std::string name = action.key.Scalar();
    // Options that belong to another action are errors at their key, not silently ignored.
    const auto only_for = [&](const char* key, const std::vector<std::string>& owners) {
      const auto v = m.get(key);
      if (!v || std::find(owners.begin(), owners.end(), name) != owners.end()) return;
      rep.failAt(v->key, v->path, std::string("only allowed with ") + join(owners));
    };
    only_for("duration_s", {"change_lane", "drift_m"});
    only_for("accel_duration_s", {"speed_mps"});
    if (name == "change_lane") {
      mv.action = EgoManeuver::Action::kChangeLane;
      const std::string side = rd.string(action, "left or right");
      if (side != "left" && side != "right") rep.failValue(action, "expected left or right");
      mv.lane_delta = side == "left" ? 1 : -1;
    } else if (name == "speed_mps") {
      mv.action = EgoManeuver::Action::kSpeed;
      mv.speed_mps = rd.number(action, Range{0.0, ego.max_speed_mps});
    } else {
      mv.action = EgoManeuver::Action::kDrift;
      mv.drift_m = rd.number(action, Range{-1.0, 1.0});
    }
    if (auto v = m.get("duration_s")) mv.duration_s = rd.number(*v, Range{0.0, 30.0, true, false});
    if (auto v = m.get("accel_duration_s")) mv.accel_duration_s = rd.number(*v, Range{0.0, 60.0});
    items.push_back({mv, action});
  }
  std::vector<EgoManeuver> out;
  int lane = ego.depart_lane;
  for (const Read& r : items) {
    if (r.m.action == EgoManeuver::Action::kChangeLane) {
      lane += r.m.lane_delta;
      if (lane < 0) {
        rep.failValue(r.action, "no lane to the right: the ego would be in lane " +
                                    std::to_string(lane) + " (0 is the rightmost lane)");
      }
    }
    out.push_back(r.m);
  }
  return out;
}

EgoSpec readEgo(const Reader& rd, const Entry& e) {
  const Reporter& rep = rd.reporter();
  const MapView m = rd.map(e, kEgoKeys);
  EgoSpec ego;

  const Entry route = m.require("route");
  if (!route.value.IsSequence()) rep.failValue(route, "expected a list of edge ids");
  if (route.value.size() == 0) rep.failValue(route, "expected a non-empty list of edge ids");
  for (auto it = route.value.begin(); it != route.value.end(); ++it) {
    const YAML::Node id = *it;
    const Entry item{route.key, id, route.path + "[" + std::to_string(ego.route.size()) + "]"};
    ego.route.push_back(rd.string(item, "an edge id (a non-empty string)"));
  }

  const Range speed{0.0, 70.0};
  const Range max_speed{0.0, 70.0, true, false};
  std::optional<Entry> depart_speed = m.get("depart_speed_mps");
  if (depart_speed) ego.depart_speed_mps = rd.number(*depart_speed, speed);
  if (auto v = m.get("max_speed_mps")) ego.max_speed_mps = rd.number(*v, max_speed);
  if (ego.depart_speed_mps > ego.max_speed_mps) {
    // Only reachable when depart_speed_mps was given (the default is 0).
    rep.failValue(*depart_speed,
                  "expected a number <= max_speed_mps (" + formatNumber(ego.max_speed_mps) + ")");
  }
  if (auto v = m.get("depart_pos_m")) ego.depart_pos_m = rd.number(*v, Range{0.0, kInf});
  if (auto v = m.get("depart_lane")) ego.depart_lane = static_cast<int>(rd.integer(*v, 0, INT_MAX));
  if (auto v = m.get("maneuvers")) ego.maneuvers = readManeuvers(rd, *v, ego);
  return ego;
}

CameraParams readCamera(const Reader& rd, const Entry& e) {
  const Reporter& rep = rd.reporter();
  const MapView m = rd.map(e, kCameraKeys);
  CameraParams cam;
  if (auto r = m.get("resolution")) {
    const std::string expected = "expected [" + std::to_string(pipeline::kFrameWidth) + ", " +
                                 std::to_string(pipeline::kFrameHeight) +
                                 "] (Table 3.1: the pipeline's frame size)";
    const YAML::Node& v = r->value;
    std::vector<long long> wh;
    bool ok = v.IsSequence() && v.size() == 2;
    for (auto it = v.begin(); ok && it != v.end(); ++it) {
      long long n = 0;
      ok = it->IsScalar() && YAML::convert<long long>::decode(*it, n);
      wh.push_back(n);
    }
    ok = ok && wh[0] == pipeline::kFrameWidth && wh[1] == pipeline::kFrameHeight;
    if (!ok) rep.failValue(*r, expected);
  }
  if (auto v = m.get("hfov_deg")) cam.hfov_deg = rd.number(*v, Range{20.0, 120.0});
  if (auto v = m.get("mount_height_m")) cam.mount_height_m = rd.number(*v, Range{0.3, 5.0});
  if (auto v = m.get("pitch_deg")) cam.pitch_deg = rd.number(*v, Range{-30.0, 30.0});
  if (auto v = m.get("forward_offset_m")) cam.forward_offset_m = rd.number(*v, Range{-10.0, 5.0});
  if (auto v = m.get("lateral_offset_m")) cam.lateral_offset_m = rd.number(*v, Range{-3.0, 3.0});
  if (auto v = m.get("k1")) cam.k1 = rd.number(*v, Range{-1.0, 1.0});
  if (auto v = m.get("k2")) cam.k2 = rd.number(*v, Range{-1.0, 1.0});
  return cam;
}

/// A preset name: a scalar naming one of names, else an error at the value.
std::string readPresetName(const Reader& rd, const Entry& e, const std::string& what,
                           const std::vector<std::string>& names) {
  const std::string name = rd.string(e, "a " + what + " preset name (" + join(names) + ")");
  for (const std::string& n : names) {
    if (n == name) return name;
  }
  rd.reporter().failValue(
      e, "unknown " + what + " preset '" + name + "'; expected one of: " + join(names));
}

Lighting readLighting(const Reader& rd, const Entry& e) {
  const std::vector<std::string> names = lightingPresetNames();
  if (e.value.IsScalar()) return lightingPreset(readPresetName(rd, e, "lighting", names));
  if (!e.value.IsMap()) {
    rd.reporter().failValue(e, "expected a preset name (" + join(names) +
                                   ") or a map with keys: " + join(kLightingKeys));
  }
  const MapView m(rd.reporter(), e.value, e.path, kLightingKeys);
  Lighting l = lightingPreset("day");
  if (auto p = m.get("preset")) l = lightingPreset(readPresetName(rd, *p, "lighting", names));
  const Range level{0.0, 10.0};
  if (auto v = m.get("sun_elevation_deg")) l.sun_elevation_deg = rd.number(*v, Range{-90.0, 90.0});
  if (auto v = m.get("sun_azimuth_deg")) {
    l.sun_azimuth_deg = rd.number(*v, Range{0.0, 360.0, false, true});
  }
  if (auto v = m.get("sun_intensity")) l.sun_intensity = rd.number(*v, level);
  if (auto v = m.get("ambient")) l.ambient = rd.number(*v, level);
  if (auto v = m.get("exposure")) l.exposure = rd.number(*v, level);
  if (auto v = m.get("fog_density")) l.fog_density = rd.number(*v, Range{0.0, 1.0});
  if (auto v = m.get("rain")) l.rain = rd.number(*v, Range{0.0, 1.0});
  if (auto v = m.get("shadows")) l.shadows = rd.boolean(*v);
  if (auto v = m.get("headlight_intensity")) l.headlight_intensity = rd.number(*v, level);
  if (auto v = m.get("lamp_intensity")) l.lamp_intensity = rd.number(*v, level);
  if (auto v = m.get("retroreflection")) l.retroreflection = rd.number(*v, level);
  return l;
}

MarkingStyle readMarkings(const Reader& rd, const Entry& e) {
  const std::vector<std::string> names = markingPresetNames();
  if (e.value.IsScalar()) return markingPreset(readPresetName(rd, e, "markings", names));
  if (!e.value.IsMap()) {
    rd.reporter().failValue(e, "expected a preset name (" + join(names) +
                                   ") or a map with keys: " + join(kMarkingKeys));
  }
  const MapView m(rd.reporter(), e.value, e.path, kMarkingKeys);
  MarkingStyle s = markingPreset("standard");
  if (auto p = m.get("preset")) s = markingPreset(readPresetName(rd, *p, "markings", names));
  if (auto v = m.get("line_width_m")) s.line_width_m = rd.number(*v, Range{0.05, 0.5, true, false});
  if (auto v = m.get("dash_length_m")) {
    s.dash_length_m = rd.number(*v, Range{0.0, 20.0, true, false});
  }
  if (auto v = m.get("gap_length_m")) s.gap_length_m = rd.number(*v, Range{0.0, 50.0, true, false});
  if (auto v = m.get("centre_dashed")) s.centre_dashed = rd.boolean(*v);
  const Range unit{0.0, 1.0};
  if (auto v = m.get("wear")) s.wear = rd.number(*v, unit);
  if (auto v = m.get("fade")) s.fade = rd.number(*v, unit);
  if (auto v = m.get("missing")) s.missing = rd.number(*v, unit);
  if (auto v = m.get("patches_per_km")) s.patches_per_km = rd.number(*v, Range{0.0, 50.0});
  if (auto v = m.get("road_albedo")) {
    if (v->value.IsScalar()) {
      double a = 0.0;
      if (!plainNumber(v->value, a) || !unit.contains(a)) {
        rd.reporter().failValue(*v, "expected a number in [0, 1] or [r, g, b] with each in [0, 1]");
      }
      s.road_albedo = toRgb({a, a, a});
    } else {
      s.road_albedo = toRgb(readTriple(rd, *v, unit));
    }
  }
  if (auto v = m.get("colour")) s.colour = toRgb(readTriple(rd, *v, unit));
  if (auto v = m.get("centre_colour")) s.centre_colour = toRgb(readTriple(rd, *v, unit));
  if (auto v = m.get("double_centre")) s.double_centre = rd.boolean(*v);
  if (auto v = m.get("double_gap_m")) s.double_gap_m = rd.number(*v, Range{0.05, 0.5});
  return s;
}

/// The items of a list value, each with its path "<list>[i]".
std::vector<Entry> listItems(const Reader& rd, const Entry& e, const std::string& expected) {
  if (!e.value.IsSequence()) rd.reporter().failValue(e, "expected " + expected);
  std::vector<Entry> items;
  for (auto it = e.value.begin(); it != e.value.end(); ++it) {
    items.push_back({e.key, *it, e.path + "[" + std::to_string(items.size()) + "]"});
  }
  return items;
}

/// "a, b, c, ..." of the first catalog keys, for error messages.
std::string someSignKeys() {
  std::vector<std::string> keys;
  const auto& catalog = signCatalog();
  for (size_t i = 0; i < catalog.size() && i < 8; ++i) keys.push_back(catalog[i].key);
  return join(keys) + (catalog.size() > 8 ? ", ..." : "");
}

std::vector<std::string> familyNames() {
  return {toString(SignFamily::kWarning), toString(SignFamily::kProhibition),
          toString(SignFamily::kRegulatory), toString(SignFamily::kInformational)};
}

std::vector<SignPlacement> readSigns(const Reader& rd, const Entry& e) {
  const Reporter& rep = rd.reporter();
  std::vector<SignPlacement> out;
  for (const Entry& item : listItems(rd, e, "a list of sign placements (maps)")) {
    const MapView m = rd.map(item, kSignKeys);
    SignPlacement p;
    const YAML::Mark mark = item.value.Mark();
    p.line = mark.line + 1;
    p.column = mark.column + 1;
    const Entry cls = m.require("class");
    p.class_key = rd.string(cls, "a sign class key (" + someSignKeys() + ")");
    if (findSignClass(p.class_key) == nullptr) {
      rep.failValue(cls, "unknown sign class '" + p.class_key +
                             "'; expected a catalog key such as: " + someSignKeys());
    }
    p.edge_id = rd.string(m.require("edge"), "an edge id (a non-empty string)");
    p.pos_m = rd.number(m.require("pos_m"), Range{0.0, kInf});
    if (auto v = m.get("side")) {
      const std::string side = rd.string(*v, "right or left");
      if (side != "right" && side != "left") {
        rep.failValue(*v, "unknown side '" + side + "'; expected one of: " + join(kSides));
      }
      p.left_side = side == "left";
    }
    if (auto v = m.get("lateral_offset_m")) p.lateral_offset_m = rd.number(*v, Range{0.0, 10.0});
    if (auto v = m.get("mount_height_m")) p.mount_height_m = rd.number(*v, Range{0.5, 6.0});
    if (auto v = m.get("yaw_deg")) p.yaw_deg = rd.number(*v, Range{-90.0, 90.0});
    if (auto v = m.get("face_size_m")) p.face_size_m = rd.number(*v, kFaceSize);
    if (auto v = m.get("fade")) p.fade = rd.number(*v, kFade);
    if (auto v = m.get("tilt_deg")) p.tilt_deg = rd.number(*v, kTilt);
    if (auto v = m.get("hue_shift_deg")) p.hue_shift_deg = rd.number(*v, kHueShift);
    if (auto v = m.get("rim_dark")) p.rim_dark = rd.number(*v, kRimDark);
    if (auto v = m.get("grime")) p.grime = rd.number(*v, kGrime);
    if (auto v = m.get("stickers")) p.stickers = static_cast<int>(rd.integer(*v, 0, kMaxStickers));
    if (auto v = m.get("bend_deg")) p.bend_deg = rd.number(*v, kBend);
    if (auto v = m.get("retro")) p.retro = rd.number(*v, kRetro);
    out.push_back(p);
  }
  return out;
}

SignScatter readScatter(const Reader& rd, const Entry& e) {
  const Reporter& rep = rd.reporter();
  const MapView m = rd.map(e, kScatterKeys);
  SignScatter s;
  s.enabled = true;
  if (auto v = m.get("enabled")) s.enabled = rd.boolean(*v);
  if (auto v = m.get("spacing_m")) s.spacing_m = rd.number(*v, Range{10.0, kInf});
  if (auto v = m.get("face_size_m")) s.face_size_m = readRange(rd, *v, kFaceSize);
  if (auto v = m.get("left_fraction")) s.left_fraction = rd.number(*v, Range{0.0, 1.0});
  if (auto v = m.get("lateral_offset_m")) s.lateral_offset_m = readRange(rd, *v, Range{0.0, 10.0});
  if (auto v = m.get("mount_height_m")) s.mount_height_m = readRange(rd, *v, Range{0.5, 6.0});
  if (auto v = m.get("yaw_deg")) s.yaw_deg = readRange(rd, *v, Range{-90.0, 90.0});
  if (auto v = m.get("tilt_deg")) s.tilt_deg = readRange(rd, *v, kTilt);
  if (auto v = m.get("fade")) s.fade = readRange(rd, *v, kFade);
  if (auto v = m.get("hue_shift_deg")) s.hue_shift_deg = readRange(rd, *v, kHueShift);
  if (auto v = m.get("rim_dark")) s.rim_dark = readRange(rd, *v, kRimDark);
  if (auto v = m.get("grime")) s.grime = readRange(rd, *v, kGrime);
  if (auto v = m.get("bend_deg")) s.bend_deg = readRange(rd, *v, kBend);
  if (auto v = m.get("retro")) s.retro = readRange(rd, *v, kRetro);
  if (auto v = m.get("stickers")) s.stickers = readIntRange(rd, *v, 0, kMaxStickers);
  const std::vector<std::string> families = familyNames();
  if (auto mix = m.get("mix")) {
    if (!mix->value.IsMap()) {
      rep.failValue(*mix, "expected a map of sign families (" + join(families) +
                              ") or class keys to weights >= 0");
    }
    bool any_positive = false;
    for (const auto& kv : mix->value) {
      const YAML::Node key = kv.first;
      if (!key.IsScalar()) rep.failAt(key, mix->path + ".?", "expected a family or class key");
      const std::string name = key.Scalar();
      const Entry w{key, kv.second, mix->path + "." + name};
      bool known = findSignClass(name) != nullptr;
      for (const std::string& f : families) known = known || f == name;
      if (!known) {
        rep.failAt(key, w.path,
                   "unknown sign family or class '" + name + "'; expected a family (" +
                       join(families) + ") or a catalog key such as: " + someSignKeys());
      }
      for (const auto& prev : s.mix) {
        if (prev.first == name) rep.failAt(key, w.path, "duplicate key '" + name + "'");
      }
      const double weight = rd.number(w, Range{0.0, kInf});
      any_positive = any_positive || weight > 0.0;
      s.mix.emplace_back(name, weight);
    }
    if (!any_positive) rep.failValue(*mix, "expected at least one weight > 0");
  } else {
    for (const std::string& f : families) s.mix.emplace_back(f, 1.0);
  }
  return s;
}

TrafficSpec readTraffic(const Reader& rd, const Entry& e) {
  const MapView m = rd.map(e, kTrafficKeys);
  TrafficSpec t;
  if (auto v = m.get("vehicles_per_km")) t.vehicles_per_km = rd.number(*v, Range{0.0, 100.0});
  if (auto v = m.get("truck_fraction")) t.truck_fraction = rd.number(*v, Range{0.0, 1.0});
  if (auto v = m.get("red_fraction")) t.red_fraction = rd.number(*v, Range{0.0, 1.0});
  return t;
}

/// [min, max] with lo <= min <= max <= hi.
std::pair<double, double> readInterval(const Reader& rd, const Entry& e, double lo, double hi) {
  const std::string expected =
      "expected [min, max] with " + formatNumber(lo) + " <= min <= max <= " + formatNumber(hi);
  const YAML::Node& v = e.value;
  double a = 0.0, b = 0.0;
  const auto num = [](const YAML::Node& n, double& out) {
    return n.IsScalar() && n.Tag() != "!" && YAML::convert<double>::decode(n, out) &&
           std::isfinite(out);
  };
  if (!v.IsSequence() || v.size() != 2 || !num(v[0], a) || !num(v[1], b) || a < lo || b > hi ||
      a > b) {
    rd.reporter().failValue(e, expected);
  }
  return {a, b};
}

std::vector<Rgb> readColours(const Reader& rd, const Entry& e) {
  const std::string expected = "[r, g, b] with each in [0, 1] (linear)";
  std::vector<Rgb> out;
  const std::vector<Entry> items = listItems(rd, e, "a non-empty list of " + expected);
  if (items.empty()) rd.reporter().failValue(e, "expected a non-empty list of " + expected);
  for (const Entry& item : items) {
    const YAML::Node& v = item.value;
    Rgb c{};
    bool ok = v.IsSequence() && v.size() == 3;
    for (size_t k = 0; ok && k < 3; ++k) {
      double x = 0.0;
      ok = v[k].IsScalar() && v[k].Tag() != "!" && YAML::convert<double>::decode(v[k], x) &&
           x >= 0.0 && x <= 1.0;
      c[k] = static_cast<float>(x);
    }
    if (!ok) rd.reporter().failValue(item, "expected " + expected);
    out.push_back(c);
  }
  return out;
}

SceneryParams readScenery(const Reader& rd, const Entry& e) {
  const MapView m = rd.map(e, kSceneryKeys);
  SceneryParams p;
  if (auto v = m.get("enabled")) p.enabled = rd.boolean(*v);
  if (auto v = m.get("building_density")) p.building_density = rd.number(*v, Range{0.0, 1.0});
  if (auto v = m.get("tree_density")) p.tree_density = rd.number(*v, Range{0.0, 1.0});
  if (auto v = m.get("sidewalks")) p.sidewalks = rd.boolean(*v);
  if (auto v = m.get("street_lamps")) p.street_lamps = rd.boolean(*v);
  if (auto v = m.get("lamp_spacing_m")) p.lamp_spacing_m = rd.number(*v, Range{10.0, 200.0});
  if (auto v = m.get("building_colours")) p.building_colours = readColours(rd, *v);
  if (auto v = m.get("building_height_m")) {
    std::tie(p.building_min_height_m, p.building_max_height_m) = readInterval(rd, *v, 3.0, 80.0);
  }
  if (auto v = m.get("building_setback_m")) {
    std::tie(p.building_min_setback_m, p.building_max_setback_m) = readInterval(rd, *v, 0.5, 30.0);
  }
  if (auto v = m.get("shoulder_m")) p.shoulder_m = rd.number(*v, Range{0.0, 4.0});
  return p;
}

std::vector<TunnelSpec> readTunnels(const Reader& rd, const Entry& e) {
  std::vector<TunnelSpec> out;
  for (const Entry& item : listItems(rd, e, "a list of tunnels (maps)")) {
    const MapView m = rd.map(item, kTunnelKeys);
    TunnelSpec t;
    const YAML::Mark mark = item.value.Mark();
    t.line = mark.line + 1;
    t.column = mark.column + 1;
    t.edge_id = rd.string(m.require("edge"), "an edge id (a non-empty string)");
    t.start_m = rd.number(m.require("start_m"), Range{0.0, kInf});
    const Entry end = m.require("end_m");
    t.end_m = rd.number(end, Range{0.0, kInf});
    if (t.end_m <= t.start_m) {
      rd.reporter().failValue(end, "expected a number > start_m (" + formatNumber(t.start_m) + ")");
    }
    out.push_back(t);
  }
  return out;
}

SensorParams readSensor(const Reader& rd, const Entry& e) {
  const MapView m = rd.map(e, kSensorKeys);
  SensorParams p;
  if (auto v = m.get("noise_sigma")) p.noise_sigma = rd.number(*v, Range{0.0, 50.0});
  if (auto v = m.get("shot_noise")) p.shot_noise = rd.number(*v, Range{0.0, 10.0});
  if (auto v = m.get("gain")) p.gain = rd.number(*v, Range{0.1, 16.0});
  if (auto v = m.get("exposure_time_s")) p.exposure_time_s = rd.number(*v, Range{0.0, 0.1});
  if (auto v = m.get("vignetting")) p.vignetting = rd.number(*v, Range{0.0, 1.0});
  if (auto v = m.get("auto_exposure")) p.auto_exposure = rd.boolean(*v);
  if (auto v = m.get("auto_exposure_tau_s")) {
    p.auto_exposure_tau_s = rd.number(*v, Range{0.0, 10.0, true, false});
  }
  if (auto v = m.get("jpeg_quality")) p.jpeg_quality = static_cast<int>(rd.integer(*v, 0, 100));
  if (auto v = m.get("colour_cast")) p.colour_cast = readTriple(rd, *v, Range{0.5, 2.0});
  if (auto v = m.get("saturation")) p.saturation = rd.number(*v, Range{0.0, 2.0});
  if (auto v = m.get("gamma")) p.gamma = rd.number(*v, Range{0.3, 3.0});
  if (auto v = m.get("black_level")) p.black_level = rd.number(*v, Range{0.0, 40.0});
  return p;
}

bool isMetricPath(const std::string& s) {
  if (s.empty() || s.front() == '.' || s.back() == '.') return false;
  for (size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    const bool ok = (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' ||
                    (c == '.' && s[i - 1] != '.');
    if (!ok) return false;
  }
  return true;
}

std::vector<Expectation> readExpectations(const Reader& rd, const Entry& e) {
  const Reporter& rep = rd.reporter();
  if (!e.value.IsMap()) {
    rep.failValue(e, "expected a map of metric paths to {min: x, max: y}");
  }
  std::vector<Expectation> out;
  for (const auto& kv : e.value) {
    const YAML::Node key = kv.first;
    const YAML::Node value = kv.second;
    const std::string name = key.IsScalar() ? key.Scalar() : std::string();
    const std::string path = e.path + "." + name;
    if (!isMetricPath(name)) {
      rep.failAt(key, path, "expected a metrics.json path such as lanes.mht.recall");
    }
    for (const Expectation& prev : out) {
      if (prev.metric == name) rep.failAt(key, path, "duplicate expectation '" + name + "'");
    }
    const Entry entry{key, value, path};
    const MapView m = rd.map(entry, kExpectKeys);
    Expectation x;
    x.metric = name;
    x.line = key.Mark().line + 1;
    x.column = key.Mark().column + 1;
    const Range any{-kInf, kInf, true, true};
    if (auto v = m.get("min")) x.min = rd.number(*v, any);
    if (auto v = m.get("max")) x.max = rd.number(*v, any);
    if (!m.get("min") && !m.get("max")) rep.failValue(entry, "expected at least one of: min, max");
    if (x.min > x.max) rep.failValue(entry, "expected min <= max");
    out.push_back(x);
  }
  return out;
}

bool isMethodName(const std::string& s) {
  if (s.empty()) return false;
  for (const char c : s) {
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) return false;
  }
  return true;
}

/// `methods`: a non-empty list of distinct names of [a-z0-9_]+, each with its position. Whether
/// a name is a known method is for the harness to check (sim does not know its registry).
std::vector<MethodName> readMethods(const Reader& rd, const Entry& e) {
  const Reporter& rep = rd.reporter();
  const std::string list = "a non-empty list of method names ([a-z0-9_]+)";
  const std::vector<Entry> items = listItems(rd, e, list);
  if (items.empty()) rep.failValue(e, "expected " + list);
  std::vector<MethodName> out;
  for (const Entry& item : items) {
    if (!item.value.IsScalar() || !isMethodName(item.value.Scalar())) {
      rep.failValue(item, "expected a method name ([a-z0-9_]+)");
    }
    const std::string name = item.value.Scalar();
    for (const MethodName& prev : out) {
      if (prev.name == name) rep.failAt(item.value, item.path, "duplicate method '" + name + "'");
    }
    const YAML::Mark mark = item.value.Mark();
    out.push_back({name, mark.line + 1, mark.column + 1});
  }
  return out;
}

Scenario readScenario(const Reporter& rep, const YAML::Node& root, const fs::path& abs_file) {
  if (!root.IsMap()) rep.failAt(root, "(root)", "expected a map with keys: " + join(kTopKeys));
  const Reader rd(rep, abs_file.parent_path());
  const MapView m(rep, root, "", kTopKeys);

  Scenario sc;
  sc.source_file = abs_file.string();

  const Entry name = m.require("name");
  const std::string name_expected = "a name of letters, digits, '_' and '-' ([A-Za-z0-9_-]+)";
  sc.name = rd.string(name, name_expected);
  for (char c : sc.name) {
    if (!isNameChar(c)) rep.failValue(name, "expected " + name_expected);
  }
  sc.seed = static_cast<std::uint32_t>(rd.integer(m.require("seed"), 0, 4294967295LL));
  sc.duration_s = rd.number(m.require("duration_s"), Range{0.0, 3600.0, true, false});
  sc.network = readNetwork(rd, m.require("network"));
  sc.ego = readEgo(rd, m.require("ego"));
  if (auto c = m.get("camera")) sc.camera = readCamera(rd, *c);
  sc.lighting = lightingPreset("day");
  if (auto l = m.get("lighting")) sc.lighting = readLighting(rd, *l);
  sc.markings = markingPreset("standard");
  if (auto k = m.get("markings")) sc.markings = readMarkings(rd, *k);
  if (auto v = m.get("signs")) sc.signs = readSigns(rd, *v);
  if (auto v = m.get("scatter")) sc.scatter = readScatter(rd, *v);
  if (auto v = m.get("traffic")) sc.traffic = readTraffic(rd, *v);
  if (auto v = m.get("scenery")) sc.scenery = readScenery(rd, *v);
  if (auto v = m.get("tunnels")) sc.tunnels = readTunnels(rd, *v);
  if (auto v = m.get("sensor")) sc.sensor = readSensor(rd, *v);
  if (auto s = m.get("sumo")) {
    const MapView sm = rd.map(*s, kSumoKeys);
    if (auto v = sm.get("step_length_s")) sc.sumo_step_s = rd.number(*v, Range{0.001, 1.0});
  }
  if (auto x = m.get("expect")) sc.expectations = readExpectations(rd, *x);
  if (auto v = m.get("methods")) {
    sc.methods = readMethods(rd, *v);
    sc.methods_line = v->key.Mark().line + 1;
    sc.methods_column = v->key.Mark().column + 1;
  }
  return sc;
}

}  // namespace

Scenario loadScenario(const std::string& path) {
  std::error_code ec;
  fs::path abs = fs::absolute(fs::path(path), ec);
  if (ec) abs = fs::path(path);
  abs = abs.lexically_normal();
  if (!fs::exists(abs, ec)) {
    throw ScenarioError(path, 0, 0, "(file)", "file not found: " + abs.string());
  }
  if (!fs::is_regular_file(abs, ec)) {
    throw ScenarioError(path, 0, 0, "(file)", "not a regular file: " + abs.string());
  }
  std::ifstream in(abs, std::ios::binary);
  if (!in.is_open()) throw ScenarioError(path, 0, 0, "(file)", "cannot read " + abs.string());
  std::ostringstream text;
  text << in.rdbuf();

  const Reporter rep(path);
  std::vector<YAML::Node> docs;
  try {
    docs = YAML::LoadAll(text.str());
  } catch (const YAML::Exception& e) {
    rep.fail(e.mark, "(syntax)", e.msg);
  }
  if (docs.empty()) {
    rep.fail(YAML::Mark::null_mark(), "(root)",
             "empty scenario; expected a map with keys: " + join(kTopKeys));
  }
  if (docs.size() > 1) rep.failAt(docs[1], "(root)", "expected a single YAML document");
  try {
    return readScenario(rep, docs[0], abs);
  } catch (const YAML::Exception& e) {
    // Not expected: every read above checks the node type first. Kept so that no input can
    // escape as anything but a ScenarioError.
    rep.fail(e.mark, "(yaml)", e.msg);
  }
}

}  // namespace ades::sim
