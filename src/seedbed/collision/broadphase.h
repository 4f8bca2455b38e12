// The broadphase: Bullet finds the pairs of clumps whose proxy boxes overlap.
//
// Every clump is a proxy in Bullet's broadphase: a leaf of Bullet's dynamic AABB tree (btDbvt,
// the tree of btDbvtBroadphase, used directly: no proxy object and no pair cache stand behind a
// leaf) or a handle of its 32-bit sweep-and-prune, chosen in the options. The tree's pairs are
// visited from a traversal of it, and box queries of it give the pairs of a few clumps;
// sweep-and-prune keeps its overlapping pairs in its own cache. The boxes are held by Bullet
// only (read back from the leaves and handles). Only the boxes are
// used, so no btCollisionObject or shape stands behind a proxy (they would cost 780 bytes per
// sphere); BulletPenetration makes collision objects with the clump's compound shape of spheres
// for its one test. Bullet's narrowphase, manifolds and impulse solver never run in a step.
// Geometry is not in Bullet: the neighbour list tests the few geometries against the clump
// boxes directly.
//
// Proxy boxes are updated only for the clumps whose box changed (the neighbour list gives them
// slack, so in a quiet packing almost none change between rebuilds).
//
// Periodic boundary: along one axis of period L, clumps are placed by their wrapped position and
// every clump whose box reaches within `ghost_margin` of the upper boundary gets a ghost copy one
// period below. A pair between a ghost and a clump is a pair across the seam; ghost-ghost pairs
// are left out (by Bullet's collision groups in sweep-and-prune). Each pair carries the periodic
// image of both clumps, so callers work with unwrapped positions throughout.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "seedbed/collision/aabb.h"
#include "seedbed/core/types.h"

namespace seedbed::particles {
class ParticleStore;
}

namespace seedbed::collision {

enum class BroadphaseAlgorithm { kDynamicTree, kSweepAndPrune };

struct PeriodicAxis {
  int axis = -1;  // 0, 1, 2, or -1 for none
  double lo = 0;  // [m]
  double hi = 0;  // [m]
  double Length() const { return hi - lo; }
  bool Enabled() const { return axis >= 0; }
};

// A pair of clumps (a < b) with overlapping proxy boxes. The image of a clump is the number of
// periods subtracted from its unwrapped position to place it in the broadphase (a ghost adds one
// more), so b - image_b * L lies next to a - image_a * L.
struct BodyPair {
  std::int32_t a;
  std::int32_t b;
  std::int32_t image_a;
  std::int32_t image_b;
};

class Broadphase {
 public:
  struct Options {
    BroadphaseAlgorithm algorithm = BroadphaseAlgorithm::kSweepAndPrune;
    Aabb world;  // bounds for sweep-and-prune quantisation [m]
    PeriodicAxis periodic;
  };

  explicit Broadphase(const Options& options);
  ~Broadphase();
  Broadphase(const Broadphase&) = delete;
  Broadphase& operator=(const Broadphase&) = delete;

  // Makes the Bullet proxies match the store (creates proxies for new clumps). Call after clumps
  // were added.
  void SyncBodies(const particles::ParticleStore& store);
  // After ParticleStore::RemoveIf: drops the removed clumps' proxies (map[old] = new or -1).
  void RemoveClumps(std::span<const int> map);

  // The new box of clump i (unwrapped coordinates; wrapping happens here), asked for the clumps
  // listed as changed only: the caller need not hold a box per clump.
  using BoxOf = std::function<Aabb(int i)>;

  // Moves the clumps listed in `changed` to their boxes (`box_of`) and hands every overlapping
  // pair to `visit`, in the order of
  // Bullet's traversal (the neighbour list sorts what it keeps), without collecting them: the
  // candidate pairs of a settled bed would take as much memory again as the sphere pairs made of
  // them. `ghost_margin` must not change unless every clump is listed. Returns the number of pairs.
  std::size_t FindPairs(std::span<const int> changed, const BoxOf& box_of, double ghost_margin,
                        const std::function<void(const BodyPair&)>& visit);

  // The pairs of the clumps listed in `moved` (ascending; is_moved[j] != 0 marks them) with any
  // clump, after moving the clumps in `changed` (a subset of `moved`) to their boxes: Bullet's
  // tree is queried with each moved clump's proxies (and ghost) instead of updating every pair,
  // so the cost is that of the moved clumps. A pair of two moved clumps is handed over once.
  // The queries run on the threads (up to omp_get_max_threads(), each a contiguous block of
  // `moved`), and `visit(thread, pair)` is called on the thread that found the pair, so the
  // pairs are not collected: what one thread hands over is in the order of its block, and the
  // caller sorts. Dynamic tree only (SupportsQueries()).
  std::size_t FindPairsOf(std::span<const int> changed, const BoxOf& box_of,
                          std::span<const int> moved, std::span<const char> is_moved,
                          double ghost_margin,
                          const std::function<void(int thread, const BodyPair&)>& visit);
  // Whether FindPairsOf is available (sweep-and-prune has no fast box query).
  bool SupportsQueries() const;
  // Number of ghost proxies after the last FindPairs.
  int NumGhosts() const;
  const Options& options() const;

  // Bullet's own compound-shape contact test between two clumps (shapes and transforms from the
  // store, in collision objects made for the call), for cross-checking the exact sphere
  // narrowphase: the deepest penetration found by Bullet's generic algorithms, as a positive
  // overlap [m], or 0 when Bullet finds no contact.
  double BulletPenetration(const particles::ParticleStore& store, int clump_a, int clump_b);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace seedbed::collision
