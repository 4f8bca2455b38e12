// Scene: a World assembled from a config file. This is the one place that turns the YAML keys
// of a run into engine objects, so every subcommand (run, bed, compact, sweep, control) shares
// the same sections and validation:
//
//   seed: 1                                   # every random choice derives from it
//   domain:   {min: [x, y, z], max: [x, y, z], periodic: y, on_exit: remove}
//   gravity:  [0, 0, -9.81]
//   time_step: {rayleigh_fraction: 0.2, steps_per_contact: 20}   # or {dt: 5.0e-5}
//   collision: {skin: 0.0015, broadphase: dynamic_tree}
//   materials: {...}   contact: {...}         # contact/interaction_table.h
//   templates: {file: my_clods.yaml}          # default: the five built-in fragment-soil clods
//   particles: {material: soil, import: {...}, generate: {...}}
//   geometry: [{name: floor, type: plane, ...}, ...]
//
// docs/config.md lists every key with its unit and default. Errors name the key.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "seedbed/contact/interaction_table.h"
#include "seedbed/core/config.h"
#include "seedbed/dynamics/world.h"
#include "seedbed/particles/clump_template.h"
#include "seedbed/particles/mass_properties.h"
#include "seedbed/particles/size_distribution.h"

namespace seedbed::scenario {

// The time step and the limits it was checked against.
struct TimeStepReport {
  double dt = 0;             // [s]
  double rayleigh_time = 0;  // smallest Rayleigh time over particle materials [s]
  std::string rayleigh_material;
  double rayleigh_radius = 0;   // radius of the smallest sphere of that material [m]
  double contact_duration = 0;  // shortest estimated contact time at the reference speed [s]
  std::string contact_pair;     // the material pair it belongs to
  double reference_speed = 0;   // [m/s]
  double RayleighFraction() const { return dt / rayleigh_time; }
  double StepsPerContact() const { return contact_duration / dt; }
  std::string Describe() const;
};

// Bounds on the time step: refused above these, recommended by default.
inline constexpr double kMaxRayleighFraction = 1.0;
inline constexpr double kMinStepsPerContact = 10.0;
inline constexpr double kDefaultRayleighFraction = 0.2;
inline constexpr double kDefaultStepsPerContact = 20.0;

class Scene {
 public:
  // What to build: everything (a new run), or everything but the particles (a restart, or a
  // scenario that places its own particles).
  enum class Particles { kFromConfig, kNone };

  // Reads the sections above from `root`. The time step is checked once particles exist (see
  // FinishSetup); with Particles::kNone the caller adds clumps and then calls FinishSetup().
  static std::unique_ptr<Scene> FromConfig(const Config& root,
                                           Particles particles = Particles::kFromConfig);
  ~Scene();

  // Checks the time step against the particles now in the world (throws Error above the stable
  // limit) and records the report. Called by FromConfig when it builds the particles. With
  // keep_time_step (a run resumed from its checkpoint) the world's time step stays what the run
  // started with, which was checked then (a bed derives it from its first batch of clods).
  void FinishSetup(bool keep_time_step = false);

  // The time step rule (time_step.rayleigh_fraction and steps_per_contact; a fixed
  // time_step.dt is kept) re-applied for a phase of the run whose contacts of interest are at
  // `reference_speed` [m/s] instead of time_step.reference_speed_mps, and kept within the stable
  // limit (kMinStepsPerContact steps per contact) at `fastest_speed`, the fastest clump's: the
  // world continues with the new step (World::ChangeTimeStep). Returns the new step's report.
  TimeStepReport ChangeReferenceSpeed(double reference_speed, double fastest_speed);

  dynamics::World& world() { return *world_; }
  const dynamics::World& world() const { return *world_; }
  const contact::InteractionTable& table() const { return *table_; }
  const Config& config() const { return config_; }
  std::uint64_t seed() const { return seed_; }
  const TimeStepReport& time_step() const { return time_step_; }

  // Templates in their principal frames at scale 1 (their mass properties are integrated on
  // first use: a packing of plain spheres never needs them).
  const std::vector<particles::PreparedTemplate>& templates() const;
  int TemplateIndex(const std::string& name) const;
  // The prepared templates if any clump uses them, else none.
  const std::vector<particles::PreparedTemplate>& used_templates() const { return templates_; }
  // A clump of template `t` at scale `s` of material `material` (density from the material).
  particles::ClumpSpec MakeClump(int t, double s, int material, const Vec3& position,
                                 const Quat& orientation) const;
  int particle_material() const { return particle_material_; }

 private:
  Scene() = default;
  void ReadGeometry(const Config& list);
  void ReadParticles(const Config& node);
  void ImportParticles(const Config& node);
  void GenerateParticles(const Config& node);
  // The Rayleigh time and the shortest contact time at `reference_speed` over the particles and
  // geometry now in the world (dt: the world's current step).
  TimeStepReport TimeStepLimits(double reference_speed) const;
  double RuleTimeStep(const TimeStepReport& limits) const;

  Config config_ = Config::Empty();
  std::uint64_t seed_ = 1;
  std::unique_ptr<contact::InteractionTable> table_;
  std::unique_ptr<dynamics::World> world_;
  std::vector<particles::ClumpTemplate> raw_templates_;
  mutable std::vector<particles::PreparedTemplate> templates_;
  int particle_material_ = 0;
  double requested_dt_ = 0;  // 0: derive from the limits
  double rayleigh_fraction_ = kDefaultRayleighFraction;
  double steps_per_contact_ = kDefaultStepsPerContact;
  double reference_speed_ = 1.0;
  TimeStepReport time_step_;
};

// Rayleigh time of a sphere of radius r [m] of a material (SPEC section 3):
// T_R = pi r sqrt(rho / G) / (0.1631 nu + 0.8766).
double RayleighTime(const contact::Material& m, double radius);

// The pose of a geometry's local frame whose z axis points along `axis` (unit).
Quat OrientationFromAxis(const Vec3& axis);

}  // namespace seedbed::scenario
