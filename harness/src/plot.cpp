#include "plot.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <sstream>

extern char** environ;

namespace fs = std::filesystem;

namespace ades::harness {
namespace {

/// Series colours in order (colour-blind friendly, the Okabe-Ito set).
const char* const kPalette[] = {"#d55e00", "#e69f00", "#0072b2", "#56b4e9",
                                "#009e73", "#cc79a7", "#000000", "#f0e442"};

const char* colour(size_t i) {
  return kPalette[i % (sizeof(kPalette) / sizeof(kPalette[0]))];
}

/// A gnuplot single-quoted string: only ' needs escaping, as ''.
std::string quoted(const std::string& s) {
  std::string q = "'";
  for (const char c : s) q += c == '\'' ? std::string("''") : std::string(1, c);
  return q + "'";
}

/// A private folder under the system's temporary folder, removed with everything in it.
class TempDir {
 public:
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "ades-plot-XXXXXX").string();
    if (!mkdtemp(tmpl.data()))
      throw PlotError("cannot create a temporary folder: " + std::string(std::strerror(errno)));
    path_ = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

void writeText(const fs::path& p, const std::string& text) {
  std::ofstream f(p, std::ios::binary);
  f << text;
  f.close();
  if (!f) throw PlotError("cannot write " + p.string());
}

std::string readText(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

/// Runs `gnuplot script` with stdin and stdout on /dev/null and stderr into err_file; throws
/// PlotError when it cannot start or exits other than 0.
void runGnuplot(const std::string& program, const fs::path& script, const fs::path& err_file) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0600);
  std::string arg0 = program, arg1 = script.string();
  char* argv[] = {arg0.data(), arg1.data(), nullptr};
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, program.c_str(), &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0)
    throw PlotError("cannot run gnuplot '" + program + "': " + std::strerror(rc) +
                    " (install gnuplot-nox)");
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR)
      throw PlotError("waiting for gnuplot: " + std::string(std::strerror(errno)));
  const std::string err = readText(err_file);
  if (WIFEXITED(status) && WEXITSTATUS(status) == 127)
    throw PlotError("cannot run gnuplot '" + program + "' (install gnuplot-nox): " + err);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw PlotError("gnuplot '" + program + "' failed (status " + std::to_string(status) +
                    "): " + err);
}

/// The script's head: the PNG terminal, the output, labels and grid.
std::string header(const PlotStyle& s, const fs::path& png) {
  std::ostringstream o;
  o << "set terminal pngcairo size " << s.width_px << "," << s.height_px
    << " noenhanced font 'Sans,11'\n"
    << "set output " << quoted(png.string()) << "\n"
    << "set encoding utf8\n"
    << "set title " << quoted(s.title) << "\n"
    << "set xlabel " << quoted(s.x_label) << "\n"
    << "set ylabel " << quoted(s.y_label) << "\n"
    << "set grid lc rgb '#dddddd'\n"
    << "set key top right\n";
  return o.str();
}

/// The tail: the same chart again as SVG.
std::string svgTail(const PlotStyle& s, const fs::path& svg) {
  std::ostringstream o;
  o << "set terminal svg size " << s.width_px << "," << s.height_px
    << " noenhanced font 'Sans,11' background '#ffffff'\n"
    << "set output " << quoted(svg.string()) << "\n"
    << "replot\n"
    << "unset output\n";
  return o.str();
}

/// Runs the script (with `body` between the head and the SVG tail) and renames the two
/// charts into place.
void render(const PlotStyle& style, const fs::path& stem, const TempDir& tmp,
            const std::string& body) {
  const fs::path dir = stem.parent_path().empty() ? fs::path(".") : stem.parent_path();
  const std::string name = stem.filename().string();
  const fs::path png = dir / (name + ".png"), svg = dir / (name + ".svg");
  const fs::path png_tmp = dir / (name + ".partial.png"), svg_tmp = dir / (name + ".partial.svg");
  const fs::path script = tmp.path() / "chart.gp";
  writeText(script, header(style, png_tmp) + body + svgTail(style, svg_tmp));
  try {
    runGnuplot(style.gnuplot, script, tmp.path() / "stderr.txt");
    for (const fs::path& p : {png_tmp, svg_tmp}) {
      std::error_code ec;
      if (fs::file_size(p, ec) == 0 || ec)
        throw PlotError("gnuplot wrote no chart " + p.string() + ": " +
                        readText(tmp.path() / "stderr.txt"));
    }
  } catch (...) {
    std::error_code ec;
    fs::remove(png_tmp, ec);
    fs::remove(svg_tmp, ec);
    throw;
  }
  fs::rename(png_tmp, png);
  fs::rename(svg_tmp, svg);
}

std::string number(double v) {
  std::ostringstream o;
  o << std::setprecision(10) << v;
  return o.str();
}

}  // namespace

std::vector<double> normalisedHistogram(const HistogramSeries& s, double lo, double hi, int bins) {
  std::vector<double> h(static_cast<size_t>(std::max(bins, 0)), 0.0);
  if (bins < 1 || !(hi > lo)) return h;
  double total = 0.0;
  for (size_t i = 0; i < s.values.size(); ++i) {
    const double w = s.weights.empty() ? 1.0 : s.weights[i];
    total += w;
    const double v = s.values[i];
    if (!(v >= lo && v < hi)) continue;
    const int b = std::min(bins - 1, static_cast<int>((v - lo) / (hi - lo) * bins));
    h[static_cast<size_t>(b)] += w;
  }
  if (total > 0)
    for (double& x : h) x /= total;
  return h;
}

void plotHistograms(const HistogramChart& chart, const fs::path& stem) {
  if (chart.series.empty()) throw std::invalid_argument("plotHistograms: no series");
  if (chart.bins < 1 || !(chart.hi > chart.lo))
    throw std::invalid_argument("plotHistograms: need bins >= 1 and lo < hi");
  for (const HistogramSeries& s : chart.series)
    if (!s.weights.empty() && s.weights.size() != s.values.size())
      throw std::invalid_argument("plotHistograms: series '" + s.name +
                                  "' has weights of another length than its values");
  const TempDir tmp;
  std::vector<std::vector<double>> h;
  for (const HistogramSeries& s : chart.series)
    h.push_back(normalisedHistogram(s, chart.lo, chart.hi, chart.bins));
  std::ostringstream data;
  const double w = (chart.hi - chart.lo) / chart.bins;
  for (int b = 0; b < chart.bins; ++b) {
    data << number(chart.lo + (b + 0.5) * w);
    for (const auto& series : h) data << ' ' << number(series[static_cast<size_t>(b)]);
    data << '\n';
  }
  const fs::path data_file = tmp.path() / "histograms.dat";
  writeText(data_file, data.str());
  std::ostringstream body;
  body << "set xrange [" << number(chart.lo) << ":" << number(chart.hi) << "]\n"
       << "set yrange [0:*]\nplot ";
  for (size_t i = 0; i < chart.series.size(); ++i)
    body << (i ? ", \\\n     " : "") << quoted(data_file.string()) << " using 1:" << i + 2
         << " with histeps lw 2 lc rgb " << quoted(colour(i)) << " title "
         << quoted(chart.series[i].name);
  body << "\n";
  render(chart.style, stem, tmp, body.str());
}

void plotBands(const BandChart& chart, const fs::path& stem) {
  if (chart.series.empty()) throw std::invalid_argument("plotBands: no series");
  const TempDir tmp;
  std::ostringstream body;
  if (chart.log_x) body << "set logscale x\n";
  body << "plot ";
  for (size_t i = 0; i < chart.series.size(); ++i) {
    const BandSeries& s = chart.series[i];
    const size_t n = s.x.size();
    if (s.y.size() != n || s.lo.size() != n || s.hi.size() != n)
      throw std::invalid_argument("plotBands: series '" + s.name + "' has ragged columns");
    std::ostringstream data;
    for (size_t k = 0; k < n; ++k)
      data << number(s.x[k]) << ' ' << number(s.y[k]) << ' ' << number(s.lo[k]) << ' '
           << number(s.hi[k]) << '\n';
    const fs::path f = tmp.path() / ("band_" + std::to_string(i) + ".dat");
    writeText(f, data.str());
    body << (i ? ", \\\n     " : "") << quoted(f.string())
         << " using 1:3:4 with filledcurves fc rgb " << quoted(colour(i))
         << " fs transparent solid 0.2 noborder notitle, \\\n     " << quoted(f.string())
         << " using 1:2 with linespoints lw 2 pt 7 ps 0.6 lc rgb " << quoted(colour(i)) << " title "
         << quoted(s.name);
  }
  body << "\n";
  render(chart.style, stem, tmp, body.str());
}

}  // namespace ades::harness
