// World: the particles, the geometry and one time step (DESIGN, "the shape of one time step").
//
// Step():
//   1. geometry     kinematic bodies move to their prescribed position at t;
//   2. collision    if some sphere or geometry moved more than half the skin since the last
//                   build (or clumps were added/removed): Bullet broadphase -> neighbour list,
//                   contact history re-keyed;
//   3. contact      exact overlaps of every listed pair, contact models -> per-pair forces;
//   4. dynamics     per-clump sums in pair order, gravity, integration to t + dt;
// then the step counter advances. Sensors and output read the world between steps.
//
// Everything is deterministic: same input, same bits, for any number of OpenMP threads.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "seedbed/collision/broadphase.h"
#include "seedbed/collision/neighbor_list.h"
#include "seedbed/contact/force_pass.h"
#include "seedbed/contact/history_store.h"
#include "seedbed/contact/model.h"
#include "seedbed/dynamics/integrator.h"
#include "seedbed/geometry/geometry.h"
#include "seedbed/particles/particle_store.h"

namespace seedbed::dynamics {

// The contact laws of a run: interaction class per material pair and one model per class.
struct ContactSetup {
  std::vector<contact::Material> materials;
  collision::PairClassTable classes;
  std::vector<const contact::ContactModel*> models;  // per class, not owned
  std::vector<std::string> class_names;              // "soil-soil", for messages
  int HistoryStride() const;
};

struct WorldOptions {
  double dt = 0;                // time step [s]
  Vec3 gravity{0, 0, -9.81};    // [m/s^2]
  double skin = 0.0015;         // neighbour-list skin [m]
  double proxy_slack = 0.0015;  // extra margin of the broadphase boxes [m]
  collision::BroadphaseAlgorithm broadphase = collision::BroadphaseAlgorithm::kDynamicTree;
  collision::Aabb domain;            // [m]; clumps whose centre leaves it are handled by on_exit
  collision::PeriodicAxis periodic;  // at most one periodic axis
  enum class OnExit { kRemove, kError } on_exit = OnExit::kRemove;
  // When a rebuild is due and at most a quarter of the clumps have moved a quarter of the skin,
  // rebuild only their pairs (NeighborList::BuildPartial: the same forces, bit for bit, for
  // less work).
  bool partial_rebuild = true;
};

// Wall-clock seconds per stage, summed over steps (forces and narrowphase are thread-seconds
// inside the force pass, scaled to wall time by the pass's own wall time).
struct StageTimes {
  double broadphase = 0;   // neighbour-list rebuilds (Bullet broadphase + pair expansion)
  double narrowphase = 0;  // exact overlaps and contact kinematics
  double forces = 0;       // contact models
  double accumulate = 0;   // per-clump force sums and geometry sensors
  double integrate = 0;    // time integration and sphere positions
  double Total() const { return broadphase + narrowphase + forces + accumulate + integrate; }
};

struct Energies {
  double kinetic_translational = 0;  // [J]
  double kinetic_rotational = 0;     // [J]
  double potential = 0;              // gravitational, relative to the origin [J]
  double geometry_work = 0;          // work done on the particles by geometry since t0 [J]
  // Energy taken up by the contacts since t0 (stored in deformed contacts plus dissipated by
  // damping, friction and plasticity): geometry_work - change of kinetic and potential energy.
  double contact_absorbed = 0;
  double contact_stored = 0;  // elastic energy in the contacts now (ContactModel::StoredEnergy)
  // Dissipated since t0: contact_absorbed - (contact_stored - stored at t0). NaN if a contact
  // model cannot report its stored energy.
  double dissipated = 0;
  double Mechanical() const { return kinetic_translational + kinetic_rotational + potential; }
};

class World {
 public:
  // Throws seedbed::Error for invalid options (dt <= 0, skin <= 0, empty domain...).
  World(const WorldOptions& options, ContactSetup setup);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  int AddClump(const particles::ClumpSpec& spec);
  // Removes clumps for which remove(index) is true; their contacts end.
  void RemoveClumps(const std::function<bool(int)>& remove);
  int AddGeometry(geometry::Geometry g);

  // Holds clumps fixed: frozen[i] != 0 for each clump that is to stay where it is, at rest, from
  // the next step on (one entry per clump; empty: none). Newly frozen clumps lose their
  // velocity and spin. A pair of two frozen clumps, or of a frozen clump and resting geometry,
  // is not evaluated and keeps its history (contact::FrozenView), so a clump released later
  // carries on from the contacts it had; a frozen clump still pushes on free clumps and on
  // moving geometry. This is how a scenario confines the work of a step to where something
  // happens (scenario::ActiveZone). The set is not part of a checkpoint: the scenario sets it
  // again. Added clumps are free; removed ones take their flag with them.
  void SetFrozen(std::span<const std::uint8_t> frozen);
  const std::vector<std::uint8_t>& frozen() const { return frozen_; }
  std::int64_t num_frozen() const { return num_frozen_; }
  int FindGeometry(const std::string& name) const;  // -1 if absent

  // Sets the time step; only before the first step (InternalError after it).
  void SetTimeStep(double dt);
  // A new time step from the next step on, in the middle of a run: the clock is rebased so that
  // time() is continuous and step() keeps counting. The integrator needs only (x, v, L), and the
  // contact history is stored per contact in lengths, not in steps, so nothing else changes.
  void ChangeTimeStep(double dt);

  void Step();
  // `steps` steps, calling after_step (if given) after each.
  void Run(std::int64_t steps, const std::function<void(World&)>& after_step = {});

  double time() const { return start_time_ + static_cast<double>(step_) * options_.dt; }
  std::int64_t step() const { return step_; }
  double dt() const { return options_.dt; }
  const WorldOptions& options() const { return options_; }
  const ContactSetup& contact_setup() const { return setup_; }

  particles::ParticleStore& store() { return store_; }
  const particles::ParticleStore& store() const { return store_; }
  std::vector<geometry::Geometry>& geometries() { return geometries_; }
  const std::vector<geometry::Geometry>& geometries() const { return geometries_; }

  Energies ComputeEnergies() const;
  // 1 for each clump the resting geometry (no velocity, no spin) carries through the contacts of
  // the last step: it touches resting geometry, or a chain of touching clumps leads to one that
  // does, and neither it nor a clump of the chain touches moving geometry. 0 for clods in the
  // air and for clods a moving body carries (stuck to a spinning roller).
  std::vector<char> SupportedClumps() const;
  const StageTimes& stage_times() const { return times_; }
  void ResetStageTimes() { times_ = StageTimes{}; }
  const contact::ForcePassStats& last_stats() const { return stats_; }
  const collision::NeighborList& neighbor_list() const { return list_; }
  collision::Broadphase& broadphase() { return *broadphase_; }
  std::int64_t num_removed() const { return num_removed_; }

  // State for checkpoints.
  contact::HistoryStore& sphere_history() { return sphere_history_; }
  contact::HistoryStore& geometry_history() { return geometry_history_; }
  // Sets the clock and the energy bookkeeping (after a restart).
  void RestoreClock(double start_time, std::int64_t step);
  double start_time() const { return start_time_; }
  struct EnergyLedger {
    bool started = false;
    double initial_mechanical = 0;  // [J] at the first step
    double initial_stored = 0;      // [J] elastic energy in the contacts at the first step
    double geometry_work = 0;       // [J]
  };
  const EnergyLedger& energy_ledger() const { return ledger_; }
  void RestoreEnergyLedger(const EnergyLedger& ledger) { ledger_ = ledger; }
  // Forces a neighbour-list rebuild before the next step (needed after moving clumps by hand).
  void InvalidateNeighborList() { topology_changed_ = true; }
  // Moves kinematic geometry to time t (done at the start of every step).
  void UpdateGeometry(double t);

 private:
  void Rebuild(collision::NeighborList::Rebuild kind);
  // Clumps with a sphere more than a quarter of the skin from its neighbour-list reference (all
  // of them before the first build), ascending: those a partial rebuild re-references.
  std::vector<int> MovedClumps() const;
  void HandleExits();

  WorldOptions options_;
  ContactSetup setup_;
  particles::ParticleStore store_;
  std::vector<geometry::Geometry> geometries_;
  std::unique_ptr<collision::Broadphase> broadphase_;
  collision::NeighborList list_;
  contact::HistoryStore sphere_history_;
  contact::HistoryStore geometry_history_;
  contact::ForcePass force_pass_;
  contact::SphereForces sphere_forces_;
  contact::GeometryForces geometry_forces_;
  PairRuns pair_runs_;  // which pairs each thread sums (AdvanceClumps)
  // Which clumps each thread takes in the force pass and the dynamics stage; rebalanced from
  // the threads' times at each rebuild of the sphere pairs.
  contact::ClumpShares shares_;
  contact::ForcePassStats stats_;
  StageTimes times_;
  EnergyLedger ledger_;
  double start_time_ = 0;
  std::int64_t step_ = 0;
  std::int64_t num_removed_ = 0;
  bool topology_changed_ = true;
  bool spheres_moved_ = true;                 // computed while integrating, used by the next step
  std::vector<std::uint8_t> frozen_;          // per clump (SetFrozen); empty: none
  std::vector<std::uint8_t> sphere_frozen_;   // per sphere, from frozen_
  std::vector<std::uint8_t> geometry_moves_;  // per geometry, at this step
  std::int64_t num_frozen_ = 0;
};

}  // namespace seedbed::dynamics
