// `ades bench lanes|signs|classify` over a folder or a split of scenarios, as a user runs them:
// per-scenario and pooled counts in bench.json, the CSV, bad input and failed runs.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "cli_runner.hpp"

namespace fs = std::filesystem;

namespace {

using ades_test::Result;
using ades_test::runCli;

fs::path freshDir(const std::string& name) {
  const fs::path d = fs::path(ADES_BINARY_DIR) / "test_split_bench" / name;
  fs::remove_all(d);
  return d;
}

// A folder of library scenarios (their networks/ linked beside them) plus any test-data files.
fs::path scenarioFolder(const std::string& name, const std::vector<std::string>& library,
                        const std::vector<std::string>& test_data = {}) {
  const fs::path d = freshDir(name);
  fs::create_directories(d);
  fs::create_directory_symlink(fs::path(ADES_SCENARIO_DIR) / "networks", d / "networks");
  for (const auto& f : library) fs::copy_file(fs::path(ADES_SCENARIO_DIR) / f, d / f);
  for (const auto& f : test_data) fs::copy_file(fs::path(ADES_TEST_DATA_DIR) / f, d / f);
  return d;
}

nlohmann::json readJson(const fs::path& p) {
  std::ifstream f(p);
  return nlohmann::json::parse(f);
}

// Every pooled k and n is the sum of the scenarios' k and n of the same method and metric.
void expectPooledIsTheSum(const nlohmann::json& j) {
  ASSERT_FALSE(j["pooled"]["rates"].empty());
  long frames = 0;
  for (const auto& s : j["scenarios"]) frames += s["frames"].get<long>();
  EXPECT_EQ(j["pooled"]["frames"].get<long>(), frames);
  for (const auto& [method, metrics] : j["pooled"]["rates"].items())
    for (const auto& [metric, p] : metrics.items()) {
      double k = 0;
      long n = 0;
      for (const auto& s : j["scenarios"]) {
        const auto& r = s["rates"][method][metric];
        k += r["k"].get<double>();
        n += r["n"].get<long>();
      }
      EXPECT_NEAR(p["k"].get<double>(), k, 1e-9) << method << " " << metric;
      EXPECT_EQ(p["n"].get<long>(), n) << method << " " << metric;
      if (n > 0) {
        EXPECT_NEAR(p["value"].get<double>(), k / double(n), 1e-12) << metric;
      }
      if (p["kind"] == "proportion" && n > 0) {
        EXPECT_LE(p["ci_low"].get<double>(), p["value"].get<double>()) << metric;
        EXPECT_GE(p["ci_high"].get<double>(), p["value"].get<double>()) << metric;
      } else {
        EXPECT_TRUE(p["ci_low"].is_null()) << metric;  // no binomial interval
      }
    }
}

TEST(SplitBench, SignsFolderPoolsTheScenariosCounts) {
  const fs::path dir = scenarioFolder("signs_in", {"straight_day.yaml", "curve_day.yaml"});
  const fs::path out = freshDir("signs_out");
  const Result r = runCli("bench signs -q --frames 10 --methods ga,peer --scenarios " +
                          dir.string() + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const nlohmann::json j = readJson(out / "bench.json");
  EXPECT_EQ(j["bench"], "signs");
  ASSERT_EQ(j["scenarios"].size(), 2u);
  EXPECT_EQ(j["scenarios"][0]["name"], "curve_day");  // files in name order
  EXPECT_EQ(j["scenarios"][1]["name"], "straight_day");
  for (const auto& s : j["scenarios"]) {
    EXPECT_EQ(s["frames"], 10);
    EXPECT_TRUE(fs::exists(out / "runs" / s["name"].get<std::string>() / "metrics.json"));
    for (const char* det : {"ga", "peer"})
      for (const char* m : {"overall.tpr", "circle.tpr", "triangle.tpr", "overall.fp_per_frame"})
        EXPECT_TRUE(s["rates"][det].contains(m)) << det << " " << m;
    EXPECT_EQ(s["rates"]["ga"]["overall.fp_per_frame"]["n"], 10);
  }
  // The per-scenario counts are those of the run's own metrics.json.
  const nlohmann::json m = readJson(out / "runs" / "straight_day" / "metrics.json");
  const auto& sd = j["scenarios"][1]["rates"]["ga"];
  EXPECT_EQ(sd["circle.tpr"]["k"], m["signs"]["circle"]["tp"]);
  EXPECT_EQ(sd["circle.tpr"]["n"], m["signs"]["circle"]["gt"]);
  EXPECT_EQ(sd["overall.fp_per_frame"]["k"].get<long>(),
            m["signs"]["circle"]["fp"].get<long>() + m["signs"]["triangle"]["fp"].get<long>());
  expectPooledIsTheSum(j);
  EXPECT_NE(r.output.find("| ga | overall.tpr |"), std::string::npos) << r.output;
  // The CSV: one row per scenario x method x metric, plus the pooled rows.
  std::ifstream csv(out / "bench.csv");
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line.rfind("scope,scenario,method,metric,kind,k,n,value,ci_low,ci_high", 0), 0u);
  int scenario_rows = 0, pooled_rows = 0;
  while (std::getline(csv, line)) (line.rfind("pooled,", 0) == 0 ? pooled_rows : scenario_rows)++;
  EXPECT_EQ(scenario_rows, 2 * 2 * 6);
  EXPECT_EQ(pooled_rows, 2 * 6);
  for (const auto& e : fs::directory_iterator(out))
    EXPECT_EQ(e.path().string().find("partial"), std::string::npos) << e.path();
}

TEST(SplitBench, LanesFolderFormScoresTheDefaultLaneMethods) {
  const fs::path dir = scenarioFolder("lanes_in", {"straight_day.yaml", "night.yaml"});
  const fs::path out = freshDir("lanes_out");
  const Result r =
      runCli("bench lanes -q --frames 10 --scenarios " + dir.string() + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_FALSE(fs::exists(out / "lane_bench.json"));  // the split form's outputs only
  const nlohmann::json j = readJson(out / "bench.json");
  EXPECT_EQ(j["methods"], nlohmann::json({"mht_robust_hmm", "mht", "classical"}));
  for (const auto& s : j["scenarios"])
    for (const char* m :
         {"thesis.recall", "thesis.precision", "thesis.f1", "tusimple.accuracy", "tusimple.fp",
          "tusimple.fn", "culane.precision", "culane.recall", "culane.f1"})
      EXPECT_TRUE(s["rates"]["mht"].contains(m)) << m;
  // The thesis' counts agree with metrics.json.
  const nlohmann::json m = readJson(out / "runs" / "straight_day" / "metrics.json");
  const auto& t = m["lanes"]["methods"]["mht"]["thesis"];
  const auto& rec = j["scenarios"][1]["rates"]["mht"]["thesis.recall"];
  EXPECT_EQ(rec["k"], t["tp"]);
  EXPECT_EQ(rec["n"].get<long>(), t["tp"].get<long>() + t["fn"].get<long>());
  EXPECT_NEAR(j["scenarios"][1]["rates"]["mht"]["tusimple.accuracy"]["value"].get<double>(),
              m["lanes"]["methods"]["mht"]["tusimple"]["accuracy"].get<double>(), 1e-9);
  EXPECT_NEAR(j["scenarios"][1]["rates"]["mht"]["culane.f1"]["value"].get<double>(),
              m["lanes"]["methods"]["mht"]["culane"]["f1"].get<double>(), 1e-9);
  expectPooledIsTheSum(j);
}

TEST(SplitBench, ClassifyScoresTheDefaultModelOnDetectedSigns) {
  const fs::path dir = scenarioFolder("classify_in", {"straight_day.yaml", "curve_day.yaml"});
  const fs::path out = freshDir("classify_out");
  const Result r = runCli("bench classify -q --frames 60 --scenarios " + dir.string() + " --out " +
                          out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const nlohmann::json j = readJson(out / "bench.json");
  const nlohmann::json m = readJson(out / "runs" / "straight_day" / "metrics.json");
  const auto& c = m["classification"]["overall"];
  const auto& e = j["scenarios"][1]["rates"]["default"]["overall.error"];
  EXPECT_EQ(e["n"], c["n"]);
  EXPECT_EQ(e["k"].get<long>(), c["n"].get<long>() - c["correct"].get<long>());
  expectPooledIsTheSum(j);
}

TEST(SplitBench, BadInputExits2AndWritesNothing) {
  const fs::path out = freshDir("bad_out");
  const fs::path empty = freshDir("empty");
  fs::create_directories(empty);
  Result r = runCli("bench signs -q --scenarios " + empty.string() + " --out " + out.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("no *.yaml"), std::string::npos) << r.output;

  const fs::path bad = scenarioFolder("bad_in", {"straight_day.yaml"}, {"bad_speed.yaml"});
  r = runCli("bench lanes -q --frames 5 --scenarios " + bad.string() + " --out " + out.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("bad_speed.yaml:10:21: ego.depart_speed_mps"), std::string::npos)
      << r.output;

  r = runCli("bench signs -q --out " + out.string());  // neither --split nor --scenarios
  EXPECT_EQ(r.code, 2) << r.output;
  r = runCli("bench signs -q --scenarios /nonexistent/folder --out " + out.string());
  EXPECT_EQ(r.code, 2) << r.output;
  r = runCli("bench classify -q --methods peer --scenarios " + bad.string() + " --out " +
             out.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("ga"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST(SplitBench, BadDistributionOrSplitExits2) {
  const fs::path out = freshDir("bad_split_out");
  const std::string dist = std::string(ADES_TEST_DATA_DIR) + "/split_bench_tiny.yaml";
  Result r = runCli("bench signs -q --split nosuch " + dist + " --out " + out.string());
  EXPECT_EQ(r.code, 2) << r.output;
  // file:line:column of the first split, in the `splits` block
  EXPECT_NE(r.output.find(dist + ":6:3: splits: no split 'nosuch'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("tiny"), std::string::npos) << r.output;  // the splits there are
  const std::string broken = std::string(ADES_TEST_DATA_DIR) + "/bad_distribution.yaml";
  r = runCli("bench lanes -q --split dev " + broken + " --out " + out.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find(broken + ":"), std::string::npos) << r.output;
  r = runCli("bench signs -q --split dev /nonexistent/dist.yaml --out " + out.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST(SplitBench, AScenarioThatFailsToRunExits1NamingIt) {
  // bad_route loads but names an edge the network lacks: found when its world is built.
  const fs::path dir = scenarioFolder("fail_in", {"straight_day.yaml"}, {"bad_route.yaml"});
  const fs::path out = freshDir("fail_out");
  fs::create_directories(out);
  std::ofstream(out / "bench.json") << "{}\n";  // a stale result of an earlier bench
  const Result r =
      runCli("bench signs -q --frames 5 --scenarios " + dir.string() + " --out " + out.string());
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("scenario 'bad_route'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("unknown edge 'NOPE'"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out / "bench.json"));
  EXPECT_FALSE(fs::exists(out / "bench.csv"));
}

TEST(SplitBench, SplitFormSamplesAndRunsTheSplit) {
  const fs::path out = freshDir("split_out");
  const std::string dist = std::string(ADES_TEST_DATA_DIR) + "/split_bench_tiny.yaml";
  const Result r =
      runCli("bench signs -q --frames 10 --split tiny " + dist + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const nlohmann::json j = readJson(out / "bench.json");
  EXPECT_EQ(j["source"]["split"], "tiny");
  ASSERT_EQ(j["scenarios"].size(), 2u);
  for (const auto& s : j["scenarios"]) {
    const std::string name = s["name"];
    EXPECT_TRUE(fs::exists(out / "scenarios" / (name + ".yaml"))) << name;
    EXPECT_TRUE(fs::exists(out / "runs" / name / "metrics.json")) << name;
  }
  expectPooledIsTheSum(j);
}

TEST(SplitBench, HelpExplainsBothForms) {
  for (const char* sub : {"lanes", "signs", "classify"}) {
    const Result r = runCli(std::string("bench ") + sub + " --help");
    EXPECT_EQ(r.code, 0) << sub;
    for (const char* word : {"--split", "--scenarios", "Clopper-Pearson", "bench.json"})
      EXPECT_NE(r.output.find(word), std::string::npos) << sub << " " << word;
  }
  const Result bench = runCli("bench --help");
  for (const char* sub : {"signs", "classify"})
    EXPECT_NE(bench.output.find(sub), std::string::npos) << sub;
}

}  // namespace
