// Checkpoints: the complete state of a World in one HDF5 file, written atomically (a temporary
// file renamed over the old checkpoint only when complete), from which a run continues bit for
// bit: N steps give the same state as N/2 steps, a checkpoint, a restart and N/2 more.
//
// Stored: the clock (start time, step, dt), every clump (id, pose, velocity, angular momentum,
// mass properties, spheres), the prescribed motion of every geometry (commanded motion changes
// during a run), the contact history of every touching pair by key, the energy ledger, and the
// resolved config of the run, its seed and the seedbed version. A scenario adds its own state
// (sensor series, phase of a pass) through the `extra` callbacks, in the group /extra.
#pragma once

#include <functional>
#include <string>

#include "seedbed/dynamics/world.h"
#include "seedbed/io/h5.h"

namespace seedbed::io {

struct CheckpointInfo {
  std::string config_yaml;  // the resolved config of the run
  std::uint64_t seed = 0;
  std::string kind;  // which command wrote it ("run", "bed", "compact", ...)
  double dt = 0;     // the time step of the run [s] (read only; a checkpoint stores the world's)
};

void WriteCheckpoint(const std::string& path, const dynamics::World& world,
                     const CheckpointInfo& info,
                     const std::function<void(Group& extra)>& extra = {});

// Reads only the provenance (to rebuild the scene before loading the state).
CheckpointInfo ReadCheckpointInfo(const std::string& path);

struct LoadOptions {
  // Resume (all true): the clock, geometry motion and energy ledger continue, the time step must
  // be the same and the geometries must be the same. Starting a new run from a stored packing
  // (a settled bed): everything false; the world may have geometries after those of the file
  // (a roller, probes), whose names must then follow the file's.
  bool restore_clock = true;
  bool same_geometry = true;
  // Only the clumps (no geometry, no contact history): a packing to start another scene from.
  bool particles_only = false;
};

// Loads the state into `world`, which must be freshly built from the same config: no clumps
// yet, the same geometries by name, the same time step. Errors name the file and what differs.
void ReadCheckpoint(const std::string& path, dynamics::World& world,
                    const std::function<void(const Group& extra)>& extra = {},
                    const LoadOptions& options = {});

}  // namespace seedbed::io
