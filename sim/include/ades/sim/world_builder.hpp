#pragma once
/// Builds the static world of a scenario from its network: signs and roadside scenery.
#include <vector>

#include "ades/sim/road_network.hpp"
#include "ades/sim/scenario.hpp"
#include "ades/sim/world.hpp"

namespace ades::sim {

/// Explicit placements plus the scatter along the ego route. Throws ScenarioError at the
/// placement's line for an unknown edge or a position past the edge's length.
std::vector<SignInstance> placeSigns(const RoadNetwork& net, const Scenario& scenario);

/// Buildings, trees, poles, street lamps, sidewalks, curbs and tunnels from the seed; nothing
/// stands on a carriageway, a junction or in front of a sign. Throws ScenarioError for a tunnel
/// on an unknown edge or past its length.
Scenery generateScenery(const RoadNetwork& net, const Scenario& scenario,
                        const std::vector<SignInstance>& signs);

/// m, the ego's body width assumed by checkEgoManeuvers() (SUMO's default car).
inline constexpr double kEgoWidthM = 1.8;

/// The ego manoeuvres against the network, before driving: when every edge of the ego route
/// has the same number of lanes, no change_lane may lead past the leftmost lane (otherwise
/// SumoSession reports it when the change is due); a drift must keep the ego's body inside the
/// narrowest lane of the route (|drift_m| <= width / 2 - kEgoWidthM / 2). Throws ScenarioError
/// at the manoeuvre's line, field ego.maneuvers[i].change_lane or .drift_m.
void checkEgoManeuvers(const RoadNetwork& net, const Scenario& scenario);

}  // namespace ades::sim
