// Same input, same bits: 1 vs 2 threads, and a run split by a checkpoint and a restart.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <set>

#include "seedbed/core/rng.h"
#include "seedbed/io/checkpoint.h"
#include "tests/fixtures/falling_bed.h"
#include "tests/fixtures/world_fixtures.h"

namespace seedbed {
namespace {

using testing::SpringDashpot;

using Bed = testing::FallingBed;
using testing::SameBits;

// About 400 (or `count`) clumps falling into a box periodic along y (tests/fixtures/
// falling_bed.h), from seed 42; with two materials three interaction classes, one law.
std::unique_ptr<Bed> MakeBed(bool partial_rebuild = true, int count = 400, int materials = 1) {
  return testing::MakeFallingBed(count, 42, partial_rebuild, materials);
}

TEST(Determinism, OneAndTwoThreadsGiveTheSameBits) {
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  auto one = MakeBed();
  one->world->Run(4000);
  omp_set_num_threads(2);
  auto two = MakeBed();
  two->world->Run(4000);
  omp_set_num_threads(saved);
  ASSERT_GT(one->world->last_stats().sphere_contacts, 100) << "the bed must be in contact";
  EXPECT_GT(one->world->neighbor_list().num_builds(), 1);
  EXPECT_TRUE(SameBits(one->world->store(), two->world->store()));
  EXPECT_EQ(one->world->geometries()[0].wrench.force, two->world->geometries()[0].wrench.force);
}

// The force pass keeps results for the touching pairs only: a pair has a result exactly when
// its spheres overlap, the places are distinct and within the room of the list, the values of
// each pair are the same bits on one, two and three threads and with uneven shares (wherever
// they landed: each thread fills a part of its own), also with three interaction classes, and a
// pair that separates loses its result at the next pass.
TEST(Determinism, PairResultsAreThoseOfTheTouchingPairsOnly) {
  for (int materials : {2, 1}) {
    SCOPED_TRACE(materials);
    auto bed = MakeBed(true, 400, materials);
    bed->world->Run(3000);
    dynamics::World& w = *bed->world;  // read only (the history accessors are not const)
    const auto& pairs = w.neighbor_list().sphere_pairs();
    const Vec3 period = w.neighbor_list().Period();
    const contact::ForcePass pass(w.contact_setup().models);
    ASSERT_EQ(w.neighbor_list().sphere_ranges().size(), materials == 2 ? 3u : 1u);
    const int saved = omp_get_max_threads();
    // One, two and three threads with even shares, and two threads with thread 0 given a
    // quarter of the clumps.
    const auto n = static_cast<std::int32_t>(w.store().NumClumps());
    contact::ClumpShares skewed;
    skewed.Rebalance(2, n);
    skewed.AddBusy(0, 1.0);
    skewed.AddBusy(1, 1e-3);
    skewed.Rebalance(2, n);
    ASSERT_LT(skewed.Begin(1, 2, n), 0.3 * n);
    std::vector<contact::SphereForces> forces(4);
    std::int64_t contacts = 0;
    for (int run = 0; run < 4; ++run) {
      omp_set_num_threads(run < 3 ? run + 1 : 2);
      // Copies: the pass updates the histories.
      contact::HistoryStore sh = w.sphere_history(), gh = w.geometry_history();
      contact::GeometryForces geometry;
      contacts = pass.Run(w.store(), w.geometries(), w.neighbor_list(), w.dt(), sh, gh, forces[run],
                          geometry, run == 3 ? &skewed : nullptr)
                     .sphere_contacts;
    }
    omp_set_num_threads(saved);
    ASSERT_GT(contacts, 200) << "the bed must be in contact";
    const particles::ParticleStore& s = w.store();
    std::vector<std::vector<char>> used(4, std::vector<char>(pairs.size(), 0));
    std::int64_t with_result = 0;
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      const auto& a = s.sphere_world[pairs[k].sphere_a];
      const auto& b = s.sphere_world[pairs[k].sphere_b];
      const double d = (b.centre + pairs[k].image * period - a.centre).norm();
      const contact::SphereResult* one = forces[0].Of(k);
      ASSERT_EQ(one != nullptr, d < a.radius + b.radius) << "pair " << k;
      if (!one) continue;
      ++with_result;
      // One thread fills the results from the front.
      ASSERT_LT(forces[0].slot[k], static_cast<std::uint32_t>(contacts));
      for (int t = 0; t < 4; ++t) {
        const contact::SphereResult* r = forces[t].Of(k);
        ASSERT_NE(r, nullptr) << "pair " << k << ", run " << t;
        const std::uint32_t slot = forces[t].slot[k];
        ASSERT_LT(slot, pairs.size());
        EXPECT_FALSE(used[t][slot]) << "two pairs share place " << slot << ", run " << t;
        used[t][slot] = 1;
        EXPECT_EQ(std::memcmp(one, r, sizeof(contact::SphereResult)), 0) << "pair " << k;
      }
    }
    EXPECT_EQ(with_result, contacts);
    if (materials == 2) continue;

    // One clump lifted far above the bed: the same list, and its pairs have no result any more.
    particles::ParticleStore lifted = s;
    const int c = s.sphere_clump[pairs[forces[0].slot.size() / 2].sphere_a];
    lifted.position[c].z() += 1.0;
    lifted.UpdateSphereWorld();
    contact::HistoryStore sh = w.sphere_history(), gh = w.geometry_history();
    contact::GeometryForces geometry;
    pass.Run(s, w.geometries(), w.neighbor_list(), w.dt(), sh, gh, forces[0], geometry);
    pass.Run(lifted, w.geometries(), w.neighbor_list(), w.dt(), sh, gh, forces[0], geometry);
    int checked = 0;
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      if (s.sphere_clump[pairs[k].sphere_a] != c && s.sphere_clump[pairs[k].sphere_b] != c)
        continue;
      EXPECT_EQ(forces[0].Of(k), nullptr) << "pair " << k << " of the lifted clump";
      EXPECT_FALSE(sh.Active(k));
      ++checked;
    }
    EXPECT_GT(checked, 0);
  }
}

// Above 1000 clumps the dynamics stage runs on the threads, each summing only the runs of pairs
// of its own clumps (found again after each rebuild): the same bits as one thread's walk
// through every pair.
// Sphere pair results keep the contact point, and the lever-arm torques are formed where the
// forces are summed; a model that reports torques besides them has them kept beside the
// results. With no such torques both ways give the same bits.
TEST(Determinism, LeverArmsFormedAtTheSumsGiveTheSameBitsWithAndWithoutExtraTorques) {
  auto with = MakeBed();
  auto without = MakeBed();
  without->model.reports_torques = false;
  with->world->Run(3000);
  without->world->Run(3000);
  ASSERT_GT(with->world->last_stats().sphere_contacts, 100) << "the bed must be in contact";
  EXPECT_TRUE(SameBits(with->world->store(), without->world->store()));
  // The clumps do turn: the lever arms of the friction forces are in the sums.
  double spin = 0;
  for (const Vec3& l : with->world->store().angular_momentum) spin += l.norm();
  EXPECT_GT(spin, 0);
}

TEST(Determinism, ExtraTorquesOfAModelReachBothClumps) {
  // Two spheres touching head-on along x: the normal force has no lever arm, so the only torques
  // are the model's, +tau on a and -tau on b, and L changes by exactly tau dt per step.
  SpringDashpot model;
  model.kn = 1e3;
  model.extra_torque = Vec3(0, 0, 2e-6);
  dynamics::WorldOptions o = testing::BoxOptions(1e-5, Vec3::Constant(-1), Vec3::Constant(1));
  o.gravity = Vec3::Zero();
  dynamics::World world(o, testing::SingleMaterialSetup(&model));
  world.AddClump(testing::SphereSpec(Vec3(0, 0, 0), 0.005));
  world.AddClump(testing::SphereSpec(Vec3(0.0099, 0, 0), 0.005));
  const int steps = 10;
  world.Run(steps);
  const auto& s = world.store();
  const int a = s.id[0] < s.id[1] ? 0 : 1;  // side a has the lower id
  const double expected = steps * 1e-5 * 2e-6;
  EXPECT_NEAR(s.angular_momentum[a].z(), expected, 1e-6 * expected);
  EXPECT_NEAR(s.angular_momentum[1 - a].z(), -expected, 1e-6 * expected);
  EXPECT_NEAR(s.angular_momentum[a].head<2>().norm(), 0, 1e-30);
}

TEST(Determinism, ThreadsSummingTheirOwnPairRunsGiveTheBitsOfOneThread) {
  // Also with two materials: three class ranges, each split among the threads by side a.
  for (int materials : {1, 2}) {
    SCOPED_TRACE(materials);
    const int saved = omp_get_max_threads();
    omp_set_num_threads(1);
    auto one = MakeBed(true, 1400, materials);
    one->world->Run(2500);
    omp_set_num_threads(2);
    auto two = MakeBed(true, 1400, materials);
    two->world->Run(2500);
    omp_set_num_threads(saved);
    ASSERT_GT(one->world->last_stats().sphere_contacts, 100) << "the bed must be in contact";
    EXPECT_GT(one->world->neighbor_list().num_builds(), 2);
    EXPECT_TRUE(SameBits(one->world->store(), two->world->store()));
  }
}

// Rebuilding only the pairs of the clumps that moved keeps every pair that can touch, so the
// forces, and the motion, are those of full rebuilds to the bit, with far fewer full builds.
TEST(Determinism, PartialRebuildsGiveTheBitsOfFullRebuilds) {
  auto full = MakeBed(false);
  auto partial = MakeBed(true);
  // Falling, colliding and settling: clumps near the seam, fast and slow ones side by side.
  for (int chunk = 0; chunk < 4; ++chunk) {
    full->world->Run(1000);
    partial->world->Run(1000);
    ASSERT_TRUE(SameBits(full->world->store(), partial->world->store())) << "after " << chunk;
  }
  const auto& fl = full->world->neighbor_list();
  const auto& pl = partial->world->neighbor_list();
  ASSERT_GT(full->world->last_stats().sphere_contacts, 100) << "the bed must be in contact";
  EXPECT_EQ(fl.num_partial_builds(), 0);
  EXPECT_GT(pl.num_partial_builds(), 0);
  std::printf("builds: full %lld; partial run %lld, of them %lld partial\n",
              static_cast<long long>(fl.num_builds()), static_cast<long long>(pl.num_builds()),
              static_cast<long long>(pl.num_partial_builds()));
  EXPECT_EQ(full->world->geometries()[0].wrench.force,
            partial->world->geometries()[0].wrench.force);
}

// Clumps removed from a bed (as the bed trims those above the bin): the history of every other
// contact stays with its pair. The sphere keys are computed from the spheres, so the history
// must be set aside before the spheres are renumbered.
TEST(Determinism, RemovedClumpsTakeOnlyTheirOwnHistoryWithThem) {
  auto bed = MakeBed();
  dynamics::World& w = *bed->world;
  w.Run(4000);
  const auto before = w.sphere_history().ActiveEntries(w.neighbor_list().SphereKeys(w.store()));
  ASSERT_GT(before.keys.size(), 200u);
  std::set<std::uint64_t> removed;
  for (std::size_t i = 0; i < w.store().NumClumps(); i += 3) removed.insert(w.store().id[i]);
  w.RemoveClumps([](int i) { return i % 3 == 0; });
  const auto aside = w.sphere_history().ActiveEntries(w.neighbor_list().SphereKeys(w.store()));
  EXPECT_EQ(aside.keys, before.keys) << "set aside as they were";
  EXPECT_EQ(aside.values, before.values);

  w.Run(1);
  const auto after = w.sphere_history().ActiveEntries(w.neighbor_list().SphereKeys(w.store()));
  const auto listed = w.neighbor_list().SphereKeys(w.store()).ToVector();
  const std::set<collision::PairKey> in_list(listed.begin(), listed.end());
  auto gone = [&](const collision::PairKey& k) {
    return removed.count(k.a() >> 8) > 0 || removed.count(k.b() >> 8) > 0;
  };
  for (const auto& k : after.keys) {
    EXPECT_FALSE(gone(k)) << "an entry of a removed clump";
    EXPECT_TRUE(in_list.count(k)) << "an entry of no listed pair";
  }
  // The survivors' contacts carry their history through the step: present, and changed by no
  // more than one step's worth.
  const int stride = w.sphere_history().stride();
  ASSERT_GT(stride, 0);
  int survivors = 0, carried = 0, close = 0;
  for (std::size_t i = 0; i < before.keys.size(); ++i) {
    if (gone(before.keys[i])) continue;
    ++survivors;
    const auto it = std::lower_bound(after.keys.begin(), after.keys.end(), before.keys[i]);
    if (it == after.keys.end() || !(*it == before.keys[i])) continue;
    ++carried;
    const std::size_t j = static_cast<std::size_t>(it - after.keys.begin());
    double diff = 0, norm = 0;
    for (int s = 0; s < stride; ++s) {
      diff += std::abs(after.values[j * stride + s] - before.values[i * stride + s]);
      norm += std::abs(before.values[i * stride + s]);
    }
    close += diff <= 0.2 * norm + 1e-12;
  }
  std::printf("contacts of surviving clumps: %d, carried %d, of them %d within 20 %%\n", survivors,
              carried, close);
  EXPECT_GT(carried, survivors * 8 / 10);
  EXPECT_GT(close, carried * 9 / 10);
}

TEST(Determinism, RestartFromACheckpointContinuesBitForBit) {
  const std::string path = ::testing::TempDir() + "/seedbed_restart_test.h5";
  auto whole = MakeBed();
  whole->world->Run(2000);
  io::WriteCheckpoint(path, *whole->world, {"test: true", 42, "test"});
  whole->world->Run(2000);

  // A fresh world from the same "config": geometry, no particles, same dt.
  auto fresh = std::make_unique<Bed>();
  {
    auto template_bed = MakeBed();
    fresh->model = template_bed->model;
    fresh->world = std::make_unique<dynamics::World>(template_bed->world->options(),
                                                     testing::SingleMaterialSetup(&fresh->model));
    for (const auto& g : template_bed->world->geometries()) fresh->world->AddGeometry(g);
  }
  io::ReadCheckpoint(path, *fresh->world);
  EXPECT_EQ(fresh->world->step(), 2000);
  EXPECT_GT(fresh->world->sphere_history().stride(), 0);
  fresh->world->Run(2000);
  EXPECT_TRUE(SameBits(whole->world->store(), fresh->world->store()));
  EXPECT_EQ(whole->world->time(), fresh->world->time());
  std::filesystem::remove(path);
}

TEST(Determinism, CheckpointOfAnotherSceneIsRefused) {
  const std::string path = ::testing::TempDir() + "/seedbed_restart_refused.h5";
  auto bed = MakeBed();
  bed->world->Run(10);
  io::WriteCheckpoint(path, *bed->world, {"test: true", 42, "test"});
  SpringDashpot model;
  dynamics::World other(testing::BoxOptions(2e-5, Vec3::Constant(-1), Vec3::Constant(1)),
                        testing::SingleMaterialSetup(&model));
  other.AddGeometry(testing::FloorPlane());
  EXPECT_THROW(io::ReadCheckpoint(path, other), Error);
  dynamics::World wrong_dt(testing::BoxOptions(1e-5, Vec3::Constant(-1), Vec3::Constant(1)),
                           testing::SingleMaterialSetup(&model));
  EXPECT_THROW(io::ReadCheckpoint(path, wrong_dt), Error);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace seedbed
