#include "ades/pipeline/lane_tracking.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <functional>
#include <utility>

namespace ades::pipeline {
namespace {

double gauss(double d, double sigma) {
  return std::exp(-d * d / (2.0 * sigma * sigma)) / (sigma * std::sqrt(2.0 * M_PI));
}

/// x into (-90, 90] up to rounding: the smallest turn between two theta values, deg.
double wrap180(double x) {
  return x - 180.0 * std::round(x / 180.0);
}

/// x into [0, m).
double wrapPositive(double x, double m) {
  double y = std::fmod(x, m);
  if (y < 0) y += m;
  if (y >= m) y = 0.0;
  return y;
}

/// A line written with its theta on the branch nearest theta_ref (deg, unwrapped):
/// (r, theta) == (-r, theta - 180).
struct Branch {
  double rho = 0.0;    ///< px
  double theta = 0.0;  ///< deg, unwrapped
};

Branch onBranch(const PolarLine& det, double theta_ref) {
  const double m = std::round((theta_ref - det.theta_deg) / 180.0);
  const bool odd = std::fmod(std::abs(m), 2.0) == 1.0;
  return {odd ? -det.r : det.r, det.theta_deg + 180.0 * m};
}

/// The branch a new track starts on: r >= 0.
Branch birthBranch(const PolarLine& det) {
  const PolarLine n = normalizeLine(det);
  if (n.r < 0) return {-n.r, n.theta_deg + 180.0};
  return {n.r, n.theta_deg};
}

}  // namespace

cv::Mat hmmGaussianMatrix(int states, double sigma, bool circular) {
  CV_Assert(states > 0 && sigma > 0);
  cv::Mat m(states, states, CV_64F);
  for (int i = 0; i < states; ++i) {
    auto* row = m.ptr<double>(i);
    for (int j = 0; j < states; ++j) {
      int d = std::abs(i - j);
      if (circular) d = std::min(d, states - d);
      row[j] = gauss(d, sigma);
    }
  }
  return m;
}

// ---------------------------------------------------------------------------------------------
// HmmFilter1D

HmmFilter1D::HmmFilter1D(int states, bool circular, double transition_sigma, double emission_sigma,
                         bool normalize_rows, double truncate_sigmas)
    : states_(states),
      circular_(circular),
      transition_sigma_(transition_sigma),
      emission_sigma_(emission_sigma) {
  CV_Assert(states > 1 && transition_sigma > 0 && emission_sigma > 0 && truncate_sigmas > 0);
  band_ = static_cast<int>(std::ceil(truncate_sigmas * transition_sigma));
  // Circular: every offset in [-band, band] must reach a distinct state.
  band_ = std::min(band_, circular ? (states - 1) / 2 : states - 1);
  trans_k_.resize(band_ + 1);
  for (int d = 0; d <= band_; ++d) trans_k_[d] = gauss(d, transition_sigma);
  row_scale_.assign(states, 1.0);
  if (normalize_rows) {
    for (int i = 0; i < states; ++i) {
      double s = 0.0;
      for (int d = -band_; d <= band_; ++d) {
        const int j = i + d;
        if (circular || (j >= 0 && j < states)) s += trans_k_[std::abs(d)];
      }
      row_scale_[i] = 1.0 / s;
    }
  }
  setEmissionSigma(emission_sigma);
  alpha_.assign(states, 1.0 / states);
  scratch_.assign(states, 0.0);
  lo_ = 0;
  hi_ = states - 1;
}

void HmmFilter1D::setEmissionSigma(double sigma) {
  CV_Assert(sigma > 0);
  emission_sigma_ = sigma;
  emis_k_.resize(states_);
  for (int d = 0; d < states_; ++d) {
    const double v = gauss(d, sigma);
    emis_k_[d] = v < 1e-300 ? 0.0 : v;  // no denormals in the products
  }
}

int HmmFilter1D::dist(int a, int b) const {
  int d = std::abs(a - b);
  if (circular_) d = std::min(d, states_ - d);
  return d;
}

double HmmFilter1D::emissionAt(int state, double obs) const {
  const int j0 = static_cast<int>(std::floor(obs));
  const double f = obs - j0;
  double v = (1.0 - f) * emis_k_[dist(state, j0)];
  if (f > 0) {
    int j1 = j0 + 1;
    if (circular_ && j1 == states_) j1 = 0;
    v += f * emis_k_[dist(state, j1)];
  }
  return v;
}

void HmmFilter1D::init(double obs) {
  std::fill(alpha_.begin(), alpha_.end(), 1.0 / states_);
  lo_ = 0;
  hi_ = states_ - 1;
  correct(obs);
}

void HmmFilter1D::predict() {
  if (circular_) {
    std::fill(scratch_.begin(), scratch_.end(), 0.0);
    for (int i = 0; i < states_; ++i) {
      const double a = alpha_[i] * row_scale_[i];
      if (a == 0.0) continue;
      for (int d = -band_; d <= band_; ++d) {
        int j = i + d;
        if (j < 0) j += states_;
        if (j >= states_) j -= states_;
        scratch_[j] += a * trans_k_[std::abs(d)];
      }
    }
    alpha_.swap(scratch_);
    return;
  }
  // Invariants: alpha_ is zero outside [lo_, hi_], scratch_ is all zero.
  const int nlo = std::max(0, lo_ - band_), nhi = std::min(states_ - 1, hi_ + band_);
  for (int i = lo_; i <= hi_; ++i) {
    const double a = alpha_[i] * row_scale_[i];
    if (a == 0.0) continue;
    const int jlo = std::max(0, i - band_), jhi = std::min(states_ - 1, i + band_);
    for (int j = jlo; j <= jhi; ++j) scratch_[j] += a * trans_k_[std::abs(j - i)];
  }
  std::fill(alpha_.begin() + lo_, alpha_.begin() + hi_ + 1, 0.0);
  alpha_.swap(scratch_);
  lo_ = nlo;
  hi_ = nhi;
}

void HmmFilter1D::correct(double obs) {
  obs = circular_ ? wrapPositive(obs, states_) : std::clamp(obs, 0.0, double(states_ - 1));
  double sum = 0.0, mx = 0.0;
  for (int i = lo_; i <= hi_; ++i) {
    alpha_[i] *= emissionAt(i, obs);
    sum += alpha_[i];
    mx = std::max(mx, alpha_[i]);
  }
  if (!(sum > 0.0) || !std::isfinite(sum)) {
    // The observation is far outside the posterior's support: restart at it.
    std::fill(alpha_.begin(), alpha_.end(), 0.0);
    lo_ = 0;
    hi_ = states_ - 1;
    sum = mx = 0.0;
    for (int i = 0; i < states_; ++i) {
      alpha_[i] = emissionAt(i, obs);
      sum += alpha_[i];
      mx = std::max(mx, alpha_[i]);
    }
  }
  const double inv = 1.0 / sum, floor_v = mx * 1e-20;
  int nlo = hi_, nhi = lo_;
  for (int i = lo_; i <= hi_; ++i) {
    if (alpha_[i] < floor_v) {
      alpha_[i] = 0.0;
    } else {
      alpha_[i] *= inv;
      nlo = std::min(nlo, i);
      nhi = std::max(nhi, i);
    }
  }
  if (!circular_) {
    lo_ = nlo;
    hi_ = nhi;
  }
}

void HmmFilter1D::localWindow(int& lo, int& hi, int& mode) const {
  mode = lo_;
  for (int i = lo_; i <= hi_; ++i)
    if (alpha_[i] > alpha_[mode]) mode = i;
  const int w = std::max(3, static_cast<int>(std::ceil(3.0 * emission_sigma_)));
  if (circular_) {
    const int half = (states_ - 1) / 2;
    lo = mode - std::min(w, half);
    hi = mode + std::min(w, half);
  } else {
    lo = std::max(0, mode - w);
    hi = std::min(states_ - 1, mode + w);
  }
}

double HmmFilter1D::estimate() const {
  int lo, hi, mode;
  localWindow(lo, hi, mode);
  double s = 0.0, sk = 0.0;
  for (int k = lo; k <= hi; ++k) {
    const int idx = circular_ ? (k % states_ + states_) % states_ : k;
    s += alpha_[idx];
    sk += alpha_[idx] * k;
  }
  const double m = s > 0 ? sk / s : mode;
  return circular_ ? wrapPositive(m, states_) : m;
}

double HmmFilter1D::variance() const {
  int lo, hi, mode;
  localWindow(lo, hi, mode);
  double s = 0.0, sk = 0.0, skk = 0.0;
  for (int k = lo; k <= hi; ++k) {
    const int idx = circular_ ? (k % states_ + states_) % states_ : k;
    s += alpha_[idx];
    sk += alpha_[idx] * k;
    skk += alpha_[idx] * double(k) * k;
  }
  if (!(s > 0)) return 0.0;
  const double m = sk / s;
  return std::max(0.0, skk / s - m * m);
}

// ---------------------------------------------------------------------------------------------
// Track filters

namespace {

class TrackFilter {
 public:
  virtual ~TrackFilter() = default;
  virtual void predict() = 0;
  virtual void correct(const PolarLine& det) = 0;
  virtual PolarLine line() const = 0;
};

/// Section 6 option: innovation statistics of one axis.
class EmissionAdapter {
 public:
  explicit EmissionAdapter(const HmmTrackerParams& p) : p_(&p) {}
  /// e: innovation (obs - predicted estimate), pred_var: predicted variance, both in states.
  void add(HmmFilter1D& f, double e, double pred_var) {
    samples_.push_back({e * e, pred_var});
    if (static_cast<int>(samples_.size()) > p_->adaptive_window) samples_.pop_front();
    if (static_cast<int>(samples_.size()) < p_->adaptive_min_samples) return;
    double e2 = 0.0, pv = 0.0;
    for (const auto& s : samples_) {
      e2 += s.first;
      pv += s.second;
    }
    e2 /= samples_.size();
    pv /= samples_.size();
    const double target = std::clamp(std::sqrt(std::max(0.0, e2 - pv)), p_->adaptive_min_sigma,
                                     p_->adaptive_max_sigma);
    const double cur = f.emissionSigma();
    const double next = (1.0 - p_->adaptive_blend) * cur + p_->adaptive_blend * target;
    if (std::abs(next - cur) > 0.005 * cur) f.setEmissionSigma(next);
  }

 private:
  const HmmTrackerParams* p_;
  std::deque<std::pair<double, double>> samples_;
};

class HmmTrackFilter final : public TrackFilter {
 public:
  HmmTrackFilter(const HmmTrackerParams& p, const PolarLine& det)
      : p_(&p),
        theta_(kHmmThetaStates, true, p.transition_sigma, p.emission_sigma,
               p.normalize_transition_rows),
        r_(kHmmRStates, false, p.transition_sigma, p.emission_sigma, p.normalize_transition_rows),
        adapt_theta_(p),
        adapt_r_(p) {
    const Branch b = birthBranch(det);
    theta_u_ = b.theta;
    theta_.init(b.theta);
    r_.init(b.rho);
    refreshTheta();
    intensity_ = det.intensity;
  }

  void predict() override {
    theta_.predict();
    r_.predict();
    refreshTheta();
  }

  void correct(const PolarLine& det) override {
    Branch b = onBranch(normalizeLine(det), theta_u_);
    if (b.rho < 0) {
      // The line went through the reference point (a marking passing under the camera in a
      // lane change): on this branch its r is now negative, which the r-HMM (states 0..282)
      // would clamp to 0 until the track lost the line. Continue on the other branch,
      // (r, theta) == (-r, theta + 180), where r is positive again. The theta-HMM is modulo
      // 180 and does not change; the r posterior, concentrated near r = 0 where this happens,
      // is kept as it is (its mirror image about 0 holds the same states).
      theta_u_ += 180.0;
      b = {-b.rho, b.theta + 180.0};
    }
    if (p_->adaptive_emission) {
      const double rho = std::clamp(b.rho, 0.0, double(kHmmRStates - 1));
      adapt_theta_.add(theta_, wrap180(b.theta - theta_u_), theta_.variance());
      adapt_r_.add(r_, rho - r_.estimate(), r_.variance());
    }
    theta_.correct(b.theta);
    r_.correct(b.rho);
    refreshTheta();
    intensity_ = det.intensity;
  }

  PolarLine line() const override { return normalizeLine({r_.estimate(), theta_u_, intensity_}); }

 private:
  void refreshTheta() { theta_u_ += wrap180(theta_.estimate() - theta_u_); }

  const HmmTrackerParams* p_;
  HmmFilter1D theta_, r_;
  EmissionAdapter adapt_theta_, adapt_r_;
  double theta_u_ = 0.0;  ///< deg, unwrapped estimate; r_ is on this branch
  double intensity_ = 0.0;
};

/// One axis of the Kalman tracker: state (x, v) or x alone.
struct KalmanAxis {
  double x = 0, v = 0, p00 = 0, p01 = 0, p11 = 0;
  bool cv = true;
  double q = 0;  ///< accel sigma (cv) or walk sigma

  void init(double z, double r_sigma, double v_sigma) {
    x = z;
    v = 0;
    p00 = r_sigma * r_sigma;
    p01 = 0;
    p11 = cv ? v_sigma * v_sigma : 0.0;
  }
  void predict() {
    const double q2 = q * q;
    if (cv) {
      x += v;
      p00 += 2 * p01 + p11 + 0.25 * q2;
      p01 += p11 + 0.5 * q2;
      p11 += q2;
    } else {
      p00 += q2;
    }
  }
  void correct(double z, double r_sigma) {
    const double s = p00 + r_sigma * r_sigma;
    const double k0 = p00 / s, k1 = p01 / s, y = z - x;
    x += k0 * y;
    v += k1 * y;
    const double n00 = (1 - k0) * p00, n01 = (1 - k0) * p01, n11 = p11 - k1 * p01;
    p00 = n00;
    p01 = n01;
    p11 = n11;
  }
};

class KalmanTrackFilter final : public TrackFilter {
 public:
  KalmanTrackFilter(const KalmanTrackerParams& p, const PolarLine& det) : p_(&p) {
    r_.cv = theta_.cv = p.constant_velocity;
    r_.q = p.constant_velocity ? p.accel_sigma_r_px : p.walk_sigma_r_px;
    theta_.q = p.constant_velocity ? p.accel_sigma_theta_deg : p.walk_sigma_theta_deg;
    const Branch b = birthBranch(det);
    r_.init(b.rho, p.meas_sigma_r_px, p.init_velocity_sigma);
    theta_.init(b.theta, p.meas_sigma_theta_deg, p.init_velocity_sigma);
    intensity_ = det.intensity;
  }
  void predict() override {
    r_.predict();
    theta_.predict();
  }
  void correct(const PolarLine& det) override {
    const Branch b = onBranch(normalizeLine(det), theta_.x);
    r_.correct(b.rho, p_->meas_sigma_r_px);
    theta_.correct(b.theta, p_->meas_sigma_theta_deg);
    intensity_ = det.intensity;
  }
  PolarLine line() const override { return normalizeLine({r_.x, theta_.x, intensity_}); }

 private:
  const KalmanTrackerParams* p_;
  KalmanAxis r_, theta_;
  double intensity_ = 0.0;
};

class PassThroughFilter final : public TrackFilter {
 public:
  explicit PassThroughFilter(const PolarLine& det) : line_(normalizeLine(det)) {}
  void predict() override {}
  void correct(const PolarLine& det) override { line_ = normalizeLine(det); }
  PolarLine line() const override { return line_; }

 private:
  PolarLine line_;
};

// ---------------------------------------------------------------------------------------------
// Association and track management

using FilterFactory = std::function<std::unique_ptr<TrackFilter>(const PolarLine&)>;

class ManagedTracker final : public LaneTracker {
 public:
  ManagedTracker(std::string name, TrackManagementParams p, FilterFactory make)
      : name_(std::move(name)), p_(p), make_(std::move(make)) {
    CV_Assert(p_.max_misses >= 1 && p_.gate_r_px > 0 && p_.gate_theta_deg > 0);
    CV_Assert(p_.gate_growth_r_px >= 0 && p_.gate_growth_theta_deg >= 0);
  }

  std::vector<TrackedLane> update(const std::vector<PolarLine>& detections) override {
    for (auto& t : tracks_) {
      t.filter->predict();
      t.lane.line = t.filter->line();
      t.lane.updated_this_frame = false;
      t.lane.detection = -1;
    }
    // Greedy association on the normalised gated distance, best pairs first.
    pairs_.clear();
    for (int ti = 0; ti < static_cast<int>(tracks_.size()); ++ti) {
      for (int di = 0; di < static_cast<int>(detections.size()); ++di) {
        const PolarDelta d = polarDelta(tracks_[ti].lane.line, detections[di]);
        const int m = tracks_[ti].lane.misses;
        const double gt = p_.gate_theta_deg + m * p_.gate_growth_theta_deg;
        const double gr = p_.gate_r_px + m * p_.gate_growth_r_px;
        if (d.dtheta_deg > gt || d.dr_px > gr) continue;
        const int tier = p_.mature_hits > 0 && tracks_[ti].lane.hits < p_.mature_hits ? 1 : 0;
        // Within the gates each term is at most 1: the tier offset of 2 ranks every mature pair
        // first.
        pairs_.push_back({2.0 * tier + d.dtheta_deg / gt + d.dr_px / gr, ti, di});
      }
    }
    std::sort(pairs_.begin(), pairs_.end(), [](const auto& a, const auto& b) {
      return a.cost != b.cost ? a.cost < b.cost
                              : (a.track != b.track ? a.track < b.track : a.det < b.det);
    });
    det_used_.assign(detections.size(), 0);
    for (const auto& pr : pairs_) {
      auto& t = tracks_[pr.track];
      if (t.lane.updated_this_frame || det_used_[pr.det]) continue;
      det_used_[pr.det] = 1;
      t.filter->correct(detections[pr.det]);
      t.lane.line = t.filter->line();
      t.lane.updated_this_frame = true;
      t.lane.detection = pr.det;
      ++t.lane.hits;
    }
    for (auto& t : tracks_) {
      ++t.lane.age;
      t.lane.misses = t.lane.updated_this_frame ? 0 : t.lane.misses + 1;
    }
    tracks_.erase(std::remove_if(tracks_.begin(), tracks_.end(),
                                 [&](const Track& t) { return t.lane.misses >= p_.max_misses; }),
                  tracks_.end());
    for (size_t di = 0; di < detections.size(); ++di) {
      if (det_used_[di]) continue;
      Track t;
      t.filter = make_(detections[di]);
      t.lane.id = next_id_++;
      t.lane.line = t.filter->line();
      t.lane.age = 1;
      t.lane.misses = 0;
      t.lane.updated_this_frame = true;
      t.lane.detection = static_cast<int>(di);
      t.lane.hits = 1;
      tracks_.push_back(std::move(t));
    }
    std::vector<TrackedLane> out;
    out.reserve(tracks_.size());
    for (const auto& t : tracks_) out.push_back(t.lane);
    return out;
  }

  void reset() override {
    tracks_.clear();
    next_id_ = 0;
  }
  std::string name() const override { return name_; }

 private:
  struct Track {
    std::unique_ptr<TrackFilter> filter;
    TrackedLane lane;
  };
  struct Pair {
    double cost;
    int track, det;
  };
  std::string name_;
  TrackManagementParams p_;
  FilterFactory make_;
  std::vector<Track> tracks_;  ///< in id order
  int next_id_ = 0;
  std::vector<Pair> pairs_;
  std::vector<char> det_used_;
};

}  // namespace

std::unique_ptr<LaneTracker> makeHmmTracker(const HmmTrackerParams& p) {
  auto params = std::make_shared<HmmTrackerParams>(p);
  return std::make_unique<ManagedTracker>("hmm", p.tracks, [params](const PolarLine& d) {
    return std::make_unique<HmmTrackFilter>(*params, d);
  });
}

std::unique_ptr<LaneTracker> makeKalmanTracker(const KalmanTrackerParams& p) {
  auto params = std::make_shared<KalmanTrackerParams>(p);
  return std::make_unique<ManagedTracker>("kalman", p.tracks, [params](const PolarLine& d) {
    return std::make_unique<KalmanTrackFilter>(*params, d);
  });
}

std::unique_ptr<LaneTracker> makeNoTracker(const TrackManagementParams& p) {
  return std::make_unique<ManagedTracker>(
      "none", p, [](const PolarLine& d) { return std::make_unique<PassThroughFilter>(d); });
}

std::vector<TrackedLane> reportedTracks(const std::vector<TrackedLane>& tracks,
                                        const TrackReportParams& p) {
  CV_Assert(p.min_hits >= 1 && p.max_misses >= 0);
  std::vector<TrackedLane> out;
  for (const TrackedLane& t : tracks)
    if (t.hits >= p.min_hits && t.misses <= p.max_misses) out.push_back(t);
  return out;
}

std::vector<std::vector<cv::Point2d>> trackedLanePolylines(const std::vector<TrackedLane>& tracks,
                                                           const LaneResult& detections,
                                                           cv::Size frame, int roi_rows,
                                                           bool apply_smoothing) {
  CV_Assert(frame.width > 0 && frame.height > 0 && roi_rows > 0 && roi_rows <= frame.height);
  const PolarFrame ref = thesisReference(frame.width, frame.height);
  std::vector<std::vector<cv::Point2d>> out;
  out.reserve(tracks.size());
  for (const TrackedLane& t : tracks) {
    const int d = t.updated_this_frame ? t.detection : -1;
    const bool has_poly = d >= 0 && d < static_cast<int>(detections.lanes.size()) &&
                          d < static_cast<int>(detections.polylines.size()) &&
                          detections.polylines[d].size() >= 2;
    if (!has_poly) {
      out.push_back(linePolyline(t.line, frame.width, frame.height, roi_rows));
      continue;
    }
    std::vector<cv::Point2d> poly = detections.polylines[d];
    if (apply_smoothing) {
      for (cv::Point2d& q : poly) {
        const double shift =
            columnAtRow(t.line, ref, q.y) - columnAtRow(detections.lanes[d], ref, q.y);
        if (std::isfinite(shift)) q.x += shift;
      }
    }
    out.push_back(std::move(poly));
  }
  return out;
}

LaneJitter laneJitter(const std::vector<PolarLine>& sequence) {
  LaneJitter j;
  for (size_t i = 1; i < sequence.size(); ++i) {
    const PolarDelta d = polarDelta(sequence[i - 1], sequence[i]);
    j.mean_abs_dr_px += d.dr_px;
    j.mean_abs_dtheta_deg += d.dtheta_deg;
    ++j.pairs;
  }
  if (j.pairs > 0) {
    j.mean_abs_dr_px /= j.pairs;
    j.mean_abs_dtheta_deg /= j.pairs;
  }
  return j;
}

}  // namespace ades::pipeline
