#include "progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace ades::harness {

Progress::Progress(bool enabled, std::string tag, std::string rate_unit)
    : enabled_(enabled),
      tty_(enabled && isatty(STDERR_FILENO) != 0),
      tag_(std::move(tag)),
      unit_(std::move(rate_unit)),
      start_(Clock::now()),
      last_(start_) {}

void Progress::restart() {
  start_ = last_ = Clock::now();
  last_step_ = last_done_ = -1;
}

void Progress::update(const std::string& label, long done, long total, bool final,
                      const std::string& suffix) {
  if (!enabled_) return;
  const auto now = Clock::now();
  const double elapsed_s = std::chrono::duration<double>(now - start_).count();
  const double rate = elapsed_s > 0 ? double(done) / elapsed_s : 0.0;
  const int pct = total > 0 ? int(100 * std::min(done, total) / total) : 0;
  const std::string of = total > 0 ? "/" + std::to_string(total) : "";
  const std::string tail = suffix.empty() ? "" : " " + suffix;
  if (tty_) {
    if (!final && now - last_ < std::chrono::milliseconds(250)) return;
    last_ = now;
    std::fprintf(stderr, "\r[%s] %s %ld%s (%3d%%) %6.1f %s%s ", tag_.c_str(), label.c_str(), done,
                 of.c_str(), pct, rate, unit_.c_str(), tail.c_str());
    line_open_ = !final;
    if (final) std::fputc('\n', stderr);
  } else {
    const long step = total > 0 ? pct / 10 : done / 100;
    if (step == last_step_ && (!final || done == last_done_)) return;
    last_step_ = step;
    last_done_ = done;
    std::fprintf(stderr, "[%s] %s %ld%s (%d%%) %.1f %s%s\n", tag_.c_str(), label.c_str(), done,
                 of.c_str(), pct, rate, unit_.c_str(), tail.c_str());
  }
  std::fflush(stderr);
}

void Progress::breakLine() {
  if (line_open_) std::fputc('\n', stderr);
  line_open_ = false;
}

}  // namespace ades::harness
