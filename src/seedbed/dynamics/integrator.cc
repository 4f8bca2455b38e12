#include "seedbed/dynamics/integrator.h"

#include <omp.h>

#include <chrono>
#include <cmath>

#include "seedbed/dynamics/rolling_resistance.h"

namespace seedbed::dynamics {

namespace {

// Whether clump c is in the block [lo, lo + width) (one unsigned comparison).
struct ClumpBlock {
  int lo;
  std::uint32_t width;
  ClumpBlock(int lo_, int hi_) : lo(lo_), width(static_cast<std::uint32_t>(hi_ - lo_)) {}
  bool Has(std::int32_t c) const { return static_cast<std::uint32_t>(c - lo) < width; }
};

// The pair results of the clumps in [lo, hi) summed into store.force / torque / rolling: a
// scatter over the pairs in pair order (sphere pairs, then geometry pairs), so each clump's
// contributions add up in increasing pair index whatever the range. The clump arrays stay in
// cache; a gather of each clump's pairs by index missed it for nearly every side b.
void SumPairs(int lo, int hi, std::span<const collision::SpherePair> pairs,
              std::span<const std::array<std::int32_t, 2>> runs,
              std::span<const collision::GeometryPair> gpairs,
              const contact::SphereForces& sphere_forces,
              const contact::GeometryForces& geometry_forces, particles::ParticleStore& store) {
  for (int i = lo; i < hi; ++i) {
    store.force[i].setZero();
    store.torque[i].setZero();
    store.rolling[i] = 0;
  }
  const ClumpBlock block(lo, hi);
  // Only the runs of pairs with one of these clumps on a side are walked, in ascending order:
  // the same sums as a walk through every pair. The pairs of one clump as side a are
  // consecutive (sorted by a's key within a class) and lie in one run, and no pair among them
  // has that clump as side b (side a has the lower id), so a clump's side a is summed in
  // registers and stored once, in the same order as one pair at a time.
  for (const auto& run : runs) {
    const std::size_t n = static_cast<std::size_t>(run[1]);
    std::size_t k = static_cast<std::size_t>(run[0]);
    while (k < n) {
      const std::int32_t a = store.sphere_clump[pairs[k].sphere_a];
      const bool own_a = block.Has(a);
      Vec3 f = own_a ? store.force[a] : Vec3::Zero();
      Vec3 t = own_a ? store.torque[a] : Vec3::Zero();
      double r = own_a ? store.rolling[a] : 0;
      for (; k < n && store.sphere_clump[pairs[k].sphere_a] == a; ++k) {
        // A pair without a result (not touching) adds nothing. The lever arms are those of the
        // force pass (the positions have not moved since), and only the thread's own clumps'
        // positions are read, before it moves them.
        const contact::SphereResult* res = sphere_forces.Of(k);
        if (!res) continue;
        const contact::ExtraTorques* extra = sphere_forces.ExtraOf(k);
        if (own_a) {
          const Vec3 arm_a = res->point - store.position[a];
          f -= res->force;
          if (extra) {
            t += Vec3(extra->a - arm_a.cross(res->force));
          } else {
            t -= arm_a.cross(res->force);
          }
          r += res->rolling_a;
        }
        const std::int32_t b = store.sphere_clump[pairs[k].sphere_b];
        if (block.Has(b)) {
          const Vec3 arm_b =
              res->point - (store.position[b] + pairs[k].image * sphere_forces.period);
          store.force[b] += res->force;
          if (extra) {
            store.torque[b] += Vec3(extra->b + arm_b.cross(res->force));
          } else {
            store.torque[b] += arm_b.cross(res->force);
          }
          store.rolling[b] += res->rolling_b;
        }
      }
      if (own_a) {
        store.force[a] = f;
        store.torque[a] = t;
        store.rolling[a] = r;
      }
    }
  }
  for (std::size_t g = 0; g < gpairs.size(); ++g) {
    const std::int32_t c = gpairs[g].clump;
    if (!block.Has(c)) continue;
    const contact::GeometryResult* res = geometry_forces.Of(g);
    if (!res) continue;
    store.force[c] -= res->force;
    store.torque[c] += res->torque_a;
    store.rolling[c] += res->rolling_a;
  }
}

}  // namespace

namespace {

// The series of sin(x)/x and cos(x) in x2 = x^2, to full double precision for x2 < 1e-4 (the
// first omitted terms are below 2e-20 relative); multiplications only.
inline double SinOverX(double x2) {
  constexpr double k6 = 1.0 / 6, k20 = 1.0 / 20, k42 = 1.0 / 42, k72 = 1.0 / 72;
  return 1 - x2 * k6 * (1 - x2 * k20 * (1 - x2 * k42 * (1 - x2 * k72)));
}
inline double CosSeries(double x2) {
  constexpr double k2 = 0.5, k12 = 1.0 / 12, k30 = 1.0 / 30, k56 = 1.0 / 56;
  return 1 - x2 * k2 * (1 - x2 * k12 * (1 - x2 * k30 * (1 - x2 * k56)));
}

// sin and cos of x; for the small angles of one time step by their series.
inline void SinCos(double x, double& s, double& c) {
  const double x2 = x * x;
  if (x2 < 1e-4) {
    s = x * SinOverX(x2);
    c = CosSeries(x2);
  } else {
    s = std::sin(x);
    c = std::cos(x);
  }
}

// q / |q| for a q whose norm is 1 to rounding (a product of unit quaternions): one Newton step
// for 1/sqrt(|q|^2), exact to double precision when ||q|^2 - 1| < 1e-8; else the full division.
inline void Renormalize(Quat& q) {
  const double n2 = q.squaredNorm();
  const double e = n2 - 1;
  if (std::abs(e) < 1e-8) {
    q.coeffs() *= 1 - 0.5 * e;
  } else {
    q.coeffs() /= std::sqrt(n2);
  }
}

}  // namespace

void RotateFree(Quat& q, const Vec3& inv_inertia, const Vec3& angular_momentum, double dt) {
  if (inv_inertia.x() == inv_inertia.y() && inv_inertia.y() == inv_inertia.z()) {
    // A sphere: one exact rotation by |w| dt about w = L / I, q <- (cos x, sin x w/|w|) q with
    // x = |w| dt / 2. For the small angles of a time step sin(x)/|w| and cos(x) come from the
    // series in x^2, so no square root or division lies on the dependency chain.
    const Vec3 w = angular_momentum * inv_inertia.x();
    const double rate2 = w.squaredNorm();
    if (rate2 > 0) {
      const double x2 = 0.25 * dt * dt * rate2;
      double c, s_over_rate;
      if (x2 < 1e-4) {
        s_over_rate = 0.5 * dt * SinOverX(x2);
        c = CosSeries(x2);
      } else {
        const double rate = std::sqrt(rate2);
        const double x = 0.5 * rate * dt;
        s_over_rate = std::sin(x) / rate;
        c = std::cos(x);
      }
      const Vec3 axis = w * s_over_rate;
      q = Quat(c, axis.x(), axis.y(), axis.z()) * q;
      Renormalize(q);
    }
    return;
  }
  // Body-frame angular momentum; each sub-step rotates the body about principal axis k by
  // phi = pi_k h / I_k, which rotates pi (seen from the body) by -phi about the same axis.
  Vec3 pi = q.conjugate() * angular_momentum;
  double w = q.w(), x = q.x(), y = q.y(), z = q.z();
  auto sub = [&]<int k>(double h) {
    double s, c;
    SinCos(0.5 * pi[k] * inv_inertia[k] * h, s, c);
    // q <- q * (c, s e_k), written out for each axis.
    double nw, nx, ny, nz;
    if constexpr (k == 0) {
      nw = w * c - x * s, nx = x * c + w * s, ny = y * c + z * s, nz = z * c - y * s;
    } else if constexpr (k == 1) {
      nw = w * c - y * s, nx = x * c - z * s, ny = y * c + w * s, nz = z * c + x * s;
    } else {
      nw = w * c - z * s, nx = x * c + y * s, ny = y * c - x * s, nz = z * c + w * s;
    }
    w = nw, x = nx, y = ny, z = nz;
    // pi <- R_k(-phi) pi with cos phi = c^2 - s^2, sin phi = 2 s c.
    constexpr int a = (k + 1) % 3, b = (k + 2) % 3;
    const double cp = c * c - s * s, sp = 2 * s * c;
    const double pa = pi[a], pb = pi[b];
    pi[a] = cp * pa + sp * pb;
    pi[b] = -sp * pa + cp * pb;
  };
  const double half = 0.5 * dt;
  sub.template operator()<0>(half);
  sub.template operator()<1>(half);
  sub.template operator()<2>(dt);
  sub.template operator()<1>(half);
  sub.template operator()<0>(half);
  q = Quat(w, x, y, z);
  Renormalize(q);
}

namespace {

inline void IntegrateClump(int i, const Vec3& gravity, double dt, particles::ParticleStore& store) {
  store.velocity[i] += (store.force[i] * store.inv_mass[i] + gravity) * dt;
  store.position[i] += store.velocity[i] * dt;
  store.angular_momentum[i] += store.torque[i] * dt;
  ApplyRollingResistance(store.rolling[i], store.orientation[i], store.inv_inertia[i], dt,
                         store.angular_momentum[i]);
  RotateFree(store.orientation[i], store.inv_inertia[i], store.angular_momentum[i], dt);
}

}  // namespace

AdvanceFlags AdvanceClumps(std::span<const collision::SpherePair> pairs,
                           std::span<const collision::GeometryPair> gpairs,
                           const contact::SphereForces& sphere_forces,
                           const contact::GeometryForces& geometry_forces, const Vec3& gravity,
                           double dt, const AdvanceChecks& checks, particles::ParticleStore& store,
                           PairRuns* runs, contact::ClumpShares* shares,
                           const std::uint8_t* frozen) {
  const int n = static_cast<int>(store.NumClumps());
  const std::vector<Vec3>* ref = checks.sphere_reference;
  const bool have_ref = ref && ref->size() == store.NumSpheres();
  int moved = have_ref ? 0 : 1;
  int exited = 0;
  // The runs are found again (by each thread, for its block) after a rebuild, when the number
  // of threads changed or the shares moved; a team of another size than planned walks every
  // pair.
  const int planned = n > 1000 ? omp_get_max_threads() : 1;
  const contact::ClumpShares even;
  const contact::ClumpShares& by = shares ? *shares : even;
  auto begin_of = [&](int t, int threads) { return by.Begin(t, threads, n); };
  auto same_bounds = [&] {
    if (runs->bounds.size() != static_cast<std::size_t>(planned) + 1) return false;
    for (int t = 0; t <= planned; ++t) {
      if (runs->bounds[t] != begin_of(t, planned)) return false;
    }
    return true;
  };
  const bool stale =
      runs && planned > 1 &&
      (runs->generation != sphere_forces.generation ||
       runs->of_thread.size() != static_cast<std::size_t>(planned) || !same_bounds());
  if (stale) {
    runs->generation = sphere_forces.generation;
    runs->of_thread.assign(planned, {});
    runs->bounds.resize(planned + 1);
    for (int t = 0; t <= planned; ++t) runs->bounds[t] = begin_of(t, planned);
  }
  const std::array<std::int32_t, 2> all = {0, static_cast<std::int32_t>(pairs.size())};
#pragma omp parallel reduction(| : moved, exited) if (n > 1000)
  {
    // Each thread sums and moves its own block of clumps: no barrier between the two.
    const auto start = std::chrono::steady_clock::now();
    const int threads = omp_get_num_threads(), t = omp_get_thread_num();
    const int lo = begin_of(t, threads), hi = begin_of(t + 1, threads);
    std::span<const std::array<std::int32_t, 2>> my_runs(&all, 1);
    if (runs && threads > 1 && runs->of_thread.size() == static_cast<std::size_t>(threads)) {
      auto& mine = runs->of_thread[t];
      if (stale) {
        const ClumpBlock block(lo, hi);
        for (std::size_t k = 0; k < pairs.size(); ++k) {
          if (!block.Has(store.sphere_clump[pairs[k].sphere_a]) &&
              !block.Has(store.sphere_clump[pairs[k].sphere_b])) {
            continue;
          }
          const auto kk = static_cast<std::int32_t>(k);
          if (!mine.empty() && mine.back()[1] == kk) {
            ++mine.back()[1];
          } else {
            mine.push_back({kk, kk + 1});
          }
        }
      }
      my_runs = mine;
    }
    SumPairs(lo, hi, pairs, my_runs, gpairs, sphere_forces, geometry_forces, store);
    for (int i = lo; i < hi; ++i) {
      if (frozen && frozen[i]) continue;  // held where it is: nothing moves, nothing to check
      IntegrateClump(i, gravity, dt, store);
      store.UpdateClumpDerived(i);
      if (have_ref) {
        for (int s = store.first_sphere[i]; s < store.first_sphere[i + 1]; ++s) {
          moved |=
              ((store.sphere_world[s].centre - (*ref)[s]).squaredNorm() > checks.limit2) ? 1 : 0;
        }
      }
      const Vec3& x = store.position[i];
      for (int ax = 0; ax < 3; ++ax) {
        if (ax != checks.periodic_axis &&
            (x[ax] < checks.domain.lo[ax] || x[ax] > checks.domain.hi[ax])) {
          exited = 1;
        }
      }
    }
    if (shares) {
      shares->AddBusy(
          t, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    }
  }
  return {moved != 0, exited != 0};
}

}  // namespace seedbed::dynamics
