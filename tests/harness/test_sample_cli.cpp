// `ades sample` as a user runs it: the files, their determinism, the split notes, bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "../sim/temp_dir.hpp"
#include "cli_runner.hpp"

namespace {

namespace fs = std::filesystem;
using ades_test::runCli;

const std::string kDist = std::string(ADES_SCENARIO_DIR) + "/distributions/";

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(SampleCli, WritesRunnableFilesAndTheSameBytesTwice) {
  ades::sim::test::TempDir dir;
  const auto a = runCli("sample " + kDist + "urban.yaml --count 3 --seed 5 --out " + dir.path() +
                        "/a --no-netconvert");
  ASSERT_EQ(a.code, 0) << a.output;
  EXPECT_NE(a.output.find(dir.path() + "/a/urban_7.yaml"), std::string::npos) << a.output;
  EXPECT_NE(a.output.find("3 of these seeds belong to split 'dev'"), std::string::npos);
  const auto b = runCli("sample " + kDist + "urban.yaml --count 1 --seed 7 --out " + dir.path() +
                        "/b -q --no-netconvert");
  ASSERT_EQ(b.code, 0) << b.output;
  EXPECT_EQ(slurp(dir.path() + "/a/urban_7.yaml"), slurp(dir.path() + "/b/urban_7.yaml"));
  EXPECT_TRUE(fs::is_regular_file(dir.path() + "/b/networks/urban_7.edg.xml"));
  EXPECT_EQ(b.output.find("[ades]"), std::string::npos) << "--quiet prints no notes";
}

TEST(SampleCli, TheTestSplitIsMarkedForReportingOnly) {
  ades::sim::test::TempDir dir;
  const auto r = runCli("sample " + kDist + "highway.yaml --count 2 --seed 1000 --out " +
                        dir.path() + " --no-netconvert");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("split 'test' (report on test, never tune on it)"), std::string::npos)
      << r.output;
}

TEST(SampleCli, BadInputExitsTwoAndWritesNothing) {
  ades::sim::test::TempDir dir;
  const std::string bad = dir.path() + "/bad.yaml";
  std::ofstream(bad) << "name: bad\nsplits:\n  dev: {seeds: [0, 3]}\nroad: {layout: sequence}\n"
                        "scenario:\n  duration_s: 5\n  ego: {}\n  camera: {hfov_deg: {uniform: "
                        "[90, 60]}}\n";
  const auto r = runCli("sample " + bad + " --split dev --out " + dir.path() + "/out");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("bad.yaml:8:32: scenario.camera.hfov_deg.uniform: expected [a, b], "
                          "a <= b, got a = 90 > b = 60"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir.path() + "/out"));
  const auto split =
      runCli("sample " + kDist + "rural.yaml --split train --out " + dir.path() + "/out2");
  EXPECT_EQ(split.code, 2) << split.output;
  EXPECT_NE(split.output.find("no split 'train'; this distribution has: dev, test"),
            std::string::npos)
      << split.output;
  EXPECT_EQ(runCli("sample " + kDist + "rural.yaml --out " + dir.path() + "/o3").code, 2);
  EXPECT_FALSE(fs::exists(dir.path() + "/out2"));
}

}  // namespace
