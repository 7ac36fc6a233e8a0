#include "ades/ground_truth/lane_scoring.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

namespace ades::ground_truth {
namespace {

struct Search {
  const std::vector<std::vector<double>>& cost;  // [det][gt], +inf when not compatible
  std::vector<int> assign, best_assign;          // det -> gt or -1
  std::vector<bool> used;
  int best_count = -1;
  double best_cost = std::numeric_limits<double>::infinity();

  void run(size_t d, int count, double total) {
    if (d == cost.size()) {
      if (count > best_count || (count == best_count && total < best_cost)) {
        best_count = count;
        best_cost = total;
        best_assign = assign;
      }
      return;
    }
    // Bound: even matching every remaining detection cannot beat the best count.
    if (count + int(cost.size() - d) < best_count) return;
    for (size_t g = 0; g < used.size(); ++g) {
      if (used[g] || !std::isfinite(cost[d][g])) continue;
      used[g] = true;
      assign[d] = int(g);
      run(d + 1, count + 1, total + cost[d][g]);
      used[g] = false;
    }
    assign[d] = -1;
    run(d + 1, count, total);
  }
};

}  // namespace

FrameLaneScore scoreLanes(const std::vector<LaneBoundaryGt>& gt,
                          const std::vector<pipeline::PolarLine>& detections,
                          const LaneMatchParams& p) {
  CV_Assert(p.max_dtheta_deg > 0 && p.max_dr_px > 0);
  std::vector<std::vector<double>> cost(detections.size(),
                                        std::vector<double>(gt.size(), INFINITY));
  for (size_t d = 0; d < detections.size(); ++d)
    for (size_t g = 0; g < gt.size(); ++g) {
      const auto delta = pipeline::polarDelta(detections[d], gt[g].line);
      if (delta.dtheta_deg <= p.max_dtheta_deg && delta.dr_px <= p.max_dr_px)
        cost[d][g] = delta.dtheta_deg / p.max_dtheta_deg + delta.dr_px / p.max_dr_px;
    }
  FrameLaneScore s;
  Search search{cost, std::vector<int>(detections.size(), -1),
                {},   std::vector<bool>(gt.size()),
                -1,   INFINITY};
  if (detections.size() <= 8) {
    // Exhaustive: a frame has a handful of lines and the detectors return at most a few.
    search.run(0, 0, 0.0);
  } else {
    // Greedy by cost for unusually long lists.
    search.best_assign.assign(detections.size(), -1);
    std::vector<std::tuple<double, int, int>> pairs;
    for (size_t d = 0; d < detections.size(); ++d)
      for (size_t g = 0; g < gt.size(); ++g)
        if (std::isfinite(cost[d][g])) pairs.emplace_back(cost[d][g], int(d), int(g));
    std::sort(pairs.begin(), pairs.end());
    for (const auto& [c, d, g] : pairs) {
      if (search.best_assign[d] >= 0 || search.used[g]) continue;
      search.best_assign[d] = g;
      search.used[g] = true;
    }
  }
  for (size_t d = 0; d < detections.size(); ++d)
    if (search.best_assign[d] >= 0) s.matches.emplace_back(search.best_assign[d], int(d));
  s.tp = static_cast<int>(s.matches.size());
  s.fp = static_cast<int>(detections.size()) - s.tp;
  s.fn = static_cast<int>(gt.size()) - s.tp;
  return s;
}

}  // namespace ades::ground_truth
