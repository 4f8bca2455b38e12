// Bounded reads of a contact model's parameters through ParamReader (DESIGN decision 6).
// Header-only like model.h, so plugins use it without linking seedbed. Every failure goes through
// ParamReader::Reject, which names the parameter with its full key path.
#pragma once

#include <cmath>
#include <initializer_list>
#include <limits>
#include <string>
#include <string_view>

#include "seedbed/contact/model.h"

namespace seedbed::contact {

// One end of an allowed interval.
struct Bound {
  double value;
  bool inclusive;
};
inline constexpr double kUnbounded = std::numeric_limits<double>::infinity();
inline constexpr Bound kNoLowerBound{-kUnbounded, false};
inline constexpr Bound kNoUpperBound{kUnbounded, false};
constexpr Bound AtLeast(double v) { return {v, true}; }
constexpr Bound Above(double v) { return {v, false}; }
constexpr Bound AtMost(double v) { return {v, true}; }
constexpr Bound Below(double v) { return {v, false}; }

// "must be > 0", "must be <= 0", "must be in [0, 1)".
inline std::string DescribeInterval(Bound lo, Bound hi) {
  const bool has_lo = std::isfinite(lo.value), has_hi = std::isfinite(hi.value);
  if (has_lo && has_hi) {
    return StrCat("must be in ", lo.inclusive ? "[" : "(", lo.value, ", ", hi.value,
                  hi.inclusive ? "]" : ")");
  }
  if (has_lo) return StrCat("must be ", lo.inclusive ? ">= " : "> ", lo.value);
  if (has_hi) return StrCat("must be ", hi.inclusive ? "<= " : "< ", hi.value);
  return "must be a finite number";
}

inline bool InInterval(double v, Bound lo, Bound hi) {
  const bool above = lo.inclusive ? v >= lo.value : v > lo.value;
  const bool below = hi.inclusive ? v <= hi.value : v < hi.value;
  return above && below;
}

// A number with a default, checked against [lo, hi] (either end open or absent).
inline double NumberIn(const ParamReader& params, std::string_view name, double default_value,
                       Bound lo, Bound hi) {
  const double v = params.Number(name, default_value);
  if (!InInterval(v, lo, hi)) params.Reject(name, DescribeInterval(lo, hi));
  return v;
}

// A required number, checked the same way.
inline double RequireNumberIn(const ParamReader& params, std::string_view name, Bound lo,
                              Bound hi) {
  const double v = params.RequireNumber(name);
  if (!InInterval(v, lo, hi)) params.Reject(name, DescribeInterval(lo, hi));
  return v;
}

// A word that must be one of `choices`; returns its index in `choices`.
inline int Choice(const ParamReader& params, std::string_view name, std::string_view default_value,
                  std::initializer_list<std::string_view> choices) {
  const std::string v = params.Text(name, default_value);
  int index = 0;
  std::string list;
  for (std::string_view c : choices) {
    if (v == c) return index;
    list += StrCat(index == 0 ? "" : ", ", c);
    ++index;
  }
  params.Reject(name, StrCat("must be one of ", list));
  throw InternalError("ParamReader::Reject returned");  // a reader must throw
}

}  // namespace seedbed::contact
