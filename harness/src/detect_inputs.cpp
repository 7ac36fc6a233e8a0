// `ades detect` inputs: what the input path is (an image, a folder of images or a video), the
// folder's listing, and reading the images or frames with the reasons for any that fail.
#include <algorithm>
#include <cctype>
#include <iostream>
#include <set>
#include <system_error>

#include <opencv2/imgcodecs.hpp>

#include "detect_internal.hpp"

namespace fs = std::filesystem;

namespace ades::harness::detect_impl {
namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// By extension, the formats OpenCV's imread decodes: anything else is tried as a video.
bool isImageFile(const fs::path& p) {
  static const std::set<std::string> kExt = {".png",  ".jpg",  ".jpeg", ".jpe", ".ppm",
                                             ".pgm",  ".pnm",  ".bmp",  ".dib", ".tif",
                                             ".tiff", ".webp", ".jp2",  ".sr",  ".ras"};
  return kExt.count(lower(p.extension().string())) > 0;
}

void listFolder(DetectInput& in, const std::string& name) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(in.path, ec)) {
    const std::string file = e.path().filename().string();
    std::error_code entry_ec;  // a dangling link is left out, not a listing error
    if (!e.is_regular_file(entry_ec) || file.empty() || file[0] == '.') continue;
    if (isImageFile(e.path()))
      in.files.push_back(e.path());
    else
      ++in.ignored_files;
  }
  if (ec) throw InputError(name + ": cannot list the folder: " + ec.message());
  std::sort(in.files.begin(), in.files.end(), [](const fs::path& a, const fs::path& b) {
    return a.filename().string() < b.filename().string();
  });
  if (in.files.empty())
    throw InputError(name + ": the folder has no image files (.png, .jpg, .ppm, ...)");
}

// Reads one image of a folder; on failure says why.
cv::Mat readImage(const fs::path& p, std::string& reason) {
  std::error_code ec;
  const auto size = fs::file_size(p, ec);
  if (ec) {
    reason = "cannot read: " + ec.message();
    return {};
  }
  if (size == 0) {
    reason = "empty file";
    return {};
  }
  try {
    cv::Mat img = cv::imread(p.string(), cv::IMREAD_COLOR);
    if (img.empty()) reason = "not an image OpenCV can decode (corrupt or unsupported)";
    return img;
  } catch (const cv::Exception& e) {
    reason = std::string("decoder error: ") + e.what();
    return {};
  }
}

// Progress over the images or frames to read: the input's name, how many it has (a video's
// header may not say) or the limit when lower.
struct Ticker {
  Progress& progress;
  std::string label;
  long total;
  void operator()(long done, bool final = false) const {
    progress.update(label, done, total, final);
  }
};

void readImages(DetectInput& in, long limit, const FrameSink& sink, const Ticker& tick,
                ReadSummary& out) {
  long attempted = 0;
  for (const auto& f : in.files) {
    if (limit >= 0 && attempted >= limit) break;
    ++attempted;
    std::string reason;
    const cv::Mat img = readImage(f, reason);
    if (img.empty()) {
      // One image named on its own is what the user wants read: not a skip but an error.
      if (in.kind == InputKind::kImage) throw InputError(f.string() + ": " + reason);
      warn(tick.progress, "skipping " + f.string() + ": " + reason);
      out.skipped.push_back({f.filename().string(), reason});
      continue;
    }
    sink(f.filename().string(), -1, img, f);
    tick(++out.read);
  }
  if (out.read == 0)
    throw InputError(in.path.string() + ": no readable image (" +
                     std::to_string(out.skipped.size()) + " skipped)");
}

// A video that stops early (truncated file, read error) keeps the frames read, with a warning:
// a long recording with a bad tail is still worth its first part.
void readVideo(DetectInput& in, long limit, const FrameSink& sink, const Ticker& tick,
               ReadSummary& out) {
  cv::Mat frame;
  const std::string name = in.path.filename().string();
  for (long k = 0; limit < 0 || k < limit; ++k) {
    bool ok = false;
    try {
      ok = in.video.read(frame) && !frame.empty();
    } catch (const cv::Exception& e) {
      out.ended_early = true;
      out.end_reason = std::string("read error: ") + e.what();
      break;
    }
    if (!ok) break;
    sink(name, k, frame, in.path);
    tick(++out.read);
  }
  if (out.read == 0) throw InputError(in.path.string() + ": no frame could be read from the video");
  const long wanted = limit >= 0 ? std::min(limit, in.frames_expected) : in.frames_expected;
  if (!out.ended_early && in.frames_expected > 0 && out.read < wanted) {
    out.ended_early = true;
    out.end_reason = "the video ended after " + std::to_string(out.read) +
                     " frames; its header says " + std::to_string(in.frames_expected);
  }
  if (out.ended_early)
    warn(tick.progress, in.path.string() + ": " + out.end_reason + "; keeping the frames read");
}

}  // namespace

void warn(Progress& progress, const std::string& message) {
  progress.breakLine();
  std::cerr << "ades detect: warning: " << message << "\n";
}

const char* DetectInput::kindName() const {
  return kind == InputKind::kFolder ? "folder" : kind == InputKind::kImage ? "image" : "video";
}

DetectInput listInput(const std::string& name) {
  DetectInput in;
  in.path = fs::path(name);
  std::error_code ec;
  const fs::file_status st = fs::status(in.path, ec);
  if (ec || !fs::exists(st)) throw InputError(name + ": no such file or folder");
  if (fs::is_directory(st)) {
    in.kind = InputKind::kFolder;
    listFolder(in, name);
  } else if (isImageFile(in.path)) {
    in.kind = InputKind::kImage;
    in.files.push_back(in.path);
  } else {
    in.kind = InputKind::kVideo;
  }
  return in;
}

void openVideo(DetectInput& in) {
  const std::string name = in.path.string();
  try {
    in.video.open(name);
  } catch (const cv::Exception& e) {
    throw InputError(name + ": cannot open as a video: " + e.what());
  }
  if (!in.video.isOpened())
    throw InputError(name + ": not an image (by extension) and not a video OpenCV can open");
  in.frames_expected = std::max(0L, long(in.video.get(cv::CAP_PROP_FRAME_COUNT)));
  const double f = in.video.get(cv::CAP_PROP_FPS);
  if (f > 0.5 && f < 300) in.fps = f;  // some containers report 0 or 1000: keep 25
}

ReadSummary readFrames(DetectInput& in, long limit, const FrameSink& sink, Progress& progress) {
  long total = in.isVideo() ? in.frames_expected : long(in.files.size());
  if (limit >= 0 && (total == 0 || limit < total)) total = limit;
  const Ticker tick{progress, in.path.filename().string() + ":", total};
  ReadSummary out;
  if (in.isVideo())
    readVideo(in, limit, sink, tick, out);
  else
    readImages(in, limit, sink, tick, out);
  tick(out.read, true);
  return out;
}

}  // namespace ades::harness::detect_impl
