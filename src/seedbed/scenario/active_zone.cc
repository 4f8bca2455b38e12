#include "seedbed/scenario/active_zone.h"

#include "seedbed/core/error.h"

namespace seedbed::scenario {

ActiveZoneOptions ActiveZoneOptions::FromConfig(const Config& root) {
  ActiveZoneOptions o;
  if (!root.Has("active_zone")) return o;
  Config c = root.Child("active_zone");
  // Every key is read, so that `--set active_zone.enabled=false` turns off a configured zone.
  o.enabled = c.Get<bool>("enabled", true);
  o.roller_ahead = c.Positive("roller_ahead_m", o.roller_ahead);
  o.roller_behind = c.Positive("roller_behind_m", o.roller_behind);
  o.probe_reach = c.Positive("probe_reach_m", o.probe_reach);
  return o;
}

void ActiveZoneOptions::Check(double roller_radius, double probe_radius) const {
  if (!enabled) return;
  // The roller's contact arc reaches R ahead of and behind its axis; a few clods beyond it.
  const double need = roller_radius + 0.05;
  if (roller_ahead < need || roller_behind < need) {
    Fail("active_zone: roller_ahead_m = ", roller_ahead, " m and roller_behind_m = ", roller_behind,
         " m must both be at least the roller radius + 0.05 m (", need,
         " m): the soil the roller touches must be free");
  }
  const double need_probe = probe_radius + 0.02;
  if (probe_reach < need_probe) {
    Fail("active_zone: probe_reach_m = ", probe_reach,
         " m must be at least the probe radius + 0.02 m (", need_probe, " m)");
  }
}

void ActiveZone::Apply(dynamics::World& world, std::span<const std::array<double, 2>> intervals) {
  const particles::ParticleStore& store = world.store();
  const std::size_t n = store.NumClumps();
  flags_.resize(n);
  std::size_t free = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = store.position[i].x();
    bool in = intervals.empty();
    for (const auto& iv : intervals) in |= x >= iv[0] && x <= iv[1];
    flags_[i] = in ? 0 : 1;
    free += in ? 1 : 0;
  }
  world.SetFrozen(flags_);
  free_sum_ += n > 0 ? static_cast<double>(free) / static_cast<double>(n) : 1.0;
  ++calls_;
}

}  // namespace seedbed::scenario
