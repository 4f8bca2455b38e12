#include "seedbed/scenario/surface.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

#include "seedbed/core/error.h"

namespace seedbed::scenario {

namespace {

// Spheres bucketed by horizontal cell for the ball drop.
class ColumnIndex {
 public:
  ColumnIndex(const particles::ParticleStore& store, double cell, const SurfaceOptions& o)
      : store_(store), cell_(cell), options_(o) {
    const bool all = o.include_clump.empty();
    if (!all && o.include_clump.size() != store.NumClumps()) {
      throw InternalError("surface: include_clump does not have one entry per clump");
    }
    for (std::size_t s = 0; s < store.NumSpheres(); ++s) {
      if (!all && !o.include_clump[store.sphere_clump[s]]) continue;
      const Vec3& c = store.sphere_world[s].centre;
      buckets_[Key(Cell(c.x()), Cell(Wrap(c.y())))].push_back(static_cast<int>(s));
    }
  }

  double Drop(double x, double y) const {
    const double ball = options_.ball_radius;
    double top = -std::numeric_limits<double>::infinity();
    const int cx = Cell(x), cy = Cell(Wrap(y));
    const int reach = static_cast<int>(std::ceil((ball + max_radius()) / cell_));
    for (int i = cx - reach; i <= cx + reach; ++i) {
      for (int j = cy - reach; j <= cy + reach; ++j) {
        auto it = buckets_.find(Key(i, WrapCell(j)));
        if (it == buckets_.end()) continue;
        for (int s : it->second) {
          const auto& sw = store_.sphere_world[s];
          double dy = sw.centre.y() - y;
          if (options_.periodic_axis == 1) dy -= options_.period * std::round(dy / options_.period);
          const double dx = sw.centre.x() - x;
          const double reach2 = (ball + sw.radius) * (ball + sw.radius);
          const double d2 = dx * dx + dy * dy;
          if (d2 >= reach2) continue;
          top = std::max(top, sw.centre.z() + std::sqrt(reach2 - d2));
        }
      }
    }
    return std::isfinite(top) ? top - ball : options_.floor;
  }

 private:
  double max_radius() const {
    if (max_radius_ < 0) max_radius_ = store_.MaxSphereRadius();
    return max_radius_;
  }
  int Cell(double v) const { return static_cast<int>(std::floor(v / cell_)); }
  double Wrap(double y) const {
    if (options_.periodic_axis != 1) return y;
    return y - options_.period * std::floor(y / options_.period);
  }
  int WrapCell(int j) const {
    if (options_.periodic_axis != 1) return j;
    const int n = static_cast<int>(std::ceil(options_.period / cell_));
    return ((j % n) + n) % n;
  }
  static long long Key(int i, int j) {
    return (static_cast<long long>(i) << 32) ^ static_cast<unsigned>(j);
  }

  const particles::ParticleStore& store_;
  double cell_;
  SurfaceOptions options_;
  mutable double max_radius_ = -1;
  std::unordered_map<long long, std::vector<int>> buckets_;
};

std::vector<double> Select(const SurfaceMap& m, double x_lo, double x_hi) {
  std::vector<double> v;
  for (int iy = 0; iy < m.ny; ++iy) {
    for (int ix = 0; ix < m.nx; ++ix) {
      const double x = m.x0 + ix * m.dx;
      if (x_lo < x_hi && (x < x_lo || x > x_hi)) continue;
      v.push_back(m.At(ix, iy));
    }
  }
  if (v.empty()) Fail("surface map: no grid point in x = [", x_lo, ", ", x_hi, "] m");
  return v;
}

}  // namespace

double SurfaceMap::Percentile(double p, double x_lo, double x_hi) const {
  std::vector<double> v = Select(*this, x_lo, x_hi);
  const std::size_t k = static_cast<std::size_t>(std::clamp(p, 0.0, 1.0) * (v.size() - 1) + 0.5);
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

double SurfaceMap::Median(double x_lo, double x_hi) const { return Percentile(0.5, x_lo, x_hi); }

SurfaceMap MeasureSurface(const particles::ParticleStore& store, double x_lo, double x_hi,
                          double y_lo, double y_hi, const SurfaceOptions& o) {
  if (!(o.spacing > 0) || !(o.ball_radius > 0))
    Fail("surface: spacing and ball radius must be > 0");
  SurfaceMap m;
  m.dx = m.dy = o.spacing;
  m.nx = std::max(1, static_cast<int>(std::floor((x_hi - x_lo) / o.spacing)));
  m.ny = std::max(1, static_cast<int>(std::floor((y_hi - y_lo) / o.spacing)));
  m.x0 = x_lo + 0.5 * ((x_hi - x_lo) - (m.nx - 1) * o.spacing);
  m.y0 = y_lo + 0.5 * ((y_hi - y_lo) - (m.ny - 1) * o.spacing);
  ColumnIndex index(store, std::max(o.spacing, 2 * store.MaxSphereRadius()), o);
  m.height.resize(static_cast<std::size_t>(m.nx) * m.ny);
  for (int iy = 0; iy < m.ny; ++iy) {
    for (int ix = 0; ix < m.nx; ++ix) {
      m.height[iy * m.nx + ix] = index.Drop(m.x0 + ix * m.dx, m.y0 + iy * m.dy);
    }
  }
  return m;
}

double SurfaceHeightAt(const particles::ParticleStore& store, double x, double y,
                       const SurfaceOptions& o) {
  ColumnIndex index(store, std::max(o.spacing, 2 * store.MaxSphereRadius()), o);
  return index.Drop(x, y);
}

}  // namespace seedbed::scenario
