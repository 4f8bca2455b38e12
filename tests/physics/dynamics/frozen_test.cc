// Frozen clumps (World::SetFrozen): held where they are, at rest; a free clump leans on them as
// on any other; a frozen interval changes nothing in the contacts it holds, so releasing the
// clumps continues as if they had only been stopped; the same bits on one and two threads.
#include <gtest/gtest.h>
#include <omp.h>

#include <cstring>
#include <memory>
#include <vector>

#include "tests/fixtures/falling_bed.h"
#include "tests/fixtures/world_fixtures.h"

namespace seedbed {
namespace {

using testing::SpringDashpot;

using Bed = testing::FallingBed;
using testing::SameBits;

// About 600 (or `count`) clumps falling into a box 0.1 m long (x), periodic along y, with a
// tangential spring in every contact (tests/fixtures/falling_bed.h), from seed 7.
std::unique_ptr<Bed> MakeBed(int count = 600) { return testing::MakeFallingBed(count, 7); }

// Clumps with their centre beyond x = 0.05 m.
std::vector<std::uint8_t> RightHalf(const dynamics::World& w) {
  std::vector<std::uint8_t> f(w.store().NumClumps());
  for (std::size_t i = 0; i < f.size(); ++i) f[i] = w.store().position[i].x() > 0.05 ? 1 : 0;
  return f;
}

TEST(Frozen, AFrozenSphereInTheAirHoldsTheSphereOnIt) {
  // Sphere a is frozen 0.1 m above the floor; sphere b falls onto it and comes to rest with the
  // spring carrying its weight: overlap m g / k_n, and a has not moved by a bit.
  SpringDashpot model;
  model.kn = 1e3;
  model.cn = 0.05;
  dynamics::WorldOptions o = testing::BoxOptions(1e-5, Vec3::Constant(-1), Vec3::Constant(1));
  dynamics::World world(o, testing::SingleMaterialSetup(&model));
  world.AddGeometry(testing::FloorPlane());
  const double r = 0.005;
  const Vec3 xa(0, 0, 0.1);
  world.AddClump(testing::SphereSpec(xa, r));
  world.AddClump(testing::SphereSpec(Vec3(0, 0, 0.1 + 2 * r + 1e-4), r));
  world.store().velocity[0] = Vec3(0.3, 0, 0);  // stopped by the freeze
  world.SetFrozen(std::vector<std::uint8_t>{1, 0});
  EXPECT_EQ(world.num_frozen(), 1);
  EXPECT_EQ(world.store().velocity[0], Vec3::Zero());
  world.Run(100000);  // 1 s: the dashpot damps b's bounce
  const auto& s = world.store();
  EXPECT_EQ(s.position[0], xa);
  EXPECT_EQ(s.velocity[0], Vec3::Zero());
  const double overlap = 2 * r - (s.position[1] - s.position[0]).norm();
  const double weight = s.mass[1] * 9.81;
  EXPECT_NEAR(overlap, weight / model.kn, 1e-6 * weight / model.kn);
  EXPECT_NEAR(s.velocity[1].norm(), 0, 1e-9);
  // Both are supported: the frozen one is held like the floor, and b rests on it.
  const std::vector<char> supported = world.SupportedClumps();
  EXPECT_EQ(supported[0], 1);
  EXPECT_EQ(supported[1], 1);
  // Released, a falls to the floor.
  world.SetFrozen({});
  EXPECT_EQ(world.num_frozen(), 0);
  world.Run(1000);
  EXPECT_LT(world.store().position[0].z(), xa.z() - 1e-5);
}

TEST(Frozen, AFrozenSpherePushesOnMovingGeometryButNotOnRestingGeometry) {
  SpringDashpot model;
  model.kn = 1e3;
  dynamics::WorldOptions o = testing::BoxOptions(1e-5, Vec3::Constant(-1), Vec3::Constant(1));
  o.gravity = Vec3::Zero();
  dynamics::World world(o, testing::SingleMaterialSetup(&model));
  // A resting floor the sphere overlaps by 0.1 mm, and a plate starting 0.2 mm above its top
  // and coming down at 1 mm/s.
  world.AddGeometry(testing::FloorPlane(0.0));
  geometry::Geometry plate = testing::FloorPlane(0.0101);
  plate.name = "plate";
  plate.orientation = Quat::FromTwoVectors(Vec3::UnitZ(), -Vec3::UnitZ());
  plate.motion.AddSegment(0.0, Vec3(0, 0, -1e-3));
  world.AddGeometry(plate);
  world.AddClump(testing::SphereSpec(Vec3(0, 0, 0.0049), 0.005));
  world.SetFrozen(std::vector<std::uint8_t>{1});
  world.Run(30400);  // 0.304 s: 0.104 mm into the sphere
  const auto& w0 = world.geometries()[0].wrench;
  const auto& w1 = world.geometries()[1].wrench;
  EXPECT_EQ(w0.contacts, 0) << "frozen on resting geometry: not evaluated";
  ASSERT_EQ(w1.contacts, 1);
  const double gap = world.geometries()[1].position.z() - (0.0049 + 0.005);
  EXPECT_NEAR(w1.force.z(), -model.kn * gap, 1e-9) << "the plate presses on a fixed sphere";
  EXPECT_EQ(world.store().position[0], Vec3(0, 0, 0.0049));
}

// A frozen interval leaves the contacts it holds as they were: freezing every clump for a while
// and releasing them gives the bits of stopping them (zero velocity and spin) and going on.
TEST(Frozen, AFrozenIntervalContinuesAsIfTheClumpsHadOnlyBeenStopped) {
  auto held = MakeBed();
  auto stopped = MakeBed();
  held->world->Run(3000);
  stopped->world->Run(3000);
  ASSERT_TRUE(SameBits(held->world->store(), stopped->world->store()));
  ASSERT_GT(held->world->last_stats().sphere_contacts, 100) << "the bed must be in contact";
  const auto entries = held->world->sphere_history().ActiveEntries(
      held->world->neighbor_list().SphereKeys(held->world->store()));
  ASSERT_GT(entries.keys.size(), 100u);

  const std::size_t n = held->world->store().NumClumps();
  held->world->SetFrozen(std::vector<std::uint8_t>(n, 1));
  held->world->Run(500);
  EXPECT_EQ(held->world->last_stats().sphere_contacts, 0) << "no pair of frozen clumps evaluated";
  EXPECT_EQ(held->world->last_stats().geometry_contacts, 0);
  const auto during = held->world->sphere_history().ActiveEntries(
      held->world->neighbor_list().SphereKeys(held->world->store()));
  EXPECT_EQ(during.keys, entries.keys);
  EXPECT_EQ(during.values, entries.values) << "the frozen contacts keep their history";
  held->world->SetFrozen({});

  auto& s = stopped->world->store();
  for (std::size_t i = 0; i < n; ++i) {
    s.velocity[i].setZero();
    s.angular_momentum[i].setZero();
    s.angular_velocity[i].setZero();
  }
  held->world->Run(2000);
  stopped->world->Run(2000);
  EXPECT_TRUE(SameBits(held->world->store(), stopped->world->store()));
}

TEST(Frozen, HalfABedFrozenGivesTheSameBitsOnOneAndTwoThreads) {
  const int saved = omp_get_max_threads();
  std::vector<std::unique_ptr<Bed>> beds;
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    auto bed = MakeBed(1400);
    bed->world->Run(2500);
    bed->world->SetFrozen(RightHalf(*bed->world));
    bed->world->Run(1500);
    beds.push_back(std::move(bed));
  }
  omp_set_num_threads(saved);
  const dynamics::World& w = *beds[0]->world;
  EXPECT_GT(w.num_frozen(), 100);
  EXPECT_LT(w.num_frozen(), static_cast<std::int64_t>(w.store().NumClumps()) - 100);
  EXPECT_TRUE(SameBits(w.store(), beds[1]->world->store()));
}

TEST(Frozen, FrozenClumpsStayAndTheFreeOnesMove) {
  auto bed = MakeBed();
  dynamics::World& w = *bed->world;
  w.Run(1500);  // still falling
  const std::vector<std::uint8_t> flags = RightHalf(w);
  const particles::ParticleStore before = w.store();
  w.SetFrozen(flags);
  w.Run(1000);
  int frozen = 0, free_moved = 0, free = 0;
  for (std::size_t i = 0; i < flags.size(); ++i) {
    if (flags[i]) {
      ++frozen;
      EXPECT_EQ(w.store().position[i], before.position[i]);
      EXPECT_EQ(w.store().orientation[i].coeffs(), before.orientation[i].coeffs());
      EXPECT_EQ(w.store().velocity[i], Vec3::Zero());
    } else {
      ++free;
      free_moved += (w.store().position[i] - before.position[i]).norm() > 1e-4;
    }
  }
  EXPECT_GT(frozen, 50);
  EXPECT_GT(free_moved, free / 2);
  // Removing clumps keeps the others' flags with them.
  const std::int64_t frozen_before = w.num_frozen();
  std::int64_t removed_frozen = 0;
  for (std::size_t i = 0; i < flags.size(); i += 5) removed_frozen += flags[i];
  w.RemoveClumps([](int i) { return i % 5 == 0; });
  EXPECT_EQ(w.num_frozen(), frozen_before - removed_frozen);
  std::size_t k = 0;
  for (std::size_t i = 0; i < flags.size(); ++i) {
    if (i % 5 == 0) continue;
    EXPECT_EQ(w.frozen()[k], flags[i]) << "old index " << i;
    ++k;
  }
  EXPECT_THROW(w.SetFrozen(std::vector<std::uint8_t>(3, 1)), InternalError);
}

}  // namespace
}  // namespace seedbed
