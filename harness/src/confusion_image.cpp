// A labelled heat map of a confusion matrix, for the training report.
#include <algorithm>
#include <cstdio>
#include <set>

#include <opencv2/imgproc.hpp>

#include "ades/harness/sign_training.hpp"

namespace ades::harness {

namespace {

constexpr int kCell = 18;  ///< px, side of one cell
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kLabelScale = 0.35;
constexpr double kCountScale = 0.3;
constexpr int kMargin = 8;  ///< px

cv::Size textSize(const std::string& s, double scale) {
  int base = 0;
  return cv::getTextSize(s, kFont, scale, 1, &base);
}

// White (0) to dark blue (1): light cells stay readable, a full cell stands out.
cv::Scalar heat(double v) {
  v = std::clamp(v, 0.0, 1.0);
  return {255.0 - 115.0 * v, 255.0 * (1.0 - 0.85 * v), 255.0 * (1.0 - 0.95 * v)};
}

// Text turned 90° counter-clockwise (reading upward), bottom-left at `at`.
void putVerticalText(cv::Mat& img, const std::string& s, cv::Point at, double scale) {
  const cv::Size ts = textSize(s, scale);
  cv::Mat t(ts.height + 4, ts.width + 2, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::putText(t, s, {1, ts.height + 1}, kFont, scale, {0, 0, 0}, 1, cv::LINE_AA);
  cv::Mat r;
  cv::rotate(t, r, cv::ROTATE_90_COUNTERCLOCKWISE);
  const cv::Rect dst(at.x, at.y - r.rows, r.cols, r.rows);
  const cv::Rect clip = dst & cv::Rect(0, 0, img.cols, img.rows);
  if (clip.area() == 0) return;
  r(cv::Rect(clip.x - dst.x, clip.y - dst.y, clip.width, clip.height)).copyTo(img(clip));
}

}  // namespace

cv::Mat renderConfusionImage(const ground_truth::ConfusionMatrix& m, const std::vector<int>& ids,
                             const std::map<int, std::string>& keys) {
  // Rows: the given ids, then any other true id seen; columns: the same plus other predicted
  // ids, then unknown (-1) last.
  std::vector<int> rows = ids, cols = ids;
  std::set<int> in_rows(ids.begin(), ids.end()), in_cols(ids.begin(), ids.end());
  for (const auto& [cell, n] : m) {
    if (n <= 0) continue;
    if (in_rows.insert(cell.first).second) rows.push_back(cell.first);
    if (cell.second != -1 && in_cols.insert(cell.second).second) cols.push_back(cell.second);
  }
  cols.push_back(-1);

  std::vector<long> row_total(rows.size(), 0);
  long total = 0, correct = 0;
  for (size_t r = 0; r < rows.size(); ++r) {
    for (int c : cols) {
      const auto it = m.find({rows[r], c});
      if (it == m.end()) continue;
      row_total[r] += it->second;
      if (c == rows[r]) correct += it->second;
    }
    total += row_total[r];
  }

  auto rowLabel = [&](int id) {
    const auto it = keys.find(id);
    return it == keys.end() ? std::to_string(id) : std::to_string(id) + " " + it->second;
  };
  int label_w = textSize("true", kLabelScale).width;
  for (int id : rows) label_w = std::max(label_w, textSize(rowLabel(id), kLabelScale).width);
  int col_label_h = textSize("unknown", kLabelScale).width;
  for (int id : cols)
    col_label_h = std::max(col_label_h, textSize(std::to_string(id), kLabelScale).width);
  const int title_h = 40;
  const int left = kMargin + label_w + kMargin;
  const int top = title_h + col_label_h + kMargin;
  const int count_w = textSize("n=00000", kLabelScale).width + kMargin;
  const int width = std::max(left + static_cast<int>(cols.size()) * kCell + kMargin + count_w, 420);
  const int height = top + static_cast<int>(rows.size()) * kCell + kMargin + 14;
  cv::Mat img(height, width, CV_8UC3, cv::Scalar(255, 255, 255));

  char title[160];
  std::snprintf(title, sizeof title, "confusion: %ld samples, error %.1f %%", total,
                total ? 100.0 * (1.0 - double(correct) / total) : 0.0);
  cv::putText(img, title, {kMargin, 16}, kFont, 0.45, {0, 0, 0}, 1, cv::LINE_AA);
  cv::putText(img, "rows: true id, columns: predicted id (row-normalised)", {kMargin, 32}, kFont,
              kLabelScale, {80, 80, 80}, 1, cv::LINE_AA);

  for (size_t c = 0; c < cols.size(); ++c) {
    const std::string s = cols[c] == -1 ? "unknown" : std::to_string(cols[c]);
    const int x =
        left + static_cast<int>(c) * kCell + (kCell - textSize(s, kLabelScale).height) / 2 - 2;
    putVerticalText(img, s, {x, top - 3}, kLabelScale);
  }
  // Grid lines between cells; the cells are drawn inside them.
  for (size_t c = 0; c <= cols.size(); ++c) {
    const int x = left + static_cast<int>(c) * kCell;
    cv::line(img, {x, top}, {x, top + static_cast<int>(rows.size()) * kCell}, {210, 210, 210});
  }
  for (size_t r = 0; r <= rows.size(); ++r) {
    const int y = top + static_cast<int>(r) * kCell;
    cv::line(img, {left, y}, {left + static_cast<int>(cols.size()) * kCell, y}, {210, 210, 210});
  }
  for (size_t r = 0; r < rows.size(); ++r) {
    const int y = top + static_cast<int>(r) * kCell;
    const std::string label = rowLabel(rows[r]);
    cv::putText(img, label, {left - kMargin - textSize(label, kLabelScale).width, y + kCell - 5},
                kFont, kLabelScale, {0, 0, 0}, 1, cv::LINE_AA);
    for (size_t c = 0; c < cols.size(); ++c) {
      const auto it = m.find({rows[r], cols[c]});
      const long n = it == m.end() ? 0 : it->second;
      const double v = row_total[r] ? double(n) / row_total[r] : 0.0;
      const cv::Rect cell(left + static_cast<int>(c) * kCell + 1, y + 1, kCell - 1, kCell - 1);
      cv::rectangle(img, cell, heat(v), cv::FILLED);
      if (rows[r] == cols[c]) cv::rectangle(img, cell, {0, 160, 0}, 1);  // the diagonal
      if (n > 0) {
        const std::string s = n > 999 ? "1k+" : std::to_string(n);
        const cv::Size ts = textSize(s, kCountScale);
        cv::putText(img, s,
                    {cell.x + (cell.width - ts.width) / 2, cell.y + (cell.height + ts.height) / 2},
                    kFont, kCountScale, v > 0.5 ? cv::Scalar(255, 255, 255) : cv::Scalar(0, 0, 0),
                    1, cv::LINE_AA);
      }
    }
    cv::putText(img, "n=" + std::to_string(row_total[r]),
                {left + static_cast<int>(cols.size()) * kCell + kMargin, y + kCell - 5}, kFont,
                kLabelScale, {80, 80, 80}, 1, cv::LINE_AA);
  }
  return img;
}

}  // namespace ades::harness
