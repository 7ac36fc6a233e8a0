#include "ades/pipeline/sign_binarization.hpp"

#include <algorithm>

#include <opencv2/core.hpp>

namespace ades::pipeline {

double cropLuminance(const cv::Mat& bgr, const BinarizationParams& p) {
  CV_Assert(bgr.type() == CV_8UC3 && !bgr.empty());
  const int x0 = std::clamp(static_cast<int>(p.crop_x * bgr.cols), 0, bgr.cols - 1);
  const int y0 = std::clamp(static_cast<int>(p.crop_y * bgr.rows), 0, bgr.rows - 1);
  const int w = std::clamp(static_cast<int>(p.crop_w * bgr.cols), 1, bgr.cols - x0);
  const int h = std::clamp(static_cast<int>(p.crop_h * bgr.rows), 1, bgr.rows - y0);
  // The mean of L = (max + min) / 2 is all Eq. 4.3 uses of the histogram.
  long sum = 0;
  for (int y = y0; y < y0 + h; ++y) {
    const cv::Vec3b* row = bgr.ptr<cv::Vec3b>(y);
    for (int x = x0; x < x0 + w; ++x) {
      const cv::Vec3b& v = row[x];
      sum += std::max({v[0], v[1], v[2]}) + std::min({v[0], v[1], v[2]});
    }
  }
  return static_cast<double>(sum) / (2.0 * 255.0 * static_cast<double>(w) * h);
}

double coefficientFromLuminance(double l_mean) {
  return 1.0 + l_mean / 2.0;
}

void binarizeRed(const cv::Mat& bgr, cv::Mat& binary, double alpha, double beta) {
  CV_Assert(bgr.type() == CV_8UC3);
  binary.create(bgr.size(), CV_8UC1);
  // Integer thresholds: r > α g  <=>  256 r > round(256 α) g, to within 1/256 of α.
  const int ia = cvRound(alpha * 256.0), ib = cvRound(beta * 256.0);
  for (int y = 0; y < bgr.rows; ++y) {
    const cv::Vec3b* in = bgr.ptr<cv::Vec3b>(y);
    uchar* out = binary.ptr<uchar>(y);
    for (int x = 0; x < bgr.cols; ++x) {
      const int r = in[x][2] << 8;
      out[x] = (r > ia * in[x][1] && r > ib * in[x][0]) ? 255 : 0;
    }
  }
}

void RedBinarizer::apply(const cv::Mat& bgr, cv::Mat& binary) {
  if (!p_.dynamic) {
    alpha_ = p_.alpha;
    beta_ = p_.beta;
    l_mean_ = cropLuminance(bgr, p_);
  } else if (frame_ % std::max(1, p_.update_every) == 0) {
    l_mean_ = cropLuminance(bgr, p_);
    alpha_ = beta_ = coefficientFromLuminance(l_mean_);
  }
  ++frame_;
  binarizeRed(bgr, binary, alpha_, beta_);
}

}  // namespace ades::pipeline
