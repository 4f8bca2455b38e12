// The plant interface of the closed-loop experiments: what the controller's world looks like
// from the loop (DESIGN decision 7). Two plants implement it: the surrogate (plants/
// surrogate_plant.h: fitted response surfaces plus seeded field disturbances) and the DEM plant
// (the roller in the DEM seedbed).
//
// Protocol (the closed loop, closed_loop.h, is the only caller):
//   1. Start(setup) once.
//   2. Advance(from, to) once per controller sample, N times, N = ceil(track / (v dt)). During
//      the k-th call the roller travels v * dt along the track and its bottom moves linearly in
//      height from `from` to `to`; the call returns the measured force at the end of the
//      interval, time t_k = k dt. `from` of call k equals `to` of call k - 1 (the first `from` is
//      setup.initial_roller_height_mm).
//   3. Compactness_kPa(positions) once, after the last Advance, with the positions given in
//      setup.reading_positions_m (a plant that measures during the run places its probes there).
//   Checkpoints (SPEC section 6): between two Advance calls the loop may ask a plant that
//   CanCheckpoint() to WriteCheckpoint(path, extra); a later process calls Resume(setup, path)
//   instead of Start and continues with the next Advance, to the bit.
//
// Heights: the roller-bottom height above the nominal soil surface [mm], positive up; -height is
// the nominal compaction depth h of SPEC section 4. "Nominal soil surface" is the undisturbed
// mean surface of the bed the machine rides on (the DEM plant: the initial settled bed surface
// as the scenario defines it; the surrogate: the datum its ground profile is measured from).
//
// Implementing a plant (for example the DEM plant):
//   - derive from Plant, read your options in a factory `std::unique_ptr<Plant>(const Config&)`
//     (the `plant.<type>:` mapping; unknown keys are rejected after the run is set up) and add
//     it to the registry in plants/builtin_plants.cc (one line);
//   - Start: build or load the bed for a track of setup.track_length_m at setup.speed_mps, and
//     place the roller at setup.initial_roller_height_mm at the start of the track; draw every
//     random number from setup.seed;
//   - Advance: move the roller (kinematically: forward speed, rotation, height ramp) through one
//     sample period, run the physics, and return force_N = the vertical force on the roller as
//     the machine's sensors would give it (sum of both sensors, scaled to the 1100 mm roller),
//     and travel_m; fill the ground-truth fields you know, leave the rest NaN;
//   - Compactness_kPa: probe the compacted bed at the given track positions (SPEC section 4
//     probes) and return SC in kPa, one value per position, in order.
// Errors: throw seedbed::Error for bad input (a setup the plant cannot run), InternalError for
// broken invariants. A plant need not be copyable or thread-safe; one instance serves one run.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "experiments/control/controller.h"

namespace seedbed {
class Config;
}
namespace seedbed::io {
class Group;
}

namespace seedbed::experiments {

struct PlantSetup {
  double speed_mps = 1.0;                 // forward speed along the track [m/s], > 0
  double track_length_m = 100.0;          // distance travelled in the run [m], > 0
  double sample_period_s = 0.025;         // dt between Advance calls [s], > 0
  double initial_roller_height_mm = 0.0;  // roller-bottom height at t = 0 [mm]
  std::uint64_t seed = 1;                 // run seed
  // Where Compactness_kPa will be asked for SC after the pass [m from the start of the track].
  std::vector<double> reading_positions_m;
};

struct PlantSample {
  double force_N = kNaN;   // measured vertical compact force at the end of the interval [N]
  double travel_m = kNaN;  // roller position along the track at the end of the interval [m]
  // Ground truth, NaN when the plant does not know it:
  double true_force_N = kNaN;     // the force without sensor noise or spikes [N]
  double depth_mm = kNaN;         // roller depth below the local soil surface [mm]
  double compactness_kPa = kNaN;  // SC of the soil compacted at travel_m [kPa]
};

class Plant {
 public:
  virtual ~Plant() = default;
  // The registry name ("surrogate", "dem").
  virtual std::string Name() const = 0;
  virtual void Start(const PlantSetup& setup) = 0;
  virtual PlantSample Advance(double height_from_mm, double height_to_mm) = 0;
  // SC [kPa] at each position [m from the start of the track], after the pass.
  virtual std::vector<double> Compactness_kPa(const std::vector<double>& positions_m) = 0;
  // Facts worth storing with the run (bed file, particle count, fitted surface...), as text.
  virtual std::vector<std::pair<std::string, std::string>> Info() const { return {}; }

  // Checkpoints. WriteCheckpoint writes one HDF5 file at `path` atomically (an earlier file
  // survives a failure): the plant's state, and whatever `extra` writes into the file's group
  // /extra (the loop keeps its own state in /extra/control; the plant must not use that name).
  // Resume restores a plant that has not been started from such a file and continues after
  // the last Advance before it was written; `setup` must be the one given to Start. The
  // defaults throw seedbed::Error: the plant cannot be checkpointed.
  virtual bool CanCheckpoint() const { return false; }
  virtual void WriteCheckpoint(const std::string& path,
                               const std::function<void(io::Group&)>& extra) const;
  virtual void Resume(const PlantSetup& setup, const std::string& path);
};

using PlantFactory = std::function<std::unique_ptr<Plant>(const Config& node)>;

class PlantRegistry {
 public:
  // Throws InternalError on a duplicate name.
  void Add(const std::string& name, PlantFactory factory);
  bool Has(const std::string& name) const { return factories_.count(name) > 0; }
  std::vector<std::string> Names() const;
  // The plant a `plant:` mapping names: `type` (default "surrogate") and its options under
  // `<type>:`. An unknown type throws seedbed::Error listing the known plants.
  std::unique_ptr<Plant> Make(const Config& plant_node) const;

 private:
  std::map<std::string, PlantFactory> factories_;
};

// Every plant built into seedbed (plants/builtin_plants.cc).
void RegisterBuiltinPlants(PlantRegistry& registry);
const PlantRegistry& BuiltinPlants();

}  // namespace seedbed::experiments
