// The lane-identity test: scenarios/lane_change.yaml driven frame by frame through
// ScenarioWorld, the MHT detector and the HMM tracker. The dashed line the ego crosses in a
// lane change must stay ONE track while it passes under the camera, and its role must flip:
// the ego lane's left boundary before a change to the left, its right boundary after it (and
// back for the change to the right), in the tracker's output (egoLaneRoles()) as in the ground
// truth (LaneBoundaryGt::ego_left / ego_right). Labelled "scenario" (a full drive, about 8 s).
// The pipeline is the one `ades run` ships as lanes.tracked: robustMhtParams(), the HMM tracker
// and reportedTracks(); the comment above CrossedLineKeepsOneTrackThroughEachChange says what
// the thesis' MHT alone does.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "ades/ground_truth/lane_ground_truth.hpp"
#include "ades/harness/scenario_world.hpp"
#include "ades/pipeline/lane_detection.hpp"
#include "ades/pipeline/lane_roles.hpp"
#include "ades/pipeline/lane_tracking.hpp"
#include "ades/sim/scenario.hpp"

namespace ades::harness {
namespace {

/// What one frame showed about the ground-truth boundaries and the tracks.
struct FrameTrace {
  double t_s = 0.0;  ///< s after frame 0
  int lane_index = -1;
  /// Per ground-truth boundary id: the track it is associated with (absent: not in view).
  std::map<std::string, int> track_of;
  std::string gt_left, gt_right;  ///< boundary ids with ego_left / ego_right ("" if none)
  pipeline::EgoLaneRoles roles;
};

/// The track nearest to a ground-truth line by the tracker's own association distance
/// (polarDelta normalised by the gates, summed), within the gates; -1 if none.
int nearestTrack(const pipeline::PolarLine& gt, const std::vector<pipeline::TrackedLane>& tracks,
                 const pipeline::TrackManagementParams& gates) {
  int best = -1;
  double best_d = std::numeric_limits<double>::infinity();
  for (const pipeline::TrackedLane& t : tracks) {
    const pipeline::PolarDelta d = pipeline::polarDelta(gt, t.line);
    if (d.dtheta_deg > gates.gate_theta_deg || d.dr_px > gates.gate_r_px) continue;
    const double n = d.dtheta_deg / gates.gate_theta_deg + d.dr_px / gates.gate_r_px;
    if (n < best_d) {
      best_d = n;
      best = t.id;
    }
  }
  return best;
}

/// Drives the whole scenario through ScenarioWorld, the robust MHT, the default HMM tracker and
/// its report rule, frame by frame as `ades run` does (render, ID pass, output stage, ground
/// truth, detection).
std::vector<FrameTrace> drive(const sim::Scenario& sc) {
  ScenarioWorld world(sc);
  const std::unique_ptr<pipeline::LaneDetector> mht =
      pipeline::makeMhtDetector(pipeline::robustMhtParams());
  const pipeline::HmmTrackerParams hp;
  const std::unique_ptr<pipeline::LaneTracker> hmm = pipeline::makeHmmTracker(hp);
  const long frames = std::lround(sc.duration_s * pipeline::kFrameRateHz);
  std::vector<FrameTrace> out;
  cv::Mat frame, ids;
  for (long k = 0; k < frames && world.advanceTo(k); ++k) {
    FrameTrace f;
    f.t_s = world.frameTime(k) - world.frameTime(0);
    f.lane_index = world.egoPose().lane_index;
    world.renderColour(frame);
    world.renderIds(ids);
    world.applyEffects(frame);
    const auto gt = ground_truth::computeLaneGroundTruth(world.network(), world.camera(),
                                                         world.egoPose(), ids, sc.markings);
    const pipeline::LaneResult det = mht->detect(frame);
    const std::vector<pipeline::TrackedLane> tracks =
        pipeline::reportedTracks(hmm->update(det.lanes));
    for (const auto& g : gt) {
      f.track_of[g.boundary_id] = nearestTrack(g.line, tracks, hp.tracks);
      if (g.ego_left) f.gt_left = g.boundary_id;
      if (g.ego_right) f.gt_right = g.boundary_id;
    }
    f.roles = pipeline::egoLaneRoles(tracks, frame.size());
    out.push_back(std::move(f));
  }
  return out;
}

/// s of steady driving checked before a change starts and after it ends.
constexpr double kContextS = 1.5;
/// Consecutive frames the crossed boundary may go without an associated track: the tracker
/// itself keeps a track through TrackManagementParams::max_misses - 1 (= 4) missed frames, so
/// a longer gap means the track died and whatever follows is a new identity anyway.
constexpr int kMaxGapFrames = 4;

/// One commanded lane change: [start_s, end_s) after frame 0, delta +1 left / -1 right.
struct LaneChangeWindow {
  double start_s = 0.0;
  double end_s = 0.0;
  int delta = 0;
};

std::vector<LaneChangeWindow> laneChanges(const sim::Scenario& sc) {
  std::vector<LaneChangeWindow> out;
  for (const sim::EgoManeuver& m : sc.ego.maneuvers) {
    if (m.action == sim::EgoManeuver::Action::kChangeLane) {
      out.push_back({m.at_s, m.at_s + m.duration_s, m.lane_delta});
    }
  }
  return out;
}

enum class Phase { kOutside, kBefore, kDuring, kAfter };

Phase phaseOf(const FrameTrace& f, const LaneChangeWindow& w) {
  if (f.t_s >= w.start_s - kContextS && f.t_s < w.start_s) return Phase::kBefore;
  if (f.t_s >= w.start_s && f.t_s < w.end_s) return Phase::kDuring;
  if (f.t_s >= w.end_s && f.t_s < w.end_s + kContextS) return Phase::kAfter;
  return Phase::kOutside;
}

/// The boundary the change crosses: the ego lane's boundary on the side it changes to, in the
/// last frame before the change starts ("" if there is none).
std::string crossedBoundary(const std::vector<FrameTrace>& trace, const LaneChangeWindow& w) {
  std::string id;
  for (const FrameTrace& f : trace) {
    if (phaseOf(f, w) == Phase::kBefore) id = w.delta > 0 ? f.gt_left : f.gt_right;
  }
  return id;
}

/// (c) Ground truth: the crossed boundary is the ego lane's left boundary before a change to
/// the left and its right boundary after it (the reverse for a change to the right).
std::vector<std::string> groundTruthSwapFailures(const std::vector<FrameTrace>& trace,
                                                 const LaneChangeWindow& w,
                                                 const std::string& crossed) {
  std::vector<std::string> out;
  for (const FrameTrace& f : trace) {
    const Phase ph = phaseOf(f, w);
    if (ph != Phase::kBefore && ph != Phase::kAfter) continue;
    const bool before = ph == Phase::kBefore;
    const std::string& want_side = (before == (w.delta > 0)) ? f.gt_left : f.gt_right;
    const std::string& other_side = (before == (w.delta > 0)) ? f.gt_right : f.gt_left;
    if (want_side != crossed || other_side == crossed) {
      out.push_back("t " + std::to_string(f.t_s) + " s: ground truth left '" + f.gt_left +
                    "', right '" + f.gt_right + "', crossed '" + crossed + "'");
    }
  }
  return out;
}

/// The crossed boundary's track in frame f, -1 when it has none (or is not in view).
int trackOf(const FrameTrace& f, const std::string& boundary) {
  const auto it = f.track_of.find(boundary);
  return it == f.track_of.end() ? -1 : it->second;
}

std::string at(const FrameTrace& f) {
  return "t " + std::to_string(f.t_s) + " s: ";
}

/// (a) One track follows the crossed boundary before, during and after the change; it may go
/// at most kMaxGapFrames consecutive frames without an associated track.
std::vector<std::string> identityFailures(const std::vector<FrameTrace>& trace,
                                          const LaneChangeWindow& w, const std::string& crossed) {
  std::vector<std::string> out;
  int track = -1, gap = 0, longest_gap = 0;
  for (const FrameTrace& f : trace) {
    if (phaseOf(f, w) == Phase::kOutside) continue;
    const int id = trackOf(f, crossed);
    if (id < 0) {
      longest_gap = std::max(longest_gap, ++gap);
      continue;
    }
    gap = 0;
    if (track >= 0 && id != track) {
      out.push_back(at(f) + "boundary '" + crossed + "' is track " + std::to_string(id) +
                    ", was track " + std::to_string(track));
    }
    track = id;  // each reassignment is reported once
  }
  if (track < 0) out.push_back("boundary '" + crossed + "' was never tracked");
  if (longest_gap > kMaxGapFrames) {
    out.push_back("boundary '" + crossed + "' went " + std::to_string(longest_gap) +
                  " frames without a track (at most " + std::to_string(kMaxGapFrames) + ")");
  }
  return out;
}

/// (b) In every frame before the change where the crossed boundary has a track, egoLaneRoles()
/// names that track the ego lane's boundary on the side changed to, and after the change the
/// boundary on the other side. Also fails when fewer than min_share of the frames before or
/// after the change have a track for the boundary (the check would say nothing).
std::vector<std::string> roleFailures(const std::vector<FrameTrace>& trace,
                                      const LaneChangeWindow& w, const std::string& crossed,
                                      double min_share) {
  std::vector<std::string> out;
  int frames[2] = {0, 0}, tracked[2] = {0, 0};
  for (const FrameTrace& f : trace) {
    const Phase ph = phaseOf(f, w);
    if (ph != Phase::kBefore && ph != Phase::kAfter) continue;
    const bool before = ph == Phase::kBefore;
    ++frames[before];
    const int id = trackOf(f, crossed);
    if (id < 0) continue;
    ++tracked[before];
    const bool left = before == (w.delta > 0);
    const int named = left ? f.roles.left_id : f.roles.right_id;
    if (named != id) {
      out.push_back(at(f) + "egoLaneRoles() names track " + std::to_string(named) + " the " +
                    (left ? "left" : "right") + " boundary, not track " + std::to_string(id) +
                    (before ? " (before the change)" : " (after it)"));
    }
  }
  for (const bool before : {true, false}) {
    if (tracked[before] < min_share * frames[before]) {
      out.push_back(std::string(before ? "before" : "after") + " the change '" + crossed +
                    "' had a track in only " + std::to_string(tracked[before]) + " of " +
                    std::to_string(frames[before]) + " frames");
    }
  }
  return out;
}

std::string joined(const std::vector<std::string>& lines, size_t max_lines = 12) {
  std::string s;
  for (size_t i = 0; i < lines.size() && i < max_lines; ++i) s += "\n  " + lines[i];
  if (lines.size() > max_lines)
    s += "\n  ... " + std::to_string(lines.size() - max_lines) + " more";
  return s;
}

sim::Scenario laneChangeScenario() {
  return sim::loadScenario(std::string(ADES_SCENARIO_DIR) + "/lane_change.yaml");
}

// ---------------------------------------------------------------------------------------------
// The checks themselves, on hand-made traces: they pass on kept identities and fail on
// reassigned ones (a tracker reset), long gaps and wrong roles.

/// 4.5 s at 30 frames/s around a change to the left over [1.5, 3): boundary "B" is track 7
/// throughout, the left boundary until the middle of the change and the right one after.
std::vector<FrameTrace> handMadeTrace() {
  std::vector<FrameTrace> trace;
  for (int k = 0; k < 135; ++k) {
    FrameTrace f;
    f.t_s = k / 30.0;
    const bool crossed = f.t_s >= 2.25;
    f.lane_index = crossed ? 1 : 0;
    f.track_of = {{"B", 7}, {"R", 3}, {"L", 5}};
    f.gt_left = crossed ? "L" : "B";
    f.gt_right = crossed ? "B" : "R";
    f.roles = crossed ? pipeline::EgoLaneRoles{5, 7} : pipeline::EgoLaneRoles{7, 3};
    trace.push_back(f);
  }
  return trace;
}

const LaneChangeWindow kHandMadeChange{1.5, 3.0, +1};

TEST(LaneChangeChecks, PassWhenOneTrackFollowsTheCrossedBoundary) {
  std::vector<FrameTrace> trace = handMadeTrace();
  // Gaps of kMaxGapFrames frames are allowed, e.g. right under the camera.
  for (int k = 60; k < 60 + kMaxGapFrames; ++k) trace[k].track_of.erase("B");
  EXPECT_EQ(crossedBoundary(trace, kHandMadeChange), "B");
  EXPECT_TRUE(groundTruthSwapFailures(trace, kHandMadeChange, "B").empty());
  EXPECT_TRUE(identityFailures(trace, kHandMadeChange, "B").empty());
  EXPECT_TRUE(roleFailures(trace, kHandMadeChange, "B", 0.9).empty());
}

TEST(LaneChangeChecks, FailWhenTheIdentityIsReassigned) {
  // What a tracker reset in the middle of the change does: every track gets a new id.
  std::vector<FrameTrace> trace = handMadeTrace();
  for (int k = 68; k < 135; ++k) {
    trace[k].track_of = {{"B", 9}, {"R", 8}, {"L", 10}};
    trace[k].roles =
        trace[k].roles.left_id == 5 ? pipeline::EgoLaneRoles{10, 9} : pipeline::EgoLaneRoles{9, 8};
  }
  const std::vector<std::string> f = identityFailures(trace, kHandMadeChange, "B");
  ASSERT_EQ(f.size(), 1u);
  EXPECT_NE(f[0].find("boundary 'B' is track 9, was track 7"), std::string::npos) << f[0];
  // The roles alone are consistent frame by frame: only (a) can see a reassignment.
  EXPECT_TRUE(roleFailures(trace, kHandMadeChange, "B", 0.9).empty());
}

TEST(LaneChangeChecks, FailOnLongGapsWrongRolesAndWrongGroundTruth) {
  std::vector<FrameTrace> gap = handMadeTrace();
  for (int k = 60; k < 60 + kMaxGapFrames + 1; ++k) gap[k].track_of.erase("B");
  EXPECT_EQ(identityFailures(gap, kHandMadeChange, "B").size(), 1u);

  std::vector<FrameTrace> roles = handMadeTrace();
  roles[100].roles = {7, 3};  // after the change, still named the left boundary
  EXPECT_EQ(roleFailures(roles, kHandMadeChange, "B", 0.9).size(), 1u);

  std::vector<FrameTrace> sparse = handMadeTrace();
  for (int k = 0; k < 30; ++k) sparse[k].track_of.erase("B");  // tracked 15 of 45 frames before
  EXPECT_EQ(roleFailures(sparse, kHandMadeChange, "B", 0.5).size(), 1u);

  std::vector<FrameTrace> gt = handMadeTrace();
  gt[110].gt_right = "R";  // after the change the crossed line is not the right boundary
  EXPECT_EQ(groundTruthSwapFailures(gt, kHandMadeChange, "B").size(), 1u);
}

// ---------------------------------------------------------------------------------------------
// lane_change.yaml through the MHT and the HMM tracker

TEST(LaneChange, GroundTruthAndTrackRolesSwapAtEachChange) {
  const sim::Scenario sc = laneChangeScenario();
  const std::vector<LaneChangeWindow> changes = laneChanges(sc);
  ASSERT_EQ(changes.size(), 2u);
  EXPECT_EQ(changes[0].delta, +1);
  EXPECT_EQ(changes[1].delta, -1);
  const std::vector<FrameTrace> trace = drive(sc);
  ASSERT_EQ(static_cast<long>(trace.size()), std::lround(sc.duration_s * pipeline::kFrameRateHz));
  for (const LaneChangeWindow& w : changes) {
    // Both changes cross the dashed line between E0's two lanes.
    const std::string crossed = crossedBoundary(trace, w);
    EXPECT_EQ(crossed, "E0:1");
    for (const FrameTrace& f : trace) {
      if (phaseOf(f, w) == Phase::kBefore) {
        EXPECT_EQ(f.lane_index, w.delta > 0 ? 0 : 1) << "t " << f.t_s;
      }
      if (phaseOf(f, w) == Phase::kAfter) {
        EXPECT_EQ(f.lane_index, w.delta > 0 ? 1 : 0) << "t " << f.t_s;
      }
    }
    // (c) ground truth.
    const std::vector<std::string> gt = groundTruthSwapFailures(trace, w, crossed);
    EXPECT_TRUE(gt.empty()) << "change at " << w.start_s << " s:" << joined(gt);
    // (b) egoLaneRoles() on the tracker's output, wherever the line has a track; it has one in
    // all 45 frames before and after each change (measured), 90 % are required.
    const std::vector<std::string> roles = roleFailures(trace, w, crossed, 0.9);
    EXPECT_TRUE(roles.empty()) << "change at " << w.start_s << " s:" << joined(roles);
  }
}

// (a) The identity of the crossed line, measured on lane_change.yaml (frame = 1/29.97 s):
// - In straight driving one track follows the (long-dashed) line for the whole stretch
//   between the changes.
// - The change to the left, 3-6 s, as first written (the thesis' MHT, the HMM with fixed
//   gates, every live track): the line, right under the camera, moves about 5 px a frame in r;
//   the thesis' HMM has no velocity and lags it by 9 px or more, so after a missed frame or
//   two the next detection is outside the 30 px / 10 deg gates, founds a new track, and that
//   newborn, being nearer, wins the following detections: new ids at 4.57 and 5.14 s.
// - What keeps one identity (all ours, in TrackManagementParams): gates that widen by 8 px /
//   3 deg per consecutive miss, established tracks (3 hits) associated before newborn ones,
//   and reportedTracks() (2 hits, at most 2 misses) so a one-frame newborn is not shown. With
//   these and robustMhtParams() both changes keep one track (this test). With the thesis' MHT
//   (max_lanes 3, a spurious near-horizontal line takes the third slot) the change to the left
//   still gets new ids at 4.60 and 5.17 s.
// - With the standard dashes (3 m / 5 m) the MHT sees the line in 32 % of the frames, and for
//   43-46 consecutive frames around each crossing not at all.
// The checks fail on a reassigned identity (LaneChangeChecks; by hand: resetting the tracker
// at frame 150 fails this test at 5.04 s).
TEST(LaneChange, CrossedLineKeepsOneTrackThroughEachChange) {
  const sim::Scenario sc = laneChangeScenario();
  const std::vector<FrameTrace> trace = drive(sc);
  for (const LaneChangeWindow& w : laneChanges(sc)) {
    const std::string crossed = crossedBoundary(trace, w);
    const std::vector<std::string> failures = identityFailures(trace, w, crossed);
    EXPECT_TRUE(failures.empty()) << "change at " << w.start_s << " s:" << joined(failures);
  }
}

}  // namespace
}  // namespace ades::harness
