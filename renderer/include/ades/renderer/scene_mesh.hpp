#pragma once
/// CPU side of the renderer: the static triangle mesh built once per scene from a road network
/// (ground, asphalt, markings). No OpenGL here, so it is testable on its own.
#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "ades/sim/environment.hpp"
#include "ades/sim/road_network.hpp"

namespace ades::renderer {

/// Surface albedos (linear 0..1) of the materials that are not paint.
struct SurfaceAlbedo {
  sim::Rgb asphalt = {0.085f, 0.085f, 0.09f};  ///< linear 0..1, mean albedo of the road surface
  sim::Rgb ground = {0.07f, 0.10f, 0.04f};     ///< linear 0..1, mean albedo of the verge (grass)
};

/// One vertex as uploaded to the GPU.
struct MeshVertex {
  std::array<float, 3> position;  ///< m, world position minus SceneMesh::origin
  std::array<float, 3> normal;    ///< unit, world frame, z up
  std::array<float, 3> albedo;    ///< linear 0..1, mean albedo (texture varies it in the shader)
  /// m, markings only: from the stripe's centre line to this (edge) vertex, so the renderer can
  /// widen the stripe by a pixel for its coverage anti-aliasing. Zero elsewhere.
  std::array<float, 3> lateral = {0.0f, 0.0f, 0.0f};
  float across = 0.0f;  ///< markings only: +1 on the left edge, -1 on the right edge, else 0
};

/// A contiguous run of SceneMesh::indices (whole triangles).
struct IndexRange {
  std::uint32_t first = 0;  ///< index of the first element in SceneMesh::indices
  std::uint32_t count = 0;  ///< number of indices (3 per triangle)
};

struct SceneMesh {
  Eigen::Vector3d origin =
      Eigen::Vector3d::Zero();  ///< m, world point the positions are relative to
  std::vector<MeshVertex> vertices;
  std::vector<std::uint32_t> indices;  ///< triangles, grouped as markings, asphalt, ground
  IndexRange markings;                 ///< painted lines (stripes with lateral/across set)
  IndexRange asphalt;                  ///< lanes and junctions
  IndexRange ground;                   ///< grid under everything, network bbox + margin
};

/// Ear-clipping triangulation of a simple polygon in either orientation. A closing point equal
/// to the first, repeated consecutive points and collinear points are tolerated. Returns index
/// triples into polygon; empty when it has no area. A self-intersecting outline falls back to a
/// fan for what cannot be clipped.
std::vector<std::array<int, 3>> triangulatePolygon(const std::vector<Eigen::Vector2d>& polygon);

/// Dashes along a polyline: pieces of dash_m arc length separated by gap_m, the first starting
/// at the first point. Dashes run on across the polyline's vertices (a piece keeps them); the
/// last one is cut at the end. gap_m <= 0 gives the whole line; dash_m <= 0 gives nothing.
std::vector<std::vector<Eigen::Vector3d>> dashPieces(const std::vector<Eigen::Vector3d>& line,
                                                     double dash_m, double gap_m);

/// The static scene: a ground grid (z 2 cm under the lowest road point) over the network's
/// bounding box grown by ground_margin_m, lane strips between offsetPolyline(shape, +-width/2),
/// triangulated junction polygons, and marking stripes of style.line_width_m centred on each
/// boundary (kSolid continuous, kDashed dashed, kCentre in centre_colour and dashed when
/// style.centre_dashed, kNone nothing). Markings lie in the road surface (no lift, so they
/// project exactly where the boundary does); the renderer draws them after the asphalt with a
/// depth offset, widened by a pixel and blended by coverage. Long segments are split to <= 20 m.
SceneMesh buildSceneMesh(const sim::RoadNetwork& net, const sim::MarkingStyle& style,
                         const SurfaceAlbedo& albedo = {}, double ground_margin_m = 1000.0);

}  // namespace ades::renderer
