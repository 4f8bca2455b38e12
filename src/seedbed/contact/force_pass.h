// The force pass: for every pair of the neighbour list, the exact sphere-sphere or
// sphere-geometry overlap, and for the touching ones the contact model's force.
//
// Work is split into fixed blocks of pairs; each block gathers its touching contacts into a
// ContactState buffer, calls the class's model once, and writes the per-pair results (force on
// b, torque on a about its centre of mass, torque on b, the rolling resistance on a and b) into
// arrays indexed by pair. Nothing is summed here: the per-clump sums happen afterwards in pair
// order, so results are the same bits for any number of threads.
//
// A pair that is not touching has its history reset and its results zeroed (once, when it
// separates; after a neighbour-list rebuild all results start at zero).
#pragma once

#include <span>
#include <vector>

#include "seedbed/collision/neighbor_list.h"
#include "seedbed/contact/history_store.h"
#include "seedbed/contact/model.h"
#include "seedbed/geometry/geometry.h"
#include "seedbed/particles/particle_store.h"

namespace seedbed::contact {

// Results per pair.
struct PairForces {
  std::vector<Vec3> force;     // on side b (sphere pair) or on the geometry [N]
  std::vector<Vec3> torque_a;  // on the clump of side a / the sphere's clump, about its COM [N m]
  std::vector<Vec3> torque_b;  // on the clump of side b / on the geometry about its position
  std::vector<double> rolling_a;  // rolling resistance on side a / the sphere's clump [N m]
  std::vector<double> rolling_b;  // on side b (sphere pairs only; geometry is not turned by it)
  std::vector<double> power;      // geometry pairs: power the geometry delivers to the particle [W]
  std::int64_t generation = -1;   // the neighbour-list build these results belong to
  // n entries, their values undefined until the next ForcePass::Run writes them all.
  void Resize(std::size_t n, bool with_power);
};

struct ForcePassStats {
  std::int64_t sphere_contacts = 0;
  std::int64_t geometry_contacts = 0;
  double max_relative_overlap = 0;  // max over contacts of overlap / sphere radius
  double narrowphase_s = 0;         // thread-seconds spent on overlaps and contact kinematics
  double model_s = 0;               // thread-seconds spent in ContactModel::Evaluate
};

class ForcePass {
 public:
  // `models[c]` evaluates interaction class c.
  explicit ForcePass(std::vector<const ContactModel*> models) : models_(std::move(models)) {}

  ForcePassStats Run(const particles::ParticleStore& store,
                     std::span<const geometry::Geometry> geometries,
                     const collision::NeighborList& list, double dt, HistoryStore& sphere_history,
                     HistoryStore& geometry_history, PairForces& sphere_forces,
                     PairForces& geometry_forces) const;

  // Elastic energy stored in the touching contacts of the last Run [J] (ContactModel::
  // StoredEnergy; NaN if a model cannot tell).
  double StoredEnergy(const particles::ParticleStore& store,
                      std::span<const geometry::Geometry> geometries,
                      const collision::NeighborList& list, const HistoryStore& sphere_history,
                      const HistoryStore& geometry_history, double dt) const;

  static constexpr int kBlock = 128;

 private:
  std::vector<const ContactModel*> models_;
};

}  // namespace seedbed::contact
