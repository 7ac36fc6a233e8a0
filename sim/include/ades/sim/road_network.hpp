#pragma once
/// Road geometry of a SUMO network, as the renderer draws it and ground truth projects it.
#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace ades::sim {

struct LaneGeometry {
  std::string id;                      ///< SUMO lane id, e.g. "E0_1"
  std::string edge_id;                 ///< SUMO edge id
  int index = 0;                       ///< 0 = rightmost lane of the edge
  std::vector<Eigen::Vector3d> shape;  ///< m, centreline in driving direction, network coords
  double width_m = 3.2;                ///< m
  std::string left_neighbour;          ///< lane id on the left in the same edge, or empty
  std::string right_neighbour;         ///< lane id on the right in the same edge, or empty
};

struct EdgeGeometry {
  std::string id;
  std::string from_junction;
  std::string to_junction;
  std::vector<int> lanes;  ///< indices into RoadNetwork::lanes, rightmost first
  std::string
      opposite_edge;  ///< edge from to_junction to from_junction sharing the centre, or empty
};

struct JunctionGeometry {
  std::string id;
  std::vector<Eigen::Vector3d> shape;  ///< m, outline polygon, network coords
};

enum class MarkingType { kNone, kSolid, kDashed, kCentre };
const char* toString(MarkingType t);

/// A border between two lanes, or between a lane and the roadside, with its painted marking.
struct LaneBoundary {
  std::string id;       ///< "<edge>:<k>", k = 0 right of lane 0, k = n left of lane n-1
  std::string edge_id;  ///< edge whose lanes it borders
  std::vector<Eigen::Vector3d> polyline;  ///< m, along the edge's driving direction
  MarkingType type = MarkingType::kSolid;
  std::string left_lane;   ///< lane id on its left (for a centre line: the opposite edge's lane)
  std::string right_lane;  ///< lane id on its right, or empty at the road edge
};

struct RoadNetwork {
  std::vector<LaneGeometry> lanes;  ///< normal lanes (junction-internal lanes left out)
  std::vector<EdgeGeometry> edges;  ///< normal edges
  std::vector<JunctionGeometry> junctions;
  std::vector<LaneBoundary> boundaries;  ///< from deriveBoundaries()

  const LaneGeometry* findLane(const std::string& id) const;
  const EdgeGeometry* findEdge(const std::string& id) const;
};

/// Polyline offset sideways by offset_m (left of the driving direction positive), with mitred
/// joints, so a lane's borders follow its curves.
std::vector<Eigen::Vector3d> offsetPolyline(const std::vector<Eigen::Vector3d>& line,
                                            double offset_m);

/// Lane borders from the lane topology: solid on the right edge of lane 0, dashed between lanes
/// of one edge, and on the left of the leftmost lane a centre line where an opposite edge
/// exists (emitted once per pair, by the edge whose id sorts first) or solid where none does.
std::vector<LaneBoundary> deriveBoundaries(const RoadNetwork& net);

/// Pairs edges with their opposite direction (same junctions, reversed, centrelines within
/// tolerance) and fills EdgeGeometry::opposite_edge.
void linkOppositeEdges(RoadNetwork& net, double tolerance_m = 0.5);

}  // namespace ades::sim
