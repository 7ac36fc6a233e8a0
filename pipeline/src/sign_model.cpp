// A trained sign classification model (thesis Chapter 5) and its file format: a small text
// header (magic, format version, body length, FNV-1a 64 of the body) and a cv::FileStorage
// YAML body. Everything is checked before a model is returned, so a bad file never half-loads.
#include "ades/pipeline/sign_model.hpp"

#include <algorithm>
#include <cstdio>
#include <exception>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

namespace ades::pipeline {
namespace {

constexpr const char* kMagic = "ADES-SIGN-MODEL";
constexpr SignShape kShapes[] = {SignShape::kCircle, SignShape::kTriangle};

std::uint64_t fnv1a64(const std::string& s) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (const unsigned char c : s) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  return h;
}

std::string hex16(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

/// Reads the fields of one map node strictly; errors name the path and the field.
class FieldReader {
 public:
  FieldReader(cv::FileNode node, std::string path)
      : node_(std::move(node)), path_(std::move(path)) {
    if (!node_.isMap()) throw std::runtime_error(path_ + ": missing or malformed map");
  }

  int i(const std::string& name) const {
    const cv::FileNode n = node_[name];
    if (n.empty() || !n.isInt()) throw error(name);
    return int(n);
  }
  double d(const std::string& name) const {
    const cv::FileNode n = node_[name];
    if (n.empty() || !(n.isReal() || n.isInt())) throw error(name);
    return double(n);
  }
  bool b(const std::string& name) const {
    const int v = i(name);
    if (v != 0 && v != 1) throw error(name);
    return v == 1;
  }
  std::string s(const std::string& name) const {
    const cv::FileNode n = node_[name];
    if (n.empty() || !n.isString()) throw error(name);
    return std::string(n);
  }
  std::uint64_t u64(const std::string& name) const {
    // Kept as decimal text: cv::FileStorage integers are 32-bit.
    const std::string t = s(name);
    if (t.empty() || t.find_first_not_of("0123456789") != std::string::npos) throw error(name);
    try {
      return std::stoull(t);
    } catch (const std::exception&) {
      throw error(name);
    }
  }
  std::vector<int> ints(const std::string& name) const {
    const cv::FileNode n = node_[name];
    if (n.empty() || !n.isSeq()) throw error(name);
    std::vector<int> out;
    for (const cv::FileNode& e : n) {
      if (!e.isInt()) throw error(name);
      out.push_back(int(e));
    }
    return out;
  }
  std::vector<std::string> strings(const std::string& name) const {
    const cv::FileNode n = node_[name];
    if (n.empty() || !n.isSeq()) throw error(name);
    std::vector<std::string> out;
    for (const cv::FileNode& e : n) {
      if (!e.isString()) throw error(name);
      out.push_back(std::string(e));
    }
    return out;
  }
  FieldReader map(const std::string& name) const {
    const cv::FileNode n = node_[name];
    if (n.empty() || !n.isMap()) throw error(name);
    return FieldReader(n, path_ + "." + name);
  }
  const cv::FileNode& node() const { return node_; }
  const std::string& path() const { return path_; }

  std::runtime_error error(const std::string& name) const {
    return std::runtime_error(path_ + ": missing or malformed field '" + name + "'");
  }

 private:
  cv::FileNode node_;
  std::string path_;
};

void writeFeatures(cv::FileStorage& fs, const SignFeatureParams& f) {
  fs << "features"
     << "{";
  fs << "kind" << toString(f.kind);
  switch (f.kind) {
    case SignFeatureKind::kGrid:
      fs << "crop_px" << f.grid.crop_px << "cells" << f.grid.cells;
      break;
    case SignFeatureKind::kPolar:
      fs << "regions" << f.polar.regions;
      break;
    case SignFeatureKind::kSurf: {
      const SurfFeatureParams& s = f.surf;
      fs << "crop_px" << s.crop_px << "magnified_px" << s.magnified_px << "cell_px" << s.cell_px
         << "cells" << s.cells;
      fs << "usurf"
         << "{";
      fs << "octaves" << s.usurf.octaves << "intervals" << s.usurf.intervals << "init_sample"
         << s.usurf.init_sample << "threshold" << s.usurf.threshold << "min_points"
         << s.usurf.min_points << "threshold_factor" << s.usurf.threshold_factor << "max_retries"
         << s.usurf.max_retries << "descriptors" << int(s.usurf.descriptors);
      fs << "}";
      break;
    }
    case SignFeatureKind::kHog:
      fs << "window_px" << f.hog.window_px << "block_px" << f.hog.block_px << "stride_px"
         << f.hog.stride_px << "cell_px" << f.hog.cell_px << "bins" << f.hog.bins;
      break;
  }
  fs << "}";
}

SignFeatureParams readFeatures(const FieldReader& r) {
  SignFeatureParams f;
  const auto kind = parseSignFeatureKind(r.s("kind"));
  if (!kind) throw r.error("kind");
  f.kind = *kind;
  switch (f.kind) {
    case SignFeatureKind::kGrid:
      f.grid.crop_px = r.i("crop_px");
      f.grid.cells = r.i("cells");
      break;
    case SignFeatureKind::kPolar:
      f.polar.regions = r.i("regions");
      break;
    case SignFeatureKind::kSurf: {
      f.surf.crop_px = r.i("crop_px");
      f.surf.magnified_px = r.i("magnified_px");
      f.surf.cell_px = r.i("cell_px");
      f.surf.cells = r.i("cells");
      const FieldReader u = r.map("usurf");
      f.surf.usurf.octaves = u.i("octaves");
      f.surf.usurf.intervals = u.i("intervals");
      f.surf.usurf.init_sample = u.i("init_sample");
      f.surf.usurf.threshold = u.d("threshold");
      f.surf.usurf.min_points = u.i("min_points");
      f.surf.usurf.threshold_factor = u.d("threshold_factor");
      f.surf.usurf.max_retries = u.i("max_retries");
      f.surf.usurf.descriptors = u.b("descriptors");
      break;
    }
    case SignFeatureKind::kHog:
      f.hog.window_px = r.i("window_px");
      f.hog.block_px = r.i("block_px");
      f.hog.stride_px = r.i("stride_px");
      f.hog.cell_px = r.i("cell_px");
      f.hog.bins = r.i("bins");
      break;
  }
  return f;
}

void writeClassifierParams(cv::FileStorage& fs, const ClassifierParams& p) {
  fs << "classifier_params"
     << "{";
  fs << "kind" << toString(p.kind);
  fs << "nn"
     << "{";
  fs << "sigmoid_alpha" << p.nn.sigmoid_alpha << "learning_rate" << p.nn.learning_rate << "epochs"
     << p.nn.epochs << "hidden" << p.nn.hidden << "momentum" << p.nn.momentum << "init_range"
     << p.nn.init_range << "lm_max_iterations" << p.nn.lm_max_iterations << "shuffle"
     << int(p.nn.shuffle);
  fs << "}";
  fs << "svm"
     << "{";
  fs << "c" << p.svm.c << "degree" << p.svm.degree << "gamma" << p.svm.gamma << "coef0"
     << p.svm.coef0 << "standardize" << int(p.svm.standardize);
  fs << "}";
  fs << "match_threshold" << p.match_threshold;
  fs << "seed" << std::to_string(p.seed);
  fs << "}";
}

ClassifierParams readClassifierParams(const FieldReader& r) {
  ClassifierParams p;
  const auto kind = parseClassifierKind(r.s("kind"));
  if (!kind) throw r.error("kind");
  p.kind = *kind;
  const FieldReader nn = r.map("nn");
  p.nn.sigmoid_alpha = nn.d("sigmoid_alpha");
  p.nn.learning_rate = nn.d("learning_rate");
  p.nn.epochs = nn.i("epochs");
  p.nn.hidden = nn.i("hidden");
  p.nn.momentum = nn.d("momentum");
  p.nn.init_range = nn.d("init_range");
  p.nn.lm_max_iterations = nn.i("lm_max_iterations");
  p.nn.shuffle = nn.b("shuffle");
  const FieldReader svm = r.map("svm");
  p.svm.c = svm.d("c");
  p.svm.degree = svm.i("degree");
  p.svm.gamma = svm.d("gamma");
  p.svm.coef0 = svm.d("coef0");
  p.svm.standardize = svm.i("standardize") != 0;
  p.match_threshold = r.d("match_threshold");
  p.seed = r.u64("seed");
  return p;
}

void writeReport(cv::FileStorage& fs, const TrainingReport& t) {
  fs << "report"
     << "{";
  fs << "train_error" << t.train_error << "train_misclassified" << t.train_misclassified << "epochs"
     << t.epochs << "seconds" << t.seconds << "samples" << t.samples << "skipped" << t.skipped;
  fs << "}";
}

TrainingReport readReport(const FieldReader& r) {
  TrainingReport t;
  t.train_error = r.d("train_error");
  t.train_misclassified = r.d("train_misclassified");
  t.epochs = r.i("epochs");
  t.seconds = r.d("seconds");
  t.samples = r.i("samples");
  t.skipped = r.i("skipped");
  return t;
}

/// One shape's part, fully checked. Throws std::runtime_error with the field's path.
SignShapeModel readPart(const FieldReader& r, const SignFeatureParams* expected) {
  const std::string& path = r.path();
  SignShapeModel m;
  m.features = readFeatures(r.map("features"));
  const std::string text = r.s("features_text");
  const int length = r.i("feature_length");
  m.classifier = readClassifierParams(r.map("classifier_params"));
  m.class_ids = r.ints("class_ids");
  m.class_keys = r.strings("class_keys");
  m.blank_class_id = r.i("blank_class_id");
  m.report = readReport(r.map("report"));

  // The extractor rebuilt from the fields must be the one trained with, in this build too.
  const std::string rebuilt = describe(m.features);
  if (rebuilt != text)
    throw std::runtime_error(path + ": feature settings read as '" + rebuilt +
                             "' but were recorded as '" + text + "'");
  if (featureLength(m.features) != length)
    throw std::runtime_error(path + ": features '" + text + "' give " +
                             std::to_string(featureLength(m.features)) + " inputs, the file says " +
                             std::to_string(length));
  if (expected && describe(*expected) != text)
    throw std::runtime_error(path + ": trained for features '" + text + "', this run asks for '" +
                             describe(*expected) + "'");

  std::unique_ptr<SignClassifier> clf = makeSignClassifier(m.classifier);
  const FieldReader c = r.map("classifier");
  try {
    clf->read(c.node());
  } catch (const cv::Exception& e) {
    throw std::runtime_error(c.path() + ": malformed (" + e.err + ")");
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(c.path() + ": " + e.what());
  }
  if (clf->inputs() != length)
    throw std::runtime_error(c.path() + ": classifier takes " + std::to_string(clf->inputs()) +
                             " inputs, the features give " + std::to_string(length));
  if (int(m.class_ids.size()) != clf->classes() || m.class_keys.size() != m.class_ids.size())
    throw std::runtime_error(path + ": " + std::to_string(m.class_ids.size()) + " class ids and " +
                             std::to_string(m.class_keys.size()) + " keys for a classifier of " +
                             std::to_string(clf->classes()) + " classes");
  if (!std::is_sorted(m.class_ids.begin(), m.class_ids.end()) ||
      std::adjacent_find(m.class_ids.begin(), m.class_ids.end()) != m.class_ids.end())
    throw r.error("class_ids");
  m.clf = std::move(clf);
  return m;
}

std::string partName(const SignShapeModel& m) {
  return std::string(toString(m.features.kind)) + "+" + toString(m.classifier.kind);
}

}  // namespace

TrainingReport SignClassificationModel::train(SignShape s, const std::vector<cv::Mat>& crops,
                                              const std::vector<int>& class_ids,
                                              const std::map<int, std::string>& class_keys,
                                              const SignFeatureParams& features,
                                              const ClassifierParams& classifier) {
  CV_Assert(crops.size() == class_ids.size());
  const int length = featureLength(features);
  std::vector<std::vector<float>> kept;
  std::vector<int> kept_ids;
  int skipped = 0;
  std::map<int, int> all_count, blank_count;
  for (size_t i = 0; i < crops.size(); ++i) {
    ++all_count[class_ids[i]];
    std::vector<float> f = extractSignFeatures(crops[i], features);
    if (f.empty()) {
      ++skipped;
      ++blank_count[class_ids[i]];
      continue;
    }
    CV_Assert(int(f.size()) == length);
    kept.push_back(std::move(f));
    kept_ids.push_back(class_ids[i]);
  }
  CV_Assert(!kept.empty());

  // Classes of the crops that gave features: a class with none could not be learnt.
  SignShapeModel m;
  m.features = features;
  m.classifier = classifier;
  // A class whose crops are mostly blank is what a blank crop means (ours; the features are
  // undefined there): the one with the most blank crops, if they are most of its crops.
  int most = 0;
  for (const auto& [id, k] : blank_count)
    if (k > most && 2 * k >= all_count[id]) {
      most = k;
      m.blank_class_id = id;
    }
  const std::set<int> distinct(kept_ids.begin(), kept_ids.end());
  m.class_ids.assign(distinct.begin(), distinct.end());
  for (const int id : m.class_ids) {
    const auto it = class_keys.find(id);
    m.class_keys.push_back(it != class_keys.end() ? it->second : std::string());
  }
  cv::Mat x(int(kept.size()), length, CV_32FC1);
  std::vector<int> labels(kept.size());
  for (size_t i = 0; i < kept.size(); ++i) {
    std::copy(kept[i].begin(), kept[i].end(), x.ptr<float>(int(i)));
    labels[i] = int(std::lower_bound(m.class_ids.begin(), m.class_ids.end(), kept_ids[i]) -
                    m.class_ids.begin());
  }
  std::unique_ptr<SignClassifier> clf = makeSignClassifier(classifier);
  m.report = clf->train(x, labels, int(m.class_ids.size()));
  m.report.skipped = skipped;
  m.clf = std::move(clf);
  const TrainingReport report = m.report;
  parts_[s] = std::move(m);  // only once trained: a failure leaves s's old part in place
  return report;
}

bool SignClassificationModel::has(SignShape s) const {
  return parts_.count(s) > 0;
}

const SignShapeModel& SignClassificationModel::part(SignShape s) const {
  CV_Assert(has(s));
  return parts_.at(s);
}

SignClassification SignClassificationModel::classify(const cv::Mat& crop, SignShape s) const {
  SignClassification out;
  const auto it = parts_.find(s);
  if (it == parts_.end()) return out;
  const SignShapeModel& m = it->second;
  const std::vector<float> f = extractSignFeatures(crop, m.features);
  if (f.empty()) {
    out.class_id = m.blank_class_id;  // -1 unless the model learnt a blank class
    out.score = m.blank_class_id >= 0 ? 1.0f : 0.0f;
    return out;
  }
  out.has_features = true;
  std::vector<float> scores;
  m.clf->scores(f.data(), int(f.size()), scores);
  CV_Assert(!scores.empty());
  const int best = int(std::max_element(scores.begin(), scores.end()) - scores.begin());
  out.score = scores[size_t(best)];
  if (double(out.score) >= matchThreshold(m.classifier)) {
    out.index = best;
    out.class_id = m.class_ids[size_t(best)];
  }
  return out;
}

void SignClassificationModel::classify(std::vector<SignDetection>& detections) const {
  for (SignDetection& d : detections) {
    d.class_id = -1;
    d.class_score = 0.0f;
    if (d.crop.empty() || !has(d.shape)) continue;
    const SignClassification c = classify(d.crop, d.shape);
    d.class_id = c.class_id;
    d.class_score = c.score;
  }
}

std::string SignClassificationModel::name() const {
  if (parts_.empty()) return "none";
  const auto circle = parts_.find(SignShape::kCircle);
  const auto triangle = parts_.find(SignShape::kTriangle);
  if (circle != parts_.end() && triangle != parts_.end() &&
      partName(circle->second) == partName(triangle->second))
    return partName(circle->second);
  std::string out;
  for (const auto& [shape, m] : parts_)
    out += (out.empty() ? "" : ", ") + std::string(toString(shape)) + ": " + partName(m);
  return out;
}

std::string SignClassificationModel::serialize() const {
  cv::FileStorage fs(".yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  fs << "format" << kFormatVersion;
  fs << "note" << note_;
  for (const auto& [shape, m] : parts_) {
    fs << toString(shape) << "{";
    writeFeatures(fs, m.features);
    fs << "features_text" << describe(m.features);
    fs << "feature_length" << featureLength(m.features);
    writeClassifierParams(fs, m.classifier);
    fs << "class_ids" << m.class_ids;
    fs << "blank_class_id" << m.blank_class_id;
    fs << "class_keys"
       << "[";
    for (const std::string& k : m.class_keys) fs << k;
    fs << "]";
    writeReport(fs, m.report);
    fs << "classifier"
       << "{";
    m.clf->write(fs);
    fs << "}";
    fs << "}";
  }
  const std::string body = fs.releaseAndGetString();
  std::ostringstream out;
  out << kMagic << "\nformat: " << kFormatVersion << "\nbytes: " << body.size()
      << "\nfnv1a64: " << hex16(fnv1a64(body)) << "\n\n"
      << body;
  return out.str();
}

SignClassificationModel SignClassificationModel::deserialize(const std::string& bytes,
                                                             const std::string& source,
                                                             const SignFeatureParams* expected) {
  const auto fail = [&](const std::string& why) { return ModelFormatError(source + ": " + why); };

  // Header: five lines, the last one empty.
  std::vector<std::string> lines;
  size_t pos = 0;
  while (lines.size() < 5) {
    const size_t end = bytes.find('\n', pos);
    if (end == std::string::npos) break;
    lines.push_back(bytes.substr(pos, end - pos));
    pos = end + 1;
  }
  const std::string magic = kMagic;
  if (!bytes.empty() && bytes.size() <= magic.size() && magic.compare(0, bytes.size(), bytes) == 0)
    throw fail("truncated: the header is incomplete");
  if (lines.empty() || lines[0] != magic) throw fail("not an ADES sign model (bad magic)");
  // The format line first: another version may lay out even the rest of the header otherwise.
  const auto value = [&](size_t i, const std::string& key) -> std::string {
    if (i >= lines.size()) throw fail("truncated: the header is incomplete");
    const std::string prefix = key + ": ";
    if (lines[i].compare(0, prefix.size(), prefix) != 0)
      throw fail("malformed header line " + std::to_string(i + 1) + ", expected '" + key + "'");
    return lines[i].substr(prefix.size());
  };
  const auto number = [&](const std::string& text, const std::string& key) -> unsigned long long {
    if (text.empty() || text.size() > 19 ||
        text.find_first_not_of("0123456789") != std::string::npos)
      throw fail("malformed header field '" + key + "': '" + text + "'");
    return std::stoull(text);
  };
  const unsigned long long format = number(value(1, "format"), "format");
  if (format != static_cast<unsigned long long>(kFormatVersion))
    throw fail("written by model format " + std::to_string(format) + ", this build reads " +
               std::to_string(kFormatVersion));
  const unsigned long long length = number(value(2, "bytes"), "bytes");
  const std::string sum = value(3, "fnv1a64");
  if (sum.size() != 16 || sum.find_first_not_of("0123456789abcdef") != std::string::npos)
    throw fail("malformed header field 'fnv1a64': '" + sum + "'");
  if (lines.size() < 5) throw fail("truncated: the header is incomplete");
  if (!lines[4].empty()) throw fail("malformed header: no empty line after it");

  const std::string body = bytes.substr(pos);
  if (body.size() < length)
    throw fail("truncated: header says " + std::to_string(length) + " bytes, file has " +
               std::to_string(body.size()));
  if (body.size() > length)
    throw fail("corrupt: header says " + std::to_string(length) + " bytes, file has " +
               std::to_string(body.size()));
  const std::string actual = hex16(fnv1a64(body));
  if (actual != sum) throw fail("corrupt: checksum " + actual + " of the body, header says " + sum);

  SignClassificationModel model;
  try {
    cv::FileStorage fs;
    try {
      fs.open(body, cv::FileStorage::READ | cv::FileStorage::MEMORY);
    } catch (const cv::Exception& e) {
      throw std::runtime_error("body: not valid YAML (" + e.err + ")");
    }
    if (!fs.isOpened()) throw std::runtime_error("body: not valid YAML");
    const FieldReader root(fs.root(), "body");
    if (root.i("format") != kFormatVersion) throw root.error("format");
    model.note_ = root.s("note");
    for (const SignShape s : kShapes) {
      const cv::FileNode n = fs.root()[toString(s)];
      if (n.empty()) continue;
      model.parts_[s] = readPart(FieldReader(n, toString(s)), expected);
    }
  } catch (const cv::Exception& e) {
    throw fail("malformed (" + e.err + ")");
  } catch (const std::runtime_error& e) {
    throw fail(e.what());
  }
  return model;
}

}  // namespace ades::pipeline
