// Sign classification training sets rendered through the real detection path, their files,
// model specs, training and held-out evaluation (`ades train`).
#include "ades/harness/sign_training.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <random>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "ades/ground_truth/sign_ground_truth.hpp"
#include "ades/ground_truth/sign_scoring.hpp"
#include "ades/harness/scenario_world.hpp"
#include "ades/pipeline/frame.hpp"
#include "ades/pipeline/sign_detection.hpp"
#include "ades/sim/sign_catalog.hpp"
#include "atomic_write.hpp"
#include "progress.hpp"
#include "report_format.hpp"
#include "timing.hpp"

namespace fs = std::filesystem;

namespace ades::harness {

namespace {

using pipeline::SignShape;

constexpr int kCropPx = 64;               ///< px, SignDetection::crop side
constexpr int kMosaicColumns = 32;        ///< tiles per row of crops.png
constexpr double kFirstSign_m = 40.0;     ///< m past the ego's start: it is up to speed and clear
constexpr double kEdgeEndClear_m = 15.0;  ///< m, no sign this close to an edge end (junctions)
constexpr double kLeftShare = 0.25;       ///< share of signs on the left side
constexpr std::array<double, 3> kFaceSizes_m = {0.6, 0.7, 0.9};  ///< Turkish standard sizes
constexpr std::array<double, 3> kTraffic = {0.0, 8.0, 16.0};     ///< vehicles/km: occlusion
const char* const kSamplesHeader =
    "index,class_id,shape,scene,frame,distance_m,visible_fraction,split,lighting";

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// Independent streams per purpose; training and held-out scenes use different ones, so their
// seeds never coincide by construction of the inputs (only by a 64-bit hash collision).
enum Stream : std::uint64_t {
  kTrainScene = 1,
  kHeldOutScene = 2,
  kTrainClasses = 3,
  kHeldOutClasses = 4,
  kSignDraws = 5,
};

std::uint64_t derive(std::uint32_t seed, Stream stream, std::uint64_t index) {
  return splitmix64(splitmix64(splitmix64(seed) ^ stream) ^ index);
}

std::uint32_t sceneSeed(std::uint32_t seed, bool held_out, int scene) {
  // 31 bits: netconvert and SUMO parse --seed as a signed int.
  const std::uint32_t s = static_cast<std::uint32_t>(
      derive(seed, held_out ? kHeldOutScene : kTrainScene, static_cast<std::uint64_t>(scene)) &
      0x7FFFFFFFu);
  return s ? s : 1;
}

// Distributions written out: std's are implementation-defined, these give the same dataset
// with any standard library.
double uniform(std::mt19937_64& g, double lo, double hi) {
  return lo + (hi - lo) * (static_cast<double>(g() >> 11) * 0x1.0p-53);
}
std::size_t below(std::mt19937_64& g, std::size_t n) {
  return static_cast<std::size_t>(g() % n);
}

template <typename T>
void shuffle(std::vector<T>& v, std::mt19937_64& g) {
  for (std::size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[below(g, i)]);
}

// A step without a count to show ("reading the dataset", "training ..."): one line, tagged
// like the progress lines.
void status(bool on, const std::string& text) {
  if (on) std::cerr << "[ades] " << text << "\n";
}

const char* splitName(bool held_out) {
  return held_out ? "held_out" : "train";
}

std::map<int, std::string> catalogKeys() {
  std::map<int, std::string> keys;
  for (const auto& c : sim::signCatalog()) keys[c.id] = c.key;
  return keys;
}

std::vector<int> redRimClasses() {
  std::vector<int> ids;
  for (const auto& c : sim::signCatalog())
    if (c.red_rim) ids.push_back(c.id);
  return ids;
}

struct Slot {
  std::string edge_id;
  double pos_m = 0.0;  ///< m along the edge
};

double polylineLength(const std::vector<Eigen::Vector3d>& pts) {
  double len = 0.0;
  for (size_t i = 1; i < pts.size(); ++i) len += (pts[i] - pts[i - 1]).norm();
  return len;
}

// Sign positions every spacing_m along the ego's route, from kFirstSign_m past its start to
// drive_m (how far it gets in the scene), clear of edge ends. Lane 0's centreline measures an
// edge, as the world builder's placement does; junction-internal lanes are not counted.
std::vector<Slot> routeSlots(const sim::Scenario& sc, const sim::RoadNetwork& net, double spacing_m,
                             double drive_m) {
  std::vector<Slot> out;
  double edge_start = -sc.ego.depart_pos_m;  // route distance from the ego at each edge's start
  double d = kFirstSign_m;
  for (const auto& id : sc.ego.route) {
    const sim::EdgeGeometry* e = net.findEdge(id);
    if (e == nullptr || e->lanes.empty()) break;
    const double len = polylineLength(net.lanes[e->lanes[0]].shape);
    for (; d <= drive_m && d - edge_start <= len; d += spacing_m) {
      const double pos = d - edge_start;
      if (pos >= kEdgeEndClear_m && pos <= len - kEdgeEndClear_m) out.push_back({id, pos});
    }
    edge_start += len;
    if (d > drive_m) break;
  }
  return out;
}

// The class of every slot of a split: every red-rimmed class equally often (the class list
// cycled, each cycle in its own random order so that a last, partial cycle is a random subset,
// not the lowest ids), then the whole plan shuffled.
std::vector<int> classPlan(std::size_t slots, std::uint32_t seed, bool held_out) {
  std::vector<int> ids = redRimClasses();
  std::mt19937_64 g(derive(seed, held_out ? kHeldOutClasses : kTrainClasses, 0));
  std::vector<int> plan;
  plan.reserve(slots + ids.size());
  while (plan.size() < slots) {
    shuffle(ids, g);
    plan.insert(plan.end(), ids.begin(), ids.end());
  }
  plan.resize(slots);
  shuffle(plan, g);
  return plan;
}

// The lighting presets cycled over the scenes, by name; unknown names are bad input.
std::vector<sim::Lighting> lightingPresets(const std::vector<std::string>& names) {
  std::vector<sim::Lighting> presets;
  for (const auto& name : names) {
    try {
      presets.push_back(sim::lightingPreset(name));
    } catch (const std::invalid_argument& e) {
      throw InputError(std::string("lighting: ") + e.what());
    }
  }
  return presets;
}

// What every scene shares: the base scenario without its signs, the frames each drives and the
// sign slots along the route.
struct DatasetPlan {
  sim::Scenario base;
  long planned = 0;  ///< frames per scene
  std::vector<Slot> slots;
  std::vector<std::string> lighting;  ///< preset names, cycled over the scenes
  std::vector<sim::Lighting> presets;
  std::vector<int> train_classes, held_out_classes;  ///< per slot of every scene of the split
};

DatasetPlan planDataset(const SignDatasetOptions& opt) {
  if (opt.scenes < 0 || opt.test_scenes < 0) throw InputError("scenes: must not be negative");
  if (opt.frame_step < 1) throw InputError("frame_step: must be at least 1");
  if (!(opt.sign_spacing_m > 0)) throw InputError("sign_spacing_m: must be positive");
  DatasetPlan p;
  p.lighting =
      opt.lighting.empty() ? std::vector<std::string>{"day", "sunny", "overcast"} : opt.lighting;
  p.presets = lightingPresets(p.lighting);

  p.base = sim::loadScenario(opt.base_scenario);
  p.base.signs.clear();
  p.base.scatter.enabled = false;
  const double dt = 1.0 / pipeline::kFrameRateHz;
  p.planned = static_cast<long>(std::floor(p.base.duration_s / dt + 1e-9));
  if (opt.max_frames_per_scene >= 0) p.planned = std::min(p.planned, opt.max_frames_per_scene);

  // The route's geometry, from a probe world without traffic (same network for every scene).
  {
    sim::Scenario probe = p.base;
    probe.traffic.vehicles_per_km = 0;
    ScenarioWorld world(probe);
    const double drive_m = p.base.ego.max_speed_mps * p.planned * dt +
                           5.0;  // a sign just ahead at the end still shows
    p.slots = routeSlots(p.base, world.network(), opt.sign_spacing_m, drive_m);
  }
  if (p.slots.empty())
    throw InputError(opt.base_scenario + ": ego.route: no room for signs along the drive");
  p.train_classes = classPlan(p.slots.size() * opt.scenes, opt.seed, false);
  p.held_out_classes = classPlan(p.slots.size() * opt.test_scenes, opt.seed, true);
  return p;
}

// One scene of a split: its seed, lighting, traffic and the signs of its slots, each with its
// random size, fade, tilt, yaw and side.
sim::Scenario sceneScenario(const DatasetPlan& p, const SignDatasetOptions& opt, bool held_out,
                            int local, const std::map<int, std::string>& keys) {
  sim::Scenario sc = p.base;
  sc.seed = sceneSeed(opt.seed, held_out, local);
  const std::size_t li = static_cast<std::size_t>(local) % p.presets.size();
  sc.lighting = p.presets[li];
  // Traffic changes every full cycle of the presets, so lighting and traffic combine freely.
  sc.traffic.vehicles_per_km =
      kTraffic[(static_cast<std::size_t>(local) / p.presets.size()) % kTraffic.size()];
  sc.name = p.base.name + (held_out ? "_test" : "_train") + std::to_string(local);
  const std::vector<int>& plan = held_out ? p.held_out_classes : p.train_classes;
  std::mt19937_64 g(derive(sc.seed, kSignDraws, 0));
  for (std::size_t j = 0; j < p.slots.size(); ++j) {
    sim::SignPlacement s;
    s.class_key = keys.at(plan[local * p.slots.size() + j]);
    s.edge_id = p.slots[j].edge_id;
    s.pos_m = p.slots[j].pos_m;
    // Every draw is made for every sign, in one order, so the draws do not shift.
    s.left_side = uniform(g, 0.0, 1.0) < kLeftShare;
    s.face_size_m = kFaceSizes_m[below(g, kFaceSizes_m.size())];
    s.fade = uniform(g, 0.0, 0.4);
    s.tilt_deg = uniform(g, -8.0, 8.0);
    s.yaw_deg = uniform(g, -15.0, 15.0);
    s.lateral_offset_m = uniform(g, 0.3, 1.5);
    s.mount_height_m = uniform(g, 1.8, 2.6);
    sc.signs.push_back(s);
  }
  return sc;
}

// Where a scene's samples come from and go.
struct SceneContext {
  int scene = 0;  ///< index over both splits
  bool held_out = false;
  std::string lighting;
};

// The detections of one kept frame matched to a target face, as samples; the frame's counted
// target views.
void collectSamples(const ScenarioWorld& world, const cv::Mat& ids, const pipeline::SignResult& r,
                    const SceneContext& ctx, long frame, SignDataset& d) {
  const auto gt = ground_truth::computeSignGroundTruth(world.signs(), world.camera(), ids);
  for (const auto& g : gt) {
    if (!g.counted) continue;
    const auto shape = ground_truth::targetShape(g.class_id);
    if (!shape) continue;
    ++d.target_views[*shape];
    if (ctx.held_out) ++d.held_out_target_views[*shape];
  }
  const ground_truth::SignFrameScore score = ground_truth::scoreSigns(gt, r.signs);
  for (size_t i = 0; i < r.signs.size(); ++i) {
    if (score.outcomes[i] != ground_truth::DetectionOutcome::kTruePositive) continue;
    const pipeline::SignDetection& det = r.signs[i];
    if (det.crop.empty()) continue;
    const ground_truth::SignGt& m = gt[static_cast<size_t>(score.matched_gt[i])];
    SignSample s;
    s.crop = det.crop.clone();
    s.class_id = m.class_id;
    s.shape = det.shape;
    s.scene = ctx.scene;
    s.frame = frame;
    s.distance_m = m.distance_m;
    s.visible_fraction = m.visible_fraction;
    s.held_out = ctx.held_out;
    s.lighting = ctx.lighting;
    d.samples.push_back(std::move(s));
  }
}

// Drives one scene: the detector sees every frame (it tracks), every frame_step-th frame's
// matched crops are kept. ms: detection + extraction per frame.
void renderScene(const sim::Scenario& sc, long planned, int frame_step, const SceneContext& ctx,
                 Progress& progress, const std::string& label, SignDataset& d,
                 std::vector<double>& ms) {
  ScenarioWorld world(sc);
  // The thesis' detector with extraction, seeded like the harness seeds it from the scene.
  const auto detector = pipeline::makeGaSignDetector(pipeline::SignDetectorParams{}, sc.seed);
  cv::Mat frame, ids;
  long k = 0;
  for (; k < planned; ++k) {
    if (!world.advanceTo(k)) break;
    world.renderColour(frame);
    world.applyEffects(frame);
    const auto t = Clock::now();
    const pipeline::SignResult r = detector->detect(frame);
    ms.push_back(msSince(t));
    if (k % frame_step == 0) {
      world.renderIds(ids);
      collectSamples(world, ids, r, ctx, k, d);
    }
    progress.update(label, k + 1, planned, false, std::to_string(d.samples.size()) + " samples");
  }
  progress.update(label, k, planned, true, std::to_string(d.samples.size()) + " samples");
}

}  // namespace

SignDataset renderSignDataset(const SignDatasetOptions& opt) {
  const DatasetPlan plan = planDataset(opt);
  const std::map<int, std::string> keys = catalogKeys();
  SignDataset d;
  for (SignShape s : {SignShape::kCircle, SignShape::kTriangle})
    d.target_views[s] = d.held_out_target_views[s] = 0;
  std::vector<double> ms;
  Progress progress(opt.progress, "ades", "frames per s");
  const int total_scenes = opt.scenes + opt.test_scenes;
  for (int scene = 0; scene < total_scenes; ++scene) {
    SceneContext ctx;
    ctx.scene = scene;
    ctx.held_out = scene >= opt.scenes;
    const int local = ctx.held_out ? scene - opt.scenes : scene;  // index within its split
    ctx.lighting = plan.lighting[static_cast<std::size_t>(local) % plan.presets.size()];
    const sim::Scenario sc = sceneScenario(plan, opt, ctx.held_out, local, keys);
    const std::string label = "dataset: scene " + std::to_string(scene + 1) + "/" +
                              std::to_string(total_scenes) + " (" + splitName(ctx.held_out) + ", " +
                              ctx.lighting + "): frame";
    progress.restart();
    renderScene(sc, plan.planned, opt.frame_step, ctx, progress, label, d, ms);
  }
  d.detect_ms_median = median(ms);
  return d;
}

// --- Dataset files -----------------------------------------------------------------------------

void writeSignDataset(const SignDataset& d, const std::string& dir_name) {
  const fs::path dir(dir_name);
  fs::create_directories(dir);
  std::ostringstream csv;
  csv << kSamplesHeader << "\n";
  const int n = static_cast<int>(d.samples.size());
  const int rows = std::max(1, (n + kMosaicColumns - 1) / kMosaicColumns);
  cv::Mat mosaic(rows * kCropPx, kMosaicColumns * kCropPx, CV_8UC1, cv::Scalar(255));
  for (int i = 0; i < n; ++i) {
    const SignSample& s = d.samples[i];
    csv << i << ',' << s.class_id << ',' << pipeline::toString(s.shape) << ',' << s.scene << ','
        << s.frame << ',' << fixed(s.distance_m, 3) << ',' << fixed(s.visible_fraction, 4) << ','
        << splitName(s.held_out) << ',' << s.lighting << "\n";
    CV_Assert(s.crop.type() == CV_8UC1 && s.crop.rows == kCropPx && s.crop.cols == kCropPx);
    cv::Mat tile = mosaic(
        cv::Rect((i % kMosaicColumns) * kCropPx, (i / kMosaicColumns) * kCropPx, kCropPx, kCropPx));
    cv::threshold(s.crop, tile, 127, 255, cv::THRESH_BINARY);  // 1-bit: black or white
  }
  nlohmann::json views;
  for (SignShape s : {SignShape::kCircle, SignShape::kTriangle}) {
    auto count = [&](const std::map<SignShape, long>& m) {
      const auto it = m.find(s);
      return it == m.end() ? 0L : it->second;
    };
    views["target_views"][pipeline::toString(s)] = count(d.target_views);
    views["held_out_target_views"][pipeline::toString(s)] = count(d.held_out_target_views);
  }
  views["detect_ms_median"] = num(d.detect_ms_median);
  views["samples"] = n;
  views["crop_px"] = kCropPx;
  views["mosaic_columns"] = kMosaicColumns;

  writeFileAtomically(dir / "samples.csv", csv.str());
  // 1-bit PNG (writePngAtomically takes no encoder flags, so encode here).
  std::vector<uchar> png;
  if (!cv::imencode(".png", mosaic, png, {cv::IMWRITE_PNG_BILEVEL, 1}))
    throw std::runtime_error("cannot encode " + (dir / "crops.png").string());
  writeFileAtomically(dir / "crops.png", std::string(png.begin(), png.end()));
  writeFileAtomically(dir / "views.json", views.dump(2) + "\n");
}

namespace {

// "file:line: field: what"; line <= 0 (a whole file, an image) leaves the line out.
[[noreturn]] void inputError(const std::string& file, long line, const std::string& field,
                             const std::string& what) {
  throw InputError(file + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " + field +
                   ": " + what);
}

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream s(line);
  while (std::getline(s, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

long parseLong(const std::string& text, const std::string& file, long line,
               const std::string& field) {
  std::size_t used = 0;
  long v = 0;
  try {
    v = std::stol(text, &used);
  } catch (const std::exception&) {
    inputError(file, line, field, "expected an integer, got '" + text + "'");
  }
  if (used != text.size()) inputError(file, line, field, "expected an integer, got '" + text + "'");
  return v;
}

double parseDouble(const std::string& text, const std::string& file, long line,
                   const std::string& field) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    inputError(file, line, field, "expected a number, got '" + text + "'");
  }
  if (used != text.size() || !std::isfinite(v))
    inputError(file, line, field, "expected a number, got '" + text + "'");
  return v;
}

// 1-based line of the first occurrence of "key" in a JSON text, 1 when absent.
long jsonKeyLine(const std::string& text, const std::string& key) {
  const auto pos = text.find("\"" + key + "\"");
  if (pos == std::string::npos) return 1;
  return 1 + std::count(text.begin(), text.begin() + static_cast<long>(pos), '\n');
}

// One row of samples.csv (its 9 cells); index_expected: the rows before it.
SignSample parseSampleRow(const std::vector<std::string>& c, const std::string& csv_name,
                          long line_no, std::size_t index_expected) {
  static const char* const fields[] = {
      "index",      "class_id",         "shape", "scene",   "frame",
      "distance_m", "visible_fraction", "split", "lighting"};
  SignSample s;
  const long index = parseLong(c[0], csv_name, line_no, fields[0]);
  if (index != static_cast<long>(index_expected))
    inputError(csv_name, line_no, fields[0],
               "expected " + std::to_string(index_expected) + " (rows in order)");
  s.class_id = static_cast<int>(parseLong(c[1], csv_name, line_no, fields[1]));
  if (sim::findSignClass(s.class_id) == nullptr)
    inputError(csv_name, line_no, fields[1], "unknown catalog id " + c[1]);
  if (c[2] == "circle") {
    s.shape = SignShape::kCircle;
  } else if (c[2] == "triangle") {
    s.shape = SignShape::kTriangle;
  } else {
    inputError(csv_name, line_no, fields[2], "expected circle or triangle, got '" + c[2] + "'");
  }
  s.scene = static_cast<int>(parseLong(c[3], csv_name, line_no, fields[3]));
  s.frame = parseLong(c[4], csv_name, line_no, fields[4]);
  if (s.scene < 0 || s.frame < 0)
    inputError(csv_name, line_no, s.scene < 0 ? fields[3] : fields[4], "must not be negative");
  s.distance_m = parseDouble(c[5], csv_name, line_no, fields[5]);
  if (s.distance_m < 0) inputError(csv_name, line_no, fields[5], "must not be negative");
  s.visible_fraction = parseDouble(c[6], csv_name, line_no, fields[6]);
  if (s.visible_fraction < 0 || s.visible_fraction > 1)
    inputError(csv_name, line_no, fields[6], "expected 0..1, got " + c[6]);
  if (c[7] == "train") {
    s.held_out = false;
  } else if (c[7] == "held_out") {
    s.held_out = true;
  } else {
    inputError(csv_name, line_no, fields[7], "expected train or held_out, got '" + c[7] + "'");
  }
  if (c[8].empty()) inputError(csv_name, line_no, fields[8], "empty");
  s.lighting = c[8];
  return s;
}

void readSamplesCsv(const fs::path& dir, SignDataset& d) {
  const std::string csv_name = (dir / "samples.csv").string();
  std::ifstream csv(csv_name);
  if (!csv) inputError(csv_name, 0, "file", "cannot open");
  std::string line;
  long line_no = 1;
  if (!std::getline(csv, line)) inputError(csv_name, 1, "header", "empty file");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (line != kSamplesHeader)
    inputError(csv_name, 1, "header", std::string("expected '") + kSamplesHeader + "'");
  while (std::getline(csv, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const std::vector<std::string> c = splitCsv(line);
    if (c.size() != 9)
      inputError(csv_name, line_no, "row", "expected 9 fields, got " + std::to_string(c.size()));
    d.samples.push_back(parseSampleRow(c, csv_name, line_no, d.samples.size()));
  }
}

// crops.png: the samples' crops, row-major in sample order.
void readCrops(const fs::path& dir, SignDataset& d) {
  const std::string png_name = (dir / "crops.png").string();
  const cv::Mat mosaic = cv::imread(png_name, cv::IMREAD_GRAYSCALE);
  if (mosaic.empty()) inputError(png_name, 0, "image", "cannot read the PNG");
  const int n = static_cast<int>(d.samples.size());
  const int rows = std::max(1, (n + kMosaicColumns - 1) / kMosaicColumns);
  if (mosaic.cols != kMosaicColumns * kCropPx || mosaic.rows != rows * kCropPx) {
    inputError(png_name, 0, "size",
               "expected " + std::to_string(kMosaicColumns * kCropPx) + "x" +
                   std::to_string(rows * kCropPx) + " px for " + std::to_string(n) +
                   " samples of samples.csv, got " + std::to_string(mosaic.cols) + "x" +
                   std::to_string(mosaic.rows));
  }
  for (int i = 0; i < n; ++i) {
    const cv::Mat tile = mosaic(
        cv::Rect((i % kMosaicColumns) * kCropPx, (i / kMosaicColumns) * kCropPx, kCropPx, kCropPx));
    cv::threshold(tile, d.samples[i].crop, 127, 255, cv::THRESH_BINARY);
  }
}

void readViews(const fs::path& dir, SignDataset& d) {
  const int n = static_cast<int>(d.samples.size());
  const std::string json_name = (dir / "views.json").string();
  std::ifstream jf(json_name);
  if (!jf) inputError(json_name, 0, "file", "cannot open");
  std::ostringstream text;
  text << jf.rdbuf();
  const std::string t = text.str();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(t);
  } catch (const nlohmann::json::parse_error& e) {
    const long l =
        1 + std::count(t.begin(), t.begin() + static_cast<long>(std::min(e.byte, t.size())), '\n');
    inputError(json_name, l, "json", e.what());
  }
  for (const char* group : {"target_views", "held_out_target_views"}) {
    auto& m = std::string(group) == "target_views" ? d.target_views : d.held_out_target_views;
    for (SignShape s : {SignShape::kCircle, SignShape::kTriangle}) {
      const std::string field = std::string(group) + "." + pipeline::toString(s);
      if (!j.is_object() || !j.contains(group) || !j[group].is_object() ||
          !j[group].contains(pipeline::toString(s)))
        inputError(json_name, jsonKeyLine(t, group), field, "missing");
      const auto& v = j[group][pipeline::toString(s)];
      if (!v.is_number_integer() || v.get<long>() < 0)
        inputError(json_name, jsonKeyLine(t, group), field, "expected a count");
      m[s] = v.get<long>();
    }
  }
  if (j.contains("detect_ms_median")) {
    const auto& v = j["detect_ms_median"];
    if (v.is_number()) {
      d.detect_ms_median = v.get<double>();
    } else if (v.is_null()) {
      d.detect_ms_median = NAN;
    } else {
      inputError(json_name, jsonKeyLine(t, "detect_ms_median"), "detect_ms_median",
                 "expected a number");
    }
  }
  if (j.contains("samples") && (!j["samples"].is_number_integer() || j["samples"].get<long>() != n))
    inputError(json_name, jsonKeyLine(t, "samples"), "samples",
               "does not match the " + std::to_string(n) + " rows of samples.csv");
}

}  // namespace

SignDataset readSignDataset(const std::string& dir_name) {
  const fs::path dir(dir_name);
  SignDataset d;
  readSamplesCsv(dir, d);
  readCrops(dir, d);
  readViews(dir, d);
  return d;
}

// --- Model specs ---------------------------------------------------------------------------

namespace {

const char* const kFeatureNames = "grid, polar, surf, hog";
const char* const kClassifierNames = "delta_rule, backprop, lm, svm_linear, svm_poly, svm_rbf";
const char* const kNnKeys = "alpha, lr, epochs, hidden, threshold, grid_crop";
const char* const kSvmKeys = "c, degree, gamma, threshold, grid_crop";

std::string shortNumber(double v) {
  std::ostringstream s;
  s << std::setprecision(6) << v;
  return s.str();
}

}  // namespace

std::string ModelSpec::name() const {
  std::string s =
      std::string(pipeline::toString(features.kind)) + "+" + pipeline::toString(classifier.kind);
  // Settings that differ from the defaults, so the name parses back to this spec.
  const pipeline::ClassifierParams def;
  std::vector<std::string> mods;
  if (pipeline::isNeuralNetwork(classifier.kind)) {
    if (classifier.nn.sigmoid_alpha != def.nn.sigmoid_alpha)
      mods.push_back("alpha=" + shortNumber(classifier.nn.sigmoid_alpha));
    if (classifier.nn.learning_rate != def.nn.learning_rate)
      mods.push_back("lr=" + shortNumber(classifier.nn.learning_rate));
    if (classifier.nn.epochs != def.nn.epochs)
      mods.push_back("epochs=" + std::to_string(classifier.nn.epochs));
    if (classifier.nn.hidden != def.nn.hidden)
      mods.push_back("hidden=" + std::to_string(classifier.nn.hidden));
  } else {
    if (classifier.svm.c != def.svm.c) mods.push_back("c=" + shortNumber(classifier.svm.c));
    if (classifier.svm.degree != def.svm.degree)
      mods.push_back("degree=" + std::to_string(classifier.svm.degree));
    if (classifier.svm.gamma != def.svm.gamma)
      mods.push_back("gamma=" + shortNumber(classifier.svm.gamma));
  }
  if (!std::isnan(classifier.match_threshold))
    mods.push_back("threshold=" + shortNumber(classifier.match_threshold));
  if (features.grid.crop_px != pipeline::GridFeatureParams{}.crop_px)
    mods.push_back("grid_crop=" + std::to_string(features.grid.crop_px));
  for (size_t i = 0; i < mods.size(); ++i) s += (i ? "," : ":") + mods[i];
  return s;
}

ModelSpec parseModelSpec(const std::string& text) {
  const std::string where = "model spec '" + text + "': ";
  const auto colon = text.find(':');
  const std::string base = text.substr(0, colon);
  const auto plus = base.find('+');
  if (plus == std::string::npos || base.find('+', plus + 1) != std::string::npos)
    throw InputError(where + "expected FEATURE+CLASSIFIER[:key=value,...] (features: " +
                     kFeatureNames + "; classifiers: " + kClassifierNames + ")");
  ModelSpec spec;
  const std::string f = base.substr(0, plus), c = base.substr(plus + 1);
  const auto fk = pipeline::parseSignFeatureKind(f);
  if (!fk)
    throw InputError(where + "unknown feature '" + f + "' (accepted: " + kFeatureNames + ")");
  const auto ck = pipeline::parseClassifierKind(c);
  if (!ck)
    throw InputError(where + "unknown classifier '" + c + "' (accepted: " + kClassifierNames + ")");
  spec.features.kind = *fk;
  spec.classifier.kind = *ck;
  if (colon == std::string::npos) return spec;

  const bool nn = pipeline::isNeuralNetwork(*ck);
  std::istringstream mods(text.substr(colon + 1));
  std::string mod;
  while (std::getline(mods, mod, ',')) {
    const auto eq = mod.find('=');
    const std::string key = mod.substr(0, eq);
    const std::string value = eq == std::string::npos ? "" : mod.substr(eq + 1);
    const std::string accepted =
        std::string("(accepted for ") + c + ": " + (nn ? kNnKeys : kSvmKeys) + ")";
    double v = 0;
    std::size_t used = 0;
    try {
      v = std::stod(value, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (eq == std::string::npos || used == 0 || used != value.size() || !std::isfinite(v))
      throw InputError(where + "'" + mod + "': expected key=number " + accepted);
    auto positiveInt = [&]() {
      if (v < 1 || v != std::floor(v))
        throw InputError(where + key + ": expected a positive integer, got " + value);
      return static_cast<int>(v);
    };
    auto positive = [&]() {
      if (!(v > 0)) throw InputError(where + key + ": expected a positive number, got " + value);
      return v;
    };
    if (nn && key == "alpha") {
      spec.classifier.nn.sigmoid_alpha = positive();
    } else if (nn && key == "lr") {
      spec.classifier.nn.learning_rate = positive();
    } else if (nn && key == "epochs") {
      spec.classifier.nn.epochs = positiveInt();
    } else if (nn && key == "hidden") {
      spec.classifier.nn.hidden = positiveInt();
    } else if (!nn && key == "c") {
      spec.classifier.svm.c = positive();
    } else if (!nn && key == "degree") {
      spec.classifier.svm.degree = positiveInt();
    } else if (!nn && key == "gamma") {
      spec.classifier.svm.gamma = positive();
    } else if (key == "threshold") {
      spec.classifier.match_threshold = v;  // any real: SVM margins may be negative
    } else if (key == "grid_crop") {
      spec.features.grid.crop_px = positiveInt();
    } else {
      throw InputError(where + "unknown setting '" + key + "' " + accepted);
    }
  }
  return spec;
}

// --- Training and evaluation ---------------------------------------------------------------

pipeline::SignClassificationModel trainModel(const SignDataset& d, const ModelSpec& spec,
                                             const std::vector<pipeline::SignShape>& shapes,
                                             bool progress) {
  pipeline::SignClassificationModel model;
  const std::map<int, std::string> keys = catalogKeys();
  std::ostringstream note;
  note << "ades train: " << spec.name() << " on the training split of a rendered dataset ("
       << d.samples.size() << " samples in all)";
  for (SignShape s : shapes) {
    std::vector<cv::Mat> crops;
    std::vector<int> ids;
    for (const auto& x : d.samples) {
      if (x.held_out || x.shape != s) continue;
      crops.push_back(x.crop);
      ids.push_back(x.class_id);
    }
    if (crops.empty()) continue;
    if (progress) {
      std::vector<int> distinct = ids;
      std::sort(distinct.begin(), distinct.end());
      distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
      status(true, "training " + spec.name() + " " + pipeline::toString(s) + " (" +
                       std::to_string(crops.size()) + " samples, " +
                       std::to_string(distinct.size()) + " classes)...");
    }
    const pipeline::TrainingReport r =
        model.train(s, crops, ids, keys, spec.features, spec.classifier);
    note << "; " << pipeline::toString(s) << ": " << r.samples << " samples (" << r.skipped
         << " without features), " << model.part(s).class_ids.size() << " classes, " << r.epochs
         << " epochs, training error " << r.train_error << ", misclassified "
         << fixed(100 * r.train_misclassified, 2) << " %, " << fixed(r.seconds, 1) << " s";
    std::ostringstream error;
    error << r.train_error;
    status(progress, "  done in " + fixed(r.seconds, 1) + " s: training error " + error.str() +
                         ", misclassified " + fixed(100 * r.train_misclassified, 2) + " %");
  }
  model.note() = note.str();
  return model;
}

SignEvaluation evaluateModel(const pipeline::SignClassificationModel& model,
                             const std::vector<const SignSample*>& samples) {
  SignEvaluation ev;
  std::vector<double> ms;
  ms.reserve(samples.size());
  for (const SignSample* s : samples) {
    const auto t = Clock::now();
    const pipeline::SignClassification c = model.classify(s->crop, s->shape);
    ms.push_back(msSince(t));
    ev.acc.addSample(s->shape, s->class_id, c.class_id);
  }
  ev.ms_per_sign = median(ms);
  return ev;
}

// --- ades train ----------------------------------------------------------------------------

SignDataset loadOrRenderSignDataset(const TrainOptions& opt, std::string* dir_used) {
  const fs::path out(opt.out_dir);
  if (!opt.dataset_dir.empty() && fs::exists(fs::path(opt.dataset_dir) / "samples.csv")) {
    status(opt.progress, "reading the dataset in " + opt.dataset_dir);
    if (dir_used) *dir_used = opt.dataset_dir;
    return readSignDataset(opt.dataset_dir);
  }
  const std::string dir = opt.dataset_dir.empty() ? (out / "dataset").string() : opt.dataset_dir;
  SignDatasetOptions data = opt.data;
  data.progress = opt.progress;
  const auto t = Clock::now();
  SignDataset d = renderSignDataset(data);
  writeSignDataset(d, dir);
  status(opt.progress, "rendered " + std::to_string(d.samples.size()) + " samples in " +
                           fixed(msSince(t) / 1000.0, 0) + " s, wrote them to " + dir);
  if (dir_used) *dir_used = dir;
  return d;
}

namespace {

nlohmann::json datasetSummaryJson(const SignDataset& d, const std::string& dir) {
  const std::map<int, std::string> keys = catalogKeys();
  std::map<int, std::array<long, 2>> per_class;
  long train = 0, held = 0;
  for (const auto& s : d.samples) {
    ++per_class[s.class_id][s.held_out ? 1 : 0];
    ++(s.held_out ? held : train);
  }
  nlohmann::json classes = nlohmann::json::array();
  for (const auto& [id, n] : per_class) {
    const auto shape = ground_truth::targetShape(id);
    classes.push_back({{"id", id},
                       {"key", keys.count(id) ? keys.at(id) : std::to_string(id)},
                       {"shape", shape ? pipeline::toString(*shape) : "other"},
                       {"train", n[0]},
                       {"held_out", n[1]}});
  }
  nlohmann::json j = {{"dir", dir},
                      {"samples", d.samples.size()},
                      {"train", train},
                      {"held_out", held},
                      {"detect_ms_median", num(d.detect_ms_median)},
                      {"classes", classes}};
  // Crops without a black pixel give no features: every model calls them unknown.
  std::map<SignShape, std::array<long, 2>> blank;
  for (const auto& s : d.samples)
    if (!s.crop.empty() && cv::countNonZero(s.crop) == static_cast<int>(s.crop.total()))
      ++blank[s.shape][s.held_out ? 1 : 0];
  for (SignShape s : {SignShape::kCircle, SignShape::kTriangle}) {
    j["blank_crops"]["train"][pipeline::toString(s)] = blank[s][0];
    j["blank_crops"]["held_out"][pipeline::toString(s)] = blank[s][1];
    const auto tv = d.target_views.find(s), hv = d.held_out_target_views.find(s);
    j["target_views"][pipeline::toString(s)] = tv == d.target_views.end() ? 0 : tv->second;
    j["held_out_target_views"][pipeline::toString(s)] =
        hv == d.held_out_target_views.end() ? 0 : hv->second;
  }
  return j;
}

}  // namespace

void runTrain(const TrainOptions& opt, std::ostream& os) {
  // Every spec is checked before anything is rendered.
  std::vector<ModelSpec> specs;
  for (const auto& m : opt.models) {
    ModelSpec s = parseModelSpec(m);
    if (opt.epochs) s.classifier.nn.epochs = *opt.epochs;
    specs.push_back(s);
  }
  if (specs.empty()) throw InputError("--models: no model spec given");

  std::string dataset_dir;
  const SignDataset d = loadOrRenderSignDataset(opt, &dataset_dir);
  const fs::path out(opt.out_dir);
  fs::create_directories(out);
  const std::map<int, std::string> keys = catalogKeys();
  std::vector<const SignSample*> held;
  for (const auto& s : d.samples)
    if (s.held_out) held.push_back(&s);

  nlohmann::json report = {{"dataset", datasetSummaryJson(d, dataset_dir)},
                           {"models", nlohmann::json::array()}};
  const auto& ds = report["dataset"];
  os << "dataset " << dataset_dir << ": " << d.samples.size() << " samples (train "
     << ds["train"].get<long>() << ", held-out " << ds["held_out"].get<long>() << "), "
     << ds["classes"].size() << " classes; detection + extraction " << fixed(d.detect_ms_median, 2)
     << " ms per frame (median)\n";
  os << "held-out crops without a black pixel (no features: the blank class if a model learnt "
        "one, else unknown): circle "
     << ds["blank_crops"]["held_out"]["circle"].get<long>() << ", triangle "
     << ds["blank_crops"]["held_out"]["triangle"].get<long>() << "\n\n";
  os << std::left << std::setw(26) << "model" << std::setw(10) << "shape" << std::right
     << std::setw(8) << "classes" << std::setw(8) << "train" << std::setw(10) << "held-out"
     << std::setw(9) << "error" << std::setw(9) << "unknown" << std::setw(11) << "train err"
     << std::setw(11) << "train mis" << std::setw(9) << "s" << std::setw(10) << "ms/sign"
     << "\n";
  for (const ModelSpec& spec : specs) {
    const std::string name = spec.name();
    const pipeline::SignClassificationModel model =
        trainModel(d, spec, {SignShape::kCircle, SignShape::kTriangle}, opt.progress);
    const fs::path model_file = out / (name + ".model");
    saveSignModel(model, model_file.string());
    const SignEvaluation ev = evaluateModel(model, held);
    nlohmann::json mj = {{"spec", name}, {"file", model_file.string()}};
    for (SignShape s : {SignShape::kCircle, SignShape::kTriangle}) {
      if (!model.has(s)) continue;
      const pipeline::SignShapeModel& part = model.part(s);
      const ground_truth::ClassificationTotals t = ev.acc.totals(s);
      const std::string stem = "confusion_" + name + "_" + pipeline::toString(s);
      writeFileAtomically(out / (stem + ".csv"),
                          ground_truth::confusionCsv(ev.acc.confusion(s), part.class_ids, keys));
      writePngAtomically(out / (stem + ".png"),
                         renderConfusionImage(ev.acc.confusion(s), part.class_ids, keys));
      const long views = d.held_out_target_views.count(s) ? d.held_out_target_views.at(s) : 0;
      const double system_error = views ? 1.0 - double(t.correct) / views : NAN;
      mj[pipeline::toString(s)] = {{"classes", part.class_ids.size()},
                                   {"train_samples", part.report.samples},
                                   {"train_skipped", part.report.skipped},
                                   {"held_out_n", t.n},
                                   {"held_out_correct", t.correct},
                                   {"error_rate", num(t.errorRate())},
                                   {"unknown", t.unknown},
                                   {"train_error", num(part.report.train_error)},
                                   {"train_misclassified", num(part.report.train_misclassified)},
                                   {"epochs", part.report.epochs},
                                   {"seconds", num(part.report.seconds)},
                                   {"ms_per_sign", num(ev.ms_per_sign)},
                                   {"held_out_target_views", views},
                                   {"system_error_rate", num(system_error)}};
      os << std::left << std::setw(26) << name << std::setw(10) << pipeline::toString(s)
         << std::right << std::setw(8) << part.class_ids.size() << std::setw(8)
         << part.report.samples << std::setw(10) << t.n << std::setw(9)
         << (fixed(100 * t.errorRate(), 1) + "%") << std::setw(9)
         << (t.n ? fixed(100.0 * t.unknown / t.n, 1) + "%" : "n/a") << std::setw(11)
         << fixed(part.report.train_error, 5) << std::setw(11)
         << (fixed(100 * part.report.train_misclassified, 1) + "%") << std::setw(9)
         << fixed(part.report.seconds, 1) << std::setw(10) << fixed(ev.ms_per_sign, 3) << "\n";
    }
    report["models"].push_back(mj);
  }
  writeFileAtomically(out / "report.json", report.dump(2) + "\n");
  os << "\nwrote <model>.model, confusion_<model>_<shape>.{csv,png} and report.json to "
     << opt.out_dir << "\n";
}

}  // namespace ades::harness
