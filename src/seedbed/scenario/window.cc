#include "seedbed/scenario/window.h"

#include <algorithm>
#include <cmath>
#include <numeric>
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

double EffectiveSamples(std::span<const double> x) {
  const std::size_t n = x.size();
  if (n < 2) return static_cast<double>(n);
  const double mean = std::accumulate(x.begin(), x.end(), 0.0) / n;
  double c0 = 0, c1 = 0;
  for (std::size_t i = 0; i < n; ++i) c0 += (x[i] - mean) * (x[i] - mean);
  for (std::size_t i = 0; i + 1 < n; ++i) c1 += (x[i] - mean) * (x[i + 1] - mean);
  const double r1 = c0 > 0 ? std::clamp(c1 / c0, 0.0, 0.99) : 0.0;
  return n * (1 - r1) / (1 + r1);
}

WindowTrend TrendOverWindow(std::span<const double> t, std::span<const double> x,
                            std::span<const double> f, const ContactWindow& w) {
  if (t.size() != x.size() || t.size() != f.size()) {
    Fail("contact window: time, position and force records differ in length");
  }
  std::vector<double> xs, fs;  // the window's samples
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] >= w.t1 && t[k] <= w.t2) xs.push_back(x[k]), fs.push_back(f[k]);
  }
  WindowTrend trend;
  const std::size_t n = xs.size();
  if (n < 2) return trend;
  // The slope of f against x by least squares, from centred sums.
  const double mx = std::accumulate(xs.begin(), xs.end(), 0.0) / n;
  const double mf = std::accumulate(fs.begin(), fs.end(), 0.0) / n;
  double sxx = 0, sxf = 0;
  for (std::size_t k = 0; k < n; ++k) {
    sxx += (xs[k] - mx) * (xs[k] - mx);
    sxf += (xs[k] - mx) * (fs[k] - mf);
  }
  if (!(sxx > 0)) return trend;  // the roller stood still over the window
  trend.slope = sxf / sxx;
  const auto [lo, hi] = std::minmax_element(xs.begin(), xs.end());
  trend.travel = *hi - *lo;
  if (mf == 0) return trend;
  trend.rise = trend.slope * trend.travel / mf;
  // The scatter about the line, its samples counted as the independent ones they are worth.
  std::vector<double> e(n);
  double ss = 0;
  for (std::size_t k = 0; k < n; ++k) {
    e[k] = fs[k] - mf - trend.slope * (xs[k] - mx);
    ss += e[k] * e[k];
  }
  if (n > 2 && ss > 0) {
    const double slope_se = std::sqrt(ss / (n - 2) / sxx * n / EffectiveSamples(e));
    trend.rise_se = std::abs(slope_se * trend.travel / mf);
  }
  return trend;
}

}  // namespace seedbed::scenario
