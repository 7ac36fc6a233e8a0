#pragma once
// Charts through gnuplot: the data and a script go to a temporary folder, gnuplot runs from an
// argv (no shell), and each chart is written as PNG (pngcairo) and SVG, each under a temporary
// name and renamed when complete.
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace ades::harness {

/// gnuplot is missing, failed, or wrote no chart; the message carries its stderr.
struct PlotError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// What every chart shares.
struct PlotStyle {
  std::string gnuplot = "gnuplot";  ///< program: a path, or a name looked up on PATH
  std::string title;
  std::string x_label, y_label;
  int width_px = 900, height_px = 540;  ///< px, the PNG's size (and the SVG's)
};

/// One series of samples for a histogram; weights empty: every sample weighs 1.
struct HistogramSeries {
  std::string name;
  std::vector<double> values;
  std::vector<double> weights;  ///< one per value, >= 0; empty: all 1
};

/// Overlaid histograms, each normalised to a total of 1 over [lo, hi) (samples outside count
/// toward the total but are not drawn, so the area shows the share inside the range).
struct HistogramChart {
  PlotStyle style;
  double lo = 0.0, hi = 1.0;  ///< range of the x axis, in the values' unit
  int bins = 50;
  std::vector<HistogramSeries> series;
};

/// One curve with its 95% band: y and [lo, hi] at each x.
struct BandSeries {
  std::string name;
  std::vector<double> x, y, lo, hi;  ///< equal lengths
};

/// Line curves, each over a shaded band.
struct BandChart {
  PlotStyle style;
  bool log_x = false;
  std::vector<BandSeries> series;
};

/// The share of a series' weight in each of `bins` equal bins over [lo, hi), divided by the
/// series' whole weight (0s when it has none).
std::vector<double> normalisedHistogram(const HistogramSeries& s, double lo, double hi, int bins);

/// Writes `stem`.png and `stem`.svg (stem: a path without extension; its folder must exist).
/// Throws PlotError when gnuplot cannot be started, fails or writes no chart, and
/// std::invalid_argument on a malformed chart (no series, bins < 1, lo >= hi, ragged columns).
void plotHistograms(const HistogramChart& chart, const std::filesystem::path& stem);
void plotBands(const BandChart& chart, const std::filesystem::path& stem);

}  // namespace ades::harness
