#pragma once
/// CPU side of the renderer: the static triangle meshes built once per scene from a road network
/// (ground, asphalt, markings) and from the world (signs, scenery), and the vehicle shapes. No
/// OpenGL here, so it is testable on its own.
#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "ades/sim/environment.hpp"
#include "ades/sim/road_network.hpp"
#include "ades/sim/world.hpp"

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
  /// Patched asphalt (MarkingStyle::patches_per_km): quads drawn over the asphalt, under paint
  IndexRange patches;
  IndexRange shoulders;  ///< asphalt shoulders (appendShoulders), drawn as asphalt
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
///
/// Marking wear (all from seed, each on its own stream; off at the defaults, which give the mesh
/// of a style without these fields): style.road_albedo replaces albedo.asphalt; paint colours
/// are mixed toward the asphalt albedo by style.fade; style.missing leaves that share of the
/// dashes, and of 3-10 m pieces of solid lines, unpainted; style.double_centre paints the
/// centre line as two stripes double_gap_m apart (clear gap), centred on the boundary;
/// style.patches_per_km adds patches (darker x 0.55-0.85 or lighter x 1.3-1.8 rectangles,
/// 1.5-8 m long, 0.8 m to 1.2 lane widths wide, up to 0.6 lane widths off the lane centre).
/// style.wear is the renderer's (a shader uniform).
SceneMesh buildSceneMesh(const sim::RoadNetwork& net, const sim::MarkingStyle& style,
                         const SurfaceAlbedo& albedo = {}, double ground_margin_m = 1000.0,
                         std::uint32_t seed = 0);

/// Appends asphalt shoulders (sim::Scenery::shoulders: quads between left_m and right_m, at
/// their height) of the given albedo to a scene mesh as its `shoulders` range.
void appendShoulders(SceneMesh& mesh, const std::vector<sim::RoadsideStrip>& strips,
                     const sim::Rgb& albedo);

/// One vertex of the object meshes (scenery, signs, vehicles) as uploaded to the GPU. All object
/// surfaces are closed or one-sided and wound counter-clockwise seen from where their normal
/// points (the renderer culls back faces).
struct ObjectVertex {
  /// m, world position minus WorldMesh::origin; for the vehicle shapes a unit local frame
  /// (x forward, front bumper at 0 and rear at -1; y left in [-0.5, 0.5]; z up in [0, 1])
  std::array<float, 3> position;
  std::array<float, 3> normal;  ///< unit, same frame as position
  std::array<float, 3> albedo;  ///< linear 0..1
  /// Building walls: m along the wall and above its foot (window pattern). Sign faces: picture
  /// coordinates 0..1 (u right and v down as the viewer sees the face). Else zero.
  std::array<float, 2> uv = {0.0f, 0.0f};
  /// Material parameters, meaning by the program that draws the vertex.
  /// Objects: [0] facade: 1 window pattern, -1 a tunnel's inside (no sky light; its lamps burn
  /// day and night), 0 plain; [1] specular 0..1; [2] emission (> 0 lit by the lamps'
  /// intensity, < 0 by the vehicles' lights, magnitude 0..1); [3] tint 0/1 (albedo times the
  /// vehicle's colour). Sign faces: [0] picture layer, [1] fade 0..1, [2] retroreflective gain.
  std::array<float, 4> material = {0.0f, 0.0f, 0.0f, 0.0f};
  std::int32_t id = 0;  ///< ID-buffer value (kId* encoding of renderer.hpp)
};

/// A light of the static world.
struct LampLight {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  ///< m, world (not origin-relative)
  bool tunnel = false;  ///< tunnel ceiling lamp (lit day and night) rather than a street lamp
};

/// A spatial cell of the world mesh: its triangles are three consecutive runs of
/// WorldMesh::indices (casters, then the other opaque ones, then sign faces), so the renderer
/// can cull whole cells against the view and the sun's shadow box and draw them near to far.
struct WorldChunk {
  std::array<float, 3> lo = {0.0f, 0.0f, 0.0f};  ///< m, bounds of its vertices (origin-relative)
  std::array<float, 3> hi = {0.0f, 0.0f, 0.0f};  ///< m
  IndexRange casters;                            ///< opaque triangles that cast sun shadows
  IndexRange others;  ///< opaque ones that do not (sidewalks, curbs, sign backs); follow casters
  IndexRange faces;   ///< sign faces (cast shadows; drawn by the sign program); follow others
};

/// Static objects of a world in one mesh.
struct WorldMesh {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  ///< m, positions are relative to this
  std::vector<ObjectVertex> vertices;
  std::vector<std::uint32_t> indices;  ///< the chunks' triangles, then tunnel_ceilings
  /// Triangles grouped by kWorldChunkM x kWorldChunkM cells of their centroids, in order of the
  /// cells (x then y index); within a cell in the order they were built.
  std::vector<WorldChunk> chunks;
  /// A copy of the tunnel ceilings' undersides (after all chunks), for the renderer's map of
  /// where the sky is covered.
  IndexRange tunnel_ceilings;
  /// Class id of each picture layer (ObjectVertex::material[0] of the faces indexes this).
  std::vector<int> sign_classes;
  /// Wear of each picture layer (same length): unworn signs of a class share one layer with
  /// the default SignWear, each distinct wear gets its own (renderer::wearSign).
  std::vector<sim::SignWear> sign_wear;
  std::vector<LampLight> lamps;  ///< street-lamp heads and tunnel ceiling lamps
};

inline constexpr double kWorldChunkM = 32.0;  ///< m, side of the world mesh's cells

/// Appearance constants of the world mesh.
inline constexpr float kSignBackOffsetM = 0.01f;  ///< m, back plate behind the face
inline constexpr float kSignPostSizeM = 0.06f;    ///< m, square post section
inline constexpr float kTunnelWallM = 0.6f;       ///< m, wall and roof thickness
/// The face axes shared with ground truth (sim/world.hpp).
using sim::signFaceAxes;

/// The static world relative to origin:
/// - Signs: the face is the class's outline (sim::signOutline; an unknown class is a rectangle)
///   of face_size_m on the face axes, picture coordinates u = 0.5 - x, v = 0.5 - y (so the
///   picture reads left to right for the viewer); a grey back plate of the same outline
///   kSignBackOffsetM behind it facing away; when has_post a grey kSignPostSizeM square post
///   behind the plate from the ground (the z of the nearest of ground_points in x, y, else 0)
///   up to the face centre. Face ids kIdSignBase + instance_id, back and post kIdSignBackBase +
///   instance_id. With bend_rad > 0 the face and its plate are two planes, the outline cut at
///   x = 0 and each half placed by sim::signFacePoint (turned back by bend_rad / 2, so each half
///   has its own normal and shading); the post moves back by the fold. The face's
///   retroreflective gain (material[2]) is sign.retro.
/// - Buildings: length x width x height boxes about base_m turned by yaw_rad, walls with the
///   window pattern, a darker roof.
/// - Trees: a trunk (0.3 m square up to 40 % of height_m) and an icosahedral ellipsoid crown
///   (diameter width_m across, length_m along yaw_rad, each clamped to [0.5, 0.8 height_m]) from
///   30 % to 100 % of height_m.
/// - Poles: a square post of side clamp(width_m, 0.05, 0.6) and height_m.
/// - Street lamps: a 0.16 m pole of height_m, an arm reaching clamp(length_m, 0.3, 4) m along
///   yaw_rad at the top and a lamp head at its end whose underside glows; a LampLight under it.
/// - Sidewalks and curbs: a slab between left_m and right_m, top height_m above them, with
///   vertical sides and end caps. Their id is 0 (ground), like the road.
/// - Tunnels: inner walls at +-half_width_m from centre_m, the ceiling height_m above it,
///   kTunnelWallM thick walls and roof with portal faces, ceiling lamps every lamp_spacing_m
///   (the first half a spacing in) with a LampLight under each.
/// Buildings, trees, poles, lamps and tunnels have id kIdScenery; all but sidewalks, curbs and
/// sign backs cast shadows. Degenerate objects (non-finite
/// or non-positive sizes, strips with fewer than two points or unequal borders, centre lines of
/// fewer than two points) are skipped.
WorldMesh buildWorldMesh(const sim::Scenery& scenery, const std::vector<sim::SignInstance>& signs,
                         const Eigen::Vector3d& origin,
                         const std::vector<Eigen::Vector3d>& ground_points = {});

/// The two vehicle shapes in the unit local frame of ObjectVertex (scaled per vehicle by length,
/// width and height): a car (body, greenhouse with dark windows, wheels, lights) and a truck
/// (cab with windscreen, cargo box, chassis, wheels, lights). Body parts are tinted by the
/// vehicle's colour; ids are 0 (the instance adds kIdVehicleBase + index).
struct VehicleMeshes {
  std::vector<ObjectVertex> vertices;
  std::vector<std::uint32_t> indices;
  IndexRange car;
  IndexRange truck;
  /// Shadow casters: boxes of the shapes' body and cabin (car) or cab, cargo box and chassis
  /// (truck), far fewer triangles for the sun's depth map.
  IndexRange car_shadow;
  IndexRange truck_shadow;
};
VehicleMeshes buildVehicleMeshes();

}  // namespace ades::renderer
