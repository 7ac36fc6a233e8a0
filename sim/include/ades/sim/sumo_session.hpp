#pragma once
/// RAII over libsumo in process. libsumo is process-global: at most one session exists at a
/// time (a second constructor throws); run several processes for parallelism.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "ades/sim/road_network.hpp"
#include "ades/sim/scenario.hpp"
#include "ades/sim/vehicle_pose.hpp"
#include "ades/sim/world.hpp"

namespace ades::sim {

/// Any failure reported by SUMO, with SUMO's own message.
class SumoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct SumoOptions {
  std::string net_file;                 ///< .net.xml to load
  std::uint32_t seed = 1;               ///< SUMO --seed
  double step_length_s = 0.001;         ///< s, SUMO --step-length
  std::vector<std::string> extra_args;  ///< appended to SUMO's command line
  /// Lane changes move sideways over time (SUMO --lanechange.duration, the continuous
  /// lane-change model) instead of jumping to the next lane in one step. Needed for an ego with
  /// change_lane manoeuvres (usesContinuousLaneChanges()); it also makes the lane changes of
  /// other traffic take kTrafficLaneChangeS.
  bool continuous_lane_changes = false;
};

/// s, how long a lane change of other traffic takes with continuous_lane_changes.
inline constexpr double kTrafficLaneChangeS = 3.0;

/// True when the ego's manoeuvres need SumoOptions::continuous_lane_changes.
bool usesContinuousLaneChanges(const EgoSpec& ego);

class SumoSession {
 public:
  explicit SumoSession(const SumoOptions& options);
  ~SumoSession();
  SumoSession(const SumoSession&) = delete;
  SumoSession& operator=(const SumoSession&) = delete;

  /// Inserts the ego vehicle ("ego") on its route now. Throws SumoError for an unknown or
  /// disconnected route, or for change_lane manoeuvres without continuous_lane_changes.
  /// Manoeuvres (ego.maneuvers) run at their at_s after the first step the ego is on the road
  /// (ScenarioWorld's frame 0), at the same SUMO millisecond however stepTo() slices time. With
  /// manoeuvres the ego's own lane-change model is limited to strategic changes its route
  /// needs: it never changes lanes to keep right, gain speed or cooperate, so a commanded
  /// change is not undone. Without manoeuvres the ego drives exactly as before.
  void addEgo(const EgoSpec& ego);
  /// Advances SUMO until its time is >= t_s.
  void stepTo(double t_s);
  double time() const;
  /// False before insertion and after the ego has left the network.
  bool egoActive() const;
  /// Ego state now, with the lateral offset of a drift manoeuvre applied (see sumo_session.cpp).
  /// Throws SumoError when the ego is not active, and stepTo() throws one when a change_lane
  /// manoeuvre finds no lane on that side of the ego's edge.
  VehiclePose egoPose() const;
  /// Starts other traffic: vehicles on random routes from the seed, topped up during stepTo()
  /// to keep about spec.vehicles_per_km on the network. No-op for vehicles_per_km == 0.
  void addTraffic(const TrafficSpec& spec, std::uint32_t seed);
  /// Every vehicle but the ego, now. Colours and kinds are fixed per vehicle id (seeded).
  std::vector<VehicleState> vehicles() const;
  /// Lane, edge and junction geometry with the derived lane boundaries.
  RoadNetwork network() const;
};

}  // namespace ades::sim
