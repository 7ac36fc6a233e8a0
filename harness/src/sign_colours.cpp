#include "sign_colours.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <map>
#include <ostream>
#include <sstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "ades/harness/input_error.hpp"
#include "ades/pipeline/frame.hpp"
#include "ades/pipeline/sign_binarization.hpp"
#include "ades/sim/sign_catalog.hpp"
#include "ades/sim/world.hpp"
#include "detect_internal.hpp"
#include "frame_source.hpp"
#include "progress.hpp"

namespace fs = std::filesystem;

namespace ades::harness {
namespace {

const double kSqrt3 = std::sqrt(3.0);

/// a in [-180, 180), degrees.
double wrapDeg(double a) {
  return a - 360.0 * std::floor((a + 180.0) / 360.0);
}

/// The median of v (v is reordered); 0 for none.
double median(std::vector<double>& v) {
  if (v.empty()) return 0.0;
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(mid), v.end());
  const double hi = v[mid];
  if (v.size() % 2) return hi;
  return 0.5 * (hi + *std::max_element(v.begin(), v.begin() + static_cast<long>(mid)));
}

/// HSV of one BGR pixel: hue in degrees [-180, 180) (0 = red), saturation and value 0..1.
void hsv(int b, int g, int r, float& h, float& s, float& v) {
  const int mx = std::max({b, g, r}), mn = std::min({b, g, r}), d = mx - mn;
  v = static_cast<float>(mx / 255.0);
  s = mx > 0 ? static_cast<float>(double(d) / mx) : 0.0f;
  double hue = 0.0;
  if (d > 0) {
    if (mx == r)
      hue = 60.0 * (g - b) / d;
    else if (mx == g)
      hue = 60.0 * (b - r) / d + 120.0;
    else
      hue = 60.0 * (r - g) / d + 240.0;
  }
  h = static_cast<float>(wrapDeg(hue));
}

/// Distance inside the nearest edge of the unit-side equilateral triangle, vertex up, at
/// (x, y) (side units, y down from the apex); negative outside.
double triangleDepth(double x, double y) {
  const double bottom = kSqrt3 / 2.0 - y;
  const double left = (kSqrt3 * x + y - kSqrt3 / 2.0) / 2.0;
  const double right = (kSqrt3 * (1.0 - x) + y - kSqrt3 / 2.0) / 2.0;
  return std::min({bottom, left, right});
}

/// The share of `px` (those kept) that the Eq. 4.1 mask marks at α = β = alpha.
double markedShare(const cv::Mat& bgr, const std::vector<cv::Point>& px, const cv::Mat& keep,
                   const cv::Rect& roi, double alpha) {
  cv::Mat binary;
  pipeline::binarizeRed(bgr(roi).clone(), binary, alpha, alpha);
  long n = 0, marked = 0;
  for (const cv::Point& q : px) {
    if (!keep.empty() && !keep.at<uchar>(q)) continue;
    ++n;
    marked += binary.at<uchar>(q - roi.tl()) != 0;
  }
  return n ? double(marked) / n : 0.0;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

/// Image files of a folder by stem, so that gt.txt's 00800.ppm finds 00800.jpg.
std::map<std::string, fs::path> imagesByStem(const fs::path& dir) {
  std::map<std::string, fs::path> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
    if (ext == ".jpg" || ext == ".jpeg" || ext == ".png" || ext == ".ppm")
      out.emplace(e.path().stem().string(), e.path());
  }
  if (ec) throw InputError(dir.string() + ": cannot list the image folder: " + ec.message());
  return out;
}

}  // namespace

const char* toString(RimShape s) {
  switch (s) {
    case RimShape::kCircle:
      return "circle";
    case RimShape::kTriangle:
      return "triangle";
    case RimShape::kInvertedTriangle:
      return "inverted_triangle";
  }
  return "?";
}

std::vector<cv::Point> rimPixels(const cv::Rect2d& box, RimShape shape, cv::Size image,
                                 const RimMaskParams& p) {
  std::vector<cv::Point> out;
  if (box.width <= 0 || box.height <= 0) return out;
  const int x0 = std::max(0, cvFloor(box.x)), y0 = std::max(0, cvFloor(box.y));
  const int x1 = std::min(image.width, cvCeil(box.x + box.width));
  const int y1 = std::min(image.height, cvCeil(box.y + box.height));
  const double cx = box.x + box.width / 2, cy = box.y + box.height / 2;
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      bool in = false;
      if (shape == RimShape::kCircle) {
        const double r =
            std::hypot((x + 0.5 - cx) / (box.width / 2), (y + 0.5 - cy) / (box.height / 2));
        in = r >= p.ring_inner && r <= p.ring_outer;
      } else {
        const double u = (x + 0.5 - box.x) / box.width;
        double v = (y + 0.5 - box.y) / box.height;
        if (shape == RimShape::kInvertedTriangle) v = 1.0 - v;
        const double d = triangleDepth(u, v * kSqrt3 / 2.0);
        in = d >= p.band_outer && d <= p.band_inner;
      }
      if (in) out.emplace_back(x, y);
    }
  }
  return out;
}

double circularMedianDeg(std::vector<double> deg) {
  if (deg.empty()) return 0.0;
  double s = 0.0, c = 0.0;
  for (const double a : deg) {
    s += std::sin(a * M_PI / 180.0);
    c += std::cos(a * M_PI / 180.0);
  }
  const double mean = std::atan2(s, c) * 180.0 / M_PI;
  for (double& a : deg) a = wrapDeg(a - mean);
  return wrapDeg(mean + median(deg));
}

double frameAlpha(const cv::Mat& bgr) {
  return pipeline::coefficientFromLuminance(pipeline::cropLuminance(bgr));
}

RimStats measureRim(const cv::Mat& bgr, const std::vector<cv::Point>& px, double alpha,
                    const cv::Mat& keep) {
  CV_Assert(bgr.type() == CV_8UC3);
  RimStats st;
  for (const cv::Point& q : px) {
    if (!keep.empty() && !keep.at<uchar>(q)) continue;
    const cv::Vec3b c = bgr.at<cv::Vec3b>(q);
    float h = 0, s = 0, v = 0;
    hsv(c[0], c[1], c[2], h, s, v);
    st.hue_deg.push_back(h);
    st.sat.push_back(s);
    st.val.push_back(v);
  }
  st.n_px = static_cast<long>(st.hue_deg.size());
  if (st.n_px == 0) return st;
  std::vector<double> h(st.hue_deg.begin(), st.hue_deg.end());
  std::vector<double> s(st.sat.begin(), st.sat.end()), v(st.val.begin(), st.val.end());
  st.hue_med_deg = circularMedianDeg(h);
  st.sat_med = median(s);
  st.val_med = median(v);
  const cv::Rect roi = cv::boundingRect(px);
  st.red41_share = markedShare(bgr, px, keep, roi, alpha);
  st.red41_fixed_share = markedShare(bgr, px, keep, roi, kFixedAlpha);
  return st;
}

bool redRimClass(int id, RimShape& shape) {
  if ((id >= 0 && id <= 5) || (id >= 7 && id <= 10) || id == 15 || id == 16) {
    shape = RimShape::kCircle;
    return true;
  }
  if (id == 11 || (id >= 18 && id <= 31)) {
    shape = RimShape::kTriangle;
    return true;
  }
  if (id == 13) {
    shape = RimShape::kInvertedTriangle;
    return true;
  }
  return false;
}

SourceColours measureGtsdb(const std::string& dir, double min_width_px, const RimMaskParams& p) {
  const fs::path root(dir);
  const detect_impl::GtsdbTruth gt = detect_impl::loadGtsdb((root / "gt.txt").string());
  const auto images = imagesByStem(root / "images");
  SourceColours out{"gtsdb", {}};
  for (const auto& [file, boxes] : gt) {
    const auto it = images.find(fs::path(file).stem().string());
    if (it == images.end())
      throw InputError((root / "gt.txt").string() + ": no image for " + file + " in " +
                       (root / "images").string());
    cv::Mat img;
    for (const detect_impl::GtBox& b : boxes) {
      RimShape shape{};
      if (!redRimClass(b.class_id, shape) || b.box.width < min_width_px) continue;
      if (img.empty()) img = cv::imread(it->second.string(), cv::IMREAD_COLOR);
      if (img.empty()) throw InputError(it->second.string() + ": cannot read the image");
      SignColourRow row{
          out.name, it->second.filename().string(), std::to_string(b.class_id), shape, b.box.width,
          {}};
      row.stats = measureRim(img, rimPixels(b.box, shape, img.size(), p), frameAlpha(img));
      out.rows.push_back(std::move(row));
    }
  }
  return out;
}

namespace {

/// classes.csv of GTSRB: folder by class id. Throws InputError naming file:line.
std::map<int, std::string> loadGtsrbClasses(const fs::path& path) {
  std::ifstream f(path);
  if (!f) throw InputError(path.string() + ": cannot open the class list");
  std::map<int, std::string> out;
  std::string line;
  long no = 0;
  while (std::getline(f, line)) {
    ++no;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#' || (no == 1 && t.rfind("class_id", 0) == 0)) continue;
    const std::string where = path.string() + ":" + std::to_string(no) + ": ";
    std::vector<std::string> fields;
    std::stringstream ss(t);
    for (std::string fld; std::getline(ss, fld, ';');) fields.push_back(trim(fld));
    if (fields.size() != 4)
      throw InputError(where + "expected 4 fields class_id;folder;name;images, got " +
                       std::to_string(fields.size()));
    char* end = nullptr;
    errno = 0;
    const long id = std::strtol(fields[0].c_str(), &end, 10);
    if (fields[0].empty() || *end != '\0' || errno == ERANGE || id < 0)
      throw InputError(where + "field 'class_id' ('" + fields[0] + "') is not a class id");
    if (fields[1].empty() || fields[1].find('/') != std::string::npos || fields[1] == "..")
      throw InputError(where + "field 'folder' ('" + fields[1] + "') is not a folder name");
    out[static_cast<int>(id)] = fields[1];
  }
  return out;
}

/// The sign's box in a GTSRB crop: the crop less a margin of 10% of the sign each side.
cv::Rect2d gtsrbSignBox(cv::Size crop) {
  const double mx = crop.width / 12.0, my = crop.height / 12.0;
  return {mx, my, crop.width - 2 * mx, crop.height - 2 * my};
}

}  // namespace

SourceColours measureGtsrb(const std::string& dir, const RimMaskParams& p) {
  const fs::path root(dir);
  SourceColours out{"gtsrb", {}};
  for (const auto& [id, folder] : loadGtsrbClasses(root / "classes.csv")) {
    RimShape shape{};
    if (!redRimClass(id, shape)) continue;
    const fs::path sub = root / "images" / folder;
    if (!fs::is_directory(sub))
      throw InputError(sub.string() + ": class folder of classes.csv is missing");
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(sub))
      if (e.path().extension() == ".ppm" || e.path().extension() == ".png") files.push_back(e);
    std::sort(files.begin(), files.end());
    for (const fs::path& file : files) {
      const cv::Mat img = cv::imread(file.string(), cv::IMREAD_COLOR);
      if (img.empty()) throw InputError(file.string() + ": cannot read the image");
      const cv::Rect2d box = gtsrbSignBox(img.size());
      if (box.width < 4 || box.height < 4) continue;  // too small to have a rim
      SignColourRow row{out.name,           folder + "/" + file.filename().string(),
                        std::to_string(id), shape,
                        box.width,          {}};
      row.stats = measureRim(img, rimPixels(box, shape, img.size(), p), kFixedAlpha);
      out.rows.push_back(std::move(row));
    }
  }
  return out;
}

namespace {

/// The rim shape of a rendered sign class, false when it has no red rim.
bool renderedRim(int class_id, RimShape& shape) {
  const sim::SignClass* c = sim::findSignClass(class_id);
  if (!c) return false;
  if (c->shape == sim::SignShape::kInvertedTriangle) {
    shape = RimShape::kInvertedTriangle;  // give way: red border, white ground
    return true;
  }
  if (!c->red_rim) return false;
  if (c->shape == sim::SignShape::kCircle)
    shape = RimShape::kCircle;
  else if (c->shape == sim::SignShape::kTriangle)
    shape = RimShape::kTriangle;
  else
    return false;
  return true;
}

/// The face lies wholly in the frame, clipped by nothing.
bool wholeInFrame(const cv::Rect2d& b, cv::Size frame) {
  return b.x >= 0 && b.y >= 0 && b.x + b.width <= frame.width && b.y + b.height <= frame.height;
}

}  // namespace

SourceColours measureScenario(const std::string& scenario_file, long frames, double min_width_px,
                              bool progress, const RimMaskParams& p) {
  const sim::Scenario sc = sim::loadScenario(scenario_file);
  const long planned = std::min(
      frames, static_cast<long>(std::floor(sc.duration_s * pipeline::kFrameRateHz + 1e-9)));
  SourceColours out{sc.name, {}};
  FrameSource source(sc, planned, true);
  Progress prog(progress, "ades bench sign-colours", "frames/s");
  SceneFrame f;
  while (source.next(f)) {
    const double alpha = frameAlpha(f.bgr);
    for (const auto& g : f.signs) {
      RimShape shape{};
      if (!renderedRim(g.class_id, shape) || g.visible_fraction < 0.95 ||
          g.bbox_unclipped.width < min_width_px || !wholeInFrame(g.bbox_unclipped, f.bgr.size()))
        continue;
      const cv::Mat keep = f.ids == (sim::kIdSignBase + g.instance_id);
      SignColourRow row{out.name,
                        sc.name + "#" + std::to_string(f.index),
                        sim::findSignClass(g.class_id)->key,
                        shape,
                        g.bbox_unclipped.width,
                        {}};
      row.stats =
          measureRim(f.bgr, rimPixels(g.bbox_unclipped, shape, f.bgr.size(), p), alpha, keep);
      if (row.stats.n_px > 0) out.rows.push_back(std::move(row));
    }
    prog.update(sc.name + ": frame", f.index + 1, planned);
  }
  prog.update(sc.name + ": frame", f.index + 1, planned, true);
  return out;
}

}  // namespace ades::harness
