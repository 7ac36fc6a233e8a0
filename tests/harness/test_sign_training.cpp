// Sign classification training from the harness: dataset files, model specs, training and
// evaluation on synthetic crops, the confusion image, and one small real render; the sign
// studies (Tables 4.1 / 4.2, the lighting sweep) with a part of their detectors.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "ades/ground_truth/sign_scoring.hpp"
#include "ades/harness/sign_tables.hpp"
#include "ades/harness/sign_training.hpp"
#include "ades/sim/sign_catalog.hpp"

namespace fs = std::filesystem;

namespace ades::harness {
namespace {

using pipeline::SignShape;

// A fresh folder under the system's temporary directory, removed afterwards.
struct TempDir {
  fs::path path;
  TempDir() {
    path =
        fs::temp_directory_path() /
        ("ades_sign_training_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
         "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

std::vector<int> catalogIds(sim::SignShape shape, size_t n) {
  std::vector<int> out;
  for (const auto& c : sim::signCatalog())
    if (c.red_rim && c.shape == shape && out.size() < n) out.push_back(c.id);
  return out;
}

// A black figure per class on white, shifted and speckled from g.
cv::Mat drawFigure(int figure, std::mt19937_64& g) {
  cv::Mat m(64, 64, CV_8UC1, cv::Scalar(255));
  const int dx = static_cast<int>(g() % 7) - 3, dy = static_cast<int>(g() % 7) - 3;
  const cv::Point c(32 + dx, 32 + dy);
  const cv::Scalar black(0);
  switch (figure % 8) {
    case 0:
      cv::rectangle(m, cv::Rect(c.x - 7, c.y - 7, 14, 14), black, cv::FILLED);
      break;
    case 1:
      cv::circle(m, c, 9, black, cv::FILLED);
      break;
    case 2:
      cv::rectangle(m, cv::Rect(c.x - 9, c.y - 2, 18, 5), black, cv::FILLED);
      cv::rectangle(m, cv::Rect(c.x - 2, c.y - 9, 5, 18), black, cv::FILLED);
      break;
    case 3:
      cv::line(m, c + cv::Point(-8, -8), c + cv::Point(8, 8), black, 4);
      cv::line(m, c + cv::Point(-8, 8), c + cv::Point(8, -8), black, 4);
      break;
    case 4:
      cv::rectangle(m, cv::Rect(c.x - 10, c.y - 3, 20, 6), black, cv::FILLED);
      break;
    case 5:
      cv::rectangle(m, cv::Rect(c.x - 3, c.y - 10, 6, 20), black, cv::FILLED);
      break;
    case 6:
      cv::circle(m, c, 9, black, 3);
      break;
    default: {
      const std::vector<cv::Point> tri = {c + cv::Point(0, -10), c + cv::Point(10, 8),
                                          c + cv::Point(-10, 8)};
      cv::fillConvexPoly(m, tri, black);
    }
  }
  for (int i = 0; i < 12; ++i) {  // speckle noise
    uchar& p = m.at<uchar>(static_cast<int>(g() % 64), static_cast<int>(g() % 64));
    p = 255 - p;
  }
  return m;
}

// Four classes per shape, `train` + `test` crops each.
SignDataset syntheticDataset(int train, int test, std::uint64_t seed = 7) {
  SignDataset d;
  std::mt19937_64 g(seed);
  const std::vector<int> circles = catalogIds(sim::SignShape::kCircle, 4);
  const std::vector<int> triangles = catalogIds(sim::SignShape::kTriangle, 4);
  for (int shape = 0; shape < 2; ++shape) {
    const auto& ids = shape == 0 ? circles : triangles;
    for (size_t k = 0; k < ids.size(); ++k) {
      for (int i = 0; i < train + test; ++i) {
        SignSample s;
        s.crop = drawFigure(static_cast<int>(4 * shape + k), g);
        s.class_id = ids[k];
        s.shape = shape == 0 ? SignShape::kCircle : SignShape::kTriangle;
        s.scene = i < train ? 0 : 1;
        s.frame = i;
        s.distance_m = 10.0 + 0.125 * i;
        s.visible_fraction = 1.0 - 0.0625 * (i % 3);
        s.held_out = i >= train;
        s.lighting = i % 2 ? "sunny" : "day";
        d.samples.push_back(s);
      }
    }
  }
  d.target_views[SignShape::kCircle] = 123;
  d.target_views[SignShape::kTriangle] = 77;
  d.held_out_target_views[SignShape::kCircle] = 23;
  d.held_out_target_views[SignShape::kTriangle] = 17;
  d.detect_ms_median = 1.25;
  return d;
}

std::string readText(const fs::path& p) {
  std::ifstream f(p);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(SignTraining, DatasetFilesRoundTrip) {
  TempDir dir;
  const SignDataset d = syntheticDataset(3, 2);  // 40 samples: a partly filled second row
  writeSignDataset(d, dir.path.string());
  for (const char* f : {"samples.csv", "crops.png", "views.json"})
    EXPECT_TRUE(fs::exists(dir.path / f)) << f;
  const SignDataset r = readSignDataset(dir.path.string());
  ASSERT_EQ(r.samples.size(), d.samples.size());
  for (size_t i = 0; i < d.samples.size(); ++i) {
    const SignSample &a = d.samples[i], &b = r.samples[i];
    EXPECT_EQ(a.class_id, b.class_id);
    EXPECT_EQ(a.shape, b.shape);
    EXPECT_EQ(a.scene, b.scene);
    EXPECT_EQ(a.frame, b.frame);
    EXPECT_NEAR(a.distance_m, b.distance_m, 1e-3);
    EXPECT_NEAR(a.visible_fraction, b.visible_fraction, 1e-4);
    EXPECT_EQ(a.held_out, b.held_out);
    EXPECT_EQ(a.lighting, b.lighting);
    ASSERT_EQ(b.crop.type(), CV_8UC1);
    ASSERT_EQ(b.crop.size(), cv::Size(64, 64));
    EXPECT_EQ(cv::norm(a.crop, b.crop, cv::NORM_INF), 0.0) << "sample " << i;
  }
  EXPECT_EQ(r.target_views, d.target_views);
  EXPECT_EQ(r.held_out_target_views, d.held_out_target_views);
  EXPECT_DOUBLE_EQ(r.detect_ms_median, d.detect_ms_median);
}

TEST(SignTraining, ReadRejectsBadFieldNamingFileLineAndField) {
  TempDir dir;
  writeSignDataset(syntheticDataset(3, 2), dir.path.string());
  std::string csv = readText(dir.path / "samples.csv");
  // Line 3 (the second sample): its shape becomes "square".
  size_t pos = 0;
  for (int i = 0; i < 2; ++i) pos = csv.find('\n', pos) + 1;
  const size_t shape = csv.find(",circle,", pos);
  ASSERT_NE(shape, std::string::npos);
  csv.replace(shape, 8, ",square,");
  std::ofstream(dir.path / "samples.csv") << csv;
  const std::string msg = errorOf([&] { readSignDataset(dir.path.string()); });
  EXPECT_NE(msg.find("samples.csv:3: shape:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("square"), std::string::npos) << msg;
}

TEST(SignTraining, ReadRejectsMosaicThatDoesNotFitTheSamples) {
  TempDir dir;
  writeSignDataset(syntheticDataset(3, 2), dir.path.string());  // 40 samples: 2 rows
  const cv::Mat m = cv::imread((dir.path / "crops.png").string(), cv::IMREAD_GRAYSCALE);
  ASSERT_EQ(m.rows, 128);
  cv::imwrite((dir.path / "crops.png").string(), m.rowRange(0, 64).clone());  // truncated
  const std::string msg = errorOf([&] { readSignDataset(dir.path.string()); });
  EXPECT_NE(msg.find("crops.png: size:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("40 samples"), std::string::npos) << msg;
}

TEST(SignTraining, ReadRejectsBadViewCount) {
  TempDir dir;
  writeSignDataset(syntheticDataset(1, 1), dir.path.string());
  std::string j = readText(dir.path / "views.json");
  const size_t p = j.find("\"held_out_target_views\"");
  ASSERT_NE(p, std::string::npos);
  const size_t c = j.find("\"circle\": ", p);
  j.replace(c, std::string("\"circle\": 23").size(), "\"circle\": -1");
  std::ofstream(dir.path / "views.json") << j;
  const std::string msg = errorOf([&] { readSignDataset(dir.path.string()); });
  EXPECT_NE(msg.find("views.json:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("held_out_target_views.circle"), std::string::npos) << msg;
}

TEST(SignTraining, ParseModelSpec) {
  const ModelSpec a = parseModelSpec("grid+delta_rule");
  EXPECT_EQ(a.features.kind, pipeline::SignFeatureKind::kGrid);
  EXPECT_EQ(a.classifier.kind, pipeline::ClassifierKind::kDeltaRule);
  EXPECT_EQ(a.name(), "grid+delta_rule");
  EXPECT_EQ(parseModelSpec("surf+svm_poly").classifier.kind, pipeline::ClassifierKind::kSvmPoly);
  EXPECT_EQ(parseModelSpec("hog+svm_linear").features.kind, pipeline::SignFeatureKind::kHog);
  EXPECT_EQ(parseModelSpec("polar+delta_rule").features.kind, pipeline::SignFeatureKind::kPolar);
  const ModelSpec b = parseModelSpec("surf+delta_rule:alpha=6,epochs=500");
  EXPECT_DOUBLE_EQ(b.classifier.nn.sigmoid_alpha, 6.0);
  EXPECT_EQ(b.classifier.nn.epochs, 500);
  EXPECT_EQ(b.name(), "surf+delta_rule:alpha=6,epochs=500");
  EXPECT_EQ(parseModelSpec(b.name()).name(), b.name());
  EXPECT_DOUBLE_EQ(parseModelSpec("grid+svm_rbf:c=2.5").classifier.svm.c, 2.5);

  std::string msg = errorOf([] { parseModelSpec("sift+delta_rule"); });
  EXPECT_NE(msg.find("unknown feature 'sift'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("grid, polar, surf, hog"), std::string::npos) << msg;
  msg = errorOf([] { parseModelSpec("grid+svm"); });
  EXPECT_NE(msg.find("unknown classifier 'svm'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("svm_poly"), std::string::npos) << msg;
  EXPECT_FALSE(errorOf([] { parseModelSpec("grid"); }).empty());
  EXPECT_FALSE(errorOf([] { parseModelSpec("grid+delta_rule+x"); }).empty());
  msg = errorOf([] { parseModelSpec("grid+delta_rule:c=1"); });
  EXPECT_NE(msg.find("unknown setting 'c'"), std::string::npos) << msg;
  EXPECT_FALSE(errorOf([] { parseModelSpec("grid+delta_rule:alpha=x"); }).empty());
  EXPECT_FALSE(errorOf([] { parseModelSpec("grid+delta_rule:epochs=0"); }).empty());
}

void expectLearnsFigures(const std::string& spec_text) {
  const SignDataset d = syntheticDataset(30, 10);
  ModelSpec spec = parseModelSpec(spec_text);
  spec.classifier.nn.epochs = 300;
  const pipeline::SignClassificationModel model = trainModel(d, spec);
  ASSERT_TRUE(model.has(SignShape::kCircle));
  ASSERT_TRUE(model.has(SignShape::kTriangle));
  EXPECT_EQ(model.part(SignShape::kCircle).class_ids.size(), 4u);
  EXPECT_EQ(model.part(SignShape::kTriangle).report.samples, 4 * 30);  // training split only
  EXPECT_FALSE(model.note().empty());
  std::vector<const SignSample*> held;
  for (const auto& s : d.samples)
    if (s.held_out) held.push_back(&s);
  const SignEvaluation ev = evaluateModel(model, held);
  for (SignShape s : {SignShape::kCircle, SignShape::kTriangle}) {
    const auto t = ev.acc.totals(s);
    EXPECT_EQ(t.n, 40) << pipeline::toString(s);
    EXPECT_LE(t.errorRate(), 0.1) << spec_text << " " << pipeline::toString(s);
  }
  EXPECT_GT(ev.ms_per_sign, 0.0);
}

TEST(SignTraining, GridDeltaRuleLearnsSyntheticFigures) {
  expectLearnsFigures("grid+delta_rule");
}

TEST(SignTraining, GridLinearSvmLearnsSyntheticFigures) {
  expectLearnsFigures("grid+svm_linear");
}

TEST(SignTraining, ConfusionImageHeatsTheDiagonal) {
  const std::vector<int> ids = {101, 102, 103};
  ground_truth::ConfusionMatrix m = {
      {{101, 101}, 10}, {{102, 102}, 8}, {{103, 103}, 9}, {{103, -1}, 1}};
  const cv::Mat img = renderConfusionImage(m, ids, {{101, "a"}, {102, "b"}});
  ASSERT_FALSE(img.empty());
  ASSERT_EQ(img.type(), CV_8UC3);
  // The full cells are strongly blue; they lie on a diagonal, an empty cell beside them is
  // white.
  std::vector<cv::Mat> ch;
  cv::split(img, ch);
  cv::Mat blue = (ch[0] > 120) & (ch[2] < 60);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(blue, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  std::vector<cv::Rect> cells;
  for (const auto& c : contours) {
    const cv::Rect r = cv::boundingRect(c);
    if (r.width >= 12 && r.height >= 12) cells.push_back(r);
  }
  ASSERT_EQ(cells.size(), 3u);
  std::sort(cells.begin(), cells.end(), [](auto& a, auto& b) { return a.y < b.y; });
  EXPECT_LT(cells[0].x, cells[1].x);
  EXPECT_LT(cells[1].x, cells[2].x);
  cv::Mat grey;
  cv::cvtColor(img, grey, cv::COLOR_BGR2GRAY);
  const cv::Rect empty(cells[1].x, cells[0].y, cells[0].width, cells[0].height);  // row 0, col 1
  EXPECT_GT(cv::mean(grey(empty))[0], 240.0);
  EXPECT_LT(cv::mean(grey(cells[0]))[0], 120.0);
}

TEST(SignTraining, RenderedDatasetIsDeterministic) {
  SignDatasetOptions o;
  o.base_scenario = std::string(ADES_SCENARIO_DIR) + "/straight_day.yaml";
  o.scenes = 1;
  o.test_scenes = 1;
  o.max_frames_per_scene = 150;
  o.progress = false;
  const auto t0 = std::chrono::steady_clock::now();
  const SignDataset a = renderSignDataset(o);
  const SignDataset b = renderSignDataset(o);
  std::printf("[          ] two renders of 2 x 150 frames: %.1f s\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  ASSERT_FALSE(a.samples.empty());
  bool train = false, held = false;
  for (const auto& s : a.samples) {
    const sim::SignClass* c = sim::findSignClass(s.class_id);
    ASSERT_NE(c, nullptr) << s.class_id;
    EXPECT_TRUE(c->red_rim) << c->key;
    EXPECT_EQ(ground_truth::targetShape(s.class_id), s.shape) << c->key;
    EXPECT_EQ(s.crop.type(), CV_8UC1);
    EXPECT_EQ(s.crop.size(), cv::Size(64, 64));
    EXPECT_EQ(s.frame % o.frame_step, 0);
    EXPECT_EQ(s.scene, s.held_out ? 1 : 0);
    (s.held_out ? held : train) = true;
  }
  EXPECT_TRUE(train);
  EXPECT_TRUE(held);
  long views = 0;
  for (const auto& [shape, n] : a.target_views) views += n;
  EXPECT_GE(views, static_cast<long>(a.samples.size()));
  EXPECT_GT(a.detect_ms_median, 0.0);

  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (size_t i = 0; i < a.samples.size(); ++i) {
    EXPECT_EQ(a.samples[i].class_id, b.samples[i].class_id) << i;
    EXPECT_EQ(a.samples[i].frame, b.samples[i].frame) << i;
    EXPECT_EQ(cv::norm(a.samples[i].crop, b.samples[i].crop, cv::NORM_INF), 0.0) << i;
  }
  EXPECT_EQ(a.target_views, b.target_views);
  EXPECT_EQ(a.held_out_target_views, b.held_out_target_views);
}

std::vector<std::string> readLines(const fs::path& p) {
  std::ifstream f(p);
  std::vector<std::string> out;
  std::string line;
  while (std::getline(f, line)) out.push_back(line);
  return out;
}

// Without the peer, Tables 4.1 and 4.2 keep the GA's four columns and drop the peer's.
TEST(SignStudies, Chapter4WithoutThePeerHasNoPeerColumn) {
  TempDir dir;
  Chapter4TableOptions o;
  o.scenarios = {std::string(ADES_SCENARIO_DIR) + "/straight_day.yaml"};
  o.max_frames = 10;
  o.out_dir = dir.path.string();
  o.detectors = {"ga"};
  o.progress = false;
  std::ostringstream os;
  runChapter4Tables(o, os);
  for (const char* table : {"table_4_1", "table_4_2"}) {
    const auto csv = readLines(dir.path / (std::string(table) + ".csv"));
    ASSERT_FALSE(csv.empty()) << table;
    EXPECT_EQ(csv[0], "row,col1,col2,col3,col4") << table;
    for (const auto& row : csv)
      EXPECT_EQ(std::count(row.begin(), row.end(), ','), 4) << table << ": " << row;
  }
  EXPECT_EQ(os.str().find("peer"), std::string::npos) << os.str();
}

TEST(SignStudies, Chapter4NeedsTheGaAndKnownDetectors) {
  Chapter4TableOptions o;
  o.scenarios = {std::string(ADES_SCENARIO_DIR) + "/straight_day.yaml"};
  o.progress = false;
  std::ostringstream os;
  for (const auto& list :
       {std::vector<std::string>{"peer"}, {}, std::vector<std::string>{"ga", "houghp"}}) {
    o.detectors = list;
    EXPECT_THROW(runChapter4Tables(o, os), InputError) << list.size();
  }
}

// The peer alone: only its two rows (dynamic and fixed alpha, beta) per preset.
TEST(SignStudies, LightingSweepOfThePeerAlone) {
  TempDir dir;
  LightingSweepOptions o;
  o.scenario = std::string(ADES_SCENARIO_DIR) + "/straight_day.yaml";
  o.presets = {"day"};
  o.max_frames = 10;
  o.out_dir = dir.path.string();
  o.detectors = {"peer"};
  o.progress = false;
  std::ostringstream os;
  runLightingSweep(o, os);
  const auto csv = readLines(dir.path / "lighting_sweep.csv");
  ASSERT_EQ(csv.size(), 3u);  // the header and two rows
  EXPECT_EQ(csv[1].rfind("day,peer dynamic,", 0), 0u) << csv[1];
  EXPECT_EQ(csv[2].rfind("day,peer fixed,", 0), 0u) << csv[2];
  EXPECT_TRUE(fs::exists(dir.path / "lighting_sweep.png"));
  o.detectors = {};
  EXPECT_THROW(runLightingSweep(o, os), InputError);
}

}  // namespace
}  // namespace ades::harness
