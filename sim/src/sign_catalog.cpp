// The Turkish traffic-sign catalog: the thesis' four families (Appendices C-F: warning,
// regulatory, prohibition, informational signs in Turkey) as stable class ids.
//
// Id blocks: 1-99 warning, 101-199 prohibition, 201-299 regulatory, 301-399 informational.
// Ids are stable forever: a class that is dropped leaves its id unused; new classes take
// the next free id of their block.
//
// Codes are those of the KGM (Karayollari Genel Mudurlugu) sign standard: "T-" tehlike uyari
// (warning), "TT-" trafik tanzim (prohibition and mandatory), "B-" bilgi (information),
// "P-" duraklama ve park etme (stopping and parking). A code is left empty where the sources
// at hand disagree or give none (e.g. the side-road junction variants T-22a..e, the P-1/P-2
// no-parking pair, which editions number the other way round).
#include "ades/sim/sign_catalog.hpp"

namespace ades::sim {

const char* toString(SignFamily f) {
  switch (f) {
    case SignFamily::kWarning:
      return "warning";
    case SignFamily::kProhibition:
      return "prohibition";
    case SignFamily::kRegulatory:
      return "regulatory";
    case SignFamily::kInformational:
      return "informational";
  }
  return "?";
}

const char* toString(SignShape s) {
  switch (s) {
    case SignShape::kCircle:
      return "circle";
    case SignShape::kTriangle:
      return "triangle";
    case SignShape::kInvertedTriangle:
      return "inverted_triangle";
    case SignShape::kOctagon:
      return "octagon";
    case SignShape::kRectangle:
      return "rectangle";
  }
  return "?";
}

namespace {

SignClass warning(int id, const char* key, const char* code, const char* name) {
  return {id, key, code, name, SignFamily::kWarning, SignShape::kTriangle, true};
}
SignClass prohibition(int id, const char* key, const char* code, const char* name) {
  const bool red_rim = id != 111 && id != 116 && id != 117 && id != 120;
  return {id, key, code, name, SignFamily::kProhibition, SignShape::kCircle, red_rim};
}
SignClass regulatory(int id, const char* key, const char* code, const char* name,
                     SignShape shape = SignShape::kCircle) {
  return {id, key, code, name, SignFamily::kRegulatory, shape, false};
}
SignClass informational(int id, const char* key, const char* code, const char* name) {
  return {id, key, code, name, SignFamily::kInformational, SignShape::kRectangle, false};
}

}  // namespace

const std::vector<SignClass>& signCatalog() {
  static const std::vector<SignClass> kCatalog = {
      // Warning (tehlike uyari): red-bordered white triangle, vertex up, black pictogram.
      warning(1, "bend_left", "T-1b", "Dangerous bend to the left"),
      warning(2, "bend_right", "T-1a", "Dangerous bend to the right"),
      warning(3, "double_bend_left", "T-2b", "Double bend, first to the left"),
      warning(4, "double_bend_right", "T-2a", "Double bend, first to the right"),
      warning(5, "crossroads", "T-21", "Crossroads (uncontrolled junction)"),
      warning(6, "side_road_right", "", "Side road joining from the right"),
      warning(7, "pedestrian_crossing_ahead", "T-11", "Pedestrian crossing ahead"),
      warning(8, "children", "T-12", "Children (school crossing)"),
      warning(9, "road_works", "T-15", "Road works"),
      warning(10, "slippery_road", "T-8", "Slippery road"),
      warning(11, "road_narrows_both", "T-4a", "Road narrows on both sides"),
      warning(12, "road_narrows_left", "T-4c", "Road narrows on the left"),
      warning(13, "road_narrows_right", "T-4b", "Road narrows on the right"),
      warning(14, "uneven_road", "T-7", "Uneven road (bumps)"),
      warning(15, "falling_rocks", "T-10", "Falling rocks (loose slope)"),
      warning(16, "traffic_lights_ahead", "T-16", "Traffic lights ahead"),
      warning(17, "two_way_traffic", "T-19", "Two-way traffic"),
      warning(18, "domestic_animals", "T-14a", "Domestic animals (cattle)"),
      warning(19, "wild_animals", "T-14b", "Wild animals (deer)"),
      warning(20, "cyclists", "T-13", "Cyclists"),
      warning(21, "roundabout_ahead", "", "Roundabout ahead"),
      warning(22, "general_danger", "T-20", "Other danger"),

      // Prohibition (trafik tanzim): red-bordered white circle.
      prohibition(101, "speed_limit_20", "TT-29", "Speed limit 20 km/h"),
      prohibition(102, "speed_limit_30", "TT-29", "Speed limit 30 km/h"),
      prohibition(103, "speed_limit_40", "TT-29", "Speed limit 40 km/h"),
      prohibition(104, "speed_limit_50", "TT-29", "Speed limit 50 km/h"),
      prohibition(105, "speed_limit_60", "TT-29", "Speed limit 60 km/h"),
      prohibition(106, "speed_limit_70", "TT-29", "Speed limit 70 km/h"),
      prohibition(107, "speed_limit_80", "TT-29", "Speed limit 80 km/h"),
      prohibition(108, "speed_limit_90", "TT-29", "Speed limit 90 km/h"),
      prohibition(109, "speed_limit_100", "TT-29", "Speed limit 100 km/h"),
      prohibition(110, "speed_limit_120", "TT-29", "Speed limit 120 km/h"),
      prohibition(111, "no_entry", "TT-4", "No entry"),
      prohibition(112, "no_left_turn", "TT-26b", "No left turn"),
      prohibition(113, "no_right_turn", "TT-26a", "No right turn"),
      prohibition(114, "no_u_turn", "TT-26c", "No U-turn"),
      prohibition(115, "no_overtaking", "TT-27", "No overtaking"),
      prohibition(116, "no_parking", "", "No parking"),
      prohibition(117, "no_stopping", "", "No stopping or parking"),
      prohibition(118, "no_horn", "TT-30", "Use of horn prohibited"),
      prohibition(119, "closed_to_all_vehicles", "TT-5", "Closed to all vehicles"),
      prohibition(120, "end_of_restrictions", "TT-32", "End of all restrictions"),

      // Regulatory (trafik tanzim): priority signs and blue mandatory discs.
      regulatory(201, "stop", "TT-2", "Stop (DUR)", SignShape::kOctagon),
      regulatory(202, "yield", "TT-1", "Give way", SignShape::kInvertedTriangle),
      regulatory(203, "ahead_only", "TT-35c", "Ahead only"),
      regulatory(204, "turn_left", "TT-35b", "Turn left"),
      regulatory(205, "turn_right", "TT-35a", "Turn right"),
      regulatory(206, "keep_right", "TT-36a", "Keep right"),
      regulatory(207, "keep_left", "TT-36b", "Keep left"),
      regulatory(208, "roundabout", "TT-37", "Roundabout (drive around the island)"),

      // Informational (bilgi): blue rectangles with a white symbol.
      informational(301, "pedestrian_crossing", "", "Pedestrian crossing"),
      informational(302, "parking", "P-3a", "Parking"),
      informational(303, "hospital", "B-15", "Hospital"),
      informational(304, "one_way", "", "One-way road"),
      informational(305, "dead_end", "", "Dead end"),
  };
  return kCatalog;
}

const SignClass* findSignClass(const std::string& key) {
  for (const auto& c : signCatalog())
    if (c.key == key) return &c;
  return nullptr;
}

const SignClass* findSignClass(int id) {
  for (const auto& c : signCatalog())
    if (c.id == id) return &c;
  return nullptr;
}

}  // namespace ades::sim
