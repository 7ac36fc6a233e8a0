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
  return {"day", "sunny", "overcast", "dusk", "night", "fog", "rain"};
}

Lighting lightingPreset(const std::string& name) {
  Lighting l;  // the header defaults are the "day" preset
  if (name == "day") {
    // Clear midday-ish sky: high sun, full intensity, blue sky, sun shadows.
  } else if (name == "sunny") {
    // Clear summer noon: the sun high in the south, a little brighter than day, a deeper blue
    // sky and hard shadows straight across east-west roads.
    l.sun_elevation_deg = 60.0;
    l.sun_azimuth_deg = 180.0;
    l.sun_intensity = 1.15;
    l.ambient = 0.4;
    l.exposure = 0.95;
    l.sky_zenith = {0.25f, 0.48f, 0.85f};
    l.sky_horizon = {0.70f, 0.80f, 0.92f};
    l.sun_colour = {1.0f, 0.98f, 0.93f};
    l.shadows = true;
  } else if (name == "overcast") {
    // Cloud cover: the sun is a faint diffuse glow, the sky does most of the lighting and is grey;
    // no hard shadows.
    l.sun_elevation_deg = 45.0;
    l.sun_intensity = 0.2;
    l.ambient = 0.8;
    l.exposure = 1.0;
    l.sky_zenith = {0.62f, 0.64f, 0.67f};
    l.sky_horizon = {0.78f, 0.79f, 0.80f};
    l.sun_colour = {0.95f, 0.95f, 0.95f};
    l.shadows = false;
  } else if (name == "dusk") {
    // Low western sun, warm and dim; a darker sky and a lower exposure. Shadows are long (the
    // sun is 8 deg up, so a 10 m building throws one about 70 m long). Street lamps and low
    // beams are coming on.
    l.sun_elevation_deg = 8.0;
    l.sun_azimuth_deg = 260.0;
    l.sun_intensity = 0.6;
    l.ambient = 0.2;
    l.exposure = 0.9;
    l.sky_zenith = {0.20f, 0.25f, 0.45f};
    l.sky_horizon = {0.95f, 0.60f, 0.35f};
    l.sun_colour = {1.0f, 0.62f, 0.32f};
    l.shadows = true;
    l.headlight_intensity = 0.5;
    l.lamp_intensity = 0.5;
    l.retroreflection = 0.3;
  } else if (name == "night") {
    // Sun well below the horizon: no sun light, a trace of sky glow, a near-black sky. Light
    // comes from the ego's low beams and the street lamps; signs and paint return the beams
    // (retroreflection); the exposure is opened up.
    l.sun_elevation_deg = -20.0;
    l.sun_azimuth_deg = 320.0;
    l.sun_intensity = 0.0;
    l.ambient = 0.03;
    l.exposure = 1.6;
    l.sky_zenith = {0.005f, 0.008f, 0.02f};
    l.sky_horizon = {0.03f, 0.035f, 0.05f};
    l.sun_colour = {0.0f, 0.0f, 0.0f};
    l.shadows = false;
    l.headlight_intensity = 1.0;
    l.lamp_intensity = 1.0;
    l.retroreflection = 1.0;
  } else if (name == "fog") {
    // Overcast with ground fog: visibility (contrast down to 5 %) of about 3 / 0.025 = 120 m.
    l.sun_elevation_deg = 40.0;
    l.sun_intensity = 0.15;
    l.ambient = 0.75;
    l.exposure = 1.0;
    l.fog_density = 0.025;
    l.sky_zenith = {0.72f, 0.73f, 0.75f};
    l.sky_horizon = {0.80f, 0.80f, 0.81f};
    l.sun_colour = {0.95f, 0.95f, 0.95f};
    l.shadows = false;
    l.headlight_intensity = 0.5;
  } else if (name == "rain") {
    // Steady rain under dark cloud: dim, grey, a little haze, a wet road (rain 1), low beams on.
    l.sun_elevation_deg = 40.0;
    l.sun_intensity = 0.1;
    l.ambient = 0.5;
    l.exposure = 0.9;
    l.fog_density = 0.004;
    l.rain = 1.0;
    l.sky_zenith = {0.38f, 0.40f, 0.43f};
    l.sky_horizon = {0.52f, 0.54f, 0.56f};
    l.sun_colour = {0.85f, 0.86f, 0.88f};
    l.shadows = false;
    l.headlight_intensity = 1.0;
    l.retroreflection = 0.3;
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
