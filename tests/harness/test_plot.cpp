// The gnuplot charts: a PNG and an SVG appear and are valid; a missing or failing gnuplot is
// a PlotError that says why; nothing half-written is left.
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "plot.hpp"

namespace fs = std::filesystem;
using namespace ades::harness;

namespace {

fs::path freshDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("ades_test_plot_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

void expectValidCharts(const fs::path& stem, int width, int height) {
  const fs::path png = stem.string() + ".png", svg = stem.string() + ".svg";
  ASSERT_TRUE(fs::exists(png));
  ASSERT_TRUE(fs::exists(svg));
  EXPECT_EQ(slurp(png).substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  const cv::Mat img = cv::imread(png.string());
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, width);
  EXPECT_EQ(img.rows, height);
  const std::string s = slurp(svg);
  EXPECT_NE(s.find("<svg"), std::string::npos);
  EXPECT_NE(s.find("</svg>"), std::string::npos);
  for (const auto& e : fs::directory_iterator(stem.parent_path()))
    EXPECT_EQ(e.path().string().find(".partial"), std::string::npos) << e.path();
}

HistogramChart twoSeries() {
  HistogramChart c;
  c.style.title = "it's a title with 'quotes' and $dollars";
  c.style.x_label = "value";
  c.style.y_label = "share";
  c.lo = 0;
  c.hi = 1;
  c.bins = 10;
  c.series.push_back({"first_series", {0.05, 0.15, 0.15, 0.95}, {}});
  c.series.push_back({"second's", {0.5, 0.55, 2.0}, {1.0, 3.0, 4.0}});
  return c;
}

}  // namespace

TEST(Plot, NormalisedHistogramSharesOfTheWholeWeight) {
  const HistogramSeries s{"s", {0.05, 0.15, 0.15, 0.95, 1.5}, {}};
  const auto h = normalisedHistogram(s, 0.0, 1.0, 10);
  ASSERT_EQ(h.size(), 10u);
  EXPECT_DOUBLE_EQ(h[0], 0.2);
  EXPECT_DOUBLE_EQ(h[1], 0.4);
  EXPECT_DOUBLE_EQ(h[9], 0.2);  // 1.5 lies outside: counts toward the total only
  const HistogramSeries w{"w", {0.5, 0.55}, {1.0, 3.0}};
  EXPECT_DOUBLE_EQ(normalisedHistogram(w, 0.0, 1.0, 10)[5], 1.0);
  EXPECT_DOUBLE_EQ(normalisedHistogram(w, 0.0, 1.0, 2)[1], 1.0);
}

TEST(Plot, HistogramsWritePngAndSvg) {
  const fs::path d = freshDir("hist");
  HistogramChart c = twoSeries();
  c.style.width_px = 640;
  c.style.height_px = 400;
  plotHistograms(c, d / "chart");
  expectValidCharts(d / "chart", 640, 400);
}

TEST(Plot, BandsWritePngAndSvg) {
  const fs::path d = freshDir("bands");
  BandChart c;
  c.style.title = "sweep";
  c.log_x = true;
  c.series.push_back({"a", {1, 10, 100}, {0.2, 0.5, 0.9}, {0.1, 0.4, 0.85}, {0.3, 0.6, 0.95}});
  c.series.push_back({"b_2", {1, 10, 100}, {0.1, 0.3, 0.4}, {0.0, 0.2, 0.3}, {0.2, 0.4, 0.5}});
  plotBands(c, d / "bands");
  expectValidCharts(d / "bands", 900, 540);
}

TEST(Plot, MissingGnuplotIsAPlotErrorNamingIt) {
  const fs::path d = freshDir("missing");
  HistogramChart c = twoSeries();
  c.style.gnuplot = "/nonexistent/bin/gnuplot";
  try {
    plotHistograms(c, d / "chart");
    FAIL() << "no PlotError";
  } catch (const PlotError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/bin/gnuplot"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("gnuplot-nox"), std::string::npos);
  }
  EXPECT_TRUE(fs::is_empty(d));
}

TEST(Plot, FailingGnuplotIsAPlotErrorWithItsStderr) {
  const fs::path d = freshDir("failing");
  const fs::path fake = d / "fake_gnuplot.sh";
  {
    std::ofstream f(fake);
    f << "#!/bin/sh\necho 'line 3: undefined variable: oops' >&2\nexit 1\n";
  }
  fs::permissions(fake, fs::perms::owner_all);
  HistogramChart c = twoSeries();
  c.style.gnuplot = fake.string();
  try {
    plotHistograms(c, d / "chart");
    FAIL() << "no PlotError";
  } catch (const PlotError& e) {
    EXPECT_NE(std::string(e.what()).find("undefined variable: oops"), std::string::npos);
  }
  EXPECT_FALSE(fs::exists(d / "chart.png"));
  EXPECT_FALSE(fs::exists(d / "chart.svg"));
}

TEST(Plot, MalformedChartsAreRefused) {
  const fs::path d = freshDir("malformed");
  HistogramChart c = twoSeries();
  c.bins = 0;
  EXPECT_THROW(plotHistograms(c, d / "c"), std::invalid_argument);
  BandChart b;
  b.series.push_back({"ragged", {1, 2}, {1}, {1, 2}, {1, 2}});
  EXPECT_THROW(plotBands(b, d / "b"), std::invalid_argument);
}
