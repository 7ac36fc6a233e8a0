#include "ades/pipeline/lane_detection.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/core/hal/intrin.hpp>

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
    int band_top = 0;
    for (int b = 0; b < 3; ++b) {
      const int h = p_.partition_heights[b];
      const int min_votes = static_cast<int>(std::ceil(p_.min_partition_votes * h));
      for (int x0 = 0; x0 < bgr.cols; x0 += p_.partition_widths[b]) {
        const int w = std::min(p_.partition_widths[b], bgr.cols - x0);
        const cv::Mat part = binary_(cv::Rect(x0, band_top, w, h));
        // No line can have more votes than there are pixels.
        if (hough_.collectPoints(part) < std::max(min_votes, 1)) continue;
        hough_.vote(part.size());
        HoughPeak peak = hough_.bestLine();
        if (peak.votes < min_votes) continue;
        if (p_.refine_band_px > 0)
          peak = hough_.refine(peak, p_.refine_band_px, p_.refine_iterations);
        res.candidates.push_back(toGlobal(peak, x0, v_roi + band_top, global));
      }
      band_top += h;
    }
    res.lanes = groupLines(res.candidates, p_.group_theta_deg, p_.group_r_px,
                           p_.min_cluster_intensity, p_.max_lanes);
    return res;
  }

  std::string name() const override { return "mht"; }

 private:
  MhtParams p_;
  cv::Mat binary_;
  HoughAccumulator hough_;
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
  CV_Assert(tol_theta_deg >= 0 && tol_r_px >= 0 && max_lines >= 0);
  for (PolarLine& l : lines) l = normalizeLine(l);
  std::stable_sort(lines.begin(), lines.end(), [](const PolarLine& a, const PolarLine& b) {
    return a.intensity > b.intensity;
  });
  struct Cluster {
    PolarLine rep;
    double sum_w = 0, sum_r = 0, sum_t = 0;
  };
  std::vector<Cluster> clusters;
  for (const PolarLine& l : lines) {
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
  std::vector<PolarLine> out;
  for (const Cluster& c : clusters) {
    if (c.sum_w < min_intensity || c.sum_w <= 0) continue;
    out.push_back(normalizeLine({c.sum_r / c.sum_w, c.sum_t / c.sum_w, c.sum_w}));
  }
  std::stable_sort(out.begin(), out.end(), [](const PolarLine& a, const PolarLine& b) {
    return a.intensity > b.intensity;
  });
  if (static_cast<int>(out.size()) > max_lines) out.resize(max_lines);
  return out;
}

void remapColors(const cv::Mat& bgr, cv::Mat& binary, const RemapParams& p) {
  CV_Assert(!bgr.empty() && bgr.type() == CV_8UC3);
  CV_Assert(0 <= p.low_max && p.low_max <= p.mid_max && p.mid_max <= 255);
  binary.create(bgr.size(), CV_8UC1);
  // Table 3.2: R' = R > low_max, G' = G > low_max, B' = B > mid_max. White (1,1,1) and yellow
  // (1,1,0) are exactly R' && G', so blue never decides and is not read.
  const int t = p.low_max;
  for (int y = 0; y < bgr.rows; ++y) {
    const uchar* src = bgr.ptr<uchar>(y);
    uchar* dst = binary.ptr<uchar>(y);
    int x = 0;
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
