// Classification in the harness: `ades run` and `ades detect` with a model, and the refusals
// of bad model files at the command line. The models are trained here, on crops that the real
// detection path cuts from drawn signs, so the expected classes are known.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "ades/harness/run_loop.hpp"
#include "ades/harness/sign_training.hpp"
#include "ades/pipeline/sign_detection.hpp"
#include "ades/pipeline/sign_model.hpp"
#include "ades/sim/scenario.hpp"
#include "cli_runner.hpp"

namespace fs = std::filesystem;
using json = nlohmann::json;
using ades::pipeline::SignShape;

namespace {

using ades_test::Result;
using ades_test::runCli;

fs::path freshDir(const std::string& name) {
  const fs::path d = fs::path(ADES_BINARY_DIR) / "test_classify_run" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string q(const fs::path& p) {
  return "'" + p.string() + "'";
}

json readJson(const fs::path& p) {
  std::ifstream f(p);
  return json::parse(f);
}

std::string readText(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

void writeText(const fs::path& p, const std::string& text) {
  std::ofstream f(p, std::ios::binary);
  f << text;
}

// A prohibitory sign (red ring, white inside) with a black bar, horizontal or vertical, on a
// grey background.
cv::Mat drawnSign(cv::Point c, int r, bool vertical_bar) {
  cv::Mat img(300, 400, CV_8UC3, cv::Scalar(110, 120, 115));
  cv::circle(img, c, r, cv::Scalar(35, 30, 200), cv::FILLED, cv::LINE_AA);
  cv::circle(img, c, int(r * 0.75), cv::Scalar(245, 245, 245), cv::FILLED, cv::LINE_AA);
  const int a = r / 3, b = r / 10;
  if (vertical_bar)
    cv::rectangle(img, {c.x - b, c.y - a}, {c.x + b, c.y + a}, {20, 20, 20}, cv::FILLED);
  else
    cv::rectangle(img, {c.x - a, c.y - b}, {c.x + a, c.y + b}, {20, 20, 20}, cv::FILLED);
  return img;
}

const cv::Point kCentre{200, 150};
const int kRadius = 40;
constexpr int kHorizontal = 104;  // trained as speed_limit_50 (GTSDB 2 maps to it)
constexpr int kVertical = 115;    // trained as no_overtaking (GTSDB 9 maps to it)

// Crops cut by the GA detector and extraction from drawn signs of both kinds, at a few sizes
// and places; a grid + linear SVM model on them.
const fs::path& barModel() {
  static const fs::path path = [] {
    std::vector<cv::Mat> crops;
    std::vector<int> ids;
    for (const bool vertical : {false, true})
      for (int r : {30, 36, 40, 46, 52})
        for (int dx : {-20, 0, 25}) {
          auto det = ades::pipeline::makeGaSignDetector({}, 7);
          const auto res = det->detect(drawnSign({kCentre.x + dx, kCentre.y}, r, vertical));
          for (const auto& d : res.signs)
            if (d.shape == SignShape::kCircle && !d.crop.empty()) {
              crops.push_back(d.crop);
              ids.push_back(vertical ? kVertical : kHorizontal);
            }
        }
    EXPECT_GE(crops.size(), 20u);
    ades::pipeline::SignClassificationModel m;
    ades::pipeline::SignFeatureParams f;  // the 12x12 grid
    ades::pipeline::ClassifierParams c;
    c.kind = ades::pipeline::ClassifierKind::kSvmLinear;
    m.train(SignShape::kCircle, crops, ids,
            {{kHorizontal, "speed_limit_50"}, {kVertical, "no_overtaking"}}, f, c);
    const fs::path p = freshDir("model") / "bars.model";
    ades::harness::saveSignModel(m, p.string());
    return p;
  }();
  return path;
}

// `ades detect` on the drawn horizontal-bar sign, labelled with a GTSDB class.
json detectWithModel(const std::string& name, int gtsdb_class) {
  const fs::path d = freshDir(name);
  fs::create_directories(d / "in");
  cv::imwrite((d / "in" / "a.png").string(), drawnSign(kCentre, kRadius, false));
  writeText(d / "gt.txt", "a.png;" + std::to_string(kCentre.x - kRadius) + ";" +
                              std::to_string(kCentre.y - kRadius) + ";" +
                              std::to_string(kCentre.x + kRadius) + ";" +
                              std::to_string(kCentre.y + kRadius) + ";" +
                              std::to_string(gtsdb_class) + "\n");
  const Result r = runCli("detect " + q(d / "in") + " --gt " + q(d / "gt.txt") + " --model " +
                          q(barModel()) + " -q --out " + q(d / "out"));
  EXPECT_EQ(r.code, 0) << r.output;
  return readJson(d / "out" / "summary.json");
}

TEST(ClassifyRun, DetectNamesTheClassAndScoresMappedGtsdbClasses) {
  const json right = detectWithModel("gtsdb_right", 2);  // speed limit 50: horizontal bar
  const json& c = right["evaluation"]["classification"];
  ASSERT_TRUE(c.is_object()) << right.dump(2);
  EXPECT_EQ(c["circle"]["n"], 1);
  EXPECT_EQ(c["circle"]["error_rate"], 0.0);
  EXPECT_EQ(c["matched_unmapped"], 0);

  const json wrong = detectWithModel("gtsdb_wrong", 9);  // no overtaking: the other class
  EXPECT_EQ(wrong["evaluation"]["classification"]["circle"]["error_rate"], 1.0);

  const json unmapped = detectWithModel("gtsdb_unmapped", 16);  // trucks prohibited: no TR sign
  EXPECT_EQ(unmapped["evaluation"]["classification"]["circle"]["n"], 0);
  EXPECT_EQ(unmapped["evaluation"]["classification"]["matched_unmapped"], 1);

  const fs::path signs =
      fs::path(ADES_BINARY_DIR) / "test_classify_run" / "gtsdb_right" / "out" / "signs.json";
  const json s = readJson(signs);
  ASSERT_EQ(s.size(), 1u);
  ASSERT_GE(s[0]["signs"].size(), 1u);
  EXPECT_EQ(s[0]["signs"][0]["class"], "speed_limit_50");
  EXPECT_EQ(s[0]["signs"][0]["class_id"], kHorizontal);
}

TEST(ClassifyRun, RefusesTruncatedAndForeignModelsWithExit2) {
  const fs::path d = freshDir("refuse");
  const std::string bytes = readText(barModel());
  writeText(d / "cut.model", bytes.substr(0, bytes.size() * 2 / 3));
  std::string v2 = bytes;
  const auto at = v2.find("format: 1");
  ASSERT_NE(at, std::string::npos);
  v2.replace(at, 9, "format: 2");
  writeText(d / "v2.model", v2);
  writeText(d / "junk.model", "hello\n");
  cv::imwrite((d / "a.png").string(), drawnSign(kCentre, kRadius, false));

  const Result cut = runCli("detect " + q(d / "a.png") + " --model " + q(d / "cut.model") +
                            " -q --out " + q(d / "out"));
  EXPECT_EQ(cut.code, 2) << cut.output;
  EXPECT_NE(cut.output.find("cut.model"), std::string::npos) << cut.output;
  EXPECT_NE(cut.output.find("truncated"), std::string::npos) << cut.output;
  EXPECT_FALSE(fs::exists(d / "out" / "summary.json"));

  const Result v = runCli("run " + q(fs::path(ADES_SCENARIO_DIR) / "straight_day.yaml") +
                          " --frames 2 -q --model " + q(d / "v2.model") + " --out " + q(d / "run"));
  EXPECT_EQ(v.code, 2) << v.output;
  EXPECT_NE(v.output.find("format 2"), std::string::npos) << v.output;
  EXPECT_FALSE(fs::exists(d / "run" / "metrics.json"));

  const Result j = runCli("detect " + q(d / "a.png") + " --model " + q(d / "junk.model") +
                          " -q --out " + q(d / "out"));
  EXPECT_EQ(j.code, 2) << j.output;
  EXPECT_NE(j.output.find("junk.model"), std::string::npos) << j.output;
}

TEST(ClassifyRun, RunReportsClassificationAndWritesConfusion) {
  auto model = std::make_shared<const ades::pipeline::SignClassificationModel>(
      ades::harness::loadSignModel(barModel().string()));
  const auto sc =
      ades::sim::loadScenario((fs::path(ADES_SCENARIO_DIR) / "straight_day.yaml").string());
  ades::harness::RunOptions opt;
  opt.out_dir = freshDir("run").string();
  opt.max_frames = 150;
  opt.progress = false;
  opt.sign_model = model;
  opt.sign_model_path = barModel().string();
  const auto r = ades::harness::runScenario(sc, opt);
  const auto c = r.classification.totals(SignShape::kCircle);
  // Every properly detected circle is classified, as one of the two bar classes or unknown.
  EXPECT_EQ(c.n, r.signs.at("ga").frames(SignShape::kCircle).tp);
  EXPECT_GT(c.n, 0);
  EXPECT_EQ(c.system_gt, r.signs.at("ga").frames(SignShape::kCircle).gt);
  // No triangle part in this model: detected triangles are counted and all wrong (unknown).
  const auto t = r.classification.totals(SignShape::kTriangle);
  EXPECT_EQ(t.n, t.unknown);

  const json m = readJson(fs::path(opt.out_dir) / "metrics.json");
  ASSERT_TRUE(m.contains("classification"));
  EXPECT_EQ(m["classification"]["circle"]["n"], c.n);
  EXPECT_NE(m["classification"]["model"].get<std::string>().find("grid+svm_linear"),
            std::string::npos);
  EXPECT_TRUE(fs::exists(fs::path(opt.out_dir) / "confusion_circle.csv"));
  EXPECT_TRUE(fs::exists(fs::path(opt.out_dir) / "confusion_circle.png"));
  EXPECT_FALSE(fs::exists(fs::path(opt.out_dir) / "confusion_triangle.csv"));
  const std::string csv = readText(fs::path(opt.out_dir) / "confusion_circle.csv");
  EXPECT_NE(csv.find("speed_limit_50"), std::string::npos) << csv;

  // The detections carry their class in detections.jsonl.
  std::ifstream det(fs::path(opt.out_dir) / "detections.jsonl");
  std::string line;
  bool any_class = false;
  while (std::getline(det, line)) {
    const json frame = json::parse(line);
    for (const auto& d : frame["ga"])
      if (d.contains("class_id")) any_class = true;
  }
  EXPECT_TRUE(any_class || c.n == c.unknown);
}

}  // namespace
