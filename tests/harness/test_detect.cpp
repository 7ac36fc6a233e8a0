// `ades detect` as a user meets it: inputs (folders, images, videos, bad files), the JSON it
// writes, exit codes and the GTSDB evaluation.
//
// Tests named *Ga* need the thesis' GA detector (pipeline/src/sign_detection.cpp); the others
// use the peer detector so that they check the command's input handling on their own.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "cli_runner.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

using ades_test::Result;
using ades_test::runCli;

fs::path freshDir(const std::string& name) {
  const fs::path d = fs::path(ADES_BINARY_DIR) / "test_detect" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

json readJson(const fs::path& p) {
  std::ifstream f(p);
  return json::parse(f);
}

void writeText(const fs::path& p, const std::string& text) {
  std::ofstream f(p, std::ios::binary);
  f << text;
}

// A prohibitory sign: red ring, white inside, a black bar, on a grey road-side background.
// The face is the disc of radius r about c: GTSDB box [c - r, c + r] inclusive.
cv::Mat drawnSign(cv::Size size, cv::Point c, int r) {
  cv::Mat img(size, CV_8UC3, cv::Scalar(110, 120, 115));
  cv::circle(img, c, r, cv::Scalar(35, 30, 200), cv::FILLED, cv::LINE_AA);
  cv::circle(img, c, int(r * 0.75), cv::Scalar(245, 245, 245), cv::FILLED, cv::LINE_AA);
  cv::rectangle(img, {c.x - r / 3, c.y - r / 10}, {c.x + r / 3, c.y + r / 10}, {20, 20, 20},
                cv::FILLED);
  return img;
}

std::string q(const fs::path& p) {
  return "'" + p.string() + "'";
}

const cv::Point kCentre{200, 150};
// Floors of UdacityHandLabelsHold (set from the measured values, see there).
constexpr double kUdacityAccuracyFloor = 0.9;  // measured 1.000 (0.975)
constexpr double kUdacityF1Floor = 0.7;        // measured 0.800
const int kRadius = 40;

// gt.txt line for the drawn sign.
std::string gtLine(const std::string& file, int class_id) {
  return file + ";" + std::to_string(kCentre.x - kRadius) + ";" +
         std::to_string(kCentre.y - kRadius) + ";" + std::to_string(kCentre.x + kRadius) + ";" +
         std::to_string(kCentre.y + kRadius) + ";" + std::to_string(class_id) + "\n";
}

// The help is short and points to docs/cli.md for the details (schemas); it still says how
// frames reach the lane method (resized to 512x288, other aspect ratios than 16:9 stretched).
TEST(Detect, HelpExplainsInputsOutputsAndExitCodes) {
  const Result r = runCli("detect --help");
  EXPECT_EQ(r.code, 0);
  for (const char* s :
       {"signs.json", "summary.json", "--gt", "--annotate", "--methods", "folder", "video",
        "Exit codes", "--lane-gt", "lanes.tusimple.jsonl", "512x288", "16:9"})
    EXPECT_NE(r.output.find(s), std::string::npos) << s << "\n" << r.output;
}

TEST(Detect, UnknownMethodExits2NamingIt) {
  const fs::path d = freshDir("methods_unknown");
  ASSERT_TRUE(cv::imwrite((d / "a.png").string(), drawnSign({480, 320}, kCentre, kRadius)));
  const Result r =
      runCli("detect " + q(d / "a.png") + " --methods mht,no_such_method --out " + q(d / "out"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("no_such_method"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d / "out"));
}

TEST(Detect, TwoLaneMethodsOrTwoSignDetectorsExit2) {
  const fs::path d = freshDir("methods_two");
  ASSERT_TRUE(cv::imwrite((d / "a.png").string(), drawnSign({480, 320}, kCentre, kRadius)));
  for (const char* list : {"mht,classical", "ga,peer"}) {
    const Result r =
        runCli("detect " + q(d / "a.png") + " --methods " + list + " --out " + q(d / "out"));
    EXPECT_EQ(r.code, 2) << list << ": " << r.output;
    EXPECT_NE(r.output.find("one lane method and one sign detector"), std::string::npos)
        << r.output;
    EXPECT_FALSE(fs::exists(d / "out"));
  }
}

TEST(Detect, MissingInputExits2) {
  const fs::path d = freshDir("missing");
  const Result r = runCli("detect " + q(d / "nothing_here") + " --out " + q(d / "out"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("nothing_here"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d / "out"));
}

TEST(Detect, CorruptFileInAFolderIsSkippedAndCounted) {
  const fs::path d = freshDir("corrupt_one");
  fs::create_directories(d / "in");
  writeText(d / "in" / "a_broken.jpg", "this is not a JPEG at all");
  ASSERT_TRUE(
      cv::imwrite((d / "in" / "b_good.png").string(), drawnSign({480, 320}, kCentre, kRadius)));
  writeText(d / "in" / "notes.txt", "ignored: not an image by extension");
  const Result r = runCli("detect " + q(d / "in") + " --methods peer -q --out " + q(d / "out"));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("a_broken.jpg"), std::string::npos) << r.output;  // the warning
  const json signs = readJson(d / "out" / "signs.json");
  ASSERT_EQ(signs.size(), 1u);
  EXPECT_EQ(signs[0]["file"], "b_good.png");
  const json sum = readJson(d / "out" / "summary.json");
  EXPECT_EQ(sum["skipped"], 1);
  EXPECT_EQ(sum["images_read"], 1);
  EXPECT_EQ(sum["ignored_files"], 1);
  ASSERT_EQ(sum["skipped_files"].size(), 1u);
  EXPECT_EQ(sum["skipped_files"][0]["file"], "a_broken.jpg");
  EXPECT_FALSE(sum["skipped_files"][0]["reason"].get<std::string>().empty());
  for (const auto& e : fs::directory_iterator(d / "out"))  // no temporary files left
    EXPECT_EQ(e.path().string().find(".partial"), std::string::npos) << e.path();
}

TEST(Detect, FolderOfOnlyCorruptFilesExits2AndWritesNothing) {
  const fs::path d = freshDir("corrupt_all");
  fs::create_directories(d / "in");
  writeText(d / "in" / "x.png", "not a PNG");
  writeText(d / "in" / "y.jpg", "");
  const Result r = runCli("detect " + q(d / "in") + " --methods peer --out " + q(d / "out"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("no readable image"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d / "out" / "signs.json"));
  EXPECT_FALSE(fs::exists(d / "out" / "summary.json"));
}

TEST(Detect, BadGtLineExits2NamingFileLineAndField) {
  const fs::path d = freshDir("bad_gt");
  ASSERT_TRUE(cv::imwrite((d / "a.png").string(), drawnSign({480, 320}, kCentre, kRadius)));
  writeText(d / "gt.txt", gtLine("a.png", 2) + "a.png;1;2;abc;4;1\n");
  const Result r = runCli("detect " + q(d / "a.png") + " --methods peer --gt " + q(d / "gt.txt") +
                          " --out " + q(d / "out"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("gt.txt:2:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("'right'"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d / "out"));

  writeText(d / "gt.txt", gtLine("a.png", 2) + "\n" + "a.png;1;2;3\n");
  const Result r2 = runCli("detect " + q(d / "a.png") + " --methods peer --gt " + q(d / "gt.txt") +
                           " --out " + q(d / "out"));
  EXPECT_EQ(r2.code, 2) << r2.output;
  EXPECT_NE(r2.output.find("gt.txt:3:"), std::string::npos) << r2.output;
}

TEST(Detect, SchemaFieldsArePresent) {
  const fs::path d = freshDir("schema");
  ASSERT_TRUE(cv::imwrite((d / "sign.png").string(), drawnSign({480, 320}, kCentre, kRadius)));
  const Result r =
      runCli("detect " + q(d / "sign.png") + " --methods peer --annotate -q --out " + q(d / "out"));
  ASSERT_EQ(r.code, 0) << r.output;
  const json signs = readJson(d / "out" / "signs.json");
  ASSERT_TRUE(signs.is_array());
  ASSERT_EQ(signs.size(), 1u);
  const json& e = signs[0];
  EXPECT_EQ(e["file"], "sign.png");
  EXPECT_EQ(e["width"], 480);
  EXPECT_EQ(e["height"], 320);
  EXPECT_FALSE(e.contains("frame"));
  ASSERT_TRUE(e["signs"].is_array());
  ASSERT_FALSE(e["signs"].empty()) << "the peer detector misses the drawn sign";
  for (const json& s : e["signs"]) {
    ASSERT_TRUE(s["bbox"].is_array());
    EXPECT_EQ(s["bbox"].size(), 4u);
    EXPECT_TRUE(s["shape"] == "circle" || s["shape"] == "triangle");
    EXPECT_TRUE(s.contains("class") && s["class"].is_null());
    EXPECT_TRUE(s.contains("score"));
    EXPECT_TRUE(s.contains("track_id") && s["track_id"].is_null());  // images are not tracked
  }
  const json sum = readJson(d / "out" / "summary.json");
  for (const char* k : {"input", "input_kind", "detector", "seed", "images_read", "skipped",
                        "skipped_files", "detections", "ms_per_image"})
    EXPECT_TRUE(sum.contains(k)) << k;
  EXPECT_EQ(sum["input_kind"], "image");
  EXPECT_TRUE(sum["ms_per_image"].contains("median"));
  EXPECT_TRUE(sum["ms_per_image"].contains("p95"));
  EXPECT_FALSE(sum.contains("evaluation"));
  EXPECT_TRUE(fs::exists(d / "out" / "annotated" / "sign.png"));
}

fs::path writeVideo(const fs::path& path, int frames) {
  cv::VideoWriter w(path.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10,
                    cv::Size(320, 240));
  if (!w.isOpened()) return {};
  for (int k = 0; k < frames; ++k) w.write(drawnSign({320, 240}, {100 + 10 * k, 120}, 30));
  return path;
}

TEST(Detect, VideoGivesOneEntryPerFrame) {
  const fs::path d = freshDir("video");
  const fs::path v = writeVideo(d / "clip.avi", 6);
  ASSERT_FALSE(v.empty()) << "no MJPG writer";
  const Result r = runCli("detect " + q(v) + " --methods peer --annotate -q --out " + q(d / "out"));
  ASSERT_EQ(r.code, 0) << r.output;
  const json signs = readJson(d / "out" / "signs.json");
  ASSERT_EQ(signs.size(), 6u);
  for (size_t k = 0; k < signs.size(); ++k) {
    EXPECT_EQ(signs[k]["frame"], k);
    EXPECT_EQ(signs[k]["file"], "clip.avi");
    EXPECT_EQ(signs[k]["width"], 320);
  }
  const json sum = readJson(d / "out" / "summary.json");
  EXPECT_EQ(sum["input_kind"], "video");
  EXPECT_EQ(sum["frames_read"], 6);
  EXPECT_EQ(sum["ended_early"], false);
  EXPECT_TRUE(fs::exists(d / "out" / "annotated" / "clip.mp4"));

  const Result r3 =
      runCli("detect " + q(v) + " --methods peer --frames 3 -q --out " + q(d / "out3"));
  ASSERT_EQ(r3.code, 0) << r3.output;
  EXPECT_EQ(readJson(d / "out3" / "signs.json").size(), 3u);
  EXPECT_EQ(readJson(d / "out3" / "summary.json")["ended_early"], false);
}

TEST(Detect, TruncatedVideoKeepsTheFramesRead) {
  const fs::path d = freshDir("video_cut");
  const fs::path v = writeVideo(d / "full.avi", 20);
  ASSERT_FALSE(v.empty()) << "no MJPG writer";
  // Cut the file in half: the frames and the index at the end are lost.
  std::string bytes;
  {
    std::ifstream f(v, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(f), {});
  }
  writeText(d / "cut.avi", bytes.substr(0, bytes.size() / 2));
  const Result r =
      runCli("detect " + q(d / "cut.avi") + " --methods peer -q --out " + q(d / "out"));
  if (r.code == 2) {
    // Some readers refuse an AVI without its index: then it is bad input, and nothing written.
    EXPECT_FALSE(fs::exists(d / "out" / "signs.json"));
    GTEST_SKIP() << "this OpenCV cannot open a truncated AVI: " << r.output;
  }
  ASSERT_EQ(r.code, 0) << r.output;
  const json signs = readJson(d / "out" / "signs.json");
  EXPECT_GT(signs.size(), 0u);
  EXPECT_LT(signs.size(), 20u);
  const json sum = readJson(d / "out" / "summary.json");
  EXPECT_EQ(sum["ended_early"], true);
  EXPECT_EQ(sum["frames_read"], signs.size());
  EXPECT_NE(r.output.find("ended after"), std::string::npos) << r.output;  // the warning
}

TEST(Detect, VideoWithGtIsBadInput) {
  const fs::path d = freshDir("video_gt");
  const fs::path v = writeVideo(d / "clip.avi", 2);
  ASSERT_FALSE(v.empty());
  writeText(d / "gt.txt", gtLine("clip.avi", 1));
  const Result r = runCli("detect " + q(v) + " --methods peer --gt " + q(d / "gt.txt") + " --out " +
                          q(d / "out"));
  EXPECT_EQ(r.code, 2) << r.output;
}

// A folder of the drawn sign (in gt.txt under its .ppm name, as GTSDB lists them) and an empty
// scene that gt.txt does not list (no signs there).
json evaluate(const std::string& name, const std::string& detector, int class_id) {
  const fs::path d = freshDir(name);
  fs::create_directories(d / "in");
  cv::imwrite((d / "in" / "00001.png").string(), drawnSign({480, 320}, kCentre, kRadius));
  cv::imwrite((d / "in" / "00002.png").string(),
              cv::Mat(320, 480, CV_8UC3, cv::Scalar(110, 120, 115)));
  writeText(d / "gt.txt", gtLine("00001.ppm", class_id));
  const Result r = runCli("detect " + q(d / "in") + " --methods " + detector + " --gt " +
                          q(d / "gt.txt") + " -q --out " + q(d / "out"));
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("recall"), std::string::npos) << r.output;  // the table
  if (r.code != 0) return json();
  const json sum = readJson(d / "out" / "summary.json");
  EXPECT_EQ(sum["evaluation"]["images"], 2);
  EXPECT_EQ(sum["evaluation"]["images_with_gt"], 1);
  return sum["evaluation"];
}

TEST(Detect, PeerFindsTheDrawnProhibitorySign) {
  const json ev = evaluate("eval_peer", "peer", 2);  // GTSDB 2: speed limit 50
  ASSERT_FALSE(ev.is_null());
  EXPECT_EQ(ev["circle"]["gt"], 1);
  EXPECT_EQ(ev["circle"]["tp"], 1);
  EXPECT_EQ(ev["circle"]["recall"], 1.0);
  EXPECT_EQ(ev["triangle"]["gt"], 0);
  EXPECT_TRUE(ev["triangle"]["recall"].is_null());
  EXPECT_EQ(ev["overall"]["recall"], 1.0);
}

TEST(Detect, GaFindsTheDrawnProhibitorySign) {
  const json ev = evaluate("eval_ga", "ga", 2);
  ASSERT_FALSE(ev.is_null());
  EXPECT_EQ(ev["circle"]["tp"], 1);
  EXPECT_EQ(ev["circle"]["recall"], 1.0);
}

TEST(Detect, DetectionOnAnOtherClassIsDontCare) {
  // The same red ring labelled as no entry (17): not a target, so neither TP nor FP.
  const json ev = evaluate("eval_other", "peer", 17);
  ASSERT_FALSE(ev.is_null());
  EXPECT_EQ(ev["circle"]["gt"], 0);
  EXPECT_EQ(ev["other_signs"], 1);
  EXPECT_GE(ev["circle"]["dont_care"], 1);
  EXPECT_EQ(ev["circle"]["fp"], 0);
  // Labelled as a danger triangle (11): the circle detection does not match it.
  const json tri = evaluate("eval_wrong_shape", "peer", 11);
  ASSERT_FALSE(tri.is_null());
  EXPECT_EQ(tri["triangle"]["gt"], 1);
  EXPECT_EQ(tri["triangle"]["tp"], 0);
  EXPECT_EQ(tri["triangle"]["fn"], 1);
  EXPECT_EQ(tri["circle"]["fp"], 0);
}

// Regression floor on real photos: about 10% under what the GA measured when it was set
// (overall recall 0.531, precision 0.860 on GTSDB 00800-00899; docs/results.md).
TEST(Detect, GtsdbDevRecallAndPrecisionHold) {
  const fs::path data = fs::path(ADES_SHARED_DATA) / "gtsdb-dev";
  if (!fs::exists(data / "gt.txt")) GTEST_SKIP() << "no " << data << " (ADES_SHARED_DATA)";
  const fs::path d = freshDir("gtsdb");
  const Result r = runCli("detect " + q(data / "images") + " --gt " + q(data / "gt.txt") +
                          " -q --out " + q(d / "out"));
  ASSERT_EQ(r.code, 0) << r.output;
  const json ev = readJson(d / "out" / "summary.json")["evaluation"];
  EXPECT_EQ(ev["overall"]["gt"], 81);  // 52 circle and 29 triangle targets of the 119 signs
  EXPECT_GE(ev["overall"]["recall"].get<double>(), 0.47);
  EXPECT_GE(ev["overall"]["precision"].get<double>(), 0.77);
}

// --- Lanes ------------------------------------------------------------------------------------

// A 960x540 road: grey asphalt, two solid white boundaries converging toward the horizon as a
// forward camera sees them. Left from (kLeftBottom, 539) to (kLeftTop, 300), right from
// (kRightBottom, 539) to (kRightTop, 300).
constexpr double kLeftBottom = 190, kLeftTop = 430, kRightBottom = 830, kRightTop = 540;

double laneX(double bottom, double top, double v) {
  return bottom + (top - bottom) * (539.0 - v) / (539.0 - 300.0);
}

cv::Mat drawnRoad() {
  cv::Mat img(540, 960, CV_8UC3, cv::Scalar(95, 98, 100));
  cv::Mat noise(img.size(), CV_8UC3);
  cv::randn(noise, cv::Scalar::all(0), cv::Scalar::all(6));
  img += noise;
  cv::rectangle(img, {0, 0}, {959, 299}, cv::Scalar(200, 170, 120), cv::FILLED);  // sky
  for (const auto& [b, t] : {std::pair{kLeftBottom, kLeftTop}, {kRightBottom, kRightTop}})
    cv::line(img, {int(b), 539}, {int(t), 300}, cv::Scalar(235, 235, 235), 10, cv::LINE_AA);
  return img;
}

// TuSimple rows of a 540 px high input: every round(10 * 540 / 720) = 8 px from 532 up to the
// top of the lane ROI, the bottom round(116 * 540 / 288) = 218 rows (322).
std::vector<int> rows540() {
  std::vector<int> r;
  for (int v = 324; v <= 532; v += 8) r.push_back(v);
  return r;
}

// A TuSimple label line for the drawn road, both lanes shifted by dx px, on the given rows.
std::string roadLabel(const std::string& raw_file, double dx,
                      const std::vector<int>& rows = rows540()) {
  json lanes = json::array();
  for (const auto& [b, t] : {std::pair{kLeftBottom, kLeftTop}, {kRightBottom, kRightTop}}) {
    json xs = json::array();
    for (int v : rows) xs.push_back(int(std::lround(laneX(b, t, v) + dx)));
    lanes.push_back(xs);
  }
  return json{{"lanes", lanes}, {"h_samples", rows}, {"raw_file", raw_file}}.dump() + "\n";
}

std::vector<json> readJsonLines(const fs::path& p) {
  std::ifstream f(p);
  std::vector<json> out;
  std::string line;
  while (std::getline(f, line))
    if (!line.empty()) out.push_back(json::parse(line));
  return out;
}

TEST(DetectLanes, DrawnRoadGivesTwoLanesNearTheDrawnLines) {
  const fs::path d = freshDir("lanes_drawn");
  fs::create_directories(d / "in");
  ASSERT_TRUE(cv::imwrite((d / "in" / "road.png").string(), drawnRoad()));
  const Result r =
      runCli("detect " + q(d / "in") + " --methods peer --annotate -q --out " + q(d / "out"));
  ASSERT_EQ(r.code, 0) << r.output;
  const std::vector<json> lines = readJsonLines(d / "out" / "lanes.tusimple.jsonl");
  ASSERT_EQ(lines.size(), 1u);
  const json& e = lines[0];
  EXPECT_EQ(e["raw_file"], "road.png");
  EXPECT_EQ(e["h_samples"].get<std::vector<int>>(), rows540());
  EXPECT_TRUE(e["run_time"].is_number());
  ASSERT_EQ(e["lanes"].size(), 2u) << e.dump();
  // Each drawn boundary has a predicted lane within 15 px on most rows where it is present.
  for (const auto& [b, t] : {std::pair{kLeftBottom, kLeftTop}, {kRightBottom, kRightTop}}) {
    int best = 0;
    for (const json& lane : e["lanes"]) {
      int near = 0;
      for (size_t k = 0; k < rows540().size(); ++k) {
        const int x = lane[k].get<int>();
        if (x >= 0 && std::abs(x - laneX(b, t, rows540()[k])) <= 15) ++near;
      }
      best = std::max(best, near);
    }
    EXPECT_GE(best, int(rows540().size() * 3 / 4)) << "lane from x " << b << ": " << e.dump();
  }
  const json sum = readJson(d / "out" / "summary.json");
  ASSERT_TRUE(sum.contains("lanes"));
  EXPECT_EQ(sum["lanes"]["lanes"], 2);
  EXPECT_TRUE(sum["lanes"]["ms_per_frame"].contains("median"));
  EXPECT_FALSE(sum["lanes"].contains("evaluation"));
  EXPECT_TRUE(fs::exists(d / "out" / "annotated" / "road.png"));
}

TEST(DetectLanes, LabelsOnTheDrawnLinesScoreHighShiftedOnesLow) {
  const fs::path d = freshDir("lanes_gt");
  ASSERT_TRUE(cv::imwrite((d / "road.png").string(), drawnRoad()));
  writeText(d / "right.jsonl", roadLabel("some/folder/road.png", 0.0));
  writeText(d / "shifted.jsonl", roadLabel("road.png", 100.0));
  // Other rows than ours (TuSimple's 720 px rows scaled by 0.75, every 7.5 px rounded): the
  // prediction is re-sampled on them.
  std::vector<int> rows;
  for (int k = 0; k < 28; ++k) rows.push_back(int(std::lround(330 + 7.5 * k)));
  writeText(d / "resampled.jsonl", roadLabel("road.png", 0.0, rows));
  for (const char* f : {"right", "resampled", "shifted"}) {
    const fs::path out = d / (std::string("out_") + f);
    const Result r = runCli("detect " + q(d / "road.png") + " --methods peer --lane-gt " +
                            q(d / (std::string(f) + ".jsonl")) + " -q --out " + q(out));
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("TuSimple accuracy"), std::string::npos) << r.output;
    const json ev = readJson(out / "summary.json")["lanes"]["evaluation"];
    EXPECT_EQ(ev["frames"], 1);
    EXPECT_EQ(ev["frames_missing"], 0);
    const double acc = ev["tusimple"]["accuracy"].get<double>();
    const double f1 = ev["culane"]["f1"].get<double>();
    for (const char* k : {"accuracy", "fp", "fn"}) EXPECT_TRUE(ev["tusimple"].contains(k)) << k;
    for (const char* k : {"precision", "recall", "f1"}) EXPECT_TRUE(ev["culane"].contains(k)) << k;
    if (std::string(f) != "shifted") {
      EXPECT_GE(acc, 0.9) << ev.dump();
      EXPECT_GE(f1, 0.9) << ev.dump();
    } else {
      EXPECT_LT(acc, 0.5) << ev.dump();
      EXPECT_LT(f1, 0.5) << ev.dump();
    }
  }
}

TEST(DetectLanes, LabelledFrameNotReadCountsAsMissing) {
  const fs::path d = freshDir("lanes_missing");
  ASSERT_TRUE(cv::imwrite((d / "road.png").string(), drawnRoad()));
  writeText(d / "gt.jsonl", roadLabel("road.png", 0.0) + roadLabel("elsewhere.png", 0.0));
  const Result r = runCli("detect " + q(d / "road.png") + " --methods peer --lane-gt " +
                          q(d / "gt.jsonl") + " -q --out " + q(d / "out"));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("elsewhere.png"), std::string::npos) << r.output;  // the warning
  const json ev = readJson(d / "out" / "summary.json")["lanes"]["evaluation"];
  EXPECT_EQ(ev["frames"], 2);
  EXPECT_EQ(ev["frames_missing"], 1);
  EXPECT_LE(ev["tusimple"]["accuracy"].get<double>(), 0.5);
}

TEST(DetectLanes, MalformedLabelFileExits2NamingFileAndLine) {
  const fs::path d = freshDir("lanes_bad_gt");
  ASSERT_TRUE(cv::imwrite((d / "road.png").string(), drawnRoad()));
  writeText(d / "gt.jsonl", roadLabel("road.png", 0.0) +
                                R"({"lanes": [[1, 2]], "h_samples": [324], )" +
                                R"("raw_file": "b.png"})" + "\n");
  const Result r = runCli("detect " + q(d / "road.png") + " --methods peer --lane-gt " +
                          q(d / "gt.jsonl") + " --out " + q(d / "out"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("gt.jsonl:2:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("lanes[0]"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d / "out"));

  writeText(d / "gt.jsonl", "\n{not json\n");
  const Result r2 = runCli("detect " + q(d / "road.png") + " --methods peer --lane-gt " +
                           q(d / "gt.jsonl") + " --out " + q(d / "out"));
  EXPECT_EQ(r2.code, 2) << r2.output;
  EXPECT_NE(r2.output.find("gt.jsonl:2:"), std::string::npos) << r2.output;
}

TEST(DetectLanes, VideoFramesAreTrackedOneLinePerFrame) {
  const fs::path d = freshDir("lanes_video");
  cv::VideoWriter w((d / "road.avi").string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10,
                    cv::Size(960, 540));
  ASSERT_TRUE(w.isOpened()) << "no MJPG writer";
  const cv::Mat road = drawnRoad();
  for (int k = 0; k < 5; ++k) w.write(road);
  w.release();
  const Result r =
      runCli("detect " + q(d / "road.avi") + " --methods peer -q --out " + q(d / "out"));
  ASSERT_EQ(r.code, 0) << r.output;
  const std::vector<json> lines = readJsonLines(d / "out" / "lanes.tusimple.jsonl");
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_EQ(lines[3]["raw_file"], "road.avi#3");
  EXPECT_EQ(lines.back()["lanes"].size(), 2u) << lines.back().dump();  // tracks confirmed
  EXPECT_EQ(readJson(d / "out" / "summary.json")["lanes"]["tracker"], "hmm");
}

// Regression floor on the six hand-labelled Udacity frames (data/udacity_lanes/README.md):
// 0.1 under what the robust MHT measured when the labels were made (TuSimple accuracy 1.000,
// 0.975 with a later lane detector; CULane F1 0.800: 6 extra lanes over the six frames).
TEST(DetectLanes, UdacityHandLabelsHold) {
  const fs::path data = fs::path(ADES_SHARED_DATA) / "udacity-lanes";
  // ADES_TEST_DATA_DIR is tests/harness/data of the source tree.
  const fs::path source = fs::path(ADES_TEST_DATA_DIR).parent_path().parent_path().parent_path();
  const fs::path labels = source / "data" / "udacity_lanes" / "labels.jsonl";
  if (!fs::exists(data / "solidWhiteCurve.jpg"))
    GTEST_SKIP() << "no " << data << " (ADES_SHARED_DATA)";
  ASSERT_TRUE(fs::exists(labels)) << labels;
  const fs::path d = freshDir("udacity");
  const Result r =
      runCli("detect " + q(data) + " --lane-gt " + q(labels) + " -q --out " + q(d / "out"));
  ASSERT_EQ(r.code, 0) << r.output;
  const json ev = readJson(d / "out" / "summary.json")["lanes"]["evaluation"];
  EXPECT_EQ(ev["frames"], 6);
  EXPECT_EQ(ev["frames_missing"], 0);
  EXPECT_GE(ev["tusimple"]["accuracy"].get<double>(), kUdacityAccuracyFloor) << ev.dump();
  EXPECT_GE(ev["culane"]["f1"].get<double>(), kUdacityF1Floor) << ev.dump();
}

// A lane method and a sign detector named together both run; the summary names them.
TEST(DetectLanes, MethodsNameTheLaneMethodAndTheSignDetector) {
  const fs::path d = freshDir("methods_mht_peer");
  fs::create_directories(d / "in");
  ASSERT_TRUE(
      cv::imwrite((d / "in" / "sign.png").string(), drawnSign({480, 320}, kCentre, kRadius)));
  ASSERT_TRUE(cv::imwrite((d / "in" / "road.png").string(), drawnRoad()));
  const Result r = runCli("detect " + q(d / "in") + " --methods mht,peer -q --out " + q(d / "out"));
  ASSERT_EQ(r.code, 0) << r.output;
  const json sum = readJson(d / "out" / "summary.json");
  EXPECT_EQ(sum["detector"], "peer");
  EXPECT_EQ(sum["methods"], json::array({"mht", "peer"}));
  EXPECT_EQ(sum["lanes"]["method"], "mht");
  EXPECT_TRUE(sum["lanes"]["tracker"].is_null());  // an untracked method
  const json signs = readJson(d / "out" / "signs.json");
  ASSERT_EQ(signs.size(), 2u);
  EXPECT_EQ(signs[1]["file"], "sign.png");
  EXPECT_FALSE(signs[1]["signs"].empty()) << "the peer detector misses the drawn sign";
  const std::vector<json> lines = readJsonLines(d / "out" / "lanes.tusimple.jsonl");
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0]["raw_file"], "road.png");
  EXPECT_GE(lines[0]["lanes"].size(), 2u) << lines[0].dump();  // the drawn boundaries

  // Without a sign detector in the list the GA runs; without a lane method the shipped one.
  const Result ga = runCli("detect " + q(d / "in") + " --methods mht -q --out " + q(d / "ga"));
  ASSERT_EQ(ga.code, 0) << ga.output;
  EXPECT_EQ(readJson(d / "ga" / "summary.json")["methods"], json::array({"mht", "ga"}));
  const Result shipped =
      runCli("detect " + q(d / "in") + " --methods peer -q --out " + q(d / "shipped"));
  ASSERT_EQ(shipped.code, 0) << shipped.output;
  EXPECT_EQ(readJson(d / "shipped" / "summary.json")["methods"],
            json::array({"mht_robust_hmm", "peer"}));
}

}  // namespace
