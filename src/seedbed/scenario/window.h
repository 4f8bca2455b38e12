// The full-contact window t1..t2 of a roller force record (paper Fig. 6): after t0 the force
// rises as the roller enters the bed, from t1 to t2 it fluctuates about a steady level, after t2
// it falls as the roller leaves. Fn0 is the mean force over t1..t2.
//
// Detection, from the signal alone:
//   1. the contact period [t0, t3]: the first and last samples above `onset_fraction` of the
//      95th percentile of the force;
//   2. the steady level m: the median of the force over the middle half of the contact period;
//   3. with the force smoothed by a centred moving average of `smooth_s`, and s = 1.4826 * MAD
//      of the smoothed force about m over the middle half (its standard deviation for a normal
//      signal; s / sqrt(samples per window) of the raw one for white noise), t1 is the first
//      time after t0 at which the smoothed force is within
//      band = max(band_sigmas * s, band_fraction * m) of m and stays
//      there for the next max(3, samples per window) samples; t2, likewise, the last time
//      before t3 at which it is in the band and has been for as many samples before. A ramp
//      that only passes through the band (an overshoot on entry) does not start the window,
//      and t1 >= t0 + smooth_s / 2, t2 <= t3 - smooth_s / 2 (a smoothed value whose average
//      reaches outside the contact period does not count);
//   4. Fn0 = mean of the raw force over [t1, t2], with its standard deviation.
// Throws seedbed::Error when no window is found (a pass too short for a steady part).
#pragma once

#include <span>

namespace seedbed::scenario {

struct WindowOptions {
  double onset_fraction = 0.05;
  double smooth_s = 0.05;  // [s]
  double band_sigmas = 3.0;
  double band_fraction = 0.05;
};

struct ContactWindow {
  double t0 = 0, t1 = 0, t2 = 0, t3 = 0;  // [s]
  double level = 0;                       // median of the middle half
  double mean = 0;                        // Fn0: mean over [t1, t2]
  double std = 0;                         // standard deviation over [t1, t2]
  int samples = 0;                        // in [t1, t2]
};

ContactWindow DetectContactWindow(std::span<const double> time, std::span<const double> force,
                                  const WindowOptions& options = {});

// How much the force still changes inside the window: the least-squares slope of the force
// against the roller's position x over the samples in [t1, t2], and the change that slope makes
// over the window's travel relative to the window's mean (0 for a steady level). Fn0 of a force
// that still rises through the window depends on where t1 falls and on the bed's length
// (docs/convergence.md, "Fn along the travel").
// rise_se is the standard error of the rise from the scatter about the line, with the samples
// counted as EffectiveSamples of that scatter (the force fluctuates over several samples).
struct WindowTrend {
  double slope = 0;    // [force unit per m]
  double travel = 0;   // x(t2) - x(t1) [m]
  double rise = 0;     // slope * travel / mean
  double rise_se = 0;  // its standard error
};

// `seedbed compact` warns that the pass has no steady level when the rise exceeds this and
// three of its standard errors.
inline constexpr double kSteadyRise = 0.1;

WindowTrend TrendOverWindow(std::span<const double> time, std::span<const double> x,
                            std::span<const double> force, const ContactWindow& window);

// The number of independent samples a correlated series (a force record) is worth, as for an
// AR(1) process: n (1 - r1) / (1 + r1), r1 its lag-1 autocorrelation about its mean clipped to
// [0, 0.99] (negative correlation is not credited). n for fewer than 2 samples or no scatter.
double EffectiveSamples(std::span<const double> samples);

}  // namespace seedbed::scenario
