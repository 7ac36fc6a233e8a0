#pragma once
// Outputs are written next to their final name, then renamed, so that a reader never sees
// half of a file that looks complete.
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

namespace ades::harness {

inline void writeFileAtomically(const std::filesystem::path& final_path, const std::string& text) {
  const std::filesystem::path tmp = final_path.string() + ".partial";
  {
    std::ofstream f(tmp, std::ios::binary);
    if (!f) throw std::runtime_error("cannot write " + tmp.string());
    f << text;
    f.close();
    if (!f) throw std::runtime_error("cannot write " + tmp.string());
  }
  std::filesystem::rename(tmp, final_path);
}

inline void writePngAtomically(const std::filesystem::path& path, const cv::Mat& img) {
  const std::filesystem::path tmp =
      path.parent_path() / (path.stem().string() + ".partial" + path.extension().string());
  if (!cv::imwrite(tmp.string(), img)) throw std::runtime_error("cannot write " + tmp.string());
  std::filesystem::rename(tmp, path);
}

}  // namespace ades::harness
