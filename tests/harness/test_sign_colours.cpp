// Sign rim colours: the rim mask on drawn signs of known colours, the circular median, the
// real-set readers and their errors, the CSV / JSON outputs and the CLI's exit codes.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "ades/harness/input_error.hpp"
#include "cli_runner.hpp"
#include "sign_colours.hpp"

namespace fs = std::filesystem;
using namespace ades::harness;

namespace {

// BGR (60, 36, 180): hue -10 degrees, saturation 0.8, value 180 / 255; Eq. 4.1 marks it.
const cv::Scalar kRim(60, 36, 180);
// BGR (50, 60, 200): hue 4 degrees, saturation 0.75, value 200 / 255.
const cv::Scalar kRim2(50, 60, 200);
// A dark, bluish red Eq. 4.1 does not mark at 1.25: 60 < 1.25 * 50.
const cv::Scalar kDarkRim(50, 45, 60);

fs::path freshDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("ades_test_sign_colours_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void writeText(const fs::path& p, const std::string& s) {
  std::ofstream f(p);
  f << s;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

/// A red-rimmed white disc filling `box` on grey: the rim from 0.75 to 1.0 of the radius.
void drawCircleSign(cv::Mat& img, const cv::Rect& box, const cv::Scalar& rim) {
  const cv::Point c(box.x + box.width / 2, box.y + box.height / 2);
  cv::circle(img, c, box.width / 2, rim, cv::FILLED, cv::LINE_8);
  cv::circle(img, c, static_cast<int>(box.width / 2 * 0.75), cv::Scalar(255, 255, 255), cv::FILLED);
}

/// A red-bordered white triangle filling `box` (vertex up, or down): border 0.1 of the side.
void drawTriangleSign(cv::Mat& img, const cv::Rect& box, const cv::Scalar& rim, bool down) {
  auto pts = [&](double shrink) {
    // The triangle about its centroid, scaled by `shrink`.
    const double h = box.height;
    std::vector<cv::Point2d> v = {{box.x + box.width / 2.0, box.y + 0.0},
                                  {box.x + 0.0, box.y + h},
                                  {box.x + double(box.width), box.y + h}};
    if (down)
      for (auto& p : v) p.y = 2 * box.y + h - p.y;
    const cv::Point2d g = (v[0] + v[1] + v[2]) / 3.0;
    std::vector<cv::Point> out;
    for (auto& p : v) out.emplace_back(cv::Point2d(g + shrink * (p - g)));
    return out;
  };
  const double inradius = box.width / (2 * std::sqrt(3.0));
  cv::fillConvexPoly(img, pts(1.0), rim);
  cv::fillConvexPoly(img, pts((inradius - 0.1 * box.width) / inradius), cv::Scalar(255, 255, 255));
}

SourceColours source(const std::string& name, const std::vector<double>& vals) {
  SourceColours s{name, {}};
  for (size_t i = 0; i < vals.size(); ++i) {
    SignColourRow r{name, "f" + std::to_string(i), "1", RimShape::kCircle, 40.0 + i, {}};
    r.stats.hue_med_deg = -5.0 + i;
    r.stats.sat_med = 0.5;
    r.stats.val_med = vals[i];
    r.stats.n_px = 4;
    r.stats.red41_share = i % 2 ? 1.0 : 0.0;
    r.stats.hue_deg = {-5.0f, 0.0f, 5.0f, 10.0f};
    r.stats.sat = {0.5f, 0.5f, 0.6f, 0.7f};
    r.stats.val = {float(vals[i]), 0.2f, 0.3f, 0.4f};
    s.rows.push_back(r);
  }
  return s;
}

}  // namespace

TEST(SignColours, CircularMedianWrapsAroundRed) {
  EXPECT_NEAR(circularMedianDeg({350, 355, 5, 10, 2}), 2.0, 1e-9);
  EXPECT_NEAR(circularMedianDeg({170, 175, -175, -170, 180}), -180.0, 1e-9);
  EXPECT_NEAR(circularMedianDeg({-10, -10, -10}), -10.0, 1e-9);
  EXPECT_EQ(circularMedianDeg({}), 0.0);
}

TEST(SignColours, CircleRimHasItsDrawnColourAndArea) {
  cv::Mat img(240, 240, CV_8UC3, cv::Scalar(120, 130, 110));
  const cv::Rect box(20, 20, 200, 200);
  drawCircleSign(img, box, kRim);
  const auto px = rimPixels(box, RimShape::kCircle, img.size());
  const double area = M_PI * (0.98 * 0.98 - 0.8 * 0.8) * 100 * 100;
  EXPECT_NEAR(double(px.size()), area, 0.02 * area);
  const RimStats s = measureRim(img, px, 1.25);
  EXPECT_NEAR(s.hue_med_deg, -10.0, 1e-4);
  EXPECT_NEAR(s.sat_med, 0.8, 1e-6);
  EXPECT_NEAR(s.val_med, 180.0 / 255.0, 1e-6);
  EXPECT_EQ(s.n_px, long(px.size()));
  EXPECT_DOUBLE_EQ(s.red41_share, 1.0);
  EXPECT_DOUBLE_EQ(s.red41_fixed_share, 1.0);
  // The mask leaves out the white inside and the grey outside: a wider ring would not.
  RimMaskParams wide;
  wide.ring_inner = 0.2;  // more white inside than red rim
  EXPECT_GT(measureRim(img, rimPixels(box, RimShape::kCircle, img.size(), wide), 1.25).val_med,
            0.9);
}

TEST(SignColours, TriangleRimsUpAndDownHaveTheirDrawnColour) {
  for (const bool down : {false, true}) {
    cv::Mat img(220, 260, CV_8UC3, cv::Scalar(120, 130, 110));
    const cv::Rect box(30, 20, 200, static_cast<int>(std::round(200 * std::sqrt(3.0) / 2)));
    drawTriangleSign(img, box, kRim2, down);
    const RimShape shape = down ? RimShape::kInvertedTriangle : RimShape::kTriangle;
    const auto px = rimPixels(box, shape, img.size());
    // The band 0.015..0.08 of the side inside the edges: the difference of two triangles of
    // inradius r - 3 px and r - 16 px (area 3 sqrt(3) rho^2).
    const double r = 200 / (2 * std::sqrt(3.0));
    const double area = 3 * std::sqrt(3.0) * ((r - 3) * (r - 3) - (r - 16) * (r - 16));
    EXPECT_NEAR(double(px.size()), area, 0.02 * area);
    const RimStats s = measureRim(img, px, 1.25);
    EXPECT_NEAR(s.hue_med_deg, 4.0, 1e-4) << down;
    EXPECT_NEAR(s.sat_med, 0.75, 1e-6) << down;
    EXPECT_NEAR(s.val_med, 200.0 / 255.0, 1e-6) << down;
    // The wrong orientation's band lies mostly on white and grey: the colour is off.
    const RimShape wrong = down ? RimShape::kTriangle : RimShape::kInvertedTriangle;
    const double val = measureRim(img, rimPixels(box, wrong, img.size()), 1.25).val_med;
    EXPECT_GT(std::abs(val - 200.0 / 255.0), 0.2) << down;
  }
}

TEST(SignColours, Eq41ShareFollowsAlphaAndTheKeepMask) {
  cv::Mat img(120, 120, CV_8UC3, cv::Scalar(120, 130, 110));
  const cv::Rect box(10, 10, 100, 100);
  drawCircleSign(img, box, kDarkRim);
  const auto px = rimPixels(box, RimShape::kCircle, img.size());
  EXPECT_DOUBLE_EQ(measureRim(img, px, 1.25).red41_share, 0.0);
  EXPECT_DOUBLE_EQ(measureRim(img, px, 1.1).red41_share, 1.0);  // 60 > 1.1 * 50
  cv::Mat keep(img.size(), CV_8UC1, cv::Scalar(0));
  keep(cv::Rect(0, 0, 60, 120)).setTo(255);  // only the left half counts
  const RimStats half = measureRim(img, px, 1.25, keep);
  EXPECT_NEAR(double(half.n_px), px.size() / 2.0, 0.05 * px.size());
}

TEST(SignColours, RedRimClassesAndShapes) {
  RimShape s{};
  EXPECT_TRUE(redRimClass(2, s));
  EXPECT_EQ(s, RimShape::kCircle);
  EXPECT_TRUE(redRimClass(25, s));
  EXPECT_EQ(s, RimShape::kTriangle);
  EXPECT_TRUE(redRimClass(13, s));
  EXPECT_EQ(s, RimShape::kInvertedTriangle);
  for (const int red_face : {6, 12, 14, 17, 33, 38}) EXPECT_FALSE(redRimClass(red_face, s));
}

TEST(SignColours, GtsdbSignsAreMeasuredFromGtTxt) {
  const fs::path d = freshDir("gtsdb");
  fs::create_directories(d / "images");
  cv::Mat img(300, 400, CV_8UC3, cv::Scalar(120, 130, 110));
  drawCircleSign(img, cv::Rect(20, 20, 100, 100), kRim);
  drawTriangleSign(img, cv::Rect(200, 50, 120, 104), kRim2, false);
  cv::imwrite((d / "images" / "00001.png").string(), img);
  // gt.txt names .ppm files (the original set); right / bottom are inclusive. A 20 px sign and
  // a mandatory disc (38) are left out.
  writeText(d / "gt.txt",
            "00001.ppm;20;20;119;119;1\n00001.ppm;200;50;319;153;25\n"
            "00001.ppm;0;0;19;19;2\n00001.ppm;150;200;199;249;38\n");
  const SourceColours s = measureGtsdb(d.string(), 32);
  ASSERT_EQ(s.rows.size(), 2u);
  EXPECT_EQ(s.rows[0].cls, "1");
  EXPECT_EQ(s.rows[0].file, "00001.png");
  EXPECT_DOUBLE_EQ(s.rows[0].width_px, 100.0);
  EXPECT_NEAR(s.rows[0].stats.hue_med_deg, -10.0, 1e-4);
  EXPECT_NEAR(s.rows[0].stats.sat_med, 0.8, 1e-6);
  EXPECT_EQ(s.rows[1].shape, RimShape::kTriangle);
  EXPECT_NEAR(s.rows[1].stats.hue_med_deg, 4.0, 1.0);
  EXPECT_NEAR(s.rows[1].stats.val_med, 200.0 / 255.0, 0.02);
}

TEST(SignColours, GtsdbBadInputNamesTheFileAndLine) {
  const fs::path d = freshDir("gtsdb_bad");
  fs::create_directories(d / "images");
  EXPECT_THROW(measureGtsdb(d.string(), 32), InputError);  // no gt.txt
  writeText(d / "gt.txt", "00001.ppm;20;20;119;119;1\n00001.ppm;20;x;119;119;1\n");
  try {
    measureGtsdb(d.string(), 32);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("gt.txt:2: "), std::string::npos) << e.what();
  }
  writeText(d / "gt.txt", "00001.ppm;20;20;119;119;1\n");  // no such image
  EXPECT_THROW(measureGtsdb(d.string(), 32), InputError);
}

TEST(SignColours, GtsrbCropsLessTheirMargin) {
  const fs::path d = freshDir("gtsrb");
  fs::create_directories(d / "images" / "30_kmh");
  fs::create_directories(d / "images" / "stop");
  // A 120 px crop: the sign is 100 px with 10 px margins (10% of the sign).
  cv::Mat crop(120, 120, CV_8UC3, cv::Scalar(120, 130, 110));
  drawCircleSign(crop, cv::Rect(10, 10, 100, 100), kRim);
  cv::imwrite((d / "images" / "30_kmh" / "00000_00010.ppm").string(), crop);
  cv::imwrite((d / "images" / "stop" / "00000_00010.ppm").string(), crop);
  writeText(d / "classes.csv",
            "class_id;folder;name;images\n1;30_kmh;speed limit 30;1\n"
            "14;stop;stop;1\n");
  const SourceColours s = measureGtsrb(d.string());
  ASSERT_EQ(s.rows.size(), 1u);  // stop has a red face, not a rim
  EXPECT_DOUBLE_EQ(s.rows[0].width_px, 100.0);
  EXPECT_NEAR(s.rows[0].stats.hue_med_deg, -10.0, 1e-4);
  EXPECT_NEAR(s.rows[0].stats.val_med, 180.0 / 255.0, 1e-6);
  writeText(d / "classes.csv", "class_id;folder;name;images\n1;30_kmh;speed limit 30\n");
  try {
    measureGtsrb(d.string());
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("classes.csv:2: "), std::string::npos) << e.what();
  }
}

TEST(SignColours, CsvJsonAndChartsAreWritten) {
  const fs::path d = freshDir("outputs");
  const std::vector<SourceColours> sources = {
      source("gtsdb", {0.1, 0.2, 0.3, 0.4, 0.5}), source("straight_day", {0.8}), {"empty", {}}};
  std::ostringstream table;
  writeSignColours(sources, d, "gnuplot", table);
  const std::string csv = slurp(d / "sign_colours.csv");
  std::istringstream lines(csv);
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line,
            "source,file,class,width_px,hue_med_deg,sat_med,val_med,n_px,shape,red41_share,"
            "red41_fixed_share");
  std::getline(lines, line);
  EXPECT_EQ(line, "gtsdb,f0,1,40.0,-5.0,0.5000,0.1000,4,circle,0.0000,0.0000");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 7);
  const auto j = nlohmann::json::parse(slurp(d / "sign_colours.json"));
  const auto& g = j["sources"]["gtsdb"];
  EXPECT_EQ(g["signs"], 5);
  EXPECT_EQ(g["by_shape"]["circle"], 5);
  EXPECT_NEAR(g["quantiles"]["val_med"]["p50"].get<double>(), 0.3, 1e-9);
  EXPECT_NEAR(g["quantiles"]["val_med"]["p5"].get<double>(), 0.12, 1e-9);
  EXPECT_NEAR(g["quantiles"]["val_med"]["p95"].get<double>(), 0.48, 1e-9);
  EXPECT_NEAR(g["quantiles"]["hue_med_deg"]["p25"].get<double>(), -4.0, 1e-9);
  EXPECT_NEAR(g["red41_share_mean"].get<double>(), 0.4, 1e-9);
  EXPECT_EQ(j["sources"]["straight_day"]["signs"], 1);
  EXPECT_TRUE(j["sources"]["empty"]["quantiles"]["val_med"].is_null());
  for (const char* c : {"hue", "sat", "val"})
    for (const char* ext : {".png", ".svg"})
      EXPECT_TRUE(fs::exists(d / (std::string("sign_colours_") + c + ext))) << c << ext;
  EXPECT_NE(table.str().find("gtsdb"), std::string::npos);
}

TEST(SignColours, CliBadInputExitsTwoAndWritesNothing) {
  const fs::path d = freshDir("cli");
  fs::create_directories(d / "gtsdb" / "images");
  const std::string out = (d / "out").string();
  auto r = ades_test::runCli("bench sign-colours --gtsdb " + (d / "gtsdb").string() +
                             " --gtsrb none --scenarios none -q --out " + out);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("gt.txt"), std::string::npos) << r.output;
  writeText(d / "gtsdb" / "gt.txt", "00001.ppm;1;2;3\n");
  r = ades_test::runCli("bench sign-colours --gtsdb " + (d / "gtsdb").string() +
                        " --gtsrb none --scenarios none -q --out " + out);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("gt.txt:1: "), std::string::npos) << r.output;
  r = ades_test::runCli("bench sign-colours --gtsdb none --gtsrb none --scenarios none --out " +
                        out);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST(SignColours, CliWritesTheOutputsOfARealSet) {
  const fs::path d = freshDir("cli_ok");
  fs::create_directories(d / "gtsdb" / "images");
  cv::Mat img(300, 400, CV_8UC3, cv::Scalar(120, 130, 110));
  drawCircleSign(img, cv::Rect(20, 20, 100, 100), kRim);
  cv::imwrite((d / "gtsdb" / "images" / "00001.jpg").string(), img);
  writeText(d / "gtsdb" / "gt.txt", "00001.ppm;20;20;119;119;1\n");
  const auto r =
      ades_test::runCli("bench sign-colours --gtsdb " + (d / "gtsdb").string() +
                        " --gtsrb none --scenarios none -q --out " + (d / "out").string());
  ASSERT_EQ(r.code, 0) << r.output;
  const auto j = nlohmann::json::parse(slurp(d / "out" / "sign_colours.json"));
  EXPECT_EQ(j["sources"]["gtsdb"]["signs"], 1);
  EXPECT_NEAR(j["sources"]["gtsdb"]["quantiles"]["sat_med"]["p50"].get<double>(), 0.8, 0.03);
  EXPECT_TRUE(fs::exists(d / "out" / "sign_colours_val.png"));
}
