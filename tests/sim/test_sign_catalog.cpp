// The sign catalog: stable ids in their family blocks, unique snake_case keys, the classes
// the thesis' appendices require, shapes by family, official codes, and the look-ups.
#include <gtest/gtest.h>

#include <cctype>
#include <map>
#include <regex>
#include <set>
#include <stdexcept>
#include <string>

#include "ades/sim/sign_catalog.hpp"

namespace ades::sim {
namespace {

std::pair<int, int> idBlock(SignFamily f) {
  switch (f) {
    case SignFamily::kWarning:
      return {1, 99};
    case SignFamily::kProhibition:
      return {101, 199};
    case SignFamily::kRegulatory:
      return {201, 299};
    case SignFamily::kInformational:
      return {301, 399};
  }
  return {0, -1};
}

const SignClass& mustFind(const std::string& key) {
  const SignClass* c = findSignClass(key);
  if (!c) throw std::runtime_error("missing " + key);
  return *c;
}

TEST(SignCatalog, IdsAreUniqueOrderedAndInTheirFamilyBlock) {
  const auto& cat = signCatalog();
  ASSERT_FALSE(cat.empty());
  std::set<int> ids;
  int previous = 0;
  for (const auto& c : cat) {
    EXPECT_TRUE(ids.insert(c.id).second) << "duplicate id " << c.id;
    EXPECT_GT(c.id, previous) << c.key << ": catalog not ordered by id";
    previous = c.id;
    const auto [lo, hi] = idBlock(c.family);
    EXPECT_GE(c.id, lo) << c.key;
    EXPECT_LE(c.id, hi) << c.key;
  }
}

TEST(SignCatalog, KeysAreUniqueSnakeCaseAndNamesAreReadable) {
  const std::regex snake("^[a-z][a-z0-9]*(_[a-z0-9]+)*$");
  std::set<std::string> keys, names;
  for (const auto& c : signCatalog()) {
    EXPECT_TRUE(std::regex_match(c.key, snake)) << "'" << c.key << "'";
    EXPECT_TRUE(keys.insert(c.key).second) << "duplicate key " << c.key;
    EXPECT_GE(c.name.size(), 4u) << c.key;
    EXPECT_TRUE(names.insert(c.name).second) << "duplicate name " << c.name;
    EXPECT_TRUE(std::isupper(static_cast<unsigned char>(c.name[0]))) << c.name;
  }
}

TEST(SignCatalog, HasTheRequiredClassesOfEveryFamily) {
  const std::map<SignFamily, std::vector<std::string>> required = {
      {SignFamily::kWarning,
       {"bend_left", "bend_right", "double_bend_left", "crossroads", "side_road_right",
        "pedestrian_crossing_ahead", "children", "road_works", "slippery_road", "road_narrows_both",
        "road_narrows_left", "road_narrows_right", "uneven_road", "falling_rocks",
        "traffic_lights_ahead", "two_way_traffic", "domestic_animals"}},
      {SignFamily::kProhibition,
       {"speed_limit_20",
        "speed_limit_30",
        "speed_limit_40",
        "speed_limit_50",
        "speed_limit_60",
        "speed_limit_70",
        "speed_limit_80",
        "speed_limit_90",
        "speed_limit_100",
        "speed_limit_120",
        "no_entry",
        "no_left_turn",
        "no_right_turn",
        "no_u_turn",
        "no_overtaking",
        "no_parking",
        "no_stopping",
        "no_horn",
        "closed_to_all_vehicles",
        "end_of_restrictions"}},
      {SignFamily::kRegulatory,
       {"stop", "yield", "ahead_only", "turn_left", "turn_right", "keep_right", "keep_left",
        "roundabout"}},
      {SignFamily::kInformational,
       {"pedestrian_crossing", "parking", "hospital", "one_way", "dead_end"}},
  };
  for (const auto& [family, keys] : required)
    for (const auto& key : keys) {
      const SignClass* c = findSignClass(key);
      ASSERT_NE(c, nullptr) << key;
      EXPECT_EQ(c->family, family) << key;
    }
}

TEST(SignCatalog, CountsPerFamily) {
  std::map<SignFamily, int> n;
  for (const auto& c : signCatalog()) ++n[c.family];
  EXPECT_GE(n[SignFamily::kWarning], 16);
  EXPECT_GE(n[SignFamily::kProhibition], 20);
  EXPECT_EQ(n[SignFamily::kRegulatory], 8);
  EXPECT_GE(n[SignFamily::kInformational], 5);
}

TEST(SignCatalog, ShapesFollowTheFamilies) {
  for (const auto& c : signCatalog()) {
    switch (c.family) {
      case SignFamily::kWarning:
        EXPECT_EQ(c.shape, SignShape::kTriangle) << c.key;
        break;
      case SignFamily::kProhibition:
        EXPECT_EQ(c.shape, SignShape::kCircle) << c.key;
        break;
      case SignFamily::kInformational:
        EXPECT_EQ(c.shape, SignShape::kRectangle) << c.key;
        break;
      case SignFamily::kRegulatory:
        if (c.key == "stop")
          EXPECT_EQ(c.shape, SignShape::kOctagon);
        else if (c.key == "yield")
          EXPECT_EQ(c.shape, SignShape::kInvertedTriangle);
        else
          EXPECT_EQ(c.shape, SignShape::kCircle) << c.key;
        break;
    }
  }
}

TEST(SignCatalog, CodesAreKgmCodesOrEmpty) {
  // T- warning, TT- trafik tanzim, B- bilgi, P- parking; a number and an optional letter.
  const std::regex code("^(T|TT|B|P)-[0-9]{1,2}[a-h]?$");
  for (const auto& c : signCatalog()) {
    if (c.tr_code.empty()) continue;
    EXPECT_TRUE(std::regex_match(c.tr_code, code)) << c.key << ": " << c.tr_code;
    const std::string prefix = c.tr_code.substr(0, c.tr_code.find('-'));
    switch (c.family) {
      case SignFamily::kWarning:
        EXPECT_EQ(prefix, "T") << c.key;
        break;
      case SignFamily::kProhibition:
      case SignFamily::kRegulatory:
        EXPECT_EQ(prefix, "TT") << c.key;
        break;
      case SignFamily::kInformational:
        EXPECT_TRUE(prefix == "B" || prefix == "P") << c.key;
        break;
    }
  }
  EXPECT_EQ(mustFind("stop").tr_code, "TT-2");
  EXPECT_EQ(mustFind("yield").tr_code, "TT-1");
  EXPECT_EQ(mustFind("no_entry").tr_code, "TT-4");
  EXPECT_EQ(mustFind("bend_right").tr_code, "T-1a");
  EXPECT_EQ(mustFind("bend_left").tr_code, "T-1b");
  for (const auto& c : signCatalog())
    if (c.key.rfind("speed_limit_", 0) == 0) {
      EXPECT_EQ(c.tr_code, "TT-29") << c.key;
    }
  // Distinct classes never share a code, except the speed limits (one code, many values).
  std::map<std::string, std::string> seen;
  for (const auto& c : signCatalog()) {
    if (c.tr_code.empty() || c.tr_code == "TT-29") continue;
    EXPECT_TRUE(seen.emplace(c.tr_code, c.key).second)
        << c.tr_code << " on " << c.key << " and " << seen[c.tr_code];
  }
}

TEST(SignCatalog, FindByKeyAndByIdAgree) {
  for (const auto& c : signCatalog()) {
    const SignClass* by_key = findSignClass(c.key);
    const SignClass* by_id = findSignClass(c.id);
    ASSERT_NE(by_key, nullptr) << c.key;
    EXPECT_EQ(by_key, &c);
    EXPECT_EQ(by_id, &c);
  }
  EXPECT_EQ(mustFind("speed_limit_50").id, 104);
  EXPECT_EQ(findSignClass(201)->key, "stop");
  EXPECT_EQ(findSignClass(1)->key, "bend_left");
}

TEST(SignCatalog, UnknownKeysAndIdsGiveNull) {
  EXPECT_EQ(findSignClass(std::string("no_such_sign")), nullptr);
  EXPECT_EQ(findSignClass(std::string("")), nullptr);
  EXPECT_EQ(findSignClass(std::string("Stop")), nullptr);
  for (int id : {0, -1, 99, 100, 200, 300, 400, 100000})
    EXPECT_EQ(findSignClass(id), nullptr) << id;
}

TEST(SignCatalog, ToStringNamesFamiliesAndShapes) {
  EXPECT_STREQ(toString(SignFamily::kWarning), "warning");
  EXPECT_STREQ(toString(SignFamily::kProhibition), "prohibition");
  EXPECT_STREQ(toString(SignFamily::kRegulatory), "regulatory");
  EXPECT_STREQ(toString(SignFamily::kInformational), "informational");
  EXPECT_STREQ(toString(SignShape::kCircle), "circle");
  EXPECT_STREQ(toString(SignShape::kTriangle), "triangle");
  EXPECT_STREQ(toString(SignShape::kInvertedTriangle), "inverted_triangle");
  EXPECT_STREQ(toString(SignShape::kOctagon), "octagon");
  EXPECT_STREQ(toString(SignShape::kRectangle), "rectangle");
}

}  // namespace
}  // namespace ades::sim
