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

}  // namespace ades::sim
