#pragma once
/// Generated roads for sampled scenarios, written as SUMO plain node/edge XML (netconvert
/// builds the net as for any `network: {nodes, edges}` scenario). Two layouts:
///  - a sequence of pieces (straights, constant-radius curves, S-bends) joined by clothoid
///    transitions, so that the curvature, and so the lane lines' image, never jumps; grades are
///    smoothed the same way;
///  - a junction grid of straight streets.
/// Every road starts at the origin heading east (+x), so a sun azimuth of 90 deg is ahead of
/// the ego at departure.
#include <string>
#include <vector>

namespace ades::sim {

struct RoadPiece {
  enum class Kind { kStraight, kCurve, kSBend };
  Kind kind = Kind::kStraight;
  double length_m = 100.0;     ///< m, straight length, or arc length of each arc of a curve
  double radius_m = 500.0;     ///< m, arc radius (curves and S-bends)
  bool left = true;            ///< the (first) arc turns left
  double transition_m = 30.0;  ///< m, clothoid length into and out of each arc
  double grade_pct = 0.0;      ///< %, rise per 100 m along the piece (smoothed at the joins)
};

struct GridLayout {
  int blocks = 3;               ///< streets' blocks along each axis (blocks + 1 nodes per axis)
  double block_m = 120.0;       ///< m, junction to junction
  bool traffic_lights = false;  ///< junction type: traffic_light, else priority
  enum class Turn { kNone, kLeft, kRight };
  Turn turn = Turn::kNone;  ///< the ego's route: straight east, or one turn
  int turn_block = 1;       ///< junction column of the turn, 1..blocks-1
};

struct RoadSpec {
  enum class Layout { kSequence, kGrid };
  Layout layout = Layout::kSequence;
  int lanes_per_direction = 1;    ///< 1..4
  double lane_width_m = 3.5;      ///< m
  bool one_way = false;           ///< no opposite edges (sequence layout only)
  double speed_mps = 13.89;       ///< m/s, the edges' speed limit
  std::vector<RoadPiece> pieces;  ///< kSequence, in driving order
  GridLayout grid;                ///< kGrid
};

struct GeneratedRoad {
  std::string nodes_xml;           ///< the .nod.xml document
  std::string edges_xml;           ///< the .edg.xml document
  std::vector<std::string> route;  ///< the ego's edges, in driving order
  double route_length_m = 0.0;     ///< m, along the route's centreline
};

/// Length of a piece along its centreline, m (arcs plus transitions).
double pieceLength(const RoadPiece& p);

/// The road's node and edge XML. Sequence edges are "E0", "E1", ... (one per piece) and, on a
/// two-way road, "-E0", ... against them; grid edges are "g<i>_<j>g<k>_<l>" from junction
/// (i, j) to (k, l), i east and j north. Throws std::invalid_argument for values outside the
/// documented ranges (the distribution loader checks them first).
GeneratedRoad generateRoad(const RoadSpec& spec);

}  // namespace ades::sim
