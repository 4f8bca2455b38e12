#include "seedbed/contact/force_pass.h"

#include <omp.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>

namespace seedbed::contact {

ForcePass::ForcePass(std::vector<const ContactModel*> models) : models_(std::move(models)) {
  for (const ContactModel* m : models_) extra_torques_ |= m != nullptr && m->ReportsTorques();
}

namespace {

struct Block {
  std::array<ContactState, ForcePass::kBlock> states;
  std::array<ContactResult, ForcePass::kBlock> results;
  std::array<std::int32_t, ForcePass::kBlock> index;
  std::array<Vec3, ForcePass::kBlock> point;  // sphere pairs: the contact point
  std::array<Vec3, ForcePass::kBlock> arm_a;  // geometry pairs: the lever arms
  std::array<Vec3, ForcePass::kBlock> arm_b;
};

constexpr int kPrefetch = 8;

inline void Prefetch(const particles::ParticleStore& store, const collision::SpherePair& p) {
  const std::int32_t clump_b = store.sphere_clump[p.sphere_b];
  __builtin_prefetch(&store.sphere_world[p.sphere_b]);
  __builtin_prefetch(&store.velocity[clump_b]);
  __builtin_prefetch(&store.angular_velocity[clump_b]);
  __builtin_prefetch(&store.position[clump_b]);
}

// The contact of sphere pair p as a model sees it, and the contact point; false when the spheres
// do not touch. The history pointer is left to the caller.
inline bool SphereContact(const particles::ParticleStore& store, const collision::SpherePair& p,
                          const Vec3& period, double dt, ContactState& s, Vec3& point) {
  const particles::SpherePose& sa = store.sphere_world[p.sphere_a];
  const particles::SpherePose& sb = store.sphere_world[p.sphere_b];
  const Vec3 shift = p.image * period;
  const Vec3 d = sb.centre + shift - sa.centre;
  const double dist2 = d.squaredNorm();
  const double rsum = sa.radius + sb.radius;
  if (dist2 >= rsum * rsum) return false;
  const double dist = std::sqrt(dist2);
  const int A = store.sphere_clump[p.sphere_a], B = store.sphere_clump[p.sphere_b];
  const double mass_a = store.mass[A], mass_b = store.mass[B];
  const double msum = mass_a + mass_b;
  // 1/dist, 1/rsum and 1/msum from one division (coincident centres: dist taken as 1, n = z).
  const double dist_or_1 = dist > 0 ? dist : 1;
  const double inv_all = 1 / (dist_or_1 * rsum * msum);
  const Vec3 normal = dist > 0 ? Vec3(d * (inv_all * rsum * msum)) : Vec3::UnitZ();
  const double overlap = rsum - dist;
  point = sa.centre + normal * (sa.radius - 0.5 * overlap);
  const Vec3 arm_a = point - store.position[A];
  const Vec3 arm_b = point - (store.position[B] + shift);
  const Vec3& wa = store.angular_velocity[A];
  const Vec3& wb = store.angular_velocity[B];
  s.overlap = overlap;
  s.normal = normal;
  s.v_rel = (store.velocity[B] + wb.cross(arm_b)) - (store.velocity[A] + wa.cross(arm_a));
  s.omega_a = wa;
  s.omega_b = wb;
  s.arm_a = arm_a.norm();
  s.arm_b = arm_b.norm();
  s.radius_a = sa.radius;
  s.radius_b = sb.radius;
  s.r_eff = sa.radius * sb.radius * (inv_all * dist_or_1 * msum);
  s.m_eff = mass_a * mass_b * (inv_all * dist_or_1 * rsum);
  s.dt = dt;
  return true;
}

// The same for sphere-geometry pair p; arm_b is the contact point relative to the geometry.
inline bool GeometryContact(const particles::ParticleStore& store, const geometry::Geometry& g,
                            const collision::GeometryPair& p, const Vec3& period, double dt,
                            ContactState& s, Vec3& arm_a, Vec3& arm_b) {
  const particles::SpherePose& sa = store.sphere_world[p.sphere];
  const Vec3 shift = p.image * period;
  const Vec3 centre = sa.centre + shift;
  const geometry::SurfaceDistance sd = g.DistanceWorld(centre);
  if (sd.distance >= sa.radius) return false;
  const double overlap = sa.radius - sd.distance;
  const Vec3 normal = -sd.normal;  // from the sphere into the geometry
  const Vec3 point = centre + normal * (sa.radius - 0.5 * overlap);
  const int C = p.clump;
  arm_a = point - (store.position[C] + shift);
  arm_b = point - g.position;
  const Vec3& wa = store.angular_velocity[C];
  s.overlap = overlap;
  s.normal = normal;
  s.v_rel = g.SurfaceVelocity(point) - (store.velocity[C] + wa.cross(arm_a));
  s.omega_a = wa;
  s.omega_b = g.motion.spin;
  s.arm_a = arm_a.norm();
  s.arm_b = 0;
  s.radius_a = sa.radius;
  s.radius_b = 0;
  s.r_eff = sa.radius;
  s.m_eff = store.mass[C];
  s.dt = dt;
  return true;
}

}  // namespace

ForcePassStats ForcePass::Run(const particles::ParticleStore& store,
                              std::span<const geometry::Geometry> geometries,
                              const collision::NeighborList& list, double dt,
                              HistoryStore& sphere_history, HistoryStore& geometry_history,
                              SphereForces& sphere_forces, GeometryForces& geometry_forces,
                              ClumpShares* shares, const FrozenView* frozen) const {
  const auto& pairs = list.sphere_pairs();
  const auto& gpairs = list.geometry_pairs();
  // After a rebuild the pair indices mean other pairs: every result is written this pass, zero
  // for a pair not touching (in the threads' loop rather than a serial clear). Otherwise only
  // the results of pairs touching now or last step change. A rebuild of the geometry pairs
  // alone (every full or partial build does one too) keeps the sphere pairs.
  const std::int64_t sphere_generation = list.num_builds();
  const std::int64_t geometry_generation = list.num_geometry_builds();
  const bool fresh =
      sphere_generation != sphere_forces.generation || pairs.size() != sphere_forces.size();
  const bool gfresh =
      geometry_generation != geometry_forces.generation || gpairs.size() != geometry_forces.size();
  if (fresh) sphere_forces.Resize(pairs.size());
  if (gfresh) geometry_forces.Resize(gpairs.size());
  sphere_forces.period = list.Period();
  sphere_forces.has_extra = extra_torques_;
  if (extra_torques_) sphere_forces.extra.Reserve(pairs.size());
  // Room for every pair to start a contact in this pass.
  sphere_history.Prepare();
  geometry_history.Prepare();
  sphere_forces.generation = sphere_generation;
  geometry_forces.generation = geometry_generation;
  const Vec3 period = list.Period();
  std::int64_t n_contacts = 0, n_gcontacts = 0;
  double max_rel = 0;
  double narrow_s = 0, model_s = 0;
  using Clock = std::chrono::steady_clock;
  auto seconds = [](Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double>(b - a).count();
  };

  const auto& ranges = list.sphere_ranges();
  const auto& granges = list.geometry_ranges();
  const auto n_clumps = static_cast<std::int32_t>(store.NumClumps());
  // The first pair of range r whose side a is clump `c` or later. The pairs of a range run in
  // the order of side a's clump when the clump ids increase with the index, as they do unless
  // clumps were given ids out of order; the shares of the pairs are then only less even.
  auto split = [&](const collision::ClassRange& r, std::int32_t c) {
    const auto* at =
        std::partition_point(pairs.data() + r.begin, pairs.data() + r.end,
                             [&](const auto& p) { return store.sphere_clump[p.sphere_a] < c; });
    return static_cast<std::int32_t>(at - pairs.data());
  };
  auto gsplit = [&](const collision::ClassRange& r, std::int32_t c) {
    const auto* at = std::partition_point(gpairs.data() + r.begin, gpairs.data() + r.end,
                                          [&](const auto& p) { return p.clump < c; });
    return static_cast<std::int32_t>(at - gpairs.data());
  };

  const ClumpShares even;
  const ClumpShares& by = shares ? *shares : even;
  // Per sphere, whether its clump is held fixed (null: none is).
  const std::uint8_t* held =
      frozen != nullptr && !frozen->sphere.empty() ? frozen->sphere.data() : nullptr;
  const std::uint8_t* moves = held != nullptr ? frozen->geometry_moves.data() : nullptr;

#pragma omp parallel reduction(+ : n_contacts, n_gcontacts, narrow_s, model_s) \
    reduction(max : max_rel) if (pairs.size() + gpairs.size() > 8 * kBlock)
  {
    const auto start = Clock::now();
    Block blk;
    // Each thread takes the pairs whose side a is one of the clumps of its share, which it
    // also integrates, so the clumps' states, the pairs' history and their results stay in the
    // cache of the core that writes them. Its results go to a part of `results` of its own,
    // which starts where the pairs of the threads before it end; the places do not depend on
    // the timing.
    const int threads = omp_get_num_threads(), me = omp_get_thread_num();
    const std::int32_t c_lo = by.Begin(me, threads, n_clumps);
    const std::int32_t c_hi = by.Begin(me + 1, threads, n_clumps);
    std::uint32_t place = 0, gplace = 0;
    for (const auto& r : ranges) place += static_cast<std::uint32_t>(split(r, c_lo) - r.begin);
    for (const auto& r : granges) gplace += static_cast<std::uint32_t>(gsplit(r, c_lo) - r.begin);

    for (const auto& r : ranges) {
      const std::int32_t lo = split(r, c_lo);
      const std::int32_t hi = std::max(lo, split(r, c_hi));
      for (std::int32_t begin = lo; begin < hi; begin += kBlock) {
        const std::int32_t end = std::min(hi, begin + kBlock);
        const auto t0 = Clock::now();
        int n = 0;
        for (std::int32_t k = begin; k < end; ++k) {
          // Sphere b and its clump lie anywhere in the arrays (pairs run in the order of sphere
          // a): ask for them a few pairs ahead.
          if (k + kPrefetch < end) Prefetch(store, pairs[k + kPrefetch]);
          if (held && (held[pairs[k].sphere_a] & held[pairs[k].sphere_b])) {
            // Both held: no result, and the history stays as it is.
            sphere_forces.slot[k] = SphereForces::kNone;
            continue;
          }
          ContactState& s = blk.states[n];
          if (!SphereContact(store, pairs[k], period, dt, s, blk.point[n])) {
            // A pair not touching last step has no result already, unless the list is new.
            const bool was_touching = sphere_history.Active(k);
            if (was_touching) sphere_history.Reset(k);
            if (was_touching || fresh) sphere_forces.slot[k] = SphereForces::kNone;
            continue;
          }
          s.history = sphere_history.Activate(k);
          blk.index[n] = k;
          max_rel = std::max(max_rel, s.overlap / std::min(s.radius_a, s.radius_b));
          ++n;
        }
        const auto t1 = Clock::now();
        narrow_s += seconds(t0, t1);
        if (n == 0) continue;
        models_[r.pair_class]->Evaluate({blk.states.data(), static_cast<std::size_t>(n)},
                                        {blk.results.data(), static_cast<std::size_t>(n)});
        model_s += seconds(t1, Clock::now());
        for (int j = 0; j < n; ++j) {
          const int k = blk.index[j];
          const ContactResult& res = blk.results[j];
          sphere_forces.results[place + j] = {res.force, blk.point[j], res.rolling_a,
                                              res.rolling_b};
          if (extra_torques_) sphere_forces.extra[place + j] = {res.torque_a, res.torque_b};
          sphere_forces.slot[k] = place + j;
        }
        place += static_cast<std::uint32_t>(n);
        n_contacts += n;
      }
    }

    for (const auto& r : granges) {
      const std::int32_t lo = gsplit(r, c_lo);
      const std::int32_t hi = std::max(lo, gsplit(r, c_hi));
      for (std::int32_t begin = lo; begin < hi; begin += kBlock) {
        const std::int32_t end = std::min(hi, begin + kBlock);
        const auto t0 = Clock::now();
        int n = 0;
        for (std::int32_t k = begin; k < end; ++k) {
          const collision::GeometryPair& p = gpairs[k];
          if (held && held[p.sphere] && !moves[p.geometry]) {
            geometry_forces.slot[k] = GeometryForces::kNone;
            continue;
          }
          ContactState& s = blk.states[n];
          if (!GeometryContact(store, geometries[p.geometry], p, period, dt, s, blk.arm_a[n],
                               blk.arm_b[n])) {
            const bool was_touching = geometry_history.Active(k);
            if (was_touching) geometry_history.Reset(k);
            if (was_touching || gfresh) geometry_forces.slot[k] = GeometryForces::kNone;
            continue;
          }
          s.history = geometry_history.Activate(k);
          blk.index[n] = k;
          max_rel = std::max(max_rel, s.overlap / s.radius_a);
          ++n;
        }
        const auto t1 = Clock::now();
        narrow_s += seconds(t0, t1);
        if (n == 0) continue;
        models_[r.pair_class]->Evaluate({blk.states.data(), static_cast<std::size_t>(n)},
                                        {blk.results.data(), static_cast<std::size_t>(n)});
        model_s += seconds(t1, Clock::now());
        for (int j = 0; j < n; ++j) {
          const int k = blk.index[j];
          const Vec3& f = blk.results[j].force;
          const geometry::Geometry& g = geometries[gpairs[k].geometry];
          GeometryResult& out = geometry_forces.results[gplace + j];
          out.force = f;
          out.torque_a = blk.results[j].torque_a - blk.arm_a[j].cross(f);
          out.torque_b = blk.results[j].torque_b + blk.arm_b[j].cross(f);
          out.rolling_a = blk.results[j].rolling_a;
          // The particle receives -f at the contact point, which moves with the geometry
          // surface.
          out.power = -f.dot(g.SurfaceVelocity(g.position + blk.arm_b[j]));
          geometry_forces.slot[k] = gplace + j;
        }
        gplace += static_cast<std::uint32_t>(n);
        n_gcontacts += n;
      }
    }
    if (shares) shares->AddBusy(me, seconds(start, Clock::now()));
  }
  return {n_contacts, n_gcontacts, max_rel, narrow_s, model_s};
}

void ClumpShares::Rebalance(int threads, std::int32_t n) {
  const auto team = static_cast<std::size_t>(threads);
  const bool timed =
      bounds_.size() == team + 1 && bounds_.back() == n && busy_.size() == team &&
      std::all_of(busy_.begin(), busy_.end(), [](const Busy& b) { return b.seconds > 0; });
  if (!timed || threads < 2) {
    bounds_.resize(team + 1);
    for (int t = 0; t <= threads; ++t) bounds_[t] = EvenBegin(t, threads, n);
    busy_.assign(team, Busy{});
    return;
  }
  // Each thread's rate in clumps per second; the shares that would have taken equal times are
  // proportional to the rates. Half of the way there, and no share below a quarter of an even
  // one, so that one slow interval (the machine) cannot empty a thread.
  std::vector<double> rate(team);
  double sum = 0;
  for (std::size_t t = 0; t < team; ++t) {
    rate[t] = std::max(1, bounds_[t + 1] - bounds_[t]) / busy_[t].seconds;
    sum += rate[t];
  }
  std::vector<double> share(team);
  const double least = 0.25 * n / threads;
  double excess = 0, free = 0;
  for (std::size_t t = 0; t < team; ++t) {
    const double old = bounds_[t + 1] - bounds_[t];
    share[t] = 0.5 * old + 0.5 * n * rate[t] / sum;  // these add up to n
    if (share[t] < least) {
      excess += least - share[t];
      share[t] = least;
    } else {
      free += share[t];
    }
  }
  // What the smallest shares were raised by comes off the others, in proportion.
  double acc = 0;
  for (std::size_t t = 0; t < team; ++t) {
    if (share[t] > least && free > 0) share[t] -= excess * share[t] / free;
    acc += share[t];
    bounds_[t + 1] = static_cast<std::int32_t>(std::lround(acc));
  }
  bounds_[0] = 0;
  bounds_[team] = n;
  for (auto& b : busy_) b.seconds = 0;
}

double ForcePass::StoredEnergy(const particles::ParticleStore& store,
                               std::span<const geometry::Geometry> geometries,
                               const collision::NeighborList& list,
                               const HistoryStore& sphere_history,
                               const HistoryStore& geometry_history, double dt) const {
  // The contacts go to the models in blocks of kBlock: a bounded buffer (collecting a whole
  // class range first cost 170 bytes per contact at the peak).
  double sum = 0;
  std::vector<ContactState> states;
  states.reserve(kBlock);
  Vec3 point, arm_a, arm_b;
  const Vec3 period = list.Period();
  auto flush = [&](std::uint32_t cls) {
    if (!states.empty()) sum += models_[cls]->StoredEnergy(states);
    states.clear();
  };
  // A history set aside (clumps were removed since the list was built) mirrors no list.
  const bool sphere_mirrors = sphere_history.size() == list.sphere_pairs().size();
  for (const auto& r : list.sphere_ranges()) {
    if (!sphere_mirrors) break;
    for (std::int32_t k = r.begin; k < r.end; ++k) {
      if (!sphere_history.Active(k)) continue;
      ContactState s;
      if (!SphereContact(store, list.sphere_pairs()[k], period, dt, s, point)) continue;
      s.history = const_cast<double*>(sphere_history.Slots(k));
      states.push_back(s);
      if (states.size() == static_cast<std::size_t>(kBlock)) flush(r.pair_class);
    }
    flush(r.pair_class);
  }
  for (const auto& r : list.geometry_ranges()) {
    for (std::int32_t k = r.begin; k < r.end; ++k) {
      if (!geometry_history.Active(k)) continue;
      const auto& p = list.geometry_pairs()[k];
      ContactState s;
      if (!GeometryContact(store, geometries[p.geometry], p, period, dt, s, arm_a, arm_b)) continue;
      s.history = const_cast<double*>(geometry_history.Slots(k));
      states.push_back(s);
      if (states.size() == static_cast<std::size_t>(kBlock)) flush(r.pair_class);
    }
    flush(r.pair_class);
  }
  return sum;
}

}  // namespace seedbed::contact
