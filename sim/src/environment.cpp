#include "ades/sim/environment.hpp"

#include <stdexcept>

namespace ades::sim {

namespace {

std::string joinNames(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) {
    if (!out.empty()) out += ", ";
    out += n;
  }
  return out;
}

}  // namespace

std::vector<std::string> lightingPresetNames() {
  return {"day", "overcast", "dusk"};
}

Lighting lightingPreset(const std::string& name) {
  Lighting l;  // the header defaults are the "day" preset
  if (name == "day") {
    // Clear midday-ish sky: high sun, full intensity, blue sky.
  } else if (name == "overcast") {
    // Cloud cover: the sun is a faint diffuse glow, the sky does most of the lighting and is grey.
    l.sun_elevation_deg = 45.0;
    l.sun_intensity = 0.2;
    l.ambient = 0.8;
    l.exposure = 1.0;
    l.sky_zenith = {0.62f, 0.64f, 0.67f};
    l.sky_horizon = {0.78f, 0.79f, 0.80f};
    l.sun_colour = {0.95f, 0.95f, 0.95f};
  } else if (name == "dusk") {
    // Low western sun, warm and dim; a darker sky and a lower exposure.
    l.sun_elevation_deg = 8.0;
    l.sun_azimuth_deg = 260.0;
    l.sun_intensity = 0.6;
    l.ambient = 0.2;
    l.exposure = 0.7;
    l.sky_zenith = {0.20f, 0.25f, 0.45f};
    l.sky_horizon = {0.95f, 0.60f, 0.35f};
    l.sun_colour = {1.0f, 0.62f, 0.32f};
  } else {
    throw std::invalid_argument("unknown lighting preset '" + name +
                                "'; expected one of: " + joinNames(lightingPresetNames()));
  }
  l.preset = name;
  return l;
}

std::vector<std::string> markingPresetNames() {
  return {"standard", "yellow_centre", "dashed_centre"};
}

MarkingStyle markingPreset(const std::string& name) {
  MarkingStyle m;  // the header defaults are the "standard" preset
  if (name == "standard") {
    // White edge and lane lines, solid white centre line.
  } else if (name == "yellow_centre") {
    m.centre_colour = {0.85f, 0.65f, 0.10f};
  } else if (name == "dashed_centre") {
    m.centre_dashed = true;
  } else {
    throw std::invalid_argument("unknown marking preset '" + name +
                                "'; expected one of: " + joinNames(markingPresetNames()));
  }
  m.preset = name;
  return m;
}

}  // namespace ades::sim
