#include "seedbed/collision/neighbor_list.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <tuple>

#include "seedbed/core/rng.h"
#include "tests/fixtures/world_fixtures.h"

namespace seedbed::collision {
namespace {

using particles::ClumpSpec;
using particles::ParticleStore;

// Random two- and three-sphere clumps in a box periodic along y.
bool StrictlyIncreasing(const std::vector<PairKey>& keys) {
  return std::adjacent_find(keys.begin(), keys.end(), [](const PairKey& x, const PairKey& y) {
           return !(x < y);
         }) == keys.end();
}

ParticleStore RandomClumps(int n, const Vec3& lo, const Vec3& hi, std::uint64_t seed) {
  ParticleStore store;
  Rng rng(seed);
  for (int i = 0; i < n; ++i) {
    ClumpSpec c;
    const int k = 1 + static_cast<int>(rng.Index(3));
    for (int s = 0; s < k; ++s) {
      c.sphere_centres.push_back(
          Vec3(rng.Uniform(-0.004, 0.004), rng.Uniform(-0.004, 0.004), rng.Uniform(-0.004, 0.004)));
      c.sphere_radii.push_back(rng.Uniform(0.003, 0.0075));
    }
    c.mass = 1e-3;
    c.inertia = Vec3(1e-8, 2e-8, 3e-8);
    c.position =
        Vec3(rng.Uniform(lo.x(), hi.x()), rng.Uniform(lo.y(), hi.y()), rng.Uniform(lo.z(), hi.z()));
    c.orientation = Quat(rng.Normal(), rng.Normal(), rng.Normal(), rng.Normal()).normalized();
    store.AddClump(c);
  }
  return store;
}

// The box of the periodic tests: 0.12 x 0.1 x 0.08 m, periodic along y with L = 0.1 m.
const Vec3 kLo(0, 0, 0), kHi(0.12, 0.1, 0.08);
Broadphase::Options PeriodicBox(BroadphaseAlgorithm algorithm) {
  Broadphase::Options bo;
  bo.algorithm = algorithm;
  bo.world = {kLo, kHi};
  bo.periodic = {1, 0.0, 0.1};
  return bo;
}

// Calls visit(p, q, image of q, d) for every pair of spheres of different clumps, p of the
// clump with the lower id, by brute force over all pairs, with d the separation to the nearest
// periodic image of q along y (period L).
template <class Visit>
void ForEachSpherePair(const ParticleStore& store, double L, Visit&& visit) {
  for (std::size_t p = 0; p < store.NumSpheres(); ++p) {
    for (std::size_t q = 0; q < store.NumSpheres(); ++q) {
      const int A = store.sphere_clump[p], B = store.sphere_clump[q];
      if (store.id[A] >= store.id[B]) continue;
      const Vec3 d0 = store.sphere_world[q].centre - store.sphere_world[p].centre;
      const int image = -static_cast<int>(std::lround(d0.y() / L));
      visit(static_cast<int>(p), static_cast<int>(q), image, Vec3(d0 + Vec3(0, image * L, 0)));
    }
  }
}

// Every sphere pair (a, b, image of b) of different clumps closer than the skin.
std::set<std::tuple<int, int, int>> SpherePairsWithinSkin(const ParticleStore& store, double skin,
                                                          double L) {
  std::set<std::tuple<int, int, int>> pairs;
  ForEachSpherePair(store, L, [&](int p, int q, int image, const Vec3& d) {
    const double reach = store.sphere_radius[p] + store.sphere_radius[q] + skin;
    if (d.squaredNorm() < reach * reach) pairs.insert({p, q, image});
  });
  return pairs;
}

// The listed sphere pairs (a, b, image of b), checking that none is listed twice.
std::set<std::tuple<int, int, int>> ListedSpherePairs(const NeighborList& list) {
  std::set<std::tuple<int, int, int>> found;
  for (const auto& sp : list.sphere_pairs()) found.insert({sp.sphere_a, sp.sphere_b, sp.image});
  EXPECT_EQ(found.size(), list.sphere_pairs().size()) << "duplicate pairs";
  return found;
}

// Every (sphere, geometry, image) within the skin of the three geometries of the seam tests,
// the spheres at `centres`; only the probe (geometry 2) meets another image than its own.
std::set<std::tuple<int, int, int>> GeometryPairsWithinSkin(
    const ParticleStore& store, const std::vector<Vec3>& centres,
    const std::vector<geometry::Geometry>& geoms, double skin, double L) {
  std::set<std::tuple<int, int, int>> pairs;
  for (std::size_t s = 0; s < store.NumSpheres(); ++s) {
    for (int g = 0; g < 3; ++g) {
      const Vec3 c = centres[s];
      const int image = static_cast<int>(std::lround((geoms[g].position.y() - c.y()) / L));
      const Vec3 shifted = c + Vec3(0, g == 2 ? image * L : 0, 0);
      if (geoms[g].DistanceWorld(shifted).distance - store.sphere_radius[s] < skin) {
        pairs.insert({static_cast<int>(s), g, g == 2 ? image : 0});
      }
    }
  }
  return pairs;
}

class NeighborListTest : public ::testing::TestWithParam<BroadphaseAlgorithm> {};

TEST_P(NeighborListTest, MatchesBruteForceWithPeriodicImages) {
  ParticleStore store = RandomClumps(600, kLo, kHi, 7);
  // Push some clumps across the seam in unwrapped coordinates.
  for (std::size_t i = 0; i < store.NumClumps(); i += 7)
    store.position[i].y() += 0.1 * (i % 3 ? 1 : -2);
  store.UpdateSphereWorld();

  Broadphase bp(PeriodicBox(GetParam()));
  bp.SyncBodies(store);
  const double skin = 0.001;
  NeighborList list({skin});
  PairClassTable classes{1, {0}};
  list.Build(store, {}, bp, classes, {"soil"});

  const double L = 0.1;
  EXPECT_EQ(ListedSpherePairs(list), SpherePairsWithinSkin(store, skin, L));
  EXPECT_GT(bp.NumGhosts(), 0);
  EXPECT_TRUE(StrictlyIncreasing(list.SphereKeys(store).ToVector()));
}

// A full build sorts by counting when the clumps' ids increase with their index (key order is
// then the order of class, sphere a, sphere b), and by key otherwise or with many classes: each
// way the list is every pair within the skin once, in strictly increasing key order, with the
// class ranges covering it.
TEST_P(NeighborListTest, FullBuildSortsIntoKeyOrderWithAndWithoutKeys) {
  for (const int materials : {1, 3, 5}) {
    for (const bool renumbered : {false, true}) {
      SCOPED_TRACE(::testing::Message() << materials << " materials, ids "
                                        << (renumbered ? "decreasing" : "increasing"));
      ParticleStore store = RandomClumps(400, kLo, kHi, 11);
      for (std::size_t i = 0; i < store.NumClumps(); ++i) {
        store.material[i] = static_cast<std::int32_t>(i % materials);
        if (renumbered) store.id[i] = 5000 - 3 * i;
      }
      // Every material pair its own class: 15 classes with 5 materials (more than are counted).
      PairClassTable classes{materials, std::vector<std::int32_t>(materials * materials)};
      std::vector<std::string> names;
      int next = 0;
      for (int m1 = 0; m1 < materials; ++m1) {
        names.push_back(std::string(1, static_cast<char>('a' + m1)));
        for (int m2 = m1; m2 < materials; ++m2) {
          classes.cls[m1 * materials + m2] = classes.cls[m2 * materials + m1] = next++;
        }
      }
      Broadphase bp(PeriodicBox(GetParam()));
      bp.SyncBodies(store);
      const double skin = 0.001;
      NeighborList list({skin});
      list.Build(store, {}, bp, classes, names);
      EXPECT_EQ(ListedSpherePairs(list), SpherePairsWithinSkin(store, skin, 0.1));
      EXPECT_TRUE(StrictlyIncreasing(list.SphereKeys(store).ToVector()));
      std::int32_t covered = 0;
      for (const ClassRange& r : list.sphere_ranges()) {
        EXPECT_EQ(r.begin, covered);
        for (std::int32_t k = r.begin; k < r.end; ++k) {
          const SpherePair& p = list.sphere_pairs()[k];
          EXPECT_EQ(classes.Of(store.material[store.sphere_clump[p.sphere_a]],
                               store.material[store.sphere_clump[p.sphere_b]]),
                    static_cast<std::int32_t>(r.pair_class));
        }
        covered = r.end;
      }
      EXPECT_EQ(covered, static_cast<std::int32_t>(list.sphere_pairs().size()));
      EXPECT_GE(list.sphere_ranges().size(), static_cast<std::size_t>(materials));
    }
  }
}

TEST_P(NeighborListTest, RebuildTriggerFollowsHalfSkin) {
  ParticleStore store = RandomClumps(50, Vec3::Zero(), Vec3(0.1, 0.1, 0.1), 3);
  Broadphase::Options bo;
  bo.algorithm = GetParam();
  bo.world = {Vec3::Zero(), Vec3(0.1, 0.1, 0.1)};
  Broadphase bp(bo);
  bp.SyncBodies(store);
  NeighborList list({0.002});
  list.Build(store, {}, bp, PairClassTable{1, {0}}, {"soil"});
  using R = NeighborList::Rebuild;
  EXPECT_EQ(list.NeedsRebuild(store, {}), R::kNone);
  store.position[5].x() += 0.00099;
  store.UpdateSphereWorld();
  EXPECT_EQ(list.NeedsRebuild(store, {}), R::kNone);
  store.position[5].x() += 0.00002;
  store.UpdateSphereWorld();
  EXPECT_EQ(list.NeedsRebuild(store, {}), R::kFull);
}

TEST_P(NeighborListTest, GeometryPairsMatchBruteForceAcrossTheSeam) {
  // A plane, a roller spanning the periodic axis and a probe straddling the seam.
  ParticleStore store = RandomClumps(500, kLo, kHi, 11);
  store.UpdateSphereWorld();
  std::vector<geometry::Geometry> geoms(3);
  geoms[0].shape = geometry::Shape::Plane();
  geoms[0].position = Vec3(0, 0, 0.01);
  geoms[1].shape = geometry::Shape::InfiniteCylinder(0.03);
  geoms[1].rotation = Quat::FromTwoVectors(Vec3::UnitZ(), Vec3::UnitY()).toRotationMatrix();
  geoms[1].position = Vec3(0.06, 0, 0.09);
  geoms[2].shape = geometry::Shape::ConeProbe(0.006, 30 * kPi / 180, 0.05);
  geoms[2].position = Vec3(0.05, 0.099, 0.02);
  Broadphase bp(PeriodicBox(GetParam()));
  bp.SyncBodies(store);
  const double skin = 0.001;
  NeighborList list({skin, 0.002});
  PairClassTable classes{1, {0}};
  list.Build(store, geoms, bp, classes, {"soil"});
  const double L = 0.1;
  std::vector<Vec3> centres;
  for (const auto& sw : store.sphere_world) centres.push_back(sw.centre);
  const auto expected = GeometryPairsWithinSkin(store, centres, geoms, skin, L);
  std::set<std::tuple<int, int, int>> found;
  for (const auto& p : list.geometry_pairs()) found.insert({p.sphere, p.geometry, p.image});
  EXPECT_EQ(found, expected);
  bool across = false;
  for (const auto& [s, g, image] : found) across |= g == 2 && image != 0;
  EXPECT_TRUE(across) << "the probe at the seam must see spheres of the other side";

  // Moving only the probe asks for a geometry rebuild, which finds the pairs at the new place.
  geoms[2].position.x() += 0.0006;
  EXPECT_EQ(list.NeedsRebuild(store, geoms), NeighborList::Rebuild::kGeometry);
  list.BuildGeometry(store, geoms, classes, {"soil"});
  EXPECT_EQ(list.NeedsRebuild(store, geoms), NeighborList::Rebuild::kNone);
  EXPECT_EQ(list.num_builds(), 1);
}

// A partial rebuild re-references the clumps that moved half a skin and finds their pairs
// from the tree: afterwards every sphere is within half a skin of its reference again, and
// every pair that can touch before that changes is listed (brute force over all sphere pairs
// and periodic images), once, in key order.
TEST(NeighborListPartial, KeepsEveryPairThatCanTouch) {
  ParticleStore store = RandomClumps(600, kLo, kHi, 5);
  store.UpdateSphereWorld();
  Broadphase bp(PeriodicBox(BroadphaseAlgorithm::kDynamicTree));
  bp.SyncBodies(store);
  const double skin = 0.001, L = 0.1;
  NeighborList list({skin, 0.001});
  PairClassTable classes{1, {0}};
  list.Build(store, {}, bp, classes, {"soil"});
  Rng rng(9);
  for (int round = 0; round < 3; ++round) {
    // Every clump drifts by less than half a skin; every fifth jumps up to three skins (some
    // across the seam, some beyond their proxy boxes).
    for (std::size_t i = 0; i < store.NumClumps(); ++i) {
      const double reach = i % 5 == 0 ? 3 * skin : 0.15 * skin;
      store.position[i] +=
          Vec3(rng.Uniform(-reach, reach), rng.Uniform(-reach, reach), rng.Uniform(-reach, reach));
      if (i % 5 == 0) store.position[i].y() += (i % 10 == 0 ? 1 : 0) * 0.004;
    }
    store.UpdateSphereWorld();
    std::vector<int> moved;
    for (std::size_t i = 0; i < store.NumClumps(); ++i) {
      bool m = false;
      for (int s = store.first_sphere[i]; s < store.first_sphere[i + 1]; ++s) {
        m |= (store.sphere_world[s].centre - list.sphere_reference()[s]).norm() > 0.5 * skin;
      }
      if (m) moved.push_back(static_cast<int>(i));
    }
    ASSERT_GT(moved.size(), 50u);
    ASSERT_TRUE(list.BuildPartial(store, {}, bp, classes, {"soil"}, moved));
    ASSERT_EQ(list.NeedsRebuild(store, {}), NeighborList::Rebuild::kNone);
    const auto listed = ListedSpherePairs(list);
    EXPECT_TRUE(StrictlyIncreasing(list.SphereKeys(store).ToVector()));
    // Pairs whose gap is less than the skin left to both spheres before they trigger again.
    int needed = 0, missing = 0;
    const auto& ref = list.sphere_reference();
    ForEachSpherePair(store, L, [&](int p, int q, int image, const Vec3& d) {
      const double gap = d.norm() - store.sphere_radius[p] - store.sphere_radius[q];
      const double left = skin - (store.sphere_world[p].centre - ref[p]).norm() -
                          (store.sphere_world[q].centre - ref[q]).norm();
      if (gap >= left) return;
      ++needed;
      if (!listed.count({p, q, image})) ++missing;
    });
    EXPECT_GT(needed, 500);
    EXPECT_EQ(missing, 0) << "round " << round;
  }
  EXPECT_EQ(list.num_partial_builds(), 3);
  EXPECT_EQ(list.num_builds(), 4);
}

// After a partial build only the moved clumps are scanned against a resting geometry, and
// after a geometry build only the geometry that moved against every clump; the lists must be
// those of a scan of everything: every sphere within the skin of a geometry at its reference
// centre, once, in key order.
TEST(NeighborListPartial, GeometryPairsAreThoseOfAFullScan) {
  ParticleStore store = RandomClumps(500, kLo, kHi, 17);
  store.UpdateSphereWorld();
  std::vector<geometry::Geometry> geoms(3);
  geoms[0].shape = geometry::Shape::Plane();
  geoms[0].position = Vec3(0, 0, 0.01);
  geoms[1].shape = geometry::Shape::InfiniteCylinder(0.03);
  geoms[1].rotation = Quat::FromTwoVectors(Vec3::UnitZ(), Vec3::UnitY()).toRotationMatrix();
  geoms[1].position = Vec3(0.06, 0, 0.09);
  geoms[2].shape = geometry::Shape::ConeProbe(0.006, 30 * kPi / 180, 0.05);
  geoms[2].position = Vec3(0.05, 0.099, 0.02);
  Broadphase bp(PeriodicBox(BroadphaseAlgorithm::kDynamicTree));
  bp.SyncBodies(store);
  const double skin = 0.001, L = 0.1;
  NeighborList list({skin, 0.001});
  PairClassTable classes{1, {0}};
  list.Build(store, geoms, bp, classes, {"soil"});
  auto expect_full_scan = [&](const char* what) {
    const auto expected = GeometryPairsWithinSkin(store, list.sphere_reference(), geoms, skin, L);
    std::set<std::tuple<int, int, int>> found;
    for (const auto& p : list.geometry_pairs()) found.insert({p.sphere, p.geometry, p.image});
    EXPECT_EQ(found.size(), list.geometry_pairs().size()) << what << ": duplicate pairs";
    EXPECT_EQ(found, expected) << what;
    EXPECT_TRUE(std::is_sorted(list.geometry_keys().begin(), list.geometry_keys().end())) << what;
    EXPECT_EQ(list.geometry_keys().size(), list.geometry_pairs().size());
  };
  expect_full_scan("full build");
  Rng rng(3);
  for (int round = 0; round < 4; ++round) {
    // A fifth of the clumps jump by up to three skins; the probe moves in every other round.
    std::vector<int> moved;
    for (std::size_t i = round % 5; i < store.NumClumps(); i += 5) {
      store.position[i] += Vec3(rng.Uniform(-3 * skin, 3 * skin), rng.Uniform(-3 * skin, 3 * skin),
                                rng.Uniform(-3 * skin, 3 * skin));
      moved.push_back(static_cast<int>(i));
    }
    store.UpdateSphereWorld();
    if (round % 2 == 1) geoms[2].position += Vec3(0.0004, 0, -0.0007);
    ASSERT_TRUE(list.BuildPartial(store, geoms, bp, classes, {"soil"}, moved));
    expect_full_scan("partial build");
    geoms[2].position.z() -= 0.0006;
    ASSERT_EQ(list.NeedsRebuild(store, geoms), NeighborList::Rebuild::kGeometry);
    list.BuildGeometry(store, geoms, classes, {"soil"});
    expect_full_scan("geometry build");
  }
}

// The tree keeps no pairs, so nothing grows while partial builds follow each other: sixty in a
// row all stay partial, each lists every pair within the skin (brute force over all sphere
// pairs and periodic images), and so does the full build after them, which traverses the tree
// the partial builds moved proxies in.
TEST(NeighborListPartial, PartialBuildsGoOnAndTheNextFullBuildFindsAll) {
  ParticleStore store = RandomClumps(600, kLo, kHi, 13);
  store.UpdateSphereWorld();
  Broadphase bp(PeriodicBox(BroadphaseAlgorithm::kDynamicTree));
  bp.SyncBodies(store);
  const double skin = 0.001, L = 0.1;
  NeighborList list({skin, 0.001});
  PairClassTable classes{1, {0}};
  list.Build(store, {}, bp, classes, {"soil"});
  Rng rng(21);
  for (int round = 0; round < 60; ++round) {
    // A tenth of the clumps wander off by a few millimetres each round (some across the seam).
    std::vector<int> moved;
    for (std::size_t i = round % 10; i < store.NumClumps(); i += 10) {
      store.position[i] +=
          Vec3(rng.Uniform(-0.004, 0.004), rng.Uniform(-0.004, 0.004), rng.Uniform(-0.004, 0.004));
      moved.push_back(static_cast<int>(i));
    }
    store.UpdateSphereWorld();
    ASSERT_TRUE(list.BuildPartial(store, {}, bp, classes, {"soil"}, moved)) << "round " << round;
    const auto found = ListedSpherePairs(list);
    // A partial build keeps pairs a full one would drop (they touch no later than the others).
    const auto expected = SpherePairsWithinSkin(store, skin, L);
    for (const auto& pair : expected) {
      ASSERT_TRUE(found.count(pair)) << "round " << round << ": a pair within the skin is missing";
    }
  }
  list.Build(store, {}, bp, classes, {"soil"});
  EXPECT_EQ(ListedSpherePairs(list), SpherePairsWithinSkin(store, skin, L));
}

// The threads share the tree queries of a partial build: with more moved clumps than one
// thread takes alone, one and two threads give the same lists, pair for pair.
TEST(NeighborListPartial, PartialBuildIsTheSameOnOneAndTwoThreads) {
  std::vector<std::vector<std::tuple<int, int, int, int, int>>> lists;
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    ParticleStore store = RandomClumps(3000, kLo, Vec3(0.24, 0.1, 0.16), 29);
    store.UpdateSphereWorld();
    Broadphase bp(PeriodicBox(BroadphaseAlgorithm::kDynamicTree));
    bp.SyncBodies(store);
    NeighborList list({0.001, 0.001});
    PairClassTable classes{1, {0}};
    list.Build(store, {}, bp, classes, {"soil"});
    Rng rng(4);
    std::vector<int> moved;
    for (std::size_t i = 0; i < store.NumClumps(); i += 5) {
      store.position[i] +=
          Vec3(rng.Uniform(-0.003, 0.003), rng.Uniform(-0.003, 0.003), rng.Uniform(-0.003, 0.003));
      moved.push_back(static_cast<int>(i));
    }
    store.UpdateSphereWorld();
    ASSERT_GT(moved.size(), 128u);
    ASSERT_TRUE(list.BuildPartial(store, {}, bp, classes, {"soil"}, moved));
    std::vector<std::tuple<int, int, int, int, int>> pairs;
    for (const auto& p : list.sphere_pairs())
      pairs.push_back({p.sphere_a, p.sphere_b, store.sphere_clump[p.sphere_a],
                       store.sphere_clump[p.sphere_b], p.image});
    lists.push_back(pairs);
  }
  omp_set_num_threads(omp_get_num_procs());
  EXPECT_GT(lists[0].size(), 1000u);
  EXPECT_EQ(lists[0], lists[1]);
}

// Sweep-and-prune has no box query: the partial build declines and changes nothing.
TEST(NeighborListPartial, SweepAndPruneDeclines) {
  ParticleStore store = RandomClumps(50, Vec3::Zero(), Vec3(0.1, 0.1, 0.1), 3);
  Broadphase::Options bo;
  bo.algorithm = BroadphaseAlgorithm::kSweepAndPrune;
  bo.world = {Vec3::Zero(), Vec3(0.1, 0.1, 0.1)};
  Broadphase bp(bo);
  bp.SyncBodies(store);
  NeighborList list({0.002});
  list.Build(store, {}, bp, PairClassTable{1, {0}}, {"soil"});
  const auto pairs = list.SphereKeys(store).ToVector();
  const std::vector<int> moved = {3};
  EXPECT_FALSE(list.BuildPartial(store, {}, bp, PairClassTable{1, {0}}, {"soil"}, moved));
  EXPECT_EQ(list.num_builds(), 1);
  EXPECT_EQ(list.SphereKeys(store).ToVector(), pairs);
}

INSTANTIATE_TEST_SUITE_P(Algorithms, NeighborListTest,
                         ::testing::Values(BroadphaseAlgorithm::kSweepAndPrune,
                                           BroadphaseAlgorithm::kDynamicTree));

TEST(Broadphase, ExactSphereOverlapAgreesWithBulletCompoundContact) {
  // Two three-sphere clumps pressed together: the deepest child-sphere overlap computed exactly
  // equals the deepest penetration Bullet's generic compound-compound algorithm reports.
  ParticleStore store;
  ClumpSpec c;
  c.sphere_centres = {Vec3(-0.006, 0, 0), Vec3(0, 0.001, 0), Vec3(0.006, 0, 0.002)};
  c.sphere_radii = {0.005, 0.006, 0.004};
  c.mass = 1e-3;
  c.inertia = Vec3(1e-8, 2e-8, 3e-8);
  c.position = Vec3(0, 0, 0);
  store.AddClump(c);
  c.position = Vec3(0.004, 0.0015, 0.0105);
  c.orientation = Quat(Eigen::AngleAxisd(0.7, Vec3(0.3, 1, 0.2).normalized()));
  store.AddClump(c);
  store.UpdateSphereWorld();
  double deepest = 0;
  for (int p = 0; p < 3; ++p) {
    for (int q = 3; q < 6; ++q) {
      const double d = (store.sphere_world[q].centre - store.sphere_world[p].centre).norm();
      deepest = std::max(deepest, store.sphere_radius[p] + store.sphere_radius[q] - d);
    }
  }
  ASSERT_GT(deepest, 1e-4);
  Broadphase::Options bo;
  bo.world = {Vec3::Constant(-1), Vec3::Constant(1)};
  Broadphase bp(bo);
  bp.SyncBodies(store);
  EXPECT_NEAR(bp.BulletPenetration(store, 0, 1), deepest, 1e-9);
}

}  // namespace
}  // namespace seedbed::collision
