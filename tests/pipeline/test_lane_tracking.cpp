#include "ades/pipeline/lane_tracking.hpp"

#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <set>

#include <gtest/gtest.h>

namespace ades::pipeline {
namespace {

/// The printed value to its printed precision (4 decimals).
void expectPrinted(const cv::Mat& m, int i, int j, double printed) {
  EXPECT_NEAR(m.at<double>(i, j), printed, 0.5e-4 + 1e-12) << "entry (" << i << ", " << j << ")";
}

struct PrintedTable {
  std::vector<int> rows, cols;
  std::vector<std::vector<double>> values;  ///< rows x cols
};

void expectTable(const cv::Mat& m, const PrintedTable& t) {
  for (size_t a = 0; a < t.rows.size(); ++a)
    for (size_t b = 0; b < t.cols.size(); ++b)
      expectPrinted(m, t.rows[a], t.cols[b], t.values[a][b]);
}

TEST(HmmMatrices, Table33TransmissionR) {
  const cv::Mat a = hmmGaussianMatrix(kHmmRStates, 1.0, false);
  ASSERT_EQ(a.rows, 283);
  ASSERT_EQ(a.cols, 283);
  expectTable(a, {{0, 1, 2, 280, 281, 282},
                  {0, 1, 2, 3, 279, 280, 281, 282},
                  {{0.3989, 0.2420, 0.0540, 0.0044, 0.0000, 0.0000, 0.0000, 0.0000},
                   {0.2420, 0.3989, 0.2420, 0.0540, 0.0000, 0.0000, 0.0000, 0.0000},
                   {0.0540, 0.2420, 0.3989, 0.2420, 0.0000, 0.0000, 0.0000, 0.0000},
                   {0.0000, 0.0000, 0.0000, 0.0000, 0.2420, 0.3989, 0.2420, 0.0540},
                   {0.0000, 0.0000, 0.0000, 0.0000, 0.0540, 0.2420, 0.3989, 0.2420},
                   {0.0000, 0.0000, 0.0000, 0.0000, 0.0044, 0.0540, 0.2420, 0.3989}}});
}

TEST(HmmMatrices, Table33TransmissionTheta) {
  const cv::Mat a = hmmGaussianMatrix(kHmmThetaStates, 1.0, true);
  ASSERT_EQ(a.rows, 180);
  expectTable(a, {{0, 1, 2, 177, 178, 179},
                  {0, 1, 2, 3, 176, 177, 178, 179},
                  {{0.3989, 0.2420, 0.0540, 0.0044, 0.0001, 0.0044, 0.0540, 0.2420},
                   {0.2420, 0.3989, 0.2420, 0.0540, 0.0000, 0.0001, 0.0044, 0.0540},
                   {0.0540, 0.2420, 0.3989, 0.2420, 0.0000, 0.0000, 0.0001, 0.0044},
                   {0.0044, 0.0001, 0.0000, 0.0000, 0.2420, 0.3989, 0.2420, 0.0540},
                   {0.0540, 0.0044, 0.0001, 0.0000, 0.0540, 0.2420, 0.3989, 0.2420},
                   {0.2420, 0.0540, 0.0044, 0.0001, 0.0044, 0.0540, 0.2420, 0.3989}}});
}

TEST(HmmMatrices, Table34EmissionR) {
  const cv::Mat b = hmmGaussianMatrix(kHmmRStates, 2.0, false);
  expectTable(b, {{0, 1, 2, 3, 4, 281, 282},
                  {0, 1, 2, 3, 4, 5, 281, 282},
                  {{0.1995, 0.1760, 0.1210, 0.0648, 0.0270, 0.0088, 0.0000, 0.0000},
                   {0.1760, 0.1995, 0.1760, 0.1210, 0.0648, 0.0270, 0.0000, 0.0000},
                   {0.1210, 0.1760, 0.1995, 0.1760, 0.1210, 0.0648, 0.0000, 0.0000},
                   {0.0648, 0.1210, 0.1760, 0.1995, 0.1760, 0.1210, 0.0000, 0.0000},
                   {0.0270, 0.0648, 0.1210, 0.1760, 0.1995, 0.1760, 0.0000, 0.0000},
                   {0.0000, 0.0000, 0.0000, 0.0000, 0.0000, 0.0000, 0.1995, 0.1760},
                   {0.0000, 0.0000, 0.0000, 0.0000, 0.0000, 0.0000, 0.1760, 0.1995}}});
}

TEST(HmmMatrices, Table34EmissionTheta) {
  const cv::Mat b = hmmGaussianMatrix(kHmmThetaStates, 2.0, true);
  expectTable(b, {{0, 1, 2, 3, 4, 178, 179},
                  {0, 1, 2, 3, 4, 5, 178, 179},
                  {{0.1995, 0.1760, 0.1210, 0.0648, 0.0270, 0.0088, 0.1210, 0.1760},
                   {0.1760, 0.1995, 0.1760, 0.1210, 0.0648, 0.0270, 0.0648, 0.1210},
                   {0.1210, 0.1760, 0.1995, 0.1760, 0.1210, 0.0648, 0.0270, 0.0648},
                   {0.0648, 0.1210, 0.1760, 0.1995, 0.1760, 0.1210, 0.0088, 0.0270},
                   {0.0270, 0.0648, 0.1210, 0.1760, 0.1995, 0.1760, 0.0022, 0.0088},
                   {0.1210, 0.0648, 0.0270, 0.0088, 0.0022, 0.0004, 0.1995, 0.1760},
                   {0.1760, 0.1210, 0.0648, 0.0270, 0.0088, 0.0022, 0.1760, 0.1995}}});
}

/// The banded forward step equals the dense product with the thesis' matrices.
void expectBandedMatchesDense(int states, bool circular, double obs0, double obs1) {
  HmmFilter1D f(states, circular, 1.0, 2.0, /*normalize_rows=*/false);
  const cv::Mat a = hmmGaussianMatrix(states, 1.0, circular);
  const cv::Mat b = hmmGaussianMatrix(states, 2.0, circular);
  f.init(obs0);
  cv::Mat alpha(1, states, CV_64F);
  for (int i = 0; i < states; ++i) alpha.at<double>(i) = b.at<double>(i, int(obs0));
  alpha /= cv::sum(alpha)[0];
  for (int i = 0; i < states; ++i) ASSERT_NEAR(f.posterior()[i], alpha.at<double>(i), 1e-12);
  f.predict();
  alpha = alpha * a;
  for (int i = 0; i < states; ++i) ASSERT_NEAR(f.posterior()[i], alpha.at<double>(i), 1e-9) << i;
  f.correct(obs1);
  for (int i = 0; i < states; ++i) alpha.at<double>(i) *= b.at<double>(i, int(obs1));
  alpha /= cv::sum(alpha)[0];
  for (int i = 0; i < states; ++i) ASSERT_NEAR(f.posterior()[i], alpha.at<double>(i), 1e-9) << i;
}

TEST(HmmFilter1D, BandedForwardStepMatchesDenseProduct) {
  expectBandedMatchesDense(kHmmRStates, false, 1, 3);
  expectBandedMatchesDense(kHmmRStates, false, 150, 147);
  expectBandedMatchesDense(kHmmThetaStates, true, 179, 1);
}

TEST(HmmFilter1D, CircularEstimateAcrossTheWrap) {
  HmmFilter1D f(kHmmThetaStates, true, 1.0, 2.0);
  f.init(179.5);
  f.predict();
  f.correct(0.5);
  const double e = f.estimate();
  EXPECT_TRUE(e > 179.0 || e < 1.0) << e;
  EXPECT_LT(std::abs(e - 180.0 * std::round(e / 180.0)), 1.0);
}

TEST(LaneJitter, MeanOfConsecutiveDeltas) {
  const LaneJitter j = laneJitter({{10, 1}, {12, 2}, {12, 179}});
  EXPECT_EQ(j.pairs, 2);
  // (12, 2) vs (12, 179): across the wrap, dtheta = 3 and dr = |12 + 12|.
  EXPECT_NEAR(j.mean_abs_dtheta_deg, (1 + 3) / 2.0, 1e-12);
  EXPECT_NEAR(j.mean_abs_dr_px, (2 + 24) / 2.0, 1e-12);
}

// ---------------------------------------------------------------------------------------------
// Synthetic sequences

struct Sequence {
  std::vector<PolarLine> truth;                    ///< per frame
  std::vector<std::vector<PolarLine>> detections;  ///< per frame, empty on a dropout
};

/// One lane, slowly moving, with Gaussian noise and dropouts of `dropout_len` frames every
/// `dropout_every` frames.
Sequence oneLane(unsigned seed, int frames, double sigma_r, double sigma_theta,
                 int dropout_every = 40, int dropout_len = 3) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  Sequence s;
  for (int t = 0; t < frames; ++t) {
    const PolarLine truth{120.0 + 0.05 * t, 50.0 + 0.03 * t, 100.0};
    s.truth.push_back(truth);
    std::vector<PolarLine> d;
    const double nr = n(rng), nt = n(rng);
    const bool drop = dropout_every > 0 && t > 0 && t % dropout_every < dropout_len;
    if (!drop)
      d.push_back(normalizeLine({truth.r + sigma_r * nr, truth.theta_deg + sigma_theta * nt, 100}));
    s.detections.push_back(d);
  }
  return s;
}

struct RunResult {
  std::vector<PolarLine> lines;  ///< the single track's output per frame
  std::set<int> ids;
  bool always_one = true;
  double rms_r = 0, rms_theta = 0;
};

RunResult runSingle(LaneTracker& tracker, const Sequence& s) {
  RunResult res;
  for (size_t t = 0; t < s.detections.size(); ++t) {
    const auto out = tracker.update(s.detections[t]);
    if (out.size() != 1) {
      res.always_one = false;
      continue;
    }
    res.ids.insert(out[0].id);
    res.lines.push_back(out[0].line);
    const PolarDelta d = polarDelta(out[0].line, s.truth[t]);
    res.rms_r += d.dr_px * d.dr_px;
    res.rms_theta += d.dtheta_deg * d.dtheta_deg;
  }
  if (!res.lines.empty()) {
    res.rms_r = std::sqrt(res.rms_r / res.lines.size());
    res.rms_theta = std::sqrt(res.rms_theta / res.lines.size());
  }
  return res;
}

TEST(LaneTracker, TrackersReduceJitterAndKeepIdThroughDropouts) {
  // Dropouts of 4 frames = max_misses - 1 with the default max_misses 5.
  const Sequence s = oneLane(7, 400, 2.0, 1.5, 40, 4);
  auto none = makeNoTracker();
  auto hmm = makeHmmTracker();
  auto kalman = makeKalmanTracker();
  KalmanTrackerParams cp;
  cp.constant_velocity = false;
  auto kalman_cp = makeKalmanTracker(cp);
  const RunResult rn = runSingle(*none, s), rh = runSingle(*hmm, s), rk = runSingle(*kalman, s),
                  rc = runSingle(*kalman_cp, s);
  for (const auto* r : {&rn, &rh, &rk, &rc}) {
    EXPECT_TRUE(r->always_one) << r - &rn;
    EXPECT_EQ(r->ids, std::set<int>{0}) << r - &rn;
  }
  const LaneJitter jn = laneJitter(rn.lines), jh = laneJitter(rh.lines), jk = laneJitter(rk.lines),
                   jc = laneJitter(rc.lines);
  std::printf(
      "jitter |dr| px / |dtheta| deg per frame (rms error r px / theta deg):\n"
      "  none       %.3f / %.3f (%.3f / %.3f)\n  hmm        %.3f / %.3f (%.3f / %.3f)\n"
      "  kalman cv  %.3f / %.3f (%.3f / %.3f)\n  kalman cp  %.3f / %.3f (%.3f / %.3f)\n",
      jn.mean_abs_dr_px, jn.mean_abs_dtheta_deg, rn.rms_r, rn.rms_theta, jh.mean_abs_dr_px,
      jh.mean_abs_dtheta_deg, rh.rms_r, rh.rms_theta, jk.mean_abs_dr_px, jk.mean_abs_dtheta_deg,
      rk.rms_r, rk.rms_theta, jc.mean_abs_dr_px, jc.mean_abs_dtheta_deg, rc.rms_r, rc.rms_theta);
  EXPECT_LT(jh.mean_abs_dr_px, 0.7 * jn.mean_abs_dr_px);
  EXPECT_LT(jh.mean_abs_dtheta_deg, 0.7 * jn.mean_abs_dtheta_deg);
  EXPECT_LT(jk.mean_abs_dr_px, 0.7 * jn.mean_abs_dr_px);
  EXPECT_LT(jk.mean_abs_dtheta_deg, 0.7 * jn.mean_abs_dtheta_deg);
  EXPECT_LT(jc.mean_abs_dr_px, 0.7 * jn.mean_abs_dr_px);
  EXPECT_LT(jc.mean_abs_dtheta_deg, 0.7 * jn.mean_abs_dtheta_deg);
  // Smoothing must not cost accuracy.
  EXPECT_LT(rh.rms_r, rn.rms_r);
  EXPECT_LT(rk.rms_r, rn.rms_r);
}

TEST(LaneTracker, DiesAfterKMissesAndIdsAreNotReused) {
  for (auto* make : {+[]() { return makeHmmTracker(); }, +[]() { return makeKalmanTracker(); },
                     +[]() { return makeNoTracker(); }}) {
    auto tr = make();
    const PolarLine lane{100, 60, 50};
    for (int t = 0; t < 10; ++t) ASSERT_EQ(tr->update({lane}).size(), 1u);
    for (int m = 1; m < 5; ++m) {
      const auto out = tr->update({});
      ASSERT_EQ(out.size(), 1u) << tr->name();
      EXPECT_EQ(out[0].misses, m);
      EXPECT_FALSE(out[0].updated_this_frame);
      EXPECT_EQ(out[0].age, 10 + m);
      EXPECT_LT(polarDelta(out[0].line, lane).dr_px, 1.0);
    }
    EXPECT_TRUE(tr->update({}).empty()) << tr->name();  // 5th miss
    const auto out = tr->update({lane});
    ASSERT_EQ(out.size(), 1u);
    EXPECT_EQ(out[0].id, 1);
    EXPECT_EQ(out[0].age, 1);
    tr->reset();
    EXPECT_EQ(tr->update({lane})[0].id, 0);
  }
}

TEST(LaneTracker, TwoLanesTwoStableIds) {
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  const PolarLine left{100, 40, 80}, right{90, 140, 80};
  for (auto* make : {+[]() { return makeHmmTracker(); }, +[]() { return makeKalmanTracker(); },
                     +[]() { return makeNoTracker(); }}) {
    auto tr = make();
    std::map<int, std::set<int>> ids;  // truth index -> ids seen
    for (int t = 0; t < 200; ++t) {
      std::vector<PolarLine> d;
      for (int k = 0; k < 2; ++k) {
        const PolarLine& l = k == 0 ? left : right;
        if ((t + 7 * k) % 25 != 24)  // each lane drops out now and then, for one frame
          d.push_back(normalizeLine({l.r + 2 * n(rng), l.theta_deg + 1.5 * n(rng), 80}));
      }
      if (t % 2 && d.size() == 2) std::swap(d[0], d[1]);
      const auto out = tr->update(d);
      ASSERT_EQ(out.size(), 2u) << tr->name() << " frame " << t;
      for (const auto& o : out) {
        const int k =
            polarDelta(o.line, left).dtheta_deg < polarDelta(o.line, right).dtheta_deg ? 0 : 1;
        ids[k].insert(o.id);
      }
    }
    EXPECT_EQ(ids[0], std::set<int>{0}) << tr->name();
    EXPECT_EQ(ids[1], std::set<int>{1}) << tr->name();
  }
}

TEST(LaneTracker, NearVerticalLaneAcrossThetaWrap) {
  // The line x = 30 (theta 0, r 30) seen with theta noise: about half the detections come
  // normalised as (-r, theta + 180), theta near 179.
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0.0, 1.0);
  const PolarLine truth{30, 0, 60};
  for (auto* make : {+[]() { return makeHmmTracker(); }, +[]() { return makeKalmanTracker(); }}) {
    auto tr = make();
    std::vector<PolarLine> est;
    int wrapped = 0;
    for (int t = 0; t < 200; ++t) {
      const PolarLine d = normalizeLine({30 + n(rng), 0.8 * n(rng), 60});
      wrapped += d.theta_deg > 90;
      const auto out = tr->update({d});
      ASSERT_EQ(out.size(), 1u) << tr->name() << " frame " << t;
      EXPECT_EQ(out[0].id, 0);
      if (t >= 5) {
        EXPECT_LT(polarDelta(out[0].line, truth).dtheta_deg, 2.0) << tr->name() << " " << t;
        EXPECT_LT(polarDelta(out[0].line, truth).dr_px, 3.0) << tr->name() << " " << t;
      }
      est.push_back(out[0].line);
    }
    EXPECT_GT(wrapped, 50);
    const LaneJitter j = laneJitter(est);
    EXPECT_LT(j.mean_abs_dr_px, 1.0) << tr->name();
    EXPECT_LT(j.mean_abs_dtheta_deg, 0.5) << tr->name();
    for (size_t i = 1; i < est.size(); ++i) {
      EXPECT_LT(polarDelta(est[i - 1], est[i]).dtheta_deg, 1.5);
      EXPECT_LT(polarDelta(est[i - 1], est[i]).dr_px, 3.0);
    }
  }
}

TEST(LaneTracker, MarkingPassingThroughTheReferencePointKeepsItsTrack) {
  // A lane change: the crossed marking passes under the camera, through the reference point.
  // On the track's branch r runs from +60 through 0 to -60 px (1.5 px a frame) while theta
  // turns from 165 to 195 deg (unwrapped); detections come normalised (theta in [0, 180)), so
  // they switch from (r > 0, theta < 180) to (r < 0, theta < 180) and then to (r > 0, small
  // theta). The r-HMM has states 0..282 only: the track must change branch when r goes through
  // 0 instead of holding r at 0 and losing the line once it is 30 px (the gate) away.
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  for (auto* make : {+[]() { return makeHmmTracker(); }, +[]() { return makeKalmanTracker(); }}) {
    auto tr = make();
    std::set<int> ids;
    double worst_r = 0.0, worst_theta = 0.0;
    const int frames = 81;
    for (int t = 0; t < frames; ++t) {
      const double a = double(t) / (frames - 1);
      const PolarLine truth{60.0 - 120.0 * a, 165.0 + 30.0 * a, 80.0};
      const PolarLine d = normalizeLine({truth.r + n(rng), truth.theta_deg + 0.5 * n(rng), 80});
      const auto out = tr->update({d});
      ASSERT_EQ(out.size(), 1u) << tr->name() << " frame " << t;
      ids.insert(out[0].id);
      if (t >= 10) {
        worst_r = std::max(worst_r, polarDelta(out[0].line, truth).dr_px);
        worst_theta = std::max(worst_theta, polarDelta(out[0].line, truth).dtheta_deg);
      }
    }
    EXPECT_EQ(ids, std::set<int>{0}) << tr->name();
    EXPECT_LT(worst_r, 8.0) << tr->name();
    EXPECT_LT(worst_theta, 3.0) << tr->name();
  }
}

TEST(LaneTracker, AdaptiveEmissionSmoothsMoreUnderHeavyNoise) {
  // Detection noise 5 px / 4 deg, well above the thesis' emission sigma of 2: the on-the-fly
  // emission (Section 6) learns a wider sigma and smooths more.
  const Sequence s = oneLane(5, 400, 5.0, 4.0, 0, 0);
  HmmTrackerParams ap;
  ap.adaptive_emission = true;
  ap.tracks.gate_r_px = 40;
  ap.tracks.gate_theta_deg = 20;
  HmmTrackerParams fp = ap;
  fp.adaptive_emission = false;
  auto fixed = makeHmmTracker(fp), adaptive = makeHmmTracker(ap);
  const RunResult rf = runSingle(*fixed, s), ra = runSingle(*adaptive, s);
  ASSERT_TRUE(rf.always_one);
  ASSERT_TRUE(ra.always_one);
  const LaneJitter jf = laneJitter(rf.lines), ja = laneJitter(ra.lines);
  std::printf(
      "heavy noise, fixed vs adaptive emission: jitter %.3f / %.3f vs %.3f / %.3f, "
      "rms %.3f / %.3f vs %.3f / %.3f\n",
      jf.mean_abs_dr_px, jf.mean_abs_dtheta_deg, ja.mean_abs_dr_px, ja.mean_abs_dtheta_deg,
      rf.rms_r, rf.rms_theta, ra.rms_r, ra.rms_theta);
  EXPECT_LT(ja.mean_abs_dr_px, 0.8 * jf.mean_abs_dr_px);
  EXPECT_LT(ja.mean_abs_dtheta_deg, 0.8 * jf.mean_abs_dtheta_deg);
}

}  // namespace
}  // namespace ades::pipeline
