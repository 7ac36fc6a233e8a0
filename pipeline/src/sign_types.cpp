#include "ades/pipeline/sign_types.hpp"

#include <algorithm>

namespace ades::pipeline {

const char* toString(SignShape s) {
  switch (s) {
    case SignShape::kCircle:
      return "circle";
    case SignShape::kTriangle:
      return "triangle";
  }
  return "?";
}

double boxIou(const cv::Rect2d& a, const cv::Rect2d& b) {
  if (a.area() <= 0 || b.area() <= 0) return 0.0;
  const double inter = (a & b).area();
  return inter / (a.area() + b.area() - inter);
}

void TrackIdAssigner::assign(std::vector<SignDetection>& detections) {
  // Greedy by overlap: the best-overlapping (track, detection) pair first.
  struct Pair {
    double iou;
    size_t track, det;
  };
  std::vector<Pair> pairs;
  for (size_t t = 0; t < tracks_.size(); ++t)
    for (size_t d = 0; d < detections.size(); ++d) {
      if (tracks_[t].shape != detections[d].shape) continue;
      const double iou = boxIou(tracks_[t].bbox, detections[d].bbox);
      if (iou >= p_.min_iou) pairs.push_back({iou, t, d});
    }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& x, const Pair& y) {
    if (x.iou != y.iou) return x.iou > y.iou;
    return x.track != y.track ? x.track < y.track : x.det < y.det;
  });
  std::vector<bool> track_used(tracks_.size(), false), det_used(detections.size(), false);
  for (const Pair& q : pairs) {
    if (track_used[q.track] || det_used[q.det]) continue;
    track_used[q.track] = det_used[q.det] = true;
    detections[q.det].track_id = tracks_[q.track].id;
    tracks_[q.track].bbox = detections[q.det].bbox;
    tracks_[q.track].missed = 0;
  }
  for (size_t t = 0; t < tracks_.size(); ++t)
    if (!track_used[t]) ++tracks_[t].missed;
  tracks_.erase(std::remove_if(tracks_.begin(), tracks_.end(),
                               [&](const Track& k) { return k.missed > p_.max_missed; }),
                tracks_.end());
  for (size_t d = 0; d < detections.size(); ++d) {
    if (det_used[d]) continue;
    detections[d].track_id = next_id_++;
    tracks_.push_back({detections[d].track_id, detections[d].shape, detections[d].bbox, 0});
  }
}

void TrackIdAssigner::reset() {
  tracks_.clear();
  next_id_ = 1;
}

}  // namespace ades::pipeline
