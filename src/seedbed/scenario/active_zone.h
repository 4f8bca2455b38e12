// The active zone of a compaction run: the soil moves only where the roller, and then the
// probes, are at work; elsewhere the clumps are held fixed (dynamics::World::SetFrozen).
//
//   active_zone:
//     enabled: true
//     roller_behind_m: 0.5   # free soil from this far behind the roller's axis ...
//     roller_ahead_m: 0.8    # ... to this far ahead of it, during the pass and the settle time
//     probe_reach_m: 0.1     # during the probe phase: free soil within this distance of a probe
//
// The zone runs along the travel (x) over the whole width and depth. A clump whose centre lies
// outside it stays where it is, at rest, with its contacts as they were; its pairs with free
// clumps and with the roller and probes act as usual, so the free soil leans on it as on the
// soil it is. The bed ahead of the roller has settled, and behind it the soil comes to rest
// once the roller has passed, so the zone changes Fn0 and SC only through what still moves at
// its edges; docs/convergence.md ("The active zone") measures how much against passes without
// it. The zone is set again at every step from the roller's and probes' positions and the
// clumps' own, so a resumed run continues bit for bit.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "seedbed/core/config.h"
#include "seedbed/dynamics/world.h"

namespace seedbed::scenario {

struct ActiveZoneOptions {
  bool enabled = false;
  double roller_ahead = 0.8;   // [m]
  double roller_behind = 0.5;  // [m]
  double probe_reach = 0.1;    // [m]
  // Reads the `active_zone` section of the config root (absent: disabled).
  static ActiveZoneOptions FromConfig(const Config& root);
  // Fails unless the zone holds the roller (radius R) and the probes (radius r) with soil
  // around them: a frozen clump under a moving tool would be pushed through.
  void Check(double roller_radius, double probe_radius) const;
};

// Holds the clumps of `world` whose centre x lies in none of the closed intervals [lo, hi] and
// frees the others; counts the free clumps for the report. An empty list frees every clump.
class ActiveZone {
 public:
  void Apply(dynamics::World& world, std::span<const std::array<double, 2>> intervals);
  // Mean fraction of the clumps that were free over the calls since the last Reset.
  double MeanFreeFraction() const { return calls_ > 0 ? free_sum_ / calls_ : 1.0; }
  void Reset() { free_sum_ = 0, calls_ = 0; }

 private:
  std::vector<std::uint8_t> flags_;
  double free_sum_ = 0;
  std::int64_t calls_ = 0;
};

}  // namespace seedbed::scenario
