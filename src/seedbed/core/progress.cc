#include "seedbed/core/progress.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>

#include "seedbed/core/log.h"

namespace seedbed {

std::string FormatDuration(double s) {
  char buf[32];
  if (!std::isfinite(s) || s < 0) return "?";
  if (s < 60) {
    std::snprintf(buf, sizeof buf, "%.1fs", s);
  } else if (s < 3600) {
    std::snprintf(buf, sizeof buf, "%dm%02ds", static_cast<int>(s / 60), static_cast<int>(s) % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%dh%02dm", static_cast<int>(s / 3600),
                  static_cast<int>(s / 60) % 60);
  }
  return buf;
}

Progress::Progress(std::string label, double total, std::string unit, double log_interval_s)
    : label_(std::move(label)),
      unit_(std::move(unit)),
      total_(total),
      log_interval_s_(log_interval_s),
      tty_(isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

Progress::~Progress() {
  if (!finished_ && tty_ && log::GetLevel() >= log::Level::kInfo) std::fprintf(stderr, "\n");
}

void Progress::Update(double done, const std::string& extra) {
  done_ = done;
  auto now = std::chrono::steady_clock::now();
  double since = std::chrono::duration<double>(now - last_draw_).count();
  if (since < (tty_ ? 0.2 : log_interval_s_)) return;
  last_draw_ = now;
  Draw(done, extra, false);
}

void Progress::Finish(const std::string& extra) {
  if (finished_) return;
  Draw(done_, extra, true);
  finished_ = true;
}

void Progress::Draw(double done, const std::string& extra, bool final) {
  if (log::GetLevel() < log::Level::kInfo) return;
  double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  double frac = total_ > 0 ? std::min(1.0, done / total_) : 1.0;
  double eta = frac > 0 ? elapsed * (1 - frac) / frac : NAN;
  double rate = elapsed > 0 ? done / elapsed : 0;
  constexpr int kWidth = 24;
  int filled = static_cast<int>(frac * kWidth);
  std::string bar(filled, '#');
  bar.resize(kWidth, '.');
  char line[512];
  if (final) {
    char of[64] = "";
    if (done < total_) std::snprintf(of, sizeof of, " of %.0f", total_);
    std::snprintf(line, sizeof line, "%s [%s] %.0f%s %s in %s (%.3g %s/s) %s", label_.c_str(),
                  bar.c_str(), done, of, unit_.c_str(), FormatDuration(elapsed).c_str(), rate,
                  unit_.c_str(), extra.c_str());
  } else {
    std::snprintf(line, sizeof line, "%s [%s] %5.1f%% %.0f/%.0f %s, %.3g %s/s, ETA %s %s",
                  label_.c_str(), bar.c_str(), 100 * frac, done, total_, unit_.c_str(), rate,
                  unit_.c_str(), FormatDuration(eta).c_str(), extra.c_str());
  }
  if (tty_) {
    std::fprintf(stderr, "\r\033[K%s%s", line, final ? "\n" : "");
  } else {
    std::fprintf(stderr, "%s\n", line);
  }
  std::fflush(stderr);
}

}  // namespace seedbed
