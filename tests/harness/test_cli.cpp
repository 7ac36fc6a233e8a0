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
  const Result r =
      runCli(std::string("run ") + ADES_SCENARIO_DIR +
             "/straight_day.yaml --frames 40 --video -q --methods all --out " + out.string());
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
  // boundaries, every lane as long as h_samples (TuSimple's own 56 rows, scaled to 288 px).
  for (const char* key : {"gt", "mht", "mht_hmm", "mht_robust_hmm", "houghp", "udacity"}) {
    std::ifstream ts(out / (std::string("tusimple_") + key + ".jsonl"));
    int n = 0;
    while (std::getline(ts, line)) {
      const auto j = nlohmann::json::parse(line);
      EXPECT_EQ(j["h_samples"].size(), 56u) << key;
      EXPECT_EQ(j["h_samples"].front(), 64) << key;
      for (const auto& lane : j["lanes"]) EXPECT_EQ(lane.size(), 56u) << key;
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
  const Result r = runCli(std::string("bench chapter4 -q --frames 130 --scenarios ") +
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

TEST(Cli, BenchNamesItsStudiesAsSubcommands) {
  const Result r = runCli("bench tables --chapter 4");  // the old form is gone
  EXPECT_EQ(r.code, 2) << r.output;
  const Result help = runCli("bench --help");
  EXPECT_EQ(help.code, 0);
  for (const char* sub : {"chapter4", "chapter5", "lanes", "lighting"})
    EXPECT_NE(help.output.find(sub), std::string::npos) << sub;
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

TEST(Cli, LightingSweepRunsTheChosenDetectorsOnly) {
  const fs::path out = freshDir("lighting_ga");
  const Result r = runCli(
      std::string("bench lighting -q --frames 5 --presets day --methods ga --out ") + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  std::ifstream f(out / "lighting_sweep.json");
  const auto j = nlohmann::json::parse(f);
  for (const auto& d : j["presets"][0]["detectors"])
    EXPECT_EQ(d["name"].get<std::string>().rfind("ga", 0), 0u) << d.dump();
}

TEST(Cli, SignsListAndSheetAreSubcommands) {
  const Result list = runCli("signs list");
  ASSERT_EQ(list.code, 0) << list.output;
  EXPECT_NE(list.output.find("speed_limit_50"), std::string::npos);
  EXPECT_NE(list.output.find("\tcircle\t"), std::string::npos);
  const fs::path out = freshDir("sheet");
  const Result sheet = runCli("signs sheet " + (out / "signs.png").string() + " --cell 64");
  ASSERT_EQ(sheet.code, 0) << sheet.output;
  EXPECT_GT(fs::file_size(out / "signs.png"), 1000u);
  EXPECT_EQ(runCli("signs --list").code, 2);  // the old flag form is gone
}

// The README's and docs/cli.md's method tables are the registry's, word for word.
TEST(Cli, MethodTablesInTheDocsAreTheRegistry) {
  const Result md = runCli("methods --markdown");
  ASSERT_EQ(md.code, 0);
  for (const char* doc : {"README.md", "docs/cli.md"}) {
    std::ifstream f(fs::path(ADES_SCENARIO_DIR).parent_path() / doc);
    const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    const std::string begin = "<!-- methods:begin -->\n", end = "<!-- methods:end -->";
    const size_t b = text.find(begin), e = text.find(end);
    ASSERT_NE(b, std::string::npos) << doc;
    ASSERT_NE(e, std::string::npos) << doc;
    EXPECT_EQ(text.substr(b + begin.size(), e - b - begin.size()), md.output)
        << doc << ": regenerate with `ades methods --markdown`";
  }
  const Result text = runCli("methods");
  EXPECT_NE(text.output.find("mht_robust_hmm\tlanes\tyes"), std::string::npos) << text.output;
  EXPECT_NE(text.output.find("peer\tsigns\tno"), std::string::npos) << text.output;
}

TEST(Cli, RunRejectsAnUnknownMethod) {
  const fs::path out = freshDir("bad_method");
  const Result r = runCli(std::string("run ") + ADES_SCENARIO_DIR +
                          "/straight_day.yaml --methods mht,hough3d --out " + out.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("hough3d"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

// An expectation on a method that will not run is an error before the run, at its key.
TEST(Cli, ExpectOnAMethodThatDoesNotRunExits2) {
  const fs::path out = freshDir("expect_not_run");
  const std::string sc = std::string(ADES_SCENARIO_DIR) + "/straight_day.yaml";
  const Result r = runCli("run " + sc + " --methods mht,ga --out " + out.string());
  EXPECT_EQ(r.code, 2) << r.output;
  // straight_day expects lanes.tusimple.accuracy, a metric of the shipped tracked method.
  EXPECT_NE(r.output.find(sc + ":"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("expect.lanes.tusimple.accuracy: metric of method 'mht_robust_hmm', "
                          "which does not run"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(out));
}

// A scenario names its methods; the run writes their metrics and no others.
TEST(Cli, ScenarioMethodsChooseWhatRuns) {
  const fs::path out = freshDir("scenario_methods");
  const Result r = runCli(std::string("run ") + ADES_TEST_DATA_DIR +
                          "/methods_peer.yaml -q --frames 10 --no-classify --out " + out.string());
  ASSERT_TRUE(r.code == 0 || r.code == 3) << r.output;
  std::ifstream f(out / "metrics.json");
  const auto m = nlohmann::json::parse(f);
  EXPECT_EQ(m["methods"], nlohmann::json({"houghp", "peer"}));
  EXPECT_TRUE(m.contains("signs_peer"));
  EXPECT_FALSE(m.contains("signs"));
  EXPECT_TRUE(m["lanes"]["methods"].contains("houghp"));
  EXPECT_FALSE(m["lanes"].contains("mht"));
  EXPECT_TRUE(m["timing_ms"].contains("lanes_houghp"));
  EXPECT_TRUE(fs::exists(out / "tusimple_houghp.jsonl"));
  EXPECT_FALSE(fs::exists(out / "tusimple_mht.jsonl"));
}

TEST(Cli, ScenarioWithAnUnknownMethodExits2AtItsLine) {
  const std::string bad = std::string(ADES_TEST_DATA_DIR) + "/bad_method.yaml";
  const Result r = runCli("run " + bad + " -q --frames 1");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find(bad + ":10:16: methods: unknown method 'hough3d'"), std::string::npos)
      << r.output;
}

// An error building the world (on the render-ahead thread, or inline) reaches the user as the
// same message and exit code, and nothing is written.
TEST(Cli, WorldBuildErrorsReachTheUserFromEitherThread) {
  const std::string bad = std::string(ADES_TEST_DATA_DIR) + "/bad_route.yaml";
  for (const char* mode : {"", " --no-render-ahead"}) {
    const fs::path out = freshDir("bad_route");
    const Result r = runCli("run " + bad + " -q --out " + out.string() + mode);
    EXPECT_EQ(r.code, 1) << mode << ": " << r.output;
    EXPECT_NE(r.output.find("unknown edge 'NOPE'"), std::string::npos) << mode << ": " << r.output;
    EXPECT_FALSE(fs::exists(out)) << mode;
  }
}

}  // namespace
