#pragma once
/// Light and paint: the parts of the world that are not geometry.
#include <array>
#include <optional>
#include <string>
#include <vector>

namespace ades::sim {

using Rgb = std::array<float, 3>;  ///< linear 0..1

/// A lighting state. Presets are named points of these continuous parameters, so a sweep can
/// vary any of them.
struct Lighting {
  std::string preset = "day";
  double sun_elevation_deg = 50.0;  ///< deg above the horizon
  double sun_azimuth_deg = 135.0;   ///< deg, compass (0 north, 90 east)
  double sun_intensity = 1.0;       ///< 0..
  double ambient = 0.45;            ///< 0.., sky light on every surface
  double exposure = 1.0;            ///< multiplier before tone mapping
  double fog_density = 0.0;         ///< 1/m, exponential fog
  double rain = 0.0;                ///< 0..1
  Rgb sky_zenith = {0.35f, 0.55f, 0.85f};
  Rgb sky_horizon = {0.75f, 0.82f, 0.90f};
  Rgb sun_colour = {1.0f, 0.97f, 0.90f};
  bool shadows = true;               ///< sun casts shadows (shadow mapping)
  double headlight_intensity = 0.0;  ///< 0.., ego low beams
  double lamp_intensity = 0.0;       ///< 0.., street and tunnel lamps
  double retroreflection = 0.0;      ///< 0.., extra return of signs and paint toward the camera
};

/// Names accepted by lightingPreset().
std::vector<std::string> lightingPresetNames();
/// Throws std::invalid_argument naming the accepted presets.
Lighting lightingPreset(const std::string& name);

/// How lane markings are painted.
struct MarkingStyle {
  std::string preset = "standard";
  double line_width_m = 0.15;                 ///< m, painted stripe width
  double dash_length_m = 3.0;                 ///< m
  double gap_length_m = 5.0;                  ///< m
  Rgb colour = {0.85f, 0.85f, 0.85f};         ///< albedo of edge and lane lines
  Rgb centre_colour = {0.85f, 0.85f, 0.85f};  ///< albedo of the centre line
  bool centre_dashed = false;                 ///< centre line dashed (true) or solid
  double wear = 0.0;  ///< 0..1, paint eroded: seeded holes and thinning along the stripes
  double fade = 0.0;  ///< 0..1, paint albedo pulled toward the asphalt's
  /// 0..1, share of dashes and of 3-10 m pieces of solid lines left unpainted (seeded)
  double missing = 0.0;
  double patches_per_km = 0.0;  ///< 0..50, patched asphalt rectangles per km of lane (seeded)
  /// linear 0..1, asphalt albedo; unset: the renderer's own (RenderParams::asphalt_albedo)
  std::optional<Rgb> road_albedo;
  bool double_centre = false;  ///< centre line as two parallel stripes
  double double_gap_m = 0.1;   ///< m, 0.05..0.5, clear gap between the two centre stripes
};

std::vector<std::string> markingPresetNames();
/// "standard" (white), "yellow_centre" (solid yellow centre), "dashed_centre".
MarkingStyle markingPreset(const std::string& name);

}  // namespace ades::sim
