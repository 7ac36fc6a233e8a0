// `ades detect --gt`: GTSDB ground truth (gt.txt), matching detections to it per shape, and
// with a model the classification of the matched signs whose class the Turkish catalog has.
#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "ades/ground_truth/sign_scoring.hpp"
#include "ades/sim/sign_catalog.hpp"
#include "detect_internal.hpp"
#include "report_format.hpp"

namespace fs = std::filesystem;

namespace ades::harness::detect_impl {
namespace {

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

// One line of gt.txt, file;left;top;right;bottom;classId; `where` is "path:line: ".
std::pair<std::string, GtBox> parseGtLine(const std::string& t, const std::string& where) {
  static const char* const kFields[] = {"file", "left", "top", "right", "bottom", "classId"};
  std::vector<std::string> fields;
  std::stringstream ss(t);
  std::string field;
  while (std::getline(ss, field, ';')) fields.push_back(trim(field));
  if (!t.empty() && t.back() == ';') fields.push_back("");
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
  b.box = cv::Rect2d(double(v[0]), double(v[1]), double(v[2] - v[0] + 1), double(v[3] - v[1] + 1));
  b.class_id = int(v[4]);
  return {fs::path(fields[0]).filename().string(), b};
}

// Per shape, targets and detections of that shape are matched one to one (matchBoxes). An
// unmatched detection on any other sign (other class or the other shape's target) is
// don't-care, as in ground_truth::scoreSigns.
void evaluateShape(SignShape s, const std::vector<GtBox>& gt, const std::vector<SignDetection>& det,
                   double min_iou, double min_width, ImageEval& e) {
  std::vector<size_t> ti, oi, di;
  std::vector<cv::Rect2d> tb, db;
  for (size_t i = 0; i < gt.size(); ++i) {
    const auto t = gtsdbTarget(gt[i].class_id);
    // A target narrower than min_width joins the other signs: don't-care either way.
    if (t && *t == s && gt[i].box.width >= min_width) {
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

Json classificationJson(const ground_truth::ClassificationTotals& t) {
  return Json{{"n", t.n},
              {"correct", t.correct},
              {"unknown", t.unknown},
              {"error_rate", num(t.errorRate())}};
}

// A share as "53.1%", "-" when undefined.
std::string pct(double v) {
  std::ostringstream o;
  if (std::isfinite(v))
    o << std::fixed << std::setprecision(1) << 100.0 * v << "%";
  else
    o << "-";
  return o.str();
}

ImageEval evaluateImage(const std::vector<GtBox>& gt, const std::vector<SignDetection>& det,
                        double min_iou, double min_width) {
  ImageEval e;
  e.outcomes.assign(det.size(), Outcome::kFp);
  e.gt_found.assign(gt.size(), false);
  e.matched_gt.assign(det.size(), -1);
  for (const SignShape s : kShapes) evaluateShape(s, gt, det, min_iou, min_width, e);
  return e;
}

}  // namespace

/// GTSDB class ids of the shapes the detector looks for (ReadMe-GTSDB.txt): red-rimmed white
/// circles (prohibitory) and vertex-up triangles (danger). Everything else is don't-care.
std::optional<SignShape> gtsdbTarget(int class_id) {
  if ((class_id >= 0 && class_id <= 5) || (class_id >= 7 && class_id <= 10) || class_id == 15 ||
      class_id == 16)
    return SignShape::kCircle;
  if (class_id == 11 || (class_id >= 18 && class_id <= 31)) return SignShape::kTriangle;
  return std::nullopt;
}

GtsdbTruth loadGtsdb(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw InputError(path + ": cannot open the ground-truth file");
  GtsdbTruth gt;
  std::string line;
  long line_no = 0;
  while (std::getline(f, line)) {
    ++line_no;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    auto [file, box] = parseGtLine(t, path + ":" + std::to_string(line_no) + ": ");
    gt[file].push_back(box);
  }
  if (f.bad()) throw InputError(path + ": read error");
  return gt;
}

void ShapeEval::add(const ShapeEval& o) {
  gt += o.gt;
  tp += o.tp;
  fn += o.fn;
  fp += o.fp;
  dont_care += o.dont_care;
}

Json ShapeEval::json() const {
  return {{"gt", gt},
          {"tp", tp},
          {"fn", fn},
          {"fp", fp},
          {"dont_care", dont_care},
          {"recall", num(ratio(tp, gt))},
          {"precision", num(ratio(tp, tp + fp))}};
}

GtsdbScore::GtsdbScore(GtsdbTruth gt, double min_iou, double min_width_px)
    : gt_(std::move(gt)), min_iou_(min_iou), min_width_(min_width_px) {
  // A stem stands for its file only when no other listed file shares it.
  std::map<std::string, int> stems;
  for (const auto& [name, boxes] : gt_) ++stems[fs::path(name).stem().string()];
  for (const auto& [name, boxes] : gt_)
    if (stems[fs::path(name).stem().string()] == 1) by_stem_[fs::path(name).stem().string()] = name;
}

GtsdbScore::Image GtsdbScore::add(const std::string& name, const std::vector<SignDetection>& signs,
                                  bool classified) {
  static const std::vector<GtBox> kNone;
  std::string key = name;
  if (!gt_.count(key)) {
    const auto s = by_stem_.find(fs::path(name).stem().string());
    if (s != by_stem_.end()) key = s->second;
  }
  const auto it = gt_.find(key);
  Image img;
  img.boxes = it != gt_.end() ? &it->second : &kNone;  // not listed: no signs (GTSDB README)
  if (it != gt_.end()) {
    used_.insert(key);
    ++images_with_gt_;
  }
  img.eval = evaluateImage(*img.boxes, signs, min_iou_, min_width_);
  for (const SignShape s : kShapes) totals_[s].add(img.eval.by_shape[s]);
  for (const auto& b : *img.boxes) other_signs_ += gtsdbTarget(b.class_id) ? 0 : 1;
  if (!classified) return img;
  for (size_t d = 0; d < signs.size(); ++d) {
    if (img.eval.matched_gt[d] < 0) continue;
    const int truth = gtsdbToCatalog((*img.boxes)[size_t(img.eval.matched_gt[d])].class_id);
    if (truth < 0)
      ++cls_unmapped_;
    else
      cls_.addSample(signs[d].shape, truth, signs[d].class_id);
  }
  return img;
}

std::vector<std::string> GtsdbScore::finish(Progress& progress, const std::string& gt_file,
                                            bool folder) {
  std::vector<std::string> not_read;
  for (const auto& [name, boxes] : gt_)
    if (!used_.count(name)) not_read.push_back(name);
  if (!not_read.empty() && folder)
    warn(progress, gt_file + " lists " + std::to_string(not_read.size()) +
                       " image(s) that were not read (e.g. " + not_read.front() +
                       "); their signs are left out");
  return not_read;
}

ShapeEval GtsdbScore::overall() const {
  ShapeEval all;
  for (const SignShape s : kShapes) all.add(totals_.at(s));
  return all;
}

Json GtsdbScore::json(const DetectOptions& opt, long read, const std::vector<std::string>& not_read,
                      const pipeline::SignClassificationModel* model) const {
  const ShapeEval all = overall();
  Json ev;
  ev["gt_file"] = opt.gt_file;
  ev["min_iou"] = opt.min_iou;
  ev["min_width_px"] = opt.min_width_px;
  ev["images"] = read;
  ev["images_with_gt"] = images_with_gt_;
  ev["circle"] = totals_.at(SignShape::kCircle).json();
  ev["triangle"] = totals_.at(SignShape::kTriangle).json();
  ev["overall"] = all.json();
  ev["other_signs"] = other_signs_;  // don't-care: not red-rimmed circles or triangles
  ev["fp_per_image"] = num(ratio(all.fp, read));
  ev["gt_images_not_read"] = not_read;
  if (model)
    ev["classification"] = {
        {"model", opt.model_path + " (" + model->name() + ")"},
        {"mapping", "GTSDB classes with a Turkish counterpart (harness/src/detect_gtsdb.cpp)"},
        {"circle", classificationJson(cls_.totals(SignShape::kCircle))},
        {"triangle", classificationJson(cls_.totals(SignShape::kTriangle))},
        {"overall", classificationJson(cls_.overall())},
        {"matched_unmapped", cls_unmapped_}};
  return ev;
}

void GtsdbScore::print(std::ostream& os, const DetectOptions& opt, long read,
                       bool classified) const {
  os << "evaluation against " << opt.gt_file << " (IoU >= " << std::setprecision(2) << opt.min_iou
     << ", " << read << " images, " << other_signs_ << " other signs don't care)\n";
  os << std::left << std::setw(10) << "shape" << std::right << std::setw(7) << "signs"
     << std::setw(6) << "tp" << std::setw(6) << "fn" << std::setw(6) << "fp" << std::setw(11)
     << "dont_care" << std::setw(9) << "recall" << std::setw(11) << "precision"
     << "\n";
  auto row = [&](const char* label, const ShapeEval& e) {
    os << std::left << std::setw(10) << label << std::right << std::setw(7) << e.gt << std::setw(6)
       << e.tp << std::setw(6) << e.fn << std::setw(6) << e.fp << std::setw(11) << e.dont_care
       << std::setw(9) << pct(ratio(e.tp, e.gt)) << std::setw(11) << pct(ratio(e.tp, e.tp + e.fp))
       << "\n";
  };
  row("circle", totals_.at(SignShape::kCircle));
  row("triangle", totals_.at(SignShape::kTriangle));
  row("overall", overall());
  if (!classified) return;
  const auto circle = cls_.totals(SignShape::kCircle), triangle = cls_.totals(SignShape::kTriangle);
  os << "classification of matched signs in the Turkish catalog: " << circle.n << " circles, "
     << triangle.n << " triangles; error " << pct(circle.errorRate()) << " / "
     << pct(triangle.errorRate()) << ", overall " << pct(cls_.overall().errorRate()) << " ("
     << cls_unmapped_ << " matched signs of other classes)\n";
}

void GtsdbScore::writeConfusion(const fs::path& out_dir,
                                const pipeline::SignClassificationModel& model) const {
  std::map<int, std::string> keys;
  for (const auto& c : sim::signCatalog()) keys[c.id] = c.key;
  for (const SignShape s : kShapes)
    if (model.has(s))
      writeFileAtomically(
          out_dir / (std::string("classification_confusion_") + pipeline::toString(s) + ".csv"),
          ground_truth::confusionCsv(cls_.confusion(s), model.part(s).class_ids, keys));
}

}  // namespace ades::harness::detect_impl
