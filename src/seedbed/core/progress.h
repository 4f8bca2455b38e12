// A progress bar with rate and ETA on stderr for long runs. On a terminal it redraws one line;
// otherwise (CI logs, pipes) it prints a line every `log_interval_s` seconds. Silent when the log
// level is below Info.
#pragma once

#include <chrono>
#include <string>

namespace seedbed {

class Progress {
 public:
  // `total` units of work (steps, runs...), `unit` names them in the output.
  Progress(std::string label, double total, std::string unit = "steps", double log_interval_s = 10);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  // Reports that `done` units are complete; cheap enough to call every step.
  void Update(double done, const std::string& extra = "");
  // Final line with the units done by the last Update and the total wall time; when that is
  // short of the total (a run stopped by a signal, a settling that ended early) it says so
  // ("1200 of 26455 steps").
  void Finish(const std::string& extra = "");

 private:
  void Draw(double done, const std::string& extra, bool final);

  std::string label_;
  std::string unit_;
  double total_;
  double done_ = 0;
  double log_interval_s_;
  bool tty_;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
};

// "1h02m", "3m05s", "12.3s".
std::string FormatDuration(double seconds);

}  // namespace seedbed
