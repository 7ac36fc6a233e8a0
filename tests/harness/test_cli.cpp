// The ades command line as a user meets it: exit codes, error text, outputs.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "cli_runner.hpp"

namespace fs = std::filesystem;

namespace {

using ades_test::Result;
using ades_test::runCli;

fs::path freshDir(const std::string& name) {
  const fs::path d = fs::path(ADES_BINARY_DIR) / "test_cli" / name;
  fs::remove_all(d);
  return d;
}

TEST(Cli, HelpExplainsTheCommands) {
  const Result r = runCli("run --help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.output.find("--video"), std::string::npos);
  EXPECT_NE(r.output.find("metrics.json"), std::string::npos);
}

TEST(Cli, MalformedScenarioExits2WithFileLineAndWritesNothing) {
  const fs::path out = freshDir("bad");
  const std::string bad = std::string(ADES_TEST_DATA_DIR) + "/bad_speed.yaml";
  const Result r = runCli("run " + bad + " --out " + out.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find(bad + ":10:21: ego.depart_speed_mps: expected a number"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST(Cli, UnknownMetricInExpectExits2) {
  const fs::path out = freshDir("bad_metric");
  const std::string bad = std::string(ADES_TEST_DATA_DIR) + "/bad_metric.yaml";
  const Result r = runCli("run " + bad + " --out " + out.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find(bad + ":11:3: expect.lanes.mht.recal: unknown metric"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST(Cli, MissingScenarioFileIsAUsageError) {
  const Result r = runCli("run /nonexistent/scenario.yaml");
  EXPECT_EQ(r.code, 2);
}

TEST(Cli, ShortRunWritesCompleteOutputs) {
  const fs::path out = freshDir("short");
  const Result r = runCli(std::string("run ") + ADES_SCENARIO_DIR +
                          "/straight_day.yaml --frames 40 --video -q --out " + out.string());
  // 40 frames may or may not meet the full run's thresholds; either way the outputs are whole.
  EXPECT_TRUE(r.code == 0 || r.code == 3) << r.output;
  EXPECT_NE(r.output.find("mht"), std::string::npos);
  ASSERT_TRUE(fs::exists(out / "metrics.json"));
  std::ifstream f(out / "metrics.json");
  const auto m = nlohmann::json::parse(f);
  EXPECT_EQ(m["scenario"], "straight_day");
  EXPECT_EQ(m["frames"], 40);
  for (const char* k : {"tp", "fn", "fp", "recall", "precision", "f1"}) {
    EXPECT_TRUE(m["lanes"]["mht"].contains(k)) << k;
    EXPECT_TRUE(m["lanes"]["classical"].contains(k)) << k;
  }
  for (const char* k : {"sim", "render", "ground_truth", "lanes_mht", "lanes_classical", "total"})
    EXPECT_TRUE(m["timing_ms"][k].contains("median")) << k;
  std::ifstream csv(out / "frames.csv");
  std::string line;
  int lines = 0;
  while (std::getline(csv, line)) ++lines;
  EXPECT_EQ(lines, 41);  // header + one row per frame
  EXPECT_GT(fs::file_size(out / "video.mp4"), 1000u);
  std::ifstream gt(out / "ground_truth.jsonl");
  int gt_lines = 0;
  bool saw_sign = false;
  while (std::getline(gt, line)) {
    const auto j = nlohmann::json::parse(line);
    EXPECT_EQ(j["frame"], gt_lines);
    EXPECT_EQ(j["lanes"].size(), 3u);  // straight_day: two edge lines and the centre line
    for (const auto& sgn : j["signs"]) {
      saw_sign = true;
      EXPECT_EQ(sgn["bbox"].size(), 4u);
      EXPECT_TRUE(sgn["counted"].is_boolean());
    }
    ++gt_lines;
  }
  EXPECT_EQ(gt_lines, 40);
  EXPECT_TRUE(saw_sign);
  // TuSimple label and submission lines: one per frame, the label with straight_day's three
  // boundaries, every lane as long as h_samples (29 rows at 288 px).
  for (const char* key : {"gt", "mht", "mht_hmm", "mht_robust_hmm", "houghp", "udacity"}) {
    std::ifstream ts(out / (std::string("tusimple_") + key + ".jsonl"));
    int n = 0;
    while (std::getline(ts, line)) {
      const auto j = nlohmann::json::parse(line);
      EXPECT_EQ(j["h_samples"].size(), 29u) << key;
      for (const auto& lane : j["lanes"]) EXPECT_EQ(lane.size(), 29u) << key;
      if (std::string(key) == "gt") {
        EXPECT_EQ(j["lanes"].size(), 3u);
        EXPECT_FALSE(j.contains("run_time"));
      } else {
        EXPECT_TRUE(j["run_time"].is_number()) << key;
      }
      ++n;
    }
    EXPECT_EQ(n, 40) << key;
  }
  EXPECT_EQ(m["lanes"]["tracked_method"], "mht_robust_hmm");
  for (const char* k : {"accuracy", "fp", "fn"}) EXPECT_TRUE(m["lanes"]["tusimple"][k].is_number());
  for (const char* k : {"precision", "recall", "f1"})
    EXPECT_TRUE(m["lanes"]["culane"][k].is_number());
  for (const char* d : {"10m", "20m"}) {
    // Straight, clear road: the ego boundaries are found and placed within centimetres.
    EXPECT_GT(m["lanes"]["lateral_error_m"][d]["n"].get<int>(), 40) << d;
    EXPECT_LT(m["lanes"]["lateral_error_m"][d]["median"].get<double>(), 0.10) << d;
    EXPECT_LE(m["lanes"]["lateral_error_m"][d]["median"].get<double>(),
              m["lanes"]["lateral_error_m"][d]["p95"].get<double>())
        << d;
  }
  EXPECT_TRUE(m["timing_ms"]["sign_detection"].contains("median"));
  for (const char* det : {"signs", "signs_peer"}) {
    for (const char* shape : {"circle", "triangle"})
      for (const char* k :
           {"gt", "tp", "fn", "fp", "tpr", "miss_rate", "fp_per_frame", "precision"})
        EXPECT_TRUE(m[det][shape].contains(k)) << det << "." << shape << "." << k;
    EXPECT_TRUE(m[det]["tracks"]["circle"].contains("detected")) << det;
    // Every counted target is a hit or a miss.
    for (const char* shape : {"circle", "triangle"})
      EXPECT_EQ(m[det][shape]["tp"].get<long>() + m[det][shape]["fn"].get<long>(),
                m[det][shape]["gt"].get<long>());
  }
  std::ifstream det(out / "detections.jsonl");
  int det_lines = 0;
  while (std::getline(det, line)) {
    const auto j = nlohmann::json::parse(line);
    EXPECT_EQ(j["frame"], det_lines);
    EXPECT_TRUE(j["ga"].is_array());
    for (const auto& d : j["ga"]) {
      EXPECT_EQ(d["bbox"].size(), 4u);
      EXPECT_TRUE(d["outcome"] == "tp" || d["outcome"] == "fp" || d["outcome"] == "dont_care");
    }
    ++det_lines;
  }
  EXPECT_EQ(det_lines, 40);
  for (const auto& e : fs::directory_iterator(out))
    EXPECT_EQ(e.path().string().find("partial"), std::string::npos) << e.path();
}

TEST(Cli, Chapter4TablesHaveTheThesisLayout) {
  const fs::path out = freshDir("tables");
  // Frames 0-129 of straight_day hold a circle and a triangle target close enough to count.
  const Result r = runCli(std::string("bench tables --chapter 4 -q --frames 130 --scenarios ") +
                          ADES_SCENARIO_DIR + "/straight_day.yaml --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* row : {"Fitness threshold", "Population size", "Epoch number",
                          "Milliseconds per frame", "True positives", "Misses"})
    EXPECT_NE(r.output.find(row), std::string::npos) << row;
  for (const char* f : {"table_4_1.md", "table_4_1.csv", "table_4_2.md", "table_4_2.csv"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  std::ifstream f(out / "tables_4.json");
  const auto j = nlohmann::json::parse(f);
  ASSERT_EQ(j["variants"].size(), 8u);  // seven GA columns and the peer
  const auto& v = j["variants"];
  for (const auto& x : v) {
    EXPECT_EQ(x["frames"], 130);
    for (const char* shape : {"circle", "triangle"}) {
      EXPECT_GT(x[shape]["gt"].get<long>(), 0) << shape;
      EXPECT_EQ(x[shape]["tp"].get<long>() + x[shape]["fn"].get<long>(),
                x[shape]["gt"].get<long>());
    }
  }
  // Table 4.1 column 4 raises the circle threshold (30 -> 35): no more circles found;
  // Table 4.2 column 4 lowers the triangle threshold (16 -> 12): no fewer triangles.
  EXPECT_LE(v[3]["circle"]["tp"].get<long>(), v[0]["circle"]["tp"].get<long>());
  EXPECT_GE(v[6]["triangle"]["tp"].get<long>(), v[0]["triangle"]["tp"].get<long>());
}

TEST(Cli, TablesRefuseAnotherChapter) {
  const Result r = runCli("bench tables --chapter 3");
  EXPECT_EQ(r.code, 2) << r.output;
}

TEST(Cli, LaneBenchScoresEveryMethodOnTheSameFrames) {
  const fs::path out = freshDir("lanes");
  const std::string sd = std::string(ADES_SCENARIO_DIR) + "/straight_day.yaml";
  const Result r =
      runCli("bench lanes -q --frames 20 --scenarios " + sd + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  std::ifstream f(out / "lane_bench.json");
  const nlohmann::json j = nlohmann::json::parse(f);
  // mht, mht_hmm, mht_hmm_adaptive, mht_adaptive, mht_robust, mht_robust_hmm, classical,
  // houghp, udacity
  ASSERT_EQ(j.size(), 9u);
  for (const auto& row : j) {
    EXPECT_TRUE(row["lateral_error_m"]["20m"].contains("median")) << row.dump();
    EXPECT_EQ(row["scenario"], "straight_day");
    EXPECT_EQ(row["frames"], 20);
    // Every method sees the same frames; on the day baseline each finds some lanes.
    EXPECT_GT(row["tusimple"]["accuracy"].get<double>(), 0.3) << row.dump();
  }
  EXPECT_TRUE(fs::exists(out / "lane_bench.md"));
  EXPECT_TRUE(fs::exists(out / "lane_bench.csv"));
}

TEST(Cli, LightingSweepWritesCsvJsonAndChart) {
  const fs::path out = freshDir("lighting");
  const Result r = runCli(std::string("bench lighting -q --frames 10 --presets day night --out ") +
                          out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_GT(fs::file_size(out / "lighting_sweep.png"), 1000u);
  std::ifstream f(out / "lighting_sweep.json");
  const auto j = nlohmann::json::parse(f);
  ASSERT_EQ(j["presets"].size(), 2u);
  // Eq. 4.3: the dynamic coefficient follows the light, the fixed one does not.
  const auto& day = j["presets"][0]["detectors"];
  const auto& night = j["presets"][1]["detectors"];
  EXPECT_GT(day[0]["alpha"].get<double>(), night[0]["alpha"].get<double>());
  EXPECT_DOUBLE_EQ(day[1]["alpha"].get<double>(), night[1]["alpha"].get<double>());
}

TEST(Cli, LightingSweepRejectsAnUnknownPreset) {
  const Result r = runCli("bench lighting -q --presets noon");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("noon"), std::string::npos) << r.output;
}

}  // namespace
