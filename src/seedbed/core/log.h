// Logging to stderr. Levels are set once by the CLI (--quiet, --verbose); library code logs
// through these functions only, never writes to stdout (stdout belongs to command results).
#pragma once

#include <string>

#include "seedbed/core/error.h"

namespace seedbed::log {

enum class Level { kError = 0, kWarning = 1, kInfo = 2, kDebug = 3 };

void SetLevel(Level level);
Level GetLevel();
void Write(Level level, const std::string& message);

template <class... Args>
void Info(const Args&... args) {
  if (GetLevel() >= Level::kInfo) Write(Level::kInfo, StrCat(args...));
}
template <class... Args>
void Warning(const Args&... args) {
  if (GetLevel() >= Level::kWarning) Write(Level::kWarning, StrCat(args...));
}
template <class... Args>
void Debug(const Args&... args) {
  if (GetLevel() >= Level::kDebug) Write(Level::kDebug, StrCat(args...));
}

}  // namespace seedbed::log
