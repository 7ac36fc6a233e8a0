#include "ades/harness/run_loop.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <iterator>

#include "ades/ground_truth/lane_metrics.hpp"
#include "ades/pipeline/frame.hpp"
#include "frame_source.hpp"
#include "lane_method_runner.hpp"
#include "progress.hpp"
#include "run_outputs.hpp"
#include "run_report.hpp"
#include "timing.hpp"

namespace ades::harness {
namespace {

// One run: the methods, their accumulators and the per-stage times.
class RunLoop {
 public:
  RunLoop(const sim::Scenario& sc, const RunOptions& opt, const MethodSelection& methods)
      : sc_(sc),
        opt_(opt),
        lanes_(methods.lanes),
        frame_size_(sc.camera.width, sc.camera.height),
        h_samples_(ground_truth::tusimpleFullHSamples(sc.camera.height)),
        h_samples_roi_(ground_truth::tusimpleHSamples(sc.camera.height)),
        lane_scorer_(frame_size_, h_samples_) {
    res_.scenario = sc.name;
    res_.methods = methods;
    const double dt = 1.0 / pipeline::kFrameRateHz;
    res_.frames_planned = static_cast<long>(std::floor(sc.duration_s / dt + 1e-9));
    if (opt.max_frames >= 0) res_.frames_planned = std::min(res_.frames_planned, opt.max_frames);
    if (opt.sign_model && methods.hasSign("ga"))
      res_.classification_model = opt.sign_model_path + " (" + opt.sign_model->name() + ")";
    SignDetectorConfig config{opt.sign_params, opt.peer_params, sc.seed};
    for (const std::string& name : methods.signs) {
      SignRun s;
      s.entry = findSignDetector(name);
      s.detector = s.entry->make(config);
      signs_.push_back(std::move(s));
    }
    for (const std::string& k : timingStages(methods)) times_[k].reserve(res_.frames_planned);
  }

  RunResult run() {
    FrameSource source(sc_, res_.frames_planned, opt_.render_ahead);
    res_.signs_placed = source.info().signs_placed;
    RunOutputs outputs(sc_, opt_, res_.methods, source.info().time0_s);
    res_.out_dir = outputs.dir().string();
    Progress progress(opt_.progress, "ades", "fps");
    SceneFrame f;
    const auto t_loop = Clock::now();
    auto t_frame = t_loop;
    while (source.next(f)) {
      recordScene(f);
      const auto& lanes = lanes_.run(f.bgr);
      for (const auto& out : lanes) times_["lanes_" + out.method->name].push_back(out.ms);
      lanes_.addJitter(res_.jitter);
      detectSigns(f);
      const auto t = Clock::now();
      scoreLanes(f, lanes);
      times_["lanes_metrics"].push_back(msSince(t));
      scoreSigns(f);
      outputs.addFrame(f, lanes, lane_scores_, gt_x_, signs_);
      times_["total"].push_back(msSince(t_frame));
      t_frame = Clock::now();
      res_.frames = f.index + 1;
      progress.update(sc_.name + ": frame", res_.frames, res_.frames_planned);
    }
    const double loop_ms = msSince(t_loop);
    progress.update(sc_.name + ": frame", res_.frames, res_.frames_planned, true);
    res_.ended_early = res_.frames < res_.frames_planned;
    if (res_.ended_early && opt_.progress)
      std::fprintf(stderr, "[ades] %s: the ego left the network after %ld of %ld frames\n",
                   sc_.name.c_str(), res_.frames, res_.frames_planned);
    for (auto& [k, v] : times_)
      if (!v.empty()) res_.timing[k] = {percentile(v, 0.5), percentile(v, 0.95)};
    res_.loop_fps = loop_ms > 0 ? res_.frames / (loop_ms / 1000.0) : 0.0;
    res_.metrics_json = metricsJson(res_, sc_).dump(2) + "\n";
    outputs.commit(res_, res_.classification_model.empty() ? nullptr : opt_.sign_model.get());
    return std::move(res_);
  }

 private:
  void recordScene(const SceneFrame& f) {
    times_["sim"].push_back(f.sim_ms);
    times_["render"].push_back(f.render_ms);
    times_["effects"].push_back(f.effects_ms);
    times_["ground_truth"].push_back(f.ground_truth_ms);
    res_.gt_boundaries += static_cast<long>(f.lanes.size());
    res_.gt_boundaries_full += static_cast<long>(f.lanes_full.size());
    res_.sign_views += static_cast<long>(f.signs.size());
    res_.sign_views_counted +=
        std::count_if(f.signs.begin(), f.signs.end(), [](const auto& g) { return g.counted; });
  }

  void detectSigns(const SceneFrame& f) {
    for (SignRun& s : signs_) {
      const std::string& name = s.entry->name;
      auto t = Clock::now();
      s.result = s.detector->detect(f.bgr);
      times_[name == "ga" ? "sign_detection" : "sign_detection_" + name].push_back(msSince(t));
      if (name == "ga" && !res_.classification_model.empty()) {
        t = Clock::now();
        opt_.sign_model->classify(s.result.signs);
        times_["sign_classification"].push_back(msSince(t));
      }
    }
  }

  void scoreSigns(const SceneFrame& f) {
    const auto t = Clock::now();
    for (SignRun& s : signs_) {
      s.score = ground_truth::scoreSigns(f.signs, s.result.signs);
      res_.signs[s.entry->name].add(f.signs, s.result.signs, s.score);
      if (s.entry->name == "ga" && !res_.classification_model.empty())
        res_.classification.add(f.signs, s.result.signs, s.score);
    }
    times_["score"].push_back(msSince(t));
  }

  // Every lane method four ways and the lateral error of the ego lane's boundaries, on the same
  // frame: the thesis' (r, θ) matching and TuSimple on the ROI's rows against the ROI truth;
  // TuSimple on its own rows and CULane against the full-lane truth.
  void scoreLanes(const SceneFrame& f, const std::vector<LaneMethodOutput>& lanes) {
    const std::vector<ground_truth::LanePolyline> gt_lanes =
        ground_truth::fullLanesFromGroundTruth(f.lanes_full);
    const double ground_z = f.camera.position().z() - f.camera.params().mount_height_m;
    // Its TuSimple xs (of the lanes TuSimple would label) and CULane masks, once a frame.
    const std::vector<bool> labelled = ground_truth::tusimpleSelection(f.lanes_full);
    lane_scorer_.setGroundTruth(gt_lanes, &labelled);
    gt_x_ = lane_scorer_.gtTusimple();
    std::vector<ground_truth::LanePolyline> roi_lanes;
    const std::vector<bool> roi_labelled = ground_truth::tusimpleSelection(f.lanes);
    for (size_t g = 0; g < f.lanes.size(); ++g)
      if (roi_labelled[g]) roi_lanes.push_back(f.lanes[g].image_polyline);
    gt_x_roi_ = ground_truth::tusimpleLanes(roi_lanes, h_samples_roi_, frame_size_.width);
    // The ego boundaries' points 10 m and 20 m ahead, back-projected once for every method.
    ahead_.assign(f.lanes_full.size(), {});
    for (size_t g = 0; g < f.lanes_full.size(); ++g)
      if (f.lanes_full[g].bounds_ego)
        ahead_[g] = {ground_truth::lanePointAhead(gt_lanes[g], 10.0, f.camera, ground_z),
                     ground_truth::lanePointAhead(gt_lanes[g], 20.0, f.camera, ground_z)};
    lane_scores_.resize(lanes.size());
    for (size_t i = 0; i < lanes.size(); ++i) {
      LaneMethodTotals& m = res_.lane_methods[lanes[i].method->name];
      LaneFrameScores& s = lane_scores_[i];
      s.thesis = ground_truth::scoreLanes(f.lanes, lanes[i].lines);
      m.thesis.add(s.thesis);
      const std::vector<ground_truth::LanePolyline>& pred = scorable(lanes[i].polylines);
      s.tusimple_x = ground_truth::tusimpleLanes(pred, h_samples_, frame_size_.width);
      m.tusimple.add(lane_scorer_.scoreTusimple(s.tusimple_x));
      m.tusimple_roi.add(ground_truth::scoreTusimple(
          ground_truth::tusimpleLanes(pred, h_samples_roi_, frame_size_.width), gt_x_roi_,
          h_samples_roi_, frame_size_.width));
      const auto cu = lane_scorer_.scoreCulane(pred);
      m.culane.add(cu);
      for (const auto& [gi, pi] : cu.matches) {
        if (!f.lanes_full[gi].bounds_ego) continue;
        m.lateral_10m.push_back(
            ground_truth::lateralErrorMetres(ahead_[gi][0], pred[pi], f.camera, ground_z));
        m.lateral_20m.push_back(
            ground_truth::lateralErrorMetres(ahead_[gi][1], pred[pi], f.camera, ground_z));
      }
    }
  }

  // The polylines a lane metric can score (two points or more), copied only when some are not.
  const std::vector<ground_truth::LanePolyline>& scorable(
      const std::vector<ground_truth::LanePolyline>& polylines) {
    const auto short_line = [](const auto& l) { return l.size() < 2; };
    if (std::none_of(polylines.begin(), polylines.end(), short_line)) return polylines;
    pred_.clear();
    std::copy_if(polylines.begin(), polylines.end(), std::back_inserter(pred_),
                 [&](const auto& l) { return !short_line(l); });
    return pred_;
  }

  const sim::Scenario& sc_;
  const RunOptions& opt_;
  RunResult res_;
  LaneMethodRunner lanes_;
  std::vector<SignRun> signs_;
  cv::Size frame_size_;
  std::vector<int> h_samples_;      // px, TuSimple's own rows (the full-lane scores)
  std::vector<int> h_samples_roi_;  // px, the ROI's rows (tusimple_roi)
  ground_truth::LaneFrameScorer lane_scorer_;
  std::vector<std::array<ground_truth::LanePointAhead, 2>> ahead_;
  std::vector<ground_truth::LanePolyline> pred_;   // per gt lane: 10 m, 20 m
  std::vector<std::vector<int>> gt_x_, gt_x_roi_;  // px, the truths' TuSimple xs
  std::vector<LaneFrameScores> lane_scores_;
  std::map<std::string, std::vector<double>> times_;
};

}  // namespace

RunResult runScenario(const sim::Scenario& sc, const RunOptions& opt) {
  RunLoop loop(sc, opt, resolveMethods(sc, opt.methods));
  return loop.run();
}

}  // namespace ades::harness
