#pragma once
// Progress of a long job on stderr, the same for every command: on a terminal one line that is
// rewritten at most every 250 ms; on a pipe or a log one line per tenth of the work (or per 100
// items when the total is unknown), so that CI logs stay short.
#include <chrono>
#include <string>

namespace ades::harness {

class Progress {
 public:
  /// tag: the command, printed in brackets ("ades", "ades detect"); rate_unit: after the rate.
  Progress(bool enabled, std::string tag, std::string rate_unit = "per s");

  /// "[tag] label done/total (pct%) rate unit suffix". total <= 0: unknown. final: always
  /// printed, and ends the terminal line.
  void update(const std::string& label, long done, long total, bool final = false,
              const std::string& suffix = "");
  /// A new job of the same kind: the rate clock and the tenths start again.
  void restart();
  /// Ends an open terminal line, so that a warning is not glued to it.
  void breakLine();
  bool enabled() const { return enabled_; }

 private:
  using Clock = std::chrono::steady_clock;
  bool enabled_, tty_;
  std::string tag_, unit_;
  Clock::time_point start_, last_;
  long last_step_ = -1, last_done_ = -1;
  bool line_open_ = false;
};

}  // namespace ades::harness
