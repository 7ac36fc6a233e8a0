#include "ades/sim/sumo_session.hpp"

#include "ades/sim/network_builder.hpp"

#include <libsumo/libsumo.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <unordered_map>
#include <unordered_set>
#include <utility>

namespace ades::sim {
namespace {

constexpr const char* kEgoId = "ego";
constexpr const char* kEgoRoute = "ego_route";
constexpr const char* kEgoType = "ego_type";
constexpr double kPi = 3.14159265358979323846;

/// libsumo is process-global, so is the session's state.
std::atomic<bool> g_session_live{false};

// Other traffic (addTraffic, vehicles()):
// - Cars ("ades_car", 4.5 x 1.8 x 1.5 m) and trucks ("ades_truck", 10 x 2.5 x 3.2 m) copied from
//   SUMO's default type (Krauss, sigma 0.5, speed factor ~N(1, 0.1)), on random routes drawn from
//   a std::mt19937 seeded with the traffic seed: origin edge weighted by car-lane length,
//   destination uniform, shortest route by Simulation::findRoute, departure at a random
//   numeric position along the origin edge, departLane "best", departSpeed "max" (the highest
//   safe speed). Target count: vehicles_per_km x km of normal lanes open to cars, ego excluded.
// - The first fill runs at the first step after addTraffic (after the ego's own first step if
//   the ego was added), so the vehicles stand spread over the network from the start. SUMO
//   refuses ~20 % of that fill (not safe at the departure speed next to another new vehicle;
//   without --eager-insert a refusal also holds back the other new vehicles on that edge in
//   that step): those are removed and redrawn one step later, up to kInitialFillRounds times;
//   the grid tests are full after 4 steps. Nothing is placed within 30 m of the ego.
// - Then a top-up at every whole second of SUMO time (never depending on how the caller slices
//   time): vehicles on the last edge of their route get a new random destination (so they do
//   not vanish in mid network), traffic vehicles SUMO did not insert are removed, and missing
//   ones are added, none within 100 m of the ego so nothing pops up in front of the camera.
// - Traffic drivers decide every kTrafficActionStepS (SUMO's action step length) instead of
//   every 1 ms step: about 5x cheaper. SUMO then switches the whole simulation, ego included,
//   to the ballistic position update (it says so in a warning); at 1 ms steps that moves an
//   accelerating vehicle by a x step / 2 per second of acceleration, i.e. millimetres.
constexpr const char* kCarType = "ades_car";
constexpr const char* kTruckType = "ades_truck";
constexpr const char* kTrafficPrefix = "traffic_";  ///< traffic vehicle ids: traffic_<n>
constexpr long long kTopUpPeriodMs = 1000;          ///< ms of SUMO time between top-ups
constexpr double kTrafficActionStepS = 0.1;         ///< s, traffic drivers' decision interval
constexpr int kInitialFillRounds = 20;              ///< see TrafficState::fill_rounds_left
/// m, no initial vehicle is inserted closer than this to the ego (covers +-30 m on its lane).
constexpr double kInitialEgoClearanceM = 30.0;
/// m, no top-up vehicle appears closer than this to the ego (no pop-in right in view).
constexpr double kTopUpEgoClearanceM = 100.0;

enum class EgoState { kNone, kAdded, kInserted };

// Ego manoeuvres (EgoSpec::maneuvers):
// - Times: each manoeuvre is a command at a fixed SUMO millisecond, t0 + round(at_s x 1000), t0
//   being the first step the ego is on the road (ScenarioWorld's frame 0). stepTo() stops at
//   those milliseconds like at the traffic top-ups, so the commands land in the same step
//   however the caller slices time.
// - change_lane: SUMO's continuous lane-change model (--lanechange.duration, see
//   SumoOptions::continuous_lane_changes) moves the ego sideways at its maximum lateral speed,
//   set to (width of both lanes) / 2 / duration_s just before Vehicle::changeLane(target,
//   duration_s), so the centre-to-centre move takes duration_s at constant lateral speed; SUMO
//   switches lane_index / lane_id when the centre crosses the boundary and reports the offset
//   from the lane the ego is on (e.g. +1.75 -> -1.75 m at the crossing on 3.5 m lanes).
//   Without that model SUMO would jump to the next lane in one 1 ms step.
// - Lane-change mode kEgoManeuverLaneChangeMode: strategic changes only where the route needs
//   them and never against a command (bits 0-1 = 01), no cooperative, speed-gain or keep-right
//   changes (bits 2-7 = 0), commands respect the gaps of other vehicles (bits 8-9 = 10). So the
//   keep-right rule never takes the ego back after a change to the left.
// - speed_mps: Vehicle::slowDown(speed, accel_duration_s) (a linear ramp), then
//   Vehicle::setSpeed(speed) when the ramp ends so the speed holds; with accel_duration_s 0
//   only setSpeed (the driver's own acceleration limits).
// - drift_m: not SUMO's sublane model. Measured with SUMO 1.15 (--lateral-resolution 0.25):
//   changeSublane() drifts, but a lane change then ends 0.85 m off the new lane's centre
//   (lateral alignment), and the model changes how all traffic moves. Instead the session
//   adds a lateral offset of its own: piecewise linear in SUMO time, from the offset in force
//   when the drift starts to drift_m over duration_s, then held (a later drift_m: 0 comes
//   back). egoPose() shifts x, y by it along the left normal of the heading and adds it to
//   lateral_offset_m. It is a pure function of SUMO time: deterministic. SUMO itself keeps the
//   ego on the lane centre (other vehicles do not see the drift, which stays inside the lane;
//   checkEgoManeuvers() bounds it by the lane width).
constexpr int kEgoManeuverLaneChangeMode = 0b10'0000'0001;

/// One command of the ego's plan.
struct EgoEvent {
  enum class Kind { kChangeLane, kSlowDown, kSetSpeed };
  Kind kind = Kind::kChangeLane;
  long long rel_ms = 0;  ///< ms after t0
  EgoManeuver maneuver;
  size_t index = 0;  ///< in EgoSpec::maneuvers, for messages
};

/// One drift: the session's own lateral offset goes from from_m to to_m over [start, end].
struct DriftSegment {
  long long start_ms = 0;  ///< ms after t0
  long long end_ms = 0;    ///< ms after t0, >= start_ms
  double from_m = 0.0;     ///< m, + left
  double to_m = 0.0;       ///< m, + left
};

struct EgoPlan {
  std::vector<EgoEvent> events;  ///< sorted by rel_ms (stable)
  size_t next = 0;               ///< first event not yet run
  std::vector<DriftSegment> drifts;
  long long t0_ms = -1;  ///< SUMO ms of the first step the ego is on the road; -1 before
};

/// m, the drift offset at rel_ms after t0: the latest drift started by then decides.
double driftAt(const std::vector<DriftSegment>& drifts, long long rel_ms) {
  double off = 0.0;
  for (const DriftSegment& d : drifts) {
    if (rel_ms < d.start_ms) break;
    if (rel_ms >= d.end_ms || d.end_ms == d.start_ms) {
      off = d.to_m;
    } else {
      off = d.from_m + (d.to_m - d.from_m) * static_cast<double>(rel_ms - d.start_ms) /
                           static_cast<double>(d.end_ms - d.start_ms);
    }
  }
  return off;
}

long long toMs(double s) {
  return std::llround(s * 1000.0);
}

/// Fixed look of one traffic vehicle.
struct TrafficLook {
  bool truck = false;
  double length_m = 4.5;  ///< m
  double width_m = 1.8;   ///< m
  double height_m = 1.5;  ///< m
  Rgb colour = {0.6f, 0.6f, 0.6f};
};

/// An edge traffic may start on.
struct OriginEdge {
  std::string id;
  double length_m = 0;      ///< m, shortest of its lanes
  double cum_weight_m = 0;  ///< m, running sum of lane lengths (this edge included)
};

struct TrafficState {
  bool enabled = false;
  TrafficSpec spec;
  std::uint32_t seed = 1;
  std::mt19937 rng;
  std::vector<OriginEdge> edges;  ///< normal edges open to passenger cars
  double lane_length_m = 0;       ///< m, total length of those edges' car lanes
  long long target = 0;           ///< vehicles to keep on the network
  long long next_check_ms = 0;    ///< ms, SUMO time of the next top-up
  /// Top-ups left that run one SUMO step after the previous one: the initial fill retries the
  /// vehicles SUMO could not insert at once, so the network is full within a few ms.
  int fill_rounds_left = kInitialFillRounds;
  long long next_id = 0;  ///< number in the next vehicle id
};

struct SessionState {
  std::string net_file;
  std::uint32_t sumo_seed = 1;
  bool continuous_lane_changes = false;  ///< SumoOptions::continuous_lane_changes
  EgoState ego = EgoState::kNone;
  EgoPlan plan;
  TrafficState traffic;
  /// Per vehicle id; filled on insertion (or on first sight for vehicles SUMO brought itself),
  /// pruned at top-ups. vehicles() is const but this is a cache of fixed per-id data.
  std::unordered_map<std::string, TrafficLook> looks;
};
SessionState g_state;

/// Shortest text that reads back as the same double, independent of the locale.
std::string number(double v) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, res.ptr);
}

std::string trim(std::string s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
  size_t i = 0;
  while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
  return s.substr(i);
}

/// Redirects file descriptor 2 into a temporary file while it lives. SUMO reports the reason for
/// many failures only through its message handler on stderr (the exception then just reads
/// "Process Error"), so this is how its own message gets into SumoError.
class StderrCapture {
 public:
  StderrCapture() {
    const char* dir = std::getenv("TMPDIR");
    std::string path =
        std::string(dir != nullptr && *dir != '\0' ? dir : "/tmp") + "/ades_sumo_stderr_XXXXXX";
    fd_ = ::mkstemp(path.data());
    if (fd_ < 0) return;  // no capture: SUMO's messages go to the terminal as usual
    ::unlink(path.c_str());
    flushAll();
    saved_ = ::dup(STDERR_FILENO);
    if (saved_ < 0 || ::dup2(fd_, STDERR_FILENO) < 0) {
      if (saved_ >= 0) ::close(saved_);
      saved_ = -1;
    }
  }
  ~StderrCapture() { finish(); }
  StderrCapture(const StderrCapture&) = delete;
  StderrCapture& operator=(const StderrCapture&) = delete;

  /// Restores stderr and returns what was written to it meanwhile.
  std::string finish() {
    std::string text;
    if (saved_ >= 0) {
      flushAll();
      ::dup2(saved_, STDERR_FILENO);
      ::close(saved_);
      saved_ = -1;
      if (::lseek(fd_, 0, SEEK_SET) == 0) {
        char buf[4096];
        ssize_t n = 0;
        while ((n = ::read(fd_, buf, sizeof(buf))) > 0) text.append(buf, static_cast<size_t>(n));
      }
    }
    if (fd_ >= 0) {
      ::close(fd_);
      fd_ = -1;
    }
    return text;
  }

 private:
  static void flushAll() {
    std::cerr.flush();
    std::clog.flush();
    std::fflush(stderr);
  }
  int fd_ = -1;
  int saved_ = -1;
};

/// Runs f and turns every exception (libsumo::TraCIException, SUMO's ProcessError, ...) into a
/// SumoError prefixed with what was being done.
template <class F>
auto guarded(const std::string& what, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const SumoError&) {
    throw;
  } catch (const std::exception& e) {
    throw SumoError(what + ": " + e.what());
  } catch (...) {
    throw SumoError(what + ": unknown exception from SUMO");
  }
}

std::string withSumoOutput(std::string message, const std::string& captured) {
  const std::string text = trim(captured);
  if (!text.empty()) message += "\nSUMO said:\n" + text;
  return message;
}

void requireSession() {
  if (!g_session_live.load()) throw SumoError("no SUMO session is live");
}

Eigen::Vector3d toVector(const libsumo::TraCIPosition& p) {
  // Shapes without elevation report z as INVALID_DOUBLE_VALUE (junctions) or 0 (lanes).
  const bool has_z = std::isfinite(p.z) && p.z != libsumo::INVALID_DOUBLE_VALUE;
  return Eigen::Vector3d(p.x, p.y, has_z ? p.z : 0.0);
}

std::vector<Eigen::Vector3d> toPolyline(const libsumo::TraCIPositionVector& v) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(v.value.size());
  for (const auto& p : v.value) out.push_back(toVector(p));
  return out;
}

bool isInternal(const std::string& id) {
  return !id.empty() && id[0] == ':';
}

/// SUMO lane ids are "<edge>_<index>".
int laneIndexFromId(const std::string& lane_id) {
  const size_t us = lane_id.rfind('_');
  if (us == std::string::npos) return 0;
  return std::atoi(lane_id.c_str() + us + 1);
}

std::string decodeXml(const std::string& s) {
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '&') {
      out += s[i];
      continue;
    }
    static const std::pair<const char*, char> kEntities[] = {
        {"&amp;", '&'}, {"&lt;", '<'}, {"&gt;", '>'}, {"&quot;", '"'}, {"&apos;", '\''}};
    bool done = false;
    for (const auto& [name, c] : kEntities) {
      const size_t len = std::char_traits<char>::length(name);
      if (s.compare(i, len, name) == 0) {
        out += c;
        i += len - 1;
        done = true;
        break;
      }
    }
    if (!done) out += s[i];
  }
  return out;
}

/// libsumo 1.15 has no Edge::getFromJunction/getToJunction (they came in 1.17), so the junctions
/// are read from the <edge from=".." to=".."> elements of the (uncompressed) net file.
std::map<std::string, std::pair<std::string, std::string>> readEdgeJunctions(
    const std::string& net_file) {
  std::map<std::string, std::pair<std::string, std::string>> out;
  if (net_file.size() >= 3 && net_file.compare(net_file.size() - 3, 3, ".gz") == 0) return out;
  std::ifstream in(net_file, std::ios::binary);
  if (!in) return out;
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  size_t i = 0;
  while ((i = text.find('<', i)) != std::string::npos) {
    if (text.compare(i, 4, "<!--") == 0) {
      const size_t end = text.find("-->", i + 4);
      if (end == std::string::npos) break;
      i = end + 3;
      continue;
    }
    const bool is_edge = text.compare(i, 5, "<edge") == 0 && i + 5 < text.size() &&
                         (std::isspace(static_cast<unsigned char>(text[i + 5])) ||
                          text[i + 5] == '>' || text[i + 5] == '/');
    if (!is_edge) {
      ++i;
      continue;
    }
    std::map<std::string, std::string> attrs;
    size_t p = i + 5;
    while (p < text.size()) {
      while (p < text.size() && std::isspace(static_cast<unsigned char>(text[p]))) ++p;
      if (p >= text.size() || text[p] == '>' || text[p] == '/') break;
      const size_t name_begin = p;
      while (p < text.size() && text[p] != '=' && text[p] != '>' &&
             !std::isspace(static_cast<unsigned char>(text[p])))
        ++p;
      const std::string name = text.substr(name_begin, p - name_begin);
      while (p < text.size() && std::isspace(static_cast<unsigned char>(text[p]))) ++p;
      if (p >= text.size() || text[p] != '=') break;
      ++p;
      while (p < text.size() && std::isspace(static_cast<unsigned char>(text[p]))) ++p;
      if (p >= text.size() || (text[p] != '"' && text[p] != '\'')) break;
      const char quote = text[p++];
      const size_t value_end = text.find(quote, p);
      if (value_end == std::string::npos) break;
      attrs[name] = decodeXml(text.substr(p, value_end - p));
      p = value_end + 1;
    }
    if (attrs.count("id") && attrs.count("from") && attrs.count("to")) {
      out[attrs["id"]] = {attrs["from"], attrs["to"]};
    }
    i = p;
  }
  return out;
}

/// Fallback for edges the net file did not tell about: the junction nearest to the point.
std::string nearestJunction(const Eigen::Vector3d& p,
                            const std::vector<std::pair<std::string, Eigen::Vector2d>>& js) {
  std::string best;
  double best_d = std::numeric_limits<double>::infinity();
  for (const auto& [id, q] : js) {
    const double d = (q - p.head<2>()).squaredNorm();
    if (d < best_d) {
      best_d = d;
      best = id;
    }
  }
  return best;
}

double normaliseAngle(double a) {
  a = std::fmod(a, 2 * kPi);
  if (a <= -kPi) a += 2 * kPi;
  if (a > kPi) a -= 2 * kPi;
  return a;
}

bool egoInNetwork() {
  const std::vector<std::string> ids = libsumo::Vehicle::getIDList();
  return std::find(ids.begin(), ids.end(), kEgoId) != ids.end();
}

/// Uniform in [0, 1) from the raw generator output (std::uniform_real_distribution is not the
/// same across standard libraries; mt19937's output is).
double uniform01(std::mt19937& rng) {
  return static_cast<double>(rng()) / 4294967296.0;
}

std::uint64_t splitMix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

/// Hash of (seed, id): FNV-1a over the id, mixed with the seed.
std::uint64_t lookHash(std::uint32_t seed, const std::string& id) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : id) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return splitMix64(h ^ splitMix64(seed));
}

/// Body colour fixed by (seed, id): red with probability red_fraction, else from a palette of
/// common car colours (none of them reddish).
Rgb bodyColour(std::uint32_t seed, const std::string& id, double red_fraction) {
  std::uint64_t h = lookHash(seed, id);
  auto next = [&h] {
    h = splitMix64(h);
    return static_cast<double>(h >> 11) / 9007199254740992.0;  // [0, 1)
  };
  const double red = next();
  const double vary = 0.9 + 0.2 * next();  // +-10 % brightness
  if (red < red_fraction) {
    return {static_cast<float>(0.7 * vary), static_cast<float>(0.05 * vary),
            static_cast<float>(0.05 * vary)};
  }
  static const Rgb kPalette[] = {
      {0.80f, 0.80f, 0.78f},   // white
      {0.80f, 0.80f, 0.78f},   // white (the most common colour)
      {0.50f, 0.52f, 0.55f},   // silver
      {0.50f, 0.52f, 0.55f},   // silver
      {0.20f, 0.20f, 0.21f},   // grey
      {0.03f, 0.03f, 0.035f},  // black
      {0.03f, 0.03f, 0.035f},  // black
      {0.03f, 0.06f, 0.20f},   // dark blue
      {0.04f, 0.14f, 0.06f},   // dark green
      {0.60f, 0.52f, 0.38f},   // beige
      {0.25f, 0.40f, 0.60f},   // light blue
  };
  constexpr size_t kCount = sizeof(kPalette) / sizeof(kPalette[0]);
  const Rgb& c = kPalette[std::min(kCount - 1, static_cast<size_t>(next() * kCount))];
  return {static_cast<float>(std::min(1.0, c[0] * vary)),
          static_cast<float>(std::min(1.0, c[1] * vary)),
          static_cast<float>(std::min(1.0, c[2] * vary))};
}

bool allowsClass(const std::vector<std::string>& allowed, const char* vclass) {
  return allowed.empty() || std::find(allowed.begin(), allowed.end(), vclass) != allowed.end();
}

/// A type copied from SUMO's default car, with the given body and driver.
void defineType(const char* id, const char* vclass, double length_m, double width_m,
                double height_m, double accel_mps2, double decel_mps2, double max_speed_mps) {
  libsumo::VehicleType::copy("DEFAULT_VEHTYPE", id);
  libsumo::VehicleType::setVehicleClass(id, vclass);
  libsumo::VehicleType::setLength(id, length_m);
  libsumo::VehicleType::setWidth(id, width_m);
  libsumo::VehicleType::setHeight(id, height_m);
  libsumo::VehicleType::setMinGap(id, 2.5);
  libsumo::VehicleType::setAccel(id, accel_mps2);
  libsumo::VehicleType::setDecel(id, decel_mps2);
  libsumo::VehicleType::setEmergencyDecel(id, 9.0);
  libsumo::VehicleType::setImperfection(id, 0.5);  // Krauss sigma: some dawdling
  libsumo::VehicleType::setMaxSpeed(id, max_speed_mps);
  // Decide (car following, lane changes) every 100 ms like a driver, not every 1 ms SUMO step;
  // positions still advance every step. This makes traffic about 10x cheaper to simulate.
  // SUMO wants a whole number of steps.
  const double step = libsumo::Simulation::getDeltaT();
  libsumo::VehicleType::setActionStepLength(
      id, step * std::max(1.0, std::round(kTrafficActionStepS / step)));
}

/// Look of a vehicle that was not inserted by the traffic code, from its type.
TrafficLook lookFromType(const std::string& vehicle_id) {
  const std::string type = libsumo::Vehicle::getTypeID(vehicle_id);
  TrafficLook look;
  look.truck = libsumo::VehicleType::getVehicleClass(type) == "truck";
  look.length_m = libsumo::VehicleType::getLength(type);
  look.width_m = libsumo::VehicleType::getWidth(type);
  look.height_m = libsumo::VehicleType::getHeight(type);
  const TrafficState& t = g_state.traffic;
  look.colour = bodyColour(t.enabled ? t.seed : g_state.sumo_seed, vehicle_id,
                           t.enabled ? t.spec.red_fraction : TrafficSpec{}.red_fraction);
  return look;
}

/// Shortest route for the type, empty when there is none. An edge to itself is the one-edge
/// route (SUMO would want a loop).
std::vector<std::string> findEdges(const std::string& from, const std::string& to,
                                   const char* type) {
  if (from == to) return {from};
  try {
    return libsumo::Simulation::findRoute(from, to, type).edges;
  } catch (const std::exception&) {
    return {};  // e.g. the type may not use the origin edge
  }
}

/// A uniformly drawn edge traffic may use.
const std::string& randomEdge(TrafficState& t) {
  return t
      .edges[std::min(t.edges.size() - 1, static_cast<size_t>(uniform01(t.rng) * t.edges.size()))]
      .id;
}

/// Gives traffic vehicles on the last edge of their route a new random destination, so they
/// keep driving instead of vanishing at a junction in mid network. Vehicles only leave where
/// no new destination can be reached (dead ends).
void extendRoutes(TrafficState& t, const std::vector<std::string>& on_road) {
  for (const auto& id : on_road) {
    if (id.rfind(kTrafficPrefix, 0) != 0) continue;
    const std::string road = libsumo::Vehicle::getRoadID(id);
    if (road.empty() || isInternal(road)) continue;  // checked again at the next top-up
    const std::vector<std::string> route = libsumo::Vehicle::getRoute(id);
    if (route.empty() || route.back() != road) continue;
    for (int attempt = 0; attempt < 3; ++attempt) {
      const std::string& dest = randomEdge(t);
      if (dest == road) continue;
      try {
        libsumo::Vehicle::changeTarget(id, dest);
      } catch (const std::exception&) {
        continue;  // unreachable from here
      }
      const std::vector<std::string> now = libsumo::Vehicle::getRoute(id);
      if (!now.empty() && now.back() == dest) break;
    }
  }
}

/// Tries to add one vehicle on a random route. False when the draw gave no usable route or
/// position (the caller retries).
bool addRandomVehicle(TrafficState& t, const Eigen::Vector2d* ego_xy, double clearance_m) {
  const double total = t.edges.back().cum_weight_m;
  const double w = uniform01(t.rng) * total;
  const auto origin_it =
      std::upper_bound(t.edges.begin(), t.edges.end(), w,
                       [](double x, const OriginEdge& e) { return x < e.cum_weight_m; });
  const OriginEdge& origin = origin_it == t.edges.end() ? t.edges.back() : *origin_it;
  const std::string& dest = randomEdge(t);
  const bool truck = uniform01(t.rng) < t.spec.truck_fraction;
  const double u_pos = uniform01(t.rng);

  const TrafficLook look = [&] {
    TrafficLook l;
    l.truck = truck;
    l.length_m = truck ? 10.0 : 4.5;
    l.width_m = truck ? 2.5 : 1.8;
    l.height_m = truck ? 3.2 : 1.5;
    return l;
  }();
  // departPos is the front bumper: keep the whole body on the edge, 0.5 m from either end.
  const double lo = look.length_m + 0.5;
  const double hi = origin.length_m - 0.5;
  if (hi <= lo) return false;
  const double pos = lo + u_pos * (hi - lo);
  if (ego_xy != nullptr) {
    const int lanes = libsumo::Edge::getLaneNumber(origin.id);
    for (int k = 0; k < lanes; ++k) {
      const libsumo::TraCIPosition p = libsumo::Simulation::convert2D(origin.id, pos, k);
      if ((Eigen::Vector2d(p.x, p.y) - *ego_xy).norm() < clearance_m) return false;
    }
  }
  const char* type = truck ? kTruckType : kCarType;
  std::vector<std::string> edges = findEdges(origin.id, dest, type);
  if (edges.empty()) return false;
  const std::string id = kTrafficPrefix + std::to_string(t.next_id++);
  const std::string route_id = id + "_route";
  libsumo::Route::add(route_id, edges);
  libsumo::Vehicle::add(id, route_id, type, "now", "best", number(pos), "max");
  TrafficLook stored = look;
  stored.colour = bodyColour(t.seed, id, t.spec.red_fraction);
  g_state.looks[id] = stored;
  return true;
}

/// Keeps about t.target traffic vehicles on the network: drops traffic vehicles SUMO could not
/// insert since the last top-up and adds new ones on random routes. Returns how many were
/// missing.
long long topUpTraffic(TrafficState& t) {
  const std::vector<std::string> on_road = libsumo::Vehicle::getIDList();
  const std::vector<std::string> pending = libsumo::Simulation::getPendingVehicles();
  for (const auto& id : pending) {
    if (id.rfind(kTrafficPrefix, 0) == 0) libsumo::Vehicle::remove(id);
  }
  extendRoutes(t, on_road);
  std::unordered_set<std::string> live(on_road.begin(), on_road.end());
  for (auto it = g_state.looks.begin(); it != g_state.looks.end();) {
    it = live.count(it->first) ? std::next(it) : g_state.looks.erase(it);
  }
  const long long present =
      static_cast<long long>(on_road.size()) - static_cast<long long>(live.count(kEgoId));
  const long long missing = t.target - present;
  if (missing <= 0) return 0;
  Eigen::Vector2d ego_xy;
  const bool have_ego = live.count(kEgoId) > 0;
  if (have_ego) {
    const libsumo::TraCIPosition p = libsumo::Vehicle::getPosition(kEgoId);
    ego_xy = Eigen::Vector2d(p.x, p.y);
  }
  const double clearance = t.fill_rounds_left > 0 ? kInitialEgoClearanceM : kTopUpEgoClearanceM;
  long long added = 0;
  for (long long attempt = 0; attempt < 8 * missing + 16 && added < missing; ++attempt) {
    added += addRandomVehicle(t, have_ego ? &ego_xy : nullptr, clearance) ? 1 : 0;
  }
  return missing;
}

std::string describe(const EgoEvent& e) {
  const EgoManeuver& m = e.maneuver;
  std::string what = "ego.maneuvers[" + std::to_string(e.index) + "] (";
  switch (m.action) {
    case EgoManeuver::Action::kChangeLane:
      what += std::string("change_lane ") + (m.lane_delta > 0 ? "left" : "right");
      break;
    case EgoManeuver::Action::kSpeed:
      what += "speed_mps " + number(m.speed_mps);
      break;
    case EgoManeuver::Action::kDrift:
      what += "drift_m " + number(m.drift_m);
      break;
  }
  return what + " at " + number(m.at_s) + " s)";
}

void runEgoEvent(const EgoEvent& e) {
  const EgoManeuver& m = e.maneuver;
  switch (e.kind) {
    case EgoEvent::Kind::kChangeLane: {
      const std::string road = libsumo::Vehicle::getRoadID(kEgoId);
      if (road.empty() || isInternal(road)) {
        throw SumoError(describe(e) + ": the ego is inside a junction ('" + road +
                        "'), where it cannot change lanes");
      }
      const int lanes = libsumo::Edge::getLaneNumber(road);
      const int from = libsumo::Vehicle::getLaneIndex(kEgoId);
      const int to = from + m.lane_delta;
      if (to < 0 || to >= lanes) {
        throw SumoError(describe(e) + ": edge '" + road + "' has no lane to the " +
                        (m.lane_delta > 0 ? "left" : "right") + " of the ego's lane " +
                        std::to_string(from) + " (" + std::to_string(lanes) + " lanes)");
      }
      const double centres_m = 0.5 * (libsumo::Lane::getWidth(road + "_" + std::to_string(from)) +
                                      libsumo::Lane::getWidth(road + "_" + std::to_string(to)));
      libsumo::Vehicle::setMaxSpeedLat(kEgoId, centres_m / m.duration_s);
      libsumo::Vehicle::changeLane(kEgoId, to, m.duration_s);
      break;
    }
    case EgoEvent::Kind::kSlowDown:
      libsumo::Vehicle::slowDown(kEgoId, m.speed_mps, m.accel_duration_s);
      break;
    case EgoEvent::Kind::kSetSpeed:
      libsumo::Vehicle::setSpeed(kEgoId, m.speed_mps);
      break;
  }
}

/// Runs the plan's commands due at SUMO time now_ms (ms). Skipped once the ego has left.
void runDueEgoEvents(long long now_ms) {
  EgoPlan& plan = g_state.plan;
  if (plan.t0_ms < 0) return;
  while (plan.next < plan.events.size() && plan.t0_ms + plan.events[plan.next].rel_ms <= now_ms) {
    const EgoEvent& e = plan.events[plan.next++];
    if (egoInNetwork()) runEgoEvent(e);
  }
}

/// SUMO ms of the plan's next command, or LLONG_MAX.
long long nextEgoEventMs() {
  const EgoPlan& plan = g_state.plan;
  if (plan.t0_ms < 0 || plan.next >= plan.events.size()) {
    return std::numeric_limits<long long>::max();
  }
  return plan.t0_ms + plan.events[plan.next].rel_ms;
}

EgoPlan makePlan(const EgoSpec& ego) {
  EgoPlan plan;
  for (size_t i = 0; i < ego.maneuvers.size(); ++i) {
    const EgoManeuver& m = ego.maneuvers[i];
    const long long at = toMs(m.at_s);
    switch (m.action) {
      case EgoManeuver::Action::kChangeLane:
        plan.events.push_back({EgoEvent::Kind::kChangeLane, at, m, i});
        break;
      case EgoManeuver::Action::kSpeed:
        if (m.accel_duration_s > 0) {
          plan.events.push_back({EgoEvent::Kind::kSlowDown, at, m, i});
          plan.events.push_back({EgoEvent::Kind::kSetSpeed, at + toMs(m.accel_duration_s), m, i});
        } else {
          plan.events.push_back({EgoEvent::Kind::kSetSpeed, at, m, i});
        }
        break;
      case EgoManeuver::Action::kDrift: {
        DriftSegment d;
        d.start_ms = at;
        d.end_ms = at + toMs(m.duration_s);
        d.from_m = driftAt(plan.drifts, at);
        d.to_m = m.drift_m;
        // Keep the segments sorted by start (the loader sorts manoeuvres by at_s already).
        plan.drifts.push_back(d);
        break;
      }
    }
  }
  std::stable_sort(plan.events.begin(), plan.events.end(),
                   [](const EgoEvent& a, const EgoEvent& b) { return a.rel_ms < b.rel_ms; });
  std::stable_sort(
      plan.drifts.begin(), plan.drifts.end(),
      [](const DriftSegment& a, const DriftSegment& b) { return a.start_ms < b.start_ms; });
  return plan;
}

}  // namespace

bool usesContinuousLaneChanges(const EgoSpec& ego) {
  return std::any_of(ego.maneuvers.begin(), ego.maneuvers.end(), [](const EgoManeuver& m) {
    return m.action == EgoManeuver::Action::kChangeLane;
  });
}

SumoSession::SumoSession(const SumoOptions& options) {
  bool expected = false;
  if (!g_session_live.compare_exchange_strong(expected, true)) {
    throw SumoError(
        "a SumoSession is already live in this process (libsumo is process-global; destroy it "
        "first or use another process)");
  }
  try {
    if (options.net_file.empty()) throw SumoError("SumoOptions::net_file is empty");
    if (!(options.step_length_s > 0)) {
      throw SumoError("SumoOptions::step_length_s must be > 0, got " +
                      number(options.step_length_s));
    }
    std::vector<std::string> args = {"-n",
                                     options.net_file,
                                     "--step-length",
                                     number(options.step_length_s),
                                     "--seed",
                                     std::to_string(toolSeed(options.seed)),
                                     "--begin",
                                     "0",
                                     "--no-step-log",
                                     "--no-warnings"};
    if (options.continuous_lane_changes) {
      args.insert(args.end(), {"--lanechange.duration", number(kTrafficLaneChangeS)});
    }
    args.insert(args.end(), options.extra_args.begin(), options.extra_args.end());

    StderrCapture capture;
    std::string failure;
    try {
      libsumo::Simulation::load(args);
      if (!libsumo::Simulation::isLoaded()) {
        failure = "SUMO returned without loading a simulation (--help or --version in extra_args?)";
      }
    } catch (const std::exception& e) {
      failure = e.what();
    } catch (...) {
      failure = "unknown exception";
    }
    const std::string captured = capture.finish();
    if (!failure.empty()) {
      try {
        if (libsumo::Simulation::isLoaded()) libsumo::Simulation::close();
      } catch (...) {
      }
      throw SumoError(
          withSumoOutput("SUMO failed to load '" + options.net_file + "': " + failure, captured));
    }
    if (!captured.empty()) std::cerr << captured << std::flush;  // nothing is lost on success
    g_state = SessionState{};
    g_state.net_file = options.net_file;
    g_state.sumo_seed = options.seed;
    g_state.continuous_lane_changes = options.continuous_lane_changes;
  } catch (...) {
    g_session_live.store(false);
    throw;
  }
}

SumoSession::~SumoSession() {
  try {
    if (libsumo::Simulation::isLoaded()) libsumo::Simulation::close("SumoSession destroyed");
  } catch (...) {
  }
  g_state = SessionState{};
  g_session_live.store(false);
}

void SumoSession::addEgo(const EgoSpec& ego) {
  requireSession();
  if (g_state.ego != EgoState::kNone) throw SumoError("addEgo: the ego was already added");
  if (ego.route.empty()) throw SumoError("addEgo: the ego route is empty");
  if (!(ego.max_speed_mps > 0)) {
    throw SumoError("addEgo: max speed must be > 0 m/s, got " + number(ego.max_speed_mps));
  }
  if (!(ego.depart_speed_mps >= 0) || ego.depart_speed_mps > ego.max_speed_mps) {
    throw SumoError("addEgo: depart speed " + number(ego.depart_speed_mps) +
                    " m/s is not within [0, max speed " + number(ego.max_speed_mps) + "]");
  }
  if (usesContinuousLaneChanges(ego) && !g_state.continuous_lane_changes) {
    throw SumoError(
        "addEgo: change_lane manoeuvres need SumoOptions::continuous_lane_changes (without it "
        "SUMO moves a vehicle to the next lane in one step)");
  }
  for (const EgoManeuver& m : ego.maneuvers) {
    const bool lateral = m.action != EgoManeuver::Action::kSpeed;
    if (!(m.at_s >= 0) || !std::isfinite(m.at_s) || (lateral && !(m.duration_s > 0)) ||
        !(m.accel_duration_s >= 0) || !(m.speed_mps >= 0) || m.speed_mps > ego.max_speed_mps ||
        (m.action == EgoManeuver::Action::kChangeLane && std::abs(m.lane_delta) != 1)) {
      throw SumoError("addEgo: an ego manoeuvre at " + number(m.at_s) +
                      " s is out of range (see the scenario loader's checks)");
    }
  }
  guarded("addEgo", [&] {
    const std::vector<std::string> edge_list = libsumo::Edge::getIDList();
    const std::set<std::string> edges(edge_list.begin(), edge_list.end());
    for (const auto& e : ego.route) {
      if (isInternal(e) || edges.count(e) == 0) {
        throw SumoError("addEgo: unknown edge '" + e + "' in the ego route");
      }
    }
    for (size_t i = 0; i + 1 < ego.route.size(); ++i) {
      const std::string& from = ego.route[i];
      const std::string& to = ego.route[i + 1];
      bool connected = false;
      const int n = libsumo::Edge::getLaneNumber(from);
      for (int k = 0; k < n && !connected; ++k) {
        for (const auto& link : libsumo::Lane::getLinks(from + "_" + std::to_string(k))) {
          if (libsumo::Lane::getEdgeID(link.approachedLane) == to) {
            connected = true;
            break;
          }
        }
      }
      if (!connected) {
        throw SumoError("addEgo: the ego route is disconnected: no connection from edge '" + from +
                        "' to edge '" + to + "'");
      }
    }
    const std::string& first = ego.route.front();
    const int lanes = libsumo::Edge::getLaneNumber(first);
    if (ego.depart_lane < 0 || ego.depart_lane >= lanes) {
      throw SumoError("addEgo: depart lane " + std::to_string(ego.depart_lane) +
                      " does not exist on edge '" + first + "' (" + std::to_string(lanes) +
                      " lanes)");
    }
    const double length = libsumo::Lane::getLength(first + "_" + std::to_string(ego.depart_lane));
    if (!(ego.depart_pos_m >= 0) || ego.depart_pos_m > length) {
      throw SumoError("addEgo: depart position " + number(ego.depart_pos_m) +
                      " m is not within [0, " + number(length) + "] on edge '" + first + "'");
    }
    // A driver without dawdling or a personal speed factor: on a free road the ego cruises at
    // min(max speed, lane speed limit). Type and route may be left over from an addEgo that
    // SUMO rejected half-way.
    const std::vector<std::string> types = libsumo::VehicleType::getIDList();
    if (std::find(types.begin(), types.end(), kEgoType) == types.end()) {
      libsumo::VehicleType::copy("DEFAULT_VEHTYPE", kEgoType);
    }
    libsumo::VehicleType::setSpeedFactor(kEgoType, 1.0);
    libsumo::VehicleType::setSpeedDeviation(kEgoType, 0.0);
    libsumo::VehicleType::setImperfection(kEgoType, 0.0);
    libsumo::VehicleType::setMaxSpeed(kEgoType, ego.max_speed_mps);
    const std::vector<std::string> routes = libsumo::Route::getIDList();
    if (std::find(routes.begin(), routes.end(), kEgoRoute) == routes.end()) {
      libsumo::Route::add(kEgoRoute, ego.route);
    } else if (libsumo::Route::getEdges(kEgoRoute) != ego.route) {
      throw SumoError("addEgo: SUMO already has a different route '" + std::string(kEgoRoute) +
                      "' from an earlier failed addEgo, and routes cannot be removed");
    }
    libsumo::Vehicle::add(kEgoId, kEgoRoute, kEgoType, "now", std::to_string(ego.depart_lane),
                          number(ego.depart_pos_m), number(ego.depart_speed_mps));
    libsumo::Vehicle::setMaxSpeed(kEgoId, ego.max_speed_mps);
    if (!ego.maneuvers.empty()) {
      libsumo::Vehicle::setLaneChangeMode(kEgoId, kEgoManeuverLaneChangeMode);
    }
  });
  g_state.plan = makePlan(ego);
  g_state.ego = EgoState::kAdded;
}

void SumoSession::stepTo(double t_s) {
  requireSession();
  if (!std::isfinite(t_s)) throw SumoError("stepTo: time " + number(t_s) + " s is not finite");
  // SUMO rounds a requested time to the nearest millisecond and steps while its time is below
  // that, so 1/29.97 s would stop at 0.033 s. Round up ourselves (1 ns slack for float noise).
  const long long target_ms = static_cast<long long>(std::ceil(t_s * 1000.0 - 1e-6));
  const std::string what = "stepTo(" + number(t_s) + ")";
  if (target_ms <= guarded(what, [] { return libsumo::Simulation::getCurrentTime(); })) return;
  if (g_state.ego == EgoState::kAdded) {
    // The ego departs "now", i.e. in the next SUMO step. Take that step alone, with stderr
    // captured: when SUMO discards a vehicle it cannot insert it only prints why.
    StderrCapture capture;
    try {
      guarded(what, [] {
        libsumo::Simulation::step((libsumo::Simulation::getCurrentTime() + 1) / 1000.0);
      });
    } catch (const SumoError& e) {
      throw SumoError(withSumoOutput(e.what(), capture.finish()));
    }
    const std::string captured = capture.finish();
    if (guarded(what, [] { return egoInNetwork(); })) {
      g_state.ego = EgoState::kInserted;
      g_state.plan.t0_ms = guarded(what, [] { return libsumo::Simulation::getCurrentTime(); });
    } else {
      const std::vector<std::string> pending =
          guarded(what, [] { return libsumo::Simulation::getPendingVehicles(); });
      if (std::find(pending.begin(), pending.end(), kEgoId) == pending.end()) {
        g_state.ego = EgoState::kInserted;  // gone for good: report it once
        throw SumoError(withSumoOutput(what + ": SUMO could not insert the ego", captured));
      }
    }
    if (!captured.empty()) std::cerr << captured << std::flush;
  }
  guarded(what, [&] {
    TrafficState& traffic = g_state.traffic;
    for (;;) {
      const long long now = libsumo::Simulation::getCurrentTime();
      runDueEgoEvents(now);
      if (now >= target_ms) break;
      long long until = std::min(target_ms, nextEgoEventMs());
      if (traffic.enabled) {
        // Top-ups happen at fixed SUMO times (whole seconds, and the first step after
        // addTraffic), however the caller slices time: same seed, same traffic.
        if (now >= traffic.next_check_ms) {
          const long long missing = topUpTraffic(traffic);
          if (missing > 0 && traffic.fill_rounds_left > 0) {
            --traffic.fill_rounds_left;
            traffic.next_check_ms = now + 1;  // i.e. after the next SUMO step
          } else {
            traffic.fill_rounds_left = 0;
            traffic.next_check_ms = (now / kTopUpPeriodMs + 1) * kTopUpPeriodMs;
          }
        }
        until = std::min(until, traffic.next_check_ms);
      }
      libsumo::Simulation::step(static_cast<double>(until) / 1000.0);
    }
  });
}

double SumoSession::time() const {
  requireSession();
  return guarded("time", [] { return libsumo::Simulation::getTime(); });
}

bool SumoSession::egoActive() const {
  requireSession();
  return guarded("egoActive", [] { return egoInNetwork(); });
}

VehiclePose SumoSession::egoPose() const {
  requireSession();
  return guarded("egoPose", [] {
    if (!egoInNetwork()) {
      throw SumoError("egoPose: the ego is not in the network at t=" +
                      number(libsumo::Simulation::getTime()) + " s");
    }
    VehiclePose pose;
    pose.time_s = libsumo::Simulation::getTime();
    const libsumo::TraCIPosition p = libsumo::Vehicle::getPosition3D(kEgoId);
    pose.x_m = p.x;
    pose.y_m = p.y;
    pose.z_m = toVector(p).z();
    // SUMO: degrees clockwise from north. Here: radians counter-clockwise from east.
    pose.heading_rad = normaliseAngle((90.0 - libsumo::Vehicle::getAngle(kEgoId)) * kPi / 180.0);
    pose.slope_rad = libsumo::Vehicle::getSlope(kEgoId) * kPi / 180.0;
    pose.speed_mps = libsumo::Vehicle::getSpeed(kEgoId);
    pose.lane_id = libsumo::Vehicle::getLaneID(kEgoId);
    pose.lane_index = pose.lane_id.empty() ? -1 : libsumo::Vehicle::getLaneIndex(kEgoId);
    pose.lateral_offset_m = libsumo::Vehicle::getLateralLanePosition(kEgoId);
    const EgoPlan& plan = g_state.plan;
    if (!plan.drifts.empty() && plan.t0_ms >= 0) {
      const double drift_m =
          driftAt(plan.drifts, libsumo::Simulation::getCurrentTime() - plan.t0_ms);
      pose.x_m -= std::sin(pose.heading_rad) * drift_m;
      pose.y_m += std::cos(pose.heading_rad) * drift_m;
      pose.lateral_offset_m += drift_m;
    }
    return pose;
  });
}

void SumoSession::addTraffic(const TrafficSpec& spec, std::uint32_t seed) {
  requireSession();
  if (!std::isfinite(spec.vehicles_per_km) || spec.vehicles_per_km < 0) {
    throw SumoError("addTraffic: vehicles_per_km must be >= 0, got " +
                    number(spec.vehicles_per_km));
  }
  const auto fraction = [](double f) { return std::isfinite(f) && f >= 0 && f <= 1; };
  if (!fraction(spec.truck_fraction)) {
    throw SumoError("addTraffic: truck_fraction must be within [0, 1], got " +
                    number(spec.truck_fraction));
  }
  if (!fraction(spec.red_fraction)) {
    throw SumoError("addTraffic: red_fraction must be within [0, 1], got " +
                    number(spec.red_fraction));
  }
  if (g_state.traffic.enabled) throw SumoError("addTraffic: traffic was already added");
  if (spec.vehicles_per_km == 0) return;
  TrafficState t;
  t.spec = spec;
  t.seed = seed;
  t.rng.seed(seed);
  guarded("addTraffic", [&] {
    std::vector<std::string> edge_ids;
    for (const auto& id : libsumo::Edge::getIDList()) {
      if (!isInternal(id)) edge_ids.push_back(id);
    }
    std::sort(edge_ids.begin(), edge_ids.end());  // independent of SUMO's listing order
    for (const auto& id : edge_ids) {
      const int lanes = libsumo::Edge::getLaneNumber(id);
      double car_lanes_m = 0;
      double shortest = std::numeric_limits<double>::infinity();
      for (int k = 0; k < lanes; ++k) {
        const std::string lane = id + "_" + std::to_string(k);
        if (!allowsClass(libsumo::Lane::getAllowed(lane), "passenger")) continue;
        const double len = libsumo::Lane::getLength(lane);
        car_lanes_m += len;
        shortest = std::min(shortest, len);
      }
      if (car_lanes_m <= 0) continue;
      t.lane_length_m += car_lanes_m;
      OriginEdge e;
      e.id = id;
      e.length_m = shortest;
      e.cum_weight_m = t.lane_length_m;
      t.edges.push_back(std::move(e));
    }
    t.target = std::llround(spec.vehicles_per_km * t.lane_length_m / 1000.0);
    if (t.edges.size() < 2) t.target = 0;  // no origin/destination pairs
    defineType(kCarType, "passenger", 4.5, 1.8, 1.5, 2.6, 4.5, 50.0);
    defineType(kTruckType, "truck", 10.0, 2.5, 3.2, 1.3, 4.0, 25.0);
  });
  t.next_check_ms = guarded("addTraffic", [] { return libsumo::Simulation::getCurrentTime(); });
  t.enabled = true;
  g_state.traffic = std::move(t);
}

std::vector<VehicleState> SumoSession::vehicles() const {
  requireSession();
  return guarded("vehicles", [] {
    const std::vector<std::string> ids = libsumo::Vehicle::getIDList();
    std::vector<VehicleState> out;
    out.reserve(ids.size());
    for (const auto& id : ids) {
      if (id == kEgoId) continue;
      const libsumo::TraCIPosition p = libsumo::Vehicle::getPosition3D(id);
      if (!std::isfinite(p.x) || p.x == libsumo::INVALID_DOUBLE_VALUE) continue;  // teleporting
      auto it = g_state.looks.find(id);
      if (it == g_state.looks.end()) it = g_state.looks.emplace(id, lookFromType(id)).first;
      const TrafficLook& look = it->second;
      VehicleState v;
      v.id = id;
      v.truck = look.truck;
      v.front_m = toVector(p);
      v.heading_rad = normaliseAngle((90.0 - libsumo::Vehicle::getAngle(id)) * kPi / 180.0);
      v.length_m = look.length_m;
      v.width_m = look.width_m;
      v.height_m = look.height_m;
      v.colour = look.colour;
      out.push_back(std::move(v));
    }
    return out;
  });
}

RoadNetwork SumoSession::network() const {
  requireSession();
  RoadNetwork net;
  guarded("network", [&] {
    for (const auto& id : libsumo::Lane::getIDList()) {
      if (isInternal(id)) continue;
      LaneGeometry l;
      l.id = id;
      l.edge_id = libsumo::Lane::getEdgeID(id);
      l.index = laneIndexFromId(id);
      l.shape = toPolyline(libsumo::Lane::getShape(id));
      l.width_m = libsumo::Lane::getWidth(id);
      net.lanes.push_back(std::move(l));
    }
    std::sort(net.lanes.begin(), net.lanes.end(), [](const LaneGeometry& a, const LaneGeometry& b) {
      return a.edge_id != b.edge_id ? a.edge_id < b.edge_id : a.index < b.index;
    });

    std::vector<std::pair<std::string, Eigen::Vector2d>> junction_positions;
    for (const auto& id : libsumo::Junction::getIDList()) {
      if (isInternal(id)) continue;
      const libsumo::TraCIPosition p = libsumo::Junction::getPosition(id);
      junction_positions.emplace_back(id, Eigen::Vector2d(p.x, p.y));
      JunctionGeometry j;
      j.id = id;
      j.shape = toPolyline(libsumo::Junction::getShape(id));
      if (!j.shape.empty()) net.junctions.push_back(std::move(j));
    }

    const auto ends = readEdgeJunctions(g_state.net_file);
    std::vector<std::string> edge_ids;
    for (const auto& id : libsumo::Edge::getIDList()) {
      if (!isInternal(id)) edge_ids.push_back(id);
    }
    std::sort(edge_ids.begin(), edge_ids.end());
    for (const auto& id : edge_ids) {
      EdgeGeometry e;
      e.id = id;
      for (size_t i = 0; i < net.lanes.size(); ++i) {
        if (net.lanes[i].edge_id == id) e.lanes.push_back(static_cast<int>(i));
      }
      const auto it = ends.find(id);
      if (it != ends.end()) {
        e.from_junction = it->second.first;
        e.to_junction = it->second.second;
      } else if (!e.lanes.empty()) {
        const auto& shape = net.lanes[static_cast<size_t>(e.lanes.front())].shape;
        if (!shape.empty()) {
          e.from_junction = nearestJunction(shape.front(), junction_positions);
          e.to_junction = nearestJunction(shape.back(), junction_positions);
        }
      }
      for (size_t k = 0; k < e.lanes.size(); ++k) {
        LaneGeometry& l = net.lanes[static_cast<size_t>(e.lanes[k])];
        if (k > 0) l.right_neighbour = net.lanes[static_cast<size_t>(e.lanes[k - 1])].id;
        if (k + 1 < e.lanes.size())
          l.left_neighbour = net.lanes[static_cast<size_t>(e.lanes[k + 1])].id;
      }
      net.edges.push_back(std::move(e));
    }
  });
  linkOppositeEdges(net);
  net.boundaries = deriveBoundaries(net);
  return net;
}

}  // namespace ades::sim
