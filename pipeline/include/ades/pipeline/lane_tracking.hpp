#pragma once
/// Lane tracking of thesis Section 3.1.3 ("Tracking: HMM"): per lane, two discrete HMMs, one
/// for theta (states 0..179 deg, circular: 0 and 179 are neighbours) and one for r (states
/// 0..282 px, Section 3.2.1), with Gaussian transition (sigma 1, Table 3.3) and emission
/// (sigma 2, Table 3.4) matrices. Around them: association of detections to tracks, births,
/// deaths, and two baselines (a Kalman filter, and no smoothing at all).
///
/// Inference (ours; the thesis does not say which algorithm it runs): forward filtering, i.e.
/// the filtered posterior p(state_t | obs_1..t) updated once per frame as
///   predict  alpha'(j) = sum_i alpha(i) A(i, j)       (A banded: |i - j| <= ceil(6 sigma_A))
///   correct  alpha(j) ∝ alpha'(j) B(j, obs)
/// Why filtering and not Viterbi / smoothing: a tracker must answer at every frame with no
/// look-ahead, and the filtered posterior is the exact causal answer; Viterbi over a growing
/// window would cost more and revise the past, which a driver-assistance output cannot use.
/// The cost is O(states x band) per frame (283 x 13 and 180 x 13 multiply-adds for the default
/// sigma), and only over the states whose posterior is above a relative 1e-20 of the maximum.
///
/// Estimate (ours): the posterior mode picks the hypothesis (robust when the posterior is
/// bimodal after a confusing detection), then the posterior mean over a window of
/// +-max(3, ceil(3 sigma_B)) states around the mode removes the 1-state quantisation (a bare
/// mode would move in whole degrees / pixels and add jitter of its own).
///
/// Observations are continuous; the emission of a non-integer observation o is interpolated
/// linearly between the columns floor(o) and floor(o) + 1 of B (ours).
///
/// Sign of r and the theta wrap: detections come normalised (theta in [0, 180), r signed).
/// A track keeps an unwrapped theta (continuous through 179 -> 0) and, for the r-HMM, the r of
/// the line written on that branch ((r, theta) == (-r, theta - 180)), so a near-vertical lane
/// whose theta alternates 179.6 / 0.4 keeps a continuous r instead of flipping between -r and r.
/// At birth the branch is chosen so that r >= 0. The r-HMM covers the thesis' range [0, 282]:
/// an observation above it is clamped to the end state. A marking passing through the
/// reference point (under the camera during a lane change) makes r negative on the track's
/// branch: the track then moves to the other branch, where r is positive again (ours; before
/// that the HMM held such a track at r = 0 until it lost the line; the Kalman tracker has no
/// such limit).
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "ades/pipeline/frame.hpp"
#include "ades/pipeline/lane_detection.hpp"
#include "ades/pipeline/polar_line.hpp"

namespace ades::pipeline {

/// States-by-states matrix (CV_64F) with entries N(d; 0, sigma) = exp(-d^2 / (2 sigma^2)) /
/// (sigma sqrt(2 pi)), d = |i - j| in states, or min(|i - j|, states - |i - j|) when circular.
/// Exactly the thesis' tables: the Gaussian density sampled at integer distances, rows not
/// renormalised and not truncated (Table 3.3: sigma 1, 0.3989 0.2420 0.0540 0.0044 ...;
/// Table 3.4: sigma 2, 0.1995 0.1760 0.1210 0.0648 0.0270 0.0088 ...).
cv::Mat hmmGaussianMatrix(int states, double sigma, bool circular);

/// Number of states of the thesis' models (Sections 3.1.3, 3.2.1).
inline constexpr int kHmmThetaStates = 180;  ///< deg steps 0..179, circular
inline constexpr int kHmmRStates = 283;      ///< px steps 0..282

/// One discrete HMM over an axis (theta or r), forward-filtered. The transition and emission
/// matrices are held as the Gaussian kernel over distance (they are Toeplitz, or circulant when
/// circular), which is what hmmGaussianMatrix() expands.
class HmmFilter1D {
 public:
  /// states: number of states (state k stands for the value k); sigmas in states.
  /// normalize_rows: divide each transition row by its sum (only the rows within ~6 sigma of
  /// a non-circular end differ from the thesis' table, whose edge rows lose mass off the end).
  HmmFilter1D(int states, bool circular, double transition_sigma, double emission_sigma,
              bool normalize_rows = true, double truncate_sigmas = 6.0);

  /// Start probabilities: uniform, then corrected by obs.
  void init(double obs);
  /// alpha <- A^T alpha (banded).
  void predict();
  /// alpha <- B(:, obs) .* alpha, normalised. obs is clamped (or wrapped when circular).
  /// If the product vanishes (obs far outside the posterior's support) the filter restarts at
  /// obs.
  void correct(double obs);

  /// Local posterior mean around the mode (see the file comment), in states; in [0, states)
  /// when circular.
  double estimate() const;
  /// Posterior variance over the same window, states^2.
  double variance() const;

  /// Replaces the emission sigma (states) and its kernel.
  void setEmissionSigma(double sigma);
  double emissionSigma() const { return emission_sigma_; }
  double transitionSigma() const { return transition_sigma_; }
  int states() const { return states_; }
  const std::vector<double>& posterior() const { return alpha_; }

 private:
  double emissionAt(int state, double obs) const;
  int dist(int a, int b) const;
  void localWindow(int& lo, int& hi, int& mode) const;

  int states_;
  bool circular_;
  double transition_sigma_, emission_sigma_;
  int band_;                       ///< transition half-width, states
  std::vector<double> trans_k_;    ///< transition kernel over distance 0..band_
  std::vector<double> row_scale_;  ///< 1 / row sum (1 when not normalising)
  std::vector<double> emis_k_;     ///< emission kernel over distance 0..states-1
  std::vector<double> alpha_, scratch_;
  int lo_ = 0, hi_ = -1;  ///< support of alpha_ (non-circular), inclusive
};

/// A lane as the tracker reports it.
struct TrackedLane {
  int id = 0;                       ///< stable over the track's life, never reused by one tracker
  PolarLine line;                   ///< smoothed (or predicted) line, thesis reference, normalised;
                                    ///< intensity is that of the last associated detection
  int age = 0;                      ///< frames since birth, the birth frame is 1
  int misses = 0;                   ///< consecutive frames without an associated detection
  int hits = 0;                     ///< frames with an associated detection, the birth included
  bool updated_this_frame = false;  ///< a detection was associated this frame
  /// Index into this frame's detections of the one associated (or that founded the track);
  /// -1 when the track coasts on its prediction.
  int detection = -1;
};

/// Association and track management shared by all trackers (values ours: the thesis runs its
/// HMM on "each lane" and says nothing about association).
struct TrackManagementParams {
  /// deg, polarDelta gate detection vs predicted track: wide enough for the frame-to-frame
  /// change of raw detections (the no-tracker's prediction), and still under the tens of
  /// degrees that usually separate neighbouring lane markings in this camera view.
  double gate_theta_deg = 10.0;
  double gate_r_px = 30.0;  ///< px, polarDelta gate
  /// A track dies when it has missed this many consecutive frames (it survives k - 1).
  int max_misses = 5;
  /// Per consecutive miss, the gates widen by these (px, deg): the thesis' HMM predicts a lane
  /// where it last saw it (no velocity), so after a few missed frames a marking that moves, as
  /// the crossed line does during a lane change (about 5 px a frame), is further away than one
  /// frame's gate.
  double gate_growth_r_px = 8.0;
  double gate_growth_theta_deg = 3.0;
  /// Tracks with at least this many hits are associated first (then the rest, each tier best
  /// pairs first): a detection the established track just missed founds a newborn track, which
  /// would otherwise win the next frame's detection by being nearer. 0: one tier.
  int mature_hits = 3;
};

/// Section 3.1.3 / 3.2.1 / Tables 3.3-3.4, plus the Section 6 future-work option.
struct HmmTrackerParams {
  TrackManagementParams tracks;
  double transition_sigma = 1.0;          ///< states (deg or px), Section 3.2.1, Table 3.3
  double emission_sigma = 2.0;            ///< states (deg or px), Section 3.2.1, Table 3.4
  bool normalize_transition_rows = true;  ///< ours, see HmmFilter1D
  /// Section 6 future work, "the emission matrix can be updated on-the-fly by already made
  /// decisions" (off by default). Ours: per track and axis, the innovation e = observation -
  /// predicted estimate is kept over the last adaptive_window frames with an update; since
  /// E[e^2] = predicted variance + observation variance, sigma_obs^2 is estimated as
  /// max(0, mean(e^2) - mean(predicted variance)); the emission sigma is blended toward it by
  /// adaptive_blend per frame, clamped to [adaptive_min_sigma, adaptive_max_sigma], and the
  /// emission kernel rebuilt.
  bool adaptive_emission = false;
  int adaptive_window = 30;          ///< frames
  int adaptive_min_samples = 8;      ///< frames before the first adaptation
  double adaptive_blend = 0.1;       ///< per frame, in (0, 1]
  double adaptive_min_sigma = 0.75;  ///< states
  double adaptive_max_sigma = 8.0;   ///< states
};

/// The usual alternative: per axis (r, unwrapped theta) an independent linear Kalman filter,
/// constant velocity (white-acceleration) or constant position (random walk). Values ours,
/// chosen to match the HMM's noise model: measurement sigma = the thesis' emission sigma.
struct KalmanTrackerParams {
  TrackManagementParams tracks;
  bool constant_velocity = true;
  double meas_sigma_r_px = 2.0;        ///< px
  double meas_sigma_theta_deg = 2.0;   ///< deg
  double accel_sigma_r_px = 0.3;       ///< px/frame^2 (constant velocity)
  double accel_sigma_theta_deg = 0.3;  ///< deg/frame^2 (constant velocity)
  double walk_sigma_r_px = 1.0;        ///< px/frame (constant position; thesis' sigma_A)
  double walk_sigma_theta_deg = 1.0;   ///< deg/frame (constant position)
  double init_velocity_sigma = 2.0;    ///< px or deg per frame, initial velocity uncertainty
};

/// Multi-lane tracker: one call per frame with that frame's detections (thesis reference).
/// Returns every live track, associated or predicted, in id order.
class LaneTracker {
 public:
  virtual ~LaneTracker() = default;
  virtual std::vector<TrackedLane> update(const std::vector<PolarLine>& detections) = 0;
  virtual void reset() = 0;              ///< drops all tracks; ids restart at 0
  virtual std::string name() const = 0;  ///< "hmm", "kalman" or "none", used as metrics keys
};

std::unique_ptr<LaneTracker> makeHmmTracker(const HmmTrackerParams& p = {});
std::unique_ptr<LaneTracker> makeKalmanTracker(const KalmanTrackerParams& p = {});
/// Detections passed through unchanged with ids by association; a missed track holds its last
/// detection until it dies.
std::unique_ptr<LaneTracker> makeNoTracker(const TrackManagementParams& p = {});

/// Which live tracks a consumer should show (ours; the thesis reports every lane it tracks):
/// those with at least min_hits associated detections and at most max_misses consecutive
/// misses. A single spurious detection founds a track that lives max_misses frames; requiring a
/// second hit keeps it out, while a confirmed lane still coasts through a short gap.
struct TrackReportParams {
  int min_hits = 2;    ///< detections, the birth included
  int max_misses = 2;  ///< frames
};
std::vector<TrackedLane> reportedTracks(const std::vector<TrackedLane>& tracks,
                                        const TrackReportParams& p = {});

/// Curve-aware output of a tracker (ours, image px, near to far, one per track in `tracks`
/// order). A track updated this frame shows its detection's polyline (`detections.polylines`,
/// the LaneResult whose `lanes` were passed to update()); with apply_smoothing, shifted along
/// each row by the tracker's correction, x_tracked_line(v) - x_detected_line(v). Off by
/// default: on a bend the thesis' HMM (no velocity) lags the lane's (r, theta), and the shift
/// bends the curve away from the marking; on a straight road it changes nothing (figures in
/// docs/results.md, "Tuning measurements behind defaults"). A coasting track, or a detection
/// without a polyline, gives its line clipped to the ROI (linePolyline()). Empty polylines (a
/// line outside the ROI) are kept, so indices match `tracks`.
std::vector<std::vector<cv::Point2d>> trackedLanePolylines(const std::vector<TrackedLane>& tracks,
                                                           const LaneResult& detections,
                                                           cv::Size frame,
                                                           int roi_rows = kLaneRoiRows,
                                                           bool apply_smoothing = false);

/// Frame-to-frame jitter of one lane's sequence: mean over consecutive pairs of the
/// polarDelta() components.
struct LaneJitter {
  double mean_abs_dr_px = 0.0;       ///< px per frame
  double mean_abs_dtheta_deg = 0.0;  ///< deg per frame
  int pairs = 0;
};
LaneJitter laneJitter(const std::vector<PolarLine>& sequence);

}  // namespace ades::pipeline
