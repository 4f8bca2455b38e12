// The force pass: for every pair of the neighbour list, the exact sphere-sphere or
// sphere-geometry overlap, and for the touching ones the contact model's force.
//
// Work is split into fixed blocks of pairs; each block gathers its touching contacts into a
// ContactState buffer, calls the class's model once, and writes the results of its touching
// pairs (sphere pairs: the force on b, the contact point and the rolling resistance on a and b;
// geometry pairs: also the torques and the power), recording each pair's place. Each thread
// takes the pairs whose side a is one of the clumps it integrates (ClumpShares) and puts their
// results in a part of the results of its own. Nothing is summed here: the per-clump sums
// happen afterwards in pair order, so results are the same bits for any number of threads.
//
// A pair that is not touching has its history reset and no result (marked once, when it
// separates; after a neighbour-list rebuild every pair is marked).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "seedbed/collision/neighbor_list.h"
#include "seedbed/contact/history_store.h"
#include "seedbed/contact/model.h"
#include "seedbed/core/lazy_array.h"
#include "seedbed/geometry/geometry.h"
#include "seedbed/particles/particle_store.h"

namespace seedbed::contact {

// The result of one touching sphere pair (64 bytes): the force on b, where it acts, and the
// rolling resistance. The lever-arm torques, (point - x_a) x (-force) on a and
// (point - x_b) x force on b, are formed where the forces are summed, from the clumps'
// positions, which do not change in between (two torques would take 48 bytes per contact).
struct SphereResult {
  Vec3 force;        // on side b [N]
  Vec3 point;        // contact point, in side a's image [m]
  double rolling_a;  // rolling resistance on side a [N m]
  double rolling_b;  // on side b
};
static_assert(sizeof(SphereResult) == 64);

// The torques a model reports besides the lever arms (ContactResult::torque_a, torque_b), kept
// only when one of the models can report them (ContactModel::ReportsTorques).
struct ExtraTorques {
  Vec3 a;  // on the clump of side a [N m]
  Vec3 b;  // on the clump of side b
};

// The result of one touching sphere-geometry pair.
struct GeometryResult {
  Vec3 force;        // on the geometry [N]
  Vec3 torque_a;     // on the sphere's clump, about its COM [N m]
  Vec3 torque_b;     // on the geometry about its position
  double rolling_a;  // rolling resistance on the sphere's clump [N m]
  double power;      // power the geometry delivers to the particle [W]
};

// Results of the pairs of one list, kept for the touching pairs only (a third of the pairs of a
// settled bed): slot[k] is the place of pair k's result, or kNone when it is not touching. The
// places depend on the threads, the values never do, and readers go by pair index, so sums in
// pair order are the same bits.
template <class Result>
struct PairResults {
  static constexpr std::uint32_t kNone = 0xffffffffu;
  std::vector<std::uint32_t> slot;
  // Room for every pair; each thread of the pass fills its own part from the front, so only the
  // touching pairs' share of it is ever resident.
  LazyArray<Result> results;
  std::size_t size() const { return slot.size(); }
  const Result* Of(std::size_t k) const { return slot[k] == kNone ? nullptr : &results[slot[k]]; }
  std::int64_t generation = -1;  // the neighbour-list build these results belong to
  // n pairs, their slots undefined until the next ForcePass::Run writes them all.
  void Resize(std::size_t n) {
    slot.resize(n);
    results.Reserve(n);
  }
};

struct SphereForces : PairResults<SphereResult> {
  Vec3 period = Vec3::Zero();  // the list's: side b's lever arm is point - (x_b + image * period)
  // At the places of `results`, when `has_extra` (the models of the last pass can report
  // torques besides the lever arms); else never touched.
  LazyArray<ExtraTorques> extra;
  bool has_extra = false;
  const ExtraTorques* ExtraOf(std::size_t k) const {
    return has_extra && slot[k] != kNone ? &extra[slot[k]] : nullptr;
  }
};

using GeometryForces = PairResults<GeometryResult>;

// How the clumps are shared among the threads of the force pass and of the dynamics stage
// (dynamics::AdvanceClumps): thread t of a team of T takes the clumps [Begin(t), Begin(t + 1))
// and, in the force pass, the pairs whose side a (of a geometry pair: whose clump) is one of
// them, so that a clump's state, its pairs' history and their results are written and read on
// one core. The shares are even until Rebalance has timed the threads, and then follow each
// thread's measured speed: a thread slowed by the machine, or given the denser part of the bed,
// hands clumps on. Results never depend on the shares.
class ClumpShares {
 public:
  // The first clump of thread t's share in a team of `threads` over n clumps.
  std::int32_t Begin(int t, int threads, std::int32_t n) const {
    if (bounds_.size() == static_cast<std::size_t>(threads) + 1 && bounds_.back() == n) {
      return bounds_[t];
    }
    return EvenBegin(t, threads, n);
  }
  // The same with even shares.
  static std::int32_t EvenBegin(int t, int threads, std::int32_t n) {
    return static_cast<std::int32_t>(std::int64_t{n} * t / threads);
  }
  // Seconds of work thread t did on its share (called by each thread for itself).
  void AddBusy(int t, double seconds) {
    if (static_cast<std::size_t>(t) < busy_.size()) busy_[t].seconds += seconds;
  }
  // Moves the shares half-way to those that would have made the threads' times since the last
  // call equal. A team of another size, or another number of clumps, starts from even shares.
  void Rebalance(int threads, std::int32_t n);

 private:
  struct alignas(64) Busy {
    double seconds = 0;
  };
  std::vector<std::int32_t> bounds_;  // threads + 1 entries, from 0 to n
  std::vector<Busy> busy_;            // per thread, since the last Rebalance
};

// Clumps held fixed (dynamics::World::SetFrozen). A pair of two frozen clumps, or of a frozen
// clump and resting geometry, is not evaluated: it has no result, and its history is kept as it
// is (nothing moves, so the contact is what it was), to carry on when a side is released. A
// frozen clump's pairs with a free clump or with moving geometry are evaluated as usual.
struct FrozenView {
  std::span<const std::uint8_t> sphere;          // per sphere: its clump is frozen; empty: none
  std::span<const std::uint8_t> geometry_moves;  // per geometry: it moves or spins
};

struct ForcePassStats {
  std::int64_t sphere_contacts = 0;  // evaluated (pairs of frozen clumps are not)
  std::int64_t geometry_contacts = 0;
  double max_relative_overlap = 0;  // max over contacts of overlap / sphere radius
  double narrowphase_s = 0;         // thread-seconds spent on overlaps and contact kinematics
  double model_s = 0;               // thread-seconds spent in ContactModel::Evaluate
};

class ForcePass {
 public:
  // `models[c]` evaluates interaction class c.
  explicit ForcePass(std::vector<const ContactModel*> models);

  // With `shares`, the threads take the clumps' pairs by those shares and report their time
  // to it; without, even shares. With `frozen`, the pairs it names are skipped (FrozenView).
  ForcePassStats Run(const particles::ParticleStore& store,
                     std::span<const geometry::Geometry> geometries,
                     const collision::NeighborList& list, double dt, HistoryStore& sphere_history,
                     HistoryStore& geometry_history, SphereForces& sphere_forces,
                     GeometryForces& geometry_forces, ClumpShares* shares = nullptr,
                     const FrozenView* frozen = nullptr) const;

  // Elastic energy stored in the touching contacts of the last Run [J] (ContactModel::
  // StoredEnergy; NaN if a model cannot tell).
  double StoredEnergy(const particles::ParticleStore& store,
                      std::span<const geometry::Geometry> geometries,
                      const collision::NeighborList& list, const HistoryStore& sphere_history,
                      const HistoryStore& geometry_history, double dt) const;

  static constexpr int kBlock = 128;

 private:
  std::vector<const ContactModel*> models_;
  bool extra_torques_ = false;  // some model can report torques besides the lever arms
};

}  // namespace seedbed::contact
