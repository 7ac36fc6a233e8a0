#pragma once
// Outputs are written next to their final name, then renamed, so that a reader never sees
// half of a file that looks complete.
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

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

/// An MP4 written under a temporary name and renamed by commit(): H.264 (avc1) where OpenCV's
/// FFmpeg has an encoder for it, else MPEG-4 Part 2 (mp4v), which every build has.
class AtomicVideoWriter {
 public:
  /// Throws std::runtime_error when neither codec opens.
  AtomicVideoWriter(const std::filesystem::path& final_path, double fps, cv::Size size)
      : final_(final_path),
        tmp_(final_path.parent_path() / (final_path.stem().string() + ".partial.mp4")) {
    for (const int fourcc : {cv::VideoWriter::fourcc('a', 'v', 'c', '1'),
                             cv::VideoWriter::fourcc('m', 'p', '4', 'v')}) {
      if (writer_.open(tmp_.string(), fourcc, fps, size)) return;
    }
    throw std::runtime_error("cannot open a video writer for " + tmp_.string());
  }
  ~AtomicVideoWriter() {
    if (!writer_.isOpened()) return;
    writer_.release();  // not committed: the partial file is removed, never left to look whole
    std::error_code ec;
    std::filesystem::remove(tmp_, ec);
  }
  AtomicVideoWriter(const AtomicVideoWriter&) = delete;
  AtomicVideoWriter& operator=(const AtomicVideoWriter&) = delete;

  void write(const cv::Mat& bgr) { writer_.write(bgr); }
  /// Closes the file and gives it its final name.
  void commit() {
    writer_.release();
    std::filesystem::rename(tmp_, final_);
  }

 private:
  std::filesystem::path final_, tmp_;
  cv::VideoWriter writer_;
};

}  // namespace ades::harness
