#include "seedbed/scenario/window.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "seedbed/core/error.h"

namespace seedbed::scenario {

namespace {
double Quantile(std::vector<double> v, double q) {
  const std::size_t k = static_cast<std::size_t>(q * (v.size() - 1) + 0.5);
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}
}  // namespace

ContactWindow DetectContactWindow(std::span<const double> t, std::span<const double> f,
                                  const WindowOptions& o) {
  const int n = static_cast<int>(f.size());
  if (n < 8 || t.size() != f.size()) Fail("contact window: need at least 8 force samples");
  const double top = Quantile(std::vector<double>(f.begin(), f.end()), 0.95);
  if (!(top > 0)) Fail("contact window: the roller never pressed on the soil (no positive force)");
  const double onset = o.onset_fraction * top;
  int i0 = 0, i3 = n - 1;
  while (i0 < n && f[i0] <= onset) ++i0;
  while (i3 > i0 && f[i3] <= onset) --i3;
  if (i3 - i0 < 8) Fail("contact window: the contact lasted only ", i3 - i0 + 1, " samples");
  const int q1 = i0 + (i3 - i0) / 4, q3 = i3 - (i3 - i0) / 4;
  std::vector<double> core(f.begin() + q1, f.begin() + q3 + 1);
  ContactWindow w;
  w.level = Quantile(core, 0.5);
  const double dt = (t[n - 1] - t[0]) / (n - 1);
  const int half = std::max(0, static_cast<int>(std::lround(0.5 * o.smooth_s / dt)));
  // Centred over the whole record: next to t0 and t3 the average takes in the samples before the
  // contact and after it, so the smoothed force leaves the band half a window inside them.
  std::vector<double> smooth(n, 0.0);
  for (int i = i0; i <= i3; ++i) {
    const int a = std::max(0, i - half), b = std::min(n - 1, i + half);
    double s = 0;
    for (int k = a; k <= b; ++k) s += f[k];
    smooth[i] = s / (b - a + 1);
  }
  // The spread of the smoothed force about the level in the middle half: for white noise of
  // standard deviation s it is s / sqrt(2 half + 1); a force that wanders on the time scale of
  // the clods (correlated noise) keeps its full wander.
  std::vector<double> dev;
  for (int i = q1; i <= q3; ++i) dev.push_back(std::abs(smooth[i] - w.level));
  const double spread = 1.4826 * Quantile(dev, 0.5);
  const double band = std::max(o.band_sigmas * spread, o.band_fraction * std::abs(w.level));
  // In the band and staying there for `dwell` samples: a ramp that only passes through the band
  // (an entry overshoot, the drop at the exit) is not yet the steady part.
  const int dwell = std::max(3, 2 * half + 1);
  std::vector<char> inside(n, 0);
  for (int i = i0; i <= i3; ++i) inside[i] = std::abs(smooth[i] - w.level) <= band;
  auto stays = [&](int i, int step) {
    for (int k = 0; k < dwell; ++k) {
      const int j = i + step * k;
      if (j < i0 || j > i3 || !inside[j]) return false;
    }
    return true;
  };
  // A smoothed value whose window reaches outside [t0, t3] is not steady contact: the window
  // starts at least half a smoothing window after t0 and ends as much before t3.
  int i1 = std::min(i3, i0 + half), i2 = std::max(i0, i3 - half);
  while (i1 < i3 && !stays(i1, +1)) ++i1;
  while (i2 > i1 && !stays(i2, -1)) --i2;
  if (i2 - i1 < 2) {
    Fail("contact window: no steady part between t = ", t[i0], " s and ", t[i3],
         " s (make the bed longer or the pass slower)");
  }
  double sum = 0, sum2 = 0;
  for (int i = i1; i <= i2; ++i) sum += f[i], sum2 += f[i] * f[i];
  w.samples = i2 - i1 + 1;
  w.mean = sum / w.samples;
  w.std = std::sqrt(std::max(0.0, sum2 / w.samples - w.mean * w.mean));
  w.t0 = t[i0];
  w.t1 = t[i1];
  w.t2 = t[i2];
  w.t3 = t[i3];
  return w;
}

WindowTrend TrendOverWindow(std::span<const double> t, std::span<const double> x,
                            std::span<const double> f, const ContactWindow& w) {
  if (t.size() != x.size() || t.size() != f.size()) {
    Fail("contact window: time, position and force records differ in length");
  }
  // Centred sums: the slope of f against x by least squares over the window's samples.
  double n = 0, sx = 0, sf = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] < w.t1 || t[k] > w.t2) continue;
    n += 1, sx += x[k], sf += f[k];
  }
  WindowTrend trend;
  if (n < 2) return trend;
  const double mx = sx / n, mf = sf / n;
  double sxx = 0, sxf = 0, lo = x[0], hi = x[0];
  bool first = true;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] < w.t1 || t[k] > w.t2) continue;
    sxx += (x[k] - mx) * (x[k] - mx);
    sxf += (x[k] - mx) * (f[k] - mf);
    if (first) lo = hi = x[k], first = false;
    lo = std::min(lo, x[k]);
    hi = std::max(hi, x[k]);
  }
  if (!(sxx > 0)) return trend;  // the roller stood still over the window
  trend.slope = sxf / sxx;
  trend.travel = hi - lo;
  if (mf == 0) return trend;
  trend.rise = trend.slope * trend.travel / mf;
  // Scatter about the line and its lag-1 autocorrelation, in sample order.
  double ss = 0, lag = 0, previous = 0;
  bool have_previous = false;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] < w.t1 || t[k] > w.t2) continue;
    const double e = f[k] - mf - trend.slope * (x[k] - mx);
    ss += e * e;
    if (have_previous) lag += e * previous;
    previous = e, have_previous = true;
  }
  if (n > 2 && ss > 0) {
    const double r = std::clamp(lag / ss, 0.0, 0.99);
    const double slope_se = std::sqrt(ss / (n - 2) / sxx * (1 + r) / (1 - r));
    trend.rise_se = std::abs(slope_se * trend.travel / mf);
  }
  return trend;
}

}  // namespace seedbed::scenario
