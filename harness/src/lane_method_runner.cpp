#include "lane_method_runner.hpp"

#include "timing.hpp"

namespace ades::harness {

LaneMethodRunner::LaneMethodRunner(const std::vector<std::string>& names) {
  for (const std::string& name : names) {
    const LaneMethod* m = findLaneMethod(name);
    CV_Assert(m != nullptr);
    Detector& d = detectors_[m->detector];
    if (!d.detector) {
      const LaneDetectorEntry* e = findLaneDetector(m->detector);
      CV_Assert(e != nullptr);
      d.detector = e->make();
    }
    Method run{m, &d, m->make_tracker ? m->make_tracker() : nullptr, nullptr, {}};
    if (!m->jitter_key.empty() && !run.tracker) run.jitter_ids = pipeline::makeNoTracker();
    methods_.push_back(std::move(run));
  }
  outputs_.resize(methods_.size());
}

const std::vector<LaneMethodOutput>& LaneMethodRunner::run(const cv::Mat& bgr) {
  frame_size_ = bgr.size();
  for (auto& [name, d] : detectors_) {
    const auto t = Clock::now();
    d.result = d.detector->detect(bgr);
    d.ms = msSince(t);
  }
  for (size_t i = 0; i < methods_.size(); ++i) {
    Method& m = methods_[i];
    LaneMethodOutput& out = outputs_[i];
    out.method = m.method;
    out.detection = &m.detector->result;
    if (!m.tracker) {
      out.lines = m.detector->result.lanes;
      out.polylines = m.detector->result.polylines;
      out.tracks.clear();
      out.ms = m.detector->ms;
      continue;
    }
    const auto t = Clock::now();
    out.tracks = m.tracker->update(m.detector->result.lanes);
    if (m.method->report == TrackReport::kReported)
      out.tracks = pipeline::reportedTracks(out.tracks);
    out.lines.clear();
    for (const auto& tl : out.tracks) out.lines.push_back(tl.line);
    out.polylines = pipeline::trackedLanePolylines(out.tracks, m.detector->result, frame_size_);
    out.ms = m.detector->ms + msSince(t);
  }
  return outputs_;
}

void LaneMethodRunner::addJitter(std::map<std::string, LaneJitterTotals>& jitter) {
  for (size_t i = 0; i < methods_.size(); ++i) {
    Method& m = methods_[i];
    if (m.method->jitter_key.empty()) continue;
    const std::vector<pipeline::TrackedLane> tracks =
        m.jitter_ids ? m.jitter_ids->update(outputs_[i].lines) : outputs_[i].tracks;
    LaneJitterTotals& j = jitter[m.method->jitter_key];
    std::map<int, pipeline::PolarLine> now;
    for (const auto& tl : tracks) {
      const auto it = m.last.find(tl.id);
      if (it != m.last.end()) {
        const pipeline::PolarDelta d = pipeline::polarDelta(it->second, tl.line);
        j.sum_dr_px += d.dr_px;
        j.sum_dtheta_deg += d.dtheta_deg;
        ++j.pairs;
      }
      now[tl.id] = tl.line;
    }
    m.last = std::move(now);
  }
}

}  // namespace ades::harness
