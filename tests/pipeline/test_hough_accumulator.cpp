// The partition Hough of the MHT (pipeline/src/hough_accumulator.hpp, private to the pipeline
// library) against a straightforward reference kept here: full int accumulator, bins computed
// point by point, the most voted cell first in theta-major order. voteBest() (the MHT's fast
// path, on both its 128-bit and AVX2 bin kernels) and vote() + bestLine() must give the same
// peak, bit for bit, and so the same refined line.
#include "hough_accumulator.hpp"

#include "ades/pipeline/lane_detection.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

namespace ades::pipeline {
namespace {

struct RefResult {
  HoughPeak peak;
  int ties = 0;  ///< other cells with the peak's votes
};

/// The thesis' line Hough, 1 deg x 1 px, written plainly (same cos / sin tables and the same
/// float expression per point as the accumulator's documented binning).
RefResult referenceBest(const cv::Mat& binary) {
  const int num_theta = 180;
  std::vector<float> cs(num_theta), sn(num_theta);
  for (int i = 0; i < num_theta; ++i) {
    const double t = i * 1.0 * M_PI / 180.0;
    cs[i] = static_cast<float>(std::cos(t) / 1.0);
    sn[i] = static_cast<float>(std::sin(t) / 1.0);
  }
  const double w1 = binary.cols - 1, h1 = binary.rows - 1;
  const int offset = static_cast<int>(std::ceil(w1)) + 1;
  const int num_rho = offset + static_cast<int>(std::ceil(std::hypot(w1, h1))) + 2;
  std::vector<int> acc(static_cast<size_t>(num_theta) * num_rho, 0);
  const float bias = offset + 0.5f;
  for (int y = 0; y < binary.rows; ++y) {
    for (int x = 0; x < binary.cols; ++x) {
      if (!binary.at<uchar>(y, x)) continue;
      const float fx = static_cast<float>(x), fy = static_cast<float>(y);
      for (int t = 0; t < num_theta; ++t) {
        const float v = fx * cs[t] + fy * sn[t] + bias;
        const int b = static_cast<int>(v);
        EXPECT_TRUE(b >= 0 && b < num_rho);
        ++acc[static_cast<size_t>(t) * num_rho + b];
      }
    }
  }
  int best = -1, best_t = 0, best_r = 0;
  for (int t = 0; t < num_theta; ++t) {
    for (int r = 0; r < num_rho; ++r) {
      if (acc[static_cast<size_t>(t) * num_rho + r] > best) {
        best = acc[static_cast<size_t>(t) * num_rho + r];
        best_t = t;
        best_r = r;
      }
    }
  }
  RefResult out{{static_cast<double>(best_r - offset), static_cast<double>(best_t), best}, 0};
  out.ties = static_cast<int>(std::count(acc.begin(), acc.end(), best)) - 1;
  return out;
}

void expectSamePeak(const HoughPeak& a, const HoughPeak& b, const std::string& what) {
  EXPECT_EQ(a.rho_px, b.rho_px) << what;
  EXPECT_EQ(a.theta_deg, b.theta_deg) << what;
  EXPECT_EQ(a.votes, b.votes) << what;
}

/// Checks every path on one image; returns the reference's tie count.
int checkImage(const cv::Mat& binary, const std::string& what) {
  const RefResult ref = referenceBest(binary);
  HoughAccumulator h;
  h.setResolution(1.0, 1.0);
  const int n = h.collectPoints(binary);
  EXPECT_EQ(n, cv::countNonZero(binary)) << what;
  h.vote(binary.size());
  const HoughPeak full = h.bestLine();
  expectSamePeak(full, ref.peak, what + " vote+bestLine");
  for (bool avx2 : {false, true}) {
    const bool used = h.allowAvx2(avx2);
    if (avx2 && !used) continue;  // CPU without AVX2: the 128-bit path was checked
    const HoughPeak fast = h.voteBest(binary.size());
    const std::string path = what + (used ? " voteBest/avx2" : " voteBest/128");
    expectSamePeak(fast, ref.peak, path);
    if (n > 0) expectSamePeak(h.refine(fast, 6.0, 2), h.refine(full, 6.0, 2), path + " refine");
  }
  return ref.ties;
}

const cv::Size kPartitions[] = {{32, 32}, {64, 42}, {128, 42}};

TEST(HoughAccumulator, RandomImagesMatchReference) {
  std::mt19937 rng(7);
  int ties = 0;
  for (const cv::Size sz : kPartitions) {
    for (double density : {0.005, 0.02, 0.1, 0.3, 0.6, 0.95}) {
      for (int k = 0; k < 4; ++k) {
        cv::Mat img(sz, CV_8UC1);
        std::bernoulli_distribution on(density);
        for (int y = 0; y < img.rows; ++y)
          for (int x = 0; x < img.cols; ++x) img.at<uchar>(y, x) = on(rng) ? 255 : 0;
        ties +=
            checkImage(img, cv::format("random %dx%d p=%.3f #%d", sz.width, sz.height, density, k));
      }
    }
  }
  EXPECT_GT(ties, 0);  // the tie rule was exercised
}

TEST(HoughAccumulator, DrawnMarkingsMatchReference) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int ties = 0;
  for (const cv::Size sz : kPartitions) {
    for (int k = 0; k < 40; ++k) {
      cv::Mat img = cv::Mat::zeros(sz, CV_8UC1);
      const int strokes = 1 + k % 3;
      for (int j = 0; j < strokes; ++j) {
        const cv::Point a(static_cast<int>(u(rng) * sz.width), static_cast<int>(u(rng) * 4) - 2);
        const cv::Point b(static_cast<int>(u(rng) * sz.width), sz.height + 1);
        cv::line(img, a, b, 255, 1 + static_cast<int>(u(rng) * 12),
                 k % 2 ? cv::LINE_8 : cv::LINE_AA);
      }
      cv::threshold(img, img, 127, 255, cv::THRESH_BINARY);
      ties += checkImage(img, cv::format("drawn %dx%d #%d", sz.width, sz.height, k));
    }
  }
  EXPECT_GE(ties, 0);
}

TEST(HoughAccumulator, TiesKeepTheFirstCellInThetaMajorOrder) {
  int ties = 0;
  for (const cv::Size sz : kPartitions) {
    // Full, empty-but-one-pixel, two equal parallel lines, a cross, a checkerboard: many cells
    // share the maximum.
    cv::Mat full(sz, CV_8UC1, cv::Scalar(255));
    ties += checkImage(full, "full");
    cv::Mat one = cv::Mat::zeros(sz, CV_8UC1);
    one.at<uchar>(sz.height / 2, sz.width / 3) = 255;
    ties += checkImage(one, "one pixel");
    cv::Mat two = cv::Mat::zeros(sz, CV_8UC1);
    two.col(3).setTo(255);
    two.col(sz.width - 4).setTo(255);
    ties += checkImage(two, "two columns");
    cv::Mat cross = cv::Mat::zeros(sz, CV_8UC1);
    cross.row(sz.height / 2).colRange(0, sz.height).setTo(255);
    cross.col(sz.width / 2).setTo(255);
    ties += checkImage(cross, "cross");
    cv::Mat board(sz, CV_8UC1);
    for (int y = 0; y < sz.height; ++y)
      for (int x = 0; x < sz.width; ++x) board.at<uchar>(y, x) = (x + y) % 2 ? 255 : 0;
    ties += checkImage(board, "checkerboard");
    checkImage(cv::Mat::zeros(sz, CV_8UC1), "empty");
  }
  EXPECT_GT(ties, 0);
}

TEST(HoughAccumulator, ViewsAndOddSizesMatchReference) {
  std::mt19937 rng(3);
  std::bernoulli_distribution on(0.15);
  cv::Mat big(116, 512, CV_8UC1);
  for (int y = 0; y < big.rows; ++y)
    for (int x = 0; x < big.cols; ++x) big.at<uchar>(y, x) = on(rng) ? 255 : 0;
  // Partitions as MhtDetector::detect() cuts them (views into the ROI), and sizes whose point
  // counts leave every vector tail length.
  checkImage(big(cv::Rect(96, 0, 32, 32)), "view 32x32");
  checkImage(big(cv::Rect(448, 32, 64, 42)), "view 64x42");
  checkImage(big(cv::Rect(384, 74, 128, 42)), "view 128x42");
  for (const cv::Size sz : {cv::Size(1, 1), cv::Size(3, 5), cv::Size(17, 9), cv::Size(40, 42),
                            cv::Size(127, 41), cv::Size(512, 116)})
    checkImage(big(cv::Rect(cv::Point(0, 0), sz)), cv::format("view %dx%d", sz.width, sz.height));
  for (int n = 1; n <= 40; ++n) {  // n points on a line: every tail of the 8 / 16 lanes
    cv::Mat img = cv::Mat::zeros(42, 128, CV_8UC1);
    for (int i = 0; i < n; ++i) img.at<uchar>((i * 7) % 42, (i * 3) % 128) = 255;
    checkImage(img, cv::format("%d points", n));
  }
}

TEST(HoughAccumulator, OtherResolutionsMatchTheFullAccumulator) {
  std::mt19937 rng(5);
  std::bernoulli_distribution on(0.1);
  cv::Mat img(42, 128, CV_8UC1);
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) img.at<uchar>(y, x) = on(rng) ? 255 : 0;
  // 0.005 px puts the rho bins beyond int16: voteBest() falls back to the full accumulator.
  for (double rho : {0.5, 1.0, 2.0, 0.005}) {
    for (double theta : {0.5, 1.0, 3.0}) {
      HoughAccumulator h;
      h.setResolution(theta, rho);
      h.collectPoints(img);
      h.vote(img.size());
      const HoughPeak full = h.bestLine();
      expectSamePeak(h.voteBest(img.size()), full, cv::format("theta %g rho %g", theta, rho));
    }
  }
}

}  // namespace
}  // namespace ades::pipeline

namespace ades::pipeline {
namespace {

// remapColors() runs a run-time dispatched SSSE3 body on x86-64: it must follow the per-pixel
// rule (G > low_max && R > low_max) on full-width ROIs for every threshold, 0 and 255 included.
TEST(RemapColorsSimd, MatchesPerPixelRuleForAllThresholds) {
  cv::Mat roi(116, 512 + 13, CV_8UC3);
  cv::randu(roi, cv::Scalar::all(0), cv::Scalar::all(256));
  for (int t : {0, 1, 90, 127, 128, 175, 200, 254, 255}) {
    RemapParams p;
    p.low_max = t;
    p.mid_max = 255;
    cv::Mat bin;
    remapColors(roi, bin, p);
    for (int y = 0; y < roi.rows; ++y) {
      for (int x = 0; x < roi.cols; ++x) {
        const cv::Vec3b px = roi.at<cv::Vec3b>(y, x);
        ASSERT_EQ(bin.at<uchar>(y, x), (px[1] > t && px[2] > t) ? 255 : 0)
            << "t " << t << " at " << x << "," << y;
      }
    }
  }
}

}  // namespace
}  // namespace ades::pipeline
