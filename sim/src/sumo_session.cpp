#include "ades/sim/sumo_session.hpp"

#include <libsumo/libsumo.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <utility>

namespace ades::sim {
namespace {

constexpr const char* kEgoId = "ego";
constexpr const char* kEgoRoute = "ego_route";
constexpr const char* kEgoType = "ego_type";
constexpr double kPi = 3.14159265358979323846;

/// libsumo is process-global, so is the session's state.
std::atomic<bool> g_session_live{false};

enum class EgoState { kNone, kAdded, kInserted };

struct SessionState {
  std::string net_file;
  EgoState ego = EgoState::kNone;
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

}  // namespace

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
                                     std::to_string(options.seed),
                                     "--begin",
                                     "0",
                                     "--no-step-log",
                                     "--no-warnings"};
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
  });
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
    if (target_ms > libsumo::Simulation::getCurrentTime()) {
      libsumo::Simulation::step(static_cast<double>(target_ms) / 1000.0);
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
    return pose;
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
