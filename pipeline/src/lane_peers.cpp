#include "ades/pipeline/lane_peers.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace ades::pipeline {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

void checkFrame(const cv::Mat& bgr, int roi_rows) {
  CV_Assert(!bgr.empty() && bgr.type() == CV_8UC3);
  CV_Assert(roi_rows > 0 && bgr.rows >= roi_rows);
}

/// A HoughLinesP segment of the ROI view (rows from v_roi) in the thesis frame, its length as
/// intensity.
PolarLine segmentLine(const cv::Vec4i& s, int v_roi, const PolarFrame& global) {
  const cv::Point2d a(s[0], s[1] + v_roi), b(s[2], s[3] + v_roi);
  PolarLine l = lineThroughPixels(a, b, global);
  l.intensity = std::hypot(b.x - a.x, b.y - a.y);
  return l;
}

class HoughPDetector final : public LaneDetector {
 public:
  explicit HoughPDetector(const HoughPParams& p) : p_(p) {
    CV_Assert(p_.roi_rows > 0 && p_.max_lanes >= 0 && p_.blur_kernel > 0 && p_.blur_kernel % 2);
    CV_Assert(p_.rho_px > 0 && p_.theta_deg > 0 && p_.threshold > 0);
    CV_Assert(p_.merge_theta_deg >= 0 && p_.merge_r_px >= 0);
  }

  LaneResult detect(const cv::Mat& bgr) override {
    checkFrame(bgr, p_.roi_rows);
    const int v_roi = bgr.rows - p_.roi_rows;
    cv::cvtColor(bgr.rowRange(v_roi, bgr.rows), gray_, cv::COLOR_BGR2GRAY);
    cv::GaussianBlur(gray_, gray_, cv::Size(p_.blur_kernel, p_.blur_kernel), 0);
    cv::Canny(gray_, edges_, p_.canny_low, p_.canny_high);
    cv::HoughLinesP(edges_, segments_, p_.rho_px, p_.theta_deg * kDegToRad, p_.threshold,
                    p_.min_line_length_px, p_.max_line_gap_px);
    const PolarFrame global = thesisReference(bgr.cols, bgr.rows);

    LaneResult res;
    for (const cv::Vec4i& s : segments_) {
      const PolarLine l = segmentLine(s, v_roi, global);
      // A line within a of horizontal has its normal within a of vertical (theta ~ 90).
      if (std::abs(l.theta_deg - 90.0) < p_.min_angle_from_horizontal_deg) continue;
      res.candidates.push_back(l);
    }
    res.lanes = groupLines(res.candidates, p_.merge_theta_deg, p_.merge_r_px, p_.min_lane_length_px,
                           p_.max_lanes);
    for (const PolarLine& l : res.lanes)
      res.polylines.push_back(linePolyline(l, bgr.cols, bgr.rows, p_.roi_rows));
    return res;
  }

  std::string name() const override { return "houghp"; }

 private:
  HoughPParams p_;
  cv::Mat gray_, edges_;
  std::vector<cv::Vec4i> segments_;
};

class UdacityDetector final : public LaneDetector {
 public:
  explicit UdacityDetector(const UdacityParams& p) : p_(p) {
    CV_Assert(p_.roi_rows > 0 && p_.blur_kernel > 0 && p_.blur_kernel % 2);
    CV_Assert(p_.rho_px > 0 && p_.theta_deg > 0 && p_.threshold > 0);
    CV_Assert(0 <= p_.top_left && p_.top_left <= p_.top_right && p_.top_right <= 1);
    CV_Assert(p_.min_abs_slope >= 0);
  }

  LaneResult detect(const cv::Mat& bgr) override {
    checkFrame(bgr, p_.roi_rows);
    const int v_roi = bgr.rows - p_.roi_rows;
    const cv::Mat roi = bgr.rowRange(v_roi, bgr.rows);

    // Colour selection: white (high lightness) or yellow (hue band, saturated).
    cv::cvtColor(roi, hls_, cv::COLOR_BGR2HLS);
    cv::inRange(hls_, cv::Scalar(0, p_.white_min_lightness, 0), cv::Scalar(255, 255, 255), white_);
    cv::inRange(hls_, cv::Scalar(p_.yellow_hue_min, 0, p_.yellow_min_saturation),
                cv::Scalar(p_.yellow_hue_max, 255, 255), yellow_);
    cv::bitwise_or(white_, yellow_, colour_);
    masked_.create(roi.size(), roi.type());
    masked_.setTo(cv::Scalar::all(0));
    roi.copyTo(masked_, colour_);

    cv::cvtColor(masked_, gray_, cv::COLOR_BGR2GRAY);
    cv::GaussianBlur(gray_, gray_, cv::Size(p_.blur_kernel, p_.blur_kernel), 0);
    cv::Canny(gray_, edges_, p_.canny_low, p_.canny_high);

    // Region of interest: the trapezoid, in ROI-view coordinates.
    const int w1 = bgr.cols - 1, h1 = p_.roi_rows - 1;
    const std::vector<cv::Point> trap = {{0, h1},
                                         {static_cast<int>(std::lround(p_.top_left * w1)), 0},
                                         {static_cast<int>(std::lround(p_.top_right * w1)), 0},
                                         {w1, h1}};
    region_.create(edges_.size(), CV_8UC1);
    region_.setTo(0);
    cv::fillConvexPoly(region_, trap, cv::Scalar(255));
    cv::bitwise_and(edges_, region_, edges_);

    cv::HoughLinesP(edges_, segments_, p_.rho_px, p_.theta_deg * kDegToRad, p_.threshold,
                    p_.min_line_length_px, p_.max_line_gap_px);

    // Per side, length-weighted means of the segments written as u(v) = u_b + k (v - v_b):
    // k = du/dv stays finite for near-vertical markings, where Udacity's v(u) slope explodes.
    const PolarFrame global = thesisReference(bgr.cols, bgr.rows);
    const double v_b = bgr.rows - 1, v_t = v_roi;
    struct Side {
      double sw = 0, sk = 0, su = 0;
    } sides[2];  // left, right
    LaneResult res;
    for (const cv::Vec4i& s : segments_) {
      const double du = s[2] - s[0], dv = s[3] - s[1];
      if (dv == 0 || std::abs(dv) < p_.min_abs_slope * std::abs(du)) continue;
      const double len = std::hypot(du, dv), k = du / dv;
      const double u_at_b = s[0] + k * (v_b - (s[1] + v_roi));
      // Image slope dv/du < 0 (u grows upward, du/dv < 0): left boundary.
      const bool left = k < 0 || (k == 0 && s[0] < bgr.cols / 2.0);
      Side& side = sides[left ? 0 : 1];
      side.sw += len;
      side.sk += len * k;
      side.su += len * u_at_b;
      res.candidates.push_back(segmentLine(s, v_roi, global));
    }
    for (const Side& side : sides) {
      if (side.sw < std::max(p_.min_side_length_px, 1e-9)) continue;
      const double k = side.sk / side.sw, ub = side.su / side.sw;
      PolarLine l = lineThroughPixels({ub, v_b}, {ub + k * (v_t - v_b), v_t}, global);
      l.intensity = side.sw;
      res.lanes.push_back(l);
    }
    std::stable_sort(
        res.lanes.begin(), res.lanes.end(),
        [](const PolarLine& a, const PolarLine& b) { return a.intensity > b.intensity; });
    for (const PolarLine& l : res.lanes)
      res.polylines.push_back(linePolyline(l, bgr.cols, bgr.rows, p_.roi_rows));
    return res;
  }

  std::string name() const override { return "udacity"; }

 private:
  UdacityParams p_;
  cv::Mat hls_, white_, yellow_, colour_, masked_, gray_, edges_, region_;
  std::vector<cv::Vec4i> segments_;
};

}  // namespace

std::unique_ptr<LaneDetector> makeHoughPDetector(const HoughPParams& p) {
  return std::make_unique<HoughPDetector>(p);
}

std::unique_ptr<LaneDetector> makeUdacityDetector(const UdacityParams& p) {
  return std::make_unique<UdacityDetector>(p);
}

}  // namespace ades::pipeline
