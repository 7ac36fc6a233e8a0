// buildNetwork: net files as they are, plain XML through netconvert, netgenerate.
#include "ades/sim/network_builder.hpp"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "ades/sim/sumo_session.hpp"

#include "temp_dir.hpp"

namespace ades::sim {
namespace {

const std::string kNetworks = std::string(ADES_TEST_DATA_DIR) + "/networks/";

using test::TempDir;

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

NetworkSpec plain(const std::string& nodes, const std::string& edges) {
  NetworkSpec s;
  s.kind = NetworkSpec::Kind::kPlainXml;
  s.node_file = kNetworks + nodes + ".nod.xml";
  s.edge_file = kNetworks + edges + ".edg.xml";
  return s;
}

NetworkSpec grid() {
  NetworkSpec s;
  s.kind = NetworkSpec::Kind::kNetgenerate;
  s.netgenerate_type = "grid";
  s.netgenerate_options = {{"grid.number", "3"}, {"grid.length", "100"}};
  return s;
}

/// Expects buildNetwork to throw NetworkBuildError and returns its message.
std::string buildError(const NetworkSpec& spec, const std::string& dir) {
  try {
    buildNetwork(spec, dir, 1);
  } catch (const NetworkBuildError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no NetworkBuildError";
  return "";
}

void expectContains(const std::string& text, const std::string& part) {
  EXPECT_NE(text.find(part), std::string::npos) << "'" << part << "' not in:\n" << text;
}

TEST(BuildNetwork, NetFileIsReturnedAsItIs) {
  TempDir dir;
  NetworkSpec s;
  s.kind = NetworkSpec::Kind::kNetFile;
  s.net_file = kNetworks + "corrupt.net.xml";  // exists; loading it is SUMO's business
  EXPECT_EQ(buildNetwork(s, dir.path(), 1), s.net_file);
  s.net_file = dir.path() + "/missing.net.xml";
  expectContains(buildError(s, dir.path()), "missing.net.xml");
  s.net_file = dir.path();  // a directory is not a net file
  EXPECT_THROW(buildNetwork(s, dir.path(), 1), NetworkBuildError);
}

TEST(BuildNetwork, PlainXmlThroughNetconvertKeepsTheNodeCoordinates) {
  TempDir dir;
  const std::string out = buildNetwork(plain("lshape", "lshape"), dir.path(), 7);
  EXPECT_EQ(out, dir.path() + "/network.net.xml");
  ASSERT_TRUE(std::filesystem::is_regular_file(out));
  EXPECT_TRUE(std::filesystem::is_regular_file(dir.path() + "/netconvert.log"));
  const std::string xml = readFile(out);
  // --offset.disable-normalization: A stays at (100, 50) instead of moving to the origin.
  expectContains(xml, "netOffset=\"0.00,0.00\"");
  expectContains(xml, "<junction id=\"A\" type=\"dead_end\" x=\"100.00\" y=\"50.00\"");
  expectContains(xml, "<seed value=\"7\"/>");               // the seed was passed
  expectContains(xml, "<no-turnarounds value=\"true\"/>");  // and so was this
  expectContains(xml, "<edge id=\"AB\" from=\"A\" to=\"B\"");
}

// netconvert takes a signed int seed: a scenario seed above 2^31 - 1 is passed modulo 2^31.
TEST(BuildNetwork, SeedsAboveTheSignedRangeAreFolded) {
  TempDir dir;
  const std::string out = buildNetwork(plain("lshape", "lshape"), dir.path(), 4294967295u);
  expectContains(readFile(out), "<seed value=\"2147483647\"/>");
  EXPECT_EQ(toolSeed(2147483648u + 7u), 7u);
}

TEST(BuildNetwork, BrokenEdgeFileGivesNetconvertsMessage) {
  TempDir dir;
  const std::string msg = buildError(plain("straight", "broken"), dir.path());
  expectContains(msg, "netconvert");
  expectContains(msg, "Error: Edge's 'E0' to-node 'JX' is not known.");
  EXPECT_FALSE(std::filesystem::exists(dir.path() + "/network.net.xml"));
  // The whole output stays in the log.
  expectContains(readFile(dir.path() + "/netconvert.log"), "to-node 'JX' is not known");
}

TEST(BuildNetwork, FailedRebuildDoesNotPassOffTheOldOutput) {
  TempDir dir;
  buildNetwork(plain("straight", "straight"), dir.path(), 1);
  ASSERT_TRUE(std::filesystem::exists(dir.path() + "/network.net.xml"));
  EXPECT_THROW(buildNetwork(plain("straight", "broken"), dir.path(), 1), NetworkBuildError);
  EXPECT_FALSE(std::filesystem::exists(dir.path() + "/network.net.xml"));
}

TEST(BuildNetwork, MissingInputsAndWorkDir) {
  TempDir dir;
  expectContains(buildError(plain("nope", "straight"), dir.path()), "node file");
  expectContains(buildError(plain("straight", "nope"), dir.path()), "edge file");
  expectContains(buildError(plain("straight", "straight"), dir.path() + "/no/such/dir"),
                 "work directory");
  expectContains(buildError(grid(), dir.path() + "/no/such/dir"), "work directory");
}

TEST(BuildNetwork, NetgenerateGridLoadsInSumo) {
  TempDir dir;
  const std::string out = buildNetwork(grid(), dir.path(), 3);
  ASSERT_TRUE(std::filesystem::is_regular_file(out));
  EXPECT_TRUE(std::filesystem::is_regular_file(dir.path() + "/netgenerate.log"));
  expectContains(readFile(out), "<seed value=\"3\"/>");
  SumoOptions o;
  o.net_file = out;
  SumoSession sumo(o);
  const RoadNetwork road = sumo.network();
  // 3 x 3 junctions: 12 streets, each two edges with one lane.
  EXPECT_EQ(road.edges.size(), 24u);
  EXPECT_EQ(road.lanes.size(), 24u);
  EXPECT_EQ(road.junctions.size(), 9u);
  for (const auto& e : road.edges) {
    EXPECT_FALSE(e.from_junction.empty()) << e.id;
    EXPECT_NE(e.from_junction, e.to_junction) << e.id;
    EXPECT_FALSE(e.opposite_edge.empty()) << e.id;  // every street is two-way
  }
  // Per street one centre line and two solid borders.
  int centre = 0, solid = 0;
  for (const auto& b : road.boundaries) {
    centre += b.type == MarkingType::kCentre;
    solid += b.type == MarkingType::kSolid;
  }
  EXPECT_EQ(centre, 12);
  EXPECT_EQ(solid, 24);
}

// The library's hand-written OpenDRIVE road: one road of 500 m (300 m straight, 200 m of arc),
// one 3.5 m driving lane each way, becomes two opposite edges named after the road.
TEST(BuildNetwork, OpenDriveRoadThroughNetconvert) {
  TempDir dir;
  NetworkSpec spec;
  spec.kind = NetworkSpec::Kind::kOpenDrive;
  spec.opendrive_file = std::string(ADES_SCENARIO_DIR) + "/networks/straight_curve.xodr";
  const std::string out = buildNetwork(spec, dir.path(), 2);
  ASSERT_TRUE(std::filesystem::is_regular_file(out));
  SumoOptions o;
  o.net_file = out;
  SumoSession sumo(o);
  const RoadNetwork road = sumo.network();
  ASSERT_EQ(road.edges.size(), 2u);
  ASSERT_EQ(road.lanes.size(), 2u);
  for (const auto& l : road.lanes) {
    EXPECT_NEAR(l.width_m, 3.5, 1e-6) << l.id;
    double length = 0.0;
    for (size_t i = 1; i < l.shape.size(); ++i) length += (l.shape[i] - l.shape[i - 1]).norm();
    EXPECT_NEAR(length, 500.0, 5.0) << l.id;  // the lane runs 1.75 m off the reference line
  }
  const auto forward =
      std::find_if(road.edges.begin(), road.edges.end(), [](const auto& e) { return e.id == "1"; });
  ASSERT_NE(forward, road.edges.end());
  EXPECT_EQ(forward->opposite_edge, "-1");
  // The arc turns the road left by 200 m / 400 m = 0.5 rad: the forward lane ends heading so.
  const auto& shape = road.lanes[0].edge_id == "-1" ? road.lanes[0].shape : road.lanes[1].shape;
  EXPECT_LT(shape.front().x(), 1.0);  // it starts where the reference line starts
  size_t k = shape.size() - 1;        // a point 5 m or more before the end (vertices may repeat)
  while (k > 0 && (shape.back() - shape[k]).norm() < 5.0) --k;
  const auto d = shape.back() - shape[k];
  EXPECT_NEAR(std::atan2(d.y(), d.x()), 0.5, 0.02);
}

TEST(BuildNetwork, OpenDriveMissingFile) {
  TempDir dir;
  NetworkSpec spec;
  spec.kind = NetworkSpec::Kind::kOpenDrive;
  spec.opendrive_file = kNetworks + "nope.xodr";
  expectContains(buildError(spec, dir.path()), "nope.xodr");
}

TEST(BuildNetwork, NetgenerateErrorsCarryItsMessage) {
  TempDir dir;
  NetworkSpec s = grid();
  s.netgenerate_options.emplace_back("grid.bogus", "3");
  const std::string msg = buildError(s, dir.path());
  expectContains(msg, "netgenerate");
  expectContains(msg, "No option with the name 'grid.bogus' exists.");
  s = grid();
  s.netgenerate_type = "hexagon";
  expectContains(buildError(s, dir.path()), "hexagon");
}

TEST(BuildNetwork, ToolNotOnPath) {
  TempDir dir;
  const char* old_path = std::getenv("PATH");
  const std::string saved = old_path != nullptr ? old_path : "";
  ::setenv("PATH", dir.path().c_str(), 1);  // an empty folder
  const std::string msg = buildError(plain("straight", "straight"), dir.path());
  ::setenv("PATH", saved.c_str(), 1);
  expectContains(msg, "netconvert");
  expectContains(msg, "could not be started");
}

}  // namespace
}  // namespace ades::sim
