// Interim pictures (being replaced by the procedural catalog drawings): a plain shape.
#include "ades/renderer/sign_textures.hpp"

#include <opencv2/imgproc.hpp>

namespace ades::renderer {

cv::Mat drawSign(const sim::SignClass& sign, int size_px) {
  CV_Assert(size_px >= 16);
  cv::Mat img(size_px, size_px, CV_8UC4, cv::Scalar(255, 255, 255, 0));
  const cv::Scalar red(40, 30, 200, 255);
  cv::circle(img, {size_px / 2, size_px / 2}, size_px / 2 - 2, red, cv::FILLED, cv::LINE_AA);
  cv::circle(img, {size_px / 2, size_px / 2}, size_px * 3 / 8, {255, 255, 255, 255}, cv::FILLED,
             cv::LINE_AA);
  (void)sign;
  return img;
}

cv::Mat catalogContactSheet(int cell_px) {
  return cv::Mat(cell_px, cell_px, CV_8UC3, cv::Scalar(128, 128, 128));
}

}  // namespace ades::renderer
