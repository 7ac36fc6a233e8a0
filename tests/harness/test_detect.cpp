// `ades detect` as a user meets it: inputs (folders, images, videos, bad files), the JSON it
// writes, exit codes and the GTSDB evaluation.
//
// Tests named *Ga* need the thesis' GA detector (pipeline/src/sign_detection.cpp); the others
// use the peer detector so that they check the command's input handling on their own.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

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
const int kRadius = 40;

// gt.txt line for the drawn sign.
std::string gtLine(const std::string& file, int class_id) {
  return file + ";" + std::to_string(kCentre.x - kRadius) + ";" +
         std::to_string(kCentre.y - kRadius) + ";" + std::to_string(kCentre.x + kRadius) + ";" +
         std::to_string(kCentre.y + kRadius) + ";" + std::to_string(class_id) + "\n";
}

TEST(Detect, HelpExplainsInputsOutputsAndExitCodes) {
  const Result r = runCli("detect --help");
  EXPECT_EQ(r.code, 0);
  for (const char* s : {"signs.json", "summary.json", "--gt", "--annotate", "--detector", "folder",
                        "video", "Exit codes"})
    EXPECT_NE(r.output.find(s), std::string::npos) << s << "\n" << r.output;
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
  const Result r = runCli("detect " + q(d / "in") + " --detector peer -q --out " + q(d / "out"));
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
  const Result r = runCli("detect " + q(d / "in") + " --detector peer --out " + q(d / "out"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("no readable image"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d / "out" / "signs.json"));
  EXPECT_FALSE(fs::exists(d / "out" / "summary.json"));
}

TEST(Detect, BadGtLineExits2NamingFileLineAndField) {
  const fs::path d = freshDir("bad_gt");
  ASSERT_TRUE(cv::imwrite((d / "a.png").string(), drawnSign({480, 320}, kCentre, kRadius)));
  writeText(d / "gt.txt", gtLine("a.png", 2) + "a.png;1;2;abc;4;1\n");
  const Result r = runCli("detect " + q(d / "a.png") + " --detector peer --gt " + q(d / "gt.txt") +
                          " --out " + q(d / "out"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("gt.txt:2:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("'right'"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d / "out"));

  writeText(d / "gt.txt", gtLine("a.png", 2) + "\n" + "a.png;1;2;3\n");
  const Result r2 = runCli("detect " + q(d / "a.png") + " --detector peer --gt " + q(d / "gt.txt") +
                           " --out " + q(d / "out"));
  EXPECT_EQ(r2.code, 2) << r2.output;
  EXPECT_NE(r2.output.find("gt.txt:3:"), std::string::npos) << r2.output;
}

TEST(Detect, SchemaFieldsArePresent) {
  const fs::path d = freshDir("schema");
  ASSERT_TRUE(cv::imwrite((d / "sign.png").string(), drawnSign({480, 320}, kCentre, kRadius)));
  const Result r = runCli("detect " + q(d / "sign.png") + " --detector peer --annotate -q --out " +
                          q(d / "out"));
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
  const Result r =
      runCli("detect " + q(v) + " --detector peer --annotate -q --out " + q(d / "out"));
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
      runCli("detect " + q(v) + " --detector peer --frames 3 -q --out " + q(d / "out3"));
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
      runCli("detect " + q(d / "cut.avi") + " --detector peer -q --out " + q(d / "out"));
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
  const Result r = runCli("detect " + q(v) + " --detector peer --gt " + q(d / "gt.txt") +
                          " --out " + q(d / "out"));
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
  const Result r = runCli("detect " + q(d / "in") + " --detector " + detector + " --gt " +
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
// (overall recall 0.531, precision 0.860 on GTSDB 00800-00899; README, "Measured figures").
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

}  // namespace
