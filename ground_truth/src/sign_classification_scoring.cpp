#include "ades/ground_truth/sign_classification_scoring.hpp"

#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>

namespace ades::ground_truth {
namespace {

constexpr pipeline::SignShape kShapes[] = {pipeline::SignShape::kCircle,
                                           pipeline::SignShape::kTriangle};

double errorOf(long right, long all) {
  return all > 0 ? 1.0 - double(right) / double(all) : std::numeric_limits<double>::quiet_NaN();
}

std::string label(int id, const std::map<int, std::string>& keys) {
  const auto it = keys.find(id);
  return it != keys.end() ? std::to_string(id) + " " + it->second : std::to_string(id);
}

/// A CSV field: quoted when it holds a separator, a quote or a line break.
std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (const char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace

double ClassificationTotals::errorRate() const {
  return errorOf(correct, n);
}

double ClassificationTotals::systemErrorRate() const {
  return errorOf(system_correct, system_gt);
}

void ClassificationAccumulator::add(const std::vector<SignGt>& gt,
                                    const std::vector<pipeline::SignDetection>& detections,
                                    const SignFrameScore& score) {
  if (score.matched_gt.size() != detections.size())
    throw std::invalid_argument("ClassificationAccumulator::add: score has " +
                                std::to_string(score.matched_gt.size()) + " matches for " +
                                std::to_string(detections.size()) + " detections");
  // Table 5.5's denominator: every counted target view, detected or not.
  for (const SignGt& g : gt) {
    const auto s = targetShape(g.class_id);
    if (g.counted && s) ++totals_[*s].system_gt;
  }
  for (size_t j = 0; j < detections.size(); ++j) {
    const int m = score.matched_gt[j];
    if (m < 0) continue;  // not a properly detected sign: nothing to classify
    if (size_t(m) >= gt.size())
      throw std::invalid_argument("ClassificationAccumulator::add: match " + std::to_string(m) +
                                  " outside the " + std::to_string(gt.size()) + " gt entries");
    const pipeline::SignShape s = detections[j].shape;
    const int truth = gt[size_t(m)].class_id;
    const int predicted = detections[j].class_id;
    ClassificationTotals& t = totals_[s];
    ++t.n;
    if (predicted == truth) {
      ++t.correct;
      ++t.system_correct;
    } else if (predicted == -1) {
      ++t.unknown;
    }
    ++confusion_[s][{truth, predicted}];
  }
}

void ClassificationAccumulator::addSample(pipeline::SignShape shape, int true_id,
                                          int predicted_id) {
  // A sample is a detected target view, so it counts for the system rate as well.
  ClassificationTotals& t = totals_[shape];
  ++t.n;
  ++t.system_gt;
  if (predicted_id == true_id) {
    ++t.correct;
    ++t.system_correct;
  } else if (predicted_id == -1) {
    ++t.unknown;
  }
  ++confusion_[shape][{true_id, predicted_id}];
}

ClassificationTotals ClassificationAccumulator::totals(pipeline::SignShape s) const {
  const auto it = totals_.find(s);
  return it != totals_.end() ? it->second : ClassificationTotals{};
}

ClassificationTotals ClassificationAccumulator::overall() const {
  ClassificationTotals o;
  for (const pipeline::SignShape s : kShapes) {
    const ClassificationTotals t = totals(s);
    o.n += t.n;
    o.correct += t.correct;
    o.unknown += t.unknown;
    o.system_gt += t.system_gt;
    o.system_correct += t.system_correct;
  }
  return o;
}

const ConfusionMatrix& ClassificationAccumulator::confusion(pipeline::SignShape s) const {
  static const ConfusionMatrix kEmpty;
  const auto it = confusion_.find(s);
  return it != confusion_.end() ? it->second : kEmpty;
}

std::string confusionCsv(const ConfusionMatrix& m, const std::vector<int>& ids,
                         const std::map<int, std::string>& keys) {
  // Rows: the given ids in order, then any other true id seen (ascending); columns: the rows,
  // then any other predicted id seen (ascending), then "unknown" (-1) last, so that the
  // diagonal is always there.
  std::vector<int> rows;
  std::set<int> in_rows;
  for (const int id : ids)
    if (id != -1 && in_rows.insert(id).second) rows.push_back(id);
  std::set<int> extra_rows, extra_cols;
  for (const auto& [cell, count] : m) {
    if (count <= 0) continue;
    if (!in_rows.count(cell.first)) extra_rows.insert(cell.first);
  }
  rows.insert(rows.end(), extra_rows.begin(), extra_rows.end());
  in_rows.insert(extra_rows.begin(), extra_rows.end());
  for (const auto& [cell, count] : m)
    if (count > 0 && cell.second != -1 && !in_rows.count(cell.second))
      extra_cols.insert(cell.second);
  std::vector<int> cols = rows;
  cols.insert(cols.end(), extra_cols.begin(), extra_cols.end());

  std::ostringstream out;
  out << "true\\predicted";
  for (const int id : cols) out << ',' << csvField(label(id, keys));
  out << ",unknown\n";
  for (const int t : rows) {
    out << csvField(label(t, keys));
    for (const int p : cols) {
      const auto it = m.find({t, p});
      out << ',' << (it != m.end() ? it->second : 0);
    }
    const auto u = m.find({t, -1});
    out << ',' << (u != m.end() ? u->second : 0) << '\n';
  }
  return out.str();
}

}  // namespace ades::ground_truth
