// The broadphase: Bullet finds the pairs of bodies whose (skin-enlarged) boxes overlap.
//
// Every clump is a Bullet collision object with a compound shape of its spheres (a plain sphere
// shape for single-sphere clumps); every geometry is a collision object too. Bullet's broadphase
// (dynamic AABB tree or 32-bit sweep-and-prune, chosen in the options) maintains the overlapping
// pairs; Bullet's narrowphase, manifolds and impulse solver never run.
//
// Periodic boundary: along one axis of period L, bodies are placed by their wrapped position and
// every body whose box reaches within `ghost_margin` of the upper boundary gets a ghost copy one
// period below. A pair between a ghost and a body is a pair across the seam; ghost-ghost and
// geometry-geometry pairs are filtered out by Bullet's collision groups. Each pair carries the
// periodic image offset of both bodies, so callers work with unwrapped positions throughout.
#pragma once

#include <cstdint>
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

// A pair of overlapping bodies. Body indices: clumps 0..n_clumps-1, then geometries. The image
// of a body is the number of periods subtracted from its unwrapped position to place it in the
// broadphase (a ghost adds one more).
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

  // Makes the Bullet objects match the store (creates objects for new clumps; the shapes follow
  // the clump's spheres) and `num_geometries` geometry objects. Call after clumps were added.
  void SyncBodies(const particles::ParticleStore& store, int num_geometries);
  // After ParticleStore::RemoveIf: drops the removed clumps' objects (map[old] = new or -1).
  void RemoveClumps(std::span<const int> map);

  // Moves every body to its box (clumps first, then geometries, in unwrapped coordinates; boxes
  // are wrapped here) and collects the overlapping pairs, sorted and unique.
  void FindPairs(std::span<const Aabb> clump_boxes, std::span<const Aabb> geometry_boxes,
                 double ghost_margin, std::vector<BodyPair>& out);

  // Number of ghost objects after the last FindPairs.
  int NumGhosts() const;
  const Options& options() const;

  // Bullet's own compound-shape contact test between two clumps (transforms from the store), for
  // cross-checking the exact sphere narrowphase: the deepest penetration found by Bullet's
  // generic algorithms, as a positive overlap [m], or 0 when Bullet finds no contact.
  double BulletPenetration(const particles::ParticleStore& store, int clump_a, int clump_b);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace seedbed::collision
