#include "ades/pipeline/lane_detection.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>

#include <opencv2/core/hal/intrin.hpp>

#if (defined(__GNUC__) || defined(__clang__)) && defined(__x86_64__)
#include <immintrin.h>
#endif

#include "hough_accumulator.hpp"

namespace ades::pipeline {
namespace {

/// A Hough peak of a view whose top-left pixel is (u0, v0), in the thesis' global frame.
PolarLine toGlobal(const HoughPeak& peak, double u0, double v0, const PolarFrame& global) {
  // OpenCV-style y DOWN: x cos t + y_down sin t = rho is (rho, -t) once Y points up.
  const PolarLine local{peak.rho_px, -peak.theta_deg, static_cast<double>(peak.votes)};
  return normalizeLine(changeFrame(local, PolarFrame{u0, v0}, global));
}

void checkFrame(const cv::Mat& bgr, int roi_rows) {
  CV_Assert(!bgr.empty() && bgr.type() == CV_8UC3);
  CV_Assert(roi_rows > 0 && bgr.rows >= roi_rows);
}

/// Grouping of groupLines(); lane_of (if given) receives, per input line, the index of the
/// output line its cluster became, or -1 when the cluster was dropped.
std::vector<PolarLine> groupLinesImpl(std::vector<PolarLine> lines, double tol_theta_deg,
                                      double tol_r_px, double min_intensity, int max_lines,
                                      std::vector<int>* lane_of);

/// A partition of the ROI in frame pixel rows and columns, inclusive.
struct Cell {
  int u0, u1, v0, v1;
};

/// One candidate's piece of the lane: the line clipped to its cell, near (bottom) end first.
struct Piece {
  cv::Point2d near, far;
  double votes;
};

/// Clips a line to a cell's pixel area (edges half a pixel outside the pixel centres, so
/// neighbouring cells meet). False when the line misses the cell or is horizontal.
bool clipToCell(const PolarLine& l, const PolarFrame& f, const Cell& c, Piece& out) {
  const double v_lo = c.v0 - 0.5, v_hi = c.v1 + 0.5;
  const double ub = columnAtRow(l, f, v_hi), ut = columnAtRow(l, f, v_lo);
  if (!std::isfinite(ub) || !std::isfinite(ut)) return false;
  const double u_lo = c.u0 - 0.5, u_hi = c.u1 + 0.5, du = ut - ub;
  double t0 = 0, t1 = 1;  // 0 at the bottom edge, 1 at the top edge
  if (std::abs(du) < 1e-12) {
    if (ub < u_lo || ub > u_hi) return false;
  } else {
    double a = (u_lo - ub) / du, b = (u_hi - ub) / du;
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (t0 >= t1) return false;
  }
  out.near = {ub + t0 * du, v_hi - t0 * (v_hi - v_lo)};
  out.far = {ub + t1 * du, v_hi - t1 * (v_hi - v_lo)};
  out.votes = l.intensity;
  return true;
}

/// Column of a piece at row v (pieces are never horizontal).
double pieceColumn(const Piece& p, double v) {
  const double dv = p.far.y - p.near.y;
  if (std::abs(dv) < 1e-12) return 0.5 * (p.near.x + p.far.x);
  return p.near.x + (v - p.near.y) / dv * (p.far.x - p.near.x);
}

/// Pieces joined bottom to top: vertices at the pieces' end rows (merged within 0.5 px), each at
/// the vote-weighted mean column of the pieces covering that row.
std::vector<cv::Point2d> joinPieces(const std::vector<Piece>& pieces) {
  std::vector<double> rows;
  for (const Piece& p : pieces) {
    rows.push_back(p.near.y);
    rows.push_back(p.far.y);
  }
  std::sort(rows.begin(), rows.end(), std::greater<double>());
  std::vector<double> knots;
  for (size_t i = 0; i < rows.size();) {
    size_t j = i;
    double sum = 0;
    for (; j < rows.size() && rows[i] - rows[j] < 0.5; ++j) sum += rows[j];
    knots.push_back(sum / (j - i));
    i = j;
  }
  std::vector<cv::Point2d> out;
  for (double v : knots) {
    double sw = 0, su = 0;
    for (const Piece& p : pieces) {
      if (v > p.near.y + 0.5 || v < p.far.y - 0.5) continue;
      sw += p.votes;
      su += p.votes * pieceColumn(p, v);
    }
    if (sw > 0) out.push_back({su / sw, v});
  }
  return out;
}

/// Least-squares x = c0 + c1 t + c2 t^2 (t = row, centred and scaled for conditioning) through
/// every pixel row of the pieces, evaluated at the polyline's vertex rows. Unchanged when the
/// pieces span fewer than three rows.
void fitQuadratic(const std::vector<Piece>& pieces, std::vector<cv::Point2d>& poly) {
  if (poly.size() < 2) return;
  const double v_mid = 0.5 * (poly.front().y + poly.back().y);
  const double scale = std::max(1.0, 0.5 * std::abs(poly.front().y - poly.back().y));
  std::vector<double> a, b;
  for (const Piece& p : pieces) {
    for (double v = std::ceil(p.far.y); v <= p.near.y; v += 1.0) {
      const double t = (v - v_mid) / scale;
      a.insert(a.end(), {1.0, t, t * t});
      b.push_back(pieceColumn(p, v));
    }
  }
  if (b.size() < 3) return;
  const cv::Mat A(static_cast<int>(b.size()), 3, CV_64F, a.data());
  const cv::Mat B(static_cast<int>(b.size()), 1, CV_64F, b.data());
  cv::Mat c;
  if (!cv::solve(A, B, c, cv::DECOMP_SVD)) return;
  for (cv::Point2d& q : poly) {
    const double t = (q.y - v_mid) / scale;
    q.x = c.at<double>(0) + t * (c.at<double>(1) + t * c.at<double>(2));
  }
}

/// Moves the point `from` along the direction (from - toward) until row v_target, stopping at
/// the columns [-0.5, cols - 0.5]; false when the segment is horizontal or already there.
bool extendTo(const cv::Point2d& from, const cv::Point2d& toward, double v_target, int cols,
              cv::Point2d& out) {
  const double dv = from.y - toward.y;
  if (std::abs(dv) < 1e-9 || std::abs(v_target - from.y) < 1e-9) return false;
  double t = (v_target - from.y) / dv;  // multiples of (from - toward)
  if (t <= 0) return false;
  const double du = from.x - toward.x;
  const double u = from.x + t * du;
  if (u < -0.5 || u > cols - 0.5) t = ((u < -0.5 ? -0.5 : cols - 0.5) - from.x) / du;
  if (t <= 1e-9) return false;
  out = {from.x + t * du, from.y + t * dv};
  return true;
}

/// Shortens the extension from `from` to `to` (image px) to where it first runs over more than
/// max_off consecutive rows of pixels that are not grey (BGR spread above max_spread): a red or
/// blue vehicle body hides the boundary, and beyond it the boundary may end (a junction).
/// False when not even one row is left.
bool clipToGreyPath(const cv::Mat& bgr, const cv::Point2d& from, cv::Point2d& to, int max_spread,
                    int max_off) {
  if (max_spread <= 0) return true;
  const double dv = to.y - from.y;
  const int steps = static_cast<int>(std::floor(std::abs(dv)));
  int off = 0;
  for (int k = 1; k <= steps; ++k) {
    const double t = k / std::abs(dv);
    const int u = static_cast<int>(std::lround(from.x + t * (to.x - from.x)));
    const int v = static_cast<int>(std::lround(from.y + t * dv));
    if (u < 0 || u >= bgr.cols || v < 0 || v >= bgr.rows) break;
    const uchar* p = bgr.ptr<uchar>(v) + 3 * u;
    const int spread = std::max({p[0], p[1], p[2]}) - std::min({p[0], p[1], p[2]});
    off = spread > max_spread ? off + 1 : 0;
    if (off > max_off) {
      const int keep = k - off;  // the last grey row
      if (keep < 1) return false;
      const double tk = keep / std::abs(dv);
      to = {from.x + tk * (to.x - from.x), from.y + tk * dv};
      return true;
    }
  }
  return true;
}

/// extend_polylines of MhtParams: near end to v_bottom, far end to v_top (each stopped on a
/// coloured occluder, see clipToGreyPath).
void extendPolyline(std::vector<cv::Point2d>& poly, const cv::Mat& bgr, double v_top,
                    double v_bottom, int max_spread, int max_off, double far_max_rows) {
  if (poly.size() < 2) return;
  cv::Point2d q;
  if (poly.front().y < v_bottom && extendTo(poly[0], poly[1], v_bottom, bgr.cols, q) &&
      clipToGreyPath(bgr, poly[0], q, max_spread, max_off))
    poly.insert(poly.begin(), q);
  const size_t n = poly.size();
  if (far_max_rows > 0) v_top = std::max(v_top, poly.back().y - far_max_rows);
  if (poly.back().y > v_top && extendTo(poly[n - 1], poly[n - 2], v_top, bgr.cols, q) &&
      clipToGreyPath(bgr, poly[n - 1], q, max_spread, max_off))
    poly.push_back(q);
}

void fillLinePolylines(LaneResult& res, int cols, int rows, int roi_rows) {
  res.polylines.clear();
  for (const PolarLine& l : res.lanes)
    res.polylines.push_back(linePolyline(l, cols, rows, roi_rows));
}

class MhtDetector final : public LaneDetector {
 public:
  explicit MhtDetector(const MhtParams& p) : p_(p) {
    CV_Assert(p_.roi_rows > 0 && p_.max_lanes >= 0);
    int rows = 0;
    for (int b = 0; b < 3; ++b) {
      CV_Assert(p_.partition_widths[b] > 0 && p_.partition_heights[b] > 0);
      rows += p_.partition_heights[b];
    }
    CV_Assert(rows == p_.roi_rows);
    CV_Assert(p_.min_partition_votes >= 0 && p_.group_theta_deg >= 0 && p_.group_r_px >= 0);
    CV_Assert(p_.refine_band_px >= 0 && p_.refine_iterations >= 0);
    hough_.setResolution(p_.theta_step_deg, p_.rho_step_px);
  }

  LaneResult detect(const cv::Mat& bgr) override {
    checkFrame(bgr, p_.roi_rows);
    const int v_roi = bgr.rows - p_.roi_rows;
    remapColors(bgr.rowRange(v_roi, bgr.rows), binary_, p_.remap);
    const PolarFrame global = thesisReference(bgr.cols, bgr.rows);

    LaneResult res;
    cells_.clear();
    int band_top = 0;
    for (int b = 0; b < 3; ++b) {
      const int h = p_.partition_heights[b];
      const int min_votes = static_cast<int>(std::ceil(p_.min_partition_votes * h));
      for (int x0 = 0; x0 < bgr.cols; x0 += p_.partition_widths[b]) {
        const int w = std::min(p_.partition_widths[b], bgr.cols - x0);
        const cv::Mat part = binary_(cv::Rect(x0, band_top, w, h));
        // No line can have more votes than there are pixels.
        if (hough_.collectPoints(part) < std::max(min_votes, 1)) continue;
        HoughPeak peak = hough_.voteBest(part.size());
        if (peak.votes < min_votes) continue;
        if (p_.refine_band_px > 0)
          peak = hough_.refine(peak, p_.refine_band_px, p_.refine_iterations);
        res.candidates.push_back(toGlobal(peak, x0, v_roi + band_top, global));
        cells_.push_back({x0, x0 + w - 1, v_roi + band_top, v_roi + band_top + h - 1});
      }
      band_top += h;
    }
    if (p_.min_slant_deg > 0) dropFlatCandidates(res.candidates);
    cols_ = bgr.cols;
    rows_ = bgr.rows;
    frame_ = &bgr;
    const bool by_rows = p_.min_lane_rows > 0 || p_.merge_lanes_px > 0;
    res.lanes =
        groupLinesImpl(res.candidates, p_.group_theta_deg, p_.group_r_px, p_.min_cluster_intensity,
                       by_rows ? static_cast<int>(res.candidates.size()) : p_.max_lanes, &lane_of_);
    if (p_.merge_lanes_px > 0) mergeContinuingLanes(res, global);
    buildPolylines(res, global);
    frame_ = nullptr;
    if (by_rows) {
      size_t out = 0;
      for (size_t i = 0; i < res.lanes.size() && static_cast<int>(out) < p_.max_lanes; ++i) {
        if (spans_[i] < p_.min_lane_rows) continue;
        if (out != i) {
          res.lanes[out] = res.lanes[i];
          res.polylines[out] = std::move(res.polylines[i]);
        }
        ++out;
      }
      res.lanes.resize(out);
      res.polylines.resize(out);
    }
    return res;
  }

  std::string name() const override { return "mht"; }

 private:
  /// Each lane's member candidates, clipped to the cells they came from, joined near to far.
  void buildPolylines(LaneResult& res, const PolarFrame& global) {
    res.polylines.assign(res.lanes.size(), {});
    spans_.assign(res.lanes.size(), 0.0);
    for (size_t lane = 0; lane < res.lanes.size(); ++lane) {
      collectPieces(res, global, [&](int l) { return l == static_cast<int>(lane); });
      std::vector<cv::Point2d>& poly = res.polylines[lane];
      poly = joinPieces(pieces_);
      spans_[lane] = poly.size() >= 2 ? poly.front().y - poly.back().y : 0.0;
      if (p_.fit_polynomial) fitQuadratic(pieces_, poly);
      if (p_.extend_polylines)
        extendPolyline(poly, *frame_, rows_ - p_.roi_rows - 0.5, rows_ - 0.5, p_.extend_max_spread,
                       p_.extend_max_off_rows, p_.extend_far_max_rows);
    }
  }

  /// pieces_ := the candidates whose lane (lane_of_, -1 for none) satisfies in_lane, each
  /// clipped to the cell it came from.
  template <class InLane>
  void collectPieces(const LaneResult& res, const PolarFrame& global, InLane in_lane) {
    pieces_.clear();
    Piece piece;
    for (size_t i = 0; i < res.candidates.size(); ++i) {
      if (in_lane(lane_of_[i]) && clipToCell(res.candidates[i], global, cells_[i], piece))
        pieces_.push_back(piece);
    }
  }

  /// The joined pieces (no fit, no extension) of the lanes whose root is `root`.
  std::vector<cv::Point2d> rawPolyline(const LaneResult& res, const PolarFrame& global,
                                       const std::vector<int>& lane_root, int root) {
    collectPieces(res, global, [&](int l) { return l >= 0 && lane_root[l] == root; });
    return joinPieces(pieces_);
  }

  /// merge_lanes_px of MhtParams: lanes in intensity order, each weaker one that continues a
  /// stronger one joins it; lane_of_ and res.lanes are renumbered.
  void mergeContinuingLanes(LaneResult& res, const PolarFrame& global) {
    const int n = static_cast<int>(res.lanes.size());
    std::vector<int> root(n);
    std::iota(root.begin(), root.end(), 0);
    std::vector<std::vector<cv::Point2d>> raw(n);
    for (int i = 0; i < n; ++i) raw[i] = rawPolyline(res, global, root, i);
    for (int i = 0; i < n; ++i) {
      if (root[i] != i) continue;
      for (int j = i + 1; j < n; ++j) {
        if (root[j] != j || !continues(raw[i], raw[j])) continue;
        root[j] = i;
        res.lanes[i].intensity += res.lanes[j].intensity;
        raw[i] = rawPolyline(res, global, root, i);
      }
    }
    std::vector<int> index(n, -1);
    std::vector<PolarLine> kept;
    for (int i = 0; i < n; ++i) {
      if (root[i] != i) continue;
      index[i] = static_cast<int>(kept.size());
      kept.push_back(res.lanes[i]);
    }
    for (int& l : lane_of_)
      if (l >= 0) l = index[root[l]];
    // Merging only adds intensity to the stronger lane, so the order by intensity may change.
    std::vector<int> order(kept.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return kept[a].intensity > kept[b].intensity; });
    std::vector<int> rank(kept.size());
    res.lanes.clear();
    for (size_t r = 0; r < order.size(); ++r) {
      rank[order[r]] = static_cast<int>(r);
      res.lanes.push_back(kept[order[r]]);
    }
    for (int& l : lane_of_)
      if (l >= 0) l = rank[l];
  }

  /// Column of a near-to-far polyline at row v, NaN outside it.
  static double polyX(const std::vector<cv::Point2d>& poly, double v) {
    for (size_t i = 0; i + 1 < poly.size(); ++i) {
      const cv::Point2d &a = poly[i], &b = poly[i + 1];
      if (v > a.y + 1e-9 || v < b.y - 1e-9) continue;
      const double dv = a.y - b.y;
      return dv < 1e-12 ? 0.5 * (a.x + b.x) : a.x + (a.y - v) / dv * (b.x - a.x);
    }
    return NAN;
  }

  /// x of the line through p and q at row v (NaN when the segment is horizontal).
  static double extrapolate(const cv::Point2d& p, const cv::Point2d& q, double v) {
    const double dv = q.y - p.y;
    return std::abs(dv) < 1e-9 ? NAN : p.x + (v - p.y) / dv * (q.x - p.x);
  }

  bool continues(const std::vector<cv::Point2d>& a, const std::vector<cv::Point2d>& b) const {
    if (a.size() < 2 || b.size() < 2) return false;
    const double tol = p_.merge_lanes_px;
    const double lo = std::max(a.back().y, b.back().y), hi = std::min(a.front().y, b.front().y);
    if (hi - lo >= 4.0) {
      double sum = 0;
      int k = 0;
      for (double v = lo; v <= hi; v += 2.0) {
        const double d = std::abs(polyX(a, v) - polyX(b, v));
        if (!std::isfinite(d)) continue;
        sum += d;
        ++k;
      }
      return k > 0 && sum / k <= tol;
    }
    // Disjoint in rows: near one's far end against far one's near end, both ways.
    const auto& nr = a.back().y > b.back().y ? a : b;
    const auto& fr = a.back().y > b.back().y ? b : a;
    const double gap = std::max(0.0, nr.back().y - fr.front().y);
    const double allow = tol + 0.2 * gap;
    const size_t m = nr.size();
    const double x1 = extrapolate(nr[m - 2], nr[m - 1], fr.front().y);
    const double x2 = extrapolate(fr[1], fr[0], nr.back().y);
    return std::abs(x1 - fr.front().x) <= allow && std::abs(x2 - nr.back().x) <= allow;
  }

  /// Drops candidates within min_slant_deg of horizontal, and their cells.
  void dropFlatCandidates(std::vector<PolarLine>& cands) {
    size_t out = 0;
    for (size_t i = 0; i < cands.size(); ++i) {
      // Direction (-sin, cos) of a Y-up line: its angle to the horizontal is |90 - theta|.
      const double slant = std::abs(90.0 - normalizeLine(cands[i]).theta_deg);
      if (slant < p_.min_slant_deg) continue;
      cands[out] = cands[i];
      cells_[out] = cells_[i];
      ++out;
    }
    cands.resize(out);
    cells_.resize(out);
  }

  MhtParams p_;
  int cols_ = 0, rows_ = 0;
  const cv::Mat* frame_ = nullptr;  // the frame being detected, during detect() only
  std::vector<double> spans_;       // per lane, rows covered by its pieces, px
  cv::Mat binary_;
  HoughAccumulator hough_;
  std::vector<Cell> cells_;  // per candidate, the partition it came from
  std::vector<int> lane_of_;
  std::vector<Piece> pieces_;
};

class ClassicalDetector final : public LaneDetector {
 public:
  explicit ClassicalDetector(const ClassicalHoughParams& p) : p_(p) {
    CV_Assert(p_.roi_rows > 0 && p_.max_lanes >= 0 && p_.top_lines >= 0);
    CV_Assert(p_.min_line_votes >= 0 && p_.merge_theta_deg >= 0 && p_.merge_r_px >= 0);
    hough_.setResolution(p_.theta_step_deg, p_.rho_step_px);
  }

  LaneResult detect(const cv::Mat& bgr) override {
    checkFrame(bgr, p_.roi_rows);
    const int v_roi = bgr.rows - p_.roi_rows;
    remapColors(bgr.rowRange(v_roi, bgr.rows), binary_, p_.remap);
    const PolarFrame global = thesisReference(bgr.cols, bgr.rows);

    LaneResult res;
    const int min_votes = std::max(1, static_cast<int>(std::ceil(p_.min_line_votes)));
    if (hough_.collectPoints(binary_) >= min_votes) {
      hough_.vote(binary_.size());
      hough_.topLines(p_.top_lines, min_votes, peaks_);
      for (const HoughPeak& pk : peaks_) res.candidates.push_back(toGlobal(pk, 0, v_roi, global));
    }
    res.lanes = groupLines(res.candidates, p_.merge_theta_deg, p_.merge_r_px, 0.0, p_.max_lanes);
    fillLinePolylines(res, bgr.cols, bgr.rows, p_.roi_rows);
    return res;
  }

  std::string name() const override { return "classical"; }

 private:
  ClassicalHoughParams p_;
  cv::Mat binary_;
  HoughAccumulator hough_;
  std::vector<HoughPeak> peaks_;
};

}  // namespace

std::vector<PolarLine> groupLines(std::vector<PolarLine> lines, double tol_theta_deg,
                                  double tol_r_px, double min_intensity, int max_lines) {
  return groupLinesImpl(std::move(lines), tol_theta_deg, tol_r_px, min_intensity, max_lines,
                        nullptr);
}

namespace {

std::vector<PolarLine> groupLinesImpl(std::vector<PolarLine> lines, double tol_theta_deg,
                                      double tol_r_px, double min_intensity, int max_lines,
                                      std::vector<int>* lane_of) {
  CV_Assert(tol_theta_deg >= 0 && tol_r_px >= 0 && max_lines >= 0);
  for (PolarLine& l : lines) l = normalizeLine(l);
  // Sorting indices (stably, same comparator) visits the lines in the same order as sorting
  // the lines themselves, and remembers where each came from.
  std::vector<int> order(lines.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return lines[a].intensity > lines[b].intensity; });
  struct Cluster {
    PolarLine rep;
    double sum_w = 0, sum_r = 0, sum_t = 0;
  };
  std::vector<Cluster> clusters;
  std::vector<int> cluster_of(lines.size(), -1);
  for (int idx : order) {
    const PolarLine& l = lines[idx];
    Cluster* home = nullptr;
    for (Cluster& c : clusters) {
      const PolarDelta d = polarDelta(l, c.rep);
      if (d.dtheta_deg <= tol_theta_deg && d.dr_px <= tol_r_px) {
        home = &c;
        break;
      }
    }
    if (!home) {
      clusters.push_back({l});
      home = &clusters.back();
    }
    cluster_of[idx] = static_cast<int>(home - clusters.data());
    // Same line written near the representative's theta, so the mean does not straddle 0/180.
    double r = l.r, t = l.theta_deg;
    if (t - home->rep.theta_deg > 90.0) {
      t -= 180.0;
      r = -r;
    } else if (home->rep.theta_deg - t > 90.0) {
      t += 180.0;
      r = -r;
    }
    home->sum_w += l.intensity;
    home->sum_r += l.intensity * r;
    home->sum_t += l.intensity * t;
  }
  std::vector<std::pair<PolarLine, int>> kept;  // with the cluster index
  for (size_t k = 0; k < clusters.size(); ++k) {
    const Cluster& c = clusters[k];
    if (c.sum_w < min_intensity || c.sum_w <= 0) continue;
    kept.push_back(
        {normalizeLine({c.sum_r / c.sum_w, c.sum_t / c.sum_w, c.sum_w}), static_cast<int>(k)});
  }
  std::stable_sort(kept.begin(), kept.end(), [](const auto& a, const auto& b) {
    return a.first.intensity > b.first.intensity;
  });
  if (static_cast<int>(kept.size()) > max_lines) kept.resize(max_lines);
  std::vector<PolarLine> out;
  std::vector<int> lane_of_cluster(clusters.size(), -1);
  for (size_t i = 0; i < kept.size(); ++i) {
    out.push_back(kept[i].first);
    lane_of_cluster[kept[i].second] = static_cast<int>(i);
  }
  if (lane_of) {
    lane_of->resize(lines.size());
    for (size_t i = 0; i < lines.size(); ++i) (*lane_of)[i] = lane_of_cluster[cluster_of[i]];
  }
  return out;
}

}  // namespace

std::vector<cv::Point2d> linePolyline(const PolarLine& lane, int cols, int rows, int roi_rows) {
  CV_Assert(cols > 0 && rows > 0 && roi_rows > 0 && roi_rows <= rows);
  cv::Point2d p0, p1;
  if (!clipToRows(lane, thesisReference(cols, rows), rows - roi_rows - 0.5, rows - 0.5, cols, p0,
                  p1))
    return {};
  if (p0.y < p1.y) std::swap(p0, p1);  // near end first
  return {p0, p1};
}

namespace {

/// The ridge check of RemapParams on a remapped mask, in place: per row, each run is first cut
/// to its core (pixels at least ridge_core_ratio x its brightest), which splits a marking from a
/// lighter gutter or curb it touches; then each core run must be short and darker on both sides.
void keepRidges(const cv::Mat& bgr, cv::Mat& binary, const RemapParams& p) {
  CV_Assert(p.ridge_ratio > 0 && p.ridge_side_px > 0 && p.ridge_max_run_px > 0);
  CV_Assert(p.ridge_threshold_scale > 0 && p.ridge_threshold_scale <= 1);
  CV_Assert(p.ridge_core_ratio >= 0 && p.ridge_core_ratio <= 1);
  const int cols = bgr.cols;
  for (int y = 0; y < bgr.rows; ++y) {
    const uchar* src = bgr.ptr<uchar>(y);
    uchar* dst = binary.ptr<uchar>(y);
    auto level = [&](int x) { return static_cast<int>(std::min(src[3 * x + 1], src[3 * x + 2])); };
    // [a, b) runs of marked pixels, each handed to f(a, b, peak).
    auto forRuns = [&](auto&& f) {
      for (int a = 0; a < cols;) {
        if (!dst[a]) {
          ++a;
          continue;
        }
        int b = a, peak = 0;
        for (; b < cols && dst[b]; ++b) peak = std::max(peak, level(b));
        f(a, b, peak);
        a = b;
      }
    };
    forRuns([&](int a, int b, int peak) {
      const double core = p.ridge_core_ratio * peak;
      for (int x = a; x < b; ++x)
        if (level(x) < core) dst[x] = 0;
    });
    forRuns([&](int a, int b, int peak) {
      bool keep = b - a <= p.ridge_max_run_px;
      const double limit = p.ridge_ratio * peak;
      if (keep && a > 0) {
        int side = 255;
        for (int x = std::max(0, a - p.ridge_side_px); x < a; ++x) side = std::min(side, level(x));
        keep = side <= limit;
      }
      if (keep && b < cols) {
        int side = 255;
        for (int x = b; x < std::min(cols, b + p.ridge_side_px); ++x)
          side = std::min(side, level(x));
        keep = side <= limit;
      }
      if (!keep) std::fill(dst + a, dst + b, 0);
    });
  }
}

}  // namespace

RemapParams effectiveRemap(const cv::Mat& bgr, const RemapParams& p) {
  RemapParams out = p;
  out.adaptive = false;
  if (!p.adaptive) return out;
  CV_Assert(!bgr.empty() && bgr.type() == CV_8UC3);
  CV_Assert(p.adaptive_percentile > 0 && p.adaptive_percentile <= 1 && p.adaptive_ref_level > 0);
  CV_Assert(0 < p.adaptive_min_scale && p.adaptive_min_scale <= p.adaptive_max_scale);
  CV_Assert(p.adaptive_dead_band >= 0);
  // Histogram of min(R, G): a pixel passes Table 3.2 exactly when this exceeds low_max.
  int hist[256] = {};
  for (int y = 0; y < bgr.rows; ++y) {
    const uchar* src = bgr.ptr<uchar>(y);
    for (int x = 0; x < bgr.cols; ++x) ++hist[std::min(src[3 * x + 1], src[3 * x + 2])];
  }
  const double need = p.adaptive_percentile * static_cast<double>(bgr.total());
  int level = 0;
  for (double cum = 0; level < 255; ++level) {
    cum += hist[level];
    if (cum >= need) break;
  }
  double s = level / p.adaptive_ref_level;
  if (std::abs(s - 1.0) <= p.adaptive_dead_band) return out;
  s = std::clamp(s, p.adaptive_min_scale, p.adaptive_max_scale);
  out.low_max = std::min(255, static_cast<int>(std::lround(s * p.low_max)));
  out.mid_max = std::min(255, static_cast<int>(std::lround(s * p.mid_max)));
  return out;
}

#if (defined(__GNUC__) || defined(__clang__)) && defined(__x86_64__)
#define ADES_REMAP_SSSE3 1
/// remapColors()' rule on a row's pixels in whole groups of 16, with SSSE3 byte shuffles (checked
/// at run time; the build stays baseline x86-64, whose 3-channel deinterleave is slow): each byte
/// is compared with t in place, byte k is ANDed with byte k + 1 (so byte 3i + 1 holds
/// G > t && R > t for pixel i) and those bytes are gathered. Returns the pixels done.
static __attribute__((target("ssse3"))) int remapRowSsse3(const uchar* src, uchar* dst, int cols,
                                                          int t) {
  // x > t for unsigned bytes: max(x, t + 1) == x. Thresholds outside [0, 255) are left to the
  // scalar loop.
  if (t < 0 || t >= 255) return 0;
  const __m128i t1 = _mm_set1_epi8(static_cast<char>(t + 1));
  const __m128i g0 = _mm_setr_epi8(1, 4, 7, 10, 13, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1);
  const __m128i g1 = _mm_setr_epi8(-1, -1, -1, -1, -1, 0, 3, 6, 9, 12, 15, -1, -1, -1, -1, -1);
  const __m128i g2 = _mm_setr_epi8(-1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, 2, 5, 8, 11, 14);
  int x = 0;
  for (; x + 16 <= cols; x += 16) {
    const uchar* p = src + 3 * x;
    const __m128i a0 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p));
    const __m128i a1 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + 16));
    const __m128i a2 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + 32));
    const __m128i m0 = _mm_cmpeq_epi8(_mm_max_epu8(a0, t1), a0);
    const __m128i m1 = _mm_cmpeq_epi8(_mm_max_epu8(a1, t1), a1);
    const __m128i m2 = _mm_cmpeq_epi8(_mm_max_epu8(a2, t1), a2);
    // Byte k of c_j: mask k AND mask k + 1 of the 48 bytes (c0 bytes 0-15, c1 16-31, c2 32-46).
    const __m128i c0 = _mm_and_si128(m0, _mm_alignr_epi8(m1, m0, 1));
    const __m128i c1 = _mm_and_si128(m1, _mm_alignr_epi8(m2, m1, 1));
    const __m128i c2 = _mm_and_si128(m2, _mm_srli_si128(m2, 1));
    // Pixel i's G is byte 3i + 1: 1..13 in c0, 16..31 -> 0..15 of c1, 34..46 -> 2..14 of c2.
    const __m128i out = _mm_or_si128(
        _mm_or_si128(_mm_shuffle_epi8(c0, g0), _mm_shuffle_epi8(c1, g1)), _mm_shuffle_epi8(c2, g2));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(dst + x), out);
  }
  return x;
}
#else
#define ADES_REMAP_SSSE3 0
#endif

void remapColors(const cv::Mat& bgr, cv::Mat& binary, const RemapParams& params) {
  CV_Assert(!bgr.empty() && bgr.type() == CV_8UC3);
  CV_Assert(0 <= params.low_max && params.low_max <= params.mid_max && params.mid_max <= 255);
  const RemapParams p = effectiveRemap(bgr, params);
  binary.create(bgr.size(), CV_8UC1);
  // Table 3.2: R' = R > low_max, G' = G > low_max, B' = B > mid_max. White (1,1,1) and yellow
  // (1,1,0) are exactly R' && G', so blue never decides and is not read.
  const int t = params.ridge_check
                    ? static_cast<int>(std::lround(params.ridge_threshold_scale * p.low_max))
                    : p.low_max;
#if ADES_REMAP_SSSE3
  const bool ssse3 = __builtin_cpu_supports("ssse3");
#endif
  for (int y = 0; y < bgr.rows; ++y) {
    const uchar* src = bgr.ptr<uchar>(y);
    uchar* dst = binary.ptr<uchar>(y);
    int x = 0;
#if ADES_REMAP_SSSE3
    if (ssse3) x = remapRowSsse3(src, dst, bgr.cols, t);
#endif
#if CV_SIMD128
    // The compiler does not vectorise the 3-channel stride on its own.
    const cv::v_uint8x16 thr = cv::v_setall_u8(static_cast<uchar>(t));
    for (; x + 16 <= bgr.cols; x += 16) {
      cv::v_uint8x16 b, g, r;
      cv::v_load_deinterleave(src + 3 * x, b, g, r);
      cv::v_store(dst + x, (g > thr) & (r > thr));
    }
#endif
    for (; x < bgr.cols; ++x) dst[x] = (src[3 * x + 1] > t) & (src[3 * x + 2] > t) ? 255 : 0;
  }
  if (params.ridge_check) keepRidges(bgr, binary, params);
}

MhtParams robustMhtParams() {
  MhtParams p;
  p.remap.adaptive = true;
  p.remap.ridge_check = true;
  p.fit_polynomial = true;
  p.extend_polylines = true;
  p.extend_far_max_rows = 24.0;
  p.min_slant_deg = 8.0;
  p.min_lane_rows = 20.0;
  p.min_partition_votes = 0.3;
  p.min_cluster_intensity = 40.0;
  p.merge_lanes_px = 8.0;
  p.max_lanes = 4;
  return p;
}

LaneResult detectLanesMht(const cv::Mat& bgr, const MhtParams& p) {
  return MhtDetector(p).detect(bgr);
}

LaneResult detectLanesClassical(const cv::Mat& bgr, const ClassicalHoughParams& p) {
  return ClassicalDetector(p).detect(bgr);
}

std::unique_ptr<LaneDetector> makeMhtDetector(const MhtParams& p) {
  return std::make_unique<MhtDetector>(p);
}

std::unique_ptr<LaneDetector> makeClassicalDetector(const ClassicalHoughParams& p) {
  return std::make_unique<ClassicalDetector>(p);
}

}  // namespace ades::pipeline
