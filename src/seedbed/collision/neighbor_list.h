// The neighbour list: every sphere pair and sphere-geometry pair that can touch before the next
// rebuild (LAMMPS/LIGGGHTS-style skin).
//
// Build() gives the broadphase the clumps' proxy boxes (the union of the child spheres enlarged
// by half the skin, plus `proxy_slack`; a proxy is moved only when the clump's box leaves it),
// expands each overlapping clump pair into the pairs of their child spheres whose surfaces are
// closer than the skin, and then builds the sphere-geometry pairs by testing every geometry
// against the clump boxes directly. All pairs are sorted by PairKey. Between rebuilds the lists
// are reused and only exact overlaps are recomputed.
//
// NeedsRebuild() says kFull when some sphere has moved more than half the skin from its
// reference centre (where it was when its clump's pairs were last found: at the last Build(), or
// at a BuildPartial() that took its clump in), and kGeometry when only some geometry has moved
// more than half the skin since the last geometry build (a moving roller then costs a scan of
// the clump boxes, not a broadphase update): exactly when a pair outside the lists could have
// come into contact. Candidate distances are measured between reference centres, which every
// sphere stays within half a skin of until its clump is taken in again.
//
// Positions are never wrapped: a pair stores the periodic image of b relative to a, and the
// separation is d = x_b - x_a + image * period (sphere-geometry: x_sphere + image * period is
// the image next to the geometry). Results therefore do not depend on when the list was built.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "seedbed/collision/aabb.h"
#include "seedbed/collision/broadphase.h"
#include "seedbed/collision/contact_key.h"
#include "seedbed/geometry/geometry.h"
#include "seedbed/particles/particle_store.h"

namespace seedbed::collision {

// 12 bytes: the clumps are the spheres' (ParticleStore::sphere_clump), looked up when needed.
struct SpherePair {
  std::int32_t sphere_a;
  std::int32_t sphere_b;
  std::int32_t image;  // periods added to b
};
static_assert(sizeof(SpherePair) == 12);

struct GeometryPair {
  std::int32_t sphere;
  std::int32_t clump;
  std::int32_t geometry;
  std::int32_t image;  // periods added to the sphere
};

// A contiguous run of pairs of one interaction class.
struct ClassRange {
  std::uint32_t pair_class;
  std::int32_t begin;
  std::int32_t end;
};

// Interaction class of two materials (symmetric), and of a particle material with a geometry's.
struct PairClassTable {
  int num_materials = 0;
  std::vector<std::int32_t> cls;  // num_materials^2, -1 where no contact law is defined
  std::int32_t Of(int m1, int m2) const { return cls[m1 * num_materials + m2]; }
};

class PairBlocks;  // sphere pairs collected in blocks (neighbor_list.cc)

class NeighborList {
 public:
  struct Options {
    double skin = 0.0015;         // [m]
    double proxy_slack = 0.0015;  // extra margin of the broadphase proxies [m]
  };
  explicit NeighborList(const Options& options) : options_(options) {}

  enum class Rebuild { kNone, kGeometry, kFull };

  // Rebuilds everything from the current state. Throws seedbed::Error if two materials that
  // meet have no contact law (naming both).
  void Build(const particles::ParticleStore& store, std::span<const geometry::Geometry> geometries,
             Broadphase& broadphase, const PairClassTable& classes,
             const std::vector<std::string>& material_names);
  // Rebuilds the pairs of the clumps in `moved` (ascending indices; those with a sphere more
  // than half the skin from its reference) and keeps every other pair: the moved clumps' spheres
  // take their current centres as reference, and their pairs are found from Bullet's tree with
  // the other clumps at their reference centres. Every pair that can touch before one of its
  // spheres moves half a skin from its reference is then in the list, as after Build(); the
  // list may also hold pairs a full build would not (they touch no sooner than those), so the
  // forces are the same bits. Then the sphere-geometry pairs are rebuilt. Returns false, having
  // changed nothing, when only Build() will do (sweep-and-prune, no Build() yet, or a clump
  // grown past the periodic ghosts' margin). A `follower` is taken along the rearranged sphere
  // pairs (not when false is returned).
  bool BuildPartial(const particles::ParticleStore& store,
                    std::span<const geometry::Geometry> geometries, Broadphase& broadphase,
                    const PairClassTable& classes, const std::vector<std::string>& material_names,
                    std::span<const int> moved, PairFollower* follower = nullptr);
  // Rebuilds the sphere-geometry pairs only (after a geometry moved); the clumps must be the
  // same as at the last Build(). The pairs of the geometries that have not moved since the last
  // geometry build are kept (a scan would find the same ones).
  void BuildGeometry(const particles::ParticleStore& store,
                     std::span<const geometry::Geometry> geometries, const PairClassTable& classes,
                     const std::vector<std::string>& material_names);
  Rebuild NeedsRebuild(const particles::ParticleStore& store,
                       std::span<const geometry::Geometry> geometries) const;
  // The geometry part of NeedsRebuild alone (the world checks the spheres while integrating).
  bool GeometryMoved(std::span<const geometry::Geometry> geometries) const;
  const std::vector<Vec3>& sphere_reference() const { return sphere_reference_; }
  // After ParticleStore::RemoveIf (map[old] = new index or -1); a Build() must follow.
  void RemoveClumps(std::span<const int> map);

  const std::vector<SpherePair>& sphere_pairs() const { return sphere_pairs_; }
  // The sphere pairs' keys are not stored (16 bytes per pair): they are computed from the
  // pairs, the spheres' clump ids and the class ranges, for `store` as the list was built for.
  PairKey SphereKeyOf(const particles::ParticleStore& store, std::size_t k) const;
  KeyView SphereKeys(const particles::ParticleStore& store) const;
  static PairKey KeyOf(const particles::ParticleStore& store, std::uint32_t pair_class,
                       const SpherePair& p);
  const std::vector<ClassRange>& sphere_ranges() const { return sphere_ranges_; }
  const std::vector<GeometryPair>& geometry_pairs() const { return geometry_pairs_; }
  const std::vector<PairKey>& geometry_keys() const { return geometry_keys_; }
  const std::vector<ClassRange>& geometry_ranges() const { return geometry_ranges_; }
  Vec3 Period() const { return period_; }
  double skin() const { return options_.skin; }
  std::int64_t num_builds() const { return num_builds_; }
  std::int64_t num_geometry_builds() const { return num_geometry_builds_; }
  // Builds of either kind (num_builds) and of them the partial ones.
  std::int64_t num_partial_builds() const { return num_partial_builds_; }
  std::int64_t num_proxy_updates() const { return num_proxy_updates_; }
  std::size_t num_body_pairs() const { return num_body_pairs_; }

 private:
  Options options_;
  Vec3 period_ = Vec3::Zero();
  // The sphere pairs of clump pair bp within the skin, from the reference centres, each handed
  // to add(pair, class).
  template <class Add>
  void AddSpherePairs(const particles::ParticleStore& store, const PairClassTable& classes,
                      const std::vector<std::string>& material_names, const BodyPair& bp,
                      const Add& add) const;
  static std::uint32_t ClassOf(const particles::ParticleStore& store, const PairClassTable& classes,
                               const SpherePair& p);
  // Puts the pairs of a full build in sphere_pairs_, in key order, when that is the order of
  // (class, sphere a, sphere b) (KeyOrderIsIndexOrder) and few classes are present: by counting
  // (no keys, and the pairs held twice only block by block). False, having left `found` as it
  // was, when there are too many classes.
  bool SortByIndex(const particles::ParticleStore& store, const PairClassTable& classes,
                   PairBlocks& found);

  // The sphere-geometry pairs: every clump against the geometries that moved since the last
  // geometry build (all of them without a previous build), and the clumps in `moved` (flagged
  // in is_moved, null when none) against the others, whose other pairs are kept.
  void UpdateGeometryPairs(const particles::ParticleStore& store,
                           std::span<const geometry::Geometry> geometries,
                           const PairClassTable& classes,
                           const std::vector<std::string>& material_names,
                           std::span<const int> moved, const char* is_moved);

  // A proxy box in single precision, rounded outwards, so that it still holds the box it was
  // made from (24 bytes instead of 48).
  struct ProxyBox {
    float lo[3];
    float hi[3];
  };
  static ProxyBox Outward(const Aabb& box);
  static Aabb ToAabb(const ProxyBox& box);
  static bool Contains(const ProxyBox& outer, const Aabb& inner);
  // The box of clump i's spheres at their reference centres, enlarged by half the skin (the
  // box a clump's pairs are found with). Computed when needed, not stored.
  Aabb ReferenceBox(const particles::ParticleStore& store, int i) const;

  std::size_t num_body_pairs_ = 0;     // clump pairs of the last full build
  std::vector<ProxyBox> proxy_boxes_;  // what the broadphase holds (Bullet in double precision)
  double ghost_margin_ = 0;
  std::vector<SpherePair> sphere_pairs_;
  std::vector<ClassRange> sphere_ranges_;
  std::vector<GeometryPair> geometry_pairs_;
  std::vector<PairKey> geometry_keys_;
  std::vector<ClassRange> geometry_ranges_;
  std::vector<Vec3> sphere_reference_;    // sphere centres at their clump's last (re)build
  std::vector<Vec3> geometry_reference_;  // geometry positions at the last build
  std::int64_t num_builds_ = 0;
  std::int64_t num_geometry_builds_ = 0;
  std::int64_t num_partial_builds_ = 0;
  std::int64_t num_proxy_updates_ = 0;
};

}  // namespace seedbed::collision
