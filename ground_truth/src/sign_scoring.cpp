#include "ades/ground_truth/sign_scoring.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <tuple>

#include "ades/sim/sign_catalog.hpp"

namespace ades::ground_truth {
namespace {

constexpr pipeline::SignShape kShapes[] = {pipeline::SignShape::kCircle,
                                           pipeline::SignShape::kTriangle};

double ratio(long num, long den) {
  return den > 0 ? double(num) / double(den) : std::numeric_limits<double>::quiet_NaN();
}

bool isCountedTarget(const SignGt& g, pipeline::SignShape s) {
  const auto t = targetShape(g.class_id);
  return g.counted && t && *t == s;
}

}  // namespace

std::optional<pipeline::SignShape> targetShape(int class_id) {
  const sim::SignClass* c = sim::findSignClass(class_id);
  if (!c || !c->red_rim) return std::nullopt;
  if (c->shape == sim::SignShape::kCircle) return pipeline::SignShape::kCircle;
  if (c->shape == sim::SignShape::kTriangle) return pipeline::SignShape::kTriangle;
  return std::nullopt;
}

std::vector<int> matchBoxes(const std::vector<cv::Rect2d>& gt,
                            const std::vector<cv::Rect2d>& detections, double min_iou) {
  struct Pair {
    double iou;
    int det, gt;
  };
  std::vector<Pair> pairs;
  for (size_t d = 0; d < detections.size(); ++d)
    for (size_t g = 0; g < gt.size(); ++g) {
      const double iou = pipeline::boxIou(gt[g], detections[d]);
      if (iou >= min_iou && iou > 0.0) pairs.push_back({iou, int(d), int(g)});
    }
  // Highest IoU first; ties by detection, then ground-truth index, so the result is stable.
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) {
    return std::make_tuple(-a.iou, a.det, a.gt) < std::make_tuple(-b.iou, b.det, b.gt);
  });
  std::vector<int> match(detections.size(), -1);
  std::vector<bool> used(gt.size(), false);
  for (const Pair& p : pairs) {
    if (match[size_t(p.det)] >= 0 || used[size_t(p.gt)]) continue;
    match[size_t(p.det)] = p.gt;
    used[size_t(p.gt)] = true;
  }
  return match;
}

SignFrameScore scoreSigns(const std::vector<SignGt>& gt,
                          const std::vector<pipeline::SignDetection>& detections,
                          const SignScoreParams& p) {
  SignFrameScore out;
  out.outcomes.assign(detections.size(), DetectionOutcome::kFalsePositive);
  out.matched_gt.assign(detections.size(), -1);
  for (const pipeline::SignShape s : kShapes) {
    std::vector<int> target_idx, other_idx, det_idx;
    std::vector<cv::Rect2d> target_boxes, det_boxes;
    for (size_t i = 0; i < gt.size(); ++i) {
      if (isCountedTarget(gt[i], s)) {
        target_idx.push_back(int(i));
        target_boxes.push_back(gt[i].bbox);
      } else {
        other_idx.push_back(int(i));
      }
    }
    for (size_t d = 0; d < detections.size(); ++d)
      if (detections[d].shape == s) {
        det_idx.push_back(int(d));
        det_boxes.push_back(detections[d].bbox);
      }
    const std::vector<int> match = matchBoxes(target_boxes, det_boxes, p.min_iou);
    SignShapeCounts& c = out.by_shape[s];
    c.gt = long(target_idx.size());
    for (size_t k = 0; k < det_idx.size(); ++k) {
      const size_t d = size_t(det_idx[k]);
      if (match[k] >= 0) {
        out.outcomes[d] = DetectionOutcome::kTruePositive;
        out.matched_gt[d] = target_idx[size_t(match[k])];
        ++c.tp;
        continue;
      }
      // Not on a target of this shape: on another sign it is neither right nor wrong. A
      // duplicate on a matched target overlaps only that target, so it stays a FP.
      const bool on_other = std::any_of(other_idx.begin(), other_idx.end(), [&](int g) {
        const double iou = pipeline::boxIou(gt[size_t(g)].bbox, detections[d].bbox);
        return iou >= p.min_iou && iou > 0.0;
      });
      if (on_other) {
        out.outcomes[d] = DetectionOutcome::kDontCare;
      } else {
        ++c.fp;
      }
    }
    c.fn = c.gt - c.tp;
  }
  return out;
}

double SignShapeTotals::tpr() const {
  return ratio(tp, gt);
}
double SignShapeTotals::missRate() const {
  return ratio(fn, gt);
}
double SignShapeTotals::fpPerFrame() const {
  return ratio(fp, frames);
}
double SignShapeTotals::precision() const {
  return ratio(tp, tp + fp);
}

double SignTrackTotals::tpr() const {
  return ratio(detected, gt);
}

void SignScoreAccumulator::add(const std::vector<SignGt>& gt,
                               const std::vector<pipeline::SignDetection>& detections,
                               const SignFrameScore& score) {
  if (score.outcomes.size() != detections.size() || score.matched_gt.size() != detections.size())
    throw std::invalid_argument("SignScoreAccumulator::add: score has " +
                                std::to_string(score.outcomes.size()) + " outcomes for " +
                                std::to_string(detections.size()) + " detections");
  ++frames_;
  for (const pipeline::SignShape s : kShapes) {
    SignShapeTotals& t = totals_[s];
    const auto it = score.by_shape.find(s);
    if (it != score.by_shape.end()) {
      t.gt += it->second.gt;
      t.tp += it->second.tp;
      t.fn += it->second.fn;
      t.fp += it->second.fp;
    }
    ++t.frames;
    for (const SignGt& g : gt)
      if (isCountedTarget(g, s)) gt_instances_[s].insert(g.instance_id);
  }
  for (size_t d = 0; d < detections.size(); ++d) {
    const int track = detections[d].track_id;
    if (track >= 0) track_ids_.insert(track);
    const int g = score.matched_gt[d];
    if (g < 0 || size_t(g) >= gt.size()) continue;
    detected_instances_[detections[d].shape].insert(gt[size_t(g)].instance_id);
    if (track >= 0) matched_track_ids_.insert(track);
  }
}

SignShapeTotals SignScoreAccumulator::frames(pipeline::SignShape s) const {
  const auto it = totals_.find(s);
  return it != totals_.end() ? it->second : SignShapeTotals{};
}

SignTrackTotals SignScoreAccumulator::tracks(pipeline::SignShape s) const {
  SignTrackTotals t;
  const auto g = gt_instances_.find(s);
  const auto d = detected_instances_.find(s);
  if (g != gt_instances_.end()) t.gt = long(g->second.size());
  if (d != detected_instances_.end()) t.detected = long(d->second.size());
  return t;
}

long SignScoreAccumulator::falseTracks() const {
  long n = 0;
  for (const int id : track_ids_) n += matched_track_ids_.count(id) ? 0 : 1;
  return n;
}

}  // namespace ades::ground_truth
