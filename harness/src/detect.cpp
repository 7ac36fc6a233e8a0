// `ades detect`: a sign detector on real images or video, with optional GTSDB evaluation.
//
// Outputs (in options.out_dir, each written to a temporary file and renamed):
//   signs.json    one entry per image or frame:
//                 {"file", ["frame",] "width", "height", "signs": [{"bbox": [x, y, w, h],
//                  "shape", "class", "class_id", "class_score", "score", "track_id"}]}
//                 class: catalog key from --model ("unknown" below the match threshold),
//                 null without a model.
//                 bbox in input-image pixels; score = the radial symmetry score (4.1.3) divided
//                 by its maximum (36 circle, 27 triangle), 0..1, null when the detector has
//                 none (peer); track_id only for videos (null for independent images).
//   lanes.tusimple.jsonl  one TuSimple JSON line per image or frame, input pixels:
//                 {"lanes", "h_samples", "raw_file", "run_time"}; the frame is resized to
//                 512x288, the robust MHT runs on it (videos: through the HMM tracker, the
//                 reported tracks), and its polylines are scaled back. h_samples: every
//                 round(10 H / 720) px from H - step up to the top of the lane ROI, the bottom
//                 round(116 H / 288) rows. raw_file: the image's name, or "<video>#<frame>".
//   summary.json  input, detector, counts, skipped files, timing, evaluation (with --gt;
//                 with --model also classification of the matched signs whose GTSDB class
//                 maps to the Turkish catalog, and classification_confusion_<shape>.csv),
//                 "lanes" (counts, timing, with --lane-gt the TuSimple / CULane evaluation).
//   annotated/    with --annotate: <image stem>.png per image, or <video stem>.mp4.
#include "ades/harness/detect.hpp"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "ades/ground_truth/lane_metrics.hpp"
#include "ades/ground_truth/sign_classification_scoring.hpp"
#include "ades/ground_truth/sign_scoring.hpp"
#include "ades/harness/methods.hpp"
#include "ades/harness/sign_training.hpp"
#include "ades/pipeline/frame.hpp"
#include "ades/pipeline/lane_detection.hpp"
#include "ades/pipeline/lane_tracking.hpp"
#include "ades/pipeline/sign_detection.hpp"
#include "ades/pipeline/sign_peers.hpp"
#include "ades/sim/sign_catalog.hpp"
#include "atomic_write.hpp"

namespace fs = std::filesystem;

namespace ades::harness {
namespace {

using Clock = std::chrono::steady_clock;
using Json = nlohmann::ordered_json;  // keys in the order written, as documented
using pipeline::SignDetection;
using pipeline::SignShape;

constexpr SignShape kShapes[] = {SignShape::kCircle, SignShape::kTriangle};
constexpr double kMaxCircleScore = 36.0;    // 4.1.3: 36 points at 10° steps
constexpr double kMaxTriangleScore = 27.0;  // 4.1.3: 3 sides x 9 points

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

bool isImageFile(const fs::path& p) {
  static const std::set<std::string> kExt = {".png",  ".jpg",  ".jpeg", ".jpe", ".ppm",
                                             ".pgm",  ".pnm",  ".bmp",  ".dib", ".tif",
                                             ".tiff", ".webp", ".jp2",  ".sr",  ".ras"};
  return kExt.count(lower(p.extension().string())) > 0;
}

Json rate(double v) {
  return std::isfinite(v) ? Json(v) : Json();
}

double ratio(long num, long den) {
  return den > 0 ? double(num) / double(den) : std::numeric_limits<double>::quiet_NaN();
}

std::pair<double, double> medianP95(std::vector<double> v) {
  if (v.empty()) return {std::nan(""), std::nan("")};
  std::sort(v.begin(), v.end());
  auto at = [&](double q) {
    const double idx = q * double(v.size() - 1);
    const size_t lo = size_t(std::floor(idx)), hi = std::min(lo + 1, v.size() - 1);
    return v[lo] + (v[hi] - v[lo]) * (idx - double(lo));
  };
  return {at(0.5), at(0.95)};
}

// --- Progress on stderr (as the run loop's): a rewritten line on a terminal, else deciles -----

struct Progress {
  bool enabled, tty;
  long total;  // 0 when unknown
  std::string name;
  Clock::time_point start = Clock::now(), last = start;
  int last_decile = -1;
  long last_done = -1;
  bool line_open = false;

  void update(long done, bool final = false) {
    if (!enabled) return;
    const auto now = Clock::now();
    const double el = std::chrono::duration<double>(now - start).count();
    const double rate = el > 0 ? double(done) / el : 0.0;
    const int pct = total > 0 ? int(100 * std::min(done, total) / total) : 0;
    const std::string of = total > 0 ? "/" + std::to_string(total) : "";
    if (tty) {
      if (!final && now - last < std::chrono::milliseconds(250)) return;
      last = now;
      std::fprintf(stderr, "\r[ades detect] %s: %ld%s (%3d%%) %6.1f per s", name.c_str(), done,
                   of.c_str(), pct, rate);
      line_open = !final;
      if (final) std::fputc('\n', stderr);
    } else {
      const int decile = total > 0 ? pct / 10 : int(done / 100);
      if (decile == last_decile && (!final || done == last_done)) return;
      last_decile = decile;
      last_done = done;
      std::fprintf(stderr, "[ades detect] %s: %ld%s (%d%%) %.1f per s\n", name.c_str(), done,
                   of.c_str(), pct, rate);
    }
    std::fflush(stderr);
  }
  // A warning must not be glued to the end of a progress line.
  void breakLine() {
    if (line_open) std::fputc('\n', stderr);
    line_open = false;
  }
};

// --- GTSDB ground truth ----------------------------------------------------------------------

struct GtBox {
  cv::Rect2d box;  ///< px; GTSDB's right/bottom are inclusive, so w = right - left + 1
  int class_id = 0;
};

/// GTSDB class ids of the shapes the detector looks for (ReadMe-GTSDB.txt): red-rimmed white
/// circles (prohibitory) and vertex-up triangles (danger). Everything else is don't-care.
std::optional<SignShape> gtsdbTarget(int class_id) {
  if ((class_id >= 0 && class_id <= 5) || (class_id >= 7 && class_id <= 10) || class_id == 15 ||
      class_id == 16)
    return SignShape::kCircle;
  if (class_id == 11 || (class_id >= 18 && class_id <= 31)) return SignShape::kTriangle;
  return std::nullopt;
}

/// The Turkish catalog id of a GTSDB target class whose sign exists in the catalog with the
/// same meaning and a like pictogram; -1 for the others (no overtaking by trucks, trucks
/// prohibited, ice / snow). Class 11 (right of way at the next junction) is the nearest
/// Turkish warning, crossroads; its pictogram differs (a bold vertical bar).
int gtsdbToCatalog(int gtsdb_class) {
  static const std::map<int, int> kMap = {
      {0, 101}, {1, 102},  {2, 104}, {3, 105}, {4, 106}, {5, 107}, {7, 109}, {8, 110},
      {9, 115}, {15, 119}, {11, 5},  {18, 22}, {19, 1},  {20, 2},  {21, 3},  {22, 14},
      {23, 10}, {24, 13},  {25, 9},  {26, 16}, {27, 7},  {28, 8},  {29, 20}, {31, 19}};
  const auto it = kMap.find(gtsdb_class);
  return it == kMap.end() ? -1 : it->second;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

/// Ground truth by image file name (without folders).
std::map<std::string, std::vector<GtBox>> loadGtsdb(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw InputError(path + ": cannot open the ground-truth file");
  static const char* const kFields[] = {"file", "left", "top", "right", "bottom", "classId"};
  std::map<std::string, std::vector<GtBox>> gt;
  std::string line;
  long line_no = 0;
  while (std::getline(f, line)) {
    ++line_no;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    std::vector<std::string> fields;
    std::stringstream ss(t);
    std::string field;
    while (std::getline(ss, field, ';')) fields.push_back(trim(field));
    if (!t.empty() && t.back() == ';') fields.push_back("");
    const std::string where = path + ":" + std::to_string(line_no) + ": ";
    if (fields.size() != 6)
      throw InputError(where + "expected 6 fields file;left;top;right;bottom;classId, got " +
                       std::to_string(fields.size()));
    if (fields[0].empty()) throw InputError(where + "field 'file' is empty");
    std::array<long, 5> v{};
    for (size_t i = 1; i < 6; ++i) {
      const std::string& s = fields[i];
      char* end = nullptr;
      errno = 0;
      const long x = s.empty() ? 0 : std::strtol(s.c_str(), &end, 10);
      if (s.empty() || *end != '\0' || errno == ERANGE)
        throw InputError(where + "field '" + kFields[i] + "' ('" + s + "') is not an integer");
      if (x < 0) throw InputError(where + "field '" + kFields[i] + "' (" + s + ") is negative");
      v[i - 1] = x;
    }
    if (v[2] < v[0])
      throw InputError(where + "field 'right' (" + fields[3] + ") is left of 'left' (" + fields[1] +
                       ")");
    if (v[3] < v[1])
      throw InputError(where + "field 'bottom' (" + fields[4] + ") is above 'top' (" + fields[2] +
                       ")");
    GtBox b;
    b.box =
        cv::Rect2d(double(v[0]), double(v[1]), double(v[2] - v[0] + 1), double(v[3] - v[1] + 1));
    b.class_id = int(v[4]);
    gt[fs::path(fields[0]).filename().string()].push_back(b);
  }
  if (f.bad()) throw InputError(path + ": read error");
  return gt;
}

/// What became of each detection and each ground-truth box of one image.
enum class Outcome { kTp, kFp, kDontCare };

struct ShapeEval {
  long gt = 0, tp = 0, fn = 0, fp = 0, dont_care = 0;
  void add(const ShapeEval& o) {
    gt += o.gt;
    tp += o.tp;
    fn += o.fn;
    fp += o.fp;
    dont_care += o.dont_care;
  }
  Json json() const {
    return {{"gt", gt},
            {"tp", tp},
            {"fn", fn},
            {"fp", fp},
            {"dont_care", dont_care},
            {"recall", rate(ratio(tp, gt))},
            {"precision", rate(ratio(tp, tp + fp))}};
  }
};

struct ImageEval {
  std::map<SignShape, ShapeEval> by_shape;
  std::vector<Outcome> outcomes;  // per detection
  std::vector<bool> gt_found;     // per gt box: a target that was matched
  std::vector<int> matched_gt;    // per detection: the gt box it matched, or -1
};

// Per shape, targets and detections of that shape are matched one to one (matchBoxes). An
// unmatched detection on any other sign (other class or the other shape's target) is
// don't-care, as in ground_truth::scoreSigns.
ImageEval evaluateImage(const std::vector<GtBox>& gt, const std::vector<SignDetection>& det,
                        double min_iou) {
  ImageEval e;
  e.outcomes.assign(det.size(), Outcome::kFp);
  e.gt_found.assign(gt.size(), false);
  e.matched_gt.assign(det.size(), -1);
  for (const SignShape s : kShapes) {
    std::vector<size_t> ti, oi, di;
    std::vector<cv::Rect2d> tb, db;
    for (size_t i = 0; i < gt.size(); ++i) {
      const auto t = gtsdbTarget(gt[i].class_id);
      if (t && *t == s) {
        ti.push_back(i);
        tb.push_back(gt[i].box);
      } else {
        oi.push_back(i);
      }
    }
    for (size_t d = 0; d < det.size(); ++d)
      if (det[d].shape == s) {
        di.push_back(d);
        db.push_back(det[d].bbox);
      }
    const std::vector<int> m = ground_truth::matchBoxes(tb, db, min_iou);
    ShapeEval& c = e.by_shape[s];
    c.gt = long(ti.size());
    for (size_t k = 0; k < di.size(); ++k) {
      const size_t d = di[k];
      if (m[k] >= 0) {
        e.outcomes[d] = Outcome::kTp;
        e.gt_found[ti[size_t(m[k])]] = true;
        e.matched_gt[d] = int(ti[size_t(m[k])]);
        ++c.tp;
        continue;
      }
      const bool on_other = std::any_of(oi.begin(), oi.end(), [&](size_t g) {
        const double iou = pipeline::boxIou(gt[g].box, det[d].bbox);
        return iou > 0.0 && iou >= min_iou;
      });
      if (on_other) {
        e.outcomes[d] = Outcome::kDontCare;
        ++c.dont_care;
      } else {
        ++c.fp;
      }
    }
    c.fn = c.gt - c.tp;
  }
  return e;
}

// --- Output ----------------------------------------------------------------------------------

// The symmetry score over its maximum; none when the detector gives none (the peers do not
// run the symmetry validation).
std::optional<double> normalizedScore(const SignDetection& d) {
  if (!(d.symmetry_score > 0.0)) return std::nullopt;
  const double max = d.shape == SignShape::kCircle ? kMaxCircleScore : kMaxTriangleScore;
  return std::clamp(d.symmetry_score / max, 0.0, 1.0);
}

// Boxes come from float arithmetic; a hundredth of a pixel is plenty and keeps the file short.
double round2(double v) {
  return std::round(v * 100.0) / 100.0;
}

Json signsJson(const std::vector<SignDetection>& det, bool tracks, bool classified) {
  Json a = Json::array();
  for (const auto& d : det) {
    Json j;
    j["bbox"] = {round2(d.bbox.x), round2(d.bbox.y), round2(d.bbox.width), round2(d.bbox.height)};
    j["shape"] = pipeline::toString(d.shape);
    if (classified) {
      const sim::SignClass* c = d.class_id >= 0 ? sim::findSignClass(d.class_id) : nullptr;
      j["class"] = c ? c->key : std::string("unknown");
      j["class_id"] = d.class_id >= 0 ? Json(d.class_id) : Json();
      j["class_score"] = std::round(double(d.class_score) * 1e4) / 1e4;
    } else {
      j["class"] = nullptr;
    }
    const auto score = normalizedScore(d);
    j["score"] = score ? Json(std::round(*score * 1e4) / 1e4) : Json();
    j["track_id"] = tracks && d.track_id >= 0 ? Json(d.track_id) : Json();
    a.push_back(j);
  }
  return a;
}

void drawLabel(cv::Mat& img, const std::string& text, cv::Point at, const cv::Scalar& colour,
               double scale, int thick) {
  int base = 0;
  const cv::Size sz = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, thick, &base);
  at.y = std::max(at.y, sz.height + 2);
  at.x = std::clamp(at.x, 0, std::max(0, img.cols - sz.width));
  cv::rectangle(img, {at.x, at.y - sz.height - 2}, {at.x + sz.width, at.y + base}, {0, 0, 0},
                cv::FILLED);
  cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, colour, thick, cv::LINE_AA);
}

// Detections by shape (circle magenta, triangle cyan); with ground truth instead by outcome
// (TP green, FP red, don't-care orange) and the ground truth itself (targets yellow, missed
// ones thicker; other signs grey).
cv::Mat annotate(const cv::Mat& bgr, const std::vector<SignDetection>& det,
                 const std::vector<GtBox>* gt, const ImageEval* ev, bool tracks) {
  cv::Mat img = bgr.clone();
  const int thick = std::max(1, int(std::lround(std::min(img.cols, img.rows) / 400.0)));
  const double scale = 0.4 * thick;
  if (gt) {
    for (size_t i = 0; i < gt->size(); ++i) {
      const bool target = gtsdbTarget((*gt)[i].class_id).has_value();
      const bool missed = target && ev && !ev->gt_found[i];
      cv::rectangle(img, cv::Rect((*gt)[i].box),
                    target ? cv::Scalar(0, 255, 255) : cv::Scalar(160, 160, 160),
                    missed ? 2 * thick : thick);
    }
  }
  for (size_t k = 0; k < det.size(); ++k) {
    const auto& d = det[k];
    cv::Scalar colour =
        d.shape == SignShape::kCircle ? cv::Scalar(255, 0, 255) : cv::Scalar(255, 255, 0);
    if (ev) {
      colour = ev->outcomes[k] == Outcome::kTp   ? cv::Scalar(0, 220, 0)
               : ev->outcomes[k] == Outcome::kFp ? cv::Scalar(0, 0, 255)
                                                 : cv::Scalar(0, 140, 255);
    }
    const cv::Rect r(d.bbox);
    cv::rectangle(img, r, colour, thick, cv::LINE_AA);
    std::ostringstream label;
    label << pipeline::toString(d.shape);
    if (const auto score = normalizedScore(d))
      label << " " << std::fixed << std::setprecision(2) << *score;
    if (tracks && d.track_id >= 0) label << " #" << d.track_id;
    if (d.class_id >= 0)
      if (const sim::SignClass* c = sim::findSignClass(d.class_id)) label << " " << c->key;
    drawLabel(img, label.str(), {r.x, r.y - 3}, colour, scale, thick);
  }
  return img;
}

std::string joinArray(const std::vector<std::string>& entries) {
  std::string s = "[\n";
  for (size_t i = 0; i < entries.size(); ++i) {
    s += entries[i];
    s += i + 1 < entries.size() ? ",\n" : "\n";
  }
  return s + "]\n";
}

struct Skipped {
  std::string file, reason;
};

// Reads one image of a folder; on failure says why.
cv::Mat readImage(const fs::path& p, std::string& reason) {
  std::error_code ec;
  const auto size = fs::file_size(p, ec);
  if (ec) {
    reason = "cannot read: " + ec.message();
    return {};
  }
  if (size == 0) {
    reason = "empty file";
    return {};
  }
  try {
    cv::Mat img = cv::imread(p.string(), cv::IMREAD_COLOR);
    if (img.empty()) reason = "not an image OpenCV can decode (corrupt or unsupported)";
    return img;
  } catch (const cv::Exception& e) {
    reason = std::string("decoder error: ") + e.what();
    return {};
  }
}

// --- Lanes -----------------------------------------------------------------------------------

using ground_truth::LanePolyline;
using ground_truth::TusimpleLane;

/// TuSimple rows of an input of this height: the lane ROI (the bottom 116 of 288 rows) and the
/// 10-of-720 step, both scaled to the height.
std::vector<int> laneHSamples(int height) {
  const int roi = std::clamp(
      int(std::lround(double(pipeline::kLaneRoiRows) * height / double(pipeline::kFrameHeight))), 1,
      height);
  return ground_truth::tusimpleHSamples(height, roi);
}

/// A polyline of the 512x288 frame in input pixels (pixel centres at integers in both).
LanePolyline toInputPixels(const std::vector<cv::Point2d>& line, cv::Size input) {
  const double sx = double(input.width) / pipeline::kFrameWidth;
  const double sy = double(input.height) / pipeline::kFrameHeight;
  LanePolyline out;
  out.reserve(line.size());
  for (const auto& p : line) out.emplace_back((p.x + 0.5) * sx - 0.5, (p.y + 0.5) * sy - 0.5);
  return out;
}

/// A label lane as a polyline (its rows with a marking, bottom to top as ours run).
LanePolyline labelPolyline(const TusimpleLane& xs, const std::vector<int>& h_samples) {
  LanePolyline p;
  for (size_t k = xs.size(); k-- > 0;)
    if (xs[k] >= 0) p.emplace_back(double(xs[k]), double(h_samples[k]));
  return p;
}

/// TuSimple labels by file name (raw_file without folders). Errors name file:line:field.
std::map<std::string, ground_truth::TusimpleRecord> loadLaneLabels(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw InputError(path + ": cannot open the lane label file");
  std::map<std::string, ground_truth::TusimpleRecord> labels;
  std::map<std::string, int> first_line;
  std::string line;
  int line_no = 0;
  while (std::getline(f, line)) {
    ++line_no;
    if (trim(line).empty()) continue;
    ground_truth::TusimpleRecord r;
    try {
      r = ground_truth::parseTusimpleJsonLine(line, path, line_no);
    } catch (const std::exception& e) {
      throw InputError(e.what());
    }
    const std::string where = path + ":" + std::to_string(line_no) + ": field 'raw_file': ";
    const std::string key = fs::path(r.raw_file).filename().string();
    if (key.empty()) throw InputError(where + "empty");
    if (r.h_samples.empty())
      throw InputError(path + ":" + std::to_string(line_no) + ": field 'h_samples': empty");
    const auto [it, fresh] = first_line.emplace(key, line_no);
    if (!fresh)
      throw InputError(where + "'" + key + "' is labelled already on line " +
                       std::to_string(it->second));
    labels.emplace(key, std::move(r));
  }
  if (f.bad()) throw InputError(path + ": read error");
  return labels;
}

/// Lanes of one image or frame, input pixels.
struct LaneFrame {
  std::vector<LanePolyline> polylines;  ///< non-empty ones, input px, near to far
  double ms = 0.0;                      ///< resize + detection (+ tracking)
};

void drawLanes(cv::Mat& img, const std::vector<LanePolyline>& lanes,
               const ground_truth::TusimpleRecord* label) {
  const int thick = std::max(1, int(std::lround(std::min(img.cols, img.rows) / 300.0)));
  if (label)  // the labels as white dots on their rows
    for (const auto& xs : label->lanes)
      for (size_t k = 0; k < xs.size(); ++k)
        if (xs[k] >= 0)
          cv::circle(img, {xs[k], label->h_samples[k]}, thick + 1, {255, 255, 255}, cv::FILLED,
                     cv::LINE_AA);
  for (const auto& l : lanes) {
    std::vector<cv::Point> pts;
    for (const auto& p : l) pts.emplace_back(int(std::lround(p.x)), int(std::lround(p.y)));
    cv::polylines(img, pts, false, {255, 160, 0}, thick + 1, cv::LINE_AA);
  }
}

}  // namespace

int runDetect(const DetectOptions& opt) {
  // --- Validate everything before anything is written. -------------------------------------
  if (opt.input.empty()) throw InputError("no input given");
  if (opt.out_dir.empty()) throw InputError("no output folder given (--out)");
  MethodSelection methods = opt.methods;
  if (methods.lanes.empty()) methods.lanes = {kShippedLaneMethod};
  if (methods.signs.empty()) methods.signs = {"ga"};
  if (methods.lanes.size() > 1 || methods.signs.size() > 1)
    throw InputError("--methods: ades detect runs one lane method and one sign detector; got " +
                     opt.methods.str());
  const LaneMethod* lane_method = findLaneMethod(methods.lanes[0]);
  const SignDetectorEntry* sign_entry = findSignDetector(methods.signs[0]);
  if (!lane_method) throw InputError("--methods: unknown lane method '" + methods.lanes[0] + "'");
  if (!sign_entry) throw InputError("--methods: unknown sign detector '" + methods.signs[0] + "'");
  const LaneDetectorEntry* lane_entry = findLaneDetector(lane_method->detector);
  if (!lane_entry) throw std::logic_error("lane method " + lane_method->name + ": no detector");
  const std::string& detector_name = sign_entry->name;
  if (!(opt.min_iou > 0.0 && opt.min_iou <= 1.0))
    throw InputError("--min-iou: " + std::to_string(opt.min_iou) + " is not in (0, 1]");
  const fs::path input(opt.input);
  std::error_code ec;
  const fs::file_status st = fs::status(input, ec);
  if (ec || !fs::exists(st)) throw InputError(opt.input + ": no such file or folder");

  enum class Kind { kImage, kFolder, kVideo };
  Kind kind;
  std::vector<fs::path> files;  // images, sorted by name
  long ignored_files = 0;       // in a folder, files that are not images by extension
  if (fs::is_directory(st)) {
    kind = Kind::kFolder;
    for (const auto& e : fs::directory_iterator(input, ec)) {
      const std::string name = e.path().filename().string();
      std::error_code entry_ec;  // a dangling link is left out, not a listing error
      if (!e.is_regular_file(entry_ec) || name.empty() || name[0] == '.') continue;
      if (isImageFile(e.path()))
        files.push_back(e.path());
      else
        ++ignored_files;
    }
    if (ec) throw InputError(opt.input + ": cannot list the folder: " + ec.message());
    std::sort(files.begin(), files.end(), [](const fs::path& a, const fs::path& b) {
      return a.filename().string() < b.filename().string();
    });
    if (files.empty())
      throw InputError(opt.input + ": the folder has no image files (.png, .jpg, .ppm, ...)");
  } else if (isImageFile(input)) {
    kind = Kind::kImage;
    files.push_back(input);
  } else {
    kind = Kind::kVideo;
  }
  const bool is_video = kind == Kind::kVideo;
  if (is_video && !opt.gt_file.empty())
    throw InputError(
        "--gt needs an image or a folder of images: GTSDB ground truth lists "
        "images by file name");

  std::map<std::string, std::vector<GtBox>> gt;
  std::map<std::string, std::string> gt_by_stem;  // so that gt.txt's 00001.ppm finds 00001.jpg
  const bool evaluate = !opt.gt_file.empty();
  if (evaluate) {
    gt = loadGtsdb(opt.gt_file);
    std::map<std::string, int> stems;
    for (const auto& [name, boxes] : gt) ++stems[fs::path(name).stem().string()];
    for (const auto& [name, boxes] : gt)
      if (stems[fs::path(name).stem().string()] == 1)
        gt_by_stem[fs::path(name).stem().string()] = name;
  }

  std::map<std::string, ground_truth::TusimpleRecord> lane_labels;
  const bool evaluate_lanes = !opt.lane_gt_file.empty();
  if (evaluate_lanes) lane_labels = loadLaneLabels(opt.lane_gt_file);

  cv::VideoCapture cap;
  long frames_expected = 0;
  double fps = 25.0;
  if (is_video) {
    try {
      cap.open(input.string());
    } catch (const cv::Exception& e) {
      throw InputError(opt.input + ": cannot open as a video: " + e.what());
    }
    if (!cap.isOpened())
      throw InputError(opt.input + ": not an image (by extension) and not a video OpenCV can open");
    frames_expected = std::max(0L, long(cap.get(cv::CAP_PROP_FRAME_COUNT)));
    const double f = cap.get(cv::CAP_PROP_FPS);
    if (f > 0.5 && f < 300) fps = f;
  }

  std::unique_ptr<pipeline::SignClassificationModel> model;
  if (!opt.model_path.empty())
    model = std::make_unique<pipeline::SignClassificationModel>(loadSignModel(opt.model_path));

  SignDetectorConfig sign_config;
  sign_config.seed = opt.seed;
  const std::unique_ptr<pipeline::SignDetector> detector = sign_entry->make(sign_config);

  const auto lane_detector = lane_entry->make();
  // Tracking needs a sequence: on images the method's detector runs alone.
  const std::unique_ptr<pipeline::LaneTracker> lane_tracker =
      is_video && lane_method->make_tracker ? lane_method->make_tracker() : nullptr;
  const cv::Size lane_frame(pipeline::kFrameWidth, pipeline::kFrameHeight);

  // --- Run. ------------------------------------------------------------------------------
  const fs::path out_dir(opt.out_dir);
  const fs::path ann_dir = out_dir / "annotated";
  const long limit = opt.max_frames >= 0 ? opt.max_frames : -1;
  long total = is_video ? frames_expected : long(files.size());
  if (limit >= 0 && (total == 0 || limit < total)) total = limit;
  Progress progress{opt.progress, bool(isatty(STDERR_FILENO)), total, input.filename().string()};
  auto warn = [&](const std::string& msg) {
    progress.breakLine();
    std::cerr << "ades detect: warning: " << msg << "\n";
  };

  // Annotated PNG names: the image's stem, or its whole name when two images share a stem.
  std::map<std::string, int> stem_count;
  for (const auto& f : files) ++stem_count[f.stem().string()];

  std::vector<std::string> entries;
  std::vector<Skipped> skipped;
  std::vector<double> ms, classify_ms;
  ground_truth::ClassificationAccumulator cls;  // matched signs of mapped GTSDB classes
  long cls_unmapped = 0;                        // matched signs of classes not in the catalog
  std::map<SignShape, long> det_count = {{SignShape::kCircle, 0}, {SignShape::kTriangle, 0}};
  std::map<SignShape, ShapeEval> eval_totals = {{SignShape::kCircle, {}},
                                                {SignShape::kTriangle, {}}};
  long other_signs = 0, images_with_signs = 0;
  std::set<std::string> gt_used;
  cv::VideoWriter video;
  fs::path video_tmp, video_final;
  cv::Size video_size;
  long read = 0;
  std::vector<std::string> lane_lines;  // lanes.tusimple.jsonl
  std::vector<double> lane_ms;
  long lane_count = 0, frames_with_lanes = 0, frames_not_16_9 = 0;
  ground_truth::TusimpleTotals tusimple_totals;
  ground_truth::CulaneTotals culane_totals;
  std::set<std::string> lane_labels_used;
  const auto t_start = Clock::now();

  // The lanes of one image or frame: resized to the pipeline's frame, detected (and tracked
  // for a video), scaled back.
  auto detectLanes = [&](const cv::Mat& img) {
    LaneFrame lf;
    const auto t0 = Clock::now();
    cv::Mat small;
    cv::resize(img, small, lane_frame, 0, 0,
               img.cols > lane_frame.width ? cv::INTER_AREA : cv::INTER_LINEAR);
    const pipeline::LaneResult r = lane_detector->detect(small);
    std::vector<std::vector<cv::Point2d>> lines;
    if (lane_tracker) {
      std::vector<pipeline::TrackedLane> tracks = lane_tracker->update(r.lanes);
      if (lane_method->report == TrackReport::kReported) tracks = pipeline::reportedTracks(tracks);
      lines = pipeline::trackedLanePolylines(tracks, r, lane_frame);
    } else {
      lines = r.polylines;
    }
    for (const auto& l : lines)
      if (l.size() >= 2) lf.polylines.push_back(toInputPixels(l, img.size()));
    lf.ms = msSince(t0);
    return lf;
  };

  auto process = [&](const std::string& name, long frame, const cv::Mat& img, const fs::path& src) {
    if (!is_video) detector->reset();  // unrelated photos are not a sequence
    const auto t0 = Clock::now();
    pipeline::SignResult r;
    try {
      r = detector->detect(img);
    } catch (const std::exception& e) {
      progress.breakLine();
      throw std::runtime_error("the " + detector_name + " detector failed on " + name +
                               (frame >= 0 ? " frame " + std::to_string(frame) : "") + ": " +
                               e.what());
    }
    ms.push_back(msSince(t0));
    for (const auto& d : r.signs) ++det_count[d.shape];

    Json e = {{"file", name}};
    if (frame >= 0) e["frame"] = frame;
    e["width"] = img.cols;
    e["height"] = img.rows;
    if (model) {
      const auto tc = Clock::now();
      model->classify(r.signs);
      classify_ms.push_back(msSince(tc));
    }
    e["signs"] = signsJson(r.signs, is_video, model != nullptr);
    entries.push_back(e.dump());

    LaneFrame lanes;
    try {
      lanes = detectLanes(img);
    } catch (const std::exception& ex) {
      progress.breakLine();
      throw std::runtime_error("the lane detector failed on " + name +
                               (frame >= 0 ? " frame " + std::to_string(frame) : "") + ": " +
                               ex.what());
    }
    lane_ms.push_back(lanes.ms);
    if (std::abs(double(img.cols) * pipeline::kFrameHeight -
                 double(img.rows) * pipeline::kFrameWidth) >
        0.01 * double(img.rows) * pipeline::kFrameWidth)
      ++frames_not_16_9;
    const std::vector<int> h_samples = laneHSamples(img.rows);
    const std::vector<TusimpleLane> xs =
        ground_truth::tusimpleLanes(lanes.polylines, h_samples, img.cols);
    lane_count += long(xs.size());
    frames_with_lanes += xs.empty() ? 0 : 1;
    const std::string raw_file = frame >= 0 ? name + "#" + std::to_string(frame) : name;
    lane_lines.push_back(
        ground_truth::tusimpleJsonLine(xs, h_samples, raw_file, std::round(lanes.ms * 1e3) / 1e3));
    const ground_truth::TusimpleRecord* label = nullptr;
    if (evaluate_lanes) {
      const auto it = lane_labels.find(raw_file);
      if (it != lane_labels.end()) {
        label = &it->second;
        lane_labels_used.insert(raw_file);
        const std::vector<TusimpleLane> pred =
            label->h_samples == h_samples
                ? xs
                : ground_truth::tusimpleLanes(lanes.polylines, label->h_samples, img.cols);
        // Run time is not penalised: the score must not depend on the machine's load.
        tusimple_totals.add(
            ground_truth::scoreTusimple(pred, label->lanes, label->h_samples, img.cols));
        std::vector<LanePolyline> gt_lines;
        for (const auto& l : label->lanes) {
          LanePolyline p = labelPolyline(l, label->h_samples);
          if (p.size() >= 2) gt_lines.push_back(std::move(p));
        }
        culane_totals.add(ground_truth::scoreCulane(lanes.polylines, gt_lines, img.size()));
      }
    }

    const std::vector<GtBox>* boxes = nullptr;
    std::optional<ImageEval> ev;
    if (evaluate) {
      static const std::vector<GtBox> kNone;
      std::string key = name;
      if (!gt.count(key)) {
        const auto s = gt_by_stem.find(fs::path(name).stem().string());
        if (s != gt_by_stem.end()) key = s->second;
      }
      const auto it = gt.find(key);
      boxes = it != gt.end() ? &it->second : &kNone;  // not listed: no signs (GTSDB README)
      if (it != gt.end()) {
        gt_used.insert(key);
        ++images_with_signs;
      }
      ev = evaluateImage(*boxes, r.signs, opt.min_iou);
      for (const SignShape s : kShapes) eval_totals[s].add(ev->by_shape[s]);
      for (const auto& b : *boxes) other_signs += gtsdbTarget(b.class_id) ? 0 : 1;
      if (model)
        for (size_t d = 0; d < r.signs.size(); ++d) {
          if (ev->matched_gt[d] < 0) continue;
          const int truth = gtsdbToCatalog((*boxes)[size_t(ev->matched_gt[d])].class_id);
          if (truth < 0)
            ++cls_unmapped;
          else
            cls.addSample(r.signs[d].shape, truth, r.signs[d].class_id);
        }
    }

    if (opt.annotate) {
      cv::Mat vis = annotate(img, r.signs, boxes, ev ? &*ev : nullptr, is_video);
      drawLanes(vis, lanes.polylines, label);
      fs::create_directories(ann_dir);
      if (!is_video) {
        const std::string stem = src.stem().string();
        const std::string base = stem_count[stem] > 1 ? src.filename().string() : stem;
        writePngAtomically(ann_dir / (base + ".png"), vis);
      } else {
        if (!video.isOpened()) {
          video_size = vis.size();
          video_final = ann_dir / (input.stem().string() + ".mp4");
          video_tmp = ann_dir / (input.stem().string() + ".partial.mp4");
          video.open(video_tmp.string(), cv::VideoWriter::fourcc('a', 'v', 'c', '1'), fps,
                     video_size);
          if (!video.isOpened())
            video.open(video_tmp.string(), cv::VideoWriter::fourcc('m', 'p', '4', 'v'), fps,
                       video_size);
          if (!video.isOpened())
            throw std::runtime_error("cannot open a video writer for " + video_tmp.string());
        }
        if (vis.size() == video_size) {
          video.write(vis);
        } else {
          cv::Mat scaled;
          cv::resize(vis, scaled, video_size);
          video.write(scaled);
        }
      }
    }
    ++read;
    progress.update(read);
  };

  bool ended_early = false;
  std::string end_reason;
  if (!is_video) {
    long attempted = 0;
    for (const auto& f : files) {
      if (limit >= 0 && attempted >= limit) break;
      ++attempted;
      std::string reason;
      const cv::Mat img = readImage(f, reason);
      if (img.empty()) {
        if (kind == Kind::kImage) throw InputError(f.string() + ": " + reason);
        warn("skipping " + f.string() + ": " + reason);
        skipped.push_back({f.filename().string(), reason});
        continue;
      }
      process(f.filename().string(), -1, img, f);
    }
    if (read == 0)
      throw InputError(opt.input + ": no readable image (" + std::to_string(skipped.size()) +
                       " skipped)");
  } else {
    cv::Mat frame;
    for (long k = 0; limit < 0 || k < limit; ++k) {
      bool ok = false;
      try {
        ok = cap.read(frame) && !frame.empty();
      } catch (const cv::Exception& e) {
        ended_early = true;
        end_reason = std::string("read error: ") + e.what();
        break;
      }
      if (!ok) break;
      process(input.filename().string(), k, frame, input);
    }
    if (read == 0) throw InputError(opt.input + ": no frame could be read from the video");
    const long wanted = limit >= 0 ? std::min(limit, frames_expected) : frames_expected;
    if (!ended_early && frames_expected > 0 && read < wanted) {
      ended_early = true;
      end_reason = "the video ended after " + std::to_string(read) + " frames; its header says " +
                   std::to_string(frames_expected);
    }
    if (ended_early) warn(opt.input + ": " + end_reason + "; keeping the frames read");
  }
  progress.update(read, true);
  const double total_s = msSince(t_start) / 1000.0;

  if (video.isOpened()) {
    video.release();
    fs::rename(video_tmp, video_final);
  }

  // --- Summary and evaluation. -------------------------------------------------------------
  Json sum;
  sum["input"] = opt.input;
  sum["input_kind"] = kind == Kind::kFolder ? "folder" : kind == Kind::kImage ? "image" : "video";
  sum["methods"] = {lane_method->name, sign_entry->name};
  sum["detector"] = detector_name;
  sum["detector_name"] = detector->name();
  sum["seed"] = opt.seed;
  if (is_video) {
    sum["frames_read"] = read;
    sum["frames_expected"] = frames_expected;
    sum["fps"] = fps;
    sum["ended_early"] = ended_early;
    if (ended_early) sum["end_reason"] = end_reason;
  } else {
    sum["images_read"] = read;
    sum["image_files"] = files.size();
    sum["ignored_files"] = ignored_files;  // not images by extension
  }
  sum["skipped"] = skipped.size();
  Json sk = Json::array();
  for (const auto& s : skipped) sk.push_back({{"file", s.file}, {"reason", s.reason}});
  sum["skipped_files"] = sk;
  sum["detections"] = {{"circle", det_count[SignShape::kCircle]},
                       {"triangle", det_count[SignShape::kTriangle]},
                       {"total", det_count[SignShape::kCircle] + det_count[SignShape::kTriangle]}};
  const auto [median, p95] = medianP95(ms);
  sum["ms_per_image"] = {{"median", rate(median)}, {"p95", rate(p95)}};
  if (model) {
    const auto [cm, cp] = medianP95(classify_ms);
    sum["classification_model"] = opt.model_path + " (" + model->name() + ")";
    sum["ms_classification_per_image"] = {{"median", rate(cm)}, {"p95", rate(cp)}};
  }
  sum["total_s"] = total_s;
  sum["score"] =
      "radial symmetry score / maximum (36 circle, 27 triangle), 0..1; null when the detector "
      "has none";

  // Lanes.
  std::vector<std::string> lane_labels_missing;
  {
    Json lj;
    lj["method"] = lane_method->name;
    // The shipped detector keeps the wording summary.json has always had.
    const std::string lane_detector_text =
        lane_entry->name == "mht_robust" ? "mht (robustMhtParams)" : lane_entry->name;
    lj["detector"] = lane_detector_text + " on the frame resized to " +
                     std::to_string(pipeline::kFrameWidth) + "x" +
                     std::to_string(pipeline::kFrameHeight);
    lj["tracker"] = lane_tracker ? Json(lane_tracker->name()) : Json();
    lj["file"] = "lanes.tusimple.jsonl";
    lj["lanes"] = lane_count;
    lj["frames_with_lanes"] = frames_with_lanes;
    lj["lanes_per_frame"] = rate(ratio(lane_count, read));
    lj["frames_not_16_9"] = frames_not_16_9;  // resized all the same, so stretched
    const auto [lm, lp] = medianP95(lane_ms);
    lj["ms_per_frame"] = {{"median", rate(lm)}, {"p95", rate(lp)}};
    if (evaluate_lanes) {
      // A labelled frame that was not read scores as one without lanes (TuSimple counts it).
      for (const auto& [key, rec] : lane_labels)
        if (!lane_labels_used.count(key)) {
          lane_labels_missing.push_back(key);
          tusimple_totals.add(ground_truth::scoreTusimple(
              {}, rec.lanes, rec.h_samples, ground_truth::TusimpleParams::kTusimpleWidthPx));
          long gt_n = 0;
          for (const auto& l : rec.lanes) gt_n += labelPolyline(l, rec.h_samples).size() >= 2;
          ground_truth::CulaneFrameScore none;
          none.fn = int(gt_n);
          culane_totals.add(none);
        }
      if (!lane_labels_missing.empty())
        warn(opt.lane_gt_file + " labels " + std::to_string(lane_labels_missing.size()) +
             " frame(s) that were not read (e.g. " + lane_labels_missing.front() +
             "); they count as frames without lanes");
      lj["evaluation"] = {{"lane_gt_file", opt.lane_gt_file},
                          {"frames", tusimple_totals.frames},
                          {"frames_missing", lane_labels_missing.size()},
                          {"missing", lane_labels_missing},
                          {"tusimple",
                           {{"accuracy", rate(tusimple_totals.accuracy())},
                            {"fp", rate(tusimple_totals.fp())},
                            {"fn", rate(tusimple_totals.fn())}}},
                          {"culane",
                           {{"tp", culane_totals.tp},
                            {"fp", culane_totals.fp},
                            {"fn", culane_totals.fn},
                            {"precision", rate(culane_totals.precision())},
                            {"recall", rate(culane_totals.recall())},
                            {"f1", rate(culane_totals.f1())}}}};
    }
    sum["lanes"] = lj;
  }

  std::vector<std::string> gt_not_read;
  if (evaluate) {
    for (const auto& [name, boxes] : gt)
      if (!gt_used.count(name)) gt_not_read.push_back(name);
    if (!gt_not_read.empty() && kind == Kind::kFolder)
      warn(opt.gt_file + " lists " + std::to_string(gt_not_read.size()) +
           " image(s) that were not read (e.g. " + gt_not_read.front() +
           "); their signs are left out");
    ShapeEval all;
    for (const SignShape s : kShapes) all.add(eval_totals[s]);
    Json ev;
    ev["gt_file"] = opt.gt_file;
    ev["min_iou"] = opt.min_iou;
    ev["images"] = read;
    ev["images_with_gt"] = images_with_signs;
    ev["circle"] = eval_totals[SignShape::kCircle].json();
    ev["triangle"] = eval_totals[SignShape::kTriangle].json();
    ev["overall"] = all.json();
    ev["other_signs"] = other_signs;  // don't-care: not red-rimmed circles or triangles
    ev["fp_per_image"] = rate(ratio(all.fp, read));
    ev["gt_images_not_read"] = gt_not_read;
    if (model) {
      auto part = [](const ground_truth::ClassificationTotals& t) {
        return Json{{"n", t.n},
                    {"correct", t.correct},
                    {"unknown", t.unknown},
                    {"error_rate", rate(t.errorRate())}};
      };
      ev["classification"] = {
          {"model", opt.model_path + " (" + model->name() + ")"},
          {"mapping", "GTSDB classes with a Turkish counterpart (harness/src/detect.cpp)"},
          {"circle", part(cls.totals(SignShape::kCircle))},
          {"triangle", part(cls.totals(SignShape::kTriangle))},
          {"overall", part(cls.overall())},
          {"matched_unmapped", cls_unmapped}};
    }
    sum["evaluation"] = ev;
  }

  fs::create_directories(out_dir);
  if (model && evaluate) {
    std::map<int, std::string> keys;
    for (const auto& c : sim::signCatalog()) keys[c.id] = c.key;
    for (const SignShape s : kShapes)
      if (model->has(s))
        writeFileAtomically(
            out_dir / (std::string("classification_confusion_") + pipeline::toString(s) + ".csv"),
            ground_truth::confusionCsv(cls.confusion(s), model->part(s).class_ids, keys));
  }
  writeFileAtomically(out_dir / "signs.json", joinArray(entries));
  {
    std::string text;
    for (const auto& l : lane_lines) text += l + "\n";
    writeFileAtomically(out_dir / "lanes.tusimple.jsonl", text);
  }
  writeFileAtomically(out_dir / "summary.json", sum.dump(2) + "\n");

  // --- Report. -----------------------------------------------------------------------------
  const std::string unit = is_video ? "frame" : "image";
  std::cout << "read " << read << " " << unit << (read == 1 ? "" : "s") << " of " << opt.input;
  if (!skipped.empty()) std::cout << " (" << skipped.size() << " skipped)";
  std::cout << " with the " << detector_name << " detector: " << det_count[SignShape::kCircle]
            << " circles, " << det_count[SignShape::kTriangle] << " triangles; " << std::fixed
            << std::setprecision(1) << median << " ms per " << (is_video ? "frame" : "image")
            << " (median)\n";
  if (evaluate) {
    auto pct = [](double v) {
      std::ostringstream o;
      if (std::isfinite(v))
        o << std::fixed << std::setprecision(1) << 100.0 * v << "%";
      else
        o << "-";
      return o.str();
    };
    std::cout << "evaluation against " << opt.gt_file << " (IoU >= " << std::setprecision(2)
              << opt.min_iou << ", " << read << " images, " << other_signs
              << " other signs don't care)\n";
    std::cout << std::left << std::setw(10) << "shape" << std::right << std::setw(7) << "signs"
              << std::setw(6) << "tp" << std::setw(6) << "fn" << std::setw(6) << "fp"
              << std::setw(11) << "dont_care" << std::setw(9) << "recall" << std::setw(11)
              << "precision"
              << "\n";
    ShapeEval all;
    for (const SignShape s : kShapes) all.add(eval_totals[s]);
    auto row = [&](const char* label, const ShapeEval& e) {
      std::cout << std::left << std::setw(10) << label << std::right << std::setw(7) << e.gt
                << std::setw(6) << e.tp << std::setw(6) << e.fn << std::setw(6) << e.fp
                << std::setw(11) << e.dont_care << std::setw(9) << pct(ratio(e.tp, e.gt))
                << std::setw(11) << pct(ratio(e.tp, e.tp + e.fp)) << "\n";
    };
    row("circle", eval_totals[SignShape::kCircle]);
    row("triangle", eval_totals[SignShape::kTriangle]);
    row("overall", all);
    if (model) {
      const auto t = cls.overall();
      std::cout << "classification of matched signs in the Turkish catalog: "
                << cls.totals(SignShape::kCircle).n << " circles, "
                << cls.totals(SignShape::kTriangle).n << " triangles; error "
                << pct(cls.totals(SignShape::kCircle).errorRate()) << " / "
                << pct(cls.totals(SignShape::kTriangle).errorRate()) << ", overall "
                << pct(t.errorRate()) << " (" << cls_unmapped
                << " matched signs of other classes)\n";
    }
  }
  {
    const auto [lm, lp] = medianP95(lane_ms);
    std::cout << "lanes: " << lane_count << " in " << read << " " << unit << (read == 1 ? "" : "s")
              << " (" << frames_with_lanes << " with any), " << std::fixed << std::setprecision(1)
              << lm << " ms per " << unit << " (median)";
    if (evaluate_lanes) {
      auto num = [](double v) {
        std::ostringstream o;
        if (std::isfinite(v))
          o << std::fixed << std::setprecision(3) << v;
        else
          o << "-";
        return o.str();
      };
      std::cout << "; against " << opt.lane_gt_file << " (" << tusimple_totals.frames
                << " labelled frames, " << lane_labels_missing.size()
                << " missing): TuSimple accuracy " << num(tusimple_totals.accuracy()) << " fp "
                << num(tusimple_totals.fp()) << " fn " << num(tusimple_totals.fn())
                << ", CULane precision " << num(culane_totals.precision()) << " recall "
                << num(culane_totals.recall()) << " F1 " << num(culane_totals.f1());
    }
    std::cout << "\n";
  }
  std::cout << "wrote signs.json, lanes.tusimple.jsonl and summary.json"
            << (opt.annotate ? " and annotated/" : "") << " to " << opt.out_dir << "\n";
  return 0;
}

}  // namespace ades::harness
