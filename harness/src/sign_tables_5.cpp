// Tables 5.1-5.5 of the thesis (`ades bench tables --chapter 5`): the classifiers trained on one
// rendered dataset, in the thesis' layout, our measurements beside its figures.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "ades/ground_truth/sign_scoring.hpp"
#include "ades/harness/sign_training.hpp"
#include "ades/sim/sign_catalog.hpp"
#include "atomic_write.hpp"
#include "report_format.hpp"

namespace fs = std::filesystem;

namespace ades::harness {

namespace {

using pipeline::ClassifierKind;
using pipeline::SignFeatureKind;
using pipeline::SignShape;

// Training errors span 1e-6 to 1: small ones in scientific notation, as the thesis prints them.
std::string small(double v) {
  if (!std::isfinite(v)) return "n/a";
  if (v != 0 && std::fabs(v) < 0.01) {
    char b[32];
    std::snprintf(b, sizeof b, "%.1e", v);
    return b;
  }
  return fixed(v, 3);
}

std::string pct(double v) {
  return std::isfinite(v) ? fixed(100 * v, 1) + " %" : "n/a";
}

ModelSpec makeSpec(SignFeatureKind f, ClassifierKind c, double alpha = 1.0) {
  ModelSpec s;
  s.features.kind = f;
  s.classifier.kind = c;
  s.classifier.nn.sigmoid_alpha = alpha;
  return s;
}

const char* featureTitle(SignFeatureKind k) {
  switch (k) {
    case SignFeatureKind::kGrid:
      return "12x12 Grid";
    case SignFeatureKind::kSurf:
      return "SURF";
    case SignFeatureKind::kPolar:
      return "Polar (8)";
    case SignFeatureKind::kHog:
      return "HOG";
  }
  return "?";
}

const char* classifierTitle(ClassifierKind k) {
  switch (k) {
    case ClassifierKind::kDeltaRule:
      return "Delta Rule";
    case ClassifierKind::kBackprop:
      return "Backpropagation";
    case ClassifierKind::kLevenbergMarquardt:
      return "Levenberg-Marquardt";
    case ClassifierKind::kSvmLinear:
      return "SVM linear";
    case ClassifierKind::kSvmPoly:
      return "SVM poly 3";
    case ClassifierKind::kSvmRbf:
      return "SVM RBF";
  }
  return "?";
}

// One trained shape part and its held-out evaluation.
struct Trained {
  std::string spec;
  pipeline::TrainingReport report;
  int classes = 0;
  int inputs = 0;
  ground_truth::ClassificationTotals held_out;
  double ms_per_sign = NAN;  ///< ms, median
};

// Trains each distinct (spec, shape) once, whatever tables use it.
class Trainer {
 public:
  Trainer(const SignDataset& d, std::optional<int> epochs, bool progress)
      : d_(d), epochs_(epochs), progress_(progress) {
    for (const auto& s : d.samples)
      if (s.held_out) held_[s.shape].push_back(&s);
  }

  const Trained& get(ModelSpec spec, SignShape shape) {
    if (epochs_) spec.classifier.nn.epochs = *epochs_;
    const auto key = std::make_pair(spec.name(), shape);
    if (const auto it = cache_.find(key); it != cache_.end()) return it->second;
    const pipeline::SignClassificationModel model = trainModel(d_, spec, {shape}, progress_);
    Trained t;
    t.spec = key.first;
    t.inputs = pipeline::featureLength(spec.features);
    if (model.has(shape)) {
      t.report = model.part(shape).report;
      t.classes = static_cast<int>(model.part(shape).class_ids.size());
    }
    const SignEvaluation ev = evaluateModel(model, held_[shape]);
    t.held_out = ev.acc.totals(shape);
    t.ms_per_sign = ev.ms_per_sign;
    return cache_.emplace(key, t).first->second;
  }

  const std::map<std::pair<std::string, SignShape>, Trained>& all() const { return cache_; }

 private:
  const SignDataset& d_;
  std::optional<int> epochs_;
  bool progress_;
  std::map<SignShape, std::vector<const SignSample*>> held_;
  std::map<std::pair<std::string, SignShape>, Trained> cache_;
};

struct Table {
  std::string title;
  std::vector<std::string> header;  ///< column names, the first is the row label's
  std::vector<std::vector<std::string>> rows;
  nlohmann::json json;

  std::string md() const {
    std::ostringstream s;
    s << "### " << title << "\n\n|";
    for (const auto& h : header) s << " " << h << " |";
    s << "\n|";
    for (size_t i = 0; i < header.size(); ++i) s << "---|";
    s << "\n";
    for (const auto& r : rows) {
      s << "|";
      for (const auto& c : r) s << " " << c << " |";
      s << "\n";
    }
    return s.str();
  }
  std::string csv() const {
    std::ostringstream s;
    auto line = [&](const std::vector<std::string>& r) {
      for (size_t i = 0; i < r.size(); ++i) {
        std::string c = r[i];
        if (c.find(',') != std::string::npos) c = "\"" + c + "\"";
        s << (i ? "," : "") << c;
      }
      s << "\n";
    };
    line(header);
    for (const auto& r : rows) line(r);
    return s.str();
  }
};

// --- Tables 5.1 and 5.2: network training --------------------------------------------------

struct NnColumn {
  ModelSpec spec;
  double thesis_error;  ///< NaN: not a thesis column
};

// A table with one column per spec: numbered for the thesis' columns, "ours: <spec>" for ours.
// Trains (or reuses) every column's model; row() adds a labelled row of per-column cells.
template <class Column>
struct SpecTable {
  SpecTable(Trainer& tr, const std::string& title, SignShape shape,
            const std::vector<Column>& columns)
      : cols(columns) {
    t.title = title;
    t.header = {""};
    for (size_t i = 0; i < cols.size(); ++i)
      t.header.push_back(std::isfinite(cols[i].thesis_error) ? std::to_string(i + 1)
                                                             : "ours: " + cols[i].spec.name());
    for (const auto& c : cols) res.push_back(&tr.get(c.spec, shape));
  }
  template <class Cell>
  void row(const std::string& label, Cell cell) {
    std::vector<std::string> r{label};
    for (size_t i = 0; i < cols.size(); ++i) r.push_back(cell(i));
    t.rows.push_back(r);
  }
  const std::vector<Column>& cols;
  Table t;
  std::vector<const Trained*> res;
};

Table nnTrainingTable(Trainer& tr, const std::string& title, SignShape shape,
                      const std::vector<NnColumn>& cols) {
  SpecTable<NnColumn> st(tr, title, shape, cols);
  Table& t = st.t;
  const std::vector<const Trained*>& res = st.res;
  auto row = [&](const std::string& label, auto cell) { st.row(label, cell); };
  row("Feature Extraction", [&](size_t i) { return featureTitle(cols[i].spec.features.kind); });
  row("Learning Scheme", [&](size_t i) { return classifierTitle(cols[i].spec.classifier.kind); });
  row("Sigmoid Alpha",
      [&](size_t i) { return fixed(cols[i].spec.classifier.nn.sigmoid_alpha, 1); });
  row("Learning Rate",
      [&](size_t i) { return fixed(cols[i].spec.classifier.nn.learning_rate, 1); });
  row("Epoch Number", [&](size_t i) { return std::to_string(res[i]->report.epochs); });
  row("Number of Inputs", [&](size_t i) { return std::to_string(res[i]->inputs); });
  row("Number of Outputs", [&](size_t i) { return std::to_string(res[i]->classes); });
  row("Training samples", [&](size_t i) { return std::to_string(res[i]->report.samples); });
  row("Error rate (training error, AForge-style)",
      [&](size_t i) { return small(res[i]->report.train_error); });
  row("Training misclassification",
      [&](size_t i) { return pct(res[i]->report.train_misclassified); });
  row("Held-out error rate", [&](size_t i) { return pct(res[i]->held_out.errorRate()); });
  row("Training seconds", [&](size_t i) { return fixed(res[i]->report.seconds, 1); });
  row("Thesis: error rate", [&](size_t i) {
    return std::isfinite(cols[i].thesis_error) ? small(cols[i].thesis_error) : std::string("");
  });
  t.json = {
      {"title", title}, {"shape", pipeline::toString(shape)}, {"columns", nlohmann::json::array()}};
  for (size_t i = 0; i < cols.size(); ++i) {
    const Trained& r = *res[i];
    t.json["columns"].push_back({{"spec", r.spec},
                                 {"thesis_column", std::isfinite(cols[i].thesis_error)},
                                 {"epochs", r.report.epochs},
                                 {"inputs", r.inputs},
                                 {"outputs", r.classes},
                                 {"train_samples", r.report.samples},
                                 {"train_error", num(r.report.train_error)},
                                 {"train_misclassified", num(r.report.train_misclassified)},
                                 {"held_out_n", r.held_out.n},
                                 {"held_out_error_rate", num(r.held_out.errorRate())},
                                 {"seconds", num(r.report.seconds)},
                                 {"thesis_error", num(cols[i].thesis_error)}});
  }
  return t;
}

// --- Tables 5.3 and 5.4: classification of properly detected signs -------------------------

struct ClsColumn {
  const char* method;  ///< the thesis' "Classification Method" cell
  ModelSpec spec;
  double thesis_ms, thesis_error;  ///< NaN: not a thesis column; error in percent
};

Table classificationTable(Trainer& tr, const std::string& title, SignShape shape,
                          const std::vector<ClsColumn>& cols) {
  SpecTable<ClsColumn> st(tr, title, shape, cols);
  Table& t = st.t;
  const std::vector<const Trained*>& res = st.res;
  auto row = [&](const std::string& label, auto cell) { st.row(label, cell); };
  row("Classification Method", [&](size_t i) { return std::string(cols[i].method); });
  row("Feature Extraction", [&](size_t i) { return featureTitle(cols[i].spec.features.kind); });
  row("Milliseconds per sign (median)", [&](size_t i) { return fixed(res[i]->ms_per_sign, 3); });
  row("Error rate (held-out, properly detected)",
      [&](size_t i) { return pct(res[i]->held_out.errorRate()); });
  row("Of which unknown", [&](size_t i) {
    const auto& h = res[i]->held_out;
    return h.n ? pct(double(h.unknown) / h.n) : std::string("n/a");
  });
  row("Held-out signs", [&](size_t i) { return std::to_string(res[i]->held_out.n); });
  row("Thesis: milliseconds per frame", [&](size_t i) {
    return std::isfinite(cols[i].thesis_ms) ? fixed(cols[i].thesis_ms, 0) : std::string("");
  });
  row("Thesis: error rate", [&](size_t i) {
    return std::isfinite(cols[i].thesis_error) ? fixed(cols[i].thesis_error, 0) + " %"
                                               : std::string("");
  });
  t.json = {
      {"title", title}, {"shape", pipeline::toString(shape)}, {"columns", nlohmann::json::array()}};
  for (size_t i = 0; i < cols.size(); ++i) {
    const Trained& r = *res[i];
    t.json["columns"].push_back({{"spec", r.spec},
                                 {"method", cols[i].method},
                                 {"thesis_column", std::isfinite(cols[i].thesis_error)},
                                 {"ms_per_sign", num(r.ms_per_sign)},
                                 {"held_out_n", r.held_out.n},
                                 {"held_out_correct", r.held_out.correct},
                                 {"held_out_unknown", r.held_out.unknown},
                                 {"error_rate", num(r.held_out.errorRate())},
                                 {"thesis_ms", num(cols[i].thesis_ms)},
                                 {"thesis_error_percent", num(cols[i].thesis_error)}});
  }
  return t;
}

// --- Table 5.5: detection and classification ------------------------------------------------

struct SystemColumn {
  const char* method;
  ModelSpec spec;
  double thesis_ms[2], thesis_error[2];  ///< circle, triangle; error in percent
};

Table systemTable(Trainer& tr, const SignDataset& d, const std::string& title,
                  const std::vector<SystemColumn>& cols) {
  Table t;
  t.title = title;
  t.header = {"", "shape"};
  for (size_t i = 0; i < cols.size(); ++i) t.header.push_back(std::to_string(i + 1));
  t.json = {{"title", title},
            {"detect_ms_median", num(d.detect_ms_median)},
            {"shapes", nlohmann::json::object()}};
  for (int si = 0; si < 2; ++si) {
    const SignShape shape = si == 0 ? SignShape::kCircle : SignShape::kTriangle;
    const char* sname = si == 0 ? "CIRCULAR" : "TRIANGULAR";
    const long views = d.held_out_target_views.count(shape) ? d.held_out_target_views.at(shape) : 0;
    std::vector<const Trained*> res;
    for (const auto& c : cols) res.push_back(&tr.get(c.spec, shape));
    auto row = [&](const std::string& label, auto cell) {
      std::vector<std::string> r{label, sname};
      for (size_t i = 0; i < cols.size(); ++i) r.push_back(cell(i));
      t.rows.push_back(r);
    };
    auto system = [&](size_t i) {
      return views ? 1.0 - double(res[i]->held_out.correct) / views : NAN;
    };
    auto ms = [&](size_t i) { return d.detect_ms_median + res[i]->ms_per_sign; };
    row("Classification Method", [&](size_t i) { return std::string(cols[i].method); });
    row("Feature Extraction", [&](size_t i) { return featureTitle(cols[i].spec.features.kind); });
    row("Milliseconds per frame (detection + classification)",
        [&](size_t i) { return fixed(ms(i), 2); });
    row("Error rate (1 - right / target views)", [&](size_t i) { return pct(system(i)); });
    row("Thesis: milliseconds per frame",
        [&](size_t i) { return fixed(cols[i].thesis_ms[si], 0); });
    row("Thesis: error rate", [&](size_t i) { return fixed(cols[i].thesis_error[si], 0) + " %"; });
    nlohmann::json sj = {{"held_out_target_views", views}, {"columns", nlohmann::json::array()}};
    for (size_t i = 0; i < cols.size(); ++i)
      sj["columns"].push_back({{"spec", res[i]->spec},
                               {"method", cols[i].method},
                               {"ms_per_frame", num(ms(i))},
                               {"held_out_correct", res[i]->held_out.correct},
                               {"held_out_detected", res[i]->held_out.n},
                               {"system_error_rate", num(system(i))},
                               {"thesis_ms", cols[i].thesis_ms[si]},
                               {"thesis_error_percent", cols[i].thesis_error[si]}});
    t.json["shapes"][pipeline::toString(shape)] = sj;
  }
  return t;
}

}  // namespace

void runChapter5Tables(const Chapter5TableOptions& opt, std::ostream& os) {
  std::string dataset_dir;
  const SignDataset d = loadOrRenderSignDataset(opt.train, &dataset_dir);
  Trainer tr(d, opt.train.epochs, opt.train.progress);
  const double na = NAN;
  using F = SignFeatureKind;
  using C = ClassifierKind;

  long train = 0, held = 0;
  std::map<SignShape, std::set<int>> classes;
  std::map<SignShape, long> blank_held;  // no black pixel: no features (a blank class or unknown)
  for (const auto& s : d.samples) {
    ++(s.held_out ? held : train);
    classes[s.shape].insert(s.class_id);
    if (s.held_out && cv::countNonZero(s.crop) == static_cast<int>(s.crop.total()))
      ++blank_held[s.shape];
  }
  std::ostringstream scope;
  scope << " (ours: " << train << " training / " << held << " held-out crops of " << dataset_dir
        << "; detection " << fixed(d.detect_ms_median, 2) << " ms per frame; ms on one core)";

  const ModelSpec nn_grid = makeSpec(F::kGrid, C::kDeltaRule, 1.0);
  const ModelSpec nn_surf = makeSpec(F::kSurf, C::kDeltaRule, 6.0);  // the thesis' best SURF α
  const ModelSpec svm_grid = makeSpec(F::kGrid, C::kSvmPoly);
  const ModelSpec svm_surf = makeSpec(F::kSurf, C::kSvmPoly);
  const std::vector<NnColumn> extras_nn = {{makeSpec(F::kGrid, C::kBackprop), na},
                                           {makeSpec(F::kGrid, C::kLevenbergMarquardt), na},
                                           {makeSpec(F::kPolar, C::kDeltaRule), na}};
  auto withExtras = [&](std::vector<NnColumn> v) {
    v.insert(v.end(), extras_nn.begin(), extras_nn.end());
    return v;
  };
  std::vector<Table> tables;
  tables.push_back(nnTrainingTable(
      tr, "Table 5.1. NN-train error rates for circular sign classification" + scope.str(),
      SignShape::kCircle,
      withExtras({{nn_grid, 7.8e-6},
                  {makeSpec(F::kGrid, C::kDeltaRule, 2.0), 0.998},
                  {nn_surf, 0.001},
                  {makeSpec(F::kSurf, C::kDeltaRule, 1.0), 0.003}})));
  tables.push_back(nnTrainingTable(
      tr, "Table 5.2. NN-train error rates for triangular sign classification" + scope.str(),
      SignShape::kTriangle,
      withExtras({{nn_grid, 2.2e-6},
                  {makeSpec(F::kGrid, C::kDeltaRule, 3.0), 0.5},
                  {nn_surf, 1.7e-6},
                  {makeSpec(F::kSurf, C::kDeltaRule, 3.0), 7.3e-6}})));
  const std::vector<ClsColumn> extras_cls = {
      {"SVM", makeSpec(F::kGrid, C::kSvmLinear), na, na},
      {"SVM", makeSpec(F::kGrid, C::kSvmRbf), na, na},
      {"SVM (peer)", makeSpec(F::kHog, C::kSvmLinear), na, na},
      {"NN", makeSpec(F::kPolar, C::kDeltaRule), na, na}};
  auto clsColumns = [&](const double(&ms)[4], const double(&err)[4]) {
    std::vector<ClsColumn> v = {{"NN", nn_grid, ms[0], err[0]},
                                {"NN", nn_surf, ms[1], err[1]},
                                {"SVM", svm_grid, ms[2], err[2]},
                                {"SVM", svm_surf, ms[3], err[3]}};
    v.insert(v.end(), extras_cls.begin(), extras_cls.end());
    return v;
  };
  tables.push_back(classificationTable(
      tr, "Table 5.3. Classification success rate of circular signs" + scope.str(),
      SignShape::kCircle, clsColumns({5, 115, 10, 120}, {9, 18, 20, 25})));
  tables.push_back(classificationTable(
      tr, "Table 5.4. Classification success rate of triangular signs" + scope.str(),
      SignShape::kTriangle, clsColumns({3, 113, 6, 125}, {7, 7, 9, 15})));
  tables.push_back(systemTable(tr, d, "Table 5.5. Overall system performance" + scope.str(),
                               {{"NN", nn_grid, {14, 12}, {14, 11}},
                                {"NN", nn_surf, {124, 122}, {22, 11}},
                                {"SVM", svm_grid, {19, 15}, {24, 13}},
                                {"SVM", svm_surf, {129, 134}, {29, 19}}}));

  fs::create_directories(opt.out_dir);
  const fs::path dir(opt.out_dir);
  nlohmann::json j = {{"dataset",
                       {{"dir", dataset_dir},
                        {"train", train},
                        {"held_out", held},
                        {"circle_classes", classes[SignShape::kCircle].size()},
                        {"triangle_classes", classes[SignShape::kTriangle].size()},
                        {"detect_ms_median", num(d.detect_ms_median)},
                        {"held_out_blank_crops",
                         {{"circle", blank_held[SignShape::kCircle]},
                          {"triangle", blank_held[SignShape::kTriangle]}}}}},
                      {"tables", nlohmann::json::array()}};
  for (size_t i = 0; i < tables.size(); ++i) {
    const std::string stem = "table_5_" + std::to_string(i + 1);
    writeFileAtomically(dir / (stem + ".md"), tables[i].md());
    writeFileAtomically(dir / (stem + ".csv"), tables[i].csv());
    j["tables"].push_back(tables[i].json);
    os << tables[i].md() << "\n";
  }
  writeFileAtomically(dir / "tables_5.json", j.dump(2) + "\n");
  os << "Held-out crops without a black pixel (no features: a model's blank class when it "
        "learnt one, else unknown): circle "
     << blank_held[SignShape::kCircle] << ", triangle " << blank_held[SignShape::kTriangle]
     << ".\n";
  os << "wrote table_5_{1..5}.{md,csv} and tables_5.json to " << opt.out_dir << " ("
     << tr.all().size() << " shape models trained)\n";
}

}  // namespace ades::harness
