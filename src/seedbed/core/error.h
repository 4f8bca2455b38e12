// Errors. Two kinds, kept apart so that a user always sees what to fix:
//   Error         -- bad input (config, file, parameter). The message names the offending item
//                    ("roller.speed_mps = -1: must be > 0"). The CLI prints it and exits 2.
//   InternalError -- a broken invariant inside seedbed (a bug). The CLI prints it and exits 3.
// Both are header-only so that contact-model plugins can throw them without linking seedbed.
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

namespace seedbed {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class InternalError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

// Concatenates anything streamable: StrCat("x = ", 3.0, " m").
template <class... Args>
std::string StrCat(const Args&... args) {
  std::ostringstream out;
  out.precision(10);
  (out << ... << args);
  return out.str();
}

template <class... Args>
[[noreturn]] void Fail(const Args&... args) {
  throw Error(StrCat(args...));
}

}  // namespace seedbed

// Internal invariant: throws InternalError with file and line. Not for user input.
#define SEEDBED_ASSERT(cond)                                                                  \
  do {                                                                                        \
    if (!(cond))                                                                              \
      throw ::seedbed::InternalError(                                                         \
          ::seedbed::StrCat(__FILE__, ":", __LINE__, ": internal invariant failed: " #cond)); \
  } while (false)
